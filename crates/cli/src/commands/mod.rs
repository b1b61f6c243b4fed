//! The `dispmix` command line.

pub mod dem;

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

use crate::case::{Case, Preset};
use crate::error::{exit_status_of, ExitStatus, InputError};
use crate::pipeline::{run_study, Verbosity};
use crate::stages::fpt::FptSettings;
use crate::stages::pbe::{PbeRun, PbeSettings};
use crate::{bench, figures, store};

mod flow;
mod fpt_figure;
mod track;

/// dispmix: how filler agglomerates break up in an internal mixer, from the flow to the
/// population balance.
#[derive(Debug, Parser)]
#[command(name = "dispmix", version, about, long_about = None)]
struct Cli {
    /// Print only errors.
    #[arg(long, short, global = true, conflicts_with = "verbose")]
    quiet: bool,
    /// Also print every log line (stage starts, ends, warnings) on standard error.
    #[arg(long, short, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the whole study: flow, tracking, breakup frequencies, DEM campaign, population balance
    /// (the built-in quick preset when no case is given).
    Run {
        /// Case file (TOML), over the paper preset unless --preset says otherwise; the quick
        /// preset when omitted.
        case: Option<PathBuf>,
        /// Output folder.
        #[arg(long, short, default_value = "dispmix-out")]
        out: PathBuf,
        /// Starting point the case file overrides: `quick` (default without a case file;
        /// minutes on a laptop) or `paper` (default with one: the paper's scale).
        #[arg(long, value_enum)]
        preset: Option<Preset>,
        /// Compute nothing: print what the run would cost on this machine and split across
        /// cluster nodes, from short calibration runs of each stage.
        #[arg(long)]
        dry_run: bool,
    },
    /// The flow stage: power-law flow in the mixer (or Couette, channel) on a sliding mesh.
    Flow {
        /// Case file (TOML); the built-in default case when omitted.
        case: Option<PathBuf>,
        /// Output HDF5 file (also NAME.xdmf, NAME.csv, NAME-maps.png, NAME-cdf.png).
        #[arg(long, short, default_value = "flow.h5")]
        out: PathBuf,
        /// Continue an interrupted run from its last stored step.
        #[arg(long)]
        resume: bool,
        /// Solve only slice K of N of the rotor positions (quasi-steady mode; the same slice of
        /// every quarter turn with mirror images) into NAME.parts/ and stop; once every shard
        /// is done, a run with --resume assembles the file.
        #[arg(long)]
        shard: Option<crate::stages::dem::campaign::Shard>,
    },
    /// The tracking stage: tracers through a stored flow (--flow) or beside the quasi-steady
    /// solver of the case's [flow] section; positions, stress and lambda histories.
    Track {
        /// Case file (TOML) whose [track] section sets the tracers; the default case when omitted.
        case: Option<PathBuf>,
        /// Flow file written by `dispmix flow`; without it the flow is solved in-process.
        #[arg(long)]
        flow: Option<PathBuf>,
        /// Output HDF5 file (also NAME-trajectories.png and NAME-stress.png).
        #[arg(long, short, default_value = "track.h5")]
        out: PathBuf,
        /// With --flow: checkpoint into NAME.h5.parts/ every this many seconds (0: every
        /// record); a rerun after an interruption continues from the last checkpoint.
        #[arg(long, default_value_t = crate::stages::track::stage::CHECKPOINT_SECONDS)]
        checkpoint_seconds: f64,
    },
    /// Several breakup-frequency tables in one figure (the paper's Fig. 10 bottom: n = 0.2, 0.4
    /// and 0.8 overlaid).
    FptFigure {
        /// Files written by `dispmix fpt`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Legend label of each file, in order (default: the file names).
        #[arg(long = "label")]
        labels: Vec<String>,
        /// Output PNG.
        #[arg(long, short, default_value = "fig10_breakup_frequency.png")]
        out: PathBuf,
    },
    /// Stress CDFs of several flow files in one figure (the paper's Fig. 4).
    FlowCdf {
        /// Flow files (written by `dispmix flow`).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output PNG.
        #[arg(long, short, default_value = "fig4_stress_cdf.png")]
        out: PathBuf,
    },
    /// Fragmentation population balance (paper eqs. 12-13).
    Pbe {
        /// Case file (TOML); the built-in default case when omitted.
        case: Option<PathBuf>,
        /// Output HDF5 file.
        #[arg(long, short, default_value = "pbe.h5")]
        out: PathBuf,
        /// PNG figure like the paper's Fig. 11 (default: beside the output, NAME.png).
        #[arg(long)]
        figure: Option<PathBuf>,
    },
    /// First-passage-time breakup frequency from tracer stress histories (paper Fig. 10).
    Fpt {
        /// Tracer histories (HDF5 written by `dispmix track`, dataset /track/stress).
        #[arg(long)]
        track: PathBuf,
        /// Output HDF5 file; the table is also written as NAME.csv and the figure as NAME.png.
        #[arg(long, short, default_value = "fpt.h5")]
        out: PathBuf,
        /// Case file whose [fpt] section sets the critical stresses and estimator (defaults
        /// otherwise).
        #[arg(long)]
        case: Option<PathBuf>,
    },
    /// Collect a study's figures beside the paper's values in DIR/report.md.
    Report {
        /// The output folder of `dispmix run`.
        dir: PathBuf,
    },
    /// DEM of agglomerate breakup under a shear ramp: one run, a campaign, merging shards.
    Dem {
        #[command(subcommand)]
        action: dem::DemAction,
    },
    /// Case files.
    Case {
        #[command(subcommand)]
        action: CaseAction,
    },
    /// Benchmarks of a stage against its reference, measured in the same run.
    Bench {
        /// The stage to measure.
        #[arg(value_enum)]
        stage: bench::Stage,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
        /// Shorter measurement (fewer repeats), for a quick look.
        #[arg(long)]
        quick: bool,
        /// Larger problems too (flow: meshes of 45k, 90k and 180k cells).
        #[arg(long)]
        full: bool,
    },
}

#[derive(Debug, Subcommand)]
enum CaseAction {
    /// Write the default case, every field commented with its unit and default.
    Init {
        /// Where to write it (standard output when omitted).
        #[arg(long, short)]
        out: Option<PathBuf>,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
        /// Flow geometry of the case.
        #[arg(long, default_value = "mixer", value_parser = ["mixer", "couette", "channel"])]
        geometry: String,
    },
    /// Check a case file and print it resolved, with every default filled in.
    Check {
        /// Case file (TOML).
        case: PathBuf,
    },
}

/// Runs `dispmix` with these arguments (the first is the program name) and returns its exit
/// status. Errors are printed to standard error: one `dispmix failed` line, then a `Cause:` line
/// per error in the chain.
pub fn main_with_args<I, T>(args: I) -> ExitStatus
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitStatus::Error
            } else {
                ExitStatus::Success
            };
        }
    };
    match run_command(cli) {
        Ok(()) => ExitStatus::Success,
        Err(err) => {
            report_error(&err);
            exit_status_of(&err)
        }
    }
}

fn report_error(err: &anyhow::Error) {
    let mut stderr = std::io::stderr().lock();
    let _ = writeln!(stderr, "\x1b[1;31mdispmix failed\x1b[0m");
    for cause in err.chain() {
        let _ = writeln!(stderr, "  Cause: {cause}");
    }
}

fn run_command(cli: Cli) -> Result<()> {
    let quiet = cli.quiet;
    let verbosity = match (cli.quiet, cli.verbose) {
        (true, _) => Verbosity::Quiet,
        (false, true) => Verbosity::Verbose,
        (false, false) => Verbosity::Normal,
    };
    match cli.command {
        Command::Run {
            case,
            out,
            preset,
            dry_run,
        } => {
            let preset = preset.unwrap_or(if case.is_some() {
                Preset::Paper
            } else {
                Preset::Quick
            });
            let label = match &case {
                Some(p) => format!("{} (preset {})", p.display(), preset.name()),
                None => format!("built-in {} preset", preset.name()),
            };
            let case = Case::load_with_preset(case.as_deref(), preset)?;
            if dry_run {
                let plan = crate::pipeline::StudyPlan::resolve(&case.study)?;
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                println!("dispmix run --dry-run: {label}; calibrating each stage here...");
                let costs =
                    crate::pipeline::estimate::estimate(&case, &plan.stages, &plan.indices)?;
                print!("{}", crate::pipeline::estimate::render(&costs, cores));
                return Ok(());
            }
            run_study(&case, &label, &out, verbosity).map(|_| ())
        }
        Command::Pbe { case, out, figure } => {
            let case = load_case(case.as_deref())?;
            let figure = figure.unwrap_or_else(|| out.with_extension("png"));
            let started = Instant::now();
            let runs = pbe_stage(&case, &out, &figure)?;
            if !quiet {
                print_pbe_summary(&runs, started.elapsed().as_secs_f64());
                println!("wrote {} and {}", out.display(), figure.display());
            }
            Ok(())
        }
        Command::Fpt { track, out, case } => {
            let case = load_case(case.as_deref())?;
            let started = Instant::now();
            let summary = fpt_stage(&case, &track, &out)?;
            if !quiet {
                println!("{summary}");
                println!(
                    "fpt: {:.3} s; wrote {}, {} and {}",
                    started.elapsed().as_secs_f64(),
                    out.display(),
                    out.with_extension("csv").display(),
                    out.with_extension("png").display()
                );
            }
            Ok(())
        }
        Command::Report { dir } => {
            let path = crate::report::write_report(&dir)?;
            if !quiet {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Case { action } => match action {
            CaseAction::Init {
                out: None,
                geometry,
                ..
            } => {
                print!("{}", crate::case::case_toml_for_geometry(&geometry));
                Ok(())
            }
            CaseAction::Init {
                out: Some(path),
                force,
                geometry,
            } => {
                if path.exists() && !force {
                    return Err(InputError::new(format!(
                        "{} exists; pass --force to overwrite it",
                        path.display()
                    ))
                    .into());
                }
                std::fs::write(&path, crate::case::case_toml_for_geometry(&geometry))
                    .with_context(|| format!("cannot write {}", path.display()))?;
                if !quiet {
                    println!("wrote {}", path.display());
                }
                Ok(())
            }
            CaseAction::Check { case } => {
                let c = Case::load(&case)?;
                FptSettings::resolve(&c.fpt)?;
                PbeSettings::resolve(&c.pbe)?;
                crate::stages::dem::DemSettings::resolve(&c.dem)?;
                crate::stages::flow::FlowSettings::resolve(&c.flow)?;
                crate::stages::track::TrackSettings::resolve(&c.track)?;
                print!("{}", c.to_toml());
                Ok(())
            }
        },
        Command::Bench {
            stage,
            json,
            quick,
            full,
        } => bench::run(stage, json, quick, full),
        Command::Flow {
            case,
            out,
            resume,
            shard,
        } => flow::flow_command(&load_case(case.as_deref())?, &out, resume, shard, quiet),
        Command::FlowCdf { files, out } => flow::flow_cdf_command(&files, &out, quiet),
        Command::Dem { action } => dem::run(action, quiet),
        Command::FptFigure { files, labels, out } => {
            fpt_figure::fpt_figure_command(&files, &labels, &out, quiet)
        }
        Command::Track {
            case,
            flow,
            out,
            checkpoint_seconds,
        } => track::track_command(
            &load_case(case.as_deref())?,
            flow.as_deref(),
            &out,
            quiet,
            crate::stages::track::stage::TrackRunOptions { checkpoint_seconds },
        ),
    }
}

fn load_case(path: Option<&Path>) -> Result<Case> {
    match path {
        Some(p) => Ok(Case::load(p)?),
        None => Ok(Case::default()),
    }
}

/// Runs the first-passage-time analysis of `track` (HDF5 tracer histories): writes `out` (HDF5),
/// `out.csv` and `out.png`, and returns a one-line summary.
pub fn fpt_stage(case: &Case, track: &Path, out: &Path) -> Result<String> {
    let settings = FptSettings::resolve(&case.fpt)?;
    let fingerprint = fpt_fingerprint(case, track)?;
    let histories = store::read_stress_histories(track)?;
    let result = settings.run(&histories)?;
    let est = result.estimate(settings.estimator);
    store::write_stage_file(out, "fpt", &case.to_toml(), &fingerprint, |f| {
        store::write_fpt(
            f,
            &store::FptTable {
                critical_stress: &result.thresholds,
                frequency: &est.frequency,
                low: &est.low,
                high: &est.high,
                std_error: &est.std_error,
                frequency_paper: &result.paper.frequency,
                frequency_censored: &result.censored.frequency,
                censored_fraction: &result.censored_fraction,
                estimator: &case.fpt.estimator,
                dt: histories.dt,
                trajectories: histories.stress.len(),
            },
        )
    })?;
    crate::stages::fpt::write_csv(&out.with_extension("csv"), &result, settings.estimator)?;
    figures::fpt_figure(
        &[figures::FrequencyCurve {
            label: format!("{} trajectories", histories.stress.len()),
            stress: &result.thresholds,
            frequency: &est.frequency,
            low: &est.low,
            high: &est.high,
        }],
        &out.with_extension("png"),
    )?;
    let censored = result
        .censored_fraction
        .iter()
        .filter(|&&c| c > 0.5)
        .count();
    Ok(format!(
        "{} trajectories x {} samples (dt = {:e} s), {} critical stresses; {} of them more than half censored",
        histories.stress.len(),
        histories.stress.first().map_or(0, |s| s.len()),
        histories.dt,
        result.thresholds.len(),
        censored
    ))
}

/// The fingerprint of everything the fpt stage reads: its case section and the tracer file
/// (by its own stored fingerprint when it has one, else by its contents).
pub fn fpt_fingerprint(case: &Case, track: &Path) -> Result<String> {
    let mut f = crate::cache::Fingerprint::default();
    f.add_toml("fpt", &case.fpt);
    match store::stored_fingerprint(track) {
        Some(stored) => {
            f.add("track fingerprint", stored.as_bytes());
        }
        None => {
            f.add_file(track)
                .map_err(|e| InputError::new(format!("{e:#}")))?;
        }
    }
    Ok(f.hex())
}

/// The fingerprint of everything the PBE stage reads: its case section and its input files.
pub fn pbe_fingerprint(case: &Case) -> Result<String> {
    let mut f = crate::cache::Fingerprint::default();
    f.add_toml("pbe", &case.pbe);
    let p = &case.pbe;
    for path in [&p.kernel_file, &p.rates.file, &p.rates.table_file]
        .into_iter()
        .flatten()
    {
        f.add_file(path)
            .map_err(|e| InputError::new(format!("{e:#}")))?;
    }
    Ok(f.hex())
}

/// Runs the population balance of a case, writes `out` (HDF5) and `figure` (PNG).
pub fn pbe_stage(case: &Case, out: &Path, figure: &Path) -> Result<Vec<PbeRun>> {
    let settings = PbeSettings::resolve(&case.pbe)?;
    let fingerprint = pbe_fingerprint(case)?;
    let runs = settings.run()?;
    for w in runs.iter().flat_map(|r| &r.warnings) {
        eprintln!("warning: {w}");
    }
    store::write_stage_file(out, "pbe", &case.to_toml(), &fingerprint, |f| {
        store::write_pbe(f, settings.kernel.name(), settings.method.name(), &runs)
    })?;
    let (_, stored) = store::read_pbe(out)?;
    figures::pbe_figure(&stored, figure)?;
    if let Some(failed) = runs.iter().find(|r| !r.solution.info.success) {
        anyhow::bail!(
            "the integration for A_H = {:e} J stopped early: {} (results up to there are in {})",
            failed.hamaker,
            failed.solution.info.message,
            out.display()
        );
    }
    Ok(runs)
}

fn print_pbe_summary(runs: &[PbeRun], seconds: f64) {
    println!(
        "{:>12}  {:>10}  {:>8}  {:>8}  {:>10}  {:>12}  {:>10}",
        "A_H (J)", "t_end (s)", "steps", "nfev", "mean size", "fine mass", "mass err"
    );
    for r in runs {
        let s = &r.solution;
        let last = s.moments.last().copied().unwrap_or_default();
        println!(
            "{:>12.3e}  {:>10.3e}  {:>8}  {:>8}  {:>10.4}  {:>12.6}  {:>10.2e}",
            r.hamaker,
            s.t.last().copied().unwrap_or(0.0),
            s.info.nsteps,
            s.info.nfev,
            last.mean_size,
            last.fine_mass_fraction,
            s.info.max_mass_error
        );
        if s.info.stability_limited {
            println!(
                "              note: the Adams step was limited by stability (h * max f), not \
                 accuracy"
            );
        }
    }
    println!("pbe: {seconds:.3} s");
}
