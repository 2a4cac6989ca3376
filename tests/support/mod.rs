//! Helpers shared by the integration tests.

use aloft::check;
use aloft::integrate::Tolerances;
use aloft::scenario::{IntegratorSpec, Scenario};

/// Check-case `id` integrated with adaptive Dormand–Prince at `rtol = atol = tol`
/// (steps of at most 1 s) instead of its RK4.
#[must_use]
pub fn with_dopri(id: &str, tol: f64) -> Scenario {
    let mut s = check::case_scenario(id).unwrap();
    s.integrator = IntegratorSpec::DormandPrince(Tolerances {
        rtol: tol,
        atol: tol,
        max_step: 1.0,
        initial_step: 1e-3,
    });
    s
}
