//! A set of tracers and their advance through a velocity field by one flow step.

use rayon::prelude::*;

use super::domain::Domain;
use super::params::TracerParams;
use super::project::{offset_length, put_back};
use super::record::{StepInfo, StepRecord};
use super::seed::seed_uniform;
use crate::error::TrackError;
use crate::field::{FlowSample, VelocityField};

/// Tracer positions and how often each was put back into the fluid.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracers {
    positions: Vec<[f64; 2]>,
    projections: Vec<u32>,
}

/// One tracer's step: its sample at the start, its new position, its put-backs.
struct Moved {
    start: FlowSample,
    position: [f64; 2],
    projected: u32,
}

impl Tracers {
    /// Tracers at `positions`, each of which must be in the fluid of `domain` at time `t`.
    ///
    /// # Errors
    ///
    /// [`TrackError::NoTracers`], [`TrackError::TracerOutsideFluid`] (the first such tracer).
    pub fn new<D: Domain + ?Sized>(
        positions: Vec<[f64; 2]>,
        domain: &D,
        t: f64,
    ) -> Result<Self, TrackError> {
        if positions.is_empty() {
            return Err(TrackError::NoTracers);
        }
        if let Some((tracer, p)) = positions
            .iter()
            .enumerate()
            .find(|(_, &p)| !domain.contains(p, t))
        {
            return Err(TrackError::TracerOutsideFluid {
                tracer,
                x: p[0],
                y: p[1],
                time: t,
            });
        }
        let projections = vec![0; positions.len()];
        Ok(Self {
            positions,
            projections,
        })
    }

    /// The same tracers with the put-back counts `projections` (one per tracer): to continue a
    /// run from a checkpoint of [`Tracers::positions`] and [`Tracers::projections`].
    ///
    /// # Errors
    ///
    /// [`TrackError::ProjectionCount`] when the lengths differ.
    pub fn with_projections(mut self, projections: Vec<u32>) -> Result<Self, TrackError> {
        if projections.len() != self.positions.len() {
            return Err(TrackError::ProjectionCount {
                tracers: self.positions.len(),
                got: projections.len(),
            });
        }
        self.projections = projections;
        Ok(self)
    }

    /// `count` tracers uniformly at random in the fluid at time `t` (seeded; `seed.rs`).
    ///
    /// # Errors
    ///
    /// [`TrackError::NoTracers`], [`TrackError::SeedingFailed`].
    pub fn seed<D: Domain + ?Sized>(
        domain: &D,
        count: usize,
        t: f64,
        seed: u64,
    ) -> Result<Self, TrackError> {
        Self::new(seed_uniform(domain, count, t, seed)?, domain, t)
    }

    /// Number of tracers.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: there is at least one tracer.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Current positions.
    pub fn positions(&self) -> &[[f64; 2]] {
        &self.positions
    }

    /// Put-backs per tracer so far.
    pub fn projections(&self) -> &[u32] {
        &self.projections
    }

    /// Put-backs of all tracers so far.
    pub fn total_projections(&self) -> u64 {
        self.projections.iter().map(|&n| u64::from(n)).sum()
    }

    /// The record at the current positions at time `t` (for the last step of a run).
    ///
    /// # Errors
    ///
    /// The field's error for the lowest-index failing tracer, in [`TrackError::AtTracer`].
    pub fn sample<F: VelocityField + ?Sized>(
        &self,
        field: &F,
        t: f64,
    ) -> Result<StepRecord, TrackError> {
        let samples = first_error(
            self.positions
                .par_iter()
                .map(|&p| field.sample(p, t))
                .collect(),
        )?;
        Ok(record(t, self.positions.clone(), &samples))
    }

    /// Advances every tracer from `t0` to `t1` through `field` (`params.substeps` steps of
    /// `params.scheme`), putting back into `domain` any that leave it (`project.rs`), and
    /// returns the record at `t0` (the positions before the step; their sample is the step's
    /// first stage, so it costs nothing extra).
    ///
    /// A stage point outside the fluid is evaluated at its put-back point (not counted): the
    /// field is only defined in the fluid. Parallel over tracers (rayon); each tracer's numbers
    /// are computed by one thread in a fixed order, so they do not depend on the thread count.
    ///
    /// # Errors
    ///
    /// [`TracerParams::validate`]'s, [`TrackError::NonIncreasingTime`] unless `t0 < t1` (finite),
    /// and the field's or the projection's error for the lowest-index failing tracer, in
    /// [`TrackError::AtTracer`]. On error the tracers are unchanged.
    pub fn advance<F: VelocityField + ?Sized, D: Domain + ?Sized>(
        &mut self,
        field: &F,
        domain: &D,
        t0: f64,
        t1: f64,
        params: &TracerParams,
    ) -> Result<(StepRecord, StepInfo), TrackError> {
        params.validate()?;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(TrackError::NonIncreasingTime {
                previous: t0,
                time: t1,
            });
        }
        let offset = offset_length(domain, params.wall_offset);
        let moved = first_error(
            self.positions
                .par_iter()
                .map(|&p| move_one(field, domain, p, t0, t1, params, offset))
                .collect(),
        )?;
        let samples: Vec<FlowSample> = moved.iter().map(|m| m.start).collect();
        let before = std::mem::replace(
            &mut self.positions,
            moved.iter().map(|m| m.position).collect(),
        );
        let mut projected = 0;
        for (count, m) in self.projections.iter_mut().zip(&moved) {
            *count += m.projected;
            projected += m.projected as usize;
        }
        let info = StepInfo {
            projected,
            evaluations: self.len() * params.substeps * params.scheme.stages(),
        };
        Ok((record(t0, before, &samples), info))
    }
}

/// One tracer from `(p, t0)` to `t1`.
fn move_one<F: VelocityField + ?Sized, D: Domain + ?Sized>(
    field: &F,
    domain: &D,
    p: [f64; 2],
    t0: f64,
    t1: f64,
    params: &TracerParams,
    offset: f64,
) -> Result<Moved, TrackError> {
    let start = field.sample(p, t0)?;
    let n = params.substeps;
    // Sub-step boundaries, the last exactly t1 and none past it by rounding.
    let time = |k: usize| {
        if k == n {
            t1
        } else {
            (t0 + (t1 - t0) * (k as f64 / n as f64)).min(t1)
        }
    };
    let stage = |q: [f64; 2], t: f64| -> Result<[f64; 2], TrackError> {
        let (q, _) = put_back(domain, q, t, offset)?;
        field.velocity(q, t)
    };
    let (mut x, mut projected) = (p, 0);
    for k in 0..n {
        let (ta, tb) = (time(k), time(k + 1));
        let k1 = if k == 0 {
            start.velocity
        } else {
            stage(x, ta)?
        };
        let next = params.scheme.step(x, ta, tb, k1, stage)?;
        let (next, back) = put_back(domain, next, tb, offset)?;
        x = next;
        projected += u32::from(back);
    }
    Ok(Moved {
        start,
        position: x,
        projected,
    })
}

/// The results in tracer order, or the first tracer's error.
fn first_error<T>(results: Vec<Result<T, TrackError>>) -> Result<Vec<T>, TrackError> {
    results
        .into_iter()
        .enumerate()
        .map(|(tracer, r)| {
            r.map_err(|e| TrackError::AtTracer {
                tracer,
                source: Box::new(e),
            })
        })
        .collect()
}

/// A record from positions and their samples.
fn record(time: f64, positions: Vec<[f64; 2]>, samples: &[FlowSample]) -> StepRecord {
    StepRecord {
        time,
        positions,
        stress: samples.iter().map(FlowSample::stress).collect(),
        mixing: samples.iter().map(FlowSample::mixing_index).collect(),
    }
}
