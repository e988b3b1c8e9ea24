//! Driver throughput on the paper's tension specimen: particle-steps and bond updates per second,
//! one thread and two. Run with `cargo bench --bench driver [-- SCENE.toml]` (prints figures; no
//! assertions). Without a scene it uses the embedded paper scene.

use dembond::driver::scene::Scene;
use dembond::driver::tension;
use std::time::Instant;

fn main() {
    let scene = match std::env::args().skip(1).find(|a| a.ends_with(".toml")) {
        Some(path) => {
            Scene::parse(&std::fs::read_to_string(&path).expect("scene file")).expect("scene")
        }
        None => Scene::uniaxial_tension(),
    };
    let mut quiet = |_: &str| {};
    let specimen = tension::build(&scene, &mut quiet).expect("specimen");
    let steps = 5000;
    println!(
        "tension specimen: {} particles, {} bonds, {} steps per measurement",
        specimen.model.particles.len(),
        specimen.model.bonds.len(),
        steps
    );
    println!(
        "{:<34} {:>10} {:>18} {:>18}",
        "configuration", "wall (s)", "particle-steps/s", "bond updates/s"
    );
    for (label, threads, force_parallel) in [
        ("1 thread", 1, false),
        ("2 threads, parallel bond pass", 2, true),
        ("2 threads, default (auto)", 2, false),
    ] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        let mut model = specimen.model.clone();
        if force_parallel {
            model.parallel_min_bonds = 0;
        }
        let wall = pool.install(|| {
            let t = Instant::now();
            for _ in 0..steps {
                model.cycle().expect("cycle");
            }
            t.elapsed().as_secs_f64()
        });
        let ps = (model.particles.len() * steps) as f64 / wall;
        let bs = (model.bonds.len() * steps) as f64 / wall;
        println!("{label:<34} {wall:>10.3} {ps:>18.4e} {bs:>18.4e}");
    }
}
