//! The corrector iteration's O(n) kernel: one pass that forms the new correction and iterate and
//! the norms the control needs (LSODE `STODE`, labels 270-290).
//!
//! With `f = f(t_{n+1}, y^(m))`, the predicted `z_0`, `z_1` and the weights `w`:
//!
//! ```text
//! e^(m+1) = h f - z_1,   d = e^(m+1) - e^(m),   y^(m+1) = z_0 + l_0 e^(m+1),
//! ```
//!
//! and, in the weighted RMS norm, `||d||` (the convergence measure; `||e^(1)||` at the first
//! iteration), `||e^(m+1)||` and `<d, d_prev>` (for the eigenvalue estimate of
//! [`super::stiffness`]). The sums are kept in four lanes by component index mod 4, added in the
//! order of [`super::norm::wrms`], so the norms are those of `wrms` bit for bit; long arrays are
//! split into pieces whose lane sums are combined as in [`super::parallel`].

use super::parallel::{reduce, Split};
use crate::simd::avx2_dispatch;

/// Lane sums of `(d w)^2`, `(e w)^2` and `(d w)(d_prev w)`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Sums {
    pub dd: [f64; 4],
    pub ee: [f64; 4],
    pub dx: [f64; 4],
}

impl Sums {
    fn add(mut self, o: Sums) -> Sums {
        for k in 0..4 {
            self.dd[k] += o.dd[k];
            self.ee[k] += o.ee[k];
            self.dx[k] += o.dx[k];
        }
        self
    }
}

/// The arrays of one iteration. At the first iteration (`acor` holding no previous correction)
/// `acor` is only written and `dcor` is left alone.
pub(crate) struct CorrectView<'a> {
    pub z0: &'a [f64],
    pub z1: &'a [f64],
    pub fv: &'a [f64],
    pub inv_w: &'a [f64],
    pub y: &'a mut [f64],
    pub acor: &'a mut [f64],
    pub dcor: &'a mut [f64],
}

impl Split for CorrectView<'_> {
    fn len(&self) -> usize {
        self.z0.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (z0a, z0b) = self.z0.split_at(mid);
        let (z1a, z1b) = self.z1.split_at(mid);
        let (fa, fb) = self.fv.split_at(mid);
        let (wa, wb) = self.inv_w.split_at(mid);
        let (ya, yb) = self.y.split_at_mut(mid);
        let (aa, ab) = self.acor.split_at_mut(mid);
        let (da, db) = self.dcor.split_at_mut(mid);
        (
            CorrectView {
                z0: z0a,
                z1: z1a,
                fv: fa,
                inv_w: wa,
                y: ya,
                acor: aa,
                dcor: da,
            },
            CorrectView {
                z0: z0b,
                z1: z1b,
                fv: fb,
                inv_w: wb,
                y: yb,
                acor: ab,
                dcor: db,
            },
        )
    }
}

/// Which iteration: the first (`e^(0) = 0`), the second (`d_prev = e^(1)`, still in `acor`), a
/// later one (`d_prev` in `dcor`), or the second when it is known to be the last (a P(EC)^2
/// step): then only `acor` is written, and `<d, d_prev>` is not formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Iteration {
    First,
    Second,
    Later,
    SecondAndLast,
}

/// One corrector pass over `view`; returns the lane sums (`ee` and `dx` are zero at the first
/// iteration, where `||e|| = ||d||`, and `dx` is zero for `SecondAndLast`).
pub(crate) fn correct(h: f64, l0: f64, view: CorrectView<'_>, iteration: Iteration) -> Sums {
    match iteration {
        Iteration::First => reduce(view, &|v| first_leaf(h, l0, v), &Sums::add),
        Iteration::Second => reduce(view, &|v| later_leaf::<true>(h, l0, v), &Sums::add),
        Iteration::Later => reduce(view, &|v| later_leaf::<false>(h, l0, v), &Sums::add),
        Iteration::SecondAndLast => reduce(view, &|v| last_leaf(h, l0, v), &Sums::add),
    }
}

avx2_dispatch! {
    fn first_leaf<>(h: f64, l0: f64, v: CorrectView<'_>) -> Sums => first
}
avx2_dispatch! {
    fn later_leaf<const SECOND: bool>(h: f64, l0: f64, v: CorrectView<'_>) -> Sums => later
}
avx2_dispatch! {
    fn last_leaf<>(h: f64, l0: f64, v: CorrectView<'_>) -> Sums => last
}

/// `e = h f - z_1`, `acor = e`, `y = z_0 + l_0 e`, lanes of `(e w)^2`.
#[inline(always)]
fn first(h: f64, l0: f64, v: CorrectView<'_>) -> Sums {
    let n = v.z0.len();
    let (z0, z1, fv, inv_w) = (v.z0, &v.z1[..n], &v.fv[..n], &v.inv_w[..n]);
    let (y, acor) = (&mut v.y[..n], &mut v.acor[..n]);
    let mut dd = [0.0; 4];
    let full = n - n % 4;
    for base in (0..full).step_by(4) {
        #[allow(clippy::needless_range_loop)] // k is the lane of component base + k
        for k in 0..4 {
            let i = base + k;
            let e = h * fv[i] - z1[i];
            let ew = e * inv_w[i];
            dd[k] += ew * ew;
            acor[i] = e;
            y[i] = z0[i] + l0 * e;
        }
    }
    for (k, i) in (full..n).enumerate() {
        let e = h * fv[i] - z1[i];
        let ew = e * inv_w[i];
        dd[k] += ew * ew;
        acor[i] = e;
        y[i] = z0[i] + l0 * e;
    }
    Sums {
        dd,
        ..Sums::default()
    }
}

/// `e = h f - z_1`, `d = e - acor`, `acor = e`, lanes of `(d w)^2` and `(e w)^2`: the iterate and
/// the change are not needed after the last iteration (the update forms the new `z_0`).
#[inline(always)]
fn last(h: f64, _l0: f64, v: CorrectView<'_>) -> Sums {
    let n = v.z0.len();
    let (z1, fv, inv_w) = (&v.z1[..n], &v.fv[..n], &v.inv_w[..n]);
    let acor = &mut v.acor[..n];
    let mut s = Sums::default();
    macro_rules! lane {
        ($i:expr, $k:expr) => {{
            let (i, k) = ($i, $k);
            let e = h * fv[i] - z1[i];
            let d = e - acor[i];
            let w = inv_w[i];
            let (dw, ew) = (d * w, e * w);
            s.dd[k] += dw * dw;
            s.ee[k] += ew * ew;
            acor[i] = e;
        }};
    }
    let full = n - n % 4;
    for base in (0..full).step_by(4) {
        for k in 0..4 {
            lane!(base + k, k);
        }
    }
    for (k, i) in (full..n).enumerate() {
        lane!(i, k);
    }
    s
}

/// `e = h f - z_1`, `d = e - acor`, then `dcor = d`, `acor = e`, `y = z_0 + l_0 e`, with the lane
/// sums; the previous change is `acor` itself at the second iteration (`SECOND`), else `dcor`.
#[inline(always)]
fn later<const SECOND: bool>(h: f64, l0: f64, v: CorrectView<'_>) -> Sums {
    let n = v.z0.len();
    let (z0, z1, fv, inv_w) = (v.z0, &v.z1[..n], &v.fv[..n], &v.inv_w[..n]);
    let (y, acor, dcor) = (&mut v.y[..n], &mut v.acor[..n], &mut v.dcor[..n]);
    let mut s = Sums::default();
    // A macro rather than a closure: the closure was not inlined into the loops.
    macro_rules! lane {
        ($i:expr, $k:expr) => {{
            let (i, k) = ($i, $k);
            let e = h * fv[i] - z1[i];
            let a = acor[i];
            let d = e - a;
            let prev = if SECOND { a } else { dcor[i] };
            let w = inv_w[i];
            let (dw, ew) = (d * w, e * w);
            s.dd[k] += dw * dw;
            s.ee[k] += ew * ew;
            s.dx[k] += dw * (prev * w);
            dcor[i] = d;
            acor[i] = e;
            y[i] = z0[i] + l0 * e;
        }};
    }
    let full = n - n % 4;
    for base in (0..full).step_by(4) {
        for k in 0..4 {
            lane!(base + k, k);
        }
    }
    for (k, i) in (full..n).enumerate() {
        lane!(i, k);
    }
    s
}
