//! The `dembond` command line: its subcommands and flags (clap), here; what each does,
//! in `commands.rs` (a module of the binary, not of the `dembond_cli` library).

use clap::{Parser, Subcommand, ValueEnum};
use dembond::laws::LawKind;
use std::path::PathBuf;
use std::process::ExitCode;

mod commands;

#[derive(Parser)]
#[command(
    name = "dembond",
    version,
    about = "Bond laws for the discrete element method"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A `--law` value: a key of the laws' one table ([`LawKind::key`]), `-` accepted for `_`.
fn law_parser() -> impl clap::builder::TypedValueParser<Value = LawKind> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let values = LawKind::all().map(|k| {
        let hyphenated: &'static str = Box::leak(k.key().replace('_', "-").into_boxed_str());
        PossibleValue::new(k.key()).alias(hyphenated)
    });
    PossibleValuesParser::new(values).map(|key| LawKind::from_key(&key).expect("a listed key"))
}

#[derive(clap::Args)]
struct OutFlags {
    /// Output folder (summary.json, curve.csv, charts, report.md).
    #[arg(long)]
    out: PathBuf,
    /// No progress output (warnings are still printed).
    #[arg(long)]
    quiet: bool,
}

#[derive(clap::Args)]
struct TensionFlags {
    /// Write DIR/checkpoint.bin every N steps.
    #[arg(long, value_name = "N", value_parser = at_least_one::<u64>)]
    checkpoint_every: Option<u64>,
    /// Resume from a checkpoint written by --checkpoint-every (same scene).
    #[arg(long, value_name = "FILE")]
    resume: Option<PathBuf>,
    /// Stop after N loading steps.
    #[arg(long, value_name = "N", value_parser = at_least_one::<u64>)]
    max_steps: Option<u64>,
    /// Write the model at the start of loading for other hosts (the C harness reads it).
    #[arg(long, value_name = "FILE")]
    export_packing: Option<PathBuf>,
}

/// A count that must be at least 1 (`--seeds`, `--max-steps`, ...): 0 is refused.
fn at_least_one<T: std::str::FromStr + From<u8> + PartialOrd>(s: &str) -> Result<T, String> {
    match s.parse::<T>() {
        Ok(n) if n >= T::from(1) => Ok(n),
        Ok(_) => Err("must be at least 1".into()),
        Err(_) => Err(format!("{s:?} is not a whole number")),
    }
}

/// The options of the beam studies (size dependency, size effect, all).
#[derive(clap::Args)]
struct StudyFlags {
    /// Specimens (seeds, at least 1): per height for the size effect (default 3, quick 1), per
    /// radius for the size dependency (default 1).
    #[arg(long, value_name = "N", value_parser = at_least_one::<usize>)]
    seeds: Option<usize>,
    /// Multiply the softening laws' mean radii by F (size dependency: all radii).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    coarsen: f64,
    /// Stop each beam once its load has fallen to this fraction of the peak.
    #[arg(long, value_name = "F", default_value_t = dembond_cli::paper::STUDY_STOP_FRACTION,
          allow_negative_numbers = true)]
    stop_fraction: f64,
    /// The beams' supports, punch (the embedded scene's: glued windows, which also resist
    /// rotation) or hinge (one freely rotating particle per support).
    #[arg(long, value_parser = ["punch", "hinge"])]
    supports: Option<String>,
    /// Graded packings, fine in a band W·D wide around mid-span, coarse elsewhere. Size
    /// effect: --graded-coarsening times coarser (where the coarse radius is at most D/50);
    /// size dependency: mean radius D/50 for every R̄ (the beams differ only in the band).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    graded: Option<f64>,
    /// Graded packings: also bond the pairs across the fine band's edges whose gap is below
    /// G times the smaller radius (the edges are seams with fewer contacts).
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    seam_bond_gap: Option<f64>,
    /// Reuse the finished runs in OUT/runs/ whose scene.toml is the run's scene (to resume an
    /// interrupted study, or to add specimens with a larger --seeds). The check is on the
    /// scene alone: after updating dembond, use a new folder.
    #[arg(long)]
    reuse_runs: bool,
}

/// The size effect's own options (also taken by `paper all`).
#[derive(clap::Args)]
struct SizeEffectFlags {
    /// How much coarser the coarse part of a graded beam is.
    #[arg(long, value_name = "F", default_value_t = dembond_cli::paper::GRADED_COARSENING,
          allow_negative_numbers = true)]
    graded_coarsening: f64,
    /// Scale each law's σ_t and σ_s so that our packing's Brazilian f_t matches Table 2 (the
    /// paper calibrated Table 3 on its own packing).
    #[arg(long)]
    calibrate_strengths: bool,
    /// Most secant rounds of --calibrate-strengths (1: one proportional step).
    #[arg(long, value_name = "N", default_value_t = dembond_cli::paper::CALIBRATION_ROUNDS,
          value_parser = at_least_one::<usize>)]
    calibration_rounds: usize,
    /// Set each law's K_n and K_s so that our packing's E and ν (uniaxial compression) match
    /// Table 2, before --calibrate-strengths (Table 3's ratio K_s/K_n gives ν = 0.20 on our
    /// packing against the paper's 0.15).
    #[arg(long)]
    calibrate_stiffness: bool,
}

/// One of the paper's cases, each with its own options.
#[derive(Subcommand)]
enum PaperCase {
    /// Uniaxial tension, section 3.2.
    Tension {
        #[command(flatten)]
        out: OutFlags,
        #[arg(long, help = dembond_cli::paper::quick::TENSION_HELP)]
        quick: bool,
        #[command(flatten)]
        tension: TensionFlags,
    },
    /// Particle-size dependency of three-point bending, section 3.3 (Figs. 12-13).
    SizeDependency {
        #[command(flatten)]
        out: OutFlags,
        #[arg(long, help = dembond_cli::paper::quick::SIZE_DEPENDENCY_HELP)]
        quick: bool,
        #[command(flatten)]
        study: StudyFlags,
    },
    /// Size effect of three-point bending, sections 4.2-4.4 (Table 4, Figs. 14-16).
    SizeEffect {
        #[command(flatten)]
        out: OutFlags,
        #[arg(long, help = dembond_cli::paper::quick::SIZE_EFFECT_HELP)]
        quick: bool,
        #[command(flatten)]
        study: StudyFlags,
        #[command(flatten)]
        size_effect: SizeEffectFlags,
        /// Run only these laws (comma-separated; default all three). The paper's ordering of
        /// the laws needs all three and is not assessed otherwise.
        #[arg(long, value_name = "LAW,...", value_delimiter = ',', value_parser = law_parser())]
        laws: Vec<LawKind>,
    },
    /// Calibration tests of section 4.1 (Table 2): uniaxial compression and Brazilian disk.
    Calibration {
        #[command(flatten)]
        out: OutFlags,
        #[arg(long, help = dembond_cli::paper::quick::CALIBRATION_HELP)]
        quick: bool,
    },
    /// Every case above, with one index report (OUT/report.md).
    All {
        #[command(flatten)]
        out: OutFlags,
        #[arg(long, help = dembond_cli::paper::quick::ALL_HELP)]
        quick: bool,
        #[command(flatten)]
        study: StudyFlags,
        #[command(flatten)]
        size_effect: SizeEffectFlags,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum StudyName {
    /// Inversion of Eq. (15): method, tolerance and cap against error in κ and ns.
    Newton,
    /// Time step as a fraction of the critical one (0.1 … 2): energy balance and cost.
    Timestep,
    /// Loading rate, tension and three-point bending: peak error against cost.
    Rate,
    /// Mean particle radius of a D = 100 mm beam: K_IC error against cost.
    Radius,
    /// Graded packing (fine only along the ligament) against uniform ones: peak error and cost.
    Graded,
    /// All of them, with one index report.
    All,
}

impl StudyName {
    fn key(self) -> &'static str {
        match self {
            StudyName::Newton => "newton",
            StudyName::Timestep => "timestep",
            StudyName::Rate => "rate",
            StudyName::Radius => "radius",
            StudyName::Graded => "graded",
            StudyName::All => "all",
        }
    }
}

/// The path of `dembond contact`.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ContactPath {
    /// Displacement along the direction whose elastic force lies at angle α (2D or 3D).
    Pull,
    /// 3D only: a preload at angle α, then a steady opening while the shear displacement turns
    /// on a circle in the tangent plane.
    Turning,
}

// The arguments of `dembond contact` (its subcommand's flags, in order).
#[derive(clap::Args)]
struct ContactArgs {
    /// Bond law.
    #[arg(long, value_parser = law_parser(), default_value = "exponential_softening")]
    law: LawKind,
    /// Angle α of the resultant force from the tensile normal (degrees), or a comma list.
    #[arg(long, value_delimiter = ',', default_value = "30")]
    angle: Vec<f64>,
    /// Dimension: 2 (disks, area 2R̄t, the 2D update) or 3 (spheres, area πR̄², the 3D update
    /// with the normal e_3 and the shear in the e_1–e_2 plane).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=3))]
    dim: u32,
    /// The path: pull (2D or 3D) or turning (3D; see the description above).
    #[arg(long, value_enum, default_value_t = ContactPath::Pull)]
    path: ContactPath,
    /// 3D: azimuth φ of the shear axis t̂ = (cos φ, sin φ, 0) in the tangent plane (degrees;
    /// default 0). For the turning path, the preload's shear axis.
    #[arg(long, value_name = "DEG")]
    azimuth: Option<f64>,
    /// Turning path: the preload's resultant as a fraction p of S_α, 0 ≤ p < 1 (default 0.5).
    #[arg(long, value_name = "P")]
    preload: Option<f64>,
    /// Turning path: degrees the shear displacement turns per opening u_e0 = S_n/K_n
    /// (default 90; negative turns the other way).
    #[arg(long, value_name = "DEG")]
    turn: Option<f64>,
    /// Normal stiffness K_n (N/m).
    #[arg(long, default_value_t = 33e9)]
    kn: f64,
    /// Shear stiffness K_s (N/m).
    #[arg(long, default_value_t = 16.5e9)]
    ks: f64,
    /// Tensile strength S_n (N).
    #[arg(long, default_value_t = 35e3)]
    tensile_strength: f64,
    /// Shear strength S_s (N).
    #[arg(long, default_value_t = 35e3)]
    shear_strength: f64,
    /// Friction coefficient μ.
    #[arg(long, default_value_t = 0.5)]
    friction: f64,
    /// Fracture energy g_f (J/m² = N/m).
    #[arg(long, default_value_t = 25.0)]
    fracture_energy: f64,
    /// Radius of each of the two particles (m); the bond radius is their mean. Default 5 mm in
    /// 2D; in 3D √(2 · 5 mm · 1 m / π) = 56.4 mm, the sphere whose area πR̄² is the 2D default
    /// bond's 2R̄t, so that the default 3D pull is the paper's section 3.1 curve.
    #[arg(long, value_name = "R")]
    radius: Option<f64>,
    /// 2D: out-of-plane thickness t (m; default 1); the bond area is 2R̄t.
    #[arg(long, value_name = "T")]
    thickness: Option<f64>,
    /// Increments up to the expected end of the curve (at least 10; below 500 the peak force
    /// falls between increments and is found a few per cent low, which is warned).
    #[arg(long, default_value_t = 2000)]
    steps: u32,
    /// Print a JSON summary instead of the CSV path.
    #[arg(long)]
    json: bool,
    /// Write the F_α–u_α, F_n–u_n and F_s–u_s curves of Fig. 7 to this SVG file (pull only).
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene file (scenes/*.toml).
    Run {
        /// The scene file.
        scene: PathBuf,
        #[command(flatten)]
        out: OutFlags,
        #[command(flatten)]
        tension: TensionFlags,
    },
    /// Run one of the paper's cases on its embedded defaults (`paper CASE --help`: its options).
    Paper {
        #[command(subcommand)]
        case: PaperCase,
    },
    /// Accuracy against cost: run one study and chart its error against its cost with the
    /// Pareto front (DIR/NAME/points.csv, pareto.svg, report.md; DIR/report.md).
    Study {
        /// Which study.
        #[arg(value_enum)]
        name: StudyName,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Fewer settings and coarser specimens (about a minute in all).
        #[arg(long)]
        quick: bool,
    },
    /// Write DIR/report.md, the one report of everything under DIR: an index of the paper's cases
    /// (each sub-folder with a summary.json) with their headline figures, each case's report, then
    /// the studies' and the speed comparison's reports (DIR/studies/, DIR/speed/ from
    /// `scripts/speed.sh --out`).
    Report {
        /// The folder of results (`dembond paper all --out DIR` writes this report itself).
        #[arg(long)]
        out: PathBuf,
        /// A Markdown file to put at the top (which runs are the current figures, say).
        #[arg(long)]
        preamble: Option<PathBuf>,
    },
    /// Single-contact explorer (section 3.1): impose displacement along the direction whose
    /// resultant force lies at angle α until the force falls below 1e-4 of its peak.
    /// Defaults are the paper's section 3.1 case. Prints the path as CSV, or a summary with --json.
    /// With several angles (--angle 0,30,45,60,90) it prints Table 1 instead of the path.
    #[command(allow_negative_numbers = true, long_about = CONTACT_ABOUT)]
    Contact(ContactArgs),
}

/// `dembond contact --help`: the two paths, defined.
const CONTACT_ABOUT: &str = "\
Single-contact explorer (section 3.1). Defaults are the paper's section 3.1 case. Prints the \
path as CSV, or a summary with --json; with several angles (--angle 0,30,45,60,90), Table 1 \
instead of the path. The normal counts compression positive (an opening is u_n < 0).

--path pull (2D, or 3D with --dim 3): displacement u = λ·(−cos α/K_n, sin α/K_s) along the \
direction whose elastic force F = λ·(−cos α, sin α) lies at angle α from the tensile normal, in \
equal steps of λ, until the force falls below 1e-4 of its peak. In 3D the normal is e_3 and the \
shear runs along t̂ = (cos φ, sin φ, 0) (--azimuth φ); u_s and F_s are the components along t̂, \
so the CSV is the 2D one, and the path is the 2D path of a bond of the same area.

--path turning (3D): (1) preload: the pull at angle α along t̂(φ) to the load λ₁ = p·S_α \
(--preload p), in ⌈λ₁/Δλ⌉ equal steps; it ends at the opening o₁ = λ₁ cos α/K_n with the shear \
displacement of magnitude ρ = λ₁ sin α/K_s. (2) turning: step j opens the bond by δ while the \
shear displacement turns on the circle of radius ρ: u_n = −(o₁ + jδ), \
u_s = ρ·(cos θ_j, sin θ_j, 0), θ_j = φ + ω·jδ/u_e0, with u_e0 = S_n/K_n, ω = --turn (degrees per \
opening u_e0) and δ the increment of the pure-tension pull (its expected end × 1.02 / --steps). \
While elastic |F_s| = K_s ρ stays constant and F_s turns with u_s; once softening, the law scales \
the trial force F + K·Δu in its own direction (Eq. (17)). It stops when the bond breaks or the \
resultant falls below 1e-4 of its peak. The CSV gives u_n, u_s (e_1, e_2), F_n, F_s (e_1, e_2), \
|F_s|, D_f, the work of the imposed displacements (trapezoidal rule), the stored elastic energy, \
the fracture energies of the two springs and the friction work (J); --json adds \
\"turning\": the energy balance.";

fn main() -> ExitCode {
    match commands::run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dembond: {e}");
            ExitCode::FAILURE
        }
    }
}
