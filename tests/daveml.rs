//! NASA's DAVE-ML models (`All_models/` of the NESC data): every file reads, and every
//! `checkData` static shot in them passes within the tolerance the file gives.

mod support;

use support::data;

use std::path::{Path, PathBuf};

use aloft::daveml::Model;

fn models_dir() -> PathBuf {
    let dir = data::data_dir(None);
    if let Err(e) = data::check_data_dir(&dir) {
        panic!("{e}");
    }
    dir.join("All_models")
}

/// Every `.dml` file under `dir`, sorted.
fn dml_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            out.extend(dml_files(&p));
        } else if p.extension().is_some_and(|e| e == "dml") {
            out.push(p);
        }
    }
    out.sort();
    out
}

fn read(p: &Path) -> Model {
    let text = std::fs::read_to_string(p).unwrap();
    let name = p.file_name().unwrap().to_string_lossy();
    Model::parse(&text, &name).unwrap_or_else(|e| panic!("{e}"))
}

/// NASA's `orbital_sphere_inertia.dml` writes its moments of inertia as `initialValue="(2/5)π"`,
/// which is not a number: the one file of the set that is not valid DAVE-ML.
const NOT_A_NUMBER: &str = "orbital_sphere_inertia.dml";

fn is_valid(p: &Path) -> bool {
    p.file_name().is_some_and(|n| n != NOT_A_NUMBER)
}

#[test]
fn nesc_table_search_hints_change_no_value() {
    let dir = models_dir().join("F16_package/F16_S119_source");
    for f in ["F16_aero.dml", "F16_prop.dml", "F16_control.dml", "F16_gnc.dml"] {
        let m = read(&dir.join(f));
        assert_eq!(support::hinted_evaluation_is_plain(&m), 1600, "{f}");
    }
}

#[test]
fn nesc_every_dave_ml_file_reads() {
    let files = dml_files(&models_dir());
    assert!(files.len() >= 15, "{files:?}");
    for p in files.iter().filter(|p| is_valid(p)) {
        let m = read(p);
        assert!(!m.variables().is_empty(), "{}", p.display());
    }
}

#[test]
fn nesc_the_invalid_file_of_the_set_is_refused_with_its_line() {
    let p = dml_files(&models_dir())
        .into_iter()
        .find(|p| !is_valid(p))
        .unwrap();
    let e = Model::parse(&std::fs::read_to_string(&p).unwrap(), NOT_A_NUMBER).unwrap_err();
    assert_eq!(
        e.to_string(),
        "orbital_sphere_inertia.dml: line 39: initialValue=\"(2/5)π\" is not a number"
    );
}

#[test]
fn nesc_every_check_case_in_the_dave_ml_files_passes() {
    let mut shots = 0;
    let mut compared = 0;
    for p in dml_files(&models_dir()).into_iter().filter(|p| is_valid(p)) {
        let m = read(&p);
        for r in m.check_data() {
            assert!(
                r.failures.is_empty(),
                "{} shot '{}': {:#?}",
                p.display(),
                r.name,
                r.failures
            );
            shots += 1;
            compared += r.compared;
        }
    }
    println!("{shots} static shots, {compared} values");
    assert!(shots >= 25, "F16_aero has 16 shots and F16_prop 9: {shots}");
}

#[test]
fn nesc_the_check_cases_catch_a_one_digit_change_in_a_table() {
    // CX0 at el = 0, alpha = 5 deg is -0.004 (CASES.md §4); make it -0.005 and the nominal
    // shot (300 ft/s, alpha 5 deg) must fail on CX.
    let p = models_dir().join("F16_package/F16_S119_source/F16_aero.dml");
    let text = std::fs::read_to_string(p).unwrap();
    let edited = text.replacen("-.022,-.020,-.021,-.004,", "-.022,-.020,-.021,-.005,", 1);
    assert_ne!(edited, text);
    let m = Model::parse(&edited, "F16_aero.dml").unwrap();
    let nominal = m.check_data().into_iter().find(|r| r.name == "Nominal").unwrap();
    assert!(
        nominal.failures.iter().any(|f| f.contains("output cx")),
        "{nominal:?}"
    );
}
