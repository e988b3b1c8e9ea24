//! The uniaxial tension case of section 3.2: a bonded disk specimen pulled by its two loading
//! ends (grips) at a prescribed velocity until the force falls below a fraction of its peak, with
//! the energy balance W = U + G + friction + damping + kinetic recorded at every output step.

use crate::checkpoint::Checkpoint;
use crate::csv_row;
use crate::model::{Bonds, EnergyRow, Fixity, Model};
use crate::packing::{self, PackingReport, PackingSpec};
use crate::scene::Scene;

/// Gap (as a fraction of the smaller radius) under which two disks count as touching at bonding.
pub const BOND_GAP_FRACTION: f64 = 1e-3;

csv_row! {
    /// One row of `curve.csv`: the grips' separation and force, then the energy balance
    /// W = U + G + friction + damping + K (J per the model's thickness) and the failed bonds.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct TensionRow {
        /// Loading steps done.
        pub step: u64,
        /// Loading time (s).
        pub time_s: f64,
        /// Grip separation (m).
        pub displacement_m: f64,
        /// Tensile force, the mean of the two grips' (N).
        pub force_n: f64,
        /// Stress F/(width·t) (Pa).
        pub stress_pa: f64,
        /// External work W of the grips (J).
        pub external_work_j: f64,
        /// Elastic energy U of all bonds (J).
        pub elastic_energy_j: f64,
        /// Fracture energy G_micro dissipated by all bonds (J).
        pub g_micro_j: f64,
        /// Friction work of all bonds (J).
        pub friction_work_j: f64,
        /// Local damping work (J).
        pub damping_work_j: f64,
        /// Kinetic energy K (J).
        pub kinetic_energy_j: f64,
        /// Broken bonds.
        pub broken_bonds: usize,
        /// Partially softened bonds.
        pub softened_bonds: usize,
    }
}

impl EnergyRow for TensionRow {
    fn elastic_energy_j(&self) -> f64 {
        self.elastic_energy_j
    }
    fn kinetic_energy_j(&self) -> f64 {
        self.kinetic_energy_j
    }
}

csv_row! {
    /// What a tension run carries besides its model and curve: the scalars of its checkpoint.
    #[derive(Clone, Copy, Debug, Default, PartialEq)]
    pub struct RunScalars {
        /// Peak force so far (N).
        pub peak_force_n: f64,
        /// Grip separation at that peak (m).
        pub peak_displacement_m: f64,
        /// Elastic energy U_0 locked in at the start of loading (J).
        pub elastic_energy_initial_j: f64,
        /// Kinetic energy K_0 at the start of loading (J).
        pub kinetic_energy_initial_j: f64,
        /// Estimated critical time step (s).
        pub critical_dt_s: f64,
    }
}

/// A tension run's checkpoint.
pub type TensionCheckpoint = Checkpoint<RunScalars, TensionRow>;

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
    grip(&mut model, scene);
    model.reset_accounting();
    Ok(Specimen {
        model,
        packing: report,
        critical_dt,
    })
}

/// Drive the loading ends at ±v, at rest inside but for the linear velocity field of uniform
/// stretching (no start-up wave).
fn grip(model: &mut Model, scene: &Scene) {
    let s = &scene.specimen;
    let p = &mut model.particles;
    for q in 0..p.len() {
        let x = p.x[q][0];
        if x < s.loading_end_length_m || x > s.length_m - s.loading_end_length_m {
            p.fixity[q] = Fixity::Driven;
        }
    }
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    p.omega.iter_mut().for_each(|w| *w = 0.0);
    let v = scene.loading.velocity_m_per_s;
    let (mid, half) = (0.5 * s.length_m, 0.5 * s.length_m - s.loading_end_length_m);
    for q in 0..p.len() {
        let x = p.x[q][0];
        p.v[q][0] = match p.fixity[q] {
            Fixity::Driven | Fixity::DrivenY => v * (x - mid).signum(),
            Fixity::Free => v * ((x - mid) / half).clamp(-1.0, 1.0),
        };
    }
}

/// What one loading step gives ([`Run::step`]).
#[derive(Clone, Copy, Debug)]
pub struct Step {
    /// Tensile force (N).
    pub force: f64,
    /// Past the peak, the force has fallen below the stop fraction: the run is complete.
    pub done: bool,
    /// The grips have separated as far as the scene allows.
    pub too_far: bool,
}

/// The state of a tension run between steps: the model, the curve so far, and what the
/// loading needs to measure it.
pub struct Run {
    /// The model.
    pub model: Model,
    /// The curve so far.
    pub rows: Vec<TensionRow>,
    /// Peak force so far (N).
    pub peak_force: f64,
    /// Grip separation at the peak (m).
    pub peak_displacement: f64,
    /// Elastic energy U_0 at the start of loading (J).
    pub elastic0: f64,
    /// Kinetic energy K_0 at the start of loading (J).
    pub kinetic0: f64,
    /// Estimated critical time step (s).
    pub critical_dt: f64,
    /// Grip velocity (m/s).
    pub velocity: f64,
    /// Specimen width (m).
    pub width: f64,
    /// Bond thickness t (m).
    pub thickness: f64,
    /// Mid-length x (m): the grips lie either side.
    pub mid: f64,
    /// Driven particles of the left and of the right grip.
    pub grips: [Vec<usize>; 2],
}

impl Run {
    /// The run at the start of loading of `scene`'s specimen `model`.
    pub fn start(model: Model, critical_dt: f64, scene: &Scene) -> Run {
        let scalars = RunScalars {
            elastic_energy_initial_j: model.bond_totals().elastic,
            kinetic_energy_initial_j: model.particles.kinetic_energy(),
            critical_dt_s: critical_dt,
            ..RunScalars::default()
        };
        Run::with(model, vec![], scalars, scene)
    }

    /// The run where checkpoint `ck` of `scene` left it.
    pub fn resume(ck: TensionCheckpoint, scene: &Scene) -> Run {
        Run::with(ck.model, ck.rows, ck.scalars, scene)
    }

    fn with(model: Model, rows: Vec<TensionRow>, s: RunScalars, scene: &Scene) -> Run {
        let mut run = Run {
            model,
            rows,
            peak_force: s.peak_force_n,
            peak_displacement: s.peak_displacement_m,
            elastic0: s.elastic_energy_initial_j,
            kinetic0: s.kinetic_energy_initial_j,
            critical_dt: s.critical_dt_s,
            velocity: scene.loading.velocity_m_per_s,
            width: scene.specimen.width_m,
            thickness: scene.bond.thickness_m,
            mid: 0.5 * scene.specimen.length_m,
            grips: [vec![], vec![]],
        };
        run.find_grips();
        run
    }

    /// The run-level scalars, as a checkpoint holds them.
    pub fn scalars(&self) -> RunScalars {
        RunScalars {
            peak_force_n: self.peak_force,
            peak_displacement_m: self.peak_displacement,
            elastic_energy_initial_j: self.elastic0,
            kinetic_energy_initial_j: self.kinetic0,
            critical_dt_s: self.critical_dt,
        }
    }

    /// The checkpoint of the run as it stands, made from the scene text `scene`.
    pub fn checkpoint(&self, scene: &str) -> TensionCheckpoint {
        Checkpoint {
            scene: scene.to_string(),
            model: self.model.clone(),
            scalars: self.scalars(),
            rows: self.rows.clone(),
        }
    }

    /// Tensile force on the specimen (N): the mean of the two grips' external forces along x.
    pub fn force(&self) -> f64 {
        let f = &self.model.particles.force;
        let sum = |g: &[usize]| g.iter().fold(0.0, |acc, &q| acc + f[q][0]);
        0.5 * (-sum(&self.grips[1]) + sum(&self.grips[0]))
    }

    /// Find the driven particles of each grip.
    pub fn find_grips(&mut self) {
        let p = &self.model.particles;
        let driven = |right: bool| {
            (0..p.len())
                .filter(|&q| p.fixity[q] == Fixity::Driven && (p.x[q][0] > self.mid) == right)
                .collect::<Vec<_>>()
        };
        self.grips = [driven(false), driven(true)];
    }

    /// One loading step: a cycle, the force, the peak so far and the stop criteria of `scene`:
    /// the force has fallen below `loading.stop_force_fraction` of its peak, once the grips have
    /// separated more than 1.5 times as far as at the peak, or the separation has reached
    /// `loading.max_displacement_m`.
    pub fn step(&mut self, scene: &Scene) -> Result<Step, String> {
        self.model
            .cycle()
            .map_err(|e| format!("step {}: {e}", self.model.step))?;
        let f = self.force();
        if f > self.peak_force {
            self.peak_force = f;
            self.peak_displacement = self.displacement();
        }
        let post_peak = self.displacement() > 1.5 * self.peak_displacement && self.peak_force > 0.0;
        Ok(Step {
            force: f,
            done: post_peak && f < scene.loading.stop_force_fraction * self.peak_force,
            too_far: self.displacement() >= scene.loading.max_displacement_m,
        })
    }

    /// Grip separation (m).
    pub fn displacement(&self) -> f64 {
        2.0 * self.velocity * self.model.step as f64 * self.model.dt
    }

    /// The curve row of the model as it stands, at tensile force `force` (N).
    pub fn row(&self, force: f64) -> TensionRow {
        let t = self.model.bond_totals();
        let m = &self.model;
        TensionRow {
            step: m.step,
            time_s: m.step as f64 * m.dt,
            displacement_m: self.displacement(),
            force_n: force,
            stress_pa: force / (self.width * self.thickness),
            external_work_j: m.energy.external_work,
            elastic_energy_j: t.elastic,
            g_micro_j: t.fracture,
            friction_work_j: t.friction,
            damping_work_j: m.energy.damping_work,
            kinetic_energy_j: m.particles.kinetic_energy(),
            broken_bonds: t.broken,
            softened_bonds: t.softened,
        }
    }
}
