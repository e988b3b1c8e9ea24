//! The charts of a run, and where and when it ran.

use crate::plot::{self, Panel, Series, Style};
use dembond_engine::model::{Fixity, Model};
pub use dembond_engine::output::{csv, parse_csv, write_atomic};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// Write `data` to `path` atomically ([`write_atomic`]); an error names the path.
pub fn write_file(path: &Path, data: &[u8]) -> Result<(), String> {
    write_atomic(path, data).map_err(|e| format!("{}: {e}", path.display()))
}

/// Rename `from` to `to`; an error names both.
pub fn rename(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::rename(from, to).map_err(|e| format!("{} -> {}: {e}", from.display(), to.display()))
}

/// A line chart of several series into an SVG file (one panel).
pub fn line_chart(
    path: &Path,
    title: &str,
    x: &str,
    y: &str,
    series: Vec<Series>,
) -> Result<(), String> {
    crate::plot::write_svg(
        path,
        &[Panel {
            title: title.into(),
            x_label: x.into(),
            y_label: y.into(),
            series,
        }],
    )
}

/// What a crack picture draws of the specimen besides its particles and bonds.
#[derive(Clone, Copy, Debug)]
pub enum Specimen {
    /// The tension specimen: its held particles are the grips.
    Tension,
    /// A notched beam (three-point bending): the notch, `notch` m long, at x = `mid` m from the
    /// bottom; its held particles within a depth of mid-span are the platen's, the others the
    /// supports'.
    Beam {
        /// Mid-span (m).
        mid: f64,
        /// Notch length a (m).
        notch: f64,
        /// Span between the supports (m).
        span: f64,
    },
}

/// The bounding box of the particles: ([x_lo, y_lo], [x_hi, y_hi]) (m).
pub fn bounds(model: &Model) -> ([f64; 2], [f64; 2]) {
    let p = &model.particles;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (x, r) in p.x.iter().zip(&p.r) {
        for d in 0..2 {
            lo[d] = lo[d].min(x[d] - r);
            hi[d] = hi[d].max(x[d] + r);
        }
    }
    (lo, hi)
}

/// Colour of the held particles (platen, supports, grips).
const HELD: RGBColor = RGBColor(30, 90, 200);
const MAGENTA: RGBColor = RGBColor(220, 0, 220);

/// The crack picture (Fig. 10 / Fig. 16): particles in grey, held ones (platen, supports, grips)
/// filled blue, broken bonds in red, partially softened bonds in magenta, more opaque the larger
/// their damage D_f; a beam's notch in black, a triangle under each support and an arrow on the
/// platen. The legend sits below the specimen.
pub fn crack_picture(
    path: &Path,
    model: &Model,
    title: &str,
    specimen: Specimen,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| format!("{}: {e}", path.display());
    let (mut lo, mut hi) = bounds(model);
    if let Specimen::Beam { .. } = specimen {
        // Room for the supports' triangles below and the platen's arrow above.
        let depth = hi[1] - lo[1];
        lo[1] -= 0.1 * depth;
        hi[1] += 0.2 * depth;
    }
    let labels = legend(specimen);
    let entries: Vec<plot::Entry> = labels
        .iter()
        .map(|(label, style, color)| plot::Entry {
            label,
            style: *style,
            color: *color,
        })
        .collect();
    let width = 1400u32;
    let legend_h = plot::legend_height(
        &entries.iter().map(|e| e.label).collect::<Vec<_>>(),
        width - 40,
    );
    let scale = (width as f64 - 40.0) / (hi[0] - lo[0]);
    let plot_h = ((hi[1] - lo[1]) * scale + 80.0) as u32;
    let root = SVGBackend::new(path, (width, plot_h + legend_h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, strip) = root.split_vertically(plot_h);
    let mut chart = ChartBuilder::on(&top)
        .caption(title, ("sans-serif", 18))
        .margin(20)
        .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])
        .map_err(e)?;
    draw_particles_and_bonds(&mut chart, model, scale)?;
    if let Specimen::Beam { mid, notch, span } = specimen {
        draw_beam_marks(&mut chart, model, mid, notch, span)?;
    }
    plot::draw_legend(&strip.margin(0, 0, 20, 20), &entries)?;
    root.present().map_err(e)
}

type Picture<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The legend of a crack picture: label, symbol and colour of each entry.
fn legend(specimen: Specimen) -> Vec<(String, Style, RGBColor)> {
    let mut v = vec![
        ("broken bond".to_string(), Style::Line, RED),
        (
            "partially softened bond (opacity ~ D_f)".into(),
            Style::Line,
            MAGENTA,
        ),
    ];
    match specimen {
        Specimen::Tension => v.push(("grips (held particles)".into(), Style::Markers, HELD)),
        Specimen::Beam { .. } => {
            v.push(("notch (no bonds across)".into(), Style::Line, BLACK));
            v.push((
                "platen (arrow) and supports (triangles): held particles".into(),
                Style::Markers,
                HELD,
            ));
        }
    }
    v
}

/// The particles (the held ones filled) and the damaged bonds.
fn draw_particles_and_bonds(chart: &mut Picture, model: &Model, scale: f64) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let p = &model.particles;
    let grey = RGBColor(200, 200, 200);
    let held = |q: usize| p.fixity[q] != Fixity::Free;
    let circle = |q: usize| {
        let style = if held(q) {
            HELD.filled()
        } else {
            grey.stroke_width(1)
        };
        Circle::new(
            (p.x[q][0], p.x[q][1]),
            ((p.r[q] * scale) as i32).max(1),
            style,
        )
    };
    chart.draw_series((0..p.len()).map(circle)).map_err(e)?;
    let b = &model.bonds;
    let segment = |k: usize| {
        let (a, c) = (b.i[k] as usize, b.j[k] as usize);
        vec![(p.x[a][0], p.x[a][1]), (p.x[c][0], p.x[c][1])]
    };
    let softened = (0..b.len()).filter(|&k| !b.state(k).is_broken() && b.state(k).damage > 0.0);
    chart
        .draw_series(softened.map(|k| {
            let d = b.state(k).damage;
            PathElement::new(segment(k), MAGENTA.mix(0.15 + 0.85 * d).stroke_width(2))
        }))
        .map_err(e)?;
    let broken = (0..b.len()).filter(|&k| b.state(k).is_broken());
    chart
        .draw_series(broken.map(|k| PathElement::new(segment(k), RED.stroke_width(3))))
        .map_err(e)?;
    Ok(())
}

/// A beam's notch (a black line from the bottom at mid-span, `notch` m up), a triangle under
/// each support (at mid-span ± `span`/2, below its held particles) and a bar with an arrow over
/// the platen's held particles.
fn draw_beam_marks(
    chart: &mut Picture,
    model: &Model,
    mid: f64,
    notch: f64,
    span: f64,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let p = &model.particles;
    let (lo, hi) = bounds(model);
    let depth = hi[1] - lo[1];
    // The beam's bottom at mid-span (it deflects there).
    let bottom = (0..p.len())
        .filter(|&q| (p.x[q][0] - mid).abs() < 2.0 * p.r[q])
        .map(|q| p.x[q][1] - p.r[q])
        .fold(f64::INFINITY, f64::min);
    let notch_line = vec![(mid, bottom), (mid, bottom + notch)];
    chart
        .draw_series([PathElement::new(notch_line, BLACK.stroke_width(4))])
        .map_err(e)?;
    let held: Vec<usize> = (0..p.len())
        .filter(|&q| p.fixity[q] != Fixity::Free)
        .collect();
    // Each group: its span in x and its lowest (supports) or highest (platen) edge.
    let group = |keep: &dyn Fn(usize) -> bool, upper: bool| {
        let g: Vec<usize> = held.iter().copied().filter(|&q| keep(q)).collect();
        let x0 = g
            .iter()
            .map(|&q| p.x[q][0] - p.r[q])
            .fold(f64::INFINITY, f64::min);
        let x1 = g
            .iter()
            .map(|&q| p.x[q][0] + p.r[q])
            .fold(f64::NEG_INFINITY, f64::max);
        let edge = g
            .iter()
            .map(|&q| p.x[q][1] + if upper { p.r[q] } else { -p.r[q] });
        let y = if upper {
            edge.fold(f64::NEG_INFINITY, f64::max)
        } else {
            edge.fold(f64::INFINITY, f64::min)
        };
        (!g.is_empty()).then_some((x0, x1, y))
    };
    let (h, w) = (0.07 * depth, 0.05 * depth);
    for left in [true, false] {
        // The supports lie 2 D either side of mid-span, the platen at it.
        let below = |q: usize| (p.x[q][0] - mid).abs() > depth && (p.x[q][0] < mid) == left;
        if let Some((_, _, y)) = group(&below, false) {
            let c = mid + if left { -0.5 * span } else { 0.5 * span };
            let tri = vec![(c, y), (c - w, y - h), (c + w, y - h)];
            chart
                .draw_series([Polygon::new(tri, BLACK.filled())])
                .map_err(e)?;
        }
    }
    if let Some((x0, x1, y)) = group(&|q| (p.x[q][0] - mid).abs() <= depth, true) {
        let top = y + 0.03 * depth;
        chart
            .draw_series([Rectangle::new([(x0, y), (x1, top)], BLACK.filled())])
            .map_err(e)?;
        let c = 0.5 * (x0 + x1);
        let shaft = vec![(c, top + 0.15 * depth), (c, top + 0.05 * depth)];
        chart
            .draw_series([PathElement::new(shaft, BLACK.stroke_width(3))])
            .map_err(e)?;
        let head = vec![
            (c, top),
            (c - 0.3 * w, top + 0.06 * depth),
            (c + 0.3 * w, top + 0.06 * depth),
        ];
        chart
            .draw_series([Polygon::new(head, BLACK.filled())])
            .map_err(e)?;
    }
    Ok(())
}

/// Where and when a study ran (for the report).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Provenance {
    /// The command line.
    pub command: String,
    /// UTC date and time.
    pub date: String,
    /// CPU model and logical cores.
    pub machine: String,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock time of the whole study (s).
    pub wall_s: f64,
}

impl Provenance {
    /// This process's command line, the date now, the machine, and the wall time since `start`.
    pub fn since(start: std::time::Instant) -> Provenance {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|t| {
                t.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|s| s.trim().to_string())
            })
            .unwrap_or_else(|| "unknown CPU".into());
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let date = std::process::Command::new("date")
            .args(["-u", "+%Y-%m-%d %H:%M UTC"])
            .output()
            .ok()
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
            .unwrap_or_default();
        Provenance {
            command: std::env::args().collect::<Vec<_>>().join(" "),
            date,
            machine: format!("{cpu}, {cores} logical cores"),
            threads: rayon::current_num_threads(),
            wall_s: start.elapsed().as_secs_f64(),
        }
    }
}
