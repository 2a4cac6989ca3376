//! The verification report: JSON for machines, a table for people.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::{CaseReport, Status};

/// The report of a verification run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// One entry per case, in the order asked for.
    pub cases: Vec<CaseReport>,
}

impl Report {
    /// Whether the run verifies: no case fails (a failed channel, a file whose digest differs,
    /// listed files missing), and at least one case was judged. A run that judged nothing
    /// (an empty data folder, files under the wrong names, only single-tool cases) proves
    /// nothing, so it does not pass.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.compared() > 0 && self.cases.iter().all(|c| !c.status.is_failure())
    }

    /// Number of cases a rule judged against NASA data (passing or not): not those without
    /// data, nor those compared with a single tool, which get no verdict.
    #[must_use]
    pub fn compared(&self) -> usize {
        self.cases
            .iter()
            .filter(|c| !matches!(c.status, Status::NoData | Status::Compared))
            .count()
    }

    /// The report as one JSON object.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a report always serialises")
    }

    /// One line per case ([`format_case_summary`]) followed by the summary: what
    /// `aloft verify --summary` prints instead of the per-channel tables.
    #[must_use]
    pub fn to_summary_text(&self, seconds: Option<f64>) -> String {
        let mut s = String::new();
        for c in &self.cases {
            s.push_str(&format_case_summary(c));
            s.push('\n');
        }
        s.push_str(&format_summary(self, seconds));
        s.push('\n');
        s
    }

    /// The readable table of every case followed by the summary line.
    #[must_use]
    pub fn to_text(&self, seconds: Option<f64>) -> String {
        let mut s = String::new();
        for c in &self.cases {
            s.push_str(&format_case_table(c));
            s.push('\n');
        }
        s.push_str(&format_summary(self, seconds));
        s.push('\n');
        s
    }
}

fn status_word(s: Status) -> &'static str {
    match s {
        Status::Pass => "PASS",
        Status::Fail => "FAIL",
        Status::NoData => "NO DATA",
        Status::DataMismatch => "DATA MISMATCH",
        Status::Incomplete => "INCOMPLETE",
        Status::Compared => "COMPARED (one tool: no verdict)",
    }
}

/// Compact number for the table: 4 significant digits.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if !x.is_finite() {
        "-".to_string()
    } else {
        format!("{x:.3e}")
    }
}

/// One case in one line: its verdict, the channels that pass of those judged, the largest
/// margin, the interpretation its figures are for, and the tools compared, as in
/// `Case 11 - F-16 ...: PASS, 31/31 judged channels pass, largest margin 0.48 (tools 04 05)`.
#[must_use]
pub fn format_case_summary(c: &CaseReport) -> String {
    let mut s = format!("Case {} - {}: {}", c.id, c.name, status_word(c.status));
    if c.status == Status::NoData {
        return s;
    }
    let (judged, passing) = c.judged_counts();
    let _ = write!(s, ", {passing}/{judged} judged channels pass");
    let largest = c
        .channels
        .iter()
        .filter_map(|ch| ch.margin)
        .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
    if let Some(m) = largest {
        let _ = write!(s, ", largest margin {}", margin(m));
    }
    if let Some(why) = &c.ended_early {
        let _ = write!(s, "; {why}");
    }
    let mut notes = Vec::new();
    if let Some(name) = &c.interpretation {
        notes.push(format!("interpretation '{name}'"));
    }
    notes.push(format!(
        "tools {}",
        if c.tools.is_empty() {
            "none".to_string()
        } else {
            c.tools.join(" ")
        }
    ));
    let _ = write!(s, " ({})", notes.join("; "));
    s
}

/// One case as a table: a title line, then one row per channel.
#[must_use]
pub fn format_case_table(c: &CaseReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Case {} - {}: {} (tools {})",
        c.id,
        c.name,
        status_word(c.status),
        if c.tools.is_empty() {
            "none".to_string()
        } else {
            c.tools.join(" ")
        }
    );
    for m in &c.data.mismatched {
        let _ = writeln!(
            s,
            "  {}: SHA-256 {} is not the {} this case pins: the file is not used",
            m.file, m.found, m.expected
        );
    }
    if !c.data.missing.is_empty() {
        let _ = writeln!(s, "  listed NASA files not found: {}", c.data.missing.join(", "));
    }
    if !c.data.ignored.is_empty() {
        let _ = writeln!(
            s,
            "  not listed in the case file, ignored: {}",
            c.data.ignored.join(", ")
        );
    }
    if c.status == Status::NoData {
        let _ = writeln!(
            s,
            "  no NASA data for this case in the data folder; the case ran (digest {})",
            c.digest
        );
        return s;
    }
    if !c.data.pinned {
        let _ = writeln!(
            s,
            "  this case's data is unpinned (its case file lists no SHA-256 digests yet): compared as given"
        );
    }
    if let Some(why) = &c.ended_early {
        let _ = writeln!(s, "  {why}");
    }
    for e in &c.excluded {
        let what = if e.channels.is_empty() {
            "all channels".to_string()
        } else {
            e.channels.join(", ")
        };
        let _ = writeln!(s, "  sim {} left out of {}: {}", e.tool, what, e.reason);
    }
    for d in &c.departures {
        let _ = writeln!(
            s,
            "  sim {} departs from the case's files (compared all the same): {}",
            d.tool, d.what
        );
    }
    if let Some(name) = &c.interpretation {
        let _ = writeln!(s, "  figures below: interpretation '{name}'");
        for r in &c.interpretations {
            let outcome = match &r.error {
                Some(e) => format!("could not be flown: {e}"),
                None if r.failing.is_empty() => format!(
                    "{}, {}/{} channels pass",
                    status_word(r.status),
                    r.passing,
                    r.judged
                ),
                None => format!(
                    "{}, {}/{} channels pass (fail: {})",
                    status_word(r.status),
                    r.passing,
                    r.judged,
                    r.failing.join(", ")
                ),
            };
            let _ = writeln!(s, "    interpretation '{}': {outcome}", r.name);
        }
    }
    let _ = writeln!(
        s,
        "  {:<34} {:<8} {:<6} {:>10} {:>10} {:>10} {:>10} {:>8} {:>10} {:>7} {:>10} {:>6}  result",
        "channel",
        "unit",
        "rule",
        "distance",
        "judged",
        "diameter",
        "floor",
        "margin",
        "max_err",
        "at t",
        "envelope",
        "ratio",
    );
    for ch in &c.channels {
        let _ = writeln!(
            s,
            "  {:<34} {:<8} {:<6} {:>10} {:>10} {:>10} {:>10} {:>8} {:>10} {:>7.1} {:>10} {:>6}  {}",
            ch.name,
            ch.unit,
            ch.rule.word(),
            num(ch.distance),
            num(ch.judged),
            num(ch.diameter),
            num(ch.floor),
            ch.margin.map_or("-".to_string(), margin),
            num(ch.max_err),
            ch.t_max_err,
            num(ch.envelope),
            ch.ratio.map_or("-".to_string(), |r| format!("{r:.2}")),
            result_word(ch),
        );
        if !ch.incomplete.is_empty() {
            let _ = writeln!(
                s,
                "  {:<34} sims {} do not cover the whole run: FAIL",
                "",
                ch.incomplete.join(", ")
            );
        }
    }
    for m in &c.missing {
        let _ = writeln!(s, "  {m:<34} no tool reports this channel: FAIL");
    }
    if !c.calibration.is_empty() {
        let cal: Vec<String> = c
            .calibration
            .iter()
            .map(|t| format!("sim{} {}/{}", t.tool, t.passing, t.judged))
            .collect();
        let _ = writeln!(
            s,
            "  calibration, each NASA tool against the others by the same rule: {}",
            cal.join(", ")
        );
    }
    s
}

/// A margin for the table: the judged distance over what the rule allows.
fn margin(m: f64) -> String {
    if m >= 1e4 {
        format!("{m:.1e}")
    } else if m >= 10.0 {
        format!("{m:.0}x")
    } else {
        format!("{m:.4}")
    }
}

/// A channel's result word for the table.
fn result_word(ch: &super::ChannelReport) -> String {
    if !ch.judged_by_rule() {
        return format!("compared ({:.2e} of scale)", ch.relative);
    }
    match (ch.pass, ch.within_family) {
        (true, true) => "pass".into(),
        (true, false) => "pass (floor)".into(),
        (false, _) => match ch.margin {
            Some(m) if m.is_finite() && m < 10.0 => format!("FAIL by {:.2} %", (m - 1.0) * 100.0),
            Some(m) => format!("FAIL {}", margin(m)),
            None => "FAIL".into(),
        },
    }
}

/// NASA's tools against each other, totalled over the report: (tool-channels judged, passing),
/// and per tool.
#[must_use]
pub fn calibration_totals(r: &Report) -> (usize, usize, Vec<(String, usize, usize)>) {
    let mut per: Vec<(String, usize, usize)> = Vec::new();
    for t in r.cases.iter().flat_map(|c| &c.calibration) {
        match per.iter_mut().find(|p| p.0 == t.tool) {
            Some(p) => {
                p.1 += t.judged;
                p.2 += t.passing;
            }
            None => per.push((t.tool.clone(), t.judged, t.passing)),
        }
    }
    per.sort();
    let judged = per.iter().map(|p| p.1).sum();
    let passing = per.iter().map(|p| p.2).sum();
    (judged, passing, per)
}

/// The summary: the calibration line (when a family of three or more was compared), then the
/// verdict line.
#[must_use]
pub fn format_summary(r: &Report, seconds: Option<f64>) -> String {
    let count = |st: Status| r.cases.iter().filter(|c| c.status == st).count();
    let bad_data = count(Status::DataMismatch) + count(Status::Incomplete);
    let channels: Vec<&super::ChannelReport> = r.cases.iter().flat_map(|c| &c.channels).collect();
    let judged = channels.iter().filter(|x| x.judged_by_rule()).count()
        + r.cases.iter().map(|c| c.missing.len()).sum::<usize>();
    let passed = channels.iter().filter(|x| x.pass).count();
    let within = channels.iter().filter(|x| x.pass && x.within_family).count();
    let single = channels.iter().filter(|x| !x.judged_by_rule()).count();
    let by_rule = |rule: super::Rule| {
        let of: Vec<_> = channels.iter().filter(|x| x.rule == rule).collect();
        (of.iter().filter(|x| x.pass).count(), of.len())
    };
    let verdict = if r.compared() == 0 && count(Status::Compared) > 0 {
        "NO VERDICT (single-tool comparisons only)"
    } else if r.compared() == 0 {
        "NOTHING COMPARED"
    } else if !r.passed() {
        "NOT VERIFIED"
    } else {
        "VERIFIED"
    };
    let mut s = format!(
        "{verdict}: {} cases: {} pass, {} fail, {} no data",
        r.cases.len(),
        count(Status::Pass),
        count(Status::Fail),
        count(Status::NoData),
    );
    if count(Status::Compared) > 0 {
        let _ = write!(
            s,
            ", {} compared without a verdict (one tool)",
            count(Status::Compared)
        );
    }
    if bad_data > 0 {
        let _ = write!(s, ", {bad_data} with untrusted or missing data");
    }
    let (fp, ft) = by_rule(super::Rule::Family);
    let (pp, pt) = by_rule(super::Rule::Pair);
    let _ = write!(
        s,
        "; {passed}/{judged} judged channels pass ({fp}/{ft} by the family rule, {pp}/{pt} by the pair rule; {within} within the tools' diameter, {} by its resolution floor)",
        passed - within
    );
    if single > 0 {
        let _ = write!(s, ", {single} single-tool channels compared");
    }
    if let Some(t) = seconds {
        let _ = write!(s, " ({t:.2} s)");
    }
    // How NASA's own tools fare under the same rule comes first; the verdict line is last.
    let (cj, cp, per) = calibration_totals(r);
    if cj > 0 {
        let tools: Vec<String> = per.iter().map(|(t, j, p)| format!("sim{t} {p}/{j}")).collect();
        s = format!(
            "Calibration: NASA's tools, each judged against the others by the same rule, pass {cp}/{cj} tool-channels ({})\n{s}",
            tools.join(", ")
        );
    }
    s
}
