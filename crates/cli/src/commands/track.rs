//! `dispmix track [CASE.toml] [--flow flow.h5] --out track.h5`.

use std::path::Path;

use anyhow::Result;

use crate::case::Case;
use crate::stages::track::stage::{figure_path, run_stage_with, TrackRunOptions};

/// The progress bar of a tracking run (hidden when `quiet`).
fn bar(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "track [{elapsed_precise}] {bar:30} {pos}/{len} records, ETA {eta}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// `dispmix track`: runs the stage (resuming from its checkpoints), writes `out` and prints a
/// summary.
pub fn track_command(
    case: &Case,
    flow: Option<&Path>,
    out: &Path,
    quiet: bool,
    options: TrackRunOptions,
) -> Result<()> {
    let bar = bar(quiet);
    let outcome = run_stage_with(case, flow, out, &bar, options);
    bar.finish_and_clear();
    let outcome = outcome?;
    if quiet {
        return Ok(());
    }
    let Some(h) = &outcome.histories else {
        println!(
            "track: cached ({} is up to date with the case and flow)",
            out.display()
        );
        return Ok(());
    };
    println!(
        "track ({}): {} tracers x {} records (dt = {:e} s), {} flow steps, {} put-backs into the \
         fluid, {:.2} s ({:.2} ms per record)",
        outcome.source,
        h.tracers,
        h.samples(),
        h.dt,
        h.flow_steps,
        h.put_backs(),
        outcome.seconds,
        1e3 * outcome.seconds / h.samples() as f64
    );
    if outcome.resumed > 0 {
        println!(
            "track: resumed after {} records from the checkpoints of an interrupted run",
            outcome.resumed
        );
    }
    println!(
        "wrote {}, {} and {}",
        out.display(),
        figure_path(out, "trajectories").display(),
        figure_path(out, "stress").display()
    );
    Ok(())
}
