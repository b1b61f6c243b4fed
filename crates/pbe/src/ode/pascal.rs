//! The Taylor shift of a Nordsieck array by one step, `z <- P z` with the Pascal matrix
//! `P_kj = C(j, k)` (`j >= k`): the prediction of LSODE's `STODE` (label 200), and its inverse,
//! the shift by `-1` (the retraction after a failed step, label 430).
//!
//! The shift is `q` passes of synthetic division: pass `p` adds `z_{k+1}` into `z_k` for
//! `k = q-p ..= q-1`, ascending, so that `z_k` receives the `z_{k+1}` of the previous pass. The
//! same passes subtracting shift by `-1`. Additions only, `q (q+1) / 2` per component.
//!
//! The array is stored by columns (`z_j` contiguous over components), as LSODE's `YH`. Passes over
//! whole columns would read and write every column once per pass; here each component's `q + 1`
//! values are loaded once, shifted in registers and stored, with the order a compile-time constant
//! so the passes unroll and the loop over components vectorizes. Long arrays are shifted in
//! parallel pieces (`super::parallel`); the shift has no reduction, so the result does not
//! depend on the split.

use super::adams::MAX_ORDER;
use super::parallel::{for_each, Columns};
use crate::simd::avx2_dispatch;

/// Shifts the first `q + 1` columns (each of length `n`) of `z` by `+1` (`forward`) or `-1`.
pub(crate) fn shift(z: &mut [f64], n: usize, q: usize, forward: bool) {
    debug_assert!((1..=MAX_ORDER).contains(&q) && z.len() >= (q + 1) * n);
    match (q, forward) {
        (1, true) => run::<2, true>(z, n),
        (2, true) => run::<3, true>(z, n),
        (3, true) => run::<4, true>(z, n),
        (4, true) => run::<5, true>(z, n),
        (5, true) => run::<6, true>(z, n),
        (6, true) => run::<7, true>(z, n),
        (7, true) => run::<8, true>(z, n),
        (8, true) => run::<9, true>(z, n),
        (9, true) => run::<10, true>(z, n),
        (10, true) => run::<11, true>(z, n),
        (11, true) => run::<12, true>(z, n),
        (12, true) => run::<13, true>(z, n),
        (1, false) => run::<2, false>(z, n),
        (2, false) => run::<3, false>(z, n),
        (3, false) => run::<4, false>(z, n),
        (4, false) => run::<5, false>(z, n),
        (5, false) => run::<6, false>(z, n),
        (6, false) => run::<7, false>(z, n),
        (7, false) => run::<8, false>(z, n),
        (8, false) => run::<9, false>(z, n),
        (9, false) => run::<10, false>(z, n),
        (10, false) => run::<11, false>(z, n),
        (11, false) => run::<12, false>(z, n),
        (12, false) => run::<13, false>(z, n),
        _ => unreachable!("order {q} outside 1..={MAX_ORDER}"),
    }
}

fn run<const L: usize, const FORWARD: bool>(z: &mut [f64], n: usize) {
    for_each(Columns::<L>::new(z, n), &shift_leaf::<L, FORWARD>);
}

avx2_dispatch! {
    fn shift_leaf<const L: usize, const FORWARD: bool>(view: Columns<'_, L>) => shift_fixed
}

/// The shift for `L = q + 1` columns.
#[inline(always)]
fn shift_fixed<const L: usize, const FORWARD: bool>(view: Columns<'_, L>) {
    let cols = view.0;
    let n = cols[0].len();
    // Lets the compiler drop the bounds checks of cols[j][i] below.
    for c in &cols {
        assert_eq!(c.len(), n);
    }
    #[allow(clippy::needless_range_loop)] // i indexes L columns at once
    for i in 0..n {
        let mut v = [0.0; L];
        for j in 0..L {
            v[j] = cols[j][i];
        }
        for p in 1..L {
            for k in L - 1 - p..L - 1 {
                if FORWARD {
                    v[k] += v[k + 1];
                } else {
                    v[k] -= v[k + 1];
                }
            }
        }
        for j in 0..L {
            cols[j][i] = v[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binomial(j: usize, k: usize) -> f64 {
        (0..k).fold(1.0, |c, m| c * (j - m) as f64 / (m + 1) as f64)
    }

    /// Against the matrix form: z'_k = sum_{j>=k} C(j, k) z_j forward, with (-1)^(j-k) backward.
    #[test]
    fn shift_is_the_pascal_matrix() {
        let n = 7;
        for q in 1..=MAX_ORDER {
            let z0: Vec<f64> = (0..(q + 1) * n)
                .map(|m| ((m * 37) % 17) as f64 / 8.0 - 1.0)
                .collect();
            for forward in [true, false] {
                let mut z = z0.clone();
                shift(&mut z, n, q, forward);
                for k in 0..=q {
                    for i in 0..n {
                        let exact: f64 = (k..=q)
                            .map(|j| {
                                let s = if forward || (j - k) % 2 == 0 {
                                    1.0
                                } else {
                                    -1.0
                                };
                                s * binomial(j, k) * z0[j * n + i]
                            })
                            .sum();
                        let scale: f64 = (k..=q).map(|j| binomial(j, k)).sum();
                        assert!(
                            (z[k * n + i] - exact).abs() < 1e-15 * scale,
                            "q = {q}, forward = {forward}, z_{k}[{i}]"
                        );
                    }
                }
                // The inverse shift undoes it.
                shift(&mut z, n, q, !forward);
                for (a, b) in z.iter().zip(&z0) {
                    assert!((a - b).abs() < 1e-12, "q = {q}: {a} vs {b}");
                }
            }
        }
    }
}
