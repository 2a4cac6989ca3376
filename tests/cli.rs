//! The `aloft` command line: its exact interface, exit codes and messages (native only).
#![cfg(not(target_arch = "wasm32"))]

mod support;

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

/// A temporary data folder laid out as NASA's, holding NASA's models (linked, not copied)
/// and an empty `Atmospheric_checkcases/`.
fn data_folder(name: &str) -> PathBuf {
    let dir = temp_dir(name);
    std::fs::create_dir_all(dir.join("Atmospheric_checkcases")).unwrap();
    std::os::unix::fs::symlink(
        nasa().join("All_models").canonicalize().unwrap(),
        dir.join("All_models"),
    )
    .unwrap();
    dir
}

#[test]
fn verify_json_is_one_object_with_the_documented_fields() {
    let o = aloft(&["verify", "--json"]);
    let text = stdout(&o);
    assert_eq!(
        text.trim().lines().count(),
        1,
        "exactly one JSON object on stdout"
    );
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = v["cases"].as_array().unwrap();
    let ids: Vec<&str> = cases.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(ids, aloft::check::case_ids());
    let mut all_pass = true;
    for c in cases {
        let status = c["status"].as_str().unwrap();
        let id = c["id"].as_str().unwrap();
        let spec = aloft::check::case(id, &support::models()).unwrap().spec;
        let has_data = nasa().join("Atmospheric_checkcases").join(&spec.folder).is_dir();
        let f16 = c["name"].as_str().unwrap().starts_with("F-16");
        match (has_data, f16) {
            (false, _) => assert_eq!(status, "no-data", "case {id}"),
            // One tool (case 17): compared, no verdict.
            (true, _) if spec.files.len() == 1 => assert_eq!(status, "compared", "case {id}"),
            // The sphere and brick cases verify; the F-16 cases are judged in tests/f16.rs.
            (true, false) => assert_eq!(status, "pass", "case {id}"),
            (true, true) => assert!(status == "pass" || status == "fail", "case {id}: {status}"),
        }
        all_pass &= status != "fail";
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
        }
    }
    // Exit status 0 exactly when every compared case passes.
    assert_eq!(
        o.status.code(),
        Some(if all_pass { 0 } else { 1 }),
        "{}",
        stderr(&o)
    );
}

#[test]
fn verify_table_ends_with_a_summary_line() {
    let o = aloft(&["verify", "--case", "01"]);
    assert_eq!(o.status.code(), Some(0));
    let text = stdout(&o);
    assert!(text.contains("Case 01 - Dropped sphere, no drag: PASS"), "{text}");
    assert!(text.contains("altitudeMsl_ft"));
    let lines: Vec<&str> = text.trim_end().lines().collect();
    let (calibration, verdict) = (lines[lines.len() - 2], lines[lines.len() - 1]);
    assert!(
        verdict.starts_with(
            "VERIFIED: 1 cases: 1 pass, 0 fail, 0 no data; 36/36 judged channels pass (36/36 by the family rule, 0/0 by the pair rule"
        ),
        "{verdict}"
    );
    // Before it, how NASA's own tools fare under the same rule.
    assert!(
        calibration
            .starts_with("Calibration: NASA's tools, each judged against the others by the same rule, pass "),
        "{calibration}"
    );
}

#[test]
fn a_case_without_data_says_so_and_nothing_compared_is_not_verified() {
    // An empty data folder laid out as NASA's: the case runs and reports no data, and a run
    // that compared nothing proves nothing: exit 1.
    let dir = data_folder("empty");
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "16"]);
    assert_eq!(o.status.code(), Some(1), "nothing was compared");
    let text = stdout(&o);
    assert!(
        text.contains("Case 16 - F-16 circling the equator at the date line: NO DATA"),
        "{text}"
    );
    let last = text.trim_end().lines().last().unwrap();
    assert!(
        last.starts_with("NOTHING COMPARED: 1 cases: 0 pass, 0 fail, 1 no data"),
        "{last}"
    );
    // A pinned case whose files are not there is not verified either.
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "01"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout(&o).contains("Case 01 - Dropped sphere, no drag: INCOMPLETE"),
        "{}",
        stdout(&o)
    );
    // Files under names that are not NASA's are not compared: in the folder of case 16,
    // which pins nothing and so would use any file of its own, `sim_01.csv` is not one.
    let folder = aloft::check::case_spec("16").unwrap().folder;
    let case = dir.join("Atmospheric_checkcases").join(folder);
    std::fs::create_dir_all(&case).unwrap();
    std::fs::write(case.join("sim_01.csv"), "time,altitudeMsl_ft\n0,30000\n").unwrap();
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "16"]);
    assert_eq!(o.status.code(), Some(1));
    let text = stdout(&o);
    assert!(
        text.contains("NO DATA") && text.contains("NOTHING COMPARED"),
        "{text}"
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
    assert_eq!(aloft(&[]).status.code(), Some(2));
    // An option given twice is a usage error, not the last one silently winning (run) or a
    // case counted twice (verify): clap's words, with the command's usage line.
    for (args, says, usage) in [
        (
            &["verify", "--case", "01", "--case", "01"][..],
            "error: the value '01' cannot be given to '--case <ID>' more than once",
            "Usage: aloft verify [OPTIONS]",
        ),
        (
            &["verify", "--scenario", "a.json", "--scenario", "a.json"][..],
            "error: the value 'a.json' cannot be given to '--scenario <FILE>' more than once",
            "Usage: aloft verify [OPTIONS]",
        ),
        (
            &["verify", "--data", "a", "--data", "b"][..],
            "error: the argument '--data <DIR>' cannot be used multiple times",
            "Usage: aloft verify [OPTIONS]",
        ),
        (
            &["run", "--case", "09", "--case", "10"][..],
            "error: the argument '--case <ID>' cannot be used multiple times",
            "Usage: aloft run",
        ),
        (
            &["run", "--case", "09", "--csv", "a", "--csv", "b"][..],
            "error: the argument '--csv <OUT>' cannot be used multiple times",
            "Usage: aloft run",
        ),
        (
            &["trim", "--case", "11", "--json", "--json"][..],
            "error: the argument '--json' cannot be used multiple times",
            "Usage: aloft trim",
        ),
    ] {
        let o = aloft(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(usage), "{args:?}: {}", stderr(&o));
        assert!(stdout(&o).is_empty(), "{args:?}: nothing on stdout");
    }
    // Different cases, or the same switch twice where it means the same (verify's --json),
    // are fine: `verify --case 01 --case 09` verifies both.
    let o = aloft(&["verify", "--case", "01", "--case", "09", "--json", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["cases"].as_array().unwrap().len(), 2);
}

#[test]
fn help_lists_every_command_and_each_commands_options() {
    let o = aloft(&["--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("Usage: aloft <COMMAND>"), "{text}");
    for command in ["verify", "run", "trim", "linearize", "bench", "cases", "web-data"] {
        assert!(
            text.lines()
                .any(|l| l.trim_start().starts_with(&format!("{command} "))),
            "no {command} in\n{text}"
        );
    }
    // `help COMMAND` and `-h` say the same as `COMMAND --help`, shorter for -h.
    assert_eq!(
        stdout(&aloft(&["help", "verify"])),
        stdout(&aloft(&["verify", "--help"]))
    );
    for (command, options) in [
        (
            "verify",
            &["--data <DIR>", "--case <ID>", "--scenario <FILE>", "--json"][..],
        ),
        (
            "run",
            &["[SCENARIO.json]", "--case <ID>", "--data <DIR>", "--csv <OUT>"],
        ),
        (
            "trim",
            &["[SCENARIO.json]", "--case <ID>", "--data <DIR>", "--json"],
        ),
        (
            "linearize",
            &[
                "[SCENARIO.json]",
                "--case <ID>",
                "--data <DIR>",
                "--about <ABOUT>",
                "--inputs <A,B,...>",
                "--outputs <Y,...>",
                "--json",
            ],
        ),
        (
            "bench",
            &[
                "--json",
                "--runs <N>",
                "--only <WORKLOAD>",
                "--native-only",
                "--no-baselines",
                "--data <DIR>",
            ],
        ),
        ("web-data", &["--data <DIR>", "--out <DIR>"]),
    ] {
        for flag in ["--help", "-h"] {
            let o = aloft(&[command, flag]);
            assert_eq!(o.status.code(), Some(0), "{command} {flag}: {}", stderr(&o));
            let text = stdout(&o);
            assert!(text.contains(&format!("Usage: aloft {command}")), "{text}");
            for option in options {
                assert!(text.contains(option), "{command} {flag}: no {option} in\n{text}");
            }
        }
    }
    // The explanations the old usage text gave are the help's.
    let verify = stdout(&aloft(&["verify", "--help"]));
    for words in [
        "Run the NESC check-cases (default: all defined) and compare them with NASA's data",
        "Exit status: 0 verified; 1 not verified",
        "The folder that holds Atmospheric_checkcases/",
        "$ALOFT_NESC_DATA",
    ] {
        assert!(verify.contains(words), "no '{words}' in\n{verify}");
    }
    let linearize = stdout(&aloft(&["linearize", "--help"]));
    assert!(
        linearize.contains("- start: The start as given") && linearize.contains("- trim:  The trim"),
        "{linearize}"
    );
    assert!(
        linearize.contains("default: those the trim varies"),
        "{linearize}"
    );
}

#[test]
fn usage_errors_are_clap_s_and_exit_2() {
    // An unknown option, in clap's conventional form: the error, the usage, where to look.
    let o = aloft(&["verify", "--frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.starts_with("error: unexpected argument '--frobnicate' found"),
        "{e}"
    );
    assert!(e.contains("Usage: aloft verify [OPTIONS]"), "{e}");
    assert!(e.contains("For more information, try '--help'."), "{e}");
    assert!(stdout(&o).is_empty());
    // A missing value.
    for (args, option) in [
        (&["verify", "--data"][..], "--data <DIR>"),
        (&["run", "--csv"], "--csv <OUT>"),
        (&["bench", "--runs"], "--runs <N>"),
    ] {
        let o = aloft(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.starts_with(&format!(
                "error: a value is required for '{option}' but none was supplied"
            )),
            "{args:?}: {e}"
        );
    }
    // An unknown command, no command, a scenario twice over or not at all.
    for (args, says) in [
        (&["fly"][..], "error: unrecognized subcommand 'fly'"),
        (&[], "Usage: aloft <COMMAND>"),
        (
            &["run", "check_cases/09.json", "--case", "09"],
            "error: the argument '[SCENARIO.json]' cannot be used with '--case <ID>'",
        ),
        (
            &["trim"],
            "error: the following required arguments were not provided",
        ),
        (
            &["run", "a.json", "b.json"],
            "error: unexpected argument 'b.json' found",
        ),
        (&["cases", "--json"], "error: unexpected argument '--json' found"),
        (&["web-data"], "--out <DIR>"),
    ] {
        let o = aloft(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
    }
}

/// Case `id`'s definition edited by `edit`, written to a temporary file.
fn edited_case(dir: &Path, id: &str, edit: impl FnOnce(&mut serde_json::Value)) -> PathBuf {
    let mut v: serde_json::Value = serde_json::from_str(aloft::cases::json(id).unwrap()).unwrap();
    edit(&mut v);
    let file = dir.join(format!("edited_{id}.json"));
    std::fs::write(&file, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    file
}

#[test]
fn verify_scenario_judges_a_users_edited_case_with_the_same_report() {
    let dir = temp_dir("edited");
    // Unchanged: the same figures as the built-in case.
    let same = edited_case(&dir, "09", |_| {});
    let o = aloft(&["verify", "--scenario", same.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let builtin = aloft(&["verify", "--case", "09", "--json"]);
    assert_eq!(stdout(&o), stdout(&builtin));
    // 1 % more drag: the altitude leaves the family, exit 1.
    let heavy = edited_case(&dir, "09", |v| {
        v["vehicle"]["models"][1]["constants"] = serde_json::json!({"CD": 0.101});
    });
    let o = aloft(&["verify", "--scenario", heavy.to_str().unwrap(), "--json"]);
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
    // A scenario without a verification section is refused, naming it.
    let plain = edited_case(&dir, "09", |v| {
        v.as_object_mut().unwrap().remove("verification");
    });
    let o = aloft(&["verify", "--scenario", plain.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("edited_09.json: scenario: verification:"),
        "{}",
        stderr(&o)
    );
    // So is a case file with a hand-written floor.
    let floored = edited_case(&dir, "09", |v| {
        v["verification"]["floors"] = serde_json::json!({"altitudeMsl_ft": {"value": 1.0, "reason": "x"}});
    });
    let o = aloft(&["verify", "--scenario", floored.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("verification.floors: hand-written floors are not accepted"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_nasa_file_that_is_not_the_pinned_one_fails_the_case_and_is_named() {
    // A copy of case 01's data with sim06's file shifted 100 ft: its digest is not the one
    // the case pins, so it is not used, and the run exits 1 naming it.
    let src = nasa().join("Atmospheric_checkcases/Atmos_01_DroppedSphere");
    let dir = data_folder("shifted");
    let case = dir.join("Atmospheric_checkcases/Atmos_01_DroppedSphere");
    std::fs::create_dir_all(&case).unwrap();
    for entry in std::fs::read_dir(&src).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), case.join(entry.file_name())).unwrap();
    }
    let text = std::fs::read_to_string(src.join("Atmos_01_sim_06.csv")).unwrap();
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
    std::fs::write(case.join("Atmos_01_sim_06.csv"), out).unwrap();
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
    assert_eq!(v["cases"][0]["status"], "data-mismatch");
    assert_eq!(
        v["cases"][0]["data"]["mismatched"][0]["file"],
        "Atmos_01_sim_06.csv"
    );
    let o = aloft(&["verify", "--data", dir.to_str().unwrap(), "--case", "01"]);
    assert!(
        stdout(&o).contains("Atmos_01_sim_06.csv: SHA-256"),
        "{}",
        stdout(&o)
    );
    assert!(stdout(&o).contains("DATA MISMATCH"));
}

#[test]
fn an_unreadable_nasa_file_is_named() {
    // In a case whose data is not pinned (a user's own case file), a file that cannot be
    // read is an input error naming the file and line.
    let dir = data_folder("broken");
    let case = dir.join("Atmospheric_checkcases/Atmos_01_DroppedSphere");
    std::fs::create_dir_all(&case).unwrap();
    std::fs::write(
        case.join("Atmos_01_sim_01.csv"),
        "\u{feff}time,altitudeMsl_ft\n0,30000\n0.1,abc\n",
    )
    .unwrap();
    let unpinned = edited_case(&dir, "01", |v| {
        v["verification"].as_object_mut().unwrap().remove("files");
    });
    let o = aloft(&[
        "verify",
        "--data",
        dir.to_str().unwrap(),
        "--scenario",
        unpinned.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("Atmos_01_sim_01.csv: line 3: field 2 ('altitudeMsl_ft') is not a finite number"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_closed_standard_output_is_not_a_panic() {
    use std::io::Read as _;
    use std::process::Stdio;
    for args in [
        &["run", "check_cases/09.json"][..],
        &["verify", "--case", "09"][..],
        &["cases"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_aloft"))
            .args(args)
            .env("ALOFT_NESC_DATA", nasa())
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Read one byte, then hang up, as `| head -c1` does.
        let mut out = child.stdout.take().unwrap();
        let mut one = [0u8; 1];
        out.read_exact(&mut one).unwrap();
        drop(out);
        let status = child.wait().unwrap();
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_ne!(status.code(), Some(101), "{args:?}");
    }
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
    assert!(header.len() > 37, "NASA's columns, then what aloft adds");
    // Every NASA column name of sim06 (which writes all of them) appears, in NASA's order.
    let nasa = std::fs::read_to_string(
        nasa().join("Atmospheric_checkcases/Atmos_09_EastwardCannonball/Atmos_09_sim_06.csv"),
    )
    .unwrap();
    let nasa_header: Vec<&str> = nasa.lines().next().unwrap().split(',').collect();
    assert_eq!(header[..37], nasa_header[..]);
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
        .replace("\"duration\": \"30 s\"", "\"duration\": \"30 fortnights\"");
    std::fs::write(&file, text).unwrap();
    let o = aloft(&["run", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("s.json: scenario: duration: unknown unit 'fortnights' for a time"),
        "{e}"
    );
    // A verification section that `verify --scenario` would refuse is refused by `run` and
    // `trim` too, though they do not verify: a mistake in it is not left unseen.
    let mut v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("check_cases/11.json")).unwrap(),
    )
    .unwrap();
    v["verification"] = serde_json::json!({ "foo": 1 });
    std::fs::write(&file, v.to_string()).unwrap();
    for command in ["run", "trim"] {
        let o = aloft(&[
            command,
            file.to_str().unwrap(),
            "--data",
            nasa().to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{command}");
        let e = stderr(&o);
        assert!(
            e.contains("s.json: scenario: verification.folder: required field is missing"),
            "{command}: {e}"
        );
    }
}

/// Column `name` of a CSV text, with the time column.
fn csv_column(text: &str, name: &str) -> Vec<(f64, f64)> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0], f[k])
        })
        .collect()
}

fn at(column: &[(f64, f64)], t: f64) -> f64 {
    column.iter().find(|(time, _)| (time - t).abs() < 1e-9).unwrap().1
}

#[test]
fn the_readme_example_trims_and_flies_nasas_f16() {
    // NASA's F-16, its files read from the data folder: the trim the README quotes.
    let o = aloft(&["trim", "examples/scenarios/f16_throttle_step.json", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let trim: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(trim["residual"].as_f64().unwrap() < 1e-10, "{trim}");
    let pitch = trim["values"]["pitch_deg"].as_f64().unwrap();
    assert!((pitch - 6.1164).abs() < 1e-4, "{trim}");
    // NASA's F-16, its files read from the data folder: trimmed level, then 20 % more throttle.
    let o = aloft(&["run", "examples/scenarios/f16_throttle_step.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let h = csv_column(&stdout(&o), "altitudeMsl_ft");
    assert!(
        (at(&h, 10.0) - 15_000.0).abs() < 0.1,
        "level until the step: {}",
        at(&h, 10.0)
    );
    assert!(at(&h, 60.0) > 16_000.0, "and climbing after it: {}", at(&h, 60.0));
}

#[test]
fn trim_says_a_trimmed_speed_and_flight_path_in_the_units_the_start_gives() {
    // examples/scenarios/navion_glide.json trims its KEAS and flight path: the JSON names them
    // as the library reports them (its values checked in tests/trim_speed.rs), the text in kt
    // and deg.
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/navion_glide.json");
    let text = std::fs::read_to_string(&example).unwrap();
    let sim = aloft::sim::Simulation::from_json(&text, &aloft::scenario::NoFiles).unwrap();
    let o = aloft(&["trim", example.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let trim: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let mut names: Vec<&String> = trim["values"].as_object().unwrap().keys().collect();
    names.sort();
    assert_eq!(
        names,
        ["equivalent_airspeed_kt", "flight_path_deg", "pitch_deg"],
        "{trim}"
    );
    for (name, value) in &sim.trim().unwrap().values {
        // The CLI prints the shortest text that reads back as the value; serde_json's default
        // reading of it (without its float_roundtrip feature) may land an ulp away.
        let printed = trim["values"][name].as_f64().unwrap();
        assert!(
            (printed - value).abs() <= value.abs() * f64::EPSILON,
            "{name}: {printed} against {value}"
        );
    }
    let o = aloft(&["trim", example.to_str().unwrap()]);
    let out = stdout(&o);
    for name in ["equivalent_airspeed_kt ", "flight_path_deg ", "pitch_deg "] {
        assert!(out.contains(&format!("  {name}")), "{out}");
    }
}

#[test]
fn the_default_data_folder_is_found_from_another_working_directory() {
    // Without --data or ALOFT_NESC_DATA, from a directory with no ../shared/nesc: the
    // project's own ../shared/nesc (where the binary was built), else an error naming the
    // default.
    let dir = std::env::temp_dir().join(format!("aloft-cli-cwd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_aloft"))
        .args(["verify", "--case", "01"])
        .env_remove("ALOFT_NESC_DATA")
        .current_dir(&dir)
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let built = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/nesc/Atmospheric_checkcases");
    if built.is_dir() {
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(stdout(&o).contains("VERIFIED: 1 cases"), "{}", stdout(&o));
    } else {
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("no NASA check-case data at ../shared/nesc"),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn a_trim_that_fails_exits_1_and_still_answers_in_json() {
    // The README's F-16 at 10 ft/s cannot fly level.
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenarios/f16_throttle_step.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    v["initial"]["velocity_ned"] = serde_json::json!(["10 ft/s", "0 ft/s", "0 ft/s"]);
    let dir = std::env::temp_dir().join(format!("aloft-cli-trim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("slow.json");
    std::fs::write(&file, v.to_string()).unwrap();
    let o = aloft(&["trim", file.to_str().unwrap(), "--json"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let answer: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("one JSON object");
    let message = answer["error"].as_str().unwrap();
    assert!(
        message.contains("slow.json: simulation: trim cannot reach the tolerance"),
        "{message}"
    );
    assert!(stderr(&o).contains(message), "{}", stderr(&o));
}

#[test]
fn bench_json_rows_have_the_documented_fields_and_count_the_work_exactly() {
    let o = aloft(&[
        "bench",
        "--native-only",
        "--runs",
        "1",
        "--only",
        "sphere_rk4_120hz",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("one JSON object");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(
        rows.len(),
        1,
        "--only keeps one workload, --native-only one engine: {rows:?}"
    );
    assert_eq!(
        v["skipped"],
        serde_json::json!([]),
        "--native-only asks for no other engine"
    );
    let r = &rows[0];
    for key in [
        "workload",
        "engine",
        "runs",
        "min_s",
        "median_s",
        "steps_per_s",
        "rhs_evals",
        "max_alt_err_ft",
    ] {
        assert!(r.get(key).is_some(), "row without {key}: {r}");
    }
    assert_eq!(r["workload"], "sphere_rk4_120hz");
    assert_eq!(r["engine"], "aloft-native");
    // 30 s at 120 Hz, four derivatives per RK4 step.
    assert_eq!(r["steps"], 3600);
    assert_eq!(r["rhs_evals"], 14_400);
    assert!(
        r["min_s"].as_f64().unwrap() > 0.0 && r["median_s"].as_f64().unwrap() >= r["min_s"].as_f64().unwrap()
    );
    // A NASA workload carries its accuracy against the median of NASA's tools: aloft is
    // nearer that median than the farthest tool is (the altitude's `envelope` in case 01's
    // verification report), as the verification finds with the case's own integrator.
    let err = r["max_alt_err_ft"]
        .as_f64()
        .expect("an error figure for a NASA workload");
    let o = aloft(&["verify", "--case", "01", "--json"]);
    let report: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("a JSON report");
    let altitude = report["cases"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "altitudeMsl_ft")
        .expect("case 01 compares the altitude")
        .clone();
    let envelope = altitude["envelope"].as_f64().unwrap();
    assert!(
        err.is_finite() && err > 0.0 && err < envelope,
        "aloft's altitude {err} ft from NASA's median, the farthest tool {envelope} ft"
    );
}

#[test]
fn bench_refuses_bad_arguments_with_usage_errors() {
    for args in [
        &["bench", "--runs", "0"][..],
        &["bench", "--bogus"],
        &["bench", "--runs"],
        &["bench", "--only", "nope"],
    ] {
        let o = aloft(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("bench") || stderr(&o).contains("--runs"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn linearize_prints_the_modes_and_json_with_the_layout() {
    let o = aloft(&[
        "linearize",
        "--case",
        "11",
        "--inputs",
        "trimmedPilotControl_long,pilotControl_lat",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    for mode in [
        "short period",
        "phugoid",
        "Dutch roll",
        "roll subsidence",
        "spiral",
    ] {
        assert!(text.contains(mode), "no {mode} in\n{text}");
    }
    assert!(text.contains("linear model about the trim"), "{text}");
    let o = aloft(&[
        "linearize",
        "--case",
        "11",
        "--outputs",
        "angleOfAttack_deg",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(stdout(&o).trim()).expect("one JSON object");
    assert_eq!(v["about"], "trim");
    assert_eq!(v["states"].as_array().unwrap().len(), 12);
    assert_eq!(v["states"][2]["name"], "w");
    assert_eq!(v["states"][2]["unit"], "m/s");
    // Default inputs: those the trim varies.
    let inputs: Vec<&str> = v["inputs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        inputs,
        ["trimmedPilotControl_throttle", "trimmedPilotControl_long"]
    );
    assert_eq!(v["a"].as_array().unwrap().len(), 12);
    assert_eq!(v["b"][0].as_array().unwrap().len(), 2);
    assert_eq!(v["c"].as_array().unwrap().len(), 1);
    assert_eq!(v["outputs"][0]["unit"], "deg");
}

#[test]
fn linearize_refuses_what_it_cannot_do_naming_it() {
    // The sphere: A only, about its start as given.
    let o = aloft(&["linearize", "--case", "01"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("about the start as given (not trimmed)"));
    for (args, message) in [
        (
            &["linearize", "--case", "01", "--about", "trim"][..],
            "has no trim section, so there is no trim to linearize about",
        ),
        (
            &["linearize", "--case", "11", "--inputs", "stick"][..],
            "no input 'stick'",
        ),
        (
            &["linearize", "--case", "11", "--outputs", "alpha"][..],
            "no output channel 'alpha'",
        ),
        (
            &["linearize", "--case", "11", "--about", "now"][..],
            "error: invalid value 'now' for '--about <ABOUT>'",
        ),
    ] {
        let o = aloft(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn csv_dash_is_standard_output_and_nothing_else_is_written_there() {
    let dir = temp_dir("csv_dash");
    let file = dir.join("09.csv");
    let to_file = aloft(&["run", "--case", "09", "--csv", file.to_str().unwrap()]);
    assert_eq!(to_file.status.code(), Some(0), "{}", stderr(&to_file));
    assert!(stdout(&to_file).is_empty(), "with --csv OUT, stdout is empty");
    let written = std::fs::read_to_string(&file).unwrap();
    let dash = aloft(&["run", "--case", "09", "--csv", "-"]);
    assert_eq!(dash.status.code(), Some(0), "{}", stderr(&dash));
    // Exactly the CSV the file holds, byte for byte: no message mixed in.
    assert_eq!(stdout(&dash), written);
    assert!(stderr(&dash).is_empty(), "{}", stderr(&dash));
    // No file called '-' was made in the working directory.
    assert!(!Path::new(env!("CARGO_MANIFEST_DIR")).join("-").exists());
    // The same as without --csv.
    assert_eq!(stdout(&aloft(&["run", "--case", "09"])), written);
}

#[test]
fn nasa_names_of_the_cases_are_accepted_by_every_command_that_takes_a_case() {
    // run, trim, linearize: the same output under either name.
    for (nasa_name, id, command) in [
        ("9", "09", &["run", "--csv", "-"][..]),
        ("13.1", "13p1", &["trim", "--json"][..]),
        ("11", "11", &["trim", "--json"][..]),
        ("13.3", "13p3", &["linearize", "--json"][..]),
    ] {
        let by = |case: &str| {
            let mut args = command.to_vec();
            args.extend(["--case", case]);
            let o = aloft(&args);
            assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
            stdout(&o)
        };
        let (nasa_out, ours) = (by(nasa_name), by(id));
        assert!(!ours.is_empty());
        assert_eq!(
            nasa_out, ours,
            "{command:?} --case {nasa_name} against --case {id}"
        );
    }
    // verify reports the case under aloft's id.
    let o = aloft(&["verify", "--case", "1", "--summary"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("Case 01 - Dropped sphere, no drag: PASS"),
        "{}",
        stdout(&o)
    );
    // One case under both names is one case given twice.
    let o = aloft(&["verify", "--case", "13.1", "--case", "13p1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("error: the value '13p1' cannot be given to '--case <ID>' more than once"),
        "{}",
        stderr(&o)
    );
    // A name that is neither is refused with the list, as it was given.
    for command in ["verify", "run", "trim", "linearize"] {
        let o = aloft(&[command, "--case", "13.9"]);
        assert_eq!(o.status.code(), Some(2), "{command}");
        assert!(
            stderr(&o).contains("unknown check-case '13.9'"),
            "{command}: {}",
            stderr(&o)
        );
        assert!(stderr(&o).contains("13p1"), "{command}: the list: {}", stderr(&o));
    }
}

#[test]
fn verify_summary_prints_a_line_per_case_and_the_verdict() {
    let full = aloft(&["verify", "--case", "01", "--case", "13.4", "--case", "16"]);
    let summary = aloft(&[
        "verify",
        "--case",
        "01",
        "--case",
        "13.4",
        "--case",
        "16",
        "--summary",
    ]);
    assert_eq!(summary.status.code(), full.status.code(), "{}", stderr(&summary));
    let (full, text) = (stdout(&full), stdout(&summary));
    let lines: Vec<&str> = text.trim_end().lines().collect();
    assert_eq!(
        lines.len(),
        5,
        "three cases, the calibration and the verdict:\n{text}"
    );
    assert!(
        lines[0].starts_with(
            "Case 01 - Dropped sphere, no drag: PASS, 36/36 judged channels pass, largest margin "
        ),
        "{}",
        lines[0]
    );
    assert!(lines[0].ends_with("(tools 01 02 03 04 05 06)"), "{}", lines[0]);
    // The autopilot case names the interpretation its figures are for, as the table does.
    assert!(
        lines[1].starts_with("Case 13p4 - ") && lines[1].contains(": PASS, 31/31 judged channels pass"),
        "{}",
        lines[1]
    );
    let interpretation = full
        .lines()
        .find_map(|l| l.strip_prefix("  figures below: interpretation "))
        .unwrap();
    let tools = full
        .lines()
        .find(|l| l.starts_with("Case 13p4 - "))
        .and_then(|l| l.rsplit_once(" (tools "))
        .unwrap()
        .1;
    assert!(
        lines[1].ends_with(&format!("(interpretation {interpretation}; tools {tools}")),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].starts_with("Case 16 - ") && lines[2].ends_with(": NO DATA"),
        "{}",
        lines[2]
    );
    // Each case line is the case's title line of the full table, with its counts; the
    // calibration and verdict lines are the table's (but for the time taken).
    for l in &lines[..3] {
        let title = l.split(':').next().unwrap();
        assert!(full.lines().any(|f| f.starts_with(title)), "{title}");
    }
    let untimed = |l: &str| l.rsplit_once(" (").map_or(l.to_string(), |(a, _)| a.to_string());
    let full_lines: Vec<&str> = full.trim_end().lines().collect();
    assert_eq!(lines[3], full_lines[full_lines.len() - 2]);
    assert_eq!(untimed(lines[4]), untimed(full_lines[full_lines.len() - 1]));
    assert!(!text.contains("altitudeMsl_ft"), "no per-channel rows");
    // --summary and --json say different things: asking for both is a usage error.
    let o = aloft(&["verify", "--case", "01", "--summary", "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}
