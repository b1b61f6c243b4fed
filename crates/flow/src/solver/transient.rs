//! Transient mode on the sliding mesh: the rotor zones turn by `omega dt` each step and the
//! momentum equation keeps its inertia,
//!
//! ```text
//! rho d/dt (V_P u_P) + rho sum_f (phi_f - phi_mesh,f) u_f = viscous and pressure forces,
//! ```
//!
//! in the absolute frame with each cell followed as it moves (arbitrary Lagrangian-Eulerian).
//! Time: BDF2, `d/dt (V u) ~ V (3 u^{n+1} - 4 u^n + u^{n-1}) / (2 dt)`; the first step, having
//! one level of history, is backward Euler `V (u^1 - u^0) / dt`. Rigid rotation keeps every cell's
//! area, and the mesh fluxes `phi_mesh = (omega x (x_f - c)) . s_f` of a cell add up to zero, so
//! the space conservation law holds exactly. Interface segments and rotor walls carry no mesh
//! flux relative to the fluid (the circle slides along itself; walls move with their cells).
//! Convection, with linear face interpolation, is deferred to the Picard iteration, which
//! converges it along with the viscosity: at the mixer's Re ~ 1e-2 it is a small correction.

use super::assemble::State;
use super::linear::DirectSolver;
use super::links::{BoundaryValue, LinkOrigin, Links};
use super::params::FlowParams;
use super::quasi_steady::QuasiSteadySolver;
use super::solution::{build, Solution};
use super::stokes::solve_pose;
use super::window::PatternWindow;
use crate::error::{check_positive, FlowError};
use crate::mesh::{dot, sub, Mesh, Point};
use crate::progress::Progress;

/// Inertia terms of one time step.
#[derive(Debug, Clone)]
pub struct Inertia {
    /// Density, kg/m^3.
    pub density: f64,
    /// Time step, s.
    pub dt: f64,
    /// BDF coefficient of the new level (1 for backward Euler, 3/2 for BDF2).
    pub beta0: f64,
    /// `sum_k beta_k u^{n+1-k}` of the old levels per cell (`u^n` for backward Euler,
    /// `2 u^n - u^{n-1}/2` for BDF2), m/s.
    pub history: Vec<Point>,
    /// Mesh flux of each interior link, m^2/s.
    pub mesh_flux: Vec<f64>,
}

impl Inertia {
    /// `rho beta0 / dt`, kg/(m^3 s).
    pub fn coefficient(&self) -> f64 {
        self.density * self.beta0 / self.dt
    }

    /// Adds the inertia coefficient to the momentum diagonals (the Rhie-Chow weights see it).
    pub fn add_to_diagonal(&self, links: &Links, a_diag: &mut [f64]) {
        let c = self.coefficient();
        for (a, v) in a_diag.iter_mut().zip(&links.volume) {
            *a += c * v;
        }
    }

    /// Per-cell momentum source at the iterate `x`: `rho V history / dt` minus the convection
    /// of `x` relative to the mesh, N/m.
    pub fn source(&self, links: &Links, x: &State, out: &mut Vec<Point>) {
        let r = self.density / self.dt;
        out.clear();
        out.extend(
            self.history
                .iter()
                .zip(&links.volume)
                .map(|(h, v)| [r * v * h[0], r * v * h[1]]),
        );
        for (l, link) in links.links.iter().enumerate() {
            let w = link.w;
            let uf = [
                w * x.u[link.p][0] + (1.0 - w) * x.u[link.n][0],
                w * x.u[link.p][1] + (1.0 - w) * x.u[link.n][1],
            ];
            let phi = self.density * (dot(link.s, uf) - self.mesh_flux[l]);
            for i in 0..2 {
                out[link.p][i] -= phi * uf[i];
                out[link.n][i] += phi * uf[i];
            }
        }
        for b in &links.boundary {
            // Walls move with their cells: no flux relative to the mesh. Open boundaries
            // carry the cell's velocity out (or in).
            if let BoundaryValue::Pressure { .. } = b.value {
                let u = x.u[b.p];
                let phi = self.density * dot(b.s, u);
                for i in 0..2 {
                    out[b.p][i] -= phi * u[i];
                }
            }
        }
    }
}

/// Marches the flow in time on the sliding mesh (BDF2 after a backward-Euler first step).
#[derive(Debug)]
pub struct TransientSolver {
    mesh: Mesh,
    params: FlowParams,
    dt: f64,
    body_force: Point,
    direct: DirectSolver,
    window: PatternWindow,
    time: f64,
    step: usize,
    /// `u^n` and `u^{n-1}` (the latter once two levels exist).
    current: State,
    previous: Option<State>,
}

impl TransientSolver {
    /// A solver starting at `t = 0` from `initial` (fluid at rest if `None`), time step `dt` (s).
    pub fn new(
        mesh: Mesh,
        params: FlowParams,
        dt: f64,
        initial: Option<State>,
    ) -> Result<Self, FlowError> {
        params.validate()?;
        check_positive("dt", dt)?;
        let n = mesh.n_cells();
        let current = initial.unwrap_or_else(|| State::zeros(n));
        if current.u.len() != n || current.p.len() != n {
            return Err(FlowError::invalid(
                "initial",
                format!(
                    "needs {n} cells, got {} velocities and {} pressures",
                    current.u.len(),
                    current.p.len()
                ),
            ));
        }
        Ok(Self {
            mesh,
            params,
            dt,
            body_force: [0.0, 0.0],
            direct: DirectSolver::default(),
            window: PatternWindow::default(),
            time: 0.0,
            step: 0,
            current,
            previous: None,
        })
    }

    /// The same solver with its clock at `t` (s): the initial state is the flow at rotor angles
    /// `omega t`.
    pub fn starting_at(mut self, t: f64) -> Self {
        self.time = t;
        self
    }

    /// Takes over a quasi-steady solver's factors (they precondition the transient steps as
    /// well as they did the neighbouring positions) and its pattern window with the symbolic
    /// analyses.
    pub fn with_factors_of(mut self, quasi_steady: QuasiSteadySolver) -> Self {
        (self.direct, self.window) = quasi_steady.into_direct();
        self
    }

    /// A uniform body force, N/m^3 (default zero).
    pub fn set_body_force(&mut self, force: Point) {
        self.body_force = force;
    }

    /// The time of the current level, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The current level's cell unknowns.
    pub fn state(&self) -> &State {
        &self.current
    }

    /// The level before the current one (`u^{n-1}`), once two levels exist.
    pub fn previous_state(&self) -> Option<&State> {
        self.previous.as_ref()
    }

    /// The same solver restarted from two stored levels: `previous` is the flow one step before
    /// the initial state, and `steps_done` the steps already taken, so the next step is BDF2
    /// exactly as in the uninterrupted run (used to resume a killed run).
    pub fn resumed(mut self, previous: Option<State>, steps_done: usize) -> Self {
        self.previous = previous;
        self.step = steps_done;
        self
    }

    /// Advances `steps` time steps, handing every solution to `sink` with its step index;
    /// reports one unit of progress per step.
    pub fn run(
        &mut self,
        steps: usize,
        progress: &dyn Progress,
        mut sink: impl FnMut(usize, Solution) -> Result<(), FlowError>,
    ) -> Result<(), FlowError> {
        progress.start("flow", steps);
        for k in 0..steps {
            let sol = self.step(progress)?;
            sink(k, sol)?;
            progress.advance(k + 1);
        }
        progress.finish();
        Ok(())
    }

    /// Advances one time step; the zones stand at `omega (t + dt)`.
    pub fn step(&mut self, progress: &dyn Progress) -> Result<Solution, FlowError> {
        let t = self.time + self.dt;
        let angles: Vec<f64> = self.mesh.zones.iter().map(|z| z.omega * t).collect();
        let pose = self.mesh.pose(&angles);
        let ops = self.window.operators(&self.mesh, &pose);
        let mesh_flux: Vec<f64> = ops
            .links
            .links
            .iter()
            .map(|l| match l.origin {
                LinkOrigin::Face(_) => {
                    let zone = &self.mesh.zones[self.mesh.cell_zone[l.p]];
                    let r = sub(l.xf, zone.centre);
                    dot([-zone.omega * r[1], zone.omega * r[0]], l.s)
                }
                LinkOrigin::Segment(..) => 0.0,
            })
            .collect();
        let (beta0, history, guess) = match &self.previous {
            None => {
                // The flow near a rotor turns with it: the first guess rotates each rotor
                // zone's velocities by the zone's turn in this step.
                let mut guess = self.current.clone();
                for (c, &z) in self.mesh.cell_zone.iter().enumerate() {
                    let (s, co) = (self.mesh.zones[z].omega * self.dt).sin_cos();
                    let u = guess.u[c];
                    guess.u[c] = [co * u[0] - s * u[1], s * u[0] + co * u[1]];
                }
                (1.0, self.current.u.clone(), guess)
            }
            Some(prev) => {
                let history = self
                    .current
                    .u
                    .iter()
                    .zip(&prev.u)
                    .map(|(a, b)| [2.0 * a[0] - 0.5 * b[0], 2.0 * a[1] - 0.5 * b[1]])
                    .collect();
                // Linear extrapolation of the two levels is the initial guess.
                let mut guess = self.current.clone();
                for (g, b) in guess.u.iter_mut().zip(&prev.u) {
                    *g = [2.0 * g[0] - b[0], 2.0 * g[1] - b[1]];
                }
                (1.5, history, guess)
            }
        };
        let inertia = Inertia {
            density: self.params.density,
            dt: self.dt,
            beta0,
            history,
            mesh_flux,
        };
        let sol = solve_pose(
            &ops,
            &mut self.direct,
            &self.params,
            self.body_force,
            Some(&inertia),
            guess,
            self.step,
            progress,
        )?;
        self.previous = Some(std::mem::replace(&mut self.current, sol.state.clone()));
        self.time = t;
        self.step += 1;
        Ok(build(&self.mesh, &ops, &self.params, &angles, sol))
    }
}
