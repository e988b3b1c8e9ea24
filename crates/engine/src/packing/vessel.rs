//! One compartment of the generation (Potyondy & Cundall (2004), steps 1–3): the radii drawn,
//! the disks placed at half size, expanded to the target porosity with frictionless linear
//! contacts and rigid walls, then shrunk uniformly until the isotropic stress is the small
//! locked-in one. Particles already there (a fixed core) stay put and act as a rough wall.

use super::{contacts, row_order, Grid, PackingReport, PackingSpec, EQUILIBRIUM_RATIO};
use crate::model::Particles;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The generation state.
pub(super) struct Vessel<'a> {
    spec: &'a PackingSpec,
    pub(super) p: Particles,
    pub(super) grid: Grid,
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

/// Fill the compartment x ∈ `range` (free area `free_area`, m²) of the vessel around the fixed
/// particles `fixed`: draw radii, place at half size, expand, reduce the locked-in stress.
/// Returns the vessel, the fixed particles first.
pub(super) fn fill<'a>(
    spec: &'a PackingSpec,
    fixed: Particles,
    range: [f64; 2],
    free_area: f64,
    rng: &mut ChaCha8Rng,
    report: &mut PackingReport,
    progress: &mut impl FnMut(&str),
) -> Vessel<'a> {
    let radii = draw_radii(spec, free_area, rng);
    let (placed_x, placed_r) = place(spec, &fixed, &radii, range, rng);
    let fixed_r_max = fixed.r.iter().copied().fold(0.0, f64::max);
    let r_min = fixed.r.iter().copied().fold(spec.radius_min, f64::min);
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
    reduce_locked_in_stress(&mut vessel, &final_r, report, progress);
    vessel
}

/// The final radii: uniform in [min, max] until the solid area reaches (1 − n)·A, largest
/// first (which makes random placement at half size easy).
fn draw_radii(spec: &PackingSpec, free_area: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let target = (1.0 - spec.porosity) * free_area;
    let mut radii = Vec::new();
    let mut solid = 0.0;
    while solid < target {
        let r = rng.random_range(spec.radius_min..=spec.radius_max);
        solid += std::f64::consts::PI * r * r;
        radii.push(r);
    }
    radii.sort_by(|a, b| b.total_cmp(a));
    radii
}

/// Place a disk of half of each radius at random in the compartment x ∈ `range`, clear of the
/// others and of the `fixed` particles (at most 10,000 tries each). Returns their centres and
/// half radii, numbered row by row of grid cells, so that neighbours in space are near in memory
/// (the generation's and the model's loops then hit the cache).
fn place(
    spec: &PackingSpec,
    fixed: &Particles,
    radii: &[f64],
    range: [f64; 2],
    rng: &mut ChaCha8Rng,
) -> (Vec<[f64; 2]>, Vec<f64>) {
    let [w, h] = spec.size;
    let fixed_r_max = fixed.r.iter().copied().fold(0.0, f64::max);
    let mut fixed_grid = Grid::new(spec.size, 0.5 * spec.radius_max + fixed_r_max.max(1e-300));
    fixed_grid.fill(&fixed.x);
    let mut grid = Grid::new(spec.size, 2.0 * spec.radius_max);
    let mut placed_x: Vec<[f64; 2]> = Vec::new();
    let mut placed_r: Vec<f64> = Vec::new();
    for &r in radii {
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
    let order = row_order(&placed_x, 2.0 * spec.radius_max);
    (
        order.iter().map(|&q| placed_x[q]).collect(),
        order.iter().map(|&q| placed_r[q]).collect(),
    )
}

/// Reduce the locked-in isotropic stress of the expanded vessel by shrinking all radii
/// (`final_r` at scale 1) uniformly, in steps that aim at a quarter of the current stress at
/// most: each step's shrink follows from the contact stiffness (all overlaps shrink by 2δ),
/// which holds well above jamming.
fn reduce_locked_in_stress(
    vessel: &mut Vessel,
    final_r: &[f64],
    report: &mut PackingReport,
    progress: &mut impl FnMut(&str),
) {
    let spec = vessel.spec;
    let sigma_expanded = vessel.isotropic_stress();
    progress(&format!(
        "expanded to the target porosity: isotropic stress {sigma_expanded:.4e} Pa"
    ));
    let area = vessel.area * spec.thickness;
    let r_mean = final_r.iter().sum::<f64>() / final_r.len() as f64;
    let mut scale = 1.0;
    let mut sigma = sigma_expanded;
    for _ in 0..40 {
        if sigma <= 1.1 * spec.locked_in_stress {
            break;
        }
        // A compartment beside a fixed core comes loose more easily near jamming: smaller
        // steps there (a plain packing's generation stays as it was).
        let step = if vessel.fixed > 0 { 0.5 } else { 0.25 };
        let target = spec.locked_in_stress.max(step * sigma);
        let length = vessel.contact_length().max(f64::MIN_POSITIVE);
        let delta = (sigma - target) * area / (spec.stiffness * length);
        scale -= delta / r_mean;
        vessel.set_radius_scale(final_r, scale);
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
