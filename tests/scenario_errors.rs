//! Bad input gets an error that names what is wrong and where; nothing panics.

mod support;

use aloft::scenario::Scenario;
use aloft::sim::Simulation;
use aloft::Error;

use serde_json::{json, Value};

/// Case 9 as defined (its vehicle from NASA's DAVE-ML files).
fn base() -> Value {
    serde_json::from_str(aloft::cases::json("09").unwrap()).unwrap()
}

/// Case 9 with its vehicle written out as explicit mass properties and coefficients.
fn written() -> Value {
    let mut v = base();
    v["vehicle"] = json!({
        "name": "cannonball, written out",
        "mass": "1 slug",
        "inertia": { "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" },
        "aero": { "model": "constant", "reference_area": "0.1963495 ft2", "span": "0.5 ft",
                  "chord": "0.5 ft", "coefficients": { "CD": 0.1 } }
    });
    v
}

fn parse(v: &Value) -> Result<Scenario, Error> {
    Scenario::from_value(v, &support::models())
}

/// Apply `edit` to `start` and return the error message.
fn error_from(mut v: Value, edit: impl FnOnce(&mut Value)) -> String {
    edit(&mut v);
    match parse(&v) {
        Ok(_) => panic!("the edited scenario was accepted"),
        Err(e) => e.to_string(),
    }
}

/// Apply `edit` to the written-out case 9 and return the error message.
fn error_of(edit: impl FnOnce(&mut Value)) -> String {
    error_from(written(), edit)
}

#[test]
fn missing_fields_are_named() {
    let e = error_of(|v| {
        v["initial"].as_object_mut().unwrap().remove("altitude");
    });
    assert_eq!(e, "scenario: initial.altitude: required field is missing");
    let e = error_of(|v| {
        v.as_object_mut().unwrap().remove("vehicle");
    });
    assert_eq!(e, "scenario: vehicle: required field is missing");
    let e = error_of(|v| {
        v["vehicle"]["inertia"].as_object_mut().unwrap().remove("izz");
    });
    assert_eq!(e, "scenario: vehicle.inertia.izz: required field is missing");
}

#[test]
fn wrong_units_and_types_are_named() {
    let e = error_of(|v| v["initial"]["altitude"] = "30000 fts".into());
    assert!(
        e.starts_with("scenario: initial.altitude: unknown unit 'fts' for a length"),
        "{e}"
    );
    let e = error_of(|v| v["initial"]["velocity_ned"][1] = "1000 ft".into());
    assert!(
        e.starts_with("scenario: initial.velocity_ned[1]: unknown unit 'ft' for a speed"),
        "{e}"
    );
    let e = error_of(|v| v["vehicle"]["mass"] = true.into());
    assert!(e.starts_with("scenario: vehicle.mass: expected a mass"), "{e}");
    let e = error_of(|v| v["initial"]["velocity_ned"] = serde_json::json!([1, 2]));
    assert_eq!(e, "scenario: initial.velocity_ned: expected 3 values, found 2");
}

#[test]
fn typos_are_reported_with_the_accepted_fields() {
    let e = error_of(|v| {
        v["initial"]["altitud"] = "1 m".into();
    });
    assert!(
        e.starts_with("scenario: initial.altitud: unknown field (accepted here: latitude"),
        "{e}"
    );
    let e = error_of(|v| v["vehicle"]["aero"]["coefficients"]["cd"] = 0.1.into());
    assert!(
        e.contains("vehicle.aero.coefficients.cd: unknown field") && e.contains("CD"),
        "{e}"
    );
}

#[test]
fn unphysical_values_are_rejected() {
    let e = error_of(|v| v["vehicle"]["mass"] = "-1 kg".into());
    assert_eq!(e, "scenario: vehicle.mass: must be positive, got -1");
    let e = error_of(|v| v["vehicle"]["inertia"]["ixx"] = "100 slug*ft2".into());
    assert!(
        e.contains("vehicle.inertia: the moments of inertia") && e.contains("triangle inequality"),
        "{e}"
    );
    let e = error_of(|v| v["initial"]["latitude"] = "91 deg".into());
    assert!(e.starts_with("scenario: initial.latitude: 91"), "{e}");
    let e = error_of(|v| v["integrator"]["step"] = "0.03 s".into());
    assert!(
        e.contains("output_step") && e.contains("not a whole multiple"),
        "{e}"
    );
    // A duration between two RK4 steps would end the run after it.
    let e = error_of(|v| v["duration"] = "30.005 s".into());
    assert_eq!(
        e,
        "scenario: duration: 30.005 s is not a whole multiple of the RK4 step 0.01 s"
    );
    // Near a whole number of steps, but further than run() would round (it would end a step
    // late).
    let e = error_of(|v| v["duration"] = "1000.0000005 s".into());
    assert!(e.contains("is not a whole multiple of the RK4 step"), "{e}");
    let e = error_of(|v| v["duration"] = "0 s".into());
    assert_eq!(e, "scenario: duration: must be positive, got 0");
    // A duration between two output times would end the run with its end unrecorded (with
    // either integrator; RK4's step is 0.01 s here, the output step 0.1 s).
    for integrator in [
        json!({"method": "rk4", "step": "0.01 s"}),
        json!({"method": "dopri5"}),
    ] {
        let e = error_of(|v| {
            v["integrator"] = integrator.clone();
            v["duration"] = "1.05 s".into();
        });
        assert_eq!(
            e,
            "scenario: duration: 1.05 s is not a whole number of output steps of 0.1 s (the run would end between \
             two samples, its end unrecorded)"
        );
    }
    let e = error_of(|v| v["duration"] = "0.05 s".into());
    assert!(
        e.contains("0.05 s is not a whole number of output steps of 0.1 s"),
        "{e}"
    );
    let e = error_of(|v| v["planet"] = "mars".into());
    assert!(e.starts_with("scenario: planet: unknown planet 'mars'"), "{e}");
    let e = error_of(|v| v["integrator"]["method"] = "euler".into());
    assert!(
        e.starts_with("scenario: integrator.method: unknown integrator 'euler'"),
        "{e}"
    );
}

#[test]
fn values_beyond_what_a_double_or_a_wrap_can_hold_are_refused() {
    // Finite as written, infinite in SI: 1e308 slug is 1.46e309 kg.
    let e = error_of(|v| v["vehicle"]["mass"] = "1e308 slug".into());
    assert_eq!(
        e,
        "scenario: vehicle.mass: '1e308 slug' is beyond the range of a double in SI units"
    );
    // An angle so large that no digit below a turn is left: wrapping it would be arbitrary.
    let e = error_of(|v| v["initial"]["longitude"] = "1e20 deg".into());
    assert_eq!(
        e,
        "scenario: initial.longitude: 1e20 deg is outside [-360, 360] deg"
    );
    let e = error_of(|v| v["initial"]["attitude"]["yaw"] = 1e20.into());
    assert!(e.starts_with("scenario: initial.attitude.yaw: 5.7"), "{e}");
    assert!(
        e.contains("e21 deg is outside [-360, 360] deg; a bare number is SI, radians"),
        "{e}"
    );
    // Numbers in messages stay readable.
    let e = error_of(|v| v["duration"] = "1e300 s".into());
    assert_eq!(
        e,
        "scenario: output_step: 1e300 s at 0.1 s is 1.000e301 samples, more than the 1000000 a run records; raise output_step"
    );
}

#[test]
fn rates_relative_to_the_local_horizon_are_refused_exactly_at_a_pole() {
    let at_pole = |v: &mut Value| {
        v["initial"]["latitude"] = "90 deg".into();
        v["initial"]["body_rate"] = json!({"frame": "ned", "q": "1 deg/s"});
    };
    let e = error_of(at_pole);
    assert!(
        e.starts_with("scenario: initial.body_rate.frame: 'ned' is undefined at a pole"),
        "{e}"
    );
    // The same rate relative to the Earth flies, with finite body rates.
    let mut v = written();
    at_pole(&mut v);
    v["initial"]["body_rate"]["frame"] = "earth".into();
    let mut sim = Simulation::new(parse(&v).unwrap()).unwrap();
    sim.run().unwrap();
    let r = sim.recorder().channel("bodyAngularRateWrtEi_deg_s_Yaw").unwrap();
    assert!(r.iter().all(|x| x.abs() < 1.0), "{:?}", &r[..3]);
    // Near the pole (case 15 starts at 89.95 deg) the frame is defined and its rate finite:
    // the 1 deg/s pitch rate (horizontal) on the NED frame's own rate, nearly vertical there:
    // Earth rate plus the transport rate V_E tan(lat) / R of the scenario's east speed.
    v["initial"]["latitude"] = "89.95 deg".into();
    v["initial"]["body_rate"]["frame"] = "ned".into();
    let sim = Simulation::new(parse(&v).unwrap()).unwrap();
    let w = sim.rigid_body().w_b_i;
    assert!(w.is_finite(), "{w:?}");
    let v_e = sim.scenario().initial.v_ned.y;
    let vertical = v_e * (89.95 * aloft::units::DEG).tan() / aloft::earth::WGS84_A + 7.292_115e-5;
    let expected = vertical.hypot(aloft::units::DEG);
    // Within 1 % (the prime-vertical radius at the pole is 0.3 % above the equatorial one; the
    // horizontal transport and Earth rates are 0.1 % of the vertical).
    assert!(
        (w.length() - expected).abs() < 0.01 * expected,
        "{} rad/s against {expected} rad/s",
        w.length()
    );
}

/// Apply `edit` to case 9's JSON and return the error of reading it as a check-case.
fn case_error_of(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = base();
    edit(&mut v);
    match aloft::check::CaseDef::from_value(&v, &support::models()) {
        Ok(_) => panic!("the edited case was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn verification_sections_are_checked() {
    let e = case_error_of(|v| v["verification"]["channels"][0] = "altitude_ft".into());
    assert_eq!(
        e,
        "scenario: verification.channels[0]: unknown channel 'altitude_ft'"
    );
    let e = case_error_of(|v| {
        v["verification"]["exclude"] = serde_json::json!([{"tool": "02", "reason": " "}]);
    });
    assert_eq!(
        e,
        "scenario: verification.exclude[0].reason: an exclusion needs its reason written"
    );
    let e = case_error_of(|v| {
        v["verification"]["floors"] =
            serde_json::json!({"altitudeMsl_ft": {"value": 1e-12, "reason": "zero"}});
    });
    assert!(
        e.starts_with("scenario: verification.floors: hand-written floors are not accepted"),
        "{e}"
    );
    let e = case_error_of(|v| v["verification"]["files"]["Atmos_09_sim_01.csv"] = "abc".into());
    assert!(
        e.contains("verification.files.Atmos_09_sim_01.csv: 'abc' is not a SHA-256 digest"),
        "{e}"
    );
    let e = case_error_of(|v| v["verification"]["files"]["Atmos_10_sim_01.csv"] = "0".repeat(64).into());
    assert!(e.contains("is not one of case 09's NASA files"), "{e}");
    // A departure names a tool the case has files of, and says what it flies.
    let e = case_error_of(|v| {
        v["verification"]["departures"] = serde_json::json!([{"tool": "07", "what": "x"}]);
    });
    assert_eq!(
        e,
        "scenario: verification.departures[0].tool: '07' is not the tool of one of this case's files"
    );
    let e = case_error_of(|v| {
        v["verification"]["departures"] = serde_json::json!([{"tool": "01", "what": "  "}]);
    });
    assert_eq!(
        e,
        "scenario: verification.departures[0].what: a departure needs what the tool flies written"
    );
    let e = case_error_of(|v| {
        v["verification"]["departures"] = serde_json::json!([{"tool": "01", "what": "x", "patch": {}}]);
    });
    assert!(
        e.starts_with("scenario: verification.departures[0].patch: unknown field"),
        "{e}"
    );
    let e = case_error_of(|v| {
        v.as_object_mut().unwrap().remove("verification");
    });
    assert!(
        e.starts_with("scenario: verification: the scenario has no verification section"),
        "{e}"
    );
    // The simulation itself ignores the section: a case file runs as a scenario.
    assert!(parse(&base()).is_ok());
    // What runs a scenario checks a section it has, and a null one is absent (JS's
    // `{...caseScenario(id), verification: undefined}`).
    let mut v = base();
    assert!(aloft::check::check_verification_section(&v).is_ok());
    v["verification"]["channels"][0] = "altitude_ft".into();
    assert!(aloft::check::check_verification_section(&v).is_err());
    v["verification"] = serde_json::Value::Null;
    assert!(aloft::check::check_verification_section(&v).is_ok());
}

#[test]
fn duplicate_keys_are_an_error_and_a_byte_order_mark_is_not() {
    let text = aloft::cases::json("09").unwrap();
    let doubled = text.replacen(
        "\"duration\": \"30 s\",",
        "\"duration\": \"30 s\", \"duration\": \"10 s\",",
        1,
    );
    assert_ne!(doubled, text);
    let e = Scenario::from_json(&doubled, &support::models())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the key 'duration' appears twice in one object"),
        "{e}"
    );
    // Its position is given once, first.
    assert!(e.starts_with("scenario: (json): line "), "{e}");
    assert!(e.ends_with("appears twice in one object"), "{e}");
    let nested = text.replacen(
        "\"name\": \"cannonball",
        "\"name\": \"a\", \"name\": \"cannonball",
        1,
    );
    assert_ne!(nested, text);
    assert!(Scenario::from_json(&nested, &support::models())
        .unwrap_err()
        .to_string()
        .contains("'name' appears twice"));
    let bom = format!("\u{feff}{text}");
    assert!(Scenario::from_json(&bom, &support::models()).is_ok());
}

#[test]
fn json_syntax_errors_give_line_and_column() {
    let e = Scenario::from_json("{\n  \"name\": \"x\",\n  oops\n}", &aloft::scenario::NoFiles)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("scenario: (json): line 3 column 3"), "{e}");
    let e = Scenario::from_json("[1, 2]", &aloft::scenario::NoFiles)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "scenario: (top level): expected an object, found an array");
}

#[test]
fn unknown_case_lists_the_defined_ones() {
    let e = Simulation::from_case("99", &support::models()).unwrap_err();
    let known = "01, 02, 03, 04, 05, 06, 07, 08, 09, 10, 11, 12, 13p1, 13p2, 13p3, 13p4, 15, 16, 17";
    assert_eq!(
        e,
        Error::UnknownCase {
            id: "99".into(),
            known: known.into()
        }
    );
    assert_eq!(
        e.to_string(),
        format!("unknown check-case '99' (defined: {known})")
    );
}

#[test]
fn a_diverging_simulation_stops_at_its_last_good_step() {
    // A 1 g vehicle with an absurd drag coefficient overflows within one RK4 step: the run is
    // kept to the last step that was finite, says why, and refuses to go on until reset.
    let mut v = written();
    v["vehicle"]["mass"] = "0.001 kg".into();
    v["vehicle"]["aero"]["coefficients"]["CD"] = 1e200.into();
    v["integrator"]["step"] = "10 s".into();
    v["output_step"] = "10 s".into();
    let mut sim = Simulation::new(parse(&v).unwrap()).unwrap();
    let mut last = sim.clone();
    let mut failed = None;
    for _ in 0..50 {
        match sim.step() {
            Ok(()) => last = sim.clone(),
            Err(e) => {
                failed = Some(e);
                break;
            }
        }
    }
    let e = failed.expect("the run should diverge");
    assert!(e.to_string().contains("non-finite"), "{e}");
    assert_eq!(sim.time(), last.time());
    assert_eq!(sim.state_vector(), last.state_vector());
    assert_eq!(sim.recorder(), last.recorder());
    let stop = sim.stop().expect("stopped").clone();
    assert_eq!(stop.reason, aloft::sim::StopReason::NonFinite);
    assert_eq!(stop.time, sim.time());
    let again = sim.step().unwrap_err().to_string();
    assert!(
        again.contains("the run stopped at t = ") && again.contains("reset() to start again"),
        "{again}"
    );
    sim.reset();
    assert!(sim.stop().is_none());
    assert_eq!(sim.time(), 0.0);
}

#[test]
fn a_failing_adaptive_step_stops_the_run_where_it_was() {
    let mut v = written();
    v["vehicle"]["mass"] = "0.001 kg".into();
    v["vehicle"]["aero"]["coefficients"]["CD"] = 1e200.into();
    v["integrator"] = serde_json::json!({"method": "dopri5", "rtol": 1e-9, "atol": 1e-9});
    let mut sim = Simulation::new(parse(&v).unwrap()).unwrap();
    let before = sim.clone();
    let e = sim.run_until(1.0).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("simulation: Dormand–Prince: the state became non-finite in the next step; "),
        "{e}"
    );
    // It fails on its first step: the run is kept to t = 0, where it was.
    assert_eq!(sim.time(), before.time());
    assert_eq!(sim.state_vector(), before.state_vector());
    assert_eq!(sim.recorder(), before.recorder());
    assert_eq!(sim.stop().unwrap().reason, aloft::sim::StopReason::NonFinite);
    // Invalid arguments are refused before anything happens.
    assert!(sim
        .run_until(f64::NAN)
        .unwrap_err()
        .to_string()
        .contains("not finite"));
}

#[test]
fn a_run_that_fails_midway_keeps_what_it_computed() {
    // Case 3 with a violently destabilising pitch derivative: the first steps are fine,
    // then its mode is too fast for RK4's step (with 1e7 the state overflowed a few steps
    // on; that is now stopped at the first step, by the step's stability limit). The run is
    // kept to its last good step: time, state and recording all there, and the reason given.
    let text = aloft::cases::json("03").unwrap().replace(
        "\"constants\": { \"CD\": 0 }",
        "\"constants\": { \"CD\": 0, \"CMQ_DAMPING\": 1e5 }",
    );
    assert!(text.contains("1e5"));
    let mut sim = Simulation::from_json(&text, &support::models()).unwrap();
    sim.step_n(2).unwrap();
    let e = sim.run_until(30.0).unwrap_err();
    assert!(
        e.to_string()
            .contains("too large for the dynamics: the body rate of"),
        "{e}"
    );
    let t = sim.time();
    assert!(t > 0.02 && t < 30.0, "kept to t = {t}");
    assert!(sim.state_vector().iter().all(|v| v.is_finite()));
    let recorded = sim.recorder().time();
    assert!(*recorded.last().unwrap() <= t && t - recorded.last().unwrap() < 0.1);
    // The same run step by step stops at the same step.
    let mut again = Simulation::from_json(&text, &support::models()).unwrap();
    while again.step().is_ok() {}
    assert_eq!(again.time(), t);
    assert_eq!(again.state_vector(), sim.state_vector());
}

#[test]
fn run_until_refuses_to_go_back_and_accepts_staying() {
    let mut sim = Simulation::from_case("01", &support::models()).unwrap();
    sim.run_until(1.0).unwrap();
    sim.run_until(1.0).unwrap();
    sim.run_until(0.995).unwrap(); // within the current RK4 step: already there
    assert_eq!(sim.time(), 1.0);
    let e = sim.run_until(0.5).unwrap_err().to_string();
    assert!(e.contains("0.5 s is before the current time 1 s"), "{e}");
}

#[test]
fn calls_that_would_take_more_steps_than_a_run_may_are_refused() {
    // A scenario asking for more than MAX_STEPS is refused when it is built; a call asking
    // for more is refused when it is made, with nothing changed, rather than running for
    // hours. Case 01 steps at 0.01 s: 1e7 s is 1e9 steps, the limit; a little more is not.
    let mut sim = Simulation::from_case("01", &support::models()).unwrap();
    sim.set_recording(&aloft::scenario::RecordSpec::Off).unwrap();
    sim.run_until(0.5).unwrap();
    let before = sim.snapshot();
    for t in [1.0000001e7, 1e300] {
        let e = sim.run_until(t).unwrap_err().to_string();
        assert!(
            e.contains("steps from 0.5 s, more than the 1e9 a call may take"),
            "{e}"
        );
    }
    let e = sim.step_n(1_000_000_001).unwrap_err().to_string();
    assert!(
        e.contains("1000000001 steps are more than the 1e9 a call may take"),
        "{e}"
    );
    assert_eq!(sim.snapshot(), before, "refused calls change nothing");
    sim.step_n(3).unwrap();
    assert!((sim.time() - 0.53).abs() < 1e-12, "{}", sim.time());
}

#[test]
fn scenarios_that_would_record_too_much_are_refused() {
    let e = error_of(|v| v["duration"] = "1e13 s".into());
    assert!(
        e.starts_with("scenario: output_step: 10000000000000 s at 0.1 s is 1.000e14 samples"),
        "{e}"
    );
}

#[test]
fn out_of_range_roll_names_roll() {
    let e = error_of(|v| v["initial"]["attitude"]["roll"] = "400 deg".into());
    assert!(e.starts_with("scenario: initial.attitude.roll: 400"), "{e}");
}

#[test]
fn dave_ml_vehicles_name_the_model_and_variable_that_is_wrong() {
    let e = error_from(base(), |v| {
        v["vehicle"]["models"][1]["dml"] = "nesc:All_models/no_such.dml".into()
    });
    assert!(
        e.starts_with("scenario: vehicle.models[1].dml: cannot read 'nesc:All_models/no_such.dml'"),
        "{e}"
    );
    let e = error_from(base(), |v| {
        v["vehicle"]["models"][1]["constants"] = json!({"CX": 1})
    });
    assert_eq!(
        e,
        "scenario: vehicle.models[1] (cannonball_aero.dml): constants: the model has no variable 'CX'"
    );
    let e = error_from(base(), |v| {
        v["vehicle"]["inputs"] = json!({"trueAirspeed": "100 kt"})
    });
    assert!(
        e.contains(
            "vehicle.inputs.trueAirspeed: 'trueAirspeed' is a flight quantity the simulation computes"
        ),
        "{e}"
    );
    let e = error_from(base(), |v| v["vehicle"]["inputs"] = json!({"throttle": 1}));
    assert!(
        e.contains("no model input is called 'throttle' (the vehicle's inputs: none)"),
        "{e}"
    );
    // Two models that both give the mass.
    let e = error_from(base(), |v| {
        v["vehicle"]["models"] = json!([
            {"dml": "nesc:All_models/cannonball_inertia.dml"},
            {"dml": "nesc:All_models/brick_inertia.dml"},
            {"dml": "nesc:All_models/cannonball_aero.dml"}
        ]);
    });
    assert!(
        e.contains("(brick_inertia.dml): output") && e.contains("is also given by cannonball_inertia.dml"),
        "{e}"
    );
    // No mass at all.
    let e = error_from(base(), |v| {
        v["vehicle"]["models"] = json!([{"dml": "nesc:All_models/cannonball_aero.dml"}])
    });
    assert!(e.starts_with("scenario: vehicle.mass: no mass properties"), "{e}");
    // Mass both ways.
    let e = error_from(base(), |v| {
        v["vehicle"]["mass"] = "1 kg".into();
        v["vehicle"]["inertia"] = json!({"ixx": 1, "iyy": 1, "izz": 1});
    });
    assert!(e.contains("given both explicitly and by a model"), "{e}");
    // A state nothing reads, an event for an input that does not exist, a trim of nothing.
    let e = error_from(base(), |v| {
        v["vehicle"]["states"] = json!([{"name": "x", "derivative": "CD"}]);
    });
    assert!(
        e.contains("vehicle.states[0]: no model input is called 'x'"),
        "{e}"
    );
    let e = error_from(base(), |v| {
        v["events"] = json!([{"at": "1 s", "set": {"flaps": 1}}])
    });
    assert!(
        e.starts_with("scenario: events[0].set.flaps: the vehicle has no input 'flaps'"),
        "{e}"
    );
    let e = error_from(base(), |v| v["trim"] = json!({"vary": ["pitch", "throttle"]}));
    assert!(
        e.starts_with("scenario: trim.vary[1]: the vehicle has no input 'throttle'"),
        "{e}"
    );
    // A malformed model file is reported with its name and line.
    let nasa = support::models();
    let truncated = |r: &str| -> Result<String, String> {
        use aloft::scenario::Files as _;
        let text = nasa.read(r)?;
        Ok(if r.ends_with("cannonball_aero.dml") {
            text[..text.len() / 2].to_string()
        } else {
            text
        })
    };
    let e = Scenario::from_value(&base(), &truncated).unwrap_err().to_string();
    assert!(
        e.starts_with("cannonball_aero.dml: line ") && e.contains("not well-formed XML"),
        "{e}"
    );
}

#[test]
fn the_f16_vehicle_refuses_inputs_in_the_wrong_units_and_events_off_the_step() {
    let f16: Value = serde_json::from_str(aloft::cases::json("13p1").unwrap()).unwrap();
    let e = error_from(f16.clone(), |v| {
        v["vehicle"]["inputs"]["altitudeMslCommand"] = "10 kt".into()
    });
    assert!(
        e.contains("vehicle.inputs.altitudeMslCommand: '10 kt': 'kt' (a speed) cannot be converted to 'ft' (a length)"),
        "{e}"
    );
    let e = error_from(f16.clone(), |v| {
        v["vehicle"]["inputs"]
            .as_object_mut()
            .unwrap()
            .remove("autopilotOn_disc");
    });
    assert!(
        e.contains("must be given a value: autopilotOn_disc (F16_control.dml variable apOn)"),
        "{e}"
    );
    let e = error_from(f16.clone(), |v| v["events"][1]["at"] = "5.005 s".into());
    assert!(
        e.contains("events[1].at: 5.005 s is not a whole number of RK4 steps"),
        "{e}"
    );
    // An input both varied and set from the trim: the flight quantity would overwrite what
    // the solver varies, and the solver's value be reported.
    let e = error_from(f16.clone(), |v| {
        v["trim"]["vary"]
            .as_array_mut()
            .unwrap()
            .push("equivalentAirspeedCommand".into());
        v["trim"]["zero"] = json!(["u_dot", "w_dot", "q_dot", "p_dot"]);
    });
    assert!(
        e.contains("trim.set_from_trim.equivalentAirspeedCommand: 'equivalentAirspeedCommand' is also in trim.vary: an input is either varied or set from the trim, not both"),
        "{e}"
    );
    let e = error_from(f16, |v| v["trim"]["zero"] = json!(["u_dot"]));
    assert!(
        e.contains("3 quantities vary but only 1 residuals are zeroed"),
        "{e}"
    );
}

/// Run `f` on a thread and fail (rather than hang) if it takes longer than a minute.
fn within_a_minute<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(std::time::Duration::from_secs(60))
        .expect("still running after a minute: the integrator is stuck")
}

#[test]
fn dopri5_with_atol_zero_integrates_states_that_are_exactly_zero() {
    // Case 1's sphere dropped from rest: at t = 0 the Earth-relative velocity, two quaternion
    // components and the body rates relative to the Earth are exactly zero. With atol = 0
    // their error scale is zero; that must neither divide 0 by 0 nor stall.
    let mut v = written();
    v["initial"]["velocity_ned"] = json!(["0 ft/s", "0 ft/s", "0 ft/s"]);
    v["initial"]["altitude"] = "30000 ft".into();
    v["vehicle"]["aero"]["coefficients"]["CD"] = 0.into();
    let rk4 = parse(&v).unwrap();
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-12, "atol": 0});
    let dopri = parse(&v).unwrap();
    let (a, b) = within_a_minute(move || {
        let mut a = Simulation::new(rk4).unwrap();
        a.run().unwrap();
        let mut b = Simulation::new(dopri).unwrap();
        b.run().unwrap();
        (a, b)
    });
    let h = |s: &Simulation| *s.recorder().channel("altitudeMsl_ft").unwrap().last().unwrap();
    assert!((h(&a) - h(&b)).abs() < 1e-6, "{} vs {}", h(&a), h(&b));
}

#[test]
fn a_step_size_underflow_is_an_error_naming_the_time() {
    // A tolerance no step can meet (rtol at the roundoff of the state): the step shrinks
    // until it is below the time's resolution, and the run stops saying where.
    let mut v = written();
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-300, "atol": 0});
    let s = parse(&v).unwrap();
    let (e, reason) = within_a_minute(move || {
        let mut sim = Simulation::new(s).unwrap();
        let e = sim.run_until(1.0).unwrap_err().to_string();
        (e, sim.stop().map(|s| s.reason))
    });
    // The time once: where the run is kept.
    assert!(e.starts_with("simulation: Dormand–Prince: the step size "), "{e}");
    assert!(
        e.ends_with("underflowed; the run is kept to there (at t = 0 s)"),
        "{e}"
    );
    assert_eq!(
        reason,
        Some(aloft::sim::StopReason::Integrator),
        "not a non-finite state"
    );
}

#[test]
fn an_adaptive_run_that_needs_more_than_max_steps_stops_saying_so() {
    // A ball spinning at 10⁴ rad/s: its attitude turns a radian every 0.1 ms, so DOPRI5 at
    // 1e-10 takes about 2000 steps per 0.1 s output interval (its step shrinks as the rate grows).
    let mut v = written();
    v["initial"]["body_rate"] =
        json!({"frame": "inertial", "p": "10000 rad/s", "q": "0 rad/s", "r": "0 rad/s"});
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-10, "atol": 1e-10, "max_steps": 500});
    let mut sim = Simulation::new(parse(&v).unwrap()).unwrap();
    let e = sim.run().unwrap_err().to_string();
    assert!(
        e.starts_with("simulation: Dormand–Prince: it has taken ")
            && e.contains(
                "steps since t = 0 s without reaching t = 0.1 s (the scenario's integrator.max_steps is 500)"
            ),
        "{e}"
    );
    let stop = sim.stop().unwrap().clone();
    assert_eq!(stop.reason, aloft::sim::StopReason::Integrator);
    assert_eq!(stop.reason.name(), "integrator");
    assert!(
        stop.time > 0.0 && stop.time < 0.1 && sim.time() == stop.time,
        "{stop:?}"
    );
    assert!(
        sim.state_vector().iter().all(|x| x.is_finite()),
        "the last good state is kept"
    );
    // What it recorded up to there stays, and the snapshot of the stopped run restores.
    assert_eq!(sim.recorder().time(), [0.0]);
    let snap = sim.snapshot();
    let mut again = Simulation::new(parse(&v).unwrap()).unwrap();
    again.restore(&snap).unwrap();
    assert_eq!(again.stop(), sim.stop());
    // Steps that max_step alone makes necessary do not count: one output at the end of a
    // 30 s run with steps of at most 1 ms takes 30 000 steps, with max_steps 1000.
    let mut w = written();
    w["integrator"] =
        json!({"method": "dopri5", "rtol": 1e-9, "atol": 1e-9, "max_step": "1 ms", "max_steps": 1000});
    w["output_step"] = "30 s".into();
    let mut long = Simulation::new(parse(&w).unwrap()).unwrap();
    long.run().unwrap();
    assert_eq!(long.time(), 30.0);
    assert!(long.steps_taken() >= 30_000, "{}", long.steps_taken());
    // The default allows the spinning ball (100 000 steps per output).
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-10, "atol": 1e-10});
    let mut fine = Simulation::new(parse(&v).unwrap()).unwrap();
    fine.run_until(0.2).unwrap();
    for bad in [json!(0), json!(1.5), json!(2e9), json!("many")] {
        v["integrator"]["max_steps"] = bad.clone();
        let e = parse(&v).unwrap_err().to_string();
        assert!(e.contains("integrator.max_steps"), "{bad}: {e}");
    }
}

#[test]
fn there_is_no_air_below_minus_5_km() {
    let e = error_of(|v| v["initial"]["altitude"] = "-5.1 km".into());
    assert_eq!(
        e,
        "scenario: initial.altitude: -5100 m is below −5 km, where the U.S. Standard Atmosphere 1976 ends"
    );
    // Straight down from 4 km below the ellipsoid at 1000 ft/s: the run stops where the
    // height crosses −5 km (located inside the step), keeping everything before.
    let mut v = written();
    v["initial"]["altitude"] = "-4 km".into();
    v["initial"]["velocity_ned"] = json!(["0 ft/s", "0 ft/s", "1000 ft/s"]);
    let mut sim = Simulation::new(parse(&v).unwrap()).unwrap();
    let e = sim.run().unwrap_err().to_string();
    assert!(
        e.contains("below −5 km, where the U.S. Standard Atmosphere 1976 ends"),
        "{e}"
    );
    let stop = sim.stop().unwrap().clone();
    assert_eq!(stop.reason, aloft::sim::StopReason::BelowAtmosphere);
    assert!((3.0..4.0).contains(&stop.time), "{stop:?}");
    let h = *sim.recorder().channel("altitudeMsl_ft").unwrap().last().unwrap() * 0.3048;
    assert!(
        (h + 5_000.0).abs() < 1e-3,
        "the last sample is at the crossing: {h}"
    );
    assert_eq!(*sim.recorder().time().last().unwrap(), stop.time);
}

#[test]
fn a_model_that_stops_being_finite_inside_a_step_is_named() {
    // Case 9's cannonball with a drag coefficient defined only above 1300 ft/s (a piecewise
    // with no otherwise: NaN below). The launch at 1414 ft/s slows through 1300 ft/s within a
    // few seconds; a stage of that step is below it before the step's start is, so the
    // variable is found by replaying the step, and named with the stage's time.
    let (v, files) = edited_aero(drag_only_above("0.1", "1300"));
    let mut sim = Simulation::new(Scenario::from_value(&v, &files).unwrap()).unwrap();
    let e = sim.run().unwrap_err().to_string();
    let t = sim.time();
    assert!(t > 0.5 && t < 30.0, "{e}");
    assert!(
        e.contains(
            "the vehicle model is not finite at edited_aero.dml variable CD (totalCoefficientOfDrag, line"
        ) && e.contains(", in the step's stage at t = "),
        "{e}"
    );
    // The stage is inside the step after the last good state.
    let at: f64 = e
        .rsplit("stage at t = ")
        .next()
        .unwrap()
        .split(" s")
        .next()
        .unwrap()
        .parse()
        .expect(&e);
    assert!(at > t && at <= t + 0.01, "stage at {at} s, kept to {t} s: {e}");
    // Replaying changed nothing: the state is the one the run kept.
    assert!(sim.state_vector().iter().all(|x| x.is_finite()));
}

#[test]
fn a_state_that_overflows_is_not_blamed_on_a_model_variable_it_made_non_finite() {
    // Case 9's cannonball at 1 g with a drag coefficient of 1e200 above 1 ft/s (a piecewise
    // of the airspeed): the first stage's drag overflows the state, and the later stages'
    // airspeed is not finite, so the piecewise of it is not either. That is the overflow's
    // doing, not the model's: no variable is named.
    let (mut v, files) = edited_aero(drag_only_above("1e200", "1"));
    v["integrator"]["step"] = "1 s".into();
    v["output_step"] = "1 s".into();
    let mut sim = Simulation::new(Scenario::from_value(&v, &files).unwrap()).unwrap();
    let e = sim.run().unwrap_err().to_string();
    assert!(e.contains("the state became non-finite"), "{e}");
    assert!(!e.contains("the vehicle model is not finite"), "{e}");
}

/// Case 9 with NASA's cannonball_aero.dml edited by `edit` as its aerodynamics (read as
/// `edited_aero.dml`), and the files to read it with.
fn edited_aero(edit: impl Fn(&str) -> String) -> (Value, impl aloft::scenario::Files) {
    let nasa = std::fs::read_to_string(support::nesc_dir().join("All_models/cannonball_aero.dml")).unwrap();
    let edited = edit(&nasa);
    assert_ne!(edited, nasa, "the edit changed the file");
    let nasa_files = support::models();
    let files = move |r: &str| {
        if r == "edited_aero.dml" {
            Ok(edited.clone())
        } else {
            aloft::scenario::Files::read(&nasa_files, r)
        }
    };
    let mut v = base();
    v["vehicle"]["models"][1]["dml"] = "edited_aero.dml".into();
    (v, files)
}

/// The error of reading case 9 with NASA's cannonball_aero.dml edited by `edit` as its
/// aerodynamics.
fn edited_aero_error(edit: impl Fn(&str) -> String) -> String {
    let (v, files) = edited_aero(edit);
    match Scenario::from_value(&v, &files) {
        Ok(_) => panic!("the edited model was accepted"),
        Err(e) => e.to_string(),
    }
}

/// An edit of cannonball_aero.dml making its drag coefficient `cd` where the true airspeed
/// is above `above` ft/s, and nothing (a piecewise with no otherwise: NaN) elsewhere.
fn drag_only_above(cd: &'static str, above: &'static str) -> impl Fn(&str) -> String {
    move |text| {
        let math = format!(
            "<math xmlns=\"http://www.w3.org/1998/Math/MathML\"><piecewise><piece><cn>{cd}</cn>\
             <apply><gt/><ci>VT</ci><cn>{above}</cn></apply></piece></piecewise></math>"
        );
        text.replacen(
            "<variableDef name=\"totalCoefficientOfDrag\" varID=\"CD\" units=\"nd\" initialValue=\"0.1\">",
            &format!(
                "<variableDef name=\"trueAirspeed\" varID=\"VT\" units=\"ft_s\"><isInput/></variableDef>\n\
                 <variableDef name=\"totalCoefficientOfDrag\" varID=\"CD\" units=\"nd\"><calculation>{math}</calculation>"
            ),
            1,
        )
    }
}

#[test]
fn dave_ml_vehicles_that_would_fly_a_wrong_load_are_refused() {
    let first_var = "  <variableDef name=\"referenceWingArea\"";
    let before_first = |extra: &'static str| {
        move |text: &str| text.replacen(first_var, &format!("  {extra}\n{first_var}"), 1)
    };
    // A standard quantity twice in one model (the earlier under its other name): an error
    // naming both, not an index out of bounds.
    let e = edited_aero_error(before_first(
        "<variableDef name=\"referenceArea\" varID=\"S2\" units=\"ft2\" initialValue=\"1\"><isOutput/></variableDef>",
    ));
    assert!(
        e.contains("output SWING (referenceWingArea, line")
            && e.contains("is also given by S2 (referenceArea, line"),
        "{e}"
    );
    // A body X coefficient beside the drag: the force would be counted twice.
    let e = edited_aero_error(before_first(
        "<variableDef name=\"aeroBodyForceCoefficient_X\" varID=\"CX\" units=\"nd\" initialValue=\"-0.1\"><isOutput/></variableDef>",
    ));
    assert!(
        e.contains(
            "the aerodynamic force along body X is given twice, by CX (aeroBodyForceCoefficient_X, line"
        ) && e.contains("and by CL (totalCoefficientOfLift, line"),
        "{e}"
    );
    // The drag not marked as an output, and nothing else giving it: it would be zero.
    let e = edited_aero_error(|text| {
        text.replacen(
            "<description> Coefficient of Drag </description>\n    <isOutput/>",
            "<description> Coefficient of Drag </description>",
            1,
        )
    });
    assert!(
        e.contains("variable CD (totalCoefficientOfDrag, line 87) has the standard name of a quantity aloft reads, and no model gives"),
        "{e}"
    );
    // A check case of the file's own that the model fails.
    let e = edited_aero_error(|text| {
        text.replacen(
            "</DAVEfunc>",
            "<checkData><staticShot name=\"wrong\"><checkInputs/><checkOutputs><signal><varID>CD</varID>\
             <signalValue>0.2</signalValue><tol>1e-6</tol></signal></checkOutputs></staticShot></checkData>\n</DAVEfunc>",
            1,
        )
    });
    assert!(
        e.contains("edited_aero.dml: line")
            && e.contains("staticShot 'wrong' fails (output CD: got 0.1, expected 0.2"),
        "{e}"
    );
}
