//! Three-point bending (sections 3.3–4): the beam, its energy balance and measurements, and the
//! quick variants of the paper's studies with the qualitative claims they must show.

mod common;

use dembond::laws::LawKind;
use dembond_cli::paper::{self, StudyOptions};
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

fn base() -> std::path::PathBuf {
    common::target_dir().join("test_out")
}

fn out(name: &str) -> std::path::PathBuf {
    let d = base().join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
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

/// The quick variants of the three studies, in one test so that they share the two cores.
#[test]
fn quick_studies_show_the_papers_qualitative_claims() {
    quick_size_dependency();
    let err = quick_size_effect();
    quick_calibration();
    quick_report(err["exponential_softening"]);
}

/// The quick variant's options, into `test_out/NAME`.
fn quick_opts(name: &str) -> StudyOptions {
    StudyOptions {
        out: out(name),
        quick: true,
        quiet: true,
        ..Default::default()
    }
}

/// The size dependency's claims, and `--reuse-runs`.
fn quick_size_dependency() {
    let opts = quick_opts;
    // Section 3.3, D = 50 mm, R̄ = 1, 0.8 and 0.65 mm, one specimen each.
    let sd = paper::size_dependency(&opts("quick_size_dependency")).unwrap();
    let kc = &sd.kic_mpa_sqrt_m["contact_bond"];
    let ke = &sd.kic_mpa_sqrt_m["exponential_softening"];
    let spread = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        (hi - lo) / (v.iter().sum::<f64>() / v.len() as f64)
    };
    // Regularization: at the same strength, the softening bond is tougher at every radius, and
    // its toughness varies less over R̄ than the brittle bond's.
    for i in 0..3 {
        assert!(ke[i] > kc[i], "radius {i}: {} vs {}", ke[i], kc[i]);
    }
    assert!(spread(ke) < spread(kc), "{ke:?} vs {kc:?}");
    // The brittle bond's toughness grows with the radius (Eq. (18)): largest above smallest.
    assert!(kc[0] > kc[2], "{kc:?}");
    assert!(sd.contact_bond_alpha > 0.0);
    for f in [
        "fig12_cmod_load.svg",
        "fig13_kic_sqrt_radius.svg",
        "report.md",
        "summary.json",
    ] {
        assert!(base().join("quick_size_dependency").join(f).exists(), "{f}");
    }
    // --reuse-runs: the same study again takes every run from its folder, curves included.
    let again = paper::size_dependency(&StudyOptions {
        out: base().join("quick_size_dependency"),
        reuse_runs: true,
        ..opts("quick_size_dependency_unused")
    })
    .unwrap();
    assert_eq!(again.kic_by_seed_mpa_sqrt_m, sd.kic_by_seed_mpa_sqrt_m);
    for (a, b) in again.runs.iter().zip(&sd.runs) {
        assert_eq!((a.steps, a.rows.len()), (b.steps, b.rows.len()));
        assert!(a.wall_s == b.wall_s, "{} was run again", a.law);
    }
}

/// The size effect's claims, with `--laws` and `--reuse-runs`; returns the average errors.
fn quick_size_effect() -> std::collections::BTreeMap<String, f64> {
    let opts = quick_opts;
    // Sections 4.2-4.4 on three heights, one specimen, R̄ = D/50. First the exponential law
    // alone (`--laws`): no ordering claimed, and its report and CSV have its column only.
    let one = paper::size_effect(&StudyOptions {
        laws: vec![LawKind::ExponentialSoftening],
        ..opts("quick_size_effect")
    })
    .unwrap();
    assert_eq!(one.laws, ["exponential_softening"]);
    assert_eq!((one.ordering_holds, one.experiment_bracketed), (None, None));
    assert_eq!(one.peak_loads_n.len(), 1);
    let report = std::fs::read_to_string(base().join("quick_size_effect/report.md")).unwrap();
    assert!(report.contains("not assessed"), "{report}");
    assert!(!report.contains("| contact bond |"), "{report}");
    // Then all three laws in the same folder, the exponential runs reused: the same peaks.
    let se = paper::size_effect(&StudyOptions {
        out: base().join("quick_size_effect"),
        reuse_runs: true,
        ..opts("quick_size_effect_unused")
    })
    .unwrap();
    assert_eq!(
        se.peak_loads_n["exponential_softening"],
        one.peak_loads_n["exponential_softening"]
    );
    assert!(se.ordering_holds.is_some() && se.experiment_bracketed.is_some());
    let exp = [82.0, 85.0, 78.0, 134.0, 140.0, 140.0, 238.0, 243.0, 243.0];
    for h in 0..3 {
        let experiment = (exp[3 * h] + exp[3 * h + 1] + exp[3 * h + 2]) / 3.0;
        let cb = se.peak_loads_n["contact_bond"][h][0];
        // The contact bond (1.64 N/m of fracture energy) falls below the experiment and below
        // both softening laws at every height.
        assert!(
            cb < experiment,
            "height {h}: contact bond {cb} vs {experiment}"
        );
        for law in ["linear_softening", "exponential_softening"] {
            assert!(cb < se.peak_loads_n[law][h][0], "height {h}: {law}");
        }
    }
    // The softening laws come far closer to the experiment than the contact bond.
    let err = &se.average_error_n;
    assert!(
        err["exponential_softening"] < err["contact_bond"],
        "{err:?}"
    );
    assert!(err["linear_softening"] < err["contact_bond"], "{err:?}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(base().join("quick_size_effect/summary.json")).unwrap(),
    )
    .unwrap();
    for law in ["contact_bond", "linear_softening", "exponential_softening"] {
        assert_eq!(json["peak_loads_n"][law].as_array().unwrap().len(), 3);
        assert!(json["average_error_n"][law].as_f64().is_some());
        assert!(json["kic_mpa_sqrt_m"][law].as_array().is_some());
    }
    err.clone()
}

/// The calibration's claims.
fn quick_calibration() {
    let opts = quick_opts;
    // Section 4.1: the Table 3 parameters give a modulus near the limestone's 15.3 GPa and a
    // tensile strength of the right order on this packing.
    let cal = paper::calibration(&opts("quick_calibration")).unwrap();
    for (law, m) in &cal.dembond {
        let e = m.e_gpa.unwrap();
        assert!((e - 15.3).abs() / 15.3 < 0.25, "{law}: E = {e} GPa");
        assert!(
            m.ft_mpa > 1.5 && m.ft_mpa < 5.0,
            "{law}: f_t = {} MPa",
            m.ft_mpa
        );
        assert!(m.ucs_mpa > m.ft_mpa, "{law}");
    }
}

/// The one report over the studies' folders, with the exponential law's average error `err`.
fn quick_report(err: f64) {
    // The one report over the folder links each case, with its headline figures.
    let report = dembond_cli::report::write(&base(), "").unwrap();
    let report = std::fs::read_to_string(report).unwrap();
    for case in [
        "quick_size_dependency",
        "quick_size_effect",
        "quick_calibration",
    ] {
        assert!(
            report.contains(&format!("[{case}]({case}/report.md)")),
            "{case}"
        );
    }
    let headline = format!("exponential softening {:.1} (paper 7.9)", err);
    assert!(report.contains(&headline), "{headline}");
}

/// The D = 50 mm beam with R̄ = 1 mm in a band 0.4 D wide and R̄ = 2 mm elsewhere.
fn graded_scene() -> BendingScene {
    let mut s = small_scene();
    s.packing.radius_min_m = 2.0 * 1.0e-3 / 2.6;
    s.packing.radius_max_m = 1.6 * s.packing.radius_min_m;
    s.graded = Some(bending::Graded {
        band_width_over_depth: 0.4,
        coarse_radius_min_m: 2.0 * 2.0e-3 / 2.6,
        coarse_radius_max_m: 1.6 * 2.0 * 2.0e-3 / 2.6,
        seam_bond_gap: None,
    });
    s.specimen.supports = Some("hinge".into());
    s.validate().unwrap();
    s
}

#[test]
fn graded_scene_errors_name_the_key() {
    let text = toml::to_string(&graded_scene()).unwrap();
    for (from, to, key) in [
        (
            "band_width_over_depth = 0.4",
            "band_width_over_depth = 4.5",
            "graded.band_width_over_depth",
        ),
        (
            "coarse_radius_max_m = 0.0024615384615384616",
            "coarse_radius_max_m = 0.0007",
            "graded.coarse_radius_max_m",
        ),
        (
            "coarse_radius_max_m = 0.0024615384615384616",
            "coarse_radius_max_m = 0.1",
            "graded.coarse_radius_max_m",
        ),
        (
            "supports = \"hinge\"",
            "supports = \"roller\"",
            "specimen.supports",
        ),
        (
            "band_width_over_depth = 0.4",
            "band_width_over_depth = 0.4\nseam_bond_gap = 3.0",
            "graded.seam_bond_gap",
        ),
    ] {
        assert!(text.contains(from), "{from} in {text}");
        let e = BendingScene::parse(&text.replace(from, to))
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
}

#[test]
fn seam_bonds_cross_the_band_edges_within_the_gap() {
    use dembond_engine::model::Bonds;
    let mut scene = graded_scene();
    let (p, _) = bending::generate_packing(&scene, &mut |_: &str| {});
    let [x0, x1] = scene.fine_band().unwrap();
    let params = scene.law_params().unwrap();
    let mut none = Bonds::new(params);
    assert_eq!(bending::bond_seam(&scene, &p, &mut none).unwrap(), 0);
    let gap = 1.2;
    scene.graded.as_mut().unwrap().seam_bond_gap = Some(gap);
    scene.validate().unwrap();
    let mut bonds = Bonds::new(params);
    let added = bending::bond_seam(&scene, &p, &mut bonds).unwrap();
    assert_eq!(added, bonds.len());
    // Tens of them on a 50 mm beam: the two seams' contacts are fewer than that.
    assert!(added > 20, "{added}");
    let inside = |x: f64| (x0..x1).contains(&x);
    for k in 0..bonds.len() {
        let (a, b) = (bonds.i[k] as usize, bonds.j[k] as usize);
        assert_ne!(
            inside(p.x[a][0]),
            inside(p.x[b][0]),
            "bond {k} crosses an edge"
        );
        let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
        let g = d - p.r[a] - p.r[b];
        assert!(g > 0.0 && g < gap * p.r[a].min(p.r[b]), "bond {k}: gap {g}");
    }
}

#[test]
fn a_graded_packing_keeps_its_fine_band_and_jams_the_coarse_part() {
    use dembond_engine::packing;
    let scene = graded_scene();
    let mut uniform = scene.clone();
    uniform.graded = None;
    let (fine, fine_report) = bending::generate_packing(&uniform, &mut |_: &str| {});
    let band = scene.fine_band().unwrap();
    let pk = &scene.packing;
    let core = packing::band_of(&fine, band, 0.0, pk.density_kg_per_m3, 1.0);
    let (p, report) = bending::graded_packing(&scene, &core, &mut |_: &str| {});
    // The band's disks are all there, where they were: the crack runs through the same fine
    // disks as in the uniform beam.
    let in_band = |x: &[f64; 2]| x[0] >= band[0] && x[0] < band[1];
    let graded_band: Vec<&[f64; 2]> = p.x.iter().filter(|x| in_band(x)).collect();
    assert_eq!(graded_band.len(), core.len());
    assert!(core.x.iter().all(|x| p.x.contains(x)));
    let c = scene.graded.as_ref().unwrap();
    let mut contacts = vec![0u32; p.len()];
    let mut grid = packing::Grid::new([scene.length(), 0.05], 2.0 * c.coarse_radius_max_m);
    for (a, b) in packing::contacts(&p, &mut grid, 0.0) {
        contacts[a] += 1;
        contacts[b] += 1;
    }
    for (side, outside) in [("left", 0), ("right", 1)] {
        let q: Vec<usize> = (0..p.len())
            .filter(|&q| {
                let x = p.x[q][0];
                if outside == 0 {
                    x < band[0]
                } else {
                    x >= band[1]
                }
            })
            .collect();
        assert!(q.len() > 200, "{side}: {} coarse disks", q.len());
        assert!(q.iter().all(|&k| {
            (c.coarse_radius_min_m * 0.97..=c.coarse_radius_max_m).contains(&p.r[k])
        }));
        // Each compartment jammed on its own (one radius reduction for both left one side
        // loose): nearly every disk is held by three contacts or more.
        let held = q.iter().filter(|&&k| contacts[k] >= 3).count();
        assert!(
            held as f64 > 0.85 * q.len() as f64,
            "{side}: {held} of {}",
            q.len()
        );
    }
    // The coarse part is about as dense as the uniform packing (both after floater removal).
    assert!(
        (report.porosity - fine_report.porosity).abs() < 0.04,
        "{} against {}",
        report.porosity,
        fine_report.porosity
    );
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

/// `paper size-dependency --graded W`: every R̄ finer than D/50 gets the same coarse far field
/// (mean radius D/50) around a band W·D wide of its own radius; the others stay uniform.
#[test]
fn graded_size_dependency_beams_share_one_coarse_far_field() {
    let graded = StudyOptions {
        graded: Some(0.5),
        quiet: true,
        ..StudyOptions::default()
    };
    for r in [1.0e-3, 0.75e-3, 0.5e-3] {
        let s = paper::size_dependency_beam(&graded, LawKind::ExponentialSoftening, 0.1, r, 2);
        s.validate().unwrap();
        let g = s.graded.as_ref().expect("graded");
        assert_eq!(g.band_width_over_depth, 0.5);
        let coarse = 0.5 * (g.coarse_radius_min_m + g.coarse_radius_max_m);
        assert!((coarse - 2.0e-3).abs() < 1e-12, "coarse mean {coarse}");
        assert!((g.coarse_radius_max_m / g.coarse_radius_min_m - 1.6).abs() < 1e-12);
        let fine = 0.5 * (s.packing.radius_min_m + s.packing.radius_max_m);
        assert!((fine - r).abs() < 1e-12 && s.packing.seed == 2);
    }
    let not_finer = paper::size_dependency_beam(&graded, LawKind::ContactBond, 0.1, 2.0e-3, 1);
    assert!(not_finer.graded.is_none());
    let uniform = paper::size_dependency_beam(
        &StudyOptions::default(),
        LawKind::ExponentialSoftening,
        0.1,
        0.5e-3,
        1,
    );
    assert!(uniform.graded.is_none());
}

/// A graded packing whose coarse part came loose (its disks lost as floaters) is rejected with
/// the solid fractions in the message; a full one passes and reports them.
#[test]
fn a_graded_packing_with_an_empty_side_is_rejected() {
    use dembond_engine::model::Particles;
    let s = graded_scene();
    let ([x0, x1], (l, d)) = (s.fine_band().unwrap(), (s.length(), s.specimen.depth_m));
    // Square lattices of touching disks, 1 mm in the band and 2 mm beside it.
    let fill = |p: &mut Particles, a: f64, b: f64, r: f64| {
        let mut x = a + r;
        while x < b {
            let mut y = r;
            while y < d {
                p.push([x, y], r, 2200.0, 1.0);
                y += 2.0 * r;
            }
            x += 2.0 * r;
        }
    };
    let mut full = Particles::default();
    fill(&mut full, 0.0, x0, 2e-3);
    fill(&mut full, x0, x1, 1e-3);
    fill(&mut full, x1, l, 2e-3);
    let f = bending::check_graded(&s, &full).unwrap().unwrap();
    assert!(f.iter().all(|&v| v > 0.7 && v < 0.8), "{f:?}");
    let mut loose = Particles::default();
    fill(&mut loose, 0.0, x0, 2e-3);
    fill(&mut loose, x0, x1, 1e-3);
    let e = bending::check_graded(&s, &loose).unwrap_err();
    assert!(
        e.starts_with(bending::REJECTED) && e.contains("right"),
        "{e}"
    );
    assert!(bending::check_graded(&small_scene(), &loose)
        .unwrap()
        .is_none());
}

/// A hinged support rests on a disk held by two bonds or more. This graded beam's surface disk
/// nearest its right support hangs by one bond: chosen, it let the beam swing about it and the
/// beam carried no load (K_IC 0.13 MPa√m, kinetic energy 0.8 of the elastic before the "peak").
/// The studies' hinge (`Beam::hinge`) is a disk held by `HINGE_MIN_BONDS` (3) bonds or more.
#[test]
fn a_hinged_support_is_a_disk_held_by_three_bonds_or_more() {
    use dembond::laws::LawKind;
    let opts = StudyOptions {
        graded: Some(0.5),
        quiet: true,
        ..StudyOptions::default()
    };
    let mut s = paper::size_dependency_beam(&opts, LawKind::ExponentialSoftening, 0.1, 0.75e-3, 20);
    s.specimen.hinge();
    let beam = bending::build(&s, &mut |_: &str| {}).unwrap();
    let bonds = &beam.model.bonds;
    assert_eq!(beam.supports.len(), 2);
    for &q in &beam.supports {
        let held = bonds
            .i
            .iter()
            .zip(&bonds.j)
            .filter(|(&i, &j)| i as usize == q || j as usize == q)
            .count();
        assert!(
            held >= bending::HINGE_MIN_BONDS as usize,
            "support particle {q} held by {held} bond(s)"
        );
    }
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
