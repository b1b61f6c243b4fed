//! The tracking stage as the pipeline runs it: a case and (optionally) a flow file in, a track file
//! out, skipped when its inputs have not changed.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use flow::solver::QuasiSteadySolver;
use track::tracer::Annulus;

use super::{
    run_in_process, run_stored_resumable, MixerDomain, TrackDomain, TrackHistories, TrackPoint,
    TrackResume, TrackSettings,
};
use crate::cache::Fingerprint;
use crate::case::Case;
use crate::error::InputError;
use crate::stages::flow::{FlowSettings, Geometry, Mode};
use crate::store::flow::FlowFile;
use crate::store::{self, TrackPart, TrackTable};

/// The fluid region of a flow geometry.
///
/// # Errors
///
/// The channel: its flow does not turn, so there is nothing to track for "periods".
pub fn domain_of(geometry: &Geometry) -> Result<TrackDomain> {
    match geometry {
        Geometry::Mixer(g) => Ok(TrackDomain::Mixer(MixerDomain::new(g)?)),
        Geometry::Couette(g) => Ok(TrackDomain::Annulus(Annulus::new(
            [0.0, 0.0],
            g.r_inner,
            g.r_outer,
        )?)),
        Geometry::Channel(_) => Err(InputError::new(
            "flow.geometry: tracking needs a geometry with turning walls (mixer or couette), got \
             channel",
        )
        .into()),
    }
}

/// The flow's period when the stored steps may be repeated: the mixer's half turn in the
/// quasi-steady mode (a transient flow is not periodic from its start).
pub fn period_of(settings: &FlowSettings) -> Option<f64> {
    match (&settings.geometry, settings.mode) {
        (Geometry::Mixer(g), Mode::QuasiSteady) => g.half_turn_period(),
        _ => None,
    }
}

/// The flow settings a flow file was made with (its stored case).
///
/// # Errors
///
/// A file without a readable case.
pub fn flow_settings_of(file: &FlowFile) -> Result<FlowSettings> {
    let text = file.attr("case")?;
    let origin = format!("{} (stored case)", file.path().display());
    let case = Case::from_toml(&text, &origin)?;
    FlowSettings::resolve(&case.flow).with_context(|| origin.clone())
}

/// The fingerprint of everything the stage reads: the `[track]` section and either the flow
/// file's own input fingerprint (its path when it has none) or, in-process, the `[flow]` section.
///
/// # Errors
///
/// A missing flow file.
pub fn fingerprint(case: &Case, flow: Option<&Path>) -> Result<String> {
    let mut f = Fingerprint::default();
    f.add_toml("track", &case.track);
    match flow {
        Some(path) => {
            if !path.exists() {
                return Err(InputError::new(format!("{}: no such file", path.display())).into());
            }
            let stored = store::stored_fingerprint(path).unwrap_or_default();
            f.add("flow file", path.display().to_string().as_bytes());
            f.add("flow fingerprint", stored.as_bytes());
        }
        None => {
            f.add_toml("flow", &case.flow);
        }
    }
    Ok(f.hex())
}

/// What a stage run did.
#[derive(Debug)]
pub struct TrackOutcome {
    /// The output was up to date: nothing was computed.
    pub cached: bool,
    /// The histories (`None` when cached).
    pub histories: Option<TrackHistories>,
    /// Wall time of the tracking, s.
    pub seconds: f64,
    /// Records taken from the checkpoints of an interrupted run (0: a fresh run).
    pub resumed: usize,
    /// "stored" or "in-process".
    pub source: &'static str,
}

/// How often a tracking run through a flow file checkpoints by default, s.
pub const CHECKPOINT_SECONDS: f64 = 30.0;

/// Options of a tracking run that do not change its results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackRunOptions {
    /// A run through a flow file writes a checkpoint into `NAME.h5.parts/` when at least this
    /// long has passed since the last one, s (0: after every record; default
    /// [`CHECKPOINT_SECONDS`]).
    pub checkpoint_seconds: f64,
}

impl Default for TrackRunOptions {
    fn default() -> Self {
        Self {
            checkpoint_seconds: CHECKPOINT_SECONDS,
        }
    }
}

/// Runs the tracking stage of `case` through the flow file `flow` (or, without one, beside the
/// quasi-steady solver of the case's `[flow]` section) and writes `out` atomically with the
/// stage fingerprint; `bar` shows the records done. Default options ([`run_stage_with`]).
///
/// # Errors
///
/// Bad input (exit code 2): a bad `[track]` or `[flow]` section, an unreadable flow file; and
/// the run's errors.
pub fn run_stage(
    case: &Case,
    flow: Option<&Path>,
    out: &Path,
    bar: &indicatif::ProgressBar,
) -> Result<TrackOutcome> {
    run_stage_with(case, flow, out, bar, TrackRunOptions::default())
}

/// [`run_stage`] with `options`.
///
/// Through a flow file the run is resumable: it checkpoints into `NAME.h5.parts/` (a
/// `fingerprint` file and `part_NNNNNN.h5` files, each a block of records and the tracers after
/// it, written atomically), and a later run with the same fingerprint continues after the last
/// part; the finished file is the same bit for bit, and the folder is removed once it is written.
/// A run beside the solver is not checkpointed (its warm starts are not reproducible across a
/// restart).
///
/// # Errors
///
/// As [`run_stage`]; a `checkpoint_seconds` that is negative or not finite; unreadable parts.
pub fn run_stage_with(
    case: &Case,
    flow: Option<&Path>,
    out: &Path,
    bar: &indicatif::ProgressBar,
    options: TrackRunOptions,
) -> Result<TrackOutcome> {
    if !(options.checkpoint_seconds.is_finite() && options.checkpoint_seconds >= 0.0) {
        return Err(InputError::new(format!(
            "--checkpoint-seconds: must be >= 0 s, got {}",
            options.checkpoint_seconds
        ))
        .into());
    }
    let settings = TrackSettings::resolve(&case.track)?;
    let fingerprint = fingerprint(case, flow)?;
    let source = if flow.is_some() {
        "stored"
    } else {
        "in-process"
    };
    if store::stored_fingerprint(out).as_deref() == Some(fingerprint.as_str()) {
        return Ok(TrackOutcome {
            cached: true,
            histories: None,
            seconds: 0.0,
            resumed: 0,
            source,
        });
    }
    let started = Instant::now();
    let progress = |n: usize| bar.set_position(n as u64);
    let start = |len: usize| bar.set_length(len as u64);
    let mut resumed = 0;
    let (histories, domain) = match flow {
        Some(path) => {
            let file = FlowFile::open(path)?;
            let flow_settings = flow_settings_of(&file)?;
            let domain = domain_of(&flow_settings.geometry)?;
            let parts = Checkpoints::open(out, &fingerprint, &case.to_toml())?;
            let resume = parts.resume(&settings, &domain)?;
            resumed = resume.as_ref().map_or(0, |r| r.records);
            let h = run_stored_resumable(
                &settings,
                &file,
                &domain,
                period_of(&flow_settings),
                progress,
                start,
                resume,
                parts.writer(options.checkpoint_seconds),
            )?;
            (h, domain)
        }
        None => {
            let flow_settings = FlowSettings::resolve(&case.flow)?;
            if flow_settings.mode != Mode::QuasiSteady {
                return Err(InputError::new(
                    "flow.mode: tracking beside the solver needs \"quasi-steady\"; run `dispmix \
                     flow` and pass --flow for a transient flow",
                )
                .into());
            }
            let domain = domain_of(&flow_settings.geometry)?;
            let mesh = flow_settings.geometry.mesh()?;
            let mut solver = QuasiSteadySolver::new(mesh, flow_settings.params.clone())?;
            let h = run_in_process(
                &settings,
                &mut solver,
                flow_settings.dt,
                &domain,
                progress,
                start,
            )?;
            (h, domain)
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    let flow_name = flow.map(|p| p.display().to_string()).unwrap_or_default();
    store::write_stage_file(out, "track", &case.to_toml(), &fingerprint, |f| {
        store::write_track_run(
            f,
            &TrackTable {
                time: &histories.time,
                position: &histories.position,
                stress: &histories.stress,
                mixing_index: &histories.mixing,
                put_backs: &histories.projections,
                scheme: &case.track.scheme,
                substeps: case.track.substeps,
                seed: case.track.seed,
                source,
                flow: &flow_name,
            },
        )
    })?;
    let parts = checkpoint_dir(out);
    if parts.exists() {
        std::fs::remove_dir_all(&parts)
            .with_context(|| format!("cannot remove {}", parts.display()))?;
    }
    draw_figures(&histories, &domain, out)?;
    Ok(TrackOutcome {
        cached: false,
        histories: Some(histories),
        seconds,
        resumed,
        source,
    })
}

/// The checkpoint folder of `out`: `NAME.h5.parts`.
pub fn checkpoint_dir(out: &Path) -> std::path::PathBuf {
    crate::stages::flow::parts_dir(out)
}

/// The checkpoints of one tracking run: its parts folder, cleared unless it holds this run's
/// fingerprint.
struct Checkpoints {
    dir: std::path::PathBuf,
    case_toml: String,
    parts: Vec<TrackPart>,
}

impl Checkpoints {
    /// Opens (keeps, or clears and starts) the parts folder of `out` for `fingerprint`, and reads
    /// the contiguous run of parts from record 0.
    fn open(out: &Path, fingerprint: &str, case_toml: &str) -> Result<Self> {
        let dir = checkpoint_dir(out);
        store::open_parts_dir(&dir, fingerprint, true)?;
        let mut parts = Vec::new();
        let mut from = 0;
        while let Some(part) = store::read_track_part(&dir, from)? {
            from = part.to;
            parts.push(part);
        }
        Ok(Self {
            dir,
            case_toml: case_toml.to_string(),
            parts,
        })
    }

    /// Where the run continues: the records of every part and the last part's tracers (checked
    /// to be in the fluid at their time).
    fn resume(
        &self,
        settings: &TrackSettings,
        domain: &TrackDomain,
    ) -> Result<Option<TrackResume>> {
        let Some(last) = self.parts.last() else {
            return Ok(None);
        };
        let (n, m) = (settings.tracers, last.to);
        if last.projections.len() != n {
            anyhow::bail!(
                "{}: the checkpoint holds {} tracers, the case {n}",
                self.dir.display(),
                last.projections.len()
            );
        }
        let (mut position, mut stress, mut mixing) =
            (vec![0.0; n * m * 2], vec![0.0; n * m], vec![0.0; n * m]);
        for p in &self.parts {
            let w = p.to - p.from;
            for i in 0..n {
                let (a, b) = (i * m + p.from, i * w);
                stress[a..a + w].copy_from_slice(&p.stress[b..b + w]);
                mixing[a..a + w].copy_from_slice(&p.mixing[b..b + w]);
                position[2 * a..2 * (a + w)].copy_from_slice(&p.position[2 * b..2 * (b + w)]);
            }
        }
        let tracers = track::tracer::Tracers::new(last.tracers.clone(), domain, last.time)?
            .with_projections(last.projections.clone())?;
        Ok(Some(TrackResume {
            records: m,
            position,
            stress,
            mixing,
            tracers,
            pushed: last.pushed,
            t0: last.t0,
        }))
    }

    /// The checkpoint callback: writes the records since the last part, and the state, when
    /// `seconds` have passed since the last write.
    fn writer(self, seconds: f64) -> impl FnMut(&TrackPoint) -> Result<()> {
        let mut written = self.parts.last().map_or(0, |p| p.to);
        let mut last = Instant::now();
        move |point: &TrackPoint| {
            if last.elapsed().as_secs_f64() < seconds || point.records <= written {
                return Ok(());
            }
            let h = point.histories;
            let (s, n, from, to) = (h.samples(), h.tracers, written, point.records);
            let w = to - from;
            let (mut position, mut stress, mut mixing) = (
                Vec::with_capacity(n * w * 2),
                Vec::with_capacity(n * w),
                Vec::with_capacity(n * w),
            );
            for i in 0..n {
                let a = i * s + from;
                stress.extend_from_slice(&h.stress[a..a + w]);
                mixing.extend_from_slice(&h.mixing[a..a + w]);
                position.extend_from_slice(&h.position[2 * a..2 * (a + w)]);
            }
            store::write_track_part(
                &self.dir,
                &self.case_toml,
                &TrackPart {
                    from,
                    to,
                    position,
                    stress,
                    mixing,
                    tracers: point.tracers.positions().to_vec(),
                    projections: point.tracers.projections().to_vec(),
                    pushed: point.pushed,
                    t0: h.time[0],
                    time: h.time[to],
                },
            )?;
            written = to;
            last = Instant::now();
            Ok(())
        }
    }
}

/// `NAME-what.png` beside `out`.
pub fn figure_path(out: &Path, what: &str) -> std::path::PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    out.with_file_name(format!("{stem}-{what}.png"))
}

/// The stress the stress-history figure marks: the 90th percentile of every recorded stress.
pub fn figure_threshold(h: &TrackHistories) -> f64 {
    let mut all: Vec<f64> = h.stress.iter().copied().filter(|s| s.is_finite()).collect();
    all.sort_by(f64::total_cmp);
    all.get(all.len() * 9 / 10).copied().unwrap_or(0.0)
}

/// `NAME-trajectories.png` (eight tracers over the walls at the first record) and
/// `NAME-stress.png` (tracer 0's stress with the 90th percentile of all stresses as the line).
pub fn draw_figures(h: &TrackHistories, domain: &TrackDomain, out: &Path) -> Result<()> {
    crate::figures::trajectories_figure(
        &domain.outline(h.time[0]),
        &h.position,
        h.samples(),
        8,
        &figure_path(out, "trajectories"),
    )?;
    crate::figures::stress_series_figure(
        &h.time,
        h.stress_of(0),
        figure_threshold(h),
        0,
        &figure_path(out, "stress"),
    )
}
