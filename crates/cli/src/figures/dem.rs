//! The paper's Figs. 7-9 from a DEM campaign: critical stress against Rg/a per Hamaker constant
//! with the power-law fits (Fig. 7), the collapse of Fr = sigma_cr a^3 / A_H (Fig. 8), and the
//! PDF of the largest fragment after the first breakup and at equilibrium (Fig. 9).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use sd::analysis::{FragmentPdf, PowerLawFit};

use super::{draw_legend, ensure_font, save_atomically, sci, FONT, SIZE};
use crate::stages::dem::{DemAnalysis, RunRecord};

const PALETTE: [RGBColor; 5] = [BLUE, RED, BLACK, RGBColor(0, 150, 0), MAGENTA];

/// The three figures' paths for an output `out` (`NAME.h5` -> `NAME_fig7.png` ...).
pub fn dem_figure_paths(out: &Path) -> [PathBuf; 3] {
    let stem = out.file_stem().unwrap_or_default().to_string_lossy();
    ["fig7", "fig8", "fig9"].map(|f| out.with_file_name(format!("{stem}_{f}.png")))
}

/// Draws Figs. 7, 8 and 9 of a campaign into `paths` (see [`dem_figure_paths`]).
pub fn dem_figures(runs: &[RunRecord], analysis: &DemAnalysis, paths: &[PathBuf; 3]) -> Result<()> {
    ensure_font();
    let scale = analysis.radius.powi(3);
    let mut fig7 = Vec::new();
    let mut fig8 = Vec::new();
    for h in &analysis.per_hamaker {
        let points: Vec<(f64, f64)> = runs
            .iter()
            .filter(|r| r.spec.hamaker == h.hamaker)
            .filter_map(|r| r.result.critical_stress.map(|s| (r.rg_over_a, s)))
            .collect();
        let label = format!("A_H = {:.3e} J", h.hamaker);
        fig8.push(Series {
            label: label.clone(),
            points: points
                .iter()
                .map(|&(x, s)| (x, s * scale / h.hamaker))
                .collect(),
            fit: None,
        });
        fig7.push(Series {
            label,
            points,
            fit: h.fit.clone(),
        });
    }
    if let Some(c) = &analysis.collapse {
        fig8.push(Series {
            label: format!(
                "fit Fr = {:.3e} (Rg/a)^{:.3}, p = {}",
                c.pooled.prefactor,
                c.pooled.exponent,
                c.p_value.map_or("-".into(), |p| format!("{p:.2}"))
            ),
            points: Vec::new(),
            fit: Some(c.pooled.clone()),
        });
    }
    log_log(
        &fig7,
        "Critical stress against size (Fig. 7)",
        "critical stress sigma_cr (Pa)",
        &paths[0],
    )?;
    log_log(
        &fig8,
        "Fr = sigma_cr a^3 / A_H against size (Fig. 8)",
        "Fr = sigma_cr / (A_H / a^3)",
        &paths[1],
    )?;
    fragment_pdfs(
        analysis.pdf_first.as_ref(),
        analysis.pdf_final.as_ref(),
        &paths[2],
    )
}

/// Points and an optional fitted line.
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
    fit: Option<PowerLawFit>,
}

/// The range of positive values, widened by the factor `pad` on each side and out to whole
/// decades (log axes).
fn log_range(values: impl Iterator<Item = f64>, pad: f64, fallback: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return fallback;
    }
    // Whole decades: a log axis gets its tick labels at powers of ten only.
    let (lo, hi) = (lo / pad, hi * pad);
    (
        10f64.powf(lo.log10().floor()),
        10f64.powf(hi.log10().ceil().max(lo.log10().floor() + 1.0)),
    )
}

fn log_log(series: &[Series], title: &str, y_desc: &str, target: &Path) -> Result<()> {
    let (x_lo, x_hi) = log_range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
        1.15,
        (1.0, 20.0),
    );
    let (y_lo, y_hi) = log_range(
        series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
        1.5,
        (1.0, 1e6),
    );
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, (900, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, (FONT, 26))
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(85)
            .build_cartesian_2d((x_lo..x_hi).log_scale(), (y_lo..y_hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("radius of gyration Rg/a")
            .y_desc(y_desc)
            .x_labels(12)
            .x_label_formatter(&|v| format!("{v:.1}"))
            .y_label_formatter(&sci)
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 20))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for (s, &color) in series.iter().zip(PALETTE.iter().cycle()) {
            if !s.points.is_empty() {
                chart
                    .draw_series(s.points.iter().map(|&p| Circle::new(p, 5, color.filled())))?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 12, y), 5, color.filled()));
            }
            if let Some(fit) = &s.fit {
                let line: Vec<(f64, f64)> = (0..=50)
                    .map(|k| {
                        let x = x_lo * (x_hi / x_lo).powf(k as f64 / 50.0);
                        (x, fit.eval(x))
                    })
                    // Outside the y range plotters would draw it along the frame.
                    .filter(|&(_, y)| y >= y_lo && y <= y_hi)
                    .collect();
                let drawn = chart.draw_series(LineSeries::new(line, color.stroke_width(2)))?;
                if s.points.is_empty() {
                    drawn.label(s.label.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 25, y)], color.stroke_width(2))
                    });
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present()?;
        Ok(())
    })
}

fn fragment_pdfs(
    first: Option<&FragmentPdf>,
    last: Option<&FragmentPdf>,
    target: &Path,
) -> Result<()> {
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let (left, right) = root.split_horizontally(SIZE.0 / 2);
        for (area, pdf, title) in [
            (&left, first, "After the first breakup"),
            (&right, last, "At equilibrium"),
        ] {
            let runs = pdf.map_or(0, |p| p.runs);
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{title} ({runs} runs)"), (FONT, 26))
                .margin(15)
                .x_label_area_size(55)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..1.0, 0.0..1.05)?;
            chart
                .configure_mesh()
                .x_desc("largest fragment max(P_frag) / P_parent")
                .y_desc("fraction of runs")
                .label_style((FONT, 18))
                .axis_desc_style((FONT, 20))
                .draw()
                .map_err(|e| anyhow!("{e}"))?;
            if let Some(p) = pdf {
                chart.draw_series((0..p.fraction.len()).map(|k| {
                    Rectangle::new(
                        [
                            (p.edges[k] + 0.01, 0.0),
                            (p.edges[k + 1] - 0.01, p.fraction[k]),
                        ],
                        BLUE.mix(0.6).filled(),
                    )
                }))?;
            }
        }
        root.present()?;
        Ok(())
    })
}
