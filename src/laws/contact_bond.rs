//! The brittle contact bond (PFC's contact bond; Fig. 2(a), dashed line).
//!
//! Elastic springs F_n = K_n u_n and F_s = K_s u_s until the normal tension exceeds S_n or the
//! shear force exceeds S_s + μ·max(F_n, 0) (the shear strength grows with compression and is
//! unaffected by tension). The bond breaks where the step's elastic path meets that surface: the
//! elastic energy released there is its fracture energy (S_n²/(2K_n) in pure tension, exactly:
//! 1.64 N/m for the limestone of Table 3 with R̄ = 0.5 mm), and the rest of the step is taken by
//! the frictional contact that remains (Coulomb friction in compression, nothing in tension).

use super::direction::Direction;
use super::{frictional_contact, Law, Step};
use crate::state::BondState;

/// Points sampled along a failing step to find where it first leaves the surface (the safe region
/// is not convex in compression, so a segment can leave it and come back).
const SAMPLES: usize = 16;

/// More halvings than any interval of [0, 1] needs to reach adjacent doubles (1074 below the
/// smallest subnormal, plus the 52 bits of the mantissa).
const MAX_HALVINGS: usize = 1200;

#[inline(always)]
pub(crate) fn fails(law: &Law, st: &BondState, f_n: f64, f_s: [f64; 3]) -> bool {
    // |F_s| > cap compared as squares (cap > 0): no square root on the common path.
    let cap = st.strength_shear + law.friction * f_n.max(0.0);
    -f_n > st.strength_normal || f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2] > cap * cap
}

/// The strength S_α (N) in the tension-side direction `dir`: the rectangle of Fig. 2(a) that
/// `fails` draws there, where F cos α reaches S_n or F sin α reaches S_s.
pub fn strength_in_direction(st: &BondState, dir: Direction) -> f64 {
    (st.strength_normal / dir.cos).min(st.strength_shear / dir.sin)
}

/// Update with trial forces `f_n`, `f_s` reached by the increments `du_n`, `du_s` (the state's
/// approach already includes `du_n`).
#[inline(always)]
pub fn update(
    law: &Law,
    st: &mut BondState,
    f_n: f64,
    f_s: [f64; 3],
    du_n: f64,
    du_s: [f64; 3],
) -> Step {
    if !fails(law, st, f_n, f_s) {
        st.force_normal = f_n;
        st.force_shear = f_s;
        return Step::default();
    }
    // Scalars, not arrays, across the call (see softening::update).
    let [s0, s1, s2] = f_s;
    let [d0, d1, d2] = du_s;
    break_on_path(law, st, [f_n, s0, s1, s2], du_n, d0, d1, d2)
}

/// The step that leaves the surface: break where the elastic path meets it. `trial` is
/// (F_n, F_s) of the elastic trial; `du_n`, `d0..d2` the step's increments.
#[inline(never)]
fn break_on_path(
    law: &Law,
    st: &mut BondState,
    trial: [f64; 4],
    du_n: f64,
    d0: f64,
    d1: f64,
    d2: f64,
) -> Step {
    let (f_n, f_s, du_s) = (trial[0], [trial[1], trial[2], trial[3]], [d0, d1, d2]);
    // The elastic path F(λ) = F_0 + λ(F_trial − F_0), λ in [0, 1]: its first failing point.
    let (n0, s0) = (st.force_normal, st.force_shear);
    let at = |l: f64| -> (f64, [f64; 3]) {
        (
            n0 + l * (f_n - n0),
            std::array::from_fn(|i| s0[i] + l * (f_s[i] - s0[i])),
        )
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    if fails(law, st, n0, s0) {
        hi = 0.0; // already outside (a host-made state): break at the start of the step
    } else {
        for k in 1..=SAMPLES {
            let l = k as f64 / SAMPLES as f64;
            let (a, b) = at(l);
            if fails(law, st, a, b) {
                hi = l;
                break;
            }
            lo = l;
        }
        // Halve to adjacent doubles: the break then lies on the surface to the round-off of the
        // force itself, and so does the elastic energy it releases, whatever the step's size (a
        // crossing near λ = 0 of a huge step takes up to about a thousand halvings).
        for _ in 0..MAX_HALVINGS {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let (a, b) = at(mid);
            if fails(law, st, a, b) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    // Break at the surface, then finish the step as a frictional contact.
    let rest = 1.0 - hi;
    (st.force_normal, st.force_shear) = at(hi);
    st.approach -= rest * du_n;
    frictional_contact::break_bond(law, st);
    st.approach += rest * du_n;
    frictional_contact::slide(law, st, std::array::from_fn(|i| rest * du_s[i]));
    Step::default()
}
