//! The U.S. Standard Atmosphere 1976 above 86 km: the Standard's own model of the
//! heterosphere (NOAA-S/T 76-1562, Part 1, section 1.3), from its defining equations.
//!
//! Above 86 km the air is no longer mixed. The Standard defines the kinetic temperature T(Z)
//! in four segments of geometric altitude Z (isothermal to 91 km, an ellipse to 110 km, a
//! line to 120 km, an exponential approach to T∞ = 1000 K above), and the number density
//! of each species by its diffusion equation (eqs. 33 and 39):
//!
//! d ln nᵢ/dZ = −[ Dᵢ/(Dᵢ+K) · ((1+αᵢ)/T dT/dZ + g Mᵢ/(R*T)) + K/(Dᵢ+K) · (1/T dT/dZ + g M/(R*T)) ] − vᵢ/(Dᵢ+K)
//!
//! for N₂ (fully mixed below 100 km, with M = M0), O, O₂, Ar and He from their 86 km
//! values, with molecular diffusion Dᵢ = aᵢ/N (T/273.15)^bᵢ, eddy diffusion K(Z) (120 m²/s
//! to 95 km, decaying to 0 at 115 km), thermal diffusion αᵢ (He and H) and the Standard's
//! vertical-flux terms vᵢ/(Dᵢ+K); and for atomic hydrogen from its 500 km value, with its
//! escape flux below 500 km, 150 to 1000 km. Pressure is Σnᵢ k T and density Σnᵢ Mᵢ/N_A.
//! Where the Standard's text leaves the mixture's molecular weight M open, aloft takes M0
//! in the mixed region below 100 km and, above, that of the gas a species diffuses through
//! (N₂ for O and O₂, whose Dᵢ is relative to N₂; the N₂-O-O₂ mixture for Ar and He).
//!
//! The Standard computed its tables by numerical integration; aloft integrates the same
//! equations once, on first use, with classical RK4 at 10 m steps (`STEP`), stores ln nᵢ and
//! its slope every kilometre, and evaluates between the nodes by cubic Hermite interpolation
//! with the exact slopes. `tests/us1976.rs` checks the result against the Standard's printed
//! Table I: the temperatures to the digits printed, pressure and density to the accuracy to
//! which the Standard's own integration can be reproduced from its equations.
//!
//! Above 1000 km, where the Standard ends, each species continues in diffusive equilibrium at
//! the 1000 km temperature (hydrostatic with inverse-square gravity), which joins the
//! Standard smoothly; the air there is below 4e-15 kg/m³.

use std::sync::OnceLock;

use crate::math::f;

use super::{G0, M0, R0, R_STAR};

/// Boltzmann's constant as the Standard defines it, J/K.
pub const K_BOLTZMANN: f64 = 1.380_622e-23;
/// Avogadro's constant as the Standard defines it, 1/kmol.
pub const N_AVOGADRO: f64 = 6.022_169e26;

/// The species, in the Standard's order.
const N2: usize = 0;
const O: usize = 1;
const O2: usize = 2;
const AR: usize = 3;
const HE: usize = 4;
const H: usize = 5;
const SPECIES: usize = 6;

/// Molecular weights, kg/kmol (the Standard's Table 3).
const MOLECULAR_WEIGHT: [f64; SPECIES] = [28.0134, 15.9994, 31.9988, 39.948, 4.0026, 1.007_97];

/// Number densities at 86 km, 1/m³ (the Standard's Table 9 values at Z7).
const AT_86_KM: [f64; 5] = [1.129_794e20, 8.6e16, 3.030_898e19, 1.351_400e18, 7.5817e14];

/// Molecular diffusion coefficients Dᵢ = aᵢ/N (T/273.15)^bᵢ: aᵢ (1/(m·s)) and bᵢ (Table 6),
/// for O, O₂, Ar, He and H (N₂ is the background gas).
const DIFFUSION_A: [f64; SPECIES] = [0.0, 6.986e20, 4.863e20, 4.487e20, 1.700e21, 3.305e21];
const DIFFUSION_B: [f64; SPECIES] = [0.0, 0.750, 0.750, 0.870, 0.691, 0.500];
/// Thermal diffusion factors αᵢ.
const THERMAL_DIFFUSION: [f64; SPECIES] = [0.0, 0.0, 0.0, 0.0, -0.40, -0.25];

/// The vertical-flux terms vᵢ/(Dᵢ+K) = Qᵢ (Z−Uᵢ)² exp(−Wᵢ (Z−Uᵢ)³) + qᵢ (uᵢ−Z)² exp(−wᵢ (uᵢ−Z)³)
/// (the second below uᵢ only), Z in km, the term in 1/km (Table 7): (Q, U, W, q, u, w).
const FLUX: [(f64, f64, f64, f64, f64, f64); 5] = [
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (
        -5.809_644e-4,
        56.903_11,
        2.706_240e-5,
        -3.416_248e-3,
        97.0,
        5.008_765e-4,
    ),
    (1.366_212e-4, 86.0, 8.333_333e-5, 0.0, 0.0, 0.0),
    (9.434_079e-5, 86.0, 8.333_333e-5, 0.0, 0.0, 0.0),
    (-2.457_369e-4, 86.0, 6.666_667e-4, 0.0, 0.0, 0.0),
];

/// Atomic hydrogen: number density at 500 km (1/m³), its upward flux (1/(m²·s)), and the
/// altitude below which the Standard gives none (km).
const H_AT_500_KM: f64 = 8.0e10;
const H_FLUX: f64 = 7.2e11;
const H_FROM_KM: f64 = 150.0;

/// Eddy diffusion at 86-95 km, m²/s.
const K7: f64 = 1.2e2;

/// The altitudes the upper model covers, km: from 86 km to the end of the Standard.
const Z7: f64 = 86.0;
const Z_END: f64 = 1000.0;
/// Integration step, km.
const STEP: f64 = 0.01;

/// The kinetic temperature T (K) and dT/dZ (K/km) at geometric altitude `z` (km), 86 km and
/// above (the Standard's eqs. 24-31).
#[must_use]
pub fn temperature(z: f64) -> (f64, f64) {
    const T7: f64 = 186.8673;
    // The ellipse (91-110 km): centre Tc, semi-axes A (K) and a (km), from Z8.
    const TC: f64 = 263.1905;
    const A: f64 = -76.3232;
    const SMALL_A: f64 = -19.9429;
    const Z8: f64 = 91.0;
    // The line (110-120 km).
    const T9: f64 = 240.0;
    const LK9: f64 = 12.0;
    const Z9: f64 = 110.0;
    // The exponential approach to T∞ (120 km up).
    const T10: f64 = 360.0;
    const Z10: f64 = 120.0;
    const T_INF: f64 = 1000.0;
    let r0 = R0 / 1000.0;
    if z <= Z8 {
        (T7, 0.0)
    } else if z <= Z9 {
        let x = (z - Z8) / SMALL_A;
        let s = f::sqrt(1.0 - x * x);
        (TC + A * s, -A / SMALL_A * x / s)
    } else if z <= Z10 {
        (T9 + LK9 * (z - Z9), LK9)
    } else {
        let lambda = LK9 / (T_INF - T10);
        let xi = (z - Z10) * (r0 + Z10) / (r0 + z);
        let e = f::exp(-lambda * xi);
        let dxi = ((r0 + Z10) / (r0 + z)) * ((r0 + Z10) / (r0 + z));
        (T_INF - (T_INF - T10) * e, lambda * (T_INF - T10) * dxi * e)
    }
}

/// Eddy diffusion coefficient K (m²/s) at `z` (km).
fn eddy(z: f64) -> f64 {
    if z < 95.0 {
        K7
    } else if z < 115.0 {
        let d = z - 95.0;
        K7 * f::exp(1.0 - 400.0 / (400.0 - d * d))
    } else {
        0.0
    }
}

/// Gravity, m/s², at `z` (km).
fn gravity(z: f64) -> f64 {
    let r = R0 / (R0 + 1000.0 * z);
    G0 * r * r
}

/// The altitude (km) where the Standard stops treating the air as mixed: below it N₂'s
/// weight and the eddy term's are M0, above they are the gases' own. ln nᵢ is continuous
/// there and its slope is not.
const Z_MIXED: f64 = 100.0;

/// d ln nᵢ/dZ (1/km) for N₂, O, O₂, Ar and He at `z` (km) with densities `n` (1/m³), in the
/// mixed region's form (`mixed`, below [`Z_MIXED`]) or the diffusive one's. The caller says
/// which, so that both one-sided slopes at 100 km can be had, and every stage of a step that
/// ends at 100 km stays on the side the step is on.
fn slopes(z: f64, n: &[f64; 5], mixed: bool) -> [f64; 5] {
    let (t, dt) = temperature(z);
    let g = gravity(z);
    let k = eddy(z);
    // Scale-height terms per km: g M/(R* T) is per metre.
    let per_km = |m: f64| 1000.0 * g * m / (R_STAR * t);
    // The gas O and O₂ diffuse through is N₂; Ar and He diffuse through N₂, O and O₂.
    let major = n[N2] + n[O] + n[O2];
    let major_m =
        (n[N2] * MOLECULAR_WEIGHT[N2] + n[O] * MOLECULAR_WEIGHT[O] + n[O2] * MOLECULAR_WEIGHT[O2]) / major;
    let mut out = [0.0; 5];
    out[N2] = -(dt / t + per_km(if mixed { M0 } else { MOLECULAR_WEIGHT[N2] }));
    for i in [O, O2, AR, HE] {
        let (background, background_m) = if i == O || i == O2 {
            (n[N2], MOLECULAR_WEIGHT[N2])
        } else {
            (major, major_m)
        };
        // Eddy mixing carries the mixture's molecular weight: M0 where the air is mixed
        // (below 100 km), that of the gas diffused through above.
        let mixed_m = if mixed { M0 } else { background_m };
        let d = DIFFUSION_A[i] / background * f::pow(t / 273.15, DIFFUSION_B[i]);
        let (wd, wk) = (d / (d + k), k / (d + k));
        let (q, u, w, q2, u2, w2) = FLUX[i];
        let mut flux = q * (z - u) * (z - u) * f::exp(-w * (z - u) * (z - u) * (z - u));
        if q2 != 0.0 && z < u2 {
            flux += q2 * (u2 - z) * (u2 - z) * f::exp(-w2 * (u2 - z) * (u2 - z) * (u2 - z));
        }
        out[i] = -(wd * ((1.0 + THERMAL_DIFFUSION[i]) * dt / t + per_km(MOLECULAR_WEIGHT[i]))
            + wk * (dt / t + per_km(mixed_m))
            + flux);
    }
    out
}

/// ln nᵢ and its slope at each whole kilometre from 86 km to 1000 km: the slope above the
/// node (`slope`, what the kilometre starting there uses) and below it (`slope_below`, what
/// the kilometre ending there uses), different only at [`Z_MIXED`].
struct Table {
    ln_n: Vec<[f64; SPECIES]>,
    slope: Vec<[f64; SPECIES]>,
    slope_below: Vec<[f64; SPECIES]>,
}

/// The integration, done once.
fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// One RK4 step of [`STEP`] of ln nᵢ (N₂, O, O₂, Ar, He) from `z0` (km), every stage in the
/// form `mixed` says (see [`slopes`]).
fn rk4_step(z0: f64, y: &mut [f64; 5], mixed: bool) {
    let dens = |y: &[f64; 5]| y.map(f::exp);
    let add = |y: &[f64; 5], s: &[f64; 5], h: f64| -> [f64; 5] { core::array::from_fn(|i| y[i] + h * s[i]) };
    let k1 = slopes(z0, &dens(y), mixed);
    let k2 = slopes(z0 + 0.5 * STEP, &dens(&add(y, &k1, 0.5 * STEP)), mixed);
    let k3 = slopes(z0 + 0.5 * STEP, &dens(&add(y, &k2, 0.5 * STEP)), mixed);
    let k4 = slopes(z0 + STEP, &dens(&add(y, &k3, STEP)), mixed);
    for i in 0..5 {
        y[i] += STEP / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

fn build() -> Table {
    let nodes = (Z_END - Z7) as usize + 1;
    let per_node = (1.0 / STEP + 0.5) as usize;
    let mut ln_n = vec![[0.0; SPECIES]; nodes];
    let mut slope = vec![[0.0; SPECIES]; nodes];
    let mut slope_below = vec![[0.0; SPECIES]; nodes];
    // N₂, O, O₂, Ar and He upward from 86 km, as ln n (RK4 on d ln n/dZ).
    let mut y: [f64; 5] = AT_86_KM.map(f::log);
    let dens = |y: &[f64; 5]| y.map(f::exp);
    for k in 0..nodes {
        let z = Z7 + k as f64;
        ln_n[k][..5].copy_from_slice(&y);
        slope[k][..5].copy_from_slice(&slopes(z, &dens(&y), z < Z_MIXED));
        slope_below[k][..5].copy_from_slice(&slopes(z, &dens(&y), z <= Z_MIXED));
        if k + 1 == nodes {
            break;
        }
        // The whole kilometre is on one side of 100 km (a node).
        let mixed = z < Z_MIXED;
        for j in 0..per_node {
            rk4_step(z + j as f64 * STEP, &mut y, mixed);
        }
    }
    hydrogen(&mut ln_n, &mut slope);
    for (below, above) in slope_below.iter_mut().zip(&slope) {
        below[H] = above[H];
    }
    Table {
        ln_n,
        slope,
        slope_below,
    }
}

/// Atomic hydrogen, 150-1000 km. From 150 to 500 km the Standard's eq. 39, with the escape
/// flux φ: n_H(Z) = [n_H(500) − φ ∫₅₀₀^Z (T/T₅₀₀)^(1+α) e^τ / D_H dZ] (T₅₀₀/T)^(1+α) e^(−τ),
/// τ(Z) = ∫₅₀₀^Z g M_H/(R* T) dZ, D_H from the other species' total number density; above
/// 500 km, where the Standard gives n_H(500) as the base of the exosphere, diffusive
/// equilibrium (the bracket stays n_H(500)). Below 150 km the Standard gives no hydrogen
/// (stored as ln n = −∞: zero density).
fn hydrogen(ln_n: &mut [[f64; SPECIES]], slope: &mut [[f64; SPECIES]]) {
    let node = |z: f64| (z - Z7) as usize;
    let (t500, _) = temperature(500.0);
    let alpha = THERMAL_DIFFUSION[H];
    let background = |ln: &[f64; SPECIES]| -> f64 { ln[..5].iter().map(|l| f::exp(*l)).sum() };
    // Integrands at whole kilometres: τ' (1/km) and the flux integrand (s/m per km of dZ).
    let first = node(H_FROM_KM);
    let last = node(Z_END);
    let n_nodes = last - first + 1;
    let mut dtau = vec![0.0; n_nodes];
    let mut d_over = vec![0.0; n_nodes];
    for (j, k) in (first..=last).enumerate() {
        let z = Z7 + k as f64;
        let (t, _) = temperature(z);
        dtau[j] = 1000.0 * gravity(z) * MOLECULAR_WEIGHT[H] / (R_STAR * t);
        let d = DIFFUSION_A[H] / background(&ln_n[k]) * f::pow(t / 273.15, DIFFUSION_B[H]);
        d_over[j] = 1000.0 / d; // per km of dZ, in s/m
    }
    // Both integrals by the trapezoid rule on the 1 km grid, from 500 km both ways: the
    // integrands vary on scale heights of 50 km and more up here, so the rule's relative error
    // is of order (1 km / 50 km)² / 12 ≈ 3e-5, and hydrogen is at most a few per cent of the
    // mass.
    let mid = node(500.0) - first;
    let mut tau = vec![0.0; n_nodes];
    for j in mid + 1..n_nodes {
        tau[j] = tau[j - 1] + 0.5 * (dtau[j - 1] + dtau[j]);
    }
    for j in (0..mid).rev() {
        tau[j] = tau[j + 1] - 0.5 * (dtau[j] + dtau[j + 1]);
    }
    let integrand: Vec<f64> = (0..n_nodes)
        .map(|j| {
            let (t, _) = temperature(Z7 + (first + j) as f64);
            f::pow(t / t500, 1.0 + alpha) * f::exp(tau[j]) * d_over[j]
        })
        .collect();
    let mut integral = vec![0.0; n_nodes];
    // The flux integral, below 500 km only.
    for j in (0..mid).rev() {
        integral[j] = integral[j + 1] - 0.5 * (integrand[j] + integrand[j + 1]);
    }
    for k in 0..ln_n.len() {
        if k < first {
            ln_n[k][H] = f64::NEG_INFINITY;
            slope[k][H] = 0.0;
            continue;
        }
        let j = k - first;
        let z = Z7 + k as f64;
        let (t, dt) = temperature(z);
        let n = (H_AT_500_KM - H_FLUX * integral[j]) * f::pow(t500 / t, 1.0 + alpha) * f::exp(-tau[j]);
        ln_n[k][H] = f::log(n);
        // d ln n/dZ = −φ I'/(bracket) − (1+α) T'/T − τ' (no flux term above 500 km).
        let bracket = H_AT_500_KM - H_FLUX * integral[j];
        let flux_slope = if j > mid {
            0.0
        } else {
            -H_FLUX * integrand[j] / bracket
        };
        slope[k][H] = flux_slope - (1.0 + alpha) * dt / t - dtau[j];
    }
}

/// The number densities (1/m³) of N₂, O, O₂, Ar, He and H at `z` (km, 86 km and above).
#[must_use]
pub fn number_densities(z: f64) -> [f64; SPECIES] {
    let tab = table();
    let last = tab.ln_n.len() - 1;
    if z >= Z_END {
        // Diffusive equilibrium at the 1000 km temperature above the Standard's end.
        let (t, _) = temperature(Z_END);
        let r0 = R0;
        let dphi = G0 * r0 * r0 * (1.0 / (r0 + 1000.0 * Z_END) - 1.0 / (r0 + 1000.0 * z));
        return core::array::from_fn(|i| {
            f::exp(tab.ln_n[last][i] - MOLECULAR_WEIGHT[i] * dphi / (R_STAR * t))
        });
    }
    let x = (z - Z7).max(0.0);
    let k = (x as usize).min(last - 1);
    let u = x - k as f64;
    // Cubic Hermite on [k, k+1] (1 km) with the exact slopes at both ends.
    let (h00, h10, h01, h11) = (
        (1.0 + 2.0 * u) * (1.0 - u) * (1.0 - u),
        u * (1.0 - u) * (1.0 - u),
        u * u * (3.0 - 2.0 * u),
        u * u * (u - 1.0),
    );
    core::array::from_fn(|i| {
        let (y0, y1) = (tab.ln_n[k][i], tab.ln_n[k + 1][i]);
        if y0 == f64::NEG_INFINITY {
            return 0.0; // no hydrogen below 150 km
        }
        let (s0, s1) = (tab.slope[k][i], tab.slope_below[k + 1][i]);
        f::exp(h00 * y0 + h10 * s0 + h01 * y1 + h11 * s1)
    })
}

/// Kinetic temperature (K), pressure (Pa), density (kg/m³) and mean molecular weight
/// (kg/kmol) at geometric altitude `z_m` (m), 86 km and above.
#[must_use]
pub fn state(z_m: f64) -> (f64, f64, f64, f64) {
    let z = z_m / 1000.0;
    let (t, _) = temperature(z.min(Z_END));
    let n = number_densities(z);
    let total: f64 = n.iter().sum();
    let mass: f64 = n.iter().zip(MOLECULAR_WEIGHT).map(|(n, m)| n * m).sum::<f64>() / N_AVOGADRO;
    let pressure = total * K_BOLTZMANN * t;
    (t, pressure, mass, mass * N_AVOGADRO / total)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ln nᵢ at `z` (km) integrated from the node below it as the table is built (RK4 at
    /// [`STEP`]), the reference the interpolation is checked against.
    fn integrated(z: f64) -> [f64; 5] {
        let tab = table();
        let k = (z - Z7) as usize;
        let z_node = Z7 + k as f64;
        let mut y: [f64; 5] = core::array::from_fn(|i| tab.ln_n[k][i]);
        let steps = ((z - z_node) / STEP).round() as usize;
        for j in 0..steps {
            rk4_step(z_node + j as f64 * STEP, &mut y, z_node < Z_MIXED);
        }
        y
    }

    /// Between the nodes the cubic Hermite reproduces the integration to 1e-5 in ln n (a
    /// relative 1e-5 in each density, a fifth of the resolution of the five digits the
    /// Standard prints, 5e-5 at worst; the largest, 7e-6, is O's at 88.5 km), on
    /// both sides of 100 km, where the slope of ln n jumps: the kilometre below 100 km must
    /// end on the slope from below (with the slope from above, N₂ is off by 7e-4 at 99.5 km).
    #[test]
    fn interpolation_between_nodes_follows_the_integration_across_100_km() {
        for z in [88.5, 96.5, 99.25, 99.5, 99.75, 100.25, 100.5, 105.5, 130.5] {
            let n = number_densities(z);
            let y = integrated(z);
            for i in 0..5 {
                let off = (f::log(n[i]) - y[i]).abs();
                assert!(off < 1e-5, "species {i} at {z} km: ln n off by {off:e}");
            }
        }
    }
}
