//! Making the beam (section 3.3, Fig. 11): its packing (uniform, or graded with a fine band
//! around the ligament), the bonds at every contact but across the notch, the glued platen and
//! supports, and the relaxation before loading.

use super::BendingScene;
use crate::model::{Bonds, Fixity, Model, Particles};
use crate::packing::{self, PackingReport, PackingSpec};
use crate::scene;

/// The beam, ready for loading.
pub struct Beam2d {
    /// The model at the start of loading.
    pub model: Model,
    /// Generation report.
    pub packing: PackingReport,
    /// Estimated critical time step (s).
    pub critical_dt: f64,
    /// Platen particles.
    pub platen: Vec<usize>,
    /// Support particles (left, then right).
    pub supports: Vec<usize>,
    /// The two bottom particles either side of the notch mouth (left, right).
    pub mouth: [usize; 2],
    /// Bonds deleted to make the notch.
    pub notch_bonds_removed: usize,
}

/// The packing of a scene's beam (Potyondy–Cundall generation in the 4.5D × D vessel). A
/// graded scene's fine band is cut from a fine packing of a vessel a margin of four coarse
/// radii wider than the band on each side (clear of that vessel's side walls), then the coarse
/// particles fill the rest of the beam around it ([`graded_packing`]).
pub fn generate_packing(
    scene: &BendingScene,
    progress: &mut dyn FnMut(&str),
) -> (Particles, PackingReport) {
    let (Some([x0, x1]), Some(coarse)) = (scene.fine_band(), scene.coarse_packing()) else {
        return packing::generate(&packing_spec(scene, &scene.packing), progress);
    };
    let margin = 4.0 * coarse.radius_max_m;
    let (v0, v1) = ((x0 - margin).max(0.0), (x1 + margin).min(scene.length()));
    let mut fine_spec = packing_spec(scene, &scene.packing);
    fine_spec.size[0] = v1 - v0;
    let (fine, fine_report) = packing::generate(&fine_spec, &mut *progress);
    let pk = &scene.packing;
    let core = packing::band_of(
        &fine,
        [x0, x1],
        v0,
        pk.density_kg_per_m3,
        scene.bond.thickness_m,
    );
    let (p, mut report) = graded_packing(scene, &core, progress);
    report.placed += fine_report.placed;
    report.cycles += fine_report.cycles;
    report.floaters_removed += fine_report.floaters_removed;
    (p, report)
}

/// A graded scene's packing around the fine band `core` (particles with centres in
/// [`BendingScene::fine_band`], at their places in the beam): coarse particles generated
/// around it with the core fixed, then all relaxed together ([`packing::generate_around`]).
pub fn graded_packing(
    scene: &BendingScene,
    core: &Particles,
    progress: &mut dyn FnMut(&str),
) -> (Particles, PackingReport) {
    let coarse = scene.coarse_packing().expect("a graded scene");
    let spec = packing_spec(scene, &coarse);
    packing::generate_around(&spec, core, scene.fine_band(), progress)
}

fn packing_spec(scene: &BendingScene, pk: &scene::Packing) -> PackingSpec {
    PackingSpec {
        size: [scene.length(), scene.specimen.depth_m],
        radius_min: pk.radius_min_m,
        radius_max: pk.radius_max_m,
        porosity: pk.porosity,
        density: pk.density_kg_per_m3,
        thickness: scene.bond.thickness_m,
        stiffness: pk.generation_stiffness(scene.bond.kn_n_per_m),
        locked_in_stress: pk.locked_in_stress_pa,
        seed: pk.seed,
    }
}

/// A packing scaled by `factor` (positions and radii; masses follow from the density). With
/// linear contacts of a fixed stiffness the generation is scale-free (forces ∝ size, masses ∝
/// size², the locked-in stress unchanged), so this is the packing of the scaled vessel.
pub fn scale_packing(p: &Particles, factor: f64, density: f64, thickness: f64) -> Particles {
    let mut out = Particles::default();
    for (x, r) in p.x.iter().zip(&p.r) {
        out.push(
            [x[0] * factor, x[1] * factor],
            r * factor,
            density,
            thickness,
        );
    }
    out
}

/// Generate the beam: packing, bonds, notch, platen and supports, relaxation.
pub fn build(scene: &BendingScene, progress: &mut dyn FnMut(&str)) -> Result<Beam2d, String> {
    let (particles, report) = generate_packing(scene, &mut *progress);
    assemble(scene, particles, report, progress)
}

/// A graded packing's coarse parts must not have come loose: a compartment that unjams while its
/// locked-in stress is reduced loses its disks as floaters (seen: one side of a beam left empty).
/// A part below [`GRADED_MIN_SOLID_RATIO`] of the band's solid fraction rejects the specimen,
/// with the fractions in the message. A uniform packing passes (`None`); a graded one that
/// passes gives its solid fractions (left, band, right).
pub fn check_graded(scene: &BendingScene, p: &Particles) -> Result<Option<[f64; 3]>, String> {
    let Some([x0, x1]) = scene.fine_band() else {
        return Ok(None);
    };
    let (l, d) = (scene.length(), scene.specimen.depth_m);
    let mut solid = [0.0f64; 3]; // left, band, right: by the disks' centres
    for (x, r) in p.x.iter().zip(&p.r) {
        let k = if x[0] < x0 {
            0
        } else if x[0] < x1 {
            1
        } else {
            2
        };
        solid[k] += std::f64::consts::PI * r * r;
    }
    let fraction = [
        solid[0] / (x0 * d),
        solid[1] / ((x1 - x0) * d),
        solid[2] / ((l - x1) * d),
    ];
    for (side, k) in [("left", 0), ("right", 2)] {
        if fraction[k] < GRADED_MIN_SOLID_RATIO * fraction[1] {
            return Err(format!(
                "{REJECTED}: the {side} coarse part of the graded packing came loose \
                 (solid fraction {:.3} against the fine band's {:.3}); another seed gives \
                 another packing",
                fraction[k], fraction[1]
            ));
        }
    }
    Ok(Some(fraction))
}

/// How a build error that rejects a specimen (a defective packing) begins; a study leaves such a
/// specimen out and names it.
pub const REJECTED: &str = "rejected specimen";

/// Least solid fraction of a graded packing's coarse part relative to its fine band. A part that
/// came loose is left nearly empty (0.0 seen); a narrow coarse strip beside the vessel's wall is
/// legitimately less dense (0.80 of the band for a 0.3 D strip of 2 mm disks at D = 50 mm).
pub const GRADED_MIN_SOLID_RATIO: f64 = 0.5;

/// Whether the segment between the centres `xp` and `xq` crosses the mid-span plane x = `mid`
/// below the notch's tip at height `a` (m): such a pair is left unbonded, which makes the notch.
fn crosses_notch(xp: [f64; 2], xq: [f64; 2], mid: f64, a: f64) -> bool {
    // Height where the centre-to-centre segment crosses the mid-span plane.
    (xp[0] < mid) != (xq[0] < mid) && xp[1] + (mid - xp[0]) / (xq[0] - xp[0]) * (xq[1] - xp[1]) < a
}

/// Largest `graded.seam_bond_gap`: two smaller radii, beyond which a bond would span a disk.
pub const MAX_SEAM_BOND_GAP: f64 = 2.0;

/// Bond the pairs across a graded beam's band edges (one centre in the band, one outside) whose
/// gap is at least the touching tolerance and below `graded.seam_bond_gap` times the smaller
/// radius; returns how many. Each compartment beside the band is filled against it as against
/// a rough wall, so the edges are seams with fewer contacts than the packing on either side
/// (about 22 bonds cross one on a 0.1 m beam where 29–32 cross a line of the coarse part); their
/// compliance raises the stress at the notch tip for a given load, and the graded beam's peak
/// falls (README, "Graded packing"). A bond across a gap is installed stress-free, as every bond
/// is at its creation (`Geometry::overlap` is the negative gap).
pub fn bond_seam(
    scene: &BendingScene,
    particles: &Particles,
    bonds: &mut Bonds,
) -> Result<usize, String> {
    let (Some([x0, x1]), Some(g)) = (
        scene.fine_band(),
        scene.graded.as_ref().and_then(|g| g.seam_bond_gap),
    ) else {
        return Ok(0);
    };
    let touching = crate::tension::BOND_GAP_FRACTION * scene.packing.radius_min_m;
    let r_max = particles.r.iter().copied().fold(0.0, f64::max);
    let inside = |x: f64| (x0..x1).contains(&x);
    let (mid, a) = (0.5 * scene.length(), scene.notch());
    // Cells as wide as the farthest pair looked at, so that the neighbour search sees it.
    let reach = (2.0 + g) * r_max;
    let mut grid = packing::Grid::new([scene.length(), scene.specimen.depth_m], reach);
    let mut added = 0;
    for (p, q) in packing::contacts(particles, &mut grid, g * r_max) {
        let (xp, xq) = (particles.x[p], particles.x[q]);
        let gap = (xq[0] - xp[0]).hypot(xq[1] - xp[1]) - particles.r[p] - particles.r[q];
        let smaller = particles.r[p].min(particles.r[q]);
        // Never across the notch (a band narrower than a few disks).
        let notch = crosses_notch(xp, xq, mid, a);
        if inside(xp[0]) != inside(xq[0]) && gap >= touching && gap < g * smaller && !notch {
            bonds
                .add(particles, p, q, scene.bond.thickness_m)
                .map_err(|e| format!("seam bond {p}-{q}: {e}"))?;
            added += 1;
        }
    }
    Ok(added)
}
/// Make the beam from a packing of the scene's vessel: bonds, notch, platen and supports,
/// relaxation. A graded packing whose coarse part came loose is rejected ([`check_graded`]).
pub fn assemble(
    scene: &BendingScene,
    particles: Particles,
    report: PackingReport,
    progress: &mut dyn FnMut(&str),
) -> Result<Beam2d, String> {
    if let Some(f) = check_graded(scene, &particles)? {
        progress(&format!(
            "graded packing: solid fractions {:.3} / {:.3} / {:.3} (left, band, right)",
            f[0], f[1], f[2]
        ));
    }
    let (bonds, removed) = bond_beam(scene, &particles, progress)?;
    let mut model = Model::new(particles, bonds, 1.0, scene.integration.damping);
    let critical_dt = model.critical_timestep();
    model.dt = scene.integration.timestep_safety * critical_dt;
    for _ in 0..3000 {
        model.cycle().map_err(|e| e.to_string())?;
    }
    let bond_count = bonds_per_particle(&model);
    let (platen, supports) = load_points(scene, &model.particles, &bond_count)?;
    let p = &mut model.particles;
    for &q in platen.iter().chain(&supports) {
        p.fixity[q] = Fixity::DrivenY;
    }
    let mouth = notch_mouth(scene, p, &bond_count)?;
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    p.omega.iter_mut().for_each(|w| *w = 0.0);
    model.reset_accounting();
    Ok(Beam2d {
        model,
        packing: report,
        critical_dt,
        platen,
        supports,
        mouth,
        notch_bonds_removed: removed,
    })
}

/// A bond at every contact of the packing but those across the notch, and the seam bonds of a
/// graded beam ([`bond_seam`]); returns the bonds and how many contacts the notch took.
fn bond_beam(
    scene: &BendingScene,
    particles: &Particles,
    progress: &mut dyn FnMut(&str),
) -> Result<(Bonds, usize), String> {
    let spec = packing_spec(scene, &scene.packing);
    let params = scene.law_params().map_err(|e| e.to_string())?;
    let mut bonds = Bonds::new(params);
    let mut grid = packing::Grid::new(spec.size, 2.0 * scene.radius_max());
    let (mid, a) = (0.5 * scene.length(), scene.notch());
    let mut removed = 0;
    for (p, q) in packing::contacts(
        particles,
        &mut grid,
        crate::tension::BOND_GAP_FRACTION * spec.radius_min,
    ) {
        if crosses_notch(particles.x[p], particles.x[q], mid, a) {
            removed += 1;
            continue;
        }
        bonds
            .add(particles, p, q, scene.bond.thickness_m)
            .map_err(|e| format!("bond {p}-{q}: {e}"))?;
    }
    let seam = bond_seam(scene, particles, &mut bonds)?;
    if seam > 0 {
        progress(&format!(
            "{seam} bonds across the fine band's edges (graded.seam_bond_gap)"
        ));
    }
    progress(&format!(
        "{} particles, {} bonds ({} removed for the notch)",
        particles.len(),
        bonds.len(),
        removed
    ));
    Ok((bonds, removed))
}

/// How many bonds hold each particle.
fn bonds_per_particle(model: &Model) -> Vec<u32> {
    let mut bond_count = vec![0u32; model.particles.len()];
    for (&i, &j) in model.bonds.i.iter().zip(&model.bonds.j) {
        bond_count[i as usize] += 1;
        bond_count[j as usize] += 1;
    }
    bond_count
}

/// The platen particles over mid-span on top, and the support particles at mid ± span/2 below
/// (left, then right): the surface particles of each window (the surface of a disk packing is
/// rough; a punch is glued to all of them), or for hinged supports the one particle of each
/// window nearest its point among those held by `hinge_min_bonds` bonds or more
/// ([`HINGE_MIN_BONDS`](super::HINGE_MIN_BONDS) in the paper's studies).
fn load_points(
    scene: &BendingScene,
    p: &Particles,
    bond_count: &[u32],
) -> Result<(Vec<usize>, Vec<usize>), String> {
    let d = scene.specimen.depth_m;
    let mid = 0.5 * scene.length();
    let glued = |centre: f64, upper: bool| {
        let dir = if upper { 1.0 } else { -1.0 };
        let (r_min, r_max) = scene.radii_at(centre);
        let half_w = (0.5 * scene.specimen.platen_width_over_depth * d).max(2.0 * r_max);
        packing::surface(p, 1, dir, centre - half_w, centre + half_w, r_min)
    };
    let span = scene.specimen.span_over_depth * d;
    let platen = glued(mid, true);
    let min_bonds = scene.specimen.hinge_min_bonds.unwrap_or(2);
    let support = |centre: f64| {
        let window = glued(centre, false);
        match scene.specimen.supports.as_deref() {
            Some("hinge") => window
                .into_iter()
                .filter(|&q| bond_count[q] >= min_bonds)
                .min_by(|&u, &v| {
                    (p.x[u][0] - centre)
                        .abs()
                        .total_cmp(&(p.x[v][0] - centre).abs())
                })
                .into_iter()
                .collect(),
            _ => window,
        }
    };
    let mut supports = support(mid - 0.5 * span);
    supports.extend(support(mid + 0.5 * span));
    let hinged = scene.specimen.supports.as_deref() == Some("hinge");
    if platen.len() < 2 || supports.len() < if hinged { 2 } else { 4 } {
        return Err(format!(
            "platen or supports too narrow for the particles: {} platen and {} support \
             particles (raise specimen.platen_width_over_depth)",
            platen.len(),
            supports.len()
        ));
    }
    Ok((platen, supports))
}

/// The notch mouth: the bottom-layer particles nearest the mid-span plane on each side (left,
/// right), among those held by three bonds or more (the notch leaves some face particles hanging
/// by one); by two where a side has none with three (the bottom row of a graded packing's coarse
/// part, against the vessel's flat wall, is often held by two).
fn notch_mouth(
    scene: &BendingScene,
    p: &Particles,
    bond_count: &[u32],
) -> Result<[usize; 2], String> {
    let mid = 0.5 * scene.length();
    let bottom = (0..p.len())
        .map(|q| p.x[q][1] - p.r[q])
        .fold(f64::INFINITY, f64::min);
    let r_max = scene.packing.radius_max_m;
    let bottom_layer =
        |q: usize, bonds: u32| p.x[q][1] - p.r[q] < bottom + 2.0 * r_max && bond_count[q] >= bonds;
    let nearest = |left: bool| {
        [3, 2].into_iter().find_map(|bonds| {
            (0..p.len())
                .filter(|&q| bottom_layer(q, bonds) && (p.x[q][0] < mid) == left)
                .min_by(|&u, &v| (p.x[u][0] - mid).abs().total_cmp(&(p.x[v][0] - mid).abs()))
        })
    };
    match (nearest(true), nearest(false)) {
        (Some(u), Some(v)) => Ok([u, v]),
        _ => Err("no particles beside the notch mouth".into()),
    }
}
