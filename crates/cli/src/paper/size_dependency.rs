//! Particle-size dependency (section 3.3, Figs. 12–13): K_IC of the contact bond and the
//! exponential bond over R̄ on a D = 100 mm beam.

use super::*;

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

/// Section 3.3: contact bond and exponential softening bond at D = 100 mm for three mean radii.
pub fn size_dependency(opts: &StudyOptions) -> Result<SizeDependency, String> {
    let start = Instant::now();
    let data = paper();
    let sd = &data["size_dependency"];
    let micro = size_dependency_micro(sd);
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
    let laws = [LawKind::ContactBond, LawKind::ExponentialSoftening];
    let coarse_mean = opts.graded.map(|_| depth * GRADED_COARSE_OVER_DEPTH);
    let mut jobs = vec![];
    for law in laws {
        for &r in &radii {
            for &seed in &seeds {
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
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let (all, rejected) = run_jobs_rejecting(jobs, &[], opts)?;
    let (n, ns) = (radii.len(), seeds.len());
    // A packing rejected for one law is rejected for both (they share it): so are its runs.
    let kept: Vec<bool> = (0..n * ns)
        .map(|q| (0..laws.len()).all(|i| all[i * n * ns + q].is_some()))
        .collect();
    if kept.iter().all(|k| !k) {
        return Err(format!(
            "every specimen was rejected: {}",
            rejected.join("; ")
        ));
    }
    let mut kic: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut peaks = BTreeMap::new();
    let mut kic_by_seed = BTreeMap::new();
    for (i, law) in laws.iter().enumerate() {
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
        kic.insert(law.key().to_string(), k.iter().map(|v| mean(v)).collect());
        peaks.insert(law.key().to_string(), f.iter().map(|v| mean(v)).collect());
        kic_by_seed.insert(law.key().to_string(), k);
    }
    let ke = kic["exponential_softening"].clone();
    // Pooled sample variance over the radii, relative to each radius's mean.
    let scatter = (ns > 1).then(|| {
        let pooled: f64 = kic_by_seed["exponential_softening"]
            .iter()
            .map(|v| {
                let m = mean(v);
                v.iter().map(|x| (x / m - 1.0).powi(2)).sum::<f64>() / (v.len().max(2) - 1) as f64
            })
            .sum::<f64>()
            / n as f64;
        pooled.sqrt()
    });
    let each_e = &kic_by_seed["exponential_softening"];
    let standard_error = (ns > 1).then(|| {
        each_e
            .iter()
            .map(|v| {
                let m = mean(v);
                let var =
                    v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len().max(2) - 1) as f64;
                (var / v.len() as f64).sqrt()
            })
            .collect::<Vec<_>>()
    });
    let slope = (ns > 1).then(|| {
        let pts: Vec<(f64, f64)> = radii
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
    let paper_kic = sd["kic_exponential_mpa_sqrt_m"].as_float().unwrap_or(0.777);
    let points: Vec<(f64, f64)> = radii
        .iter()
        .zip(&kic["contact_bond"])
        .map(|(&r, &k)| (r, k * 1e6))
        .collect();
    let alpha = fracture::potyondy_cundall_alpha(&points, micro.tensile);
    let summary = SizeDependency {
        depth_m: depth,
        mean_radius_m: radii.clone(),
        graded_band_over_depth: opts.graded,
        graded_coarse_radius_m: coarse_mean,
        seeds,
        kic_mpa_sqrt_m: kic,
        peak_loads_n: peaks,
        kic_by_seed_mpa_sqrt_m: kic_by_seed,
        exponential_kic_spread_rel: (hi - lo) / mean(&ke),
        exponential_kic_scatter_rel: scatter,
        exponential_kic_standard_error_mpa_sqrt_m: standard_error,
        exponential_kic_slope_per_sqrt_mm: slope,
        exponential_kic_vs_paper_rel: mean(&ke) / paper_kic - 1.0,
        contact_bond_alpha: alpha,
        paper_kic_exponential_mpa_sqrt_m: paper_kic,
        paper_contact_bond_alpha: sd["kic_contact_bond_alpha"].as_float().unwrap_or(2.12),
        rejected_specimens: rejected,
        provenance: Provenance::since(start),
        // Job order (law, radius, seed), the rejected specimens' runs left out.
        runs: all
            .into_iter()
            .enumerate()
            .filter(|(q, _)| kept[q % (n * ns)])
            .filter_map(|(_, r)| r)
            .collect(),
    };
    write_size_dependency(&opts.out, &summary, micro.tensile)?;
    Ok(summary)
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

fn write_size_dependency(dir: &Path, s: &SizeDependency, sigma_t: f64) -> Result<(), String> {
    let n = s.mean_radius_m.len();
    // Fig. 12: CMOD–load curves, one panel per law.
    let panels: Vec<Panel> = ["contact_bond", "exponential_softening"]
        .iter()
        .enumerate()
        .map(|(i, law)| Panel {
            title: format!("Fig. 12({}): {}", ["a", "b"][i], law_label(law)),
            x_label: "CMOD (mm)".into(),
            y_label: "load F (N, t = 13 mm)".into(),
            // Seed 1 of each radius (every seed's curve is in its run folder).
            series: (0..n)
                .filter_map(|k| s.first_run(law, k))
                .map(|r| {
                    cmod_series(
                        r,
                        format!("R̄ = {:.2} mm, seed {}", r.mean_radius_m * 1e3, r.seed),
                    )
                })
                .collect(),
        })
        .collect();
    svg(&dir.join("fig12_cmod_load.svg"), &panels)?;
    // Fig. 13: K_IC against √R̄, with Eq. (18) at the fitted α.
    let sqrt_r = |r: f64| (r * 1e3).sqrt();
    let r_hi = s.mean_radius_m.iter().fold(0.0f64, |a, &b| a.max(b));
    let fit: Vec<(f64, f64)> = (0..=20)
        .map(|k| {
            let r = r_hi * 1.1 * k as f64 / 20.0;
            (
                sqrt_r(r),
                1e-6 * sigma_t * (std::f64::consts::PI * s.contact_bond_alpha * r).sqrt(),
            )
        })
        .collect();
    let pts = |law: &str| -> Vec<(f64, f64)> {
        s.mean_radius_m
            .iter()
            .zip(&s.kic_mpa_sqrt_m[law])
            .map(|(&r, &k)| (sqrt_r(r), k))
            .collect()
    };
    let each = |law: &str| -> Vec<(f64, f64)> {
        s.mean_radius_m
            .iter()
            .zip(&s.kic_by_seed_mpa_sqrt_m[law])
            .flat_map(|(&r, v)| v.iter().map(move |&k| (sqrt_r(r), k)))
            .collect()
    };
    let flat = vec![
        (0.0, s.paper_kic_exponential_mpa_sqrt_m),
        (sqrt_r(r_hi * 1.1), s.paper_kic_exponential_mpa_sqrt_m),
    ];
    svg(
        &dir.join("fig13_kic_sqrt_radius.svg"),
        &[Panel {
            title: "Fig. 13: K_IC against √R̄".into(),
            x_label: "√R̄ (√mm)".into(),
            y_label: "K_IC (MPa·√m)".into(),
            series: {
                let mean_of = if s.seeds.len() > 1 {
                    format!(", mean of up to {}", s.seeds.len())
                } else {
                    String::new()
                };
                // Each specimen first, so that the means are drawn on top of them.
                let mut v = vec![];
                if s.seeds.len() > 1 {
                    v.push(Series::markers(
                        "contact bond, each specimen",
                        each("contact_bond"),
                    ));
                    v.push(Series::markers(
                        "exponential softening, each specimen",
                        each("exponential_softening"),
                    ));
                }
                v.extend([
                    Series::markers(
                        format!("contact bond (dembond{mean_of})"),
                        pts("contact_bond"),
                    ),
                    Series::markers(
                        format!("exponential softening (dembond{mean_of})"),
                        pts("exponential_softening"),
                    ),
                    Series::line(
                        format!("Eq. (18), fitted α = {:.2}", s.contact_bond_alpha),
                        fit,
                    ),
                    Series::line("paper: exponential 0.777 MPa·√m", flat),
                ]);
                v
            },
        }],
    )?;
    let mut csv = String::from("law,mean_radius_m,seed,peak_load_n,kic_mpa_sqrt_m,steps,wall_s\n");
    for r in &s.runs {
        csv.push_str(&format!(
            "{},{:e},{},{:.4},{:.5},{},{:.1}\n",
            r.law, r.mean_radius_m, r.seed, r.peak_load_n, r.kic_mpa_sqrt_m, r.steps, r.wall_s
        ));
    }
    write_text(&dir.join("kic.csv"), &csv)?;
    write_json(&dir.join("summary.json"), s)?;
    write_text(&dir.join("report.md"), &size_dependency_report(s))
}

fn size_dependency_report(s: &SizeDependency) -> String {
    let p = &s.provenance;
    let mut out = format!(
        "# Particle-size dependency (paper section 3.3, Figs. 12–13)\n\n\
         Three-point bending, D = {:.0} mm, σ_t = 6 MPa, σ_s = 12 MPa, g_f = 61 N/m, {} per \
         radius{}{}. `{}` on {}, {} threads, {}; wall time {:.0} s (the kept runs' own times, \
         reused ones included, sum to {:.1} core-hours).\n\n\
         | R̄ (mm) | particles | contact bond F_max (N) | contact bond K_IC (MPa√m) | \
         exponential F_max (N) | exponential K_IC (MPa√m) | exponential K_IC of each specimen |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n",
        s.depth_m * 1e3,
        if s.seeds.len() == 1 {
            "one specimen (seed 1)".to_string()
        } else {
            format!("{} specimens (seeds 1–{})", s.seeds.len(), s.seeds.len())
        },
        if s.seeds.len() == 1 {
            ""
        } else {
            "; loads and K_IC are means over the specimens"
        },
        match (s.graded_band_over_depth, s.graded_coarse_radius_m) {
            (Some(w), Some(c)) => format!(
                "; graded packings: R̄ in a band {w} D wide around mid-span, mean radius {:.2} mm \
                 elsewhere for every R̄ (so the beams differ only where the crack runs)",
                c * 1e3
            ),
            _ => String::new(),
        },
        p.command,
        p.date,
        p.threads,
        p.machine,
        p.wall_s,
        s.runs.iter().map(|r| r.wall_s).sum::<f64>() / 3600.0
    );
    for (i, r) in s.mean_radius_m.iter().enumerate() {
        let v = &s.kic_by_seed_mpa_sqrt_m["exponential_softening"][i];
        // A few specimens are listed; many are summarized by their range.
        let each = if v.len() <= 5 {
            let each: Vec<String> = v.iter().map(|k| format!("{k:.3}")).collect();
            each.join(" / ")
        } else {
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &k| {
                    (a.min(k), b.max(k))
                });
            format!("{lo:.3} – {hi:.3} ({} specimens)", v.len())
        };
        let se = s
            .exponential_kic_standard_error_mpa_sqrt_m
            .as_ref()
            .map_or(String::new(), |e| format!(" ± {:.3}", e[i]));
        out.push_str(&format!(
            "| {:.2} | {} | {:.1} | {:.3} | {:.1} | {:.3}{se} | {each} |\n",
            r * 1e3,
            s.first_run("exponential_softening", i)
                .map_or(0, |r| r.n_particles),
            s.peak_loads_n["contact_bond"][i],
            s.kic_mpa_sqrt_m["contact_bond"][i],
            s.peak_loads_n["exponential_softening"][i],
            s.kic_mpa_sqrt_m["exponential_softening"][i],
        ));
    }
    out.push_str(&format!(
        "\n| figure | paper | dembond |\n| --- | ---: | ---: |\n\
         | exponential K_IC (MPa√m) | 0.777, constant | mean {:.3} ({:+.1} %) |\n\
         | spread of the exponential K_IC over R̄, (max−min)/mean | ≈ 0 | {:.1} % |\n\
         {}{}\
         | contact bond α of Eq. (18) | {:.2} | {:.2} |\n\n\
         ![CMOD–load](fig12_cmod_load.svg)\n\n![K_IC against √R̄](fig13_kic_sqrt_radius.svg)\n\n\
         Each run's curve, summary and crack picture at the peak are in `runs/`.\n",
        mean(&s.kic_mpa_sqrt_m["exponential_softening"]),
        100.0 * s.exponential_kic_vs_paper_rel,
        100.0 * s.exponential_kic_spread_rel,
        s.exponential_kic_scatter_rel
            .map_or(String::new(), |c| format!(
                "| scatter between specimens of one radius (pooled std/mean; a mean's standard \
             error is this/√(specimens), {} at most) | – | {:.1} % |\n",
                s.seeds.len(),
                100.0 * c
            )),
        s.exponential_kic_slope_per_sqrt_mm
            .map_or(String::new(), |(b, e)| format!(
                "| slope of the exponential K_IC against √R̄, least squares over every specimen \
                 (MPa√m per √mm, ± standard error) | 0 | {b:+.3} ± {e:.3} ({:.1} standard errors) |\n",
                b / e
            )),
        s.paper_contact_bond_alpha,
        s.contact_bond_alpha,
    ));
    if !s.rejected_specimens.is_empty() {
        out.push_str(&format!(
            "\n**Rejected runs** ({}: a defective packing, or a run that lost its load to a \
             mechanism; the specimen is left out for both laws at that radius):\n\n",
            s.rejected_specimens.len()
        ));
        for why in &s.rejected_specimens {
            out.push_str(&format!("- {why}\n"));
        }
    }
    out
}
