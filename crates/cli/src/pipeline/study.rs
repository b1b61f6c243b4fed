//! `dispmix run`: the stages of the study wired in order.
//!
//! For each power-law index n of `[study]`: flow (`flow-n{n}.h5`) -> track (`track-n{n}.h5`) ->
//! fpt (`fpt-n{n}.h5`); then the DEM campaign (`dem.h5`, its runs in `dem.runs/`); then the PBE
//! (`pbe.h5`) with the breakup frequencies of `pbe_power_law_index` and the critical-stress law
//! of the DEM's Fr collapse. Each stage's fingerprint contains its case section and the
//! fingerprints of the files it reads (see [`super`]).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};

use super::{KeyFigure, Pipeline, Summary, Verbosity};
use crate::case::{Case, StudySection, STAGES};
use crate::commands::{fpt_fingerprint, fpt_stage, pbe_fingerprint, pbe_stage};
use crate::error::InputError;
use crate::stages::dem::campaign::{self, CampaignProgress};
use crate::stages::dem::{DemAnalysis, DemSettings, RunSpec};
use crate::stages::flow::{self as flow_stage, BarProgress, FlowSettings, RunOptions};
use crate::stages::fpt::FptSettings;
use crate::stages::pbe::{PbeRun, PbeSettings};
use crate::stages::track::{stage as track_stage, TrackSettings};
use crate::store::flow::FlowFile;
use crate::{figures, store};

/// The checked `[study]` section.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyPlan {
    /// Stages to run, in pipeline order.
    pub stages: Vec<&'static str>,
    /// Power-law indices of the flow, tracking and fpt stages.
    pub indices: Vec<f64>,
    /// The index whose frequencies feed the PBE.
    pub pbe_index: f64,
}

impl StudyPlan {
    /// Checks `[study]`, naming the first bad field and its allowed values.
    pub fn resolve(s: &StudySection) -> Result<Self, InputError> {
        let mut stages = Vec::new();
        for name in &s.stages {
            let Some(&known) = STAGES.iter().find(|k| *k == name) else {
                return Err(InputError::new(format!(
                    "study.stages: unknown stage {name:?} (allowed: {})",
                    STAGES.join(", ")
                )));
            };
            if stages.contains(&known) {
                return Err(InputError::new(format!(
                    "study.stages: {name:?} listed twice"
                )));
            }
            stages.push(known);
        }
        stages.sort_by_key(|s| STAGES.iter().position(|k| k == s));
        if s.power_law_indices.is_empty()
            && stages.iter().any(|s| ["flow", "track", "fpt"].contains(s))
        {
            return Err(InputError::new(
                "study.power_law_indices: must list at least one index when flow, track or fpt runs",
            ));
        }
        for &n in &s.power_law_indices {
            if !(n > 0.0 && n <= 1.5) {
                return Err(InputError::new(format!(
                    "study.power_law_indices: each must be in (0, 1.5], got {n}"
                )));
            }
        }
        if stages.contains(&"fpt")
            && stages.contains(&"pbe")
            && !s.power_law_indices.contains(&s.pbe_power_law_index)
        {
            return Err(InputError::new(format!(
                "study.pbe_power_law_index: must be one of power_law_indices {:?}, got {}",
                s.power_law_indices, s.pbe_power_law_index
            )));
        }
        Ok(Self {
            stages,
            indices: s.power_law_indices.clone(),
            pbe_index: s.pbe_power_law_index,
        })
    }

    fn runs(&self, stage: &str) -> bool {
        self.stages.contains(&stage)
    }
}

/// `n = 0.2` -> `n0.2`, the tag of the per-index files.
fn tag(n: f64) -> String {
    format!("n{n}")
}

/// The case of one power-law index.
fn case_for_index(case: &Case, n: f64) -> Case {
    let mut c = case.clone();
    c.flow.power_law_index = n;
    c
}

/// Checks every section the plan will use, before anything is computed.
fn check(case: &Case, plan: &StudyPlan) -> Result<()> {
    if plan.runs("flow") {
        for &n in &plan.indices {
            FlowSettings::resolve(&case_for_index(case, n).flow)?;
        }
    }
    if plan.runs("track") {
        TrackSettings::resolve(&case.track)?;
    }
    if plan.runs("fpt") {
        FptSettings::resolve(&case.fpt)?;
    }
    if plan.runs("dem") {
        DemSettings::resolve(&case.dem)?;
    }
    if plan.runs("pbe") {
        PbeSettings::resolve(&case.pbe)?;
    }
    Ok(())
}

/// Runs the stages of `case` that `[study]` enables, in order, into the folder `out`; `label`
/// names the case in the log and the summary.
pub fn run_study(case: &Case, label: &str, out: &Path, verbosity: Verbosity) -> Result<Summary> {
    let plan = StudyPlan::resolve(&case.study)?;
    check(case, &plan)?;
    let started = Instant::now();
    let mut p = Pipeline::open(out, label, &case.to_toml(), verbosity)?;
    p.say(&format!(
        "dispmix run: {label} -> {} (stages: {})",
        out.display(),
        plan.stages.join(", ")
    ));
    let mut flow_files = Vec::new();
    if plan.runs("flow") {
        for &n in &plan.indices {
            flow_files.push(flow_for_index(&mut p, case, n)?);
        }
        if flow_files.len() > 1 {
            let opened: Vec<FlowFile> = flow_files
                .iter()
                .map(|f| FlowFile::open(&p.path(f)))
                .collect::<Result<_>>()?;
            let refs: Vec<&FlowFile> = opened.iter().collect();
            figures::flow_cdf(&refs, &p.path("figures/fig4_stress_cdf.png"))?;
        }
    }
    let mut fpt_files = Vec::new();
    for (k, &n) in plan.indices.iter().enumerate() {
        let track_file = format!("track-{}.h5", tag(n));
        if plan.runs("track") {
            let flow_file = flow_files.get(k).cloned();
            track_for_index(&mut p, case, n, flow_file.as_deref(), &track_file)?;
        }
        if plan.runs("fpt") {
            fpt_files.push((n, fpt_for_index(&mut p, case, n, &track_file)?));
        }
    }
    if !fpt_files.is_empty() {
        let tables: Vec<(f64, Vec<f64>, Vec<f64>)> = fpt_files
            .iter()
            .map(|(n, f)| {
                let (s, fr) = store::read_frequency_table(&p.path(f))?;
                Ok((*n, s, fr))
            })
            .collect::<Result<_>>()?;
        let curves: Vec<figures::FrequencyCurve> = tables
            .iter()
            .map(|(n, s, fr)| figures::FrequencyCurve {
                label: format!("n = {n}"),
                stress: s,
                frequency: fr,
                low: fr,
                high: fr,
            })
            .collect();
        figures::fpt_figure(&curves, &p.path("figures/fig10_frequency.png"))?;
    }
    let mut pbe_case = case.clone();
    if plan.runs("dem") {
        if let Some(analysis) = dem(&mut p, case)? {
            if let Some(c) = &analysis.collapse {
                pbe_case.pbe.rates.fr_prefactor = c.pooled.prefactor;
                pbe_case.pbe.rates.exponent = c.pooled.exponent;
                p.log(&format!(
                    "pbe: critical-stress law from the DEM collapse: Fr = {:.4e} (Rg/a)^{:.4}",
                    c.pooled.prefactor, c.pooled.exponent
                ));
            }
        }
    }
    if plan.runs("pbe") {
        if plan.runs("fpt") {
            let table = p.path(&format!("fpt-{}.h5", tag(plan.pbe_index)));
            pbe_case.pbe.rates.table_file = Some(table);
        }
        pbe(&mut p, &pbe_case)?;
    }
    Ok(p.finish(started.elapsed().as_secs_f64()))
}

/// The flow stage for one power-law index; returns its file (relative to the output folder).
fn flow_for_index(p: &mut Pipeline, case: &Case, n: f64) -> Result<String> {
    let case_n = case_for_index(case, n);
    let t = tag(n);
    let file = format!("flow-{t}.h5");
    let maps = format!("figures/fig3_maps_{t}.png");
    let fingerprint = flow_stage::fingerprint(&case_n.flow);
    let name = format!("flow {t}");
    p.stage(
        &name,
        &fingerprint,
        &[&file, &maps],
        |p| {
            let bar = p.progress_bar(&name, 0);
            let outcome = flow_stage::run(
                &case_n,
                &p.path(&file),
                RunOptions {
                    resume: true,
                    stop_after: None,
                    shard: None,
                },
                &BarProgress(&bar),
                &bar,
            );
            bar.finish_and_clear();
            let outcome = outcome?;
            if outcome.resumed > 0 {
                p.log(&format!(
                    "{name}: resumed after {} stored steps",
                    outcome.resumed
                ));
            }
            let f = FlowFile::open(&p.path(&file))?;
            figures::flow_maps(&f, f.n_steps() - 1, &p.path(&maps))?;
            let computed = (outcome.stored - outcome.resumed).max(1) as f64;
            Ok(vec![
                KeyFigure::new(format!("flow/n={n}/mean_lambda"), outcome.mean_lambda, ""),
                KeyFigure::new(format!("flow/n={n}/max_stress"), outcome.max_stress, "Pa"),
                KeyFigure::new(format!("flow/n={n}/cells"), outcome.cells as f64, ""),
                KeyFigure::new(
                    format!("flow/n={n}/stored_steps"),
                    outcome.stored as f64,
                    "",
                ),
                KeyFigure::new(
                    format!("flow/n={n}/seconds_per_step"),
                    outcome.solve_seconds / computed,
                    "s",
                ),
            ])
        },
        |p| {
            let f = FlowFile::open(&p.path(&file))?;
            if !p.path(&maps).exists() {
                figures::flow_maps(&f, f.n_steps() - 1, &p.path(&maps))?;
            }
            Ok(Vec::new())
        },
    )?;
    Ok(file)
}

/// The tracking stage for one power-law index: through the stored flow file when the flow stage
/// ran, else beside the flow solver (in-process).
fn track_for_index(
    p: &mut Pipeline,
    case: &Case,
    n: f64,
    flow_file: Option<&str>,
    track_file: &str,
) -> Result<()> {
    let case_n = case_for_index(case, n);
    let flow_path = flow_file.map(|f| p.path(f));
    let fingerprint = track_stage::fingerprint(&case_n, flow_path.as_deref())?;
    let name = format!("track {}", tag(n));
    p.stage(
        &name,
        &fingerprint,
        &[track_file],
        |p| {
            let bar = p.progress_bar(&name, 0);
            let outcome =
                track_stage::run_stage(&case_n, flow_path.as_deref(), &p.path(track_file), &bar);
            bar.finish_and_clear();
            let outcome = outcome?;
            // The stage draws its figures beside its file; the report gathers figures/.
            let t = tag(n);
            for (what, name) in [
                ("stress", format!("figures/fig10_top_stress_{t}.png")),
                ("trajectories", format!("figures/trajectories_{t}.png")),
            ] {
                let drawn = track_stage::figure_path(&p.path(track_file), what);
                if drawn.exists() {
                    std::fs::copy(&drawn, p.path(&name))?;
                }
            }
            let mut figures = vec![KeyFigure::new(
                format!("track/n={n}/seconds"),
                outcome.seconds,
                "s",
            )];
            if let Some(h) = &outcome.histories {
                figures.push(KeyFigure::new(
                    format!("track/n={n}/tracers"),
                    h.tracers as f64,
                    "",
                ));
                figures.push(KeyFigure::new(
                    format!("track/n={n}/records"),
                    h.samples() as f64,
                    "",
                ));
                figures.push(KeyFigure::new(
                    format!("track/n={n}/put_backs"),
                    h.put_backs() as f64,
                    "",
                ));
                figures.push(KeyFigure::new(
                    format!("track/n={n}/seconds_per_record"),
                    outcome.seconds / h.samples().max(1) as f64,
                    "s",
                ));
            }
            Ok(figures)
        },
        |_| Ok(Vec::new()),
    )
}

/// The breakup-frequency stage for one power-law index; returns its file.
fn fpt_for_index(p: &mut Pipeline, case: &Case, n: f64, track_file: &str) -> Result<String> {
    let file = format!("fpt-{}.h5", tag(n));
    let track_path = p.path(track_file);
    let fingerprint = fpt_fingerprint(case, &track_path)?;
    p.stage(
        &format!("fpt {}", tag(n)),
        &fingerprint,
        &[&file],
        |p| {
            let summary = fpt_stage(case, &track_path, &p.path(&file))?;
            p.log(&format!("fpt {}: {summary}", tag(n)));
            let (sigma, freq) = store::read_frequency_table(&p.path(&file))?;
            let mut figures = Vec::new();
            // The frequency at a few critical stresses across the table (Fig. 10 bottom).
            for s in [1e4, 1e5, 1e6] {
                if let Some(k) = sigma.iter().position(|&x| x >= s) {
                    figures.push(KeyFigure::new(
                        format!("fpt/n={n}/frequency_at_{:.3e}_Pa", sigma[k]),
                        freq[k],
                        "1/s",
                    ));
                }
            }
            Ok(figures)
        },
        |_| Ok(Vec::new()),
    )?;
    Ok(file)
}

/// Counts the campaign's runs on a progress bar.
struct RunsBar(indicatif::ProgressBar);

impl CampaignProgress for RunsBar {
    fn steps(&self, _: u64) {}
    fn run_done(&self, _: &RunSpec, _: bool, _: u64) {
        self.0.inc(1);
    }
}

/// The DEM campaign and its analysis; returns the analysis (read back when cached).
fn dem(p: &mut Pipeline, case: &Case) -> Result<Option<DemAnalysis>> {
    let settings = DemSettings::resolve(&case.dem)?;
    let fingerprint = campaign::campaign_fingerprint(&case.dem);
    let file = "dem.h5";
    let figs = [
        "figures/fig7_critical_stress.png",
        "figures/fig8_fr_collapse.png",
        "figures/fig9_fragments.png",
    ]
    .map(|f| p.path(f));
    let fig_names: Vec<String> = figs
        .iter()
        .map(|f| format!("{}", f.strip_prefix(p.dir()).unwrap_or(f).display()))
        .collect();
    let analysis = std::cell::RefCell::new(None);
    let outputs: Vec<&str> = std::iter::once(file)
        .chain(fig_names.iter().map(String::as_str))
        .collect();
    p.stage(
        "dem",
        &fingerprint,
        &outputs,
        |p| {
            let specs = settings.runs();
            let bar = p.progress_bar("dem", specs.len() as u64);
            let done = campaign::run_many(
                case,
                &settings,
                &specs,
                &p.path("dem.runs"),
                &crate::stages::dem::simulate_run,
                &RunsBar(bar.clone()),
            );
            bar.finish_and_clear();
            let done = done?;
            p.log(&format!(
                "dem: {} runs ({} computed, {} reused)",
                done.records.len(),
                done.computed,
                done.reused
            ));
            let a =
                campaign::write_campaign_file(&p.path(file), case, &settings, &done.records, None)?
                    .context("a whole campaign has an analysis")?;
            figures::dem_figures(&done.records, &a, &figs)?;
            let figures = dem_figures(&a, &done.records);
            *analysis.borrow_mut() = Some(a);
            Ok(figures)
        },
        |p| {
            let (_, settings_read, records) = campaign::merge_parts(&[p.path(file)])?;
            let a = crate::stages::dem::analyse(&settings_read, &records)?;
            if figs.iter().any(|f| !f.exists()) {
                figures::dem_figures(&records, &a, &figs)?;
            }
            let figures = dem_figures(&a, &records);
            *analysis.borrow_mut() = Some(a);
            Ok(figures)
        },
    )?;
    Ok(analysis.into_inner())
}

/// Key figures of a DEM campaign (names matched by the report with the paper's values).
fn dem_figures(a: &DemAnalysis, records: &[crate::stages::dem::RunRecord]) -> Vec<KeyFigure> {
    let mut out = vec![KeyFigure::new("dem/runs", records.len() as f64, "")];
    let broken = records
        .iter()
        .filter(|r| r.result.critical_stress.is_some());
    out.push(KeyFigure::new(
        "dem/broken",
        broken.clone().count() as f64,
        "",
    ));
    for h in &a.per_hamaker {
        if let Some(fit) = &h.fit {
            let t = format!("dem/A_H={:e}", h.hamaker);
            out.push(KeyFigure::new(format!("{t}/exponent"), fit.exponent, ""));
            out.push(KeyFigure::new(
                format!("{t}/prefactor"),
                fit.prefactor,
                "Pa",
            ));
            if let Some(i) = &fit.exponent_interval {
                out.push(KeyFigure::new(format!("{t}/exponent_low"), i.low, ""));
                out.push(KeyFigure::new(format!("{t}/exponent_high"), i.high, ""));
            }
        }
    }
    if let Some(c) = &a.collapse {
        out.push(KeyFigure::new(
            "dem/collapse/exponent",
            c.pooled.exponent,
            "",
        ));
        out.push(KeyFigure::new(
            "dem/collapse/prefactor",
            c.pooled.prefactor,
            "",
        ));
        if let Some(pv) = c.p_value {
            out.push(KeyFigure::new("dem/collapse/p_value", pv, ""));
        }
    }
    let largest_share =
        |sizes: &[usize], n: usize| -> Option<f64> { sizes.first().map(|&l| l as f64 / n as f64) };
    let first: Vec<f64> = broken
        .clone()
        .filter_map(|r| largest_share(&r.result.fragments_first, r.spec.n))
        .collect();
    let last: Vec<(f64, usize)> = broken
        .filter_map(|r| {
            largest_share(&r.result.fragments_final, r.spec.n)
                .map(|s| (s, r.result.fragments_final.len()))
        })
        .collect();
    if !first.is_empty() {
        let share = first.iter().filter(|&&s| s > 0.8).count() as f64 / first.len() as f64;
        out.push(KeyFigure::new("dem/first/largest_over_0.8", share, ""));
    }
    if !last.is_empty() {
        let m = last.len() as f64;
        let mean = last.iter().map(|&(_, k)| k as f64).sum::<f64>() / m;
        let mid = last
            .iter()
            .filter(|&&(s, _)| (0.4..0.6).contains(&s))
            .count() as f64
            / m;
        out.push(KeyFigure::new("dem/final/mean_fragments", mean, ""));
        out.push(KeyFigure::new("dem/final/largest_0.4_0.6", mid, ""));
    }
    out
}

/// The population balance.
fn pbe(p: &mut Pipeline, case: &Case) -> Result<()> {
    let fingerprint = pbe_fingerprint(case)?;
    p.stage(
        "pbe",
        &fingerprint,
        &["pbe.h5", "figures/fig11_pbe.png"],
        |p| {
            let runs = pbe_stage(case, &p.path("pbe.h5"), &p.path("figures/fig11_pbe.png"))?;
            Ok(pbe_figures(&runs))
        },
        |p| {
            let (_, stored) = store::read_pbe(&p.path("pbe.h5"))?;
            if !p.path("figures/fig11_pbe.png").exists() {
                figures::pbe_figure(&stored, &p.path("figures/fig11_pbe.png"))?;
            }
            Ok(stored
                .iter()
                .flat_map(|r| {
                    let tag = format!("pbe/A_H={:e}", r.hamaker);
                    [
                        KeyFigure::new(
                            format!("{tag}/t_end"),
                            r.time.last().copied().unwrap_or(0.0),
                            "s",
                        ),
                        KeyFigure::new(
                            format!("{tag}/mean_size"),
                            r.mean_size.last().copied().unwrap_or(0.0),
                            "particles",
                        ),
                    ]
                })
                .collect())
        },
    )
}

/// Key figures of the PBE: per Hamaker constant, the state at the last output time.
fn pbe_figures(runs: &[PbeRun]) -> Vec<KeyFigure> {
    let mut out = Vec::new();
    for r in runs {
        let s = &r.solution;
        let tag = format!("pbe/A_H={:e}", r.hamaker);
        let last = s.moments.last().copied().unwrap_or_default();
        out.push(KeyFigure::new(
            format!("{tag}/t_end"),
            s.t.last().copied().unwrap_or(0.0),
            "s",
        ));
        out.push(KeyFigure::new(
            format!("{tag}/mean_size"),
            last.mean_size,
            "particles",
        ));
        out.push(KeyFigure::new(
            format!("{tag}/fine_mass_fraction"),
            last.fine_mass_fraction,
            "",
        ));
        out.push(KeyFigure::new(
            format!("{tag}/mass_error"),
            s.info.max_mass_error,
            "",
        ));
        out.push(KeyFigure::new(
            format!("{tag}/steps"),
            s.info.nsteps as f64,
            "",
        ));
    }
    out
}
