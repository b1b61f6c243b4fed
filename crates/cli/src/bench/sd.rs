//! SD benchmarks: wall time per DEM time step over N = 12 ... 384 (the paper: 9.8 ms per step at
//! N = 48 on one core, growing about as N^2; targets here: <= 1 ms at N = 48 on one core,
//! <= 0.1 s at N = 384 on two), and faer's dense Cholesky of the grand resistance matrix
//! (n = 11N) beside LAPACK's dpotrf through scipy (OpenBLAS) on the same matrices in the same run.
//!
//! `DISPMIX_BENCH_SD_REFRESH=K` times the DEM steps with a full refresh every `K` steps instead
//! of the default 10 (the trade-off of `dem.far_field_refresh`, docs/dem.md).
//!
//! Sizes: `--quick` measures N <= 48, the default N <= 192; `DISPMIX_BENCH_SD_MAX_N=384` adds
//! the largest (a 4224 x 4224 matrix: some seconds per factorisation in Python's copy, and 230 MB
//! per DEM system).

use std::ops::ControlFlow;

use anyhow::{Context, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::{MatMut, Par};
use sd::aggregate::{generate, AggregateParams};
use sd::dem::{simulate_breakup, DemParams, ShearRamp};
use sd::hydro::{GrandResistance, HydroParams, Parallelism};

use super::{median_seconds, process_cpu_seconds, Report, Row};

const SCIPY_SCRIPT: &str = include_str!("scipy_sd.py");
const SIZES: [usize; 6] = [12, 24, 48, 96, 192, 384];

fn row(case: String, solver: &str, seconds: f64, nsteps: Option<usize>, note: String) -> Row {
    Row {
        case,
        solver: solver.into(),
        seconds,
        nfev: None,
        nsteps,
        error_in_tolerances: None,
        note,
    }
}

/// Stress at which the per-step time is measured, Pa: the order of the critical stresses of the
/// campaign (the paper's Fig. 8), where the agglomerate turns and restructures.
const BENCH_STRESS: f64 = 5e4;

/// Wall time per DEM step in a campaign's steady state, over `steps` steps (rounded up to whole
/// far-field refresh periods, 10 steps, so that every measured step carries its share of a
/// refresh) after an untimed warm-up of two periods (the first pair search, refresh and
/// factorisation, buffers touched for the first time, the contacts settling into their JKR
/// overlap). A run of a campaign lasts 1e4 to 1e5 steps, so its start-up is negligible there; timed
/// from the first step, a run of a few hundred steps at N = 48 counted it into every step.
pub(crate) fn dem_step_seconds(
    x: &[[f64; 3]],
    parallelism: Parallelism,
    steps: usize,
) -> Result<f64> {
    Ok(dem_step_times(x, parallelism, steps)?.0)
}

/// Steps between full refreshes of the timed DEM runs: `DISPMIX_BENCH_SD_REFRESH`, else the
/// default 10.
fn refresh_interval() -> Result<usize> {
    match std::env::var("DISPMIX_BENCH_SD_REFRESH") {
        Ok(v) => v.parse().ok().filter(|&k: &usize| k >= 1).with_context(|| {
            format!("DISPMIX_BENCH_SD_REFRESH must be an integer >= 1, got {v:?}")
        }),
        Err(_) => Ok(DemParams::default().far_field_refresh),
    }
}

/// [`dem_step_seconds`] and the process CPU time per step over the same steps (summed over
/// threads; on a shared machine it is inflated far less than the wall time).
fn dem_step_times(x: &[[f64; 3]], parallelism: Parallelism, steps: usize) -> Result<(f64, f64)> {
    let params = DemParams {
        parallelism,
        far_field_refresh: refresh_interval()?,
        ..DemParams::default()
    };
    params.validate()?;
    let period = params.far_field_refresh;
    let warm_up = 2 * period;
    let timed = steps.max(1).div_ceil(period) * period;
    let ramp = ShearRamp {
        initial_stress: BENCH_STRESS,
        stress_rate: 1e3,
        max_time: (warm_up + timed) as f64 * params.dt * (1.0 - 1e-9),
        record_every: warm_up,
        ..ShearRamp::default()
    };
    let mut started = None;
    let r = simulate_breakup(x, &params, &ramp, &mut |p| {
        if p.step == warm_up {
            started = Some((std::time::Instant::now(), process_cpu_seconds()));
        }
        ControlFlow::Continue(())
    })?;
    let (wall, cpu) = started.context("the warm-up did not complete")?;
    let m = (r.steps - warm_up).max(1) as f64;
    Ok((
        wall.elapsed().as_secs_f64() / m,
        (process_cpu_seconds() - cpu) / m,
    ))
}

/// The grand resistance matrix (11N x 11N, column-major) of an agglomerate.
fn grand_resistance(x: &[[f64; 3]]) -> Result<Vec<f64>> {
    let params = HydroParams {
        min_gap: DemParams::default().contact.min_approach / DemParams::default().contact.radius,
        // The generator's contacts sit at zero gap to rounding (a few 1e-16 radii either side).
        overlap_tolerance: 1e-9,
        ..HydroParams::default()
    };
    let mut g = GrandResistance::new(x.len(), params)?;
    g.update(x, true)?;
    Ok(g.dense_matrix())
}

/// Median time of faer's in-place Cholesky of `a` (n x n), and the factor.
fn faer_cholesky(a: &[f64], n: usize, par: Par, budget: f64) -> Result<(f64, Vec<f64>)> {
    let mut buf = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, par, Default::default()));
    let mut work = a.to_vec();
    let mut failed = None;
    let (t, ()) = median_seconds(3, budget, || {
        work.copy_from_slice(a);
        let m = MatMut::from_column_major_slice_mut(&mut work, n, n);
        if let Err(e) = cholesky_in_place(
            m,
            Default::default(),
            par,
            MemStack::new(&mut buf),
            Default::default(),
        ) {
            failed = Some(format!("{e:?}"));
        }
    });
    if let Some(e) = failed {
        anyhow::bail!("faer Cholesky of the {n} x {n} grand resistance failed: {e}");
    }
    // The copy includes the time to restore the matrix; measured separately it is ~1 % at n = 528.
    Ok((t, work))
}

fn gflops(n: usize, seconds: f64) -> f64 {
    (n as f64).powi(3) / 3.0 / seconds / 1e9
}

pub(super) fn bench(quick: bool) -> Result<Report> {
    let max_n = std::env::var("DISPMIX_BENCH_SD_MAX_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(if quick { 48 } else { 192 });
    let budget = if quick { 0.2 } else { 1.0 };
    let dir = tempfile::tempdir()?;
    let mut rows = Vec::new();
    let mut matrices = Vec::new();
    let mut faer_rows = Vec::new();
    // Warm-up: the lubrication table is built once per process on first use.
    dem_step_seconds(
        &generate(6, AggregateParams::default())?.positions,
        Parallelism::Sequential,
        2,
    )?;
    for &n in SIZES.iter().filter(|&&n| n <= max_n) {
        let agg = generate(n, AggregateParams::default())?;
        let x = &agg.positions;
        // Per-step DEM time: one core always; both cores (rayon) from N = 96.
        let steps = if n <= 48 {
            200
        } else if n <= 96 {
            50
        } else {
            20
        };
        let steps = if quick { steps / 4 } else { steps };
        let (t1, c1) = dem_step_times(x, Parallelism::Sequential, steps)?;
        let paper = 9.8e-3 * (n as f64 / 48.0).powi(2);
        rows.push(row(
            format!("DEM step N={n}"),
            "dispmix 1 thread",
            t1,
            Some(steps),
            format!(
                "CPU {:.3} ms/step; paper 9.8 ms at N=48 (~N^2: {:.3} ms here): {:.1}x{}",
                c1 * 1e3,
                paper * 1e3,
                paper / t1,
                if n == 48 { "; target <= 1 ms" } else { "" }
            ),
        ));
        if n >= 96 {
            let (t2, c2) = dem_step_times(x, Parallelism::Rayon, steps)?;
            rows.push(row(
                format!("DEM step N={n}"),
                &format!("dispmix rayon ({})", rayon::current_num_threads()),
                t2,
                Some(steps),
                format!(
                    "CPU {:.3} ms/step (all threads); {:.2}x vs 1 thread{}",
                    c2 * 1e3,
                    t1 / t2,
                    if n == 384 { "; target <= 0.1 s" } else { "" }
                ),
            ));
        }
        // Dense Cholesky of the grand resistance matrix, n = 11N.
        let dim = 11 * n;
        let a = grand_resistance(x)?;
        let par = if n >= 96 { Par::rayon(0) } else { Par::Seq };
        let (t, factor) = faer_cholesky(&a, dim, par, budget)?;
        let (mpath, fpath) = (
            dir.path().join(format!("r{n}.bin")),
            dir.path().join(format!("l{n}.bin")),
        );
        write_f64(&mpath, &a)?;
        write_f64(&fpath, &factor)?;
        matrices.push(serde_json::json!({
            "n": dim,
            "matrix": mpath,
            "factor": fpath,
        }));
        faer_rows.push(rows.len());
        rows.push(row(
            format!("Cholesky n={dim} (N={n})"),
            if n >= 96 {
                "faer rayon"
            } else {
                "faer 1 thread"
            },
            t,
            None,
            format!("{:.2} GFLOP/s", gflops(dim, t)),
        ));
    }
    match scipy_reference(&matrices, if quick { 3 } else { 7 }) {
        Ok(reference) => {
            let results = reference["results"].as_array().cloned().unwrap_or_default();
            for (k, r) in results.iter().enumerate() {
                let dim = r["n"].as_u64().unwrap_or(0) as usize;
                let seconds = r["seconds"].as_f64().unwrap_or(f64::NAN);
                // Each LAPACK row goes right after its faer row; earlier insertions shift them.
                let at = faer_rows[k] + k;
                let faer_t = rows[at].seconds;
                rows[at].note = format!("{}; {:.2}x vs LAPACK", rows[at].note, seconds / faer_t);
                rows.insert(
                    at + 1,
                    row(
                        format!("Cholesky n={dim} (N={})", dim / 11),
                        "LAPACK dpotrf (scipy)",
                        seconds,
                        None,
                        format!(
                            "{:.2} GFLOP/s; {} {}; residual {:.1e}; |L_faer - L_lapack| {:.1e}",
                            gflops(dim, seconds),
                            reference["blas"].as_str().unwrap_or("?"),
                            reference["scipy"].as_str().unwrap_or("?"),
                            r["residual"].as_f64().unwrap_or(f64::NAN),
                            r["factor_difference"].as_f64().unwrap_or(f64::NAN),
                        ),
                    ),
                );
            }
        }
        Err(e) => rows.push(row(
            "Cholesky".into(),
            "LAPACK dpotrf (scipy)",
            f64::NAN,
            None,
            format!("not measured: {e:#}"),
        )),
    }
    Ok(Report {
        stage: "sd".into(),
        // A shared machine inflates every time: say how loaded it was.
        machine: format!(
            "{}, load average {}; DEM: full refresh every {} steps",
            super::machine(),
            super::load_average(),
            refresh_interval()?
        ),
        rows,
    })
}

fn write_f64(path: &std::path::Path, data: &[f64]) -> Result<()> {
    let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))
}

/// Runs the scipy script (with `$DISPMIX_PYTHON`, else `python3`) on the written matrices.
fn scipy_reference(matrices: &[serde_json::Value], repeat: usize) -> Result<serde_json::Value> {
    let input = serde_json::json!({ "repeat": repeat, "matrices": matrices });
    super::run_python_script(SCIPY_SCRIPT, &input)
}
