//! The uniaxial tension case of section 3.2: a bonded disk specimen pulled by its two loading
//! ends (grips) at a prescribed velocity until the force falls below a fraction of its peak, with
//! the energy balance W = U + G + friction + damping + kinetic recorded at every output step.

use crate::model::{Bonds, Fixity, Model};
use crate::packing::{self, PackingReport, PackingSpec};
use crate::scene::Scene;

/// Gap (as a fraction of the smaller radius) under which two disks count as touching at bonding.
pub const BOND_GAP_FRACTION: f64 = 1e-3;

/// Columns of `curve.csv`.
pub const CURVE_COLUMNS: [&str; 13] = [
    "step",
    "time_s",
    "displacement_m",
    "force_n",
    "stress_pa",
    "external_work_j",
    "elastic_energy_j",
    "g_micro_j",
    "friction_work_j",
    "damping_work_j",
    "kinetic_energy_j",
    "broken_bonds",
    "softened_bonds",
];

/// The specimen, ready for loading.
pub struct Specimen {
    /// The model at the start of loading.
    pub model: Model,
    /// Generation report.
    pub packing: PackingReport,
    /// Estimated critical time step (s).
    pub critical_dt: f64,
}

/// Generate the specimen of a scene: packing, bonds, grips, relaxation.
pub fn build(scene: &Scene, progress: &mut dyn FnMut(&str)) -> Result<Specimen, String> {
    let s = &scene.specimen;
    let pk = &scene.packing;
    let b = &scene.bond;
    let spec = PackingSpec {
        size: [s.length_m, s.width_m],
        radius_min: pk.radius_min_m,
        radius_max: pk.radius_max_m,
        porosity: pk.porosity,
        density: pk.density_kg_per_m3,
        thickness: b.thickness_m,
        stiffness: pk.generation_stiffness(b.kn_n_per_m),
        locked_in_stress: pk.locked_in_stress_pa,
        seed: pk.seed,
    };
    let (particles, report) = packing::generate(&spec, &mut *progress);
    let params = scene.law_params().map_err(|e| e.to_string())?;
    let mut bonds = Bonds::new(params);
    let mut grid = packing::Grid::new(spec.size, 2.0 * spec.radius_max);
    for (a, c) in packing::contacts(&particles, &mut grid, BOND_GAP_FRACTION * spec.radius_min) {
        bonds
            .add(&particles, a, c, b.thickness_m)
            .map_err(|e| format!("bond {a}-{c}: {e}"))?;
    }
    progress(&format!(
        "{} particles, {} bonds",
        particles.len(),
        bonds.len()
    ));
    let mut model = Model::new(particles, bonds, 1.0, scene.integration.damping);
    let critical_dt = model.critical_timestep();
    model.dt = scene.integration.timestep_safety * critical_dt;
    // Without the vessel walls the locked-in contact forces relax freely; then start from rest.
    for _ in 0..3000 {
        model.cycle().map_err(|e| e.to_string())?;
    }
    let p = &mut model.particles;
    for q in 0..p.len() {
        let x = p.x[q][0];
        if x < s.loading_end_length_m || x > s.length_m - s.loading_end_length_m {
            p.fixity[q] = Fixity::Driven;
        }
    }
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    p.omega.iter_mut().for_each(|w| *w = 0.0);
    // Grips at ±v; inside, the linear velocity field of uniform stretching (no start-up wave).
    let v = scene.loading.velocity_m_per_s;
    let (mid, half) = (0.5 * s.length_m, 0.5 * s.length_m - s.loading_end_length_m);
    for q in 0..p.len() {
        let x = p.x[q][0];
        p.v[q][0] = match p.fixity[q] {
            Fixity::Driven | Fixity::DrivenY => v * (x - mid).signum(),
            Fixity::Free => v * ((x - mid) / half).clamp(-1.0, 1.0),
        };
    }
    model.reset_accounting();
    Ok(Specimen {
        model,
        packing: report,
        critical_dt,
    })
}

/// The state of a tension run between steps: the model, the curve so far, and what the
/// loading needs to measure it.
pub struct Run {
    pub model: Model,
    pub rows: Vec<[f64; 13]>,
    pub peak_force: f64,
    pub peak_displacement: f64,
    pub elastic0: f64,
    pub kinetic0: f64,
    pub velocity: f64,
    pub width: f64,
    pub thickness: f64,
    pub mid: f64,
    /// Driven particles of the left and of the right grip.
    pub grips: [Vec<usize>; 2],
}

impl Run {
    pub fn scalars(&self) -> Vec<f64> {
        vec![
            self.peak_force,
            self.peak_displacement,
            self.elastic0,
            self.kinetic0,
        ]
    }

    /// Tensile force on the specimen (N): the mean of the two grips' external forces along x.
    pub fn force(&self) -> f64 {
        let f = &self.model.particles.force;
        let sum = |g: &[usize]| g.iter().fold(0.0, |acc, &q| acc + f[q][0]);
        0.5 * (-sum(&self.grips[1]) + sum(&self.grips[0]))
    }

    pub fn find_grips(&mut self) {
        let p = &self.model.particles;
        let driven = |right: bool| {
            (0..p.len())
                .filter(|&q| p.fixity[q] == Fixity::Driven && (p.x[q][0] > self.mid) == right)
                .collect::<Vec<_>>()
        };
        self.grips = [driven(false), driven(true)];
    }

    pub fn displacement(&self) -> f64 {
        2.0 * self.velocity * self.model.step as f64 * self.model.dt
    }

    pub fn row(&self, force: f64) -> [f64; 13] {
        let t = self.model.bond_totals();
        let m = &self.model;
        [
            m.step as f64,
            m.step as f64 * m.dt,
            self.displacement(),
            force,
            force / (self.width * self.thickness),
            m.energy.external_work,
            t.elastic,
            t.fracture,
            t.friction,
            m.energy.damping_work,
            m.particles.kinetic_energy(),
            t.broken as f64,
            t.softened as f64,
        ]
    }
}
