//! The brittle contact bond (PFC's contact bond; Fig. 2(a), dashed line).
//!
//! Elastic springs F_n = K_n u_n and F_s = K_s u_s until the normal tension exceeds S_n or the
//! shear force exceeds S_s + μ·max(F_n, 0) (the shear strength grows with compression and is
//! unaffected by tension). Then the bond breaks in that step: the elastic energy released is its
//! fracture energy (S_n²/(2K_n) in pure tension: 1.64 N/m for the limestone of Table 3 with
//! R̄ = 0.5 mm), and only Coulomb friction in compression remains.

use super::{frictional_contact, norm3, Law, Step};
use crate::state::BondState;

/// Update with trial forces `f_n`, `f_s`.
pub fn update(law: &Law, st: &mut BondState, f_n: f64, f_s: [f64; 3]) -> Step {
    st.force_normal = f_n;
    st.force_shear = f_s;
    let tension_failure = -f_n > st.strength_normal;
    let shear_failure = norm3(f_s) > st.strength_shear + law.friction * f_n.max(0.0);
    if tension_failure || shear_failure {
        st.damage = 1.0;
        frictional_contact::break_bond(law, st);
    }
    Step::default()
}
