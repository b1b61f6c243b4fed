//! Exact mass conservation of a converged iterate: a pressure correction that makes every
//! continuity row of the last assembled system hold to round-off.
//!
//! The continuity rows are `D u + C p = g`, `C` the Rhie-Chow pressure Laplacian
//! (`D_f alpha_f` per link), symmetric positive definite once the pinned pressure of a closed
//! domain (or an open boundary) fixes its level. With the velocity held, `C dp = g - D u - C p`
//! restores every mass balance exactly (sparse Cholesky of `C`, its symbolic analysis reused
//! while the pattern stays), and the face fluxes recovered from the state then add up to zero in
//! every cell. The momentum rows change by `G dp`, of the order of the nonlinear tolerance the
//! iterate was converged to.

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Side};

use super::pattern::BlockPattern;
use crate::error::FlowError;

/// The pressure-Laplacian pattern (lower triangle, one unknown per cell) and its analysis.
struct Analysis {
    pattern: BlockPattern,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Position in the coupled matrix of each lower entry.
    source: Vec<usize>,
    symbolic: SymbolicLlt<usize>,
}

/// Reusable pressure projection.
#[derive(Default)]
pub struct MassProjection {
    analysis: Option<Analysis>,
}

impl std::fmt::Debug for MassProjection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MassProjection")
            .field("analysed", &self.analysis.is_some())
            .finish()
    }
}

impl MassProjection {
    fn analyse(pattern: &BlockPattern, iteration: usize) -> Result<Analysis, FlowError> {
        let n = pattern.col_ptr.len() / 3;
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::new();
        let mut source = Vec::new();
        for c in 0..n {
            for (k, &r) in pattern.blocks_of(c).iter().enumerate() {
                if r >= c {
                    row_idx.push(r);
                    source.push(pattern.at(c, k, 2, 2));
                }
            }
            col_ptr.push(row_idx.len());
        }
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let symbolic =
            SymbolicLlt::try_new(sym, Side::Lower).map_err(|e| FlowError::LinearSolver {
                iteration,
                message: format!("pressure projection analysis: {e:?}"),
            })?;
        Ok(Analysis {
            pattern: pattern.clone(),
            col_ptr,
            row_idx,
            source,
            symbolic,
        })
    }

    /// Corrects the scaled pressures of `x` so that the continuity rows of `values`, `rhs`
    /// hold to round-off; `pin` is the cell whose pressure is fixed (closed domains).
    /// `residual_of(x, r)` writes `rhs - A x` into `r`. Returns the largest continuity residual
    /// left, relative to `scale`.
    #[allow(clippy::too_many_arguments)]
    pub fn project(
        &mut self,
        pattern: &BlockPattern,
        values: &[f64],
        pin: Option<usize>,
        x: &mut [f64],
        mut residual_of: impl FnMut(&[f64], &mut [f64]),
        scale: f64,
        iteration: usize,
    ) -> Result<f64, FlowError> {
        let n = x.len() / 3;
        if !matches!(&self.analysis, Some(a) if a.pattern.same_structure(pattern)) {
            self.analysis = None;
            self.analysis = Some(Self::analyse(pattern, iteration)?);
        }
        let a = self.analysis.as_ref().expect("set above");
        // The pinned cell's row and column become the identity: its pressure stays.
        let lower: Vec<f64> = a
            .source
            .iter()
            .zip(&a.row_idx)
            .zip(column_of(&a.col_ptr))
            .map(|((&k, &r), c)| match pin {
                Some(p) if r == p || c == p => {
                    if r == c {
                        1.0
                    } else {
                        0.0
                    }
                }
                _ => values[k],
            })
            .collect();
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &a.col_ptr, None, &a.row_idx);
        let llt = Llt::try_new_with_symbolic(
            a.symbolic.clone(),
            SparseColMatRef::new(sym, &lower),
            Side::Lower,
        )
        .map_err(|e| FlowError::LinearSolver {
            iteration,
            message: format!("pressure projection: {e:?}"),
        })?;
        let mut r = vec![0.0; x.len()];
        let mut dp = vec![0.0; n];
        let mut worst = f64::INFINITY;
        for sweep in 0..5 {
            residual_of(x, &mut r);
            for c in 0..n {
                dp[c] = if Some(c) == pin { 0.0 } else { r[3 * c + 2] };
            }
            let res = dp.iter().fold(0.0f64, |m, v| m.max(v.abs())) / scale;
            let stalled = res >= 0.5 * worst;
            worst = worst.min(res);
            if stalled || res <= 1e-16 || sweep == 4 {
                break;
            }
            llt.solve_in_place(MatMut::from_column_major_slice_mut(&mut dp, n, 1));
            super::vector_state::settle();
            for c in 0..n {
                x[3 * c + 2] += dp[c];
            }
        }
        super::vector_state::settle();
        Ok(worst)
    }
}

/// The column of each entry of a compressed-column structure.
fn column_of(col_ptr: &[usize]) -> impl Iterator<Item = usize> + '_ {
    col_ptr
        .windows(2)
        .enumerate()
        .flat_map(|(c, w)| std::iter::repeat_n(c, w[1] - w[0]))
}
