//! The population balance driver: checks a problem, integrates it, and reports moments and the
//! mass balance.

use crate::error::{check_non_negative, PbeError};
use crate::exact::solve_exact;
use crate::kernel::{BreakupSolver, Kernel};
use crate::moments::Moments;
use crate::ode::{solve_adams, solve_adams_newton, AdamsOptions, Atol, Status};
use crate::rates::check_rates;

/// How to integrate.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// The variable-step, variable-order Adams-Moulton integrator of [`crate::ode`] (the paper's
    /// LSODE Adams formulas), its corrector solved by the chord iteration of
    /// [`crate::ode::newton`] with the exact Jacobian: the breakup matrix is triangular, so each
    /// solve is a back substitution in O(P) ([`crate::kernel::BreakupOperator::solve_shifted`]),
    /// and its spectral radius is `max_p f_p`, which keeps orders >= 3 inside their stability
    /// intervals. Same tolerances, same error control as [`Method::AdamsFunctional`], steps no
    /// longer bounded by the functional iteration.
    Adams {
        /// Relative tolerance (default 1e-8).
        rtol: f64,
        /// Absolute tolerance, in the units of `n` (default 1e-12).
        atol: f64,
        /// Highest order, 1 ..= 12 (default 12).
        max_order: usize,
        /// Largest number of steps (default 500 000).
        max_steps: usize,
    },
    /// The same Adams-Moulton formulas with LSODE's functional iteration (`MF = 10`, the paper's
    /// setting), and the stability-bounded mode of [`crate::ode::stiffness`].
    AdamsFunctional {
        /// Relative tolerance (default 1e-8).
        rtol: f64,
        /// Absolute tolerance, in the units of `n` (default 1e-12).
        atol: f64,
        /// Highest order, 1 ..= 12 (default 12).
        max_order: usize,
        /// Largest number of steps (default 500 000).
        max_steps: usize,
    },
    /// The exact solution of the linear triangular system (see [`crate::exact`]).
    Exact,
}

impl Default for Method {
    fn default() -> Self {
        Method::Adams {
            rtol: 1e-8,
            atol: 1e-12,
            max_order: 12,
            max_steps: 500_000,
        }
    }
}

impl Method {
    /// The name used in files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Adams { .. } => "adams",
            Method::AdamsFunctional { .. } => "adams-functional",
            Method::Exact => "exact",
        }
    }
}

/// A fragmentation problem: the initial distribution, the breakup frequencies and the kernel.
#[derive(Clone, Debug, PartialEq)]
pub struct PbeProblem {
    /// Initial number concentration of each class, index `p - 1`.
    pub n0: Vec<f64>,
    /// Breakup frequency of each class, 1/s, index `p - 1`; zero where the kernel cannot break.
    pub rates: Vec<f64>,
    /// The fragment distribution.
    pub kernel: Kernel,
}

/// What the integration did.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveInfo {
    /// `"adams"`, `"adams-functional"` or `"exact"`.
    pub method: &'static str,
    /// Whether every requested time was reached.
    pub success: bool,
    /// Why not, when `success` is false.
    pub message: String,
    /// Right-hand-side evaluations (operator applications for the exact method).
    pub nfev: usize,
    /// Steps taken (sub-intervals for the exact method).
    pub nsteps: usize,
    /// Steps rejected by the error test.
    pub nrejected: usize,
    /// Whether the Adams step size was limited by stability rather than accuracy (`h max f` at the
    /// stability boundary of the order used, for most of the last 100 steps); see
    /// [`crate::ode::OdeStats`] and `ode/stability.rs`.
    pub stability_limited: bool,
    /// Largest relative deviation of the total mass `M1` from its initial value.
    pub max_mass_error: f64,
}

/// The solution at the requested times.
#[derive(Clone, Debug, PartialEq)]
pub struct PbeSolution {
    /// Output times, s.
    pub t: Vec<f64>,
    /// Number concentrations, row-major `len(t) x P`: `n[k * P + p - 1]` is `n_p(t_k)`.
    pub n: Vec<f64>,
    /// Number of classes `P`.
    pub classes: usize,
    /// Moments at each output time.
    pub moments: Vec<Moments>,
    /// Integration statistics and the mass balance.
    pub info: SolveInfo,
}

impl PbeSolution {
    /// The distribution at output `k`.
    pub fn at(&self, k: usize) -> &[f64] {
        &self.n[k * self.classes..(k + 1) * self.classes]
    }
}

/// Integrates eqs. 12-13 from `t = 0` to each time in `t_eval` (non-decreasing, `>= 0`).
pub fn solve(
    problem: &PbeProblem,
    t_eval: &[f64],
    method: &Method,
) -> Result<PbeSolution, PbeError> {
    let classes = problem.n0.len();
    if classes < 1 {
        return Err(PbeError::invalid(
            "n0",
            "needs at least one class (P >= 1), got 0",
        ));
    }
    check_non_negative("n0", &problem.n0)?;
    let op = problem.kernel.compile(classes)?;
    check_rates(&op, &problem.rates)?;
    check_times(t_eval)?;

    let (t, n, mut info) = match *method {
        Method::Exact => {
            let (n, stats) = solve_exact(&op, &problem.rates, &problem.n0, t_eval);
            let info = SolveInfo {
                method: "exact",
                success: true,
                message: String::new(),
                nfev: stats.operator_applications,
                nsteps: stats.intervals,
                nrejected: 0,
                stability_limited: false,
                max_mass_error: 0.0,
            };
            (t_eval.to_vec(), n, info)
        }
        Method::Adams {
            rtol,
            atol,
            max_order,
            max_steps,
        }
        | Method::AdamsFunctional {
            rtol,
            atol,
            max_order,
            max_steps,
        } => {
            let opts = AdamsOptions {
                rtol,
                atol: Atol::Scalar(atol),
                max_order,
                max_steps,
                ..AdamsOptions::default()
            };
            let rates = &problem.rates;
            let rhs = |_t: f64, n: &[f64], dndt: &mut [f64]| {
                op.apply(rates, n, dndt);
                Ok(())
            };
            let sol = if let Method::Adams { .. } = method {
                let mut solver = BreakupSolver::new(&op, rates);
                solve_adams_newton(rhs, &mut solver, 0.0, &problem.n0, t_eval, &opts)?
            } else {
                solve_adams(rhs, 0.0, &problem.n0, t_eval, &opts)?
            };
            let info = SolveInfo {
                method: method.name(),
                success: sol.status == Status::Success,
                message: sol.message.clone(),
                nfev: sol.stats.nfev,
                nsteps: sol.stats.nsteps,
                nrejected: sol.stats.nrejected,
                stability_limited: sol.stats.stability_limited,
                max_mass_error: 0.0,
            };
            (sol.t, sol.y, info)
        }
    };
    let moments: Vec<Moments> = n.chunks_exact(classes).map(Moments::of).collect();
    let mass0 = Moments::of(&problem.n0).mass;
    if mass0 > 0.0 {
        info.max_mass_error = moments
            .iter()
            .map(|m| ((m.mass - mass0) / mass0).abs())
            .fold(0.0, f64::max);
    }
    Ok(PbeSolution {
        t,
        n,
        classes,
        moments,
        info,
    })
}

fn check_times(t_eval: &[f64]) -> Result<(), PbeError> {
    if t_eval.is_empty() {
        return Err(PbeError::invalid("t_eval", "needs at least one time"));
    }
    for (i, &t) in t_eval.iter().enumerate() {
        if !(t.is_finite() && t >= 0.0) {
            return Err(PbeError::invalid(
                format!("t_eval[{i}]"),
                format!("times must be finite and >= 0 (the initial state is at t = 0), got {t}"),
            ));
        }
        if i > 0 && t < t_eval[i - 1] {
            return Err(PbeError::invalid(
                format!("t_eval[{i}]"),
                format!(
                    "times must be non-decreasing, got {t} after {}",
                    t_eval[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A paper-like problem: monodisperse P = 100, rates rising steeply with size.
    fn paper_like(classes: usize) -> PbeProblem {
        let rates = (1..=classes)
            .map(|p| {
                if p >= 4 {
                    2e-3 * (p as f64 / 4.0).powf(2.2)
                } else {
                    0.0
                }
            })
            .collect();
        let mut n0 = vec![0.0; classes];
        n0[classes - 1] = 1.0;
        PbeProblem {
            n0,
            rates,
            kernel: Kernel::Ternary,
        }
    }

    fn log_times(lo: f64, hi: f64, count: usize) -> Vec<f64> {
        let mut t: Vec<f64> = (0..count)
            .map(|k| lo * (hi / lo).powf(k as f64 / (count - 1) as f64))
            .collect();
        t.insert(0, 0.0);
        t
    }

    /// Adams agrees with the exact solution within a small multiple of the tolerance, measured
    /// against the scale of the distribution at each time (`rtol max_p n_p(t) + atol`): a class
    /// that has decayed keeps the absolute error it picked up while it was large, as in LSODE.
    #[test]
    fn adams_matches_exact_within_tolerance() {
        for kernel in [Kernel::Ternary, Kernel::BinaryUniform] {
            let mut problem = paper_like(100);
            if kernel == Kernel::BinaryUniform {
                problem.rates[1] = 1e-3;
                problem.rates[2] = 1.5e-3;
            }
            problem.kernel = kernel.clone();
            let t = log_times(1e-2, 1e4, 25);
            let exact = solve(&problem, &t, &Method::Exact).unwrap();
            for (rtol, newton) in [1e-6, 1e-8, 1e-10]
                .into_iter()
                .flat_map(|r| [(r, true), (r, false)])
            {
                let atol = 1e-14;
                let method = if newton {
                    Method::Adams {
                        rtol,
                        atol,
                        max_order: 12,
                        max_steps: 1_000_000,
                    }
                } else {
                    Method::AdamsFunctional {
                        rtol,
                        atol,
                        max_order: 12,
                        max_steps: 1_000_000,
                    }
                };
                let adams = solve(&problem, &t, &method).unwrap();
                assert!(adams.info.success, "{}", adams.info.message);
                let worst = (0..t.len())
                    .map(|k| {
                        let (a, e) = (adams.at(k), exact.at(k));
                        let scale = rtol * e.iter().cloned().fold(0.0, f64::max) + atol;
                        let err = a
                            .iter()
                            .zip(e)
                            .map(|(a, e)| (a - e).abs())
                            .fold(0.0, f64::max);
                        err / scale
                    })
                    .fold(0.0, f64::max);
                println!(
                    "{kernel:?} {} rtol={rtol:e}: worst error / tolerance = {worst:.2}, {} steps",
                    method.name(),
                    adams.info.nsteps
                );
                assert!(
                    worst < 20.0,
                    "{kernel:?} rtol={rtol}: error {worst} tolerances"
                );
            }
        }
    }

    /// The exact method conserves mass to 1e-10 (the bound), here far better.
    #[test]
    fn exact_conserves_mass() {
        let problem = paper_like(100);
        let t = log_times(1e-3, 1e5, 40);
        let sol = solve(&problem, &t, &Method::Exact).unwrap();
        assert!(
            sol.info.max_mass_error <= 1e-12,
            "{}",
            sol.info.max_mass_error
        );
        // The asymptote: everything in p < 4.
        let last = sol.moments.last().unwrap();
        assert!(last.fine_mass_fraction > 1.0 - 1e-9, "{last:?}");
    }

    /// Classes that cannot break are only born: starting with mass in p < 4 only, nothing moves.
    #[test]
    fn unbreakable_classes_stay_put() {
        let mut problem = paper_like(10);
        problem.n0 = vec![1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for method in [Method::Exact, Method::default()] {
            let sol = solve(&problem, &[0.0, 1.0, 1e3], &method).unwrap();
            for k in 0..3 {
                assert_eq!(sol.at(k), &problem.n0[..], "{method:?}");
            }
        }
    }

    #[test]
    fn bad_problems_name_the_argument() {
        let good = paper_like(20);
        let t = [0.0, 1.0];
        let cases: Vec<(PbeProblem, &[f64], &str)> = vec![
            (
                PbeProblem {
                    n0: vec![],
                    ..good.clone()
                },
                &t,
                "n0",
            ),
            (
                PbeProblem {
                    rates: vec![0.0; 19],
                    ..good.clone()
                },
                &t,
                "rates",
            ),
            (
                PbeProblem {
                    n0: {
                        let mut n = good.n0.clone();
                        n[3] = f64::NAN;
                        n
                    },
                    ..good.clone()
                },
                &t,
                "n0[3]",
            ),
            (good.clone(), &[0.0, 2.0, 1.0], "t_eval[2]"),
            (good.clone(), &[-1.0], "t_eval[0]"),
            (good.clone(), &[], "t_eval"),
        ];
        for (problem, t, name) in cases {
            let err = solve(&problem, t, &Method::Exact).unwrap_err().to_string();
            assert!(err.starts_with(name), "expected {name}: {err}");
        }
        let err = solve(
            &good,
            &t,
            &Method::Adams {
                rtol: -1.0,
                atol: 1e-12,
                max_order: 12,
                max_steps: 10,
            },
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("rtol"), "{err}");
    }
}
