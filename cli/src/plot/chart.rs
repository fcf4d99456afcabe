//! One generic chart renderer: panels of line and marker series on linear or
//! logarithmic axes, in a grid, with titles, axis labels, tick labels and a legend.
//! Every figure of the study is a list of [`Panel`]s handed to [`render`].

use super::{init_fonts, save_png, FONT};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Distinct colours (Tableau 10), readable on white.
pub const PALETTE: [RGBColor; 10] = [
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

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    /// Line with a marker at every point.
    LineMarkers,
    /// Filled circles.
    Markers,
    /// Hollow circles (e.g. points at a floor of the method).
    Open,
    /// Large diagonal crosses (e.g. where a run stopped).
    Cross,
    Dashed,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    pub colour: RGBColor,
    /// Line width in pixels.
    pub width: u32,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: Style,
        k: usize,
    ) -> Series {
        Series {
            label: label.into(),
            points,
            style,
            colour: PALETTE[k % PALETTE.len()],
            width: 2,
        }
    }
    pub fn colour(mut self, c: RGBColor) -> Series {
        self.colour = c;
        self
    }
    pub fn width(mut self, w: u32) -> Series {
        self.width = w;
        self
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Axis {
    Linear,
    Log,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Legend {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    /// In a column to the right of the plot, over no data.
    Outside,
    /// None drawn (e.g. a panel beside another that carries the legend).
    Hidden,
}

#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_axis: Axis,
    pub y_axis: Axis,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    pub legend: Legend,
    pub series: Vec<Series>,
}

impl Panel {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_axis: Axis::Linear,
            y_axis: Axis::Linear,
            x_range: None,
            y_range: None,
            legend: Legend::UpperRight,
            series: Vec::new(),
        }
    }
}

/// A tick label: short, no float noise ("0.25", "2e6", "1e-4").
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-2..1e5).contains(&a) {
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        let ms = trim(&format!("{m:.2}"));
        return if ms == "1" {
            format!("1e{e}")
        } else if ms == "-1" {
            format!("-1e{e}")
        } else {
            format!("{ms}e{e}")
        };
    }
    trim(&format!("{v:.3}"))
}

fn trim(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

impl Panel {
    /// The legend corner whose quadrant of the plot holds the fewest points (ties in
    /// the order upper right, upper left, lower right, lower left), so the legend
    /// hides as little data as possible.
    pub fn emptiest_corner(&self) -> Legend {
        let (x0, x1) = data_range(self, true);
        let (y0, y1) = data_range(self, false);
        let frac = |v: f64, lo: f64, hi: f64, axis: Axis| match axis {
            Axis::Log => (v.log10() - lo.log10()) / (hi.log10() - lo.log10()),
            Axis::Linear => (v - lo) / (hi - lo),
        };
        let mut count = [0usize; 4];
        for s in &self.series {
            for &(x, y) in &s.points {
                let (fx, fy) = (frac(x, x0, x1, self.x_axis), frac(y, y0, y1, self.y_axis));
                if fx.is_finite() && fy.is_finite() {
                    count[(fy < 0.5) as usize * 2 + (fx < 0.5) as usize] += 1;
                }
            }
        }
        let corners = [
            Legend::UpperRight,
            Legend::UpperLeft,
            Legend::LowerRight,
            Legend::LowerLeft,
        ];
        let best = (0..4).min_by_key(|&k| count[k]).unwrap_or(0);
        corners[best]
    }
}

fn data_range(p: &Panel, x: bool) -> (f64, f64) {
    let (axis, fixed) = if x {
        (p.x_axis, p.x_range)
    } else {
        (p.y_axis, p.y_range)
    };
    if let Some(r) = fixed {
        return r;
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &p.series {
        for &(px, py) in &s.points {
            let v = if x { px } else { py };
            if v.is_finite() && (axis == Axis::Linear || v > 0.0) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        return if axis == Axis::Log {
            (0.1, 10.0)
        } else {
            (0.0, 1.0)
        };
    }
    match axis {
        // Whole decades: plotters puts log ticks at powers of ten and between them,
        // never below the first power of ten in range.
        Axis::Log => (
            10f64.powf(lo.log10().floor()),
            10f64.powf(if hi > lo {
                hi.log10().ceil()
            } else {
                hi.log10().floor() + 1.0
            }),
        ),
        Axis::Linear => {
            if hi <= lo {
                (lo - 0.5, hi + 0.5)
            } else {
                let pad = 0.04 * (hi - lo);
                // Keep a zero baseline when the data starts at zero.
                let lo2 = if lo >= 0.0 && lo - pad < 0.0 {
                    0.0
                } else {
                    lo - pad
                };
                (lo2, hi + pad)
            }
        }
    }
}

type DrawResult = Result<(), String>;

/// Superscript digits and minus sign for powers of ten.
fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// A log-axis tick label: the whole axis in one format, plain numbers ("0.2", "1",
/// "50") where every label of the axis is plain anyway (between 0.01 and 10⁴),
/// powers of ten ("10⁻³", "2·10⁻³") otherwise.
pub fn log_tick(v: f64, lo: f64, hi: f64) -> String {
    let plain = lo >= 0.01 * (1.0 - 1e-9) && hi <= 1e4 * (1.0 + 1e-9);
    if plain || v <= 0.0 {
        return tick(v);
    }
    let e = v.log10().floor() as i32;
    let m = v / 10f64.powi(e);
    // Rounding may leave the mantissa just below 10 or 1.
    let (m, e) = if (m - 10.0).abs() < 1e-6 {
        (1.0, e + 1)
    } else {
        (m, e)
    };
    let power = format!("10{}", superscript(e));
    if (m - 1.0).abs() < 1e-6 {
        power
    } else {
        format!("{}·{power}", trim(&format!("{m:.2}")))
    }
}

/// Tick labels and how many key points to ask plotters for. A log axis over few
/// decades gets the classic 1…9 grid with labels at 1, 2 and 5 only (plotters
/// otherwise labels powers of ten alone, one or two labels for such an axis).
fn axis_ticks(axis: Axis, lo: f64, hi: f64) -> (impl Fn(&f64) -> String, usize) {
    let decades = if axis == Axis::Log && lo > 0.0 && hi > lo {
        (hi / lo).log10().floor().max(1.0) as usize
    } else {
        0
    };
    let fine = (1..=3).contains(&decades);
    let n = if fine { 10 * decades + 10 } else { 8 };
    let f = move |v: &f64| {
        if decades == 0 {
            return tick(*v);
        }
        let m = *v / 10f64.powf(v.log10().floor());
        let keep = [1.0, 2.0, 5.0].iter().any(|&k| (m - k).abs() < 1e-6 * k);
        if !fine || keep {
            log_tick(*v, lo, hi)
        } else {
            String::new()
        }
    };
    (f, n)
}

fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("drawing a figure: {e:?}")
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    xr: X,
    yr: Y,
    scale: f64,
) -> DrawResult
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let px = |v: f64| (v * scale).round() as u32;
    let mut builder = ChartBuilder::on(area);
    // With the legend outside, the title spans plot and legend (drawn by `render`).
    if p.legend != Legend::Outside {
        builder.caption(&p.title, (FONT, px(26.0)));
    }
    let mut chart = builder
        .margin(px(14.0))
        .x_label_area_size(px(62.0))
        .y_label_area_size(px(92.0))
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    let (x_lo, x_hi) = data_range(p, true);
    let (y_lo, y_hi) = data_range(p, false);
    let (x_fmt, x_n) = axis_ticks(p.x_axis, x_lo, x_hi);
    let (y_fmt, y_n) = axis_ticks(p.y_axis, y_lo, y_hi);
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FONT, px(19.0)))
        .axis_desc_style((FONT, px(22.0)))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(x_n)
        .y_labels(y_n)
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .axis_style(BLACK.stroke_width(1));
    // A log axis already has its 1…9 grid; plotters' extra light lines would
    // crowd into grey bands below each power of ten.
    let log_x = p.x_axis == Axis::Log;
    let log_y = p.y_axis == Axis::Log;
    if log_x {
        mesh.x_max_light_lines(0);
    }
    if log_y {
        mesh.y_max_light_lines(0);
    }
    mesh.draw().map_err(err)?;
    let mut labelled = false;
    for s in &p.series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|&(x, y)| {
                x.is_finite() && y.is_finite() && (!log_x || x > 0.0) && (!log_y || y > 0.0)
            })
            .collect();
        // A series without points may still carry a legend entry (e.g. a shared
        // marker meaning); one without either draws nothing.
        if pts.is_empty() && s.label.is_empty() {
            continue;
        }
        let colour = s.colour;
        let line = colour.stroke_width(px(s.width as f64).max(1));
        let r = px(4.0).max(2);
        let anno = match s.style {
            Style::Line => chart
                .draw_series(LineSeries::new(pts.clone(), line))
                .map_err(err)?,
            Style::Dashed => chart
                .draw_series(DashedLineSeries::new(pts.clone(), px(10.0), px(6.0), line))
                .map_err(err)?,
            Style::LineMarkers => {
                chart
                    .draw_series(LineSeries::new(pts.clone(), line))
                    .map_err(err)?;
                chart
                    .draw_series(pts.iter().map(|&q| Circle::new(q, r, colour.filled())))
                    .map_err(err)?
            }
            Style::Markers => chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, r + 1, colour.filled())))
                .map_err(err)?,
            Style::Open => chart
                .draw_series(
                    pts.iter()
                        .map(|&q| Circle::new(q, r + 1, colour.stroke_width(px(2.0).max(1)))),
                )
                .map_err(err)?,
            Style::Cross => {
                // A white halo first, so that the cross reads on top of its curve.
                chart
                    .draw_series(
                        pts.iter()
                            .map(|&q| Cross::new(q, 2 * r + 2, WHITE.stroke_width(px(7.0)))),
                    )
                    .map_err(err)?;
                chart
                    .draw_series(
                        pts.iter()
                            .map(|&q| Cross::new(q, 2 * r + 1, colour.stroke_width(px(3.5)))),
                    )
                    .map_err(err)?
            }
        };
        if !s.label.is_empty() && !matches!(p.legend, Legend::Outside | Legend::Hidden) {
            labelled = true;
            let style = s.style;
            let w = px(28.0) as i32;
            anno.label(s.label.clone()).legend(move |(x, y)| {
                // One element type for every style: two line pieces and a marker,
                // the unused parts invisible.
                let on = colour.stroke_width(3);
                let off = colour.mix(0.0).stroke_width(0);
                let c = (r + 2) as i32;
                let mid = w / 2;
                let (left, right, dot) = match style {
                    Style::Line => (
                        (vec![(0, 0), (w, 0)], on),
                        (vec![(0, 0), (0, 0)], off),
                        None,
                    ),
                    Style::Dashed => (
                        (vec![(0, 0), (w / 3, 0)], on),
                        (vec![(2 * w / 3, 0), (w, 0)], on),
                        None,
                    ),
                    Style::LineMarkers => (
                        (vec![(0, 0), (w, 0)], on),
                        (vec![(0, 0), (0, 0)], off),
                        Some(r),
                    ),
                    Style::Markers | Style::Open => (
                        (vec![(0, 0), (0, 0)], off),
                        (vec![(0, 0), (0, 0)], off),
                        Some(r + 1),
                    ),
                    Style::Cross => (
                        (vec![(mid - c, -c), (mid + c, c)], on),
                        (vec![(mid - c, c), (mid + c, -c)], on),
                        None,
                    ),
                };
                let marker = match (dot, style) {
                    (Some(rad), Style::Open) => Circle::new((mid, 0), rad, colour.stroke_width(2)),
                    (Some(rad), _) => Circle::new((mid, 0), rad, colour.filled()),
                    (None, _) => Circle::new((mid, 0), 0, colour.mix(0.0).filled()),
                };
                EmptyElement::at((x, y))
                    + PathElement::new(left.0, left.1)
                    + PathElement::new(right.0, right.1)
                    + marker
            });
        }
    }
    if labelled {
        let pos = match p.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight | Legend::Outside | Legend::Hidden => {
                SeriesLabelPosition::LowerRight
            }
        };
        chart
            .configure_series_labels()
            .position(pos)
            .margin(px(10.0))
            .legend_area_size(px(36.0))
            .label_font((FONT, px(18.0)))
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(160, 160, 160))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// The legend entries of a panel: its labelled series.
fn entries(p: &Panel) -> impl Iterator<Item = &Series> {
    p.series.iter().filter(|s| !s.label.is_empty())
}

/// The font of legend text at a figure's scale.
fn legend_font(scale: f64) -> u32 {
    (18.0 * scale).round() as u32
}

/// The width of an outside legend column: its longest label, its glyph and
/// margins, at most 45 % of the panel.
fn legend_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel, scale: f64) -> u32 {
    let font: TextStyle = (FONT, legend_font(scale)).into();
    let text = entries(p)
        .map(|s| {
            area.estimate_text_size(&s.label, &font)
                .map_or(0, |(w, _)| w)
        })
        .max()
        .unwrap_or(0);
    let (w, _) = area.dim_in_pixel();
    let glyph = (44.0 * scale) as u32;
    (text + glyph + (24.0 * scale) as u32).min(w * 45 / 100)
}

/// An outside legend: one line per labelled series (its glyph, then its label),
/// from the height of the plot's top.
fn draw_outside_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    scale: f64,
) -> DrawResult {
    let px = |v: f64| (v * scale).round() as i32;
    let size = legend_font(scale);
    let style = (FONT, size).into_font().color(&BLACK);
    let line_h = px(30.0);
    let (x0, mut y) = (px(4.0), px(24.0));
    let w = px(28.0);
    let r = px(4.0).max(2);
    for s in entries(p) {
        let c = s.colour;
        let on = c.stroke_width(px(s.width as f64).max(1) as u32);
        let mid = x0 + w / 2;
        match s.style {
            Style::Line => area
                .draw(&PathElement::new(vec![(x0, y), (x0 + w, y)], on))
                .map_err(err)?,
            Style::Dashed => {
                for k in 0..3 {
                    let a = x0 + k * w * 2 / 5;
                    area.draw(&PathElement::new(vec![(a, y), (a + w / 5, y)], on))
                        .map_err(err)?;
                }
            }
            Style::LineMarkers => {
                area.draw(&PathElement::new(vec![(x0, y), (x0 + w, y)], on))
                    .map_err(err)?;
                area.draw(&Circle::new((mid, y), r, c.filled()))
                    .map_err(err)?;
            }
            Style::Markers => area
                .draw(&Circle::new((mid, y), r + 1, c.filled()))
                .map_err(err)?,
            Style::Open => area
                .draw(&Circle::new(
                    (mid, y),
                    r + 1,
                    c.stroke_width(px(2.0).max(1) as u32),
                ))
                .map_err(err)?,
            Style::Cross => area
                .draw(&Cross::new(
                    (mid, y),
                    2 * r + 1,
                    c.stroke_width(px(3.5) as u32),
                ))
                .map_err(err)?,
        }
        area.draw(&Text::new(
            s.label.clone(),
            (x0 + w + px(10.0), y),
            style.pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
        y += line_h;
    }
    Ok(())
}

/// Draws `panels` in a grid of `cols` columns, each `w` × `h` pixels, into a PNG.
pub fn render(path: &Path, panels: &[Panel], cols: usize, w: u32, h: u32) -> Result<(), String> {
    init_fonts();
    let cols = cols.max(1).min(panels.len().max(1));
    let rows = panels.len().div_ceil(cols).max(1);
    let (width, height) = (w * cols as u32, h * rows as u32);
    let scale = (w.min(h * 3 / 2) as f64 / 900.0).clamp(0.6, 2.0);
    let mut buf = vec![255u8; (width * height * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
        let areas = root.split_evenly((rows, cols));
        for (whole, p) in areas.iter().zip(panels) {
            let area = if p.legend == Legend::Outside {
                let title = (FONT, (26.0 * scale).round() as u32);
                let top = (8.0 * scale).round() as u32;
                let body = whole
                    .margin(top, 0, 0, 0)
                    .titled(&p.title, title)
                    .map_err(err)?;
                let (plot, legend) = body.split_horizontally(w - legend_width(whole, p, scale));
                draw_outside_legend(&legend, p, scale)?;
                plot
            } else {
                whole.clone()
            };
            let area = &area;
            let (x0, x1) = data_range(p, true);
            let (y0, y1) = data_range(p, false);
            match (p.x_axis, p.y_axis) {
                (Axis::Linear, Axis::Linear) => draw_panel(area, p, x0..x1, y0..y1, scale)?,
                (Axis::Log, Axis::Linear) => {
                    draw_panel(area, p, (x0..x1).log_scale(), y0..y1, scale)?
                }
                (Axis::Linear, Axis::Log) => {
                    draw_panel(area, p, x0..x1, (y0..y1).log_scale(), scale)?
                }
                (Axis::Log, Axis::Log) => {
                    draw_panel(area, p, (x0..x1).log_scale(), (y0..y1).log_scale(), scale)?
                }
            }
        }
        root.present().map_err(err)?;
    }
    save_png(path, width, height, &buf)
}

#[cfg(test)]
mod tests {
    use super::{log_tick, tick, Axis, Legend, Panel, Series, Style};

    /// The legend goes to the corner with the fewest points, on linear and log axes.
    #[test]
    fn legends_avoid_the_data() {
        let panel = |points: Vec<(f64, f64)>, axis: Axis| {
            let mut p = Panel::new("t", "x", "y");
            p.x_axis = axis;
            p.y_axis = axis;
            for (k, q) in points.into_iter().enumerate() {
                p.series
                    .push(Series::new(format!("{k}"), vec![q], Style::Markers, k));
            }
            p.emptiest_corner()
        };
        // Data in the upper right and lower left: the legend takes the upper left.
        let diagonal = vec![(1.0, 1.0), (10.0, 10.0), (9.0, 9.5)];
        assert_eq!(panel(diagonal.clone(), Axis::Linear), Legend::UpperLeft);
        // On log axes 1, 10 and 1000 sit low, low and high: the legend avoids 1000.
        let spread = vec![(1.0, 1.0), (10.0, 10.0), (1000.0, 1000.0)];
        assert_eq!(panel(spread, Axis::Log), Legend::UpperLeft);
        // Everything at the top: the legend goes down, to the right first.
        let top = vec![(1.0, 10.0), (10.0, 10.0), (5.0, 1.0)];
        assert_eq!(panel(top, Axis::Linear), Legend::LowerRight);
        // No data: the default corner.
        assert_eq!(panel(Vec::new(), Axis::Linear), Legend::UpperRight);
    }

    /// A log axis labels all its ticks in one format: plain numbers when every
    /// label is plain, powers of ten otherwise (energy_haff had 1, 0.1, 0.01, 1e-3).
    #[test]
    fn log_axes_label_in_one_format() {
        let energy: Vec<String> = (0..8)
            .map(|k| log_tick(10f64.powi(-k), 1e-7, 1.0))
            .collect();
        assert_eq!(
            energy,
            [
                "10⁰", "10⁻¹", "10⁻²", "10⁻³", "10⁻⁴", "10⁻⁵", "10⁻⁶", "10⁻⁷"
            ]
        );
        assert_eq!(log_tick(2e-3, 1e-7, 1.0), "2·10⁻³");
        assert_eq!(log_tick(5e7, 1e6, 1e8), "5·10⁷");
        let plain: Vec<String> = [0.1, 0.2, 1.0, 10.0, 50.0]
            .iter()
            .map(|&v| log_tick(v, 0.1, 100.0))
            .collect();
        assert_eq!(plain, ["0.1", "0.2", "1", "10", "50"]);
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(0.25), "0.25");
        assert_eq!(tick(2_000_000.0), "2e6");
        assert_eq!(tick(1.5e6), "1.5e6");
        assert_eq!(tick(1e-4), "1e-4");
        assert_eq!(tick(100.0), "100");
    }
}
