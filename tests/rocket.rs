//! NESC case 17, NASA's two-stage rocket, and vehicles whose mass changes: the propellant
//! burnt against its closed form, burnouts and staging located where the propulsion model puts
//! them with both integrators, the mass properties against the inertia model's table
//! (CASES.md section 4), triggered events through snapshots and batches, and the comparison
//! with sim06 reported without a verdict.

mod support;

use aloft::check::{self, Status};
use aloft::sim::{Batch, Simulation};
use serde_json::{json, Value};

/// twostage_prop.dml: ṁ = T / (Isp · 9.8066).
const G0: f64 = 9.8066;
fn mdot1() -> f64 {
    17e6 / (360.0 * G0)
}
fn mdot2() -> f64 {
    5e6 / (390.0 * G0)
}
/// Stage 1 burns its 180 000 kg, coasts 96.79 s (the package README), stage 2 burns 80 000 kg.
fn burnout1() -> f64 {
    180_000.0 / mdot1()
}
fn staging() -> f64 {
    burnout1() + 96.79
}
fn burnout2() -> f64 {
    staging() + 80_000.0 / mdot2()
}

/// Case 17's definition as JSON, changed by `edit`.
fn case17(edit: impl Fn(&mut Value)) -> Simulation {
    let mut v: Value = serde_json::from_str(aloft::cases::json("17").unwrap()).unwrap();
    edit(&mut v);
    let scenario = aloft::scenario::Scenario::from_value(&v, &support::models()).unwrap();
    Simulation::new(scenario).unwrap()
}

fn dopri(v: &mut Value) {
    v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-10, "atol": 1e-8 });
}

fn channel(sim: &Simulation, name: &str) -> Vec<f64> {
    sim.recorder()
        .channel(name)
        .unwrap_or_else(|| panic!("no channel {name}"))
        .to_vec()
}

fn event_time(sim: &Simulation, name: &str) -> f64 {
    sim.triggered_events()
        .into_iter()
        .find(|(n, _)| *n == name)
        .and_then(|(_, t)| t)
        .unwrap_or_else(|| panic!("'{name}' did not happen"))
}

#[test]
fn burnouts_and_staging_happen_at_their_closed_form_times_with_both_integrators() {
    // 37.380 s, 134.170 s and 195.364 s (CASES.md), located to 1e-6 s.
    assert!((burnout1() - 37.380).abs() < 5e-4 && (burnout2() - 195.364).abs() < 5e-4);
    for (label, edit) in [
        ("RK4", (|_: &mut Value| {}) as fn(&mut Value)),
        ("Dormand–Prince", dopri),
    ] {
        let mut sim = case17(edit);
        sim.run().unwrap();
        for (name, expected) in [
            ("stage 1 burnout", burnout1()),
            ("staging", staging()),
            ("stage 2 burnout", burnout2()),
        ] {
            let t = event_time(&sim, name);
            assert!(
                (t - expected).abs() < 1e-6,
                "{label}: {name} at {t} s, the propellant runs out at {expected} s"
            );
        }
    }
}

#[test]
fn the_propellant_burnt_is_linear_in_time_while_a_stage_fires_and_stops_at_its_capacity() {
    let mut sim = case17(|_| {});
    sim.run().unwrap();
    let t = channel(&sim, "time");
    let (s1, s2) = (
        channel(&sim, "stage1fuelConsumed_kg"),
        channel(&sim, "stage2fuelConsumed_kg"),
    );
    let mass = channel(&sim, "totalMass_kg");
    for k in 0..t.len() {
        let (e1, e2) = (
            (mdot1() * t[k]).min(180_000.0),
            (mdot2() * (t[k] - staging())).clamp(0.0, 80_000.0),
        );
        assert!(
            (s1[k] - e1).abs() <= 1e-9 * 180_000.0,
            "t = {}: stage 1 burnt {} kg, not {e1}",
            t[k],
            s1[k]
        );
        assert!(
            (s2[k] - e2).abs() <= 1e-9 * 80_000.0,
            "t = {}: stage 2 burnt {} kg, not {e2}",
            t[k],
            s2[k]
        );
        // Never below the dry mass of what is left: 134 000 kg before staging, 19 000 after.
        let dry = if t[k] < staging() { 134_000.0 } else { 19_000.0 };
        assert!(mass[k] >= dry, "t = {}: {} kg", t[k], mass[k]);
    }
    // The flags as the sequence sets them, recorded as channels.
    let at = |time: f64| t.iter().position(|&x| (x - time).abs() < 1e-9).unwrap();
    for (name, before, after, time) in [
        ("stage1firing_flag", 1.0, 0.0, 37.4),
        ("stage2firing_flag", 0.0, 1.0, 134.2),
        ("rocketHasStaged", 0.0, 1.0, 134.2),
        ("stage2firing_flag", 1.0, 0.0, 195.4),
    ] {
        let c = channel(&sim, name);
        assert_eq!(
            (c[at(time) - 1], c[at(time)]),
            (before, after),
            "{name} around {time} s"
        );
    }
}

#[test]
fn mass_centre_of_mass_and_inertia_follow_the_inertia_model_table() {
    // CASES.md section 4: mass, CM aft of the nose, Ixx, Iyy = Izz, MRC aft of the nose, at
    // liftoff, stage-1 burnout, stage-2 ignition and stage-2 burnout; linear in between.
    let table = [
        (314_000.0, 16.91879, 353_250.0, 33_501_637.473461, 16.918790),
        (134_000.0, 9.421642, 150_750.0, 10_886_636.572139, 16.918790),
        (99_000.0, 4.79798, 111_375.0, 941_063.762626, 4.797980),
        (19_000.0, 3.947368, 21_375.0, 212_384.868421, 4.797980),
    ];
    let mut sim = case17(|_| {});
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale;
    let check = |sim: &mut Simulation, row: usize, f: f64, what: &str| {
        let (lo, hi) = (table[row + 1], table[row]);
        let lerp = |a: f64, b: f64| a + f * (b - a);
        let _ = sim.outputs(); // the models evaluated at the current state
        let m = *sim.model().vehicle.mass();
        let j = m.inertia;
        assert!(close(m.mass, lerp(lo.0, hi.0), hi.0), "{what}: mass {}", m.mass);
        assert!(
            close(j.x_axis.x, lerp(lo.2, hi.2), hi.2),
            "{what}: Ixx {}",
            j.x_axis.x
        );
        assert!(
            close(j.y_axis.y, lerp(lo.3, hi.3), hi.3),
            "{what}: Iyy {}",
            j.y_axis.y
        );
        assert!(
            close(j.z_axis.z, lerp(lo.3, hi.3), hi.3),
            "{what}: Izz {}",
            j.z_axis.z
        );
        // The CM relative to the MRC, body x forward: MRC − CM (both aft of the nose).
        let dx = lo.4 - lerp(lo.1, hi.1);
        assert!(
            close(m.cm_wrt_mrc.x, dx, 20.0),
            "{what}: CM {} m forward of the MRC, not {dx}",
            m.cm_wrt_mrc.x
        );
    };
    check(&mut sim, 0, 1.0, "liftoff");
    sim.run_until(20.0).unwrap();
    check(&mut sim, 0, 1.0 - mdot1() * 20.0 / 180_000.0, "t = 20 s");
    sim.run_until(100.0).unwrap();
    check(&mut sim, 0, 0.0, "the coast after stage-1 burnout");
    sim.run_until(150.0).unwrap();
    check(
        &mut sim,
        2,
        1.0 - mdot2() * (150.0 - staging()) / 80_000.0,
        "t = 150 s, stage 2 firing",
    );
    sim.run_until(200.0).unwrap();
    check(&mut sim, 2, 0.0, "after stage-2 burnout");
}

#[test]
fn a_stage_left_firing_by_a_users_own_sequence_never_burns_past_its_capacity() {
    // No burnout events: the flag stays on (and NASA's propulsion model keeps its thrust, as it
    // depends on the flag only), but the tank empties once.
    let mut sim = case17(|v| v["events"] = json!([]));
    sim.run_until(60.0).unwrap();
    // (The channel is the value the inertia model reads.)
    let s1 = channel(&sim, "stage1fuelConsumed_kg");
    assert_eq!(*s1.last().unwrap(), 180_000.0);
    assert!(s1.iter().all(|&x| x <= 180_000.0));
    assert!(channel(&sim, "totalMass_kg").iter().all(|&m| m >= 134_000.0));
    // setInput on the flags flies a sequence of one's own.
    sim.set_input("stage1firing_flag", 0.0).unwrap();
    sim.run_until(61.0).unwrap();
    assert_eq!(*channel(&sim, "bodyThrustForce_X_N").last().unwrap(), 0.0);
    sim.set_input("stage2firing_flag", 1.0).unwrap();
    sim.set_input("rocketHasStaged", 1.0).unwrap();
    sim.run_until(71.0).unwrap();
    let s2 = *channel(&sim, "stage2fuelConsumed_kg").last().unwrap();
    assert!(
        (s2 - 10.0 * mdot2()).abs() < 1e-6 * 80_000.0,
        "stage 2 burnt {s2} kg in 10 s"
    );
}

#[test]
fn a_snapshot_in_the_coast_keeps_the_staging_waiting_and_goes_on_bit_for_bit() {
    for edit in [(|_: &mut Value| {}) as fn(&mut Value), dopri] {
        let mut a = case17(edit);
        a.run_until(60.0).unwrap();
        assert!(
            a.triggered_events()[1].1.is_none(),
            "staging is still waiting at 60 s"
        );
        let bytes = a.snapshot();
        a.run_until(200.0).unwrap();
        let mut b = case17(edit);
        b.restore(&bytes).unwrap();
        b.run_until(200.0).unwrap();
        assert_eq!(a.state_vector(), b.state_vector());
        assert_eq!(a.triggered_events(), b.triggered_events());
    }
}

#[test]
fn a_batch_of_rockets_steps_as_one_rocket_does() {
    let scenario = aloft::cases::scenario("17", &support::models()).unwrap();
    let mut batch = Batch::new(scenario.clone(), 2).unwrap();
    let mut one = Simulation::new(scenario).unwrap();
    for _ in 0..15_000 {
        batch.step();
        one.step().unwrap();
    }
    for i in 0..2 {
        assert_eq!(batch.sim(i).state_vector(), one.state_vector());
        assert_eq!(batch.sim(i).triggered_events(), one.triggered_events());
    }
}

#[test]
fn triggered_event_mistakes_are_refused_naming_what_is_wrong() {
    let err = |edit: &dyn Fn(&mut Value)| {
        let mut v: Value = serde_json::from_str(aloft::cases::json("17").unwrap()).unwrap();
        edit(&mut v);
        match aloft::scenario::Scenario::from_value(&v, &support::models()) {
            Err(e) => e.to_string(),
            Ok(s) => match Simulation::new(s) {
                Err(e) => e.to_string(),
                Ok(_) => panic!("accepted"),
            },
        }
    };
    let e = err(&|v| v["events"][1]["after"] = json!("stage 3 burnout"));
    assert!(
        e.contains("events[1].after")
            && e.contains("no event triggered by a condition is called 'stage 3 burnout'"),
        "{e}"
    );
    let e = err(&|v| {
        v["events"]
            .as_array_mut()
            .unwrap()
            .push(json!({"name": "loop", "after": "loop", "delay": "1 s", "set": {"stage1firing_flag": 0}}))
    });
    assert!(e.contains("'loop' follows itself"), "{e}");
    let e = err(&|v| v["events"][0]["when"] = json!({"state": "stage3fuelConsumed", "above": "1 kg"}));
    assert!(e.contains("'stage3fuelConsumed' is not a state of this vehicle (its states: stage1fuelConsumed, stage2fuelConsumed)"), "{e}");
    let e = err(&|v| v["events"][0]["at"] = json!("1 s"));
    assert!(e.contains("give exactly one of at"), "{e}");
    let e = err(&|v| v["events"][1]["delay"] = json!("-1 s"));
    assert!(
        e.contains("events[1].delay") && e.contains("must be positive"),
        "{e}"
    );
    let e = err(&|v| v["vehicle"]["states"][0]["derivative"]["times"] = json!("stage9firing_flag"));
    assert!(e.contains("'stage9firing_flag' is not a vehicle input"), "{e}");
    let e = err(&|v| v["vehicle"]["states"][0]["initial"] = json!("200000 kg"));
    assert!(e.contains("outside the state's min and max"), "{e}");
    // A condition that holds at the start could never begin to hold.
    let e = err(&|v| v["events"][0]["when"] = json!({"state": "stage1fuelConsumed", "below": "1 kg"}));
    assert!(
        e.contains("the condition of event 'stage 1 burnout' holds at the start"),
        "{e}"
    );
}

#[test]
fn case_17_is_compared_with_sim06_without_a_verdict_under_both_readings_of_its_start() {
    let files = support::data_dir_files("17");
    let r = check::verify_case("17", &files, &support::models()).unwrap();
    assert_eq!(r.status, Status::Compared);
    assert!(r.channels.iter().all(|c| c.rule == check::Rule::Single));
    // CASES.md section 6 item 4: the README's 0.1 ft/s along body x, or sim06's 0.1 m/s up.
    let names: Vec<&str> = r.interpretations.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let spec = check::case("17", &support::models()).unwrap().spec;
    assert_eq!(
        r.channels.len(),
        spec.channels.len(),
        "every channel of sim06's file is compared"
    );
    assert!(r.channels.iter().all(|c| c.distance.is_finite()));
    // The report says how sim06 departs from the files (the tests below measure each), and
    // still compares it on every channel.
    let said: Vec<&str> = r.departures.iter().map(|d| d.what.as_str()).collect();
    assert_eq!(said.len(), 3, "{said:?}");
    assert!(r.departures.iter().all(|d| d.tool == "06"));
    assert!(
        said[0].contains("pi (1.5 m)^2") && said[1].contains("half the burning stage's pitch-inertia rate")
    );
    assert!(said[2].contains("336.5 degR"));
    let text = check::format_case_table(&r);
    assert!(
        text.contains(
            "sim 06 departs from the case's files (compared all the same): reference area pi (1.5 m)^2"
        ),
        "{text}"
    );
}

#[test]
fn the_example_of_ones_own_rocket_follows_its_own_sequence() {
    // examples/scenarios/my_rocket.json: NASA's mass and motor models, derivative
    // aerodynamics and a sequence of its own (staging 5 s after stage 1's cut-off).
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios");
    let text = std::fs::read_to_string(dir.join("my_rocket.json")).unwrap();
    let files = support::data::ModelFiles::new(&support::nesc_dir(), &dir);
    let mut sim = Simulation::from_json(&text, &files).unwrap();
    sim.run().unwrap();
    let staging = burnout1() + 5.0;
    for (name, expected) in [
        ("stage 1 cut-off", burnout1()),
        ("staging", staging),
        ("stage 2 cut-off", staging + 80_000.0 / mdot2()),
    ] {
        let t = event_time(&sim, name);
        assert!((t - expected).abs() < 1e-6, "{name} at {t} s, not {expected} s");
    }
    let _ = sim.outputs();
    assert_eq!(
        sim.model().vehicle.mass().mass,
        19_000.0,
        "stage 2's dry mass is left"
    );
    assert_eq!(sim.time(), 250.0);
}

/// A recording's channel, by name.
type Channels = Box<dyn Fn(&str) -> Vec<f64>>;

/// One recording of case 17, by channel name: aloft's, or a NASA tool's CSV.
struct Recording {
    time: Vec<f64>,
    get: Channels,
}

/// The channels the recomputations below read.
const RECOMPUTED_FROM: [&str; 14] = [
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "feVelocity_ft_s_X",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "latitude_deg",
    "dynamicPressure_lbf_ft2",
    "aero_bodyForce_lbf_X",
    "aero_bodyForce_lbf_Z",
    "aero_bodyMoment_ftlbf_M",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "altitudeMsl_ft",
    "thrust_bodyMoment_ftlbf_M",
];

fn recording_of(sim: &Simulation) -> Recording {
    let channels: Vec<(String, Vec<f64>)> = RECOMPUTED_FROM
        .iter()
        .map(|n| (n.to_string(), channel(sim, n)))
        .collect();
    Recording {
        time: channel(sim, "time"),
        get: Box::new(move |n| {
            channels
                .iter()
                .find(|(m, _)| m == n)
                .unwrap_or_else(|| panic!("no channel {n}"))
                .1
                .clone()
        }),
    }
}

fn aloft_recording(edit: impl Fn(&mut Value)) -> Recording {
    let mut sim = case17(edit);
    sim.run().unwrap();
    recording_of(&sim)
}

fn sim06_recording() -> Recording {
    let (name, text) = support::data_dir_files("17")
        .into_iter()
        .find(|(n, _)| n.contains("sim_06"))
        .expect("sim06's file");
    let data = check::ToolData::parse("06", &name, &text).unwrap();
    Recording {
        time: data.time.clone(),
        get: Box::new(move |n| data.column(n).unwrap_or_else(|| panic!("no column {n}")).to_vec()),
    }
}

const FT: f64 = 0.3048;
const LBF: f64 = 4.448_221_615_260_5;
/// twostage_aero.dml's reference area, 7 m², and chord, 3 m.
const S_M2: f64 = 7.0;
const CBAR_FT: f64 = 3.0 / FT;
/// The area of the package README's "3 m diameter" boosters, π (1.5 m)², which sim06 flies.
const SIM06_S_M2: f64 = std::f64::consts::PI * 1.5 * 1.5;
/// WGS-84's rotation rate (rad/s).
const OMEGA_E: f64 = 7.292_115e-5;

/// twostage_aero.dml's tables, interpolated linearly and clamped: CL(α) and CD(|α|) over
/// −10…10° (β = 0 in case 17), Cm(α) through (−20°, 0.6), (0, 0), (20°, −0.6).
fn table(x: f64, values: [f64; 11]) -> f64 {
    let x = x.clamp(-10.0, 10.0);
    let k = (((x + 10.0) / 2.0).floor() as usize).min(9);
    let f = (x + 10.0) / 2.0 - k as f64;
    values[k] + f * (values[k + 1] - values[k])
}
fn cl_of_alpha(alpha_deg: f64) -> f64 {
    table(
        alpha_deg,
        [-1.6, -1.0, -0.73, -0.49, -0.24, 0.0, 0.24, 0.49, 0.73, 1.0, 1.6],
    )
}
fn cd_of_alpha(alpha_deg: f64) -> f64 {
    table(
        alpha_deg.abs(),
        [0.48, 0.38, 0.31, 0.25, 0.23, 0.21, 0.23, 0.25, 0.31, 0.38, 0.48],
    )
}
fn cm_of_alpha(alpha_deg: f64) -> f64 {
    (-0.6 * alpha_deg / 20.0).clamp(-0.6, 0.6)
}

/// The CM's distance forward of the moment reference centre (m) at `t`, from the inertia
/// model's table (CASES.md section 4, linear in each stage's fuel fraction) and the closed-form
/// sequence.
fn cm_forward_of_mrc(t: f64) -> f64 {
    if t < staging() {
        let f1 = (1.0 - t / burnout1()).max(0.0);
        16.918_79 - (9.421_642 + f1 * (16.918_79 - 9.421_642))
    } else {
        let f2 = (1.0 - (t - staging()) / (burnout2() - staging())).max(0.0);
        4.797_98 - (3.947_368 + f2 * (4.797_98 - 3.947_368))
    }
}

/// What each recorded sample of a recording's own state gives, recomputed from NASA's files.
struct Recomputed {
    /// α (deg), from the attitude and the Earth-relative velocity (no wind in case 17).
    alpha: Vec<f64>,
    /// The pitch rate relative to the air, which turns with the Earth (rad/s).
    q_air: Vec<f64>,
}

fn recompute(r: &Recording) -> Recomputed {
    let (yaw, pitch, roll, lat) = (
        (r.get)("eulerAngle_deg_Yaw"),
        (r.get)("eulerAngle_deg_Pitch"),
        (r.get)("eulerAngle_deg_Roll"),
        (r.get)("latitude_deg"),
    );
    let v = ["X", "Y", "Z"].map(|c| (r.get)(&format!("feVelocity_ft_s_{c}")));
    let q = (r.get)("bodyAngularRateWrtEi_deg_s_Pitch");
    let mut out = Recomputed {
        alpha: Vec::new(),
        q_air: Vec::new(),
    };
    for i in 0..r.time.len() {
        let (ps, th, ph) = (yaw[i].to_radians(), pitch[i].to_radians(), roll[i].to_radians());
        // NED to body, yaw–pitch–roll: the rows of body x, y and z.
        let x = [th.cos() * ps.cos(), th.cos() * ps.sin(), -th.sin()];
        let y = [
            ph.sin() * th.sin() * ps.cos() - ph.cos() * ps.sin(),
            ph.sin() * th.sin() * ps.sin() + ph.cos() * ps.cos(),
            ph.sin() * th.cos(),
        ];
        let z = [
            ph.cos() * th.sin() * ps.cos() + ph.sin() * ps.sin(),
            ph.cos() * th.sin() * ps.sin() - ph.sin() * ps.cos(),
            ph.cos() * th.cos(),
        ];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let vel = [v[0][i], v[1][i], v[2][i]];
        out.alpha.push(dot(z, vel).atan2(dot(x, vel)).to_degrees());
        let la = lat[i].to_radians();
        let earth = [OMEGA_E * la.cos(), 0.0, -OMEGA_E * la.sin()];
        out.q_air.push(q[i].to_radians() - dot(y, earth));
    }
    out
}

/// The aerodynamic forces along body x and z (lbf) that the files give at a recording's own
/// state and dynamic pressure, with reference area `area_m2`.
fn forces_the_files_give(r: &Recording, c: &Recomputed, area_m2: f64) -> Vec<(f64, f64)> {
    let qbar = (r.get)("dynamicPressure_lbf_ft2");
    (0..r.time.len())
        .map(|i| {
            let a = c.alpha[i];
            let (lift, drag) = (cl_of_alpha(a), cd_of_alpha(a));
            let qs = qbar[i] * area_m2 / (FT * FT);
            let (s, co) = a.to_radians().sin_cos();
            (qs * (lift * s - drag * co), qs * (-lift * co - drag * s))
        })
        .collect()
}

/// The pitching moment about the CM (N·m) that the files give at a recording's own reported
/// state: Cm(α) q̄ S c̄ about the MRC, with reference area `area_m2`, plus the recording's own
/// normal force carried from the MRC to the CM of the instant.
fn moment_the_files_give(r: &Recording, c: &Recomputed, area_m2: f64) -> Vec<f64> {
    let (qbar, fz) = (
        (r.get)("dynamicPressure_lbf_ft2"),
        (r.get)("aero_bodyForce_lbf_Z"),
    );
    (0..r.time.len())
        .map(|i| {
            let about_mrc = qbar[i] * area_m2 / (FT * FT) * CBAR_FT * cm_of_alpha(c.alpha[i]);
            (about_mrc + cm_forward_of_mrc(r.time[i]) / FT * fz[i]) * FT * LBF
        })
        .collect()
}

/// Half the rate (kg·m²/s) at which a burning stage's pitch inertia falls: its change over the
/// stage's propellant (twostage_inertia.dml, CASES.md section 4) times the mass flow
/// T/(Isp g0), with standard gravity g0 = 9.80665 m/s².
fn half_inertia_rate(stage: u8) -> f64 {
    let (full, empty, propellant, thrust, isp) = if stage == 1 {
        (33_501_637.473_461, 10_886_636.572_139, 180_000.0, 17e6, 360.0)
    } else {
        (941_063.762_626, 212_384.868_421, 80_000.0, 5e6, 390.0)
    };
    (full - empty) / propellant * thrust / (isp * 9.806_65) / 2.0
}

/// The samples of a recording whose time lies in `range`.
fn during(r: &Recording, range: std::ops::Range<f64>) -> Vec<usize> {
    (0..r.time.len())
        .filter(|&i| range.contains(&r.time[i]))
        .collect()
}

/// The recomputations from 17-digit prints of the state agree with what aloft reports to this
/// (measured: 3e-9 of the forces; the same recomputation of sim06 is held to it).
const RECOMPUTED: f64 = 1e-7;

#[test]
fn sim06_s_aerodynamic_forces_are_the_files_with_the_area_of_a_3_m_circle_not_7_m2() {
    // The first of sim06's two departures from the files (docs/verification.md, case 17): its
    // forces are those the files give at its own state, α and q̄, with the reference area
    // π (1.5 m)² of the README's 3 m diameter, not twostage_aero.dml's 7 m². aloft's are the
    // files' with 7 m².
    for (who, r, area) in [
        ("aloft", aloft_recording(|_| {}), S_M2),
        ("sim06", sim06_recording(), SIM06_S_M2),
    ] {
        let files = forces_the_files_give(&r, &recompute(&r), area);
        let (fx, fz) = ((r.get)("aero_bodyForce_lbf_X"), (r.get)("aero_bodyForce_lbf_Z"));
        let mut compared = 0;
        for i in 0..r.time.len() {
            // Forces printed to 17 digits and above 1e-3 lbf (in the air, to 90 s).
            if files[i].0.abs().min(files[i].1.abs()) < 1e-3 {
                continue;
            }
            compared += 1;
            for (axis, reported, given) in [("x", fx[i], files[i].0), ("z", fz[i], files[i].1)] {
                assert!(
                    (reported / given - 1.0).abs() < RECOMPUTED,
                    "{who} at {} s: F{axis} {reported} lbf, the files with {area} m² give {given}",
                    r.time[i]
                );
            }
        }
        assert!(compared > 800, "{who}: {compared} samples in the air");
    }
}

#[test]
fn sim06_s_pitching_moment_adds_half_the_inertia_rate_of_the_burning_stage_times_the_pitch_rate() {
    // sim06's second departure: beside the files' moment (with its area, π (1.5 m)²), it flies
    // k q_air, with k half the rate at which the burning stage's pitch inertia falls and q_air
    // the pitch rate relative to the air. Stage 1's term ends at its burnout; stage 2's starts
    // at staging and goes on after its burnout. The term feeds the rotation (it has the rate's
    // sign), and no file defines it: aloft's moment is the files' alone.
    let a = aloft_recording(|_| {});
    let files = moment_the_files_give(&a, &recompute(&a), S_M2);
    let reported = (a.get)("aero_bodyMoment_ftlbf_M");
    for i in 0..a.time.len() {
        let m = reported[i] * FT * LBF;
        assert!(
            (m - files[i]).abs() <= RECOMPUTED * m.abs() + 1e-9,
            "aloft at {} s: {m} N·m, the files give {}",
            a.time[i],
            files[i]
        );
    }

    let s = sim06_recording();
    let c = recompute(&s);
    let files = moment_the_files_give(&s, &c, SIM06_S_M2);
    let reported: Vec<f64> = (s.get)("aero_bodyMoment_ftlbf_M")
        .iter()
        .map(|m| m * FT * LBF)
        .collect();
    let beyond = |i: usize| reported[i] - files[i];
    // Stage 1's coast: the files' moment (with sim06's area), nothing else.
    let coast = during(&s, burnout1() + 0.05..staging() - 0.05);
    assert!(coast.len() > 960);
    for &i in &coast {
        assert!(
            beyond(i).abs() <= RECOMPUTED * reported[i].abs() + 1e-9,
            "sim06 at {} s, coasting: {} N·m beyond the files' {}",
            s.time[i],
            beyond(i),
            files[i]
        );
    }
    // Stage 2, burning and coasting: k₂ q_air, to the recomputation's precision (the moment
    // above the air is all this term: the files give under 1e-3 of it).
    let k2 = half_inertia_rate(2);
    let stage2 = during(&s, staging() + 0.05..f64::INFINITY);
    assert!(stage2.len() > 650);
    for &i in &stage2 {
        let term = k2 * c.q_air[i];
        assert!(
            (beyond(i) / term - 1.0).abs() < RECOMPUTED,
            "sim06 at {} s: {} N·m beyond the files, k₂ q_air = {term}",
            s.time[i],
            beyond(i)
        );
    }
    // Stage 1's burn: the coefficient of q_air in what lies beyond the files, by least
    // squares, is k₁. The recomputation leaves out one thing: sim06's start lag (finding 4:
    // τ = 0.265 ft/s over stage 1's thrust acceleration) offsets its CM by ẋ_cm τ, a moment
    // of at most eᵢ = |Fzᵢ| ẋ_cm τ at each sample. A remainder that size moves the
    // least-squares coefficient by at most Σ eᵢ |qᵢ| / Σ qᵢ²: the bound.
    let burn = during(&s, 1.0..burnout1() - 0.05);
    let (num, den) = burn.iter().fold((0.0, 0.0), |(n, d), &i| {
        (n + beyond(i) * c.q_air[i], d + c.q_air[i] * c.q_air[i])
    });
    let k1 = half_inertia_rate(1);
    let tau = 0.265 * FT / (17e6 / 314_000.0);
    let cm_speed = (16.918_79 - 9.421_642) / burnout1();
    let fz = (s.get)("aero_bodyForce_lbf_Z");
    let shift = burn
        .iter()
        .map(|&i| fz[i].abs() * LBF * cm_speed * tau * c.q_air[i].abs())
        .sum::<f64>()
        / den;
    assert!(
        (num / den - k1).abs() < shift,
        "sim06's stage-1 burn: {} N·m·s of q_air beyond the files, k₁ = {k1}, the start lag's bound {shift}",
        num / den
    );
    // Above the air that term is all the moment, and sim06's pitch rate grows with it (more
    // than twofold from staging to 200 s), where aloft's stays as it was.
    let q = (s.get)("bodyAngularRateWrtEi_deg_s_Pitch");
    assert!(
        q[*stage2.last().unwrap()] / q[stage2[0]] > 2.0,
        "sim06's rate grows more than twofold"
    );
    let qa = (a.get)("bodyAngularRateWrtEi_deg_s_Pitch");
    let after = during(&a, staging() + 0.05..f64::INFINITY);
    let (first, last) = (qa[after[0]], qa[*after.last().unwrap()]);
    assert!(
        (last / first - 1.0).abs() < 0.01,
        "aloft's rate above the air: {first} to {last} deg/s"
    );
}

#[test]
fn above_86_km_sim06_holds_the_temperature_at_336_5_degr_where_us_1976_heats_the_thermosphere() {
    // The report's temperature, speed of sound, Mach and density channels part from sim06
    // after 80 s (docs/verification.md, case 17, finding 5): sim06 follows US 1976 to 86 km
    // and then holds 336.5 °R at every sample above (the Standard's molecular-scale
    // temperature at 86 km, 186.946 K, rounded), where the Standard's thermosphere heats past
    // 1000 °R by 150 km. Its density then falls far faster than the Standard's.
    let above = 86_000.0 / FT;
    let s = sim06_recording();
    let (h, temperature, density) = (
        (s.get)("altitudeMsl_ft"),
        (s.get)("ambientTemperature_dgR"),
        (s.get)("airDensity_slug_ft3"),
    );
    let high: Vec<usize> = (0..s.time.len()).filter(|&i| h[i] > above).collect();
    assert!(high.len() > 1000, "{} samples above 86 km", high.len());
    for &i in &high {
        assert_eq!(temperature[i], 336.5, "sim06 at {} s, {} ft", s.time[i], h[i]);
    }
    // Below 80 km, where the Standard's kinetic and molecular-scale temperatures are one, it is
    // the Standard's to the 0.001 K its tables print. (From 80 to 86 km sim06 prints the
    // molecular-scale temperature, which the molecular weight's fall makes up to 0.04 % warmer
    // than the kinetic one aloft gives.)
    let standard = |h_ft: f64| aloft::atmosphere::us1976(h_ft * FT);
    let low: Vec<usize> = (0..s.time.len()).filter(|&i| h[i] < 80_000.0 / FT).collect();
    assert!(low.len() > 700);
    for &i in &low {
        let t = standard(h[i]).temperature;
        assert!(
            (temperature[i] / 1.8 - t).abs() < 0.001,
            "sim06 at {} ft: {} K, US 1976 {t} K",
            h[i],
            temperature[i] / 1.8
        );
    }
    // Its density at 200 s is far below the Standard's at its altitude.
    let end = s.time.len() - 1;
    let rho_standard = standard(h[end]).density * FT.powi(3) / 14.593_902_937;
    assert!(
        density[end] < 1e-3 * rho_standard,
        "sim06 {} slug/ft³, US 1976 {rho_standard}",
        density[end]
    );
    let mut sim = case17(|_| {});
    sim.run().unwrap();
    let (ha, ta) = (
        channel(&sim, "altitudeMsl_ft"),
        channel(&sim, "ambientTemperature_dgR"),
    );
    let thermosphere: Vec<usize> = (0..ha.len()).filter(|&i| ha[i] > 150_000.0 / FT).collect();
    assert!(thermosphere.len() > 100, "aloft flies above 150 km");
    for i in thermosphere {
        assert!(ta[i] > 1000.0, "aloft at {} ft: {} °R", ha[i], ta[i]);
    }
}

/// NASA's files, read through `inner`, with stage 1's thrust (`stage1maxThrust`, 17 MN) made
/// 0.1 % higher.
struct StageOneThrustHigh<F>(F);
impl<F: aloft::scenario::Files> aloft::scenario::Files for StageOneThrustHigh<F> {
    fn read(&self, reference: &str) -> Result<String, String> {
        let text = self.0.read(reference)?;
        if !reference.ends_with("twostage_prop.dml") {
            return Ok(text);
        }
        let (from, to) = (r#"initialValue="17000000""#, r#"initialValue="17017000""#);
        assert_eq!(text.matches(from).count(), 1, "the stage-1 thrust, once");
        Ok(text.replace(from, to))
    }
}

/// A run of scenario `v` to its end, its model files read through `files`.
fn flown(v: &Value, files: &dyn aloft::scenario::Files) -> Simulation {
    let mut sim = Simulation::new(aloft::scenario::Scenario::from_value(v, files).unwrap()).unwrap();
    sim.run().unwrap();
    sim
}

fn sim06_start(v: &mut Value) {
    v["initial"].as_object_mut().unwrap().remove("velocity");
    v["initial"]["velocity_ned"] = json!(["0 m/s", "0 m/s", "-0.1 m/s"]);
}

/// The reference the twin's vehicle names its rate moment by.
const RATE_MOMENT: &str = "sim06_rate_moment.dml";

/// The rate moment sim06 flies, as a DAVE-ML model of the vehicle's own (a diagnostic).
const SIM06_RATE_MOMENT_DML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE DAVEfunc PUBLIC "-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN"
          "http://www.daveml.org/DTDs/2p0/DAVEfunc.dtd">
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader name="The pitching moment sim06 flies in NESC case 17 that no file of the case defines">
    <author name="aloft" org="aloft"/>
    <creationDate date="2026-12-24"/>
    <description>
      A diagnostic, not part of NESC case 17. Measured from sim06's CSV (docs/verification.md,
      "Case 17 against sim06, measured"; tests/rocket.rs): beside the files' aerodynamic moment,
      sim06 flies a pitching moment equal to half the rate at which the burning stage's pitch
      inertia falls, times the pitch rate relative to the air, with the sign of that rate (it
      feeds the rotation instead of damping it). Stage 1's term ends at its burnout; stage 2's
      starts at staging and goes on after its burnout, as sim06 flies it. The inertia's rate is
      the inertia model's change over a stage's propellant (twostage_inertia.dml) times the mass
      flow T/(Isp g0), with standard gravity g0 = 9.80665 m/s2 (the propulsion model's own
      mass flow uses 9.8066; sim06's moment matches 9.80665 to 2e-8 and 9.8066 only to 5e-6).
    </description>
  </fileHeader>

  <variableDef name="stage1firing_flag" varID="stg1firing" units="nd">
    <description>Stage 1 is firing (1) or not (0)</description>
    <isInput/>
  </variableDef>
  <variableDef name="rocketHasStaged" varID="staged" units="nd">
    <description>Stage 1 has been dropped (1) or not (0)</description>
    <isInput/>
  </variableDef>
  <variableDef name="bodyAngularRate_Pitch" varID="q" units="rad_s">
    <description>Body pitch rate relative to the air mass</description>
    <isInput/>
  </variableDef>

  <variableDef name="stage1IyyFull" varID="iyy1Full" units="kgm2" initialValue="33501637.473461"/>
  <variableDef name="stage1IyyEmpty" varID="iyy1Empty" units="kgm2" initialValue="10886636.572139"/>
  <variableDef name="stage2IyyFull" varID="iyy2Full" units="kgm2" initialValue="941063.762626"/>
  <variableDef name="stage2IyyEmpty" varID="iyy2Empty" units="kgm2" initialValue="212384.868421"/>
  <variableDef name="stage1Propellant" varID="cap1" units="kg" initialValue="180000"/>
  <variableDef name="stage2Propellant" varID="cap2" units="kg" initialValue="80000"/>
  <variableDef name="stage1Thrust" varID="thrust1" units="N" initialValue="17000000"/>
  <variableDef name="stage2Thrust" varID="thrust2" units="N" initialValue="5000000"/>
  <variableDef name="stage1Isp" varID="isp1" units="s" initialValue="360"/>
  <variableDef name="stage2Isp" varID="isp2" units="s" initialValue="390"/>
  <variableDef name="standardGravity" varID="g0" units="m_s2" initialValue="9.80665"/>

  <variableDef name="stage1HalfInertiaRate" varID="k1" units="kgm2_s">
    <description>Half of stage 1's pitch-inertia rate, (Iyy full - Iyy empty) T / (Isp g0 propellant) / 2</description>
    <calculation>
      <math xmlns="http://www.w3.org/1998/Math/MathML">
        <apply><divide/>
          <apply><times/><apply><minus/><ci>iyy1Full</ci><ci>iyy1Empty</ci></apply><ci>thrust1</ci></apply>
          <apply><times/><cn>2</cn><ci>isp1</ci><ci>g0</ci><ci>cap1</ci></apply>
        </apply>
      </math>
    </calculation>
  </variableDef>
  <variableDef name="stage2HalfInertiaRate" varID="k2" units="kgm2_s">
    <description>Half of stage 2's pitch-inertia rate, (Iyy full - Iyy empty) T / (Isp g0 propellant) / 2</description>
    <calculation>
      <math xmlns="http://www.w3.org/1998/Math/MathML">
        <apply><divide/>
          <apply><times/><apply><minus/><ci>iyy2Full</ci><ci>iyy2Empty</ci></apply><ci>thrust2</ci></apply>
          <apply><times/><cn>2</cn><ci>isp2</ci><ci>g0</ci><ci>cap2</ci></apply>
        </apply>
      </math>
    </calculation>
  </variableDef>

  <variableDef name="thrustBodyMoment_Pitch" varID="moment" units="Nm">
    <description>The moment: (stage 1 firing k1 + staged k2) q</description>
    <calculation>
      <math xmlns="http://www.w3.org/1998/Math/MathML">
        <apply><times/>
          <apply><plus/>
            <apply><times/><ci>stg1firing</ci><ci>k1</ci></apply>
            <apply><times/><ci>staged</ci><ci>k2</ci></apply>
          </apply>
          <ci>q</ci>
        </apply>
      </math>
    </calculation>
    <isOutput/>
  </variableDef>
</DAVEfunc>
"#;

/// The files `inner` reads, and the twin's rate moment under [`RATE_MOMENT`].
struct WithRateMoment<F>(F);
impl<F: aloft::scenario::Files> aloft::scenario::Files for WithRateMoment<F> {
    fn read(&self, reference: &str) -> Result<String, String> {
        if reference == RATE_MOMENT {
            return Ok(SIM06_RATE_MOMENT_DML.to_string());
        }
        self.0.read(reference)
    }
}

/// Case 17 as sim06 flew it, a diagnostic and not the case: from sim06's start (reading 4b),
/// with the two departures from the files the tests above measure: the reference area of the
/// 3 m diameter (a `constants` entry of twostage_aero.dml) and the rate moment (the model
/// [`SIM06_RATE_MOMENT_DML`], read through [`WithRateMoment`]).
fn as_sim06_flew_it() -> Value {
    let mut v: Value = serde_json::from_str(aloft::cases::json("17").unwrap()).unwrap();
    sim06_start(&mut v);
    v["vehicle"]["models"][1]["constants"] = json!({ "sref": SIM06_S_M2 });
    v["vehicle"]["models"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "dml": RATE_MOMENT }));
    v
}

#[test]
fn flown_with_sim06_s_two_departures_aloft_follows_sim06_closer_than_a_tenth_of_a_percent_of_thrust_moves_it()
{
    // The twin ([`as_sim06_flew_it`]) is a diagnostic, not the case: the departures it flies
    // are read from the data it is compared with. What it shows is that the rest of the
    // physics resolves a 0.1 % model change against sim06: at each event and at 200 s, a
    // stage-1 thrust ×1.001 moves the altitude more than the twin differs from sim06.
    let models = WithRateMoment(support::models());
    let twin = recording_of(&flown(&as_sim06_flew_it(), &models));
    let mutated = recording_of(&flown(
        &as_sim06_flew_it(),
        &StageOneThrustHigh(WithRateMoment(support::models())),
    ));
    let s = sim06_recording();

    // The twin flies what the measurement found: its aerodynamic moment is the files' with
    // sim06's area, and its rate term (a moment of the vehicle's own, reported with the
    // thrust's) is k q_air.
    let c = recompute(&twin);
    let files = moment_the_files_give(&twin, &c, SIM06_S_M2);
    let (aero, term) = (
        (twin.get)("aero_bodyMoment_ftlbf_M"),
        (twin.get)("thrust_bodyMoment_ftlbf_M"),
    );
    for i in 0..twin.time.len() {
        let m = aero[i] * FT * LBF;
        assert!(
            (m - files[i]).abs() <= RECOMPUTED * m.abs() + 1e-9,
            "the twin's aerodynamic moment at {} s",
            twin.time[i]
        );
        let t = twin.time[i];
        let k = if t < burnout1() {
            half_inertia_rate(1)
        } else if t > staging() {
            half_inertia_rate(2)
        } else {
            0.0
        };
        let expected = k * c.q_air[i];
        assert!(
            (term[i] * FT * LBF - expected).abs() <= RECOMPUTED * expected.abs() + 1e-9,
            "the twin's rate term at {t} s: {} N·m, k q_air = {expected}",
            term[i] * FT * LBF
        );
    }

    let at = |r: &Recording, t: f64| {
        let i = r.time.iter().position(|&x| (x - t).abs() < 1e-6).unwrap();
        (r.get)("altitudeMsl_ft")[i]
    };
    // The samples after each event (0.1 s apart), and the end.
    let samples = [
        (burnout1() * 10.0).ceil() / 10.0,
        (staging() * 10.0).ceil() / 10.0,
        (burnout2() * 10.0).ceil() / 10.0,
        200.0,
    ];
    for t in samples {
        let (h, h_sim06, h_mutated) = (at(&twin, t), at(&s, t), at(&mutated, t));
        assert!(
            (h - h_sim06).abs() < (h_mutated - h).abs(),
            "at {t} s: the twin is {} ft from sim06, the thrust ×1.001 moves it {} ft",
            h - h_sim06,
            h_mutated - h
        );
    }
    // Neither departure alone is enough: flown with only one of them, aloft is further from
    // sim06 at 200 s than the mutation moves it.
    let moved = (at(&mutated, 200.0) - at(&twin, 200.0)).abs();
    for (only, edit) in [
        (
            "the area",
            (|v: &mut Value| {
                v["vehicle"]["models"].as_array_mut().unwrap().pop();
            }) as fn(&mut Value),
        ),
        ("the rate term", |v: &mut Value| {
            v["vehicle"]["models"][1]
                .as_object_mut()
                .unwrap()
                .remove("constants");
        }),
    ] {
        let mut v = as_sim06_flew_it();
        edit(&mut v);
        let d = (at(&recording_of(&flown(&v, &models)), 200.0) - at(&s, 200.0)).abs();
        assert!(d > moved, "with {only} alone aloft is {d} ft from sim06 at 200 s");
    }
    // The case as written, from the README's start (the report's figures), resolves the
    // mutation only to stage-1 burnout: after it the files' difference from sim06 is larger
    // than what the mutation moves.
    let as_written = aloft_recording(|_| {});
    let v: Value = serde_json::from_str(aloft::cases::json("17").unwrap()).unwrap();
    let as_written_mutated = recording_of(&flown(&v, &StageOneThrustHigh(support::models())));
    for (k, t) in samples.into_iter().enumerate() {
        let d = (at(&as_written, t) - at(&s, t)).abs();
        let moved = (at(&as_written_mutated, t) - at(&as_written, t)).abs();
        assert_eq!(
            d < moved,
            k == 0,
            "at {t} s: the files as written are {d} ft from sim06, the mutation moves them {moved} ft"
        );
    }
}

#[test]
fn a_tenth_of_a_percent_more_stage_1_thrust_moves_every_event_far_beyond_its_tolerance() {
    // docs/verification.md, case 17: at constant Isp the same propellant burns 0.1 % sooner,
    // so each event comes burnout1/1001 = 37 ms early: 3.7e4 times the 1e-6 s the burnout
    // test holds the events to.
    let v: Value = serde_json::from_str(aloft::cases::json("17").unwrap()).unwrap();
    let sim = flown(&v, &StageOneThrustHigh(support::models()));
    let early = burnout1() - burnout1() / 1.001;
    for (name, nominal) in [
        ("stage 1 burnout", burnout1()),
        ("staging", staging()),
        ("stage 2 burnout", burnout2()),
    ] {
        let t = event_time(&sim, name);
        assert!(
            (t - (nominal - early)).abs() < 1e-6,
            "{name} at {t} s, not {} s",
            nominal - early
        );
        assert!(nominal - t > 0.037, "{name} {} s early", nominal - t);
    }
}
