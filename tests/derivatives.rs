//! Aircraft from their stability and control derivatives (`vehicle.aero.model =
//! "derivatives"`, `vehicle.thrust`): Nelson's Navion trimmed against the force balance in
//! closed form, flown, and its modes against the ones Nelson publishes; the α̇ terms (their
//! loop solved exactly, deterministically, and refused where it cannot be); a DAVE-ML engine
//! with derivative aerodynamics; and what is refused.
#![cfg(not(target_arch = "wasm32"))]

use aloft::sim::Simulation;

const FT: f64 = 0.3048;

fn navion() -> serde_json::Value {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/navion.json"),
    )
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn build(v: &serde_json::Value, files: &dyn aloft::scenario::Files) -> Result<Simulation, String> {
    Simulation::from_json(&v.to_string(), files).map_err(|e| e.to_string())
}

/// The trim's value of `name`.
fn trimmed(sim: &Simulation, name: &str) -> f64 {
    sim.trim()
        .unwrap()
        .values
        .iter()
        .find(|(n, _)| n == name)
        .unwrap()
        .1
}

#[test]
fn the_navion_trims_to_the_force_and_moment_balance_in_closed_form() {
    // On a round, non-rotating planet the balance is exact: flying level at V over a sphere of
    // radius R, lift and the thrust's lift component carry m (g − V²/R) (the centripetal part
    // is the curve of level flight), drag is the thrust's along-track part, and the pitching
    // moment is zero; the body pitches at −V/R to hold the horizon (body_rate frame ned).
    let mut v = navion();
    v["planet"] = serde_json::json!("round_nonrotating");
    let sim = build(&v, &aloft::scenario::NoFiles).unwrap();
    let trim = sim.trim().unwrap();
    assert!(trim.residual < 1e-9, "{trim:?}");
    let r = aloft::earth::ROUND_EARTH_R;
    let g = aloft::earth::WGS84_GM / (r * r);
    let m = 2750.0 * 0.45359237;
    let speed = 176.0 * FT;
    let air = aloft::atmosphere::us1976(0.0);
    let qs = 0.5 * air.density * speed * speed * 184.0 * FT * FT;
    let alpha = sim.recorder().channel("angleOfAttack_deg").unwrap()[0].to_radians();
    let de = trimmed(&sim, "elevator").to_radians();
    let throttle = trimmed(&sim, "throttle");
    let qhat = -(speed / r) * (5.7 * FT) / (2.0 * speed);
    let cl = 0.41 + 4.44 * alpha + 3.8 * qhat + 0.355 * de;
    let cd = 0.05 + 0.33 * alpha;
    let cm = -0.683 * alpha - 9.96 * qhat - 0.923 * de;
    let thrust = 600.0 * 0.45359237 * 9.80665 * throttle;
    let weight = m * (g - speed * speed / r);
    assert!(
        ((qs * cl + thrust * alpha.sin()) / weight - 1.0).abs() < 1e-9,
        "lift"
    );
    assert!((thrust * alpha.cos() / (qs * cd) - 1.0).abs() < 1e-9, "drag");
    assert!(cm.abs() < 1e-10, "pitching moment {cm}");
    // The level trim is at α near 0, Nelson's reference condition (CL0 = 0.41 is the weight's).
    assert!(
        alpha.abs() < 0.2_f64.to_radians() && de.abs() < 0.2_f64.to_radians(),
        "{alpha} {de}"
    );
}

#[test]
fn the_navion_flies_level_then_noses_up_on_the_elevator_step() {
    let mut sim = build(&navion(), &aloft::scenario::NoFiles).unwrap();
    sim.run().unwrap();
    let r = sim.recorder();
    let (h, pitch, de) = (
        r.channel("altitudeMsl_ft").unwrap(),
        r.channel("eulerAngle_deg_Pitch").unwrap(),
        r.channel("elevator_deg").unwrap(),
    );
    // Trimmed: level to a thousandth of a foot over the first 5 s.
    assert!(
        h[..=50].iter().all(|x| (x - h[0]).abs() < 1e-3),
        "{:?}",
        &h[..=50]
    );
    // 1 deg trailing edge up from 5 to 6 s: Cm_de < 0, so the nose comes up, and the aircraft
    // climbs; then the elevator is back at its trim.
    assert_eq!(de[55], de[0] - 1.0);
    assert!((de[65] - de[0]).abs() < 1e-12);
    assert!(pitch[60] > pitch[50] + 0.5, "{} {}", pitch[50], pitch[60]);
    assert!(h[150] > h[0] + 5.0, "{}", h[150]);
}

/// The modes of the linear model about the trim: `(re, |im|)` by name.
fn modes(v: &serde_json::Value) -> impl Fn(&str) -> (f64, f64) {
    let sim = build(v, &aloft::scenario::NoFiles).unwrap();
    let lin = aloft::linearize::linearize(&sim, aloft::linearize::About::Trim, None, &[]).unwrap();
    move |name: &str| {
        let m = lin
            .modes
            .iter()
            .find(|m| m.name == name)
            .unwrap_or_else(|| panic!("no {name}"));
        (m.eigenvalue.re, m.eigenvalue.im.abs())
    }
}

fn close(got: f64, nelson: f64, within: f64, what: &str) {
    assert!(
        (got / nelson - 1.0).abs() < within,
        "{what}: {got} against {nelson}"
    );
}

#[test]
fn the_navion_modes_are_nelsons() {
    // Nelson's roots (the Navion examples of chapters 4 and 5, the full equations):
    // short period −2.51 ± 2.59i, phugoid −0.017 ± 0.213i, Dutch roll −0.487 ± 2.335i, roll
    // −8.435, spiral −0.0087, printed to 2-4 digits. aloft's model is nonlinear, on the WGS-84
    // Earth, with the thrust along the body axis, and differs from his linear equations where
    // docs/vehicles.md measures it on them: his longitudinal equations leave out Zq, the lift of
    // his CLq (1.3 % of the short period's frequency, 1 % of the phugoid's); his lateral
    // example computes with Cnβ = 0.0701 where the table gives 0.071 (0.6 % of the Dutch roll's
    // frequency, 5 % of the spiral; 0.06 % of its damping); and the Dutch roll's damping moves
    // 0.27 % with the trim's α of −0.057° (the side-force equation's w₀ p), US 1976's sea-level
    // air and WGS-84's gravity against his ρ and g, and tan θ₀ in φ̇ (each measured on aloft's
    // linear model, docs/vehicles.md). Each bound is the larger of those (their sum, where
    // several act) and the digits. The file's forces act in stability axes, as his
    // derivatives do (in wind axes the Dutch roll is 2 % more damped: the next test).
    let mode = modes(&navion());
    let (re, im) = mode("short period");
    close(re, -2.51, 0.02, "short period damping");
    close(im, 2.59, 0.02, "short period frequency");
    let (re, im) = mode("phugoid");
    close(im, 0.213, 0.02, "phugoid frequency");
    close(re, -0.017, 0.1, "phugoid damping");
    let (re, im) = mode("Dutch roll");
    close(re, -0.487, 0.005, "Dutch roll damping");
    close(im, 2.335, 0.01, "Dutch roll frequency");
    close(mode("roll subsidence").0, -8.435, 0.01, "roll");
    close(mode("spiral").0, -0.0087, 0.06, "spiral");
}

#[test]
fn in_wind_axes_a_sideslip_turns_the_navion_s_drag_sideways_and_damps_its_dutch_roll_as_cy_beta_minus_cd0() {
    // docs/vehicles.md: with the forces in wind axes the body-axis side force per β is
    // (CYβ − CD0) q̄S, and Nelson's lateral equations with CYβ − CD0 = −0.564 − 0.05 for CYβ
    // give −0.498 ± 2.349i, and with CYβ −0.487 ± 2.347i (worked with the file's coefficients,
    // Cnβ = 0.071; 3 digits). The
    // longitudinal modes are those of stability axes (to 1e-9; at zero sideslip the axes are
    // one, and only the linear model's lateral perturbations tell them apart).
    let stability = modes(&navion());
    let mut v = navion();
    v["vehicle"]["aero"]["force_axes"] = serde_json::json!("wind");
    let wind = modes(&v);
    // Each within 0.4 % in damping: the 0.27 % the trim's α, the air and gravity, and tan θ₀
    // move it (measured on aloft's linear model, docs/vehicles.md: the same in both axes) and
    // the digits' 0.1 %; and within 0.1 % in frequency: the digits' 0.02 % and the air's 0.03 %.
    let (re, im) = wind("Dutch roll");
    let (re_s, im_s) = stability("Dutch roll");
    close(re, -0.498, 0.004, "Dutch roll damping in wind axes");
    close(im, 2.349, 0.001, "Dutch roll frequency in wind axes");
    close(re_s, -0.487, 0.004, "Dutch roll damping in stability axes");
    close(im_s, 2.347, 0.001, "Dutch roll frequency in stability axes");
    // And the shift between them is his: −0.011 (±0.001 of the digits).
    close(re - re_s, -0.011, 0.1, "the wind axes' extra damping");
    for name in ["short period", "phugoid"] {
        let ((a, b), (c, d)) = (wind(name), stability(name));
        close(a, c, 1e-9, name);
        close(b, d, 1e-9, name);
    }
}

#[test]
fn cm_alpha_dot_adds_half_its_m_alpha_dot_to_the_short_period_damping() {
    // The short-period approximation (Nelson ch. 4; Etkin): the roots of
    // λ² − (Zα/u0 + Mq + Mα̇) λ + (Zα Mq/u0 − Mα) = 0, so Mα̇ adds Mα̇/2 to the real part and
    // nothing to the product of the roots but what it does through Zα (none here: CLα̇ = 0).
    // Mα̇ = Cmα̇ (c̄/2u0) q̄ S c̄ / Iy. The full equations couple the short period to the speed and
    // the attitude, which the approximation leaves out; that coupling changes the shift by a
    // few percent (measured: 3 %), so within 5 %.
    let with = modes(&navion());
    let mut v = navion();
    v["vehicle"]["aero"]["Cm"]
        .as_object_mut()
        .unwrap()
        .remove("alpha_dot");
    let without = modes(&v);
    let qs = 0.5 * aloft::atmosphere::us1976(0.0).density * (176.0 * FT).powi(2) * 184.0 * FT * FT;
    let m_alpha_dot = -4.36 * (5.7 / (2.0 * 176.0)) * qs * 5.7 * FT / (3000.0 * 14.593902937206364 * FT * FT);
    let shift = with("short period").0 - without("short period").0;
    close(
        shift,
        m_alpha_dot / 2.0,
        0.05,
        "the short period's real part moved by",
    );
    // The other modes barely move: Cmα̇ acts on α̇, which the slow and lateral modes hardly have.
    close(with("Dutch roll").0, without("Dutch roll").0, 1e-6, "Dutch roll");
    close(
        with("roll subsidence").0,
        without("roll subsidence").0,
        1e-6,
        "roll",
    );
}

/// The derivative at `sim`'s current state, evaluated on a copy of its model (which then holds
/// what that evaluation took: its α̇), with the state.
fn derivative_now(sim: &Simulation) -> (aloft::dynamics::Model, Vec<f64>, Vec<f64>) {
    let mut model = sim.model().clone();
    let x = sim.state_vector().to_vec();
    let mut dx = vec![0.0; x.len()];
    model.derivative(sim.time(), &x, &mut dx);
    (model, x, dx)
}

/// α̇ of the motion at state `x` from its derivative `dx`, in calm air: `v_air_b = C_b←i (v −
/// ω_e × p)`, whose rate seen from the body is `C_b←i (a − ω_e × v) − ω_b/i × v_air_b`.
fn alpha_dot_of(model: &aloft::dynamics::Model, x: &[f64], dx: &[f64]) -> f64 {
    use aloft::math::DVec3;
    let rb = aloft::dynamics::RigidBody::from_slice(x);
    let q = rb.q_eci_from_b.normalize();
    let w_e = model.planet.shape.omega_vec();
    let a = DVec3::new(dx[3], dx[4], dx[5]);
    let v_b = q.inverse() * (rb.v_eci - w_e.cross(rb.p_eci));
    let rate = q.inverse() * (a - w_e.cross(rb.v_eci)) - rb.w_b_i.cross(v_b);
    (v_b.x * rate.z - v_b.z * rate.x) / (v_b.x * v_b.x + v_b.z * v_b.z)
}

#[test]
fn the_alpha_dot_the_loads_take_is_the_alpha_dot_of_the_motion_they_give() {
    // With a lift term too (CLα̇ = 1.7, not Nelson's: to close the loop through the force), after
    // the elevator step, where α moves fastest: the α̇ the terms took, solved inside the
    // derivative, is the α̇ of that same derivative, to rounding.
    let mut v = navion();
    v["vehicle"]["aero"]["CL"]["alpha_dot"] = serde_json::json!(1.7);
    let mut sim = build(&v, &aloft::scenario::NoFiles).unwrap();
    let mut largest = 0.0_f64;
    for t in [5.05, 5.3, 5.6, 6.2, 7.0] {
        sim.run_until(t).unwrap();
        let (model, x, dx) = derivative_now(&sim);
        let took = model.vehicle.alpha_dot();
        let motion = alpha_dot_of(&model, &x, &dx);
        assert!(
            (took - motion).abs() <= 1e-12 * took.abs().max(1e-3),
            "t = {t}: the loads took {took}, the motion has {motion}"
        );
        largest = largest.max(took.abs());
    }
    // The 1° elevator step moves α at up to 1.5°/s.
    assert!(largest > 0.02, "α moved: {largest} rad/s");
}

#[test]
fn the_alpha_dot_the_loads_take_is_the_rate_of_the_flown_alpha_in_a_wind_and_under_a_push() {
    // Independent of any formula for α̇: the α flown, differenced over a step either side, in a
    // steady wind across the track and with an external force pushing up (which the α̇ must
    // include, as it includes every contact force). RK4 at h = 1 ms: a central difference is off
    // by h² α‴/6, and α‴ ≲ ω³ Δα ≈ 3.6³ × 0.01 rad/s³ after the 1° elevator step, so by less
    // than 1e-7 rad/s (the integration's own error is smaller still): within 1e-6 rad/s.
    let mut v = navion();
    v["vehicle"]["aero"]["CL"]["alpha_dot"] = serde_json::json!(1.7);
    v["wind"] = serde_json::json!({ "model": "constant", "velocity_ned": ["15 ft/s", "30 ft/s", "0 ft/s"] });
    v["integrator"]["step"] = serde_json::json!("0.001 s");
    let mut sim = build(&v, &aloft::scenario::NoFiles).unwrap();
    sim.run_until(4.0).unwrap();
    sim.set_disturbance(aloft::sim::Disturbance {
        force: aloft::math::DVec3::new(0.0, 0.0, -600.0),
        ..Default::default()
    })
    .unwrap();
    let h = sim.step_size();
    for t in [4.2, 5.3, 6.1] {
        let alpha = |sim: &mut Simulation| sim.outputs().alpha;
        sim.run_until(t - h).unwrap();
        let before = alpha(&mut sim);
        sim.run_until(t).unwrap();
        let took = derivative_now(&sim).0.vehicle.alpha_dot();
        sim.run_until(t + h).unwrap();
        let flown = (alpha(&mut sim) - before) / (2.0 * h);
        assert!(took.abs() > 0.003, "t = {t}: α moves ({took} rad/s)");
        assert!(
            (took - flown).abs() < 1e-6,
            "t = {t}: the loads took α̇ = {took} rad/s, α was flown at {flown}"
        );
    }
}

/// Every recorded channel of a run, as bits.
fn bits(sim: &Simulation) -> Vec<Vec<u64>> {
    let r = sim.recorder();
    r.names()
        .iter()
        .map(|n| r.channel(n).unwrap().iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn alpha_dot_flights_are_bit_identical_run_again_and_from_a_snapshot() {
    let mut v = navion();
    v["vehicle"]["aero"]["CL"]["alpha_dot"] = serde_json::json!(1.7);
    v["duration"] = serde_json::json!("12 s");
    let run = || {
        let mut sim = build(&v, &aloft::scenario::NoFiles).unwrap();
        sim.run().unwrap();
        sim
    };
    let (a, b) = (run(), run());
    assert_eq!(bits(&a), bits(&b));
    // A snapshot in the middle of the elevator step, restored into a fresh simulation that has
    // flown elsewhere first: the rest of the flight is the same, bit for bit (the loop is
    // solved from the state alone, never from an α̇ of an earlier step).
    let mut first = build(&v, &aloft::scenario::NoFiles).unwrap();
    first.run_until(5.5).unwrap();
    let snapshot = first.snapshot();
    first.run().unwrap();
    let mut second = build(&v, &aloft::scenario::NoFiles).unwrap();
    second.run_until(2.0).unwrap();
    second.restore(&snapshot).unwrap();
    second.run().unwrap();
    assert_eq!(first.state_vector(), second.state_vector());
    let tail = |s: &Simulation| {
        let p = s.recorder().channel("eulerAngle_deg_Pitch").unwrap();
        p[p.len() - 60..].iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(tail(&first), tail(&second));
    assert_eq!(first.state_vector(), a.state_vector());
}

#[test]
fn alpha_dot_terms_where_there_is_no_alpha_dot_stop_the_run_saying_why() {
    // At rest in the air (a start at zero airspeed): α̇ is undefined.
    let mut v = navion();
    v.as_object_mut().unwrap().remove("trim");
    v["initial"]["velocity"]["airspeed"] = serde_json::json!("0 ft/s");
    let e = match build(&v, &aloft::scenario::NoFiles) {
        Ok(mut sim) => sim.run().unwrap_err().to_string(),
        Err(e) => e,
    };
    assert!(
        e.contains("vehicle.aero's alpha_dot terms: α̇ = (u·ẇ − w·u̇)/(u² + w²) is undefined where the airspeed in the plane of symmetry"),
        "{e}"
    );
    // A CLα̇ so negative that its lift takes away all of the mass's inertia: the loop has no
    // solution (ρ S c̄ CLα̇/4m = −1 near CLα̇ = −137 for the Navion at sea level).
    let mut v = navion();
    v.as_object_mut().unwrap().remove("trim");
    v["vehicle"]["aero"]["CL"]["alpha_dot"] = serde_json::json!(-150.0);
    let e = match build(&v, &aloft::scenario::NoFiles) {
        Ok(mut sim) => sim.run().unwrap_err().to_string(),
        Err(e) => e,
    };
    assert!(e.contains("the loop α̇ → loads → α̇ has no solution"), "{e}");
    // The trim says so too.
    let mut v = navion();
    v["vehicle"]["aero"]["CL"]["alpha_dot"] = serde_json::json!(-150.0);
    let e = build(&v, &aloft::scenario::NoFiles).unwrap_err();
    assert!(e.contains("the loop α̇ → loads → α̇ has no solution"), "{e}");
    assert!(
        e.contains("trim cannot start: its residuals at the starting point are not finite"),
        "{e}"
    );
}

/// A DAVE-ML engine: `thrustBodyForce_X` = 3000 N × `throttle` (declared 0 to 1).
const ENGINE: &str = r#"<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
<fileHeader name="engine"><author name="a" org="o"/><fileCreationDate date="2026-01-01"/></fileHeader>
<variableDef name="throttle" varID="throttle" units="nd" minValue="0" maxValue="1"><isInput/></variableDef>
<variableDef name="thrustBodyForce_X" varID="fx" units="N">
 <calculation><math xmlns="http://www.w3.org/1998/Math/MathML"><apply><times/><cn>3000</cn><ci>throttle</ci></apply></math></calculation>
 <isOutput/></variableDef>
</DAVEfunc>
"#;

#[test]
fn a_dave_ml_engine_flies_with_derivative_aerodynamics() {
    let mut v = navion();
    v["vehicle"].as_object_mut().unwrap().remove("thrust");
    v["vehicle"]["models"] = serde_json::json!([{ "dml": "engine.dml" }]);
    v["vehicle"]["inputs"] = serde_json::json!({ "throttle": 0.5 });
    v["planet"] = serde_json::json!("round_nonrotating");
    let files = vec![("engine.dml".to_string(), ENGINE.to_string())];
    let mut sim = build(&v, &files).unwrap();
    // The throttle is the DAVE-ML model's input, with its range; the trim varies it.
    let k = sim.model().vehicle.input_index("throttle").unwrap();
    let range = sim.model().vehicle.input_range(k).unwrap();
    assert_eq!(
        (range.min, range.max, range.declared_in.as_str()),
        (0.0, 1.0, "engine.dml variable throttle")
    );
    let throttle = trimmed(&sim, "throttle");
    // The same drag as with the scenario's thrust model: 3000 N × throttle is the same thrust.
    let alone = build(
        &{
            let mut n = navion();
            n["planet"] = serde_json::json!("round_nonrotating");
            n
        },
        &aloft::scenario::NoFiles,
    )
    .unwrap();
    let own = trimmed(&alone, "throttle") * 600.0 * 0.45359237 * 9.80665;
    assert!(
        (3000.0 * throttle / own - 1.0).abs() < 1e-9,
        "{} N against {own} N",
        3000.0 * throttle
    );
    sim.run_until(5.0).unwrap();
    let fx = sim.recorder().channel("thrust_bodyForce_lbf_X").unwrap();
    assert!((fx[0] * 0.45359237 * 9.80665 / (3000.0 * throttle) - 1.0).abs() < 1e-12);
    let h = sim.recorder().channel("altitudeMsl_ft").unwrap();
    assert!(h.iter().all(|x| (x - h[0]).abs() < 1e-3), "level");
    // Beyond the range the model declares, refused as any input.
    assert!(sim.set_input("throttle", 1.5).is_err());
}

#[test]
fn controls_are_inputs_in_degrees_within_their_limits() {
    let mut sim = build(&navion(), &aloft::scenario::NoFiles).unwrap();
    let v = &sim.model().vehicle;
    let k = v.input_index("elevator").unwrap();
    assert_eq!(v.inputs()[k].units, "deg");
    let r = v.input_range(k).unwrap();
    assert_eq!((r.min, r.max), (-25.0, 25.0));
    let e = sim.set_input("elevator", 30.0).unwrap_err().to_string();
    assert!(
        e.contains("elevator = 30 deg is outside its range, -25 to 25 deg (the minValue/maxValue of vehicle.aero.controls.elevator)"),
        "{e}"
    );
    sim.set_input("aileron", -20.0).unwrap();
}

#[test]
fn what_the_model_cannot_fly_is_refused_naming_the_field() {
    for (edit, says) in [
        (
            serde_json::json!({ "CL": { "flaps": 0.3 } }),
            "vehicle.aero.CL.flaps: 'flaps' is neither a variable nor a control (accepted here: 0, alpha, alpha2, beta, p, q, r, alpha_dot, aileron, elevator, rudder)",
        ),
        (
            serde_json::json!({ "Cn": { "beta_dot": 0.1 } }),
            "vehicle.aero.Cn.beta_dot: 'beta_dot' is neither a variable nor a control",
        ),
        (serde_json::json!({ "CL": { "CL2": 0.1 } }), "vehicle.aero.CL.CL2: 'CL2' is neither"),
        (
            serde_json::json!({ "controls": { "flaps": { "min": "40 deg", "max": "0 deg" } } }),
            "vehicle.aero.controls.flaps.min: 40 deg is above max, 0 deg",
        ),
        (serde_json::json!({ "span": "0 ft" }), "vehicle.aero.span: must be positive"),
        (serde_json::json!({ "CX": {} }), "vehicle.aero.CX: unknown field"),
        (
            serde_json::json!({ "force_axes": "body" }),
            "vehicle.aero.force_axes: 'body' is not one of \"wind\" (the default) or \"stability\"",
        ),
        (
            serde_json::json!({ "force_axes": 1 }),
            "vehicle.aero.force_axes: expected a string, found a number",
        ),
    ] {
        let mut v = navion();
        for (k, x) in edit.as_object().unwrap() {
            match (v["vehicle"]["aero"].get_mut(k), x) {
                (Some(serde_json::Value::Object(o)), serde_json::Value::Object(add)) if k != "controls" => {
                    o.extend(add.clone());
                }
                _ => v["vehicle"]["aero"][k] = x.clone(),
            }
        }
        let e = build(&v, &aloft::scenario::NoFiles).unwrap_err();
        assert!(e.contains(says), "{edit}: {e}");
    }
    let mut v = navion();
    v["vehicle"]["thrust"]["direction"] = serde_json::json!([0, 0, 0]);
    let e = build(&v, &aloft::scenario::NoFiles).unwrap_err();
    assert!(e.contains("vehicle.thrust.direction: must not be zero"), "{e}");
}

#[test]
fn flaps_and_a_drag_polar_act_as_written() {
    // A flap control with CL and CD terms, and the drag as a polar CD0 + K CL²: trimmed at 10
    // deg of flap, the drag the thrust balances is the polar's at the trimmed CL.
    let mut v = navion();
    v["planet"] = serde_json::json!("round_nonrotating");
    let aero = &mut v["vehicle"]["aero"];
    aero["controls"]["flaps"] = serde_json::json!({ "min": "0 deg", "max": "40 deg", "initial": "10 deg" });
    aero["CL"]["flaps"] = serde_json::json!(0.5);
    aero["CD"] = serde_json::json!({ "0": 0.035, "CL2": 0.09, "flaps": 0.1 });
    let sim = build(&v, &aloft::scenario::NoFiles).unwrap();
    assert!(sim.trim().unwrap().residual < 1e-9);
    let alpha = sim.recorder().channel("angleOfAttack_deg").unwrap()[0].to_radians();
    let de = trimmed(&sim, "elevator").to_radians();
    let df = 10_f64.to_radians();
    let r = aloft::earth::ROUND_EARTH_R;
    let speed = 176.0 * FT;
    let qhat = -(speed / r) * (5.7 * FT) / (2.0 * speed);
    let cl = 0.41 + 4.44 * alpha + 3.8 * qhat + 0.355 * de + 0.5 * df;
    let cd = 0.035 + 0.09 * cl * cl + 0.1 * df;
    let qs = 0.5 * aloft::atmosphere::us1976(0.0).density * speed * speed * 184.0 * FT * FT;
    let thrust = 600.0 * 0.45359237 * 9.80665 * trimmed(&sim, "throttle");
    assert!((thrust * alpha.cos() / (qs * cd) - 1.0).abs() < 1e-9);
    // More lift at the same speed: the flaps trim the nose lower than without them.
    assert!(alpha < -0.015, "{alpha}");
    assert_eq!(sim.recorder().channel("flaps_deg").unwrap()[0], 10.0);
}
