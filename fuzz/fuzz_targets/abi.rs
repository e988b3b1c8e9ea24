//! Fuzz every C entry point the way a host calls them: raw bytes become law parameters, geometry,
//! a state block (as a host might have corrupted it), increments, angles, normals, batch counts,
//! keys and buffer lengths, and sometimes null pointers. Every call must return a status (or its
//! documented value); none may crash, hang or read out of bounds; and an entry that does not
//! return OK must leave the state block as it was, bit for bit.
#![no_main]

use dembond::api::{BondProperties, DirectionLimits, Geometry, LawParams, Response, Status};
use dembond::ffi::*;
use libfuzzer_sys::fuzz_target;
use std::ffi::{c_char, CStr};
use std::mem::size_of;
use std::ptr::{null, null_mut};

/// Copy raw bytes into a plain-data value (all bit patterns of these structs are valid: u32 and
/// f64 fields only).
fn take<T: Copy>(data: &mut &[u8], init: T) -> T {
    let mut v = init;
    let n = size_of::<T>().min(data.len());
    unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), (&mut v as *mut T).cast::<u8>(), n) };
    *data = &data[n..];
    v
}

type Block = [f64; DEMBOND_STATE_LEN];

fn bits(b: &Block) -> [u64; DEMBOND_STATE_LEN] {
    b.map(f64::to_bits)
}

fn valid(s: Status) -> Status {
    assert!(Status::all().contains(&s), "unknown status {s:?}");
    s
}

/// Run `f` on a copy of `state`; where it does not return OK the copy must be unchanged. Keeps
/// the copy as the new state when it does.
fn guarded(state: &mut Block, f: impl FnOnce(*mut f64) -> Status) -> Status {
    let mut copy = *state;
    let s = valid(f(copy.as_mut_ptr()));
    if s == Status::Ok {
        *state = copy;
    } else {
        assert_eq!(bits(&copy), bits(state), "{s:?} wrote the state");
    }
    s
}

fn finite(r: &Response) -> bool {
    r.force_normal.is_finite() && r.force_shear.iter().all(|f| f.is_finite())
}

/// The key lookups with an arbitrary NUL-terminated text and arbitrary ids.
fn keys(data: &mut &[u8]) {
    let len = (take(data, 0u8) as usize).min(data.len());
    let mut text: Vec<u8> = data[..len].iter().copied().filter(|b| *b != 0).collect();
    *data = &data[len..];
    text.push(0);
    let key = text.as_ptr().cast::<c_char>();
    let (mut law, mut method, mut slot) = (0u32, 0u32, 0usize);
    valid(dembond_law_kind_from_key(key, &mut law));
    valid(dembond_inversion_method_from_key(key, &mut method));
    valid(dembond_state_slot_from_key(key, &mut slot));
    valid(dembond_law_kind_from_key(null(), &mut law));
    valid(dembond_state_slot_from_key(key, null_mut()));
    for p in [
        dembond_law_kind_key(take(data, 0u32)),
        dembond_inversion_method_key(take(data, 0u32)),
        dembond_state_slot_key(take(data, 0usize)),
    ] {
        if !p.is_null() {
            assert!(!unsafe { CStr::from_ptr(p) }.to_bytes().is_empty());
        }
    }
    let _ = dembond_status_message(take(data, 0i32));
    let mut buf = [0 as c_char; 64];
    let n = (take(data, 0u8) as usize) % 65;
    let _ = dembond_last_error_message(buf.as_mut_ptr(), n);
    let _ = dembond_last_error_message(null_mut(), n);
    assert_eq!(dembond_abi_version(), DEMBOND_ABI_VERSION);
    assert_eq!(dembond_state_len(), DEMBOND_STATE_LEN);
    assert!(!dembond_version().is_null());
}

/// Single updates, 2D and 3D, with and without a response.
fn updates(data: &mut &[u8], params: &LawParams, state: &mut Block) {
    let mut steps = 0;
    while data.len() >= 32 && steps < 64 {
        let inc: [f64; 4] = take(data, [0.0; 4]);
        let mut r = Response::default();
        let out: *mut Response = if inc[3].to_bits() & 2 == 0 { &mut r } else { null_mut() };
        let s = if inc[3].to_bits() & 1 == 0 {
            guarded(state, |st| dembond_bond_update_2d(params, st, inc[0], inc[1], out))
        } else {
            guarded(state, |st| {
                dembond_bond_update_3d(params, st, inc[0], inc[1..].as_ptr(), out)
            })
        };
        if s == Status::Ok && !out.is_null() {
            assert!(finite(&r));
            assert_eq!(r.status, 0);
        }
        steps += 1;
    }
}

/// The batches: counts the arrays have, and counts that no array can have.
fn batches(data: &mut &[u8], params: &LawParams, state: &Block) {
    let mut states = [*state; 3];
    let before = states;
    let dn: [f64; 3] = take(data, [1e-9, f64::NAN, -1e-9]);
    let ds: [f64; 9] = take(data, [0.0; 9]);
    let pick = take(data, 0u8);
    let count = match pick % 6 {
        k @ 0..=3 => k as usize,
        4 => usize::MAX,
        _ => isize::MAX as usize / 8,
    };
    let mut out = [Response::default(); 3];
    let mut failed = usize::MAX;
    let o = if pick & 8 == 0 { out.as_mut_ptr() } else { null_mut() };
    let s = valid(if pick & 16 == 0 {
        let sp = states.as_mut_ptr().cast();
        dembond_bond_update_batch_2d(params, count, sp, dn.as_ptr(), ds.as_ptr(), o, &mut failed)
    } else {
        let sp = states.as_mut_ptr().cast();
        dembond_bond_update_batch_3d(params, count, sp, dn.as_ptr(), ds.as_ptr(), o, &mut failed)
    });
    if count > 3 {
        assert_ne!(s, Status::Ok);
        assert_eq!(bits(&states[0]), bits(&before[0]));
        return;
    }
    if !o.is_null() {
        for i in 0..count {
            if out[i].status != 0 {
                assert_eq!(bits(&states[i]), bits(&before[i]), "failed bond {i} written");
            } else {
                assert!(finite(&out[i]));
            }
        }
    }
}

/// The readers and the shear projection.
fn readers(data: &mut &[u8], params: &LawParams, state: &mut Block) {
    let mut r = Response::default();
    if valid(dembond_bond_query(params, state.as_ptr(), &mut r)) == Status::Ok {
        assert!(finite(&r));
    }
    let mut props = BondProperties::default();
    valid(dembond_bond_properties(params, state.as_ptr(), &mut props));
    let mut limits = DirectionLimits::default();
    let alpha = take(data, 0.3f64);
    valid(dembond_bond_direction(params, state.as_ptr(), alpha, &mut limits));
    valid(dembond_bond_direction(params, state.as_ptr(), alpha, null_mut()));
    let normal: [f64; 3] = take(data, [0.0, 0.0, 1.0]);
    guarded(state, |st| dembond_bond_project_shear(params, st, normal.as_ptr()));
    guarded(state, |st| dembond_bond_project_shear(null(), st, normal.as_ptr()));
    projections(data, params, state);
}

/// The fused projection and update (the two calls' result in turn, bit for bit, or an error and
/// the state untouched) and the batched projection (each bond as its single call leaves it).
fn projections(data: &mut &[u8], params: &LawParams, state: &mut Block) {
    let normal: [f64; 3] = take(data, [0.6, 0.0, 0.8]);
    let du_n = take(data, -1e-9f64);
    let du_s: [f64; 3] = take(data, [1e-9, 0.0, 0.0]);
    let mut two = *state;
    let two_ok = dembond_bond_project_shear(params, two.as_mut_ptr(), normal.as_ptr()) == Status::Ok
        && dembond_bond_update_3d(params, two.as_mut_ptr(), du_n, du_s.as_ptr(), null_mut())
            == Status::Ok;
    let mut r = Response::default();
    let pick = take(data, 0u8);
    let o = if pick & 1 == 0 { &mut r as *mut Response } else { null_mut() };
    let (n, d) = (normal.as_ptr(), du_s.as_ptr());
    let s = guarded(state, |st| dembond_bond_project_update_3d(params, st, n, du_n, d, o));
    assert_eq!(s == Status::Ok, two_ok, "fused {s:?}");
    if s == Status::Ok {
        assert_eq!(bits(state), bits(&two), "fused against the two calls");
    }
    let mut states = [*state; 2];
    let before = states;
    let normals: [f64; 6] = take(data, [0.0, 0.0, 1.0, 0.0, 1.0, 0.0]);
    let count = match (pick >> 1) % 5 {
        k @ 0..=2 => k as usize,
        3 => usize::MAX,
        _ => isize::MAX as usize / 8,
    };
    let mut failed = usize::MAX;
    let sp = states.as_mut_ptr().cast();
    let s = valid(dembond_bond_project_shear_batch(params, count, sp, normals.as_ptr(), &mut failed));
    if count > 2 {
        assert_ne!(s, Status::Ok);
        assert_eq!(states.map(|b| bits(&b)), before.map(|b| bits(&b)));
        return;
    }
    for i in 0..count {
        let mut one = before[i];
        dembond_bond_project_shear(params, one.as_mut_ptr(), normals[3 * i..].as_ptr());
        assert_eq!(bits(&states[i]), bits(&one), "batched bond {i}");
    }
}

fuzz_target!(|bytes: &[u8]| {
    let mut data = bytes;
    let mode = take(&mut data, 0u8);
    // Start from plausible values half of the time, so the fuzzer also reaches the law code.
    let law = [1, 2, 3][(mode >> 4) as usize % 3];
    let mut base = LawParams::new(
        dembond::laws::LawKind::from_id(law).unwrap(),
        33e9,
        16.5e9,
        35e3,
        35e3,
        0.5,
        25.0,
    );
    base.inversion = (mode >> 6) as u32 % 5;
    let params = if mode & 1 == 0 { take(&mut data, base) } else { base };
    let geo0 = Geometry::disk_2d(5e-3, 5e-3, 1.0);
    let geometry = if mode & 2 == 0 { take(&mut data, geo0) } else { geo0 };
    let mut state: Block = [0.0; DEMBOND_STATE_LEN];
    let created = guarded(&mut state, |st| dembond_bond_create(&params, &geometry, st));
    if created == Status::Ok {
        let mut r = Response::default();
        assert_eq!(dembond_bond_query(&params, state.as_ptr(), &mut r), Status::Ok);
    }
    if mode & 4 != 0 || created != Status::Ok {
        state = take(&mut data, state); // a state a host corrupted
    }
    valid(dembond_bond_validate(&params, &geometry));
    let (mut lo, mut hi) = (0.0, 0.0);
    valid(dembond_admissible_radius(&params, &geometry, &mut lo, &mut hi));
    keys(&mut data);
    updates(&mut data, &params, &mut state);
    batches(&mut data, &params, &state);
    readers(&mut data, &params, &mut state);
});
