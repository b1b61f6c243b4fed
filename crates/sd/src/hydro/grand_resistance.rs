//! The grand resistance matrix of Stokesian dynamics,
//!
//! ```text
//! R = M_inf^-1 + sum_pairs (R_2B,exact - R_2B,inf)          (Durlofsky, Brady & Bossis 1987)
//! ```
//!
//! in units of the radius and the viscosity, mapping `(U_inf - U, Omega_inf - Omega, E_inf)` to
//! the hydrodynamic `(F, T, S)`, and the dense Cholesky factorisation of its force-velocity block
//! that the mobility problem needs. With `R = [[R_FU, R_FE], [R_SU, R_SE]]`, `X = U - U_inf`
//! (translation and rotation) and external forces/torques `F_ext` balancing the hydrodynamic
//! ones (no inertia):
//!
//! ```text
//! R_FU X = F_ext + R_FE E_inf,          S = -R_SU X + R_SE E_inf.
//! ```
//!
//! The far field `M_inf^-1` depends on all positions and changes slowly; the lubrication part is
//! pairwise and cheap. So the two are refreshed separately: [`GrandResistance::refresh_far_field`]
//! recomputes the far-field resistance and [`GrandResistance::refresh_lubrication`] rebuilds the
//! pair corrections at new positions on top of it and refactorises `R_FU` (a `6N x 6N` dense
//! Cholesky, faer). All buffers are allocated once, in [`GrandResistance::new`]; the updates and
//! solves allocate nothing (beyond the growth of the pair lists).
//!
//! Between two factorisations [`GrandResistance::follow`] moves the engine without a new one:
//! the far field of the last refresh is turned with the agglomerate's best-fit rotation, the
//! lubrication rebuilt exactly in that frame, and [`GrandResistance::solve`] solves by
//! conjugate gradients preconditioned with the stored factor ([`follow`]: the derivation).
//!
//! The far field is never inverted whole. With `M_inf = [[A, B], [B^T, C]]` (`A`: rigid-body
//! unknowns, `6N`; `C`: strains, `5N`), `C = L_C L_C^T` and `Z = L_C^-1 B^T`,
//!
//! ```text
//! R_FU = (A - Z^T Z)^-1,   R_SU = -L_C^-T Z R_FU,   R_SE = C^-1 + L_C^-T Z R_FU Z^T L_C^-1,
//! ```
//!
//! (block inversion through the Schur complement `A - B C^-1 B^T`, itself SPD). Only `R_FU` is
//! formed (a `6N` Cholesky and inversion); `R_SU` and `R_SE` are applied as products with `Z`,
//! `L_C` and `R_FU`. This costs about `500 N^3` flops against `1330 N^3` for inverting the
//! `11N x 11N` matrix, and `91 N^2` doubles of storage.
//!
//! Storage: column-major, unknowns ordered as in [`crate::hydro::far_field`] (rigid-body
//! unknowns of all spheres, then strain unknowns); only lower triangles of the symmetric matrices
//! are kept valid.

use super::far_field;
use super::lubrication::{LubricationTable, TABLE_MAX_GAP};
use super::two_sphere::{PairMatrix, PAIR_DIM};

pub mod follow;
use crate::error::SdError;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::triangular::BlockStructure;
use faer::reborrow::*;
use faer::{Accum, MatMut, MatRef, Par};
pub use follow::{SolveInfo, MAX_ITERATIONS};

/// How the assembly and the dense factorisations run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallelism {
    /// One thread.
    #[default]
    Sequential,
    /// The current rayon thread pool (run inside `ThreadPool::install` to choose its size):
    /// assembly parallel over spheres, faer's blocked Cholesky and inversion over its threads.
    Rayon,
}

impl Parallelism {
    fn faer(self) -> Par {
        match self {
            Parallelism::Sequential => Par::Seq,
            Parallelism::Rayon => Par::rayon(0),
        }
    }
}

/// Settings of the hydrodynamic model (dimensionless, in units of the sphere radius `a`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroParams {
    /// Lubrication cutoff: centre distance over radius `s'` below which a pair gets the
    /// correction `R_2B,exact - R_2B,inf` (default 4; between 2 and 6).
    pub lubrication_cutoff: f64,
    /// Smallest surface gap over radius used in the lubrication functions (default 1e-6): pairs
    /// closer than that, down to contact, are treated as at this gap. The DEM sets it to its
    /// minimum approach distance `l_0 / a`.
    pub min_gap: f64,
    /// Overlap tolerated before it is an error, over radius (default 0): pairs with a gap in
    /// `[-overlap_tolerance, 0)` are treated as at `min_gap`.
    pub overlap_tolerance: f64,
    /// Threads for assembly and factorisation (default sequential).
    pub parallelism: Parallelism,
}

impl Default for HydroParams {
    fn default() -> Self {
        Self {
            lubrication_cutoff: 4.0,
            min_gap: 1e-6,
            overlap_tolerance: 0.0,
            parallelism: Parallelism::Sequential,
        }
    }
}

impl HydroParams {
    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), SdError> {
        check_lubrication_cutoff(self.lubrication_cutoff)?;
        if !(self.min_gap > 0.0 && self.min_gap < 1.0) {
            return Err(SdError::invalid(
                "min_gap",
                format!("must be in (0, 1) (gap over radius), got {}", self.min_gap),
            ));
        }
        if !(self.overlap_tolerance >= 0.0 && self.overlap_tolerance < 1.0) {
            return Err(SdError::invalid(
                "overlap_tolerance",
                format!("must be in [0, 1), got {}", self.overlap_tolerance),
            ));
        }
        Ok(())
    }
}

/// What an update found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct UpdateInfo {
    /// Whether the far field was recomputed.
    pub far_field_refreshed: bool,
    /// Pairs inside the lubrication cutoff.
    pub lubricated_pairs: usize,
    /// Smallest surface gap over radius among all pairs (infinite for one sphere).
    pub min_gap: f64,
    /// The pair with that gap.
    pub closest_pair: Option<(usize, usize)>,
}

/// One lubricated pair: the spheres and their correction matrix (pair ordering of
/// [`crate::hydro::two_sphere`]).
#[derive(Clone)]
struct LubricatedPair {
    i: usize,
    j: usize,
    m: PairMatrix,
}

/// Global rigid-body index of pair-local rigid index `l` (0..12) of pair `(i, j)`.
#[inline]
fn pair_rigid(i: usize, j: usize, l: usize) -> usize {
    if l < 6 {
        6 * i + l
    } else {
        6 * j + l - 6
    }
}

/// Strain index (0..5N) of pair-local strain index `l` (12..22) of pair `(i, j)`.
#[inline]
fn pair_strain(i: usize, j: usize, l: usize) -> usize {
    if l < 17 {
        5 * i + l - 12
    } else {
        5 * j + l - 17
    }
}

/// The grand resistance matrix of `N` equal spheres and the factorisation of its `R_FU` block.
pub struct GrandResistance {
    n: usize,
    params: HydroParams,
    table: &'static LubricationTable,
    /// `(11N)^2`. After a far-field refresh: the leading `6N x 6N` block holds the far-field
    /// `R_FU` (lower), the trailing `5N x 5N` block `L_C` (lower) and the `5N x 6N` block below
    /// the leading one `Z = L_C^-1 B^T`.
    work: Vec<f64>,
    /// `(6N)^2` scratch for the inverse of a Cholesky factor.
    scratch: Vec<f64>,
    /// `6N x 5`: far-field `R_FE` acting on a strain shared by all spheres.
    w_inf: Vec<f64>,
    /// `5N x 5`: far-field `R_SE` acting on a strain shared by all spheres.
    v_inf: Vec<f64>,
    /// `(6N)^2`, lower triangle: the Cholesky factor of `R_FU`.
    r_fu: Vec<f64>,
    /// Work vectors for the stresslets (`6N`, `5N`).
    y: Vec<f64>,
    z: Vec<f64>,
    pairs: Vec<LubricatedPair>,
    stack: MemBuffer,
    has_far_field: bool,
    has_lubrication: bool,
    /// The rotating-frame iterative mode between factorisations ([`GrandResistance::follow`]).
    follow: follow::Follow,
}

impl GrandResistance {
    /// Allocates every buffer for `n` spheres: about `(11N)^2 + 2 (6N)^2` doubles (230 MB at
    /// N = 384).
    pub fn new(n: usize, params: HydroParams) -> Result<Self, SdError> {
        params.validate()?;
        if n == 0 {
            return Err(SdError::invalid("n", "needs at least one sphere"));
        }
        let dim = 11 * n;
        let par = params.parallelism.faer();
        let req = StackReq::any_of(&[
            cholesky_in_place_scratch::<f64>(dim, par, Default::default()),
            cholesky_in_place_scratch::<f64>(6 * n, par, Default::default()),
        ]);
        Ok(Self {
            n,
            params,
            table: LubricationTable::shared(),
            work: vec![0.0; dim * dim],
            scratch: vec![0.0; 36 * n * n],
            w_inf: vec![0.0; 6 * n * 5],
            v_inf: vec![0.0; 5 * n * 5],
            r_fu: vec![0.0; 36 * n * n],
            y: vec![0.0; 6 * n],
            z: vec![0.0; 5 * n],
            pairs: Vec::new(),
            stack: MemBuffer::new(req),
            has_far_field: false,
            has_lubrication: false,
            follow: follow::Follow::new(n),
        })
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: there is at least one sphere.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The settings.
    pub fn params(&self) -> &HydroParams {
        &self.params
    }

    /// Checks positions (units of the radius): right count, finite, no overlap beyond the
    /// tolerance. Returns the smallest gap and its pair.
    fn check_positions(&self, x: &[[f64; 3]]) -> Result<(f64, Option<(usize, usize)>), SdError> {
        if x.len() != self.n {
            return Err(SdError::LengthMismatch {
                name: "positions",
                got: x.len(),
                expected: self.n,
            });
        }
        crate::error::check_finite_vectors("positions", x)?;
        let mut min_gap = f64::INFINITY;
        let mut closest = None;
        for i in 0..self.n {
            for j in (i + 1)..self.n {
                let r = dist(&x[i], &x[j]);
                let gap = r - 2.0;
                if gap < min_gap {
                    min_gap = gap;
                    closest = Some((i, j));
                }
                if gap < -self.params.overlap_tolerance {
                    return Err(SdError::Overlap {
                        i,
                        j,
                        gap_over_a: gap,
                        radius: None,
                    });
                }
            }
        }
        Ok((min_gap, closest))
    }

    /// Recomputes the far-field resistance `M_inf^-1` at positions `x` (units of the radius)
    /// through the Schur complement (module documentation). The lubrication part must be
    /// refreshed afterwards (see [`GrandResistance::update`]).
    pub fn refresh_far_field(&mut self, x: &[[f64; 3]]) -> Result<(), SdError> {
        self.check_positions(x)?;
        let n = self.n;
        let (dim, n6, n5) = (11 * n, 6 * n, 5 * n);
        let par = self.params.parallelism.faer();
        far_field::assemble(
            x,
            &mut self.work,
            self.params.parallelism == Parallelism::Rayon,
        );
        // A failing pivot of C is strain unknown n6 + index; one of the Schur complement is
        // rigid-body unknown index (the Schur complement is positive definite if and only if
        // M_inf is, given C).
        let not_spd = |offset: usize| {
            move |e: faer::linalg::cholesky::llt::factor::LltError| match e {
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
                    SdError::NotPositiveDefinite {
                        matrix: "far-field grand mobility M_inf",
                        index: index + offset,
                        dim,
                    }
                }
            }
        };
        {
            let m = MatMut::from_column_major_slice_mut(&mut self.work, dim, dim);
            let (mut a, _, mut bt, mut c) = m.split_at_mut(n6, n6);
            // C = L_C L_C^T.
            cholesky_in_place(
                c.rb_mut(),
                Default::default(),
                par,
                MemStack::new(&mut self.stack),
                Default::default(),
            )
            .map_err(not_spd(n6))?;
            // Z = L_C^-1 B^T, in place of B^T.
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                c.rb(),
                bt.rb_mut(),
                par,
            );
            // S = A - Z^T Z, the Schur complement (lower triangle), then S = L_S L_S^T.
            faer::linalg::matmul::triangular::matmul(
                a.rb_mut(),
                BlockStructure::TriangularLower,
                Accum::Add,
                bt.rb().transpose(),
                BlockStructure::Rectangular,
                bt.rb(),
                BlockStructure::Rectangular,
                -1.0,
                par,
            );
            cholesky_in_place(
                a.rb_mut(),
                Default::default(),
                par,
                MemStack::new(&mut self.stack),
                Default::default(),
            )
            .map_err(not_spd(0))?;
            // R_FU = S^-1 = L_S^-T L_S^-1, back into the leading block.
            let mut l_inv = MatMut::from_column_major_slice_mut(&mut self.scratch, n6, n6);
            faer::linalg::triangular_inverse::invert_lower_triangular(l_inv.rb_mut(), a.rb(), par);
            faer::linalg::matmul::triangular::matmul(
                a.rb_mut(),
                BlockStructure::TriangularLower,
                Accum::Replace,
                l_inv.rb().transpose(),
                BlockStructure::TriangularUpper,
                l_inv.rb(),
                BlockStructure::TriangularLower,
                1.0,
                par,
            );
        }
        // W = R_FE Q and V = R_SE Q for Q = (I_5, ..., I_5)^T (a strain shared by all spheres):
        // with P = L_C^-1 Q, W = -R_FU Z^T P and V = L_C^-T (P - Z W).
        let m = MatRef::from_column_major_slice(&self.work, dim, dim);
        let (r_fu_inf, _, z, l_c) = m.split_at(n6, n6);
        let mut p = MatMut::from_column_major_slice_mut(&mut self.v_inf, n5, 5);
        for a in 0..5 {
            for k in 0..n5 {
                p[(k, a)] = f64::from(k % 5 == a);
            }
        }
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(l_c, p.rb_mut(), par);
        let mut zt_p = MatMut::from_column_major_slice_mut(&mut self.scratch[..n6 * 5], n6, 5);
        faer::linalg::matmul::matmul(
            zt_p.rb_mut(),
            Accum::Replace,
            z.transpose(),
            p.rb(),
            1.0,
            par,
        );
        let mut w = MatMut::from_column_major_slice_mut(&mut self.w_inf, n6, 5);
        symmetric_lower_matmul(r_fu_inf, zt_p.rb(), w.rb_mut(), -1.0);
        faer::linalg::matmul::matmul(p.rb_mut(), Accum::Add, z, w.rb(), -1.0, par);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            l_c.transpose(),
            p.rb_mut(),
            par,
        );
        self.has_far_field = true;
        self.has_lubrication = false;
        self.follow.set_reference(x);
        Ok(())
    }

    /// Rebuilds the lubrication corrections at positions `x` (units of the radius) on top of the
    /// stored far field, and factorises `R_FU`.
    pub fn refresh_lubrication(&mut self, x: &[[f64; 3]]) -> Result<UpdateInfo, SdError> {
        if !self.has_far_field {
            return Err(SdError::invalid(
                "far field",
                "refresh_far_field must run before refresh_lubrication",
            ));
        }
        let (min_gap, closest) = self.check_positions(x)?;
        let n = self.n;
        let dim = 11 * n;
        let n6 = 6 * n;
        let count = self.build_pairs(x);
        // R_FU = far-field block + pair blocks (lower triangles suffice).
        for col in 0..n6 {
            let src = &self.work[col * dim + col..col * dim + n6];
            self.r_fu[col * n6 + col..(col + 1) * n6].copy_from_slice(src);
        }
        for p in &self.pairs {
            for lc in 0..12 {
                let gc = pair_rigid(p.i, p.j, lc);
                for lr in 0..12 {
                    let gr = pair_rigid(p.i, p.j, lr);
                    if gr >= gc {
                        self.r_fu[gc * n6 + gr] += p.m[lr][lc];
                    }
                }
            }
        }
        let par = self.params.parallelism.faer();
        let stack = MemStack::new(&mut self.stack);
        let a = MatMut::from_column_major_slice_mut(&mut self.r_fu, n6, n6);
        cholesky_in_place(a, Default::default(), par, stack, Default::default()).map_err(|e| {
            match e {
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => {
                    SdError::NotPositiveDefinite {
                        matrix: "grand resistance block R_FU",
                        index,
                        dim: n6,
                    }
                }
            }
        })?;
        self.has_lubrication = true;
        self.follow.set_factor_pairs(&self.pairs);
        Ok(UpdateInfo {
            far_field_refreshed: false,
            lubricated_pairs: count,
            min_gap,
            closest_pair: closest,
        })
    }

    /// The lubricated pairs at positions `x` (units of the radius) into `self.pairs`, reusing
    /// the slots; returns their count.
    fn build_pairs(&mut self, x: &[[f64; 3]]) -> usize {
        let n = self.n;
        let cutoff2 = self.params.lubrication_cutoff * self.params.lubrication_cutoff;
        let table = self.table;
        let floor = self.params.min_gap;
        // Reuse the pair slots: overwrite in place, grow only when the count rises.
        let mut count = 0;
        for i in 0..n {
            for j in (i + 1)..n {
                let r = [x[j][0] - x[i][0], x[j][1] - x[i][1], x[j][2] - x[i][2]];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                if r2 >= cutoff2 {
                    continue;
                }
                let s = r2.sqrt();
                let d = [r[0] / s, r[1] / s, r[2] / s];
                let xi = (s - 2.0).max(floor);
                let m = table.correction_matrix(xi, d);
                if count < self.pairs.len() {
                    let slot = &mut self.pairs[count];
                    slot.i = i;
                    slot.j = j;
                    slot.m = m;
                } else {
                    self.pairs.push(LubricatedPair { i, j, m });
                }
                count += 1;
            }
        }
        self.pairs.truncate(count);
        count
    }

    /// Moves the spheres to `x` (units of the radius): recomputes the far field if
    /// `refresh_far_field` (or if it was never computed), then the lubrication.
    pub fn update(
        &mut self,
        x: &[[f64; 3]],
        refresh_far_field: bool,
    ) -> Result<UpdateInfo, SdError> {
        let refresh = refresh_far_field || !self.has_far_field;
        if refresh {
            self.refresh_far_field(x)?;
        }
        let mut info = self.refresh_lubrication(x)?;
        info.far_field_refreshed = refresh;
        Ok(info)
    }

    /// Solves the mobility problem in units of the radius and viscosity.
    ///
    /// `ft` holds the external force and torque on every sphere (`6N`: sphere `alpha` at
    /// `6 alpha`, force then torque), `e` the strain rate `E_inf` on the strain basis. Writes
    /// `X = (U - U_inf, Omega - Omega_inf)` into `x_out` (`6N`) and, when given, the hydrodynamic
    /// stresslets into `s_out` (`5N`, basis components).
    ///
    /// After [`GrandResistance::update`] the solve is direct (the Cholesky factor of `R_FU`);
    /// after [`GrandResistance::follow`] it is the preconditioned conjugate-gradient solve of
    /// the rotating frame, whose outcome [`GrandResistance::last_solve`] reports.
    pub fn solve(
        &mut self,
        ft: &[f64],
        e: &[f64; 5],
        x_out: &mut [f64],
        s_out: Option<&mut [f64]>,
    ) -> Result<(), SdError> {
        if !self.has_lubrication {
            return Err(SdError::invalid(
                "grand resistance",
                "update must run before solve",
            ));
        }
        let n6 = 6 * self.n;
        assert_eq!(ft.len(), n6, "force/torque vector length");
        assert_eq!(x_out.len(), n6, "velocity vector length");
        if let Some(s) = &s_out {
            assert_eq!(s.len(), 5 * self.n, "stresslet vector length");
        }
        if self.follow.active {
            self.solve_following(ft, e, x_out, s_out);
            return Ok(());
        }
        // Right-hand side F_ext + R_FE E.
        x_out.copy_from_slice(ft);
        self.add_strain_forcing(e, x_out);
        let par = self.params.parallelism.faer();
        let l = MatRef::from_column_major_slice(&self.r_fu, n6, n6);
        let rhs = MatMut::from_column_major_slice_mut(x_out, n6, 1);
        faer::linalg::cholesky::llt::solve::solve_in_place(
            l,
            rhs,
            par,
            MemStack::new(&mut self.stack),
        );
        self.follow.direct_solve(x_out);
        if let Some(s) = s_out {
            self.stresslets_into(x_out, e, s);
        }
        Ok(())
    }

    /// `rhs += R_FE E` for the strain `e` shared by all spheres (far field and pairs).
    fn add_strain_forcing(&self, e: &[f64; 5], rhs: &mut [f64]) {
        let n6 = 6 * self.n;
        for (a, &ea) in e.iter().enumerate() {
            if ea != 0.0 {
                for (xo, w) in rhs.iter_mut().zip(&self.w_inf[a * n6..(a + 1) * n6]) {
                    *xo += w * ea;
                }
            }
        }
        for p in &self.pairs {
            for lr in 0..12 {
                let mut acc = 0.0;
                for lc in 12..PAIR_DIM {
                    acc += p.m[lr][lc] * e[(lc - 12) % 5];
                }
                rhs[pair_rigid(p.i, p.j, lr)] += acc;
            }
        }
    }

    /// The stresslets `S = -R_SU X + R_SE E` of the solution `x` (`6N`) in the strain `e`, into
    /// `s` (`5N`), with the stored far field and pairs.
    fn stresslets_into(&mut self, x: &[f64], e: &[f64; 5], s: &mut [f64]) {
        let n = self.n;
        let (dim, n6, n5) = (11 * n, 6 * n, 5 * n);
        let par = self.params.parallelism.faer();
        // -R_SU X = L_C^-T Z (R_FU X) for the far field.
        let m = MatRef::from_column_major_slice(&self.work, dim, dim);
        let (r_fu_inf, _, z, l_c) = m.split_at(n6, n6);
        let xv = MatRef::from_column_major_slice(x, n6, 1);
        let mut y = MatMut::from_column_major_slice_mut(&mut self.y, n6, 1);
        symmetric_lower_matmul(r_fu_inf, xv, y.rb_mut(), 1.0);
        let mut zy = MatMut::from_column_major_slice_mut(&mut self.z, n5, 1);
        faer::linalg::matmul::matmul(zy.rb_mut(), Accum::Replace, z, y.rb(), 1.0, par);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            l_c.transpose(),
            zy.rb_mut(),
            par,
        );
        for (c, sc) in s.iter_mut().enumerate() {
            *sc = self.z[c] + (0..5).map(|a| self.v_inf[a * n5 + c] * e[a]).sum::<f64>();
        }
        for p in &self.pairs {
            for lr in 12..PAIR_DIM {
                let mut acc = 0.0;
                for lc in 0..12 {
                    acc -= p.m[lr][lc] * x[pair_rigid(p.i, p.j, lc)];
                }
                for lc in 12..PAIR_DIM {
                    acc += p.m[lr][lc] * e[(lc - 12) % 5];
                }
                s[pair_strain(p.i, p.j, lr)] += acc;
            }
        }
    }

    /// The full symmetric `11N x 11N` grand resistance matrix, column-major (allocates and costs
    /// `O(N^3)`; for inspection and tests): the far-field blocks from the stored factors, plus
    /// the pair corrections. After [`GrandResistance::follow`] it is the matrix of the rotating
    /// frame (positions turned back by [`GrandResistance::frame_rotation`]).
    pub fn dense_matrix(&self) -> Vec<f64> {
        use faer::linalg::solvers::Solve;
        let n = self.n;
        let (dim, n6, n5) = (11 * n, 6 * n, 5 * n);
        let m = MatRef::from_column_major_slice(&self.work, dim, dim);
        let (r_fu_lower, _, z, l_c) = m.split_at(n6, n6);
        let r_fu = faer::Mat::from_fn(n6, n6, |i, j| {
            if i >= j {
                r_fu_lower[(i, j)]
            } else {
                r_fu_lower[(j, i)]
            }
        });
        let l_c = faer::Mat::from_fn(n5, n5, |i, j| if i >= j { l_c[(i, j)] } else { 0.0 });
        // L_C^-T Z, then R_SU = -(L_C^-T Z) R_FU and
        // R_SE = C^-1 + (L_C^-T Z) R_FU (L_C^-T Z)^T.
        let lt = l_c.transpose().to_owned();
        let y = {
            let mut y = z.to_owned();
            faer::linalg::triangular_solve::solve_upper_triangular_in_place(
                lt.as_ref(),
                y.as_mut(),
                Par::Seq,
            );
            y
        };
        let r_su = -(&y * &r_fu);
        let c = &l_c * l_c.transpose();
        let c_inv = c
            .llt(faer::Side::Lower)
            .expect("L_C is a Cholesky factor")
            .solve(faer::Mat::<f64>::identity(n5, n5));
        let r_se = &c_inv + &y * &r_fu * y.transpose();
        let mut out = vec![0.0; dim * dim];
        for col in 0..dim {
            for row in 0..dim {
                out[col * dim + row] = match (row < n6, col < n6) {
                    (true, true) => r_fu[(row, col)],
                    (false, true) => r_su[(row - n6, col)],
                    (true, false) => r_su[(col - n6, row)],
                    (false, false) => r_se[(row - n6, col - n6)],
                };
            }
        }
        let global = |i: usize, j: usize, l: usize| {
            if l < 12 {
                pair_rigid(i, j, l)
            } else {
                n6 + pair_strain(i, j, l)
            }
        };
        for p in &self.pairs {
            for lc in 0..PAIR_DIM {
                for lr in 0..PAIR_DIM {
                    out[global(p.i, p.j, lc) * dim + global(p.i, p.j, lr)] += p.m[lr][lc];
                }
            }
        }
        out
    }
}

/// `dst = alpha R x` for a symmetric `R` of which only the lower triangle is valid.
fn symmetric_lower_matmul(
    r: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
    dst: MatMut<'_, f64>,
    alpha: f64,
) {
    let mut dst = dst;
    faer::linalg::matmul::triangular::matmul(
        dst.rb_mut(),
        BlockStructure::Rectangular,
        Accum::Replace,
        r,
        BlockStructure::TriangularLower,
        x,
        BlockStructure::Rectangular,
        alpha,
        Par::Seq,
    );
    faer::linalg::matmul::triangular::matmul(
        dst.rb_mut(),
        BlockStructure::Rectangular,
        Accum::Add,
        r.transpose(),
        BlockStructure::StrictTriangularUpper,
        x,
        BlockStructure::Rectangular,
        alpha,
        Par::Seq,
    );
}

#[inline]
fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Checks a lubrication cutoff (centre distance over radius): in `(2, 2 + TABLE_MAX_GAP]`, where
/// the tabulated resistance functions reach.
pub(crate) fn check_lubrication_cutoff(c: f64) -> Result<(), SdError> {
    if !(c > 2.0 && c <= 2.0 + TABLE_MAX_GAP) {
        return Err(SdError::invalid(
            "lubrication_cutoff",
            format!(
                "must be in (2, {}] (centre distance over radius), got {c}",
                2.0 + TABLE_MAX_GAP
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::DenseSolveCore;

    fn spread(n: usize) -> Vec<[f64; 3]> {
        // Every pair farther apart than the lubrication cutoff.
        (0..n)
            .map(|k| {
                let t = k as f64;
                [4.5 * t, 2.0 * (t * 1.3).sin(), 1.5 * (t * 0.7).cos()]
            })
            .collect()
    }

    #[test]
    fn far_field_part_is_the_inverse_of_the_grand_mobility() {
        let x = spread(5);
        let n = x.len();
        let dim = 11 * n;
        let mut gr = GrandResistance::new(n, HydroParams::default()).expect("engine");
        let info = gr.update(&x, true).expect("update");
        assert_eq!(info.lubricated_pairs, 0);
        let r = gr.dense_matrix();
        let mut m = vec![0.0; dim * dim];
        far_field::assemble(&x, &mut m, false);
        let inv = faer::Mat::from_fn(dim, dim, |i, j| m[j * dim + i])
            .llt(faer::Side::Lower)
            .expect("SPD")
            .inverse();
        let scale = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..dim {
            for j in 0..dim {
                assert!(
                    (r[j * dim + i] - inv[(i, j)]).abs() < 1e-12 * scale,
                    "R[{i}][{j}] = {}, inverse {}",
                    r[j * dim + i],
                    inv[(i, j)]
                );
            }
        }
    }

    #[test]
    fn lubrication_refresh_keeps_the_stored_far_field() {
        // Refreshing only the lubrication at moved positions must leave the far-field part as it
        // was; refreshing the far field too must change it.
        let x0 = vec![[0.0, 0.0, 0.0], [2.01, 0.0, 0.0], [1.0, 2.2, 0.3]];
        let x1 = vec![[0.0, 0.0, 0.0], [2.02, 0.05, 0.0], [1.0, 2.3, 0.3]];
        let params = HydroParams {
            lubrication_cutoff: 2.001,
            ..HydroParams::default()
        };
        let mut gr = GrandResistance::new(3, params).expect("engine");
        gr.update(&x0, true).expect("update");
        let r0 = gr.dense_matrix();
        gr.update(&x1, false).expect("lubrication only");
        assert_eq!(
            gr.dense_matrix(),
            r0,
            "no pair is lubricated: nothing may change"
        );
        gr.update(&x1, true).expect("full");
        assert_ne!(gr.dense_matrix(), r0);
    }

    #[test]
    fn solve_before_update_is_an_error() {
        let mut gr = GrandResistance::new(1, HydroParams::default()).expect("engine");
        let mut x = [0.0; 6];
        assert!(gr.solve(&[0.0; 6], &[0.0; 5], &mut x, None).is_err());
        assert!(gr.refresh_lubrication(&[[0.0; 3]]).is_err());
    }
}
