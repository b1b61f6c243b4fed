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
use super::links::{BoundaryValue, Links};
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

impl GatherStencil {
    /// The stencil of `links` in `pattern`.
    pub fn new(links: &Links, pattern: &BlockPattern) -> Self {
        let mut entries = Vec::with_capacity(links.link_ids.len());
        for c in 0..links.n_cells() {
            for &l in links.links_of(c) {
                let link = &links.links[l];
                let [k_np, k_pn] = pattern.link(l);
                let (k_other, w, sign) = if link.p == c {
                    (k_np, link.w, 1.0)
                } else {
                    (k_pn, 1.0 - link.w, -1.0)
                };
                entries.push(GatherLink {
                    l,
                    k_other,
                    sign,
                    ws: [sign * w * link.s[0], sign * w * link.s[1]],
                    alpha: link.alpha,
                });
            }
        }
        GatherStencil { entries }
    }
}

/// The assembled system and what is needed to recover the face fluxes after the solve.
#[derive(Debug, Clone, Default)]
pub struct System {
    /// Matrix values in the pattern's order.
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

/// Assembles the coupled system for `state` (deferred terms from `lagged`, body force `force`
/// in N/m^3, `stencil` the [`GatherStencil`] of `links` in `pattern`), rows and unknowns scaled
/// by `scaling`. `inertia`, in the transient mode, adds
/// `coefficient V_P u_P` (coefficient in kg/(m^3 s)) to the momentum rows and the per-cell source
/// (N/m) to their right-hand sides. In a closed domain the continuity row of cell `pin` becomes
/// `p = 0`.
// The component indices address matrix positions as well as vectors: index loops read best.
#[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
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
    let n = links.n_cells();
    // Every cell zeroes its own columns and right-hand-side rows in the parallel gather below.
    sys.values.resize(pattern.nnz(), 0.0);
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
    let inv_a = |c: usize| links.volume[c] / lagged.a_diag[c];
    // Per-link terms in parallel (each link writes its own entry)...
    let psi = params.non_orthogonal_limit;
    let mut terms = std::mem::take(&mut sys.terms);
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
            let d_alpha =
                params.stabilisation * (w * inv_a(p) + (1.0 - w) * inv_a(nn)) * link.alpha;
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
    // ... then each cell gathers its own columns and right-hand-side rows, so the cells fill
    // disjoint slices in parallel and every sum runs in a fixed order.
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
            // Cell c's three columns are consecutive and equally long (see `BlockPattern`).
            let len = col.len() / 3;
            // Adds `v` at (equation i of the k-th block cell of c, unknown j of c).
            let mut put = |k: usize, i: usize, j: usize, v: f64| {
                col[j * len + 3 * k + i] += v * sc[i][j];
            };
            let dc = pattern.diag(c);
            // Owner side: column of p, rows of p and n; neighbour side mirrored with the other
            // interpolation weight and the opposite sign (both folded into `ws` and `sign`).
            let range = links.link_offsets[c]..links.link_offsets[c + 1];
            for g in &stencil.entries[range] {
                let t = &terms[g.l];
                let (k_other, sign, ws) = (g.k_other, g.sign, g.ws);
                for i in 0..2 {
                    put(dc, i, i, t.a);
                    put(k_other, i, i, -t.a);
                    put(dc, i, 2, ws[i]);
                    put(k_other, i, 2, -ws[i]);
                    rhs[i] += sign * t.e[i] * rsc[i];
                }
                for j in 0..2 {
                    put(dc, 2, j, ws[j]);
                    put(k_other, 2, j, -ws[j]);
                }
                put(dc, 2, 2, t.d_alpha);
                put(k_other, 2, 2, -t.d_alpha);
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
                            put(dc, i, i, a);
                            put(dc, i, 2, s[i]);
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
                        let d_alpha = params.stabilisation * inv_a(c) * b.alpha;
                        for j in 0..2 {
                            put(dc, 2, j, s[j]);
                        }
                        put(dc, 2, 2, d_alpha);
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
                    put(dc, i, i, coefficient * links.volume[c]);
                    rhs[i] += source[c][i] * rsc[i];
                }
            }
            out
        })
        .collect();
    for (kb, d_alpha, x) in boundary_flux {
        sys.d_alpha_boundary[kb] = d_alpha;
        sys.explicit_boundary_flux[kb] = x;
    }
    sys.terms = terms;
    let vals = &mut sys.values;
    let rhs = &mut sys.rhs;
    if let Some(r) = pin {
        // Replace the reference cell's continuity by p~ = 0: its mass balance follows from all
        // the others, since the sum of every continuity row vanishes in a closed domain.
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
