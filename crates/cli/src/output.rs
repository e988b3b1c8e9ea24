//! The charts of a run, and where and when it ran.

use crate::plot::{Panel, Series};
use dembond_engine::model::Model;
pub use dembond_engine::output::{csv, parse_csv, write_atomic};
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

/// The crack picture (Fig. 10 / Fig. 16): particles in grey, broken bonds in red, partially
/// softened bonds in magenta, more opaque the larger their damage D_f. An error names the path.
pub fn crack_picture(path: &Path, model: &Model, title: &str) -> Result<(), String> {
    draw_cracks(path, model, title).map_err(|e| format!("{}: {e}", path.display()))
}

fn draw_cracks(path: &Path, model: &Model, title: &str) -> Result<(), String> {
    let p = &model.particles;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (x, r) in p.x.iter().zip(&p.r) {
        for d in 0..2 {
            lo[d] = lo[d].min(x[d] - r);
            hi[d] = hi[d].max(x[d] + r);
        }
    }
    let width = 1400u32;
    let scale = (width as f64 - 40.0) / (hi[0] - lo[0]);
    let height = ((hi[1] - lo[1]) * scale + 80.0) as u32;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(20)
        .build_cartesian_2d(lo[0]..hi[0], lo[1]..hi[1])
        .map_err(|e| e.to_string())?;
    let grey = RGBColor(200, 200, 200);
    chart
        .draw_series(p.x.iter().zip(&p.r).map(|(x, r)| {
            Circle::new(
                (x[0], x[1]),
                ((r * scale) as i32).max(1),
                grey.stroke_width(1),
            )
        }))
        .map_err(|e| e.to_string())?;
    let b = &model.bonds;
    let segment = |k: usize| {
        let (a, c) = (b.i[k] as usize, b.j[k] as usize);
        vec![(p.x[a][0], p.x[a][1]), (p.x[c][0], p.x[c][1])]
    };
    let magenta = RGBColor(220, 0, 220);
    let softened = (0..b.len()).filter(|&k| !b.state(k).is_broken() && b.state(k).damage > 0.0);
    chart
        .draw_series(softened.map(|k| {
            let d = b.state(k).damage;
            PathElement::new(segment(k), magenta.mix(0.15 + 0.85 * d).stroke_width(2))
        }))
        .map_err(|e| e.to_string())?
        .label("partially softened (opacity ~ D_f)")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], magenta));
    let broken = (0..b.len()).filter(|&k| b.state(k).is_broken());
    chart
        .draw_series(broken.map(|k| PathElement::new(segment(k), RED.stroke_width(3))))
        .map_err(|e| e.to_string())?
        .label("broken")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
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
