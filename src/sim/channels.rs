//! Output channels with their AIAA S-119 names and NASA's units, as in the check-case CSVs.

use crate::dynamics::Outputs;
use crate::units::{FT, FT_LBF, KNOT, LBF, PSF, RANKINE, SLUG_FT3};

/// One recorded channel.
#[derive(Clone, Copy)]
pub struct ChannelDef {
    /// S-119 name, as in NASA's CSV headers.
    pub name: &'static str,
    /// Unit label.
    pub unit: &'static str,
    /// Angle in degrees that wraps at ±180 (compare with wrapping).
    pub wraps: bool,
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
    ($name:literal, $unit:literal, $wraps:literal, |$o:ident| $e:expr) => {
        ChannelDef {
            name: $name,
            unit: $unit,
            wraps: $wraps,
            get: |$o: &Outputs| $e,
        }
    };
}

/// Every channel aloft records, in NASA's column order (`time` first).
pub const CHANNELS: &[ChannelDef] = &[
    ch!("time", "s", false, |o| o.time),
    ch!("eiPosition_ft_X", "ft", false, |o| o.p_eci.x / FT),
    ch!("eiPosition_ft_Y", "ft", false, |o| o.p_eci.y / FT),
    ch!("eiPosition_ft_Z", "ft", false, |o| o.p_eci.z / FT),
    ch!("gePosition_ft_X", "ft", false, |o| o.p_ecef.x / FT),
    ch!("gePosition_ft_Y", "ft", false, |o| o.p_ecef.y / FT),
    ch!("gePosition_ft_Z", "ft", false, |o| o.p_ecef.z / FT),
    ch!("eiVelocity_ft_s_X", "ft/s", false, |o| o.v_eci.x / FT),
    ch!("eiVelocity_ft_s_Y", "ft/s", false, |o| o.v_eci.y / FT),
    ch!("eiVelocity_ft_s_Z", "ft/s", false, |o| o.v_eci.z / FT),
    ch!("feVelocity_ft_s_X", "ft/s", false, |o| o.v_ned.x / FT),
    ch!("feVelocity_ft_s_Y", "ft/s", false, |o| o.v_ned.y / FT),
    ch!("feVelocity_ft_s_Z", "ft/s", false, |o| o.v_ned.z / FT),
    ch!("altitudeMsl_ft", "ft", false, |o| o.position.alt / FT),
    ch!("longitude_deg", "deg", true, |o| o.position.lon * R2D),
    ch!("latitude_deg", "deg", false, |o| o.position.lat * R2D),
    ch!("localGravity_ft_s2", "ft/s²", false, |o| o.gravity / FT),
    ch!("eulerAngle_deg_Yaw", "deg", true, |o| o.euler.x * R2D),
    ch!("eulerAngle_deg_Pitch", "deg", false, |o| o.euler.y * R2D),
    ch!("eulerAngle_deg_Roll", "deg", true, |o| o.euler.z * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Roll", "deg/s", false, |o| o.w_b_i.x
        * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Pitch", "deg/s", false, |o| o.w_b_i.y
        * R2D),
    ch!("bodyAngularRateWrtEi_deg_s_Yaw", "deg/s", false, |o| o.w_b_i.z
        * R2D),
    ch!("altitudeRateWrtMsl_ft_min", "ft/min", false, |o| -o.v_ned.z / FT
        * 60.0),
    ch!("speedOfSound_ft_s", "ft/s", false, |o| o.air.speed_of_sound / FT),
    ch!("airDensity_slug_ft3", "slug/ft³", false, |o| o.air.density
        / SLUG_FT3),
    ch!("ambientPressure_lbf_ft2", "lbf/ft²", false, |o| o.air.pressure
        / PSF),
    ch!("ambientTemperature_dgR", "°R", false, |o| o.air.temperature
        / RANKINE),
    ch!("aero_bodyForce_lbf_X", "lbf", false, |o| o.aero.force.x / LBF),
    ch!("aero_bodyForce_lbf_Y", "lbf", false, |o| o.aero.force.y / LBF),
    ch!("aero_bodyForce_lbf_Z", "lbf", false, |o| o.aero.force.z / LBF),
    ch!("aero_bodyMoment_ftlbf_L", "ft·lbf", false, |o| o.aero.moment.x
        / FT_LBF),
    ch!("aero_bodyMoment_ftlbf_M", "ft·lbf", false, |o| o.aero.moment.y
        / FT_LBF),
    ch!("aero_bodyMoment_ftlbf_N", "ft·lbf", false, |o| o.aero.moment.z
        / FT_LBF),
    ch!("mach", "-", false, |o| o.mach),
    ch!("dynamicPressure_lbf_ft2", "lbf/ft²", false, |o| o.qbar / PSF),
    ch!("trueAirspeed_nmi_h", "kt", false, |o| o.airspeed / KNOT),
];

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
