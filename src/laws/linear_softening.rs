//! The linear softening bond: the same yield surface and flow rule as the exponential bond
//! (Eq. (7), (8), (16), (17)), with a straight softening branch from (u_e, S) to (u_f, 0).
//!
//! Regularization: the area under F(u) is the triangle S·u_f/2, so u_f = 2·A·g_f/S gives the
//! prescribed fracture work A·g_f whatever the bond radius (the linear analogue of Eq. (14)).
//! Its damage function inverts in closed form, so no iteration is needed.

use super::curve::{Inversion, SofteningCurve, Spring};
use super::Newton;

/// Linear softening curve in one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearCurve {
    /// S (N).
    pub s: f64,
    /// K (N/m).
    pub k: f64,
    /// u_e = S/K (m).
    pub u_e: f64,
    /// u_f (m), where the strength reaches zero.
    pub u_f: f64,
}

impl LinearCurve {
    /// Curve for strength `s` (N), stiffness `k` (N/m) and fracture work `work` = A·g_f (J).
    pub fn new(s: f64, k: f64, work: f64) -> Self {
        Self::from_spring(&Spring::new(s, k, work))
    }

    /// The curve of a spring whose reciprocals are known: no division.
    #[inline(always)]
    pub fn from_spring(spring: &Spring) -> Self {
        LinearCurve {
            s: spring.s,
            k: spring.k,
            u_e: spring.s * spring.compliance,
            u_f: 2.0 * spring.work * spring.inv_s,
        }
    }

    /// Remaining strength fraction r = (u_f − κ)/(u_f − u_e), clamped to [0, 1].
    fn remaining(&self, kappa: f64) -> f64 {
        ((self.u_f - kappa) / (self.u_f - self.u_e)).clamp(0.0, 1.0)
    }
}

impl SofteningCurve for LinearCurve {
    fn strength(&self) -> f64 {
        self.s
    }

    fn stiffness(&self) -> f64 {
        self.k
    }

    fn elastic_limit(&self) -> f64 {
        self.u_e
    }

    fn softened_strength(&self, kappa: f64) -> f64 {
        self.s * self.remaining(kappa)
    }

    /// Closed form of (1 − D)Kκ = S(u_f − κ)/(u_f − u_e): κ = S u_f / ((1 − D)K(u_f − u_e) + S).
    fn kappa_from_damage(&self, damage: f64, _newton: &Newton) -> Inversion {
        let kappa = self.s * self.u_f / ((1.0 - damage) * self.k * (self.u_f - self.u_e) + self.s);
        Inversion {
            kappa,
            iterations: 0,
            fallback: false,
        }
    }

    /// G(κ) = (1 − r²)·S·u_f/2: work S u_e/2 + S(u_f − u_e)(1 − r²)/2 less the stored S²r²/(2K).
    fn dissipated(&self, kappa: f64) -> f64 {
        let r = self.remaining(kappa);
        0.5 * self.s * self.u_f * (1.0 - r * r)
    }

    fn is_exhausted(&self, kappa: f64) -> bool {
        kappa >= self.u_f
    }
}
