//! Heat maps: vertically stacked panels, each with its own colour bar.

use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{
    FONT, Figure, PANEL_HEIGHT, TITLE_HEIGHT, Ticks, WIDTH, Y_LABEL_AREA, captioned, finite_range,
    text, titled, widen,
};

/// One heat map over a grid of cell centres.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Map {
    /// Caption above this map.
    pub title: String,
    /// The `nx` cell centres along x, monotonic and finite.
    pub x: Vec<f64>,
    /// The `ny` cell centres along y, monotonic and finite.
    pub y: Vec<f64>,
    /// Cell values, row-major: `values[iy * nx + ix]`; NaN cells are painted grey.
    pub values: Vec<f64>,
    /// Colour bar description (quantity and unit).
    pub colour_label: String,
    /// A logarithmic colour scale (cells <= 0 grey), for a quantity whose interesting
    /// changes are small beside its range: density across water and gold.
    pub log_colour: bool,
    /// Lines drawn over the map (an x-t diagram's front and first reflection), each
    /// with a legend entry; a line leaves the map where its points leave its extent.
    pub curves: Vec<Curve>,
}

/// A labelled line over a map, in the map's units.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// The points (x, y); NaN breaks the line.
    pub points: Vec<(f64, f64)>,
    /// Its colour (r, g, b), one that stands out on viridis (white, red).
    pub colour: (u8, u8, u8),
}

/// Writes `stem.png` and `stem.svg`: `maps` stacked top to bottom, all with the axis
/// descriptions `x_label` and `y_label`, each with a viridis colour bar spanning the
/// finite min..max of its own values.
///
/// Grids finer than the picture are shown block-averaged (ignoring NaN), which keeps the
/// SVG small. Errors: no maps, an empty axis, a non-finite centre, `values` not of length
/// `nx * ny`, or a file that cannot be written; the message names the file.
pub fn maps(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    maps: &[Map],
) -> Result<(), String> {
    draw_maps(stem, title, x_label, y_label, maps, false)
}

/// As [`maps`], with one unit of x as long as one unit of y on the page (each panel as
/// tall as its extents ask, between 60 and 600 pixels of plot), so that a sphere in a
/// slice looks round.
pub fn maps_equal_aspect(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    maps: &[Map],
) -> Result<(), String> {
    draw_maps(stem, title, x_label, y_label, maps, true)
}

fn draw_maps(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    maps: &[Map],
    equal_aspect: bool,
) -> Result<(), String> {
    let fail = |msg: String| format!("{}.png/.svg: {msg}", stem.display());
    if maps.is_empty() {
        return Err(fail("no maps to draw".into()));
    }
    for (i, m) in maps.iter().enumerate() {
        let (nx, ny) = (m.x.len(), m.y.len());
        let problem = if nx == 0 || ny == 0 {
            Some(format!("{nx} x centres and {ny} y centres"))
        } else if m.x.iter().chain(&m.y).any(|c| !c.is_finite()) {
            Some("a cell centre is not finite".into())
        } else if m.values.len() != nx * ny {
            Some(format!("{} values for {nx} x {ny} cells", m.values.len()))
        } else {
            None
        };
        if let Some(p) = problem {
            return Err(fail(format!("map {i} ({}): {p}", m.title)));
        }
    }
    let figure = MapFigure {
        title,
        x_label,
        y_label,
        maps,
        equal_aspect,
    };
    super::write_both(stem, &figure)
}

/// Where the plot area of a map sits inside its panel: the main part's margins and
/// label areas, so that a panel's height can be chosen for a given plot height.
const PLOT_WIDTH: u32 = WIDTH - BAR_WIDTH - 10 - 20 - Y_LABEL_AREA;
/// A panel's height beyond its plot area: caption, margins, x label area.
const PANEL_FRAME: u32 = super::CAPTION_HEIGHT + 4 + 6 + 58;

/// Most cells drawn along x and along y; finer grids are block-averaged.
const MAX_CELLS: (usize, usize) = (500, 250);
/// Width of the colour bar strip at the right of each map, labels included.
const BAR_WIDTH: u32 = 135;
/// Colour of NaN cells.
const NAN_GREY: RGBColor = RGBColor(170, 170, 170);
/// Matplotlib's viridis at 0, 0.1, ..., 1; interpolated linearly in between.
const VIRIDIS: [(u8, u8, u8); 11] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x24, 0x75),
    (0x41, 0x44, 0x87),
    (0x35, 0x5f, 0x8d),
    (0x2a, 0x78, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x22, 0xa8, 0x84),
    (0x44, 0xbf, 0x70),
    (0x7a, 0xd1, 0x51),
    (0xbd, 0xdf, 0x26),
    (0xfd, 0xe7, 0x25),
];
/// Number of distinct colours a map is quantised to (neighbouring equal cells merge).
const LEVELS: usize = 256;

/// Viridis colour at `t` in 0..=1 (clamped).
fn viridis(t: f64) -> RGBColor {
    let s = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Everything [`maps`] draws.
struct MapFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    maps: &'a [Map],
    equal_aspect: bool,
}

impl MapFigure<'_> {
    /// Each panel's height: [`PANEL_HEIGHT`], or with equal aspect the plot height its
    /// drawn extents ask for plus the frame.
    fn panel_heights(&self) -> Vec<u32> {
        let columns = finite_columns(self.maps);
        self.maps
            .iter()
            .map(|m| {
                if !self.equal_aspect {
                    return PANEL_HEIGHT;
                }
                let grid = Grid::new(&crop(m, columns.clone()));
                let extent = |e: &[f64]| e[e.len() - 1] - e[0];
                let ratio = extent(&grid.y_edges) / extent(&grid.x_edges);
                let plot = (f64::from(PLOT_WIDTH) * ratio).round().clamp(60.0, 600.0);
                plot as u32 + PANEL_FRAME
            })
            .collect()
    }
}

impl Figure for MapFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (
            WIDTH,
            TITLE_HEIGHT + self.panel_heights().iter().sum::<u32>(),
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let mut rest = titled(root, self.title)?;
        let columns = finite_columns(self.maps);
        for (map, height) in self.maps.iter().zip(self.panel_heights()) {
            let (part, below) = rest.split_vertically(height);
            self.draw_map(&part, &crop(map, columns.clone()))?;
            rest = below;
        }
        root.present().map_err(text)
    }
}

/// The columns (x cells) where any of `maps` holds a finite value (all, when none
/// does): a window scene's maps are NaN outside the window, whose virtual box may be a
/// hundred times longer.
fn finite_columns(maps: &[Map]) -> std::ops::Range<usize> {
    let nx = maps.iter().map(|m| m.x.len()).min().unwrap_or(0);
    let finite = |ix: usize| {
        maps.iter().any(|m| {
            (0..m.y.len()).any(|iy| {
                m.values
                    .get(iy * m.x.len() + ix)
                    .is_some_and(|v| v.is_finite())
            })
        })
    };
    match (
        (0..nx).find(|&i| finite(i)),
        (0..nx).rev().find(|&i| finite(i)),
    ) {
        (Some(lo), Some(hi)) => lo..hi + 1,
        _ => 0..nx,
    }
}

/// `map` with only the x cells `columns`.
fn crop(map: &Map, columns: std::ops::Range<usize>) -> Map {
    let nx = map.x.len();
    if columns == (0..nx) {
        return map.clone();
    }
    Map {
        title: map.title.clone(),
        x: map.x[columns.clone()].to_vec(),
        y: map.y.clone(),
        values: (0..map.y.len())
            .flat_map(|iy| {
                map.values[iy * nx + columns.start..iy * nx + columns.end]
                    .iter()
                    .copied()
            })
            .collect(),
        colour_label: map.colour_label.clone(),
        log_colour: map.log_colour,
        curves: map.curves.clone(),
    }
}

impl MapFigure<'_> {
    /// Draws one map with its caption and colour bar onto `area`.
    fn draw_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        map: &Map,
    ) -> Result<(), String> {
        let grid = Grid::new(map);
        let log = map.log_colour;
        let shown = |v: f64| v.is_finite() && (!log || v > 0.0);
        let range = finite_range(map.values.iter().copied().filter(|&v| shown(v)));
        let (lo, hi) = range.unwrap_or((1.0, 10.0));
        let (lo, hi) = if log {
            (lo, if hi > lo { hi } else { lo * 1.01 })
        } else {
            widen(lo, hi)
        };
        // Where a value falls on the colour scale, 0 at lo and 1 at hi.
        let scale = |v: f64| {
            if log {
                (v / lo).ln() / (hi / lo).ln()
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let level = |v: f64| {
            let t = scale(v);
            shown(v).then(|| {
                (t * (LEVELS - 1) as f64)
                    .round()
                    .clamp(0.0, (LEVELS - 1) as f64) as usize
            })
        };
        let colours: Vec<RGBColor> = (0..LEVELS)
            .map(|i| viridis(i as f64 / (LEVELS - 1) as f64))
            .collect();
        let colour = |l: Option<usize>| l.map_or(NAN_GREY, |l| colours[l]);

        let title = match range {
            Some(_) => map.title.clone(),
            None => format!("{} (no data)", map.title),
        };
        let body = captioned(area, &title, WIDTH - BAR_WIDTH)?;
        let (main, bar_area) = body.split_horizontally(WIDTH - BAR_WIDTH);

        let span = |e: &[f64]| {
            let (a, b) = finite_range(e.iter().copied()).unwrap_or((0.0, 1.0));
            let (a, b) = widen(a, b);
            a..b
        };
        let (x_range, y_range) = (span(&grid.x_edges), span(&grid.y_edges));
        let (x_ticks, y_ticks) = (Ticks::new(&x_range, false), Ticks::new(&y_range, false));
        let x_tick = |v: &f64| x_ticks.label(*v);
        let y_tick = |v: &f64| y_ticks.label(*v);
        let mut chart = ChartBuilder::on(&main)
            .margin_left(10)
            .margin_right(20)
            .margin_top(4)
            .margin_bottom(6)
            .x_label_area_size(58)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x_range.clone(), y_range.clone())
            .map_err(text)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .draw()
            .map_err(text)?;
        // One rectangle per run of equal colour along a row keeps the SVG small.
        let mut cells = vec![];
        for iy in 0..grid.ny {
            let row = &grid.values[iy * grid.nx..(iy + 1) * grid.nx];
            let mut start = 0;
            for ix in 1..=grid.nx {
                if ix == grid.nx || level(row[ix]) != level(row[start]) {
                    let corners = [
                        (grid.x_edges[start], grid.y_edges[iy]),
                        (grid.x_edges[ix], grid.y_edges[iy + 1]),
                    ];
                    cells.push(Rectangle::new(corners, colour(level(row[start])).filled()));
                    start = ix;
                }
            }
        }
        chart.draw_series(cells).map_err(text)?;
        draw_curves(&mut chart, &map.curves, (&x_range, &y_range))?;

        let bar_ticks = Ticks::new(&(lo..hi), log);
        let bar_tick = |v: &f64| bar_ticks.label(*v);
        // The bar's cells, each LEVELS-th of the scale, from lo up.
        let at = |i: usize| {
            let t = i as f64 / LEVELS as f64;
            if log {
                lo * (hi / lo).powf(t)
            } else {
                lo + (hi - lo) * t
            }
        };
        let cells: Vec<_> = colours
            .iter()
            .enumerate()
            .map(|(i, c)| Rectangle::new([(0.0, at(i)), (1.0, at(i + 1))], c.filled()))
            .collect();
        let bar = ColourBar {
            label: &map.colour_label,
            tick: &bar_tick,
            cells,
        };
        if log {
            // Plotters' own log ticks are decades, one or two labels over water and
            // gold: 1, 2 and 5 times each decade instead.
            let points = log_ticks(lo, hi);
            let n = points.len();
            bar.draw(&bar_area, (lo..hi).log_scale().with_key_points(points), n)
        } else {
            bar.draw(&bar_area, lo..hi, 11)
        }
    }
}

/// `curves` over a map's `chart`, each cut into the runs of its points that lie within
/// the map's extent `ranges` (plotters would draw the rest over the axes), with a legend
/// in the upper left corner, light on dark.
fn draw_curves<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    curves: &[Curve],
    (x, y): (&std::ops::Range<f64>, &std::ops::Range<f64>),
) -> Result<(), String> {
    if curves.is_empty() {
        return Ok(());
    }
    for curve in curves {
        let (r, g, b) = curve.colour;
        let style = RGBColor(r, g, b).stroke_width(2);
        let runs = clipped_runs(&curve.points, (x, y));
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(text)?
            .label(curve.label.as_str())
            .legend(move |(lx, ly)| PathElement::new(vec![(lx, ly), (lx + 24, ly)], style));
        for run in runs {
            chart
                .draw_series(LineSeries::new(run, style))
                .map_err(text)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .margin(8)
        // Dark, so that a white line's swatch shows.
        .label_font((FONT, 14).into_font().color(&WHITE))
        .background_style(RGBColor(50, 50, 50).mix(0.8))
        .border_style(WHITE.mix(0.6))
        .draw()
        .map_err(text)
}

/// The polyline through `points` cut to the rectangle `x` by `y`: each segment clipped
/// (Liang-Barsky), consecutive clipped segments joined into runs; NaN points break it.
fn clipped_runs(
    points: &[(f64, f64)],
    (x, y): (&std::ops::Range<f64>, &std::ops::Range<f64>),
) -> Vec<Vec<(f64, f64)>> {
    let clip = |(x0, y0): (f64, f64), (x1, y1): (f64, f64)| {
        let (dx, dy) = (x1 - x0, y1 - y0);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, x0 - x.start),
            (dx, x.end - x0),
            (-dy, y0 - y.start),
            (dy, y.end - y0),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else if p < 0.0 {
                lo = lo.max(q / p);
            } else {
                hi = hi.min(q / p);
            }
        }
        (lo <= hi).then_some(((x0 + lo * dx, y0 + lo * dy), (x0 + hi * dx, y0 + hi * dy)))
    };
    let mut runs: Vec<Vec<(f64, f64)>> = vec![];
    let mut open = false;
    for pair in points.windows(2) {
        let finite = pair.iter().all(|p| p.0.is_finite() && p.1.is_finite());
        match finite.then(|| clip(pair[0], pair[1])).flatten() {
            Some((a, b)) => {
                match runs.last_mut() {
                    Some(run) if open && run.last() == Some(&a) => run.push(b),
                    _ => runs.push(vec![a, b]),
                }
                // The run goes on only where the segment ended inside, unclipped.
                open = b == pair[1];
            }
            None => open = false,
        }
    }
    runs
}

/// Tick values for a log scale over `lo..=hi`: 1, 2 and 5 times each power of ten
/// within it (decades alone where that gives more than ten; the ends where it gives
/// fewer than two).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |mantissas: &[f64]| -> Vec<f64> {
        (first..=last)
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| (lo * (1.0 - 1e-12)..=hi * (1.0 + 1e-12)).contains(v))
            .collect()
    };
    let fine = within(&[1.0, 2.0, 5.0]);
    match fine.len() {
        // Less than a factor of two and a half: the ends, so the bar has labels.
        0 | 1 => vec![lo, hi],
        n if n > 10 => within(&[1.0]),
        _ => fine,
    }
}

/// A map's colour bar: its description, tick labels and colour cells.
struct ColourBar<'a> {
    label: &'a str,
    tick: &'a dyn Fn(&f64) -> String,
    cells: Vec<Rectangle<(f64, f64)>>,
}

impl ColourBar<'_> {
    /// Draw it onto `area` with the value axis `y` (linear or log) and about
    /// `labels` tick labels.
    fn draw<DB, Y>(self, area: &DrawingArea<DB, Shift>, y: Y, labels: usize) -> Result<(), String>
    where
        DB: DrawingBackend,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(area)
            .margin_left(6)
            .margin_right(10)
            .margin_top(4)
            .margin_bottom(6)
            .x_label_area_size(58)
            .set_label_area_size(LabelAreaPosition::Right, 75)
            .build_cartesian_2d(0.0..1.0, y)
            .map_err(text)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(labels)
            .y_label_formatter(self.tick)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .y_desc(self.label)
            .draw()
            .map_err(text)?;
        chart.draw_series(self.cells).map_err(text)?;
        Ok(())
    }
}

/// A map's grid as drawn: cell edges and values, block-averaged down to [`MAX_CELLS`].
struct Grid {
    nx: usize,
    ny: usize,
    /// `nx + 1` cell edges along x.
    x_edges: Vec<f64>,
    /// `ny + 1` cell edges along y.
    y_edges: Vec<f64>,
    /// Row-major `ny * nx` values; NaN where a block has no finite value.
    values: Vec<f64>,
}

impl Grid {
    fn new(map: &Map) -> Grid {
        let (nx0, ny0) = (map.x.len(), map.y.len());
        let (fx, fy) = (nx0.div_ceil(MAX_CELLS.0), ny0.div_ceil(MAX_CELLS.1));
        let (nx, ny) = (nx0.div_ceil(fx), ny0.div_ceil(fy));
        let coarse = |edges: Vec<f64>, f: usize, n: usize| -> Vec<f64> {
            (0..=n)
                .map(|i| edges[(i * f).min(edges.len() - 1)])
                .collect()
        };
        let mut values = Vec::with_capacity(nx * ny);
        for by in 0..ny {
            for bx in 0..nx {
                let (mut sum, mut count) = (0.0, 0usize);
                for iy in by * fy..((by + 1) * fy).min(ny0) {
                    for ix in bx * fx..((bx + 1) * fx).min(nx0) {
                        let v = map.values[iy * nx0 + ix];
                        if v.is_finite() {
                            sum += v;
                            count += 1;
                        }
                    }
                }
                values.push(if count > 0 {
                    sum / count as f64
                } else {
                    f64::NAN
                });
            }
        }
        Grid {
            nx,
            ny,
            x_edges: coarse(edges(&map.x), fx, nx),
            y_edges: coarse(edges(&map.y), fy, ny),
            values,
        }
    }
}

/// Cell edges around `centres` (at least one): midpoints inside, half a spacing outside
/// at both ends; a single cell gets width 1.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        return vec![centres[0] - 0.5, centres[0] + 0.5];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    e.extend(centres.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

#[cfg(test)]
mod tests {
    use super::{clipped_runs, log_ticks};

    /// Water to gold gets 1-2-5 ticks; many decades get decades alone.
    #[test]
    fn log_ticks_are_one_two_five_per_decade() {
        assert_eq!(
            log_ticks(1400.0, 33000.0),
            [2000.0, 5000.0, 10000.0, 20000.0]
        );
        assert_eq!(
            log_ticks(1.0, 1e6),
            [1.0, 10.0, 100.0, 1000.0, 1e4, 1e5, 1e6]
        );
        assert_eq!(log_ticks(3.0, 4.0), [3.0, 4.0]);
    }

    /// A line crossing the box is cut at its edges, one leaving and re-entering is two
    /// runs, one wholly outside is none, and NaN breaks it.
    #[test]
    fn curves_are_clipped_to_the_map() {
        let (x, y) = (0.0..10.0, 0.0..10.0);
        let across = clipped_runs(&[(-5.0, 5.0), (15.0, 5.0)], (&x, &y));
        assert_eq!(across, vec![vec![(0.0, 5.0), (10.0, 5.0)]]);
        let inside = clipped_runs(&[(1.0, 1.0), (2.0, 2.0), (3.0, 1.0)], (&x, &y));
        assert_eq!(inside, vec![vec![(1.0, 1.0), (2.0, 2.0), (3.0, 1.0)]]);
        let out_and_back = clipped_runs(&[(5.0, 5.0), (5.0, 15.0), (6.0, 5.0)], (&x, &y));
        assert_eq!(out_and_back.len(), 2, "{out_and_back:?}");
        assert_eq!(out_and_back[0], vec![(5.0, 5.0), (5.0, 10.0)]);
        assert!(clipped_runs(&[(-5.0, -5.0), (-1.0, 20.0)], (&x, &y)).is_empty());
        let broken = clipped_runs(
            &[(1.0, 1.0), (f64::NAN, 2.0), (3.0, 3.0), (4.0, 4.0)],
            (&x, &y),
        );
        assert_eq!(broken, vec![vec![(3.0, 3.0), (4.0, 4.0)]]);
    }
}
