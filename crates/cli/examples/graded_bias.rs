//! Paired check of the graded beams' K_IC against uniform ones (size dependency, section 3.3):
//! for each seed, the uniform beam (exponential law, D = 100 mm, hinged supports) and the graded
//! beam whose fine band is cut from that same uniform packing (band W·D, coarse mean radius
//! D/50 = 2 mm, as `paper size-dependency --graded W` builds it). The band is then the same
//! specimen in both, so the ratio of the two K_IC shows what the coarse far field and its
//! interface do, free of packing scatter.
//!
//! ```text
//! [DEMBOND_SEAM_GAP=G] DEMBOND_BAND=W cargo run --release --example graded_bias -- [R_MEAN_M [SEEDS [COARSE_MEAN_M]]]
//! # defaults: W = 0.5, 1e-3 m, 11 seeds, coarse mean radius D/50 = 2e-3 m, no seam bonds
//! ```
//!
//! Measured (R̄ = 1 mm; graded / uniform K_IC, mean ± standard error over the seeds):
//!
//! | band W | coarse mean radius | seeds | graded / uniform |
//! | ---: | ---: | --- | --- |
//! | 0.5 | 2 mm | 1–11 (11 rejected) | 0.923 ± 0.009, every one below 1 |
//! | 0.5 | 1 mm (= the band's) | 1–6 | 0.969 ± 0.006 |
//! | 1.0 | 2 mm | 1–6 | 0.981 ± 0.002 |
//! | 1.5 | 2 mm | 1–6 (2 rejected) | 0.991 ± 0.003 |
//! | 0.5 | 2 mm, seams bonded within 1.2 smaller radii (`DEMBOND_SEAM_GAP=1.2`) | 1–6 | 0.978 ± 0.006 (0.911 ± 0.013 without) |
//!
//! So the bias comes from the interface where the separately filled compartments meet the
//! band, and fades as the interface moves away from the crack: even at equal radii the
//! construction costs 3 %. `crates/cli/examples/graded_residual.rs` shows why: the interface is a seam of
//! fewer bonds (about 22 bonds cross it on a 0.1 m beam where 64–76 cross a line in the uniform
//! beam, and 29–32 a line in the coarse part), while the residual stress is not the cause (mean
//! σ_xx in the ligament 0.02–0.05 MPa in both beams, against σ_t = 6 MPa), and
//! `crates/cli/examples/graded_tip.rs` that the seam's compliance raises the notch tip's stress in the
//! elastic field already; bonding across the seam (`graded.seam_bond_gap`) removes most of it.

mod common;

use dembond_engine::bending::{self, BendingScene};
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
    // Optional: the coarse mean radius (m), in place of the study's D/50.
    let coarse: Option<f64> = args.next().map(|s| s.parse().expect("COARSE_MEAN_M"));
    // Optional, as DEMBOND_BAND: the fine band's width / D (the study's 0.5 by default).
    let band: f64 = std::env::var("DEMBOND_BAND").map_or(0.5, |s| s.parse().expect("DEMBOND_BAND"));
    let pairs: Vec<(u64, Kic, Kic)> = (1..=n)
        .collect::<Vec<_>>()
        .par_iter()
        .with_max_len(1)
        .map(|&seed| {
            let [(uniform, u), (graded, g)] = common::pair(band, r, seed, coarse).assemble();
            let (u, g) = (kic(&uniform, u), kic(&graded, g));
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
