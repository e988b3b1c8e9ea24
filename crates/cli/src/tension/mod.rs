//! The uniaxial tension case of section 3.2 as the command runs it: the loading loop with its
//! progress bar and checkpoints, the summary (`summary.rs`: the energy balance beside the
//! paper's), the report and the charts (`report.rs`). The specimen, its loading step and its
//! measurement are the engine's ([`dembond_engine::tension`]).

use crate::progress::Stage;
use dembond_engine::packing::PackingReport;
use dembond_engine::scene::{Scene, SceneError};
use dembond_engine::tension::{build, Run, TensionCheckpoint};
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
    /// What the scene changes from the paper's setting (the quick variant's changes), to head
    /// the report; empty for the paper's.
    pub differences: Vec<String>,
}

/// Run a tension scene into `opts.out`. Returns the summary. Every output file is written
/// atomically at the end, so a failed run leaves nothing half-written in the folder.
pub fn run(scene_text: &str, scene: &Scene, opts: &RunOptions) -> Result<Summary, String> {
    let law = scene.law_kind().map_err(|e: SceneError| e.to_string())?;
    if opts.checkpoint_every == Some(0) {
        return Err("--checkpoint-every must be positive".into());
    }
    if opts.max_steps == Some(0) {
        return Err("--max-steps must be positive".into());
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
    let mut summary = Summary::of(scene, law, &run, packing_report, &loading);
    summary.differs_from_paper = opts.differences.clone();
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
    let stage =
        Stage::continuous("tension", opts.quiet).expect(crate::paper::tension_seconds(scene));
    loop {
        let s = run.step(scene)?;
        let step = run.model.step;
        if step.is_multiple_of(every) || s.done || s.too_far {
            run.model
                .check_stable(run.elastic0 + run.kinetic0, run.critical_dt)?;
            run.rows.push(run.row(s.force));
            let msg = format!(
                "u = {:.3} mm, F = {:.0} N ({:.0}% of peak)",
                run.displacement() * 1e3,
                s.force,
                100.0 * s.force / run.peak_force.max(f64::MIN_POSITIVE)
            );
            stage.set_fraction(fraction_done(run, scene, s.force), &msg);
        }
        if let Some(n) = opts.checkpoint_every {
            if step.is_multiple_of(n) {
                let path = opts.out.join("checkpoint.bin");
                run.checkpoint(scene_text)
                    .write(&path)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
            }
        }
        if s.done || s.too_far || opts.max_steps.is_some_and(|m| step >= m) {
            if s.done || s.too_far {
                stage.set_fraction(1.0, "done");
            }
            stage.finish();
            return Ok(s.done);
        }
    }
}

/// How far a tension run is towards its stop (0 … 1), for its progress: the stop criterion is
/// the force's fall past the peak to `stop_force_fraction` of it, so the fall so far on a log
/// scale, ln(F_peak/F)/ln(1/stop), mapped to the loading's share of displacement as the
/// embedded scene's quick run measured it (u/u_end = 0.25, 0.5, 0.75 at a log fall of 0.46,
/// 0.67, 0.85: u/u_end ≈ fall^1.8); or the separation's share of `max_displacement_m` where
/// that is further.
fn fraction_done(run: &Run, scene: &Scene, force: f64) -> f64 {
    let l = &scene.loading;
    let safety = run.displacement() / l.max_displacement_m;
    stop_fraction_done(run.peak_force, force, l.stop_force_fraction).max(safety.min(1.0))
}

/// The force's share of the way to the stop, `force` below `peak` towards `stop`·`peak`
/// (see [`fraction_done`]): 0 at the peak, 1 at the stop.
fn stop_fraction_done(peak: f64, force: f64, stop: f64) -> f64 {
    let stop = stop.clamp(1e-6, 0.999);
    if !(peak > 0.0 && force < peak) {
        return 0.0;
    }
    let fall = (peak / force.max(stop * peak)).ln() / (1.0 / stop).ln();
    fall.clamp(0.0, 1.0).powf(1.8)
}

#[cfg(test)]
mod tests {
    use super::stop_fraction_done;

    #[test]
    fn the_bar_ends_at_the_stop_criterion() {
        assert_eq!(stop_fraction_done(100.0, 100.0, 0.01), 0.0);
        assert_eq!(stop_fraction_done(0.0, 0.0, 0.01), 0.0);
        assert_eq!(stop_fraction_done(100.0, 1.0, 0.01), 1.0);
        assert_eq!(stop_fraction_done(100.0, 0.5, 0.01), 1.0);
        // Half the log fall, F = 10 % of the peak: 0.5^1.8 of the way.
        let half = stop_fraction_done(100.0, 10.0, 0.01);
        assert!((half - 0.5f64.powf(1.8)).abs() < 1e-12, "{half}");
        let mut last = 0.0;
        for f in [90.0, 50.0, 20.0, 5.0, 2.0, 1.0] {
            let x = stop_fraction_done(100.0, f, 0.01);
            assert!(x > last, "{f}: {x}");
            last = x;
        }
    }
}
