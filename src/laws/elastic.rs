//! The elastic step of section 2.4, the common case of every update: an intact, undamaged bond
//! whose elastic trial forces F_n + K_n Δu_n and F_s + K_s Δu_s stay inside its initial strength
//! (the yield surface of Eq. (7) for the softening laws, the contact bond's strengths for it).
//! Storing the trial forces is then the whole update, which [`crate::laws::update`] gives too.

use super::{contact_bond, softening, Law, LawKind};
use crate::state::BondState;

/// The values an elastic step writes: the new approach and the trial forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElasticTrial {
    /// Normal approach (m), compression positive.
    pub approach: f64,
    /// Normal force F_n (N), compression positive.
    pub force_normal: f64,
    /// Shear force F_s (N).
    pub force_shear: [f64; 3],
    /// True when the shear lies on the first axis with +0.0 on the others, as a 2D bond's does:
    /// only the first component is then computed and written.
    planar: bool,
}

impl ElasticTrial {
    /// True when every value is finite (one sum, through which a NaN or an infinity propagates;
    /// a sum that only overflowed reads as not finite, which sends the caller to the general
    /// update that tells the two apart).
    #[inline(always)]
    pub fn is_finite(&self) -> bool {
        let (f_n, f_s) = (self.force_normal, self.force_shear);
        if self.planar {
            return (f_n * f_n + f_s[0] * f_s[0] + self.approach).is_finite();
        }
        let f2 = f_n * f_n + f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2];
        (f2 + self.approach).is_finite()
    }

    /// Write the values into the state (an elastic step changes no energy account).
    #[inline(always)]
    pub fn store(&self, st: &mut BondState) {
        st.approach = self.approach;
        st.force_normal = self.force_normal;
        if self.planar {
            st.force_shear[0] = self.force_shear[0];
        } else {
            st.force_shear = self.force_shear;
        }
    }
}

/// The elastic step of an intact, undamaged bond (the caller has checked that: [`stays_elastic`]
/// is the whole test) advanced by `du_n` and `du_s` (m): where the trial forces stay inside the
/// initial strength and `accept` takes the values (a caller that stores only finite values gives
/// [`ElasticTrial::is_finite`]), they are stored and the result is true; else the state is
/// untouched. `DIM` is the number of shear components the caller gives (1 in 2D, 3 in 3D): with
/// `DIM` = 1 and a stored shear on the first axis (+0.0 on the others, as `create` leaves them)
/// the other components are constants, +0.0 + K_s·(+0.0) being +0.0 for a validated K_s, which
/// leaves their arithmetic and their stores out (each case below has its own layout, so that
/// the test, `accept` and the stores see the zeros as constants).
#[inline(always)]
pub fn try_elastic<const DIM: usize>(
    law: &Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
    accept: impl Fn(&ElasticTrial) -> bool,
) -> bool {
    let force_normal = st.force_normal + law.kn * du_n;
    let approach = st.approach + du_n;
    let trial = |force_shear, planar| ElasticTrial {
        approach,
        force_normal,
        force_shear,
        planar,
    };
    if DIM == 1 && st.force_shear[1].to_bits() == 0 && st.force_shear[2].to_bits() == 0 {
        let t = trial([st.force_shear[0] + law.ks * du_s[0], 0.0, 0.0], true);
        let ok = inside_initial_strength(law, st, force_normal, t.force_shear) && accept(&t);
        if ok {
            t.store(st);
        }
        return ok;
    }
    let t = trial(
        std::array::from_fn(|k| st.force_shear[k] + law.ks * du_s[k]),
        false,
    );
    let ok = inside_initial_strength(law, st, force_normal, t.force_shear) && accept(&t);
    if ok {
        t.store(st);
    }
    ok
}

/// For given trial forces `f_n`, `f_s` (N): whether the bond is intact and undamaged and they
/// stay inside its initial strength, so that storing them is the whole update.
#[inline(always)]
pub fn stays_elastic(law: &Law, st: &BondState, f_n: f64, f_s: [f64; 3]) -> bool {
    !st.is_broken() && st.damage == 0.0 && inside_initial_strength(law, st, f_n, f_s)
}

/// Whether the trial forces `f_n`, `f_s` (N) stay inside the bond's initial strength: the yield
/// surface of Eq. (7) for the softening laws, the contact bond's strengths for it. Says nothing
/// of whether the bond is intact ([`stays_elastic`] does).
#[inline(always)]
pub fn inside_initial_strength(law: &Law, st: &BondState, f_n: f64, f_s: [f64; 3]) -> bool {
    match law.kind {
        LawKind::ContactBond => !contact_bond::fails(law, st, f_n, f_s),
        _ => softening::inside_initial_surface(law, st, f_n, f_s),
    }
}
