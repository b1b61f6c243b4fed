//! Running a campaign with files: each run written atomically into a runs folder (skipped on a
//! rerun when its fingerprint matches), shards of the run list, the campaign file, merging part
//! files.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result};
use rayon::prelude::*;
use sd::dem::DemProgress;

use super::{analyse, simulate_run, DemAnalysis, DemSettings, RunRecord, RunSpec};
use crate::cache::Fingerprint;
use crate::case::{Case, DemSection};
use crate::error::InputError;
use crate::store::{self, CampaignHeader};

/// How one run is computed: the DEM ([`simulate_run`]) or, in tests, a stand-in.
pub type Simulator<'a> = dyn Fn(&DemSettings, &RunSpec, &mut dyn FnMut(&DemProgress) -> ControlFlow<()>) -> Result<RunRecord>
    + Sync
    + 'a;

/// Every `count`-th run starting at `index` (0-based: `0/4 .. 3/4`, the values of a Slurm
/// array `--array=0-3`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, `0 .. count`.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, InputError> {
        let bad = || {
            InputError::new(format!(
                "--shard: expected K/N with 0 <= K < N (e.g. 0/4), got {s:?}"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The runs of this shard: those whose index is `index` modulo `count`.
    pub fn select(&self, runs: &[RunSpec]) -> Vec<RunSpec> {
        runs.iter()
            .copied()
            .filter(|r| r.index % self.count == self.index)
            .collect()
    }
}

/// Fingerprint of everything a run's result depends on: the `[dem]` section without the
/// campaign's lists (so growing the campaign keeps finished runs) and the run itself.
pub fn run_fingerprint(section: &DemSection, spec: &RunSpec) -> String {
    let mut model = section.clone();
    model.sizes.clear();
    model.hamaker.clear();
    model.structures = 0;
    model.orientations = 0;
    model.confidence = 0.0;
    let mut f = Fingerprint::default();
    f.add_toml("dem-run", &model);
    f.add(
        "spec",
        format!(
            "{} {} {} {:e}",
            spec.n, spec.structure, spec.orientation, spec.hamaker
        )
        .as_bytes(),
    );
    f.hex()
}

/// Fingerprint of a whole campaign (its `[dem]` section): part files must agree on it to merge.
pub fn campaign_fingerprint(section: &DemSection) -> String {
    Fingerprint::default().add_toml("dem", section).hex()
}

/// What a long campaign reports while it runs (the CLI draws a progress bar).
pub trait CampaignProgress: Sync {
    /// `steps` more time steps were taken by some run.
    fn steps(&self, steps: u64);
    /// A run finished (`reused`: read back from its file); `unused_steps` of its budget
    /// (`max_time / dt`) were not needed.
    fn run_done(&self, spec: &RunSpec, reused: bool, unused_steps: u64);
}

/// Reports nothing.
pub struct Silent;

impl CampaignProgress for Silent {
    fn steps(&self, _: u64) {}
    fn run_done(&self, _: &RunSpec, _: bool, _: u64) {}
}

/// The outcome of running some runs.
#[derive(Debug)]
pub struct RunsDone {
    /// The runs, by increasing index.
    pub records: Vec<RunRecord>,
    /// Runs computed now.
    pub computed: usize,
    /// Runs read back from their files (already finished, same fingerprint).
    pub reused: usize,
}

/// The run file of `spec` in `runs_dir`.
pub fn run_path(runs_dir: &Path, spec: &RunSpec) -> PathBuf {
    runs_dir.join(format!("{}.h5", spec.file_stem()))
}

/// Runs one run into `runs_dir` (its HDF5 file, then the extended XYZ beside it), unless a file
/// with the same fingerprint is already there. Returns the record (without its snapshots, which
/// stay in the run file) and whether it was reused.
pub fn run_into_dir(
    case: &Case,
    settings: &DemSettings,
    spec: &RunSpec,
    runs_dir: &Path,
    simulate: &Simulator<'_>,
    progress: &dyn CampaignProgress,
) -> Result<(RunRecord, bool)> {
    let path = run_path(runs_dir, spec);
    let fingerprint = run_fingerprint(&case.dem, spec);
    let budget = settings.max_steps();
    if store::stored_fingerprint(&path).as_deref() == Some(fingerprint.as_str()) {
        let mut rec = store::read_run(&path)?;
        rec.result.snapshots.clear();
        progress.run_done(spec, true, budget);
        return Ok((rec, true));
    }
    let mut last = 0u64;
    let mut observer = |p: &DemProgress| {
        let step = p.step as u64;
        progress.steps(step.saturating_sub(last));
        last = step;
        ControlFlow::Continue(())
    };
    let rec = simulate(settings, spec, &mut observer).with_context(|| {
        format!(
            "run {} (N = {}, structure {}, orientation {}, A_H = {:e} J)",
            spec.index, spec.n, spec.structure, spec.orientation, spec.hamaker
        )
    })?;
    let steps = rec.result.steps as u64;
    progress.steps(steps.saturating_sub(last));
    write_run_files(&path, case, settings, &rec, &fingerprint)?;
    progress.run_done(spec, false, budget.saturating_sub(steps));
    let mut rec = rec;
    rec.result.snapshots.clear();
    Ok((rec, false))
}

/// Writes a finished run: the extended XYZ of its snapshots (`path` with extension `xyz`), then
/// the HDF5 file `path` with `fingerprint`, both atomically. The XYZ goes first, so that a run
/// file on disk means its XYZ is complete too.
pub fn write_run_files(
    path: &Path,
    case: &Case,
    settings: &DemSettings,
    rec: &RunRecord,
    fingerprint: &str,
) -> Result<()> {
    store::write_xyz(
        &path.with_extension("xyz"),
        settings.params.contact.radius,
        &rec.result.snapshots,
    )?;
    store::write_stage_file(path, "dem-run", &case.to_toml(), fingerprint, |f| {
        store::write_run(f, rec)
    })
}

/// Runs `specs` in parallel (rayon; each run single-threaded inside) into `runs_dir`.
pub fn run_many(
    case: &Case,
    settings: &DemSettings,
    specs: &[RunSpec],
    runs_dir: &Path,
    simulate: &Simulator<'_>,
    progress: &dyn CampaignProgress,
) -> Result<RunsDone> {
    std::fs::create_dir_all(runs_dir)
        .with_context(|| format!("cannot create {}", runs_dir.display()))?;
    let reused = AtomicUsize::new(0);
    let mut records: Vec<RunRecord> = specs
        .par_iter()
        .map(|spec| {
            let (rec, was) = run_into_dir(case, settings, spec, runs_dir, simulate, progress)?;
            if was {
                reused.fetch_add(1, Ordering::Relaxed);
            }
            Ok(rec)
        })
        .collect::<Result<_>>()?;
    records.sort_by_key(|r| r.spec.index);
    let reused = reused.into_inner();
    Ok(RunsDone {
        computed: records.len() - reused,
        reused,
        records,
    })
}

/// Writes a campaign file: the table of `records` and, for a whole campaign (no shard), the
/// analysis. Returns the analysis when computed.
pub fn write_campaign_file(
    out: &Path,
    case: &Case,
    settings: &DemSettings,
    records: &[RunRecord],
    shard: Option<Shard>,
) -> Result<Option<DemAnalysis>> {
    let header = CampaignHeader {
        campaign_runs: settings.runs().len(),
        shard: shard.map_or(String::new(), |s| s.to_string()),
        campaign_fingerprint: campaign_fingerprint(&case.dem),
    };
    let analysis = match shard {
        None => Some(analyse(settings, records)?),
        Some(_) => None,
    };
    let stage = if shard.is_some() { "dem-part" } else { "dem" };
    store::write_stage_file(
        out,
        stage,
        &case.to_toml(),
        &header.campaign_fingerprint,
        |f| store::write_campaign(f, &header, records, analysis.as_ref()),
    )?;
    Ok(analysis)
}

/// Reads part files (or whole campaign files) of one campaign and returns its case and every
/// run, by index. Errors when the parts come from different cases, overlap with different
/// results, or leave runs missing.
pub fn merge_parts(parts: &[PathBuf]) -> Result<(Case, DemSettings, Vec<RunRecord>)> {
    if parts.is_empty() {
        return Err(InputError::new("merge: no part files given").into());
    }
    let mut case_and_fp: Option<(Case, String, PathBuf)> = None;
    let mut by_index: std::collections::BTreeMap<usize, RunRecord> = Default::default();
    for part in parts {
        let (header, case_toml, runs) = store::read_campaign(part)?;
        let case = Case::from_toml(&case_toml, &format!("{} (stored case)", part.display()))?;
        match &case_and_fp {
            None => case_and_fp = Some((case, header.campaign_fingerprint, part.clone())),
            Some((_, fp, first)) if *fp != header.campaign_fingerprint => {
                return Err(InputError::new(format!(
                    "{} and {} come from different [dem] sections (fingerprints {fp} and {})",
                    first.display(),
                    part.display(),
                    header.campaign_fingerprint
                ))
                .into())
            }
            Some(_) => {}
        }
        for rec in runs {
            if let Some(old) = by_index.get(&rec.spec.index) {
                if *old != rec {
                    return Err(InputError::new(format!(
                        "{}: run {} differs from the same run in another part",
                        part.display(),
                        rec.spec.index
                    ))
                    .into());
                }
            }
            by_index.insert(rec.spec.index, rec);
        }
    }
    let (case, _, _) = case_and_fp.expect("at least one part");
    let settings = DemSettings::resolve(&case.dem)?;
    let expected = settings.runs();
    let missing: Vec<usize> = expected
        .iter()
        .map(|r| r.index)
        .filter(|i| !by_index.contains_key(i))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(InputError::new(format!(
            "merge: {} of {} runs are missing (runs {}{}): give every part",
            missing.len(),
            expected.len(),
            shown.join(", "),
            if missing.len() > 10 { ", ..." } else { "" }
        ))
        .into());
    }
    for spec in &expected {
        if by_index[&spec.index].spec != *spec {
            return Err(InputError::new(format!(
                "merge: run {} in the parts does not match the case's run list",
                spec.index
            ))
            .into());
        }
    }
    Ok((case, settings, by_index.into_values().collect()))
}

/// One run of a case by index, into `runs_dir` (the DEM; reused when already finished):
/// the function a scale-out executor calls, one run per task. Returns the run file.
pub fn run_index(case: &Case, index: usize, runs_dir: &Path) -> Result<PathBuf> {
    let settings = DemSettings::resolve(&case.dem)?;
    let spec = settings.run(index)?;
    std::fs::create_dir_all(runs_dir)
        .with_context(|| format!("cannot create {}", runs_dir.display()))?;
    run_into_dir(case, &settings, &spec, runs_dir, &simulate_run, &Silent)?;
    Ok(run_path(runs_dir, &spec))
}

/// Every run of a case read back from `runs_dir` (after [`run_index`] ran each one, on any
/// executor), by index; then [`write_campaign_file`] writes the campaign file. Errors, naming
/// the first few, when runs are missing or were computed with another model.
pub fn collect_runs(case: &Case, runs_dir: &Path) -> Result<Vec<RunRecord>> {
    let settings = DemSettings::resolve(&case.dem)?;
    let specs = settings.runs();
    let missing: Vec<&RunSpec> = specs
        .iter()
        .filter(|s| {
            store::stored_fingerprint(&run_path(runs_dir, s)).as_deref()
                != Some(run_fingerprint(&case.dem, s).as_str())
        })
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(5).map(|s| s.file_stem()).collect();
        return Err(InputError::new(format!(
            "{}: {} of {} runs are missing or from another model ({}{})",
            runs_dir.display(),
            missing.len(),
            specs.len(),
            shown.join(", "),
            if missing.len() > 5 { ", ..." } else { "" }
        ))
        .into());
    }
    specs
        .iter()
        .map(|s| {
            let mut rec = store::read_run(&run_path(runs_dir, s))?;
            rec.result.snapshots.clear();
            Ok(rec)
        })
        .collect()
}

#[cfg(test)]
mod tests;
