//! The loading-rate study: the small tension specimen and a D = 50 mm beam at several
//! velocities, the peak error against the slowest run and the kinetic/elastic ratio that tells a
//! user whether the run was quasi-static, against wall time.

use super::{beam_point, run_beams, tension_sweep, Point, Study};
use crate::paper;
use dembond::laws::LawKind;
use std::path::Path;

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
    let results = run_beams(out, "rate_bending", jobs)?;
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
