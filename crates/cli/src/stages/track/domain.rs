//! The mixer's fluid region for the tracers: the chamber of a [`MixerGeometry`] minus its two
//! rotors at their angles at time t, as a [`track::tracer::Domain`].
//!
//! The geometry lives in `flow` and the tracers in `track`, which do not know each other; the
//! cli joins them here. The region is the analytic one the mesh generator discretises:
//!
//! ```text
//! chamber = { |x - c_L| < R_c } u { |x - c_R| < R_c } u { x_L < x < x_R, |y| < h },
//! x_L = -a + R_c cos(beta),  x_R = -x_L,  beta = asin(h / R_c),
//! rotor k at t = { |x - c_k| <= r(phi_k - tip_k - omega_k t) },  phi_k the polar angle about c_k,
//! fluid = chamber minus both rotors,
//! ```
//!
//! with `R_c` the lobe radius, `h` the ram/door distance, `r` the two-wing profile
//! ([`flow::geometry::RotorProfile::radius`]). The union is exact: each disk's part beyond its
//! junction abscissa lies inside the bridge strip `|y| < h`. The mesh's walls are the chords of
//! these curves, within `R dphi^2 / 8` of them (18 um for the lobes at resolution 1), far below
//! the near-wall cells; a tracer is held to the analytic region.
//!
//! The nearest wall point (for putting a tracer back) is found on each wall piece: the lobe
//! arcs and the ram and door segments in closed form, a rotor's curve by minimising the distance
//! over its polar angle near the point's own (a window of [`ROTOR_WINDOW`] rad either side,
//! golden-section refined): exact for points within a fraction of the local gap of the wall,
//! which is where integration error puts a tracer.

use std::f64::consts::{PI, TAU};

use flow::geometry::{MixerGeometry, RotorProfile};
use flow::FlowError;
use track::tracer::{BoundaryPoint, Domain};

/// Half-width of the polar-angle window searched for a rotor's nearest wall point, rad.
pub const ROTOR_WINDOW: f64 = 0.6;

/// Samples over the window before the golden-section refinement.
const WINDOW_SAMPLES: usize = 48;

/// Golden-section iterations: the bracket shrinks by 0.618 each, to about 1e-10 rad.
const GOLDEN_ITERATIONS: usize = 50;

/// The fluid of a twin-rotor mixer section at time t (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct MixerDomain {
    profile: RotorProfile,
    centres: [[f64; 2]; 2],
    /// Tip directions at t = 0, rad from +x.
    tips: [f64; 2],
    /// Angular velocities, rad/s, counter-clockwise positive.
    omegas: [f64; 2],
    /// Lobe radius `R_c`, m.
    lobe: f64,
    /// Ram and door distance from the centre line `h`, m.
    half_height: f64,
    /// Junction half-angle `beta = asin(h / R_c)`, rad.
    beta: f64,
    /// Right end of the bridge strip `x_R = a - R_c cos(beta)`, m (the left end is `-x_R`).
    bridge_end: f64,
}

/// A wall point candidate: squared distance, point, inward normal.
type Candidate = (f64, [f64; 2], [f64; 2]);

impl MixerDomain {
    /// The fluid of `geometry` (its rotors turning at [`MixerGeometry::omegas`] from their tip
    /// angles at t = 0).
    ///
    /// # Errors
    ///
    /// [`MixerGeometry::validate`]'s.
    pub fn new(geometry: &MixerGeometry) -> Result<Self, FlowError> {
        geometry.validate()?;
        let lobe = geometry.lobe_radius();
        let h = geometry.bridge_half_height;
        let beta = (h / lobe).asin();
        Ok(Self {
            profile: geometry.rotor,
            centres: geometry.centres(),
            tips: [geometry.left_tip_angle, geometry.right_tip_angle],
            omegas: geometry.omegas(),
            lobe,
            half_height: h,
            beta,
            bridge_end: 0.5 * geometry.centre_distance - lobe * beta.cos(),
        })
    }

    /// Whether `p` is inside the chamber walls (rotors not removed).
    pub fn in_chamber(&self, p: [f64; 2]) -> bool {
        let r2 = self.lobe * self.lobe;
        self.centres.iter().any(|c| dist2(p, *c) < r2)
            || (p[1].abs() < self.half_height && p[0].abs() < self.bridge_end)
    }

    /// Whether `p` is in rotor `k`'s body (its wall included) at time `t`.
    pub fn in_rotor(&self, k: usize, p: [f64; 2], t: f64) -> bool {
        let c = self.centres[k];
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        let r2 = dx * dx + dy * dy;
        if r2 > self.profile.tip_radius * self.profile.tip_radius {
            return false;
        }
        if r2 <= self.profile.root_radius * self.profile.root_radius {
            return true;
        }
        let r = self.profile.radius(dy.atan2(dx) - self.rotor_angle(k, t));
        r2 <= r * r
    }

    /// The fluid area, m^2: the chamber's (two disk segments and the bridge rectangle) minus
    /// twice the rotor section's ([`RotorProfile::area`]).
    pub fn area(&self) -> f64 {
        let (rc, h, b) = (self.lobe, self.half_height, self.beta);
        let d = rc * b.cos();
        let lobes = 2.0 * (PI * rc * rc - (rc * rc * b - d * h));
        lobes + 2.0 * h * 2.0 * self.bridge_end - 2.0 * self.profile.area()
    }

    /// The walls at time `t` as closed polylines (chamber, then each rotor), `n` points per
    /// curve, for drawing.
    pub fn outline(&self, t: f64, n: usize) -> Vec<Vec<[f64; 2]>> {
        let (h, x_r, b) = (self.half_height, self.bridge_end, self.beta);
        let arc = |c: [f64; 2], a0: f64, a1: f64| {
            (0..=n).map(move |i| {
                let a = a0 + (a1 - a0) * i as f64 / n as f64;
                [c[0] + self.lobe * a.cos(), c[1] + self.lobe * a.sin()]
            })
        };
        // Counter-clockwise: right lobe from its bottom junction round to its top one, the ram,
        // the left lobe from its top junction round to its bottom one, the door.
        let mut chamber: Vec<[f64; 2]> = arc(self.centres[1], -PI + b, PI - b).collect();
        chamber.extend(arc(self.centres[0], b, TAU - b));
        chamber.push([x_r, -h]);
        let mut lines = vec![chamber];
        for k in 0..2 {
            let (c, a) = (self.centres[k], self.rotor_angle(k, t));
            lines.push(
                (0..=n)
                    .map(|i| {
                        let th = TAU * i as f64 / n as f64;
                        let r = self.profile.radius(th);
                        [c[0] + r * (th + a).cos(), c[1] + r * (th + a).sin()]
                    })
                    .collect(),
            );
        }
        lines
    }

    /// Rotor `k`'s tip direction at time `t`, rad.
    fn rotor_angle(&self, k: usize, t: f64) -> f64 {
        self.tips[k] + self.omegas[k] * t
    }

    /// The nearest point of the chamber walls (lobe arcs, ram, door) to `p`.
    fn chamber_nearest(&self, p: [f64; 2]) -> Candidate {
        let (h, x_r) = (self.half_height, self.bridge_end);
        let mut best = (f64::INFINITY, p, [0.0, 0.0]);
        let mut consider = |c: Candidate| {
            if c.0 < best.0 {
                best = c;
            }
        };
        // Lobe arcs: the left one excludes |phi| < beta (facing the bridge), the right one
        // |phi - pi| < beta.
        for (k, facing) in [(0, 0.0), (1, PI)] {
            let c = self.centres[k];
            let phi = (p[1] - c[1]).atan2(p[0] - c[0]);
            let off = wrap(phi - facing);
            if off.abs() < self.beta {
                let phi = facing + self.beta.copysign(off);
                let q = [c[0] + self.lobe * phi.cos(), c[1] + self.lobe * phi.sin()];
                consider(self.corner(p, q));
            } else {
                let e = [phi.cos(), phi.sin()];
                let q = [c[0] + self.lobe * e[0], c[1] + self.lobe * e[1]];
                consider((dist2(p, q), q, [-e[0], -e[1]]));
            }
        }
        // Ram (y = h, normal down) and door (y = -h, normal up).
        for (y, ny) in [(h, -1.0), (-h, 1.0)] {
            if p[0].abs() <= x_r {
                let q = [p[0], y];
                consider((dist2(p, q), q, [0.0, ny]));
            } else {
                consider(self.corner(p, [x_r.copysign(p[0]), y]));
            }
        }
        best
    }

    /// A lobe/ram or lobe/door junction `q` as the wall point of `p`: its normal, which the
    /// corner does not define, is the direction from `p` to it when `p` is outside the chamber
    /// and from it to `p` inside, so that it always points into the fluid.
    fn corner(&self, p: [f64; 2], q: [f64; 2]) -> Candidate {
        let d2 = dist2(p, q);
        let d = d2.sqrt();
        if d == 0.0 {
            // On the corner itself: along the bisector, towards the centre line.
            return (0.0, q, [0.0, -q[1].signum()]);
        }
        let sign = if self.in_chamber(p) { -1.0 } else { 1.0 };
        (d2, q, [sign * (q[0] - p[0]) / d, sign * (q[1] - p[1]) / d])
    }

    /// The nearest point of rotor `k`'s wall to `p` at time `t`, searched within
    /// [`ROTOR_WINDOW`] of `p`'s polar angle; the normal points out of the rotor.
    fn rotor_nearest(&self, k: usize, p: [f64; 2], t: f64) -> Candidate {
        let c = self.centres[k];
        let angle = self.rotor_angle(k, t);
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        // In the rotor frame: the tip direction along +x.
        let (s, co) = angle.sin_cos();
        let q = [co * dx + s * dy, -s * dx + co * dy];
        let curve = |theta: f64| {
            let r = self.profile.radius(theta);
            [r * theta.cos(), r * theta.sin()]
        };
        let f = |theta: f64| dist2(curve(theta), q);
        let phi = q[1].atan2(q[0]);
        let step = 2.0 * ROTOR_WINDOW / WINDOW_SAMPLES as f64;
        let best = (0..=WINDOW_SAMPLES)
            .map(|i| phi - ROTOR_WINDOW + step * i as f64)
            .min_by(|&a, &b| f(a).total_cmp(&f(b)))
            .expect("samples");
        let theta = golden_minimum(f, best - step, best + step);
        let b = curve(theta);
        // Tangent dC/dtheta (slope of r by a central difference), outward normal (T_y, -T_x).
        let eps = 1e-7;
        let dr =
            (self.profile.radius(theta + eps) - self.profile.radius(theta - eps)) / (2.0 * eps);
        let r = self.profile.radius(theta);
        let tangent = [
            dr * theta.cos() - r * theta.sin(),
            dr * theta.sin() + r * theta.cos(),
        ];
        let len = tangent[0].hypot(tangent[1]);
        let n = [tangent[1] / len, -tangent[0] / len];
        // Back to the absolute frame.
        let point = [c[0] + co * b[0] - s * b[1], c[1] + s * b[0] + co * b[1]];
        let normal = [co * n[0] - s * n[1], s * n[0] + co * n[1]];
        (dist2(p, point), point, normal)
    }
}

impl Domain for MixerDomain {
    fn contains(&self, p: [f64; 2], t: f64) -> bool {
        self.in_chamber(p) && !(0..2).any(|k| self.in_rotor(k, p, t))
    }

    /// Inside rotor k: the nearest point of its wall (every path out of the rotor crosses it);
    /// outside the chamber: of the chamber walls; otherwise of every wall. The normal is the
    /// wall's, into the fluid; at a lobe/ram junction, the direction between the point and the
    /// corner.
    fn nearest_boundary(&self, p: [f64; 2], t: f64) -> BoundaryPoint {
        let rotor = (0..2).find(|&k| self.in_rotor(k, p, t));
        let (_, point, normal) = match rotor {
            Some(k) => self.rotor_nearest(k, p, t),
            None if !self.in_chamber(p) => self.chamber_nearest(p),
            None => [
                self.chamber_nearest(p),
                self.rotor_nearest(0, p, t),
                self.rotor_nearest(1, p, t),
            ]
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("three candidates"),
        };
        BoundaryPoint { point, normal }
    }

    fn bounds(&self) -> [[f64; 2]; 2] {
        let x = self.centres[1][0] + self.lobe;
        [[-x, -self.lobe], [x, self.lobe]]
    }
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    dx * dx + dy * dy
}

/// `angle` wrapped into `(-pi, pi]`.
fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a > PI {
        a - TAU
    } else {
        a
    }
}

/// The minimum of a unimodal `f` on `[a, b]` by golden-section search.
fn golden_minimum(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..GOLDEN_ITERATIONS {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use track::field::{FlowSample, VelocityField};
    use track::tracer::{TracerParams, Tracers};
    use track::TrackError;

    fn domain() -> (MixerGeometry, MixerDomain) {
        let g = MixerGeometry::default();
        let d = MixerDomain::new(&g).unwrap();
        (g, d)
    }

    /// The analytic fluid area against a midpoint count and against the mesh's cell areas; the
    /// mesh's cell centroids lie in the fluid at the mesh's own rotor angles, at t = 0 and later.
    #[test]
    fn fluid_matches_area_and_mesh() {
        let (g, d) = domain();
        let [lo, hi] = d.bounds();
        let (nx, ny) = (1600, 800);
        let (hx, hy) = ((hi[0] - lo[0]) / nx as f64, (hi[1] - lo[1]) / ny as f64);
        let inside = (0..nx * ny)
            .filter(|i| {
                let p = [
                    lo[0] + (i % nx) as f64 * hx + 0.5 * hx,
                    lo[1] + (i / nx) as f64 * hy + 0.5 * hy,
                ];
                d.contains(p, 0.0)
            })
            .count();
        let counted = inside as f64 * hx * hy;
        let mesh = g.mesh().unwrap();
        for t in [0.0, 0.137] {
            let angles: Vec<f64> = mesh.zones.iter().map(|z| z.omega * t).collect();
            let pose = mesh.pose(&angles);
            let meshed: f64 = pose.cell_volume.iter().sum();
            let area = d.area();
            println!("t = {t}: fluid area {area:.6} m^2, counted {counted:.6}, mesh {meshed:.6}");
            assert!((counted - area).abs() < 2e-3 * area, "{counted} vs {area}");
            // The mesh's walls are chords of the analytic curves (less chamber, less rotor).
            assert!((area - meshed).abs() < 1e-4 * area, "{meshed} vs {area}");
            let outside = pose
                .cell_centroid
                .iter()
                .filter(|&&c| !d.contains(c, t))
                .count();
            assert_eq!(outside, 0, "t = {t}: cell centroids outside the fluid");
        }
        // The rotors turn: a point at the left tip at t = 0 is in the fluid a quarter turn later.
        let tip = [-0.43 + 0.36, 0.0];
        assert!(!d.contains(tip, 0.0) && d.in_rotor(0, tip, 0.0));
        let quarter = 0.5 * PI / g.rotor_speed;
        assert!(d.contains(tip, quarter));
    }

    /// Points a small distance `delta` outside the fluid along a wall's outward normal come back
    /// to that wall point, with the inward normal, and the put-back point is in the fluid.
    #[test]
    fn nearest_wall_points_are_found() {
        let (g, d) = domain();
        let mut checked = 0;
        for t in [0.0, 0.21, 0.77] {
            // Rotor walls: the wall point at polar angle theta from the tips, the normal from the
            // profile's slope (computed here independently, by a wider difference).
            for k in 0..2 {
                for i in 0..90 {
                    let theta = i as f64 * TAU / 90.0 + 0.013;
                    let r = |th: f64| g.rotor.radius(th);
                    let h = 1e-5;
                    let dr = (r(theta + h) - r(theta - h)) / (2.0 * h);
                    let a = d.rotor_angle(k, t);
                    let phi = theta + a;
                    let c = d.centres[k];
                    let w = [c[0] + r(theta) * phi.cos(), c[1] + r(theta) * phi.sin()];
                    let tan = [
                        dr * phi.cos() - r(theta) * phi.sin(),
                        dr * phi.sin() + r(theta) * phi.cos(),
                    ];
                    let l = tan[0].hypot(tan[1]);
                    let n = [tan[1] / l, -tan[0] / l];
                    for delta in [1e-6, 1e-4, 2e-3] {
                        let p = [w[0] - delta * n[0], w[1] - delta * n[1]];
                        assert!(!d.contains(p, t), "inside the rotor");
                        let b = d.nearest_boundary(p, t);
                        let err = dist2(b.point, w).sqrt();
                        assert!(err < 1e-8, "rotor {k} theta {theta} delta {delta}: {err}");
                        assert!((b.normal[0] - n[0]).abs() + (b.normal[1] - n[1]).abs() < 1e-5);
                        let q = [
                            b.point[0] + 1e-6 * b.normal[0],
                            b.point[1] + 1e-6 * b.normal[1],
                        ];
                        assert!(d.contains(q, t));
                        checked += 1;
                    }
                }
            }
        }
        // Chamber walls: the far side of the left lobe, the ram, the door, and a junction.
        let c = d.centres[0];
        let rc = d.lobe;
        for phi in [PI, 0.5 * PI, -2.0] {
            let e: [f64; 2] = [phi.cos(), phi.sin()];
            let w = [c[0] + rc * e[0], c[1] + rc * e[1]];
            let p = [w[0] + 1e-3 * e[0], w[1] + 1e-3 * e[1]];
            let b = d.nearest_boundary(p, 0.0);
            assert!(dist2(b.point, w).sqrt() < 1e-12 && dist2(b.normal, [-e[0], -e[1]]) < 1e-20);
        }
        let b = d.nearest_boundary([0.01, d.half_height + 1e-4], 0.0);
        assert_eq!((b.point, b.normal), ([0.01, d.half_height], [0.0, -1.0]));
        let b = d.nearest_boundary([-0.02, -d.half_height - 1e-4], 0.0);
        assert_eq!((b.point, b.normal), ([-0.02, -d.half_height], [0.0, 1.0]));
        // Above a junction, outside both the lobe and the ram: the exterior there is a wedge
        // under 180 degrees, so the nearest wall point is on the nearer of the two walls (never
        // the corner), and the put-back point is in the fluid.
        let j = [-d.bridge_end, d.half_height];
        for offset in [[2e-4, 1e-3], [3e-3, 1e-4], [-1e-4, 5e-4]] {
            let p = [j[0] + offset[0], j[1] + offset[1]];
            assert!(!d.contains(p, 0.0));
            let b = d.nearest_boundary(p, 0.0);
            let to_lobe = dist2(p, c).sqrt() - rc;
            let to_ram = if p[0] >= j[0] {
                p[1] - d.half_height
            } else {
                dist2(p, j).sqrt()
            };
            let expected = if to_lobe > 0.0 {
                to_lobe.min(to_ram)
            } else {
                to_ram
            };
            let got = dist2(p, b.point).sqrt();
            assert!(
                (got - expected).abs() < 1e-12,
                "{offset:?}: {got} vs {expected}"
            );
            let q = [
                b.point[0] + 1e-6 * b.normal[0],
                b.point[1] + 1e-6 * b.normal[1],
            ];
            assert!(d.contains(q, 0.0), "{offset:?}");
        }
        println!("{checked} rotor wall points recovered");
    }

    /// Flow turning with each rotor about its centre in its own lobe (and none in the bridge): an
    /// explicit Euler step spirals outwards into the chamber wall and the rotor tips sweep into
    /// tracers, so tracers must be put back; every put-back is counted and no tracer is ever
    /// outside the fluid.
    struct LobeRotation(MixerDomain);

    impl VelocityField for LobeRotation {
        fn sample(&self, p: [f64; 2], _: f64) -> Result<FlowSample, TrackError> {
            let k = usize::from(p[0] > 0.0);
            let c = self.0.centres[k];
            let w = self.0.omegas[k];
            Ok(FlowSample {
                velocity: [-w * (p[1] - c[1]), w * (p[0] - c[0])],
                gradient: [[0.0, -w], [w, 0.0]],
                viscosity: 1.0,
            })
        }
    }

    #[test]
    fn tracers_in_the_mixer_are_put_back_and_counted() {
        let (_, d) = domain();
        let mut tracers = Tracers::seed(&d, 400, 0.0, 11).unwrap();
        let field = LobeRotation(d.clone());
        let params = TracerParams::default();
        let dt = 0.02; // 3.6 degrees of rotor turn per step
        let mut counted = 0;
        for n in 0..50 {
            let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
            let (_, info) = tracers.advance(&field, &d, t0, t1, &params).unwrap();
            counted += info.projected as u64;
            let out = tracers
                .positions()
                .iter()
                .filter(|&&p| !d.contains(p, t1))
                .count();
            assert_eq!(out, 0, "step {n}: tracers outside the fluid");
        }
        println!("{counted} put-backs over 50 steps of 400 tracers");
        assert_eq!(counted, tracers.total_projections());
        assert!(counted > 0, "the Euler spiral must reach the walls");
    }
}
