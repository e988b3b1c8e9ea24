//! The checks of a state block and of increments that every entry makes before the laws see
//! them. The common case costs a few compares combined without branches; only when one fails is
//! each value checked to name the fault, and the state is never written.

use super::types::{Error, Result, Status};
use crate::laws;
use crate::state::{read_tag, BondState, STATE_LEN};

/// Whether the increments are finite (m): no branch.
#[inline(always)]
pub(super) fn increments_finite(du_n: f64, du_s: [f64; 3]) -> bool {
    du_n.is_finite() & du_s[0].is_finite() & du_s[1].is_finite() & du_s[2].is_finite()
}

/// Whether a state block passes every check of [`checked_state`]: as one expression of
/// non-short-circuit tests, so that a valid block costs no branch.
#[inline(always)]
pub(super) fn state_ok(law: &laws::Law, st: &BondState) -> bool {
    let [even, odd] = block_lanes(st);
    let sum = even + odd;
    (st.tag.to_bits() == law.state_tag.to_bits())
        & (st.damage >= 0.0)
        & (st.damage <= 1.0)
        & ((st.broken == 0.0) | (st.broken == 1.0))
        & (st.strength_normal > 0.0)
        & (st.strength_shear > 0.0)
        & positive_finite(st.area)
        & sum.is_finite()
}

/// The sum of every value in the block, in two lanes (packed adds), for the checks: finite when
/// each value is (a NaN or an infinity propagates; a sum that only overflowed sends the caller to
/// the path that checks each value). The tag, D_f and the broken flag are in it as well; they are
/// finite when their own compares pass.
#[inline(always)]
fn block_lanes(st: &BondState) -> [f64; 2] {
    let block = st.as_array();
    let mut lanes = [block[0], block[1]];
    for pair in block[2..].chunks_exact(2) {
        lanes[0] += pair[0];
        lanes[1] += pair[1];
    }
    lanes
}

/// Check a state block against the law; returns the typed view.
///
/// The common case costs a few compares: the tag (the law and the parameters' fingerprint), the
/// ranges of D_f and of the broken flag, the signs of the strengths and of the area, combined
/// without branches, and one sum that
/// is finite when every force, displacement, strength and energy is (a NaN or an infinity
/// propagates). Only when that fails is each value checked to name the fault.
#[inline(always)]
pub(super) fn checked_state<'a>(
    law: &laws::Law,
    block: &'a mut [f64; STATE_LEN],
) -> Result<&'a mut BondState> {
    let st = BondState::from_slice_mut(block);
    let ok = state_ok(law, st);
    if ok {
        return Ok(st);
    }
    diagnose_state(law, st)?;
    Ok(st)
}

/// The slow path of [`checked_state`]: which check failed (or none, when the finite values of
/// the sum only overflowed it).
#[cold]
#[inline(never)]
pub(super) fn diagnose_state(law: &laws::Law, st: &BondState) -> Result<()> {
    let bad = |what: &str| Err(Error::new(Status::InvalidState, format!("state: {what}")));
    if st.tag.to_bits() != law.state_tag.to_bits() {
        let Some((id, fingerprint)) = read_tag(st.tag) else {
            return bad("tag is not a dembond state tag (was the block filled by create?)");
        };
        if id != law.kind as u32 {
            return Err(Error::new(
                Status::LawMismatch,
                format!(
                    "state: made for law {id} but updated with law {}",
                    law.kind as u32
                ),
            ));
        }
        let expected = read_tag(law.state_tag).map_or(0, |(_, f)| f);
        return Err(Error::new(
            Status::ParameterMismatch,
            format!(
                "state: created with other law parameters (fingerprint {fingerprint:#x}; these \
                 parameters give {expected:#x}): K_n, K_s, the strengths, the strength unit, μ \
                 or g_f differ"
            ),
        ));
    }
    if !(st.damage >= 0.0 && st.damage <= 1.0) {
        return bad("damage outside [0, 1]");
    }
    if st.broken != 0.0 && st.broken != 1.0 {
        return bad("broken flag is neither 0 nor 1");
    }
    let strengths_ok = st.strength_normal.is_finite()
        && st.strength_normal > 0.0
        && st.strength_shear.is_finite()
        && st.strength_shear > 0.0
        && st.area.is_finite()
        && st.area > 0.0;
    if !strengths_ok {
        return bad("a strength or the area is not positive and finite");
    }
    let finite = st.force_normal.is_finite()
        && st.force_shear.iter().all(|f| f.is_finite())
        && st.approach.is_finite()
        && st.approach_reference.is_finite()
        && st.approach_plastic.is_finite()
        && st.dissipated_normal.is_finite()
        && st.dissipated_shear.is_finite()
        && st.friction_work.is_finite();
    if !finite {
        return bad("a force, displacement or energy is not finite");
    }
    Ok(())
}

/// The batch loop's test of a bond before [`super::step::elastic_store`]: its state passes every
/// check of [`state_ok`], it is intact and undamaged, and the increments are finite; as one expression
/// with one sum (of the block, [`block_lanes`], and the increments). D_f = 0 and the broken flag
/// 0 make the range checks of [`state_ok`] needless. False does not name a fault: the caller
/// takes the out-of-line path, which checks each value.
#[inline(always)]
pub(super) fn intact_and_valid<const DIM: usize>(
    law: &laws::Law,
    st: &BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    let mut lanes = block_lanes(st);
    lanes[0] += du_n;
    for (k, d) in du_s.iter().enumerate().take(DIM) {
        lanes[(k + 1) % 2] += d;
    }
    // On the bits, as integer compares: the tag exactly, D_f and the flag +0.0 (a −0.0 takes
    // the out-of-line path, which is right for it too).
    (st.tag.to_bits() == law.state_tag.to_bits())
        & ((st.damage.to_bits() | st.broken.to_bits()) == 0)
        & positive_finite(st.strength_normal)
        & positive_finite(st.strength_shear)
        & positive_finite(st.area)
        & (lanes[0] + lanes[1]).is_finite()
}

/// Whether `x` is positive and finite, from its bits: as an unsigned integer they lie in
/// [1, bits of `f64::MAX`] exactly then (+0.0 is 0; −0.0 and the negatives have the sign bit;
/// the infinities and NaNs lie above).
#[inline(always)]
pub(super) fn positive_finite(x: f64) -> bool {
    x.to_bits().wrapping_sub(1) < f64::MAX.to_bits()
}
