//! The files of `examples/` as a user runs them: the custom scene through `dembond run`, and the
//! index that names every example. (`examples/dem_loop.rs` checks itself: the root crate's
//! `cargo test` runs its test.)

mod common;

use std::process::Command;

#[test]
fn the_custom_scene_runs_to_the_end_and_balances_its_energy() {
    let out_dir = common::target_dir().join("test_out").join("custom_scene");
    let _ = std::fs::remove_dir_all(&out_dir);
    let out = Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(["run", "examples/custom_scene.toml", "--out"])
        .arg(&out_dir)
        .arg("--quiet")
        .output()
        .expect("dembond runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("summary.json")).expect("summary.json");
    let s: serde_json::Value = serde_json::from_str(&text).expect("JSON summary");
    assert_eq!(s["law"], "linear_softening");
    assert_eq!(s["completed"], true, "the force fell below 1 % of its peak");
    assert_eq!(
        s["warnings"],
        serde_json::json!([]),
        "no warning on its own settings"
    );
    // Every joule accounted for: W + U0 + K0 = U + G + friction + damping + K (measured 2.1e-6).
    let residual = common::num(&s, "full_balance_residual_rel");
    assert!(residual.abs() < 1e-4, "full balance residual {residual:e}");
    // The paper's gap (G_macro − G_micro)/G_macro: what damping and kinetic energy took
    // (measured 0.73 %, nearly all damping).
    let gap = common::num(&s, "energy_balance_gap_rel");
    assert!(gap.abs() < 0.02, "energy balance gap {gap}");
    // Quasi-static before the peak: the kinetic energy a small fraction of the elastic.
    assert!(common::num(&s, "kinetic_over_elastic_max_prepeak") < 0.05);
}

#[test]
fn the_examples_index_names_every_example() {
    let dir = common::workspace_root().join("examples");
    let index = std::fs::read_to_string(dir.join("README.md")).expect("examples/README.md");
    for entry in std::fs::read_dir(&dir).expect("examples/") {
        let name = entry
            .expect("entry")
            .file_name()
            .into_string()
            .expect("UTF-8");
        if name != "README.md" {
            assert!(
                index.contains(&name),
                "examples/README.md does not name {name}"
            );
        }
    }
    for consumer in [
        "c_examples/minimal.c",
        "c_examples/cmake_consumer",
        "c_examples/pkgconfig_consumer",
    ] {
        assert!(
            index.contains(consumer),
            "examples/README.md does not name {consumer}"
        );
    }
}
