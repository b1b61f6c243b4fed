//! Linear least squares by Givens rotations, one equation at a time, for many right-hand sides.
//!
//! QSHEP2D (Renka 1988, subroutines GIVENS and ROTATE) triangularises its 5-column regression
//! matrix by plane rotations as the equations arrive and never stores Q. Here the right-hand sides
//! are the unit vectors `w_i e_i` of the data equations, so back substitution yields the whole
//! solution operator `S = R^-1 Q^T` (5 x m): the fit of any data vector is then `S b`, which lets
//! one factorisation serve every value column and every time step. A rotation acts on the pair
//! (row j of R, new row) as
//!
//! ```text
//! [ c  s ] [ R_j ]      c = a / r,  s = b / r,  r = hypot(a, b),
//! [-s  c ] [ new ]      (a, b) = (R_jj, new_j)  so that new_j becomes 0,
//! ```
//!
//! which is orthogonal, hence as well conditioned as the data allow (no normal equations).

use super::params::LMAX;

/// Number of unknowns: the coefficients of `dx^2, dx dy, dy^2, dx, dy`.
pub(crate) const NCOEF: usize = 5;

/// An upper-triangular `R` and the rotated right-hand sides `Q^T B` for `m <= LMAX` unit
/// right-hand sides.
#[derive(Debug, Clone)]
pub(crate) struct GivensQr {
    r: [[f64; NCOEF]; NCOEF],
    qtb: [[f64; LMAX]; NCOEF],
    m: usize,
    /// Right-hand sides `0..used` may be nonzero in `qtb`; the others are exactly zero (no
    /// equation has touched them), so a rotation leaves them zero and skips them.
    used: usize,
}

impl GivensQr {
    /// An empty system (R = 0) for `m` right-hand sides.
    pub(crate) fn new(m: usize) -> Self {
        assert!(m <= LMAX, "at most {LMAX} right-hand sides");
        Self {
            r: [[0.0; NCOEF]; NCOEF],
            qtb: [[0.0; LMAX]; NCOEF],
            m,
            used: 0,
        }
    }

    /// Adds the equation `row . x = rhs`, where the right-hand side is `value` at column `slot` of
    /// the unit block (`Some((slot, value))`) or zero in every column (`None`, a damping row).
    pub(crate) fn add_row(&mut self, row: [f64; NCOEF], rhs: Option<(usize, f64)>) {
        let mut row = row;
        let mut b = [0.0; LMAX];
        if let Some((slot, value)) = rhs {
            b[slot] = value;
            self.used = self.used.max(slot + 1);
        }
        // In slot order (as `assemble` adds them) slot i rotates i + 1 columns, not m: the
        // fit costs about half the rotations, with the same numbers.
        let used = self.used;
        for j in 0..NCOEF {
            if row[j] == 0.0 {
                continue;
            }
            let a = self.r[j][j];
            let r = (a * a + row[j] * row[j]).sqrt();
            let (c, s) = (a / r, row[j] / r);
            self.r[j][j] = r;
            row[j] = 0.0;
            let pairs = self.r[j][j + 1..].iter_mut().zip(&mut row[j + 1..]);
            let rhs_pairs = self.qtb[j][..used].iter_mut().zip(&mut b[..used]);
            for (x, y) in pairs.chain(rhs_pairs) {
                (*x, *y) = (c * *x + s * *y, -s * *x + c * *y);
            }
        }
    }

    /// `min_j |R_jj|`, QSHEP2D's conditioning measure `DMIN`.
    pub(crate) fn min_abs_diagonal(&self) -> f64 {
        (0..NCOEF)
            .map(|j| self.r[j][j].abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// The solution operator: entry `[col][j]` is `(R^-1 Q^T B)_{j, col}`, the weight of
    /// right-hand side `col` in unknown `j`. Call only when `min_abs_diagonal() > 0`.
    pub(crate) fn solution_operator(&self) -> Vec<[f64; NCOEF]> {
        (0..self.m)
            .map(|col| {
                let mut x = [0.0; NCOEF];
                for j in (0..NCOEF).rev() {
                    let t: f64 = self.r[j][j + 1..]
                        .iter()
                        .zip(&x[j + 1..])
                        .map(|(r, x)| r * x)
                        .sum();
                    x[j] = (self.qtb[j][col] - t) / self.r[j][j];
                }
                x
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn matches_an_svd_least_squares_solution() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let m = 17;
        let a = DMatrix::from_fn(m, NCOEF, |_, _| rng.random_range(-1.0..1.0));
        let w: Vec<f64> = (0..m).map(|_| rng.random_range(0.5..2.0)).collect();
        let y: Vec<f64> = (0..m).map(|_| rng.random_range(-3.0..3.0)).collect();

        let mut qr = GivensQr::new(m);
        for i in 0..m {
            let row: [f64; NCOEF] = std::array::from_fn(|j| a[(i, j)]);
            qr.add_row(row, Some((i, w[i])));
        }
        let op = qr.solution_operator();
        let x: Vec<f64> = (0..NCOEF)
            .map(|j| (0..m).map(|i| op[i][j] * y[i]).sum())
            .collect();

        // Independent reference: SVD least squares of A x = diag(w) y.
        let rhs = DVector::from_fn(m, |i, _| w[i] * y[i]);
        let reference = a.clone().svd(true, true).solve(&rhs, 1e-14).unwrap();
        for j in 0..NCOEF {
            assert!(
                (x[j] - reference[j]).abs() <= 1e-12 * (1.0 + reference[j].abs()),
                "x[{j}] = {} vs {}",
                x[j],
                reference[j]
            );
        }
    }

    #[test]
    fn damping_rows_shrink_towards_zero_and_rank_deficiency_shows() {
        // Column 2 duplicates column 0: rank 4.
        let mut qr = GivensQr::new(8);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for i in 0..8 {
            let mut row: [f64; NCOEF] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            row[2] = row[0];
            qr.add_row(row, Some((i, 1.0)));
        }
        assert!(qr.min_abs_diagonal() < 1e-14);
        for j in 0..3 {
            let mut row = [0.0; NCOEF];
            row[j] = 1.0;
            qr.add_row(row, None);
        }
        assert!(qr.min_abs_diagonal() > 0.1);
    }
}
