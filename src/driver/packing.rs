//! Specimen generation after Potyondy & Cundall (2004), in 2D:
//! 1. place disks at half their radii, at random without overlap, in a rectangular vessel;
//! 2. expand them to the radii that give the target porosity, and cycle to equilibrium;
//! 3. shrink all radii uniformly until the isotropic stress is the small locked-in stress;
//! 4. remove floaters (fewer than three contacts);
//! 5. install a bond at every contact.
//!
//! The generation uses its own frictionless linear contacts and rigid walls, not the bond laws.
//! A seeded ChaCha RNG makes the same seed give the same specimen on every machine.

use super::model::Particles;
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
        self.pairs = contacts(p, &mut self.grid, self.skin)
            .into_iter()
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
        for q in 0..p.len() {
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
            for q in 0..p.len() {
                for d in 0..2 {
                    let (f, v) = (p.force[q][d], p.v[q][d]);
                    let fd = -0.7 * f.abs() * v.signum() * (v != 0.0) as u8 as f64;
                    p.v[q][d] = v + (f + fd) / p.mass[q] * self.dt;
                    p.x[q][d] += p.v[q][d] * self.dt;
                }
            }
        }
        let p = &self.p;
        let unbalanced: f64 = p.force.iter().map(|f| f[0].hypot(f[1])).sum();
        let (mut contact_sum, mut count) = (0.0, 0usize);
        for (a, b) in contacts(p, &mut self.grid, 0.0) {
            let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
            contact_sum += self.spec.stiffness * (p.r[a] + p.r[b] - d);
            count += 1;
        }
        if count > 0 && contact_sum > 0.0 {
            ratio = (unbalanced / p.len() as f64) / (contact_sum / count as f64);
        }
        ratio
    }

    /// Mean isotropic stress (Pa, compression positive): (1/2A) Σ F_n d over contacts and walls.
    fn isotropic_stress(&mut self) -> f64 {
        let p = &self.p;
        let k = self.spec.stiffness;
        let mut sum = 0.0;
        for (a, b) in contacts(p, &mut self.grid, 0.0) {
            let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
            sum += k * (p.r[a] + p.r[b] - d) * d;
        }
        let area = self.spec.size[0] * self.spec.size[1] * self.spec.thickness;
        sum / (2.0 * area)
    }

    /// Sum of centre distances over contacts (m), for the radius reduction.
    fn contact_length(&mut self) -> f64 {
        let p = &self.p;
        contacts(p, &mut self.grid, 0.0)
            .iter()
            .map(|&(a, b)| (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]))
            .sum()
    }

    fn set_radius_scale(&mut self, final_r: &[f64], scale: f64) {
        let (rho, t) = (self.spec.density, self.spec.thickness);
        for (q, r0) in final_r.iter().enumerate() {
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
pub fn generate(spec: &PackingSpec, mut progress: impl FnMut(&str)) -> (Particles, PackingReport) {
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let [w, h] = spec.size;
    // Final radii: uniform in [min, max] until the solid area reaches (1 − n)·A.
    let target = (1.0 - spec.porosity) * w * h;
    let mut radii = Vec::new();
    let mut solid = 0.0;
    while solid < target {
        let r = rng.random_range(spec.radius_min..=spec.radius_max);
        solid += std::f64::consts::PI * r * r;
        radii.push(r);
    }
    // Largest first makes random placement at half size easy.
    radii.sort_by(|a, b| b.total_cmp(a));
    let mut p = Particles::default();
    let mut grid = Grid::new(spec.size, 2.0 * spec.radius_max);
    let mut placed_x: Vec<[f64; 2]> = Vec::new();
    let mut placed_r: Vec<f64> = Vec::new();
    for &r in &radii {
        let rh = 0.5 * r;
        for _attempt in 0..10_000 {
            let x = [rng.random_range(rh..w - rh), rng.random_range(rh..h - rh)];
            let mut free = true;
            grid.near(x, |b| {
                let [dx, dy] = [placed_x[b][0] - x[0], placed_x[b][1] - x[1]];
                let reach = placed_r[b] + rh;
                if dx * dx + dy * dy < reach * reach {
                    free = false;
                }
            });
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
    let cell = 2.0 * spec.radius_max;
    let mut order: Vec<usize> = (0..placed_x.len()).collect();
    let key = |q: usize| {
        let x = placed_x[q];
        ((x[1] / cell).floor() as i64, x[0])
    };
    order.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    let placed_x: Vec<[f64; 2]> = order.iter().map(|&q| placed_x[q]).collect();
    let placed_r: Vec<f64> = order.iter().map(|&q| placed_r[q]).collect();
    for (x, r) in placed_x.iter().zip(&placed_r) {
        p.push(*x, *r, spec.density, spec.thickness);
    }
    let final_r: Vec<f64> = placed_r.iter().map(|r| 2.0 * r).collect();
    let dt = 0.8
        * (spec.density * std::f64::consts::PI * spec.radius_min.powi(2) * spec.thickness
            / (4.0 * spec.stiffness))
            .sqrt();
    let mut vessel = Vessel {
        spec,
        p,
        grid: Grid::new(spec.size, 2.0 * spec.radius_max + 0.5 * spec.radius_min),
        dt,
        pairs: vec![],
        x_ref: vec![],
        r_ref: vec![],
        skin: 0.5 * spec.radius_min,
    };
    let mut report = PackingReport {
        placed: final_r.len(),
        ..Default::default()
    };
    // Expand in stages, then cycle to equilibrium.
    for stage in 1..=20 {
        vessel.set_radius_scale(&final_r, 0.5 + 0.025 * stage as f64);
        vessel.cycle(250);
        report.cycles += 250;
    }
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
                "relax {it}: ratio {ratio:.3e}, sigma {sig:.3e}, porosity {:.4}, ke {ke:.3e}",
                1.0 - solid / (w * h)
            ));
        }
        if ratio < EQUILIBRIUM_RATIO {
            break;
        }
    }
    let sigma_expanded = vessel.isotropic_stress();
    progress(&format!(
        "expanded to the target porosity: isotropic stress {sigma_expanded:.4e} Pa"
    ));
    // Reduce the locked-in isotropic stress by shrinking all radii uniformly, in steps that aim
    // at a quarter of the current stress at most: each step's shrink follows from the contact
    // stiffness (all overlaps shrink by 2δ), which holds well above jamming.
    let area = w * h * spec.thickness;
    let r_mean = final_r.iter().sum::<f64>() / final_r.len() as f64;
    let mut scale = 1.0;
    let mut sigma = sigma_expanded;
    for _ in 0..40 {
        if sigma <= 1.1 * spec.locked_in_stress {
            break;
        }
        let target = spec.locked_in_stress.max(0.25 * sigma);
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
    // Remove floaters (fewer than three contacts), once: repeating would eat into the packing,
    // since each removal takes a contact from its neighbours.
    let mut p = vessel.p;
    let mut count = vec![0u32; p.len()];
    for (a, b) in contacts(&p, &mut vessel.grid, 0.0) {
        count[a] += 1;
        count[b] += 1;
    }
    let keep: Vec<bool> = count.iter().map(|&c| c >= 3).collect();
    report.floaters_removed = keep.iter().filter(|k| !**k).count();
    p.retain(&keep);
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    let solid: f64 = p.r.iter().map(|r| std::f64::consts::PI * r * r).sum();
    report.porosity = 1.0 - solid / (w * h);
    (p, report)
}
