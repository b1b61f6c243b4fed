//! Flow-solver benchmarks through the public solver API: time per rotor position (quasi-steady,
//! warm-started from the previous position as in a sweep) and per transient step on the mixer
//! meshes, against the target (at most 1.8 s per step on 2 cores at ~180k cells; the
//! paper's Fluent run took 9.2 s per step on 4 cores at 183,680 cells).

use std::time::Instant;

use anyhow::Result;
use flow::geometry::MixerGeometry;
use flow::solver::{FlowParams, QuasiSteadySolver, TransientSolver};
use flow::NoProgress;

use super::{Report, Row};
use crate::case::Case;
use crate::stages::flow::{run, RunOptions};

/// The paper's time step, s.
const DT: f64 = 1e-3;

pub(super) fn bench(quick: bool, full: bool) -> Result<Report> {
    let mut resolutions = vec![1.0];
    if full {
        resolutions.extend([1.5, 2.12, 3.0]);
    }
    let repeats = if quick { 2 } else { 4 };
    let params = FlowParams {
        power_law_index: 0.2,
        ..Default::default()
    };
    let mut rows = Vec::new();
    for r in resolutions {
        let geo = MixerGeometry {
            resolution: r,
            ..Default::default()
        };
        let t0 = Instant::now();
        let mesh = geo.mesh()?;
        let mesh_seconds = t0.elapsed().as_secs_f64();
        let cells = mesh.n_cells();
        let mut qs = QuasiSteadySolver::new(mesh.clone(), params.clone())?;
        let t0 = Instant::now();
        let first = qs.solve_at_time(0.0, &NoProgress)?;
        let cold = t0.elapsed().as_secs_f64();
        rows.push(Row {
            case: format!("mixer {cells} cells, n = 0.2"),
            solver: "quasi-steady, from rest".into(),
            seconds: cold,
            nfev: Some(first.info.iterations),
            nsteps: Some(1),
            error_in_tolerances: None,
            note: format!(
                "mesh built in {mesh_seconds:.2} s; mean lambda {:.4}",
                first.mean_mixing_index()
            ),
        });
        let mut times = Vec::new();
        let mut iterations = 0;
        for k in 1..=repeats {
            let t0 = Instant::now();
            let sol = qs.solve_at_time(k as f64 * DT, &NoProgress)?;
            times.push(t0.elapsed().as_secs_f64());
            iterations += sol.info.iterations;
        }
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
        rows.push(Row {
            case: format!("mixer {cells} cells, n = 0.2"),
            solver: "quasi-steady, next position".into(),
            seconds: median,
            nfev: Some(iterations / repeats),
            nsteps: Some(repeats),
            error_in_tolerances: None,
            note: format!(
                "median per position; a half turn (999 positions) ~ {:.0} s",
                999.0 * median
            ),
        });
        let mut tr = TransientSolver::new(mesh, params.clone(), DT, Some(first.state()))?
            .with_factors_of(qs);
        let mut times = Vec::new();
        let mut iterations = 0;
        for _ in 0..repeats {
            let t0 = Instant::now();
            let sol = tr.step(&NoProgress)?;
            times.push(t0.elapsed().as_secs_f64());
            iterations += sol.info.iterations;
        }
        times.sort_by(f64::total_cmp);
        rows.push(Row {
            case: format!("mixer {cells} cells, n = 0.2"),
            solver: "transient BDF2 step".into(),
            seconds: times[times.len() / 2],
            nfev: Some(iterations / repeats),
            nsteps: Some(repeats),
            error_in_tolerances: None,
            note: "target <= 1.8 s/step on 2 cores at ~180k cells (paper: 9.2 s on 4)".into(),
        });
        rows.extend(lane_sweeps(r, cells, 2 * repeats + 2)?);
    }
    Ok(Report {
        stage: "flow".into(),
        machine: super::machine(),
        rows,
    })
}

/// A sweep of `positions` consecutive positions through the flow stage itself (files, parts,
/// tracking nodes), as one block (`lanes = 1`) and as two blocks solved at once (`lanes = 2`,
/// the default): wall seconds per position, the cold start of each block included.
fn lane_sweeps(resolution: f64, cells: usize, positions: usize) -> Result<Vec<Row>> {
    let dir = tempfile::tempdir()?;
    let mut rows = Vec::new();
    for lanes in [1, 2] {
        let toml = format!(
            "[flow]\npower_law_index = 0.2\nsteps = {positions}\nlanes = {lanes}\n\
             [flow.mixer]\nresolution = {resolution}\n"
        );
        let case = Case::from_toml(&toml, "bench")?;
        let out = dir.path().join(format!("lanes{lanes}.h5"));
        let bar = indicatif::ProgressBar::hidden();
        let t0 = Instant::now();
        let done = run(&case, &out, RunOptions::default(), &NoProgress, &bar)?;
        let seconds = t0.elapsed().as_secs_f64() / positions as f64;
        rows.push(Row {
            case: format!("mixer {cells} cells, n = 0.2"),
            solver: format!("flow stage, lanes = {lanes}"),
            seconds,
            nfev: None,
            nsteps: Some(positions),
            error_in_tolerances: None,
            note: format!(
                "per position over a {positions}-position sweep with files, {lanes} cold \
                 start(s) included (solve {:.1} s); a half turn ~ {:.0} s",
                done.solve_seconds,
                999.0 * seconds
            ),
        });
    }
    Ok(rows)
}
