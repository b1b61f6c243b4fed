//! `dispmix flow CASE.toml --out flow.h5 [--resume]` and `dispmix flow-cdf a.h5 b.h5 ... --out
//! fig4.png`.

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::case::Case;
use crate::figures;
use crate::stages::dem::campaign::Shard;
use crate::stages::flow::{run, BarProgress, RunOptions};
use crate::store::flow::FlowFile;

/// The progress bar of a flow run (hidden when `quiet`).
fn bar(quiet: bool) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "flow [{elapsed_precise}] {bar:30} {pos}/{len} steps, ETA {eta} {msg}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// `dispmix flow`: solves, writes `out` (+ `.xdmf`, `.csv`) and the figures `NAME-maps.png`
/// (velocity, pressure, stress and lambda of the last stored step) and `NAME-cdf.png`.
pub fn flow_command(
    case: &Case,
    out: &Path,
    resume: bool,
    shard: Option<Shard>,
    quiet: bool,
) -> Result<()> {
    let bar = bar(quiet);
    let outcome = run(
        case,
        out,
        RunOptions {
            resume,
            stop_after: None,
            shard,
        },
        &BarProgress(&bar),
        &bar,
    );
    bar.finish_and_clear();
    let outcome = outcome?;
    if let Some(sh) = shard {
        if !quiet {
            println!(
                "flow shard {sh}: {} positions ({} kept from before) in {:.1} s, in {}; once every \
                 shard is done, `dispmix flow CASE --out {} --resume` assembles the file",
                outcome.stored,
                outcome.resumed,
                outcome.solve_seconds,
                crate::stages::flow::parts_dir(out).display(),
                out.display()
            );
        }
        return Ok(());
    }
    let maps = figure_path(out, "maps");
    let cdf = figure_path(out, "cdf");
    let file = FlowFile::open(out)?;
    if outcome.cached && maps.exists() && cdf.exists() {
        if !quiet {
            println!(
                "flow: cached ({} is up to date with the case)",
                out.display()
            );
        }
        return Ok(());
    }
    figures::flow_maps(&file, file.n_steps() - 1, &maps)?;
    figures::flow_cdf(&[&file], &cdf)?;
    if !quiet {
        if outcome.resumed > 0 {
            println!("flow: resumed after {} stored steps", outcome.resumed);
        }
        println!(
            "flow: {} cells, {} stored steps in {:.1} s ({:.3} s per step); mean lambda {:.4}, max stress {:.4e} Pa",
            outcome.cells,
            outcome.stored,
            outcome.solve_seconds,
            outcome.solve_seconds / (outcome.stored - outcome.resumed).max(1) as f64,
            outcome.mean_lambda,
            outcome.max_stress
        );
        println!(
            "wrote {}, {}, {}, {} and {}",
            out.display(),
            out.with_extension("xdmf").display(),
            out.with_extension("csv").display(),
            maps.display(),
            cdf.display()
        );
    }
    Ok(())
}

/// `NAME-what.png` beside `out`.
pub fn figure_path(out: &Path, what: &str) -> PathBuf {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    out.with_file_name(format!("{stem}-{what}.png"))
}

/// `dispmix flow-cdf`: the stress CDFs of several flow files in one figure (the paper's Fig. 4).
pub fn flow_cdf_command(files: &[PathBuf], out: &Path, quiet: bool) -> Result<()> {
    let opened: Vec<FlowFile> = files
        .iter()
        .map(|p| FlowFile::open(p))
        .collect::<Result<_>>()?;
    let refs: Vec<&FlowFile> = opened.iter().collect();
    figures::flow_cdf(&refs, out)?;
    if !quiet {
        println!("wrote {}", out.display());
    }
    Ok(())
}
