//! Triangular solves with supernodal `LDL^T` factors in faer's layout (computed by faer or by
//! [`supernodal_factor`](super::supernodal_factor)) in single precision, on two threads.
//!
//! The preconditioner's solve reads the whole factor (62 million entries at 181k cells) once
//! forward and once backward, and does two flops per entry read; per supernode it also
//! gathers and scatters the right-hand side's rows below the diagonal block, and those
//! indexed accesses, not the reading of the factor, bound it (an `f16` copy of the factor,
//! half the bytes, was slower; docs/flow-performance.md). faer's generic solve spends most of
//! its time elsewhere, in the per-supernode calls of its dense kernels (tens of thousands of
//! supernodes of a few columns each), and runs on one thread. This solve reads faer's factor values as they are (same layout, no copy) with
//! plain loops over each supernode's columns, `u32` row indices, and the diagonal scaling
//! fused into the forward pass.
//!
//! **Two threads.** The supernodes are numbered in a postorder of the elimination tree, so
//! every subtree is a contiguous range of supernodes and columns. `Schedule` picks disjoint
//! subtrees ("pieces") that carry almost all the work and deals them into two balanced bins;
//! the remaining supernodes (the "top", ancestors of pieces) are done in order after the
//! pieces in the forward pass and before them in the backward pass. In the forward pass a
//! piece updates rows of its own range and of the top; the top updates of each bin go to a
//! private accumulator, added to the right-hand side in a fixed order once both bins are done.
//! In the backward pass the top is final before the pieces start, and each piece writes only
//! its own range. The arithmetic and its order do not depend on the number of threads: one
//! thread runs the two bins one after the other and gets the same bits.

use std::ops::Range;

use faer::dyn_stack::{MemBuffer, StackReq};
use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};

/// The supernodal structure of a factor in compact form, with the two-thread schedule.
#[derive(Debug, Clone)]
pub struct SupernodalSolve {
    pub(crate) n: usize,
    /// `x[i] = rhs[perm_fwd[i]]`; empty for the identity.
    pub(crate) perm_fwd: Vec<u32>,
    /// First column of each supernode, `n_supernodes + 1` entries.
    pub(crate) begin: Vec<u32>,
    /// Start of each supernode's values, `n_supernodes + 1` entries.
    pub(crate) val_ptr: Vec<usize>,
    /// Start of each supernode's below-diagonal rows in `rows`, `n_supernodes + 1` entries.
    pub(crate) row_ptr: Vec<usize>,
    /// Below-diagonal row indices of every supernode.
    pub(crate) rows: Vec<u32>,
    pub(crate) schedule: Schedule,
}

/// Where one supernode lies: its columns, its rows below the diagonal block, and its
/// column-major block of `ncols + rows.len()` rows in the values.
pub(crate) struct Supernode<'a> {
    /// First column.
    pub(crate) first: usize,
    /// Number of columns.
    pub(crate) ncols: usize,
    /// Rows below the diagonal block, increasing.
    pub(crate) rows: &'a [u32],
    /// The block's range in the values.
    pub(crate) values: Range<usize>,
}

impl Supernode<'_> {
    /// Rows of the block (diagonal block included).
    pub(crate) fn nrows(&self) -> usize {
        self.ncols + self.rows.len()
    }
}

/// `mem`, grown to hold `req` when it does not already: faer's workspaces kept between calls.
pub(crate) fn workspace(
    mem: &mut Option<MemBuffer>,
    req: StackReq,
) -> Result<&mut MemBuffer, String> {
    if mem
        .as_ref()
        .is_none_or(|m| m.len() < req.unaligned_bytes_required())
    {
        *mem = None;
        *mem = Some(MemBuffer::try_new(req).map_err(|e| format!("out of memory: {e:?}"))?);
    }
    Ok(mem.as_mut().expect("set above"))
}

/// Which supernodes each thread takes.
#[derive(Debug, Clone, Default)]
pub(crate) struct Schedule {
    /// Per bin, its pieces as supernode ranges `[first, last]` (inclusive) in increasing order.
    pub(crate) bins: [Vec<(usize, usize)>; 2],
    /// The supernodes outside every piece, in increasing order.
    pub(crate) top: Vec<usize>,
    /// The columns of the top supernodes, in increasing order.
    pub(crate) top_columns: Vec<u32>,
}

/// Scratch of one solve: the permuted right-hand side, the per-bin accumulators of the top
/// rows and the per-bin temporary of a supernode's rows.
#[derive(Debug, Default)]
pub struct SolveScratch {
    x: Vec<f32>,
    acc: [Vec<f32>; 2],
    tmp: [Vec<f32>; 2],
}

impl SupernodalSolve {
    /// The compact structure of `symbolic`, or `None` for a simplicial factorisation or a
    /// dimension beyond `u32`.
    pub fn new(symbolic: &SymbolicCholesky<usize>) -> Option<Self> {
        let SymbolicCholeskyRaw::Supernodal(sn) = symbolic.raw() else {
            return None;
        };
        let n = symbolic.nrows();
        if n >= u32::MAX as usize {
            return None;
        }
        let ns = sn.n_supernodes();
        let mut begin: Vec<u32> = sn.supernode_begin().iter().map(|&b| b as u32).collect();
        begin.push(n as u32);
        let val_ptr: Vec<usize> = sn.col_ptr_for_val()[..=ns].to_vec();
        let mut row_ptr = Vec::with_capacity(ns + 1);
        let mut rows = Vec::new();
        row_ptr.push(0);
        for s in 0..ns {
            rows.extend(sn.supernode(s).pattern().iter().map(|&r| r as u32));
            row_ptr.push(rows.len());
        }
        let perm_fwd = symbolic
            .perm()
            .map(|p| p.arrays().0.iter().map(|&i| i as u32).collect())
            .unwrap_or_default();
        let mut this = Self {
            n,
            perm_fwd,
            begin,
            val_ptr,
            row_ptr,
            rows,
            schedule: Schedule::default(),
        };
        this.schedule = this.plan()?;
        Some(this)
    }

    pub(crate) fn n_supernodes(&self) -> usize {
        self.begin.len() - 1
    }

    /// The layout of supernode `s`.
    pub(crate) fn supernode(&self, s: usize) -> Supernode<'_> {
        let first = self.begin[s] as usize;
        Supernode {
            first,
            ncols: self.begin[s + 1] as usize - first,
            rows: &self.rows[self.row_ptr[s]..self.row_ptr[s + 1]],
            values: self.val_ptr[s]..self.val_ptr[s + 1],
        }
    }

    /// The supernode holding column `c`.
    pub(crate) fn supernode_of_column(&self, c: u32) -> usize {
        self.begin.partition_point(|&b| b <= c) - 1
    }

    /// Balanced pieces for two bins; `None` when the numbering is not a postorder.
    fn plan(&self) -> Option<Schedule> {
        let ns = self.n_supernodes();
        // Parent: the supernode of the first row below the diagonal block.
        let mut parent = vec![usize::MAX; ns];
        for (s, parent) in parent.iter_mut().enumerate() {
            if let Some(&r) = self.rows.get(self.row_ptr[s]..self.row_ptr[s + 1])?.first() {
                let p = self.supernode_of_column(r);
                if p <= s {
                    return None;
                }
                *parent = p;
            }
        }
        // Subtree sizes (in supernodes) and work (values read); in a postorder the subtree of
        // `s` is the range `s + 1 - size[s] ..= s`.
        let mut size = vec![1usize; ns];
        let mut work: Vec<usize> = (0..ns)
            .map(|s| self.val_ptr[s + 1] - self.val_ptr[s])
            .collect();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); ns];
        for s in 0..ns {
            if parent[s] != usize::MAX {
                let p = parent[s];
                size[p] += size[s];
                work[p] += work[s];
                children[p].push(s);
            }
        }
        for s in 0..ns {
            // Check contiguity: the children of s tile the range just below s.
            let mut expect = s;
            for &c in children[s].iter().rev() {
                if c + 1 != expect {
                    return None;
                }
                expect = c + 1 - size[c];
            }
            if expect != s + 1 - size[s] {
                return None;
            }
        }
        let total: usize = (0..ns)
            .filter(|&s| parent[s] == usize::MAX)
            .map(|s| work[s])
            .sum();
        // Split the heaviest piece into its children until two bins balance within 2 % of the
        // total, or the top holds more than 10 % of it.
        let mut pieces: Vec<usize> = (0..ns).filter(|&s| parent[s] == usize::MAX).collect();
        let mut top_work = 0usize;
        let deal = |pieces: &[usize]| -> ([Vec<usize>; 2], [usize; 2]) {
            let mut sorted = pieces.to_vec();
            sorted.sort_by(|&a, &b| work[b].cmp(&work[a]).then(a.cmp(&b)));
            let mut bins: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
            let mut load = [0usize; 2];
            for p in sorted {
                let b = usize::from(load[1] < load[0]);
                bins[b].push(p);
                load[b] += work[p];
            }
            (bins, load)
        };
        for _ in 0..4096 {
            let (_, load) = deal(&pieces);
            let imbalance = load[0].abs_diff(load[1]);
            if imbalance * 50 <= total || top_work * 10 > total {
                break;
            }
            let Some((k, _)) = pieces.iter().enumerate().max_by_key(|(_, &p)| work[p]) else {
                break;
            };
            let p = pieces.swap_remove(k);
            if children[p].is_empty() {
                pieces.push(p);
                break;
            }
            top_work += work[p] - children[p].iter().map(|&c| work[c]).sum::<usize>();
            pieces.extend(children[p].iter().copied());
        }
        let (bins, _) = deal(&pieces);
        let mut in_piece = vec![false; ns];
        let ranges = bins.map(|bin| {
            let mut r: Vec<(usize, usize)> = bin.iter().map(|&p| (p + 1 - size[p], p)).collect();
            r.sort_unstable();
            for &(a, b) in &r {
                in_piece[a..=b].iter_mut().for_each(|f| *f = true);
            }
            r
        });
        let top: Vec<usize> = (0..ns).filter(|&s| !in_piece[s]).collect();
        let top_columns = top
            .iter()
            .flat_map(|&s| self.begin[s]..self.begin[s + 1])
            .collect();
        Some(Schedule {
            bins: ranges,
            top,
            top_columns,
        })
    }

    /// Overwrites `rhs` with `(L D L^T)^-1 rhs` for the factor `values` (faer's supernodal
    /// `LDL^T` values of the symbolic analysis this was built from), in single precision.
    /// `flip(i)` is the sign applied to `rhs[i]` on entry.
    pub fn solve_in_place(
        &self,
        values: &[f32],
        rhs: &mut [f64],
        flip: impl Fn(usize) -> f32 + Sync,
        scratch: &mut SolveScratch,
    ) {
        let n = self.n;
        assert_eq!(rhs.len(), n);
        assert_eq!(values.len(), *self.val_ptr.last().unwrap_or(&0));
        let x = &mut scratch.x;
        x.resize(n, 0.0);
        if self.perm_fwd.is_empty() {
            for (i, (xi, &r)) in x.iter_mut().zip(rhs.iter()).enumerate() {
                *xi = flip(i) * r as f32;
            }
        } else {
            for (xi, &f) in x.iter_mut().zip(&self.perm_fwd) {
                let f = f as usize;
                *xi = flip(f) * rhs[f] as f32;
            }
        }
        let sched = &self.schedule;
        // The accumulators are zero between solves: only the top rows are ever written, and
        // they are zeroed again once added (zeroing all of them cost a 2 MB `memset` each).
        for a in scratch.acc.iter_mut() {
            if a.len() != n {
                a.clear();
                a.resize(n, 0.0);
            }
        }
        // Forward and diagonal: the two bins, then the top.
        {
            let shared = SharedSlice::new(x);
            let [acc0, acc1] = &mut scratch.acc;
            let [tmp0, tmp1] = &mut scratch.tmp;
            let run = |bin: usize, acc: &mut Vec<f32>, tmp: &mut Vec<f32>| {
                for &(a, b) in &sched.bins[bin] {
                    let end = self.begin[b + 1];
                    for s in a..=b {
                        // SAFETY: the pieces of the two bins cover disjoint column ranges, and
                        // a piece writes `x` only inside its own range (rows from `end` on go
                        // to `acc`), so no element is written by both threads.
                        unsafe { self.forward(s, values, &shared, Some((end, acc)), tmp) };
                    }
                }
            };
            rayon::join(|| run(0, acc0, tmp0), || run(1, acc1, tmp1));
        }
        let [acc0, acc1] = &mut scratch.acc;
        for &c in &sched.top_columns {
            let c = c as usize;
            x[c] += acc0[c] + acc1[c];
            acc0[c] = 0.0;
            acc1[c] = 0.0;
        }
        debug_assert!(acc0.iter().chain(acc1.iter()).all(|&v| v == 0.0));
        {
            let shared = SharedSlice::new(x);
            for &s in &sched.top {
                // SAFETY: one thread.
                unsafe { self.forward(s, values, &shared, None, &mut scratch.tmp[0]) };
            }
        }
        // Backward: the top, then the two bins.
        {
            let shared = SharedSlice::new(x);
            for &s in sched.top.iter().rev() {
                // SAFETY: one thread.
                unsafe { self.backward(s, values, &shared, &mut scratch.tmp[0]) };
            }
            let [tmp0, tmp1] = &mut scratch.tmp;
            let run = |bin: usize, tmp: &mut Vec<f32>| {
                for &(a, b) in sched.bins[bin].iter().rev() {
                    for s in (a..=b).rev() {
                        // SAFETY: a piece writes only its own column range and reads rows of
                        // its range and of the top, which no thread writes in this phase.
                        unsafe { self.backward(s, values, &shared, tmp) };
                    }
                }
            };
            rayon::join(|| run(0, tmp0), || run(1, tmp1));
        }
        if self.perm_fwd.is_empty() {
            for (r, &xi) in rhs.iter_mut().zip(x.iter()) {
                *r = xi as f64;
            }
        } else {
            for (&f, &xi) in self.perm_fwd.iter().zip(x.iter()) {
                rhs[f as usize] = xi as f64;
            }
        }
    }

    /// Forward elimination and diagonal scaling of supernode `s`. Updates of rows at or
    /// beyond `outside.0` go to `outside.1` instead of `x`.
    ///
    /// # Safety
    /// No other thread may access the columns of `s` or the rows this writes.
    unsafe fn forward(
        &self,
        s: usize,
        values: &[f32],
        x: &SharedSlice,
        outside: Option<(u32, &mut Vec<f32>)>,
        tmp: &mut Vec<f32>,
    ) {
        let sn = self.supernode(s);
        let (c0, nc, rows, nr) = (sn.first, sn.ncols, sn.rows, sn.nrows());
        let m = rows.len();
        let block = &values[sn.values];
        self.prefetch_block(s + 1, values);
        // SAFETY: the caller owns the columns of s.
        let xs = unsafe { x.range(c0, nc) };
        for j in 0..nc {
            let xj = xs[j];
            let col = &block[j * nr + j + 1..j * nr + nc];
            for (xi, &l) in xs[j + 1..].iter_mut().zip(col) {
                *xi -= l * xj;
            }
        }
        if m > 0 {
            tmp.clear();
            tmp.resize(m, 0.0);
            for j in 0..nc {
                let xj = xs[j];
                let col = &block[j * nr + nc..(j + 1) * nr];
                for (t, &l) in tmp.iter_mut().zip(col) {
                    *t += l * xj;
                }
            }
            match outside {
                Some((end, acc)) => {
                    for (&r, &t) in rows.iter().zip(tmp.iter()) {
                        if r < end {
                            // SAFETY: rows below `end` belong to the caller's piece.
                            unsafe { *x.at(r as usize) -= t };
                        } else {
                            acc[r as usize] -= t;
                        }
                    }
                }
                None => {
                    for (&r, &t) in rows.iter().zip(tmp.iter()) {
                        // SAFETY: the caller is the only thread.
                        unsafe { *x.at(r as usize) -= t };
                    }
                }
            }
        }
        for j in 0..nc {
            xs[j] /= block[j * nr + j];
        }
    }

    /// Asks the CPU to fetch the values of supernode `s` (if there is one) into the cache, so
    /// that the next supernode's block arrives while this one is worked on: the blocks are
    /// short (a few kilobytes) and the gathers and scatters between them break the hardware's
    /// stream detection, so without it every block starts with a cache miss.
    #[inline(always)]
    fn prefetch_block(&self, s: usize, values: &[f32]) {
        if s >= self.n_supernodes() {
            return;
        }
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let block = &values[self.val_ptr[s]..self.val_ptr[s + 1]];
            // 16 f32 per 64-byte line.
            for line in block.chunks(16) {
                // SAFETY: prefetching is a hint on a valid address; it reads nothing.
                unsafe { _mm_prefetch::<_MM_HINT_T0>(line.as_ptr().cast()) };
            }
        }
    }

    /// Backward substitution of supernode `s`.
    ///
    /// # Safety
    /// No other thread may write the columns of `s` or the rows it reads.
    unsafe fn backward(&self, s: usize, values: &[f32], x: &SharedSlice, tmp: &mut Vec<f32>) {
        let sn = self.supernode(s);
        let (c0, nc, rows, nr) = (sn.first, sn.ncols, sn.rows, sn.nrows());
        let m = rows.len();
        let block = &values[sn.values];
        // The backward pass takes the supernodes in decreasing order.
        self.prefetch_block(s.wrapping_sub(1), values);
        tmp.clear();
        // SAFETY: the rows below are ancestors' columns, final and not written now.
        tmp.extend(rows.iter().map(|&r| unsafe { *x.at(r as usize) }));
        // SAFETY: the caller owns the columns of s.
        let xs = unsafe { x.range(c0, nc) };
        if m > 0 {
            for j in 0..nc {
                xs[j] -= dot(&block[j * nr + nc..(j + 1) * nr], tmp);
            }
        }
        for j in (0..nc).rev() {
            let col = &block[j * nr + j + 1..j * nr + nc];
            xs[j] -= dot(col, &xs[j + 1..]);
        }
    }
}

/// `sum a_i b_i` with eight partial sums, so the loop vectorises; a fixed order.
#[inline]
fn dot(a: &[f32], b: &[f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    let (ac, ar) = a.split_at(a.len() - a.len() % 8);
    let (bc, br) = b[..a.len()].split_at(ac.len());
    for (x, y) in ac.chunks_exact(8).zip(bc.chunks_exact(8)) {
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut tail = 0.0f32;
    for (x, y) in ar.iter().zip(br) {
        tail += x * y;
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// A slice two threads write at disjoint places.
pub(crate) struct SharedSlice {
    ptr: *mut f32,
    len: usize,
}

// SAFETY: access goes through the unsafe methods, whose callers keep the places disjoint.
unsafe impl Sync for SharedSlice {}

impl SharedSlice {
    pub(crate) fn new(x: &mut [f32]) -> Self {
        Self {
            ptr: x.as_mut_ptr(),
            len: x.len(),
        }
    }

    /// # Safety
    /// No other thread may access element `i` meanwhile.
    #[allow(clippy::mut_from_ref)]
    pub(crate) unsafe fn at(&self, i: usize) -> &mut f32 {
        assert!(i < self.len);
        // SAFETY: in bounds; exclusive by the caller's guarantee.
        unsafe { &mut *self.ptr.add(i) }
    }

    /// # Safety
    /// No other thread may access elements `start..start + len` meanwhile.
    #[allow(clippy::mut_from_ref)]
    pub(crate) unsafe fn range(&self, start: usize, len: usize) -> &mut [f32] {
        assert!(start + len <= self.len);
        // SAFETY: in bounds; exclusive by the caller's guarantee.
        unsafe { std::slice::from_raw_parts_mut(self.ptr.add(start), len) }
    }

    /// # Safety
    /// No other thread may write elements `start..start + len` meanwhile.
    pub(crate) unsafe fn range_ref(&self, start: usize, len: usize) -> &[f32] {
        assert!(start + len <= self.len);
        // SAFETY: in bounds; not written meanwhile by the caller's guarantee.
        unsafe { std::slice::from_raw_parts(self.ptr.add(start), len) }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
    use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LdltRef, SymmetricOrdering};
    use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
    use faer::{Conj, MatMut, Par, Side};

    use super::*;

    /// The lower triangle of a quasi-definite saddle-point matrix on an `m x m` grid of cells
    /// with three unknowns each, like the flow's: a viscous Laplacian on the two velocity
    /// components, a gradient coupling to the pressure and a negative pressure Laplacian, with
    /// some cells' coefficients varied so the factor is not symmetric in the grid.
    pub(crate) fn saddle_point(m: usize) -> (usize, Vec<usize>, Vec<usize>, Vec<f64>) {
        let cells = m * m;
        let n = 3 * cells;
        let mut cols: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
        let mut add = |i: usize, j: usize, v: f64| {
            let (i, j) = if i >= j { (i, j) } else { (j, i) };
            match cols[j].iter_mut().find(|(r, _)| *r == i) {
                Some(e) => e.1 += v,
                None => cols[j].push((i, v)),
            }
        };
        let cell = |x: usize, y: usize| x + m * y;
        for y in 0..m {
            for x in 0..m {
                let c = cell(x, y);
                let mu = 1.0 + 0.5 * ((c * 7919) % 13) as f64;
                for (dx, dy) in [(1usize, 0usize), (0, 1)] {
                    let (xn, yn) = (x + dx, y + dy);
                    if xn >= m || yn >= m {
                        continue;
                    }
                    let nb = cell(xn, yn);
                    for comp in 0..2 {
                        let (a, b) = (3 * c + comp, 3 * nb + comp);
                        add(a, a, mu);
                        add(b, b, mu);
                        add(a, b, -mu);
                    }
                    // Pressure gradient and divergence across the face.
                    let comp = if dx == 1 { 0 } else { 1 };
                    add(3 * c + 2, 3 * c + comp, 0.5);
                    add(3 * nb + 2, 3 * nb + comp, -0.5);
                    add(3 * c + 2, 3 * nb + comp, 0.5);
                    add(3 * nb + 2, 3 * c + comp, -0.5);
                    // Pressure stabilisation (negative definite block).
                    let (a, b) = (3 * c + 2, 3 * nb + 2);
                    add(a, a, -0.1);
                    add(b, b, -0.1);
                    add(a, b, 0.1);
                }
                // Walls: every cell gets some viscous diagonal, pressure a little.
                add(3 * c, 3 * c, 0.3 * mu);
                add(3 * c + 1, 3 * c + 1, 0.3 * mu);
                add(3 * c + 2, 3 * c + 2, -1e-3);
            }
        }
        let mut col_ptr = vec![0];
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        for col in cols.iter_mut() {
            col.sort_by_key(|e| e.0);
            for &(r, v) in col.iter() {
                row_idx.push(r);
                values.push(v);
            }
            col_ptr.push(row_idx.len());
        }
        (n, col_ptr, row_idx, values)
    }

    /// faer's symbolic analysis (AMD ordering) of the lower triangle `sym`.
    pub(crate) fn analyse(sym: SymbolicSparseColMatRef<'_, usize>) -> SymbolicCholesky<usize> {
        factorize_symbolic_cholesky(sym, Side::Lower, SymmetricOrdering::Amd, Default::default())
            .unwrap()
    }

    /// The flow's expected pivot signs: `-1` on every third (continuity) row, else `+1`.
    pub(crate) fn flow_signs(n: usize) -> Vec<i8> {
        (0..n).map(|i| if i % 3 == 2 { -1 } else { 1 }).collect()
    }

    /// faer's single-precision `LDL^T` factor of the matrix with the lower triangle `sym`,
    /// `values`, pivots regularised towards `signs` with `delta` and `epsilon`.
    pub(crate) fn faer_single(
        chol: &SymbolicCholesky<usize>,
        sym: SymbolicSparseColMatRef<'_, usize>,
        values: &[f64],
        signs: &[i8],
        delta: f32,
        epsilon: f32,
    ) -> Vec<f32> {
        let single: Vec<f32> = values.iter().map(|&v| v as f32).collect();
        let mut l = vec![0.0f32; chol.len_val()];
        let mut mem = MemBuffer::new(
            chol.factorize_numeric_ldlt_scratch::<f32>(Par::Seq, Default::default()),
        );
        chol.factorize_numeric_ldlt(
            &mut l,
            SparseColMatRef::new(sym, &single),
            Side::Lower,
            LdltRegularization {
                dynamic_regularization_signs: Some(signs),
                dynamic_regularization_delta: delta,
                dynamic_regularization_epsilon: epsilon,
            },
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .unwrap();
        l
    }

    /// Our solve against faer's with the same single-precision factors, and bit-identical
    /// on one and two threads.
    #[test]
    fn matches_faer_and_does_not_depend_on_threads() {
        let (n, col_ptr, row_idx, values) = saddle_point(60);
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let chol = analyse(sym);
        let signs = flow_signs(n);
        let l = faer_single(&chol, sym, &values, &signs, 1e-10, 1e-14);
        let ours = SupernodalSolve::new(&chol).expect("supernodal with a postorder");
        assert!(ours.schedule.bins.iter().all(|b| !b.is_empty()));
        // A right-hand side in the flow's sign convention: `flip` negates every third entry.
        let rhs: Vec<f64> = (0..n)
            .map(|i| ((i * 37) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let mut reference: Vec<f32> = rhs
            .iter()
            .enumerate()
            .map(|(i, &v)| if i % 3 == 2 { -v } else { v } as f32)
            .collect();
        let mut mem = MemBuffer::new(chol.solve_in_place_scratch::<f32>(1, Par::Seq));
        LdltRef::new(&chol, &l).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut reference, n, 1),
            Par::Seq,
            MemStack::new(&mut mem),
        );
        let solve_on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut x = rhs.clone();
            let mut scratch = SolveScratch::default();
            pool.install(|| {
                ours.solve_in_place(
                    &l,
                    &mut x,
                    |i| if i % 3 == 2 { -1.0 } else { 1.0 },
                    &mut scratch,
                )
            });
            x
        };
        let one = solve_on(1);
        let two = solve_on(2);
        assert!(one
            .iter()
            .zip(&two)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        let scale = reference.iter().fold(0.0f32, |m, v| m.max(v.abs())) as f64;
        let worst = one
            .iter()
            .zip(&reference)
            .map(|(a, &b)| (a - b as f64).abs())
            .fold(0.0, f64::max);
        println!(
            "largest difference from faer's solve: {:.2e} of {scale:.2e}",
            worst
        );
        assert!(worst <= 1e-4 * scale, "{worst} vs {scale}");
        // The solution solves the double-precision (sign-flipped, symmetric) system to
        // single-precision accuracy.
        let mut ax = vec![0.0; n];
        for j in 0..n {
            for k in col_ptr[j]..col_ptr[j + 1] {
                let i = row_idx[k];
                ax[i] += values[k] * one[j];
                if i != j {
                    ax[j] += values[k] * one[i];
                }
            }
        }
        let flipped: Vec<f64> = rhs
            .iter()
            .enumerate()
            .map(|(i, &v)| if i % 3 == 2 { -v } else { v })
            .collect();
        let res = ax
            .iter()
            .zip(&flipped)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("residual {res:.2e}");
        assert!(res < 1e-3, "residual {res}");
    }
}
