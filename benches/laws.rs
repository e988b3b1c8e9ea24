//! Cost of one bond update, and of the inversion of Eq. (15). Prints figures; no assertions.
//!
//! ```text
//! cargo bench --bench laws              # full: 1e5 and 1e6 bonds
//! cargo bench --bench laws -- --quick   # 1e4 and 1e5 bonds, fewer repetitions
//! DEMBOND_BENCH_FILTER="exponential_softening/paper_newton elastic api::update_batch" cargo bench --bench laws
//! DEMBOND_BENCH_FILTER="memory floor" cargo bench --bench laws
//! ```
//!
//! Part 1, ns per update for each law and each state (elastic; softening, i.e. loading on the
//! softening branch so that every update inverts Eq. (15), in a fixed direction, where the force
//! of the last step gives the root at once; softening-turning, the same with the direction
//! turning a little at every step, as in a packing, where it gives a close start; mixed, one bond
//! in three softening-turning among elastic ones at random, the mix of the driver's like-for-like
//! layer, where the batch goes in and out of line between runs of each; softened-unloaded, a
//! damaged bond inside its current surface; broken and open;
//! compression-shear on the Mohr–Coulomb branch), through four entries: the batched Rust entry (`api::update_batch`),
//! the batched C entry (`dembond_bond_update_batch_2d`), the single-bond C entry
//! (`dembond_bond_update_2d`, which validates the parameters at every call) and the single-bond
//! Rust entry with a pre-validated law (`api::update_validated`). A batched update reads and
//! writes the 144-byte state and reads 16 bytes of increments: 304 bytes of traffic per bond,
//! from which the implied bandwidth follows. One thread; the best of three timings.
//!
//! After part 1, the memory floor: the same traffic as a batched elastic update (the 144-byte
//! block and 16 bytes of increments read, the block's first cache line written back, the blocks
//! prefetched 16 ahead as the batch does) with no law, the least an update can cost where the
//! states do not fit in the caches.
//!
//! Part 2, the inversion of Eq. (15) alone: ns per call and the error in κ of each method
//! (the paper's Newton–Raphson at several tolerances, from u_e and from the closed-form estimate;
//! the log-form Newton; the Lambert-W closed form), against the exact inverse of the stored D_f.

use dembond::api::{self, LawParams};
use dembond::ffi;
use dembond::laws::curve::SofteningCurve;
use dembond::laws::exponential_softening::{lambert_w0_of_exp, ExponentialCurve};
use dembond::laws::{InversionMethod, Law, LawKind, Newton};
use dembond::state::{BondState, STATE_LEN};
use std::hint::black_box;
use std::time::Instant;

/// The paper's section 3.1 bond: K_n, K_s (N/m), S_n = S_s (N), μ, g_f (N/m), R (m), t = 1 m.
fn params(law: LawKind) -> LawParams {
    LawParams::new(law, 33e9, 16.5e9, 35e3, 35e3, 0.5, 25.0)
}

/// A law with its inversion method (only the exponential law has a choice).
#[derive(Clone, Copy)]
struct Variant(LawKind, InversionMethod);

impl Variant {
    fn params(self) -> LawParams {
        let mut p = params(self.0);
        p.inversion = self.1 as u32;
        p
    }

    fn name(self) -> String {
        if self.0 == LawKind::ExponentialSoftening {
            format!("{}/{}", self.0.key(), self.1.key())
        } else {
            self.0.key().to_string()
        }
    }
}

const RADIUS: f64 = 5e-3;

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Elastic,
    Softening,
    /// Softening while the loading direction turns a little at every update, as in a packing:
    /// the increments are 10° off the direction in which the bond was brought to softening.
    SofteningTurning,
    /// One bond in three softening-turning, the others elastic, at random: the mix of the
    /// like-for-like layer of the driver bench (a third of its bonds soften), where runs of
    /// elastic bonds and softening ones alternate.
    Mixed,
    /// Brought onto the softening branch, then unloaded a fifth of u_e: damaged, inside its
    /// current surface, ± a small opening (a bond behind a crack tip in a packing).
    Unloaded,
    Broken,
    CompressionShear,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Elastic => "elastic",
            Kind::Softening => "softening",
            Kind::SofteningTurning => "softening-turning",
            Kind::Mixed => "mixed-1/3-softening",
            Kind::Unloaded => "softened-unloaded",
            Kind::Broken => "broken",
            Kind::CompressionShear => "compression-shear",
        }
    }
}

/// Deterministic numbers in [0, 1) (a 64-bit LCG), so that bonds differ a little.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Bonds in the state `kind`, and the increments of one repetition (`sign` alternates them where
/// the state must not drift). None where the law has no such state (a contact bond does not soften).
struct Batch {
    states: Vec<[f64; STATE_LEN]>,
    du_n: Vec<f64>,
    du_s: Vec<f64>,
    alternate: bool,
}

fn prepare(law: LawKind, kind: Kind, n: usize) -> Option<Batch> {
    if matches!(
        kind,
        Kind::Softening | Kind::SofteningTurning | Kind::Mixed | Kind::Unloaded
    ) && law == LawKind::ContactBond
    {
        return None;
    }
    if kind == Kind::Mixed {
        return mixed(law, n);
    }
    let p = params(law);
    let checked = p.validate().expect("valid parameters");
    let geometry = api::Geometry::disk_2d(RADIUS, RADIUS, 1.0);
    let fresh = api::create(&p, &geometry).expect("bond");
    // One prepared bond per distinct angle (64 of them), copied: preparing 1e6 bonds one by one
    // along their own paths would take longer than the measurement.
    let templates: Vec<Template> = (0..64)
        .map(|a| {
            let alpha = (a as f64 / 64.0) * 50f64.to_radians(); // tension directions 0–50°
            let t = template(&checked, kind, alpha, fresh);
            assert!(
                reached(law, kind, BondState::from_slice(&t.0)),
                "{} {}: state not reached",
                law.key(),
                kind.name()
            );
            t
        })
        .collect();
    let mut rng = Lcg(7);
    let mut batch = Batch {
        states: Vec::with_capacity(n),
        du_n: Vec::with_capacity(n),
        du_s: Vec::with_capacity(n),
        alternate: true,
    };
    for _ in 0..n {
        let (st, dn, ds, alternate) = templates[(rng.next() * 64.0) as usize];
        batch.states.push(st);
        batch.du_n.push(dn);
        batch.du_s.push(ds);
        batch.alternate &= alternate;
    }
    Some(batch)
}

/// A third of the bonds from the softening-turning batch, the rest from the elastic one.
fn mixed(law: LawKind, n: usize) -> Option<Batch> {
    let (elastic, softening) = (
        prepare(law, Kind::Elastic, n)?,
        prepare(law, Kind::SofteningTurning, n)?,
    );
    let mut rng = Lcg(11);
    let mut mixed = elastic;
    for i in 0..n {
        if rng.next() < 1.0 / 3.0 {
            mixed.states[i] = softening.states[i];
            mixed.du_n[i] = softening.du_n[i];
            mixed.du_s[i] = softening.du_s[i];
        }
    }
    // The elastic bonds load on without alternating: 1e-4 u_e per repetition from half the
    // elastic limit stays elastic over every repetition of a timing.
    mixed.alternate = false;
    Some(mixed)
}

/// A prepared bond, its increments (m) and whether they alternate.
type Template = ([f64; STATE_LEN], f64, f64, bool);

/// The bond `fresh` of law `law` brought along the direction `alpha` (rad) into the state
/// `kind`, and the increments of one repetition there.
fn template(law: &Law, kind: Kind, alpha: f64, fresh: [f64; STATE_LEN]) -> Template {
    let u_e = 35e3 / 33e9;
    let (c, s) = (alpha.cos(), alpha.sin());
    let mut st = fresh;
    let go = |st: &mut [f64; STATE_LEN], dn: f64, ds: f64, steps: usize| {
        for _ in 0..steps {
            let d = [ds / steps as f64, 0.0, 0.0];
            api::update_validated(law, st, dn / steps as f64, d).expect("prepare");
        }
    };
    let (dn, ds, alternate) = match kind {
        // Half the elastic limit, then ± a small opening.
        Kind::Elastic => {
            go(&mut st, -0.5 * u_e * c, 0.5 * u_e * s, 1);
            (-1e-4 * u_e * c, 1e-4 * u_e * s, true)
        }
        // Into the softening branch (κ ≈ u_e + a fraction of the decay length), then keep opening.
        Kind::Softening => {
            go(&mut st, -3.0 * u_e * c, 3.0 * u_e * s, 300);
            (-1e-5 * u_e * c, 1e-5 * u_e * s, false)
        }
        Kind::Mixed => unreachable!("made from the elastic and softening-turning batches"),
        Kind::SofteningTurning => {
            go(&mut st, -3.0 * u_e * c, 3.0 * u_e * s, 300);
            let turned = alpha + 10f64.to_radians();
            (-1e-5 * u_e * turned.cos(), 1e-5 * u_e * turned.sin(), false)
        }
        Kind::Unloaded => {
            go(&mut st, -3.0 * u_e * c, 3.0 * u_e * s, 300);
            go(&mut st, 0.2 * u_e * c, -0.2 * u_e * s, 20);
            (-1e-4 * u_e * c, 1e-4 * u_e * s, true)
        }
        // Far past failure, then ± a small opening (no contact).
        Kind::Broken => {
            go(&mut st, -400.0 * u_e * c, 400.0 * u_e * s, 4000);
            (-1e-4 * u_e * c, 1e-4 * u_e * s, true)
        }
        // Compressed to half the tensile strength, sheared onto the Mohr–Coulomb branch (the
        // contact bond to half its shear cap), then keep shearing.
        Kind::CompressionShear => {
            go(&mut st, 0.5 * u_e, 0.0, 1);
            if law.kind == LawKind::ContactBond {
                go(&mut st, 0.0, 0.5 * u_e * (1.0 + 0.25), 1);
                (0.0, 1e-4 * u_e, true)
            } else {
                go(&mut st, 0.0, 4.0 * u_e * 2.0, 400);
                (0.0, 1e-5 * u_e, false)
            }
        }
    };
    (st, dn, ds, alternate)
}

/// Whether a prepared bond is in the state `kind` asks for.
fn reached(law: LawKind, kind: Kind, b: &BondState) -> bool {
    match kind {
        Kind::Elastic => b.damage == 0.0 && !b.is_broken(),
        Kind::Softening | Kind::SofteningTurning | Kind::Unloaded | Kind::CompressionShear
            if law != LawKind::ContactBond =>
        {
            b.damage > 0.0 && !b.is_broken()
        }
        Kind::CompressionShear => b.damage == 0.0 && !b.is_broken(),
        Kind::Broken => b.is_broken(),
        Kind::Softening | Kind::SofteningTurning | Kind::Mixed | Kind::Unloaded => false,
    }
}

#[derive(Clone, Copy)]
enum Entry {
    RustBatch,
    CBatch,
    CSingle,
    RustSingle,
}

impl Entry {
    fn name(self) -> &'static str {
        match self {
            Entry::RustBatch => "api::update_batch",
            Entry::CBatch => "dembond_bond_update_batch_2d",
            Entry::CSingle => "dembond_bond_update_2d",
            Entry::RustSingle => "api::update_validated",
        }
    }
}

/// ns per update: `reps` passes over the batch, the best of three.
fn time(variant: Variant, batch: &Batch, entry: Entry, reps: usize) -> f64 {
    let p = variant.params();
    let checked = p.validate().unwrap();
    let neg_n: Vec<f64> = batch.du_n.iter().map(|d| -d).collect();
    let neg_s: Vec<f64> = batch.du_s.iter().map(|d| -d).collect();
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let mut states = batch.states.clone();
        let t = Instant::now();
        for r in 0..reps {
            let (dn, ds) = if batch.alternate && r % 2 == 1 {
                (&neg_n, &neg_s)
            } else {
                (&batch.du_n, &batch.du_s)
            };
            match entry {
                Entry::RustBatch => {
                    api::update_batch::<1>(&p, &mut states, dn, ds, None).expect("update")
                }
                Entry::CBatch => {
                    let status = ffi::dembond_bond_update_batch_2d(
                        &p,
                        states.len(),
                        states.as_mut_ptr() as *mut f64,
                        dn.as_ptr(),
                        ds.as_ptr(),
                        std::ptr::null_mut(),
                        std::ptr::null_mut(),
                    );
                    assert_eq!(status, api::Status::Ok);
                }
                Entry::CSingle => {
                    for (k, st) in states.iter_mut().enumerate() {
                        let status = ffi::dembond_bond_update_2d(
                            &p,
                            st.as_mut_ptr(),
                            dn[k],
                            ds[k],
                            std::ptr::null_mut(),
                        );
                        debug_assert_eq!(status, api::Status::Ok);
                    }
                }
                Entry::RustSingle => {
                    for (k, st) in states.iter_mut().enumerate() {
                        let _ = black_box(api::update_validated(
                            &checked,
                            st,
                            dn[k],
                            [ds[k], 0.0, 0.0],
                        ));
                    }
                }
            }
        }
        let wall = t.elapsed().as_secs_f64();
        black_box(&states);
        best = best.min(wall);
    }
    best * 1e9 / (reps * batch.states.len()) as f64
}

/// Bytes a batched update moves per bond: the state block read and written, two increments read.
const TRAFFIC: usize = 2 * STATE_LEN * 8 + 16;

fn part1(sizes: &[usize], reps_for: impl Fn(usize) -> usize) {
    // DEMBOND_BENCH_FILTER="exponential_softening elastic" keeps the rows whose label contains it.
    let filter = std::env::var("DEMBOND_BENCH_FILTER").ok();
    println!("## ns per bond update (one thread, best of 3)");
    println!(
        "state block {} B, increments 16 B: a batched update moves {TRAFFIC} B (state read and \
         written)",
        STATE_LEN * 8
    );
    println!(
        "{:<48} {:<18} {:>9} {:<30} {:>9} {:>9}",
        "law/inversion", "state", "bonds", "entry", "ns", "GB/s"
    );
    let variants = [
        Variant(LawKind::ContactBond, InversionMethod::Paper),
        Variant(LawKind::LinearSoftening, InversionMethod::Paper),
        Variant(LawKind::ExponentialSoftening, InversionMethod::Paper),
        Variant(
            LawKind::ExponentialSoftening,
            InversionMethod::PaperFromForce,
        ),
        Variant(LawKind::ExponentialSoftening, InversionMethod::LambertW),
    ];
    for variant in variants {
        let law = variant.0;
        for kind in [
            Kind::Elastic,
            Kind::Softening,
            Kind::SofteningTurning,
            Kind::Mixed,
            Kind::Unloaded,
            Kind::Broken,
            Kind::CompressionShear,
        ] {
            for &n in sizes {
                if variant.1 != InversionMethod::Paper
                    && !matches!(
                        kind,
                        Kind::Softening
                            | Kind::SofteningTurning
                            | Kind::Mixed
                            | Kind::Unloaded
                            | Kind::CompressionShear
                    )
                {
                    continue; // the inversion only runs on damaged bonds
                }
                let entries: &[Entry] = if n == sizes[0] {
                    &[
                        Entry::RustBatch,
                        Entry::CBatch,
                        Entry::CSingle,
                        Entry::RustSingle,
                    ]
                } else {
                    &[Entry::RustBatch, Entry::CBatch]
                };
                let label = |e: Entry| format!("{} {} {}", variant.name(), kind.name(), e.name());
                let wanted = |e: &&Entry| {
                    filter
                        .as_ref()
                        .is_none_or(|f| label(**e).contains(f.as_str()))
                };
                if !entries.iter().any(|e| wanted(&e)) {
                    continue; // preparing the bonds costs more than a filtered-out row
                }
                let Some(batch) = prepare(law, kind, n) else {
                    println!(
                        "{:<48} {:<18} {:>9} n/a (the law does not soften)",
                        variant.name(),
                        kind.name(),
                        n
                    );
                    continue;
                };
                for &e in entries.iter().filter(wanted) {
                    let ns = time(variant, &batch, e, reps_for(n));
                    println!(
                        "{:<48} {:<18} {:>9} {:<30} {:>9.2} {:>9.2}",
                        variant.name(),
                        kind.name(),
                        n,
                        e.name(),
                        ns,
                        TRAFFIC as f64 / ns
                    );
                }
            }
        }
    }
}

/// The exact inverse of the stored D_f: Newton on the log form polished from the true κ.
fn reference(curve: &ExponentialCurve, damage: f64, kappa_true: f64) -> f64 {
    let c = curve.u_e / curve.delta;
    let t = c + c.ln() - (-damage).ln_1p();
    let mut y = kappa_true / curve.delta;
    for _ in 0..8 {
        y -= (y + y.ln() - t) / (1.0 + 1.0 / y);
    }
    debug_assert!((y - lambert_w0_of_exp(t)).abs() <= 1e-12 * y);
    y * curve.delta
}

fn part2(calls: usize) {
    println!();
    println!("## Inversion of Eq. (15): ns per call and relative error in kappa");
    println!("curve: section 3.1, alpha = 0 (S = 35 kN, K = 33 GN/m, A g_f = 0.25 J)");
    let curve = ExponentialCurve::new(35e3, 33e9, 2.0 * RADIUS * 25.0);
    // Damage values spread over the softening branch, x = (kappa - u_e)/delta up to 13.8, where
    // the bond breaks (S_sof = 1e-6 S).
    let xs: Vec<f64> = (0..calls)
        .map(|k| 13.8 * ((k as f64 + 0.5) / calls as f64).powi(2))
        .collect();
    let truth: Vec<f64> = xs.iter().map(|x| curve.u_e + x * curve.delta).collect();
    let damages: Vec<f64> = truth.iter().map(|k| curve.damage(*k)).collect();
    let refs: Vec<f64> = damages
        .iter()
        .zip(&truth)
        .map(|(d, k)| reference(&curve, *d, *k))
        .collect();
    // Starts for the paper's iteration from the force: the kappa the stored force implies is
    // exact while the bond keeps softening in one direction; after the direction turned, or on
    // unloading, it is off (here: 1 % above and 10 % below).
    let hints = [
        truth.clone(),
        truth.iter().map(|k| 1.01 * k).collect(),
        truth.iter().map(|k| 0.9 * k).collect(),
        vec![0.0; calls],
    ];
    println!(
        "{:<44} {:>8} {:>12} {:>12} {:>10} {:>9}",
        "method", "ns", "max rel err", "mean rel err", "mean iter", "fallback"
    );
    for (name, newton, which) in inversion_settings() {
        let row = time_inversion(&curve, &newton, &damages, &refs, &hints[which]);
        println!("{name:<44} {row}");
    }
    stored_kappa_floor(&curve, &truth);
}

/// The inversions of the table: (label, options, which start of `part2`'s hints: 0 on the
/// surface, 1 one per cent above, 2 ten per cent below, 3 none).
fn inversion_settings() -> Vec<(String, Newton, usize)> {
    let mut settings = vec![];
    for tol in [1e-3, 1e-6, 1e-9, 1e-12] {
        for method in [InversionMethod::Paper, InversionMethod::PaperFromEstimate] {
            let newton = Newton {
                tolerance: tol,
                max_iterations: 50,
                method,
            };
            settings.push((format!("{} tol {tol:.0e} u_e", method.key()), newton, 3));
        }
    }
    for method in [InversionMethod::LogNewton, InversionMethod::LambertW] {
        let newton = Newton {
            method,
            ..Newton::default()
        };
        settings.push((method.key().to_string(), newton, 3));
    }
    let warm = Newton {
        method: InversionMethod::PaperFromForce,
        ..Newton::default()
    };
    for (label, which) in [
        ("on the surface", 0),
        ("start 1 % above", 1),
        ("start 10 % below", 2),
    ] {
        settings.push((format!("paper_newton_from_force, {label}"), warm, which));
    }
    settings
}

/// One row of the table: ns per inversion (best of three), max and mean relative error against
/// `refs`, mean iterations, fallbacks.
fn time_inversion(
    curve: &ExponentialCurve,
    newton: &Newton,
    damages: &[f64],
    refs: &[f64],
    hints: &[f64],
) -> String {
    let calls = damages.len();
    let mut best = f64::INFINITY;
    let mut out = vec![0.0; calls];
    for _ in 0..3 {
        let t = Instant::now();
        for ((o, d), h) in out.iter_mut().zip(damages).zip(hints) {
            *o = curve
                .kappa_from_damage_from(black_box(*d), newton, *h)
                .kappa;
        }
        best = best.min(t.elapsed().as_secs_f64());
        black_box(&out);
    }
    let (mut max_err, mut sum_err, mut iters, mut fallbacks) = (0.0f64, 0.0, 0u64, 0u64);
    for ((d, r), h) in damages.iter().zip(refs).zip(hints) {
        let inv = curve.kappa_from_damage_from(*d, newton, *h);
        let e = (inv.kappa - r).abs() / r;
        max_err = max_err.max(e);
        sum_err += e;
        iters += inv.iterations as u64;
        fallbacks += inv.fallback as u64;
    }
    format!(
        "{:>8.1} {:>12.2e} {:>12.2e} {:>10.2} {:>9}",
        best * 1e9 / calls as f64,
        max_err,
        sum_err / calls as f64,
        iters as f64 / calls as f64,
        fallbacks
    )
}

/// The lower bound of a state that stored kappa (no inversion): the forward evaluations the
/// update needs once kappa is known. It is exact only while the loading direction is fixed:
/// D_f is the direction-independent state of Eq. (15), kappa is not (u_e and u_f depend on alpha).
fn stored_kappa_floor(curve: &ExponentialCurve, truth: &[f64]) {
    let mut best = f64::INFINITY;
    let mut acc = 0.0;
    for _ in 0..3 {
        let t = Instant::now();
        for k in truth {
            let k = black_box(*k);
            acc += curve.softened_strength(k) + curve.plastic_displacement(k);
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    black_box(acc);
    println!(
        "{:<44} {:>8.1} {:>12} (lower bound: forward terms only; kappa is direction-dependent)",
        "stored kappa (no inversion)",
        best * 1e9 / truth.len() as f64,
        "exact"
    );
}

/// ns per block of the memory floor over `n` blocks (best of three).
fn memory_floor(n: usize, reps: usize) -> f64 {
    let mut states = vec![[1.0f64; STATE_LEN]; n];
    let (du_n, du_s) = (vec![1e-12; n], vec![1e-12; n]);
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        for _ in 0..reps {
            for i in 0..n {
                if let Some(ahead) = states.get(i + api::prefetch_ahead()) {
                    api::prefetch_block(ahead); // as the batch loops do
                }
                let b = &mut states[i];
                // The strengths from the block's second line, the forces and the approach of
                // its first line written (the state's layout, `BondState`).
                let k = b[8] + b[9];
                b[1] += du_n[i] * k;
                b[2] += du_s[i] * k;
                b[5] += du_n[i];
            }
            black_box(&mut states);
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    best * 1e9 / (reps * n) as f64
}

fn floor_rows(sizes: &[usize], reps_for: impl Fn(usize) -> usize) {
    if let Ok(f) = std::env::var("DEMBOND_BENCH_FILTER") {
        if !"memory floor".contains(f.as_str()) {
            return;
        }
    }
    println!(
        "\n## memory floor: the traffic of a batched elastic update with no law (block and \
         increments read, the block's first line written back), ns per block"
    );
    for &n in sizes {
        let ns = memory_floor(n, reps_for(n));
        println!("{n:>9} blocks {ns:>9.2} ns");
    }
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    if quick {
        part1(&[10_000, 100_000], |n| if n < 50_000 { 40 } else { 4 });
        floor_rows(&[10_000, 100_000], |n| if n < 50_000 { 40 } else { 4 });
        part2(20_000);
    } else {
        part1(&[100_000, 1_000_000], |n| if n > 200_000 { 6 } else { 20 });
        floor_rows(&[100_000, 1_000_000], |n| if n > 200_000 { 6 } else { 20 });
        part2(200_000);
    }
}
