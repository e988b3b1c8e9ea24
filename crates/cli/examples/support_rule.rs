//! Which stored beam runs a firmer hinge rule changes: for every `exponential_softening_*` run of
//! a study's `runs/` folder (every run with `--all`), build its beam with the scene's own hinge
//! rule and with `MIN_BONDS`, and compare the support disks chosen. A run whose supports are the
//! same is the same run under either rule (the rule only picks the disks); with `--patch`, its
//! `scene.toml` is rewritten with `hinge_min_bonds = MIN_BONDS` (without `--all`, also that of its
//! `contact_bond_*` twin, which in the size dependency has the same packing), so that
//! `dembond paper ... --reuse-runs` keeps them and runs only the beams that change.
//!
//! ```text
//! cargo run --release --example support_rule -- OUT/runs 3 [--patch] [--all]
//! ```
//!
//! Used to move the size dependency (band 1.0 D, 30 specimens) to the studies' rule
//! of three bonds (`bending::HINGE_MIN_BONDS`) without running its unchanged beams again.
use dembond_engine::bending::{self, BendingScene};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

fn scene_at(dir: &Path) -> BendingScene {
    let text = std::fs::read_to_string(dir.join("scene.toml")).expect("scene.toml reads");
    BendingScene::parse(&text).expect("a three-point-bending scene")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (flags, positional): (Vec<&String>, Vec<&String>) =
        args[1..].iter().partition(|a| a.starts_with("--"));
    let [runs, min_bonds] = positional[..] else {
        eprintln!("usage: support_rule RUNS_DIR MIN_BONDS [--patch] [--all]");
        std::process::exit(2);
    };
    let patch = flags.iter().any(|f| *f == "--patch");
    let all = flags.iter().any(|f| *f == "--all");
    let min_bonds: u32 = min_bonds.parse().expect("MIN_BONDS is a number");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(runs)
        .expect("RUNS_DIR reads")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| all || n.starts_with("exponential_softening_"))
        })
        .collect();
    dirs.sort();
    let rows: Vec<(PathBuf, Vec<usize>, Vec<usize>)> = dirs
        .par_iter()
        .with_max_len(1)
        .map(|dir| {
            let old = scene_at(dir);
            let mut new = old.clone();
            new.specimen.hinge_min_bonds = Some(min_bonds);
            let (p, report) = bending::generate_packing(&old, &mut |_: &str| {});
            let quiet = &mut |_: &str| {};
            let a = bending::assemble(&old, p.clone(), report.clone(), quiet).expect("builds");
            let b = bending::assemble(&new, p, report, quiet).expect("builds");
            (dir.clone(), a.supports, b.supports)
        })
        .collect();
    let mut changed = 0;
    for (dir, old, new) in &rows {
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let same = old == new;
        changed += !same as usize;
        println!(
            "{name:<45} supports {old:?} -> {new:?}: {}",
            if same { "same" } else { "CHANGED" }
        );
        if patch && same {
            let twin =
                dir.with_file_name(name.replacen("exponential_softening", "contact_bond", 1));
            let patched = if all {
                vec![dir.clone()]
            } else {
                vec![dir.clone(), twin]
            };
            for d in patched {
                let mut s = scene_at(&d);
                let beam_of = |s: &BendingScene| (s.packing.clone(), s.graded.clone());
                assert_eq!(
                    beam_of(&s),
                    beam_of(&scene_at(dir)),
                    "{}: same packing",
                    d.display()
                );
                s.specimen.hinge_min_bonds = Some(min_bonds);
                let text = toml::to_string(&s).expect("serializes");
                std::fs::write(d.join("scene.toml"), text).expect("scene.toml writes");
            }
        }
    }
    println!("{changed} of {} beams change their supports", rows.len());
}
