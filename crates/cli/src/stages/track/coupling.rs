//! From the flow stage's tracking nodes to tracer histories: the zoned field built once per zone
//! in its own frame, and the loop that feeds it flow steps (stored or freshly solved) while the
//! tracers advance on a uniform record grid.

use std::cell::Cell;

use anyhow::{bail, Result};
use flow::mesh::Point;
use track::field::{Disk, RigidMotion, Zone, ZonedField};
use track::shepard::ShepardParams;
use track::tracer::{Annulus, BoundaryPoint, Domain, StepRecord, TracerParams, Tracers};

use super::domain::MixerDomain;
use crate::store::flow::TrackingZone;

/// A sliding interface as the field needs it: the circle that bounds a rotor zone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InterfaceCircle {
    /// Centre, m.
    pub centre: Point,
    /// Radius, m.
    pub radius: f64,
    /// The zone inside the circle.
    pub rotor_zone: usize,
}

/// The fluid the tracers live in, for each geometry the flow stage has.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackDomain {
    /// The twin-rotor mixer.
    Mixer(MixerDomain),
    /// The Couette annulus.
    Annulus(Annulus),
}

impl TrackDomain {
    /// The walls at time `t` as closed polylines, for drawing.
    pub fn outline(&self, t: f64) -> Vec<Vec<[f64; 2]>> {
        match self {
            Self::Mixer(d) => d.outline(t, 360),
            Self::Annulus(d) => [d.inner(), d.outer()]
                .into_iter()
                .filter(|&r| r > 0.0)
                .map(|r| {
                    let c = d.centre();
                    (0..=360)
                        .map(|i| {
                            let a = std::f64::consts::TAU * i as f64 / 360.0;
                            [c[0] + r * a.cos(), c[1] + r * a.sin()]
                        })
                        .collect()
                })
                .collect(),
        }
    }
}

impl Domain for TrackDomain {
    fn contains(&self, p: [f64; 2], t: f64) -> bool {
        match self {
            Self::Mixer(d) => d.contains(p, t),
            Self::Annulus(d) => d.contains(p, t),
        }
    }

    fn nearest_boundary(&self, p: [f64; 2], t: f64) -> BoundaryPoint {
        match self {
            Self::Mixer(d) => d.nearest_boundary(p, t),
            Self::Annulus(d) => d.nearest_boundary(p, t),
        }
    }

    fn bounds(&self) -> [[f64; 2]; 2] {
        match self {
            Self::Mixer(d) => d.bounds(),
            Self::Annulus(d) => d.bounds(),
        }
    }
}

/// The zoned field of the flow stage's per-zone nodes, zones in the flow's order: a rotor zone
/// owns the open disk of its interface circle, every other zone the rest (outside all circles),
/// so a query never mixes nodes across a sliding interface. Each zone's Shepard geometry is
/// built here, once, in the zone's frame (default [`ShepardParams`]).
///
/// # Errors
///
/// A zone's Shepard geometry error (too few or degenerate nodes), naming the zone.
pub fn zoned_field(zones: &[TrackingZone], interfaces: &[InterfaceCircle]) -> Result<ZonedField> {
    let mut built = Vec::with_capacity(zones.len());
    for (z, zone) in zones.iter().enumerate() {
        let motion = RigidMotion::rotating(zone.centre, 0.0, zone.omega);
        let own: Vec<InterfaceCircle> = interfaces
            .iter()
            .filter(|i| i.rotor_zone == z)
            .copied()
            .collect();
        let params = ShepardParams::default();
        let nodes = zone.nodes.clone();
        let made = match own.as_slice() {
            [i] => Zone::new(
                nodes,
                params,
                motion,
                Disk {
                    centre: i.centre,
                    radius: i.radius,
                },
            ),
            [] => {
                let circles: Vec<InterfaceCircle> = interfaces.to_vec();
                Zone::new(nodes, params, motion, move |xi: [f64; 2]| {
                    circles.iter().all(|c| {
                        let (dx, dy) = (xi[0] - c.centre[0], xi[1] - c.centre[1]);
                        dx * dx + dy * dy >= c.radius * c.radius
                    })
                })
            }
            _ => bail!(
                "zone {} is inside {} interface circles",
                zone.name,
                own.len()
            ),
        };
        built.push(made.map_err(|e| anyhow::anyhow!("tracking zone {} ({z}): {e}", zone.name))?);
    }
    Ok(ZonedField::new(built)?)
}

/// One flow step for the tracker: its time, s, and per zone the node values.
pub type FlowValues = (f64, Vec<Vec<[f64; 7]>>);

/// Tracer histories on a uniform record grid, tracer-major.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackHistories {
    /// Record times, s: `t0 + n dt`.
    pub time: Vec<f64>,
    /// Record interval, s.
    pub dt: f64,
    /// Tracers.
    pub tracers: usize,
    /// Positions, m: `position[(i * S + n) * 2 + d]`.
    pub position: Vec<f64>,
    /// Stress `mu gdot`, Pa: `stress[i * S + n]`.
    pub stress: Vec<f64>,
    /// Mixing index lambda: `mixing[i * S + n]`.
    pub mixing: Vec<f64>,
    /// Put-backs into the fluid per tracer over the run.
    pub projections: Vec<u32>,
    /// Flow steps pushed into the field.
    pub flow_steps: usize,
}

impl TrackHistories {
    /// Records per tracer.
    pub fn samples(&self) -> usize {
        self.time.len()
    }

    /// Put-backs of all tracers.
    pub fn put_backs(&self) -> u64 {
        self.projections.iter().map(|&n| u64::from(n)).sum()
    }

    /// Tracer `i`'s stress history.
    pub fn stress_of(&self, i: usize) -> &[f64] {
        let s = self.samples();
        &self.stress[i * s..(i + 1) * s]
    }
}

/// What the tracking loop needs besides the field and the flow steps.
#[derive(Debug)]
pub struct TrackPlan {
    /// Initial tracers, at the first flow step's time.
    pub tracers: Tracers,
    /// Integration settings.
    pub params: TracerParams,
    /// Record interval, s.
    pub dt: f64,
    /// Records per tracer, the first at the first flow step's time.
    pub samples: usize,
}

/// Where a tracking run continues from a checkpoint: the records done and the state after them.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackResume {
    /// Records done: the run continues with this record.
    pub records: usize,
    /// Their positions, m, tracer-major `(N, records, 2)`.
    pub position: Vec<f64>,
    /// Their stresses, Pa, `(N, records)`.
    pub stress: Vec<f64>,
    /// Their mixing indices, `(N, records)`.
    pub mixing: Vec<f64>,
    /// The tracers at record `records`' time (positions and put-back counts).
    pub tracers: Tracers,
    /// Flow steps pushed so far: the caller's `next` must start at flow step
    /// `pushed - min(pushed, 2)` (the field's window is refilled with the last two).
    pub pushed: usize,
    /// The first record's time, s.
    pub t0: f64,
}

impl TrackResume {
    /// The index of the first flow step `next` must give when resuming from here.
    pub fn first_flow_step(&self) -> usize {
        self.pushed - self.pushed.min(2)
    }
}

/// A run between two records, as a checkpoint sees it.
#[derive(Debug)]
pub struct TrackPoint<'a> {
    /// Records done (`0..records` are filled in `histories`).
    pub records: usize,
    /// The histories so far (later records not yet filled).
    pub histories: &'a TrackHistories,
    /// The tracers at record `records`' time.
    pub tracers: &'a Tracers,
    /// Flow steps pushed so far.
    pub pushed: usize,
}

/// Advances `plan.tracers` through `field` fed by `next` (flow steps in increasing time), one
/// record every `plan.dt` from the first step's time on; `progress(n)` after record n.
///
/// Between two records the tracers are advanced by `plan.params` (scheme, substeps), split at any
/// flow step that falls inside: an advance never leaves the window of the two flow steps the
/// field holds, which it interpolates linearly in time. With the record interval equal to the
/// flow step and aligned with it (the default), each record is one step of the scheme from one
/// flow step to the next, as the paper's explicit Euler.
///
/// # Errors
///
/// `next`'s errors; the flow ending before the last record; the tracker's errors (a tracer
/// outside every zone's data, a failed put-back).
pub fn track(
    field: ZonedField,
    domain: &TrackDomain,
    plan: TrackPlan,
    next: impl FnMut() -> Result<Option<FlowValues>>,
    progress: impl FnMut(usize),
) -> Result<TrackHistories> {
    track_resumable(field, domain, plan, next, progress, None, |_| Ok(()))
}

/// [`track`], continuing from `resume` (then `plan.tracers` is ignored and `next` starts at
/// [`TrackResume::first_flow_step`]), and calling `checkpoint` after every record but the last,
/// with everything a later run needs to continue from there. The result does not depend on where
/// a run was resumed: the field holds the same two flow steps, the tracers the same numbers.
///
/// # Errors
///
/// Those of [`track`]; a `resume` that does not fit the plan; `checkpoint`'s errors.
pub fn track_resumable(
    mut field: ZonedField,
    domain: &TrackDomain,
    plan: TrackPlan,
    mut next: impl FnMut() -> Result<Option<FlowValues>>,
    mut progress: impl FnMut(usize),
    resume: Option<TrackResume>,
    mut checkpoint: impl FnMut(&TrackPoint) -> Result<()>,
) -> Result<TrackHistories> {
    let TrackPlan {
        mut tracers,
        params,
        dt,
        samples,
    } = plan;
    if samples < 2 {
        bail!("a tracking run needs at least 2 records, got {samples}");
    }
    let pushed = Cell::new(resume.as_ref().map_or(0, |r| r.first_flow_step()));
    let mut push = |field: &mut ZonedField| -> Result<bool> {
        let Some((time, values)) = next()? else {
            return Ok(false);
        };
        let flat: Vec<&[f64]> = values.iter().map(|v| v.as_flattened()).collect();
        field.push_step(time, &flat)?;
        pushed.set(pushed.get() + 1);
        Ok(true)
    };
    let (t0, first_record) = match &resume {
        None => {
            if !push(&mut field)? {
                bail!("the flow has no step");
            }
            (field.latest_time().expect("one step"), 0)
        }
        Some(r) => {
            if r.records == 0 || r.records >= samples || r.tracers.len() != tracers.len() {
                bail!(
                    "the checkpoint ({} records of {} tracers) does not fit the run ({samples} \
                     records of {} tracers)",
                    r.records,
                    r.tracers.len(),
                    tracers.len()
                );
            }
            for _ in r.first_flow_step()..r.pushed {
                if !push(&mut field)? {
                    bail!("the flow ends before the checkpoint's flow steps");
                }
            }
            (r.t0, r.records)
        }
    };
    let n = tracers.len();
    let mut out = TrackHistories {
        time: (0..samples).map(|k| t0 + k as f64 * dt).collect(),
        dt,
        tracers: n,
        position: vec![0.0; n * samples * 2],
        stress: vec![0.0; n * samples],
        mixing: vec![0.0; n * samples],
        projections: Vec::new(),
        flow_steps: 0,
    };
    if let Some(r) = resume {
        let m = r.records;
        if r.stress.len() != n * m || r.mixing.len() != n * m || r.position.len() != n * m * 2 {
            bail!("the checkpoint's histories do not hold {m} records of {n} tracers");
        }
        for i in 0..n {
            let (a, b) = (i * samples, i * m);
            out.stress[a..a + m].copy_from_slice(&r.stress[b..b + m]);
            out.mixing[a..a + m].copy_from_slice(&r.mixing[b..b + m]);
            out.position[2 * a..2 * (a + m)].copy_from_slice(&r.position[2 * b..2 * (b + m)]);
        }
        tracers = r.tracers;
        progress(m);
    }
    let store = |k: usize, r: &StepRecord, out: &mut TrackHistories| {
        for i in 0..n {
            out.stress[i * samples + k] = r.stress[i];
            out.mixing[i * samples + k] = r.mixing[i];
            out.position[(i * samples + k) * 2] = r.positions[i][0];
            out.position[(i * samples + k) * 2 + 1] = r.positions[i][1];
        }
    };
    for k in first_record..samples - 1 {
        let (mut t, target) = (out.time[k], out.time[k + 1]);
        let mut first = None;
        while t < target {
            while field.latest_time().is_some_and(|l| l <= t) {
                if !push(&mut field)? {
                    bail!(
                        "the flow ends at t = {:e} s, before the tracking run's end at {:e} s",
                        field.latest_time().unwrap_or(t),
                        out.time[samples - 1]
                    );
                }
            }
            let end = target.min(field.latest_time().expect("a step"));
            let (record, _) = tracers.advance(&field, domain, t, end, &params)?;
            first.get_or_insert(record);
            t = end;
        }
        store(k, &first.expect("t < target once"), &mut out);
        progress(k + 1);
        if k + 1 < samples - 1 {
            checkpoint(&TrackPoint {
                records: k + 1,
                histories: &out,
                tracers: &tracers,
                pushed: pushed.get(),
            })?;
        }
    }
    let last = tracers.sample(&field, out.time[samples - 1])?;
    store(samples - 1, &last, &mut out);
    progress(samples);
    out.projections = tracers.projections().to_vec();
    out.flow_steps = pushed.get();
    Ok(out)
}
