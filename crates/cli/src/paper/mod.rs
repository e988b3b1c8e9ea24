//! The paper's three-point-bending studies: particle-size dependency (section 3.3, Figs. 12–13)
//! and the size effect (sections 4.2–4.4, Table 4, Figs. 14–16). Each study is a list of
//! independent beam runs spread over the cores (rayon), then a summary, CSVs, charts and a
//! Markdown report that puts the paper's numbers beside ours.
//!
//! This file holds what the studies share (options, the beams' scenes, report helpers) and
//! [`all`]; `jobs.rs` runs and reuses the beams; one module per case, re-exported here:
//! `size_dependency` ([`size_dependency()`]), `size_effect` ([`size_effect()`]),
//! `calibration.rs` ([`calibration()`]).

use crate::output;
use crate::plot::{law_color, law_label, Panel, Series, REFERENCE};
use dembond::laws::LawKind;
use dembond_engine::bending::{BendingResult, BendingScene};
use dembond_engine::fracture;
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

mod calibration;
mod estimate;
mod jobs;
pub mod quick;
mod size_dependency;
mod size_effect;

pub use calibration::*;
pub use estimate::{announce, plan, tension_seconds, Case, CasePlan};
pub(crate) use estimate::{beam_seconds, calibration_seconds, schedule, CALIBRATION_TEST_S};
pub(crate) use jobs::*;
pub use size_dependency::*;
pub use size_effect::*;

/// The embedded three-point-bending scene (section 3.3 defaults).
pub const THREE_POINT_BENDING: &str = include_str!("../../../../scenes/three_point_bending.toml");

/// The paper's tables (a copy of `shared/reference/paper_data.toml`).
pub const PAPER_DATA: &str = include_str!("../../../../reference/paper_data.toml");

/// Ratio R_max/R_min of every packing in these studies (section 3.3).
pub const RADIUS_RATIO: f64 = 1.6;

/// Platen velocity of the studies (m/s). Measured on D = 50 mm, R̄ = 1 mm, exponential law:
/// the peak is 250.7 N at 0.0025 m/s, +0.7 % at 0.01, +2.2 % at 0.02 and +6.2 % at 0.04; 0.02
/// trades that 2 % for speed (the loading steps scale as 1/v).
pub const STUDY_VELOCITY_M_PER_S: f64 = 0.02;

/// Platen velocity of the studies' contact-bond beams (m/s). The brittle beam's peak comes
/// while the platen's motion still dominates the kinetic energy, whose ratio K/U to the elastic
/// energy grows as v²: on the quick size-dependency beam (D = 50 mm, R̄ = 0.8 mm) K/U before the
/// peak is 0.062, 0.016 and 0.004 at 0.02, 0.01 and 0.005 m/s, its peak 97.2, 97.9 and 98.9 N.
/// The size dependency's R̄ = 0.5 mm beam (44,402 disks): K/U 0.174 at 0.02 m/s, 0.0097 at
/// 0.005, its peak 136.6 and 138.4 N. At 0.02 m/s the default size effect's 101.6 mm
/// contact-bond beams reached K/U 0.10–0.22 (the quasi-static limit is 0.05) and the size
/// dependency's 0.05–0.17: 0.005 m/s puts them near 0.014 at most. Their runs take 2.2 to 2.8
/// times the steps of 0.02 m/s.
pub const STUDY_CONTACT_BOND_VELOCITY_M_PER_S: f64 = 0.005;

/// The studies' platen slows by this factor once a softening beam's first ligament bond breaks
/// (`loading.slow_after_break`), to 0.005 m/s. Measured on the linear law's 101.6 mm beam, seed 1:
/// the quasi-static envelope's peak after such breaks is 442.5, 407.3 and 396.6 N at
/// 0.02, 0.01 and 0.005 m/s throughout; the load at the first break 370.8, 366.2, 364.6 N.
pub const STUDY_SLOW_AFTER_BREAK: f64 = 4.0;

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
    /// Size effect: set each law's K_n and K_s so that our packing's E and ν in uniaxial
    /// compression match Table 2, before any strength calibration (see `calibrate_stiffness`).
    pub calibrate_stiffness: bool,
    /// Reuse the finished runs in `out/runs/` whose `scene.toml` is the job's scene (to resume an
    /// interrupted study, or to add specimens to one). The check is on the scene alone, not on
    /// the dembond that ran it: after changing dembond, start a new folder.
    pub reuse_runs: bool,
    /// Size effect: the laws to run (default all three, [`LawKind::all`]); the paper's ordering
    /// of the laws is assessed only when all three run.
    pub laws: Vec<LawKind>,
    /// The warnings of the case being run, for its report (each case starts its own list).
    pub warnings: Warnings,
}

/// The warnings of a case, gathered from its runs (shared by the clones of its options).
#[derive(Clone, Debug, Default)]
pub struct Warnings(std::sync::Arc<std::sync::Mutex<Vec<String>>>);

impl Warnings {
    /// Print `w` ("dembond: warning: …", also when quiet) and keep it for the report.
    pub fn warn(&self, w: String) {
        eprintln!("dembond: warning: {w}");
        self.keep(w);
    }

    /// Keep `w` for the report (printed by the caller).
    pub fn keep(&self, w: String) {
        self.0.lock().expect("lock").push(w);
    }

    /// The warnings so far, sorted, each once.
    pub fn list(&self) -> Vec<String> {
        let mut v = self.0.lock().expect("lock").clone();
        v.sort();
        v.dedup();
        v
    }
}

impl StudyOptions {
    /// These options with a new, empty list of warnings (one per case).
    pub fn for_case(&self) -> StudyOptions {
        StudyOptions {
            warnings: Warnings::default(),
            ..self.clone()
        }
    }

    /// What this case (its folder name: `size_effect`, ...) changes from the paper's setting:
    /// the quick variant's changes, and a --coarsen factor.
    pub fn differences(&self, case: &str) -> Vec<String> {
        let mut d = match self.quick {
            true => quick::differences(case),
            false => vec![],
        };
        if self.coarsen != 1.0 && matches!(case, "size_dependency" | "size_effect") {
            d.push(format!(
                "mean radii × {} (--coarsen; the contact bond's 0.5 mm of the size effect \
                 stays)",
                self.coarsen
            ));
        }
        d
    }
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
    s.graded = Some(dembond_engine::bending::Graded {
        band_width_over_depth: width,
        coarse_radius_min_m: coarse_min,
        coarse_radius_max_m: RADIUS_RATIO * coarse_min,
        seam_bond_gap: opts.seam_bond_gap,
    });
    if let Err(e) = s.validate() {
        opts.warnings.warn(format!(
            "D = {d} m, {}: no graded packing ({e}); uniform instead",
            s.bond.law
        ));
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
            calibrate_stiffness: false,
            reuse_runs: false,
            laws: LawKind::all().to_vec(),
            warnings: Warnings::default(),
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

/// Bond parameters of a run: K_n, K_s (N/m), σ_t, σ_s (Pa), g_f (N/m).
#[derive(Clone, Copy, Debug)]
struct Micro {
    /// K_n and K_s (N/m, per unit thickness).
    kn: f64,
    ks: f64,
    tensile: f64,
    shear: f64,
    fracture_energy: f64,
}

/// The size-dependency beam (section 3.3: σ_t = 6 MPa, σ_s = 12 MPa, g_f = 61 N/m) of depth `d`
/// and mean radius `r_mean`, seed 1, at the studies' velocity (the contact bond's slower) and
/// stop fraction.
pub fn size_dependency_scene(law: LawKind, d: f64, r_mean: f64) -> BendingScene {
    let micro = size_dependency_micro(&paper()["size_dependency"]);
    beam_scene(law, d, r_mean, 1, micro, STUDY_STOP_FRACTION)
}

/// The bond parameters of section 3.3 from paper_data.toml's `[size_dependency]`.
fn size_dependency_micro(sd: &toml::Value) -> Micro {
    Micro {
        kn: sd["kn_n_per_m"].as_float().unwrap_or(19e9),
        ks: sd["ks_n_per_m"].as_float().unwrap_or(13.57e9),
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
    if m.kn != s.bond.kn_n_per_m {
        // Calibrated stiffnesses: the packing stays the one of the scene's K_n.
        s.packing.generation_stiffness_n_per_m = Some(s.bond.kn_n_per_m);
    }
    s.bond.kn_n_per_m = m.kn;
    s.bond.ks_n_per_m = m.ks;
    s.bond.tensile_strength_pa = m.tensile;
    s.bond.shear_strength_pa = m.shear;
    s.bond.fracture_energy_n_per_m = if law.softens() {
        m.fracture_energy
    } else {
        0.0
    };
    s.loading.max_deflection_m = 0.02 * d;
    s.loading.velocity_m_per_s = if law.softens() {
        STUDY_VELOCITY_M_PER_S
    } else {
        STUDY_CONTACT_BOND_VELOCITY_M_PER_S
    };
    s.loading.slow_after_break = STUDY_SLOW_AFTER_BREAK;
    s.loading.stop_force_fraction = stop;
    s
}

pub use crate::output::Provenance;

fn write_json(path: &Path, value: &impl Serialize) -> Result<(), String> {
    let json = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    output::write_file(path, json.as_bytes())
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    output::write_file(path, text.as_bytes())
}

fn svg(path: &Path, panels: &[Panel]) -> Result<(), String> {
    crate::plot::write_svg(path, panels)
}

fn cmod_series(r: &BendingResult, label: String) -> Series {
    Series::line(
        label,
        r.rows.iter().map(|w| (w.cmod_m * 1e3, w.load_n)).collect(),
    )
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

// ---------------------------------------------------------------------------------------------
// Everything

/// Run every case into sub-folders of `opts.out` (`tension/`, `size_dependency/`,
/// `calibration/`, `size_effect/`) and write the one report, `report.md`, over everything in
/// `opts.out` ([`crate::report`]); returns its path. The plan is said first, each case's report
/// as it is written. `tension` runs the tension case into the folder it is given (the caller
/// owns the scene choice).
pub fn all(
    opts: &StudyOptions,
    tension: &dyn Fn(&Path) -> Result<(), String>,
) -> Result<PathBuf, String> {
    let start = Instant::now();
    std::fs::create_dir_all(&opts.out).map_err(|e| format!("{}: {e}", opts.out.display()))?;
    let plans = announce(&Case::ALL, opts);
    let sub = |case: Case| StudyOptions {
        out: opts.out.join(case.folder()),
        ..opts.for_case()
    };
    let begin = |k: usize| {
        if !opts.quiet {
            let p = &plans[k];
            eprintln!(
                "dembond: case {}/{}: {}, {} {} (about {})",
                k + 1,
                plans.len(),
                p.case.title(),
                p.runs,
                p.unit,
                crate::progress::eta(p.seconds)
            );
        }
    };
    let done = |case: Case| {
        let path = opts.out.join(case.folder()).join("report.md");
        eprintln!("dembond: report: {}", path.display());
    };
    begin(0);
    tension(&opts.out.join(Case::Tension.folder()))?;
    done(Case::Tension);
    begin(1);
    let sd = size_dependency(&sub(Case::SizeDependency))?;
    done(Case::SizeDependency);
    begin(2);
    let cal = calibration(&sub(Case::Calibration))?;
    done(Case::Calibration);
    begin(3);
    let se = size_effect(&sub(Case::SizeEffect))?;
    done(Case::SizeEffect);
    let p = Provenance::since(start);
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
    crate::report::write(&opts.out, &preamble)
}
