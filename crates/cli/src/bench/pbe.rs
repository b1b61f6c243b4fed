//! PBE benchmarks: the paper case (P = 100, monodisperse, A_H = 9.66e-20 J, to the asymptote) with
//! our Adams-Moulton solvers (corrector by chord iteration, the default, and by functional
//! iteration) and the exact one beside scipy's LSODA and VODE-Adams on the same equations and
//! tolerances; and P = 100 000 classes with the ternary kernel. Wall times are medians; CPU times
//! (all threads) are means per run, given because the machine may be shared.
//!
//! The paper case times both sides by the same rule: one untimed warm-up run, then runs until at
//! least [`PAPER_MIN_RUNS`] of them and at least the budget (1 s, 0.2 s with `--quick`) have
//! passed, each solver on its own; the median wall time of those runs and their mean CPU time.
//! scipy runs in its own process (`scipy_pbe.py`), on the problem built here (the same `n0`,
//! rates, kernel entries, output times, `rtol` and `atol`), its right-hand side a sparse
//! matrix-vector product.

use anyhow::Result;
use pbe::{Method, PbeProblem};

use super::{median_and_cpu_seconds, Report, Row};
use crate::case::Case;
use crate::stages::pbe::PbeSettings;

const SCIPY_SCRIPT: &str = include_str!("scipy_pbe.py");
const PAPER_HAMAKER: f64 = 9.66e-20;
/// Fewest timed runs of each solver on the paper case (ours and scipy's alike).
const PAPER_MIN_RUNS: usize = 5;

fn error_in_tolerances(y: &[f64], exact: &[f64], rtol: f64, atol: f64) -> f64 {
    y.iter()
        .zip(exact)
        .map(|(a, e)| (a - e).abs() / (rtol * e.abs() + atol))
        .fold(0.0, f64::max)
}

pub(super) fn bench(quick: bool) -> Result<Report> {
    let budget = if quick { 0.2 } else { 1.0 };
    let mut rows = Vec::new();

    // The paper case, from the default case file.
    let case = Case::default();
    let settings = PbeSettings::resolve(&case.pbe)?;
    let (rates, _, _) = settings.rates_for(PAPER_HAMAKER)?;
    let t = settings.times_for(&rates);
    let problem = PbeProblem {
        n0: settings.n0.clone(),
        rates,
        kernel: settings.kernel.clone(),
    };
    let (rtol, atol) = (case.pbe.rtol, case.pbe.atol);
    let label = format!("paper P=100, t_end={:.2e} s", t[t.len() - 1]);
    // One untimed warm-up run before each timing, as for scipy.
    let timed = |method: &Method| {
        let _ = pbe::solve(&problem, &t, method);
        median_and_cpu_seconds(PAPER_MIN_RUNS, budget, || pbe::solve(&problem, &t, method))
    };
    let (t_exact, cpu_exact, exact) = timed(&Method::Exact);
    let exact = exact?;
    let exact_final = exact.at(exact.t.len() - 1).to_vec();
    let adams_method = Method::Adams {
        rtol,
        atol,
        max_order: 12,
        max_steps: 5_000_000,
    };
    let functional_method = Method::AdamsFunctional {
        rtol,
        atol,
        max_order: 12,
        max_steps: 5_000_000,
    };
    let adams_row = |method: &Method| -> Result<(Row, f64)> {
        let (wall, cpu, sol) = timed(method);
        let sol = sol?;
        let err = error_in_tolerances(sol.at(sol.t.len() - 1), &exact_final, rtol, atol);
        let row = Row {
            case: label.clone(),
            solver: format!("dispmix {}", method.name()),
            seconds: wall,
            nfev: Some(sol.info.nfev),
            nsteps: Some(sol.info.nsteps),
            error_in_tolerances: Some(err),
            note: format!(
                "cpu {:.4} ms; rtol {rtol:e}, atol {atol:e}{}",
                cpu * 1e3,
                if sol.info.stability_limited {
                    "; stability-limited"
                } else {
                    ""
                }
            ),
        };
        Ok((row, wall))
    };
    let (mut newton_row, t_adams) = adams_row(&adams_method)?;
    newton_row.note = format!("chord iteration; {}; target <= 5 ms", newton_row.note);
    let (mut functional_row, t_functional) = adams_row(&functional_method)?;
    functional_row.note = format!("functional iteration; {}", functional_row.note);
    let exact_row = Row {
        case: label.clone(),
        solver: "dispmix exact".into(),
        seconds: t_exact,
        nfev: Some(exact.info.nfev),
        nsteps: Some(exact.info.nsteps),
        error_in_tolerances: Some(0.0),
        note: format!(
            "cpu {:.4} ms; uniformization; mass error {:.1e}",
            cpu_exact * 1e3,
            exact.info.max_mass_error
        ),
    };

    let mut speedups = Vec::new();
    let mut functional_speedups = Vec::new();
    match scipy_reference(&problem, &t, rtol, atol, PAPER_MIN_RUNS, budget) {
        Ok(reference) => {
            for (name, key) in [("scipy LSODA", "lsoda"), ("scipy vode adams", "vode_adams")] {
                let r = &reference[key];
                let seconds = r["seconds"].as_f64().unwrap_or(f64::NAN);
                let cpu = r["cpu_seconds"].as_f64().unwrap_or(f64::NAN);
                let y: Vec<f64> = serde_json::from_value(r["y_final"].clone())?;
                speedups.push(format!("{:.0}x vs {name}", seconds / t_adams));
                functional_speedups.push(format!("{:.0}x vs {name}", seconds / t_functional));
                rows.push(Row {
                    case: label.clone(),
                    solver: name.into(),
                    seconds,
                    nfev: r["nfev"].as_u64().map(|v| v as usize),
                    nsteps: None,
                    error_in_tolerances: Some(error_in_tolerances(&y, &exact_final, rtol, atol)),
                    note: format!(
                        "cpu {:.4} ms; scipy {}, sparse RHS; median of {} runs",
                        cpu * 1e3,
                        reference["scipy"].as_str().unwrap_or("?"),
                        r["runs"].as_u64().unwrap_or(0)
                    ),
                });
            }
        }
        Err(e) => rows.push(Row {
            case: label.clone(),
            solver: "scipy (reference)".into(),
            seconds: f64::NAN,
            nfev: None,
            nsteps: None,
            error_in_tolerances: None,
            note: format!("not measured: {e:#}"),
        }),
    }
    if !speedups.is_empty() {
        newton_row.note = format!("{}; {}", newton_row.note, speedups.join(", "));
        functional_row.note = format!(
            "{}; {}",
            functional_row.note,
            functional_speedups.join(", ")
        );
    }
    rows.insert(0, exact_row);
    rows.insert(0, functional_row);
    rows.insert(0, newton_row);

    // P = 100 000 with the ternary kernel and the default law for the rates.
    let mut big = case.clone();
    big.pbe.classes = 100_000;
    big.pbe.initial_size = 100_000;
    big.pbe.times_count = 50;
    big.pbe.t_end = BIG_T_END;
    let settings = PbeSettings::resolve(&big.pbe)?;
    let (rates, _, _) = settings.rates_for(PAPER_HAMAKER)?;
    let t = settings.times_for(&rates);
    let problem = PbeProblem {
        n0: settings.n0.clone(),
        rates,
        kernel: settings.kernel.clone(),
    };
    for (method, note) in [
        (&adams_method, "chord iteration; target < 1 s"),
        (&functional_method, "functional iteration"),
    ] {
        let (seconds, cpu, sol) =
            median_and_cpu_seconds(3, budget, || pbe::solve(&problem, &t, method));
        let sol = sol?;
        rows.push(Row {
            case: format!("P=100000 ternary, t_end={BIG_T_END:.0} s"),
            solver: format!("dispmix {}", method.name()),
            seconds,
            nfev: Some(sol.info.nfev),
            nsteps: Some(sol.info.nsteps),
            error_in_tolerances: None,
            note: format!(
                "{note}; cpu {:.1} ms; mean size {:.1} -> {:.2}; mass error {:.1e}",
                cpu * 1e3,
                sol.moments[0].mean_size,
                sol.moments[sol.moments.len() - 1].mean_size,
                sol.info.max_mass_error
            ),
        });
    }

    Ok(Report {
        stage: "pbe".into(),
        machine: super::machine(),
        rows,
    })
}

/// Horizon of the P = 100 000 benchmark, s: a ten-minute mixing cycle.
const BIG_T_END: f64 = 600.0;

/// Runs the scipy script (with `$DISPMIX_PYTHON`, else `python3`) on the same problem, timing each
/// solver by the module's rule: a warm-up run, then at least `repeat` runs and `budget` seconds.
fn scipy_reference(
    problem: &PbeProblem,
    t: &[f64],
    rtol: f64,
    atol: f64,
    repeat: usize,
    budget: f64,
) -> Result<serde_json::Value> {
    let op = problem.kernel.compile(problem.n0.len())?;
    let entries = op.entries();
    let input = serde_json::json!({
        "n0": problem.n0,
        "rates": problem.rates,
        "p": entries.iter().map(|e| e.0).collect::<Vec<_>>(),
        "q": entries.iter().map(|e| e.1).collect::<Vec<_>>(),
        "beta": entries.iter().map(|e| e.2).collect::<Vec<_>>(),
        "t_eval": t,
        "rtol": rtol,
        "atol": atol,
        "repeat": repeat,
        "budget": budget,
    });
    super::run_python_script(SCIPY_SCRIPT, &input)
}
