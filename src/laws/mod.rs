//! The bond laws. They know nothing of drivers, hosts or the C ABI: each is a pure function that
//! takes a validated [`Law`], a [`BondState`] and displacement increments, and updates the state.
//!
//! One file per law ([`contact_bond`], [`linear_softening`], [`exponential_softening`]); the two
//! softening laws share the yield surface and the progressive-softening algorithm of section 2.4
//! ([`softening`]) through the [`curve::SofteningCurve`] trait. After breakage every law acts as a
//! frictional contact ([`frictional_contact`]).
//!
//! Conventions: SI units; normal force and normal displacement count compression positive
//! (paper Eq. (7)); shear is a vector in the tangent plane (2D uses its first component).

pub mod contact_bond;
pub mod curve;
pub mod direction;
pub mod elastic;
pub mod elementary;
pub mod exponential_softening;
pub mod frictional_contact;
pub mod limits;
pub mod linear_softening;
pub mod lockstep;
pub mod softening;

pub use elastic::{inside_initial_strength, stays_elastic, try_elastic, ElasticTrial};

use crate::state::BondState;
use std::ffi::CStr;

/// A key of the names tables as `&str` (every key is ASCII).
pub(crate) fn str_of(key: &'static CStr) -> &'static str {
    key.to_str().unwrap_or("")
}

/// Whether `given` names the key `key`: the same text, with `-` accepted for `_`.
pub(crate) fn key_matches(key: &str, given: &str) -> bool {
    key.len() == given.len()
        && key
            .bytes()
            .zip(given.bytes())
            .all(|(k, g)| k == g || (k == b'_' && g == b'-'))
}

/// "a, b or c".
pub(crate) fn key_list<const N: usize>(keys: [&str; N]) -> String {
    match keys.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// Which law a bond follows. The discriminants are the ABI's `DEMBOND_LAW_KIND_*` values.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LawKind {
    /// Brittle contact bond (PFC's contact bond, Fig. 2(a) dashed line).
    ContactBond = 1,
    /// Linear softening bond (same yield and flow as the exponential bond).
    LinearSoftening = 2,
    /// The paper's energy-balanced exponential softening bond.
    ExponentialSoftening = 3,
}

impl LawKind {
    /// All laws, in ABI order.
    pub fn all() -> [LawKind; 3] {
        [
            LawKind::ContactBond,
            LawKind::LinearSoftening,
            LawKind::ExponentialSoftening,
        ]
    }

    /// From the ABI value.
    pub const fn from_id(id: u32) -> Option<LawKind> {
        match id {
            1 => Some(LawKind::ContactBond),
            2 => Some(LawKind::LinearSoftening),
            3 => Some(LawKind::ExponentialSoftening),
            _ => None,
        }
    }

    /// Whether the law softens (and so needs a fracture energy).
    pub fn softens(self) -> bool {
        self != LawKind::ContactBond
    }

    /// The law's key, as a C string (`dembond_law_kind_key`): the one name of the law in scene
    /// files, the CLI, reports, paper_data.toml and the hosts' inputs.
    pub const fn c_key(self) -> &'static CStr {
        match self {
            LawKind::ContactBond => c"contact_bond",
            LawKind::LinearSoftening => c"linear_softening",
            LawKind::ExponentialSoftening => c"exponential_softening",
        }
    }

    /// The law's key ([`LawKind::c_key`]).
    pub fn key(self) -> &'static str {
        str_of(self.c_key())
    }

    /// The law of a key ([`LawKind::key`]; `-` may stand for `_`, as on a command line).
    pub fn from_key(key: &str) -> Option<LawKind> {
        LawKind::all()
            .into_iter()
            .find(|k| key_matches(k.key(), key))
    }

    /// Every key, for messages: "contact_bond, linear_softening or exponential_softening".
    pub fn key_list() -> String {
        key_list(LawKind::all().map(LawKind::key))
    }
}

/// How the exponential law recovers κ from its state D_f (Eq. (15)). The discriminants are the
/// ABI's `DEMBOND_INVERSION_METHOD_*` values; the paper's method is the default and the reference.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum InversionMethod {
    /// The paper's Newton–Raphson on Eq. (9), started at u_e; log-space fallback past the cap.
    /// (Every method: an unloading bond whose trial force one evaluation of Eq. (9) puts inside
    /// the surface of its D_f takes the elastic step without the inversion, which it does not use.)
    #[default]
    Paper = 0,
    /// The paper's Newton–Raphson started from the closed-form estimate instead of u_e.
    PaperFromEstimate = 1,
    /// Newton on the log form y + ln y = T (y = κ/δ), started at y = u_e/δ (the fallback alone).
    LogNewton = 2,
    /// Closed form: κ = δ·W₀(e^T), Lambert W by Winitzki's estimate and two Fritsch steps; no
    /// loop, no tolerance.
    LambertW = 3,
    /// The paper's Newton–Raphson started from the κ that the bond's current force implies,
    /// F_α/((1 − D_f)K_α) by Eq. (10) (exact while the bond stays on its yield surface, that is
    /// while it keeps softening; below the root on unloading), never below u_e: one iteration while
    /// a softening bond keeps its direction, and the first step in line where it turned a little
    /// (as in a packing).
    PaperFromForce = 4,
}

impl InversionMethod {
    /// All methods, in ABI order.
    pub fn all() -> [InversionMethod; 5] {
        [
            InversionMethod::Paper,
            InversionMethod::PaperFromEstimate,
            InversionMethod::LogNewton,
            InversionMethod::LambertW,
            InversionMethod::PaperFromForce,
        ]
    }

    /// From the ABI value.
    pub fn from_id(id: u32) -> Option<InversionMethod> {
        InversionMethod::all().into_iter().find(|m| *m as u32 == id)
    }

    /// The method's key, as a C string (`dembond_inversion_method_key`): its one name in scene
    /// files, the CLI, reports and the hosts' inputs.
    pub const fn c_key(self) -> &'static CStr {
        match self {
            InversionMethod::Paper => c"paper_newton",
            InversionMethod::PaperFromEstimate => c"paper_newton_from_estimate",
            InversionMethod::LogNewton => c"log_newton",
            InversionMethod::LambertW => c"lambert_w",
            InversionMethod::PaperFromForce => c"paper_newton_from_force",
        }
    }

    /// The method's key ([`InversionMethod::c_key`]).
    pub fn key(self) -> &'static str {
        str_of(self.c_key())
    }

    /// The method of a key ([`InversionMethod::key`]; `-` may stand for `_`).
    pub fn from_key(key: &str) -> Option<InversionMethod> {
        InversionMethod::all()
            .into_iter()
            .find(|m| key_matches(m.key(), key))
    }

    /// Every key, for messages.
    pub fn key_list() -> String {
        key_list(InversionMethod::all().map(InversionMethod::key))
    }
}

/// Options of the inversion of Eq. (15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Newton {
    /// Stop when the Newton step is below this fraction of the elastic limit u_e of the
    /// direction (dimensionless), so that the accuracy scales with the bond. The paper's
    /// 1e-6 μm is 0.94e-6 of the u_e of its section 3.1 bond (1.06 μm): the default
    /// [`Newton::DEFAULT_TOLERANCE`] is that tolerance at the paper's scale.
    pub tolerance: f64,
    /// Iteration cap before the log-space fallback takes over (at most
    /// [`Newton::MAX_ITERATIONS`]).
    pub max_iterations: u32,
    /// Which inversion (the tolerance and cap apply to the paper's Newton–Raphson).
    pub method: InversionMethod,
}

/// The ABI exports these as `DEMBOND_NEWTON_*`.
///
/// cbindgen:ignore
impl Newton {
    /// The default tolerance, relative to u_e.
    pub const DEFAULT_TOLERANCE: f64 = 1e-6;
    /// The loosest tolerance accepted, relative to u_e: a looser stop is not an inversion.
    pub const LOOSEST_TOLERANCE: f64 = 1e-3;
    /// The default iteration cap.
    pub const DEFAULT_MAX_ITERATIONS: u32 = 50;
    /// The largest iteration cap accepted: the paper's iteration needs about one iteration per
    /// unit of (κ − u_e)/(u_f − u_e), and the fallback converges in a few from anywhere, so a
    /// larger cap only lets a bond near full damage cost more.
    pub const MAX_ITERATIONS: u32 = 1000;

    /// The tolerance in metres for a curve whose elastic limit is `u_e` (m).
    #[inline(always)]
    pub fn tolerance_for(&self, u_e: f64) -> f64 {
        self.tolerance * u_e
    }
}

impl Default for Newton {
    fn default() -> Self {
        Newton {
            tolerance: Newton::DEFAULT_TOLERANCE,
            max_iterations: Newton::DEFAULT_MAX_ITERATIONS,
            method: InversionMethod::Paper,
        }
    }
}

/// A validated law: the parameters shared by all bonds of one type (a host's `bond_coeff`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Law {
    /// Which law.
    pub kind: LawKind,
    /// Normal stiffness K_n (N/m).
    pub kn: f64,
    /// Shear stiffness K_s (N/m).
    pub ks: f64,
    /// Friction coefficient μ = tan φ (Eq. (7)).
    pub friction: f64,
    /// Inversion options (exponential law only).
    pub newton: Newton,
    /// Normal compliance 1/K_n (m/N), filled by validation: a multiplication where Eq. (6) and
    /// the plastic approach would divide.
    pub compliance_normal: f64,
    /// Shear compliance 1/K_s (m/N), filled by validation.
    pub compliance_shear: f64,
    /// Fracture energy g_f (J/m²); 0 for the contact bond. A bond's fracture work is this times
    /// its area ([`Law::fracture_work`]).
    pub fracture_energy: f64,
    /// The tag of a state created with the parameters this law was validated from: the law and
    /// their fingerprint ([`crate::state::tag`]). The laws write it at creation and read nothing
    /// from it.
    pub state_tag: f64,
}

impl Law {
    /// The fracture work A·g_f (J) of bond `st`, the energy a full breakage dissipates (Eq. (12)):
    /// the same product that creation formed, so the same value to the bit.
    #[inline(always)]
    pub fn fracture_work(&self, st: &BondState) -> f64 {
        self.fracture_energy * st.area
    }
}

/// The per-bond constants fixed at creation from the geometry (section 2.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondStrength {
    /// Tensile strength S_n (N).
    pub normal: f64,
    /// Shear strength S_s (N).
    pub shear: f64,
    /// Fracture work A·g_f (J); zero for the contact bond.
    pub fracture_work: f64,
    /// Bond area A (m²).
    pub area: f64,
}

/// What one update did, beyond the state it wrote.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Step {
    /// Newton–Raphson iterations of Eq. (15) used in this update.
    pub iterations: u32,
    /// True when the log-space fallback replaced a non-converged Newton–Raphson.
    pub fallback: bool,
}

/// The snap-back condition of section 2.3: the regularized u_f must exceed the elastic limit
/// u_e in every direction. Both softening laws need A·g_f > S_α²/(2K_α) for all α; S_α²/K_α is a
/// ratio of affine functions of cos²α, so its maximum is at α = 0 or 90°. This is that maximum,
/// max(S_n²/(2K_n), S_s²/(2K_s)) (J), for the strengths `s_n`, `s_s` (N); with strengths per unit
/// area (σ in Pa) it is that need per A², since S = Aσ.
pub fn snap_back_need(law: &Law, s_n: f64, s_s: f64) -> f64 {
    0.5 * (s_n * s_n / law.kn).max(s_s * s_s / law.ks)
}

/// A·g_f over [`snap_back_need`] for a bond: it does not snap back where this exceeds 1.
pub fn snap_back_margin(law: &Law, strength: &BondStrength) -> f64 {
    strength.fracture_work / snap_back_need(law, strength.normal, strength.shear)
}

/// Fill a new state. `overlap` is the geometric overlap at creation (m, negative for a gap);
/// the bond starts with the contact force K_n·max(overlap, 0) and no shear force.
pub fn create(law: &Law, strength: &BondStrength, overlap: f64) -> BondState {
    BondState {
        tag: law.state_tag,
        force_normal: law.kn * overlap.max(0.0),
        approach: overlap,
        approach_reference: overlap.min(0.0),
        approach_plastic: overlap.min(0.0),
        strength_normal: strength.normal,
        strength_shear: strength.shear,
        area: strength.area,
        ..BondState::default()
    }
}

/// Advance one bond by the displacement increments `du_n` (normal, m, compression positive) and
/// `du_s` (shear, m, in the tangent plane). The caller has validated the inputs and the state.
#[inline(always)]
pub fn update(law: &Law, st: &mut BondState, du_n: f64, du_s: [f64; 3]) -> Step {
    st.approach += du_n;
    if st.is_broken() {
        frictional_contact::slide(law, st, du_s);
        return Step::default();
    }
    // Elastic trial forces (section 2.4): ΔF_n = K_n Δu_n, ΔF_s = K_s Δu_s. A damaged bond's normal
    // force is taken from its plastic approach instead, F_n = K_n(approach − approach_plastic): the
    // same while nothing caps it, and right again after crack closure has capped it (the stored
    // force then no longer remembers where the spring is unloaded).
    let f_n = if st.damage > 0.0 {
        law.kn * (st.approach - st.approach_plastic)
    } else {
        st.force_normal + law.kn * du_n
    };
    let f_s = std::array::from_fn(|i| st.force_shear[i] + law.ks * du_s[i]);
    match law.kind {
        LawKind::ContactBond => contact_bond::update(law, st, f_n, f_s, du_n, du_s),
        LawKind::LinearSoftening => {
            softening::update::<linear_softening::LinearCurve>(law, st, f_n, f_s)
        }
        LawKind::ExponentialSoftening => {
            softening::update::<exponential_softening::ExponentialCurve>(law, st, f_n, f_s)
        }
    }
}

/// The tension-side update of a damaged softening bond by itself
/// ([`softening::try_tension`]), for a caller that stores the result only once it is finite; None
/// for the contact bond and for every other state, where [`update`] does the work.
#[inline(always)]
pub fn try_tension(
    law: &Law,
    st: &BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> Option<(softening::TensionValues, Step)> {
    match law.kind {
        LawKind::ContactBond => None,
        LawKind::LinearSoftening => {
            softening::try_tension::<linear_softening::LinearCurve>(law, st, du_n, du_s)
        }
        LawKind::ExponentialSoftening => {
            softening::try_tension::<exponential_softening::ExponentialCurve>(law, st, du_n, du_s)
        }
    }
}

/// Elastic energy stored in the bond's springs (J): F_n²/(2K_n) + |F_s|²/(2K_s), which equals
/// F_α²/(2K_α) by Eq. (6).
pub fn elastic_energy(law: &Law, st: &BondState) -> f64 {
    let (n, s) = elastic_energy_parts(law, st);
    n + s
}

/// Elastic energy of the normal and of the shear spring (J).
pub fn elastic_energy_parts(law: &Law, st: &BondState) -> (f64, f64) {
    let s = st.shear_magnitude();
    (
        0.5 * st.force_normal * st.force_normal / law.kn,
        0.5 * s * s / law.ks,
    )
}

/// Euclidean norm of a shear vector.
pub(crate) fn norm3(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// `v` scaled by `factor`.
pub(crate) fn scale3(v: [f64; 3], factor: f64) -> [f64; 3] {
    [v[0] * factor, v[1] * factor, v[2] * factor]
}
