//! TypeScript declarations of the objects that cross the boundary.

use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// A `ModelFiles` object as an optional argument (`files?: ModelFiles`); its contents are
    /// checked by [`super::convert::model_files`].
    #[wasm_bindgen(typescript_type = "ModelFiles")]
    pub type ModelFilesArg;

    /// An optional number argument (`n?: number`), checked by
    /// [`super::convert::number_arg`] rather than coerced.
    #[wasm_bindgen(typescript_type = "number")]
    pub type NumberArg;

    /// `Simulation.linearize`'s optional options (`options?: LinearizeOptions`), checked by
    /// the method itself.
    #[wasm_bindgen(typescript_type = "LinearizeOptions")]
    pub type LinearizeOptionsArg;
}

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/// <reference lib="esnext.disposable" />
/** A number in SI units (m, s, kg, m², kg·m², rad, rad/s, m/s), or a string with its unit: "30000 ft", "90 deg". */
export type Quantity = number | string;
/** Three quantities, for example a velocity in NED components. */
export type Vec3Q = [Quantity, Quantity, Quantity];

export type PlanetSpec =
  | "wgs84" | "round_rotating" | "round_nonrotating"
  | {
      equatorial_radius: Quantity;
      flattening?: number;
      rotation_rate?: Quantity;
      gm: Quantity;
      gravity?: "point_mass" | "j2";
      j2?: number;
    };

export type AtmosphereSpec =
  | "us1976"
  | { model: "us1976"; dispersion?: { density?: number; pressure?: number; temperature?: number; speed_of_sound?: number } };

export type WindSpec =
  | "calm"
  | { model: "calm" }
  | { model: "constant"; velocity_ned: Vec3Q }
  | { model: "linear_shear"; at_zero_ned: Vec3Q; gradient_ned: Vec3Q }
  | { model: "profile"; points: { altitude: Quantity; velocity_ned: Vec3Q }[] };

/** Aerodynamic coefficients: forces in wind axes, moments in body axes, derivatives per radian. */
export interface Coefficients {
  CD?: number; CY?: number; CL?: number; CL_alpha?: number; CY_beta?: number;
  Cl?: number; Cm?: number; Cn?: number; Cl_beta?: number; Cm_alpha?: number; Cn_beta?: number;
  Clp?: number; Clr?: number; Cmq?: number; Cnp?: number; Cnr?: number;
}

/**
 * One coefficient of derivative aerodynamics: derivative (per radian) by variable, "0" the
 * constant, "alpha", "alpha2" (α²), "beta", "p", "q", "r" (non-dimensional rates), "alpha_dot"
 * (per α̇c̄/2V), "CL2" (drag only: K of K CL²), or a control's name.
 */
export type DerivativeTerms = Record<string, number>;

export type AeroSpec =
  | { model: "none" }
  | { model: "constant"; reference_area: Quantity; span: Quantity; chord: Quantity; min_airspeed?: Quantity; coefficients: Coefficients }
  | {
      model: "derivatives"; reference_area: Quantity; span: Quantity; chord: Quantity; min_airspeed?: Quantity;
      /** The axes lift, drag and side force act along: "wind" (the default) or "stability" (textbook stability derivatives). */
      force_axes?: "wind" | "stability";
      /** Named controls, vehicle inputs in degrees within min..max. */
      controls?: Record<string, { min: Quantity; max: Quantity; initial?: Quantity }>;
      CL?: DerivativeTerms; CD?: DerivativeTerms; CY?: DerivativeTerms; Cl?: DerivativeTerms; Cm?: DerivativeTerms; Cn?: DerivativeTerms;
    };

/** Thrust max × throttle × (ρ/ρ₀)^density_exponent along `direction` (body axes) through `position` (relative to the centre of mass). */
export interface ThrustSpec {
  max: Quantity;
  density_exponent?: number;
  direction?: [number, number, number];
  position?: Vec3Q;
  /** The vehicle input that is the throttle, 0 to 1 (default "throttle"). */
  throttle?: string;
}

/** One DAVE-ML model of a vehicle (AIAA S-119): aerodynamics, propulsion, mass properties or a control law. */
export interface ModelSpec {
  /** The file, by a reference the `files` argument maps to its text: "nesc:All_models/F16_package/F16_S119_source/F16_aero.dml" (NASA's data folder), or any name of yours. */
  dml: string;
  /** Values for the model's constants (variables with an initialValue and no calculation), by varID, in the model's units. */
  constants?: Record<string, number>;
  /** Feed a model input (by varID) from a named signal instead of the default binding by name. */
  bind?: Record<string, string>;
}

/**
 * A state of the vehicle integrated with the rigid body: `d name / dt = derivative`, a model
 * output by name, or `{ ground_velocity_right_of: course }`: the Earth-relative horizontal
 * velocity to the right of that true course (the distance right of a track of that course).
 * Events may set or add to it by its name.
 */
export interface StateSpec {
  name: string;
  /** A model output's name; or one multiplied by a vehicle input (`times`: a stage's firing flag); or the ground velocity right of a course. */
  derivative: string | { output: string; times?: string } | { ground_velocity_right_of: Quantity };
  initial?: Quantity;
  /** Bounds of the value the models read (a tank's capacity); the state integrates on. */
  min?: Quantity;
  max?: Quantity;
}

export interface VehicleSpec {
  name?: string;
  /** DAVE-ML models, in evaluation order: each reads earlier models' outputs, the vehicle's states, the flight condition (S-119 names) and the vehicle's inputs. */
  models?: ModelSpec[];
  /** Initial values of the vehicle's inputs (model inputs nothing else feeds), a number in the model's unit or a string with a unit, or a quantity of the start the input holds. */
  inputs?: Record<string, Quantity | { from_start: "altitude" | "latitude" | "longitude" | "heading" | "course" }>;
  states?: StateSpec[];
  /** Mass properties written out (instead of, or overriding, a mass model). */
  mass?: Quantity;
  inertia?: { ixx: Quantity; iyy: Quantity; izz: Quantity; ixy?: Quantity; ixz?: Quantity; iyz?: Quantity };
  /** Centre of mass relative to the moment reference centre, body axes (forward, right, down). */
  cm_wrt_mrc?: Vec3Q;
  aero?: AeroSpec;
  thrust?: ThrustSpec;
}

/** Residuals a trim can zero: body-axis accelerations relative to NED and angular accelerations. */
export type TrimResidual = "u_dot" | "v_dot" | "w_dot" | "p_dot" | "q_dot" | "r_dot";

/** Trim at t = 0 by Levenberg-Marquardt on the vehicle's derivative. */
export interface TrimSpec {
  /**
   * What varies: "pitch", "roll", the name of a vehicle input, "speed" (the start speed in the
   * form `initial.velocity` gives it: its Mach number, KEAS, KCAS, true airspeed or ground
   * speed) or "flight_path" (its flight-path angle); the last two need `initial.velocity`.
   */
  vary: string[];
  /** Which residuals must vanish (default: all six); at least as many as `vary` has. */
  zero?: TrimResidual[];
  /** Inputs set from the (trial) trimmed state: input name to an S-119 flight signal, "equivalentAirspeed". */
  set_from_trim?: Record<string, string>;
  /** Largest acceptable zeroed residual, SI (default 1e-10). */
  tolerance?: number;
  max_iterations?: number;
}

/** Stop conditions: ground contact and channels crossing values (located inside the step, to 1e-10 s). */
export interface StopSpec {
  /** true, false, or the terrain's height above the ellipsoid. */
  ground?: boolean | { elevation: Quantity };
  /** A recorded channel crossing a value in its units; exactly one of below and above. */
  when?: { channel: RecordedName; below?: number; above?: number }[];
}

/** What is recorded: everything, nothing, or these channels (and time). */
export type RecordSpec = "all" | "off" | { channels: RecordedName[] };

/** When and why a run stopped. */
export interface StopInfo {
  time: number;
  reason: "ground" | "condition" | "below-atmosphere" | "non-finite" | "recorder-full" | "integrator";
  /** The index in `stop.when` of the condition that fired. */
  condition: number | null;
  message: string;
}

/** External loads and wind applied between steps. */
export interface Disturbance {
  /** Body axes, N. */
  force: [number, number, number];
  /** Body axes, about the centre of mass, N·m. */
  moment: [number, number, number];
  /** NED, m/s, in place of the scenario's wind; null for the scenario's. */
  wind: [number, number, number] | null;
}

/** Set inputs (or the vehicle's states) to values or add to them: at time `at`; once, when a
 * condition first holds (`when`); or once, `delay` after the named event triggered by a
 * condition (`after`). */
export type EventSpec = {
  name?: string;
  set?: Record<string, Quantity>;
  add?: Record<string, Quantity>;
} & (
  | { at: Quantity }
  | { when: ({ channel: ChannelName } | { state: string }) & ({ above: Quantity } | { below: Quantity }) }
  | { after: string; delay: Quantity }
);

/** A triggered event of the scenario and when it happened in this run (null: not yet), s. */
export interface TriggeredEvent {
  name: string;
  time: number | null;
}

export interface InitialSpec {
  latitude: Quantity;
  longitude: Quantity;
  altitude: Quantity;
  /** Velocity over the ground, NED components (exclusive with `velocity`). */
  velocity_ned?: Vec3Q;
  /** Speed through the air (`airspeed`, the scenario's wind added) or over the ground
   * (`ground_speed`), along `heading` (default: the attitude's yaw) and `flight_path` (climb positive, default 0). */
  velocity?:
    | { airspeed: Quantity; heading?: Quantity; flight_path?: Quantity }
    | { true_airspeed: Quantity; heading?: Quantity; flight_path?: Quantity }
    | { mach: number; heading?: Quantity; flight_path?: Quantity }
    | { equivalent_airspeed: Quantity; heading?: Quantity; flight_path?: Quantity }
    | { calibrated_airspeed: Quantity; heading?: Quantity; flight_path?: Quantity }
    | { ground_speed: Quantity; heading?: Quantity; flight_path?: Quantity };
  attitude?: { yaw?: Quantity; pitch?: Quantity; roll?: Quantity };
  /** Body rate relative to `frame`; omitted means zero relative to the Earth (turning with the launch site). */
  body_rate?: { frame: "inertial" | "earth" | "ned"; p?: Quantity; q?: Quantity; r?: Quantity };
}

export type IntegratorSpec =
  | { method: "rk4"; step: Quantity }
  | { method: "dopri5"; rtol?: number; atol?: number; max_step?: Quantity; initial_step?: Quantity; max_steps?: number };

/** How a check-case is compared with NASA's data (read by the verification, ignored by the simulation). */
export interface VerificationSpec {
  folder: string;
  /** NASA file name to the SHA-256 (64 lowercase hex digits) of the file as NASA distributes it. */
  files?: Record<string, string>;
  channels: ChannelName[];
  /** Tools left out, each with the reason (CASES.md's naming of the outlier). */
  exclude?: { tool: string; channels?: ChannelName[]; reason: string }[];
  /** What a tool is measured to fly that the case's files do not define: said in reports, nothing flown or judged changes. */
  departures?: { tool: string; what: string }[];
  /** Ways the case resolves the documented ambiguities of CASES.md section 6 (the files as written first). */
  interpretations?: {
    item: number;
    choices: { label: string; name: string; does: string; patch?: Partial<Scenario> }[];
  }[];
}

/** A scenario: the same schema as the files in check_cases/. */
export interface Scenario {
  id?: string;
  name?: string;
  description?: string;
  planet: PlanetSpec;
  atmosphere?: AtmosphereSpec;
  wind?: WindSpec;
  vehicle: VehicleSpec;
  initial: InitialSpec;
  trim?: TrimSpec;
  events?: EventSpec[];
  /** When the run stops before its duration; ground contact is on by default for a run that starts above the ground. */
  stop?: StopSpec;
  /** What is recorded (default "all"). */
  record?: RecordSpec;
  /** What a sample at an event's time shows: the state after the event (default) or before it. */
  event_samples?: "after" | "before";
  integrator: IntegratorSpec;
  duration: Quantity;
  output_step: Quantity;
  verification?: VerificationSpec;
}

/** Recorded channels: AIAA S-119 names and NASA's units, as in the check-case CSVs. */
export type ChannelName =
  | "time"
  | "eiPosition_ft_X" | "eiPosition_ft_Y" | "eiPosition_ft_Z"
  | "gePosition_ft_X" | "gePosition_ft_Y" | "gePosition_ft_Z"
  | "eiVelocity_ft_s_X" | "eiVelocity_ft_s_Y" | "eiVelocity_ft_s_Z"
  | "feVelocity_ft_s_X" | "feVelocity_ft_s_Y" | "feVelocity_ft_s_Z"
  | "altitudeMsl_ft" | "longitude_deg" | "latitude_deg" | "localGravity_ft_s2"
  | "eulerAngle_deg_Yaw" | "eulerAngle_deg_Pitch" | "eulerAngle_deg_Roll"
  | "bodyAngularRateWrtEi_deg_s_Roll" | "bodyAngularRateWrtEi_deg_s_Pitch" | "bodyAngularRateWrtEi_deg_s_Yaw"
  | "altitudeRateWrtMsl_ft_min" | "speedOfSound_ft_s" | "airDensity_slug_ft3"
  | "ambientPressure_lbf_ft2" | "ambientTemperature_dgR"
  | "aero_bodyForce_lbf_X" | "aero_bodyForce_lbf_Y" | "aero_bodyForce_lbf_Z"
  | "aero_bodyMoment_ftlbf_L" | "aero_bodyMoment_ftlbf_M" | "aero_bodyMoment_ftlbf_N"
  | "mach" | "dynamicPressure_lbf_ft2" | "trueAirspeed_nmi_h"
  | "equivalentAirspeed_nmi_h" | "angleOfAttack_deg" | "angleOfSideslip_deg"
  | "thrust_bodyForce_lbf_X" | "thrust_bodyForce_lbf_Y" | "thrust_bodyForce_lbf_Z"
  | "thrust_bodyMoment_ftlbf_L" | "thrust_bodyMoment_ftlbf_M" | "thrust_bodyMoment_ftlbf_N";

/** A recorded channel: one of the base channels, or a vehicle's input or model output, `<name>_<unit>` (see `channelNames()`). */
export type RecordedName = ChannelName | (string & {});

/** DAVE-ML files by the reference a scenario's `vehicle.models[*].dml` gives: reference to the file's text. */
export type ModelFiles = Record<string, string>;

/** A vehicle input: what `setInput` sets. */
export interface InputInfo {
  name: string;
  /** The unit its value is in (the declaring model's DAVE-ML unit). */
  units: string;
  value: number;
  /** The model's initialValue, if it has one. */
  default: number | null;
  /** The model and variable that declare it. */
  declared_in: string;
}

/** What the trim found. */
export interface TrimResult {
  iterations: number;
  /** Largest zeroed residual at the solution, SI. */
  residual: number;
  /** All six residuals at the solution, SI (m/s², rad/s²). */
  residuals: Record<TrimResidual, number>;
  /**
   * The trimmed values: pitch_deg, roll_deg, an input's name (in its unit), the speed as mach,
   * true_airspeed_kt, equivalent_airspeed_kt, calibrated_airspeed_kt or ground_speed_kt (as the
   * start gives it), flight_path_deg.
   */
  values: Record<string, number>;
}

/** What `Simulation.linearize` linearizes about and with. */
export interface LinearizeOptions {
  /** "start" (default: the start at t = 0, trimmed when the scenario has a trim) or "trim" (throws without one). */
  about?: "start" | "trim";
  /** Vehicle inputs, the columns of B and D (default: those the trim varies). */
  inputs?: string[];
  /** Channels or vehicle signals, the rows of C and D (default: none). */
  outputs?: RecordedName[];
}

/** A row or column of a linear model. */
export interface LinearVariable {
  name: string;
  unit: string;
  /** The value at the reference point, in unit. */
  value: number;
  /** The central-difference step, in unit (0 for outputs). */
  step: number;
}

/** One mode of a linear model's longitudinal or lateral-directional block. */
export interface LinearMode {
  /** "short period", "phugoid", "height", "Dutch roll", "roll subsidence", "spiral" (or with " (real)"); the block's name away from a trim. */
  name: string;
  block: "longitudinal" | "lateral";
  /** 1/s; for a pair, the one with positive imaginary part. */
  eigenvalue: { re: number; im: number };
  /** |λ|, rad/s. */
  natural_frequency: number;
  /** −Re λ / |λ| (NaN for λ = 0). */
  damping_ratio: number;
  /** s, for an oscillation. */
  period: number | null;
  /** −1/λ of a stable real root, s. */
  time_constant: number | null;
  time_to_half: number | null;
  time_to_double: number | null;
  /** [state, magnitude]: velocities over V, altitude as g·Δh/V², rates and angles in rad/s and rad; largest 1. */
  eigenvector: [string, number][];
}

/** x_dot = A x + B u, y = C x + D u at t = 0. States: u v w (m/s, ground velocity in body axes), p q r (rad/s, relative to the Earth), phi theta psi (rad, from local NED), north east down (m, offsets in the reference point's NED frame), then the vehicle's own. */
export interface LinearModel {
  /** "trim" or "start" (not trimmed). */
  about: "trim" | "start";
  states: LinearVariable[];
  inputs: LinearVariable[];
  outputs: LinearVariable[];
  /** f(x0, u0): zero at an equilibrium but for north and east (and what the trim leaves). */
  xdot0: number[];
  /** Rows by columns. */
  a: number[][];
  b: number[][];
  c: number[][];
  d: number[][];
  /** |D(h) − D(h/2)| per entry: the estimated error. */
  a_error: number[][];
  b_error: number[][];
  c_error: number[][];
  d_error: number[][];
  /** Largest estimated error relative to its row's largest entry (A and B). */
  relative_error: number;
  /** The reference speed |v_b|, m/s. */
  speed: number;
  /** Eigenvalues of the whole A, decreasing real part. */
  eigenvalues: { re: number; im: number }[];
  modes: LinearMode[];
}

/** The state of a simulation and everything derived from it, in SI (angles in degrees). */
export interface State {
  time_s: number;
  latitude_deg: number;
  longitude_deg: number;
  altitude_m: number;
  /** Euler angles 3-2-1 from local NED to body. */
  euler_deg: { yaw: number; pitch: number; roll: number };
  /** Body rate relative to inertial space, body axes. */
  body_rate_deg_s: { p: number; q: number; r: number };
  /** Body rate relative to the Earth, body axes. */
  body_rate_wrt_earth_deg_s: { p: number; q: number; r: number };
  /** Velocity relative to the Earth, north-east-down. */
  velocity_ned_m_s: [number, number, number];
  velocity_eci_m_s: [number, number, number];
  position_ecef_m: [number, number, number];
  position_eci_m: [number, number, number];
  /** Attitude relative to ECI, scalar first. */
  quaternion_eci_from_body: [number, number, number, number];
  gravity_m_s2: number;
  air: { temperature_k: number; pressure_pa: number; density_kg_m3: number; speed_of_sound_m_s: number; viscosity_pa_s: number };
  airspeed_m_s: number;
  mach: number;
  dynamic_pressure_pa: number;
  alpha_deg: number;
  beta_deg: number;
  equivalent_airspeed_m_s: number;
  aero_force_n: [number, number, number];
  aero_moment_n_m: [number, number, number];
  thrust_force_n: [number, number, number];
  thrust_moment_n_m: [number, number, number];
  /** The vehicle's inputs, in their units. */
  inputs: Record<string, number>;
  /** The same instant in S-119 channels and NASA's units, and the vehicle's signals. */
  channels: Record<ChannelName, number> & Record<string, number>;
}

/** Figures for one compared channel (in the channel's units). */
export interface ChannelReport {
  name: ChannelName;
  unit: string;
  /** The rule that judged the channel, by how many tools compare it: three or more "family", two "pair", one "single" (compared, no verdict). */
  rule: "family" | "pair" | "single";
  distance: number;
  /** The distance the rule judges: `distance`, or for a pair the distance to the nearer tool (0 between them). */
  judged: number;
  diameter: number;
  /** The sum of `floors`: the resolution to which the diameter is known. */
  floor: number;
  /** The largest of the three floors. */
  floor_basis: "roundoff" | "print" | "atmosphere";
  floors: { roundoff: number; print: number; atmosphere: number };
  /** What the roundoff floor is relative to: the channel's vector magnitude, 180 for angles, or its own magnitude. */
  scale: number;
  /** `judged / (diameter + floor)`: at most 1 passes; null for a single-tool channel. */
  margin: number | null;
  /** `distance / scale`. */
  relative: number;
  max_err: number;
  t_max_err: number;
  envelope: number;
  ratio: number | null;
  rmse_avg: number;
  rmse: Record<string, number>;
  tools: string[];
  /** Tools whose data does not cover the whole run (the channel fails then). */
  incomplete: string[];
  /** Whether aloft is within the tools' diameter without the floor. */
  within_family: boolean;
  /** The rule's verdict (always false for a single-tool channel, which no rule judges). */
  pass: boolean;
  /** Each NASA tool judged against the others by the same rule (families of three or more). */
  calibration: Record<string, boolean>;
}

/** What was done with the NASA files given for a case. */
export interface DataReport {
  /** Whether the case file pins its files by SHA-256. */
  pinned: boolean;
  used: string[];
  /** Listed files that were not given. */
  missing: string[];
  /** Listed files whose SHA-256 differs: not used. */
  mismatched: { file: string; expected: string; found: string }[];
  /** Files the case file does not list: not used. */
  ignored: string[];
}

/** Verification of one check-case, the same object as one entry of `aloft verify --json`. */
export interface CaseReport {
  id: string;
  name: string;
  status: "pass" | "fail" | "no-data" | "data-mismatch" | "incomplete" | "compared";
  tools: string[];
  data: DataReport;
  excluded: { tool: string; channels: ChannelName[]; reason: string }[];
  /** Tools' measured departures from the case's files (compared all the same). */
  departures?: { tool: string; what: string }[];
  channels: ChannelReport[];
  missing: ChannelName[];
  digest: string;
  /** Present when the run ended before the case's duration (the case then fails). */
  ended_early?: string;
  /** The interpretation of the case's documented ambiguities these figures are for (cases that have some). */
  interpretation?: string;
  /** Every interpretation flown, with its outcome. */
  interpretations?: {
    name: string;
    status: CaseReport["status"];
    passing: number;
    judged: number;
    failing: ChannelName[];
    digest: string;
    error?: string;
  }[];
  /** Each NASA tool against the others: channels judged and passing. */
  calibration: { tool: string; judged: number; passing: number }[];
}

/** A verification run: the object `aloft verify --json` prints. */
export interface Report {
  cases: CaseReport[];
}

/** NASA tool files of one case: file name (Atmos_<id>_sim_<nn>.csv) to its CSV text. */
export type ToolFiles = Record<string, string>;

/** What a figure of the web page's `CaseView` shows (every field optional). */
export interface PlotView {
  /** Time window [t0, t1], s (default: the whole run). */
  window?: [number, number];
  /** Tool numbers ("03") not to draw. */
  hidden?: string[];
  /** A time to mark with a line and a dot on each curve. */
  cursor?: number;
  /** A time span being selected, shaded. */
  selection?: [number, number];
}

/** Where a figure's plotting area is on its canvas (CSS pixels) and what it spans. */
export interface Layout {
  left: number; right: number; top: number; bottom: number;
  /** x at the left and right edges (time, s; longitude on the ground track). */
  x0: number; x1: number;
  /** y at the bottom and top edges. */
  y0: number; y1: number;
}

/** The values of one channel at one output time. */
export interface Readout {
  channel: ChannelName;
  unit: string;
  /** The output time nearest the one asked for, s. */
  t: number;
  /** aloft's recorded value at t. */
  aloft: number;
  /** Median of the tools at t (null: no tool reports then). */
  median: number | null;
  /** aloft − median. */
  error: number | null;
  /** Each tool's value, interpolated as the verification does (exact at its own samples). */
  tools: { tool: string; value: number | null }[];
}
"#;
