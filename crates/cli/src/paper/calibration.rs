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

/// The stress curves of both tests, one panel each; `size` (m) is the specimens' width.
fn panels(s: &Calibration, size: f64) -> Vec<Panel> {
    let height = 2.0 * size;
    vec![
        Panel {
            title: "Uniaxial compression".into(),
            x_label: "axial strain (‰)".into(),
            y_label: "stress (MPa)".into(),
            series: s
                .runs
                .iter()
                .filter(|o| o.test == cal::Test::UniaxialCompression)
                .map(|o| {
                    Series::line(
                        law_label(&o.law),
                        o.rows
                            .iter()
                            .map(|w| (1e3 * w.displacement_m / height, 1e-6 * w.stress_pa))
                            .collect(),
                    )
                })
                .collect(),
        },
        Panel {
            title: "Brazilian disk".into(),
            x_label: "platen displacement (mm)".into(),
            y_label: "2F/(πD) (MPa)".into(),
            series: s
                .runs
                .iter()
                .filter(|o| o.test == cal::Test::Brazilian)
                .map(|o| {
                    Series::line(
                        law_label(&o.law),
                        o.rows
                            .iter()
                            .map(|w| (1e3 * w.displacement_m, 1e-6 * w.stress_pa))
                            .collect(),
                    )
                })
                .collect(),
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
