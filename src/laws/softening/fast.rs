//! The accelerations of section 2.4's tension side: shortcuts that give the update of
//! [`super::tension_update_general`] bit for bit where they apply, and the split of the update
//! around the inversion of Eq. (15) that lets a batch invert several bonds together
//! ([`crate::laws::lockstep`]).
//!
//! - The start from the force ([`InversionMethod::PaperFromForce`]): a bond that keeps softening
//!   in one direction has its κ in its stored force (Eq. (10)); the step is taken from it while
//!   one iteration checks it (`keep_softening`).
//! - The unloading bond: a trial force whose own κ lies below the root for D_f is inside the
//!   current surface whatever the inversion returns, so the elastic step needs no inversion
//!   (`unloading`, every method).
//! - [`try_tension`], and its halves [`prepare_tension`] and [`finish_tension`]: the tension-side
//!   update as a value from a state only read, for a caller that stores it once finite.

use super::{
    elastic_inside, softened, tension_update_from, tension_update_general, FromBond, TensionUpdate,
    TensionValues, Trial, ON_SURFACE,
};
use crate::laws::curve::Inversion;
use crate::laws::{InversionMethod, Law, Step};
use crate::state::BondState;

/// The tension-side update of a damaged bond by itself, from a state that it only reads: what
/// [`crate::laws::update`] writes when it advances the bond by `du_n`, `du_s` (m), bit for bit, for
/// a bond that is damaged (0 < D_f < 1), not broken, and loaded on the tension side. None for every
/// other case, and for the step that breaks the bond
/// ([`crate::laws::frictional_contact::break_bond`] writes more); the full update handles those. A host's batch takes this path without backing the state
/// up, because nothing is written here.
#[inline(always)]
pub fn try_tension<C: FromBond>(
    law: &Law,
    st: &BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> Option<(TensionValues, Step)> {
    let p = prepare_tension::<C>(law, st, du_n, du_s)?;
    let update = tension_update(law, st, &p.trial, p.approach);
    (!update.breaks).then_some((update.values, update.step))
}

/// [`try_tension`] up to the inversion of Eq. (15): the trial force and what follows from it
/// and the state, for a caller that inverts several bonds' damage together
/// ([`crate::laws::exponential_softening::ExponentialCurve::newton_paper_lanes`]) and ends each by
/// [`finish_tension`]. None where `try_tension` is None before it inverts.
pub struct PendingTension<C> {
    trial: Trial<C>,
    approach: f64,
}

impl<C> PendingTension<C> {
    /// The bond's softening curve in the trial force's direction.
    #[inline(always)]
    pub fn curve(&self) -> &C {
        &self.trial.curve
    }
}

/// The first half of [`try_tension`] (see [`PendingTension`]).
#[inline(always)]
pub fn prepare_tension<C: FromBond>(
    law: &Law,
    st: &BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> Option<PendingTension<C>> {
    if st.is_broken() || !(st.damage > 0.0 && st.damage < 1.0) {
        return None;
    }
    // The trial forces of `laws::update` for a damaged bond; on the tension side the crack cap
    // of `close_crack` does not apply.
    let approach = st.approach + du_n;
    let f_n = law.kn * (approach - st.approach_plastic);
    if f_n > 0.0 {
        return None;
    }
    // Shear off the first axis: increments that are +0.0 (a 2D batch's constants) on stored
    // components that are zero. Then F_s + K_s·Δu_s is +0.0 there as in the general arithmetic
    // (only −0.0 + −0.0 keeps a sign), so the constants below give the same bits.
    let planar = du_s[1].to_bits() == 0
        && du_s[2].to_bits() == 0
        && st.force_shear[1] == 0.0
        && st.force_shear[2] == 0.0;
    let (stored, f_s) = if planar {
        // A 2D bond (or a 3D one sheared along its first tangent axis): the same values, with
        // the zero components known to the compiler, which leaves their arithmetic out.
        let stored = [st.force_shear[0], 0.0, 0.0];
        (stored, [stored[0] + law.ks * du_s[0], 0.0, 0.0])
    } else {
        let f_s = std::array::from_fn(|i| st.force_shear[i] + law.ks * du_s[i]);
        (st.force_shear, f_s)
    };
    let trial = Trial::<C>::new(law, st, stored, f_n, f_s)?;
    Some(PendingTension { trial, approach })
}

/// The second half of [`try_tension`] for an update whose inversion of Eq. (15) is `old`, the
/// one that the law's method gives for the bond's D_f: the same values, bit for bit.
#[inline(always)]
pub fn finish_tension<C: FromBond>(
    law: &Law,
    st: &BondState,
    pending: &PendingTension<C>,
    old: Inversion,
) -> Option<(TensionValues, Step)> {
    let strength_old = (1.0 - st.damage) * pending.trial.curve.stiffness() * old.kappa; // as in at_damage
    let update = tension_update_from(law, st, &pending.trial, pending.approach, old, strength_old);
    (!update.breaks).then_some((update.values, update.step))
}

/// The tension-side update of a bond in state `st` at the new `approach` (m) with the trial force
/// `trial`: κ from D_f by the inversion of Eq. (15), then an elastic step inside the current yield
/// surface or a softening step onto it.
#[inline(always)]
pub(super) fn tension_update<C: FromBond>(
    law: &Law,
    st: &BondState,
    trial: &Trial<C>,
    approach: f64,
) -> TensionUpdate {
    let mut check = None;
    if C::RETURNS_EXACT_GUESS && law.newton.method == InversionMethod::PaperFromForce {
        match keep_softening(law, st.damage, trial) {
            FromForce::Kept(kappa, advanced) => {
                let step = Step {
                    iterations: 1,
                    fallback: false,
                };
                return softened(law, st, trial, approach, kappa, advanced, step);
            }
            FromForce::OneStep(kappa) => {
                // Eq. (15) converged in the iteration's first step from the guess: the rest of
                // `tension_update_general` from that κ, in line.
                let old = Inversion {
                    kappa,
                    iterations: 1,
                    fallback: false,
                };
                let strength_old = (1.0 - st.damage) * trial.spring.k * kappa; // as in at_damage
                return tension_update_from(law, st, trial, approach, old, strength_old);
            }
            FromForce::Checked(ratio) => check = Some(ratio),
            FromForce::NotSoftening => {}
        }
    }
    if check.is_none() {
        if let Some(update) = unloading(law, st, trial, approach) {
            return update;
        }
    }
    tension_update_general(law, st, trial, approach, check)
}

/// What [`keep_softening`] found.
enum FromForce {
    /// The guess is the root and the bond softens: the new κ (m) and (S_sof(κ), energy
    /// dissipated on the way).
    Kept(f64, (f64, f64)),
    /// The guess is not the root, and the paper's iteration from it converged in its first step
    /// (a bond whose direction turned a little, as in a packing): that κ (m).
    OneStep(f64),
    /// The guess is not the root; [`SofteningCurve::root_check`]'s evaluation at it.
    Checked(f64),
    /// Not a softening step from the guess (the check was not made).
    NotSoftening,
}

/// The common softening step of [`InversionMethod::PaperFromForce`]: a bond that keeps softening
/// in one direction, whose stored force implies the κ that its D_f holds. The step along the curve
/// is taken from that guess at once, while the paper's Newton–Raphson (its first iteration) checks
/// that the guess is the root; so the exponential of the check runs beside the step's instead of
/// before it. Returns the new κ (m) and (S_sof(κ), energy dissipated on the way), the values that
/// [`tension_update_general`] computes from the same root, bit for bit; otherwise what the general
/// update needs to decide (the check's evaluation, which its inversion takes up).
#[inline(always)]
fn keep_softening<C: FromBond>(law: &Law, damage: f64, trial: &Trial<C>) -> FromForce {
    let (spring, curve, guess) = (&trial.spring, &trial.curve, trial.guess);
    let strength_old = (1.0 - damage) * spring.k * guess; // as in `SofteningCurve::at_damage`
    let increment = (trial.resultant - strength_old) * spring.compliance; // Eq. (16), as below
    let softens = guess >= curve.elastic_limit()
        && trial.resultant > strength_old * ON_SURFACE
        && guess + increment > guess;
    if !softens {
        return FromForce::NotSoftening;
    }
    let advanced = curve.advance(guess, strength_old, increment);
    let (root, check) = curve.root_check(damage, guess, &law.newton);
    if !root {
        return match curve.first_step_converged(damage, guess, check, &law.newton) {
            Some(kappa) => FromForce::OneStep(kappa),
            None => FromForce::Checked(check), // Eq. (15) from the guess needs more iterations
        };
    }
    FromForce::Kept(guess + increment, advanced)
}

/// The elastic step of an unloading bond, decided without the inversion of Eq. (15): a trial force
/// below the stored one (F_α < |F|) whose own κ (F_α = (1 − D_f)K_α κ, Eq. (10) in its direction)
/// lies below the root of Eq. (9) for D_f ([`SofteningCurve::clearly_below_root`]) is inside the
/// current surface, the paper's elastic case of section 2.4 ("within the yield surface determined
/// by D_f"), whatever κ the inversion would return; the values are the ones the update with the
/// inversion gives, bit for bit. None otherwise (a bond that loads on, or a curve without the
/// test). The inversion from u_e or from the force takes several iterations there, whose result
/// the elastic step does not use.
#[inline(always)]
fn unloading<C: FromBond>(
    law: &Law,
    st: &BondState,
    trial: &Trial<C>,
    approach: f64,
) -> Option<TensionUpdate> {
    // (1 − D_f)K_α times the guess is the stored force's resultant (Eq. (10)).
    let stored = (1.0 - st.damage) * trial.spring.k * trial.guess;
    let below_stored = trial.resultant < stored; // false for a NaN
    if !below_stored {
        return None;
    }
    let kappa = trial.resultant * trial.spring.compliance / (1.0 - st.damage);
    let step = Step {
        iterations: 0,
        fallback: false,
    };
    trial
        .curve
        .clearly_below_root(st.damage, kappa, &law.newton)
        .then(|| elastic_inside(st, trial, approach, step))
}

/// The unloading bond's elastic step (decided without the inversion of Eq. (15), as the full
/// update decides it) for a bond prepared by [`prepare_tension`]: its values where it applies.
#[inline(always)]
pub fn try_unloading<C: FromBond>(
    law: &Law,
    st: &BondState,
    pending: &PendingTension<C>,
) -> Option<TensionValues> {
    unloading(law, st, &pending.trial, pending.approach).map(|u| u.values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::{self, Geometry, LawParams};
    use crate::laws::curve::SofteningCurve;
    use crate::laws::exponential_softening::ExponentialCurve;
    use crate::laws::LawKind;

    /// u_e of section 3.1 in the normal direction (m).
    const U_E: f64 = 35e3 / 33e9;

    /// Section 3.1's exponential bond with the inversion `method`, softened along `alpha` (rad,
    /// from the normal) in 300 steps of u_e/100: its law and state.
    fn softened_along(method: InversionMethod, alpha: f64) -> (Law, BondState) {
        let mut params = LawParams::new(
            LawKind::ExponentialSoftening,
            33e9,
            16.5e9,
            35e3,
            35e3,
            0.5,
            25.0,
        );
        params.inversion = method as u32;
        let law = params.validate().unwrap();
        let mut block = api::create(&params, &Geometry::disk_2d(5e-3, 5e-3, 1.0)).unwrap();
        let st = BondState::from_slice_mut(&mut block);
        for _ in 0..300 {
            let d = 0.01 * U_E;
            crate::laws::update(&law, st, -d * alpha.cos(), [d * alpha.sin(), 0.0, 0.0]);
        }
        (law, *st)
    }

    /// The bits of `st` with `values` stored.
    fn bits_with(st: &BondState, values: &TensionValues) -> [u64; crate::state::STATE_LEN] {
        let mut s = *st;
        values.store(&mut s);
        s.as_array().map(f64::to_bits)
    }

    /// The in-line first step of the start from the force ([`FromForce::OneStep`]) gives the
    /// general update's values, bit for bit: bonds softened along 0–45°, then loaded 2–20° off
    /// that direction, as in a packing.
    #[test]
    fn one_step_from_the_force_is_the_general_update() {
        let mut one_step = 0;
        for a in 0..10 {
            let alpha = (a as f64 * 5.0).to_radians();
            let (law, st) = softened_along(InversionMethod::PaperFromForce, alpha);
            for turn in [2.0f64, 5.0, 10.0, 20.0] {
                let beta = alpha + turn.to_radians();
                let mut s = st;
                for _ in 0..50 {
                    let d = 1e-4 * U_E;
                    let (du_n, du_s) = (-d * beta.cos(), [d * beta.sin(), 0.0, 0.0]);
                    let p = prepare_tension::<ExponentialCurve>(&law, &s, du_n, du_s).unwrap();
                    if let FromForce::OneStep(_) = keep_softening(&law, s.damage, &p.trial) {
                        one_step += 1;
                        let trial = &p.trial;
                        let (_, check) = trial.curve.root_check(s.damage, trial.guess, &law.newton);
                        let fast = tension_update(&law, &s, trial, p.approach);
                        let general =
                            tension_update_general(&law, &s, trial, p.approach, Some(check));
                        assert_eq!(
                            bits_with(&s, &fast.values),
                            bits_with(&s, &general.values),
                            "softened along {a}·5°, turned {turn}°"
                        );
                    }
                    crate::laws::update(&law, &mut s, du_n, du_s);
                }
            }
        }
        assert!(one_step >= 500, "{one_step} of 2000 updates in one step");
    }

    /// [`unloading`]'s elastic step is the update with the inversion of Eq. (15), bit for bit,
    /// for both starts: bonds softened along 0–45°, then unloaded in steps of u_e/50, 0–20° off
    /// that direction, until they reach the compression side.
    #[test]
    fn unloading_is_the_update_with_the_inversion() {
        for method in [InversionMethod::Paper, InversionMethod::PaperFromForce] {
            let mut skipped = 0;
            for a in 0..10 {
                let alpha = (a as f64 * 5.0).to_radians();
                let (law, st) = softened_along(method, alpha);
                for turn in [0.0f64, 5.0, 20.0] {
                    let beta = alpha + turn.to_radians();
                    let mut s = st;
                    for _ in 0..40 {
                        let d = -0.02 * U_E;
                        let (du_n, du_s) = (-d * beta.cos(), [d * beta.sin(), 0.0, 0.0]);
                        let Some(p) = prepare_tension::<ExponentialCurve>(&law, &s, du_n, du_s)
                        else {
                            break; // past the plastic approach: the compression side
                        };
                        if let Some(quick) = unloading(&law, &s, &p.trial, p.approach) {
                            skipped += 1;
                            let full = tension_update_general(&law, &s, &p.trial, p.approach, None);
                            assert_eq!(
                                bits_with(&s, &quick.values),
                                bits_with(&s, &full.values),
                                "{method:?}, softened along {a}·5°, turned {turn}°"
                            );
                            assert!(full.step.iterations >= 1 && !full.breaks);
                        }
                        crate::laws::update(&law, &mut s, du_n, du_s);
                    }
                }
            }
            assert!(
                skipped >= 600,
                "{method:?}: {skipped} unloading steps decided"
            );
        }
    }
}
