//! Channel plots against the NASA tools, drawn with `plotters` on any drawing backend
//! (the browser canvas in the web page; SVG or bitmaps natively).
//!
//! The figures are computed first ([`channel_figure`], [`ground_track`]) as plain data, then
//! drawn ([`draw_values`], [`draw_errors`], [`draw_track`]); the data half is tested natively.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::check::{median_spread, Rule, ToolData, VerificationSpec};
use crate::math::wrap_deg;
use crate::sim::{channel, Recorder};

/// The channels the web page draws first: the Euler angles and the geodetic position (their
/// values, their differences from the NASA median, and the ground track). A first visit of a
/// case downloads NASA's data of these channels only, and the rest when the verification table
/// is opened (`aloft web-data` writes the two parts).
pub const PAGE_CHANNELS: [&str; 6] = [
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "latitude_deg",
    "longitude_deg",
    "altitudeMsl_ft",
];

/// One curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Polyline pieces (split where an angle wraps at ±180°), each a list of (x, y).
    pub pieces: Vec<Vec<(f64, f64)>>,
}

/// A channel against time: aloft, every NASA tool, and the differences from the median of
/// the tools (aloft's and each tool's), so an outlier tool shows at a glance.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelFigure {
    /// Channel name.
    pub channel: String,
    /// Unit label.
    pub unit: String,
    /// aloft's curve.
    pub ours: Curve,
    /// The tool number of each entry of `tools` (`"05"`).
    pub tool_ids: Vec<String>,
    /// Each tool's curve.
    pub tools: Vec<Curve>,
    /// (t, aloft − median), on aloft's output grid where at least one tool reports.
    pub error: Curve,
    /// (t, tool − median) for each tool, on the same grid.
    pub tool_errors: Vec<Curve>,
    /// Where the verdict allows aloft to be, relative to the median (see [`Allowed`]); `None`
    /// for a channel no rule judged.
    pub band: Option<Band>,
    /// The run an edited scenario was edited from (the case as shown before), drawn faint
    /// beneath aloft's curve.
    pub baseline: Option<Curve>,
    /// The events that happened in aloft's run, (name, t): a rocket's burnouts and staging,
    /// marked on the time axis. Empty from [`channel_figure`]; the caller adds them.
    pub events: Vec<(String, f64)>,
}

/// What the verdict allows on a channel: the rule that judged it and the bound it judges by
/// (the report's diameter + floor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allowed {
    /// The rule (family or pair; a single tool's channel has no verdict, so no band).
    pub rule: Rule,
    /// Diameter + floor.
    pub bound: f64,
}

/// The band a rule allows, instant by instant, relative to the median of the tools. Family:
/// within `bound` of every tool, so from the highest tool − bound to the lowest + bound; pair:
/// within `bound` of the span between the two, from the lower − bound to the higher + bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Legend label: which rule, and what it allows.
    pub label: String,
    /// Pieces of (t, lowest allowed, highest allowed), split where a tool has no value.
    pub pieces: Vec<Vec<(f64, f64, f64)>>,
}

/// The band `allowed` gives at one instant from the tools' differences from the median there.
fn allowed_at(allowed: Allowed, errors: &[f64]) -> (f64, f64) {
    let lo = errors.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = errors.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let b = allowed.bound;
    match allowed.rule {
        Rule::Pair => (lo - b, hi + b),
        _ => (hi - b, lo + b),
    }
}

/// Split a series into pieces where a wrapping angle jumps by more than 180°.
fn pieces(points: impl Iterator<Item = (f64, f64)>, wraps: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in points {
        let last = out.last_mut().expect("never empty");
        if wraps {
            if let Some(&(_, y)) = last.last() {
                if (p.1 - y).abs() > 180.0 {
                    out.push(Vec::new());
                }
            }
        }
        out.last_mut().expect("never empty").push(p);
    }
    out.retain(|p| !p.is_empty());
    out
}

/// The tools that report `name` and are not excluded from it by `spec`, with the column.
fn used_tools<'a>(
    tools: &'a [ToolData],
    name: &str,
    spec: Option<&VerificationSpec>,
) -> Vec<(&'a ToolData, &'a [f64])> {
    tools
        .iter()
        .filter(|t| spec.is_none_or(|s| !s.is_excluded(&t.tool, name)))
        .filter_map(|t| t.column(name).map(|c| (t, c)))
        .collect()
}

/// The unit of channel `name` and whether it wraps at ±180°: a base channel's, or for a
/// vehicle's own signal (a control, a model output) the unit it is recorded in.
fn unit_of(ours: &Recorder, name: &str) -> Option<(String, bool)> {
    match channel(name) {
        Some(def) => Some((def.unit.to_string(), def.wraps)),
        None => {
            let i = ours.names().iter().position(|n| n == name)?;
            Some((ours.units()[i].clone(), false))
        }
    }
}

/// The figure of `name` for a finished run `ours` and the tools' data. Tools left out of
/// this channel by `spec` are left out here too. With `allowed` (the verdict's rule and bound
/// on this channel), the figure has the band it allows; with `baseline` (the run an edited
/// scenario was edited from), that run's curve of the channel.
#[must_use]
pub fn channel_figure(
    ours: &Recorder,
    tools: &[ToolData],
    name: &str,
    spec: Option<&VerificationSpec>,
    allowed: Option<Allowed>,
    baseline: Option<&Recorder>,
) -> Option<ChannelFigure> {
    let (unit, wraps) = unit_of(ours, name)?;
    let values = ours.channel(name)?;
    let times = ours.time();
    let used = used_tools(tools, name, spec);
    let mut error = Vec::new();
    let mut tool_errors: Vec<Vec<(f64, f64)>> = vec![Vec::new(); used.len()];
    let allowed = allowed.filter(|a| a.rule != Rule::Single);
    let mut band: Vec<Vec<(f64, f64, f64)>> = vec![Vec::new()];
    let mut at = Vec::with_capacity(used.len());
    let mut vals = Vec::with_capacity(used.len());
    let mut each = Vec::with_capacity(used.len());
    let diff = |a: f64, b: f64| if wraps { wrap_deg(a - b) } else { a - b };
    for (&t, &y) in times.iter().zip(values) {
        vals.clear();
        each.clear();
        for (td, col) in &used {
            let v = td.sample(col, t, wraps);
            each.push(v);
            vals.extend(v);
        }
        let Some((median, _, _)) = median_spread(&mut vals, wraps) else {
            continue;
        };
        error.push((t, diff(y, median)));
        at.clear();
        for (k, v) in each.iter().enumerate() {
            if let Some(v) = v {
                let e = diff(*v, median);
                tool_errors[k].push((t, e));
                at.push(e);
            }
        }
        // The rule judges every tool at every instant: where one has no value, no band.
        let last = band.last_mut().expect("never empty");
        match allowed {
            Some(a) if at.len() == used.len() => {
                let (lo, hi) = allowed_at(a, &at);
                last.push((t, lo, hi));
            }
            _ if !last.is_empty() => band.push(Vec::new()),
            _ => {}
        }
    }
    band.retain(|p| !p.is_empty());
    let label = |td: &ToolData| format!("sim {}", td.tool);
    Some(ChannelFigure {
        channel: name.to_string(),
        unit,
        ours: Curve {
            label: "aloft".into(),
            pieces: pieces(times.iter().copied().zip(values.iter().copied()), wraps),
        },
        tool_ids: used.iter().map(|(td, _)| td.tool.clone()).collect(),
        tools: used
            .iter()
            .map(|(td, col)| Curve {
                label: label(td),
                pieces: pieces(td.time.iter().copied().zip(col.iter().copied()), wraps),
            })
            .collect(),
        error: Curve {
            label: "aloft − median".into(),
            pieces: vec![error],
        },
        tool_errors: used
            .iter()
            .zip(tool_errors)
            .map(|((td, _), e)| Curve {
                label: format!("sim {} − median", td.tool),
                pieces: vec![e],
            })
            .collect(),
        band: allowed.map(|a| Band {
            label: match a.rule {
                Rule::Pair => "allowed (pair rule): within diameter + floor of the pair's span".into(),
                _ => "allowed (family rule): within diameter + floor of every tool".into(),
            },
            pieces: band,
        }),
        baseline: baseline.and_then(|b| {
            Some(Curve {
                label: "before the edit".into(),
                pieces: pieces(
                    b.time().iter().copied().zip(b.channel(name)?.iter().copied()),
                    wraps,
                ),
            })
        }),
        events: Vec::new(),
    })
}

/// What a figure shows at one time: aloft's recorded value and every tool's there.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Readout {
    /// Channel name.
    pub channel: String,
    /// Unit.
    pub unit: String,
    /// The output time nearest the one asked for, s (aloft's values are its recorded ones).
    pub t: f64,
    /// aloft's recorded value at `t`.
    pub aloft: f64,
    /// Median of the tools at `t` (what the verification compares with), if any reports.
    pub median: Option<f64>,
    /// aloft − median.
    pub error: Option<f64>,
    /// Each tool's value at `t`, interpolated as the verification does (exact at its samples).
    pub tools: Vec<ToolValue>,
}

/// One tool's value in a [`Readout`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ToolValue {
    /// Tool number.
    pub tool: String,
    /// Value at the readout's time (`None` outside the tool's time span).
    pub value: Option<f64>,
}

/// The values of channel `name` at the output time nearest `t`.
#[must_use]
pub fn readout(
    ours: &Recorder,
    tools: &[ToolData],
    name: &str,
    spec: Option<&VerificationSpec>,
    t: f64,
) -> Option<Readout> {
    let (unit, wraps) = unit_of(ours, name)?;
    let values = ours.channel(name)?;
    let times = ours.time();
    if times.is_empty() || !t.is_finite() {
        return None;
    }
    let i = times.partition_point(|&x| x < t);
    let i = match (i.checked_sub(1), times.get(i)) {
        (Some(j), Some(&after)) if t - times[j] <= after - t => j,
        (Some(j), None) => j,
        _ => i,
    };
    let (t, aloft) = (times[i], values[i]);
    let used = used_tools(tools, name, spec);
    let tool_values: Vec<ToolValue> = used
        .iter()
        .map(|(td, col)| ToolValue {
            tool: td.tool.clone(),
            value: td.sample(col, t, wraps),
        })
        .collect();
    let mut vals: Vec<f64> = tool_values.iter().filter_map(|v| v.value).collect();
    let median = median_spread(&mut vals, wraps).map(|m| m.0);
    Some(Readout {
        channel: name.to_string(),
        unit,
        t,
        aloft,
        median,
        error: median.map(|m| if wraps { wrap_deg(aloft - m) } else { aloft - m }),
        tools: tool_values,
    })
}

/// Ground track: longitude against latitude, for aloft and each tool.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackFigure {
    /// aloft's track (x = longitude, y = latitude, degrees).
    pub ours: Curve,
    /// The tool number of each entry of `tools`.
    pub tool_ids: Vec<String>,
    /// Each tool's track.
    pub tools: Vec<Curve>,
}

/// Longitudes made continuous: each the one of the values 360° apart nearest the one before,
/// the first the one nearest `near`. A track across the date line (case 16) or circling a
/// pole (case 15) is then one line, not pieces at both edges of a ±180° map.
fn continuous(lon: &[f64], near: f64) -> Vec<f64> {
    let mut prev = near;
    lon.iter()
        .map(|&l| {
            if l.is_finite() {
                prev += wrap_deg(l - prev);
                prev
            } else {
                l
            }
        })
        .collect()
}

/// The ground track of a run and the tools that report latitude and longitude, longitudes
/// continuous from aloft's start (`continuous`): past ±180° they go on (181° is −179°).
#[must_use]
pub fn ground_track(ours: &Recorder, tools: &[ToolData]) -> Option<TrackFigure> {
    let ours_lon = ours.channel("longitude_deg")?;
    let start = ours_lon.iter().copied().find(|l| l.is_finite()).unwrap_or(0.0);
    let track = |lon: &[f64], lat: &[f64]| {
        let piece: Vec<(f64, f64)> = continuous(lon, start)
            .into_iter()
            .zip(lat.iter().copied())
            .collect();
        if piece.is_empty() {
            Vec::new()
        } else {
            vec![piece]
        }
    };
    let with_track: Vec<&ToolData> = tools
        .iter()
        .filter(|t| t.column("longitude_deg").is_some() && t.column("latitude_deg").is_some())
        .collect();
    Some(TrackFigure {
        ours: Curve {
            label: "aloft".into(),
            pieces: track(ours_lon, ours.channel("latitude_deg")?),
        },
        tool_ids: with_track.iter().map(|t| t.tool.clone()).collect(),
        tools: with_track
            .iter()
            .map(|t| Curve {
                label: format!("sim {}", t.tool),
                pieces: track(
                    t.column("longitude_deg").unwrap_or_default(),
                    t.column("latitude_deg").unwrap_or_default(),
                ),
            })
            .collect(),
    })
}

/// The track in a polar azimuthal equidistant projection about the pole on the side of aloft's
/// start: x and y in degrees of great circle from the pole, x toward 90° E and y toward 180°
/// (about the North Pole; about the South Pole y is toward 0°), so a circle around the pole
/// (case 15) is a circle.
#[must_use]
pub fn polar(fig: &TrackFigure) -> TrackFigure {
    let north = fig.ours.pieces.iter().flatten().next().is_none_or(|p| p.1 >= 0.0);
    let project = |c: &Curve| Curve {
        label: c.label.clone(),
        pieces: c
            .pieces
            .iter()
            .map(|p| {
                p.iter()
                    .map(|&(lon, lat)| {
                        let (s, c) = (libm::sin(lon.to_radians()), libm::cos(lon.to_radians()));
                        if north {
                            ((90.0 - lat) * s, -(90.0 - lat) * c)
                        } else {
                            ((90.0 + lat) * s, (90.0 + lat) * c)
                        }
                    })
                    .collect()
            })
            .collect(),
    };
    TrackFigure {
        ours: project(&fig.ours),
        tool_ids: fig.tool_ids.clone(),
        tools: fig.tools.iter().map(project).collect(),
    }
}

/// Sizes for drawing, in backend pixels (scale them for high-density screens).
#[derive(Clone, Copy, Debug)]
pub struct Style {
    /// Pixels per CSS pixel.
    pub scale: f64,
}

impl Style {
    fn px(&self, v: f64) -> u32 {
        (v * self.scale).round().max(1.0) as u32
    }
    fn font(&self, v: f64) -> f64 {
        v * self.scale
    }
}

/// What part of a figure to show, and what to mark on it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct View {
    /// Time window (t0, t1), s; `None`: the whole run.
    pub window: Option<(f64, f64)>,
    /// Tool numbers not to draw.
    pub hidden: Vec<String>,
    /// A time to mark with a vertical line and a dot on each curve.
    pub cursor: Option<f64>,
    /// A time span being selected (drag to zoom), shaded.
    pub selection: Option<(f64, f64)>,
    /// A ground track in the polar projection ([`polar`], [`draw_polar`]).
    pub polar: bool,
}

/// Where a chart's plotting area sits on the canvas, in backend pixels, and what it spans,
/// so a user interface can turn a pointer position into a time.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Layout {
    /// Left edge of the plotting area.
    pub left: f64,
    /// Right edge.
    pub right: f64,
    /// Top edge.
    pub top: f64,
    /// Bottom edge.
    pub bottom: f64,
    /// The x value at the left edge (time, s, or longitude).
    pub x0: f64,
    /// The x value at the right edge.
    pub x1: f64,
    /// The y value at the bottom edge.
    pub y0: f64,
    /// The y value at the top edge.
    pub y1: f64,
}

/// aloft's colour (drawn wide and translucent, under the tools), and the tools' palette
/// (distinct for colour-blind readers first: the Okabe–Ito colours).
const OURS: RGBColor = RGBColor(0xd6, 0x27, 0x28);
/// The band the verdict allows, under every curve of a difference figure: a pale green
/// (#d8ecdf, opaque, so its pixels are one colour).
const BAND: RGBColor = RGBColor(0xd8, 0xec, 0xdf);
/// The events of a run (a rocket's burnouts and staging), lines across the time figures
/// (#b08a3e, opaque, a brown no curve, band or antialiased text has).
const EVENT: RGBColor = RGBColor(0xb0, 0x8a, 0x3e);
/// The run before an edit, faint beneath the edited one (#a0a8c8, a grey no antialiased text has).
const BEFORE: RGBColor = RGBColor(0xa0, 0xa8, 0xc8);
const PALETTE: [RGBColor; 7] = [
    RGBColor(0x00, 0x72, 0xb2),
    RGBColor(0xe6, 0x9f, 0x00),
    RGBColor(0x00, 0x9e, 0x73),
    RGBColor(0xcc, 0x79, 0xa7),
    RGBColor(0x56, 0xb4, 0xe9),
    RGBColor(0x44, 0x44, 0x44),
    RGBColor(0xd5, 0x5e, 0x00),
];

/// The colour of tool `id` (`"01"` .. `"06"`): fixed per tool, so a tool has the same colour
/// on every figure and in the page's toggles.
#[must_use]
pub fn tool_colour(id: &str) -> (u8, u8, u8) {
    let c = PALETTE[id.parse::<usize>().unwrap_or(0) % PALETTE.len()];
    (c.0, c.1, c.2)
}

fn colour(id: &str) -> RGBColor {
    let (r, g, b) = tool_colour(id);
    RGBColor(r, g, b)
}

/// Range of a set of values with a 5 % margin, never narrower than 1e-9 of the values'
/// magnitude (nor than 1e-9 absolute): a channel constant to roundoff plots as a flat line,
/// not as magnified floating-point noise.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let min_span = 1e-9 * lo.abs().max(hi.abs()).max(1.0);
    let (mid, span) = (0.5 * (lo + hi), (hi - lo).max(min_span));
    (mid - 0.55 * span, mid + 0.55 * span)
}

/// Tick label for `v` on the axis from `lo` to `hi`: enough decimals to tell ticks apart, and
/// one format for every tick of the axis (scientific notation, with the same number of digits,
/// when the axis's magnitude is very small or large).
fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let step = (hi - lo) / 5.0;
    // A tick at zero computed as 1e-21 is zero.
    if step <= 0.0 || v.abs() < 1e-6 * step {
        return "0".into();
    }
    let magnitude = lo.abs().max(hi.abs()).max(step);
    if !(1e-3..1e6).contains(&magnitude) {
        let digits = ((magnitude / step).log10().ceil().max(0.0) as usize).min(12);
        return format!("{v:.digits$e}");
    }
    let decimals = (-(step.log10().floor()) as i64).clamp(0, 12) as usize;
    format!("{v:.decimals$}")
}

/// x and y bounds of the points of `curves` whose x lies in `window`.
fn bounds<'a>(curves: impl Iterator<Item = &'a Curve>, window: Option<(f64, f64)>) -> (f64, f64, f64, f64) {
    let mut b = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for c in curves {
        for p in c.pieces.iter().flatten() {
            if window.is_some_and(|(a, z)| p.0 < a || p.0 > z) {
                continue;
            }
            b = (b.0.min(p.0), b.1.max(p.0), b.2.min(p.1), b.3.max(p.1));
        }
    }
    b
}

/// The pieces of a curve inside a time window (every point, when there is none).
fn clip(curve: &Curve, window: Option<(f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    match window {
        None => curve.pieces.clone(),
        Some((a, z)) => curve
            .pieces
            .iter()
            .map(|p| {
                p.iter()
                    .copied()
                    .filter(|q| q.0 >= a && q.0 <= z)
                    .collect::<Vec<_>>()
            })
            .filter(|p| !p.is_empty())
            .collect(),
    }
}

/// The value of a curve at time `t` (linear between its points), for the cursor's dots.
fn value_at(curve: &Curve, t: f64) -> Option<f64> {
    curve.pieces.iter().find_map(|p| {
        let i = p.partition_point(|q| q.0 < t);
        match (i.checked_sub(1).map(|j| p[j]), p.get(i)) {
            (_, Some(&(x, y))) if x == t => Some(y),
            (Some((x0, y0)), Some(&(x1, y1))) if x1 > x0 => Some(y0 + (y1 - y0) * (t - x0) / (x1 - x0)),
            _ => None,
        }
    })
}

type DrawResult = Result<(), String>;
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing failed: {e:?}")
}

/// One legend entry: its label, colour, and whether it is aloft's (wide) line or a band.
struct Entry {
    label: String,
    colour: RGBColor,
    ours: bool,
    fill: bool,
}

/// Average advance of a character of the 11 px sans-serif label font, in CSS pixels. Legend
/// rows are laid out with it instead of measured text, so the layout is the same on every
/// backend (and needs no font natively).
const CHAR_WIDTH: f64 = 6.4;

/// Lay legend entries out in rows across `width` backend pixels: each row's entries with
/// their x offsets.
fn legend_rows(entries: &[Entry], width: f64, style: &Style) -> Vec<Vec<(f64, usize)>> {
    let mut rows: Vec<Vec<(f64, usize)>> = vec![Vec::new()];
    let mut x = 0.0;
    for (i, e) in entries.iter().enumerate() {
        let w = style.font(26.0 + CHAR_WIDTH * e.label.chars().count() as f64 + 14.0);
        if x > 0.0 && x + w > width {
            rows.push(Vec::new());
            x = 0.0;
        }
        rows.last_mut().expect("never empty").push((x, i));
        x += w;
    }
    rows
}

/// The tools' curves not in `hidden`, with their tool numbers.
fn shown<'a>(ids: &'a [String], curves: &'a [Curve], hidden: &[String]) -> Vec<(&'a String, &'a Curve)> {
    ids.iter()
        .zip(curves)
        .filter(|(id, _)| !hidden.contains(id))
        .collect()
}

/// The legend: aloft's entry (`wide`: its translucent wide line), then each shown tool's.
fn legend_entries(label: &str, wide: bool, visible: &[(&String, &Curve)]) -> Vec<Entry> {
    let mut entries = vec![Entry {
        label: label.to_string(),
        colour: OURS,
        ours: wide,
        fill: false,
    }];
    entries.extend(visible.iter().map(|(id, c)| Entry {
        label: c.label.clone(),
        colour: colour(id),
        ours: false,
        fill: false,
    }));
    entries
}

/// Draw a title and a legend strip at the top of `area`, and return the area below it.
fn header<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    entries: &[Entry],
    style: &Style,
) -> Result<DrawingArea<DB, Shift>, String> {
    let (w, _) = area.dim_in_pixel();
    let pad = style.font(8.0);
    let row_h = style.font(17.0);
    let title_font = ("sans-serif", style.font(13.5))
        .into_font()
        .style(FontStyle::Bold);
    area.draw(&Text::new(
        title.to_string(),
        (pad as i32, style.font(5.0) as i32),
        title_font,
    ))
    .map_err(err)?;
    let rows = legend_rows(entries, f64::from(w) - 2.0 * pad, style);
    let top = style.font(24.0);
    let font = ("sans-serif", style.font(11.5)).into_font();
    for (r, row) in rows.iter().enumerate() {
        let y = top + row_h * r as f64 + row_h / 2.0;
        for &(x, i) in row {
            let e = &entries[i];
            let x0 = (pad + x) as i32;
            let (x1, h) = (x0 + style.px(20.0) as i32, style.px(5.0) as i32);
            if e.fill {
                area.draw(&Rectangle::new(
                    [(x0, y as i32 - h), (x1, y as i32 + h)],
                    BAND.filled(),
                ))
                .map_err(err)?;
            } else {
                let swatch = if e.ours {
                    e.colour.mix(0.45).stroke_width(style.px(4.0))
                } else {
                    e.colour.stroke_width(style.px(1.6))
                };
                area.draw(&PathElement::new(vec![(x0, y as i32), (x1, y as i32)], swatch))
                    .map_err(err)?;
            }
            area.draw(&Text::new(
                e.label.clone(),
                (x0 + style.px(25.0) as i32, (y - style.font(7.0)) as i32),
                font.clone().color(&RGBColor(0x33, 0x33, 0x33)),
            ))
            .map_err(err)?;
        }
    }
    let used = (top + row_h * rows.len() as f64 + style.font(2.0)) as u32;
    Ok(area.split_vertically(used).1)
}

/// A chart on `area` over the given (already padded) ranges, with its axes and grid drawn.
fn chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (x_desc, y_desc): (&str, &str),
    style: &Style,
) -> Result<Chart<'a, DB>, String> {
    let ys = y1 - y0;
    // The y labels' width from the longest label the axis can get, not a fixed margin.
    let longest = [y0, y1, 0.5 * (y0 + y1), y0 + 0.1 * ys, y1 - 0.1 * ys]
        .iter()
        .map(|v| tick_label(*v, y0, y1).chars().count())
        .max()
        .unwrap_or(4);
    let y_area = style.font(22.0 + 6.6 * longest as f64);
    let mut chart = ChartBuilder::on(area)
        .margin_right(style.px(14.0))
        .margin_left(style.px(4.0))
        .margin_top(style.px(4.0))
        .margin_bottom(style.px(2.0))
        .x_label_area_size(style.px(36.0))
        .y_label_area_size(y_area as u32)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick_label(*v, x0, x1))
        .y_label_formatter(&|v| tick_label(*v, y0, y1))
        .label_style(("sans-serif", style.font(11.0)))
        .axis_desc_style(("sans-serif", style.font(11.5)))
        .light_line_style(RGBColor(0xf0, 0xf0, 0xf0))
        .bold_line_style(RGBColor(0xdd, 0xdd, 0xdd))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

fn draw_pieces<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    pieces: &[Vec<(f64, f64)>],
    style: ShapeStyle,
) -> DrawResult {
    for piece in pieces {
        chart
            .draw_series(LineSeries::new(piece.iter().copied(), style))
            .map_err(err)?;
    }
    Ok(())
}

fn layout<DB: DrawingBackend>(chart: &Chart<'_, DB>, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Layout {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Layout {
        left: f64::from(xr.start),
        right: f64::from(xr.end),
        top: f64::from(yr.start),
        bottom: f64::from(yr.end),
        x0,
        x1,
        y0,
        y1,
    }
}

/// The selection shading and the cursor's line and dots.
/// A vertical line at each event in the window (under the curves), its name beside it at
/// the top.
fn event_marks<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    events: &[(String, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    style: &Style,
) -> DrawResult {
    let font = ("sans-serif", style.font(10.5)).into_font().color(&EVENT);
    // Each name's span on the canvas (left, right, row): a name that would overlap one
    // already placed goes a row lower.
    let mut placed: Vec<(f64, f64, usize)> = Vec::new();
    for (name, t) in events.iter().filter(|(_, t)| *t > x0 && *t < x1) {
        // The name right of the line, or left of it in the last fifth of the axis (about
        // 0.55 em a character), so it stays inside the plotting area.
        let right = *t < x0 + 0.8 * (x1 - x0);
        let width = style.font(10.5 * 0.55) * name.chars().count() as f64;
        let dx = if right {
            style.font(3.0)
        } else {
            -style.font(3.0) - width
        };
        let at = f64::from(chart.backend_coord(&(*t, y1)).0) + dx;
        let row = (0..)
            .find(|&r| {
                !placed.iter().any(|&(a, b, pr)| {
                    pr == r && at < b + style.font(4.0) && a < at + width + style.font(4.0)
                })
            })
            .unwrap_or(0);
        placed.push((at, at + width, row));
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(*t, y0), (*t, y1)],
                EVENT.stroke_width(style.px(1.0)),
            )))
            .map_err(err)?;
        let dy = style.font(2.0 + 13.0 * row as f64);
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((*t, y1)) + Text::new(name.clone(), (dx as i32, dy as i32), font.clone()),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The end of a time figure: aloft's curve (wide, translucent red) and each visible tool's
/// over the window `xs`, then the selection and cursor marks; the figure's layout.
fn curves_and_marks<'a, DB: DrawingBackend + 'a>(
    mut chart: Chart<'a, DB>,
    ours: &Curve,
    visible: &[(&String, &Curve)],
    (xs, ys): ((f64, f64), (f64, f64)),
    view: &View,
    style: &Style,
) -> Result<Layout, String> {
    draw_pieces(
        &mut chart,
        &clip(ours, Some(xs)),
        OURS.mix(0.45).stroke_width(style.px(4.0)),
    )?;
    for (id, c) in visible {
        draw_pieces(
            &mut chart,
            &clip(c, Some(xs)),
            colour(id).stroke_width(style.px(1.3)),
        )?;
    }
    let mut marked: Vec<(&Curve, RGBColor)> = vec![(ours, OURS)];
    marked.extend(visible.iter().map(|(id, c)| (*c, colour(id))));
    marks(&mut chart, view, ys, &marked, style)?;
    Ok(layout(&chart, xs, ys))
}

fn marks<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    view: &View,
    (y0, y1): (f64, f64),
    curves: &[(&Curve, RGBColor)],
    style: &Style,
) -> DrawResult {
    if let Some((a, b)) = view.selection {
        let shade = RGBColor(0x33, 0x66, 0xcc).mix(0.15).filled();
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a.min(b), y0), (a.max(b), y1)],
                shade,
            )))
            .map_err(err)?;
    }
    if let Some(t) = view.cursor {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(t, y0), (t, y1)],
                RGBColor(0x55, 0x55, 0x55).stroke_width(style.px(1.0)),
            )))
            .map_err(err)?;
        let r = style.px(3.5) as i32;
        let dots: Vec<_> = curves
            .iter()
            .filter_map(|(c, col)| value_at(c, t).map(|y| Circle::new((t, y), r, col.filled())))
            .collect();
        chart.draw_series(dots).map_err(err)?;
    }
    Ok(())
}

/// The x range of a time figure: the view's window, else the span of the data.
fn x_range(view: &View, data: (f64, f64)) -> (f64, f64) {
    match view.window {
        Some((a, b)) if b > a => (a, b),
        _ if data.1 > data.0 => data,
        _ => padded(data.0, data.1),
    }
}

/// Draw a channel against time: each visible NASA tool thin and in its own colour on top of
/// aloft's wide translucent line, so every tool stays visible; the legend in a strip above
/// the plotting area. Returns where the plotting area is.
///
/// # Errors
/// The backend's drawing error, as text.
pub fn draw_values<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &ChannelFigure,
    style: &Style,
    view: &View,
) -> Result<Layout, String> {
    area.fill(&WHITE).map_err(err)?;
    let visible = shown(&fig.tool_ids, &fig.tools, &view.hidden);
    let mut entries = legend_entries("aloft", true, &visible);
    if let Some(b) = &fig.baseline {
        entries.push(Entry {
            label: b.label.clone(),
            colour: BEFORE,
            ours: false,
            fill: false,
        });
    }
    let body = header(area, &format!("{} ({})", fig.channel, fig.unit), &entries, style)?;
    let curves = || {
        visible
            .iter()
            .map(|(_, c)| *c)
            .chain(std::iter::once(&fig.ours))
            .chain(&fig.baseline)
    };
    let full = bounds(curves(), None);
    let xs = x_range(view, (full.0, full.1));
    let (_, _, lo, hi) = bounds(curves(), Some(xs));
    let ys = padded(lo, hi);
    let mut chart = chart(&body, xs, ys, ("time (s)", &fig.unit), style)?;
    event_marks(&mut chart, &fig.events, xs, ys, style)?;
    if let Some(b) = &fig.baseline {
        draw_pieces(&mut chart, &clip(b, Some(xs)), BEFORE.stroke_width(style.px(1.5)))?;
    }
    curves_and_marks(chart, &fig.ours, &visible, (xs, ys), view, style)
}

/// Draw the differences from the NASA median of a channel: aloft's (wide, translucent red,
/// under the tools) and each visible tool's (thin, in its colour, on top, so none is hidden
/// under aloft's), so the spread of the tools and an outlier among them show at a glance; and
/// under them the band the verdict allows ([`Band`]), so whether aloft is inside shows too.
/// The median and the band are over every tool, shown or not.
///
/// # Errors
/// The backend's drawing error, as text.
pub fn draw_errors<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &ChannelFigure,
    style: &Style,
    view: &View,
) -> Result<Layout, String> {
    area.fill(&WHITE).map_err(err)?;
    let visible = shown(&fig.tool_ids, &fig.tool_errors, &view.hidden);
    let mut entries = legend_entries(&fig.error.label, true, &visible);
    if let Some(b) = &fig.band {
        entries.push(Entry {
            label: b.label.clone(),
            colour: BAND,
            ours: false,
            fill: true,
        });
    }
    let title = format!("{} − NASA median ({})", fig.channel, fig.unit);
    let body = header(area, &title, &entries, style)?;
    let full = bounds(std::iter::once(&fig.ours), None);
    let xs = x_range(view, (full.0, full.1));
    let curves = || visible.iter().map(|(_, c)| *c).chain(std::iter::once(&fig.error));
    let (_, _, mut lo, mut hi) = bounds(curves(), Some(xs));
    // The band in the window, its edges on the axis too.
    let band: Vec<Vec<(f64, f64, f64)>> = fig
        .band
        .iter()
        .flat_map(|b| &b.pieces)
        .map(|p| {
            p.iter()
                .copied()
                .filter(|q| q.0 >= xs.0 && q.0 <= xs.1)
                .collect::<Vec<_>>()
        })
        .filter(|p| !p.is_empty())
        .collect();
    for &(_, a, b) in band.iter().flatten() {
        (lo, hi) = (lo.min(a), hi.max(b));
    }
    // Zero is always on the axis: the median's own line.
    let ys = padded(lo.min(0.0), hi.max(0.0));
    let mut chart = chart(&body, xs, ys, ("time (s)", &fig.unit), style)?;
    for p in &band {
        let outline: Vec<(f64, f64)> = p
            .iter()
            .map(|q| (q.0, q.2))
            .chain(p.iter().rev().map(|q| (q.0, q.1)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(outline, BAND.filled())))
            .map_err(err)?;
    }
    event_marks(&mut chart, &fig.events, xs, ys, style)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(xs.0, 0.0), (xs.1, 0.0)],
            BLACK.mix(0.4).stroke_width(style.px(1.0)),
        )))
        .map_err(err)?;
    curves_and_marks(chart, &fig.error, &visible, (xs, ys), view, style)
}

/// A track figure's frame: the canvas cleared, the title and legend (aloft and each tool
/// shown), the plotting area below them, the tools shown, and the extent of every curve drawn.
type TrackFrame<'a, DB> = (
    DrawingArea<DB, Shift>,
    Vec<(&'a String, &'a Curve)>,
    (f64, f64, f64, f64),
);

fn track_frame<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &'a TrackFigure,
    title: &str,
    style: &Style,
    hidden: &[String],
) -> Result<TrackFrame<'a, DB>, String> {
    area.fill(&WHITE).map_err(err)?;
    let visible = shown(&fig.tool_ids, &fig.tools, hidden);
    let entries = legend_entries("aloft (○ start, ● end)", true, &visible);
    let body = header(area, title, &entries, style)?;
    let extent = bounds(
        visible.iter().map(|(_, c)| *c).chain(std::iter::once(&fig.ours)),
        None,
    );
    Ok((body, visible, extent))
}

/// Draw a ground track (longitude against latitude), with aloft's start (circle) and end
/// (filled circle) marked, so a vertical drop that stays over one point is still visible.
///
/// # Errors
/// The backend's drawing error, as text.
pub fn draw_track<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &TrackFigure,
    style: &Style,
    hidden: &[String],
) -> Result<Layout, String> {
    let (body, visible, (x0, x1, y0, y1)) = track_frame(area, fig, "ground track", style, hidden)?;
    let (xs, ys) = (padded(x0, x1), padded(y0, y1));
    let x_label = if x0 < -180.0 || x1 > 180.0 {
        "longitude (deg, continued past ±180°: 181 is −179)"
    } else {
        "longitude (deg)"
    };
    let mut chart = chart(&body, xs, ys, (x_label, "latitude (deg)"), style)?;
    track_curves(&mut chart, fig, &visible, style)?;
    Ok(layout(&chart, xs, ys))
}

/// Draw a track in the polar projection [`polar`] made (`fig` is projected already), the pole
/// (+) in view and both axes at one scale, so a circle about the pole is round on a square
/// canvas.
///
/// # Errors
/// The backend's drawing error, as text.
pub fn draw_polar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &TrackFigure,
    style: &Style,
    hidden: &[String],
) -> Result<Layout, String> {
    let (body, visible, (x0, x1, y0, y1)) =
        track_frame(area, fig, "ground track about the pole (×)", style, hidden)?;
    let (x0, x1, y0, y1) = (x0.min(0.0), x1.max(0.0), y0.min(0.0), y1.max(0.0));
    let half = 0.5 * (x1 - x0).max(y1 - y0);
    let (xs, ys) = (
        padded(0.5 * (x0 + x1) - half, 0.5 * (x0 + x1) + half),
        padded(0.5 * (y0 + y1) - half, 0.5 * (y0 + y1) + half),
    );
    let mut chart = chart(
        &body,
        xs,
        ys,
        (
            "deg from the pole, toward 90° E",
            "deg from the pole, toward 180°",
        ),
        style,
    )?;
    chart
        .draw_series(std::iter::once(Cross::new(
            (0.0, 0.0),
            style.px(5.0) as i32,
            BLACK.stroke_width(style.px(1.5)),
        )))
        .map_err(err)?;
    track_curves(&mut chart, fig, &visible, style)?;
    Ok(layout(&chart, xs, ys))
}

/// A track's curves, aloft's wide one under the tools', and aloft's start and end.
fn track_curves<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    fig: &TrackFigure,
    visible: &[(&String, &Curve)],
    style: &Style,
) -> DrawResult {
    draw_pieces(
        chart,
        &fig.ours.pieces,
        OURS.mix(0.45).stroke_width(style.px(4.0)),
    )?;
    for (id, c) in visible {
        draw_pieces(chart, &c.pieces, colour(id).stroke_width(style.px(1.3)))?;
    }
    let points: Vec<(f64, f64)> = fig.ours.pieces.iter().flatten().copied().collect();
    if let (Some(&first), Some(&last)) = (points.first(), points.last()) {
        let r = style.px(5.0) as i32;
        chart
            .draw_series([
                Circle::new(first, r, OURS.stroke_width(style.px(2.0))),
                Circle::new(last, r, OURS.filled()),
            ])
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_angles_split_into_pieces() {
        let p = pieces([(0.0, 179.0), (1.0, -179.0), (2.0, -178.0)].into_iter(), true);
        assert_eq!(p.len(), 2);
        assert_eq!(p[1], vec![(1.0, -179.0), (2.0, -178.0)]);
        assert_eq!(pieces([(0.0, 179.0), (1.0, -179.0)].into_iter(), false).len(), 1);
    }

    #[test]
    fn error_and_band_are_relative_to_the_median() {
        let v = crate::cases::without_model_files("01");
        let scenario = crate::scenario::Scenario::from_value(&v, &crate::scenario::NoFiles).unwrap();
        let mut sim = crate::sim::Simulation::new(scenario).unwrap();
        sim.run_until(1.0).unwrap();
        let rec = sim.recorder();
        let mk = |name: &str, off: f64| {
            ToolData::new(
                name,
                rec.time().to_vec(),
                vec![(
                    "altitudeMsl_ft".into(),
                    rec.channel("altitudeMsl_ft")
                        .unwrap()
                        .iter()
                        .map(|v| v + off)
                        .collect(),
                )],
            )
        };
        let tools = [mk("01", 1.0), mk("02", 2.0), mk("03", 6.0)];
        let f = channel_figure(rec, &tools, "altitudeMsl_ft", None, None, None).unwrap();
        assert_eq!(f.band, None);
        // The family rule allows what is within the bound of every tool: from the highest
        // (+4) − 5 to the lowest (−1) + 5 about the median; the pair rule the span ± the bound.
        let family = Allowed {
            rule: Rule::Family,
            bound: 5.0,
        };
        let band = channel_figure(rec, &tools, "altitudeMsl_ft", None, Some(family), None)
            .unwrap()
            .band
            .unwrap();
        assert_eq!(band.pieces.len(), 1);
        assert_eq!(band.pieces[0].len(), rec.len());
        assert!(band.pieces[0]
            .iter()
            .all(|&(_, lo, hi)| (lo + 1.0).abs() < 1e-9 && (hi - 4.0).abs() < 1e-9));
        assert!(band.label.contains("family"));
        let pair = Allowed {
            rule: Rule::Pair,
            bound: 0.5,
        };
        assert_eq!(allowed_at(pair, &[-1.0, 2.0]), (-1.5, 2.5));
        let single = Allowed {
            rule: Rule::Single,
            bound: 1.0,
        };
        assert_eq!(
            channel_figure(rec, &tools, "altitudeMsl_ft", None, Some(single), None)
                .unwrap()
                .band,
            None
        );
        // An edited run's figure has the run it was edited from, as that run recorded it.
        let before = channel_figure(rec, &[], "altitudeMsl_ft", None, None, Some(rec)).unwrap();
        assert_eq!(before.baseline.unwrap().pieces, before.ours.pieces);
        assert_eq!(f.baseline, None);
        assert_eq!(f.tools.len(), 3);
        let error = &f.error.pieces[0];
        assert_eq!(error.len(), rec.len());
        // Median of (+1, +2, +6) is +2: aloft is 2 below it, the tools −1, 0 and +4 off it.
        for (k, off) in [-1.0, 0.0, 4.0].into_iter().enumerate() {
            let e = &f.tool_errors[k].pieces[0];
            assert_eq!(e.len(), rec.len());
            assert!(e.iter().all(|&(_, d)| (d - off).abs() < 1e-9), "tool {k}");
        }
        assert!(error.iter().all(|&(_, e)| (e + 2.0).abs() < 1e-9));
        assert_eq!(f.tool_ids, ["01", "02", "03"]);
        assert!(
            ground_track(rec, &tools).unwrap().tools.is_empty(),
            "these tools have no lat/lon"
        );

        // The readout snaps to the nearest output time and reports the recorded values.
        let alt = rec.channel("altitudeMsl_ft").unwrap();
        let (t5, t6) = (rec.time()[5], rec.time()[6]);
        let r = readout(rec, &tools, "altitudeMsl_ft", None, t5 + 0.4 * (t6 - t5)).unwrap();
        assert_eq!(r.t, t5);
        assert_eq!(r.aloft, alt[5]);
        assert_eq!(
            r.tools.iter().map(|v| v.value.unwrap()).collect::<Vec<_>>(),
            [alt[5] + 1.0, alt[5] + 2.0, alt[5] + 6.0]
        );
        assert_eq!(r.median, Some(alt[5] + 2.0));
        assert_eq!(
            readout(rec, &tools, "altitudeMsl_ft", None, t5 + 0.6 * (t6 - t5))
                .unwrap()
                .t,
            t6
        );
        assert_eq!(readout(rec, &tools, "altitudeMsl_ft", None, -5.0).unwrap().t, 0.0);
        assert_eq!(
            readout(rec, &tools, "altitudeMsl_ft", None, 1e9).unwrap().t,
            *rec.time().last().unwrap()
        );
        assert!(readout(rec, &tools, "altitudeMsl_ft", None, f64::NAN).is_none());
        assert!(readout(rec, &tools, "no_such_channel", None, 0.0).is_none());
    }

    #[test]
    fn the_polar_view_puts_a_point_at_its_colatitude_toward_its_longitude() {
        let track = |pts: Vec<(f64, f64)>| TrackFigure {
            ours: Curve {
                label: "aloft".into(),
                pieces: vec![pts],
            },
            tool_ids: Vec::new(),
            tools: Vec::new(),
        };
        // 1° from the North Pole: at 90° E along +x, at 180° along +y, at 0° along −y.
        let p = polar(&track(vec![(90.0, 89.0), (180.0, 89.0), (0.0, 88.0)]))
            .ours
            .pieces[0]
            .clone();
        let near = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12;
        assert!(
            near(p[0], (1.0, 0.0)) && near(p[1], (0.0, 1.0)) && near(p[2], (0.0, -2.0)),
            "{p:?}"
        );
        // About the South Pole for a track that starts south of the equator.
        let s = polar(&track(vec![(90.0, -89.0)])).ours.pieces[0][0];
        assert!(near(s, (1.0, 0.0)), "{s:?}");
    }

    #[test]
    fn windows_clip_curves_and_the_cursor_reads_between_points() {
        let c = Curve {
            label: "c".into(),
            pieces: vec![vec![(0.0, 0.0), (1.0, 10.0), (2.0, 20.0)], vec![(3.0, -5.0)]],
        };
        assert_eq!(clip(&c, Some((0.5, 2.5))), vec![vec![(1.0, 10.0), (2.0, 20.0)]]);
        assert_eq!(clip(&c, None), c.pieces);
        assert_eq!(value_at(&c, 1.5), Some(15.0));
        assert_eq!(value_at(&c, 2.0), Some(20.0));
        assert_eq!(value_at(&c, 2.5), None);
        assert_eq!(
            bounds(std::iter::once(&c), Some((0.5, 1.5))),
            (1.0, 1.0, 10.0, 10.0)
        );
    }

    #[test]
    fn legend_rows_wrap_to_the_width() {
        let e = |l: &str| Entry {
            label: l.into(),
            colour: OURS,
            ours: false,
            fill: false,
        };
        let entries: Vec<Entry> = [
            "aloft",
            "NASA sim 01",
            "NASA sim 02",
            "NASA sim 03",
            "NASA sim 04",
        ]
        .map(e)
        .into();
        let style = Style { scale: 1.0 };
        assert_eq!(legend_rows(&entries, 2000.0, &style).len(), 1);
        let narrow = legend_rows(&entries, 300.0, &style);
        assert!(narrow.len() >= 2 && narrow.iter().all(|r| !r.is_empty()));
        assert_eq!(narrow.iter().map(Vec::len).sum::<usize>(), entries.len());
    }

    #[test]
    fn every_tool_has_its_own_colour() {
        let ids = ["01", "02", "03", "04", "05", "06"];
        for (i, a) in ids.iter().enumerate() {
            for b in &ids[..i] {
                assert_ne!(tool_colour(a), tool_colour(b));
            }
            assert_ne!(tool_colour(a), (OURS.0, OURS.1, OURS.2));
        }
    }

    #[test]
    fn padded_ranges_are_never_empty_and_hide_roundoff() {
        let (a, b) = padded(5.0, 5.0);
        assert!(a < 5.0 && b > 5.0);
        let (a, b) = padded(0.0, 0.0);
        assert!(a < 0.0 && b > 0.0);
        assert_eq!(padded(f64::INFINITY, f64::NEG_INFINITY), (-1.0, 1.0));
        // 90 deg ± 1e-12: the axis spans at least 1e-9 × 90.
        let (a, b) = padded(90.0 - 1e-12, 90.0 + 1e-12);
        assert!(b - a >= 90e-9);
    }

    #[test]
    fn tick_labels_tell_ticks_apart() {
        assert_eq!(tick_label(90.0, 90.0 - 5e-7, 90.0 + 5e-7), "90.0000000");
        assert_eq!(tick_label(12.5, 0.0, 30.0), "12");
        assert_eq!(tick_label(0.25, 0.0, 1.0), "0.2");
        assert_eq!(tick_label(3.0e-5, 0.0, 1e-4), "3.0e-5");
        assert_eq!(tick_label(0.0, 0.0, 1.0), "0");
        assert_eq!(tick_label(-2e-21, -5e-6, 5e-6), "0");
        // One format per axis: 2e-4 on an axis to 4.4e-4 is written as its 4.0e-4 is.
        assert_eq!(tick_label(2e-4, -4.4e-4, 4.4e-4), "2.0e-4");
        assert_eq!(tick_label(4e-4, -4.4e-4, 4.4e-4), "4.0e-4");
    }
}
