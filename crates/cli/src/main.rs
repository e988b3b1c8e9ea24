//! The `dembond` command line.

use clap::{Parser, Subcommand, ValueEnum};
use dembond::api::{Geometry, LawParams};
use dembond::laws::LawKind;
use dembond_cli::contact;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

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
struct RunFlags {
    /// Output folder (summary.json, curve.csv, charts).
    #[arg(long)]
    out: PathBuf,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Write DIR/checkpoint.bin every N steps.
    #[arg(long, value_name = "N")]
    checkpoint_every: Option<u64>,
    /// Resume from a checkpoint written by --checkpoint-every (same scene).
    #[arg(long, value_name = "FILE")]
    resume: Option<PathBuf>,
    /// Stop after N loading steps.
    #[arg(long, value_name = "N")]
    max_steps: Option<u64>,
    /// Write the model at the start of loading for other hosts (the C harness reads it).
    #[arg(long, value_name = "FILE")]
    export_packing: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum PaperCase {
    /// Uniaxial tension, section 3.2.
    Tension,
    /// Particle-size dependency of three-point bending, section 3.3 (Figs. 12-13).
    SizeDependency,
    /// Size effect of three-point bending, sections 4.2-4.4 (Table 4, Figs. 14-16).
    SizeEffect,
    /// Calibration tests of section 4.1 (Table 2): uniaxial compression and Brazilian disk.
    Calibration,
    /// Every case above, with one index report.
    All,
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

#[derive(Subcommand)]
enum Command {
    /// Run a scene file (scenes/*.toml).
    Run {
        /// The scene file.
        scene: PathBuf,
        #[command(flatten)]
        flags: RunFlags,
    },
    /// Run one of the paper's cases on its embedded defaults.
    Paper {
        /// Which case.
        #[arg(value_enum)]
        case: PaperCase,
        /// The quick variant for CI (see README).
        #[arg(long)]
        quick: bool,
        /// Specimens (seeds): per height for the size effect (default 3, quick 1), per radius for
        /// the size dependency (default 1).
        #[arg(long, value_name = "N")]
        seeds: Option<usize>,
        /// Studies: multiply the softening laws' mean radii by F (size dependency: all radii).
        #[arg(long, value_name = "F", default_value_t = 1.0)]
        coarsen: f64,
        /// Studies: stop each beam once its load has fallen to this fraction of the peak.
        #[arg(long, value_name = "F", default_value_t = dembond_cli::paper::STUDY_STOP_FRACTION)]
        stop_fraction: f64,
        /// Studies: the beams' supports, punch (the embedded scene's: glued windows, which also
        /// resist rotation) or hinge (one freely rotating particle per support).
        #[arg(long, value_parser = ["punch", "hinge"])]
        supports: Option<String>,
        /// Graded packings, fine in a band W·D wide around mid-span, coarse elsewhere. Size
        /// effect: --graded-coarsening times coarser (where the coarse radius is at most D/50);
        /// size dependency: mean radius D/50 for every R̄ (the beams differ only in the band).
        #[arg(long, value_name = "W")]
        graded: Option<f64>,
        /// Size effect: how much coarser the coarse part of a graded beam is.
        #[arg(long, value_name = "F", default_value_t = dembond_cli::paper::GRADED_COARSENING)]
        graded_coarsening: f64,
        /// Graded packings: also bond the pairs across the fine band's edges whose gap is below
        /// G times the smaller radius (the edges are seams with fewer contacts; README, "Graded
        /// packing").
        #[arg(long, value_name = "G")]
        seam_bond_gap: Option<f64>,
        /// Size effect: scale each law's σ_t and σ_s so that our packing's Brazilian f_t
        /// matches Table 2 (the paper calibrated Table 3 on its own packing).
        #[arg(long)]
        calibrate_strengths: bool,
        /// Most secant rounds of --calibrate-strengths (1: one proportional step).
        #[arg(long, value_name = "N", default_value_t = dembond_cli::paper::CALIBRATION_ROUNDS)]
        calibration_rounds: usize,
        /// Size effect: set each law's K_n and K_s so that our packing's E and ν (uniaxial
        /// compression) match Table 2, before --calibrate-strengths (Table 3's ratio K_s/K_n gives
        /// ν = 0.20 on our packing against the paper's 0.15).
        #[arg(long)]
        calibrate_stiffness: bool,
        /// Studies: reuse the finished runs in OUT/runs/ whose scene.toml is the run's scene (to
        /// resume an interrupted study, or to add specimens with a larger --seeds). The check is on
        /// the scene alone: after updating dembond, use a new folder.
        #[arg(long)]
        reuse_runs: bool,
        /// Size effect: run only these laws (comma-separated; default all three). The paper's
        /// ordering of the laws needs all three and is not assessed otherwise.
        #[arg(long, value_name = "LAW,...", value_delimiter = ',', value_parser = law_parser())]
        laws: Vec<LawKind>,
        #[command(flatten)]
        flags: RunFlags,
    },
    /// Accuracy against cost (issue 6): run one study and chart its error against its cost with
    /// the Pareto front (DIR/NAME/points.csv, pareto.svg, report.md; DIR/report.md).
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
    #[command(allow_negative_numbers = true)]
    Contact {
        /// Bond law.
        #[arg(long, value_parser = law_parser(), default_value = "exponential_softening")]
        law: LawKind,
        /// Angle α of the resultant force from the tensile normal (degrees), or a comma list.
        #[arg(long, value_delimiter = ',', default_value = "30")]
        angle: Vec<f64>,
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
        /// Radius of each of the two disks (m); the bond radius is their mean.
        #[arg(long, default_value_t = 5e-3)]
        radius: f64,
        /// Out-of-plane thickness t (m); the bond area is 2R̄t.
        #[arg(long, default_value_t = 1.0)]
        thickness: f64,
        /// Increments up to the expected end of the curve.
        #[arg(long, default_value_t = 2000)]
        steps: u32,
        /// Print a JSON summary instead of the CSV path.
        #[arg(long)]
        json: bool,
        /// Write the F_α–u_α, F_n–u_n and F_s–u_s curves of Fig. 7 to this SVG file.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dembond: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_scene(text: &str, flags: RunFlags) -> Result<(), String> {
    let case = text
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| t.get("case").and_then(|c| c.as_str()).map(String::from));
    if case.as_deref() == Some("three_point_bending") {
        return run_bending(text, flags);
    }
    let scene = dembond_engine::scene::Scene::parse(text).map_err(|e| e.to_string())?;
    let opts = dembond_cli::tension::RunOptions {
        out: flags.out,
        quiet: flags.quiet,
        checkpoint_every: flags.checkpoint_every,
        resume: flags.resume,
        max_steps: flags.max_steps,
        export_packing: flags.export_packing,
    };
    dembond_cli::tension::run(text, &scene, &opts)?;
    Ok(())
}

/// The embedded tension scene, or its quick variant.
fn tension_text(quick: bool) -> String {
    if quick {
        dembond_engine::scene::quick(dembond_engine::scene::UNIAXIAL_TENSION)
    } else {
        dembond_engine::scene::UNIAXIAL_TENSION.to_string()
    }
}

/// Check the study knobs of `opts` and the run flags that the studies take.
fn study_options(
    flags: &RunFlags,
    opts: dembond_cli::paper::StudyOptions,
) -> Result<dembond_cli::paper::StudyOptions, String> {
    if let Some(w) = opts.graded.filter(|w| !(*w > 0.0 && *w < 4.0)) {
        return Err(format!("--graded must be within 0 and 4 (D), got {w}"));
    }
    let g = opts.graded_coarsening;
    if !(g.is_finite() && g >= 1.0) {
        return Err(format!("--graded-coarsening must be at least 1, got {g}"));
    }
    let max_gap = dembond_engine::bending::MAX_SEAM_BOND_GAP;
    if let Some(gap) = opts.seam_bond_gap {
        if !(0.0..=max_gap).contains(&gap) {
            return Err(format!(
                "--seam-bond-gap must be within 0 and {max_gap} (smaller radii), got {gap}"
            ));
        }
        if opts.graded.is_none() {
            return Err("--seam-bond-gap needs --graded (it bonds the fine band's edges)".into());
        }
    }
    let coarsen = opts.coarsen;
    if !(coarsen.is_finite() && coarsen > 0.0) {
        return Err(format!("--coarsen must be positive, got {coarsen}"));
    }
    let stop_fraction = opts.stop_fraction;
    if !(stop_fraction > 0.0 && stop_fraction < 1.0) {
        return Err(format!(
            "--stop-fraction must be within 0 and 1, got {stop_fraction}"
        ));
    }
    if flags.checkpoint_every.is_some()
        || flags.resume.is_some()
        || flags.export_packing.is_some()
        || flags.max_steps.is_some()
    {
        return Err("the studies take only --out, --quick and --quiet".into());
    }
    Ok(opts)
}

fn run_bending(text: &str, flags: RunFlags) -> Result<(), String> {
    use dembond_engine::bending;
    if flags.checkpoint_every.is_some() || flags.resume.is_some() || flags.export_packing.is_some()
    {
        return Err(
            "--checkpoint-every, --resume and --export-packing are for the tension case only"
                .into(),
        );
    }
    let scene = bending::BendingScene::parse(text).map_err(|e| e.to_string())?;
    let quiet = flags.quiet;
    let mut say = |m: &str| {
        if !quiet {
            eprintln!("dembond: {m}");
        }
    };
    let f = bending::run(&scene, &mut say)?;
    dembond_cli::bending_output::write_run(&flags.out, &f)?;
    let r = &f.result;
    say(&format!(
        "peak {:.1} N at CMOD {:.4} mm, K_IC {:.3} MPa√m, {} steps, {:.1} s",
        r.peak_load_n,
        r.peak_cmod_m * 1e3,
        r.kic_mpa_sqrt_m,
        r.steps,
        r.wall_s
    ));
    Ok(())
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Run { scene, flags } => {
            let text =
                std::fs::read_to_string(&scene).map_err(|e| format!("{}: {e}", scene.display()))?;
            run_scene(&text, flags)
        }
        Command::Study { name, out, quick } => dembond_cli::study::run(name.key(), &out, quick),
        Command::Report { out, preamble } => {
            let preamble = match preamble {
                Some(p) => std::fs::read_to_string(&p)
                    .map_err(|e| format!("--preamble {}: {e}", p.display()))?,
                None => String::new(),
            };
            let path = dembond_cli::report::write(&out, &preamble)?;
            eprintln!("dembond: wrote {}", path.display());
            Ok(())
        }
        Command::Paper {
            case: PaperCase::Tension,
            quick,
            flags,
            ..
        } => run_scene(&tension_text(quick), flags),
        Command::Paper {
            case,
            quick,
            seeds,
            coarsen,
            stop_fraction,
            supports,
            graded,
            graded_coarsening,
            seam_bond_gap,
            calibrate_strengths,
            calibration_rounds,
            calibrate_stiffness,
            reuse_runs,
            laws,
            flags,
        } => {
            if !laws.is_empty() && !matches!(case, PaperCase::SizeEffect) {
                return Err("--laws applies to the size effect only".into());
            }
            let laws = match laws.is_empty() {
                true => LawKind::all().to_vec(),
                false => LawKind::all()
                    .into_iter()
                    .filter(|l| laws.contains(l))
                    .collect(),
            };
            use dembond_cli::paper;
            let opts = study_options(
                &flags,
                paper::StudyOptions {
                    out: flags.out.clone(),
                    quick,
                    quiet: flags.quiet,
                    seeds,
                    coarsen,
                    stop_fraction,
                    supports,
                    graded,
                    graded_coarsening,
                    seam_bond_gap,
                    calibrate_strengths,
                    calibration_rounds,
                    calibrate_stiffness,
                    reuse_runs,
                    laws,
                },
            )?;
            match case {
                PaperCase::SizeDependency => {
                    let s = paper::size_dependency(&opts)?;
                    eprintln!(
                        "dembond: exponential K_IC {:?} MPa√m (spread {:.1} %), contact bond {:?}, \
                         α = {:.2}",
                        s.kic_mpa_sqrt_m["exponential_softening"],
                        100.0 * s.exponential_kic_spread_rel,
                        s.kic_mpa_sqrt_m["contact_bond"],
                        s.contact_bond_alpha
                    );
                }
                PaperCase::SizeEffect => {
                    let s = paper::size_effect(&opts)?;
                    eprintln!(
                        "dembond: average error (N) {:?}, contact bond < experiment < linear: {:?}, \
                         contact bond < exponential < linear: {:?}, {:.0} s",
                        s.average_error_n,
                        s.experiment_bracketed,
                        s.ordering_holds,
                        s.provenance.wall_s
                    );
                }
                PaperCase::Calibration => {
                    let s = paper::calibration(&opts)?;
                    for (law, m) in &s.dembond {
                        eprintln!(
                            "dembond: {law}: E {:?} GPa, nu {:?}, f_t {:.2} MPa, sigma_c {:.2} MPa",
                            m.e_gpa, m.nu, m.ft_mpa, m.ucs_mpa
                        );
                    }
                }
                PaperCase::All => paper::all(&opts, &|out: &std::path::Path| {
                    let text = tension_text(quick);
                    let scene =
                        dembond_engine::scene::Scene::parse(&text).map_err(|e| e.to_string())?;
                    let o = dembond_cli::tension::RunOptions {
                        out: out.to_path_buf(),
                        quiet: opts.quiet,
                        ..Default::default()
                    };
                    dembond_cli::tension::run(&text, &scene, &o).map(|_| ())
                })?,
                PaperCase::Tension => unreachable!("handled above"),
            }
            Ok(())
        }
        Command::Contact {
            law,
            angle,
            kn,
            ks,
            tensile_strength,
            shear_strength,
            friction,
            fracture_energy,
            radius,
            thickness,
            steps,
            json,
            plot,
        } => {
            let params = LawParams::new(
                law,
                kn,
                ks,
                tensile_strength,
                shear_strength,
                friction,
                fracture_energy,
            );
            let geometry = Geometry::disk_2d(radius, radius, thickness);
            let runs = angle
                .iter()
                .map(|&alpha_deg| {
                    contact::run(&contact::Case {
                        params,
                        geometry,
                        alpha_deg,
                        steps,
                        stop_fraction: 1e-4,
                    })
                    .map_err(|e| e.to_string())
                })
                .collect::<Result<Vec<_>, _>>()?;
            if let Some(file) = plot {
                let refs: Vec<_> = runs.iter().collect();
                dembond_cli::plot::write_svg(&file, &contact::fig7_panels(&refs))?;
            }
            let mut out = std::io::stdout().lock();
            let io = |e: std::io::Error| e.to_string();
            if json {
                let value = if runs.len() == 1 {
                    serde_json::to_value(&runs[0].summary)
                } else {
                    serde_json::to_value(runs.iter().map(|r| &r.summary).collect::<Vec<_>>())
                }
                .map_err(|e| e.to_string())?;
                writeln!(
                    out,
                    "{}",
                    serde_json::to_string_pretty(&value).map_err(|e| e.to_string())?
                )
                .map_err(io)?;
            } else if runs.len() == 1 {
                contact::write_csv(&runs[0].path, &mut out).map_err(io)?;
            } else {
                writeln!(
                    out,
                    "alpha_deg  g_n(N/m)  g_s(N/m)  g_n+g_s  g_alpha  g_f  newton_max"
                )
                .map_err(io)?;
                for r in &runs {
                    let s = &r.summary;
                    writeln!(
                        out,
                        "{:9.1}  {:8.3}  {:8.3}  {:7.3}  {:7.3}  {:5.2}  {}",
                        s.alpha_deg,
                        s.g_n,
                        s.g_s,
                        s.g_sum,
                        s.g_alpha,
                        s.g_prescribed,
                        s.newton_iterations_max
                    )
                    .map_err(io)?;
                }
            }
            Ok(())
        }
    }
}
