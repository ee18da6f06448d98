//! Outcome maps: a grid of categories (how each run of a two-parameter sweep ended)
//! drawn as coloured cells, one panel per scene stacked top to bottom, with one legend
//! of the categories. The axes are the swept values themselves, evenly spaced whatever
//! their spacing, since each cell is one run and not a sample of a continuous field.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{
    FONT, Figure, PANEL_HEIGHT, TITLE_HEIGHT, WIDTH, Y_LABEL_AREA, captioned, text, titled,
};

/// One category of outcome: its legend label and colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Category {
    /// Legend label.
    pub label: String,
    /// Fill colour (r, g, b).
    pub colour: (u8, u8, u8),
}

/// One panel: the category of every run over the grid of (x, y) values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutcomePanel {
    /// Caption above the panel.
    pub title: String,
    /// Tick labels of the columns (the x values, as written).
    pub x: Vec<String>,
    /// Tick labels of the rows, bottom first.
    pub y: Vec<String>,
    /// Index into the categories of each cell, row-major `cells[iy * nx + ix]`; None
    /// where no run was made (painted white with a cross).
    pub cells: Vec<Option<usize>>,
}

/// Writes `stem.png` and `stem.svg`: `panels` stacked top to bottom with the axis
/// descriptions `x_label` and `y_label`, cells coloured by `categories`, and a legend of
/// the categories at the right. Errors: no panels, an empty axis, a cell count that is
/// not nx * ny, a category index out of range, or a file that cannot be written.
pub fn outcome_maps(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    panels: &[OutcomePanel],
    categories: &[Category],
) -> Result<(), String> {
    let fail = |msg: String| format!("{}.png/.svg: {msg}", stem.display());
    if panels.is_empty() {
        return Err(fail("no panels to draw".into()));
    }
    for (i, p) in panels.iter().enumerate() {
        let (nx, ny) = (p.x.len(), p.y.len());
        if nx == 0 || ny == 0 || p.cells.len() != nx * ny {
            return Err(fail(format!(
                "panel {i} ({}): {} cells for {nx} x {ny}",
                p.title,
                p.cells.len()
            )));
        }
        if p.cells.iter().flatten().any(|&c| c >= categories.len()) {
            return Err(fail(format!("panel {i} ({}): unknown category", p.title)));
        }
    }
    let figure = OutcomeFigure {
        title,
        x_label,
        y_label,
        panels,
        categories,
    };
    super::write_both(stem, &figure)
}

/// Width of the legend strip at the right.
const LEGEND_WIDTH: u32 = 210;

struct OutcomeFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    panels: &'a [OutcomePanel],
    categories: &'a [Category],
}

impl Figure for OutcomeFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (
            WIDTH,
            TITLE_HEIGHT + PANEL_HEIGHT * self.panels.len() as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let area = titled(root, self.title)?;
        let (main, legend) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
        let parts = main.split_evenly((self.panels.len(), 1));
        for (panel, part) in self.panels.iter().zip(&parts) {
            self.draw_panel(part, panel)?;
        }
        self.draw_legend(&legend)?;
        root.present().map_err(text)
    }
}

impl OutcomeFigure<'_> {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        p: &OutcomePanel,
    ) -> Result<(), String> {
        let body = captioned(area, &p.title, WIDTH - LEGEND_WIDTH)?;
        let (nx, ny) = (p.x.len(), p.y.len());
        let mut chart = ChartBuilder::on(&body)
            .margin_left(10)
            .margin_right(20)
            .margin_top(4)
            .margin_bottom(6)
            .x_label_area_size(58)
            .y_label_area_size(Y_LABEL_AREA)
            // A segmented 0..n - 1 has n segments, one per value.
            .build_cartesian_2d((0..nx - 1).into_segmented(), (0..ny - 1).into_segmented())
            .map_err(text)?;
        let label = |names: &[String], v: &SegmentValue<usize>| match v {
            SegmentValue::CenterOf(i) => names.get(*i).cloned().unwrap_or_default(),
            _ => String::new(),
        };
        let x_tick = |v: &SegmentValue<usize>| label(&p.x, v);
        let y_tick = |v: &SegmentValue<usize>| label(&p.y, v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(nx)
            .y_labels(ny)
            .x_label_formatter(&x_tick)
            .y_label_formatter(&y_tick)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .draw()
            .map_err(text)?;
        let at = SegmentValue::Exact;
        for iy in 0..ny {
            for ix in 0..nx {
                let corners = [(at(ix), at(iy)), (at(ix + 1), at(iy + 1))];
                let fill = match p.cells[iy * nx + ix] {
                    Some(c) => {
                        let (r, g, b) = self.categories[c].colour;
                        RGBColor(r, g, b)
                    }
                    None => WHITE,
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        corners.clone(),
                        fill.filled(),
                    )))
                    .map_err(text)?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        corners,
                        WHITE.stroke_width(2),
                    )))
                    .map_err(text)?;
            }
        }
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let font = (FONT, 16).into_font().color(&BLACK);
        for (k, c) in self.categories.iter().enumerate() {
            let y = 40 + 28 * k as i32;
            let (r, g, b) = c.colour;
            area.draw(&Rectangle::new(
                [(8, y - 9), (26, y + 9)],
                RGBColor(r, g, b).filled(),
            ))
            .map_err(text)?;
            area.draw(&Text::new(
                c.label.clone(),
                (34, y),
                font.pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(text)?;
        }
        Ok(())
    }
}
