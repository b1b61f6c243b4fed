//! Tests of the whole interpolant. Helpers: node sets and Franke's test function.

mod continuity;
mod degenerate;
mod franke;
mod log_form;
mod reproduction;
mod threads;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `n` nodes uniformly at random in the unit square.
pub(super) fn random_points(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| [rng.random(), rng.random()]).collect()
}

/// `side^2` scattered but quasi-uniform nodes: one uniformly random point in each cell of a
/// `side x side` grid of the unit square.
pub(super) fn jittered_points(side: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let h = 1.0 / side as f64;
    (0..side * side)
        .map(|i| {
            let (ix, iy) = ((i % side) as f64, (i / side) as f64);
            [
                (ix + rng.random::<f64>()) * h,
                (iy + rng.random::<f64>()) * h,
            ]
        })
        .collect()
}

/// Franke's test function (R. Franke, "Scattered data interpolation: tests of some methods",
/// Math. Comp. 38 (1982) 181-200), the standard benchmark of QSHEP2D, on the unit square.
pub(super) fn franke(p: [f64; 2]) -> f64 {
    let (x, y) = (9.0 * p[0], 9.0 * p[1]);
    0.75 * (-((x - 2.0).powi(2) + (y - 2.0).powi(2)) / 4.0).exp()
        + 0.75 * (-(x + 1.0).powi(2) / 49.0 - (y + 1.0) / 10.0).exp()
        + 0.5 * (-((x - 7.0).powi(2) + (y - 3.0).powi(2)) / 4.0).exp()
        - 0.2 * (-(x - 4.0).powi(2) - (y - 7.0).powi(2)).exp()
}

/// A `side x side` grid of evaluation points covering the unit square, edges included.
pub(super) fn grid(side: usize) -> Vec<[f64; 2]> {
    let h = 1.0 / (side - 1) as f64;
    (0..side * side)
        .map(|i| [(i % side) as f64 * h, (i / side) as f64 * h])
        .collect()
}
