//! Regression: long runs held by stability (issue 2).
//!
//! On the paper's P = 100 population balance, LSODE's step and order selection, which sees only
//! the error estimates, drifted to orders 4 to 6 whose real stability intervals with one corrector
//! evaluation are 3 to 10 times shorter than that of P(EC)^2 at order 2 or 3, and took 17 055
//! steps and 19 858 evaluations; `stability_limited` stayed false because the instability showed
//! in the error test rather than in corrector failures. See [`super::stiffness`].

use super::*;
use crate::exact::solve_exact;
use crate::kernel::{BreakupOperator, BreakupSolver, Kernel};
use crate::rates::{rates_from_law, CriticalStressLaw, FrequencyTable, Interpolation, OutOfRange};

/// The default case: P = 100, monodisperse in the largest class, ternary kernel, rates
/// `f(p) = F(sigma_cr(p))` with `sigma_cr = 9.57e3 * 96.6 (Rg/a)^-0.875`, `p = 1.65 (Rg/a)^2.3`,
/// and the placeholder table `F = 10 (s / 1 kPa)^-0.5` up to 100 kPa, `(s / 100 kPa)^-4` above
/// (linear interpolation); outputs at 0 and 200 log-spaced times from 0.01 s to `30 / f_min`.
fn paper_case() -> (BreakupOperator, Vec<f64>, Vec<f64>, Vec<f64>) {
    let classes = 100;
    let sigma: Vec<f64> = (0..=16)
        .map(|k| (1e3 * 10f64.powf(k as f64 / 4.0) * 1e3).round() / 1e3)
        .collect();
    let frequency: Vec<f64> = sigma
        .iter()
        .map(|&s| {
            let f: f64 = if s <= 1e5 {
                10.0 * (s / 1e3).powf(-0.5)
            } else {
                (s / 1e5).powf(-4.0)
            };
            (f * 1e6).round() / 1e6
        })
        .collect();
    let table = FrequencyTable::new(sigma, frequency).unwrap();
    let law = CriticalStressLaw {
        prefactor: 9.57e3 * 96.6,
        exponent: -0.875,
        kf: 1.65,
        df: 2.3,
    };
    let op = Kernel::Ternary.compile(classes).unwrap();
    let (rates, _) =
        rates_from_law(&op, &law, &table, Interpolation::Linear, OutOfRange::Clamp).unwrap();
    let mut n0 = vec![0.0; classes];
    n0[classes - 1] = 1.0;
    let f_min = rates
        .iter()
        .cloned()
        .filter(|&r| r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let (t0, t1) = (1e-2, 30.0 / f_min);
    let mut t = vec![0.0];
    t.extend((0..200).map(|k| t0 * (t1 / t0).powf(k as f64 / 199.0)));
    (op, rates, n0, t)
}

/// `max_k max_p |a - e| / (rtol max_p e + atol)` against the exact solution at every output.
fn error_against_exact(
    sol: &OdeSolution,
    op: &BreakupOperator,
    rates: &[f64],
    n0: &[f64],
    t: &[f64],
    rtol: f64,
    atol: f64,
) -> f64 {
    let (exact, _) = solve_exact(op, rates, n0, t);
    let classes = n0.len();
    (0..t.len())
        .map(|k| {
            let (a, e) = (sol.y_at(k), &exact[k * classes..(k + 1) * classes]);
            let scale = rtol * e.iter().cloned().fold(0.0, f64::max) + atol;
            a.iter()
                .zip(e)
                .map(|(a, e)| (a - e).abs())
                .fold(0.0, f64::max)
                / scale
        })
        .fold(0.0, f64::max)
}

/// The paper's case at the case's tolerances (rtol 1e-8, atol 1e-12): at most 5000 steps and
/// 9000 evaluations (measured 3342 and 6532; LSODE's selection took 17 055 and 19 858), reported
/// as stability-limited, and within 20 tolerances of the exact solution at the distribution's
/// scale, `max_p |a - e| / (rtol max_p e + atol)` (measured 1.4).
#[test]
fn paper_case_takes_far_fewer_steps_and_stays_accurate() {
    let (op, rates, n0, t) = paper_case();
    let f_max = rates.iter().cloned().fold(0.0, f64::max);
    let f_min = rates
        .iter()
        .cloned()
        .filter(|&r| r > 0.0)
        .fold(f64::INFINITY, f64::min);
    assert!(
        (f_max - 0.0895).abs() < 1e-4 && (f_min - 8.0e-4).abs() < 1e-5,
        "{f_max} {f_min}"
    );
    let (rtol, atol) = (1e-8, 1e-12);
    let o = AdamsOptions {
        rtol,
        atol: Atol::Scalar(atol),
        ..AdamsOptions::default()
    };
    let rhs = |_t: f64, n: &[f64], dndt: &mut [f64]| -> RhsResult {
        op.apply(&rates, n, dndt);
        Ok(())
    };
    let sol = solve_adams(rhs, 0.0, &n0, &t, &o).unwrap();
    assert!(sol.success(), "{}", sol.message);
    let worst = error_against_exact(&sol, &op, &rates, &n0, &t, rtol, atol);
    println!("paper case: error {worst:.2} tolerances, {:?}", sol.stats);
    assert!(sol.stats.nsteps < 5000, "{} steps", sol.stats.nsteps);
    assert!(sol.stats.nfev < 9000, "{} evaluations", sol.stats.nfev);
    assert!(sol.stats.stability_limited);
    assert!(sol.stats.bounded_steps > sol.stats.nsteps * 4 / 5);
    assert!(worst < 20.0, "error {worst} tolerances");
}

/// The runs of `tests::step_sequence_matches_dlsode` follow LSODE because nothing of
/// [`super::stiffness`] acted on them: no probe, no bounded step (that test checks the numbers).
#[test]
fn dlsode_comparison_runs_never_probe_or_switch() {
    let riccati = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        out[0] = -y[0] * y[0];
        Ok(())
    };
    for rtol in [1e-10, 1e-6] {
        let o = AdamsOptions {
            rtol,
            atol: Atol::Scalar(1e-14),
            stop_at_last_output: false,
            ..AdamsOptions::default()
        };
        let t_out: Vec<f64> = (1..=20).map(|k| 0.5 * k as f64).collect();
        let sol = solve_adams(riccati, 0.0, &[1.0], &t_out, &o).unwrap();
        assert_eq!(
            (sol.stats.probes, sol.stats.bounded_steps),
            (0, 0),
            "{:?}",
            sol.stats
        );
        assert!(!sol.stats.stability_limited);
    }
    // The 10-component triangular system of the comparison (rates 0.1 ..= 2).
    let n = 10;
    let rhs = |_t: f64, y: &[f64], out: &mut [f64]| -> RhsResult {
        for i in 0..n {
            let diag = -(0.1 + 1.9 * i as f64 / (n - 1) as f64) * y[i];
            out[i] = diag
                + (i + 1..n)
                    .map(|j| 0.3 / (1 + j - i) as f64 * y[j])
                    .sum::<f64>();
        }
        Ok(())
    };
    let o = AdamsOptions {
        rtol: 1e-6,
        atol: Atol::Scalar(1e-12),
        stop_at_last_output: false,
        ..AdamsOptions::default()
    };
    let t_out: Vec<f64> = (1..=10).map(|k| 2.0 * k as f64).collect();
    let sol = solve_adams(rhs, 0.0, &[1.0; 10], &t_out, &o).unwrap();
    println!("triangular: {:?}", sol.stats);
    assert_eq!((sol.stats.nsteps, sol.stats.nfev), (288, 300));
    assert_eq!((sol.stats.probes, sol.stats.bounded_steps), (0, 0));
}

/// The same case with the corrector solved by the chord iteration and the exact triangular
/// solve: about 920 steps and 980 evaluations (a setup when `h l_0` changes by 30 %), within a
/// fraction of a tolerance of the exact solution, orders >= 3 held inside their intervals.
#[test]
fn paper_case_with_the_chord_iteration() {
    let (op, rates, n0, t) = paper_case();
    let (rtol, atol) = (1e-8, 1e-12);
    let o = AdamsOptions {
        rtol,
        atol: Atol::Scalar(atol),
        ..AdamsOptions::default()
    };
    let rhs = |_t: f64, n: &[f64], dndt: &mut [f64]| -> RhsResult {
        op.apply(&rates, n, dndt);
        Ok(())
    };
    let f_max = rates.iter().cloned().fold(0.0, f64::max);
    let mut solver = BreakupSolver::new(&op, &rates);
    let sol = solve_adams_newton(rhs, &mut solver, 0.0, &n0, &t, &o).unwrap();
    assert!(sol.success(), "{}", sol.message);
    let worst = error_against_exact(&sol, &op, &rates, &n0, &t, rtol, atol);
    println!(
        "paper case, chord: error {worst:.2} tolerances, {:?}",
        sol.stats
    );
    let s = &sol.stats;
    assert!(s.nsteps < 1200, "{} steps", s.nsteps);
    assert!(s.nfev < 1300, "{} evaluations", s.nfev);
    assert!(s.setups < s.nsteps / 2 && s.solves < s.nfev, "{s:?}");
    assert_eq!(s.rho, f_max);
    assert_eq!(s.bounded_steps + s.probes, 0);
    assert!(worst < 5.0, "error {worst} tolerances");
}
