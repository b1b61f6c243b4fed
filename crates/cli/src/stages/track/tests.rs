//! The tracking stage on a small Couette cell: the in-process and stored paths agree exactly, and
//! the tracked stress is the exact power-law Couette stress at each tracer's radius.

use super::*;
use flow::geometry::CouetteGeometry;
use flow::solver::FlowParams;
use track::tracer::Annulus;

use crate::store::flow::{
    step_name, write_mesh, write_step, write_step_summaries, StepRecord, StepSummary, StoredMesh,
};

const N: f64 = 0.5;

fn geometry() -> CouetteGeometry {
    CouetteGeometry {
        n_radial_rotor: 4,
        n_radial_stator: 4,
        n_theta_rotor: 36,
        n_theta_stator: 44,
        ..Default::default()
    }
}

/// A solver whose iterations do not depend on timing (a new factorisation every iteration, not
/// the cost model that follows measured times), so two runs agree bit for bit.
fn solver() -> QuasiSteadySolver {
    let params = FlowParams {
        power_law_index: N,
        refactor_ratio: 0.0,
        ..Default::default()
    };
    QuasiSteadySolver::new(geometry().mesh().unwrap(), params).unwrap()
}

fn settings() -> TrackSettings {
    let section = TrackSection {
        tracers: 40,
        periods: 0.012,
        scheme: "rk2".into(),
        ..Default::default()
    };
    TrackSettings::resolve(&section).unwrap()
}

fn domain() -> TrackDomain {
    let g = geometry();
    TrackDomain::Annulus(Annulus::new([0.0, 0.0], g.r_inner, g.r_outer).unwrap())
}

/// Writes a flow file of the quasi-steady positions `t = k dt`, k < steps, as the flow stage
/// does (its store functions), and returns its path.
fn stored_flow(dir: &std::path::Path, dt: f64, steps: usize) -> std::path::PathBuf {
    let mut solver = solver();
    let mesh = solver.mesh().clone();
    let stored = StoredMesh::from_mesh(&mesh);
    let mut records = Vec::new();
    let mut map = None;
    for k in 0..steps {
        let t = k as f64 * dt;
        let sol = solver.solve_at_time(t, &NoProgress).unwrap();
        let m = map.get_or_insert_with(|| TrackingMap::new(&mesh, &sol).unwrap());
        records.push(StepRecord::from_solution(k, t, &mesh, m, &sol).unwrap());
    }
    let map = map.unwrap();
    let path = dir.join("flow.h5");
    crate::store::write_atomically(&path, "flow", "", |f| {
        write_mesh(f, &stored, map.zones())?;
        let steps = f.create_group("steps")?;
        let mut summary = StepSummary::default();
        for (k, rec) in records.iter().enumerate() {
            write_step(&steps, &step_name(k), rec, &stored, false)?;
            summary.push(rec, &stored.cell_area);
        }
        write_step_summaries(&steps, &summary)
    })
    .unwrap();
    path
}

#[test]
fn in_process_and_stored_paths_give_the_same_histories() {
    let dir = tempfile::tempdir().unwrap();
    let s = settings();
    let omega = geometry().omega;
    let flow_dt = 0.004;
    let revolution = TAU / omega.abs();
    assert!(s.grid(flow_dt, &[]).is_err(), "no turning zone");
    let steps = (s.periods * revolution / flow_dt).round() as usize + 1;
    let path = stored_flow(dir.path(), flow_dt, steps);
    let file = FlowFile::open(&path).unwrap();
    let d = domain();
    let stored = run_stored(&s, &file, &d, None, |_| {}, |_| {}).unwrap();
    let mut solver = solver();
    let direct = run_in_process(&s, &mut solver, flow_dt, &d, |_| {}, |_| {}).unwrap();
    println!(
        "{} tracers x {} records, {} flow steps, {} put-backs",
        stored.tracers,
        stored.samples(),
        stored.flow_steps,
        stored.put_backs()
    );
    assert_eq!(stored.samples(), steps);
    assert_eq!(stored, direct);

    // The exact power-law Couette stress C / r^2 at each tracer's radius, and tracers on circles.
    let g = geometry();
    let (_, torque) = flow::analytic::couette(g.r_inner, g.r_inner, g.r_outer, omega, N, 5.8e4);
    let c = torque / TAU;
    let mut worst: f64 = 0.0;
    let mut drift: f64 = 0.0;
    let n = stored.samples();
    for i in 0..stored.tracers {
        let r0 = stored.position[i * n * 2].hypot(stored.position[i * n * 2 + 1]);
        for k in 0..n {
            let at = (i * n + k) * 2;
            let r = stored.position[at].hypot(stored.position[at + 1]);
            drift = drift.max((r - r0).abs() / (g.r_outer - g.r_inner));
            worst = worst.max((stored.stress[i * n + k] / (c / (r * r)) - 1.0).abs());
        }
    }
    println!(
        "largest relative stress error {worst:.3e}, largest radial drift {drift:.2e} of the gap"
    );
    assert!(worst < 0.1, "{worst}");
    assert!(drift < 1e-3, "{drift}");
}

#[test]
fn a_short_flow_file_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let s = settings();
    let path = stored_flow(dir.path(), 0.004, 3);
    let file = FlowFile::open(&path).unwrap();
    let err = run_stored(&s, &file, &domain(), None, |_| {}, |_| {}).unwrap_err();
    assert!(err.to_string().contains("the flow ends"), "{err}");
    // Repeating needs the rotor to turn by a multiple of pi per period.
    let err = run_stored(&s, &file, &domain(), Some(0.012), |_| {}, |_| {}).unwrap_err();
    assert!(err.to_string().contains("not a multiple of pi"), "{err}");
}

#[test]
fn bad_track_sections_name_the_field() {
    for (line, field) in [
        ("tracers = 0", "track.tracers"),
        ("periods = -1.0", "track.periods"),
        ("scheme = \"rk3\"", "track.scheme"),
        ("dt = -1e-3", "track.dt"),
        ("substeps = 0", "track.substeps"),
        ("wall_offset = 0.5", "track.wall_offset"),
    ] {
        let case = crate::case::Case::from_toml(&format!("[track]\n{line}\n"), "t").unwrap();
        let err = TrackSettings::resolve(&case.track).unwrap_err().to_string();
        assert!(err.starts_with(field), "{line}: {err}");
    }
}

/// The mixer, beside its solver (a coarse mesh, n = 0.4): every recorded position is in the fluid
/// at its time, every stress finite and positive, and the put-backs are counted per tracer.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn mixer_tracers_stay_in_the_fluid() {
    let geometry = flow::geometry::MixerGeometry {
        resolution: 0.4,
        ..Default::default()
    };
    let params = FlowParams {
        power_law_index: 0.4,
        ..Default::default()
    };
    let mut solver = QuasiSteadySolver::new(geometry.mesh().unwrap(), params).unwrap();
    let domain = TrackDomain::Mixer(MixerDomain::new(&geometry).unwrap());
    let section = TrackSection {
        tracers: 300,
        periods: 0.01,
        ..Default::default()
    };
    let s = TrackSettings::resolve(&section).unwrap();
    let h = run_in_process(&s, &mut solver, 1e-3, &domain, |_| {}, |_| {}).unwrap();
    let n = h.samples();
    let (mut outside, mut negative) = (0, 0);
    for i in 0..h.tracers {
        for k in 0..n {
            let at = (i * n + k) * 2;
            let p = [h.position[at], h.position[at + 1]];
            outside += usize::from(!track::tracer::Domain::contains(&domain, p, h.time[k]));
            let stress = h.stress[i * n + k];
            assert!(stress.is_finite(), "{stress}");
            negative += usize::from(stress < 0.0);
        }
    }
    println!(
        "mixer: {} tracers x {n} records, {} put-backs, {negative} samples with a negative \
         stress",
        h.tracers,
        h.put_backs()
    );
    assert_eq!(outside, 0);
    assert_eq!(h.projections.len(), h.tracers);
    // The viscosity is interpolated in log form, so it is positive at every sample (the linear
    // form gave about 1 negative sample in 6300 here, where mu falls steeply).
    assert_eq!(negative, 0, "{negative} negative stresses");
}

/// The half-turn repetition on the real mixer mesh: the values of the flow at t = 0, each rotor
/// node taking its half-turn partner's, are the flow solved at t = P.
///
/// Both are converged far below the default tolerance, so that what is compared is the two
/// discrete solutions: at 1e-10 they agree to 1e-8 of each column's scale. At the default 1e-6
/// (a relative change of velocity and pressure) the velocity gradients at the re-entrant corner
/// cells, where the flow is singular, still differ by about 1e-3 of their column's largest value
/// between two solves from rest.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with --release")]
fn mixer_flow_repeats_after_half_a_turn() {
    let geometry = flow::geometry::MixerGeometry {
        resolution: 0.4,
        ..Default::default()
    };
    let period = geometry.half_turn_period().unwrap();
    let params = FlowParams {
        tolerance: 1e-10,
        ..Default::default()
    };
    let mut solver = QuasiSteadySolver::new(geometry.mesh().unwrap(), params).unwrap();
    let mesh = solver.mesh().clone();
    let first = solver.solve_at_time(0.0, &NoProgress).unwrap();
    let map = TrackingMap::new(&mesh, &first).unwrap();
    let at_0 = map.values(&mesh, &first).unwrap();
    solver.reset();
    let later = solver.solve_at_time(period, &NoProgress).unwrap();
    let at_p = map.values(&mesh, &later).unwrap();
    let mut worst: f64 = 0.0;
    for (z, zone) in map.zones().iter().enumerate() {
        let turned = ZoneTurn::new(zone, period).unwrap().apply(&at_0[z], 1);
        for c in 0..7 {
            let scale = at_p[z].iter().fold(0.0f64, |m, v| m.max(v[c].abs()));
            let diff = turned
                .iter()
                .zip(&at_p[z])
                .fold(0.0f64, |m, (a, b)| m.max((a[c] - b[c]).abs()));
            worst = worst.max(diff / scale);
        }
    }
    println!("largest difference after a half turn, relative to each column's scale: {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}
