//! Determinism: the same scenario gives bit-identical results, run after run, after a
//! reset, and on every platform. The digests in `tests/golden/digests.json` are checked
//! here natively and by `tests/wasm.rs` inside wasm, so native and wasm agree bit for bit.
//!
//! After an intended change of the numbers, regenerate the file with
//! `UPDATE_GOLDEN=1 cargo test --no-fail-fast --test determinism --test nesc` (the tests that
//! write them then fail, saying so, and `--no-fail-fast` lets every one of them write), review
//! the diff, say why in the commit, and run the tests again.

use std::collections::BTreeMap;

mod support;

use aloft::check;
use aloft::sim::Simulation;

const GOLDEN: &str = "tests/golden/digests.json";

fn digests() -> BTreeMap<String, String> {
    let mut d: BTreeMap<String, String> = check::case_ids()
        .into_iter()
        .map(|id| {
            let (sim, dispersed) = check::run_case(id, &support::models()).unwrap();
            (
                id.to_string(),
                format!("{:016x} {:016x}", sim.recorder().digest(), dispersed.digest()),
            )
        })
        .collect();
    let s = aloft::scenario::Scenario::from_value(&support::heading_run_json(), &support::models()).unwrap();
    let mut sim = Simulation::new(s).unwrap();
    sim.run().unwrap();
    d.insert(
        support::HEADING_RUN.into(),
        format!("{:016x}", sim.recorder().digest()),
    );
    d
}

#[test]
fn regress_every_case_matches_its_golden_digest() {
    let now = digests();
    support::update_golden(GOLDEN, &(serde_json::to_string_pretty(&now).unwrap() + "\n"));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    let golden: BTreeMap<String, String> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(
        now, golden,
        "recorded histories changed; see the module documentation"
    );
}

#[test]
fn regress_the_atmosphere_matches_its_golden_digest() {
    let now = support::atmosphere_digest();
    support::update_golden("tests/golden/atmosphere.txt", &format!("{now}\n"));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/atmosphere.txt");
    assert_eq!(
        now,
        std::fs::read_to_string(&path).unwrap().trim(),
        "the atmosphere changed; see the module documentation"
    );
}

#[test]
fn reset_replays_bit_identically() {
    for id in ["02", "09"] {
        let mut sim = Simulation::from_case(id, &support::models()).unwrap();
        sim.run().unwrap();
        let first = sim.recorder().clone();
        let state = sim.state_vector().to_vec();
        sim.reset();
        assert_eq!(sim.time(), 0.0);
        assert_eq!(sim.recorder().len(), 1);
        sim.run().unwrap();
        assert_eq!(sim.recorder(), &first);
        assert_eq!(sim.state_vector(), &state[..]);
    }
}

#[test]
fn a_clone_is_a_snapshot_that_resumes_bit_identically() {
    let mut sim = Simulation::from_case("02", &support::models()).unwrap();
    sim.run_until(12.3).unwrap();
    let mut copy = sim.clone();
    sim.run().unwrap();
    copy.run().unwrap();
    assert_eq!(sim.recorder().digest(), copy.recorder().digest());
}

#[test]
fn stepping_and_running_give_the_same_history() {
    let mut a = Simulation::from_case("10", &support::models()).unwrap();
    a.run().unwrap();
    let mut b = Simulation::from_case("10", &support::models()).unwrap();
    while b.time() < 30.0 - 1e-9 {
        b.step().unwrap();
    }
    assert_eq!(a.time(), b.time());
    assert_eq!(a.recorder(), b.recorder());
}

#[test]
fn dormand_prince_resumes_bit_identically_across_run_until_calls() {
    let scenario = support::with_dopri("09", 1e-10);
    let mut a = Simulation::new(scenario.clone()).unwrap();
    a.run().unwrap();
    let mut b = Simulation::new(scenario.clone()).unwrap();
    for t in [0.05, 3.333, 3.4, 17.0, 30.0] {
        b.run_until(t).unwrap();
        assert_eq!(b.time(), t);
    }
    assert_eq!(
        a.recorder(),
        b.recorder(),
        "interrupting the run must not change the outputs"
    );
    assert_eq!(a.state_vector(), b.state_vector());
}

#[test]
fn dormand_prince_steps_land_on_exact_output_times() {
    let scenario = support::with_dopri("09", 1e-10);
    let mut a = Simulation::new(scenario.clone()).unwrap();
    for k in 1..=300 {
        a.step().unwrap();
        // The decimal output time (0.3, not 3 × 0.1 = 0.30000000000000004).
        let decimal: f64 = format!("{}.{}", k / 10, k % 10).parse().unwrap();
        assert_eq!(a.time(), decimal, "step {k}");
        assert_eq!(a.recorder().len(), k + 1);
    }
    let mut b = Simulation::new(scenario.clone()).unwrap();
    b.run().unwrap();
    assert_eq!(
        a.recorder(),
        b.recorder(),
        "stepping and running record the same samples"
    );
}
