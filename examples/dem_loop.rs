//! A DEM loop of its own on dembond's public Rust API: ten disks in a row bonded with the
//! exponential softening law, the first held, the last pulled at a constant velocity, explicit
//! central differences. `api::create` makes the bonds, one `api::update_batch` call a step
//! advances them, and its responses give their forces and energies.
//!
//! It prints the pull force (with the chain's vibration once the crack opens) and the crack's
//! bond force against the pull, then checks the paper: the bond force follows its curve (K_n·u,
//! then Eq. (10) with u_f of Eq. (14)), the broken bond dissipated its fracture work A·g_f
//! (Eq. (12)) and no other bond any, and the external work is the elastic, kinetic and fracture
//! energy (section 3.2's balance). A failed check exits with status 1.
//!
//! ```text
//! cargo run --release --example dem_loop     # cargo test --example dem_loop: the checks only
//! ```

use dembond::api::{self, Geometry, LawParams, Response};
use dembond::laws::LawKind;
use dembond::state::STATE_LEN;
use std::f64::consts::PI;

/// Out-of-plane thickness t (m): 1 m gives the paper's per-unit-thickness values.
const T: f64 = 1.0;
/// Disk radii (mm), narrowing to the middle: the bond between disks 4 and 5 has the smallest
/// R̄ = 1 mm, so the smallest strength S_n = 2R̄t·σ_t (section 2.3), 9 % below the next one's;
/// the crack forms there.
const RADII_MM: [f64; 10] = [1.5, 1.4, 1.3, 1.2, 1.0, 1.0, 1.2, 1.3, 1.4, 1.5];
const WEAK: usize = 4;
const DENSITY: f64 = 2400.0; // kg/m³
const PULL_VELOCITY: f64 = 0.005; // m/s, of the last disk
/// The pulls (m) at which a row is printed.
const MARKS: [f64; 8] = [1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 5e-5, 1e-4, 2e-4];

/// The disks' masses, velocities and forces along x; the bonds' states, increments, responses.
struct Chain {
    params: LawParams,
    mass: Vec<f64>,
    v: Vec<f64>,
    force: Vec<f64>,
    states: Vec<[f64; STATE_LEN]>,
    du_n: Vec<f64>,
    du_s: Vec<f64>,
    out: Vec<Response>,
}

impl Chain {
    /// Disks in contact along x, bonded pair by pair; the motion stays on the axis, so the shear
    /// increments are zero. It starts on the quasi-static solution: equal bonds stretch alike,
    /// so the velocity grows linearly along the chain and no stress wave is launched.
    fn new(params: LawParams, radii: &[f64]) -> api::Result<Chain> {
        let n = radii.len();
        let geometry = |k: usize| Geometry::disk_2d(radii[k], radii[k + 1], T);
        let states = (0..n - 1).map(|k| api::create(&params, &geometry(k)));
        Ok(Chain {
            params,
            mass: radii.iter().map(|r| DENSITY * PI * r * r * T).collect(),
            v: (0..n)
                .map(|i| PULL_VELOCITY * i as f64 / (n - 1) as f64)
                .collect(),
            force: vec![0.0; n],
            states: states.collect::<api::Result<_>>()?,
            du_n: vec![0.0; n - 1],
            du_s: vec![0.0; n - 1],
            out: vec![Response::default(); n - 1],
        })
    }

    /// One step of central differences; the force (N) the loader pulls the last disk with.
    fn step(&mut self, dt: f64) -> api::Result<f64> {
        let (v, force, mass) = (&mut self.v, &mut self.force, &self.mass);
        // v(t + dt/2) = v(t − dt/2) + F(t)/m·dt; the held and the pulled disk keep theirs.
        for i in 1..v.len() - 1 {
            v[i] += force[i] / mass[i] * dt;
        }
        // The bonds' normal increments, compression positive (Eq. (7)): the pair's approach.
        for (k, du) in self.du_n.iter_mut().enumerate() {
            *du = -(v[k + 1] - v[k]) * dt;
        }
        let (params, states, out) = (&self.params, &mut self.states, &mut self.out);
        api::update_batch::<1>(params, states, &self.du_n, &self.du_s, Some(out))
            .map_err(|(_, e)| e)?;
        // A bond in compression (F_n > 0) pushes its second disk along +x, its first along −x.
        force.fill(0.0);
        for (k, r) in out.iter().enumerate() {
            force[k] -= r.force_normal;
            force[k + 1] += r.force_normal;
        }
        Ok(-force[force.len() - 1])
    }

    /// Kinetic energy of the free disks (J).
    fn kinetic(&self) -> f64 {
        (1..self.v.len() - 1)
            .map(|i| 0.5 * self.mass[i] * self.v[i].powi(2))
            .sum()
    }
}

/// One check: its name, the measured relative error and the tolerance it must meet.
type Check = (&'static str, f64, f64);

/// Pull the chain until the weak bond breaks; the table when `print`, and the checks.
fn run(print: bool) -> api::Result<Vec<Check>> {
    // The concrete of the paper's section 3.2: K_n, K_s (N/m), σ_t, σ_s (Pa), μ, g_f (N/m).
    let [kn, ks, st, ss, mu, gf] = [32e9, 16e9, 2.1e6, 2.1e6, 0.5, 40.0];
    let law = LawKind::ExponentialSoftening;
    let params = LawParams::new(law, kn, ks, st, ss, mu, gf).with_stress_strengths();
    let mut chain = Chain::new(params, &RADII_MM.map(|r| r * 1e-3))?;
    let props = api::bond_properties(&params, &chain.states[WEAK])?;
    // The weak bond's curve at α = 0: u_e = S_n/K_n, and u_f of Eq. (14) with R̄ = 1 mm.
    let (s, agf) = (props.strength_normal, props.fracture_work);
    let (u_e, u_f) = (s / kn, s / (2.0 * kn) + 2.0 * 1e-3 * T * gf / s);
    // Time step: half the critical step √(m_min/K_n) of a chain of springs K_n.
    let dt = 0.5 * (chain.mass.iter().fold(f64::MAX, |a, &m| a.min(m)) / kn).sqrt();
    let initial_kinetic = chain.kinetic();
    let (mut pull, mut stretch, mut load, mut work, mut off_curve) = (0.0, 0.0, 0.0, 0.0, 0.0f64);
    let mut marks = MARKS.iter().peekable();
    if print {
        println!("pull (um)  pull force (N)  bond force (N)  curve (N)  damage  dissipated (J)");
    }
    while chain.out[WEAK].broken == 0 {
        // The loader's work ∫F·v dt, by the trapezoidal rule over the step.
        let before = std::mem::replace(&mut load, chain.step(dt)?);
        work += 0.5 * (before + load) * PULL_VELOCITY * dt;
        pull += PULL_VELOCITY * dt;
        // The weak bond against its curve while it is loaded on: the lower of K_n·u and Eq. (10).
        let w = chain.out[WEAK];
        stretch -= chain.du_n[WEAK];
        let bond = -w.force_normal;
        let curve = (kn * stretch).min(s * ((u_e - stretch) / (u_f - u_e)).exp());
        if chain.du_n[WEAK] < 0.0 && w.broken == 0 {
            off_curve = off_curve.max((bond - curve).abs() / s);
        }
        if marks.next_if(|&&m| pull >= m).is_some() && print {
            let (um, damage, d) = (pull * 1e6, w.damage, w.dissipated_normal);
            println!("{um:9.1}  {load:14.1}  {bond:14.1}  {curve:9.1}  {damage:6.4}  {d:.5}");
        }
    }
    let dissipated = |r: &Response| r.dissipated_normal + r.dissipated_shear;
    let weak = dissipated(&chain.out[WEAK]);
    let total: f64 = chain.out.iter().map(dissipated).sum();
    let elastic: f64 = chain.out.iter().map(|r| r.elastic_energy).sum();
    let balance = work + initial_kinetic - (elastic + chain.kinetic() + total);
    if print {
        println!("S_n {s:.1} N; fracture energy {weak:.6} J, A g_f {agf:.6} J; W {work:.6} J");
    }
    Ok(vec![
        ("bond force off its curve / S_n", off_curve, 1e-6),
        ("fracture energy / A g_f - 1", weak / agf - 1.0, 1e-5),
        ("other bonds' energy / A g_f", (total - weak) / agf, 1e-9),
        ("energy balance residual / W", balance / work, 1e-6),
    ])
}

fn main() {
    let checks = run(true).unwrap_or_else(|e| panic!("dembond: {e}"));
    for (name, value, tol) in &checks {
        println!("{name}: {value:+.2e} (tolerance {tol:.0e})");
    }
    if checks.iter().any(|(_, value, tol)| value.abs() > *tol) {
        eprintln!("a check failed");
        std::process::exit(1);
    }
}

#[test]
fn the_chain_breaks_with_the_paper_energies() {
    let checks = run(false).unwrap();
    assert!(
        checks.iter().all(|(_, v, tol)| v.abs() <= *tol),
        "{checks:?}"
    );
}
