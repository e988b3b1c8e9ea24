//! One three-point-bending run's files: its summary, curve and charts.

use crate::output;
use crate::plot::Series;
use dembond_engine::bending::{csv, model_at_peak, BendingScene, Finished};

/// Write one run's files into `dir`: `summary.json`, `curve.csv`, `cmod_load.svg` and
/// `cracks_at_peak.svg` (Fig. 16 style, with the notch, platen and supports of `scene`), each
/// atomically.
pub fn write_run(dir: &std::path::Path, scene: &BendingScene, f: &Finished) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let r = &f.result;
    let tmp = dir.join(".cmod_load.tmp.svg");
    let label = format!(
        "{}, D = {:.1} mm, R̄ = {:.3} mm, seed {} (dembond)",
        crate::plot::law_label(&r.law),
        r.depth_m * 1e3,
        r.mean_radius_m * 1e3,
        r.seed
    );
    output::line_chart(
        &tmp,
        "Three-point bending: load against CMOD",
        "CMOD (mm)",
        "load F (N, t = 13 mm)",
        vec![Series::line(
            label,
            r.rows.iter().map(|w| (w.cmod_m * 1e3, w.load_n)).collect(),
        )
        .color(crate::plot::law_color(&r.law))],
    )?;
    output::rename(&tmp, &dir.join("cmod_load.svg"))?;
    let tmp = dir.join(".cracks_at_peak.tmp.svg");
    output::crack_picture(
        &tmp,
        &model_at_peak(f),
        &format!(
            "{}, D = {:.1} mm, R̄ = {:.3} mm, at the peak: L_c/D = {:.3}, L_p/D = {:.3}",
            crate::plot::law_label(&r.law),
            r.depth_m * 1e3,
            r.mean_radius_m * 1e3,
            r.at_peak.crack_over_depth,
            r.at_peak.process_zone_over_depth
        ),
        output::Specimen::Beam {
            mid: 0.5 * scene.length(),
            notch: scene.notch(),
            span: scene.specimen.span_over_depth * scene.specimen.depth_m,
        },
    )?;
    output::rename(&tmp, &dir.join("cracks_at_peak.svg"))?;
    output::write_file(&dir.join("curve.csv"), csv(&r.rows).as_bytes())?;
    let json = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
    output::write_file(&dir.join("summary.json"), json.as_bytes())
}
