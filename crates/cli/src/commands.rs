//! What each subcommand does: run a scene, one of the paper's cases, a study, the report, or
//! the single-contact explorer. A module of the `dembond` binary (its flags are in `main.rs`).

use super::{
    Cli, Command, ContactArgs, ContactPath, OutFlags, PaperCase, SizeEffectFlags, StudyFlags,
    TensionFlags,
};
use dembond::api::{Geometry, LawParams};
use dembond::laws::LawKind;
use dembond_cli::contact;
use dembond_cli::paper;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Run the command line's subcommand.
pub(crate) fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Run {
            scene,
            out,
            tension,
        } => {
            let text = std::fs::read_to_string(&scene)
                .map_err(|e| format!("scene file {}: {e}", scene.display()))?;
            run_scene(&text, &out, &tension, &[])
        }
        Command::Study { name, out, quick } => dembond_cli::study::run(name.key(), &out, quick),
        Command::Report { out, preamble } => report(&out, preamble),
        Command::Paper { case } => paper(case),
        Command::Contact(args) => contact(args),
    }
}

/// Run the scene `text` (tension or three-point bending) into `out`; `differences` head its
/// report (what a quick variant changed from the paper's setting).
fn run_scene(
    text: &str,
    out: &OutFlags,
    flags: &TensionFlags,
    differences: &[String],
) -> Result<(), String> {
    let case = text
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| t.get("case").and_then(|c| c.as_str()).map(String::from));
    if case.as_deref() == Some("three_point_bending") {
        return run_bending(text, out, flags);
    }
    let scene = dembond_engine::scene::Scene::parse(text).map_err(|e| e.to_string())?;
    let opts = dembond_cli::tension::RunOptions {
        out: out.out.clone(),
        quiet: out.quiet,
        checkpoint_every: flags.checkpoint_every,
        resume: flags.resume.clone(),
        max_steps: flags.max_steps,
        export_packing: flags.export_packing.clone(),
        differences: differences.to_vec(),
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

/// The study options of a `paper` case from its flags, checked: `se` is the size effect's own
/// (absent for the size dependency), `laws` its `--laws` (empty: all three).
fn study_options(
    out: &OutFlags,
    quick: bool,
    study: StudyFlags,
    se: Option<SizeEffectFlags>,
    laws: Vec<LawKind>,
) -> Result<paper::StudyOptions, String> {
    let defaults = paper::StudyOptions::default();
    let se = se.unwrap_or(SizeEffectFlags {
        graded_coarsening: defaults.graded_coarsening,
        calibrate_strengths: false,
        calibration_rounds: defaults.calibration_rounds,
        calibrate_stiffness: false,
    });
    let laws = match laws.is_empty() {
        true => LawKind::all().to_vec(),
        false => LawKind::all()
            .into_iter()
            .filter(|l| laws.contains(l))
            .collect(),
    };
    let opts = paper::StudyOptions {
        out: out.out.clone(),
        quick,
        quiet: out.quiet,
        seeds: study.seeds,
        coarsen: study.coarsen,
        stop_fraction: study.stop_fraction,
        supports: study.supports,
        graded: study.graded,
        graded_coarsening: se.graded_coarsening,
        seam_bond_gap: study.seam_bond_gap,
        calibrate_strengths: se.calibrate_strengths,
        calibration_rounds: se.calibration_rounds,
        calibrate_stiffness: se.calibrate_stiffness,
        reuse_runs: study.reuse_runs,
        laws,
        warnings: Default::default(),
    };
    check_study_options(&opts)?;
    Ok(opts)
}

/// Check the study knobs of `opts`, naming the flag that is out of range.
fn check_study_options(opts: &paper::StudyOptions) -> Result<(), String> {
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
    Ok(())
}

/// `dembond run` of a three-point-bending scene: the beam's files in `out.out`.
fn run_bending(text: &str, out: &OutFlags, flags: &TensionFlags) -> Result<(), String> {
    use dembond_engine::bending;
    if flags.checkpoint_every.is_some()
        || flags.resume.is_some()
        || flags.export_packing.is_some()
        || flags.max_steps.is_some()
    {
        return Err(
            "--checkpoint-every, --resume, --export-packing and --max-steps are for \
                    the tension case only"
                .into(),
        );
    }
    let scene = bending::BendingScene::parse(text).map_err(|e| e.to_string())?;
    let quiet = out.quiet;
    let mut say = |m: &str| {
        if !quiet {
            eprintln!("dembond: {m}");
        }
    };
    let f = bending::run(&scene, &mut say)?;
    let r = &f.result;
    for w in r.warnings.iter().chain(&r.mechanism) {
        eprintln!("dembond: warning: {w}");
    }
    dembond_cli::bending_output::write_run(&out.out, &scene, &f)?;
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

/// `dembond report`: DIR/report.md, after the preamble file if one is given.
fn report(out: &Path, preamble: Option<PathBuf>) -> Result<(), String> {
    let preamble = match preamble {
        Some(p) => {
            std::fs::read_to_string(&p).map_err(|e| format!("--preamble {}: {e}", p.display()))?
        }
        None => String::new(),
    };
    let path = dembond_cli::report::write(out, &preamble)?;
    eprintln!("dembond: report: {}", path.display());
    Ok(())
}

/// `dembond paper CASE`: the tension case on its embedded scene, or a study with its options;
/// each says its plan first and where its report went last.
fn paper(case: PaperCase) -> Result<(), String> {
    use paper::Case;
    let (case, opts, tension) = match case {
        PaperCase::Tension {
            out,
            quick,
            tension,
        } => {
            let opts = study_options(&out, quick, no_study_flags(), None, vec![])?;
            (Case::Tension, opts, Some((out, tension)))
        }
        PaperCase::SizeDependency { out, quick, study } => {
            let opts = study_options(&out, quick, study, None, vec![])?;
            (Case::SizeDependency, opts, None)
        }
        PaperCase::SizeEffect {
            out,
            quick,
            study,
            size_effect,
            laws,
        } => {
            let opts = study_options(&out, quick, study, Some(size_effect), laws)?;
            (Case::SizeEffect, opts, None)
        }
        PaperCase::Calibration { out, quick } => {
            let opts = study_options(&out, quick, no_study_flags(), None, vec![])?;
            (Case::Calibration, opts, None)
        }
        PaperCase::All {
            out,
            quick,
            study,
            size_effect,
        } => {
            let opts = study_options(&out, quick, study, Some(size_effect), vec![])?;
            let path = paper::all(&opts, &|dir: &Path| run_tension(dir, &opts, None))?;
            eprintln!("dembond: report: {}", path.display());
            return Ok(());
        }
    };
    paper::announce(&[case], &opts);
    let report = match (case, tension) {
        (Case::Tension, Some((out, flags))) => {
            run_tension(&out.out, &opts, Some(&flags))?;
            out.out.join("report.md")
        }
        _ => run_study(case, &opts)?,
    };
    eprintln!("dembond: report: {}", report.display());
    Ok(())
}

/// The study flags' defaults (for the cases that take none).
fn no_study_flags() -> StudyFlags {
    let d = paper::StudyOptions::default();
    StudyFlags {
        seeds: None,
        coarsen: d.coarsen,
        stop_fraction: d.stop_fraction,
        supports: None,
        graded: None,
        seam_bond_gap: None,
        reuse_runs: false,
    }
}

/// The tension case on the embedded scene (quick or not) into `dir`, with the tension flags.
fn run_tension(
    dir: &Path,
    opts: &paper::StudyOptions,
    flags: Option<&TensionFlags>,
) -> Result<(), String> {
    let text = tension_text(opts.quick);
    let differences = match opts.quick {
        true => paper::quick::differences("tension"),
        false => vec![],
    };
    let none = TensionFlags {
        checkpoint_every: None,
        resume: None,
        max_steps: None,
        export_packing: None,
    };
    let out = OutFlags {
        out: dir.to_path_buf(),
        quiet: opts.quiet,
    };
    run_scene(&text, &out, flags.unwrap_or(&none), &differences)
}

/// Run the study `case` of `dembond paper` with its options, print its headline figures and
/// return the path of its report.
fn run_study(case: paper::Case, opts: &paper::StudyOptions) -> Result<PathBuf, String> {
    use paper::Case;
    match case {
        Case::SizeDependency => {
            let s = paper::size_dependency(opts)?;
            eprintln!(
                "dembond: exponential K_IC {:?} MPa√m (spread {:.1} %), contact bond {:?}, \
                 α = {:.2}",
                s.kic_mpa_sqrt_m["exponential_softening"],
                100.0 * s.exponential_kic_spread_rel,
                s.kic_mpa_sqrt_m["contact_bond"],
                s.contact_bond_alpha
            );
        }
        Case::SizeEffect => {
            let s = paper::size_effect(opts)?;
            eprintln!(
                "dembond: average error (N) {:?}, contact bond < experiment < linear: {:?}, \
                 contact bond < exponential < linear: {:?}, {:.0} s",
                s.average_error_n, s.experiment_bracketed, s.ordering_holds, s.provenance.wall_s
            );
        }
        Case::Calibration => {
            let s = paper::calibration(opts)?;
            for (law, m) in &s.dembond {
                eprintln!(
                    "dembond: {law}: E {:?} GPa, nu {:?}, f_t {:.2} MPa, sigma_c {:.2} MPa",
                    m.e_gpa, m.nu, m.ft_mpa, m.ucs_mpa
                );
            }
        }
        Case::Tension => unreachable!("run by run_tension"),
    }
    Ok(opts.out.join("report.md"))
}

/// `dembond contact`: the single contact of section 3.1 at one angle (its path as CSV, or its
/// summary), or at several (Table 1); in 2D or 3D, the pull or (3D) the turning path.
fn contact(args: ContactArgs) -> Result<(), String> {
    contact_flags_fit(&args)?;
    let steps = args.steps;
    if steps < contact::MIN_STEPS {
        return Err(format!(
            "--steps must be at least {} (increments up to the end of the curve), got {steps}",
            contact::MIN_STEPS
        ));
    }
    if let Some(w) = contact::steps_warning(steps) {
        eprintln!("dembond: warning: {w}");
    }
    let params = LawParams::new(
        args.law,
        args.kn,
        args.ks,
        args.tensile_strength,
        args.shear_strength,
        args.friction,
        args.fracture_energy,
    );
    let geometry = if args.dim == 3 {
        let r = args.radius.unwrap_or_else(contact::default_sphere_radius);
        contact::sphere_geometry(r, r)
    } else {
        let r = args.radius.unwrap_or(5e-3);
        Geometry::disk_2d(r, r, args.thickness.unwrap_or(1.0))
    };
    let err = |e: dembond::api::Error| e.to_string();
    if args.path == ContactPath::Turning {
        let runs = args
            .angle
            .iter()
            .map(|&alpha_deg| {
                contact::turning::run(&contact::turning::Case {
                    params,
                    geometry,
                    alpha_deg,
                    azimuth_deg: args.azimuth.unwrap_or(0.0),
                    preload: args.preload.unwrap_or(0.5),
                    turn_deg: args.turn.unwrap_or(90.0),
                    steps,
                    stop_fraction: 1e-4,
                })
                .map_err(err)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let summaries: Vec<_> = runs.iter().map(|r| &r.summary).collect();
        let csv = |out: &mut Vec<u8>| contact::turning::write_csv(&runs[0].path, out);
        return print_stdout(&contact_text(&summaries, args.json, csv)?);
    }
    let shear = match args.dim {
        3 => contact::Shear::Axis {
            azimuth_deg: args.azimuth.unwrap_or(0.0),
        },
        _ => contact::Shear::Planar,
    };
    let runs = args
        .angle
        .iter()
        .map(|&alpha_deg| {
            contact::run(&contact::Case {
                params,
                geometry,
                alpha_deg,
                shear,
                steps,
                stop_fraction: 1e-4,
            })
            .map_err(err)
        })
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(file) = &args.plot {
        let refs: Vec<_> = runs.iter().collect();
        let table1 = contact::table1();
        let paper = contact::is_table1_case(args.law, &params, &geometry).then_some(&table1[..]);
        dembond_cli::plot::write_svg(file, &contact::fig7_panels(&refs, paper))?;
    }
    let summaries: Vec<_> = runs.iter().map(|r| &r.summary).collect();
    let csv = |out: &mut Vec<u8>| contact::write_csv(&runs[0].path, out);
    print_stdout(&contact_text(&summaries, args.json, csv)?)
}

/// The flags of `dembond contact` that belong to one dimension or one path, refused elsewhere.
fn contact_flags_fit(args: &ContactArgs) -> Result<(), String> {
    let given = |flags: &[(&str, bool)]| {
        let names: Vec<_> = flags.iter().filter(|f| f.1).map(|f| f.0).collect();
        names.join(", ")
    };
    let turning = args.path == ContactPath::Turning;
    let (preload, turn) = (args.preload.is_some(), args.turn.is_some());
    if args.dim == 2 {
        let m = given(&[
            ("--path turning", turning),
            ("--azimuth", args.azimuth.is_some()),
            ("--preload", preload),
            ("--turn", turn),
        ]);
        if !m.is_empty() {
            return Err(format!("{m} needs --dim 3"));
        }
    } else if args.thickness.is_some() {
        return Err("--thickness is for --dim 2 (in 3D the bond area is πR̄²)".into());
    }
    let m = given(&[("--preload", preload), ("--turn", turn)]);
    if !turning && !m.is_empty() {
        return Err(format!("{m} needs --path turning"));
    }
    if turning && args.plot.is_some() {
        return Err("--plot draws the pull's Fig. 7 panels, not --path turning".into());
    }
    Ok(())
}

/// What `dembond contact` prints: the summary as JSON (`json`), the path as CSV by `csv` (one
/// angle), or Table 1 (several).
fn contact_text(
    summaries: &[&contact::Summary],
    json: bool,
    csv: impl Fn(&mut Vec<u8>) -> std::io::Result<()>,
) -> Result<String, String> {
    let mut out: Vec<u8> = vec![];
    let io = |e: std::io::Error| e.to_string();
    if json {
        let value = if summaries.len() == 1 {
            serde_json::to_value(summaries[0])
        } else {
            serde_json::to_value(summaries)
        }
        .map_err(|e| e.to_string())?;
        let text = serde_json::to_string_pretty(&value).map_err(|e| e.to_string())?;
        writeln!(out, "{text}").map_err(io)?;
    } else if summaries.len() == 1 {
        csv(&mut out).map_err(io)?;
    } else {
        writeln!(
            out,
            "alpha_deg  g_n(N/m)  g_s(N/m)  g_n+g_s  g_alpha  g_f  newton_max"
        )
        .map_err(io)?;
        for s in summaries {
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
    String::from_utf8(out).map_err(|e| e.to_string())
}

/// Print `text` on stdout; a reader that has gone (`| head`) ends the output quietly.
fn print_stdout(text: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|e| format!("stdout: {e}")),
    }
}
