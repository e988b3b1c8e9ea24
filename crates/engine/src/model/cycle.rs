//! The explicit cycle of PFC (section 2): the law of motion by central differences with local
//! non-viscous damping, then the bond pass (the displacement increments, the laws through
//! `api::update_batch`, the forces gathered into the particles), and the boundary work of the
//! driven particles. Bonds and particles are processed in fixed chunks, so the result does not
//! depend on the number of threads.

use super::{Fixity, Model, Particles};
use dembond::api;
use dembond::state::{BondState, STATE_LEN};
use rayon::prelude::*;

/// Bonds per parallel work item.
const CHUNK: usize = 2048;

/// Particles per parallel work item.
const PARTICLE_CHUNK: usize = 2048;

/// Default of [`Model::parallel_min_bonds`]: below this many bonds the serial pass is as fast as two
/// threads (the tension specimen, 8,098 bonds, runs as fast on one thread as on two), above it two
/// threads pay (the side-by-side layer, 29,601 bonds, runs about a quarter faster on two).
pub(super) const PARALLEL_MIN_BONDS: usize = 8 * CHUNK;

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

/// What the bond pass reads of a particle, in one record: x, y, v_x, v_y (m, m/s) and ω·r (m/s),
/// from its position, velocity, angular velocity (rad/s) and radius (m).
#[inline(always)]
fn kinematics_record(x: [f64; 2], v: [f64; 2], omega: f64, r: f64) -> [f64; 5] {
    [x[0], x[1], v[0], v[1], omega * r]
}

impl Model {
    /// The bond pass at the current positions and half-step velocities: when `advance`, the
    /// increments Δu_n = −(v_rel·n)Δt (approach positive) and Δu_s = (v_rel·t)Δt and the bond laws;
    /// then the bond forces, gathered into the particles. Bonds are independent and each particle
    /// sums its bonds in ascending order, so the result does not depend on the number of threads.
    ///
    /// In a cycle the law of motion has just written the kinematics records; otherwise
    /// (`advance` false) they are made here from the particles.
    pub(super) fn bond_forces(&mut self, advance: bool) -> api::Result<()> {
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
    pub(super) fn build_adjacency(&mut self) {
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
}
