//! The classes of bad input that ABI v3 refuses (issue 32), each with a status, a message and
//! the state untouched: a batch count no array can have, a corrupt state given to an entry other
//! than update, parameters other than the state's own, a created state that a derived value made
//! invalid, absurd inversion options; and the contact bond's energy for a huge single opening.

mod common;

use dembond::api::{self, Geometry, LawParams, Response, Status};
use dembond::ffi::*;
use dembond::laws::{InversionMethod, LawKind};
use std::ptr::null_mut;

fn created(kind: LawKind) -> (LawParams, Geometry, [f64; DEMBOND_STATE_LEN]) {
    let (p, g) = common::section31(kind);
    let mut state = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(dembond_bond_create(&p, &g, state.as_mut_ptr()), Status::Ok);
    (p, g, state)
}

/// A softened exponential bond (past its peak in tension, D_f about 0.4).
fn softened() -> (LawParams, [f64; DEMBOND_STATE_LEN]) {
    let (p, _, mut s) = created(LawKind::ExponentialSoftening);
    let u_e = 35e3 / 33e9;
    assert_eq!(
        dembond_bond_update_2d(&p, s.as_mut_ptr(), -1.5 * u_e, 0.0, null_mut()),
        Status::Ok
    );
    assert!(s[DEMBOND_SLOT_DAMAGE] > 0.1 && s[DEMBOND_SLOT_DAMAGE] < 0.9);
    (p, s)
}

/// A softened bond with a shear force, and a normal that turns it.
fn sheared() -> (LawParams, [f64; DEMBOND_STATE_LEN], [f64; 3]) {
    let (p, mut s0) = softened();
    s0[DEMBOND_SLOT_FORCE_SHEAR] = 1e3;
    (p, s0, [0.6, 0.0, 0.8])
}

/// The fused projection and update, and the batched projection, refuse each bad input with its
/// status and touch nothing: a zero or non-finite normal, a null normal or increment, non-finite
/// increments (after a projection that would have turned the force: that too is undone).
#[test]
fn the_fused_and_batched_projections_refuse_bad_input_and_touch_nothing() {
    type Call<'a> = Box<dyn Fn(&mut [f64; DEMBOND_STATE_LEN]) -> Status + 'a>;
    let (p, s0, normal) = sheared();
    let d3 = [1e-9, 0.0, 0.0];
    let null = std::ptr::null::<f64>();
    let fused = |s: &mut [f64; DEMBOND_STATE_LEN], n: *const f64, du_n: f64, d: *const f64| {
        dembond_bond_project_update_3d(&p, s.as_mut_ptr(), n, du_n, d, null_mut())
    };
    let bad_normals = [
        [0.0; 3],
        [f64::NAN, 0.0, 1.0],
        [f64::INFINITY, 0.0, 0.0],
        [1e300, 1e300, 0.0],
    ];
    let mut cases: Vec<(String, Status, Call<'_>)> = vec![
        (
            "null normal".into(),
            Status::NullPointer,
            Box::new(move |s| fused(s, null, -1e-9, d3.as_ptr())),
        ),
        (
            "null du_s".into(),
            Status::NullPointer,
            Box::new(move |s| fused(s, normal.as_ptr(), -1e-9, null)),
        ),
        (
            "NaN du_n".into(),
            Status::NonFiniteInput,
            Box::new(move |s| fused(s, normal.as_ptr(), f64::NAN, d3.as_ptr())),
        ),
        (
            "infinite du_s".into(),
            Status::NonFiniteInput,
            Box::new(move |s| {
                let d = [0.0, f64::INFINITY, 0.0];
                fused(s, normal.as_ptr(), -1e-9, d.as_ptr())
            }),
        ),
        (
            "an increment that overflows the forces".into(),
            Status::NonFiniteInput,
            Box::new(move |s| fused(s, normal.as_ptr(), 1e300, d3.as_ptr())),
        ),
    ];
    for n in bad_normals {
        cases.push((
            format!("normal {n:?}"),
            Status::NonFiniteInput,
            Box::new(move |s| fused(s, n.as_ptr(), -1e-9, d3.as_ptr())),
        ));
        cases.push((
            format!("batch normal {n:?}"),
            Status::NonFiniteInput,
            Box::new(move |s| {
                dembond_bond_project_shear_batch(&p, 1, s.as_mut_ptr(), n.as_ptr(), null_mut())
            }),
        ));
    }
    for (what, status, call) in &cases {
        let mut s = s0;
        assert_eq!(call(&mut s), *status, "{what}");
        assert_eq!(common::bits(&s), common::bits(&s0), "{what}: untouched");
    }
}

/// The projection entries refuse null parameters, states and arrays and a batch count no array
/// can have; a batch with one bad bond processes the others and names it.
#[test]
fn the_projection_entries_refuse_null_pointers_and_name_a_bad_bond() {
    let (p, s0, normal) = sheared();
    let d3 = [1e-9, 0.0, 0.0];
    let null = std::ptr::null::<f64>();
    let mut r = Response::default();
    let mut s = s0;
    let sp = s.as_mut_ptr();
    let n = normal.as_ptr();
    assert_eq!(
        dembond_bond_project_update_3d(std::ptr::null(), sp, n, 0.0, d3.as_ptr(), &mut r),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_update_3d(&p, null_mut(), n, 0.0, d3.as_ptr(), &mut r),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_shear_batch(std::ptr::null(), 1, sp, n, null_mut()),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_shear_batch(&p, 1, null_mut(), n, null_mut()),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_shear_batch(&p, 1, sp, null, null_mut()),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_shear_batch(&p, 0, null_mut(), null, null_mut()),
        Status::Ok
    );
    let mut failed = 7usize;
    for count in [usize::MAX, isize::MAX as usize / 100] {
        let status = dembond_bond_project_shear_batch(&p, count, sp, n, &mut failed);
        assert_eq!(
            (status, failed),
            (Status::InvalidParameter, 7),
            "count {count}"
        );
    }
    assert_eq!(common::bits(&s), common::bits(&s0), "untouched");
    // One bad bond among four: the others turned, it untouched and named.
    let mut states = [s0; 4];
    let mut normals = [normal; 4];
    normals[2] = [0.0; 3];
    let status = dembond_bond_project_shear_batch(
        &p,
        4,
        states.as_mut_ptr().cast(),
        normals.as_ptr().cast(),
        &mut failed,
    );
    assert_eq!((status, failed), (Status::NonFiniteInput, 2));
    let mut one = s0;
    assert_eq!(
        dembond_bond_project_shear(&p, one.as_mut_ptr(), n),
        Status::Ok
    );
    assert_ne!(
        common::bits(&one),
        common::bits(&s0),
        "the projection turns the force"
    );
    for (i, st) in states.iter().enumerate() {
        let expected = if i == 2 { &s0 } else { &one };
        assert_eq!(common::bits(st), common::bits(expected), "bond {i}");
    }
}

#[test]
fn a_batch_count_that_no_array_can_have_is_refused() {
    let (p, _, state) = created(LawKind::ExponentialSoftening);
    let mut states = [state; 2];
    let d = [0.0; 6];
    let mut failed = 7usize;
    for count in [usize::MAX, usize::MAX / 2, isize::MAX as usize / 100] {
        for dim in [2, 3] {
            let (sp, dp) = (states.as_mut_ptr().cast::<f64>(), d.as_ptr());
            let s = if dim == 2 {
                dembond_bond_update_batch_2d(&p, count, sp, dp, dp, null_mut(), &mut failed)
            } else {
                dembond_bond_update_batch_3d(&p, count, sp, dp, dp, null_mut(), &mut failed)
            };
            assert_eq!(s, Status::InvalidParameter, "count {count}, {dim}D");
            assert_eq!(failed, 7, "failed_index untouched");
        }
    }
    assert_eq!(states, [state; 2]);
}

/// A state corrupted in each way that update refuses: every other entry that reads a state
/// refuses it too, with the same status, and writes nothing.
#[test]
fn every_entry_refuses_the_states_that_update_refuses() {
    let (p, good) = softened();
    // The tags of the same law with a kn one ulp larger, and of the linear law.
    let tag_of = |q: &LawParams| {
        let mut s = [0.0; DEMBOND_STATE_LEN];
        let g = common::section31(LawKind::ExponentialSoftening).1;
        assert_eq!(dembond_bond_create(q, &g, s.as_mut_ptr()), Status::Ok);
        s[DEMBOND_SLOT_TAG]
    };
    let other_parameters = tag_of(&LawParams {
        kn: f64::from_bits(p.kn.to_bits() + 1),
        ..p
    });
    let other_law = tag_of(&LawParams {
        law: LawKind::LinearSoftening as u32,
        ..p
    });
    let corruptions = [
        (DEMBOND_SLOT_DAMAGE, 1.5, Status::InvalidState),
        (DEMBOND_SLOT_DAMAGE, -0.1, Status::InvalidState),
        (DEMBOND_SLOT_DAMAGE, f64::NAN, Status::InvalidState),
        (DEMBOND_SLOT_BROKEN, 0.5, Status::InvalidState),
        (
            DEMBOND_SLOT_FORCE_NORMAL,
            f64::INFINITY,
            Status::InvalidState,
        ),
        (DEMBOND_SLOT_FORCE_SHEAR + 2, f64::NAN, Status::InvalidState),
        (
            DEMBOND_SLOT_APPROACH_PLASTIC,
            f64::NEG_INFINITY,
            Status::InvalidState,
        ),
        (DEMBOND_SLOT_AREA, 0.0, Status::InvalidState),
        (DEMBOND_SLOT_AREA, -1.0, Status::InvalidState),
        (DEMBOND_SLOT_TAG, 1.0, Status::InvalidState),
        (
            DEMBOND_SLOT_TAG,
            other_parameters,
            Status::ParameterMismatch,
        ),
        (DEMBOND_SLOT_TAG, other_law, Status::LawMismatch),
    ];
    let normal = [0.0, 0.6, 0.8];
    let d3 = [1e-9, 0.0, 0.0];
    for (slot, value, status) in corruptions {
        let mut bad = good;
        bad[slot] = value;
        let before = common::bits(&bad);
        let (mut r, mut props, mut dir) = Default::default();
        let s = bad.as_mut_ptr();
        let statuses = [
            (
                "update_2d",
                dembond_bond_update_2d(&p, s, -1e-9, 0.0, null_mut()),
            ),
            ("query", dembond_bond_query(&p, s, &mut r)),
            ("properties", dembond_bond_properties(&p, s, &mut props)),
            ("direction", dembond_bond_direction(&p, s, 0.3, &mut dir)),
            (
                "project_shear",
                dembond_bond_project_shear(&p, s, normal.as_ptr()),
            ),
            (
                "project_update_3d",
                dembond_bond_project_update_3d(&p, s, normal.as_ptr(), -1e-9, d3.as_ptr(), &mut r),
            ),
            (
                "project_shear_batch",
                dembond_bond_project_shear_batch(&p, 1, s, normal.as_ptr(), null_mut()),
            ),
        ];
        for (entry, got) in statuses {
            assert_eq!(got, status, "{entry}: slot {slot} = {value}");
        }
        assert_eq!(
            common::bits(&bad),
            before,
            "slot {slot} = {value}: untouched"
        );
    }
}

/// A state is refused by parameters other than its own (each value that gives it its meaning),
/// and accepted with other inversion options.
#[test]
fn a_state_is_refused_by_other_parameters_and_accepted_with_other_inversion_options() {
    let (p, s0) = softened();
    type Change = (&'static str, fn(&mut LawParams));
    let changed: [Change; 7] = [
        ("kn", |q| q.kn *= 1.0 + 1e-15),
        ("ks", |q| q.ks *= 2.0),
        ("tensile_strength", |q| q.tensile_strength *= 1.01),
        ("shear_strength", |q| q.shear_strength *= 0.99),
        ("friction", |q| q.friction = 0.6),
        ("fracture_energy", |q| q.fracture_energy = 26.0),
        ("strength_unit", |q| q.strength_unit = 1),
    ];
    for (name, change) in changed {
        let mut q = p;
        change(&mut q);
        let mut s = s0;
        let mut r = Response::default();
        let status = dembond_bond_update_2d(&q, s.as_mut_ptr(), -1e-9, 0.0, &mut r);
        assert_eq!(status, Status::ParameterMismatch, "{name}");
        assert_eq!(common::bits(&s), common::bits(&s0), "{name}: untouched");
        assert_eq!(
            dembond_bond_query(&q, s.as_ptr(), &mut r),
            Status::ParameterMismatch
        );
    }
    for method in InversionMethod::all() {
        let mut q = p;
        q.inversion = method as u32;
        q.newton_relative_tolerance = 1e-9;
        q.newton_max_iterations = 200;
        let mut s = s0;
        let status = dembond_bond_update_2d(&q, s.as_mut_ptr(), -1e-9, 0.0, null_mut());
        assert_eq!(status, Status::Ok, "{method:?}");
    }
    // The contact bond ignores g_f, so its fingerprint does too.
    let (mut c, _, mut s) = created(LawKind::ContactBond);
    c.fracture_energy = 1.0;
    assert_eq!(
        dembond_bond_update_2d(&c, s.as_mut_ptr(), -1e-9, 0.0, null_mut()),
        Status::Ok
    );
}

/// What create returns OK is a state that update accepts: a force, a strength or an area that
/// overflowed is refused at creation, with the geometry named.
#[test]
fn create_refuses_what_overflowed_and_update_accepts_what_it_makes() {
    let (p, g) = common::section31(LawKind::ExponentialSoftening);
    let mut big_kn = LawParams {
        kn: 1e300,
        ks: 1e300,
        ..p
    };
    big_kn.fracture_energy = 1e300;
    let cases: [(&str, LawParams, Geometry); 4] = [
        (
            "the contact force K_n overlap",
            big_kn,
            Geometry { overlap: 1e10, ..g },
        ),
        (
            "strength sigma A",
            LawParams {
                tensile_strength: 1e300,
                shear_strength: 1e300,
                ..p.with_stress_strengths()
            },
            Geometry::disk_2d(1e10, 1e10, 1e10),
        ),
        ("area 2 R t", p, Geometry::disk_2d(1e300, 1e300, 1e300)),
        (
            "area underflow",
            p,
            Geometry::disk_2d(1e-200, 1e-200, 1e-200),
        ),
    ];
    for (what, params, geometry) in cases {
        let mut state = [7.0; DEMBOND_STATE_LEN];
        let status = dembond_bond_create(&params, &geometry, state.as_mut_ptr());
        assert_eq!(status, Status::InvalidGeometry, "{what}");
        assert_eq!(state, [7.0; DEMBOND_STATE_LEN], "{what}: untouched");
    }
    // Over a wide range of valid inputs, what create makes, update takes.
    for kind in LawKind::all() {
        for scale in [1e-9, 1e-3, 1.0, 1e3, 1e9] {
            let params = LawParams {
                kn: 33e9 * scale,
                ks: 16.5e9 * scale,
                ..common::section31(kind).0
            };
            let geometry = Geometry {
                overlap: 1e-6,
                ..Geometry::disk_2d(5e-3, 5e-3, 1.0)
            };
            match api::create(&params, &geometry) {
                Ok(mut state) => {
                    api::update_2d(&params, &mut state, 0.0, 0.0).expect("update takes it");
                }
                Err(e) => assert_eq!(e.status, Status::SnapBack, "{kind:?} x{scale}: {e}"),
            }
        }
    }
}

#[test]
fn absurd_inversion_options_are_refused() {
    let (p, g) = common::section31(LawKind::ExponentialSoftening);
    let mut state = [0.0; DEMBOND_STATE_LEN];
    for tolerance in [2e-3, 1.0, -1e-9, f64::NAN, f64::INFINITY] {
        let q = LawParams {
            newton_relative_tolerance: tolerance,
            ..p
        };
        assert_eq!(
            dembond_bond_create(&q, &g, state.as_mut_ptr()),
            Status::InvalidParameter,
            "tolerance {tolerance}"
        );
    }
    for cap in [1001, u32::MAX] {
        let q = LawParams {
            newton_max_iterations: cap,
            ..p
        };
        assert_eq!(
            dembond_bond_validate(&q, &g),
            Status::InvalidParameter,
            "cap {cap}"
        );
    }
    let edge = LawParams {
        newton_relative_tolerance: DEMBOND_NEWTON_LOOSEST_RELATIVE_TOLERANCE,
        newton_max_iterations: DEMBOND_NEWTON_MAX_ITERATIONS,
        ..p
    };
    assert_eq!(dembond_bond_validate(&edge, &g), Status::Ok);
}

/// The tolerance is relative to u_e: a bond a million times smaller (stiffer springs, the same
/// strength) inverts Eq. (15) to the same relative accuracy, in the same iterations.
#[test]
fn the_newton_tolerance_scales_with_the_bond() {
    let run = |scale: f64| {
        let (mut p, g) = common::section31(LawKind::ExponentialSoftening);
        p.kn *= scale;
        p.ks *= scale;
        p.fracture_energy /= scale;
        let u_e = 35e3 / p.kn;
        let mut s = api::create(&p, &g).unwrap();
        let mut out = vec![];
        for _ in 0..40 {
            let r = api::update_2d(&p, &mut s, -0.1 * u_e, 0.0).unwrap();
            out.push((r.damage, r.force_normal, r.newton_iterations));
        }
        out
    };
    let (large, small) = (run(1.0), run(1e6));
    for ((d1, f1, i1), (d2, f2, i2)) in large.iter().zip(&small) {
        assert_eq!(i1, i2, "iterations");
        assert!((d1 - d2).abs() <= 1e-12, "D_f {d1} vs {d2}");
        assert!(
            (f1 - f2).abs() <= 1e-9 * f1.abs().max(1.0),
            "F_n {f1} vs {f2}"
        );
    }
    assert!(
        large.iter().any(|(_, _, i)| *i > 2),
        "the inversion iterated"
    );
}

/// A failed bond of a batch keeps its state; its response is that state's (as query gives it)
/// with its status, or zeros with its status where the state is not valid.
#[test]
fn a_failed_bond_of_a_batch_reports_its_untouched_state_and_status() {
    let (p, s) = softened();
    let mut corrupt = s;
    corrupt[DEMBOND_SLOT_DAMAGE] = 2.0;
    let mut states = [s, s, corrupt, s];
    let du_n = [-1e-9, f64::NAN, -1e-9, -1e-9];
    let du_s = [0.0; 4];
    let mut out = [Response::default(); 4];
    let mut failed = 0;
    let status = dembond_bond_update_batch_2d(
        &p,
        4,
        states.as_mut_ptr().cast(),
        du_n.as_ptr(),
        du_s.as_ptr(),
        out.as_mut_ptr(),
        &mut failed,
    );
    assert_eq!((status, failed), (Status::NonFiniteInput, 1));
    let mut q = Response::default();
    assert_eq!(dembond_bond_query(&p, s.as_ptr(), &mut q), Status::Ok);
    assert_eq!(states[1], s, "untouched");
    let expected = Response {
        status: Status::NonFiniteInput as i32,
        ..q
    };
    assert_eq!(out[1], expected);
    assert_eq!(
        out[2],
        Response {
            status: Status::InvalidState as i32,
            ..Response::default()
        }
    );
    for i in [0, 3] {
        assert_eq!(out[i].status, Status::Ok as i32);
        assert!(out[i].damage >= s[DEMBOND_SLOT_DAMAGE]);
    }
}

/// The contact bond breaks where the step's elastic path meets its strength, however long the
/// step: the energy released is S_n²/(2K_n) in tension and S_s²/(2K_s) in shear to round-off,
/// for single openings from 10 u_e to 1e21 u_e (the softening laws dissipate A·g_f there).
#[test]
fn a_huge_single_opening_releases_the_contact_bonds_own_energy() {
    let (p, g) = common::section31(LawKind::ContactBond);
    let (s_n, k_n, k_s) = (35e3, 33e9, 16.5e9);
    let u_e = s_n / k_n;
    for factor in [1e1, 1e3, 1e6, 1e9, 1e12, 1e15, 1e18, 1e21] {
        for (du_n, du_s, exact, which) in [
            (-factor * u_e, 0.0, s_n * s_n / (2.0 * k_n), "normal"),
            (0.0, factor * s_n / k_s, s_n * s_n / (2.0 * k_s), "shear"),
        ] {
            let mut s = api::create(&p, &g).unwrap();
            let r = api::update_2d(&p, &mut s, du_n, du_s).unwrap();
            let released = r.dissipated_normal + r.dissipated_shear;
            assert_eq!(r.broken, 1);
            assert!(
                (released - exact).abs() <= 1e-12 * exact,
                "{which} x{factor:e}: {released} J against {exact} J"
            );
        }
    }
}
