//! Driving a simulation from outside: the flat observation, external loads and wind,
//! restarting from other initial conditions, snapshots that continue bit for bit, and what
//! is recorded.

mod support;

use aloft::dynamics::InitialConditions;
use aloft::math::DVec3;
use aloft::scenario::{NoFiles, RecordSpec, Scenario};
use aloft::sim::{Disturbance, Simulation, OBSERVATION};
use serde_json::{json, Value};

fn cannonball() -> Value {
    let mut v: Value = serde_json::from_str(aloft::cases::json("09").unwrap()).unwrap();
    v["vehicle"] = json!({
        "mass": "1 slug", "inertia": { "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" },
        "aero": { "model": "constant", "reference_area": "0.1963495 ft2", "span": "0.5 ft", "chord": "0.5 ft",
                  "coefficients": { "CD": 0.1 } }
    });
    v.as_object_mut().unwrap().remove("verification");
    v
}

fn sim(v: &Value) -> Simulation {
    Simulation::new(Scenario::from_value(v, &NoFiles).unwrap()).unwrap()
}

#[test]
fn the_observation_is_the_state_in_its_documented_layout() {
    let mut s = sim(&cannonball());
    s.run_until(10.0).unwrap();
    let names = s.observation_names();
    assert_eq!(names.len(), OBSERVATION.len());
    let mut obs = vec![f64::NAN; names.len() + 2];
    s.observe(&mut obs).unwrap();
    assert!(obs[names.len()].is_nan(), "nothing written past the observation");
    let o = s.outputs();
    let at = |n: &str| obs[names.iter().position(|x| x == n).unwrap()];
    assert_eq!(at("time_s"), 10.0);
    // The same quantities as the outputs, to rounding (the two compute them separately).
    for (got, want) in [
        (at("latitude_rad"), o.position.lat),
        (at("longitude_rad"), o.position.lon),
        (at("roll_rad"), o.euler.z),
        (at("pitch_rad"), o.euler.y),
        (at("yaw_rad"), o.euler.x),
        (at("alpha_rad"), o.alpha),
        (at("beta_rad"), o.beta),
        (at("mach"), o.mach),
    ] {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    for (got, want) in [
        (at("altitude_m"), o.position.alt),
        (at("v_north_m_s"), o.v_ned.x),
        (at("v_east_m_s"), o.v_ned.y),
        (at("v_down_m_s"), o.v_ned.z),
        (at("airspeed_m_s"), o.airspeed),
        (at("p_rad_s"), o.w_b_e.x),
        (at("dynamic_pressure_pa"), o.qbar),
    ] {
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{got} vs {want}"
        );
    }
    // Chosen channels follow, in their recorded units.
    s.set_observation(&["altitudeMsl_ft".into(), "aero_bodyForce_lbf_X".into()])
        .unwrap();
    let mut obs = vec![0.0; s.observation_len()];
    s.observe(&mut obs).unwrap();
    assert_eq!(obs[OBSERVATION.len()], o.position.alt / 0.3048);
    assert!(s
        .observe(&mut [0.0; 3])
        .unwrap_err()
        .to_string()
        .contains("the observation has 20"));
    assert!(s.set_observation(&["nope".into()]).is_err());
    assert_eq!(
        s.observation_len(),
        OBSERVATION.len() + 2,
        "a refused choice changes nothing"
    );
}

#[test]
fn external_loads_and_wind_act_from_the_next_step() {
    // Without drag, so that the push alone changes the velocity.
    let mut v = cannonball();
    v["vehicle"]["aero"]["coefficients"]["CD"] = 0.into();
    let mut plain = sim(&v);
    let mut pushed = sim(&v);
    plain.run_until(5.0).unwrap();
    pushed.run_until(5.0).unwrap();
    assert_eq!(plain.state_vector(), pushed.state_vector());
    // 10 N along the body x axis of a 14.6 kg ball for 1 s: its inertial velocity gains
    // 0.685 m/s along that axis (which turns with the Earth, 7e-5 rad in that second: 5e-5 m/s).
    pushed
        .set_disturbance(Disturbance {
            force: DVec3::new(10.0, 0.0, 0.0),
            ..Disturbance::default()
        })
        .unwrap();
    plain.run_until(6.0).unwrap();
    pushed.run_until(6.0).unwrap();
    let gained = pushed.rigid_body().v_eci - plain.rigid_body().v_eci;
    let expected = pushed.rigid_body().q_eci_from_b * DVec3::new(10.0 / 14.593_902_937_206_362, 0.0, 0.0);
    assert!((gained - expected).length() < 1e-4, "{gained:?} vs {expected:?}");
    // A wind in place of the scenario's changes the airspeed, not the ground speed, at once.
    let before = pushed.outputs();
    pushed
        .set_disturbance(Disturbance {
            wind: Some(DVec3::new(0.0, 20.0, 0.0)),
            ..pushed.disturbance()
        })
        .unwrap();
    let now = pushed.outputs();
    assert_eq!(now.v_ned, before.v_ned);
    assert!((now.airspeed - before.airspeed).abs() > 5.0);
    assert!(pushed
        .set_disturbance(Disturbance {
            force: DVec3::new(f64::NAN, 0.0, 0.0),
            ..Disturbance::default()
        })
        .is_err());
    // reset() clears them.
    pushed.reset();
    assert_eq!(pushed.disturbance(), Disturbance::default());
}

#[test]
fn reset_to_other_initial_conditions_starts_a_new_run() {
    let v = cannonball();
    let mut s = sim(&v);
    s.run().unwrap();
    let ic = InitialConditions {
        position: aloft::earth::Geodetic {
            lat: 0.5,
            lon: 1.0,
            alt: 1000.0,
        },
        ..*s.initial_conditions()
    };
    s.reset_to(ic).unwrap();
    assert_eq!(s.time(), 0.0);
    assert_eq!(s.recorder().len(), 1);
    assert!((s.outputs().position.alt - 1000.0).abs() < 1e-6);
    // The same as a simulation built with those initial conditions.
    let mut w = v.clone();
    w["initial"]["latitude"] = 0.5.into();
    w["initial"]["longitude"] = 1.0.into();
    w["initial"]["altitude"] = 1000.0.into();
    let mut fresh = sim(&w);
    s.run().unwrap();
    fresh.run().unwrap();
    assert_eq!(s.recorder().digest(), fresh.recorder().digest());
    // The F-16 trims again from the new conditions.
    let mut f16 = Simulation::from_case("11", &support::models()).unwrap();
    let theta = f16.trim().unwrap().values[0].1;
    let mut ic = *f16.initial_conditions();
    ic.position.alt += 1500.0;
    f16.reset_to(ic).unwrap();
    let higher = f16.trim().unwrap().values[0].1;
    assert!(
        higher > theta + 0.1,
        "thinner air needs more angle of attack: {theta} -> {higher}"
    );
}

#[test]
fn a_failed_reset_to_changes_nothing() {
    // The F-16 cannot trim 900 km up: reset_to fails inside the trim, after it has set
    // inputs. The simulation must go on exactly as an untouched twin does, with either
    // integrator (Dormand–Prince carries a derivative that must still be its state's).
    for dopri in [false, true] {
        let scenario = || {
            let mut s = if dopri {
                support::with_dopri("11", 1e-9)
            } else {
                support::scenario("11")
            };
            s.duration = 6.0;
            s
        };
        let mut tried = Simulation::new(scenario()).unwrap();
        let mut twin = Simulation::new(scenario()).unwrap();
        let push = Disturbance {
            force: DVec3::new(10.0, 0.0, 0.0),
            ..Disturbance::default()
        };
        for s in [&mut tried, &mut twin] {
            s.step_n(37).unwrap();
            s.set_disturbance(push).unwrap();
            s.set_input("pilotControl_long", 0.01).unwrap();
            s.step_n(3).unwrap();
        }
        let mut ic = *tried.initial_conditions();
        ic.position.alt = 900e3;
        let e = tried.reset_to(ic).unwrap_err().to_string();
        assert!(e.contains("trim"), "{e}");
        assert_eq!(tried.time(), twin.time());
        assert_eq!(tried.recorder().len(), twin.recorder().len());
        assert_eq!(tried.disturbance(), push);
        for input in twin.inputs() {
            assert_eq!(
                tried.input(&input.name),
                twin.input(&input.name),
                "{}",
                input.name
            );
        }
        assert_eq!(tried.initial_conditions(), twin.initial_conditions());
        let same_runs = |a: &mut Simulation, b: &mut Simulation, what: &str| {
            a.run().unwrap();
            b.run().unwrap();
            assert_eq!(
                a.recorder().digest(),
                b.recorder().digest(),
                "dopri {dopri}{what}"
            );
        };
        same_runs(&mut tried, &mut twin, "");
        assert_eq!(tried.snapshot(), twin.snapshot());
        // Its start is the scenario's still.
        tried.reset();
        twin.reset();
        same_runs(&mut tried, &mut twin, ", after reset");
    }
}

#[test]
fn a_restored_snapshot_continues_bit_for_bit() {
    for (label, mut v) in [("rk4", cannonball()), ("dopri5", cannonball())] {
        if label == "dopri5" {
            v["integrator"] = json!({"method": "dopri5", "rtol": 1e-9, "atol": 1e-9});
        }
        let mut a = sim(&v);
        a.run_until(7.3).unwrap();
        a.set_disturbance(Disturbance {
            moment: DVec3::new(0.0, 0.1, 0.0),
            ..Disturbance::default()
        })
        .unwrap();
        a.run_until(8.0).unwrap();
        let snap = a.snapshot();
        let tail = |s: &Simulation| {
            let r = s.recorder();
            let k = r.time().iter().position(|&t| t > 8.0).unwrap_or(r.len());
            (
                r.time()[k..].to_vec(),
                r.channel("eulerAngle_deg_Pitch").unwrap()[k..].to_vec(),
            )
        };
        a.run().unwrap();
        let mut b = sim(&v);
        b.restore(&snap).unwrap();
        assert_eq!(b.time(), 8.0);
        assert_eq!(b.disturbance(), a_disturbance());
        b.run().unwrap();
        assert_eq!(a.state_vector(), b.state_vector(), "{label}: the final states");
        assert_eq!(tail(&a), tail(&b), "{label}: the samples after the snapshot");
        assert_eq!(b.snapshot(), a.snapshot(), "{label}");
    }
    fn a_disturbance() -> Disturbance {
        Disturbance {
            moment: DVec3::new(0.0, 0.1, 0.0),
            ..Disturbance::default()
        }
    }
}

/// That `s` refuses `bytes` with a message containing `says`, and is unchanged after.
fn refused(s: &mut Simulation, bytes: &[u8], says: &str, label: &str) {
    let before = s.snapshot();
    let e = s.restore(bytes).unwrap_err().to_string();
    assert!(e.contains(says), "{label}: {e}");
    assert_eq!(s.snapshot(), before, "{label}: a refused restore changes nothing");
}

#[test]
fn a_snapshot_restores_whatever_is_recorded_and_whenever_it_was_first_taken() {
    // What is recorded is not part of the run: a snapshot taken before or after
    // set_recording, by a simulation that records everything or nothing, or by a batch
    // member (batches record nothing), restores into any simulation of the scenario.
    let v = cannonball();
    let mut early = sim(&v);
    let _ = early.snapshot();
    let mut late = sim(&v);
    for s in [&mut early, &mut late] {
        s.set_recording(&RecordSpec::Off).unwrap();
        s.run_until(2.0).unwrap();
    }
    assert_eq!(early.snapshot(), late.snapshot());
    let mut quiet = v.clone();
    quiet["record"] = "off".into();
    let mut batch = aloft::sim::Batch::new(Scenario::from_value(&v, &NoFiles).unwrap(), 2).unwrap();
    batch.step();
    let member = batch.sim(1).snapshot();
    for (label, bytes) in [
        ("early", early.snapshot()),
        ("late", late.snapshot()),
        ("batch", member),
    ] {
        for into in [sim(&v), sim(&quiet)] {
            let mut into = into;
            into.restore(&bytes).unwrap_or_else(|e| panic!("{label}: {e}"));
        }
        batch
            .sim_mut(0)
            .restore(&bytes)
            .unwrap_or_else(|e| panic!("{label} into a batch: {e}"));
    }
    // Names are not the run either, nor how it starts (the restored state replaces that)
    // or where run() ends; the physics is.
    let mut renamed = v.clone();
    renamed["name"] = "another name".into();
    renamed["description"] = "another description".into();
    renamed["initial"]["altitude"] = "2000 ft".into();
    renamed["duration"] = "5 s".into();
    // (Case 9 starts on the ground, so without ground contact; started above it, a scenario
    // stops there unless told not to, and that is another stop condition.)
    refused(
        &mut sim(&renamed),
        &late.snapshot(),
        "not this simulation's stop conditions (",
        "higher",
    );
    renamed["stop"] = json!({"ground": false});
    let mut into = sim(&renamed);
    into.restore(&late.snapshot()).unwrap();
    assert_eq!(into.state_vector(), late.state_vector());
    assert_eq!(
        into.initial_conditions(),
        sim(&renamed).initial_conditions(),
        "its own start"
    );
    // The restored state is the first sample of the new history, as after set_recording.
    assert_eq!(into.recorder().time(), &[2.0]);
    let mut reference = sim(&v);
    reference.run_until(2.0).unwrap();
    assert_eq!(
        into.recorder().channel("altitudeMsl_ft").unwrap(),
        &reference.recorder().channel("altitudeMsl_ft").unwrap()[20..]
    );
    into.run_until(2.5).unwrap();
    assert_eq!(into.recorder().time().len(), 6);
    let mut heavier = v.clone();
    heavier["vehicle"]["mass"] = "2 slug".into();
    refused(
        &mut sim(&heavier),
        &late.snapshot(),
        "snapshot: it is of another scenario: not this simulation's vehicle (a snapshot restores \
         into a simulation with the same planet, vehicle, integrator, output step, events, stop \
         conditions)",
        "heavier",
    );
    heavier["stop"] = json!({"when": [{"channel": "mach", "above": 3}]});
    refused(
        &mut sim(&heavier),
        &late.snapshot(),
        "not this simulation's vehicle and stop conditions (",
        "heavier, stopping",
    );
}

#[test]
fn foreign_or_damaged_snapshots_are_refused_and_change_nothing() {
    let v = cannonball();
    let mut a = sim(&v);
    a.run_until(3.0).unwrap();
    let snap = a.snapshot();
    let mut b = sim(&v);
    b.run_until(1.0).unwrap();
    let before = b.snapshot();
    let refuse = |b: &mut Simulation, bytes: &[u8], says: &str| refused(b, bytes, says, "rk4");
    refuse(&mut b, b"hello", "not an aloft snapshot");
    refuse(&mut b, &snap[..snap.len() - 9], "damaged");
    let mut flipped = snap.clone();
    flipped[40] ^= 1;
    refuse(&mut b, &flipped, "damaged");
    let mut versioned = snap.clone();
    versioned[8] = 99;
    refuse(&mut b, &versioned, "format version 99");
    // Another scenario (a heavier ball).
    let mut w = v.clone();
    w["vehicle"]["mass"] = "2 slug".into();
    let other = sim(&w).snapshot();
    refuse(&mut b, &other, "another scenario");
    // Random damage never restores.
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..300 {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let mut bad = snap.clone();
        let i = (rng as usize) % bad.len();
        bad[i] = bad[i].wrapping_add(1 + (rng >> 40) as u8 % 255);
        assert!(b.restore(&bad).is_err());
    }
    assert_eq!(b.snapshot(), before);
}

/// `bytes` (a snapshot) with `patch` applied to its body and the checksum made anew: what
/// a forger, or damage the checksum cannot see, would hand `restore`.
fn resealed(bytes: &[u8], patch: impl Fn(&mut Vec<u8>)) -> Vec<u8> {
    let mut body = bytes[..bytes.len() - 8].to_vec();
    patch(&mut body);
    let mut h = aloft::sim::Fnv64::new();
    h.write(&body);
    body.extend_from_slice(&h.finish().to_le_bytes());
    body
}

fn put_f64(body: &mut [u8], at: usize, v: f64) {
    body[at..at + 8].copy_from_slice(&v.to_le_bytes());
}

#[test]
fn every_snapshot_of_a_run_restores_and_sealed_nonsense_does_not() {
    // A run that stops on a condition in the middle of a step, snapshotted at every step.
    for label in ["rk4", "dopri5"] {
        let mut v = cannonball();
        v["stop"] = json!({"when": [{"channel": "altitudeMsl_ft", "above": 5000}]});
        if label == "dopri5" {
            v["integrator"] = json!({"method": "dopri5", "rtol": 1e-9, "atol": 1e-9, "max_step": "0.5 s"});
        }
        let mut a = sim(&v);
        let mut snaps = vec![a.snapshot()];
        while a.stop().is_none() {
            if a.step().is_err() {
                break;
            }
            snaps.push(a.snapshot());
        }
        snaps.push(a.snapshot());
        assert_eq!(a.stop().map(|s| s.reason.name()), Some("condition"), "{label}");
        // A run may go on past its duration (30 s), and its snapshots restore there too.
        let mut w = cannonball();
        w["integrator"] = v["integrator"].clone();
        let mut long = sim(&w);
        long.run().unwrap();
        long.step_n(3).unwrap();
        assert!(long.time() > 30.0, "{label}");
        let past = long.snapshot();
        sim(&w).restore(&past).unwrap();
        let mut b = sim(&v);
        for (k, snap) in snaps.iter().enumerate() {
            b.restore(snap)
                .unwrap_or_else(|e| panic!("{label}: snapshot {k} of its own run: {e}"));
            assert_eq!(&b.snapshot(), snap, "{label}: snapshot {k}");
        }

        // Sealed (the checksum made anew) but not a state of this run: refused, unchanged.
        let last = snaps.last().unwrap();
        let mid = &snaps[snaps.len() / 2];
        let mut c = sim(&v);
        c.run_until(1.0).unwrap();
        let refuse = |c: &mut Simulation, bytes: &[u8], says: &str| refused(c, bytes, says, label);
        // Body offsets: after the magic, the version and a fingerprint per part, the time, the
        // step count, the next output, the next event, the pending flag, the state (u32
        // length, values).
        let time_at = 12 + 8 * aloft::sim::SNAPSHOT_PARTS.len();
        let output_at = time_at + 16;
        let state_at = time_at + 33 + 4;
        refuse(
            &mut c,
            &resealed(mid, |b| put_f64(b, time_at, f64::NAN)),
            "its time NaN s is not a time of a run",
        );
        refuse(
            &mut c,
            &resealed(mid, |b| put_f64(b, time_at, -0.5)),
            "its time -0.5 s is not a time of a run",
        );
        refuse(
            &mut c,
            &resealed(mid, |b| {
                b[output_at..output_at + 8].copy_from_slice(&u64::MAX.to_le_bytes())
            }),
            "beyond any run's",
        );
        refuse(
            &mut c,
            &resealed(mid, |b| {
                b[output_at..output_at + 8].copy_from_slice(&0u64.to_le_bytes())
            }),
            "its output count 0 is not one a run has at its time",
        );
        // Two behind at an output time without a pending sample: no run has that (the fuzz
        // target found one that restored and then made a snapshot no run could restore).
        let count = u64::from_le_bytes(mid[output_at..output_at + 8].try_into().unwrap());
        refuse(
            &mut c,
            &resealed(mid, |b| {
                b[output_at..output_at + 8].copy_from_slice(&(count - 2).to_le_bytes())
            }),
            "is not one a run has at its time",
        );
        // One behind is RK4's alone (after set_recording at a step that rounds below its
        // output time): Dormand–Prince, restored so, would record that output twice.
        if label == "dopri5" {
            refuse(
                &mut c,
                &resealed(mid, |b| {
                    b[output_at..output_at + 8].copy_from_slice(&(count - 1).to_le_bytes())
                }),
                "is not one a run has at its time",
            );
        }
        refuse(
            &mut c,
            &resealed(mid, |b| put_f64(b, state_at + 8, f64::INFINITY)),
            "its state hold a value that is not finite",
        );
        if label == "rk4" {
            refuse(
                &mut c,
                &resealed(mid, |b| put_f64(b, time_at, 1.234)),
                "is not that of step",
            );
            // A sample pending one step after an output, where none is due (the byte before
            // the state's length is the pending flag): restored, its recording would count
            // one sample too many.
            let mut one = sim(&v);
            one.run_until(1.0).unwrap();
            one.step().unwrap();
            refuse(
                &mut c,
                &resealed(&one.snapshot(), |b| b[state_at - 5] = 1),
                "where no sample is due",
            );
        }
        // The stop's condition index (u32 after its flag, time and reason code) past the list.
        let message = a.stop().unwrap().message.len();
        let integrator_len = if label == "rk4" {
            1
        } else {
            1 + 8 + 4 + 13 * 8 + 4 + (6 + 6 * 13) * 8
        };
        let index_at = last.len() - 8 - integrator_len - message - 4 - 4;
        assert_eq!(
            &last[index_at..index_at + 4],
            &0u32.to_le_bytes(),
            "{label}: the condition index"
        );
        refuse(
            &mut c,
            &resealed(last, |b| b[index_at] = 1),
            "stopped on condition 1, this scenario has 1 stop conditions",
        );
        if label == "dopri5" {
            // The integrator's time (after its flag, at the start of its part) and next step.
            let t_int_at = last.len() - 8 - integrator_len + 1;
            refuse(
                &mut c,
                &resealed(last, |b| put_f64(b, t_int_at, 1e9)),
                "integrator's time",
            );
            let h_at = t_int_at + 8 + 4 + 13 * 8 + 4 + 2 * 8;
            refuse(
                &mut c,
                &resealed(last, |b| put_f64(b, h_at, f64::NAN)),
                "integrator's value 2 is NaN",
            );
            refuse(
                &mut c,
                &resealed(last, |b| put_f64(b, h_at, -0.1)),
                "a positive next one",
            );
            // Ahead of the public time with no last step (h_old, before the next step): the
            // dense output it would interpolate back on is not one the run made.
            let mid_t_int_at = mid.len() - 8 - integrator_len + 1;
            let ahead = f64::from_le_bytes(mid[mid_t_int_at..mid_t_int_at + 8].try_into().unwrap());
            let t = f64::from_le_bytes(mid[time_at..time_at + 8].try_into().unwrap());
            assert!(
                ahead > t,
                "{label}: the integrator is ahead in the middle snapshot"
            );
            refuse(
                &mut c,
                &resealed(mid, |b| put_f64(b, mid_t_int_at + 8 + 4 + 13 * 8 + 4 + 8, 0.0)),
                "is not the one that went there over that time",
            );
        }
    }
}

#[test]
fn a_snapshot_whose_next_event_does_not_fit_its_time_is_refused() {
    // NASA's F-16 (case 11) with an event at 0.5 s: a snapshot says which events were
    // applied; one that says otherwise than its time would apply an event twice or never.
    for label in ["rk4", "dopri5"] {
        let mut v: Value = serde_json::from_str(aloft::cases::json("11").unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("verification");
        v["events"] = json!([{ "at": "0.5 s", "set": { "pilotControl_throttle": 0.3 } }]);
        if label == "dopri5" {
            v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
        }
        let new = || Simulation::new(Scenario::from_value(&v, &support::models()).unwrap()).unwrap();
        let mut a = new();
        a.run_until(0.2).unwrap();
        let before = a.snapshot();
        a.run_until(1.0).unwrap();
        let after = a.snapshot();
        let mut c = new();
        let next_event_at = 12 + 8 * aloft::sim::SNAPSHOT_PARTS.len() + 24;
        let with = |bytes: &[u8], k: u64| {
            resealed(bytes, |b| {
                b[next_event_at..next_event_at + 8].copy_from_slice(&k.to_le_bytes())
            })
        };
        assert_eq!(
            &after[next_event_at..next_event_at + 8],
            &1u64.to_le_bytes(),
            "{label}"
        );
        c.restore(&with(&after, 1)).unwrap();
        c.restore(&with(&before, 0)).unwrap();
        refused(
            &mut c,
            &with(&after, 0),
            "its next event (index 0) is not the one a run is at by its time 1 s",
            label,
        );
        refused(
            &mut c,
            &with(&before, 1),
            "its next event (index 1) is not the one a run is at by its time 0.2 s",
            label,
        );
        // An RK4 run at the event's step has applied it: a running snapshot there saying it
        // waits would apply it a step late. (Dormand–Prince may wait there, when memory ran
        // out for the output it records before applying the event.)
        let mut at = new();
        at.run_until(0.5).unwrap();
        if label == "rk4" {
            refused(
                &mut c,
                &with(&at.snapshot(), 0),
                "its next event (index 0) is not the one a run is at by its time 0.5 s",
                label,
            );
        }
        // On wasm32 the index used to be cut to 32 bits: 2^32 read as 0.
        refused(
            &mut c,
            &with(&before, 1 << 32),
            "its event index 4294967296 is past this scenario's 1 events",
            label,
        );
    }
}

#[test]
fn recording_can_be_chosen_or_switched_off() {
    let mut v = cannonball();
    v["record"] = json!({"channels": ["altitudeMsl_ft", "mach"]});
    let mut s = sim(&v);
    s.run().unwrap();
    assert_eq!(s.recorder().names(), ["time", "altitudeMsl_ft", "mach"]);
    assert_eq!(s.recorder().len(), 301);
    let full = {
        let mut f = sim(&cannonball());
        f.run().unwrap();
        f
    };
    assert_eq!(s.recorder().channel("mach"), full.recorder().channel("mach"));
    v["record"] = "off".into();
    let mut off = sim(&v);
    off.run().unwrap();
    assert!(off.recorder().is_empty() && off.recorder().names().is_empty());
    assert_eq!(off.recorder().to_csv(), "", "no header for nothing recorded");
    assert_eq!(
        off.state_vector(),
        full.state_vector(),
        "recording changes nothing of the run"
    );
    // run() past the duration says so in its own words.
    off.step().unwrap();
    let e = off.run().unwrap_err().to_string();
    assert_eq!(
        e,
        "simulation: run: the run is at 30.01 s, past its duration 30 s (step() goes on, reset() starts over)"
    );
    // From the API, from now on.
    off.reset();
    off.run_until(10.0).unwrap();
    off.set_recording(&RecordSpec::Channels(vec!["altitudeMsl_ft".into()]))
        .unwrap();
    off.run().unwrap();
    assert_eq!(off.recorder().time()[0], 10.0);
    assert_eq!(off.recorder().len(), 201);
    // The same with Dormand–Prince, which records from its dense output by the output
    // index: the sample at the switch is not recorded a second time.
    let mut w = cannonball();
    w["integrator"] = json!({"method": "dopri5", "rtol": 1e-9, "atol": 1e-9});
    let mut d = sim(&w);
    d.run_until(1.0).unwrap();
    d.set_recording(&RecordSpec::All).unwrap();
    d.run_until(1.3).unwrap();
    assert_eq!(d.recorder().time(), [1.0, 1.1, 1.2, 1.3]);
    assert!(off
        .set_recording(&RecordSpec::Channels(vec!["nope".into()]))
        .is_err());
    v["record"] = json!({"channels": ["nope"]});
    let e = Scenario::from_value(&v, &NoFiles).unwrap_err().to_string();
    assert!(
        e.starts_with("scenario: record.channels[0]: 'nope' is not a channel of this vehicle"),
        "{e}"
    );
}

#[test]
fn every_channel_is_listed_whatever_is_recorded_and_a_near_miss_is_named() {
    // NASA's F-16 with recording off: its channels are still there to observe and record.
    let mut v: Value = serde_json::from_str(aloft::cases::json("11").unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("verification");
    v["record"] = "off".into();
    let mut s = Simulation::new(Scenario::from_value(&v, &support::models()).unwrap()).unwrap();
    assert!(s.recorder().names().is_empty());
    let all = s.available_channels();
    v["record"] = "all".into();
    let recording = Simulation::new(Scenario::from_value(&v, &support::models()).unwrap()).unwrap();
    assert_eq!(
        all,
        recording.recorder().names(),
        "the channels a recording of all has"
    );
    assert!(all.iter().any(|c| c == "elevatorDeflection_deg"), "{all:?}");
    // A name without its unit, or in other letter case, is named as what was meant.
    let e = s
        .set_observation(&["elevatorDeflection".into()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("observation: 'elevatorDeflection' is not a channel of this simulation; did you mean 'elevatorDeflection_deg'? (availableChannels() in JS and available_channels() in Rust"),
        "{e}"
    );
    // A unit with an underscore (for its slash), a vector's components.
    let e = s
        .set_observation(&["trueAirspeed".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean 'trueAirspeed_nmi_h'?"), "{e}");
    let e = s.set_observation(&["eulerangle".into()]).unwrap_err().to_string();
    assert!(
        e.contains("did you mean 'eulerAngle_deg_Yaw', 'eulerAngle_deg_Pitch' or 'eulerAngle_deg_Roll'?"),
        "{e}"
    );
    let e = s
        .set_recording(&RecordSpec::Channels(vec!["MACH".into()]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("'MACH' is not a channel of this simulation; did you mean 'mach'?"),
        "{e}"
    );
    v["stop"] = json!({ "when": [{ "channel": "eulerAngle_deg", "below": 0 }] });
    let e = Scenario::from_value(&v, &support::models())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("did you mean 'eulerAngle_deg_Yaw', 'eulerAngle_deg_Pitch' or 'eulerAngle_deg_Roll'?"),
        "{e}"
    );
    let e = s
        .set_observation(&["nothing_like_it".into()])
        .unwrap_err()
        .to_string();
    assert!(!e.contains("did you mean"), "{e}");
    // Each channel once: the list's memory is bounded by the channels.
    let e = s
        .set_observation(&["mach".into(), "mach".into()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("observation: 'mach' is listed twice"), "{e}");
    s.set_observation(&["mach".into(), "elevatorDeflection_deg".into()])
        .unwrap();
    assert_eq!(s.observation_len(), aloft::sim::OBSERVATION.len() + 2);
}

#[test]
fn a_batch_steps_each_simulation_as_if_alone() {
    use aloft::sim::Batch;
    let mut v = cannonball();
    v["stop"] = json!({"when": [{"channel": "altitudeMsl_ft", "above": 4000}]});
    let scenario = Scenario::from_value(&v, &NoFiles).unwrap();
    let mut batch = Batch::new(scenario.clone(), 4).unwrap();
    assert_eq!(
        batch.control_names(),
        [
            "force_x_n",
            "force_y_n",
            "force_z_n",
            "moment_l_n_m",
            "moment_m_n_m",
            "moment_n_n_m"
        ]
    );
    let c = batch.control_len();
    let mut controls = vec![0.0; 4 * c];
    for i in 0..4 {
        controls[i * c + 2] = -5.0 * i as f64; // more lift for each (body z points down)
    }
    batch.set_controls(&controls).unwrap();
    let mut alone: Vec<Simulation> = (0..4)
        .map(|i| {
            let mut s = Simulation::new(scenario.clone()).unwrap();
            s.set_recording(&RecordSpec::Off).unwrap();
            s.set_disturbance(Disturbance {
                force: DVec3::new(0.0, 0.0, -5.0 * i as f64),
                ..Disturbance::default()
            })
            .unwrap();
            s
        })
        .collect();
    let mut obs = vec![0.0; 4 * batch.observation_len()];
    let mut flags = [0u8; 4];
    for _ in 0..3000 {
        let running = batch.step();
        for s in &mut alone {
            let _ = s.step();
        }
        batch.stopped(&mut flags).unwrap();
        assert_eq!(running, flags.iter().filter(|&&f| f == 0).count());
        if running == 0 {
            break;
        }
    }
    batch.observe(&mut obs).unwrap();
    let o = batch.observation_len();
    for (i, s) in alone.iter_mut().enumerate() {
        assert_eq!(batch.sim(i).state_vector(), s.state_vector(), "simulation {i}");
        let mut mine = vec![0.0; o];
        s.observe(&mut mine).unwrap();
        assert_eq!(&obs[i * o..(i + 1) * o], mine.as_slice());
        assert_eq!(batch.stop(i), s.stop());
    }
    // The ball pushed up most climbs fastest: every one stops on its condition, in order.
    let times: Vec<f64> = (0..4).map(|i| batch.stop(i).unwrap().time).collect();
    assert!(times.windows(2).all(|w| w[0] > w[1]), "{times:?}");
    // Per-simulation reset and snapshot.
    let snap = batch.sim(2).snapshot();
    batch.reset(2);
    assert!(batch.stop(2).is_none() && batch.sim(2).time() == 0.0);
    batch.sim_mut(2).restore(&snap).unwrap();
    assert_eq!(batch.sim(2).state_vector(), alone[2].state_vector());
    // Wrong buffers and non-finite controls are refused, naming them; nothing changes.
    assert!(batch
        .set_controls(&controls[..5])
        .unwrap_err()
        .to_string()
        .contains("expected 24 values"));
    controls[c + 3] = f64::NAN;
    let e = batch.set_controls(&controls).unwrap_err().to_string();
    assert!(
        e.contains("simulation 1, control 'moment_l_n_m' is not finite"),
        "{e}"
    );
    assert!(batch.observe(&mut obs[1..]).is_err());
    assert!(Batch::new(scenario, 0).is_err());
}

#[test]
fn time_is_kept_as_the_decimal_times_of_the_grid() {
    // RK4 at 0.1 s: 6 × 0.1 is 0.6000000000000001 in doubles; the sixth step ends at 0.6.
    let mut v = cannonball();
    v["integrator"] = json!({ "method": "rk4", "step": "0.1 s" });
    let mut s = sim(&v);
    for k in 1..=300u32 {
        s.step().unwrap();
        let decimal: f64 = format!("{}.{}", k / 10, k % 10).parse().unwrap();
        assert_eq!(s.time(), decimal, "step {k}");
    }
    // Dormand–Prince steps go from output time to output time, on the same grid.
    let mut d = cannonball();
    d["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
    let mut s = sim(&d);
    for k in 1..=300u32 {
        s.step().unwrap();
        let decimal: f64 = format!("{}.{}", k / 10, k % 10).parse().unwrap();
        assert_eq!(s.time(), decimal, "Dormand–Prince step {k}");
    }
    // Recorded times, with either integrator, are the decimal output times.
    v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
    for v in [cannonball(), v] {
        let mut s = sim(&v);
        s.run().unwrap();
        for (k, &t) in s.recorder().time().iter().enumerate() {
            let decimal: f64 = format!("{}.{}", k / 10, k % 10).parse().unwrap();
            assert_eq!(t, decimal, "sample {k}");
        }
    }
}

#[test]
fn recording_some_channels_records_them_exactly_as_recording_all() {
    // A recorder of state-only channels computes no geodetic position, air data or Euler
    // angles for its samples; what it records is bit for bit what a full recorder records,
    // and the flight is the same.
    let models = support::models();
    for integrator in [
        json!({ "method": "rk4", "step": "0.01 s" }),
        json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 }),
    ] {
        let mut full: Value = serde_json::from_str(aloft::cases::json("09").unwrap()).unwrap();
        full["integrator"] = integrator;
        full.as_object_mut().unwrap().remove("verification");
        let run = |v: &Value| {
            let mut s = Simulation::new(Scenario::from_value(v, &models).unwrap()).unwrap();
            s.run().unwrap();
            s
        };
        let all = run(&full);
        let picks: [&[&str]; 3] = [
            &[
                "eiPosition_ft_X",
                "eiPosition_ft_Y",
                "eiPosition_ft_Z",
                "eiVelocity_ft_s_Z",
                "bodyAngularRateWrtEi_deg_s_Yaw",
            ],
            &[
                "gePosition_ft_Z",
                "localGravity_ft_s2",
                "trueAirspeed_nmi_h",
                "aero_bodyForce_lbf_X",
            ],
            &["altitudeMsl_ft", "eulerAngle_deg_Pitch", "mach"],
        ];
        for pick in picks {
            let mut v = full.clone();
            v["record"] = json!({ "channels": pick });
            let some = run(&v);
            assert_eq!(some.recorder().time(), all.recorder().time());
            for name in pick {
                let (a, b) = (
                    all.recorder().channel(name).unwrap(),
                    some.recorder().channel(name).unwrap(),
                );
                assert!(
                    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{name} with {pick:?}"
                );
            }
            assert_eq!(some.state_vector(), all.state_vector());
        }
    }
}

#[test]
fn a_run_the_full_recorder_stopped_goes_on_with_a_new_recording() {
    // A ball in a low orbit (no air, ground contact off), recording one channel at every
    // step, stepped past its duration until the recorder is full.
    let mut v = cannonball();
    v["vehicle"].as_object_mut().unwrap().remove("aero");
    v["initial"] = json!({ "latitude": "0 deg", "longitude": "0 deg", "altitude": "300 km",
                           "velocity_ned": ["0 m/s", "7300 m/s", "0 m/s"] });
    v["stop"] = json!({ "ground": false });
    v["integrator"] = json!({ "method": "rk4", "step": "0.5 s" });
    v["output_step"] = "0.5 s".into();
    v["record"] = json!({ "channels": ["altitudeMsl_ft"] });
    let mut s = sim(&v);
    let max = aloft::sim::MAX_SAMPLES;
    let e = s.step_n(max as u64).unwrap_err().to_string();
    assert!(
        e.contains("the recorder is full (1000000 samples per channel)"),
        "{e}"
    );
    assert_eq!(
        s.stop().map(|s| s.reason),
        Some(aloft::sim::StopReason::RecorderFull)
    );
    assert_eq!(s.recorder().len(), max);
    let t = s.time();
    assert!(s.step().is_err(), "stopped");
    // A new recording lifts that stop (and no other): the run goes on from where it was.
    s.set_recording(&RecordSpec::Channels(vec!["altitudeMsl_ft".into()]))
        .unwrap();
    assert!(s.stop().is_none());
    s.step().unwrap();
    assert_eq!(s.recorder().time(), [t, t + 0.5]);
    // A stop condition that fires when the recorder has no room for its final sample: the
    // stop is the condition's (a new recording does not lift it), and the error says the
    // sample is lost.
    let mut w = v.clone();
    w["stop"] = json!({ "ground": false, "when": [{ "channel": "time", "above": 499_999.75 }] });
    let mut s = sim(&w);
    let e = s.step_n(max as u64).unwrap_err().to_string();
    assert!(
        e.contains("stop condition 0: time above 499999.75 (at t = 499999.75")
            && e.ends_with(
                "its final sample is not recorded: the recorder is full (1000000 samples per channel)"
            ),
        "{e}"
    );
    assert_eq!(
        s.stop().map(|s| s.reason),
        Some(aloft::sim::StopReason::Condition(0))
    );
    s.set_recording(&RecordSpec::All).unwrap();
    assert_eq!(
        s.stop().map(|s| s.reason),
        Some(aloft::sim::StopReason::Condition(0))
    );
    let mut ground = sim(&dropped_cannonball());
    ground.run().unwrap();
    assert!(ground.stop().is_some());
    ground.set_recording(&RecordSpec::All).unwrap();
    assert!(ground.stop().is_some(), "a ground contact stays a stop");
}

/// The cannonball dropped from 10 ft: it stops on the ground.
fn dropped_cannonball() -> Value {
    let mut v = cannonball();
    v["initial"] = json!({ "latitude": "0 deg", "longitude": "0 deg", "altitude": "10 ft" });
    v["stop"] = json!({ "ground": true });
    v
}

#[test]
fn a_batch_steps_n_times_as_step_does() {
    let scenario = Scenario::from_value(&cannonball(), &NoFiles).unwrap();
    let mut a = aloft::sim::Batch::new(scenario.clone(), 2).unwrap();
    let mut b = aloft::sim::Batch::new(scenario, 2).unwrap();
    assert_eq!(a.step_n(37), 2);
    for _ in 0..37 {
        b.step();
    }
    for i in 0..2 {
        assert_eq!(a.sim(i).state_vector(), b.sim(i).state_vector());
        assert_eq!(a.sim(i).time(), 0.37);
    }
    assert_eq!(a.step_n(0), 2);
    assert_eq!(a.sim(0).time(), 0.37);
}
