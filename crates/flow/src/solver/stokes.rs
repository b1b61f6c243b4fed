//! The nonlinear inertia-free solve at one rotor position: Picard iteration on the viscosity
//! (and on the deferred terms), each step a defect correction with sparse factors, Anderson-accelerated.

use std::time::Instant;

use rayon::prelude::*;

use super::anderson::Anderson;
use super::assemble::{fluxes, natural_scaling, Assembly, GatherStencil, Lagged, State, System};
use super::gradient::LsGradient;
use super::linear::{residual, DirectSolver, Scaling};
use super::links::{BoundaryValue, Links};
use super::params::{shear_rate, FlowParams};
use super::pattern::BlockPattern;
use super::transient::Inertia;
use crate::error::FlowError;
use crate::mesh::{norm, Point};
use crate::progress::Progress;

/// What one solve did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolveInfo {
    /// Picard iterations (linear solves).
    pub iterations: usize,
    /// Relative change of the last iteration.
    pub change: f64,
    /// Largest `|sum of face fluxes|` of a cell over the largest `sum |face fluxes|` of a cell:
    /// the discrete mass imbalance, round-off for a converged or unconverged solve alike.
    pub mass_imbalance: f64,
    /// For each interface, the net flux into the rotor disc through its segments over the total
    /// absolute flux through them (0 for incompressible flow).
    pub interface_imbalance: Vec<f64>,
    /// Net outflow through each patch, m^2/s.
    pub patch_flux: Vec<f64>,
    /// Wall-clock time in assembly, gradients and residuals `b - K x`, s.
    pub assemble_seconds: f64,
    /// Wall-clock time in factorisation and solves, s.
    pub linear_seconds: f64,
    /// Wall-clock time in symbolic analyses, s (part of `linear_seconds`).
    pub symbolic_seconds: f64,
    /// Wall-clock time in numeric factorisations, s (part of `linear_seconds`).
    pub factor_seconds: f64,
    /// Wall-clock time in triangular solves with the factors, s (part of `linear_seconds`).
    pub solve_seconds: f64,
    /// Applications of the factors (triangular solves), polish included.
    pub factor_solves: usize,
    /// Symbolic analyses done (0 when the pattern was reused).
    pub symbolic_factorisations: usize,
    /// Numeric LU factorisations done (0 when earlier factors served throughout).
    pub numeric_factorisations: usize,
}

/// Operators of one pose, built once and kept for all its Picard iterations.
#[derive(Debug, Clone)]
pub struct PoseOperators {
    /// Links of the pose.
    pub links: Links,
    /// Least-squares gradients.
    pub gradient: LsGradient,
    /// Matrix pattern.
    pub pattern: BlockPattern,
    /// The links' constants in the pattern, for the assembly.
    pub stencil: GatherStencil,
}

impl PoseOperators {
    /// Builds the operators of `links`.
    pub fn new(links: Links) -> Self {
        let pattern = BlockPattern::new(&links);
        Self::with_pattern(links, pattern)
    }

    /// The operators of `links` with the matrix pattern `pattern`, which must hold every block
    /// of `links` (it may hold more, e.g. [`BlockPattern::with_extra_blocks`]).
    pub fn with_pattern(links: Links, pattern: BlockPattern) -> Self {
        let gradient = LsGradient::new(&links);
        let stencil = GatherStencil::new(&links, &pattern);
        Self {
            links,
            gradient,
            pattern,
            stencil,
        }
    }

    /// A shear rate typical of the flow before it is known: the fastest wall over a tenth of the
    /// domain's size, 1/s.
    pub fn typical_shear_rate(&self) -> f64 {
        let speed = self
            .links
            .boundary
            .iter()
            .map(|b| match b.value {
                BoundaryValue::Wall { velocity } => norm(velocity),
                BoundaryValue::Pressure { .. } => 0.0,
            })
            .fold(0.0, f64::max);
        let size = self.links.volume.iter().sum::<f64>().sqrt();
        speed / (0.1 * size)
    }

    /// Fills the cell gradients and face viscosities of `state`.
    pub fn lag(&self, params: &FlowParams, state: &State, lagged: &mut Lagged) {
        let n = self.links.n_cells();
        lagged.grad_u.resize(n, [[0.0; 2]; 2]);
        lagged.grad_p.resize(n, [0.0; 2]);
        self.gradient.velocity_and_pressure(
            &self.links,
            &state.u,
            &state.p,
            &mut lagged.grad_u,
            &mut lagged.grad_p,
        );
        lagged.update_viscosity(&self.links, &self.stencil, params, state);
    }
}

/// The converged (or last) iterate with what produced it.
#[derive(Debug, Clone)]
pub struct PoseSolution {
    /// Cell unknowns.
    pub state: State,
    /// Gradients and viscosities of `state`.
    pub lagged: Lagged,
    /// The last assembled system (its deferred fluxes pair with `state`).
    pub system: System,
    /// Interior link fluxes, m^2/s.
    pub link_flux: Vec<f64>,
    /// Boundary link fluxes, m^2/s.
    pub boundary_flux: Vec<f64>,
    /// Diagnostics.
    pub info: SolveInfo,
}

fn unscale(sys: &System, x: &[f64], state: &mut State) {
    let ps = sys.pressure_scale();
    for c in 0..state.p.len() {
        state.u[c] = [x[3 * c], x[3 * c + 1]];
        state.p[c] = ps * x[3 * c + 2];
    }
}

/// In a stress-driven flow solved at the uniform viscosity `mu0` the stresses are already about
/// right, `tau ~ mu0 gdot_1`, but the power-law shear rate is `(tau / k)^(1/n)`: scales the
/// velocity by that ratio at the largest shear rate, so Picard starts at the right magnitude
/// instead of creeping towards it at the rate `1 - n` in log space.
fn rescale_stress_driven(ops: &PoseOperators, params: &FlowParams, y: &mut State, mu0: f64) {
    let mut grad_u = vec![[[0.0; 2]; 2]; ops.links.n_cells()];
    ops.gradient.velocity(&ops.links, &y.u, &mut grad_u);
    let g1 = grad_u.iter().map(shear_rate).fold(0.0, f64::max);
    if g1 > 0.0 && g1.is_finite() {
        let g = (mu0 * g1 / params.consistency).powf(1.0 / params.power_law_index);
        let f = g / g1;
        y.u.iter_mut().for_each(|u| *u = [u[0] * f, u[1] * f]);
    }
}

fn first_bad_cell(state: &State) -> Option<usize> {
    (0..state.p.len()).find(|&c| {
        !(state.u[c][0].is_finite() && state.u[c][1].is_finite() && state.p[c].is_finite())
    })
}

/// Scaled unknowns of `state` for a system assembled with `scaling`.
fn scale_state(state: &State, scaling: Scaling, pin: Option<usize>, out: &mut [f64]) {
    let ps = scaling.mu / scaling.h;
    for c in 0..state.p.len() {
        out[3 * c] = state.u[c][0];
        out[3 * c + 1] = state.u[c][1];
        out[3 * c + 2] = state.p[c] / ps;
    }
    if let Some(r) = pin {
        out[3 * r + 2] = 0.0;
    }
}

/// Solves the Stokes problem of `ops` from the initial guess `initial`.
///
/// Each iteration lags the viscosity and the deferred terms at the iterate `x`, assembles
/// `A(x) y = b(x)`, and takes the defect-correction step `y = x + M^-1 (b - A x)` with the
/// solver's current LU factors `M`; Anderson acceleration mixes the iterates. Only the
/// iterations that refactorise (and the converged one) store `A(x)`: the others take the
/// residual matrix-free ([`Assembly::residual`], the same bits). With fresh factors
/// (`M = A(x)`) the step is a plain Picard step. The factors are renewed when the best relative
/// change so far fails to shrink by `params.refactor_ratio` per iteration, or earlier when the
/// cost model in iterations says fresh factors save time ([`FactorLife::replace`]); a warm start
/// (the previous rotor position or time step) needs about one factorisation or none. On
/// convergence a pressure projection makes the continuity rows of the last linear system hold to
/// round-off (see [`projection`](super::projection)), so the returned fluxes conserve mass
/// exactly.
#[allow(clippy::too_many_arguments)]
pub fn solve_pose(
    ops: &PoseOperators,
    solver: &mut DirectSolver,
    params: &FlowParams,
    force: Point,
    inertia: Option<&Inertia>,
    initial: State,
    step: usize,
    progress: &dyn Progress,
) -> Result<PoseSolution, FlowError> {
    let links = &ops.links;
    let n = links.n_cells();
    solver.kind = params.factorisation;
    let pin = if links.closed { Some(0) } else { None };
    let symbolic_before = solver.symbolic_count;
    let numeric_before = solver.numeric_count;
    let factor_before = solver.factor_total_seconds;
    let solve_before = solver.solve_total_seconds;
    let solves_before = solver.solve_count;
    let symbolic_seconds_before = solver.symbolic_total_seconds;
    let mut info = SolveInfo::default();
    let mut x = initial;
    if let Some(r) = pin {
        // A closed domain's pressure is fixed only up to a constant, which the pin sets: a
        // guess at another level (a `Solution`'s pressure has zero mean) is shifted whole,
        // instead of gaining a spike at the pinned cell that the first iterations must undo.
        let level = x.p[r];
        x.p.iter_mut().for_each(|p| *p -= level);
    }
    let mut lagged = Lagged::default();
    let mut sys = System::default();
    let mut y = State::zeros(n);
    let mut anderson = Anderson::new(params.anderson_depth);
    let mut zx = vec![0.0; 3 * n];
    let mut zy = vec![0.0; 3 * n];
    let mut xs = vec![0.0; 3 * n];
    let mut r = vec![0.0; 3 * n];
    let mut scales: Option<(f64, f64)> = None;
    let mut converged = false;
    let mut want_factor = false;
    let mut life = FactorLife::default();
    let mut source: Vec<Point> = Vec::new();
    // Starting from rest, every shear rate is zero and the viscosity would sit at its upper bound
    // everywhere; the pressure of that first solve then poisons the deferred terms of the next.
    // A uniform viscosity at a typical shear rate is a far better first guess. Without moving
    // walls the flow is stress-driven: the first solve then uses the viscosity at 1/s and its
    // velocity is rescaled to the power-law magnitude (see `rescale_stress_driven`).
    let from_rest = x.u.iter().all(|u| u[0] == 0.0 && u[1] == 0.0) && x.p.iter().all(|&p| p == 0.0);
    let wall_rate = ops.typical_shear_rate();
    let first_rate = match (from_rest, wall_rate > 0.0) {
        (false, _) => 0.0,
        (true, true) => wall_rate,
        (true, false) => 1.0,
    };
    if from_rest {
        // Factors of another flow regime would only mislead the first steps.
        solver.forget_factors();
    }
    for it in 1..=params.max_iterations {
        let t0 = Instant::now();
        ops.lag(params, &x, &mut lagged);
        if it == 1 && first_rate > 0.0 {
            uniform_viscosity(links, params.viscosity(first_rate), &mut lagged);
        }
        if let Some(terms) = inertia {
            terms.add_to_diagonal(links, &mut lagged.a_diag);
            terms.source(links, &x, &mut source);
        }
        let existing = solver.factor_scaling(3 * n);
        let refactor = want_factor || existing.is_none();
        let scaling = match existing {
            Some(s) if !refactor => s,
            _ => natural_scaling(links, params, &lagged),
        };
        let inertia_terms = inertia.map(|t| (t.coefficient(), source.as_slice()));
        let assembly = Assembly {
            links,
            pattern: &ops.pattern,
            stencil: &ops.stencil,
            params,
            lagged: &lagged,
            force,
            inertia: inertia_terms,
            pin,
            scaling,
        };
        scale_state(&x, scaling, pin, &mut xs);
        // Only a factorisation needs the matrix values: with the old factors the residual
        // comes matrix-free (the same bits, see `Assembly::residual`).
        if refactor {
            assembly.matrix(&mut sys);
            residual(&ops.pattern, &sys.values, &xs, &sys.rhs, &mut r);
        } else {
            assembly.residual(&xs, &mut sys, &mut r);
        }
        info.assemble_seconds += t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        if refactor {
            solver.factorize(&ops.pattern, &sys.values, scaling, it)?;
            life.clear();
            // New factors change the map x -> x + M^-1 (b - A x): old differences would mislead
            // the mixing. With fresh factors every iteration (plain Picard) the map stays the
            // same and the history is kept.
            if params.refactor_ratio > 0.0 {
                anderson = Anderson::new(params.anderson_depth);
            }
        }
        solver.solve_in_place(&mut r);
        for (ri, xi) in r.iter_mut().zip(&xs) {
            *ri += xi;
        }
        info.linear_seconds += t1.elapsed().as_secs_f64();
        unscale(&sys, &r, &mut y);
        if it == 1 && from_rest && wall_rate == 0.0 {
            rescale_stress_driven(ops, params, &mut y, params.viscosity(first_rate));
        }
        if let Some(c) = first_bad_cell(&y) {
            let xc = links.centroid[c];
            return Err(FlowError::Diverged {
                step,
                iteration: it,
                cell: c,
                x: xc[0],
                y: xc[1],
                message: "non-finite velocity or pressure".into(),
            });
        }
        // Velocity and pressure scales of the change, fixed by the first solve: the largest
        // speed and the viscous pressure scale mu U / L (or the pressure range if larger).
        let (us, ps) = *scales.get_or_insert_with(|| {
            let umax = y.u.iter().map(|u| norm(*u)).fold(0.0, f64::max).max(1e-300);
            let (lo, hi) =
                y.p.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &p| {
                        (a.min(p), b.max(p))
                    });
            let length = links.volume.iter().sum::<f64>().sqrt();
            (umax, (hi - lo).max(sys.mu_ref * umax / length).max(1e-300))
        });
        let mut du: f64 = 0.0;
        let mut dp: f64 = 0.0;
        let mut worst = 0;
        for c in 0..n {
            let d = norm([y.u[c][0] - x.u[c][0], y.u[c][1] - x.u[c][1]]) / us;
            if d > du {
                du = d;
                worst = c;
            }
            dp = dp.max((y.p[c] - x.p[c]).abs());
        }
        let change = du.max(dp / ps);
        info.iterations = it;
        info.change = change;
        progress.iteration(step, it, change);
        if !change.is_finite() || change > 1e12 {
            let xc = links.centroid[worst];
            return Err(FlowError::Diverged {
                step,
                iteration: it,
                cell: worst,
                x: xc[0],
                y: xc[1],
                message: format!("relative change {change:.3e}"),
            });
        }
        if change < params.tolerance {
            if !refactor {
                // The polish and the fluxes take the matrix of this iteration.
                let t = Instant::now();
                assembly.matrix(&mut sys);
                info.assemble_seconds += t.elapsed().as_secs_f64();
            }
            converged = true;
            break;
        }
        life.push(change);
        if let Some(rate) = life.prime_rate() {
            solver.fresh_rate = Some(rate);
        }
        want_factor = params.refactor_ratio == 0.0 || life.replace(params, solver);
        let to_mixing = |s: &State, z: &mut [f64]| {
            z.par_chunks_mut(3)
                .zip(s.u.par_iter().zip(s.p.par_iter()))
                .for_each(|(z, (u, p))| {
                    z[0] = u[0] / us;
                    z[1] = u[1] / us;
                    z[2] = p / ps;
                });
        };
        to_mixing(&x, &mut zx);
        to_mixing(&y, &mut zy);
        anderson.step(&mut zx, &zy);
        x.u.par_iter_mut()
            .zip(x.p.par_iter_mut())
            .zip(zx.par_chunks(3))
            .for_each(|((u, p), z)| {
                *u = [z[0] * us, z[1] * us];
                *p = z[2] * ps;
            });
    }
    if !converged {
        return Err(FlowError::NotConverged {
            step,
            iterations: info.iterations,
            change: info.change,
            tolerance: params.tolerance,
        });
    }
    let t1 = Instant::now();
    polish(ops, solver, &sys, pin, &mut r, info.iterations)?;
    info.linear_seconds += t1.elapsed().as_secs_f64();
    unscale(&sys, &r, &mut y);
    let mut link_flux = Vec::new();
    let mut boundary_flux = Vec::new();
    fluxes(links, &sys, &y, &mut link_flux, &mut boundary_flux);
    diagnose(links, &link_flux, &boundary_flux, &mut info);
    info.symbolic_factorisations = solver.symbolic_count - symbolic_before;
    info.numeric_factorisations = solver.numeric_count - numeric_before;
    info.factor_seconds = solver.factor_total_seconds - factor_before;
    info.solve_seconds = solver.solve_total_seconds - solve_before;
    info.factor_solves = solver.solve_count - solves_before;
    info.symbolic_seconds = solver.symbolic_total_seconds - symbolic_seconds_before;
    ops.lag(params, &y, &mut lagged);
    Ok(PoseSolution {
        state: y,
        lagged,
        system: sys,
        link_flux,
        boundary_flux,
        info,
    })
}

/// Contraction rates a factor is measured over before it may be replaced. Fresh factors restart
/// the Anderson history, whose first steps contract erratically. With rates from one change to
/// the next (before [`FactorLife`] took the envelope), waiting for four saved about a
/// factorisation per position in sweeps 1 ms apart, but made the built-in quick preset's n = 0.2
/// sweep (positions 3.6 degrees apart) stall at its 39th position (docs/flow-performance.md).
const RATES_BEFORE_JUDGING: usize = 2;

/// The best relative change up to each iteration since the factors were last renewed (or since
/// the solve began, for factors carried over from the previous position), which judges them.
///
/// The change is not monotone: Anderson mixing jumps up by a factor of 1.5-2 now and then and
/// falls further in the next iterations. Rates measured from one change to the next then swing
/// between 0.4 and 2, and three of them could read as stagnation (a geometric mean above
/// `refactor_ratio`) right after a factorisation, which restarts the mixing history and so
/// renewed the factors every three iterations near convergence at n = 0.2. The rates here are
/// those of the lower envelope (the best change so far), which falls only when the iteration
/// gains ground.
#[derive(Debug, Default)]
struct FactorLife {
    /// The lowest change up to each iteration.
    best: Vec<f64>,
}

/// Envelope rates a factor is judged over: stagnation is less than a `refactor_ratio` gain per
/// iteration over this many iterations.
const JUDGING_WINDOW: usize = 4;

/// Envelope rates that measure what fresh factors buy (their first iterations).
const PRIME: usize = 6;

impl FactorLife {
    fn clear(&mut self) {
        self.best.clear();
    }

    fn push(&mut self, change: f64) {
        let best = self.best.last().map_or(change, |&b| b.min(change));
        self.best.push(best);
    }

    /// Envelope rates measured so far.
    fn rates(&self) -> usize {
        self.best.len().saturating_sub(1)
    }

    /// Geometric-mean envelope rate over the last `k` iterations.
    fn rate(&self, k: usize) -> f64 {
        let m = self.best.len();
        (self.best[m - 1] / self.best[m - 1 - k]).powf(1.0 / k as f64)
    }

    /// The envelope rate of the factor's first [`PRIME`] iterations after the one that
    /// renewed it, while they are being measured (at least two).
    fn prime_rate(&self) -> Option<f64> {
        let k = self.rates();
        (RATES_BEFORE_JUDGING..=PRIME)
            .contains(&k)
            .then(|| self.rate(k))
    }

    /// Whether renewing the factors now saves time. With `rho` the envelope rate over the last
    /// [`JUDGING_WINDOW`] iterations (fewer early on), the remaining iterations are
    /// `ln(tol / best) / ln(rho)`; fresh factors cost `params.factor_cost` iterations and then
    /// contract at the rate fresh factors were measured to buy ([`Self::prime_rate`]).
    /// Stagnation (`rho >= params.refactor_ratio`) always refactorises. A factor is judged only
    /// after [`RATES_BEFORE_JUDGING`] rates measured with it. Only iteration counts enter, never
    /// clock times, so the path is reproducible.
    fn replace(&self, params: &FlowParams, solver: &DirectSolver) -> bool {
        let k = self.rates();
        if k < RATES_BEFORE_JUDGING {
            return false;
        }
        let rho = self.rate(k.min(JUDGING_WINDOW));
        if rho >= params.refactor_ratio {
            return true;
        }
        let best = *self.best.last().expect("judged after two rates");
        let decades = (params.tolerance / best).ln();
        let fresh = solver.fresh_rate.unwrap_or(0.5).clamp(1e-3, 0.9);
        let now = decades / rho.ln();
        let then = decades / fresh.ln();
        now > params.factor_cost + then
    }
}

/// Makes the continuity rows of the last assembled system `A x = b` hold to round-off (`x`
/// holds the last iterate on entry) by a pressure correction (see
/// [`projection`](super::projection)), so the returned fluxes conserve mass exactly.
///
/// Round-off is judged against the gross size of the continuity rows,
/// `|b_i| + sum_j |a_ij x_j|`, not against the momentum rows, whose inertia and wall terms can
/// be far larger.
fn polish(
    ops: &PoseOperators,
    solver: &mut DirectSolver,
    sys: &System,
    pin: Option<usize>,
    x: &mut [f64],
    iteration: usize,
) -> Result<(), FlowError> {
    let pattern = &ops.pattern;
    // The gross size of each continuity row, row by row in parallel through the transposed
    // block positions.
    let n = x.len() / 3;
    let scale = (0..n)
        .into_par_iter()
        .map(|r| {
            let mut g = sys.rhs[3 * r + 2].abs();
            for (&c, &k) in pattern.blocks_of(r).iter().zip(pattern.transposed_of(r)) {
                for j in 0..3 {
                    g += (sys.values[pattern.at(c, k, 2, j)] * x[3 * c + j]).abs();
                }
            }
            g
        })
        .reduce(|| 0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    solver.projection.project(
        pattern,
        &sys.values,
        pin,
        x,
        |x, r| {
            residual(pattern, &sys.values, x, &sys.rhs, r);
        },
        scale,
        iteration,
    )?;
    Ok(())
}

/// Sets every face viscosity to `mu` and the momentum diagonals to match.
fn uniform_viscosity(links: &Links, mu: f64, lagged: &mut Lagged) {
    lagged.mu_link.iter_mut().for_each(|m| *m = mu);
    lagged.mu_boundary.iter_mut().for_each(|m| *m = mu);
    lagged.a_diag.clear();
    lagged.a_diag.resize(links.n_cells(), 0.0);
    for l in &links.links {
        lagged.a_diag[l.p] += mu * l.alpha;
        lagged.a_diag[l.n] += mu * l.alpha;
    }
    for b in &links.boundary {
        if let BoundaryValue::Wall { .. } = b.value {
            lagged.a_diag[b.p] += mu * b.alpha;
        }
    }
}

/// Mass imbalance per cell and across each interface, and net flux per patch.
fn diagnose(links: &Links, link_flux: &[f64], boundary_flux: &[f64], info: &mut SolveInfo) {
    let n = links.n_cells();
    let mut net = vec![0.0; n];
    let mut gross = vec![0.0; n];
    for (l, &phi) in links.links.iter().zip(link_flux) {
        net[l.p] += phi;
        net[l.n] -= phi;
        gross[l.p] += phi.abs();
        gross[l.n] += phi.abs();
    }
    let n_patches = links
        .boundary
        .iter()
        .map(|b| b.patch + 1)
        .max()
        .unwrap_or(0);
    info.patch_flux = vec![0.0; n_patches];
    for (b, &phi) in links.boundary.iter().zip(boundary_flux) {
        net[b.p] += phi;
        gross[b.p] += phi.abs();
        info.patch_flux[b.patch] += phi;
    }
    let worst = net.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let scale = gross.iter().copied().fold(0.0, f64::max);
    info.mass_imbalance = if scale > 0.0 { worst / scale } else { 0.0 };
    let n_faces = links.links.len() - links.segment_counts.iter().sum::<usize>();
    let mut start = n_faces;
    info.interface_imbalance = links
        .segment_counts
        .iter()
        .map(|&count| {
            let phis = &link_flux[start..start + count];
            start += count;
            let total: f64 = phis.iter().sum();
            let abs: f64 = phis.iter().map(|v| v.abs()).sum();
            if abs > 0.0 {
                total.abs() / abs
            } else {
                0.0
            }
        })
        .collect();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::Factorisation;

    fn life(changes: &[f64]) -> FactorLife {
        let mut l = FactorLife::default();
        changes.iter().for_each(|&c| l.push(c));
        l
    }

    fn judge(changes: &[f64]) -> bool {
        let mut solver = DirectSolver::new(Factorisation::default());
        solver.fresh_rate = Some(0.6);
        life(changes).replace(&FlowParams::default(), &solver)
    }

    #[test]
    fn a_jump_of_the_mixing_is_not_stagnation() {
        // From one change to the next 0.5 and 1.8 (geometric mean 0.949, at the stagnation
        // threshold); the best change halved.
        assert!(!judge(&[1e-5, 5e-6, 9e-6]));
        // A run that gains ground between jumps keeps its factors.
        assert!(!judge(&[1e-5, 5e-6, 9e-6, 3e-6, 4e-6]));
        assert!((life(&[1e-5, 5e-6, 9e-6]).rate(2) - 0.5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn no_ground_gained_or_lost_is_stagnation() {
        assert!(judge(&[1e-5, 1.1e-5, 1.3e-5]));
        assert!(judge(&[1e-5, 9.9e-6, 9.8e-6, 1e-5]));
        // Less than a 5 % gain per iteration over the window of four.
        assert!(judge(&[1e-5, 2e-6, 1.95e-6, 1.9e-6, 1.85e-6, 1.8e-6]));
    }

    #[test]
    fn factors_are_judged_after_two_rates_and_by_their_cost() {
        assert!(!judge(&[1e-5]));
        assert!(!judge(&[1e-5, 2e-5]));
        // 0.8 per iteration from 1e-3 needs 31 more; fresh factors at 0.6 need 15 + 13.5
        // (`factor_cost` 15).
        assert!(judge(&[1.5625e-3, 1.25e-3, 1e-3]));
        // 0.7 per iteration: 19.4 more against 15 + 13.5.
        assert!(!judge(&[2.0408e-3, 1.4286e-3, 1e-3]));
        let l = life(&[1e-3, 5e-4, 2.5e-4, 1.25e-4]);
        assert!((l.prime_rate().unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(life(&[1.0; 8]).prime_rate(), None);
    }
}
