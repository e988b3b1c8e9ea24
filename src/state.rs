//! The per-bond state: a fixed block of [`STATE_LEN`] doubles that the caller owns.
//!
//! This is the one place where the history values of a bond are named (as LIGGGHTS names its
//! contact-history values in one place). Hosts store the block in their own per-bond arrays
//! (LAMMPS `FixBondHistory`, LIGGGHTS contact history, a plain `double[n][DEMBOND_STATE_LEN]`);
//! the laws are pure functions over it, so they are thread-safe and restartable from a copy.
//!
//! Sign convention (paper Eq. (7)): the normal force and the normal displacement count
//! **compression positive**. Tension is a negative normal force.

/// Number of doubles in one bond state (`DEMBOND_STATE_LEN` in the header): 128 bytes, two cache
/// lines, which a batch over many bonds streams from memory.
pub const STATE_LEN: usize = 16;

/// The named layout of the state block. All fields are `f64`, so this struct has exactly the
/// layout of `[f64; STATE_LEN]` and a `double*` block can be viewed as one.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BondState {
    /// What made the block ([`tag`]): the law, a fingerprint of the law parameters it was created
    /// with, and a magic that tells a block filled by `create` from one that was not. Every entry
    /// compares it with the parameters it is called with, in one compare.
    pub tag: f64,
    /// Normal force F_n (N), compression positive.
    pub force_normal: f64,
    /// Shear force F_s (N), a vector in the tangent plane; 2D uses component 0 only.
    pub force_shear: [f64; 3],
    /// Normal approach since creation plus the geometric overlap at creation (m), compression
    /// positive. After breakage the bond acts as a frictional contact where this is positive.
    pub approach: f64,
    /// Damage variable D_f of Eq. (9), in [0, 1]; the paper's state for progressive softening.
    pub damage: f64,
    /// 0 while intact, 1 once broken.
    pub broken: f64,
    /// Tensile strength S_n of this bond, as a force (N).
    pub strength_normal: f64,
    /// Shear strength S_s of this bond, as a force (N).
    pub strength_shear: f64,
    /// Bond area A (m²) fixed at creation (2R̄t in 2D, πR̄² for spheres, or the host's own): the
    /// area that turned the strengths σ into forces; the fracture work A·g_f (J), the energy a
    /// full breakage dissipates (Eq. (12)), is this times the law's g_f.
    pub area: f64,
    /// Fracture energy dissipated by the normal spring so far (J) (g_n·A of Table 1).
    pub dissipated_normal: f64,
    /// Fracture energy dissipated by the shear spring so far (J) (g_s·A of Table 1).
    pub dissipated_shear: f64,
    /// Frictional work (J): Coulomb sliding after breakage, and the μF_n part of shear softening
    /// under compression (section 2.4).
    pub friction_work: f64,
    /// Approach (m) at which the intact bond carries no normal force: min(overlap at creation, 0).
    /// A damaged bond never pushes harder than K_n·(approach − this), the intact bond's force.
    pub approach_reference: f64,
    /// Plastic approach (m): the approach at which a damaged bond's normal spring carries no force,
    /// its plastic displacement of Eq. (11) on the normal. Equal to `approach_reference` at
    /// creation; moved only when softening scales the forces (Eq. (17)), never by crack closure,
    /// so a bond unloaded past it and reloaded finds its force again where it left it.
    pub approach_plastic: f64,
}

const _: () = assert!(std::mem::size_of::<BondState>() == STATE_LEN * 8);

/// The tag of a block made by `create` for the law `law_id` (1, 2 or 3) with parameters whose
/// fingerprint is `fingerprint` (its low 44 bits are kept): the integer
/// 2^52 + fingerprint·2^8 + MAGIC·2^2 + law_id, exact as a double (every double in
/// [2^52, 2^53) is an integer). A zeroed or overwritten block is almost never of this form.
pub fn tag(law_id: u32, fingerprint: u64) -> f64 {
    let bits =
        (1u64 << 52) | (fingerprint & FINGERPRINT_MASK) << 8 | TAG_MAGIC << 2 | law_id as u64;
    bits as f64
}

/// The law id and the fingerprint of a tag made by [`tag`]; None for any other value.
pub fn read_tag(tag: f64) -> Option<(u32, u64)> {
    let inside = (TWO_52..2.0 * TWO_52).contains(&tag);
    let t = (tag as u64).wrapping_sub(1 << 52);
    (inside && (t >> 2) & 0x3f == TAG_MAGIC).then_some(((t & 3) as u32, t >> 8))
}

/// 2^52 as a double.
const TWO_52: f64 = (1u64 << 52) as f64;
/// The six bits that mark a tag.
const TAG_MAGIC: u64 = 0b10_1101;
/// The fingerprint's bits in a tag.
const FINGERPRINT_MASK: u64 = (1 << 44) - 1;
const _: () = assert!(std::mem::align_of::<BondState>() == std::mem::align_of::<f64>());

impl BondState {
    /// View a raw block of [`STATE_LEN`] doubles as a state.
    pub fn from_slice(block: &[f64; STATE_LEN]) -> &BondState {
        // SAFETY: BondState is repr(C), made only of f64, with size STATE_LEN*8 and f64 alignment.
        unsafe { &*(block as *const [f64; STATE_LEN] as *const BondState) }
    }

    /// Mutable view of a raw block of [`STATE_LEN`] doubles.
    pub fn from_slice_mut(block: &mut [f64; STATE_LEN]) -> &mut BondState {
        // SAFETY: as in `from_slice`.
        unsafe { &mut *(block as *mut [f64; STATE_LEN] as *mut BondState) }
    }

    /// The state as a raw block of doubles (what a host stores).
    pub fn as_array(&self) -> &[f64; STATE_LEN] {
        // SAFETY: as in `from_slice`.
        unsafe { &*(self as *const BondState as *const [f64; STATE_LEN]) }
    }

    /// Whether the bond is broken.
    pub fn is_broken(&self) -> bool {
        self.broken != 0.0
    }

    /// Magnitude |F_s| of the shear force (N).
    pub fn shear_magnitude(&self) -> f64 {
        let [x, y, z] = self.force_shear;
        (x * x + y * y + z * z).sqrt()
    }

    /// Total fracture energy dissipated so far (J).
    pub fn dissipated(&self) -> f64 {
        self.dissipated_normal + self.dissipated_shear
    }
}

/// Slot indices of the state block, for hosts that read a value directly (exported to the header
/// as `DEMBOND_SLOT_*`), and the slots' keys (`dembond_state_slot_key`).
pub mod slot {
    use super::{BondState, STATE_LEN};
    use std::ffi::CStr;
    use std::mem::offset_of;
    macro_rules! slots {
        ($($name:ident, $field:ident;)*) => {
            $(
                #[doc = concat!("Slot of `BondState::", stringify!($field), "`.")]
                pub const $name: usize = offset_of!(BondState, $field) / 8;
            )*
            /// Each named slot's index and key, in slot order (the shear force's first slot
            /// only: its components are `force_shear` + 0, 1, 2).
            pub const KEYS: &[(usize, &CStr)] = &[
                $(($name, {
                    // SAFETY: a literal with one NUL, at its end.
                    unsafe { CStr::from_bytes_with_nul_unchecked(concat!(stringify!($field), "\0").as_bytes()) }
                }),)*
            ];
        };
    }
    slots! {
        TAG, tag;
        FORCE_NORMAL, force_normal;
        FORCE_SHEAR, force_shear;
        APPROACH, approach;
        DAMAGE, damage;
        BROKEN, broken;
        STRENGTH_NORMAL, strength_normal;
        STRENGTH_SHEAR, strength_shear;
        AREA, area;
        DISSIPATED_NORMAL, dissipated_normal;
        DISSIPATED_SHEAR, dissipated_shear;
        FRICTION_WORK, friction_work;
        APPROACH_REFERENCE, approach_reference;
        APPROACH_PLASTIC, approach_plastic;
    }

    /// The key of slot `index`: the field's name, with `_1` and `_2` for the shear force's
    /// second and third components. None past the block.
    pub fn key(index: usize) -> Option<&'static CStr> {
        match index {
            i if i == FORCE_SHEAR + 1 => Some(c"force_shear_1"),
            i if i == FORCE_SHEAR + 2 => Some(c"force_shear_2"),
            i if i < STATE_LEN => KEYS.iter().find(|(s, _)| *s == i).map(|(_, k)| *k),
            _ => None,
        }
    }

    /// The slot of a key ([`key`]).
    pub fn from_key(key: &str) -> Option<usize> {
        (0..STATE_LEN).find(|&i| self::key(i).is_some_and(|k| k.to_bytes() == key.as_bytes()))
    }
}
