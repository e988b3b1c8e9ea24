//! The accuracy-against-cost studies (`dembond study all --quick`, about half a minute): every
//! study writes its CSV, chart and report, and the figures say what the studies are for. No
//! assertion here is about time: the costs are only written down.

mod common;

use std::path::Path;
use std::process::Command;

/// A row of a study's points.csv: the setting's label, its error, why it failed (empty when it
/// ran) and the value of one extra column.
struct Row {
    label: String,
    error: f64,
    failed: String,
    extra: Option<f64>,
}

/// The rows of DIR/KEY/points.csv with the named extra column.
fn rows(dir: &Path, key: &str, extra: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(dir.join(key).join("points.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == extra);
    lines
        .map(|l| {
            // Labels are quoted and may hold commas; the rest are plain numbers.
            let (label, rest) = l[1..].split_once("\",").unwrap();
            let f: Vec<&str> = rest.split(',').collect();
            let failed = f[4].trim_matches('"').to_string();
            let extra = col.and_then(|c| f.get(c - 1)).and_then(|v| v.parse().ok());
            Row {
                label: label.to_string(),
                error: f[1].parse().unwrap(),
                failed,
                extra,
            }
        })
        .collect()
}

#[test]
fn quick_studies_chart_error_against_cost_and_show_where_methods_fail() {
    let dir = common::target_dir().join("test_out").join("study_quick");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(["study", "all", "--quick", "--out"])
        .arg(&dir)
        .output()
        .expect("dembond runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for key in [
        "newton",
        "timestep",
        "rate_tension",
        "rate_bending",
        "radius",
        "graded",
    ] {
        for file in ["points.csv", "pareto.svg", "report.md"] {
            assert!(dir.join(key).join(file).exists(), "{key}/{file}");
        }
    }
    assert!(dir.join("report.md").exists());
    newton(&dir);
    timestep(&dir);
    rate(&dir);
    radius(&dir);
    graded(&dir);
}

/// Newton: the closed form and the log form are exact to round-off; the paper's iteration at
/// its own tolerance (1e-12 m) is good to the digits its form keeps; a loose tolerance is not.
fn newton(dir: &Path) {
    let newton = rows(dir, "newton", "mean iterations");
    let err = |label: &str| {
        newton
            .iter()
            .find(|r| r.label == label)
            .unwrap_or_else(|| panic!("{label}"))
            .error
    };
    assert!(err("Lambert W (closed form)") < 1e-14);
    assert!(err("log-form Newton") < 1e-14);
    assert!(err("paper NR, tol 1e-12 m, cap 50") < 1e-8);
    assert!(
        err("paper NR, tol 1e-6 m, cap 50") > 1e-2,
        "1e-6 m is far too loose for kappa ~ 1e-5 m"
    );
    let warm = newton
        .iter()
        .find(|r| r.label == "paper NR from the force, bond on its surface")
        .unwrap();
    assert_eq!(
        warm.extra,
        Some(1.0),
        "one iteration from the force on the surface"
    );
}

/// Time step: stable runs close the energy balance; twice the critical step is stopped.
fn timestep(dir: &Path) {
    for Row {
        label,
        error,
        failed,
        ..
    } in rows(dir, "timestep", "K/U before the peak")
    {
        if label == "f = 2" {
            assert!(failed.contains("unstable"), "{label}: {failed}");
        } else {
            assert!(failed.is_empty(), "{label}: {failed}");
            assert!(error < 1e-5, "{label}: residual {error}");
        }
    }
}

/// Rate: the peak error grows with the velocity, and the fastest tension run is warned.
fn rate(dir: &Path) {
    for key in ["rate_tension", "rate_bending"] {
        let r = rows(dir, key, "K/U before the peak");
        for w in r.windows(2) {
            assert!(
                w[1].error > w[0].error,
                "{key}: {} then {}",
                w[0].label,
                w[1].label
            );
        }
        let ku: Vec<f64> = r.iter().map(|x| x.extra.unwrap()).collect();
        assert!(
            ku.last().unwrap() > ku.first().unwrap(),
            "{key}: K/U grows with the rate"
        );
    }
    let tension = rows(dir, "rate_tension", "warned");
    assert_eq!(
        tension.last().unwrap().extra,
        Some(1.0),
        "the fastest run is warned"
    );
    assert_eq!(
        tension.first().unwrap().extra,
        Some(0.0),
        "the slowest is not"
    );
}

/// Radius: every beam ran; the finest is the reference.
fn radius(dir: &Path) {
    let radius = rows(dir, "radius", "K/U before the peak");
    assert!(radius
        .iter()
        .all(|r| r.failed.is_empty() && r.error.is_finite()));
    assert_eq!(radius.last().unwrap().error, 0.0);
}

/// Graded: the beams that share the uniform fine beam's fine band agree with each other
/// whatever the band's width (the process zone lies inside the narrowest), have far fewer
/// particles, and stay near the uniform fine peak (measured: 1.7 % at w = 0.4, 0.5 % at 3.9).
fn graded(dir: &Path) {
    let graded = rows(dir, "graded", "particles");
    let find = |label: &str| {
        graded
            .iter()
            .find(|r| r.label == label)
            .unwrap_or_else(|| panic!("{label}"))
    };
    let peaks = rows(dir, "graded", "peak load (N)");
    let peak = |label: &str| {
        peaks
            .iter()
            .find(|r| r.label == label)
            .unwrap()
            .extra
            .unwrap()
    };
    let (narrow, wide) = (peak("graded_w0.4"), peak("graded_w3.9"));
    assert!(
        (narrow - wide).abs() < 0.05 * wide,
        "band width: {narrow} N against {wide} N"
    );
    // The same narrow band with its seams bonded across gaps (graded.seam_bond_gap).
    let bonded = peak("graded_w0.4_gap1.2");
    assert!(
        (bonded - wide).abs() < 0.05 * wide,
        "seams bonded: {bonded} N against {wide} N"
    );
    assert!(find("graded_w0.4").error < 0.15, "graded vs uniform fine");
    assert!(find("graded_w0.4").extra.unwrap() < 0.4 * find("uniform_fine").extra.unwrap());
}
