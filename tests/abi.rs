//! The C entry points, called as a host calls them: statuses, messages, and the state left
//! untouched by every bad input.

mod common;

use dembond::api::{AreaKind, Geometry, LawParams, Response, Status, ABI_VERSION};
use dembond::ffi::*;
use dembond::laws::LawKind;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

fn last_error() -> String {
    let mut buf = vec![0 as std::ffi::c_char; 1024];
    let needed = dembond_last_error_message(buf.as_mut_ptr(), buf.len());
    let text = unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    assert_eq!(needed, text.len() + 1);
    text
}

fn created(kind: LawKind) -> (LawParams, Geometry, [f64; DEMBOND_STATE_LEN]) {
    let (p, g) = common::section31(kind);
    let mut state = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(dembond_bond_create(&p, &g, state.as_mut_ptr()), Status::Ok);
    (p, g, state)
}

#[test]
fn version_and_sizes() {
    assert_eq!(dembond_abi_version(), ABI_VERSION);
    assert_eq!(dembond_abi_version(), DEMBOND_ABI_VERSION);
    assert_eq!(dembond_state_len(), DEMBOND_STATE_LEN);
    assert_eq!(DEMBOND_STATE_LEN, 16);
    let v = unsafe { CStr::from_ptr(dembond_version()) }
        .to_str()
        .unwrap();
    assert_eq!(v, env!("CARGO_PKG_VERSION"));
    for s in Status::all() {
        let m = unsafe { CStr::from_ptr(dembond_status_message(s as i32)) };
        assert!(!m.to_bytes().is_empty());
    }
    let m = unsafe { CStr::from_ptr(dembond_status_message(12345)) };
    assert_eq!(m.to_str().unwrap(), "unknown status code");
}

#[test]
fn null_pointers_are_refused_by_name() {
    let (p, g, mut state) = created(LawKind::ExponentialSoftening);
    let sp = state.as_mut_ptr();
    assert_eq!(dembond_bond_create(null(), &g, sp), Status::NullPointer);
    assert!(last_error().contains("params"));
    assert_eq!(dembond_bond_create(&p, null(), sp), Status::NullPointer);
    assert!(last_error().contains("geometry"));
    assert_eq!(dembond_bond_create(&p, &g, null_mut()), Status::NullPointer);
    assert!(last_error().contains("state"));
    assert_eq!(
        dembond_bond_update_2d(&p, null_mut(), 0.0, 0.0, null_mut()),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_update_3d(&p, sp, 0.0, null(), null_mut()),
        Status::NullPointer
    );
    assert!(last_error().contains("du_s"));
    assert_eq!(dembond_bond_query(&p, sp, null_mut()), Status::NullPointer);
    let mut lo = 0.0;
    assert_eq!(
        dembond_admissible_radius(&p, &g, &mut lo, null_mut()),
        Status::NullPointer
    );
    assert_eq!(
        dembond_bond_project_shear(&p, sp, null()),
        Status::NullPointer
    );
    let dn = [0.0];
    assert_eq!(
        dembond_bond_update_batch_2d(
            &p,
            1,
            null_mut(),
            dn.as_ptr(),
            dn.as_ptr(),
            null_mut(),
            null_mut()
        ),
        Status::NullPointer
    );
    // A null response pointer is allowed for updates.
    assert_eq!(
        dembond_bond_update_2d(&p, sp, -1e-9, 0.0, null_mut()),
        Status::Ok
    );
    assert_eq!(last_error(), "", "success clears the message");
}

#[test]
fn non_finite_increments_leave_the_state_untouched() {
    for kind in LawKind::all() {
        let (p, _, mut state) = created(kind);
        let mut r = Response::default();
        assert_eq!(
            dembond_bond_update_2d(&p, state.as_mut_ptr(), -1e-6, 1e-7, &mut r),
            Status::Ok
        );
        let before = common::bits(&state);
        for (dn, ds) in [
            (f64::NAN, 0.0),
            (0.0, f64::INFINITY),
            (f64::NEG_INFINITY, 1.0),
        ] {
            let s = dembond_bond_update_2d(&p, state.as_mut_ptr(), dn, ds, &mut r);
            assert_eq!(s, Status::NonFiniteInput);
            assert_eq!(common::bits(&state), before, "{kind:?}: state untouched");
            let d3 = [0.0, f64::NAN, 0.0];
            let s = dembond_bond_update_3d(&p, state.as_mut_ptr(), 0.0, d3.as_ptr(), &mut r);
            assert_eq!(s, Status::NonFiniteInput);
            assert_eq!(common::bits(&state), before);
        }
        assert!(last_error().contains("finite"));
        // Finite but absurd increments whose forces overflow: refused the same way.
        for (dn, ds) in [(1e300, 0.0), (0.0, -1e300), (1e160, 1e160)] {
            let s = dembond_bond_update_2d(&p, state.as_mut_ptr(), dn, ds, &mut r);
            assert_eq!(s, Status::NonFiniteInput, "{kind:?}: {dn} {ds}");
            assert_eq!(common::bits(&state), before, "{kind:?}: state untouched");
        }
        assert!(last_error().contains("overflows"));
    }
}

#[test]
fn bad_parameters_and_geometry_get_their_status_and_touch_nothing() {
    let (good, geo, mut state) = created(LawKind::ExponentialSoftening);
    let before = common::bits(&state);
    let mut cases: Vec<(LawParams, Status, &str)> = Vec::new();
    for (key, bad) in [("kn", 0.0), ("kn", -1.0), ("ks", 0.0), ("ks", f64::NAN)] {
        let mut p = good;
        if key == "kn" {
            p.kn = bad
        } else {
            p.ks = bad
        }
        cases.push((p, Status::InvalidParameter, key));
    }
    for bad in [0.0, -35e3, f64::INFINITY] {
        let mut p = good;
        p.tensile_strength = bad;
        cases.push((p, Status::InvalidParameter, "tensile_strength"));
        let mut p = good;
        p.shear_strength = bad;
        cases.push((p, Status::InvalidParameter, "shear_strength"));
        let mut p = good;
        p.fracture_energy = bad;
        cases.push((p, Status::InvalidParameter, "fracture_energy"));
    }
    let mut p = good;
    p.friction = -0.1;
    cases.push((p, Status::InvalidParameter, "friction"));
    let mut p = good;
    p.law = 7;
    cases.push((p, Status::UnknownLaw, "law"));
    for (p, status, key) in cases {
        let mut fresh = [0.0; DEMBOND_STATE_LEN];
        assert_eq!(
            dembond_bond_create(&p, &geo, fresh.as_mut_ptr()),
            status,
            "{key}"
        );
        assert!(last_error().contains(key), "{key}: {}", last_error());
        assert_eq!(
            fresh, [0.0; DEMBOND_STATE_LEN],
            "create leaves the block untouched"
        );
        let s = dembond_bond_update_2d(&p, state.as_mut_ptr(), -1e-6, 0.0, null_mut());
        assert_eq!(s, status, "{key}");
        assert_eq!(common::bits(&state), before, "{key}: state untouched");
    }
    // The contact bond needs no fracture energy.
    let mut brittle = good;
    brittle.law = LawKind::ContactBond as u32;
    brittle.fracture_energy = 0.0;
    assert_eq!(dembond_bond_validate(&brittle, &geo), Status::Ok);

    let mut geometries: Vec<(Geometry, &str)> = Vec::new();
    for bad in [0.0, -5e-3, f64::NAN] {
        let mut g = geo;
        g.radius_1 = bad;
        geometries.push((g, "radius_1"));
        let mut g = geo;
        g.radius_2 = bad;
        geometries.push((g, "radius_2"));
        let mut g = geo;
        g.thickness = bad;
        geometries.push((g, "thickness"));
        let mut g = geo;
        g.area_kind = AreaKind::Given as u32;
        g.area = bad;
        geometries.push((g, "area"));
    }
    let mut g = geo;
    g.area_kind = 9;
    geometries.push((g, "area_kind"));
    for (g, key) in geometries {
        let mut fresh = [0.0; DEMBOND_STATE_LEN];
        assert_eq!(
            dembond_bond_create(&good, &g, fresh.as_mut_ptr()),
            Status::InvalidGeometry
        );
        assert!(last_error().contains(key), "{key}: {}", last_error());
        assert_eq!(fresh, [0.0; DEMBOND_STATE_LEN]);
    }
}

#[test]
fn snap_back_status_names_the_admissible_radius() {
    let p = LawParams::new(
        LawKind::ExponentialSoftening,
        32e9,
        16e9,
        2.1e6,
        2.1e6,
        0.5,
        40.0,
    )
    .with_stress_strengths();
    let g = Geometry::disk_2d(1.0, 1.0, 1.0); // absurdly large radius
    let mut fresh = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(
        dembond_bond_create(&p, &g, fresh.as_mut_ptr()),
        Status::SnapBack
    );
    let message = last_error();
    let (mut lo, mut hi) = (0.0, 0.0);
    assert_eq!(
        dembond_admissible_radius(&p, &g, &mut lo, &mut hi),
        Status::Ok
    );
    // R < K g_f / (t σ²) for the shear spring (the smaller K).
    assert!((hi - 16e9 * 40.0 / (2.1e6f64 * 2.1e6)).abs() < 1e-9 * hi);
    assert!(message.contains(&format!("{hi:.6e}")), "{message}");
    assert_eq!(fresh, [0.0; DEMBOND_STATE_LEN]);
    // The paper's tension specimen radii (1.0–1.6 mm) are admissible.
    assert!(hi > 1.6e-3);
}

#[test]
fn corrupted_or_foreign_state_is_refused() {
    let (p, _, state) = created(LawKind::ExponentialSoftening);
    let mut r = Response::default();
    let mut zero = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(
        dembond_bond_update_2d(&p, zero.as_mut_ptr(), 0.0, 0.0, &mut r),
        Status::InvalidState
    );
    for (slot, value) in [
        (DEMBOND_SLOT_DAMAGE, 1.5),
        (DEMBOND_SLOT_DAMAGE, f64::NAN),
        (DEMBOND_SLOT_BROKEN, 0.5),
        (DEMBOND_SLOT_FORCE_NORMAL, f64::INFINITY),
        (8, -1.0), // strength
    ] {
        let mut bad = state;
        bad[slot] = value;
        let before = common::bits(&bad);
        let s = dembond_bond_update_2d(&p, bad.as_mut_ptr(), -1e-9, 0.0, &mut r);
        assert_eq!(s, Status::InvalidState, "slot {slot} = {value}");
        assert_eq!(common::bits(&bad), before);
    }
    let mut other = p;
    other.law = LawKind::LinearSoftening as u32;
    let mut st = state;
    assert_eq!(
        dembond_bond_update_2d(&other, st.as_mut_ptr(), 0.0, 0.0, &mut r),
        Status::LawMismatch
    );
    assert_eq!(st, state);
}

#[test]
fn batch_processes_every_bond_and_reports_the_first_failure() {
    let (p, _, one) = created(LawKind::ExponentialSoftening);
    let n = 8;
    let mut states = vec![one; n];
    let du_n: Vec<f64> = (0..n)
        .map(|i| if i == 5 { f64::NAN } else { -1e-7 * i as f64 })
        .collect();
    let du_s = vec![2e-8; n];
    let mut out = vec![Response::default(); n];
    let mut failed = usize::MAX;
    let s = dembond_bond_update_batch_2d(
        &p,
        n,
        states.as_mut_ptr().cast(),
        du_n.as_ptr(),
        du_s.as_ptr(),
        out.as_mut_ptr(),
        &mut failed,
    );
    assert_eq!(s, Status::NonFiniteInput);
    assert_eq!(failed, 5);
    assert!(last_error().starts_with("bond 5:"));
    assert_eq!(states[5], one, "the bad bond is untouched");
    for i in [0, 1, 2, 3, 4, 6, 7] {
        let mut single = one;
        let r = dembond::api::update_2d(&p, &mut single, du_n[i], du_s[i]).unwrap();
        assert_eq!(states[i], single);
        assert_eq!(out[i], r);
    }
    // 3D batch with shear on x equals the 2D batch.
    let mut states3 = vec![one; n];
    let du_s3: Vec<f64> = (0..n).flat_map(|_| [2e-8, 0.0, 0.0]).collect();
    let s = dembond_bond_update_batch_3d(
        &p,
        n,
        states3.as_mut_ptr().cast(),
        du_n.as_ptr(),
        du_s3.as_ptr(),
        null_mut(),
        null_mut(),
    );
    assert_eq!(s, Status::NonFiniteInput);
    assert_eq!(states3, states);
}

#[test]
fn query_and_shear_projection() {
    let (p, _, mut state) = created(LawKind::ContactBond);
    let d = [1e-7, 0.0, 0.0];
    let mut r = Response::default();
    assert_eq!(
        dembond_bond_update_3d(&p, state.as_mut_ptr(), 0.0, d.as_ptr(), &mut r),
        Status::Ok
    );
    let mut q = Response::default();
    assert_eq!(dembond_bond_query(&p, state.as_ptr(), &mut q), Status::Ok);
    assert_eq!(q.force_shear, r.force_shear);
    assert_eq!(q.elastic_energy, r.elastic_energy);
    // Turn the normal by 30° in the x–z plane: the shear force stays tangent, same magnitude.
    let a = 30f64.to_radians();
    let normal = [a.sin(), 0.0, a.cos()];
    assert_eq!(
        dembond_bond_project_shear(&p, state.as_mut_ptr(), normal.as_ptr()),
        Status::Ok
    );
    assert_eq!(dembond_bond_query(&p, state.as_ptr(), &mut q), Status::Ok);
    let f = q.force_shear;
    let dot = f[0] * normal[0] + f[1] * normal[1] + f[2] * normal[2];
    let mag = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    assert!(dot.abs() < 1e-9 * mag);
    assert!((mag - r.force_shear[0]).abs() < 1e-9 * mag);
    let bad = [0.0, 0.0, 0.0];
    assert_eq!(
        dembond_bond_project_shear(&p, state.as_mut_ptr(), bad.as_ptr()),
        Status::NonFiniteInput
    );
}

/// A 3D host's step: the normal turns a little each step while the bond is sheared, opened
/// past its peak, broken and pressed shut again. `dembond_bond_project_update_3d` gives the two calls' results in
/// turn bit for bit (state and response), and the batched projection each single one's, for
/// every law.
#[test]
fn the_fused_and_batched_projections_are_the_single_calls_bit_for_bit() {
    for kind in LawKind::all() {
        let (p, g) = common::section31(kind);
        let mut two = [0.0; DEMBOND_STATE_LEN];
        assert_eq!(dembond_bond_create(&p, &g, two.as_mut_ptr()), Status::Ok);
        let mut fused = two;
        let u_e = 35e3 / 33e9;
        let mut broke = false;
        for k in 0..400 {
            // Tilt the normal by 0.5° a step about x; shear by u_e/100 a step; open by u_e/8 a
            // step, by 10 u_e from step 300 (to break), then close by 20 u_e from step 350 (a
            // broken bond in compression slides with friction).
            let a = (0.5 * k as f64).to_radians();
            let normal = [0.0, a.sin(), a.cos()];
            let du_n = match k {
                0..300 => -u_e / 8.0,
                300..350 => -10.0 * u_e,
                _ => 20.0 * u_e,
            };
            let du_s = [u_e / 100.0, -u_e / 300.0 * a.cos(), u_e / 300.0 * a.sin()];
            let (mut r2, mut rf) = (Response::default(), Response::default());
            let s2 = dembond_bond_project_shear(&p, two.as_mut_ptr(), normal.as_ptr());
            assert_eq!(s2, Status::Ok, "{kind:?} step {k}");
            let s2 = dembond_bond_update_3d(&p, two.as_mut_ptr(), du_n, du_s.as_ptr(), &mut r2);
            let sf = dembond_bond_project_update_3d(
                &p,
                fused.as_mut_ptr(),
                normal.as_ptr(),
                du_n,
                du_s.as_ptr(),
                &mut rf,
            );
            assert_eq!((s2, sf), (Status::Ok, Status::Ok), "{kind:?} step {k}");
            assert_eq!(
                common::bits(&fused),
                common::bits(&two),
                "{kind:?} step {k}"
            );
            assert_eq!(rf, r2, "{kind:?} step {k}: response");
            // A batch of three copies of the state, each projected as one single call does.
            let normals = [normal, normal, normal].concat();
            let mut batched = [two; 3];
            let mut single = two;
            assert_eq!(
                dembond_bond_project_shear(&p, single.as_mut_ptr(), normal.as_ptr()),
                Status::Ok
            );
            let mut failed = 99;
            let sb = dembond_bond_project_shear_batch(
                &p,
                3,
                batched.as_mut_ptr().cast(),
                normals.as_ptr(),
                &mut failed,
            );
            assert_eq!((sb, failed), (Status::Ok, 99), "{kind:?} step {k}");
            for b in &batched {
                assert_eq!(common::bits(b), common::bits(&single), "{kind:?} step {k}");
            }
            broke |= r2.broken == 1;
        }
        assert!(broke, "{kind:?}: the bond broke within the steps");
        assert_eq!(last_error(), "");
    }
}

/// Without a response the fused entry leaves the same state as with one.
#[test]
fn the_fused_projection_without_a_response_leaves_the_same_state() {
    let (p, g) = common::section31(LawKind::ExponentialSoftening);
    let mut a = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(dembond_bond_create(&p, &g, a.as_mut_ptr()), Status::Ok);
    let mut b = a;
    let mut r = Response::default();
    for k in 0..200 {
        let t = 0.01 * k as f64;
        let normal = [t.sin(), 0.0, t.cos()];
        let du_s = [2e-9, 1e-9, -1e-9];
        let sa = dembond_bond_project_update_3d(
            &p,
            a.as_mut_ptr(),
            normal.as_ptr(),
            -3e-8,
            du_s.as_ptr(),
            &mut r,
        );
        let sb = dembond_bond_project_update_3d(
            &p,
            b.as_mut_ptr(),
            normal.as_ptr(),
            -3e-8,
            du_s.as_ptr(),
            null_mut(),
        );
        assert_eq!((sa, sb), (Status::Ok, Status::Ok));
        assert_eq!(common::bits(&a), common::bits(&b), "step {k}");
    }
    assert!(r.damage > 0.0, "softened: D_f = {}", r.damage);
}
