//! What the graded beams of `graded_bias` have before loading, beside their uniform twins (the
//! uniform beam and the graded beam whose band is cut from it, one pair per seed):
//! - the mean horizontal normal stress σ_xx (tension positive, from the bonds' normal forces
//!   only) and the affine (Voigt) modulus C_xxxx in windows of the ligament above the notch tip,
//!   of the band's sides and of the coarse part;
//! - the bonds that cross vertical lines (count and Σ K_n n_x² per metre of height), through the
//!   band, across its edge (the interface, at ±W·D/2 from mid-span) and through the coarse part;
//! - with `LOAD=1`, each beam loaded to its peak, and where its fracture energy is at the peak.
//!
//! ```text
//! [LOAD=1] cargo run --release --example graded_residual -- [R_MEAN_M [SEEDS [COARSE_MEAN_M]]]
//! ```
//!
//! Found (R̄ = 1 mm, band 0.5 D, seeds 1–4): residual σ_xx in the ligament 0.02–0.05
//! MPa in both beams (σ_t = 6 MPa: not the cause of the graded beams' lower K_IC); the affine
//! modulus of the coarse part equals the fine one (17.7 GPa); the interface is a seam of fewer
//! bonds (22 cross x = mid + 0.25 D against 58–76 in the uniform beam; 41–55 with a fine "coarse"
//! part); at the peak all the fracture energy is within 0.1 D of mid-span in both beams.

mod common;

use dembond_engine::bending::{self, Beam2d, BendingScene};
use dembond_engine::model::Particles;
use dembond_engine::packing;
use rayon::prelude::*;

/// The bonds whose midpoint lies in the window [x0, x1] × [y0, y1]: index and branch vector
/// (m, from the first particle to the second).
fn bonds_in(beam: &Beam2d, w: [f64; 4]) -> impl Iterator<Item = (usize, [f64; 2])> + '_ {
    let m = &beam.model;
    (0..m.bonds.len()).filter_map(move |k| {
        let (a, b) = (
            m.particles.x[m.bonds.i[k] as usize],
            m.particles.x[m.bonds.j[k] as usize],
        );
        let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        let inside = (w[0]..=w[1]).contains(&c[0]) && (w[2]..=w[3]).contains(&c[1]);
        inside.then_some((k, [b[0] - a[0], b[1] - a[1]]))
    })
}

/// σ_xx (Pa, tension positive) from the normal forces of the intact bonds whose midpoint is in
/// the window, and the number of them.
fn sigma_xx(beam: &Beam2d, t: f64, w: [f64; 4]) -> (f64, usize) {
    let (mut sum, mut n) = (0.0, 0);
    for (k, l) in bonds_in(beam, w) {
        let st = beam.model.bonds.state(k);
        if st.broken != 0.0 {
            continue;
        }
        sum -= st.force_normal * l[0] * l[0] / l[0].hypot(l[1]);
        n += 1;
    }
    (sum / ((w[1] - w[0]) * (w[3] - w[2]) * t), n)
}

/// The affine (Voigt) estimate of the modulus C_xxxx (Pa) of the bonds whose midpoint is in the
/// window: (1/V) Σ (K_n n_x⁴ + K_s n_x² n_y²) |l|².
fn voigt_xxxx(beam: &Beam2d, t: f64, kn: f64, ks: f64, w: [f64; 4]) -> f64 {
    let sum: f64 = bonds_in(beam, w)
        .map(|(_, l)| {
            let l2 = l[0] * l[0] + l[1] * l[1];
            let (nx2, ny2) = (l[0] * l[0] / l2, l[1] * l[1] / l2);
            (kn * nx2 * nx2 + ks * nx2 * ny2) * l2
        })
        .sum();
    sum / ((w[1] - w[0]) * (w[3] - w[2]) * t)
}

/// The bonds whose centre-to-centre segment crosses the vertical line x = `x` (not in the notch):
/// their number and Σ K_n n_x² (N/m) per metre of height, a series-stiffness measure of the line.
fn line_stiffness(beam: &Beam2d, kn: f64, x: f64, y0: f64, h: f64) -> (usize, f64) {
    let m = &beam.model;
    let (mut n, mut sum) = (0, 0.0);
    for k in 0..m.bonds.len() {
        let (i, j) = (m.bonds.i[k] as usize, m.bonds.j[k] as usize);
        let (a, b) = (m.particles.x[i], m.particles.x[j]);
        if (a[0] < x) == (b[0] < x) || a[1].min(b[1]) < y0 {
            continue;
        }
        let l = [b[0] - a[0], b[1] - a[1]];
        n += 1;
        sum += kn * l[0] * l[0] / (l[0] * l[0] + l[1] * l[1]);
    }
    (n, sum / (h - y0))
}

fn main() {
    let mut args = std::env::args().skip(1);
    let r: f64 = args.next().map_or(1e-3, |s| s.parse().expect("R_MEAN_M"));
    let n: u64 = args.next().map_or(4, |s| s.parse().expect("SEEDS"));
    // Optional: the coarse mean radius (m), in place of the study's D/50.
    let coarse: Option<f64> = args.next().map(|s| s.parse().expect("COARSE_MEAN_M"));
    let rows: Vec<String> = (1..=n)
        .collect::<Vec<_>>()
        .par_iter()
        .with_max_len(1)
        .map(|&seed| specimen(seed, r, coarse))
        .collect();
    println!("σ_xx uniform/graded (tension positive, normal forces only, bonds in window)");
    for row in rows {
        println!("{row}");
    }
}

/// The lines of specimen `seed`: its interface gaps (`GAPS`), or its residual stresses and
/// stiffnesses, and with `LOAD` where its fracture energy lies at the peak.
fn specimen(seed: u64, r: f64, coarse: Option<f64>) -> String {
    let common::Pair {
        uniform,
        graded,
        fine: (fine, report),
        graded_packing: (p, graded_report),
    } = common::pair(0.5, r, seed, coarse);
    if std::env::var("GAPS").is_ok() {
        return gaps(seed, &graded, &p);
    }
    let quiet = &mut |_: &str| {};
    let u = bending::assemble(&uniform, fine, report, quiet).expect("uniform");
    let g = bending::assemble(&graded, p, graded_report, quiet);
    let Ok(g) = g else {
        return format!("seed {seed}: graded rejected");
    };
    let mut out = residuals(seed, &graded, &u, &g);
    if std::env::var("LOAD").is_ok() {
        let (mid, d) = (0.5 * graded.length(), graded.specimen.depth_m);
        for (name, scene, beam) in [("uniform", &uniform, u), ("graded", &graded, g)] {
            let f = bending::load(scene, beam, std::time::Instant::now(), quiet).expect("load");
            let m = bending::model_at_peak(&f);
            // Fracture energy at peak by |x − mid| in bins of 0.1 D, and by height.
            let mut by_x = [0.0f64; 23];
            let mut by_y = [0.0f64; 10];
            for k in 0..m.bonds.len() {
                let st = m.bonds.state(k);
                let e = st.dissipated_normal + st.dissipated_shear;
                let (i, j) = (m.bonds.i[k] as usize, m.bonds.j[k] as usize);
                let x = 0.5 * (m.particles.x[i][0] + m.particles.x[j][0]);
                let y = 0.5 * (m.particles.x[i][1] + m.particles.x[j][1]);
                by_x[(((x - mid).abs() / (0.1 * d)) as usize).min(22)] += e;
                if (x - mid).abs() < 0.1 * d {
                    by_y[((y / (0.1 * d)) as usize).min(9)] += e;
                }
            }
            let total: f64 = by_x.iter().sum();
            out += &format!(
                "\n  {name}: K_IC {:.3}, peak {:.1} N, G at peak {:.3e} J; by |x-mid|/0.1D:",
                f.result.kic_mpa_sqrt_m, f.result.peak_load_n, total
            );
            for v in by_x {
                out += &format!(" {:.0}", 100.0 * v / total);
            }
            out += " %; ligament by y/0.1D:";
            for v in by_y {
                out += &format!(" {:.0}", 100.0 * v / total);
            }
        }
    }
    eprintln!("{out}");
    out
}

/// Gaps between near neighbours of the graded packing `p`, by pair class (fine = the band's
/// radii), in units of the smaller radius: how close the interface's near-contacts come.
fn gaps(seed: u64, graded: &BendingScene, p: &Particles) -> String {
    let pk = &graded.packing;
    let split =
        0.5 * (pk.radius_max_m + graded.graded.as_ref().expect("graded").coarse_radius_min_m);
    let mut grid = packing::Grid::new(
        [graded.length(), graded.specimen.depth_m],
        2.0 * graded.radius_max(),
    );
    let edges = [-1.0, 0.0, 1e-3, 1e-2, 3e-2, 0.1, 0.3];
    let mut hist = [[0usize; 6]; 3];
    for (a, b) in packing::contacts(p, &mut grid, 0.3 * pk.radius_max_m) {
        let class = (p.r[a] > split) as usize + (p.r[b] > split) as usize;
        let d = (p.x[b][0] - p.x[a][0]).hypot(p.x[b][1] - p.x[a][1]);
        let gap = (d - p.r[a] - p.r[b]) / p.r[a].min(p.r[b]);
        if let Some(k) = (0..6).find(|&k| gap >= edges[k] && gap < edges[k + 1]) {
            hist[class][k] += 1;
        }
    }
    let mut out = format!("seed {seed} gaps/r_min bins {edges:?}:");
    for (name, h) in ["fine-fine", "fine-coarse", "coarse-coarse"]
        .iter()
        .zip(hist)
    {
        out += &format!(" {name} {h:?}");
    }
    out
}

/// The residual σ_xx and Voigt stiffness in windows of the ligament, the band and the coarse
/// part, and the bonds and normal stiffness across vertical lines, uniform (`u`) against
/// graded (`g`).
fn residuals(seed: u64, graded: &BendingScene, u: &Beam2d, g: &Beam2d) -> String {
    let d = graded.specimen.depth_m;
    let (mid, a, t) = (
        0.5 * graded.length(),
        graded.notch(),
        graded.bond.thickness_m,
    );
    let mut out = format!("seed {seed}:");
    // The ligament in four layers above the notch tip, 0.1 D wide; then the band's
    // outer parts (0.15–0.25 D from mid-span), left and right.
    let mut windows = vec![];
    for q in 0..4 {
        let (y0, y1) = (a + q as f64 * 0.15 * d, a + (q + 1) as f64 * 0.15 * d);
        windows.push((format!("lig{q}"), [mid - 0.05 * d, mid + 0.05 * d, y0, y1]));
    }
    windows.push(("bandL".into(), [mid - 0.25 * d, mid - 0.15 * d, 0.0, d]));
    windows.push(("bandR".into(), [mid + 0.15 * d, mid + 0.25 * d, 0.0, d]));
    windows.push(("coarseL".into(), [mid - 1.0 * d, mid - 0.4 * d, 0.0, d]));
    for (name, w) in windows {
        let (su, nu) = sigma_xx(u, t, w);
        let (sg, ng) = sigma_xx(g, t, w);
        let (kn, ks) = (graded.bond.kn_n_per_m, graded.bond.ks_n_per_m);
        out += &format!(
            " {name} {:+.3}/{:+.3} MPa ({nu}/{ng}) C {:.1}/{:.1} GPa",
            su * 1e-6,
            sg * 1e-6,
            voigt_xxxx(u, t, kn, ks, w) * 1e-9,
            voigt_xxxx(g, t, kn, ks, w) * 1e-9
        );
    }
    out += "\n  lines (x-mid)/D: bonds u/g, ΣK_n n_x²/h u/g (GN/m²):";
    for f in [
        0.1, 0.2, 0.23, 0.24, 0.25, 0.26, 0.27, 0.3, 0.5, 1.0, -0.25, -0.24, -0.26,
    ] {
        let (nu, ku) = line_stiffness(u, graded.bond.kn_n_per_m, mid + f * d, 0.0, d);
        let (ng, kg) = line_stiffness(g, graded.bond.kn_n_per_m, mid + f * d, 0.0, d);
        out += &format!(" [{f}: {nu}/{ng} {:.0}/{:.0}]", ku * 1e-9, kg * 1e-9);
    }
    out
}
