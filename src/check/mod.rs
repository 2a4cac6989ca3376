//! Verification against the NASA NESC 6-DOF check-cases (NASA/TM-2015-218675).
//!
//! The case definitions (`check_cases/*.json`, written by us from the case descriptions)
//! are compiled in ([`crate::cases`]), so every platform can run them without files. NASA's
//! reference data is passed in as text: the CLI and tests read it from disk, JS passes it
//! from `fetch` or `fs`. The same code computes the same figures everywhere.
//!
//! Before anything is compared, the files are vetted ([`vet`]): each case file pins the NASA
//! files it compares against by SHA-256, a pinned file whose digest differs is not used and
//! fails the case (`data-mismatch`), files that are not listed are ignored, and a case whose
//! listed files are not all there is `incomplete`. A damaged or foreign file therefore never
//! widens the family the trajectory is judged against.

mod binary;
mod compare;
pub mod interpret;
mod reference;
mod report;
mod spec;
mod stepwise;

pub use compare::{compare_channel, median_spread, ChannelReport, Floors, Rule, ROUNDOFF};
pub use reference::{compact_csv, nominal_time, print_resolution, tool_from_file_name, Column, ToolData};
pub use report::{calibration_totals, format_case_summary, format_case_table, format_summary, Report};
pub use spec::{check_verification_section, CaseDef, Departure, Exclusion, VerificationSpec};
pub use stepwise::Verification;

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::atmosphere::Dispersion;
use crate::error::Result;
use crate::scenario::{Files, Scenario};
use crate::sim::{Recorder, Simulation};

/// How far the NASA tools' own US 1976 atmospheres depart from the Standard's defining
/// constants, measured at sea level from row 0 of case 9 among the tools that print full
/// precision (sims 04, 05 and 06): density +3.9e-6 (sim05 uses 0.0023769 slug/ft³ against
/// the Standard's 0.00237689077), pressure +1.03e-5 (sim04 prints 2116.2384 lbf/ft²
/// against 2116.2166), speed of sound −1.14e-6 (sim05's γR is 401.8734 m²/(s²·K) against
/// γR*/M0 = 401.8743). aloft implements the defining constants exactly; a trajectory that
/// differs from a tool's by less than the effect of this spread cannot be told apart from it.
/// These are properties of the tools (the same in every case they ran), and
/// `tests/nesc.rs` checks them against the files.
pub const TOOL_ATMOSPHERE_SPREAD: Dispersion = Dispersion {
    density: 1.0 + 3.9e-6,
    pressure: 1.0 + 1.03e-5,
    temperature: 1.0,
    speed_of_sound: 1.0 - 1.14e-6,
};

/// Ids of every built-in case, in order.
#[must_use]
pub fn case_ids() -> Vec<&'static str> {
    crate::cases::ids()
}

/// The built-in definition of case `id`; `models` provides NASA's DAVE-ML files it names.
///
/// # Errors
/// [`crate::Error::UnknownCase`] for an id without a definition; a model file that cannot
/// be read.
pub fn case(id: &str, models: &dyn Files) -> Result<CaseDef> {
    CaseDef::from_json(crate::cases::json(id)?, models).map_err(|e| crate::cases::in_case_file(id, e))
}

/// How case `id` is compared with NASA's data, read without building its scenario (no model
/// files needed).
///
/// # Errors
/// [`crate::Error::UnknownCase`].
pub fn case_spec(id: &str) -> Result<VerificationSpec> {
    let v = crate::scenario::parse_json(crate::cases::json(id)?)
        .map_err(|e| crate::cases::in_case_file(id, e))?;
    VerificationSpec::from_value(&v).map_err(|e| crate::cases::in_case_file(id, e))
}

/// The twin of `scenario` whose atmosphere is the scenario's own, dispersed by
/// [`TOOL_ATMOSPHERE_SPREAD`]: the distance between the two runs is the atmosphere floor of
/// the family test. The dispersion is composed with whatever the scenario's atmosphere is,
/// so a scenario with a wrong atmosphere is judged with that wrong atmosphere in both runs.
#[must_use]
pub fn dispersed(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    s.planet.atmosphere = s.planet.atmosphere.dispersed(&TOOL_ATMOSPHERE_SPREAD);
    s
}

/// The recording of [`dispersed`]`(scenario)` run to its duration.
///
/// # Errors
/// A failed simulation.
pub fn dispersed_run(scenario: &Scenario) -> Result<Recorder> {
    let mut sim = Simulation::new(dispersed(scenario))?;
    sim.run()?;
    Ok(sim.recorder().clone())
}

/// Run a scenario to its duration as defined and as its [`dispersed`] twin. Returns the
/// finished nominal simulation and the twin's recording.
///
/// # Errors
/// A failed simulation.
pub fn run_scenario(scenario: Scenario) -> Result<(Simulation, Recorder)> {
    let twin = dispersed_run(&scenario)?;
    let mut sim = Simulation::new(scenario)?;
    sim.run()?;
    Ok((sim, twin))
}

/// [`run_scenario`] for a built-in case.
///
/// # Errors
/// Unknown case, a model file that cannot be read, or a failed simulation.
pub fn run_case(id: &str, models: &dyn Files) -> Result<(Simulation, Recorder)> {
    run_scenario(case(id, models)?.scenario)
}

/// SHA-256 of a file's bytes, lowercase hex.
#[must_use]
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    let mut s = String::with_capacity(64);
    for b in digest {
        s.push(char::from(b"0123456789abcdef"[usize::from(b >> 4)]));
        s.push(char::from(b"0123456789abcdef"[usize::from(b & 15)]));
    }
    s
}

/// A pinned file whose digest is not the one the case file lists.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Mismatch {
    /// File name.
    pub file: String,
    /// The SHA-256 the case file lists.
    pub expected: String,
    /// The SHA-256 of the file given.
    pub found: String,
}

/// What was done with the NASA files given for a case.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DataReport {
    /// Whether the case file pins its reference files by digest.
    pub pinned: bool,
    /// Files compared against (their digests matched, or the case is not pinned).
    pub used: Vec<String>,
    /// Listed files that were not given.
    pub missing: Vec<String>,
    /// Listed files whose digest differs: not used, and the case fails.
    pub mismatched: Vec<Mismatch>,
    /// Files of this case that the case file does not list: not used.
    pub ignored: Vec<String>,
}

/// Check the files given for a case against its pins and parse the ones that may be used.
/// `files` holds `(file name, CSV text)`; files of other cases are ignored.
///
/// # Errors
/// [`crate::Error::Data`] naming the file and line of a usable file that cannot be read.
pub fn vet(spec: &VerificationSpec, files: &[(String, String)]) -> Result<(Vec<ToolData>, DataReport)> {
    let mut report = DataReport {
        pinned: spec.pinned(),
        ..DataReport::default()
    };
    let mut tools = Vec::new();
    for (name, text) in files {
        let Some(tool) = tool_from_file_name(&spec.id, name) else {
            continue;
        };
        if spec.pinned() {
            let Some(expected) = spec.files.get(name) else {
                report.ignored.push(name.clone());
                continue;
            };
            let found = sha256_hex(text.as_bytes());
            if &found != expected {
                report.mismatched.push(Mismatch {
                    file: name.clone(),
                    expected: expected.clone(),
                    found,
                });
                continue;
            }
        }
        if tools.iter().any(|t: &ToolData| t.tool == tool) {
            return Err(crate::Error::Data {
                file: name.clone(),
                line: 0,
                message: format!("a second file for sim {tool} of case {}", spec.id),
            });
        }
        tools.push(ToolData::parse(&tool, name, text)?);
        report.used.push(name.clone());
    }
    report.missing = spec
        .files
        .keys()
        .filter(|f| !files.iter().any(|(n, _)| n == *f))
        .cloned()
        .collect();
    tools.sort_by(|a, b| a.tool.cmp(&b.tool));
    report.used.sort();
    report.ignored.sort();
    Ok((tools, report))
}

/// Outcome of one case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Every compared channel passes the family test against every listed file.
    Pass,
    /// At least one channel fails.
    Fail,
    /// No NASA data for this case was given, and the case file pins none.
    NoData,
    /// A listed file's digest differs from the one pinned: the data cannot be trusted.
    DataMismatch,
    /// Some (or all) of the listed files were not given; the channels are compared with the
    /// ones that were, but the case is not verified.
    Incomplete,
    /// Every compared channel has a single tool ([`Rule::Single`]): compared and reported, no
    /// verdict. Neither a pass nor a failure.
    Compared,
}

impl Status {
    /// Whether this outcome fails a verification run.
    #[must_use]
    pub fn is_failure(self) -> bool {
        matches!(self, Self::Fail | Self::DataMismatch | Self::Incomplete)
    }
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
    /// Tools whose files were compared.
    pub tools: Vec<String>,
    /// What was done with the files given.
    pub data: DataReport,
    /// Tools left out, with reasons.
    pub excluded: Vec<Exclusion>,
    /// Tools' measured departures from the case's files (compared all the same).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub departures: Vec<Departure>,
    /// Per-channel figures, in the case file's order.
    pub channels: Vec<ChannelReport>,
    /// Compared channels that no tool reports.
    pub missing: Vec<String>,
    /// FNV-1a digest of every recorded value of our run (hex), for determinism checks.
    pub digest: String,
    /// Set when our run ended before the case's duration (a stop condition, ground contact,
    /// a state that could not go on): the case is compared only to there, so it fails.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ended_early: Option<String>,
    /// The interpretation of the case's documented ambiguities these figures are for (the
    /// first that passes, else the files as written); `None` for a case without any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interpretation: Option<String>,
    /// Every interpretation flown, with its outcome (empty for a case without any).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub interpretations: Vec<InterpretationResult>,
    /// Each NASA tool judged against the others by the same rule, over the case's channels
    /// that leave it a family of two or more.
    #[serde(default)]
    pub calibration: Vec<ToolCalibration>,
}

/// The outcome of one interpretation of a case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterpretationResult {
    /// Its name (`"as written"`, `"8b closed-loop trim"`).
    pub name: String,
    /// Its outcome.
    pub status: Status,
    /// Channels a rule judged that pass.
    #[serde(deserialize_with = "count")]
    pub passing: usize,
    /// Channels a rule judged (and compared channels no tool reports).
    #[serde(deserialize_with = "count")]
    pub judged: usize,
    /// Its channels that fail.
    pub failing: Vec<String>,
    /// Digest of its recording.
    pub digest: String,
    /// Why it could not be flown, when it could not (a trim that fails, say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// One NASA tool judged against the others.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ToolCalibration {
    /// Tool number.
    pub tool: String,
    /// Channels it was judged on.
    #[serde(deserialize_with = "count")]
    pub judged: usize,
    /// Of those, the ones it passes.
    #[serde(deserialize_with = "count")]
    pub passing: usize,
}

/// A count read back from a report: JS hands every number over as a double, so `30.0` is 30;
/// a fraction, a negative or a non-finite number is refused.
fn count<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<usize, D::Error> {
    let x = f64::deserialize(d)?;
    if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x <= 9_007_199_254_740_992.0 {
        // In range and whole: exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(x as usize)
    } else {
        Err(serde::de::Error::custom(format!("expected a count, found {x}")))
    }
}

impl CaseReport {
    /// Channels a rule judged, and of those the ones that pass (missing channels count as
    /// judged and failing).
    #[must_use]
    pub fn judged_counts(&self) -> (usize, usize) {
        let judged = self.channels.iter().filter(|c| c.judged_by_rule()).count() + self.missing.len();
        let passing = self.channels.iter().filter(|c| c.pass).count();
        (judged, passing)
    }
}

/// Run a built-in case and compare it with the NASA tools' files (see [`verify`]).
///
/// # Errors
/// Unknown case, a model file that cannot be read, unreadable CSV (naming the file and
/// line), or a failed simulation.
pub fn verify_case(id: &str, files: &[(String, String)], models: &dyn Files) -> Result<CaseReport> {
    verify(&case(id, models)?, files)
}

/// Run a case's simulation and compare it with the NASA tools' files.
///
/// `files` holds `(file name, CSV text)` pairs; names follow NASA's
/// `Atmos_<id>_sim_<nn>.csv`, and files of other cases are ignored. The files are vetted
/// against the case's pins first ([`vet`]). With no files an unpinned case still runs and
/// reports [`Status::NoData`]. A case with interpretations is flown under each
/// ([`verify_vetted`]).
///
/// # Errors
/// Unreadable CSV (naming the file and line), or a failed simulation of the files as
/// written.
pub fn verify(case: &CaseDef, files: &[(String, String)]) -> Result<CaseReport> {
    let (tools, data) = vet(&case.spec, files)?;
    Ok(verify_vetted(case, &tools, data)?.0)
}

/// Fly every interpretation of a case ([`CaseDef::variants`], the files as written first) and
/// compare each with already-vetted tool data. The report is that of the first interpretation
/// that passes (or is compared without a verdict), else of the files as written, and lists
/// every interpretation's outcome; the simulation returned is the one reported.
///
/// # Errors
/// A failed simulation of the files as written. An other interpretation that cannot be
/// flown (its trim fails, say) is reported as failing, with its error.
pub fn verify_vetted(
    case: &CaseDef,
    tools: &[ToolData],
    data: DataReport,
) -> Result<(CaseReport, Simulation)> {
    let mut v = Verification::new(case, !tools.is_empty(), data);
    v.advance(f64::INFINITY, tools, &|| 0.0)?;
    let (report, sim, _) = v.finish()?;
    Ok((report, sim))
}

/// Compare a finished simulation of a check-case (and its dispersed twin, see
/// [`run_scenario`]) with already-vetted tool data.
#[must_use]
pub fn compare_case(
    spec: &VerificationSpec,
    sim: &Simulation,
    twin: &Recorder,
    tools: &[ToolData],
    data: DataReport,
) -> CaseReport {
    let scenario = sim.scenario();
    let refs: Vec<&ToolData> = tools.iter().collect();
    let mut channels = Vec::new();
    let mut missing = Vec::new();
    if !tools.is_empty() {
        for name in &spec.channels {
            match compare_channel(sim.recorder(), twin, name, &refs, spec) {
                Some(c) => channels.push(c),
                None => missing.push(name.clone()),
            }
        }
    }
    // A run that ended before the case's duration was compared only to where it ended: a
    // wrong model that stops early (on the ground, at a condition) must not pass on the
    // part it flew.
    let ended_early = (sim.time() < scenario.duration).then(|| {
        let why = sim
            .stop()
            .map_or_else(|| "it was not run to the end".to_string(), |s| s.message.clone());
        format!(
            "the run ended at t = {} s, before the case's {} s ({why}): compared only to there",
            sim.time(),
            scenario.duration
        )
    });
    let judged = channels.iter().any(ChannelReport::judged_by_rule);
    let status = if !data.mismatched.is_empty() {
        Status::DataMismatch
    } else if !data.missing.is_empty() {
        Status::Incomplete
    } else if tools.is_empty() {
        Status::NoData
    } else if ended_early.is_some() || !missing.is_empty() || channels.iter().any(ChannelReport::fails) {
        Status::Fail
    } else if judged {
        Status::Pass
    } else {
        Status::Compared
    };
    let mut calibration: Vec<ToolCalibration> = Vec::new();
    for c in &channels {
        for (tool, &pass) in &c.calibration {
            let i = match calibration.iter().position(|x| &x.tool == tool) {
                Some(i) => i,
                None => {
                    calibration.push(ToolCalibration {
                        tool: tool.clone(),
                        judged: 0,
                        passing: 0,
                    });
                    calibration.len() - 1
                }
            };
            calibration[i].judged += 1;
            calibration[i].passing += usize::from(pass);
        }
    }
    calibration.sort_by(|a, b| a.tool.cmp(&b.tool));
    CaseReport {
        id: spec.id.clone(),
        name: scenario.name.clone(),
        status,
        tools: tools.iter().map(|t| t.tool.clone()).collect(),
        data,
        excluded: spec.exclude.clone(),
        departures: spec.departures.clone(),
        channels,
        missing,
        digest: format!("{:016x}", sim.recorder().digest()),
        ended_early,
        interpretation: None,
        interpretations: Vec::new(),
        calibration,
    }
}
