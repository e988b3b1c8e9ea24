//! Property tests on random loading paths of every law: monotone, cyclic, reversed shear, tension
//! to compression and back. Invariants checked at every step: damage never decreases, the force
//! stays on or inside the current yield surface, every energy term is non-negative, the work done
//! on the bond equals U + G + friction (within the trapezoidal rule's own bound), a broken bond
//! stays broken, forces are finite, the 3D entry with shear on one axis is the 2D entry, and the
//! ABI's entry (which takes its straight paths for the elastic and the damaged tension-side
//! updates) leaves the same state, bit for bit, as the law's full update called directly.

mod common;

use dembond::api::{self, LawParams, Response};
use dembond::laws::curve::SofteningCurve;
use dembond::laws::direction::Direction;
use dembond::laws::exponential_softening::ExponentialCurve;
use dembond::laws::linear_softening::LinearCurve;
use dembond::laws::{InversionMethod, LawKind, Newton};
use dembond::state::{BondState, STATE_LEN};
use proptest::prelude::*;

/// Cases per property (reported in the issue notes).
const CASES: u32 = 2000;

/// u_e of section 3.1 in the normal direction (m).
const U_E: f64 = 35e3 / 33e9;

/// A path: segments of (normal, shear) increment per step (in units of u_e) and a step count.
fn path() -> impl Strategy<Value = Vec<((f64, f64), usize)>> {
    prop::collection::vec(((-0.3f64..0.3, -0.3f64..0.3), 1usize..40), 1..12)
}

/// The softened strength of the current yield surface in the direction of `r` (tension side), or
/// the shear capacity S_sof + μF_n (compression side).
fn capacity(params: &LawParams, st: &BondState, r: &Response) -> f64 {
    let law = params.validate().unwrap();
    let work = law.fracture_work(st);
    let newton = Newton::default();
    let shear = r.force_shear.iter().map(|f| f * f).sum::<f64>().sqrt();
    let sof = |s: f64, k: f64| -> f64 {
        match law.kind {
            LawKind::ExponentialSoftening => {
                let c = ExponentialCurve::new(s, k, work);
                c.softened_strength(c.kappa_from_damage(st.damage, &newton).kappa)
            }
            LawKind::LinearSoftening => {
                let c = LinearCurve::new(s, k, work);
                c.softened_strength(c.kappa_from_damage(st.damage, &newton).kappa)
            }
            LawKind::ContactBond => s,
        }
    };
    if r.force_normal <= 0.0 {
        let f = r.force_normal.hypot(shear);
        if f == 0.0 {
            return f64::INFINITY;
        }
        let dir = Direction::of_force(-r.force_normal, shear, f);
        if law.kind == LawKind::ContactBond {
            // Rectangle in tension (Fig. 2(a) dashed line): capacity along the ray.
            return (st.strength_normal / dir.cos.max(1e-300))
                .min(st.strength_shear / dir.sin.max(1e-300));
        }
        sof(
            dir.strength(st.strength_normal, st.strength_shear),
            dir.stiffness(law.kn, law.ks),
        )
    } else {
        sof(st.strength_shear, law.ks) + law.friction * r.force_normal
    }
}

/// The invariants of one step of a path: finite forces, damage that never decreases, a broken
/// bond that stays broken and only pushes, the force on or inside the current yield surface, and
/// no negative energy term.
fn invariants(
    params: &LawParams,
    state: &[f64; STATE_LEN],
    r: &Response,
    prev: &Response,
    was_broken: bool,
) -> Result<(), TestCaseError> {
    let finite = r.force_normal.is_finite() && r.force_shear.iter().all(|f| f.is_finite());
    prop_assert!(finite, "forces finite");
    prop_assert!(r.damage >= prev.damage, "damage never decreases");
    if was_broken {
        prop_assert_eq!(r.broken, 1, "a broken bond stays broken");
    }
    let st = *BondState::from_slice(state);
    let shear = r.force_shear[0].abs();
    if r.broken == 1 {
        prop_assert!(r.force_normal >= 0.0, "a broken bond only pushes");
        prop_assert!(shear <= params.friction * r.force_normal * (1.0 + 1e-12) + 1e-9);
    } else {
        let cap = capacity(params, &st, r);
        let f = if r.force_normal <= 0.0 {
            r.force_normal.hypot(shear)
        } else {
            shear
        };
        prop_assert!(
            f <= cap * (1.0 + 1e-9) + 1e-6,
            "force {} outside the surface {}",
            f,
            cap
        );
    }
    for e in [
        r.elastic_energy,
        r.dissipated_normal,
        r.dissipated_shear,
        r.friction_work,
    ] {
        prop_assert!(e >= -1e-12, "energy term {} negative", e);
    }
    Ok(())
}

fn check_path(
    kind: LawKind,
    inversion: InversionMethod,
    segments: &[((f64, f64), usize)],
    angle: f64,
) -> Result<(), TestCaseError> {
    let (mut params, geometry) = common::section31(kind);
    params.inversion = inversion as u32;
    let law = params.validate().unwrap();
    let mut s2 = api::create(&params, &geometry).unwrap();
    let (mut full, mut full3) = (s2, s2);
    let mut s3 = api::create(&params, &geometry).unwrap();
    let mut sx = api::create(&params, &geometry).unwrap();
    let (c, s) = (angle.cos(), angle.sin());
    let mut prev = api::query(&params, &s2).unwrap();
    let (mut work, mut bound) = (0.0f64, 0.0f64);
    let mut was_broken = false;
    for &((dn, ds), n) in segments {
        for _ in 0..n {
            let (du_n, du_s) = (dn * U_E, ds * U_E);
            let r = api::update_2d(&params, &mut s2, du_n, du_s).unwrap();
            dembond::laws::update(
                &law,
                BondState::from_slice_mut(&mut full),
                du_n,
                [du_s, 0.0, 0.0],
            );
            prop_assert_eq!(
                full,
                s2,
                "the ABI's straight paths are the law's full update"
            );
            let r3 = api::update_3d(&params, &mut s3, du_n, [du_s * c, du_s * s, 0.0]).unwrap();
            dembond::laws::update(
                &law,
                BondState::from_slice_mut(&mut full3),
                du_n,
                [du_s * c, du_s * s, 0.0],
            );
            prop_assert_eq!(full3, s3, "in 3D as well");
            // 3D with shear along a direction in the tangent plane = 2D with the same magnitude.
            let f3 = r3.force_shear[0].hypot(r3.force_shear[1]);
            prop_assert!((f3 - r.force_shear[0].abs()).abs() <= 1e-9 * (1.0 + f3));
            prop_assert!((r3.damage - r.damage).abs() <= 1e-9);
            // With the shear on one axis the 3D entry is the 2D entry, bit for bit.
            let rx = api::update_3d(&params, &mut sx, du_n, [du_s, 0.0, 0.0]).unwrap();
            prop_assert_eq!(rx, r);
            invariants(&params, &s2, &r, &prev, was_broken)?;
            was_broken = r.broken == 1;
            let st = *BondState::from_slice(&s2);
            // Work on the bond (trapezoidal) and its error bound ½|ΔF·Δu| per step.
            work += 0.5 * (prev.force_normal + r.force_normal) * du_n
                + 0.5 * (prev.force_shear[0] + r.force_shear[0]) * du_s;
            bound += 0.5
                * ((r.force_normal - prev.force_normal).abs() * du_n.abs()
                    + (r.force_shear[0] - prev.force_shear[0]).abs() * du_s.abs());
            if r.broken == 1 && prev.broken == 0 {
                // Breakage inside the step: the force rose to the strength before it dropped, which
                // the trapezoid does not see; bound that by the strength times the increment.
                let s_max =
                    st.strength_normal + st.strength_shear + params.friction * r.force_normal.abs();
                bound += s_max * (du_n.abs() + du_s.abs());
            }
            prev = r;
        }
    }
    let balance =
        prev.elastic_energy + prev.dissipated_normal + prev.dissipated_shear + prev.friction_work;
    prop_assert!(
        (work - balance).abs() <= bound + 1e-9 * balance.abs() + 1e-12,
        "W {} vs U + G + friction {} (bound {})",
        work,
        balance,
        bound
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn exponential_softening_invariants(p in path(), angle in 0.0f64..std::f64::consts::TAU) {
        check_path(LawKind::ExponentialSoftening, InversionMethod::Paper, &p, angle)?;
    }

    #[test]
    fn exponential_softening_invariants_from_the_force(
        p in path(),
        angle in 0.0f64..std::f64::consts::TAU,
    ) {
        check_path(LawKind::ExponentialSoftening, InversionMethod::PaperFromForce, &p, angle)?;
    }

    /// A damaged bond's step without an iteration of Eq. (15) (an unloading bond inside its
    /// current surface, `SofteningCurve::clearly_below_root`) with the start from the force
    /// leaves the state, bit for bit, as the paper's start at u_e does (the elastic steps of the
    /// two starts agree; the test itself against the inversion: the unit test
    /// `laws::softening::tests::unloading_is_the_update_with_the_inversion`).
    #[test]
    fn exponential_steps_without_an_iteration_agree_between_the_starts(
        p in path(),
    ) {
        let (mut params, geometry) = common::section31(LawKind::ExponentialSoftening);
        params.inversion = InversionMethod::PaperFromForce as u32;
        let mut paper = params;
        paper.inversion = InversionMethod::Paper as u32;
        let mut s = api::create(&params, &geometry).unwrap();
        for &((dn, ds), n) in &p {
            for _ in 0..n {
                let before = *BondState::from_slice(&s);
                let mut by_paper = s;
                let r = api::update_2d(&params, &mut s, dn * U_E, ds * U_E).unwrap();
                api::update_2d(&paper, &mut by_paper, dn * U_E, ds * U_E).unwrap();
                let damaged = before.damage > 0.0 && !before.is_broken();
                if damaged && r.newton_iterations == 0 {
                    prop_assert_eq!(common::bits(&s), common::bits(&by_paper));
                    prop_assert_eq!(r.damage, before.damage, "no softening without the inversion");
                }
            }
        }
    }

    #[test]
    fn linear_softening_invariants(p in path(), angle in 0.0f64..std::f64::consts::TAU) {
        check_path(LawKind::LinearSoftening, InversionMethod::Paper, &p, angle)?;
    }

    #[test]
    fn contact_bond_invariants(p in path(), angle in 0.0f64..std::f64::consts::TAU) {
        check_path(LawKind::ContactBond, InversionMethod::Paper, &p, angle)?;
    }
}

#[test]
fn batched_updates_from_several_threads_match_the_serial_run() {
    let (params, geometry) = common::section31(LawKind::ExponentialSoftening);
    let n = 4000;
    let one = api::create(&params, &geometry).unwrap();
    let du_n: Vec<f64> = (0..n)
        .map(|i| -U_E * (0.02 + 0.3 * ((i * 7919) % 97) as f64 / 97.0))
        .collect();
    let du_s: Vec<f64> = (0..n)
        .map(|i| U_E * 0.2 * (((i * 104729) % 89) as f64 / 89.0 - 0.5))
        .collect();
    let run = |states: &mut [[f64; STATE_LEN]], range: std::ops::Range<usize>| {
        for _ in 0..30 {
            let s = dembond::ffi::dembond_bond_update_batch_2d(
                &params,
                range.len(),
                states.as_mut_ptr().cast(),
                du_n[range.clone()].as_ptr(),
                du_s[range.clone()].as_ptr(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            );
            assert_eq!(s, api::Status::Ok);
        }
    };
    let mut serial = vec![one; n];
    run(&mut serial, 0..n);
    let mut threaded = vec![one; n];
    std::thread::scope(|scope| {
        for (t, chunk) in threaded.chunks_mut(n / 4).enumerate() {
            let range = t * (n / 4)..(t + 1) * (n / 4);
            let run = &run;
            scope.spawn(move || run(chunk, range));
        }
    });
    assert_eq!(
        serial, threaded,
        "disjoint state arrays: same bits from four threads"
    );
    assert!(serial.iter().any(|s| BondState::from_slice(s).damage > 0.0));
}
