//! The tracking stage: tracers advected through the mixer's flow, either from a stored flow file
//! or beside the flow solver, into per-tracer position, stress and mixing-index histories.
//!
//! - [`MixerDomain`] (`domain.rs`): the mixer's fluid region at the rotor angles of time t, built
//!   from the flow stage's geometry, for the tracers' put-back.
//! - `coupling.rs`: the zoned field built once per zone in its own frame ([`zoned_field`]) and
//!   the loop that pushes flow steps into it and advances the tracers on a uniform record grid
//!   ([`track`]); a flow step is two steps in memory, never more.
//! - `periodic.rs`: a stored period of a periodic flow repeated for a longer run ([`ZoneTurn`]).
//! - [`run_stored`] reads the steps from a flow file; [`run_in_process`] solves each rotor
//!   position with the quasi-steady solver and feeds its tracking nodes straight in. On the same
//!   flow both give the same histories.

mod coupling;
mod domain;
mod periodic;
pub mod stage;

use std::f64::consts::TAU;

use anyhow::{bail, Result};
use flow::mesh::Mesh;
use flow::progress::NoProgress;
use flow::solver::QuasiSteadySolver;
use track::tracer::{Scheme, TracerParams, Tracers};

pub use coupling::{
    track, track_resumable, zoned_field, FlowValues, InterfaceCircle, TrackDomain, TrackHistories,
    TrackPlan, TrackPoint, TrackResume,
};
pub use domain::{MixerDomain, ROTOR_WINDOW};
pub use periodic::ZoneTurn;

use crate::case::TrackSection;
use crate::error::InputError;
use crate::store::flow::{FlowFile, TrackingMap, TrackingZone};

/// The checked settings of a `[track]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackSettings {
    /// Number of tracers.
    pub tracers: usize,
    /// Duration in rotor revolutions.
    pub periods: f64,
    /// Seed of the initial positions.
    pub seed: u64,
    /// Record interval, s (`None`: the flow's step).
    pub dt: Option<f64>,
    /// Integrator, substeps and wall offset.
    pub params: TracerParams,
}

fn bad(field: &str, message: impl std::fmt::Display) -> anyhow::Error {
    InputError::new(format!("track.{field}: {message}")).into()
}

impl TrackSettings {
    /// Checks a `[track]` section, naming the first bad field and its range.
    pub fn resolve(s: &TrackSection) -> Result<Self> {
        if !(1..=10_000_000).contains(&s.tracers) {
            return Err(bad(
                "tracers",
                format!("must be in 1 ..= 10000000, got {}", s.tracers),
            ));
        }
        if !(s.periods.is_finite() && s.periods > 0.0 && s.periods <= 1000.0) {
            return Err(bad(
                "periods",
                format!("must be in (0, 1000], got {}", s.periods),
            ));
        }
        let scheme = match s.scheme.as_str() {
            "euler" => Scheme::Euler,
            "rk2" => Scheme::Rk2,
            "rk4" => Scheme::Rk4,
            other => {
                return Err(bad(
                    "scheme",
                    format!("must be \"euler\", \"rk2\" or \"rk4\", got {other:?}"),
                ))
            }
        };
        if !(s.dt.is_finite() && s.dt >= 0.0) {
            return Err(bad(
                "dt",
                format!("must be >= 0 s (0 = the flow's step), got {}", s.dt),
            ));
        }
        if !(1..=1000).contains(&s.substeps) {
            return Err(bad(
                "substeps",
                format!("must be in 1 ..= 1000, got {}", s.substeps),
            ));
        }
        let params = TracerParams {
            scheme,
            substeps: s.substeps,
            wall_offset: s.wall_offset,
        };
        params
            .validate()
            .map_err(|e| bad("wall_offset", format!("{e} (must be in (0, 0.01))")))?;
        Ok(Self {
            tracers: s.tracers,
            periods: s.periods,
            seed: s.seed,
            dt: (s.dt > 0.0).then_some(s.dt),
            params,
        })
    }

    /// The record interval and count for a flow with step `flow_dt` (s) and zones `zones`:
    /// `periods` revolutions of the fastest zone, `2 pi / max |omega|`.
    ///
    /// # Errors
    ///
    /// When no zone turns.
    pub fn grid(&self, flow_dt: f64, zones: &[TrackingZone]) -> Result<(f64, usize)> {
        let omega = zones.iter().map(|z| z.omega.abs()).fold(0.0, f64::max);
        if omega == 0.0 {
            return Err(bad(
                "periods",
                "counts rotor revolutions, but no zone of the flow turns",
            ));
        }
        let dt = self.dt.unwrap_or(flow_dt);
        let duration = self.periods * TAU / omega;
        let samples = (duration / dt).round() as usize + 1;
        Ok((dt, samples.max(2)))
    }

    /// The plan of a run of `tracers` recorded every `dt` (s), `samples` times.
    pub fn plan(&self, tracers: Tracers, dt: f64, samples: usize) -> TrackPlan {
        TrackPlan {
            tracers,
            params: self.params,
            dt,
            samples,
        }
    }

    /// The initial tracers in `domain` at `t0`.
    ///
    /// # Errors
    ///
    /// Seeding failures.
    pub fn seed_tracers(&self, domain: &TrackDomain, t0: f64) -> Result<Tracers> {
        Ok(Tracers::seed(domain, self.tracers, t0, self.seed)?)
    }
}

/// The interface circles of a flow file's mesh.
pub fn stored_interfaces(file: &FlowFile) -> Vec<InterfaceCircle> {
    let m = file.mesh();
    (0..m.interface_radius.len())
        .map(|i| InterfaceCircle {
            centre: m.interface_centre[i],
            radius: m.interface_radius[i],
            rotor_zone: m.interface_rotor_zone[i],
        })
        .collect()
}

/// The interface circles of a mesh.
pub fn mesh_interfaces(mesh: &Mesh) -> Vec<InterfaceCircle> {
    mesh.interfaces
        .iter()
        .map(|i| InterfaceCircle {
            centre: i.centre,
            radius: i.radius,
            rotor_zone: i.rotor_zone,
        })
        .collect()
}

/// Tracks through the steps of a flow file. With `period` (s; the flow's period, e.g. the mixer's
/// half turn) a file holding less than the run repeats (`periodic.rs`); without, the run must fit
/// in the stored times.
///
/// # Errors
///
/// Reading errors, a flow too short for the run, the tracker's errors.
pub fn run_stored(
    settings: &TrackSettings,
    file: &FlowFile,
    domain: &TrackDomain,
    period: Option<f64>,
    progress: impl FnMut(usize),
    start: impl FnMut(usize),
) -> Result<TrackHistories> {
    run_stored_resumable(
        settings,
        file,
        domain,
        period,
        progress,
        start,
        None,
        |_| Ok(()),
    )
}

/// [`run_stored`], continuing from `resume` (made by `checkpoint` in an earlier run of the same
/// settings and file) and calling `checkpoint` after every record but the last
/// ([`track_resumable`]): the histories are the same bit for bit whether or where the run was
/// interrupted.
///
/// # Errors
///
/// Those of [`run_stored`] and [`track_resumable`].
#[allow(clippy::too_many_arguments)]
pub fn run_stored_resumable(
    settings: &TrackSettings,
    file: &FlowFile,
    domain: &TrackDomain,
    period: Option<f64>,
    progress: impl FnMut(usize),
    mut start: impl FnMut(usize),
    resume: Option<TrackResume>,
    checkpoint: impl FnMut(&TrackPoint) -> Result<()>,
) -> Result<TrackHistories> {
    let times = file.times().to_vec();
    if times.is_empty() {
        bail!("{}: the flow file has no step", file.path().display());
    }
    let flow_dt = if times.len() > 1 {
        times[1] - times[0]
    } else {
        file.number("dt")?
    };
    let zones = file.tracking_zones();
    let (dt, samples) = settings.grid(flow_dt, zones)?;
    let end = times[0] + (samples - 1) as f64 * dt;
    // Repeat only when the file is shorter than the run and within one period.
    let repeat = period
        .filter(|&p| *times.last().expect("a step") < end && times.last() < Some(&(times[0] + p)));
    let turns = match repeat {
        Some(p) => zones
            .iter()
            .map(|z| ZoneTurn::new(z, p))
            .collect::<Result<Vec<_>>>()?,
        None => Vec::new(),
    };
    let field = zoned_field(zones, &stored_interfaces(file))?;
    let tracers = settings.seed_tracers(domain, times[0])?;
    start(samples);
    let mut index = resume.as_ref().map_or(0, TrackResume::first_flow_step);
    let next = || -> Result<Option<FlowValues>> {
        let (cycle, s) = (index / times.len(), index % times.len());
        index += 1;
        let shift = match repeat {
            Some(p) => cycle as f64 * p,
            None if cycle > 0 => return Ok(None),
            None => 0.0,
        };
        let step = file.tracking_step(s)?;
        let values = if turns.is_empty() {
            step.values
        } else {
            step.values
                .iter()
                .zip(&turns)
                .map(|(v, turn)| turn.apply(v, cycle))
                .collect()
        };
        Ok(Some((step.time + shift, values)))
    };
    track_resumable(
        field,
        domain,
        settings.plan(tracers, dt, samples),
        next,
        progress,
        resume,
        checkpoint,
    )
}

/// Tracks beside the flow solver: solves the rotor positions at `t = k flow_dt`, k = 0, 1, ...,
/// each warm-started from the one before, and pushes each one's tracking nodes (mapped to fixed
/// per-zone node sets by [`TrackingMap`]) into the field as soon as it is solved; nothing is
/// stored.
///
/// # Errors
///
/// The solver's errors, the tracker's.
pub fn run_in_process(
    settings: &TrackSettings,
    solver: &mut QuasiSteadySolver,
    flow_dt: f64,
    domain: &TrackDomain,
    progress: impl FnMut(usize),
    mut start: impl FnMut(usize),
) -> Result<TrackHistories> {
    let first = solver.solve_at_time(0.0, &NoProgress)?;
    let map = TrackingMap::new(solver.mesh(), &first)?;
    let zones = map.zones().to_vec();
    let (dt, samples) = settings.grid(flow_dt, &zones)?;
    let field = zoned_field(&zones, &mesh_interfaces(solver.mesh()))?;
    let tracers = settings.seed_tracers(domain, 0.0)?;
    start(samples);
    let mut pending = Some(map.values(solver.mesh(), &first)?);
    let mut k = 0;
    let next = || -> Result<Option<FlowValues>> {
        let t = k as f64 * flow_dt;
        k += 1;
        if let Some(values) = pending.take() {
            return Ok(Some((t, values)));
        }
        let sol = solver.solve_at_time(t, &NoProgress)?;
        Ok(Some((t, map.values(solver.mesh(), &sol)?)))
    };
    track(
        field,
        domain,
        settings.plan(tracers, dt, samples),
        next,
        progress,
    )
}

#[cfg(test)]
mod tests;
