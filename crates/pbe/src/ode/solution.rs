//! What [`super::solve_adams`] returns: the outputs, how the run ended, and its statistics.

/// How the integration ended. Anything but `Success` comes with the outputs reached so far.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Every requested time was reached.
    Success,
    /// `max_steps` accepted steps were taken before the last output.
    MaxStepsReached,
    /// The step size had to fall below `min_step` or below the rounding limit `4 eps |t|`
    /// (repeated error-test or corrector failures there; often a singularity).
    StepTooSmall,
    /// Ten consecutive error-test failures in one step.
    RepeatedErrorTestFailures,
    /// Ten consecutive corrector convergence failures in one step (a stiff problem needs a stiff
    /// method).
    RepeatedConvergenceFailures,
    /// A component with zero absolute tolerance reached zero, so its error weight vanished.
    ZeroErrorWeight,
}

/// Counters of a run (LSODE's `IWORK`/`RWORK` outputs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OdeStats {
    /// Accepted steps.
    pub nsteps: usize,
    /// Right-hand-side evaluations, including the one at `t0`.
    pub nfev: usize,
    /// Steps rejected by the error test.
    pub nrejected: usize,
    /// Step attempts rejected because the functional iteration did not converge.
    pub ncorrector_failures: usize,
    /// Order of the last accepted step (0 if none).
    pub order: usize,
    /// Highest order used by an accepted step.
    pub max_order_used: usize,
    /// Size of the last accepted step (signed; 0 if none).
    pub last_step: f64,
    /// Whether, over the last part of the run, the step size was held near the real stability
    /// boundary of the scheme used (`h |lambda|_max ~ beta(q, m)`) rather than set by the error
    /// test. The criterion and its measured values are in [`super::stiffness`]. A stiff method
    /// would take far fewer steps on such a problem.
    pub stability_limited: bool,
    /// Accepted steps taken by the stability-bounded P(EC)^2 scheme (see [`super::stiffness`]).
    pub bounded_steps: usize,
    /// Steps that took a second corrector evaluation only to estimate the dominant eigenvalue.
    pub probes: usize,
    /// The latest estimate of the dominant eigenvalue's magnitude `|lambda|_max`, 1/time units
    /// (0 if no step took two corrector evaluations). With the chord iteration: the solver's
    /// spectral radius at the last setup (0 if it gives none).
    pub rho: f64,
    /// Setups of the linear solver (chord iteration only; else 0).
    pub setups: usize,
    /// Linear solves, one per corrector evaluation (chord iteration only; else 0).
    pub solves: usize,
}

/// The solution at the requested times.
#[derive(Clone, Debug, PartialEq)]
pub struct OdeSolution {
    /// The output times reached (all of `t_out` on success).
    pub t: Vec<f64>,
    /// Row-major: `y[k * n + i]` is component `i` at `t[k]`.
    pub y: Vec<f64>,
    /// Number of components.
    pub n: usize,
    /// How the run ended.
    pub status: Status,
    /// Empty on success, otherwise what happened, where and with which step.
    pub message: String,
    /// Counters.
    pub stats: OdeStats,
}

impl OdeSolution {
    /// The state at output `k`.
    pub fn y_at(&self, k: usize) -> &[f64] {
        &self.y[k * self.n..(k + 1) * self.n]
    }

    /// Whether every requested time was reached.
    pub fn success(&self) -> bool {
        self.status == Status::Success
    }
}
