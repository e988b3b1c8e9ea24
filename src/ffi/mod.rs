//! The C ABI: a thin layer over [`crate::api`]. Every export checks its pointers, catches any
//! panic (none may cross into the host), records a readable message for
//! `dembond_last_error_message`, and returns a [`Status`] (the few that return a value give a
//! documented one instead). On any error the bond state is left untouched. This module holds
//! the constants, the guards and the library's identity; `bond` the bond entries and `keys` the
//! one table of names (laws, inversion methods, state slots).
//!
//! Pointer contract (for C callers): every pointer is either null, which is refused with
//! `DEMBOND_STATUS_NULL_POINTER`, or points to valid memory of the documented size. The functions
//! are plain `extern "C"` rather than `unsafe` so that the Rust tests call them as C does.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

pub use bond::*;
pub use keys::*;

use crate::api::{self, Status};
use crate::laws::Newton;
use crate::state::{slot, STATE_LEN};
use std::cell::RefCell;
use std::ffi::c_char;
use std::sync::atomic::{AtomicBool, Ordering};

/// ABI version of this library; compare with `dembond_abi_version()` at run time. The shared
/// library's soname is `libdembond.so.DEMBOND_ABI_VERSION`.
pub const DEMBOND_ABI_VERSION: u32 = 3;
/// Number of doubles in one bond state block.
pub const DEMBOND_STATE_LEN: usize = 16;
/// Slot of the tag: what made the block (a block filled by `dembond_bond_create`, its law and a
/// fingerprint of its law parameters; entries refuse another law's block with
/// `DEMBOND_STATUS_LAW_MISMATCH` and another parameters' with `DEMBOND_STATUS_PARAMETER_MISMATCH`).
pub const DEMBOND_SLOT_TAG: usize = 0;
/// Slot of the normal force F_n (N, compression positive) in the state block.
pub const DEMBOND_SLOT_FORCE_NORMAL: usize = 1;
/// First of the three slots of the shear force vector (N).
pub const DEMBOND_SLOT_FORCE_SHEAR: usize = 2;
/// Slot of the normal approach (m, compression positive), counted from touching: the geometric
/// overlap at creation plus the normal displacement since.
pub const DEMBOND_SLOT_APPROACH: usize = 5;
/// Slot of the damage D_f (Eq. (9)), in [0, 1].
pub const DEMBOND_SLOT_DAMAGE: usize = 6;
/// Slot of the broken flag (0 or 1).
pub const DEMBOND_SLOT_BROKEN: usize = 7;
/// Slot of the bond's tensile strength S_n (N).
pub const DEMBOND_SLOT_STRENGTH_NORMAL: usize = 8;
/// Slot of the bond's shear strength S_s (N).
pub const DEMBOND_SLOT_STRENGTH_SHEAR: usize = 9;
/// Slot of the bond area A (m²); the fracture work is A·g_f (`dembond_bond_properties`).
pub const DEMBOND_SLOT_AREA: usize = 10;
/// Slot of the fracture energy dissipated by the normal spring (J).
pub const DEMBOND_SLOT_DISSIPATED_NORMAL: usize = 11;
/// Slot of the fracture energy dissipated by the shear spring (J).
pub const DEMBOND_SLOT_DISSIPATED_SHEAR: usize = 12;
/// Slot of the friction work (J).
pub const DEMBOND_SLOT_FRICTION_WORK: usize = 13;
/// Slot of the approach (m) at which the intact bond carries no normal force.
pub const DEMBOND_SLOT_APPROACH_REFERENCE: usize = 14;
/// Slot of the plastic approach (m) at which a damaged bond's normal spring carries no force.
pub const DEMBOND_SLOT_APPROACH_PLASTIC: usize = 15;
/// An exponential bond breaks once its softened strength falls below this fraction of S_α (the
/// energy of the tail left unworked is then below this fraction of A·g_f).
pub const DEMBOND_BREAK_STRENGTH_RATIO: f64 = 1e-6;
/// The Newton–Raphson tolerance of Eq. (15) that `newton_relative_tolerance` = 0 selects,
/// relative to u_e.
pub const DEMBOND_NEWTON_DEFAULT_RELATIVE_TOLERANCE: f64 = 1e-6;
/// The loosest `newton_relative_tolerance` accepted.
pub const DEMBOND_NEWTON_LOOSEST_RELATIVE_TOLERANCE: f64 = 1e-3;
/// The iteration cap that `newton_max_iterations` = 0 selects.
pub const DEMBOND_NEWTON_DEFAULT_MAX_ITERATIONS: u32 = 50;
/// The largest `newton_max_iterations` accepted.
pub const DEMBOND_NEWTON_MAX_ITERATIONS: u32 = 1000;

const _: () = {
    assert!(DEMBOND_ABI_VERSION == api::ABI_VERSION);
    assert!(DEMBOND_STATE_LEN == STATE_LEN);
    assert!(DEMBOND_SLOT_TAG == slot::TAG);
    assert!(DEMBOND_SLOT_FORCE_NORMAL == slot::FORCE_NORMAL);
    assert!(DEMBOND_SLOT_FORCE_SHEAR == slot::FORCE_SHEAR);
    assert!(DEMBOND_SLOT_APPROACH == slot::APPROACH);
    assert!(DEMBOND_SLOT_DAMAGE == slot::DAMAGE);
    assert!(DEMBOND_SLOT_BROKEN == slot::BROKEN);
    assert!(DEMBOND_SLOT_STRENGTH_NORMAL == slot::STRENGTH_NORMAL);
    assert!(DEMBOND_SLOT_STRENGTH_SHEAR == slot::STRENGTH_SHEAR);
    assert!(DEMBOND_SLOT_DISSIPATED_NORMAL == slot::DISSIPATED_NORMAL);
    assert!(DEMBOND_SLOT_DISSIPATED_SHEAR == slot::DISSIPATED_SHEAR);
    assert!(DEMBOND_SLOT_FRICTION_WORK == slot::FRICTION_WORK);
    assert!(DEMBOND_SLOT_APPROACH_REFERENCE == slot::APPROACH_REFERENCE);
    assert!(DEMBOND_SLOT_APPROACH_PLASTIC == slot::APPROACH_PLASTIC);
    assert!(DEMBOND_SLOT_AREA == slot::AREA);
    assert!(slot::KEYS.len() == 14);
    assert!(
        DEMBOND_BREAK_STRENGTH_RATIO == crate::laws::exponential_softening::BREAK_STRENGTH_RATIO
    );
    assert!(DEMBOND_NEWTON_DEFAULT_RELATIVE_TOLERANCE == Newton::DEFAULT_TOLERANCE);
    assert!(DEMBOND_NEWTON_LOOSEST_RELATIVE_TOLERANCE == Newton::LOOSEST_TOLERANCE);
    assert!(DEMBOND_NEWTON_DEFAULT_MAX_ITERATIONS == Newton::DEFAULT_MAX_ITERATIONS);
    assert!(DEMBOND_NEWTON_MAX_ITERATIONS == Newton::MAX_ITERATIONS);
};

thread_local! {
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Whether any thread has recorded an error yet. Every successful call must leave its thread's
/// message empty; a thread's message can only be non-empty after that thread set this flag, which
/// it then sees set (its own earlier store), so while no call has failed, a success skips the
/// thread-local access (in a shared library, a call into the dynamic linker per access).
static ANY_ERROR: AtomicBool = AtomicBool::new(false);

/// Record `message` (never empty) as this thread's last error.
fn remember(message: &str) {
    ANY_ERROR.store(true, Ordering::Relaxed);
    LAST_ERROR.with(|e| {
        let mut e = e.borrow_mut();
        e.clear();
        e.push_str(message);
    });
}

/// Empty this thread's last error, after a call that succeeded.
#[inline(always)]
fn forget() {
    if ANY_ERROR.load(Ordering::Relaxed) {
        LAST_ERROR.with(|e| e.borrow_mut().clear());
    }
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
                forget();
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

/// View `state` as one read-only block of `DEMBOND_STATE_LEN` doubles.
macro_rules! state_view {
    ($ptr:ident) => {
        match unsafe { ($ptr as *const [f64; STATE_LEN]).as_ref() } {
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

// After the macros above, which they use.
mod bond;
mod keys;
