//! The family test and the quality figures of one case.
//!
//! On our output grid (the 10 Hz grid of the NASA files), for each compared channel:
//! - every NASA tool is interpolated to our sample times (wrapping angles);
//! - `distance` = max over time and tools of |ours − tool|;
//! - `diameter` = max over time and pairs of tools of |tool_a − tool_b|;
//! - pass when distance ≤ diameter + floor. The diameter is measured from printed values
//!   of simulations that each implement the standard constants slightly differently, so it
//!   is known only to a resolution; the floor is that resolution, the sum of three bounds,
//!   each a rule written once here and applied to every case alike:
//!   - **roundoff**: [`ROUNDOFF`] of the channel's scale ([`crate::channels::Scale`]: the
//!     magnitude of its vector over the run and the tools for a vector component, 180° for
//!     an angle, its own magnitude for a scalar). Every tool computes in double precision, and
//!     a component that is zero by symmetry is the roundoff of its vector's arithmetic;
//!   - **print**: three times the largest printed resolution among the tools (half a unit in
//!     the last digit the tool writes in that column, [`super::print_resolution`], times the
//!     column's magnitude): our distance to a tool carries one tool's rounding, the diameter
//!     two;
//!   - **atmosphere**: the change of the channel when the scenario's own atmosphere is
//!     dispersed by the NASA tools' spread in the US 1976 constants
//!     ([`super::TOOL_ATMOSPHERE_SPREAD`]), from the twin run [`super::run_scenario`] makes;
//! - `max_err` = max over time of |ours − median of the tools| and `t_max_err` its time;
//! - `envelope` = max over time of the farthest tool from the median; `ratio` = max_err / envelope;
//! - `rmse[tool]` = RMS of ours − tool over the common times, `rmse_avg` their mean.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::reference::ToolData;
use super::spec::VerificationSpec;
use crate::channels::{channel, Scale};
use crate::math::wrap_deg;
use crate::sim::Recorder;

/// Relative roundoff of a double-precision trajectory, as a bound for every tool in the
/// family, whose steps are not known: 10⁵ integration steps (the longest check-case, 180 s,
/// at 1.8 ms, five times finer than the finest rows NASA's files carry, 0.01 s), each
/// rounding the state at the unit roundoff 2⁻⁵³ ≈ 1.1e-16 of its magnitude, so 10⁵ × 1.1e-16
/// ≈ 1e-11 of a channel's scale is below what such a simulation resolves. (aloft's own cases
/// step at 0.01 s, under 2 × 10⁴ steps.)
pub const ROUNDOFF: f64 = 1e-11;

/// The three bounds the floor is the sum of, in the channel's units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Floors {
    /// [`ROUNDOFF`] × the channel's scale.
    pub roundoff: f64,
    /// Three times the largest printed resolution among the tools.
    pub print: f64,
    /// The change of the channel under the tools' atmosphere spread.
    pub atmosphere: f64,
}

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
    /// The resolution added to the diameter: the sum of `floors`.
    pub floor: f64,
    /// The largest of the three floors: `"roundoff"`, `"print"` or `"atmosphere"`.
    pub floor_basis: String,
    /// The three floors.
    pub floors: Floors,
    /// The scale the roundoff floor is relative to (see [`crate::channels::Scale`]).
    pub scale: f64,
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

/// The scale of `name` among `tools`, from the rows of each that the comparison reads
/// (`rows[k]` for `tools[k]`; see [`Scale`]).
fn channel_scale(scale: Scale, name: &str, tools: &[&ToolData], rows: &[Vec<usize>]) -> f64 {
    let mut m: f64 = 0.0;
    for (t, rows) in tools.iter().zip(rows) {
        match scale {
            Scale::Angle => return 180.0,
            Scale::Own => {
                if let Some(c) = t.column(name) {
                    m = rows.iter().fold(m, |m, &i| m.max(c[i].abs()));
                }
            }
            Scale::Vector(members) => {
                let cols: Vec<&[f64]> = members.iter().filter_map(|c| t.column(c)).collect();
                for &i in rows {
                    let n2: f64 = cols.iter().map(|c| c[i] * c[i]).sum();
                    m = m.max(n2.sqrt());
                }
            }
        }
    }
    m
}

/// Compare one channel of our recording with the tools that report it.
/// Returns `None` when no tool reports the channel.
///
/// `twin` is the same scenario run with its atmosphere dispersed by the tools' spread in
/// the standard's constants; its distance from `ours` is the atmosphere floor.
#[must_use]
pub fn compare_channel(
    ours: &Recorder,
    twin: &Recorder,
    name: &str,
    tools: &[&ToolData],
    spec: &VerificationSpec,
) -> Option<ChannelReport> {
    let def = channel(name)?;
    let wraps = def.wraps;
    let our = ours.channel(name)?;
    let atmosphere_floor = our
        .iter()
        .zip(twin.channel(name)?)
        .map(|(a, b)| diff(*a, *b, wraps).abs())
        .fold(0.0, f64::max);
    let times = ours.time();
    let compared: Vec<&ToolData> = tools
        .iter()
        .filter(|t| !spec.is_excluded(&t.tool, name) && t.column(name).is_some())
        .copied()
        .collect();
    if compared.is_empty() {
        return None;
    }
    // A tool is interpolated to our sample times only between rows at most 1.5 of our
    // output intervals apart: a file sampled more coarsely than the grid it is compared on,
    // or with rows missing, has no value across the gap (the channel is then incomplete),
    // instead of a straight line that would widen the family (NASA's files are sampled at
    // the 10 Hz grid or finer).
    let max_gap = match times {
        [t0, t1, ..] => 1.5 * (t1 - t0),
        _ => f64::INFINITY,
    };
    // The floors read only the rows the comparison interpolates from, so a copy of the files
    // reduced to those rows (the web page's) gives the same figures.
    let rows: Vec<Vec<usize>> = compared
        .iter()
        .map(|t| {
            times
                .iter()
                .filter_map(|&x| t.bracket_within(x, max_gap))
                .flat_map(|(a, b)| [a, b])
                .collect()
        })
        .collect();
    let scale = channel_scale(def.scale, name, &compared, &rows);
    let print_floor = 3.0
        * compared
            .iter()
            .zip(&rows)
            .filter_map(|(t, rows)| {
                let col = t.column_def(name)?;
                let top = rows.iter().fold(0.0, |m: f64, &i| m.max(col.values[i].abs()));
                Some(col.resolution(rows.iter().copied()) * top)
            })
            .fold(0.0, f64::max);
    let tools: Vec<(&ToolData, &[f64])> = compared
        .iter()
        .filter_map(|t| t.column(name).map(|c| (*t, c)))
        .collect();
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
    // A non-finite value of ours can never pass (NaN would vanish in max()).
    let mut finite = true;
    for (&t, &y) in times.iter().zip(our) {
        finite &= y.is_finite();
        for (slot, (td, col)) in vals.iter_mut().zip(&tools) {
            *slot = td.sample_within(col, t, wraps, max_gap);
        }
        present.clear();
        for (i, v) in vals.iter().enumerate() {
            let Some(v) = *v else { continue };
            let d = diff(y, v, wraps).abs();
            distance = distance.max(d);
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
    let floors = Floors {
        roundoff: ROUNDOFF * scale,
        print: print_floor,
        atmosphere: atmosphere_floor,
    };
    let floor = floors.roundoff + floors.print + floors.atmosphere;
    let floor_basis = [
        (floors.roundoff, "roundoff"),
        (floors.print, "print"),
        (floors.atmosphere, "atmosphere"),
    ]
    .into_iter()
    .fold((-1.0, "roundoff"), |best, c| if c.0 > best.0 { c } else { best })
    .1;
    Some(ChannelReport {
        name: name.to_string(),
        unit: def.unit.to_string(),
        distance,
        diameter,
        floor,
        floor_basis: floor_basis.to_string(),
        floors,
        scale,
        max_err,
        t_max_err,
        envelope,
        ratio: (envelope > 0.0).then(|| max_err / envelope),
        rmse_avg,
        rmse,
        tools: tools.iter().map(|(t, _)| t.tool.clone()).collect(),
        within_family: finite && incomplete.is_empty() && distance <= diameter,
        pass: finite && incomplete.is_empty() && distance <= diameter + floor,
        incomplete,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Simulation;

    /// A recorder holding case 1's time grid, and tools built from its own altitude.
    fn fixture() -> (Recorder, VerificationSpec) {
        let v = crate::cases::without_model_files("01");
        let case = crate::check::CaseDef::from_value(&v, &crate::scenario::NoFiles).unwrap();
        let mut sim = Simulation::new(case.scenario).unwrap();
        sim.run_until(1.0).unwrap();
        (sim.recorder().clone(), case.spec)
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
        ToolData::new(name, t, vec![(channel.into(), v)])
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
        assert_eq!(r.scale, 180.0, "angles are relative to their range");
    }

    #[test]
    fn excluded_tools_do_not_count() {
        let (rec, mut spec) = fixture();
        let c = "altitudeMsl_ft";
        spec.exclude = vec![crate::check::Exclusion {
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
        short.columns[0].values.truncate(3);
        let r = compare_channel(&rec, &rec, c, &[&full, &short], &spec).unwrap();
        assert_eq!(r.incomplete, vec!["02".to_string()]);
        assert!(r.distance <= r.diameter, "inside the family where both report...");
        assert!(!r.pass, "...but a short file fails the channel");
        assert!(!r.within_family, "and it is not within the family either");
        // A file with rows missing in the middle (or sampled more coarsely than our grid)
        // has no value across the gap: interpolating over it would invent the values.
        let mut gapped = tool("02", &rec, c, |_, y| y - 1.0);
        let keep: Vec<usize> = (0..gapped.time.len()).filter(|&i| !(2..5).contains(&i)).collect();
        gapped.time = keep.iter().map(|&i| gapped.time[i]).collect();
        gapped.columns[0].values = keep.iter().map(|&i| gapped.columns[0].values[i]).collect();
        gapped.columns[0].marks = keep.iter().map(|&i| gapped.columns[0].marks[i]).collect();
        let r = compare_channel(&rec, &rec, c, &[&full, &gapped], &spec).unwrap();
        assert_eq!(r.incomplete, vec!["02".to_string()]);
        assert!(!r.pass);
    }

    #[test]
    fn a_component_zero_by_symmetry_gets_the_roundoff_of_its_vector() {
        let (rec, spec) = fixture();
        // The sphere of case 1 falls in the equatorial plane: its ECEF Z is zero by symmetry.
        // Two tools print Z as pure roundoff (±1e-17 ft) of a 2e7 ft position vector, we as
        // 1e-9 ft. The diameter is 2e-17, but the vector's roundoff is 2e-4 ft.
        let x = tool("01", &rec, "gePosition_ft_X", |_, y| y);
        let mk = |n: &str, v: f64| {
            let mut t = tool(n, &rec, "gePosition_ft_Z", move |_, _| v);
            t.columns.push(x.columns[0].clone());
            t
        };
        let mut ours = rec.clone();
        ours.map_channel("gePosition_ft_Z", |_| 1e-9);
        let (a, b) = (mk("01", 1e-17), mk("02", -1e-17));
        let r = compare_channel(&ours, &ours, "gePosition_ft_Z", &[&a, &b], &spec).unwrap();
        assert!(r.diameter < 1e-16 && !r.within_family);
        assert!((r.scale - 20_955_646.3).abs() < 1.0, "scale {}", r.scale);
        assert!((r.floors.roundoff - ROUNDOFF * r.scale).abs() < 1e-18);
        assert!(r.pass, "the position's own roundoff, not the component's");
        assert_eq!(r.floor_basis, "roundoff");
        // A component that is really off (1 mm) still fails.
        let (a, b) = (mk("01", 0.003), mk("02", 0.003));
        assert!(
            !compare_channel(&ours, &ours, "gePosition_ft_Z", &[&a, &b], &spec)
                .unwrap()
                .pass
        );
    }

    #[test]
    fn the_print_floor_is_three_times_the_coarsest_printed_resolution() {
        let (rec, spec) = fixture();
        let c = "altitudeMsl_ft";
        // A tool that prints 6 significant digits (half a unit: 5e-6 relative of ~30000 ft).
        let mut coarse = tool("01", &rec, c, |_, y| y + 0.05);
        coarse.columns[0].marks.fill(6); // six significant digits: half a unit is 5e-6

        let fine = tool("02", &rec, c, |_, y| y + 0.05);
        let r = compare_channel(&rec, &rec, c, &[&coarse, &fine], &spec).unwrap();
        let top = rec
            .channel(c)
            .unwrap()
            .iter()
            .fold(0.0, |m: f64, v| m.max(v.abs()))
            + 0.05;
        assert!(
            (r.floors.print - 3.0 * 5e-6 * top).abs() < 1e-9,
            "{}",
            r.floors.print
        );
        assert_eq!(r.floor_basis, "print");
        assert!(
            r.pass && !r.within_family,
            "0.05 ft off two agreeing tools, inside 0.45 ft"
        );
    }

    #[test]
    fn within_family_tells_the_floor_apart() {
        let (rec, spec) = fixture();
        let c = "altitudeMsl_ft";
        // The twin run 0.5 ft away gives an atmosphere floor of 0.5 ft. Two tools that agree,
        // 0.25 ft from us: outside the zero diameter, inside the floor.
        let mut twin = rec.clone();
        twin.map_channel(c, |v| v + 0.5);
        let tools = [
            tool("01", &rec, c, |_, y| y + 0.25),
            tool("02", &rec, c, |_, y| y + 0.25),
        ];
        let refs: Vec<&ToolData> = tools.iter().collect();
        let r = compare_channel(&rec, &twin, c, &refs, &spec).unwrap();
        assert!(r.pass && !r.within_family);
        assert_eq!(r.floor_basis, "atmosphere");
        assert!((r.floors.atmosphere - 0.5).abs() < 1e-9);
    }
}
