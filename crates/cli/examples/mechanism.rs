//! Where a beam moves as a mechanism: load a three-point-bending scene for a number of steps
//! (the platen driven by `bending::platen_velocity`, as in `bending::load`), then print the mean motion, the supports' and the
//! platen's disks, the fastest disks relative to the mean motion with their bond counts, and the
//! kinetic energy per D/2 of length.
//!
//! ```text
//! cargo run --release --example mechanism -- SCENE.toml STEPS
//! ```
//!
//! Found: the size dependency's R̄ = 0.5 mm graded beam of seed 24 (band 1.0 D,
//! hinged), at 75,000 steps: its left support disk, held by two bonds, had rolled 0.97 mm sideways
//! (196 rad/s) with its neighbours (two or three bonds each), the beam's left end dropping at
//! 0.12 m/s; no bond had softened or broken. `bending::mechanism` now rejects such a run.
use dembond_engine::bending::{self, BendingScene};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, path, steps] = &args[..] else {
        eprintln!("usage: mechanism SCENE.toml STEPS");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(path).expect("the scene file reads");
    let scene = BendingScene::parse(&text).expect("a three-point-bending scene");
    let steps: u64 = steps.parse().expect("STEPS is a number");
    let beam = bending::build(&scene, &mut |s| eprintln!("{s}")).expect("the beam builds");
    let mut m = beam.model.clone();
    let x0 = m.particles.x.clone();
    for _ in 0..steps {
        let v = bending::platen_velocity(&scene, m.dt, m.step + 1);
        for &q in &beam.platen {
            m.particles.v[q][1] = v;
        }
        m.cycle().expect("a stable cycle");
    }
    let p = &m.particles;
    let n = p.len();
    let mut mean_u = [0.0; 2];
    let mut mean_v = [0.0; 2];
    for ((x, x0), v) in p.x.iter().zip(&x0).zip(&p.v) {
        for d in 0..2 {
            mean_u[d] += (x[d] - x0[d]) / n as f64;
            mean_v[d] += v[d] / n as f64;
        }
    }
    println!("mean displacement {mean_u:?} m, mean velocity {mean_v:?} m/s");
    let mut bc = vec![0; n];
    for (&i, &j) in m.bonds.i.iter().zip(&m.bonds.j) {
        bc[i as usize] += 1;
        bc[j as usize] += 1;
    }
    for &q in beam.supports.iter().chain(&beam.platen) {
        println!(
            "fixed {q}: x {:?} u {:?} v {:?} w {} bonds {}",
            p.x[q],
            [p.x[q][0] - x0[q][0], p.x[q][1] - x0[q][1]],
            p.v[q],
            p.omega[q],
            bc[q]
        );
    }
    let mut idx: Vec<usize> = (0..n).collect();
    let speed =
        |q: usize| ((p.v[q][0] - mean_v[0]).powi(2) + (p.v[q][1] - mean_v[1]).powi(2)).sqrt();
    idx.sort_by(|&a, &b| speed(b).total_cmp(&speed(a)));
    for &q in idx.iter().take(15) {
        println!(
            "fast {q}: x {:?} r {:.2e} v {:?} u {:?} bonds {}",
            p.x[q],
            p.r[q],
            p.v[q],
            [p.x[q][0] - x0[q][0], p.x[q][1] - x0[q][1]],
            bc[q]
        );
    }
    // Kinetic energy by region (x bins of D/2).
    let d = scene.specimen.depth_m;
    let mut ke = vec![0.0; 10];
    for q in 0..n {
        let b = ((p.x[q][0] / (0.5 * d)) as usize).min(9);
        ke[b] += 0.5 * p.mass[q] * (p.v[q][0].powi(2) + p.v[q][1].powi(2));
    }
    println!("kinetic energy per D/2 bin: {ke:?}");
    let t = m.bond_totals();
    println!("broken {} softened {}", t.broken, t.softened);
}
