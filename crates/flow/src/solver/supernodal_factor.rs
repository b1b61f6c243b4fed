//! Numeric supernodal `LDL^T` factorisation in single precision, on two threads, into faer's
//! value layout.
//!
//! faer's numeric factorisation of the flow's preconditioner spends most of its time on the
//! overhead of its dense kernels, called for every pair of tens of thousands of supernodes of a
//! few columns each. This one fills exactly the values faer would (per supernode a column-major
//! block of `(ncols + pattern) x ncols`, unit lower diagonal block with `D` on its diagonal, see
//! [`SupernodalSolve`]), left-looking: per supernode in postorder, scatter the columns of the
//! permuted matrix `P A P^T` into the block, subtract the update `L_d D_d L_d^T` of every
//! descendant `d` whose pattern reaches the supernode's columns (through relative row indices),
//! then factorise the diagonal block and scale the rows below. Small updates and small diagonal
//! blocks are plain loops; large ones (the top separators, thousands of columns) go through
//! faer's dense `matmul`, `LDL^T` and triangular solve.
//!
//! **Regularisation** is faer's ([`LdltRegularization`]): a pivot of expected sign `+1` not above
//! `epsilon` becomes `delta`, one of expected sign `-1` not below `-epsilon` becomes `-delta`,
//! and without an expected sign a pivot within `epsilon` of zero becomes `delta` with its sign.
//!
//! **Two threads** take the two bins of the solve's `Schedule` ([`supernodal`](super::supernodal)):
//! a piece is a subtree, so all the descendants that update one of its supernodes lie in the
//! same piece, and each supernode writes only its own block. The top supernodes follow once
//! both bins are done, their large dense kernels on a fixed two-way split. Every supernode's
//! arithmetic is fixed by the structure (descendants in increasing order, the same kernel
//! choice by size), so one thread, running the bins one after the other, gets the same bits.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::{
    cholesky_in_place, cholesky_in_place_scratch, LdltRegularization,
};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::solve_unit_lower_triangular_in_place;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::{Accum, MatMut, MatRef, Par};

use super::supernodal::{workspace, SharedSlice, SupernodalSolve};

/// Sizes from which faer's dense kernels take over from plain loops.
#[derive(Debug, Clone, Copy)]
struct Thresholds {
    /// Smallest `rows x columns x inner dimension` of a descendant's update done by `matmul`.
    update: usize,
    /// Smallest column count of a supernode whose diagonal block faer factorises.
    diagonal: usize,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            update: 1 << 15,
            diagonal: 48,
        }
    }
}

/// Pivot regularisation (faer's semantics, see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct Regularisation {
    /// Value of a regularised pivot, `|delta|`.
    pub delta: f32,
    /// Threshold below which a pivot is regularised, `|epsilon|`.
    pub epsilon: f32,
}

impl Regularisation {
    /// The flow's rule: `delta = 1e-10` and `epsilon = 1e-14` of the largest diagonal entry.
    pub fn relative_to(diag_max: f32) -> Self {
        Self {
            delta: 1e-10 * diag_max,
            epsilon: 1e-14 * diag_max,
        }
    }
}

/// How the entries of the lower triangle of `A` and the descendants' updates reach each
/// supernode's block, for one symbolic analysis.
#[derive(Debug, Clone)]
pub struct SupernodalFactor {
    /// Per supernode, its range in `scatter`; `n_supernodes + 1` entries.
    scatter_ptr: Vec<usize>,
    /// `(position in the supernode's block, index in A's values)` per entry of `A`.
    scatter: Vec<(u32, u32)>,
    /// Per supernode, its range in `descendants`; `n_supernodes + 1` entries.
    desc_ptr: Vec<usize>,
    /// `(descendant, index of its first pattern row in the supernode's columns)`, in
    /// increasing order of descendant per supernode.
    descendants: Vec<(u32, u32)>,
    /// Largest column count of a supernode.
    max_cols: usize,
    thresholds: Thresholds,
}

/// Workspace of one thread.
#[derive(Default)]
struct Workspace {
    /// Row (global, permuted) to row in the current supernode's block, valid on its pattern.
    map: Vec<u32>,
    /// Rows in the current block of a descendant's rows.
    loc: Vec<u32>,
    /// `D L^T` of a descendant's rows in the current columns, for `matmul`.
    scaled: Vec<f32>,
    /// A descendant's update: dense from `matmul`, or one column of it.
    update: Vec<f32>,
    /// faer's scratch of the dense `LDL^T`.
    mem: Option<MemBuffer>,
}

/// Scratch of [`SupernodalFactor::factorize`], reused between calls.
#[derive(Default)]
pub struct FactorScratch {
    signs: Vec<i8>,
    work: [Workspace; 2],
}

impl std::fmt::Debug for FactorScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FactorScratch").finish_non_exhaustive()
    }
}

impl SupernodalFactor {
    /// The maps of the supernodal structure `sn` for matrices whose lower triangle (in the
    /// original, unpermuted numbering) has the compressed columns `col_ptr`, `row_idx`; `None`
    /// when an index does not fit `u32` or an entry lies outside the structure.
    pub fn new(sn: &SupernodalSolve, col_ptr: &[usize], row_idx: &[usize]) -> Option<Self> {
        let n = sn.n;
        let ns = sn.n_supernodes();
        if col_ptr.len() != n + 1 || row_idx.len() >= u32::MAX as usize {
            return None;
        }
        let mut perm_inv = vec![0usize; n];
        if sn.perm_fwd.is_empty() {
            perm_inv.iter_mut().enumerate().for_each(|(i, p)| *p = i);
        } else {
            for (i, &f) in sn.perm_fwd.iter().enumerate() {
                perm_inv[f as usize] = i;
            }
        }
        let mut of_col = vec![0u32; n];
        for s in 0..ns {
            of_col[sn.begin[s] as usize..sn.begin[s + 1] as usize].fill(s as u32);
        }
        // Entry (r, c) of A is entry (perm_inv[r], perm_inv[c]) of P A P^T.
        let mut dest: Vec<(u32, u32, u32)> = Vec::with_capacity(row_idx.len());
        for c in 0..n {
            for (k, &r) in row_idx[col_ptr[c]..col_ptr[c + 1]].iter().enumerate() {
                let (pr, pc) = (perm_inv[r], perm_inv[c]);
                let (i, j) = (pr.max(pc), pr.min(pc));
                let s = of_col[j] as usize;
                let c0 = sn.begin[s] as usize;
                let c1 = sn.begin[s + 1] as usize;
                let nr = c1 - c0 + sn.row_ptr[s + 1] - sn.row_ptr[s];
                let local = if i < c1 {
                    i - c0
                } else {
                    let pat = &sn.rows[sn.row_ptr[s]..sn.row_ptr[s + 1]];
                    c1 - c0 + pat.binary_search(&(i as u32)).ok()?
                };
                let pos = (j - c0) * nr + local;
                dest.push((s as u32, u32::try_from(pos).ok()?, (col_ptr[c] + k) as u32));
            }
        }
        dest.sort_unstable();
        let mut scatter_ptr = vec![0usize; ns + 1];
        for &(s, ..) in &dest {
            scatter_ptr[s as usize + 1] += 1;
        }
        for s in 0..ns {
            scatter_ptr[s + 1] += scatter_ptr[s];
        }
        let scatter = dest.into_iter().map(|(_, p, k)| (p, k)).collect();
        // Descendant d updates every supernode its pattern rows fall in.
        let mut count = vec![0usize; ns + 1];
        let each = |visit: &mut dyn FnMut(usize, usize, usize)| {
            for d in 0..ns {
                let pat = &sn.rows[sn.row_ptr[d]..sn.row_ptr[d + 1]];
                let mut last = u32::MAX;
                for (p, &r) in pat.iter().enumerate() {
                    let s = of_col[r as usize];
                    if s != last {
                        visit(s as usize, d, p);
                        last = s;
                    }
                }
            }
        };
        each(&mut |s, _, _| count[s + 1] += 1);
        for s in 0..ns {
            count[s + 1] += count[s];
        }
        let desc_ptr = count.clone();
        let mut descendants = vec![(0u32, 0u32); desc_ptr[ns]];
        each(&mut |s, d, p| {
            descendants[count[s]] = (d as u32, p as u32);
            count[s] += 1;
        });
        let max_cols = (0..ns)
            .map(|s| (sn.begin[s + 1] - sn.begin[s]) as usize)
            .max()
            .unwrap_or(0);
        Some(Self {
            scatter_ptr,
            scatter,
            desc_ptr,
            descendants,
            max_cols,
            thresholds: Thresholds::default(),
        })
    }

    /// Fills `values` (resized; any contents) with the `LDL^T` factor of `P A P^T` in faer's
    /// supernodal layout, `A` the symmetric matrix with the lower-triangle values `a` (in the
    /// order of the pattern this was built from), `P` the permutation of `sn` (the structure
    /// this was built from). Pivots are regularised towards `signs` (per original row: `+1`,
    /// `-1`, or `0` for no expected sign). Fails on a zero or non-finite pivot left after
    /// regularisation.
    pub fn factorize(
        &self,
        sn: &SupernodalSolve,
        a: &[f32],
        signs: &[i8],
        reg: Regularisation,
        values: &mut Vec<f32>,
        scratch: &mut FactorScratch,
    ) -> Result<(), String> {
        let n = sn.n;
        assert_eq!(signs.len(), n);
        values.resize(*sn.val_ptr.last().unwrap_or(&0), 0.0);
        let psigns = &mut scratch.signs;
        psigns.clear();
        if sn.perm_fwd.is_empty() {
            psigns.extend_from_slice(signs);
        } else {
            psigns.extend(sn.perm_fwd.iter().map(|&f| signs[f as usize]));
        }
        let psigns = &*psigns;
        for ws in scratch.work.iter_mut() {
            ws.map.resize(n, 0);
        }
        let reg = Regularisation {
            delta: reg.delta.abs(),
            epsilon: reg.epsilon.abs(),
        };
        let shared = SharedSlice::new(values);
        let sched = &sn.schedule;
        let [w0, w1] = &mut scratch.work;
        let run = |bin: usize, ws: &mut Workspace| -> Result<(), String> {
            for &(first, last) in &sched.bins[bin] {
                for s in first..=last {
                    // SAFETY: the pieces of the two bins are disjoint subtrees: a supernode
                    // writes only its own block and reads the blocks of its descendants,
                    // finished before it in the same piece.
                    unsafe { self.supernode(sn, s, a, psigns, reg, &shared, ws, Par::Seq)? };
                }
            }
            Ok(())
        };
        let (r0, r1) = rayon::join(|| run(0, w0), || run(1, w1));
        r0?;
        r1?;
        for &s in &sched.top {
            // SAFETY: one thread; every descendant is finished.
            unsafe { self.supernode(sn, s, a, psigns, reg, &shared, w0, Par::rayon(2))? };
        }
        Ok(())
    }

    /// Factorises supernode `s`: scatter, descendants' updates, diagonal block, rows below.
    ///
    /// # Safety
    /// No other thread may access the block of `s` or write the blocks of its descendants.
    #[allow(clippy::too_many_arguments)]
    unsafe fn supernode(
        &self,
        sn: &SupernodalSolve,
        s: usize,
        a: &[f32],
        psigns: &[i8],
        reg: Regularisation,
        values: &SharedSlice,
        ws: &mut Workspace,
        par: Par,
    ) -> Result<(), String> {
        let this = sn.supernode(s);
        let (c0, nc, pat, nr) = (this.first, this.ncols, this.rows, this.nrows());
        let c1 = c0 + nc;
        let m = pat.len();
        // SAFETY: the caller owns the block of s.
        let b = unsafe { values.range(this.values.start, nr * nc) };
        b.fill(0.0);
        for &(p, k) in &self.scatter[self.scatter_ptr[s]..self.scatter_ptr[s + 1]] {
            b[p as usize] += a[k as usize];
        }
        let Workspace {
            map,
            loc,
            scaled,
            update,
            mem,
        } = ws;
        for (k, &r) in pat.iter().enumerate() {
            map[r as usize] = (nc + k) as u32;
        }
        for &(d, p1) in &self.descendants[self.desc_ptr[s]..self.desc_ptr[s + 1]] {
            let (d, p1) = (d as usize, p1 as usize);
            let desc = sn.supernode(d);
            let (dc, dpat, dnr) = (desc.ncols, desc.rows, desc.nrows());
            // SAFETY: d is a finished descendant, not written meanwhile.
            let ld = unsafe { values.range_ref(desc.values.start, dnr * dc) };
            let rows = &dpat[p1..];
            let q = rows.len();
            let w = rows.partition_point(|&r| (r as usize) < c1);
            loc.clear();
            loc.extend(rows.iter().map(|&r| {
                let r = r as usize;
                if r < c1 {
                    (r - c0) as u32
                } else {
                    map[r]
                }
            }));
            if q * w * dc >= self.thresholds.update {
                // update = L_d[rows] (D_d L_d[rows in s]^T), then subtracted at its places.
                scaled.clear();
                for k in 0..dc {
                    let dk = ld[k * dnr + k];
                    let col = &ld[k * dnr + dc + p1..][..w];
                    scaled.extend(col.iter().map(|&l| dk * l));
                }
                update.resize(q * w, 0.0);
                let x = MatRef::from_column_major_slice_with_stride(&ld[dc + p1..], q, dc, dnr);
                let y = MatRef::from_column_major_slice(&scaled[..], w, dc);
                let u = MatMut::from_column_major_slice_mut(&mut update[..], q, w);
                matmul(u, Accum::Replace, x, y.transpose(), 1.0f32, par);
                for t in 0..w {
                    let col = &mut b[loc[t] as usize * nr..][..nr];
                    subtract_at(col, &loc[t..], &update[t * q + t..(t + 1) * q]);
                }
            } else {
                // Per column: the update as a sum of contiguous columns of L_d (which
                // vectorises), then subtracted at its places.
                for t in 0..w {
                    update.clear();
                    update.resize(q - t, 0.0);
                    for k in 0..dc {
                        let lk = &ld[k * dnr + dc + p1 + t..(k + 1) * dnr];
                        let f = ld[k * dnr + k] * lk[0];
                        if f == 0.0 {
                            continue;
                        }
                        for (u, &l) in update.iter_mut().zip(lk) {
                            *u += l * f;
                        }
                    }
                    let col = &mut b[loc[t] as usize * nr..][..nr];
                    subtract_at(col, &loc[t..], update);
                }
            }
        }
        let signs = &psigns[c0..c1];
        if nc < self.thresholds.diagonal {
            for j in 0..nc {
                let (left, right) = b.split_at_mut(j * nr);
                let cj = &mut right[..nr];
                for k in 0..j {
                    let ck = &left[k * nr..(k + 1) * nr];
                    let f = ck[k] * ck[j];
                    if f == 0.0 {
                        continue;
                    }
                    for (x, &l) in cj[j..].iter_mut().zip(&ck[j..]) {
                        *x -= l * f;
                    }
                }
                let dj = regularise(cj[j], signs[j], reg);
                if dj == 0.0 || !dj.is_finite() {
                    return Err(format!("zero pivot at column {}", c0 + j));
                }
                cj[j] = dj;
                let inv = dj.recip();
                cj[j + 1..].iter_mut().for_each(|x| *x *= inv);
            }
        } else {
            let req = cholesky_in_place_scratch::<f32>(self.max_cols, par, Default::default());
            let mem = workspace(mem, req)?;
            let blk = MatMut::from_column_major_slice_mut(b, nr, nc);
            let (mut top, mut bot) = blk.split_at_row_mut(nc);
            cholesky_in_place(
                top.rb_mut(),
                LdltRegularization {
                    dynamic_regularization_signs: Some(signs),
                    dynamic_regularization_delta: reg.delta,
                    dynamic_regularization_epsilon: reg.epsilon,
                },
                par,
                MemStack::new(mem),
                Default::default(),
            )
            .map_err(|e| format!("numeric factorisation: {e:?}"))?;
            for j in 1..nc {
                for i in 0..j {
                    top[(i, j)] = 0.0;
                }
            }
            solve_unit_lower_triangular_in_place(top.rb(), bot.rb_mut().transpose_mut(), par);
            for j in 0..nc {
                let inv = top[(j, j)].recip();
                for i in 0..m {
                    bot[(i, j)] *= inv;
                }
            }
        }
        Ok(())
    }
}

/// `col[at[i]] -= u[i]`, `at` increasing; without the indices when they are consecutive (the
/// common case of rows within one supernode), so the loop vectorises.
#[inline]
fn subtract_at(col: &mut [f32], at: &[u32], u: &[f32]) {
    let (Some(&first), Some(&last)) = (at.first(), at.last()) else {
        return;
    };
    if (last - first) as usize + 1 == at.len() {
        let dst = &mut col[first as usize..=last as usize];
        for (x, &v) in dst.iter_mut().zip(u) {
            *x -= v;
        }
    } else {
        for (&i, &v) in at.iter().zip(u) {
            col[i as usize] -= v;
        }
    }
}

/// The pivot `d` after faer's dynamic regularisation towards the expected `sign`; unchanged
/// when `delta` or `epsilon` is zero.
fn regularise(d: f32, sign: i8, reg: Regularisation) -> f32 {
    if !(reg.delta > 0.0 && reg.epsilon > 0.0) {
        return d;
    }
    let small_or_negative = d <= reg.epsilon;
    let minus_small_or_positive = d >= -reg.epsilon;
    match sign {
        1 if small_or_negative => reg.delta,
        -1 if minus_small_or_positive => -reg.delta,
        1 | -1 => d,
        _ if small_or_negative && minus_small_or_positive => {
            if d < 0.0 {
                -reg.delta
            } else {
                reg.delta
            }
        }
        _ => d,
    }
}

#[cfg(test)]
mod tests {
    use faer::sparse::linalg::cholesky::SymbolicCholesky;
    use faer::sparse::SymbolicSparseColMatRef;

    use super::super::supernodal::tests::{analyse, faer_single, flow_signs, saddle_point};
    use super::super::supernodal::SolveScratch;
    use super::*;

    const REG: Regularisation = Regularisation {
        delta: 1e-6,
        epsilon: 1e-10,
    };

    struct Case {
        n: usize,
        col_ptr: Vec<usize>,
        row_idx: Vec<usize>,
        values: Vec<f64>,
        signs: Vec<i8>,
        chol: SymbolicCholesky<usize>,
    }

    impl Case {
        fn new((n, col_ptr, row_idx, values): (usize, Vec<usize>, Vec<usize>, Vec<f64>)) -> Self {
            let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
            let chol = analyse(sym);
            let signs = flow_signs(n);
            Self {
                n,
                col_ptr,
                row_idx,
                values,
                signs,
                chol,
            }
        }

        fn single(&self) -> Vec<f32> {
            self.values.iter().map(|&v| v as f32).collect()
        }

        /// faer's single-precision factor with the same regularisation.
        fn faer(&self) -> Vec<f32> {
            let (n, chol) = (self.n, &self.chol);
            let sym =
                SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
            faer_single(chol, sym, &self.values, &self.signs, REG.delta, REG.epsilon)
        }

        /// Our factor on `threads` threads with the given kernel thresholds.
        fn ours(&self, threads: usize, thresholds: Thresholds) -> (SupernodalSolve, Vec<f32>) {
            let sn = SupernodalSolve::new(&self.chol).expect("supernodal with a postorder");
            let mut fac = SupernodalFactor::new(&sn, &self.col_ptr, &self.row_idx).unwrap();
            fac.thresholds = thresholds;
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let single = self.single();
            let mut values = Vec::new();
            let mut scratch = FactorScratch::default();
            pool.install(|| {
                fac.factorize(&sn, &single, &self.signs, REG, &mut values, &mut scratch)
            })
            .unwrap();
            (sn, values)
        }
    }

    /// Largest difference between two factors over the lower trapezoid of each supernode's
    /// columns, relative to the column's largest entry.
    fn worst_relative(sn: &SupernodalSolve, ours: &[f32], theirs: &[f32]) -> f64 {
        let mut worst = 0.0f64;
        for s in 0..sn.n_supernodes() {
            let nc = (sn.begin[s + 1] - sn.begin[s]) as usize;
            let nr = nc + sn.row_ptr[s + 1] - sn.row_ptr[s];
            for j in 0..nc {
                let at = sn.val_ptr[s] + j * nr;
                let (a, b) = (&ours[at + j..at + nr], &theirs[at + j..at + nr]);
                let scale = b.iter().fold(0.0f32, |m, v| m.max(v.abs())) as f64;
                let diff = a
                    .iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs() as f64)
                    .fold(0.0, f64::max);
                worst = worst.max(diff / scale);
            }
        }
        worst
    }

    fn plain_loops() -> Thresholds {
        Thresholds {
            update: usize::MAX,
            diagonal: usize::MAX,
        }
    }

    fn dense_kernels() -> Thresholds {
        Thresholds {
            update: 0,
            diagonal: 1,
        }
    }

    /// Our factor agrees with faer's to single-precision rounding, with every kernel choice,
    /// and its solve solves the double-precision system.
    #[test]
    fn matches_faer_and_solves() {
        let case = Case::new(saddle_point(60));
        let theirs = case.faer();
        for (name, th) in [
            ("default", Thresholds::default()),
            ("plain loops", plain_loops()),
            ("dense kernels", dense_kernels()),
        ] {
            let (sn, ours) = case.ours(1, th);
            let worst = worst_relative(&sn, &ours, &theirs);
            println!("{name}: largest relative difference from faer's factor {worst:.2e}");
            assert!(worst < 1e-4, "{name}: {worst}");
        }
        let (sn, ours) = case.ours(2, Thresholds::default());
        let n = case.n;
        let rhs: Vec<f64> = (0..n)
            .map(|i| ((i * 37) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let mut x = rhs.clone();
        sn.solve_in_place(&ours, &mut x, |_| 1.0, &mut SolveScratch::default());
        let mut ax = vec![0.0; n];
        for j in 0..n {
            for k in case.col_ptr[j]..case.col_ptr[j + 1] {
                let i = case.row_idx[k];
                ax[i] += case.values[k] * x[j];
                if i != j {
                    ax[j] += case.values[k] * x[i];
                }
            }
        }
        let res = ax
            .iter()
            .zip(&rhs)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!("residual {res:.2e}, solution scale {scale:.2e}");
        assert!(res < 1e-3, "residual {res}");
    }

    /// The same bits on one and two threads, with the default kernels and with dense kernels
    /// everywhere (so the top's two-way split runs).
    #[test]
    fn does_not_depend_on_threads() {
        let case = Case::new(saddle_point(60));
        for th in [Thresholds::default(), dense_kernels()] {
            let (sn, one) = case.ours(1, th);
            let (_, two) = case.ours(2, th);
            assert!(sn.schedule.bins.iter().all(|b| !b.is_empty()));
            assert_eq!(one.len(), two.len());
            assert!(one
                .iter()
                .zip(&two)
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    /// A zero velocity pivot and a pressure pivot of the wrong sign become `delta` and
    /// `-delta`, as in faer.
    #[test]
    fn regularises_like_faer() {
        let (n, col_ptr, row_idx, mut values) = saddle_point(60);
        // Cell 37: velocity unknown 3*37 decoupled with a zero diagonal, pressure unknown
        // 3*37+2 decoupled with a positive diagonal.
        let (zero, wrong) = (3 * 37, 3 * 37 + 2);
        for j in 0..n {
            for k in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[k];
                if [zero, wrong].contains(&i) || [zero, wrong].contains(&j) {
                    values[k] = if i == j && i == wrong { 2.0 } else { 0.0 };
                }
            }
        }
        let case = Case::new((n, col_ptr, row_idx, values));
        let theirs = case.faer();
        for th in [plain_loops(), dense_kernels()] {
            let (sn, ours) = case.ours(2, th);
            let worst = worst_relative(&sn, &ours, &theirs);
            assert!(worst < 1e-4, "{worst}");
            for (unknown, expect) in [(zero, REG.delta), (wrong, -REG.delta)] {
                let p = sn
                    .perm_fwd
                    .iter()
                    .position(|&f| f as usize == unknown)
                    .unwrap();
                let s = sn.supernode_of_column(p as u32);
                let c0 = sn.begin[s] as usize;
                let nr = (sn.begin[s + 1] as usize - c0) + sn.row_ptr[s + 1] - sn.row_ptr[s];
                let at = sn.val_ptr[s] + (p - c0) * nr + (p - c0);
                assert_eq!(ours[at], expect);
                assert_eq!(theirs[at], expect);
            }
        }
    }
}
