//! Scenario reader, structure-aware: start from a valid scenario (a check-case or an
//! example), replace values at fuzzer-chosen places with fuzzer-chosen JSON (numbers of any
//! bits, strings with or without units, wrong types, empty objects), then read it, start it
//! and take a few steps. Reaches the checks behind the syntax, which the byte-level
//! `scenario` target seldom gets past.
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use libfuzzer_sys::fuzz_target;
use serde_json::Value;

/// What an edit puts in place.
#[derive(Arbitrary, Debug)]
enum NewValue {
    Number(f64),
    Int(i64),
    Quantity(f64, u8),
    Text(String),
    Bool(bool),
    Null,
    EmptyObject,
    EmptyArray,
    Remove,
}

const UNITS: &[&str] = &[
    "ft", "m", "km", "nmi", "deg", "rad", "s", "ft/s", "m/s", "kt", "deg/s", "slug", "kg", "slug*ft2", "ft2",
    "lbf", "", "furlong",
];

/// Every place in `v` (object members and array elements), depth first.
fn places(v: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        Value::Object(m) => {
            for (k, child) in m {
                path.push(k.clone());
                out.push(path.clone());
                places(child, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                path.push(i.to_string());
                out.push(path.clone());
                places(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn edit(v: &mut Value, path: &[String], new: NewValue) {
    let (last, parents) = path.split_last().expect("a place has a path");
    let mut at = v;
    for p in parents {
        at = match at {
            Value::Object(m) => m.get_mut(p).expect("path from places()"),
            Value::Array(a) => &mut a[p.parse::<usize>().expect("index")],
            _ => return,
        };
    }
    let value = match new {
        NewValue::Number(x) => serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number),
        NewValue::Int(i) => Value::from(i),
        NewValue::Quantity(x, u) => Value::String(format!("{x} {}", UNITS[usize::from(u) % UNITS.len()])),
        NewValue::Text(s) => Value::String(s),
        NewValue::Bool(b) => Value::Bool(b),
        NewValue::Null => Value::Null,
        NewValue::EmptyObject => Value::Object(serde_json::Map::new()),
        NewValue::EmptyArray => Value::Array(Vec::new()),
        NewValue::Remove => {
            match at {
                Value::Object(m) => {
                    m.remove(last);
                }
                Value::Array(a) => {
                    let i: usize = last.parse().expect("index");
                    a.remove(i);
                }
                _ => {}
            }
            return;
        }
    };
    match at {
        Value::Object(m) => {
            m.insert(last.clone(), value);
        }
        Value::Array(a) => a[last.parse::<usize>().expect("index")] = value,
        _ => {}
    }
}

fn run(u: &mut Unstructured) -> arbitrary::Result<()> {
    let sources: Vec<&str> = aloft::cases::CASES.iter().map(|(_, text)| *text).collect();
    let mut v: Value = serde_json::from_str(sources[usize::from(u8::arbitrary(u)?) % sources.len()])
        .expect("the check-cases are valid JSON");
    // Cases that fly NASA's models need files the fuzzer does not have: swap in the
    // written-out cannonball so that the rest of the scenario is exercised.
    if v["vehicle"]["models"].as_array().is_some_and(|m| {
        m.iter()
            .any(|m| m["dml"].as_str().is_some_and(|d| d.starts_with("nesc:")))
    }) {
        v["vehicle"] = serde_json::json!({
            "mass": "1 slug",
            "inertia": { "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" },
            "aero": { "model": "constant", "reference_area": "0.1963495 ft2", "span": "0.5 ft",
                      "chord": "0.5 ft", "coefficients": { "CD": 0.1, "Cmq": -1.0 } }
        });
        if let Some(o) = v.as_object_mut() {
            o.remove("trim");
            o.remove("events");
        }
    }
    for _ in 0..u.int_in_range(1..=4)? {
        let mut all = Vec::new();
        places(&v, &mut Vec::new(), &mut all);
        if all.is_empty() {
            break;
        }
        let place = all[u.choose_index(all.len())?].clone();
        edit(&mut v, &place, NewValue::arbitrary(u)?);
    }
    let files = aloft::scenario::NoFiles;
    if let Ok(scenario) = aloft::scenario::Scenario::from_value(&v, &files) {
        if let Ok(mut sim) = aloft::sim::Simulation::new(scenario) {
            let _ = sim.step_n(3);
            let _ = sim.outputs();
            sim.reset();
        }
    }
    if let Ok(case) = aloft::check::CaseDef::from_value(&v, &files) {
        let _ = aloft::check::vet(&case.spec, &[]);
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
