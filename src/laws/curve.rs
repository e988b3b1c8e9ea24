//! The softening branch in one loading direction, shared by the two softening laws.
//!
//! A curve is elastic up to the elastic limit (u_e = S/K, force S), then softens with the
//! cumulative displacement κ (the largest u_α reached, "u_α on the strength curve" of Fig. 5).
//! Each law gives the softened strength (Eq. (10) for the exponential law) and the inverse of its
//! damage function (Eq. (15)); the damage, the plastic displacement and the dissipated energy
//! follow from them in the same way for both.

use crate::laws::{InversionMethod, Newton};

/// Result of inverting the damage function D_f(κ) for κ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inversion {
    /// Displacement κ on the strength curve (m).
    pub kappa: f64,
    /// Iterations used (0 for a closed form).
    pub iterations: u32,
    /// True when the paper's Newton–Raphson did not converge within its cap and the robust
    /// log-space solve of [`crate::laws::exponential_softening`] gave the answer.
    pub fallback: bool,
}

/// A bond's spring in one loading direction: strength, stiffness and fracture work, with the
/// reciprocals that the update has computed anyway, so that a curve is built without divisions of
/// its own (they sit on the update's critical path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Strength S (N).
    pub s: f64,
    /// 1/S (1/N).
    pub inv_s: f64,
    /// Stiffness K (N/m).
    pub k: f64,
    /// Compliance 1/K (m/N).
    pub compliance: f64,
    /// Fracture work A·g_f (J).
    pub work: f64,
    /// 1/(2·work/S² − 1/K) (N/m), the slope of the straight softening branch of the same fracture
    /// work: the exponential curve's 1/(u_f − u_e) is 2·this/S by Eq. (14). It is positive where
    /// the curve has no snap-back, and an update computes it beside the square roots of the
    /// resultant, before S is known.
    pub softening_stiffness: f64,
}

impl Spring {
    /// The spring of strength `s` (N), stiffness `k` (N/m) and fracture work `work` (J).
    pub fn new(s: f64, k: f64, work: f64) -> Self {
        let (inv_s, compliance) = (1.0 / s, 1.0 / k);
        Spring {
            s,
            inv_s,
            k,
            compliance,
            work,
            softening_stiffness: 1.0 / (2.0 * work * inv_s * inv_s - compliance),
        }
    }
}

/// A softening curve F(κ) for one direction.
pub trait SofteningCurve {
    /// True when [`SofteningCurve::kappa_from_damage_from`] returns the guess itself, bit for
    /// bit, whenever the paper's iteration from it converges at once
    /// ([`InversionMethod::PaperFromForce`]); the update then begins the step from the guess
    /// while the inversion checks it.
    const RETURNS_EXACT_GUESS: bool = false;

    /// Strength S (N) at the elastic limit.
    fn strength(&self) -> f64;
    /// Stiffness K (N/m) of the elastic branch (K_α, or K_s for shear under compression).
    fn stiffness(&self) -> f64;
    /// Softened strength S_sof(κ) (N) for κ ≥ u_e (Eq. (10) for the exponential law).
    fn softened_strength(&self, kappa: f64) -> f64;
    /// κ for a damage value D_f (Eq. (15) for the exponential law).
    fn kappa_from_damage(&self, damage: f64, newton: &Newton) -> Inversion;
    /// Energy dissipated (J) when the bond has softened to κ: the work done along the curve up to
    /// κ less the elastic energy it would give back on unloading. Closed form, zero at u_e.
    fn dissipated(&self, kappa: f64) -> f64;
    /// True when the bond counts as broken at κ (no strength left to carry).
    fn is_exhausted(&self, kappa: f64) -> bool;

    /// Elastic limit displacement u_e = S/K (m).
    fn elastic_limit(&self) -> f64 {
        self.strength() / self.stiffness()
    }

    /// Damage D_f(κ) = 1 − S_sof(κ) / (K κ), Eq. (9)–(10); zero on the elastic branch.
    fn damage(&self, kappa: f64) -> f64 {
        if kappa <= self.elastic_limit() {
            0.0
        } else {
            1.0 - self.softened_strength(kappa) / (self.stiffness() * kappa)
        }
    }

    /// Plastic displacement u_p = κ − S_sof(κ)/K = D_f κ, Eq. (11) (m).
    fn plastic_displacement(&self, kappa: f64) -> f64 {
        kappa - self.softened_strength(kappa) / self.stiffness()
    }

    /// The point of the curve for a stored D_f: κ by the inversion of Eq. (15) (from `guess()`,
    /// a starting κ in m, evaluated only by a method that uses one), and the softened strength
    /// there, S_sof = (1 − D_f)Kκ by Eq. (9)–(10), which needs no further evaluation of the curve.
    fn at_damage(
        &self,
        damage: f64,
        newton: &Newton,
        guess: impl FnOnce() -> f64,
    ) -> (Inversion, f64) {
        let guess = if newton.method == InversionMethod::PaperFromForce {
            guess()
        } else {
            0.0
        };
        let inv = self.kappa_from_damage_from(damage, newton, guess);
        (inv, (1.0 - damage) * self.stiffness() * inv.kappa)
    }

    /// True when the bond counts as broken at κ, whose softened strength `strength` is known.
    fn is_exhausted_at(&self, kappa: f64, _strength: f64) -> bool {
        self.is_exhausted(kappa)
    }

    /// For [`Self::RETURNS_EXACT_GUESS`] curves: whether the paper's iteration started at `kappa`
    /// (m) stops there after one iteration (`kappa` is the root to round-off), and that
    /// iteration's evaluation, which [`Self::kappa_after_check`] takes up where it is not the
    /// root. (false, NaN) by default.
    fn root_check(&self, _damage: f64, _kappa: f64, _newton: &Newton) -> (bool, f64) {
        (false, f64::NAN)
    }

    /// Whether `kappa` (m) lies below the κ of the damage `damage` (0 < D_f < 1) by more than the
    /// inversion of Eq. (15) with `newton` can err, so that a trial force whose κ-equivalent it is
    /// lies inside the current yield surface whatever the inversion returns. One evaluation of the
    /// curve instead of the inversion, for an unloading bond (every inversion method). False by
    /// default (the update then inverts).
    fn clearly_below_root(&self, _damage: f64, _kappa: f64, _newton: &Newton) -> bool {
        false
    }

    /// For [`Self::RETURNS_EXACT_GUESS`] curves: the κ (m) of [`Self::kappa_after_check`] from
    /// `guess` with `check` at `damage` where the paper's iteration converges in its first step, else None
    /// (the default).
    fn first_step_converged(
        &self,
        _damage: f64,
        _guess: f64,
        _check: f64,
        _newton: &Newton,
    ) -> Option<f64> {
        None
    }

    /// [`SofteningCurve::kappa_from_damage_from`] from `guess` (m), whose first iteration
    /// [`Self::root_check`] evaluated as `check` at the same damage: the same result, without
    /// evaluating it again.
    fn kappa_after_check(
        &self,
        damage: f64,
        newton: &Newton,
        guess: f64,
        _check: f64,
    ) -> Inversion {
        self.kappa_from_damage_from(damage, newton, guess)
    }

    /// [`SofteningCurve::kappa_from_damage`] with a starting guess κ (m; ignored by default).
    fn kappa_from_damage_from(&self, damage: f64, newton: &Newton, _guess: f64) -> Inversion {
        self.kappa_from_damage(damage, newton)
    }

    /// Advance from (κ_old, S_sof(κ_old)) by `increment` = κ_new − κ_old > 0: the new softened
    /// strength and the energy dissipated between them, G(κ_new) − G(κ_old). The default
    /// evaluates the curve; a law overrides it where an incremental form is cheaper.
    fn advance(&self, kappa_old: f64, _strength_old: f64, increment: f64) -> (f64, f64) {
        let kappa_new = kappa_old + increment;
        (
            self.softened_strength(kappa_new),
            self.dissipated(kappa_new) - self.dissipated(kappa_old),
        )
    }
}
