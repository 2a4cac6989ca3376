//! The NESC check-cases against NASA's data (NASA/TM-2015-218675).
//!
//! The data folder is `$ALOFT_NESC_DATA` or `../shared/nesc` (the folder that holds
//! `Atmospheric_checkcases/`). Without it these tests fail with a message saying where
//! they looked: the verification is the product's proof and must not be skipped silently.

#[path = "../src/bin/aloft/data.rs"]
#[allow(dead_code)]
mod data;
mod support;

use std::path::PathBuf;

use aloft::check::{self, Status, ToolData};
use aloft::scenario::Scenario;

fn data_dir() -> PathBuf {
    let dir = data::data_dir(None);
    if let Err(e) = data::check_data_dir(&dir) {
        panic!("{e}");
    }
    dir
}

fn files(id: &str) -> Vec<(String, String)> {
    let scenario = check::case_scenario(id).unwrap();
    let folder = scenario.verification.unwrap().folder;
    data::case_files(&data_dir(), id, &folder).unwrap()
}

/// The defined cases the data folder has NASA files for (01, 02, 04-07, 09, 10 in the copy
/// this project is developed with; a complete NASA copy adds 03 and 08).
fn with_data() -> Vec<&'static str> {
    let ids: Vec<&str> = check::case_ids()
        .into_iter()
        .filter(|id| !files(id).is_empty())
        .collect();
    assert!(!ids.is_empty(), "the data folder holds no defined case");
    ids
}

#[test]
fn nesc_cases_with_data_pass_the_family_test_on_every_channel() {
    for id in with_data() {
        let report = check::verify_case(id, &files(id)).unwrap();
        let failing: Vec<String> = report
            .channels
            .iter()
            .filter(|c| !c.pass)
            .map(|c| {
                format!(
                    "{} (distance {:e} > diameter {:e} + floor {:e})",
                    c.name, c.distance, c.diameter, c.floor
                )
            })
            .collect();
        assert!(
            report.missing.is_empty(),
            "case {id}: no tool reports {:?}",
            report.missing
        );
        assert_eq!(report.status, Status::Pass, "case {id} fails on {failing:?}");
        assert_eq!(report.channels.len(), 36, "case {id} compares every channel");
        // Sanity of the figures themselves.
        for c in &report.channels {
            assert!(c.distance.is_finite() && c.diameter.is_finite() && c.rmse_avg.is_finite());
            assert!(c.max_err <= c.distance + 1e-12 * c.distance.abs().max(1.0) || c.tools.len() == 1);
        }
    }
}

#[test]
fn nesc_cases_without_data_here_run_and_report_no_data() {
    for id in ["03", "08"] {
        assert!(
            files(id).is_empty(),
            "case {id} has data in this folder after all"
        );
        let report = check::verify_case(id, &[]).unwrap();
        assert_eq!(report.status, Status::NoData);
        assert_eq!(report.digest.len(), 16);
        let (sim, _) = check::run_case(id).unwrap();
        assert_eq!(sim.time(), 30.0);
        let h = sim.recorder().channel("altitudeMsl_ft").unwrap();
        assert!(h.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn nesc_case_3_damping_slows_the_tumble_and_case_8_shear_drifts_the_sphere() {
    // No reference data here; check each case against the physics it adds.
    let (brick2, _) = check::run_case("02").unwrap();
    let (brick3, _) = check::run_case("03").unwrap();
    let rate = |s: &aloft::sim::Simulation| s.rigid_body().w_b_i.length();
    assert!(
        rate(&brick3) < rate(&brick2),
        "damping must remove angular momentum"
    );
    // Pure rate damping only ever removes energy: M · ω_b/e ≤ 0 at every instant.
    let mut sim = aloft::sim::Simulation::from_case("03").unwrap();
    while sim.time() < 30.0 - 1e-9 {
        sim.step().unwrap();
        let o = sim.outputs();
        assert!(
            o.aero.moment.dot(o.w_b_e) <= 0.0,
            "damping adds energy at t = {}",
            o.time
        );
    }
    // Case 8: the wind at the sphere turns from +70 ft/s east at 30 kft towards -20 ft/s at
    // the ground, so the sphere drifts east first; case 7 (steady +20 ft/s) is a bound.
    let (shear, _) = check::run_case("08").unwrap();
    let (steady, _) = check::run_case("07").unwrap();
    let ve8 = shear.recorder().channel("feVelocity_ft_s_Y").unwrap();
    let ve7 = steady.recorder().channel("feVelocity_ft_s_Y").unwrap();
    assert!(
        ve8[50] > ve7[50],
        "early on the shear wind (~68 ft/s) pushes harder than 20 ft/s"
    );
}

#[test]
fn nesc_tool_atmosphere_spread_is_what_the_files_show() {
    // TOOL_ATMOSPHERE_SPREAD claims to be the largest departure from the Standard's
    // constants among sims 04-06 at sea level (row 0 of case 9). Recompute it.
    let ours = aloft::atmosphere::us1976(0.0);
    let (mut rho, mut p, mut a): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (name, text) in files("09") {
        let tool = check::tool_from_file_name("09", &name).unwrap();
        if !["04", "05", "06"].contains(&tool.as_str()) {
            continue;
        }
        let d = ToolData::parse(&tool, &name, &text).unwrap();
        let first = |c: &str| d.column(c).unwrap()[0];
        rho = rho.max(first("airDensity_slug_ft3") * aloft::units::SLUG_FT3 / ours.density - 1.0);
        p = p.max(first("ambientPressure_lbf_ft2") * aloft::units::PSF / ours.pressure - 1.0);
        a = a.min(first("speedOfSound_ft_s") * aloft::units::FT / ours.speed_of_sound - 1.0);
    }
    let s = check::TOOL_ATMOSPHERE_SPREAD;
    // The constants are the measured values rounded to 2-3 digits: within 3 % of them,
    // and never larger than measured by more than that rounding.
    assert!(
        ((s.density - 1.0) / rho - 1.0).abs() < 0.03,
        "density {rho:e} vs {:e}",
        s.density - 1.0
    );
    assert!(
        ((s.pressure - 1.0) / p - 1.0).abs() < 0.03,
        "pressure {p:e} vs {:e}",
        s.pressure - 1.0
    );
    assert!(((s.speed_of_sound - 1.0) / a - 1.0).abs() < 0.03, "sound {a:e}");
}

/// Parse tool files once and verify a modified copy of a case.
fn verify_modified(id: &str, edit: impl Fn(String) -> String) -> check::CaseReport {
    let text = edit(check::case_json(id).unwrap().to_string());
    let scenario = Scenario::from_json(&text).unwrap();
    check::verify_scenario(scenario, &files(id)).unwrap()
}

fn failing_channels(r: &check::CaseReport) -> Vec<&str> {
    r.channels
        .iter()
        .filter(|c| !c.pass)
        .map(|c| c.name.as_str())
        .collect()
}

#[test]
fn nesc_verification_detects_a_wrong_gravity_model() {
    // Case 6 with point-mass gravitation instead of J2: a 0.1 % gravity error.
    let r = verify_modified("06", |t| {
        t.replace(
            "\"planet\": \"wgs84\"",
            r#""planet": {"equatorial_radius": "6378137 m", "flattening": 0.0033528106647474805,
                "rotation_rate": "7.292115e-5 rad/s", "gm": "3.986004418e14 m3/s2", "gravity": "point_mass"}"#,
        )
    });
    let bad = failing_channels(&r);
    assert!(
        bad.contains(&"altitudeMsl_ft") && bad.contains(&"localGravity_ft_s2"),
        "{bad:?}"
    );
}

#[test]
fn nesc_verification_detects_one_percent_more_drag() {
    let r = verify_modified("09", |t| t.replace("\"CD\": 0.1", "\"CD\": 0.101"));
    let bad = failing_channels(&r);
    assert!(
        bad.contains(&"altitudeMsl_ft") && bad.contains(&"aero_bodyForce_lbf_X"),
        "{bad:?}"
    );
}

#[test]
fn nesc_verification_detects_a_wrong_rate_frame() {
    // Case 9 launched with zero inertial rate instead of the Earth's rate.
    let r = verify_modified("09", |t| {
        t.replace("\"frame\": \"earth\"", "\"frame\": \"inertial\"")
    });
    let bad = failing_channels(&r);
    assert!(bad.contains(&"bodyAngularRateWrtEi_deg_s_Pitch"), "{bad:?}");
}

#[test]
fn nesc_verification_detects_a_wind_with_the_wrong_sign() {
    let r = verify_modified("07", |t| t.replace("\"20 ft/s\"", "\"-20 ft/s\""));
    let bad = failing_channels(&r);
    assert!(
        bad.contains(&"longitude_deg") && bad.contains(&"feVelocity_ft_s_Y"),
        "{bad:?}"
    );
}

#[test]
fn nesc_dormand_prince_gives_the_same_verified_trajectories() {
    // The adaptive integrator, on the same cases, passes the same family test and lands
    // within 1e-6 ft of RK4's altitude (both are converged far below the tools' spread).
    for id in ["02", "06", "09", "10"] {
        let scenario = support::with_dopri(id, 1e-12);
        let r = check::verify_scenario(scenario.clone(), &files(id)).unwrap();
        assert_eq!(
            r.status,
            Status::Pass,
            "case {id} with dopri5 fails on {:?}",
            failing_channels(&r)
        );
        let (rk, _) = check::run_case(id).unwrap();
        let (dp, _) = check::run_scenario(scenario).unwrap();
        let (a, b) = (
            rk.recorder().channel("altitudeMsl_ft").unwrap(),
            dp.recorder().channel("altitudeMsl_ft").unwrap(),
        );
        assert_eq!(a.len(), b.len());
        let worst = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(
            worst < 1e-6,
            "case {id}: RK4 and DOPRI5 altitudes differ by {worst} ft"
        );
    }
}

#[test]
fn regress_verification_report_matches_its_golden_digest() {
    // The whole report (every figure of every case) as JSON, digested, next to a digest of
    // the NASA files it was computed from. tests/wasm.rs checks the same digests in wasm:
    // the verification gives bit-identical numbers natively and in Node.
    // Regenerate after an intended change with UPDATE_GOLDEN=1.
    let mut data = aloft::sim::Fnv64::new();
    let mut cases = Vec::new();
    for id in check::case_ids() {
        let f = files(id);
        for (name, text) in &f {
            data.write(name.as_bytes());
            data.write(text.as_bytes());
        }
        cases.push(check::verify_case(id, &f).unwrap());
    }
    let report = check::Report { cases }.to_json();
    let mut digest = aloft::sim::Fnv64::new();
    digest.write(report.as_bytes());
    let now = serde_json::json!({
        "data": format!("{:016x}", data.finish()),
        "report": format!("{:016x}", digest.finish()),
    });
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/report.json");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, serde_json::to_string_pretty(&now).unwrap() + "\n").unwrap();
    }
    let golden: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        now["data"], golden["data"],
        "the NASA files differ from the ones the golden report was made from; regenerate with UPDATE_GOLDEN=1"
    );
    assert_eq!(
        now["report"], golden["report"],
        "the verification figures changed"
    );
}

#[test]
fn nesc_the_web_pages_compact_data_verifies_to_the_same_figures() {
    // `aloft web-data` keeps only the columns and rows verification reads: the report from
    // the compact files must equal the one from NASA's files exactly.
    for id in with_data() {
        let full = files(id);
        let (sim, _) = check::run_case(id).unwrap();
        let spec = sim.scenario().verification.clone().unwrap();
        let compact: Vec<(String, String)> = full
            .iter()
            .map(|(name, text)| {
                let c = check::compact_csv(name, text, &spec.channels, sim.recorder().time()).unwrap();
                assert!(c.len() <= text.len());
                (name.clone(), c)
            })
            .collect();
        let a = check::verify_case(id, &full).unwrap();
        let b = check::verify_case(id, &compact).unwrap();
        assert_eq!(a, b, "case {id}");
    }
}

#[test]
fn nesc_ned_rate_frame_matches_sim05_case_15_initial_rates() {
    // Case 15 (F-16 circling at 89.95° N) starts with body rates zero relative to the local
    // NED frame in sim05: ω_b/i = C_b←ned (ω_e + transport rate). Rebuild that from row 0 of
    // sim05's file with RateFrame::Ned and compare with the inertial rates it prints.
    use aloft::dynamics::{InitialConditions, Planet, RateFrame, RigidBody};
    use aloft::earth::Geodetic;
    use aloft::math::DVec3;
    use aloft::units::{DEG, FT};
    let path = data_dir().join("Atmospheric_checkcases/Atmos_15_CircleNorthPole/Atmos_15_sim_05.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let d = ToolData::parse("05", "Atmos_15_sim_05.csv", &text).unwrap();
    let row0 = |c: &str| d.column(c).unwrap()[0];
    // The planet of every F-16 case: WGS-84 with J2, as in case 01.
    let planet: Planet = check::case_scenario("01").unwrap().planet;
    let ic = InitialConditions {
        position: Geodetic {
            lat: row0("latitude_deg") * DEG,
            lon: row0("longitude_deg") * DEG,
            alt: row0("altitudeMsl_ft") * FT,
        },
        v_ned: DVec3::new(
            row0("feVelocity_ft_s_X"),
            row0("feVelocity_ft_s_Y"),
            row0("feVelocity_ft_s_Z"),
        ) * FT,
        euler: DVec3::new(
            row0("eulerAngle_deg_Yaw"),
            row0("eulerAngle_deg_Pitch"),
            row0("eulerAngle_deg_Roll"),
        ) * DEG,
        body_rate: DVec3::ZERO,
        rate_frame: RateFrame::Ned,
    };
    let w = RigidBody::from_initial(&planet, &ic).w_b_i / DEG;
    let nasa = DVec3::new(
        row0("bodyAngularRateWrtEi_deg_s_Roll"),
        row0("bodyAngularRateWrtEi_deg_s_Pitch"),
        row0("bodyAngularRateWrtEi_deg_s_Yaw"),
    );
    // sim05 prints full doubles; 1e-9 deg/s is roundoff of the transport rate near the pole.
    assert!(
        (w - nasa).abs().max_element() < 1e-9,
        "aloft {w:?} vs sim05 {nasa:?}"
    );
}
