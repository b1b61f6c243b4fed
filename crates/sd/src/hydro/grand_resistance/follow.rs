//! Between two factorisations: the engine follows the agglomerate in the frame that turns with
//! it, and solves by conjugate gradients preconditioned with the stored Cholesky factor.
//!
//! An agglomerate in a linear flow turns nearly as a rigid body, and both parts of the grand
//! resistance matrix are covariant under rotation: for positions `x = c + Q x'` (`Q` a rotation,
//! `Q~ = diag(Q, ..., Q)` acting on every force and torque)
//!
//! ```text
//! R_FU(x) = Q~ R_FU(x') Q~^T,      R_FE(x) E = Q~ R_FE(x') (Q^T E Q).
//! ```
//!
//! [`GrandResistance::follow`] finds the rotation `Q` that best maps the positions of the last
//! far-field refresh `x_r` onto the present ones (least squares about the centroids, Kabsch's
//! construction), turns the present positions back, `x' = Q^T (x - c)`, and rebuilds the
//! lubrication pairs there. In that frame the system is
//!
//! ```text
//! A' X' = b',   A' = R_FU,inf(x_r) + L(x'),   b' = Q~^T F_ext + R_FE(x') E',
//! ```
//!
//! the far field `R_FU,inf(x_r)` of the refresh (exact for a rigid rotation since then, its error
//! set by the deformation alone) and the lubrication `L(x')` exact. The stored factor is
//! `M = C C^T = R_FU,inf(x_r) + L_f` (`L_f` the pairs of the last factorisation), so
//! `A' = M + D` with `D = L(x') - L_f` a sum of `12 x 12` pair blocks: small where the
//! agglomerate has only turned, of low rank where pairs approached or separated.
//!
//! The solve is conjugate gradients on the symmetrically preconditioned system
//! `(I + C^-1 D C^-T) y = C^-1 b'`, `y = C^T X'`, warm-started from the previous solution, to a
//! relative residual `|C^-1 (b' - A' X')| <= tol |C^-1 b'|` (the energy-norm error of `X'`
//! relative to the solution, to the factor's accuracy). Each iteration costs two triangular
//! solves with `C` and one sparse product with `D`: `O(N^2)` against the `O(N^3)` of a new
//! factorisation. The solution is turned back, `X = Q~ X'` (stresslets `S = Q S' Q^T`).

use super::{GrandResistance, LubricatedPair, UpdateInfo};
use crate::aggregate::centre_of_mass;
use crate::error::SdError;
use crate::hydro::strain_basis::{from_components, to_components};
use faer::linalg::matmul::triangular::BlockStructure;
use faer::{Accum, MatMut, MatRef};

/// Iterations after which an unconverged solve gives up (and says so in [`SolveInfo`]).
pub const MAX_ITERATIONS: usize = 100;

/// How the last [`GrandResistance::solve`] went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveInfo {
    /// Conjugate-gradient iterations (0 for a direct solve, or when the warm start already met
    /// the tolerance).
    pub iterations: usize,
    /// Whether the tolerance was met (always for a direct solve).
    pub converged: bool,
    /// Final relative residual `|C^-1 (b' - A' X')| / |C^-1 b'|` (0 for a direct solve).
    pub residual: f64,
}

impl Default for SolveInfo {
    fn default() -> Self {
        Self {
            iterations: 0,
            converged: true,
            residual: 0.0,
        }
    }
}

type Block12 = [[f64; 12]; 12];

/// State of the rotating-frame mode.
pub(super) struct Follow {
    /// Whether the next solve is the iterative one of the rotating frame.
    pub active: bool,
    /// Positions of the last far-field refresh, about their centroid (radii).
    x_ref: Vec<[f64; 3]>,
    /// Present positions turned back into the frame of `x_ref` (radii, about the centroid).
    x_frame: Vec<[f64; 3]>,
    /// The rotation from the reference frame to the present one, row-major.
    q: [[f64; 3]; 3],
    /// Rigid-body blocks of the pairs in the stored factor.
    factor_blocks: Vec<(usize, usize, Block12)>,
    /// Blocks of `D`, the present pairs minus those of the factor.
    d_blocks: Vec<(usize, usize, Block12)>,
    /// The last solution in the reference frame (the warm start).
    last: Vec<f64>,
    has_last: bool,
    tolerance: f64,
    info: SolveInfo,
    /// `6N x 2` right-hand sides of the first triangular solve.
    t: Vec<f64>,
    r: Vec<f64>,
    p: Vec<f64>,
    u: Vec<f64>,
    kp: Vec<f64>,
}

impl Follow {
    pub fn new(n: usize) -> Self {
        let v = || vec![0.0; 6 * n];
        Self {
            active: false,
            x_ref: vec![[0.0; 3]; n],
            x_frame: vec![[0.0; 3]; n],
            q: IDENTITY,
            factor_blocks: Vec::new(),
            d_blocks: Vec::new(),
            last: v(),
            has_last: false,
            tolerance: 1e-8,
            info: SolveInfo::default(),
            t: vec![0.0; 12 * n],
            r: v(),
            p: v(),
            u: v(),
            kp: v(),
        }
    }

    /// The far field was just computed at `x`: it defines the reference frame.
    pub fn set_reference(&mut self, x: &[[f64; 3]]) {
        let c = centre_of_mass(x);
        for (r, p) in self.x_ref.iter_mut().zip(x) {
            *r = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
        }
        self.q = IDENTITY;
        self.active = false;
    }

    /// `R_FU` was just factorised with these pairs.
    pub fn set_factor_pairs(&mut self, pairs: &[LubricatedPair]) {
        self.factor_blocks.clear();
        self.factor_blocks
            .extend(pairs.iter().map(|p| (p.i, p.j, rigid_block(&p.m))));
        self.active = false;
    }

    /// Keeps a solution (in the reference frame) as the next warm start.
    pub fn remember(&mut self, x: &[f64]) {
        self.last.copy_from_slice(x);
        self.has_last = true;
    }

    /// A direct solve just ran.
    pub fn direct_solve(&mut self, x: &[f64]) {
        self.remember(x);
        self.info = SolveInfo::default();
    }
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The rotation `Q` minimising `sum |Q p_i - q_i|^2` over the centred reference `p` and the
/// present positions `x` about their centroid `c` (Kabsch: `H = sum q_i p_i^T = U S V^T`,
/// `Q = U diag(1, 1, det(U V^T)) V^T`).
fn best_rotation(p: &[[f64; 3]], x: &[[f64; 3]], c: [f64; 3]) -> [[f64; 3]; 3] {
    let mut h = nalgebra::Matrix3::<f64>::zeros();
    for (pr, xq) in p.iter().zip(x) {
        for i in 0..3 {
            for j in 0..3 {
                h[(i, j)] += (xq[i] - c[i]) * pr[j];
            }
        }
    }
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return IDENTITY;
    };
    let d = (u * v_t).determinant().signum();
    let q = u * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, d)) * v_t;
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = q[(i, j)];
        }
    }
    out
}

/// `Q v` (or `Q^T v` when `transpose`) for every 3-vector of `v`.
fn turn(q: &[[f64; 3]; 3], v: &mut [f64], transpose: bool) {
    for c in v.chunks_exact_mut(3) {
        let w = [c[0], c[1], c[2]];
        for (i, ci) in c.iter_mut().enumerate() {
            *ci = (0..3)
                .map(|k| if transpose { q[k][i] } else { q[i][k] } * w[k])
                .sum();
        }
    }
}

/// `Q T Q^T` (or `Q^T T Q`) for a strain or stresslet `t` on the strain basis.
fn turn_strain(q: &[[f64; 3]; 3], t: &[f64; 5], transpose: bool) -> [f64; 5] {
    let m = from_components(t);
    let qa = |i: usize, k: usize| if transpose { q[k][i] } else { q[i][k] };
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, o) in row.iter_mut().enumerate() {
            for (k, mk) in m.iter().enumerate() {
                for (l, mkl) in mk.iter().enumerate() {
                    *o += qa(i, k) * mkl * qa(j, l);
                }
            }
        }
    }
    to_components(&out)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The rigid-body block (first 12 rows and columns) of a pair matrix of row width `W`.
fn rigid_block<const W: usize>(m: &[[f64; W]]) -> Block12 {
    let mut b = [[0.0; 12]; 12];
    for (row, src) in b.iter_mut().zip(m) {
        row.copy_from_slice(&src[..12]);
    }
    b
}

/// `D = L(x') - L_f` as blocks: the present pairs minus those of the factor, merged by pair
/// (both lists are sorted by `(i, j)`).
fn difference_blocks(
    pairs: &[LubricatedPair],
    factor: &[(usize, usize, Block12)],
    out: &mut Vec<(usize, usize, Block12)>,
) {
    out.clear();
    let (mut a, mut b) = (0, 0);
    while a < pairs.len() || b < factor.len() {
        let ka = pairs.get(a).map(|p| (p.i, p.j));
        let kb = factor.get(b).map(|f| (f.0, f.1));
        match (ka, kb) {
            (Some(x), Some(y)) if x == y => {
                let mut m = rigid_block(&pairs[a].m);
                for (row, f) in m.iter_mut().zip(&factor[b].2) {
                    for (v, w) in row.iter_mut().zip(f) {
                        *v -= w;
                    }
                }
                out.push((x.0, x.1, m));
                a += 1;
                b += 1;
            }
            (Some(x), y) if y.is_none_or(|y| x < y) => {
                out.push((x.0, x.1, rigid_block(&pairs[a].m)));
                a += 1;
            }
            (_, Some(y)) => {
                let mut m = factor[b].2;
                m.iter_mut().flatten().for_each(|v| *v = -*v);
                out.push((y.0, y.1, m));
                b += 1;
            }
            (_, None) => unreachable!("one list is not exhausted"),
        }
    }
}

/// `out = D v` from the blocks of `D`.
fn apply_d(blocks: &[(usize, usize, Block12)], v: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for (i, j, m) in blocks {
        let mut vl = [0.0; 12];
        vl[..6].copy_from_slice(&v[6 * i..6 * i + 6]);
        vl[6..].copy_from_slice(&v[6 * j..6 * j + 6]);
        let mut acc = [0.0; 12];
        for (a, row) in acc.iter_mut().zip(m) {
            *a = row.iter().zip(&vl).map(|(x, y)| x * y).sum();
        }
        for c in 0..6 {
            out[6 * i + c] += acc[c];
            out[6 * j + c] += acc[6 + c];
        }
    }
}

impl GrandResistance {
    /// Moves the spheres to `x` (units of the radius) without a new factorisation: the
    /// rotating-frame mode of the [module documentation](crate::hydro::grand_resistance::follow) (best rotation from the
    /// positions of the last far-field refresh, lubrication rebuilt exactly in that frame).
    /// The next [`GrandResistance::solve`] is then iterative, to the relative residual
    /// `tolerance` (in `(0, 0.1]`), and [`GrandResistance::last_solve`] says whether it
    /// converged; [`GrandResistance::update`] returns to direct solves.
    ///
    /// Errors: no factorisation yet, bad positions (as [`GrandResistance::update`]), tolerance
    /// out of range.
    pub fn follow(&mut self, x: &[[f64; 3]], tolerance: f64) -> Result<UpdateInfo, SdError> {
        if !self.has_lubrication {
            return Err(SdError::invalid(
                "grand resistance",
                "update must run before follow",
            ));
        }
        if !(tolerance > 0.0 && tolerance <= 0.1) {
            return Err(SdError::invalid(
                "tolerance",
                format!("must be in (0, 0.1] (relative residual), got {tolerance}"),
            ));
        }
        let (min_gap, closest) = self.check_positions(x)?;
        let c = centre_of_mass(x);
        let q = best_rotation(&self.follow.x_ref, x, c);
        let mut frame = std::mem::take(&mut self.follow.x_frame);
        for (f, p) in frame.iter_mut().zip(x) {
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            // x' = Q^T (x - c).
            *f = [0, 1, 2].map(|i| (0..3).map(|k| q[k][i] * d[k]).sum());
        }
        let count = self.build_pairs(&frame);
        self.follow.x_frame = frame;
        let f = &mut self.follow;
        difference_blocks(&self.pairs, &f.factor_blocks, &mut f.d_blocks);
        self.follow.q = q;
        self.follow.tolerance = tolerance;
        self.follow.active = true;
        Ok(UpdateInfo {
            far_field_refreshed: false,
            lubricated_pairs: count,
            min_gap,
            closest_pair: closest,
        })
    }

    /// How the last solve went (iterations, convergence, residual).
    pub fn last_solve(&self) -> SolveInfo {
        self.follow.info
    }

    /// The rotation `Q` (row-major) from the frame of the last far-field refresh to the present
    /// one, as found by the last [`GrandResistance::follow`] (the identity after an update).
    pub fn frame_rotation(&self) -> [[f64; 3]; 3] {
        self.follow.q
    }

    /// The iterative solve of the rotating frame (see [`GrandResistance::solve`]).
    pub(super) fn solve_following(
        &mut self,
        ft: &[f64],
        e: &[f64; 5],
        x_out: &mut [f64],
        s_out: Option<&mut [f64]>,
    ) {
        let q = self.follow.q;
        let e_ref = turn_strain(&q, e, true);
        x_out.copy_from_slice(ft);
        turn(&q, x_out, true);
        self.add_strain_forcing(&e_ref, x_out);
        self.conjugate_gradients(x_out);
        self.follow.remember(x_out);
        if let Some(s) = s_out {
            self.stresslets_into(x_out, &e_ref, s);
            for sc in s.chunks_exact_mut(5) {
                let t = [sc[0], sc[1], sc[2], sc[3], sc[4]];
                sc.copy_from_slice(&turn_strain(&q, &t, false));
            }
        }
        turn(&q, x_out, false);
    }

    /// Solves `(M + D) X = b` in place of `b` (module documentation), recording the outcome.
    fn conjugate_gradients(&mut self, b: &mut [f64]) {
        let n6 = 6 * self.n;
        let par = self.params.parallelism.faer();
        let Self {
            r_fu, follow: f, ..
        } = self;
        let l = MatRef::from_column_major_slice(r_fu, n6, n6);
        let solve_l = |v: &mut [f64], cols: usize| {
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l,
                MatMut::from_column_major_slice_mut(v, n6, cols),
                par,
            )
        };
        let solve_lt = |v: &mut [f64]| {
            faer::linalg::triangular_solve::solve_upper_triangular_in_place(
                l.transpose(),
                MatMut::from_column_major_slice_mut(v, n6, 1),
                par,
            )
        };
        // Warm start X0; T = [b, D X0], then C^-1 T.
        if !f.has_last {
            f.last.iter_mut().for_each(|v| *v = 0.0);
        }
        let (t0, t1) = f.t.split_at_mut(n6);
        t0.copy_from_slice(b);
        apply_d(&f.d_blocks, &f.last, t1);
        solve_l(&mut f.t, 2);
        let (t0, t1) = f.t.split_at(n6);
        let b_norm = dot(t0, t0).sqrt();
        if b_norm == 0.0 {
            b.iter_mut().for_each(|v| *v = 0.0);
            f.info = SolveInfo::default();
            return;
        }
        // r = C^-1 (b - D X0) - C^T X0.
        faer::linalg::matmul::triangular::matmul(
            MatMut::from_column_major_slice_mut(&mut f.kp, n6, 1),
            BlockStructure::Rectangular,
            Accum::Replace,
            l.transpose(),
            BlockStructure::TriangularUpper,
            MatRef::from_column_major_slice(&f.last, n6, 1),
            BlockStructure::Rectangular,
            1.0,
            par,
        );
        for k in 0..n6 {
            f.r[k] = t0[k] - t1[k] - f.kp[k];
        }
        b.copy_from_slice(&f.last);
        let goal = f.tolerance * b_norm;
        let mut rr = dot(&f.r, &f.r);
        let mut iterations = 0;
        let mut converged = rr.sqrt() <= goal;
        if !converged {
            f.p.copy_from_slice(&f.r);
            f.u.copy_from_slice(&f.r);
            solve_lt(&mut f.u);
            while iterations < MAX_ITERATIONS {
                iterations += 1;
                // K p = p + C^-1 D C^-T p, with u = C^-T p.
                apply_d(&f.d_blocks, &f.u, &mut f.kp);
                solve_l(&mut f.kp, 1);
                for (kp, p) in f.kp.iter_mut().zip(&f.p) {
                    *kp += p;
                }
                let alpha = rr / dot(&f.p, &f.kp);
                for (bk, u) in b.iter_mut().zip(&f.u) {
                    *bk += alpha * u;
                }
                for (r, kp) in f.r.iter_mut().zip(&f.kp) {
                    *r -= alpha * kp;
                }
                let rr_new = dot(&f.r, &f.r);
                if rr_new.sqrt() <= goal {
                    rr = rr_new;
                    converged = true;
                    break;
                }
                let beta = rr_new / rr;
                rr = rr_new;
                for (p, r) in f.p.iter_mut().zip(&f.r) {
                    *p = r + beta * *p;
                }
                // u = C^-T r + beta u, through kp as scratch.
                f.kp.copy_from_slice(&f.r);
                solve_lt(&mut f.kp);
                for (u, w) in f.u.iter_mut().zip(&f.kp) {
                    *u = w + beta * *u;
                }
            }
        }
        f.info = SolveInfo {
            iterations,
            converged,
            residual: rr.sqrt() / b_norm,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::HydroParams;

    fn rotation(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
        let r = nalgebra::Rotation3::from_axis_angle(
            &nalgebra::Unit::new_normalize(nalgebra::Vector3::from(axis)),
            angle,
        );
        let mut out = [[0.0; 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = r[(i, j)];
            }
        }
        out
    }

    fn apply(q: &[[f64; 3]; 3], p: &[f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|i| (0..3).map(|k| q[i][k] * p[k]).sum())
    }

    /// A compact cluster with close (lubricated) pairs, no overlap.
    fn cluster() -> Vec<[f64; 3]> {
        crate::aggregate::generate(12, crate::aggregate::AggregateParams::default())
            .expect("agglomerate")
            .positions
    }

    fn params() -> HydroParams {
        HydroParams {
            min_gap: 1.65e-3,
            overlap_tolerance: 1e-9,
            ..HydroParams::default()
        }
    }

    fn solve_direct(x: &[[f64; 3]], ft: &[f64], e: &[f64; 5]) -> (Vec<f64>, Vec<f64>) {
        let mut g = GrandResistance::new(x.len(), params()).expect("engine");
        g.update(x, true).expect("update");
        let mut v = vec![0.0; 6 * x.len()];
        let mut s = vec![0.0; 5 * x.len()];
        g.solve(ft, e, &mut v, Some(&mut s)).expect("solve");
        (v, s)
    }

    fn loads(n: usize) -> Vec<f64> {
        (0..6 * n).map(|k| ((k as f64) * 0.731).sin()).collect()
    }

    fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
        let d = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>();
        (d / dot(b, b)).sqrt()
    }

    #[test]
    fn best_rotation_recovers_a_rigid_turn() {
        let x = cluster();
        let c = centre_of_mass(&x);
        let p: Vec<[f64; 3]> = x.iter().map(|v| [0, 1, 2].map(|k| v[k] - c[k])).collect();
        let q = rotation([0.3, -1.0, 0.5], 0.7);
        let moved: Vec<[f64; 3]> = p
            .iter()
            .map(|v| {
                let w = apply(&q, v);
                [w[0] + 3.0, w[1] - 1.0, w[2] + 0.5]
            })
            .collect();
        let found = best_rotation(&p, &moved, centre_of_mass(&moved));
        for i in 0..3 {
            for j in 0..3 {
                assert!((found[i][j] - q[i][j]).abs() < 1e-12, "{found:?} vs {q:?}");
            }
        }
    }

    #[test]
    fn a_rigidly_turned_cluster_is_solved_exactly_in_its_frame() {
        // After a rigid rotation the frame's matrix equals the factorised one: the iterative
        // solve needs no correction beyond the warm start and agrees with a direct solve at the
        // turned positions (velocities and stresslets).
        let x = cluster();
        let n = x.len();
        let q = rotation([1.0, 2.0, -0.5], 0.4);
        let turned: Vec<[f64; 3]> = x.iter().map(|p| apply(&q, p)).collect();
        let ft = loads(n);
        let e = [0.3, -0.2, 0.5, 0.1, -0.4];
        let (want_v, want_s) = solve_direct(&turned, &ft, &e);
        let mut g = GrandResistance::new(n, params()).expect("engine");
        g.update(&x, true).expect("update");
        g.follow(&turned, 1e-12).expect("follow");
        let found = g.frame_rotation();
        for i in 0..3 {
            for j in 0..3 {
                assert!((found[i][j] - q[i][j]).abs() < 1e-12, "{found:?} vs {q:?}");
            }
        }
        let mut v = vec![0.0; 6 * n];
        let mut s = vec![0.0; 5 * n];
        g.solve(&ft, &e, &mut v, Some(&mut s)).expect("solve");
        let info = g.last_solve();
        println!("rigid turn: {info:?}");
        assert!(info.converged, "{info:?}");
        assert!(rel_diff(&v, &want_v) < 1e-10, "{}", rel_diff(&v, &want_v));
        assert!(rel_diff(&s, &want_s) < 1e-10, "{}", rel_diff(&s, &want_s));
    }

    #[test]
    fn a_deformed_cluster_converges_to_the_exact_lubrication() {
        // Turned and deformed: the pairs' gaps change (some by a factor of several), so D is not
        // small. The far field is that of the reference, rotated; with it fixed (the reference
        // equal to the deformed positions up to the turn), the solve must reach the direct one.
        let x = cluster();
        let n = x.len();
        // Expanded by 0.3 % (contact gaps 0 -> ~6e-3, four times the floor), one sphere moved.
        let mut deformed: Vec<[f64; 3]> = x.iter().map(|p| p.map(|v| 1.003 * v)).collect();
        deformed[0][1] += 0.002;
        let q = rotation([0.0, 0.0, 1.0], 0.05);
        let turned: Vec<[f64; 3]> = deformed.iter().map(|p| apply(&q, p)).collect();
        let ft = loads(n);
        let e = [0.0, 1.0, 0.0, 0.0, 0.0];
        // Reference: far field at the deformed positions (so only the lubrication differs from
        // the factor), factor with the lubrication of the undeformed ones.
        let mut g = GrandResistance::new(n, params()).expect("engine");
        g.refresh_far_field(&deformed).expect("far field");
        g.refresh_lubrication(&x).expect("lubrication");
        g.follow(&turned, 1e-11).expect("follow");
        let mut v = vec![0.0; 6 * n];
        g.solve(&ft, &e, &mut v, None).expect("solve");
        let info = g.last_solve();
        println!("deformed: {info:?}");
        assert!(info.converged && info.iterations > 1, "{info:?}");
        let (want_v, _) = solve_direct(&turned, &ft, &e);
        assert!(
            rel_diff(&v, &want_v) < 1e-8,
            "{} {info:?}",
            rel_diff(&v, &want_v)
        );
        // Back to direct solves after an update.
        g.update(&turned, true).expect("update");
        g.solve(&ft, &e, &mut v, None).expect("solve");
        assert_eq!(g.last_solve(), SolveInfo::default());
        assert!(rel_diff(&v, &want_v) < 1e-12);
    }

    #[test]
    fn follow_checks_its_input() {
        let x = cluster();
        let mut g = GrandResistance::new(x.len(), params()).expect("engine");
        assert!(g.follow(&x, 1e-8).is_err(), "before any update");
        g.update(&x, true).expect("update");
        for bad in [0.0, -1.0, 0.5, f64::NAN] {
            let err = g.follow(&x, bad).expect_err("bad tolerance").to_string();
            assert!(err.contains("tolerance"), "{err}");
        }
    }
}
