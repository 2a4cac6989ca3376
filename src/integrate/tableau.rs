//! Butcher tableaux as constants.

/// Classic Runge–Kutta 4.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rk4Tableau;

impl Rk4Tableau {
    /// Nodes.
    pub const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
    /// Stage matrix (lower triangular).
    pub const A: [[f64; 4]; 4] = [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ];
    /// Weights.
    pub const B: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];
}

/// Dormand–Prince 5(4), "DOPRI5" (Dormand & Prince 1980; Hairer, Nørsett & Wanner table
/// II.5.2). First same as last: the 7th row of `A` is the 5th-order weights.
#[derive(Clone, Copy, Debug, Default)]
pub struct DormandPrince54;

impl DormandPrince54 {
    /// Nodes.
    pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    /// Stage matrix (lower triangular).
    pub const A: [[f64; 7]; 7] = [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
            0.0,
        ],
    ];
    /// 5th-order weights (equal to the last row of `A`).
    pub const B: [f64; 7] = Self::A[6];
    /// Error weights b − b̂ (5th minus embedded 4th order).
    pub const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    /// Coefficients of the continuous extension (Hairer's `d1..d7`, Shampine 1986).
    pub const D: [f64; 7] = [
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_sum_to_nodes() {
        for (row, c) in DormandPrince54::A.iter().zip(DormandPrince54::C) {
            assert!((row.iter().sum::<f64>() - c).abs() < 1e-15);
        }
        for (row, c) in Rk4Tableau::A.iter().zip(Rk4Tableau::C) {
            assert!((row.iter().sum::<f64>() - c).abs() < 1e-15);
        }
    }

    #[test]
    fn weights_are_consistent() {
        assert!((DormandPrince54::B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((Rk4Tableau::B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // Both embedded solutions are consistent, so the error weights sum to zero,
        // and the continuous extension vanishes for a constant derivative.
        assert!(DormandPrince54::E.iter().sum::<f64>().abs() < 1e-15);
        assert!(DormandPrince54::D.iter().sum::<f64>().abs() < 1e-12);
        // Fifth order condition Σ b c⁴ = 1/5.
        let s: f64 = DormandPrince54::B
            .iter()
            .zip(DormandPrince54::C)
            .map(|(b, c)| b * c.powi(4))
            .sum();
        assert!((s - 0.2).abs() < 1e-15);
    }
}
