//! The uniaxial tension case of section 3.2 as the command runs it: the loading loop with its
//! progress bar, the summary, the report and the charts. The specimen and its measurement are
//! the engine's ([`dembond_engine::tension`]).

use crate::output;
use crate::plot::Series;
use dembond_engine::packing::PackingReport;
use dembond_engine::scene::{Scene, SceneError};
use dembond_engine::tension::{build, Run, TensionCheckpoint, TensionRow};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// No progress bar.
    pub quiet: bool,
    /// Write a checkpoint every this many steps.
    pub checkpoint_every: Option<u64>,
    /// Resume from this checkpoint instead of generating the specimen.
    pub resume: Option<PathBuf>,
    /// Stop after this many loading steps (for tests of checkpoint and restart).
    pub max_steps: Option<u64>,
    /// Write the loading-start state for the C harness to this file.
    pub export_packing: Option<PathBuf>,
}

/// The summary of a tension run (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Case name.
    pub case: String,
    /// Where and when it ran (its wall time is the loading's, as `wall_s`).
    pub provenance: output::Provenance,
    /// Law key.
    pub law: String,
    /// External work W of the grips (J per thickness t).
    pub external_work_j: f64,
    /// Elastic energy U of all bonds at the end (J).
    pub elastic_energy_j: f64,
    /// Elastic energy locked in at the start of loading (J).
    pub elastic_energy_initial_j: f64,
    /// Fracture energy dissipated by all bonds G_micro (J).
    pub g_micro_j: f64,
    /// G_macro = W − (U − U_0) (J).
    pub g_macro_j: f64,
    /// |G_macro − G_micro| / G_macro.
    pub energy_balance_gap_rel: f64,
    /// |G_macro − (G_micro + friction)| / G_macro: the gap when the bonds' friction work (crack
    /// faces sliding under compression) is counted with their fracture energy.
    pub energy_balance_gap_with_friction_rel: f64,
    /// Friction work (J).
    pub friction_work_j: f64,
    /// Local damping work (J).
    pub damping_work_j: f64,
    /// Kinetic energy at the end (J).
    pub kinetic_energy_j: f64,
    /// (W + U_0 + K_0 − U − G − friction − damping − K) / W.
    pub full_balance_residual_rel: f64,
    /// Largest kinetic / elastic energy ratio over the pre-peak rows above half the peak force
    /// (quasi-static check).
    pub kinetic_over_elastic_max_prepeak: f64,
    /// What a user must know about the run (too fast a loading); empty when none.
    pub warnings: Vec<String>,
    /// Peak stress F/(width·t) (Pa).
    pub peak_stress_pa: f64,
    /// Grip separation at the peak (m).
    pub peak_displacement_m: f64,
    /// Grip separation at the end (m).
    pub final_displacement_m: f64,
    /// Force at the end over the peak.
    pub final_force_fraction: f64,
    /// Particles.
    pub n_particles: usize,
    /// Bonds.
    pub n_bonds: usize,
    /// Broken bonds at the end.
    pub broken_bonds: usize,
    /// Partially softened bonds at the end.
    pub softened_bonds: usize,
    /// Time step (s).
    pub dt_s: f64,
    /// Estimated critical time step (s).
    pub critical_dt_s: f64,
    /// Grip velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Loading steps.
    pub steps: u64,
    /// Wall-clock time of the loading (s).
    pub wall_s: f64,
    /// Bond updates per second of the loading loop.
    pub bond_updates_per_s: f64,
    /// Whether the stop criterion (force below the fraction of its peak) was reached.
    pub completed: bool,
    /// Packing generation report.
    pub packing: Option<PackingReport>,
    /// The paper's figures for comparison (W, U, G_macro, G_micro in N·m).
    pub paper: PaperTension,
}

/// The paper's section 3.2 figures.
#[derive(Clone, Debug, Serialize)]
pub struct PaperTension {
    /// W (N·m).
    pub external_work_j: f64,
    /// U (N·m).
    pub elastic_energy_j: f64,
    /// G_macro (N·m).
    pub g_macro_j: f64,
    /// G_micro (N·m).
    pub g_micro_j: f64,
}

impl Default for PaperTension {
    fn default() -> Self {
        PaperTension {
            external_work_j: 7.048,
            elastic_energy_j: 0.191,
            g_macro_j: 6.857,
            g_micro_j: 6.862,
        }
    }
}

/// Run a tension scene into `opts.out`. Returns the summary. Every output file is written
/// atomically at the end, so a failed run leaves nothing half-written in the folder.
pub fn run(scene_text: &str, scene: &Scene, opts: &RunOptions) -> Result<Summary, String> {
    let law = scene.law_kind().map_err(|e: SceneError| e.to_string())?;
    if opts.checkpoint_every == Some(0) {
        return Err("--checkpoint-every must be positive".into());
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let say = |m: &str| {
        if !opts.quiet {
            eprintln!("dembond: {m}");
        }
    };
    let (mut run, packing_report) = if let Some(path) = &opts.resume {
        let ck = TensionCheckpoint::read(path)?;
        if ck.scene != scene_text {
            return Err(format!(
                "{}: the checkpoint was made from another scene",
                path.display()
            ));
        }
        say(&format!("resuming at step {}", ck.model.step));
        (Run::resume(ck, scene), None)
    } else {
        let mut progress = |m: &str| say(m);
        let specimen = build(scene, &mut progress)?;
        let run = Run::start(specimen.model, specimen.critical_dt, scene);
        (run, Some(specimen.packing))
    };
    let critical_dt = run.critical_dt;
    if let Some(path) = &opts.export_packing {
        dembond_engine::export::write(path, &run.model, run.mid, run.velocity)
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if run.rows.is_empty() {
        let f = run.force();
        run.rows.push(run.row(f));
    }

    let every = scene.integration.output_every;
    let max_d = scene.loading.max_displacement_m;
    let stop_fraction = scene.loading.stop_force_fraction;
    let bar = if opts.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(1000)
    };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {msg}")
            .expect("template")
            .progress_chars("=> "),
    );
    let start = Instant::now();
    let start_step = run.model.step;
    let mut completed = false;
    loop {
        run.model
            .cycle()
            .map_err(|e| format!("step {}: {e}", run.model.step))?;
        let f = run.force();
        if f > run.peak_force {
            run.peak_force = f;
            run.peak_displacement = run.displacement();
        }
        let post_peak = run.displacement() > 1.5 * run.peak_displacement && run.peak_force > 0.0;
        let done = post_peak && f < stop_fraction * run.peak_force;
        let too_far = run.displacement() >= max_d;
        let step = run.model.step;
        if step.is_multiple_of(every) || done || too_far {
            run.model
                .check_stable(run.elastic0 + run.kinetic0, critical_dt)?;
            run.rows.push(run.row(f));
            let frac = (run.displacement() / max_d).min(1.0);
            bar.set_position((frac * 1000.0) as u64);
            bar.set_message(format!(
                "u = {:.3} mm, F = {:.0} N ({:.0}% of peak)",
                run.displacement() * 1e3,
                f,
                100.0 * f / run.peak_force.max(f64::MIN_POSITIVE)
            ));
        }
        if let Some(n) = opts.checkpoint_every {
            if step.is_multiple_of(n) {
                run.checkpoint(scene_text)
                    .write(&opts.out.join("checkpoint.bin"))
                    .map_err(|e| e.to_string())?;
            }
        }
        if done {
            completed = true;
            break;
        }
        if too_far || opts.max_steps.is_some_and(|m| step >= m) {
            break;
        }
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let steps_run = run.model.step - start_step;

    // Summary and balance.
    let last = *run.rows.last().expect("rows");
    let (w, u, g) = (last.external_work_j, last.elastic_energy_j, last.g_micro_j);
    let (fr, damp, k) = (
        last.friction_work_j,
        last.damping_work_j,
        last.kinetic_energy_j,
    );
    let g_macro = w - (u - run.elastic0);
    let totals = run.model.bond_totals();
    // Over the rows before the peak that carry more than half of it (earlier, the start of the
    // loading's velocity field dominates K while U is still the small locked-in energy).
    let kinetic_ratio = dembond_engine::model::kinetic_ratio_before_peak(
        &run.rows,
        |r| r.displacement_m <= run.peak_displacement,
        |r| r.force_n > 0.5 * run.peak_force,
    );
    let summary = Summary {
        case: scene.case.clone(),
        law: law.key().into(),
        external_work_j: w,
        elastic_energy_j: u,
        elastic_energy_initial_j: run.elastic0,
        g_micro_j: g,
        g_macro_j: g_macro,
        energy_balance_gap_rel: (g_macro - g).abs() / g_macro.abs().max(f64::MIN_POSITIVE),
        energy_balance_gap_with_friction_rel: (g_macro - g - fr).abs()
            / g_macro.abs().max(f64::MIN_POSITIVE),
        friction_work_j: fr,
        damping_work_j: damp,
        kinetic_energy_j: k,
        full_balance_residual_rel: (w + run.elastic0 + run.kinetic0 - u - g - fr - damp - k)
            / w.abs().max(f64::MIN_POSITIVE),
        kinetic_over_elastic_max_prepeak: kinetic_ratio,
        warnings: dembond_engine::model::loading_rate_warning(kinetic_ratio, run.velocity)
            .into_iter()
            .collect(),
        peak_stress_pa: run.peak_force / (run.width * run.thickness),
        peak_displacement_m: run.peak_displacement,
        final_displacement_m: run.displacement(),
        final_force_fraction: last.force_n / run.peak_force.max(f64::MIN_POSITIVE),
        n_particles: run.model.particles.len(),
        n_bonds: run.model.bonds.len(),
        broken_bonds: totals.broken,
        softened_bonds: totals.softened,
        dt_s: run.model.dt,
        critical_dt_s: critical_dt,
        velocity_m_per_s: run.velocity,
        steps: run.model.step,
        wall_s: wall,
        bond_updates_per_s: (steps_run as f64 * run.model.bonds.len() as f64) / wall.max(1e-9),
        completed,
        packing: packing_report,
        paper: PaperTension::default(),
        provenance: output::Provenance::since(start),
    };
    write_outputs(&opts.out, &run, &summary)?;
    for w in &summary.warnings {
        eprintln!("dembond: warning: {w}");
    }
    say(&format!(
        "W = {:.4} J, U = {:.4} J, G_micro = {:.4} J, G_macro = {:.4} J, gap {:.4}%, peak {:.3} MPa",
        w,
        u,
        g,
        g_macro,
        100.0 * summary.energy_balance_gap_rel,
        summary.peak_stress_pa * 1e-6
    ));
    Ok(summary)
}

/// A Markdown report: our figures beside the paper's (section 3.2), and the charts.
fn report(s: &Summary) -> String {
    let p = &s.paper;
    let pct = |x: f64| format!("{:.3} %", 100.0 * x);
    let rows = [
        (
            "external work W (J per m of thickness)",
            format!("{:.3}", p.external_work_j),
            format!("{:.4}", s.external_work_j),
        ),
        (
            "elastic energy U at the end (J)",
            format!("{:.3}", p.elastic_energy_j),
            format!("{:.4}", s.elastic_energy_j),
        ),
        (
            "G_macro = W − (U − U_0) (J)",
            format!("{:.3}", p.g_macro_j),
            format!("{:.4}", s.g_macro_j),
        ),
        (
            "G_micro, fracture energy of all bonds (J)",
            format!("{:.3}", p.g_micro_j),
            format!("{:.4}", s.g_micro_j),
        ),
        (
            "\\|G_macro − G_micro\\| / G_macro",
            "0.07 %".into(),
            pct(s.energy_balance_gap_rel),
        ),
        (
            "same, bond friction counted with G_micro",
            "–".into(),
            pct(s.energy_balance_gap_with_friction_rel),
        ),
        (
            "friction / damping / kinetic (J)",
            "–".into(),
            format!(
                "{:.2e} / {:.2e} / {:.2e}",
                s.friction_work_j, s.damping_work_j, s.kinetic_energy_j
            ),
        ),
        (
            "full balance residual / W",
            "–".into(),
            format!("{:.1e}", s.full_balance_residual_rel),
        ),
        (
            "peak stress (MPa)",
            "Fig. 9".into(),
            format!(
                "{:.3} at {:.4} mm",
                s.peak_stress_pa * 1e-6,
                s.peak_displacement_m * 1e3
            ),
        ),
        (
            "broken / softened bonds at the end",
            "Fig. 10".into(),
            format!("{} / {}", s.broken_bonds, s.softened_bonds),
        ),
    ];
    let mut out = format!(
        "# Uniaxial tension (paper section 3.2): {}\n\n`{}` on {}, {}.\n\n{} particles, {} \
         bonds, grips at {} m/s, {} steps of {:.3e} s, loading wall time {:.1} s, completed: \
         {}.\n\n| quantity | paper | dembond |\n| --- | ---: | ---: |\n",
        s.law,
        s.provenance.command,
        s.provenance.date,
        s.provenance.machine,
        s.n_particles,
        s.n_bonds,
        s.velocity_m_per_s,
        s.steps,
        s.dt_s,
        s.wall_s,
        s.completed
    );
    for (q, a, b) in rows {
        out.push_str(&format!("| {q} | {a} | {b} |\n"));
    }
    out.push_str(
        "\n![stress against displacement](stress_displacement.svg)\n\n\
         ![energies](energies.svg)\n\n![cracks](cracks.svg)\n",
    );
    out
}

fn write_outputs(dir: &Path, run: &Run, summary: &Summary) -> Result<(), String> {
    let io = |e: std::io::Error| e.to_string();
    let json = serde_json::to_string_pretty(summary).map_err(|e| e.to_string())?;
    let col = |value: fn(&TensionRow) -> f64, scale: f64| -> Vec<(f64, f64)> {
        run.rows
            .iter()
            .map(|r| (r.displacement_m * 1e3, value(r) * scale))
            .collect()
    };
    // Charts first (into temporary names), so that a failure leaves no partial set.
    let charts = [
        ("stress_displacement.svg", 0),
        ("energies.svg", 1),
        ("cracks.svg", 2),
    ];
    for (name, which) in charts {
        let tmp = dir.join(format!(".{name}.tmp.svg"));
        match which {
            0 => output::line_chart(
                &tmp,
                "Uniaxial tension: stress against displacement (Fig. 9)",
                "grip displacement (mm)",
                "stress F/(width·t) (MPa)",
                vec![Series {
                    label: format!("dembond, {}", summary.law),
                    points: col(|r| r.stress_pa, 1e-6),
                    markers: false,
                }],
            )?,
            1 => output::line_chart(
                &tmp,
                "Energies (J per m of thickness)",
                "grip displacement (mm)",
                "energy (J)",
                vec![
                    Series {
                        label: "W external work".into(),
                        points: col(|r| r.external_work_j, 1.0),
                        markers: false,
                    },
                    Series {
                        label: "U elastic".into(),
                        points: col(|r| r.elastic_energy_j, 1.0),
                        markers: false,
                    },
                    Series {
                        label: "G_micro fracture".into(),
                        points: col(|r| r.g_micro_j, 1.0),
                        markers: false,
                    },
                    Series {
                        label: "damping".into(),
                        points: col(|r| r.damping_work_j, 1.0),
                        markers: false,
                    },
                    Series {
                        label: "kinetic".into(),
                        points: col(|r| r.kinetic_energy_j, 1.0),
                        markers: false,
                    },
                    Series {
                        label: "friction".into(),
                        points: col(|r| r.friction_work_j, 1.0),
                        markers: false,
                    },
                ],
            )?,
            _ => output::crack_picture(
                &tmp,
                &run.model,
                "Cracks at the end of loading (Fig. 10): broken red, partially softened magenta",
            )?,
        }
        std::fs::rename(&tmp, dir.join(name)).map_err(io)?;
    }
    output::write_atomic(&dir.join("curve.csv"), output::csv(&run.rows).as_bytes()).map_err(io)?;
    output::write_atomic(&dir.join("report.md"), report(summary).as_bytes()).map_err(io)?;
    output::write_atomic(&dir.join("summary.json"), json.as_bytes()).map_err(io)?;
    Ok(())
}
