//! Tracking figures: sample trajectories over the walls, and one tracer's stress history with a
//! critical-stress line (the paper's Fig. 10, top).

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

use super::{draw_legend, ensure_font, save_atomically, sci, FONT};

/// Draws the first `count` trajectories (`position[(i * S + n) * 2 + d]`, `samples` = S) over
/// the wall polylines `walls`, with equal scales on both axes.
pub fn trajectories_figure(
    walls: &[Vec<[f64; 2]>],
    position: &[f64],
    samples: usize,
    count: usize,
    target: &Path,
) -> Result<()> {
    let pts = walls.iter().flatten().copied();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pts.chain(position.chunks_exact(2).map(|c| [c[0], c[1]])) {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    if !(lo[0] < hi[0] && lo[1] < hi[1]) {
        return Err(anyhow!("nothing to draw"));
    }
    let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
    let width = 1200u32;
    let height = ((width as f64 - 120.0) * h / w) as u32 + 140;
    ensure_font();
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, (width, height)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Tracer trajectories", (FONT, 26))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for wall in walls {
            chart.draw_series(LineSeries::new(
                wall.iter().map(|p| (p[0], p[1])),
                BLACK.stroke_width(2),
            ))?;
        }
        let tracers = position.len() / (2 * samples.max(1));
        let palette = [
            BLUE,
            RED,
            RGBColor(0, 150, 0),
            MAGENTA,
            CYAN,
            RGBColor(230, 140, 0),
        ];
        for (i, &color) in (0..tracers.min(count)).zip(palette.iter().cycle()) {
            let path = &position[i * samples * 2..(i + 1) * samples * 2];
            chart.draw_series(LineSeries::new(
                path.chunks_exact(2).map(|c| (c[0], c[1])),
                color.stroke_width(1),
            ))?;
            chart.draw_series(std::iter::once(Circle::new(
                (path[0], path[1]),
                4,
                color.filled(),
            )))?;
        }
        root.present()?;
        Ok(())
    })
}

/// One tracer's stress history `stress` at times `time` (log stress axis) with the critical
/// stress `threshold` as a dashed line.
pub fn stress_series_figure(
    time: &[f64],
    stress: &[f64],
    threshold: f64,
    tracer: usize,
    target: &Path,
) -> Result<()> {
    let positive: Vec<f64> = stress.iter().copied().filter(|&s| s > 0.0).collect();
    if positive.is_empty() || time.len() != stress.len() || time.len() < 2 {
        return Err(anyhow!("no positive stress to plot"));
    }
    let (s_lo, s_hi) = positive
        .iter()
        .chain(std::iter::once(&threshold))
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let (t0, t1) = (time[0], time[time.len() - 1]);
    ensure_font();
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, (1200, 500)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("Stress felt by tracer {tracer}"), (FONT, 26))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(t0..t1, (decade_below(s_lo)..decade_above(s_hi)).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("mu*gdot (Pa)")
            .y_label_formatter(&sci)
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(LineSeries::new(
                time.iter()
                    .zip(stress)
                    .filter(|(_, &s)| s > 0.0)
                    .map(|(&t, &s)| (t, s)),
                BLUE.stroke_width(2),
            ))?
            .label("stress")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 25, y)], BLUE.stroke_width(2)));
        let dashes = 60;
        chart
            .draw_series((0..dashes).map(|k| {
                let a = t0 + (t1 - t0) * k as f64 / dashes as f64;
                let b = a + 0.5 * (t1 - t0) / dashes as f64;
                PathElement::new(vec![(a, threshold), (b, threshold)], RED.stroke_width(2))
            }))?
            .label(format!("critical stress {threshold:.3e} Pa"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 25, y)], RED.stroke_width(2)));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        root.present()?;
        Ok(())
    })
}

/// The power of ten at or below `v` (so a log axis has at least one labelled decade).
fn decade_below(v: f64) -> f64 {
    10f64.powf(v.log10().floor())
}

/// The power of ten above `v`.
fn decade_above(v: f64) -> f64 {
    10f64.powf(v.log10().floor() + 1.0)
}
