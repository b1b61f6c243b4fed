//! Cell gradients by weighted least squares.
//!
//! `grad phi_P = M_P^-1 sum_j w_j d_j (phi_j - phi_P)`, `M_P = sum_j w_j d_j d_j^T`, over the
//! neighbours across every link (interface segments included) and the boundary faces where the
//! field is known, with `w_j = |s_j|` the face length. Exact for linear fields on any mesh, hence
//! a first-order gradient and second-order face values. Weighting by the face length makes the
//! stencil change continuously as interface segments grow and shrink with the rotor angle.
//!
//! No inverse-distance factor: in the thin cells of the tip gap (aspect ratio ~30) weights
//! `1/|d|^2` let the two neighbours across the thin direction dominate, their small sideways
//! offsets then pollute the tangential component, and the deferred non-orthogonal correction
//! feeds that back. Measured on the mixer at n = 0.2: the Picard iteration stalls at 1e-3 with
//! `|s|/|d|^2`, converges in 39 iterations with `|s|`.

use rayon::prelude::*;

use super::links::{BoundaryValue, Links};
use crate::mesh::{norm, Point};

/// Precomputed inverse least-squares matrices, one set for velocity (walls known) and one for
/// pressure (open boundaries known).
#[derive(Debug, Clone)]
pub struct LsGradient {
    minv_velocity: Vec<[f64; 4]>,
    minv_pressure: Vec<[f64; 4]>,
    weight: Vec<f64>,
    boundary_weight: Vec<f64>,
    /// The links of every cell in `links.link_ids` order, copied into one compact, sequential
    /// array (the fused gradient pass reads it instead of the whole `Link`s).
    stencil: Vec<StencilLink>,
}

/// What the gradients take from one link, stored once per cell touching it.
#[derive(Debug, Clone, Copy)]
struct StencilLink {
    /// Owner and neighbour cell.
    p: usize,
    n: usize,
    /// Least-squares weight `|s|`, m.
    w: f64,
    /// Centroid difference `x_n - x_p`, m.
    d: Point,
}

fn invert(m: [f64; 4]) -> [f64; 4] {
    // A cell whose stencil is degenerate (all neighbours on one line) gets a tiny ridge term:
    // its gradient across that line is then zero rather than infinite.
    let tr = m[0] + m[3];
    let m = [m[0] + 1e-12 * tr, m[1], m[2], m[3] + 1e-12 * tr];
    let det = m[0] * m[3] - m[1] * m[2];
    [m[3] / det, -m[1] / det, -m[2] / det, m[0] / det]
}

#[inline]
fn apply(m: &[f64; 4], b: Point) -> Point {
    [m[0] * b[0] + m[1] * b[1], m[2] * b[0] + m[3] * b[1]]
}

impl LsGradient {
    /// Builds the matrices for `links`.
    pub fn new(links: &Links) -> Self {
        let n = links.n_cells();
        let mut mv = vec![[0.0; 4]; n];
        let weight: Vec<f64> = links.links.iter().map(|l| norm(l.s)).collect();
        for (l, &w) in links.links.iter().zip(&weight) {
            let d = l.d;
            let dd = [
                w * d[0] * d[0],
                w * d[0] * d[1],
                w * d[0] * d[1],
                w * d[1] * d[1],
            ];
            for c in [l.p, l.n] {
                for k in 0..4 {
                    mv[c][k] += dd[k];
                }
            }
        }
        let mut mp = mv.clone();
        let boundary_weight: Vec<f64> = links.boundary.iter().map(|b| norm(b.s)).collect();
        for (b, &w) in links.boundary.iter().zip(&boundary_weight) {
            let d = b.d;
            let dd = [
                w * d[0] * d[0],
                w * d[0] * d[1],
                w * d[0] * d[1],
                w * d[1] * d[1],
            ];
            let target = match b.value {
                BoundaryValue::Wall { .. } => &mut mv[b.p],
                BoundaryValue::Pressure { .. } => &mut mp[b.p],
            };
            for k in 0..4 {
                target[k] += dd[k];
            }
        }
        let stencil = links
            .link_ids
            .iter()
            .map(|&l| {
                let link = &links.links[l];
                StencilLink {
                    p: link.p,
                    n: link.n,
                    w: weight[l],
                    d: link.d,
                }
            })
            .collect();
        LsGradient {
            minv_velocity: mv.into_iter().map(invert).collect(),
            minv_pressure: mp.into_iter().map(invert).collect(),
            weight,
            boundary_weight,
            stencil,
        }
    }

    /// Velocity gradients `out[c][i][j] = du_i/dx_j`, walls at their velocity.
    pub fn velocity(&self, links: &Links, u: &[Point], out: &mut [[[f64; 2]; 2]]) {
        // Each cell gathers over its own links (in parallel, in a fixed order); both cells of a
        // link see the difference along d: (phi_n - phi_p) d from either side.
        out.par_iter_mut().enumerate().for_each(|(c, o)| {
            let mut acc = [[0.0; 2]; 2];
            for &l in links.links_of(c) {
                let link = &links.links[l];
                let w = self.weight[l];
                for i in 0..2 {
                    let du = w * (u[link.n][i] - u[link.p][i]);
                    acc[i][0] += du * link.d[0];
                    acc[i][1] += du * link.d[1];
                }
            }
            for &k in links.boundary_of(c) {
                let b = &links.boundary[k];
                if let BoundaryValue::Wall { velocity } = b.value {
                    let w = self.boundary_weight[k];
                    for i in 0..2 {
                        let du = w * (velocity[i] - u[c][i]);
                        acc[i][0] += du * b.d[0];
                        acc[i][1] += du * b.d[1];
                    }
                }
            }
            let m = &self.minv_velocity[c];
            o[0] = apply(m, acc[0]);
            o[1] = apply(m, acc[1]);
        });
    }

    /// Velocity and pressure gradients in one pass over the links (the same values, in the same
    /// summation order, as [`velocity`](Self::velocity) and [`pressure`](Self::pressure)).
    pub fn velocity_and_pressure(
        &self,
        links: &Links,
        u: &[Point],
        p: &[f64],
        out_u: &mut [[[f64; 2]; 2]],
        out_p: &mut [Point],
    ) {
        out_u
            .par_iter_mut()
            .zip(out_p.par_iter_mut())
            .enumerate()
            .for_each(|(c, (ou, op))| {
                let mut acc = [[0.0; 2]; 2];
                let mut acc_p = [0.0; 2];
                let range = links.link_offsets[c]..links.link_offsets[c + 1];
                for link in &self.stencil[range] {
                    let w = link.w;
                    let (lp, ln) = (link.p, link.n);
                    for i in 0..2 {
                        let du = w * (u[ln][i] - u[lp][i]);
                        acc[i][0] += du * link.d[0];
                        acc[i][1] += du * link.d[1];
                    }
                    let dp = w * (p[ln] - p[lp]);
                    acc_p[0] += dp * link.d[0];
                    acc_p[1] += dp * link.d[1];
                }
                for &k in links.boundary_of(c) {
                    let b = &links.boundary[k];
                    let w = self.boundary_weight[k];
                    match b.value {
                        BoundaryValue::Wall { velocity } => {
                            for i in 0..2 {
                                let du = w * (velocity[i] - u[c][i]);
                                acc[i][0] += du * b.d[0];
                                acc[i][1] += du * b.d[1];
                            }
                        }
                        BoundaryValue::Pressure { pressure } => {
                            let dp = w * (pressure - p[c]);
                            acc_p[0] += dp * b.d[0];
                            acc_p[1] += dp * b.d[1];
                        }
                    }
                }
                let m = &self.minv_velocity[c];
                ou[0] = apply(m, acc[0]);
                ou[1] = apply(m, acc[1]);
                *op = apply(&self.minv_pressure[c], acc_p);
            });
    }

    /// Pressure gradients, open boundaries at their pressure.
    pub fn pressure(&self, links: &Links, p: &[f64], out: &mut [Point]) {
        out.par_iter_mut().enumerate().for_each(|(c, o)| {
            let mut acc = [0.0; 2];
            for &l in links.links_of(c) {
                let link = &links.links[l];
                let dp = self.weight[l] * (p[link.n] - p[link.p]);
                acc[0] += dp * link.d[0];
                acc[1] += dp * link.d[1];
            }
            for &k in links.boundary_of(c) {
                let b = &links.boundary[k];
                if let BoundaryValue::Pressure { pressure } = b.value {
                    let dp = self.boundary_weight[k] * (pressure - p[c]);
                    acc[0] += dp * b.d[0];
                    acc[1] += dp * b.d[1];
                }
            }
            *o = apply(&self.minv_pressure[c], acc);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ChannelGeometry, CouetteGeometry};

    /// The fused pass gives the separate passes' gradients bit for bit (on a skewed channel with
    /// walls and open boundaries, and on a Couette mesh with a sliding interface), and both are
    /// exact for linear fields.
    #[test]
    fn fused_gradients_match_the_separate_passes() {
        let channel = ChannelGeometry {
            n_x: 6,
            n_y: 8,
            skew: 0.3,
            ..Default::default()
        }
        .mesh()
        .unwrap();
        let couette = CouetteGeometry {
            n_radial_rotor: 3,
            n_radial_stator: 3,
            n_theta_rotor: 24,
            n_theta_stator: 30,
            ..Default::default()
        }
        .mesh()
        .unwrap();
        for (mesh, angle) in [(channel, 0.0), (couette, 0.07)] {
            let pose = mesh.pose(&vec![angle; mesh.zones.len()]);
            let links = Links::new(&mesh, &pose);
            let g = LsGradient::new(&links);
            let n = links.n_cells();
            // A rough field (linear plus a hash-like wiggle) and an exactly linear one.
            let rough: Vec<Point> = links
                .centroid
                .iter()
                .enumerate()
                .map(|(c, x)| {
                    [
                        x[0] + ((c * 7919) % 13) as f64,
                        x[1] - ((c * 104729) % 17) as f64,
                    ]
                })
                .collect();
            let p_rough: Vec<f64> = (0..n).map(|c| ((c * 31) % 11) as f64 - 3.0).collect();
            let mut gu = vec![[[0.0; 2]; 2]; n];
            let mut gp = vec![[0.0; 2]; n];
            let mut fu = gu.clone();
            let mut fp = gp.clone();
            g.velocity(&links, &rough, &mut gu);
            g.pressure(&links, &p_rough, &mut gp);
            g.velocity_and_pressure(&links, &rough, &p_rough, &mut fu, &mut fp);
            assert_eq!(gu, fu);
            assert_eq!(gp, fp);
            // p = 2 x - 3 y is linear, but the open boundaries hold p = 0: only cells without an
            // open boundary face see an exact gradient.
            let p_lin: Vec<f64> = links
                .centroid
                .iter()
                .map(|x| 2.0 * x[0] - 3.0 * x[1])
                .collect();
            g.velocity_and_pressure(&links, &rough, &p_lin, &mut fu, &mut fp);
            let scale = links.length_scale();
            let mut checked = 0;
            for (c, gc) in fp.iter().enumerate() {
                let open = links
                    .boundary_of(c)
                    .iter()
                    .any(|&k| matches!(links.boundary[k].value, BoundaryValue::Pressure { .. }));
                if !open {
                    checked += 1;
                    let e = (gc[0] - 2.0).abs() + (gc[1] + 3.0).abs();
                    assert!(e < 1e-9 / scale.min(1.0), "cell {c}: {gc:?}");
                }
            }
            assert!(checked > n / 2);
        }
    }
}
