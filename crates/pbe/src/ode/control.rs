//! One adaptive step: the step-size and order control of LSODE's `STODE` around the
//! [`Nordsieck`] kernels (Hindmarsh 1983; Radhakrishnan & Hindmarsh 1993, secs. 2.5-2.7).
//!
//! - Corrector: at most `MAXCOR = 3` evaluations. With the rate estimate
//!   `crate <- max(0.2 crate, del_m / del_{m-1})` (0.7 at the start), the iteration has converged
//!   when `del_m min(1, 1.5 crate) |gamma*_q| <= 0.5 / (q + 2)`. It has failed after three
//!   evaluations, or when `del` more than doubles; the attempt is then retried with `h / 4`.
//! - Error test: `dsm = |gamma*_q| ||e|| <= 1`. On failure `h` shrinks by the ratio the estimates
//!   give (at most to 0.2 from the second failure), possibly at order `q - 1`; after three failures
//!   the step restarts at order 1 with `h / 10` and a fresh derivative.
//! - After an accepted step, once `q + 1` steps have been taken at the current step and order,
//!   the step ratios allowed by the error estimates at orders `q - 1`, `q` and `q + 1`,
//!
//!   ```text
//!   rhdn = 1 / (1.3 ddn^(1/q) + 1.3e-6),         ddn = ||z_q|| / down(q),
//!   rhsm = 1 / (1.2 dsm^(1/(q+1)) + 1.2e-6),
//!   rhup = 1 / (1.4 dup^(1/(q+2)) + 1.4e-6),     dup = ||e_n - e_{n-1}|| / up(q),
//!   ```
//!
//!   are compared and the largest wins; nothing changes unless it is at least 1.1, in which case
//!   the next decision comes `q + 1` steps later (else 3). Growth is capped at 10 (at 1e4 before
//!   the first change, at 2 after a failure), and `|h| <= max_step`.
//! - Stability ([`super::stiffness`]): a step with a second evaluation estimates the dominant
//!   eigenvalue; on long runs held at the stability limit some steps take a second evaluation
//!   to get the estimate, and the stepper switches to a P(EC)^2 scheme whose candidate ratios are
//!   also capped by the real stability interval of each order ([`super::stability`]), back when
//!   that stops paying. Until a switch, everything above is LSODE's, except that probed steps take
//!   one more evaluation.

use super::adams::MAX_ORDER;
use super::error::{OdeError, RhsResult};
use super::newton::{ChordState, LinearSolver};
use super::nordsieck::Nordsieck;
use super::norm::{wrms, wrms_difference, BadWeight};
use super::solution::Status;
use super::stiffness::{
    StiffnessMonitor, BOUNDED_EVALUATIONS, MIN_HORIZON_STEPS, REDUCE_FRACTION, SAFETY,
};

/// Corrector evaluations per attempt (LSODE's `MAXCOR`).
const MAX_CORRECTOR_ITERATIONS: usize = 3;
/// Consecutive failures of one kind in one step before giving up (LSODE's `MXNCF`, and the
/// `KFLAG = -10` limit of the error test).
const MAX_FAILURES: u32 = 10;

/// What a corrector iteration achieved.
#[derive(Debug, Default)]
struct Corrected {
    converged: bool,
    /// The index of the last iteration (0: one evaluation).
    iterations: usize,
    /// The norm of the last change of the correction.
    del: f64,
    /// The norm of the correction (meaningful when `iterations > 0`).
    norm: f64,
    /// An eigenvalue estimate (functional iteration with two or more evaluations).
    estimate: Option<super::stiffness::Estimate>,
    /// Whether an evaluation was taken only for the estimate.
    probed: bool,
}

/// What one call of [`AdamsStepper::step`] achieved.
#[derive(Debug)]
pub(crate) enum StepOutcome {
    Accepted,
    Failed { status: Status, message: String },
}

/// The adaptive Adams integrator: the Nordsieck array plus LSODE's control state.
#[derive(Debug)]
pub(crate) struct AdamsStepper {
    pub nord: Nordsieck,
    rtol: f64,
    atol: Vec<f64>,
    /// `atol` when all its entries are equal (the weights then need no array).
    uniform_atol: Option<f64>,
    max_order: usize,
    min_step: f64,
    max_step: f64,
    /// Steps left at the current step size and order before the next decision (`IALTH`).
    steps_to_decision: usize,
    /// Largest step growth at the next change (`RMAX`).
    max_growth: f64,
    /// Corrector convergence-rate estimate (`CRATE`).
    conv_rate: f64,
    /// `e` of the step before a decision, for the order-increase estimate.
    acor_saved: Vec<f64>,
    /// Whether the error weights of the current `z_0` are usable.
    weights: Result<(), BadWeight>,
    /// Whether those weights wait in the Nordsieck array's second buffer (set with the update,
    /// made current at the start of the next step).
    weights_pending: bool,
    pub nsteps: usize,
    pub nfev: usize,
    pub nrejected: usize,
    pub ncorrector_failures: usize,
    pub last_order: usize,
    pub max_order_used: usize,
    pub last_step: f64,
    pub stiffness: StiffnessMonitor,
    /// The chord iteration's state (unused with functional iteration).
    pub chord: ChordState,
    /// The last output time: the horizon of [`super::stiffness`].
    t_last: f64,
}

impl AdamsStepper {
    /// Order 1 at `t0` with step `h0` (signed); `f0 = f(t0, y0)` counts as one evaluation.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        t0: f64,
        y0: &[f64],
        f0: &[f64],
        h0: f64,
        rtol: f64,
        atol: Vec<f64>,
        max_order: usize,
        min_step: f64,
        max_step: f64,
        t_last: f64,
    ) -> Self {
        let mut nord = Nordsieck::start(t0, y0, f0, h0);
        let weights = nord.set_weights(rtol, &atol);
        AdamsStepper {
            nord,
            weights,
            weights_pending: false,
            rtol,
            uniform_atol: atol.iter().all(|&a| a == atol[0]).then_some(atol[0]),
            atol,
            max_order,
            min_step,
            max_step,
            steps_to_decision: 2,
            max_growth: 1e4,
            conv_rate: 0.7,
            acor_saved: vec![0.0; y0.len()],
            nsteps: 0,
            nfev: 1,
            nrejected: 0,
            ncorrector_failures: 0,
            last_order: 0,
            max_order_used: 0,
            last_step: 0.0,
            stiffness: StiffnessMonitor::default(),
            chord: ChordState::default(),
            t_last,
        }
    }

    /// Takes one accepted step, retrying with smaller steps (and lower orders) as needed. With
    /// `t_stop`, a step that would pass it is shortened to end exactly on it.
    /// With `solver`, the corrector is solved by the chord iteration of [`super::newton`];
    /// without, by functional iteration.
    pub fn step<F>(
        &mut self,
        f: &mut F,
        mut solver: Option<&mut dyn LinearSolver>,
        t_stop: Option<f64>,
    ) -> Result<StepOutcome, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let t_old = self.nord.time();
        if self.weights_pending {
            self.nord.use_next_weights();
            self.weights_pending = false;
        }
        match self.weights {
            Ok(()) => {}
            Err(BadWeight::Zero(i)) => {
                return Ok(StepOutcome::Failed {
                    status: Status::ZeroErrorWeight,
                    message: zero_weight_message(t_old, i),
                })
            }
            Err(BadWeight::NonFinite(i)) => {
                return Err(OdeError::NonFinite {
                    t: t_old,
                    what: "state",
                    component: i,
                    value: self.nord.state()[i],
                })
            }
        }
        // Steps below a few units of rounding of t do not advance t meaningfully.
        let h_floor = self.min_step.max(4.0 * f64::EPSILON * t_old.abs());
        let mut error_failures = 0u32;
        let mut corrector_failures = 0u32;
        loop {
            let mut target = None;
            if let Some(ts) = t_stop {
                let h = self.nord.step_size();
                if (t_old + h * (1.0 + 4.0 * f64::EPSILON) - ts) * h > 0.0 {
                    self.nord.rescale((ts - t_old) / h);
                    self.steps_to_decision = self.nord.order() + 1;
                    target = Some(ts);
                }
            }
            let h = self.nord.step_size();
            let q = self.nord.order();
            let gamma = self.nord.coefficients().error_constant(q);
            let l0 = self.nord.coefficients().l(q)[0];
            let conit = 0.5 / (q + 2) as f64;
            let bounded = self.stiffness.bounded();
            self.nord.predict(target);
            let Corrected {
                converged,
                iterations,
                del,
                norm,
                estimate,
                probed,
            } = match solver {
                Some(ref mut s) => self.correct_newton(f, &mut **s, gamma, conit)?,
                None => self.correct_functional(f, q, h, l0, gamma, conit)?,
            };
            if !converged {
                self.ncorrector_failures += 1;
                corrector_failures += 1;
                self.nord.retract(t_old);
                self.max_growth = 2.0;
                if bounded {
                    self.stiffness.leave();
                }
                if solver.is_some() && !self.chord.current {
                    // An older setup: retry the same step with a fresh one (LSODE's ICF = 1).
                    self.chord.force = true;
                    continue;
                }
                if h.abs() <= h_floor * 1.00001 {
                    return Ok(self.too_small(t_old, h, h_floor, "the corrector did not converge"));
                }
                if corrector_failures == MAX_FAILURES {
                    return Ok(StepOutcome::Failed {
                        status: Status::RepeatedConvergenceFailures,
                        message: format!(
                            "at t = {t_old}, the corrector failed to converge {MAX_FAILURES} \
                             times in one step (last h = {h:e}); the problem is probably stiff"
                        ),
                    });
                }
                self.change_step(0.25, h_floor);
                continue;
            }

            // After the first iterate del is ||e|| itself.
            let acnrm = if iterations == 0 { del } else { norm };
            let dsm = acnrm * gamma;
            if dsm <= 1.0 {
                self.weights = self
                    .nord
                    .accept_and_weigh(self.rtol, &self.atol, self.uniform_atol);
                self.weights_pending = true;
                self.nsteps += 1;
                self.last_step = h;
                self.last_order = q;
                self.max_order_used = self.max_order_used.max(q);
                self.steps_to_decision -= 1;
                if solver.is_some() {
                    self.chord.current = false;
                    self.chord.steps_since += 1;
                } else {
                    let horizon = self.horizon_ok();
                    let t_new = self.nord.time();
                    let enter = self
                        .stiffness
                        .accepted(q, h, t_new, self.nfev, estimate, probed, horizon);
                    if enter && self.enter_bounded(h_floor) {
                        return Ok(StepOutcome::Accepted);
                    }
                }
                if self.beyond_bound(q, h) {
                    let rh = self.ratio_cap(q, h);
                    self.change_step(rh, h_floor);
                } else if self.steps_to_decision == 0 {
                    self.decide_after_success(dsm, h_floor);
                } else if self.steps_to_decision == 1 && q < self.max_order {
                    self.acor_saved.copy_from_slice(self.nord.correction());
                }
                return Ok(StepOutcome::Accepted);
            }

            // Error test failed.
            self.nrejected += 1;
            error_failures += 1;
            self.nord.retract(t_old);
            self.max_growth = 2.0;
            if h.abs() <= h_floor * 1.00001 {
                return Ok(self.too_small(t_old, h, h_floor, "the error test failed"));
            }
            if error_failures >= 3 {
                if error_failures == MAX_FAILURES {
                    return Ok(StepOutcome::Failed {
                        status: Status::RepeatedErrorTestFailures,
                        message: format!(
                            "at t = {t_old}, the error test failed {MAX_FAILURES} times in one \
                             step (last h = {h:e})"
                        ),
                    });
                }
                // The history is not to be trusted: restart at order 1.
                self.stiffness.leave();
                let rh = 0.1f64.max(h_floor / h.abs());
                self.nord.restart(f, h * rh)?;
                self.nfev += 1;
                self.steps_to_decision = 5;
                continue;
            }
            let (new_q, mut rh) = self.choose(dsm, 0.0);
            if new_q < q {
                rh = rh.min(1.0);
                self.nord.lower_order();
            }
            if error_failures >= 2 {
                rh = rh.min(0.2);
            }
            self.change_step(rh, h_floor);
        }
    }

    /// LSODE's functional iteration (with the probes and the P(EC)^2 scheme of
    /// [`super::stiffness`]) on the predicted array.
    fn correct_functional<F>(
        &mut self,
        f: &mut F,
        q: usize,
        h: f64,
        l0: f64,
        gamma: f64,
        conit: f64,
    ) -> Result<Corrected, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let bounded = self.stiffness.bounded();
        let min_evaluations = self.stiffness.min_evaluations();
        let mut converged = false;
        let mut del_prev = 0.0;
        let mut del = 0.0;
        let mut norm = 0.0;
        let mut iterations = 0;
        let mut estimate = None;
        // Whether an evaluation was taken that LSODE's test would not have asked for.
        let mut probed = false;
        for m in 0..MAX_CORRECTOR_ITERATIONS {
            let last = bounded && m + 1 == BOUNDED_EVALUATIONS;
            let c = self.nord.evaluate_and_correct(f, m, last)?;
            (del, norm) = (c.del, c.norm);
            self.nfev += 1;
            if !del.is_finite() {
                if !self.nord.derivative_is_finite() {
                    return Err(self.nord.non_finite_error());
                }
                // The iterate overflowed the weights: a diverging iteration.
                break;
            }
            iterations = m;
            if m > 0 {
                // A probe's evaluation is not LSODE's: it leaves the rate estimate alone, so
                // the iteration counts of the following steps are not disturbed.
                if !probed {
                    self.conv_rate = (0.2 * self.conv_rate).max(del / del_prev);
                }
                estimate = Some(self.stiffness.estimate(q, h, l0, del, del_prev, c.dot));
            }
            if bounded {
                // P(EC)^2: a fixed number of evaluations, unless the iteration diverges.
                if m >= 1 && del > 2.0 * del_prev {
                    break;
                }
                if m + 1 == BOUNDED_EVALUATIONS {
                    converged = true;
                    break;
                }
            } else {
                let dcon = del * (1.5 * self.conv_rate).min(1.0) * gamma / conit;
                if dcon <= 1.0 {
                    if m + 1 >= min_evaluations {
                        converged = true;
                        break;
                    }
                    probed = true;
                }
                if m >= 1 && del > 2.0 * del_prev {
                    break;
                }
            }
            del_prev = del;
        }
        Ok(Corrected {
            converged,
            iterations,
            del,
            norm,
            estimate,
            probed,
        })
    }

    /// The chord iteration of [`super::newton`] on the predicted array, after a setup of
    /// `solver` when one is due.
    fn correct_newton<F>(
        &mut self,
        f: &mut F,
        solver: &mut dyn LinearSolver,
        gamma: f64,
        conit: f64,
    ) -> Result<Corrected, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let q = self.nord.order();
        let g = self.nord.step_size() * self.nord.coefficients().l(q)[0];
        let t = self.nord.time();
        if self.chord.force || self.chord.needs_setup(g) {
            solver
                .setup(t, self.nord.state(), g)
                .map_err(|source| OdeError::Rhs { t, source })?;
            self.chord.gamma = g;
            self.chord.steps_since = 0;
            self.chord.current = true;
            self.chord.force = false;
            self.chord.setups += 1;
            self.chord.rho = solver.spectral_radius();
            self.conv_rate = 0.7;
        }
        let mut c = Corrected::default();
        let mut del_prev = 0.0;
        for m in 0..MAX_CORRECTOR_ITERATIONS {
            let r = self.nord.newton_correct(f, solver, m)?;
            self.nfev += 1;
            self.chord.solves += 1;
            (c.del, c.norm) = (r.del, r.norm);
            if !(r.del.is_finite() && r.norm.is_finite()) {
                if !self.nord.derivative_is_finite() {
                    return Err(self.nord.non_finite_error());
                }
                break;
            }
            c.iterations = m;
            if m > 0 {
                self.conv_rate = (0.2 * self.conv_rate).max(r.del / del_prev);
            }
            let dcon = r.del * (1.5 * self.conv_rate).min(1.0) * gamma / conit;
            if dcon <= 1.0 {
                c.converged = true;
                break;
            }
            if m >= 1 && r.del > 2.0 * del_prev {
                break;
            }
            del_prev = r.del;
        }
        // After the first solve del = norm = ||e||.
        Ok(c)
    }

    /// The order and step ratio with the largest `rh` among orders `q - 1`, `q` and (when
    /// `rhup > 0`) `q + 1`; in the bounded mode each ratio is first capped by its order's
    /// stability interval.
    fn choose(&self, dsm: f64, rhup: f64) -> (usize, f64) {
        let q = self.nord.order();
        let (rhdn, rhsm, rhup) = self.ratios(dsm, rhup);
        if self.stiffness.bounded() || self.chord.rho.is_some() {
            let h = self.nord.step_size();
            let cap = |order: usize, rh: f64| rh.min(self.ratio_cap(order, h));
            let rhdn = if q > 1 { cap(q - 1, rhdn) } else { 0.0 };
            let rhup = if rhup > 0.0 { cap(q + 1, rhup) } else { 0.0 };
            pick(q, rhdn, cap(q, rhsm), rhup)
        } else {
            pick(q, rhdn, rhsm, rhup)
        }
    }

    /// The largest step ratio that keeps order `q` inside its stability bound: in the bounded
    /// mode that of [`super::stiffness`]; with the chord iteration and a spectral radius `rho`,
    /// `SAFETY beta(q, SOLVED) / (|h| rho)`; else infinite.
    fn ratio_cap(&self, q: usize, h: f64) -> f64 {
        if self.stiffness.bounded() {
            return self.stiffness.ratio_cap(q, h);
        }
        match self.chord.rho {
            Some(rho) if rho > 0.0 => SAFETY * self.stiffness.solved_cap(q) / (h.abs() * rho),
            _ => f64::INFINITY,
        }
    }

    /// Whether a step of `h` at order `q` is beyond [`REDUCE_FRACTION`] of its stability bound
    /// (it is then reduced to the bound at once).
    fn beyond_bound(&self, q: usize, h: f64) -> bool {
        if self.stiffness.bounded() {
            return self.stiffness.beyond_bound(q, h);
        }
        self.ratio_cap(q, h) < SAFETY / REDUCE_FRACTION
    }

    /// LSODE's `rhdn`, `rhsm` (from `dsm`) and `rhup` (given) for the current order.
    fn ratios(&self, dsm: f64, rhup: f64) -> (f64, f64, f64) {
        let q = self.nord.order();
        let rhsm = 1.0 / (1.2 * dsm.powf(1.0 / (q + 1) as f64) + 1.2e-6);
        let rhdn = if q > 1 {
            let coef = self.nord.coefficients();
            let ddn = wrms(self.nord.top_column(), &self.nord.inv_w) / coef.down(q);
            1.0 / (1.3 * ddn.powf(1.0 / q as f64) + 1.3e-6)
        } else {
            0.0
        };
        (rhdn, rhsm, rhup)
    }

    /// Whether at least [`MIN_HORIZON_STEPS`] steps of the current size remain.
    fn horizon_ok(&self) -> bool {
        (self.t_last - self.nord.time()).abs() >= MIN_HORIZON_STEPS * self.nord.step_size().abs()
    }

    /// Switches to the bounded mode after the confirming estimates, if that pays: the stability
    /// bound of order `q` or `q - 1` gives a step per evaluation at least 10 % longer than LSODE's
    /// scheme achieved over the last steps. The error estimates of a run held at the stability
    /// limit measure the growing parasitic mode, not the truncation error, so the first bounded
    /// step takes the bound and leaves accuracy to the error test. Returns whether it switched.
    fn enter_bounded(&mut self, h_floor: f64) -> bool {
        let q = self.nord.order();
        let h = self.nord.step_size();
        let rho = self.stiffness.latest_rho();
        let bound = |order: usize| {
            SAFETY * self.stiffness.beta(order, BOUNDED_EVALUATIONS) / (h.abs() * rho)
        };
        let (new_q, rh) = if q > 1 && bound(q - 1) > bound(q) {
            (q - 1, bound(q - 1))
        } else {
            (q, bound(q))
        };
        let pays = rh * h.abs() / BOUNDED_EVALUATIONS as f64 > 1.1 * self.stiffness.reach();
        if !pays {
            return false;
        }
        self.stiffness.enter(rho);
        if new_q < q {
            self.nord.lower_order();
        }
        self.max_growth = self.max_growth.max(10.0);
        self.change_step(rh, h_floor);
        true
    }

    /// The decision after `q + 1` accepted steps at the same step size and order.
    fn decide_after_success(&mut self, dsm: f64, h_floor: f64) {
        let q = self.nord.order();
        let rhup = if q < self.max_order {
            let coef = self.nord.coefficients();
            let difference =
                wrms_difference(self.nord.correction(), &self.acor_saved, &self.nord.inv_w);
            let dup = difference / coef.up(q);
            1.0 / (1.4 * dup.powf(1.0 / (q + 2) as f64) + 1.4e-6)
        } else {
            0.0
        };
        let (mut new_q, mut rh) = self.choose(dsm, rhup);
        let h = self.nord.step_size();
        if self.stiffness.bounded() && self.stiffness.not_paying(rh * h) {
            // Back to LSODE's scheme and its choice, from a step at which one evaluation is
            // stable (the bounded step would make the functional iteration converge slowly).
            let rho = self.stiffness.rho_bound();
            self.stiffness.leave();
            (new_q, rh) = self.choose(dsm, rhup);
            rh = rh.min(SAFETY * self.stiffness.beta(new_q, 1) / (h.abs() * rho));
            if new_q > q {
                self.nord.raise_order();
            } else if new_q < q {
                self.nord.lower_order();
            }
            self.change_step(rh, h_floor);
            return;
        }
        if rh < 1.1 {
            self.steps_to_decision = 3;
            let horizon = self.horizon_ok();
            self.stiffness.kept(horizon);
            return;
        }
        debug_assert!(new_q <= MAX_ORDER);
        if new_q > q {
            self.nord.raise_order();
        } else if new_q < q {
            self.nord.lower_order();
        }
        self.change_step(rh, h_floor);
        self.max_growth = 10.0;
    }

    /// `h <- rh h`, bounded below by the floor, above by the growth cap and `max_step`; the next
    /// decision comes after `q + 1` steps.
    fn change_step(&mut self, rh: f64, h_floor: f64) {
        let h = self.nord.step_size().abs();
        let mut rh = rh.max(h_floor / h).min(self.max_growth);
        rh /= (h * rh / self.max_step).max(1.0);
        self.nord.rescale(rh);
        self.steps_to_decision = self.nord.order() + 1;
    }

    fn too_small(&self, t: f64, h: f64, h_floor: f64, why: &str) -> StepOutcome {
        StepOutcome::Failed {
            status: Status::StepTooSmall,
            message: format!(
                "at t = {t}, {why} with |h| = {:e} at its lower limit {h_floor:e} \
                 (min_step or 4 eps |t|)",
                h.abs()
            ),
        }
    }
}

/// LSODE's choice among the three ratios (ties go to the current order, then to `q - 1`).
fn pick(q: usize, rhdn: f64, rhsm: f64, rhup: f64) -> (usize, f64) {
    if rhsm >= rhup {
        if rhsm >= rhdn {
            (q, rhsm)
        } else {
            (q - 1, rhdn)
        }
    } else if rhup > rhdn {
        (q + 1, rhup)
    } else {
        (q - 1, rhdn)
    }
}

/// Why a zero weight stops the run.
pub(crate) fn zero_weight_message(t: f64, i: usize) -> String {
    format!(
        "at t = {t}, component {i} has atol = 0 and y = 0: its error weight is zero; give it a \
         positive atol"
    )
}
