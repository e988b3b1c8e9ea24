//! What is left of a bond after breakage: a frictional contact that pushes only in compression.
//!
//! F_n = K_n·max(approach, 0), where the approach counts from the touching configuration (the
//! geometric overlap at creation included), so a crack that opened must close before it carries
//! load again; |F_s| ≤ μF_n (Coulomb), with the sliding work μF_n·slip counted as friction work.

use super::{elastic_energy_parts, norm3, scale3, Law};
use crate::state::BondState;

/// Mark the bond broken and replace its forces by the contact's. The elastic energy this
/// releases is fracture energy, split between the springs that held it.
pub fn break_bond(law: &Law, st: &mut BondState) {
    let (before_n, before_s) = elastic_energy_parts(law, st);
    st.broken = 1.0;
    st.damage = 1.0;
    st.force_normal = law.kn * st.approach.max(0.0);
    let cap = law.friction * st.force_normal;
    let shear = norm3(st.force_shear);
    if shear > cap {
        st.force_shear = if cap > 0.0 {
            scale3(st.force_shear, cap / shear)
        } else {
            [0.0; 3]
        };
    }
    let (after_n, after_s) = elastic_energy_parts(law, st);
    st.dissipated_normal += before_n - after_n;
    st.dissipated_shear += before_s - after_s;
}

/// Update a broken bond by the shear increment `du_s` (its approach is already advanced).
pub fn slide(law: &Law, st: &mut BondState, du_s: [f64; 3]) {
    let f_n = law.kn * st.approach.max(0.0);
    let cap = law.friction * f_n;
    let trial: [f64; 3] = std::array::from_fn(|i| st.force_shear[i] + law.ks * du_s[i]);
    let shear = norm3(trial);
    st.force_normal = f_n;
    if shear <= cap {
        st.force_shear = trial;
    } else if cap > 0.0 {
        st.friction_work += cap * (shear - cap) / law.ks; // Coulomb sliding at μF_n
        st.force_shear = scale3(trial, cap / shear);
    } else {
        // The contact opened: the shear spring's stored energy is lost.
        let old = norm3(st.force_shear);
        st.friction_work += 0.5 * old * old / law.ks;
        st.force_shear = [0.0; 3];
    }
}
