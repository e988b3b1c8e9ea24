//! The time-step study: the small tension specimen at a time step of f times the estimated
//! critical one, the energy-balance residual W + U_0 + K_0 − U − G − friction − damping − K
//! (section 3.2's balance) against wall time; above the stability limit the driver stops the run.

use super::{tension_sweep, Point, Study};
use std::path::Path;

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
