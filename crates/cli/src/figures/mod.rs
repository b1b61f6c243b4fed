//! PNG figures like the paper's, drawn with plotters and a font compiled into the binary (so no
//! system font is needed).

mod dem;
mod flow;
mod fpt;
mod pbe;
mod track;

use std::sync::Once;

pub use self::dem::{dem_figure_paths, dem_figures};
pub use self::flow::{flow_cdf, flow_maps};
pub use self::fpt::{fpt_figure, FrequencyCurve};
pub use self::pbe::pbe_figure;
pub use self::track::{stress_series_figure, trajectories_figure};

/// The font family name every figure uses.
pub(crate) const FONT: &str = "sans-serif";

/// Registers the bundled font once per process.
pub(crate) fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        use plotters::style::FontStyle;
        // Ubuntu Light ships with egui's default fonts (OFL / Ubuntu font licence).
        let bytes = epaint_default_fonts::UBUNTU_LIGHT;
        for style in [FontStyle::Normal, FontStyle::Bold] {
            plotters::style::register_font(FONT, style, bytes)
                .unwrap_or_else(|_| panic!("the bundled font is a valid TrueType font"));
        }
    });
}

/// Tick labels of a log axis: `1e3`, `2.5e-2`.
pub(crate) fn sci(v: &f64) -> String {
    format!("{v:e}")
}

/// The legend every figure uses: the series labels in a framed, translucent box.
pub(crate) fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    position: plotters::chart::SeriesLabelPosition,
) -> anyhow::Result<()>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::style::{Color, BLACK, WHITE};
    chart
        .configure_series_labels()
        .label_font((FONT, 18))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()?;
    Ok(())
}

/// A figure's pixel size.
pub(crate) const SIZE: (u32, u32) = (1500, 600);

/// Writes a PNG atomically: draws into `NAME.tmp.png`, then renames.
pub(crate) fn save_atomically(
    target: &std::path::Path,
    draw: impl FnOnce(&std::path::Path) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let stem = target.file_stem().unwrap_or_default().to_string_lossy();
    let tmp = target.with_file_name(format!("{stem}.tmp.png"));
    let result = draw(&tmp).and_then(|()| Ok(std::fs::rename(&tmp, target)?));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
