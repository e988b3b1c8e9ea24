//! Particle-size dependency (section 3.3, Figs. 12–13): K_IC of the contact bond and the
//! exponential bond over R̄ on a D = 100 mm beam.
//!
//! This file holds the study's result and its runs; `report.rs` its figures, CSV and report.

use super::*;

mod report;

/// Result of the size-dependency study (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct SizeDependency {
    /// Beam depth D (m).
    pub depth_m: f64,
    /// Mean radii R̄ (m).
    pub mean_radius_m: Vec<f64>,
    /// Graded packings: the fine band's width / D (`None`: uniform packings).
    pub graded_band_over_depth: Option<f64>,
    /// Graded packings: the coarse part's mean radius (m), the same for every R̄ (where it is
    /// coarser than R̄; a beam whose R̄ is not finer stays uniform).
    pub graded_coarse_radius_m: Option<f64>,
    /// Specimens (packing seeds) per radius.
    pub seeds: Vec<u64>,
    /// K_IC (MPa·√m) per law, one per mean radius: the mean over the seeds.
    pub kic_mpa_sqrt_m: BTreeMap<String, Vec<f64>>,
    /// Peak loads (N, t = 13 mm) per law, one per mean radius: the mean over the seeds.
    pub peak_loads_n: BTreeMap<String, Vec<f64>>,
    /// K_IC (MPa·√m) per law: radii × seeds.
    pub kic_by_seed_mpa_sqrt_m: BTreeMap<String, Vec<Vec<f64>>>,
    /// (max − min)/mean of the exponential law's mean K_IC over the radii.
    pub exponential_kic_spread_rel: f64,
    /// The scatter between specimens of one radius: the exponential K_IC's sample standard
    /// deviation over its mean, pooled over the radii (`None` with one seed). The spread of the
    /// means over R̄ is to be read against it (the standard error of a mean is this / √seeds).
    pub exponential_kic_scatter_rel: Option<f64>,
    /// Standard error of each radius's mean exponential K_IC (MPa·√m): sample standard
    /// deviation / √seeds (`None` with one seed).
    pub exponential_kic_standard_error_mpa_sqrt_m: Option<Vec<f64>>,
    /// Least-squares line K_IC = a + b·√(R̄/mm) through every exponential specimen: the slope b
    /// (MPa·√m per √mm) and its standard error (`None` with one seed). A flat K_IC has b within
    /// about two standard errors of zero.
    pub exponential_kic_slope_per_sqrt_mm: Option<(f64, f64)>,
    /// Mean exponential K_IC over the paper's 0.777 MPa·√m, minus one.
    pub exponential_kic_vs_paper_rel: f64,
    /// The contact bond's α of Eq. (18), fitted through the origin (paper: 2.12).
    pub contact_bond_alpha: f64,
    /// Paper figures.
    pub paper_kic_exponential_mpa_sqrt_m: f64,
    /// Paper figures.
    pub paper_contact_bond_alpha: f64,
    /// Runs rejected, at build time for a defective packing or after loading for a mechanism
    /// ("RUN: why"); their seed is left out at that radius for both laws.
    pub rejected_specimens: Vec<String>,
    /// What the study changes from the paper's setting (the quick variant's, --coarsen); empty
    /// for the paper's.
    pub differs_from_paper: Vec<String>,
    /// What a user must know about the runs (too fast a loading, rejected specimens); empty
    /// when nothing.
    pub warnings: Vec<String>,
    /// Where and when.
    pub provenance: Provenance,
    /// Every run kept, by law, radius and seed.
    pub runs: Vec<BendingResult>,
}

impl SizeDependency {
    /// The first kept run of `law` at the radius `k`.
    fn first_run(&self, law: &str, k: usize) -> Option<&BendingResult> {
        let r = self.mean_radius_m[k];
        self.runs
            .iter()
            .find(|b| b.law == law && (b.mean_radius_m - r).abs() <= 1e-9 * r)
    }
}

/// The size dependency's graded beams: coarse mean radius / D, the same for every R̄.
pub const GRADED_COARSE_OVER_DEPTH: f64 = 1.0 / 50.0;

/// One beam of the size dependency: depth `d`, mean radius `r_mean` (m), packing `seed`, with
/// the options' stop fraction and, for `--graded W`, a graded packing: R̄ in a band W·D wide
/// around mid-span, mean radius D/50 elsewhere whatever R̄ (so that the beams of one seed differ
/// only where the crack runs); uniform where R̄ is not finer than D/50.
pub fn size_dependency_beam(
    opts: &StudyOptions,
    law: LawKind,
    d: f64,
    r_mean: f64,
    seed: u64,
) -> BendingScene {
    let micro = size_dependency_micro(&paper()["size_dependency"]);
    let mut scene = beam_scene(law, d, r_mean, seed, micro, opts.stop_fraction);
    let coarse = d * GRADED_COARSE_OVER_DEPTH;
    if let Some(w) = opts.graded.filter(|_| coarse > r_mean * (1.0 + 1e-9)) {
        make_graded(w, coarse, opts, &mut scene);
    }
    scene
}

/// The laws of the study: the contact bond and the exponential softening bond.
const LAWS: [LawKind; 2] = [LawKind::ContactBond, LawKind::ExponentialSoftening];

/// Section 3.3: contact bond and exponential softening bond at D = 100 mm for three mean radii.
pub fn size_dependency(opts: &StudyOptions) -> Result<SizeDependency, String> {
    let start = Instant::now();
    let opts = &opts.for_case();
    let data = paper();
    let sd = &data["size_dependency"];
    let micro = size_dependency_micro(sd);
    let (depth, radii, seeds) = setting(opts);
    let jobs = jobs(opts, depth, &radii, &seeds);
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let (all, rejected) = run_jobs_rejecting("size_dependency", jobs, &[], opts)?;
    let (n, ns) = (radii.len(), seeds.len());
    // A packing rejected for one law is rejected for both (they share it): so are its runs.
    let kept: Vec<bool> = (0..n * ns)
        .map(|q| (0..LAWS.len()).all(|i| all[i * n * ns + q].is_some()))
        .collect();
    if kept.iter().all(|k| !k) {
        return Err(format!(
            "every specimen was rejected: {}",
            rejected.join("; ")
        ));
    }
    let mut s = SizeDependency {
        depth_m: depth,
        mean_radius_m: radii.clone(),
        graded_band_over_depth: opts.graded,
        graded_coarse_radius_m: opts.graded.map(|_| depth * GRADED_COARSE_OVER_DEPTH),
        seeds,
        kic_mpa_sqrt_m: BTreeMap::new(),
        peak_loads_n: BTreeMap::new(),
        kic_by_seed_mpa_sqrt_m: BTreeMap::new(),
        exponential_kic_spread_rel: 0.0,
        exponential_kic_scatter_rel: None,
        exponential_kic_standard_error_mpa_sqrt_m: None,
        exponential_kic_slope_per_sqrt_mm: None,
        exponential_kic_vs_paper_rel: 0.0,
        contact_bond_alpha: 0.0,
        paper_kic_exponential_mpa_sqrt_m: sd["kic_exponential_mpa_sqrt_m"]
            .as_float()
            .unwrap_or(0.777),
        paper_contact_bond_alpha: sd["kic_contact_bond_alpha"].as_float().unwrap_or(2.12),
        rejected_specimens: rejected,
        differs_from_paper: opts.differences("size_dependency"),
        warnings: opts.warnings.list(),
        provenance: Provenance::since(start),
        runs: vec![],
    };
    s.gather(&all, &kept);
    s.exponential_statistics();
    let points: Vec<(f64, f64)> = radii
        .iter()
        .zip(&s.kic_mpa_sqrt_m["contact_bond"])
        .map(|(&r, &k)| (r, k * 1e6))
        .collect();
    s.contact_bond_alpha = fracture::potyondy_cundall_alpha(&points, micro.tensile);
    s.provenance = Provenance::since(start);
    // Job order (law, radius, seed), the rejected specimens' runs left out.
    s.runs = all
        .into_iter()
        .enumerate()
        .filter(|(q, _)| kept[q % (n * ns)])
        .filter_map(|(_, r)| r)
        .collect();
    report::write_size_dependency(&opts.out, &s, micro.tensile)?;
    Ok(s)
}

/// The study's depth (m), mean radii (m) and seeds: the paper's (D = 100 mm, R̄ = 1, 0.75,
/// 0.5 mm) or the quick variant's, the radii times `--coarsen`.
fn setting(opts: &StudyOptions) -> (f64, Vec<f64>, Vec<u64>) {
    let data = paper();
    let sd = &data["size_dependency"];
    let (depth, radii) = if opts.quick {
        (0.05, vec![1.0e-3, 0.8e-3, 0.65e-3])
    } else {
        (
            sd["height_m"].as_float().unwrap_or(0.1),
            floats(&sd["mean_radius_m"]),
        )
    };
    let radii: Vec<f64> = radii.iter().map(|r| r * opts.coarsen).collect();
    let seeds: Vec<u64> = (1..=opts.seeds.unwrap_or(1).max(1) as u64).collect();
    (depth, radii, seeds)
}

/// The study's jobs with `opts`, for its plan.
pub(crate) fn size_dependency_jobs(opts: &StudyOptions) -> Vec<Job> {
    let (depth, radii, seeds) = setting(opts);
    jobs(opts, depth, &radii, &seeds)
}

/// The study's jobs: law by law, radius by radius, seed by seed.
fn jobs(opts: &StudyOptions, depth: f64, radii: &[f64], seeds: &[u64]) -> Vec<Job> {
    let mut jobs = vec![];
    for law in LAWS {
        for &r in radii {
            for &seed in seeds {
                // Seed 1 keeps the one-specimen study's run name.
                let tag = if seed == 1 {
                    String::new()
                } else {
                    format!("_seed{seed}")
                };
                jobs.push(Job {
                    name: format!("{}_R{:.3}mm{tag}", law.key(), r * 1e3),
                    scene: size_dependency_beam(opts, law, depth, r, seed),
                    packing: None,
                    picture: seed == 1,
                });
            }
        }
    }
    jobs
}

impl SizeDependency {
    /// Each law's K_IC and peak per radius (means over the kept specimens) and K_IC per
    /// specimen, from every job's run `all` (law, radius, seed; `None` where rejected) and
    /// which specimens are `kept`.
    fn gather(&mut self, all: &[Option<BendingResult>], kept: &[bool]) {
        let (n, ns) = (self.mean_radius_m.len(), self.seeds.len());
        for (i, law) in LAWS.iter().enumerate() {
            let by_radius = |f: fn(&BendingResult) -> f64| -> Vec<Vec<f64>> {
                (0..n)
                    .map(|k| {
                        (k * ns..(k + 1) * ns)
                            .filter(|&q| kept[q])
                            .filter_map(|q| all[i * n * ns + q].as_ref().map(f))
                            .collect()
                    })
                    .collect()
            };
            let k = by_radius(|r| r.kic_mpa_sqrt_m);
            let f = by_radius(|r| r.peak_load_n);
            let key = law.key().to_string();
            self.kic_mpa_sqrt_m
                .insert(key.clone(), k.iter().map(|v| mean(v)).collect());
            self.peak_loads_n
                .insert(key.clone(), f.iter().map(|v| mean(v)).collect());
            self.kic_by_seed_mpa_sqrt_m.insert(key, k);
        }
    }

    /// The exponential K_IC's spread over R̄, its comparison with the paper's, and with several
    /// specimens its scatter, the standard errors of its means and its slope against √R̄.
    fn exponential_statistics(&mut self) {
        let ns = self.seeds.len();
        let ke = self.kic_mpa_sqrt_m["exponential_softening"].clone();
        let each_e = &self.kic_by_seed_mpa_sqrt_m["exponential_softening"];
        // Pooled sample variance over the radii, relative to each radius's mean.
        let scatter = (ns > 1).then(|| {
            let pooled: f64 = each_e
                .iter()
                .map(|v| {
                    let m = mean(v);
                    v.iter().map(|x| (x / m - 1.0).powi(2)).sum::<f64>()
                        / (v.len().max(2) - 1) as f64
                })
                .sum::<f64>()
                / self.mean_radius_m.len() as f64;
            pooled.sqrt()
        });
        let standard_error = (ns > 1).then(|| {
            each_e
                .iter()
                .map(|v| {
                    let m = mean(v);
                    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>()
                        / (v.len().max(2) - 1) as f64;
                    (var / v.len() as f64).sqrt()
                })
                .collect::<Vec<_>>()
        });
        let slope = (ns > 1).then(|| {
            let pts: Vec<(f64, f64)> = self
                .mean_radius_m
                .iter()
                .zip(each_e)
                .flat_map(|(&r, v)| v.iter().map(move |&k| ((r * 1e3).sqrt(), k)))
                .collect();
            least_squares_slope(&pts)
        });
        let (lo, hi) = ke
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &k| {
                (a.min(k), b.max(k))
            });
        self.exponential_kic_scatter_rel = scatter;
        self.exponential_kic_standard_error_mpa_sqrt_m = standard_error;
        self.exponential_kic_slope_per_sqrt_mm = slope;
        self.exponential_kic_spread_rel = (hi - lo) / mean(&ke);
        self.exponential_kic_vs_paper_rel = mean(&ke) / self.paper_kic_exponential_mpa_sqrt_m - 1.0;
    }
}

/// Slope b of the least-squares line y = a + b·x through `pts`, and its standard error.
fn least_squares_slope(pts: &[(f64, f64)]) -> (f64, f64) {
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let b = sxy / sxx;
    let a = my - b * mx;
    let sse: f64 = pts.iter().map(|p| (p.1 - a - b * p.0).powi(2)).sum();
    (b, (sse / (n - 2.0).max(1.0) / sxx).sqrt())
}
