//! The flow stage: from a `[flow]` case section to `flow.h5` (layout in `store::flow` and
//! `docs/data-format.md`), its XDMF sidecar, the distributions CSV and the figures.
//!
//! Resuming: each stored step is written, atomically, as its own file in `NAME.h5.parts/`
//! (with, for a transient run, the two time levels to restart from), next to a `fingerprint`
//! file and `layout.h5` (mesh and tracking nodes). `--resume` keeps the parts when the
//! fingerprint matches and continues after the last one; the finished `NAME.h5` is assembled
//! from them, written atomically, and the folder removed. A finished file whose fingerprint
//! matches the case is not recomputed.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::Instant;

use anyhow::{Context, Result};
use flow::geometry::{ChannelGeometry, CouetteGeometry, MixerGeometry, RotorProfile};
use flow::mesh::Mesh;
use flow::solver::{
    FlowParams, QuarterTurnMirror, QuasiSteadySolver, ReversedReflection, Solution, State,
    TransientSolver,
};
use flow::{FlowError, Progress};

use crate::cache::Fingerprint;
use crate::case::{Case, FlowSection};
use crate::error::InputError;
use crate::store::flow::{
    read_mesh, read_part_state, read_restart, read_step, step_name, write_distributions,
    write_mesh, write_restart, write_step, write_step_summaries, xdmf, Distributions, StepRecord,
    StepSummary, StoredMesh, TrackingMap, TrackingZone,
};
use crate::store::{self, write_attr, write_str_attr};

mod schedule;

pub(crate) use schedule::lane_blocks;
use schedule::{Next, Schedule};

/// Which geometry, with its checked parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// The twin-rotor mixer section.
    Mixer(MixerGeometry),
    /// The circular Couette annulus.
    Couette(CouetteGeometry),
    /// The plane channel.
    Channel(ChannelGeometry),
}

impl Geometry {
    /// "mixer", "couette" or "channel".
    pub fn name(&self) -> &'static str {
        match self {
            Geometry::Mixer(_) => "mixer",
            Geometry::Couette(_) => "couette",
            Geometry::Channel(_) => "channel",
        }
    }

    /// Builds the mesh.
    pub fn mesh(&self) -> Result<Mesh, FlowError> {
        match self {
            Geometry::Mixer(g) => g.mesh(),
            Geometry::Couette(g) => g.mesh(),
            Geometry::Channel(g) => g.mesh(),
        }
    }
}

/// Quasi-steady or transient.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// One inertia-free solve per rotor position.
    QuasiSteady,
    /// BDF2 time marching from the quasi-steady flow at t = 0.
    Transient,
}

impl Mode {
    /// "quasi-steady" or "transient".
    pub fn name(self) -> &'static str {
        match self {
            Mode::QuasiSteady => "quasi-steady",
            Mode::Transient => "transient",
        }
    }
}

/// The checked settings of a `[flow]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct FlowSettings {
    /// The geometry.
    pub geometry: Geometry,
    /// The mode.
    pub mode: Mode,
    /// Fluid and iteration settings.
    pub params: FlowParams,
    /// Time between steps or positions, s.
    pub dt: f64,
    /// Steps or positions, t = k dt for k = 0 .. steps - 1.
    pub steps: usize,
    /// Store every k-th step.
    pub store_every: usize,
    /// Cell fields as f32.
    pub single_precision: bool,
    /// Blocks of stored positions solved at the same time (1 in transient mode).
    pub lanes: usize,
    /// Start the positions a quarter turn after stored ones from their mirror images.
    pub mirror: bool,
}

fn bad(field: &str, message: impl std::fmt::Display) -> anyhow::Error {
    InputError::new(format!("flow.{field}: {message}")).into()
}

fn positive(field: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(bad(field, format!("must be finite and > 0, got {v}")));
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(bad(field, format!("must be finite, got {v}")));
    }
    Ok(())
}

fn range(field: &str, v: f64, lo: f64, hi: f64) -> Result<()> {
    if !(v.is_finite() && v > lo && v <= hi) {
        return Err(bad(field, format!("must lie in ({lo}, {hi}], got {v}")));
    }
    Ok(())
}

fn count(field: &str, v: usize, lo: usize, hi: usize) -> Result<()> {
    if v < lo || v > hi {
        return Err(bad(field, format!("must lie in {lo} ..= {hi}, got {v}")));
    }
    Ok(())
}

/// A geometry's own check, its field named under `flow.<geometry>.`.
fn geometry_error(prefix: &str, e: FlowError) -> anyhow::Error {
    match e {
        FlowError::InvalidParameter { name, message } => {
            InputError::new(format!("flow.{prefix}.{name}: {message}")).into()
        }
        FlowError::ImpossibleGeometry { name, message } => InputError::new(format!(
            "flow.{prefix}.{name}: impossible geometry: {message}"
        ))
        .into(),
        other => anyhow::Error::new(other).context(format!("flow.{prefix}")),
    }
}

/// rpm to rad/s.
fn rpm(v: f64) -> f64 {
    v * 2.0 * PI / 60.0
}

impl FlowSettings {
    /// Checks a `[flow]` section, naming the first bad field and its range.
    pub fn resolve(s: &FlowSection) -> Result<Self> {
        let mode = match s.mode.as_str() {
            "quasi-steady" => Mode::QuasiSteady,
            "transient" => Mode::Transient,
            other => {
                return Err(bad(
                    "mode",
                    format!("must be \"quasi-steady\" or \"transient\", got {other:?}"),
                ))
            }
        };
        range("power_law_index", s.power_law_index, 0.0, 2.0)?;
        if s.power_law_index < 0.1 {
            return Err(bad(
                "power_law_index",
                format!(
                    "must lie in [0.1, 2] (the solver is validated for 0.2 ... 1), got {}",
                    s.power_law_index
                ),
            ));
        }
        positive("consistency", s.consistency)?;
        positive("shear_rate_min", s.shear_rate_min)?;
        positive("shear_rate_max", s.shear_rate_max)?;
        if s.shear_rate_max <= s.shear_rate_min {
            return Err(bad(
                "shear_rate_max",
                format!(
                    "must exceed shear_rate_min = {}, got {}",
                    s.shear_rate_min, s.shear_rate_max
                ),
            ));
        }
        positive("density", s.density)?;
        range("dt", s.dt, 0.0, 1e3)?;
        count("store_every", s.store_every, 1, 1_000_000)?;
        range("tolerance", s.tolerance, 0.0, 0.1)?;
        if s.tolerance < 1e-13 {
            return Err(bad(
                "tolerance",
                format!("must lie in [1e-13, 0.1], got {}", s.tolerance),
            ));
        }
        count("max_iterations", s.max_iterations, 1, 100_000)?;
        let geometry = match s.geometry.as_str() {
            "mixer" => {
                let m = &s.mixer;
                range("mixer.resolution", m.resolution, 0.0, 10.0)?;
                range(
                    "mixer.land_half_angle_deg",
                    m.land_half_angle_deg,
                    0.0,
                    89.0,
                )?;
                finite("mixer.rotor_speed_rpm", m.rotor_speed_rpm)?;
                if m.rotor_speed_rpm == 0.0 {
                    return Err(bad("mixer.rotor_speed_rpm", "must be non-zero"));
                }
                positive("mixer.speed_ratio", m.speed_ratio)?;
                finite("mixer.left_tip_angle_deg", m.left_tip_angle_deg)?;
                finite("mixer.right_tip_angle_deg", m.right_tip_angle_deg)?;
                let g = MixerGeometry {
                    rotor: RotorProfile {
                        tip_radius: m.tip_radius,
                        root_radius: m.root_radius,
                        land_half_angle: m.land_half_angle_deg.to_radians(),
                    },
                    tip_clearance: m.tip_clearance,
                    centre_distance: m.centre_distance,
                    bridge_half_height: m.bridge_half_height,
                    interface_fraction: m.interface_fraction,
                    rotor_speed: rpm(m.rotor_speed_rpm),
                    speed_ratio: m.speed_ratio,
                    left_tip_angle: m.left_tip_angle_deg.to_radians(),
                    right_tip_angle: m.right_tip_angle_deg.to_radians(),
                    resolution: m.resolution,
                };
                // The rotor's own names are "rotor.tip_radius"...: report them as the case's.
                g.validate().map_err(|e| match e {
                    FlowError::InvalidParameter { name, message } => geometry_error(
                        "mixer",
                        FlowError::InvalidParameter {
                            name: name.trim_start_matches("rotor.").to_string(),
                            message,
                        },
                    ),
                    e => geometry_error("mixer", e),
                })?;
                Geometry::Mixer(g)
            }
            "couette" => {
                let c = &s.couette;
                finite("couette.speed_rpm", c.speed_rpm)?;
                for (f, v) in [
                    ("n_radial_rotor", c.n_radial_rotor),
                    ("n_radial_stator", c.n_radial_stator),
                ] {
                    count(&format!("couette.{f}"), v, 1, 10_000)?;
                }
                for (f, v) in [
                    ("n_theta_rotor", c.n_theta_rotor),
                    ("n_theta_stator", c.n_theta_stator),
                ] {
                    count(&format!("couette.{f}"), v, 8, 100_000)?;
                }
                let g = CouetteGeometry {
                    r_inner: c.r_inner,
                    r_outer: c.r_outer,
                    r_interface: c.r_interface,
                    omega: rpm(c.speed_rpm),
                    n_radial_rotor: c.n_radial_rotor,
                    n_radial_stator: c.n_radial_stator,
                    n_theta_rotor: c.n_theta_rotor,
                    n_theta_stator: c.n_theta_stator,
                    ..Default::default()
                };
                g.validate().map_err(|e| geometry_error("couette", e))?;
                Geometry::Couette(g)
            }
            "channel" => {
                let c = &s.channel;
                count("channel.n_x", c.n_x, 1, 100_000)?;
                count("channel.n_y", c.n_y, 2, 100_000)?;
                let g = ChannelGeometry {
                    length: c.length,
                    half_height: c.half_height,
                    pressure_drop: c.pressure_drop,
                    n_x: c.n_x,
                    n_y: c.n_y,
                    ..Default::default()
                };
                g.validate().map_err(|e| geometry_error("channel", e))?;
                Geometry::Channel(g)
            }
            other => {
                return Err(bad(
                    "geometry",
                    format!("must be \"mixer\", \"couette\" or \"channel\", got {other:?}"),
                ))
            }
        };
        let steps = if s.steps > 0 {
            count("steps", s.steps, 1, 10_000_000)?;
            s.steps
        } else {
            match &geometry {
                Geometry::Mixer(g) => {
                    let period = g.half_turn_period().ok_or_else(|| {
                        bad(
                            "steps",
                            "is 0 (automatic: a half turn) but the geometry repeats after a \
                             half turn only at speed_ratio = 1: set steps",
                        )
                    })?;
                    ((period / s.dt).round() as usize).max(1)
                }
                _ => 1,
            }
        };
        if mode == Mode::Transient && steps < 2 {
            return Err(bad(
                "steps",
                format!("a transient run needs at least 2 levels, got {steps}"),
            ));
        }
        count("lanes", s.lanes, 0, 4096)?;
        let lanes = match (mode, s.lanes) {
            (Mode::Transient, 0 | 1) => 1,
            (Mode::Transient, l) => {
                return Err(bad(
                    "lanes",
                    format!(
                        "must be 0 or 1 in transient mode (its steps follow one another), got {l}"
                    ),
                ))
            }
            (Mode::QuasiSteady, 0) => 2,
            (Mode::QuasiSteady, l) => l,
        };
        let params = FlowParams {
            consistency: s.consistency,
            power_law_index: s.power_law_index,
            shear_rate_min: s.shear_rate_min,
            shear_rate_max: s.shear_rate_max,
            density: s.density,
            tolerance: s.tolerance,
            max_iterations: s.max_iterations,
            ..Default::default()
        };
        params
            .validate()
            .map_err(|e| InputError::new(format!("flow: {e}")))?;
        Ok(Self {
            geometry,
            mode,
            params,
            dt: s.dt,
            steps,
            store_every: s.store_every,
            single_precision: s.single_precision,
            lanes,
            mirror: s.mirror,
        })
    }

    /// The mixer's symmetries as guesses ([`Images`]), when the positions can start from
    /// them: quasi-steady mode, `mirror` on, the mesh symmetric ([`QuarterTurnMirror::new`];
    /// [`ReversedReflection::new`] adds the reflection) and the quarter turn a whole number of
    /// stored steps.
    pub fn images(&self, mesh: &Mesh) -> Option<Images> {
        if !self.mirror || self.mode != Mode::QuasiSteady {
            return None;
        }
        let mirror = QuarterTurnMirror::new(mesh)?;
        let q = mirror.quarter / (self.dt * self.store_every as f64);
        let whole = q.round();
        if whole < 1.0 || (q - whole).abs() > 1e-9 * q {
            return None;
        }
        Some(Images {
            quarter: whole as usize,
            mirror,
            reflection: ReversedReflection::new(mesh),
        })
    }

    /// The solver steps that are stored, in order.
    pub fn stored_steps(&self) -> Vec<usize> {
        (0..self.steps).step_by(self.store_every).collect()
    }
}

/// The mixer's symmetries as the guesses of a quasi-steady sweep with `quarter` stored steps
/// per quarter turn: the position `s + quarter` starts from the mirror image of `s`, and with
/// the reversed point reflection the position `quarter - s` from the reflection of `s` (for
/// `s < quarter / 2`), so only the positions `0 ..= quarter / 2` start from their neighbours.
/// Each is still solved to the tolerance.
#[derive(Debug, Clone)]
pub struct Images {
    /// Stored steps per quarter turn.
    pub quarter: usize,
    /// `x -> -x`, a quarter turn later.
    pub mirror: QuarterTurnMirror,
    /// `(x, y) -> (-x, -y)` with the flow reversed, at a quarter turn minus the time.
    pub reflection: Option<ReversedReflection>,
}

impl Images {
    /// The stored position whose image is the guess for stored position `s`, if any.
    pub fn source(&self, s: usize) -> Option<usize> {
        image_source(s, self.quarter, self.reflection.is_some())
    }

    /// `(quarter, whether the reflection is used)`: the layout of the positions, for
    /// [`lane_blocks`].
    pub fn period(&self) -> (usize, bool) {
        (self.quarter, self.reflection.is_some())
    }

    /// The guess for `s` from `state`, the flow at [`source`](Self::source)`(s)`.
    pub fn image(&self, s: usize, state: &State) -> State {
        match &self.reflection {
            Some(r) if s < self.quarter => r.state(state),
            _ => self.mirror.state(state),
        }
    }
}

/// See [`Images::source`]: the mirror image from a quarter turn before, else (with
/// `reflect`) in the second half of the first quarter turn the reflection of `quarter - s`.
fn image_source(s: usize, quarter: usize, reflect: bool) -> Option<usize> {
    if s >= quarter {
        Some(s - quarter)
    } else if reflect && 2 * s > quarter {
        Some(quarter - s)
    } else {
        None
    }
}

/// The fingerprint of everything the flow stage reads: its case section.
pub fn fingerprint(section: &FlowSection) -> String {
    Fingerprint::default().add_toml("flow", section).hex()
}

/// A solved step handed to a sink.
pub struct SolvedStep<'a> {
    /// Index among the stored steps.
    pub stored: usize,
    /// Solver step / position index.
    pub step: usize,
    /// Time, s.
    pub time: f64,
    /// The flow.
    pub solution: &'a Solution,
    /// For a transient run, the current and previous levels to restart from.
    pub restart: Option<(&'a State, Option<&'a State>)>,
}

/// Where a resumed run starts.
#[derive(Clone, Debug, Default)]
pub struct ResumeFrom {
    /// Stored steps already done.
    pub stored_done: usize,
    /// The restart levels of the last stored step (transient runs).
    pub restart: Option<(State, Option<State>)>,
    /// Stop before this stored step (a shard's block ends there; quasi-steady only).
    pub stored_end: Option<usize>,
}

/// Turns a solver failure into a one-line error naming what diverged and what to try.
fn solve_error(e: FlowError, step: usize, time: f64) -> anyhow::Error {
    let hint = "try a larger shear_rate_min or power_law_index, more max_iterations, a looser \
                tolerance, or (transient) a smaller dt";
    match e {
        e @ (FlowError::Diverged { .. }
        | FlowError::NotConverged { .. }
        | FlowError::LinearSolver { .. }) => {
            anyhow::anyhow!("flow solve failed at step {step} (t = {time:.6e} s): {e}; {hint}")
        }
        e => anyhow::Error::new(e).context(format!("flow step {step}")),
    }
}

/// Checks that every field of a solution is finite, naming the first bad field and cell.
fn check_finite(sol: &Solution, step: usize, time: f64) -> Result<()> {
    fn bad_cell(mut values: impl Iterator<Item = f64>) -> Option<usize> {
        values.position(|v| !v.is_finite())
    }
    let checks = [
        (
            "velocity",
            bad_cell(sol.velocity.iter().map(|u| u[0] + u[1])),
        ),
        ("pressure", bad_cell(sol.pressure.iter().copied())),
        ("viscosity", bad_cell(sol.viscosity.iter().copied())),
        ("stress", bad_cell(sol.stress.iter().copied())),
    ];
    for (name, cell) in checks {
        if let Some(c) = cell {
            let x = sol.cell_centre[c];
            anyhow::bail!(
                "flow diverged at step {step} (t = {time:.6e} s): {name} is not finite in cell {c} \
                 at ({:.4e}, {:.4e}) m; try a larger shear_rate_min or power_law_index, or \
                 (transient) a smaller dt",
                x[0],
                x[1]
            );
        }
    }
    Ok(())
}

/// A guess for a stored quasi-steady position (by index), or `None` for the solver's own.
pub type Guess<'a> = dyn Fn(usize) -> Result<Option<State>> + Sync + 'a;

/// Solves the stored steps from `from` on, handing each to `sink`; `progress` sees every Picard
/// iteration. (The flow stage's quasi-steady lanes take their positions, and their guesses from
/// images, through a shared schedule instead; see [`run`].)
pub fn solve(
    settings: &FlowSettings,
    mesh: Mesh,
    from: ResumeFrom,
    progress: &dyn Progress,
    mut sink: impl FnMut(SolvedStep) -> Result<()>,
) -> Result<()> {
    let stored = settings.stored_steps();
    let dt = settings.dt;
    match settings.mode {
        Mode::QuasiSteady => {
            let mut solver = QuasiSteadySolver::new(mesh, settings.params.clone())
                .map_err(|e| InputError::new(format!("flow: {e}")))?;
            let end = from.stored_end.unwrap_or(stored.len()).min(stored.len());
            for (s, &k) in stored.iter().enumerate().take(end).skip(from.stored_done) {
                solve_position(&mut solver, s, k, dt, progress, &|_| Ok(None), &mut sink)?;
            }
        }
        Mode::Transient => {
            let params = settings.params.clone();
            let (mut solver, first) = match from.restart {
                Some((current, previous)) if from.stored_done > 0 => {
                    let k = stored[from.stored_done - 1];
                    let solver = TransientSolver::new(mesh, params, dt, Some(current))
                        .map_err(|e| InputError::new(format!("flow: {e}")))?
                        .starting_at(k as f64 * dt)
                        .resumed(previous, k);
                    (solver, k + 1)
                }
                _ => {
                    let mut qs = QuasiSteadySolver::new(mesh.clone(), params.clone())
                        .map_err(|e| InputError::new(format!("flow: {e}")))?;
                    let sol = qs
                        .solve_at_time(0.0, progress)
                        .map_err(|e| solve_error(e, 0, 0.0))?;
                    check_finite(&sol, 0, 0.0)?;
                    let state = sol.state();
                    sink(SolvedStep {
                        stored: 0,
                        step: 0,
                        time: 0.0,
                        solution: &sol,
                        restart: Some((&state, None)),
                    })?;
                    let solver = TransientSolver::new(mesh, params, dt, Some(state.clone()))
                        .map_err(|e| InputError::new(format!("flow: {e}")))?
                        .with_factors_of(qs);
                    (solver, 1)
                }
            };
            for k in first..settings.steps {
                let t = k as f64 * dt;
                let sol = solver.step(progress).map_err(|e| solve_error(e, k, t))?;
                check_finite(&sol, k, t)?;
                if k % settings.store_every == 0 {
                    sink(SolvedStep {
                        stored: k / settings.store_every,
                        step: k,
                        time: solver.time(),
                        solution: &sol,
                        restart: Some((solver.state(), solver.previous_state())),
                    })?;
                }
            }
        }
    }
    Ok(())
}

/// Solves stored quasi-steady position `s` (solver step `k`, steps `dt` apart) with `solver`,
/// from `guess`'s image when it gives one, else from the solver's own guess, and hands it to
/// `sink`.
fn solve_position(
    solver: &mut QuasiSteadySolver,
    s: usize,
    k: usize,
    dt: f64,
    progress: &dyn Progress,
    guess: &Guess,
    sink: &mut impl FnMut(SolvedStep) -> Result<()>,
) -> Result<()> {
    let t = k as f64 * dt;
    let sol = match guess(s)? {
        Some(g) => {
            let angles: Vec<f64> = solver.mesh().zones.iter().map(|z| z.omega * t).collect();
            solver.solve_from(&angles, Some(g), progress)
        }
        None => solver.solve_at_time(t, progress),
    }
    .map_err(|e| solve_error(e, k, t))?;
    check_finite(&sol, k, t)?;
    sink(SolvedStep {
        stored: s,
        step: k,
        time: t,
        solution: &sol,
        restart: None,
    })
}

/// Volume-weighted CDFs accumulated over cells and stored steps.
#[derive(Clone, Debug)]
pub struct CdfAccumulator {
    lambda: Vec<f64>,
    lambda_w: Vec<f64>,
    stress: Vec<f64>,
    stress_w: Vec<f64>,
    total: f64,
    sum_lambda: f64,
    sum_stress: f64,
    max_stress: f64,
    means: Vec<f64>,
}

impl Default for CdfAccumulator {
    fn default() -> Self {
        // lambda in steps of 0.005; stress at 20 points per decade from 1e-2 to 1e9 Pa, the same
        // grid in every file so that files for different n compare point by point.
        let lambda: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
        let stress: Vec<f64> = (0..=220)
            .map(|i| 10f64.powf(-2.0 + i as f64 / 20.0))
            .collect();
        Self {
            lambda_w: vec![0.0; lambda.len() + 1],
            stress_w: vec![0.0; stress.len() + 1],
            lambda,
            stress,
            total: 0.0,
            sum_lambda: 0.0,
            sum_stress: 0.0,
            max_stress: 0.0,
            means: Vec::new(),
        }
    }
}

impl CdfAccumulator {
    /// Adds one step's cells, `area` the cell areas (m^2).
    pub fn add(&mut self, lambda: &[f64], stress: &[f64], area: &[f64]) {
        let mut step_l = 0.0;
        let step_a: f64 = area.iter().sum();
        for ((&l, &s), &a) in lambda.iter().zip(stress).zip(area) {
            // Weight into the first grid point at or above the value: the CDF at grid point j
            // is then the sum of the buckets up to j, exactly.
            self.lambda_w[self.lambda.partition_point(|&g| g < l)] += a;
            self.stress_w[self.stress.partition_point(|&g| g < s)] += a;
            step_l += l * a;
            self.sum_stress += s * a;
            self.max_stress = self.max_stress.max(s);
        }
        self.total += step_a;
        self.sum_lambda += step_l;
        self.means.push(step_l / step_a);
    }

    /// The distributions.
    pub fn finish(&self) -> Distributions {
        let cdf = |w: &[f64], n: usize| -> Vec<f64> {
            let mut acc = 0.0;
            w[..n]
                .iter()
                .map(|x| {
                    acc += x;
                    acc / self.total
                })
                .collect()
        };
        Distributions {
            lambda_cdf: cdf(&self.lambda_w, self.lambda.len()),
            stress_cdf: cdf(&self.stress_w, self.stress.len()),
            lambda: self.lambda.clone(),
            stress: self.stress.clone(),
            mean_lambda_per_step: self.means.clone(),
            mean_lambda: self.sum_lambda / self.total,
            mean_stress: self.sum_stress / self.total,
            max_stress: self.max_stress,
        }
    }
}

/// What a flow run did.
#[derive(Clone, Debug)]
pub struct FlowOutcome {
    /// The output was up to date: nothing was computed.
    pub cached: bool,
    /// Stored steps in the file.
    pub stored: usize,
    /// Stored steps found in the parts folder and kept (resume).
    pub resumed: usize,
    /// Cells of the mesh.
    pub cells: usize,
    /// Mean mixing index and largest stress (Pa) over the stored steps.
    pub mean_lambda: f64,
    /// Largest cell stress, Pa.
    pub max_stress: f64,
    /// Wall time of the solves, s.
    pub solve_seconds: f64,
}

/// The parts folder of `out`.
pub fn parts_dir(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".parts");
    out.with_file_name(name)
}

fn part_path(parts: &Path, s: usize) -> PathBuf {
    parts.join(format!("step_{}.h5", step_name(s)))
}

/// Whether the part of stored step `s` is complete.
fn part_complete(parts: &Path, s: usize) -> bool {
    let path = part_path(parts, s);
    store::is_hdf5(&path) && hdf5::File::open(path).is_ok()
}

/// The end of the contiguous run of complete parts from stored step `from`.
fn complete_parts_from(parts: &Path, from: usize) -> usize {
    let mut s = from;
    while part_complete(parts, s) {
        s += 1;
    }
    s
}

/// The error a flow lane stops with when another lane has failed.
#[derive(Debug, thiserror::Error)]
#[error("stopped: another block of positions failed")]
struct LaneStopped;

/// Options of a run.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunOptions {
    /// Keep the parts of an interrupted run with the same fingerprint.
    pub resume: bool,
    /// Stop after this many stored steps have been written (tests simulate a killed run).
    pub stop_after: Option<usize>,
    /// Solve only this shard's slice of the stored positions into the parts folder and stop
    /// (quasi-steady mode; one contiguous block, or with mirror images the same slice of every
    /// quarter turn, see `lane_blocks`): shards on several machines sharing the folder, then a
    /// run with `resume` assembles the file from the complete parts.
    pub shard: Option<crate::stages::dem::campaign::Shard>,
}

/// Runs the flow stage of `case` into `out`, `progress` seeing every Picard iteration and
/// `bar` ticked once per stored step (its length set here).
pub fn run(
    case: &Case,
    out: &Path,
    options: RunOptions,
    progress: &dyn Progress,
    bar: &indicatif::ProgressBar,
) -> Result<FlowOutcome> {
    let settings = FlowSettings::resolve(&case.flow)?;
    let fp = fingerprint(&case.flow);
    if store::stored_fingerprint(out).as_deref() == Some(fp.as_str()) {
        let f = crate::store::flow::FlowFile::open(out)?;
        let d = f.distributions()?;
        return Ok(FlowOutcome {
            cached: true,
            stored: f.n_steps(),
            resumed: 0,
            cells: f.mesh().n_cells(),
            mean_lambda: d.mean_lambda,
            max_stress: d.max_stress,
            solve_seconds: 0.0,
        });
    }
    let parts = parts_dir(out);
    let fp_file = parts.join("fingerprint");
    if options.shard.is_some() && settings.mode != Mode::QuasiSteady {
        return Err(InputError::new(
            "--shard: the positions are independent only in flow.mode = \"quasi-steady\"",
        )
        .into());
    }
    // Shards share the parts folder and may start at the same moment: none ever clears it, each
    // keeps what the others wrote, and the fingerprint goes in through a temporary of its own.
    if options.shard.is_some() {
        std::fs::create_dir_all(&parts)
            .with_context(|| format!("cannot create {}", parts.display()))?;
        match std::fs::read_to_string(&fp_file).ok() {
            Some(found) if found != fp => {
                return Err(InputError::new(format!(
                    "{} holds the parts of another case; remove it to start these shards",
                    parts.display()
                ))
                .into());
            }
            Some(_) => {}
            None => {
                let own = parts.join(format!("fingerprint.{}", std::process::id()));
                std::fs::write(&own, &fp)
                    .with_context(|| format!("cannot write {}", own.display()))?;
                std::fs::rename(&own, &fp_file)
                    .with_context(|| format!("cannot write {}", fp_file.display()))?;
            }
        }
    }
    store::open_parts_dir(&parts, &fp, options.resume || options.shard.is_some())?;
    let layout_path = parts.join("layout.h5");
    let stored_total = settings.stored_steps().len();
    let mesh = settings
        .geometry
        .mesh()
        .map_err(|e| geometry_error(settings.geometry.name(), e))?;
    // With the mixer's symmetries, a position starts from the image of another (`Images`):
    // each lane (of each shard) takes the same slice of every quarter turn, so it has solved
    // every position its guesses come from itself.
    let images = settings.images(&mesh);
    let shard = options.shard.map(|s| (s.index, s.count));
    let have_parts = options.shard.is_some() || store::is_hdf5(&layout_path);
    // Each lane's blocks, in the order it solves them. A transient run continues after the
    // contiguous run of complete parts (it restarts from the last); a quasi-steady one skips
    // every complete part (a lane may have taken the upper half of another's block).
    let blocks = lane_blocks(
        stored_total,
        images.as_ref().map(Images::period),
        shard,
        settings.lanes,
    );
    let mut complete = vec![false; stored_total];
    if have_parts {
        match settings.mode {
            Mode::Transient => complete[..complete_parts_from(&parts, 0).min(stored_total)]
                .iter_mut()
                .for_each(|c| *c = true),
            Mode::QuasiSteady => {
                for s in blocks.iter().flatten().flat_map(|&(s, e)| s..e) {
                    complete[s] = part_complete(&parts, s);
                }
            }
        }
    }
    let run_total: usize = blocks.iter().flatten().map(|&(s, e)| e - s).sum();
    let done: usize = blocks
        .iter()
        .flatten()
        .flat_map(|&(s, e)| s..e)
        .filter(|&s| complete[s])
        .count();
    let sources: Vec<Option<usize>> = (0..stored_total)
        .map(|s| images.as_ref().and_then(|m| m.source(s)))
        .collect();
    // The positions others start from: a single-precision part keeps their `f64` state.
    let mut is_source = vec![false; stored_total];
    sources.iter().flatten().for_each(|&s| is_source[s] = true);
    let schedule = Schedule::new(&blocks, complete, sources);
    let stored_mesh = StoredMesh::from_mesh(&mesh);
    let cells = mesh.n_cells();
    let restart = if done > 0 && settings.mode == Mode::Transient {
        let f = store::open(&part_path(&parts, done - 1))?;
        Some(read_restart(&f)?)
    } else {
        None
    };
    bar.set_length(run_total as u64);
    bar.set_position(done as u64);
    bar.reset_eta();
    let started = Instant::now();
    // The layout's node positions are the solver's, turned back into each zone's frame: their
    // last bits depend on the angle they were turned from. They come from the first position
    // of the first lane's first block with work (its first solve); the other lanes wait for it.
    let layout_exists = store::is_hdf5(&layout_path);
    let first_stored = schedule.first().unwrap_or(0);
    let schedule = Mutex::new(schedule);
    let stored_now = Condvar::new();
    let map: Mutex<Option<Arc<TrackingMap>>> = Mutex::new(None);
    let map_ready = Condvar::new();
    // Parts are written one at a time (the HDF5 library is serialised anyway), so a stop after
    // `n` stored steps leaves exactly `n`, whichever lanes wrote them.
    let written = Mutex::new(done);
    let failed = AtomicBool::new(false);
    let sink = |s: SolvedStep| -> Result<()> {
        let m = {
            let mut slot = map.lock().unwrap_or_else(|e| e.into_inner());
            loop {
                if let Some(m) = slot.as_ref() {
                    break m.clone();
                }
                if failed.load(Ordering::SeqCst) {
                    return Err(LaneStopped.into());
                }
                if layout_exists || s.stored == first_stored {
                    let m = TrackingMap::new(&mesh, s.solution)?;
                    if !layout_exists {
                        // Shards may write it at the same time: each through its own
                        // temporary, renamed over the same (identical) file.
                        let own = parts.join(format!("layout.{}.h5", std::process::id()));
                        store::write_atomically(&own, "flow-layout", "", |f| {
                            write_mesh(f, &stored_mesh, m.zones())
                        })?;
                        std::fs::rename(&own, &layout_path).with_context(|| {
                            format!("cannot move {} to {}", own.display(), layout_path.display())
                        })?;
                    }
                    let m = Arc::new(m);
                    *slot = Some(m.clone());
                    map_ready.notify_all();
                    break m;
                }
                slot = map_ready.wait(slot).unwrap_or_else(|e| e.into_inner());
            }
        };
        let mut count = written.lock().unwrap_or_else(|e| e.into_inner());
        if failed.load(Ordering::SeqCst) {
            return Err(LaneStopped.into());
        }
        if options.stop_after.is_some_and(|n| *count >= n) {
            anyhow::bail!("stopped after {} stored steps (as asked)", *count);
        }
        let rec = StepRecord::from_solution(s.step, s.time, &mesh, &m, s.solution)?;
        // A part holds its step in the file's precision; the state a run restarts from or an
        // image starts from stays `f64` beside it (an image of an `f32`-rounded state costs
        // about two more iterations at 181k cells).
        let single = settings.single_precision;
        store::write_atomically(&part_path(&parts, s.stored), "flow-part", "", |f| {
            write_step(f, "step", &rec, &stored_mesh, single)?;
            match s.restart {
                Some((cur, prev)) => write_restart(f, cur, prev)?,
                None if single && is_source[s.stored] => {
                    write_restart(f, &s.solution.state(), None)?;
                }
                None => {}
            }
            Ok(())
        })?;
        *count += 1;
        bar.set_position(*count as u64);
        drop(count);
        schedule
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .store(s.stored);
        stored_now.notify_all();
        Ok(())
    };
    // The image of the stored position the guess comes from, if there is one.
    let guess = |s: usize| -> Result<Option<State>> {
        let Some((images, source)) = images.as_ref().and_then(|m| Some((m, m.source(s)?))) else {
            return Ok(None);
        };
        let path = part_path(&parts, source);
        let part = store::open(&path)?;
        let state =
            read_part_state(&part).with_context(|| format!("reading {}", path.display()))?;
        Ok(Some(images.image(s, &state)))
    };
    // Stops the other lanes after a failure: those waiting for a layout or a source wake.
    let stop_others = || {
        failed.store(true, Ordering::SeqCst);
        drop(map.lock().unwrap_or_else(|e| e.into_inner()));
        map_ready.notify_all();
        drop(schedule.lock().unwrap_or_else(|e| e.into_inner()));
        stored_now.notify_all();
    };
    // A quasi-steady lane takes its positions from the schedule, one solver warm-started along
    // each run of consecutive positions.
    let solve_lane = |lane: usize| -> Result<()> {
        let mut solver = QuasiSteadySolver::new(mesh.clone(), settings.params.clone())
            .map_err(|e| InputError::new(format!("flow: {e}")))?;
        let steps = settings.stored_steps();
        let mut last: Option<usize> = None;
        loop {
            let s = {
                let mut work = schedule.lock().unwrap_or_else(|e| e.into_inner());
                loop {
                    if failed.load(Ordering::SeqCst) {
                        return Err(LaneStopped.into());
                    }
                    match work.next(lane) {
                        Next::Solve(s) => break s,
                        Next::Done => return Ok(()),
                        Next::Wait => {
                            work = stored_now.wait(work).unwrap_or_else(|e| e.into_inner());
                        }
                    }
                }
            };
            if last.is_some_and(|l| l + 1 != s) {
                solver.reset();
            }
            last = Some(s);
            solve_position(
                &mut solver,
                s,
                steps[s],
                settings.dt,
                progress,
                &guess,
                &mut |step| sink(step),
            )?;
        }
    };
    let run_lanes = || -> Result<()> {
        if settings.mode == Mode::Transient {
            let from = ResumeFrom {
                stored_done: done,
                restart: restart.clone(),
                stored_end: None,
            };
            return solve(&settings, mesh.clone(), from, progress, &sink);
        }
        let lanes = blocks.len();
        if lanes == 1 {
            return solve_lane(0);
        }
        // Each lane gets its share of the threads (the solve's bits do not depend on them).
        let threads = (rayon::current_num_threads() / lanes).max(1);
        let results: Vec<Result<()>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..lanes)
                .map(|lane| {
                    scope.spawn(move || {
                        // A panic stops the other lanes too: one waiting for a source this
                        // lane held would otherwise wait for ever, and the scope with it.
                        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                            rayon::ThreadPoolBuilder::new()
                                .num_threads(threads)
                                .build()
                                .context("cannot start a flow lane's threads")
                                .and_then(|pool| pool.install(|| solve_lane(lane)))
                        }));
                        if !matches!(r, Ok(Ok(()))) {
                            stop_others();
                        }
                        r.unwrap_or_else(|panic| std::panic::resume_unwind(panic))
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
        // The first lane's own failure, not the stops it caused in the others.
        results
            .into_iter()
            .filter_map(Result::err)
            .min_by_key(|e| e.is::<LaneStopped>())
            .map_or(Ok(()), Err)
    };
    let result = run_lanes();
    let solve_seconds = started.elapsed().as_secs_f64();
    let written = *written.lock().unwrap_or_else(|e| e.into_inner());
    result.with_context(|| {
        format!(
            "{written} of {run_total} stored steps of this run are kept in {} (rerun with \
             --resume to continue)",
            parts.display()
        )
    })?;
    if options.shard.is_some() {
        return Ok(FlowOutcome {
            cached: false,
            stored: run_total,
            resumed: done,
            cells,
            mean_lambda: f64::NAN,
            max_stress: f64::NAN,
            solve_seconds,
        });
    }
    let d = assemble(case, &settings, &fp, out, &parts, stored_total)?;
    std::fs::remove_dir_all(&parts).ok();
    Ok(FlowOutcome {
        cached: false,
        stored: stored_total,
        resumed: done,
        cells,
        mean_lambda: d.mean_lambda,
        max_stress: d.max_stress,
        solve_seconds,
    })
}

/// Assembles the finished file from the parts; writes the XDMF sidecar and the CSV.
fn assemble(
    case: &Case,
    settings: &FlowSettings,
    fp: &str,
    out: &Path,
    parts: &Path,
    stored_total: usize,
) -> Result<Distributions> {
    let layout = store::open(&parts.join("layout.h5"))?;
    let (mesh, zones): (StoredMesh, Vec<TrackingZone>) = read_mesh(&layout)?;
    let mut acc = CdfAccumulator::default();
    let mut summary = StepSummary::default();
    let mut dist = None;
    store::write_stage_file(out, "flow", &case.to_toml(), fp, |f| {
        write_str_attr(f, "geometry", settings.geometry.name())?;
        write_str_attr(f, "mode", settings.mode.name())?;
        write_attr(f, "power_law_index", settings.params.power_law_index)?;
        write_attr(f, "consistency", settings.params.consistency)?;
        write_attr(f, "dt", settings.dt)?;
        write_attr(f, "store_every", settings.store_every as u64)?;
        write_attr(f, "single_precision", settings.single_precision as u8)?;
        write_mesh(f, &mesh, &zones)?;
        let steps = f.create_group("steps")?;
        for s in 0..stored_total {
            let path = part_path(parts, s);
            let part = store::open(&path)?;
            let rec = read_step(&part.group("step")?, zones.len())
                .with_context(|| format!("reading {}", path.display()))?;
            write_step(
                &steps,
                &step_name(s),
                &rec,
                &mesh,
                settings.single_precision,
            )?;
            summary.push(&rec, &mesh.cell_area);
            let field = |n: &str| rec.field(n).expect("a stored field");
            acc.add(field("lambda"), field("stress"), &mesh.cell_area);
        }
        write_step_summaries(&steps, &summary)?;
        let d = acc.finish();
        write_distributions(f, &d)?;
        dist = Some(d);
        Ok(())
    })?;
    let d = dist.expect("written above");
    let h5_name = out
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    store::write_text_atomically(
        &out.with_extension("xdmf"),
        &xdmf(&h5_name, &mesh, &summary.time, settings.single_precision),
    )?;
    write_csv(&out.with_extension("csv"), &d)?;
    Ok(d)
}

/// Writes the distributions as CSV: `quantity, value, cdf` (quantity `lambda` or `stress_pa`),
/// then `mean_lambda` and `max_stress_pa` rows with an empty cdf.
pub fn write_csv(path: &Path, d: &Distributions) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["quantity", "value", "cdf"])?;
    for (v, c) in d.lambda.iter().zip(&d.lambda_cdf) {
        w.write_record(["lambda", &format!("{v:e}"), &format!("{c:e}")])?;
    }
    for (v, c) in d.stress.iter().zip(&d.stress_cdf) {
        w.write_record(["stress_pa", &format!("{v:e}"), &format!("{c:e}")])?;
    }
    w.write_record(["mean_lambda", &format!("{:e}", d.mean_lambda), ""])?;
    w.write_record(["max_stress_pa", &format!("{:e}", d.max_stress), ""])?;
    let text = String::from_utf8(w.into_inner()?)?;
    store::write_text_atomically(path, &text)
}

/// Reports Picard iterations on an indicatif bar's message.
pub struct BarProgress<'a>(pub &'a indicatif::ProgressBar);

impl Progress for BarProgress<'_> {
    fn iteration(&self, step: usize, iteration: usize, change: f64) {
        if iteration % 5 == 0 {
            self.0.set_message(format!(
                "solve {step}: Picard {iteration}, change {change:.1e}"
            ));
        }
    }
}
