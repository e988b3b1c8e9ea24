//! Specimen generation after Potyondy & Cundall (2004), in 2D:
//! 1. place disks at half their radii, at random without overlap, in a rectangular vessel;
//! 2. expand them to the radii that give the target porosity, and cycle to equilibrium;
//! 3. shrink all radii uniformly until the isotropic stress is the small locked-in stress;
//! 4. remove floaters (fewer than three contacts);
//! 5. install a bond at every contact.
//!
//! The generation uses its own frictionless linear contacts and rigid walls, not the bond laws.
//! A seeded ChaCha RNG makes the same seed give the same specimen on every machine.
//!
//! This file holds what to generate and the passes over the vessel's compartments; `vessel.rs`
//! the generation state and one compartment's fill (steps 1–3), `grid.rs` the neighbour search.

use crate::model::Particles;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

mod grid;
mod vessel;

pub use grid::*;

/// Mean unbalanced force over mean contact force under which the vessel counts as in equilibrium.
pub const EQUILIBRIUM_RATIO: f64 = 5e-3;

/// What to generate.
#[derive(Clone, Debug)]
pub struct PackingSpec {
    /// Vessel size (m): x from 0 to `size[0]`, y from 0 to `size[1]`.
    pub size: [f64; 2],
    /// Radius range (m).
    pub radius_min: f64,
    /// Radius range (m).
    pub radius_max: f64,
    /// Target 2D porosity.
    pub porosity: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Thickness (m).
    pub thickness: f64,
    /// Contact stiffness during generation (N/m).
    pub stiffness: f64,
    /// Isotropic stress to leave locked in (Pa).
    pub locked_in_stress: f64,
    /// RNG seed.
    pub seed: u64,
}

/// Report of the generation.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PackingReport {
    /// Particles placed.
    pub placed: usize,
    /// Floaters removed.
    pub floaters_removed: usize,
    /// Isotropic stress after the reduction (Pa).
    pub isotropic_stress_pa: f64,
    /// Final 2D porosity.
    pub porosity: f64,
    /// Cycles run.
    pub cycles: usize,
}

/// Generate a dense packing in the vessel; returns the particles at rest and a report.
pub fn generate(spec: &PackingSpec, progress: impl FnMut(&str)) -> (Particles, PackingReport) {
    generate_around(spec, &Particles::default(), None, progress)
}

/// Area (m²) of the part of a disk of radius `r` beyond a line at distance `d` ≥ 0 from its
/// centre (a circular segment).
fn segment_area(r: f64, d: f64) -> f64 {
    if d >= r {
        return 0.0;
    }
    r * r * (d / r).acos() - d * (r * r - d * d).sqrt()
}

/// The particles of `p` whose centres lie within x ∈ `band`, shifted by `dx` along x.
pub fn band_of(p: &Particles, band: [f64; 2], dx: f64, density: f64, thickness: f64) -> Particles {
    let mut out = Particles::default();
    for (x, r) in p.x.iter().zip(&p.r) {
        if (band[0]..band[1]).contains(&(x[0] + dx)) {
            out.push([x[0] + dx, x[1]], *r, density, thickness);
        }
    }
    out
}

/// Generate a dense packing of `spec`'s radii in the vessel around a fixed `core` of particles
/// whose centres lie in the band x ∈ `band` (the core is empty and `band` `None` for a plain
/// packing). The band splits the vessel into two compartments, filled one after the other:
/// the new particles are placed in the compartment, expanded and brought to the locked-in
/// stress with everything else held fixed (the core acts as a rough wall). Each compartment gets
/// its own solid content and radius reduction: with a few hundred particles a side, the random
/// solid content differs by several per cent between the sides, and one reduction for both left
/// one side unjammed. Then floaters are removed and the particles are numbered row by row.
///
/// This makes a graded packing: the fine core where the crack runs, coarse particles around it
/// (a radius field that is piecewise constant, made in passes: a single generation with both
/// sizes left the coarse region unjammed, the fine particles taking more than their share of the
/// solid during the expansion).
pub fn generate_around(
    spec: &PackingSpec,
    core: &Particles,
    band: Option<[f64; 2]>,
    mut progress: impl FnMut(&str),
) -> (Particles, PackingReport) {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let [w, h] = spec.size;
    // The compartments and the area each leaves free: less the core's disks where they reach
    // out of the band.
    let regions: Vec<([f64; 2], f64)> = match band {
        None => vec![([0.0, w], w * h)],
        Some([x0, x1]) => {
            let beyond = |line: f64, sign: f64| -> f64 {
                core.x
                    .iter()
                    .zip(&core.r)
                    .map(|(x, r)| segment_area(*r, sign * (x[0] - line)))
                    .sum()
            };
            vec![
                ([0.0, x0], x0 * h - beyond(x0, 1.0)),
                ([x1, w], (w - x1) * h - beyond(x1, -1.0)),
            ]
        }
    };
    let mut report = PackingReport::default();
    let mut p = core.clone();
    let mut vessel = None;
    for (range, area) in regions {
        let v = vessel::fill(spec, p, range, area, &mut rng, &mut report, &mut progress);
        p = v.p.clone();
        vessel = Some(v);
    }
    // No joint relaxation: the packing is only just jammed (overlaps of about 1e-5 R at the
    // locked-in stress), and relaxing the unbalanced forces where core and fill meet let the
    // whole packing rearrange and unjam (the isotropic stress fell from 1e5 to 10 Pa in 2,000
    // cycles). The bonds hold the interface; the beam's own relaxation settles it. (Tried again
    // with every disk free and the radii servoed to the locked-in stress: the frictionless packing
    // kept flowing, unbalanced ratio 4e-2 after 15,000 cycles, and the interface opened, the bonds
    // across it falling from 22 to 7–15 on a 0.1 m beam.)
    let mut vessel = vessel.expect("one region at least");
    let mut p = vessel.p;
    report.floaters_removed = remove_floaters(&mut p, &mut vessel.grid, core.len());
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    if !core.is_empty() {
        let cell = 2.0 * core.r.iter().copied().fold(0.0, f64::max);
        p = numbered_by_rows(&p, cell, spec.density, spec.thickness);
    }
    let solid: f64 = p.r.iter().map(|r| std::f64::consts::PI * r * r).sum();
    report.porosity = 1.0 - solid / (w * h);
    (p, report)
}

/// Remove the floaters of `p` (fewer than three contacts), once: repeating would eat into the
/// packing, since each removal takes a contact from its neighbours. The first `core` particles
/// stay: a core comes from a packing with its own floaters removed. Returns how many went.
fn remove_floaters(p: &mut Particles, grid: &mut Grid, core: usize) -> usize {
    let mut count = vec![0u32; p.len()];
    for (a, b) in contacts(p, grid, 0.0) {
        count[a] += 1;
        count[b] += 1;
    }
    let keep: Vec<bool> = (0..p.len()).map(|q| q < core || count[q] >= 3).collect();
    p.retain(&keep);
    keep.iter().filter(|k| !**k).count()
}

/// The order of the points `x` row by row of cells of height `cell` (m), along x in a row.
pub(super) fn row_order(x: &[[f64; 2]], cell: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    let key = |q: usize| ((x[q][1] / cell).floor() as i64, x[q][0]);
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    order
}

/// The particles at rest, numbered row by row of cells of height `cell` (m).
fn numbered_by_rows(p: &Particles, cell: f64, density: f64, thickness: f64) -> Particles {
    let mut out = Particles::default();
    for q in row_order(&p.x, cell) {
        out.push(p.x[q], p.r[q], density, thickness);
    }
    out
}
