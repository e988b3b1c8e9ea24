//! The batched update: many bonds of one type in one call, scheduled so that the common elastic
//! step runs in a tight loop and the rest out of line, in cache-friendly groups, with the
//! exponential law's inversions in lockstep ([`laws::lockstep`]). The physics is the laws';
//! each bond's result is its single update's, bit for bit, whatever the order.

use super::checks::{checked_state, increments_finite, intact_and_valid, state_ok};
use super::step::{
    elastic_step, elastic_store, response, step_checked, step_checked_not_elastic, step_general,
    step_validated,
};
use super::types::{Error, LawParams, Response, Result, Status};
use crate::laws::curve::Inversion;
use crate::laws::exponential_softening::ExponentialCurve;
use crate::laws::lockstep::Lockstep;
use crate::laws::softening::PendingTension;
use crate::laws::{self, InversionMethod, LawKind, Step};
use crate::state::{BondState, STATE_LEN};

/// Batched update of many bonds of one type; `du_s` has one entry per bond in 2D (`DIM = 1`)
/// or three in 3D (`DIM = 3`). Every bond is processed; a bond with bad input is left untouched,
/// and the first failure is returned with its index. `out`, when given, gets one response per
/// bond, with the bond's status ([`Response::status`]): a failed bond keeps its state, and its
/// response is that state's where it is valid, zeros otherwise.
pub fn update_batch<const DIM: usize>(
    params: &LawParams,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    out: Option<&mut [Response]>,
) -> std::result::Result<(), (usize, Error)> {
    let law = params.validate().map_err(|e| (0, e))?;
    let n = states.len();
    let lengths_ok =
        du_n.len() == n && du_s.len() == n * DIM && out.as_ref().is_none_or(|o| o.len() == n);
    if !lengths_ok {
        return Err((
            0,
            Error::new(Status::InvalidParameter, "batch: array lengths differ"),
        ));
    }
    let mut first: Option<(usize, Error)> = None;
    if let Some(o) = out {
        for (i, block) in states.iter_mut().enumerate() {
            match step_validated(&law, block, du_n[i], increment_at::<DIM>(du_s, i)) {
                Ok(step) => o[i] = response(&law, BondState::from_slice(block), step),
                Err(e) => {
                    o[i] = failed_response(&law, block, e.status);
                    first.get_or_insert((i, e));
                }
            }
        }
    } else {
        // One copy of the loop per law, in which the law's kind is a constant ([`with_kind`]).
        use LawKind::*;
        let f = &mut first;
        match law.kind {
            ContactBond => batch_loop::<DIM, { ContactBond as u32 }>(&law, states, du_n, du_s, f),
            LinearSoftening => {
                batch_loop::<DIM, { LinearSoftening as u32 }>(&law, states, du_n, du_s, f)
            }
            ExponentialSoftening => batch_loop::<DIM, EXPONENTIAL>(&law, states, du_n, du_s, f),
        }
    }
    first.map_or(Ok(()), Err)
}

/// The response of a bond of a batch that failed with `status`: its state as it stands, as
/// [`super::query`] gives it, where that state is valid, else zeros; `status` in both.
fn failed_response(law: &laws::Law, block: &[f64; STATE_LEN], status: Status) -> Response {
    let mut copy = *block;
    let mut r = match checked_state(law, &mut copy) {
        Ok(st) => response(law, st, Step::default()),
        Err(_) => Response::default(),
    };
    r.status = status as i32;
    r
}

/// Bond `i`'s shear increment of a batch whose `du_s` holds `DIM` components per bond (m), the
/// components past `DIM` as constants (+0.0), so that a 2D batch leaves their arithmetic out.
#[inline(always)]
fn increment_at<const DIM: usize>(du_s: &[f64], i: usize) -> [f64; 3] {
    std::array::from_fn(|k| if k < DIM { du_s[i * DIM + k] } else { 0.0 })
}

/// `law` with its kind the constant `KIND` (a `DEMBOND_LAW_KIND_*` value; the caller has matched
/// on it): in a function instantiated for one kind, the law's branches on the kind (the state's
/// tag, the fracture work's sign, the elastic test, the curve) fold away.
#[inline(always)]
fn with_kind<const KIND: u32>(law: &laws::Law) -> laws::Law {
    let kind = const {
        match LawKind::from_id(KIND) {
            Some(kind) => kind,
            None => panic!("KIND is a law id"),
        }
    };
    debug_assert_eq!(kind, law.kind);
    laws::Law { kind, ..*law }
}

/// The exponential law's kind as a const argument.
const EXPONENTIAL: u32 = LawKind::ExponentialSoftening as u32;

/// How many bonds ahead the batch loops ask for a state block: a batch larger than the L2 cache
/// streams the blocks from memory, and the hardware prefetcher alone left the loops waiting on
/// them (docs/performance.md).
const PREFETCH_AHEAD: usize = 16;

/// [`PREFETCH_AHEAD`], for the laws bench's memory floor (a function, not a public constant,
/// which the C header would export).
#[doc(hidden)]
#[inline]
pub fn prefetch_ahead() -> usize {
    PREFETCH_AHEAD
}

/// Ask the cache for a state block, a hint only: the lines of its first byte and of its 65th
/// (a block that spans three lines ends in the line where the next block starts). Public for the
/// laws bench's memory floor, which must stream the blocks as the batch does.
#[doc(hidden)]
#[inline(always)]
pub fn prefetch_block(block: &[f64; STATE_LEN]) {
    const _: () = assert!(STATE_LEN * 8 == 128);
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let start = block.as_ptr().cast::<i8>();
        // SAFETY: a prefetch reads nothing and never faults; both addresses lie in the block.
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(start);
            _mm_prefetch::<_MM_HINT_T0>(start.add(64));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = block;
}

/// How many bonds that are not elastic the batch loop collects before it updates them
/// ([`batch_loop`]): their state blocks are still in the L1 or L2 cache when it does.
const DEFERRED: usize = 128;

/// After this many bonds in a row that are not elastic, [`batch_loop`] takes the rest of the run
/// in one call out of line ([`batch_run_out_of_line`]) instead of deferring it: a stretch where
/// most bonds soften gains nothing from the deferral and would pay its second pass.
const LONG_RUN: usize = 16;

/// The batch without responses: the valid, elastic steps in a loop with no call in it (the
/// law's values stay in registers); a bond that is not elastic is left untouched there and its
/// index kept, and every [`DEFERRED`] such bonds, and at the end, one call out of line updates
/// them in order ([`batch_deferred`]). After [`LONG_RUN`] of them in a row, the rest of the run
/// goes in one call ([`batch_run_out_of_line`], up to and including the next elastic bond).
/// Bonds are independent, so each result is the one bond's update whatever the order, and the
/// failure kept is the one of least index. Leaving the loop for every bond that is not elastic,
/// among elastic bonds as in a packing, costs the way in and out per softening bond, and
/// keeps softening updates (each a dependent chain of square roots, divisions and exponentials)
/// from overlapping (docs/performance.md).
#[inline(always)]
fn batch_loop<const DIM: usize, const KIND: u32>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    first: &mut Option<(usize, Error)>,
) {
    let law = &with_kind::<KIND>(law);
    let n = states.len();
    // Slices of the checked lengths, so that the loop needs no bounds checks.
    let (du_n, du_s) = (&du_n[..n], &du_s[..n * DIM]);
    let mut deferred = [0usize; DEFERRED];
    let (mut count, mut run) = (0, 0);
    let mut i = 0;
    while i < n {
        let s = increment_at::<DIM>(du_s, i);
        if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
            prefetch_block(ahead);
        }
        let st = BondState::from_slice_mut(&mut states[i]);
        if intact_and_valid::<DIM>(law, st, du_n[i], s) && elastic_store::<DIM>(law, st, du_n[i], s)
        {
            run = 0;
            i += 1;
            continue;
        }
        deferred[count] = i;
        (count, run, i) = (count + 1, run + 1, i + 1);
        if count == DEFERRED || run == LONG_RUN {
            batch_deferred::<DIM, KIND>(law, states, du_n, du_s, &deferred[..count], first);
            if run == LONG_RUN && i < n {
                i = batch_run_out_of_line::<DIM, KIND>(law, states, du_n, du_s, i, first);
            }
            (count, run) = (0, 0);
        }
    }
    if count > 0 {
        batch_deferred::<DIM, KIND>(law, states, du_n, du_s, &deferred[..count], first);
    }
}

/// The bonds of [`batch_loop`] that were not elastic, at the indices `deferred` (ascending),
/// out of line, each by [`update_out_of_line`] (an intact one tries the elastic step again, which
/// the first pass may have declined for a −0.0).
#[inline(never)]
fn batch_deferred<const DIM: usize, const KIND: u32>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    deferred: &[usize],
    first: &mut Option<(usize, Error)>,
) {
    let law = &with_kind::<KIND>(law);
    if KIND == EXPONENTIAL && law.newton.method == InversionMethod::Paper {
        paper_lanes::<DIM>(
            law,
            states,
            du_n,
            du_s,
            deferred.iter().copied(),
            false,
            first,
        );
        return;
    }
    for &i in deferred {
        let s = increment_at::<DIM>(du_s, i);
        update_out_of_line::<DIM>(law, &mut states[i], du_n[i], s, i, first);
    }
}

/// The bonds at `indices` (ascending) out of line, for the exponential law with the paper's
/// inversion from u_e ([`batch_deferred`], [`batch_run_out_of_line`]): the damaged bonds loaded
/// on the tension side that do not unload ([`laws::softening::try_unloading`]) wait in a
/// [`Lockstep`], whose inversions of Eq. (15) run together; every other bond, and a waiting bond
/// whose result is not finite or that breaks, as [`update_out_of_line`]. Each result is the
/// single update's, bit for bit, and `first` gets the failure of the lowest index. With
/// `stop_at_elastic` it stops after the first bond whose step is elastic and returns the index
/// after it.
#[inline(never)]
fn paper_lanes<const DIM: usize>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    indices: impl Iterator<Item = usize>,
    stop_at_elastic: bool,
    first: &mut Option<(usize, Error)>,
) -> Option<usize> {
    use laws::softening::{prepare_tension, try_unloading};
    let mut lanes = Lockstep::<(usize, [f64; 3])>::default();
    let mut after_elastic = None;
    for i in indices {
        if stop_at_elastic {
            if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
                prefetch_block(ahead);
            }
        }
        let s = increment_at::<DIM>(du_s, i);
        let block = &mut states[i];
        let valid = increments_finite(du_n[i], s) & state_ok(law, BondState::from_slice(block));
        if valid && elastic_step::<DIM>(law, BondState::from_slice_mut(block), du_n[i], s) {
            if stop_at_elastic {
                after_elastic = Some(i + 1);
                break;
            }
            continue;
        }
        let st = BondState::from_slice(block);
        let pending = if valid {
            prepare_tension::<ExponentialCurve>(law, st, du_n[i], s)
        } else {
            None
        };
        let Some(p) = pending else {
            let result = if valid {
                step_checked_not_elastic(law, block, du_n[i], s)
            } else {
                step_checked(law, block, du_n[i], s)
            };
            if let Err(e) = result {
                record(i, e, first);
            }
            continue;
        };
        // An unloading bond needs no inversion.
        if let Some(values) = try_unloading(law, st, &p) {
            store_or_update(law, block, du_n[i], s, values.is_finite().then_some(values))
                .unwrap_or_else(|e| record(i, e, first));
            continue;
        }
        if lanes.hold((i, s), st.damage, p) {
            lanes.invert(&law.newton, |(j, sj), pj, old| {
                finish_lane(law, states, du_n, (j, sj), pj, old, first)
            });
        }
    }
    // The last bonds, fewer than the lanes, one by one.
    lanes.invert(&law.newton, |(j, sj), pj, old| {
        finish_lane(law, states, du_n, (j, sj), pj, old, first)
    });
    after_elastic
}

/// Keep the failure of the least index in `first`.
fn record(i: usize, e: Error, first: &mut Option<(usize, Error)>) {
    if first.as_ref().is_none_or(|(j, _)| i < *j) {
        *first = Some((i, e));
    }
}

/// Store the tension-side `values` of a bond when there are some (finite, and not a breakage),
/// else take the law's full update ([`step_general`]).
#[inline(always)]
fn store_or_update(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
    values: Option<laws::softening::TensionValues>,
) -> Result<()> {
    match values {
        Some(v) => {
            v.store(BondState::from_slice_mut(block));
            Ok(())
        }
        None => step_general(law, block, du_n, du_s).map(|_| ()),
    }
}

/// One bond of [`paper_lanes`] after its inversion `old`: the rest of its tension-side update
/// ([`laws::softening::finish_tension`]), stored where its values are finite.
#[inline(always)]
fn finish_lane(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    (i, s): (usize, [f64; 3]),
    pending: &PendingTension<ExponentialCurve>,
    old: Inversion,
    first: &mut Option<(usize, Error)>,
) {
    let block = &mut states[i];
    let values = laws::softening::finish_tension(law, BondState::from_slice(block), pending, old)
        .map(|(v, _)| v)
        .filter(|v| v.is_finite());
    store_or_update(law, block, du_n[i], s, values).unwrap_or_else(|e| record(i, e, first));
}

/// One bond of the batch out of line: a valid one the elastic step if it takes it, else the rest
/// of the update ([`step_checked_not_elastic`], its checks passed here); any other one
/// [`step_checked`], which names the check that fails (the error, of bond `i`, goes to `first`
/// unless one is there). Returns whether the step was elastic.
#[inline(always)]
fn update_out_of_line<const DIM: usize>(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
    i: usize,
    first: &mut Option<(usize, Error)>,
) -> bool {
    let valid = increments_finite(du_n, du_s) & state_ok(law, BondState::from_slice(block));
    if valid && elastic_step::<DIM>(law, BondState::from_slice_mut(block), du_n, du_s) {
        return true;
    }
    let result = if valid {
        step_checked_not_elastic(law, block, du_n, du_s)
    } else {
        step_checked(law, block, du_n, du_s)
    };
    if let Err(e) = result {
        first.get_or_insert((i, e));
    }
    false
}

/// A long run of bonds that are not elastic, from `start` on, out of line ([`batch_loop`] calls
/// it after [`LONG_RUN`] of them in a row), each by [`update_out_of_line`], up to and including
/// the next elastic bond. Returns the index after the last bond done. A batch of softening bonds
/// makes one call, not one per bond.
#[inline(never)]
fn batch_run_out_of_line<const DIM: usize, const KIND: u32>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    start: usize,
    first: &mut Option<(usize, Error)>,
) -> usize {
    let law = &with_kind::<KIND>(law);
    if KIND == EXPONENTIAL && law.newton.method == InversionMethod::Paper {
        let n = states.len();
        return paper_lanes::<DIM>(law, states, du_n, du_s, start..n, true, first).unwrap_or(n);
    }
    for i in start..states.len() {
        if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
            prefetch_block(ahead);
        }
        let s = increment_at::<DIM>(du_s, i);
        if update_out_of_line::<DIM>(law, &mut states[i], du_n[i], s, i, first) {
            return i + 1;
        }
    }
    states.len()
}
