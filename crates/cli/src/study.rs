//! Accuracy against cost (issue 6): `dembond study NAME --out DIR [--quick]`.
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

use crate::output;
use crate::paper::{self, StudyOptions};
use crate::plot::{self, Series};
use crate::tension;
use dembond::laws::curve::SofteningCurve;
use dembond::laws::exponential_softening::ExponentialCurve;
use dembond::laws::{InversionMethod, LawKind, Newton};
use dembond_engine::bending::BendingResult;
use dembond_engine::scene::Scene;
use std::fmt::Write;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// The small tension specimen of the studies (and of the tests): 60 × 30 mm, R = 1–1.6 mm,
/// about 250 disks, the paper's law and materials. Its runs take seconds.
pub const SMALL_TENSION: &str = include_str!("../../../scenes/small_tension.toml");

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
        for n in &extra_names {
            let v = p.extra.iter().find(|(m, _)| m == n).map(|(_, v)| *v);
            let _ = write!(csv, ",{}", v.map(|v| format!("{v:e}")).unwrap_or_default());
        }
        csv.push('\n');
    }
    let io = |e: std::io::Error| e.to_string();
    output::write_atomic(&dir.join("points.csv"), csv.as_bytes()).map_err(io)?;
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
    for n in &extra_names {
        let _ = write!(md, " {n} |");
    }
    md.push_str("\n|---|---|---|---|");
    for _ in &extra_names {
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
        for n in &extra_names {
            let v = p.extra.iter().find(|(m, _)| m == n).map(|(_, v)| *v);
            let _ = write!(md, " {} |", v.map(figure).unwrap_or_default());
        }
        md.push('\n');
    }
    let _ = writeln!(md, "\n![{}](pareto.svg)", study.title);
    output::write_atomic(&dir.join("report.md"), md.as_bytes()).map_err(io)?;
    Ok(md)
}

/// The Newton–Raphson study: methods, tolerances and caps of the inversion of Eq. (15).
pub fn newton(quick: bool) -> Study {
    let calls = if quick { 20_000 } else { 200_000 };
    // Section 3.1, α = 0: S = 35 kN, K = 33 GN/m, A g_f = 0.25 J; damage values over the whole
    // softening branch, x = (κ − u_e)/δ up to 13.8, where the bond breaks (S_sof = 1e-6 S).
    let curve = ExponentialCurve::new(35e3, 33e9, 2.0 * 5e-3 * 25.0);
    let truth: Vec<f64> = (0..calls)
        .map(|k| {
            let x = 13.8 * ((k as f64 + 0.5) / calls as f64).powi(2);
            curve.u_e + x * curve.delta
        })
        .collect();
    let damages: Vec<f64> = truth.iter().map(|k| curve.damage(*k)).collect();
    // The exact inverse of each stored D_f: Newton on the log form, polished from the true κ.
    let refs: Vec<f64> = damages
        .iter()
        .zip(&truth)
        .map(|(d, k)| {
            let c = curve.u_e / curve.delta;
            let t = c + c.ln() - (-d).ln_1p();
            let mut y = k / curve.delta;
            for _ in 0..8 {
                y -= (y + y.ln() - t) / (1.0 + 1.0 / y);
            }
            y * curve.delta
        })
        .collect();
    let mut settings: Vec<(String, f64, Newton, f64)> = vec![];
    for cap in [5u32, 20, 50] {
        for tol in [1e-6, 1e-8, 1e-10, 1e-12, 1e-14] {
            settings.push((
                format!("paper NR, tol {tol:.0e} m, cap {cap}"),
                tol,
                Newton {
                    tolerance: tol,
                    max_iterations: cap,
                    method: InversionMethod::Paper,
                },
                0.0,
            ));
        }
    }
    for tol in [1e-9, 1e-12] {
        settings.push((
            format!("paper NR from the closed-form estimate, tol {tol:.0e} m"),
            tol,
            Newton {
                tolerance: tol,
                max_iterations: 50,
                method: InversionMethod::PaperFromEstimate,
            },
            0.0,
        ));
    }
    for (label, method, guess) in [
        ("log-form Newton", InversionMethod::LogNewton, 0.0),
        ("Lambert W (closed form)", InversionMethod::LambertW, 0.0),
        (
            "paper NR from the force, bond on its surface",
            InversionMethod::PaperFromForce,
            1.0,
        ),
        (
            "paper NR from the force, start 1e-6 high (a packing's turning direction)",
            InversionMethod::PaperFromForce,
            1.0 + 1e-6,
        ),
        (
            "paper NR from the force, start 1e-3 high (a sharper turn)",
            InversionMethod::PaperFromForce,
            1.0 + 1e-3,
        ),
        (
            "paper NR from the force, start 10 % low (unloaded)",
            InversionMethod::PaperFromForce,
            0.9,
        ),
    ] {
        settings.push((
            label.into(),
            1e-12,
            Newton {
                method,
                ..Newton::default()
            },
            guess,
        ));
    }
    let mut points = vec![];
    for (label, tol, newton, guess) in settings {
        let guesses: Vec<f64> = truth.iter().map(|k| guess * k).collect();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            for (d, g) in damages.iter().zip(&guesses) {
                black_box(curve.kappa_from_damage_from(black_box(*d), &newton, *g));
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        let (mut max_err, mut iters, mut fallbacks) = (0.0f64, 0u64, 0u64);
        for ((d, r), g) in damages.iter().zip(&refs).zip(&guesses) {
            let inv = curve.kappa_from_damage_from(*d, &newton, *g);
            max_err = max_err.max((inv.kappa - r).abs() / r);
            iters += inv.iterations as u64;
            fallbacks += inv.fallback as u64;
        }
        points.push(Point {
            label,
            setting: tol,
            error: max_err,
            cost: best * 1e9 / calls as f64,
            extra: vec![
                ("mean iterations".into(), iters as f64 / calls as f64),
                (
                    "fallbacks (%)".into(),
                    100.0 * fallbacks as f64 / calls as f64,
                ),
            ],
            failed: None,
        });
    }
    Study {
        key: "newton",
        title: "Inversion of Eq. (15): error in kappa against cost".into(),
        error_label: "max relative error in kappa".into(),
        cost_label: "ns per inversion".into(),
        points,
        notes: vec![
            format!(
                "Section 3.1 bond at alpha = 0 (S = 35 kN, K = 33 GN/m, A g_f = 0.25 J), {calls} \
                 damage values over the softening branch up to breakage; reference: the exact \
                 inverse of each stored D_f (log-form Newton polished from the true kappa). One \
                 thread, best of 3."
            ),
            "The paper's tolerance is 1e-6 um = 1e-12 m. Past the cap the paper's iteration \
             falls back to the log-form Newton (counted in 'fallbacks'). Its Newton step is \
             evaluated as ((1 - D_f)/a - 1) u delta/(u + delta) with 1/a = (u/u_e)exp(x), which \
             keeps the digits of 1 - D_f as D_f -> 1, so its error is that of its tolerance."
                .into(),
        ],
    }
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
        checkpoint_every: None,
        resume: None,
        max_steps: None,
        export_packing: None,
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
    for &v in values {
        let mut text = with(SMALL_TENSION, table, key, toml::Value::Float(v));
        for (t, k, value) in extra {
            text = with(&text, t, k, value.clone());
        }
        let start = Instant::now();
        let r = tension_run(out, &format!("{prefix}{v}"), &text)?;
        runs.push((v, r, start.elapsed().as_secs_f64()));
    }
    Ok(runs)
}

/// The time-step study on the small tension specimen.
pub fn timestep(out: &Path, quick: bool) -> Result<Study, String> {
    let fractions: &[f64] = if quick {
        &[0.2, 0.5, 0.8, 1.0, 2.0]
    } else {
        &[0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.1, 1.2, 1.5, 2.0]
    };
    let runs = tension_sweep(
        out,
        "f",
        ("integration", "timestep_safety"),
        fractions,
        &[(
            "integration",
            "allow_above_critical",
            toml::Value::Boolean(true),
        )],
    )?;
    let reference = runs
        .iter()
        .find_map(|(_, r, _)| r.as_ref().ok().map(|s| s.peak_stress_pa))
        .ok_or("no stable time step")?;
    let points = runs
        .into_iter()
        .map(|(f, r, wall)| match r {
            Ok(s) => Point {
                label: format!("f = {f}"),
                setting: f,
                error: s.full_balance_residual_rel.abs(),
                cost: s.wall_s,
                extra: vec![
                    (
                        "peak change from the smallest f".into(),
                        (s.peak_stress_pa - reference).abs() / reference,
                    ),
                    (
                        "K/U before the peak".into(),
                        s.kinetic_over_elastic_max_prepeak,
                    ),
                ],
                failed: None,
            },
            Err(e) => Point {
                label: format!("f = {f}"),
                setting: f,
                error: f64::NAN,
                cost: wall,
                extra: vec![],
                failed: Some(if e.contains("unstable") {
                    "stopped: unstable".into()
                } else {
                    format!("failed: {e}")
                }),
            },
        })
        .collect();
    Ok(Study {
        key: "timestep",
        title: "Time step: energy-balance residual against cost".into(),
        error_label: "|energy-balance residual| / W".into(),
        cost_label: "wall time of loading (s)".into(),
        points,
        notes: vec![
            "The small tension specimen (scenes/small_tension.toml, exponential law) at a time \
             step of f times the estimated critical one, min sqrt(m / sum(K_n + K_s)); one thread \
             each. Error: |W + U_0 + K_0 - U - G - friction - damping - K| / W at the end of the \
             run. 'peak change' is against the smallest f."
                .into(),
            "Above f = 1 the scene check refuses the step unless `allow_above_critical`; the runs \
             that the driver stopped because the integrator created energy are listed as \
             'stopped: unstable' (the estimate is conservative, so the limit lies somewhat above \
             f = 1)."
                .into(),
        ],
    })
}

/// The loading-rate study: tension (small specimen) and bending (D = 50 mm).
pub fn rate(out: &Path, quick: bool) -> Result<Vec<Study>, String> {
    let velocities: &[f64] = if quick {
        &[0.005, 0.02, 0.08]
    } else {
        &[0.0025, 0.005, 0.01, 0.02, 0.04, 0.08, 0.16]
    };
    let runs = tension_sweep(
        out,
        "tension_v",
        ("loading", "velocity_m_per_s"),
        velocities,
        &[],
    )?
    .into_iter()
    .map(|(v, r, _)| r.map(|s| (v, s)))
    .collect::<Result<Vec<_>, String>>()?;
    let reference = runs[0].1.peak_stress_pa;
    let tension_points = runs
        .iter()
        .map(|(v, s)| Point {
            label: format!("v = {v} m/s"),
            setting: *v,
            error: (s.peak_stress_pa - reference).abs() / reference,
            cost: s.wall_s,
            extra: vec![
                (
                    "K/U before the peak".into(),
                    s.kinetic_over_elastic_max_prepeak,
                ),
                ("warned".into(), (!s.warnings.is_empty()) as u8 as f64),
            ],
            failed: None,
        })
        .collect();
    let tension_study = Study {
        key: "rate_tension",
        title: "Loading rate, tension: peak error against cost".into(),
        error_label: "peak-stress error vs the slowest".into(),
        cost_label: "wall time of loading (s)".into(),
        points: tension_points,
        notes: vec![format!(
            "The small tension specimen (scenes/small_tension.toml, exponential law) pulled at \
             each velocity; reference: the slowest, {} m/s. 'warned' = the summary carries the \
             loading-rate warning (K/U > 0.05 before the peak).",
            velocities[0]
        )],
    };
    // Bending: D = 50 mm, the size-dependency parameters, exponential law.
    let (d, r_mean) = if quick {
        (0.05, 2.0e-3)
    } else {
        (0.05, 1.0e-3)
    };
    let beam_velocities: &[f64] = if quick {
        &[0.005, 0.02, 0.08]
    } else {
        &[0.0025, 0.005, 0.01, 0.02, 0.04, 0.08]
    };
    let jobs: Vec<paper::Job> = beam_velocities
        .iter()
        .map(|&v| {
            let mut scene = paper::size_dependency_scene(LawKind::ExponentialSoftening, d, r_mean);
            scene.loading.velocity_m_per_s = v;
            paper::Job::new(format!("beam_v{v}"), scene)
        })
        .collect();
    let results = run_beams(out, jobs)?;
    let reference = results[0].peak_load_n;
    let beam_points = beam_velocities
        .iter()
        .zip(&results)
        .map(|(v, r)| beam_point(format!("v = {v} m/s"), *v, r, reference))
        .collect();
    let beam_study = Study {
        key: "rate_bending",
        title: "Loading rate, three-point bending: peak error against cost".into(),
        error_label: "peak-load error vs the slowest".into(),
        cost_label: "wall time (s)".into(),
        points: beam_points,
        notes: vec![format!(
            "A D = {} mm beam, mean radius {} mm, exponential law with the size-dependency \
             parameters (sigma_t = 6 MPa, sigma_s = 12 MPa, g_f = 61 N/m), loaded at each \
             velocity; reference: the slowest, {} m/s. The studies of `dembond paper` load at {} \
             m/s.",
            d * 1e3,
            r_mean * 1e3,
            beam_velocities[0],
            paper::STUDY_VELOCITY_M_PER_S
        )],
    };
    Ok(vec![tension_study, beam_study])
}

/// Run beams over the cores (quietly, their files in `out/runs/`), in the order given.
fn run_beams(out: &Path, jobs: Vec<paper::Job>) -> Result<Vec<BendingResult>, String> {
    let opts = StudyOptions {
        out: out.to_path_buf(),
        quiet: true,
        ..StudyOptions::default()
    };
    paper::run_jobs(jobs, &[], &opts)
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

/// The particle-size study: a D = 100 mm beam (D = 50 mm when quick) at several mean radii.
pub fn radius(out: &Path, quick: bool) -> Result<Study, String> {
    let (d, radii): (f64, &[f64]) = if quick {
        (0.05, &[3.0e-3, 2.5e-3, 2.0e-3, 1.5e-3])
    } else {
        (0.1, &[2.0e-3, 1.5e-3, 1.125e-3, 0.75e-3])
    };
    let jobs: Vec<paper::Job> = radii
        .iter()
        .map(|&r| {
            let mut scene = paper::size_dependency_scene(LawKind::ExponentialSoftening, d, r);
            // Hinged supports: a glued punch's window grows with R_max (at least 4 R_max) and
            // clamps the beam more at the coarser radii, which would read as a size dependence.
            scene.specimen.hinge();
            paper::Job::new(format!("beam_r{}", r * 1e3), scene)
        })
        .collect();
    let results = run_beams(out, jobs)?;
    let finest = results.last().expect("runs");
    let reference = finest.kic_mpa_sqrt_m;
    let points = radii
        .iter()
        .zip(&results)
        .map(|(r, res)| {
            // K_IC is proportional to the peak load (Eq. (19)): one error says both.
            let mut p = beam_point(format!("R = {} mm", r * 1e3), *r, res, finest.peak_load_n);
            p.error = (res.kic_mpa_sqrt_m - reference).abs() / reference;
            p
        })
        .collect();
    Ok(Study {
        key: "radius",
        title: "Mean particle radius, three-point bending: K_IC error against cost".into(),
        error_label: "K_IC error vs the finest radius".into(),
        cost_label: "wall time (s)".into(),
        points,
        notes: vec![format!(
            "A D = {} mm beam, exponential law with the size-dependency parameters, hinged \
             supports, at each mean radius (R_max/R_min = 1.6), one packing each, loaded at {} \
             m/s; reference: the \
             finest, R = {} mm (its own error is zero by definition, so it is not charted). \
             The fracture-energy regularization is what lets the coarse packings come close.",
            d * 1e3,
            paper::STUDY_VELOCITY_M_PER_S,
            radii.last().expect("radii") * 1e3
        )],
    })
}

/// Specimens (seeds) of the full graded study. One specimen hid the bias of a narrow band: on
/// seed 1 a band 0.5 D wide came within 1.9 % of the uniform peak, on ten seeds it is 7.7 % low.
pub const GRADED_SEEDS: u64 = 4;

/// The graded-packing study: a D = 100 mm beam (50 mm when quick), exponential law with the
/// size-dependency parameters. The reference is the uniform fine beam; the graded beams keep the
/// fine particles of its packing within bands of several widths around mid-span and fill the
/// rest with coarse particles, so the crack runs through the same fine disks and the comparison
/// is free of packing scatter. Also run: a graded packing generated on its own (its own fine
/// band, as a user would make it), and uniform beams of the coarse radius. The full study does
/// this for [`GRADED_SEEDS`] specimens and charts the mean of each setting's peak over its own
/// specimen's uniform fine peak (the quick one, for one).
pub fn graded(out: &Path, quick: bool) -> Result<Study, String> {
    use dembond_engine::bending::{self, Graded};
    use dembond_engine::packing;
    use rayon::prelude::*;
    // The bands: width / D, and `Graded::seam_bond_gap` where the seams are bonded across gaps.
    type Band = (f64, Option<f64>);
    let (d, r_fine, r_coarse, widths): (f64, f64, f64, &[Band]) = if quick {
        (
            0.05,
            1.0e-3,
            2.0e-3,
            &[(0.4, None), (0.4, Some(1.2)), (3.9, None)],
        )
    } else {
        (
            0.1,
            0.75e-3,
            2.0e-3,
            &[
                (0.2, None),
                (0.3, Some(1.2)),
                (0.5, None),
                (0.5, Some(0.6)),
                (0.5, Some(1.2)),
                (1.0, None),
                (1.0, Some(1.2)),
                (1.5, None),
            ],
        )
    };
    let seeds: Vec<u64> = (1..=if quick { 1 } else { GRADED_SEEDS }).collect();
    let own_width = if quick { 0.4 } else { 0.5 };
    let law = LawKind::ExponentialSoftening;
    let scenes = |seed: u64| {
        let mut fine = paper::size_dependency_scene(law, d, r_fine);
        let mut coarse = paper::size_dependency_scene(law, d, r_coarse);
        // Hinged supports for all: a glued punch's window is at least 4 R_max wide, so coarse
        // supports would clamp the beam more than fine ones (see `Beam::supports`).
        for s in [&mut fine, &mut coarse] {
            s.specimen.hinge();
            s.packing.seed = seed;
        }
        (fine, coarse)
    };
    let graded_scene = |fine: &bending::BendingScene,
                        coarse: &bending::BendingScene,
                        (w, seam_bond_gap): (f64, Option<f64>)| {
        let mut s = fine.clone();
        s.graded = Some(Graded {
            band_width_over_depth: w,
            coarse_radius_min_m: coarse.packing.radius_min_m,
            coarse_radius_max_m: coarse.packing.radius_max_m,
            seam_bond_gap,
        });
        s.validate().map(|_| s).map_err(|e| e.to_string())
    };
    // Settings, in the order of the table: the uniform fine reference, the graded beams that
    // share its band, the graded beam generated on its own, the uniform coarse beam.
    let mut settings: Vec<(String, f64)> = vec![("uniform_fine".into(), 0.0)];
    settings.extend(widths.iter().map(|&(w, gap)| {
        let label = match gap {
            Some(g) => format!("graded_w{w}_gap{g}"),
            None => format!("graded_w{w}"),
        };
        (label, w)
    }));
    settings.push((format!("graded_own_w{own_width}"), own_width));
    settings.push(("uniform_coarse".into(), 0.0));
    // Per specimen: the uniform fine packing, then one graded packing per width cut from it
    // (generated in parallel over the specimens), with the time each took.
    type Built = (
        Vec<(dembond_engine::model::Particles, packing::PackingReport)>,
        Vec<f64>,
    );
    let built: Vec<Result<Built, String>> = seeds
        .par_iter()
        .with_max_len(1)
        .map(|&seed| {
            let quiet = &mut |_: &str| {};
            let (fine, coarse) = scenes(seed);
            let start = Instant::now();
            let (fine_p, fine_report) = bending::generate_packing(&fine, quiet);
            let mut gen_s = vec![start.elapsed().as_secs_f64()];
            let mut packings = vec![(fine_p.clone(), fine_report)];
            for &w in widths {
                let scene = graded_scene(&fine, &coarse, w)?;
                let band = scene.fine_band().expect("graded");
                let pk = &scene.packing;
                let core = packing::band_of(
                    &fine_p,
                    band,
                    0.0,
                    pk.density_kg_per_m3,
                    scene.bond.thickness_m,
                );
                let start = Instant::now();
                packings.push(bending::graded_packing(&scene, &core, quiet));
                gen_s.push(start.elapsed().as_secs_f64());
            }
            Ok((packings, gen_s))
        })
        .collect();
    let mut packings = vec![];
    let mut gen_s = vec![];
    let mut jobs = vec![];
    for (&seed, b) in seeds.iter().zip(built) {
        let (p, g) = b?;
        let first = packings.len();
        packings.extend(p);
        let (fine, coarse) = scenes(seed);
        // Seed 1 keeps the one-specimen study's run names.
        let tag = if seed == 1 {
            String::new()
        } else {
            format!("_seed{seed}")
        };
        let name = |k: usize| format!("{}{tag}", settings[k].0);
        jobs.push((
            seed,
            0,
            paper::Job::new(name(0), fine.clone()).on_packing(first),
        ));
        gen_s.push(g[0]);
        for (i, &w) in widths.iter().enumerate() {
            let scene = graded_scene(&fine, &coarse, w)?;
            jobs.push((
                seed,
                i + 1,
                paper::Job::new(name(i + 1), scene).on_packing(first + i + 1),
            ));
            gen_s.push(g[i + 1]);
        }
        // The graded packing as a user makes it, and the uniform coarse beam, with their own
        // packings (generated inside the run: their wall time includes the generation).
        let k = widths.len() + 1;
        let own = graded_scene(&fine, &coarse, (own_width, None))?;
        jobs.push((seed, k, paper::Job::new(name(k), own)));
        jobs.push((seed, k + 1, paper::Job::new(name(k + 1), coarse)));
        gen_s.extend([f64::NAN, f64::NAN]);
    }
    let opts = StudyOptions {
        out: out.to_path_buf(),
        quiet: true,
        ..StudyOptions::default()
    };
    // One failed run (a packing that could not be built) is listed, not fatal.
    let keys: Vec<(u64, usize)> = jobs.iter().map(|(s, k, _)| (*s, *k)).collect();
    let results: Vec<Result<BendingResult, String>> = jobs
        .into_par_iter()
        .with_max_len(1)
        .map(|(_, _, j)| {
            paper::run_jobs(vec![j.with_picture()], &packings, &opts).map(|mut v| v.remove(0))
        })
        .collect();
    // Each specimen's uniform fine peak is the reference of that specimen's settings.
    let reference = |seed: u64| -> Result<&BendingResult, String> {
        let k = keys
            .iter()
            .position(|&key| key == (seed, 0))
            .expect("a reference per seed");
        results[k]
            .as_ref()
            .map_err(|e| format!("uniform fine beam, seed {seed}: {e}"))
    };
    let mut points = vec![];
    for (k, (label, setting)) in settings.iter().enumerate() {
        let mut runs = vec![]; // (result, its specimen's reference)
        let mut failed = vec![];
        for &seed in &seeds {
            let i = keys
                .iter()
                .position(|&key| key == (seed, k))
                .expect("a run per setting");
            match &results[i] {
                Ok(r) => runs.push((r, reference(seed)?)),
                Err(e) => failed.push(format!("seed {seed}: {e}")),
            }
        }
        if runs.is_empty() {
            points.push(Point {
                label: label.clone(),
                setting: *setting,
                error: f64::NAN,
                cost: f64::NAN,
                extra: vec![],
                failed: Some(failed.join("; ")),
            });
            continue;
        }
        let n = runs.len() as f64;
        let mean = |f: &dyn Fn(&BendingResult, &BendingResult) -> f64| {
            runs.iter().map(|(r, u)| f(r, u)).sum::<f64>() / n
        };
        let ratios: Vec<f64> = runs
            .iter()
            .map(|(r, u)| r.peak_load_n / u.peak_load_n)
            .collect();
        let ratio = ratios.iter().sum::<f64>() / n;
        let se = if runs.len() > 1 {
            (ratios.iter().map(|x| (x - ratio).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
        } else {
            f64::NAN
        };
        let generation: Vec<f64> = seeds
            .iter()
            .filter_map(|&seed| {
                let i = keys.iter().position(|&key| key == (seed, k))?;
                results[i].is_ok().then(|| gen_s[i])
            })
            .collect();
        points.push(Point {
            label: label.clone(),
            setting: *setting,
            error: (ratio - 1.0).abs(),
            cost: mean(&|r, _| r.wall_s),
            extra: vec![
                ("peak / uniform fine peak (mean)".into(), ratio),
                ("standard error of that mean".into(), se),
                ("specimens".into(), n),
                ("peak load (N)".into(), mean(&|r, _| r.peak_load_n)),
                ("K_IC (MPa m^0.5)".into(), mean(&|r, _| r.kic_mpa_sqrt_m)),
                ("particles".into(), mean(&|r, _| r.n_particles as f64)),
                (
                    "K/U before the peak (largest)".into(),
                    runs.iter()
                        .map(|(r, _)| r.kinetic_over_elastic_max_prepeak)
                        .fold(0.0, f64::max),
                ),
                (
                    "packing generation (s)".into(),
                    generation.iter().sum::<f64>() / generation.len().max(1) as f64,
                ),
                (
                    "wall time / uniform fine".into(),
                    mean(&|r, u| r.wall_s / u.wall_s),
                ),
            ],
            failed: None,
        });
        if !failed.is_empty() {
            points.last_mut().expect("pushed").label += &format!(" ({} rejected)", failed.len());
        }
    }
    Ok(Study {
        key: "graded",
        title: "Graded packing, three-point bending: peak-load error against cost".into(),
        error_label: "peak-load error vs the uniform fine beam".into(),
        cost_label: "wall time (s)".into(),
        points,
        notes: vec![format!(
            "A D = {} mm beam, exponential law with the size-dependency parameters, loaded at {} \
             m/s, fine R = {} mm, coarse R = {} mm (R_max/R_min = 1.6), {} specimen(s) (seeds \
             1–{}). Reference: each specimen's uniform fine beam (its own error is zero, so it \
             is not charted); a setting's error is |mean over the specimens of its peak / its \
             specimen's uniform fine peak − 1|, with the standard error of that mean. \
             `graded_wW`: the reference packing's disks with centres in a band W·D wide centred \
             on mid-span, the rest of the beam refilled with coarse disks (the same fine disks \
             carry the crack, so the error is the coarse far field's and its interface's alone). \
             `graded_wW_gapG`: the same, with the pairs across the band's edges also bonded \
             where their gap is below G times the smaller radius (`graded.seam_bond_gap`: the \
             edges, where the coarse disks were packed against the band as against a rough \
             wall, are seams with fewer contacts). \
             `graded_own_wW`: a graded packing generated on its own, with its own fine band (its \
             error includes the packing scatter). `uniform_coarse`: coarse disks everywhere \
             (packing scatter too). Wall times are the runs' (bonds, relaxation, loading), means \
             over the specimens; the generation of the shared packings is listed apart, the own \
             packings' is inside their wall time.",
            d * 1e3,
            paper::STUDY_VELOCITY_M_PER_S,
            r_fine * 1e3,
            r_coarse * 1e3,
            seeds.len(),
            seeds.len()
        )],
    })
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
    output::write_atomic(&out.join("report.md"), report.as_bytes()).map_err(|e| e.to_string())
}
