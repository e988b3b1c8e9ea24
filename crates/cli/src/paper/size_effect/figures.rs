//! The size effect's files (sections 4.2–4.4): Table 4 as CSV and as a chart, Fig. 14 (the CMOD–load curves of
//! the first specimens) and Fig. 15 (log σ_N against log D with Bažant's law, Eq. (20)), the
//! summary and the report.

use super::super::*;
use super::{SizeEffect, FT_PAPER_PA};
use crate::plot::PALETTE;

/// Write the study's files into `dir`.
pub(super) fn write_size_effect(
    dir: &Path,
    s: &SizeEffect,
    se: &toml::Value,
) -> Result<(), String> {
    write_text(&dir.join("table4_peak_loads.csv"), &table4_csv(s))?;
    fig14(dir, s)?;
    table4_chart(dir, s)?;
    fig15(dir, s, se)?;
    write_json(&dir.join("summary.json"), s)?;
    write_text(
        &dir.join("report.md"),
        &super::report::size_effect_report(s),
    )
}

/// The letter of `law`'s panel in the paper's Fig. 14 (a contact bond, b linear, c exponential).
fn panel_letter(law: &str) -> &'static str {
    match law {
        "contact_bond" => "a",
        "linear_softening" => "b",
        _ => "c",
    }
}

/// Table 4 as CSV: the experiment's, the paper's and our peak load of every specimen (N).
fn table4_csv(s: &SizeEffect) -> String {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    let mut csv = String::from("height_mm,seed,experiment_n");
    for law in &laws {
        csv.push_str(&format!(",paper_{law}_n,dembond_{law}_n"));
    }
    csv.push('\n');
    for h in 0..nh {
        for k in 0..ns {
            let exp = s.paper_peak_loads_n["experiment"][h].get(k).copied();
            csv.push_str(&format!(
                "{:.1},{},{}",
                s.heights_m[h] * 1e3,
                s.seeds[k],
                exp.map_or("".into(), |v| format!("{v}"))
            ));
            for &law in &laws {
                let p = s.paper_peak_loads_n[law][h].get(k).copied();
                csv.push_str(&format!(
                    ",{},{:.2}",
                    p.map_or("".into(), |v| format!("{v}")),
                    s.peak_loads_n[law][h][k]
                ));
            }
            csv.push('\n');
        }
    }
    csv
}

/// The mean of each height's loads.
fn means(loads: &[Vec<f64>]) -> Vec<f64> {
    loads.iter().map(|v| mean(v)).collect()
}

/// Fig. 14: CMOD–load curves of the first seed, one panel per law, each height's curve with the
/// paper's mean peak load of that law and height (Table 4) as a dashed level of its colour.
fn fig14(dir: &Path, s: &SizeEffect) -> Result<(), String> {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let panels: Vec<Panel> = s
        .laws
        .iter()
        .enumerate()
        .map(|(li, law)| {
            let curves: Vec<Series> = (0..nh)
                .map(|h| {
                    let r = &s.runs[(li * nh + h) * ns];
                    let label = format!("D = {:.1} mm (dembond)", r.depth_m * 1e3);
                    cmod_series(r, label).color(PALETTE[h])
                })
                .collect();
            let x_max = curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.0))
                .fold(0.0f64, f64::max);
            let paper = s.paper_peak_loads_n.get(law.as_str()).map(|p| means(p));
            // Each height's curve, then its paper level: side by side in the legend.
            let mut series = vec![];
            for (h, curve) in curves.into_iter().enumerate() {
                series.push(curve);
                if let Some(&f) = paper.as_ref().and_then(|p| p.get(h)) {
                    let label = format!("paper: {f:.1} N (D = {:.1} mm)", s.heights_m[h] * 1e3);
                    let level = vec![(0.0, f), (x_max, f)];
                    series.push(Series::paper_line(label, level).color(PALETTE[h]));
                }
            }
            Panel {
                title: format!("Fig. 14({}): {}", panel_letter(law), law_label(law)),
                x_label: "CMOD (mm)".into(),
                y_label: "load F (N, t = 13 mm)".into(),
                series,
            }
        })
        .collect();
    svg(&dir.join("fig14_cmod_load.svg"), &panels)
}

/// Table 4 as a chart: every specimen's peak load against D, ours (filled circles, a line
/// through the means) beside the paper's laws and the experiment (triangles, a dashed line
/// through the means).
fn table4_chart(dir: &Path, s: &SizeEffect) -> Result<(), String> {
    let d_mm: Vec<f64> = s.heights_m.iter().map(|d| d * 1e3).collect();
    let each = |loads: &[Vec<f64>]| -> Vec<(f64, f64)> {
        d_mm.iter()
            .zip(loads)
            .flat_map(|(&d, v)| v.iter().map(move |&f| (d, f)))
            .collect()
    };
    let through = |loads: &[Vec<f64>]| -> Vec<(f64, f64)> {
        d_mm.iter().copied().zip(means(loads)).collect()
    };
    let mut series = vec![];
    if let Some(exp) = s.paper_peak_loads_n.get("experiment") {
        series.push(Series::paper_line("", through(exp)).color(REFERENCE));
        series.push(Series::paper("experiment (paper, Table 4)", each(exp)).color(REFERENCE));
    }
    for law in &s.laws {
        let c = law_color(law);
        if let Some(paper) = s.paper_peak_loads_n.get(law.as_str()) {
            series.push(Series::paper_line("", through(paper)).color(c));
            series.push(
                Series::paper(format!("{} (paper, Table 4)", law_label(law)), each(paper)).color(c),
            );
        }
        let ours = &s.peak_loads_n[law];
        series.push(Series::line("", through(ours)).color(c));
        series.push(Series::markers(format!("{} (dembond)", law_label(law)), each(ours)).color(c));
    }
    let panel = Panel {
        title: "Table 4: peak load against height".into(),
        x_label: "beam height D (mm)".into(),
        y_label: "peak load F_max (N, t = 13 mm)".into(),
        series,
    };
    svg(&dir.join("table4_peak_loads.svg"), &[panel])
}

/// Fig. 15: log σ_N against log D, with Bažant's law at the experiment's fit (from `se`, the
/// paper data's `[size_effect]`) and at our exponential beams' own; the experiment's and the
/// paper's laws' peaks (Table 4) as triangles, ours as filled circles.
fn fig15(dir: &Path, s: &SizeEffect, se: &toml::Value) -> Result<(), String> {
    let nh = s.heights_m.len();
    let b = se["bazant_b"].as_float().unwrap_or(0.156);
    let d0 = se["bazant_d0_m"].as_float().unwrap_or(0.0516);
    let t = se["thickness_m"].as_float().unwrap_or(0.013);
    let (dlo, dhi) = (0.8 * s.heights_m[0], 1.25 * s.heights_m[nh - 1]);
    // Bažant's law with B (f_t = 3.45 MPa) and D0 (m), as log10 σ_N (MPa) against log10 D (mm).
    let bazant_curve = |b: f64, d0: f64| -> Vec<(f64, f64)> {
        (0..=40)
            .map(|k| {
                let d = dlo * (dhi / dlo).powf(k as f64 / 40.0);
                (
                    (d * 1e3).log10(),
                    (1e-6 * fracture::bazant_nominal_strength(b, FT_PAPER_PA, d, d0)).log10(),
                )
            })
            .collect()
    };
    let points = |loads: &Vec<Vec<f64>>| -> Vec<(f64, f64)> {
        (0..nh)
            .flat_map(|h| {
                let d = s.heights_m[h];
                loads[h]
                    .iter()
                    .map(move |&f| {
                        (
                            (d * 1e3).log10(),
                            (1e-6 * fracture::nominal_strength(f, d, t)).log10(),
                        )
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let mut series = vec![
        Series::paper_line(
            format!(
                "paper: Bažant fit of the experiment, B = {b}, D0 = {:.1} mm",
                d0 * 1e3
            ),
            bazant_curve(b, d0),
        )
        .color(REFERENCE),
        Series::paper(
            "experiment (paper, Table 4)",
            points(&s.paper_peak_loads_n["experiment"]),
        )
        .color(REFERENCE),
    ];
    if let Some(fit) = s.bazant_fit.get("exponential_softening") {
        // Our exponential beams' own fit, beside the experiment's law.
        let curve = bazant_curve(fit.b, fit.d0_mm * 1e-3);
        series.push(
            Series::line(
                format!(
                    "exponential (dembond), Bažant fit B = {:.3}, D0 = {:.1} mm",
                    fit.b, fit.d0_mm
                ),
                curve,
            )
            .color(law_color("exponential_softening")),
        );
    }
    for law in &s.laws {
        if let Some(paper) = s.paper_peak_loads_n.get(law.as_str()) {
            series.push(
                Series::paper(
                    format!("{} (paper, Table 4)", law_label(law)),
                    points(paper),
                )
                .color(law_color(law)),
            );
        }
        series.push(
            Series::markers(
                format!("{} (dembond)", law_label(law)),
                points(&s.peak_loads_n[law]),
            )
            .color(law_color(law)),
        );
    }
    svg(
        &dir.join("fig15_size_effect.svg"),
        &[Panel {
            title: "Fig. 15: nominal strength against height".into(),
            x_label: "log10 D (mm)".into(),
            y_label: "log10 σ_N (MPa)".into(),
            series,
        }],
    )
}
