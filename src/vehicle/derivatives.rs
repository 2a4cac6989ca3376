//! An aircraft from its stability and control derivatives: the textbook form (Etkin; Stevens
//! and Lewis; Nelson), written in a scenario (`vehicle.aero.model = "derivatives"`).
//!
//! Each coefficient is a sum of terms, a derivative times a variable:
//!
//! ```text
//! CL = CL0 + CLα α + CLα2 α² + CLβ β + CLp p̂ + CLq q̂ + CLr r̂ + CLα̇ α̇ĉ + Σ CLδ δ   (CY, Cl, Cm, Cn)
//! CD = the same terms + K CL²                                              (a drag polar, or CD(α))
//! ```
//!
//! with α and β the angles of attack and sideslip (rad), p̂ = p b/2V, q̂ = q c̄/2V,
//! r̂ = r b/2V the rates relative to the air made non-dimensional, and δ each named control
//! (elevator, aileron, rudder, flaps, ...; derivatives per radian of deflection). Lift, drag
//! and side force act in wind axes (lift perpendicular to the air-relative velocity in the
//! body x–z plane, drag along −V, side force along the wind y axis), as for
//! [`super::ConstantAero`], or in stability axes ([`ForceAxes`]: the textbooks' stability
//! derivatives); the moments in body axes about the moment reference centre.
//!
//! The controls are vehicle inputs in degrees, with the limits the scenario gives (refused
//! beyond them, as a DAVE-ML input's range), and so is the throttle of the optional thrust
//! model: `T = T_max · throttle · (ρ/ρ₀)^n` along a body-axis line of action through a point
//! given relative to the centre of mass (its moment `r × F`). A DAVE-ML model that reads an
//! input of the same name shares it (an engine reading `throttle`), and a DAVE-ML engine can
//! give the thrust while the derivatives give the aerodynamics.
//!
//! # α̇
//!
//! A term in `alpha_dot` multiplies α̇ĉ = α̇ c̄/2V (CLα̇, Cmα̇ as Nelson and Etkin give them: the
//! lag of the downwash at the tail). α̇ is the state's own derivative, and the loads are part
//! of it: α̇ = (u ẇ − w u̇)/(u² + w²) of the body-axis velocity relative to the air, whose
//! rate is gravitation, the rotations (of the body, the planet, and the local frame the wind is
//! steady in) and the contact forces over the mass, these loads among them. An algebraic loop,
//! solved exactly inside each evaluation of the equations of motion, never with an α̇ of an
//! earlier step (that would make a result depend on the steps before it, and a snapshot
//! restored mid-flight fly differently):
//!
//! - α̇ depends on the forces alone (not the moments), through their component along
//!   `z_w = (−w, 0, u)/√(u²+w²)`, −z of the wind axes: `α̇ = z_w · (a₀ + F/m)/√(u²+w²)`,
//!   with `a₀` the rate without contact forces
//!   ([`FlightCondition::v_air_b_rate_unloaded`](super::FlightCondition::v_air_b_rate_unloaded)).
//! - Of the loads, only these terms depend on α̇, and along `z_w` only the lift: the drag and
//!   side force act along the other two wind axes, or along body y and −V in the plane of
//!   symmetry in stability axes, both perpendicular to `z_w` (the drag polar's `K CL²`,
//!   quadratic in α̇ through CL, is drag). So `z_w · F` is affine in α̇, and with `F₀` every contact force at
//!   α̇ = 0 (the vehicle's other models, the thrust and the external force included) and
//!   `L = q̄ S CLα̇ c̄/2V` the lift per unit α̇,
//!   `α̇ = α̇₀ / (1 + L/(m √(u²+w²)))`, `α̇₀ = (u ẇ₀ − w u̇₀)/(u² + w²)` of `a₀ + F₀/m`.
//! - The loads are then evaluated at that α̇: the acceleration they give has that α̇, to
//!   rounding (`tests/derivatives.rs` checks it against the state's derivative, and a unit
//!   test against a fixed-point iteration of the same equations).
//!
//! Where: the vehicle's evaluation ([`super::Vehicle::evaluate`]) solves it, the one place that
//! has every contact force at α̇ = 0 (its other models' and thrust) and the mass of the
//! instant; the equations of motion ([`crate::dynamics::Model`]) give it `a₀` and the external
//! force in the flight condition, from the state alone. Every user of the loads (the
//! derivative, the recorded outputs, the trim, the linear model) goes through both, so all see
//! the same α̇.
//!
//! The trim and the linear model take the same derivative, so they see the α̇ terms as the
//! flight does (the A matrix gets Mα̇ through the loop, as the textbooks' does). Refused, as
//! a run's error naming them ([`super::Vehicle::fault`]): an α̇ where the airspeed in the plane
//! of symmetry is below `min_airspeed` (at rest, or flying sideways: α̇ is undefined), and a
//! denominator `1 + L/(m √(u²+w²))` below √ε (none at zero; a CLα̇ so negative that its lift
//! takes away all of the mass's inertia). Not modelled: β̇ terms (refused as an unknown
//! variable), and the wind's own change along the path (a shear crossed, a gust) in α̇.

use super::{FlightCondition, Loads};
use crate::math::{f, DVec3};

/// A named control: a vehicle input in degrees, within `min`..`max` (degrees).
#[derive(Clone, Debug, PartialEq)]
pub struct Control {
    /// Its name (the vehicle input's).
    pub name: String,
    /// Lowest deflection, deg.
    pub min: f64,
    /// Highest deflection, deg.
    pub max: f64,
    /// Deflection at the start, deg.
    pub initial: f64,
}

/// One coefficient as a sum of derivatives times variables (per radian, and per radian of
/// each control).
#[derive(Clone, Debug, Default, PartialEq)]
#[allow(missing_docs)]
pub struct Terms {
    pub constant: f64,
    pub alpha: f64,
    pub alpha2: f64,
    pub beta: f64,
    pub p: f64,
    pub q: f64,
    pub r: f64,
    /// Per α̇ĉ = α̇ c̄/2V (CLα̇, Cmα̇, ...).
    pub alpha_dot: f64,
    /// By control, in the order of [`DerivativeAero::controls`].
    pub controls: Vec<f64>,
    /// The drag polar's K (of K CL²); zero for every other coefficient.
    pub cl2: f64,
}

impl Terms {
    fn eval(&self, x: &Variables, deflections: &[f64]) -> f64 {
        let mut c = self.constant
            + self.alpha * x.alpha
            + self.alpha2 * x.alpha * x.alpha
            + self.beta * x.beta
            + self.p * x.p
            + self.q * x.q
            + self.r * x.r
            + self.alpha_dot * x.alpha_dot;
        for (k, d) in self.controls.iter().zip(deflections) {
            c += k * d;
        }
        c
    }
}

/// The variables the terms multiply.
struct Variables {
    alpha: f64,
    beta: f64,
    p: f64,
    q: f64,
    r: f64,
    /// α̇ĉ = α̇ c̄/2V.
    alpha_dot: f64,
}

/// Thrust `T_max · throttle · (ρ/ρ₀)^n` along `direction` (body axes, unit) through
/// `position` (relative to the centre of mass, body axes).
#[derive(Clone, Debug, PartialEq)]
pub struct Thrust {
    /// Thrust at full throttle at sea-level density, N.
    pub max: f64,
    /// The density lapse exponent n (0: none).
    pub density_exponent: f64,
    /// The line of action, body axes (a unit vector).
    pub direction: DVec3,
    /// A point of the line of action relative to the centre of mass, body axes, m.
    pub position: DVec3,
    /// The vehicle input that is the throttle (0 to 1).
    pub throttle: String,
}

/// Aerodynamics from stability and control derivatives, and an optional thrust model.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivativeAero {
    /// Reference area S, m².
    pub area: f64,
    /// Span b, m.
    pub span: f64,
    /// Mean aerodynamic chord c̄, m.
    pub chord: f64,
    /// Lower bound on V in the non-dimensional rates, m/s.
    pub min_airspeed: f64,
    /// The named controls.
    pub controls: Vec<Control>,
    /// CL, CD, CY, Cl, Cm, Cn.
    pub coefficients: [Terms; 6],
    /// Thrust, if this model gives it.
    pub thrust: Option<Thrust>,
    /// The axes lift, drag and side force act along.
    pub force_axes: ForceAxes,
}

/// The axes a derivative model's lift, drag and side force act along (its moments are in
/// body axes either way).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ForceAxes {
    /// Wind axes: drag along −V, side force along the wind y axis, lift perpendicular to V in
    /// the plane of symmetry. A sideslip turns the drag sideways, so the body-axis side force
    /// per β is (CYβ − CD) q̄S.
    #[default]
    Wind,
    /// Stability axes, as textbook stability derivatives are given (Nelson, Etkin): drag
    /// along −V projected into the plane of symmetry, side force along body y, lift
    /// perpendicular to both. The body-axis side force per β is CYβ q̄S.
    Stability,
}

/// Below this, the loop of the α̇ terms is refused: the solution divides by
/// `1 + lift_per_rate / (m √(u²+w²))`, whose relative rounding (ε over it) would exceed √ε,
/// half the digits, and at zero or below there is no solution or one with a negative
/// effective mass.
const ALPHA_DOT_MIN_DENOMINATOR: f64 = 1.490_116_119_384_765_6e-8;

/// Why the α̇ of the loop could not be had.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AlphaDotFault {
    /// The airspeed in the plane of symmetry, m/s, is below `min_airspeed`.
    NoPlane { speed: f64 },
    /// The loop's denominator.
    NoSolution { denominator: f64 },
}

impl AlphaDotFault {
    /// What went wrong, for a run's error.
    pub(crate) fn describe(&self) -> String {
        match self {
            Self::NoPlane { speed } => format!(
                "vehicle.aero's alpha_dot terms: α̇ = (u·ẇ − w·u̇)/(u² + w²) is undefined where the airspeed in the \
                 plane of symmetry, √(u² + w²) = {} m/s, is below min_airspeed (at zero airspeed, or flying sideways)",
                crate::units::show(*speed)
            ),
            Self::NoSolution { denominator } => format!(
                "vehicle.aero's alpha_dot terms: the loop α̇ → loads → α̇ has no solution: its denominator \
                 1 + q̄ S CLα̇ c̄ / (2 V m √(u² + w²)) is {} (the lift of CL.alpha_dot takes away all of the mass's \
                 inertia; no aircraft's CL.alpha_dot is so negative)",
                crate::units::show(*denominator)
            ),
        }
    }
}

/// Where a [`DerivativeAero`]'s controls and throttle are among the vehicle's inputs, and the
/// factor from each input's unit to the model's (deg for controls, 1 for the throttle).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Wiring {
    pub controls: Vec<(usize, f64)>,
    pub throttle: Option<(usize, f64)>,
    /// The sea-level density of the lapse, kg/m³.
    pub rho0: f64,
}

impl DerivativeAero {
    /// Whether some coefficient has an α̇ term.
    #[must_use]
    pub fn has_alpha_dot(&self) -> bool {
        self.coefficients.iter().any(|t| t.alpha_dot != 0.0)
    }

    /// The α̇ (rad/s) that solves the loop of the α̇ terms exactly (see the module's *α̇*),
    /// at flight condition `fc`, for a vehicle of mass `mass` on which every force but this
    /// model's α̇ terms totals `force` (body axes, N: the loads at α̇ = 0, the external force
    /// included).
    ///
    /// # Errors
    /// Where α̇ is undefined (the airspeed in the plane of symmetry below `min_airspeed`)
    /// or the loop has no solution (the α̇ lift takes away all of the mass's inertia). A state
    /// or load that is not finite gives a NaN α̇, not an error: the fault is where it came from.
    pub(crate) fn alpha_dot(
        &self,
        fc: &FlightCondition,
        force: DVec3,
        mass: f64,
    ) -> Result<f64, AlphaDotFault> {
        let v = fc.v_air_b;
        let plane = v.x * v.x + v.z * v.z;
        if plane < self.min_airspeed * self.min_airspeed {
            return Err(AlphaDotFault::NoPlane {
                speed: f::sqrt(plane),
            });
        }
        let a = fc.v_air_b_rate_unloaded + force / mass;
        // α̇ = (u ẇ − w u̇)/(u² + w²) at α̇ = 0 of the terms: the loads' own part is affine.
        let unloaded = (v.x * a.z - v.z * a.x) / plane;
        // The terms' lift per α̇ (along −z of the wind axes, which is (−w, 0, u)/√(u²+w²));
        // their drag and side force are perpendicular to it and do not change α̇.
        let lift_per_rate = fc.qbar * self.area * self.coefficients[0].alpha_dot * self.chord
            / (2.0 * fc.airspeed.max(self.min_airspeed));
        let denominator = 1.0 + lift_per_rate / (mass * f::sqrt(plane));
        if denominator <= ALPHA_DOT_MIN_DENOMINATOR {
            return Err(AlphaDotFault::NoSolution { denominator });
        }
        Ok(unloaded / denominator)
    }

    /// The aerodynamic loads about the moment reference centre and the thrust loads about
    /// the centre of mass, with the vehicle's inputs `inputs` wired by `w` and the α̇ terms
    /// at `alpha_dot` (rad/s). Allocation-free.
    pub(crate) fn loads(
        &self,
        fc: &FlightCondition,
        inputs: &[f64],
        w: &Wiring,
        alpha_dot: f64,
    ) -> (Loads, Loads) {
        let v = fc.airspeed.max(self.min_airspeed);
        let wr = fc.w_b_air;
        let x = Variables {
            alpha: fc.alpha,
            beta: fc.beta,
            p: wr.x * self.span / (2.0 * v),
            q: wr.y * self.chord / (2.0 * v),
            r: wr.z * self.span / (2.0 * v),
            alpha_dot: alpha_dot * self.chord / (2.0 * v),
        };
        let mut d = [0.0; 8];
        let deflection = |k: usize| {
            let (i, scale) = w.controls[k];
            inputs[i] * scale * crate::units::DEG
        };
        let n = self.controls.len();
        let c: [f64; 6] = if n <= d.len() {
            for (k, slot) in d.iter_mut().enumerate().take(n) {
                *slot = deflection(k);
            }
            std::array::from_fn(|j| self.coefficients[j].eval(&x, &d[..n]))
        } else {
            std::array::from_fn(|j| {
                let t = &self.coefficients[j];
                let base = t.eval(&x, &[]);
                (0..n).fold(base, |s, k| s + t.controls[k] * deflection(k))
            })
        };
        let cl = c[0];
        let cd = c[1] + self.coefficients[1].cl2 * cl * cl;
        let qs = fc.qbar * self.area;
        // The stability axes are the wind axes at zero sideslip.
        let beta = match self.force_axes {
            ForceAxes::Wind => fc.beta,
            ForceAxes::Stability => 0.0,
        };
        let force = super::wind_axes_force(fc.alpha, beta, qs * cd, qs * c[2], qs * cl);
        let moment = DVec3::new(
            qs * self.span * c[3],
            qs * self.chord * c[4],
            qs * self.span * c[5],
        );
        let thrust = match (&self.thrust, w.throttle) {
            (Some(t), Some((i, scale))) => {
                let lapse = if t.density_exponent == 0.0 {
                    1.0
                } else {
                    f::pow(fc.air.density / w.rho0, t.density_exponent)
                };
                let fv = t.direction * (t.max * inputs[i] * scale * lapse);
                Loads {
                    force: fv,
                    moment: t.position.cross(fv),
                }
            }
            _ => Loads::default(),
        };
        (Loads { force, moment }, thrust)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> DerivativeAero {
        let lift = Terms {
            constant: 0.4,
            alpha: 5.0,
            q: 4.0,
            controls: vec![0.3, 0.0],
            ..Terms::default()
        };
        DerivativeAero {
            area: 10.0,
            span: 10.0,
            chord: 1.0,
            min_airspeed: 1e-6,
            controls: vec![
                Control {
                    name: "elevator".into(),
                    min: -20.0,
                    max: 20.0,
                    initial: 0.0,
                },
                Control {
                    name: "aileron".into(),
                    min: -20.0,
                    max: 20.0,
                    initial: 0.0,
                },
            ],
            coefficients: [
                lift,
                Terms {
                    constant: 0.02,
                    cl2: 0.05,
                    ..Terms::default()
                },
                Terms {
                    beta: -0.5,
                    controls: vec![0.0, 0.0],
                    ..Terms::default()
                },
                Terms {
                    p: -0.4,
                    controls: vec![0.0, -0.1],
                    ..Terms::default()
                },
                Terms {
                    alpha: -1.0,
                    controls: vec![-1.2, 0.0],
                    ..Terms::default()
                },
                Terms::default(),
            ],
            thrust: Some(Thrust {
                max: 1000.0,
                density_exponent: 1.0,
                direction: DVec3::X,
                position: DVec3::new(0.0, 0.0, 0.5),
                throttle: "throttle".into(),
            }),
            force_axes: ForceAxes::Wind,
        }
    }

    #[test]
    fn each_term_is_its_derivative_times_its_variable() {
        let m = model();
        let w = wiring();
        // Level, α = 0: lift straight up (−z), drag along −x.
        let fc = FlightCondition {
            airspeed: 50.0,
            qbar: 1000.0,
            w_b_air: DVec3::new(0.0, 0.1, 0.0),
            air: crate::atmosphere::AirState {
                density: 0.6,
                ..Default::default()
            },
            ..Default::default()
        };
        let (aero, thrust) = m.loads(&fc, &[2.0, 0.0, 0.5], &w, 0.0);
        let qhat = 0.1 * 1.0 / 100.0;
        let cl = 0.4 + 4.0 * qhat + 0.3 * 2.0 * crate::units::DEG;
        let cd = 0.02 + 0.05 * cl * cl;
        let qs = 1000.0 * 10.0;
        assert!((aero.force.z + qs * cl).abs() < 1e-9, "{:?}", aero.force);
        assert!((aero.force.x + qs * cd).abs() < 1e-9, "{:?}", aero.force);
        let cm = -1.2 * 2.0 * crate::units::DEG;
        assert!((aero.moment.y - qs * 1.0 * cm).abs() < 1e-9);
        // Half throttle at half the sea-level density, n = 1: a quarter of the maximum, 0.5 m
        // below the centre of mass: a nose-up moment r × F = (0, 0.5·250, 0).
        assert!((thrust.force - DVec3::new(250.0, 0.0, 0.0)).length() < 1e-12);
        assert!((thrust.moment - DVec3::new(0.0, 125.0, 0.0)).length() < 1e-12);
    }

    /// The vehicle inputs [`model`]'s two controls and throttle read: inputs 0, 1 and 2, in
    /// the units they are declared in, at sea-level density 1.2 kg/m³.
    fn wiring() -> Wiring {
        Wiring {
            controls: vec![(0, 1.0), (1, 1.0)],
            throttle: Some((2, 1.0)),
            rho0: 1.2,
        }
    }

    /// Deflections of 3 and −2 deg, and 70 % throttle.
    const INPUTS: [f64; 3] = [3.0, -2.0, 0.7];

    /// The model with α̇ terms in every force (the drag's through CL too, by a polar) and in
    /// the pitching moment.
    fn with_alpha_dot(cl_alpha_dot: f64) -> DerivativeAero {
        let mut m = model();
        m.coefficients[0].alpha_dot = cl_alpha_dot;
        m.coefficients[1].alpha_dot = 0.3;
        m.coefficients[2].alpha_dot = -0.2;
        m.coefficients[4].alpha_dot = -4.0;
        m
    }

    /// A flight at 40 m/s, α 8°, β 5°, pitching up, with the rate of the velocity relative to
    /// the air that gravitation and the rotations give.
    fn flight() -> FlightCondition {
        let (alpha, beta, speed) = (8_f64.to_radians(), 5_f64.to_radians(), 40.0);
        let v_air_b = DVec3::new(
            speed * alpha.cos() * beta.cos(),
            speed * beta.sin(),
            speed * alpha.sin() * beta.cos(),
        );
        FlightCondition {
            airspeed: speed,
            alpha,
            beta,
            v_air_b,
            qbar: 0.5 * 1.2 * speed * speed,
            w_b_air: DVec3::new(0.1, 0.3, -0.05),
            v_air_b_rate_unloaded: DVec3::new(0.4, -0.3, 9.6),
            external_force: DVec3::new(0.0, 50.0, 0.0),
            air: crate::atmosphere::AirState {
                density: 1.2,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    #[test]
    fn in_stability_axes_the_side_force_is_along_body_y_and_the_drag_along_v_in_the_plane_of_symmetry() {
        let (w, inputs) = (wiring(), INPUTS);
        let fc = flight();
        let mut m = model();
        m.coefficients[2].beta = -0.6;
        let (wind, _) = m.loads(&fc, &inputs, &w, 0.0);
        m.force_axes = ForceAxes::Stability;
        let (stab, _) = m.loads(&fc, &inputs, &w, 0.0);
        // The same coefficients, in the axes each names.
        let qs = fc.qbar * m.area;
        let cl = stab.force.dot(DVec3::new(fc.alpha.sin(), 0.0, -fc.alpha.cos())) / qs;
        let cd = -stab.force.dot(DVec3::new(fc.alpha.cos(), 0.0, fc.alpha.sin())) / qs;
        let cy = stab.force.y / qs;
        let (sa, ca, sb, cb) = (fc.alpha.sin(), fc.alpha.cos(), fc.beta.sin(), fc.beta.cos());
        let x_w = DVec3::new(ca * cb, sb, sa * cb);
        let y_w = DVec3::new(-ca * sb, cb, -sa * sb);
        let z_w = DVec3::new(-sa, 0.0, ca);
        assert!((-wind.force.dot(x_w) / qs - cd).abs() < 1e-12, "the same drag");
        assert!(
            (wind.force.dot(y_w) / qs - cy).abs() < 1e-12,
            "the same side force"
        );
        assert!((-wind.force.dot(z_w) / qs - cl).abs() < 1e-12, "the same lift");
        // In wind axes the sideslip turns the drag sideways: body y gets −CD sin β of it.
        assert!((wind.force.y / qs - (cy * cb - cd * sb)).abs() < 1e-12);
        assert!((stab.force.y - wind.force.y).abs() > 0.01 * qs * cd * sb);
        // The moments are body-axis in both.
        assert_eq!(stab.moment, wind.moment);
        // At zero sideslip the two are one, bit for bit.
        let level = FlightCondition {
            beta: 0.0,
            v_air_b: DVec3::new(fc.v_air_b.x, 0.0, fc.v_air_b.z),
            ..fc
        };
        let (s0, _) = m.loads(&level, &inputs, &w, 0.0);
        m.force_axes = ForceAxes::Wind;
        let (w0, _) = m.loads(&level, &inputs, &w, 0.0);
        assert_eq!(s0, w0);
    }

    #[test]
    fn the_alpha_dot_loop_solution_is_the_fixed_point_of_the_same_equations() {
        // In both force axes: the drag and side force are perpendicular to −z of the wind axes
        // in each, so the loop is the same linear equation.
        for axes in [ForceAxes::Wind, ForceAxes::Stability] {
            alpha_dot_loop_is_solved_exactly(axes);
        }
    }

    fn alpha_dot_loop_is_solved_exactly(axes: ForceAxes) {
        let model = || DerivativeAero {
            force_axes: axes,
            ..with_alpha_dot(2.5)
        };
        let (w, inputs) = (wiring(), INPUTS);
        let fc = flight();
        let mass = 150.0;
        // Every other contact force: some other model's, and the external one.
        let other = DVec3::new(120.0, -40.0, -300.0) + fc.external_force;
        let v = fc.v_air_b;
        // α̇ of the motion the loads at α̇ give: α̇ = (u ẇ − w u̇)/(u² + w²).
        let motion = |alpha_dot: f64| {
            let (l, t) = model().loads(&fc, &inputs, &w, alpha_dot);
            let a = fc.v_air_b_rate_unloaded + (other + l.force + t.force) / mass;
            (v.x * a.z - v.z * a.x) / (v.x * v.x + v.z * v.z)
        };
        let m = model();
        let (l0, t0) = m.loads(&fc, &inputs, &w, 0.0);
        let exact = m.alpha_dot(&fc, other + l0.force + t0.force, mass).unwrap();
        // Brute force: iterate α̇ ← motion(α̇) from 0. The map contracts by
        // L/(m√(u²+w²)) ≈ 0.04 here, so 40 iterations leave (0.04)^40 of the start: none.
        let mut x = 0.0;
        for _ in 0..40 {
            x = motion(x);
        }
        assert!(exact.abs() > 0.1, "a loop worth solving: α̇ = {exact}");
        assert!((x - exact).abs() <= 1e-14 * exact.abs(), "{x} against {exact}");
        // And the loads at that α̇ give it back (to rounding).
        assert!((motion(exact) - exact).abs() <= 1e-14 * exact.abs());
        // The terms count: without them, another α̇.
        assert!((motion(0.0) - exact).abs() > 1e-3 * exact.abs());
    }

    #[test]
    fn an_alpha_dot_without_a_solution_or_an_airspeed_is_refused() {
        let fc = flight();
        let mass = 150.0;
        // The lift per α̇ is q̄ S CLα̇ c̄/2V, the loop's denominator 1 + that/(m √(u²+w²)):
        // zero at this CLα̇.
        let plane = (fc.v_air_b.x.powi(2) + fc.v_air_b.z.powi(2)).sqrt();
        let zero = -mass * plane * 2.0 * fc.airspeed / (fc.qbar * 10.0 * 1.0);
        for cl in [zero, 2.0 * zero] {
            let e = with_alpha_dot(cl).alpha_dot(&fc, DVec3::ZERO, mass).unwrap_err();
            assert!(matches!(e, AlphaDotFault::NoSolution { .. }), "{e:?}");
            assert!(
                e.describe().contains("the loop α̇ → loads → α̇ has no solution"),
                "{}",
                e.describe()
            );
        }
        // Half of it is a loop with a solution.
        assert!(with_alpha_dot(0.5 * zero)
            .alpha_dot(&fc, DVec3::ZERO, mass)
            .is_ok());
        // No airspeed in the plane of symmetry: at rest, or flying sideways.
        for v_air_b in [DVec3::ZERO, DVec3::new(0.0, 30.0, 0.0)] {
            let still = FlightCondition { v_air_b, ..fc };
            let e = with_alpha_dot(2.5)
                .alpha_dot(&still, DVec3::ZERO, mass)
                .unwrap_err();
            assert!(e
                .describe()
                .contains("is undefined where the airspeed in the plane of symmetry"));
        }
    }
}
