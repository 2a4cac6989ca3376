//! Check-case definitions: a scenario plus how it is verified against NASA's data.
//!
//! A case file (`check_cases/*.json`) is a scenario with a `verification` section. The
//! scenario reader leaves that section to this module, so the simulation knows nothing of
//! verification and the verification settings live here, beside the code that uses them.
//!
//! ```json
//! "verification": {
//!   "folder": "Atmos_01_DroppedSphere",
//!   "files": { "Atmos_01_sim_01.csv": "<SHA-256 of the file as NASA distributes it>", ... },
//!   "channels": ["altitudeMsl_ft", ...],
//!   "exclude": [{ "tool": "02", "channels": [...], "reason": "..." }],
//!   "departures": [{ "tool": "06", "what": "..." }]
//! }
//! ```
//!
//! A departure is what a tool is measured to fly that the case's files do not define, said
//! in the reports beside the figures so that a distance it makes is read with its cause. It
//! changes nothing that is flown or judged: the tool stays in every comparison.
//!
//! There is no place for hand-written floors: every floor of the family test comes from the
//! rules in [`super::compare`], which give the same answer on data nobody has looked at.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::interpret::{self, Interpretation};
use crate::error::{Error, Result};
use crate::scenario::reader::Obj;
use crate::scenario::{Files, Scenario};

/// A tool (or one of its channels) left out of a case's comparison, with the reason (as the
/// case file gives it, and as reports say it).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Exclusion {
    /// NASA tool number as in the file names, for example `"02"`.
    pub tool: String,
    /// Channels it is left out of; empty means the whole case.
    pub channels: Vec<String>,
    /// Why (shown in reports): the outlier as CASES.md names it before any comparison.
    pub reason: String,
}

/// What a tool is measured to fly that the case's files do not define (said in reports; it
/// changes nothing flown or judged).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Departure {
    /// NASA tool number as in the file names, for example `"06"`.
    pub tool: String,
    /// What it flies, and where that is measured.
    pub what: String,
}

/// How a scenario is checked against NASA's data.
#[derive(Clone, Debug, PartialEq)]
pub struct VerificationSpec {
    /// NASA's folder name under `Atmospheric_checkcases/`, for example `Atmos_01_DroppedSphere`.
    pub folder: String,
    /// NASA's id of the case, as in its file names (`Atmos_<id>_sim_<nn>.csv`).
    pub id: String,
    /// The NASA files compared against, with the SHA-256 (lowercase hex) of each file as NASA
    /// distributes it. Empty: the case's data is not pinned yet (a case without data here).
    pub files: BTreeMap<String, String>,
    /// Channels compared.
    pub channels: Vec<String>,
    /// Tools or channels left out, with reasons.
    pub exclude: Vec<Exclusion>,
    /// How the case resolves the documented ambiguities it meets (CASES.md section 6), if it
    /// flies more than the files as written ([`super::interpret`]).
    pub interpretations: Vec<Interpretation>,
    /// Tools' measured departures from the case's files.
    pub departures: Vec<Departure>,
}

impl VerificationSpec {
    /// Whether `tool` is left out of `channel`.
    #[must_use]
    pub fn is_excluded(&self, tool: &str, channel: &str) -> bool {
        self.exclude
            .iter()
            .any(|e| e.tool == tool && (e.channels.is_empty() || e.channels.iter().any(|c| c == channel)))
    }

    /// Whether the case's reference files are pinned by digest.
    #[must_use]
    pub fn pinned(&self) -> bool {
        !self.files.is_empty()
    }
}

/// A check-case: the scenario and its verification.
#[derive(Clone, Debug)]
pub struct CaseDef {
    /// What to simulate: the case file as written.
    pub scenario: Scenario,
    /// How to compare it with NASA's data.
    pub spec: VerificationSpec,
    /// The other interpretations of the case's documented ambiguities, each named, with its
    /// scenario (empty for a case without interpretations).
    pub interpreted: Vec<(String, Scenario)>,
}

impl CaseDef {
    /// Every interpretation the case is verified under, named, the files as written first
    /// (named `"as written"`).
    pub fn variants(&self) -> impl Iterator<Item = (&str, &Scenario)> {
        std::iter::once(("as written", &self.scenario))
            .chain(self.interpreted.iter().map(|(n, s)| (n.as_str(), s)))
    }
}

impl CaseDef {
    /// Parse a case file: a scenario with a `verification` section; `files` provides the
    /// DAVE-ML models it names.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the field that is wrong, including a scenario without a
    /// `verification` section or without an `id`; a model file that cannot be read.
    pub fn from_json(text: &str, files: &dyn Files) -> Result<Self> {
        let v = crate::scenario::parse_json(text)?;
        Self::from_value(&v, files)
    }

    /// [`CaseDef::from_json`] for an already-decoded value.
    ///
    /// # Errors
    /// As [`CaseDef::from_json`].
    pub fn from_value(v: &Value, files: &dyn Files) -> Result<Self> {
        let scenario = Scenario::from_value(v, files)?;
        let spec = VerificationSpec::from_value(v)?;
        let mut interpreted = Vec::new();
        for variant in interpret::variants(&spec.interpretations).into_iter().skip(1) {
            let patched = interpret::apply(v, &spec.interpretations, &variant);
            let s = Scenario::from_value(&patched, files).map_err(|e| match e {
                Error::Scenario { path, message } => Error::Scenario {
                    path: format!("{path} (interpretation {})", variant.name),
                    message,
                },
                other => other,
            })?;
            interpreted.push((variant.name, s));
        }
        Ok(Self {
            scenario,
            spec,
            interpreted,
        })
    }
}

/// Check the `verification` section of a scenario's decoded value, when it has one, as
/// `aloft verify --scenario` reads it: what runs a scenario without verifying it (`aloft
/// run`, `new Simulation` in JS) refuses a section that verifying would refuse, rather than
/// letting a mistake in it go unseen. (The scenario reader leaves the section to `check`.)
///
/// # Errors
/// As [`VerificationSpec::from_value`].
pub fn check_verification_section(v: &Value) -> Result<()> {
    // Null is absent, as for every optional field (`{...caseScenario(id), verification:
    // undefined}` is how JS strips the section).
    if v.get("verification").is_some_and(|s| !s.is_null()) {
        VerificationSpec::from_value(v)?;
    }
    Ok(())
}

impl VerificationSpec {
    /// The `verification` section of a case file's decoded value, read without building its
    /// scenario (so without its model files).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the field that is wrong, including a value without a
    /// `verification` section or without an `id`.
    pub fn from_value(v: &Value) -> Result<Self> {
        let top = Obj::new(v, "")?;
        let section = top.opt_obj("verification")?.ok_or_else(|| {
            Error::scenario(
                "verification",
                "the scenario has no verification section (folder, files, channels), so there is nothing to compare it with",
            )
        })?;
        let id = top.opt_string("id")?.ok_or_else(|| {
            Error::scenario(
                "id",
                "a scenario with a verification section needs NASA's case id",
            )
        })?;
        parse_spec(section, id)
    }
}

fn parse_spec(o: Obj, id: &str) -> Result<VerificationSpec> {
    if o.get("floors").is_some() {
        return Err(o.err(
            "floors",
            "hand-written floors are not accepted: every floor of the family test comes from the rules \
             written once in aloft's check module (roundoff, print resolution, atmosphere constants); \
             see the README, How verification works",
        ));
    }
    let folder = o.string("folder")?.to_string();
    let mut files = BTreeMap::new();
    if let Some(map) = o.opt_obj("files")? {
        for (name, digest) in map.entries() {
            let path = map.path(name);
            if super::tool_from_file_name(id, name).is_none() {
                return Err(Error::scenario(
                    path,
                    format!("'{name}' is not one of case {id}'s NASA files (Atmos_{id}_sim_<nn>.csv)"),
                ));
            }
            let digest = digest
                .as_str()
                .ok_or_else(|| Error::scenario(&path, "expected the file's SHA-256 as 64 hex digits"))?;
            if digest.len() != 64
                || !digest
                    .bytes()
                    .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
            {
                return Err(Error::scenario(
                    path,
                    format!("'{digest}' is not a SHA-256 digest (64 lowercase hex digits)"),
                ));
            }
            files.insert(name.clone(), digest.to_string());
        }
        map.finish(&[])?;
    }
    let mut channels = Vec::new();
    for (i, c) in o.array("channels")?.iter().enumerate() {
        let path = format!("{}[{i}]", o.path("channels"));
        let name = c
            .as_str()
            .ok_or_else(|| Error::scenario(&path, "expected a channel name"))?;
        if crate::channels::channel(name).is_none() {
            return Err(Error::scenario(path, format!("unknown channel '{name}'")));
        }
        if channels.iter().any(|x| x == name) {
            return Err(Error::scenario(path, format!("'{name}' is listed twice")));
        }
        channels.push(name.to_string());
    }
    if channels.is_empty() {
        return Err(o.err("channels", "a verification compares at least one channel"));
    }
    let mut exclude = Vec::new();
    for eo in o.opt_objects("exclude")? {
        let eo = eo?;
        let tool = eo.string("tool")?.to_string();
        if tool.is_empty() || !tool.bytes().all(|b| b.is_ascii_digit()) {
            return Err(eo.err(
                "tool",
                format!("'{tool}' is not a NASA tool number such as \"02\""),
            ));
        }
        let reason = eo.string("reason")?.to_string();
        if reason.trim().is_empty() {
            return Err(eo.err("reason", "an exclusion needs its reason written"));
        }
        let mut chans = Vec::new();
        if let Some(cv) = eo.get("channels") {
            let ca = cv
                .as_array()
                .ok_or_else(|| eo.err("channels", "expected an array"))?;
            for c in ca {
                let name = c
                    .as_str()
                    .ok_or_else(|| eo.err("channels", "expected channel names"))?;
                if !channels.iter().any(|x| x == name) {
                    return Err(eo.err("channels", format!("'{name}' is not a compared channel")));
                }
                chans.push(name.to_string());
            }
        }
        eo.finish(&["tool", "channels", "reason"])?;
        exclude.push(Exclusion {
            tool,
            channels: chans,
            reason,
        });
    }
    let interpretations = match o.get("interpretations") {
        Some(v) => interpret::parse(v, &o.path("interpretations"))?,
        None => Vec::new(),
    };
    let mut departures = Vec::new();
    for dobj in o.opt_objects("departures")? {
        let dobj = dobj?;
        let tool = dobj.string("tool")?.to_string();
        let named = files
            .keys()
            .any(|name| super::tool_from_file_name(id, name).as_deref() == Some(tool.as_str()));
        if !named {
            return Err(dobj.err(
                "tool",
                format!("'{tool}' is not the tool of one of this case's files"),
            ));
        }
        let what = dobj.string("what")?.to_string();
        if what.trim().is_empty() {
            return Err(dobj.err("what", "a departure needs what the tool flies written"));
        }
        dobj.finish(&["tool", "what"])?;
        departures.push(Departure { tool, what });
    }
    o.finish(&[
        "folder",
        "files",
        "channels",
        "exclude",
        "interpretations",
        "departures",
    ])?;
    Ok(VerificationSpec {
        folder,
        id: id.to_string(),
        files,
        channels,
        exclude,
        interpretations,
        departures,
    })
}
