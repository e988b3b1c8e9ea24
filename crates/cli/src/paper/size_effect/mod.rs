//! The size effect (sections 4.2–4.4, Table 4, Figs. 14–16): the peak loads of geometrically
//! similar beams of four heights for the three laws, beside the experiment.
//!
//! This file holds the study's result and how it is gathered from the runs; `plan.rs` the
//! beams and their parameters, `calibrate.rs` the optional calibrations of the stiffnesses and
//! strengths to Table 2, `figures.rs` the CSV and charts, `report.rs` the report.

use super::*;

mod calibrate;
mod figures;
mod plan;
mod report;

pub use calibrate::*;
use plan::{Parameters, Plan};

/// Result of the size-effect study (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct SizeEffect {
    /// Heights D (m).
    pub heights_m: Vec<f64>,
    /// The beams' supports (`punch` or `hinge`).
    pub supports: String,
    /// Graded packings: the fine band's width / D (`None`: uniform packings).
    pub graded_band_over_depth: Option<f64>,
    /// How much coarser the coarse part of a graded beam is.
    pub graded_coarsening: f64,
    /// The stiffnesses calibrated to Table 2's E and ν, per law (`None`: Table 3's).
    pub stiffness_calibration: Option<BTreeMap<String, StiffnessCalibration>>,
    /// The strengths calibrated to Table 2's f_t, per law (`None`: Table 3's).
    pub strength_calibration: Option<BTreeMap<String, StrengthCalibration>>,
    /// Seeds (specimens) per height.
    pub seeds: Vec<u64>,
    /// Peak loads (N, t = 13 mm) per law: heights × seeds.
    pub peak_loads_n: BTreeMap<String, Vec<Vec<f64>>>,
    /// The paper's average error of Table 4 (N) per law.
    pub average_error_n: BTreeMap<String, f64>,
    /// K_IC (MPa·√m) from each peak load, Eq. (19): heights × seeds.
    pub kic_mpa_sqrt_m: BTreeMap<String, Vec<Vec<f64>>>,
    /// Nominal strength σ_N = F_max/(D t) (MPa): heights × seeds.
    pub nominal_strength_mpa: BTreeMap<String, Vec<Vec<f64>>>,
    /// L_c/D at the peak (seed means per height).
    pub crack_over_depth: BTreeMap<String, Vec<f64>>,
    /// L_p/D at the peak (seed means per height).
    pub process_zone_over_depth: BTreeMap<String, Vec<f64>>,
    /// Mean radius per law and height (m).
    pub mean_radius_m: BTreeMap<String, Vec<f64>>,
    /// The laws run (keys, in ABI order); `--laws` may leave some out.
    pub laws: Vec<String>,
    /// Whether the paper's ordering of the laws holds at every height (mean peaks): contact bond
    /// < exponential < linear (`None`: not all three laws ran).
    pub ordering_holds: Option<bool>,
    /// Whether the paper's laws bracket the experiment at every height (mean peaks): contact bond
    /// below it, linear softening above it (Table 4: 237.6 < 405.7 < 459.1 N at 101.6 mm;
    /// `None`: not all three laws ran).
    pub experiment_bracketed: Option<bool>,
    /// The paper's Table 4.
    pub paper_peak_loads_n: BTreeMap<String, Vec<Vec<f64>>>,
    /// The paper's average errors.
    pub paper_average_error_n: BTreeMap<String, f64>,
    /// Bažant's law fitted to every specimen (Eq. (20)): ours per law, the paper's
    /// (`paper_<law>`) and the experiment's, where the peaks give a size effect of its shape.
    pub bazant_fit: BTreeMap<String, BazantFit>,
    /// What the study changes from the paper's setting (the quick variant's, --coarsen); empty
    /// for the paper's.
    pub differs_from_paper: Vec<String>,
    /// What a user must know about the runs (too fast a loading, a graded packing not made);
    /// empty when nothing.
    pub warnings: Vec<String>,
    /// Where and when.
    pub provenance: Provenance,
    /// Every run.
    pub runs: Vec<BendingResult>,
}

/// Bažant's law, Eq. (20), fitted to a set of peak loads by [`fracture::fit_bazant`].
#[derive(Clone, Debug, Serialize)]
pub struct BazantFit {
    /// B f_t (MPa), the small-size limit of σ_N.
    pub b_ft_mpa: f64,
    /// B with the paper's f_t = 3.45 MPa.
    pub b: f64,
    /// D_0 (mm).
    pub d0_mm: f64,
    /// B f_t √D_0 (MPa·√m): σ_N ≈ this/√D for D ≫ D_0, the linear-elastic limit.
    pub large_size_mpa_sqrt_m: f64,
}

impl BazantFit {
    /// The fit of peak loads (N, t = `thickness` m), heights × specimens, at `heights` (m).
    fn of(heights: &[f64], loads: &[Vec<f64>], thickness: f64) -> Option<BazantFit> {
        let points: Vec<(f64, f64)> = heights
            .iter()
            .zip(loads)
            .flat_map(|(&d, row)| {
                row.iter()
                    .map(move |&f| (d, fracture::nominal_strength(f, d, thickness)))
            })
            .collect();
        let (b_ft, d0) = fracture::fit_bazant(&points)?;
        Some(BazantFit {
            b_ft_mpa: b_ft * 1e-6,
            b: b_ft / FT_PAPER_PA,
            d0_mm: d0 * 1e3,
            large_size_mpa_sqrt_m: b_ft * d0.sqrt() * 1e-6,
        })
    }
}

/// The study's beams with `opts` and the time (s) its calibrations are expected to take, for
/// its plan: Table 3's parameters (the calibrations change the strengths, not the cost), no
/// packing generated.
pub(crate) fn size_effect_jobs(opts: &StudyOptions) -> (Vec<Job>, f64) {
    let data = paper();
    let Ok(plan) = Plan::new(opts, &data["size_effect"]) else {
        return (vec![], 0.0);
    };
    let params = Parameters::table3(&data);
    let micro = |law| params.micro(law);
    let base = plan.base_scenes(opts, &micro);
    let jobs = plan.job_list(opts, &micro, &base);
    // Each calibration round: one test per law (compression, or a Brazilian disk), the two
    // calibrations' first rounds on Table 3 too.
    let laws = plan.laws.len();
    let size = if opts.quick { 0.025 } else { 0.05 };
    let test = CALIBRATION_TEST_S * (size / 0.5e-3f64).powi(3);
    let rounds = opts.calibrate_stiffness as usize * (1 + STIFFNESS_ROUNDS)
        + opts.calibrate_strengths as usize * (1 + opts.calibration_rounds);
    let per_round = schedule(&vec![test; laws], rayon::current_num_threads());
    (jobs, rounds as f64 * per_round)
}

/// The limestone's tensile strength with which the paper quotes B (Pa).
pub(super) const FT_PAPER_PA: f64 = 3.45e6;

/// Sections 4.2–4.4: the three laws with the Table 3 parameters on four heights.
pub fn size_effect(opts: &StudyOptions) -> Result<SizeEffect, String> {
    let start = Instant::now();
    let data = paper();
    let se = &data["size_effect"];
    let plan = Plan::new(opts, se)?;
    let opts = &StudyOptions {
        laws: plan.laws.clone(),
        ..opts.for_case()
    };
    let params = Parameters::calibrated(opts, &data)?;
    let (jobs, packings) = plan.jobs(opts, &|law| params.micro(law))?;
    let runs = run_jobs("size_effect", jobs, &packings, opts)?;
    let mut s = SizeEffect::of(&plan, opts, se, runs, start);
    s.stiffness_calibration = params.stiffness;
    s.strength_calibration = params.strengths;
    s.differs_from_paper = opts.differences("size_effect");
    s.warnings = opts.warnings.list();
    s.provenance = Provenance::since(start);
    figures::write_size_effect(&opts.out, &s, se)?;
    Ok(s)
}

impl SizeEffect {
    /// The study's figures from its `runs` (in the order of [`Plan::jobs`]).
    fn of(
        plan: &Plan,
        opts: &StudyOptions,
        se: &toml::Value,
        runs: Vec<BendingResult>,
        start: Instant,
    ) -> SizeEffect {
        let (nh, ns) = (plan.heights.len(), plan.seeds.len());
        let experiment = table2d(&se["experiment"]);
        let mut s = SizeEffect {
            heights_m: plan.heights.clone(),
            supports: opts.supports.clone().unwrap_or_else(|| "punch".into()),
            graded_band_over_depth: opts.graded,
            graded_coarsening: opts.graded_coarsening,
            stiffness_calibration: None,
            strength_calibration: None,
            seeds: plan.seeds.clone(),
            peak_loads_n: BTreeMap::new(),
            average_error_n: BTreeMap::new(),
            kic_mpa_sqrt_m: BTreeMap::new(),
            nominal_strength_mpa: BTreeMap::new(),
            crack_over_depth: BTreeMap::new(),
            process_zone_over_depth: BTreeMap::new(),
            mean_radius_m: BTreeMap::new(),
            laws: plan.laws.iter().map(|l| l.key().to_string()).collect(),
            ordering_holds: None,
            experiment_bracketed: None,
            paper_peak_loads_n: BTreeMap::new(),
            paper_average_error_n: BTreeMap::new(),
            bazant_fit: BTreeMap::new(),
            differs_from_paper: vec![],
            warnings: vec![],
            provenance: Provenance::since(start),
            runs: vec![],
        };
        for (li, law) in plan.laws.iter().enumerate() {
            let runs = &runs[li * nh * ns..(li + 1) * nh * ns];
            s.add_law(law.key(), runs, (nh, ns), &experiment, se);
        }
        s.paper_peak_loads_n
            .insert("experiment".into(), experiment[..nh].to_vec());
        s.fit_bazant(se["thickness_m"].as_float().unwrap_or(0.013));
        if plan.laws.len() == LawKind::all().len() {
            let at: Vec<HeightOrdering> = (0..nh).map(|h| s.ordering_at(h)).collect();
            s.experiment_bracketed = Some(at.iter().all(|o| o.bracketed));
            s.ordering_holds = Some(at.iter().all(|o| o.laws_ordered));
        }
        s.runs = runs;
        s
    }

    /// The figures of law `key` from its `runs` (heights × seeds, `shape`), beside the
    /// `experiment`'s and the paper's (`se`).
    fn add_law(
        &mut self,
        key: &str,
        runs: &[BendingResult],
        (nh, ns): (usize, usize),
        experiment: &[Vec<f64>],
        se: &toml::Value,
    ) {
        let key = key.to_string();
        let grid = |f: &dyn Fn(&BendingResult) -> f64| -> Vec<Vec<f64>> {
            (0..nh)
                .map(|h| (0..ns).map(|k| f(&runs[h * ns + k])).collect())
                .collect()
        };
        let peaks = grid(&|r| r.peak_load_n);
        self.average_error_n.insert(
            key.clone(),
            fracture::average_peak_error(&peaks, &experiment[..nh]),
        );
        self.peak_loads_n.insert(key.clone(), peaks);
        self.kic_mpa_sqrt_m
            .insert(key.clone(), grid(&|r| r.kic_mpa_sqrt_m));
        self.nominal_strength_mpa
            .insert(key.clone(), grid(&|r| r.nominal_strength_mpa));
        self.crack_over_depth.insert(
            key.clone(),
            grid(&|r| r.at_peak.crack_over_depth)
                .iter()
                .map(|v| mean(v))
                .collect(),
        );
        self.process_zone_over_depth.insert(
            key.clone(),
            grid(&|r| r.at_peak.process_zone_over_depth)
                .iter()
                .map(|v| mean(v))
                .collect(),
        );
        self.mean_radius_m.insert(
            key.clone(),
            (0..nh).map(|h| runs[h * ns].mean_radius_m).collect(),
        );
        self.paper_peak_loads_n
            .insert(key.clone(), table2d(&se[key.as_str()])[..nh].to_vec());
        if let Some(e) = se["average_error_n"]
            .get(key.as_str())
            .and_then(|v| v.as_float())
        {
            self.paper_average_error_n.insert(key, e);
        }
    }

    /// Bažant's law fitted to our peaks, the paper's (`paper_<law>`) and the experiment's, for
    /// the specimens' `thickness` (m).
    fn fit_bazant(&mut self, thickness: f64) {
        let ours = self.peak_loads_n.iter().map(|(k, v)| (k.clone(), v));
        let paper = self
            .paper_peak_loads_n
            .iter()
            .map(|(k, v)| match k.as_str() {
                "experiment" => (k.clone(), v),
                _ => (format!("paper_{k}"), v),
            });
        let fits: Vec<(String, BazantFit)> = ours
            .chain(paper)
            .filter_map(|(key, loads)| {
                Some((key, BazantFit::of(&self.heights_m, loads, thickness)?))
            })
            .collect();
        self.bazant_fit.extend(fits);
    }
}

/// The mean peaks (N) of one height and the paper's two orderings of them.
struct HeightOrdering {
    experiment: f64,
    contact: f64,
    linear: f64,
    exponential: f64,
    /// Contact bond < experiment < linear softening.
    bracketed: bool,
    /// Contact bond < exponential < linear softening.
    laws_ordered: bool,
}

impl SizeEffect {
    /// The mean peaks of height `h` and the paper's orderings of them (all three laws ran).
    fn ordering_at(&self, h: usize) -> HeightOrdering {
        let m = |law: &str| mean(&self.peak_loads_n[law][h]);
        let (contact, linear, exponential) = (
            m("contact_bond"),
            m("linear_softening"),
            m("exponential_softening"),
        );
        let experiment = mean(&self.paper_peak_loads_n["experiment"][h]);
        HeightOrdering {
            experiment,
            contact,
            linear,
            exponential,
            bracketed: contact < experiment && experiment < linear,
            laws_ordered: contact < exponential && exponential < linear,
        }
    }
}
