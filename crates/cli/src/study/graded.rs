//! The graded-packing study (issue 6): fine particles only in a band around the ligament,
//! coarse ones elsewhere, against the uniform fine beam whose band the graded beams share: the
//! peak-load error against wall time, over band widths, with and without the seams bonded
//! (`graded.seam_bond_gap`), a graded packing generated on its own, and uniform coarse beams.

use super::{Point, Study};
use crate::paper::{self, SharedPacking, StudyOptions};
use dembond::laws::LawKind;
use dembond_engine::bending::{self, BendingResult, BendingScene, Graded};
use dembond_engine::packing;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// Specimens (seeds) of the full graded study. One specimen hid the bias of a narrow band: on
/// seed 1 a band 0.5 D wide came within 1.9 % of the uniform peak, on ten seeds it is 7.7 % low.
pub const GRADED_SEEDS: u64 = 4;

/// A band: its width / D, and `Graded::seam_bond_gap` where the seams are bonded across gaps.
type Band = (f64, Option<f64>);

/// One specimen's shared packings (the uniform fine one, then one graded packing per band cut
/// from it) and the time each took to generate (s).
type Built = (Vec<SharedPacking>, Vec<f64>);

/// A job with the specimen (seed) and the setting it runs.
type Keyed = (u64, usize, paper::Job);

/// The study's jobs, the packings they share and each job's packing generation time (s).
struct Jobs {
    packings: Vec<SharedPacking>,
    gen_s: Vec<f64>,
    jobs: Vec<Keyed>,
}

/// The study's beams: depth, fine and coarse mean radii (m), the bands, the specimens and the
/// band of the graded packing generated on its own.
struct Plan {
    d: f64,
    r_fine: f64,
    r_coarse: f64,
    widths: Vec<Band>,
    seeds: Vec<u64>,
    own_width: f64,
}

impl Plan {
    /// A D = 100 mm beam (50 mm when quick), exponential law with the size-dependency
    /// parameters.
    fn new(quick: bool) -> Plan {
        let (d, r_fine, r_coarse, widths): (f64, f64, f64, Vec<Band>) = if quick {
            (
                0.05,
                1.0e-3,
                2.0e-3,
                vec![(0.4, None), (0.4, Some(1.2)), (3.9, None)],
            )
        } else {
            (
                0.1,
                0.75e-3,
                2.0e-3,
                vec![
                    (0.2, None),
                    (0.3, Some(1.2)),
                    (0.5, None),
                    (0.5, Some(0.6)),
                    (0.5, Some(1.2)),
                    (1.0, None),
                    (1.0, Some(1.2)),
                    (1.5, None),
                ],
            )
        };
        Plan {
            d,
            r_fine,
            r_coarse,
            widths,
            seeds: (1..=if quick { 1 } else { GRADED_SEEDS }).collect(),
            own_width: if quick { 0.4 } else { 0.5 },
        }
    }

    /// The uniform fine and uniform coarse beams of specimen `seed`.
    fn scenes(&self, seed: u64) -> (BendingScene, BendingScene) {
        let law = LawKind::ExponentialSoftening;
        let mut fine = paper::size_dependency_scene(law, self.d, self.r_fine);
        let mut coarse = paper::size_dependency_scene(law, self.d, self.r_coarse);
        // Hinged supports for all: a glued punch's window is at least 4 R_max wide, so coarse
        // supports would clamp the beam more than fine ones (see `Beam::supports`).
        for s in [&mut fine, &mut coarse] {
            s.specimen.hinge();
            s.packing.seed = seed;
        }
        (fine, coarse)
    }

    /// The settings, in the order of the table, with their knob (the band's width / D): the
    /// uniform fine reference, the graded beams that share its band, the graded beam generated
    /// on its own, the uniform coarse beam.
    fn settings(&self) -> Vec<(String, f64)> {
        let mut settings: Vec<(String, f64)> = vec![("uniform_fine".into(), 0.0)];
        settings.extend(self.widths.iter().map(|&(w, gap)| {
            let label = match gap {
                Some(g) => format!("graded_w{w}_gap{g}"),
                None => format!("graded_w{w}"),
            };
            (label, w)
        }));
        settings.push((format!("graded_own_w{}", self.own_width), self.own_width));
        settings.push(("uniform_coarse".into(), 0.0));
        settings
    }

    /// Per specimen: the uniform fine packing, then one graded packing per band cut from it
    /// (generated in parallel over the specimens), with the time each took.
    fn packings(&self) -> Vec<Result<Built, String>> {
        self.seeds
            .par_iter()
            .with_max_len(1)
            .map(|&seed| {
                let quiet = &mut |_: &str| {};
                let (fine, coarse) = self.scenes(seed);
                let start = Instant::now();
                let (fine_p, fine_report) = bending::generate_packing(&fine, quiet);
                let mut gen_s = vec![start.elapsed().as_secs_f64()];
                let mut packings = vec![(fine_p.clone(), fine_report)];
                for &w in &self.widths {
                    let scene = graded_scene(&fine, &coarse, w)?;
                    let band = scene.fine_band().expect("graded");
                    let pk = &scene.packing;
                    let core = packing::band_of(
                        &fine_p,
                        band,
                        0.0,
                        pk.density_kg_per_m3,
                        scene.bond.thickness_m,
                    );
                    let start = Instant::now();
                    packings.push(bending::graded_packing(&scene, &core, quiet));
                    gen_s.push(start.elapsed().as_secs_f64());
                }
                Ok((packings, gen_s))
            })
            .collect()
    }

    /// The jobs of every specimen, keyed by (seed, setting), on the shared packings `built`
    /// (flattened into the list returned, with their generation times per job; NaN for the
    /// beams that generate their own packing inside the run).
    fn jobs(
        &self,
        settings: &[(String, f64)],
        built: Vec<Result<Built, String>>,
    ) -> Result<Jobs, String> {
        let mut packings = vec![];
        let mut gen_s = vec![];
        let mut jobs = vec![];
        for (&seed, b) in self.seeds.iter().zip(built) {
            let (p, g) = b?;
            let first = packings.len();
            packings.extend(p);
            let (fine, coarse) = self.scenes(seed);
            // Seed 1 keeps the one-specimen study's run names.
            let tag = if seed == 1 {
                String::new()
            } else {
                format!("_seed{seed}")
            };
            let name = |k: usize| format!("{}{tag}", settings[k].0);
            jobs.push((
                seed,
                0,
                paper::Job::new(name(0), fine.clone()).on_packing(first),
            ));
            gen_s.push(g[0]);
            for (i, &w) in self.widths.iter().enumerate() {
                let scene = graded_scene(&fine, &coarse, w)?;
                jobs.push((
                    seed,
                    i + 1,
                    paper::Job::new(name(i + 1), scene).on_packing(first + i + 1),
                ));
                gen_s.push(g[i + 1]);
            }
            // The graded packing as a user makes it, and the uniform coarse beam, with their own
            // packings (generated inside the run: their wall time includes the generation).
            let k = self.widths.len() + 1;
            let own = graded_scene(&fine, &coarse, (self.own_width, None))?;
            jobs.push((seed, k, paper::Job::new(name(k), own)));
            jobs.push((seed, k + 1, paper::Job::new(name(k + 1), coarse)));
            gen_s.extend([f64::NAN, f64::NAN]);
        }
        Ok(Jobs {
            packings,
            gen_s,
            jobs,
        })
    }

    /// The study's note for its report.
    fn note(&self) -> String {
        format!(
            "A D = {} mm beam, exponential law with the size-dependency parameters, loaded at {} \
             m/s, fine R = {} mm, coarse R = {} mm (R_max/R_min = 1.6), {} specimen(s) (seeds \
             1–{}). Reference: each specimen's uniform fine beam (its own error is zero, so it \
             is not charted); a setting's error is |mean over the specimens of its peak / its \
             specimen's uniform fine peak − 1|, with the standard error of that mean. \
             `graded_wW`: the reference packing's disks with centres in a band W·D wide centred \
             on mid-span, the rest of the beam refilled with coarse disks (the same fine disks \
             carry the crack, so the error is the coarse far field's and its interface's alone). \
             `graded_wW_gapG`: the same, with the pairs across the band's edges also bonded \
             where their gap is below G times the smaller radius (`graded.seam_bond_gap`: the \
             edges, where the coarse disks were packed against the band as against a rough \
             wall, are seams with fewer contacts). \
             `graded_own_wW`: a graded packing generated on its own, with its own fine band (its \
             error includes the packing scatter). `uniform_coarse`: coarse disks everywhere \
             (packing scatter too). Wall times are the runs' (bonds, relaxation, loading), means \
             over the specimens; the generation of the shared packings is listed apart, the own \
             packings' is inside their wall time.",
            self.d * 1e3,
            paper::STUDY_VELOCITY_M_PER_S,
            self.r_fine * 1e3,
            self.r_coarse * 1e3,
            self.seeds.len(),
            self.seeds.len()
        )
    }
}

/// The fine beam `fine` made graded: its disks in the band `(w, seam_bond_gap)`, the coarse
/// beam's radii elsewhere.
fn graded_scene(
    fine: &BendingScene,
    coarse: &BendingScene,
    (w, seam_bond_gap): Band,
) -> Result<BendingScene, String> {
    let mut s = fine.clone();
    s.graded = Some(Graded {
        band_width_over_depth: w,
        coarse_radius_min_m: coarse.packing.radius_min_m,
        coarse_radius_max_m: coarse.packing.radius_max_m,
        seam_bond_gap,
    });
    s.validate().map(|_| s).map_err(|e| e.to_string())
}

/// Every job's run, keyed by (seed, setting), with its packing's generation time (s).
struct Runs {
    keys: Vec<(u64, usize)>,
    results: Vec<Result<BendingResult, String>>,
    gen_s: Vec<f64>,
}

impl Runs {
    /// The run of specimen `seed` at setting `k`: its index in the lists.
    fn index(&self, seed: u64, k: usize) -> Option<usize> {
        self.keys.iter().position(|&key| key == (seed, k))
    }

    /// Each specimen's uniform fine peak is the reference of that specimen's settings.
    fn reference(&self, seed: u64) -> Result<&BendingResult, String> {
        let k = self.index(seed, 0).expect("a reference per seed");
        self.results[k]
            .as_ref()
            .map_err(|e| format!("uniform fine beam, seed {seed}: {e}"))
    }

    /// The point of setting `k` (`label`, knob `setting`) over the specimens `seeds`: the mean of
    /// each specimen's peak over its reference and its standard error, the means of the other
    /// figures; the specimens whose run failed are counted in the label.
    fn point(&self, label: &str, setting: f64, k: usize, seeds: &[u64]) -> Result<Point, String> {
        let mut runs = vec![]; // (result, its specimen's reference)
        let mut failed = vec![];
        for &seed in seeds {
            let i = self.index(seed, k).expect("a run per setting");
            match &self.results[i] {
                Ok(r) => runs.push((r, self.reference(seed)?)),
                Err(e) => failed.push(format!("seed {seed}: {e}")),
            }
        }
        if runs.is_empty() {
            return Ok(Point {
                label: label.to_string(),
                setting,
                error: f64::NAN,
                cost: f64::NAN,
                extra: vec![],
                failed: Some(failed.join("; ")),
            });
        }
        let n = runs.len() as f64;
        let mean = |f: &dyn Fn(&BendingResult, &BendingResult) -> f64| {
            runs.iter().map(|(r, u)| f(r, u)).sum::<f64>() / n
        };
        let ratios: Vec<f64> = runs
            .iter()
            .map(|(r, u)| r.peak_load_n / u.peak_load_n)
            .collect();
        let ratio = ratios.iter().sum::<f64>() / n;
        let se = if runs.len() > 1 {
            (ratios.iter().map(|x| (x - ratio).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt()
        } else {
            f64::NAN
        };
        let generation: Vec<f64> = seeds
            .iter()
            .filter_map(|&seed| {
                let i = self.index(seed, k)?;
                self.results[i].is_ok().then(|| self.gen_s[i])
            })
            .collect();
        let mut point = Point {
            label: label.to_string(),
            setting,
            error: (ratio - 1.0).abs(),
            cost: mean(&|r, _| r.wall_s),
            extra: vec![
                ("peak / uniform fine peak (mean)".into(), ratio),
                ("standard error of that mean".into(), se),
                ("specimens".into(), n),
                ("peak load (N)".into(), mean(&|r, _| r.peak_load_n)),
                ("K_IC (MPa m^0.5)".into(), mean(&|r, _| r.kic_mpa_sqrt_m)),
                ("particles".into(), mean(&|r, _| r.n_particles as f64)),
                (
                    "K/U before the peak (largest)".into(),
                    runs.iter()
                        .map(|(r, _)| r.kinetic_over_elastic_max_prepeak)
                        .fold(0.0, f64::max),
                ),
                (
                    "packing generation (s)".into(),
                    generation.iter().sum::<f64>() / generation.len().max(1) as f64,
                ),
                (
                    "wall time / uniform fine".into(),
                    mean(&|r, u| r.wall_s / u.wall_s),
                ),
            ],
            failed: None,
        };
        if !failed.is_empty() {
            point.label += &format!(" ({} rejected)", failed.len());
        }
        Ok(point)
    }
}

/// The graded-packing study: a D = 100 mm beam (50 mm when quick), exponential law with the
/// size-dependency parameters. The reference is the uniform fine beam; the graded beams keep the
/// fine particles of its packing within bands of several widths around mid-span and fill the
/// rest with coarse particles, so the crack runs through the same fine disks and the comparison
/// is free of packing scatter. Also run: a graded packing generated on its own (its own fine
/// band, as a user would make it), and uniform beams of the coarse radius. The full study does
/// this for [`GRADED_SEEDS`] specimens and charts the mean of each setting's peak over its own
/// specimen's uniform fine peak (the quick one, for one).
pub fn graded(out: &Path, quick: bool) -> Result<Study, String> {
    let plan = Plan::new(quick);
    let settings = plan.settings();
    let Jobs {
        packings,
        gen_s,
        jobs,
    } = plan.jobs(&settings, plan.packings())?;
    let opts = StudyOptions {
        out: out.to_path_buf(),
        quiet: true,
        ..StudyOptions::default()
    };
    // One failed run (a packing that could not be built) is listed, not fatal.
    let keys: Vec<(u64, usize)> = jobs.iter().map(|(s, k, _)| (*s, *k)).collect();
    let results: Vec<Result<BendingResult, String>> = jobs
        .into_par_iter()
        .with_max_len(1)
        .map(|(_, _, j)| {
            paper::run_jobs("graded", vec![j.with_picture()], &packings, &opts)
                .map(|mut v| v.remove(0))
        })
        .collect();
    let runs = Runs {
        keys,
        results,
        gen_s,
    };
    let points = settings
        .iter()
        .enumerate()
        .map(|(k, (label, setting))| runs.point(label, *setting, k, &plan.seeds))
        .collect::<Result<_, _>>()?;
    Ok(Study {
        key: "graded",
        title: "Graded packing, three-point bending: peak-load error against cost".into(),
        error_label: "peak-load error vs the uniform fine beam".into(),
        cost_label: "wall time (s)".into(),
        points,
        notes: vec![plan.note()],
    })
}
