//! Three-point bending (sections 3.3–4): the scene, the beam's energy balance and
//! measurements, its packing, supports, peak and mechanism check. The graded packings are in
//! `graded.rs`, the quick variants of the paper's studies in `quick_studies.rs`.

mod common;

use dembond_cli::paper;
use dembond_engine::bending::{self, BendingScene};
use dembond_engine::fracture;

/// A coarse exponential beam: D = 50 mm, R̄ = 1.25 mm (about 1,700 particles).
fn small_scene() -> BendingScene {
    let mut s = BendingScene::parse(paper::THREE_POINT_BENDING).unwrap();
    s.specimen.depth_m = 0.05;
    s.packing.radius_min_m = 2.0 * 1.25e-3 / 2.6;
    s.packing.radius_max_m = 1.6 * s.packing.radius_min_m;
    s.loading.velocity_m_per_s = 0.02;
    s.loading.stop_force_fraction = 0.7;
    s
}

#[test]
fn bending_scene_errors_name_the_key() {
    let good = paper::THREE_POINT_BENDING;
    for (from, to, key) in [
        (
            "notch_over_depth = 0.4",
            "notch_over_depth = 0.9",
            "specimen.notch_over_depth",
        ),
        (
            "span_over_depth = 4.0",
            "span_over_depth = 5.0",
            "specimen.span_over_depth",
        ),
        (
            "platen_width_over_depth = 0.05",
            "platen_width_over_depth = 0",
            "platen_width",
        ),
        (
            "velocity_m_per_s = 0.01",
            "velocity_m_per_s = -0.01",
            "loading.velocity_m_per_s",
        ),
        (
            "depth_m = 0.100",
            "depth_m = 0.100\nwidth_m = 1.0",
            "width_m",
        ),
        (
            "thickness_m = 1.0",
            "thickness_m = 1.0\ninversion = \"bisection\"",
            "bond.inversion",
        ),
    ] {
        assert!(good.contains(from), "{from}");
        let bad = good.replace(from, to);
        let e = BendingScene::parse(&bad).unwrap_err().to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
}

#[test]
fn a_notched_beam_balances_its_energy_and_reports_consistent_figures() {
    let scene = small_scene();
    let mut quiet = |_: &str| {};
    let beam = bending::build(&scene, &mut quiet).unwrap();
    // The notch: bonds were deleted, none crosses the mid-span plane below the notch tip.
    assert!(beam.notch_bonds_removed > 5, "{}", beam.notch_bonds_removed);
    let (mid, a) = (0.5 * scene.length(), scene.notch());
    let m = &beam.model;
    for k in 0..m.bonds.len() {
        let (p, q) = (
            m.particles.x[m.bonds.i[k] as usize],
            m.particles.x[m.bonds.j[k] as usize],
        );
        if (p[0] < mid) != (q[0] < mid) {
            let y = p[1] + (mid - p[0]) / (q[0] - p[0]) * (q[1] - p[1]);
            assert!(y > a - 1e-4, "bond {k} crosses the notch at y = {y}");
        }
    }
    assert!(beam.platen.len() >= 2 && beam.supports.len() >= 4);
    let f = bending::load(&scene, beam, std::time::Instant::now(), &mut quiet).unwrap();
    let r = &f.result;
    assert!(r.completed, "the load fell to 70 % of its peak");
    // A D = 50 mm beam of this material peaks at a few hundred newtons (13 mm thick).
    assert!(
        r.peak_load_n > 100.0 && r.peak_load_n < 500.0,
        "{}",
        r.peak_load_n
    );
    assert!(r.peak_cmod_m > 0.0 && r.peak_cmod_m < r.peak_deflection_m);
    let kic = 1e-6 * fracture::kic_three_point_bending(r.peak_load_n, 0.013, 0.05, 0.02);
    assert!((kic - r.kic_mpa_sqrt_m).abs() < 1e-12);
    // Energy: W = ΔU + G + friction + damping + K at the end, within 1 % of W.
    let last = r.rows.last().unwrap();
    let (w, du, g) = (last.external_work_j, last.elastic_energy_j, last.g_micro_j);
    let (fr, damp, k) = (
        last.friction_work_j,
        last.damping_work_j,
        last.kinetic_energy_j,
    );
    assert!(w > 0.0 && g > 0.0);
    let residual = (w - du - g - fr - damp - k) / w;
    assert!(residual.abs() < 0.01, "energy residual {residual}");
    // Quasi-static: the kinetic energy stays a small part of the elastic one before the peak.
    assert!(
        r.kinetic_over_elastic_max_prepeak < 0.05,
        "{}",
        r.kinetic_over_elastic_max_prepeak
    );
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
}

/// The packing depends on the generation's contact stiffness, which is the bond's K_n unless
/// `packing.generation_stiffness_n_per_m` says otherwise: with it, bonds of another stiffness
/// (a stiffness calibration) keep the same disks.
#[test]
fn a_generation_stiffness_keeps_the_packing_when_the_bonds_change() {
    let scene = small_scene();
    let (p, _) = bending::generate_packing(&scene, &mut |_: &str| {});
    let mut other = scene.clone();
    other.bond.kn_n_per_m *= 0.94;
    other.bond.ks_n_per_m = 0.95 * other.bond.kn_n_per_m;
    let (q, _) = bending::generate_packing(&other, &mut |_: &str| {});
    assert_ne!(
        (p.len(), &p.x),
        (q.len(), &q.x),
        "the generation follows K_n"
    );
    other.packing.generation_stiffness_n_per_m = Some(scene.bond.kn_n_per_m);
    other.validate().unwrap();
    let (q, _) = bending::generate_packing(&other, &mut |_: &str| {});
    assert_eq!((p.len(), &p.x, &p.r), (q.len(), &q.x, &q.r));
}

#[test]
fn a_scaled_packing_is_the_same_specimen_at_another_size() {
    let scene = small_scene();
    let (p, _) = bending::generate_packing(&scene, &mut |_: &str| {});
    let q = bending::scale_packing(&p, 2.0, 2200.0, 1.0);
    assert_eq!(p.len(), q.len());
    for i in 0..p.len() {
        assert_eq!(q.r[i], 2.0 * p.r[i]);
        assert_eq!(q.x[i], [2.0 * p.x[i][0], 2.0 * p.x[i][1]]);
        assert!((q.mass[i] / p.mass[i] - 4.0).abs() < 1e-12);
    }
}

#[test]
fn glued_punch_supports_clamp_the_beam_and_hinges_do_not() {
    // The same packing with the default glued punches and with hinged supports: a punch's
    // window resists the beam's rotation, so it carries more load (a partial clamp; measured
    // here: 284.5 N with punches 6.2 mm wide, 206.7 N with hinges).
    let punch = small_scene();
    let mut hinge = small_scene();
    hinge.specimen.supports = Some("hinge".into());
    let (p, report) = bending::generate_packing(&punch, &mut |_: &str| {});
    let peak = |scene: &BendingScene| {
        let beam = bending::assemble(scene, p.clone(), report.clone(), &mut |_: &str| {}).unwrap();
        let start = std::time::Instant::now();
        bending::load(scene, beam, start, &mut |_: &str| {})
            .unwrap()
            .result
    };
    let (fp, fh) = (peak(&punch), peak(&hinge));
    assert_eq!(fh.n_particles, fp.n_particles);
    assert!(
        fh.peak_load_n < 0.95 * fp.peak_load_n,
        "hinge {} N, punch {} N",
        fh.peak_load_n,
        fp.peak_load_n
    );
}

/// A run that loses its load with no bond failed is a mechanism, not a fracture test.
#[test]
fn a_load_lost_without_a_failed_bond_is_a_mechanism() {
    let row = |step: u64, load: f64, softened: usize| bending::BendingRow {
        step,
        deflection_m: step as f64 * 1e-9,
        load_n: load,
        softened_bonds: softened,
        ..Default::default()
    };
    // The platen's start rings (a dip at a few per cent of the peak), the load rises, bonds
    // soften before the peak and it falls: a fracture test.
    let sound: Vec<_> = [(0.7, 0), (0.2, 0), (60.0, 0), (130.0, 3), (135.0, 9)]
        .iter()
        .chain(&[(90.0, 20), (40.0, 30)])
        .enumerate()
        .map(|(k, &(load, failed))| row(k as u64 * 4000, load, failed))
        .collect();
    assert_eq!(bending::mechanism(&sound, 135.0, 0.7), None);
    // The size dependency's R̄ = 0.5 mm beam of seed 24: its load fell from 135 N to below the
    // stop fraction with no bond failed (a support rolled out), then rose again.
    let loose: Vec<_> = [0.7, 0.2, 60.0, 133.0, 135.5, 113.0, 93.0, 57.0, -18.0, 80.0]
        .iter()
        .enumerate()
        .map(|(k, &load)| row(k as u64 * 4000, load, 0))
        .collect();
    let why = bending::mechanism(&loose, 135.5, 0.7).expect("a mechanism");
    assert!(why.contains("69 %") && why.contains("step 24000"), "{why}");
    // The same fall after a bond failed is fracture.
    let mut cracked = loose.clone();
    cracked[5].softened_bonds = 1;
    assert_eq!(bending::mechanism(&cracked, 135.5, 0.7), None);
}

#[test]
fn a_scene_chooses_the_inversion_of_eq15() {
    use dembond::laws::InversionMethod;
    let good = paper::THREE_POINT_BENDING;
    assert_eq!(
        BendingScene::parse(good)
            .unwrap()
            .law_params()
            .unwrap()
            .inversion,
        InversionMethod::Paper as u32,
        "the paper's Newton-Raphson unless the scene says otherwise"
    );
    for m in InversionMethod::all() {
        let text = good.replace(
            "thickness_m = 1.0",
            &format!("thickness_m = 1.0\ninversion = \"{}\"", m.key()),
        );
        let p = BendingScene::parse(&text).unwrap().law_params().unwrap();
        assert_eq!(p.inversion, m as u32, "{}", m.key());
    }
}

/// The quasi-static envelope of a softening beam's load: the load itself before any bond
/// failed; after, a rise faster than the intact beam's secant stiffness (a break's ringing) is
/// cut to that slope, and a load below the envelope is taken as it is.
#[test]
fn the_quasi_static_envelope_cuts_a_ring_to_the_elastic_slope() {
    let mut env = bending::QuasiStaticEnvelope::default();
    // Elastic: 2 N/m per µm of deflection, k0 = 2e6 N/m.
    for k in 1..=10 {
        let d = k as f64 * 1e-6;
        assert_eq!(env.next(d, 2e6 * d, false), 2e6 * d);
    }
    // Softening: the load flattens, then a break rings it up by 15 N in one row of 1 µm.
    assert_eq!(env.next(11e-6, 21.0, true), 21.0);
    let q = env.next(12e-6, 36.0, true);
    assert!((q - 23.0).abs() < 1e-9, "cut to the slope: {q}");
    let q = env.next(13e-6, 30.0, true);
    assert!((q - 25.0).abs() < 1e-9, "still cut: {q}");
    // The ring decays below the envelope: the load again.
    assert_eq!(env.next(14e-6, 20.0, true), 20.0);
}
