//! The size effect's report (sections 4.2–4.4): the runs and their calibrations, Table 4 beside
//! the paper's, the paper's orderings of the laws, Bažant's law fitted to each column
//! (Eq. (20)), K_IC (Eq. (19)) and the fracture process zone at the peak (Fig. 16).

use super::super::*;
use super::SizeEffect;

/// The Markdown report.
pub(super) fn size_effect_report(s: &SizeEffect) -> String {
    let mut out = intro(s);
    calibrations(s, &mut out);
    table4(s, &mut out);
    orderings(s, &mut out);
    bazant(s, &mut out);
    fracture_zone(s, &mut out);
    if !s.warnings.is_empty() {
        out.push('\n');
        out.push_str(&super::super::quick::warnings_section(&s.warnings));
    }
    out
}

/// The title and what ran, where and how long.
fn intro(s: &SizeEffect) -> String {
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    let p = &s.provenance;
    let softening = laws.iter().find(|l| **l != "contact_bond");
    let d_over_r = softening.map_or("150".into(), |l| {
        format!("{:.0}", s.heights_m[0] / s.mean_radius_m[*l][0])
    });
    format!(
        "# Size effect of mode I fracture (paper sections 4.2–4.4, Table 4, Figs. 14–16)\n\n{}\
         Three-point bending with the Table 3 parameters; R̄ = D/{d_over_r} for the softening laws (one \
         packing per seed, scaled to every height: geometrically similar specimens), R̄ = 0.5 mm \
         for the contact bond. Loads for t = 13 mm. `{}` on {}, {} threads, {}; \
         **wall time {:.0} s ({:.1} min)** for {} runs (their own times, reused runs \
         included, sum to {:.2} core-hours). Supports: {}. Packings: {}.\n\n",
        super::super::quick::report_caveat(&s.differs_from_paper),
        p.command,
        p.date,
        p.threads,
        p.machine,
        p.wall_s,
        p.wall_s / 60.0,
        s.runs.len(),
        s.runs.iter().map(|r| r.wall_s).sum::<f64>() / 3600.0,
        s.supports,
        match s.graded_band_over_depth {
            Some(w) => format!(
                "graded, fine in a band {w} D wide around mid-span, {} times \
                 coarser elsewhere where that is at most D/50 (uniform otherwise)",
                s.graded_coarsening
            ),
            None => "uniform".into(),
        }
    )
}

/// The calibrated stiffnesses and strengths (where asked), and which laws ran.
fn calibrations(s: &SizeEffect, out: &mut String) {
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    if let Some(c) = &s.stiffness_calibration {
        out.push_str(
            "Stiffnesses calibrated to Table 2's E and ν on our packing (uniaxial compression, \
             50 × 100 mm, R̄ = 0.5 mm; K_s/K_n set by secant on ν, both scaled by E's error, until \
             E is within 2 % and ν within 0.005 of Table 2's, at most 4 rounds), before the \
             strengths:\n\n\
             | law | K_n (GN/m) | K_s (GN/m) | K_s/K_n | rounds | E, ν with Table 3 | E, ν calibrated | Table 2 |\n\
             | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for (law, k) in c {
            out.push_str(&format!(
                "| {law} | {:.2} | {:.2} | {:.3} | {} | {:.2} GPa, {:.3} | {:.2} GPa, {:.3} | {:.2} GPa, {:.2} |\n",
                k.kn_n_per_m * 1e-9,
                k.ks_n_per_m * 1e-9,
                k.ks_n_per_m / k.kn_n_per_m,
                k.rounds,
                k.e_table3_gpa,
                k.nu_table3,
                k.e_calibrated_gpa,
                k.nu_calibrated,
                k.e_paper_gpa,
                k.nu_paper
            ));
        }
        out.push('\n');
    }
    if let Some(c) = &s.strength_calibration {
        out.push_str(
            "Strengths calibrated to Table 2's tensile strength on our packing (Brazilian disk, \
             50 mm, R̄ = 0.5 mm; σ_t and σ_s of Table 3 scaled by one factor per law, by secant \
             rounds until f_t is within 2 % of Table 2's or the rounds allowed \
             (`--calibration-rounds`) run out; one round is one proportional step):\n\n\
             | law | factor | rounds | f_t with Table 3 (MPa) | f_t calibrated (MPa) | Table 2 (MPa) |\n\
             | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for (law, k) in c {
            out.push_str(&format!(
                "| {law} | {:.3} | {} | {:.2} | {:.2} | {:.2} |\n",
                k.factor, k.rounds, k.ft_table3_mpa, k.ft_calibrated_mpa, k.ft_paper_mpa
            ));
        }
        out.push('\n');
    }
    if laws.len() < LawKind::all().len() {
        let run: Vec<&str> = laws.iter().map(|l| law_label(l)).collect();
        out.push_str(&format!(
            "Laws run (`--laws`): {} only; the paper's ordering of the three laws is not \
             assessed.\n\n",
            run.join(", ")
        ));
    }
}

/// Table 4: every specimen's peak load, the paper's beside ours, and the average errors.
fn table4(s: &SizeEffect, out: &mut String) {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    let columns: String = laws
        .iter()
        .map(|l| format!(" {} |", law_label(l)))
        .collect();
    out.push_str(&format!(
        "## Table 4: peak loads (N), paper / dembond\n\n\
         | D (mm) | specimen | experiment |{columns}\n\
         | ---: | ---: | ---: |{}\n",
        " ---: |".repeat(laws.len())
    ));
    for h in 0..nh {
        for k in 0..ns {
            let exp = s.paper_peak_loads_n["experiment"][h]
                .get(k)
                .map_or("–".into(), |v| format!("{v}"));
            out.push_str(&format!(
                "| {:.1} | {} | {exp} |",
                s.heights_m[h] * 1e3,
                k + 1
            ));
            for &law in &laws {
                let paper = s.paper_peak_loads_n[law][h]
                    .get(k)
                    .map_or("–".into(), |v| format!("{v}"));
                out.push_str(&format!(
                    " {paper} / **{:.1}** |",
                    s.peak_loads_n[law][h][k]
                ));
            }
            out.push('\n');
        }
    }
    out.push_str("| average error | | 0.0 |");
    for &law in &laws {
        out.push_str(&format!(
            " {} / **{:.1}** |",
            s.paper_average_error_n
                .get(law)
                .map_or("–".into(), |v| format!("{v}")),
            s.average_error_n[law]
        ));
    }
    out.push_str(&format!(
        "\n\nAverage error: the mean over the heights of |mean simulated − mean experimental \
         peak|{}.\n\n",
        if nh < 4 {
            " (over the quick variant's heights only)"
        } else {
            ""
        },
    ));
}

/// The mean peaks of each height and, when all three laws ran, the paper's orderings of them.
fn orderings(s: &SizeEffect, out: &mut String) {
    let nh = s.heights_m.len();
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    let columns: String = laws
        .iter()
        .map(|l| format!(" {} |", law_label(l)))
        .collect();
    match (s.experiment_bracketed, s.ordering_holds) {
        (Some(bracketed), Some(ordered)) => {
            out.push_str(
                "Mean peaks (N) and the paper's ordering at each height:\n\n\
                 | D (mm) | experiment | contact bond | linear softening | exponential softening | \
                 contact bond < experiment < linear | contact bond < exponential < linear |\n\
                 | ---: | ---: | ---: | ---: | ---: | --- | --- |\n",
            );
            for h in 0..nh {
                let o = s.ordering_at(h);
                let yes = |b: bool| if b { "yes" } else { "**no**" };
                out.push_str(&format!(
                    "| {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} |\n",
                    s.heights_m[h] * 1e3,
                    o.experiment,
                    o.contact,
                    o.linear,
                    o.exponential,
                    yes(o.bracketed),
                    yes(o.laws_ordered)
                ));
            }
            let holds = |b: bool| if b { "holds" } else { "does not hold" };
            out.push_str(&format!(
                "\nAt every height: contact bond below the experiment and linear softening above \
                 it **{}**; contact bond < exponential < linear softening **{}**.\n\n",
                holds(bracketed),
                holds(ordered)
            ));
        }
        _ => {
            out.push_str(&format!(
                "Mean peaks (N) at each height:\n\n| D (mm) | experiment |{columns}\n\
                 | ---: | ---: |{}\n",
                " ---: |".repeat(laws.len())
            ));
            for h in 0..nh {
                out.push_str(&format!(
                    "| {:.1} | {:.1} |",
                    s.heights_m[h] * 1e3,
                    mean(&s.paper_peak_loads_n["experiment"][h])
                ));
                for &law in &laws {
                    out.push_str(&format!(" {:.1} |", mean(&s.peak_loads_n[law][h])));
                }
                out.push('\n');
            }
            out.push('\n');
        }
    }
}

/// Bažant's law fitted to the experiment's, the paper's and our peaks.
fn bazant(s: &SizeEffect, out: &mut String) {
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    out.push_str(
        "## Bažant's law fitted to each column (Eq. (20))\n\n\
         A least-squares line through (D, 1/σ_N²) of every specimen (Bažant's regression). B f_t is \
         the small-size limit of σ_N (a strength), B f_t √D_0 sets σ_N ≈ B f_t √(D_0/D) at large \
         sizes (a toughness); B with f_t = 3.45 MPa. The paper quotes B = 0.156, D_0 = 51.6 mm \
         for the experiment.\n\n\
         | peaks | B f_t (MPa) | B | D_0 (mm) | B f_t √D_0 (MPa√m) |\n\
         | --- | ---: | ---: | ---: | ---: |\n",
    );
    let mut fit_rows = vec![("experiment".to_string(), "experiment".to_string())];
    for &law in &laws {
        fit_rows.push((format!("paper_{law}"), format!("paper, {}", law_label(law))));
        fit_rows.push((law.to_string(), format!("**dembond, {}**", law_label(law))));
    }
    for (key, label) in fit_rows {
        match s.bazant_fit.get(&key) {
            Some(f) => out.push_str(&format!(
                "| {label} | {:.3} | {:.3} | {:.1} | {:.4} |\n",
                f.b_ft_mpa, f.b, f.d0_mm, f.large_size_mpa_sqrt_m
            )),
            None => out.push_str(&format!("| {label} | – | – | – | – |\n")),
        }
    }
    out.push('\n');
}

/// K_IC, σ_N, L_c/D and L_p/D per height and law, the figures and Fig. 16's crack pictures.
fn fracture_zone(s: &SizeEffect, out: &mut String) {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    out.push_str(
        "## K_IC (Eq. 19) and the fracture process zone at the peak (Fig. 16)\n\n\
         | D (mm) | law | R̄ (mm) | mean K_IC (MPa√m) | mean σ_N (MPa) | L_c/D | L_p/D |\n\
         | ---: | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for h in 0..nh {
        for &law in &laws {
            out.push_str(&format!(
                "| {:.1} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |\n",
                s.heights_m[h] * 1e3,
                law_label(law),
                s.mean_radius_m[law][h] * 1e3,
                mean(&s.kic_mpa_sqrt_m[law][h]),
                mean(&s.nominal_strength_mpa[law][h]),
                s.crack_over_depth[law][h],
                s.process_zone_over_depth[law][h],
            ));
        }
    }
    out.push_str(
        "\nL_c: broken crack above the notch tip; L_p: band of softened, unbroken bonds beyond \
         it (both within D/4 of mid-span).\n\n\
         ![Table 4](table4_peak_loads.svg)\n\n![Fig. 14](fig14_cmod_load.svg)\n\n![Fig. 15](fig15_size_effect.svg)\n\n### Fig. 16: \
         cracks at the peak (first specimen of each height)\n\n",
    );
    for &law in &laws {
        for h in 0..nh {
            let r = &s.runs[(laws.iter().position(|l| *l == law).unwrap_or(0) * nh + h) * ns];
            out.push_str(&format!(
                "- {} D = {:.1} mm: [cracks_at_peak.svg](runs/{}_D{:.1}mm_s{}/cracks_at_peak.svg)\n",
                law_label(law),
                r.depth_m * 1e3,
                law,
                r.depth_m * 1e3,
                r.seed
            ));
        }
    }
}
