//! The charts' one look: SVG charts (plotters' SVG backend, no system fonts needed) whose legend
//! sits in a strip below the plotting area, so that it never covers data. Our results are solid
//! (lines, filled circles); the paper's published values are hollow triangles or dashed lines,
//! labelled "paper"; each law keeps its colour in every chart ([`law_color`]).

use plotters::coord::Shift;
use plotters::element::{ComposedElement, DashedPathElement};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points (ours).
    Line,
    /// Filled circles (ours).
    Markers,
    /// Hollow triangles: values published in the paper.
    Paper,
    /// A dashed line through the points: a curve or level published in the paper, or a target.
    PaperLine,
}

/// One named series.
pub struct Series {
    /// Legend label (empty: no legend entry).
    pub label: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
    /// Its colour (`None`: the next of the palette).
    pub color: Option<RGBColor>,
}

impl Series {
    fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            color: None,
        }
    }

    /// A curve through the points.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, Style::Line)
    }

    /// The points as filled markers.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, Style::Markers)
    }

    /// The paper's published values, as hollow triangles.
    pub fn paper(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, Style::Paper)
    }

    /// A published curve or level, or a target, as a dashed line.
    pub fn paper_line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self::new(label, points, Style::PaperLine)
    }

    /// The same series in colour `c`.
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = Some(c);
        self
    }
}

/// One chart panel.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label, with its unit.
    pub x_label: String,
    /// y-axis label, with its unit.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
}

/// The palette, in order, for series without a colour of their own.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// The experiment's and the targets' colour.
pub const REFERENCE: RGBColor = RGBColor(0, 0, 0);

/// The colour of a law (by key) in every chart: contact bond blue, linear softening red,
/// exponential softening green; anything else the reference black.
pub fn law_color(law: &str) -> RGBColor {
    match law {
        "contact_bond" => PALETTE[0],
        "linear_softening" => PALETTE[1],
        "exponential_softening" => PALETTE[2],
        _ => REFERENCE,
    }
}

/// The name of a law (by key) in charts and reports: "contact bond", "linear softening",
/// "exponential softening".
pub fn law_label(law: &str) -> &'static str {
    match law {
        "contact_bond" => "contact bond",
        "linear_softening" => "linear softening",
        _ => "exponential softening",
    }
}

/// Each series' colour: its own, or the next of the palette among those without one.
fn colors(series: &[Series]) -> Vec<RGBColor> {
    let mut next = 0;
    series
        .iter()
        .map(|s| {
            s.color.unwrap_or_else(|| {
                next += 1;
                PALETTE[(next - 1) % PALETTE.len()]
            })
        })
        .collect()
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        1.0f64.max(hi.abs() * 0.1)
    };
    (lo - pad)..(hi + pad)
}

const FONT: &str = "sans-serif";
const TITLE_SIZE: u32 = 18;
const LEGEND_SIZE: u32 = 15;
const LEGEND_ROW: i32 = 19;
const LEGEND_SYMBOL: i32 = 30;
const LEGEND_GAP: i32 = 18;
const LEGEND_PAD: i32 = 8;

/// A rough width (px) of `text` in the legend's font, a little wide (the SVG viewer has the
/// real one; plotters writes a font size of `LEGEND_SIZE`/1.24).
fn text_width(text: &str) -> i32 {
    (text.chars().count() as f64 * LEGEND_SIZE as f64 / 1.24 * 0.6).ceil() as i32
}

/// How a legend of these labels fits `width` px: columns, column width and height (px).
fn legend_layout(labels: &[&str], width: i32) -> (usize, i32, i32) {
    if labels.is_empty() {
        return (1, width, 0);
    }
    let entry = labels
        .iter()
        .map(|l| LEGEND_SYMBOL + text_width(l) + LEGEND_GAP)
        .max()
        .unwrap_or(0);
    let columns = ((width - 2 * LEGEND_PAD) / entry.max(1)).clamp(1, labels.len() as i32) as usize;
    let rows = labels.len().div_ceil(columns) as i32;
    (columns, entry, rows * LEGEND_ROW + 2 * LEGEND_PAD)
}

/// The legend's height (px) for these labels in a strip `width` px wide.
pub fn legend_height(labels: &[&str], width: u32) -> u32 {
    legend_layout(labels, width as i32).2 as u32
}

/// One legend entry: a label, the style of its symbol and its colour.
pub struct Entry<'a> {
    /// The label.
    pub label: &'a str,
    /// The symbol's style.
    pub style: Style,
    /// The symbol's colour.
    pub color: RGBColor,
}

/// Draw the legend of `entries` in the strip `area`, in rows of as many columns as fit.
pub fn draw_legend(area: &DrawingArea<SVGBackend, Shift>, entries: &[Entry]) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let width = area.dim_in_pixel().0 as i32;
    let labels: Vec<&str> = entries.iter().map(|e| e.label).collect();
    let (columns, entry_w, _) = legend_layout(&labels, width);
    let text =
        TextStyle::from((FONT, LEGEND_SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, entry) in entries.iter().enumerate() {
        let x = LEGEND_PAD + (k % columns) as i32 * entry_w;
        let y = LEGEND_PAD + (k / columns) as i32 * LEGEND_ROW + LEGEND_ROW / 2;
        let c = entry.color;
        let (a, b) = ((x + 2, y), (x + LEGEND_SYMBOL - 8, y));
        match entry.style {
            Style::Line => area.draw(&PathElement::new(vec![a, b], c.stroke_width(2))),
            Style::PaperLine => {
                area.draw(&DashedPathElement::new(vec![a, b], 5, 3, c.stroke_width(2)))
            }
            Style::Markers => area.draw(&Circle::new((x + 11, y), 4, c.filled())),
            Style::Paper => area.draw(&triangle((x + 11, y), c)),
        }
        .map_err(e)?;
        area.draw(&Text::new(
            entry.label.to_string(),
            (x + LEGEND_SYMBOL, y),
            text.clone().color(&BLACK),
        ))
        .map_err(e)?;
    }
    Ok(())
}

/// A triangle drawn in pixels about a point.
type Triangle<C, DB> = ComposedElement<C, DB, Polygon<(i32, i32)>, PathElement<(i32, i32)>>;

/// The paper's marker at `p`: a hollow triangle, faintly tinted (what lies under it shows
/// through).
fn triangle<C, DB: DrawingBackend>(p: C, color: RGBColor) -> Triangle<C, DB> {
    let pts = vec![(0, -7), (6, 4), (-6, 4), (0, -7)];
    EmptyElement::at(p)
        + Polygon::new(pts.clone(), color.mix(0.15).filled())
        + PathElement::new(pts, color.stroke_width(2))
}

/// The legend entries of `series`, with their colours.
fn entries<'a>(series: &'a [Series], colors: &[RGBColor]) -> Vec<Entry<'a>> {
    series
        .iter()
        .zip(colors)
        .filter(|(s, _)| !s.label.is_empty())
        .map(|(s, &color)| Entry {
            label: s.label.as_str(),
            style: s.style,
            color,
        })
        .collect()
}

/// Draw `series` (colours `colors`) on `chart`, only their points that `keep`: the lines first,
/// then the markers, so that no line hides a marker.
fn draw_all<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    series: &[Series],
    colors: &[RGBColor],
    keep: &dyn Fn(&(f64, f64)) -> bool,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let lines_first = [Style::Line, Style::PaperLine, Style::Markers, Style::Paper];
    for style in lines_first {
        for (s, &c) in series.iter().zip(colors).filter(|(s, _)| s.style == style) {
            let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(keep).collect();
            match style {
                Style::Line => chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .map(|_| ()),
                Style::PaperLine => chart
                    .draw_series(DashedLineSeries::new(pts, 7, 4, c.stroke_width(2)))
                    .map(|_| ()),
                Style::Markers => chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 4, c.filled())))
                    .map(|_| ()),
                Style::Paper => chart
                    .draw_series(pts.into_iter().map(|p| triangle(p, c)))
                    .map(|_| ()),
            }
            .map_err(e)?;
        }
    }
    Ok(())
}

/// Width (px) of one panel of [`write_svg`], and the height of its plot (the legend adds its own).
const PANEL: (u32, u32) = (500, 420);

/// Margin (px) around each plot and its legend.
const MARGIN: u32 = 12;

/// The legend strip of `area` below a plot of height `plot_h`, within the margins.
fn legend_strip<'a>(
    area: &DrawingArea<SVGBackend<'a>, Shift>,
    plot_h: u32,
) -> (
    DrawingArea<SVGBackend<'a>, Shift>,
    DrawingArea<SVGBackend<'a>, Shift>,
) {
    let (plot, legend) = area.split_vertically(plot_h);
    let m = MARGIN as i32;
    (plot, legend.margin(0, 0, m, m))
}

/// The labels of the series that have one (a series without a label has no legend entry).
fn labels(series: &[Series]) -> Vec<&str> {
    series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect()
}

/// Draw one panel on `area`: its plot `plot_h` px high, its legend below.
fn draw_panel(
    area: &DrawingArea<SVGBackend, Shift>,
    panel: &Panel,
    plot_h: u32,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let (plot, legend) = legend_strip(area, plot_h);
    let all = || panel.series.iter().flat_map(|s| s.points.iter());
    let (xs, ys) = (range(all().map(|p| p.0)), range(all().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&plot)
        .caption(&panel.title, (FONT, TITLE_SIZE))
        .margin(MARGIN)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(xs, ys)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .draw()
        .map_err(e)?;
    let colors = colors(&panel.series);
    draw_all(&mut chart, &panel.series, &colors, &|_| true)?;
    draw_legend(&legend, &entries(&panel.series, &colors))
}

/// Draw the panels side by side into an SVG file, each with its legend below its plot.
pub fn write_svg(path: &Path, panels: &[Panel]) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("{}: {e}", path.display());
    let n = panels.len().max(1);
    let legend_h = panels
        .iter()
        .map(|p| legend_height(&labels(&p.series), PANEL.0 - 2 * MARGIN))
        .max()
        .unwrap_or(0);
    let size = (PANEL.0 * n as u32, PANEL.1 + legend_h);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    for (panel, area) in panels.iter().zip(root.split_evenly((1, n)).iter()) {
        draw_panel(area, panel, PANEL.1)?;
    }
    root.present().map_err(e)
}

/// The decades that hold `values` (those positive and finite).
fn decades(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return 1e-3..1.0;
    }
    let floor = lo.log10().floor();
    10f64.powf(floor)..10f64.powf(hi.log10().ceil().max(floor + 1.0))
}

/// One chart with logarithmic axes (error against cost): `series` as in [`write_svg`]; values
/// that are not positive and finite are left out.
pub fn write_loglog_svg(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: Vec<Series>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("{}: {e}", path.display());
    let (width, plot_h) = (640, 480);
    let legend_h = legend_height(&labels(&series), width - 2 * MARGIN);
    let root = SVGBackend::new(path, (width, plot_h + legend_h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (plot, legend) = legend_strip(&root, plot_h);
    let positive = |p: &(f64, f64)| [p.0, p.1].iter().all(|v| v.is_finite() && *v > 0.0);
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (xs, ys) = (decades(all().map(|p| p.0)), decades(all().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, (FONT, TITLE_SIZE))
        .margin(MARGIN)
        .margin_right(36)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xs.log_scale(), ys.log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels(6)
        .x_label_formatter(&|v| format!("{v}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(e)?;
    let colors = colors(&series);
    draw_all(&mut chart, &series, &colors, &positive)?;
    draw_legend(&legend, &entries(&series, &colors))?;
    root.present().map_err(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_takes_as_many_columns_as_fit_and_grows_by_rows() {
        let short = ["a", "b", "c", "d"];
        let (columns, _, h) = legend_layout(&short, 476);
        assert_eq!(columns, 4);
        let long = ["a label long enough that only one of it fits the strip at all"; 3];
        let (columns, _, h3) = legend_layout(&long, 476);
        assert_eq!(columns, 1);
        assert!(h3 > h);
        assert_eq!(legend_layout(&[], 476).2, 0);
    }

    #[test]
    fn a_charts_legend_lies_below_its_plot() {
        let path = std::env::temp_dir().join(format!("dembond_plot_{}.svg", std::process::id()));
        let series = vec![
            Series::line("ours", vec![(0.0, 0.0), (1.0, 1.0)]),
            Series::paper("paper", vec![(0.5, 0.6)]).color(law_color("contact_bond")),
            Series::paper_line("target", vec![(0.0, 0.9), (1.0, 0.9)]).color(REFERENCE),
        ];
        let panel = Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series,
        };
        write_svg(&path, &[panel]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).ok();
        // The legend's labels lie below the plot (y past its height).
        let at = svg.find(">\npaper\n<").expect("the paper's label is drawn");
        let tag = &svg[svg[..at].rfind("<text").unwrap()..at];
        let y: f64 = tag
            .split("y=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(y > PANEL.1 as f64, "legend label at y = {y}");
        // The line, the triangle, the dashes and the legend's symbols.
        assert!(svg.matches("<polyline").count() > 4);
    }
}
