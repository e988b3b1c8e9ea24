//! The Rust face of the ABI: the plain-data types of `include/dembond.h` and safe functions over
//! them. The C ABI ([`crate::ffi`]) is a thin layer over this module, and the bundled engine and
//! tools use only this module to create, advance and read bonds, so they exercise the laws
//! exactly as a host code does.
//!
//! Conventions: SI units; the normal force and displacement count compression positive
//! (paper Eq. (7)); in 2D, loads and energies are per the out-of-plane thickness t of the
//! geometry (t = 1 m gives the paper's per-unit-thickness values).
//!
//! Every entry validates its parameters, its geometry or state and its increments, and leaves
//! the state untouched on any error. The files: `params.rs` (law parameters, areas, strengths,
//! snap-back), `checks.rs` (state blocks, increments), `step.rs` (one bond's update), `batch.rs`
//! (many bonds), `types.rs` (the plain data).

mod batch;
mod checks;
mod params;
mod step;
mod types;

pub use batch::{prefetch_ahead, prefetch_block, update_batch};
pub use params::{admissible_radius, bond_area, bond_strength};
pub use step::update_validated;
pub use types::*;

use crate::laws::{self, direction::Direction, Step};
use crate::state::{BondState, STATE_LEN};

/// Version of the C ABI (`DEMBOND_ABI_VERSION`, and the `N` of the soname `libdembond.so.N`).
/// It changes whenever a public struct, enum value, function signature or the state layout
/// changes (CHANGELOG.md; the frozen layout table of each version is `tests/data/abi_v<N>.txt`).
pub const ABI_VERSION: u32 = 3;

/// Create a bond: validate everything and return its filled state. The state passes every check
/// that the other entries make (a value that overflowed is refused here, not there).
pub fn create(params: &LawParams, geometry: &Geometry) -> Result<[f64; STATE_LEN]> {
    let law = params.validate()?;
    let strength = bond_strength(params, geometry)?;
    let mut block = *laws::create(&law, &strength, geometry.overlap).as_array();
    checks::checked_state(&law, &mut block).map_err(|e| {
        Error::new(
            Status::InvalidGeometry,
            format!(
                "the bond this geometry gives is not valid ({}): overlap {:e} m, area {:e} m^2",
                e.message, geometry.overlap, strength.area
            ),
        )
    })?;
    Ok(block)
}

/// Advance a bond by `du_n` and `du_s` (m) without building the response (the host reads the
/// state's slots, or does not need them); what [`update_3d`] does to the state.
pub fn advance(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    step::step_validated(&params.validate()?, state, du_n, du_s)
}

/// Update a 2D bond by the normal increment `du_n` and the scalar shear increment `du_s` (m).
pub fn update_2d(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: f64,
) -> Result<Response> {
    update_validated(&params.validate()?, state, du_n, [du_s, 0.0, 0.0])
}

/// Update a 3D bond by `du_n` and the shear increment vector `du_s` in the tangent plane (m).
pub fn update_3d(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Response> {
    update_validated(&params.validate()?, state, du_n, du_s)
}

/// A checked copy of a state, for the entries that read it.
fn checked_copy(law: &laws::Law, state: &[f64; STATE_LEN]) -> Result<BondState> {
    let mut copy = *state;
    Ok(*checks::checked_state(law, &mut copy)?)
}

/// The current forces and energies of a bond, without changing it.
pub fn query(params: &LawParams, state: &[f64; STATE_LEN]) -> Result<Response> {
    let law = params.validate()?;
    let st = checked_copy(&law, state)?;
    Ok(step::response(&law, &st, Step::default()))
}

/// The bond's constants fixed at creation: strengths, area and fracture work.
pub fn bond_properties(params: &LawParams, state: &[f64; STATE_LEN]) -> Result<BondProperties> {
    let law = params.validate()?;
    let st = checked_copy(&law, state)?;
    Ok(BondProperties {
        strength_normal: st.strength_normal,
        strength_shear: st.strength_shear,
        area: st.area,
        fracture_work: law.fracture_work(&st),
        law: law.kind as u32,
        broken: st.is_broken() as u32,
    })
}

/// The bond's spring and strength curve in the loading direction at angle `alpha` (rad, from the
/// tensile normal, in [0, π/2]): K_α, S_α, u_e and u_f ([`laws::limits`]).
pub fn direction_limits(
    params: &LawParams,
    state: &[f64; STATE_LEN],
    alpha: f64,
) -> Result<DirectionLimits> {
    let law = params.validate()?;
    if !(alpha.is_finite() && (0.0..=std::f64::consts::FRAC_PI_2).contains(&alpha)) {
        return Err(Error::new(
            Status::InvalidParameter,
            format!("alpha must be within 0 and pi/2 (rad), got {alpha}"),
        ));
    }
    let st = checked_copy(&law, state)?;
    let dir = Direction {
        cos: alpha.cos(),
        sin: alpha.sin(),
    };
    let l = laws::limits::in_direction(&law, &st, dir);
    Ok(DirectionLimits {
        alpha,
        stiffness: l.stiffness,
        strength: l.strength,
        elastic_limit: l.elastic_limit,
        softening_limit: l.softening_limit,
        fracture_energy: l.fracture_energy,
    })
}

/// Rotate the stored shear force into the tangent plane of a new unit normal `normal`, keeping
/// its magnitude (for 3D hosts whose contact frame turns between steps). The state is checked
/// as every entry checks it, and written only when the result is finite.
pub fn project_shear(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    normal: [f64; 3],
) -> Result<()> {
    let law = params.validate()?;
    project_validated(&law, state, normal)
}

/// [`project_shear`] with a validated law: the state checked in place (the checks only read it),
/// and only the shear force written.
#[inline(always)]
fn project_validated(
    law: &laws::Law,
    state: &mut [f64; STATE_LEN],
    normal: [f64; 3],
) -> Result<()> {
    let len = laws::norm3(normal);
    if !(len.is_finite() && len > 0.0) {
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("normal {normal:?} must be a finite non-zero vector"),
        ));
    }
    let st = checks::checked_state(law, state)?;
    let rotated = rotated_shear(st.force_shear, normal, len);
    if !rotated.iter().all(|x| x.is_finite()) {
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("normal {normal:?}: the rotated shear force overflows"),
        ));
    }
    st.force_shear = rotated;
    Ok(())
}

/// The shear force `f` turned into the plane normal to `normal` (of length `len`), its magnitude
/// kept: the part of `f` in the plane, scaled back to |f| (zero when nothing of `f` lies in it).
#[inline(always)]
fn rotated_shear(f: [f64; 3], normal: [f64; 3], len: f64) -> [f64; 3] {
    let n = laws::scale3(normal, 1.0 / len);
    let before = laws::norm3(f);
    let dot = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    let projected: [f64; 3] = std::array::from_fn(|i| f[i] - dot * n[i]);
    let after = laws::norm3(projected);
    if after > 0.0 {
        laws::scale3(projected, before / after)
    } else {
        [0.0; 3]
    }
}

/// [`project_shear`] then [`advance`] in one call, as a 3D host whose contact frame turns calls
/// them every step: the stored shear force turned into the tangent plane of `normal`, then the
/// update by `du_n` and `du_s` (m), with the parameters validated once. The result is the two
/// calls' in turn, bit for bit; the state is untouched when either fails (with that one's error).
pub fn project_advance(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    normal: [f64; 3],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    project_step(&params.validate()?, state, normal, du_n, du_s)
}

/// [`project_advance`] with the response of [`update_3d`].
pub fn project_update_3d(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    normal: [f64; 3],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Response> {
    let law = params.validate()?;
    let step = project_step(&law, state, normal, du_n, du_s)?;
    Ok(step::response(&law, BondState::from_slice(state), step))
}

/// The projection and the step of [`project_advance`] with a validated law. The projection
/// has checked the state and changed only its shear force, to finite values, so the state
/// passes those checks still (the step does not make them again), and a step that fails is
/// undone by putting the force back.
#[inline(always)]
fn project_step(
    law: &laws::Law,
    state: &mut [f64; STATE_LEN],
    normal: [f64; 3],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    let before = BondState::from_slice(state).force_shear;
    project_validated(law, state, normal)?;
    step::step_on_checked_state(law, state, du_n, du_s).inspect_err(|_| {
        BondState::from_slice_mut(state).force_shear = before;
    })
}

/// [`project_shear`] for many bonds of one type: bond `i`'s shear force turned into the tangent
/// plane of `normals[3i..3i + 3]`, with the parameters validated once. Every bond is processed;
/// a bond with bad input is left untouched, and the first failure is returned with its index.
pub fn project_shear_batch(
    params: &LawParams,
    states: &mut [[f64; STATE_LEN]],
    normals: &[f64],
) -> std::result::Result<(), (usize, Error)> {
    let law = params.validate().map_err(|e| (0, e))?;
    if normals.len() != 3 * states.len() {
        return Err((
            0,
            Error::new(Status::InvalidParameter, "batch: array lengths differ"),
        ));
    }
    let mut first: Option<(usize, Error)> = None;
    for (i, (block, n)) in states.iter_mut().zip(normals.chunks_exact(3)).enumerate() {
        if let Err(e) = project_validated(&law, block, [n[0], n[1], n[2]]) {
            first.get_or_insert((i, e));
        }
    }
    first.map_or(Ok(()), Err)
}
