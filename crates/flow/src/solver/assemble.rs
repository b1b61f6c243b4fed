//! Assembly of the coupled, inertia-free momentum and continuity equations.
//!
//! Momentum in cell `P` (Stokes, generalised Newtonian stress `mu (g + g^T)`, `g = grad u`):
//!
//! ```text
//! sum_f [ p_f s_f - mu_f (g_f s_f + g_f^T s_f) ] = V_P f
//! ```
//!
//! The normal-gradient part `mu_f g_f s_f` is split as `mu_f alpha_f (u_N - u_P)` (implicit,
//! over-relaxed, `alpha = |s|^2 / (d . s)`) plus `mu_f g_f k_f` (deferred, `k = s - alpha d`); the
//! transpose part `mu_f g_f^T s_f` is deferred; `p_f` is linear interpolation plus a deferred
//! skewness correction `grad p_f . (x_f - x_f')`. Continuity is `sum_f phi_f = 0` with the
//! Rhie-Chow-type flux
//!
//! ```text
//! phi_f = s_f . u_f - D_f alpha_f [(p_N - p_P) - grad p_f . d_f],   D_f = <V / a>_f,
//! ```
//!
//! `u_f` linear plus skewness correction, `a` the momentum diagonal. The bracket vanishes for a
//! linear pressure, so the stabilisation is a third-order term that suppresses the checkerboard.
//! Deferred terms use the previous Picard iterate; at convergence the discrete equations hold
//! without lag. Walls: `u = u_wall`, `p_f = p_P + grad p_P . d`. Open boundaries: `p = p_b`,
//! zero normal velocity gradient (`g s = 0`, `g^T s` from the cell).
//!
//! Rows and unknowns are scaled to O(1) entries: momentum rows by `1 / mu_ref`, continuity rows
//! by `1 / h_ref`, pressure unknown `p = (mu_ref / h_ref) p~`.

use rayon::prelude::*;

use super::linear::Scaling;
use super::links::{BoundaryValue, Link, Links};
use super::params::{shear_rate, FlowParams};
use super::pattern::BlockPattern;
use crate::mesh::{dot, Point};

/// A velocity gradient, `g[i][j] = du_i/dx_j`, 1/s.
pub type Tensor = [[f64; 2]; 2];

/// Cell-centred unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Velocity, m/s.
    pub u: Vec<Point>,
    /// Pressure, Pa.
    pub p: Vec<f64>,
}

impl State {
    /// Fluid at rest.
    pub fn zeros(n: usize) -> Self {
        State {
            u: vec![[0.0; 2]; n],
            p: vec![0.0; n],
        }
    }
}

/// Everything the deferred terms take from the current iterate.
#[derive(Debug, Clone, Default)]
pub struct Lagged {
    /// Cell velocity gradients.
    pub grad_u: Vec<Tensor>,
    /// Cell pressure gradients, Pa/m.
    pub grad_p: Vec<Point>,
    /// Viscosity at each interior link, Pa s.
    pub mu_link: Vec<f64>,
    /// Viscosity at each boundary link, Pa s.
    pub mu_boundary: Vec<f64>,
    /// Momentum diagonal `a_P = sum mu_f alpha_f` of each cell, Pa s.
    pub a_diag: Vec<f64>,
}

/// Face gradient of a link: the average of the cell gradients with its component along `d`
/// replaced by the centroid difference (which is second-order there).
#[inline]
pub fn link_gradient(gp: &Tensor, gn: &Tensor, w: f64, up: Point, un: Point, d: Point) -> Tensor {
    let dd = dot(d, d);
    let mut g = [[0.0; 2]; 2];
    for i in 0..2 {
        let avg = [
            w * gp[i][0] + (1.0 - w) * gn[i][0],
            w * gp[i][1] + (1.0 - w) * gn[i][1],
        ];
        let c = ((un[i] - up[i]) - dot(avg, d)) / dd;
        g[i] = [avg[0] + c * d[0], avg[1] + c * d[1]];
    }
    g
}

/// The non-orthogonal remainder `k`, shortened to at most `psi |s|` (faces beyond
/// `atan(psi)` of non-orthogonality get only part of their correction; see `FlowParams`).
#[inline]
fn limit(k: Point, s: Point, psi: f64) -> Point {
    let kk = dot(k, k);
    let cap = psi * psi * dot(s, s);
    if kk > cap {
        let f = (cap / kk).sqrt();
        [k[0] * f, k[1] * f]
    } else {
        k
    }
}

/// `g` applied to `x`: `(g x)_i = g[i] . x`.
#[inline]
fn mul(g: &Tensor, x: Point) -> Point {
    [dot(g[0], x), dot(g[1], x)]
}

/// `g^T x`.
#[inline]
fn mul_t(g: &Tensor, x: Point) -> Point {
    [
        g[0][0] * x[0] + g[1][0] * x[1],
        g[0][1] * x[0] + g[1][1] * x[1],
    ]
}

impl Lagged {
    /// Face viscosities and momentum diagonals from the state and its cell gradients (which the
    /// caller has filled in `grad_u` and `grad_p`); `stencil` is the [`GatherStencil`] of `links`.
    pub fn update_viscosity(
        &mut self,
        links: &Links,
        stencil: &GatherStencil,
        params: &FlowParams,
        state: &State,
    ) {
        let n = links.n_cells();
        self.mu_link.resize(links.links.len(), 0.0);
        self.mu_boundary.resize(links.boundary.len(), 0.0);
        self.a_diag.clear();
        self.a_diag.resize(n, 0.0);
        // Face viscosities in parallel (each link writes its own entry).
        let grad_u = &self.grad_u;
        self.mu_link
            .par_iter_mut()
            .zip(links.links.par_iter())
            .for_each(|(mu, l)| {
                let g = link_gradient(
                    &grad_u[l.p],
                    &grad_u[l.n],
                    l.w,
                    state.u[l.p],
                    state.u[l.n],
                    l.d,
                );
                *mu = params.viscosity(shear_rate(&g));
            });
        // Boundary viscosities per boundary link, then each cell sums its own diagonal in a
        // fixed order.
        let grad_u = &self.grad_u;
        self.mu_boundary
            .par_iter_mut()
            .zip(links.boundary.par_iter())
            .for_each(|(mu, b)| {
                let gp = &grad_u[b.p];
                *mu = match b.value {
                    BoundaryValue::Wall { velocity } => params.viscosity(shear_rate(
                        &link_gradient(gp, gp, 1.0, state.u[b.p], velocity, b.d),
                    )),
                    BoundaryValue::Pressure { .. } => params.viscosity(shear_rate(gp)),
                };
            });
        let (mu_link, mu_boundary) = (&self.mu_link, &self.mu_boundary);
        self.a_diag.par_iter_mut().enumerate().for_each(|(c, a)| {
            let mut sum = 0.0;
            for g in &stencil.entries[links.link_offsets[c]..links.link_offsets[c + 1]] {
                sum += mu_link[g.l] * g.alpha;
            }
            for &k in links.boundary_of(c) {
                let b = &links.boundary[k];
                if let BoundaryValue::Wall { .. } = b.value {
                    sum += mu_boundary[k] * b.alpha;
                }
            }
            *a = sum;
        });
    }
}

/// What one interior link contributes, before it is scattered to its two cells.
#[derive(Debug, Clone, Copy, Default)]
struct LinkTerms {
    /// `mu_f alpha_f`, Pa s.
    a: f64,
    /// Deferred momentum force on the owner (the neighbour gets its negative), N/m.
    e: Point,
    /// `D_f alpha_f`, m^2 / (Pa s).
    d_alpha: f64,
    /// Deferred part of the face flux, m^2/s.
    x: f64,
}

/// The geometric constants of every cell's links that the assembly gathers, in
/// `links.link_ids` order and stored sequentially, built once per pose (see [`assemble`]).
#[derive(Debug, Clone, Default)]
pub struct GatherStencil {
    entries: Vec<GatherLink>,
    /// The other side's `ws` of each entry, m: the row entries of the link's off-diagonal
    /// block, which only the matrix-free residual reads (kept apart so the others read no more).
    ws_other: Vec<Point>,
}

/// One link as seen from one of its cells.
#[derive(Debug, Clone, Copy)]
struct GatherLink {
    /// Link index.
    l: usize,
    /// Position of the other cell in this cell's block list.
    k_other: usize,
    /// +1 on the owner's side, -1 on the neighbour's.
    sign: f64,
    /// `sign w s`, with `w` this side's interpolation weight, m.
    ws: Point,
    /// The link's `alpha`.
    alpha: f64,
}

/// `sign w s` of the owner's (`owner`) or the neighbour's side of `link`, m.
fn side_ws(link: &Link, owner: bool) -> Point {
    let (w, sign) = if owner {
        (link.w, 1.0)
    } else {
        (1.0 - link.w, -1.0)
    };
    [sign * w * link.s[0], sign * w * link.s[1]]
}

impl GatherStencil {
    /// The stencil of `links` in `pattern`.
    pub fn new(links: &Links, pattern: &BlockPattern) -> Self {
        let mut entries = Vec::with_capacity(links.link_ids.len());
        let mut ws_other = Vec::with_capacity(links.link_ids.len());
        for c in 0..links.n_cells() {
            for &l in links.links_of(c) {
                let link = &links.links[l];
                let [k_np, k_pn] = pattern.link(l);
                let owner = link.p == c;
                let (k_other, sign) = if owner { (k_np, 1.0) } else { (k_pn, -1.0) };
                entries.push(GatherLink {
                    l,
                    k_other,
                    sign,
                    ws: side_ws(link, owner),
                    alpha: link.alpha,
                });
                ws_other.push(side_ws(link, !owner));
            }
        }
        GatherStencil { entries, ws_other }
    }
}

/// The assembled system and what is needed to recover the face fluxes after the solve.
#[derive(Debug, Clone, Default)]
pub struct System {
    /// Matrix values in the pattern's order, of the last [`Assembly::matrix`]
    /// ([`Assembly::residual`] leaves them as they are).
    pub values: Vec<f64>,
    /// Right-hand side (scaled); the solve overwrites it with the scaled solution.
    pub rhs: Vec<f64>,
    /// `D_f alpha_f` of each interior link, m^2 / (Pa s).
    pub d_alpha: Vec<f64>,
    /// Deferred part of each interior link's flux, m^2/s.
    pub explicit_flux: Vec<f64>,
    /// `D_b alpha_b` of each boundary link.
    pub d_alpha_boundary: Vec<f64>,
    /// Deferred (or, at walls, entire) part of each boundary link's flux, m^2/s.
    pub explicit_boundary_flux: Vec<f64>,
    /// Viscosity scale of the rows, Pa s.
    pub mu_ref: f64,
    /// Length scale of the rows, m.
    pub h_ref: f64,
    /// Per-link terms of the last assembly (kept to reuse the allocation).
    terms: Vec<LinkTerms>,
}

impl System {
    /// Pressure represented by one unit of the scaled pressure unknown, Pa.
    pub fn pressure_scale(&self) -> f64 {
        self.mu_ref / self.h_ref
    }
}

/// The natural scaling of a system: the mean viscosity and the mean cell size.
pub fn natural_scaling(links: &Links, params: &FlowParams, lagged: &Lagged) -> Scaling {
    let mu = lagged.a_diag.iter().sum::<f64>() / lagged.a_diag.len() as f64 / 4.0;
    Scaling {
        mu: if mu > 0.0 && mu.is_finite() {
            mu
        } else {
            params.consistency
        },
        h: links.length_scale(),
    }
}

/// Receives the matrix entries of one cell from [`CellGather::cell`]: the assembly stores them
/// in the cell's columns ([`ColumnSink`]), the matrix-free residual in the cell's rows
/// ([`RowSink`]). Both see the same calls with the same (scaled) values, so the two paths are
/// one operator by construction.
trait EntrySink {
    /// Adds `v` at (equation `i` of the cell, unknown `j` of the cell).
    fn diag(&mut self, i: usize, j: usize, v: f64);
    /// For a link to the cell's `k`-th block cell `o`: adds `to_column` at (equation `i` of `o`,
    /// unknown `j` of the cell) and `to_row` at (equation `i` of the cell, unknown `j` of `o`).
    fn off(&mut self, k: usize, i: usize, j: usize, to_column: f64, to_row: f64);
}

/// The cell's three columns of the matrix values, consecutive and equally long (see
/// [`BlockPattern`]).
struct ColumnSink<'s> {
    col: &'s mut [f64],
    len: usize,
    dc: usize,
}

impl EntrySink for ColumnSink<'_> {
    #[inline]
    fn diag(&mut self, i: usize, j: usize, v: f64) {
        self.col[j * self.len + 3 * self.dc + i] += v;
    }

    #[inline]
    fn off(&mut self, k: usize, i: usize, j: usize, to_column: f64, _to_row: f64) {
        self.col[j * self.len + 3 * k + i] += to_column;
    }
}

/// The cell's three rows as 3x3 blocks `[equation][unknown]`, one per block cell of its list.
struct RowSink<'s> {
    blocks: &'s mut [[[f64; 3]; 3]],
    dc: usize,
}

impl EntrySink for RowSink<'_> {
    #[inline]
    fn diag(&mut self, i: usize, j: usize, v: f64) {
        self.blocks[self.dc][i][j] += v;
    }

    #[inline]
    fn off(&mut self, k: usize, i: usize, j: usize, _to_column: f64, to_row: f64) {
        self.blocks[k][i][j] += to_row;
    }
}

/// What the per-cell gather reads: the assembly's inputs and its link terms.
struct CellGather<'a> {
    input: &'a Assembly<'a>,
    terms: &'a [LinkTerms],
    /// Scale of entry (equation `i`, unknown `j`).
    sc: [[f64; 3]; 3],
    /// Scale of right-hand-side row `i`.
    rsc: [f64; 3],
}

impl CellGather<'_> {
    /// Sends cell `c`'s matrix entries to `sink` and writes its (zeroed on entry) right-hand-side
    /// rows `rhs`; returns `(boundary link, D_b alpha_b, deferred flux)` of its boundary links.
    // The component indices address matrix positions as well as vectors: index loops read best.
    #[allow(clippy::needless_range_loop)]
    fn cell<S: EntrySink>(
        &self,
        c: usize,
        rhs: &mut [f64],
        sink: &mut S,
    ) -> Vec<(usize, f64, f64)> {
        let Assembly {
            links,
            stencil,
            params,
            lagged,
            force,
            inertia,
            ..
        } = *self.input;
        let (sc, rsc) = (&self.sc, &self.rsc);
        let gu = &lagged.grad_u;
        let gp = &lagged.grad_p;
        let psi = params.non_orthogonal_limit;
        let diag = |sink: &mut S, i: usize, j: usize, v: f64| sink.diag(i, j, v * sc[i][j]);
        let off = |sink: &mut S, k: usize, i: usize, j: usize, to_column: f64, to_row: f64| {
            sink.off(k, i, j, to_column * sc[i][j], to_row * sc[i][j])
        };
        // Owner side: column of p, rows of p and n; neighbour side mirrored with the other
        // interpolation weight and the opposite sign (both folded into `ws` and `sign`).
        let range = links.link_offsets[c]..links.link_offsets[c + 1];
        for (g, &wo) in stencil.entries[range.clone()]
            .iter()
            .zip(&stencil.ws_other[range])
        {
            let t = &self.terms[g.l];
            let (k_other, sign, ws) = (g.k_other, g.sign, g.ws);
            for i in 0..2 {
                diag(sink, i, i, t.a);
                off(sink, k_other, i, i, -t.a, -t.a);
                diag(sink, i, 2, ws[i]);
                off(sink, k_other, i, 2, -ws[i], -wo[i]);
                rhs[i] += sign * t.e[i] * rsc[i];
            }
            for j in 0..2 {
                diag(sink, 2, j, ws[j]);
                off(sink, k_other, 2, j, -ws[j], -wo[j]);
            }
            diag(sink, 2, 2, t.d_alpha);
            off(sink, k_other, 2, 2, -t.d_alpha, -t.d_alpha);
            rhs[2] -= sign * t.x * rsc[2];
        }
        let mut out = Vec::new();
        for &kb in links.boundary_of(c) {
            let b = &links.boundary[kb];
            let mu = lagged.mu_boundary[kb];
            let s = b.s;
            match b.value {
                BoundaryValue::Wall { velocity } => {
                    let a = mu * b.alpha;
                    let g = &gu[c];
                    let gk = mul(g, limit(b.k, s, psi));
                    let gts = mul_t(g, s);
                    let dp_skew = dot(gp[c], b.d);
                    for i in 0..2 {
                        diag(sink, i, i, a);
                        diag(sink, i, 2, s[i]);
                        let e = a * velocity[i] + mu * (gk[i] + gts[i]) - s[i] * dp_skew;
                        rhs[i] += e * rsc[i];
                    }
                    let flux = dot(s, velocity);
                    out.push((kb, 0.0, flux));
                    rhs[2] -= flux * rsc[2];
                }
                BoundaryValue::Pressure { pressure } => {
                    let g = &gu[c];
                    let gts = mul_t(g, s);
                    for i in 0..2 {
                        let e = -pressure * s[i] + mu * gts[i];
                        rhs[i] += e * rsc[i];
                    }
                    let d_alpha = params.stabilisation * inv_a(links, lagged, c) * b.alpha;
                    for j in 0..2 {
                        diag(sink, 2, j, s[j]);
                    }
                    diag(sink, 2, 2, d_alpha);
                    let x = dot(s, mul(g, b.d)) + d_alpha * (dot(gp[c], b.d) - pressure);
                    out.push((kb, d_alpha, x));
                    rhs[2] -= x * rsc[2];
                }
            }
        }
        for i in 0..2 {
            rhs[i] += links.volume[c] * force[i] * rsc[i];
        }
        if let Some((coefficient, source)) = inertia {
            for i in 0..2 {
                diag(sink, i, i, coefficient * links.volume[c]);
                rhs[i] += source[c][i] * rsc[i];
            }
        }
        out
    }
}

/// `V_P / a_P` of cell `c`, m^2 / (Pa s).
#[inline]
fn inv_a(links: &Links, lagged: &Lagged, c: usize) -> f64 {
    links.volume[c] / lagged.a_diag[c]
}

/// The inputs of one assembly of the coupled system (see [`assemble`]).
#[derive(Debug, Clone, Copy)]
pub struct Assembly<'a> {
    /// Links of the pose.
    pub links: &'a Links,
    /// Matrix pattern of the links.
    pub pattern: &'a BlockPattern,
    /// The [`GatherStencil`] of `links` in `pattern`.
    pub stencil: &'a GatherStencil,
    /// Fluid and discretisation settings.
    pub params: &'a FlowParams,
    /// Deferred terms.
    pub lagged: &'a Lagged,
    /// Body force, N/m^3.
    pub force: Point,
    /// Transient inertia: coefficient `rho beta0 / dt`, kg/(m^3 s), and per-cell source, N/m.
    pub inertia: Option<(f64, &'a [Point])>,
    /// The cell whose continuity row becomes `p = 0` (closed domains).
    pub pin: Option<usize>,
    /// Row and unknown scaling.
    pub scaling: Scaling,
}

impl<'a> Assembly<'a> {
    /// Sizes `sys` for the links (except the matrix values), records the scales and fills the
    /// per-link terms (and the links' deferred fluxes) in parallel, each link writing its own
    /// entry; returns the gather of the cells.
    fn link_terms<'b>(&'b self, sys: &mut System, terms: &'b mut Vec<LinkTerms>) -> CellGather<'b> {
        let Assembly {
            links,
            params,
            lagged,
            scaling,
            ..
        } = *self;
        let n = links.n_cells();
        sys.rhs.resize(3 * n, 0.0);
        sys.d_alpha.resize(links.links.len(), 0.0);
        sys.explicit_flux.resize(links.links.len(), 0.0);
        sys.d_alpha_boundary.resize(links.boundary.len(), 0.0);
        sys.explicit_boundary_flux.resize(links.boundary.len(), 0.0);
        let (mu_ref, h_ref) = (scaling.mu, scaling.h);
        sys.mu_ref = mu_ref;
        sys.h_ref = h_ref;
        let sc = [
            [1.0 / mu_ref, 1.0 / mu_ref, 1.0 / h_ref],
            [1.0 / mu_ref, 1.0 / mu_ref, 1.0 / h_ref],
            [1.0 / h_ref, 1.0 / h_ref, mu_ref / (h_ref * h_ref)],
        ];
        let rsc = [1.0 / mu_ref, 1.0 / mu_ref, 1.0 / h_ref];
        let gu = &lagged.grad_u;
        let gp = &lagged.grad_p;
        let psi = params.non_orthogonal_limit;
        terms.resize(links.links.len(), LinkTerms::default());
        terms
            .par_iter_mut()
            .zip(sys.d_alpha.par_iter_mut())
            .zip(sys.explicit_flux.par_iter_mut())
            .zip(links.links.par_iter().zip(lagged.mu_link.par_iter()))
            .for_each(|(((out, out_d_alpha), out_x), (link, &mu))| {
                let (p, nn) = (link.p, link.n);
                let w = link.w;
                let s = link.s;
                let gavg = [
                    [
                        w * gu[p][0][0] + (1.0 - w) * gu[nn][0][0],
                        w * gu[p][0][1] + (1.0 - w) * gu[nn][0][1],
                    ],
                    [
                        w * gu[p][1][0] + (1.0 - w) * gu[nn][1][0],
                        w * gu[p][1][1] + (1.0 - w) * gu[nn][1][1],
                    ],
                ];
                let gpavg = [
                    w * gp[p][0] + (1.0 - w) * gp[nn][0],
                    w * gp[p][1] + (1.0 - w) * gp[nn][1],
                ];
                // The face gradient with its component along d from the centroid difference is
                // lagged like the rest: it only enters deferred terms here.
                let gk = mul(&gavg, limit(link.k, s, psi));
                let gts = mul_t(&gavg, s);
                let dp_skew = dot(gpavg, link.skew);
                let e = [
                    mu * (gk[0] + gts[0]) - s[0] * dp_skew,
                    mu * (gk[1] + gts[1]) - s[1] * dp_skew,
                ];
                let d_alpha = params.stabilisation
                    * (w * inv_a(links, lagged, p) + (1.0 - w) * inv_a(links, lagged, nn))
                    * link.alpha;
                let x = dot(s, mul(&gavg, link.skew)) + d_alpha * dot(gpavg, link.d);
                *out = LinkTerms {
                    a: mu * link.alpha,
                    e,
                    d_alpha,
                    x,
                };
                *out_d_alpha = d_alpha;
                *out_x = x;
            });
        CellGather {
            input: self,
            terms,
            sc,
            rsc,
        }
    }

    /// Assembles the system into `sys`: matrix values, right-hand side and deferred fluxes.
    pub fn matrix(&self, sys: &mut System) {
        let pattern = self.pattern;
        let n = self.links.n_cells();
        // Every cell zeroes its own columns and right-hand-side rows in the parallel gather
        // below.
        sys.values.resize(pattern.nnz(), 0.0);
        let mut terms = std::mem::take(&mut sys.terms);
        let gather = self.link_terms(sys, &mut terms);
        // Each cell gathers its own columns and right-hand-side rows, so the cells fill disjoint
        // slices in parallel and every sum runs in a fixed order.
        let mut columns: Vec<&mut [f64]> = Vec::with_capacity(n);
        let mut rest = sys.values.as_mut_slice();
        for c in 0..n {
            let len = pattern.col_ptr[3 * c + 3] - pattern.col_ptr[3 * c];
            let (head, tail) = rest.split_at_mut(len);
            columns.push(head);
            rest = tail;
        }
        let boundary_flux: Vec<(usize, f64, f64)> = columns
            .into_par_iter()
            .zip(sys.rhs.par_chunks_mut(3))
            .enumerate()
            .flat_map_iter(|(c, (col, rhs))| {
                col.fill(0.0);
                rhs.fill(0.0);
                let len = col.len() / 3;
                let dc = pattern.diag(c);
                gather.cell(c, rhs, &mut ColumnSink { col, len, dc })
            })
            .collect();
        store_boundary_flux(sys, boundary_flux);
        sys.terms = terms;
        let vals = &mut sys.values;
        let rhs = &mut sys.rhs;
        if let Some(r) = self.pin {
            // Replace the reference cell's continuity by p~ = 0: its mass balance follows from
            // all the others, since the sum of every continuity row vanishes in a closed domain.
            for &c in pattern.blocks_of(r) {
                let k = pattern
                    .blocks_of(c)
                    .binary_search(&r)
                    .expect("pattern is symmetric");
                for j in 0..3 {
                    vals[pattern.at(c, k, 2, j)] = 0.0;
                }
            }
            vals[pattern.at(r, pattern.diag(r), 2, 2)] = 1.0;
            rhs[3 * r + 2] = 0.0;
        }
    }

    /// The system of [`matrix`](Self::matrix) without its matrix: writes the right-hand side
    /// `b` and the deferred fluxes into `sys` and the residual `b - K x` of the scaled unknowns
    /// `x` into `out`, leaving `sys.values` as they are.
    ///
    /// Each cell sums its own rows' entries in a local block list, through the same per-cell
    /// gather as the assembly, and multiplies them by `x` in the order of
    /// [`linear::residual`](super::linear::residual): the residual has the same bits as that of
    /// the assembled matrix, on any number of threads, while the matrix (9 values per block,
    /// the largest array of an iteration) is neither written nor read.
    pub fn residual(&self, x: &[f64], sys: &mut System, out: &mut [f64]) {
        let (pattern, pin) = (self.pattern, self.pin);
        let mut terms = std::mem::take(&mut sys.terms);
        let gather = self.link_terms(sys, &mut terms);
        let boundary_flux: Vec<(usize, f64, f64)> = sys
            .rhs
            .par_chunks_mut(3)
            .zip(out.par_chunks_mut(3))
            .enumerate()
            .map_init(
                Vec::new,
                |blocks: &mut Vec<[[f64; 3]; 3]>, (c, (rhs, res))| {
                    let list = pattern.blocks_of(c);
                    blocks.clear();
                    blocks.resize(list.len(), [[0.0; 3]; 3]);
                    rhs.fill(0.0);
                    let dc = pattern.diag(c);
                    let flux = gather.cell(c, rhs, &mut RowSink { blocks, dc });
                    if pin == Some(c) {
                        // The pinned continuity row of `matrix`: p~ = 0.
                        blocks.iter_mut().for_each(|b| b[2] = [0.0; 3]);
                        blocks[dc][2][2] = 1.0;
                        rhs[2] = 0.0;
                    }
                    let mut acc = [rhs[0], rhs[1], rhs[2]];
                    for (b, &o) in blocks.iter().zip(list) {
                        for j in 0..3 {
                            let xj = x[3 * o + j];
                            for (a, row) in acc.iter_mut().zip(b) {
                                *a -= row[j] * xj;
                            }
                        }
                    }
                    res.copy_from_slice(&acc);
                    flux
                },
            )
            .flat_map_iter(|flux| flux)
            .collect();
        store_boundary_flux(sys, boundary_flux);
        sys.terms = terms;
    }
}

/// Stores the boundary links' `(link, D_b alpha_b, deferred flux)` in `sys`.
fn store_boundary_flux(sys: &mut System, boundary_flux: Vec<(usize, f64, f64)>) {
    for (kb, d_alpha, x) in boundary_flux {
        sys.d_alpha_boundary[kb] = d_alpha;
        sys.explicit_boundary_flux[kb] = x;
    }
}

/// Assembles the coupled system for `state` (deferred terms from `lagged`, body force `force`
/// in N/m^3, `stencil` the [`GatherStencil`] of `links` in `pattern`), rows and unknowns scaled
/// by `scaling`. `inertia`, in the transient mode, adds
/// `coefficient V_P u_P` (coefficient in kg/(m^3 s)) to the momentum rows and the per-cell source
/// (N/m) to their right-hand sides. In a closed domain the continuity row of cell `pin` becomes
/// `p = 0`. The same as [`Assembly::matrix`]; [`Assembly::residual`] is the system without
/// storing the matrix.
#[allow(clippy::too_many_arguments)]
pub fn assemble(
    links: &Links,
    pattern: &BlockPattern,
    stencil: &GatherStencil,
    params: &FlowParams,
    lagged: &Lagged,
    force: Point,
    inertia: Option<(f64, &[Point])>,
    pin: Option<usize>,
    scaling: Scaling,
    sys: &mut System,
) {
    Assembly {
        links,
        pattern,
        stencil,
        params,
        lagged,
        force,
        inertia,
        pin,
        scaling,
    }
    .matrix(sys)
}

/// Face fluxes of the solved state (implicit part from `state`, deferred part from the system):
/// interior links first, then boundary links, m^2/s.
pub fn fluxes(
    links: &Links,
    sys: &System,
    state: &State,
    out_links: &mut Vec<f64>,
    out_boundary: &mut Vec<f64>,
) {
    out_links.clear();
    out_links.extend(links.links.iter().enumerate().map(|(l, link)| {
        let uf = [
            link.w * state.u[link.p][0] + (1.0 - link.w) * state.u[link.n][0],
            link.w * state.u[link.p][1] + (1.0 - link.w) * state.u[link.n][1],
        ];
        dot(link.s, uf) - sys.d_alpha[l] * (state.p[link.n] - state.p[link.p])
            + sys.explicit_flux[l]
    }));
    out_boundary.clear();
    out_boundary.extend(
        links
            .boundary
            .iter()
            .enumerate()
            .map(|(k, b)| match b.value {
                BoundaryValue::Wall { .. } => sys.explicit_boundary_flux[k],
                BoundaryValue::Pressure { .. } => {
                    dot(b.s, state.u[b.p])
                        + sys.d_alpha_boundary[k] * state.p[b.p]
                        + sys.explicit_boundary_flux[k]
                }
            }),
    );
}
