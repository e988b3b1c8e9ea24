//! The paper's three-point-bending studies: particle-size dependency (section 3.3, Figs. 12–13)
//! and the size effect (sections 4.2–4.4, Table 4, Figs. 14–16). Each study is a list of
//! independent beam runs spread over the cores (rayon), then a summary, CSVs, charts and a
//! Markdown report that puts the paper's numbers beside ours.

use super::bending::{self, BendingResult, BendingScene};
use super::model::Particles;
use super::output;
use super::packing::PackingReport;
use crate::fracture;
use crate::laws::LawKind;
use crate::plot::{Panel, Series};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// The embedded three-point-bending scene (section 3.3 defaults).
pub const THREE_POINT_BENDING: &str = include_str!("../../scenes/three_point_bending.toml");

/// The paper's tables (a copy of `shared/reference/paper_data.toml`).
pub const PAPER_DATA: &str = include_str!("../../reference/paper_data.toml");

/// Ratio R_max/R_min of every packing in these studies (section 3.3).
pub const RADIUS_RATIO: f64 = 1.6;

/// Platen velocity of the studies (m/s). Measured on D = 50 mm, R̄ = 1 mm, exponential law:
/// the peak is 250.7 N at 0.0025 m/s, +0.7 % at 0.01, +2.2 % at 0.02 and +6.2 % at 0.04; 0.02
/// keeps the 36-run size-effect study within the hour on two cores.
pub const STUDY_VELOCITY_M_PER_S: f64 = 0.02;

/// The studies stop once the load has fallen to this fraction of its peak.
pub const STUDY_STOP_FRACTION: f64 = 0.7;

/// How to run a study.
#[derive(Clone, Debug)]
pub struct StudyOptions {
    /// Output folder.
    pub out: PathBuf,
    /// The quick variant (coarser particles, fewer specimens) for CI.
    pub quick: bool,
    /// No progress output.
    pub quiet: bool,
    /// Specimens (seeds) per height of the size-effect study, per radius of the size dependency;
    /// `None`: the study's own (size effect 3, or 1 when quick; size dependency 1).
    pub seeds: Option<usize>,
    /// Factor on the softening laws' mean radii (1: the paper's; the contact bond's 0.5 mm of
    /// the size effect is part of its calibration and stays).
    pub coarsen: f64,
    /// Stop each beam once its load has fallen to this fraction of the peak.
    pub stop_fraction: f64,
    /// The beams' supports (`punch` or `hinge`, see `bending::Beam::supports`); `None`: the
    /// embedded scene's (punch).
    pub supports: Option<String>,
    /// Graded packings, fine in a band this many D wide around mid-span. Size effect:
    /// `graded_coarsening` times coarser elsewhere (where that coarse radius is at most D/50);
    /// size dependency: mean radius D/50 elsewhere for every R̄.
    pub graded: Option<f64>,
    /// How much coarser the coarse part of a graded beam is (default [`GRADED_COARSENING`]).
    pub graded_coarsening: f64,
    /// Graded beams: `graded.seam_bond_gap`, bond the pairs across the band's edges within this
    /// many smaller radii (`None`: only touching pairs, as everywhere).
    pub seam_bond_gap: Option<f64>,
    /// Size effect: scale each law's σ_t and σ_s so that our packing's Brazilian f_t matches
    /// Table 2 (see `calibrate_strengths`).
    pub calibrate_strengths: bool,
    /// Most secant rounds of that calibration (1: one proportional step).
    pub calibration_rounds: usize,
    /// Reuse the finished runs in `out/runs/` whose `scene.toml` is the job's scene (to resume an
    /// interrupted study, or to add specimens to one). The check is on the scene alone, not on
    /// the dembond that ran it: after changing dembond, start a new folder.
    pub reuse_runs: bool,
}

/// How much coarser than the fine band the coarse part of a graded study beam is, by default.
pub const GRADED_COARSENING: f64 = 3.0;

/// Make `s` graded per `opts.graded`, where its coarse radius would be at most D/50 and the
/// scene stays valid (no snap-back); otherwise leave it uniform.
fn graded_per(opts: &StudyOptions, s: &mut BendingScene) {
    let Some(width) = opts.graded else { return };
    let (d, pk) = (s.specimen.depth_m, &s.packing);
    let coarse_mean = opts.graded_coarsening * 0.5 * (pk.radius_min_m + pk.radius_max_m);
    if coarse_mean > d / 50.0 * (1.0 + 1e-9) {
        return;
    }
    make_graded(width, coarse_mean, opts, s);
}

/// Make `s` graded: its `[packing]` radii in a band `width`·D wide around mid-span, coarse disks
/// of mean radius `coarse_mean` (m) elsewhere; left uniform if that scene would be invalid.
fn make_graded(width: f64, coarse_mean: f64, opts: &StudyOptions, s: &mut BendingScene) {
    let d = s.specimen.depth_m;
    let coarse_min = 2.0 * coarse_mean / (1.0 + RADIUS_RATIO);
    s.graded = Some(super::bending::Graded {
        band_width_over_depth: width,
        coarse_radius_min_m: coarse_min,
        coarse_radius_max_m: RADIUS_RATIO * coarse_min,
        seam_bond_gap: opts.seam_bond_gap,
    });
    if let Err(e) = s.validate() {
        if !opts.quiet {
            eprintln!(
                "dembond: D = {d} m, {}: no graded packing ({e}); uniform instead",
                s.bond.law
            );
        }
        s.graded = None;
    }
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            out: PathBuf::from("out"),
            quick: false,
            quiet: false,
            seeds: None,
            coarsen: 1.0,
            stop_fraction: STUDY_STOP_FRACTION,
            supports: None,
            graded: None,
            graded_coarsening: GRADED_COARSENING,
            seam_bond_gap: None,
            calibrate_strengths: false,
            calibration_rounds: CALIBRATION_ROUNDS,
            reuse_runs: false,
        }
    }
}

fn paper() -> toml::Table {
    PAPER_DATA.parse().expect("the embedded paper data parses")
}

fn floats(v: &toml::Value) -> Vec<f64> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                .collect()
        })
        .unwrap_or_default()
}

fn table2d(v: &toml::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .map(|a| a.iter().map(floats).collect())
        .unwrap_or_default()
}

/// Bond parameters of a run: σ_t, σ_s (Pa), g_f (N/m).
#[derive(Clone, Copy, Debug)]
struct Micro {
    tensile: f64,
    shear: f64,
    fracture_energy: f64,
}

/// The size-dependency beam (section 3.3: σ_t = 6 MPa, σ_s = 12 MPa, g_f = 61 N/m) of depth `d`
/// and mean radius `r_mean`, seed 1, at the studies' velocity and stop fraction.
pub fn size_dependency_scene(law: LawKind, d: f64, r_mean: f64) -> BendingScene {
    let micro = size_dependency_micro(&paper()["size_dependency"]);
    beam_scene(law, d, r_mean, 1, micro, STUDY_STOP_FRACTION)
}

/// The bond parameters of section 3.3 from paper_data.toml's `[size_dependency]`.
fn size_dependency_micro(sd: &toml::Value) -> Micro {
    Micro {
        tensile: sd["tensile_strength_pa"].as_float().unwrap_or(6e6),
        shear: sd["shear_strength_pa"].as_float().unwrap_or(12e6),
        fracture_energy: sd["fracture_energy_n_per_m"].as_float().unwrap_or(61.0),
    }
}

/// A beam scene from the embedded defaults with depth `d`, mean radius `r_mean`, seed and law.
fn beam_scene(law: LawKind, d: f64, r_mean: f64, seed: u64, m: Micro, stop: f64) -> BendingScene {
    let mut s = BendingScene::parse(THREE_POINT_BENDING).expect("the embedded scene is valid");
    s.specimen.depth_m = d;
    s.packing.radius_min_m = 2.0 * r_mean / (1.0 + RADIUS_RATIO);
    s.packing.radius_max_m = RADIUS_RATIO * s.packing.radius_min_m;
    s.packing.seed = seed;
    s.bond.law = law.key().into();
    s.bond.tensile_strength_pa = m.tensile;
    s.bond.shear_strength_pa = m.shear;
    s.bond.fracture_energy_n_per_m = if law.softens() {
        m.fracture_energy
    } else {
        0.0
    };
    s.loading.max_deflection_m = 0.02 * d;
    s.loading.velocity_m_per_s = STUDY_VELOCITY_M_PER_S;
    s.loading.stop_force_fraction = stop;
    s
}

/// One run of a study.
pub(crate) struct Job {
    name: String,
    scene: BendingScene,
    /// Index of a shared packing and the factor to scale it by, if the packing is shared.
    packing: Option<(usize, f64)>,
    /// Write the crack picture at the peak.
    picture: bool,
}

impl Job {
    /// A run of `scene` with its own packing and no crack picture.
    pub(crate) fn new(name: String, scene: BendingScene) -> Self {
        Job {
            name,
            scene,
            packing: None,
            picture: false,
        }
    }

    /// Write the crack picture at the peak too.
    pub(crate) fn with_picture(mut self) -> Self {
        self.picture = true;
        self
    }

    /// The run on the shared packing `index` of [`run_jobs`]' list (at its own scale).
    pub(crate) fn on_packing(mut self, index: usize) -> Self {
        self.packing = Some((index, 1.0));
        self
    }

    /// Relative cost, for scheduling the largest runs first: particles × steps ∝ (D/R̄)³, the
    /// particles of a graded beam's coarse part fewer by (R̄/R̄_coarse)².
    fn cost(&self) -> f64 {
        let s = &self.scene;
        let r = 0.5 * (s.packing.radius_min_m + s.packing.radius_max_m);
        let particles = match &s.graded {
            Some(g) => {
                let band = g.band_width_over_depth / s.specimen.length_over_depth;
                let coarse = 0.5 * (g.coarse_radius_min_m + g.coarse_radius_max_m);
                band + (1.0 - band) * (r / coarse).powi(2)
            }
            None => 1.0,
        };
        particles * (s.specimen.depth_m / r).powi(3)
    }
}

/// Run the jobs over the cores, largest first; each run's files go to `out/runs/NAME/`.
pub(crate) fn run_jobs(
    jobs: Vec<Job>,
    packings: &[(Particles, PackingReport)],
    opts: &StudyOptions,
) -> Result<Vec<BendingResult>, String> {
    let (runs, rejected) = run_jobs_rejecting(jobs, packings, opts)?;
    if let Some(why) = rejected.first() {
        return Err(why.clone());
    }
    Ok(runs
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect())
}

/// [`run_jobs`], where a specimen rejected at build time (a defective packing) or whose run
/// lost its load to a mechanism ([`bending::mechanism`]) is left out (`None`) and named in the
/// second list ("NAME: why") instead of stopping the study.
pub(crate) fn run_jobs_rejecting(
    jobs: Vec<Job>,
    packings: &[(Particles, PackingReport)],
    opts: &StudyOptions,
) -> Result<(Vec<Option<BendingResult>>, Vec<String>), String> {
    let mut jobs = jobs;
    if let Some(kind) = &opts.supports {
        for j in &mut jobs {
            if kind == "hinge" {
                j.scene.specimen.hinge();
            } else {
                j.scene.specimen.supports = Some(kind.clone());
            }
        }
    }
    let bar = if opts.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(jobs.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs  {msg}")
            .expect("template")
            .progress_chars("=> "),
    );
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| jobs[b].cost().total_cmp(&jobs[a].cost()));
    let results: Mutex<Vec<Option<BendingResult>>> = Mutex::new(vec![None; jobs.len()]);
    let rejected: Mutex<Vec<String>> = Mutex::new(vec![]);
    // Largest first, each worker taking the next job when it is free (rayon's splitting of a
    // slice would start the second worker half-way down the list).
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let workers = rayon::current_num_threads().min(jobs.len()).max(1);
    // A run that lost its load to a mechanism rejects its specimen, as a defective packing does.
    let keep = |k: usize, r: BendingResult| match &r.mechanism {
        Some(m) => {
            let why = format!("{}: {}: {m}", jobs[k].name, bending::REJECTED);
            if !opts.quiet {
                eprintln!("dembond: {why}");
            }
            rejected.lock().expect("lock").push(why);
        }
        None => results.lock().expect("lock")[k] = Some(r),
    };
    let run_one = |k: usize| -> Result<(), String> {
        let job = &jobs[k];
        let dir = opts.out.join("runs").join(&job.name);
        let scene_text = toml::to_string(&job.scene).map_err(|e| e.to_string())?;
        if opts.reuse_runs {
            if let Some(mut r) = finished_run(&dir, &scene_text) {
                bar.inc(1);
                if bar.is_hidden() && !opts.quiet {
                    eprintln!("dembond: {}: reused (same scene)", job.name);
                }
                // Judged again: a run stored before the check was written has none.
                let stop = job.scene.loading.stop_force_fraction;
                r.mechanism = bending::mechanism(&r.rows, r.peak_load_n, stop);
                keep(k, r);
                return Ok(());
            }
        }
        let start = Instant::now();
        let mut quiet = |_: &str| {};
        let beam = match job.packing {
            Some((i, factor)) => {
                let (p, report) = &packings[i];
                let pk = &job.scene.packing;
                let scaled = bending::scale_packing(
                    p,
                    factor,
                    pk.density_kg_per_m3,
                    job.scene.bond.thickness_m,
                );
                bending::assemble(&job.scene, scaled, report.clone(), &mut quiet)
            }
            None => bending::build(&job.scene, &mut quiet),
        };
        let beam = match beam {
            Err(e) if e.starts_with(bending::REJECTED) => {
                let why = format!("{}: {e}", job.name);
                if !opts.quiet {
                    eprintln!("dembond: {why}");
                }
                rejected.lock().expect("lock").push(why);
                bar.inc(1);
                return Ok(());
            }
            other => other.map_err(|e| format!("{}: {e}", job.name))?,
        };
        let mut beam = beam;
        // Runs share the cores; each stays serial.
        beam.model.parallel_min_bonds = usize::MAX;
        let finished = bending::load(&job.scene, beam, start, &mut quiet)
            .map_err(|e| format!("{}: {e}", job.name))?;
        if job.picture {
            bending::write_run(&dir, &finished)?;
        } else {
            write_run_data(&dir, &finished.result)?;
        }
        // Last, so that a run folder with this scene file is a finished run.
        output::write_atomic(&dir.join("scene.toml"), scene_text.as_bytes())
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        let r = &finished.result;
        let line = format!(
            "{}: peak {:.1} N, {} particles, {} steps, {:.0} s",
            job.name, r.peak_load_n, r.n_particles, r.steps, r.wall_s
        );
        bar.inc(1);
        if bar.is_hidden() && !opts.quiet {
            // No terminal (a log file): one line per finished run.
            eprintln!("dembond: {line}");
        }
        bar.set_message(line);
        keep(k, finished.result);
        Ok(())
    };
    (0..workers).into_par_iter().for_each(|_| loop {
        let i = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        if i >= order.len() || failure.lock().expect("lock").is_some() {
            break;
        }
        if let Err(e) = run_one(order[i]) {
            *failure.lock().expect("lock") = Some(e);
        }
    });
    bar.finish_and_clear();
    if let Some(e) = failure.into_inner().expect("lock") {
        return Err(e);
    }
    let mut rejected = rejected.into_inner().expect("lock");
    rejected.sort();
    Ok((results.into_inner().expect("lock"), rejected))
}

/// The result of a finished run in `dir` (for `--reuse-runs`): its summary and curve, if the
/// folder's `scene.toml` is `scene_text` (the same beam, packing seed and loading) and both read.
/// The summary's figures come back bit for bit (serde_json's `float_roundtrip`); the curve as
/// `curve.csv` holds it, to ten significant digits (it only draws Fig. 12).
fn finished_run(dir: &Path, scene_text: &str) -> Option<BendingResult> {
    if std::fs::read_to_string(dir.join("scene.toml")).ok()? != scene_text {
        return None;
    }
    let mut r: BendingResult =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).ok()?).ok()?;
    let curve = std::fs::read_to_string(dir.join("curve.csv")).ok()?;
    for line in curve.lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse())
            .collect::<Result<_, _>>()
            .ok()?;
        r.rows.push(v.try_into().ok()?);
    }
    Some(r)
}

/// A run's summary and curve, without the pictures.
fn write_run_data(dir: &Path, r: &BendingResult) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let io = |e: std::io::Error| e.to_string();
    output::write_atomic(&dir.join("curve.csv"), bending::csv(&r.rows).as_bytes()).map_err(io)?;
    let json = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
    output::write_atomic(&dir.join("summary.json"), json.as_bytes()).map_err(io)
}

/// Generate shared packings over the cores.
fn shared_packings(
    scenes: &[BendingScene],
    opts: &StudyOptions,
) -> Vec<(Particles, PackingReport)> {
    if !opts.quiet {
        eprintln!("dembond: generating {} shared packings", scenes.len());
    }
    scenes
        .par_iter()
        .with_max_len(1)
        .map(|s| bending::generate_packing(s, &mut |_: &str| {}))
        .collect()
}

pub use super::output::Provenance;

fn provenance(start: Instant) -> Provenance {
    Provenance::since(start)
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let json = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    output::write_atomic(path, json.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    output::write_atomic(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

fn svg(path: &Path, panels: &[Panel]) -> Result<(), String> {
    crate::plot::write_svg(path, panels)
}

fn law_label(law: &str) -> &'static str {
    match law {
        "contact_bond" => "contact bond",
        "linear_softening" => "linear softening",
        _ => "exponential softening",
    }
}

fn cmod_series(r: &BendingResult, label: String) -> Series {
    Series::line(label, r.rows.iter().map(|w| (w[2] * 1e3, w[3])).collect())
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

// ---------------------------------------------------------------------------------------------
// Size dependency (section 3.3)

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
        provenance: provenance(start),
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

// ---------------------------------------------------------------------------------------------
// Size effect (sections 4.2–4.4)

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
    /// Whether the paper's ordering of the laws holds at every height (mean peaks): contact bond
    /// < exponential < linear.
    pub ordering_holds: bool,
    /// Whether the paper's laws bracket the experiment at every height (mean peaks): contact bond
    /// below it, linear softening above it (Table 4: 237.6 < 405.7 < 459.1 N at 101.6 mm).
    pub experiment_bracketed: bool,
    /// The paper's Table 4.
    pub paper_peak_loads_n: BTreeMap<String, Vec<Vec<f64>>>,
    /// The paper's average errors.
    pub paper_average_error_n: BTreeMap<String, f64>,
    /// Where and when.
    pub provenance: Provenance,
    /// Every run.
    pub runs: Vec<BendingResult>,
}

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
    use super::calibration as cal;
    let size = if opts.quick { 0.025 } else { 0.05 };
    let brazilian = |law: LawKind, factor: f64| {
        let m = table3(law);
        let micro = [factor * m.tensile, factor * m.shear, m.fracture_energy];
        cal::table2_specs(law, micro, size, 0.5e-3).remove(1)
    };
    let run = |specs: Vec<cal::Spec>| -> Result<Vec<f64>, String> {
        specs
            .par_iter()
            .with_max_len(1)
            .map(|s| cal::run(s).map(|o| o.strength_pa * 1e-6))
            .collect()
    };
    let laws = LawKind::all();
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
    let laws = LawKind::all();
    let table3 = |law: LawKind| {
        let t = &t3[law.key()];
        Micro {
            tensile: t["sigma_t_pa"].as_float().unwrap_or(0.0),
            shear: t["sigma_s_pa"].as_float().unwrap_or(0.0),
            fracture_energy: t.get("g_f").and_then(|g| g.as_float()).unwrap_or(0.0),
        }
    };
    let calibration = if opts.calibrate_strengths {
        Some(calibrate_strengths(
            opts,
            &table3,
            &data["limestone"]["table2"],
        )?)
    } else {
        None
    };
    let micro = |law: LawKind| {
        let m = table3(law);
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
    for law in laws {
        for &d in &heights {
            for (si, &seed) in seeds.iter().enumerate() {
                let soft = law.softens();
                let r = if soft { r_over_d * d } else { r_contact };
                let mut scene = beam_scene(law, d, r, seed, micro(law), opts.stop_fraction);
                graded_per(opts, &mut scene);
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
        strength_calibration: calibration.clone(),
        seeds: seeds.clone(),
        peak_loads_n: BTreeMap::new(),
        average_error_n: BTreeMap::new(),
        kic_mpa_sqrt_m: BTreeMap::new(),
        nominal_strength_mpa: BTreeMap::new(),
        crack_over_depth: BTreeMap::new(),
        process_zone_over_depth: BTreeMap::new(),
        mean_radius_m: BTreeMap::new(),
        ordering_holds: true,
        experiment_bracketed: true,
        paper_peak_loads_n: BTreeMap::new(),
        paper_average_error_n: BTreeMap::new(),
        provenance: provenance(start),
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
    for h in 0..nh {
        let o = s.ordering_at(h);
        s.experiment_bracketed &= o.bracketed;
        s.ordering_holds &= o.laws_ordered;
    }
    s.runs = runs;
    s.provenance = provenance(start);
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
    /// The mean peaks of height `h` and the paper's orderings of them.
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
    let laws = ["contact_bond", "linear_softening", "exponential_softening"];
    // Table 4 as CSV.
    let mut csv = String::from("height_mm,seed,experiment_n");
    for law in laws {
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
            for law in laws {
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
            title: format!("Fig. 14({}): {}", ["a", "b", "c"][li], law_label(law)),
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
    let ft = 3.45e6;
    let t = se["thickness_m"].as_float().unwrap_or(0.013);
    let (dlo, dhi) = (0.8 * s.heights_m[0], 1.25 * s.heights_m[nh - 1]);
    let law_curve: Vec<(f64, f64)> = (0..=40)
        .map(|k| {
            let d = dlo * (dhi / dlo).powf(k as f64 / 40.0);
            (
                (d * 1e3).log10(),
                (1e-6 * fracture::bazant_nominal_strength(b, ft, d, d0)).log10(),
            )
        })
        .collect();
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
            law_curve,
        ),
        Series::markers("experiment", points(&s.paper_peak_loads_n["experiment"])),
    ];
    for law in laws {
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

fn size_effect_report(s: &SizeEffect) -> String {
    let (nh, ns) = (s.heights_m.len(), s.seeds.len());
    let laws = ["contact_bond", "linear_softening", "exponential_softening"];
    let p = &s.provenance;
    let mut out = format!(
        "# Size effect of mode I fracture (paper sections 4.2–4.4, Table 4, Figs. 14–16)\n\n\
         Three-point bending with the Table 3 parameters; R̄ = D/{:.0} for the softening laws (one \
         packing per seed, scaled to every height: geometrically similar specimens), R̄ = 0.5 mm \
         for the contact bond. Loads for t = 13 mm. `{}` on {}, {} threads, {}; \
         **wall time {:.0} s ({:.1} min)** for {} runs (their own times, reused runs \
         included, sum to {:.2} core-hours). Supports: {}. Packings: {}.\n\n",
        s.heights_m[0] / s.mean_radius_m["exponential_softening"][0],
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
    if let Some(c) = &s.strength_calibration {
        out.push_str(
            "Strengths calibrated to Table 2's tensile strength on our packing (Brazilian disk, \
             50 mm, R̄ = 0.5 mm; σ_t and σ_s of Table 3 scaled by one factor per law, secant \
             rounds until f_t is within 2 %):\n\n\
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
    out.push_str(
        "## Table 4: peak loads (N), paper / dembond\n\n\
         | D (mm) | specimen | experiment | contact bond | linear softening | exponential softening |\n\
         | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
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
            for law in laws {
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
    for law in laws {
        out.push_str(&format!(
            " {} / **{:.1}** |",
            s.paper_average_error_n
                .get(law)
                .map_or("–".into(), |v| format!("{v}")),
            s.average_error_n[law]
        ));
    }
    let holds = |b: bool| if b { "holds" } else { "does not hold" };
    out.push_str(&format!(
        "\n\nAverage error: the mean over the heights of |mean simulated − mean experimental \
         peak|{}.\n\n\
         Mean peaks (N) and the paper's ordering at each height:\n\n\
         | D (mm) | experiment | contact bond | linear softening | exponential softening | \
         contact bond < experiment < linear | contact bond < exponential < linear |\n\
         | ---: | ---: | ---: | ---: | ---: | --- | --- |\n",
        if nh < 4 {
            " (over the quick variant's heights only)"
        } else {
            ""
        },
    ));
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
    out.push_str(&format!(
        "\nAt every height: contact bond below the experiment and linear softening above it \
         **{}**; contact bond < exponential < linear softening **{}**.\n\n",
        holds(s.experiment_bracketed),
        holds(s.ordering_holds)
    ));
    out.push_str(
        "## K_IC (Eq. 19) and the fracture process zone at the peak (Fig. 16)\n\n\
         | D (mm) | law | R̄ (mm) | mean K_IC (MPa√m) | mean σ_N (MPa) | L_c/D | L_p/D |\n\
         | ---: | --- | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for h in 0..nh {
        for law in laws {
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
    for law in laws {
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

// ---------------------------------------------------------------------------------------------
// Everything

/// Run every case into sub-folders of `opts.out` (`tension/`, `size_dependency/`,
/// `calibration/`, `size_effect/`) and write the one report, `report.md`, over everything in
/// `opts.out` ([`super::report`]). `tension` runs the tension case
/// into the folder it is given (the caller owns the scene choice).
pub fn all(
    opts: &StudyOptions,
    tension: &dyn Fn(&Path) -> Result<(), String>,
) -> Result<(), String> {
    let start = Instant::now();
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let sub = |name: &str| StudyOptions {
        out: opts.out.join(name),
        ..opts.clone()
    };
    let say = |m: &str| {
        if !opts.quiet {
            eprintln!("dembond: {m}");
        }
    };
    say("uniaxial tension (section 3.2)");
    tension(&opts.out.join("tension"))?;
    say("particle-size dependency (section 3.3)");
    let sd = size_dependency(&sub("size_dependency"))?;
    say("calibration (section 4.1)");
    let cal = calibration(&sub("calibration"))?;
    say("size effect (sections 4.2-4.4)");
    let se = size_effect(&sub("size_effect"))?;
    let p = provenance(start);
    let preamble = format!(
        "`{}` on {}, {}{}: wall time {:.0} s ({:.1} min) for the four cases. This run: \
         exponential K_IC spread {:.1} % over R̄ (mean {:.3} MPa√m, paper 0.777); exponential \
         f_t {:.2} MPa with Table 3's parameters (Table 2: 3.44); size-effect average error {:.1} N (paper 7.9).",
        p.command,
        p.date,
        p.machine,
        if opts.quick { " (quick variant)" } else { "" },
        p.wall_s,
        p.wall_s / 60.0,
        100.0 * sd.exponential_kic_spread_rel,
        mean(&sd.kic_mpa_sqrt_m["exponential_softening"]),
        cal.dembond["exponential_softening"].ft_mpa,
        se.average_error_n["exponential_softening"],
    );
    super::report::write(&opts.out, &preamble).map(|_| ())
}

// ---------------------------------------------------------------------------------------------
// Calibration (section 4.1, Table 2)

/// One law's calibrated macro properties.
#[derive(Clone, Debug, Serialize)]
pub struct MacroProperties {
    /// Young's modulus (GPa).
    pub e_gpa: Option<f64>,
    /// Poisson ratio.
    pub nu: Option<f64>,
    /// Brazilian splitting tensile strength (MPa).
    pub ft_mpa: f64,
    /// Uniaxial compressive strength (MPa).
    pub ucs_mpa: f64,
}

/// Result of the calibration study (`summary.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// Width of the compression specimen (height twice that) and diameter of the disk (m).
    pub size_m: f64,
    /// Mean radius (m).
    pub mean_radius_m: f64,
    /// Ours, per law.
    pub dembond: BTreeMap<String, MacroProperties>,
    /// The paper's Table 2 (experiment and the three laws), as transcribed.
    pub paper: toml::Value,
    /// Where and when.
    pub provenance: Provenance,
    /// Every test.
    pub runs: Vec<super::calibration::Outcome>,
}

/// Section 4.1: compression and Brazilian tests of the three laws with the Table 3 parameters.
pub fn calibration(opts: &StudyOptions) -> Result<Calibration, String> {
    use super::calibration as cal;
    let start = Instant::now();
    let data = paper();
    let t3 = &data["limestone"]["table3"];
    let (size, r) = if opts.quick {
        (0.025, 0.5e-3)
    } else {
        (0.05, 0.5e-3)
    };
    let mut specs = vec![];
    for law in LawKind::all() {
        let t = &t3[law.key()];
        let micro = [
            t["sigma_t_pa"].as_float().unwrap_or(0.0),
            t["sigma_s_pa"].as_float().unwrap_or(0.0),
            t.get("g_f").and_then(|g| g.as_float()).unwrap_or(0.0),
        ];
        specs.extend(cal::table2_specs(law, micro, size, r));
    }
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let bar = if opts.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(specs.len() as u64)
    };
    let runs: Vec<cal::Outcome> = specs
        .par_iter()
        .with_max_len(1)
        .map(|s| {
            let o = cal::run(s);
            bar.inc(1);
            o
        })
        .collect::<Result<_, _>>()?;
    bar.finish_and_clear();
    let mut dembond = BTreeMap::new();
    for pair in runs.chunks(2) {
        let (ucs, bz) = (&pair[0], &pair[1]);
        dembond.insert(
            ucs.law.clone(),
            MacroProperties {
                e_gpa: ucs.youngs_modulus_pa.map(|e| e * 1e-9),
                nu: ucs.poisson_ratio,
                ft_mpa: bz.strength_pa * 1e-6,
                ucs_mpa: ucs.strength_pa * 1e-6,
            },
        );
    }
    let s = Calibration {
        size_m: size,
        mean_radius_m: r,
        dembond,
        paper: data["limestone"]["table2"].clone(),
        provenance: provenance(start),
        runs,
    };
    let mut csv =
        String::from("law,test,step,displacement_m,stress_pa,lateral_strain,broken,softened\n");
    for o in &s.runs {
        for w in &o.rows {
            csv.push_str(&format!(
                "{},{:?},{},{:e},{:e},{:e},{},{}\n",
                o.law, o.test, w[0], w[1], w[2], w[3], w[4], w[5]
            ));
        }
    }
    write_text(&opts.out.join("curves.csv"), &csv)?;
    let height = 2.0 * size;
    let panels = vec![
        Panel {
            title: "Uniaxial compression".into(),
            x_label: "axial strain (‰)".into(),
            y_label: "stress (MPa)".into(),
            series: s
                .runs
                .iter()
                .filter(|o| o.test == cal::Test::UniaxialCompression)
                .map(|o| {
                    Series::line(
                        law_label(&o.law),
                        o.rows
                            .iter()
                            .map(|w| (1e3 * w[1] / height, 1e-6 * w[2]))
                            .collect(),
                    )
                })
                .collect(),
        },
        Panel {
            title: "Brazilian disk".into(),
            x_label: "platen displacement (mm)".into(),
            y_label: "2F/(πD) (MPa)".into(),
            series: s
                .runs
                .iter()
                .filter(|o| o.test == cal::Test::Brazilian)
                .map(|o| {
                    Series::line(
                        law_label(&o.law),
                        o.rows.iter().map(|w| (1e3 * w[1], 1e-6 * w[2])).collect(),
                    )
                })
                .collect(),
        },
    ];
    svg(&opts.out.join("calibration_curves.svg"), &panels)?;
    write_json(&opts.out.join("summary.json"), &s)?;
    write_text(&opts.out.join("report.md"), &calibration_report(&s))?;
    Ok(s)
}

fn calibration_report(s: &Calibration) -> String {
    let p = &s.provenance;
    let paper = |law: &str, key: &str| {
        s.paper
            .get(law)
            .and_then(|t| t.get(key))
            .and_then(|v| v.as_float())
            .map_or("–".into(), |v| format!("{v}"))
    };
    let opt = |v: Option<f64>, digits: usize| v.map_or("–".into(), |x| format!("{x:.digits$}"));
    let mut out = format!(
        "# Calibration (paper section 4.1, Table 2)\n\n\
         Uniaxial compression of a {:.0} × {:.0} mm rectangle and Brazilian splitting of a {:.0} mm \
         disk, R̄ = {:.2} mm, Table 3 micro parameters, frictionless glued platens. E and ν: \
         secant between 10 % and 50 % of the compressive peak, of the 2D disk assembly. `{}` on \
         {}, {}; wall time {:.0} s.\n\n\
         | model | E (GPa) paper / ours | ν paper / ours | f_t (MPa) paper / ours | σ_c (MPa) paper / ours |\n\
         | --- | ---: | ---: | ---: | ---: |\n\
         | experiment | 15.3 | 0.15 | 3.45 | – |\n",
        s.size_m * 1e3,
        2.0 * s.size_m * 1e3,
        s.size_m * 1e3,
        s.mean_radius_m * 1e3,
        p.command,
        p.date,
        p.machine,
        p.wall_s
    );
    for law in ["contact_bond", "linear_softening", "exponential_softening"] {
        let m = &s.dembond[law];
        out.push_str(&format!(
            "| {} | {} / **{}** | {} / **{}** | {} / **{:.2}** | {} / **{:.2}** |\n",
            law_label(law),
            paper(law, "e_gpa"),
            opt(m.e_gpa, 2),
            paper(law, "nu"),
            opt(m.nu, 3),
            paper(law, "ft_mpa"),
            m.ft_mpa,
            paper(law, "ucs_mpa"),
            m.ucs_mpa
        ));
    }
    out.push_str("\n![stress curves](calibration_curves.svg)\n");
    out
}
