//! The one table of names, for hosts: the key of every law, inversion method and state slot,
//! and the value of a key. Scene files, the CLI, the LAMMPS plugin and the YADE binding all
//! read these (through [`crate::laws::LawKind::key`] and the like in Rust, through these
//! functions in C), so that a name is defined once. Keys are static NUL-terminated strings;
//! a key given to a `*_from_key` function may spell `_` as `-`.

use super::{fail, forget, null, remember};
use crate::api::{self, Status};
use crate::laws::{InversionMethod, LawKind};
use crate::state::slot;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A key's pointer, or null for none; never unwinds.
fn key_ptr(key: impl FnOnce() -> Option<&'static CStr>) -> *const c_char {
    catch_unwind(AssertUnwindSafe(key))
        .ok()
        .flatten()
        .map_or(std::ptr::null(), CStr::as_ptr)
}

/// The text of a C string argument, or a readable error.
fn text<'a>(key: *const c_char, name: &str) -> Result<&'a str, Status> {
    if key.is_null() {
        return Err(null(name));
    }
    // SAFETY: the caller gives a NUL-terminated string (pointer contract of the module).
    let bytes = unsafe { CStr::from_ptr(key) }.to_bytes();
    std::str::from_utf8(bytes).map_err(|_| {
        fail(api::Error {
            status: Status::InvalidParameter,
            message: format!("{name} is not UTF-8"),
        })
    })
}

/// The key of the law `law` (`DEMBOND_LAW_KIND_*`), e.g. "exponential_softening"; null for an
/// unknown id.
#[no_mangle]
pub extern "C" fn dembond_law_kind_key(law: u32) -> *const c_char {
    key_ptr(|| LawKind::from_id(law).map(LawKind::c_key))
}

/// The law of the key `key` into `*law`; `DEMBOND_STATUS_UNKNOWN_LAW`, with the keys in the
/// message, for any other text.
#[no_mangle]
pub extern "C" fn dembond_law_kind_from_key(key: *const c_char, law: *mut u32) -> Status {
    guard!(lookup(
        key,
        law,
        "law",
        |k| LawKind::from_key(k).map(|l| l as u32),
        |k| {
            api::Error {
                status: Status::UnknownLaw,
                message: format!("law {k:?} is not one of {}", LawKind::key_list()),
            }
        }
    ))
}

/// The key of the inversion method `method` (`DEMBOND_INVERSION_METHOD_*`), e.g.
/// "paper_newton"; null for an unknown value.
#[no_mangle]
pub extern "C" fn dembond_inversion_method_key(method: u32) -> *const c_char {
    key_ptr(|| InversionMethod::from_id(method).map(InversionMethod::c_key))
}

/// The inversion method of the key `key` into `*method`; `DEMBOND_STATUS_INVALID_PARAMETER`,
/// with the keys in the message, for any other text.
#[no_mangle]
pub extern "C" fn dembond_inversion_method_from_key(
    key: *const c_char,
    method: *mut u32,
) -> Status {
    let find = |k: &str| InversionMethod::from_key(k).map(|m| m as u32);
    guard!(lookup(key, method, "method", find, |k| api::Error {
        status: Status::InvalidParameter,
        message: format!(
            "inversion {k:?} is not one of {}",
            InversionMethod::key_list()
        ),
    }))
}

/// The key of state slot `slot` (0 ≤ slot < `DEMBOND_STATE_LEN`), e.g. "damage" for
/// `DEMBOND_SLOT_DAMAGE`; the shear force's components are "force_shear", "force_shear_1" and
/// "force_shear_2". Null past the block.
#[no_mangle]
pub extern "C" fn dembond_state_slot_key(slot: usize) -> *const c_char {
    key_ptr(|| slot::key(slot))
}

/// The slot of the key `key` into `*slot`; `DEMBOND_STATUS_INVALID_PARAMETER` for any other text.
#[no_mangle]
pub extern "C" fn dembond_state_slot_from_key(key: *const c_char, slot: *mut usize) -> Status {
    guard!(lookup(key, slot, "slot", slot::from_key, |k| api::Error {
        status: Status::InvalidParameter,
        message: format!("{k:?} is not the key of a state slot"),
    }))
}

/// The value of the key `key` by `find` into `*out` (named `name` in a message), or `miss`'s error.
fn lookup<T>(
    key: *const c_char,
    out: *mut T,
    name: &str,
    find: impl FnOnce(&str) -> Option<T>,
    miss: impl FnOnce(&str) -> api::Error,
) -> Status {
    // SAFETY: null or a valid pointer to a T (pointer contract of the module).
    let Some(out) = (unsafe { out.as_mut() }) else {
        return null(name);
    };
    let k = match text(key, "key") {
        Ok(k) => k,
        Err(status) => return status,
    };
    match find(k) {
        Some(value) => {
            *out = value;
            Status::Ok
        }
        None => fail(miss(k)),
    }
}
