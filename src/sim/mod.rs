//! The simulation: a model, its state, an integrator, timed events, stop conditions and a
//! recorder.
//!
//! Time keeping is exact: with RK4 the time after n steps is `n · h` (no accumulated
//! sum), and output times are `k · output_step`. With Dormand–Prince the integrator takes
//! its own adaptive steps and the states at output times and at the times the caller asks
//! for come from its dense output; the integrator's own state may run ahead of the
//! simulation's public time, except across an event, where it stops exactly at the event's
//! time and restarts from there (an input change is a discontinuity of the derivative).
//!
//! A vehicle with a `trim` section is trimmed when the simulation is built; the trimmed
//! state is the one `reset` returns to. Events change vehicle inputs at their times; the
//! sample recorded at an event's time shows the inputs it set, or with the scenario's
//! `event_samples: "before"` the state and outputs before the event (CASES.md item 11).
//!
//! **Stopping.** A run stops before its duration when a stop condition of the scenario
//! fires (ground contact, on by default for a run that starts above the ground; a channel
//! crossing a value), and when it cannot go on: a state that is no longer finite, a vehicle
//! that uses the air going below −5 km (where the Standard Atmosphere ends), a full
//! recorder, an adaptive integrator whose step underflows or that needs more than its
//! `max_steps` to reach the next output. A condition's crossing is located inside the step,
//! to 1e-10 s (on RK4 steps of the partial size, on Dormand–Prince's dense output), and the
//! final sample is recorded at that time. Everything up to the stop is kept (time, state, recording); [`Simulation::stop`]
//! says when and why, and further steps are refused until [`Simulation::reset`]. A stop by a
//! condition is the run's normal end (the call that reached it returns `Ok`); the others are
//! returned as errors too. Only invalid arguments leave a simulation exactly as it was.

mod batch;
mod observe;
mod ode;
mod recorder;
mod snapshot;

pub use crate::channels::{channel, channel_index, ChannelDef, CHANNELS};
pub use crate::dynamics::Disturbance;
pub use crate::scenario::MAX_SAMPLES;
pub use batch::{Batch, LOAD_CONTROLS};
pub use observe::OBSERVATION;
pub use recorder::{Fnv64, Full, Recorder};
pub use snapshot::{FINGERPRINTED as SNAPSHOT_PARTS, VERSION as SNAPSHOT_VERSION};

use crate::dynamics::{InitialConditions, Model, Outputs, RigidBody, N_RIGID};
use crate::error::{Error, Result};
use crate::integrate::{DormandPrince, Rk4, StepError};
use crate::math::{length, DVec3};
use crate::scenario::{EventSamples, Files, IntegratorSpec, RecordSpec, Scenario};
use crate::trim::TrimReport;

#[derive(Clone, Debug)]
enum Stepper {
    Rk4 {
        rk: Rk4,
        h: f64,
        /// Output every `every` steps.
        every: u64,
        out: Vec<f64>,
    },
    Dopri {
        dp: Box<DormandPrince>,
        /// Integrator time and state (at or ahead of the public time).
        t_int: f64,
        x_int: Vec<f64>,
        /// Interpolated states.
        scratch: Vec<f64>,
    },
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The height above the ellipsoid reached the terrain elevation.
    Ground,
    /// Stop condition `n` of the scenario's `stop.when` fired.
    Condition(usize),
    /// A vehicle that uses the air went below −5 km, where the Standard Atmosphere ends.
    BelowAtmosphere,
    /// The state stopped being finite.
    NonFinite,
    /// The recorder holds [`MAX_SAMPLES`] samples.
    RecorderFull,
    /// The adaptive integrator could not go on: its step underflowed, or it needed more than
    /// its [`max_steps`](crate::integrate::Tolerances::max_steps) to reach the next output.
    Integrator,
}

impl StopReason {
    /// A short name: `ground`, `condition`, `below-atmosphere`, `non-finite`, `recorder-full`,
    /// `integrator`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Ground => "ground",
            Self::Condition(_) => "condition",
            Self::BelowAtmosphere => "below-atmosphere",
            Self::NonFinite => "non-finite",
            Self::RecorderFull => "recorder-full",
            Self::Integrator => "integrator",
        }
    }

    /// Whether the run ended normally (a condition of the scenario), rather than because it
    /// could not go on.
    #[must_use]
    pub fn is_normal(self) -> bool {
        matches!(self, Self::Ground | Self::Condition(_))
    }
}

/// When and why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// The time of the stop, s (the simulation's time).
    pub time: f64,
    /// Why.
    pub reason: StopReason,
    /// What happened, in words.
    pub message: String,
}

/// A stop condition, compiled.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Probe {
    /// Height above the ellipsoid minus the elevation.
    Ground(f64),
    /// Height above −5 km, for a vehicle that uses the air.
    Lowest,
    /// A base channel (index into [`CHANNELS`]) against a value.
    Base {
        channel: usize,
        value: f64,
        above: bool,
        index: usize,
    },
    /// A vehicle signal (index into its signals) against a value.
    Vehicle {
        signal: usize,
        value: f64,
        above: bool,
        index: usize,
    },
    /// A vehicle state (index into the state vector) against a value, SI.
    State {
        state: usize,
        value: f64,
        above: bool,
        index: usize,
    },
}

impl Probe {
    fn reason(self) -> StopReason {
        match self {
            Self::Ground(_) => StopReason::Ground,
            Self::Lowest => StopReason::BelowAtmosphere,
            Self::Base { index, .. } | Self::Vehicle { index, .. } | Self::State { index, .. } => {
                StopReason::Condition(index)
            }
        }
    }
}

/// A running simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Boxed: read rarely, and 2.4 KB that would sit between the fields a step reads (a batch
    /// of 1000 simulations keeps more of what it steps in cache without it).
    scenario: Box<Scenario>,
    model: Model,
    x: Vec<f64>,
    t: f64,
    steps: u64,
    stepper: Stepper,
    recorder: Recorder,
    /// Index of the next output time `k · output_step` to record.
    next_output: u64,
    /// The times of the RK4 steps (`k · step`) and of the outputs (`k · output_step`).
    step_grid: Grid,
    output_grid: Grid,
    /// Index of the next event of the scenario to apply.
    next_event: usize,
    /// The scenario's number of events.
    event_count: usize,
    /// A sample that could not be recorded for lack of memory, recorded first thing when
    /// the run goes on.
    pending_sample: bool,
    /// What `reset` returns to, kept behind a pointer: a step never reads it.
    start: Box<Start>,
    /// Stop conditions, then the conditions of the triggered events (from
    /// `first_event_probe` on, their `index` the event's), and their last values (below
    /// zero: holding).
    probes: Vec<Probe>,
    first_event_probe: usize,
    /// When each of the scenario's triggered events happened (`None`: not yet).
    triggered_at: Vec<Option<f64>>,
    /// Triggered events waiting for their time (a delay after the one they follow): time
    /// and index, in time order.
    pending_events: Vec<(f64, usize)>,
    probe_values: Vec<f64>,
    probe_scratch: Vec<f64>,
    stopped: Option<Stop>,
    /// Channels appended to the observation.
    observed: Vec<observe::Observed>,
    /// The scenario's fingerprints for snapshots, computed when first needed.
    fingerprint: std::sync::OnceLock<[u64; snapshot::FINGERPRINTED.len()]>,
}

impl Simulation {
    /// Start a simulation of `scenario` at t = 0: trim it if it asks to be trimmed, apply the
    /// events at t = 0, and record the initial state.
    ///
    /// # Errors
    /// [`Error::Simulation`] if the trim fails (the message gives its residuals), the
    /// initial state is not finite, or a stop condition holds at the start (the run could
    /// not take a step).
    pub fn new(scenario: Scenario) -> Result<Self> {
        let model = Model::new(scenario.planet.clone(), scenario.vehicle.clone());
        let n = model.dim();
        let stepper = match scenario.integrator {
            IntegratorSpec::Rk4 { step } => Stepper::Rk4 {
                rk: Rk4::new(n),
                h: step,
                every: (scenario.output_step / step).round() as u64,
                out: vec![0.0; n],
            },
            IntegratorSpec::DormandPrince(tol) => Stepper::Dopri {
                dp: Box::new(DormandPrince::new(n, tol)),
                t_int: 0.0,
                x_int: vec![0.0; n],
                scratch: vec![0.0; n],
            },
        };
        let recorder = Recorder::with(&model.vehicle, &scenario.record);
        let (probes, first_event_probe) = compile_probes(&scenario, &model);
        let mut sim = Self {
            model,
            x: vec![0.0; n],
            t: 0.0,
            steps: 0,
            stepper,
            recorder,
            next_output: 0,
            step_grid: Grid::new(match scenario.integrator {
                IntegratorSpec::Rk4 { step } => step,
                IntegratorSpec::DormandPrince(_) => scenario.output_step,
            }),
            output_grid: Grid::new(scenario.output_step),
            next_event: 0,
            event_count: scenario.events.len(),
            pending_sample: false,
            start: Box::new(Start {
                initial: scenario.initial,
                initial_x: Vec::new(),
                initial_inputs: Vec::new(),
                before_events: None,
                trim: None,
            }),
            probe_values: vec![0.0; probes.len()],
            probe_scratch: vec![0.0; probes.len()],
            probes,
            first_event_probe,
            triggered_at: vec![None; scenario.triggered.len()],
            pending_events: Vec::new(),
            stopped: None,
            observed: Vec::new(),
            fingerprint: std::sync::OnceLock::new(),
            scenario: Box::new(scenario),
        };
        let initial = sim.scenario.initial;
        sim.start_from(initial)?;
        Ok(sim)
    }

    /// Whether an event at `at` s is due at the start: at t = 0, or with RK4 at step 0 (an RK4
    /// event is applied at the step its time rounds to, as the steps after the start judge it,
    /// and validation keeps that within rounding of its time).
    fn due_at_start(&self, at: f64) -> bool {
        match &self.stepper {
            Stepper::Rk4 { h, .. } => rk4_event_step(at, *h) == 0,
            Stepper::Dopri { .. } => at == 0.0,
        }
    }

    /// Time, step count, integrator, recording and stop back to a run that has not started
    /// (the state is the caller's).
    fn rewind(&mut self) {
        self.t = 0.0;
        self.steps = 0;
        self.restart_integrator();
        if let Stepper::Dopri { dp, .. } = &mut self.stepper {
            dp.accepted = 0;
            dp.rejected = 0;
        }
        self.recorder.clear();
        self.next_output = 0;
        self.pending_sample = false;
        self.stopped = None;
        self.triggered_at.fill(None);
        self.pending_events.clear();
    }

    /// Set up t = 0 from initial conditions `ic`: trim, the events at t = 0, the initial
    /// state, the first sample and the stop conditions' first values.
    fn start_from(&mut self, ic: InitialConditions) -> Result<()> {
        let mut initial = ic;
        // The inputs the scenario starts with (a re-trim starts from them, not from the
        // previous run's).
        if !self.start.initial_inputs.is_empty() {
            for (i, &v) in self.scenario_inputs().iter().enumerate() {
                let _ = self.model.vehicle.set_input_value(i, v);
            }
        }
        self.start.trim = match &self.scenario.trim {
            Some(spec) => Some(crate::trim::trim(&mut self.model, &mut initial, spec)?),
            None => None,
        };
        let inputs_before = self.model.vehicle.input_values().to_vec();
        self.next_event = 0;
        while self.next_event < self.scenario.events.len()
            && self.due_at_start(self.scenario.events[self.next_event].at)
        {
            apply_event(&mut self.model.vehicle, &self.scenario.events[self.next_event])
                .map_err(Error::Simulation)?;
            self.next_event += 1;
        }
        let mut x = self.model.initial_state(&initial);
        // With `event_samples: "before"` the first sample shows the state before the events
        // at t = 0 (the run goes on from the state after them either way).
        self.start.before_events = (self.next_event > 0
            && self.scenario.event_samples == EventSamples::Before)
            .then(|| (x.clone(), inputs_before));
        for e in &self.scenario.events[..self.next_event] {
            apply_state_event(&mut x[N_RIGID..], e);
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::Simulation(
                "the initial state is not finite: check initial (position, velocity, attitude, body_rate) and the planet"
                    .into(),
            ));
        }
        if let Some(why) = self.rk4_step_too_large(None, &x) {
            return Err(Error::Simulation(format!("{why} at the start; nothing is run")));
        }
        self.probe_start(&x)?;
        self.start.initial = initial;
        self.x.copy_from_slice(&x);
        self.start.initial_x = x;
        self.start.initial_inputs = self.model.vehicle.input_values().to_vec();
        self.rewind();
        self.record_start()?;
        self.probe_values.copy_from_slice(&self.probe_scratch);
        Ok(())
    }

    /// The inputs as the scenario sets them, before trim and events.
    fn scenario_inputs(&self) -> Vec<f64> {
        let mut v = self.scenario.vehicle.clone();
        v.refresh();
        v.input_values().to_vec()
    }

    /// Parse a scenario and start it; `files` provides the DAVE-ML models it names.
    ///
    /// # Errors
    /// Scenario errors name the field that is wrong.
    pub fn from_json(text: &str, files: &dyn Files) -> Result<Self> {
        Self::new(Scenario::from_json(text, files)?)
    }

    /// Start one of the built-in NESC check-cases by NASA's id (`"01"` ... ); `files`
    /// provides NASA's DAVE-ML models it names (`nesc:All_models/...`).
    ///
    /// # Errors
    /// [`Error::UnknownCase`] for an id without a definition; a model file that cannot be read.
    pub fn from_case(id: &str, files: &dyn Files) -> Result<Self> {
        Self::new(crate::cases::scenario(id, files)?)
    }

    /// The scenario being simulated.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The model (planet and vehicle).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// What the trim found, if the scenario asked for one.
    #[must_use]
    pub fn trim(&self) -> Option<&TrimReport> {
        self.start.trim.as_ref()
    }

    /// The scenario's triggered events (`events` with `when` or `after`), by name, with the
    /// time each happened in this run (`None`: not yet), located to 1e-10 s.
    #[must_use]
    pub fn triggered_events(&self) -> Vec<(&str, Option<f64>)> {
        self.scenario
            .triggered
            .iter()
            .zip(&self.triggered_at)
            .map(|(e, &t)| (e.name.as_str(), t))
            .collect()
    }

    /// The state the run starts from at t = 0 (after the trim and the events at t = 0; see
    /// [`crate::dynamics`] for its layout).
    #[must_use]
    pub fn start_state(&self) -> &[f64] {
        &self.start.initial_x
    }

    /// The vehicle's inputs at the start (after the trim and the events at t = 0), in their
    /// units, in the order of [`Simulation::inputs`].
    #[must_use]
    pub fn start_inputs(&self) -> &[f64] {
        &self.start.initial_inputs
    }

    /// The initial conditions the run starts from (after the trim).
    #[must_use]
    pub fn initial_conditions(&self) -> &InitialConditions {
        &self.start.initial
    }

    /// Move the buffers a step touches (state, stepper scratch, stop-condition values) to
    /// fresh allocations, returning the old ones to be dropped later. A [`Batch`] does this
    /// for all its simulations in one pass after building them, so that what its steps touch
    /// lies in a few contiguous pages instead of one page per simulation.
    pub(crate) fn rehome_hot(&mut self) -> Rehomed {
        let new_probes = self.probes.clone();
        let probes = std::mem::replace(&mut self.probes, new_probes);
        let mut old = Vec::new();
        let fresh = |v: &mut Vec<f64>, old: &mut Vec<Vec<f64>>| {
            let new = v.clone();
            old.push(std::mem::replace(v, new));
        };
        fresh(&mut self.x, &mut old);
        fresh(&mut self.probe_values, &mut old);
        fresh(&mut self.probe_scratch, &mut old);
        match &mut self.stepper {
            Stepper::Rk4 { rk, out, .. } => {
                rk.rehome(&mut old);
                fresh(out, &mut old);
            }
            Stepper::Dopri { x_int, scratch, .. } => {
                fresh(x_int, &mut old);
                fresh(scratch, &mut old);
            }
        }
        Rehomed(old, probes)
    }

    /// Current time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The interval one [`Simulation::step`] advances, s: the RK4 step, or the output step
    /// with Dormand–Prince.
    #[must_use]
    pub fn step_size(&self) -> f64 {
        match &self.stepper {
            Stepper::Rk4 { h, .. } => *h,
            Stepper::Dopri { .. } => self.scenario.output_step,
        }
    }

    /// The raw state vector (see [`crate::dynamics`] for its layout).
    #[must_use]
    pub fn state_vector(&self) -> &[f64] {
        &self.x
    }

    /// The rigid-body state.
    #[must_use]
    pub fn rigid_body(&self) -> RigidBody {
        RigidBody::from_slice(&self.x[..N_RIGID])
    }

    /// Everything derived from the current state (the vehicle is evaluated there).
    #[must_use]
    pub fn outputs(&mut self) -> Outputs {
        self.model.outputs(self.t, &self.x)
    }

    /// The recorded time histories.
    #[must_use]
    pub fn recorder(&self) -> &Recorder {
        &self.recorder
    }

    /// The index of the first output time at or after `t`.
    fn first_output_from(&self, t: f64) -> u64 {
        let k = (t / self.scenario.output_step).floor() as u64;
        k + u64::from(self.output_grid.at(k) < t)
    }

    /// The index of the first output time after `t`.
    fn first_output_after(&self, t: f64) -> u64 {
        let k = self.first_output_from(t);
        k + u64::from(self.output_grid.at(k) == t)
    }

    /// Record `spec` from now on: the history so far is dropped, and the current state is
    /// the first sample of the new one. A run the full recorder stopped
    /// ([`StopReason::RecorderFull`]) goes on: what stopped it is gone.
    ///
    /// # Errors
    /// A channel that is not recorded by this vehicle; out of memory for the first sample.
    pub fn set_recording(&mut self, spec: &RecordSpec) -> Result<()> {
        if let RecordSpec::Channels(list) = spec {
            let all = Recorder::new(&self.model.vehicle);
            if let Some(bad) = list.iter().find(|c| all.channel(c).is_none()) {
                return Err(self.not_a_channel("recording", bad));
            }
        }
        self.recorder = Recorder::with(&self.model.vehicle, spec);
        self.scenario.record = spec.clone();
        if self
            .stopped
            .as_ref()
            .is_some_and(|s| s.reason == StopReason::RecorderFull)
        {
            self.stopped = None;
        }
        // The current state is recorded now, as the new history's first sample: the next
        // output is the first after it (at an output time, not that time again: Dormand–
        // Prince recorded it twice).
        self.next_output = self.first_output_after(self.t);
        let o = self.model.outputs_with(self.t, &self.x, self.recorder.needs());
        self.recorder
            .push(&o, &self.model.vehicle)
            .map_err(|_| out_of_memory(self.t))
    }

    /// Integration steps taken since the start (or the last reset): RK4 steps, or the
    /// adaptive integrator's accepted steps.
    #[must_use]
    pub fn steps_taken(&self) -> u64 {
        match &self.stepper {
            Stepper::Rk4 { .. } => self.steps,
            Stepper::Dopri { dp, .. } => dp.accepted,
        }
    }

    /// When and why the run stopped, if it has.
    #[must_use]
    pub fn stop(&self) -> Option<&Stop> {
        self.stopped.as_ref()
    }

    /// The vehicle's named inputs (name, unit, default).
    #[must_use]
    pub fn inputs(&self) -> &[crate::vehicle::InputDef] {
        self.model.vehicle.inputs()
    }

    /// The current value of the input called `name`, in its unit.
    #[must_use]
    pub fn input(&self, name: &str) -> Option<f64> {
        let v = &self.model.vehicle;
        v.input_index(name).map(|i| v.input_values()[i])
    }

    /// Set a vehicle input (in its unit) for the steps that follow. Changing an input is a
    /// discontinuity: an adaptive integrator restarts from the current state.
    ///
    /// # Errors
    /// [`Error::Simulation`] for an unknown name (the message lists the inputs), a value
    /// that is not finite, or one outside the range the model declares for the input (its
    /// `minValue`/`maxValue`, [`crate::vehicle::Vehicle::input_range`]); nothing changes then.
    pub fn set_input(&mut self, name: &str, value: f64) -> Result<()> {
        let index = self
            .model
            .vehicle
            .input_index(name)
            .ok_or_else(|| Error::Simulation(self.model.vehicle.set_input(name, value).unwrap_err()))?;
        self.set_input_value(index, value)
    }

    /// [`Simulation::set_input`] by the input's index in [`Simulation::inputs`].
    ///
    /// # Errors
    /// As [`Simulation::set_input`].
    pub fn set_input_value(&mut self, index: usize, value: f64) -> Result<()> {
        let before = self.model.vehicle.input_values().get(index).copied();
        // Outside the range the model declares, it would be flown as the limit.
        self.model
            .vehicle
            .check_input(index, value)
            .map_err(Error::Simulation)?;
        self.model
            .vehicle
            .set_input_value(index, value)
            .map_err(Error::Simulation)?;
        if before.map(f64::to_bits) != Some(value.to_bits()) {
            self.restart_integrator();
        }
        Ok(())
    }

    /// The external loads and wind currently applied.
    #[must_use]
    pub fn disturbance(&self) -> Disturbance {
        self.model.disturbance()
    }

    /// Apply an external force and moment (body axes, about the centre of mass) and
    /// optionally a wind (NED) in place of the scenario's, for the steps that follow (a
    /// discontinuity, like an input change). [`Simulation::reset`] clears them.
    ///
    /// # Errors
    /// A component that is not finite; nothing changes then.
    pub fn set_disturbance(&mut self, d: Disturbance) -> Result<()> {
        let finite = |v: DVec3| v.is_finite();
        if !finite(d.force) || !finite(d.moment) || d.wind.is_some_and(|w| !finite(w)) {
            return Err(Error::Simulation(format!(
                "external loads and wind must be finite, got force {:?} N, moment {:?} N·m, wind {:?} m/s",
                d.force.to_array(),
                d.moment.to_array(),
                d.wind.map(|w| w.to_array())
            )));
        }
        if d != self.model.disturbance() {
            self.model.set_disturbance(d);
            self.restart_integrator();
        }
        Ok(())
    }

    /// Make an adaptive integrator start again from the public state (after anything that
    /// changes the derivative discontinuously).
    /// Record the first sample of a run at its start (the state and inputs after the events
    /// at t = 0 are in place): the state and inputs before those events when the scenario's
    /// samples at an event's time show the state before it.
    fn record_start(&mut self) -> Result<()> {
        let Some((x0, u0)) = self.start.before_events.take() else {
            return self.record_current();
        };
        let (x1, u1) = (self.x.clone(), self.model.vehicle.input_values().to_vec());
        self.x.copy_from_slice(&x0);
        for (i, &v) in u0.iter().enumerate() {
            let _ = self.model.vehicle.set_input_value(i, v);
        }
        let r = self.record_current();
        self.x.copy_from_slice(&x1);
        for (i, &v) in u1.iter().enumerate() {
            let _ = self.model.vehicle.set_input_value(i, v);
        }
        self.start.before_events = Some((x0, u0));
        r
    }

    fn restart_integrator(&mut self) {
        if let Stepper::Dopri { dp, t_int, x_int, .. } = &mut self.stepper {
            dp.reset();
            *t_int = self.t;
            x_int.copy_from_slice(&self.x);
        }
    }

    /// Go back to t = 0 with the (trimmed) initial state, the initial inputs, no external
    /// loads and an empty history: the start of the scenario, or of the last successful
    /// [`Simulation::reset_to`].
    pub fn reset(&mut self) {
        self.x.copy_from_slice(&self.start.initial_x);
        for (i, &v) in self.start.initial_inputs.iter().enumerate() {
            let _ = self.model.vehicle.set_input_value(i, v);
        }
        self.model.set_disturbance(Disturbance::default());
        self.next_event = self
            .scenario
            .events
            .iter()
            .take_while(|e| self.due_at_start(e.at))
            .count();
        self.rewind();
        // The recorder held this sample before, so its memory is there.
        let _ = self.record_start();
        // The start the simulation was built or reset to: no stop condition holds there.
        let x = std::mem::take(&mut self.x);
        let _ = self.probe_start(&x);
        self.x = x;
        self.probe_values.copy_from_slice(&self.probe_scratch);
    }

    /// Start again at t = 0 from other initial conditions (the trim, if the scenario has
    /// one, is done again from them); the scenario's inputs, no external loads, an empty
    /// history.
    ///
    /// # Errors
    /// The trim fails, the state is not finite, or a stop condition holds at the new start;
    /// the simulation is then unchanged (its time, state, inputs, external loads, history and
    /// start are those it had before).
    pub fn reset_to(&mut self, ic: InitialConditions) -> Result<()> {
        // What start_from changes before it can fail (the trim and the events at t = 0 set
        // inputs; the time, state, history and integrator change only once it has succeeded).
        let keep = (
            self.start.initial,
            self.start.initial_x.clone(),
            self.start.initial_inputs.clone(),
            self.start.before_events.clone(),
            self.start.trim.clone(),
            self.model.vehicle.input_values().to_vec(),
            self.model.disturbance(),
            self.next_event,
        );
        self.model.set_disturbance(Disturbance::default());
        match self.start_from(ic) {
            Ok(()) => Ok(()),
            Err(e) => {
                let inputs;
                let disturbance;
                (
                    self.start.initial,
                    self.start.initial_x,
                    self.start.initial_inputs,
                    self.start.before_events,
                    self.start.trim,
                    inputs,
                    disturbance,
                    self.next_event,
                ) = keep;
                for (i, &v) in inputs.iter().enumerate() {
                    let _ = self.model.vehicle.set_input_value(i, v);
                }
                // The same inputs and loads as before, bit for bit: an adaptive integrator's
                // carried derivative is still the derivative of its state.
                self.model.set_disturbance(disturbance);
                Err(e)
            }
        }
    }

    /// The refusal to go on after a stop.
    fn refuse_when_stopped(&self) -> Result<()> {
        match &self.stopped {
            None => Ok(()),
            Some(s) => Err(Error::Simulation(format!(
                "the run stopped at t = {} s ({}); reset() to start again",
                s.time, s.message
            ))),
        }
    }

    /// Advance by one step ([`Simulation::step_size`]): one RK4 step, or with
    /// Dormand–Prince to the next multiple of the output step (kept exact: the k-th boundary
    /// is `k · output_step`, not a running sum).
    ///
    /// # Errors
    /// The run has stopped; or it stops now because it cannot go on (a state that is not
    /// finite, below the atmosphere, a full recorder; see the module documentation), keeping
    /// what it computed; or memory for the sample runs out (the sample is recorded when the
    /// run goes on).
    pub fn step(&mut self) -> Result<()> {
        self.refuse_when_stopped()?;
        self.record_pending()?;
        self.step_once()
    }

    fn step_once(&mut self) -> Result<()> {
        match &self.stepper {
            Stepper::Rk4 { .. } => self.step_rk4(),
            Stepper::Dopri { .. } => {
                // To the next output time, on the decimal grid.
                self.advance_dopri(self.output_grid.at(self.first_output_after(self.t)))
            }
        }
    }

    /// Advance by `n` steps, or until the run stops.
    ///
    /// # Errors
    /// `n` above [`MAX_STEPS`](crate::scenario::MAX_STEPS), with nothing changed; otherwise as
    /// [`Simulation::step`] (a stop by a condition ends the call early, without error).
    pub fn step_n(&mut self, n: u64) -> Result<()> {
        use crate::scenario::MAX_STEPS;
        if n as f64 > MAX_STEPS {
            return Err(Error::Simulation(format!(
                "step: {n} steps are more than the {MAX_STEPS:e} a call may take"
            )));
        }
        self.refuse_when_stopped()?;
        self.record_pending()?;
        for i in 0..n {
            if self.stopped.is_some() {
                return Ok(());
            }
            self.step_once().map_err(|e| match e {
                Error::Simulation(m) if n > 1 => Error::Simulation(format!("step {} of {n}: {m}", i + 1)),
                other => other,
            })?;
        }
        Ok(())
    }

    /// Advance to time `t_end` (s), or until the run stops. With RK4 the simulation stops on
    /// the first step time at or after `t_end` (within
    /// [`rk4_grid_tolerance`](crate::scenario::rk4_grid_tolerance)); with Dormand–Prince
    /// exactly at `t_end`. Asking for the time the simulation is at does nothing.
    ///
    /// # Errors
    /// [`Error::Simulation`] for a non-finite `t_end`, one before the current time (go
    /// back with [`Simulation::reset`]) or one more than
    /// [`MAX_STEPS`](crate::scenario::MAX_STEPS) steps away, with nothing changed; otherwise
    /// as [`Simulation::step`].
    pub fn run_until(&mut self, t_end: f64) -> Result<()> {
        self.advance_to(t_end, false)
    }

    /// [`Simulation::run_until`], for `run` when `to_duration` (its messages say so).
    fn advance_to(&mut self, t_end: f64, to_duration: bool) -> Result<()> {
        use crate::scenario::MAX_STEPS;
        if !t_end.is_finite() {
            return Err(Error::Simulation(format!(
                "run until: time {} is not finite",
                crate::units::show(t_end)
            )));
        }
        let steps = self.scenario.integrator.steps_over(t_end - self.t);
        if steps > MAX_STEPS {
            return Err(Error::Simulation(format!(
                "run until: {t_end} s is {steps:.3e} steps from {} s, more than the {MAX_STEPS:e} a call may take",
                self.t
            )));
        }
        let behind = match &self.stepper {
            Stepper::Rk4 { h, .. } => rk4_steps_to(t_end, *h) < self.steps as f64,
            Stepper::Dopri { .. } => t_end < self.t,
        };
        if behind {
            return Err(Error::Simulation(if to_duration {
                format!(
                    "run: the run is at {} s, past its duration {t_end} s (step() goes on, reset() starts over)",
                    self.t
                )
            } else {
                format!(
                    "run until: {t_end} s is before the current time {} s (use reset() to start over)",
                    self.t
                )
            }));
        }
        self.refuse_when_stopped()?;
        self.record_pending()?;
        if self.recorder.is_on() {
            let last = (t_end / self.scenario.output_step).floor();
            let room = MAX_SAMPLES.saturating_sub(self.recorder.len()) as f64;
            self.recorder
                .reserve((last + 1.0 - self.next_output as f64).clamp(0.0, room) as usize);
        }
        match &self.stepper {
            Stepper::Rk4 { h, .. } => {
                let target_steps = rk4_steps_to(t_end, *h) as u64;
                while self.steps < target_steps && self.stopped.is_none() {
                    self.step_rk4()?;
                }
                Ok(())
            }
            Stepper::Dopri { .. } if t_end > self.t => self.advance_dopri(t_end),
            Stepper::Dopri { .. } => Ok(()),
        }
    }

    /// Run to the scenario's duration, or until the run stops.
    ///
    /// # Errors
    /// As [`Simulation::step`].
    pub fn run(&mut self) -> Result<()> {
        self.advance_to(self.scenario.duration, true)
    }

    fn record_current(&mut self) -> Result<()> {
        if !self.recorder.is_on() {
            self.next_output += 1;
            return Ok(());
        }
        let o = self.model.outputs_with(self.t, &self.x, self.recorder.needs());
        self.record(&o)
    }

    /// Record the current state as a stopping run's final sample, at its time whatever the
    /// output grid.
    fn record_final(&mut self) -> Result<()> {
        let due = self.output_due_now();
        if !self.recorder.is_on() {
            self.next_output += u64::from(due);
            return Ok(());
        }
        let o = self.model.outputs_with(self.t, &self.x, self.recorder.needs());
        let next = self.next_output;
        let r = self.record(&o);
        // The sample is the output due now, if one is (counted as the run counts its
        // outputs, so a snapshot of the stopped run restores), recorded or lost to a full
        // recorder; else one off the grid. A sample memory ran out for is pending, and
        // counted when it is recorded.
        let pending = r.is_err() && self.pending_sample;
        if !pending {
            self.next_output = next + u64::from(due);
        }
        r
    }

    /// Whether the output `next_output` counts is due at the current time: RK4 at an output
    /// step, Dormand–Prince at an output time.
    fn output_due_now(&self) -> bool {
        match &self.stepper {
            Stepper::Rk4 { every, .. } => {
                self.steps % every == 0
                    && self.t == self.step_grid.at(self.steps)
                    && self.next_output == self.steps / every
            }
            Stepper::Dopri { .. } => self.output_grid.at(self.next_output) == self.t,
        }
    }

    /// The sample memory ran out for, if any.
    fn record_pending(&mut self) -> Result<()> {
        if self.pending_sample {
            self.record_current()?;
            self.pending_sample = false;
        }
        Ok(())
    }

    /// Record one sample; a full recorder stops the run, missing memory leaves the sample
    /// pending.
    fn record(&mut self, o: &Outputs) -> Result<()> {
        if self.recorder.len() >= MAX_SAMPLES {
            let message = format!(
                "the recorder is full ({MAX_SAMPLES} samples per channel); raise output_step, or record less \
                 (setRecording / set_recording goes on with a new history)"
            );
            return Err(self.stop_now(StopReason::RecorderFull, message));
        }
        if self.recorder.push(o, &self.model.vehicle).is_err() {
            self.pending_sample = true;
            return Err(Error::Simulation(format!(
                "out of memory recording the sample at t = {} s; the run is kept to there, and the sample is recorded \
                 when it goes on (free other simulations, or record less)",
                o.time
            )));
        }
        self.next_output += 1;
        if self.stopped.is_none() {
            if let Some((channel, value)) = self.recorder.last_non_finite() {
                // Never a NaN written silently: the run stops on it, the sample kept (it is
                // what the models gave), naming the channel and the model variable behind it.
                let why = match self.model.vehicle.fault() {
                    Some(fault) => format!("the vehicle model is not finite at {fault}"),
                    None => "no model variable is at fault: it is computed from the state, the air and the \
                             vehicle's loads, one of which overflowed"
                        .into(),
                };
                let message = format!(
                    "the recorded channel {channel} is {value} at t = {} s ({why}); the run is kept to there, that sample included",
                    o.time
                );
                return Err(self.stop_now(StopReason::NonFinite, message));
            }
        }
        Ok(())
    }

    /// A stop's message as its error says it, with the public time.
    fn at_now(&self, message: &str) -> String {
        format!("{message} (at t = {} s)", self.t)
    }

    /// Stop the run at the public time for `reason`; the error to return for a stop that is
    /// not the run's normal end.
    fn stop_now(&mut self, reason: StopReason, message: String) -> Error {
        let text = self.at_now(&message);
        self.stopped = Some(Stop {
            time: self.t,
            reason,
            message,
        });
        Error::Simulation(text)
    }

    /// Whether the next event is due (`due` says whether an event's time has come).
    fn event_due(&self, due: impl Fn(f64) -> bool) -> bool {
        self.next_event < self.event_count
            && self
                .scenario
                .events
                .get(self.next_event)
                .is_some_and(|e| due(e.at))
    }

    /// Apply the events due at the current time (`due` says whether an event's time has
    /// come).
    fn apply_events(&mut self, due: impl Fn(f64) -> bool) -> Result<bool> {
        // Checked without reading the (boxed, rarely read) scenario on every step.
        if self.next_event >= self.event_count {
            return Ok(false);
        }
        let mut applied = false;
        while let Some(e) = self.scenario.events.get(self.next_event) {
            if !due(e.at) {
                break;
            }
            if let Err(failed) = apply_event(&mut self.model.vehicle, e) {
                // The run cannot go on as its scenario says: it stops at the state it has
                // reached, which is its final sample, with the event not applied.
                let t = self.t;
                return self
                    .stop_with_final_sample(
                        StopReason::NonFinite,
                        format!("{failed}; the run is kept to t = {t} s, before the event"),
                    )
                    .map(|()| true);
            }
            apply_state_event(&mut self.x[N_RIGID..], e);
            self.next_event += 1;
            applied = true;
        }
        // An event jumps a state or an input a condition may read: the conditions are judged
        // again here, and one the jump makes hold stops the run (or triggers its event) at
        // once, at the event's time (a crossing the trajectory did not make is not located
        // on it).
        if applied && self.settle_triggered()? {
            return Ok(true);
        }
        Ok(applied)
    }

    /// Stop the run because its state stopped being finite, naming the model fault behind it
    /// if the vehicle can name one.
    fn non_finite(&mut self, what: String) -> Error {
        let mut message = what;
        // Evaluate at the last good state to see whether a model variable is at fault there;
        // if none is, the fault is at a state the step passed through: an RK4 step is replayed
        // (the same arithmetic, so the same stages) watching each stage.
        let _ = self.model.outputs(self.t, &self.x);
        if let Some(fault) = self.model.vehicle.fault() {
            message.push_str(&format!("; the vehicle model is not finite at {fault}"));
        } else if let Some((t, fault)) = self.fault_in_rk4_step() {
            message.push_str(&format!(
                "; the vehicle model is not finite at {fault}, in the step's stage at t = {t} s"
            ));
        }
        self.stop_now(StopReason::NonFinite, message)
    }

    /// The first model fault ([`crate::vehicle::Vehicle::fault`]) met by the stages of the RK4
    /// step from the current state, with the stage's time; `None` for Dormand–Prince (whose
    /// failing attempts shrink towards the current state, where the caller has looked) or
    /// when no stage has one. Changes only the model's caches.
    fn fault_in_rk4_step(&mut self) -> Option<(f64, String)> {
        struct Watch<'a> {
            model: &'a mut Model,
            fault: Option<(f64, String)>,
            /// A stage's state was not finite: later stages are not looked at.
            stopped: bool,
        }
        impl crate::integrate::OdeSystem for Watch<'_> {
            fn dim(&self) -> usize {
                self.model.dim()
            }
            fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
                self.model.derivative(t, x, dx);
                // A stage whose state is already non-finite (an earlier stage's derivative
                // overflowed) makes every model variable downstream non-finite: it is no
                // evidence against any of them.
                if self.fault.is_none() && !self.stopped && x.iter().all(|v| v.is_finite()) {
                    self.fault = self.model.vehicle.fault().map(|f| (t, f));
                }
                self.stopped |= !x.iter().all(|v| v.is_finite());
            }
            fn project(&self, x: &mut [f64]) {
                self.model.project(x);
            }
        }
        let Stepper::Rk4 { h, .. } = &self.stepper else {
            return None;
        };
        let h = *h;
        let mut watch = Watch {
            model: &mut self.model,
            fault: None,
            stopped: false,
        };
        let mut out = vec![0.0; self.x.len()];
        Rk4::new(self.x.len()).step(&mut watch, self.t, h, &self.x, &mut out);
        watch.fault
    }

    /// The stop conditions' values at state `x` and time `t` into `probe_scratch`. Each
    /// value has the sign of the condition (negative: it holds); it is the exact value when
    /// `exact`, or near the threshold, and otherwise may be a cheaper one of the same sign
    /// (a lower bound of the height), which is all that detecting a crossing needs.
    fn probe(&mut self, t: f64, x: &[f64], exact: bool) {
        if self.probes.is_empty() {
            return;
        }
        let breathes = self.model.breathes();
        let needs_outputs = self
            .probes
            .iter()
            .any(|p| matches!(p, Probe::Base { .. } | Probe::Vehicle { .. }));
        let outputs = needs_outputs.then(|| self.model.outputs(t, x));
        let mut height = None;
        for k in 0..self.probes.len() {
            let mut above = |floor: f64| {
                if !exact {
                    let bound = self.model.altitude_lower_bound(x) - floor;
                    if bound > 0.0 {
                        return bound;
                    }
                }
                *height.get_or_insert_with(|| self.model.altitude(t, x)) - floor
            };
            self.probe_scratch[k] = match self.probes[k] {
                Probe::Ground(elevation) => above(elevation),
                Probe::Lowest if breathes => above(crate::atmosphere::LOWEST),
                Probe::Lowest => f64::INFINITY,
                Probe::Base {
                    channel,
                    value,
                    above,
                    ..
                } => {
                    let v = (CHANNELS[channel].get)(outputs.as_ref().expect("computed above"));
                    if above {
                        value - v
                    } else {
                        v - value
                    }
                }
                Probe::Vehicle {
                    signal, value, above, ..
                } => {
                    let v = self.model.vehicle.signal_value(signal);
                    if above {
                        value - v
                    } else {
                        v - value
                    }
                }
                Probe::State {
                    state, value, above, ..
                } => {
                    if above {
                        value - x[state]
                    } else {
                        x[state] - value
                    }
                }
            };
        }
    }

    /// The stop conditions' values at t = 0 and state `x`, into `probe_scratch`; a condition
    /// that holds there is an error naming it: the run would stop before its first step and
    /// could do nothing.
    fn probe_start(&mut self, x: &[f64]) -> Result<()> {
        self.probe(0.0, x, false);
        match self.probe_scratch.iter().position(|&g| g < 0.0) {
            None => Ok(()),
            Some(k) => match self.event_of_probe(k) {
                None => Err(Error::Simulation(format!(
                    "{} holds at the start, so the run could not take a step: change the initial conditions or the stop conditions",
                    self.describe(self.probes[k].reason())
                ))),
                Some(i) => Err(Error::Simulation(format!(
                    "the condition of event '{}' holds at the start, so it could never begin to hold: change the initial conditions or the event",
                    self.scenario.triggered[i].name
                ))),
            },
        }
    }

    /// Apply triggered event `i` now, and put the events that follow it on the waiting list.
    /// `Ok(true)` when the run stopped (the event could not be applied: it stops as a timed
    /// event that cannot be applied does).
    fn apply_triggered(&mut self, i: usize) -> Result<bool> {
        let t = self.t;
        let mut e = self.scenario.triggered[i].change.clone();
        e.at = t;
        if let Err(failed) = apply_event(&mut self.model.vehicle, &e) {
            let name = &self.scenario.triggered[i].name;
            return self
                .stop_with_final_sample(
                    StopReason::NonFinite,
                    format!("{failed} ('{name}'); the run is kept to t = {t} s, before the event"),
                )
                .map(|()| true);
        }
        apply_state_event(&mut self.x[N_RIGID..], &e);
        self.triggered_at[i] = Some(t);
        for (j, te) in self.scenario.triggered.iter().enumerate() {
            if let crate::scenario::Trigger::After { event, delay } = te.trigger {
                if event == i {
                    self.pending_events.push((t + delay, j));
                }
            }
        }
        self.pending_events
            .sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        Ok(false)
    }

    /// Apply the waiting events whose time has come by now.
    fn apply_pending(&mut self) -> Result<bool> {
        while let Some(&(at, i)) = self.pending_events.first() {
            if at > self.t {
                break;
            }
            self.pending_events.remove(0);
            if self.apply_triggered(i)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// After triggered events changed the inputs or states at the current time, the
    /// conditions judged again there: a stop condition the change makes hold stops the run
    /// at once, an event's makes it happen at once. `Ok(true)` when the run stopped.
    fn settle_triggered(&mut self) -> Result<bool> {
        if self.probes.is_empty() {
            return Ok(false);
        }
        loop {
            let (t, x) = (self.t, std::mem::take(&mut self.x));
            self.probe(t, &x, false);
            self.x = x;
            let Some(&k) = self.fired().first() else {
                self.probe_values.copy_from_slice(&self.probe_scratch);
                return Ok(false);
            };
            match self.event_of_probe(k) {
                None => {
                    let x = self.x.clone();
                    self.stop_at(t, k, x)?;
                    return Ok(true);
                }
                Some(i) => {
                    if self.apply_triggered(i)? {
                        return Ok(true);
                    }
                }
            }
        }
    }

    /// The time of the next waiting event, if it falls before `t`.
    fn pending_before(&self, t: f64) -> Option<f64> {
        self.pending_events.first().map(|p| p.0).filter(|&at| at < t)
    }

    /// The stop conditions that fire between the last values and `probe_scratch` (a value
    /// going from not holding to holding).
    fn fired(&self) -> Vec<usize> {
        (0..self.probes.len())
            .filter(|&k| self.probe_values[k] >= 0.0 && self.probe_scratch[k] < 0.0)
            .filter(|&k| {
                self.event_of_probe(k)
                    .is_none_or(|i| self.triggered_at[i].is_none())
            })
            .collect()
    }

    /// The triggered event whose condition probe `k` is, if it is one (not a stop).
    fn event_of_probe(&self, k: usize) -> Option<usize> {
        (k >= self.first_event_probe).then(|| match self.probes[k] {
            Probe::Base { index, .. } | Probe::Vehicle { index, .. } | Probe::State { index, .. } => index,
            Probe::Ground(_) | Probe::Lowest => unreachable!("a ground or atmosphere probe is a stop"),
        })
    }

    /// What a stop is, in words.
    fn describe(&self, reason: StopReason) -> String {
        match reason {
            StopReason::Ground => {
                let e = self.scenario.stop.ground.unwrap_or(0.0);
                if e == 0.0 {
                    "ground contact (height above the ellipsoid 0)".into()
                } else {
                    format!("ground contact (terrain elevation {e} m)")
                }
            }
            StopReason::Condition(i) => {
                let c = &self.scenario.stop.when[i];
                format!(
                    "stop condition {i}: {} {} {}",
                    c.channel,
                    if c.above { "above" } else { "below" },
                    c.value
                )
            }
            StopReason::BelowAtmosphere => {
                "below −5 km, where the U.S. Standard Atmosphere 1976 ends (there is no air to fly in below)"
                    .into()
            }
            StopReason::NonFinite => "the state is no longer finite".into(),
            StopReason::RecorderFull => "the recorder is full".into(),
            StopReason::Integrator => "the integrator cannot go on".into(),
        }
    }

    /// Locate the earliest of the conditions `fired` inside the step that took the state from
    /// `(t0, x0)` (whose values are `probe_values`) to a time `t1`: the conditions' values
    /// along the step come from `state_at(t)`. Returns the time, the condition and the state
    /// there (holding, within 1e-10 s of the crossing).
    fn locate(
        &mut self,
        fired: &[usize],
        t0: f64,
        t1: f64,
        state_at: &mut dyn FnMut(&mut Model, f64, &mut [f64]),
    ) -> (f64, usize, Vec<f64>) {
        let mut best: Option<(f64, usize)> = None;
        let mut x = vec![0.0; self.x.len()];
        for &k in fired {
            // Illinois (regula falsi with halving) on [t0, t1]: g(t0) ≥ 0 > g(t1), with
            // exact values (the step's screening may have kept a bound at t0).
            // A state that is not finite (a partial step through a singularity, from an absurd
            // state) says nothing of the condition: NaN, which never counts as fired, so the
            // located end `b` always has a finite state.
            let mut value_at = |this: &mut Self, t: f64, x: &mut [f64]| {
                state_at(&mut this.model, t, x);
                this.probe(t, x, true);
                if x.iter().all(|v| v.is_finite()) {
                    this.probe_scratch[k]
                } else {
                    f64::NAN
                }
            };
            let (mut a, mut b) = (t0, best.map_or(t1, |(t, _)| t));
            let mut ga = value_at(self, a, &mut x).max(0.0);
            let mut gb = value_at(self, b, &mut x);
            if gb >= 0.0 {
                continue; // holds only after an earlier condition's stop
            }
            let mut side = 0i8;
            // To 1e-10 s, or to the time's own resolution for very long runs.
            let resolution = 1e-10_f64.max(8.0 * f64::EPSILON * b.abs());
            for _ in 0..200 {
                if b - a <= resolution {
                    break;
                }
                let mut t = if ga.is_finite() && gb.is_finite() && ga != gb {
                    (a * gb - b * ga) / (gb - ga)
                } else {
                    0.5 * (a + b)
                };
                if !(t > a && t < b) {
                    t = 0.5 * (a + b);
                }
                let g = value_at(self, t, &mut x);
                if g < 0.0 {
                    b = t;
                    gb = g;
                    if side == -1 {
                        ga *= 0.5;
                    }
                    side = -1;
                } else {
                    a = t;
                    ga = g;
                    if side == 1 {
                        gb *= 0.5;
                    }
                    side = 1;
                }
            }
            if best.is_none_or(|(t, _)| b < t) {
                best = Some((b, k));
            }
        }
        let (t, k) = best.unwrap_or((t1, fired[0]));
        state_at(&mut self.model, t, &mut x);
        (t, k, x)
    }

    /// End the run at a located crossing: the state there, its sample, the stop.
    fn stop_at(&mut self, t: f64, k: usize, x: Vec<f64>) -> Result<()> {
        if !x.iter().all(|v| v.is_finite()) {
            // `locate` never gives one (see there); kept as the last line of defence.
            let t0 = self.t;
            return Err(self.non_finite(format!(
                "the state became non-finite where a stop condition fired (t = {t} s); the run \
                 is kept to t = {t0} s"
            )));
        }
        self.x.copy_from_slice(&x);
        self.t = t;
        let reason = self.probes[k].reason();
        let message = self.describe(reason);
        self.stop_with_final_sample(reason, message)
    }

    /// Stop the run at its current state for `reason`, recording that state as its final
    /// sample. The stop is `reason`'s even when the sample cannot be recorded: a full
    /// recorder then only costs the sample (the error says so; its stop is not the full
    /// recorder's, which `set_recording` would lift), and memory that ran out leaves it
    /// pending (that error then). `Ok` for a normal stop with its sample recorded.
    fn stop_with_final_sample(&mut self, reason: StopReason, message: String) -> Result<()> {
        let recorded = self.record_final();
        // The final sample may have filled the recorder (or be the one that is not finite:
        // that is said by `recorded`, and the stop is this one).
        let full = self
            .stopped
            .take()
            .is_some_and(|s| s.reason == StopReason::RecorderFull);
        let text = self.at_now(&message);
        let e = self.stop_now(reason, message);
        if full {
            return Err(Error::Simulation(format!(
                "{text}; its final sample is not recorded: the recorder is full ({MAX_SAMPLES} samples per channel)"
            )));
        }
        recorded?;
        if reason.is_normal() {
            Ok(())
        } else {
            Err(e)
        }
    }

    /// Why RK4's fixed step is too large for the dynamics at state `x`, if it is: the
    /// fastest rate λ the state implies, against RK4's stability limit |h λ| < 2.78 (the
    /// region of absolute stability reaches −2.785 on the real axis and ±2.83 on the
    /// imaginary one). The rates are exact eigenvalues of the linearised motion: the attitude
    /// kinematics q̇ = ½ q ⊗ ω turn at ±i|ω|/2, and point-mass gravitation's gradient gives
    /// the position and velocity a real pair ±√(2μ/r³) (and ±i√(μ/r³)), r taken at the
    /// point of the step's chord (from `from`, the state it started at, to `x`) nearest the
    /// centre, since a step may jump past it. A step beyond the limit does not approximate
    /// the motion at all: a body rate of 2⁶⁴ rad/s ran with its attitude frozen, and a ball
    /// falling through the planet's centre with a 100 s step was flung to 1.5e12 ft. `None`
    /// with Dormand–Prince (its step control sees this itself).
    fn rk4_step_too_large(&self, from: Option<&[f64]>, x: &[f64]) -> Option<String> {
        const LIMIT: f64 = 2.78;
        let Stepper::Rk4 { h, .. } = &self.stepper else {
            return None;
        };
        let h = *h;
        let rb = RigidBody::from_slice(x);
        let rotation = 0.5 * length(rb.w_b_i);
        let gm = match self.model.planet.gravity {
            crate::gravity::Gravity::PointMass { gm } | crate::gravity::Gravity::J2 { gm, .. } => gm,
        };
        let p1 = rb.p_eci;
        let r = match from {
            Some(x0) => {
                let p0 = DVec3::new(x0[0], x0[1], x0[2]);
                let d = p1 - p0;
                let s = if d.length_squared() > 0.0 {
                    (-p0.dot(d) / d.length_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                length(p0 + d * s)
            }
            None => length(p1),
        };
        let gravity = crate::math::f::sqrt(2.0 * gm / (r * r * r));
        let rate = rotation.max(gravity);
        // (Written so that a NaN rate is not judged here: the state's finiteness is.)
        if h * rate < LIMIT || rate.is_nan() {
            return None;
        }
        let what = if rotation >= gravity {
            format!(
                "the body rate of {} rad/s turns the attitude at |ω|/2 = {} rad/s",
                crate::units::show(2.0 * rotation),
                crate::units::show(rotation)
            )
        } else {
            format!(
                "the gravitation {} km from the planet's centre changes at √(2μ/r³) = {} 1/s",
                crate::units::show(r / 1000.0),
                crate::units::show(gravity)
            )
        };
        Some(format!(
            "the RK4 step of {} s is too large for the dynamics: {what}, and h·λ = {} is beyond 2.78, \
             where RK4 stops being stable; take a step below {} s, or the adaptive dopri5",
            crate::units::show(h),
            crate::units::show(h * rate),
            crate::units::show(LIMIT / rate)
        ))
    }

    /// One piece of the RK4 step that ends at the grid time `t1`: from the current time to
    /// `t1`, or to a waiting event's time before it (which is then applied). A condition that
    /// fires inside the piece is located: a stop ends the run there, an event is applied
    /// there. `Ok(true)` when the step goes on from a time before `t1` (or the run stopped);
    /// `Ok(false)` when the state is at `t1` (not yet counted as a step).
    fn rk4_piece(&mut self, h: f64, t1: f64) -> Result<bool> {
        let t0 = self.t;
        let waiting = self.pending_before(t1);
        let end = waiting.unwrap_or(t1);
        // A whole step is exactly `h` (the grid's times are `k h`, their differences not).
        let whole = waiting.is_none() && t0 == self.step_grid.at(self.steps);
        let Stepper::Rk4 { rk, out, .. } = &mut self.stepper else {
            unreachable!("rk4_piece on a Dormand–Prince simulation");
        };
        rk.step(
            &mut self.model,
            t0,
            if whole { h } else { end - t0 },
            &self.x,
            out,
        );
        if !out.iter().all(|v| v.is_finite()) {
            return Err(self.non_finite(format!(
                "the state became non-finite in the RK4 step from t = {t0} s; the run is kept to there"
            )));
        }
        let Stepper::Rk4 { out, .. } = &self.stepper else {
            unreachable!("checked above");
        };
        if let Some(why) = self.rk4_step_too_large(Some(&self.x), out) {
            return Err(self.stop_now(
                StopReason::Integrator,
                format!("{why} (in the step from t = {t0} s; the run is kept to there)"),
            ));
        }
        if !self.probes.is_empty() {
            // The new state leaves the stepper for a moment (no copy).
            let Stepper::Rk4 { out, .. } = &mut self.stepper else {
                unreachable!("checked above");
            };
            let x1 = std::mem::take(out);
            self.probe(end, &x1, false);
            let Stepper::Rk4 { out, .. } = &mut self.stepper else {
                unreachable!("checked above");
            };
            *out = x1;
            let fired = self.fired();
            if !fired.is_empty() {
                let x0 = self.x.clone();
                let mut rk = Rk4::new(x0.len());
                let mut partial = |m: &mut Model, t: f64, x: &mut [f64]| {
                    if t == t0 {
                        x.copy_from_slice(&x0);
                    } else {
                        rk.step(m, t0, t - t0, &x0, x);
                    }
                };
                let (t, k, x) = self.locate(&fired, t0, end, &mut partial);
                let Some(i) = self.event_of_probe(k) else {
                    self.stop_at(t, k, x)?;
                    return Ok(true);
                };
                // The event happens at its crossing; the step goes on from there.
                self.x.copy_from_slice(&x);
                self.t = t;
                if !self.apply_triggered(i)? {
                    self.settle_triggered()?;
                }
                return Ok(true);
            }
            self.probe_values.copy_from_slice(&self.probe_scratch);
        }
        let Stepper::Rk4 { out, .. } = &mut self.stepper else {
            unreachable!("checked above");
        };
        std::mem::swap(&mut self.x, out);
        self.t = end;
        if waiting.is_some() {
            if !self.apply_pending()? {
                self.settle_triggered()?;
            }
            return Ok(true);
        }
        Ok(false)
    }

    fn step_rk4(&mut self) -> Result<()> {
        let Stepper::Rk4 { h, .. } = &self.stepper else {
            unreachable!("step_rk4 on a Dormand–Prince simulation");
        };
        let h = *h;
        let t1 = self.step_grid.at(self.steps + 1);
        // The step to the grid's next time, in pieces where triggered events fall inside it:
        // to a waiting event's time, or to a condition's crossing located inside the piece.
        // Without them it is one step of exactly `h`.
        while self.rk4_piece(h, t1)? {
            if self.stopped.is_some() {
                return Ok(());
            }
        }
        if self.stopped.is_some() {
            return Ok(());
        }
        self.steps += 1;
        self.t = t1;
        let Stepper::Rk4 { every, .. } = &self.stepper else {
            unreachable!("checked above");
        };
        let every = *every;
        let steps = self.steps;
        let due = |at| rk4_event_step(at, h) <= steps;
        let sample = self.steps % every == 0;
        // A triggered event waiting for exactly this time (the others fell inside the step).
        let waiting = self.pending_events.first().is_some_and(|p| p.0 <= t1);
        // A sample at an event's time that shows the state before it is taken first.
        let early =
            sample && self.scenario.event_samples == EventSamples::Before && (waiting || self.event_due(due));
        if early {
            self.record_current()?;
        }
        self.apply_events(due)?;
        if self.stopped.is_some() {
            // An event made a stop condition hold; its final sample is recorded.
            return Ok(());
        }
        if waiting && !self.apply_pending()? {
            self.settle_triggered()?;
        }
        if self.stopped.is_some() {
            return Ok(());
        }
        if sample && !early {
            self.record_current()?;
        }
        Ok(())
    }

    /// Integrate adaptively until the public time reaches `target`, recording every output
    /// time passed on the way from the dense output, and stopping exactly at every event on
    /// the way to apply it.
    fn advance_dopri(&mut self, target: f64) -> Result<()> {
        loop {
            let event = self
                .scenario
                .events
                .get(self.next_event)
                .map(|e| e.at)
                .filter(|&at| at <= target);
            // A triggered event waiting for its time is stopped at as a timed event is.
            let waiting = self
                .pending_events
                .first()
                .map(|p| p.0)
                .filter(|&at| at <= target);
            let at = match (event, waiting) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            };
            let stop = at.unwrap_or(target);
            self.integrate_dopri_to(stop, at.is_none())?;
            if self.stopped.is_some() {
                return Ok(());
            }
            if self.t < stop {
                // A condition's event happened on the way (the integrator starts again
                // there): what is next is judged again from here.
                continue;
            }
            if at.is_some() {
                if self.scenario.event_samples == EventSamples::Before {
                    // An output due exactly now shows the state before the events.
                    self.record_outputs_at_current_time()?;
                }
                self.apply_events(|at| at <= stop)?;
                if self.stopped.is_some() {
                    return Ok(());
                }
                if waiting.is_some_and(|w| w <= stop) && !self.apply_pending()? {
                    self.settle_triggered()?;
                }
                if self.stopped.is_some() {
                    return Ok(());
                }
                self.restart_integrator();
                // An output due exactly now shows the inputs the events set.
                self.record_outputs_at_current_time()?;
            }
            if stop >= target {
                return Ok(());
            }
        }
    }

    /// Record the outputs due exactly at the public time (after a restart of the integrator,
    /// when there is no dense output to interpolate yet).
    fn record_outputs_at_current_time(&mut self) -> Result<()> {
        while self.output_grid.at(self.next_output) == self.t {
            self.record_current()?;
        }
        Ok(())
    }

    /// Record the output times the integrator has passed up to `until` (and `until` itself
    /// when `inclusive`), from its dense output. On failure the public state moves to the
    /// sample time that could not be recorded (the run is kept to there).
    fn record_passed(&mut self, until: f64, inclusive: bool) -> Result<()> {
        loop {
            let Stepper::Dopri {
                dp, t_int, scratch, ..
            } = &mut self.stepper
            else {
                unreachable!("record_passed on an RK4 simulation");
            };
            let t_out = self.output_grid.at(self.next_output);
            let beyond = if inclusive { t_out > until } else { t_out >= until };
            if beyond || t_out > *t_int {
                return Ok(());
            }
            let (t0, h) = dp.last_step();
            if h == 0.0 || t_out < t0 {
                // No dense output covers it (the integrator has just restarted there): it is
                // the public state itself.
                self.record_current()?;
                continue;
            }
            if !self.recorder.is_on() {
                self.next_output += 1;
                continue;
            }
            dp.interpolate(t_out, scratch);
            self.model.project(scratch);
            let needs = self.recorder.needs();
            let o = self.model.outputs_with(t_out, scratch, needs);
            if let Err(e) = self.record(&o) {
                let Stepper::Dopri { scratch, .. } = &self.stepper else {
                    unreachable!("checked above");
                };
                self.x.copy_from_slice(scratch);
                self.t = t_out;
                if let Some(s) = &mut self.stopped {
                    s.time = t_out;
                }
                self.restart_integrator();
                return Err(e);
            }
        }
    }

    /// Integrate from the public time to `stop`, recording the output times up to it
    /// (`inclusive`) or before it, and leave the public state at `stop` (or at the stop of
    /// the run).
    fn integrate_dopri_to(&mut self, stop: f64, inclusive: bool) -> Result<()> {
        // The step budget (max_steps) runs from the public time, and again from each output
        // passed, to the next output (or `stop`).
        let (mut first, mut since) = match &self.stepper {
            Stepper::Dopri { dp, .. } => (dp.steps_tried(), self.t),
            Stepper::Rk4 { .. } => unreachable!("integrate_dopri_to on an RK4 simulation"),
        };
        loop {
            let before = self.next_output;
            self.record_passed(stop, inclusive)?;
            let next = self.output_grid.at(self.next_output).min(stop);
            let passed = self.next_output != before;
            if passed {
                since = self.output_grid.at(self.next_output - 1);
            }
            let Stepper::Dopri { dp, t_int, x_int, .. } = &mut self.stepper else {
                unreachable!("integrate_dopri_to on an RK4 simulation");
            };
            if passed {
                first = dp.steps_tried();
            }
            if *t_int >= stop {
                break;
            }
            let t_from = *t_int;
            // max_steps beyond the steps its largest step alone makes necessary.
            let forced = ((next - since) / dp.max_step()).ceil();
            let allowed = dp.max_steps().saturating_add(forced as u64);
            let taken = dp.steps_tried() - first;
            let failed = if taken >= allowed {
                Some((
                    StopReason::Integrator,
                    format!(
                        "it has taken {taken} steps since t = {since} s without \
                         reaching t = {next} s (the scenario's integrator.max_steps is {}): the \
                         motion is too fast or stiff here for this tolerance, or the tolerance \
                         asks for more accuracy than doubles give",
                        dp.max_steps(),
                    ),
                ))
            } else {
                match dp.step(&mut self.model, t_int, x_int) {
                    Ok(_) => None,
                    // (The attempt's time is the integrator's, where the run is kept.)
                    Err(StepError::StepTooSmall { h, .. }) => Some((
                        StopReason::Integrator,
                        format!("the step size {h:e} s underflowed"),
                    )),
                    Err(StepError::NonFinite { .. }) => Some((
                        StopReason::NonFinite,
                        "the state became non-finite in the next step".to_string(),
                    )),
                }
            };
            if let Some((reason, what)) = failed {
                // Keep the run to the integrator's last good state.
                let (t, x) = (*t_int, x_int.clone());
                self.x.copy_from_slice(&x);
                self.t = t;
                let message = format!("Dormand–Prince: {what}; the run is kept to there");
                return Err(match reason {
                    StopReason::NonFinite => self.non_finite(message),
                    _ => self.stop_now(reason, message),
                });
            }
            if !self.probes.is_empty() {
                let (t1, x1) = (*t_int, std::mem::take(x_int));
                self.probe(t1, &x1, false);
                let Stepper::Dopri { x_int, .. } = &mut self.stepper else {
                    unreachable!("checked above");
                };
                *x_int = x1;
                let mut fired = self.fired();
                if !fired.is_empty() {
                    let dense = self.stepper_dense();
                    let mut at = |m: &mut Model, t: f64, x: &mut [f64]| {
                        dense.interpolate(t, x);
                        m.project(x);
                    };
                    let mut end = t1;
                    if t1 > stop {
                        // The step went past `stop` (the run's end, an event's time, the
                        // caller's target), and what happens after `stop` is not this call's:
                        // an event there may change the trajectory, and the run ends there.
                        // Judged at `stop`: a crossing by then stops the run; one after it is
                        // left to the next call, from `stop`, where the integrator starts
                        // again (its step past `stop` has a crossing it must not report).
                        let mut xs = self.x.clone();
                        at(&mut self.model, stop, &mut xs);
                        self.probe(stop, &xs, false);
                        fired = self.fired();
                        if fired.is_empty() {
                            self.record_passed(stop, inclusive)?;
                            self.probe_values.copy_from_slice(&self.probe_scratch);
                            self.x.copy_from_slice(&xs);
                            self.t = stop;
                            self.restart_integrator();
                            return Ok(());
                        }
                        end = stop;
                    }
                    let (t, k, x) = self.locate(&fired, t_from, end, &mut at);
                    self.record_passed(t, false)?;
                    let Some(i) = self.event_of_probe(k) else {
                        return self.stop_at(t, k, x);
                    };
                    // The event happens at its crossing, and the integrator starts again
                    // there (its inputs changed); the caller goes on from here.
                    self.x.copy_from_slice(&x);
                    self.t = t;
                    if self.apply_triggered(i)? || self.settle_triggered()? {
                        return Ok(());
                    }
                    self.restart_integrator();
                    self.record_outputs_at_current_time()?;
                    return Ok(());
                }
                self.probe_values.copy_from_slice(&self.probe_scratch);
            }
        }
        let Stepper::Dopri {
            dp, t_int, scratch, ..
        } = &mut self.stepper
        else {
            unreachable!("integrate_dopri_to on an RK4 simulation");
        };
        if *t_int == stop && dp.last_step().1 == 0.0 {
            // Nothing to integrate: already there.
            return Ok(());
        }
        dp.interpolate(stop, scratch);
        self.model.project(scratch);
        self.x.copy_from_slice(scratch);
        self.t = stop;
        Ok(())
    }

    /// A copy of the adaptive integrator (for its dense output over the last step).
    fn stepper_dense(&self) -> DormandPrince {
        match &self.stepper {
            Stepper::Dopri { dp, .. } => (**dp).clone(),
            Stepper::Rk4 { .. } => unreachable!("dense output of an RK4 simulation"),
        }
    }
}

/// The stop conditions of a scenario, compiled.
/// The stop conditions of a scenario, then its triggered events' conditions, compiled; and
/// where the events' begin.
fn compile_probes(scenario: &Scenario, model: &Model) -> (Vec<Probe>, usize) {
    let mut probes = Vec::new();
    if let Some(elevation) = scenario.stop.ground {
        probes.push(Probe::Ground(elevation));
    }
    probes.push(Probe::Lowest);
    // A channel crossing a value: a base channel, or one of the vehicle's signals.
    let channel_probe = |channel: &str, value: f64, above: bool, index: usize| {
        if let Some(channel) = crate::channels::channel_index(channel) {
            Some(Probe::Base {
                channel,
                value,
                above,
                index,
            })
        } else {
            model
                .vehicle
                .signals()
                .iter()
                .position(|s| s.channel == channel)
                .map(|signal| Probe::Vehicle {
                    signal,
                    value,
                    above,
                    index,
                })
        }
    };
    for (index, c) in scenario.stop.when.iter().enumerate() {
        probes.extend(channel_probe(&c.channel, c.value, c.above, index));
    }
    let first_event = probes.len();
    for (index, e) in scenario.triggered.iter().enumerate() {
        let crate::scenario::Trigger::When(c) = &e.trigger else {
            continue;
        };
        probes.extend(match &c.on {
            crate::scenario::ConditionOn::Channel(name) => channel_probe(name, c.value, c.above, index),
            crate::scenario::ConditionOn::State(k) => Some(Probe::State {
                state: N_RIGID + k,
                value: c.value,
                above: c.above,
                index,
            }),
        });
    }
    (probes, first_event)
}

/// Set and change the vehicle states an event names (`states`: the vehicle's part of the
/// state vector, SI).
fn apply_state_event(states: &mut [f64], e: &crate::scenario::Event) {
    for &(k, value) in &e.set_state {
        states[k] = value;
    }
    for &(k, amount) in &e.add_state {
        states[k] += amount;
    }
}

/// The RK4 step an event at `at` s is applied at, with steps of `h` s: the one its time
/// rounds to (scenario validation keeps that within rounding of its time).
pub(super) fn rk4_event_step(at: f64, h: f64) -> u64 {
    (at / h).round() as u64
}

/// Set and change the inputs an event names; what is wrong when it cannot.
fn apply_event(
    vehicle: &mut crate::vehicle::Vehicle,
    e: &crate::scenario::Event,
) -> std::result::Result<(), String> {
    let fail = |m: String| format!("event at t = {} s: {m}", e.at);
    // All or nothing: an `add` that would leave an input not finite fails before any input
    // changes (a partly applied event would be applied again, adding twice).
    for &(input, amount) in &e.add {
        let base = e
            .set
            .iter()
            .rev()
            .find(|(i, _)| *i == input)
            .map_or(vehicle.input_values()[input], |&(_, v)| v);
        if !(base + amount).is_finite() {
            let name = &vehicle.inputs()[input].name;
            return Err(fail(format!(
                "adding {} to {name} ({}) is not finite",
                crate::units::show(amount),
                crate::units::show(base)
            )));
        }
        vehicle.check_input(input, base + amount).map_err(fail)?;
    }
    for &(input, value) in &e.set {
        vehicle.set_input_value(input, value).map_err(fail)?;
    }
    for &(input, amount) in &e.add {
        let value = vehicle.input_values()[input] + amount;
        vehicle.set_input_value(input, value).map_err(fail)?;
    }
    Ok(())
}

fn out_of_memory(t: f64) -> Error {
    Error::Simulation(format!(
        "out of memory recording the sample at t = {t} s (free other simulations, or record less)"
    ))
}

/// The (trimmed) initial conditions, state and inputs `reset` returns to, and the trim.
#[derive(Clone, Debug)]
struct Start {
    initial: InitialConditions,
    initial_x: Vec<f64>,
    initial_inputs: Vec<f64>,
    /// The state and inputs before the events at t = 0, when the first sample shows them.
    before_events: Option<(Vec<f64>, Vec<f64>)>,
    trim: Option<TrimReport>,
}

/// The buffers [`Simulation::rehome_hot`] replaced, to be dropped once every simulation of a
/// batch has its new ones.
pub(crate) struct Rehomed(#[allow(dead_code)] Vec<Vec<f64>>, #[allow(dead_code)] Vec<Probe>);

/// The times `k · h` of a fixed grid, as the decimal times they are: a step written `0.1 s` is
/// the double nearest 1/10, and `6 × 0.1` in doubles is 0.6000000000000001, so the grid is kept
/// as the fraction n / 10^j that `h` is (when it is one with a short denominator) and `k · n / 10^j`
/// is computed as one correctly rounded division of exact integers: the sixth step of 0.1 s
/// ends at exactly the double `0.6`, on every platform. Other steps are `k · h`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Grid {
    h: f64,
    /// `Some((n, 10^j))` with `n / 10^j == h` exactly in doubles.
    fraction: Option<(u64, u64)>,
}

impl Grid {
    fn new(h: f64) -> Self {
        let mut den = 1u64;
        for _ in 0..=9 {
            let n = (h * den as f64).round();
            if n >= 1.0 && n < 2f64.powi(31) && n / den as f64 == h {
                return Self {
                    h,
                    fraction: Some((n as u64, den)),
                };
            }
            den *= 10;
        }
        Self { h, fraction: None }
    }

    /// The time of grid point `k`.
    #[inline]
    fn at(&self, k: u64) -> f64 {
        match self.fraction {
            // Both integers are exact in a double while k · n < 2⁵³ (k < 2²² steps of any n).
            Some((n, den)) if k < (1 << 22) => (k * n) as f64 / den as f64,
            _ => k as f64 * self.h,
        }
    }
}

/// The number of RK4 steps of `h` after which the time is at or past `t`: the first step time
/// at or after it, a time within [`crate::scenario::rk4_grid_tolerance`] of a step being that
/// step's.
fn rk4_steps_to(t: f64, h: f64) -> f64 {
    let r = t / h;
    (r - crate::scenario::rk4_grid_tolerance(r)).ceil()
}

#[cfg(test)]
mod grid_tests {
    use super::Grid;

    #[test]
    fn grid_times_are_the_decimal_times() {
        let g = Grid::new(0.1);
        assert_eq!(g.fraction, Some((1, 10)));
        assert_eq!(6.0 * 0.1, 0.600_000_000_000_000_1, "what the grid avoids");
        assert_eq!(g.at(6), 0.6);
        for k in 0..100_000u64 {
            let decimal: f64 = format!("{}.{}", k / 10, k % 10).parse().unwrap();
            assert_eq!(g.at(k), decimal, "step {k}");
        }
        assert_eq!(Grid::new(0.01).at(3), 0.03);
        assert_eq!(Grid::new(1.0 / 120.0).fraction, None);
        assert_eq!(Grid::new(1.0 / 120.0).at(120), 120.0 * (1.0 / 120.0));
        assert_eq!(Grid::new(0.25).at(3), 0.75);
        assert_eq!(Grid::new(2.0).at(3), 6.0);
    }
}
