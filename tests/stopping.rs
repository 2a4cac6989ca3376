//! Stop conditions: ground contact (on by default for a run that starts above the ground)
//! and channels crossing values, located inside the step to 1e-6 s or better with both
//! integrators, the final sample at the crossing, and everything before it kept.

mod support;

use aloft::scenario::{NoFiles, Scenario};
use aloft::sim::{Simulation, StopReason};
use serde_json::{json, Value};

/// NASA's cannonball (CD 0.1) written out, dropped from `height` with no velocity.
fn dropped(height: &str) -> Value {
    json!({
        "planet": "wgs84",
        "vehicle": { "mass": "1 slug", "inertia": { "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" },
                     "aero": { "model": "constant", "reference_area": "0.1963495 ft2", "span": "0.5 ft",
                               "chord": "0.5 ft", "coefficients": { "CD": 0.1 } } },
        "initial": { "latitude": "0 deg", "longitude": "0 deg", "altitude": height },
        "integrator": { "method": "rk4", "step": "0.01 s" },
        "duration": "30 s", "output_step": "0.1 s"
    })
}

fn sim(v: &Value) -> Simulation {
    Simulation::new(Scenario::from_value(v, &NoFiles).unwrap()).unwrap()
}

/// The time the height reaches 0 in a reference run of the same drop with a 100 times
/// smaller step (RK4's error then is far below what is asked of the location).
fn reference_contact(v: &Value) -> f64 {
    let mut r = v.clone();
    r["integrator"] = json!({"method": "rk4", "step": "0.0001 s"});
    r["output_step"] = "0.0001 s".into();
    let mut s = sim(&r);
    s.run().unwrap();
    s.stop().expect("the reference stops too").time
}

#[test]
fn a_sphere_dropped_from_100_ft_stops_on_the_ground() {
    let v = dropped("100 ft");
    let mut s = sim(&v);
    s.run().unwrap();
    let stop = s.stop().expect("ground contact").clone();
    assert_eq!(stop.reason, StopReason::Ground);
    assert!(stop.message.contains("ground contact"), "{}", stop.message);
    // From 30.48 m with a little drag: a bit more than √(2h/g) = 2.49 s.
    assert!(stop.time > 2.49 && stop.time < 2.6, "{}", stop.time);
    assert_eq!(s.time(), stop.time);
    let rec = s.recorder();
    assert_eq!(
        *rec.time().last().unwrap(),
        stop.time,
        "the final sample is at the contact"
    );
    let h = *rec.channel("altitudeMsl_ft").unwrap().last().unwrap();
    assert!(h.abs() < 1e-6, "height at contact {h} ft");
    // Everything before is the run as it was, on its 10 Hz grid.
    assert!(rec.time()[rec.len() - 2] < stop.time);
    assert!(
        (stop.time - reference_contact(&v)).abs() < 1e-6,
        "{} vs {}",
        stop.time,
        reference_contact(&v)
    );
    // A stopped run refuses to go on until reset.
    let e = s.step().unwrap_err().to_string();
    assert!(
        e.contains("the run stopped at t = ") && e.contains("ground contact"),
        "{e}"
    );
    s.reset();
    assert!(s.stop().is_none());
    s.run_until(1.0).unwrap();
    assert!(s.stop().is_none());
}

#[test]
fn ground_contact_is_located_on_the_dense_output_of_dormand_prince() {
    let mut v = dropped("100 ft");
    let t_ref = reference_contact(&v);
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-10, "atol": 1e-10});
    let mut s = sim(&v);
    s.run().unwrap();
    let stop = s.stop().unwrap();
    assert_eq!(stop.reason, StopReason::Ground);
    assert!((stop.time - t_ref).abs() < 1e-6, "{} vs {t_ref}", stop.time);
    let h = *s.recorder().channel("altitudeMsl_ft").unwrap().last().unwrap();
    assert!(h.abs() < 1e-5, "{h}");
}

#[test]
fn a_crossing_after_the_end_of_a_call_is_not_reported_by_it() {
    // Dormand–Prince's last step of a call may end past the call's end (here the run's
    // duration, 1.4 s, before the ground at about 1.43 s): the crossing in that step's tail
    // is not this call's to report. The run ends at its duration, and a later call finds
    // the contact where it is.
    let mut v = dropped("10 m");
    let t_ref = reference_contact(&v);
    v["duration"] = "1.4 s".into();
    v["output_step"] = "0.7 s".into();
    assert!(t_ref > 1.4 && t_ref < 1.5, "{t_ref}");
    v["integrator"] = json!({"method": "dopri5", "rtol": 1e-6, "atol": 1e-6, "initial_step": "0.5 s"});
    let mut s = sim(&v);
    s.run().unwrap();
    assert!(s.stop().is_none(), "stopped at {:?}", s.stop());
    assert_eq!(s.time(), 1.4);
    assert_eq!(*s.recorder().time().last().unwrap(), 1.4);
    s.run_until(2.0).unwrap();
    let stop = s.stop().expect("ground contact after the duration");
    assert_eq!(stop.reason, StopReason::Ground);
    assert!((stop.time - t_ref).abs() < 1e-6, "{} vs {t_ref}", stop.time);
    // The same with the caller's target as the end.
    v["duration"] = "35 s".into();
    let mut s = sim(&v);
    s.run_until(1.4).unwrap();
    assert!(
        s.stop().is_none() && s.time() == 1.4,
        "{:?} at {}",
        s.stop(),
        s.time()
    );
    s.run().unwrap();
    assert!((s.stop().unwrap().time - t_ref).abs() < 1e-6);
}

#[test]
fn an_event_that_makes_a_condition_hold_stops_the_run_at_its_time() {
    // Case 13.4 moves its lateral-deviation state by -2000 ft at t = 20 s: a condition on
    // that channel holds from the event on, and the run stops at the event's time (not at a
    // crossing located inside the next step, which the trajectory never made), with either
    // integrator.
    for method in ["rk4", "dopri5"] {
        let mut v: Value = serde_json::from_str(aloft::cases::json("13p4").unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("verification");
        v["stop"] = json!({ "when": [{ "channel": "lateralDeviationError_ft", "below": -1000 }] });
        if method == "dopri5" {
            v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
        }
        let mut s = Simulation::new(Scenario::from_value(&v, &support::models()).unwrap()).unwrap();
        s.run().unwrap();
        let stop = s.stop().unwrap_or_else(|| panic!("{method}: no stop")).clone();
        assert_eq!(stop.reason, StopReason::Condition(0), "{method}");
        assert_eq!(stop.time, 20.0, "{method}");
        assert_eq!(s.time(), 20.0, "{method}");
        let rec = s.recorder();
        assert_eq!(*rec.time().last().unwrap(), 20.0, "{method}");
        let d = rec.channel("lateralDeviationError_ft").unwrap();
        let jump = d[d.len() - 1] - d[d.len() - 2]; // from the sample 0.1 s before
        assert!(
            (jump + 2000.0).abs() < 1.0,
            "{method}: the final sample is after the jump: {jump} ft"
        );
    }
}

#[test]
fn ground_contact_can_be_switched_off_or_put_on_terrain() {
    let mut v = dropped("100 ft");
    v["stop"] = json!({"ground": false});
    let mut s = sim(&v);
    s.run_until(3.0).unwrap();
    assert!(s.stop().is_none());
    assert!(*s.recorder().channel("altitudeMsl_ft").unwrap().last().unwrap() < 0.0);
    // Terrain 20 m above the ellipsoid: contact comes earlier, at 20 m.
    v["stop"] = json!({"ground": {"elevation": "20 m"}});
    let mut s = sim(&v);
    s.run().unwrap();
    assert_eq!(s.stop().unwrap().reason, StopReason::Ground);
    let h = *s.recorder().channel("altitudeMsl_ft").unwrap().last().unwrap() * 0.3048;
    assert!((h - 20.0).abs() < 1e-6, "{h}");
    // A run that starts on the ground does not stop there by default (check-cases 9 and 10).
    let v = dropped("0 ft");
    assert!(sim(&v).scenario().stop.ground.is_none());
}

#[test]
fn a_channel_crossing_a_value_stops_the_run_and_says_which() {
    let mut v = dropped("30000 ft");
    v["stop"] = json!({"when": [
        {"channel": "trueAirspeed_nmi_h", "above": 200},
        {"channel": "altitudeMsl_ft", "below": 29000}
    ]});
    let mut s = sim(&v);
    s.run().unwrap();
    let stop = s.stop().unwrap().clone();
    // Which comes first: the airspeed passes 200 kt before the drop passes 1000 ft? Both are
    // located; the earlier wins, and the channel says so at the final sample.
    let rec = s.recorder();
    let v_kt = *rec.channel("trueAirspeed_nmi_h").unwrap().last().unwrap();
    let h = *rec.channel("altitudeMsl_ft").unwrap().last().unwrap();
    match stop.reason {
        StopReason::Condition(0) => assert!((v_kt - 200.0).abs() < 1e-6 && h > 29000.0, "{v_kt} {h}"),
        StopReason::Condition(1) => assert!((h - 29000.0).abs() < 1e-6 && v_kt < 200.0, "{v_kt} {h}"),
        other => panic!("{other:?}"),
    }
    assert!(stop.message.starts_with("stop condition "), "{}", stop.message);
}

#[test]
fn a_condition_on_a_vehicle_signal_stops_the_f16() {
    // NASA's F-16 of case 11 with 30 % of throttle added at 1 s: stop when the power lever
    // angle (an output of F16_control) passes 40 %.
    let mut v: Value = serde_json::from_str(aloft::cases::json("11").unwrap()).unwrap();
    v["events"] = json!([{ "at": "1 s", "add": { "pilotControl_throttle": 0.3 } }]);
    v["stop"] = json!({"when": [{"channel": "powerLeverAngle_pct", "above": 40}]});
    let nasa = support::models();
    let mut s = Simulation::new(Scenario::from_value(&v, &nasa).unwrap()).unwrap();
    s.run().unwrap();
    let stop = s.stop().unwrap();
    assert_eq!(stop.reason, StopReason::Condition(0));
    assert!(
        (stop.time - 1.0).abs() < 1e-9,
        "the throttle jumps at the event: {}",
        stop.time
    );
}

#[test]
fn bad_stop_conditions_name_the_field() {
    let mut v = dropped("100 ft");
    v["stop"] = json!({"when": [{"channel": "altitude_feet", "below": 0}]});
    let e = Scenario::from_value(&v, &NoFiles).unwrap_err().to_string();
    assert!(
        e.starts_with("scenario: stop.when[0].channel: 'altitude_feet' is not a channel of this vehicle (availableChannels() in JS"),
        "{e}"
    );
    v["stop"] = json!({"when": [{"channel": "mach", "below": 1, "above": 2}]});
    let e = Scenario::from_value(&v, &NoFiles).unwrap_err().to_string();
    assert!(e.contains("give exactly one of below and above"), "{e}");
    v["stop"] = json!({"ground": "yes"});
    let e = Scenario::from_value(&v, &NoFiles).unwrap_err().to_string();
    assert!(
        e.starts_with("scenario: stop.ground: expected true, false"),
        "{e}"
    );
    // A condition that holds at the start is refused: the run could not take a step.
    v["stop"] = json!({"when": [{"channel": "altitudeMsl_ft", "below": 1000}]});
    let Err(e) = Simulation::new(Scenario::from_value(&v, &NoFiles).unwrap()) else {
        panic!("a run stopped at its start was built");
    };
    let e = e.to_string();
    assert_eq!(
        e,
        "simulation: stop condition 0: altitudeMsl_ft below 1000 holds at the start, so the run \
         could not take a step: change the initial conditions or the stop conditions"
    );
    // So are initial conditions that make one hold, and the simulation is unchanged.
    v["stop"] = json!({"when": [{"channel": "altitudeMsl_ft", "below": 10}]});
    let mut s = sim(&v);
    s.run_until(1.0).unwrap();
    let (t, x) = (s.time(), s.state_vector().to_vec());
    let mut low = *s.initial_conditions();
    low.position.alt = 1.0;
    let e = s.reset_to(low).unwrap_err().to_string();
    assert!(e.contains("holds at the start"), "{e}");
    assert_eq!((s.time(), s.state_vector()), (t, &x[..]));
    s.reset();
    assert!(s.stop().is_none());
}

/// NASA's F-16 of case 11 with these events, flown by `method`.
fn f16_with_events(events: Value, method: &str) -> Simulation {
    let mut v: Value = serde_json::from_str(aloft::cases::json("11").unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("verification");
    v["events"] = events;
    if method == "dopri5" {
        v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
    }
    Simulation::new(Scenario::from_value(&v, &support::models()).unwrap()).unwrap()
}

#[test]
fn an_event_that_cannot_be_applied_stops_the_run_where_it_is() {
    // An `add` that would make an input infinite: the run stops at the event's time with the
    // state it reached, recorded, and says why; it used to return an error without stopping,
    // so that RK4 retried the event at every step (dropping their samples), Dormand–Prince
    // never got past it, and a batch counted the simulation as running.
    let events = json!([
        { "at": "0.2 s", "set": { "lateralDeviationError": "1.7e308 ft" } },
        { "at": "0.5 s", "add": { "lateralDeviationError": "1e308 ft" } }
    ]);
    for method in ["rk4", "dopri5"] {
        let mut s = f16_with_events(events.clone(), method);
        let e = s.run().unwrap_err().to_string();
        assert!(
            e.contains("event at t = 0.5 s: adding 1e308 to lateralDeviationError (1.7e308) is not finite; the run is kept to t = 0.5 s, before the event"),
            "{method}: {e}"
        );
        let stop = s.stop().unwrap_or_else(|| panic!("{method}: no stop"));
        assert_eq!(
            (stop.reason, stop.time, s.time()),
            (StopReason::NonFinite, 0.5, 0.5),
            "{method}"
        );
        assert_eq!(*s.recorder().time().last().unwrap(), 0.5, "{method}");
        assert_eq!(s.recorder().len(), 6, "{method}: the samples at 0, 0.1, …, 0.5");
        assert!(
            s.step().unwrap_err().to_string().contains("the run stopped"),
            "{method}"
        );
        // Its snapshot restores (the final sample is counted as the output at 0.5 s).
        let snap = s.snapshot();
        let mut twin = f16_with_events(events.clone(), method);
        twin.restore(&snap).unwrap_or_else(|e| panic!("{method}: {e}"));
        assert_eq!(twin.snapshot(), snap, "{method}");
        let mut b = aloft::sim::Batch::new(s.scenario().clone(), 2).unwrap();
        for _ in 0..100 {
            b.step();
        }
        assert_eq!(b.step(), 0, "{method}: both members stop at the event");
        assert_eq!(b.stop(1).unwrap().time, 0.5, "{method}");
    }
}

#[test]
fn an_rk4_event_is_applied_at_the_step_its_time_rounds_to_even_the_first() {
    // 1e-12 s is step 0 of a 0.01 s grid (within rounding of it, so accepted): the event is
    // applied at the start, before the first sample, as the later steps would judge it.
    let mut s = f16_with_events(
        json!([{ "at": "1e-12 s", "set": { "pilotControl_throttle": 0.9 } }]),
        "rk4",
    );
    assert_eq!(s.input("pilotControl_throttle").unwrap(), 0.9);
    assert_eq!(
        s.recorder().channel("pilotControl_throttle_frac").map(|c| c[0]),
        Some(0.9)
    );
    s.step().unwrap();
    s.reset();
    assert_eq!(s.input("pilotControl_throttle").unwrap(), 0.9, "after reset too");
    // Dormand–Prince applies it at its time.
    let mut s = f16_with_events(
        json!([{ "at": "1e-12 s", "set": { "pilotControl_throttle": 0.9 } }]),
        "dopri5",
    );
    assert_ne!(s.input("pilotControl_throttle").unwrap(), 0.9);
    s.step().unwrap();
    assert_eq!(s.input("pilotControl_throttle").unwrap(), 0.9);
}

#[test]
fn a_dormand_prince_step_goes_to_the_next_output_time_from_anywhere() {
    let mut v = dropped("1000 ft");
    v["integrator"] = json!({ "method": "dopri5", "rtol": 1e-9, "atol": 1e-9 });
    let mut s = sim(&v);
    // Just short of 0.4 s: the next output time is 0.4 s, not 0.5 s.
    s.run_until(0.399_999_999_95).unwrap();
    s.step().unwrap();
    assert_eq!(s.time(), 0.4);
    s.step().unwrap();
    assert_eq!(s.time(), 0.5);
}
