//! The quick variants of the paper's studies (sections 3.3–4.4) and the qualitative claims
//! they must show: the size dependency, the size effect, the calibration, and the one report.

mod common;

use dembond::laws::LawKind;
use dembond_cli::paper::{self, StudyOptions};

fn base() -> std::path::PathBuf {
    common::target_dir().join("test_out")
}

fn out(name: &str) -> std::path::PathBuf {
    let d = base().join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The quick variants of the three studies, in one test so that they share the two cores.
#[test]
fn quick_studies_show_the_papers_qualitative_claims() {
    quick_size_dependency();
    let err = quick_size_effect();
    quick_calibration();
    quick_report(err["exponential_softening"]);
}

/// The quick variant's options, into `test_out/NAME`.
fn quick_opts(name: &str) -> StudyOptions {
    StudyOptions {
        out: out(name),
        quick: true,
        quiet: true,
        ..Default::default()
    }
}

/// The size dependency's claims, and `--reuse-runs`.
fn quick_size_dependency() {
    let opts = quick_opts;
    // Section 3.3, D = 50 mm, R̄ = 1, 0.8 and 0.65 mm, one specimen each.
    let sd = paper::size_dependency(&opts("quick_size_dependency")).unwrap();
    let kc = &sd.kic_mpa_sqrt_m["contact_bond"];
    let ke = &sd.kic_mpa_sqrt_m["exponential_softening"];
    let spread = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        (hi - lo) / (v.iter().sum::<f64>() / v.len() as f64)
    };
    // Regularization: at the same strength, the softening bond is tougher at every radius, and
    // its toughness varies less over R̄ than the brittle bond's.
    for i in 0..3 {
        assert!(ke[i] > kc[i], "radius {i}: {} vs {}", ke[i], kc[i]);
    }
    assert!(spread(ke) < spread(kc), "{ke:?} vs {kc:?}");
    // The brittle bond's toughness grows with the radius (Eq. (18)): largest above smallest.
    assert!(kc[0] > kc[2], "{kc:?}");
    assert!(sd.contact_bond_alpha > 0.0);
    for f in [
        "fig12_cmod_load.svg",
        "fig13_kic_sqrt_radius.svg",
        "report.md",
        "summary.json",
    ] {
        assert!(base().join("quick_size_dependency").join(f).exists(), "{f}");
    }
    // --reuse-runs: the same study again takes every run from its folder, curves included.
    let again = paper::size_dependency(&StudyOptions {
        out: base().join("quick_size_dependency"),
        reuse_runs: true,
        ..opts("quick_size_dependency_unused")
    })
    .unwrap();
    assert_eq!(again.kic_by_seed_mpa_sqrt_m, sd.kic_by_seed_mpa_sqrt_m);
    for (a, b) in again.runs.iter().zip(&sd.runs) {
        assert_eq!((a.steps, a.rows.len()), (b.steps, b.rows.len()));
        assert!(a.wall_s == b.wall_s, "{} was run again", a.law);
    }
}

/// The size effect's claims, with `--laws` and `--reuse-runs`; returns the average errors.
fn quick_size_effect() -> std::collections::BTreeMap<String, f64> {
    let opts = quick_opts;
    // Sections 4.2-4.4 on three heights, one specimen, R̄ = D/50. First the exponential law
    // alone (`--laws`): no ordering claimed, and its report and CSV have its column only.
    let one = paper::size_effect(&StudyOptions {
        laws: vec![LawKind::ExponentialSoftening],
        ..opts("quick_size_effect")
    })
    .unwrap();
    assert_eq!(one.laws, ["exponential_softening"]);
    assert_eq!((one.ordering_holds, one.experiment_bracketed), (None, None));
    assert_eq!(one.peak_loads_n.len(), 1);
    let report = std::fs::read_to_string(base().join("quick_size_effect/report.md")).unwrap();
    assert!(report.contains("not assessed"), "{report}");
    assert!(!report.contains("| contact bond |"), "{report}");
    // Then all three laws in the same folder, the exponential runs reused: the same peaks.
    let se = paper::size_effect(&StudyOptions {
        out: base().join("quick_size_effect"),
        reuse_runs: true,
        ..opts("quick_size_effect_unused")
    })
    .unwrap();
    assert_eq!(
        se.peak_loads_n["exponential_softening"],
        one.peak_loads_n["exponential_softening"]
    );
    assert!(se.ordering_holds.is_some() && se.experiment_bracketed.is_some());
    let exp = [82.0, 85.0, 78.0, 134.0, 140.0, 140.0, 238.0, 243.0, 243.0];
    for h in 0..3 {
        let experiment = (exp[3 * h] + exp[3 * h + 1] + exp[3 * h + 2]) / 3.0;
        let cb = se.peak_loads_n["contact_bond"][h][0];
        // The contact bond (1.64 N/m of fracture energy) falls below the experiment and below
        // both softening laws at every height.
        assert!(
            cb < experiment,
            "height {h}: contact bond {cb} vs {experiment}"
        );
        for law in ["linear_softening", "exponential_softening"] {
            assert!(cb < se.peak_loads_n[law][h][0], "height {h}: {law}");
        }
    }
    // The softening laws come far closer to the experiment than the contact bond.
    let err = &se.average_error_n;
    assert!(
        err["exponential_softening"] < err["contact_bond"],
        "{err:?}"
    );
    assert!(err["linear_softening"] < err["contact_bond"], "{err:?}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(base().join("quick_size_effect/summary.json")).unwrap(),
    )
    .unwrap();
    for law in ["contact_bond", "linear_softening", "exponential_softening"] {
        assert_eq!(json["peak_loads_n"][law].as_array().unwrap().len(), 3);
        assert!(json["average_error_n"][law].as_f64().is_some());
        assert!(json["kic_mpa_sqrt_m"][law].as_array().is_some());
    }
    err.clone()
}

/// The calibration's claims.
fn quick_calibration() {
    let opts = quick_opts;
    // Section 4.1: the Table 3 parameters give a modulus near the limestone's 15.3 GPa and a
    // tensile strength of the right order on this packing.
    let cal = paper::calibration(&opts("quick_calibration")).unwrap();
    for (law, m) in &cal.dembond {
        let e = m.e_gpa.unwrap();
        assert!((e - 15.3).abs() / 15.3 < 0.25, "{law}: E = {e} GPa");
        assert!(
            m.ft_mpa > 1.5 && m.ft_mpa < 5.0,
            "{law}: f_t = {} MPa",
            m.ft_mpa
        );
        assert!(m.ucs_mpa > m.ft_mpa, "{law}");
    }
}

/// The one report over the studies' folders, with the exponential law's average error `err`.
fn quick_report(err: f64) {
    // The one report over the folder links each case, with its headline figures.
    let report = dembond_cli::report::write(&base(), "").unwrap();
    let report = std::fs::read_to_string(report).unwrap();
    for case in [
        "quick_size_dependency",
        "quick_size_effect",
        "quick_calibration",
    ] {
        assert!(
            report.contains(&format!("[{case}]({case}/report.md)")),
            "{case}"
        );
    }
    let headline = format!("exponential softening {:.1} (paper 7.9)", err);
    assert!(report.contains(&headline), "{headline}");
}
