//! The U.S. Standard Atmosphere 1976 against the Standard's own printed tables.
//!
//! Reference: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I (geometric
//! altitude, SI units). The table prints five significant digits (temperatures to 0.001 K,
//! speeds of sound to 0.001 m/s), so each value is checked to half a unit in its last
//! printed digit.

mod support;

use aloft::atmosphere::us1976;

/// Half a unit in the last of `digits` significant digits of `printed`.
fn half_ulp(printed: f64, digits: i32) -> f64 {
    let exponent = printed.abs().log10().floor() as i32;
    0.5 * 10f64.powi(exponent - digits + 1)
}

struct Row {
    z: f64,
    t: f64,
    p: f64,
    rho: f64,
}

// Table I: Z (m), T (K), P (Pa), ρ (kg/m³).
const TABLE_I: &[Row] = &[
    Row {
        z: 0.0,
        t: 288.150,
        p: 1.01325e5,
        rho: 1.2250,
    },
    Row {
        z: 1_000.0,
        t: 281.651,
        p: 8.9876e4,
        rho: 1.1117,
    },
    Row {
        z: 5_000.0,
        t: 255.676,
        p: 5.4048e4,
        rho: 7.3643e-1,
    },
    Row {
        z: 10_000.0,
        t: 223.252,
        p: 2.6500e4,
        rho: 4.1351e-1,
    },
    Row {
        z: 11_000.0,
        t: 216.774,
        p: 2.2700e4,
        rho: 3.6480e-1,
    },
    Row {
        z: 20_000.0,
        t: 216.650,
        p: 5.5293e3,
        rho: 8.8910e-2,
    },
    Row {
        z: 25_000.0,
        t: 221.552,
        p: 2.5492e3,
        rho: 4.0084e-2,
    },
    Row {
        z: 30_000.0,
        t: 226.509,
        p: 1.1970e3,
        rho: 1.8410e-2,
    },
    Row {
        z: 40_000.0,
        t: 250.350,
        p: 2.8714e2,
        rho: 3.9957e-3,
    },
    Row {
        z: 50_000.0,
        t: 270.650,
        p: 7.9779e1,
        rho: 1.0269e-3,
    },
    Row {
        z: 70_000.0,
        t: 219.585,
        p: 5.2209,
        rho: 8.2829e-5,
    },
];

#[test]
fn us1976_table_i_temperature_pressure_density() {
    for r in TABLE_I {
        let air = us1976(r.z);
        let check = |name: &str, got: f64, printed: f64, tol: f64| {
            assert!(
                (got - printed).abs() <= tol,
                "Z = {} m: {name} = {got}, Table I prints {printed} (tolerance {tol})",
                r.z
            );
        };
        check("T", air.temperature, r.t, 0.0005);
        check("P", air.pressure, r.p, half_ulp(r.p, 5));
        check("rho", air.density, r.rho, half_ulp(r.rho, 5));
    }
}

#[test]
fn us1976_86_km_kinetic_temperature_uses_the_molecular_weight_ratio() {
    // Table I at Z = 86 km: T = 186.87 K (T_M = 186.946 K times M/M0 = 0.999579),
    // P = 3.7338e-1 Pa, ρ = 6.958e-6 kg/m³ (four digits printed).
    let air = us1976(86_000.0);
    assert!((air.temperature - 186.87).abs() <= 0.005, "{}", air.temperature);
    assert!((air.pressure - 0.37338).abs() <= half_ulp(0.37338, 5));
    assert!((air.density - 6.958e-6).abs() <= half_ulp(6.958e-6, 4));
}

#[test]
fn us1976_speed_of_sound_and_viscosity() {
    // Table I: sea level Cs = 340.294 m/s and μ = 1.7894e-5 Pa·s; in the isothermal layer
    // at 216.65 K (Z = 20 km) μ = 1.4216e-5 Pa·s.
    let sl = us1976(0.0);
    assert!(
        (sl.speed_of_sound - 340.294).abs() <= 0.0005,
        "{}",
        sl.speed_of_sound
    );
    assert!((sl.viscosity - 1.7894e-5).abs() <= half_ulp(1.7894e-5, 5));
    assert!((us1976(20_000.0).viscosity - 1.4216e-5).abs() <= half_ulp(1.4216e-5, 5));
}

#[test]
fn us1976_matches_the_values_nasa_tools_print() {
    // CASES.md §1.5 (an independent implementation compared with sims 04/05): sea level
    // 2116.2166 lbf/ft², 0.0023768908 slug/ft³, 1116.4505 ft/s; 30 000 ft 411.8389 °R,
    // 629.668 lbf/ft², 0.00089068581 slug/ft³, 994.850 ft/s. Checked to the printed digits.
    use aloft::units::{FT, PSF, RANKINE, SLUG_FT3};
    let sl = us1976(0.0);
    assert!((sl.pressure / PSF - 2116.2166).abs() <= 5e-5);
    assert!((sl.density / SLUG_FT3 - 0.0023768908).abs() <= 5e-11);
    assert!((sl.speed_of_sound / FT - 1116.4505).abs() <= 5e-5);
    let h = us1976(30_000.0 * FT);
    assert!((h.temperature / RANKINE - 411.8389).abs() <= 5e-5);
    assert!((h.pressure / PSF - 629.668).abs() <= 5e-4);
    assert!((h.density / SLUG_FT3 - 0.00089068581).abs() <= 5e-12);
    assert!((h.speed_of_sound / FT - 994.850).abs() <= 5e-4);
}

/// Table I above 86 km: Z (km), T (K, five digits), P (Pa, five digits), ρ (kg/m³, four
/// digits), the Standard's upper atmosphere (NaN: not quoted).
const TABLE_I_UPPER: &[(f64, f64, f64, f64)] = &[
    (90.0, 186.87, 1.8359e-1, 3.416e-6),
    (100.0, 195.08, 3.2011e-2, 5.604e-7),
    (110.0, 240.00, 7.1042e-3, 9.708e-8),
    (115.0, 300.00, 4.0096e-3, 4.289e-8),
    (120.0, 360.00, 2.5382e-3, 2.222e-8),
    (130.0, 469.27, 1.2505e-3, 8.152e-9),
    (140.0, 559.63, 7.2028e-4, 3.831e-9),
    (150.0, 634.39, 4.5422e-4, 2.076e-9),
    (160.0, 696.29, 3.0395e-4, 1.233e-9),
    (175.0, f64::NAN, 1.7936e-4, 6.339e-10), // T not among the rows quoted here
    (180.0, 790.07, 1.5271e-4, 5.194e-10),
    (200.0, 854.56, 8.4736e-5, 2.541e-10),
    (250.0, 941.33, 2.4767e-5, 6.073e-11),
    (300.0, 976.01, 8.7704e-6, 1.916e-11),
    (400.0, 995.83, 1.4518e-6, 2.803e-12),
    (500.0, 999.24, 3.0236e-7, 5.215e-13),
    (600.0, 999.85, 8.2130e-8, 1.137e-13),
    (700.0, 999.97, 3.1908e-8, 3.070e-14),
    (800.0, 999.99, 1.7036e-8, 1.136e-14),
    (900.0, 1000.0, 1.0873e-8, 5.759e-15),
    (1000.0, 1000.0, 7.5138e-9, 3.561e-15),
];

/// How closely Table I above 86 km can be reproduced from the Standard's equations: the
/// tables came from the Standard's own numerical integration, and a careful later
/// implementation reproduces its number densities "within 0.05 %" (S. S. Pietrobon,
/// ussa1976, 1999, in PDAS). Pressure and density are held to that or to half a unit in the
/// last printed digit, whichever is wider; temperature, a closed-form definition, to its
/// printed digits alone.
const REPRODUCIBLE: f64 = 5e-4;

/// The largest excess over the tolerance (as a fraction of it) of `air` against the rows, and
/// where.
fn worst_upper(air: impl Fn(f64) -> aloft::atmosphere::AirState) -> (f64, String) {
    let mut worst = (0.0f64, String::new());
    for &(z, t, p, rho) in TABLE_I_UPPER {
        let a = air(z * 1000.0);
        for (name, got, printed, digits, relative) in [
            ("T", a.temperature, t, 5, 0.0),
            ("P", a.pressure, p, 5, REPRODUCIBLE),
            ("rho", a.density, rho, 4, REPRODUCIBLE),
        ] {
            if printed.is_nan() {
                continue;
            }
            let tol = half_ulp(printed, digits).max(relative * printed);
            let ratio = (got - printed).abs() / tol;
            if ratio > worst.0 {
                worst = (
                    ratio,
                    format!("Z = {z} km: {name} = {got}, Table I prints {printed} (tolerance {tol:e})"),
                );
            }
        }
    }
    worst
}

#[test]
fn us1976_table_i_above_86_km() {
    let (ratio, at) = worst_upper(us1976);
    assert!(ratio <= 1.0, "{at}");
}

#[test]
fn us1976_above_86_km_the_check_is_sharp() {
    // 0.1 % too dense, or the altitudes off by 0.1 %, fails the table somewhere.
    let dense = |z: f64| {
        let mut a = us1976(z);
        a.density *= 1.001;
        a
    };
    assert!(worst_upper(dense).0 > 1.0);
    assert!(worst_upper(|z| us1976(z * 1.001)).0 > 1.0);
}

#[test]
fn us1976_is_continuous_at_86_km_and_defined_above_1000_km() {
    // The two definitions meet at 86 km: the Standard's number densities there (n(O) given
    // to two digits) agree with the lower atmosphere's pressure to 2e-5.
    let (below, above) = (us1976(85_999.999), us1976(86_000.001));
    assert!((above.pressure / below.pressure - 1.0).abs() < 2e-5);
    assert!((above.density / below.density - 1.0).abs() < 2e-5);
    assert!((above.temperature - below.temperature).abs() < 1e-4);
    // Above 1000 km, diffusive equilibrium: continuous where it takes over (2 mm across the
    // join change the density by 4e-8 at a scale height of 50 km or more), then finite,
    // positive and falling.
    let below = us1976(999_999.999);
    let at = us1976(1_000_000.001);
    assert!(
        (at.density / below.density - 1.0).abs() < 4e-8,
        "{} {}",
        below.density,
        at.density
    );
    let mut last = at.density;
    for z in [1_100e3, 1_500e3, 3_000e3, 10_000e3] {
        let a = us1976(z);
        assert!(
            a.density > 0.0 && a.density < last && a.pressure > 0.0 && a.speed_of_sound.is_finite(),
            "{z}: {a:?}"
        );
        last = a.density;
    }
}

/// Equivalent airspeed is defined against the Standard's sea-level density (1.2250 kg/m³),
/// not against the sea level of the atmosphere flown: air dispersed 10 % denser raises EAS by
/// √1.1 as it raises the dynamic pressure by 1.1 (same state, case 09's launch at t = 0).
#[test]
fn equivalent_airspeed_sees_a_dispersed_density() {
    use aloft::atmosphere::{Atmosphere, Dispersion};
    let first = |atmosphere: Atmosphere| {
        let mut s = support::scenario("09");
        s.planet.atmosphere = atmosphere;
        let mut sim = aloft::sim::Simulation::new(s).unwrap();
        sim.run_until(0.1).unwrap();
        let at0 = |name: &str| sim.recorder().channel(name).unwrap()[0];
        (at0("equivalentAirspeed_nmi_h"), at0("dynamicPressure_lbf_ft2"))
    };
    let (eas, qbar) = first(Atmosphere::Us1976);
    let denser = Dispersion {
        density: 1.1,
        ..Dispersion::default()
    };
    let (eas_d, qbar_d) = first(Atmosphere::Us1976Dispersed(denser));
    assert!((qbar_d / qbar - 1.1).abs() < 1e-14, "{}", qbar_d / qbar);
    assert!((eas_d / eas - 1.1f64.sqrt()).abs() < 1e-14, "{}", eas_d / eas);
}
