//! Specimen generation after Potyondy & Cundall (2004), in 2D:
//! 1. place disks at half their radii, at random without overlap, in a rectangular vessel;
//! 2. expand them to the radii that give the target porosity, and cycle to equilibrium;
//! 3. shrink all radii uniformly until the isotropic stress is the small locked-in stress;
//! 4. remove floaters (fewer than three contacts);
//! 5. install a bond at every contact.
//!
//! The generation uses its own frictionless linear contacts and rigid walls, not the bond laws.
//! A seeded ChaCha RNG makes the same seed give the same specimen on every machine.

use crate::model::Particles;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

/// A uniform grid of cells for neighbour search in linear time.
pub struct Grid {
    cell: f64,
    nx: usize,
    ny: usize,
    heads: Vec<u32>,
    next: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Grid {
    /// A grid over `[0, size]` with cells of at least `cell` (m).
    pub fn new(size: [f64; 2], cell: f64) -> Self {
        let nx = ((size[0] / cell).floor() as usize).max(1);
        let ny = ((size[1] / cell).floor() as usize).max(1);
        Grid {
            cell: size[0] / nx as f64,
            nx,
            ny,
            heads: vec![NONE; nx * ny],
            next: vec![],
        }
    }

    fn index(&self, x: [f64; 2]) -> (usize, usize) {
        let cx = ((x[0] / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let cy = ((x[1] / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }

    /// Bin the points.
    pub fn fill(&mut self, x: &[[f64; 2]]) {
        self.heads.iter_mut().for_each(|h| *h = NONE);
        self.next.clear();
        self.next.resize(x.len(), NONE);
        for (q, p) in x.iter().enumerate() {
            let (cx, cy) = self.index(*p);
            let c = cy * self.nx + cx;
            self.next[q] = self.heads[c];
            self.heads[c] = q as u32;
        }
    }

    /// Call `f(a, b)` once for every pair in the same or adjacent cells (a < b not guaranteed).
    pub fn pairs(&self, mut f: impl FnMut(usize, usize)) {
        for cy in 0..self.ny {
            for cx in 0..self.nx {
                let mut a = self.heads[cy * self.nx + cx];
                while a != NONE {
                    // same cell: later entries only
                    let mut b = self.next[a as usize];
                    while b != NONE {
                        f(a as usize, b as usize);
                        b = self.next[b as usize];
                    }
                    // half of the neighbouring cells
                    for (ox, oy) in [(1i64, 0i64), (-1, 1), (0, 1), (1, 1)] {
                        let (x, y) = (cx as i64 + ox, cy as i64 + oy);
                        if x < 0 || y < 0 || x >= self.nx as i64 || y >= self.ny as i64 {
                            continue;
                        }
                        let mut b = self.heads[y as usize * self.nx + x as usize];
                        while b != NONE {
                            f(a as usize, b as usize);
                            b = self.next[b as usize];
                        }
                    }
                    a = self.next[a as usize];
                }
            }
        }
    }

    /// Call `f(b)` for every point in the cells around `x`.
    pub fn near(&self, x: [f64; 2], mut f: impl FnMut(usize)) {
        let (cx, cy) = self.index(x);
        for y in cy.saturating_sub(1)..(cy + 2).min(self.ny) {
            for xx in cx.saturating_sub(1)..(cx + 2).min(self.nx) {
                let mut b = self.heads[y * self.nx + xx];
                while b != NONE {
                    f(b as usize);
                    b = self.next[b as usize];
                }
            }
        }
    }
}

/// Contact pairs with overlap ≥ `-gap` (m) between particles of `p`.
pub fn contacts(p: &Particles, grid: &mut Grid, gap: f64) -> Vec<(usize, usize)> {
    grid.fill(&p.x);
    let mut out = Vec::new();
    grid.pairs(|a, b| {
        let [dx, dy] = [p.x[b][0] - p.x[a][0], p.x[b][1] - p.x[a][1]];
        let reach = p.r[a] + p.r[b] + gap;
        if dx * dx + dy * dy <= reach * reach {
            out.push((a.min(b), a.max(b)));
        }
    });
    out.sort_unstable();
    out
}

/// The surface particles of a rough boundary: for slices of width `slice` along the other axis
/// within `[lo, hi]`, the particle whose edge is outermost in direction `dir` along `axis`.
pub fn surface(p: &Particles, axis: usize, dir: f64, lo: f64, hi: f64, slice: f64) -> Vec<usize> {
    let other = 1 - axis;
    let n = (((hi - lo) / slice).ceil() as usize).max(1);
    let mut best: Vec<Option<usize>> = vec![None; n];
    let edge = |q: usize| dir * p.x[q][axis] + p.r[q];
    for q in 0..p.len() {
        let u = (p.x[q][other] - lo) / (hi - lo);
        if !(0.0..1.0).contains(&u) {
            continue;
        }
        let k = ((u * n as f64) as usize).min(n - 1);
        if best[k].is_none_or(|b| edge(q) > edge(b)) {
            best[k] = Some(q);
        }
    }
    let mut v: Vec<usize> = best.into_iter().flatten().collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// The generation state.
struct Vessel<'a> {
    spec: &'a PackingSpec,
    p: Particles,
    grid: Grid,
    dt: f64,
    /// Verlet list: the pairs within reach plus `skin` when it was built.
    pairs: Vec<[u32; 2]>,
    /// Positions and radii when the list was built.
    x_ref: Vec<[f64; 2]>,
    r_ref: Vec<f64>,
    skin: f64,
    /// The first `fixed` particles are a fixed core (see [`generate_around`]): they neither move
    /// nor change size, and pairs between two of them are left out.
    fixed: usize,
    /// Area of the region the free particles fill (m²), for the isotropic stress.
    area: f64,
}

impl Vessel<'_> {
    /// Rebuild the Verlet list if a particle moved or grew by more than half the skin since the
    /// last build (then no pair can have come into contact unseen).
    fn update_pairs(&mut self) {
        let p = &self.p;
        let fresh = self.x_ref.len() == p.len()
            && (0..p.len()).all(|q| {
                let [dx, dy] = [p.x[q][0] - self.x_ref[q][0], p.x[q][1] - self.x_ref[q][1]];
                (dx * dx + dy * dy).sqrt() + (p.r[q] - self.r_ref[q]).max(0.0) < 0.5 * self.skin
            });
        if fresh {
            return;
        }
        let fixed = self.fixed;
        self.pairs = contacts(p, &mut self.grid, self.skin)
            .into_iter()
            .filter(|&(_, b)| b >= fixed)
            .map(|(a, b)| [a as u32, b as u32])
            .collect();
        self.x_ref = p.x.clone();
        self.r_ref = p.r.clone();
    }

    /// Frictionless linear contact forces between disks and with the walls.
    fn forces(&mut self) {
        self.update_pairs();
        let p = &mut self.p;
        p.force.iter_mut().for_each(|f| *f = [0.0; 2]);
        let k = self.spec.stiffness;
        let (x, r, force) = (&p.x, &p.r, &mut p.force);
        for &[a, b] in &self.pairs {
            let (a, b) = (a as usize, b as usize);
            let [dx, dy] = [x[b][0] - x[a][0], x[b][1] - x[a][1]];
            let d2 = dx * dx + dy * dy;
            let reach = r[a] + r[b];
            if d2 < reach * reach && d2 > 0.0 {
                let d = d2.sqrt();
                let f = k * (reach - d) / d;
                force[b][0] += f * dx;
                force[b][1] += f * dy;
                force[a][0] -= f * dx;
                force[a][1] -= f * dy;
            }
        }
        let [w, h] = self.spec.size;
        for q in self.fixed..p.len() {
            let (x, r) = (p.x[q], p.r[q]);
            p.force[q][0] += k * ((r - x[0]).max(0.0) - (x[0] + r - w).max(0.0));
            p.force[q][1] += k * ((r - x[1]).max(0.0) - (x[1] + r - h).max(0.0));
        }
    }

    /// `n` damped cycles (local damping 0.7); returns the mean unbalanced force ratio.
    fn cycle(&mut self, n: usize) -> f64 {
        let mut ratio = 0.0;
        for _ in 0..n {
            self.forces();
            let p = &mut self.p;
            for q in self.fixed..p.len() {
                for d in 0..2 {
                    let (f, v) = (p.force[q][d], p.v[q][d]);
                    let fd = -0.7 * f.abs() * v.signum() * (v != 0.0) as u8 as f64;
                    p.v[q][d] = v + (f + fd) / p.mass[q] * self.dt;
                    p.x[q][d] += p.v[q][d] * self.dt;
                }
            }
        }
        let contacts = self.free_contacts();
        let p = &self.p;
        let unbalanced: f64 = p.force[self.fixed..].iter().map(|f| f[0].hypot(f[1])).sum();
        let (mut contact_sum, mut count) = (0.0, 0usize);
        for (a, b) in contacts {
            let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
            contact_sum += self.spec.stiffness * (p.r[a] + p.r[b] - d);
            count += 1;
        }
        if count > 0 && contact_sum > 0.0 {
            ratio = (unbalanced / (p.len() - self.fixed) as f64) / (contact_sum / count as f64);
        }
        ratio
    }

    /// The contacts that involve a free particle.
    fn free_contacts(&mut self) -> Vec<(usize, usize)> {
        let fixed = self.fixed;
        let mut c = contacts(&self.p, &mut self.grid, 0.0);
        c.retain(|&(_, b)| b >= fixed);
        c
    }

    /// Mean isotropic stress (Pa, compression positive) of the free particles' region:
    /// (1/2A) Σ F_n d over their contacts.
    fn isotropic_stress(&mut self) -> f64 {
        let k = self.spec.stiffness;
        let mut sum = 0.0;
        for (a, b) in self.free_contacts() {
            let p = &self.p;
            let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
            sum += k * (p.r[a] + p.r[b] - d) * d;
        }
        sum / (2.0 * self.area * self.spec.thickness)
    }

    /// Sum of centre distances over the free particles' contacts (m), for the radius reduction.
    fn contact_length(&mut self) -> f64 {
        let contacts = self.free_contacts();
        let p = &self.p;
        contacts
            .iter()
            .map(|&(a, b)| (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]))
            .sum()
    }

    fn set_radius_scale(&mut self, final_r: &[f64], scale: f64) {
        let (rho, t) = (self.spec.density, self.spec.thickness);
        for (q, r0) in (self.fixed..).zip(final_r) {
            let r = r0 * scale;
            self.p.r[q] = r;
            self.p.mass[q] = rho * std::f64::consts::PI * r * r * t;
            self.p.inertia[q] = 0.5 * self.p.mass[q] * r * r;
        }
    }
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
        let v = fill(spec, p, range, area, &mut rng, &mut report, &mut progress);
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
    // Remove floaters (fewer than three contacts), once: repeating would eat into the packing,
    // since each removal takes a contact from its neighbours.
    let mut p = vessel.p;
    let mut count = vec![0u32; p.len()];
    for (a, b) in contacts(&p, &mut vessel.grid, 0.0) {
        count[a] += 1;
        count[b] += 1;
    }
    // The core stays whole: it comes from a packing with its own floaters removed.
    let keep: Vec<bool> = (0..p.len())
        .map(|q| q < core.len() || count[q] >= 3)
        .collect();
    report.floaters_removed = keep.iter().filter(|k| !**k).count();
    p.retain(&keep);
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    if !core.is_empty() {
        let cell = 2.0 * core.r.iter().copied().fold(0.0, f64::max);
        p = numbered_by_rows(&p, cell, spec.density, spec.thickness);
    }
    let solid: f64 = p.r.iter().map(|r| std::f64::consts::PI * r * r).sum();
    report.porosity = 1.0 - solid / (w * h);
    (p, report)
}

/// Fill the compartment x ∈ `range` (free area `free_area`, m²) of the vessel around the fixed
/// particles `fixed`: draw radii, place at half size, expand, reduce the locked-in stress.
/// Returns the vessel, the fixed particles first.
fn fill<'a>(
    spec: &'a PackingSpec,
    fixed: Particles,
    range: [f64; 2],
    free_area: f64,
    rng: &mut ChaCha8Rng,
    report: &mut PackingReport,
    progress: &mut impl FnMut(&str),
) -> Vessel<'a> {
    let [w, h] = spec.size;
    // Final radii: uniform in [min, max] until the solid area reaches (1 − n)·A.
    let target = (1.0 - spec.porosity) * free_area;
    let mut radii = Vec::new();
    let mut solid = 0.0;
    while solid < target {
        let r = rng.random_range(spec.radius_min..=spec.radius_max);
        solid += std::f64::consts::PI * r * r;
        radii.push(r);
    }
    // Largest first makes random placement at half size easy.
    radii.sort_by(|a, b| b.total_cmp(a));
    let fixed_r_max = fixed.r.iter().copied().fold(0.0, f64::max);
    let r_min = fixed.r.iter().copied().fold(spec.radius_min, f64::min);
    let mut fixed_grid = Grid::new(spec.size, 0.5 * spec.radius_max + fixed_r_max.max(1e-300));
    fixed_grid.fill(&fixed.x);
    let mut grid = Grid::new(spec.size, 2.0 * spec.radius_max);
    let mut placed_x: Vec<[f64; 2]> = Vec::new();
    let mut placed_r: Vec<f64> = Vec::new();
    for &r in &radii {
        let rh = 0.5 * r;
        // Clear of the vessel's walls; up to the band's edge, where the fixed disks keep clear.
        let lo = if range[0] <= 0.0 { rh } else { range[0] };
        let hi = if range[1] >= w { w - rh } else { range[1] };
        for _attempt in 0..10_000 {
            let x = [rng.random_range(lo..hi), rng.random_range(rh..h - rh)];
            let mut free = true;
            grid.near(x, |b| {
                let [dx, dy] = [placed_x[b][0] - x[0], placed_x[b][1] - x[1]];
                let reach = placed_r[b] + rh;
                if dx * dx + dy * dy < reach * reach {
                    free = false;
                }
            });
            if !fixed.is_empty() {
                fixed_grid.near(x, |b| {
                    let [dx, dy] = [fixed.x[b][0] - x[0], fixed.x[b][1] - x[1]];
                    let reach = fixed.r[b] + rh;
                    if dx * dx + dy * dy < reach * reach {
                        free = false;
                    }
                });
            }
            if free {
                placed_x.push(x);
                placed_r.push(rh);
                grid.fill(&placed_x);
                break;
            }
        }
    }
    // Number the disks row by row of grid cells, so that neighbours in space are near in memory
    // (the generation's and the model's loops then hit the cache).
    let order = row_order(&placed_x, 2.0 * spec.radius_max);
    let placed_x: Vec<[f64; 2]> = order.iter().map(|&q| placed_x[q]).collect();
    let placed_r: Vec<f64> = order.iter().map(|&q| placed_r[q]).collect();
    let n_fixed = fixed.len();
    let mut p = fixed;
    for (x, r) in placed_x.iter().zip(&placed_r) {
        p.push(*x, *r, spec.density, spec.thickness);
    }
    let final_r: Vec<f64> = placed_r.iter().map(|r| 2.0 * r).collect();
    let dt = 0.8
        * (spec.density * std::f64::consts::PI * r_min.powi(2) * spec.thickness
            / (4.0 * spec.stiffness))
            .sqrt();
    let mut vessel = Vessel {
        spec,
        p,
        grid: Grid::new(
            spec.size,
            2.0 * spec.radius_max.max(fixed_r_max) + 0.5 * r_min,
        ),
        dt,
        pairs: vec![],
        x_ref: vec![],
        r_ref: vec![],
        skin: 0.5 * r_min,
        fixed: n_fixed,
        area: free_area,
    };
    report.placed += final_r.len();
    // Expand in stages, then cycle to equilibrium.
    for stage in 1..=20 {
        vessel.set_radius_scale(&final_r, 0.5 + 0.025 * stage as f64);
        vessel.cycle(250);
        report.cycles += 250;
    }
    relax(&mut vessel, report, "relax", progress);
    let sigma_expanded = vessel.isotropic_stress();
    progress(&format!(
        "expanded to the target porosity: isotropic stress {sigma_expanded:.4e} Pa"
    ));
    // Reduce the locked-in isotropic stress by shrinking all radii uniformly, in steps that aim
    // at a quarter of the current stress at most: each step's shrink follows from the contact
    // stiffness (all overlaps shrink by 2δ), which holds well above jamming.
    let area = free_area * spec.thickness;
    let r_mean = final_r.iter().sum::<f64>() / final_r.len() as f64;
    let mut scale = 1.0;
    let mut sigma = sigma_expanded;
    for _ in 0..40 {
        if sigma <= 1.1 * spec.locked_in_stress {
            break;
        }
        // A compartment beside a fixed core comes loose more easily near jamming: smaller
        // steps there (a plain packing's generation stays as it was).
        let step = if n_fixed > 0 { 0.5 } else { 0.25 };
        let target = spec.locked_in_stress.max(step * sigma);
        let length = vessel.contact_length().max(f64::MIN_POSITIVE);
        let delta = (sigma - target) * area / (spec.stiffness * length);
        scale -= delta / r_mean;
        vessel.set_radius_scale(&final_r, scale);
        for _ in 0..20 {
            let ratio = vessel.cycle(250);
            report.cycles += 250;
            if ratio < EQUILIBRIUM_RATIO {
                break;
            }
        }
        sigma = vessel.isotropic_stress();
        progress(&format!(
            "radius scale {scale:.6}: isotropic stress {sigma:.4e} Pa"
        ));
    }
    report.isotropic_stress_pa = vessel.isotropic_stress();
    progress("reduced the locked-in stress");
    vessel
}

/// Cycle to equilibrium (at most 40 × 250 cycles).
fn relax(
    vessel: &mut Vessel,
    report: &mut PackingReport,
    what: &str,
    progress: &mut impl FnMut(&str),
) {
    let [w, h] = vessel.spec.size;
    for it in 0..40 {
        let ratio = vessel.cycle(250);
        report.cycles += 250;
        if std::env::var_os("DEMBOND_DEBUG").is_some() {
            let sig = vessel.isotropic_stress();
            let solid: f64 = vessel
                .p
                .r
                .iter()
                .map(|r| std::f64::consts::PI * r * r)
                .sum();
            let ke: f64 = vessel
                .p
                .v
                .iter()
                .zip(&vessel.p.mass)
                .map(|(v, m)| 0.5 * m * (v[0] * v[0] + v[1] * v[1]))
                .sum();
            progress(&format!(
                "{what} {it}: ratio {ratio:.3e}, sigma {sig:.3e}, porosity {:.4}, ke {ke:.3e}",
                1.0 - solid / (w * h)
            ));
        }
        if ratio < EQUILIBRIUM_RATIO {
            break;
        }
    }
}

/// The order of the points `x` row by row of cells of height `cell` (m), along x in a row.
fn row_order(x: &[[f64; 2]], cell: f64) -> Vec<usize> {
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
