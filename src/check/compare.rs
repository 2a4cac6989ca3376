//! The family test and the quality figures of one case.
//!
//! On our output grid (the 10 Hz grid of the NASA files), for each compared channel:
//! - every NASA tool is interpolated to our sample times (wrapping angles);
//! - `distance` = max over time and tools of |ours − tool|;
//! - `diameter` = max over time and pairs of tools of |tool_a − tool_b|;
//! - pass when distance ≤ diameter + floor. The diameter is measured from printed values
//!   of models that each implement the standard constants slightly differently, so it is
//!   known only to a resolution; the floor is that resolution, the largest of:
//!   - the effect on this channel of the NASA tools' own spread in the US 1976 constants
//!     ([`super::TOOL_ATMOSPHERE_SPREAD`]), from a second run of the case with aloft's
//!     atmosphere dispersed by that spread;
//!   - the print resolution of the tools' files, [`PRINT_RESOLUTION`] of the channel's magnitude;
//!   - a floor written in the case file with its reason (for channels that are zero by
//!     symmetry, or a constant a tool rounds);
//! - `max_err` = max over time of |ours − median of the tools| and `t_max_err` its time;
//! - `envelope` = max over time of the farthest tool from the median; `ratio` = max_err / envelope;
//! - `rmse[tool]` = RMS of ours − tool over the common times, `rmse_avg` their mean.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::reference::ToolData;
use crate::math::wrap_deg;
use crate::scenario::VerificationSpec;
use crate::sim::{channel, Recorder};

/// Figures for one channel of one case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelReport {
    /// S-119 channel name.
    pub name: String,
    /// Unit of every figure below.
    pub unit: String,
    /// Max over time and tools of |ours − tool|.
    pub distance: f64,
    /// Max over time and pairs of tools of |tool_a − tool_b|.
    pub diameter: f64,
    /// The resolution added to the diameter (see the module documentation).
    pub floor: f64,
    /// Which rule set the floor: `"atmosphere"`, `"print"` or `"written"`.
    pub floor_basis: String,
    /// Max over time of |ours − median|.
    pub max_err: f64,
    /// Time of `max_err`, s.
    pub t_max_err: f64,
    /// Max over time of the farthest tool from the median.
    pub envelope: f64,
    /// `max_err / envelope`; `None` when the envelope is 0.
    pub ratio: Option<f64>,
    /// Mean of `rmse` over the tools.
    pub rmse_avg: f64,
    /// RMS of ours − tool, per tool.
    pub rmse: BTreeMap<String, f64>,
    /// Tools compared on this channel.
    pub tools: Vec<String>,
    /// Compared tools whose data does not cover the whole run (the channel fails then).
    pub incomplete: Vec<String>,
    /// Whether aloft is within the tools' diameter without the floor.
    pub within_family: bool,
    /// The family test: distance ≤ diameter + floor, every tool covering the whole run,
    /// and aloft's values finite.
    pub pass: bool,
}

/// Difference of two channel values (wrapped for angles).
#[inline]
fn diff(a: f64, b: f64, wraps: bool) -> f64 {
    if wraps {
        wrap_deg(a - b)
    } else {
        a - b
    }
}

/// The median of the tools' values at one instant and their lowest and highest, unwrapped
/// around the first for angles. `values` is reordered; `None` when it is empty.
#[must_use]
pub fn median_spread(values: &mut [f64], wraps: bool) -> Option<(f64, f64, f64)> {
    let reference = *values.first()?;
    if wraps {
        for v in values.iter_mut() {
            *v = reference + diff(*v, reference, true);
        }
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let median = if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    };
    Some((median, values[0], values[n - 1]))
}

/// Relative print resolution of the NASA files: the full-precision tools print 12 or
/// more significant digits (sim04 writes `31.3219424786`, sim01 `2.095564632546E7`), so
/// values that agree to 1e-11 of their magnitude cannot be told apart.
pub const PRINT_RESOLUTION: f64 = 1e-11;

/// Whether `tool` is left out of `channel` by the case file.
#[must_use]
pub fn is_excluded(spec: &VerificationSpec, tool: &str, channel: &str) -> bool {
    spec.exclude
        .iter()
        .any(|e| e.tool == tool && (e.channels.is_empty() || e.channels.iter().any(|c| c == channel)))
}

/// Compare one channel of our recording with the tools that report it.
/// Returns `None` when no tool reports the channel.
#[must_use]
///
/// `dispersed` is the same case run with the atmosphere dispersed by the tools' spread in
/// the standard's constants; its distance from `ours` is one of the floors.
pub fn compare_channel(
    ours: &Recorder,
    dispersed: &Recorder,
    name: &str,
    tools: &[&ToolData],
    spec: &VerificationSpec,
) -> Option<ChannelReport> {
    let def = channel(name)?;
    let wraps = def.wraps;
    let our = ours.channel(name)?;
    let atmosphere_floor = our
        .iter()
        .zip(dispersed.channel(name)?)
        .map(|(a, b)| diff(*a, *b, wraps).abs())
        .fold(0.0, f64::max);
    let times = ours.time();
    let tools: Vec<(&ToolData, &[f64])> = tools
        .iter()
        .filter(|t| !is_excluded(spec, &t.tool, name))
        .filter_map(|t| t.column(name).map(|c| (*t, c)))
        .collect();
    if tools.is_empty() {
        return None;
    }
    let n_tools = tools.len();
    let mut distance: f64 = 0.0;
    let mut diameter: f64 = 0.0;
    let mut max_err: f64 = 0.0;
    let mut t_max_err = 0.0;
    let mut envelope: f64 = 0.0;
    let mut sq = vec![0.0; n_tools];
    let mut count = vec![0usize; n_tools];
    let mut vals: Vec<Option<f64>> = vec![None; n_tools];
    let mut present: Vec<f64> = Vec::with_capacity(n_tools);
    let mut magnitude: f64 = 0.0;
    // A non-finite value of ours can never pass (NaN would vanish in max()).
    let mut finite = true;
    for (&t, &y) in times.iter().zip(our) {
        finite &= y.is_finite();
        for (slot, (td, col)) in vals.iter_mut().zip(&tools) {
            *slot = td.sample(col, t, wraps);
        }
        present.clear();
        for (i, v) in vals.iter().enumerate() {
            let Some(v) = *v else { continue };
            let d = diff(y, v, wraps).abs();
            distance = distance.max(d);
            magnitude = magnitude.max(v.abs());
            sq[i] += d * d;
            count[i] += 1;
            present.push(v);
            for w in vals[i + 1..].iter().flatten() {
                diameter = diameter.max(diff(v, *w, wraps).abs());
            }
        }
        let Some((m, lo, hi)) = median_spread(&mut present, wraps) else {
            continue;
        };
        let e = diff(y, m, wraps).abs();
        if e > max_err {
            max_err = e;
            t_max_err = t;
        }
        envelope = envelope.max(m - lo).max(hi - m);
    }
    // Every compared tool must cover the whole run: a short file would otherwise be
    // compared on the part it has and could hide a divergence.
    let incomplete: Vec<String> = tools
        .iter()
        .zip(&count)
        .filter(|(_, &c)| c < times.len())
        .map(|((td, _), _)| td.tool.clone())
        .collect();
    let mut rmse = BTreeMap::new();
    for (i, (td, _)) in tools.iter().enumerate() {
        if count[i] > 0 {
            rmse.insert(td.tool.clone(), (sq[i] / count[i] as f64).sqrt());
        }
    }
    let rmse_avg = if rmse.is_empty() {
        0.0
    } else {
        rmse.values().sum::<f64>() / rmse.len() as f64
    };
    let written = spec
        .floors
        .iter()
        .find(|f| f.channel == name)
        .map_or(0.0, |f| f.value);
    let print = PRINT_RESOLUTION * magnitude;
    let (floor, floor_basis) = [
        (atmosphere_floor, "atmosphere"),
        (print, "print"),
        (written, "written"),
    ]
    .into_iter()
    .fold((0.0, "print"), |best, c| if c.0 > best.0 { c } else { best });
    Some(ChannelReport {
        name: name.to_string(),
        unit: def.unit.to_string(),
        distance,
        diameter,
        floor,
        floor_basis: floor_basis.to_string(),
        max_err,
        t_max_err,
        envelope,
        ratio: (envelope > 0.0).then(|| max_err / envelope),
        rmse_avg,
        rmse,
        tools: tools.iter().map(|(t, _)| t.tool.clone()).collect(),
        within_family: finite && distance <= diameter,
        pass: finite && incomplete.is_empty() && distance <= diameter + floor,
        incomplete,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::sim::Simulation;

    /// A recorder holding case 1's time grid, and tools built from its own altitude.
    fn fixture() -> (Recorder, VerificationSpec) {
        let mut sim =
            Simulation::new(Scenario::from_json(crate::check::case_json("01").unwrap()).unwrap()).unwrap();
        sim.run_until(1.0).unwrap();
        (
            sim.recorder().clone(),
            sim.scenario().verification.clone().unwrap(),
        )
    }

    fn tool(name: &str, rec: &Recorder, channel: &str, f: impl Fn(f64, f64) -> f64) -> ToolData {
        let t = rec.time().to_vec();
        let v = rec
            .channel(channel)
            .unwrap()
            .iter()
            .zip(&t)
            .map(|(y, t)| f(*t, *y))
            .collect();
        ToolData {
            tool: name.into(),
            time: t,
            columns: vec![(channel.into(), v)],
        }
    }

    #[test]
    fn family_figures_on_a_known_spread() {
        let (rec, spec) = fixture();
        let c = "altitudeMsl_ft";
        // Tools at +1, -2 and +4 ft from us at every instant.
        let tools = [
            tool("01", &rec, c, |_, y| y + 1.0),
            tool("02", &rec, c, |_, y| y - 2.0),
            tool("03", &rec, c, |_, y| y + 4.0),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &rec, c, &refs, &spec).unwrap();
        assert!((r.distance - 4.0).abs() < 1e-9);
        assert!((r.diameter - 6.0).abs() < 1e-9);
        assert!((r.max_err - 1.0).abs() < 1e-9, "median is +1");
        assert!(
            (r.envelope - 3.0).abs() < 1e-9,
            "farthest tool from the median is 3 away"
        );
        assert!((r.ratio.unwrap() - 1.0 / 3.0).abs() < 1e-9);
        assert!((r.rmse["02"] - 2.0).abs() < 1e-9);
        assert!((r.rmse_avg - 7.0 / 3.0).abs() < 1e-9);
        assert!(r.pass);
        // Outside the family: both tools agree, and we are 3 ft away.
        let tools = [
            tool("01", &rec, c, |_, y| y + 3.0),
            tool("02", &rec, c, |_, y| y + 3.0),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &rec, c, &refs, &spec).unwrap();
        assert_eq!(r.diameter, 0.0);
        assert!(!r.pass);
    }

    #[test]
    fn angles_are_compared_across_the_wrap() {
        let (rec, spec) = fixture();
        let c = "longitude_deg";
        let tools = [
            tool("01", &rec, c, |_, _| 179.9),
            tool("02", &rec, c, |_, _| -179.9),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &rec, c, &refs, &spec).unwrap();
        assert!((r.diameter - 0.2).abs() < 1e-9, "{}", r.diameter);
        assert!((r.envelope - 0.1).abs() < 1e-9);
    }

    #[test]
    fn excluded_tools_do_not_count() {
        let (rec, mut spec) = fixture();
        let c = "altitudeMsl_ft";
        spec.exclude = vec![crate::scenario::Exclusion {
            tool: "02".into(),
            channels: vec![c.into()],
            reason: "test".into(),
        }];
        let tools = [
            tool("01", &rec, c, |_, y| y + 1.0),
            tool("02", &rec, c, |_, y| y + 100.0),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &rec, c, &refs, &spec).unwrap();
        assert_eq!(r.tools, vec!["01".to_string()]);
        assert!((r.distance - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_tool_that_does_not_cover_the_run_fails_the_channel() {
        let (rec, spec) = fixture();
        let c = "altitudeMsl_ft";
        let full = tool("01", &rec, c, |_, y| y + 1.0);
        let mut short = tool("02", &rec, c, |_, y| y - 1.0);
        short.time.truncate(3);
        short.columns[0].1.truncate(3);
        let r = compare_channel(&rec, &rec, c, &[&full, &short], &spec).unwrap();
        assert_eq!(r.incomplete, vec!["02".to_string()]);
        assert!(r.distance <= r.diameter, "inside the family where both report...");
        assert!(!r.pass, "...but a short file fails the channel");
    }

    #[test]
    fn within_family_tells_the_floor_apart() {
        let (rec, mut spec) = fixture();
        let c = "altitudeMsl_ft";
        spec.floors = vec![crate::scenario::Floor {
            channel: c.into(),
            value: 0.5,
            reason: "test".into(),
        }];
        // Two tools that agree, 0.25 ft from us: outside the zero diameter, inside the floor.
        let tools = [
            tool("01", &rec, c, |_, y| y + 0.25),
            tool("02", &rec, c, |_, y| y + 0.25),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &rec, c, &refs, &spec).unwrap();
        assert!(r.pass && !r.within_family);
        assert_eq!(r.floor_basis, "written");
    }
}
