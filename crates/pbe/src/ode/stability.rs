//! Real stability intervals of the Adams predictor-corrector schemes as this integrator runs them,
//! computed from the coefficients of [`super::adams`].
//!
//! On `y' = lambda y` with `w = h lambda`, one step of order `q` with exactly `m` corrector
//! evaluations (a P(EC)^m scheme: the Nordsieck array keeps `h f` of the last iterate, no final
//! evaluation) maps the array `z` (`q + 1` entries) to `M(w) z`:
//!
//! ```text
//! z <- P z,   e_1 = w z_0 - z_1,   e_k = e_1 S_k(w l_0),   S_m(x) = 1 + x + ... + x^(m-1),
//! z <- z + e_m l,        so  M(w) = (I + S_m(w l_0) l c^T) P,   c = (w, -1, 0, ..., 0),
//! ```
//!
//! with `P` the Pascal matrix and `l` the corrector vector. `M(w)` is `P` plus a rank-one term, so
//! with `N = P - I` (nilpotent), `u = S_m l`, `v = P^T c` (`v_j = w - j`) and `s = zeta - 1` the
//! matrix determinant lemma gives the characteristic polynomial in closed form,
//!
//! ```text
//! det(zeta I - M(w)) = s^(q+1) - sum_{k=0}^{q} (v^T N^k u) s^(q-k),
//! ```
//!
//! and the scheme is stable at `w` when all its roots lie inside the unit circle, which the
//! Schur-Cohn reduction decides without computing them (Henrici 1974, "Applied and computational
//! complex analysis" I, sec. 6.8). The stability interval `[-beta, 0]` is found by a geometric scan
//! from `w = -1e-5` (ratio 1.25) to the first unstable point and bisection to a relative `1e-6`;
//! a test checks on a fine grid that the interval has no holes, and against fixed steps of the
//! [`super::Nordsieck`] kernel itself.
//!
//! `beta(q, m)` for `m = 1, 2, 3` (LSODE's convention for `q`: global error `O(h^q)`):
//!
//! | q | 1 | 2 | 3 | 4 | 5 | 6 | 7 | 8 | 9 | 10 | 11 | 12 |
//! |---|---|---|---|---|---|---|---|---|---|---|---|---|
//! | PEC     | 0.6667 | 0.5000 | 0.2857 | 0.1579 | 0.08547 | 0.04555 | 0.02398 | 0.01251 | 0.006485 | 0.003343 | 0.001717 | 0.0008786 |
//! | P(EC)^2 | 1.000 | 1.471 | 1.169 | 0.8779 | 0.6499 | 0.4783 | 0.3511 | 0.2577 | 0.1895 | 0.1398 | 0.1038 | 0.07777 |
//! | P(EC)^3 | 0.8552 | 1.148 | 1.027 | 0.8693 | 0.7153 | 0.5746 | 0.4493 | 0.3396 | 0.2455 | 0.1678 | 0.1080 | 0.06596 |
//!
//! Per evaluation, `beta / m`, two evaluations are the best choice at every order `q >= 2` (e.g.
//! 0.74 at `q = 2` against 0.50 for PEC and 0.38 for three), which is why the stability-bounded
//! mode of [`super::stiffness`] runs P(EC)^2. LSODE's convergence test mostly stops after one
//! evaluation, so a run that is held by stability sits near the PEC column, whose intervals shrink
//! fast with the order: the LSODE order selection, which sees only the error estimates, then
//! drifts to orders 4 to 6 whose intervals are three to ten times shorter than that of P(EC)^2 at
//! order 2 or 3.

use std::sync::OnceLock;

use super::adams::{AdamsCoefficients, MAX_ORDER};

/// Corrector evaluations per step for which intervals are tabulated (`m = 1 ..= 3`).
pub const MAX_EVALUATIONS: usize = 3;

/// The root modulus below which a step counts as damping the stiff modes (see
/// [`StabilityIntervals::solved_cap`]).
pub const DAMPING: f64 = 0.9;

/// Where the scan for the boundary starts and how far it goes (`|w|`).
const SCAN_START: f64 = 1e-5;
const SCAN_RATIO: f64 = 1.25;
const SCAN_END: f64 = 100.0;
/// Relative width of the bracket at which the bisection stops.
const BISECTION_TOLERANCE: f64 = 1e-6;

/// `m` for the corrector solved exactly (the Newton iteration of [`super::newton`]): the
/// Adams-Moulton formula itself, `e = (w z_0 - z_1) / (1 - w l_0)`, i.e. `S = 1 / (1 - w l_0)`.
pub const SOLVED: usize = 0;

/// `beta(q, m)` for `q = 1 ..= MAX_ORDER`, `m = SOLVED` and `m = 1 ..= MAX_EVALUATIONS`.
#[derive(Clone, Debug)]
pub struct StabilityIntervals {
    beta: [[f64; MAX_ORDER + 1]; MAX_EVALUATIONS + 1],
    /// [`Self::solved_cap`] by order.
    solved_cap: [f64; MAX_ORDER + 1],
}

impl StabilityIntervals {
    /// The table, computed on first use (about a hundred Schur-Cohn tests per entry).
    pub fn get() -> &'static Self {
        static TABLE: OnceLock<StabilityIntervals> = OnceLock::new();
        TABLE.get_or_init(|| {
            let coef = AdamsCoefficients::new();
            let mut beta = [[0.0; MAX_ORDER + 1]; MAX_EVALUATIONS + 1];
            for (m, row) in beta.iter_mut().enumerate() {
                for (q, b) in row.iter_mut().enumerate().skip(1) {
                    *b = boundary(&coef, q, m);
                }
            }
            let mut solved_cap = beta[SOLVED];
            for (q, cap) in solved_cap.iter_mut().enumerate().skip(1) {
                if cap.is_infinite() {
                    *cap = damped_boundary(&coef, q);
                }
            }
            StabilityIntervals { beta, solved_cap }
        })
    }

    /// `beta(q, m)`: the scheme of order `q` with `m` corrector evaluations (or with the corrector
    /// solved, `m = SOLVED`) is stable on `y' = lambda y` for real `h lambda` in `(-beta, 0]`;
    /// infinite when no boundary is found up to `|h lambda| = 100` (the A-stable orders 1 and 2
    /// with the corrector solved).
    #[inline]
    pub fn beta(&self, q: usize, m: usize) -> f64 {
        self.beta[m][q]
    }

    /// The bound on `|h lambda|` the chord iteration keeps at order `q`: `beta(q, SOLVED)` where
    /// that is finite; for the A-stable orders, the end of the band where every root has modulus
    /// at most [`DAMPING`]. Backward Euler damps at any step (infinite); the trapezoidal rule's
    /// amplification `(1 + w/2) / (1 - w/2)` tends to -1, so its stiff modes, and the errors
    /// committed in them, would persist undamped: the cap is where it reaches -0.9, `|w| = 38`.
    #[inline]
    pub fn solved_cap(&self, q: usize) -> f64 {
        self.solved_cap[q]
    }
}

/// The polynomial `det(zeta I - M(w))`, lowest power first (`q + 2` coefficients).
pub(crate) struct CharacteristicPolynomial {
    q: usize,
    l0: f64,
    /// `1^T N^k l` and `j^T N^k l` (with `j = (0, 1, ..., q)`), `k = 0 ..= q`: `v^T N^k u` is
    /// `S_m (w a_k - b_k)`, so these are all a scan needs.
    a: [f64; MAX_ORDER + 1],
    b: [f64; MAX_ORDER + 1],
    /// `C(i, j)`, `i, j <= q + 1`.
    binom: [[f64; MAX_ORDER + 2]; MAX_ORDER + 2],
}

impl CharacteristicPolynomial {
    pub(crate) fn new(coef: &AdamsCoefficients, q: usize) -> Self {
        let mut binom = [[0.0; MAX_ORDER + 2]; MAX_ORDER + 2];
        for i in 0..=q + 1 {
            binom[i][0] = 1.0;
            for j in 1..=i {
                binom[i][j] = binom[i - 1][j - 1] + binom[i - 1][j];
            }
        }
        let mut x = [0.0; MAX_ORDER + 1];
        x[..=q].copy_from_slice(coef.l(q));
        let (mut a, mut b) = ([0.0; MAX_ORDER + 1], [0.0; MAX_ORDER + 1]);
        for k in 0..=q {
            a[k] = x[..=q].iter().sum();
            b[k] = x[..=q].iter().enumerate().map(|(j, v)| j as f64 * v).sum();
            // x <- N x: (N x)_i = sum_{j > i} C(j, i) x_j, in increasing i so x_j is still old.
            for i in 0..=q {
                x[i] = (i + 1..=q).map(|j| binom[j][i] * x[j]).sum();
            }
        }
        CharacteristicPolynomial {
            q,
            l0: coef.l(q)[0],
            a,
            b,
            binom,
        }
    }

    /// The coefficients of `det(zeta I - M(w))` for `m` evaluations (`m = SOLVED`: the corrector
    /// solved), lowest power first.
    pub(crate) fn at(&self, w: f64, m: usize) -> [f64; MAX_ORDER + 2] {
        let q = self.q;
        let x = w * self.l0;
        let sm: f64 = if m == SOLVED {
            1.0 / (1.0 - x)
        } else {
            (0..m).fold(0.0, |acc, _| acc * x + 1.0)
        };
        // In s: coefficient of s^(q+1) is 1, of s^(q-k) is -S_m (w a_k - b_k).
        let mut cs = [0.0; MAX_ORDER + 2];
        cs[q + 1] = 1.0;
        for k in 0..=q {
            cs[q - k] = -sm * (w * self.a[k] - self.b[k]);
        }
        // s = zeta - 1: zeta^j collects C(i, j) (-1)^(i-j) cs_i.
        let mut cz = [0.0; MAX_ORDER + 2];
        for (j, c) in cz.iter_mut().enumerate().take(q + 2) {
            *c = (j..=q + 1)
                .map(|i| {
                    let sign = if (i - j) % 2 == 0 { 1.0 } else { -1.0 };
                    sign * self.binom[i][j] * cs[i]
                })
                .sum();
        }
        cz
    }
}

/// Whether every root of the real polynomial `sum_k p_k z^k` (lowest power first, nonzero leading
/// coefficient) lies strictly inside the unit circle: the Schur-Cohn reduction
/// `p <- (p_n p(z) - p_0 p*(z)) / z` with `p*(z) = z^n p(1/z)` keeps the roots inside exactly
/// when `|p_0| < |p_n|`.
pub(crate) fn roots_inside_unit_circle(p: &[f64]) -> bool {
    let mut a = [0.0; MAX_ORDER + 2];
    let mut n = p.len() - 1;
    a[..=n].copy_from_slice(p);
    while n > 0 {
        if a[0].abs() >= a[n].abs() {
            return false;
        }
        let (a0, an) = (a[0], a[n]);
        let mut next = [0.0; MAX_ORDER + 2];
        for j in 0..n {
            next[j] = an * a[j + 1] - a0 * a[n - 1 - j];
        }
        // Rescale: the coefficients would otherwise grow like a square per stage.
        let scale = next[..n].iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            return false;
        }
        for (d, s) in a.iter_mut().zip(&next[..n]) {
            *d = s / scale;
        }
        n -= 1;
    }
    true
}

/// For an A-stable order with the corrector solved: the end of the band of `|w|` in which every
/// root of the step has modulus at most [`DAMPING`] (a scan in from `SCAN_START` to the band,
/// through it, then bisection); infinite when the band does not end by `SCAN_END` or never
/// starts.
fn damped_boundary(coef: &AdamsCoefficients, q: usize) -> f64 {
    let poly = CharacteristicPolynomial::new(coef, q);
    let damped = |x: f64| {
        let mut p = poly.at(-x, SOLVED);
        let mut r = 1.0;
        for c in p[..q + 2].iter_mut() {
            *c *= r;
            r *= DAMPING;
        }
        roots_inside_unit_circle(&p[..q + 2])
    };
    let mut x = SCAN_START;
    while !damped(x) {
        x *= SCAN_RATIO;
        if x > SCAN_END {
            return f64::INFINITY;
        }
    }
    let mut lo = x;
    let mut hi = x;
    while damped(hi) {
        lo = hi;
        hi *= SCAN_RATIO;
        if hi > SCAN_END {
            return f64::INFINITY;
        }
    }
    bisect(lo, hi, damped)
}

/// The last point of `[lo, hi]` where `inside` holds (it holds at `lo`, not at `hi`), to a
/// relative [`BISECTION_TOLERANCE`].
fn bisect(mut lo: f64, mut hi: f64, inside: impl Fn(f64) -> bool) -> f64 {
    while hi - lo > BISECTION_TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        if inside(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// `beta(q, m)`: scan `|w|` geometrically to the first unstable point, then bisect.
fn boundary(coef: &AdamsCoefficients, q: usize, m: usize) -> f64 {
    let poly = CharacteristicPolynomial::new(coef, q);
    let stable = |x: f64| roots_inside_unit_circle(&poly.at(-x, m)[..q + 2]);
    let mut lo = 0.0;
    let mut hi = SCAN_START;
    while stable(hi) {
        lo = hi;
        hi *= SCAN_RATIO;
        if hi > SCAN_END {
            return f64::INFINITY;
        }
    }
    bisect(lo, hi, stable)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::{Nordsieck, RhsResult};

    /// The table of the module docs, to its four digits; PEC's first four are
    /// `2/3, 1/2, 2/7, 3/19`.
    #[test]
    fn intervals_match_the_documented_table() {
        let documented: [[f64; 12]; 3] = [
            [
                0.6667, 0.5000, 0.2857, 0.1579, 0.08547, 0.04555, 0.02398, 0.01251, 0.006485,
                0.003343, 0.001717, 0.0008786,
            ],
            [
                1.000, 1.471, 1.169, 0.8779, 0.6499, 0.4783, 0.3511, 0.2577, 0.1895, 0.1398,
                0.1038, 0.07777,
            ],
            [
                0.8552, 1.148, 1.027, 0.8693, 0.7153, 0.5746, 0.4493, 0.3396, 0.2455, 0.1678,
                0.1080, 0.06596,
            ],
        ];
        let table = StabilityIntervals::get();
        for m in 1..=MAX_EVALUATIONS {
            let row: Vec<String> = (1..=MAX_ORDER)
                .map(|q| format!("{:.4e}", table.beta(q, m)))
                .collect();
            println!("m = {m}: {}", row.join(" "));
        }
        for m in 1..=MAX_EVALUATIONS {
            for q in 1..=MAX_ORDER {
                let (b, d) = (table.beta(q, m), documented[m - 1][q - 1]);
                assert!((b - d).abs() <= 1e-3 * d, "q = {q}, m = {m}: {b} vs {d}");
            }
        }
        for (q, exact) in [(1, 2.0 / 3.0), (2, 0.5), (3, 2.0 / 7.0), (4, 3.0 / 19.0)] {
            assert!((table.beta(q, 1) - exact).abs() < 1e-5 * exact, "q = {q}");
        }
    }

    /// With the corrector solved, orders 1 and 2 (backward Euler, the trapezoidal rule) are
    /// A-stable and orders 3 to 6 have the Adams-Moulton real intervals 6, 3, 1.84 and 1.18
    /// (Hairer & Wanner, "Solving ODEs II", sec. V.1, Fig. 1.1; the first two are exact).
    #[test]
    fn solved_corrector_has_the_adams_moulton_intervals() {
        let table = StabilityIntervals::get();
        let row: Vec<String> = (1..=MAX_ORDER)
            .map(|q| format!("{:.4e}", table.beta(q, SOLVED)))
            .collect();
        println!("solved: {}", row.join(" "));
        assert!(table.beta(1, SOLVED).is_infinite() && table.beta(2, SOLVED).is_infinite());
        assert!((table.beta(3, SOLVED) - 6.0).abs() < 1e-5 * 6.0);
        assert!((table.beta(4, SOLVED) - 3.0).abs() < 1e-5 * 3.0);
        for (q, documented) in [(5, 1.84), (6, 1.18)] {
            let b = table.beta(q, SOLVED);
            assert!((b - documented).abs() < 0.01, "q = {q}: {b}");
        }
        assert!(table.solved_cap(1).is_infinite());
        assert!(
            (table.solved_cap(2) - 38.0).abs() < 1e-4 * 38.0,
            "{}",
            table.solved_cap(2)
        );
        for q in 3..=MAX_ORDER {
            assert_eq!(table.solved_cap(q), table.beta(q, SOLVED));
        }
        for q in 3..=MAX_ORDER {
            // Longer than the functional iteration's with one evaluation, by 15 to 77 times.
            assert!(table.beta(q, SOLVED) > 15.0 * table.beta(q, 1), "q = {q}");
        }
    }

    /// The closed-form polynomial has the eigenvalues of the step matrix built column by column
    /// from the scheme's definition: its value at `zeta` equals `det(zeta I - M(w))`, computed by
    /// Gaussian elimination.
    #[test]
    fn characteristic_polynomial_is_the_determinant() {
        let coef = AdamsCoefficients::new();
        for q in [1, 2, 3, 5, 8, 12] {
            let poly = CharacteristicPolynomial::new(&coef, q);
            let l = coef.l(q);
            for m in [SOLVED, 1, 2, 3] {
                for w in [-0.05, -0.4, -1.3] {
                    // Column j of M(w) is the step applied to the unit vector e_j.
                    let dim = q + 1;
                    let mut mat = vec![0.0; dim * dim];
                    for j in 0..dim {
                        let mut zp = vec![0.0; dim];
                        zp[j] = 1.0;
                        crate::ode::pascal::shift(&mut zp, 1, q, true);
                        let mut y = zp[0];
                        let mut e = 0.0;
                        for _ in 0..m {
                            e = w * y - zp[1];
                            y = zp[0] + l[0] * e;
                        }
                        if m == SOLVED {
                            // e = w (z_0 + l_0 e) - z_1, solved for e.
                            e = (w * zp[0] - zp[1]) / (1.0 - w * l[0]);
                        }
                        for i in 0..dim {
                            mat[i * dim + j] = zp[i] + e * l[i];
                        }
                    }
                    let p = poly.at(w, m);
                    for zeta in [0.3, -0.7, 1.1, 2.0] {
                        let mut a: Vec<f64> = mat.iter().map(|v| -v).collect();
                        for i in 0..dim {
                            a[i * dim + i] += zeta;
                        }
                        let det = determinant(&mut a, dim);
                        let val: f64 = p[..dim + 1].iter().rev().fold(0.0, |s, c| s * zeta + c);
                        let scale = p[..dim + 1].iter().map(|c| c.abs()).sum::<f64>()
                            * zeta.abs().max(1.0).powi(dim as i32);
                        assert!(
                            (det - val).abs() < 1e-9 * scale,
                            "q = {q}, m = {m}, w = {w}, zeta = {zeta}: {det} vs {val}"
                        );
                    }
                }
            }
        }
    }

    fn determinant(a: &mut [f64], n: usize) -> f64 {
        let mut det = 1.0;
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))
                .unwrap();
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                det = -det;
            }
            let d = a[k * n + k];
            det *= d;
            if d == 0.0 {
                return 0.0;
            }
            for i in k + 1..n {
                let f = a[i * n + k] / d;
                for j in k..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
            }
        }
        det
    }

    #[test]
    fn schur_cohn_on_known_roots() {
        // (z - 0.5)(z + 0.9) = z^2 + 0.4 z - 0.45: inside.
        assert!(roots_inside_unit_circle(&[-0.45, 0.4, 1.0]));
        // (z - 0.5)(z + 1.1): one root outside.
        assert!(!roots_inside_unit_circle(&[-0.55, 0.6, 1.0]));
        // z^2 + 0.81 (roots +-0.9i) inside, z^2 + 1.21 outside.
        assert!(roots_inside_unit_circle(&[0.81, 0.0, 1.0]));
        assert!(!roots_inside_unit_circle(&[1.21, 0.0, 1.0]));
        // (z - 0.99)^3, a triple root close to the circle.
        assert!(roots_inside_unit_circle(&[-0.970299, 2.9403, -2.97, 1.0]));
    }

    /// No hole inside any interval: stable on a grid of 2000 points across `(-beta, 0)`, unstable
    /// just beyond.
    #[test]
    fn intervals_have_no_holes() {
        let coef = AdamsCoefficients::new();
        let table = StabilityIntervals::get();
        for q in 1..=MAX_ORDER {
            let poly = CharacteristicPolynomial::new(&coef, q);
            for m in 1..=MAX_EVALUATIONS {
                let beta = table.beta(q, m);
                for k in 1..2000 {
                    let x = beta * k as f64 / 2000.0;
                    assert!(
                        roots_inside_unit_circle(&poly.at(-x, m)[..q + 2]),
                        "q = {q}, m = {m}: unstable at h lambda = {}",
                        -x
                    );
                }
                assert!(!roots_inside_unit_circle(
                    &poly.at(-1.001 * beta, m)[..q + 2]
                ));
            }
        }
    }

    /// The same boundary seen by the integrator: fixed steps of the [`Nordsieck`] kernel on
    /// `y' = lambda y` with `m` corrector evaluations shrink at `h lambda = -0.97 beta` and grow at
    /// `-1.03 beta`. At high orders the step matrix is far from normal (a transient growth of 1e6
    /// before the decay sets in at `q = 12`) and its roots are close to the circle (0.999), so the
    /// rate is measured over steps 15 000 ..= 20 000, the history being renormalised every 1000
    /// steps (the problem is linear).
    #[test]
    fn nordsieck_kernel_is_stable_exactly_inside() {
        let table = StabilityIntervals::get();
        for q in 1..=MAX_ORDER {
            for m in 1..=MAX_EVALUATIONS {
                let beta = table.beta(q, m);
                for factor in [0.97, 1.03] {
                    let lambda = -factor * beta;
                    let mut rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
                        out[0] = lambda * y[0];
                        Ok(())
                    };
                    let mut hist: Vec<f64> = (0..=q).map(|j| 1.0 / (1 + j) as f64).collect();
                    let mut log_growth = 0.0;
                    for chunk in 0..20 {
                        let mut nord = Nordsieck::from_history(0.0, 1.0, 1, &hist).unwrap();
                        for _ in 0..1000 {
                            nord.step(&mut rhs, m).unwrap();
                        }
                        let size = (0..=q).map(|j| nord.column(j)[0].abs()).fold(0.0, f64::max);
                        if chunk >= 15 {
                            log_growth += size.ln();
                        }
                        hist = (0..=q).map(|j| nord.column(j)[0] / size).collect();
                    }
                    let rate = log_growth / 5000.0;
                    println!("q = {q}, m = {m}, {factor} beta: log growth per step {rate:.2e}");
                    if factor < 1.0 {
                        assert!(rate < 0.0, "q = {q}, m = {m}: no decay at {factor} beta");
                    } else {
                        assert!(rate > 0.0, "q = {q}, m = {m}: no growth at {factor} beta");
                    }
                }
            }
        }
    }
}
