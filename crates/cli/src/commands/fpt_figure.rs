//! `dispmix fpt-figure a.h5 b.h5 c.h5 [--label "n = 0.2" ...] --out fig10.png`: several breakup
//! frequency tables in one figure (the paper's Fig. 10 bottom, n = 0.2, 0.4, 0.8 overlaid).

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::error::InputError;
use crate::figures::{fpt_figure, FrequencyCurve};
use crate::store;

/// One table as drawn: critical stress, frequency and its band.
struct Table {
    label: String,
    stress: Vec<f64>,
    frequency: Vec<f64>,
    low: Vec<f64>,
    high: Vec<f64>,
}

fn read(path: &Path, label: String) -> Result<Table> {
    let (stress, frequency) = store::read_frequency_table(path)?;
    let file = store::open(path)?;
    let low = store::read_1d(&file, path, "fpt/frequency_low")?;
    let high = store::read_1d(&file, path, "fpt/frequency_high")?;
    if low.len() != stress.len() || high.len() != stress.len() {
        return Err(InputError::new(format!(
            "{}: the frequency band has another length than the critical stresses",
            path.display()
        ))
        .into());
    }
    Ok(Table {
        label,
        stress,
        frequency,
        low,
        high,
    })
}

/// Draws the tables of `files` (labelled by `labels`, or by their file names) into `out`.
pub fn fpt_figure_command(
    files: &[PathBuf],
    labels: &[String],
    out: &Path,
    quiet: bool,
) -> Result<()> {
    if !labels.is_empty() && labels.len() != files.len() {
        return Err(InputError::new(format!(
            "--label: give one per file ({} files, {} labels) or none",
            files.len(),
            labels.len()
        ))
        .into());
    }
    let tables = files
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let label = labels.get(i).cloned().unwrap_or_else(|| {
                p.file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            });
            read(p, label)
        })
        .collect::<Result<Vec<_>>>()?;
    let curves: Vec<FrequencyCurve> = tables
        .iter()
        .map(|t| FrequencyCurve {
            label: t.label.clone(),
            stress: &t.stress,
            frequency: &t.frequency,
            low: &t.low,
            high: &t.high,
        })
        .collect();
    fpt_figure(&curves, out)?;
    if !quiet {
        println!("wrote {}", out.display());
    }
    Ok(())
}
