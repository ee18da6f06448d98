//! Line charts: vertically stacked panels sharing one x axis.

use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::{
    FONT, Figure, PANEL_HEIGHT, TITLE_HEIGHT, Ticks, WIDTH, Y_LABEL_AREA, finite_range, text,
    titled,
};

/// One named line: point `i` is `(x[i], y[i])`; both vectors must have the same length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates; NaN leaves a gap in the line.
    pub y: Vec<f64>,
    /// Points that are only lower bounds (a relaxation length whose zone still fills
    /// the shocked region), drawn as open circles; empty when none is.
    pub lower_bounds: Vec<bool>,
    /// Its colour (r, g, b), where the line stands for something that keeps one colour
    /// across panels and figures (a phase); none takes the next of the panel's cycle.
    pub colour: Option<(u8, u8, u8)>,
}

/// One panel of a line figure: its own y axis and legend, the figure's x axis.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    /// Y axis description.
    pub y_label: String,
    /// Lines drawn in this panel, each in its own colour.
    pub series: Vec<Series>,
    /// Logarithmic y axis; values <= 0 are skipped like NaN.
    pub log_y: bool,
}

/// Options for a whole line figure; the default is linear x without markers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LineOptions {
    /// Logarithmic x axis (all panels); values <= 0 are skipped like NaN.
    pub log_x: bool,
    /// A dot on every point, for sweeps with few points.
    pub markers: bool,
    /// The x values are categories (a seed), not a quantity: each distinct value gets
    /// one evenly spaced, labelled place, and points are dots, not joined by lines.
    pub categorical: bool,
}

/// Series colours in order (matplotlib's "tab10"), repeated past ten series.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Writes `stem.png` and `stem.svg`: `panels` stacked top to bottom over a shared,
/// linear x axis labelled `x_label` under the bottom panel. Same as [`line_panels_with`]
/// with [`LineOptions::default`].
pub fn line_panels(
    stem: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
) -> Result<(), String> {
    line_panels_with(stem, title, x_label, panels, LineOptions::default())
}

/// Writes `stem.png` and `stem.svg` like [`line_panels`], with `options` choosing a log
/// x axis (e.g. error against cost, with `log_y` panels) and point markers.
///
/// Errors: no panels, a series whose `x` and `y` lengths differ, or a file that cannot
/// be written; the message names the file.
pub fn line_panels_with(
    stem: &Path,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    options: LineOptions,
) -> Result<(), String> {
    let fail = |msg: String| format!("{}.png/.svg: {msg}", stem.display());
    if panels.is_empty() {
        return Err(fail("no panels to draw".into()));
    }
    for (i, panel) in panels.iter().enumerate() {
        for s in &panel.series {
            if s.x.len() != s.y.len() {
                return Err(fail(format!(
                    "panel {i} ({}), series '{}': {} x values but {} y values",
                    panel.y_label,
                    s.label,
                    s.x.len(),
                    s.y.len()
                )));
            }
        }
    }
    if options.categorical {
        let (places, categories) = categorical(panels);
        let figure = LineFigure {
            title,
            x_label,
            panels: &places,
            options: LineOptions {
                log_x: false,
                markers: true,
                ..options
            },
            categories: Some(categories),
        };
        return super::write_both(stem, &figure);
    }
    let figure = LineFigure {
        title,
        x_label,
        panels,
        options,
        categories: None,
    };
    super::write_both(stem, &figure)
}

/// `panels` with every x replaced by its place among the distinct finite x values
/// (0, 1, ...), and those values in order.
fn categorical(panels: &[Panel]) -> (Vec<Panel>, Vec<f64>) {
    let mut values: Vec<f64> = panels
        .iter()
        .flat_map(|p| p.series.iter().flat_map(|s| s.x.iter().copied()))
        .filter(|x| x.is_finite())
        .collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    let place = |x: f64| {
        values
            .iter()
            .position(|&v| v == x)
            .map_or(f64::NAN, |k| k as f64)
    };
    let panels = panels
        .iter()
        .map(|p| Panel {
            series: p
                .series
                .iter()
                .map(|s| Series {
                    x: s.x.iter().map(|&x| place(x)).collect(),
                    ..s.clone()
                })
                .collect(),
            ..p.clone()
        })
        .collect();
    (panels, values)
}

/// Everything [`line_panels_with`] draws.
struct LineFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    panels: &'a [Panel],
    options: LineOptions,
    /// For a categorical x axis, the value at each place 0, 1, ...
    categories: Option<Vec<f64>>,
}

impl Figure for LineFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (
            WIDTH,
            TITLE_HEIGHT + PANEL_HEIGHT * self.panels.len() as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = titled(root, self.title)?;
        let parts = area.split_evenly((self.panels.len(), 1));
        let log_x = self.options.log_x;
        // Over the points that are drawn: a window scene's profiles are NaN outside
        // the window, and its virtual box may be a hundred times longer.
        let all_x = self.panels.iter().flat_map(|p| {
            p.series.iter().flat_map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(_, y)| y.is_finite())
                    .map(|(&x, _)| x)
            })
        });
        // Markers at the ends would sit on the frame: pad the axis then.
        let x = match &self.categories {
            Some(c) => -0.5..(c.len().max(1) as f64 - 0.5),
            None => axis_range(all_x, log_x, self.options.markers && !log_x),
        };
        for (i, (panel, part)) in self.panels.iter().zip(&parts).enumerate() {
            let x_label = (i + 1 == self.panels.len()).then_some(self.x_label);
            let all_y = panel.series.iter().flat_map(|s| s.y.iter().copied());
            let y = legend_headroom(axis_range(all_y, panel.log_y, true), panel);
            let draw = PanelDraw {
                panel,
                x_label,
                options: self.options,
                ranges: (x.clone(), y.clone()),
                categories: self.categories.as_deref(),
            };
            match (log_x, panel.log_y) {
                (false, false) => draw.on(part, x.clone(), y),
                (false, true) => draw.on(part, x.clone(), y.log_scale()),
                (true, false) => draw.on(part, x.clone().log_scale(), y),
                (true, true) => draw.on(part, x.clone().log_scale(), y.log_scale()),
            }?;
        }
        root.present().map_err(text)
    }
}

/// A linear y range with room above the data for the legend in the upper right
/// corner, a tenth of the range per entry, so it does not hide the top points (a
/// study plot has one entry per threshold and case). A log axis is left as it is.
fn legend_headroom(y: Range<f64>, panel: &Panel) -> Range<f64> {
    if panel.log_y {
        return y;
    }
    // Every series has a legend entry (an empty one says "no data").
    let span = y.end - y.start;
    y.start..y.end + 0.1 * panel.series.len() as f64 * span
}

/// The font size (px) of a y axis description: 18, or smaller so that a long one (a
/// convergence panel's "suspension metal pressure (vs finest)") stays within its
/// panel's height of `height` px rather than running into the next panel (about 0.45
/// em a character in the bundled font).
fn desc_size_to_fit(label: &str, height: u32) -> u32 {
    let chars = label.chars().count().max(1) as f64;
    ((height as f64 / (0.45 * chars)).floor() as u32).clamp(11, 18)
}

/// One panel to draw, whatever its axis types.
struct PanelDraw<'a> {
    panel: &'a Panel,
    /// X axis description, given to the bottom panel only.
    x_label: Option<&'a str>,
    options: LineOptions,
    /// The x and y axis ranges, in data units (the tick labels' formats and the
    /// legend's corner follow from them).
    ranges: (Range<f64>, Range<f64>),
    /// A categorical x axis' values, by place.
    categories: Option<&'a [f64]>,
}

impl PanelDraw<'_> {
    fn on<DB, X, Y>(&self, area: &DrawingArea<DB, Shift>, x: X, y: Y) -> Result<(), String>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(area)
            .margin_left(10)
            .margin_right(30)
            .margin_top(12)
            .margin_bottom(6)
            .x_label_area_size(if self.x_label.is_some() { 62 } else { 32 })
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x, y)
            .map_err(text)?;
        let (log_x, log_y) = (self.options.log_x, self.panel.log_y);
        let ticks = (
            Ticks::new(&self.ranges.0, log_x),
            Ticks::new(&self.ranges.1, log_y),
        );
        // A categorical axis labels each place with its value, and nothing between.
        let x_tick = |v: &f64| match self.categories {
            Some(c) => {
                let k = v.round();
                if (v - k).abs() < 1e-9 && k >= 0.0 && (k as usize) < c.len() {
                    format!("{}", c[k as usize])
                } else {
                    String::new()
                }
            }
            None => ticks.0.label(*v),
        };
        let y_tick = |v: &f64| ticks.1.label(*v);
        let desc_size =
            desc_size_to_fit(&self.panel.y_label, chart.plotting_area().dim_in_pixel().1);
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, desc_size))
            .light_line_style(BLACK.mix(0.04))
            .y_desc(&self.panel.y_label);
        if let Some(label) = self.x_label {
            mesh.x_desc(label);
        }
        mesh.draw().map_err(text)?;

        for (k, series) in self.panel.series.iter().enumerate() {
            let colour = series
                .colour
                .map_or(COLOURS[k % COLOURS.len()], |(r, g, b)| RGBColor(r, g, b));
            let line = colour.stroke_width(2);
            let runs = runs(series, log_x, log_y);
            let label = if runs.is_empty() {
                format!("{} (no data)", series.label)
            } else {
                series.label.clone()
            };
            let dot = if self.options.markers { 4 } else { 0 };
            // Categories' dots are not joined, so their legend has no line either.
            let swatch = if self.categories.is_none() {
                vec![(0, 0), (24, 0)]
            } else {
                vec![]
            };
            // An empty series carries the legend entry; the runs are drawn without one.
            chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(text)?
                .label(label)
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(swatch.clone(), line)
                        + Circle::new((12, 0), dot, colour.filled())
                });
            for run in &runs {
                if run.len() > 1 && self.categories.is_none() {
                    chart
                        .draw_series(LineSeries::new(run.iter().copied(), line))
                        .map_err(text)?;
                }
                // A lone point between gaps would be invisible without its dot.
                if self.options.markers || run.len() == 1 {
                    chart
                        .draw_series(run.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                        .map_err(text)?;
                }
            }
            let bounds: Vec<(f64, f64)> = (0..series.x.len())
                .filter(|&i| series.lower_bounds.get(i) == Some(&true))
                .map(|i| (series.x[i], series.y[i]))
                .filter(|&(x, y)| drawable(x, log_x) && drawable(y, log_y))
                .collect();
            for &p in &bounds {
                chart
                    .draw_series([
                        Circle::new(p, 6, WHITE.filled()),
                        Circle::new(p, 6, colour.stroke_width(2)),
                    ])
                    .map_err(text)?;
            }
        }
        if !self.panel.series.is_empty() {
            let corner = legend_corner(
                self.panel,
                &self.ranges,
                (log_x, log_y),
                chart.plotting_area().dim_in_pixel(),
            );
            chart
                .configure_series_labels()
                .position(corner.position())
                .margin(10)
                .label_font((FONT, 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .draw()
                .map_err(text)?;
        }
        Ok(())
    }
}

/// A corner of the plotting area for the legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Corner {
    UpperRight,
    LowerLeft,
    UpperLeft,
    LowerRight,
}

impl Corner {
    /// Every corner, in order of preference when several are equally clear: upper
    /// right first (linear panels leave room for it there), then lower left, which an
    /// error falling with cost leaves empty.
    const ALL: [Corner; 4] = [
        Corner::UpperRight,
        Corner::LowerLeft,
        Corner::UpperLeft,
        Corner::LowerRight,
    ];

    fn position(self) -> SeriesLabelPosition {
        match self {
            Corner::UpperRight => SeriesLabelPosition::UpperRight,
            Corner::LowerLeft => SeriesLabelPosition::LowerLeft,
            Corner::UpperLeft => SeriesLabelPosition::UpperLeft,
            Corner::LowerRight => SeriesLabelPosition::LowerRight,
        }
    }

    /// Whether (fx, fy), fractions of the plotting area from its lower left, lies in a
    /// box `w` x `h` (fractions too) in this corner.
    fn holds(self, (fx, fy): (f64, f64), (w, h): (f64, f64)) -> bool {
        let right = matches!(self, Corner::UpperRight | Corner::LowerRight);
        let upper = matches!(self, Corner::UpperRight | Corner::UpperLeft);
        let in_x = if right { fx >= 1.0 - w } else { fx <= w };
        let in_y = if upper { fy >= 1.0 - h } else { fy <= h };
        in_x && in_y
    }
}

/// The corner where the legend hides the least of the panel's lines: each line is
/// sampled at its points and along its segments, and the legend's box estimated from
/// its entries (about 20 px a row, 7.5 px a character of the 15 px font, its margin of
/// 10 px) in a plotting area of `(width, height)` px.
fn legend_corner(
    panel: &Panel,
    (x, y): &(Range<f64>, Range<f64>),
    (log_x, log_y): (bool, bool),
    (width, height): (u32, u32),
) -> Corner {
    let chars = panel
        .series
        .iter()
        .map(|s| s.label.chars().count() + 10)
        .max()
        .unwrap_or(0);
    let w = (10.0 + 24.0 + 10.0 + 7.5 * chars as f64 + 10.0) / width.max(1) as f64;
    let h = (10.0 + 20.0 * panel.series.len() as f64 + 10.0) / height.max(1) as f64;
    let along = |v: f64, r: &Range<f64>, log: bool| {
        if log {
            (v.log10() - r.start.log10()) / (r.end.log10() - r.start.log10())
        } else {
            (v - r.start) / (r.end - r.start)
        }
    };
    let mut samples = vec![];
    for series in &panel.series {
        for run in runs(series, log_x, log_y) {
            let run: Vec<(f64, f64)> = run
                .iter()
                .map(|&(px, py)| (along(px, x, log_x), along(py, y, log_y)))
                .collect();
            samples.extend(&run);
            for pair in run.windows(2) {
                let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
                samples.extend((1..8).map(|k| {
                    let t = k as f64 / 8.0;
                    (x0 + t * (x1 - x0), y0 + t * (y1 - y0))
                }));
            }
        }
    }
    Corner::ALL
        .into_iter()
        .min_by_key(|c| samples.iter().filter(|&&p| c.holds(p, (w, h))).count())
        .unwrap_or(Corner::UpperRight)
}

/// Whether `v` can be drawn: finite, and positive on a log axis.
fn drawable(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// The drawable stretches of a series: consecutive points that are finite (and positive
/// on a log axis); anything else breaks the line.
fn runs(series: &Series, log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![];
    let mut run = vec![];
    for (&x, &y) in series.x.iter().zip(&series.y) {
        if drawable(x, log_x) && drawable(y, log_y) {
            run.push((x, y));
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// The axis range covering the drawable `values`: on a log axis whole decades, on a
/// linear one the finite range, padded by 5% when `pad`; a default when nothing is drawable.
fn axis_range(values: impl Iterator<Item = f64>, log: bool, pad: bool) -> Range<f64> {
    if log {
        let Some((lo, hi)) = finite_range(values.filter(|&v| v > 0.0)) else {
            return 1.0..10.0;
        };
        let lo = 10f64.powf(lo.log10().floor()).max(f64::MIN_POSITIVE);
        let hi = 10f64.powf(hi.log10().ceil()).max(lo * 10.0).min(f64::MAX);
        // Nudged outwards so that rounding cannot drop the end decades' ticks.
        return lo * (1.0 - 1e-9)..(hi * (1.0 + 1e-9)).min(f64::MAX);
    }
    let Some((lo, hi)) = finite_range(values) else {
        return 0.0..1.0;
    };
    let (lo, hi) = super::widen(lo, hi);
    let margin = if pad { 0.05 * (hi - lo) } else { 0.0 };
    (lo - margin)..(hi + margin)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(y: &[f64]) -> Panel {
        Panel {
            y_label: "y".into(),
            series: vec![Series {
                label: "a line".into(),
                x: (0..y.len()).map(|i| i as f64).collect(),
                y: y.to_vec(),
                lower_bounds: vec![],
                colour: None,
            }],
            log_y: false,
        }
    }

    #[test]
    fn the_legend_goes_to_the_corner_the_lines_leave_free() {
        let corner = |y: &[f64]| {
            let ranges = (0.0..(y.len() - 1) as f64, 0.0..10.0);
            legend_corner(&panel(y), &ranges, (false, false), (800, 200))
        };
        // A falling line leaves the upper right free, the first choice.
        assert_eq!(corner(&[10.0, 5.0, 0.0]), Corner::UpperRight);
        // A flat line along the top fills both upper corners.
        assert_eq!(corner(&[10.0, 10.0, 10.0]), Corner::LowerLeft);
        // A rising line fills the lower left and the upper right.
        assert_eq!(corner(&[0.0, 5.0, 10.0]), Corner::UpperLeft);
        // On a log axis the fractions are of decades: 1e-3 .. 1 over 1e-3 .. 1e1 sits
        // low, leaving the upper right free.
        let mut log = panel(&[1e-3, 1e-2, 1.0]);
        log.log_y = true;
        let ranges = (0.0..2.0, 1e-3..1e1);
        assert_eq!(
            legend_corner(&log, &ranges, (false, true), (800, 200)),
            Corner::UpperRight
        );
    }
}
