//! The fracture formulas of sections 3.3–4 against the paper's own numbers.

use dembond_engine::fracture::*;

/// The paper's tables (reference/paper_data.toml).
fn paper() -> toml::Table {
    include_str!("../../../reference/paper_data.toml")
        .parse()
        .expect("paper_data.toml parses")
}

fn table(paper: &toml::Table, key: &str) -> Vec<Vec<f64>> {
    paper["size_effect"][key]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_float().or(v.as_integer().map(|i| i as f64)).unwrap())
                .collect()
        })
        .collect()
}

#[test]
fn table4_average_errors_follow_from_the_tables_own_numbers() {
    let paper = paper();
    let experiment = table(&paper, "experiment");
    let published = paper["size_effect"]["average_error_n"].as_table().unwrap();
    for law in ["contact_bond", "linear_softening", "exponential_softening"] {
        let e = average_peak_error(&table(&paper, law), &experiment);
        let p = published[law].as_float().unwrap();
        println!("{law}: average error {e:.2} N (paper {p})");
        assert!((e - p).abs() < 0.06, "{law}: {e} vs {p}");
    }
}

#[test]
fn eq19_gives_the_papers_toughness_for_its_beam() {
    // D = 100 mm, a = 40 mm, t = 13 mm: 0.777 MPa√m near a 405 N peak (paper_data notes).
    let k = kic_three_point_bending(403.0, 0.013, 0.100, 0.040);
    assert!((k - 0.777e6).abs() < 0.005e6, "K_IC {k}");
    // Linear in the load.
    let k2 = kic_three_point_bending(806.0, 0.013, 0.100, 0.040);
    assert!((k2 / k - 2.0).abs() < 1e-12);
}

#[test]
fn eq18_alpha_fit_recovers_its_factor() {
    let sigma = 6e6;
    let alpha = 2.12;
    let points: Vec<(f64, f64)> = [1.0e-3, 0.75e-3, 0.5e-3]
        .iter()
        .map(|&r| (r, sigma * (std::f64::consts::PI * alpha * r).sqrt()))
        .collect();
    assert!((potyondy_cundall_alpha(&points, sigma) - alpha).abs() < 1e-12);
}

#[test]
fn bazant_law_with_the_papers_fit() {
    // B = 0.156, D0 = 51.6 mm, f_t = 3.45 MPa: σ_N at D = D0 is B f_t / √2.
    let s = bazant_nominal_strength(0.156, 3.45e6, 0.0516, 0.0516);
    assert!((s - 0.156 * 3.45e6 / 2f64.sqrt()).abs() < 1e-6);
    // The experiment's mean at D = 50.8 mm (241.3 N, t = 13 mm) lies within 5 % of the law.
    let measured = nominal_strength((238.0 + 243.0 + 243.0) / 3.0, 0.0508, 0.013);
    let law = bazant_nominal_strength(0.156, 3.45e6, 0.0508, 0.0516);
    assert!((measured - law).abs() < 0.05 * law, "{measured} vs {law}");
}

#[test]
fn bazant_fit_of_the_experiment_recovers_the_papers_law() {
    // Table 4's twelve tests (t = 13 mm): the paper gives B = 0.156 (f_t = 3.45 MPa) and
    // D0 = 51.6 mm for them.
    let paper = paper();
    let experiment = table(&paper, "experiment");
    let heights = [0.0127, 0.0254, 0.0508, 0.1016];
    let points: Vec<(f64, f64)> = heights
        .iter()
        .zip(&experiment)
        .flat_map(|(&d, loads)| {
            loads
                .iter()
                .map(move |&f| (d, nominal_strength(f, d, 0.013)))
        })
        .collect();
    let (b_ft, d0) = fit_bazant(&points).expect("a size effect");
    println!(
        "experiment: B f_t = {:.3} MPa, D0 = {:.1} mm",
        b_ft * 1e-6,
        d0 * 1e3
    );
    assert!((d0 - 0.0516).abs() < 0.01 * 0.0516, "D0 {d0}");
    assert!(
        (b_ft / 3.45e6 - 0.156).abs() < 0.05 * 0.156,
        "B {}",
        b_ft / 3.45e6
    );
    // Exact on points of the law itself; None without a size effect.
    let law: Vec<(f64, f64)> = heights
        .iter()
        .map(|&d| (d, bazant_nominal_strength(0.156, 3.45e6, d, 0.0516)))
        .collect();
    let (b_ft, d0) = fit_bazant(&law).unwrap();
    assert!((b_ft - 0.156 * 3.45e6).abs() < 1e-6 * b_ft && (d0 - 0.0516).abs() < 1e-9);
    let flat: Vec<(f64, f64)> = heights.iter().map(|&d| (d, 1e6)).collect();
    assert_eq!(fit_bazant(&flat), None);
}
