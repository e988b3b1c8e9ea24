//! The size effect (sections 4.2–4.4, Table 4, Figs. 14–16): the peak loads of geometrically
//! similar beams of four heights for the three laws, beside the experiment.

use super::*;
use dembond_engine::calibration as cal;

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

/// The limestone's tensile strength with which the paper quotes B (Pa).
const FT_PAPER_PA: f64 = 3.45e6;

/// The strengths of one law calibrated to Table 2's tensile strength on our packing.
#[derive(Clone, Debug, Serialize)]
pub struct StrengthCalibration {
    /// Factor on Table 3's σ_t and σ_s (their ratio kept; K_n, K_s, g_f unchanged).
    pub factor: f64,
    /// Secant rounds (Brazilian runs after the one with Table 3's strengths).
    pub rounds: usize,
    /// Brazilian f_t with Table 3's strengths (MPa).
    pub ft_table3_mpa: f64,
    /// Brazilian f_t with the calibrated strengths (MPa).
    pub ft_calibrated_mpa: f64,
    /// Table 2's f_t (MPa), the target.
    pub ft_paper_mpa: f64,
}

/// The stiffnesses of one law calibrated to Table 2's E and ν on our packing.
#[derive(Clone, Debug, Serialize)]
pub struct StiffnessCalibration {
    /// Calibrated K_n (N/m, per unit thickness).
    pub kn_n_per_m: f64,
    /// Calibrated K_s (N/m, per unit thickness).
    pub ks_n_per_m: f64,
    /// Compression runs after the one with Table 3's stiffnesses.
    pub rounds: usize,
    /// E (GPa) and ν with Table 3's K_n and K_s.
    pub e_table3_gpa: f64,
    /// See `e_table3_gpa`.
    pub nu_table3: f64,
    /// E (GPa) and ν with the calibrated ones (the last run).
    pub e_calibrated_gpa: f64,
    /// See `e_calibrated_gpa`.
    pub nu_calibrated: f64,
    /// Table 2's E (GPa) and ν, the targets.
    pub e_paper_gpa: f64,
    /// See `e_paper_gpa`.
    pub nu_paper: f64,
}

/// Tolerances of the stiffness calibration: relative on E, absolute on ν.
pub const STIFFNESS_TOLERANCE: (f64, f64) = (0.02, 0.005);

/// Most rounds of the stiffness calibration.
pub const STIFFNESS_ROUNDS: usize = 4;

/// The calibration test `test` (0: compression, 1: Brazilian) of `law` with the parameters `m`,
/// strengths times `factor`, on a specimen `size` m wide with R̄ = 0.5 mm (as Table 2's).
fn table2_spec(test: usize, law: LawKind, m: Micro, factor: f64, size: f64) -> cal::Spec {
    let micro = [factor * m.tensile, factor * m.shear, m.fracture_energy];
    let mut spec = table2_specs(law, micro, size, 0.5e-3).remove(test);
    if m.kn != spec.bond.kn_n_per_m {
        // One packing whatever the stiffness: the one of the scene's K_n.
        spec.packing.generation_stiffness_n_per_m = Some(spec.bond.kn_n_per_m);
    }
    spec.bond.kn_n_per_m = m.kn;
    spec.bond.ks_n_per_m = m.ks;
    spec
}

/// One round of [`calibrate_stiffness`]: from the parameters `m` that gave `got` = (E, ν) and the
/// previous (K_s/K_n, ν) `last`, the next parameters towards `target` = (E, ν) and this round's
/// (K_s/K_n, ν). The ratio moves by a secant on ν (without a previous point, as if ν ∝ K_n/K_s);
/// both stiffnesses scale by E's error.
fn stiffness_step(
    m: Micro,
    got: (f64, f64),
    target: (f64, f64),
    last: Option<(f64, f64)>,
) -> (Micro, Option<(f64, f64)>) {
    let ((e, nu), (e_t, nu_t)) = (got, target);
    let q = m.ks / m.kn;
    let q_next = match last {
        Some((q0, nu0)) if (nu - nu0).abs() > 1e-6 => q + (nu_t - nu) * (q - q0) / (nu - nu0),
        _ => q * nu / nu_t,
    };
    let kn = m.kn * e_t / e;
    let next = Micro {
        kn,
        ks: q_next * kn,
        ..m
    };
    (next, Some((q, nu)))
}

/// Set each law's K_n and K_s so that our packing's E and ν in uniaxial compression match
/// Table 2 within [`STIFFNESS_TOLERANCE`], from Table 3's. In a bonded packing ν depends on the
/// ratio K_s/K_n alone and E is proportional to K_n at a fixed ratio; each round moves the ratio
/// by a secant on ν (the first round assumes ν ∝ K_n/K_s, near what our packing shows) and
/// scales both by E's error. The paper calibrated Table 3 on its own packing, which gives
/// ν = 0.15 where ours gives 0.20 with the same ratio.
fn calibrate_stiffness(
    opts: &StudyOptions,
    table3: &dyn Fn(LawKind) -> Micro,
    table2: &toml::Value,
) -> Result<BTreeMap<String, StiffnessCalibration>, String> {
    let size = if opts.quick { 0.025 } else { 0.05 };
    let laws = &opts.laws;
    let run = |ms: &[(LawKind, Micro)]| -> Result<Vec<(f64, f64)>, String> {
        ms.par_iter()
            .with_max_len(1)
            .map(|&(law, m)| {
                let o = cal::run(&table2_spec(0, law, m, 1.0, size))?;
                match (o.youngs_modulus_pa, o.poisson_ratio) {
                    (Some(e), Some(nu)) => Ok((e * 1e-9, nu)),
                    _ => Err(format!("{}: no elastic range in compression", law.key())),
                }
            })
            .collect()
    };
    if !opts.quiet {
        eprintln!("dembond: calibrating the stiffnesses to Table 2's E and ν (compression)");
    }
    let target: Vec<(f64, f64)> = laws
        .iter()
        .map(|l| {
            let t = &table2[l.key()];
            let e = t["e_gpa"].as_float().unwrap_or(15.3);
            (e, t["nu"].as_float().unwrap_or(0.15))
        })
        .collect();
    let mut micro: Vec<Micro> = laws.iter().map(|&l| table3(l)).collect();
    let mut got = run(&laws.iter().copied().zip(micro.clone()).collect::<Vec<_>>())?;
    let before = got.clone();
    // The last two (K_s/K_n, ν) of each law, for the secant.
    let mut last: Vec<Option<(f64, f64)>> = vec![None; laws.len()];
    let mut rounds = vec![0usize; laws.len()];
    for _ in 0..STIFFNESS_ROUNDS {
        let open: Vec<usize> = (0..laws.len())
            .filter(|&k| {
                let ((e, nu), (e_t, nu_t)) = (got[k], target[k]);
                (e - e_t).abs() > STIFFNESS_TOLERANCE.0 * e_t
                    || (nu - nu_t).abs() > STIFFNESS_TOLERANCE.1
            })
            .collect();
        if open.is_empty() {
            break;
        }
        for &k in &open {
            (micro[k], last[k]) = stiffness_step(micro[k], got[k], target[k], last[k]);
            rounds[k] += 1;
        }
        let again = run(&open
            .iter()
            .map(|&k| (laws[k], micro[k]))
            .collect::<Vec<_>>())?;
        for (&k, r) in open.iter().zip(again) {
            got[k] = r;
            if !opts.quiet {
                eprintln!(
                    "dembond: {}: K_n {:.3e} N/m, K_s/K_n {:.3}: E {:.2} GPa, ν {:.3}",
                    laws[k].key(),
                    micro[k].kn,
                    micro[k].ks / micro[k].kn,
                    r.0,
                    r.1
                );
            }
        }
    }
    Ok(laws
        .iter()
        .enumerate()
        .map(|(k, l)| {
            (
                l.key().to_string(),
                StiffnessCalibration {
                    kn_n_per_m: micro[k].kn,
                    ks_n_per_m: micro[k].ks,
                    rounds: rounds[k],
                    e_table3_gpa: before[k].0,
                    nu_table3: before[k].1,
                    e_calibrated_gpa: got[k].0,
                    nu_calibrated: got[k].1,
                    e_paper_gpa: target[k].0,
                    nu_paper: target[k].1,
                },
            )
        })
        .collect())
}

/// Relative tolerance on f_t of the strength calibration.
pub const CALIBRATION_TOLERANCE: f64 = 0.02;

/// Most secant rounds of the strength calibration by default.
pub const CALIBRATION_ROUNDS: usize = 4;

/// Scale each law's σ_t and σ_s so that the Brazilian f_t of our packing matches Table 2
/// within [`CALIBRATION_TOLERANCE`] (secant iterations from Table 3; the calibrated f_t is the
/// last one measured). The paper calibrated Table 3 on its own
/// packing, which splits 30–44 % stronger than ours with the same micro parameters.
fn calibrate_strengths(
    opts: &StudyOptions,
    table3: &dyn Fn(LawKind) -> Micro,
    table2: &toml::Value,
) -> Result<BTreeMap<String, StrengthCalibration>, String> {
    let size = if opts.quick { 0.025 } else { 0.05 };
    let brazilian = |law: LawKind, factor: f64| table2_spec(1, law, table3(law), factor, size);
    let run = |specs: Vec<cal::Spec>| -> Result<Vec<f64>, String> {
        specs
            .par_iter()
            .with_max_len(1)
            .map(|s| cal::run(s).map(|o| o.strength_pa * 1e-6))
            .collect()
    };
    let laws = &opts.laws;
    if !opts.quiet {
        eprintln!("dembond: calibrating the strengths to Table 2's f_t (Brazilian disks)");
    }
    let before = run(laws.iter().map(|&l| brazilian(l, 1.0)).collect())?;
    let target: Vec<f64> = laws
        .iter()
        .map(|l| table2[l.key()]["ft_mpa"].as_float().unwrap_or(3.45))
        .collect();
    // Secant iterations on f_t(factor), from (0, 0) and (1, f_t of Table 3), until within
    // CALIBRATION_TOLERANCE (the softening laws' f_t grows less than in proportion: with g_f
    // fixed, a stronger bond is less ductile).
    let mut points: Vec<[(f64, f64); 2]> = before.iter().map(|&b| [(0.0, 0.0), (1.0, b)]).collect();
    let mut rounds = 0;
    let mut rounds_of = vec![0usize; laws.len()];
    loop {
        let open: Vec<usize> = (0..laws.len())
            .filter(|&k| (points[k][1].1 - target[k]).abs() > CALIBRATION_TOLERANCE * target[k])
            .collect();
        if open.is_empty() || rounds == opts.calibration_rounds {
            break;
        }
        let next: Vec<f64> = open
            .iter()
            .map(|&k| {
                let [(f0, t0), (f1, t1)] = points[k];
                f1 + (target[k] - t1) * (f1 - f0) / (t1 - t0)
            })
            .collect();
        let got = run(open
            .iter()
            .zip(&next)
            .map(|(&k, &f)| brazilian(laws[k], f))
            .collect())?;
        for ((&k, &f), &t) in open.iter().zip(&next).zip(&got) {
            points[k] = [points[k][1], (f, t)];
            rounds_of[k] += 1;
        }
        rounds += 1;
    }
    let factors: Vec<f64> = points.iter().map(|p| p[1].0).collect();
    let after: Vec<f64> = points.iter().map(|p| p[1].1).collect();
    Ok(laws
        .iter()
        .enumerate()
        .map(|(k, l)| {
            (
                l.key().to_string(),
                StrengthCalibration {
                    factor: factors[k],
                    rounds: rounds_of[k],
                    ft_table3_mpa: before[k],
                    ft_calibrated_mpa: after[k],
                    ft_paper_mpa: target[k],
                },
            )
        })
        .collect())
}

/// Sections 4.2–4.4: the three laws with the Table 3 parameters on four heights.
pub fn size_effect(opts: &StudyOptions) -> Result<SizeEffect, String> {
    let start = Instant::now();
    let data = paper();
    let se = &data["size_effect"];
    let t3 = &data["limestone"]["table3"];
    let all_heights = floats(&se["heights_m"]);
    let (heights, mut seeds, r_over_d): (Vec<f64>, Vec<u64>, f64) = if opts.quick {
        (all_heights[..3].to_vec(), vec![1], 1.0 / 50.0)
    } else {
        (all_heights.clone(), vec![1, 2, 3], opts.coarsen / 150.0)
    };
    if let Some(n) = opts.seeds {
        seeds = (1..=n.max(1) as u64).collect();
    }
    let r_contact = se["mean_radius_contact_bond_m"]
        .as_float()
        .unwrap_or(0.5e-3);
    // The laws asked for, each once, in ABI order (the order of the runs below).
    let laws: Vec<LawKind> = LawKind::all()
        .into_iter()
        .filter(|l| opts.laws.contains(l))
        .collect();
    if laws.is_empty() {
        return Err("size effect: no law to run (--laws)".into());
    }
    let opts = &StudyOptions {
        laws: laws.clone(),
        ..opts.clone()
    };
    let table3 = |law: LawKind| {
        let t = &t3[law.key()];
        Micro {
            kn: t["kn"].as_float().unwrap_or(19e9),
            ks: t["ks"].as_float().unwrap_or(13.57e9),
            tensile: t["sigma_t_pa"].as_float().unwrap_or(0.0),
            shear: t["sigma_s_pa"].as_float().unwrap_or(0.0),
            fracture_energy: t.get("g_f").and_then(|g| g.as_float()).unwrap_or(0.0),
        }
    };
    let table2 = &data["limestone"]["table2"];
    let stiffness = opts
        .calibrate_stiffness
        .then(|| calibrate_stiffness(opts, &table3, table2))
        .transpose()?;
    let stiffened = |law: LawKind| {
        let m = table3(law);
        match stiffness.as_ref().and_then(|c| c.get(law.key())) {
            Some(c) => Micro {
                kn: c.kn_n_per_m,
                ks: c.ks_n_per_m,
                ..m
            },
            None => m,
        }
    };
    let calibration = opts
        .calibrate_strengths
        .then(|| calibrate_strengths(opts, &stiffened, table2))
        .transpose()?;
    let micro = |law: LawKind| {
        let m = stiffened(law);
        let c = calibration
            .as_ref()
            .and_then(|c| c.get(law.key()))
            .map_or(1.0, |c| c.factor);
        Micro {
            tensile: c * m.tensile,
            shear: c * m.shear,
            ..m
        }
    };
    // Softening laws: R̄ = D/150 at every height, so one packing per seed at the largest height,
    // scaled to the others (geometrically similar specimens, as in Bažant's tests).
    let d_max = heights.iter().fold(0.0f64, |a, &b| a.max(b));
    let base: Vec<BendingScene> = seeds
        .iter()
        .map(|&seed| {
            let mut s = beam_scene(
                LawKind::ExponentialSoftening,
                d_max,
                r_over_d * d_max,
                seed,
                micro(LawKind::ExponentialSoftening),
                opts.stop_fraction,
            );
            graded_per(opts, &mut s);
            s
        })
        .collect();
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let packings = shared_packings(&base, opts);
    let mut jobs = vec![];
    for &law in &laws {
        for &d in &heights {
            for (si, &seed) in seeds.iter().enumerate() {
                let soft = law.softens();
                let r = if soft { r_over_d * d } else { r_contact };
                let mut scene = beam_scene(law, d, r, seed, micro(law), opts.stop_fraction);
                graded_per(opts, &mut scene);
                if soft && base[si].graded.is_none() {
                    // The shared packing is the base's: uniform at every height, then.
                    scene.graded = None;
                }
                jobs.push(Job {
                    name: format!("{}_D{:.1}mm_s{}", law.key(), d * 1e3, seed),
                    scene,
                    packing: soft.then_some((si, d / d_max)),
                    picture: si == 0,
                });
            }
        }
    }
    let runs = run_jobs(jobs, &packings, opts)?;
    let (nh, ns) = (heights.len(), seeds.len());
    let experiment = table2d(&se["experiment"]);
    let mut s = SizeEffect {
        heights_m: heights.clone(),
        supports: opts.supports.clone().unwrap_or_else(|| "punch".into()),
        graded_band_over_depth: opts.graded,
        graded_coarsening: opts.graded_coarsening,
        stiffness_calibration: stiffness.clone(),
        strength_calibration: calibration.clone(),
        seeds: seeds.clone(),
        peak_loads_n: BTreeMap::new(),
        average_error_n: BTreeMap::new(),
        kic_mpa_sqrt_m: BTreeMap::new(),
        nominal_strength_mpa: BTreeMap::new(),
        crack_over_depth: BTreeMap::new(),
        process_zone_over_depth: BTreeMap::new(),
        mean_radius_m: BTreeMap::new(),
        laws: laws.iter().map(|l| l.key().to_string()).collect(),
        ordering_holds: None,
        experiment_bracketed: None,
        paper_peak_loads_n: BTreeMap::new(),
        paper_average_error_n: BTreeMap::new(),
        bazant_fit: BTreeMap::new(),
        provenance: Provenance::since(start),
        runs: vec![],
    };
    for (li, law) in laws.iter().enumerate() {
        let key = law.key().to_string();
        let grid = |f: &dyn Fn(&BendingResult) -> f64| -> Vec<Vec<f64>> {
            (0..nh)
                .map(|h| (0..ns).map(|k| f(&runs[(li * nh + h) * ns + k])).collect())
                .collect()
        };
        let peaks = grid(&|r| r.peak_load_n);
        s.average_error_n.insert(
            key.clone(),
            fracture::average_peak_error(&peaks, &experiment[..nh]),
        );
        s.peak_loads_n.insert(key.clone(), peaks);
        s.kic_mpa_sqrt_m
            .insert(key.clone(), grid(&|r| r.kic_mpa_sqrt_m));
        s.nominal_strength_mpa
            .insert(key.clone(), grid(&|r| r.nominal_strength_mpa));
        s.crack_over_depth.insert(
            key.clone(),
            grid(&|r| r.at_peak.crack_over_depth)
                .iter()
                .map(|v| mean(v))
                .collect(),
        );
        s.process_zone_over_depth.insert(
            key.clone(),
            grid(&|r| r.at_peak.process_zone_over_depth)
                .iter()
                .map(|v| mean(v))
                .collect(),
        );
        s.mean_radius_m.insert(
            key.clone(),
            (0..nh)
                .map(|h| runs[(li * nh + h) * ns].mean_radius_m)
                .collect(),
        );
        s.paper_peak_loads_n
            .insert(key.clone(), table2d(&se[key.as_str()])[..nh].to_vec());
        if let Some(e) = se["average_error_n"]
            .get(key.as_str())
            .and_then(|v| v.as_float())
        {
            s.paper_average_error_n.insert(key, e);
        }
    }
    s.paper_peak_loads_n
        .insert("experiment".into(), experiment[..nh].to_vec());
    let thickness = se["thickness_m"].as_float().unwrap_or(0.013);
    let ours = s.peak_loads_n.iter().map(|(k, v)| (k.clone(), v));
    let paper = s.paper_peak_loads_n.iter().map(|(k, v)| match k.as_str() {
        "experiment" => (k.clone(), v),
        _ => (format!("paper_{k}"), v),
    });
    for (key, loads) in ours.chain(paper) {
        if let Some(fit) = BazantFit::of(&s.heights_m, loads, thickness) {
            s.bazant_fit.insert(key, fit);
        }
    }
    if laws.len() == LawKind::all().len() {
        let at: Vec<HeightOrdering> = (0..nh).map(|h| s.ordering_at(h)).collect();
        s.experiment_bracketed = Some(at.iter().all(|o| o.bracketed));
        s.ordering_holds = Some(at.iter().all(|o| o.laws_ordered));
    }
    s.runs = runs;
    s.provenance = Provenance::since(start);
    write_size_effect(&opts.out, &s, se)?;
    Ok(s)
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

fn write_size_effect(dir: &Path, s: &SizeEffect, se: &toml::Value) -> Result<(), String> {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    // Table 4 as CSV.
    let mut csv = String::from("height_mm,seed,experiment_n");
    for law in &laws {
        csv.push_str(&format!(",paper_{law}_n,dembond_{law}_n"));
    }
    csv.push('\n');
    for h in 0..nh {
        for k in 0..ns {
            let exp = s.paper_peak_loads_n["experiment"][h].get(k).copied();
            csv.push_str(&format!(
                "{:.1},{},{}",
                s.heights_m[h] * 1e3,
                s.seeds[k],
                exp.map_or("".into(), |v| format!("{v}"))
            ));
            for &law in &laws {
                let p = s.paper_peak_loads_n[law][h].get(k).copied();
                csv.push_str(&format!(
                    ",{},{:.2}",
                    p.map_or("".into(), |v| format!("{v}")),
                    s.peak_loads_n[law][h][k]
                ));
            }
            csv.push('\n');
        }
    }
    write_text(&dir.join("table4_peak_loads.csv"), &csv)?;
    // Fig. 14: CMOD–load curves of the first seed, one panel per law.
    let panels: Vec<Panel> = laws
        .iter()
        .enumerate()
        .map(|(li, law)| Panel {
            title: format!("Fig. 14({}): {}", panel_letter(law), law_label(law)),
            x_label: "CMOD (mm)".into(),
            y_label: "load F (N, t = 13 mm)".into(),
            series: (0..nh)
                .map(|h| {
                    let r = &s.runs[(li * nh + h) * ns];
                    cmod_series(r, format!("D = {:.1} mm", r.depth_m * 1e3))
                })
                .collect(),
        })
        .collect();
    svg(&dir.join("fig14_cmod_load.svg"), &panels)?;
    // Fig. 15: log σ_N against log D, with Bažant's law at the experiment's fit.
    let b = se["bazant_b"].as_float().unwrap_or(0.156);
    let d0 = se["bazant_d0_m"].as_float().unwrap_or(0.0516);
    let t = se["thickness_m"].as_float().unwrap_or(0.013);
    let (dlo, dhi) = (0.8 * s.heights_m[0], 1.25 * s.heights_m[nh - 1]);
    // Bažant's law with B (f_t = 3.45 MPa) and D0 (m), as log10 σ_N (MPa) against log10 D (mm).
    let bazant_curve = |b: f64, d0: f64| -> Vec<(f64, f64)> {
        (0..=40)
            .map(|k| {
                let d = dlo * (dhi / dlo).powf(k as f64 / 40.0);
                (
                    (d * 1e3).log10(),
                    (1e-6 * fracture::bazant_nominal_strength(b, FT_PAPER_PA, d, d0)).log10(),
                )
            })
            .collect()
    };
    let points = |loads: &Vec<Vec<f64>>| -> Vec<(f64, f64)> {
        (0..nh)
            .flat_map(|h| {
                let d = s.heights_m[h];
                loads[h]
                    .iter()
                    .map(move |&f| {
                        (
                            (d * 1e3).log10(),
                            (1e-6 * fracture::nominal_strength(f, d, t)).log10(),
                        )
                    })
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let mut series = vec![
        Series::line(
            format!("Bažant, B = {b}, D0 = {:.1} mm", d0 * 1e3),
            bazant_curve(b, d0),
        ),
        Series::markers("experiment", points(&s.paper_peak_loads_n["experiment"])),
    ];
    if let Some(fit) = s.bazant_fit.get("exponential_softening") {
        // Our exponential beams' own fit, beside the experiment's law.
        let curve = bazant_curve(fit.b, fit.d0_mm * 1e-3);
        series.push(Series::line(
            format!(
                "exponential (dembond) fitted, B = {:.3}, D0 = {:.1} mm",
                fit.b, fit.d0_mm
            ),
            curve,
        ));
    }
    for &law in &laws {
        series.push(Series::markers(
            format!("{} (dembond)", law_label(law)),
            points(&s.peak_loads_n[law]),
        ));
    }
    svg(
        &dir.join("fig15_size_effect.svg"),
        &[Panel {
            title: "Fig. 15: nominal strength against height".into(),
            x_label: "log10 D (mm)".into(),
            y_label: "log10 σ_N (MPa)".into(),
            series,
        }],
    )?;
    write_json(&dir.join("summary.json"), s)?;
    write_text(&dir.join("report.md"), &size_effect_report(s))
}

/// The letter of `law`'s panel in the paper's Fig. 14 (a contact bond, b linear, c exponential).
fn panel_letter(law: &str) -> &'static str {
    match law {
        "contact_bond" => "a",
        "linear_softening" => "b",
        _ => "c",
    }
}

fn size_effect_report(s: &SizeEffect) -> String {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws: Vec<&str> = s.laws.iter().map(String::as_str).collect();
    let p = &s.provenance;
    let softening = laws.iter().find(|l| **l != "contact_bond");
    let d_over_r = softening.map_or("150".into(), |l| {
        format!("{:.0}", s.heights_m[0] / s.mean_radius_m[*l][0])
    });
    let mut out = format!(
        "# Size effect of mode I fracture (paper sections 4.2–4.4, Table 4, Figs. 14–16)\n\n\
         Three-point bending with the Table 3 parameters; R̄ = D/{d_over_r} for the softening laws (one \
         packing per seed, scaled to every height: geometrically similar specimens), R̄ = 0.5 mm \
         for the contact bond. Loads for t = 13 mm. `{}` on {}, {} threads, {}; \
         **wall time {:.0} s ({:.1} min)** for {} runs (their own times, reused runs \
         included, sum to {:.2} core-hours). Supports: {}. Packings: {}.\n\n",
        p.command,
        p.date,
        p.threads,
        p.machine,
        p.wall_s,
        p.wall_s / 60.0,
        s.runs.len(),
        s.runs.iter().map(|r| r.wall_s).sum::<f64>() / 3600.0,
        s.supports,
        match s.graded_band_over_depth {
            Some(w) => format!(
                "graded, fine in a band {w} D wide around mid-span, {} times \
                 coarser elsewhere where that is at most D/50 (uniform otherwise)",
                s.graded_coarsening
            ),
            None => "uniform".into(),
        }
    );
    if let Some(c) = &s.stiffness_calibration {
        out.push_str(
            "Stiffnesses calibrated to Table 2's E and ν on our packing (uniaxial compression, \
             50 × 100 mm, R̄ = 0.5 mm; K_s/K_n set by secant on ν, both scaled by E's error, until \
             E is within 2 % and ν within 0.005 of Table 2's, at most 4 rounds), before the \
             strengths:\n\n\
             | law | K_n (GN/m) | K_s (GN/m) | K_s/K_n | rounds | E, ν with Table 3 | E, ν calibrated | Table 2 |\n\
             | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for (law, k) in c {
            out.push_str(&format!(
                "| {law} | {:.2} | {:.2} | {:.3} | {} | {:.2} GPa, {:.3} | {:.2} GPa, {:.3} | {:.2} GPa, {:.2} |\n",
                k.kn_n_per_m * 1e-9,
                k.ks_n_per_m * 1e-9,
                k.ks_n_per_m / k.kn_n_per_m,
                k.rounds,
                k.e_table3_gpa,
                k.nu_table3,
                k.e_calibrated_gpa,
                k.nu_calibrated,
                k.e_paper_gpa,
                k.nu_paper
            ));
        }
        out.push('\n');
    }
    if let Some(c) = &s.strength_calibration {
        out.push_str(
            "Strengths calibrated to Table 2's tensile strength on our packing (Brazilian disk, \
             50 mm, R̄ = 0.5 mm; σ_t and σ_s of Table 3 scaled by one factor per law, by secant \
             rounds until f_t is within 2 % of Table 2's or the rounds allowed \
             (`--calibration-rounds`) run out; one round is one proportional step):\n\n\
             | law | factor | rounds | f_t with Table 3 (MPa) | f_t calibrated (MPa) | Table 2 (MPa) |\n\
             | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for (law, k) in c {
            out.push_str(&format!(
                "| {law} | {:.3} | {} | {:.2} | {:.2} | {:.2} |\n",
                k.factor, k.rounds, k.ft_table3_mpa, k.ft_calibrated_mpa, k.ft_paper_mpa
            ));
        }
        out.push('\n');
    }
    if laws.len() < LawKind::all().len() {
        let run: Vec<&str> = laws.iter().map(|l| law_label(l)).collect();
        out.push_str(&format!(
            "Laws run (`--laws`): {} only; the paper's ordering of the three laws is not \
             assessed.\n\n",
            run.join(", ")
        ));
    }
    let columns: String = laws
        .iter()
        .map(|l| format!(" {} |", law_label(l)))
        .collect();
    out.push_str(&format!(
        "## Table 4: peak loads (N), paper / dembond\n\n\
         | D (mm) | specimen | experiment |{columns}\n\
         | ---: | ---: | ---: |{}\n",
        " ---: |".repeat(laws.len())
    ));
    for h in 0..nh {
        for k in 0..ns {
            let exp = s.paper_peak_loads_n["experiment"][h]
                .get(k)
                .map_or("–".into(), |v| format!("{v}"));
            out.push_str(&format!(
                "| {:.1} | {} | {exp} |",
                s.heights_m[h] * 1e3,
                k + 1
            ));
            for &law in &laws {
                let paper = s.paper_peak_loads_n[law][h]
                    .get(k)
                    .map_or("–".into(), |v| format!("{v}"));
                out.push_str(&format!(
                    " {paper} / **{:.1}** |",
                    s.peak_loads_n[law][h][k]
                ));
            }
            out.push('\n');
        }
    }
    out.push_str("| average error | | 0.0 |");
    for &law in &laws {
        out.push_str(&format!(
            " {} / **{:.1}** |",
            s.paper_average_error_n
                .get(law)
                .map_or("–".into(), |v| format!("{v}")),
            s.average_error_n[law]
        ));
    }
    out.push_str(&format!(
        "\n\nAverage error: the mean over the heights of |mean simulated − mean experimental \
         peak|{}.\n\n",
        if nh < 4 {
            " (over the quick variant's heights only)"
        } else {
            ""
        },
    ));
    match (s.experiment_bracketed, s.ordering_holds) {
        (Some(bracketed), Some(ordered)) => {
            out.push_str(
                "Mean peaks (N) and the paper's ordering at each height:\n\n\
                 | D (mm) | experiment | contact bond | linear softening | exponential softening | \
                 contact bond < experiment < linear | contact bond < exponential < linear |\n\
                 | ---: | ---: | ---: | ---: | ---: | --- | --- |\n",
            );
            for h in 0..nh {
                let o = s.ordering_at(h);
                let yes = |b: bool| if b { "yes" } else { "**no**" };
                out.push_str(&format!(
                    "| {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {} |\n",
                    s.heights_m[h] * 1e3,
                    o.experiment,
                    o.contact,
                    o.linear,
                    o.exponential,
                    yes(o.bracketed),
                    yes(o.laws_ordered)
                ));
            }
            let holds = |b: bool| if b { "holds" } else { "does not hold" };
            out.push_str(&format!(
                "\nAt every height: contact bond below the experiment and linear softening above \
                 it **{}**; contact bond < exponential < linear softening **{}**.\n\n",
                holds(bracketed),
                holds(ordered)
            ));
        }
        _ => {
            out.push_str(&format!(
                "Mean peaks (N) at each height:\n\n| D (mm) | experiment |{columns}\n\
                 | ---: | ---: |{}\n",
                " ---: |".repeat(laws.len())
            ));
            for h in 0..nh {
                out.push_str(&format!(
                    "| {:.1} | {:.1} |",
                    s.heights_m[h] * 1e3,
                    mean(&s.paper_peak_loads_n["experiment"][h])
                ));
                for &law in &laws {
                    out.push_str(&format!(" {:.1} |", mean(&s.peak_loads_n[law][h])));
                }
                out.push('\n');
            }
            out.push('\n');
        }
    }
    out.push_str(
        "## Bažant's law fitted to each column (Eq. (20))\n\n\
         A least-squares line through (D, 1/σ_N²) of every specimen (Bažant's regression). B f_t is \
         the small-size limit of σ_N (a strength), B f_t √D_0 sets σ_N ≈ B f_t √(D_0/D) at large \
         sizes (a toughness); B with f_t = 3.45 MPa. The paper quotes B = 0.156, D_0 = 51.6 mm \
         for the experiment.\n\n\
         | peaks | B f_t (MPa) | B | D_0 (mm) | B f_t √D_0 (MPa√m) |\n\
         | --- | ---: | ---: | ---: | ---: |\n",
    );
    let mut fit_rows = vec![("experiment".to_string(), "experiment".to_string())];
    for &law in &laws {
        fit_rows.push((format!("paper_{law}"), format!("paper, {}", law_label(law))));
        fit_rows.push((law.to_string(), format!("**dembond, {}**", law_label(law))));
    }
    for (key, label) in fit_rows {
        match s.bazant_fit.get(&key) {
            Some(f) => out.push_str(&format!(
                "| {label} | {:.3} | {:.3} | {:.1} | {:.4} |\n",
                f.b_ft_mpa, f.b, f.d0_mm, f.large_size_mpa_sqrt_m
            )),
            None => out.push_str(&format!("| {label} | – | – | – | – |\n")),
        }
    }
    out.push('\n');
    out.push_str(
        "## K_IC (Eq. 19) and the fracture process zone at the peak (Fig. 16)\n\n\
         | D (mm) | law | R̄ (mm) | mean K_IC (MPa√m) | mean σ_N (MPa) | L_c/D | L_p/D |\n\
         | ---: | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for h in 0..nh {
        for &law in &laws {
            out.push_str(&format!(
                "| {:.1} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |\n",
                s.heights_m[h] * 1e3,
                law_label(law),
                s.mean_radius_m[law][h] * 1e3,
                mean(&s.kic_mpa_sqrt_m[law][h]),
                mean(&s.nominal_strength_mpa[law][h]),
                s.crack_over_depth[law][h],
                s.process_zone_over_depth[law][h],
            ));
        }
    }
    out.push_str(
        "\nL_c: broken crack above the notch tip; L_p: band of softened, unbroken bonds beyond \
         it (both within D/4 of mid-span).\n\n\
         ![Fig. 14](fig14_cmod_load.svg)\n\n![Fig. 15](fig15_size_effect.svg)\n\n### Fig. 16: \
         cracks at the peak (first specimen of each height)\n\n",
    );
    for &law in &laws {
        for h in 0..nh {
            let r = &s.runs[(laws.iter().position(|l| *l == law).unwrap_or(0) * nh + h) * ns];
            out.push_str(&format!(
                "- {} D = {:.1} mm: [cracks_at_peak.svg](runs/{}_D{:.1}mm_s{}/cracks_at_peak.svg)\n",
                law_label(law),
                r.depth_m * 1e3,
                law,
                r.depth_m * 1e3,
                r.seed
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stiffness rounds converge on a packing whose ν and E follow the trend measured on ours
    /// (2026-12-18, exponential law, 50 × 100 mm: K_s/K_n 0.714, 1.0, 1.3, 1.6 gave ν 0.202,
    /// 0.142, 0.098, 0.067 and E 15.10, 16.29, 17.15, 17.78 GPa at K_n = 19 GN/m), here a smooth
    /// fit of it.
    #[test]
    fn stiffness_rounds_converge_on_a_packing_like_ours() {
        let packing = |m: Micro| {
            let q = m.ks / m.kn;
            let e = 15.10 * (m.kn / 19e9) * (q / 0.714).powf(0.23);
            (e, 0.202 * (0.714 / q).powf(1.1))
        };
        let target = (15.21, 0.15);
        let mut m = Micro {
            kn: 19e9,
            ks: 13.57e9,
            tensile: 6e6,
            shear: 12e6,
            fracture_energy: 61.0,
        };
        let (mut last, mut rounds) = (None, 0);
        let mut got = packing(m);
        while (got.0 - target.0).abs() > STIFFNESS_TOLERANCE.0 * target.0
            || (got.1 - target.1).abs() > STIFFNESS_TOLERANCE.1
        {
            (m, last) = stiffness_step(m, got, target, last);
            got = packing(m);
            rounds += 1;
            assert!(rounds <= STIFFNESS_ROUNDS, "not converged: {got:?}");
        }
        assert!(
            (0.9..1.1).contains(&(m.ks / m.kn)),
            "K_s/K_n {}",
            m.ks / m.kn
        );
        assert_eq!((m.tensile, m.shear, m.fracture_energy), (6e6, 12e6, 61.0));
    }
}
