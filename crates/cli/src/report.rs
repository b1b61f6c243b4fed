//! `dispmix report DIR`: the figures of a study beside the paper's reported values.
//!
//! Reads `DIR/summary.json` (written by `dispmix run`, see [`crate::pipeline`]) and the PNG
//! figures in `DIR/figures/`, and writes `DIR/report.md`: the stages with their times (beside the
//! compute costs the paper reports), a table of our key figures beside the paper's values
//! (physics.md section 7) wherever the paper gives one, every key figure, and every figure.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::error::InputError;
use crate::pipeline::{short_number, KeyFigure, Status, Summary};
use crate::store;

/// A value the paper reports, matched to our key figures by name.
struct PaperValue {
    /// Key-figure name pattern: a segment ending in `*` matches any segment with that prefix.
    pattern: &'static str,
    /// What it is.
    quantity: &'static str,
    /// The paper's value, as the paper states it.
    paper: &'static str,
}

/// The paper's reported values (Frungieri et al. 2022; physics.md section 7).
const PAPER: &[PaperValue] = &[
    PaperValue {
        pattern: "flow/n=0.8/mean_lambda",
        quantity: "mean mixing index, n = 0.8",
        paper: "0.56",
    },
    PaperValue {
        pattern: "flow/n=0.4/mean_lambda",
        quantity: "mean mixing index, n = 0.4",
        paper: "0.50",
    },
    PaperValue {
        pattern: "flow/n=0.2/mean_lambda",
        quantity: "mean mixing index, n = 0.2",
        paper: "0.41",
    },
    PaperValue {
        pattern: "flow/n=0.8/max_stress",
        quantity: "maximum shear stress, n = 0.8",
        paper: "~10 MPa, in the tip gap",
    },
    PaperValue {
        pattern: "flow/n=0.2/max_stress",
        quantity: "maximum shear stress, n = 0.2",
        paper: "~1 MPa, in the tip gap",
    },
    PaperValue {
        pattern: "dem/A_H=*/exponent",
        quantity: "exponent q of sigma_cr = C (Rg/a)^q",
        paper: "between -0.75 and -1.0",
    },
    PaperValue {
        pattern: "dem/collapse/exponent",
        quantity: "exponent of the Fr collapse",
        paper: "one curve for all A_H (exponent -0.75 ... -1.0)",
    },
    PaperValue {
        pattern: "dem/first/largest_over_0.8",
        quantity: "share of first breakups whose largest fragment keeps > 80% of the mass",
        paper: "~80% of cases (largest keeps ~90%)",
    },
    PaperValue {
        pattern: "dem/final/mean_fragments",
        quantity: "mean number of fragments at equilibrium",
        paper: "2 to 6",
    },
    PaperValue {
        pattern: "dem/final/largest_0.4_0.6",
        quantity: "share of runs whose largest final fragment is 40-60% of the parent",
        paper: "~40% of cases",
    },
    PaperValue {
        pattern: "pbe/A_H=*/fine_mass_fraction",
        quantity: "mass fraction in p < 4 at the end",
        paper: "the asymptote is mostly p < 4 (near 1)",
    },
];

/// Compute costs the paper reports (physics.md section 8), per stage.
const PAPER_COSTS: &[(&str, &str)] = &[
    (
        "flow",
        "Fluent, 4 cores, 183,680 cells: 9.2 s per time step",
    ),
    (
        "track",
        "Fortran, 8 MPI processes, 1900 tracers: 2.9 s per time step",
    ),
    ("dem", "one core, N = 48: 9.8 ms per time step, ~N^2"),
    ("pbe", "lsode: a few seconds"),
];

/// Captions of the figures the stages write, by file name prefix.
const CAPTIONS: &[(&str, &str)] = &[
    (
        "fig2",
        "Velocity and pressure over the mixer section (paper Fig. 2)",
    ),
    (
        "fig3",
        "Shear stress and mixing index over the mixer section (paper Fig. 3)",
    ),
    (
        "fig4",
        "Cumulative distribution of the shear stress for n = 0.2, 0.4, 0.8 (paper Fig. 4)",
    ),
    (
        "fig7",
        "Critical stress against Rg/a per Hamaker constant, power-law fits (paper Fig. 7)",
    ),
    (
        "fig8",
        "Collapse of Fr = sigma_cr / (A_H/a^3) (paper Fig. 8)",
    ),
    (
        "fig9",
        "Fragment-size distributions, first breakup and equilibrium (paper Fig. 9)",
    ),
    (
        "fig10_top",
        "Stress history of one tracer with a critical stress (paper Fig. 10, top)",
    ),
    (
        "fig10",
        "Breakup frequency against critical stress (paper Fig. 10, bottom)",
    ),
    (
        "fig11",
        "Population balance: number concentrations in time (paper Fig. 11)",
    ),
    ("trajectories", "Sample tracer trajectories"),
];

fn matches(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<&str>, Vec<&str>) = (pattern.split('/').collect(), name.split('/').collect());
    p.len() == n.len()
        && p.iter().zip(&n).all(|(a, b)| match a.strip_suffix('*') {
            Some(prefix) => b.starts_with(prefix),
            None => a == b,
        })
}

fn caption(file: &str) -> &'static str {
    CAPTIONS
        .iter()
        .filter(|(prefix, _)| file.starts_with(prefix))
        .max_by_key(|(prefix, _)| prefix.len())
        .map_or("", |(_, c)| c)
}

/// Writes `dir/report.md` for the study in `dir` and returns its path.
pub fn write_report(dir: &Path) -> Result<PathBuf> {
    if !dir.join("summary.json").exists() {
        return Err(InputError::new(format!(
            "{} has no summary.json: run `dispmix run --out {}` first",
            dir.display(),
            dir.display()
        ))
        .into());
    }
    let summary = Summary::load(dir)?;
    let text = render(&summary, &figure_files(dir)?);
    let path = dir.join("report.md");
    store::write_text_atomically(&path, &text)?;
    Ok(path)
}

/// The PNG files under `dir/figures`, relative to `dir`, sorted.
fn figure_files(dir: &Path) -> Result<Vec<String>> {
    let folder = dir.join("figures");
    let mut files = Vec::new();
    if folder.is_dir() {
        for entry in std::fs::read_dir(&folder)
            .with_context(|| format!("cannot list {}", folder.display()))?
        {
            let name = entry?.file_name().to_string_lossy().into_owned();
            if name.ends_with(".png") {
                files.push(format!("figures/{name}"));
            }
        }
    }
    files.sort();
    Ok(files)
}

fn render(summary: &Summary, figures: &[String]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# dispmix report\n");
    let _ = writeln!(
        md,
        "Case: {}. dispmix {}, run started {}.\n",
        summary.case, summary.version, summary.started
    );
    let _ = writeln!(md, "## Stages\n");
    let _ = writeln!(
        md,
        "| stage | status | time (s) | threads | the paper's cost |\n|---|---|---|---|---|"
    );
    for r in &summary.stages {
        let paper = PAPER_COSTS
            .iter()
            .find(|(s, _)| Some(*s) == r.stage.split(' ').next())
            .map_or("", |(_, c)| c);
        let status = match r.status {
            Status::Computed => "computed",
            Status::Cached => "cached (time of the run that computed it)",
        };
        let _ = writeln!(
            md,
            "| {} | {status} | {:.2} | {} | {paper} |",
            r.stage, r.seconds, r.threads
        );
    }
    let all: Vec<&KeyFigure> = summary.stages.iter().flat_map(|r| &r.figures).collect();
    let _ = writeln!(md, "\n## Beside the paper\n");
    let _ = writeln!(
        md,
        "| quantity | key | dispmix | paper |\n|---|---|---|---|"
    );
    let mut compared = 0;
    for pv in PAPER {
        for f in all.iter().filter(|f| matches(pv.pattern, &f.name)) {
            compared += 1;
            let _ = writeln!(
                md,
                "| {} | `{}` | {} {} | {} |",
                pv.quantity,
                f.name,
                short_number(f.value),
                f.unit,
                pv.paper
            );
        }
    }
    if compared == 0 {
        let _ = writeln!(
            md,
            "| (no stage of this run reports a value the paper gives) | | | |"
        );
    }
    let _ = writeln!(md, "\n## Figures\n");
    for file in figures {
        let name = Path::new(file)
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        let c = caption(&name);
        let _ = writeln!(md, "### {name}\n\n{c}\n\n![{c}]({file})\n");
    }
    if figures.is_empty() {
        let _ = writeln!(md, "(no figures in figures/)\n");
    }
    let _ = writeln!(md, "## Every key figure\n");
    let _ = writeln!(md, "| key | value | unit |\n|---|---|---|");
    for f in &all {
        let _ = writeln!(md, "| `{}` | {:.6e} | {} |", f.name, f.value, f.unit);
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::StageRecord;

    #[test]
    fn patterns_match_whole_segments() {
        assert!(matches("dem/A_H=*/exponent", "dem/A_H=9.66e-20/exponent"));
        assert!(!matches(
            "dem/A_H=*/exponent",
            "dem/A_H=9.66e-20/exponent/low"
        ));
        assert!(!matches("flow/n=0.8/mean_lambda", "flow/n=0.4/mean_lambda"));
        assert!(!matches("dem/A_H=*/exponent", "dem/C=1/exponent"));
    }

    #[test]
    fn report_puts_our_values_beside_the_papers() {
        let summary = Summary {
            version: "0".into(),
            case: "test".into(),
            started: "now".into(),
            stages: vec![StageRecord {
                stage: "flow".into(),
                status: Status::Computed,
                seconds: 1.5,
                threads: 2,
                fingerprint: "f".into(),
                outputs: vec![],
                figures: vec![KeyFigure::new("flow/n=0.8/mean_lambda", 0.552, "")],
            }],
        };
        let md = render(&summary, &["figures/fig11_pbe.png".into()]);
        assert!(md.contains(
            "| mean mixing index, n = 0.8 | `flow/n=0.8/mean_lambda` | 0.5520  | 0.56 |"
        ));
        assert!(md.contains("9.2 s per time step"));
        assert!(md.contains("![Population balance"));
    }
}
