//! What each subcommand does: run a scene, one of the paper's cases, a study, the report, or
//! the single-contact explorer. A module of the `dembond` binary (its flags are in `main.rs`).

use super::{Cli, Command, ContactArgs, PaperArgs, PaperCase, RunFlags};
use dembond::api::{Geometry, LawParams};
use dembond::laws::LawKind;
use dembond_cli::contact;
use dembond_cli::paper;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Run the command line's subcommand.
pub(crate) fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Run { scene, flags } => {
            let text =
                std::fs::read_to_string(&scene).map_err(|e| format!("{}: {e}", scene.display()))?;
            run_scene(&text, flags)
        }
        Command::Study { name, out, quick } => dembond_cli::study::run(name.key(), &out, quick),
        Command::Report { out, preamble } => report(&out, preamble),
        Command::Paper { args, flags } => paper(args, flags),
        Command::Contact(args) => contact(args),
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
    opts: paper::StudyOptions,
) -> Result<paper::StudyOptions, String> {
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
    dembond_cli::bending_output::write_run(&flags.out, &scene, &f)?;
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

/// `dembond report`: DIR/report.md, after the preamble file if one is given.
fn report(out: &Path, preamble: Option<PathBuf>) -> Result<(), String> {
    let preamble = match preamble {
        Some(p) => {
            std::fs::read_to_string(&p).map_err(|e| format!("--preamble {}: {e}", p.display()))?
        }
        None => String::new(),
    };
    let path = dembond_cli::report::write(out, &preamble)?;
    eprintln!("dembond: wrote {}", path.display());
    Ok(())
}

/// `dembond paper CASE`: the tension case on its embedded scene, or a study with its options.
fn paper(args: PaperArgs, flags: RunFlags) -> Result<(), String> {
    let PaperArgs {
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
    } = args;
    if matches!(case, PaperCase::Tension) {
        return run_scene(&tension_text(quick), flags);
    }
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
    run_study(case, quick, &opts)
}

/// Run the study `case` of `dembond paper` with its options and print its headline figures.
fn run_study(case: PaperCase, quick: bool, opts: &paper::StudyOptions) -> Result<(), String> {
    match case {
        PaperCase::SizeDependency => {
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
        PaperCase::SizeEffect => {
            let s = paper::size_effect(opts)?;
            eprintln!(
                "dembond: average error (N) {:?}, contact bond < experiment < linear: {:?}, \
                 contact bond < exponential < linear: {:?}, {:.0} s",
                s.average_error_n, s.experiment_bracketed, s.ordering_holds, s.provenance.wall_s
            );
        }
        PaperCase::Calibration => {
            let s = paper::calibration(opts)?;
            for (law, m) in &s.dembond {
                eprintln!(
                    "dembond: {law}: E {:?} GPa, nu {:?}, f_t {:.2} MPa, sigma_c {:.2} MPa",
                    m.e_gpa, m.nu, m.ft_mpa, m.ucs_mpa
                );
            }
        }
        PaperCase::All => paper::all(opts, &|out: &Path| {
            let text = tension_text(quick);
            let scene = dembond_engine::scene::Scene::parse(&text).map_err(|e| e.to_string())?;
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

/// `dembond contact`: the single contact of section 3.1 at one angle (its path as CSV, or its
/// summary), or at several (Table 1).
fn contact(args: ContactArgs) -> Result<(), String> {
    let ContactArgs {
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
    } = args;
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
        let table1 = contact::table1();
        let paper = contact::is_table1_case(law, &params, &geometry).then_some(&table1[..]);
        dembond_cli::plot::write_svg(&file, &contact::fig7_panels(&refs, paper))?;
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
