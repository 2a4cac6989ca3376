//! The U.S. Standard Atmosphere 1976 against the Standard's own printed tables.
//!
//! Reference: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I (geometric
//! altitude, SI units). The table prints five significant digits (temperatures to 0.001 K,
//! speeds of sound to 0.001 m/s), so each value is checked to half a unit in its last
//! printed digit.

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
