//! Fuzz the C entry points the way a host calls them: raw bytes become law parameters, geometry,
//! a state block (as a host might have corrupted it) and increments. Every call must return a
//! status; none may crash, hang or read out of bounds.
#![no_main]

use dembond::api::{Geometry, LawParams, Response, Status};
use dembond::ffi::*;
use libfuzzer_sys::fuzz_target;
use std::mem::size_of;

/// Copy raw bytes into a plain-data value (all bit patterns of these structs are valid: u32 and
/// f64 fields only).
fn take<T: Copy>(data: &mut &[u8], init: T) -> T {
    let mut v = init;
    let n = size_of::<T>().min(data.len());
    unsafe { std::ptr::copy_nonoverlapping(data.as_ptr(), (&mut v as *mut T).cast::<u8>(), n) };
    *data = &data[n..];
    v
}

fuzz_target!(|bytes: &[u8]| {
    let mut data = bytes;
    let mode = take(&mut data, 0u8);
    // Start from plausible values half of the time, so the fuzzer also reaches the law code.
    let base = LawParams::new(
        dembond::laws::LawKind::ExponentialSoftening,
        33e9,
        16.5e9,
        35e3,
        35e3,
        0.5,
        25.0,
    );
    let params = if mode & 1 == 0 {
        take(&mut data, base)
    } else {
        base
    };
    let geo0 = Geometry::disk_2d(5e-3, 5e-3, 1.0);
    let geometry = if mode & 2 == 0 {
        take(&mut data, geo0)
    } else {
        geo0
    };
    let mut state = [0.0f64; DEMBOND_STATE_LEN];
    let created = dembond_bond_create(&params, &geometry, state.as_mut_ptr());
    if mode & 4 != 0 || created != Status::Ok {
        state = take(&mut data, state); // a state a host corrupted
    }
    let _ = dembond_bond_validate(&params, &geometry);
    let (mut lo, mut hi) = (0.0, 0.0);
    let _ = dembond_admissible_radius(&params, &geometry, &mut lo, &mut hi);
    let mut r = Response::default();
    let mut steps = 0;
    while data.len() >= 16 && steps < 64 {
        let inc: [f64; 4] = take(&mut data, [0.0; 4]);
        let s = if inc[3].to_bits() & 1 == 0 {
            dembond_bond_update_2d(&params, state.as_mut_ptr(), inc[0], inc[1], &mut r)
        } else {
            dembond_bond_update_3d(
                &params,
                state.as_mut_ptr(),
                inc[0],
                inc[1..].as_ptr(),
                &mut r,
            )
        };
        assert!(Status::all().contains(&s));
        if s == Status::Ok {
            assert!(r.force_normal.is_finite() && r.force_shear.iter().all(|f| f.is_finite()));
        }
        steps += 1;
    }
    let mut states = [state; 3];
    let dn = [1e-9, f64::NAN, -1e-9];
    let ds = [0.0; 9];
    let mut failed = 0usize;
    let mut out = [Response::default(); 3];
    let s = dembond_bond_update_batch_3d(
        &params,
        3,
        states.as_mut_ptr().cast(),
        dn.as_ptr(),
        ds.as_ptr(),
        out.as_mut_ptr(),
        &mut failed,
    );
    assert!(Status::all().contains(&s));
    let _ = dembond_bond_query(&params, state.as_ptr(), &mut r);
    let normal: [f64; 3] = take(&mut data, [0.0, 0.0, 1.0]);
    let _ = dembond_bond_project_shear(state.as_mut_ptr(), normal.as_ptr());
    let mut buf = [0 as std::ffi::c_char; 64];
    let _ = dembond_last_error_message(buf.as_mut_ptr(), buf.len());
    let _ = dembond_status_message(take(&mut data, 0i32));
});
