//! The paper's Figs. 2-4: maps of velocity magnitude, pressure, stress and mixing index over the
//! section (cells as filled polygons at their pose, a colour bar each), and the volume-weighted
//! CDF of the stress for several fluids.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

use super::{draw_legend, ensure_font, save_atomically, sci, FONT};
use crate::store::flow::FlowFile;

/// Viridis-like colour map through five anchor colours, `t` in [0, 1].
fn colour(t: f64) -> RGBColor {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (ANCHORS.len() - 1) as f64;
    let i = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// One map: a per-cell field, its title and whether it is coloured on a log scale.
struct Map {
    title: String,
    values: Vec<f64>,
    log: bool,
}

/// Draws the four maps of stored step `step` of `file`.
pub fn flow_maps(file: &FlowFile, step: usize, target: &Path) -> Result<()> {
    let mesh = file.mesh();
    let angles = file.zone_angles(step);
    let vertices = mesh.posed_vertices(angles);
    let u = file.cell_field(step, "u")?;
    let v = file.cell_field(step, "v")?;
    let n = file.number("power_law_index").unwrap_or(f64::NAN);
    let t = file.times()[step];
    let maps = [
        Map {
            title: "velocity magnitude (m/s)".into(),
            values: u.iter().zip(&v).map(|(a, b)| a.hypot(*b)).collect(),
            log: false,
        },
        Map {
            title: "pressure (Pa)".into(),
            values: file.cell_field(step, "p")?,
            log: false,
        },
        Map {
            title: "shear stress mu*gdot (Pa, log scale)".into(),
            values: file.cell_field(step, "stress")?,
            log: true,
        },
        Map {
            title: "mixing index lambda".into(),
            values: file.cell_field(step, "lambda")?,
            log: false,
        },
    ];
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, -f64::INFINITY, f64::INFINITY, -f64::INFINITY);
    for p in &vertices {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    if !(x1 > x0 && y1 > y0) {
        return Err(anyhow!("the mesh has no extent to draw"));
    }
    let polygons: Vec<Vec<(f64, f64)>> = (0..mesh.n_cells())
        .map(|c| {
            mesh.cell(c)
                .iter()
                .map(|&i| (vertices[i][0], vertices[i][1]))
                .collect()
        })
        .collect();
    ensure_font();
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, (1800, 1100)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&format!("flow at t = {t:.4} s (n = {n})"), (FONT, 28))?;
        for (area, map) in root.split_evenly((2, 2)).iter().zip(&maps) {
            draw_map(area, map, &polygons, (x0, x1, y0, y1))?;
        }
        root.present()?;
        Ok(())
    })
}

fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    map: &Map,
    polygons: &[Vec<(f64, f64)>],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let scaled: Vec<f64> = if map.log {
        map.values.iter().map(|&s| s.max(1e-30).log10()).collect()
    } else {
        map.values.clone()
    };
    let finite = scaled.iter().copied().filter(|x| x.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, -f64::INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    };
    let (w, _) = area.dim_in_pixel();
    let (plot, bar) = area.split_horizontally(w.saturating_sub(130));
    // Keep the aspect ratio: pad the shorter range.
    let (pw, ph) = plot.dim_in_pixel();
    let (pw, ph) = (pw.saturating_sub(40) as f64, ph.saturating_sub(60) as f64);
    let (mut xr, mut yr) = ((x0, x1), (y0, y1));
    let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
    if sx > sy {
        let pad = 0.5 * (sx * ph - (y1 - y0));
        yr = (y0 - pad, y1 + pad);
    } else {
        let pad = 0.5 * (sy * pw - (x1 - x0));
        xr = (x0 - pad, x1 + pad);
    }
    let mut chart = ChartBuilder::on(&plot)
        .caption(&map.title, (FONT, 22))
        .margin(10)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    chart.draw_series(
        polygons
            .iter()
            .zip(&scaled)
            .map(|(poly, &x)| Polygon::new(poly.clone(), colour((x - lo) / (hi - lo)).filled())),
    )?;
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(30)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    let log = map.log;
    let fmt = move |y: &f64| {
        let v = if log { 10f64.powf(*y) } else { *y };
        if v == 0.0 {
            "0".to_string()
        } else if log || !(1e-2..1e4).contains(&v.abs()) {
            format!("{v:.2e}")
        } else {
            format!("{v:.3}")
        }
    };
    cb.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_label_formatter(&fmt)
        .label_style((FONT, 15))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    let k = 100;
    cb.draw_series((0..k).map(|i| {
        let a = lo + (hi - lo) * i as f64 / k as f64;
        let b = lo + (hi - lo) * (i + 1) as f64 / k as f64;
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            colour((i as f64 + 0.5) / k as f64).filled(),
        )
    }))?;
    Ok(())
}

/// The volume-weighted CDF of the stress of each file (the paper's Fig. 4), labelled by n.
pub fn flow_cdf(files: &[&FlowFile], target: &Path) -> Result<()> {
    let curves: Vec<(String, Vec<(f64, f64)>)> = files
        .iter()
        .map(|f| {
            let d = f.distributions()?;
            let n = f.number("power_law_index").unwrap_or(f64::NAN);
            let pts = d
                .stress
                .iter()
                .zip(&d.stress_cdf)
                .map(|(&s, &c)| (s, c))
                .collect();
            Ok((format!("n = {n} (mean lambda {:.3})", d.mean_lambda), pts))
        })
        .collect::<Result<_>>()?;
    // Show the stresses where some curve is between 0.1% and 99.9%.
    let mut lo = f64::INFINITY;
    let mut hi: f64 = 0.0;
    for (_, pts) in &curves {
        for &(s, c) in pts {
            if c > 1e-3 && c < 1.0 - 1e-3 {
                lo = lo.min(s);
                hi = hi.max(s);
            }
        }
    }
    if hi <= lo || !hi.is_finite() || !lo.is_finite() {
        lo = 1.0;
        hi = 1e8;
    }
    let (lo, hi) = (lo / 3.0, hi * 3.0);
    ensure_font();
    save_atomically(target, |tmp| {
        let root = BitMapBackend::new(tmp, (900, 650)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Cumulative distribution of the shear stress", (FONT, 26))
            .margin(15)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d((lo..hi).log_scale(), 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("shear stress mu*gdot (Pa)")
            .y_desc("volume fraction below")
            .x_label_formatter(&sci)
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 20))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let palette = [BLUE, RED, BLACK, RGBColor(0, 150, 0), MAGENTA];
        for ((label, pts), &color) in curves.iter().zip(palette.iter().cycle()) {
            let pts: Vec<(f64, f64)> = pts
                .iter()
                .copied()
                .filter(|&(s, _)| s >= lo && s <= hi)
                .collect();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(3)))?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 25, y)], color.stroke_width(3))
                });
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        root.present()?;
        Ok(())
    })
}
