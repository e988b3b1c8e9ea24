//! Loading a beam (sections 3.3 and 4): the platen driven down at the scene's velocity after a
//! smooth start, slowed after the first ligament break for the softening laws, the load
//! averaged over each output interval, until the load has fallen past its peak.

use super::peak::Peak;
use super::{build, Beam2d, BendingResult, BendingRow, BendingScene, Snapshot};
use crate::model::Model;
use crate::scene;
use crate::{fracture, model};

/// A run also stops once failed bonds exist and the deflection exceeds this multiple of the
/// deflection at the peak (the brittle contact bond's load rings about a mean after its first
/// break and need not fall below the stop fraction for a long while).
pub const POST_PEAK_DEFLECTION_FACTOR: f64 = 3.0;

/// Period (s) of the first bending mode of the simply supported beam, T = 2π/ω₁ with
/// ω₁ = (π/S)²√(EI/(ρA)), estimated with E = K_n/t and the packing's solid density.
pub fn bending_period(scene: &BendingScene) -> f64 {
    let d = scene.specimen.depth_m;
    let span = scene.specimen.span_over_depth * d;
    let e = scene.bond.kn_n_per_m / scene.bond.thickness_m;
    let rho = scene.packing.density_kg_per_m3 * (1.0 - scene.packing.porosity);
    let omega = (std::f64::consts::PI / span).powi(2) * (e * d * d / (12.0 * rho)).sqrt();
    2.0 * std::f64::consts::PI / omega
}

/// The factor on the platen's velocity at loading step `step` (time step `dt`): 1 until
/// `break_step`, then down to 1/`scene.loading.slow_after_break` by a half-cosine ramp over one
/// period of the first bending mode.
fn slow_down(scene: &BendingScene, dt: f64, break_step: Option<u64>, step: u64) -> f64 {
    let f = scene.loading.slow_after_break;
    let Some(b) = break_step else { return 1.0 };
    if f <= 1.0 {
        return 1.0;
    }
    let s = ((step.saturating_sub(b)) as f64 * dt / bending_period(scene)).min(1.0);
    1.0 - (1.0 - 1.0 / f) * 0.5 * (1.0 - (std::f64::consts::PI * s).cos())
}

/// A finished run: the result, the model at the end and the snapshot at the peak.
pub struct Finished {
    /// Figures and curve.
    pub result: BendingResult,
    /// The model at the end.
    pub model: Model,
    /// Positions and bond states at the output row of the peak.
    pub at_peak: Snapshot,
}

/// Build and load a beam until the stop criterion. `progress` receives short status lines.
pub fn run(scene: &BendingScene, progress: &mut dyn FnMut(&str)) -> Result<Finished, String> {
    let start = std::time::Instant::now();
    let beam = build(scene, progress)?;
    load(scene, beam, start, progress)
}

/// The platen's vertical velocity (m/s, downwards negative) at loading step `step` (from 1) with
/// time step `dt`: the scene's velocity reached by a half-cosine ramp over `loading.ramp_steps`
/// (0: two periods of the first bending mode), so that the beam starts without a shock.
pub fn platen_velocity(scene: &BendingScene, dt: f64, step: u64) -> f64 {
    let l = &scene.loading;
    let ramp_steps = match l.ramp_steps {
        0 => (2.0 * bending_period(scene) / dt).ceil() as u64,
        n => n,
    };
    let s = (step as f64 / ramp_steps as f64).min(1.0);
    let ramp = 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
    -l.velocity_m_per_s * ramp
}

/// What the loading measures on a beam: the platen's load and the crack mouth's opening.
struct Gauge {
    /// Platen particles.
    platen: Vec<usize>,
    /// The two particles either side of the notch mouth (left, right).
    mouth: [usize; 2],
    /// Estimated critical time step (s), for the stability check.
    critical_dt: f64,
    /// The mouth particles' x at the start of loading (m).
    x0: [f64; 2],
    /// Elastic energy at the start of loading (J).
    elastic0: f64,
    /// Report thickness over the model's (the loads are reported for 13 mm).
    t_report: f64,
}

impl Gauge {
    /// The platen's load (N per m of thickness): the bonds' vertical force on its particles.
    fn load(&self, m: &Model) -> f64 {
        self.platen
            .iter()
            .map(|&q| m.particles.force[q][1])
            .sum::<f64>()
    }

    /// The curve row of `m` at platen deflection `deflection` (m) and mean load `load` (N/m).
    fn row(&self, m: &Model, deflection: f64, load: f64) -> BendingRow {
        let t = m.bond_totals();
        let p = &m.particles;
        let mouth = self.mouth;
        let cmod = (p.x[mouth[1]][0] - p.x[mouth[0]][0]) - (self.x0[1] - self.x0[0]);
        BendingRow {
            step: m.step,
            deflection_m: deflection,
            cmod_m: cmod,
            load_n: load * self.t_report,
            load_per_thickness_n_per_m: load,
            external_work_j: m.energy.external_work,
            elastic_energy_j: t.elastic - self.elastic0,
            g_micro_j: t.fracture,
            friction_work_j: t.friction,
            damping_work_j: m.energy.damping_work,
            kinetic_energy_j: p.kinetic_energy(),
            broken_bonds: t.broken,
            softened_bonds: t.softened,
        }
    }
}

/// A loaded beam: its curve, its peak and whether the load fell below the stop fraction.
struct Loaded {
    rows: Vec<BendingRow>,
    peak: Peak,
    completed: bool,
}

/// Load a built beam until the stop criterion; `start` is when its generation began. What a
/// user must know about the run is in its result (`warnings`, `mechanism`), for the caller to
/// say.
pub fn load(
    scene: &BendingScene,
    beam: Beam2d,
    start: std::time::Instant,
    progress: &mut dyn FnMut(&str),
) -> Result<Finished, String> {
    let Beam2d {
        mut model,
        platen,
        mouth,
        critical_dt,
        ..
    } = beam;
    let gauge = Gauge {
        platen,
        mouth,
        critical_dt,
        x0: [
            model.particles.x[mouth[0]][0],
            model.particles.x[mouth[1]][0],
        ],
        elastic0: model.bond_totals().elastic,
        t_report: scene.specimen.report_thickness_m / scene.bond.thickness_m,
    };
    let loaded = drive(scene, &mut model, &gauge, progress)?;
    let (result, at_peak) = result(scene, &model, loaded, start);
    Ok(Finished {
        result,
        model,
        at_peak,
    })
}

/// Drive the platen of `model` until the load, past its peak, falls below the stop fraction
/// (once bonds have failed: an early dip of the load while the beam gathers speed is not a
/// peak), or the deflection reaches its limit.
fn drive(
    scene: &BendingScene,
    model: &mut Model,
    gauge: &Gauge,
    progress: &mut dyn FnMut(&str),
) -> Result<Loaded, String> {
    let d = scene.specimen.depth_m;
    let mid = 0.5 * scene.length();
    let l = &scene.loading;
    let every = scene.integration.output_every;
    let softening = scene::law_kind(&scene.bond).is_ok_and(|k| k.softens());
    let mut peak = Peak::new(softening);
    let mut deflection = 0.0;
    let (mut load_sum, mut load_count) = (0.0, 0u64);
    let mut rows = vec![gauge.row(model, 0.0, gauge.load(model))];
    loop {
        let v = platen_velocity(scene, model.dt, model.step + 1)
            * if softening {
                slow_down(scene, model.dt, peak.break_step, model.step + 1)
            } else {
                1.0
            };
        for &q in &gauge.platen {
            model.particles.v[q][1] = v;
        }
        model
            .cycle()
            .map_err(|e| format!("step {}: {e}", model.step))?;
        deflection -= v * model.dt;
        // The load is the mean over each output interval (a load cell's bandwidth): single
        // steps carry the particle-scale vibrations that a brittle break sets off.
        load_sum += gauge.load(model);
        load_count += 1;
        let too_far = deflection >= l.max_deflection_m;
        let mut done = false;
        if model.step.is_multiple_of(every) || too_far {
            model.check_stable(gauge.elastic0, gauge.critical_dt)?;
            let load = load_sum / load_count as f64;
            (load_sum, load_count) = (0.0, 0);
            let r = gauge.row(model, deflection, load);
            peak.observe(model, &r, load, mid, d);
            let post =
                deflection > 1.2 * peak.deflection && load < l.stop_force_fraction * peak.load;
            let far_past =
                peak.load > 0.0 && deflection > POST_PEAK_DEFLECTION_FACTOR * peak.deflection;
            done = (post || far_past) && r.failed();
            rows.push(r);
            if model.step.is_multiple_of(20 * every) {
                progress(&format!(
                    "step {}: deflection {:.4} mm, load {:.1} N ({:.0} % of peak)",
                    model.step,
                    deflection * 1e3,
                    load * gauge.t_report,
                    100.0 * load / peak.load.max(f64::MIN_POSITIVE)
                ));
            }
        }
        if done || too_far {
            return Ok(Loaded {
                rows,
                peak,
                completed: done,
            });
        }
    }
}

/// The figures of a loaded beam (`model` at the end), generation and loading having taken the
/// time since `start`, and the snapshot at its peak.
fn result(
    scene: &BendingScene,
    model: &Model,
    loaded: Loaded,
    start: std::time::Instant,
) -> (BendingResult, Snapshot) {
    let (d, a) = (scene.specimen.depth_m, scene.notch());
    let mid = 0.5 * scene.length();
    let l = &scene.loading;
    let t_report = scene.specimen.report_thickness_m / scene.bond.thickness_m;
    let Loaded {
        rows,
        peak,
        completed,
    } = loaded;
    let peak_load = peak.load * t_report;
    let report_t = scene.specimen.report_thickness_m;
    let kinetic_ratio = model::kinetic_ratio_before_peak(
        &rows,
        |r| r.deflection_m <= peak.deflection,
        |r| r.load_per_thickness_n_per_m > 0.5 * peak.load,
    );
    let last = *rows.last().expect("rows");
    let snapshot = &peak.snapshot;
    let at_peak = super::crack_extent(model, &snapshot.x, &snapshot.states, mid, a, d);
    let result = BendingResult {
        law: scene.bond.law.clone(),
        depth_m: d,
        mean_radius_m: 0.5 * (scene.packing.radius_min_m + scene.packing.radius_max_m),
        seed: scene.packing.seed,
        peak_load_n: peak_load,
        max_load_n: peak.max_load * t_report,
        peak_deflection_m: peak.deflection,
        peak_cmod_m: peak.cmod,
        kic_mpa_sqrt_m: 1e-6 * fracture::kic_three_point_bending(peak_load, report_t, d, a),
        nominal_strength_mpa: 1e-6 * fracture::nominal_strength(peak_load, d, report_t),
        at_peak,
        external_work_j: last.external_work_j,
        g_micro_j: last.g_micro_j,
        kinetic_over_elastic_max_prepeak: kinetic_ratio,
        warnings: model::loading_rate_warning(kinetic_ratio, l.velocity_m_per_s)
            .into_iter()
            .collect(),
        completed,
        mechanism: super::mechanism(&rows, peak_load, l.stop_force_fraction),
        n_particles: model.particles.len(),
        n_bonds: model.bonds.len(),
        steps: model.step,
        dt_s: model.dt,
        wall_s: start.elapsed().as_secs_f64(),
        rows,
    };
    (result, peak.snapshot)
}
