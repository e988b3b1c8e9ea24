//! The bundled 2D driver: specimen generation, energy balance, quasi-static loading, checkpoint
//! and restart, and bad scene input.

mod common;

use dembond_engine::scene::Scene;
use dembond_engine::tension;
use std::path::{Path, PathBuf};
use std::process::Command;

const SMALL: &str = include_str!("../../../scenes/small_tension.toml");

fn dembond(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args(args)
        .output()
        .expect("dembond runs")
}

/// `dembond run scenes/small_tension.toml --out DIR --quiet EXTRA...`
fn run_small(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        "scenes/small_tension.toml",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    dembond(&args)
}

fn out_dir(name: &str) -> PathBuf {
    let d = common::target_dir().join("test_out").join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn same_seed_same_specimen_and_bonds_at_every_contact() {
    let scene = Scene::parse(SMALL).unwrap();
    let mut quiet = |_: &str| {};
    let a = tension::build(&scene, &mut quiet).unwrap();
    let b = tension::build(&scene, &mut quiet).unwrap();
    assert_eq!(a.model, b.model, "same seed, same specimen, bit for bit");
    let mut other = scene.clone();
    other.packing.seed += 1;
    let c = tension::build(&other, &mut quiet).unwrap();
    assert_ne!(a.model.particles.x, c.model.particles.x);
    let p = &a.model.particles;
    // Radii stay in the scene's range, shrunk by the stress reduction by a few per cent at most
    // (1.6 % on this small walled vessel, 0.3 % on the beams of the bending studies).
    for r in &p.r {
        assert!(*r > 0.97 * 1.0e-3 && *r < 1.6e-3, "radius {r}");
    }
    // A bond at every contact: coordination of a dense 2D packing (about 3 to 4.5).
    let z = 2.0 * a.model.bonds.len() as f64 / p.len() as f64;
    assert!(z > 3.0 && z < 4.5, "coordination {z}");
    // The floaters removed (and the walls of this small vessel) leave it looser than the 0.16
    // targeted at generation.
    assert!(
        a.packing.porosity > 0.16 && a.packing.porosity < 0.35,
        "{:?}",
        a.packing
    );
    // The locked-in stress was reduced to within a factor two of the target.
    assert!(a.packing.isotropic_stress_pa < 2.0 * scene.packing.locked_in_stress_pa);
    assert!(a.critical_dt > 0.0 && a.model.dt <= 0.8 * a.critical_dt * (1.0 + 1e-12));
}

#[test]
fn tension_energy_balance_closes_and_the_run_is_quasi_static() {
    let fast = out_dir("balance_fast");
    let out = run_small(&fast, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = summary(&fast);
    for key in [
        "external_work_j",
        "elastic_energy_j",
        "g_micro_j",
        "g_macro_j",
        "energy_balance_gap_rel",
        "peak_stress_pa",
        "n_particles",
        "n_bonds",
        "wall_s",
        "steps",
    ] {
        assert!(s[key].is_number(), "{key}");
    }
    assert_eq!(
        s["completed"], true,
        "ran until the force fell below 1 % of the peak"
    );
    assert!(common::num(&s, "final_force_fraction") < 0.01);
    // Every joule accounted for: W + U0 + K0 = U + G + friction + damping + K.
    let residual = common::num(&s, "full_balance_residual_rel").abs();
    println!(
        "full balance residual {residual:e}, paper-metric gap {}",
        common::num(&s, "energy_balance_gap_rel")
    );
    assert!(residual < 1e-4, "residual {residual}");
    // G_micro is nearly all of W − U; the rest is damping, friction and kinetic energy.
    let gap = common::num(&s, "energy_balance_gap_rel");
    assert!(gap < 0.02, "gap {gap}");
    for f in [
        "curve.csv",
        "report.md",
        "stress_displacement.svg",
        "energies.svg",
        "cracks.svg",
    ] {
        assert!(fast.join(f).exists(), "{f}");
    }

    // Quasi-static at half the scene's rate: halving it again changes the peak stress by less than
    // 2 % (measured 0.85 %; the scene's own 0.02 m/s peaks 3.9 % higher than 0.01 m/s on this
    // specimen, fast enough for the balance checks above but not converged in rate).
    let run_at = |v: &str, name: &str| {
        let text = SMALL.replace(
            "velocity_m_per_s = 0.02",
            &format!("velocity_m_per_s = {v}"),
        );
        let dir = out_dir(name);
        std::fs::create_dir_all(&dir).unwrap();
        let scene_path = dir.join("scene.toml");
        std::fs::write(&scene_path, &text).unwrap();
        let out = dembond(&[
            "run",
            scene_path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(out.status.success());
        summary(&dir)
    };
    let (s, h) = (
        run_at("0.01", "balance_half"),
        run_at("0.005", "balance_quarter"),
    );
    let (p1, p2) = (
        common::num(&s, "peak_stress_pa"),
        common::num(&h, "peak_stress_pa"),
    );
    println!("peak stress {p1} Pa at v/2, {p2} Pa at v/4");
    assert!((p1 - p2).abs() < 0.02 * p2, "peak {p1} vs {p2}");
    // Slower loading dissipates less in damping, relative to W.
    let damping = |s: &serde_json::Value| {
        common::num(s, "damping_work_j") / common::num(s, "external_work_j")
    };
    assert!(
        damping(&h) < damping(&s),
        "damping share {} vs {}",
        damping(&h),
        damping(&s)
    );
}

#[test]
fn a_resumed_run_continues_bit_identically() {
    let whole = out_dir("ck_whole");
    let out = run_small(&whole, &[]);
    assert!(out.status.success());
    let part = out_dir("ck_part");
    let out = run_small(
        &part,
        &["--checkpoint-every", "5000", "--max-steps", "20000"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let resumed = out_dir("ck_resumed");
    let ck = part.join("checkpoint.bin");
    let out = run_small(&resumed, &["--resume", ck.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = std::fs::read_to_string(whole.join("curve.csv")).unwrap();
    let b = std::fs::read_to_string(resumed.join("curve.csv")).unwrap();
    assert!(a.lines().count() > 100);
    assert_eq!(a, b, "the resumed curve is the uninterrupted one");
    let (sa, sb) = (summary(&whole), summary(&resumed));
    for key in [
        "external_work_j",
        "elastic_energy_j",
        "g_micro_j",
        "damping_work_j",
        "steps",
    ] {
        assert_eq!(
            common::num(&sa, key).to_bits(),
            common::num(&sb, key).to_bits(),
            "{key}"
        );
    }
    // A truncated or corrupted checkpoint is refused, not half-read.
    let data = std::fs::read(&ck).unwrap();
    for (name, bytes) in [
        ("truncated", data[..data.len() / 2].to_vec()),
        ("flipped", {
            let mut d = data.clone();
            let mid = d.len() / 2;
            d[mid] ^= 1;
            d
        }),
    ] {
        let bad = part.join(format!("{name}.bin"));
        std::fs::write(&bad, bytes).unwrap();
        let dir = out_dir(&format!("ck_{name}"));
        let out = run_small(&dir, &["--resume", bad.to_str().unwrap()]);
        assert!(!out.status.success(), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("checksum") || err.contains("truncated"),
            "{name}: {err}"
        );
        assert!(!dir.join("summary.json").exists());
    }
}

#[test]
fn bad_scene_input_names_the_key_and_writes_nothing() {
    let cases: Vec<(String, &str)> = vec![
        (SMALL.replace("porosity = 0.16\n", ""), "porosity"),
        (SMALL.replace("seed = 7", "seed = 7\ncolour = 3"), "colour"),
        (
            SMALL.replace("radius_min_m = 1.0e-3", "radius_min_m = 2.0e-3"),
            "packing.radius_max_m",
        ),
        (
            SMALL.replace(
                "fracture_energy_n_per_m = 40.0",
                "fracture_energy_n_per_m = 0.001",
            ),
            "packing.radius_max_m",
        ),
        (
            SMALL.replace("timestep_safety = 0.8", "timestep_safety = 0.0"),
            "integration.timestep_safety",
        ),
        (
            SMALL.replace("timestep_safety = 0.8", "timestep_safety = -1.0"),
            "integration.timestep_safety",
        ),
        (
            SMALL.replace("law = \"exponential_softening\"", "law = \"glue\""),
            "bond.law",
        ),
        (
            SMALL.replace("kn_n_per_m = 32.0e9", "kn_n_per_m = 0.0"),
            "bond.kn_n_per_m",
        ),
    ];
    let dir = out_dir("bad_scenes");
    std::fs::create_dir_all(&dir).unwrap();
    for (k, (text, key)) in cases.iter().enumerate() {
        let scene = dir.join(format!("bad{k}.toml"));
        std::fs::write(&scene, text).unwrap();
        let out_path = dir.join(format!("out{k}"));
        let out = dembond(&[
            "run",
            scene.to_str().unwrap(),
            "--out",
            out_path.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(!out.status.success(), "{key}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(key), "{key}: {err}");
        assert!(!out_path.exists(), "{key}: nothing is written");
    }
    // The snap-back message names the largest admissible radius.
    let err = Scene::parse(&cases[3].0).unwrap_err().0;
    assert!(err.contains("largest admissible bond radius"), "{err}");
}

#[test]
fn quick_paper_tension_balances_energy_and_the_c_host_matches_it() {
    let exe = common::build_c_example("tension_host");
    let dir = out_dir("c_host");
    let model = dir.join("model.txt");
    let out = dembond(&[
        "paper",
        "tension",
        "--quick",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
        "--export-packing",
        model.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = summary(&dir);
    assert_eq!(
        s["completed"], true,
        "ran until the force fell below 1 % of its peak"
    );
    // Acceptance of the tension case: |G_macro − G_micro| / G_macro below 0.1 %.
    let gap = common::num(&s, "energy_balance_gap_rel");
    println!(
        "quick tension: W {:.4} J, U {:.4} J, G_micro {:.4} J, G_macro {:.4} J, gap {:.4} %, \
         damping {:.2e} J, friction {:.2e} J, wall {:.1} s",
        common::num(&s, "external_work_j"),
        common::num(&s, "elastic_energy_j"),
        common::num(&s, "g_micro_j"),
        common::num(&s, "g_macro_j"),
        100.0 * gap,
        common::num(&s, "damping_work_j"),
        common::num(&s, "friction_work_j"),
        common::num(&s, "wall_s")
    );
    assert!(gap < 1e-3, "energy balance gap {gap}");
    assert!(common::num(&s, "full_balance_residual_rel").abs() < 1e-4);
    assert!(
        common::num(&s, "kinetic_over_elastic_max_prepeak") < 0.05,
        "quasi-static before the peak"
    );
    assert!(
        s["warnings"].as_array().unwrap().is_empty(),
        "a quasi-static run has no warning"
    );
    let steps = s["steps"].as_u64().unwrap();
    let every = 200; // output_every of the paper scene
    let c = Command::new(&exe)
        .args([
            model.to_str().unwrap(),
            &steps.to_string(),
            &every.to_string(),
        ])
        .output()
        .expect("the C host runs");
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stderr));
    let c_rows: Vec<(u64, f64, f64)> = String::from_utf8(c.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (
                w[0].parse().unwrap(),
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
            )
        })
        .collect();
    let csv = std::fs::read_to_string(dir.join("curve.csv")).unwrap();
    let rust_rows: Vec<(u64, f64, f64)> =
        dembond_engine::output::parse_csv::<tension::TensionRow>(&csv)
            .expect("curve.csv reads")
            .iter()
            .map(|r| (r.step, r.displacement_m, r.force_n))
            .collect();
    let peak = rust_rows.iter().map(|r| r.2).fold(0.0, f64::max);
    let mut compared = 0;
    for (step, u, f) in &rust_rows {
        let Some(c) = c_rows.iter().find(|r| r.0 == *step) else {
            continue;
        };
        // curve.csv holds 10 significant digits: equal within that round-off.
        assert!(
            (c.1 - u).abs() <= 1e-9 * u.abs().max(1e-12),
            "step {step}: u {} vs {u}",
            c.1
        );
        assert!(
            (c.2 - f).abs() <= 1e-8 * peak,
            "step {step}: F {} vs {f}",
            c.2
        );
        compared += 1;
    }
    println!("compared {compared} curve points of {steps} steps");
    assert!(compared as u64 >= steps / every, "compared {compared}");
}

#[test]
fn the_parallel_passes_give_the_serial_bits() {
    let scene = Scene::parse(SMALL).unwrap();
    let mut quiet = |_: &str| {};
    let specimen = tension::build(&scene, &mut quiet).unwrap();
    let run = |threads: usize, force_parallel: bool| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut m = specimen.model.clone();
        if force_parallel {
            m.parallel_min_bonds = 0;
        }
        pool.install(|| {
            for _ in 0..8000 {
                m.cycle().unwrap();
            }
        });
        m
    };
    let serial = run(1, false);
    let parallel = run(2, true);
    assert!(
        serial.bond_totals().softened > 0,
        "the comparison covers softening bonds"
    );
    assert_eq!(serial.particles, parallel.particles);
    assert_eq!(serial.bonds.states, parallel.bonds.states);
    assert_eq!(
        serial.energy.external_work.to_bits(),
        parallel.energy.external_work.to_bits()
    );
}

#[test]
fn a_run_killed_after_its_checkpoint_resumes_to_the_same_curve() {
    let whole = out_dir("kill_whole");
    let out = run_small(&whole, &[]);
    assert!(out.status.success());
    let dir = out_dir("kill_run");
    let mut child = Command::new(env!("CARGO_BIN_EXE_dembond"))
        .current_dir(common::workspace_root())
        .args([
            "run",
            "scenes/small_tension.toml",
            "--out",
            dir.to_str().unwrap(),
            "--quiet",
            "--checkpoint-every",
            "2000",
        ])
        .spawn()
        .expect("dembond starts");
    let ck = dir.join("checkpoint.bin");
    let t0 = std::time::Instant::now();
    while !ck.exists() {
        assert!(t0.elapsed().as_secs() < 60, "no checkpoint written");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::thread::sleep(std::time::Duration::from_millis(150));
    child.kill().expect("SIGKILL"); // Child::kill sends SIGKILL on Unix
    let status = child.wait().unwrap();
    assert!(!status.success(), "killed part-way");
    // Nothing but the (atomically written) checkpoint is there: no half-written summary.
    assert!(!dir.join("summary.json").exists());
    let resumed = out_dir("kill_resumed");
    let out = run_small(&resumed, &["--resume", ck.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = std::fs::read_to_string(whole.join("curve.csv")).unwrap();
    let b = std::fs::read_to_string(resumed.join("curve.csv")).unwrap();
    assert_eq!(a, b, "killed and resumed: the same curve, bit for bit");
}
