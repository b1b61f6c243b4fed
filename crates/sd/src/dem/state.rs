//! The state of a DEM run (positions, bonds, loads, the hydrodynamic engine) and one time step.

use super::neighbours::CellList;
use super::params::DemParams;
use crate::aggregate::radius_of_gyration;
use crate::contact::{fragments, update, Bond, ContactModel, PairKinematics};
use crate::error::SdError;
use crate::hydro::mobility_problem::decompose_gradient;
use crate::hydro::GrandResistance;

/// What one step did to the bonds.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StepCounts {
    pub formed: usize,
    pub broken: usize,
    pub slips: u64,
}

/// Positions (units of `a`), bonds, the loads at the present positions and the engine.
pub(crate) struct DemState {
    n: usize,
    /// Radius, m.
    a: f64,
    /// Viscosity, Pa s.
    mu: f64,
    dt: f64,
    model: ContactModel,
    max_overlap: f64,
    pub x: Vec<[f64; 3]>,
    pub bonds: Vec<Bond>,
    /// `bonded[i * n + j]` for `i < j`.
    bonded: Vec<bool>,
    /// External (interparticle) force and torque on every sphere, scaled: `F/(mu a^2)`,
    /// `T/(mu a^3)` (1/s), ordered as the engine's rigid-body unknowns.
    ft: Vec<f64>,
    /// `U - U_inf`, `Omega - Omega_inf` of the last solve (radii per second, 1/s).
    rel: Vec<f64>,
    /// Absolute velocities (radii per second) and angular velocities (1/s) of the last solve.
    u: Vec<[f64; 3]>,
    w: Vec<[f64; 3]>,
    engine: GrandResistance,
    cells: CellList,
    steps: usize,
    far_field_refresh: usize,
    solve_tolerance: f64,
    /// Full refreshes, on schedule and after a conjugate-gradient solve that did not converge.
    pub far_field_refreshes: usize,
}

fn dist2(p: &[f64; 3], q: &[f64; 3]) -> f64 {
    (q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2) + (q[2] - p[2]).powi(2)
}

impl DemState {
    /// Checks the input, centres it on its centre of mass, bonds the touching pairs and
    /// computes the loads at the start.
    pub fn new(positions_in_a: &[[f64; 3]], params: &DemParams) -> Result<Self, SdError> {
        params.validate()?;
        let n = positions_in_a.len();
        if n < 2 {
            return Err(SdError::invalid(
                "positions",
                format!("needs at least two spheres, got {n}"),
            ));
        }
        crate::error::check_finite_vectors("positions", positions_in_a)?;
        let model = params.contact.resolve()?;
        let a = model.radius();
        let c = crate::aggregate::centre_of_mass(positions_in_a);
        let x: Vec<[f64; 3]> = positions_in_a
            .iter()
            .map(|p| [p[0] - c[0], p[1] - c[1], p[2] - c[2]])
            .collect();
        let mut bonded = vec![false; n * n];
        let mut bonds = Vec::new();
        let tol = params.initial_contact_gap;
        for i in 0..n {
            for j in i + 1..n {
                let gap = dist2(&x[i], &x[j]).sqrt() - 2.0;
                if gap < -tol {
                    return Err(SdError::Overlap {
                        i,
                        j,
                        gap_over_a: gap,
                        radius: Some(a),
                    });
                }
                if gap <= tol {
                    bonds.push(Bond::new(i, j, x[i].map(|v| v * a), x[j].map(|v| v * a))?);
                    bonded[i * n + j] = true;
                }
            }
        }
        // Pair search reach, centre distance over a: contact plus the van der Waals cutoff.
        let reach = 2.0 + model.vdw().cutoff() / a;
        let mut state = Self {
            n,
            a,
            mu: params.viscosity,
            dt: params.dt,
            model,
            max_overlap: params.max_overlap,
            x,
            bonds,
            bonded,
            ft: vec![0.0; 6 * n],
            rel: vec![0.0; 6 * n],
            u: vec![[0.0; 3]; n],
            w: vec![[0.0; 3]; n],
            engine: GrandResistance::new(n, params.hydro())?,
            cells: CellList::new(reach),
            steps: 0,
            far_field_refresh: params.far_field_refresh,
            solve_tolerance: params.solve_tolerance,
            far_field_refreshes: 0,
        };
        state.contact_loads(false)?;
        Ok(state)
    }

    pub fn len(&self) -> usize {
        self.n
    }

    fn diverged(&self, message: String) -> SdError {
        SdError::Diverged {
            step: self.steps,
            time: self.steps as f64 * self.dt,
            message,
        }
    }

    fn add_loads(&mut self, i: usize, j: usize, f_i: [f64; 3], t_i: [f64; 3], t_j: [f64; 3]) {
        let fs = 1.0 / (self.mu * self.a * self.a);
        let ts = fs / self.a;
        for c in 0..3 {
            self.ft[6 * i + c] += f_i[c] * fs;
            self.ft[6 * j + c] -= f_i[c] * fs;
            self.ft[6 * i + 3 + c] += t_i[c] * ts;
            self.ft[6 * j + 3 + c] += t_j[c] * ts;
        }
    }

    fn kinematics(&self, i: usize, j: usize) -> PairKinematics {
        let a = self.a;
        PairKinematics {
            x_i: self.x[i].map(|v| v * a),
            x_j: self.x[j].map(|v| v * a),
            u_i: self.u[i].map(|v| v * a),
            u_j: self.u[j].map(|v| v * a),
            omega_i: self.w[i],
            omega_j: self.w[j],
        }
    }

    /// The interparticle loads at the present positions, into `ft`. With `advance`, the bonds
    /// are first updated over the last step (pull-off, springs advanced with the last
    /// velocities); without, they are evaluated as they are (the start). Then unbonded pairs
    /// that touch form bonds and the others within the cutoff attract by van der Waals.
    fn contact_loads(&mut self, advance: bool) -> Result<StepCounts, SdError> {
        let mut counts = StepCounts::default();
        self.ft.iter_mut().for_each(|v| *v = 0.0);
        let n = self.n;
        let mut bonds = std::mem::take(&mut self.bonds);
        let mut k = 0;
        while k < bonds.len() {
            let (i, j) = (bonds[k].i, bonds[k].j);
            let kin = self.kinematics(i, j);
            let loads = if advance {
                let r = update(&mut bonds[k], &kin, self.dt, &self.model)?;
                counts.slips += r.slip.any() as u64;
                if r.overlap > self.max_overlap * self.a {
                    self.bonds = bonds;
                    return Err(self.diverged(format!(
                        "spheres {i} and {j} overlap by {:.3e} radii, beyond max_overlap = {}",
                        r.overlap / self.a,
                        self.max_overlap
                    )));
                }
                (!r.broken).then_some(r.loads)
            } else {
                bonds[k].loads(&kin, &self.model)?.map(|(l, _)| l)
            };
            match loads {
                Some(l) => {
                    self.add_loads(i, j, l.force_i, l.torque_i, l.torque_j);
                    k += 1;
                }
                None => {
                    self.bonded[i * n + j] = false;
                    bonds.swap_remove(k);
                    counts.broken += 1;
                }
            }
        }
        // New contacts and van der Waals among the unbonded pairs within reach.
        let mut pairs = Vec::new();
        let bonded = &self.bonded;
        self.cells.for_each_pair(&self.x, |i, j| {
            if !bonded[i * n + j] {
                pairs.push((i, j));
            }
        });
        let tol = self.model.contact_tolerance() / self.a;
        for (i, j) in pairs {
            let gap = dist2(&self.x[i], &self.x[j]).sqrt() - 2.0;
            let kin = self.kinematics(i, j);
            if gap <= tol {
                let bond = Bond::new(i, j, kin.x_i, kin.x_j)?;
                if let Some((l, _)) = bond.loads(&kin, &self.model)? {
                    self.add_loads(i, j, l.force_i, l.torque_i, l.torque_j);
                    bonds.push(bond);
                    self.bonded[i * n + j] = true;
                    counts.formed += 1;
                }
            } else {
                let f = self.model.vdw().pair_force(kin.x_i, kin.x_j)?;
                self.add_loads(i, j, f, [0.0; 3], [0.0; 3]);
            }
        }
        // A deterministic bond order whatever the order of detection.
        bonds.sort_unstable_by_key(|b| (b.i, b.j));
        self.bonds = bonds;
        Ok(counts)
    }

    /// The engine at the present positions: a full refresh (far field, lubrication,
    /// factorisation) or the rotating-frame update between refreshes.
    fn update_engine(&mut self, refresh: bool) -> Result<(), SdError> {
        let r = if refresh {
            self.engine.update(&self.x, true)
        } else {
            self.engine.follow(&self.x, self.solve_tolerance)
        };
        match r {
            Ok(_) => {
                self.far_field_refreshes += refresh as usize;
                Ok(())
            }
            Err(SdError::Overlap {
                i, j, gap_over_a, ..
            }) => Err(self.diverged(format!(
                "spheres {i} and {j} overlap by {:.3e} radii, beyond max_overlap = {}",
                -gap_over_a, self.max_overlap
            ))),
            Err(e) => Err(e),
        }
    }

    /// One explicit Euler step in the flow `grad_u` (1/s): hydrodynamics at the present
    /// positions, velocities, new positions, then the bonds and loads there.
    pub fn step(&mut self, grad_u: &[[f64; 3]; 3]) -> Result<StepCounts, SdError> {
        let refresh = self.steps % self.far_field_refresh == 0;
        let n = self.n;
        self.update_engine(refresh)?;
        let (e, omega_inf) = decompose_gradient(grad_u)?;
        self.engine.solve(&self.ft, &e, &mut self.rel, None)?;
        if !self.engine.last_solve().converged {
            // A deformation the rotated factor no longer preconditions well: refresh now.
            self.update_engine(true)?;
            self.engine.solve(&self.ft, &e, &mut self.rel, None)?;
        }
        for alpha in 0..n {
            let xa = self.x[alpha];
            for c in 0..3 {
                let g = &grad_u[c];
                let u_inf = g[0] * xa[0] + g[1] * xa[1] + g[2] * xa[2];
                self.u[alpha][c] = u_inf + self.rel[6 * alpha + c];
                self.w[alpha][c] = omega_inf[c] + self.rel[6 * alpha + 3 + c];
            }
        }
        if let Some(v) = self.rel.iter().find(|v| !v.is_finite()) {
            return Err(self.diverged(format!("a velocity is not finite ({v})")));
        }
        for alpha in 0..n {
            for c in 0..3 {
                self.x[alpha][c] += self.u[alpha][c] * self.dt;
            }
        }
        self.steps += 1;
        self.contact_loads(true)
    }

    /// The connected components of the bond graph, largest first (ties: smallest sphere).
    pub fn fragments(&self) -> Vec<Vec<usize>> {
        let mut f = fragments(self.n, self.bonds.iter().map(|b| (b.i, b.j)))
            .expect("bonds join distinct spheres in range");
        f.sort_by_key(|c| std::cmp::Reverse(c.len()));
        f
    }

    /// Radius of gyration of all spheres and of the largest fragment, over `a`.
    pub fn gyration(&self, fragments: &[Vec<usize>]) -> (f64, f64) {
        let largest: Vec<[f64; 3]> = fragments[0].iter().map(|&k| self.x[k]).collect();
        (radius_of_gyration(&self.x), radius_of_gyration(&largest))
    }

    /// Mean coordination number `2 B / N`.
    pub fn coordination(&self) -> f64 {
        2.0 * self.bonds.len() as f64 / self.n as f64
    }

    /// Absolute velocities (radii per second) and angular velocities (1/s) of the last step.
    #[cfg(test)]
    pub fn velocities(&self) -> (&[[f64; 3]], &[[f64; 3]]) {
        (&self.u, &self.w)
    }
}
