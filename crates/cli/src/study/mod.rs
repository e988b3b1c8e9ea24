//! Accuracy against cost: `dembond study NAME --out DIR [--quick]`.
//!
//! Each study runs one method at several settings, measures an error against a reference and a
//! cost, and writes `DIR/NAME/points.csv`, `DIR/NAME/pareto.svg` (error against cost, log-log,
//! the Pareto front joined: the settings no other setting beats on both) and `DIR/NAME/report.md`.
//!
//! - `newton`: the inversion of Eq. (15) (method, tolerance, iteration cap): the largest relative
//!   error in κ (u_α on the strength curve) over the softening branch, against ns per inversion.
//! - `timestep`: the time step as a fraction f of the estimated critical one (0.1 … 2) on the small
//!   tension specimen: the energy-balance residual and the peak-stress change from f = 0.1, against
//!   wall time. Above the stability limit the driver stops the run (listed, not charted).
//! - `rate`: the loading velocity, on the small tension specimen and on a D = 50 mm beam: the peak
//!   error against the slowest run, and the kinetic/elastic ratio that tells a user the run was
//!   quasi-static, against wall time.
//! - `radius`: the mean particle radius of a D = 100 mm beam (exponential law, the size-dependency
//!   parameters): the K_IC error against the finest radius, against wall time.
//! - `graded`: fine particles only in a band around the ligament, coarse ones elsewhere: the
//!   peak-load error against the uniform fine beam whose band the graded beams share, against
//!   wall time; band widths, with and without the seams bonded (`graded.seam_bond_gap`), the
//!   graded packing generated on its own, and uniform coarse beams.
//!
//! This file holds what the studies share (a setting's point, the Pareto front, the files of a
//! study, the runs of the small tension specimen and of the beams) and [`run`]; one file per
//! study, re-exported here.

use crate::output;
use crate::paper::{self, StudyOptions};
use crate::plot::{self, Series};
use crate::tension;
use dembond_engine::bending::BendingResult;
use dembond_engine::scene::Scene;
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

mod graded;
mod newton;
mod radius;
mod rate;
mod timestep;

pub use graded::*;
pub use newton::*;
pub use radius::*;
pub use rate::*;
pub use timestep::*;

/// The small tension specimen of the studies (and of the tests): 60 × 30 mm, R = 1–1.6 mm,
/// about 250 disks, the paper's law and materials. Its runs take seconds.
pub const SMALL_TENSION: &str = include_str!("../../../../scenes/small_tension.toml");

/// One setting of a study.
#[derive(Clone, Debug)]
pub struct Point {
    /// What was set, for the table and the CSV.
    pub label: String,
    /// The setting's value (the study's knob).
    pub setting: f64,
    /// Error against the study's reference (dimensionless, relative).
    pub error: f64,
    /// Cost: wall time (s) or ns per call.
    pub cost: f64,
    /// Further figures of the setting (name, value), for the CSV and the table.
    pub extra: Vec<(String, f64)>,
    /// Why the setting has no error (an unstable run); charted points have none.
    pub failed: Option<String>,
}

/// Indices of the Pareto front: the settings that no other has both a smaller error and a
/// smaller cost than (ties count as beaten by an earlier equal point), in order of cost.
pub fn pareto_front(points: &[Point]) -> Vec<usize> {
    let mut ok: Vec<usize> = (0..points.len()).filter(|&k| charted(&points[k])).collect();
    ok.sort_by(|&a, &b| {
        points[a]
            .cost
            .total_cmp(&points[b].cost)
            .then(points[a].error.total_cmp(&points[b].error))
    });
    let mut front = vec![];
    let mut best = f64::INFINITY;
    for k in ok {
        if points[k].error < best {
            best = points[k].error;
            front.push(k);
        }
    }
    front
}

/// A finished study, ready to write.
pub struct Study {
    /// Folder and key (`newton`, ...).
    pub key: &'static str,
    /// Chart title.
    pub title: String,
    /// What the error is.
    pub error_label: String,
    /// What the cost is, with its unit.
    pub cost_label: String,
    /// The settings.
    pub points: Vec<Point>,
    /// Lines for the report: the reference, the scene, what to read from the chart.
    pub notes: Vec<String>,
}

/// Whether a point goes on the chart and the front: it ran, and its error is positive (a zero
/// error is the study's own reference, or exact to round-off: a log axis has no zero).
fn charted(p: &Point) -> bool {
    p.failed.is_none() && p.error.is_finite() && p.error > 0.0
}

/// A figure for the report: integers as integers, the rest to four decimals or in e-notation.
fn figure(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e9 {
        format!("{v:.0}")
    } else if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// Write `DIR/KEY/points.csv`, `pareto.svg` and `report.md`; returns the report's text.
pub fn write(dir: &Path, study: &Study) -> Result<String, String> {
    let dir = dir.join(study.key);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let front = pareto_front(&study.points);
    let extra_names: Vec<String> = study
        .points
        .iter()
        .flat_map(|p| p.extra.iter().map(|(n, _)| n.clone()))
        .fold(vec![], |mut acc, n| {
            if !acc.contains(&n) {
                acc.push(n);
            }
            acc
        });
    let csv = points_csv(study, &front, &extra_names);
    output::write_file(&dir.join("points.csv"), csv.as_bytes())?;
    let xy = |p: &Point| (p.cost, p.error);
    let all: Vec<(f64, f64)> = study.points.iter().filter(|p| charted(p)).map(xy).collect();
    let front_xy: Vec<(f64, f64)> = front.iter().map(|&k| xy(&study.points[k])).collect();
    plot::write_loglog_svg(
        &dir.join("pareto.svg"),
        &study.title,
        &study.cost_label,
        &study.error_label,
        vec![
            Series::markers("settings", all),
            Series::line("Pareto front", front_xy),
        ],
    )?;
    let md = report_md(study, &front, &extra_names);
    output::write_file(&dir.join("report.md"), md.as_bytes())?;
    Ok(md)
}

/// `points.csv`: one line per setting, its extra figures in the columns `extra_names`; `front`
/// is the Pareto front.
fn points_csv(study: &Study, front: &[usize], extra_names: &[String]) -> String {
    let mut header = vec!["label", "setting", "error", "cost", "pareto", "failed"];
    header.extend(extra_names.iter().map(|s| s.as_str()));
    let mut csv = header.join(",") + "\n";
    for (k, p) in study.points.iter().enumerate() {
        let _ = write!(
            csv,
            "\"{}\",{:e},{:e},{:e},{},\"{}\"",
            p.label,
            p.setting,
            p.error,
            p.cost,
            front.contains(&k) as u8,
            p.failed.clone().unwrap_or_default()
        );
        for n in extra_names {
            let v = p.extra.iter().find(|(m, _)| m == n).map(|(_, v)| *v);
            let _ = write!(csv, ",{}", v.map(|v| format!("{v:e}")).unwrap_or_default());
        }
        csv.push('\n');
    }
    csv
}

/// `report.md`: the study's notes and its table of settings, with the chart.
fn report_md(study: &Study, front: &[usize], extra_names: &[String]) -> String {
    let mut md = format!("## {}\n\n", study.title);
    let run = output::Provenance::since(Instant::now());
    let _ = writeln!(
        md,
        "Run on {}, {}: `{}`.\n",
        run.date, run.machine, run.command
    );
    for n in &study.notes {
        let _ = writeln!(md, "{n}");
    }
    md.push('\n');
    let _ = write!(
        md,
        "| setting | {} | {} | Pareto |",
        study.error_label, study.cost_label
    );
    for n in extra_names {
        let _ = write!(md, " {n} |");
    }
    md.push_str("\n|---|---|---|---|");
    for _ in extra_names {
        md.push_str("---|");
    }
    md.push('\n');
    for (k, p) in study.points.iter().enumerate() {
        let error = match &p.failed {
            Some(why) => why.clone(),
            None if p.error == 0.0 => "0 (reference)".into(),
            None => format!("{:.3e}", p.error),
        };
        let _ = write!(
            md,
            "| {} | {error} | {} | {} |",
            p.label,
            figure(p.cost),
            if front.contains(&k) { "yes" } else { "" }
        );
        for n in extra_names {
            let v = p.extra.iter().find(|(m, _)| m == n).map(|(_, v)| *v);
            let _ = write!(md, " {} |", v.map(figure).unwrap_or_default());
        }
        md.push('\n');
    }
    let _ = writeln!(md, "\n![{}](pareto.svg)", study.title);
    md
}

/// Run the small tension scene `text` (`label` names its folder); returns the summary and the
/// error when the driver stopped it.
fn tension_run(
    out: &Path,
    label: &str,
    text: &str,
) -> Result<Result<tension::Summary, String>, String> {
    let scene = Scene::parse(text).map_err(|e| e.to_string())?;
    let opts = tension::RunOptions {
        out: out.join("runs").join(label),
        quiet: true,
        ..Default::default()
    };
    Ok(tension::run(text, &scene, &opts))
}

/// `text` with `key = value` of `[table]` replaced.
fn with(text: &str, table: &str, key: &str, value: toml::Value) -> String {
    let mut t: toml::Table = text.parse().expect("scene parses");
    if let Some(tab) = t.get_mut(table).and_then(|v| v.as_table_mut()) {
        tab.insert(key.into(), value);
    }
    toml::to_string(&t).expect("serializes")
}

/// One run of a sweep: the value, the run's summary (or the driver's error) and its wall time (s).
type SweepRun = (f64, Result<tension::Summary, String>, f64);

/// The small tension specimen run once per value of `[table] key` (with `extra` keys set too),
/// each in `out/runs/PREFIX<value>`.
fn tension_sweep(
    out: &Path,
    prefix: &str,
    (table, key): (&str, &str),
    values: &[f64],
    extra: &[(&str, &str, toml::Value)],
) -> Result<Vec<SweepRun>, String> {
    let mut runs = vec![];
    let texts: Vec<String> = values
        .iter()
        .map(|&v| {
            let mut text = with(SMALL_TENSION, table, key, toml::Value::Float(v));
            for (t, k, value) in extra {
                text = with(&text, t, k, value.clone());
            }
            text
        })
        .collect();
    let weights = texts
        .iter()
        .map(|t| Scene::parse(t).map_or(1.0, |s| paper::tension_seconds(&s)))
        .collect();
    let stage = crate::progress::Stage::items(prefix.trim_end_matches('_'), "runs", weights, false);
    for (k, (&v, text)) in values.iter().zip(&texts).enumerate() {
        let start = Instant::now();
        stage.item_started(k);
        let r = tension_run(out, &format!("{prefix}{v}"), text)?;
        let wall = start.elapsed().as_secs_f64();
        stage.item_done(k, &format!("{prefix}{v}: {wall:.1} s"));
        runs.push((v, r, wall));
    }
    stage.finish();
    Ok(runs)
}

/// Run beams over the cores (their files in `out/runs/`, their progress as the stage `stage`),
/// in the order given.
fn run_beams(out: &Path, stage: &str, jobs: Vec<paper::Job>) -> Result<Vec<BendingResult>, String> {
    let opts = StudyOptions {
        out: out.to_path_buf(),
        ..StudyOptions::default()
    };
    paper::run_jobs(stage, jobs, &[], &opts)
}

fn beam_point(label: String, setting: f64, r: &BendingResult, reference: f64) -> Point {
    Point {
        label,
        setting,
        error: (r.peak_load_n - reference).abs() / reference,
        cost: r.wall_s,
        extra: vec![
            ("peak load (N)".into(), r.peak_load_n),
            ("K_IC (MPa m^0.5)".into(), r.kic_mpa_sqrt_m),
            ("particles".into(), r.n_particles as f64),
            (
                "K/U before the peak".into(),
                r.kinetic_over_elastic_max_prepeak,
            ),
        ],
        failed: None,
    }
}

/// `dembond study NAME`: run and write one study, or `all` of them with one index report.
pub fn run(name: &str, out: &Path, quick: bool) -> Result<(), String> {
    let names: Vec<&str> = match name {
        "all" => vec!["newton", "timestep", "rate", "radius", "graded"],
        n => vec![n],
    };
    for n in names {
        let start = Instant::now();
        let studies = match n {
            "newton" => vec![newton(quick)],
            "timestep" => vec![timestep(&out.join("timestep"), quick)?],
            "rate" => rate(&out.join("rate"), quick)?,
            "radius" => vec![radius(&out.join("radius"), quick)?],
            "graded" => vec![graded(&out.join("graded"), quick)?],
            other => {
                return Err(format!(
                    "unknown study {other:?}: newton, timestep, rate, radius, graded or all"
                ))
            }
        };
        for s in &studies {
            write(out, s)?;
        }
        eprintln!(
            "dembond: study {n} done in {:.0} s",
            start.elapsed().as_secs_f64()
        );
    }
    write_index(out, quick)
}

/// DIR/report.md: every study whose report is in DIR (this run's and earlier ones'), in order.
fn write_index(out: &Path, quick: bool) -> Result<(), String> {
    let mut report = String::from("# Accuracy against cost\n\n");
    let _ = writeln!(
        report,
        "`dembond study NAME --out {}{}` (each section from the last run of its study; wall times \
         on a shared {}-core machine).\n",
        out.display(),
        if quick { " --quick" } else { "" },
        rayon::current_num_threads()
    );
    for key in [
        "newton",
        "timestep",
        "rate_tension",
        "rate_bending",
        "radius",
        "graded",
    ] {
        if let Ok(md) = std::fs::read_to_string(out.join(key).join("report.md")) {
            let _ = writeln!(
                report,
                "{}",
                md.replace("](pareto.svg)", &format!("]({key}/pareto.svg)"))
            );
        }
    }
    output::write_file(&out.join("report.md"), report.as_bytes())
}
