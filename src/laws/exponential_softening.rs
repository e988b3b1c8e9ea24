//! The paper's energy-balanced exponential softening bond (section 2).
//!
//! - Damage, Eq. (9): D_f = 1 − (u_e/κ)·exp(−(κ − u_e)/(u_f − u_e)) for κ > u_e.
//! - Softened strength, Eq. (10): S_sof = S·exp(−(κ − u_e)/(u_f − u_e)).
//! - Fracture-energy regularization by bond radius, Eq. (14): u_f = S/(2K) + A·g_f/S, with
//!   A = 2R̄t in 2D, so that the area under F(u) is A·g_f whatever the radius (Eq. (12)).
//! - The paper keeps D_f as the state and recovers κ by Newton–Raphson from u_e, Eq. (15).
//!   As D_f → 1 the paper's iteration needs about one iteration per unit of (κ − u_e)/(u_f − u_e),
//!   and it has no root once D_f rounds to 1. When it exceeds its cap it falls back to a Newton
//!   solve of the same equation in log form (a Lambert-W problem), which converges in a few
//!   iterations for every D_f < 1. Both are exact inverses; the fallback is flagged.

use super::curve::{Inversion, SofteningCurve, Spring};
use super::{elementary, InversionMethod, Newton};

/// The bond is treated as broken once its softened strength falls below this fraction of S.
/// The energy of the exponential tail left unworked is then below 1e-6 of A·g_f.
pub const BREAK_STRENGTH_RATIO: f64 = 1e-6;

/// A start whose first Newton step is below this fraction of it is the root to round-off: the
/// guess from the force of a bond that stays on its yield surface lands within a few ulps (the
/// stored force and D_f are themselves rounded), and a step this small moves κ by less than the
/// rounding of D_f does.
const START_IS_ROOT: f64 = 16.0 * f64::EPSILON;

/// Exponential softening curve in one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExponentialCurve {
    /// S (N).
    pub s: f64,
    /// 1/S (1/N).
    pub inv_s: f64,
    /// K (N/m).
    pub k: f64,
    /// u_e = S/K (m).
    pub u_e: f64,
    /// 1/u_e = K/S (1/m).
    pub inv_u_e: f64,
    /// u_f − u_e (m), the decay length of Eq. (9).
    pub delta: f64,
    /// 1/(u_f − u_e) (1/m).
    pub inv_delta: f64,
}

impl ExponentialCurve {
    /// Curve for strength `s` (N), stiffness `k` (N/m) and fracture work `work` = A·g_f (J),
    /// regularized by Eq. (14). The caller guarantees u_f > u_e (see [`crate::laws::snap_back_margin`]).
    pub fn new(s: f64, k: f64, work: f64) -> Self {
        Self::from_spring(&Spring::new(s, k, work))
    }

    /// The curve of a spring whose reciprocals are known: no division.
    #[inline(always)]
    pub fn from_spring(spring: &Spring) -> Self {
        let Spring {
            s,
            inv_s,
            k,
            compliance,
            work,
            softening_stiffness,
        } = *spring;
        let u_e = s * compliance;
        ExponentialCurve {
            s,
            inv_s,
            k,
            u_e,
            inv_u_e: k * inv_s,
            delta: work * inv_s - 0.5 * u_e, // u_f − u_e, u_f = S/(2K) + A·g_f/S by Eq. (14)
            // 1/(u_f − u_e) = (2/S)/(2A g_f/S² − 1/K) by Eq. (14).
            inv_delta: 2.0 * inv_s * softening_stiffness,
        }
    }

    /// u_f of Eq. (14) (m).
    pub fn u_f(&self) -> f64 {
        self.u_e + self.delta
    }

    /// The paper's Newton–Raphson, Eq. (15), started at u_e. Returns κ, the iteration count and
    /// whether it converged (|Δκ| ≤ tolerance within the cap, all iterates finite).
    pub fn newton_paper(&self, damage: f64, newton: &Newton) -> (f64, u32, bool) {
        self.newton_paper_from(self.u_e, damage, newton)
    }

    /// The paper's Newton–Raphson on Eq. (9) from the start `u`.
    ///
    /// With a = 1 − D_f(u) = (u_e/u)e^(−x), x = (u − u_e)/δ (Eq. (9)), and dD_f/dκ = a(1/u + 1/δ),
    /// the Newton step (D_f(u) − D_f)/(dD_f/dκ) is ((1 − D_f)/a − 1)·uδ/(u + δ), evaluated so: 1/a
    /// = (u/u_e)e^x needs no division, and uδ/(u + δ) depends on u alone, so no division waits
    /// for the exponential. (It also keeps the digits that 1 − a − D_f loses as D_f → 1.)
    pub fn newton_paper_from(&self, u: f64, damage: f64, newton: &Newton) -> (f64, u32, bool) {
        self.newton_paper_run(u, None, damage, newton)
    }

    /// [`Self::newton_paper_from`] whose first iteration's ratio at `u` (`first`, of
    /// [`Self::newton_ratio`]) is known: the check of the from-force start has evaluated it.
    fn newton_paper_after(
        &self,
        u: f64,
        first: f64,
        damage: f64,
        newton: &Newton,
    ) -> (f64, u32, bool) {
        self.newton_paper_run(u, Some(first), damage, newton)
    }

    /// [`Self::newton_paper_iterate`] compiled with FMA instructions where the CPU has them
    /// (checked at run time, once per process), else without: the same operations, so the same
    /// result to the bit, a shorter chain with them.
    #[inline(always)]
    fn newton_paper_run(
        &self,
        u: f64,
        first: Option<f64>,
        damage: f64,
        newton: &Newton,
    ) -> (f64, u32, bool) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has the FMA instructions (checked on the line above).
            return unsafe { self.newton_paper_fma(u, first, damage, newton) };
        }
        self.newton_paper_iterate(u, first, damage, newton)
    }

    /// [`Self::newton_paper_iterate`] with FMA instructions.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    fn newton_paper_fma(
        &self,
        u: f64,
        first: Option<f64>,
        damage: f64,
        newton: &Newton,
    ) -> (f64, u32, bool) {
        self.newton_paper_iterate(u, first, damage, newton)
    }

    /// The paper's Newton–Raphson on Eq. (9) from `u`, whose first ratio ([`Self::newton_ratio`])
    /// is `first` where known; the later ones by [`Self::newton_ratio_fused`].
    #[inline(always)]
    fn newton_paper_iterate(
        &self,
        mut u: f64,
        first: Option<f64>,
        damage: f64,
        newton: &Newton,
    ) -> (f64, u32, bool) {
        let (u_e, delta) = (self.u_e, self.delta);
        let tolerance = newton.tolerance_for(u_e);
        let remaining_per_u_e = (1.0 - damage) * self.inv_u_e; // (1 − D_f)/u_e
        let mut ratio = first.unwrap_or_else(|| self.newton_ratio_fused(u, remaining_per_u_e));
        if newton.max_iterations >= 1 && self.ratio_is_root(ratio, u) {
            // The start is the root to round-off (the force guess of a bond that stays on its
            // yield surface): it is returned unchanged, so that work begun from it while the
            // iteration checked it stands (`softening::keep_softening`).
            return (u, 1, true);
        }
        for it in 1..=newton.max_iterations {
            let step = ratio * (u * delta / (u + delta));
            if !step.is_finite() {
                return (u, it, false);
            }
            let converged = step.abs() <= tolerance;
            // Never below u_e: from the paper's start at u_e the iterates rise monotonically and
            // this never binds; from a guess to the right it keeps the first step in range.
            u = (u - step).max(u_e);
            if converged {
                return (u, it, true);
            }
            ratio = self.newton_ratio_fused(u, remaining_per_u_e);
        }
        (u, newton.max_iterations, false)
    }

    /// (1 − D_f)/a − 1 at κ = `u`, with a = 1 − D_f(u) (Eq. (9)) and `remaining_per_u_e` =
    /// (1 − D_f)/u_e: the Newton step of [`Self::newton_paper_from`] is this times uδ/(u + δ).
    /// With e^x inlined, for the check of a start ([`SofteningCurve::root_check`]): the update's
    /// one e^x, where a call to libm costs more than its arithmetic
    /// ([`elementary`](super::elementary)).
    #[inline(always)]
    fn newton_ratio(&self, u: f64, remaining_per_u_e: f64) -> f64 {
        let growth = elementary::exp((u - self.u_e) * self.inv_delta); // e^x = (u_e/u)/a
        remaining_per_u_e * u * growth - 1.0
    }

    /// [`Self::newton_ratio`] by [`elementary::exp_fused`], for the iterations.
    #[inline(always)]
    fn newton_ratio_fused(&self, u: f64, remaining_per_u_e: f64) -> f64 {
        let growth = elementary::exp_fused((u - self.u_e) * self.inv_delta);
        remaining_per_u_e * u * growth - 1.0
    }

    /// [`Self::newton_ratio_fused`] in every lane: at `u[k]` for the curve of u_e = `u_e[k]`, 1/δ =
    /// `inv_delta[k]` and (1 − D_f)/u_e = `remaining[k]`.
    #[inline(always)]
    fn ratio_lanes<const N: usize>(
        u: &[f64; N],
        u_e: &[f64; N],
        inv_delta: &[f64; N],
        remaining: &[f64; N],
    ) -> [f64; N] {
        let growth = elementary::exp_fused_lanes::<N>(std::array::from_fn(|k| {
            (u[k] - u_e[k]) * inv_delta[k]
        }));
        std::array::from_fn(|k| remaining[k] * u[k] * growth[k] - 1.0)
    }

    /// |step| ≤ START_IS_ROOT·u for the step of `ratio` at `u`, multiplied out so that no division
    /// waits for the exponential.
    #[inline(always)]
    fn ratio_is_root(&self, ratio: f64, u: f64) -> bool {
        ratio.abs() * self.delta <= START_IS_ROOT * (u + self.delta)
    }

    /// The inversion's result: the iteration's κ where it converged, else the log-form Newton's
    /// (flagged as the fallback).
    fn converged_or_fallback(
        &self,
        damage: f64,
        kappa: f64,
        iterations: u32,
        converged: bool,
    ) -> Inversion {
        if converged {
            return Inversion {
                kappa,
                iterations,
                fallback: false,
            };
        }
        let (kappa, extra) = self.newton_log(damage);
        Inversion {
            kappa,
            iterations: iterations + extra,
            fallback: true,
        }
    }

    /// The inversion of [`InversionMethod::Paper`] for `N` bonds at once: the paper's
    /// Newton–Raphson from u_e for curve `c[k]` and damage `damage[k]` (0 < D_f < 1), the `N`
    /// iterations in lockstep, their exponentials side by side ([`elementary::exp_fused_lanes`],
    /// four to a register where the CPU has AVX2 and FMA, checked at run time) and a lane that
    /// has converged held where it stopped (its later exponentials computed and not used); each
    /// result is [`SofteningCurve::kappa_from_damage`]'s, bit for bit, whichever instructions ran.
    #[inline(always)]
    pub fn newton_paper_lanes<const N: usize>(
        c: [&Self; N],
        damage: [f64; N],
        newton: &Newton,
    ) -> [Inversion; N] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has AVX2 and FMA (checked on the line above).
            return unsafe { Self::newton_paper_lanes_avx2(c, damage, newton) };
        }
        Self::newton_paper_lanes_iterate(c, damage, newton)
    }

    /// [`Self::newton_paper_lanes_iterate`] with AVX2 and FMA instructions (four lanes to a
    /// register).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn newton_paper_lanes_avx2<const N: usize>(
        c: [&Self; N],
        damage: [f64; N],
        newton: &Newton,
    ) -> [Inversion; N] {
        Self::newton_paper_lanes_iterate(c, damage, newton)
    }

    /// The lanes of [`Self::newton_paper_lanes`].
    #[inline(always)]
    fn newton_paper_lanes_iterate<const N: usize>(
        c: [&Self; N],
        damage: [f64; N],
        newton: &Newton,
    ) -> [Inversion; N] {
        let remaining: [f64; N] = std::array::from_fn(|k| (1.0 - damage[k]) * c[k].inv_u_e);
        let u_e: [f64; N] = std::array::from_fn(|k| c[k].u_e);
        let delta: [f64; N] = std::array::from_fn(|k| c[k].delta);
        let inv_delta: [f64; N] = std::array::from_fn(|k| c[k].inv_delta);
        let tolerance: [f64; N] = std::array::from_fn(|k| newton.tolerance_for(u_e[k]));
        let mut u = u_e;
        let mut ratio: [f64; N] = Self::ratio_lanes(&u, &u_e, &inv_delta, &remaining);
        // (κ, iterations, converged) of each lane once it stops, as in newton_paper_after.
        let mut done: [Option<(f64, u32, bool)>; N] = [None; N];
        for k in 0..N {
            if newton.max_iterations >= 1 && c[k].ratio_is_root(ratio[k], u[k]) {
                done[k] = Some((u[k], 1, true));
            }
        }
        let mut it = 1;
        while it <= newton.max_iterations && done.iter().any(|d| d.is_none()) {
            let step: [f64; N] =
                std::array::from_fn(|k| ratio[k] * (u[k] * delta[k] / (u[k] + delta[k])));
            let next: [f64; N] = std::array::from_fn(|k| (u[k] - step[k]).max(u_e[k]));
            for k in 0..N {
                if done[k].is_some() {
                    continue;
                }
                if !step[k].is_finite() {
                    done[k] = Some((u[k], it, false));
                    continue;
                }
                u[k] = next[k];
                if step[k].abs() <= tolerance[k] {
                    done[k] = Some((u[k], it, true));
                }
            }
            // Every lane's exponential, a stopped one's not used (its κ stays where it stopped).
            ratio = Self::ratio_lanes(&u, &u_e, &inv_delta, &remaining);
            it += 1;
        }
        std::array::from_fn(|k| {
            let (kappa, iterations, converged) =
                done[k].unwrap_or((u[k], newton.max_iterations, false));
            c[k].converged_or_fallback(damage[k], kappa, iterations, converged)
        })
    }

    /// Exact inverse in log form: with y = κ/δ and c = u_e/δ, Eq. (9) reads
    /// y + ln y = c + ln c − ln(1 − D_f). Newton on that increasing concave function from y = c
    /// converges monotonically in a handful of iterations for any D_f < 1.
    pub fn newton_log(&self, damage: f64) -> (f64, u32) {
        let target = self.log_target(damage);
        let mut y = self.u_e / self.delta;
        for it in 1..=64 {
            let step = (y + y.ln() - target) / (1.0 + 1.0 / y);
            y -= step;
            if step.abs() <= 4.0 * f64::EPSILON * y {
                return (y * self.delta, it);
            }
        }
        (y * self.delta, 64)
    }

    /// The target T = c + ln c − ln(1 − D_f) of the log form y + ln y = T (c = u_e/δ).
    fn log_target(&self, damage: f64) -> f64 {
        let c = self.u_e / self.delta;
        c + c.ln() - (-damage).ln_1p()
    }

    /// Closed-form inverse: y + ln y = T is y·e^y = e^T, so κ = δ·W₀(e^T) (Lambert W, principal
    /// branch). W₀ is evaluated from T itself, so e^T never overflows: Winitzki's estimate
    /// W ≈ L(1 − ln(1 + L)/(2 + L)), L = ln(1 + e^T), then two steps of Fritsch's iteration
    /// (Fritsch, Shafer & Crowley 1973, fourth order), which bring it to round-off.
    pub fn kappa_lambert_w(&self, damage: f64) -> f64 {
        self.delta * lambert_w0_of_exp(self.log_target(damage))
    }
}

/// W₀(e^t) for any finite t: the y > 0 with y + ln y = t.
pub fn lambert_w0_of_exp(t: f64) -> f64 {
    let mut w = winitzki_w0_of_exp(t);
    if w < f64::MIN_POSITIVE {
        // e^t below the smallest normal: W₀(x) = x to round-off.
        return t.exp();
    }
    for _ in 0..2 {
        // Fritsch: z = ln(x/w) − w, q = 2(1 + w)(1 + w + 2z/3), w ← w(1 + z/(1 + w)·(q − z)/(q − 2z)).
        let z = t - w.ln() - w;
        let q = 2.0 * (1.0 + w) * (1.0 + w + 2.0 * z / 3.0);
        w *= 1.0 + z / (1.0 + w) * (q - z) / (q - 2.0 * z);
    }
    w
}

/// Winitzki's estimate of W₀(e^t) (relative error below 2 %): L(1 − ln(1 + L)/(2 + L)) with
/// L = ln(1 + e^t), computed without overflow for large t.
pub fn winitzki_w0_of_exp(t: f64) -> f64 {
    let l = if t > 0.0 {
        t + (-t).exp().ln_1p()
    } else {
        t.exp().ln_1p()
    };
    l * (1.0 - (1.0 + l).ln() / (2.0 + l))
}

impl SofteningCurve for ExponentialCurve {
    const RETURNS_EXACT_GUESS: bool = true;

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
        self.s * (-(kappa - self.u_e) / self.delta).exp() // Eq. (10)
    }

    fn kappa_from_damage(&self, damage: f64, newton: &Newton) -> Inversion {
        self.kappa_from_damage_from(damage, newton, 0.0)
    }

    /// S_sof(κ_new) = S_sof(κ_old)·e^(−Δx) with Δx = (κ_new − κ_old)/δ, and from G(κ) of
    /// [`SofteningCurve::dissipated`] in e = S_sof/S: G_new − G_old = (e_old − e_new)·S·(u_e(e_old +
    /// e_new)/2 + δ). One e^x − 1 ([`elementary::exp_m1_nonpositive`]), exact to round-off for
    /// small steps.
    #[inline(always)]
    fn advance(&self, _kappa_old: f64, strength_old: f64, increment: f64) -> (f64, f64) {
        // e_new/e_old − 1 ∈ (−1, 0]
        let m = elementary::exp_m1_nonpositive(-increment * self.inv_delta);
        let strength_new = strength_old * (1.0 + m);
        let e_old = strength_old * self.inv_s;
        let g = -m * strength_old * (0.5 * self.u_e * e_old * (2.0 + m) + self.delta);
        (strength_new, g)
    }

    fn is_exhausted_at(&self, _kappa: f64, strength: f64) -> bool {
        strength <= BREAK_STRENGTH_RATIO * self.s
    }

    /// The first iteration's ratio ((1 − D_f)/a − 1 of [`Self::newton_paper_from`]) with e^x
    /// inlined ([`elementary::exp`]: the update around it is built without FMA instructions,
    /// where [`elementary::exp_fused`], which the iterations use, would call libm's `fma`; each
    /// within 2 ulps of libm's e^x): at the 16ε threshold the two can disagree, and either answer
    /// is the root to round-off.
    #[inline(always)]
    fn root_check(&self, damage: f64, kappa: f64, newton: &Newton) -> (bool, f64) {
        let ratio = self.newton_ratio(kappa, (1.0 - damage) * self.inv_u_e);
        let root = damage > 0.0
            && kappa >= self.u_e
            && newton.max_iterations >= 1
            && self.ratio_is_root(ratio, kappa);
        (root, ratio)
    }

    /// With f(κ) = (1 − D_f)/a(κ) − 1 (the Newton ratio: increasing and convex in κ > 0, zero at
    /// the root κ_0 of Eq. (9)), f'(ξ) = (1 + f(ξ))(1/ξ + 1/δ) ≤ 1/κ + 1/δ on (κ, κ_0) where
    /// f(κ) < 0, so κ_0 − κ ≥ −f(κ)·κδ/(κ + δ). The paper's iteration rises to κ_0 from below and
    /// stops within its tolerance of it (the log-form fallback within round-off), so a gap above
    /// twice the tolerance, with 64ε of f for the rounding of e^x and of D_f, leaves κ below every
    /// κ the inversion can return: the update's test F_α ≤ (1 − D_f)K_α κ_old then holds.
    #[inline(always)]
    fn clearly_below_root(&self, damage: f64, kappa: f64, newton: &Newton) -> bool {
        let f = self.newton_ratio(kappa, (1.0 - damage) * self.inv_u_e);
        let margin = 64.0 * f64::EPSILON * kappa * self.delta
            + 2.0 * newton.tolerance_for(self.u_e) * (kappa + self.delta);
        damage > 0.0 && damage < 1.0 && kappa > 0.0 && -f * kappa * self.delta > margin
    }

    /// The first iteration of the paper's Newton–Raphson from the guess where
    /// [`Self::kappa_after_check`] resumes it (D_f > 0, the guess at or past u_e; the check found
    /// it is not the root), the same operations.
    #[inline(always)]
    fn first_step_converged(
        &self,
        damage: f64,
        guess: f64,
        check: f64,
        newton: &Newton,
    ) -> Option<f64> {
        let step = check * (guess * self.delta / (guess + self.delta));
        let converged = newton.method == InversionMethod::PaperFromForce
            && damage > 0.0
            && guess >= self.u_e
            && newton.max_iterations >= 1
            && step.is_finite()
            && step.abs() <= newton.tolerance_for(self.u_e);
        converged.then(|| (guess - step).max(self.u_e))
    }

    fn kappa_after_check(&self, damage: f64, newton: &Newton, guess: f64, check: f64) -> Inversion {
        // The check's ratio is the first iteration's where the iteration starts at the guess.
        let resumes = newton.method == InversionMethod::PaperFromForce
            && damage > 0.0
            && guess.is_finite()
            && guess >= self.u_e;
        if !resumes {
            return self.kappa_from_damage_from(damage, newton, guess);
        }
        let (kappa, iterations, converged) = self.newton_paper_after(guess, check, damage, newton);
        self.converged_or_fallback(damage, kappa, iterations, converged)
    }

    fn kappa_from_damage_from(&self, damage: f64, newton: &Newton, guess: f64) -> Inversion {
        if damage <= 0.0 {
            return Inversion {
                kappa: self.u_e,
                iterations: 0,
                fallback: false,
            };
        }
        let (kappa, iterations, converged) = match newton.method {
            InversionMethod::Paper => self.newton_paper(damage, newton),
            InversionMethod::PaperFromEstimate => {
                let start = self.delta * winitzki_w0_of_exp(self.log_target(damage));
                self.newton_paper_from(start.max(self.u_e), damage, newton)
            }
            InversionMethod::LogNewton => {
                let (kappa, iterations) = self.newton_log(damage);
                (kappa, iterations, true)
            }
            InversionMethod::LambertW => (self.kappa_lambert_w(damage), 0, true),
            InversionMethod::PaperFromForce => {
                // Never below u_e, where the paper starts; from either side the iteration on the
                // concave D_f(κ) then converges (from the right its first step lands left of the
                // root, never below u_e with the clamp of newton_paper_from).
                let start = if guess.is_finite() {
                    guess.max(self.u_e)
                } else {
                    self.u_e
                };
                self.newton_paper_from(start, damage, newton)
            }
        };
        self.converged_or_fallback(damage, kappa, iterations, converged)
    }

    /// G(κ) = (S u_e/2)(1 − e²) + S δ (1 − e), e = exp(−(κ − u_e)/δ); G(∞) = S(u_f − u_e/2) = A g_f.
    fn dissipated(&self, kappa: f64) -> f64 {
        let x = (kappa - self.u_e) / self.delta;
        let one_minus_e = -(-x).exp_m1();
        let one_minus_e2 = -(-2.0 * x).exp_m1();
        0.5 * self.s * self.u_e * one_minus_e2 + self.s * self.delta * one_minus_e
    }

    fn is_exhausted(&self, kappa: f64) -> bool {
        self.softened_strength(kappa) <= BREAK_STRENGTH_RATIO * self.s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table1_curve() -> ExponentialCurve {
        // Section 3.1, α = 0: S = 35 kN, K = 33 GN/m, A g_f = 2·5e-3·1·25 J.
        ExponentialCurve::new(35e3, 33e9, 2.0 * 5e-3 * 25.0)
    }

    /// The iterations give the same bits whether the dispatch picks the build with FMA (and AVX2)
    /// instructions or the plain one, whose `mul_add` is libm's `fma`: so a result does not depend
    /// on the CPU, and the lanes are the single inversion on either.
    #[test]
    fn the_iterations_do_not_depend_on_the_instructions() {
        let curves = [
            table1_curve(),
            ExponentialCurve::new(35e3, 33e9, 0.05), // δ about u_e: a steep tail
            ExponentialCurve::new(3.0, 2e7, 40.0),   // δ about 1e8 u_e: a long one
        ];
        assert!(curves.iter().all(|c| c.delta > 0.0)); // no snap-back
        let newton = Newton::default();
        let mut damages: Vec<f64> = (1..400).map(|i| i as f64 / 400.0).collect();
        damages.extend((1..=15).map(|k| 1.0 - 10f64.powi(-k)));
        for c in &curves {
            for &d in &damages {
                let run = c.newton_paper(d, &newton);
                let plain = c.newton_paper_iterate(c.u_e, None, d, &newton);
                assert_eq!(
                    (run.0.to_bits(), run.1, run.2),
                    (plain.0.to_bits(), plain.1, plain.2)
                );
            }
            for group in damages.chunks_exact(4) {
                let d = [group[0], group[1], group[2], group[3]];
                let dispatched = ExponentialCurve::newton_paper_lanes([c; 4], d, &newton);
                let plain = ExponentialCurve::newton_paper_lanes_iterate([c; 4], d, &newton);
                for (a, b) in dispatched.iter().zip(&plain) {
                    assert_eq!(
                        (a.kappa.to_bits(), a.iterations, a.fallback),
                        (b.kappa.to_bits(), b.iterations, b.fallback)
                    );
                }
            }
        }
    }

    #[test]
    fn full_dissipation_is_the_prescribed_fracture_work() {
        let c = table1_curve();
        let g = c.dissipated(c.u_e + 60.0 * c.delta);
        assert!((g - 0.25).abs() < 1e-12, "{g}");
        assert_eq!(c.dissipated(c.u_e), 0.0);
    }

    #[test]
    fn both_inversions_agree_with_the_forward_damage() {
        let c = table1_curve();
        let newton = Newton::default();
        for &x in &[1e-3, 0.1, 1.0, 3.0, 8.0] {
            let kappa = c.u_e + x * c.delta;
            let d = c.damage(kappa);
            let (k_paper, _, ok) = c.newton_paper(d, &newton);
            assert!(ok);
            let (k_log, _) = c.newton_log(d);
            assert!(
                (k_paper - kappa).abs() < 1e-12,
                "paper {k_paper} vs {kappa}"
            );
            assert!(
                (k_log - kappa).abs() < 1e-9 * kappa,
                "log {k_log} vs {kappa}"
            );
        }
    }

    /// Every method inverts Eq. (9) to the conditioning of D_f itself (a rounding of D_f moves κ
    /// by ε/(dD_f/dκ)). The paper's iteration stops at its tolerance (1e-6 u_e, about 1e-12 m
    /// here), hence its wider allowance (its step form keeps the digits of 1 − D_f; an earlier
    /// 1 − (u_e/κ)e^(…) form lost about 2e-7 of κ at κ = u_e + 20δ).
    #[test]
    fn every_inversion_method_is_an_exact_inverse() {
        let c = table1_curve();
        for method in InversionMethod::all() {
            let newton = Newton {
                method,
                ..Newton::default()
            };
            for &x in &[1e-6, 1e-3, 0.1, 1.0, 3.0, 8.0, 20.0] {
                let kappa = c.u_e + x * c.delta;
                let d = c.damage(kappa);
                let inv = c.kappa_from_damage(d, &newton);
                let slope = (1.0 - d) * (1.0 / kappa + 1.0 / c.delta);
                let paper_form = matches!(
                    method,
                    InversionMethod::Paper | InversionMethod::PaperFromEstimate
                );
                let digits = if paper_form { 64.0 } else { 4.0 };
                let tol = 1e-12 * kappa + digits * f64::EPSILON / slope;
                assert!(
                    (inv.kappa - kappa).abs() < tol,
                    "{method:?} at x = {x}: {} vs {kappa}",
                    inv.kappa
                );
            }
        }
    }

    #[test]
    fn lambert_w_of_exp_holds_from_tiny_to_huge_arguments() {
        for &t in &[-700.0, -30.0, -1.0, 0.0, 0.5, 1.0, 5.0, 40.0, 700.0, 1e6] {
            let w = lambert_w0_of_exp(t);
            let residual = (w + w.ln() - t).abs();
            assert!(
                residual <= 8.0 * f64::EPSILON * t.abs().max(1.0),
                "t = {t}: W = {w}, residual {residual}"
            );
            let est = winitzki_w0_of_exp(t);
            assert!(
                (est - w).abs() <= 0.02 * w,
                "Winitzki at t = {t}: {est} vs {w}"
            );
        }
    }
}
