//! The size dependency's files (section 3.3): Fig. 12 (the CMOD–load curves), Fig. 13 (K_IC
//! against √R̄ with Eq. (18) at the fitted α), `kic.csv`, the summary and the report.

use super::super::*;
use super::SizeDependency;
use crate::plot::PALETTE;
use plotters::style::RGBColor;

/// Write the study's files into `dir`; `sigma_t` (Pa) is the bonds' tensile strength, for
/// Eq. (18).
pub(super) fn write_size_dependency(
    dir: &Path,
    s: &SizeDependency,
    sigma_t: f64,
) -> Result<(), String> {
    fig12(dir, s, sigma_t)?;
    fig13(dir, s, sigma_t)?;
    write_text(&dir.join("kic.csv"), &kic_csv(s))?;
    write_json(&dir.join("summary.json"), s)?;
    write_text(&dir.join("report.md"), &size_dependency_report(s))
}

/// The peak load (N, t = 13 mm) of a beam of depth `d` (m) and notch 0.4 D whose K_IC (Eq. (19))
/// is `kic` MPa·√m.
fn peak_for_kic(kic: f64, d: f64) -> f64 {
    1e6 * kic / fracture::kic_three_point_bending(1.0, 0.013, d, 0.4 * d)
}

/// A light shade of `c`, for the single specimens behind their means.
fn lighter(c: RGBColor) -> RGBColor {
    let l = |v: u8| ((v as u16 + 2 * 255) / 3) as u8;
    RGBColor(l(c.0), l(c.1), l(c.2))
}

/// Fig. 12: CMOD–load curves, one panel per law, with the peak load that the paper's K_IC gives
/// our beam (Eq. (19)): the exponential bond's 0.777 MPa·√m, and the contact bond's Eq. (18)
/// with the paper's α = 2.12 at each R̄ (`sigma_t` in Pa), as dashed levels.
fn fig12(dir: &Path, s: &SizeDependency, sigma_t: f64) -> Result<(), String> {
    let n = s.mean_radius_m.len();
    let d = s.depth_m;
    let panel = |i: usize, law: &str| {
        // Seed 1 of each radius (every seed's curve is in its run folder).
        let curves: Vec<(usize, Series)> = (0..n)
            .filter_map(|k| s.first_run(law, k).map(|r| (k, r)))
            .map(|(k, r)| {
                let label = format!(
                    "R̄ = {:.2} mm, seed {} (dembond)",
                    r.mean_radius_m * 1e3,
                    r.seed
                );
                (k, cmod_series(r, label).color(PALETTE[k % PALETTE.len()]))
            })
            .collect();
        let x_max = curves
            .iter()
            .flat_map(|(_, c)| c.points.iter().map(|p| p.0))
            .fold(0.0f64, f64::max);
        let level = |f: f64| vec![(0.0, f), (x_max, f)];
        let alpha = s.paper_contact_bond_alpha;
        let mut series = vec![];
        for (k, curve) in curves {
            series.push(curve);
            if law == "contact_bond" {
                // Each radius's curve, then the peak that the paper's α gives it.
                let r = s.mean_radius_m[k];
                let kic = 1e-6 * sigma_t * (std::f64::consts::PI * alpha * r).sqrt();
                let f = peak_for_kic(kic, d);
                let label = format!("paper: α = {alpha} → {f:.0} N (R̄ = {:.2} mm)", r * 1e3);
                series.push(Series::paper_line(label, level(f)).color(PALETTE[k % PALETTE.len()]));
            }
        }
        if law == "exponential_softening" {
            let k = s.paper_kic_exponential_mpa_sqrt_m;
            let f = peak_for_kic(k, d);
            let label = format!("paper: K_IC = {k} MPa√m → {f:.0} N");
            series.push(Series::paper_line(label, level(f)).color(REFERENCE));
        }
        Panel {
            title: format!("Fig. 12({}): {}", ["a", "b"][i], law_label(law)),
            x_label: "CMOD (mm)".into(),
            y_label: "load F (N, t = 13 mm)".into(),
            series,
        }
    };
    let panels = [panel(0, "contact_bond"), panel(1, "exponential_softening")];
    svg(&dir.join("fig12_cmod_load.svg"), &panels)
}

/// Fig. 13's series of the paper: Eq. (18) with its α (`sigma_t` in Pa) and its constant
/// exponential K_IC, as dashed lines up to √R̄ = `x_hi`, and both at its radii as triangles.
fn fig13_paper(s: &SizeDependency, sigma_t: f64, x_hi: f64) -> Vec<Series> {
    let alpha = s.paper_contact_bond_alpha;
    let kic = s.paper_kic_exponential_mpa_sqrt_m;
    let eq18 =
        |sqrt_r_mm: f64| 1e-6 * sigma_t * (std::f64::consts::PI * alpha * 1e-3).sqrt() * sqrt_r_mm;
    let curve: Vec<(f64, f64)> = (0..=20)
        .map(|k| x_hi * k as f64 / 20.0)
        .map(|x| (x, eq18(x)))
        .collect();
    let (cb, ex) = (
        law_color("contact_bond"),
        law_color("exponential_softening"),
    );
    let radii: Vec<f64> = floats(&paper()["size_dependency"]["mean_radius_m"])
        .iter()
        .map(|r| (r * 1e3).sqrt())
        .collect();
    vec![
        Series::paper_line(format!("paper: Eq. (18), α = {alpha}"), curve).color(cb),
        Series::paper_line(
            format!("paper: exponential K_IC = {kic} MPa√m"),
            vec![(0.0, kic), (x_hi, kic)],
        )
        .color(ex),
        Series::paper(
            "paper, contact bond at its R̄ (α = 2.12)",
            radii.iter().map(|&x| (x, eq18(x))).collect(),
        )
        .color(cb),
        Series::paper(
            "paper, exponential at its R̄",
            radii.iter().map(|&x| (x, kic)).collect(),
        )
        .color(ex),
    ]
}

/// Fig. 13: K_IC against √R̄, ours (each specimen light, the means full) with Eq. (18) at our
/// fitted α, beside the paper's.
fn fig13(dir: &Path, s: &SizeDependency, sigma_t: f64) -> Result<(), String> {
    let sqrt_r = |r: f64| (r * 1e3).sqrt();
    let paper_r = floats(&paper()["size_dependency"]["mean_radius_m"]);
    let r_hi = s
        .mean_radius_m
        .iter()
        .chain(&paper_r)
        .fold(0.0f64, |a, &b| a.max(b));
    let x_hi = sqrt_r(r_hi * 1.1);
    let fit: Vec<(f64, f64)> = (0..=20)
        .map(|k| {
            let r = r_hi * 1.1 * k as f64 / 20.0;
            (
                sqrt_r(r),
                1e-6 * sigma_t * (std::f64::consts::PI * s.contact_bond_alpha * r).sqrt(),
            )
        })
        .collect();
    let pts = |law: &str| -> Vec<(f64, f64)> {
        s.mean_radius_m
            .iter()
            .zip(&s.kic_mpa_sqrt_m[law])
            .map(|(&r, &k)| (sqrt_r(r), k))
            .collect()
    };
    let each = |law: &str| -> Vec<(f64, f64)> {
        s.mean_radius_m
            .iter()
            .zip(&s.kic_by_seed_mpa_sqrt_m[law])
            .flat_map(|(&r, v)| v.iter().map(move |&k| (sqrt_r(r), k)))
            .collect()
    };
    let mean_of = if s.seeds.len() > 1 {
        format!(", mean of up to {}", s.seeds.len())
    } else {
        String::new()
    };
    let (cb, ex) = ("contact_bond", "exponential_softening");
    // Each specimen first, so that the means are drawn on top of them.
    let mut series = vec![];
    if s.seeds.len() > 1 {
        series.push(
            Series::markers("contact bond, each specimen", each(cb)).color(lighter(law_color(cb))),
        );
        series.push(
            Series::markers("exponential softening, each specimen", each(ex))
                .color(lighter(law_color(ex))),
        );
    }
    series.extend([
        Series::markers(format!("contact bond (dembond{mean_of})"), pts(cb)).color(law_color(cb)),
        Series::markers(format!("exponential softening (dembond{mean_of})"), pts(ex))
            .color(law_color(ex)),
        Series::line(
            format!("Eq. (18), our fitted α = {:.2}", s.contact_bond_alpha),
            fit,
        )
        .color(law_color(cb)),
    ]);
    series.extend(fig13_paper(s, sigma_t, x_hi));
    let panel = Panel {
        title: "Fig. 13: K_IC against √R̄".into(),
        x_label: "√R̄ (√mm)".into(),
        y_label: "K_IC (MPa·√m)".into(),
        series,
    };
    svg(&dir.join("fig13_kic_sqrt_radius.svg"), &[panel])
}

/// Every kept run's peak load and K_IC.
fn kic_csv(s: &SizeDependency) -> String {
    let mut csv = String::from("law,mean_radius_m,seed,peak_load_n,kic_mpa_sqrt_m,steps,wall_s\n");
    for r in &s.runs {
        csv.push_str(&format!(
            "{},{:e},{},{:.4},{:.5},{},{:.1}\n",
            r.law, r.mean_radius_m, r.seed, r.peak_load_n, r.kic_mpa_sqrt_m, r.steps, r.wall_s
        ));
    }
    csv
}

/// The Markdown report: the table per radius, the figures beside the paper's, the rejected runs.
fn size_dependency_report(s: &SizeDependency) -> String {
    let p = &s.provenance;
    let mut out = format!(
        "# Particle-size dependency (paper section 3.3, Figs. 12–13)\n\n{}\
         Three-point bending, D = {:.0} mm, σ_t = 6 MPa, σ_s = 12 MPa, g_f = 61 N/m, {} per \
         radius{}{}. `{}` on {}, {} threads, {}; wall time {:.0} s (the kept runs' own times, \
         reused ones included, sum to {:.1} core-hours).\n\n\
         | R̄ (mm) | particles | contact bond F_max (N) | contact bond K_IC (MPa√m) | \
         exponential F_max (N) | exponential K_IC (MPa√m) | exponential K_IC of each specimen |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n",
        super::super::quick::report_caveat(&s.differs_from_paper),
        s.depth_m * 1e3,
        if s.seeds.len() == 1 {
            "one specimen (seed 1)".to_string()
        } else {
            format!("{} specimens (seeds 1–{})", s.seeds.len(), s.seeds.len())
        },
        if s.seeds.len() == 1 {
            ""
        } else {
            "; loads and K_IC are means over the specimens"
        },
        match (s.graded_band_over_depth, s.graded_coarse_radius_m) {
            (Some(w), Some(c)) => format!(
                "; graded packings: R̄ in a band {w} D wide around mid-span, mean radius {:.2} mm \
                 elsewhere for every R̄ (so the beams differ only where the crack runs)",
                c * 1e3
            ),
            _ => String::new(),
        },
        p.command,
        p.date,
        p.threads,
        p.machine,
        p.wall_s,
        s.runs.iter().map(|r| r.wall_s).sum::<f64>() / 3600.0
    );
    radius_rows(s, &mut out);
    out.push_str(&format!(
        "\n| figure | paper | dembond |\n| --- | ---: | ---: |\n\
         | exponential K_IC (MPa√m) | 0.777, constant | mean {:.3} ({:+.1} %) |\n\
         | spread of the exponential K_IC over R̄, (max−min)/mean | ≈ 0 | {:.1} % |\n\
         {}{}\
         | contact bond α of Eq. (18) | {:.2} | {:.2} |\n\n\
         ![CMOD–load](fig12_cmod_load.svg)\n\n![K_IC against √R̄](fig13_kic_sqrt_radius.svg)\n\n\
         Each run's curve, summary and crack picture at the peak are in `runs/`.\n",
        mean(&s.kic_mpa_sqrt_m["exponential_softening"]),
        100.0 * s.exponential_kic_vs_paper_rel,
        100.0 * s.exponential_kic_spread_rel,
        s.exponential_kic_scatter_rel
            .map_or(String::new(), |c| format!(
                "| scatter between specimens of one radius (pooled std/mean; a mean's standard \
             error is this/√(specimens), {} at most) | – | {:.1} % |\n",
                s.seeds.len(),
                100.0 * c
            )),
        s.exponential_kic_slope_per_sqrt_mm
            .map_or(String::new(), |(b, e)| format!(
                "| slope of the exponential K_IC against √R̄, least squares over every specimen \
                 (MPa√m per √mm, ± standard error) | 0 | {b:+.3} ± {e:.3} ({:.1} standard errors) |\n",
                b / e
            )),
        s.paper_contact_bond_alpha,
        s.contact_bond_alpha,
    ));
    if !s.rejected_specimens.is_empty() {
        out.push_str(&format!(
            "\n**Rejected runs** ({}: a defective packing, or a run that lost its load to a \
             mechanism; the specimen is left out for both laws at that radius):\n\n",
            s.rejected_specimens.len()
        ));
        for why in &s.rejected_specimens {
            out.push_str(&format!("- {why}\n"));
        }
    }
    if !s.warnings.is_empty() {
        out.push('\n');
        out.push_str(&super::super::quick::warnings_section(&s.warnings));
    }
    out
}

/// One row per radius: particles, both laws' peak and K_IC, each exponential specimen's K_IC.
fn radius_rows(s: &SizeDependency, out: &mut String) {
    for (i, r) in s.mean_radius_m.iter().enumerate() {
        let v = &s.kic_by_seed_mpa_sqrt_m["exponential_softening"][i];
        // A few specimens are listed; many are summarized by their range.
        let each = if v.len() <= 5 {
            let each: Vec<String> = v.iter().map(|k| format!("{k:.3}")).collect();
            each.join(" / ")
        } else {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &k| {
                    (a.min(k), b.max(k))
                });
            format!("{lo:.3} – {hi:.3} ({} specimens)", v.len())
        };
        let se = s
            .exponential_kic_standard_error_mpa_sqrt_m
            .as_ref()
            .map_or(String::new(), |e| format!(" ± {:.3}", e[i]));
        out.push_str(&format!(
            "| {:.2} | {} | {:.1} | {:.3} | {:.1} | {:.3}{se} | {each} |\n",
            r * 1e3,
            s.first_run("exponential_softening", i)
                .map_or(0, |r| r.n_particles),
            s.peak_loads_n["contact_bond"][i],
            s.kic_mpa_sqrt_m["contact_bond"][i],
            s.peak_loads_n["exponential_softening"][i],
            s.kic_mpa_sqrt_m["exponential_softening"][i],
        ));
    }
}
