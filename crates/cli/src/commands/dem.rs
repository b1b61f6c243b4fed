//! `dispmix dem single | campaign | merge`: the DEM breakup runs, a campaign of them (sharded
//! for a cluster, resumable), and merging the shards' part files.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Result;
use clap::Subcommand;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::case::Case;
use crate::error::InputError;
use crate::figures;
use crate::stages::dem::campaign::{
    merge_parts, run_fingerprint, run_many, write_campaign_file, write_run_files, CampaignProgress,
    Shard,
};
use crate::stages::dem::{simulate_run, DemAnalysis, DemSettings, RunRecord, RunSpec};

/// The `dem` subcommands.
#[derive(Debug, Subcommand)]
pub enum DemAction {
    /// One breakup run: generate the agglomerate, turn it, shear it (HDF5 + extended XYZ).
    Single {
        /// Case file (TOML) whose [dem] section sets the model and the ramp.
        case: PathBuf,
        /// Primary particles N (>= 3).
        #[arg(long, default_value_t = 48)]
        n: usize,
        /// Structure number (selects the random structure, as in a campaign).
        #[arg(long, default_value_t = 0)]
        structure: usize,
        /// Orientation 0, 1 or 2.
        #[arg(long, default_value_t = 0)]
        orientation: usize,
        /// Hamaker constant, J.
        #[arg(long, default_value_t = 9.66e-20)]
        hamaker: f64,
        /// Output HDF5 file; the snapshots also go to NAME.xyz.
        #[arg(long, short, default_value = "run.h5")]
        out: PathBuf,
    },
    /// The whole campaign (or one shard of it), runs in parallel, each written as it finishes.
    Campaign {
        /// Case file (TOML).
        case: PathBuf,
        /// Output HDF5 file: the table of runs and the analysis (a shard's part file has no
        /// analysis); figures beside it as NAME_fig7/8/9.png.
        #[arg(long, short, default_value = "dem.h5")]
        out: PathBuf,
        /// Run only shard K of N (0-based: every N-th run from run K), e.g. 0/4.
        #[arg(long)]
        shard: Option<Shard>,
        /// Folder of the per-run files (default: NAME.runs beside the output). Finished runs
        /// with an unchanged fingerprint are read back, not recomputed.
        #[arg(long)]
        runs_dir: Option<PathBuf>,
    },
    /// Merge part files of one campaign into the campaign file, with the analysis and figures.
    Merge {
        /// Part files written by `dispmix dem campaign --shard`.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// Output HDF5 file.
        #[arg(long, short, default_value = "dem.h5")]
        out: PathBuf,
    },
}

/// Runs a `dem` subcommand.
pub fn run(action: DemAction, quiet: bool) -> Result<()> {
    match action {
        DemAction::Single {
            case,
            n,
            structure,
            orientation,
            hamaker,
            out,
        } => single(
            &Case::load(&case)?,
            n,
            structure,
            orientation,
            hamaker,
            &out,
            quiet,
        ),
        DemAction::Campaign {
            case,
            out,
            shard,
            runs_dir,
        } => {
            let runs_dir = runs_dir.unwrap_or_else(|| out.with_extension("runs"));
            campaign(&Case::load(&case)?, &out, shard, &runs_dir, quiet)
        }
        DemAction::Merge { parts, out } => {
            let started = Instant::now();
            let (case, settings, records) = merge_parts(&parts)?;
            let analysis = finish(&out, &case, &settings, &records, None)?;
            if !quiet {
                println!(
                    "merged {} parts ({} runs) in {:.1} s",
                    parts.len(),
                    records.len(),
                    started.elapsed().as_secs_f64()
                );
                print_analysis(analysis.as_ref());
                print_written(&out, true);
            }
            Ok(())
        }
    }
}

fn single(
    case: &Case,
    n: usize,
    structure: usize,
    orientation: usize,
    hamaker: f64,
    out: &Path,
    quiet: bool,
) -> Result<()> {
    let settings = DemSettings::resolve(&case.dem)?;
    if n < 3 {
        return Err(InputError::new(format!("--n: must be at least 3, got {n}")).into());
    }
    if orientation > 2 {
        return Err(InputError::new(format!(
            "--orientation: must be 0, 1 or 2, got {orientation}"
        ))
        .into());
    }
    if !(hamaker > 0.0 && hamaker < 1e-16) {
        return Err(
            InputError::new(format!("--hamaker: must be in (0, 1e-16) J, got {hamaker}")).into(),
        );
    }
    let spec = settings.spec_for(n, structure, orientation, hamaker);
    let bar = progress_bar(settings.max_steps(), quiet);
    let started = Instant::now();
    let mut last = 0u64;
    let mut observer = |p: &sd::dem::DemProgress| {
        bar.inc((p.step as u64).saturating_sub(last));
        last = p.step as u64;
        bar.set_message(format!("{:.3e} Pa, {} fragments", p.stress, p.fragments));
        ControlFlow::Continue(())
    };
    let rec = simulate_run(&settings, &spec, &mut observer)?;
    bar.finish_and_clear();
    write_run_files(
        out,
        case,
        &settings,
        &rec,
        &run_fingerprint(&case.dem, &spec),
    )?;
    if !quiet {
        print_run(&rec, started.elapsed().as_secs_f64());
        println!(
            "wrote {} and {}",
            out.display(),
            out.with_extension("xyz").display()
        );
    }
    Ok(())
}

fn campaign(
    case: &Case,
    out: &Path,
    shard: Option<Shard>,
    runs_dir: &Path,
    quiet: bool,
) -> Result<()> {
    let settings = DemSettings::resolve(&case.dem)?;
    let all = settings.runs();
    let specs = shard.map_or_else(|| all.clone(), |s| s.select(&all));
    let started = Instant::now();
    let progress = BarProgress {
        bar: progress_bar(settings.max_steps() * specs.len() as u64, quiet),
        done: AtomicUsize::new(0),
        total: specs.len(),
    };
    progress.bar.set_message(format!("0/{} runs", specs.len()));
    let done = run_many(case, &settings, &specs, runs_dir, &simulate_run, &progress)?;
    progress.bar.finish_and_clear();
    let analysis = finish(out, case, &settings, &done.records, shard)?;
    if !quiet {
        println!(
            "dem campaign{}: {} runs ({} computed, {} reused from {}) in {:.1} s",
            shard.map_or(String::new(), |s| format!(" shard {s}")),
            done.records.len(),
            done.computed,
            done.reused,
            runs_dir.display(),
            started.elapsed().as_secs_f64()
        );
        print_analysis(analysis.as_ref());
        print_written(out, shard.is_none());
    }
    Ok(())
}

/// Writes the campaign file and, for a whole campaign, its figures.
fn finish(
    out: &Path,
    case: &Case,
    settings: &DemSettings,
    records: &[RunRecord],
    shard: Option<Shard>,
) -> Result<Option<DemAnalysis>> {
    let analysis = write_campaign_file(out, case, settings, records, shard)?;
    if let Some(a) = &analysis {
        figures::dem_figures(records, a, &figures::dem_figure_paths(out))?;
    }
    Ok(analysis)
}

/// The campaign's progress as an indicatif bar over time steps (each run's budget is
/// `max_time / dt`; what a run did not need is added when it ends, so the ETA is an upper bound
/// that tightens).
struct BarProgress {
    bar: ProgressBar,
    done: AtomicUsize,
    total: usize,
}

impl CampaignProgress for BarProgress {
    fn steps(&self, steps: u64) {
        self.bar.inc(steps);
    }

    fn run_done(&self, _: &RunSpec, _: bool, unused_steps: u64) {
        self.bar.inc(unused_steps);
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.bar.set_message(format!("{done}/{} runs", self.total));
    }
}

fn progress_bar(len: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {percent:>3}% steps, ETA {eta} ({msg})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar
}

fn print_run(rec: &RunRecord, seconds: f64) {
    let r = &rec.result;
    println!(
        "N = {}, structure {}, orientation {}, A_H = {:e} J, Rg/a = {:.4}",
        rec.spec.n, rec.spec.structure, rec.spec.orientation, rec.spec.hamaker, rec.rg_over_a
    );
    match r.critical_stress {
        Some(s) => println!(
            "first breakup at {:.4e} Pa (t = {:.4e} s): fragments {:?}; final {:?}{}",
            s,
            r.breakup_time.unwrap_or(f64::NAN),
            r.fragments_first,
            r.fragments_final,
            if r.equilibrium { " (equilibrium)" } else { "" }
        ),
        None => println!("no breakup before max_time"),
    }
    println!(
        "{} steps in {seconds:.2} s ({:.3} ms/step), {} contacts formed, {} bonds broken",
        r.steps,
        1e3 * seconds / r.steps.max(1) as f64,
        r.restructuring_events,
        r.bonds_broken
    );
}

fn print_analysis(analysis: Option<&DemAnalysis>) {
    let Some(a) = analysis else { return };
    println!(
        "{:>12}  {:>6}  {:>6}  {:>22}  {:>12}",
        "A_H (J)", "runs", "broke", "q [CI]", "C (Pa)"
    );
    for h in &a.per_hamaker {
        let (q, c) = match &h.fit {
            Some(f) => (
                match f.exponent_interval {
                    Some(i) => format!("{:.3} [{:.3}, {:.3}]", f.exponent, i.low, i.high),
                    None => format!("{:.3}", f.exponent),
                },
                format!("{:.4e}", f.prefactor),
            ),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:>12.4e}  {:>6}  {:>6}  {:>22}  {:>12}",
            h.hamaker, h.runs, h.broken, q, c
        );
    }
    if let Some(c) = &a.collapse {
        println!(
            "collapse: Fr = {:.4e} (Rg/a)^{:.3}; rms log-residual {:.3} pooled, {:.3} per A_H; \
             p(one curve) = {}",
            c.pooled.prefactor,
            c.pooled.exponent,
            c.rms_pooled,
            c.rms_separate,
            c.p_value.map_or("-".into(), |p| format!("{p:.3}"))
        );
    }
}

fn print_written(out: &Path, with_figures: bool) {
    if with_figures {
        let [a, b, c] = figures::dem_figure_paths(out);
        println!(
            "wrote {}, {}, {} and {}",
            out.display(),
            a.display(),
            b.display(),
            c.display()
        );
    } else {
        println!("wrote {}", out.display());
    }
}
