//! Calibration (section 4.1, Table 2): E, ν, f_t and σ_c of each law with the Table 3
//! parameters, from uniaxial compression and Brazilian disk tests.

use super::*;
use dembond_engine::calibration as cal;

/// One law's calibrated macro properties.
#[derive(Clone, Debug, Serialize)]
pub struct MacroProperties {
    /// Young's modulus (GPa).
    pub e_gpa: Option<f64>,
    /// Poisson ratio.
    pub nu: Option<f64>,
    /// Brazilian splitting tensile strength (MPa).
    pub ft_mpa: f64,
    /// Uniaxial compressive strength (MPa).
    pub ucs_mpa: f64,
}

/// Result of the calibration study (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// Width of the compression specimen (height twice that) and diameter of the disk (m).
    pub size_m: f64,
    /// Mean radius (m).
    pub mean_radius_m: f64,
    /// Ours, per law.
    pub dembond: BTreeMap<String, MacroProperties>,
    /// The paper's Table 2 (experiment and the three laws), as transcribed.
    pub paper: toml::Value,
    /// What the run changes from the paper's setting (the quick variant's); empty for the
    /// paper's.
    pub differs_from_paper: Vec<String>,
    /// What a user must know about the runs; empty when nothing.
    pub warnings: Vec<String>,
    /// Where and when.
    pub provenance: Provenance,
    /// Every test.
    pub runs: Vec<dembond_engine::calibration::Outcome>,
}

/// Section 4.1: compression and Brazilian tests of the three laws with the Table 3 parameters.
pub fn calibration(opts: &StudyOptions) -> Result<Calibration, String> {
    let start = Instant::now();
    let opts = &opts.for_case();
    let data = paper();
    let (size, r) = calibration_size(opts);
    let specs = calibration_specs(opts);
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let weights: Vec<f64> = specs.iter().map(calibration_seconds).collect();
    let expected = schedule(&weights, rayon::current_num_threads());
    let stage =
        crate::progress::Stage::items("calibration", "tests", weights, opts.quiet).expect(expected);
    let runs: Vec<cal::Outcome> = specs
        .par_iter()
        .enumerate()
        .with_max_len(1)
        .map(|(k, s)| {
            stage.item_started(k);
            let o = cal::run(s)?;
            stage.item_done(
                k,
                &format!("{} {:?}: {:.2} MPa", o.law, o.test, o.strength_pa * 1e-6),
            );
            Ok(o)
        })
        .collect::<Result<_, String>>()?;
    stage.finish();
    let mut dembond = BTreeMap::new();
    for pair in runs.chunks(2) {
        let (ucs, bz) = (&pair[0], &pair[1]);
        dembond.insert(
            ucs.law.clone(),
            MacroProperties {
                e_gpa: ucs.youngs_modulus_pa.map(|e| e * 1e-9),
                nu: ucs.poisson_ratio,
                ft_mpa: bz.strength_pa * 1e-6,
                ucs_mpa: ucs.strength_pa * 1e-6,
            },
        );
    }
    let s = Calibration {
        size_m: size,
        mean_radius_m: r,
        dembond,
        paper: data["limestone"]["table2"].clone(),
        differs_from_paper: opts.differences("calibration"),
        warnings: opts.warnings.list(),
        provenance: Provenance::since(start),
        runs,
    };
    write_text(&opts.out.join("curves.csv"), &curves_csv(&s))?;
    svg(&opts.out.join("calibration_curves.svg"), &panels(&s, size))?;
    write_json(&opts.out.join("summary.json"), &s)?;
    write_text(&opts.out.join("report.md"), &calibration_report(&s))?;
    Ok(s)
}

/// The width of the compression specimen (height twice that) and diameter of the disk, and
/// the mean radius (m): the paper's, or the quick variant's smaller specimens.
fn calibration_size(opts: &StudyOptions) -> (f64, f64) {
    if opts.quick {
        (0.025, 0.5e-3)
    } else {
        (0.05, 0.5e-3)
    }
}

/// The tests of the study with `opts`: compression and Brazilian of each law, Table 3's
/// parameters.
pub(crate) fn calibration_specs(opts: &StudyOptions) -> Vec<cal::Spec> {
    let (size, r) = calibration_size(opts);
    let t3 = &paper()["limestone"]["table3"];
    let mut specs = vec![];
    for law in LawKind::all() {
        let t = &t3[law.key()];
        let micro = [
            t["sigma_t_pa"].as_float().unwrap_or(0.0),
            t["sigma_s_pa"].as_float().unwrap_or(0.0),
            t.get("g_f").and_then(|g| g.as_float()).unwrap_or(0.0),
        ];
        specs.extend(table2_specs(law, micro, size, r));
    }
    specs
}

/// Every test's curve (`curves.csv`).
fn curves_csv(s: &Calibration) -> String {
    let mut csv =
        String::from("law,test,step,displacement_m,stress_pa,lateral_strain,broken,softened\n");
    for o in &s.runs {
        for w in &o.rows {
            csv.push_str(&format!(
                "{},{:?},{},{:e},{:e},{:e},{},{}\n",
                o.law,
                o.test,
                w.step,
                w.displacement_m,
                w.stress_pa,
                w.lateral_strain,
                w.broken_bonds,
                w.softened_bonds
            ));
        }
    }
    csv
}

/// A Table 2 figure of the paper's (`law` "experiment" or a law key, `key` e.g. "e_gpa").
fn table2(s: &Calibration, law: &str, key: &str) -> Option<f64> {
    s.paper.get(law)?.get(key)?.as_float()
}

/// The range "lo–hi" of the paper's three laws' Table 2 `key`.
fn laws_range(s: &Calibration, key: &str) -> String {
    let v: Vec<f64> = LawKind::all()
        .iter()
        .filter_map(|l| table2(s, l.key(), key))
        .collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    format!("{lo}–{hi}")
}

/// One law's curve of `test`, x by `x` (from displacement, m) and y in MPa.
fn curves(s: &Calibration, test: cal::Test, x: &dyn Fn(f64) -> f64) -> Vec<Series> {
    s.runs
        .iter()
        .filter(|o| o.test == test)
        .map(|o| {
            let pts = o
                .rows
                .iter()
                .map(|w| (x(w.displacement_m), 1e-6 * w.stress_pa));
            Series::line(format!("{} (dembond)", law_label(&o.law)), pts.collect())
                .color(law_color(&o.law))
        })
        .collect()
}

/// The stress curves of both tests, one panel each, with Table 2's targets: E as the slope
/// of a dashed line and each law's σ_c as a level in compression, f_t as a level in the
/// Brazilian test; `size` (m) is the specimens' width.
fn panels(s: &Calibration, size: f64) -> Vec<Panel> {
    let height = 2.0 * size;
    let mut compression = curves(s, cal::Test::UniaxialCompression, &|u| 1e3 * u / height);
    let mut brazilian = curves(s, cal::Test::Brazilian, &|u| 1e3 * u);
    let extent = |v: &[Series]| {
        let pts = || v.iter().flat_map(|s| s.points.iter());
        let x = pts().map(|p| p.0).fold(0.0f64, f64::max);
        (x, pts().map(|p| p.1).fold(0.0f64, f64::max))
    };
    let (x_max, y_max) = extent(&compression);
    if let Some(e) = table2(s, "experiment", "e_gpa") {
        // σ (MPa) = E (GPa) · ε (‰), up to the highest stress drawn.
        let top = y_max.max(15.0);
        let label = format!(
            "target E = {e} GPa (Table 2; paper's laws {})",
            laws_range(s, "e_gpa")
        );
        compression
            .push(Series::paper_line(label, vec![(0.0, 0.0), (top / e, top)]).color(REFERENCE));
    }
    for law in LawKind::all() {
        if let Some(ucs) = table2(s, law.key(), "ucs_mpa") {
            let label = format!("paper σ_c, {}: {ucs} MPa", law_label(law.key()));
            let level = vec![(0.0, ucs), (x_max, ucs)];
            compression.push(Series::paper_line(label, level).color(law_color(law.key())));
        }
    }
    let (x_max, _) = extent(&brazilian);
    if let Some(ft) = table2(s, "experiment", "ft_mpa") {
        let label = format!(
            "target f_t = {ft} MPa (Table 2; paper's laws {})",
            laws_range(s, "ft_mpa")
        );
        brazilian.push(Series::paper_line(label, vec![(0.0, ft), (x_max, ft)]).color(REFERENCE));
    }
    vec![
        Panel {
            title: "Uniaxial compression".into(),
            x_label: "axial strain (‰)".into(),
            y_label: "stress (MPa)".into(),
            series: compression,
        },
        Panel {
            title: "Brazilian disk".into(),
            x_label: "platen displacement (mm)".into(),
            y_label: "2F/(πD) (MPa)".into(),
            series: brazilian,
        },
    ]
}

fn calibration_report(s: &Calibration) -> String {
    let p = &s.provenance;
    let paper = |law: &str, key: &str| {
        s.paper
            .get(law)
            .and_then(|t| t.get(key))
            .and_then(|v| v.as_float())
            .map_or("–".into(), |v| format!("{v}"))
    };
    let opt = |v: Option<f64>, digits: usize| v.map_or("–".into(), |x| format!("{x:.digits$}"));
    let mut out = format!(
        "# Calibration (paper section 4.1, Table 2)\n\n{}\
         Uniaxial compression of a {:.0} × {:.0} mm rectangle and Brazilian splitting of a {:.0} mm \
         disk, R̄ = {:.2} mm, Table 3 micro parameters, frictionless glued platens. E and ν: \
         secant between 10 % and 50 % of the compressive peak, of the 2D disk assembly. `{}` on \
         {}, {}; wall time {:.0} s.\n\n\
         | model | E (GPa) paper / ours | ν paper / ours | f_t (MPa) paper / ours | σ_c (MPa) paper / ours |\n\
         | --- | ---: | ---: | ---: | ---: |\n\
         | experiment | 15.3 | 0.15 | 3.45 | – |\n",
        super::quick::report_caveat(&s.differs_from_paper),
        s.size_m * 1e3,
        2.0 * s.size_m * 1e3,
        s.size_m * 1e3,
        s.mean_radius_m * 1e3,
        p.command,
        p.date,
        p.machine,
        p.wall_s
    );
    for law in ["contact_bond", "linear_softening", "exponential_softening"] {
        let m = &s.dembond[law];
        out.push_str(&format!(
            "| {} | {} / **{}** | {} / **{}** | {} / **{:.2}** | {} / **{:.2}** |\n",
            law_label(law),
            paper(law, "e_gpa"),
            opt(m.e_gpa, 2),
            paper(law, "nu"),
            opt(m.nu, 3),
            paper(law, "ft_mpa"),
            m.ft_mpa,
            paper(law, "ucs_mpa"),
            m.ucs_mpa
        ));
    }
    out.push('\n');
    out.push_str(&super::quick::warnings_section(&s.warnings));
    out.push_str("![stress curves](calibration_curves.svg)\n");
    out
}

/// The specs of Table 2 for one law: compression and Brazilian, Table 3 parameters.
pub fn table2_specs(
    law: LawKind,
    micro: [f64; 3],
    size_m: f64,
    mean_radius_m: f64,
) -> Vec<cal::Spec> {
    let base = dembond_engine::bending::BendingScene::parse(super::THREE_POINT_BENDING)
        .expect("the embedded scene is valid");
    let mut packing = base.packing.clone();
    packing.radius_min_m = 2.0 * mean_radius_m / (1.0 + super::RADIUS_RATIO);
    packing.radius_max_m = super::RADIUS_RATIO * packing.radius_min_m;
    let mut bond = base.bond.clone();
    bond.law = law.key().into();
    bond.tensile_strength_pa = micro[0];
    bond.shear_strength_pa = micro[1];
    bond.fracture_energy_n_per_m = if law.softens() { micro[2] } else { 0.0 };
    [cal::Test::UniaxialCompression, cal::Test::Brazilian]
        .into_iter()
        .map(|test| cal::Spec {
            test,
            size_m,
            packing: packing.clone(),
            bond: bond.clone(),
            velocity_m_per_s: super::STUDY_VELOCITY_M_PER_S,
            damping: base.integration.damping,
            timestep_safety: base.integration.timestep_safety,
            stop_fraction: 0.7,
        })
        .collect()
}
