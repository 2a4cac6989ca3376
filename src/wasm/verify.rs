//! Check-case definitions and verification for JavaScript: the same code, and so the same
//! figures, as `aloft verify`.

use wasm_bindgen::prelude::*;

#[cfg(not(feature = "web"))]
use super::convert::{argument_json, files, model_files as read_model_files};
use super::convert::{string_arg, to_js};
use super::js_error;
use crate::check;
#[cfg(not(feature = "web"))]
use crate::check::Report;

// The web page verifies through `CaseView` and shows reports itself: the functions below
// marked `not(feature = "web")` (verifying a case in one call, a report as text or JSON, the
// file-name and folder helpers) are the npm package's and are left out of the page's module,
// whose first visit is held to 0.5 MB.

/// Ids of every defined check-case, in order.
#[wasm_bindgen(js_name = caseIds)]
pub fn case_ids() -> Vec<String> {
    check::case_ids().into_iter().map(String::from).collect()
}

/// The definition of a check-case, as a scenario object (the file in check_cases/).
#[wasm_bindgen(js_name = caseScenario, unchecked_return_type = "Scenario")]
pub fn case_scenario(
    #[wasm_bindgen(unchecked_param_type = "string")] id: JsValue,
) -> Result<JsValue, JsError> {
    let id = string_arg(&id, "caseScenario: id")?;
    let text = crate::cases::json(&id).map_err(js_error)?;
    let v = crate::scenario::parse_json(text).map_err(js_error)?;
    to_js(&v)
}

#[cfg(not(feature = "web"))]
/// NASA's folder name of a check-case under `Atmospheric_checkcases/`.
#[wasm_bindgen(js_name = caseFolder)]
pub fn case_folder(#[wasm_bindgen(unchecked_param_type = "string")] id: JsValue) -> Result<String, JsError> {
    let id = string_arg(&id, "caseFolder: id")?;
    Ok(check::case_spec(&id).map_err(js_error)?.folder)
}

/// The NASA model files check-case `id` names (`nesc:All_models/...`), which `fromCase`,
/// `verifyCase` and `CaseView` need in their `files`.
#[wasm_bindgen(js_name = caseModelFiles)]
pub fn case_model_files(
    #[wasm_bindgen(unchecked_param_type = "string")] id: JsValue,
) -> Result<Vec<String>, JsError> {
    let id = string_arg(&id, "caseModelFiles: id")?;
    crate::cases::model_references(&id).map_err(js_error)
}

#[cfg(not(feature = "web"))]
/// Whether `fileName` is one of case `id`'s NASA files (`Atmos_<id>_sim_<nn>.csv`); returns
/// the tool number, or `undefined`.
#[wasm_bindgen(js_name = toolFromFileName)]
pub fn tool_from_file_name(
    #[wasm_bindgen(unchecked_param_type = "string")] id: JsValue,
    #[wasm_bindgen(unchecked_param_type = "string")] file_name: JsValue,
) -> Result<Option<String>, JsError> {
    let id = string_arg(&id, "toolFromFileName: id")?;
    let file_name = string_arg(&file_name, "toolFromFileName: fileName")?;
    Ok(check::tool_from_file_name(&id, &file_name))
}

#[cfg(not(feature = "web"))]
/// Run check-case `id` and compare it with NASA's files, passed as text (`toolFiles`: the
/// tools' CSVs; `modelFiles`: the DAVE-ML files the case names, see `caseModelFiles`).
/// Without tool files the case still runs: a case that pins its NASA files (see
/// `caseScenario(id).verification.files`) reports `incomplete` (its listed files are
/// missing), one that pins none (03, 08, 16) `no-data`. Throws on an unknown case,
/// a missing model file or an unreadable file, naming the file and line.
#[wasm_bindgen(js_name = verifyCase, unchecked_return_type = "CaseReport")]
pub fn verify_case(
    #[wasm_bindgen(unchecked_param_type = "string")] id: JsValue,
    #[wasm_bindgen(unchecked_param_type = "ToolFiles")] tool_files: JsValue,
    model_files: Option<super::types::ModelFilesArg>,
) -> Result<JsValue, JsError> {
    let id = string_arg(&id, "verifyCase: id")?;
    // The case first: its files are judged against the case's list.
    crate::cases::json(&id).map_err(js_error)?;
    let files = files(&tool_files, &id)?;
    let models = read_model_files(
        &model_files.map_or(JsValue::UNDEFINED, JsValue::from),
        "verifyCase: modelFiles",
    )?;
    let report = check::verify_case(&id, &files, &models).map_err(js_error)?;
    to_js(&report)
}

#[cfg(not(feature = "web"))]
/// A report object (as `verifyCase` returns it, or parsed from `aloft verify --json`).
fn report_arg(report: &JsValue) -> Result<Report, JsError> {
    let value = argument_json(report, "report")?;
    serde_json::from_value(value).map_err(|e| JsError::new(&format!("report: {e}")))
}

#[cfg(not(feature = "web"))]
/// The readable table `aloft verify` prints for a report, with its summary line (and the
/// run time when `seconds` is given).
#[wasm_bindgen(js_name = formatReport)]
pub fn format_report(
    #[wasm_bindgen(unchecked_param_type = "Report")] report: JsValue,
    seconds: Option<f64>,
) -> Result<String, JsError> {
    let report = report_arg(&report)?;
    Ok(report.to_text(seconds))
}

#[cfg(not(feature = "web"))]
/// The report as the exact JSON text `aloft verify --json` prints.
#[wasm_bindgen(js_name = reportJson)]
pub fn report_json(
    #[wasm_bindgen(unchecked_param_type = "Report")] report: JsValue,
) -> Result<String, JsError> {
    let report = report_arg(&report)?;
    Ok(report.to_json())
}
