//! Paired check of the graded beams' K_IC against uniform ones (size dependency, section 3.3):
//! for each seed, the uniform beam (exponential law, D = 100 mm, hinged supports) and the graded
//! beam whose fine band is cut from that same uniform packing (band 0.5 D, coarse mean radius
//! D/50 = 2 mm, as `paper size-dependency --graded 0.5` builds it). The band is then the same
//! specimen in both, so the ratio of the two K_IC shows what the coarse far field and its
//! interface do, free of packing scatter.
//!
//! ```text
//! cargo run --release --example graded_bias -- [R_MEAN_M [SEEDS]]   # default 1e-3 m, 11 seeds
//! ```
//!
//! Measured (2026-12-15, R̄ = 1 mm, seeds 1–11, seed 11's graded packing rejected): graded /
//! uniform = 0.923 ± 0.009 (mean ± standard error over 10 seeds, every one below 1).

use dembond::driver::bending::{self, BendingScene};
use dembond::driver::packing;
use dembond::driver::paper::{self, StudyOptions};
use dembond::laws::LawKind;
use rayon::prelude::*;

/// A K_IC (MPa·√m), or why the specimen was rejected.
type Kic = Result<f64, String>;

/// K_IC of `scene` on its built beam, or the reason it was rejected.
fn kic(scene: &BendingScene, built: Result<bending::Beam2d, String>) -> Kic {
    let beam = built?;
    let run = bending::load(scene, beam, std::time::Instant::now(), &mut |_: &str| {})?;
    Ok(run.result.kic_mpa_sqrt_m)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let r: f64 = args.next().map_or(1e-3, |s| s.parse().expect("R_MEAN_M"));
    let n: u64 = args.next().map_or(11, |s| s.parse().expect("SEEDS"));
    let opts = StudyOptions {
        graded: Some(0.5),
        quiet: true,
        ..StudyOptions::default()
    };
    let pairs: Vec<(u64, Kic, Kic)> = (1..=n)
        .collect::<Vec<_>>()
        .par_iter()
        .with_max_len(1)
        .map(|&seed| {
            let mut graded =
                paper::size_dependency_beam(&opts, LawKind::ExponentialSoftening, 0.1, r, seed);
            graded.specimen.supports = Some("hinge".into());
            let mut uniform = graded.clone();
            uniform.graded = None;
            let quiet = &mut |_: &str| {};
            let (fine, report) = bending::generate_packing(&uniform, quiet);
            let pk = &graded.packing;
            let band = graded.fine_band().expect("graded");
            let core = packing::band_of(
                &fine,
                band,
                0.0,
                pk.density_kg_per_m3,
                graded.bond.thickness_m,
            );
            let (p, graded_report) = bending::graded_packing(&graded, &core, quiet);
            let u = kic(&uniform, bending::assemble(&uniform, fine, report, quiet));
            let g = kic(&graded, bending::assemble(&graded, p, graded_report, quiet));
            eprintln!("seed {seed}: uniform {u:?}, graded {g:?}");
            (seed, u, g)
        })
        .collect();
    let ratios: Vec<f64> = pairs
        .iter()
        .filter_map(|(_, u, g)| Some(g.as_ref().ok()? / u.as_ref().ok()?))
        .collect();
    for (seed, u, g) in &pairs {
        let show =
            |k: &Result<f64, String>| k.as_ref().map_or("rejected".into(), |v| format!("{v:.3}"));
        println!("seed {seed}: uniform {}, graded {}", show(u), show(g));
    }
    let m = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let var =
        ratios.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (ratios.len().max(2) - 1) as f64;
    println!(
        "graded / uniform K_IC at R̄ = {:.2} mm: {m:.3} ± {:.3} (mean ± standard error, {} seeds)",
        r * 1e3,
        (var / ratios.len() as f64).sqrt(),
        ratios.len()
    );
}
