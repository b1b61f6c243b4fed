//! Steps held by stability: the estimate of the dominant eigenvalue, the switch to a
//! stability-bounded P(EC)^2 scheme, and the `stability_limited` diagnosis.
//!
//! # The eigenvalue estimate
//!
//! When a step takes a second corrector evaluation, the last two changes of the correction are
//! `d_1 = e^(1) - e^(0)` and `d_2 = e^(2) - e^(1) = h (f(y^(1)) - f(y^(0)))` with
//! `y^(1) - y^(0) = l_0 d_1`, so
//!
//! ```text
//! rho = ||d_2|| / (|h| l_0 ||d_1||) = ||f(y^(1)) - f(y^(0))|| / ||y^(1) - y^(0)||,
//! cos = <d_2, d_1> / (||d_2|| ||d_1||)
//! ```
//!
//! in the weighted norm of the error test, at no extra cost (`rho` is LSODA's Lipschitz estimate
//! `PDEST`, Petzold 1983). For a linear problem `d_2 = h l_0 J d_1`; when the correction is
//! dominated by the eigenvector of a real negative eigenvalue, as it is once a parasitic mode
//! grows at the stability limit, `rho` is its magnitude and `cos = -1`. An estimate is *positive*
//! when `cos <= -0.9` and `|h| rho >= 0.8 beta_PEC(q)`: the step was at the real stability
//! boundary of LSODE's usual one-evaluation scheme ([`super::stability`]).
//!
//! Measured: on the paper's P = 100 population balance LSODE sits at `q = 4` with
//! `|h| rho = 0.196`, 1.24 times the PEC boundary 0.158, and the estimates repeat the largest rate,
//! 0.0895/s, to four digits with `cos = -1.000`; on `y' = -1000 (y - cos t)`, `rho = 1000` and
//! `cos = -1`. On Kepler's problem and the rotation `rho` scatters over a factor 10 to 100 from one
//! estimate to the next, and `cos` takes any value in `[-1, 1]`: near a zero of one component its
//! weight dominates the norm, and the quotient of a rotation can then look real (an entry on that
//! evidence made the rotation's solution grow 600-fold in 5000 time units at rtol 1e-3).
//!
//! # Probes
//!
//! LSODE's convergence test usually stops after one evaluation, so a run can sit at the stability
//! limit without ever producing an estimate (P = 100 000: 3707 steps, none after the start). When
//! the controller decides to keep `h` (all ratios below 1.1), the next step is made to take a
//! second evaluation (a *probe*) unless an estimate arrived since the previous such decision; after
//! a negative estimate the number of keep-decisions to wait doubles (up to 256), after a positive
//! one the next steps probe again to confirm. A probe's evaluation does not update LSODE's
//! convergence-rate estimate, so the iteration counts of the following steps are LSODE's.
//!
//! # The stability-bounded mode
//!
//! Three consecutive positive estimates within 1 % of each other, on a run whose step has not
//! grown over the last [`STALL_STEPS`] steps, switch the stepper to P(EC)^2 (exactly two
//! evaluations per step, no convergence test), whose interval is three to ten times that of PEC,
//! if that pays: the bound at order `q` or `q - 1` must give a step per evaluation 10 % longer
//! than LSODE's scheme achieved over the last [`REACH_STEPS`] steps. The error estimates at the
//! stability limit measure the growing parasitic mode, not the truncation error, so the switch
//! takes the bound and leaves accuracy to the error test.
//!
//! Every bounded step yields an estimate, but once the parasitic mode is damped the correction is
//! mostly truncation error of slow modes and the quotient falls below `|lambda|_max` (on the
//! paper's case: median 0.066/s against 0.0895/s, gaps of up to 500 steps between estimates
//! within 5 % of it, none at all once the fast classes have underflowed to zero). An instability
//! of a mode that holds nothing is invisible until it has grown, so the bound `rho_b` never falls
//! while the mode lasts (a bound that forgot after 1000 steps let `h` reach 1.5 to 6 times the
//! interval there, paid for by error-test failures); it rises to any value seen on two
//! consecutive steps within 1 % (the dominant eigenvector repeats its quotient, a transient of the
//! non-normal Jacobian of the population balance, up to 1.33 times `|lambda|_max`, usually not).
//!
//! The step and order selection is LSODE's with every candidate order's ratio capped by
//! `SAFETY beta_2(q') / (|h| rho_b)` (`SAFETY` = 0.85: closer to the boundary the damped parasitic
//! part of the error estimate grows and the test problems took more steps, not fewer); the order
//! giving the largest step wins. A step with `|h| rho_b > 0.95 beta_2(q)` is followed by an
//! immediate reduction to the bound. The mode ends when a decision's step goes less far per
//! evaluation than 0.9 times LSODE's scheme did before the switch (the new step is then also
//! limited to PEC's bound, which keeps the functional iteration converging fast), on a restart
//! after repeated error-test failures, and on a diverging iteration.
//!
//! Probing and switching are only considered while at least [`MIN_HORIZON_STEPS`] steps of the
//! current size remain before the last output: a short run cannot repay a misjudged switch.
//!
//! # The diagnosis
//!
//! An accepted step is *stability-limited* when `|h| rho >= 0.5 beta(q, m)` for the scheme it used:
//! `m = 2` and `rho_b` in the bounded mode, PEC and the step's own estimate otherwise (a step
//! without an estimate counts as not limited). `stability_limited` is reported when at least half
//! of the last [`WINDOW`] accepted steps were. Measured at the end of the runs: the paper's P = 100
//! case 100 of 100, `y' = -1000 (y - cos t)` 99 of 100 (rtol 1e-3 and 1e-6); Kepler, `y' = -y^2`
//! and the rotation of the tests at most 11 (rtol 1e-3 .. 1e-9), the DLSODE comparison runs 0.

use super::stability::StabilityIntervals;

/// Accepted steps in the trailing window of the diagnosis.
pub const WINDOW: usize = 100;
/// Limited steps in the window needed to report the run as stability-limited.
pub const MIN_LIMITED: usize = WINDOW / 2;
/// Steps of the current size that must remain before the last output to probe or switch.
pub const MIN_HORIZON_STEPS: f64 = 1000.0;
/// Fraction of the stability interval the bounded mode aims at.
pub const SAFETY: f64 = 0.85;
/// Corrector evaluations per step in the bounded mode.
pub const BOUNDED_EVALUATIONS: usize = 2;

/// `cos <= -COS_NEGATIVE`: the correction is aligned with a real negative eigenvalue.
const COS_NEGATIVE: f64 = 0.9;
/// `|h| rho >= POSITIVE_FRACTION beta_PEC(q)` makes an estimate positive.
const POSITIVE_FRACTION: f64 = 0.8;
/// Consecutive positive estimates must agree to this relative difference.
const AGREEMENT: f64 = 0.01;
/// `|h| rho >= LIMITED_FRACTION beta(q, m)` makes a step stability-limited.
const LIMITED_FRACTION: f64 = 0.5;
/// In the bounded mode, a step beyond this fraction of the interval is reduced at once.
pub(crate) const REDUCE_FRACTION: f64 = 0.95;
/// Accepted steps over which `|h|` must not have grown for the bounded mode to be entered.
pub const STALL_STEPS: usize = 20;
/// Accepted steps over which the distance per evaluation of the running scheme is measured.
pub const REACH_STEPS: usize = 100;
/// The bounded mode ends when its step per evaluation falls below this fraction of LSODE's.
const EXIT_REACH: f64 = 0.9;
/// Longest wait between probes, in keep-decisions.
const MAX_PROBE_INTERVAL: u32 = 256;

/// One eigenvalue estimate from two successive corrections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Estimate {
    pub rho: f64,
    pub cos: f64,
    positive: bool,
}

/// The monitor's state; one per integration.
#[derive(Clone, Debug)]
pub(crate) struct StiffnessMonitor {
    table: &'static StabilityIntervals,
    last: Option<Estimate>,
    /// The estimate before `last`.
    before_last: Option<Estimate>,
    /// The bound `rho_b` of the bounded mode (0 in the normal mode).
    rho_bound: f64,
    /// [`Self::reach`] when the mode was entered: the step per evaluation of LSODE's scheme.
    entry_reach: f64,
    /// `|h|` of the last [`STALL_STEPS`] accepted steps (a ring; `recent_next` is the oldest).
    recent_h: [f64; STALL_STEPS],
    recent_next: usize,
    /// `t` and `nfev` after each of the last [`REACH_STEPS`] accepted steps (a ring).
    reach_t: [f64; REACH_STEPS],
    reach_nfev: [usize; REACH_STEPS],
    reach_next: usize,
    reach_filled: usize,
    bounded: bool,
    probe_next: bool,
    probe_interval: u32,
    keeps_since_estimate: u32,
    /// Per accepted step of the window: stability-limited or not.
    limited: Vec<bool>,
    next: usize,
    filled: usize,
    pub probes: usize,
    pub bounded_steps: usize,
}

impl Default for StiffnessMonitor {
    fn default() -> Self {
        StiffnessMonitor {
            table: StabilityIntervals::get(),
            last: None,
            before_last: None,
            rho_bound: 0.0,
            entry_reach: 0.0,
            recent_h: [0.0; STALL_STEPS],
            recent_next: 0,
            reach_t: [0.0; REACH_STEPS],
            reach_nfev: [0; REACH_STEPS],
            reach_next: 0,
            reach_filled: 0,
            bounded: false,
            probe_next: false,
            probe_interval: 1,
            keeps_since_estimate: 0,
            limited: vec![false; WINDOW],
            next: 0,
            filled: 0,
            probes: 0,
            bounded_steps: 0,
        }
    }
}

impl StiffnessMonitor {
    /// `beta(q, m)`.
    #[inline]
    pub fn beta(&self, q: usize, m: usize) -> f64 {
        self.table.beta(q, m)
    }

    /// [`StabilityIntervals::solved_cap`].
    pub fn solved_cap(&self, q: usize) -> f64 {
        self.table.solved_cap(q)
    }

    /// Whether the stepper runs the stability-bounded P(EC)^2 scheme.
    #[inline]
    pub fn bounded(&self) -> bool {
        self.bounded
    }

    /// The bound `rho_b` (0 outside the bounded mode).
    pub fn rho_bound(&self) -> f64 {
        self.rho_bound
    }

    /// The latest estimate of `|lambda|_max`, 1/time (0 if none yet).
    pub fn latest_rho(&self) -> f64 {
        self.last.map_or(0.0, |e| e.rho)
    }

    /// Corrector evaluations the next step must take at least (2 for a probe or the bounded mode).
    #[inline]
    pub fn min_evaluations(&self) -> usize {
        if self.bounded || self.probe_next {
            2
        } else {
            1
        }
    }

    /// The estimate from the last two corrections of a step of order `q` and size `h`.
    pub fn estimate(
        &self,
        q: usize,
        h: f64,
        l0: f64,
        del: f64,
        del_prev: f64,
        dot: f64,
    ) -> Estimate {
        let rho = del / (h.abs() * l0 * del_prev);
        let cos = dot / (del * del_prev);
        let positive = cos <= -COS_NEGATIVE && h.abs() * rho >= POSITIVE_FRACTION * self.beta(q, 1);
        Estimate { rho, cos, positive }
    }

    /// Bookkeeping after an accepted step of order `q` and size `h`, which ends at `t` with `nfev`
    /// evaluations so far, with the estimate of its corrections if it took two evaluations or
    /// more. Returns whether the bounded mode should be entered now (the caller checks that it
    /// pays).
    #[allow(clippy::too_many_arguments)]
    pub fn accepted(
        &mut self,
        q: usize,
        h: f64,
        t: f64,
        nfev: usize,
        estimate: Option<Estimate>,
        probed: bool,
        horizon_ok: bool,
    ) -> bool {
        if probed {
            self.probes += 1;
        }
        self.reach_t[self.reach_next] = t;
        self.reach_nfev[self.reach_next] = nfev;
        self.reach_next = (self.reach_next + 1) % REACH_STEPS;
        self.reach_filled = (self.reach_filled + 1).min(REACH_STEPS);
        // Not grown over the window (a zero entry means the window is not full yet).
        let oldest = self.recent_h[self.recent_next];
        let stalled = oldest > 0.0 && h.abs() <= oldest;
        self.recent_h[self.recent_next] = h.abs();
        self.recent_next = (self.recent_next + 1) % STALL_STEPS;
        self.probe_next = false;
        let limited = if self.bounded {
            self.bounded_steps += 1;
            // Only a value seen twice running raises the bound: the dominant eigenvector repeats
            // its quotient to four digits, a transient of the non-normal Jacobian does not.
            if let (Some(e), Some(p)) = (estimate, self.last) {
                if agree(p.rho, e.rho) {
                    self.rho_bound = self.rho_bound.max(e.rho.min(p.rho));
                }
            }
            h.abs() * self.rho_bound >= LIMITED_FRACTION * self.beta(q, BOUNDED_EVALUATIONS)
        } else {
            estimate.is_some_and(|e| h.abs() * e.rho >= LIMITED_FRACTION * self.beta(q, 1))
        };
        self.limited[self.next] = limited;
        self.next = (self.next + 1) % WINDOW;
        self.filled = (self.filled + 1).min(WINDOW);

        let Some(e) = estimate else {
            return false;
        };
        let previous = self.last.replace(e);
        let older = std::mem::replace(&mut self.before_last, previous);
        self.keeps_since_estimate = 0;
        if self.bounded || !horizon_ok {
            return false;
        }
        if !e.positive {
            self.probe_interval = (2 * self.probe_interval).min(MAX_PROBE_INTERVAL);
            return false;
        }
        let confirms = |p: Option<Estimate>| p.is_some_and(|p| p.positive && agree(p.rho, e.rho));
        let confirmed = confirms(previous) && confirms(older);
        if !confirmed {
            // Confirm on the next steps.
            self.probe_next = true;
        }
        confirmed && stalled
    }

    /// A decision kept `h` and the order. Schedules a probe when one is due.
    pub fn kept(&mut self, horizon_ok: bool) {
        if self.bounded || !horizon_ok {
            return;
        }
        self.keeps_since_estimate += 1;
        if self.keeps_since_estimate >= self.probe_interval {
            self.probe_next = true;
        }
    }

    /// Distance in `t` per evaluation over the last [`REACH_STEPS`] accepted steps (failed
    /// attempts included; 0 before two steps).
    pub fn reach(&self) -> f64 {
        if self.reach_filled < 2 {
            return 0.0;
        }
        let newest = (self.reach_next + REACH_STEPS - 1) % REACH_STEPS;
        let oldest = if self.reach_filled < REACH_STEPS {
            0
        } else {
            self.reach_next
        };
        let dt = (self.reach_t[newest] - self.reach_t[oldest]).abs();
        dt / (self.reach_nfev[newest] - self.reach_nfev[oldest]) as f64
    }

    /// Enters the bounded mode with the bound `rho`, remembering the reach of the scheme it
    /// replaces.
    pub fn enter(&mut self, rho: f64) {
        self.entry_reach = self.reach();
        self.bounded = true;
        self.rho_bound = rho;
        self.probe_next = false;
    }

    /// Back to LSODE's scheme.
    pub fn leave(&mut self) {
        self.bounded = false;
        self.rho_bound = 0.0;
        self.probe_interval = 1;
        self.keeps_since_estimate = 0;
    }

    /// Whether a bounded-mode step of order `q` and size `h` went past the reduction threshold.
    pub fn beyond_bound(&self, q: usize, h: f64) -> bool {
        self.bounded
            && h.abs() * self.rho_bound > REDUCE_FRACTION * self.beta(q, BOUNDED_EVALUATIONS)
    }

    /// The largest step ratio the bounded mode allows at order `q` from step `h`.
    pub fn ratio_cap(&self, q: usize, h: f64) -> f64 {
        SAFETY * self.beta(q, BOUNDED_EVALUATIONS) / (h.abs() * self.rho_bound)
    }

    /// Whether a bounded step of size `h` goes less far per evaluation than LSODE's scheme did
    /// when the mode was entered (then the mode ends).
    pub fn not_paying(&self, h: f64) -> bool {
        h.abs() / (BOUNDED_EVALUATIONS as f64) < EXIT_REACH * self.entry_reach
    }

    /// Limited steps in the window.
    pub fn limited_steps(&self) -> usize {
        self.limited[..self.filled].iter().filter(|&&l| l).count()
    }

    /// The diagnosis of the module docs.
    pub fn stability_limited(&self) -> bool {
        self.limited_steps() >= MIN_LIMITED
    }
}

/// Two estimates within [`AGREEMENT`] of each other.
fn agree(a: f64, b: f64) -> bool {
    (a - b).abs() <= AGREEMENT * a.max(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An estimate at `q = 2` with `|h| rho` at the PEC boundary 0.5, of the given `cos`.
    fn estimate_at(m: &StiffnessMonitor, rho: f64, cos: f64) -> Estimate {
        let h = 0.5 / rho;
        let (l0, del_prev) = (0.5, 1.0);
        let del = rho * h * l0 * del_prev;
        m.estimate(2, h, l0, del, del_prev, cos * del * del_prev)
    }

    /// Steps of size `h` from `t`, each with `evals` evaluations and no estimate.
    fn plain_steps(m: &mut StiffnessMonitor, count: usize, h: f64, t: &mut f64, nfev: &mut usize) {
        for _ in 0..count {
            *t += h;
            *nfev += 1;
            assert!(!m.accepted(2, h, *t, *nfev, None, false, true));
        }
    }

    #[test]
    fn estimate_inverts_the_contraction() {
        let m = StiffnessMonitor::default();
        let e = estimate_at(&m, 3.0, -0.99);
        assert!((e.rho - 3.0).abs() < 1e-14 && (e.cos + 0.99).abs() < 1e-14);
        assert!(e.positive);
        // Aligned with a positive eigenvalue, or far inside the interval: not positive.
        assert!(!estimate_at(&m, 3.0, 0.5).positive);
        assert!(!m.estimate(2, 0.01, 0.5, 0.015, 1.0, -0.015).positive);
    }

    /// Three positive estimates within 1 % of each other on a run whose step has stalled ask for
    /// the bounded mode; disagreeing ones, a growing step or a short horizon do not.
    #[test]
    fn confirmation_needs_agreement_and_a_stalled_step() {
        let (mut t, mut nfev) = (0.0, 0);
        let h = 0.5 / 3.0;
        let mut m = StiffnessMonitor::default();
        plain_steps(&mut m, STALL_STEPS, h, &mut t, &mut nfev);
        let mut positive_step = |m: &mut StiffnessMonitor, rho: f64, horizon: bool| {
            t += h;
            nfev += 2;
            let e = estimate_at(m, rho, -0.99);
            m.accepted(2, h, t, nfev, Some(e), true, horizon)
        };
        assert!(!positive_step(&mut m, 3.0, true));
        // The first asks for a confirming probe.
        assert_eq!(m.min_evaluations(), 2);
        assert!(!positive_step(&mut m, 3.3, true));
        assert!(!positive_step(&mut m, 3.31, true));
        assert!(positive_step(&mut m, 3.305, true));
        assert_eq!(m.probes, 4);
        // Without the horizon nothing is confirmed.
        assert!(!positive_step(&mut m, 3.305, false));

        // A step that keeps growing is accuracy-limited: no switch.
        let mut m = StiffnessMonitor::default();
        let (mut t, mut nfev) = (0.0, 0);
        for k in 0..STALL_STEPS + 2 {
            let h = 0.01 * 1.05f64.powi(k as i32);
            t += h;
            nfev += 2;
            let e = m.estimate(2, h, 0.5, 0.5 * 0.5 * 1.0, 1.0, -0.99 * 0.25);
            assert!(e.positive);
            assert!(!m.accepted(2, h, t, nfev, Some(e), true, true));
        }
    }

    #[test]
    fn negative_estimates_space_the_probes() {
        let mut m = StiffnessMonitor::default();
        let negative = m.estimate(2, 0.01, 0.5, 0.015, 1.0, -0.015);
        let mut waits = Vec::new();
        for k in 0..4 {
            let mut keeps = 0;
            while m.min_evaluations() == 1 {
                m.kept(true);
                keeps += 1;
            }
            waits.push(keeps);
            m.accepted(2, 0.01, k as f64, 2 * k, Some(negative), true, true);
        }
        assert_eq!(waits, vec![1, 2, 4, 8]);
        // No probes without the horizon.
        let mut m = StiffnessMonitor::default();
        for _ in 0..10 {
            m.kept(false);
        }
        assert_eq!(m.min_evaluations(), 1);
    }

    /// In the bounded mode the bound rises with a value seen twice running, ignores a single
    /// larger one, and never falls.
    #[test]
    fn bound_rises_with_repeated_values_only() {
        let mut m = StiffnessMonitor::default();
        m.enter(2.0);
        assert!(m.bounded() && m.min_evaluations() == 2);
        let step = |m: &mut StiffnessMonitor, k: usize, rho: f64| {
            let e = m.estimate(2, 0.1, 0.5, rho * 0.1 * 0.5, 1.0, -0.99 * rho * 0.05);
            m.accepted(2, 0.1, 0.1 * k as f64, 2 * k, Some(e), false, true);
        };
        step(&mut m, 1, 1.0);
        step(&mut m, 2, 5.0);
        assert_eq!(m.rho_bound(), 2.0);
        step(&mut m, 3, 3.0);
        step(&mut m, 4, 3.01);
        assert!((m.rho_bound() - 3.0).abs() < 1e-12);
        step(&mut m, 5, 1.0);
        step(&mut m, 6, 1.0);
        assert!((m.rho_bound() - 3.0).abs() < 1e-12);
        m.leave();
        assert!(!m.bounded() && m.rho_bound() == 0.0);
    }

    /// The reach is distance per evaluation over the last `REACH_STEPS` steps.
    #[test]
    fn reach_is_measured_over_the_window() {
        let mut m = StiffnessMonitor::default();
        let (mut t, mut nfev) = (0.0, 0);
        assert_eq!(m.reach(), 0.0);
        plain_steps(&mut m, 10, 0.5, &mut t, &mut nfev);
        assert!((m.reach() - 0.5).abs() < 1e-15);
        // Two evaluations per step from now on: after a full window the reach halves.
        for _ in 0..REACH_STEPS {
            t += 0.5;
            nfev += 2;
            m.accepted(2, 0.5, t, nfev, None, false, true);
        }
        assert!((m.reach() - 0.25).abs() < 1e-15);
        m.enter(1.0);
        assert!(m.not_paying(0.4) && !m.not_paying(0.5));
    }

    #[test]
    fn window_counts_limited_steps() {
        let mut m = StiffnessMonitor::default();
        m.enter(2.0);
        // beta_2(2) = 1.471: h rho = 0.8 is limited, 0.2 is not.
        for k in 0..MIN_LIMITED {
            m.accepted(2, 0.4, k as f64, k, None, false, true);
        }
        assert!(m.stability_limited());
        for k in 0..WINDOW - MIN_LIMITED + 1 {
            m.accepted(2, 0.1, k as f64, k, None, false, true);
        }
        assert_eq!(m.limited_steps(), MIN_LIMITED - 1);
        assert!(!m.stability_limited());
        assert!(m.beyond_bound(2, 0.71) && !m.beyond_bound(2, 0.69));
    }
}
