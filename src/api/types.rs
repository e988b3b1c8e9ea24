//! The plain-data types of the C ABI (`include/dembond.h`): status codes, law parameters,
//! geometry and the records that entries fill. `#[repr(C)]`, fields of fixed width only, so that
//! every bit pattern of a struct is a value (the entries check the values).

use crate::laws::{InversionMethod, LawKind};
use std::fmt;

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
    /// The state was created with other law parameters (stiffnesses, strengths, friction,
    /// fracture energy or strength unit) than the ones passed: its fingerprint differs.
    ParameterMismatch = 10,
}

impl Status {
    /// Every status, in code order.
    pub fn all() -> [Status; 11] {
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
            Status::ParameterMismatch,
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
            Status::ParameterMismatch => c"the bond state was created with other law parameters",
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
    pub(crate) fn new(status: Status, message: impl Into<String>) -> Self {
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
    /// Newton–Raphson tolerance of Eq. (15), relative to the elastic limit u_e of the loading
    /// direction (dimensionless, at most 1e-3); 0 selects 1e-6, the paper's 1e-6 μm at the
    /// scale of its section 3.1 bond (u_e = 1.06 μm).
    pub newton_relative_tolerance: f64,
    /// Newton–Raphson iteration cap before the log-space fallback (at most 1000); 0 selects 50.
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
    /// This bond's status (a `DembondStatus`): `DEMBOND_STATUS_OK` for an update that was done.
    /// In a batch, a bond that failed keeps its state and its response is the one of that state
    /// as it stands (`dembond_bond_query`'s), or all zeros when the state itself is not valid,
    /// with its status here.
    pub status: i32,
}

/// A bond's constants, fixed at creation (`dembond_bond_properties`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondProperties {
    /// Tensile strength S_n (N).
    pub strength_normal: f64,
    /// Shear strength S_s (N).
    pub strength_shear: f64,
    /// Bond area A (m²).
    pub area: f64,
    /// Fracture work A·g_f (J): what a full breakage of a softening bond dissipates (Eq. (12));
    /// zero for the contact bond, whose breakage releases its elastic energy instead.
    pub fracture_work: f64,
    /// The law (`DEMBOND_LAW_KIND_*`).
    pub law: u32,
    /// 1 when the bond is broken, else 0.
    pub broken: u32,
}

/// A bond's spring and strength curve in one loading direction on the tension side, the angle α
/// of the resultant from the tensile normal (`dembond_bond_direction`): what a host needs to
/// size its loading steps or to report a bond. These are the bond's curve as created; its
/// damage does not change them.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DirectionLimits {
    /// The angle α (rad), in [0, π/2].
    pub alpha: f64,
    /// K_α of Eq. (6) (N/m).
    pub stiffness: f64,
    /// S_α (N): the elliptic surface of Eq. (8) for the softening laws, the rectangle
    /// min(S_n/cos α, S_s/sin α) for the contact bond.
    pub strength: f64,
    /// The elastic limit u_e = S_α/K_α (m) of the projected displacement u_α (Eq. (5)).
    pub elastic_limit: f64,
    /// Where the strength is gone (m): u_f of Eq. (14) for the exponential law (its strength is
    /// S_α e^(−1) there and decays on; the bond breaks once below 1e-6 S_α), the end of the
    /// straight branch 2A·g_f/S_α for the linear law, u_e for the brittle contact bond.
    pub softening_limit: f64,
    /// The energy a breakage in this direction dissipates (J): A·g_f for the softening laws,
    /// the elastic energy S_α²/(2K_α) released at the break for the contact bond.
    pub fracture_energy: f64,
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
            newton_relative_tolerance: 0.0,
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
}
