//! Timing of the Adams integrator on the two PBE benchmark cases of issue 2: the paper case
//! (P = 100, monodisperse, ternary kernel, the default rates law, to `30 / f_min`) and P = 100 000
//! to 600 s. Prints steps, evaluations, the best time of several runs and, for P = 100, the error
//! against the exact solution in tolerances at the distribution's scale.
//!
//! ```text
//! CARGO_TARGET_DIR=target-ode cargo run --release -p dispmix-pbe --example ode_pbe [-- max_order]
//! ```
//!
//! Environment: `CHORD` times the default method (the chord iteration of `pbe::solve` with
//! `Method::Adams`) instead of functional iteration; `REPS` runs of the P = 100 case (default 20;
//! P = 100 000 runs 3 times; the median is printed beside the best),
//! `SKIP_BIG` skips P = 100 000, `BIG_ONLY` runs P = 100 once, `PROFILE` also reports the time
//! spent in the right-hand side, `EXPORT_JSON=path` writes the P = 100 problem in the input format
//! of `crates/cli/src/bench/scipy_pbe.py` (for the scipy reference).

use std::time::Instant;

use pbe::exact::solve_exact;
use pbe::kernel::BreakupSolver;
use pbe::ode::{solve_adams, solve_adams_newton, AdamsOptions, Atol, OdeSolution};
use pbe::rates::rates_from_law;
use pbe::{CriticalStressLaw, FrequencyTable, Interpolation, Kernel, OutOfRange};

/// The default case's rates: `f(p) = F(sigma_cr(p))`, `sigma_cr = 9.57e3 * 96.6 (Rg/a)^-0.875`,
/// `p = 1.65 (Rg/a)^2.3`, F the placeholder table (linear interpolation, clamped).
fn paper_rates(classes: usize) -> Vec<f64> {
    let sigma: Vec<f64> = (0..=16)
        .map(|k| 1e3 * 10f64.powf(k as f64 / 4.0))
        .map(|s: f64| (s * 1e3).round() / 1e3)
        .collect();
    let freq: Vec<f64> = sigma
        .iter()
        .map(|&s| {
            if s <= 1e5 {
                10.0 * (s / 1e3).powf(-0.5)
            } else {
                (s / 1e5).powf(-4.0)
            }
        })
        .map(|f: f64| (f * 1e6).round() / 1e6)
        .collect();
    let table = FrequencyTable::new(sigma, freq).unwrap();
    let law = CriticalStressLaw {
        prefactor: 9.57e3 * (9.66e-20 / 1e-21),
        exponent: -0.875,
        kf: 1.65,
        df: 2.3,
    };
    let op = Kernel::Ternary.compile(classes).unwrap();
    rates_from_law(&op, &law, &table, Interpolation::Linear, OutOfRange::Clamp)
        .unwrap()
        .0
}

fn log_times(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let mut t = vec![0.0];
    t.extend((0..count).map(|k| lo * (hi / lo).powf(k as f64 / (count - 1) as f64)));
    t
}

fn run(
    classes: usize,
    t: &[f64],
    rates: &[f64],
    max_order: usize,
    reps: usize,
) -> (f64, OdeSolution) {
    let op = Kernel::Ternary.compile(classes).unwrap();
    let mut n0 = vec![0.0; classes];
    n0[classes - 1] = 1.0;
    let o = AdamsOptions {
        rtol: 1e-8,
        atol: Atol::Scalar(1e-12),
        max_order,
        max_steps: 5_000_000,
        ..AdamsOptions::default()
    };
    let chord = std::env::var_os("CHORD").is_some();
    let mut best = f64::INFINITY;
    let mut times = Vec::with_capacity(reps);
    let mut best_rhs = f64::INFINITY;
    let mut sol = None;
    for _ in 0..reps {
        let mut in_rhs = std::time::Duration::ZERO;
        let profile = std::env::var_os("PROFILE").is_some();
        let start = Instant::now();
        let rhs = |_t, n: &[f64], d: &mut [f64]| {
            if profile {
                let s = Instant::now();
                op.apply(rates, n, d);
                in_rhs += s.elapsed();
            } else {
                op.apply(rates, n, d);
            }
            Ok(())
        };
        let s = if chord {
            let mut solver = BreakupSolver::new(&op, rates);
            solve_adams_newton(rhs, &mut solver, 0.0, &n0, t, &o)
        } else {
            solve_adams(rhs, 0.0, &n0, t, &o)
        }
        .unwrap();
        let elapsed = start.elapsed().as_secs_f64();
        times.push(elapsed);
        best = best.min(elapsed);
        best_rhs = best_rhs.min(in_rhs.as_secs_f64());
        sol = Some(s);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "  {} runs: best {:.4} ms, median {:.4} ms",
        reps,
        best * 1e3,
        times[reps / 2] * 1e3
    );
    if std::env::var_os("PROFILE").is_some() {
        println!(
            "  time in the right-hand side (best run): {:.3} ms",
            best_rhs * 1e3
        );
    }
    (best, sol.unwrap())
}

fn main() {
    let max_order: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().unwrap())
        .unwrap_or(12);
    let classes = 100;
    let rates = paper_rates(classes);
    let big_only = std::env::var_os("BIG_ONLY").is_some();
    let f_max = rates.iter().cloned().fold(0.0, f64::max);
    let f_min = rates
        .iter()
        .cloned()
        .filter(|&r| r > 0.0)
        .fold(f64::INFINITY, f64::min);
    let t = log_times(1e-2, 30.0 / f_min, 200);
    if let Some(path) = std::env::var_os("EXPORT_JSON") {
        // The input of crates/cli/src/bench/scipy_pbe.py, for the scipy reference.
        let op = Kernel::Ternary.compile(classes).unwrap();
        let entries = op.entries();
        let list = |v: Vec<String>| format!("[{}]", v.join(","));
        let mut n0 = vec![0.0; classes];
        n0[classes - 1] = 1.0;
        let json = format!(
            "{{\"n0\":{},\"rates\":{},\"p\":{},\"q\":{},\"beta\":{},\"t_eval\":{},\
             \"rtol\":1e-8,\"atol\":1e-12,\"repeat\":3}}",
            list(n0.iter().map(|v| format!("{v:e}")).collect()),
            list(rates.iter().map(|v| format!("{v:e}")).collect()),
            list(entries.iter().map(|e| e.0.to_string()).collect()),
            list(entries.iter().map(|e| e.1.to_string()).collect()),
            list(entries.iter().map(|e| format!("{:e}", e.2)).collect()),
            list(t.iter().map(|v| format!("{v:e}")).collect()),
        );
        std::fs::write(path, json).unwrap();
    }
    println!(
        "P = 100: f_max = {f_max:.4e}, f_min = {f_min:.4e}, t_end = {:.4e}, f_max t_end = {:.0}",
        t[t.len() - 1],
        f_max * t[t.len() - 1]
    );
    let reps = std::env::var("REPS").map_or(20, |r| r.parse().unwrap());
    let (secs, sol) = run(
        classes,
        &t,
        &rates,
        max_order,
        if big_only { 1 } else { reps },
    );
    let op = Kernel::Ternary.compile(classes).unwrap();
    let mut n0 = vec![0.0; classes];
    n0[classes - 1] = 1.0;
    let (exact, _) = solve_exact(&op, &rates, &n0, &t);
    let (rtol, atol) = (1e-8, 1e-12);
    let errors: Vec<f64> = (0..t.len())
        .map(|k| {
            let (a, e) = (sol.y_at(k), &exact[k * classes..(k + 1) * classes]);
            let scale = rtol * e.iter().cloned().fold(0.0, f64::max) + atol;
            a.iter()
                .zip(e)
                .map(|(a, e)| (a - e).abs())
                .fold(0.0, f64::max)
                / scale
        })
        .collect();
    let (k_worst, worst) =
        errors.iter().enumerate().fold(
            (0, 0.0),
            |(kb, b), (k, &e)| if e > b { (k, e) } else { (kb, b) },
        );
    println!("P = 100: worst error at t = {:.4e}", t[k_worst]);
    println!(
        "P = 100: {:.3} ms, {} steps, {} nfev, {} rejected, {} corrector failures, max order {}, \
         stability_limited {}, bounded {} probes {} rho {:.4e}, setups {} solves {}, error \
         {worst:.2} tolerances, {:.3} us/step",
        secs * 1e3,
        sol.stats.nsteps,
        sol.stats.nfev,
        sol.stats.nrejected,
        sol.stats.ncorrector_failures,
        sol.stats.max_order_used,
        sol.stats.stability_limited,
        sol.stats.bounded_steps,
        sol.stats.probes,
        sol.stats.rho,
        sol.stats.setups,
        sol.stats.solves,
        secs / sol.stats.nsteps as f64 * 1e6
    );
    if std::env::var_os("SKIP_BIG").is_some() {
        return;
    }
    let classes = 100_000;
    let rates = paper_rates(classes);
    let t = log_times(1e-2, 600.0, 50);
    let (secs, sol) = run(classes, &t, &rates, max_order, 3);
    println!(
        "P = 100000: {:.3} s, {} steps, {} nfev, {} rejected, {} corrector failures, max order {}, \
         stability_limited {}, bounded {} probes {} rho {:.4e}, {:.3} ms/step",
        secs,
        sol.stats.nsteps,
        sol.stats.nfev,
        sol.stats.nrejected,
        sol.stats.ncorrector_failures,
        sol.stats.max_order_used,
        sol.stats.stability_limited,
        sol.stats.bounded_steps,
        sol.stats.probes,
        sol.stats.rho,
        secs / sol.stats.nsteps as f64 * 1e3
    );
}
