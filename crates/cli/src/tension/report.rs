//! The tension run's report and files (section 3.2): our figures beside the paper's, the
//! stress–displacement curve (Fig. 9), the energies, and the cracks at the end (Fig. 10).

use super::Summary;
use crate::output;
use crate::plot::{law_color, law_label, Series, PALETTE};
use dembond_engine::tension::{Run, TensionRow};
use std::path::Path;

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
        "# Uniaxial tension (paper section 3.2): {}\n\n{}`{}` on {}, {}.\n\n{} particles, {} \
         bonds, grips at {} m/s, {} steps of {:.3e} s, loading wall time {:.1} s, completed: \
         {}.\n\n| quantity | paper | dembond |\n| --- | ---: | ---: |\n",
        s.law,
        crate::paper::quick::report_caveat(&s.differs_from_paper),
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
    out.push('\n');
    out.push_str(&crate::paper::quick::warnings_section(&s.warnings));
    out.push_str(
        "![stress against displacement](stress_displacement.svg)\n\n\
         ![energies](energies.svg)\n\n![cracks](cracks.svg)\n",
    );
    out
}

/// The energies chart's series: ours (curves against the grip displacement, mm) and the paper's
/// end values (section 3.2) at our last displacement, in the colours of the curves they match.
fn energy_series(run: &Run, summary: &Summary) -> Vec<Series> {
    let col = |value: fn(&TensionRow) -> f64| -> Vec<(f64, f64)> {
        run.rows
            .iter()
            .map(|r| (r.displacement_m * 1e3, value(r)))
            .collect()
    };
    type Column = fn(&TensionRow) -> f64;
    let ours: [(&str, Column); 6] = [
        ("W external work", |r| r.external_work_j),
        ("U elastic", |r| r.elastic_energy_j),
        ("G_micro fracture", |r| r.g_micro_j),
        ("damping", |r| r.damping_work_j),
        ("kinetic", |r| r.kinetic_energy_j),
        ("friction", |r| r.friction_work_j),
    ];
    let mut v: Vec<Series> = ours
        .iter()
        .enumerate()
        .map(|(i, (label, f))| Series::line(*label, col(*f)).color(PALETTE[i]))
        .collect();
    let end = run.rows.last().map_or(0.0, |r| r.displacement_m * 1e3);
    // The paper's specimen is 100 mm wide; energies scale with the width.
    let (lo, hi) = output::bounds(&run.model);
    let width_mm = (hi[1] - lo[1]) * 1e3;
    let of = if (width_mm / 100.0 - 1.0).abs() > 0.05 {
        format!(" (100 mm wide; this one {width_mm:.0} mm)")
    } else {
        String::new()
    };
    let p = &summary.paper;
    for (i, (name, value)) in [
        ("W", p.external_work_j),
        ("U", p.elastic_energy_j),
        ("G_micro", p.g_micro_j),
    ]
    .into_iter()
    .enumerate()
    {
        v.push(
            Series::paper(
                format!("paper, end: {name} = {value} J{of}"),
                vec![(end, value)],
            )
            .color(PALETTE[i]),
        );
    }
    v
}

/// Write the run's files into `dir`: the charts, `curve.csv`, `report.md` and `summary.json`.
pub(super) fn write_outputs(dir: &Path, run: &Run, summary: &Summary) -> Result<(), String> {
    let json = serde_json::to_string_pretty(summary).map_err(|e| e.to_string())?;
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
                vec![Series::line(
                    format!("{} (dembond)", law_label(&summary.law)),
                    run.rows
                        .iter()
                        .map(|r| (r.displacement_m * 1e3, r.stress_pa * 1e-6))
                        .collect(),
                )
                .color(law_color(&summary.law))],
            )?,
            1 => output::line_chart(
                &tmp,
                "Energies (J per m of thickness)",
                "grip displacement (mm)",
                "energy (J)",
                energy_series(run, summary),
            )?,
            _ => output::crack_picture(
                &tmp,
                &run.model,
                "Cracks at the end of loading (Fig. 10)",
                output::Specimen::Tension,
            )?,
        }
        output::rename(&tmp, &dir.join(name))?;
    }
    output::write_file(&dir.join("curve.csv"), output::csv(&run.rows).as_bytes())?;
    output::write_file(&dir.join("report.md"), report(summary).as_bytes())?;
    output::write_file(&dir.join("summary.json"), json.as_bytes())?;
    Ok(())
}
