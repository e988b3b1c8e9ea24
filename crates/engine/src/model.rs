//! The 2D DEM model: disks with translation and rotation, bonds between them, and the explicit
//! central-difference cycle of PFC with local non-viscous damping.
//!
//! The driver knows the bond laws only through [`dembond::api`] (the Rust face of the C ABI): it
//! creates each bond with `api::create`, advances all bonds with `api::update_batch`, and reads the
//! forces and energies from the caller-owned state blocks, exactly as a host code does.

use dembond::api::{self, Geometry, LawParams};
use dembond::laws::LawKind;
use dembond::state::{BondState, STATE_LEN};
use rayon::prelude::*;

/// Above this kinetic/elastic energy ratio before the peak a run is not quasi-static: its peak
/// load carries inertia (measured on the D = 50 mm beam: +6 % at 0.04 m/s, where K/U stays below
/// this; the tension tests hold it under 0.05 as well). Runs that pass it say so in their summary.
pub const QUASI_STATIC_KINETIC_RATIO: f64 = 0.05;

/// A curve row that records the energies of the quasi-static check (both cases' rows do).
pub trait EnergyRow {
    /// Elastic energy U of the bonds (J).
    fn elastic_energy_j(&self) -> f64;
    /// Kinetic energy K of the particles (J).
    fn kinetic_energy_j(&self) -> f64;
}

/// The largest kinetic/elastic energy ratio K/U over the rows before the peak (`before`) that
/// carry more than half of it (`loaded`): earlier, the start of the loading dominates K while U
/// is still small. When none does, the peak came within an output interval of the start, and
/// every row before it counts, so that too fast a loading is still caught.
pub fn kinetic_ratio_before_peak<R: EnergyRow>(
    rows: &[R],
    before: impl Fn(&R) -> bool,
    loaded: impl Fn(&R) -> bool,
) -> f64 {
    let over = |keep: &dyn Fn(&R) -> bool| {
        rows.iter()
            .filter(|r| r.elastic_energy_j() > 0.0 && before(r) && keep(r))
            .map(|r| r.kinetic_energy_j() / r.elastic_energy_j())
            .reduce(f64::max)
    };
    over(&loaded).or_else(|| over(&|_| true)).unwrap_or(0.0)
}

/// The warning for a kinetic/elastic ratio `ratio` before the peak, if it is too high.
pub fn loading_rate_warning(ratio: f64, velocity: f64) -> Option<String> {
    (ratio > QUASI_STATIC_KINETIC_RATIO).then(|| {
        format!(
            "loading too fast for a quasi-static result: the kinetic/elastic energy ratio reached \
             {ratio:.3} before the peak (quasi-static: below {QUASI_STATIC_KINETIC_RATIO}); lower \
             the loading velocity ({velocity} m/s)"
        )
    })
}

/// Energy created by the integrator, as a fraction of the energy in play, above which
/// [`Model::check_stable`] stops a run.
pub const STABILITY_ENERGY_FRACTION: f64 = 0.05;

/// Bonds per parallel work item.
const CHUNK: usize = 2048;

/// Particles per parallel work item.
const PARTICLE_CHUNK: usize = 2048;

/// Default of [`Model::parallel_min_bonds`]: below this many bonds the serial pass is as fast as two
/// threads (the tension specimen, 8,098 bonds: the same with one thread or two), above it two
/// threads pay (the side-by-side layer, 29,601 bonds: 15.5 M particle-steps/s on one thread,
/// 19.5 M on two, 2026-12-14).
const PARALLEL_MIN_BONDS: usize = 8 * CHUNK;

/// Local non-viscous damping (PFC) of one degree of freedom: −α|F| sign(v), zero where v = 0.
/// `copysign(1, v)` is `signum(v)` for every v but a NaN (for which the velocity update is a NaN
/// either way), without its NaN handling: the same bits in fewer instructions.
#[inline(always)]
fn damping_force(alpha: f64, force: f64, velocity: f64) -> f64 {
    -alpha * force.abs() * 1.0f64.copysign(velocity) * (velocity != 0.0) as u8 as f64
}

/// Run `chunk` serially over all bonds, CHUNK at a time (the same items as the parallel path).
fn chunk_all<F>(
    states: &mut [[f64; STATE_LEN]],
    du_n: &mut [f64],
    du_s: &mut [f64],
    contrib: &mut [[f64; 3]],
    chunk: &F,
) -> api::Result<()>
where
    F: Fn(
        usize,
        &mut [[f64; STATE_LEN]],
        &mut [f64],
        &mut [f64],
        &mut [[f64; 3]],
    ) -> api::Result<()>,
{
    for (c, (((st, dn), ds), f)) in states
        .chunks_mut(CHUNK)
        .zip(du_n.chunks_mut(CHUNK))
        .zip(du_s.chunks_mut(CHUNK))
        .zip(contrib.chunks_mut(CHUNK))
        .enumerate()
    {
        chunk(c, st, dn, ds, f)?;
    }
    Ok(())
}

/// How a particle moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Fixity {
    /// Free: moved by its forces.
    Free = 0,
    /// Translation prescribed (velocity `v` kept), rotation fixed.
    Driven = 1,
    /// Vertical velocity `v[1]` prescribed; horizontal motion and rotation free: a particle of
    /// a frictionless flat platen or support glued to the specimen (three-point bending).
    DrivenY = 2,
}

impl Fixity {
    /// Whether degree of freedom `d` (0: x, 1: y) has a prescribed velocity.
    pub fn prescribes(self, d: usize) -> bool {
        match self {
            Fixity::Free => false,
            Fixity::Driven => true,
            Fixity::DrivenY => d == 1,
        }
    }

    /// The fixity stored as `code` (its discriminant), if any.
    pub fn from_code(code: f64) -> Option<Fixity> {
        [Fixity::Free, Fixity::Driven, Fixity::DrivenY]
            .into_iter()
            .find(|f| *f as u8 as f64 == code)
    }
}

/// Disks, as structure of arrays. Positions and velocities in m and m/s, per unit thickness
/// masses in kg (mass = ρπr²t).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Centre (m).
    pub x: Vec<[f64; 2]>,
    /// Velocity (m/s) at the half step.
    pub v: Vec<[f64; 2]>,
    /// Angular velocity (rad/s) at the half step.
    pub omega: Vec<f64>,
    /// Rotation (rad).
    pub theta: Vec<f64>,
    /// Radius (m).
    pub r: Vec<f64>,
    /// Mass (kg).
    pub mass: Vec<f64>,
    /// Moment of inertia (kg·m²).
    pub inertia: Vec<f64>,
    /// Force at the current step (N).
    pub force: Vec<[f64; 2]>,
    /// Torque at the current step (N·m).
    pub torque: Vec<f64>,
    /// Fixity of each particle.
    pub fixity: Vec<Fixity>,
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add a free disk at rest.
    pub fn push(&mut self, x: [f64; 2], r: f64, density: f64, thickness: f64) {
        let m = density * std::f64::consts::PI * r * r * thickness;
        self.x.push(x);
        self.v.push([0.0; 2]);
        self.omega.push(0.0);
        self.theta.push(0.0);
        self.r.push(r);
        self.mass.push(m);
        self.inertia.push(0.5 * m * r * r);
        self.force.push([0.0; 2]);
        self.torque.push(0.0);
        self.fixity.push(Fixity::Free);
    }

    /// Keep only the particles for which `keep` is true; returns the old → new index map.
    pub fn retain(&mut self, keep: &[bool]) -> Vec<Option<usize>> {
        let mut map = vec![None; self.len()];
        let mut next = 0;
        for (i, k) in keep.iter().enumerate() {
            if *k {
                map[i] = Some(next);
                next += 1;
            }
        }
        macro_rules! filter {
            ($($f:ident),*) => {$(
                let old = std::mem::take(&mut self.$f);
                self.$f = old.into_iter().zip(keep).filter(|(_, k)| **k).map(|(v, _)| v).collect();
            )*};
        }
        filter!(x, v, omega, theta, r, mass, inertia, force, torque, fixity);
        map
    }

    /// Kinetic energy (J), translational and rotational, from the half-step velocities.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                let [vx, vy] = self.v[i];
                0.5 * self.mass[i] * (vx * vx + vy * vy)
                    + 0.5 * self.inertia[i] * self.omega[i] * self.omega[i]
            })
            .sum()
    }
}

/// Bonds between particles: pairs and their caller-owned state blocks.
#[derive(Clone, Debug, PartialEq)]
pub struct Bonds {
    /// The law parameters shared by all bonds (one bond type).
    pub params: LawParams,
    /// First particle of each bond.
    pub i: Vec<u32>,
    /// Second particle of each bond.
    pub j: Vec<u32>,
    /// One state block per bond.
    pub states: Vec<[f64; STATE_LEN]>,
    du_n: Vec<f64>,
    du_s: Vec<f64>,
    /// One per bond, for the gather: the force (x, y) on its second particle and the shear force
    /// (the force on the first is the opposite one). One entry, not one per particle: the
    /// gather's sign flip costs less than the memory traffic of a second entry.
    contrib: Vec<[f64; 3]>,
}

impl Bonds {
    /// No bonds yet, of one type.
    pub fn new(params: LawParams) -> Self {
        Bonds {
            params,
            i: vec![],
            j: vec![],
            states: vec![],
            du_n: vec![],
            du_s: vec![],
            contrib: vec![],
        }
    }

    /// Number of bonds.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// The normal and shear displacement increments (m) of the last cycle, one per bond: what
    /// the bond pass handed the laws (for diagnostics that replay a step).
    pub fn last_increments(&self) -> (&[f64], &[f64]) {
        (&self.du_n, &self.du_s)
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// Create a bond between particles `a` and `b` of `p` (2D disks of thickness `t`).
    pub fn add(&mut self, p: &Particles, a: usize, b: usize, t: f64) -> api::Result<()> {
        let [dx, dy] = [p.x[b][0] - p.x[a][0], p.x[b][1] - p.x[a][1]];
        let mut geometry = Geometry::disk_2d(p.r[a], p.r[b], t);
        geometry.overlap = p.r[a] + p.r[b] - dx.hypot(dy);
        let state = api::create(&self.params, &geometry)?;
        self.push_raw(a as u32, b as u32, state);
        Ok(())
    }

    /// Append a bond with an existing state block (from a checkpoint or an export).
    pub fn push_raw(&mut self, a: u32, b: u32, state: [f64; STATE_LEN]) {
        self.i.push(a);
        self.j.push(b);
        self.states.push(state);
        self.du_n.push(0.0);
        self.du_s.push(0.0);
        self.contrib.push([0.0; 3]);
    }

    /// Law of these bonds.
    pub fn law(&self) -> LawKind {
        self.params.kind().expect("validated at creation")
    }

    /// The typed view of bond `k`'s state.
    pub fn state(&self, k: usize) -> &BondState {
        BondState::from_slice(&self.states[k])
    }
}

/// Accumulated energies of the model (J, per the model's thickness).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Work of the forces on driven particles (boundary work W).
    pub external_work: f64,
    /// Work dissipated by local damping.
    pub damping_work: f64,
}

/// Bond totals read from the states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondTotals {
    /// Elastic energy of all bonds U (J).
    pub elastic: f64,
    /// Fracture energy dissipated by all bonds G_micro (J), partially softened ones included.
    pub fracture: f64,
    /// Friction work of all bonds (J).
    pub friction: f64,
    /// Broken bonds.
    pub broken: usize,
    /// Partially softened bonds (0 < D_f, not broken).
    pub softened: usize,
}

/// What the bond pass reads of a particle, in one record: x, y, v_x, v_y (m, m/s) and ω·r (m/s),
/// from its position, velocity, angular velocity (rad/s) and radius (m).
#[inline(always)]
fn kinematics_record(x: [f64; 2], v: [f64; 2], omega: f64, r: f64) -> [f64; 5] {
    [x[0], x[1], v[0], v[1], omega * r]
}

/// The model: particles, bonds and the cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The disks.
    pub particles: Particles,
    /// The bonds.
    pub bonds: Bonds,
    /// Time step (s).
    pub dt: f64,
    /// Local damping coefficient.
    pub damping: f64,
    /// Steps done.
    pub step: u64,
    /// Energy accumulators.
    pub energy: Energy,
    /// Use the rayon pool when there are at least this many bonds.
    pub parallel_min_bonds: usize,
    /// For each particle, its bonds in ascending order, as `2·bond + role` (role 1: it is the
    /// bond's second particle); `adjacency_start[q]..adjacency_start[q + 1]` indexes `adjacency`.
    adjacency_start: Vec<u32>,
    adjacency: Vec<u32>,
    /// Force on the driven particles from the bonds at the last step, summed per particle (N).
    driven_force_prev: Vec<[f64; 2]>,
    /// What the bond pass reads of each particle, packed: x, y, v_x, v_y, ω·r (one record per
    /// particle instead of four arrays: fewer cache lines and bounds checks per bond).
    kinematics: Vec<[f64; 5]>,
}

impl Model {
    /// A model with particles, bonds, time step and damping; forces are computed at once.
    pub fn new(particles: Particles, bonds: Bonds, dt: f64, damping: f64) -> Self {
        let n = particles.len();
        let mut m = Model {
            particles,
            bonds,
            dt,
            damping,
            step: 0,
            energy: Energy::default(),
            parallel_min_bonds: PARALLEL_MIN_BONDS,
            adjacency_start: vec![],
            adjacency: vec![],
            driven_force_prev: vec![[0.0; 2]; n],
            kinematics: vec![],
        };
        m.build_adjacency();
        m.bond_forces(false).expect("no update, no error");
        m.driven_force_prev = m.particles.force.clone();
        m
    }

    /// Bond forces on each particle at the previous step (used for the boundary work).
    pub fn driven_force_prev(&self) -> &[[f64; 2]] {
        &self.driven_force_prev
    }

    /// Restore the previous-step forces (from a checkpoint).
    pub fn set_driven_force_prev(&mut self, f: Vec<[f64; 2]>) {
        self.driven_force_prev = f;
    }

    /// Reset the time-step bookkeeping: step count, energies and the previous forces.
    pub fn reset_accounting(&mut self) {
        self.step = 0;
        self.energy = Energy::default();
        self.driven_force_prev = self.particles.force.clone();
    }

    /// The critical time step of central differences, estimated per particle as
    /// min(√(m/Σ(K_n + K_s)), √(I/Σ K_s r²)) over its bonds (the stiffnesses the API reports).
    pub fn critical_timestep(&self) -> f64 {
        let p = &self.particles;
        let mut k_t = vec![0.0; p.len()];
        let mut k_r = vec![0.0; p.len()];
        let (kn, ks) = (self.bonds.params.kn, self.bonds.params.ks);
        for (&a, &b) in self.bonds.i.iter().zip(&self.bonds.j) {
            for (q, r) in [(a as usize, p.r[a as usize]), (b as usize, p.r[b as usize])] {
                k_t[q] += kn + ks;
                k_r[q] += ks * r * r;
            }
        }
        (0..p.len())
            .filter(|&q| k_t[q] > 0.0)
            .map(|q| {
                (p.mass[q] / k_t[q])
                    .sqrt()
                    .min((p.inertia[q] / k_r[q]).sqrt())
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The bond pass at the current positions and half-step velocities: when `advance`, the
    /// increments Δu_n = −(v_rel·n)Δt (approach positive) and Δu_s = (v_rel·t)Δt and the bond laws;
    /// then the bond forces, gathered into the particles. Bonds are independent and each particle
    /// sums its bonds in ascending order, so the result does not depend on the number of threads.
    ///
    /// In a cycle the law of motion has just written the kinematics records; otherwise
    /// (`advance` false) they are made here from the particles.
    fn bond_forces(&mut self, advance: bool) -> api::Result<()> {
        let dt = self.dt;
        let parallel = self.parallel();
        if !advance {
            let p = &self.particles;
            self.kinematics.clear();
            let per_particle = p.x.iter().zip(&p.v).zip(&p.omega).zip(&p.r);
            self.kinematics.extend(
                per_particle.map(|(((x, v), omega), r)| kinematics_record(*x, *v, *omega, *r)),
            );
        }
        let kin = &self.kinematics;
        let b = &mut self.bonds;
        let (bi, bj, params) = (&b.i, &b.j, &b.params);
        let chunk = |c: usize,
                     states: &mut [[f64; STATE_LEN]],
                     du_n: &mut [f64],
                     du_s: &mut [f64],
                     contrib: &mut [[f64; 3]]|
         -> api::Result<()> {
            let base = c * CHUNK;
            let (bi, bj) = (
                &bi[base..base + states.len()],
                &bj[base..base + states.len()],
            );
            let (du_n, du_s) = (&mut du_n[..states.len()], &mut du_s[..states.len()]);
            let contrib = &mut contrib[..states.len()];
            for k in 0..states.len() {
                let (ka, kq) = (kin[bi[k] as usize], kin[bj[k] as usize]);
                let [dx, dy] = [kq[0] - ka[0], kq[1] - ka[1]];
                let inv = 1.0 / (dx * dx + dy * dy).sqrt();
                let (nx, ny) = (dx * inv, dy * inv);
                let spin = ka[4] + kq[4];
                let vx = kq[2] - ka[2] + spin * ny; // v_rel − spin·t, t = (−n_y, n_x)
                let vy = kq[3] - ka[3] - spin * nx;
                du_n[k] = -(vx * nx + vy * ny) * dt;
                du_s[k] = (-vx * ny + vy * nx) * dt;
                contrib[k][..2].copy_from_slice(&[nx, ny]); // the normal, for below
            }
            if advance {
                api::update_batch::<1>(params, states, du_n, du_s, None).map_err(|(_, e)| e)?;
            }
            for k in 0..states.len() {
                let st = BondState::from_slice(&states[k]);
                let (f_n, f_s) = (st.force_normal, st.force_shear[0]);
                let [nx, ny, _] = contrib[k];
                // Force on j: F_n n − F_s t, t = (−n_y, n_x); compression positive pushes apart.
                let [fx, fy] = [f_n * nx + f_s * ny, f_n * ny - f_s * nx];
                contrib[k] = [fx, fy, f_s];
            }
            Ok(())
        };
        if parallel {
            b.states
                .par_chunks_mut(CHUNK)
                .zip(b.du_n.par_chunks_mut(CHUNK))
                .zip(b.du_s.par_chunks_mut(CHUNK))
                .zip(b.contrib.par_chunks_mut(CHUNK))
                .enumerate()
                .try_for_each(|(c, (((st, dn), ds), f))| chunk(c, st, dn, ds, f))?;
        } else {
            chunk_all(
                &mut b.states,
                &mut b.du_n,
                &mut b.du_s,
                &mut b.contrib,
                &chunk,
            )?;
        }
        self.gather_forces(parallel);
        Ok(())
    }

    fn parallel(&self) -> bool {
        rayon::current_num_threads() > 1 && self.bonds.len() >= self.parallel_min_bonds
    }

    /// Build the particle → bonds adjacency (ascending bond order).
    fn build_adjacency(&mut self) {
        let n = self.particles.len();
        let mut start = vec![0u32; n + 1];
        for (&a, &c) in self.bonds.i.iter().zip(&self.bonds.j) {
            start[a as usize + 1] += 1;
            start[c as usize + 1] += 1;
        }
        for q in 0..n {
            start[q + 1] += start[q];
        }
        let mut fill = start.clone();
        let mut adjacency = vec![0u32; start[n] as usize];
        for k in 0..self.bonds.len() {
            for (q, role) in [(self.bonds.i[k], 0), (self.bonds.j[k], 1)] {
                adjacency[fill[q as usize] as usize] = 2 * k as u32 + role;
                fill[q as usize] += 1;
            }
        }
        self.adjacency_start = start;
        self.adjacency = adjacency;
    }

    /// Sum the bond forces into each particle, its bonds in ascending order: the same sums, to the
    /// bit, as a serial scatter over the bonds, and free of write conflicts, so it runs in parallel.
    fn gather_forces(&mut self, parallel: bool) {
        let (start, adjacency, contrib) =
            (&self.adjacency_start, &self.adjacency, &self.bonds.contrib);
        let Particles {
            force, torque, r, ..
        } = &mut self.particles;
        let r = &*r;
        let chunk = |c: usize, force: &mut [[f64; 2]], torque: &mut [f64]| {
            // This chunk's particles, in slices of its length (fewer bounds checks below).
            let (base, n) = (c * PARTICLE_CHUNK, force.len());
            let torque = &mut torque[..n];
            let (start, r) = (&start[base..base + n + 1], &r[base..base + n]);
            for k in 0..n {
                let (mut f, mut t) = ([0.0f64; 2], 0.0f64);
                for &e in &adjacency[start[k] as usize..start[k + 1] as usize] {
                    // Bond e/2's force on this particle, its first (e even) or second one:
                    // on the first the sign bit flipped (an exact negation).
                    let [fx, fy, f_s] = contrib[e as usize / 2];
                    let flip = ((e as u64 & 1) ^ 1) << 63;
                    let [fx, fy] = [fx, fy].map(|v| f64::from_bits(v.to_bits() ^ flip));
                    f[0] += fx;
                    f[1] += fy;
                    t += r[k] * f_s;
                }
                force[k] = f;
                torque[k] = t;
            }
        };
        if parallel {
            force
                .par_chunks_mut(PARTICLE_CHUNK)
                .zip(torque.par_chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .for_each(|(c, (f, t))| chunk(c, f, t));
        } else {
            for (c, (f, t)) in force
                .chunks_mut(PARTICLE_CHUNK)
                .zip(torque.chunks_mut(PARTICLE_CHUNK))
                .enumerate()
            {
                chunk(c, f, t);
            }
        }
    }

    /// Law of motion for all particles: central differences with local non-viscous damping (PFC),
    /// F_d = −α|F| sign(v) per degree of freedom; driven particles keep their velocity. Returns the
    /// work of the damping forces, summed per chunk in a fixed order. Writes each particle's
    /// kinematics record for the bond pass that follows (x, y, v_x, v_y, ω·r).
    fn motion(&mut self, parallel: bool) -> f64 {
        let (dt, alpha) = (self.dt, self.damping);
        let Particles {
            x,
            v,
            omega,
            theta,
            r,
            mass,
            inertia,
            force,
            torque,
            fixity,
        } = &mut self.particles;
        let (r, mass, inertia, force, torque, fixity) =
            (&*r, &*mass, &*inertia, &*force, &*torque, &*fixity);
        let kinematics = &mut self.kinematics;
        kinematics.resize(x.len(), [0.0; 5]);
        let chunk = |c: usize,
                     x: &mut [[f64; 2]],
                     v: &mut [[f64; 2]],
                     w: &mut [f64],
                     th: &mut [f64],
                     kin: &mut [[f64; 5]]| {
            let mut work = 0.0;
            // This chunk's particles, in slices of its length (no bounds checks below).
            let (base, n) = (c * PARTICLE_CHUNK, x.len());
            let (v, w, th, kin) = (&mut v[..n], &mut w[..n], &mut th[..n], &mut kin[..n]);
            let (mass, inertia) = (&mass[base..base + n], &inertia[base..base + n]);
            let (force, torque) = (&force[base..base + n], &torque[base..base + n]);
            let (fixity, r) = (&fixity[base..base + n], &r[base..base + n]);
            for k in 0..n {
                let fix = fixity[k];
                if fix == Fixity::Driven {
                    x[k][0] += v[k][0] * dt;
                    x[k][1] += v[k][1] * dt;
                } else {
                    // Δt/m once per disk, not a division per axis: the divider is the busiest
                    // unit of this loop.
                    let step_per_mass = dt / mass[k];
                    for d in 0..2 {
                        if fix.prescribes(d) {
                            x[k][d] += v[k][d] * dt;
                            continue;
                        }
                        let (f, vel) = (force[k][d], v[k][d]);
                        let fd = damping_force(alpha, f, vel);
                        let v_new = vel + (f + fd) * step_per_mass;
                        work -= fd * 0.5 * (vel + v_new) * dt;
                        v[k][d] = v_new;
                        x[k][d] += v_new * dt;
                    }
                    let (t, om) = (torque[k], w[k]);
                    let td = damping_force(alpha, t, om);
                    let w_new = om + (t + td) * (dt / inertia[k]);
                    work -= td * 0.5 * (om + w_new) * dt;
                    w[k] = w_new;
                    th[k] += w_new * dt;
                }
                kin[k] = kinematics_record(x[k], v[k], w[k], r[k]);
            }
            work
        };
        let partial: Vec<f64> = if parallel {
            x.par_chunks_mut(PARTICLE_CHUNK)
                .zip(v.par_chunks_mut(PARTICLE_CHUNK))
                .zip(omega.par_chunks_mut(PARTICLE_CHUNK))
                .zip(theta.par_chunks_mut(PARTICLE_CHUNK))
                .zip(kinematics.par_chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .map(|(c, ((((x, v), w), th), kin))| chunk(c, x, v, w, th, kin))
                .collect()
        } else {
            x.chunks_mut(PARTICLE_CHUNK)
                .zip(v.chunks_mut(PARTICLE_CHUNK))
                .zip(omega.chunks_mut(PARTICLE_CHUNK))
                .zip(theta.chunks_mut(PARTICLE_CHUNK))
                .zip(kinematics.chunks_mut(PARTICLE_CHUNK))
                .enumerate()
                .map(|(c, ((((x, v), w), th), kin))| chunk(c, x, v, w, th, kin))
                .collect()
        };
        partial.iter().sum()
    }

    /// One cycle: law of motion (central differences, local damping), then the bond laws.
    pub fn cycle(&mut self) -> api::Result<()> {
        let dt = self.dt;
        let parallel = self.parallel();
        self.energy.damping_work += self.motion(parallel);

        self.bond_forces(true)?;
        // Boundary work on the driven particles, trapezoidal: the external force balances the
        // bond force there (their velocity is prescribed).
        let p = &self.particles;
        let mut work = 0.0;
        for q in 0..p.len() {
            if p.fixity[q] != Fixity::Free {
                for d in (0..2).filter(|&d| p.fixity[q].prescribes(d)) {
                    let f_ext = -0.5 * (p.force[q][d] + self.driven_force_prev[q][d]);
                    work += f_ext * p.v[q][d] * dt;
                }
                self.driven_force_prev[q] = p.force[q];
            }
        }
        self.energy.external_work += work;
        self.step += 1;
        Ok(())
    }

    /// Detect an unstable integration from the energy balance. The bonds, friction and damping
    /// only store or dissipate, so U + G + friction + damping + K can never exceed the work put in
    /// W plus the energy the model started with (`initial_energy` = U_0 + K_0, J): a stable run
    /// closes it to about 1e-6 of W. Above the critical time step the integrator creates energy
    /// (local damping then bounds the amplitude, so K alone need not grow); more than 5 % created,
    /// or any non-finite energy, is an error that names the time step and what to change.
    pub fn check_stable(&self, initial_energy: f64, critical_dt: f64) -> Result<(), String> {
        let t = self.bond_totals();
        let k = self.particles.kinetic_energy();
        let held = t.elastic + t.fracture + t.friction + self.energy.damping_work + k;
        let given = self.energy.external_work + initial_energy;
        let created = held - given;
        let finite = held.is_finite() && given.is_finite();
        if finite && created <= STABILITY_ENERGY_FRACTION * given.abs().max(held.abs()) {
            return Ok(());
        }
        Err(format!(
            "unstable integration at step {}: the integrator created {created:.3e} J (held \
             {held:.3e} J, given {given:.3e} J); the time step {:.3e} s is {:.2} x the estimated \
             critical step {critical_dt:.3e} s: lower integration.timestep_safety",
            self.step,
            self.dt,
            self.dt / critical_dt
        ))
    }

    /// Totals over all bonds, from their states.
    pub fn bond_totals(&self) -> BondTotals {
        let mut t = BondTotals::default();
        let (kn, ks) = (self.bonds.params.kn, self.bonds.params.ks);
        for block in &self.bonds.states {
            let st = BondState::from_slice(block);
            let s = st.shear_magnitude();
            t.elastic += 0.5 * st.force_normal * st.force_normal / kn + 0.5 * s * s / ks;
            t.fracture += st.dissipated();
            t.friction += st.friction_work;
            if st.is_broken() {
                t.broken += 1;
            } else if st.damage > 0.0 {
                t.softened += 1;
            }
        }
        t
    }

    /// Sum of the bond forces on the particles selected by `select` (N).
    pub fn force_on(&self, select: impl Fn(usize) -> bool) -> [f64; 2] {
        let p = &self.particles;
        (0..p.len())
            .filter(|&q| select(q))
            .fold([0.0; 2], |acc, q| {
                [acc[0] + p.force[q][0], acc[1] + p.force[q][1]]
            })
    }
}
