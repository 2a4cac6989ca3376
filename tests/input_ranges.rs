//! Vehicle inputs outside the range their DAVE-ML model declares (`minValue`/`maxValue`): a
//! model limits an input to its range as it reads it, so a value set beyond it would be flown
//! as the limit without a word. aloft refuses it wherever it is set from outside (the
//! scenario's `inputs`, events, `set_input`, a batch's controls, a trim), naming the input,
//! the value, the range and the model variable that declares it. A model that means to
//! saturate a command limits a variable it computes from it, which it then flies as limited.
#![cfg(not(target_arch = "wasm32"))]

mod support;

use aloft::sim::{Batch, Simulation};

fn f16_json() -> serde_json::Value {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/f16_throttle_step.json"),
    )
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn build(v: &serde_json::Value) -> Result<Simulation, String> {
    Simulation::from_json(&v.to_string(), &support::models()).map_err(|e| e.to_string())
}

/// NASA's F16_control declares `pilotControl_throttle` (varID throttle) 0 to 1, the stick and
/// pedal inputs −1 to 1.
const THROTTLE_RANGE: &str = "0 to 1 frac (the minValue/maxValue of F16_control.dml variable throttle)";

#[test]
fn the_model_files_ranges_are_the_vehicle_inputs_ranges() {
    let sim = build(&f16_json()).unwrap();
    let v = &sim.model().vehicle;
    let range = |name: &str| {
        let r = v.input_range(v.input_index(name).unwrap()).unwrap();
        (r.min, r.max, r.declared_in.clone())
    };
    assert_eq!(
        range("pilotControl_throttle"),
        (0.0, 1.0, "F16_control.dml variable throttle".into())
    );
    assert_eq!(
        range("pilotControl_long"),
        (-1.0, 1.0, "F16_control.dml variable longStk".into())
    );
    // An input no model limits has no range.
    assert!(v
        .input_range(v.input_index("altitudeMslCommand").unwrap())
        .is_none());
}

#[test]
fn a_scenario_input_outside_the_range_is_refused_naming_it() {
    let mut v = f16_json();
    v["vehicle"]["inputs"]["pilotControl_throttle"] = serde_json::json!(5);
    let e = build(&v).unwrap_err();
    assert!(
        e.contains(&format!(
            "vehicle.inputs.pilotControl_throttle: pilotControl_throttle = 5 frac is outside its range, {THROTTLE_RANGE}: the model would fly it as 1 frac"
        )),
        "{e}"
    );
    // The limits themselves are inside; a hair beyond is not (untrimmed: at full throttle
    // the aircraft has no level trim).
    v.as_object_mut().unwrap().remove("trim");
    for (x, ok) in [
        (1.0, true),
        (0.0, true),
        (1.0 + f64::EPSILON, false),
        (-1e-300, false),
    ] {
        v["vehicle"]["inputs"]["pilotControl_throttle"] = serde_json::json!(x);
        let built = build(&v);
        assert_eq!(built.is_ok(), ok, "throttle {x}: {built:?}");
    }
    // With a unit of the same kind, converted first: −1.2 of the stick's full travel is "-120 %"
    // only where the model's unit is a fraction.
    v["vehicle"]["inputs"]["pilotControl_throttle"] = serde_json::json!(0);
    v["vehicle"]["inputs"]["pilotControl_long"] = serde_json::json!(-1.2);
    let e = build(&v).unwrap_err();
    assert!(e.contains("vehicle.inputs.pilotControl_long: pilotControl_long = -1.2 frac is outside its range, -1 to 1 frac"), "{e}");
}

#[test]
fn an_event_that_sets_or_adds_beyond_the_range_is_refused() {
    // A `set` is known when the scenario is read: refused there.
    let mut v = f16_json();
    v["events"] = serde_json::json!([{ "at": "10 s", "set": { "pilotControl_throttle": 1.5 } }]);
    let e = build(&v).unwrap_err();
    assert!(
        e.contains(&format!("events[0].set.pilotControl_throttle: pilotControl_throttle = 1.5 frac is outside its range, {THROTTLE_RANGE}")),
        "{e}"
    );
    // What an `add` reaches is known when it happens: the run stops there, with the event
    // applied not at all (the throttle is still its last value).
    v["events"] = serde_json::json!([
        { "at": "1 s", "add": { "pilotControl_throttle": 0.6 } },
        { "at": "2 s", "add": { "pilotControl_throttle": 0.6 } }
    ]);
    let mut sim = build(&v).unwrap();
    let e = sim.run().unwrap_err().to_string();
    assert!(
        e.contains("event at t = 2 s: pilotControl_throttle = 1.2 frac is outside its range, 0 to 1 frac"),
        "{e}"
    );
    assert_eq!(sim.input("pilotControl_throttle"), Some(0.6));
    assert!(sim.time() <= 2.0, "{}", sim.time());
}

#[test]
fn set_input_beyond_the_range_changes_nothing_and_says_why() {
    let mut sim = build(&f16_json()).unwrap();
    sim.run_until(1.0).unwrap();
    let e = sim
        .set_input("pilotControl_throttle", 5.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("pilotControl_throttle = 5 frac is outside its range, {THROTTLE_RANGE}: the model would fly it as 1 frac")),
        "{e}"
    );
    assert_eq!(sim.input("pilotControl_throttle"), Some(0.0));
    sim.set_input("pilotControl_throttle", 1.0).unwrap();
    assert_eq!(sim.input("pilotControl_throttle"), Some(1.0));
    // By index, as JS's setInput and a batch reach it.
    let k = sim.model().vehicle.input_index("pilotControl_lat").unwrap();
    assert!(sim.set_input_value(k, -1.5).is_err());
    sim.set_input_value(k, -1.0).unwrap();
}

#[test]
fn a_batch_refuses_controls_beyond_the_range_before_setting_any() {
    let scenario = aloft::scenario::Scenario::from_json(&f16_json().to_string(), &support::models()).unwrap();
    let mut batch = Batch::new(scenario, 2).unwrap();
    let c = batch.control_len();
    let mut controls = vec![0.0; 2 * c];
    batch.controls(&mut controls).unwrap();
    let before = controls.clone();
    let throttle = batch
        .control_names()
        .iter()
        .position(|n| n == "pilotControl_throttle")
        .unwrap();
    controls[throttle] = 0.5; // simulation 0: fine
    controls[c + throttle] = 2.0; // simulation 1: beyond
    let e = batch.set_controls(&controls).unwrap_err().to_string();
    assert!(
        e.contains("batch controls: simulation 1: pilotControl_throttle = 2 frac is outside its range"),
        "{e}"
    );
    let mut now = vec![0.0; 2 * c];
    batch.controls(&mut now).unwrap();
    assert_eq!(now, before, "nothing set");
}

/// A DAVE-ML engine: thrust along body X, `maxThrust` × the throttle, the throttle limited as
/// the file says: `throttleInput` is declared `min`..`max` (an empty string: not declared), and
/// `clamped` is a computed variable limited to 0..1 that the thrust reads when `saturate` is set.
fn engine(min: &str, max: &str, saturate: bool) -> String {
    let attr = |name: &str, v: &str| {
        if v.is_empty() {
            String::new()
        } else {
            format!(" {name}=\"{v}\"")
        }
    };
    let read = if saturate { "clamped" } else { "throttleInput" };
    format!(
        r#"<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
<fileHeader name="engine"><author name="a" org="o"/><fileCreationDate date="2026-01-01"/></fileHeader>
<variableDef name="throttle" varID="throttleInput" units="nd"{}{}><isInput/></variableDef>
<variableDef name="maxThrust" varID="maxThrust" units="N" initialValue="1000"/>
<variableDef name="clamped" varID="clamped" units="nd" minValue="0" maxValue="1">
 <calculation><math xmlns="http://www.w3.org/1998/Math/MathML"><ci>throttleInput</ci></math></calculation></variableDef>
<variableDef name="thrustBodyForce_X" varID="fx" units="N">
 <calculation><math xmlns="http://www.w3.org/1998/Math/MathML"><apply><times/><ci>maxThrust</ci><ci>{read}</ci></apply></math></calculation>
 <isOutput/></variableDef>
</DAVEfunc>
"#,
        attr("minValue", min),
        attr("maxValue", max)
    )
}

fn engine_scenario(models: &[(&str, &str)], throttle: f64) -> serde_json::Value {
    let models: Vec<serde_json::Value> = models
        .iter()
        .map(|(name, bind)| {
            if bind.is_empty() {
                serde_json::json!({ "dml": name })
            } else {
                serde_json::json!({ "dml": name, "bind": { "throttleInput": bind } })
            }
        })
        .collect();
    serde_json::json!({
        "planet": "round_nonrotating",
        "vehicle": { "mass": "100 kg", "inertia": { "ixx": 10, "iyy": 10, "izz": 10 },
                     "models": models, "inputs": { "throttle": throttle } },
        "initial": { "latitude": 0, "longitude": 0, "altitude": "1000 m" },
        "integrator": { "method": "rk4", "step": "0.1 s" },
        "duration": "1 s", "output_step": "0.1 s",
    })
}

fn engines(files: Vec<(String, String)>, v: &serde_json::Value) -> Result<Simulation, String> {
    Simulation::from_json(&v.to_string(), &files).map_err(|e| e.to_string())
}

#[test]
fn a_model_that_limits_what_it_computes_flies_the_command_saturated() {
    // The file says "saturate": the input is unlimited, the variable computed from it is
    // limited, and the thrust reads that. Throttle 2 flies as 1: 1000 N, and F = m a.
    let files = vec![("engine.dml".to_string(), engine("", "", true))];
    let mut sim = engines(files.clone(), &engine_scenario(&[("engine.dml", "")], 2.0)).unwrap();
    assert!(sim.model().vehicle.input_range(0).is_none());
    sim.run_until(0.1).unwrap();
    let fx = sim.recorder().channel("thrustBodyForce_X_N").unwrap();
    assert_eq!(fx[0], 1000.0, "the saturated command");
    // The file says "0 to 1" of the input itself: 2 is refused.
    let files = vec![("engine.dml".to_string(), engine("0", "1", false))];
    let e = engines(files, &engine_scenario(&[("engine.dml", "")], 2.0)).unwrap_err();
    assert!(
        e.contains("vehicle.inputs.throttle: throttle = 2 is outside its range, 0 to 1 (the minValue/maxValue of engine.dml variable throttleInput)"),
        "{e}"
    );
}

#[test]
fn inputs_read_by_several_models_take_the_range_all_accept() {
    // Two engines read one throttle: one accepts up to 1, the other 0.8 and down to −0.5.
    let files = vec![
        ("a.dml".to_string(), engine("0", "1", false)),
        (
            "b.dml".to_string(),
            engine("-0.5", "0.8", false).replace("thrustBodyForce_X", "thrust2"),
        ),
    ];
    let v = engine_scenario(&[("a.dml", ""), ("b.dml", "")], 0.5);
    let sim = engines(files.clone(), &v).unwrap();
    let r = sim.model().vehicle.input_range(0).unwrap();
    assert_eq!((r.min, r.max), (0.0, 0.8));
    assert_eq!(
        r.declared_in,
        "a.dml variable throttleInput and b.dml variable throttleInput"
    );
    let e = engines(
        files.clone(),
        &engine_scenario(&[("a.dml", ""), ("b.dml", "")], 0.9),
    )
    .unwrap_err();
    assert!(e.contains("throttle = 0.9 is outside its range, 0 to 0.8"), "{e}");
    // Ranges that do not meet accept no value: refused when the vehicle is put together.
    let files = vec![
        ("a.dml".to_string(), engine("0", "1", false)),
        (
            "b.dml".to_string(),
            engine("2", "", false).replace("thrustBodyForce_X", "thrust2"),
        ),
    ];
    let e = engines(files, &v).unwrap_err();
    assert!(
        e.contains("the models' ranges of the vehicle input throttle do not meet"),
        "{e}"
    );
    // One-sided ranges are said as such.
    let files = vec![("a.dml".to_string(), engine("", "1", false))];
    let e = engines(files, &engine_scenario(&[("a.dml", "")], 3.0)).unwrap_err();
    assert!(
        e.contains("throttle = 3 is outside its range, at most 1 ("),
        "{e}"
    );
}

#[test]
fn a_range_in_another_unit_is_converted_to_the_inputs() {
    // A model input in rad, limited to 0.1 rad, read by a vehicle input first declared in deg.
    let deg = engine("", "", false).replace("units=\"nd\">\u{3c}isInput", "units=\"deg\"><isInput");
    let rad = engine("", "0.1", false)
        .replace("units=\"nd\" maxValue", "units=\"rad\" maxValue")
        .replace("thrustBodyForce_X", "thrust2");
    assert!(deg.contains("units=\"deg\"><isInput") && rad.contains("units=\"rad\" maxValue=\"0.1\""));
    let files = vec![("deg.dml".to_string(), deg), ("rad.dml".to_string(), rad)];
    let v = engine_scenario(&[("deg.dml", ""), ("rad.dml", "")], 5.0);
    let sim = engines(files.clone(), &v).unwrap();
    let r = sim.model().vehicle.input_range(0).unwrap();
    assert_eq!(r.max, 0.1 / (std::f64::consts::PI / 180.0), "0.1 rad in deg");
    let e = engines(files, &engine_scenario(&[("deg.dml", ""), ("rad.dml", "")], 6.0)).unwrap_err();
    assert!(
        e.contains("throttle = 6 deg is outside its range, at most 5.729577951308232 deg"),
        "{e}"
    );
}

#[test]
fn a_model_default_outside_its_own_range_is_a_fault_of_the_file() {
    let text = engine("0", "1", false).replace(
        "units=\"nd\" minValue=\"0\"",
        "units=\"nd\" initialValue=\"3\" minValue=\"0\"",
    );
    assert!(text.contains("initialValue=\"3\""));
    let files = vec![("engine.dml".to_string(), text)];
    let mut v = engine_scenario(&[("engine.dml", "")], 0.5);
    v["vehicle"]["inputs"] = serde_json::json!({});
    let e = engines(files.clone(), &v).unwrap_err();
    assert!(
        e.contains("vehicle.inputs: the default of throttle (engine.dml variable throttleInput): throttle = 3 is outside its range, 0 to 1"),
        "{e}"
    );
    // Given a value, the default is not used.
    assert!(engines(files, &engine_scenario(&[("engine.dml", "")], 0.5)).is_ok());
}

#[test]
fn a_negative_zero_set_on_an_input_is_kept_as_set() {
    // 0.0 and −0.0 compare equal, but a model can tell them apart (atan2(−0, −1) = −π): an
    // input set to −0.0 holds −0.0, as every other value is held as set.
    let mut sim = build(&f16_json()).unwrap();
    sim.run_until(1.0).unwrap();
    let k = sim.model().vehicle.input_index("pilotControl_lat").unwrap();
    sim.set_input_value(k, 0.0).unwrap();
    assert_eq!(
        sim.input("pilotControl_lat").map(f64::to_bits),
        Some(0.0f64.to_bits())
    );
    sim.set_input_value(k, -0.0).unwrap();
    assert_eq!(
        sim.input("pilotControl_lat").map(f64::to_bits),
        Some((-0.0f64).to_bits())
    );
    assert_eq!(
        sim.model().vehicle.input_values()[k].to_bits(),
        (-0.0f64).to_bits()
    );
}
