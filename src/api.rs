//! The Rust face of the ABI: the plain-data types of `include/dembond.h` and safe functions over
//! them. The C ABI ([`crate::ffi`]) is a thin layer over this module, and the bundled tools use
//! only this module, so they exercise the laws exactly as a host code does.
//!
//! Conventions: SI units; the normal force and displacement count compression positive
//! (paper Eq. (7)); in 2D, loads and energies are per the out-of-plane thickness t of the
//! geometry (t = 1 m gives the paper's per-unit-thickness values).

use crate::laws::{self, BondStrength, InversionMethod, LawKind, Newton, Step};
use crate::state::{BondState, STATE_LEN};
use std::fmt;

/// Version of the C ABI (`DEMBOND_ABI_VERSION`). It changes whenever a public struct, enum value,
/// function signature or the state layout changes.
pub const ABI_VERSION: u32 = 2;

/// Status codes returned by every entry point.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Success.
    Ok = 0,
    /// A required pointer was null.
    NullPointer = 1,
    /// The law id is not one of `DEMBOND_LAW_KIND_*`.
    UnknownLaw = 2,
    /// A law parameter is out of range (non-positive stiffness, strength or g_f, ...).
    InvalidParameter = 3,
    /// A geometry value is out of range (non-positive radius, thickness or area, ...).
    InvalidGeometry = 4,
    /// The regularized u_f would not exceed the elastic limit (bond radius out of range).
    SnapBack = 5,
    /// A displacement increment is NaN or infinite.
    NonFiniteInput = 6,
    /// The state block was not made by `dembond_bond_create`, or it was corrupted.
    InvalidState = 7,
    /// The state belongs to another law than the parameters passed.
    LawMismatch = 8,
    /// An internal error was caught at the boundary (a bug: please report it).
    Panic = 9,
}

impl Status {
    /// Every status, in code order.
    pub fn all() -> [Status; 10] {
        [
            Status::Ok,
            Status::NullPointer,
            Status::UnknownLaw,
            Status::InvalidParameter,
            Status::InvalidGeometry,
            Status::SnapBack,
            Status::NonFiniteInput,
            Status::InvalidState,
            Status::LawMismatch,
            Status::Panic,
        ]
    }

    /// A fixed, readable description of the status, as a C string.
    pub fn c_description(self) -> &'static std::ffi::CStr {
        match self {
            Status::Ok => c"ok",
            Status::NullPointer => c"a required pointer argument is null",
            Status::UnknownLaw => c"unknown law id",
            Status::InvalidParameter => c"invalid law parameter",
            Status::InvalidGeometry => c"invalid bond geometry",
            Status::SnapBack => c"snap-back: the regularized softening displacement does not exceed the elastic limit for this bond radius",
            Status::NonFiniteInput => c"a displacement increment is NaN or infinite",
            Status::InvalidState => c"the bond state block is not a valid dembond state",
            Status::LawMismatch => c"the bond state belongs to a different law",
            Status::Panic => c"internal error caught at the ABI boundary",
        }
    }

    /// A fixed, readable description of the status.
    pub fn description(self) -> &'static str {
        self.c_description().to_str().unwrap_or("")
    }
}

/// An error: a status and a message that names the offending value.
#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// The status code.
    pub status: Status,
    /// A readable message naming the key and the value.
    pub message: String,
}

impl Error {
    fn new(status: Status, message: impl Into<String>) -> Self {
        Error {
            status,
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for Error {}

/// Result of the Rust face.
pub type Result<T> = std::result::Result<T, Error>;

/// How the strengths of [`LawParams`] are given.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrengthUnit {
    /// As forces S_n, S_s (N), as in section 3.1.
    Force = 0,
    /// As stresses σ_t, σ_s (Pa), turned into forces by the bond area (S = A·σ), as in 3.2–4.
    Stress = 1,
}

/// How the bond area A is obtained from [`Geometry`].
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AreaKind {
    /// 2D disks: A = 2R̄t (section 2.3).
    Disk2d = 0,
    /// 3D spheres: A = πR̄².
    Sphere = 1,
    /// The host's own area, `Geometry::area`.
    Given = 2,
}

/// Parameters of one bond type (a host's `bond_coeff`). Plain data.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawParams {
    /// One of `DEMBOND_LAW_KIND_*` (1 contact bond, 2 linear softening, 3 exponential softening).
    pub law: u32,
    /// One of `DEMBOND_STRENGTH_UNIT_*`: how `tensile_strength` and `shear_strength` are given.
    pub strength_unit: u32,
    /// Normal stiffness K_n (N/m; per metre of thickness in 2D with t = 1 m).
    pub kn: f64,
    /// Shear stiffness K_s (N/m).
    pub ks: f64,
    /// Tensile strength: S_n (N) or σ_t (Pa), per `strength_unit`.
    pub tensile_strength: f64,
    /// Shear strength: S_s (N) or σ_s (Pa), per `strength_unit`.
    pub shear_strength: f64,
    /// Friction coefficient μ = tan φ (≥ 0).
    pub friction: f64,
    /// Fracture energy g_f (J/m² = N/m); softening laws only, ignored by the contact bond.
    pub fracture_energy: f64,
    /// Newton–Raphson tolerance of Eq. (15) (m); 0 selects the paper's 1e-12 m (1e-6 μm).
    pub newton_tolerance: f64,
    /// Newton–Raphson iteration cap before the log-space fallback; 0 selects 50.
    pub newton_max_iterations: u32,
    /// One of `DEMBOND_INVERSION_METHOD_*`: how the exponential law recovers κ from D_f
    /// (Eq. (15)); 0 is the paper's Newton–Raphson, the reference.
    pub inversion: u32,
}

/// Geometry of one bond, given at creation.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Radius of the first particle (m).
    pub radius_1: f64,
    /// Radius of the second particle (m). The bond radius R̄ is the mean of the two.
    pub radius_2: f64,
    /// One of `DEMBOND_AREA_KIND_*`.
    pub area_kind: u32,
    /// Reserved, must be zero.
    pub reserved: u32,
    /// Out-of-plane thickness t (m) for `DEMBOND_AREA_KIND_DISK2D`; 1 m is the paper's
    /// per-unit-thickness convention.
    pub thickness: f64,
    /// Bond area (m²) for `DEMBOND_AREA_KIND_GIVEN`; ignored otherwise.
    pub area: f64,
    /// Geometric overlap at creation (m; negative for a gap). The bond starts with the contact
    /// force K_n·max(overlap, 0).
    pub overlap: f64,
}

impl Geometry {
    /// Two 2D disks of radii `r1`, `r2` (m) and thickness `t` (m), touching.
    pub fn disk_2d(r1: f64, r2: f64, t: f64) -> Self {
        Geometry {
            radius_1: r1,
            radius_2: r2,
            area_kind: AreaKind::Disk2d as u32,
            reserved: 0,
            thickness: t,
            area: 0.0,
            overlap: 0.0,
        }
    }

    /// Bond radius R̄ = (R_1 + R_2)/2 (m).
    pub fn bond_radius(&self) -> f64 {
        0.5 * (self.radius_1 + self.radius_2)
    }
}

/// What an update or a query reports. Energies are cumulative for the bond (J).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Response {
    /// Normal force F_n (N), compression positive.
    pub force_normal: f64,
    /// Shear force F_s (N) in the tangent plane; 2D uses component 0.
    pub force_shear: [f64; 3],
    /// Damage D_f in [0, 1].
    pub damage: f64,
    /// Elastic energy in the springs (J).
    pub elastic_energy: f64,
    /// Fracture energy dissipated by the normal spring (J).
    pub dissipated_normal: f64,
    /// Fracture energy dissipated by the shear spring (J).
    pub dissipated_shear: f64,
    /// Friction work (J).
    pub friction_work: f64,
    /// Normal stiffness for the host's critical time step (N/m): the elastic K_n, an upper bound of
    /// the tangent in every state.
    pub stiffness_normal: f64,
    /// Shear stiffness for the host's critical time step (N/m): the elastic K_s.
    pub stiffness_shear: f64,
    /// 1 when the bond is broken, else 0.
    pub broken: u32,
    /// Newton–Raphson iterations used by this update (Eq. (15)).
    pub newton_iterations: u32,
    /// 1 when the log-space fallback replaced a non-converged Newton–Raphson in this update.
    pub newton_fallback: u32,
    /// Reserved, zero.
    pub reserved: u32,
}

impl LawParams {
    /// Parameters with the given law and values, strengths as forces, default Newton options.
    pub fn new(law: LawKind, kn: f64, ks: f64, s_n: f64, s_s: f64, mu: f64, g_f: f64) -> Self {
        LawParams {
            law: law as u32,
            strength_unit: StrengthUnit::Force as u32,
            kn,
            ks,
            tensile_strength: s_n,
            shear_strength: s_s,
            friction: mu,
            fracture_energy: g_f,
            newton_tolerance: 0.0,
            newton_max_iterations: 0,
            inversion: InversionMethod::Paper as u32,
        }
    }

    /// The same with strengths given as stresses (Pa).
    pub fn with_stress_strengths(mut self) -> Self {
        self.strength_unit = StrengthUnit::Stress as u32;
        self
    }

    /// The law these parameters select.
    pub fn kind(&self) -> Result<LawKind> {
        LawKind::from_id(self.law).ok_or_else(|| {
            Error::new(
                Status::UnknownLaw,
                format!("law: unknown law id {}", self.law),
            )
        })
    }

    /// Check every value and return the validated law.
    pub fn validate(&self) -> Result<laws::Law> {
        let kind = self.kind()?;
        positive("kn", self.kn, "N/m")?;
        positive("ks", self.ks, "N/m")?;
        positive("tensile_strength", self.tensile_strength, "N or Pa")?;
        positive("shear_strength", self.shear_strength, "N or Pa")?;
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(param(format!(
                "friction must be finite and >= 0, got {}",
                self.friction
            )));
        }
        if kind.softens() {
            positive("fracture_energy", self.fracture_energy, "J/m^2")?;
        }
        if self.strength_unit > StrengthUnit::Stress as u32 {
            return Err(param(format!(
                "strength_unit: unknown value {}",
                self.strength_unit
            )));
        }
        if !(self.newton_tolerance.is_finite() && self.newton_tolerance >= 0.0) {
            return Err(param(format!(
                "newton_tolerance must be finite and >= 0 (0 = default), got {}",
                self.newton_tolerance
            )));
        }
        let method = InversionMethod::from_id(self.inversion).ok_or_else(|| {
            param(format!(
                "inversion: unknown method {} (0 paper Newton-Raphson, 1 paper from the \
                 closed-form estimate, 2 log-form Newton, 3 Lambert W, 4 paper from the κ of the force)",
                self.inversion
            ))
        })?;
        let default = Newton::default();
        let newton = Newton {
            tolerance: if self.newton_tolerance > 0.0 {
                self.newton_tolerance
            } else {
                default.tolerance
            },
            max_iterations: if self.newton_max_iterations > 0 {
                self.newton_max_iterations
            } else {
                default.max_iterations
            },
            method,
        };
        Ok(laws::Law {
            kind,
            kn: self.kn,
            ks: self.ks,
            friction: self.friction,
            newton,
            compliance_normal: 1.0 / self.kn,
            compliance_shear: 1.0 / self.ks,
        })
    }
}

fn param(message: impl Into<String>) -> Error {
    Error::new(Status::InvalidParameter, message)
}

fn positive(key: &str, value: f64, unit: &str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(param(format!(
            "{key} must be a positive finite value ({unit}), got {value}"
        )))
    }
}

/// Bond area A (m²) of a validated geometry.
pub fn bond_area(geometry: &Geometry) -> Result<f64> {
    let geo = |m: String| Error::new(Status::InvalidGeometry, m);
    for (key, r) in [
        ("radius_1", geometry.radius_1),
        ("radius_2", geometry.radius_2),
    ] {
        if !(r.is_finite() && r > 0.0) {
            return Err(geo(format!(
                "{key} must be a positive finite radius (m), got {r}"
            )));
        }
    }
    if !geometry.overlap.is_finite() {
        return Err(geo(format!(
            "overlap must be finite (m), got {}",
            geometry.overlap
        )));
    }
    if geometry.reserved != 0 {
        return Err(geo("reserved must be zero".into()));
    }
    let r = geometry.bond_radius();
    match geometry.area_kind {
        k if k == AreaKind::Disk2d as u32 => {
            let t = geometry.thickness;
            if !(t.is_finite() && t > 0.0) {
                return Err(geo(format!(
                    "thickness must be a positive finite value (m), got {t}"
                )));
            }
            Ok(2.0 * r * t)
        }
        k if k == AreaKind::Sphere as u32 => Ok(std::f64::consts::PI * r * r),
        k if k == AreaKind::Given as u32 => {
            let a = geometry.area;
            if !(a.is_finite() && a > 0.0) {
                return Err(geo(format!(
                    "area must be a positive finite value (m^2), got {a}"
                )));
            }
            Ok(a)
        }
        k => Err(geo(format!("area_kind: unknown value {k}"))),
    }
}

/// Radius (m) that gives area `area` (m²) in this geometry's area kind, if the kind has one.
fn radius_of_area(geometry: &Geometry, area: f64) -> Option<f64> {
    match geometry.area_kind {
        k if k == AreaKind::Disk2d as u32 => Some(area / (2.0 * geometry.thickness)),
        k if k == AreaKind::Sphere as u32 => Some((area / std::f64::consts::PI).sqrt()),
        _ => None,
    }
}

/// The range of bond radii (m) for which these parameters do not snap back, as
/// `(min, max)`: with strengths as stresses the limit is an upper one (min = 0), with strengths as
/// forces a lower one (max = ∞). The contact bond has no limit. For `AREA_KIND_GIVEN` the
/// bounds are areas (m²) instead.
pub fn admissible_radius(params: &LawParams, geometry: &Geometry) -> Result<(f64, f64)> {
    let law = params.validate()?;
    bond_area(geometry)?;
    if !law.kind.softens() {
        return Ok((0.0, f64::INFINITY));
    }
    let g_f = params.fracture_energy;
    let to_r = |a: f64| radius_of_area(geometry, a).unwrap_or(a);
    // Snap-back: A g_f > S²/(2K) for (S, K) = (S_n, K_n) and (S_s, K_s).
    if params.strength_unit == StrengthUnit::Stress as u32 {
        let (st, ss) = (params.tensile_strength, params.shear_strength);
        let a_max = (2.0 * law.kn * g_f / (st * st)).min(2.0 * law.ks * g_f / (ss * ss));
        Ok((0.0, to_r(a_max)))
    } else {
        let (sn, ss) = (params.tensile_strength, params.shear_strength);
        let a_min = (sn * sn / (2.0 * law.kn * g_f)).max(ss * ss / (2.0 * law.ks * g_f));
        Ok((to_r(a_min), f64::INFINITY))
    }
}

/// The per-bond strengths and fracture work for this geometry, with the snap-back check.
pub fn bond_strength(params: &LawParams, geometry: &Geometry) -> Result<BondStrength> {
    let law = params.validate()?;
    let area = bond_area(geometry)?;
    let per_area = if params.strength_unit == StrengthUnit::Stress as u32 {
        area
    } else {
        1.0
    };
    let strength = BondStrength {
        normal: params.tensile_strength * per_area,
        shear: params.shear_strength * per_area,
        fracture_work: if law.kind.softens() {
            params.fracture_energy * area
        } else {
            0.0
        },
    };
    if law.kind.softens() && laws::snap_back_margin(&law, &strength) <= 1.0 {
        let (r_min, r_max) = admissible_radius(params, geometry)?;
        let radius = geometry.bond_radius();
        let unit = if radius_of_area(geometry, 1.0).is_some() {
            "m"
        } else {
            "m^2 (area)"
        };
        let bound = if r_max.is_finite() {
            format!("the largest admissible bond radius is {r_max:.6e} {unit}")
        } else {
            format!("the smallest admissible bond radius is {r_min:.6e} {unit}")
        };
        return Err(Error::new(
            Status::SnapBack,
            format!(
                "snap-back: bond radius {radius:.6e} m with area {area:.6e} m^2 gives a fracture \
                 work A*g_f = {:.6e} J that does not exceed max(S^2/(2K)) = {:.6e} J, so u_f <= u_e; \
                 {bound} for these strengths, stiffnesses and g_f",
                strength.fracture_work,
                strength.fracture_work / laws::snap_back_margin(&law, &strength),
            ),
        ));
    }
    Ok(strength)
}

/// Create a bond: validate everything and return its filled state.
pub fn create(params: &LawParams, geometry: &Geometry) -> Result<[f64; STATE_LEN]> {
    let law = params.validate()?;
    let strength = bond_strength(params, geometry)?;
    Ok(*laws::create(&law, &strength, geometry.overlap).as_array())
}

/// Whether a state block passes every check of [`checked_state`]: as one expression of
/// non-short-circuit tests, so that a valid block costs no branch.
#[inline(always)]
fn state_ok(law: &laws::Law, st: &BondState) -> bool {
    let [even, odd] = block_lanes(st);
    let sum = even + odd;
    (st.tag == law.kind.state_tag())
        & (st.damage >= 0.0)
        & (st.damage <= 1.0)
        & ((st.broken == 0.0) | (st.broken == 1.0))
        & (st.strength_normal > 0.0)
        & (st.strength_shear > 0.0)
        & work_ok(law, st)
        & sum.is_finite()
}

/// The fracture work's check: positive and finite for a softening law, +0.0 for the contact bond
/// (as `create` leaves it; a −0.0 fails here, and the diagnosis then accepts it), as integer
/// compares on the bits.
#[inline(always)]
fn work_ok(law: &laws::Law, st: &BondState) -> bool {
    if law.kind.softens() {
        positive_finite(st.fracture_work)
    } else {
        st.fracture_work.to_bits() == 0
    }
}

/// The sum of every value in the block, in two lanes (packed adds), for the checks: finite when
/// each value is (a NaN or an infinity propagates; a sum that only overflowed sends the caller to
/// the path that checks each value). The tag, D_f and the broken flag are in it as well; they are
/// finite when their own compares pass.
#[inline(always)]
fn block_lanes(st: &BondState) -> [f64; 2] {
    let block = st.as_array();
    let mut lanes = [block[0], block[1]];
    for pair in block[2..].chunks_exact(2) {
        lanes[0] += pair[0];
        lanes[1] += pair[1];
    }
    lanes
}

/// Check a state block against the law; returns the typed view.
///
/// The common case costs a few compares: the tag, the ranges of D_f and of the broken flag, the
/// signs of the strengths and of the fracture work, combined without branches, and one sum that
/// is finite when every force, displacement, strength and energy is (a NaN or an infinity
/// propagates). Only when that fails is each value checked to name the fault.
#[inline(always)]
fn checked_state<'a>(
    law: &laws::Law,
    block: &'a mut [f64; STATE_LEN],
) -> Result<&'a mut BondState> {
    let st = BondState::from_slice_mut(block);
    let ok = state_ok(law, st);
    if ok {
        return Ok(st);
    }
    diagnose_state(law, st)?;
    Ok(st)
}

/// The slow path of [`checked_state`]: which check failed (or none, when the finite values of
/// the sum only overflowed it).
#[cold]
#[inline(never)]
fn diagnose_state(law: &laws::Law, st: &BondState) -> Result<()> {
    let bad = |what: &str| Err(Error::new(Status::InvalidState, format!("state: {what}")));
    if st.tag != law.kind.state_tag() {
        if LawKind::all().iter().all(|k| k.state_tag() != st.tag) {
            return bad("tag is not a dembond state tag (was the block filled by create?)");
        }
        return Err(Error::new(
            Status::LawMismatch,
            format!(
                "state: made for law {} but updated with law {}",
                st.tag - crate::state::STATE_MAGIC,
                law.kind as u32
            ),
        ));
    }
    if !(st.damage >= 0.0 && st.damage <= 1.0) {
        return bad("damage outside [0, 1]");
    }
    if st.broken != 0.0 && st.broken != 1.0 {
        return bad("broken flag is neither 0 nor 1");
    }
    let strengths_ok = st.strength_normal.is_finite()
        && st.strength_normal > 0.0
        && st.strength_shear.is_finite()
        && st.strength_shear > 0.0;
    let work_ok = if law.kind.softens() {
        st.fracture_work.is_finite() && st.fracture_work > 0.0
    } else {
        st.fracture_work == 0.0
    };
    if !(strengths_ok && work_ok) {
        return bad("strength or fracture work is not positive and finite");
    }
    let finite = st.force_normal.is_finite()
        && st.force_shear.iter().all(|f| f.is_finite())
        && st.approach.is_finite()
        && st.approach_reference.is_finite()
        && st.approach_plastic.is_finite()
        && st.dissipated_normal.is_finite()
        && st.dissipated_shear.is_finite()
        && st.friction_work.is_finite();
    if !finite {
        return bad("a force, displacement or energy is not finite");
    }
    Ok(())
}

fn response(law: &laws::Law, st: &BondState, step: Step) -> Response {
    Response {
        force_normal: st.force_normal,
        force_shear: st.force_shear,
        damage: st.damage,
        elastic_energy: laws::elastic_energy(law, st),
        dissipated_normal: st.dissipated_normal,
        dissipated_shear: st.dissipated_shear,
        friction_work: st.friction_work,
        stiffness_normal: law.kn,
        stiffness_shear: law.ks,
        broken: st.is_broken() as u32,
        newton_iterations: step.iterations,
        newton_fallback: step.fallback as u32,
        reserved: 0,
    }
}

/// One update with a validated law. The state is untouched on error.
pub fn update_validated(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Response> {
    let step = step_validated(law, block, du_n, du_s)?;
    Ok(response(law, BondState::from_slice(block), step))
}

/// Whether the increments are finite (m): no branch.
#[inline(always)]
fn increments_finite(du_n: f64, du_s: [f64; 3]) -> bool {
    du_n.is_finite() & du_s[0].is_finite() & du_s[1].is_finite() & du_s[2].is_finite()
}

/// The common case of [`fast_paths`] by itself: an intact, undamaged bond whose trial forces
/// stay inside the initial surface. Does the whole update in place and returns true, or returns
/// false with the state untouched. The caller has checked the state and the increments. The
/// batch entry runs its parts ([`intact_and_valid`], [`elastic_store`]) in an inner loop with no
/// call in it, so that the law's values stay in registers: the loop it replaced kept them on the
/// stack around the inlined general path, and its speed hung on where the thread's stack lay
/// (the side-by-side layer in a rayon worker up to 1.7× slower than on the main thread, the same
/// data; `crates/cli/examples/thread_placement.rs`).
#[inline(always)]
fn elastic_step<const DIM: usize>(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    !st.is_broken() && st.damage == 0.0 && elastic_store::<DIM>(law, st, du_n, du_s)
}

/// The batch loop's test of a bond before [`elastic_store`]: its state passes every check of
/// [`state_ok`], it is intact and undamaged, and the increments are finite; as one expression
/// with one sum (of the block, [`block_lanes`], and the increments). D_f = 0 and the broken flag
/// 0 make the range checks of [`state_ok`] needless. False does not name a fault: the caller
/// takes the out-of-line path, which checks each value.
#[inline(always)]
fn intact_and_valid<const DIM: usize>(
    law: &laws::Law,
    st: &BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    let mut lanes = block_lanes(st);
    lanes[0] += du_n;
    for (k, d) in du_s.iter().enumerate().take(DIM) {
        lanes[(k + 1) % 2] += d;
    }
    // On the bits, as integer compares: the tag exactly, D_f and the flag +0.0 (a −0.0 takes
    // the out-of-line path, which is right for it too).
    (st.tag.to_bits() == law.kind.state_tag().to_bits())
        & ((st.damage.to_bits() | st.broken.to_bits()) == 0)
        & positive_finite(st.strength_normal)
        & positive_finite(st.strength_shear)
        & work_ok(law, st)
        & (lanes[0] + lanes[1]).is_finite()
}

/// Whether `x` is positive and finite, from its bits: as an unsigned integer they lie in
/// [1, bits of `f64::MAX`] exactly then (+0.0 is 0; −0.0 and the negatives have the sign bit;
/// the infinities and NaNs lie above).
#[inline(always)]
fn positive_finite(x: f64) -> bool {
    x.to_bits().wrapping_sub(1) < f64::MAX.to_bits()
}

/// The elastic step of an intact, undamaged bond (the caller has checked that, the state and the
/// increments): when the trial forces stay inside the initial strength and the results are
/// finite, stores them and returns true; else returns false with the state untouched.
#[inline(always)]
fn elastic_store<const DIM: usize>(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> bool {
    let f_n = st.force_normal + law.kn * du_n;
    let approach = st.approach + du_n;
    if DIM == 1 && st.force_shear[1].to_bits() == 0 && st.force_shear[2].to_bits() == 0 {
        // A 2D batch's bond whose shear lies on the first axis (+0.0 on the others, as
        // `create` leaves them): the trial forces of `laws::try_elastic` with those components
        // as constants (+0.0 + K_s·(+0.0) is +0.0 for the validated K_s), which leaves their
        // arithmetic and their stores out.
        let f_s = [st.force_shear[0] + law.ks * du_s[0], 0.0, 0.0];
        // Written only when finite (an elastic step changes no energy account).
        let ok = laws::inside_initial_strength(law, st, f_n, f_s)
            && (f_n * f_n + f_s[0] * f_s[0] + approach).is_finite();
        if ok {
            st.approach = approach;
            st.force_normal = f_n;
            st.force_shear[0] = f_s[0];
        }
        return ok;
    }
    let f_s: [f64; 3] = std::array::from_fn(|k| st.force_shear[k] + law.ks * du_s[k]);
    let f2 = f_n * f_n + f_s[0] * f_s[0] + f_s[1] * f_s[1] + f_s[2] * f_s[2];
    let ok = laws::inside_initial_strength(law, st, f_n, f_s) && (f2 + approach).is_finite();
    if ok {
        st.approach = approach;
        st.force_normal = f_n;
        st.force_shear = f_s;
    }
    ok
}

/// One update with a validated law, without building the response. The state is untouched on
/// error.
#[inline(always)]
fn step_validated(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    if !(du_n.is_finite() && du_s.iter().all(|d| d.is_finite())) {
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("increment: du_n = {du_n}, du_s = {du_s:?} must be finite (m)"),
        ));
    }
    // On the view that checked_state returns, not through a helper that takes the block: the
    // compiler then keeps the stored forces for the caller's response (the single Rust entry
    // 15 ns, not 35).
    let st = checked_state(law, block)?;
    if let Some(step) = fast_paths(law, st, du_n, du_s) {
        return Ok(step);
    }
    step_general(law, block, du_n, du_s)
}

/// The updates that need no backup of the state, on a state whose checks passed: the elastic step
/// of an intact bond ([`elastic_step`]), then a damaged bond in tension (softening, or elastic
/// inside its current yield surface), each stored only when finite. None for every other case,
/// with the state untouched.
#[inline(always)]
fn fast_paths(law: &laws::Law, st: &mut BondState, du_n: f64, du_s: [f64; 3]) -> Option<Step> {
    if elastic_step::<3>(law, st, du_n, du_s) {
        return Some(Step::default());
    }
    tension_fast_path(law, st, du_n, du_s)
}

/// The second of [`fast_paths`]: a damaged bond in tension, stored only when finite.
#[inline(always)]
fn tension_fast_path(
    law: &laws::Law,
    st: &mut BondState,
    du_n: f64,
    du_s: [f64; 3],
) -> Option<Step> {
    let (values, step) = laws::try_tension(law, st, du_n, du_s)?;
    if !values.is_finite() {
        return None;
    }
    values.store(st);
    Some(step)
}

/// [`step_validated`] after its checks and after [`elastic_step`] has declined the bond: on a
/// state that [`checked_state`] accepted, with finite increments. The state is untouched on error.
#[inline(always)]
fn step_checked_not_elastic(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    if let Some(step) = tension_fast_path(law, BondState::from_slice_mut(block), du_n, du_s) {
        return Ok(step);
    }
    step_general(law, block, du_n, du_s)
}

/// [`step_validated`] for every other case: the law's full update on a validated state, undone
/// when it overflows.
#[inline(never)]
fn step_general(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    let backup = *block;
    let st = BondState::from_slice_mut(block);
    let step = laws::update(law, st, du_n, du_s);
    // Scalar reads of what the law has just stored as scalars: a vector load of two of them
    // would wait for both stores (a store-forwarding stall measured at a third of this function).
    // SAFETY: `x` is a valid, aligned reference to an initialized f64.
    let read = |x: &f64| unsafe { std::ptr::read_volatile(x) };
    let (f_n, s0, s1, s2) = (
        read(&st.force_normal),
        read(&st.force_shear[0]),
        read(&st.force_shear[1]),
        read(&st.force_shear[2]),
    );
    let f2 = f_n * f_n + s0 * s0 + s1 * s1 + s2 * s2;
    let fast = (f2 + st.approach + st.dissipated_normal + st.dissipated_shear + st.friction_work)
        .is_finite();
    let finite = fast
        || (st.force_normal.is_finite()
            && st.force_shear.iter().all(|f| f.is_finite())
            && st.approach.is_finite()
            && f2.is_finite()
            && st.dissipated_normal.is_finite()
            && st.dissipated_shear.is_finite()
            && st.friction_work.is_finite());
    if !finite {
        *block = backup;
        return Err(Error::new(
            Status::NonFiniteInput,
            format!("increment: du_n = {du_n}, du_s = {du_s:?} (m) overflows the bond forces"),
        ));
    }
    Ok(step)
}

/// Advance a bond by `du_n` and `du_s` (m) without building the response (the host reads the
/// state's slots, or does not need them); what [`update_3d`] does to the state.
pub fn advance(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Step> {
    step_validated(&params.validate()?, state, du_n, du_s)
}

/// Update a 2D bond by the normal increment `du_n` and the scalar shear increment `du_s` (m).
pub fn update_2d(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: f64,
) -> Result<Response> {
    update_validated(&params.validate()?, state, du_n, [du_s, 0.0, 0.0])
}

/// Update a 3D bond by `du_n` and the shear increment vector `du_s` in the tangent plane (m).
pub fn update_3d(
    params: &LawParams,
    state: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
) -> Result<Response> {
    update_validated(&params.validate()?, state, du_n, du_s)
}

/// Batched update of many bonds of one type; `du_s` has one entry per bond in 2D (`DIM = 1`)
/// or three in 3D (`DIM = 3`). Every bond is processed; a bond with bad input is left untouched,
/// and the first failure is returned with its index. `out`, when given, gets one response per bond.
pub fn update_batch<const DIM: usize>(
    params: &LawParams,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    out: Option<&mut [Response]>,
) -> std::result::Result<(), (usize, Error)> {
    let law = params.validate().map_err(|e| (0, e))?;
    let n = states.len();
    let lengths_ok =
        du_n.len() == n && du_s.len() == n * DIM && out.as_ref().is_none_or(|o| o.len() == n);
    if !lengths_ok {
        return Err((
            0,
            Error::new(Status::InvalidParameter, "batch: array lengths differ"),
        ));
    }
    let mut first: Option<(usize, Error)> = None;
    if let Some(o) = out {
        for (i, block) in states.iter_mut().enumerate() {
            match step_validated(&law, block, du_n[i], increment_at::<DIM>(du_s, i)) {
                Ok(step) => o[i] = response(&law, BondState::from_slice(block), step),
                Err(e) => {
                    first.get_or_insert((i, e));
                }
            }
        }
    } else {
        // One copy of the loop per law, in which the law's kind is a constant ([`with_kind`]).
        let f = &mut first;
        match law.kind {
            LawKind::ContactBond => batch_loop::<DIM, 0>(&law, states, du_n, du_s, f),
            LawKind::LinearSoftening => batch_loop::<DIM, 1>(&law, states, du_n, du_s, f),
            LawKind::ExponentialSoftening => batch_loop::<DIM, 2>(&law, states, du_n, du_s, f),
        }
    }
    first.map_or(Ok(()), Err)
}

/// Bond `i`'s shear increment of a batch whose `du_s` holds `DIM` components per bond (m), the
/// components past `DIM` as constants (+0.0), so that a 2D batch leaves their arithmetic out.
#[inline(always)]
fn increment_at<const DIM: usize>(du_s: &[f64], i: usize) -> [f64; 3] {
    std::array::from_fn(|k| if k < DIM { du_s[i * DIM + k] } else { 0.0 })
}

/// `law` with its kind the constant `KIND` (0 contact bond, 1 linear softening, 2 exponential
/// softening; the caller has matched on it): in a function instantiated for one kind, the law's
/// branches on the kind (the state's tag, the fracture work's sign, the elastic test, the curve)
/// fold away.
#[inline(always)]
fn with_kind<const KIND: u8>(law: &laws::Law) -> laws::Law {
    let kind = match KIND {
        0 => LawKind::ContactBond,
        1 => LawKind::LinearSoftening,
        _ => LawKind::ExponentialSoftening,
    };
    debug_assert_eq!(kind, law.kind);
    laws::Law { kind, ..*law }
}

/// How many bonds ahead the batch loops ask for a state block (2 KiB): a batch larger than the
/// L2 cache streams the blocks from memory, and the hardware prefetcher alone left the loops
/// waiting on them (the side-by-side layer, 3.8 MB of states: +4 % particle-steps/s; 1e6
/// softening bonds: linear 72 → 31 ns per update, exponential from the force 47 → 42).
const PREFETCH_AHEAD: usize = 16;

/// [`PREFETCH_AHEAD`], for the laws bench's memory floor (a function, not a public constant,
/// which the C header would export).
#[doc(hidden)]
#[inline]
pub fn prefetch_ahead() -> usize {
    PREFETCH_AHEAD
}

/// Ask the cache for a state block, a hint only: the lines of its first byte and of its 65th
/// (a block that spans three lines ends in the line where the next block starts). Public for the
/// laws bench's memory floor, which must stream the blocks as the batch does.
#[doc(hidden)]
#[inline(always)]
pub fn prefetch_block(block: &[f64; STATE_LEN]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let start = block.as_ptr().cast::<i8>();
        // SAFETY: a prefetch reads nothing and never faults; both addresses lie in the block.
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(start);
            _mm_prefetch::<_MM_HINT_T0>(start.add(64));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = block;
}

/// How many bonds that are not elastic the batch loop collects before it updates them
/// ([`batch_loop`]): their state blocks are still in the L1 or L2 cache when it does.
const DEFERRED: usize = 128;

/// After this many bonds in a row that are not elastic, [`batch_loop`] takes the rest of the run
/// in one call out of line ([`batch_run_out_of_line`]) instead of deferring it: a stretch where
/// most bonds soften gains nothing from the deferral and would pay its second pass.
const LONG_RUN: usize = 16;

/// The batch without responses: the valid, elastic steps in a loop with no call in it (the
/// law's values stay in registers); a bond that is not elastic is left untouched there and its
/// index kept, and every [`DEFERRED`] such bonds, and at the end, one call out of line updates
/// them in order ([`batch_deferred`]). After [`LONG_RUN`] of them in a row, the rest of the run
/// goes in one call ([`batch_run_out_of_line`], up to and including the next elastic bond).
/// Bonds are independent, so each result is the one bond's update whatever the order, and the
/// failure kept is the one of least index. The loop before this one (to 2026-12-18) left for its
/// out-of-line run at every bond that was not elastic and came back after it: among elastic
/// bonds, as in a packing, the way in and out cost 12–15 ns per softening bond, and softening
/// updates (each a dependent chain of square roots, divisions and exponentials) could not
/// overlap. Deferred, the laws bench's `mixed-1/3-softening` rows run 6–12 % faster, the
/// side-by-side layer 5–9 %, the rows of one state unchanged (docs/results.md, "Speed").
#[inline(always)]
fn batch_loop<const DIM: usize, const KIND: u8>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    first: &mut Option<(usize, Error)>,
) {
    let law = &with_kind::<KIND>(law);
    let n = states.len();
    // Slices of the checked lengths, so that the loop needs no bounds checks.
    let (du_n, du_s) = (&du_n[..n], &du_s[..n * DIM]);
    let mut deferred = [0usize; DEFERRED];
    let (mut count, mut run) = (0, 0);
    let mut i = 0;
    while i < n {
        let s = increment_at::<DIM>(du_s, i);
        if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
            prefetch_block(ahead);
        }
        let st = BondState::from_slice_mut(&mut states[i]);
        if intact_and_valid::<DIM>(law, st, du_n[i], s) && elastic_store::<DIM>(law, st, du_n[i], s)
        {
            run = 0;
            i += 1;
            continue;
        }
        deferred[count] = i;
        (count, run, i) = (count + 1, run + 1, i + 1);
        if count == DEFERRED || run == LONG_RUN {
            batch_deferred::<DIM, KIND>(law, states, du_n, du_s, &deferred[..count], first);
            if run == LONG_RUN && i < n {
                i = batch_run_out_of_line::<DIM, KIND>(law, states, du_n, du_s, i, first);
            }
            (count, run) = (0, 0);
        }
    }
    if count > 0 {
        batch_deferred::<DIM, KIND>(law, states, du_n, du_s, &deferred[..count], first);
    }
}

/// The bonds of [`batch_loop`] that were not elastic, at the indices `deferred` (ascending),
/// out of line, each by [`update_out_of_line`] (an intact one tries the elastic step again, which
/// the first pass may have declined for a −0.0).
#[inline(never)]
fn batch_deferred<const DIM: usize, const KIND: u8>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    deferred: &[usize],
    first: &mut Option<(usize, Error)>,
) {
    let law = &with_kind::<KIND>(law);
    if KIND == 2 && law.newton.method == InversionMethod::Paper {
        paper_lanes::<DIM>(
            law,
            states,
            du_n,
            du_s,
            deferred.iter().copied(),
            false,
            first,
        );
        return;
    }
    for &i in deferred {
        let s = increment_at::<DIM>(du_s, i);
        update_out_of_line::<DIM>(law, &mut states[i], du_n[i], s, i, first);
    }
}

/// How many bonds' inversions [`paper_lanes`] runs in lockstep (`ExponentialCurve::newton_paper_lanes`,
/// two vector registers of four with AVX2): eight against four, the laws bench's softening row
/// with the paper's start 73–93 against 92–113 ns, the mixed row 35–48 against 38–51 (four rounds
/// in turn); sixteen made the driver slower (shared AMD EPYC, 2026-12-20).
const PAPER_LANES: usize = 8;

/// The bonds at `indices` (ascending) out of line, for the exponential law with the paper's
/// inversion from u_e ([`batch_deferred`], [`batch_run_out_of_line`]): the damaged bonds loaded
/// on the tension side that do not unload (`laws::softening::try_unloading`) go in groups of
/// [`PAPER_LANES`], whose Newton–Raphson iterations run in lockstep
/// ([`ExponentialCurve::newton_paper_lanes`]); every other bond, and a grouped bond whose result is not
/// finite or that breaks, as [`update_out_of_line`]. Each result is the single update's, bit for bit, and
/// `first` gets the failure of the lowest index. With `stop_at_elastic` it stops after the first
/// bond whose step is elastic and returns the index after it.
#[inline(never)]
fn paper_lanes<const DIM: usize>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    indices: impl Iterator<Item = usize>,
    stop_at_elastic: bool,
    first: &mut Option<(usize, Error)>,
) -> Option<usize> {
    use laws::exponential_softening::ExponentialCurve;
    use laws::softening::{finish_tension, prepare_tension, try_unloading, PendingTension};
    // Bonds whose inversions wait for the others of their lanes: index, shear increment, pending.
    type Held = (usize, [f64; 3], PendingTension<ExponentialCurve>);
    let mut held: [Option<Held>; PAPER_LANES] = std::array::from_fn(|_| None);
    let mut count = 0;
    let record = |i: usize, e: Error, first: &mut Option<(usize, Error)>| {
        if first.as_ref().is_none_or(|(j, _)| i < *j) {
            *first = Some((i, e));
        }
    };
    let finish = |i: usize,
                  s: [f64; 3],
                  p: &PendingTension<ExponentialCurve>,
                  old: laws::curve::Inversion,
                  states: &mut [[f64; STATE_LEN]],
                  first: &mut Option<(usize, Error)>| {
        let block = &mut states[i];
        let st = BondState::from_slice_mut(block);
        match finish_tension(law, st, p, old) {
            Some((values, _)) if values.is_finite() => values.store(st),
            _ => {
                if let Err(e) = step_general(law, block, du_n[i], s) {
                    record(i, e, first);
                }
            }
        }
    };
    let mut after_elastic = None;
    for i in indices {
        if stop_at_elastic {
            if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
                prefetch_block(ahead);
            }
        }
        let s = increment_at::<DIM>(du_s, i);
        let block = &mut states[i];
        let valid = increments_finite(du_n[i], s) & state_ok(law, BondState::from_slice(block));
        if valid && elastic_step::<DIM>(law, BondState::from_slice_mut(block), du_n[i], s) {
            if stop_at_elastic {
                after_elastic = Some(i + 1);
                break;
            }
            continue;
        }
        let pending = if valid {
            prepare_tension::<ExponentialCurve>(law, BondState::from_slice(block), du_n[i], s)
        } else {
            None
        };
        let Some(p) = pending else {
            let result = if valid {
                step_checked_not_elastic(law, block, du_n[i], s)
            } else {
                step_validated(law, block, du_n[i], s)
            };
            if let Err(e) = result {
                record(i, e, first);
            }
            continue;
        };
        // An unloading bond needs no inversion (`laws::softening::try_unloading`).
        if let Some(values) = try_unloading(law, BondState::from_slice(&states[i]), &p) {
            let block = &mut states[i];
            if values.is_finite() {
                values.store(BondState::from_slice_mut(block));
            } else if let Err(e) = step_general(law, block, du_n[i], s) {
                record(i, e, first);
            }
            continue;
        }
        held[count] = Some((i, s, p));
        count += 1;
        if count < PAPER_LANES {
            continue;
        }
        let lanes: [_; PAPER_LANES] = std::array::from_fn(|k| held[k].take().expect("held"));
        count = 0;
        let damage = lanes
            .each_ref()
            .map(|(j, _, _)| BondState::from_slice(&states[*j]).damage);
        let curves = lanes.each_ref().map(|(_, _, pj)| pj.curve());
        let old = ExponentialCurve::newton_paper_lanes(curves, damage, &law.newton);
        for ((j, sj, pj), old) in lanes.iter().zip(old) {
            finish(*j, *sj, pj, old, states, first);
        }
    }
    // The last bonds, fewer than the lanes, one by one.
    for (j, sj, pj) in held.iter().flatten() {
        let damage = BondState::from_slice(&states[*j]).damage;
        let old = laws::curve::SofteningCurve::kappa_from_damage(pj.curve(), damage, &law.newton);
        finish(*j, *sj, pj, old, states, first);
    }
    after_elastic
}

/// One bond of the batch out of line: a valid one the elastic step if it takes it, else the rest
/// of the update ([`step_checked_not_elastic`], its checks passed here); any other one
/// [`step_validated`], which names the check that fails (the error, of bond `i`, goes to `first`
/// unless one is there). Returns whether the step was elastic.
#[inline(always)]
fn update_out_of_line<const DIM: usize>(
    law: &laws::Law,
    block: &mut [f64; STATE_LEN],
    du_n: f64,
    du_s: [f64; 3],
    i: usize,
    first: &mut Option<(usize, Error)>,
) -> bool {
    let valid = increments_finite(du_n, du_s) & state_ok(law, BondState::from_slice(block));
    if valid && elastic_step::<DIM>(law, BondState::from_slice_mut(block), du_n, du_s) {
        return true;
    }
    let result = if valid {
        step_checked_not_elastic(law, block, du_n, du_s)
    } else {
        step_validated(law, block, du_n, du_s)
    };
    if let Err(e) = result {
        first.get_or_insert((i, e));
    }
    false
}

/// A long run of bonds that are not elastic, from `start` on, out of line ([`batch_loop`] calls
/// it after [`LONG_RUN`] of them in a row), each by [`update_out_of_line`], up to and including
/// the next elastic bond. Returns the index after the last bond done. A batch of softening bonds
/// makes one call, not one per bond.
#[inline(never)]
fn batch_run_out_of_line<const DIM: usize, const KIND: u8>(
    law: &laws::Law,
    states: &mut [[f64; STATE_LEN]],
    du_n: &[f64],
    du_s: &[f64],
    start: usize,
    first: &mut Option<(usize, Error)>,
) -> usize {
    let law = &with_kind::<KIND>(law);
    if KIND == 2 && law.newton.method == InversionMethod::Paper {
        let n = states.len();
        return paper_lanes::<DIM>(law, states, du_n, du_s, start..n, true, first).unwrap_or(n);
    }
    for i in start..states.len() {
        if let Some(ahead) = states.get(i + PREFETCH_AHEAD) {
            prefetch_block(ahead);
        }
        let s = increment_at::<DIM>(du_s, i);
        if update_out_of_line::<DIM>(law, &mut states[i], du_n[i], s, i, first) {
            return i + 1;
        }
    }
    states.len()
}

/// The current forces and energies of a bond, without changing it.
pub fn query(params: &LawParams, state: &[f64; STATE_LEN]) -> Result<Response> {
    let law = params.validate()?;
    let mut copy = *state;
    let st = checked_state(&law, &mut copy)?;
    Ok(response(&law, st, Step::default()))
}

/// Rotate the stored shear force into the tangent plane of a new unit normal `normal`, keeping
/// its magnitude (for 3D hosts whose contact frame turns between steps).
pub fn project_shear(state: &mut [f64; STATE_LEN], normal: [f64; 3]) -> Result<()> {
    let len = laws::norm3(normal);
    if !(len.is_finite() && len > 0.0) {
        return Err(Error::new(
            Status::NonFiniteInput,
            "normal must be a finite non-zero vector",
        ));
    }
    let st = BondState::from_slice_mut(state);
    if LawKind::all().iter().all(|k| k.state_tag() != st.tag) {
        return Err(Error::new(
            Status::InvalidState,
            "state: tag is not a dembond state tag",
        ));
    }
    let n = laws::scale3(normal, 1.0 / len);
    let f = st.force_shear;
    let before = laws::norm3(f);
    let dot = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    let projected: [f64; 3] = std::array::from_fn(|i| f[i] - dot * n[i]);
    let after = laws::norm3(projected);
    st.force_shear = if after > 0.0 {
        laws::scale3(projected, before / after)
    } else {
        [0.0; 3]
    };
    Ok(())
}
