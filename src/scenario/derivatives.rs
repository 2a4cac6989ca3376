//! `vehicle.aero` of model `derivatives` and `vehicle.thrust`: an aircraft from its stability
//! and control derivatives ([`crate::vehicle::derivatives`]).

use serde_json::Value;

use super::reader::{number_at, Obj};
use crate::error::{Error, Result};
use crate::math::DVec3;
use crate::units::{show, Dimension as D};
use crate::vehicle::derivatives::{Control, DerivativeAero, ForceAxes, Terms, Thrust};

/// The coefficients, in the order of [`DerivativeAero::coefficients`].
const COEFFICIENTS: [&str; 6] = ["CL", "CD", "CY", "Cl", "Cm", "Cn"];

/// The variables a term may multiply, besides the controls.
const VARIABLES: [&str; 8] = ["0", "alpha", "alpha2", "beta", "p", "q", "r", "alpha_dot"];

/// Read `vehicle.aero` of model `derivatives`.
pub(super) fn parse_aero(o: Obj) -> Result<DerivativeAero> {
    let super::AeroGeometry {
        area,
        span,
        chord,
        min_airspeed,
    } = super::parse_aero_geometry(&o)?;
    let mut controls = Vec::new();
    if let Some(c) = o.opt_obj("controls")? {
        for (name, v) in c.entries() {
            controls.push(parse_control(name, v, &c.path(name))?);
        }
        c.finish(&[])?;
    }
    let mut coefficients: [Terms; 6] = Default::default();
    for (k, key) in COEFFICIENTS.iter().enumerate() {
        if let Some(t) = o.opt_obj(key)? {
            coefficients[k] = parse_terms(&t, key, &controls)?;
            t.finish(&[])?;
        } else {
            coefficients[k].controls = vec![0.0; controls.len()];
        }
    }
    let force_axes = match o.opt_string("force_axes")? {
        None | Some("wind") => ForceAxes::Wind,
        Some("stability") => ForceAxes::Stability,
        Some(other) => {
            return Err(o.err(
                "force_axes",
                format!("'{other}' is not one of \"wind\" (the default) or \"stability\""),
            ))
        }
    };
    o.finish(&[
        "model",
        "force_axes",
        "reference_area",
        "span",
        "chord",
        "min_airspeed",
        "controls",
        "CL",
        "CD",
        "CY",
        "Cl",
        "Cm",
        "Cn",
    ])?;
    Ok(DerivativeAero {
        area,
        span,
        chord,
        min_airspeed,
        controls,
        coefficients,
        thrust: None,
        force_axes,
    })
}

/// A control: `{"min": "-25 deg", "max": "25 deg", "initial": "0 deg"}`.
fn parse_control(name: &str, v: &Value, path: &str) -> Result<Control> {
    let o = Obj::new(v, path)?;
    let deg = |x: f64| x / crate::units::DEG;
    let min = deg(o.quantity("min", D::Angle)?);
    let max = deg(o.quantity("max", D::Angle)?);
    if min > max {
        return Err(o.err(
            "min",
            format!("{} deg is above max, {} deg", show(min), show(max)),
        ));
    }
    let initial = deg(o.opt_quantity("initial", D::Angle, 0.0)?);
    if !(min..=max).contains(&initial) {
        return Err(o.err(
            "initial",
            format!(
                "{} deg is outside the control's range, {} to {} deg",
                show(initial),
                show(min),
                show(max)
            ),
        ));
    }
    o.finish(&["min", "max", "initial"])?;
    Ok(Control {
        name: name.to_string(),
        min,
        max,
        initial,
    })
}

/// One coefficient's terms: `{"0": 0.41, "alpha": 4.44, "q": 3.8, "elevator": 0.355}`.
fn parse_terms(o: &Obj, coefficient: &str, controls: &[Control]) -> Result<Terms> {
    let mut t = Terms {
        controls: vec![0.0; controls.len()],
        ..Terms::default()
    };
    for (name, v) in o.entries() {
        let path = o.path(name);
        let x = number_at(v, &path)?;
        let slot = match name.as_str() {
            "0" => &mut t.constant,
            "alpha" => &mut t.alpha,
            "alpha2" => &mut t.alpha2,
            "beta" => &mut t.beta,
            "p" => &mut t.p,
            "q" => &mut t.q,
            "r" => &mut t.r,
            "CL2" if coefficient == "CD" => &mut t.cl2,
            "alpha_dot" => &mut t.alpha_dot,
            other => match controls.iter().position(|c| c.name == other) {
                Some(k) => &mut t.controls[k],
                None => {
                    let mut accepted: Vec<&str> = VARIABLES.to_vec();
                    if coefficient == "CD" {
                        accepted.push("CL2");
                    }
                    accepted.extend(controls.iter().map(|c| c.name.as_str()));
                    return Err(Error::scenario(
                        &path,
                        format!(
                            "'{other}' is neither a variable nor a control (accepted here: {})",
                            accepted.join(", ")
                        ),
                    ));
                }
            },
        };
        *slot = x;
    }
    Ok(t)
}

/// Read `vehicle.thrust`: `{"max": "600 lbf", "density_exponent": 0.7, "direction": [1, 0, 0],
/// "position": ["0 ft", "0 ft", "0.5 ft"], "throttle": "throttle"}`.
pub(super) fn parse_thrust(o: Obj) -> Result<Thrust> {
    let max = o.quantity("max", D::Force)?;
    if max < 0.0 {
        return Err(o.err("max", "must not be negative"));
    }
    let density_exponent = o.opt_number("density_exponent", 0.0)?;
    let direction = match o.get("direction") {
        None => DVec3::X,
        Some(Value::Array(a)) if a.len() == 3 => {
            let path = o.path("direction");
            let c: Vec<f64> = a
                .iter()
                .enumerate()
                .map(|(i, x)| number_at(x, &format!("{path}[{i}]")))
                .collect::<Result<_>>()?;
            DVec3::new(c[0], c[1], c[2])
        }
        Some(_) => return Err(o.err("direction", "expected [x, y, z]: the line of action in body axes")),
    };
    let length = direction.length();
    if !(length > 0.0 && length.is_finite()) {
        return Err(o.err("direction", "must not be zero"));
    }
    let position = o.opt_vec3("position", D::Length)?;
    let throttle = o.opt_string("throttle")?.unwrap_or("throttle").to_string();
    o.finish(&["max", "density_exponent", "direction", "position", "throttle"])?;
    Ok(Thrust {
        max,
        density_exponent,
        direction: direction / length,
        position,
        throttle,
    })
}

/// Derivative aerodynamics of nothing (zero area): the carrier of a thrust model alone.
pub(super) fn thrust_only(thrust: Thrust) -> DerivativeAero {
    DerivativeAero {
        area: 0.0,
        span: 0.0,
        chord: 0.0,
        min_airspeed: 1.0,
        controls: Vec::new(),
        coefficients: Default::default(),
        thrust: Some(thrust),
        force_axes: ForceAxes::Wind,
    }
}
