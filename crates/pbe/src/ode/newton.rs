//! The Adams-Moulton corrector solved by a chord (simplified Newton) iteration, with a linear
//! solve supplied by the caller: LSODE's `METH = 1` with `MITER != 0` (Radhakrishnan & Hindmarsh
//! 1993, sec. 2.3; Hindmarsh 1983).
//!
//! The corrector of order `q` asks for the correction `e` of `z_1` with
//!
//! ```text
//! G(e) = h f(t_{n+1}, z_0 + l_0 e) - z_1 - e = 0          (z predicted).
//! ```
//!
//! Functional iteration (`e <- h f(z_0 + l_0 e) - z_1`) converges only while `h l_0 ||J||` is
//! well below 1, which on a stiff problem bounds the step by the iteration rather than by the
//! formula. The chord iteration solves the same equation with the matrix `M = I - gamma J`,
//! `gamma = h l_0`, `J ~ df/dy`:
//!
//! ```text
//! M d = h f(t_{n+1}, z_0 + l_0 e^(m)) - z_1 - e^(m),    e^(m+1) = e^(m) + d,    e^(0) = 0,
//! ```
//!
//! so the converged step is the Adams-Moulton formula itself, whatever `h J`: orders 1 and 2
//! (backward Euler, the trapezoidal rule) are A-stable, and orders 3 to 12 have the real
//! intervals `beta(q, SOLVED)` of [`super::stability`] (6, 3, 1.84, 1.18, ... for `q = 3, 4, 5, 6`),
//! 5 to 10 times those of the functional iteration's P(EC)^2.
//!
//! # The iteration
//!
//! - Convergence test and rate estimate are LSODE's (as in [`super::control`]): `crate <-
//!   max(0.2 crate, del_m / del_{m-1})`, converged when `del_m min(1, 1.5 crate) |gamma*_q| <=
//!   0.5 / (q + 2)`, at most three solves; `crate = 0.7` after each [`LinearSolver::setup`].
//! - `setup` is called on the first step, when `gamma` differs from the one of the last setup by
//!   more than 30 %, 20 steps after the last one, and after a failed iteration with an older
//!   setup (the step is then retried with the same `h`). A failure right after a setup retries
//!   with `h / 4`.
//! - With `J` exact on a linear problem, one solve gives the converged correction; the test
//!   then usually passes at the first or second solve.
//!
//! # Stability of orders >= 3
//!
//! When [`LinearSolver::spectral_radius`] gives `rho >= |lambda|` for the eigenvalues of `J`
//! (assumed real and negative, as for the population balance), the step and order selection of
//! [`super::control`] caps every candidate order's ratio by `SAFETY beta(q', SOLVED) / (|h| rho)`
//! and the order with the largest step wins, so the stiff phase runs at order 2 or 3 with steps
//! many times `1 / rho`, and at higher orders only where the error test asks for smaller steps
//! anyway. Without `rho` the steps are the error test's alone (LSODE's behaviour).
//!
//! The linear algebra is the caller's: dense LU, banded, or (for the population balance, whose
//! breakup matrix is triangular) a substitution in O(nonzeros), see
//! `crate::kernel::BreakupOperator::solve_shifted`.

use super::error::RhsResult;

/// The linear algebra of the chord iteration: solves with `M = I - gamma J`, `J ~ df/dy`.
///
/// Errors returned by either method stop the integration as [`super::OdeError::Rhs`].
pub trait LinearSolver {
    /// Prepares solves with `M = I - gamma J(t, y)` (`gamma = h l_0`, units of `t`): evaluates
    /// or reuses `J`, and factors `M`. Called at `t_{n+1}` with the predicted `y`; see the module
    /// docs for when.
    fn setup(&mut self, t: f64, y: &[f64], gamma: f64) -> RhsResult;

    /// Overwrites `b` with `M^{-1} b` for the `M` of the last [`Self::setup`].
    fn solve(&mut self, b: &mut [f64]) -> RhsResult;

    /// An upper bound on `|lambda|` over the eigenvalues of `J` at the last setup, 1/units of
    /// `t`, when known. It keeps the steps of orders >= 3 inside their real stability intervals.
    /// Default: unknown.
    fn spectral_radius(&self) -> Option<f64> {
        None
    }
}

/// Relative change of `gamma` since the last setup beyond which a new one is made (LSODE's
/// `CCMAX`).
pub(crate) const GAMMA_CHANGE: f64 = 0.3;
/// Steps between setups at most (LSODE's `MSBP`).
pub(crate) const STEPS_BETWEEN_SETUPS: usize = 20;

/// The chord iteration's bookkeeping, one per integration.
#[derive(Clone, Debug, Default)]
pub(crate) struct ChordState {
    /// `gamma` of the last setup (0: none yet).
    pub gamma: f64,
    /// Accepted steps since the last setup.
    pub steps_since: usize,
    /// Whether the last setup was made for the current attempt.
    pub current: bool,
    /// Whether the next attempt must make a setup (after a failed iteration).
    pub force: bool,
    /// The solver's `rho`, from the last setup.
    pub rho: Option<f64>,
    pub setups: usize,
    pub solves: usize,
}

impl ChordState {
    /// Whether the attempt with `gamma` needs a setup.
    pub fn needs_setup(&self, gamma: f64) -> bool {
        self.setups == 0
            || (gamma / self.gamma - 1.0).abs() > GAMMA_CHANGE
            || self.steps_since >= STEPS_BETWEEN_SETUPS
    }
}
