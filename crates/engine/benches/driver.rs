//! Driver throughput: particle-steps and bond updates per second, one thread and two. Prints
//! figures; no assertions.
//!
//! ```text
//! cargo bench --bench driver                 # the side-by-side scene, then the tension specimen
//! cargo bench --bench driver -- SCENE.toml   # a tension scene file instead of the paper's
//! ```
//!
//! - The side-by-side scene ([`dembond_engine::lattice`]): 10,000 disks in a hexagonal layer,
//!   29,601 bonds (the paper's exponential law with the tension scene's parameters), pulled in
//!   tension for 2,000 steps, to about twice the bonds' crack-onset strain (a third of them
//!   soften): the scene the YADE and LAMMPS speed scripts under `hosts/` run. Twice: with the
//!   paper's Newton–Raphson started at u_e (the default) and started from the force.
//! - The paper's tension specimen (section 3.2), 5,000 steps.

use dembond::laws::InversionMethod;
use dembond_engine::lattice::HexLayer;
use dembond_engine::model::{BondTotals, Model};
use dembond_engine::scene::Scene;
use dembond_engine::tension;
use std::time::Instant;

/// Time `steps` cycles of `model` for each thread configuration; prints one row each.
fn measure(name: &str, model: &Model, steps: usize) {
    println!(
        "{name}: {} particles, {} bonds, {steps} steps per measurement (best of 3)",
        model.particles.len(),
        model.bonds.len(),
    );
    println!(
        "{:<34} {:>10} {:>18} {:>18}",
        "configuration", "wall (s)", "particle-steps/s", "bond updates/s"
    );
    let mut end = BondTotals::default();
    for (label, threads, force_parallel) in [
        ("1 thread", 1, false),
        ("2 threads, parallel bond pass", 2, true),
        ("2 threads, default (auto)", 2, false),
    ]
    .into_iter()
    // DEMBOND_BENCH_THREADS=1 keeps the one-thread row (for profilers).
    .filter(|(_, threads, _)| {
        std::env::var("DEMBOND_BENCH_THREADS")
            .ok()
            .and_then(|s| s.parse::<usize>().ok())
            .is_none_or(|t| t == *threads)
    }) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let mut m = model.clone();
            if force_parallel {
                m.parallel_min_bonds = 0;
            }
            let wall = pool.install(|| {
                let t = Instant::now();
                for _ in 0..steps {
                    m.cycle().expect("cycle");
                }
                t.elapsed().as_secs_f64()
            });
            best = best.min(wall);
            end = m.bond_totals();
        }
        let ps = (model.particles.len() * steps) as f64 / best;
        let bs = (model.bonds.len() * steps) as f64 / best;
        println!("{label:<34} {best:>10.3} {ps:>18.4e} {bs:>18.4e}");
    }
    println!(
        "after the {steps} steps: {} bonds softened, {} broken",
        end.softened, end.broken
    );
}

fn main() {
    // DEMBOND_BENCH_STEPS=N overrides the step counts (for profilers).
    let steps = |default: usize| {
        std::env::var("DEMBOND_BENCH_STEPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let only_layer = std::env::var("DEMBOND_BENCH_LAYER_ONLY").is_ok();
    let scene = match std::env::args().skip(1).find(|a| a.ends_with(".toml")) {
        Some(path) => {
            Scene::parse(&std::fs::read_to_string(&path).expect("scene file")).expect("scene")
        }
        None => Scene::uniaxial_tension(),
    };
    let params = scene.law_params().expect("law");
    // The layer twice: the paper's start of the inversion (the default) and the start from the
    // force (InversionMethod::PaperFromForce).
    for (k, (method, start)) in [
        (
            InversionMethod::Paper,
            "the paper's Newton-Raphson from u_e",
        ),
        (
            InversionMethod::PaperFromForce,
            "the Newton-Raphson from the force",
        ),
    ]
    .into_iter()
    // DEMBOND_BENCH_START=paper|force keeps one of them (for profilers).
    .filter(
        |(method, _)| match std::env::var("DEMBOND_BENCH_START").as_deref() {
            Ok("paper") => *method == InversionMethod::Paper,
            Ok("force") => *method == InversionMethod::PaperFromForce,
            _ => true,
        },
    )
    .enumerate()
    {
        let mut p = params;
        p.inversion = method as u32;
        let layer = HexLayer::default().build(&p).expect("layer");
        if k > 0 {
            println!();
        }
        measure(
            &format!("side-by-side hexagonal layer, {start}"),
            &layer,
            steps(2000),
        );
    }
    if only_layer {
        return;
    }
    println!();
    let mut quiet = |_: &str| {};
    let specimen = tension::build(&scene, &mut quiet).expect("specimen");
    measure("tension specimen", &specimen.model, steps(5000));
}
