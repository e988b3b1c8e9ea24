//! The command line's edges as a user meets them: bounded counts, negative values, errors that
//! name their paths, a quiet broken pipe, per-case help, and the plan, progress and report path
//! of a `paper` case.

mod common;

use dembond::laws::LawKind;
use dembond_cli::paper;
use std::io::Read;
use std::process::{Command, Output, Stdio};

fn dembond(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(args)
        .output()
        .expect("dembond runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let d = common::target_dir().join("test_out").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `args` fails, and its error contains each of `want`.
fn refused(args: &[&str], want: &[&str]) {
    let out = dembond(args);
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = stderr(&out);
    for w in want {
        assert!(err.contains(w), "{args:?}: {w:?} not in {err}");
    }
}

#[test]
fn contact_steps_are_bounded_and_a_coarse_resolution_is_warned() {
    for n in ["0", "1", "9"] {
        refused(
            &["contact", "--steps", n],
            &["--steps must be at least 10", &format!("got {n}")],
        );
    }
    let out = dembond(&["contact", "--steps", "50", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("warning: --steps 50 is a coarse resolution"),
        "{}",
        stderr(&out)
    );
    let out = dembond(&["contact", "--json"]);
    assert!(
        out.status.success() && out.stderr.is_empty(),
        "{}",
        stderr(&out)
    );
    // The counts of the other commands refuse 0 as well.
    refused(
        &[
            "run",
            "scenes/small_tension.toml",
            "--out",
            "/tmp/x",
            "--max-steps",
            "0",
        ],
        &["--max-steps", "must be at least 1"],
    );
    refused(
        &[
            "run",
            "scenes/small_tension.toml",
            "--out",
            "/tmp/x",
            "--checkpoint-every",
            "0",
        ],
        &["--checkpoint-every", "must be at least 1"],
    );
}

#[test]
fn seeds_zero_is_refused() {
    for case in ["size-effect", "size-dependency", "all"] {
        refused(
            &["paper", case, "--out", "/tmp/x", "--seeds", "0"],
            &["--seeds", "must be at least 1"],
        );
    }
    refused(
        &[
            "paper",
            "size-effect",
            "--out",
            "/tmp/x",
            "--calibration-rounds",
            "0",
        ],
        &["--calibration-rounds", "must be at least 1"],
    );
}

#[test]
fn negative_numbers_are_values() {
    // Each reaches the option's own check instead of clap's "unexpected argument" tip.
    refused(&["contact", "--radius", "-1"], &["radius_1"]);
    refused(
        &["contact", "--angle", "-30"],
        &["angle must be within 0 and 90"],
    );
    refused(
        &["paper", "size-effect", "--out", "/tmp/x", "--coarsen", "-1"],
        &["--coarsen must be positive, got -1"],
    );
    refused(
        &[
            "paper",
            "size-dependency",
            "--out",
            "/tmp/x",
            "--stop-fraction",
            "-0.5",
        ],
        &["--stop-fraction must be within 0 and 1, got -0.5"],
    );
    refused(
        &["paper", "all", "--out", "/tmp/x", "--graded", "-1"],
        &["--graded must be within 0 and 4"],
    );
}

#[test]
fn file_errors_name_their_paths() {
    let missing = "/nonexistent_dembond_dir/fig7.svg";
    refused(&["contact", "--plot", missing], &[missing]);
    refused(
        &["run", "/nonexistent_dembond.toml", "--out", "/tmp/x"],
        &["/nonexistent_dembond.toml"],
    );
    let dir = out_dir("cli_resume");
    refused(
        &[
            "paper",
            "tension",
            "--quick",
            "--out",
            dir.to_str().unwrap(),
            "--resume",
            "/nonexistent_dembond/checkpoint.bin",
        ],
        &["/nonexistent_dembond/checkpoint.bin"],
    );
    // An output folder under a file.
    let file = common::target_dir().join("test_out").join("cli_a_file");
    std::fs::create_dir_all(file.parent().unwrap()).unwrap();
    std::fs::write(&file, "").unwrap();
    let under = file.join("out");
    refused(
        &[
            "paper",
            "calibration",
            "--quick",
            "--out",
            under.to_str().unwrap(),
        ],
        &[under.to_str().unwrap()],
    );
    refused(
        &["report", "--out", "/nonexistent_dembond_dir"],
        &["/nonexistent_dembond_dir"],
    );
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // The path of 2,000 increments is far more than a pipe holds: the reader goes after a line.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dembond"))
        .args(["contact"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("dembond runs");
    let mut first = [0u8; 64];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&first).starts_with("step,u_n_m"));
}

/// The help of `args`.
fn help(args: &[&str]) -> String {
    let mut all = args.to_vec();
    all.push("--help");
    let out = dembond(&all);
    assert!(out.status.success(), "{all:?}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn each_paper_case_lists_only_its_own_options() {
    let tension = help(&["paper", "tension"]);
    for flag in [
        "--out",
        "--quick",
        "--checkpoint-every",
        "--resume",
        "--export-packing",
    ] {
        assert!(tension.contains(flag), "{flag} in {tension}");
    }
    for flag in [
        "--seeds",
        "--laws",
        "--graded",
        "--calibrate-strengths",
        "--coarsen",
    ] {
        assert!(!tension.contains(flag), "{flag} in {tension}");
    }
    let calibration = help(&["paper", "calibration"]);
    for flag in ["--seeds", "--laws", "--checkpoint-every", "--coarsen"] {
        assert!(!calibration.contains(flag), "{flag} in {calibration}");
    }
    let sd = help(&["paper", "size-dependency"]);
    assert!(sd.contains("--seeds") && sd.contains("--graded"), "{sd}");
    for flag in ["--laws", "--calibrate-strengths", "--checkpoint-every"] {
        assert!(!sd.contains(flag), "{flag} in {sd}");
    }
    let se = help(&["paper", "size-effect"]);
    for flag in [
        "--laws",
        "--calibrate-strengths",
        "--graded-coarsening",
        "--seeds",
    ] {
        assert!(se.contains(flag), "{flag} in {se}");
    }
    assert!(!help(&["paper", "all"]).contains("--checkpoint-every"));
    // --quick says what it changes, case by case.
    for (case, what) in [
        ("tension", "116 × 40 mm"),
        ("size-dependency", "D = 50 mm instead of 100 mm"),
        ("size-effect", "one specimen per height instead of three"),
        ("calibration", "25 mm wide instead of 50 mm"),
        ("all", "each case's --help"),
    ] {
        let h = help(&["paper", case]);
        assert!(h.contains(what), "{case}: {h}");
        assert!(!h.contains("see README"), "{case}: {h}");
    }
}

#[test]
fn help_texts_cite_no_issues() {
    let mut commands: Vec<Vec<&str>> = vec![vec![], vec!["run"], vec!["paper"], vec!["study"]];
    commands.extend([vec!["report"], vec!["contact"]]);
    for case in [
        "tension",
        "size-dependency",
        "size-effect",
        "calibration",
        "all",
    ] {
        commands.push(vec!["paper", case]);
    }
    for c in commands {
        let h = help(&c);
        assert!(!h.to_lowercase().contains("issue"), "{c:?}: {h}");
    }
}

#[test]
fn a_paper_case_says_its_plan_its_progress_and_its_report() {
    let dir = out_dir("cli_progress");
    let d = dir.to_str().unwrap();
    let out = dembond(&["paper", "calibration", "--quick", "--out", d]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    // Not a terminal here: plain lines, k/N with an ETA.
    assert!(err.contains("dembond: plan (quick variant)"), "{err}");
    assert!(
        err.contains("calibration (section 4.1): 6 tests, about"),
        "{err}"
    );
    assert!(err.contains("are estimates"), "{err}");
    assert!(err.contains("[calibration] 1/6 tests, elapsed "), "{err}");
    assert!(err.contains(", ETA "), "{err}");
    assert!(err.contains("[calibration] 6/6 tests, done in "), "{err}");
    let last = err.lines().last().unwrap();
    assert_eq!(last, format!("dembond: report: {d}/report.md"));
    // The quick report says what differs from the paper's setting.
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("Quick variant (`--quick`), not the paper's setting"));
    assert!(
        report.contains("specimens 25 mm wide (paper: 50 mm)"),
        "{report}"
    );
    let quiet = dembond(&["paper", "calibration", "--quick", "--quiet", "--out", d]);
    assert!(quiet.status.success());
    let err = stderr(&quiet);
    assert!(
        !err.contains("plan") && !err.contains("[calibration]"),
        "{err}"
    );
    assert!(
        err.ends_with(&format!("dembond: report: {d}/report.md\n")),
        "{err}"
    );
}

#[test]
fn the_index_report_gathers_each_cases_warnings_and_caveats() {
    let dir = out_dir("cli_index_warnings");
    std::fs::create_dir_all(dir.join("size_effect")).unwrap();
    std::fs::create_dir_all(dir.join("tension")).unwrap();
    let se = serde_json::json!({
        "average_error_n": {"contact_bond": 1.0},
        "differs_from_paper": ["one specimen per height (paper: three)"],
        "warnings": ["contact_bond_D101.6mm_s1: loading too fast"],
    });
    std::fs::write(dir.join("size_effect/summary.json"), se.to_string()).unwrap();
    let t = serde_json::json!({"energy_balance_gap_rel": 0.001, "warnings": []});
    std::fs::write(dir.join("tension/summary.json"), t.to_string()).unwrap();
    let out = dembond(&["report", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        md.contains(
            "## Warnings\n\n- `size_effect/` (1):\n  - contact_bond_D101.6mm_s1: loading too fast"
        ),
        "{md}"
    );
    assert!(
        md.contains(
            "**Not the paper's setting** (quick variant: one specimen per height (paper: three))"
        ),
        "{md}"
    );
}

#[test]
fn the_studies_contact_bond_beams_load_slowly_enough_to_be_quasi_static() {
    let opts = paper::StudyOptions::default();
    let contact = paper::size_dependency_beam(&opts, LawKind::ContactBond, 0.1, 1e-3, 1);
    assert_eq!(
        contact.loading.velocity_m_per_s,
        paper::STUDY_CONTACT_BOND_VELOCITY_M_PER_S
    );
    let soft = paper::size_dependency_beam(&opts, LawKind::ExponentialSoftening, 0.1, 1e-3, 1);
    assert_eq!(soft.loading.velocity_m_per_s, paper::STUDY_VELOCITY_M_PER_S);
}
