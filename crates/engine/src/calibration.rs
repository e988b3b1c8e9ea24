//! Calibration tests of section 4.1 (Table 2): uniaxial compression of a 1:2 rectangle gives the
//! Young's modulus E, the Poisson ratio ν and the compressive strength σ_c; a Brazilian disk
//! gives the splitting tensile strength f_t = 2F/(πDt). Both with the Table 3 micro parameters.
//!
//! Loading, as in the bending case ([`crate::bending`]): the specimen's surface particles under
//! each platen have a prescribed vertical velocity and free horizontal motion (frictionless
//! platens glued to the specimen), the top one moving down at constant velocity after a smooth
//! ramp, the bottom one fixed. The 2D model is per unit thickness; stresses are force per unit
//! thickness over a length (Pa). E and ν are those of the 2D disk assembly (no plane
//! stress/strain conversion), like the paper's calibrated values.

use crate::model::{Bonds, Fixity, Model, Particles};
use crate::packing::{self, PackingSpec};
use crate::scene;
use serde::Serialize;

/// Which test.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Test {
    /// Uniaxial compression of a rectangle of width w and height 2w.
    UniaxialCompression,
    /// Brazilian splitting of a disk of diameter w.
    Brazilian,
}

/// A calibration run.
#[derive(Clone, Debug)]
pub struct Spec {
    /// Which test.
    pub test: Test,
    /// Specimen width (rectangle) or diameter (disk) (m).
    pub size_m: f64,
    /// Packing (radii, porosity, density, seed...).
    pub packing: scene::Packing,
    /// Bond law and parameters.
    pub bond: scene::Bond,
    /// Platen velocity (m/s).
    pub velocity_m_per_s: f64,
    /// Local damping.
    pub damping: f64,
    /// Fraction of the critical time step.
    pub timestep_safety: f64,
    /// Stop once the stress, past its peak, falls below this fraction of it.
    pub stop_fraction: f64,
}

/// Result of a calibration run.
#[derive(Clone, Debug, Serialize)]
pub struct Outcome {
    /// Which test.
    pub test: Test,
    /// Law key.
    pub law: String,
    /// Peak stress (Pa): σ_c for compression, f_t = 2F/(πD) for the Brazilian test.
    pub strength_pa: f64,
    /// Young's modulus from the compression test, secant between 10 % and 50 % of the peak (Pa).
    pub youngs_modulus_pa: Option<f64>,
    /// Poisson ratio from the compression test over the same range.
    pub poisson_ratio: Option<f64>,
    /// Particles.
    pub n_particles: usize,
    /// Loading steps.
    pub steps: u64,
    /// Wall time (s).
    pub wall_s: f64,
    /// The curve, one row every [`OUTPUT_EVERY`] steps.
    #[serde(skip)]
    pub rows: Vec<CalibrationRow>,
}

/// Steps between the rows of a calibration curve.
pub const OUTPUT_EVERY: u64 = 200;

/// One row of a calibration curve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CalibrationRow {
    /// Loading steps done.
    pub step: u64,
    /// Axial displacement of the top platen (m).
    pub displacement_m: f64,
    /// Stress (Pa): force / (w t) in compression, 2F/(π D t) for the Brazilian disk; the mean
    /// over the output interval.
    pub stress_pa: f64,
    /// Lateral strain of the middle third's edges (widening positive).
    pub lateral_strain: f64,
    /// Broken bonds.
    pub broken_bonds: usize,
    /// Partially softened bonds.
    pub softened_bonds: usize,
}

/// Run one calibration test.
pub fn run(spec: &Spec) -> Result<Outcome, String> {
    let start = std::time::Instant::now();
    let height = spec.height();
    let mut model = specimen(spec)?;
    let platens = Platens::glue(spec, &mut model.particles);
    let p = &mut model.particles;
    p.v.iter_mut().for_each(|v| *v = [0.0; 2]);
    p.omega.iter_mut().for_each(|o| *o = 0.0);
    model.reset_accounting();
    model.parallel_min_bonds = usize::MAX;
    let (rows, peak, peak_disp) = load(spec, &mut model, &platens)?;
    let (mut e, mut nu) = (None, None);
    if spec.test == Test::UniaxialCompression {
        (e, nu) = elastic_constants(&rows, peak, peak_disp, height);
    }
    Ok(Outcome {
        test: spec.test,
        law: spec.bond.law.clone(),
        strength_pa: peak,
        youngs_modulus_pa: e,
        poisson_ratio: nu,
        n_particles: model.particles.len(),
        steps: model.step,
        wall_s: start.elapsed().as_secs_f64(),
        rows,
    })
}

impl Spec {
    /// The specimen's height (m): twice its width for compression, its diameter for the disk.
    fn height(&self) -> f64 {
        match self.test {
            Test::UniaxialCompression => 2.0 * self.size_m,
            Test::Brazilian => self.size_m,
        }
    }
}

/// The bonded specimen, relaxed: a packing of the w × height vessel (the disk inscribed in it
/// for the Brazilian test), a bond at every contact.
fn specimen(spec: &Spec) -> Result<Model, String> {
    let w = spec.size_m;
    let pk = &spec.packing;
    scene::validate_packing(pk, w).map_err(|e| e.to_string())?;
    scene::validate_bond(&spec.bond, pk).map_err(|e| e.to_string())?;
    let ps = PackingSpec {
        size: [w, spec.height()],
        radius_min: pk.radius_min_m,
        radius_max: pk.radius_max_m,
        porosity: pk.porosity,
        density: pk.density_kg_per_m3,
        thickness: spec.bond.thickness_m,
        stiffness: pk.generation_stiffness(spec.bond.kn_n_per_m),
        locked_in_stress: pk.locked_in_stress_pa,
        seed: pk.seed,
    };
    let (mut particles, _) = packing::generate(&ps, |_: &str| {});
    if spec.test == Test::Brazilian {
        // The disk inscribed in the square vessel.
        let c = 0.5 * w;
        let keep: Vec<bool> = (0..particles.len())
            .map(|q| {
                let [x, y] = particles.x[q];
                (x - c).hypot(y - c) + particles.r[q] <= c
            })
            .collect();
        particles.retain(&keep);
    }
    let params = scene::bond_params(&spec.bond).map_err(|e| e.to_string())?;
    let mut bonds = Bonds::new(params);
    let mut grid = packing::Grid::new(ps.size, 2.0 * pk.radius_max_m);
    for (a, b) in packing::contacts(
        &particles,
        &mut grid,
        crate::tension::BOND_GAP_FRACTION * pk.radius_min_m,
    ) {
        bonds
            .add(&particles, a, b, spec.bond.thickness_m)
            .map_err(|e| format!("bond {a}-{b}: {e}"))?;
    }
    let mut model = Model::new(particles, bonds, 1.0, spec.damping);
    model.dt = spec.timestep_safety * model.critical_timestep();
    for _ in 0..3000 {
        model.cycle().map_err(|e| e.to_string())?;
    }
    Ok(model)
}

/// The glued platens and the lateral edges whose spread gives ν.
struct Platens {
    /// Surface particles under the top platen (driven) and over the bottom one (fixed).
    top: Vec<usize>,
    bottom: Vec<usize>,
    /// Surface particles of the left and right edges over the middle third of the height.
    left: Vec<usize>,
    right: Vec<usize>,
    /// The edges' distance at the start (m).
    width0: f64,
}

impl Platens {
    /// Glue the platens to the specimen's surface particles (vertical velocity prescribed,
    /// horizontal motion free): over the whole width in compression, over a tenth of the
    /// diameter for the disk (a loading arc of about 11°).
    fn glue(spec: &Spec, p: &mut Particles) -> Platens {
        let (w, height) = (spec.size_m, spec.height());
        let slice = spec.packing.radius_min_m;
        let (lo, hi) = match spec.test {
            Test::UniaxialCompression => (0.0, w),
            Test::Brazilian => (0.45 * w, 0.55 * w),
        };
        let top = packing::surface(p, 1, 1.0, lo, hi, slice);
        let bottom = packing::surface(p, 1, -1.0, lo, hi, slice);
        for &q in top.iter().chain(&bottom) {
            p.fixity[q] = Fixity::DrivenY;
        }
        let (left, right) = (
            packing::surface(p, 0, -1.0, height / 3.0, 2.0 * height / 3.0, slice),
            packing::surface(p, 0, 1.0, height / 3.0, 2.0 * height / 3.0, slice),
        );
        let mut platens = Platens {
            top,
            bottom,
            left,
            right,
            width0: 0.0,
        };
        platens.width0 = platens.width(p);
        platens
    }

    /// The distance between the mean x of the two edges (m).
    fn width(&self, p: &Particles) -> f64 {
        let mean_x =
            |set: &[usize]| set.iter().map(|&q| p.x[q][0]).sum::<f64>() / set.len().max(1) as f64;
        mean_x(&self.right) - mean_x(&self.left)
    }
}

/// Drive the top platen down (after a ramp over two periods of the specimen's first axial
/// mode, T = 4H/c with c = √(E/ρ)) until the stress, past its peak and with bonds failed, falls
/// below the stop fraction, or the displacement reaches 2 % of the height. Returns the curve,
/// the peak stress (Pa) and the displacement there (m).
fn load(
    spec: &Spec,
    model: &mut Model,
    platens: &Platens,
) -> Result<(Vec<CalibrationRow>, f64, f64), String> {
    let (w, height) = (spec.size_m, spec.height());
    let pk = &spec.packing;
    let c = (spec.bond.kn_n_per_m / spec.bond.thickness_m / pk.density_kg_per_m3).sqrt();
    let ramp = ((2.0 * 4.0 * height / c) / model.dt).ceil();
    let every = OUTPUT_EVERY;
    let mut rows: Vec<CalibrationRow> = vec![];
    let (mut disp, mut peak, mut peak_disp) = (0.0f64, 0.0f64, 0.0f64);
    let (mut sum, mut count) = (0.0, 0u64);
    let max_disp = 0.02 * height;
    loop {
        let s = ((model.step + 1) as f64 / ramp).min(1.0);
        let v = -spec.velocity_m_per_s * 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
        for &q in &platens.top {
            model.particles.v[q][1] = v;
        }
        model
            .cycle()
            .map_err(|e| format!("step {}: {e}", model.step))?;
        disp -= v * model.dt;
        // Compressive force on the specimen: the mean of what the two platens carry.
        let f = &model.particles.force;
        let f_top: f64 = platens.top.iter().map(|&q| f[q][1]).sum();
        let f_bottom: f64 = platens.bottom.iter().map(|&q| f[q][1]).sum();
        sum += 0.5 * (f_top - f_bottom);
        count += 1;
        if model.step.is_multiple_of(every) {
            let force = sum / count as f64;
            (sum, count) = (0.0, 0);
            let stress = match spec.test {
                Test::UniaxialCompression => force / (w * spec.bond.thickness_m),
                Test::Brazilian => 2.0 * force / (std::f64::consts::PI * w * spec.bond.thickness_m),
            };
            let lateral = (platens.width(&model.particles) - platens.width0) / platens.width0;
            let t = model.bond_totals();
            rows.push(CalibrationRow {
                step: model.step,
                displacement_m: disp,
                stress_pa: stress,
                lateral_strain: lateral,
                broken_bonds: t.broken,
                softened_bonds: t.softened,
            });
            if stress > peak {
                peak = stress;
                peak_disp = disp;
            }
            let past = disp > 1.2 * peak_disp && stress < spec.stop_fraction * peak;
            if (past && t.broken + t.softened > 0) || disp > max_disp {
                return Ok((rows, peak, peak_disp));
            }
        }
    }
}

/// Young's modulus (Pa) and the Poisson ratio of a compression curve: secants over the
/// pre-peak rows between 10 % and 50 % of the peak stress `peak` (at displacement `peak_disp`),
/// the axial strain over the specimen's `height` (m).
fn elastic_constants(
    rows: &[CalibrationRow],
    peak: f64,
    peak_disp: f64,
    height: f64,
) -> (Option<f64>, Option<f64>) {
    let pre: Vec<&CalibrationRow> = rows
        .iter()
        .take_while(|r| r.displacement_m <= peak_disp)
        .collect();
    let at = |frac: f64| pre.iter().find(|r| r.stress_pa >= frac * peak).copied();
    if let (Some(a), Some(b)) = (at(0.1), at(0.5)) {
        let de = (b.displacement_m - a.displacement_m) / height;
        if de > 0.0 {
            return (
                Some((b.stress_pa - a.stress_pa) / de),
                Some((b.lateral_strain - a.lateral_strain) / de),
            );
        }
    }
    (None, None)
}
