//! `dembond contact --dim 3`: the 3D pull against the 2D pull of a bond of the same area, and
//! the turning-shear path against what the laws must give (F = K·u while elastic, |F_s| constant
//! on the circle, the force along its trial (Eq. (17)), the onset on the surface of Eq. (7),
//! work = stored + dissipated).

mod common;

use dembond::laws::LawKind;
use dembond_cli::contact::{self, turning};
use std::process::{Command, Output};

fn dembond(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(args)
        .output()
        .expect("dembond runs")
}

fn stdout(args: &[&str]) -> String {
    let out = dembond(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The CSV's header and its rows as numbers.
fn csv(text: &str) -> (String, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

const LAWS: [&str; 3] = ["contact_bond", "linear_softening", "exponential_softening"];

/// The worst relative difference between two tables of the same shape (each value against the
/// largest magnitude of its column, so that a value crossing zero is not divided by zero).
fn worst_difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len(), "row counts");
    let columns = a[0].len();
    let mut worst = 0.0f64;
    for c in 0..columns {
        let scale = a
            .iter()
            .map(|r| r[c].abs())
            .fold(f64::MIN_POSITIVE, f64::max);
        for (x, y) in a.iter().zip(b) {
            worst = worst.max((x[c] - y[c]).abs() / scale);
        }
    }
    worst
}

#[test]
fn the_3d_pull_is_the_2d_pull_of_a_bond_of_the_same_area() {
    // R̄ = 30 mm: πR̄² = 2.83e-3 m² keeps the paper's forces clear of snap-back
    // (A·g_f = 0.071 J > S_s²/(2K_s) = 0.037 J); t = πR̄/2 gives the 2D bond that area.
    let r = 0.03f64;
    let t = (std::f64::consts::PI * r / 2.0).to_string();
    let r = r.to_string();
    for law in LAWS {
        for angle in ["0", "30", "60", "90"] {
            let base = ["contact", "--law", law, "--angle", angle, "--radius", &r];
            let planar = stdout(&[&base[..], &["--thickness", &t]].concat());
            let (header_2d, rows_2d) = csv(&planar);
            for azimuth in ["0", "37"] {
                let text = stdout(&[&base[..], &["--dim", "3", "--azimuth", azimuth]].concat());
                let (header_3d, rows_3d) = csv(&text);
                assert_eq!(header_3d, header_2d);
                let d = worst_difference(&rows_2d, &rows_3d);
                println!(
                    "{law} alpha {angle} azimuth {azimuth}: {} rows, worst difference {d:.1e}",
                    rows_3d.len()
                );
                assert!(d <= 1e-9, "{law} {angle} {azimuth}: {d:e}");
            }
        }
    }
}

#[test]
fn the_default_3d_pull_is_the_papers_section_3_1_curve() {
    let summary = |args: &[&str]| -> serde_json::Value {
        serde_json::from_str(&stdout(args)).expect("JSON summary")
    };
    let planar = summary(&["contact", "--angle", "30", "--json"]);
    let spatial = summary(&["contact", "--dim", "3", "--angle", "30", "--json"]);
    let keys = |v: &serde_json::Value| -> Vec<String> {
        v.as_object().expect("an object").keys().cloned().collect()
    };
    assert_eq!(keys(&planar), keys(&spatial), "the same summary fields");
    for key in ["g_alpha", "g_n", "g_s", "peak_force_n", "area_m2"] {
        let (a, b) = (common::num(&planar, key), common::num(&spatial, key));
        println!("{key}: 2D {a}, 3D {b}");
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{key}: {a} vs {b}");
    }
    assert!((common::num(&spatial, "g_alpha") - 25.0).abs() < 0.025);
}

/// The paper's section 3.1 law values on the default 3D sphere (R̄ = 56.4 mm).
fn turning_case(kind: LawKind, alpha_deg: f64, preload: f64, turn_deg: f64) -> turning::Case {
    let r = contact::default_sphere_radius();
    turning::Case {
        params: contact::paper_case(kind, alpha_deg, 2000).params,
        geometry: contact::sphere_geometry(r, r),
        alpha_deg,
        azimuth_deg: 20.0,
        preload,
        turn_deg,
        steps: 2000,
        stop_fraction: 1e-4,
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// While undamaged F = K·u; on the circle |F_s| = K_s ρ; the damage starts where the elastic
/// force meets the ellipse of Eq. (7); every force lies along its trial (Eq. (17)).
#[test]
fn the_turning_path_is_elastic_on_the_circle_and_softens_along_the_trial() {
    for kind in LawKind::all() {
        let case = turning_case(kind, 30.0, 0.5, 90.0);
        let run = turning::run(&case).expect("runs");
        let b = run.summary.turning.clone().expect("turning figures");
        let (kn, ks) = (case.params.kn, case.params.ks);
        let (s_n, s_s) = (case.params.tensile_strength, case.params.shear_strength);
        let n1 = b.preload_steps as usize;
        let (mut worst_elastic, mut worst_circle, mut worst_trial) = (0.0f64, 0.0f64, 0.0f64);
        let mut onset = None;
        for w in run.path.windows(2) {
            let (prev, p) = (w[0], w[1]);
            if p.damage == 0.0 && p.f_n != 0.0 {
                let e = [
                    (p.f_n - kn * p.u_n).abs(),
                    (p.f_s[0] - ks * p.u_s[0]).abs(),
                    (p.f_s[1] - ks * p.u_s[1]).abs(),
                ];
                worst_elastic = e.into_iter().fold(worst_elastic, f64::max);
                if p.step as usize > n1 {
                    let rel =
                        (p.shear_force() - ks * b.shear_radius_m).abs() / (ks * b.shear_radius_m);
                    worst_circle = worst_circle.max(rel);
                }
            } else if onset.is_none() {
                onset = Some((prev, p));
            }
            // The trial: the previous force plus K·Δu; the new force lies along it.
            let trial = [
                prev.f_s[0] + ks * (p.u_s[0] - prev.u_s[0]),
                prev.f_s[1] + ks * (p.u_s[1] - prev.u_s[1]),
            ];
            let t = trial[0].hypot(trial[1]);
            if t > 0.0 && p.shear_force() > 0.0 {
                worst_trial = worst_trial.max(cross(trial, p.f_s).abs() / (t * p.shear_force()));
            }
        }
        let key = kind.key();
        println!(
            "{key}: {} steps ({n1} preload), |F - K u| <= {worst_elastic:.1e} N, |F_s| off K_s rho \
             by {worst_circle:.1e}, F_s off its trial by {worst_trial:.1e} rad, turned {:.0} deg",
            run.summary.steps, b.shear_turned_deg
        );
        assert!(
            worst_elastic <= 1e-9 * s_n,
            "{key}: F = K u off by {worst_elastic}"
        );
        assert!(
            worst_circle <= 1e-12,
            "{key}: |F_s| not constant: {worst_circle}"
        );
        assert!(
            worst_trial <= 1e-12,
            "{key}: force off its trial: {worst_trial}"
        );
        // The onset: the elastic opening at which the force meets the initial surface lies
        // between the last undamaged step and the first damaged (or broken) one. The ellipse of
        // Eq. (7), (F_n/S_n)² + (K_s ρ/S_s)² = 1, for the softening laws; the contact bond's
        // rectangle, F_n = S_n (here K_s ρ < S_s), for it.
        let shear = ks * b.shear_radius_m;
        let opening = if kind.softens() {
            s_n * (1.0 - (shear / s_s).powi(2)).sqrt() / kn
        } else {
            s_n / kn
        };
        let (before, after) = onset.expect("the bond yields");
        println!(
            "{key}: onset at opening {:.6e} m, between steps at {:.6e} and {:.6e} m",
            opening, -before.u_n, -after.u_n
        );
        assert!(
            -before.u_n < opening && opening <= -after.u_n,
            "{key}: onset"
        );
        assert!(run.summary.broken || run.summary.final_force_fraction < 1e-4);
    }
}

/// Work of the imposed displacements (trapezoidal rule) = stored + fracture + friction at every
/// step, to the rule's error: it falls faster than the step (a turn of 360° per u_e0 is 11° a
/// step at 2000 steps), and the contact bond's is the breaking step's, half the force at the
/// break times one increment (at most about δ·K_n/S_n = 1.02/steps of S_n²/(2K_n)).
#[test]
fn the_turning_path_balances_its_energy() {
    let worst = |kind, alpha, preload, turn, steps| {
        let mut case = turning_case(kind, alpha, preload, turn);
        case.steps = steps;
        let run = turning::run(&case).expect("runs");
        let b = run.summary.turning.clone().expect("turning figures");
        println!(
            "{}: alpha {alpha} p {preload} turn {turn}, {steps} steps: work {:.6e} J, stored \
             {:.3e}, dissipated {:.6e}, friction {:.3e}, end error {:.2e} J, worst {:.2e}",
            kind.key(),
            b.work_j,
            b.elastic_energy_j,
            b.dissipated_j,
            b.friction_work_j,
            b.balance_error_j,
            b.balance_error_max_relative
        );
        b.balance_error_max_relative
    };
    for kind in LawKind::all() {
        let tol = if kind.softens() {
            2e-4
        } else {
            1.5 * 1.02 / 2000.0
        };
        for (alpha, preload, turn) in [(30.0, 0.5, 90.0), (85.0, 0.3, -45.0), (0.0, 0.0, 0.0)] {
            let w = worst(kind, alpha, preload, turn, 2000);
            assert!(w <= tol, "{}: {w:e}", kind.key());
        }
        if kind.softens() {
            let (coarse, fine) = (
                worst(kind, 60.0, 0.9, 360.0, 2000),
                worst(kind, 60.0, 0.9, 360.0, 8000),
            );
            println!("  error ratio for 4x the steps: {:.1}", coarse / fine);
            assert!(fine <= 1e-3 && coarse / fine >= 5.0, "{}", kind.key());
        }
    }
}

/// With no preload the turning path is the pure opening: the pull at α = 0.
#[test]
fn the_turning_path_without_preload_is_the_tension_pull() {
    for kind in LawKind::all() {
        let case = turning_case(kind, 30.0, 0.0, 90.0);
        let spun = turning::run(&case).expect("runs");
        let pull = contact::run(&contact::Case {
            params: case.params,
            geometry: case.geometry,
            alpha_deg: 0.0,
            shear: contact::Shear::Axis { azimuth_deg: 0.0 },
            steps: case.steps,
            stop_fraction: case.stop_fraction,
        })
        .expect("runs");
        assert_eq!(spun.path.len(), pull.path.len(), "{}", kind.key());
        let scale = pull.summary.peak_force_n;
        let worst = spun
            .path
            .iter()
            .zip(&pull.path)
            .map(|(a, b)| (a.f_n - b.f_n).abs() / scale + (a.damage - b.damage).abs())
            .fold(0.0, f64::max);
        println!(
            "{}: {} steps, worst difference {worst:.1e}",
            kind.key(),
            pull.path.len()
        );
        assert!(worst <= 1e-9, "{}: {worst}", kind.key());
    }
}

#[test]
fn the_turning_csv_and_summary_as_hosts_read_them() {
    let text = stdout(&[
        "contact", "--dim", "3", "--path", "turning", "--angle", "45",
    ]);
    let (header, rows) = csv(&text);
    assert_eq!(
        header,
        "step,u_n_m,u_s1_m,u_s2_m,f_n_n,f_s1_n,f_s2_n,f_s_n,damage,work_j,elastic_energy_j,\
         dissipated_normal_j,dissipated_shear_j,friction_work_j,newton_iterations"
    );
    assert!(rows.len() > 1000 && rows.iter().all(|r| r.len() == 15));
    let last = rows.last().expect("rows");
    // work = stored + fracture + friction, from the printed columns.
    let balance = last[9] - (last[10] + last[11] + last[12] + last[13]);
    println!(
        "turning at 45 deg: {} rows, end balance {balance:.3e} J",
        rows.len()
    );
    assert!(balance.abs() <= 1e-3 * last[9]);
    let s: serde_json::Value = serde_json::from_str(&stdout(&[
        "contact", "--dim", "3", "--path", "turning", "--angle", "45", "--json",
    ]))
    .expect("JSON");
    for key in ["g_alpha", "peak_force_n", "broken", "steps", "area_m2"] {
        assert!(!s[key].is_null(), "{key} in {s}");
    }
    let t = &s["turning"];
    assert!(common::num(t, "balance_error_max_relative") <= 1e-3, "{t}");
    assert!(common::num(t, "preload") == 0.5 && common::num(t, "turn_deg") == 90.0);
}

#[test]
fn flags_of_the_other_dimension_or_path_are_refused() {
    for (args, want) in [
        (&["--path", "turning"][..], "--path turning needs --dim 3"),
        (&["--azimuth", "10"][..], "--azimuth needs --dim 3"),
        (
            &["--dim", "3", "--thickness", "1"][..],
            "--thickness is for --dim 2",
        ),
        (
            &["--dim", "3", "--preload", "0.5"][..],
            "--preload needs --path turning",
        ),
        (
            &["--dim", "3", "--path", "turning", "--preload", "1"][..],
            "preload must be",
        ),
        (
            &["--dim", "3", "--path", "turning", "--plot", "x.svg"][..],
            "--plot",
        ),
        (&["--dim", "4"][..], "--dim"),
    ] {
        let out = dembond(&[&["contact"][..], args].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(want),
            "{args:?}: {err}"
        );
    }
    // The 3D default radius keeps the paper's bond clear of snap-back; 5 mm does not, and the
    // refusal names the smallest admissible sphere: π R̄² g_f = S_s²/(2K_s) (the larger need).
    let out = dembond(&["contact", "--dim", "3", "--radius", "5e-3"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("snap-back"), "{err}");
    let given: f64 = err
        .split("admissible bond radius is ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("a radius in {err}"));
    let need = 35e3f64 * 35e3 / (2.0 * 16.5e9);
    let smallest = (need / (std::f64::consts::PI * 25.0)).sqrt();
    println!("smallest admissible sphere {given} m (expected {smallest} m)");
    assert!((given - smallest).abs() <= 1e-6 * smallest);
}

#[test]
fn negative_angles_of_the_tangent_plane_and_the_3d_plot() {
    // φ = −90° puts the shear on −e_2: the pull's components along t̂ are unchanged.
    let a = csv(&stdout(&["contact", "--dim", "3", "--azimuth", "-90"])).1;
    let b = csv(&stdout(&["contact", "--dim", "3"])).1;
    assert!(worst_difference(&a, &b) <= 1e-9);
    // A negative turn turns the shear clockwise: from φ = 0, u_s2 leaves zero downwards.
    let (_, rows) = csv(&stdout(&[
        "contact", "--dim", "3", "--path", "turning", "--turn", "-45",
    ]));
    let first = rows.iter().find(|r| r[3] != 0.0).expect("a turning step");
    assert!(first[3] < 0.0 && first[2] > 0.0, "{first:?}");
    // The default 3D bond is the paper's section 3.1 bond: its plot carries Table 1.
    let svg = common::target_dir().join("fig7_3d_test.svg");
    let out = dembond(&[
        "contact",
        "--dim",
        "3",
        "--angle",
        "0,45,90",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let body = std::fs::read_to_string(&svg).unwrap();
    assert!(body.contains("F_α") && body.contains("Table 1"));
}
