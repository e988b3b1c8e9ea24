//! One bond's update with a validated law, by the cheapest path that gives the law's result:
//! the elastic step of an intact bond, the tension-side step of a damaged one (each stored only
//! once finite), else the law's full update, undone when it overflows. The state is untouched on
//! every error.

use super::checks::{checked_state, increments_finite, intact_and_valid, state_ok};
use super::types::{Error, Response, Result, Status};
use crate::laws::{self, Step};
use crate::state::{BondState, STATE_LEN};

/// One update with a validated law. The state is untouched on error.
pub fn update_validated(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Response> {
    let step = step_validated(law, block, du_n, du_s)?;
    Ok(response(law, BondState::from_slice(block), step))
}

/// The common case of [`fast_paths`] by itself: an intact, undamaged bond whose trial forces
/// stay inside the initial surface. Does the whole update in place and returns true, or returns
/// false with the state untouched. The caller has checked the state and the increments. The
/// batch entry runs its parts ([`intact_and_valid`](super::checks::intact_and_valid), [`elastic_store`]) in an inner loop with no
/// call in it, so that the law's values stay in registers: the loop it replaced kept them on the
/// stack around the inlined general path, and its speed hung on where the thread's stack lay
/// (the side-by-side layer in a rayon worker up to 1.7× slower than on the main thread, the same
/// data; docs/decisions.md, "thread_placement").
#[inline(always)]
pub(super) fn elastic_step<const DIM: usize>(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    !st.is_broken() && st.damage == 0.0 && elastic_store::<DIM>(law, st, du_n, du_s)
}

/// The elastic step of an intact, undamaged bond (the caller has checked that, the state and the
/// increments): [`laws::try_elastic`], stored when its values are finite (true), else the state
/// untouched (false).
#[inline(always)]
pub(super) fn elastic_store<const DIM: usize>(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    laws::try_elastic::<DIM>(law, st, du_n, du_s, laws::ElasticTrial::is_finite)
}

/// One update with a validated law, without building the response. The state is untouched on
/// error. First the batch loop's test and elastic step ([`intact_and_valid`], [`elastic_store`]),
/// the common case of a host that calls once per bond and step; then the checks of the
/// increments and of the state as one expression ([`increments_finite`], [`state_ok`]), as the
/// batch's out-of-line bonds make them; only when those fail does [`step_checked`] make each in
/// turn to name the fault. Each path gives [`step_checked`]'s result.
#[inline(always)]
pub(super) fn step_validated(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    let st = BondState::from_slice_mut(block);
    if intact_and_valid::<3>(law, st, du_n, du_s) && elastic_store::<3>(law, st, du_n, du_s) {
        return Ok(Step::default());
    }
    if !(increments_finite(du_n, du_s) & state_ok(law, st)) {
        return step_checked(law, block, du_n, du_s);
    }
    if elastic_step::<3>(law, st, du_n, du_s) {
        return Ok(Step::default());
    }
    step_checked_not_elastic(law, block, du_n, du_s)
}

/// [`step_validated`] on a state that [`checked_state`] has accepted (its checks are not made
/// again): the increments' check, then the elastic step or the rest of the update.
#[inline(always)]
pub(super) fn step_on_checked_state(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    if !increments_finite(du_n, du_s) {
        return step_checked(law, block, du_n, du_s);
    }
    if elastic_step::<3>(law, BondState::from_slice_mut(block), du_n, du_s) {
        return Ok(Step::default());
    }
    step_checked_not_elastic(law, block, du_n, du_s)
}

/// [`step_validated`] with each check made in turn: the increments, the state, then the fast
/// paths and the general update. The state is untouched on error. Out of line: it runs for the
/// bonds whose checks failed as one expression, most of which it refuses.
#[cold]
#[inline(never)]
pub(super) fn step_checked(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    if !(du_n.is_finite() && du_s.iter().all(|d| d.is_finite())) {
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("increment: du_n = {du_n}, du_s = {du_s:?} must be finite (m)"),
        ));
    }
    let st = checked_state(law, block)?;
    if let Some(step) = fast_paths(law, st, du_n, du_s) {
        return Ok(step);
    }
    step_general(law, block, du_n, du_s)
}

/// The updates that need no backup of the state, on a state whose checks passed: the elastic step
/// of an intact bond ([`elastic_step`]), then a damaged bond in tension (softening, or elastic
/// inside its current yield surface), each stored only when finite. None for every other case,
/// with the state untouched.
#[inline(always)]
fn fast_paths(law: &laws::Law, st: &mut BondState, du_n: f64, du_s: [f64; 3]) -> Option<Step> {
    if elastic_step::<3>(law, st, du_n, du_s) {
        return Some(Step::default());
    }
    tension_fast_path(law, st, du_n, du_s)
}

/// The second of [`fast_paths`]: a damaged bond in tension, stored only when finite.
#[inline(always)]
fn tension_fast_path(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> Option<Step> {
    let (values, step) = laws::try_tension(law, st, du_n, du_s)?;
    if !values.is_finite() {
        return None;
    }
    values.store(st);
    Some(step)
}

/// [`step_validated`] after its checks and after [`elastic_step`] has declined the bond: on a
/// state that [`checked_state`] accepted, with finite increments. The state is untouched on error.
#[inline(always)]
pub(super) fn step_checked_not_elastic(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    if let Some(step) = tension_fast_path(law, BondState::from_slice_mut(block), du_n, du_s) {
        return Ok(step);
    }
    step_general(law, block, du_n, du_s)
}

/// [`step_validated`] for every other case: the law's full update on a validated state, undone
/// when it overflows.
#[inline(never)]
pub(super) fn step_general(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    let backup = *block;
    let st = BondState::from_slice_mut(block);
    let step = laws::update(law, st, du_n, du_s);
    // Scalar reads of what the law has just stored as scalars: a vector load of two of them
    // would wait for both stores (a store-forwarding stall measured at a third of this function).
    // SAFETY: `x` is a valid, aligned reference to an initialized f64.
    let read = |x: &f64| unsafe { std::ptr::read_volatile(x) };
    let (f_n, s0, s1, s2) = (
        read(&st.force_normal),
        read(&st.force_shear[0]),
        read(&st.force_shear[1]),
        read(&st.force_shear[2]),
    );
    let f2 = f_n * f_n + s0 * s0 + s1 * s1 + s2 * s2;
    let fast = (f2 + st.approach + st.dissipated_normal + st.dissipated_shear + st.friction_work)
        .is_finite();
    let finite = fast
        || (st.force_normal.is_finite()
            && st.force_shear.iter().all(|f| f.is_finite())
            && st.approach.is_finite()
            && f2.is_finite()
            && st.dissipated_normal.is_finite()
            && st.dissipated_shear.is_finite()
            && st.friction_work.is_finite());
    if !finite {
        *block = backup;
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("increment: du_n = {du_n}, du_s = {du_s:?} (m) overflows the bond forces"),
        ));
    }
    Ok(step)
}

pub(super) fn response(law: &laws::Law, st: &BondState, step: Step) -> Response {
    Response {
        force_normal: st.force_normal,
        force_shear: st.force_shear,
        damage: st.damage,
        elastic_energy: laws::elastic_energy(law, st),
        dissipated_normal: st.dissipated_normal,
        dissipated_shear: st.dissipated_shear,
        friction_work: st.friction_work,
        stiffness_normal: law.kn,
        stiffness_shear: law.ks,
        broken: st.is_broken() as u32,
        newton_iterations: step.iterations,
        newton_fallback: step.fallback as u32,
        status: Status::Ok as i32,
    }
}
