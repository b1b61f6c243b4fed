//! The error weights and the weighted root-mean-square norm of LSODE (`DEWSET`, `DVNORM`):
//!
//! ```text
//! w_i = rtol |y_i| + atol_i,        ||v|| = sqrt( (1/n) sum_i (v_i / w_i)^2 ).
//! ```
//!
//! A local error `||e|| <= 1` is acceptable. The weights are stored as reciprocals so the norm,
//! evaluated several times per step, costs no division.

use super::parallel::{reduce, Split};
use crate::simd::avx2_dispatch;

/// A weight that cannot be used, by component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BadWeight {
    /// `atol_i = 0` and `y_i = 0`.
    Zero(usize),
    /// `y_i` is not finite.
    NonFinite(usize),
}

/// Sets `inv_w[i] = 1 / (rtol |y_i| + atol_i)`, or names the first component whose weight is zero
/// or not finite (leaving `inv_w` partly filled).
pub(crate) fn set_inverse_weights(
    y: &[f64],
    rtol: f64,
    atol: &[f64],
    inv_w: &mut [f64],
) -> Result<(), BadWeight> {
    let mut all_usable = true;
    for ((w, &yi), &ai) in inv_w.iter_mut().zip(y).zip(atol) {
        let wi = rtol * yi.abs() + ai;
        all_usable &= wi > 0.0 && wi < f64::INFINITY;
        *w = 1.0 / wi;
    }
    if all_usable {
        return Ok(());
    }
    for (i, (&yi, &ai)) in y.iter().zip(atol).enumerate() {
        let wi = rtol * yi.abs() + ai;
        if !wi.is_finite() {
            return Err(BadWeight::NonFinite(i));
        }
        if wi <= 0.0 {
            return Err(BadWeight::Zero(i));
        }
    }
    unreachable!("some weight was zero or not finite")
}

/// `sqrt( (1/n) sum (v_i inv_w_i)^2 )`.
///
/// Four interleaved partial sums: a single running sum is one dependent add per element, which for
/// n ~ 100 would cost as much as the rest of a step. Long vectors are summed in parallel pieces
/// whose lane sums are combined in a fixed order ([`super::parallel`]).
#[inline]
pub(crate) fn wrms(v: &[f64], inv_w: &[f64]) -> f64 {
    debug_assert_eq!(v.len(), inv_w.len());
    let acc = reduce(
        Pair { v, inv_w },
        &lane_sums_leaf,
        &|a: [f64; 4], b: [f64; 4]| std::array::from_fn(|k| a[k] + b[k]),
    );
    (((acc[0] + acc[1]) + (acc[2] + acc[3])) / v.len() as f64).sqrt()
}

/// `||a - b||`, summed in four lanes as [`wrms`] (one running sum, as LSODE's `DVNORM` forms it,
/// was a chain of dependent additions that cost 4 % of the paper case); long vectors in parallel
/// pieces whose lane sums are added in a fixed order.
pub(crate) fn wrms_difference(a: &[f64], b: &[f64], inv_w: &[f64]) -> f64 {
    debug_assert!(a.len() == b.len() && a.len() == inv_w.len());
    let acc = reduce(
        Triple { a, b, inv_w },
        &|t: Triple<'_>| {
            let mut acc = [0.0f64; 4];
            let (ac, bc, wc) = (
                t.a.chunks_exact(4),
                t.b.chunks_exact(4),
                t.inv_w.chunks_exact(4),
            );
            let (ar, br, wr) = (ac.remainder(), bc.remainder(), wc.remainder());
            for ((x, y), w) in ac.zip(bc).zip(wc) {
                for k in 0..4 {
                    let d = (x[k] - y[k]) * w[k];
                    acc[k] += d * d;
                }
            }
            for (k, ((x, y), w)) in ar.iter().zip(br).zip(wr).enumerate() {
                let d = (x - y) * w;
                acc[k] += d * d;
            }
            acc
        },
        &|x: [f64; 4], y: [f64; 4]| std::array::from_fn(|k| x[k] + y[k]),
    );
    (((acc[0] + acc[1]) + (acc[2] + acc[3])) / a.len() as f64).sqrt()
}

struct Triple<'a> {
    a: &'a [f64],
    b: &'a [f64],
    inv_w: &'a [f64],
}

impl Split for Triple<'_> {
    fn len(&self) -> usize {
        self.a.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (aa, ab) = self.a.split_at(mid);
        let (ba, bb) = self.b.split_at(mid);
        let (wa, wb) = self.inv_w.split_at(mid);
        (
            Triple {
                a: aa,
                b: ba,
                inv_w: wa,
            },
            Triple {
                a: ab,
                b: bb,
                inv_w: wb,
            },
        )
    }
}

struct Pair<'a> {
    v: &'a [f64],
    inv_w: &'a [f64],
}

impl Split for Pair<'_> {
    fn len(&self) -> usize {
        self.v.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (va, vb) = self.v.split_at(mid);
        let (wa, wb) = self.inv_w.split_at(mid);
        (Pair { v: va, inv_w: wa }, Pair { v: vb, inv_w: wb })
    }
}

avx2_dispatch! {
    fn lane_sums_leaf<>(p: Pair<'_>) -> [f64; 4] => lane_sums
}

#[inline(always)]
fn lane_sums(p: Pair<'_>) -> [f64; 4] {
    let mut acc = [0.0f64; 4];
    let (vc, wc) = (p.v.chunks_exact(4), p.inv_w.chunks_exact(4));
    let (vr, wr) = (vc.remainder(), wc.remainder());
    for (a, w) in vc.zip(wc) {
        for k in 0..4 {
            let t = a[k] * w[k];
            acc[k] += t * t;
        }
    }
    for (k, (a, w)) in vr.iter().zip(wr).enumerate() {
        let t = a * w;
        acc[k] += t * t;
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norm_of_the_weights_themselves_is_one() {
        let y = [1.0, -2.0, 0.0, 5.0];
        let atol = [1e-3, 1e-3, 1e-2, 0.0];
        let mut inv_w = [0.0; 4];
        set_inverse_weights(&y, 1e-2, &atol, &mut inv_w).unwrap();
        let w: Vec<f64> = inv_w.iter().map(|v| 1.0 / v).collect();
        assert!((w[0] - 0.011).abs() < 1e-15);
        assert!((w[2] - 0.01).abs() < 1e-15);
        assert!((wrms(&w, &inv_w) - 1.0).abs() < 1e-15);
        // One component of size 2 w_i among four: sqrt(4/4) = 1.
        let v = [2.0 * w[0], 0.0, 0.0, 0.0];
        assert!((wrms(&v, &inv_w) - 1.0).abs() < 1e-15);
        // Lengths that are not a multiple of the four partial sums.
        for n in 1..=9 {
            let v: Vec<f64> = (0..n).map(|i| (i + 1) as f64).collect();
            let ones = vec![1.0; n];
            let exact = ((0..n).map(|i| ((i + 1) * (i + 1)) as f64).sum::<f64>() / n as f64).sqrt();
            assert!((wrms(&v, &ones) - exact).abs() < 1e-14 * exact, "n = {n}");
        }
    }

    #[test]
    fn bad_weights_are_reported_by_index() {
        let mut inv_w = [0.0; 3];
        let r = set_inverse_weights(&[1.0, 0.0, 0.0], 1e-6, &[1e-9, 0.0, 0.0], &mut inv_w);
        assert_eq!(r, Err(BadWeight::Zero(1)));
        let r = set_inverse_weights(&[1.0, f64::NAN], 1e-6, &[1e-9, 1e-9], &mut inv_w[..2]);
        assert_eq!(r, Err(BadWeight::NonFinite(1)));
    }
}
