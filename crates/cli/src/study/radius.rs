//! The particle-size study: the K_IC of Eq. (19) of a D = 100 mm beam at several mean radii
//! against the finest, against wall time; the fracture-energy regularization is what lets the
//! coarse packings come close (section 3.3).

use super::{beam_point, run_beams, Study};
use crate::paper;
use dembond::laws::LawKind;
use std::path::Path;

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
    let results = run_beams(out, "radius", jobs)?;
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
