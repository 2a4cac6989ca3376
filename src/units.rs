//! Exact unit conversions, used only at the edges (scenario input, NASA CSV output).
//!
//! Everything inside aloft is SI. These constants are the exact legal definitions where
//! one exists (1 ft = 0.3048 m, 1 lbm = 0.45359237 kg, g0 = 9.80665 m/s², 1 nmi = 1852 m),
//! and the derived units (slug, lbf) follow from them, so every conversion is the same
//! one NASA's data was written with.

/// Metres per international foot (exact).
pub const FT: f64 = 0.3048;
/// Kilograms per pound-mass (exact).
pub const LBM: f64 = 0.453_592_37;
/// Standard gravity, m/s² (exact by definition).
pub const G0: f64 = 9.806_65;
/// Newtons per pound-force: 1 lbf = 1 lbm × g0 (exact).
pub const LBF: f64 = LBM * G0;
/// Kilograms per slug: 1 slug = 1 lbf·s²/ft.
pub const SLUG: f64 = LBF / FT;
/// Metres per international nautical mile (exact).
pub const NMI: f64 = 1852.0;
/// Metres per second per knot.
pub const KNOT: f64 = NMI / 3600.0;
/// Kelvin per degree Rankine (exact: 1 °R = 5/9 K).
pub const RANKINE: f64 = 5.0 / 9.0;
/// Radians per degree.
pub const DEG: f64 = core::f64::consts::PI / 180.0;
/// kg·m² per slug·ft².
pub const SLUG_FT2: f64 = SLUG * FT * FT;
/// Pa per lbf/ft².
pub const PSF: f64 = LBF / (FT * FT);
/// kg/m³ per slug/ft³.
pub const SLUG_FT3: f64 = SLUG / (FT * FT * FT);
/// N·m per ft·lbf.
pub const FT_LBF: f64 = FT * LBF;

/// A physical dimension a scenario quantity must have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// Metres.
    Length,
    /// Seconds.
    Time,
    /// Metres per second.
    Speed,
    /// Kilograms.
    Mass,
    /// Square metres.
    Area,
    /// kg·m².
    Inertia,
    /// Radians.
    Angle,
    /// Radians per second.
    AngularRate,
    /// m³/s² (gravitational parameter).
    GravParameter,
    /// 1/s (for example a wind gradient, (m/s)/m).
    PerSecond,
}

impl Dimension {
    /// The units accepted for this dimension with their factor to SI. The first is the SI unit.
    #[must_use]
    pub fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Self::Length => &[("m", 1.0), ("km", 1000.0), ("ft", FT), ("nmi", NMI)],
            Self::Time => &[("s", 1.0), ("min", 60.0), ("h", 3600.0)],
            Self::Speed => &[
                ("m/s", 1.0),
                ("ft/s", FT),
                ("km/h", 1000.0 / 3600.0),
                ("kt", KNOT),
            ],
            Self::Mass => &[("kg", 1.0), ("slug", SLUG), ("lbm", LBM)],
            Self::Area => &[("m2", 1.0), ("ft2", FT * FT)],
            Self::Inertia => &[("kg*m2", 1.0), ("slug*ft2", SLUG_FT2)],
            Self::Angle => &[("rad", 1.0), ("deg", DEG)],
            Self::AngularRate => &[("rad/s", 1.0), ("deg/s", DEG)],
            Self::GravParameter => &[("m3/s2", 1.0), ("ft3/s2", FT * FT * FT)],
            Self::PerSecond => &[("1/s", 1.0), ("(m/s)/m", 1.0), ("(ft/s)/ft", 1.0)],
        }
    }

    /// Human name of the dimension, for error messages.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Length => "a length",
            Self::Time => "a time",
            Self::Speed => "a speed",
            Self::Mass => "a mass",
            Self::Area => "an area",
            Self::Inertia => "a moment of inertia",
            Self::Angle => "an angle",
            Self::AngularRate => "an angular rate",
            Self::GravParameter => "a gravitational parameter",
            Self::PerSecond => "a rate per second",
        }
    }
}

/// Parse `"<number> <unit>"` (for example `"30000 ft"`) into SI.
///
/// # Errors
/// Returns a message naming the problem (missing unit, unknown unit for this dimension,
/// unparseable or non-finite number). The caller adds the field path.
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, String> {
    let text = text.trim();
    let (num, unit) = match text.find(|c: char| c.is_whitespace()) {
        Some(i) => (&text[..i], text[i..].trim()),
        None => {
            return Err(format!(
                "'{text}' has no unit; write a number (SI: {}) or \"<number> <unit>\" with unit one of {}",
                dim.units()[0].0,
                unit_list(dim)
            ))
        }
    };
    let value: f64 = num
        .parse()
        .map_err(|_| format!("'{num}' in '{text}' is not a number"))?;
    if !value.is_finite() {
        return Err(format!("'{text}' is not finite"));
    }
    let factor = dim
        .units()
        .iter()
        .find(|(name, _)| *name == unit)
        .map(|(_, f)| *f)
        .ok_or_else(|| {
            format!(
                "unknown unit '{unit}' for {} (expected one of {})",
                dim.name(),
                unit_list(dim)
            )
        })?;
    Ok(value * factor)
}

fn unit_list(dim: Dimension) -> String {
    dim.units().iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_units_match_published_values() {
        // NIST SP 811 appendix B values.
        assert!((SLUG - 14.593_902_937).abs() < 1e-9);
        assert!((LBF - 4.448_221_615_260_5).abs() < 1e-13);
        assert!((SLUG_FT2 - 1.355_817_948_3).abs() < 1e-10);
        assert!((SLUG_FT3 - 515.378_818_4).abs() < 1e-7);
        assert!((PSF - 47.880_258_98).abs() < 1e-8);
        // 1 slug = 32.174049 lbm
        assert!((SLUG / LBM - 32.174_048_556).abs() < 1e-8);
    }

    #[test]
    fn parses_quantities_with_units() {
        assert_eq!(parse_quantity("30000 ft", Dimension::Length).unwrap(), 9144.0);
        assert_eq!(parse_quantity(" 20 ft/s ", Dimension::Speed).unwrap(), 6.096);
        assert_eq!(
            parse_quantity("180 deg", Dimension::Angle).unwrap(),
            core::f64::consts::PI
        );
        assert_eq!(parse_quantity("1 slug", Dimension::Mass).unwrap(), SLUG);
    }

    #[test]
    fn rejects_bad_quantities_with_a_reason() {
        let e = parse_quantity("30000 fts", Dimension::Length).unwrap_err();
        assert!(
            e.contains("unknown unit 'fts'") && e.contains("m, km, ft, nmi"),
            "{e}"
        );
        let e = parse_quantity("30000", Dimension::Length).unwrap_err();
        assert!(e.contains("no unit"), "{e}");
        let e = parse_quantity("abc ft", Dimension::Length).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = parse_quantity("10 ft", Dimension::Angle).unwrap_err();
        assert!(e.contains("an angle"), "{e}");
        assert!(parse_quantity("NaN ft", Dimension::Length).is_err());
    }
}
