//! How many Newton–Raphson iterations the inversion of Eq. (15) takes in a packing: load a
//! three-point-bending scene (the platen driven as in `bending::load`) and, every `EVERY` steps,
//! replay the step of every damaged bond through the batched ABI entry with each inversion
//! method, from the state before the step and with the increments the bond pass computed. Prints
//! a histogram of the iterations of the softening updates (D_f grew in the step) for each method,
//! and checks that the replay with the scene's own method reproduces the run's states.
//!
//! ```text
//! cargo run --release --example inversion_counts -- SCENE.toml STEPS [EVERY]
//! ```
//!
//! Found (`scenes/three_point_bending.toml` with R̄ = 2 mm, i.e. `radius_min_m` =
//! 1.538462e-3 and `radius_max_m` = 2.461538e-3, 60,000 steps, every 10th): 8,880 softening
//! updates; the paper's start at u_e took 2 to 12 iterations (mean 7.89), the start from the
//! force 1 (25.1 %) or 2 (74.9 %), mean 1.75: in a packing the loading direction turns at every
//! step, so the force of the last step is close to the root but not on it.
use dembond::api::{self, Response};
use dembond::laws::InversionMethod;
use dembond::state::{BondState, STATE_LEN};
use dembond_engine::bending::{self, BendingScene};
use dembond_engine::model::Model;

/// The methods whose inversions are counted.
const METHODS: [InversionMethod; 3] = [
    InversionMethod::Paper,
    InversionMethod::PaperFromForce,
    InversionMethod::LambertW,
];

/// Iteration bins: 0..=14 iterations, then 15 or more.
const BINS: usize = 16;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (path, steps, every) = match &args[..] {
        [_, p, s] => (p, s, "10"),
        [_, p, s, e] => (p, s, e.as_str()),
        _ => {
            eprintln!("usage: inversion_counts SCENE.toml STEPS [EVERY]");
            std::process::exit(2);
        }
    };
    let text = std::fs::read_to_string(path).expect("the scene file reads");
    let scene = BendingScene::parse(&text).expect("a three-point-bending scene");
    let steps: u64 = steps.parse().expect("STEPS is a number");
    let every: u64 = every.parse().expect("EVERY is a number");
    let beam = bending::build(&scene, &mut |s| eprintln!("{s}")).expect("the beam builds");
    let mut m = beam.model;
    let mut tally = Tally::default();
    for _ in 0..steps {
        let v = bending::platen_velocity(&scene, m.dt, m.step + 1);
        for &q in &beam.platen {
            m.particles.v[q][1] = v;
        }
        let sample = (m.step + 1).is_multiple_of(every);
        let before = if sample {
            Some(m.bonds.states.clone())
        } else {
            None
        };
        m.cycle().expect("a stable cycle");
        if let Some(before) = before {
            tally.replay(&m, &before);
        }
    }
    tally.print(steps, every);
}

/// The iterations of the replayed softening updates, per method and bin, and their fallbacks.
struct Tally {
    counts: Vec<[u64; BINS]>,
    fallbacks: Vec<u64>,
    /// Damaged-bond updates replayed, and those of them that softened (D_f grew).
    replayed: u64,
    softening: u64,
}

impl Default for Tally {
    fn default() -> Self {
        Tally {
            counts: vec![[0u64; BINS]; METHODS.len()],
            fallbacks: vec![0u64; METHODS.len()],
            replayed: 0,
            softening: 0,
        }
    }
}

impl Tally {
    /// Replay the last cycle of `m` on its damaged, unbroken bonds (their states `before` it)
    /// with each method, and count the iterations of the updates that softened.
    fn replay(&mut self, m: &Model, before: &[[f64; STATE_LEN]]) {
        let picked: Vec<usize> = (0..before.len())
            .filter(|&k| {
                let st = BondState::from_slice(&before[k]);
                st.damage > 0.0 && !st.is_broken()
            })
            .collect();
        if picked.is_empty() {
            return;
        }
        let (du_n, du_s) = m.bonds.last_increments();
        let dn: Vec<f64> = picked.iter().map(|&k| du_n[k]).collect();
        let ds: Vec<f64> = picked.iter().map(|&k| du_s[k]).collect();
        let grew: Vec<bool> = picked
            .iter()
            .map(|&k| {
                BondState::from_slice(&m.bonds.states[k]).damage
                    > BondState::from_slice(&before[k]).damage
            })
            .collect();
        self.replayed += picked.len() as u64;
        self.softening += grew.iter().filter(|g| **g).count() as u64;
        for (mi, method) in METHODS.iter().enumerate() {
            let mut params = m.bonds.params;
            params.inversion = *method as u32;
            let mut states: Vec<_> = picked.iter().map(|&k| before[k]).collect();
            let mut out = vec![Response::default(); picked.len()];
            api::update_batch::<1>(&params, &mut states, &dn, &ds, Some(&mut out))
                .expect("the replay updates");
            if params == m.bonds.params {
                for (s, &k) in states.iter().zip(&picked) {
                    assert_eq!(s, &m.bonds.states[k], "the replay reproduces the run");
                }
            }
            for (r, g) in out.iter().zip(&grew) {
                if *g {
                    self.counts[mi][(r.newton_iterations as usize).min(BINS - 1)] += 1;
                    self.fallbacks[mi] += r.newton_fallback as u64;
                }
            }
        }
    }

    /// The table: each method's share of the softening updates per iteration count.
    fn print(&self, steps: u64, every: u64) {
        println!(
            "{steps} steps, every {every}th replayed: {} damaged-bond updates, {} of them \
             softening (D_f grew)",
            self.replayed, self.softening
        );
        println!("iterations of the softening updates, share (%) for each method:");
        print!("{:<26}", "method");
        for b in 0..BINS {
            print!(
                " {:>5}",
                if b + 1 == BINS {
                    format!("{b}+")
                } else {
                    b.to_string()
                }
            );
        }
        println!(" {:>6} {:>9}", "mean", "fallback");
        for (mi, method) in METHODS.iter().enumerate() {
            let total: u64 = self.counts[mi].iter().sum();
            let mean = self.counts[mi]
                .iter()
                .enumerate()
                .map(|(b, c)| b as f64 * *c as f64)
                .sum::<f64>()
                / total.max(1) as f64;
            print!("{:<26}", method.key());
            for c in self.counts[mi] {
                print!(" {:>5.1}", 100.0 * c as f64 / total.max(1) as f64);
            }
            println!(" {mean:>6.2} {:>9}", self.fallbacks[mi]);
        }
    }
}
