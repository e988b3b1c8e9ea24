//! An elastic look at the graded beams' low peaks: each pair of `graded_bias` (the uniform beam
//! and the graded beam whose band is cut from it) loaded to a small deflection only (3e-5 m, a
//! quarter of the way to the peak), then
//! - the load at which the most utilized bond would reach its yield surface, by linear
//!   extrapolation (the softening laws peak when a few bonds at the notch tip have softened, so
//!   this tracks the peak without running to it: 1.7 min for six pairs against 8);
//! - the platen stiffness, and the far field's bending rigidity M/κ (κ from a fit of the disks'
//!   horizontal displacements over 0.6–0.9 D from mid-span on each side, M by statics);
//! - σ_xx over the depth in the far field (stderr).
//!
//! ```text
//! [DEMBOND_SEAM_GAP=G] DEMBOND_BAND=W cargo run --release --example graded_tip -- [R_MEAN_M [SEEDS [DEFLECTION_M]]]
//! ```
//!
//! Found (R̄ = 1 mm, band 0.5 D, seeds 1–6; graded / uniform, means over the seeds):
//! the yield-extrapolated load is 0.929 (the peaks' K_IC ratio on these seeds is 0.911, seed by
//! seed in the same order: the bias is there in the elastic field already), the platen
//! stiffness 0.851, while the far field's bending rigidity is the uniform beam's (seed 1: 9.2e5
//! and 1.01e6 against 9.7e5 and 9.5e5 N·m² per m): the compliance is at the band's edges, the
//! seams. Bonding the pairs across the seams within a gap of G smaller radii
//! (`graded.seam_bond_gap`) closes it:
//!
//! | G | yield-extrapolated load | platen stiffness |
//! | ---: | ---: | ---: |
//! | none | 0.929 | 0.851 |
//! | 0.3 | 0.944 | 0.879 |
//! | 0.6 | 0.958 | 0.901 |
//! | 1.2 | 0.991 | 0.937 |

mod common;

use dembond::state::BondState;
use dembond_engine::bending::{self, BendingScene};
use rayon::prelude::*;

/// (load N, load / largest utilization N, platen stiffness N/m) after loading to `defl`.
fn proxy(
    scene: &BendingScene,
    built: Result<bending::Beam2d, String>,
    defl: f64,
) -> Result<[f64; 3], String> {
    let mut s = scene.clone();
    s.loading.max_deflection_m = defl;
    let beam = built?;
    let x_start = beam.model.particles.x.clone();
    let run = bending::load(&s, beam, std::time::Instant::now(), &mut |_: &str| {})?;
    let m = &run.model;
    let mut worst = 0.0f64;
    for k in 0..m.bonds.len() {
        let st = BondState::from_slice(&m.bonds.states[k]);
        if st.broken != 0.0 {
            continue;
        }
        let tn = (-st.force_normal).max(0.0) / st.strength_normal;
        let ts = st.force_shear[0] / st.strength_shear;
        worst = worst.max((tn * tn + ts * ts).sqrt());
    }
    // σ_xx (tension positive, Love–Weber from the bond normal forces) in 10 bins over the depth,
    // in the windows 0.5 D ≤ |x − mid| ≤ 1.0 D.
    let (d, mid) = (scene.specimen.depth_m, 0.5 * scene.length());
    let mut bins = [0.0f64; 10];
    for k in 0..m.bonds.len() {
        let (a, b) = (
            m.particles.x[m.bonds.i[k] as usize],
            m.particles.x[m.bonds.j[k] as usize],
        );
        let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        if !(0.5 * d..=1.0 * d).contains(&(c[0] - mid).abs()) {
            continue;
        }
        let st = BondState::from_slice(&m.bonds.states[k]);
        let l = [b[0] - a[0], b[1] - a[1]];
        let len = l[0].hypot(l[1]);
        let i = ((c[1] / d * 10.0) as usize).min(9);
        bins[i] += -st.force_normal * l[0] * l[0] / len;
    }
    let area = 2.0 * 0.5 * d * 0.1 * d * scene.bond.thickness_m;
    let t = scene.specimen.report_thickness_m / scene.bond.thickness_m;
    let per_load: Vec<String> = bins
        .iter()
        .map(|b| format!("{:+.1}", b / area / (run.result.peak_load_n / t)))
        .collect();
    eprintln!(
        "  {} σ_xx/F (Pa per N/m) bottom→top: {}",
        if scene.graded.is_some() {
            "graded "
        } else {
            "uniform"
        },
        per_load.join(" ")
    );
    // Bending rigidity of the far field, M/κ: u_x = a + b·x + c·y + e·x·y fitted over the disks
    // with 0.6 D ≤ |x − mid| ≤ 0.9 D on each side (κ = |e|), M = (F/2)(S/2 − 0.75 D) there.
    let mut ei = vec![];
    for side in [-1.0, 1.0] {
        let (mut ata, mut atb) = ([[0.0f64; 4]; 4], [0.0f64; 4]);
        for (q, x) in x_start.iter().enumerate() {
            let dx = side * (x[0] - mid);
            if !(0.6 * d..=0.9 * d).contains(&dx) {
                continue;
            }
            let (xs, ys) = ((x[0] - mid) / d, x[1] / d - 0.5);
            let row = [1.0, xs, ys, xs * ys];
            let u = m.particles.x[q][0] - x[0];
            for i in 0..4 {
                for j in 0..4 {
                    ata[i][j] += row[i] * row[j];
                }
                atb[i] += row[i] * u;
            }
        }
        let coef = solve4(ata, atb);
        let kappa = (coef[3] / (d * d)).abs();
        let f = run.result.peak_load_n / t; // N per m of thickness
        let span = scene.specimen.span_over_depth * d;
        ei.push(0.5 * f * (0.5 * span - 0.75 * d) / kappa);
    }
    eprintln!(
        "  {} far-field EI (N·m² per m): {:.4e} / {:.4e}",
        if scene.graded.is_some() {
            "graded "
        } else {
            "uniform"
        },
        ei[0],
        ei[1]
    );
    let load = run.result.peak_load_n;
    Ok([load, load / worst, load / t / run.result.peak_deflection_m])
}

/// Solve the 4×4 system by Gaussian elimination with partial pivoting.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> [f64; 4] {
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        let (pivot, bc) = (a[c], b[c]);
        for r in c + 1..4 {
            let f = a[r][c] / pivot[c];
            for (ark, ack) in a[r][c..].iter_mut().zip(&pivot[c..]) {
                *ark -= f * ack;
            }
            b[r] -= f * bc;
        }
    }
    let mut x = [0.0; 4];
    for r in (0..4).rev() {
        x[r] = (b[r] - (r + 1..4).map(|k| a[r][k] * x[k]).sum::<f64>()) / a[r][r];
    }
    x
}

fn main() {
    let mut args = std::env::args().skip(1);
    let r: f64 = args.next().map_or(1e-3, |s| s.parse().expect("R_MEAN_M"));
    let n: u64 = args.next().map_or(6, |s| s.parse().expect("SEEDS"));
    let defl: f64 = args
        .next()
        .map_or(3e-5, |s| s.parse().expect("DEFLECTION_M"));
    let band: f64 = std::env::var("DEMBOND_BAND").map_or(0.5, |s| s.parse().expect("DEMBOND_BAND"));
    let rows: Vec<_> = (1..=n)
        .collect::<Vec<_>>()
        .par_iter()
        .with_max_len(1)
        .map(|&seed| {
            let [(uniform, u), (graded, g)] = common::pair(band, r, seed, None).assemble();
            let (u, g) = (proxy(&uniform, u, defl), proxy(&graded, g, defl));
            (seed, u, g)
        })
        .collect();
    for (seed, u, g) in rows {
        match (u, g) {
            (Ok(u), Ok(g)) => println!(
                "seed {seed}: load {:.1}/{:.1} N, yield-extrapolated {:.1}/{:.1} N (ratio {:.3}), stiffness {:.3e}/{:.3e} N/m (ratio {:.3})",
                u[0], g[0], u[1], g[1], g[1] / u[1], u[2], g[2], g[2] / u[2]
            ),
            (u, g) => println!("seed {seed}: {:?} / {:?}", u.err(), g.err()),
        }
    }
}
