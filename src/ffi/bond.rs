//! The bond entries of the C ABI: validate, create, update (one bond or a batch), query and the
//! 3D shear projection (alone, batched, or fused with the update). Each is [`crate::api`]'s
//! function behind the guards of the parent module.

use super::{fail, forget, null, remember};
use crate::api::{self, BondProperties, DirectionLimits, Geometry, LawParams, Response, Status};
use crate::state::STATE_LEN;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Write a result into the caller's `out` and return OK, or record its error.
fn put<T>(out: &mut T, result: api::Result<T>) -> Status {
    match result {
        Ok(r) => {
            *out = r;
            Status::Ok
        }
        Err(e) => fail(e),
    }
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
        put(s, api::create(p, g))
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

/// The largest batch whose arrays fit in the address space: `count` blocks of
/// `DEMBOND_STATE_LEN` doubles, the largest of its arrays (a count beyond it is a caller's bug,
/// refused before any pointer is read).
const MAX_BATCH: usize = isize::MAX as usize / std::mem::size_of::<[f64; STATE_LEN]>();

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
    if let Some(status) = too_many(count) {
        return status;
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
    batch_result(api::update_batch::<DIM>(p, st, dn, ds, o), failed_index)
}

/// A batch `count` beyond [`MAX_BATCH`], refused (its error recorded), or None.
fn too_many(count: usize) -> Option<Status> {
    (count > MAX_BATCH).then(|| {
        fail(api::Error {
            status: Status::InvalidParameter,
            message: format!(
                "count {count} exceeds what an array of state blocks can hold ({MAX_BATCH})"
            ),
        })
    })
}

/// A batch's status: OK, or its first failure recorded with the bond's index (also into
/// `*failed_index` when that is not null).
fn batch_result(
    result: std::result::Result<(), (usize, api::Error)>,
    failed_index: *mut usize,
) -> Status {
    match result {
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
/// the first failure is returned, with its index in `*failed_index` (may be null; untouched on
/// success). `out` may be null or hold `count` responses, each with its bond's status: a failed
/// bond's response is its untouched state's (as `dembond_bond_query` gives it), or zeros where
/// that state is not valid.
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
        let (p, s) = (arg!(params), state_view!(state));
        let o = arg!(mut out);
        put(o, api::query(p, s))
    })
}

/// Turn the stored shear force into the tangent plane of the new contact normal `normal[3]`,
/// keeping its magnitude (3D hosts call it when the contact frame rotates). The state is checked
/// against `params` as by every entry; it is untouched on error.
#[no_mangle]
pub extern "C" fn dembond_bond_project_shear(
    params: *const LawParams,
    state: *mut f64,
    normal: *const f64,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_block!(state));
        let n = match unsafe { (normal as *const [f64; 3]).as_ref() } {
            Some(n) => *n,
            None => return null("normal"),
        };
        api::project_shear(p, s, n).map_or_else(fail, |_| Status::Ok)
    })
}

/// `dembond_bond_project_shear` then `dembond_bond_update_3d` in one call, as a 3D host whose
/// contact frame turns calls them every step: the stored shear force turned into the tangent
/// plane of `normal[3]`, then the update by `du_n` (m) and `du_s[3]` (m). The result is the two
/// calls' in turn, bit for bit, for less than they cost (the parameters are validated once).
/// `out` may be null. On any error the state is untouched, the projection included.
#[no_mangle]
pub extern "C" fn dembond_bond_project_update_3d(
    params: *const LawParams,
    state: *mut f64,
    normal: *const f64,
    du_n: f64,
    du_s: *const f64,
    out: *mut Response,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_block!(state));
        let Some(&n) = (unsafe { (normal as *const [f64; 3]).as_ref() }) else {
            return null("normal");
        };
        let Some(&d) = (unsafe { (du_s as *const [f64; 3]).as_ref() }) else {
            return null("du_s");
        };
        if out.is_null() {
            return api::project_advance(p, s, n, du_n, d).map_or_else(fail, |_| Status::Ok);
        }
        match api::project_update_3d(p, s, n, du_n, d) {
            Ok(r) => {
                write_response(out, r);
                Status::Ok
            }
            Err(e) => fail(e),
        }
    })
}

/// Batched `dembond_bond_project_shear` over `count` bonds of one type: `states` holds `count`
/// blocks and `normals` `3*count` components, one normal a bond. Every bond is processed; bonds
/// with bad input are left untouched and the first failure is returned, with its index in
/// `*failed_index` (may be null; untouched on success).
#[no_mangle]
pub extern "C" fn dembond_bond_project_shear_batch(
    params: *const LawParams,
    count: usize,
    states: *mut f64,
    normals: *const f64,
    failed_index: *mut usize,
) -> Status {
    guard!({
        let p = arg!(params);
        if count == 0 {
            return Status::Ok;
        }
        if let Some(status) = too_many(count) {
            return status;
        }
        if states.is_null() {
            return null("states");
        }
        if normals.is_null() {
            return null("normals");
        }
        // SAFETY: the caller gives `count` state blocks and `3*count` normal components.
        let (st, n) = unsafe {
            (
                std::slice::from_raw_parts_mut(states as *mut [f64; STATE_LEN], count),
                std::slice::from_raw_parts(normals, 3 * count),
            )
        };
        batch_result(api::project_shear_batch(p, st, n), failed_index)
    })
}

/// The bond's constants fixed at creation: its strengths S_n, S_s (N), area A (m²) and fracture
/// work A·g_f (J), into `*out`.
#[no_mangle]
pub extern "C" fn dembond_bond_properties(
    params: *const LawParams,
    state: *const f64,
    out: *mut BondProperties,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_view!(state));
        let o = arg!(mut out);
        put(o, api::bond_properties(p, s))
    })
}

/// The bond's spring and strength curve in the tension-side loading direction at angle `alpha`
/// (rad from the tensile normal, in [0, π/2]): K_α, S_α, u_e = S_α/K_α, u_f and the energy a
/// breakage there dissipates, into `*out`.
#[no_mangle]
pub extern "C" fn dembond_bond_direction(
    params: *const LawParams,
    state: *const f64,
    alpha: f64,
    out: *mut DirectionLimits,
) -> Status {
    guard!({
        let (p, s) = (arg!(params), state_view!(state));
        let o = arg!(mut out);
        put(o, api::direction_limits(p, s, alpha))
    })
}
