//! The plan of a `dembond paper` command: its cases, their runs and the time they are expected
//! to take, said before anything runs.
//!
//! Each run's time is estimated from its size by a cost per unit fitted to earlier runs of the
//! cases' defaults on a 2-core machine (one run per core): a beam's particles × steps grow as
//! (D/R̄)³ and its steps as 1/velocity; a calibration test's as (size/R̄)³; the tension run's as
//! its particles × steps. A stage's time is then the schedule of its runs, largest first, over
//! the worker threads. These are estimates: a busy or a faster machine differs, and a beam's
//! steps depend on how it breaks.

use super::*;
use crate::progress;
use dembond_engine::calibration as cal;
use dembond_engine::scene::Scene;

/// Seconds per unit of (D/R̄)³ of a contact-bond beam at the studies' velocity: fitted to the
/// default size dependency's and size effect's contact-bond beams (0.5 mm at D = 12.7 … 101.6
/// mm, 0.5 … 1 mm at D = 100 mm; 1 to 1,040 s each).
const CONTACT_BEAM_S: f64 = 8e-5;

/// Seconds per unit of (D/R̄)³ of a softening beam at the studies' velocity, the slow platen
/// after the first break included: fitted to the default size effect's 24 softening beams
/// (D/R̄ = 150, 270 … 1,480 s each) and the size dependency's exponential ones.
const SOFTENING_BEAM_S: f64 = 1.6e-4;

/// Seconds per unit of (size/R̄)³ of a calibration test (the default calibration: six tests of
/// size/R̄ = 100 in 164 s on two cores).
pub(crate) const CALIBRATION_TEST_S: f64 = 5.5e-5;

/// Wall time of the embedded tension scene's run (s): its loading, 738,707 steps of its 4,172
/// particles, took 570 s; its generation about 30 more.
const TENSION_RUN_S: f64 = 600.0;

/// One of the paper's cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// Uniaxial tension, section 3.2.
    Tension,
    /// Particle-size dependency, section 3.3.
    SizeDependency,
    /// Calibration, section 4.1.
    Calibration,
    /// Size effect, sections 4.2–4.4.
    SizeEffect,
}

impl Case {
    /// Every case, in the order `paper all` runs them.
    pub const ALL: [Case; 4] = [
        Case::Tension,
        Case::SizeDependency,
        Case::Calibration,
        Case::SizeEffect,
    ];

    /// The case's folder under `paper all`'s output, and its progress stage's name.
    pub fn folder(self) -> &'static str {
        match self {
            Case::Tension => "tension",
            Case::SizeDependency => "size_dependency",
            Case::Calibration => "calibration",
            Case::SizeEffect => "size_effect",
        }
    }

    /// What it is, with its section of the paper.
    pub fn title(self) -> &'static str {
        match self {
            Case::Tension => "uniaxial tension (section 3.2)",
            Case::SizeDependency => "particle-size dependency (section 3.3)",
            Case::Calibration => "calibration (section 4.1)",
            Case::SizeEffect => "size effect (sections 4.2-4.4)",
        }
    }
}

/// Expected wall time of a beam run (s), one run per core.
pub(crate) fn beam_seconds(s: &BendingScene) -> f64 {
    let r = 0.5 * (s.packing.radius_min_m + s.packing.radius_max_m);
    let particles = match &s.graded {
        Some(g) => {
            let band = g.band_width_over_depth / s.specimen.length_over_depth;
            let coarse = 0.5 * (g.coarse_radius_min_m + g.coarse_radius_max_m);
            band + (1.0 - band) * (r / coarse).powi(2)
        }
        None => 1.0,
    };
    let softens = LawKind::from_key(&s.bond.law).is_some_and(|k| k.softens());
    let per_unit = if softens {
        SOFTENING_BEAM_S
    } else {
        CONTACT_BEAM_S
    };
    // Steps grow less than 1/v: the start's ramp lasts two bending periods whatever the
    // velocity (the quick size dependency's contact-bond beam: 28,800, 46,000 and 81,600 steps
    // at 0.02, 0.01 and 0.005 m/s).
    let rate = STUDY_VELOCITY_M_PER_S / s.loading.velocity_m_per_s.max(f64::MIN_POSITIVE);
    per_unit * particles * (s.specimen.depth_m / r).powi(3) * rate.powf(0.75)
}

/// Expected wall time of a calibration test (s).
pub(crate) fn calibration_seconds(spec: &cal::Spec) -> f64 {
    let r = 0.5 * (spec.packing.radius_min_m + spec.packing.radius_max_m);
    let rate = STUDY_VELOCITY_M_PER_S / spec.velocity_m_per_s.max(f64::MIN_POSITIVE);
    CALIBRATION_TEST_S * (spec.size_m / r).powi(3) * rate
}

/// Expected wall time of a tension run (s): its particles (from its area, porosity and radii)
/// × its steps (its time step scales as R_min √(ρ/K_n)), against the embedded scene's run.
pub fn tension_seconds(s: &Scene) -> f64 {
    let d = Scene::parse(dembond_engine::scene::UNIAXIAL_TENSION).expect("embedded scene");
    let particles = |s: &Scene| {
        let r = 0.5 * (s.packing.radius_min_m + s.packing.radius_max_m);
        s.specimen.length_m * s.specimen.width_m * (1.0 - s.packing.porosity) / (r * r)
    };
    let dt = |s: &Scene| {
        s.packing.radius_min_m * (s.packing.density_kg_per_m3 / s.bond.kn_n_per_m).sqrt()
    };
    let steps = (d.loading.velocity_m_per_s / s.loading.velocity_m_per_s) * (dt(&d) / dt(s));
    TENSION_RUN_S * particles(s) / particles(&d) * steps
}

/// The time (s) of runs of these `seconds` each over `workers`, the largest first, each worker
/// taking the next run when it is free.
pub(crate) fn schedule(seconds: &[f64], workers: usize) -> f64 {
    let mut sorted = seconds.to_vec();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let mut load = vec![0.0f64; workers.max(1)];
    for s in sorted {
        let free = (0..load.len())
            .min_by(|&a, &b| load[a].total_cmp(&load[b]))
            .expect("a worker");
        load[free] += s;
    }
    load.into_iter().fold(0.0, f64::max)
}

/// A case's plan: how many runs of what, and the expected time (s).
#[derive(Clone, Debug)]
pub struct CasePlan {
    /// Which case.
    pub case: Case,
    /// Its runs.
    pub runs: usize,
    /// What they are ("beams", "tests", "run").
    pub unit: &'static str,
    /// Expected wall time (s).
    pub seconds: f64,
}

/// The plan of `case` with `opts`.
pub fn plan(case: Case, opts: &StudyOptions) -> CasePlan {
    let workers = rayon::current_num_threads();
    let (runs, unit, seconds) = match case {
        Case::Tension => {
            let text = match opts.quick {
                true => dembond_engine::scene::quick(dembond_engine::scene::UNIAXIAL_TENSION),
                false => dembond_engine::scene::UNIAXIAL_TENSION.to_string(),
            };
            let scene = Scene::parse(&text).expect("the embedded scene parses");
            (1, "run", tension_seconds(&scene))
        }
        Case::SizeDependency => {
            let jobs = size_dependency_jobs(opts);
            let s: Vec<f64> = jobs.iter().map(|j| beam_seconds(&j.scene)).collect();
            (jobs.len(), "beams", schedule(&s, workers))
        }
        Case::Calibration => {
            let specs = calibration_specs(opts);
            let s: Vec<f64> = specs.iter().map(calibration_seconds).collect();
            (specs.len(), "tests", schedule(&s, workers))
        }
        Case::SizeEffect => {
            let (jobs, calibrations) = size_effect_jobs(opts);
            let s: Vec<f64> = jobs.iter().map(|j| beam_seconds(&j.scene)).collect();
            (jobs.len(), "beams", schedule(&s, workers) + calibrations)
        }
    };
    CasePlan {
        case,
        runs,
        unit,
        seconds,
    }
}

/// Say the plan of `cases` with `opts` (unless quiet): each case's runs and expected time, and
/// the total. Returns the plans.
pub fn announce(cases: &[Case], opts: &StudyOptions) -> Vec<CasePlan> {
    let plans: Vec<CasePlan> = cases.iter().map(|&c| plan(c, opts)).collect();
    if opts.quiet {
        return plans;
    }
    let total: f64 = plans.iter().map(|p| p.seconds).sum();
    let workers = rayon::current_num_threads();
    eprintln!(
        "dembond: plan{}, into {} (times are estimates for {workers} worker thread{}, from \
         earlier runs of the defaults on 2 cores):",
        if opts.quick { " (quick variant)" } else { "" },
        opts.out.display(),
        if workers == 1 { "" } else { "s" },
    );
    for p in &plans {
        eprintln!(
            "dembond:   {}: {} {}, about {}",
            p.case.title(),
            p.runs,
            p.unit,
            progress::eta(p.seconds)
        );
    }
    if plans.len() > 1 {
        eprintln!("dembond:   total: about {}", progress::eta(total));
    }
    plans
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_scheduled_largest_first_over_the_workers() {
        assert_eq!(schedule(&[1.0, 3.0, 2.0, 2.0], 2), 4.0);
        assert_eq!(schedule(&[5.0, 1.0], 1), 6.0);
        assert_eq!(schedule(&[], 2), 0.0);
    }

    #[test]
    fn the_embedded_tension_run_is_its_measured_time() {
        let s = Scene::parse(dembond_engine::scene::UNIAXIAL_TENSION).unwrap();
        assert!((tension_seconds(&s) - TENSION_RUN_S).abs() < 1e-9);
        let q = Scene::parse(&dembond_engine::scene::quick(
            dembond_engine::scene::UNIAXIAL_TENSION,
        ))
        .unwrap();
        // 0.16 of the area, the same steps.
        assert!((tension_seconds(&q) / TENSION_RUN_S - 0.16).abs() < 1e-9);
    }
}
