//! The O(n) work between steps: the update `z <- z + e l` after an accepted step (LSODE `STODE`
//! label 450), fused with the error weights `1 / (rtol |z_0| + atol)` of the next step
//! ([`super::norm`]); and the rescaling `z_j <- r^j z_j` of a step-size change.
//!
//! Both run over every component once, with all columns of that component in registers, the
//! number of columns a compile-time constant; long arrays are processed in parallel pieces
//! ([`super::parallel`]). Neither has a reduction that depends on the split.

use super::adams::MAX_ORDER;
use super::parallel::{for_each, reduce, Columns, Split};
use crate::simd::avx2_dispatch;

/// The absolute tolerance of the weights: one for all components (no array to read) or one each.
#[derive(Clone, Copy, Debug)]
pub(crate) enum AtolRef<'a> {
    Scalar(f64),
    Vector(&'a [f64]),
}

impl<'a> AtolRef<'a> {
    fn split_at(self, mid: usize) -> (Self, Self) {
        match self {
            AtolRef::Scalar(a) => (AtolRef::Scalar(a), AtolRef::Scalar(a)),
            AtolRef::Vector(v) => {
                let (a, b) = v.split_at(mid);
                (AtolRef::Vector(a), AtolRef::Vector(b))
            }
        }
    }
}

/// The arrays of the update: the columns, the correction, and optionally the weights to set.
pub(crate) struct UpdateView<'a, const L: usize> {
    cols: Columns<'a, L>,
    acor: &'a [f64],
    weights: Option<(&'a mut [f64], AtolRef<'a>)>,
}

impl<const L: usize> Split for UpdateView<'_, L> {
    fn len(&self) -> usize {
        self.acor.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (ca, cb) = self.cols.split_at(mid);
        let (aa, ab) = self.acor.split_at(mid);
        let (wa, wb) = match self.weights {
            Some((w, atol)) => {
                let (w1, w2) = w.split_at_mut(mid);
                let (t1, t2) = atol.split_at(mid);
                (Some((w1, t1)), Some((w2, t2)))
            }
            None => (None, None),
        };
        (
            UpdateView {
                cols: ca,
                acor: aa,
                weights: wa,
            },
            UpdateView {
                cols: cb,
                acor: ab,
                weights: wb,
            },
        )
    }
}

/// `z_j += l_j e` for the `l.len()` columns of `z` (each of length `n`); with `weights =
/// Some((rtol, atol, inv_w))` also `inv_w = 1 / (rtol |z_0| + atol)` from the updated `z_0`.
/// Returns true when every weight is positive and finite, false when some may not be (then the
/// caller checks component by component): `sum (w + 1/w)` is finite exactly when no `w` is zero,
/// infinite or NaN, unless it overflows. A running sum vectorizes where a per-component test of
/// the bits does not.
pub(crate) fn update(
    z: &mut [f64],
    n: usize,
    l: &[f64],
    acor: &[f64],
    weights: Option<(f64, AtolRef<'_>, &mut [f64])>,
) -> bool {
    let count = l.len();
    let rtol = weights.as_ref().map_or(0.0, |w| w.0);
    let weights = weights.map(|(_, atol, inv_w)| (inv_w, atol));
    match count {
        2 => run::<2>(z, n, l, acor, rtol, weights),
        3 => run::<3>(z, n, l, acor, rtol, weights),
        4 => run::<4>(z, n, l, acor, rtol, weights),
        5 => run::<5>(z, n, l, acor, rtol, weights),
        6 => run::<6>(z, n, l, acor, rtol, weights),
        7 => run::<7>(z, n, l, acor, rtol, weights),
        8 => run::<8>(z, n, l, acor, rtol, weights),
        9 => run::<9>(z, n, l, acor, rtol, weights),
        10 => run::<10>(z, n, l, acor, rtol, weights),
        11 => run::<11>(z, n, l, acor, rtol, weights),
        12 => run::<12>(z, n, l, acor, rtol, weights),
        13 => run::<13>(z, n, l, acor, rtol, weights),
        _ => unreachable!("{count} columns outside 2..={}", MAX_ORDER + 1),
    }
}

fn run<const L: usize>(
    z: &mut [f64],
    n: usize,
    l: &[f64],
    acor: &[f64],
    rtol: f64,
    weights: Option<(&mut [f64], AtolRef<'_>)>,
) -> bool {
    let coef: [f64; L] = std::array::from_fn(|j| l[j]);
    let view = UpdateView {
        cols: Columns::<L>::new(z, n),
        acor,
        weights,
    };
    reduce(view, &|v| update_leaf::<L>(v, &coef, rtol), &|a, b| a && b)
}

avx2_dispatch! {
    fn update_leaf<const L: usize>(v: UpdateView<'_, L>, l: &[f64; L], rtol: f64) -> bool
        => update_fixed
}

#[inline(always)]
fn update_fixed<const L: usize>(v: UpdateView<'_, L>, l: &[f64; L], rtol: f64) -> bool {
    let mut cols = v.cols.0;
    let n = v.acor.len();
    for c in &cols {
        assert_eq!(c.len(), n);
    }
    match v.weights {
        None => {
            update_blocks::<L, false>(&mut cols, v.acor, l, rtol, |_| 0.0, &mut []);
            true
        }
        Some((inv_w, AtolRef::Scalar(a))) => {
            update_blocks::<L, true>(&mut cols, v.acor, l, rtol, |_| a, &mut inv_w[..n])
        }
        Some((inv_w, AtolRef::Vector(atol))) => {
            let atol = &atol[..n];
            update_blocks::<L, true>(&mut cols, v.acor, l, rtol, |i| atol[i], &mut inv_w[..n])
        }
    }
}

/// `z_j += l_j e` over blocks of four components, whose lanes vectorize, and with `WEIGH` the
/// weights `inv_w = 1 / (rtol |z_0| + atol(i))` of the block; the last `n % 4` components one by
/// one. The finiteness check is summed in four lanes too: one running sum would be a chain of
/// dependent additions, the slowest part of the pass.
#[inline(always)]
fn update_blocks<const L: usize, const WEIGH: bool>(
    cols: &mut [&mut [f64]; L],
    acor: &[f64],
    l: &[f64; L],
    rtol: f64,
    atol: impl Fn(usize) -> f64,
    inv_w: &mut [f64],
) -> bool {
    let n = acor.len();
    let full = n - n % 4;
    let mut check = [0.0; 4];
    for base in (0..full).step_by(4) {
        let e: [f64; 4] = acor[base..base + 4].try_into().expect("four lanes");
        let mut z0 = [0.0; 4];
        for j in 0..L {
            let c: &mut [f64; 4] = (&mut cols[j][base..base + 4])
                .try_into()
                .expect("four lanes");
            for k in 0..4 {
                c[k] += l[j] * e[k];
            }
            if j == 0 {
                z0 = *c;
            }
        }
        if WEIGH {
            let w: [f64; 4] = std::array::from_fn(|k| rtol * z0[k].abs() + atol(base + k));
            let inv: [f64; 4] = std::array::from_fn(|k| 1.0 / w[k]);
            let iw: &mut [f64; 4] = (&mut inv_w[base..base + 4]).try_into().expect("four lanes");
            *iw = inv;
            for k in 0..4 {
                check[k] += w[k] + inv[k];
            }
        }
    }
    for i in full..n {
        let e = acor[i];
        for j in 0..L {
            cols[j][i] += l[j] * e;
        }
        if WEIGH {
            let w = rtol * cols[0][i].abs() + atol(i);
            inv_w[i] = 1.0 / w;
            check[i - full] += w + inv_w[i];
        }
    }
    check.iter().sum::<f64>().is_finite()
}

/// `z_j *= r^j`, `j = 1 ..= q`, for the first `q + 1` columns of `z` (each of length `n`).
pub(crate) fn rescale(z: &mut [f64], n: usize, q: usize, r: f64) {
    let mut powers = [1.0; MAX_ORDER + 1];
    for j in 1..=q {
        powers[j] = powers[j - 1] * r;
    }
    match q + 1 {
        2 => rescale_run::<2>(z, n, &powers),
        3 => rescale_run::<3>(z, n, &powers),
        4 => rescale_run::<4>(z, n, &powers),
        5 => rescale_run::<5>(z, n, &powers),
        6 => rescale_run::<6>(z, n, &powers),
        7 => rescale_run::<7>(z, n, &powers),
        8 => rescale_run::<8>(z, n, &powers),
        9 => rescale_run::<9>(z, n, &powers),
        10 => rescale_run::<10>(z, n, &powers),
        11 => rescale_run::<11>(z, n, &powers),
        12 => rescale_run::<12>(z, n, &powers),
        13 => rescale_run::<13>(z, n, &powers),
        _ => unreachable!("order {q}"),
    }
}

fn rescale_run<const L: usize>(z: &mut [f64], n: usize, powers: &[f64; MAX_ORDER + 1]) {
    let p: [f64; L] = std::array::from_fn(|j| powers[j]);
    for_each(Columns::<L>::new(z, n), &|c| rescale_leaf::<L>(c, &p));
}

avx2_dispatch! {
    fn rescale_leaf<const L: usize>(c: Columns<'_, L>, powers: &[f64; L]) => rescale_fixed
}

#[inline(always)]
fn rescale_fixed<const L: usize>(c: Columns<'_, L>, powers: &[f64; L]) {
    let cols = c.0;
    let n = cols[0].len();
    for col in &cols {
        assert_eq!(col.len(), n);
    }
    #[allow(clippy::needless_range_loop)] // i indexes L columns at once
    for i in 0..n {
        for j in 1..L {
            cols[j][i] *= powers[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::norm::set_inverse_weights;
    use crate::ode::parallel::PARALLEL_MIN;

    /// Against the column-by-column loops they replace, for short and for split arrays.
    #[test]
    fn update_and_rescale_match_the_plain_loops() {
        for n in [7, PARALLEL_MIN + 5] {
            for q in [1, 3, 12] {
                let z0: Vec<f64> = (0..(q + 1) * n)
                    .map(|k| ((k * 31) % 17) as f64 - 8.0)
                    .collect();
                let acor: Vec<f64> = (0..n).map(|i| (i % 5) as f64 * 0.25 - 0.5).collect();
                let l: Vec<f64> = (0..=q).map(|j| 1.0 / (1 + j) as f64).collect();
                let atol = vec![1e-3; n];
                let mut z = z0.clone();
                let mut inv_w = vec![0.0; n];
                assert!(update(
                    &mut z,
                    n,
                    &l,
                    &acor,
                    Some((1e-2, AtolRef::Vector(&atol), &mut inv_w))
                ));
                let mut expected = z0.clone();
                for (j, &lj) in l.iter().enumerate() {
                    for i in 0..n {
                        expected[j * n + i] += lj * acor[i];
                    }
                }
                assert_eq!(z, expected);
                let mut w = vec![0.0; n];
                set_inverse_weights(&expected[..n], 1e-2, &atol, &mut w).unwrap();
                assert_eq!(inv_w, w);
                let mut z_scalar = z0.clone();
                let mut inv_w_scalar = vec![0.0; n];
                let weights = Some((1e-2, AtolRef::Scalar(1e-3), &mut inv_w_scalar[..]));
                assert!(update(&mut z_scalar, n, &l, &acor, weights));
                assert_eq!((&z_scalar, &inv_w_scalar), (&z, &inv_w));

                rescale(&mut z, n, q, 0.7);
                let mut rj = 1.0;
                for j in 1..=q {
                    rj *= 0.7;
                    for i in 0..n {
                        expected[j * n + i] *= rj;
                    }
                }
                assert_eq!(z, expected);
            }
        }
        // A zero weight is reported.
        let mut z = vec![0.0, 1.0, 0.0, 0.0];
        let mut inv_w = [0.0; 2];
        let weights = Some((1e-6, AtolRef::Scalar(0.0), &mut inv_w[..]));
        assert!(!update(&mut z, 2, &[1.0, 1.0], &[0.0, 0.0], weights));
    }
}
