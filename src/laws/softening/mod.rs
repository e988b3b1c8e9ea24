//! The progressive-softening algorithm of section 2.4, shared by both softening laws.
//!
//! Tension side (trial F_n ≤ 0): the elliptic yield surface of Eq. (7)–(8) in the direction α
//! of the trial resultant. The previous κ is recovered from D_f (Eq. (15)); the softened strength
//! S_sof = (1 − D_f)K_α κ (Eq. (10)) and the plastic displacement u_p = D_f κ (Eq. (11)) follow.
//! If the trial resultant exceeds S_sof, the new κ = u_p + F_α/K_α (Eq. (16)) gives the new D_f
//! and strength, and both forces are scaled to it, keeping their direction (Eq. (17)).
//!
//! Compression side (trial F_n > 0): Mohr–Coulomb, F_s = S_s + μF_n. The same algorithm runs on
//! the shear spring with F_α replaced by |F_s| − μF_n and u_α by u_s (α = 90°), and F_n unchanged.
//!
//! Energy: the fracture energy dissipated in a step is the closed-form difference
//! G(κ_new) − G(κ_old) along the curve, so a monotonic path is exact to round-off. On the tension
//! side it is split between the springs in the ratio of their elastic energies,
//! K_α cos²α/K_n : K_α sin²α/K_s, which is g_n : g_s of Table 1 on the paper's path.
//!
//! This file reads as the algorithm, top to bottom: [`update`] → crack closure → the tension side
//! (`Trial` → κ by Eq. (15) in `tension_update_general` → elastic inside the surface, or
//! `softened` onto it) → the compression side (`compression_shear`). On the tension side the
//! values are computed from a state that is only read and then stored, so that a host's batch can
//! take them too ([`try_tension`]). The accelerations that skip work where it cannot change the
//! result (the start of the inversion from the force, the unloading bond's elastic step, the
//! batch's split of the update around the inversion) are in `fast.rs`, kept honest by
//! bit-identity tests there and in tests/laws.rs.

mod fast;

pub use fast::{finish_tension, prepare_tension, try_tension, try_unloading, PendingTension};

use super::curve::{SofteningCurve, Spring};
use super::direction::ForceSquares;
use super::{frictional_contact, norm3, scale3, Law, Step};
use crate::state::BondState;

/// A force within this factor of the current strength is on the yield surface, not beyond it:
/// the strength recovered from the stored D_f (Eq. (9)–(10) after the inversion of Eq. (15))
/// carries a few ulps of round-off, and an elastic reload to the point where softening stopped
/// must not soften again.
const ON_SURFACE: f64 = 1.0 + 4.0 * f64::EPSILON;

/// A softening curve built from a bond's spring in one direction.
pub trait FromBond: SofteningCurve {
    /// Curve of the spring's strength, stiffness and fracture work.
    fn from_spring(spring: &Spring) -> Self;
}

impl FromBond for super::exponential_softening::ExponentialCurve {
    #[inline(always)]
    fn from_spring(spring: &Spring) -> Self {
        Self::from_spring(spring)
    }
}

impl FromBond for super::linear_softening::LinearCurve {
    #[inline(always)]
    fn from_spring(spring: &Spring) -> Self {
        Self::from_spring(spring)
    }
}

/// Update with trial forces `f_n`, `f_s`.
#[inline(always)]
pub fn update<C: FromBond>(law: &Law, st: &mut BondState, f_n: f64, f_s: [f64; 3]) -> Step {
    if st.damage == 0.0 && inside_initial_surface(law, st, f_n, f_s) {
        accept(st, f_n, f_s); // the common elastic case, inlined into the caller's loop
        return Step::default();
    }
    // Shear components as scalars: an array passed to an outlined function lives in memory, and
    // the elastic path's vector load of it stalled on store forwarding (a fifth of its time).
    update_inelastic::<C>(law, st, f_n, f_s[0], f_s[1], f_s[2])
}

/// Everything but the intact elastic case.
#[inline(never)]
fn update_inelastic<C: FromBond>(
    law: &Law,
    st: &mut BondState,
    f_n: f64,
    s0: f64,
    s1: f64,
    s2: f64,
) -> Step {
    let f_s = [s0, s1, s2];
    let f_n = close_crack(law, st, f_n);
    if st.damage >= 1.0 {
        // D_f = 1 leaves no strength and Eq. (9) has no finite κ: the bond is broken.
        accept(st, f_n, f_s);
        frictional_contact::break_bond(law, st);
        return Step::default();
    }
    if st.damage == 0.0 && inside_initial_surface(law, st, f_n, f_s) {
        accept(st, f_n, f_s); // reached when the crack cap brought the force back inside
        return Step::default();
    }
    if f_n <= 0.0 {
        tension_shear::<C>(law, st, f_n, f_s)
    } else {
        compression_shear::<C>(law, st, f_n, f_s)
    }
}

/// Crack closure (the paper is silent on it): a damaged bond's normal spring is unloaded at its
/// plastic approach, so a bond whose crack is still open could push. Its compression is capped by
/// the intact bond's force at the same approach, K_n·(approach − reference), so that an open crack
/// carries no compression. The normal force is then a continuous, path-independent function of the
/// approach at fixed D_f (K_n(a − a_p) in tension, 0 while the crack is open, K_n(a − a_ref) once it
/// has closed) whose potential is F_n²/(2K_n): the cap stores and dissipates nothing.
fn close_crack(law: &Law, st: &BondState, f_n: f64) -> f64 {
    if st.damage == 0.0 || f_n <= 0.0 {
        return f_n;
    }
    f_n.min((law.kn * (st.approach - st.approach_reference)).max(0.0))
}

/// The initial yield surface of Eq. (7): F_n²/S_n² + F_s²/S_s² ≤ 1 in tension (F_n ≤ 0),
/// |F_s| ≤ S_s + μF_n in compression.
#[inline(always)]
pub(crate) fn inside_initial_surface(law: &Law, st: &BondState, f_n: f64, f_s: [f64; 3]) -> bool {
    let s2 = f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2];
    if f_n <= 0.0 {
        // F_n²/S_n² + F_s²/S_s² ≤ 1, multiplied out (no division on the common path).
        let (sn2, ss2) = (
            st.strength_normal * st.strength_normal,
            st.strength_shear * st.strength_shear,
        );
        f_n * f_n * ss2 + s2 * sn2 <= sn2 * ss2
    } else {
        let cap = st.strength_shear + law.friction * f_n;
        s2 <= cap * cap
    }
}

#[inline]
fn accept(st: &mut BondState, f_n: f64, f_s: [f64; 3]) {
    st.force_normal = f_n;
    st.force_shear = f_s;
}

fn tension_shear<C: FromBond>(law: &Law, st: &mut BondState, f_n: f64, f_s: [f64; 3]) -> Step {
    let Some(trial) = Trial::<C>::new(law, st, st.force_shear, f_n, f_s) else {
        accept(st, f_n, f_s); // no force: nothing to soften
        return Step::default();
    };
    let update = fast::tension_update(law, st, &trial, st.approach);
    update.values.store(st);
    if update.breaks {
        frictional_contact::break_bond(law, st);
    }
    update.step
}

/// The elastic trial force on the tension side, and what the update derives from it and the state
/// alone.
struct Trial<C> {
    f_n: f64,
    f_s: [f64; 3],
    /// F_α of Eq. (1) (N) and its reciprocal.
    resultant: f64,
    inv_resultant: f64,
    /// The normal spring's share of the elastic energy ([`ForceSquares::spring`]).
    share_n: f64,
    /// The spring in the trial force's direction (Eq. (6), (8)) and its softening curve.
    spring: Spring,
    curve: C,
    /// The κ that the stored force implies (m), the from-force start of Eq. (15).
    guess: f64,
}

impl<C: FromBond> Trial<C> {
    /// The trial force (`f_n` ≤ 0) of a bond in state `st`, whose stored shear force is
    /// `stored_shear` (N; passed apart so that a 2D caller can give its zero components as
    /// constants); None when the trial force is zero.
    #[inline(always)]
    fn new(
        law: &Law,
        st: &BondState,
        stored_shear: [f64; 3],
        f_n: f64,
        f_s: [f64; 3],
    ) -> Option<Self> {
        let squares = ForceSquares {
            normal: f_n * f_n,
            shear: f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2],
        };
        // Eq. (1); a plain square root (hypot's overflow guard is the caller's: a non-finite
        // result is refused and the state restored).
        let resultant2 = squares.resultant2();
        let resultant = resultant2.sqrt();
        if resultant == 0.0 {
            return None;
        }
        // Eq. (6) and (8): K_α, S_α and their reciprocals, divisions side by side.
        let (spring, share_n, inv_resultant) = squares.spring(
            resultant,
            (law.compliance_normal, law.compliance_shear),
            (st.strength_normal, st.strength_shear),
            law.fracture_work(st),
        );
        let curve = C::from_spring(&spring);
        // A start for the inversion: the κ that the stored force implies by Eq. (10), exact while
        // the bond sits on its yield surface (F_α = (1 − D_f)K_α κ). The division by 1 − D_f
        // first: it needs the state only, so it runs beside the trial force's square root instead
        // of after the spring's divisions (a link fewer on the update's dependent chain).
        let guess = tension_resultant(st.force_normal, stored_shear) / (1.0 - st.damage)
            * spring.compliance;
        Some(Trial {
            f_n,
            f_s,
            resultant,
            inv_resultant,
            share_n,
            spring,
            curve,
            guess,
        })
    }
}

/// The resultant of the stored force, normal `f_n` and shear `f_s` (N), if it is on the tension
/// side (Eq. (1)), else 0.
#[inline(always)]
fn tension_resultant(f_n: f64, f_s: [f64; 3]) -> f64 {
    if f_n > 0.0 {
        0.0
    } else {
        (f_n * f_n + f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2]).sqrt()
    }
}

/// The values that a tension-side update writes into the state: forces, approaches, damage and
/// dissipation. Computed from a state that is only read, so that a caller can store them once it
/// knows that they are finite.
#[derive(Clone, Copy, Debug)]
pub struct TensionValues {
    /// Normal approach (m).
    pub approach: f64,
    /// Normal force F_n (N), compression positive.
    pub force_normal: f64,
    /// Shear force (N).
    pub force_shear: [f64; 3],
    /// Plastic approach (m).
    pub approach_plastic: f64,
    /// Damage D_f.
    pub damage: f64,
    /// Fracture energy dissipated by the normal spring so far (J).
    pub dissipated_normal: f64,
    /// Fracture energy dissipated by the shear spring so far (J).
    pub dissipated_shear: f64,
}

impl TensionValues {
    /// True when every value is finite: one sum, through which a NaN or an infinity propagates
    /// (a sum that only overflowed reads as not finite, and the caller takes the general path,
    /// which tells the two apart).
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        let f = self.force_shear;
        let f2 = self.force_normal * self.force_normal + f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
        (f2 + self.approach
            + self.approach_plastic
            + self.damage
            + self.dissipated_normal
            + self.dissipated_shear)
            .is_finite()
    }

    /// Write the values into the state.
    #[inline(always)]
    pub fn store(&self, st: &mut BondState) {
        st.approach = self.approach;
        st.force_normal = self.force_normal;
        st.force_shear = self.force_shear;
        st.approach_plastic = self.approach_plastic;
        st.damage = self.damage;
        st.dissipated_normal = self.dissipated_normal;
        st.dissipated_shear = self.dissipated_shear;
    }
}

/// A tension-side update: the values, the inversion's count, and whether the bond breaks.
struct TensionUpdate {
    values: TensionValues,
    step: Step,
    breaks: bool,
}

/// Every tension-side update but [`keep_softening`]'s.
#[inline(never)]
fn tension_update_general<C: FromBond>(
    law: &Law,
    st: &BondState,
    trial: &Trial<C>,
    approach: f64,
    check: Option<f64>,
) -> TensionUpdate {
    let (spring, curve) = (&trial.spring, &trial.curve);
    // Eq. (15), taking up the check of keep_softening where it was made.
    let (old, strength_old) = match check {
        Some(check) => {
            let inv = curve.kappa_after_check(st.damage, &law.newton, trial.guess, check);
            (inv, (1.0 - st.damage) * spring.k * inv.kappa) // as in at_damage
        }
        None => curve.at_damage(st.damage, &law.newton, || trial.guess),
    };
    tension_update_from(law, st, trial, approach, old, strength_old)
}

/// [`tension_update_general`] after its inversion: κ_old = `old.kappa` (m) and S_old =
/// (1 − D_f)K_α κ_old = `strength_old` (N).
#[inline(always)]
fn tension_update_from<C: FromBond>(
    law: &Law,
    st: &BondState,
    trial: &Trial<C>,
    approach: f64,
    old: super::curve::Inversion,
    strength_old: f64,
) -> TensionUpdate {
    let curve = &trial.curve;
    let spring = &trial.spring;
    let step = Step {
        iterations: old.iterations,
        fallback: old.fallback,
    };
    // Eq. (16), κ = u_p + F_α/K_α with u_p = D_f κ_old (Eq. (11)); as an increment over κ_old,
    // with S_old = (1 − D_f)K_α κ_old (Eq. (10)): κ − κ_old = (F_α − S_old)/K_α.
    let increment = (trial.resultant - strength_old) * spring.compliance;
    let kappa = old.kappa + increment;
    // Inside the current yield surface, or on it to round-off: elastic.
    if trial.resultant <= strength_old * ON_SURFACE || kappa <= old.kappa {
        return elastic_inside(st, trial, approach, step);
    }
    let advanced = curve.advance(old.kappa, strength_old, increment);
    softened(law, st, trial, approach, kappa, advanced, step)
}

/// The elastic step inside the current yield surface: the trial forces, D_f and the dissipation
/// kept.
#[inline(always)]
fn elastic_inside<C>(st: &BondState, trial: &Trial<C>, approach: f64, step: Step) -> TensionUpdate {
    let values = TensionValues {
        approach,
        force_normal: trial.f_n,
        force_shear: trial.f_s,
        approach_plastic: st.approach_plastic,
        damage: st.damage,
        dissipated_normal: st.dissipated_normal,
        dissipated_shear: st.dissipated_shear,
    };
    TensionUpdate {
        values,
        step,
        breaks: false,
    }
}

/// A softening step to κ, with `advanced` = (S_sof(κ), energy dissipated on the way): the forces
/// scaled onto the new surface in their direction (Eq. (17)), D_f by Eq. (9), the dissipation
/// split between the springs, and the bond broken once the curve is exhausted.
#[inline(always)]
fn softened<C: FromBond>(
    law: &Law,
    st: &BondState,
    trial: &Trial<C>,
    approach: f64,
    kappa: f64,
    (strength, g): (f64, f64),
    step: Step,
) -> TensionUpdate {
    let inv_k_kappa = trial.spring.compliance / kappa;
    let scale = strength * trial.inv_resultant; // Eq. (17)
    let force_normal = trial.f_n * scale;
    let values = TensionValues {
        approach,
        force_normal,
        force_shear: scale3(trial.f_s, scale),
        approach_plastic: approach - force_normal * law.compliance_normal, // F_n = 0 there
        damage: (1.0 - strength * inv_k_kappa).max(st.damage),             // Eq. (9)
        dissipated_normal: st.dissipated_normal + g * trial.share_n,
        dissipated_shear: st.dissipated_shear + g * (1.0 - trial.share_n),
    };
    TensionUpdate {
        values,
        step,
        breaks: trial.curve.is_exhausted_at(kappa, strength),
    }
}

fn compression_shear<C: FromBond>(law: &Law, st: &mut BondState, f_n: f64, f_s: [f64; 3]) -> Step {
    let shear = norm3(f_s);
    let friction = law.friction * f_n;
    let excess = shear - friction; // F_s − μF_n, the ordinate of Fig. 5 in shear
    let (inv_s, work) = (1.0 / st.strength_shear, law.fracture_work(st));
    let curve = C::from_spring(&Spring {
        s: st.strength_shear,
        inv_s,
        k: law.ks,
        compliance: law.compliance_shear,
        work,
        softening_stiffness: 1.0 / (2.0 * work * inv_s * inv_s - law.compliance_shear),
    });
    let guess = || {
        let stored = norm3(st.force_shear) - law.friction * st.force_normal.max(0.0);
        stored / ((1.0 - st.damage) * law.ks) // as in tension_shear
    };
    let (old, strength_old) = curve.at_damage(st.damage, &law.newton, guess);
    let step = Step {
        iterations: old.iterations,
        fallback: old.fallback,
    };
    if excess <= strength_old * ON_SURFACE {
        accept(st, f_n, f_s);
        return step;
    }
    let slip_old = st.damage * old.kappa; // u_p = D_f κ, Eq. (11)
    let increment = (excess - strength_old) * law.compliance_shear; // Eq. (16) with u_s, as above
    let kappa = old.kappa + increment;
    if kappa <= old.kappa {
        accept(st, f_n, f_s);
        return step;
    }
    let (strength, g) = curve.advance(old.kappa, strength_old, increment);
    st.dissipated_shear += g;
    st.friction_work += friction * (kappa - strength / law.ks - slip_old);
    let magnitude = strength + friction;
    accept(st, f_n, scale3(f_s, magnitude / shear));
    st.damage = (1.0 - strength / (law.ks * kappa)).max(st.damage);
    if curve.is_exhausted_at(kappa, strength) {
        frictional_contact::break_bond(law, st);
    }
    step
}
