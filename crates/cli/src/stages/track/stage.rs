//! The tracking stage as the pipeline runs it: a case and (optionally) a flow file in, a track file
//! out, skipped when its inputs have not changed.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use flow::solver::QuasiSteadySolver;
use track::tracer::Annulus;

use super::{run_in_process, run_stored, MixerDomain, TrackDomain, TrackHistories, TrackSettings};
use crate::cache::Fingerprint;
use crate::case::Case;
use crate::error::InputError;
use crate::stages::flow::{FlowSettings, Geometry, Mode};
use crate::store::flow::FlowFile;
use crate::store::{self, TrackTable};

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
    /// "stored" or "in-process".
    pub source: &'static str,
}

/// Runs the tracking stage of `case` through the flow file `flow` (or, without one, beside the
/// quasi-steady solver of the case's `[flow]` section) and writes `out` atomically with the
/// stage fingerprint; `bar` shows the records done.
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
            source,
        });
    }
    let started = Instant::now();
    let progress = |n: usize| bar.set_position(n as u64);
    let start = |len: usize| bar.set_length(len as u64);
    let (histories, domain) = match flow {
        Some(path) => {
            let file = FlowFile::open(path)?;
            let flow_settings = flow_settings_of(&file)?;
            let domain = domain_of(&flow_settings.geometry)?;
            let h = run_stored(
                &settings,
                &file,
                &domain,
                period_of(&flow_settings),
                progress,
                start,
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
    draw_figures(&histories, &domain, out)?;
    Ok(TrackOutcome {
        cached: false,
        histories: Some(histories),
        seconds,
        source,
    })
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
