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
    /// Newtons.
    Force,
    /// Newton-metres.
    Moment,
}

/// Metres per international mile (exact: 5280 ft).
pub const MILE: f64 = 5280.0 * FT;
/// Metres per inch (exact).
pub const INCH: f64 = 0.0254;

impl Dimension {
    /// The units accepted for this dimension with their factor to SI. The first is the SI unit;
    /// each unit is listed with the spellings people type for it (`ft`, `feet`, `foot`).
    #[must_use]
    #[rustfmt::skip]
    pub fn units(self) -> &'static [(&'static str, f64)] {
        const MIN: f64 = 60.0;
        const HOUR: f64 = 3600.0;
        match self {
            Self::Length => &[
                ("m", 1.0), ("meter", 1.0), ("meters", 1.0), ("metre", 1.0), ("metres", 1.0),
                ("km", 1000.0),
                ("ft", FT), ("feet", FT), ("foot", FT),
                ("in", INCH), ("inch", INCH), ("inches", INCH),
                ("mi", MILE), ("mile", MILE), ("miles", MILE),
                ("nmi", NMI),
            ],
            Self::Time => &[
                ("s", 1.0), ("sec", 1.0), ("second", 1.0), ("seconds", 1.0),
                ("ms", 1e-3),
                ("min", MIN), ("minute", MIN), ("minutes", MIN),
                ("h", HOUR), ("hr", HOUR), ("hour", HOUR), ("hours", HOUR),
            ],
            Self::Speed => &[
                ("m/s", 1.0),
                ("km/h", 1000.0 / HOUR), ("kph", 1000.0 / HOUR),
                ("ft/s", FT), ("fps", FT),
                ("ft/min", FT / MIN), ("fpm", FT / MIN),
                ("mph", MILE / HOUR), ("mi/h", MILE / HOUR),
                ("kt", KNOT), ("kts", KNOT), ("kn", KNOT), ("knot", KNOT), ("knots", KNOT),
            ],
            Self::Mass => &[("kg", 1.0), ("g", 1e-3), ("slug", SLUG), ("slugs", SLUG), ("lbm", LBM)],
            Self::Area => &[("m2", 1.0), ("m^2", 1.0), ("ft2", FT * FT), ("ft^2", FT * FT)],
            Self::Inertia => &[
                ("kg*m2", 1.0), ("kg*m^2", 1.0), ("kg m^2", 1.0),
                ("slug*ft2", SLUG_FT2), ("slug*ft^2", SLUG_FT2), ("slug ft^2", SLUG_FT2),
            ],
            Self::Angle => &[
                ("rad", 1.0), ("radian", 1.0), ("radians", 1.0),
                ("deg", DEG), ("degree", DEG), ("degrees", DEG), ("°", DEG),
            ],
            Self::AngularRate => &[
                ("rad/s", 1.0),
                ("deg/s", DEG), ("°/s", DEG),
                ("rpm", 2.0 * core::f64::consts::PI / MIN),
            ],
            Self::GravParameter => &[("m3/s2", 1.0), ("m^3/s^2", 1.0), ("ft3/s2", FT * FT * FT), ("ft^3/s^2", FT * FT * FT)],
            Self::PerSecond => &[("1/s", 1.0), ("(m/s)/m", 1.0), ("(ft/s)/ft", 1.0)],
            Self::Force => &[("N", 1.0), ("kN", 1000.0), ("lbf", LBF), ("lb", LBF)],
            Self::Moment => &[("N*m", 1.0), ("N m", 1.0), ("ft*lbf", FT_LBF), ("lbf*ft", FT_LBF), ("ft*lb", FT_LBF)],
        }
    }

    /// Every dimension, for documentation and tests.
    pub const ALL: [Self; 12] = [
        Self::Length,
        Self::Time,
        Self::Speed,
        Self::Mass,
        Self::Area,
        Self::Inertia,
        Self::Angle,
        Self::AngularRate,
        Self::GravParameter,
        Self::PerSecond,
        Self::Force,
        Self::Moment,
    ];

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
            Self::Force => "a force",
            Self::Moment => "a moment",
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
    let (num, unit) = split_number(text);
    if unit.is_empty() {
        return Err(format!(
            "'{text}' has no unit; write a number (SI: {}) or \"<number> <unit>\" with unit one of {}",
            dim.units()[0].0,
            unit_list(dim)
        ));
    }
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
            // The one confusion worth a word of its own: "lb" is a force (lbf) here.
            if dim == Dimension::Mass && matches!(unit, "lb" | "lbs" | "lbf") {
                return format!(
                    "'{unit}' is a pound-force; a mass in pounds is 'lbm' (\"{num} lbm\"), or give it in slug or kg"
                );
            }
            format!(
                "unknown unit '{unit}' for {} (expected one of {})",
                dim.name(),
                unit_list(dim)
            )
        })?;
    let si = value * factor;
    if !si.is_finite() {
        return Err(format!("'{text}' is beyond the range of a double in SI units"));
    }
    Ok(si)
}

/// Split `"30000 ft"`, `"30000ft"` or `"-1.5e3 m/s"` into the number and the unit (trimmed).
/// The number is the longest leading run of characters a decimal number can contain; the
/// exponent's `e` belongs to it only when digits follow it (so `"3e"` is 3 and unit `e`).
pub fn split_number(text: &str) -> (&str, &str) {
    if let Some(i) = text.find(char::is_whitespace) {
        return (&text[..i], text[i..].trim());
    }
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && matches!(b[i], b'+' | b'-') {
        i += 1;
    }
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i < b.len() && matches!(b[i], b'e' | b'E') {
        let mut j = i + 1;
        if j < b.len() && matches!(b[j], b'+' | b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    if i == 0 {
        // Not a number at all ("abc ft" is caught above; "NaN", "inf", "ft"): keep the whole
        // text as the number so the message quotes it.
        return (text, "");
    }
    (&text[..i], text[i..].trim())
}

impl Dimension {
    /// This dimension as exponents, to compare with a model's declared units.
    #[must_use]
    pub fn dim(self) -> Dim {
        match self {
            Self::Length => Dim::LENGTH,
            Self::Time => Dim::TIME,
            Self::Speed => Dim::SPEED,
            Self::Mass => Dim::MASS,
            Self::Area => Dim::AREA,
            Self::Inertia => Dim::INERTIA,
            Self::Angle => Dim::ANGLE,
            Self::AngularRate => Dim::ANGULAR_RATE,
            Self::GravParameter => Dim([3, 0, -2, 0, 0]),
            Self::PerSecond => Dim([0, 0, -1, 0, 0]),
            Self::Force => Dim::FORCE,
            Self::Moment => Dim::MOMENT,
        }
    }
}

/// A unit as a scenario's quantities accept it (any dimension's table), with its factor to SI
/// and its dimension; `None` for a unit no table lists.
#[must_use]
pub fn typed_unit(name: &str) -> Option<Unit> {
    Dimension::ALL.iter().find_map(|d| {
        d.units()
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, factor)| Unit { factor, dim: d.dim() })
    })
}

/// Every accepted unit, one line per dimension, as the README lists them.
#[must_use]
pub fn unit_table() -> String {
    Dimension::ALL
        .iter()
        .map(|d| format!("{}: {}", d.name(), unit_list(*d)))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A number for a message: as Rust prints it, unless it is so large or small that its
/// digits would run on; then in scientific notation (`1e20`, not 21 digits). Infinities are
/// `Infinity` and `-Infinity`, as JSON and JavaScript write them (Rust's `inf` is read by
/// few), and NaN is `NaN`.
#[must_use]
pub fn show(x: f64) -> String {
    if x.is_infinite() {
        if x > 0.0 { "Infinity" } else { "-Infinity" }.to_string()
    } else if x == 0.0 || x.is_nan() || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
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
    fn the_spellings_people_type_are_the_exact_units() {
        let q = |t: &str, d| parse_quantity(t, d).unwrap();
        for t in ["1000 ft", "1000 feet", "1000 foot", "1000ft", "1e3 ft", "1e3ft"] {
            assert_eq!(q(t, Dimension::Length), 304.8, "{t}");
        }
        // 1 mi = 5280 ft = 1609.344 m, 1 in = 2.54 cm (exact).
        assert_eq!(q("1 mi", Dimension::Length), 1609.344);
        assert_eq!(q("12 in", Dimension::Length), 12.0 * 0.0254);
        assert_eq!(q("2 metres", Dimension::Length), 2.0);
        // 1 mph = 0.44704 m/s exactly; 1 knot = 1852/3600 m/s; 1 ft/min = 0.00508 m/s.
        assert!((q("1 mph", Dimension::Speed) - 0.447_04).abs() < 1e-16);
        assert_eq!(q("250 knots", Dimension::Speed), 250.0 * 1852.0 / 3600.0);
        assert_eq!(q("250kts", Dimension::Speed), q("250 kt", Dimension::Speed));
        assert_eq!(q("36 km/h", Dimension::Speed), 10.0);
        assert!((q("1000 ft/min", Dimension::Speed) - 5.08).abs() < 1e-14);
        assert_eq!(q("-3.5m/s", Dimension::Speed), -3.5);
        assert_eq!(q("90 degrees", Dimension::Angle), core::f64::consts::FRAC_PI_2);
        assert_eq!(q("90°", Dimension::Angle), core::f64::consts::FRAC_PI_2);
        assert_eq!(q("60 rpm", Dimension::AngularRate), 2.0 * core::f64::consts::PI);
        assert_eq!(q("2 minutes", Dimension::Time), 120.0);
        assert_eq!(q("250 ms", Dimension::Time), 0.25);
        assert_eq!(q("1 lb", Dimension::Force), LBF);
        assert_eq!(q("1 lbm", Dimension::Mass), LBM);
        assert_eq!(q("1 slug ft^2", Dimension::Inertia), SLUG_FT2);
    }

    #[test]
    fn pounds_in_a_mass_field_point_to_lbm() {
        for t in ["100 lb", "100lbs", "100 lbf"] {
            let e = parse_quantity(t, Dimension::Mass).unwrap_err();
            assert!(e.contains("pound-force") && e.contains("\"100 lbm\""), "{e}");
        }
    }

    #[test]
    fn every_unit_is_unique_within_its_dimension_and_parses() {
        for d in Dimension::ALL {
            let names: Vec<_> = d.units().iter().map(|u| u.0).collect();
            for (i, n) in names.iter().enumerate() {
                assert!(!names[..i].contains(n), "{n} twice in {}", d.name());
                let (_, f) = d.units()[i];
                assert_eq!(parse_quantity(&format!("2 {n}"), d).unwrap(), 2.0 * f, "{n}");
            }
        }
        assert!(unit_table().lines().count() == Dimension::ALL.len());
    }

    #[test]
    fn rejects_bad_quantities_with_a_reason() {
        let e = parse_quantity("30000 fts", Dimension::Length).unwrap_err();
        assert!(
            e.contains("unknown unit 'fts'") && e.contains("m, meter") && e.contains("ft, feet"),
            "{e}"
        );
        let e = parse_quantity("30000", Dimension::Length).unwrap_err();
        assert!(e.contains("no unit"), "{e}");
        let e = parse_quantity("abc ft", Dimension::Length).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = parse_quantity("10 ft", Dimension::Angle).unwrap_err();
        assert!(e.contains("an angle"), "{e}");
        assert!(parse_quantity("NaN ft", Dimension::Length).is_err());
        assert!(parse_quantity("NaN", Dimension::Length)
            .unwrap_err()
            .contains("no unit"));
        assert!(parse_quantity("inf ft", Dimension::Length).is_err());
        assert!(parse_quantity("ft", Dimension::Length).is_err());
        let e = parse_quantity("3e ft", Dimension::Length).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = parse_quantity("3x", Dimension::Length).unwrap_err();
        assert!(e.contains("unknown unit 'x'"), "{e}");
    }
}

/// The physical dimension of a unit as exponents of (length, mass, time, angle,
/// temperature). Angles are kept as a dimension of their own, so a model input declared in
/// degrees cannot be bound to a rate in radians per second.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Dim(pub [i8; 5]);

impl Dim {
    /// No dimension (pure numbers, fractions, percentages).
    pub const NONE: Self = Self([0; 5]);
    /// Length.
    pub const LENGTH: Self = Self([1, 0, 0, 0, 0]);
    /// Mass.
    pub const MASS: Self = Self([0, 1, 0, 0, 0]);
    /// Time.
    pub const TIME: Self = Self([0, 0, 1, 0, 0]);
    /// Plane angle.
    pub const ANGLE: Self = Self([0, 0, 0, 1, 0]);
    /// Temperature.
    pub const TEMPERATURE: Self = Self([0, 0, 0, 0, 1]);
    /// Speed.
    pub const SPEED: Self = Self([1, 0, -1, 0, 0]);
    /// Acceleration.
    pub const ACCELERATION: Self = Self([1, 0, -2, 0, 0]);
    /// Angular rate.
    pub const ANGULAR_RATE: Self = Self([0, 0, -1, 1, 0]);
    /// Area.
    pub const AREA: Self = Self([2, 0, 0, 0, 0]);
    /// Force.
    pub const FORCE: Self = Self([1, 1, -2, 0, 0]);
    /// Moment (torque).
    pub const MOMENT: Self = Self([2, 1, -2, 0, 0]);
    /// Moment of inertia.
    pub const INERTIA: Self = Self([2, 1, 0, 0, 0]);
    /// Pressure.
    pub const PRESSURE: Self = Self([-1, 1, -2, 0, 0]);
    /// Density.
    pub const DENSITY: Self = Self([-3, 1, 0, 0, 0]);

    fn add(self, other: Self, sign: i8) -> Self {
        let mut d = self.0;
        for (a, b) in d.iter_mut().zip(other.0) {
            *a += sign * b;
        }
        Self(d)
    }

    /// This dimension divided by time (the dimension of a rate of change).
    #[must_use]
    pub fn per_time(self) -> Self {
        self.add(Self::TIME, -1)
    }

    /// A readable name, for error messages.
    #[must_use]
    pub fn describe(self) -> String {
        let known = [
            (Self::NONE, "a pure number"),
            (Self::LENGTH, "a length"),
            (Self::MASS, "a mass"),
            (Self::TIME, "a time"),
            (Self::ANGLE, "an angle"),
            (Self::TEMPERATURE, "a temperature"),
            (Self::SPEED, "a speed"),
            (Self::ACCELERATION, "an acceleration"),
            (Self::ANGULAR_RATE, "an angular rate"),
            (Self::AREA, "an area"),
            (Self::FORCE, "a force"),
            (Self::MOMENT, "a moment"),
            (Self::INERTIA, "a moment of inertia"),
            (Self::PRESSURE, "a pressure"),
            (Self::DENSITY, "a density"),
        ];
        if let Some((_, name)) = known.iter().find(|(d, _)| *d == self) {
            return (*name).to_string();
        }
        let names = ["length", "mass", "time", "angle", "temperature"];
        let parts: Vec<String> = self
            .0
            .iter()
            .zip(names)
            .filter(|(e, _)| **e != 0)
            .map(|(e, n)| format!("{n}^{e}"))
            .collect();
        parts.join("·")
    }
}

/// A unit as DAVE-ML and AIAA S-119 write it (`ft_s`, `slugft2`, `deg_rad`, `lbf_ft2`, `nd`):
/// its factor to SI and its dimension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// SI value of one of this unit.
    pub factor: f64,
    /// Dimension.
    pub dim: Dim,
}

/// The unit symbols [`parse_dml_unit`] knows: symbol, factor to SI, dimension.
const SYMBOLS: &[(&str, f64, Dim)] = &[
    ("slug", SLUG, Dim::MASS),
    ("lbm", LBM, Dim::MASS),
    ("lbf", LBF, Dim::FORCE),
    ("kg", 1.0, Dim::MASS),
    ("g", 1e-3, Dim::MASS),
    ("nmi", NMI, Dim::LENGTH),
    ("km", 1000.0, Dim::LENGTH),
    ("ft", FT, Dim::LENGTH),
    ("in", 0.0254, Dim::LENGTH),
    ("m", 1.0, Dim::LENGTH),
    ("min", 60.0, Dim::TIME),
    ("sec", 1.0, Dim::TIME),
    ("hr", 3600.0, Dim::TIME),
    ("h", 3600.0, Dim::TIME),
    ("s", 1.0, Dim::TIME),
    ("kt", KNOT, Dim::SPEED),
    ("rad", 1.0, Dim::ANGLE),
    ("deg", DEG, Dim::ANGLE),
    ("Pa", 1.0, Dim::PRESSURE),
    ("N", 1.0, Dim::FORCE),
    ("K", 1.0, Dim::TEMPERATURE),
    ("degR", RANKINE, Dim::TEMPERATURE),
    ("R", RANKINE, Dim::TEMPERATURE),
];

/// Dimensionless unit names.
const PURE: &[(&str, f64)] = &[
    ("", 1.0),
    ("nd", 1.0),
    ("ND", 1.0),
    ("frac", 1.0),
    ("fraction", 1.0),
    ("pct", 0.01),
    ("percent", 0.01),
    ("mach", 1.0),
    ("Mach", 1.0),
    ("count", 1.0),
];

/// Parse a DAVE-ML unit string. The grammar is AIAA S-119's: `_` divides (every part after the
/// first is a denominator, `_rad` is per radian), symbols are concatenated to multiply, and a
/// trailing integer is a power (`slugft2` is slug·ft², `ft_s2` is ft/s²). Dimensionless units
/// are `nd`, `frac`, `pct` (0.01) and the empty string.
///
/// # Errors
/// A message naming the part that is not a unit this parser knows (temperatures with an
/// offset, °C and °F, are refused: they are not a factor).
pub fn parse_dml_unit(text: &str) -> Result<Unit, String> {
    let text = text.trim();
    if let Some((_, f)) = PURE.iter().find(|(n, _)| *n == text) {
        return Ok(Unit {
            factor: *f,
            dim: Dim::NONE,
        });
    }
    let mut factor = 1.0;
    let mut dim = Dim::NONE;
    for (k, part) in text.split('_').enumerate() {
        let sign: i8 = if k == 0 { 1 } else { -1 };
        if let Some((_, f)) = PURE.iter().find(|(n, _)| *n == part) {
            factor = if sign > 0 { factor * f } else { factor / f };
            continue;
        }
        let mut rest = part;
        while !rest.is_empty() {
            let (sym, f, d) = SYMBOLS
                .iter()
                .filter(|(s, _, _)| rest.starts_with(s))
                .max_by_key(|(s, _, _)| s.len())
                .copied()
                .ok_or_else(|| format!("unknown unit '{text}' (at '{rest}')"))?;
            rest = &rest[sym.len()..];
            let digits = rest.bytes().take_while(u8::is_ascii_digit).count();
            let power: i32 = if digits == 0 {
                1
            } else {
                rest[..digits]
                    .parse()
                    .ok()
                    .filter(|p| (1..=9).contains(p))
                    .ok_or_else(|| format!("unknown unit '{text}': power '{}'", &rest[..digits]))?
            };
            rest = &rest[digits..];
            let p = i8::try_from(power).unwrap_or(1) * sign;
            factor *= f.powi(i32::from(p));
            for _ in 0..power {
                dim = dim.add(d, sign);
            }
        }
    }
    Ok(Unit { factor, dim })
}

#[cfg(test)]
mod dml_unit_tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-15 * b.abs()
    }

    #[test]
    fn dave_ml_units_parse_to_their_si_factors() {
        let u = parse_dml_unit("ft_s").unwrap();
        assert!(close(u.factor, 0.3048) && u.dim == Dim::SPEED);
        let u = parse_dml_unit("slugft2").unwrap();
        assert!(close(u.factor, SLUG_FT2) && u.dim == Dim::INERTIA);
        let u = parse_dml_unit("ftlbf").unwrap();
        assert!(close(u.factor, FT_LBF) && u.dim == Dim::MOMENT);
        let u = parse_dml_unit("lbf_ft2").unwrap();
        assert!(close(u.factor, PSF) && u.dim == Dim::PRESSURE);
        let u = parse_dml_unit("slug_ft3").unwrap();
        assert!(close(u.factor, SLUG_FT3) && u.dim == Dim::DENSITY);
        let u = parse_dml_unit("nmi_h").unwrap();
        assert!(close(u.factor, KNOT) && u.dim == Dim::SPEED);
        let u = parse_dml_unit("rad_s").unwrap();
        assert!(close(u.factor, 1.0) && u.dim == Dim::ANGULAR_RATE);
        let u = parse_dml_unit("deg_rad").unwrap();
        assert!(close(u.factor, DEG) && u.dim == Dim::NONE);
        let u = parse_dml_unit("_rad").unwrap();
        assert!(close(u.factor, 1.0) && u.dim == Dim([0, 0, 0, -1, 0]));
        let u = parse_dml_unit("ft_s2").unwrap();
        assert!(close(u.factor, 0.3048) && u.dim == Dim::ACCELERATION);
        let u = parse_dml_unit("kgm2").unwrap();
        assert!(u.dim == Dim::INERTIA);
        assert_eq!(parse_dml_unit("pct").unwrap().factor, 0.01);
        assert_eq!(parse_dml_unit("nd").unwrap().dim, Dim::NONE);
        assert!(parse_dml_unit("furlong")
            .unwrap_err()
            .contains("unknown unit 'furlong'"));
        assert!(parse_dml_unit("degF").is_err());
        assert!(parse_dml_unit("ft99").is_err());
    }
}
