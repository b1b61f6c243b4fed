//! Quasi-steady mode: at Re << 1 the flow at an instant is set by the rotor positions alone, so
//! each position is an independent steady Stokes problem on the rotated mesh.

use super::assemble::State;
use super::linear::DirectSolver;
use super::params::FlowParams;
use super::solution::{build, Solution};
use super::stokes::solve_pose;
use super::window::PatternWindow;
use crate::error::FlowError;
use crate::mesh::{Mesh, Point};
use crate::progress::Progress;

/// Solves the inertia-free flow at given rotor angles, keeping the symbolic factorisation and the
/// last solution (as the next initial guess) between calls.
#[derive(Debug)]
pub struct QuasiSteadySolver {
    mesh: Mesh,
    params: FlowParams,
    body_force: Point,
    direct: DirectSolver,
    window: PatternWindow,
    warm: Option<(State, Vec<f64>)>,
    older: Option<(State, Vec<f64>)>,
    solves: usize,
    guessed: Option<GuessedRun>,
}

/// A run of solves from given guesses, one after the other.
#[derive(Debug, Clone, Copy)]
struct GuessedRun {
    /// Iterations of its last solve with fresh factors.
    fresh_iterations: usize,
    /// Whether the factors of the solve before still serve the next one.
    keep_factors: bool,
}

impl QuasiSteadySolver {
    /// A solver for `mesh` with the fluid and iteration settings `params`.
    pub fn new(mesh: Mesh, params: FlowParams) -> Result<Self, FlowError> {
        params.validate()?;
        Ok(Self {
            mesh,
            params,
            body_force: [0.0, 0.0],
            direct: DirectSolver::default(),
            window: PatternWindow::default(),
            warm: None,
            older: None,
            solves: 0,
            guessed: None,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The parameters.
    pub fn params(&self) -> &FlowParams {
        &self.params
    }

    /// The solver's factors, symbolic analyses and pattern window, to hand to a transient run.
    pub(crate) fn into_direct(self) -> (DirectSolver, PatternWindow) {
        (self.direct, self.window)
    }

    /// A uniform body force, N/m^3 (default zero).
    pub fn set_body_force(&mut self, force: Point) {
        self.body_force = force;
    }

    /// Forgets the previous solution, so the next solve starts from rest.
    pub fn reset(&mut self) {
        self.warm = None;
        self.older = None;
        self.guessed = None;
    }

    /// Solves with zone `z` turned by `zone_angles[z]` (rad) from the mesh's reference pose.
    pub fn solve(
        &mut self,
        zone_angles: &[f64],
        progress: &dyn Progress,
    ) -> Result<Solution, FlowError> {
        self.solve_from(zone_angles, None, progress)
    }

    /// As [`solve`](Self::solve), starting from `guess` when given (one value per cell, e.g.
    /// a [`QuarterTurnMirror`](super::QuarterTurnMirror) image of an earlier solution) instead
    /// of the extrapolation of the last solutions.
    ///
    /// The factors of a solve without a guess belong to another region of the turn, so the
    /// first of a run of guessed solves factorises afresh. Those of the guessed solve before
    /// serve in a fine sweep (181k cells, 1 ms apart: 4-5 iterations, as with fresh ones) but
    /// not in a coarse one (20k cells, 3.6 degrees: 15-28 against 3-8): once they cost more
    /// than `factor_cost` iterations over a fresh start, every later guessed solve of the run
    /// factorises afresh.
    pub fn solve_from(
        &mut self,
        zone_angles: &[f64],
        guess: Option<State>,
        progress: &dyn Progress,
    ) -> Result<Solution, FlowError> {
        if let Some(g) = &guess {
            if g.u.len() != self.mesh.n_cells() || g.p.len() != self.mesh.n_cells() {
                return Err(FlowError::invalid(
                    "guess",
                    format!(
                        "needs one value per cell ({}), got {} velocities and {} pressures",
                        self.mesh.n_cells(),
                        g.u.len(),
                        g.p.len()
                    ),
                ));
            }
        }
        if zone_angles.len() != self.mesh.zones.len() {
            return Err(FlowError::invalid(
                "zone_angles",
                format!(
                    "needs one angle per zone ({}), got {}",
                    self.mesh.zones.len(),
                    zone_angles.len()
                ),
            ));
        }
        for (z, a) in zone_angles.iter().enumerate() {
            if !a.is_finite() {
                return Err(FlowError::invalid(
                    format!("zone_angles[{z}]"),
                    format!("must be finite, got {a}"),
                ));
            }
        }
        let pose = self.mesh.pose(zone_angles);
        let ops = self.window.operators(&self.mesh, &pose);
        let fresh = guess.is_some() && self.guessed.is_none_or(|g| !g.keep_factors);
        if fresh {
            self.direct.forget_factors();
        }
        let guessed = guess.is_some();
        let initial = match guess {
            Some(g) => g,
            None => self.initial_guess(zone_angles),
        };
        let step = self.solves;
        self.solves += 1;
        let sol = solve_pose(
            &ops,
            &mut self.direct,
            &self.params,
            self.body_force,
            None,
            initial,
            step,
            progress,
        )?;
        self.older = self.warm.replace((sol.state.clone(), zone_angles.to_vec()));
        let its = sol.info.iterations;
        self.guessed = match (guessed, self.guessed) {
            (false, _) => None,
            (true, Some(g)) if !fresh => Some(GuessedRun {
                keep_factors: its as f64 <= g.fresh_iterations as f64 + self.params.factor_cost,
                ..g
            }),
            (true, previous) => Some(GuessedRun {
                fresh_iterations: its,
                keep_factors: previous.is_none_or(|g| g.keep_factors),
            }),
        };
        Ok(build(&self.mesh, &ops, &self.params, zone_angles, sol))
    }

    /// The first guess for `zone_angles`: a linear extrapolation of the last two solutions when
    /// the new position continues their sequence (a sweep), else the last solution with each
    /// rotor zone's velocities turned with the zone, else rest.
    fn initial_guess(&self, zone_angles: &[f64]) -> State {
        let Some((last, a1)) = &self.warm else {
            return State::zeros(self.mesh.n_cells());
        };
        if let Some((older, a0)) = &self.older {
            // Position along the sequence, measured on the zone that turned most.
            let z = (0..a1.len())
                .max_by(|&i, &j| (a1[i] - a0[i]).abs().total_cmp(&(a1[j] - a0[j]).abs()))
                .unwrap_or(0);
            let step = a1[z] - a0[z];
            if step != 0.0 {
                let f = (zone_angles[z] - a1[z]) / step;
                let consistent = (0..a1.len()).all(|i| {
                    (zone_angles[i] - a1[i] - f * (a1[i] - a0[i])).abs()
                        <= 1e-9 * (1.0 + step.abs())
                });
                if consistent && f > 0.0 && f <= 2.0 {
                    let mut guess = last.clone();
                    for (g, o) in guess.u.iter_mut().zip(&older.u) {
                        *g = [g[0] + f * (g[0] - o[0]), g[1] + f * (g[1] - o[1])];
                    }
                    for (g, o) in guess.p.iter_mut().zip(&older.p) {
                        *g += f * (*g - o);
                    }
                    return guess;
                }
            }
        }
        // The flow near a rotor turns with it: rotate the previous velocities of each rotor
        // zone's cells by the zone's turn since then.
        let mut state = last.clone();
        for (c, &z) in self.mesh.cell_zone.iter().enumerate() {
            let turn = zone_angles[z] - a1[z];
            if turn != 0.0 {
                let (s, co) = turn.sin_cos();
                let u = state.u[c];
                state.u[c] = [co * u[0] - s * u[1], s * u[0] + co * u[1]];
            }
        }
        state
    }

    /// Solves at each of `times` (s) in turn, each warm-started from the one before, handing
    /// every solution to `sink` with its index; reports one unit of progress per time.
    pub fn sweep(
        &mut self,
        times: &[f64],
        progress: &dyn Progress,
        mut sink: impl FnMut(usize, Solution) -> Result<(), FlowError>,
    ) -> Result<(), FlowError> {
        progress.start("flow", times.len());
        for (k, &t) in times.iter().enumerate() {
            let sol = self.solve_at_time(t, progress)?;
            sink(k, sol)?;
            progress.advance(k + 1);
        }
        progress.finish();
        Ok(())
    }

    /// Solves at time `t` (s): zone `z` at angle `omega_z t`.
    pub fn solve_at_time(
        &mut self,
        t: f64,
        progress: &dyn Progress,
    ) -> Result<Solution, FlowError> {
        let angles: Vec<f64> = self.mesh.zones.iter().map(|z| z.omega * t).collect();
        self.solve(&angles, progress)
    }
}
