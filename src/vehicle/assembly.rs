//! Assembling a vehicle from DAVE-ML models and evaluating it (see the [module
//! documentation](super) for the binding rules).

use std::sync::Arc;

use super::signals::{self, signal, SIGNALS};
use super::{ConstantAero, FlightCondition, Loads, MassProperties, VehicleLoads};
use crate::daveml::{unit_as, Kind, Model};
use crate::error::{Error, Result};
use crate::math::{f, DMat3, DVec3};
use crate::units::{parse_dml_unit, Dim, Unit};

/// One model of a vehicle, as a scenario names it.
#[derive(Clone, Debug)]
pub struct ModelSpec {
    /// Where the model came from (the file reference in the scenario), for messages.
    pub label: String,
    /// The compiled model (shared by every simulation of the scenario).
    pub model: Arc<Model>,
    /// Constants to replace: `varID` and value in the variable's units.
    pub constants: Vec<(String, f64)>,
    /// Inputs to bind to something other than what their name says: input `varID` (or name)
    /// and the name of the signal, state, input or earlier model output it reads.
    pub bind: Vec<(String, String)>,
}

/// A value a scenario gives a vehicle input or state: a number in the unit the model
/// declares, or a quantity with its unit (`"10113 ft"`, `"287.98 kt"`), converted.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// In the declared unit.
    Number(f64),
    /// With a unit of its own.
    Quantity(String),
    /// An SI value of a dimension (what a scenario's `from_start` reads off the start),
    /// divided by the unit's factor (so a start of `"10013 ft"` gives an input in ft 10013).
    Si(f64, Dim),
}

/// What a vehicle state integrates.
#[derive(Clone, Debug, PartialEq)]
pub enum StateRate {
    /// The model output of this name.
    Output(String),
    /// The horizontal velocity relative to the planet to the right of a true course (rad,
    /// from north): the rate of the distance right of a ground track of that course,
    /// `V_E cos χ − V_N sin χ` (the cross-track distance of NESC case 13.4).
    RightOfCourse(f64),
}

/// An integrator the vehicle carries as extra simulation states: `name` is fed to the model
/// inputs of that name, and integrates `derivative`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpec {
    /// Name of the state (the model inputs it feeds have this name).
    pub name: String,
    /// What the state integrates.
    pub derivative: StateRate,
    /// A vehicle input the rate is multiplied by (a stage's firing flag: its propellant is
    /// burnt only while it fires), if any.
    pub times: Option<String>,
    /// Initial value.
    pub initial: Value,
    /// The least and the largest value the models read of the state (a tank's capacity: an
    /// empty tank stays empty, and the mass never falls below the dry mass). The state itself
    /// integrates on, so that a condition on it (a stage's burnout) crosses the bound and is
    /// located exactly: its rate is not cut at the bound, which would bend the integrators'
    /// steps through the crossing.
    pub min: Option<Value>,
    /// See `min`.
    pub max: Option<Value>,
}

/// Everything a vehicle is assembled from.
#[derive(Clone, Debug, Default)]
pub struct VehicleSpec {
    /// Name, for reports.
    pub name: String,
    /// The DAVE-ML models, in the order they run.
    pub models: Vec<ModelSpec>,
    /// Values of vehicle inputs (by name).
    pub inputs: Vec<(String, Value)>,
    /// Integrators carried as simulation states.
    pub states: Vec<StateSpec>,
    /// Mass properties given explicitly (instead of by a model).
    pub mass: Option<MassProperties>,
    /// Constant-coefficient aerodynamics given explicitly.
    pub aero: Option<ConstantAero>,
    /// Aerodynamics (and thrust) from stability and control derivatives.
    pub derivatives: Option<super::derivatives::DerivativeAero>,
}

/// A named vehicle input: a model input that nothing else feeds.
#[derive(Clone, Debug, PartialEq)]
pub struct InputDef {
    /// Its name (the DAVE-ML variable name).
    pub name: String,
    /// The unit its values are in (the declaring model's).
    pub units: String,
    /// Where it is declared: model label and variable id.
    pub declared_in: String,
    /// The default from the model's `initialValue`, if any.
    pub default: Option<f64>,
}

/// The range the models declare for a vehicle input (the `minValue`/`maxValue` of the model
/// inputs it feeds, in the vehicle input's unit; where several models read it, the range all of
/// them accept). A value set from outside the range is refused (see
/// [`Vehicle::check_input`]): a DAVE-ML model limits an input to its range as it reads it, so
/// the value would be flown as the limit, silently.
#[derive(Clone, Debug, PartialEq)]
pub struct InputRange {
    /// Lowest accepted value (−∞ when no model declares one).
    pub min: f64,
    /// Highest accepted value (+∞ when no model declares one).
    pub max: f64,
    /// The model variables that declare it: `F16_control.dml variable throttle`.
    pub declared_in: String,
}

impl InputRange {
    /// `0 to 1`, `at least 0`, `at most 1`.
    fn describe(&self, units: &str) -> String {
        let show = crate::units::show;
        let u = if units.is_empty() || units == "nd" {
            String::new()
        } else {
            format!(" {units}")
        };
        match (self.min.is_finite(), self.max.is_finite()) {
            (true, true) => format!("{} to {}{u}", show(self.min), show(self.max)),
            (true, false) => format!("at least {}{u}", show(self.min)),
            _ => format!("at most {}{u}", show(self.max)),
        }
    }
}

/// Where a model input reads its value.
#[derive(Clone, Copy, Debug, PartialEq)]
enum From {
    Signal(usize),
    Input(usize),
    State(usize),
    Output { model: usize, var: usize },
}

/// `values[var] = source × scale` before a model runs.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Read {
    var: usize,
    from: From,
    scale: f64,
}

/// An SI quantity read off a model: `values[var] × scale`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sink {
    model: usize,
    var: usize,
    scale: f64,
}

#[derive(Clone, Debug)]
struct Instance {
    label: String,
    model: Arc<Model>,
    values: Vec<f64>,
    /// The model's table search hints ([`Model::evaluate_hinted`]): where the last
    /// evaluation's lookups landed, which changes no value, only how soon it is found.
    hints: Vec<u32>,
    reads: Vec<Read>,
    /// Per variable: whether it can change during a run, as an input that reads a flight
    /// quantity, a state or what an earlier model computes from them does, and what the model
    /// computes from such inputs ([`Model::mark_dependents`]). That part of the model is
    /// evaluated at every evaluation of the vehicle, the rest (what it computes from vehicle
    /// inputs alone) by [`Vehicle::refresh`], when an input changes
    /// ([`Model::evaluate_part`]): the values of a whole evaluation, bit for bit, with less
    /// work (NASA's F-16 computes its degrees-to-radians constant and, with its autopilot and
    /// stability augmentation off, eight of its control law's variables from its inputs
    /// alone).
    varies: Vec<bool>,
    dynamic: bool,
}

/// The time derivative of a state, as [`Vehicle::evaluate`] computes it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rate {
    /// A model output (scaled to SI per second).
    Output(Sink),
    /// [`StateRate::RightOfCourse`], by the sine and cosine of the course.
    RightOfCourse { sin: f64, cos: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct StateDef {
    derivative: Rate,
    /// The vehicle input the rate is multiplied by.
    times: Option<usize>,
    /// SI value of one unit of the state.
    unit: f64,
    initial: f64,
    /// Bounds of the value the models read, SI (infinite where the scenario gives none).
    min: f64,
    max: f64,
}

/// A signal a vehicle can record: a vehicle input or a model output.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedSignal {
    /// Channel name: the variable's name and its unit, `elevatorDeflection_deg`.
    pub channel: String,
    /// The unit, as the model writes it.
    pub units: String,
    source: SignalSource,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum SignalSource {
    Input(usize),
    Var { model: usize, var: usize },
}

/// The standard outputs a vehicle's loads and mass are read from.
#[derive(Clone, Debug, Default, PartialEq)]
struct Sinks {
    /// CX, CY, CZ (body), Cl, Cm, Cn, CL, CD.
    coefficient: [Option<Sink>; 8],
    /// S, b, c̄.
    reference: [Option<Sink>; 3],
    aero_force: [Option<Sink>; 3],
    aero_moment: [Option<Sink>; 3],
    thrust_force: [Option<Sink>; 3],
    thrust_moment: [Option<Sink>; 3],
    mass: Option<Sink>,
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
    inertia: [Option<Sink>; 6],
    cm: [Option<Sink>; 3],
}

/// Standard output names, the dimension each must have, and the slot it fills. Beside the
/// AIAA S-119 names, those NASA's own check-case files use (`lateralReferenceLength`, and
/// the two-stage rocket's `bodyThrustForce_X`; its `bodyThrustMoment_*` are declared in N, not
/// N·m, and are 0, so they are not read).
const STANDARD: &[(&[&str], Dim, Slot)] = &[
    (&["aeroBodyForceCoefficient_X"], Dim::NONE, Slot::Coefficient(0)),
    (&["aeroBodyForceCoefficient_Y"], Dim::NONE, Slot::Coefficient(1)),
    (&["aeroBodyForceCoefficient_Z"], Dim::NONE, Slot::Coefficient(2)),
    (
        &["aeroBodyMomentCoefficient_Roll"],
        Dim::NONE,
        Slot::Coefficient(3),
    ),
    (
        &["aeroBodyMomentCoefficient_Pitch"],
        Dim::NONE,
        Slot::Coefficient(4),
    ),
    (
        &["aeroBodyMomentCoefficient_Yaw"],
        Dim::NONE,
        Slot::Coefficient(5),
    ),
    (&["totalCoefficientOfLift"], Dim::NONE, Slot::Coefficient(6)),
    (&["totalCoefficientOfDrag"], Dim::NONE, Slot::Coefficient(7)),
    (
        &["referenceWingArea", "referenceArea"],
        Dim::AREA,
        Slot::Reference(0),
    ),
    (
        &["referenceWingSpan", "lateralReferenceLength"],
        Dim::LENGTH,
        Slot::Reference(1),
    ),
    (
        &["referenceWingChord", "longitudinalReferenceLength"],
        Dim::LENGTH,
        Slot::Reference(2),
    ),
    (&["aeroBodyForce_X"], Dim::FORCE, Slot::AeroForce(0)),
    (&["aeroBodyForce_Y"], Dim::FORCE, Slot::AeroForce(1)),
    (&["aeroBodyForce_Z"], Dim::FORCE, Slot::AeroForce(2)),
    (&["aeroBodyMoment_Roll"], Dim::MOMENT, Slot::AeroMoment(0)),
    (&["aeroBodyMoment_Pitch"], Dim::MOMENT, Slot::AeroMoment(1)),
    (&["aeroBodyMoment_Yaw"], Dim::MOMENT, Slot::AeroMoment(2)),
    (
        &["thrustBodyForce_X", "bodyThrustForce_X"],
        Dim::FORCE,
        Slot::ThrustForce(0),
    ),
    (
        &["thrustBodyForce_Y", "bodyThrustForce_Y"],
        Dim::FORCE,
        Slot::ThrustForce(1),
    ),
    (
        &["thrustBodyForce_Z", "bodyThrustForce_Z"],
        Dim::FORCE,
        Slot::ThrustForce(2),
    ),
    (&["thrustBodyMoment_Roll"], Dim::MOMENT, Slot::ThrustMoment(0)),
    (&["thrustBodyMoment_Pitch"], Dim::MOMENT, Slot::ThrustMoment(1)),
    (&["thrustBodyMoment_Yaw"], Dim::MOMENT, Slot::ThrustMoment(2)),
    (&["totalMass"], Dim::MASS, Slot::Mass),
    (&["bodyMomentOfInertia_Roll"], Dim::INERTIA, Slot::Inertia(0)),
    (&["bodyMomentOfInertia_Pitch"], Dim::INERTIA, Slot::Inertia(1)),
    (&["bodyMomentOfInertia_Yaw"], Dim::INERTIA, Slot::Inertia(2)),
    (&["bodyProductOfInertia_XY"], Dim::INERTIA, Slot::Inertia(3)),
    (
        &["bodyProductOfInertia_ZX", "bodyProductOfInertia_XZ"],
        Dim::INERTIA,
        Slot::Inertia(4),
    ),
    (&["bodyProductOfInertia_YZ"], Dim::INERTIA, Slot::Inertia(5)),
    (&["bodyPositionOfCmWrtMrc_X"], Dim::LENGTH, Slot::Cm(0)),
    (&["bodyPositionOfCmWrtMrc_Y"], Dim::LENGTH, Slot::Cm(1)),
    (&["bodyPositionOfCmWrtMrc_Z"], Dim::LENGTH, Slot::Cm(2)),
];

#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Coefficient(usize),
    Reference(usize),
    AeroForce(usize),
    AeroMoment(usize),
    ThrustForce(usize),
    ThrustMoment(usize),
    Mass,
    Inertia(usize),
    Cm(usize),
}

impl Sinks {
    fn slot(&mut self, s: Slot) -> &mut Option<Sink> {
        match s {
            Slot::Coefficient(i) => &mut self.coefficient[i],
            Slot::Reference(i) => &mut self.reference[i],
            Slot::AeroForce(i) => &mut self.aero_force[i],
            Slot::AeroMoment(i) => &mut self.aero_moment[i],
            Slot::ThrustForce(i) => &mut self.thrust_force[i],
            Slot::ThrustMoment(i) => &mut self.thrust_moment[i],
            Slot::Mass => &mut self.mass,
            Slot::Inertia(i) => &mut self.inertia[i],
            Slot::Cm(i) => &mut self.cm[i],
        }
    }

    /// Body-axis coefficients, wind-axis lift and drag, and dimensional loads are ways of
    /// giving the same aerodynamic force and moment: refuse a vehicle whose models give one
    /// axis two ways (each would be added to the other).
    fn check_alternatives(&self, instances: &[Instance], path: &str) -> Result<()> {
        const AXIS: [&str; 3] = ["X", "Y", "Z"];
        const MOMENT: [&str; 3] = ["roll", "pitch", "yaw"];
        let name = |s: &Sink| {
            let inst = &instances[s.model];
            let v = &inst.model.variables()[s.var];
            format!("{} ({}, line {} of {})", v.id, v.name, v.line, inst.label)
        };
        let c = &self.coefficient;
        let twice = |what: &str, a: &Option<Sink>, b: &Option<Sink>| -> Result<()> {
            match (a, b) {
                (Some(a), Some(b)) => Err(Error::scenario(
                    format!("{path}.models"),
                    format!(
                        "the {what} is given twice, by {} and by {}: body-axis coefficients, wind-axis lift and \
                         drag, and dimensional loads are alternatives (each would be added to the other)",
                        name(a),
                        name(b)
                    ),
                )),
                _ => Ok(()),
            }
        };
        for k in 0..3 {
            let force = format!("aerodynamic force along body {}", AXIS[k]);
            twice(&force, &c[k], &self.aero_force[k])?;
            // Lift and drag (wind axes) act along body X and Z.
            if k != 1 {
                for wind in [&c[6], &c[7]] {
                    twice(&force, &c[k], wind)?;
                    twice(&force, &self.aero_force[k], wind)?;
                }
            }
            twice(
                &format!("aerodynamic {} moment", MOMENT[k]),
                &c[3 + k],
                &self.aero_moment[k],
            )?;
        }
        Ok(())
    }

    fn all(&self) -> impl Iterator<Item = &Sink> {
        self.coefficient
            .iter()
            .chain(&self.reference)
            .chain(&self.aero_force)
            .chain(&self.aero_moment)
            .chain(&self.thrust_force)
            .chain(&self.thrust_moment)
            .chain(std::iter::once(&self.mass))
            .chain(&self.inertia)
            .chain(&self.cm)
            .flatten()
    }

    fn mass_sinks(&self) -> impl Iterator<Item = &Sink> {
        std::iter::once(&self.mass)
            .chain(&self.inertia)
            .chain(&self.cm)
            .flatten()
    }
}

/// A flight vehicle, assembled and ready to evaluate.
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// Name, for reports.
    pub name: String,
    instances: Vec<Instance>,
    inputs: Vec<InputDef>,
    input_values: Vec<f64>,
    /// The range of each input, where a model declares one.
    input_ranges: Vec<Option<InputRange>>,
    states: Vec<StateDef>,
    state_names: Vec<String>,
    /// The unit of each state, as the model inputs it feeds declare it.
    state_unit_names: Vec<String>,
    aero: Option<ConstantAero>,
    derivatives: Option<(super::derivatives::DerivativeAero, super::derivatives::Wiring)>,
    sinks: Sinks,
    fixed_mass: Option<MassProperties>,
    mass: MassProperties,
    j_inv: DMat3,
    mass_dynamic: bool,
    needs_attitude: bool,
    /// What the models' flight quantities need computed ([`super::signals::need`] bits).
    signal_needs: u8,
    /// What the models and the loads need computed: `signal_needs`, and the air's density
    /// when the aerodynamic loads can be other than zero (set by [`Vehicle::refresh`]).
    needs: u8,
    /// The loads, when they depend on nothing the flight changes (no model reads the flight
    /// or a state, and no aerodynamic load can be other than zero); set by `refresh`.
    constant_loads: Option<VehicleLoads>,
    /// Static models must be run again (an input changed).
    dirty: bool,
    signals: Vec<RecordedSignal>,
    /// The α̇ (rad/s) the derivative aerodynamics' α̇ terms took at the last evaluation (0
    /// without them), and why it could not be had there, if it could not. Only read back,
    /// never an input to the next evaluation: each solves its own loop.
    alpha_dot: (f64, Option<super::derivatives::AlphaDotFault>),
}

fn same(a: &str, b: &str) -> bool {
    a.eq_ignore_ascii_case(b)
}

/// The names of `inputs`, for a message: `a, b, c`, or `none`.
fn input_list(inputs: &[InputDef]) -> String {
    if inputs.is_empty() {
        "none".into()
    } else {
        inputs
            .iter()
            .map(|d| d.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The edit distance between `a` and `b` in ASCII letters of either case (insertions,
/// deletions, substitutions and swaps of neighbours each count one).
fn distance(a: &str, b: &str) -> usize {
    let (a, b) = (
        a.to_ascii_lowercase().into_bytes(),
        b.to_ascii_lowercase().into_bytes(),
    );
    // Rows i−2, i−1 and i of the optimal-string-alignment table.
    let mut two_back = vec![0; b.len() + 1];
    let mut back: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut row = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            row[j] = (back[j] + 1).min(row[j - 1] + 1).min(back[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                row[j] = row[j].min(two_back[j - 2] + 1);
            }
        }
        two_back = std::mem::replace(&mut back, row);
    }
    back[b.len()]
}

/// Whether `b` is a typing slip away from the name `a` (other than `a` itself): at most one
/// edit in a name of up to eight letters, two in a longer one.
fn near(a: &str, b: &str) -> bool {
    let d = distance(a, b);
    d > 0 && d <= if a.len() <= 8 { 1 } else { 2 }
}

/// Factor from unit `from` to unit `to` (1 when the strings are the same), checking that they
/// measure the same thing.
fn conversion(from: &str, to: &str) -> std::result::Result<f64, String> {
    if from == to {
        return Ok(1.0);
    }
    let a = parse_dml_unit(from)?;
    let b = parse_dml_unit(to)?;
    if a.dim != b.dim {
        return Err(format!(
            "'{from}' ({}) cannot be converted to '{to}' ({})",
            a.dim.describe(),
            b.dim.describe()
        ));
    }
    Ok(a.factor / b.factor)
}

/// A scenario quantity text (`"10113 ft"`, `"287.98 kt"`, `"0.5"`) in unit `to`.
///
/// # Errors
/// A message for a malformed number, a unit that is not `to`'s kind, or a value that is not
/// finite.
pub fn value_in(v: &Value, to: &str) -> std::result::Result<f64, String> {
    let x = match v {
        Value::Number(x) => *x,
        Value::Si(x, dim) => {
            let target = parse_dml_unit(to)?;
            if target.dim != *dim {
                return Err(format!(
                    "the start gives {}, which cannot be converted to '{to}' ({})",
                    dim.describe(),
                    target.dim.describe()
                ));
            }
            x / target.factor
        }
        Value::Quantity(text) => {
            let text = text.trim();
            let (num, unit) = crate::units::split_number(text);
            let x: f64 = num
                .parse()
                .map_err(|_| format!("'{num}' in '{text}' is not a number"))?;
            if unit.is_empty() {
                x
            } else if let Some(typed) = crate::units::typed_unit(unit) {
                // A unit as people type it (`knots`, `mph`, `lb`), then the model's own.
                let target = parse_dml_unit(to).map_err(|e| format!("'{text}': {e}"))?;
                if typed.dim != target.dim {
                    return Err(format!(
                        "'{text}': '{unit}' ({}) cannot be converted to '{to}' ({})",
                        typed.dim.describe(),
                        target.dim.describe()
                    ));
                }
                x * (typed.factor / target.factor)
            } else {
                let unit = unit.replace('/', "_").replace('*', "");
                x * conversion(&unit, to).map_err(|e| format!("'{text}': {e}"))?
            }
        }
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("{} is not finite", crate::units::show(x)))
    }
}

/// A vehicle being assembled ([`Vehicle::assemble`]): the models taken in so far, in order,
/// with what their inputs read, the vehicle inputs they made, and the standard outputs found.
/// Each step of the assembly is a method; `assemble` runs them in order.
struct Assembly<'s> {
    spec: &'s VehicleSpec,
    /// Prefix of error messages (`vehicle`).
    path: &'s str,
    instances: Vec<Instance>,
    inputs: Vec<InputDef>,
    sinks: Sinks,
    needs_attitude: bool,
    signal_needs: u8,
    /// The unit each state is read in, from the first model input that reads it.
    state_units: Vec<Option<(String, Unit)>>,
    /// The range of each vehicle input, where a model declares one.
    ranges: Vec<Option<InputRange>>,
    /// Standard-named variables not marked as outputs: (model, variable, what they name).
    unmarked: Vec<(usize, usize, Slot)>,
}

impl<'s> Assembly<'s> {
    fn new(spec: &'s VehicleSpec, path: &'s str) -> Self {
        Self {
            spec,
            path,
            instances: Vec::new(),
            inputs: Vec::new(),
            sinks: Sinks::default(),
            needs_attitude: false,
            signal_needs: 0,
            state_units: vec![None; spec.states.len()],
            ranges: Vec::new(),
            unmarked: Vec::new(),
        }
    }

    /// Where model `i` is, for messages: `vehicle.models[1] (F16_aero.dml)`.
    fn model_path(&self, i: usize, m: &ModelSpec) -> String {
        format!("{}.models[{i}] ({})", self.path, m.label)
    }

    /// Take in model `i`: its constants, what each of its inputs reads, and the standard
    /// quantities it gives.
    fn add_model(&mut self, i: usize, ms: &ModelSpec) -> Result<()> {
        let here = self.model_path(i, ms);
        let values = constants(ms, &here)?;
        check_binds(ms, &here)?;
        let mut reads = Vec::new();
        let mut dynamic = false;
        for (k, v) in ms.model.variables().iter().enumerate() {
            if v.is_input() {
                let (read, reads_dynamic) = self.wire_input(ms, &here, k)?;
                dynamic |= reads_dynamic;
                reads.push(read);
            }
        }
        self.standard_outputs(i, ms, &here)?;
        let mut varies = vec![false; values.len()];
        for r in &reads {
            varies[r.var] = match r.from {
                From::Signal(_) | From::State(_) => true,
                From::Input(_) => false,
                From::Output { model, var } => self.instances[model].varies[var],
            };
        }
        ms.model.mark_dependents(&mut varies);
        self.instances.push(Instance {
            label: ms.label.clone(),
            model: Arc::clone(&ms.model),
            values,
            hints: vec![0; ms.model.hint_slots()],
            reads,
            varies,
            dynamic,
        });
        Ok(())
    }

    /// The names a model input may read other than a vehicle input: flight quantities, the
    /// earlier models' outputs and the states.
    fn readable(&self) -> impl Iterator<Item = &str> + '_ {
        let outputs = self.instances.iter().flat_map(|inst| {
            inst.model
                .variables()
                .iter()
                .filter(|o| o.is_output)
                .map(|o| o.name.as_str())
        });
        SIGNALS
            .iter()
            .map(|s| s.name)
            .chain(outputs)
            .chain(self.spec.states.iter().map(|s| s.name.as_str()))
    }

    /// What input `k` of model `ms` reads, in order of precedence: the output of an earlier
    /// model (the nearest one before), a vehicle state, a flight quantity (by name, then by
    /// varID), else a vehicle input of that name (shared by every model input of the name).
    /// Also whether the read makes the model dynamic (it changes during a run).
    fn wire_input(&mut self, ms: &ModelSpec, here: &str, k: usize) -> Result<(Read, bool)> {
        let err = |m: String| Error::scenario(here, m);
        let v = &ms.model.variables()[k];
        let bound = ms
            .bind
            .iter()
            .find(|(t, _)| *t == v.id || *t == v.name)
            .map(|(_, s)| s.as_str());
        // `input:NAME` binds to the vehicle input NAME (a name nothing else has: a vehicle
        // input named as a flight quantity, an earlier model's output or a state would share
        // its recorded channel, and hide it).
        let forced = bound.and_then(|b| b.strip_prefix("input:"));
        if let Some(name) = forced {
            if self.readable().any(|c| same(c, name)) {
                return Err(err(format!(
                    "bind: input {} reads 'input:{name}', but '{name}' is a flight quantity, an earlier \
                     model's output or a state: bind to '{name}' to read it, or name the vehicle input otherwise",
                    v.id
                )));
            }
        }
        let wanted = forced.or(bound).unwrap_or(v.name.as_str());
        // (A forced name is none of the first three, but for the varID fallback of the third.)
        if let Some(r) = self.read_output(v, k, wanted, here)? {
            return Ok(r);
        }
        if let Some(r) = self.read_state(v, k, wanted, here)? {
            return Ok(r);
        }
        let by_id = forced.is_none() && wanted == v.name;
        if let Some(r) = self.read_signal(&ms.model, k, wanted, by_id, here)? {
            return Ok(r);
        }
        self.check_typo(v, bound, forced, wanted, here)?;
        Ok((self.read_vehicle_input(ms, v, k, wanted, here)?, false))
    }

    /// Input `k` (variable `v`) as the output `wanted` of an earlier model, if one gives it.
    fn read_output(
        &self,
        v: &crate::daveml::Variable,
        k: usize,
        wanted: &str,
        here: &str,
    ) -> Result<Option<(Read, bool)>> {
        let producer = self.instances.iter().enumerate().rev().find_map(|(m, inst)| {
            inst.model
                .variables()
                .iter()
                .position(|o| o.is_output && same(&o.name, wanted))
                .map(|o| (m, o))
        });
        let Some((m, o)) = producer else {
            return Ok(None);
        };
        let out = &self.instances[m].model.variables()[o];
        let scale = conversion(&out.units, &v.units)
            .map_err(|e| bad_unit(here, v, &format!("{} of {}", out.id, self.instances[m].label), e))?;
        let read = Read {
            var: k,
            from: From::Output { model: m, var: o },
            scale,
        };
        Ok(Some((read, self.instances[m].dynamic)))
    }

    /// Input `k` (variable `v`) as the vehicle state `wanted`, if there is one.
    fn read_state(
        &mut self,
        v: &crate::daveml::Variable,
        k: usize,
        wanted: &str,
        here: &str,
    ) -> Result<Option<(Read, bool)>> {
        let Some(s) = self.spec.states.iter().position(|s| same(&s.name, wanted)) else {
            return Ok(None);
        };
        let what = format!("the state {}", self.spec.states[s].name);
        let unit = v.unit().map_err(|e| bad_unit(here, v, &what, e))?;
        match &self.state_units[s] {
            Some((_, u)) if u.dim != unit.dim => {
                return Err(bad_unit(
                    here,
                    v,
                    &what,
                    "another model reads this state as a different kind of quantity".into(),
                ))
            }
            Some(_) => {}
            None => self.state_units[s] = Some((v.units.clone(), unit)),
        }
        let read = Read {
            var: k,
            from: From::State(s),
            scale: 1.0 / unit.factor,
        };
        Ok(Some((read, true)))
    }

    /// Input `k` of `model` as the flight quantity `wanted` (or, with `by_id`, the one its
    /// varID names), if it is one.
    fn read_signal(
        &mut self,
        model: &Model,
        k: usize,
        wanted: &str,
        by_id: bool,
        here: &str,
    ) -> Result<Option<(Read, bool)>> {
        let found = signal(wanted).or_else(|| {
            if by_id {
                signal(&model.variables()[k].id)
            } else {
                None
            }
        });
        let Some((s, sig)) = found else {
            return Ok(None);
        };
        let unit = unit_as(model, k, sig.dim, &format!("the flight quantity {}", sig.name))
            .map_err(|e| Error::scenario(here, e.to_string()))?;
        self.needs_attitude |= sig.needs_attitude;
        self.signal_needs |= sig.needs();
        let read = Read {
            var: k,
            from: From::Signal(s),
            scale: 1.0 / unit.factor,
        };
        Ok(Some((read, true)))
    }

    /// A bind that would make a vehicle input of a name a letter or two from a flight
    /// quantity, an earlier model's output or a state is taken for a typo (a model default
    /// would otherwise fly it silently as a constant), unless it says `input:`. A name the
    /// scenario gives a value, or a vehicle input already made, is meant.
    fn check_typo(
        &self,
        v: &crate::daveml::Variable,
        bound: Option<&str>,
        forced: Option<&str>,
        wanted: &str,
        here: &str,
    ) -> Result<()> {
        let declared = self.spec.inputs.iter().any(|(n, _)| same(n, wanted))
            || self.inputs.iter().any(|d| same(&d.name, wanted));
        if let (Some(b), None, false) = (bound, forced, declared) {
            if let Some(meant) = self
                .readable()
                .filter(|c| near(c, b))
                .min_by_key(|c| distance(c, b))
            {
                return Err(Error::scenario(
                    here,
                    format!(
                        "bind: input {} reads '{b}', which is not a flight quantity, an earlier model's output or a \
                         state; did you mean '{meant}'? (\"input:{b}\" makes it a vehicle input of that name)",
                        v.id
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Input `k` (variable `v`) as the vehicle input `wanted`, made on first use.
    fn read_vehicle_input(
        &mut self,
        ms: &ModelSpec,
        v: &crate::daveml::Variable,
        k: usize,
        wanted: &str,
        here: &str,
    ) -> Result<Read> {
        let n = match self.inputs.iter().position(|d| same(&d.name, wanted)) {
            Some(n) => n,
            None => {
                self.inputs.push(InputDef {
                    name: wanted.to_string(),
                    units: v.units.clone(),
                    declared_in: format!("{} variable {}", ms.label, v.id),
                    default: v.initial,
                });
                self.ranges.push(None);
                self.inputs.len() - 1
            }
        };
        let scale = conversion(&self.inputs[n].units, &v.units)
            .map_err(|e| bad_unit(here, v, &format!("the vehicle input {}", self.inputs[n].name), e))?;
        self.limit_input(n, v, &ms.label, scale, here)?;
        Ok(Read {
            var: k,
            from: From::Input(n),
            scale,
        })
    }

    /// Narrow vehicle input `n`'s range to what model input `v` (of model `label`, reading the
    /// input × `scale`) declares, if it declares a `minValue` or `maxValue`.
    fn limit_input(
        &mut self,
        n: usize,
        v: &crate::daveml::Variable,
        label: &str,
        scale: f64,
        here: &str,
    ) -> Result<()> {
        if v.min.is_none() && v.max.is_none() {
            return Ok(());
        }
        let declared = format!("{label} variable {}", v.id);
        let lo = v.min.map_or(f64::NEG_INFINITY, |m| m / scale);
        let hi = v.max.map_or(f64::INFINITY, |m| m / scale);
        self.narrow(n, lo, hi, declared, here)
    }

    /// Narrow vehicle input `n`'s range to `lo`..`hi` (its unit), declared by `declared`.
    fn narrow(&mut self, n: usize, lo: f64, hi: f64, declared: String, here: &str) -> Result<()> {
        let range = match self.ranges[n].take() {
            None => InputRange {
                min: lo,
                max: hi,
                declared_in: declared,
            },
            Some(r) => InputRange {
                min: r.min.max(lo),
                max: r.max.min(hi),
                declared_in: format!("{} and {declared}", r.declared_in),
            },
        };
        if range.min > range.max {
            return Err(Error::scenario(
                here,
                format!(
                    "the models' ranges of the vehicle input {} do not meet ({}): no value is accepted by all",
                    self.inputs[n].name, range.declared_in
                ),
            ));
        }
        self.ranges[n] = Some(range);
        Ok(())
    }

    /// The controls and throttle of derivative aerodynamics as vehicle inputs (shared with a
    /// model input of the same name), within their limits; where each is read.
    fn wire_derivatives(
        &mut self,
    ) -> Result<Option<(super::derivatives::DerivativeAero, super::derivatives::Wiring)>> {
        let Some(d) = &self.spec.derivatives else {
            return Ok(None);
        };
        let here = format!("{}.aero", self.path);
        let mut wiring = super::derivatives::Wiring {
            rho0: crate::atmosphere::us1976(0.0).density,
            ..Default::default()
        };
        let input = |a: &mut Self, name: &str, units: &str, default: f64, range: (f64, f64), what: &str| {
            let n = match a.inputs.iter().position(|i| same(&i.name, name)) {
                Some(n) => n,
                None => {
                    a.inputs.push(InputDef {
                        name: name.to_string(),
                        units: units.to_string(),
                        declared_in: what.to_string(),
                        default: Some(default),
                    });
                    a.ranges.push(None);
                    a.inputs.len() - 1
                }
            };
            let scale = conversion(&a.inputs[n].units, units)
                .map_err(|e| Error::scenario(&here, format!("{what} reads the vehicle input {name}: {e}")))?;
            a.narrow(n, range.0 / scale, range.1 / scale, what.to_string(), &here)?;
            Ok::<_, Error>((n, scale))
        };
        for c in &d.controls {
            let what = format!("{here}.controls.{}", c.name);
            wiring
                .controls
                .push(input(self, &c.name, "deg", c.initial, (c.min, c.max), &what)?);
        }
        if let Some(t) = &d.thrust {
            let what = format!("{here}.thrust");
            wiring.throttle = Some(input(self, &t.throttle, "nd", 0.0, (0.0, 1.0), &what)?);
        }
        Ok(Some((d.clone(), wiring)))
    }

    /// The standard quantities model `i` gives (forces, moments, coefficients, mass
    /// properties), each from one variable of one model.
    fn standard_outputs(&mut self, i: usize, ms: &ModelSpec, here: &str) -> Result<()> {
        let model = &ms.model;
        let vars = model.variables();
        for (k, v) in vars.iter().enumerate() {
            let Some(&(_, dim, slot)) = STANDARD
                .iter()
                .find(|(names, _, _)| names.iter().any(|n| same(n, &v.name) || same(n, &v.id)))
            else {
                continue;
            };
            if !v.is_output {
                // An input of that name reads it; another variable of that name is internal
                // (NASA's F16_inertia keeps its own referenceWingChord), which is fine where
                // some model gives the quantity, and a forgotten <isOutput/> where none does
                // (checked once every model is in).
                if !v.is_input() {
                    self.unmarked.push((i, k, slot));
                }
                continue;
            }
            let unit = unit_as(model, k, dim, &format!("the standard output {}", v.name))
                .map_err(|e| Error::scenario(here, e.to_string()))?;
            let place = self.sinks.slot(slot);
            if let Some(prev) = place {
                // The earlier one may be of this model (not among the instances yet).
                let by = if prev.model == i {
                    let p = &vars[prev.var];
                    format!("{} ({}, line {}) of the same model", p.id, p.name, p.line)
                } else {
                    self.instances[prev.model].label.clone()
                };
                return Err(Error::scenario(
                    here,
                    format!(
                        "output {} ({}, line {}) is also given by {by}: each standard quantity comes from one variable of one model",
                        v.id, v.name, v.line
                    ),
                ));
            }
            *place = Some(Sink {
                model: i,
                var: k,
                scale: unit.factor,
            });
        }
        Ok(())
    }

    /// A standard-named variable not marked as an output is a forgotten `<isOutput/>` where no
    /// model gives that quantity.
    fn check_unmarked_outputs(&mut self) -> Result<()> {
        for &(i, k, slot) in &self.unmarked {
            if self.sinks.slot(slot).is_none() {
                let v = &self.instances[i].model.variables()[k];
                return Err(Error::scenario(
                    self.model_path(i, &self.spec.models[i]),
                    format!(
                        "variable {} ({}, line {}) has the standard name of a quantity aloft reads, and no model \
                         gives that quantity: mark it <isOutput/> (unmarked, it is internal and unused)",
                        v.id, v.name, v.line
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The values of the vehicle inputs: the scenario's, else the models' defaults; every input
    /// must have one.
    fn input_values(&self) -> Result<Vec<f64>> {
        let (path, inputs) = (self.path, &self.inputs);
        let mut input_values: Vec<f64> = inputs.iter().map(|d| d.default.unwrap_or(f64::NAN)).collect();
        let mut set = vec![false; inputs.len()];
        for (name, value) in &self.spec.inputs {
            let here = format!("{path}.inputs.{name}");
            let Some(n) = inputs.iter().position(|d| d.name == *name) else {
                let hint = if signal(name).is_some() {
                    format!("'{name}' is a flight quantity the simulation computes, not an input")
                } else {
                    format!("no model input is called '{name}'")
                };
                return Err(Error::scenario(
                    here,
                    format!("{hint} (the vehicle's inputs: {})", input_list(inputs)),
                ));
            };
            if set[n] {
                return Err(Error::scenario(here, "set twice"));
            }
            set[n] = true;
            input_values[n] = value_in(value, &inputs[n].units).map_err(|e| Error::scenario(&here, e))?;
            if let Some(r) = &self.ranges[n] {
                check_range(&inputs[n], r, input_values[n]).map_err(|e| Error::scenario(&here, e))?;
            }
        }
        // A model's own default outside the range it declares is a fault of the file.
        for (n, d) in inputs.iter().enumerate() {
            if let (false, Some(x), Some(r)) = (set[n], d.default, &self.ranges[n]) {
                check_range(d, r, x).map_err(|e| {
                    Error::scenario(
                        format!("{path}.inputs"),
                        format!(
                            "the default of {} ({}): {e}; give it a value in vehicle.inputs",
                            d.name, d.declared_in
                        ),
                    )
                })?;
            }
        }
        let unset: Vec<String> = inputs
            .iter()
            .zip(&input_values)
            .filter(|(_, v)| v.is_nan())
            .map(|(d, _)| format!("{} ({})", d.name, d.declared_in))
            .collect();
        if !unset.is_empty() {
            return Err(Error::scenario(
                format!("{path}.inputs"),
                format!(
                    "these inputs have no default in their model and must be given a value: {}",
                    unset.join(", ")
                ),
            ));
        }
        Ok(input_values)
    }

    /// The vehicle's states, each with its derivative and initial value, and the unit names
    /// they are read in.
    fn states(&mut self) -> Result<(Vec<StateDef>, Vec<String>)> {
        let mut states = Vec::new();
        let mut state_unit_names = Vec::new();
        for (s, st) in self.spec.states.iter().enumerate() {
            let here = format!("{}.states[{s}]", self.path);
            let (units, unit) = self.state_units[s].clone().ok_or_else(|| {
                Error::scenario(
                    &here,
                    format!(
                        "no model input is called '{}', so the state feeds nothing",
                        st.name
                    ),
                )
            })?;
            let derivative = self.state_rate(st, &units, unit, &here)?;
            state_unit_names.push(units.clone());
            let si = |v: &Value, key: &str| {
                value_in(v, &units)
                    .map(|x| x * unit.factor)
                    .map_err(|e| Error::scenario(format!("{here}.{key}"), e))
            };
            let initial = si(&st.initial, "initial")?;
            let min = st.min.as_ref().map_or(Ok(f64::NEG_INFINITY), |v| si(v, "min"))?;
            let max = st.max.as_ref().map_or(Ok(f64::INFINITY), |v| si(v, "max"))?;
            if min.is_nan() || max.is_nan() || min >= max {
                return Err(Error::scenario(
                    &here,
                    format!("min must be below max (min {min}, max {max}, SI)"),
                ));
            }
            if !(min..=max).contains(&initial) {
                return Err(Error::scenario(
                    format!("{here}.initial"),
                    format!("{initial} (SI) is outside the state's min and max ({min} to {max})"),
                ));
            }
            let times = match &st.times {
                None => None,
                Some(name) => Some(self.inputs.iter().position(|d| same(&d.name, name)).ok_or_else(
                    || {
                        Error::scenario(
                            format!("{here}.derivative.times"),
                            format!(
                                "'{name}' is not a vehicle input (the rate is multiplied by one; inputs: {})",
                                input_list(&self.inputs)
                            ),
                        )
                    },
                )?),
            };
            states.push(StateDef {
                derivative,
                times,
                unit: unit.factor,
                initial,
                min,
                max,
            });
        }
        Ok((states, state_unit_names))
    }

    /// The time derivative of state `st`, read in `units` (`unit`).
    fn state_rate(&mut self, st: &StateSpec, units: &str, unit: Unit, here: &str) -> Result<Rate> {
        match &st.derivative {
            StateRate::Output(name) => {
                let (m, o) = self
                    .instances
                    .iter()
                    .enumerate()
                    .find_map(|(m, inst)| {
                        inst.model
                            .variables()
                            .iter()
                            .position(|o| o.is_output && same(&o.name, name))
                            .map(|o| (m, o))
                    })
                    .ok_or_else(|| {
                        Error::scenario(
                            format!("{here}.derivative"),
                            format!("no model has an output called '{name}'"),
                        )
                    })?;
                let du = unit_as(
                    &self.instances[m].model,
                    o,
                    unit.dim.per_time(),
                    &format!("the derivative of the state {}", st.name),
                )
                .map_err(|e| Error::scenario(format!("{here}.derivative"), e.to_string()))?;
                Ok(Rate::Output(Sink {
                    model: m,
                    var: o,
                    scale: du.factor,
                }))
            }
            StateRate::RightOfCourse(course) => {
                if unit.dim != Dim::LENGTH {
                    return Err(Error::scenario(
                        format!("{here}.derivative"),
                        format!(
                            "a distance right of a course is a length, but the inputs the state feeds are in '{units}'"
                        ),
                    ));
                }
                // The Earth-relative NED velocity is computed for vehicles that read the
                // attitude.
                self.needs_attitude = true;
                Ok(Rate::RightOfCourse {
                    sin: f::sin(*course),
                    cos: f::cos(*course),
                })
            }
        }
    }

    /// Aerodynamic coefficients need the reference lengths they are relative to (a
    /// coefficient that is a constant 0 needs none).
    fn check_references(&self) -> Result<()> {
        let needs = [
            ([0, 1, 2, 6, 7].as_slice(), 0, "referenceWingArea"),
            ([3, 5].as_slice(), 1, "referenceWingSpan"),
            ([4].as_slice(), 2, "referenceWingChord"),
        ];
        for (coefs, r, name) in needs {
            if self.sinks.reference[r].is_some() {
                continue;
            }
            for &c in coefs {
                if let Some(sk) = self.sinks.coefficient[c] {
                    let inst = &self.instances[sk.model];
                    let v = &inst.model.variables()[sk.var];
                    let zero = v.kind == Kind::Constant && inst.values[sk.var] == 0.0;
                    if !zero {
                        return Err(Error::scenario(
                            format!("{}.models", self.path),
                            format!(
                                "{} gives {} ({}) but no model gives the {name} it is relative to",
                                inst.label, v.id, v.name
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// Mass properties come from the scenario or from models, not both, and a mass model
    /// gives the mass and the three moments of inertia. Returns whether they change during a
    /// run (a mass model that reads what changes).
    fn check_mass(&self) -> Result<bool> {
        let path = self.path;
        let has_mass_model = self.sinks.mass_sinks().next().is_some();
        if has_mass_model && self.spec.mass.is_some() {
            return Err(Error::scenario(
                format!("{path}.mass"),
                "the mass properties are given both explicitly and by a model",
            ));
        }
        if !has_mass_model && self.spec.mass.is_none() {
            return Err(Error::scenario(
                format!("{path}.mass"),
                "no mass properties: give mass and inertia, or a model with totalMass and bodyMomentOfInertia_*",
            ));
        }
        if has_mass_model {
            for (k, name) in [
                (0, "bodyMomentOfInertia_Roll"),
                (1, "bodyMomentOfInertia_Pitch"),
                (2, "bodyMomentOfInertia_Yaw"),
            ] {
                if self.sinks.inertia[k].is_none() {
                    return Err(Error::scenario(
                        format!("{path}.models"),
                        format!("no model gives {name}"),
                    ));
                }
            }
            if self.sinks.mass.is_none() {
                return Err(Error::scenario(
                    format!("{path}.models"),
                    "no model gives totalMass",
                ));
            }
        }
        Ok(self.sinks.mass_sinks().any(|s| self.instances[s.model].dynamic))
    }

    /// What the vehicle can record: its inputs, its models' outputs, and each state as the
    /// first model input it feeds reads it (in that input's unit); one signal per channel.
    fn recorded_signals(&self) -> Vec<RecordedSignal> {
        let mut signals = Vec::new();
        for (n, d) in self.inputs.iter().enumerate() {
            signals.push(RecordedSignal {
                channel: channel_name(&d.name, &d.units),
                units: d.units.clone(),
                source: SignalSource::Input(n),
            });
        }
        for (m, inst) in self.instances.iter().enumerate() {
            for (k, v) in inst.model.variables().iter().enumerate() {
                let channel = channel_name(&v.name, &v.units);
                if v.is_output && !signals.iter().any(|s| s.channel == channel) {
                    signals.push(RecordedSignal {
                        channel,
                        units: v.units.clone(),
                        source: SignalSource::Var { model: m, var: k },
                    });
                }
            }
        }
        for st in &self.spec.states {
            let fed = self.instances.iter().enumerate().find_map(|(m, inst)| {
                inst.model
                    .variables()
                    .iter()
                    .position(|v| v.is_input() && same(&v.name, &st.name))
                    .map(|k| (m, k))
            });
            if let Some((m, k)) = fed {
                let v = &self.instances[m].model.variables()[k];
                let channel = channel_name(&st.name, &v.units);
                if !signals.iter().any(|s| s.channel == channel) {
                    signals.push(RecordedSignal {
                        channel,
                        units: v.units.clone(),
                        source: SignalSource::Var { model: m, var: k },
                    });
                }
            }
        }
        signals
    }
}

/// Whether `value` of input `d` is within its range `r`, or the refusal naming the input, the
/// value, the range and where it is declared.
fn check_range(d: &InputDef, r: &InputRange, value: f64) -> std::result::Result<(), String> {
    if value >= r.min && value <= r.max {
        return Ok(());
    }
    let show = crate::units::show;
    let unit = if d.units.is_empty() || d.units == "nd" {
        String::new()
    } else {
        format!(" {}", d.units)
    };
    Err(format!(
        "{} = {}{unit} is outside its range, {} (the minValue/maxValue of {}): the model would fly it as {}{unit}",
        d.name,
        show(value),
        r.describe(&d.units),
        r.declared_in,
        show(value.clamp(r.min, r.max))
    ))
}

/// The model's initial values with the scenario's `constants` in place of its own.
fn constants(ms: &ModelSpec, here: &str) -> Result<Vec<f64>> {
    let err = |m: String| Error::scenario(here, m);
    let model = &ms.model;
    let vars = model.variables();
    let mut values = model.initial_values();
    for (id, value) in &ms.constants {
        let k = model
            .index(id)
            .or_else(|| vars.iter().position(|v| v.name == *id))
            .ok_or_else(|| err(format!("constants: the model has no variable '{id}'")))?;
        if vars[k].kind != Kind::Constant {
            return Err(err(format!(
                "constants: '{id}' is not a constant of the model (it is {})",
                match vars[k].kind {
                    Kind::Input => "an input: set it in vehicle.inputs",
                    Kind::Calculation => "computed by a calculation",
                    Kind::Function => "computed by a table",
                    Kind::Constant => unreachable!("checked above"),
                }
            )));
        }
        if !value.is_finite() {
            return Err(err(format!("constants: '{id}' is not finite")));
        }
        values[k] = *value;
    }
    Ok(values)
}

/// Every input a `bind` names is an input of the model.
fn check_binds(ms: &ModelSpec, here: &str) -> Result<()> {
    let vars = ms.model.variables();
    for (target, _) in &ms.bind {
        if !vars
            .iter()
            .any(|v| v.is_input() && (v.id == *target || v.name == *target))
        {
            return Err(Error::scenario(
                here,
                format!("bind: the model has no input '{target}'"),
            ));
        }
    }
    Ok(())
}

/// An input that cannot read `what` in its unit.
fn bad_unit(here: &str, v: &crate::daveml::Variable, what: &str, e: String) -> Error {
    Error::scenario(here, format!("input {} ({}) read from {what}: {e}", v.id, v.name))
}

impl Vehicle {
    /// A vehicle with explicit mass properties and, optionally, constant aerodynamics.
    #[must_use]
    pub fn simple(name: &str, mass: MassProperties, aero: Option<ConstantAero>) -> Self {
        Self::assemble(
            &VehicleSpec {
                name: name.to_string(),
                mass: Some(mass),
                aero,
                ..VehicleSpec::default()
            },
            "vehicle",
        )
        .expect("a vehicle without models always assembles")
    }

    /// Assemble a vehicle. `path` prefixes error messages (`vehicle`).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the model, variable and what is wrong: a constant that does
    /// not exist, a unit that does not match what it is bound to, an input set twice or
    /// never, a standard output given by two models, aerodynamic coefficients without their
    /// reference lengths, missing or unphysical mass properties.
    pub fn assemble(spec: &VehicleSpec, path: &str) -> Result<Self> {
        let mut a = Assembly::new(spec, path);
        for (i, ms) in spec.models.iter().enumerate() {
            a.add_model(i, ms)?;
        }
        let derivatives = a.wire_derivatives()?;
        a.check_unmarked_outputs()?;
        a.sinks.check_alternatives(&a.instances, path)?;
        let input_values = a.input_values()?;
        let (states, state_unit_names) = a.states()?;
        a.check_references()?;
        let mass_dynamic = a.check_mass()?;
        let signals = a.recorded_signals();
        let Assembly {
            instances,
            inputs,
            sinks,
            needs_attitude,
            signal_needs,
            ranges: input_ranges,
            ..
        } = a;
        let mut vehicle = Self {
            name: spec.name.clone(),
            instances,
            inputs,
            input_values,
            input_ranges,
            states,
            state_names: spec.states.iter().map(|s| s.name.clone()).collect(),
            state_unit_names,
            aero: spec.aero,
            derivatives,
            sinks,
            fixed_mass: spec.mass,
            mass: spec
                .mass
                .unwrap_or(MassProperties::new(1.0, DVec3::ONE, 0.0, 0.0, 0.0)),
            j_inv: DMat3::IDENTITY,
            mass_dynamic,
            needs_attitude,
            signal_needs,
            needs: crate::vehicle::signals::need::ALL,
            constant_loads: None,
            alpha_dot: (0.0, None),
            dirty: true,
            signals,
        };
        vehicle.refresh();
        if !mass_dynamic {
            vehicle
                .mass
                .check()
                .map_err(|e| Error::scenario(format!("{path}.mass"), e))?;
        }
        Ok(vehicle)
    }

    /// Evaluate again what the models compute from the vehicle's inputs alone (every static
    /// model, the static part of the others) and update cached mass properties (after an
    /// input changed).
    pub fn refresh(&mut self) {
        for m in 0..self.instances.len() {
            self.run(m, &FlightCondition::default(), &[], false);
        }
        if !self.mass_dynamic {
            self.update_mass();
        }
        self.needs = self.signal_needs | self.loads_needs();
        self.dirty = false;
        self.constant_loads = None;
        if self.needs == 0 && self.states.is_empty() && self.instances.iter().all(|i| !i.dynamic) {
            let loads = self.evaluate(&FlightCondition::default(), &[], &mut []);
            self.constant_loads = Some(loads);
        }
    }

    /// The loads, when nothing the flight changes can change them (see `refresh`): the
    /// equations of motion then skip the flight condition altogether.
    #[must_use]
    #[inline]
    pub fn constant_loads(&self) -> Option<VehicleLoads> {
        if self.dirty {
            None
        } else {
            self.constant_loads
        }
    }

    /// What the loads need beyond the state: the air's density when an aerodynamic load can
    /// be other than zero (a coefficient or load from a model that reads the flight, or a
    /// static one that is not zero, or constant coefficients), and the angles for constant
    /// coefficients.
    fn loads_needs(&self) -> u8 {
        use crate::vehicle::signals::need;
        let s = &self.sinks;
        let live = |k: &Option<Sink>| {
            k.is_some_and(|k| self.instances[k.model].dynamic || self.instances[k.model].values[k.var] != 0.0)
        };
        let mut n = 0;
        if s.coefficient
            .iter()
            .chain(&s.aero_force)
            .chain(&s.aero_moment)
            .any(live)
        {
            n |= need::DENSITY;
        }
        if self.aero.is_some() || self.derivatives.is_some() {
            n |= need::DENSITY | need::ANGLES;
        }
        n
    }

    /// What the vehicle needs of the flight condition ([`super::signals::need`] bits): the
    /// equations of motion compute only that.
    #[must_use]
    pub fn needs(&self) -> u8 {
        if self.dirty {
            crate::vehicle::signals::need::ALL
        } else {
            self.needs
        }
    }

    /// Evaluate the part of model `m` that can change during a run (`moving`, with the flight
    /// condition `fc` and the states), or the rest (see [`Instance::varies`]).
    fn run(&mut self, m: usize, fc: &FlightCondition, states: &[f64], moving: bool) {
        let (before, rest) = self.instances.split_at_mut(m);
        let inst = &mut rest[0];
        for r in &inst.reads {
            if inst.varies[r.var] != moving {
                continue;
            }
            let x = match r.from {
                From::Signal(s) => signals::value(s, fc),
                From::Input(n) => self.input_values[n],
                From::State(s) => states[s].clamp(self.states[s].min, self.states[s].max),
                From::Output { model, var } => before[model].values[var],
            };
            inst.values[r.var] = x * r.scale;
        }
        inst.model
            .evaluate_part(&mut inst.values, &mut inst.hints, &inst.varies, moving);
    }

    #[inline]
    fn read(&self, s: &Option<Sink>) -> f64 {
        s.map_or(0.0, |s| self.instances[s.model].values[s.var] * s.scale)
    }

    fn update_mass(&mut self) {
        let mp = self.fixed_mass.unwrap_or_else(|| {
            let i = &self.sinks.inertia;
            let mut mp = MassProperties::new(
                self.read(&self.sinks.mass),
                DVec3::new(self.read(&i[0]), self.read(&i[1]), self.read(&i[2])),
                self.read(&i[3]),
                self.read(&i[4]),
                self.read(&i[5]),
            );
            let c = &self.sinks.cm;
            mp.cm_wrt_mrc = DVec3::new(self.read(&c[0]), self.read(&c[1]), self.read(&c[2]));
            mp
        });
        self.mass = mp;
        self.j_inv = mp.inertia.inverse();
    }

    /// Evaluate every model at flight condition `fc`, with the vehicle's states `states`
    /// (SI); write the states' derivatives to `dstates` and return the loads about the centre
    /// of mass. Allocation-free.
    pub fn evaluate(&mut self, fc: &FlightCondition, states: &[f64], dstates: &mut [f64]) -> VehicleLoads {
        if self.dirty {
            self.refresh();
        }
        for m in 0..self.instances.len() {
            if self.instances[m].dynamic {
                self.run(m, fc, states, true);
            }
        }
        if self.mass_dynamic {
            self.update_mass();
        }
        let s = &self.sinks;
        let c: [f64; 8] = std::array::from_fn(|k| self.read(&s.coefficient[k]));
        let qs = fc.qbar * self.read(&s.reference[0]);
        // Drag along −x of the wind axes (the air-relative velocity's direction), lift along
        // −z of the stability axes; both from the velocity itself, no angle needed (at zero
        // airspeed the angles are zero).
        let v = fc.v_air_b;
        let xz = f::sqrt(v.x * v.x + v.z * v.z);
        let (x_w, z_s) = if fc.airspeed > 0.0 && xz > 0.0 {
            (v / fc.airspeed, DVec3::new(-v.z / xz, 0.0, v.x / xz))
        } else if fc.airspeed > 0.0 {
            (v / fc.airspeed, DVec3::new(0.0, 0.0, 1.0))
        } else {
            (DVec3::X, DVec3::Z)
        };
        let dimensional = DVec3::new(
            self.read(&s.aero_force[0]),
            self.read(&s.aero_force[1]),
            self.read(&s.aero_force[2]),
        );
        let mut force =
            DVec3::new(c[0], c[1], c[2]) * qs - x_w * (qs * c[7]) - z_s * (qs * c[6]) + dimensional;
        let (span, chord) = (self.read(&s.reference[1]), self.read(&s.reference[2]));
        let mut moment_mrc = DVec3::new(qs * span * c[3], qs * chord * c[4], qs * span * c[5])
            + DVec3::new(
                self.read(&s.aero_moment[0]),
                self.read(&s.aero_moment[1]),
                self.read(&s.aero_moment[2]),
            );
        if let Some(aero) = &self.aero {
            let l = aero.loads_mrc(fc);
            force += l.force;
            moment_mrc += l.moment;
        }
        let model_thrust = Loads {
            force: DVec3::new(
                self.read(&s.thrust_force[0]),
                self.read(&s.thrust_force[1]),
                self.read(&s.thrust_force[2]),
            ),
            moment: DVec3::new(
                self.read(&s.thrust_moment[0]),
                self.read(&s.thrust_moment[1]),
                self.read(&s.thrust_moment[2]),
            ),
        };
        let mut derived_thrust = Loads::default();
        self.alpha_dot = (0.0, None);
        if let Some((d, wiring)) = &self.derivatives {
            let (mut l, mut t) = d.loads(fc, &self.input_values, wiring, 0.0);
            if d.has_alpha_dot() {
                // The loop α̇ → loads → α̇, solved exactly (see `derivatives`): every contact
                // force at α̇ = 0, then the loads again at the α̇ that solves it.
                let at_zero = force + l.force + t.force + model_thrust.force + fc.external_force;
                self.alpha_dot = match d.alpha_dot(fc, at_zero, self.mass.mass) {
                    Ok(x) => (x, None),
                    Err(e) => (f64::NAN, Some(e)),
                };
                (l, t) = d.loads(fc, &self.input_values, wiring, self.alpha_dot.0);
            }
            force += l.force;
            moment_mrc += l.moment;
            derived_thrust = t;
        }
        let aero = Loads {
            force,
            moment: moment_mrc - self.mass.cm_wrt_mrc.cross(force),
        };
        let thrust = derived_thrust + model_thrust;
        for (d, st) in dstates.iter_mut().zip(&self.states) {
            let mut rate = match st.derivative {
                Rate::Output(o) => self.instances[o.model].values[o.var] * o.scale,
                Rate::RightOfCourse { sin, cos } => fc.v_ned.y * cos - fc.v_ned.x * sin,
            };
            if let Some(n) = st.times {
                rate *= self.input_values[n];
            }
            *d = rate;
        }
        VehicleLoads { aero, thrust }
    }

    /// The current mass properties.
    #[must_use]
    pub fn mass(&self) -> &MassProperties {
        &self.mass
    }

    /// The inverse of the current inertia tensor.
    #[must_use]
    pub fn inertia_inverse(&self) -> DMat3 {
        self.j_inv
    }

    /// Whether some model reads the attitude or the NED velocity.
    #[must_use]
    pub fn needs_attitude(&self) -> bool {
        self.needs_attitude
    }

    /// Number of states the vehicle adds to the rigid body's.
    #[must_use]
    pub fn state_count(&self) -> usize {
        self.states.len()
    }

    /// Names of the vehicle's states.
    #[must_use]
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }

    /// Initial values of the vehicle's states, SI.
    #[must_use]
    pub fn initial_states(&self) -> Vec<f64> {
        self.states.iter().map(|s| s.initial).collect()
    }

    /// The index of the state called `name`, its unit as the model inputs it feeds declare
    /// it, and the SI value of one such unit.
    #[must_use]
    pub fn state(&self, name: &str) -> Option<(usize, &str, f64)> {
        let k = self.state_names.iter().position(|n| n == name)?;
        Some((k, self.state_unit_names[k].as_str(), self.states[k].unit))
    }

    /// SI value of one unit of each state (the unit of the model input it feeds).
    #[must_use]
    pub fn state_units(&self) -> Vec<f64> {
        self.states.iter().map(|s| s.unit).collect()
    }

    /// The vehicle's named inputs.
    #[must_use]
    pub fn inputs(&self) -> &[InputDef] {
        &self.inputs
    }

    /// The index of the input called `name`.
    #[must_use]
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|d| d.name == name)
    }

    /// The current value of every input, in each input's unit.
    #[must_use]
    pub fn input_values(&self) -> &[f64] {
        &self.input_values
    }

    /// Set input `index` to `value` (in the input's unit). The models read it at their next
    /// evaluation.
    ///
    /// # Errors
    /// A message for an index out of range or a value that is not finite; nothing changes.
    pub fn set_input_value(&mut self, index: usize, value: f64) -> std::result::Result<(), String> {
        let Some(def) = self.inputs.get(index) else {
            return Err(format!(
                "no input {index} (the vehicle has {})",
                self.inputs.len()
            ));
        };
        if !value.is_finite() {
            return Err(format!(
                "input {}: {} is not finite",
                def.name,
                crate::units::show(value)
            ));
        }
        // By bits, so that −0.0 replaces 0.0 (a model may tell them apart, through atan2).
        if self.input_values[index].to_bits() != value.to_bits() {
            self.input_values[index] = value;
            self.dirty = true;
        }
        Ok(())
    }

    /// The range the models declare for input `index` (their `minValue`/`maxValue`, in the
    /// input's unit), if they declare one.
    #[must_use]
    pub fn input_range(&self, index: usize) -> Option<&InputRange> {
        self.input_ranges.get(index)?.as_ref()
    }

    /// Whether `value` may be set from outside (the scenario, an event, Rust or JS) as input
    /// `index`: finite, and within the range the models declare for it. Nothing changes.
    ///
    /// # Errors
    /// A message naming the input, the value, its range and the model variables that
    /// declare it (a value outside would be flown as the limit, the model saturating it).
    pub fn check_input(&self, index: usize, value: f64) -> std::result::Result<(), String> {
        let Some(def) = self.inputs.get(index) else {
            return Err(format!(
                "no input {index} (the vehicle has {})",
                self.inputs.len()
            ));
        };
        if !value.is_finite() {
            return Err(format!(
                "input {}: {} is not finite",
                def.name,
                crate::units::show(value)
            ));
        }
        match &self.input_ranges[index] {
            Some(r) => check_range(def, r, value),
            None => Ok(()),
        }
    }

    /// Set the input called `name` (in its unit).
    ///
    /// # Errors
    /// An unknown name (the message lists the inputs) or a value that is not finite.
    pub fn set_input(&mut self, name: &str, value: f64) -> std::result::Result<(), String> {
        let index = self.input_index(name).ok_or_else(|| self.no_input(name))?;
        self.set_input_value(index, value)
    }

    /// The message for an input `name` this vehicle does not have, listing the ones it has.
    #[must_use]
    pub fn no_input(&self, name: &str) -> String {
        format!(
            "the vehicle has no input '{name}' (its inputs: {})",
            input_list(&self.inputs)
        )
    }

    /// The signals the vehicle can record (inputs and model outputs), with channel names.
    #[must_use]
    pub fn signals(&self) -> &[RecordedSignal] {
        &self.signals
    }

    /// The current value of recordable signal `k`, in its unit (as of the last evaluation).
    #[must_use]
    pub fn signal_value(&self, k: usize) -> f64 {
        match self.signals[k].source {
            SignalSource::Input(n) => self.input_values[n],
            SignalSource::Var { model, var } => self.instances[model].values[var],
        }
    }

    /// Where a model evaluation went wrong: the first model variable, in evaluation order,
    /// that is not finite after the last evaluation (a piecewise with no true piece, a
    /// division by zero), as `model: variable (line)`.
    /// Or, with every model variable finite, the α̇ terms of derivative aerodynamics, where
    /// their α̇ is undefined or their loop has no solution.
    #[must_use]
    pub fn fault(&self) -> Option<String> {
        self.instances
            .iter()
            .find_map(|inst| {
                inst.model
                    .first_non_finite(&inst.values)
                    .map(|v| format!("{} variable {} ({}, line {})", inst.label, v.id, v.name, v.line))
            })
            .or_else(|| self.alpha_dot.1.map(|e| e.describe()))
    }

    /// Whether the derivative aerodynamics have α̇ terms: the equations of motion then give
    /// the flight condition the kinematics α̇ is taken from.
    #[must_use]
    #[inline]
    pub fn has_alpha_dot(&self) -> bool {
        self.derivatives.as_ref().is_some_and(|(d, _)| d.has_alpha_dot())
    }

    /// The α̇ (rad/s) the α̇ terms of the derivative aerodynamics took at the last evaluation:
    /// the one that solves their loop with the loads there (0 without α̇ terms, NaN where
    /// [`Vehicle::fault`] says why there is none).
    #[must_use]
    pub fn alpha_dot(&self) -> f64 {
        self.alpha_dot.0
    }

    /// The labels of the vehicle's models, in order.
    #[must_use]
    pub fn model_labels(&self) -> Vec<&str> {
        self.instances.iter().map(|i| i.label.as_str()).collect()
    }

    /// Whether any standard output comes from a model (as opposed to explicit properties).
    #[must_use]
    pub fn has_models(&self) -> bool {
        !self.instances.is_empty() && self.sinks.all().next().is_some()
    }
}

/// The channel name of a vehicle signal: its name and unit, `elevatorDeflection_deg`.
fn channel_name(name: &str, units: &str) -> String {
    let units: String = units
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if units.is_empty() || units == "nd" {
        name.to_string()
    } else {
        format!("{name}_{units}")
    }
}

#[cfg(test)]
mod tests {
    use super::{distance, near};

    #[test]
    fn typing_slips_are_one_or_two_edits() {
        for (a, b, d) in [
            ("angleOfAttack", "angleOfAtack", 1),
            ("angleOfAttack", "ANGLEOFATTACK", 0),
            ("mach", "mahc", 1),
            ("mach", "mach2", 1),
            ("trueAirspeed", "truAirsped", 2),
            ("abc", "", 3),
            ("", "", 0),
            ("kitten", "sitting", 3),
        ] {
            assert_eq!(distance(a, b), d, "{a} {b}");
            assert_eq!(distance(b, a), d, "{b} {a}");
        }
        assert!(near("angleOfAttack", "angleOfAtack") && near("trueAirspeed", "truAirsped"));
        assert!(near("mach", "mahc") && !near("mach", "mach") && !near("mach", "machCmd"));
        assert!(!near("latitude", "latitudeCmd") && !near("mach", "much2"));
    }
}
