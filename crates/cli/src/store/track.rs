//! `/track`: tracer histories, written by the tracking stage and read by the `fpt` stage.
//!
//! ```text
//! /track                attrs: dt (s), tracers (N), samples (S), put_backs, scheme, substeps,
//!                              seed, source ("stored" | "in-process"), flow (the flow file read)
//! /track/time           (S,)        s    sample times
//! /track/stress         (N, S)      Pa   mu * gdot felt by each tracer
//! /track/mixing_index   (N, S)      1    lambda (0 rotation, 0.5 shear, 1 elongation)
//! /track/position       (N, S, 2)   m    x, y of each tracer
//! /track/put_backs      (N,)        1    times each tracer was put back into the fluid
//! ```

use std::path::Path;

use anyhow::Result;

use super::{open, read_1d, write_1d, write_2d, write_attr, write_str_attr, Meta};
use crate::error::InputError;

/// Tracer stress histories, as the `fpt` stage needs them.
#[derive(Clone, Debug, PartialEq)]
pub struct StressHistories {
    /// Sampling interval, s.
    pub dt: f64,
    /// One signal per tracer, Pa.
    pub stress: Vec<Vec<f64>>,
}

/// Writes the `/track` group's time and stress (and, when given, the mixing index) into an open
/// file. `stress` is tracer-major, `tracers x samples`.
pub fn write_track(
    file: &hdf5::File,
    dt: f64,
    stress: &[f64],
    mixing_index: Option<&[f64]>,
    tracers: usize,
) -> Result<()> {
    let samples = stress.len() / tracers.max(1);
    let g = file.create_group("track")?;
    write_attr(&g, "dt", dt)?;
    write_attr(&g, "tracers", tracers as u64)?;
    write_attr(&g, "samples", samples as u64)?;
    let time: Vec<f64> = (0..samples).map(|k| k as f64 * dt).collect();
    write_1d(
        &g,
        "time",
        &time,
        Meta {
            units: "s",
            description: "sample times",
        },
    )?;
    write_2d(
        &g,
        "stress",
        stress,
        (tracers, samples),
        Meta {
            units: "Pa",
            description: "shear stress mu*gdot felt by each tracer (rows)",
        },
    )?;
    if let Some(lambda) = mixing_index {
        write_2d(
            &g,
            "mixing_index",
            lambda,
            (tracers, samples),
            Meta {
                units: "1",
                description: "mixing index lambda felt by each tracer (rows)",
            },
        )?;
    }
    Ok(())
}

/// A tracking run as stored: tracer-major histories on a uniform record grid.
#[derive(Clone, Copy, Debug)]
pub struct TrackTable<'a> {
    /// Record times, s (uniform).
    pub time: &'a [f64],
    /// Positions, m, `(N, S, 2)` row-major.
    pub position: &'a [f64],
    /// Stress `mu gdot`, Pa, `(N, S)`.
    pub stress: &'a [f64],
    /// Mixing index, `(N, S)`.
    pub mixing_index: &'a [f64],
    /// Put-backs per tracer.
    pub put_backs: &'a [u32],
    /// Integrator name.
    pub scheme: &'a str,
    /// Scheme steps per record.
    pub substeps: usize,
    /// Seed of the initial positions.
    pub seed: u64,
    /// "stored" or "in-process".
    pub source: &'a str,
    /// The flow file read (empty in-process).
    pub flow: &'a str,
}

/// Writes the `/track` group of a tracking run into an open file.
pub fn write_track_run(file: &hdf5::File, t: &TrackTable) -> Result<()> {
    let tracers = t.put_backs.len();
    let samples = t.time.len();
    let dt = if samples > 1 {
        t.time[1] - t.time[0]
    } else {
        0.0
    };
    write_track(file, dt, t.stress, Some(t.mixing_index), tracers)?;
    let g = file.group("track")?;
    // The real record times (write_track's are k dt from 0).
    g.unlink("time")?;
    write_1d(
        &g,
        "time",
        t.time,
        Meta {
            units: "s",
            description: "sample times (uniform, from the flow's first step)",
        },
    )?;
    let view = ndarray::ArrayView3::from_shape((tracers, samples, 2), t.position)?;
    let ds = g.new_dataset_builder().with_data(view).create("position")?;
    write_str_attr(&ds, "units", "m")?;
    write_str_attr(
        &ds,
        "description",
        "x, y of each tracer (rows) at each sample",
    )?;
    let ds = g
        .new_dataset_builder()
        .with_data(t.put_backs)
        .create("put_backs")?;
    write_str_attr(&ds, "units", "1")?;
    write_str_attr(
        &ds,
        "description",
        "times each tracer was put back into the fluid after integration error carried it out",
    )?;
    let total: u64 = t.put_backs.iter().map(|&n| u64::from(n)).sum();
    write_attr(&g, "put_backs", total)?;
    write_str_attr(&g, "scheme", t.scheme)?;
    write_attr(&g, "substeps", t.substeps as u64)?;
    write_attr(&g, "seed", t.seed)?;
    write_str_attr(&g, "source", t.source)?;
    write_str_attr(&g, "flow", t.flow)?;
    Ok(())
}

/// Reads the stress histories of a `track` file.
pub fn read_stress_histories(path: &Path) -> Result<StressHistories> {
    let file = open(path)?;
    let ds = file.dataset("track/stress").map_err(|_| {
        InputError::new(format!(
            "{}: missing dataset track/stress (not a track file?)",
            path.display()
        ))
    })?;
    let shape = ds.shape();
    if shape.len() != 2 || shape[0] == 0 || shape[1] < 2 {
        return Err(InputError::new(format!(
            "{}: track/stress must be (tracers, samples) with at least 2 samples, got {shape:?}",
            path.display()
        ))
        .into());
    }
    let flat: Vec<f64> = ds.read_raw()?;
    let time = read_1d(&file, path, "track/time")?;
    if time.len() != shape[1] {
        return Err(InputError::new(format!(
            "{}: track/time has {} samples but track/stress has {}",
            path.display(),
            time.len(),
            shape[1]
        ))
        .into());
    }
    let dt = time[1] - time[0];
    if !(dt.is_finite() && dt > 0.0) {
        return Err(
            InputError::new(format!("{}: track/time is not increasing", path.display())).into(),
        );
    }
    Ok(StressHistories {
        dt,
        stress: flat.chunks(shape[1]).map(|c| c.to_vec()).collect(),
    })
}
