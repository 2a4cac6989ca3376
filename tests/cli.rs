//! The `aloft` command line: its exact interface, exit codes and messages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn aloft(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_aloft"))
        .args(args)
        .env("ALOFT_NESC_DATA", nasa())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the aloft binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// The NASA data folder the other tests use.
fn nasa() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(std::env::var("ALOFT_NESC_DATA").unwrap_or_else(|_| "../shared/nesc".to_string()))
}

/// A fresh temporary folder under the target directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn verify_json_is_one_object_with_the_documented_fields() {
    let o = aloft(&["verify", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(
        text.trim().lines().count(),
        1,
        "exactly one JSON object on stdout"
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = v["cases"].as_array().unwrap();
    let ids: Vec<&str> = cases.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["01", "02", "03", "04", "05", "06", "07", "08", "09", "10"]);
    for c in cases {
        let status = c["status"].as_str().unwrap();
        let id = c["id"].as_str().unwrap();
        let folder = aloft::check::case_scenario(id)
            .unwrap()
            .verification
            .unwrap()
            .folder;
        let has_data = nasa().join("Atmospheric_checkcases").join(folder).is_dir();
        assert_eq!(status, if has_data { "pass" } else { "no-data" }, "case {id}");
        for ch in c["channels"].as_array().unwrap() {
            for key in [
                "name",
                "distance",
                "diameter",
                "floor",
                "max_err",
                "t_max_err",
                "envelope",
                "rmse_avg",
                "pass",
            ] {
                assert!(ch.get(key).is_some(), "channel without '{key}': {ch}");
            }
            assert!(ch["pass"].as_bool().unwrap());
        }
    }
}

#[test]
fn verify_table_ends_with_a_summary_line() {
    let o = aloft(&["verify", "--case", "01"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    assert!(text.contains("Case 01 - Dropped sphere, no drag: PASS"), "{text}");
    assert!(text.contains("altitudeMsl_ft"));
    let last = text.trim_end().lines().last().unwrap();
    assert!(
        last.starts_with("VERIFIED: 1 cases: 1 pass, 0 fail, 0 no data; 36/36 channels pass"),
        "{last}"
    );
}

#[test]
fn a_case_without_data_says_so_and_nothing_is_called_verified() {
    // An empty data folder laid out as NASA's: the case runs and reports no data.
    let dir = temp_dir("empty");
    std::fs::create_dir_all(dir.join("Atmospheric_checkcases")).unwrap();
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "03"]);
    assert_eq!(o.status.code(), Some(0), "nothing failed");
    let text = stdout(&o);
    assert!(
        text.contains("Case 03 - Tumbling brick with damping: NO DATA"),
        "{text}"
    );
    let last = text.trim_end().lines().last().unwrap();
    assert!(
        last.starts_with("NOTHING COMPARED: 1 cases: 0 pass, 0 fail, 1 no data"),
        "{last}"
    );
}

#[test]
fn a_missing_data_folder_says_where_it_looked_and_how_to_point_elsewhere() {
    let o = aloft(&["verify", "--data", "/nonexistent/nesc"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("/nonexistent/nesc/Atmospheric_checkcases"), "{e}");
    assert!(e.contains("--data DIR") && e.contains("ALOFT_NESC_DATA"), "{e}");
}

#[test]
fn bad_usage_exits_2_with_a_message() {
    let o = aloft(&["verify", "--case", "99"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown check-case '99'"));
    let o = aloft(&["verify", "--frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown argument '--frobnicate'"));
    let o = aloft(&["verify", "--data"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--data needs a value"));
    assert_eq!(aloft(&[]).status.code(), Some(2));
}

#[test]
fn a_case_that_disagrees_with_the_data_exits_1() {
    // Two "tools" that agree with each other but sit 100 ft above the real data: aloft
    // is then 100 ft from both, far outside their zero diameter.
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/nesc/Atmospheric_checkcases/Atmos_01_DroppedSphere");
    let dir = temp_dir("shifted");
    let case = dir.join("Atmospheric_checkcases/Atmos_01_DroppedSphere");
    std::fs::create_dir_all(&case).unwrap();
    for tool in ["05", "06"] {
        let text = std::fs::read_to_string(src.join(format!("Atmos_01_sim_{tool}.csv"))).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap();
        let col = header.split(',').position(|h| h == "altitudeMsl_ft").unwrap();
        let mut out = format!("{header}\n");
        for line in lines {
            let mut f: Vec<String> = line.split(',').map(String::from).collect();
            f[col] = (f[col].parse::<f64>().unwrap() + 100.0).to_string();
            out.push_str(&f.join(","));
            out.push('\n');
        }
        std::fs::write(case.join(format!("Atmos_01_sim_{tool}.csv")), out).unwrap();
    }
    let o = aloft(&[
        "verify",
        "--data",
        dir.to_str().unwrap(),
        "--case",
        "01",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["cases"][0]["status"], "fail");
    let alt = v["cases"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "altitudeMsl_ft")
        .unwrap()
        .clone();
    assert_eq!(alt["pass"], false);
    assert!((alt["distance"].as_f64().unwrap() - 100.0).abs() < 0.01);
}

#[test]
fn an_unreadable_nasa_file_is_named() {
    let dir = temp_dir("broken");
    let case = dir.join("Atmospheric_checkcases/Atmos_01_DroppedSphere");
    std::fs::create_dir_all(&case).unwrap();
    std::fs::write(
        case.join("Atmos_01_sim_01.csv"),
        "time,altitudeMsl_ft\n0,30000\n0.1,abc\n",
    )
    .unwrap();
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "01"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Atmos_01_sim_01.csv: line 3: field 2 ('altitudeMsl_ft') is not a finite number"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn run_writes_nasa_style_csv() {
    let dir = temp_dir("run");
    let out = dir.join("09.csv");
    let o = aloft(&["run", "check_cases/09.json", "--csv", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time");
    assert_eq!(header.len(), 37);
    // Every NASA column name of sim06 (which writes all of them) appears, in NASA's order.
    let nasa = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../shared/nesc/Atmospheric_checkcases/Atmos_09_EastwardCannonball/Atmos_09_sim_06.csv"),
    )
    .unwrap();
    let nasa_header: Vec<&str> = nasa.lines().next().unwrap().split(',').collect();
    assert_eq!(header, nasa_header);
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 301);
    assert!(rows[300].starts_with("30.0,"));
}

#[test]
fn run_names_the_bad_field_and_the_file() {
    let dir = temp_dir("bad");
    let file = dir.join("s.json");
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("check_cases/09.json"))
        .unwrap()
        .replace("\"1 slug\"", "\"1 slugs\"");
    std::fs::write(&file, text).unwrap();
    let o = aloft(&["run", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("s.json: scenario: vehicle.mass: unknown unit 'slugs' for a mass"),
        "{e}"
    );
}
