//! A bond's spring and strength curve in one loading direction on the tension side (sections
//! 2.2–2.3): K_α of Eq. (6), the strength S_α, the elastic limit u_e = S_α/K_α, where the strength
//! is gone, and what a breakage dissipates. These are the bond's curve as created; damage moves
//! the bond along it, not the curve.

use super::direction::Direction;
use super::exponential_softening::ExponentialCurve;
use super::linear_softening::LinearCurve;
use super::{contact_bond, Law, LawKind};
use crate::state::BondState;

/// The curve of a bond in one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// K_α (N/m).
    pub stiffness: f64,
    /// S_α (N).
    pub strength: f64,
    /// u_e = S_α/K_α (m).
    pub elastic_limit: f64,
    /// u_f (m): Eq. (14) for the exponential law, the end of the straight branch for the linear
    /// one, u_e for the brittle contact bond.
    pub softening_limit: f64,
    /// What a breakage in this direction dissipates (J): A·g_f for the softening laws, the
    /// elastic energy S_α²/(2K_α) for the contact bond.
    pub fracture_energy: f64,
}

/// The curve of bond `st` of law `law` in the direction `dir`.
pub fn in_direction(law: &Law, st: &BondState, dir: Direction) -> Limits {
    let k = dir.stiffness(law.kn, law.ks);
    let work = law.fracture_work(st);
    let (strength, softening_limit, fracture_energy) = match law.kind {
        LawKind::ContactBond => {
            let s = contact_bond::strength_in_direction(st, dir);
            (s, s / k, 0.5 * s * s / k)
        }
        LawKind::LinearSoftening => {
            let s = dir.strength(st.strength_normal, st.strength_shear);
            (s, LinearCurve::new(s, k, work).u_f, work)
        }
        LawKind::ExponentialSoftening => {
            let s = dir.strength(st.strength_normal, st.strength_shear);
            (s, ExponentialCurve::new(s, k, work).u_f(), work)
        }
    };
    Limits {
        stiffness: k,
        strength,
        elastic_limit: strength / k,
        softening_limit,
        fracture_energy,
    }
}
