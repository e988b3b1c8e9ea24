//! Does the driver's one-thread speed depend on where its thread's stack lies? The side-by-side
//! layer (10,000 disks, 29,601 bonds) cycled on threads whose stacks start at 16 offsets modulo
//! 4 KiB, in a one-thread rayon pool, and on the main thread: ns per particle-step.
//!
//! ```text
//! cargo run --release --example thread_placement
//! ```
//!
//! A batch loop that inlines the general path and keeps the law's values on the stack runs
//! slower in a rayon worker than on the main thread (by about 1.7×) and varies by a factor of two
//! over the stack offsets. The elastic step runs in a loop with no call in it: the worker and the
//! main thread agree, and most of the spread left over the offsets is the shared machine's noise
//! (slow windows of a second or two).
use dembond_engine::lattice::HexLayer;
use dembond_engine::model::Model;
use dembond_engine::scene::Scene;
use std::time::Instant;

const STEPS: usize = 400;

fn ns_per_particle_step(model: &Model) -> f64 {
    let mut m = model.clone();
    let t = Instant::now();
    for _ in 0..STEPS {
        m.cycle().expect("cycle");
    }
    t.elapsed().as_secs_f64() * 1e9 / (STEPS * m.particles.len()) as f64
}

fn main() {
    // One thread everywhere (the global pool too): the serial bond pass on every thread.
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .expect("global pool");
    let params = Scene::uniaxial_tension().law_params().expect("law");
    let model = HexLayer::default().build(&params).expect("layer");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let mut offsets = vec![];
    for extra in (0..4096).step_by(256) {
        let ns = std::thread::scope(|s| {
            std::thread::Builder::new()
                .stack_size((2 << 20) + extra)
                .spawn_scoped(s, || ns_per_particle_step(&model))
                .expect("thread")
                .join()
                .expect("join")
        });
        offsets.push(ns);
    }
    let in_pool: Vec<f64> = (0..4)
        .map(|_| pool.install(|| ns_per_particle_step(&model)))
        .collect();
    let on_main: Vec<f64> = (0..4).map(|_| ns_per_particle_step(&model)).collect();
    let stats = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, 0f64), |(a, b), &x| (a.min(x), b.max(x)));
        format!(
            "min {lo:.1}, mean {:.1}, max {hi:.1}",
            v.iter().sum::<f64>() / v.len() as f64
        )
    };
    println!("16 stack offsets: {} ns per particle-step", stats(&offsets));
    println!("rayon worker:     {} ns per particle-step", stats(&in_pool));
    println!("main thread:      {} ns per particle-step", stats(&on_main));
}
