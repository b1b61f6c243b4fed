//! `dispmix run`: the stages of the study wired in order.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;

use super::{KeyFigure, Pipeline, Summary, Verbosity};
use crate::case::Case;
use crate::commands::{pbe_fingerprint, pbe_stage};
use crate::stages::fpt::FptSettings;
use crate::stages::pbe::{PbeRun, PbeSettings};
use crate::{figures, store};

/// Runs every stage of `case` that its sections enable, in order, into the folder `out`;
/// `label` names the case in the log and the summary.
pub fn run_study(case: &Case, label: &str, out: &Path, verbosity: Verbosity) -> Result<Summary> {
    // Check the whole case before computing anything.
    FptSettings::resolve(&case.fpt)?;
    PbeSettings::resolve(&case.pbe)?;
    let started = Instant::now();
    let mut p = Pipeline::open(out, label, &case.to_toml(), verbosity)?;
    p.say(&format!("dispmix run: {label} -> {}", out.display()));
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
    )?;
    Ok(p.finish(started.elapsed().as_secs_f64()))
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
