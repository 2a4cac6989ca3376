//! The check-case verification inside wasm, under Node (`wasm-pack test --node`).
//!
//! Reads NASA's files through Node's `fs` (from `$ALOFT_NESC_DATA` or `../shared/nesc`),
//! runs every case in wasm, and asserts that the results are bit-identical to the native
//! ones: the per-case channel digests and the digest of the whole verification report must
//! equal the golden values that the native tests check too.
#![cfg(target_arch = "wasm32")]

use std::collections::BTreeMap;

use aloft::check::{self, Report, Status};
use aloft::sim::Fnv64;
use wasm_bindgen::prelude::*;
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen(module = "fs")]
extern "C" {
    #[wasm_bindgen(js_name = readFileSync, catch)]
    fn read_file_sync(path: &str, encoding: &str) -> Result<String, JsValue>;
    #[wasm_bindgen(js_name = readdirSync, catch)]
    fn readdir_sync(path: &str) -> Result<js_sys::Array, JsValue>;
    #[wasm_bindgen(js_name = existsSync)]
    fn exists_sync(path: &str) -> bool;
}

fn data_dir() -> String {
    let env = js_sys::Reflect::get(&js_sys::global(), &"process".into())
        .and_then(|p| js_sys::Reflect::get(&p, &"env".into()))
        .and_then(|e| js_sys::Reflect::get(&e, &"ALOFT_NESC_DATA".into()))
        .ok()
        .and_then(|v| v.as_string());
    let dir = env.unwrap_or_else(|| "../shared/nesc".to_string());
    assert!(
        exists_sync(&format!("{dir}/Atmospheric_checkcases")),
        "no NASA data at {dir}/Atmospheric_checkcases; set ALOFT_NESC_DATA to the folder that holds it"
    );
    dir
}

fn files(dir: &str, id: &str) -> Vec<(String, String)> {
    let folder = check::case_scenario(id).unwrap().verification.unwrap().folder;
    let path = format!("{dir}/Atmospheric_checkcases/{folder}");
    if !exists_sync(&path) {
        return Vec::new();
    }
    let mut names: Vec<String> = readdir_sync(&path)
        .unwrap()
        .iter()
        .filter_map(|v| v.as_string())
        .collect();
    names.retain(|n| check::tool_from_file_name(id, n).is_some());
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let text = read_file_sync(&format!("{path}/{n}"), "utf8").unwrap();
            (n, text)
        })
        .collect()
}

#[wasm_bindgen_test]
fn wasm_channel_digests_are_bit_identical_to_native() {
    let golden: BTreeMap<String, String> = serde_json::from_str(include_str!("golden/digests.json")).unwrap();
    for id in check::case_ids() {
        let (sim, dispersed) = check::run_case(id).unwrap();
        let now = format!("{:016x} {:016x}", sim.recorder().digest(), dispersed.digest());
        assert_eq!(&now, &golden[id], "case {id}: wasm differs from native");
    }
}

#[wasm_bindgen_test]
fn wasm_nesc_verification_passes_with_the_native_figures() {
    let dir = data_dir();
    let mut data = Fnv64::new();
    let mut cases = Vec::new();
    for id in check::case_ids() {
        let f = files(&dir, id);
        for (name, text) in &f {
            data.write(name.as_bytes());
            data.write(text.as_bytes());
        }
        let report = check::verify_case(id, &f).unwrap();
        let expected = if f.is_empty() {
            Status::NoData
        } else {
            Status::Pass
        };
        assert_eq!(report.status, expected, "case {id} in wasm");
        cases.push(report);
    }
    let report = Report { cases }.to_json();
    let mut digest = Fnv64::new();
    digest.write(report.as_bytes());
    let golden: serde_json::Value = serde_json::from_str(include_str!("golden/report.json")).unwrap();
    assert_eq!(
        format!("{:016x}", data.finish()),
        golden["data"].as_str().unwrap(),
        "different NASA files"
    );
    assert_eq!(
        format!("{:016x}", digest.finish()),
        golden["report"].as_str().unwrap(),
        "the wasm verification figures differ from native"
    );
}
