//! Figures: line charts and heat maps written as PNG and SVG.
//!
//! Why this module looks the way it does:
//! - the text font (Ubuntu Light, from `epaint_default_fonts`) is compiled into the
//!   binary and registered with plotters before anything is drawn, so a figure comes
//!   out the same on every machine, with or without system fonts or fontconfig;
//! - every figure is written twice from one stem: `stem.png` for a quick look and
//!   `stem.svg` for papers; the SVG carries the same font, embedded as a data URL
//!   (about 480 kB), so a viewer or a slide program draws its text as the PNG has it;
//! - data go in as plain vectors, independent of the rest of the crate; bad values never
//!   panic: NaN (and, on log axes, values <= 0) break a line or paint a cell grey, and an
//!   all-NaN or empty series or map is drawn as "(no data)" in the legend or caption.
//!
//! Entry points: [`line_panels`], [`line_panels_with`], [`maps`], [`maps_equal_aspect`]
//! and [`outcome_maps`].

mod heat;
mod lines;
mod outcomes;
#[cfg(test)]
mod tests;

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::engine::atomic;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use heat::{Curve, Map, maps, maps_equal_aspect};
pub use lines::{LineOptions, Panel, Series, line_panels, line_panels_with};
pub use outcomes::{Category, OutcomePanel, outcome_maps};

/// Figure width in pixels.
const WIDTH: u32 = 1000;
/// Height of one stacked panel in pixels.
const PANEL_HEIGHT: u32 = 300;
/// Height of the figure title strip in pixels.
const TITLE_HEIGHT: u32 = 44;
/// Width of the left label area (tick labels and the rotated y description).
const Y_LABEL_AREA: u32 = 85;
/// Font family name the bundled font is registered under (plotters' default family).
const FONT: &str = "sans-serif";

/// The family the SVGs name the embedded font by (with the generic family behind it).
const SVG_FONT: &str = "mesoshock-ubuntu-light";

/// `svg` (as plotters writes it) with the bundled font embedded in an `@font-face`
/// rule and its text set in it, so it renders as the PNG does on any machine.
fn embed_font(svg: &str) -> String {
    // The font's 480 kB of base64, encoded once per process.
    static STYLE: OnceLock<String> = OnceLock::new();
    let style = STYLE.get_or_init(|| {
        use base64::Engine as _;
        let font =
            base64::engine::general_purpose::STANDARD.encode(epaint_default_fonts::UBUNTU_LIGHT);
        format!(
            "<defs><style>@font-face{{font-family:\"{SVG_FONT}\";\
             src:url(data:font/ttf;base64,{font}) format(\"truetype\");}}</style></defs>"
        )
    });
    let body = svg.replace(
        &format!("font-family=\"{FONT}\""),
        &format!("font-family=\"{SVG_FONT}, {FONT}\""),
    );
    match body.find('>') {
        Some(end) => format!("{}\n{style}{}", &body[..=end], &body[end + 1..]),
        None => body,
    }
}

/// Registers the bundled font once per process; later calls return the first outcome.
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(
                FONT,
                FontStyle::Normal,
                epaint_default_fonts::UBUNTU_LIGHT,
            )
            .map_err(|_| "the bundled font could not be loaded".to_string())
        })
        .clone()
}

/// A figure that can draw itself onto any plotters backend.
trait Figure {
    /// Pixel size of the whole figure.
    fn size(&self) -> (u32, u32);
    /// Draws everything onto `root`; errors are plain text.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// `stem` with `.ext` appended (not replacing any dot already in the file name).
fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut name: OsString = stem.as_os_str().to_owned();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

/// Writes `figure` to `stem.png` and `stem.svg`; an error names the file concerned.
fn write_both(stem: &Path, figure: &impl Figure) -> Result<(), String> {
    let png = with_ext(stem, "png");
    ensure_font().map_err(|e| format!("{}: {e}", png.display()))?;
    if let Some(dir) = stem.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", png.display()))?;
    }
    let size = figure.size();
    // Each file whole or not at all; present() reports what dropping would swallow.
    atomic::replace_with(&png, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })?;
    let svg = with_ext(stem, "svg");
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        figure.draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    atomic::write(&svg, embed_font(&text))
}

/// Fills the background, writes the title and returns the area below it.
fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(text)?;
    let (top, rest) = root.split_vertically(TITLE_HEIGHT);
    top.draw_text(
        title,
        &(FONT, 26)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
        (WIDTH as i32 / 2, TITLE_HEIGHT as i32 / 2),
    )
    .map_err(text)?;
    Ok(rest)
}

/// Height of a panel's caption strip in pixels.
const CAPTION_HEIGHT: u32 = 26;

/// Writes `caption` over a panel whose plot takes the left `plot_width` pixels (the
/// rest is a colour bar or legend), centred over the plot area (left margin and label
/// area to the right margin); returns the area below the caption.
fn captioned<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    plot_width: u32,
) -> Result<DrawingArea<DB, Shift>, String> {
    let (top, body) = area.split_vertically(CAPTION_HEIGHT);
    let centre = (10 + Y_LABEL_AREA + plot_width - 20) as i32 / 2;
    top.draw_text(
        caption,
        &(FONT, 19)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center)),
        (centre, CAPTION_HEIGHT as i32 / 2),
    )
    .map_err(text)?;
    Ok(body)
}

/// Turns a plotters error into text.
fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// How the tick labels of one axis are written: exponent form on every tick when the
/// axis reaches below 0.01 or above 1e5 in magnitude (so one axis never mixes "8e-4" and
/// "0.001"), with as many digits as the tick spacing needs.
#[derive(Clone, Copy, Debug)]
struct Ticks {
    /// Exponent form.
    sci: bool,
    /// About a tenth of the axis span; NaN on a log axis (four significant digits then).
    step: f64,
}

impl Ticks {
    fn new(range: &std::ops::Range<f64>, log: bool) -> Ticks {
        let (lo, hi) = (range.start, range.end);
        let sci = if log {
            lo < 1e-2 || hi > 1e5
        } else {
            !(1e-2..1e5).contains(&lo.abs().max(hi.abs()))
        };
        let step = if log {
            f64::NAN
        } else {
            (hi - lo).abs() / 10.0
        };
        Ticks { sci, step }
    }

    /// The label for tick value `v`; values within rounding noise of zero read "0".
    fn label(&self, v: f64) -> String {
        if !v.is_finite() {
            return format!("{v}");
        }
        // Digits below this power of ten are noise for this axis.
        let last = if self.step > 0.0 {
            self.step.log10().floor() as i32 - 1
        } else {
            v.abs().log10().floor() as i32 - 3
        };
        if v == 0.0 || v.abs() < 10f64.powi(last) / 2.0 {
            return "0".into();
        }
        if self.sci {
            let exp = v.abs().log10().floor() as i32;
            let decimals = (exp - last).clamp(0, 6) as usize;
            let s = format!("{v:.decimals$e}");
            let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
            format!("{}e{exp}", trim_zeros(mantissa))
        } else {
            let decimals = (-last).clamp(0, 10) as usize;
            trim_zeros(&format!("{v:.decimals$}")).to_string()
        }
    }
}

/// Drops trailing zeros (and a trailing dot) after a decimal point.
fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Smallest and largest finite value; `None` when there is none.
pub fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Widens a zero-width range so that an axis or colour scale can be built on it.
fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if hi > lo {
        return (lo, hi);
    }
    let pad = if lo == 0.0 { 0.5 } else { lo.abs() * 0.05 };
    (lo - pad, hi + pad)
}
