//! Verification against the NASA NESC 6-DOF check-cases (NASA/TM-2015-218675).
//!
//! The case definitions (`check_cases/*.json`, written by us from the case descriptions)
//! are compiled in, so every platform can run them without files. NASA's reference data
//! is passed in as text: the CLI and tests read it from disk, JS passes it from `fetch`
//! or `fs`. The same code computes the same figures everywhere.

mod compare;
mod reference;
mod report;

pub use compare::{compare_channel, is_excluded, median_spread, ChannelReport};
pub use reference::{compact_csv, tool_from_file_name, ToolData};
pub use report::{format_case_table, format_summary, Report};

use serde::{Deserialize, Serialize};

use crate::atmosphere::{Atmosphere, Dispersion};
use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::sim::{Recorder, Simulation};

/// How far the NASA tools' own US 1976 atmospheres depart from the Standard's defining
/// constants, measured at sea level from row 0 of case 9 among the tools that print full
/// precision (sims 04, 05 and 06): density +3.9e-6 (sim05 uses 0.0023769 slug/ft³ against
/// the Standard's 0.00237689077), pressure +1.03e-5 (sim04 prints 2116.2384 lbf/ft²
/// against 2116.2166), speed of sound −1.14e-6 (sim05's γR is 401.8734 m²/(s²·K) against
/// γR*/M0 = 401.8743). aloft implements the defining constants exactly; a trajectory that
/// differs from a tool's by less than the effect of this spread cannot be told apart from it.
/// `tests/nesc.rs` checks these factors against the files.
pub const TOOL_ATMOSPHERE_SPREAD: Dispersion = Dispersion {
    density: 1.0 + 3.9e-6,
    pressure: 1.0 + 1.03e-5,
    temperature: 1.0,
    speed_of_sound: 1.0 - 1.14e-6,
};

/// Run a case twice: as defined, and with the atmosphere dispersed by
/// [`TOOL_ATMOSPHERE_SPREAD`]. Returns the finished nominal simulation and the dispersed
/// run's recording.
///
/// # Errors
/// Unknown case or a failed simulation.
pub fn run_case(id: &str) -> Result<(Simulation, Recorder)> {
    run_scenario(case_scenario(id)?)
}

/// [`run_case`] for any scenario.
///
/// # Errors
/// A failed simulation.
pub fn run_scenario(scenario: Scenario) -> Result<(Simulation, Recorder)> {
    let dispersed = dispersed_run(&scenario)?;
    let mut sim = Simulation::new(scenario)?;
    sim.run()?;
    Ok((sim, dispersed))
}

/// The recording of `scenario` run to its duration with the atmosphere dispersed by
/// [`TOOL_ATMOSPHERE_SPREAD`]: the twin run whose distance from the nominal one is the
/// atmosphere floor of the family test.
///
/// # Errors
/// A failed simulation.
pub fn dispersed_run(scenario: &Scenario) -> Result<Recorder> {
    let mut dispersed = scenario.clone();
    dispersed.planet.atmosphere = Atmosphere::Us1976Dispersed(TOOL_ATMOSPHERE_SPREAD);
    let mut sim = Simulation::new(dispersed)?;
    sim.run()?;
    Ok(sim.recorder().clone())
}

/// Parse the NASA files of case `id` among `files` (`(file name, CSV text)`; files of
/// other cases are ignored), sorted by tool number.
///
/// # Errors
/// [`Error::Data`] naming the file and line that cannot be read.
pub fn parse_tools(id: &str, files: &[(String, String)]) -> Result<Vec<ToolData>> {
    let mut tools = Vec::new();
    for (name, text) in files {
        if let Some(tool) = tool_from_file_name(id, name) {
            tools.push(ToolData::parse(&tool, name, text)?);
        }
    }
    tools.sort_by(|a, b| a.tool.cmp(&b.tool));
    Ok(tools)
}

/// The built-in check-case definitions: NASA id and JSON text.
pub const CASES: &[(&str, &str)] = &[
    ("01", include_str!("../../check_cases/01.json")),
    ("02", include_str!("../../check_cases/02.json")),
    ("03", include_str!("../../check_cases/03.json")),
    ("04", include_str!("../../check_cases/04.json")),
    ("05", include_str!("../../check_cases/05.json")),
    ("06", include_str!("../../check_cases/06.json")),
    ("07", include_str!("../../check_cases/07.json")),
    ("08", include_str!("../../check_cases/08.json")),
    ("09", include_str!("../../check_cases/09.json")),
    ("10", include_str!("../../check_cases/10.json")),
];

/// Ids of every defined case, in order.
#[must_use]
pub fn case_ids() -> Vec<&'static str> {
    CASES.iter().map(|(id, _)| *id).collect()
}

/// The JSON definition of a case.
///
/// # Errors
/// [`Error::UnknownCase`] for an id without a definition.
pub fn case_json(id: &str) -> Result<&'static str> {
    CASES
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, text)| *text)
        .ok_or_else(|| Error::UnknownCase {
            id: id.to_string(),
            known: case_ids().join(", "),
        })
}

/// The validated scenario of a case.
///
/// # Errors
/// [`Error::UnknownCase`], or a scenario error if the built-in file were malformed.
pub fn case_scenario(id: &str) -> Result<Scenario> {
    let s = Scenario::from_json(case_json(id)?).map_err(|e| match e {
        Error::Scenario { path, message } => Error::Scenario {
            path: format!("check_cases/{id}.json: {path}"),
            message,
        },
        other => other,
    })?;
    Ok(s)
}

/// Outcome of one case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Every compared channel passes the family test.
    Pass,
    /// At least one channel fails.
    Fail,
    /// No NASA data for this case was found.
    NoData,
}

/// A tool left out of a case or of some of its channels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExclusionNote {
    /// Tool number.
    pub tool: String,
    /// Channels (empty: the whole case).
    pub channels: Vec<String>,
    /// Why.
    pub reason: String,
}

/// Verification of one case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseReport {
    /// NASA id.
    pub id: String,
    /// Case name.
    pub name: String,
    /// Outcome.
    pub status: Status,
    /// Tools whose files were read.
    pub tools: Vec<String>,
    /// Tools left out, with reasons.
    pub excluded: Vec<ExclusionNote>,
    /// Per-channel figures, in the case file's order.
    pub channels: Vec<ChannelReport>,
    /// Compared channels that no tool reports.
    pub missing: Vec<String>,
    /// FNV-1a digest of every recorded value of our run (hex), for determinism checks.
    pub digest: String,
}

/// Run a case's simulation and compare it with the NASA tools' files.
///
/// `files` holds `(file name, CSV text)` pairs; names follow NASA's
/// `Atmos_<id>_sim_<nn>.csv`, and files of other cases are ignored. With no files the
/// case still runs and reports [`Status::NoData`].
///
/// # Errors
/// Unknown case, unreadable CSV (naming the file and line), or a failed simulation.
pub fn verify_case(id: &str, files: &[(String, String)]) -> Result<CaseReport> {
    verify_scenario(case_scenario(id)?, files)
}

/// [`verify_case`] for any scenario with an id and a verification section (for example
/// a check-case with a deliberately changed model, to show that the test can fail).
///
/// # Errors
/// [`Error::Scenario`] when the scenario has no id or no verification section; otherwise
/// as [`verify_case`].
pub fn verify_scenario(scenario: Scenario, files: &[(String, String)]) -> Result<CaseReport> {
    let id = scenario
        .id
        .clone()
        .ok_or_else(|| Error::scenario("id", "verification needs the case id"))?;
    if scenario.verification.is_none() {
        return Err(Error::scenario(
            "verification",
            "the scenario has no verification section",
        ));
    }
    let tools = parse_tools(&id, files)?;
    let (sim, dispersed) = run_scenario(scenario)?;
    Ok(compare_case(&sim, &dispersed, &tools))
}

/// Compare a finished simulation of a check-case (and its dispersed twin, see
/// [`run_case`]) with already-parsed tool data.
///
/// # Panics
/// If the simulation's scenario has no verification section (a caller error: only
/// check-case scenarios have one).
#[must_use]
pub fn compare_case(sim: &Simulation, dispersed: &Recorder, tools: &[ToolData]) -> CaseReport {
    let scenario = sim.scenario();
    let spec = scenario
        .verification
        .as_ref()
        .expect("compare_case needs a check-case scenario with a verification section");
    let id = scenario.id.clone().unwrap_or_default();
    let excluded = spec
        .exclude
        .iter()
        .map(|e| ExclusionNote {
            tool: e.tool.clone(),
            channels: e.channels.clone(),
            reason: e.reason.clone(),
        })
        .collect();
    let digest = format!("{:016x}", sim.recorder().digest());
    if tools.is_empty() {
        return CaseReport {
            id,
            name: scenario.name.clone(),
            status: Status::NoData,
            tools: Vec::new(),
            excluded,
            channels: Vec::new(),
            missing: Vec::new(),
            digest,
        };
    }
    let refs: Vec<&ToolData> = tools.iter().collect();
    let mut channels = Vec::new();
    let mut missing = Vec::new();
    for name in &spec.channels {
        match compare_channel(sim.recorder(), dispersed, name, &refs, spec) {
            Some(c) => channels.push(c),
            None => missing.push(name.clone()),
        }
    }
    let pass = missing.is_empty() && channels.iter().all(|c| c.pass);
    CaseReport {
        id,
        name: scenario.name.clone(),
        status: if pass { Status::Pass } else { Status::Fail },
        tools: tools.iter().map(|t| t.tool.clone()).collect(),
        excluded,
        channels,
        missing,
        digest,
    }
}
