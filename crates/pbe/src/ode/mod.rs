//! A general non-stiff ODE integrator: variable-step, variable-order (1 ..= 12) Adams-Moulton in
//! Nordsieck form with functional iteration, as LSODE's `MF = 10` (Hindmarsh 1983, "ODEPACK, a
//! systematized collection of ODE solvers"; Radhakrishnan & Hindmarsh 1993, "Description and use
//! of LSODE", LLNL UCRL-ID-113855).
//!
//! ```text
//! y' = f(t, y),   y(t0) = y0,   y in R^n
//! ```
//!
//! [`solve_adams`] returns `y` at requested times; [`Nordsieck`] is the fixed-step, fixed-order
//! kernel underneath (the same predictor and corrector code), usable on its own.
//! [`solve_adams_newton`] runs the same formulas, start, error control and output with the
//! corrector solved by a chord (simplified Newton) iteration on a caller-supplied
//! [`LinearSolver`] for `I - h l_0 J` (LSODE's `METH = 1`, `MITER != 0`; [`newton`]): steps are
//! then no longer bounded by the convergence of functional iteration, and with a spectral radius
//! each order's step is capped by the real stability interval of the Adams-Moulton formula
//! itself ([`stability::StabilityIntervals::solved_cap`]). Everything below describes the
//! functional iteration unless it says otherwise.
//!
//! # Method
//!
//! - **History.** The Nordsieck array `z_j = h^j y^(j)(t_n) / j!`, `j = 0 ..= q` ([`nordsieck`]).
//!   "Order `q`" is LSODE's: the Adams-Moulton formula of order `q` (global error `O(h^q)`; order 1
//!   is backward Euler, order 2 the trapezoidal rule), held in `q + 1` columns.
//! - **Step.** Predict by the Taylor (Pascal-triangle) shift ([`pascal`]), correct by at most three
//!   fixed-point iterations `e = h f(t_{n+1}, y) - z_1`, `y = z_0 + l_0 e`, update `z += e l` with
//!   the coefficient vectors of [`adams`] (LSODE's `CFODE`).
//! - **Error control.** The local error estimate `|gamma*_q| e` must be at most 1 in the weighted
//!   RMS norm with `w_i = rtol |y_i| + atol_i`, the weights taken at the start of each step
//!   ([`norm`]).
//! - **Start.** Order 1 with `z_1 = h0 f(t0, y0)` and LSODE's `h0` ([`initial_step`]) unless
//!   `first_step` is given. The order then rises one at a time: after `q + 1` steps at order `q`
//!   the controller may raise it, the estimate for order `q + 1` coming from the corrections of
//!   the last two steps.
//! - **Step and order selection** ([`control`], LSODE's `STODE`). After every `q + 1` steps at a
//!   given step and order, the ratios `rhdn`, `rhsm`, `rhup` for orders `q - 1`, `q`, `q + 1`
//!   (safety factors 1.3, 1.2, 1.4; exponents `1/q`, `1/(q+1)`, `1/(q+2)`) are compared; the
//!   largest wins if it is at least 1.1. An error-test failure shrinks `h` (and maybe `q`); the
//!   third in a row restarts at order 1 with `h / 10`; a corrector failure retries with `h / 4`.
//! - **Output.** Each `t_out` is interpolated from the Nordsieck polynomial of the step that covers
//!   it (LSODE's `INTDY`). With `stop_at_last_output` (default) the step that would pass the last
//!   output is shortened to end on it, so `f` is never evaluated beyond it (LSODE's `TCRIT`).
//! - **Stability.** A non-stiff method on a stiff problem takes steps with `h |lambda|` at the
//!   edge of its real stability interval (tabulated, from the coefficients, in [`stability`]),
//!   whatever the error test would allow. Steps with a second corrector evaluation estimate
//!   `|lambda|_max` for free; on long runs held there the stepper probes for the estimate and
//!   switches to a P(EC)^2 scheme with every order's step capped by its interval, three to ten
//!   times longer than LSODE's at one evaluation ([`stiffness`]). [`OdeStats`] reports the
//!   diagnosis.
//!
//! The work arrays are allocated once per call; a step allocates nothing. Each of its O(q n)
//! passes (prediction, correction, update with the next step's weights) reads and writes every
//! array once ([`pascal`], `corrector`, `update`); systems of at least 32 768 components run them
//! on rayon's threads in fixed pieces, so the numbers do not depend on the thread count
//! (`parallel`). On x86-64 processors with AVX2 these passes run in a copy compiled for AVX2,
//! chosen at run time, with the same numbers bit for bit (`crate::simd`).
//!
//! # Checks
//!
//! The step sequence is `DLSODE`'s (`MF = 10`) step for step: on `y' = -y^2` and on a
//! 10-component linear system, the same numbers of steps and evaluations and the same outputs to
//! 15 digits (`tests::step_sequence_matches_dlsode`; no probe and no bounded step happen on those
//! runs, `regression_stability_limit`). The fixed-order kernel converges at order `q` for
//! `q = 1 ..= 12` (`nordsieck::tests`); the stability intervals are checked against fixed steps
//! of that kernel (`stability::tests`). The paper's P = 100 population balance takes 3341 steps
//! and 6530 evaluations instead of LSODE's 17 055 and 19 858, within 1.4 tolerances of the exact
//! solution (`regression_stability_limit`).
//!
//! # Input
//!
//! `y0` must have at least one component. Invalid options or times give
//! [`OdeError::InvalidArgument`] naming the argument; see [`solve_adams`] for the rest.

pub mod adams;
pub mod control;
mod corrector;
mod error;
pub mod initial_step;
pub mod newton;
pub mod nordsieck;
pub mod norm;
mod options;
mod parallel;
pub mod pascal;
mod solution;
mod solve;
pub mod stability;
pub mod stiffness;
mod update;

#[cfg(test)]
mod regression_stability_limit;
#[cfg(test)]
mod tests;

pub use adams::{AdamsCoefficients, MAX_ORDER};
pub use error::{OdeError, RhsResult};
pub use newton::LinearSolver;
pub use nordsieck::Nordsieck;
pub use options::{AdamsOptions, Atol, MIN_RTOL};
pub use solution::{OdeSolution, OdeStats, Status};
pub use solve::{solve_adams, solve_adams_newton};
