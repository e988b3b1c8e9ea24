//! The uniaxial tension case of section 3.2 as the command runs it: the loading loop with its
//! progress bar and checkpoints, the summary (`summary.rs`: the energy balance beside the
//! paper's), the report and the charts (`report.rs`). The specimen, its loading step and its
//! measurement are the engine's ([`dembond_engine::tension`]).

use dembond_engine::packing::PackingReport;
use dembond_engine::scene::{Scene, SceneError};
use dembond_engine::tension::{build, Run, TensionCheckpoint};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::Instant;

mod report;
mod summary;

pub use summary::*;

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
    let (mut run, packing_report) = start(scene_text, scene, opts, &say)?;
    if let Some(path) = &opts.export_packing {
        dembond_engine::export::write(path, &run.model, run.mid, run.velocity)
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if run.rows.is_empty() {
        let f = run.force();
        run.rows.push(run.row(f));
    }
    let start = Instant::now();
    let start_step = run.model.step;
    let completed = load(&mut run, scene_text, scene, opts)?;
    let loading = Loading {
        completed,
        wall_s: start.elapsed().as_secs_f64(),
        steps: run.model.step - start_step,
        start,
    };
    let summary = Summary::of(scene, law, &run, packing_report, &loading);
    report::write_outputs(&opts.out, &run, &summary)?;
    for w in &summary.warnings {
        eprintln!("dembond: warning: {w}");
    }
    say(&format!(
        "W = {:.4} J, U = {:.4} J, G_micro = {:.4} J, G_macro = {:.4} J, gap {:.4}%, peak {:.3} MPa",
        summary.external_work_j,
        summary.elastic_energy_j,
        summary.g_micro_j,
        summary.g_macro_j,
        100.0 * summary.energy_balance_gap_rel,
        summary.peak_stress_pa * 1e-6
    ));
    Ok(summary)
}

/// The run at the start of loading: resumed from `opts.resume` (made from the same scene
/// text), or a specimen generated, with its packing report.
fn start(
    scene_text: &str,
    scene: &Scene,
    opts: &RunOptions,
    say: &dyn Fn(&str),
) -> Result<(Run, Option<PackingReport>), String> {
    if let Some(path) = &opts.resume {
        let ck = TensionCheckpoint::read(path)?;
        if ck.scene != scene_text {
            return Err(format!(
                "{}: the checkpoint was made from another scene",
                path.display()
            ));
        }
        say(&format!("resuming at step {}", ck.model.step));
        return Ok((Run::resume(ck, scene), None));
    }
    let mut progress = |m: &str| say(m);
    let specimen = build(scene, &mut progress)?;
    let run = Run::start(specimen.model, specimen.critical_dt, scene);
    Ok((run, Some(specimen.packing)))
}

/// Load until the stop criterion ([`Run::step`]) or `opts.max_steps`: a curve row every
/// `output_every` steps (and at the end) after the stability check, a checkpoint every
/// `opts.checkpoint_every`. Returns whether the stop criterion was reached.
fn load(run: &mut Run, scene_text: &str, scene: &Scene, opts: &RunOptions) -> Result<bool, String> {
    let every = scene.integration.output_every;
    let max_d = scene.loading.max_displacement_m;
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
    loop {
        let s = run.step(scene)?;
        let step = run.model.step;
        if step.is_multiple_of(every) || s.done || s.too_far {
            run.model
                .check_stable(run.elastic0 + run.kinetic0, run.critical_dt)?;
            run.rows.push(run.row(s.force));
            let frac = (run.displacement() / max_d).min(1.0);
            bar.set_position((frac * 1000.0) as u64);
            bar.set_message(format!(
                "u = {:.3} mm, F = {:.0} N ({:.0}% of peak)",
                run.displacement() * 1e3,
                s.force,
                100.0 * s.force / run.peak_force.max(f64::MIN_POSITIVE)
            ));
        }
        if let Some(n) = opts.checkpoint_every {
            if step.is_multiple_of(n) {
                run.checkpoint(scene_text)
                    .write(&opts.out.join("checkpoint.bin"))
                    .map_err(|e| e.to_string())?;
            }
        }
        if s.done || s.too_far || opts.max_steps.is_some_and(|m| step >= m) {
            bar.finish_and_clear();
            return Ok(s.done);
        }
    }
}
