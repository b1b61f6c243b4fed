//! The driver: validation, the start, the output loop (LSODE's `DLSODE` with `ITASK = 1`, or
//! `ITASK = 4` with `TCRIT` at the last output).

use super::control::{zero_weight_message, AdamsStepper, StepOutcome};
use super::error::{evaluate, non_finite, OdeError, RhsResult};
use super::initial_step::initial_step;
use super::newton::LinearSolver;
use super::norm::{set_inverse_weights, BadWeight};
use super::options::AdamsOptions;
use super::solution::{OdeSolution, OdeStats, Status};

/// Integrates `y' = f(t, y)` from `t0` (`y(t0) = y0`), reporting `y` at each `t_out`.
///
/// `t_out` is monotone (repeats allowed) in the direction of integration, which it sets: forward
/// if its last entry is after `t0`, backward if before. Entries equal to `t0` (to within
/// `2 eps max(|t0|, |t|)`) return `y0` exactly. `f(t, y, dydt)` writes the derivative into `dydt`.
///
/// Returns `Err` for invalid input (naming the argument), for a non-finite derivative or state,
/// and for an error of `f` (with the `t` where it happened). A run that cannot finish returns
/// `Ok` with [`Status`] other than `Success`, the outputs reached so far and a message.
///
/// The method is described in [`crate::ode`].
pub fn solve_adams<F>(
    f: F,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &AdamsOptions,
) -> Result<OdeSolution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
{
    run(f, None, t0, y0, t_out, opts)
}

/// As [`solve_adams`], with the Adams-Moulton corrector solved by the chord iteration of
/// [`super::newton`] using `solver` for the linear systems `(I - h l_0 J) d = r`: the same
/// formulas, error control, start and output, with steps no longer bounded by the convergence of
/// functional iteration. Errors of `solver` stop the run as [`OdeError::Rhs`]. The statistics
/// add [`OdeStats::setups`] and [`OdeStats::solves`].
pub fn solve_adams_newton<F>(
    f: F,
    solver: &mut dyn LinearSolver,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &AdamsOptions,
) -> Result<OdeSolution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
{
    run(f, Some(solver), t0, y0, t_out, opts)
}

fn run<F>(
    mut f: F,
    mut solver: Option<&mut dyn LinearSolver>,
    t0: f64,
    y0: &[f64],
    t_out: &[f64],
    opts: &AdamsOptions,
) -> Result<OdeSolution, OdeError>
where
    F: FnMut(f64, &[f64], &mut [f64]) -> RhsResult,
{
    let s = opts.validate(t0, y0, t_out)?;
    let n = y0.len();
    let mut sol = OdeSolution {
        t: Vec::with_capacity(t_out.len()),
        y: Vec::with_capacity(t_out.len() * n),
        n,
        status: Status::Success,
        message: String::new(),
        stats: OdeStats::default(),
    };
    let at_t0 = |t: f64| (t - t0).abs() <= 2.0 * f64::EPSILON * t0.abs().max(t.abs());
    let k0 = t_out.iter().take_while(|&&t| at_t0(t)).count();
    for &t in &t_out[..k0] {
        sol.t.push(t);
        sol.y.extend_from_slice(y0);
    }
    if k0 == t_out.len() {
        return Ok(sol);
    }

    let mut f0 = vec![0.0; n];
    evaluate(&mut f, t0, y0, &mut f0)?;
    if let Some(e) = non_finite(t0, "derivative", &f0) {
        return Err(e);
    }
    let mut inv_w = vec![0.0; n];
    match set_inverse_weights(y0, s.rtol, &s.atol, &mut inv_w) {
        Ok(()) => {}
        Err(BadWeight::Zero(i)) => {
            sol.status = Status::ZeroErrorWeight;
            sol.message = zero_weight_message(t0, i);
            sol.stats.nfev = 1;
            return Ok(sol);
        }
        Err(BadWeight::NonFinite(_)) => unreachable!("y0 was checked finite"),
    }
    let h0 = s
        .first_step
        .unwrap_or_else(|| initial_step(t0, t_out[k0], &f0, &inv_w, s.rtol))
        .min(s.max_step)
        .max(s.min_step)
        * s.direction;

    let mut stepper = AdamsStepper::new(
        t0,
        y0,
        &f0,
        h0,
        s.rtol,
        s.atol,
        s.max_order,
        s.min_step,
        s.max_step,
        t_out[t_out.len() - 1],
    );
    let t_last = t_out[t_out.len() - 1];
    let t_stop = s.stop_at_last_output.then_some(t_last);
    let mut buf = f0;
    'outputs: for &t in &t_out[k0..] {
        while (stepper.nord.time() - t) * s.direction < 0.0 {
            if stepper.nsteps >= s.max_steps {
                sol.status = Status::MaxStepsReached;
                sol.message = format!(
                    "{} steps taken before reaching t = {t} (at t = {}, h = {:e}); raise \
                     max_steps",
                    stepper.nsteps,
                    stepper.nord.time(),
                    stepper.nord.step_size()
                );
                break 'outputs;
            }
            if let StepOutcome::Failed { status, message } =
                stepper.step(&mut f, reborrow(&mut solver), t_stop)?
            {
                sol.status = status;
                sol.message = message;
                break 'outputs;
            }
        }
        stepper.nord.interpolate(t, &mut buf);
        sol.t.push(t);
        sol.y.extend_from_slice(&buf);
    }
    sol.stats = OdeStats {
        nsteps: stepper.nsteps,
        nfev: stepper.nfev,
        nrejected: stepper.nrejected,
        ncorrector_failures: stepper.ncorrector_failures,
        order: stepper.last_order,
        max_order_used: stepper.max_order_used,
        last_step: stepper.last_step,
        stability_limited: stepper.stiffness.stability_limited(),
        bounded_steps: stepper.stiffness.bounded_steps,
        probes: stepper.stiffness.probes,
        rho: match stepper.chord.rho {
            Some(rho) if solver.is_some() => rho,
            _ => stepper.stiffness.latest_rho(),
        },
        setups: stepper.chord.setups,
        solves: stepper.chord.solves,
    };
    Ok(sol)
}

/// A shorter-lived `Option<&mut dyn LinearSolver>` (the trait object's lifetime is shortened at
/// the `&mut **s`, which `Option::as_deref_mut` cannot do).
fn reborrow<'a>(solver: &'a mut Option<&mut dyn LinearSolver>) -> Option<&'a mut dyn LinearSolver> {
    match solver {
        Some(s) => Some(&mut **s),
        None => None,
    }
}
