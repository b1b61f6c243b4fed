//! `dispmix run --dry-run`: what a case would cost on this machine, and split across cluster
//! nodes, from short calibration runs of each stage's kernel here and now.
//!
//! # The model
//!
//! - **flow**: two warm quasi-steady positions are timed on the quick mesh (~20k cells) and on
//!   the ~90k one; the cost per position grows as `cells^e` with `e` fitted from the two (the
//!   documented growth is ~1.17, see `docs/flow-performance.md`), extrapolated to the case's
//!   mesh, times the stored positions, per power-law index, plus a cold first position per
//!   lane (3 warm ones, measured ratio at 20k cells). With `flow.lanes` blocks solved at once,
//!   the positions are timed on a lane's share of the threads and a task takes that share of
//!   a node's 2 cores. With mirror images (`flow.mirror`, the default mixer), the positions
//!   past the first quarter turn cost what two such solves on the quick mesh cost (the first
//!   of a block with fresh factors, a later one keeping them), scaled alike.
//! - **track**: one steady tracking step of the case's tracers (every nodal fit prepared, as a
//!   long run soon has them) is timed on the mixer's nodes at the case's resolution (synthetic
//!   values), scaled linearly with the number of tracers, times the records (periods x
//!   revolution / dt), plus the measured one-off preparation of the fits.
//! - **dem**: the time per DEM step is measured at N = 12, 24 and 48 on one core and extrapolated
//!   with the fitted power of N; each run's steps are those to the critical stress the case's
//!   `[pbe.rates]` law predicts (`sigma = Fr0 (A_H/a^3) (Rg/a)^q`), plus the hold, capped by
//!   `max_time`. Runs are independent: one per core.
//! - **fpt, pbe**: seconds at most; timed directly for the PBE.
//!
//! Split over `k` nodes like this one (2 cores each): the rotor positions of the flow are spread
//! in blocks (`dispmix flow --shard`; both cores of a node on one block, each block starting from
//! rest once), the tracking of each power-law index is one task (a node each), and the DEM runs
//! are spread over all cores (`dispmix dem campaign --shard`); the stages one after the other,
//! each over every node. Largest task first on the least-loaded node. The calibration runs are
//! short single measurements: on a shared machine the estimate varies by tens of percent.

use std::time::Instant;

use anyhow::Result;

use crate::bench;
use crate::case::Case;
use crate::stages::dem::DemSettings;
use crate::stages::flow::{FlowSettings, Geometry};
use crate::stages::pbe::PbeSettings;

/// One stage of the estimate.
#[derive(Clone, Debug)]
pub struct StageCost {
    /// Stage name.
    pub stage: String,
    /// Independent tasks and the cost of each on one node, s.
    pub tasks: Vec<f64>,
    /// Cores a task uses (tasks per node = cores per node / this).
    pub cores_per_task: usize,
    /// How the figure was obtained.
    pub basis: String,
}

impl StageCost {
    /// Wall time on `nodes` nodes of `cores` cores: longest-task-first list scheduling.
    pub fn makespan(&self, nodes: usize, cores: usize) -> f64 {
        let slots = (nodes * (cores / self.cores_per_task).max(1)).max(1);
        let mut tasks = self.tasks.clone();
        tasks.sort_by(|a, b| b.total_cmp(a));
        let mut load = vec![0.0f64; slots];
        for t in tasks {
            let (i, _) = load
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(b.1))
                .expect("at least one slot");
            load[i] += t;
        }
        load.into_iter().fold(0.0, f64::max)
    }
}

/// Seconds of the kinds of quasi-steady position a sweep solves, measured on one mesh.
struct PositionTimes {
    /// A warm position (from the previous ones).
    warm: f64,
    /// The first position of a block, from rest.
    cold: f64,
    /// From a mirror image a quarter turn before: the first of a block (fresh factors) and a
    /// later one; `None` when the mesh has no such symmetry or mirror images are off.
    mirrored: Option<(f64, f64)>,
    cells: usize,
}

/// Times a cold position, two warm ones and, with `mirror`, two from their mirror images (as
/// the flow stage solves them) on `geometry`.
fn time_positions(
    settings: &FlowSettings,
    geometry: &Geometry,
    mirror: bool,
) -> Result<PositionTimes> {
    let mesh = geometry.mesh()?;
    let cells = mesh.n_cells();
    let image = if mirror {
        flow::solver::QuarterTurnMirror::new(&mesh)
    } else {
        None
    };
    let angles = |t: f64| -> Vec<f64> { mesh.zones.iter().map(|z| z.omega * t).collect() };
    let mut solver = flow::solver::QuasiSteadySolver::new(mesh.clone(), settings.params.clone())?;
    let t0 = Instant::now();
    solver.solve_at_time(0.0, &flow::NoProgress)?;
    let cold = t0.elapsed().as_secs_f64();
    // Two warm positions, as the sweep solves them (each from the previous one).
    let t1 = Instant::now();
    let a = solver.solve_at_time(settings.dt, &flow::NoProgress)?;
    let b = solver.solve_at_time(2.0 * settings.dt, &flow::NoProgress)?;
    let warm = 0.5 * t1.elapsed().as_secs_f64();
    let mirrored = match image {
        Some(m) => {
            let mut time = |k: f64, state| -> Result<f64> {
                let t = Instant::now();
                solver.solve_from(
                    &angles(m.quarter + k * settings.dt),
                    Some(state),
                    &flow::NoProgress,
                )?;
                Ok(t.elapsed().as_secs_f64())
            };
            let first = time(1.0, m.state(&a.state()))?;
            let later = time(2.0, m.state(&b.state()))?;
            Some((first, later))
        }
        None => None,
    };
    Ok(PositionTimes {
        warm,
        cold,
        mirrored,
        cells,
    })
}

fn flow_cost(case: &Case, indices: &[f64]) -> Result<StageCost> {
    let settings = FlowSettings::resolve(&case.flow)?;
    let Geometry::Mixer(target) = &settings.geometry else {
        anyhow::bail!("--dry-run estimates the mixer geometry only");
    };
    let quick = |resolution: f64| {
        Geometry::Mixer(flow::geometry::MixerGeometry {
            resolution,
            ..target.clone()
        })
    };
    let target_mesh = settings.geometry.mesh()?;
    let cells = target_mesh.n_cells();
    let images = settings.images(&target_mesh);
    let period = images.as_ref().map(crate::stages::flow::Images::period);
    drop(target_mesh);
    // With lanes, each block of positions runs on its share of a node's threads: calibrate on
    // that many.
    let lanes = settings.lanes.max(1);
    let threads = (rayon::current_num_threads() / lanes).max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let small = pool.install(|| time_positions(&settings, &quick(1.0), images.is_some()))?;
    let large = pool.install(|| time_positions(&settings, &quick(2.12), false))?;
    let (w1, n1) = (small.warm, small.cells);
    let exponent = ((large.warm / w1).ln() / (large.cells as f64 / n1 as f64).ln()).clamp(0.8, 2.0);
    let scale = (cells as f64 / n1 as f64).powf(exponent);
    // The positions as the stage solves them: each lane's blocks (slices of every quarter turn
    // with mirror images), the first of each from rest or from fresh factors. Shards on other
    // nodes solve slices the same way (each starting its own blocks once more: not counted).
    let positions = settings.stored_steps().len();
    let (first_mirrored, mirrored) = small.mirrored.unwrap_or((small.cold, w1));
    let mut one = Vec::with_capacity(positions);
    for blocks in crate::stages::flow::lane_blocks(positions, period, None, lanes) {
        for (start, end) in blocks {
            let guessed = images.as_ref().is_some_and(|m| m.source(start).is_some())
                && small.mirrored.is_some();
            one.extend((start..end).map(|s| {
                scale
                    * match (guessed, s == start) {
                        (false, true) => small.cold,
                        (false, false) => w1,
                        (true, true) => first_mirrored,
                        (true, false) => mirrored,
                    }
            }));
        }
    }
    let tasks = one.repeat(indices.len());
    let mirror_basis = match (period, small.mirrored) {
        (Some((q, reflect)), Some((f, l))) => format!(
            "; from mirror images past the first {} ({q} positions a quarter turn): {f:.2} \
             s the first of a block, {l:.2} s later ones",
            if reflect {
                "eighth turn (with point reflections)"
            } else {
                "quarter turn"
            }
        ),
        (Some(_), None) => "; mirror images not timed (no symmetry at the calibration mesh): \
                            as warm positions"
            .into(),
        (None, _) => String::new(),
    };
    Ok(StageCost {
        stage: "flow".into(),
        tasks,
        cores_per_task: (2 / lanes).max(1),
        basis: format!(
            "{positions} positions x {} n on {cells} cells in {lanes} lane(s) of {threads} \
             thread(s); measured {:.2} s per warm position at {n1} cells, {:.2} s at {} \
             (cells^{exponent:.2}), cold first {:.2} s{mirror_basis}",
            indices.len(),
            w1,
            large.warm,
            large.cells,
            small.cold
        ),
    })
}

fn track_cost(case: &Case, indices: &[f64]) -> Result<StageCost> {
    let settings = FlowSettings::resolve(&case.flow)?;
    let resolution = match &settings.geometry {
        Geometry::Mixer(m) => m.resolution,
        _ => anyhow::bail!("--dry-run estimates the mixer geometry only"),
    };
    // A run of thousands of steps soon has every nodal fit its tracers need: the steady step
    // (fits prepared) plus the one-off preparation of all fits is its cost.
    let (row, prepare) = bench::track::steady_tracking_step(resolution <= 1.5)?;
    let per_step = row.seconds * case.track.tracers as f64 / 1900.0;
    let revolution = 60.0 / case.flow.mixer.rotor_speed_rpm;
    let dt = if case.track.dt > 0.0 {
        case.track.dt
    } else {
        settings.dt
    };
    let records = (case.track.periods * revolution / dt).round();
    Ok(StageCost {
        stage: "track".into(),
        tasks: vec![prepare + per_step * records; indices.len()],
        cores_per_task: 2,
        basis: format!(
            "{records} records x {} n of {} tracers; measured {:.1} ms per steady step ({}) \
             after {:.1} s preparing the nodal fits",
            indices.len(),
            case.track.tracers,
            1e3 * row.seconds,
            row.case,
            prepare
        ),
    })
}

fn dem_cost(case: &Case) -> Result<StageCost> {
    let settings = DemSettings::resolve(&case.dem)?;
    let mut samples = Vec::new();
    // The first run builds the tables of the resistance functions: a warm-up, not timed.
    for (k, n) in [12usize, 12, 24, 48].into_iter().enumerate() {
        let agg = sd::aggregate::generate(
            n,
            sd::aggregate::AggregateParams {
                seed: 1,
                ..settings.aggregate
            },
        )?;
        let s = bench::sd::dem_step_seconds(&agg.positions, sd::Parallelism::Sequential, 300)?;
        if k > 0 {
            samples.push((n as f64, s));
        }
    }
    let (x0, y0) = samples[0];
    let (x2, y2) = samples[2];
    let power = ((y2 / y0).ln() / (x2 / x0).ln()).clamp(1.0, 3.0);
    let step = |n: usize| y2 * (n as f64 / x2).powf(power);
    let law = &case.pbe.rates;
    let a = settings.params.contact.radius;
    let ramp = &settings.ramp;
    let dt = settings.params.dt;
    let mut tasks = Vec::new();
    for spec in settings.runs() {
        let rg = (spec.n as f64 / law.kf).powf(1.0 / law.df);
        let sigma = law.fr_prefactor * spec.hamaker / a.powi(3) * rg.powf(law.exponent);
        let ramp_time = if ramp.stress_rate > 0.0 {
            ((sigma - ramp.initial_stress) / ramp.stress_rate).max(0.0)
        } else {
            0.0
        };
        let time = (ramp_time + (ramp.hold_steps_stable + ramp.confirm_steps) as f64 * dt)
            .min(ramp.max_time);
        tasks.push(step(spec.n) * time / dt);
    }
    Ok(StageCost {
        stage: "dem".into(),
        basis: format!(
            "{} runs; measured {:.2} / {:.2} / {:.2} ms per step at N = 12 / 24 / 48 on one core \
             (N^{power:.2}); steps to the critical stress of the [pbe.rates] law plus the hold",
            tasks.len(),
            1e3 * samples[0].1,
            1e3 * samples[1].1,
            1e3 * samples[2].1
        ),
        tasks,
        cores_per_task: 1,
    })
}

fn pbe_cost(case: &Case) -> Result<StageCost> {
    let settings = PbeSettings::resolve(&case.pbe)?;
    let t0 = Instant::now();
    settings.run()?;
    Ok(StageCost {
        stage: "pbe".into(),
        tasks: vec![t0.elapsed().as_secs_f64()],
        cores_per_task: 2,
        basis: "timed: the whole stage".into(),
    })
}

/// Calibrates and estimates every stage `case` runs (`stages`, `indices` from `[study]`).
pub fn estimate(case: &Case, stages: &[&str], indices: &[f64]) -> Result<Vec<StageCost>> {
    let mut out = Vec::new();
    if stages.contains(&"flow") {
        out.push(flow_cost(case, indices)?);
    }
    if stages.contains(&"track") {
        out.push(track_cost(case, indices)?);
    }
    if stages.contains(&"dem") {
        out.push(dem_cost(case)?);
    }
    if stages.contains(&"pbe") {
        out.push(pbe_cost(case)?);
    }
    Ok(out)
}

fn human(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.1} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 2.0 * 86400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} d", seconds / 86400.0)
    }
}

/// The estimate as text: per stage on this machine, and the whole on 1 ... 64 nodes.
pub fn render(costs: &[StageCost], cores: usize) -> String {
    let mut out = format!(
        "{:<6} {:>8} {:>12}  basis\n",
        "stage", "tasks", "this machine"
    );
    let mut total = 0.0;
    for c in costs {
        let t = c.makespan(1, cores);
        total += t;
        out.push_str(&format!(
            "{:<6} {:>8} {:>12}  {}\n",
            c.stage,
            c.tasks.len(),
            human(t),
            c.basis
        ));
    }
    out.push_str(&format!(
        "total on this machine ({cores} cores): {}\n",
        human(total)
    ));
    out.push_str("split across nodes like this one:\n");
    for nodes in [1usize, 2, 4, 8, 16, 32, 64] {
        // Stage after stage, each spread over every node.
        let wall: f64 = costs.iter().map(|c| c.makespan(nodes, cores)).sum();
        out.push_str(&format!("  {nodes:>3} nodes: {}\n", human(wall)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn makespan_spreads_tasks_over_slots() {
        let c = StageCost {
            stage: "dem".into(),
            tasks: vec![4.0, 3.0, 3.0, 2.0],
            cores_per_task: 1,
            basis: String::new(),
        };
        assert_eq!(c.makespan(1, 1), 12.0);
        assert_eq!(c.makespan(1, 2), 6.0);
        assert_eq!(c.makespan(2, 2), 4.0);
        assert_eq!(c.makespan(100, 2), 4.0);
        let whole = StageCost {
            cores_per_task: 2,
            ..c
        };
        assert_eq!(whole.makespan(1, 2), 12.0);
    }
}
