//! Scenarios: what to simulate, validated and converted to SI.
//!
//! A scenario is JSON (or the equivalent JS object). Every dimensional value is either a
//! number in SI units (m, s, kg, m², kg·m², rad, rad/s, m/s) or a string with its unit,
//! `"30000 ft"`, `"90 deg"`, `"0.155404754 slug"`, converted exactly at this edge. The NESC
//! check-case files in `check_cases/` are scenarios with an extra `verification` section.
//!
//! ```json
//! {
//!   "name": "dropped sphere",
//!   "planet": "wgs84",
//!   "atmosphere": "us1976",
//!   "wind": { "model": "constant", "velocity_ned": ["0 ft/s", "20 ft/s", "0 ft/s"] },
//!   "vehicle": {
//!     "name": "cannonball",
//!     "mass": "1 slug",
//!     "inertia": { "ixx": "3.6 slug*ft2", "iyy": "3.6 slug*ft2", "izz": "3.6 slug*ft2" },
//!     "aero": { "model": "constant", "reference_area": "0.1963495 ft2",
//!               "span": "0.5 ft", "chord": "0.5 ft", "coefficients": { "CD": 0.1 } }
//!   },
//!   "initial": {
//!     "latitude": "0 deg", "longitude": "0 deg", "altitude": "30000 ft",
//!     "velocity_ned": ["0 ft/s", "0 ft/s", "0 ft/s"],
//!     "attitude": { "yaw": "0 deg", "pitch": "0 deg", "roll": "0 deg" },
//!     "body_rate": { "frame": "inertial", "p": "0 deg/s", "q": "0 deg/s", "r": "0 deg/s" }
//!   },
//!   "integrator": { "method": "rk4", "step": "0.01 s" },
//!   "duration": "30 s",
//!   "output_step": "0.1 s"
//! }
//! ```

mod derivatives;
pub(crate) mod reader;

use serde_json::Value;

use crate::atmosphere::{Atmosphere, Dispersion};
use crate::dynamics::{InitialConditions, Planet, RateFrame, VelocityFrame};
use crate::earth::{Ellipsoid, Geodetic, ROUND_EARTH_R, WGS84_A, WGS84_GM, WGS84_J2, WGS84_OMEGA};
use crate::error::{Error, Result};
use crate::gravity::Gravity;
use crate::integrate::Tolerances;
use crate::math::DVec3;
use crate::trim::{SpeedForm, TrimSpec, TrimVariable};
use crate::units::{show, Dimension as D};
use crate::vehicle::assembly::Value as VehicleValue;
use crate::vehicle::{
    Coefficients, ConstantAero, MassProperties, ModelSpec, StateRate, StateSpec, Vehicle, VehicleSpec,
};
use crate::wind::Wind;
use reader::Obj;
pub use reader::{join as join_path, parse_json};

/// Most samples per channel a simulation records (every channel of an F-16 run, ~90, ×
/// 8 bytes × 1e6 ≈ 700 MB); scenarios that would need more are refused, and a run that
/// reaches it stops with an error.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Most integration steps a scenario may ask for (RK4 steps over its duration, or the
/// adaptive integrator's largest steps): 10⁹, hours of computing at a microsecond a step.
pub const MAX_STEPS: f64 = 1e9;

/// Reads the model files a scenario names (`"dml": "nesc:All_models/F16_aero.dml"`). The core
/// never opens files: the command line resolves references against the NASA data folder
/// (`nesc:` references) and the scenario's own folder, tests likewise, and JavaScript passes
/// the files' texts in a map keyed by the references.
pub trait Files {
    /// The text of the file named `reference` (exactly as the scenario writes it), or why it
    /// cannot be had.
    ///
    /// # Errors
    /// A message saying why the file cannot be read.
    fn read(&self, reference: &str) -> std::result::Result<String, String>;
}

impl<F: Fn(&str) -> std::result::Result<String, String>> Files for F {
    fn read(&self, reference: &str) -> std::result::Result<String, String> {
        self(reference)
    }
}

/// No files at all: every reference is an error saying so.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoFiles;

impl Files for NoFiles {
    fn read(&self, reference: &str) -> std::result::Result<String, String> {
        Err(format!("no model files were given to read '{reference}' from"))
    }
}

/// Files given as (reference, text) pairs.
impl Files for Vec<(String, String)> {
    fn read(&self, reference: &str) -> std::result::Result<String, String> {
        self.as_slice().read(reference)
    }
}

/// Files given as (reference, text) pairs.
impl Files for [(String, String)] {
    fn read(&self, reference: &str) -> std::result::Result<String, String> {
        self.iter()
            .find(|(r, _)| r == reference)
            .map(|(_, t)| t.clone())
            .ok_or_else(|| format!("'{reference}' is not among the files given"))
    }
}

/// The model files a scenario names (its `vehicle.models[*].dml`), in order, without reading
/// them: what a caller must provide through [`Files`].
#[must_use]
pub fn model_references(v: &Value) -> Vec<String> {
    v.get("vehicle")
        .and_then(|v| v.get("models"))
        .and_then(Value::as_array)
        .map(|models| {
            models
                .iter()
                .filter_map(|m| m.get("dml").and_then(Value::as_str).map(str::to_string))
                .collect()
        })
        .unwrap_or_default()
}

/// A change of vehicle inputs, or of the vehicle's own states, at a given time.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When, s.
    pub at: f64,
    /// Inputs set: index into the vehicle's inputs and value in the input's unit.
    pub set: Vec<(usize, f64)>,
    /// Inputs changed by an amount: index and the amount, in the input's unit.
    pub add: Vec<(usize, f64)>,
    /// Vehicle states set: index into the vehicle's states and value, SI.
    pub set_state: Vec<(usize, f64)>,
    /// Vehicle states changed by an amount: index and the amount, SI.
    pub add_state: Vec<(usize, f64)>,
}

/// An event the run triggers itself (see [`Trigger`]), located inside the step where it
/// happens as stop conditions are, and applied there.
#[derive(Clone, Debug, PartialEq)]
pub struct TriggeredEvent {
    /// Its name (`events[i]` without one), for messages and for `after`.
    pub name: String,
    /// When it happens.
    pub trigger: Trigger,
    /// What it sets and adds to (its `at` is NaN: the time is the run's).
    pub change: Event,
}

/// When a [`TriggeredEvent`] happens: once, the first time its condition goes from not
/// holding to holding, or once, a delay after the event it follows.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    /// When a condition first holds.
    When(EventCondition),
    /// A delay after another triggered event (an index into [`Scenario::triggered`]).
    After {
        /// The event it follows.
        event: usize,
        /// The delay, s.
        delay: f64,
    },
}

/// A value crossed: a channel's (in its units) or a vehicle state's (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct EventCondition {
    /// What crosses the value.
    pub on: ConditionOn,
    /// The value.
    pub value: f64,
    /// Whether the condition holds above the value (else below it).
    pub above: bool,
}

/// What an [`EventCondition`] reads.
#[derive(Clone, Debug, PartialEq)]
pub enum ConditionOn {
    /// A recorded channel.
    Channel(String),
    /// A vehicle state (an index into its states), as integrated (before the bounds it is
    /// read within).
    State(usize),
}

/// How to integrate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorSpec {
    /// Fixed-step RK4 with this step, s.
    Rk4 {
        /// Step, s.
        step: f64,
    },
    /// Adaptive Dormand–Prince 5(4).
    DormandPrince(Tolerances),
}

impl IntegratorSpec {
    /// The steps integrating over `span` seconds takes, as [`MAX_STEPS`] counts them: RK4
    /// steps, or the adaptive integrator's largest steps (a lower bound of what it takes).
    #[must_use]
    pub fn steps_over(&self, span: f64) -> f64 {
        match self {
            Self::Rk4 { step } => span / step,
            Self::DormandPrince(t) => span / t.max_step,
        }
    }
}

/// A validated scenario. SI units throughout.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Check-case id, if this is a check-case.
    pub id: Option<String>,
    /// Short name.
    pub name: String,
    /// Longer description.
    pub description: String,
    /// Environment.
    pub planet: Planet,
    /// Vehicle.
    pub vehicle: Vehicle,
    /// Initial conditions.
    pub initial: InitialConditions,
    /// Integrator.
    pub integrator: IntegratorSpec,
    /// Default run length, s.
    pub duration: f64,
    /// Recording interval, s.
    pub output_step: f64,
    /// How to trim the vehicle before the run, if at all.
    pub trim: Option<TrimSpec>,
    /// Timed input changes, in time order.
    pub events: Vec<Event>,
    /// Changes the run triggers itself: when a condition first holds, or a time after such
    /// an event (a stage's burnout, and its staging a coast later).
    pub triggered: Vec<TriggeredEvent>,
    /// When the run stops before its duration.
    pub stop: StopSpec,
    /// What is recorded.
    pub record: RecordSpec,
    /// What a sample recorded at an event's time shows.
    pub event_samples: EventSamples,
}

/// What a sample recorded at the time of an event shows (CASES.md section 6, item 11: the
/// NASA tools differ here).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EventSamples {
    /// The state and outputs after the event: the inputs it set (the default).
    #[default]
    After,
    /// The state and outputs before the event, as the run reached that time.
    Before,
}

/// When a run stops before its duration (located within the step, to 1e-10 s).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StopSpec {
    /// Ground contact: the height above the ellipsoid reaching this terrain elevation, m.
    pub ground: Option<f64>,
    /// A channel crossing a value.
    pub when: Vec<StopWhen>,
}

/// A channel crossing a value, in the channel's units.
#[derive(Clone, Debug, PartialEq)]
pub struct StopWhen {
    /// Recorded channel name (`altitudeMsl_ft`, `mach`, `elevatorDeflection_deg`, ...).
    pub channel: String,
    /// The value.
    pub value: f64,
    /// Whether the run stops when the channel goes above the value (else below it).
    pub above: bool,
}

/// What a simulation records.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum RecordSpec {
    /// Every channel, every output step.
    #[default]
    All,
    /// These channels (and time), every output step.
    Channels(Vec<String>),
    /// Nothing.
    Off,
}

const TOP_KEYS: &[&str] = &[
    "id",
    "name",
    "description",
    "planet",
    "atmosphere",
    "wind",
    "vehicle",
    "initial",
    "integrator",
    "duration",
    "output_step",
    "trim",
    "events",
    "stop",
    "record",
    "event_samples",
    "verification",
];

impl Scenario {
    /// Parse and validate scenario JSON text; `files` provides the DAVE-ML models it names.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the field that is wrong, or the JSON syntax error with
    /// its line and column; [`Error::Model`] for a model file that cannot be read.
    pub fn from_json(text: &str, files: &dyn Files) -> Result<Self> {
        Self::from_value(&parse_json(text)?, files)
    }

    /// Parse and validate an already-decoded JSON value.
    ///
    /// # Errors
    /// As [`Scenario::from_json`].
    pub fn from_value(v: &Value, files: &dyn Files) -> Result<Self> {
        let top = Obj::new(v, "")?;
        let id = top.opt_string("id")?.map(str::to_string);
        let name = top.opt_string("name")?.unwrap_or("unnamed").to_string();
        let description = top.opt_string("description")?.unwrap_or("").to_string();
        let (shape, gravity) = parse_planet(top.require("planet")?, "planet")?;
        let atmosphere = parse_atmosphere(top.get("atmosphere"), "atmosphere")?;
        let wind = match top.get("wind") {
            None => Wind::Calm,
            Some(Value::String(s)) if s == "calm" => Wind::Calm,
            Some(_) => parse_wind(top.obj("wind")?)?,
        };
        let initial = parse_initial(top.obj("initial")?, &atmosphere)?;
        let vehicle = parse_vehicle(
            top.obj("vehicle")?,
            files,
            &Start {
                initial: &initial,
                wind: &wind,
            },
        )?;
        let integrator = parse_integrator(top.obj("integrator")?)?;
        let duration = positive(&top, "duration", top.quantity("duration", D::Time)?)?;
        let output_step = positive(&top, "output_step", top.quantity("output_step", D::Time)?)?;
        let samples = duration / output_step;
        if samples > MAX_SAMPLES as f64 {
            return Err(top.err(
                "output_step",
                format!(
                    "{} s at {} s is {samples:.3e} samples, more than the {MAX_SAMPLES} a run records; \
                     raise output_step",
                    show(duration),
                    show(output_step)
                ),
            ));
        }
        let steps = integrator.steps_over(duration);
        if steps > MAX_STEPS {
            return Err(top.err(
                "integrator",
                format!(
                    "{} s is {steps:.3e} steps, more than the {MAX_STEPS:e} a run may take; use a larger step",
                    show(duration)
                ),
            ));
        }
        if let IntegratorSpec::Rk4 { step } = integrator {
            // The run ends and records on the step grid: a duration between two steps would
            // end after it, and an output time between two steps would be recorded late.
            for (key, value) in [("output_step", output_step), ("duration", duration)] {
                let ratio = value / step;
                if (ratio - ratio.round()).abs() > rk4_grid_tolerance(ratio) || ratio.round() < 1.0 {
                    return Err(top.err(
                        key,
                        format!(
                            "{} s is not a whole multiple of the RK4 step {} s",
                            show(value),
                            show(step)
                        ),
                    ));
                }
            }
        }
        // Samples are recorded at the multiples of output_step: a run that ended between two
        // would end with its last state unrecorded.
        if (samples - samples.round()).abs() > rk4_grid_tolerance(samples) || samples.round() < 1.0 {
            return Err(top.err(
                "duration",
                format!(
                    "{} s is not a whole number of output steps of {} s (the run would end between two samples, \
                     its end unrecorded)",
                    show(duration),
                    show(output_step)
                ),
            ));
        }
        let trim = top
            .opt_obj("trim")?
            .map(|t| parse_trim(t, &vehicle, start_speed(top.require("initial")?)))
            .transpose()?;
        let (events, triggered) = match top.get("events") {
            None => (Vec::new(), Vec::new()),
            Some(v) => parse_events(v, &vehicle, &integrator, duration)?,
        };
        let stop = parse_stop(top.get("stop"), &vehicle, &initial)?;
        let record = parse_record(top.get("record"), &vehicle)?;
        let event_samples = match top.opt_string("event_samples")? {
            None | Some("after") => EventSamples::After,
            Some("before") => EventSamples::Before,
            Some(other) => {
                return Err(top.err(
                    "event_samples",
                    format!("'{other}' is neither \"after\" (a sample at an event's time shows the inputs it set) nor \"before\""),
                ))
            }
        };
        // A check-case's verification section belongs to `check`, which reads it.
        let _ = top.get("verification");
        top.finish(TOP_KEYS)?;
        Ok(Self {
            id,
            name,
            description,
            planet: Planet {
                shape,
                gravity,
                atmosphere,
                wind,
            },
            vehicle,
            initial,
            integrator,
            duration,
            output_step,
            trim,
            events,
            triggered,
            stop,
            record,
            event_samples,
        })
    }
}

/// How near a whole number `steps` (a time over the RK4 step) must be for the time to be on
/// the step grid: within 1e-9 of a step, or 1e-12 of the count where that is more (the
/// quotient's own rounding grows with it, to 1e-16 of it). The scenario's duration and event
/// times are checked, and `Simulation::run_until` finds its last step, with this one rule.
#[must_use]
pub fn rk4_grid_tolerance(steps: f64) -> f64 {
    1e-9_f64.max(1e-12 * steps.abs())
}

/// Whether `name` is a channel a simulation of `vehicle` records, or an error at `path`.
fn check_channel(vehicle: &Vehicle, name: &str, path: &str) -> Result<()> {
    if crate::channels::channel_index(name).is_some() || vehicle.signals().iter().any(|s| s.channel == name) {
        return Ok(());
    }
    let others = vehicle.signals().iter().map(|s| s.channel.as_str());
    Err(Error::scenario(
        path,
        format!(
            "'{name}' is not a channel of this vehicle{} ({})",
            crate::channels::did_you_mean(name, others),
            crate::channels::WHERE_LISTED
        ),
    ))
}

fn parse_stop(v: Option<&Value>, vehicle: &Vehicle, initial: &InitialConditions) -> Result<StopSpec> {
    // Ground contact is on for a run that starts above the ground, unless switched off.
    let default_ground = (initial.position.alt > 0.0).then_some(0.0);
    let Some(v) = v else {
        return Ok(StopSpec {
            ground: default_ground,
            when: Vec::new(),
        });
    };
    let o = Obj::new(v, "stop")?;
    let ground = match o.get("ground") {
        None => default_ground,
        Some(Value::Bool(false)) => None,
        Some(Value::Bool(true)) => Some(0.0),
        Some(Value::Object(_)) => {
            let g = o.obj("ground")?;
            let elevation = g.quantity("elevation", D::Length)?;
            g.finish(&["elevation"])?;
            Some(elevation)
        }
        Some(_) => return Err(o.err(
            "ground",
            "expected true, false or {\"elevation\": \"120 m\"} (the terrain's height above the ellipsoid)",
        )),
    };
    let mut when = Vec::new();
    if let Some(list) = o.get("when") {
        let arr = list.as_array().ok_or_else(|| {
            o.err(
                "when",
                "expected an array of {\"channel\": ..., \"below\" or \"above\": value}",
            )
        })?;
        for (i, c) in arr.iter().enumerate() {
            let co = Obj::new(c, &format!("stop.when[{i}]"))?;
            let channel = co.string("channel")?.to_string();
            check_channel(vehicle, &channel, &co.path("channel"))?;
            let (value, above) = match (co.get("below"), co.get("above")) {
                (Some(b), None) => (reader::number_at(b, &co.path("below"))?, false),
                (None, Some(a)) => (reader::number_at(a, &co.path("above"))?, true),
                _ => {
                    return Err(co.err(
                        "below",
                        "give exactly one of below and above (a number in the channel's units)",
                    ))
                }
            };
            co.finish(&["channel", "below", "above"])?;
            when.push(StopWhen {
                channel,
                value,
                above,
            });
        }
    }
    o.finish(&["ground", "when"])?;
    Ok(StopSpec { ground, when })
}

fn parse_record(v: Option<&Value>, vehicle: &Vehicle) -> Result<RecordSpec> {
    match v {
        None => Ok(RecordSpec::All),
        Some(Value::String(s)) if s == "all" => Ok(RecordSpec::All),
        Some(Value::String(s)) if s == "off" => Ok(RecordSpec::Off),
        Some(Value::Object(_)) => {
            let o = Obj::new(v.expect("matched"), "record")?;
            let arr = o
                .require("channels")?
                .as_array()
                .ok_or_else(|| o.err("channels", "expected an array of channel names"))?;
            let mut channels = Vec::new();
            for (i, c) in arr.iter().enumerate() {
                let path = format!("record.channels[{i}]");
                let name = c
                    .as_str()
                    .ok_or_else(|| Error::scenario(&path, "expected a channel name"))?;
                check_channel(vehicle, name, &path)?;
                if name != "time" && !channels.iter().any(|c: &String| c == name) {
                    channels.push(name.to_string());
                }
            }
            o.finish(&["channels"])?;
            Ok(RecordSpec::Channels(channels))
        }
        Some(_) => Err(Error::scenario(
            "record",
            "expected \"all\", \"off\" or {\"channels\": [...]}",
        )),
    }
}

/// The index of vehicle input `name`, or an error at `path` listing the inputs.
fn input_of(vehicle: &Vehicle, name: &str, path: &str) -> Result<usize> {
    vehicle
        .input_index(name)
        .ok_or_else(|| Error::scenario(path, vehicle.no_input(name)))
}

/// How the start (`initial`, already validated) gives its speed, for a trim that varies it or
/// its flight path: the form of `initial.velocity`, or what the start gives instead.
fn start_speed(initial: &Value) -> std::result::Result<SpeedForm, &'static str> {
    match initial.get("velocity") {
        Some(v) => Ok(SPEEDS
            .into_iter()
            .find(|k| v.get(k).is_some())
            .map_or(SpeedForm::True, speed_form)),
        None if initial.get("velocity_ned").is_some() => Err("velocity_ned (NED components)"),
        None => Err("no velocity (it starts at rest)"),
    }
}

fn parse_trim(
    o: Obj,
    vehicle: &Vehicle,
    start: std::result::Result<SpeedForm, &'static str>,
) -> Result<TrimSpec> {
    let mut vary = Vec::new();
    for (i, v) in o.array("vary")?.iter().enumerate() {
        let path = format!("{}[{i}]", o.path("vary"));
        let name = v.as_str().ok_or_else(|| {
            Error::scenario(
                &path,
                "expected \"pitch\", \"roll\", \"speed\", \"flight_path\" or an input name",
            )
        })?;
        let var = match name {
            "pitch" => TrimVariable::Pitch,
            "roll" => TrimVariable::Roll,
            "speed" | "flight_path" => {
                let form = start.map_err(|given| {
                    Error::scenario(
                        &path,
                        format!(
                            "'{name}' varies the start's {} as initial.velocity gives it, but this start gives {given}: \
                             give initial.velocity (a speed, heading and flight_path)",
                            if name == "speed" { "speed" } else { "flight-path angle" }
                        ),
                    )
                })?;
                if name == "speed" {
                    TrimVariable::Speed(form)
                } else {
                    TrimVariable::FlightPath
                }
            }
            input => TrimVariable::Input(input_of(vehicle, input, &path)?),
        };
        if vary.contains(&var) {
            return Err(Error::scenario(path, format!("'{name}' is listed twice")));
        }
        vary.push(var);
    }
    if vary.is_empty() {
        return Err(o.err("vary", "a trim varies at least one quantity"));
    }
    let mut set_from_trim = Vec::new();
    if let Some(s) = o.opt_obj("set_from_trim")? {
        for (input, v) in s.entries() {
            let path = s.path(input);
            let n = input_of(vehicle, input, &path)?;
            if vary.contains(&TrimVariable::Input(n)) {
                // The trim would vary it while the flight quantity overwrites it: the
                // solver's value would be reported, not the one the model flies with.
                return Err(Error::scenario(
                    &path,
                    format!("'{input}' is also in trim.vary: an input is either varied or set from the trim, not both"),
                ));
            }
            let signal_name = v.as_str().ok_or_else(|| {
                Error::scenario(
                    &path,
                    "expected the name of a flight quantity, like \"equivalentAirspeed\"",
                )
            })?;
            let (k, sig) = crate::vehicle::signals::signal(signal_name).ok_or_else(|| {
                Error::scenario(
                    &path,
                    format!("'{signal_name}' is not a flight quantity aloft computes"),
                )
            })?;
            let units = &vehicle.inputs()[n].units;
            let unit = crate::units::parse_dml_unit(units).map_err(|e| Error::scenario(&path, e))?;
            if unit.dim != sig.dim {
                return Err(Error::scenario(
                    &path,
                    format!(
                        "{signal_name} is {}, but the input is in '{units}'",
                        sig.dim.describe()
                    ),
                ));
            }
            set_from_trim.push((n, k, 1.0 / unit.factor));
        }
        s.finish(&[])?;
    }
    let zero = match o.get("zero") {
        None => (0..6).collect(),
        Some(v) => {
            let arr = v
                .as_array()
                .ok_or_else(|| o.err("zero", "expected an array of residual names"))?;
            let mut zero = Vec::new();
            for (i, r) in arr.iter().enumerate() {
                let path = format!("{}[{i}]", o.path("zero"));
                let name = r.as_str().unwrap_or("");
                let k = crate::trim::RESIDUALS
                    .iter()
                    .position(|n| *n == name)
                    .ok_or_else(|| {
                        Error::scenario(
                            &path,
                            format!("expected one of {}", crate::trim::RESIDUALS.join(", ")),
                        )
                    })?;
                if zero.contains(&k) {
                    return Err(Error::scenario(path, format!("'{name}' is listed twice")));
                }
                zero.push(k);
            }
            zero
        }
    };
    if zero.len() < vary.len() {
        return Err(o.err(
            "zero",
            format!(
                "{} quantities vary but only {} residuals are zeroed: the trim would not be unique",
                vary.len(),
                zero.len()
            ),
        ));
    }
    let tolerance = o.opt_number("tolerance", 1e-10)?;
    if tolerance <= 0.0 {
        return Err(o.err("tolerance", "must be positive"));
    }
    let max_iterations = o.opt_number("max_iterations", 50.0)?;
    if !(1.0..=10_000.0).contains(&max_iterations) || max_iterations.fract() != 0.0 {
        return Err(o.err("max_iterations", "must be a whole number from 1 to 10000"));
    }
    o.finish(&["vary", "zero", "set_from_trim", "tolerance", "max_iterations"])?;
    Ok(TrimSpec {
        vary,
        set_from_trim,
        zero,
        tolerance,
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        max_iterations: max_iterations as usize,
    })
}

fn parse_events(
    v: &Value,
    vehicle: &Vehicle,
    integrator: &IntegratorSpec,
    duration: f64,
) -> Result<(Vec<Event>, Vec<TriggeredEvent>)> {
    let arr = v
        .as_array()
        .ok_or_else(|| Error::scenario("events", "expected an array of {at, set}"))?;
    let mut events: Vec<Event> = Vec::new();
    let mut triggered: Vec<TriggeredEvent> = Vec::new();
    // `after` names, resolved once every event is read: (index into `triggered`, name, path).
    let mut after: Vec<(usize, String, String)> = Vec::new();
    let mut names: Vec<(String, Option<usize>)> = Vec::new();
    for (i, e) in arr.iter().enumerate() {
        let eo = Obj::new(e, &format!("events[{i}]"))?;
        let name = eo.opt_string("name")?.map(str::to_string);
        if let Some(n) = &name {
            if names.iter().any(|(m, _)| m == n) {
                return Err(eo.err("name", format!("two events are called '{n}'")));
            }
        }
        let change = parse_changes(&eo, vehicle)?;
        let keys = ["name", "set", "add"];
        match (eo.get("at"), eo.get("when"), eo.get("after")) {
            (Some(_), None, None) => {
                let at = event_time(&eo, integrator, duration)?;
                if let Some(prev) = events.last() {
                    if at < prev.at {
                        return Err(eo.err("at", "events must be listed in time order"));
                    }
                }
                eo.finish(&[&keys[..], &["at"]].concat())?;
                names.extend(name.map(|n| (n, None)));
                events.push(Event { at, ..change });
            }
            (None, Some(_), None) => {
                let condition = parse_condition(eo.obj("when")?, vehicle)?;
                eo.finish(&[&keys[..], &["when"]].concat())?;
                let name = name.unwrap_or_else(|| format!("events[{i}]"));
                names.push((name.clone(), Some(triggered.len())));
                triggered.push(TriggeredEvent {
                    name,
                    trigger: Trigger::When(condition),
                    change,
                });
            }
            (None, None, Some(_)) => {
                let of = eo.string("after")?.to_string();
                let delay = eo.quantity("delay", D::Time)?;
                if !(delay > 0.0 && delay.is_finite()) {
                    return Err(eo.err("delay", "the delay after the event it follows must be positive"));
                }
                let path = eo.path("after");
                eo.finish(&[&keys[..], &["after", "delay"]].concat())?;
                let name = name.unwrap_or_else(|| format!("events[{i}]"));
                names.push((name.clone(), Some(triggered.len())));
                after.push((triggered.len(), of, path));
                triggered.push(TriggeredEvent {
                    name,
                    trigger: Trigger::After { event: usize::MAX, delay },
                    change,
                });
            }
            _ => {
                return Err(eo.err(
                    "at",
                    "give exactly one of at (a time), when (a condition) and after (the name of an event triggered by a condition, with a delay)",
                ))
            }
        }
    }
    for (k, of, path) in after {
        let target = match names.iter().find(|(n, _)| *n == of) {
            Some((_, Some(t))) => *t,
            Some((_, None)) => {
                return Err(Error::scenario(
                    &path,
                    format!("'{of}' is a timed event: give this one the time it falls at instead"),
                ))
            }
            None => {
                let known: Vec<&str> = triggered.iter().map(|t| t.name.as_str()).collect();
                return Err(Error::scenario(
                    &path,
                    format!(
                        "no event triggered by a condition is called '{of}' (those there are: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            }
        };
        if let Trigger::After { event, .. } = &mut triggered[k].trigger {
            *event = target;
        }
    }
    // Every `after` chain must reach an event a condition triggers (one that follows itself,
    // or a circle of them, never happens).
    for k in 0..triggered.len() {
        let mut at = k;
        for _ in 0..=triggered.len() {
            match triggered[at].trigger {
                Trigger::After { event, .. } => at = event,
                Trigger::When(_) => break,
            }
        }
        if matches!(triggered[at].trigger, Trigger::After { .. }) {
            return Err(Error::scenario(
                "events",
                format!(
                    "'{}' follows itself through its `after` events: it would never happen",
                    triggered[k].name
                ),
            ));
        }
    }
    Ok((events, triggered))
}

/// The time `at` of a timed event: in the run and, for RK4, on its step grid.
fn event_time(eo: &Obj, integrator: &IntegratorSpec, duration: f64) -> Result<f64> {
    let at = eo.quantity("at", D::Time)?;
    if !(0.0..=duration).contains(&at) {
        return Err(eo.err(
            "at",
            format!("{} s is outside the run (0 to {} s)", show(at), show(duration)),
        ));
    }
    if let IntegratorSpec::Rk4 { step } = integrator {
        let k = at / step;
        if (k - k.round()).abs() > rk4_grid_tolerance(k) {
            return Err(eo.err(
                "at",
                format!(
                    "{} s is not a whole number of RK4 steps of {} s",
                    show(at),
                    show(*step)
                ),
            ));
        }
    }
    Ok(at)
}

/// What an event sets and adds to (inputs, and the vehicle's own states), with `at` NaN.
fn parse_changes(eo: &Obj, vehicle: &Vehicle) -> Result<Event> {
    let mut lists = [Vec::new(), Vec::new()];
    let mut state_lists = [Vec::new(), Vec::new()];
    for ((key, list), state_list) in ["set", "add"].into_iter().zip(&mut lists).zip(&mut state_lists) {
        let Some(so) = eo.opt_obj(key)? else { continue };
        for (name, value) in so.entries() {
            let path = so.path(name);
            if key == "add" && matches!(value, Value::String(s) if s.trim_start().starts_with('+')) {
                return Err(Error::scenario(&path, "write the amount without a '+' sign"));
            }
            let value = parse_value(value, &path)?;
            // A vehicle state (an integrator the scenario declares), in SI; else an input.
            if let (None, Some((k, units, si))) = (vehicle.input_index(name), vehicle.state(name)) {
                let x = crate::vehicle::assembly::value_in(&value, units)
                    .map_err(|e| Error::scenario(&path, e))?;
                state_list.push((k, x * si));
                continue;
            }
            let n = input_of(vehicle, name, &path)?;
            let x = crate::vehicle::assembly::value_in(&value, &vehicle.inputs()[n].units)
                .map_err(|e| Error::scenario(&path, e))?;
            if key == "set" {
                // (What an `add` reaches is known only when it happens: checked then.)
                vehicle.check_input(n, x).map_err(|e| Error::scenario(&path, e))?;
            }
            list.push((n, x));
        }
        so.finish(&[])?;
    }
    let [set, add] = lists;
    let [set_state, add_state] = state_lists;
    if set.is_empty() && add.is_empty() && set_state.is_empty() && add_state.is_empty() {
        return Err(eo.err(
            "set",
            "an event sets or adds to at least one input or vehicle state",
        ));
    }
    Ok(Event {
        at: f64::NAN,
        set,
        add,
        set_state,
        add_state,
    })
}

/// An event's condition: `{"channel": NAME, "above" | "below": number in its units}`, as a
/// stop condition, or `{"state": NAME, "above" | "below": value}` on a vehicle state itself
/// (the value in the state's unit or with one of its own), before the bounds the models
/// read it within.
fn parse_condition(co: Obj, vehicle: &Vehicle) -> Result<EventCondition> {
    let (key, above) = match (co.get("below"), co.get("above")) {
        (Some(_), None) => ("below", false),
        (None, Some(_)) => ("above", true),
        _ => {
            return Err(co.err(
                "above",
                "give exactly one of below and above (the value the condition crosses)",
            ))
        }
    };
    let raw = co.get(key).expect("checked above");
    let condition = match (co.get("channel"), co.get("state")) {
        (Some(_), None) => {
            let channel = co.string("channel")?.to_string();
            check_channel(vehicle, &channel, &co.path("channel"))?;
            EventCondition {
                on: ConditionOn::Channel(channel),
                value: reader::number_at(raw, &co.path(key))?,
                above,
            }
        }
        (None, Some(_)) => {
            let name = co.string("state")?;
            let (k, units, si) = vehicle.state(name).ok_or_else(|| {
                co.err(
                    "state",
                    format!(
                        "'{name}' is not a state of this vehicle (its states: {})",
                        if vehicle.state_names().is_empty() {
                            "none".to_string()
                        } else {
                            vehicle.state_names().join(", ")
                        }
                    ),
                )
            })?;
            let value = crate::vehicle::assembly::value_in(&parse_value(raw, &co.path(key))?, units)
                .map_err(|e| Error::scenario(co.path(key), e))?;
            EventCondition {
                on: ConditionOn::State(k),
                value: value * si,
                above,
            }
        }
        _ => return Err(co.err("channel", "give exactly one of channel and state")),
    };
    co.finish(&["channel", "state", "above", "below"])?;
    Ok(condition)
}

fn positive(o: &Obj, key: &str, x: f64) -> Result<f64> {
    if x > 0.0 {
        Ok(x)
    } else {
        Err(o.err(key, format!("must be positive, got {x}")))
    }
}

fn parse_planet(v: &Value, path: &str) -> Result<(Ellipsoid, Gravity)> {
    if let Some(name) = v.as_str() {
        return match name {
            "wgs84" => Ok((
                Ellipsoid::wgs84(),
                Gravity::J2 { gm: WGS84_GM, j2: WGS84_J2, a: WGS84_A },
            )),
            "round_rotating" => Ok((
                Ellipsoid::new(ROUND_EARTH_R, 0.0, WGS84_OMEGA),
                Gravity::PointMass { gm: WGS84_GM },
            )),
            "round_nonrotating" => Ok((
                Ellipsoid::new(ROUND_EARTH_R, 0.0, 0.0),
                Gravity::PointMass { gm: WGS84_GM },
            )),
            other => Err(Error::scenario(
                path,
                format!("unknown planet '{other}' (accepted: wgs84, round_rotating, round_nonrotating, or an object)"),
            )),
        };
    }
    let o = Obj::new(v, path)?;
    let a = o.quantity("equatorial_radius", D::Length)?;
    if a <= 0.0 {
        return Err(o.err("equatorial_radius", "must be positive"));
    }
    let flattening = o.opt_number("flattening", 0.0)?;
    if !(0.0..1.0).contains(&flattening) {
        return Err(o.err("flattening", format!("must be in [0, 1), got {flattening}")));
    }
    let omega = o.opt_quantity("rotation_rate", D::AngularRate, 0.0)?;
    let gm = o.quantity("gm", D::GravParameter)?;
    if gm <= 0.0 {
        return Err(o.err("gm", "must be positive"));
    }
    let gravity = match o.opt_string("gravity")?.unwrap_or("point_mass") {
        "point_mass" => Gravity::PointMass { gm },
        "j2" => Gravity::J2 {
            gm,
            j2: o.number("j2")?,
            a,
        },
        other => {
            return Err(o.err(
                "gravity",
                format!("unknown gravity model '{other}' (accepted: point_mass, j2)"),
            ))
        }
    };
    o.finish(&[
        "equatorial_radius",
        "flattening",
        "rotation_rate",
        "gm",
        "gravity",
        "j2",
    ])?;
    Ok((Ellipsoid::new(a, flattening, omega), gravity))
}

fn parse_atmosphere(v: Option<&Value>, path: &str) -> Result<Atmosphere> {
    let unknown =
        |name: &str| Error::scenario(path, format!("unknown atmosphere '{name}' (accepted: us1976)"));
    match v {
        None => Ok(Atmosphere::Us1976),
        Some(Value::String(name)) if name == "us1976" => Ok(Atmosphere::Us1976),
        Some(Value::String(name)) => Err(unknown(name)),
        Some(v) => {
            let o = Obj::new(v, path)?;
            let model = o.string("model")?;
            if model != "us1976" {
                return Err(unknown(model));
            }
            let atmosphere = match o.opt_obj("dispersion")? {
                None => Atmosphere::Us1976,
                Some(d) => {
                    let mut k = Dispersion::default();
                    for (name, slot) in [
                        ("density", &mut k.density),
                        ("pressure", &mut k.pressure),
                        ("temperature", &mut k.temperature),
                        ("speed_of_sound", &mut k.speed_of_sound),
                    ] {
                        *slot = d.opt_number(name, 1.0)?;
                        if *slot <= 0.0 {
                            return Err(d.err(name, "a dispersion factor must be positive"));
                        }
                    }
                    d.finish(&["density", "pressure", "temperature", "speed_of_sound"])?;
                    Atmosphere::Us1976Dispersed(k)
                }
            };
            o.finish(&["model", "dispersion"])?;
            Ok(atmosphere)
        }
    }
}

fn parse_wind(o: Obj) -> Result<Wind> {
    let model = o.string("model")?;
    let wind = match model {
        "calm" => {
            o.finish(&["model"])?;
            Wind::Calm
        }
        "constant" => {
            let w = o.vec3("velocity_ned", D::Speed)?;
            o.finish(&["model", "velocity_ned"])?;
            Wind::Constant(w)
        }
        "linear_shear" => {
            let at_zero = o.vec3("at_zero_ned", D::Speed)?;
            let per_metre = o.vec3("gradient_ned", D::PerSecond)?;
            o.finish(&["model", "at_zero_ned", "gradient_ned"])?;
            Wind::LinearShear { at_zero, per_metre }
        }
        "profile" => {
            let arr = o.array("points")?;
            let base = o.path("points");
            let mut points = Vec::with_capacity(arr.len());
            for (i, p) in arr.iter().enumerate() {
                let po = Obj::new(p, &format!("{base}[{i}]"))?;
                let h = po.quantity("altitude", D::Length)?;
                let w = po.vec3("velocity_ned", D::Speed)?;
                po.finish(&["altitude", "velocity_ned"])?;
                if let Some(&(prev, _)) = points.last() {
                    if h <= prev {
                        return Err(Error::scenario(
                            format!("{base}[{i}].altitude"),
                            "altitudes must increase from one point to the next",
                        ));
                    }
                }
                points.push((h, w));
            }
            if points.is_empty() {
                return Err(o.err("points", "needs at least one point"));
            }
            o.finish(&["model", "points"])?;
            Wind::Profile(points.into())
        }
        other => {
            return Err(o.err(
                "model",
                format!("unknown wind model '{other}' (accepted: calm, constant, linear_shear, profile)"),
            ))
        }
    };
    Ok(wind)
}

fn parse_value(v: &Value, path: &str) -> Result<VehicleValue> {
    match v {
        Value::Number(_) => Ok(VehicleValue::Number(reader::number_at(v, path)?)),
        Value::String(s) => Ok(VehicleValue::Quantity(s.clone())),
        _ => Err(Error::scenario(
            path,
            "expected a number (in the unit the model declares) or a string with its unit, like \"10113 ft\"",
        )),
    }
}

/// What a vehicle input's `{"from_start": ...}` reads: the scenario's start.
struct Start<'a> {
    initial: &'a InitialConditions,
    wind: &'a Wind,
}

/// The quantities of the start an input may take its value from.
const FROM_START: [&str; 5] = ["altitude", "latitude", "longitude", "heading", "course"];

impl Start<'_> {
    /// `{"from_start": "altitude"}`: the start's altitude (height above the ellipsoid),
    /// latitude, longitude, heading (the attitude's yaw) or course (the direction of the
    /// velocity over the ground, from north), SI, for the input to hold.
    fn value(&self, v: &Value, path: &str) -> Result<VehicleValue> {
        let o = Obj::new(v, path)?;
        let name = o.string("from_start")?;
        o.finish(&["from_start"])?;
        let ic = self.initial;
        let (x, dim) = match name {
            "altitude" => (ic.position.alt, crate::units::Dim::LENGTH),
            "latitude" => (ic.position.lat, crate::units::Dim::ANGLE),
            "longitude" => (ic.position.lon, crate::units::Dim::ANGLE),
            "heading" => (ic.euler.x, crate::units::Dim::ANGLE),
            "course" => {
                let v = match ic.velocity_frame {
                    VelocityFrame::Ground => ic.v_ned,
                    VelocityFrame::Air => ic.v_ned + self.wind.wind_ned(&ic.position, 0.0),
                };
                if v.x == 0.0 && v.y == 0.0 {
                    return Err(Error::scenario(
                        format!("{path}.from_start"),
                        "the start has no course: it does not move over the ground horizontally",
                    ));
                }
                (crate::math::f::atan2(v.y, v.x), crate::units::Dim::ANGLE)
            }
            other => {
                return Err(Error::scenario(
                    format!("{path}.from_start"),
                    format!(
                        "'{other}' is not a quantity of the start (accepted: {})",
                        FROM_START.join(", ")
                    ),
                ))
            }
        };
        Ok(VehicleValue::Si(x, dim))
    }
}

fn parse_vehicle(o: Obj, files: &dyn Files, start: &Start) -> Result<Vehicle> {
    let mut spec = VehicleSpec {
        name: o.opt_string("name")?.unwrap_or("vehicle").to_string(),
        ..VehicleSpec::default()
    };
    if let Some(v) = o.get("models") {
        let arr = v
            .as_array()
            .ok_or_else(|| o.err("models", "expected an array of {\"dml\": \"file\"} objects"))?;
        for (i, m) in arr.iter().enumerate() {
            let mo = Obj::new(m, &format!("{}[{i}]", o.path("models")))?;
            let reference = mo.string("dml")?.to_string();
            let text = files
                .read(&reference)
                .map_err(|e| mo.err("dml", format!("cannot read '{reference}': {e}")))?;
            let label = reference
                .rsplit(['/', ':'])
                .next()
                .unwrap_or(&reference)
                .to_string();
            let model = crate::daveml::Model::parse(&text, &label)?;
            model.passes_check_data()?;
            let mut constants = Vec::new();
            if let Some(c) = mo.opt_obj("constants")? {
                for (k, v) in c.entries() {
                    constants.push((k.clone(), reader::number_at(v, &c.path(k))?));
                }
                c.finish(&[])?;
            }
            let mut bind = Vec::new();
            if let Some(b) = mo.opt_obj("bind")? {
                for (k, v) in b.entries() {
                    let target = v
                        .as_str()
                        .ok_or_else(|| b.err(k, "expected the name of what the input reads"))?;
                    bind.push((k.clone(), target.to_string()));
                }
                b.finish(&[])?;
            }
            mo.finish(&["dml", "constants", "bind"])?;
            spec.models.push(ModelSpec {
                label,
                model: std::sync::Arc::new(model),
                constants,
                bind,
            });
        }
    }
    if let Some(inputs) = o.opt_obj("inputs")? {
        for (k, v) in inputs.entries() {
            let path = inputs.path(k);
            let value = match v {
                Value::Object(_) => start.value(v, &path)?,
                _ => parse_value(v, &path)?,
            };
            spec.inputs.push((k.clone(), value));
        }
        inputs.finish(&[])?;
    }
    for so in o.opt_objects("states")? {
        let so = so?;
        let name = so.string("name")?.to_string();
        let (derivative, times) = match so.get("derivative") {
            Some(Value::Object(_)) => {
                let d = so.obj("derivative")?;
                if d.get("output").is_some() {
                    // A model output, multiplied by a vehicle input if `times` names one.
                    let output = d.string("output")?.to_string();
                    let times = d.opt_string("times")?.map(str::to_string);
                    d.finish(&["output", "times"])?;
                    (StateRate::Output(output), times)
                } else {
                    let course = d.quantity("ground_velocity_right_of", D::Angle)?;
                    d.finish(&["ground_velocity_right_of", "output", "times"])?;
                    (StateRate::RightOfCourse(course), None)
                }
            }
            _ => (StateRate::Output(so.string("derivative")?.to_string()), None),
        };
        let value = |key: &'static str| -> Result<Option<VehicleValue>> {
            so.get(key).map(|v| parse_value(v, &so.path(key))).transpose()
        };
        let initial = value("initial")?.unwrap_or(VehicleValue::Number(0.0));
        let (min, max) = (value("min")?, value("max")?);
        so.finish(&["name", "derivative", "initial", "min", "max"])?;
        spec.states.push(StateSpec {
            name,
            derivative,
            times,
            initial,
            min,
            max,
        });
    }
    match (o.get("mass"), o.get("inertia")) {
        (None, None) => {
            if o.get("cm_wrt_mrc").is_some() {
                return Err(o.err("cm_wrt_mrc", "only with an explicit mass and inertia"));
            }
        }
        (Some(_), None) => return Err(o.err("inertia", "an explicit mass needs its inertia")),
        (None, Some(_)) => return Err(o.err("mass", "an explicit inertia needs its mass")),
        (Some(_), Some(_)) => {
            let mass = o.quantity("mass", D::Mass)?;
            if mass <= 0.0 {
                return Err(o.err("mass", format!("must be positive, got {}", show(mass))));
            }
            let i = o.obj("inertia")?;
            let moments = DVec3::new(
                i.quantity("ixx", D::Inertia)?,
                i.quantity("iyy", D::Inertia)?,
                i.quantity("izz", D::Inertia)?,
            );
            let ixy = i.opt_quantity("ixy", D::Inertia, 0.0)?;
            let ixz = i.opt_quantity("ixz", D::Inertia, 0.0)?;
            let iyz = i.opt_quantity("iyz", D::Inertia, 0.0)?;
            i.finish(&["ixx", "iyy", "izz", "ixy", "ixz", "iyz"])?;
            let mut mp = MassProperties::new(mass, moments, ixy, ixz, iyz);
            mp.check().map_err(|e| Error::scenario(o.path("inertia"), e))?;
            mp.cm_wrt_mrc = o.opt_vec3("cm_wrt_mrc", D::Length)?;
            spec.mass = Some(mp);
        }
    }
    match o.opt_obj("aero")? {
        Some(a) if a.get("model").and_then(Value::as_str) == Some("derivatives") => {
            spec.derivatives = Some(derivatives::parse_aero(a)?);
        }
        Some(a) => spec.aero = parse_aero(a)?,
        None => {}
    }
    if let Some(t) = o.opt_obj("thrust")? {
        let thrust = derivatives::parse_thrust(t)?;
        match &mut spec.derivatives {
            Some(d) => d.thrust = Some(thrust),
            None => spec.derivatives = Some(derivatives::thrust_only(thrust)),
        }
    }
    let path = o.here().to_string();
    o.finish(&[
        "name",
        "models",
        "inputs",
        "states",
        "mass",
        "inertia",
        "cm_wrt_mrc",
        "aero",
        "thrust",
    ])?;
    Vehicle::assemble(&spec, &path)
}

/// The reference geometry every aerodynamic model of a scenario gives, SI.
pub(super) struct AeroGeometry {
    pub(super) area: f64,
    pub(super) span: f64,
    pub(super) chord: f64,
    /// Below this airspeed the model gives no loads.
    pub(super) min_airspeed: f64,
}

/// `reference_area`, `span` and `chord` (each positive) and `min_airspeed` (positive, default
/// 1e-6 m/s) of `vehicle.aero`.
pub(super) fn parse_aero_geometry(o: &Obj) -> Result<AeroGeometry> {
    let area = o.quantity("reference_area", D::Area)?;
    let span = o.quantity("span", D::Length)?;
    let chord = o.quantity("chord", D::Length)?;
    for (k, v) in [("reference_area", area), ("span", span), ("chord", chord)] {
        if v <= 0.0 {
            return Err(o.err(k, format!("must be positive, got {}", crate::units::show(v))));
        }
    }
    let min_airspeed = o.opt_quantity("min_airspeed", D::Speed, 1e-6)?;
    if min_airspeed <= 0.0 {
        return Err(o.err("min_airspeed", "must be positive"));
    }
    Ok(AeroGeometry {
        area,
        span,
        chord,
        min_airspeed,
    })
}

const COEFFICIENT_NAMES: &[&str] = &[
    "CD", "CY", "CL", "CL_alpha", "CY_beta", "Cl", "Cm", "Cn", "Cl_beta", "Cm_alpha", "Cn_beta", "Clp",
    "Clr", "Cmq", "Cnp", "Cnr",
];

fn parse_aero(o: Obj) -> Result<Option<ConstantAero>> {
    let model = o.string("model")?;
    match model {
        "none" => {
            o.finish(&["model"])?;
            Ok(None)
        }
        "constant" => {
            let AeroGeometry {
                area,
                span,
                chord,
                min_airspeed,
            } = parse_aero_geometry(&o)?;
            let c = o.obj("coefficients")?;
            let mut k = Coefficients::default();
            {
                let fields: [(&'static str, &mut f64); 16] = [
                    ("CD", &mut k.CD),
                    ("CY", &mut k.CY),
                    ("CL", &mut k.CL),
                    ("CL_alpha", &mut k.CL_alpha),
                    ("CY_beta", &mut k.CY_beta),
                    ("Cl", &mut k.Cl),
                    ("Cm", &mut k.Cm),
                    ("Cn", &mut k.Cn),
                    ("Cl_beta", &mut k.Cl_beta),
                    ("Cm_alpha", &mut k.Cm_alpha),
                    ("Cn_beta", &mut k.Cn_beta),
                    ("Clp", &mut k.Clp),
                    ("Clr", &mut k.Clr),
                    ("Cmq", &mut k.Cmq),
                    ("Cnp", &mut k.Cnp),
                    ("Cnr", &mut k.Cnr),
                ];
                for (name, slot) in fields {
                    *slot = c.opt_number(name, 0.0)?;
                }
            }
            c.finish(COEFFICIENT_NAMES)?;
            o.finish(&[
                "model",
                "reference_area",
                "span",
                "chord",
                "min_airspeed",
                "coefficients",
            ])?;
            Ok(Some(ConstantAero {
                area,
                span,
                chord,
                coefficients: k,
                min_airspeed,
            }))
        }
        other => Err(o.err(
            "model",
            format!("unknown aero model '{other}' (accepted: none, constant, derivatives)"),
        )),
    }
}

/// Initial conditions alone (the `initial` section of a scenario), as
/// [`crate::sim::Simulation::reset_to`] takes them; a start speed given as a Mach number,
/// equivalent or calibrated airspeed is converted in the undispersed U.S. Standard
/// Atmosphere 1976 ([`initial_conditions_in`] takes the scenario's).
///
/// # Errors
/// A field that is wrong, named as `initial.<field>`.
pub fn initial_conditions(v: &Value) -> Result<InitialConditions> {
    initial_conditions_in(v, &Atmosphere::Us1976)
}

/// [`initial_conditions`], a start speed converted in `atmosphere` (the scenario's).
///
/// # Errors
/// As [`initial_conditions`].
pub fn initial_conditions_in(v: &Value, atmosphere: &Atmosphere) -> Result<InitialConditions> {
    parse_initial(Obj::new(v, "initial")?, atmosphere)
}

fn parse_initial(o: Obj, atmosphere: &Atmosphere) -> Result<InitialConditions> {
    use core::f64::consts::{FRAC_PI_2, PI};
    let lat = o.quantity("latitude", D::Angle)?;
    if lat.abs() > FRAC_PI_2 * (1.0 + 1e-15) {
        return Err(angle_range(&o, "latitude", lat, "[-90, 90]"));
    }
    let lon = o.quantity("longitude", D::Angle)?;
    if lon.abs() > 2.0 * PI {
        // Beyond a turn either way the wrap would not be exact (1e20 deg has no digits left
        // below 360).
        return Err(angle_range(&o, "longitude", lon, "[-360, 360]"));
    }
    let lon = crate::math::wrap_pi(lon);
    let alt = o.quantity("altitude", D::Length)?;
    if alt < crate::atmosphere::LOWEST {
        return Err(o.err(
            "altitude",
            format!(
                "{} m is below −5 km, where the U.S. Standard Atmosphere 1976 ends",
                show(alt)
            ),
        ));
    }
    let euler = match o.opt_obj("attitude")? {
        None => DVec3::ZERO,
        Some(a) => {
            let e = DVec3::new(
                a.opt_quantity("yaw", D::Angle, 0.0)?,
                a.opt_quantity("pitch", D::Angle, 0.0)?,
                a.opt_quantity("roll", D::Angle, 0.0)?,
            );
            if e.y.abs() > FRAC_PI_2 * (1.0 + 1e-15) {
                return Err(angle_range(&a, "pitch", e.y, "[-90, 90]"));
            }
            for (name, v) in [("yaw", e.x), ("roll", e.z)] {
                if v.abs() > 2.0 * PI {
                    return Err(angle_range(&a, name, v, "[-360, 360]"));
                }
            }
            a.finish(&["yaw", "pitch", "roll"])?;
            e
        }
    };
    let (body_rate, rate_frame) = match o.opt_obj("body_rate")? {
        None => (DVec3::ZERO, RateFrame::Earth),
        Some(r) => {
            let frame = match r.string("frame")? {
                "inertial" => RateFrame::Inertial,
                "earth" => RateFrame::Earth,
                "ned" if lat.abs() >= FRAC_PI_2 => {
                    // "90 deg" is the double nearest π/2, where tan(lat) is 1.6e16: the local
                    // NED frame turns (transport rate V_E tan(lat) / R) without bound there.
                    return Err(r.err(
                        "frame",
                        "'ned' is undefined at a pole: the local north-east-down frame turns without bound there; \
                         give the rate relative to 'earth' or 'inertial'",
                    ));
                }
                "ned" => RateFrame::Ned,
                other => {
                    return Err(r.err(
                        "frame",
                        format!("unknown rate frame '{other}' (accepted: inertial, earth, ned)"),
                    ))
                }
            };
            let w = DVec3::new(
                r.opt_quantity("p", D::AngularRate, 0.0)?,
                r.opt_quantity("q", D::AngularRate, 0.0)?,
                r.opt_quantity("r", D::AngularRate, 0.0)?,
            );
            r.finish(&["frame", "p", "q", "r"])?;
            (w, frame)
        }
    };
    let (v_ned, velocity_frame) = match (o.get("velocity_ned"), o.opt_obj("velocity")?) {
        (Some(_), Some(_)) => return Err(o.err(
            "velocity",
            "give either velocity_ned (NED components) or velocity (speed, heading, flight path), not both",
        )),
        (_, Some(v)) => parse_velocity(v, euler.x, &atmosphere.air(alt))?,
        (_, None) => (o.opt_vec3("velocity_ned", D::Speed)?, VelocityFrame::Ground),
    };
    o.finish(&[
        "latitude",
        "longitude",
        "altitude",
        "velocity_ned",
        "velocity",
        "attitude",
        "body_rate",
    ])?;
    Ok(InitialConditions {
        position: Geodetic { lat, lon, alt },
        v_ned,
        velocity_frame,
        euler,
        body_rate,
        rate_frame,
    })
}

/// The ways `initial.velocity` gives a speed: through the air as true airspeed, Mach number,
/// equivalent or calibrated airspeed, or over the ground.
const SPEEDS: [&str; 6] = [
    "airspeed",
    "true_airspeed",
    "mach",
    "equivalent_airspeed",
    "calibrated_airspeed",
    "ground_speed",
];

/// The form of a start speed given as `key` of `initial.velocity` (one of [`SPEEDS`]).
fn speed_form(key: &str) -> SpeedForm {
    match key {
        "mach" => SpeedForm::Mach,
        "equivalent_airspeed" => SpeedForm::Equivalent,
        "calibrated_airspeed" => SpeedForm::Calibrated,
        "ground_speed" => SpeedForm::Ground,
        _ => SpeedForm::True,
    }
}

/// `initial.velocity`: a speed relative to the ground or the air, along a heading (default
/// the attitude's yaw) and a flight-path angle (climb positive, default 0). A Mach number,
/// equivalent or calibrated airspeed is converted to the true airspeed in `air`, the air at
/// the start ([`SpeedForm::true_speed`]).
fn parse_velocity(v: Obj, yaw: f64, air: &crate::atmosphere::AirState) -> Result<(DVec3, VelocityFrame)> {
    use core::f64::consts::{FRAC_PI_2, PI};
    let given: Vec<&str> = SPEEDS.into_iter().filter(|k| v.get(k).is_some()).collect();
    let [key] = given[..] else {
        return Err(v.err(
            given.get(1).copied().unwrap_or("airspeed"),
            "give exactly one of airspeed (true airspeed, or true_airspeed), mach, equivalent_airspeed, \
             calibrated_airspeed (relative to the air mass) or ground_speed (relative to the ground)",
        ));
    };
    let given = if key == "mach" {
        v.number(key)?
    } else {
        v.quantity(key, D::Speed)?
    };
    if given < 0.0 {
        return Err(v.err(key, "must not be negative (turn the heading instead)"));
    }
    let form = speed_form(key);
    let (speed, frame) = (form.true_speed(given, air), form.frame());
    if !speed.is_finite() {
        return Err(v.err(key, format!("{} is no finite true airspeed here", show(given))));
    }
    let heading = v.opt_quantity("heading", D::Angle, yaw)?;
    if heading.abs() > 2.0 * PI {
        return Err(angle_range(&v, "heading", heading, "[-360, 360]"));
    }
    let gamma = v.opt_quantity("flight_path", D::Angle, 0.0)?;
    if gamma.abs() > FRAC_PI_2 * (1.0 + 1e-15) {
        return Err(angle_range(&v, "flight_path", gamma, "[-90, 90]"));
    }
    let accepted = [key, "heading", "flight_path"];
    // libm's functions, as everywhere in a run: std's would be the platform's (glibc natively,
    // another libm in wasm), which may round differently.
    use crate::math::f;
    let v_ned = speed
        * DVec3::new(
            f::cos(gamma) * f::cos(heading),
            f::cos(gamma) * f::sin(heading),
            -f::sin(gamma),
        );
    v.finish(&accepted)?;
    Ok((v_ned, frame))
}

/// An angle outside its range, said in degrees; a bare number gets the reminder that bare
/// numbers are SI, radians (`"latitude": 45` is 45 rad, not 45 deg).
fn angle_range(o: &Obj, key: &'static str, value: f64, range_deg: &str) -> Error {
    let mut message = format!("{} deg is outside {range_deg} deg", show(value.to_degrees()));
    if matches!(o.get(key), Some(Value::Number(_))) {
        message.push_str(&format!(
            "; a bare number is SI, radians: for degrees write \"{} deg\"",
            show(value)
        ));
    }
    o.err(key, message)
}

fn parse_integrator(o: Obj) -> Result<IntegratorSpec> {
    match o.string("method")? {
        "rk4" => {
            let step = positive(&o, "step", o.quantity("step", D::Time)?)?;
            o.finish(&["method", "step"])?;
            Ok(IntegratorSpec::Rk4 { step })
        }
        "dopri5" => {
            let rtol = o.opt_number("rtol", 1e-10)?;
            let atol = o.opt_number("atol", 1e-10)?;
            if rtol <= 0.0 && atol <= 0.0 {
                return Err(o.err("rtol", "rtol and atol cannot both be zero"));
            }
            if rtol < 0.0 || atol < 0.0 {
                return Err(o.err(if rtol < 0.0 { "rtol" } else { "atol" }, "must not be negative"));
            }
            let max_step = positive(&o, "max_step", o.opt_quantity("max_step", D::Time, 1.0)?)?;
            let initial_step = positive(&o, "initial_step", o.opt_quantity("initial_step", D::Time, 1e-3)?)?;
            let max_steps = o.opt_number("max_steps", Tolerances::DEFAULT_MAX_STEPS as f64)?;
            if !((1.0..=MAX_STEPS).contains(&max_steps) && max_steps.fract() == 0.0) {
                return Err(o.err(
                    "max_steps",
                    format!("must be a whole number of steps from 1 to {MAX_STEPS:e}, got {max_steps}"),
                ));
            }
            o.finish(&["method", "rtol", "atol", "max_step", "initial_step", "max_steps"])?;
            Ok(IntegratorSpec::DormandPrince(Tolerances {
                rtol,
                atol,
                max_step,
                initial_step,
                max_steps: max_steps as u64,
            }))
        }
        other => Err(o.err(
            "method",
            format!("unknown integrator '{other}' (accepted: rk4, dopri5)"),
        )),
    }
}
