//! The read-only entries a host uses besides update: a bond's constants, its curve in a
//! direction (against the closed forms of sections 2.2–2.3 and 3.1), and the one table of names
//! (laws, inversion methods, state slots).

mod common;

use dembond::api::{BondProperties, DirectionLimits, LawParams, Status};
use dembond::ffi::*;
use dembond::laws::{InversionMethod, LawKind};
use dembond::state::slot;
use std::ffi::{CStr, CString};

fn created(kind: LawKind) -> (LawParams, [f64; DEMBOND_STATE_LEN]) {
    let (p, g) = common::section31(kind);
    let mut state = [0.0; DEMBOND_STATE_LEN];
    assert_eq!(dembond_bond_create(&p, &g, state.as_mut_ptr()), Status::Ok);
    (p, state)
}

/// Section 3.1: S_n = S_s = 35 kN, K_n = 33 GN/m, K_s = 16.5 GN/m, A = 2·5 mm·1 m, g_f = 25 N/m.
const S: f64 = 35e3;
const KN: f64 = 33e9;
const KS: f64 = 16.5e9;
const WORK: f64 = 0.01 * 25.0;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-14 * b.abs()
}

#[test]
fn properties_are_the_constants_of_creation() {
    for kind in LawKind::all() {
        let (p, s) = created(kind);
        let mut r = BondProperties::default();
        assert_eq!(dembond_bond_properties(&p, s.as_ptr(), &mut r), Status::Ok);
        let work = if kind.softens() { WORK } else { 0.0 };
        assert_eq!((r.strength_normal, r.strength_shear), (S, S));
        assert_eq!((r.area, r.fracture_work), (0.01, work));
        assert_eq!((r.law, r.broken), (kind as u32, 0));
        assert_eq!(s[DEMBOND_SLOT_AREA], 0.01);
    }
}

/// K_α of Eq. (6), S_α of Eq. (8) (the contact bond's rectangle), u_e = S_α/K_α, and u_f: Eq. (14)
/// u_f = S_α/(2K_α) + A·g_f/S_α for the exponential law, 2A·g_f/S_α for the linear one.
#[test]
fn the_curve_in_a_direction_is_the_closed_form() {
    for alpha_deg in [0.0f64, 30.0, 45.0, 60.0, 90.0] {
        let a = alpha_deg.to_radians();
        let (c, s) = (a.cos(), a.sin());
        let k = 1.0 / (c * c / KN + s * s / KS);
        let ellipse = S * S / (S * S * s * s + S * S * c * c).sqrt();
        for kind in LawKind::all() {
            let (p, st) = created(kind);
            let mut r = DirectionLimits::default();
            assert_eq!(
                dembond_bond_direction(&p, st.as_ptr(), a, &mut r),
                Status::Ok
            );
            let strength = match kind {
                LawKind::ContactBond => (S / c).min(S / s),
                _ => ellipse,
            };
            let u_e = strength / k;
            let (u_f, g) = match kind {
                LawKind::ContactBond => (u_e, 0.5 * strength * u_e),
                LawKind::LinearSoftening => (2.0 * WORK / strength, WORK),
                LawKind::ExponentialSoftening => (0.5 * u_e + WORK / strength, WORK),
            };
            let got = [
                r.stiffness,
                r.strength,
                r.elastic_limit,
                r.softening_limit,
                r.fracture_energy,
            ];
            let want = [k, strength, u_e, u_f, g];
            for (name, (x, y)) in ["K", "S", "u_e", "u_f", "G"]
                .iter()
                .zip(got.iter().zip(want))
            {
                assert!(
                    close(*x, y),
                    "{kind:?} at {alpha_deg}°: {name} {x} against {y}"
                );
            }
            assert_eq!(r.alpha, a);
        }
    }
    let (p, st) = created(LawKind::ExponentialSoftening);
    let mut r = DirectionLimits::default();
    for bad in [-0.1, 2.0, f64::NAN] {
        assert_eq!(
            dembond_bond_direction(&p, st.as_ptr(), bad, &mut r),
            Status::InvalidParameter
        );
    }
}

fn key(ptr: *const std::ffi::c_char) -> Option<String> {
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) }.to_str().unwrap().to_owned())
}

#[test]
fn every_name_has_one_key_that_reads_back() {
    for kind in LawKind::all() {
        let k = key(dembond_law_kind_key(kind as u32)).unwrap();
        assert_eq!(k, kind.key());
        for spelling in [k.clone(), k.replace('_', "-")] {
            let c = CString::new(spelling).unwrap();
            let mut id = 0;
            assert_eq!(dembond_law_kind_from_key(c.as_ptr(), &mut id), Status::Ok);
            assert_eq!(id, kind as u32);
        }
    }
    for method in InversionMethod::all() {
        let k = key(dembond_inversion_method_key(method as u32)).unwrap();
        assert_eq!(k, method.key());
        let c = CString::new(k).unwrap();
        let mut id = 99;
        assert_eq!(
            dembond_inversion_method_from_key(c.as_ptr(), &mut id),
            Status::Ok
        );
        assert_eq!(id, method as u32);
    }
    assert_eq!(key(dembond_law_kind_key(0)), None);
    assert_eq!(key(dembond_inversion_method_key(5)), None);
    let unknown = CString::new("paper").unwrap();
    let mut id = 0;
    assert_eq!(
        dembond_inversion_method_from_key(unknown.as_ptr(), &mut id),
        Status::InvalidParameter
    );
    assert_eq!(
        dembond_law_kind_from_key(unknown.as_ptr(), &mut id),
        Status::UnknownLaw
    );
    assert_eq!(
        dembond_law_kind_from_key(std::ptr::null(), &mut id),
        Status::NullPointer
    );
    // Every slot of the block has a key, each key names one slot, and the header's constants are
    // the slots of the state's fields.
    let mut keys = vec![];
    for i in 0..DEMBOND_STATE_LEN {
        let k = key(dembond_state_slot_key(i)).unwrap_or_else(|| panic!("slot {i} has a key"));
        let c = CString::new(k.clone()).unwrap();
        let mut back = usize::MAX;
        assert_eq!(
            dembond_state_slot_from_key(c.as_ptr(), &mut back),
            Status::Ok
        );
        assert_eq!(back, i, "{k}");
        keys.push(k);
    }
    assert_eq!(key(dembond_state_slot_key(DEMBOND_STATE_LEN)), None);
    for (name, index) in [
        ("damage", DEMBOND_SLOT_DAMAGE),
        ("area", DEMBOND_SLOT_AREA),
        ("tag", DEMBOND_SLOT_TAG),
        ("force_shear", DEMBOND_SLOT_FORCE_SHEAR),
        ("force_shear_2", DEMBOND_SLOT_FORCE_SHEAR + 2),
    ] {
        assert_eq!(keys[index], name);
    }
    assert_eq!(slot::KEYS.len() + 2, DEMBOND_STATE_LEN);
}
