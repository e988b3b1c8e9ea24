//! Stability where methods fail, at the driver level: a time step above the critical one is
//! refused by the scene check, and when allowed (for studies) the run is stopped by the energy
//! balance before its results are written; too fast a loading is warned from the kinetic/elastic
//! energy ratio. (The laws' own limits, Newton–Raphson near full damage and snap-back, are in
//! tests/laws.rs; cyclic loading in tests/properties.rs.)

mod common;

use std::process::Command;

const SMALL: &str = include_str!("../../../scenes/small_tension.toml");

fn run_scene(name: &str, text: &str) -> (std::process::Output, std::path::PathBuf) {
    let dir = common::target_dir().join("test_out").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, text).unwrap();
    let out_dir = dir.join("out");
    let out = Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(["run", scene.to_str().unwrap(), "--out"])
        .arg(&out_dir)
        .arg("--quiet")
        .output()
        .expect("dembond runs");
    (out, out_dir)
}

fn with_timestep(f: f64, allow: bool) -> String {
    let line = if allow {
        format!("timestep_safety = {f}\nallow_above_critical = true")
    } else {
        format!("timestep_safety = {f}")
    };
    SMALL.replace("timestep_safety = 0.8", &line)
}

#[test]
fn a_time_step_above_critical_is_refused_by_the_scene_check() {
    let (out, dir) = run_scene("dt_refused", &with_timestep(1.5, false));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("integration.timestep_safety") && err.contains("allow_above_critical"),
        "{err}"
    );
    assert!(!dir.join("summary.json").exists(), "nothing is written");
}

#[test]
fn an_unstable_time_step_stops_the_run_before_results_are_written() {
    // Twice the estimated critical step: the integrator creates energy at once (measured: 16 J
    // created against 8 mJ put in by step 100); local damping bounds the amplitude, so only the
    // energy balance shows it.
    let (out, dir) = run_scene("dt_unstable", &with_timestep(2.0, true));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "the run must fail");
    assert!(
        err.contains("unstable integration") && err.contains("2.00 x the estimated critical"),
        "{err}"
    );
    assert!(
        !dir.join("summary.json").exists(),
        "no results from an unstable run"
    );
}

#[test]
fn too_fast_a_loading_is_warned_in_the_summary() {
    // 100 times the scene's 0.02 m/s: the kinetic energy dominates before the peak.
    let text = SMALL.replace("velocity_m_per_s = 0.02", "velocity_m_per_s = 2.0");
    let (out, dir) = run_scene("too_fast", &text);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let ratio = s["kinetic_over_elastic_max_prepeak"].as_f64().unwrap();
    assert!(ratio > 0.05, "K/U before the peak {ratio}");
    let warnings = s["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("loading too fast")),
        "{warnings:?}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning: loading too fast"));
}
