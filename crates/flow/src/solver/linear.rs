//! Sparse factors of the coupled system, kept as long as they serve.
//!
//! Two factorisations precondition the coupled system `K x = b`:
//!
//! - [`Factorisation::SymmetricLdlt`] (default): `LDL^T` of the symmetric part of `E K`, `E`
//!   flipping the sign of the continuity rows. With the momentum and continuity rows of
//!   [`assemble`](super::assemble), `E K = [[A, G], [G^T, -C]] + N`: the viscous block `A` is
//!   symmetric positive definite, the Rhie-Chow block `C` positive semi-definite, and the
//!   remainder `N` (interpolation weights `w != 1/2`, wall pressure terms) is small. The
//!   symmetric part is
//!   quasi-definite, so `LDL^T` exists for any symmetric ordering without pivoting (Vanderbei
//!   1995, SIAM J. Optim. 5, 100; pivots of the wrong sign or below 1e-14 of the largest
//!   diagonal are regularised) and faer's AMD ordering keeps its fill several times below
//!   that of a partial-pivoting LU (whose structure must allow for every pivot sequence). It is
//!   not an exact inverse of `K`: the Picard iteration does not need one, and a converged
//!   iterate is made to conserve mass to round-off by a pressure projection
//!   ([`projection`](super::projection)) rather than by solving `K` exactly. Identity rows (the
//!   pressure pin of a closed domain) become identity rows and columns.
//! - [`Factorisation::SymmetricLdltSingle`]: the same `LDL^T` in single precision. The
//!   triangular solves, one per Picard iteration, read the whole factor (27 million entries at
//!   91k cells) twice: `f32` halves that traffic. Residuals, iterates and the
//!   projection stay `f64`, so only the preconditioner is rounded, which changes neither the
//!   iteration counts nor the converged solution (`solver::tests::factorisation`). faer does
//!   the symbolic analysis (AMD ordering, supernodes); the numeric factorisation
//!   ([`supernodal_factor`](super::supernodal_factor)) and the triangular solves
//!   ([`supernodal`](super::supernodal)) are our own two-thread code on faer's supernodal
//!   value layout, with faer's pivot regularisation. faer factorises the double-precision
//!   `LDL^T` (and the single-precision one of a simplicial analysis).
//! - [`Factorisation::Lu`]: faer's sparse LU of `K` itself (COLAMD ordering, partial pivoting).
//!
//! The symbolic analysis (fill-reducing ordering, elimination structure) is reused for every
//! matrix with the same pattern: across Picard iterations always, across rotor positions
//! while they stay within one [`PatternWindow`](super::window::PatternWindow). The numeric factors are reused too: the
//! Picard iteration takes defect-correction steps `x + M^-1 (b - A x)` with the factors `M` of an
//! earlier matrix, which converge to the same solution, and refactorises only when that slows
//! down (see [`stokes`](super::stokes)). A matrix from another rotor position (other interface
//! couplings) still preconditions well, so the factors also carry over between positions.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LdltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};
use rayon::prelude::*;

use super::params::Factorisation;
use super::pattern::BlockPattern;
use super::projection::MassProjection;
use super::supernodal::{workspace, SolveScratch, SupernodalSolve};
use super::supernodal_factor::{FactorScratch, Regularisation, SupernodalFactor};
use crate::error::FlowError;

/// Row and unknown scaling of an assembled system: viscosity and length scales, Pa s and m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Viscosity scale of the momentum rows, Pa s.
    pub mu: f64,
    /// Length scale of the continuity rows, m.
    pub h: f64,
}

/// The lower triangle of the symmetric part of `E K` in compressed columns, with the position
/// of each of its entries and of the transposed entry in the pattern of `K`.
struct LowerPattern {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// `(position of (i, j) in K, position of (j, i) in K)` per entry.
    source: Vec<(usize, usize)>,
}

impl LowerPattern {
    fn new(pattern: &BlockPattern) -> Self {
        let n = pattern.col_ptr.len() - 1;
        let find = |col: usize, row: usize| -> usize {
            let s = pattern.col_ptr[col];
            s + pattern.row_idx[s..pattern.col_ptr[col + 1]]
                .binary_search(&row)
                .expect("the block pattern is structurally symmetric")
        };
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::with_capacity(pattern.nnz() / 2 + n);
        let mut source = Vec::with_capacity(pattern.nnz() / 2 + n);
        for j in 0..n {
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                let i = pattern.row_idx[k];
                if i >= j {
                    row_idx.push(i);
                    source.push((k, find(i, j)));
                }
            }
            col_ptr.push(row_idx.len());
        }
        Self {
            col_ptr,
            row_idx,
            source,
        }
    }
}

/// `LDL^T` factors of the symmetric part of the sign-flipped matrix, in double or single
/// precision.
enum SymmetricFactors {
    Double(Vec<f64>),
    Single(Vec<f32>),
}

/// The factors of one matrix.
enum Factors {
    Lu(Box<Lu<usize, f64>>),
    Ldlt(SymmetricFactors),
}

/// Symbolic analyses of a pattern.
enum Symbolic {
    Lu(SymbolicLu<usize>),
    Ldlt(Box<(LowerPattern, SymbolicCholesky<usize>)>),
}

/// Sign of row `i` in `E`: continuity rows (every third) flip.
#[inline]
fn row_sign(i: usize) -> f64 {
    if i % 3 == 2 {
        -1.0
    } else {
        1.0
    }
}

/// Rows of `pattern`/`values` with no off-diagonal entry (Dirichlet rows such as a pin).
fn identity_rows(pattern: &BlockPattern, values: &[f64]) -> Vec<bool> {
    let n = pattern.col_ptr.len() - 1;
    let mut off = vec![false; n];
    for j in 0..n {
        let range = pattern.col_ptr[j]..pattern.col_ptr[j + 1];
        for (&i, &v) in pattern.row_idx[range.clone()].iter().zip(&values[range]) {
            if i != j && v != 0.0 {
                off[i] = true;
            }
        }
    }
    off.into_iter().map(|o| !o).collect()
}

/// The factors of the last factorised matrix and the symbolic analysis of its pattern.
#[derive(Default)]
pub struct DirectSolver {
    /// Which factorisation `factorize` computes.
    pub kind: Factorisation,
    symbolic: Option<(BlockPattern, Symbolic)>,
    lu: Option<(Factors, Scaling, usize)>,
    scratch: Option<MemBuffer>,
    /// Single-precision right-hand side of the solves with single-precision factors.
    single: Option<Vec<f32>>,
    /// Our own two-thread solve with the single-precision supernodal factors.
    supernodal: Option<SupernodalSolve>,
    supernodal_scratch: SolveScratch,
    /// Our own two-thread numeric factorisation into the supernodal layout (single precision).
    supernodal_factor: Option<SupernodalFactor>,
    supernodal_factor_scratch: FactorScratch,
    /// faer's workspace of the numeric `LDL^T` factorisation.
    factor_scratch: Option<MemBuffer>,
    /// The pressure projection that makes converged iterates conserve mass exactly.
    pub projection: MassProjection,
    /// Symbolic analyses done so far.
    pub symbolic_count: usize,
    /// Numeric factorisations done so far.
    pub numeric_count: usize,
    /// Triangular solves done so far.
    pub solve_count: usize,
    /// Wall-clock time of the last numeric factorisation, s.
    pub factor_seconds: f64,
    /// Wall-clock time of all numeric factorisations so far, s.
    pub factor_total_seconds: f64,
    /// Wall-clock time of all symbolic analyses so far, s.
    pub symbolic_total_seconds: f64,
    /// Wall-clock time of all triangular solves so far, s.
    pub solve_total_seconds: f64,
    /// Contraction per iteration of the best relative change over the first iterations after
    /// the last factorisation (the rate fresh factors buy), or `None` before any was measured.
    pub fresh_rate: Option<f64>,
}

impl std::fmt::Debug for DirectSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DirectSolver")
            .field("symbolic_count", &self.symbolic_count)
            .field("numeric_count", &self.numeric_count)
            .field("solve_count", &self.solve_count)
            .finish()
    }
}

impl DirectSolver {
    /// A solver computing factorisations of the given kind.
    pub fn new(kind: Factorisation) -> Self {
        Self {
            kind,
            ..Default::default()
        }
    }

    /// Whether the factors invert the factorised matrix exactly (up to round-off).
    pub fn is_exact(&self) -> bool {
        matches!(self.lu, Some((Factors::Lu(_), _, _)))
    }

    /// The scaling of the current factors, if there are factors for `n` unknowns.
    pub fn factor_scaling(&self, n: usize) -> Option<Scaling> {
        match &self.lu {
            Some((_, s, size)) if *size == n => Some(*s),
            _ => None,
        }
    }

    /// Drops the numeric factors (the symbolic analysis stays).
    pub fn forget_factors(&mut self) {
        self.lu = None;
    }

    /// Factorises the matrix given by `pattern` and `values` (assembled with `scaling`).
    pub fn factorize(
        &mut self,
        pattern: &BlockPattern,
        values: &[f64],
        scaling: Scaling,
        iteration: usize,
    ) -> Result<(), FlowError> {
        let n = pattern.col_ptr.len() - 1;
        let err = |message: String| FlowError::LinearSolver { iteration, message };
        let reuse = matches!(&self.symbolic, Some((p, sym)) if p.same_structure(pattern)
            && matches!((sym, self.kind), (Symbolic::Lu(_), Factorisation::Lu)
                | (Symbolic::Ldlt(..), Factorisation::SymmetricLdlt
                    | Factorisation::SymmetricLdltSingle)));
        // Free the old factors first: at paper resolution they take gigabytes. With the same
        // symbolic analysis, the symmetric factors' storage is refilled instead (every
        // factorisation overwrites it), which spares the page faults of a fresh quarter-gigabyte allocation.
        let mut storage = match self.lu.take() {
            Some((Factors::Ldlt(f), ..)) if reuse => Some(f),
            _ => None,
        };
        if !reuse {
            self.symbolic = None;
            self.supernodal = None;
            self.supernodal_factor = None;
            self.factor_scratch = None;
            let t = std::time::Instant::now();
            let sym = match self.kind {
                Factorisation::Lu => {
                    let sym = SymbolicSparseColMatRef::new_checked(
                        n,
                        n,
                        &pattern.col_ptr,
                        None,
                        &pattern.row_idx,
                    );
                    Symbolic::Lu(
                        SymbolicLu::try_new(sym)
                            .map_err(|e| err(format!("symbolic analysis: {e:?}")))?,
                    )
                }
                Factorisation::SymmetricLdlt | Factorisation::SymmetricLdltSingle => {
                    let lower = LowerPattern::new(pattern);
                    let sym = SymbolicSparseColMatRef::new_checked(
                        n,
                        n,
                        &lower.col_ptr,
                        None,
                        &lower.row_idx,
                    );
                    let chol = factorize_symbolic_cholesky(
                        sym,
                        Side::Lower,
                        SymmetricOrdering::Amd,
                        Default::default(),
                    )
                    .map_err(|e| err(format!("symbolic analysis: {e:?}")))?;
                    self.supernodal = SupernodalSolve::new(&chol);
                    self.supernodal_factor = self
                        .supernodal
                        .as_ref()
                        .and_then(|sn| SupernodalFactor::new(sn, &lower.col_ptr, &lower.row_idx));
                    Symbolic::Ldlt(Box::new((lower, chol)))
                }
            };
            self.symbolic = Some((pattern.clone(), sym));
            self.scratch = None;
            self.symbolic_count += 1;
            self.symbolic_total_seconds += t.elapsed().as_secs_f64();
        }
        let (pat, symbolic) = self.symbolic.as_ref().expect("set above");
        let t = std::time::Instant::now();
        let par = faer::get_global_parallelism();
        let factors = match symbolic {
            Symbolic::Lu(symbolic) => {
                let sym =
                    SymbolicSparseColMatRef::new_checked(n, n, &pat.col_ptr, None, &pat.row_idx);
                let a = SparseColMatRef::new(sym, values);
                Factors::Lu(Box::new(
                    Lu::try_new_with_symbolic(symbolic.clone(), a)
                        .map_err(|e| err(format!("numeric factorisation: {e:?}")))?,
                ))
            }
            Symbolic::Ldlt(analysis) => {
                let (lower, chol) = &**analysis;
                // An identity row keeps its diagonal and loses its column, so the pinned
                // unknown is fixed and the rest of the matrix stays symmetric.
                let identity = identity_rows(pat, values);
                let sym_values: Vec<f64> = lower
                    .source
                    .par_iter()
                    .zip(lower.row_idx.par_iter())
                    .map(|(&(k, kt), &i)| {
                        let j = pat.row_idx[kt];
                        if identity[i] || identity[j] {
                            if i == j {
                                row_sign(i) * values[k]
                            } else {
                                0.0
                            }
                        } else {
                            0.5 * (row_sign(i) * values[k] + row_sign(j) * values[kt])
                        }
                    })
                    .collect();
                let diag_max = (0..n)
                    .map(|j| sym_values[lower.col_ptr[j]].abs())
                    .fold(0.0, f64::max);
                let signs: Vec<i8> = (0..n)
                    .map(|i| if row_sign(i) > 0.0 { 1 } else { -1 })
                    .collect();
                let mem = &mut self.factor_scratch;
                let factors = if self.kind == Factorisation::SymmetricLdltSingle {
                    let single: Vec<f32> = sym_values.par_iter().map(|&v| v as f32).collect();
                    let mut out = match storage.take() {
                        Some(SymmetricFactors::Single(v)) => v,
                        _ => Vec::new(),
                    };
                    if let (Some(sn), Some(fac)) = (&self.supernodal, &self.supernodal_factor) {
                        let reg = Regularisation::relative_to(diag_max as f32);
                        let scratch = &mut self.supernodal_factor_scratch;
                        fac.factorize(sn, &single, &signs, reg, &mut out, scratch)
                            .map_err(err)?;
                    } else {
                        ldlt_numeric(
                            chol,
                            lower,
                            &single,
                            &signs,
                            diag_max as f32,
                            par,
                            &mut out,
                            mem,
                        )
                        .map_err(err)?;
                    }
                    SymmetricFactors::Single(out)
                } else {
                    let mut out = match storage.take() {
                        Some(SymmetricFactors::Double(v)) => v,
                        _ => Vec::new(),
                    };
                    ldlt_numeric(
                        chol,
                        lower,
                        &sym_values,
                        &signs,
                        diag_max,
                        par,
                        &mut out,
                        mem,
                    )
                    .map_err(err)?;
                    SymmetricFactors::Double(out)
                };
                Factors::Ldlt(factors)
            }
        };
        self.factor_seconds = t.elapsed().as_secs_f64();
        self.factor_total_seconds += self.factor_seconds;
        self.numeric_count += 1;
        self.lu = Some((factors, scaling, n));
        super::vector_state::settle();
        Ok(())
    }

    /// Overwrites `rhs` with `M^-1 rhs`, `M` the factorised matrix (LU) or its preconditioner
    /// (symmetric `LDL^T`).
    ///
    /// # Panics
    /// Without factors of the right size.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let t = std::time::Instant::now();
        let (factors, _, n) = self.lu.as_ref().expect("factorised");
        let n = *n;
        assert_eq!(rhs.len(), n);
        match factors {
            Factors::Lu(lu) => {
                let x = MatMut::from_column_major_slice_mut(rhs, n, 1);
                lu.solve_in_place(x);
            }
            Factors::Ldlt(f) => {
                let Some((_, Symbolic::Ldlt(analysis))) = &self.symbolic else {
                    unreachable!("LDLT factors come with their symbolic analysis");
                };
                if let (SymmetricFactors::Single(values), Some(sn)) = (f, &self.supernodal) {
                    let flip = |i: usize| row_sign(i) as f32;
                    sn.solve_in_place(values, rhs, flip, &mut self.supernodal_scratch);
                    self.solve_count += 1;
                    self.solve_total_seconds += t.elapsed().as_secs_f64();
                    return;
                }
                let chol = &analysis.1;
                let par = faer::get_global_parallelism();
                let mem = self.scratch.get_or_insert_with(|| {
                    MemBuffer::new(
                        chol.solve_in_place_scratch::<f64>(1, par)
                            .or(chol.solve_in_place_scratch::<f32>(1, par)),
                    )
                });
                rhs.par_iter_mut().skip(2).step_by(3).for_each(|v| *v = -*v);
                match f {
                    SymmetricFactors::Double(values) => {
                        LdltRef::new(chol, values).solve_in_place_with_conj(
                            Conj::No,
                            MatMut::from_column_major_slice_mut(rhs, n, 1),
                            par,
                            MemStack::new(mem),
                        );
                    }
                    SymmetricFactors::Single(values) => {
                        let single = self.single.get_or_insert_with(Vec::new);
                        single.resize(n, 0.0);
                        single
                            .par_iter_mut()
                            .zip(rhs.par_iter())
                            .for_each(|(s, &v)| *s = v as f32);
                        LdltRef::new(chol, values).solve_in_place_with_conj(
                            Conj::No,
                            MatMut::from_column_major_slice_mut(single, n, 1),
                            par,
                            MemStack::new(mem),
                        );
                        rhs.par_iter_mut()
                            .zip(single.par_iter())
                            .for_each(|(v, &s)| *v = s as f64);
                    }
                }
            }
        }
        super::vector_state::settle();
        self.solve_count += 1;
        self.solve_total_seconds += t.elapsed().as_secs_f64();
    }
}

/// Numeric `LDL^T` factorisation, in the precision of `values`, of the symmetric matrix with
/// the lower triangle `lower` (values `values`), pivots of the wrong sign (by `signs`) or below
/// `1e-14 diag_max` regularised, into `l_values` (resized; any contents). `mem` keeps faer's
/// workspace between calls with the same symbolic analysis.
#[allow(clippy::too_many_arguments)]
fn ldlt_numeric<T>(
    chol: &SymbolicCholesky<usize>,
    lower: &LowerPattern,
    values: &[T],
    signs: &[i8],
    diag_max: T,
    par: faer::Par,
    l_values: &mut Vec<T>,
    mem: &mut Option<MemBuffer>,
) -> Result<(), String>
where
    T: faer::traits::RealField + Copy + From<f32>,
{
    let n = lower.col_ptr.len() - 1;
    l_values.resize(chol.len_val(), T::from(0.0));
    let mem = workspace(
        mem,
        chol.factorize_numeric_ldlt_scratch::<T>(par, Default::default()),
    )?;
    let sym = SymbolicSparseColMatRef::new_checked(n, n, &lower.col_ptr, None, &lower.row_idx);
    let a = SparseColMatRef::new(sym, values);
    let regularization = LdltRegularization {
        dynamic_regularization_signs: Some(signs),
        dynamic_regularization_delta: T::from(1e-10) * diag_max,
        dynamic_regularization_epsilon: T::from(1e-14) * diag_max,
    };
    chol.factorize_numeric_ldlt(
        l_values,
        a,
        Side::Lower,
        regularization,
        par,
        MemStack::new(mem),
        Default::default(),
    )
    .map_err(|e| format!("numeric factorisation: {e:?}"))?;
    Ok(())
}

/// `out = b - A x` for the matrix of `pattern` and `values`; returns `max |out|`.
///
/// Row-wise by cells in parallel (through the pattern's transposed block positions), each row
/// summed in a fixed order, so the result does not depend on the thread count.
pub fn residual(
    pattern: &BlockPattern,
    values: &[f64],
    x: &[f64],
    b: &[f64],
    out: &mut [f64],
) -> f64 {
    out.par_chunks_mut(3)
        .zip(b.par_chunks(3))
        .enumerate()
        .map(|(r, (o, br))| {
            let mut acc = [br[0], br[1], br[2]];
            for (&c, &k) in pattern.blocks_of(r).iter().zip(pattern.transposed_of(r)) {
                for j in 0..3 {
                    let xj = x[3 * c + j];
                    let base = pattern.at(c, k, 0, j);
                    for (i, a) in acc.iter_mut().enumerate() {
                        *a -= values[base + i] * xj;
                    }
                }
            }
            o.copy_from_slice(&acc);
            acc.iter().fold(0.0f64, |m, v| m.max(v.abs()))
        })
        .reduce(|| 0.0, f64::max)
}
