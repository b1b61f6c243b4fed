//! The study as `dispmix run` runs it: the stages in order, each cached by the fingerprint of its
//! inputs, a summary of times and key figures, and a log.
//!
//! # Caching and resuming
//!
//! A stage's output file records the fingerprint of everything it was computed from (its case
//! section and the fingerprints of the upstream files it read; see [`crate::cache`]). Before a
//! stage runs, [`Pipeline::stage`] compares that record with the fingerprint of the current
//! inputs: equal, the stage is skipped ("cached"); different or missing, it runs. Since a
//! downstream fingerprint contains the upstream one, a changed parameter recomputes exactly the
//! stages downstream of it.
//!
//! Every file is written atomically (a temporary beside it, then a rename), and `summary.json` is
//! rewritten after each finished stage, so a run killed at any point (SIGINT or SIGKILL) leaves
//! only finished files; the same command then resumes with the first unfinished stage. Stages
//! that checkpoint inside (the flow's stored steps, the DEM campaign's runs) lose at most the
//! step in progress.
//!
//! # Files in the output folder
//!
//! - `case.toml`: the resolved case, every default filled in.
//! - `summary.json`: one record per stage ([`StageRecord`]): status, wall time, fingerprint,
//!   outputs and key figures. `dispmix report` reads it.
//! - `dispmix.log`: a timestamped line per event, appended run after run.
//! - the stages' HDF5 files and `figures/*.png`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};

use crate::store;

/// How much `dispmix run` prints.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Verbosity {
    /// Errors only.
    Quiet,
    /// Progress bars and the summary table (default).
    #[default]
    Normal,
    /// Also every log line, on standard error.
    Verbose,
}

/// A named result of a stage, with its unit, for the summary and the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeyFigure {
    /// Slash-separated name, stage first (e.g. `flow/n=0.8/mean_lambda`); the report matches
    /// these names with the paper's values.
    pub name: String,
    /// The value.
    pub value: f64,
    /// Its unit ("" for a pure number).
    pub unit: String,
}

impl KeyFigure {
    /// A key figure.
    pub fn new(name: impl Into<String>, value: f64, unit: &str) -> Self {
        Self {
            name: name.into(),
            value,
            unit: unit.into(),
        }
    }
}

/// Whether a stage ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Computed in this run.
    Computed,
    /// Its inputs were unchanged: the stored results were kept.
    Cached,
}

/// One stage in `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageRecord {
    /// Stage name (`flow`, `track`, `fpt`, `dem`, `pbe`).
    pub stage: String,
    /// Computed or cached in the last run.
    pub status: Status,
    /// Wall time of the computation, s (of the run that computed it, when cached).
    pub seconds: f64,
    /// Threads the computation used.
    pub threads: usize,
    /// Fingerprint of the stage's inputs.
    pub fingerprint: String,
    /// Files written, relative to the output folder.
    pub outputs: Vec<String>,
    /// Key figures.
    pub figures: Vec<KeyFigure>,
}

/// `summary.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// dispmix version that wrote it.
    pub version: String,
    /// The case that was run.
    pub case: String,
    /// When the last run started (RFC 3339).
    pub started: String,
    /// The stages in pipeline order.
    pub stages: Vec<StageRecord>,
}

impl Summary {
    /// Reads `summary.json` from `dir`.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join("summary.json");
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        serde_json::from_str(&text).with_context(|| format!("{} is not a summary", path.display()))
    }

    /// The record of `stage`, if any.
    pub fn record(&self, stage: &str) -> Option<&StageRecord> {
        self.stages.iter().find(|r| r.stage == stage)
    }

    /// The summary as an aligned text table: a line per stage, then its key figures (at most
    /// [`Summary::TABLE_FIGURES`] per stage; all of them are in `summary.json`).
    pub fn table(&self) -> String {
        let mut out = format!("{:<6} {:>9} {:>10}\n", "stage", "status", "time (s)");
        for r in &self.stages {
            let status = match r.status {
                Status::Computed => "computed",
                Status::Cached => "cached",
            };
            out.push_str(&format!(
                "{:<6} {:>9} {:>10.2}\n",
                r.stage, status, r.seconds
            ));
            for f in r.figures.iter().take(Self::TABLE_FIGURES) {
                let short = f.name.split_once('/').map_or(f.name.as_str(), |(_, s)| s);
                out.push_str(&format!(
                    "         {short:<40} {}{}\n",
                    short_number(f.value),
                    unit_suffix(&f.unit)
                ));
            }
            let more = r.figures.len().saturating_sub(Self::TABLE_FIGURES);
            if more > 0 {
                out.push_str(&format!("         (+{more} more in summary.json)\n"));
            }
        }
        out
    }

    /// Key figures shown per stage by [`Summary::table`].
    pub const TABLE_FIGURES: usize = 12;
}

/// Four significant digits, fixed or scientific by magnitude.
pub fn short_number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-3..1e5).contains(&a) {
        let digits = if a == 0.0 {
            0
        } else {
            (3 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A study in progress in an output folder.
pub struct Pipeline {
    dir: PathBuf,
    verbosity: Verbosity,
    previous: Summary,
    summary: Summary,
    log: std::fs::File,
}

impl Pipeline {
    /// Opens (creating) the output folder `dir` for the case labelled `case`, whose resolved TOML
    /// is `case_toml`; earlier records in `dir/summary.json` are kept for cached stages.
    pub fn open(dir: &Path, case: &str, case_toml: &str, verbosity: Verbosity) -> Result<Self> {
        std::fs::create_dir_all(dir.join("figures"))
            .with_context(|| format!("cannot create {}", dir.display()))?;
        store::write_text_atomically(&dir.join("case.toml"), case_toml)?;
        let log_path = dir.join("dispmix.log");
        let log = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log_path)
            .with_context(|| format!("cannot open {}", log_path.display()))?;
        let previous = Summary::load(dir).unwrap_or_default();
        let mut p = Self {
            dir: dir.to_path_buf(),
            verbosity,
            previous,
            summary: Summary {
                version: env!("CARGO_PKG_VERSION").into(),
                case: case.into(),
                started: chrono::Utc::now().to_rfc3339(),
                stages: Vec::new(),
            },
            log,
        };
        p.log(&format!(
            "run started: {case} -> {} ({} threads)",
            dir.display(),
            rayon::current_num_threads()
        ));
        Ok(p)
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// A path inside the output folder.
    pub fn path(&self, relative: &str) -> PathBuf {
        self.dir.join(relative)
    }

    /// How much is printed.
    pub fn verbosity(&self) -> Verbosity {
        self.verbosity
    }

    /// Appends a timestamped line to `dispmix.log` (and standard error when verbose).
    pub fn log(&mut self, line: &str) {
        let stamp = chrono::Utc::now().format("%Y-%m-%dT%H:%M:%S%.3fZ");
        let _ = writeln!(self.log, "{stamp} {line}");
        if self.verbosity == Verbosity::Verbose {
            eprintln!("{stamp} {line}");
        }
    }

    /// Prints a line unless quiet, and logs it.
    pub fn say(&mut self, line: &str) {
        if self.verbosity != Verbosity::Quiet {
            println!("{line}");
        }
        self.log(line);
    }

    /// A progress bar of `len` units for `stage`, with ETA; hidden when quiet.
    pub fn progress_bar(&self, stage: &str, len: u64) -> ProgressBar {
        if self.verbosity == Verbosity::Quiet {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(len);
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>6} [{elapsed_precise}] {wide_bar} {pos}/{len} ({eta} left) {msg}",
            )
            .expect("valid template"),
        );
        bar.set_prefix(stage.to_string());
        bar
    }

    /// Runs `stage` unless its results are up to date with `fingerprint`.
    ///
    /// `outputs` are paths relative to the output folder; the first must be the stage's HDF5
    /// file, which records the fingerprint; the others are derived from it (figures, CSV).
    /// `run` computes the stage, writes every output (atomically) and returns its key figures.
    /// When the HDF5 file is up to date, `restore` redraws whichever derived outputs are
    /// missing and returns the key figures it can read back from the stored files; the key
    /// figures of the run that computed the stage are kept when on record. The summary is
    /// rewritten after the stage either way.
    pub fn stage(
        &mut self,
        stage: &str,
        fingerprint: &str,
        outputs: &[&str],
        run: impl FnOnce(&mut Pipeline) -> Result<Vec<KeyFigure>>,
        restore: impl FnOnce(&mut Pipeline) -> Result<Vec<KeyFigure>>,
    ) -> Result<()> {
        let main = self.path(outputs[0]);
        let up_to_date = store::stored_fingerprint(&main).as_deref() == Some(fingerprint);
        let record = if up_to_date {
            let restored = restore(self)?;
            let old = self
                .previous
                .record(stage)
                .filter(|r| r.fingerprint == fingerprint)
                .cloned();
            let (seconds, threads, figures) = match old {
                Some(r) => (r.seconds, r.threads, r.figures),
                None => (0.0, 0, restored),
            };
            self.say(&format!(
                "{stage}: cached ({} is up to date with the case)",
                main.display()
            ));
            StageRecord {
                stage: stage.into(),
                status: Status::Cached,
                seconds,
                threads,
                fingerprint: fingerprint.into(),
                outputs: outputs.iter().map(|s| s.to_string()).collect(),
                figures,
            }
        } else {
            self.log(&format!("{stage}: started"));
            let started = Instant::now();
            let figures = run(self).with_context(|| format!("stage {stage} failed"))?;
            let seconds = started.elapsed().as_secs_f64();
            self.log(&format!("{stage}: finished in {seconds:.3} s"));
            StageRecord {
                stage: stage.into(),
                status: Status::Computed,
                seconds,
                threads: rayon::current_num_threads(),
                fingerprint: fingerprint.into(),
                outputs: outputs.iter().map(|s| s.to_string()).collect(),
                figures,
            }
        };
        self.summary.stages.retain(|r| r.stage != stage);
        self.summary.stages.push(record);
        self.write_summary()
    }

    fn write_summary(&self) -> Result<()> {
        let mut all = self.summary.clone();
        // Keep the records of stages this run has not reached yet (a resumed run fills them in).
        for r in &self.previous.stages {
            if all.record(&r.stage).is_none() {
                all.stages.push(r.clone());
            }
        }
        let text = serde_json::to_string_pretty(&all).expect("summary serialises");
        store::write_text_atomically(&self.dir.join("summary.json"), &text)
    }

    /// Ends the run: prints the summary table (unless quiet) and returns the summary.
    pub fn finish(mut self, total_seconds: f64) -> Summary {
        self.log(&format!("run finished in {total_seconds:.3} s"));
        if self.verbosity != Verbosity::Quiet {
            print!("{}", self.summary.table());
            println!(
                "total {total_seconds:.2} s; summary in {}",
                self.dir.join("summary.json").display()
            );
        }
        self.summary
    }
}

pub mod estimate;
mod study;
pub use study::{run_study, StudyPlan};
