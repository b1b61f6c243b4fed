//! Tracking-stage benchmarks: the first-passage-time analysis of the size (1900 signals x
//! 4000 samples at 100 thresholds; target under 1 s), on synthetic stress signals (a seeded
//! log-normal Ornstein-Uhlenbeck process sampled at the paper's dt = 1e-3 s); the modified
//! Shepard interpolation of 7 columns on 360 000 scattered nodes at 1900 tracer positions; and
//! the tracking step itself on the mixer's own tracking nodes (the face and boundary-edge
//! centres of the resolution-3 mesh, ~180k cells; resolution 1 with --quick): push a new flow
//! step into the zoned field, advance 1900 tracers one explicit Euler step in the mixer's fluid
//! domain (target 0.05 s on 2 cores). The step's node values are a smooth synthetic field (the
//! flow solver's work is outside the timing); the machine load (`/proc/loadavg`) is reported
//! because the machine may be shared.

use anyhow::Result;
use flow::geometry::MixerGeometry;
use flow::mesh::{FaceKind, Mesh};
use track::fpt::{breakup_frequency, log_spaced, FptParams, WaitingTable};
use track::shepard::{ShepardField, ShepardGeometry, ShepardParams};
use track::tracer::{TracerParams, Tracers};

use crate::stages::track::{mesh_interfaces, zoned_field, MixerDomain, TrackDomain};
use crate::store::flow::TrackingZone;

use super::{median_seconds, process_cpu_seconds, Report, Row};

/// SplitMix64: a small, seeded generator for benchmark data.
struct SplitMix(u64);

impl SplitMix {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A standard normal deviate (Box-Muller).
    fn normal(&mut self) -> f64 {
        let u = self.next_f64().max(1e-300);
        let v = self.next_f64();
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

fn synthetic_signals(count: usize, samples: usize) -> Vec<Vec<f64>> {
    let mut rng = SplitMix(2022);
    // ln(sigma) relaxes to ln(10 kPa) over 0.2 s with a stationary spread of 1.5 in ln units.
    let (theta, dt, spread): (f64, f64, f64) = (5.0, 1e-3, 1.5);
    let kick = spread * (2.0 * theta * dt).sqrt();
    (0..count)
        .map(|_| {
            let mut x = spread * rng.normal();
            (0..samples)
                .map(|_| {
                    x += -theta * x * dt + kick * rng.normal();
                    1e4 * x.exp()
                })
                .collect()
        })
        .collect()
}

pub(super) fn bench(quick: bool) -> Result<Report> {
    let budget = if quick { 0.2 } else { 1.0 };
    let mut rows = Vec::new();

    let signals = synthetic_signals(1900, 4000);
    let thresholds = log_spaced(1e2, 1e6, 100)?;
    let params = FptParams::default();
    let (sweep, _) = median_seconds(3, budget, || WaitingTable::new(&signals, &thresholds));
    rows.push(Row {
        case: "FPT 1900 x 4000, 100 thresholds".into(),
        solver: "dispmix sweep".into(),
        seconds: sweep,
        nfev: None,
        nsteps: None,
        error_in_tolerances: None,
        note: "waiting-time sums only".into(),
    });
    let (full, result) = median_seconds(3, budget, || {
        breakup_frequency(&signals, 1e-3, &thresholds, params)
    });
    let result = result?;
    let censored = result
        .censored_fraction
        .iter()
        .filter(|&&c| c > 0.5)
        .count();
    rows.push(Row {
        case: "FPT 1900 x 4000, 100 thresholds".into(),
        solver: "dispmix fpt".into(),
        seconds: full,
        nfev: None,
        nsteps: None,
        error_in_tolerances: None,
        note: format!(
            "target < 1 s; both estimators + {} bootstrap resamples; {censored} thresholds > 50% censored",
            params.resamples
        ),
    });

    // Shepard: 360 000 scattered nodes in the unit square, 7 columns, 1900 queries.
    let mut rng = SplitMix(7);
    let nodes = if quick { 90_000 } else { 360_000 };
    let points: Vec<[f64; 2]> = (0..nodes)
        .map(|_| [rng.next_f64(), rng.next_f64()])
        .collect();
    let values: Vec<f64> = points
        .iter()
        .flat_map(|p| (0..7).map(move |c| (p[0] * (c + 1) as f64).sin() + p[1] * p[1]))
        .collect();
    let queries: Vec<[f64; 2]> = (0..1900)
        .map(|_| [0.05 + 0.9 * rng.next_f64(), 0.05 + 0.9 * rng.next_f64()])
        .collect();
    let (build, geometry) = median_seconds(1, 0.0, || {
        ShepardGeometry::new(points.clone(), ShepardParams::default())
    });
    let geometry = std::sync::Arc::new(geometry?);
    let mut field = ShepardField::new(geometry, values.clone(), 7)?;
    rows.push(Row {
        case: format!("Shepard {nodes} nodes"),
        solver: "geometry build".into(),
        seconds: build,
        nfev: None,
        nsteps: None,
        error_in_tolerances: None,
        note: "k-d trees and radii, once per zone".into(),
    });
    let (step, _) = median_seconds(3, budget, || {
        field.set_values(&values).expect("same shape");
        let samples = field.evaluate_many(&queries).expect("inside");
        samples.len()
    });
    rows.push(Row {
        case: format!("Shepard {nodes} nodes"),
        solver: "new step + 1900 queries".into(),
        seconds: step,
        nfev: None,
        nsteps: None,
        error_in_tolerances: None,
        note: "7 columns, values and gradients; paper: 2.9 s per step on 8 MPI processes".into(),
    });
    rows.push(tracking_step(quick)?);
    rows.push(steady_tracking_step(quick)?.0);
    Ok(Report {
        stage: "track".into(),
        machine: super::machine(),
        rows,
    })
}

/// The tracking nodes of each zone of `mesh` (every face centre of the zone's cells: interior
/// faces once, boundary edges, sliding-interface faces), in the zone frame.
fn mesh_zones(mesh: &Mesh) -> Vec<TrackingZone> {
    let mut zones: Vec<TrackingZone> = crate::store::flow::empty_zones(mesh);
    for f in &mesh.faces {
        let z = mesh.cell_zone[f.owner];
        let (a, b) = (mesh.nodes[f.nodes[0]], mesh.nodes[f.nodes[1]]);
        let kind = match f.kind {
            FaceKind::Interior { .. } => 0,
            FaceKind::Boundary { .. } => 1,
            FaceKind::Interface { .. } => 2,
        };
        let zone = &mut zones[z];
        zone.nodes.push([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]);
        zone.kind.push(kind);
        zone.tag.push(-1);
    }
    zones
}

/// A smooth synthetic flow (velocity, its exact gradient, a viscosity), m/s, 1/s, Pa s.
fn synthetic(p: [f64; 2], t: f64) -> [f64; 7] {
    let (a, b, w) = (4.0, 6.0, 1.0 + 0.1 * t);
    let (sx, cx) = (a * p[0]).sin_cos();
    let (sy, cy) = (b * p[1]).sin_cos();
    let u = w * sx * cy;
    let v = -w * (a / b) * cx * sy;
    [
        u,
        v,
        w * a * cx * cy,
        -w * b * sx * sy,
        w * (a * a / b) * sx * sy,
        -w * a * cx * cy,
        5e3,
    ]
}

/// Median time of one tracking step (push + advance) of 1900 tracers on the mixer's nodes, the
/// nodal fits computed on demand as in a run (its first steps pay for the fits of every region
/// its tracers reach for the first time).
fn tracking_step(quick: bool) -> Result<Row> {
    Ok(tracking_step_with(quick, false)?.0)
}

/// The steady tracking step of a long run and its one-off cost: the median wall time of one
/// step of 1900 tracers with every nodal fit prepared, and the wall time of that preparation.
pub(crate) fn steady_tracking_step(quick: bool) -> Result<(Row, f64)> {
    tracking_step_with(quick, true)
}

/// [`tracking_step`], with every nodal fit computed before the timed steps if `prepared`: the
/// steady state of a long run, once its tracers have visited the mixer (the fits' one-off cost is
/// reported in the note, and returned beside the row: zero when not `prepared`).
fn tracking_step_with(quick: bool, prepared: bool) -> Result<(Row, f64)> {
    let resolution = if quick { 1.0 } else { 3.0 };
    let geometry = MixerGeometry {
        resolution,
        ..Default::default()
    };
    let mesh = geometry.mesh()?;
    let zones = mesh_zones(&mesh);
    let nodes: usize = zones.iter().map(|z| z.nodes.len()).sum();
    let mut field = zoned_field(&zones, &mesh_interfaces(&mesh))?;
    let (started, cpu0) = (std::time::Instant::now(), process_cpu_seconds());
    if prepared {
        field.prepare_fits()?;
    }
    let prepare = (
        started.elapsed().as_secs_f64(),
        process_cpu_seconds() - cpu0,
    );
    let domain = TrackDomain::Mixer(MixerDomain::new(&geometry)?);
    let mut tracers = Tracers::seed(&domain, 1900, 0.0, 2022)?;
    let params = TracerParams::default();
    let dt = 1e-3;
    let values_at = |t: f64| -> Vec<Vec<f64>> {
        zones
            .iter()
            .map(|z| {
                let m = track::field::RigidMotion::rotating(z.centre, 0.0, z.omega);
                z.nodes
                    .iter()
                    .flat_map(|&xi| synthetic(m.to_absolute(xi, t), t))
                    .collect()
            })
            .collect()
    };
    field.push_step(0.0, &values_at(0.0))?;
    let mut next = values_at(dt);
    let steps = if quick { 10 } else { 30 };
    let mut times = Vec::with_capacity(steps);
    let mut pushes = Vec::with_capacity(steps);
    let mut cpu = Vec::with_capacity(steps);
    let mut put_backs = 0;
    for k in 1..=steps {
        let (t0, t1) = ((k - 1) as f64 * dt, k as f64 * dt);
        let (started, cpu0) = (std::time::Instant::now(), process_cpu_seconds());
        field.push_step(t1, &next)?;
        pushes.push(started.elapsed().as_secs_f64());
        let (_, info) = tracers.advance(&field, &domain, t0, t1, &params)?;
        times.push(started.elapsed().as_secs_f64());
        cpu.push(process_cpu_seconds() - cpu0);
        put_backs += info.projected;
        // The next step's values, outside the timing (the flow solver's part).
        next = values_at((k + 1) as f64 * dt);
    }
    // The first steps compute the nodal fits of regions no tracer has reached yet; skip them.
    let median = |v: &mut [f64]| {
        let v = &mut v[steps / 5..];
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (wall, push, cpu) = (median(&mut times), median(&mut pushes), median(&mut cpu));
    let load = super::load_average();
    let fits = if prepared {
        format!(
            "all fits prepared first ({:.2} s, CPU {:.2} s)",
            prepare.0, prepare.1
        )
    } else {
        "fits on demand".to_string()
    };
    let row = Row {
        case: format!("tracking step, mixer res {resolution}"),
        solver: if prepared {
            "push + 1900 Euler, warm".into()
        } else {
            "push + 1900 Euler".into()
        },
        seconds: wall,
        nfev: None,
        nsteps: Some(steps),
        error_in_tolerances: None,
        note: format!(
            "{} cells, {nodes} nodes in {} zones; {fits}; CPU {:.1} ms per step (all threads), \
             push {:.1} ms; {put_backs} put-backs; target 0.05 s on 2 cores; load average {load}",
            mesh.n_cells(),
            zones.len(),
            1e3 * cpu,
            1e3 * push
        ),
    };
    Ok((row, prepare.0))
}
