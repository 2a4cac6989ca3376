//! Rigid-body equations of motion on a rotating planet, and everything derived from the
//! state at output time.
//!
//! # Formulation
//! aloft integrates in the Earth-centred inertial frame (ECI, aligned with ECEF at t = 0).
//! The state is
//!
//! | slots  | symbol      | meaning                                                      |
//! |--------|-------------|--------------------------------------------------------------|
//! | 0..3   | `p_eci`     | position of the centre of mass, ECI, m                       |
//! | 3..6   | `v_eci`     | inertial velocity, ECI, m/s                                  |
//! | 6..10  | `q_eci_from_b` | attitude quaternion, scalar first (w, x, y, z)            |
//! | 10..13 | `w_b_i`     | body angular rate relative to inertial space, body axes, rad/s |
//! | 13..   |             | the vehicle's own states (integrators of its models), SI       |
//!
//! and the equations are
//!
//! ```text
//! dp/dt = v
//! dv/dt = g(p) + q ⊗ (F_b / m) ⊗ q*          gravitation + specific contact force
//! dq/dt = ½ q ⊗ (0, ω_b/i)
//! dω/dt = J⁻¹ (M_b − ω × J ω)
//! ```
//!
//! Centrifugal and Coriolis effects are not forces here: they appear when the inertial
//! state is expressed relative to the rotating planet (`p_ecef = R3(ω_e t) p_eci`,
//! `v_rel = v − ω_e × p`). Aerodynamics see the velocity relative to the air mass,
//! `v_air = v_rel − wind`, and the body rate relative to the air mass (the planet),
//! `ω_b/e = ω_b/i − C_b←i ω_e`.
//!
//! and the vehicle's states integrate the derivatives its models compute. The mass and
//! inertia are the vehicle's at each instant (constant for the NESC vehicles but case 17).
//!
//! # Vehicles whose mass changes
//! A rocket's mass, centre of mass, inertia and moment reference centre come from its
//! models at every evaluation, from the propellant states they integrate (NESC case 17).
//! The equations above are then those of a rigid body with the mass properties of the
//! instant. Left out are the terms of the variable-mass (Reynolds transport) equations
//! that no model file defines:
//! - the J̇ ω term and jet damping (the exhaust carrying angular momentum away,
//!   −ṁ (r_e − r_cm)² ω across the nozzle),
//! - the force and moment of the centre of mass moving through the structure, and the
//!   Coriolis forces of the propellant flowing inside it,
//! - a thrust that is not the model's: thrust is the propulsion model's force, as given.
//!
//! NASA's two-stage package defines none of them, and CASES.md notes that none appear
//! intended. Adding one would fly a different vehicle from the one its files describe.
//! sim06, the one NASA tool with data for case 17, flies a moment no file defines, shaped
//! like a mass-rate term but none of those above: half the burning stage's inertia rate
//! times the pitch rate relative to the air, with the rate's sign, stage 2's going on after
//! its burnout (docs/verification.md, case 17, measured from its CSV). aloft does not; a
//! diagnostic in tests/rocket.rs adds it as a model of the vehicle's own, to show that the
//! rest of the difference from sim06 is small.
//!
//! The quaternion is normalised wherever it is used, and the integrators project it back
//! to unit norm after every step.

use crate::atmosphere::{AirState, Atmosphere};
use crate::earth::{Ellipsoid, Geodetic, LocalVertical};
use crate::gravity::Gravity;
use crate::math::{euler_321, f, length, normalize, quat_rate, DMat3, DQuat, DVec3};
use crate::vehicle::{FlightCondition, Loads, Vehicle, VehicleLoads};
use crate::wind::Wind;

/// External loads and wind set between steps (by the simulation, from its API), added to the
/// vehicle's own.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Disturbance {
    /// Force on the vehicle, body axes, N.
    pub force: DVec3,
    /// Moment about the centre of mass, body axes, N·m.
    pub moment: DVec3,
    /// The wind, NED, m/s, in place of the scenario's (`None`: the scenario's).
    pub wind: Option<DVec3>,
}

/// Number of rigid-body states.
pub const N_RIGID: usize = 13;

/// The environment a vehicle flies in.
#[derive(Clone, Debug)]
pub struct Planet {
    /// Shape and rotation.
    pub shape: Ellipsoid,
    /// Gravitation.
    pub gravity: Gravity,
    /// Atmosphere.
    pub atmosphere: Atmosphere,
    /// Wind.
    pub wind: Wind,
}

/// Frame the initial body rates are given relative to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RateFrame {
    /// Relative to inertial space.
    Inertial,
    /// Relative to the planet (zero means "turning with the launch site").
    Earth,
    /// Relative to the local NED frame (zero means "holding attitude relative to the
    /// local horizon", which includes the transport rate).
    Ned,
}

/// What an initial velocity is relative to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VelocityFrame {
    /// Relative to the ground (the rotating planet).
    #[default]
    Ground,
    /// Relative to the air mass: the scenario's wind at the initial position and t = 0 is
    /// added to give the ground velocity.
    Air,
}

/// Initial conditions, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialConditions {
    /// Geodetic position.
    pub position: Geodetic,
    /// Velocity, NED, m/s, relative to `velocity_frame`.
    pub v_ned: DVec3,
    /// What `v_ned` is relative to.
    pub velocity_frame: VelocityFrame,
    /// Euler angles (yaw, pitch, roll) from NED to body, rad.
    pub euler: DVec3,
    /// Body angular rate (p, q, r), body axes, rad/s, relative to `rate_frame`.
    pub body_rate: DVec3,
    /// What `body_rate` is relative to.
    pub rate_frame: RateFrame,
}

/// The rigid-body state, unpacked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// Position, ECI, m.
    pub p_eci: DVec3,
    /// Inertial velocity, ECI, m/s.
    pub v_eci: DVec3,
    /// Attitude of the body relative to ECI: `v_eci = q_eci_from_b * v_b`.
    pub q_eci_from_b: DQuat,
    /// Body rate relative to inertial space, body axes, rad/s.
    pub w_b_i: DVec3,
}

impl RigidBody {
    /// Read from the first [`N_RIGID`] slots of a state vector.
    #[must_use]
    #[inline]
    pub fn from_slice(x: &[f64]) -> Self {
        Self {
            p_eci: DVec3::new(x[0], x[1], x[2]),
            v_eci: DVec3::new(x[3], x[4], x[5]),
            q_eci_from_b: DQuat::from_xyzw(x[7], x[8], x[9], x[6]),
            w_b_i: DVec3::new(x[10], x[11], x[12]),
        }
    }

    /// Write into the first [`N_RIGID`] slots of a state vector.
    #[inline]
    pub fn write(&self, x: &mut [f64]) {
        x[0..3].copy_from_slice(&self.p_eci.to_array());
        x[3..6].copy_from_slice(&self.v_eci.to_array());
        let q = self.q_eci_from_b;
        x[6..10].copy_from_slice(&[q.w, q.x, q.y, q.z]);
        x[10..13].copy_from_slice(&self.w_b_i.to_array());
    }

    /// The state at t = 0 for the given initial conditions (ECI = ECEF at t = 0).
    #[must_use]
    pub fn from_initial(planet: &Planet, ic: &InitialConditions) -> Self {
        let shape = &planet.shape;
        let g = ic.position;
        let p = shape.to_ecef(&g);
        let c_ecef_from_ned = Ellipsoid::c_ecef_from_ned(g.lat, g.lon);
        let v_ned = match ic.velocity_frame {
            VelocityFrame::Ground => ic.v_ned,
            VelocityFrame::Air => ic.v_ned + planet.wind.wind_ned(&g, 0.0),
        };
        let v = c_ecef_from_ned * v_ned + shape.omega_vec().cross(p);
        let c_b_from_ned = crate::math::dcm_b_from_ned(ic.euler.x, ic.euler.y, ic.euler.z);
        let c_eci_from_b = c_ecef_from_ned * c_b_from_ned.transpose();
        let q = normalize(DQuat::from_mat3(&c_eci_from_b));
        let w_b_i = match ic.rate_frame {
            RateFrame::Inertial => ic.body_rate,
            RateFrame::Earth => ic.body_rate + q.inverse() * shape.omega_vec(),
            RateFrame::Ned => {
                let w_ned_i = shape.earth_rate_ned(g.lat) + shape.transport_rate_ned(&g, v_ned);
                ic.body_rate + c_b_from_ned * w_ned_i
            }
        };
        Self {
            p_eci: p,
            v_eci: v,
            q_eci_from_b: q,
            w_b_i,
        }
    }
}

/// A vehicle in its environment: the system the integrators advance.
#[derive(Clone, Debug)]
pub struct Model {
    /// The environment.
    pub planet: Planet,
    /// The vehicle.
    pub vehicle: Box<Vehicle>,
    /// The Standard's sea-level density, for the equivalent airspeed, kg/m³: EAS is defined
    /// against this constant, not against the sea level of a dispersed atmosphere (whose
    /// denser air must show in EAS as it does in the dynamic pressure).
    rho0: f64,
    /// Scratch for the vehicle-state derivatives when only outputs are wanted.
    scratch: Vec<f64>,
    /// Derivative evaluations so far (for benchmarks).
    rhs_evals: u64,
    /// The last time `C_ecef_from_eci` was computed for, and its value.
    rotation: (f64, DMat3),
    /// External loads and wind set between steps.
    disturbance: Disturbance,
}

/// The flight condition and loads at one state, computed once and shared by the
/// derivative and the outputs.
#[derive(Clone, Copy, Debug)]
struct Evaluation {
    rb: RigidBody,
    q: DQuat,
    p_ecef: DVec3,
    c_ecef_from_eci: DMat3,
    v_rel_eci: DVec3,
    g_eci: DVec3,
    fc: FlightCondition,
    loads: VehicleLoads,
}

impl Model {
    /// Combine a planet and a vehicle.
    #[must_use]
    pub fn new(planet: Planet, vehicle: Vehicle) -> Self {
        let rho0 = crate::atmosphere::us1976(0.0).density;
        let scratch = vec![0.0; vehicle.state_count()];
        Self {
            planet,
            vehicle: Box::new(vehicle),
            rho0,
            scratch,
            rhs_evals: 0,
            rotation: (f64::NAN, DMat3::IDENTITY),
            disturbance: Disturbance::default(),
        }
    }

    /// Number of states: the rigid body's and the vehicle's.
    #[must_use]
    pub fn dim(&self) -> usize {
        N_RIGID + self.vehicle.state_count()
    }

    /// The state at t = 0 for the given initial conditions: the rigid body's, then the
    /// vehicle's own.
    #[must_use]
    pub fn initial_state(&self, ic: &InitialConditions) -> Vec<f64> {
        let mut x = vec![0.0; self.dim()];
        RigidBody::from_initial(&self.planet, ic).write(&mut x[..N_RIGID]);
        x[N_RIGID..].copy_from_slice(&self.vehicle.initial_states());
        x
    }

    /// `C_ecef_from_eci` at time `t`, computed once per distinct time (the RK4 stages share
    /// their times, and one step's last stage time is the next one's first).
    #[inline]
    fn rotation(&mut self, t: f64) -> DMat3 {
        if self.rotation.0 != t {
            self.rotation = (t, self.planet.shape.c_ecef_from_eci(t));
        }
        self.rotation.1
    }

    /// Everything the derivative and the outputs share, computing of the flight condition
    /// only what `needs` asks for ([`crate::vehicle::signals::need`] bits; the rest is NaN).
    #[inline]
    fn evaluate(&mut self, t: f64, x: &[f64], dvehicle: Option<&mut [f64]>, needs: u8) -> Evaluation {
        use crate::vehicle::signals::need;
        let rb = RigidBody::from_slice(x);
        let q = normalize(rb.q_eci_from_b);
        let c_ecef_from_eci = self.rotation(t);
        let shape = &self.planet.shape;
        let p_ecef = c_ecef_from_eci * rb.p_eci;
        // The local vertical only as far as it is needed: the latitude's and longitude's
        // sines for the NED frame (attitude, position, a wind that varies with position or
        // blows at all), the height alone for the air, nothing for a vehicle in vacuum.
        let windy = !matches!(self.planet.wind, crate::wind::Wind::Calm) || self.disturbance.wind.is_some();
        let vertical = if needs & (need::POSITION | need::ATTITUDE) != 0 || windy {
            shape.local_vertical(p_ecef)
        } else if needs & (need::DENSITY | need::AIR | need::HEIGHT) != 0 {
            LocalVertical {
                alt: shape.height(p_ecef),
                ..LocalVertical::NAN
            }
        } else {
            LocalVertical::NAN
        };
        let position = if needs & need::POSITION != 0 {
            Geodetic {
                lat: f::atan2(vertical.sin_lat, vertical.cos_lat),
                lon: f::atan2(vertical.sin_lon, vertical.cos_lon),
                alt: vertical.alt,
            }
        } else {
            Geodetic {
                alt: vertical.alt,
                ..Geodetic::NAN
            }
        };
        let omega = shape.omega_vec();
        let v_rel_eci = rb.v_eci - omega.cross(rb.p_eci);
        let wind_ned = match self.disturbance.wind {
            Some(w) => w,
            None => self.planet.wind.wind_ned_at(vertical, t),
        };
        let needs_ned = wind_ned != DVec3::ZERO || needs & need::ATTITUDE != 0;
        let c_ned_from_eci = if needs_ned {
            Ellipsoid::c_ecef_from_ned_sc(&vertical).transpose() * c_ecef_from_eci
        } else {
            DMat3::NAN
        };
        let v_air_eci = if wind_ned == DVec3::ZERO {
            v_rel_eci
        } else {
            v_rel_eci - c_ned_from_eci.transpose() * wind_ned
        };
        let q_inv = q.inverse();
        let v_air_b = q_inv * v_air_eci;
        let airspeed = length(v_air_b);
        let air = if needs & need::AIR != 0 {
            self.planet.atmosphere.air(vertical.alt)
        } else if needs & need::DENSITY != 0 {
            AirState {
                density: self.planet.atmosphere.density(vertical.alt),
                ..AirState::NAN
            }
        } else {
            AirState::NAN
        };
        let (alpha, beta) = if needs & need::ANGLES == 0 {
            (f64::NAN, f64::NAN)
        } else if airspeed > 0.0 {
            (
                f::atan2(v_air_b.z, v_air_b.x),
                f::asin((v_air_b.y / airspeed).clamp(-1.0, 1.0)),
            )
        } else {
            (0.0, 0.0)
        };
        let g_eci = self.planet.gravity.acceleration(rb.p_eci);
        let (euler, v_ned) = if needs & need::ATTITUDE != 0 {
            let c_b_from_ned = (c_ned_from_eci * DMat3::from_quat(q)).transpose();
            let (yaw, pitch, roll) = euler_321(&c_b_from_ned);
            (DVec3::new(yaw, pitch, roll), c_ned_from_eci * v_rel_eci)
        } else {
            (DVec3::NAN, DVec3::NAN)
        };
        let has_density = needs & (need::DENSITY | need::AIR) != 0;
        let fc = FlightCondition {
            time: t,
            position,
            air,
            v_air_b,
            airspeed,
            eas: if has_density {
                airspeed * f::sqrt(air.density / self.rho0)
            } else {
                f64::NAN
            },
            alpha,
            beta,
            qbar: if has_density {
                0.5 * air.density * airspeed * airspeed
            } else {
                0.0
            },
            mach: if needs & need::AIR != 0 {
                airspeed / air.speed_of_sound
            } else {
                f64::NAN
            },
            w_b_air: rb.w_b_i - q_inv * omega,
            w_b_i: rb.w_b_i,
            gravity: length(g_eci),
            euler,
            v_ned,
            v_air_b_rate_unloaded: DVec3::ZERO,
            external_force: DVec3::ZERO,
        };
        let fc = if self.vehicle.has_alpha_dot() {
            self.alpha_dot_kinematics(
                fc,
                &rb,
                q_inv,
                v_air_eci,
                v_rel_eci,
                wind_ned,
                c_ned_from_eci,
                g_eci,
                vertical,
            )
        } else {
            fc
        };
        let states = &x[N_RIGID..];
        let loads = match dvehicle {
            Some(d) => self.vehicle.evaluate(&fc, states, d),
            None => {
                let mut scratch = std::mem::take(&mut self.scratch);
                let l = self.vehicle.evaluate(&fc, states, &mut scratch);
                self.scratch = scratch;
                l
            }
        };
        Evaluation {
            rb,
            q,
            p_ecef,
            c_ecef_from_eci,
            v_rel_eci,
            g_eci,
            fc,
            loads,
        }
    }

    /// The flight condition `fc` with what α̇ terms need of the kinematics
    /// ([`FlightCondition::v_air_b_rate_unloaded`], [`FlightCondition::external_force`]).
    ///
    /// `v_air_b = C_b←i (v_i − ω_e × p − W_i)`, with `W_i` the wind in ECI, steady in the local
    /// NED frame (which turns at `ω_ned/i = ω_e + ρ`, ρ the transport rate): its rate as seen from
    /// the body is `C_b←i (a_i − ω_e × v_i − ω_ned/i × W_i) − ω_b/i × v_air_b`, and `a_i` is
    /// gravitation plus the contact forces over the mass. All of it but the contact forces is
    /// written here; the wind's own change along the path (a shear crossed, a gust) is not.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn alpha_dot_kinematics(
        &self,
        mut fc: FlightCondition,
        rb: &RigidBody,
        q_inv: DQuat,
        v_air_eci: DVec3,
        v_rel_eci: DVec3,
        wind_ned: DVec3,
        c_ned_from_eci: DMat3,
        g_eci: DVec3,
        vertical: LocalVertical,
    ) -> FlightCondition {
        let shape = &self.planet.shape;
        let omega = shape.omega_vec();
        let mut rate_eci = g_eci - omega.cross(rb.v_eci);
        if wind_ned != DVec3::ZERO {
            let c_eci_from_ned = c_ned_from_eci.transpose();
            let g = Geodetic {
                lat: f::atan2(vertical.sin_lat, vertical.cos_lat),
                lon: f::atan2(vertical.sin_lon, vertical.cos_lon),
                alt: vertical.alt,
            };
            let rho = shape.transport_rate_ned(&g, c_ned_from_eci * v_rel_eci);
            let w_ned_i = omega + c_eci_from_ned * rho;
            rate_eci -= w_ned_i.cross(v_rel_eci - v_air_eci);
        }
        fc.v_air_b_rate_unloaded = q_inv * rate_eci - rb.w_b_i.cross(fc.v_air_b);
        fc.external_force = self.disturbance.force;
        fc
    }

    /// The state derivative `dx = f(t, x)`. Allocation-free. (It takes `&mut self` because
    /// the vehicle's models evaluate into buffers of their own.)
    #[inline]
    pub fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.rhs_evals += 1;
        if !x.iter().all(|v| v.is_finite()) {
            // A stage state that is no longer finite (an earlier stage overflowed): its
            // derivative is NaN, without running the models on it (a model's search over a
            // table or a profile would be handed a NaN). The step's state is then not finite
            // and the run stops on it, with its reason.
            dx.fill(f64::NAN);
            return;
        }
        let (rigid, vehicle) = dx.split_at_mut(N_RIGID);
        let (rb, q, g_eci, total) = if let Some(loads) = self.vehicle.constant_loads() {
            // Loads that depend on nothing (a body in vacuum, or with constant thrust): no
            // flight condition to compute.
            let rb = RigidBody::from_slice(x);
            (
                rb,
                normalize(rb.q_eci_from_b),
                self.planet.gravity.acceleration(rb.p_eci),
                loads.total(),
            )
        } else {
            let needs = self.vehicle.needs();
            let e = self.evaluate(t, x, Some(vehicle), needs);
            (e.rb, e.q, e.g_eci, e.loads.total())
        };
        let total = Loads {
            force: total.force + self.disturbance.force,
            moment: total.moment + self.disturbance.moment,
        };
        let m = self.vehicle.mass();
        let a = g_eci + q * (total.force / m.mass);
        let w = rb.w_b_i;
        let j = m.inertia;
        let w_dot = self.vehicle.inertia_inverse() * (total.moment - w.cross(j * w));
        let q_dot = quat_rate(rb.q_eci_from_b, w);
        rigid[0..3].copy_from_slice(&rb.v_eci.to_array());
        rigid[3..6].copy_from_slice(&a.to_array());
        rigid[6..10].copy_from_slice(&[q_dot.w, q_dot.x, q_dot.y, q_dot.z]);
        rigid[10..13].copy_from_slice(&w_dot.to_array());
    }

    /// The external loads and wind applied.
    #[must_use]
    pub fn disturbance(&self) -> Disturbance {
        self.disturbance
    }

    /// Apply external loads (body axes, about the centre of mass) and a wind in place of the
    /// planet's.
    pub fn set_disturbance(&mut self, d: Disturbance) {
        self.disturbance = d;
    }

    /// Derivative evaluations so far.
    #[must_use]
    pub fn rhs_evals(&self) -> u64 {
        self.rhs_evals
    }

    /// Whether the vehicle uses the air (its loads or its models read it): only then does a
    /// state below the atmosphere's lower limit stop the simulation.
    #[must_use]
    #[inline]
    pub fn breathes(&self) -> bool {
        use crate::vehicle::signals::need;
        self.vehicle.needs() & (need::DENSITY | need::AIR) != 0
    }

    /// Geodetic altitude (m) of state `x` at time `t` (the Earth's rotation at `t` is
    /// kept for the derivative that usually follows at the same time).
    #[must_use]
    pub fn altitude(&mut self, t: f64, x: &[f64]) -> f64 {
        let p_eci = DVec3::new(x[0], x[1], x[2]);
        let c = self.rotation(t);
        self.planet.shape.height(c * p_eci)
    }

    /// A lower bound of the geodetic altitude (m) of state `x` that is exact on a round
    /// planet: the distance from the centre less the equatorial radius (the ellipsoid lies
    /// inside its equatorial sphere, so a point outside that sphere is at least this high).
    /// One square root, for screening stop conditions far from their threshold.
    #[must_use]
    #[inline]
    pub fn altitude_lower_bound(&self, x: &[f64]) -> f64 {
        f::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - self.planet.shape.a
    }

    /// The flight condition the vehicle's models see at state `x` and time `t`.
    #[must_use]
    pub fn flight_condition(&mut self, t: f64, x: &[f64]) -> FlightCondition {
        self.evaluate(t, x, None, crate::vehicle::signals::need::ALL).fc
    }

    /// Restore invariants after a step: unit quaternion.
    #[inline]
    pub fn project(&self, x: &mut [f64]) {
        let n = f::sqrt(quaternion_norm_squared(x));
        for v in &mut x[6..10] {
            *v /= n;
        }
    }

    /// Whether the quaternion's norm has drifted far enough (|‖q‖² − 1| > 1e-12) to be
    /// worth projecting at the cost of a derivative (the derivative normalises it anyway).
    #[must_use]
    #[inline]
    pub fn needs_projection(&self, x: &[f64]) -> bool {
        (quaternion_norm_squared(x) - 1.0).abs() > 1e-12
    }

    /// The fixed part of the observation ([`crate::sim::OBSERVATION`], in its order) at state
    /// `x` and time `t`, into `out` (length at least 18): computed directly, without the
    /// vehicle's models.
    pub fn observe(&mut self, t: f64, x: &[f64], out: &mut [f64]) {
        let rb = RigidBody::from_slice(x);
        let q = normalize(rb.q_eci_from_b);
        let c_ecef_from_eci = self.rotation(t);
        let shape = &self.planet.shape;
        let vertical = shape.local_vertical(c_ecef_from_eci * rb.p_eci);
        let c_ned_from_eci = Ellipsoid::c_ecef_from_ned_sc(&vertical).transpose() * c_ecef_from_eci;
        let omega = shape.omega_vec();
        let v_rel_eci = rb.v_eci - omega.cross(rb.p_eci);
        let v_ned = c_ned_from_eci * v_rel_eci;
        let c_b_from_ned = (c_ned_from_eci * DMat3::from_quat(q)).transpose();
        let (yaw, pitch, roll) = euler_321(&c_b_from_ned);
        let q_inv = q.inverse();
        let w_b_e = rb.w_b_i - q_inv * omega;
        let wind_ned = match self.disturbance.wind {
            Some(w) => w,
            None => self.planet.wind.wind_ned_at(vertical, t),
        };
        let v_air_b = c_b_from_ned * (v_ned - wind_ned);
        let airspeed = length(v_air_b);
        let (alpha, beta) = if airspeed > 0.0 {
            (
                f::atan2(v_air_b.z, v_air_b.x),
                f::asin((v_air_b.y / airspeed).clamp(-1.0, 1.0)),
            )
        } else {
            (0.0, 0.0)
        };
        let air = self.planet.atmosphere.air(vertical.alt);
        let values = [
            t,
            f::atan2(vertical.sin_lat, vertical.cos_lat),
            f::atan2(vertical.sin_lon, vertical.cos_lon),
            vertical.alt,
            v_ned.x,
            v_ned.y,
            v_ned.z,
            roll,
            pitch,
            yaw,
            w_b_e.x,
            w_b_e.y,
            w_b_e.z,
            airspeed,
            alpha,
            beta,
            airspeed / air.speed_of_sound,
            0.5 * air.density * airspeed * airspeed,
        ];
        out[..values.len()].copy_from_slice(&values);
    }

    /// Everything derived from the state at time `t` (the vehicle's models are evaluated
    /// there too, so its signals can be read afterwards).
    #[must_use]
    pub fn outputs(&mut self, t: f64, x: &[f64]) -> Outputs {
        self.outputs_with(t, x, crate::vehicle::signals::need::ALL)
    }

    /// The outputs a recorder of channels needing `needs` reads ([`crate::channels::ChannelDef::needs`]):
    /// with [`need::ALL`](crate::vehicle::signals::need::ALL) everything, as [`Model::outputs`];
    /// with less, the state, the Earth-fixed position, gravity, airspeed and the loads (the
    /// vehicle always gets what it needs), the rest `NaN`. What is computed is computed as
    /// with everything, bit for bit.
    pub fn outputs_with(&mut self, t: f64, x: &[f64], needs: u8) -> Outputs {
        use crate::vehicle::signals::need;
        if needs & !need::EARTH_FIXED == 0 {
            return self.state_outputs(t, x, needs & need::EARTH_FIXED != 0);
        }
        let all = needs & need::ALL == need::ALL;
        let e = self.evaluate(t, x, None, if all { need::ALL } else { self.vehicle.needs() });
        let shape = &self.planet.shape;
        let g = if all { e.fc.position } else { Geodetic::NAN };
        let (v_ned, yaw, pitch, roll) = if all {
            let c_ned_from_eci = Ellipsoid::c_ecef_from_ned(g.lat, g.lon).transpose() * e.c_ecef_from_eci;
            let v_ned = c_ned_from_eci * e.v_rel_eci;
            let c_b_from_ned = (c_ned_from_eci * DMat3::from_quat(e.q)).transpose();
            let (yaw, pitch, roll) = euler_321(&c_b_from_ned);
            (v_ned, yaw, pitch, roll)
        } else {
            (DVec3::NAN, f64::NAN, f64::NAN, f64::NAN)
        };
        let w_b_e = e.fc.w_b_air;
        let nan_unless = |v: f64| if all { v } else { f64::NAN };
        Outputs {
            time: t,
            p_eci: e.rb.p_eci,
            v_eci: e.rb.v_eci,
            q_eci_from_b: e.q,
            p_ecef: e.p_ecef,
            position: g,
            v_ned,
            euler: DVec3::new(yaw, pitch, roll),
            w_b_i: e.rb.w_b_i,
            w_b_e,
            gravity: e.fc.gravity,
            air: if all { e.fc.air } else { AirState::NAN },
            airspeed: e.fc.airspeed,
            eas: nan_unless(e.fc.eas),
            alpha: nan_unless(e.fc.alpha),
            beta: nan_unless(e.fc.beta),
            mach: nan_unless(e.fc.mach),
            qbar: nan_unless(e.fc.qbar),
            aero: e.loads.aero,
            thrust: e.loads.thrust,
            specific_energy: 0.5 * e.v_rel_eci.length_squared() + self.planet.gravity.potential(e.rb.p_eci)
                - 0.5 * shape.omega_vec().cross(e.rb.p_eci).length_squared(),
        }
    }
}

impl Model {
    /// The outputs of the state alone (no vehicle evaluation, no flight condition, no
    /// gravity, no rate relative to the Earth; the Earth-fixed position if asked): what [`Model::evaluate`] computes first,
    /// by the same expressions, the rest `NaN`.
    fn state_outputs(&mut self, t: f64, x: &[f64], earth_fixed: bool) -> Outputs {
        let rb = RigidBody::from_slice(x);
        let q = normalize(rb.q_eci_from_b);
        let p_ecef = if earth_fixed {
            self.rotation(t) * rb.p_eci
        } else {
            DVec3::NAN
        };

        let nan = Geodetic::NAN;
        let no_loads = crate::vehicle::Loads {
            force: DVec3::NAN,
            moment: DVec3::NAN,
        };
        Outputs {
            time: t,
            p_eci: rb.p_eci,
            v_eci: rb.v_eci,
            q_eci_from_b: q,
            p_ecef,
            position: nan,
            v_ned: DVec3::NAN,
            euler: DVec3::NAN,
            w_b_i: rb.w_b_i,
            w_b_e: DVec3::NAN,
            gravity: f64::NAN,
            air: AirState::NAN,
            airspeed: f64::NAN,
            eas: f64::NAN,
            alpha: f64::NAN,
            beta: f64::NAN,
            mach: f64::NAN,
            qbar: f64::NAN,
            aero: no_loads,
            thrust: no_loads,
            specific_energy: f64::NAN,
        }
    }
}

#[inline]
fn quaternion_norm_squared(x: &[f64]) -> f64 {
    x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]
}

/// Quantities derived from the state at one instant. SI units, radians.
#[derive(Clone, Copy, Debug)]
pub struct Outputs {
    /// Time, s.
    pub time: f64,
    /// Position, ECI, m.
    pub p_eci: DVec3,
    /// Inertial velocity, ECI, m/s.
    pub v_eci: DVec3,
    /// Attitude relative to ECI (unit quaternion).
    pub q_eci_from_b: DQuat,
    /// Position, ECEF, m.
    pub p_ecef: DVec3,
    /// Geodetic position.
    pub position: Geodetic,
    /// Velocity relative to the planet, local NED, m/s.
    pub v_ned: DVec3,
    /// Euler angles (yaw, pitch, roll) relative to local NED, rad.
    pub euler: DVec3,
    /// Body rate relative to inertial space, body axes, rad/s.
    pub w_b_i: DVec3,
    /// Body rate relative to the planet, body axes, rad/s.
    pub w_b_e: DVec3,
    /// Magnitude of the gravitation (no centrifugal term), m/s².
    pub gravity: f64,
    /// Air state.
    pub air: AirState,
    /// True airspeed, m/s.
    pub airspeed: f64,
    /// Equivalent airspeed, m/s.
    pub eas: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Sideslip, rad.
    pub beta: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar: f64,
    /// Aerodynamic loads (body axes, about the centre of mass).
    pub aero: Loads,
    /// Propulsion loads (body axes, about the centre of mass).
    pub thrust: Loads,
    /// Mechanical energy per unit mass in the rotating frame (the Jacobi integral):
    /// ½|v_rel|² + U_gravitation − ½|ω × r|², J/kg. Constant for a dragless body.
    pub specific_energy: f64,
}
