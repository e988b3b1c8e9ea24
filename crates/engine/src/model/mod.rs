//! The 2D DEM model: disks with translation and rotation, bonds between them, and the explicit
//! central-difference cycle of PFC with local non-viscous damping.
//!
//! The driver knows the bond laws only through [`dembond::api`] (the Rust face of the C ABI): it
//! creates each bond with `api::create`, advances all bonds with `api::update_batch`, and reads the
//! forces and energies from the caller-owned state blocks, exactly as a host code does.
//!
//! This file holds the model and its bookkeeping (energies, bond totals, the stability check);
//! `particles.rs` the disks, `bonds.rs` the bonds, `cycle.rs` the cycle and `quasi_static.rs` the
//! quasi-static check of a loading.

use cycle::PARALLEL_MIN_BONDS;
use dembond::state::BondState;

mod bonds;
mod cycle;
mod particles;
mod quasi_static;

pub use bonds::*;
pub use particles::*;
pub use quasi_static::*;

/// Energy created by the integrator, as a fraction of the energy in play, above which
/// [`Model::check_stable`] stops a run.
pub const STABILITY_ENERGY_FRACTION: f64 = 0.05;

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
