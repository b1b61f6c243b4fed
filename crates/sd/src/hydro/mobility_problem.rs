//! The mobility problem in physical units: given sphere positions, radius `a`, viscosity `mu`,
//! external forces and torques and an imposed linear flow, the sphere velocities, angular
//! velocities and stresslets.
//!
//! The imposed flow is `u_inf(x) = grad_u . x` about the origin, with `grad_u[i][j] = du_i/dx_j`
//! (any linear flow: simple shear, planar elongation, a gradient recorded by the tracker); it
//! must be traceless (incompressible). Its strain rate is `E = (grad_u + grad_u^T)/2` and its
//! angular velocity `Omega_inf_i = (1/2) eps_ijk du_k/dx_j`.
//!
//! Units. The engine ([`super::grand_resistance`]) works with lengths in radii and the viscosity
//! set to one, so that the matrix entries are of order one (in SI a force of 1e-8 N on a 100 nm
//! sphere and lengths of 1e-7 m give matrices spread over twenty decades). Time stays in
//! seconds: with `F^ = F / (mu a^2)`, `T^ = T / (mu a^3)` and `x^ = x / a`, the engine returns
//! velocities in radii per second, angular velocities in 1/s and stresslets in units of
//! `mu a^3 / s`, converted back here.
//!
//! Conventions. Forces and torques are the external (non-hydrodynamic) ones acting on each
//! sphere; inertia is neglected, so the hydrodynamic force balances them. The stresslet is the
//! hydrodynamic one exerted by the fluid on the sphere (Batchelor 1970), `S = (20/3) pi mu a^3 E`
//! for an isolated force-free sphere, symmetric and traceless: the particle contribution to the
//! suspension stress is `n <S>`. Velocities are absolute (the imposed flow included).

use super::grand_resistance::{GrandResistance, HydroParams, UpdateInfo};
use super::strain_basis::{from_components, to_components};
use crate::error::{check_finite_vectors, SdError};

/// Relative size of the trace of `grad_u` accepted as incompressible.
pub const TRACE_TOLERANCE: f64 = 1e-10;

/// Velocities, angular velocities and stresslets of the spheres (SI).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MobilitySolution {
    /// Absolute translational velocities, m/s.
    pub velocities: Vec<[f64; 3]>,
    /// Absolute angular velocities, rad/s.
    pub angular_velocities: Vec<[f64; 3]>,
    /// Hydrodynamic stresslets on the spheres, N m (symmetric, traceless).
    pub stresslets: Vec<[[f64; 3]; 3]>,
}

/// Strain components and angular velocity of a velocity gradient, after checking it.
pub(crate) fn decompose_gradient(grad_u: &[[f64; 3]; 3]) -> Result<([f64; 5], [f64; 3]), SdError> {
    for (i, row) in grad_u.iter().enumerate() {
        for (j, &g) in row.iter().enumerate() {
            if !g.is_finite() {
                return Err(SdError::NotFinite {
                    name: format!("grad_u[{i}][{j}]"),
                    value: g,
                });
            }
        }
    }
    let trace = grad_u[0][0] + grad_u[1][1] + grad_u[2][2];
    let norm = grad_u.iter().flatten().map(|g| g * g).sum::<f64>().sqrt();
    if trace.abs() > TRACE_TOLERANCE * norm {
        return Err(SdError::NotTraceless { trace, norm });
    }
    let mut e = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            e[i][j] = 0.5 * (grad_u[i][j] + grad_u[j][i]);
        }
    }
    // Omega_inf = (1/2) curl u_inf: (1/2)(du_z/dy - du_y/dz, du_x/dz - du_z/dx, du_y/dx - du_x/dy).
    let omega = [
        0.5 * (grad_u[2][1] - grad_u[1][2]),
        0.5 * (grad_u[0][2] - grad_u[2][0]),
        0.5 * (grad_u[1][0] - grad_u[0][1]),
    ];
    Ok((to_components(&e), omega))
}

/// A reusable Stokesian-dynamics system of `N` equal spheres: the DEM keeps one per agglomerate,
/// moves it every time step with [`StokesianSystem::set_positions`] (refreshing the far field
/// only every few steps) and solves with [`StokesianSystem::solve_into`]; nothing is allocated
/// after construction.
pub struct StokesianSystem {
    radius: f64,
    viscosity: f64,
    engine: GrandResistance,
    /// Positions in radii (the last ones set).
    scaled: Vec<[f64; 3]>,
    ft: Vec<f64>,
    x: Vec<f64>,
    s: Vec<f64>,
    has_positions: bool,
}

impl StokesianSystem {
    /// `n` spheres of radius `radius` (m) in a fluid of viscosity `viscosity` (Pa s).
    pub fn new(
        n: usize,
        radius: f64,
        viscosity: f64,
        params: HydroParams,
    ) -> Result<Self, SdError> {
        if !radius.is_finite() || radius <= 0.0 {
            return Err(SdError::invalid(
                "radius",
                format!("must be positive and finite, got {radius}"),
            ));
        }
        if !viscosity.is_finite() || viscosity <= 0.0 {
            return Err(SdError::invalid(
                "viscosity",
                format!("must be positive and finite, got {viscosity}"),
            ));
        }
        Ok(Self {
            radius,
            viscosity,
            engine: GrandResistance::new(n, params)?,
            scaled: vec![[0.0; 3]; n],
            ft: vec![0.0; 6 * n],
            x: vec![0.0; 6 * n],
            s: vec![0.0; 5 * n],
            has_positions: false,
        })
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.engine.len()
    }

    /// Always false: there is at least one sphere.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The engine, in units of the radius and viscosity.
    pub fn engine(&self) -> &GrandResistance {
        &self.engine
    }

    /// Moves the spheres to `positions` (m). Recomputes the far-field part of the resistance
    /// if `refresh_far_field` (always on the first call), and the lubrication part every time.
    pub fn set_positions(
        &mut self,
        positions: &[[f64; 3]],
        refresh_far_field: bool,
    ) -> Result<UpdateInfo, SdError> {
        if positions.len() != self.len() {
            return Err(SdError::LengthMismatch {
                name: "positions",
                got: positions.len(),
                expected: self.len(),
            });
        }
        check_finite_vectors("positions", positions)?;
        for (dst, p) in self.scaled.iter_mut().zip(positions) {
            *dst = [p[0] / self.radius, p[1] / self.radius, p[2] / self.radius];
        }
        let refresh = refresh_far_field || !self.has_positions;
        let info = self
            .engine
            .update(&self.scaled, refresh)
            .map_err(|e| e.with_radius(self.radius))?;
        self.has_positions = true;
        Ok(info)
    }

    /// Solves for the motion under external `forces` (N), `torques` (N m) and the imposed
    /// gradient `grad_u` (1/s) at the positions last set.
    pub fn solve(
        &mut self,
        forces: &[[f64; 3]],
        torques: &[[f64; 3]],
        grad_u: &[[f64; 3]; 3],
    ) -> Result<MobilitySolution, SdError> {
        let mut out = MobilitySolution::default();
        self.solve_into(forces, torques, grad_u, true, &mut out)?;
        Ok(out)
    }

    /// As [`StokesianSystem::solve`], into `out` (resized as needed); the stresslets are
    /// computed only if `with_stresslets` (they cost one more `5N x 6N` product).
    pub fn solve_into(
        &mut self,
        forces: &[[f64; 3]],
        torques: &[[f64; 3]],
        grad_u: &[[f64; 3]; 3],
        with_stresslets: bool,
        out: &mut MobilitySolution,
    ) -> Result<(), SdError> {
        let n = self.len();
        if !self.has_positions {
            return Err(SdError::invalid(
                "positions",
                "set_positions must run before solve",
            ));
        }
        for (name, v) in [("forces", forces), ("torques", torques)] {
            if v.len() != n {
                return Err(SdError::LengthMismatch {
                    name,
                    got: v.len(),
                    expected: n,
                });
            }
            check_finite_vectors(name, v)?;
        }
        let (e, omega_inf) = decompose_gradient(grad_u)?;
        let (a, mu) = (self.radius, self.viscosity);
        let f_scale = 1.0 / (mu * a * a);
        let t_scale = 1.0 / (mu * a * a * a);
        for alpha in 0..n {
            for c in 0..3 {
                self.ft[6 * alpha + c] = forces[alpha][c] * f_scale;
                self.ft[6 * alpha + 3 + c] = torques[alpha][c] * t_scale;
            }
        }
        self.engine.solve(
            &self.ft,
            &e,
            &mut self.x,
            if with_stresslets {
                Some(&mut self.s)
            } else {
                None
            },
        )?;
        out.velocities.resize(n, [0.0; 3]);
        out.angular_velocities.resize(n, [0.0; 3]);
        let g = grad_u;
        for alpha in 0..n {
            let xa = self.scaled[alpha];
            for c in 0..3 {
                // U_inf in radii per second: grad_u . x^.
                let u_inf = g[c][0] * xa[0] + g[c][1] * xa[1] + g[c][2] * xa[2];
                out.velocities[alpha][c] = a * (u_inf + self.x[6 * alpha + c]);
                out.angular_velocities[alpha][c] = omega_inf[c] + self.x[6 * alpha + 3 + c];
            }
        }
        if with_stresslets {
            out.stresslets.resize(n, [[0.0; 3]; 3]);
            let s_scale = mu * a * a * a;
            for alpha in 0..n {
                let mut comp = [0.0; 5];
                comp.copy_from_slice(&self.s[5 * alpha..5 * alpha + 5]);
                let t = from_components(&comp);
                for (dst, row) in out.stresslets[alpha].iter_mut().zip(&t) {
                    for (d, v) in dst.iter_mut().zip(row) {
                        *d = s_scale * v;
                    }
                }
            }
        } else {
            out.stresslets.clear();
        }
        Ok(())
    }
}

/// One-shot mobility problem: builds the system at `positions` (m), solves, returns the motion.
///
/// `radius` in m, `viscosity` in Pa s, `forces` in N, `torques` in N m, `grad_u` in 1/s
/// (`u_inf = grad_u . x` about the origin). Any consistent units work: with `radius = 1` and
/// `viscosity = 1` the positions are in radii and the forces in `mu a^2 / s`. See the module
/// documentation for conventions.
pub fn solve_mobility(
    positions: &[[f64; 3]],
    radius: f64,
    viscosity: f64,
    forces: &[[f64; 3]],
    torques: &[[f64; 3]],
    grad_u: &[[f64; 3]; 3],
    params: HydroParams,
) -> Result<MobilitySolution, SdError> {
    let mut system = StokesianSystem::new(positions.len(), radius, viscosity, params)?;
    system.set_positions(positions, true)?;
    system.solve(forces, torques, grad_u)
}

#[cfg(test)]
pub(crate) mod tests;
