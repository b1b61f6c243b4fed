//! The Nordsieck history array and the Adams predictor-corrector step on it (LSODE's `STODE`
//! kernels: prediction, functional-iteration correction, update, retraction and rescaling).
//!
//! At time `t_n` the array of order `q` holds the scaled derivatives of the interpolating
//! polynomial,
//!
//! ```text
//! z_j = h^j y^(j)(t_n) / j!,   j = 0 ..= q,
//! ```
//!
//! so the local solution is `y(t_n + s h) = sum_j z_j s^j`. One step of size `h`:
//!
//! 1. predict `z <- P z` with `P` the Pascal matrix (`P_kj = C(j, k)`): the Taylor shift by `h`,
//!    done by repeated synthetic division, additions only;
//! 2. correct by functional (fixed-point) iteration, `e^(m+1) = h f(t_{n+1}, y^(m)) - z_1`,
//!    `y^(m+1) = z_0 + l_0 e^(m+1)`, starting from `e^(0) = 0`, `y^(0) = z_0` (predicted);
//! 3. update `z <- z + e l` with the order-`q` vector `l` of [`super::adams`].
//!
//! The convention is LSODE's: "order `q`" is the Adams-Moulton formula of order `q` (global error
//! `O(h^q)`), and the array has `q + 1` columns. The predictor (an Adams-Bashforth formula of
//! order `q`) and the corrector share the order, so even a single correction keeps order `q`, and
//! their difference, `e`, gives the local error estimate `|gamma*_q| e` (Milne's device).
//!
//! The O(n) passes are in [`super::pascal`], `super::corrector` and `super::update`; the first
//! evaluation reads the predicted `z_0` directly, and the update sets the next step's weights on
//! the way.

use super::adams::{AdamsCoefficients, MAX_ORDER};
use super::corrector::{correct, CorrectView, Iteration};
use super::error::{evaluate, non_finite, OdeError, RhsResult};
use super::newton::LinearSolver;
use super::norm::{set_inverse_weights, BadWeight};
use super::pascal::shift;
use super::update::{rescale, update, AtolRef};

/// A Nordsieck array with its work vectors, allocated once.
///
/// The adaptive solver ([`super::solve_adams`]) drives it with step-size and order control; on its
/// own it takes fixed steps at a fixed order ([`Nordsieck::step`]), e.g. to measure convergence
/// orders.
#[derive(Clone, Debug)]
pub struct Nordsieck {
    n: usize,
    q: usize,
    h: f64,
    t: f64,
    coef: AdamsCoefficients,
    /// Column `j` is `z[j n .. (j + 1) n]`, `j = 0 ..= MAX_ORDER`.
    z: Vec<f64>,
    /// The corrector iterate `y^(m)`.
    y: Vec<f64>,
    /// `f(t, y^(m))`.
    fv: Vec<f64>,
    /// The accumulated correction `e`.
    acor: Vec<f64>,
    /// The last change of `e`, whose norm is the convergence measure.
    dcor: Vec<f64>,
    /// Reciprocal error weights for the norms (all 1 unless the adaptive driver sets them).
    pub(crate) inv_w: Vec<f64>,
    /// The weights of the next step, set with the update ([`Self::accept_and_weigh`]); the
    /// decisions after a step still use those of the step.
    inv_w_next: Vec<f64>,
}

impl Nordsieck {
    /// A fixed-step integrator of order `q = history.len() / n - 1` at time `t0` with step `h`,
    /// from the history `history[j n + i] = h^j y_i^(j)(t0) / j!`, `j = 0 ..= q`.
    pub fn from_history(t0: f64, h: f64, n: usize, history: &[f64]) -> Result<Self, OdeError> {
        if n == 0 {
            return Err(OdeError::invalid("n", "n must be >= 1, got 0"));
        }
        if history.len() % n != 0 || history.len() < 2 * n || history.len() > (MAX_ORDER + 1) * n {
            return Err(OdeError::invalid(
                "history",
                format!(
                    "history must hold q + 1 columns of n = {n} values with 1 <= q <= {MAX_ORDER}, \
                     got {} values",
                    history.len()
                ),
            ));
        }
        if !(h.is_finite() && h != 0.0) {
            return Err(OdeError::invalid(
                "h",
                format!("h must be finite and non-zero, got {h}"),
            ));
        }
        if !t0.is_finite() {
            return Err(OdeError::invalid(
                "t0",
                format!("t0 must be finite, got {t0}"),
            ));
        }
        if let Some(e) = non_finite(t0, "state", history) {
            return Err(e);
        }
        let mut nord = Self::allocate(n, t0, h);
        nord.q = history.len() / n - 1;
        nord.z[..history.len()].copy_from_slice(history);
        Ok(nord)
    }

    /// Order 1 at `t0` from `y0` and `f0 = f(t0, y0)`: the adaptive solver's start.
    pub(crate) fn start(t0: f64, y0: &[f64], f0: &[f64], h: f64) -> Self {
        let n = y0.len();
        let mut nord = Self::allocate(n, t0, h);
        nord.q = 1;
        nord.z[..n].copy_from_slice(y0);
        for (z1, &fi) in nord.z[n..2 * n].iter_mut().zip(f0) {
            *z1 = h * fi;
        }
        nord
    }

    fn allocate(n: usize, t: f64, h: f64) -> Self {
        Nordsieck {
            n,
            q: 1,
            h,
            t,
            coef: AdamsCoefficients::new(),
            z: vec![0.0; (MAX_ORDER + 1) * n],
            y: vec![0.0; n],
            fv: vec![0.0; n],
            acor: vec![0.0; n],
            dcor: vec![0.0; n],
            inv_w: vec![1.0; n],
            inv_w_next: vec![1.0; n],
        }
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: an array has at least one component.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Current order `q`.
    pub fn order(&self) -> usize {
        self.q
    }

    /// The step `h` the array is scaled to (the next step's size).
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Time `t_n` of the array.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// `y(t_n)`, i.e. `z_0`.
    pub fn state(&self) -> &[f64] {
        &self.z[..self.n]
    }

    /// Column `z_j = h^j y^(j)(t_n) / j!`, `j = 0 ..= q`.
    pub fn column(&self, j: usize) -> &[f64] {
        assert!(j <= self.q, "column {j} of an order-{} array", self.q);
        &self.z[j * self.n..(j + 1) * self.n]
    }

    /// The correction `e` of the last step (its local error estimate is `|gamma*_q| e`).
    pub fn correction(&self) -> &[f64] {
        &self.acor
    }

    /// The coefficient table.
    pub fn coefficients(&self) -> &AdamsCoefficients {
        &self.coef
    }

    /// One fixed step of size `h` at order `q`: predict, then `iterations` (>= 1) corrector
    /// evaluations without a convergence test (a P(EC)^m scheme), then update.
    pub fn step<F>(&mut self, f: &mut F, iterations: usize) -> Result<(), OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        assert!(iterations >= 1, "at least one corrector evaluation");
        self.predict(None);
        for m in 0..iterations {
            let del = self.evaluate_and_correct(f, m, false)?.del;
            if !del.is_finite() {
                return Err(self.non_finite_error());
            }
        }
        self.accept();
        Ok(())
    }

    /// One fixed step of size `h` at order `q` with the chord iteration of [`super::newton`]:
    /// predict, `solver.setup` with `gamma = h l_0` at the predicted state, `iterations` (>= 1)
    /// solves without a convergence test, then update.
    pub fn step_newton<F>(
        &mut self,
        f: &mut F,
        solver: &mut dyn LinearSolver,
        iterations: usize,
    ) -> Result<(), OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        assert!(iterations >= 1, "at least one corrector evaluation");
        self.predict(None);
        let gamma = self.h * self.coef.l(self.q)[0];
        solver
            .setup(self.t, &self.z[..self.n], gamma)
            .map_err(|source| OdeError::Rhs { t: self.t, source })?;
        for m in 0..iterations {
            let del = self.newton_correct(f, solver, m)?.del;
            if !del.is_finite() {
                return Err(self.non_finite_error());
            }
        }
        self.accept();
        Ok(())
    }

    /// `y(t) = sum_j z_j s^j`, `s = (t - t_n) / h` (LSODE's `INTDY` with `K = 0`), by Horner's rule.
    /// Meant for `t` within the last step; `t = t_n` returns `z_0` exactly.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        let s = (t - self.t) / self.h;
        out.copy_from_slice(&self.z[self.q * n..(self.q + 1) * n]);
        for j in (0..self.q).rev() {
            for (o, &zj) in out.iter_mut().zip(&self.z[j * n..(j + 1) * n]) {
                *o = zj + s * *o;
            }
        }
    }

    /// Step 1: `t <- t + h` (or `t_target`, when the step was sized to land on it) and `z <- P z`;
    /// the corrector starts from `y^(0) = z_0`, `e^(0) = 0`.
    pub(crate) fn predict(&mut self, t_target: Option<f64>) {
        self.t = t_target.unwrap_or(self.t + self.h);
        let n = self.n;
        shift(&mut self.z, n, self.q, true);
    }

    /// Step 2, iteration `m` (from 0): evaluates `f(t_{n+1}, y^(m))` (`y^(0)` is the predicted
    /// `z_0`), forms `e^(m+1)` and `y^(m+1)`, and returns the norms of the new correction and of
    /// its change (not finite if `f` or the iterate is not), and the inner product of that change
    /// with the previous one ([`super::corrector`]). With `last` (for `m = 1` only) the caller
    /// takes no further iteration: `y^(2)` and the change are not stored and the inner product
    /// is NaN.
    #[inline]
    pub(crate) fn evaluate_and_correct<F>(
        &mut self,
        f: &mut F,
        m: usize,
        last: bool,
    ) -> Result<Correction, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let n = self.n;
        let iteration = match (m, last) {
            (0, _) => Iteration::First,
            (1, true) => Iteration::SecondAndLast,
            (1, false) => Iteration::Second,
            _ => Iteration::Later,
        };
        if iteration == Iteration::First {
            evaluate(f, self.t, &self.z[..n], &mut self.fv)?;
        } else {
            evaluate(f, self.t, &self.y, &mut self.fv)?;
        }
        let l0 = self.coef.l(self.q)[0];
        let view = CorrectView {
            z0: &self.z[..n],
            z1: &self.z[n..2 * n],
            fv: &self.fv,
            inv_w: &self.inv_w,
            y: &mut self.y,
            acor: &mut self.acor,
            dcor: &mut self.dcor,
        };
        let sums = correct(self.h, l0, view, iteration);
        let sum = |a: [f64; 4]| (a[0] + a[1]) + (a[2] + a[3]);
        let rms = |a: [f64; 4]| (sum(a) / n as f64).sqrt();
        let del = rms(sums.dd);
        Ok(Correction {
            del,
            norm: if iteration == Iteration::First {
                del
            } else {
                rms(sums.ee)
            },
            dot: if iteration == Iteration::SecondAndLast {
                f64::NAN
            } else {
                sum(sums.dx) / n as f64
            },
        })
    }

    /// Step 2 with the chord iteration of [`super::newton`], iteration `m` (from 0): evaluates
    /// `f(t_{n+1}, y^(m))`, solves `M d = h f - z_1 - e^(m)` with `solver` (set up by the caller),
    /// then `e^(m+1) = e^(m) + d`, `y^(m+1) = z_0 + l_0 e^(m+1)`. Returns `||d||` and
    /// `||e^(m+1)||` (not finite if `f`, the solve or the iterate is not); `dot` is NaN.
    pub(crate) fn newton_correct<F>(
        &mut self,
        f: &mut F,
        solver: &mut dyn LinearSolver,
        m: usize,
    ) -> Result<Correction, OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let n = self.n;
        let h = self.h;
        let l0 = self.coef.l(self.q)[0];
        let (z0, rest) = self.z.split_at(n);
        let z1 = &rest[..n];
        if m == 0 {
            evaluate(f, self.t, z0, &mut self.fv)?;
            for ((d, &fv), &z1) in self.dcor.iter_mut().zip(&self.fv).zip(z1) {
                *d = h * fv - z1;
            }
        } else {
            if m == 1 {
                // The first iteration left y^(1) unformed (most steps stop there).
                for ((y, &z0), &e) in self.y.iter_mut().zip(z0).zip(&self.acor) {
                    *y = z0 + l0 * e;
                }
            }
            evaluate(f, self.t, &self.y, &mut self.fv)?;
            for (((d, &fv), &z1), &a) in self.dcor.iter_mut().zip(&self.fv).zip(z1).zip(&self.acor)
            {
                *d = h * fv - z1 - a;
            }
        }
        solver
            .solve(&mut self.dcor)
            .map_err(|source| OdeError::Rhs { t: self.t, source })?;
        let rms = |s: f64| (s / n as f64).sqrt();
        if m == 0 {
            // e^(1) = d: take the buffer instead of copying it.
            std::mem::swap(&mut self.acor, &mut self.dcor);
            let del = rms(weighted_sum_of_squares(&self.acor, &self.inv_w));
            return Ok(Correction {
                del,
                norm: del,
                dot: f64::NAN,
            });
        }
        let (mut dd, mut ee) = (0.0, 0.0);
        for ((((a, y), &d), &w), &z0) in self
            .acor
            .iter_mut()
            .zip(self.y.iter_mut())
            .zip(&self.dcor)
            .zip(&self.inv_w)
            .zip(z0)
        {
            let e = *a + d;
            *a = e;
            *y = z0 + l0 * e;
            let (dw, ew) = (d * w, e * w);
            dd += dw * dw;
            ee += ew * ew;
        }
        Ok(Correction {
            del: rms(dd),
            norm: rms(ee),
            dot: f64::NAN,
        })
    }

    /// The error for a non-finite convergence measure: a non-finite derivative if there is one.
    pub(crate) fn non_finite_error(&self) -> OdeError {
        non_finite(self.t, "derivative", &self.fv)
            .or_else(|| non_finite(self.t, "state", &self.y))
            .unwrap_or(OdeError::NonFinite {
                t: self.t,
                what: "correction",
                component: 0,
                value: f64::INFINITY,
            })
    }

    /// Whether `f` at the last iterate had a non-finite entry.
    pub(crate) fn derivative_is_finite(&self) -> bool {
        self.fv.iter().all(|v| v.is_finite())
    }

    /// Sets the error weights from the current `z_0`.
    pub(crate) fn set_weights(&mut self, rtol: f64, atol: &[f64]) -> Result<(), BadWeight> {
        set_inverse_weights(&self.z[..self.n], rtol, atol, &mut self.inv_w)
    }

    /// Step 3: `z <- z + e l`.
    pub(crate) fn accept(&mut self) {
        let l = self.coef.l(self.q);
        update(&mut self.z, self.n, l, &self.acor, None);
    }

    /// Step 3 and the error weights of the next step from the updated `z_0`, in one pass; they
    /// take effect with [`Self::use_next_weights`].
    pub(crate) fn accept_and_weigh(
        &mut self,
        rtol: f64,
        atol: &[f64],
        uniform_atol: Option<f64>,
    ) -> Result<(), BadWeight> {
        let l = self.coef.l(self.q);
        let atol_ref = match uniform_atol {
            Some(a) => AtolRef::Scalar(a),
            None => AtolRef::Vector(atol),
        };
        let weights = Some((rtol, atol_ref, &mut self.inv_w_next[..]));
        if update(&mut self.z, self.n, l, &self.acor, weights) {
            Ok(())
        } else {
            // Names the first bad component.
            set_inverse_weights(&self.z[..self.n], rtol, atol, &mut self.inv_w_next)
        }
    }

    /// Makes the weights set by the last [`Self::accept_and_weigh`] current.
    pub(crate) fn use_next_weights(&mut self) {
        std::mem::swap(&mut self.inv_w, &mut self.inv_w_next);
    }

    /// Undoes [`Self::predict`] after a failed attempt by the Taylor shift by `-h`; `t` goes back
    /// to `t_old`.
    pub(crate) fn retract(&mut self, t_old: f64) {
        self.t = t_old;
        shift(&mut self.z, self.n, self.q, false);
    }

    /// Changes the step to `r h`: `z_j <- r^j z_j`.
    pub(crate) fn rescale(&mut self, r: f64) {
        rescale(&mut self.z, self.n, self.q, r);
        self.h *= r;
    }

    /// Raises the order after an accepted step: the new column `z_{q+1}` is estimated from the
    /// correction as `e l_q / (q + 1)` (LSODE `STODE` label 590).
    pub(crate) fn raise_order(&mut self) {
        let (n, q) = (self.n, self.q);
        debug_assert!(q < MAX_ORDER);
        let r = self.coef.l(q)[q] / (q + 1) as f64;
        for (a, &e) in self.z[(q + 1) * n..(q + 2) * n].iter_mut().zip(&self.acor) {
            *a = r * e;
        }
        self.q = q + 1;
    }

    /// Drops the highest column.
    pub(crate) fn lower_order(&mut self) {
        debug_assert!(self.q > 1);
        self.q -= 1;
    }

    /// Restarts at order 1 with step `h` from `z_0` and `f(t_n, z_0)` (after repeated error-test
    /// failures, LSODE `STODE` label 640).
    pub(crate) fn restart<F>(&mut self, f: &mut F, h: f64) -> Result<(), OdeError>
    where
        F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
    {
        let n = self.n;
        self.y.copy_from_slice(&self.z[..n]);
        evaluate(f, self.t, &self.y, &mut self.fv)?;
        if let Some(e) = non_finite(self.t, "derivative", &self.fv) {
            return Err(e);
        }
        self.h = h;
        self.q = 1;
        for (z1, &fi) in self.z[n..2 * n].iter_mut().zip(&self.fv) {
            *z1 = h * fi;
        }
        Ok(())
    }

    /// `z_q`, the highest column (for the order-decrease estimate).
    pub(crate) fn top_column(&self) -> &[f64] {
        self.column(self.q)
    }
}

/// `sum_i (v_i w_i)^2` in four lanes (which vectorize; the order of the additions is fixed).
fn weighted_sum_of_squares(v: &[f64], w: &[f64]) -> f64 {
    let mut lanes = [0.0; 4];
    let (vc, wc) = (v.chunks_exact(4), w.chunks_exact(4));
    let (vr, wr) = (vc.remainder(), wc.remainder());
    for (v4, w4) in vc.zip(wc) {
        for k in 0..4 {
            let x = v4[k] * w4[k];
            lanes[k] += x * x;
        }
    }
    for (k, (&v, &w)) in vr.iter().zip(wr).enumerate() {
        lanes[k] += (v * w) * (v * w);
    }
    (lanes[0] + lanes[1]) + (lanes[2] + lanes[3])
}

/// What one corrector iteration measured, in the weighted RMS norm of [`super::norm`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Correction {
    /// `||e^(m+1) - e^(m)||`, the convergence measure.
    pub del: f64,
    /// `||e^(m+1)||`.
    pub norm: f64,
    /// `<e^(m+1) - e^(m), e^(m) - e^(m-1)>` (meaningless after the first iteration).
    pub dot: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// History of a scalar problem from its derivatives at t0: z_j = h^j d_j / j!.
    fn history(derivs: &[f64], h: f64) -> Vec<f64> {
        let mut z = Vec::with_capacity(derivs.len());
        let mut c = 1.0;
        for (j, &d) in derivs.iter().enumerate() {
            if j > 0 {
                c *= h / j as f64;
            }
            z.push(c * d);
        }
        z
    }

    #[test]
    fn predict_then_retract_restores_the_array() {
        let n = 3;
        let q = 5;
        let hist: Vec<f64> = (0..(q + 1) * n)
            .map(|k| ((k * 7) % 11) as f64 - 4.5)
            .collect();
        let mut nord = Nordsieck::from_history(0.5, 0.1, n, &hist).unwrap();
        nord.predict(None);
        assert!((nord.time() - 0.6).abs() < 1e-15);
        // The predicted z_0 is the polynomial at s = 1: the sum of the columns.
        for i in 0..n {
            let sum: f64 = (0..=q).map(|j| hist[j * n + i]).sum();
            assert!((nord.state()[i] - sum).abs() < 1e-13);
        }
        nord.retract(0.5);
        assert_eq!(nord.time(), 0.5);
        for (a, b) in nord.z[..(q + 1) * n].iter().zip(&hist) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }

    #[test]
    fn interpolation_reproduces_the_polynomial() {
        // y = 1 + 2 t + 3 t^2 - t^3 at t0 = 0, h = 0.5.
        let h = 0.5;
        let hist = history(&[1.0, 2.0, 6.0, -6.0], h);
        let nord = Nordsieck::from_history(0.0, h, 1, &hist).unwrap();
        let mut out = [0.0];
        for &t in &[-0.5, -0.2, 0.0, 0.3] {
            nord.interpolate(t, &mut out);
            let exact = 1.0 + 2.0 * t + 3.0 * t * t - t * t * t;
            assert!((out[0] - exact).abs() < 1e-15, "t = {t}");
        }
        nord.interpolate(0.0, &mut out);
        assert_eq!(out[0], 1.0);
    }

    #[test]
    fn rescaling_keeps_the_polynomial() {
        let hist = history(&[1.0, -1.0, 1.0, -1.0, 1.0], 0.2);
        let mut nord = Nordsieck::from_history(1.0, 0.2, 1, &hist).unwrap();
        let mut before = [0.0];
        let mut after = [0.0];
        nord.interpolate(0.87, &mut before);
        nord.rescale(0.37);
        assert!((nord.step_size() - 0.074).abs() < 1e-16);
        nord.interpolate(0.87, &mut after);
        assert!((before[0] - after[0]).abs() < 1e-15);
    }

    /// The order-`q` step is the classical `q`-value Adams-Moulton formula
    /// `y_{k+1} = y_k + h sum_j beta_j f_{k+1-j}` once the history holds evaluated derivatives
    /// (coefficients from Hairer, Norsett & Wanner, Table III.1.2). With `f` independent of `y`
    /// every step reproduces it to rounding, whatever the starting history.
    #[test]
    fn steps_are_the_adams_moulton_formulas() {
        let beta: [&[f64]; 6] = [
            &[1.0],
            &[1.0 / 2.0, 1.0 / 2.0],
            &[5.0 / 12.0, 8.0 / 12.0, -1.0 / 12.0],
            &[9.0 / 24.0, 19.0 / 24.0, -5.0 / 24.0, 1.0 / 24.0],
            &[251.0, 646.0, -264.0, 106.0, -19.0].map(|b| b / 720.0),
            &[475.0, 1427.0, -798.0, 482.0, -173.0, 27.0].map(|b| b / 1440.0),
        ];
        let g = |t: f64| (3.0 * t).cos() + t;
        let h = 0.05;
        for (qm1, b) in beta.iter().enumerate() {
            let q = qm1 + 1;
            // A deliberately inexact start: the right y and y', higher columns zero.
            let mut hist = vec![0.0; q + 1];
            hist[0] = 0.3;
            hist[1] = h * g(0.0);
            let mut nord = Nordsieck::from_history(0.0, h, 1, &hist).unwrap();
            let mut rhs = |t: f64, _y: &[f64], out: &mut [f64]| -> RhsResult {
                out[0] = g(t);
                Ok(())
            };
            for k in 0..3 * q + 5 {
                let y_old = nord.state()[0];
                nord.step(&mut rhs, 1).unwrap();
                if k + 1 >= q {
                    let t1 = (k + 1) as f64 * h;
                    let inc: f64 = b
                        .iter()
                        .enumerate()
                        .map(|(j, &bj)| h * bj * g(t1 - j as f64 * h))
                        .sum();
                    let d = nord.state()[0] - y_old - inc;
                    assert!(d.abs() < 1e-15, "q = {q}, step {k}: {d:e}");
                }
            }
        }
    }

    /// For every order the step is exact for solutions that are polynomials of degree `q`, and only
    /// then: from a start that knows only y and y', the increments become exact after the warm-up
    /// for degree `q`; for degree `q + 1` each increment is off by exactly the local truncation
    /// error `|gamma*_q| h^(q+1) y^(q+1)` (all higher derivatives vanish).
    #[test]
    fn exact_for_polynomials_of_degree_q() {
        let h = 0.125;
        let coef = AdamsCoefficients::new();
        for q in 1..=MAX_ORDER {
            for degree in [q, q + 1] {
                // y = sum_{k<=degree} t^k / (k+1)
                let y = |t: f64| -> f64 {
                    (0..=degree)
                        .map(|k| t.powi(k as i32) / (k + 1) as f64)
                        .sum()
                };
                let dy = |t: f64| -> f64 {
                    (1..=degree)
                        .map(|k| k as f64 * t.powi(k as i32 - 1) / (k + 1) as f64)
                        .sum()
                };
                let t0 = -1.0;
                let mut hist = vec![0.0; q + 1];
                hist[0] = y(t0);
                hist[1] = h * dy(t0);
                let mut nord = Nordsieck::from_history(t0, h, 1, &hist).unwrap();
                let mut rhs = |t: f64, _y: &[f64], out: &mut [f64]| -> RhsResult {
                    out[0] = dy(t);
                    Ok(())
                };
                for _ in 0..q {
                    nord.step(&mut rhs, 1).unwrap();
                }
                // y^(q+1) of the degree-(q+1) polynomial is (q+1)! / (q+2).
                let fact: f64 = (1..=q + 1).map(|k| k as f64).product();
                let lte = coef.error_constant(q) * h.powi(q as i32 + 1) * fact / (q + 2) as f64;
                for _ in 0..4 {
                    let (t_old, y_old) = (nord.time(), nord.state()[0]);
                    nord.step(&mut rhs, 1).unwrap();
                    let inc = y(nord.time()) - y(t_old);
                    let err = nord.state()[0] - y_old - inc;
                    let rounding = 1e-14 * (y_old.abs() + inc.abs() + 1.0);
                    if degree == q {
                        assert!(err.abs() < rounding, "q = {q}, degree {degree}: {err:e}");
                    } else {
                        assert!(
                            (err - lte).abs() < 1e-6 * lte + rounding,
                            "q = {q}, degree {degree}: error {err:e}, expected {lte:e}"
                        );
                    }
                }
            }
        }
    }

    /// Global error at t = T of fixed steps h, h/2, h/4 from the exact history.
    /// `(I - gamma J)^-1` for the decay (`J = -1`) and the rotation (`J = [[0, 1], [-1, 0]]`).
    struct Exact2x2 {
        n: usize,
        inverse: [f64; 4],
    }

    impl LinearSolver for Exact2x2 {
        fn setup(&mut self, _t: f64, _y: &[f64], g: f64) -> RhsResult {
            self.inverse = if self.n == 1 {
                [1.0 / (1.0 + g), 0.0, 0.0, 0.0]
            } else {
                let d = 1.0 + g * g;
                [1.0 / d, g / d, -g / d, 1.0 / d]
            };
            Ok(())
        }
        fn solve(&mut self, b: &mut [f64]) -> RhsResult {
            let m = self.inverse;
            if self.n == 1 {
                b[0] *= m[0];
            } else {
                let (x, y) = (b[0], b[1]);
                b[0] = m[0] * x + m[1] * y;
                b[1] = m[2] * x + m[3] * y;
            }
            Ok(())
        }
    }

    fn global_errors(q: usize, h0: f64, t_end: f64, problem: &str, newton: bool) -> [f64; 3] {
        let mut errs = [0.0; 3];
        for (k, err) in errs.iter_mut().enumerate() {
            let h = h0 / (1 << k) as f64;
            let steps = (t_end / h).round() as usize;
            let (n, hist) = match problem {
                // y' = -y, y(0) = 1: y^(j)(0) = (-1)^j.
                "decay" => {
                    let d: Vec<f64> = (0..=q)
                        .map(|j| if j % 2 == 0 { 1.0 } else { -1.0 })
                        .collect();
                    (1, history(&d, h))
                }
                // y1' = y2, y2' = -y1: y = (cos t, -sin t).
                _ => {
                    let mut z = vec![0.0; 2 * (q + 1)];
                    let mut c = 1.0;
                    for j in 0..=q {
                        if j > 0 {
                            c *= h / j as f64;
                        }
                        let phase = j as f64 * std::f64::consts::FRAC_PI_2;
                        z[2 * j] = c * phase.cos();
                        z[2 * j + 1] = -c * phase.sin();
                    }
                    (2, z)
                }
            };
            let mut nord = Nordsieck::from_history(0.0, h, n, &hist).unwrap();
            let mut rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
                if y.len() == 1 {
                    out[0] = -y[0];
                } else {
                    out[0] = y[1];
                    out[1] = -y[0];
                }
                Ok(())
            };
            let mut solver = Exact2x2 {
                n,
                inverse: [0.0; 4],
            };
            for _ in 0..steps {
                if newton {
                    nord.step_newton(&mut rhs, &mut solver, 2).unwrap();
                } else {
                    nord.step(&mut rhs, 3).unwrap();
                }
            }
            let t = nord.time();
            *err = if n == 1 {
                (nord.state()[0] - (-t).exp()).abs()
            } else {
                (nord.state()[0] - t.cos()).hypot(nord.state()[1] + t.sin())
            };
        }
        errs
    }

    /// Measured order `log2(e_h / e_{h/2})` of the fixed-order method equals `q` (LSODE's
    /// convention: order `q` with `q + 1` Nordsieck columns has global error `O(h^q)`), on the
    /// finest pair of a ladder `h0, h0/2, h0/4` over `[0, 2]`, three corrector evaluations per
    /// step as in the adaptive solver.
    ///
    /// The ladders keep the finest error above rounding (~1e-14). For the rotation at `q >= 9`
    /// that leaves only steps with `q h ~ 1`, where the next term of the error expansion still
    /// matters (the measured order creeps up towards `q` as `h` falls, then rounding takes over),
    /// so there the band is 1 instead of 0.2.
    #[test]
    fn measured_convergence_order_is_q() {
        let decay_h0 = [
            0.02, 0.05, 0.1, 0.1, 0.1, 0.2, 0.2, 0.25, 0.4, 0.5, 0.5, 0.5,
        ];
        let rotation_h0 = [0.02, 0.05, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.6, 0.6, 0.6, 0.6];
        for (problem, h0, newton) in [
            ("decay", decay_h0, false),
            ("rotation", rotation_h0, false),
            ("decay", decay_h0, true),
            ("rotation", rotation_h0, true),
        ] {
            for q in 1..=MAX_ORDER {
                let e = global_errors(q, h0[q - 1], 2.0, problem, newton);
                let p1 = (e[0] / e[1]).log2();
                let p2 = (e[1] / e[2]).log2();
                println!(
                    "{problem:8} newton {newton} q = {q:2}, h0 = {:4}: errors {:.2e} {:.2e} {:.2e}, orders \
                     {p1:.3} {p2:.3}",
                    h0[q - 1],
                    e[0],
                    e[1],
                    e[2]
                );
                let band = if problem == "rotation" && q >= 9 {
                    1.0
                } else {
                    0.2
                };
                assert!(
                    (p2 - q as f64).abs() < band,
                    "{problem} q = {q}: measured order {p2}"
                );
            }
        }
    }
}
