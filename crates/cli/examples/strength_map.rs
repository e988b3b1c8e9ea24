//! The calibration's Brazilian f_t and compressive σ_c (50 mm disk, 50 × 100 mm prism,
//! R̄ = 0.5 mm, exponential law, Table 3 stiffnesses) for σ_t and σ_s of Table 3 (6 and 12 MPa)
//! times separate factors, `T:S` per argument:
//!
//! ```text
//! cargo run --release --example strength_map -- 1.43:1.43 1.43:1 1:1.43
//! ```
//!
//! What a two-target calibration (f_t and σ_c of Table 2) would have to move; see
//! docs/results.md, "Strengths calibrated to f_t and σ_c".
use dembond::laws::LawKind;
use dembond_engine::calibration as cal;
use rayon::prelude::*;

fn main() {
    let factors: Vec<(f64, f64)> = std::env::args()
        .skip(1)
        .map(|a| {
            let (t, s) = a.split_once(':').expect("T:S");
            (t.parse().expect("a factor"), s.parse().expect("a factor"))
        })
        .collect();
    let runs: Vec<(f64, f64, usize)> = factors
        .iter()
        .flat_map(|&(t, s)| [(t, s, 0), (t, s, 1)])
        .collect();
    let out: Vec<f64> = runs
        .par_iter()
        .with_max_len(1)
        .map(|&(t, s, test)| {
            let micro = [t * 6e6, s * 12e6, 61.0];
            let spec = dembond_cli::paper::table2_specs(
                LawKind::ExponentialSoftening,
                micro,
                0.05,
                0.5e-3,
            )
            .remove(test);
            cal::run(&spec).expect("runs").strength_pa * 1e-6
        })
        .collect();
    for (k, (t, s)) in factors.iter().enumerate() {
        println!(
            "sigma_t x{t}, sigma_s x{s}: sigma_c {:.2} MPa, f_t {:.2} MPa (Table 2: 15.41, 3.44)",
            out[2 * k],
            out[2 * k + 1]
        );
    }
}
