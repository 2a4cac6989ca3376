//! `Simulation` for JavaScript.

use js_sys::Float64Array;
use serde::Serialize;
use wasm_bindgen::prelude::*;

use super::convert::{string_arg, to_js, to_json};
use super::js_error;
use crate::dynamics::Outputs;
use crate::scenario::Scenario;
use crate::sim::{Simulation, CHANNELS};

const R2D: f64 = 180.0 / core::f64::consts::PI;

#[derive(Serialize)]
struct Euler {
    yaw: f64,
    pitch: f64,
    roll: f64,
}

#[derive(Serialize)]
struct Rates {
    p: f64,
    q: f64,
    r: f64,
}

#[derive(Serialize)]
struct Air {
    temperature_k: f64,
    pressure_pa: f64,
    density_kg_m3: f64,
    speed_of_sound_m_s: f64,
    viscosity_pa_s: f64,
}

#[derive(Serialize)]
struct StateView {
    time_s: f64,
    latitude_deg: f64,
    longitude_deg: f64,
    altitude_m: f64,
    euler_deg: Euler,
    body_rate_deg_s: Rates,
    body_rate_wrt_earth_deg_s: Rates,
    velocity_ned_m_s: [f64; 3],
    velocity_eci_m_s: [f64; 3],
    position_ecef_m: [f64; 3],
    position_eci_m: [f64; 3],
    quaternion_eci_from_body: [f64; 4],
    gravity_m_s2: f64,
    air: Air,
    airspeed_m_s: f64,
    mach: f64,
    dynamic_pressure_pa: f64,
    alpha_deg: f64,
    beta_deg: f64,
    aero_force_n: [f64; 3],
    aero_moment_n_m: [f64; 3],
    channels: std::collections::BTreeMap<&'static str, f64>,
}

fn rates(w: crate::math::DVec3) -> Rates {
    Rates {
        p: w.x * R2D,
        q: w.y * R2D,
        r: w.z * R2D,
    }
}

fn state_view(o: &Outputs) -> StateView {
    StateView {
        time_s: o.time,
        latitude_deg: o.position.lat * R2D,
        longitude_deg: o.position.lon * R2D,
        altitude_m: o.position.alt,
        euler_deg: Euler {
            yaw: o.euler.x * R2D,
            pitch: o.euler.y * R2D,
            roll: o.euler.z * R2D,
        },
        body_rate_deg_s: rates(o.w_b_i),
        body_rate_wrt_earth_deg_s: rates(o.w_b_e),
        velocity_ned_m_s: o.v_ned.to_array(),
        velocity_eci_m_s: o.v_eci.to_array(),
        position_ecef_m: o.p_ecef.to_array(),
        position_eci_m: o.p_eci.to_array(),
        quaternion_eci_from_body: crate::math::quat_to_wxyz(o.q_eci_from_b),
        gravity_m_s2: o.gravity,
        air: Air {
            temperature_k: o.air.temperature,
            pressure_pa: o.air.pressure,
            density_kg_m3: o.air.density,
            speed_of_sound_m_s: o.air.speed_of_sound,
            viscosity_pa_s: o.air.viscosity,
        },
        airspeed_m_s: o.airspeed,
        mach: o.mach,
        dynamic_pressure_pa: o.qbar,
        alpha_deg: o.alpha * R2D,
        beta_deg: o.beta * R2D,
        aero_force_n: o.aero.force.to_array(),
        aero_moment_n_m: o.aero.moment.to_array(),
        channels: CHANNELS.iter().map(|c| (c.name, (c.get)(o))).collect(),
    }
}

/// A running simulation. Create one from a check-case id or a scenario object, step it,
/// read its state and time histories, and call `free()` (or use `using`) when done.
#[wasm_bindgen(js_name = Simulation)]
pub struct JsSimulation {
    inner: Simulation,
}

#[wasm_bindgen(js_class = Simulation)]
impl JsSimulation {
    /// Start a scenario (the schema of the files in check_cases/). Throws an `Error` that
    /// names the field that is wrong.
    #[wasm_bindgen(constructor)]
    pub fn new(
        #[wasm_bindgen(unchecked_param_type = "Scenario")] scenario: JsValue,
    ) -> Result<JsSimulation, JsError> {
        let value = to_json(&scenario, "").map_err(js_error)?;
        let scenario = Scenario::from_value(&value).map_err(js_error)?;
        Ok(Self {
            inner: Simulation::new(scenario).map_err(js_error)?,
        })
    }

    /// Start one of the built-in NESC check-cases by NASA's id ("01" ... "10").
    #[wasm_bindgen(js_name = fromCase)]
    pub fn from_case(
        #[wasm_bindgen(unchecked_param_type = "string")] id: JsValue,
    ) -> Result<JsSimulation, JsError> {
        let id = string_arg(&id, "fromCase: id")?;
        Ok(Self {
            inner: Simulation::from_case(&id).map_err(js_error)?,
        })
    }

    /// Advance by `n` steps (default 1) of `stepSize` seconds. All or nothing: if a step
    /// fails, the simulation is left exactly as it was before the call.
    pub fn step(&mut self, n: Option<f64>) -> Result<(), JsError> {
        let n = n.unwrap_or(1.0);
        if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0 && n <= 1e12) {
            return Err(JsError::new(&format!(
                "step: n must be a whole number of steps, got {n}"
            )));
        }
        self.inner.step_n(n as u64).map_err(js_error)
    }

    /// Advance to time `t` (s). All or nothing, like `step`.
    #[wasm_bindgen(js_name = runUntil)]
    pub fn run_until(&mut self, t: f64) -> Result<(), JsError> {
        self.inner.run_until(t).map_err(js_error)
    }

    /// Run to the scenario's duration.
    pub fn run(&mut self) -> Result<(), JsError> {
        self.inner.run().map_err(js_error)
    }

    /// Back to t = 0 with the initial state and an empty history.
    pub fn reset(&mut self) {
        self.inner.reset();
    }

    /// Current time, s.
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f64 {
        self.inner.time()
    }

    /// The interval one `step()` advances, s.
    #[wasm_bindgen(getter, js_name = stepSize)]
    pub fn step_size(&self) -> f64 {
        self.inner.step_size()
    }

    /// The scenario's duration, s.
    #[wasm_bindgen(getter)]
    pub fn duration(&self) -> f64 {
        self.inner.scenario().duration
    }

    /// The scenario's name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.inner.scenario().name.clone()
    }

    /// Number of recorded samples per channel.
    #[wasm_bindgen(getter, js_name = sampleCount)]
    pub fn sample_count(&self) -> usize {
        self.inner.recorder().len()
    }

    /// The current state with named fields (SI, angles in degrees) and every channel in
    /// S-119 units.
    #[wasm_bindgen(unchecked_return_type = "State")]
    pub fn state(&self) -> Result<JsValue, JsError> {
        to_js(&state_view(&self.inner.outputs()))
    }

    /// Names of the recorded channels, `time` first.
    #[wasm_bindgen(js_name = channelNames, unchecked_return_type = "ChannelName[]")]
    pub fn channel_names(&self) -> Vec<String> {
        CHANNELS.iter().map(|c| c.name.to_string()).collect()
    }

    /// A copy of one channel's time history.
    pub fn channel(
        &self,
        #[wasm_bindgen(unchecked_param_type = "ChannelName")] name: JsValue,
    ) -> Result<Float64Array, JsError> {
        let name = string_arg(&name, "channel: name")?;
        self.inner
            .recorder()
            .channel(&name)
            .map(Float64Array::from)
            .ok_or_else(|| JsError::new(&format!("unknown channel '{name}' (see channelNames())")))
    }

    /// The time histories as CSV with NASA's header format.
    #[wasm_bindgen(js_name = toCsv)]
    pub fn to_csv(&self) -> String {
        self.inner.recorder().to_csv()
    }

    /// FNV-1a digest (16 hex digits) of every recorded value: equal digests mean
    /// bit-identical histories, across machines and runtimes.
    pub fn digest(&self) -> String {
        format!("{:016x}", self.inner.recorder().digest())
    }
}
