//! The channel table: every quantity aloft records, with its AIAA S-119 name and the unit
//! NASA's check-case CSVs use, and what the verification needs to know of it (whether it is
//! an angle that wraps, and the scale its roundoff is relative to).
//!
//! This table sits below the simulation, the scenario reader and the verification, which
//! all name channels; it depends only on [`crate::dynamics::Outputs`].

use crate::dynamics::Outputs;
use crate::units::{FT, FT_LBF, KNOT, LBF, PSF, RANKINE, SLUG_FT3};

/// What a channel's floating-point roundoff is relative to.
///
/// A component of a vector that is zero by symmetry is computed, by every simulation, as
/// the roundoff of the vector's arithmetic: its absolute error is relative to the vector's
/// magnitude, not to its own (zero) value. Angles are relative to their range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// The channel's own magnitude (scalars: altitude, density, Mach, ...).
    Own,
    /// An angle in degrees: 180.
    Angle,
    /// One component of a vector: the magnitude of the vector of these three channels.
    Vector([&'static str; 3]),
}

/// One recorded channel.
#[derive(Clone, Copy)]
pub struct ChannelDef {
    /// S-119 name, as in NASA's CSV headers.
    pub name: &'static str,
    /// Unit label.
    pub unit: &'static str,
    /// Angle in degrees that wraps at ±180 (compare with wrapping).
    pub wraps: bool,
    /// What the channel's roundoff is relative to.
    pub scale: Scale,
    /// Value in the channel's units.
    pub get: fn(&Outputs) -> f64,
}

impl core::fmt::Debug for ChannelDef {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ChannelDef")
            .field("name", &self.name)
            .field("unit", &self.unit)
            .finish()
    }
}

const R2D: f64 = 180.0 / core::f64::consts::PI;

macro_rules! ch {
    ($name:literal, $unit:literal, $wraps:literal, $scale:expr, |$o:ident| $e:expr) => {
        ChannelDef {
            name: $name,
            unit: $unit,
            wraps: $wraps,
            scale: $scale,
            get: |$o: &Outputs| $e,
        }
    };
}

const OWN: Scale = Scale::Own;
const ANGLE: Scale = Scale::Angle;
const EI_POS: Scale = Scale::Vector(["eiPosition_ft_X", "eiPosition_ft_Y", "eiPosition_ft_Z"]);
const GE_POS: Scale = Scale::Vector(["gePosition_ft_X", "gePosition_ft_Y", "gePosition_ft_Z"]);
const EI_VEL: Scale = Scale::Vector(["eiVelocity_ft_s_X", "eiVelocity_ft_s_Y", "eiVelocity_ft_s_Z"]);
const FE_VEL: Scale = Scale::Vector(["feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"]);
const RATE: Scale = Scale::Vector([
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
]);
const FORCE: Scale = Scale::Vector([
    "aero_bodyForce_lbf_X",
    "aero_bodyForce_lbf_Y",
    "aero_bodyForce_lbf_Z",
]);
const THRUST: Scale = Scale::Vector([
    "thrust_bodyForce_lbf_X",
    "thrust_bodyForce_lbf_Y",
    "thrust_bodyForce_lbf_Z",
]);
const THRUST_MOMENT: Scale = Scale::Vector([
    "thrust_bodyMoment_ftlbf_L",
    "thrust_bodyMoment_ftlbf_M",
    "thrust_bodyMoment_ftlbf_N",
]);
const MOMENT: Scale = Scale::Vector([
    "aero_bodyMoment_ftlbf_L",
    "aero_bodyMoment_ftlbf_M",
    "aero_bodyMoment_ftlbf_N",
]);

/// Every channel aloft records, in NASA's column order (`time` first).
pub const CHANNELS: &[ChannelDef] = &[
    ch!("time", "s", false, OWN, |o| o.time),
    ch!("eiPosition_ft_X", "ft", false, EI_POS, |o| o.p_eci.x / FT),
    ch!("eiPosition_ft_Y", "ft", false, EI_POS, |o| o.p_eci.y / FT),
    ch!("eiPosition_ft_Z", "ft", false, EI_POS, |o| o.p_eci.z / FT),
    ch!("gePosition_ft_X", "ft", false, GE_POS, |o| o.p_ecef.x / FT),
    ch!("gePosition_ft_Y", "ft", false, GE_POS, |o| o.p_ecef.y / FT),
    ch!("gePosition_ft_Z", "ft", false, GE_POS, |o| o.p_ecef.z / FT),
    ch!("eiVelocity_ft_s_X", "ft/s", false, EI_VEL, |o| o.v_eci.x / FT),
    ch!("eiVelocity_ft_s_Y", "ft/s", false, EI_VEL, |o| o.v_eci.y / FT),
    ch!("eiVelocity_ft_s_Z", "ft/s", false, EI_VEL, |o| o.v_eci.z / FT),
    ch!("feVelocity_ft_s_X", "ft/s", false, FE_VEL, |o| o.v_ned.x / FT),
    ch!("feVelocity_ft_s_Y", "ft/s", false, FE_VEL, |o| o.v_ned.y / FT),
    ch!("feVelocity_ft_s_Z", "ft/s", false, FE_VEL, |o| o.v_ned.z / FT),
    ch!("altitudeMsl_ft", "ft", false, OWN, |o| o.position.alt / FT),
    ch!("longitude_deg", "deg", true, ANGLE, |o| o.position.lon * R2D),
    ch!("latitude_deg", "deg", false, ANGLE, |o| o.position.lat * R2D),
    ch!("localGravity_ft_s2", "ft/s²", false, OWN, |o| o.gravity / FT),
    ch!("eulerAngle_deg_Yaw", "deg", true, ANGLE, |o| o.euler.x * R2D),
    ch!("eulerAngle_deg_Pitch", "deg", false, ANGLE, |o| o.euler.y * R2D),
    ch!("eulerAngle_deg_Roll", "deg", true, ANGLE, |o| o.euler.z * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Roll", "deg/s", false, RATE, |o| o
        .w_b_i
        .x
        * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Pitch", "deg/s", false, RATE, |o| o
        .w_b_i
        .y
        * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Yaw", "deg/s", false, RATE, |o| o
        .w_b_i
        .z
        * R2D),
    ch!("altitudeRateWrtMsl_ft_min", "ft/min", false, OWN, |o| -o.v_ned.z
        / FT
        * 60.0),
    ch!("speedOfSound_ft_s", "ft/s", false, OWN, |o| o.air.speed_of_sound
        / FT),
    ch!("airDensity_slug_ft3", "slug/ft³", false, OWN, |o| o.air.density
        / SLUG_FT3),
    ch!("ambientPressure_lbf_ft2", "lbf/ft²", false, OWN, |o| o
        .air
        .pressure
        / PSF),
    ch!("ambientTemperature_dgR", "°R", false, OWN, |o| o.air.temperature
        / RANKINE),
    ch!("aero_bodyForce_lbf_X", "lbf", false, FORCE, |o| o.aero.force.x
        / LBF),
    ch!("aero_bodyForce_lbf_Y", "lbf", false, FORCE, |o| o.aero.force.y
        / LBF),
    ch!("aero_bodyForce_lbf_Z", "lbf", false, FORCE, |o| o.aero.force.z
        / LBF),
    ch!("aero_bodyMoment_ftlbf_L", "ft·lbf", false, MOMENT, |o| o
        .aero
        .moment
        .x
        / FT_LBF),
    ch!("aero_bodyMoment_ftlbf_M", "ft·lbf", false, MOMENT, |o| o
        .aero
        .moment
        .y
        / FT_LBF),
    ch!("aero_bodyMoment_ftlbf_N", "ft·lbf", false, MOMENT, |o| o
        .aero
        .moment
        .z
        / FT_LBF),
    ch!("mach", "-", false, OWN, |o| o.mach),
    ch!("dynamicPressure_lbf_ft2", "lbf/ft²", false, OWN, |o| o.qbar
        / PSF),
    ch!("trueAirspeed_nmi_h", "kt", false, OWN, |o| o.airspeed / KNOT),
    // Beyond NASA's columns: what an aircraft adds.
    ch!("equivalentAirspeed_nmi_h", "kt", false, OWN, |o| o.eas / KNOT),
    ch!("angleOfAttack_deg", "deg", false, ANGLE, |o| o.alpha * R2D),
    ch!("angleOfSideslip_deg", "deg", false, ANGLE, |o| o.beta * R2D),
    ch!("thrust_bodyForce_lbf_X", "lbf", false, THRUST, |o| o
        .thrust
        .force
        .x
        / LBF),
    ch!("thrust_bodyForce_lbf_Y", "lbf", false, THRUST, |o| o
        .thrust
        .force
        .y
        / LBF),
    ch!("thrust_bodyForce_lbf_Z", "lbf", false, THRUST, |o| o
        .thrust
        .force
        .z
        / LBF),
    ch!(
        "thrust_bodyMoment_ftlbf_L",
        "ft·lbf",
        false,
        THRUST_MOMENT,
        |o| o.thrust.moment.x / FT_LBF
    ),
    ch!(
        "thrust_bodyMoment_ftlbf_M",
        "ft·lbf",
        false,
        THRUST_MOMENT,
        |o| o.thrust.moment.y / FT_LBF
    ),
    ch!(
        "thrust_bodyMoment_ftlbf_N",
        "ft·lbf",
        false,
        THRUST_MOMENT,
        |o| o.thrust.moment.z / FT_LBF
    ),
];

/// Number of leading channels that are NASA's CSV columns (in NASA's order).
pub const NASA_COLUMNS: usize = 37;

impl ChannelDef {
    /// What the channel needs computed beyond the state ([`crate::vehicle::signals::need`]
    /// bits), in three tiers, so that a channel is computed exactly as it is when everything is:
    /// nothing for the inertial state; the Earth's rotation for the Earth-fixed position;
    /// [`need::LOADS`](crate::vehicle::signals::need::LOADS) (the vehicle evaluated, with what
    /// it needs) for gravity, the airspeed and the loads; everything for the rest.
    #[must_use]
    pub fn needs(&self) -> u8 {
        use crate::vehicle::signals::need;
        let n = self.name;
        if n == "time"
            || ["eiPosition_", "eiVelocity_", "bodyAngularRateWrtEi_"]
                .iter()
                .any(|p| n.starts_with(p))
        {
            0
        } else if n.starts_with("gePosition_") {
            need::EARTH_FIXED
        } else if n == "trueAirspeed_nmi_h"
            || n == "localGravity_ft_s2"
            || n.starts_with("aero_body")
            || n.starts_with("thrust_body")
        {
            need::LOADS
        } else {
            need::ALL
        }
    }
}

/// Index of a channel by name.
#[must_use]
pub fn channel_index(name: &str) -> Option<usize> {
    CHANNELS.iter().position(|c| c.name == name)
}

/// The definition of a channel by name.
#[must_use]
pub fn channel(name: &str) -> Option<&'static ChannelDef> {
    CHANNELS.iter().find(|c| c.name == name)
}

/// Where a user finds the channels a simulation has, for error messages.
pub const WHERE_LISTED: &str = "availableChannels() in JS and available_channels() in Rust list them";

/// What to tell a user who named `name`, which is not a channel: the channels it could have
/// meant among the base channels and `others` (a vehicle's), where there are some. A channel's
/// name ends with its unit (`elevatorDeflection_deg`, `trueAirspeed_nmi_h`) and a component's
/// with its axis: the name written without them, or in other letter case, is meant. Empty, or `"; did you mean 'a'?"` / `"; did you mean 'a' or 'b'?"`.
#[must_use]
pub fn did_you_mean<'a>(name: &str, others: impl Iterator<Item = &'a str>) -> String {
    // What follows the name in a channel is `_` and its unit (with `_` for `/`: `_ft_s`),
    // and for a vector's component `_` and the axis.
    let lower = name.to_lowercase();
    let meant = |c: &str| {
        c.eq_ignore_ascii_case(name)
            || c.to_lowercase()
                .strip_prefix(&lower)
                .is_some_and(|rest| rest.starts_with('_'))
    };
    let mut found: Vec<&str> = CHANNELS
        .iter()
        .map(|c| c.name)
        .chain(others)
        .filter(|c| meant(c))
        .collect();
    found.dedup();
    match found.as_slice() {
        [] => String::new(),
        [one] => format!("; did you mean '{one}'?"),
        [rest @ .., last] => {
            let rest: Vec<String> = rest.iter().take(4).map(|c| format!("'{c}'")).collect();
            format!("; did you mean {} or '{last}'?", rest.join(", "))
        }
    }
}
