//! The `dembond contact` explorer as a user runs it.

mod common;

use std::process::Command;

fn dembond(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(args)
        .output()
        .expect("dembond runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = dembond(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON summary")
}

#[test]
fn contact_bond_broken_bond_energy_is_the_papers_1_64_n_per_m() {
    // Limestone contact bond (Table 3): R = 0.5 mm, t = 1 m, S_n = 2 R t σ_t = 7.9 kN.
    let paper = common::paper();
    let expected = paper["size_effect"]["contact_bond_fracture_energy_n_per_m"]
        .as_float()
        .unwrap();
    let s = json(&[
        "contact",
        "--law",
        "contact-bond",
        "--angle",
        "0",
        "--json",
        "--kn",
        "19e9",
        "--ks",
        "13.57e9",
        "--tensile-strength",
        "7900",
        "--shear-strength",
        "15800",
        "--radius",
        "0.5e-3",
    ]);
    let g = s["g_alpha"].as_f64().unwrap();
    println!("contact bond g_alpha = {g} N/m (paper {expected})");
    assert!((g - expected).abs() <= 0.01, "g_alpha {g}");
    assert_eq!(s["broken"], true);
    // The law releases the elastic energy at the strength itself: S_n²/(2K_n) per area 2R̄t,
    // exact to round-off whatever the step.
    let exact = 7900.0f64 * 7900.0 / (2.0 * 19e9) / (2.0 * 0.5e-3);
    let law = s["g_n_law"].as_f64().unwrap();
    assert!(
        (law - exact).abs() <= 1e-12 * exact,
        "bookkeeping {law} vs {exact}"
    );
}

#[test]
fn exponential_summary_has_the_documented_keys_and_values() {
    let s = json(&["contact", "--angle", "30", "--json"]);
    for key in [
        "g_n",
        "g_s",
        "g_alpha",
        "g_prescribed",
        "peak_force_n",
        "newton_iterations_max",
    ] {
        assert!(s[key].is_number(), "{key} in {s}");
    }
    assert!((s["g_alpha"].as_f64().unwrap() - 25.0).abs() < 0.025);
    // S_n = S_s = 35 kN: the elliptic strength is 35 kN in every direction (Eq. (8)).
    // (the first softening step lands on the curve just past the elastic limit)
    let peak = s["peak_force_n"].as_f64().unwrap();
    assert!(peak <= 35e3 && peak > 0.995 * 35e3, "peak {peak}");
    assert_eq!(s["g_prescribed"].as_f64().unwrap(), 25.0);
}

#[test]
fn csv_and_plot_outputs() {
    let out = dembond(&[
        "contact",
        "--law",
        "linear-softening",
        "--angle",
        "45",
        "--steps",
        "100",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("step,u_n_m,u_s_m,u_alpha_m,f_n_n,f_s_n"));
    assert!(lines.count() >= 100);
    let svg = common::target_dir().join("fig7_test.svg");
    let out = dembond(&[
        "contact",
        "--angle",
        "0,30,60",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let body = std::fs::read_to_string(&svg).unwrap();
    assert!(body.starts_with("<svg") && body.contains("F_α"));
}

#[test]
fn bad_input_names_the_key() {
    let out = dembond(&["contact", "--radius=-1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("radius_1"));
    let out = dembond(&["contact", "--fracture-energy", "0.001"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("snap-back") && err.contains("smallest admissible bond radius"),
        "{err}"
    );
    let out = dembond(&["contact", "--angle", "120"]);
    assert!(!out.status.success());
    // A study option out of range is refused before anything runs, naming the option.
    for (args, flag) in [
        (
            &["--graded", "0.5", "--seam-bond-gap", "3"][..],
            "--seam-bond-gap must be",
        ),
        (&["--seam-bond-gap", "1"][..], "needs --graded"),
    ] {
        let out_dir = std::env::temp_dir().join("dembond_cli_refused");
        let mut all = vec!["paper", "size-effect", "--out", out_dir.to_str().unwrap()];
        all.extend_from_slice(args);
        let out = dembond(&all);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{err}");
    }
}

#[test]
fn report_gathers_a_folder_and_names_a_missing_preamble() {
    let dir = common::target_dir().join("test_out").join("report_cli");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("studies/newton")).unwrap();
    std::fs::write(
        dir.join("studies/report.md"),
        "# Accuracy against cost\n\n![chart](newton/pareto.svg)\n",
    )
    .unwrap();
    std::fs::write(dir.join("note.md"), "Which runs are current.\n").unwrap();
    let dir_s = dir.to_str().unwrap();
    let note = dir.join("note.md");
    let out = dembond(&[
        "report",
        "--out",
        dir_s,
        "--preamble",
        note.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.starts_with("# dembond: results\n\nWhich runs are current.\n"));
    assert!(report.contains("None found (no sub-folder with a `summary.json`)"));
    assert!(report.contains("## Accuracy against cost"));
    assert!(report.contains("](studies/newton/pareto.svg)"));

    let out = dembond(&[
        "report",
        "--out",
        dir_s,
        "--preamble",
        "/nonexistent/note.md",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--preamble /nonexistent/note.md"));
}
