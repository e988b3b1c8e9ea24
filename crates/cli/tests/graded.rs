//! Graded beams (issue 6): fine disks in a band around the ligament, coarse ones elsewhere; the
//! scene's checks, the seams' bonds, the packing's fine band and coarse part, the size
//! dependency's graded beams, and the supports of a graded beam.

mod common;

use dembond::laws::LawKind;
use dembond_cli::paper::{self, StudyOptions};
use dembond_engine::bending::{self, BendingScene};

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
