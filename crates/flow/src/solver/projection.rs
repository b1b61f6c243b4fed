//! Exact mass conservation of a converged iterate: a pressure correction that makes every
//! continuity row of the last assembled system hold to round-off.
//!
//! The continuity rows are `D u + C p = g`, `C` the Rhie-Chow pressure Laplacian
//! (`D_f alpha_f` per link), symmetric positive definite once the pinned pressure of a closed
//! domain (or an open boundary) fixes its level. With the velocity held, `C dp = g - D u - C p`
//! restores every mass balance exactly, and the face fluxes recovered from the state then add
//! up to zero in every cell. The momentum rows change by `G dp`, of the order of the nonlinear
//! tolerance the iterate was converged to.
//!
//! `C dp = r` is solved by conjugate gradients in double precision, to round-off, preconditioned
//! by a single-precision `LDL^T` factor of `C` itself (our two-thread supernodal factorisation
//! and solve, [`supernodal_factor`](super::supernodal_factor) and
//! [`supernodal`](super::supernodal), on faer's symbolic analysis, which is kept while the
//! pattern stays). With the exact matrix factorised in `f32`, the iteration contracts by about
//! `kappa(C) * 6e-8` per step: five or six steps reach round-off at 181k cells. A factor kept
//! from the previous rotor position needed 35-45 (the interface couplings and momentum
//! diagonals change too much), so each projection factorises afresh; at 181k cells that takes
//! a tenth of faer's double-precision Cholesky.

use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::SymbolicSparseColMatRef;
use faer::Side;

use super::pattern::BlockPattern;
use super::supernodal::{SolveScratch, SupernodalSolve};
use super::supernodal_factor::{FactorScratch, Regularisation, SupernodalFactor};
use crate::error::FlowError;

/// Most conjugate-gradient iterations of one correction.
const MAX_ITERATIONS: usize = 60;

/// The pressure-Laplacian pattern (lower triangle, one unknown per cell) and its analysis.
struct Analysis {
    pattern: BlockPattern,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Position in the coupled matrix of each lower entry.
    source: Vec<usize>,
    solve: SupernodalSolve,
    factor: SupernodalFactor,
}

/// Reusable pressure projection.
#[derive(Default)]
pub struct MassProjection {
    analysis: Option<Analysis>,
    /// Single-precision `LDL^T` values of `C` (storage reused between projections).
    factor: Vec<f32>,
    factor_scratch: FactorScratch,
    scratch: SolveScratch,
    /// Conjugate-gradient iterations done so far.
    pub iterations: usize,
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
        let err = |message: String| FlowError::LinearSolver { iteration, message };
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|e| err(format!("pressure projection analysis: {e:?}")))?;
        let solve = SupernodalSolve::new(&symbolic)
            .ok_or_else(|| err("pressure projection analysis: no supernodal structure".into()))?;
        let factor = SupernodalFactor::new(&solve, &col_ptr, &row_idx)
            .ok_or_else(|| err("pressure projection analysis: no supernodal structure".into()))?;
        Ok(Analysis {
            pattern: pattern.clone(),
            col_ptr,
            row_idx,
            source,
            solve,
            factor,
        })
    }

    /// Single-precision `LDL^T` of the lower triangle `lower` (positive definite) into
    /// `self.factor`.
    fn factorize(&mut self, lower: &[f64], iteration: usize) -> Result<(), FlowError> {
        let a = self.analysis.as_ref().expect("analysed");
        let n = a.col_ptr.len() - 1;
        let single: Vec<f32> = lower.iter().map(|&v| v as f32).collect();
        let diag_max = (0..n)
            .map(|c| single[a.col_ptr[c]].abs())
            .fold(0.0f32, f32::max);
        let reg = Regularisation::relative_to(diag_max);
        let signs = vec![1i8; n];
        a.factor
            .factorize(
                &a.solve,
                &single,
                &signs,
                reg,
                &mut self.factor,
                &mut self.factor_scratch,
            )
            .map_err(|e| FlowError::LinearSolver {
                iteration,
                message: format!("pressure projection: {e}"),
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
        self.factorize(&lower, iteration)?;
        let a = self.analysis.as_ref().expect("set above");
        let factor = &self.factor;
        let mut r = vec![0.0; x.len()];
        let mut rc = vec![0.0; n];
        let mut dp = vec![0.0; n];
        let mut work = Work::new(n);
        let mut worst = f64::INFINITY;
        for sweep in 0..5 {
            residual_of(x, &mut r);
            for c in 0..n {
                rc[c] = if Some(c) == pin { 0.0 } else { r[3 * c + 2] };
            }
            let res = rc.iter().fold(0.0f64, |m, v| m.max(v.abs())) / scale;
            let stalled = res >= 0.5 * worst;
            worst = worst.min(res);
            if stalled || res <= 1e-16 || sweep == 4 {
                break;
            }
            // C dp = rc to a residual well below the round-off of the continuity rows.
            let its = pcg(
                a,
                &lower,
                factor,
                &rc,
                &mut dp,
                1e-17 * scale,
                &mut work,
                &mut self.scratch,
            );
            self.iterations += its;
            for c in 0..n {
                x[3 * c + 2] += dp[c];
            }
        }
        super::vector_state::settle();
        Ok(worst)
    }
}

/// Vectors of the conjugate-gradient iteration.
struct Work {
    r: Vec<f64>,
    z: Vec<f64>,
    p: Vec<f64>,
    q: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Self {
        Self {
            r: vec![0.0; n],
            z: vec![0.0; n],
            p: vec![0.0; n],
            q: vec![0.0; n],
        }
    }
}

/// `out = C v` for the symmetric `C` with lower triangle `lower` in the analysis' structure.
fn sym_mul(a: &Analysis, lower: &[f64], v: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for (j, &vj) in v.iter().enumerate() {
        let range = a.col_ptr[j]..a.col_ptr[j + 1];
        for (&i, &l) in a.row_idx[range.clone()].iter().zip(&lower[range]) {
            out[i] += l * vj;
            if i != j {
                out[j] += l * v[i];
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Conjugate gradients for `C dp = rhs` from `dp = 0`, preconditioned by the `LDL^T` values
/// `factor` of an earlier `C`, until `max |rhs - C dp| <= tol` (or stagnation or
/// [`MAX_ITERATIONS`]); returns the iterations.
#[allow(clippy::too_many_arguments)]
fn pcg(
    a: &Analysis,
    lower: &[f64],
    factor: &[f32],
    rhs: &[f64],
    dp: &mut [f64],
    tol: f64,
    w: &mut Work,
    scratch: &mut SolveScratch,
) -> usize {
    dp.iter_mut().for_each(|v| *v = 0.0);
    w.r.copy_from_slice(rhs);
    let precondition = |r: &[f64], z: &mut Vec<f64>, scratch: &mut SolveScratch| {
        z.clear();
        z.extend_from_slice(r);
        a.solve.solve_in_place(factor, z, |_| 1.0, scratch);
    };
    precondition(&w.r, &mut w.z, scratch);
    w.p.copy_from_slice(&w.z);
    let mut rz = dot(&w.r, &w.z);
    for it in 1..=MAX_ITERATIONS {
        sym_mul(a, lower, &w.p, &mut w.q);
        let pq = dot(&w.p, &w.q);
        if pq.is_nan() || rz.is_nan() || pq <= 0.0 || rz <= 0.0 {
            return it;
        }
        let alpha = rz / pq;
        for ((d, r), (p, q)) in dp.iter_mut().zip(w.r.iter_mut()).zip(w.p.iter().zip(&w.q)) {
            *d += alpha * p;
            *r -= alpha * q;
        }
        if w.r.iter().fold(0.0f64, |m, v| m.max(v.abs())) <= tol {
            return it;
        }
        precondition(&w.r, &mut w.z, scratch);
        let rz_new = dot(&w.r, &w.z);
        let beta = rz_new / rz;
        rz = rz_new;
        for (p, z) in w.p.iter_mut().zip(&w.z) {
            *p = z + beta * *p;
        }
    }
    MAX_ITERATIONS
}

/// The column of each entry of a compressed-column structure.
fn column_of(col_ptr: &[usize]) -> impl Iterator<Item = usize> + '_ {
    col_ptr
        .windows(2)
        .enumerate()
        .flat_map(|(c, w)| std::iter::repeat_n(c, w[1] - w[0]))
}
