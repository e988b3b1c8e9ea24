//! The C ABI: a thin layer over [`crate::api`]. Every export checks its pointers, catches any
//! panic (none may cross into the host), records a readable message for
//! `dembond_last_error_message`, and returns a [`Status`]. On any error the bond state is left
//! untouched.
//!
//! Pointer contract (for C callers): every pointer is either null, which is refused with
//! `DEMBOND_STATUS_NULL_POINTER`, or points to valid memory of the documented size. The functions
//! are plain `extern "C"` rather than `unsafe` so that the Rust tests call them as C does.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::api::{self, Geometry, LawParams, Response, Status};
use crate::state::{slot, STATE_LEN};
use std::cell::RefCell;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// ABI version of this library; compare with `dembond_abi_version()` at run time.
pub const DEMBOND_ABI_VERSION: u32 = 2;
/// Number of doubles in one bond state block.
pub const DEMBOND_STATE_LEN: usize = 16;
/// Slot of the normal force F_n (N, compression positive) in the state block.
pub const DEMBOND_SLOT_FORCE_NORMAL: usize = 1;
/// First of the three slots of the shear force vector (N).
pub const DEMBOND_SLOT_FORCE_SHEAR: usize = 2;
/// Slot of the damage D_f.
pub const DEMBOND_SLOT_DAMAGE: usize = 6;
/// Slot of the broken flag (0 or 1).
pub const DEMBOND_SLOT_BROKEN: usize = 7;
/// Slot of the fracture energy dissipated by the normal spring (J).
pub const DEMBOND_SLOT_DISSIPATED_NORMAL: usize = 11;
/// Slot of the fracture energy dissipated by the shear spring (J).
pub const DEMBOND_SLOT_DISSIPATED_SHEAR: usize = 12;
/// Slot of the friction work (J).
pub const DEMBOND_SLOT_FRICTION_WORK: usize = 13;

const _: () = {
    assert!(DEMBOND_ABI_VERSION == api::ABI_VERSION);
    assert!(DEMBOND_STATE_LEN == STATE_LEN);
    assert!(DEMBOND_SLOT_FORCE_NORMAL == slot::FORCE_NORMAL);
    assert!(DEMBOND_SLOT_FORCE_SHEAR == slot::FORCE_SHEAR);
    assert!(DEMBOND_SLOT_DAMAGE == slot::DAMAGE);
    assert!(DEMBOND_SLOT_BROKEN == slot::BROKEN);
    assert!(DEMBOND_SLOT_DISSIPATED_NORMAL == slot::DISSIPATED_NORMAL);
    assert!(DEMBOND_SLOT_DISSIPATED_SHEAR == slot::DISSIPATED_SHEAR);
    assert!(DEMBOND_SLOT_FRICTION_WORK == slot::FRICTION_WORK);
};

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

fn remember(message: &str) {
    LAST_ERROR.with(|e| {
        let mut e = e.borrow_mut();
        e.clear();
        e.push_str(message);
    });
}

fn fail(e: api::Error) -> Status {
    remember(&e.message);
    e.status
}

fn null(name: &str) -> Status {
    remember(&format!("{name} is null"));
    Status::NullPointer
}

/// Run `body` with every panic turned into `Status::Panic`; clear the last error on success.
macro_rules! guard {
    ($body:expr) => {{
        let outcome = catch_unwind(AssertUnwindSafe(|| -> Status { $body }));
        match outcome {
            Ok(Status::Ok) => {
                remember("");
                Status::Ok
            }
            Ok(status) => status,
            Err(_) => {
                remember("internal error: a panic was caught at the dembond ABI boundary");
                Status::Panic
            }
        }
    }};
}

/// Dereference a pointer argument or return `NullPointer` naming it.
macro_rules! arg {
    ($ptr:ident) => {
        match unsafe { $ptr.as_ref() } {
            Some(v) => v,
            None => return null(stringify!($ptr)),
        }
    };
    (mut $ptr:ident) => {
        match unsafe { $ptr.as_mut() } {
            Some(v) => v,
            None => return null(stringify!($ptr)),
        }
    };
}

/// View `state` as one block of `DEMBOND_STATE_LEN` doubles.
macro_rules! state_block {
    ($ptr:ident) => {
        match unsafe { ($ptr as *mut [f64; STATE_LEN]).as_mut() } {
            Some(v) => v,
            None => return null(stringify!($ptr)),
        }
    };
}

/// The ABI version of the loaded library (`DEMBOND_ABI_VERSION` of its header).
#[no_mangle]
pub extern "C" fn dembond_abi_version() -> u32 {
    DEMBOND_ABI_VERSION
}

/// The number of doubles in one state block (`DEMBOND_STATE_LEN`).
#[no_mangle]
pub extern "C" fn dembond_state_len() -> usize {
    STATE_LEN
}

/// The library version as a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn dembond_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// A static description of a status code (never null).
#[no_mangle]
pub extern "C" fn dembond_status_message(status: i32) -> *const c_char {
    match Status::all().iter().find(|s| **s as i32 == status) {
        Some(s) => s.c_description().as_ptr(),
        None => c"unknown status code".as_ptr(),
    }
}

/// Copy the message of the last failed call on this thread into `buf` (NUL-terminated, truncated
/// to `len`). Returns the length the full message needs, including the NUL. An empty message
/// means the last call succeeded.
#[no_mangle]
pub extern "C" fn dembond_last_error_message(buf: *mut c_char, len: usize) -> usize {
    LAST_ERROR.with(|e| {
        let e = e.borrow();
        let bytes = e.as_bytes();
        if !buf.is_null() && len > 0 {
            let n = bytes.len().min(len - 1);
            // SAFETY: the caller gives a buffer of `len` bytes; we write n + 1 <= len of them.
            unsafe {
                std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf.cast::<u8>(), n);
                *buf.add(n) = 0;
            }
        }
        bytes.len() + 1
    })
}

/// Check the parameters and geometry of a bond without creating it (snap-back included).
#[no_mangle]
pub extern "C" fn dembond_bond_validate(
    params: *const LawParams,
    geometry: *const Geometry,
) -> Status {
    guard!({
        let (p, g) = (arg!(params), arg!(geometry));
        api::bond_strength(p, g).map_or_else(fail, |_| Status::Ok)
    })
}

/// Create a bond: validate the law and geometry and fill `state` (`DEMBOND_STATE_LEN` doubles).
#[no_mangle]
pub extern "C" fn dembond_bond_create(
    params: *const LawParams,
    geometry: *const Geometry,
    state: *mut f64,
) -> Status {
    guard!({
        let (p, g, s) = (arg!(params), arg!(geometry), state_block!(state));
        match api::create(p, g) {
            Ok(block) => {
                *s = block;
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

/// The admissible range of bond radii (m) for these parameters (snap-back, section 2.3): the
/// smallest in `*radius_min` (0 when none), the largest in `*radius_max` (infinity when none).
#[no_mangle]
pub extern "C" fn dembond_admissible_radius(
    params: *const LawParams,
    geometry: *const Geometry,
    radius_min: *mut f64,
    radius_max: *mut f64,
) -> Status {
    guard!({
        let (p, g) = (arg!(params), arg!(geometry));
        let (lo, hi) = (arg!(mut radius_min), arg!(mut radius_max));
        match api::admissible_radius(p, g) {
            Ok((a, b)) => {
                (*lo, *hi) = (a, b);
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

fn write_response(out: *mut Response, r: Response) {
    if let Some(o) = unsafe { out.as_mut() } {
        *o = r;
    }
}

/// Update a 2D bond by the normal increment `du_n` (m, compression positive) and the shear
/// increment `du_s` (m). `out` may be null.
#[no_mangle]
pub extern "C" fn dembond_bond_update_2d(
    params: *const LawParams,
    state: *mut f64,
    du_n: f64,
    du_s: f64,
    out: *mut Response,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_block!(state));
        if out.is_null() {
            // No response wanted: skip building it (the elastic energy and the copies).
            return api::advance(p, s, du_n, [du_s, 0.0, 0.0]).map_or_else(fail, |_| Status::Ok);
        }
        match api::update_2d(p, s, du_n, du_s) {
            Ok(r) => {
                write_response(out, r);
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

/// Update a 3D bond by `du_n` (m) and the shear increment vector `du_s[3]` (m, in the tangent
/// plane). `out` may be null.
#[no_mangle]
pub extern "C" fn dembond_bond_update_3d(
    params: *const LawParams,
    state: *mut f64,
    du_n: f64,
    du_s: *const f64,
    out: *mut Response,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_block!(state));
        let d = match unsafe { (du_s as *const [f64; 3]).as_ref() } {
            Some(d) => *d,
            None => return null("du_s"),
        };
        if out.is_null() {
            return api::advance(p, s, du_n, d).map_or_else(fail, |_| Status::Ok);
        }
        match api::update_3d(p, s, du_n, d) {
            Ok(r) => {
                write_response(out, r);
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

fn batch<const DIM: usize>(
    params: *const LawParams,
    count: usize,
    states: *mut f64,
    du_n: *const f64,
    du_s: *const f64,
    out: *mut Response,
    failed_index: *mut usize,
) -> Status {
    let p = arg!(params);
    if count == 0 {
        return Status::Ok;
    }
    if states.is_null() {
        return null("states");
    }
    if du_n.is_null() {
        return null("du_n");
    }
    if du_s.is_null() {
        return null("du_s");
    }
    // SAFETY: the caller gives arrays of `count` states, `count` normal and `count*DIM` shear
    // increments, and (when not null) `count` responses.
    let (st, dn, ds) = unsafe {
        (
            std::slice::from_raw_parts_mut(states as *mut [f64; STATE_LEN], count),
            std::slice::from_raw_parts(du_n, count),
            std::slice::from_raw_parts(du_s, count * DIM),
        )
    };
    let o = (!out.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(out, count) });
    match api::update_batch::<DIM>(p, st, dn, ds, o) {
        Ok(()) => Status::Ok,
        Err((i, e)) => {
            if let Some(f) = unsafe { failed_index.as_mut() } {
                *f = i;
            }
            fail(api::Error {
                message: format!("bond {i}: {}", e.message),
                ..e
            })
        }
    }
}

/// Batched 2D update of `count` bonds of one type: `states` holds `count` blocks, `du_n` and
/// `du_s` one increment each. Every bond is processed; bonds with bad input are left untouched and
/// the first failure is returned, with its index in `*failed_index` (may be null). `out` may be
/// null or hold `count` responses.
#[no_mangle]
pub extern "C" fn dembond_bond_update_batch_2d(
    params: *const LawParams,
    count: usize,
    states: *mut f64,
    du_n: *const f64,
    du_s: *const f64,
    out: *mut Response,
    failed_index: *mut usize,
) -> Status {
    guard!(batch::<1>(
        params,
        count,
        states,
        du_n,
        du_s,
        out,
        failed_index
    ))
}

/// Batched 3D update: as `dembond_bond_update_batch_2d` with three shear components per bond.
#[no_mangle]
pub extern "C" fn dembond_bond_update_batch_3d(
    params: *const LawParams,
    count: usize,
    states: *mut f64,
    du_n: *const f64,
    du_s: *const f64,
    out: *mut Response,
    failed_index: *mut usize,
) -> Status {
    guard!(batch::<3>(
        params,
        count,
        states,
        du_n,
        du_s,
        out,
        failed_index
    ))
}

/// The current forces, damage and energies of a bond, without changing it.
#[no_mangle]
pub extern "C" fn dembond_bond_query(
    params: *const LawParams,
    state: *const f64,
    out: *mut Response,
) -> Status {
    guard!({
        let p = arg!(params);
        let s = match unsafe { (state as *const [f64; STATE_LEN]).as_ref() } {
            Some(s) => s,
            None => return null("state"),
        };
        let o = arg!(mut out);
        match api::query(p, s) {
            Ok(r) => {
                *o = r;
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

/// Turn the stored shear force into the tangent plane of the new contact normal `normal[3]`,
/// keeping its magnitude (3D hosts call it when the contact frame rotates).
#[no_mangle]
pub extern "C" fn dembond_bond_project_shear(state: *mut f64, normal: *const f64) -> Status {
    guard!({
        let s = state_block!(state);
        let n = match unsafe { (normal as *const [f64; 3]).as_ref() } {
            Some(n) => *n,
            None => return null("normal"),
        };
        api::project_shear(s, n).map_or_else(fail, |_| Status::Ok)
    })
}
