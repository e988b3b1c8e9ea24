//! Table 1 of the paper (section 3.1): the fracture energy balance of a single contact.

mod common;

use dembond::laws::LawKind;
use dembond_cli::contact::{paper_case, run};

fn number(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

#[test]
fn exponential_bond_reproduces_table1_at_all_five_angles() {
    let paper = common::paper();
    let rows = paper["single_contact"]["table1"]
        .as_array()
        .expect("table1 rows");
    assert_eq!(rows.len(), 5);
    for row in rows {
        let alpha = number(&row["alpha_deg"]);
        let result = run(&paper_case(LawKind::ExponentialSoftening, alpha, 2000)).expect("runs");
        let s = &result.summary;
        let (g_n, g_s, g_alpha) = (
            number(&row["g_n"]),
            number(&row["g_s"]),
            number(&row["g_alpha"]),
        );
        println!(
            "alpha {alpha:>4}: g_n {:.4} (paper {g_n}), g_s {:.4} (paper {g_s}), g_alpha {:.4} \
             (paper {g_alpha}); law bookkeeping g_n {:.4} g_s {:.4}; Newton max {}",
            s.g_n, s.g_s, s.g_alpha, s.g_n_law, s.g_s_law, s.newton_iterations_max
        );
        // From the enclosed areas of the curves, as the paper measures them.
        assert!(
            (s.g_n - g_n).abs() <= 0.02,
            "alpha {alpha}: g_n {} vs {g_n}",
            s.g_n
        );
        assert!(
            (s.g_s - g_s).abs() <= 0.02,
            "alpha {alpha}: g_s {} vs {g_s}",
            s.g_s
        );
        assert!(
            (s.g_alpha - g_alpha).abs() <= 0.02,
            "alpha {alpha}: g_alpha {}",
            s.g_alpha
        );
        // From the law's own closed-form bookkeeping.
        assert!(
            (s.g_n_law - g_n).abs() <= 0.02,
            "alpha {alpha}: law g_n {}",
            s.g_n_law
        );
        assert!(
            (s.g_s_law - g_s).abs() <= 0.02,
            "alpha {alpha}: law g_s {}",
            s.g_s_law
        );
        // Energy balance: g_n + g_s = g_alpha = g_f within 0.1 %.
        let g_f = 25.0;
        assert!(
            (s.g_sum - g_f).abs() <= 1e-3 * g_f,
            "g_n + g_s = {}",
            s.g_sum
        );
        assert!(
            (s.g_alpha - g_f).abs() <= 1e-3 * g_f,
            "g_alpha = {}",
            s.g_alpha
        );
        assert!((s.g_n_law + s.g_s_law - g_f).abs() <= 1e-3 * g_f);
        assert!(
            (s.g_sum - s.g_alpha).abs() <= 1e-9 * g_f,
            "the split adds up to the resultant"
        );
        assert!(s.final_force_fraction < 1e-4);
    }
}

#[test]
fn split_follows_the_spring_compliances() {
    // g_n/g_alpha = K_alpha cos^2(alpha)/K_n on the paper's path (the 14.99/10.00 of Table 1 at 30 deg).
    for alpha in [15.0f64, 30.0, 45.0, 60.0, 75.0] {
        let s = run(&paper_case(LawKind::ExponentialSoftening, alpha, 2000))
            .expect("runs")
            .summary;
        let (c, sn) = (alpha.to_radians().cos(), alpha.to_radians().sin());
        let k_alpha = 1.0 / (c * c / 33e9 + sn * sn / 16.5e9);
        let share = k_alpha * c * c / 33e9;
        let total = s.g_n_law + s.g_s_law;
        assert!((s.g_n_law / total - share).abs() < 1e-12, "alpha {alpha}");
        assert!(
            (s.g_n / s.g_alpha - share).abs() < 1e-6,
            "alpha {alpha}: curve areas"
        );
    }
}

#[test]
fn linear_softening_dissipates_exactly_the_fracture_energy() {
    for alpha in [0.0, 30.0, 45.0, 60.0, 90.0] {
        let s = run(&paper_case(LawKind::LinearSoftening, alpha, 2000))
            .expect("runs")
            .summary;
        assert!(s.broken, "the linear bond reaches zero force and breaks");
        let law_total = s.g_n_law + s.g_s_law;
        assert!(
            (law_total - 25.0).abs() < 1e-9,
            "alpha {alpha}: bookkeeping {law_total}"
        );
        assert!(
            (s.g_alpha - 25.0).abs() < 2e-3,
            "alpha {alpha}: curve area {}",
            s.g_alpha
        );
    }
}

#[test]
fn energies_are_exact_to_round_off_on_a_monotonic_path() {
    // Coarse or fine increments, the closed-form dissipation at the end of the path plus what is
    // still stored or unworked is A g_f: the bookkeeping has no discretization error.
    let coarse = run(&paper_case(LawKind::ExponentialSoftening, 30.0, 200)).expect("runs");
    let fine = run(&paper_case(LawKind::ExponentialSoftening, 30.0, 20000)).expect("runs");
    for r in [&coarse, &fine] {
        let s = &r.summary;
        // Closed form from the final damage: G = A g_f - (remaining tail) by Eq. (12),
        // i.e. dissipated + stored + S_sof*delta = A g_f exactly.
        let last = r.path.last().unwrap();
        let k_alpha = 1.0 / (0.75 / 33e9 + 0.25 / 16.5e9);
        let s_alpha = 35e3; // S_n = S_s: Eq. (8) gives S_alpha = S for every alpha
        let u_e = s_alpha / k_alpha;
        let delta = s_alpha / (2.0 * k_alpha) + 0.25 / s_alpha - u_e;
        let stored = 0.5 * last.f_alpha * last.f_alpha / k_alpha;
        let tail = last.f_alpha * delta;
        let total = (s.g_n_law + s.g_s_law) * s.area_m2 + stored + tail;
        // Round-off only: a few ulps of A g_f per step, far below any discretization error.
        let bound = 8.0 * s.steps as f64 * f64::EPSILON * 0.25;
        assert!(
            (total - 0.25).abs() <= bound,
            "steps {}: {total} (bound {bound:e})",
            s.steps
        );
    }
}
