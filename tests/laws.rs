//! Behaviour of the laws through the Rust face of the ABI: Newton–Raphson near full damage
//! (Fig. 6), unloading and reloading (Eq. (11)), shear under compression with friction, shear
//! reversal, 2D/3D agreement, long-run energy drift, and the batch's straight path equal to the
//! full update to the bit (signed zeros included).

mod common;

use dembond::api::{self, Geometry, LawParams, Response};
use dembond::laws::curve::SofteningCurve;
use dembond::laws::exponential_softening::ExponentialCurve;
use dembond::laws::{LawKind, Newton};
use dembond::state::{BondState, STATE_LEN};

/// The α = 0 exponential curve of section 3.1.
fn table1_curve() -> ExponentialCurve {
    ExponentialCurve::new(35e3, 33e9, 2.0 * 5e-3 * 1.0 * 25.0)
}

#[test]
fn newton_raphson_iterations_against_damage_fig6() {
    // Fig. 6: the paper's inversion from u_e, tolerance 1e-6 μm. Count iterations against D_f and
    // find where it first needs more than 10.
    let c = table1_curve();
    let newton = Newton::default();
    let mut first_over_ten = None;
    println!("   D_f          iterations  |kappa error| (m)");
    for i in 1..=200 {
        // x = (κ − u_e)/(u_f − u_e) from 0.01 to 40 on a log grid.
        let x = 0.01 * (4000.0f64).powf(i as f64 / 200.0);
        let kappa = c.u_e + x * c.delta;
        let d = c.damage(kappa);
        if d >= 1.0 {
            break;
        }
        let (k, it, ok) = c.newton_paper(d, &newton);
        if i % 20 == 0 {
            println!("{d:.15}  {it:>3}  {:.2e}", (k - kappa).abs());
        }
        if ok {
            // Converged answers are right to the paper's tolerance or to the precision that D_f
            // holds (δκ ≈ ε / D_f'(κ) once 1 − D_f is tiny).
            let slope = c.u_e / kappa * (-(x)).exp() * (1.0 / kappa + 1.0 / c.delta);
            let resolution = 4.0 * f64::EPSILON / slope;
            assert!(
                (k - kappa).abs() <= 1e-12f64.max(resolution),
                "D {d}: {k} vs {kappa}"
            );
        }
        if it > 10 && first_over_ten.is_none() {
            first_over_ten = Some((d, x));
        }
    }
    let (d, x) =
        first_over_ten.expect("the paper's method needs more than 10 iterations near D_f = 1");
    println!("more than 10 iterations from D_f = {d:.6} ((kappa - u_e)/(u_f - u_e) = {x:.2})");
    // The paper's claim of ten iterations holds well into softening but not to the end.
    assert!(d > 0.99 && d < 0.99999, "first D_f over 10 iterations: {d}");
}

#[test]
fn newton_raphson_fails_safe_as_damage_tends_to_one() {
    let c = table1_curve();
    let newton = Newton::default();
    for d in [1.0 - 1e-8, 1.0 - 1e-12, 1.0 - 1e-15, 1.0 - f64::EPSILON] {
        let inv = c.kappa_from_damage(d, &newton);
        assert!(inv.kappa.is_finite() && inv.kappa > c.u_e, "D {d}: {inv:?}");
        assert!(inv.iterations <= newton.max_iterations + 64);
        let back = c.damage(inv.kappa);
        assert!(
            (back - d).abs() <= 4.0 * f64::EPSILON,
            "D {d}: D(kappa) = {back}"
        );
    }
    // With a tight cap the paper's iteration gives up and the log-space solve answers.
    let tight = Newton {
        max_iterations: 5,
        ..newton
    };
    let inv = c.kappa_from_damage(1.0 - 1e-10, &tight);
    assert!(inv.fallback && inv.kappa.is_finite());
    assert!((c.damage(inv.kappa) - (1.0 - 1e-10)).abs() < 1e-15);

    // A bond whose state holds D_f = 1 (or within an ulp of it) updates to finite forces.
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    for d in [1.0 - f64::EPSILON, 1.0] {
        let mut state = api::create(&params, &geometry).unwrap();
        BondState::from_slice_mut(&mut state).damage = d;
        let r = api::update_2d(&params, &mut state, -1e-7, 1e-8).unwrap();
        assert!(r.force_normal.is_finite() && r.force_shear[0].is_finite());
        assert!(
            r.force_normal.abs() < 1e-6 * 35e3,
            "no strength is left: {r:?}"
        );
        assert!(r.dissipated_normal.is_finite() && r.dissipated_shear.is_finite());
    }
}

/// Drive a bond along the α direction of section 3.1 by increments of λ (N): u_α = λ/K_α.
fn drive(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    alpha: f64,
    d_lambda: f64,
    n: usize,
) -> Response {
    let (c, s) = (alpha.to_radians().cos(), alpha.to_radians().sin());
    let mut r = Response::default();
    for _ in 0..n {
        r = api::update_2d(
            params,
            state,
            -d_lambda * c / params.kn,
            d_lambda * s / params.ks,
        )
        .unwrap();
    }
    r
}

#[test]
fn unload_and_reload_follow_eq11_without_extra_dissipation() {
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let alpha = 30.0f64;
    let k_alpha = 1.0 / (0.75 / 33e9 + 0.25 / 16.5e9);
    let d_lambda = 35e3 / 1000.0; // 1000 steps to the elastic limit
                                  // Monotonic reference: 3000 loading steps.
    let mut mono = api::create(&params, &geometry).unwrap();
    let reference = drive(&params, &mut mono, alpha, d_lambda, 3000);

    // Load 2000 steps, unload to zero force, reload 2000 steps to the same displacement... then on.
    let mut st = api::create(&params, &geometry).unwrap();
    let loaded = drive(&params, &mut st, alpha, d_lambda, 2000);
    assert!(
        loaded.damage > 0.3 && loaded.damage < 0.9,
        "partly softened: {}",
        loaded.damage
    );
    let f_alpha = loaded.force_normal.hypot(loaded.force_shear[0]);
    // Eq. (11): the force vanishes after unloading by F_α/K_α, at u_p = D_f u_α.
    let u_alpha = 2000.0 * d_lambda / k_alpha;
    let u_p = loaded.damage * u_alpha;
    assert!(
        ((u_alpha - f_alpha / k_alpha) - u_p).abs() < 1e-9 * u_alpha,
        "Eq. (11)"
    );
    let back = (f_alpha / d_lambda).floor() as usize; // stay on the tension side
    let unloaded = drive(&params, &mut st, alpha, -d_lambda, back);
    assert!(
        unloaded.force_normal.hypot(unloaded.force_shear[0]) < 1.01 * d_lambda,
        "unloaded"
    );
    assert_eq!(unloaded.damage, loaded.damage, "no damage while unloading");
    assert_eq!(
        unloaded.dissipated_normal, loaded.dissipated_normal,
        "no dissipation unloading"
    );
    let reloaded = drive(&params, &mut st, alpha, d_lambda, back);
    assert_eq!(
        reloaded.damage, loaded.damage,
        "reloading is elastic up to the curve"
    );
    let f_back = reloaded.force_normal.hypot(reloaded.force_shear[0]);
    assert!(
        (f_back - f_alpha).abs() < 1e-9 * f_alpha,
        "back on the curve: {f_back} vs {f_alpha}"
    );
    let end = drive(&params, &mut st, alpha, d_lambda, 1000);
    // Same end state as the monotonic path, and no extra dissipation.
    let total = |r: &Response| r.dissipated_normal + r.dissipated_shear;
    assert!((total(&end) - total(&reference)).abs() < 1e-9 * total(&reference));
    assert!((end.damage - reference.damage).abs() < 1e-12);
    assert!((end.force_normal - reference.force_normal).abs() < 1e-6 * 35e3 * 1e-3);
}

#[test]
fn an_unloading_bond_needs_no_inversion() {
    // Soften along α = 30°, unload, reload. Unloading, the trial force lies inside the surface of
    // the bond's D_f, which one evaluation of Eq. (9) decides: neither start of the inversion
    // iterates. Reloading below the curve, both invert (the paper's start at u_e in several
    // iterations). Both leave the same state to the bit, and the reload up to the curve stays
    // elastic.
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let mut paper = params;
    paper.inversion = dembond::laws::InversionMethod::Paper as u32;
    let mut from_force = params;
    from_force.inversion = dembond::laws::InversionMethod::PaperFromForce as u32;
    let d_lambda = 35e3 / 1000.0;
    let mut a = api::create(&paper, &geometry).unwrap();
    let loaded = drive(&paper, &mut a, 30.0, d_lambda, 2000);
    let mut b = a;
    for (sign, phase) in [(-1.0, "unloading"), (1.0, "reloading")] {
        let (mut quick, mut inverted) = (0, 0);
        for _ in 0..400 {
            let ra = drive(&paper, &mut a, 30.0, sign * d_lambda, 1);
            let rb = drive(&from_force, &mut b, 30.0, sign * d_lambda, 1);
            assert_eq!(common::bits(&a), common::bits(&b), "{phase}");
            assert_eq!(rb.damage, loaded.damage, "{phase} is elastic");
            quick += (ra.newton_iterations == 0 && rb.newton_iterations == 0) as u32;
            inverted += (ra.newton_iterations > 1 && rb.newton_iterations >= 1) as u32;
        }
        let (expected_quick, expected_inverted) = if sign < 0.0 { (400, 0) } else { (0, 400) };
        assert_eq!(quick, expected_quick, "{phase}: steps without an iteration");
        assert_eq!(inverted, expected_inverted, "{phase}: steps that invert");
    }
}

#[test]
fn shear_under_compression_softens_to_friction_and_reverses() {
    for kind in [
        LawKind::ExponentialSoftening,
        LawKind::LinearSoftening,
        LawKind::ContactBond,
    ] {
        let (params, geometry) = common::section31(kind);
        let mut st = api::create(&params, &geometry).unwrap();
        // Compress to F_n = 20 kN, then shear.
        let f_n = 20e3;
        let r = api::update_2d(&params, &mut st, f_n / params.kn, 0.0).unwrap();
        assert_eq!(r.force_normal, f_n);
        let du = 35e3 / params.ks / 500.0;
        let mut peak = 0.0f64;
        let mut r = r;
        let mut slip_total = 0.0;
        for _ in 0..200_000 {
            let before = r.force_shear[0];
            r = api::update_2d(&params, &mut st, 0.0, du).unwrap();
            peak = peak.max(r.force_shear[0]);
            slip_total += du - (r.force_shear[0] - before) / params.ks;
            if r.broken == 1 {
                break;
            }
        }
        // Mohr–Coulomb peak S_s + μF_n (Eq. (7)), compression unchanged by the shear flow.
        // (the brittle bond breaks in the step that exceeds it, so within one increment)
        let expected_peak = 35e3 + 0.5 * f_n;
        assert!(peak <= expected_peak + 1e-9 * peak, "{kind:?}: peak {peak}");
        assert!(
            expected_peak - peak <= params.ks * du * 1.0001,
            "{kind:?}: peak {peak}"
        );
        assert_eq!(r.force_normal, f_n, "{kind:?}: F_n unchanged");
        assert_eq!(r.broken, 1, "{kind:?}: breaks");
        // Residual Coulomb friction μF_n.
        let r2 = api::update_2d(&params, &mut st, 0.0, du).unwrap();
        assert!(
            (r2.force_shear[0] - 0.5 * f_n).abs() < 1e-9 * f_n,
            "{kind:?}: {r2:?}"
        );
        if kind.softens() {
            let g = r2.dissipated_shear;
            assert!(
                (g - 0.25).abs() < 1e-6 * 0.25,
                "{kind:?}: shear fracture work {g}"
            );
            assert!(r2.dissipated_normal.abs() < 1e-15);
            // Friction work: μF_n times all the plastic slip (softening and sliding).
            let slip = slip_total + du;
            let expected = 0.5 * f_n * slip;
            assert!(
                (r2.friction_work - expected).abs() < 1e-6 * expected,
                "{kind:?}: friction {} vs {expected}",
                r2.friction_work
            );
        }
        // Reverse the shear direction: elastic through zero to −μF_n, then Coulomb sliding.
        let w_before = r2.friction_work;
        let back = 2.0 * 0.5 * f_n / params.ks; // elastic travel from +μF_n to −μF_n
        let n = 1000;
        let mut r3 = r2;
        for _ in 0..n {
            r3 = api::update_2d(&params, &mut st, 0.0, -2.0 * back / n as f64).unwrap();
        }
        assert!(
            (r3.force_shear[0] + 0.5 * f_n).abs() < 1e-9 * f_n,
            "{kind:?}: reversed {r3:?}"
        );
        let slid = back; // the second half of the travel slides
        let w = r3.friction_work - w_before;
        assert!(
            (w - 0.5 * f_n * slid).abs() < 2e-3 * 0.5 * f_n * slid,
            "{kind:?}: {w}"
        );
    }
}

#[test]
fn two_d_and_three_d_agree_and_3d_is_isotropic_in_the_tangent_plane() {
    for kind in LawKind::all() {
        let (params, geometry) = common::section31(kind);
        let mut s2 = api::create(&params, &geometry).unwrap();
        let mut s3 = api::create(&params, &geometry).unwrap();
        let mut s3y = api::create(&params, &geometry).unwrap();
        let path = (0..6000).map(|i| {
            let t = i as f64 / 6000.0;
            (-2e-9 * (1.0 + (9.0 * t).sin()), 1.5e-9 * (7.0 * t).cos())
        });
        for (dn, ds) in path {
            let a = api::update_2d(&params, &mut s2, dn, ds).unwrap();
            let b = api::update_3d(&params, &mut s3, dn, [ds, 0.0, 0.0]).unwrap();
            let c = api::update_3d(&params, &mut s3y, dn, [0.0, ds, 0.0]).unwrap();
            assert_eq!(a, b, "{kind:?}: 2D and 3D with shear on x are identical");
            assert_eq!(a.force_normal, c.force_normal);
            assert_eq!(a.force_shear[0], c.force_shear[1], "{kind:?}: shear on y");
            assert_eq!(a.damage, c.damage);
        }
    }
}

#[test]
fn no_energy_drift_over_a_million_elastic_cycles() {
    // A partly softened bond cycled elastically a million times: the damage and the dissipated
    // energy do not move, and the elastic energy returns to its value to round-off.
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let mut st = api::create(&params, &geometry).unwrap();
    let loaded = drive(&params, &mut st, 45.0, 35.0, 1500);
    assert!(loaded.damage > 0.0);
    let steps_per_cycle = 20;
    let mut r = loaded;
    for i in 0..1_000_000 {
        let sign = if (i / (steps_per_cycle / 2)) % 2 == 0 {
            -1.0
        } else {
            1.0
        };
        r = drive(&params, &mut st, 45.0, sign * 35.0, 1);
    }
    assert_eq!(r.damage, loaded.damage);
    assert_eq!(r.dissipated_normal, loaded.dissipated_normal);
    assert_eq!(r.dissipated_shear, loaded.dissipated_shear);
    let rel = (r.elastic_energy - loaded.elastic_energy).abs() / loaded.elastic_energy;
    assert!(rel < 1e-9, "elastic energy drift {rel:e}");
}

#[test]
fn softening_bookkeeping_does_not_drift_over_a_million_steps() {
    // A million monotonic steps along the exponential curve: the closed-form identity
    // dissipated + stored + unworked tail = A g_f holds to round-off.
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let mut st = api::create(&params, &geometry).unwrap();
    let k = 33e9;
    let c = ExponentialCurve::new(35e3, k, 0.25);
    let end = c.u_e + 8.0 * c.delta;
    let n = 1_000_000;
    let r = drive(&params, &mut st, 0.0, end * k / n as f64, n);
    let f = -r.force_normal;
    let total = r.dissipated_normal + 0.5 * f * f / k + f * c.delta;
    let rel = (total - 0.25).abs() / 0.25;
    println!("relative error after {n} steps: {rel:e}");
    assert!(rel < 1e-9, "relative error {rel:e}");
}

#[test]
fn snap_back_is_refused_with_the_largest_admissible_radius() {
    // Stresses as strengths (sections 3.2–4): a radius too large for g_f snaps back.
    let params = LawParams::new(
        LawKind::ExponentialSoftening,
        19e9,
        13.57e9,
        6e6,
        12e6,
        0.5,
        61.0,
    )
    .with_stress_strengths();
    // A g_f > S²/(2K) with A = 2Rt, S = Aσ: R < K g_f/(t σ²), worst of normal and shear.
    let r_max = (19e9 * 61.0 / 36e12f64).min(13.57e9 * 61.0 / 144e12);
    let ok = Geometry::disk_2d(0.9 * r_max, 0.9 * r_max, 1.0);
    assert!(api::create(&params, &ok).is_ok());
    let bad = Geometry::disk_2d(1.1 * r_max, 1.1 * r_max, 1.0);
    let e = api::create(&params, &bad).unwrap_err();
    assert_eq!(e.status, api::Status::SnapBack);
    assert!(e.message.contains(&format!("{r_max:.6e}")), "{}", e.message);
    assert!(
        e.message.contains("largest admissible bond radius"),
        "{}",
        e.message
    );
    let (lo, hi) = api::admissible_radius(&params, &bad).unwrap();
    assert_eq!(lo, 0.0);
    assert!((hi - r_max).abs() < 1e-12 * r_max);
    // The linear law has the same limit; the contact bond has none.
    let mut linear = params;
    linear.law = LawKind::LinearSoftening as u32;
    assert_eq!(
        api::create(&linear, &bad).unwrap_err().status,
        api::Status::SnapBack
    );
    let mut brittle = params;
    brittle.law = LawKind::ContactBond as u32;
    assert!(api::create(&brittle, &bad).is_ok());
    // Forces as strengths: the limit is a smallest radius.
    let forces = LawParams::new(
        LawKind::ExponentialSoftening,
        33e9,
        16.5e9,
        35e3,
        35e3,
        0.5,
        25.0,
    );
    let tiny = Geometry::disk_2d(1e-5, 1e-5, 1.0);
    let e = api::create(&forces, &tiny).unwrap_err();
    assert_eq!(e.status, api::Status::SnapBack);
    assert!(
        e.message.contains("smallest admissible bond radius"),
        "{}",
        e.message
    );
}

#[test]
fn unloading_past_the_plastic_displacement_and_reloading_returns_to_the_curve() {
    // Pure tension: soften to κ₁ = u_e + δ (S_sof = S/e), unload to κ₁/2, which is below the
    // plastic displacement u_p = D_f κ₁ (the crack stays open, crack closure holds the force at
    // zero), and reload to κ₁. The bond must carry S_sof(κ₁) again there, having dissipated
    // nothing on the excursion (found by the YADE cross-check, hosts/yade: the incremental force
    // had forgotten u_p once the closure cap held it, and came back at 0.22 S instead of 0.37 S).
    for kind in [LawKind::ExponentialSoftening, LawKind::LinearSoftening] {
        let (params, geometry) = common::section31(kind);
        let mut st = api::create(&params, &geometry).unwrap();
        let (s, k) = (35e3, 33e9);
        let u_e = s / k;
        let u_f = match kind {
            LawKind::ExponentialSoftening => s / (2.0 * k) + 2.0 * 5e-3 * 25.0 / s,
            _ => 2.0 * 2.0 * 5e-3 * 25.0 / s,
        };
        let kappa1 = match kind {
            LawKind::ExponentialSoftening => u_f, // u_e + δ
            _ => 0.5 * (u_e + u_f),
        };
        let steps = 4000;
        let go = |st: &mut [f64; STATE_LEN], from: f64, to: f64| {
            let mut r = Response::default();
            for _ in 0..steps {
                r = api::update_2d(&params, st, -(to - from) / steps as f64, 0.0).unwrap();
            }
            r
        };
        let at_peak = go(&mut st, 0.0, kappa1);
        let u_p = at_peak.damage * kappa1;
        assert!(0.5 * kappa1 < u_p, "{kind:?}: the excursion goes below u_p");
        let low = go(&mut st, kappa1, 0.5 * kappa1);
        assert_eq!(
            low.force_normal, 0.0,
            "{kind:?}: the open crack carries nothing"
        );
        let back = go(&mut st, 0.5 * kappa1, kappa1);
        let tol = 1e-9 * s;
        assert!(
            (back.force_normal - at_peak.force_normal).abs() < tol,
            "{kind:?}: back at κ₁ the force is {} N, it left with {} N",
            back.force_normal,
            at_peak.force_normal
        );
        assert!(
            (back.dissipated_normal - at_peak.dissipated_normal).abs() < 1e-12 * 0.25,
            "{kind:?}: the excursion dissipated {} J",
            back.dissipated_normal - at_peak.dissipated_normal
        );
        assert_eq!(back.damage, at_peak.damage, "{kind:?}: no new damage");
    }
}

/// Every inversion method of Eq. (15) drives a bond along the same path as the paper's: a path
/// that softens in tension while its direction turns (the force guess is then not the root),
/// unloads, reloads, softens on straight (the guess is the root and the step begins from it while
/// the inversion checks it) and ends under compression and shear.
#[test]
fn every_inversion_method_follows_the_papers_path() {
    use dembond::laws::InversionMethod;
    let (base, geometry) = common::section31(LawKind::ExponentialSoftening);
    let u_e = 35e3 / 33e9;
    let mut path: Vec<(f64, f64)> = vec![];
    for i in 0..400 {
        let a = (i as f64 / 400.0) * 1.2; // the direction turns from 0 to ~70°
        path.push((-0.02 * u_e * a.cos(), 0.02 * u_e * a.sin()));
    }
    path.extend(std::iter::repeat_n((0.02 * u_e, 0.0), 100)); // unload
    path.extend(std::iter::repeat_n((-0.02 * u_e, 0.0), 300)); // reload and soften on
    path.extend(std::iter::repeat_n((0.05 * u_e, 0.01 * u_e), 200)); // compression and shear
    let run = |method: InversionMethod| {
        let mut p = base;
        p.inversion = method as u32;
        let law = p.validate().expect("valid");
        let mut st = api::create(&p, &geometry).expect("bond");
        path.iter()
            .map(|&(dn, ds)| {
                api::update_validated(&law, &mut st, dn, [ds, 0.0, 0.0]).expect("update");
                st
            })
            .collect::<Vec<[f64; STATE_LEN]>>()
    };
    let reference = run(InversionMethod::Paper);
    let last = BondState::from_slice(reference.last().expect("a path"));
    assert!(last.damage > 0.5 && !last.is_broken(), "{last:?}");
    for method in InversionMethod::all() {
        let states = run(method);
        for (k, (a, b)) in states.iter().zip(&reference).enumerate() {
            let (a, b) = (BondState::from_slice(a), BondState::from_slice(b));
            let force = |s: &BondState| s.force_normal.hypot(s.force_shear[0]);
            assert!(
                (force(a) - force(b)).abs() <= 1e-9 * 35e3
                    && (a.damage - b.damage).abs() <= 1e-9
                    && (a.dissipated_normal - b.dissipated_normal).abs() <= 1e-9 * 0.25,
                "{method:?}, step {k}: {a:?} against the paper's {b:?}"
            );
        }
    }
}

#[test]
fn the_batch_straight_path_keeps_the_sign_of_a_zero_shear_component() {
    // A softening bond whose shear force and increment have −0.0 components off the first axis:
    // the ABI's straight path for damaged bonds takes the general 3D branch, so the state is the
    // law's full update to the bit (a −0.0 keeps its sign through F_s + K_s·Δu_s there).
    for method in [
        dembond::laws::InversionMethod::Paper,
        dembond::laws::InversionMethod::PaperFromForce,
    ] {
        let (mut params, geometry) = common::section31(LawKind::ExponentialSoftening);
        params.inversion = method as u32;
        let law = params.validate().unwrap();
        let u_e = 35e3 / 33e9;
        let mut s = api::create(&params, &geometry).unwrap();
        for _ in 0..200 {
            api::update_3d(&params, &mut s, -0.01 * u_e, [0.005 * u_e, -0.0, 0.0]).unwrap();
        }
        BondState::from_slice_mut(&mut s).force_shear[1] = -0.0;
        assert!(BondState::from_slice(&s).damage > 0.0, "softening");
        let mut full = s;
        for _ in 0..50 {
            let (du_n, du_s) = (-0.01 * u_e, [0.005 * u_e, -0.0, 0.0]);
            api::update_3d(&params, &mut s, du_n, du_s).unwrap();
            dembond::laws::update(&law, BondState::from_slice_mut(&mut full), du_n, du_s);
            assert_eq!(common::bits(&s), common::bits(&full), "{method:?}");
        }
    }
}

/// A xorshift generator of uniform numbers in [0, 1) from `seed` (reproducible test inputs).
fn uniform_from(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn a_long_mixed_batch_equals_the_single_updates_to_the_bit() {
    // The batch defers the bonds that are not elastic and updates them after the elastic ones of
    // their stretch, or takes a long run of them in one call: over a batch far longer than what it defers at once, of elastic, softening,
    // unloading, compressed, broken and corrupted bonds with some non-finite increments in random
    // order, every bond must end as its single update leaves it, and the failure reported must be
    // the first one.
    let mut uniform = uniform_from(0x2545_f491_4f6c_dd1du64);
    for kind in [
        LawKind::ContactBond,
        LawKind::LinearSoftening,
        LawKind::ExponentialSoftening,
    ] {
        for method in [
            dembond::laws::InversionMethod::Paper,
            dembond::laws::InversionMethod::PaperFromForce,
        ] {
            let (mut params, geometry) = common::section31(kind);
            params.inversion = method as u32;
            let u_e = 35e3 / 33e9;
            let created = api::create(&params, &geometry).unwrap();
            let n = 1000;
            let mut states = vec![created; n];
            let (mut du_n, mut du_s) = (vec![0.0; n], vec![0.0; n]);
            let mut faults = vec![];
            for k in 0..n {
                // A history of 0 to 3 u_e in tension at a random angle (some bonds break),
                // or a compressed one; bonds 300 to 419 pulled past their peak, a long run of
                // damaged bonds (which the batch takes in one call, not deferred).
                let in_run = (300..420).contains(&k);
                let pull = if in_run { 1.3 } else { 3.0 * uniform() } * u_e;
                let angle =
                    std::f64::consts::PI * (uniform() - 0.5) * if in_run { 0.2 } else { 1.0 };
                let sign = if uniform() < 0.15 && !in_run {
                    1.0
                } else {
                    -1.0
                };
                for _ in 0..20 {
                    let _ = api::update_2d(
                        &params,
                        &mut states[k],
                        sign * pull / 20.0 * angle.cos(),
                        pull / 20.0 * angle.sin(),
                    );
                }
                // This step: mostly small (elastic for intact bonds), some loading on, some
                // unloading, a few non-finite or on a corrupted block.
                let size = if uniform() < 0.7 { 0.01 } else { 0.2 } * u_e;
                du_n[k] = size * (2.0 * uniform() - 1.0);
                du_s[k] = size * (2.0 * uniform() - 1.0);
                match (uniform() * 200.0) as u32 {
                    0 => du_n[k] = f64::NAN,
                    1 => du_s[k] = f64::INFINITY,
                    2 => states[k][dembond::state::slot::DAMAGE] = 2.0,
                    3 => states[k][dembond::state::slot::TAG] = 0.0,
                    4 => states[k][dembond::state::slot::FORCE_SHEAR + 1] = -0.0,
                    _ => continue,
                }
                faults.push(k);
            }
            let mut single = states.clone();
            let mut first_error = None;
            for k in 0..n {
                if let Err(e) = api::update_2d(&params, &mut single[k], du_n[k], du_s[k]) {
                    first_error.get_or_insert((k, e.status));
                }
            }
            let result = api::update_batch::<1>(&params, &mut states, &du_n, &du_s, None);
            for k in 0..n {
                assert_eq!(
                    common::bits(&states[k]),
                    common::bits(&single[k]),
                    "{kind:?} {method:?}: bond {k}"
                );
            }
            assert_eq!(
                result.err().map(|(k, e)| (k, e.status)),
                first_error,
                "{kind:?} {method:?}"
            );
            let softening = (0..n)
                .filter(|&k| {
                    let st = BondState::from_slice(&single[k]);
                    st.damage > 0.0 && !st.is_broken()
                })
                .count();
            assert!(
                faults.len() > 5 && (kind == LawKind::ContactBond || softening > 100),
                "{kind:?}: {} faults, {softening} softening bonds",
                faults.len()
            );
        }
    }
}

/// Two or four inversions interleaved (the batch's groups of damaged bonds with the paper's start
/// at u_e) give each bond's single inversion to the bit: κ, the iteration count and the fallback
/// flag, for damages up to 1 − 1e-15 (past the paper's cap: the fallback), lanes that stop at
/// different iterations, and caps of 0, 1, 3 and the default.
#[test]
fn inversions_in_lockstep_are_each_the_single_one() {
    let mut uniform = uniform_from(0x9e37_79b9_7f4a_7c15u64);
    let damages = [
        1e-12,
        1e-6,
        0.01,
        0.3,
        0.7,
        0.99,
        0.999_999,
        1.0 - 1e-12,
        1.0 - 1e-15,
    ];
    let (mut fallbacks, mut converged) = (0, 0);
    for cap in [0, 1, 3, Newton::default().max_iterations] {
        let newton = Newton {
            max_iterations: cap,
            ..Newton::default()
        };
        for _ in 0..2_000 {
            let curve = |u: f64| {
                let s = 1e3 * (1.0 + 99.0 * u);
                ExponentialCurve::new(s, 19e9, s * s / 19e9 * (0.6 + 40.0 * u))
            };
            let c: [ExponentialCurve; 4] = std::array::from_fn(|_| curve(uniform()));
            let pick = |u: f64| damages[(u * damages.len() as f64) as usize % damages.len()];
            let d: [f64; 4] = std::array::from_fn(|_| pick(uniform()));
            let pair = ExponentialCurve::newton_paper_lanes([&c[0], &c[1]], [d[0], d[1]], &newton);
            let lanes = ExponentialCurve::newton_paper_lanes(c.each_ref(), d, &newton);
            for (k, c) in c.iter().enumerate() {
                let single = c.kappa_from_damage(d[k], &newton);
                let same = (
                    lanes[k].kappa.to_bits(),
                    lanes[k].iterations,
                    lanes[k].fallback,
                ) == (single.kappa.to_bits(), single.iterations, single.fallback);
                assert!(same, "four lanes: cap {cap}, D {}", d[k]);
                if k >= 2 {
                    continue;
                }
                assert_eq!(
                    pair[k].kappa.to_bits(),
                    single.kappa.to_bits(),
                    "cap {cap}, D {}",
                    d[k]
                );
                assert_eq!(
                    pair[k].iterations, single.iterations,
                    "cap {cap}, D {}",
                    d[k]
                );
                assert_eq!(pair[k].fallback, single.fallback, "cap {cap}, D {}", d[k]);
                if single.fallback {
                    fallbacks += 1;
                } else {
                    converged += 1;
                }
            }
        }
    }
    assert!(
        fallbacks > 1000 && converged > 1000,
        "{fallbacks} fallbacks, {converged} converged"
    );
}
