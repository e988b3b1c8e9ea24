//! E and ν of the calibration's compression specimen (50 × 100 mm, R̄ = 0.5 mm, exponential law,
//! Table 3 strengths) for several K_s/K_n, each optionally with K_n times a factor, on one
//! packing (generated with Table 3's K_n):
//!
//! ```text
//! cargo run --release --example stiffness_ratio -- 0.714 0.962 0.962:0.95 1.1
//! ```
//!
//! Measured: K_s/K_n 0.714 (Table 3) E 15.10 GPa, ν 0.202;
//! 0.962: 16.15 GPa, 0.148 (K_n × 0.95: 15.35 GPa, 0.148); 1.1: 16.61 GPa, 0.125. The trend behind
//! `--calibrate-stiffness` (ν set by the ratio, E proportional to K_n).
use dembond::laws::LawKind;
use dembond_engine::calibration as cal;
use rayon::prelude::*;

fn main() {
    let ratios: Vec<(f64, f64)> = std::env::args()
        .skip(1)
        .map(|a| {
            let (q, f) = a.split_once(':').unwrap_or((&a, "1"));
            (q.parse().expect("a ratio"), f.parse().expect("a factor"))
        })
        .collect();
    let out: Vec<String> = ratios
        .par_iter()
        .with_max_len(1)
        .map(|&(q, f)| {
            let mut specs =
                dembond_cli::paper::table2_specs(LawKind::ExponentialSoftening, [6e6, 12e6, 61.0], 0.05, 0.5e-3);
            let mut s = specs.remove(0);
            s.packing.generation_stiffness_n_per_m = Some(s.bond.kn_n_per_m);
            s.bond.kn_n_per_m *= f;
            s.bond.ks_n_per_m = q * s.bond.kn_n_per_m;
            let o = cal::run(&s).expect("runs");
            format!(
                "ks/kn {q:.3} kn x{f}: E {:.2} GPa, nu {:.3}, sigma_c {:.2} MPa, {} particles, {:.0} s",
                o.youngs_modulus_pa.unwrap_or(f64::NAN) * 1e-9,
                o.poisson_ratio.unwrap_or(f64::NAN),
                o.strength_pa * 1e-6,
                o.n_particles,
                o.wall_s
            )
        })
        .collect();
    out.iter().for_each(|l| println!("{l}"));
}
