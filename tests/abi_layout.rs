//! ABI stability: the committed header, the Rust types and the table frozen for this ABI version
//! (tests/data/abi_v<N>.txt) agree on the version, the state length, every enum value, and the
//! size and field offsets of every public struct. Changing any of them without a new ABI version
//! (and a new table) fails here.

mod common;

use dembond::api::{AreaKind, Geometry, LawParams, Response, Status, StrengthUnit, ABI_VERSION};
use dembond::ffi::*;
use dembond::laws::{InversionMethod, LawKind};
use std::collections::BTreeMap;
use std::mem::{offset_of, size_of};

fn parse(text: &str) -> BTreeMap<String, u64> {
    text.lines()
        .filter_map(|l| {
            let (k, v) = l.rsplit_once(' ')?;
            Some((k.to_string(), v.parse().ok()?))
        })
        .collect()
}

fn rust_side() -> BTreeMap<String, u64> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: usize| {
        m.insert(k.to_string(), v as u64);
    };
    put("DEMBOND_ABI_VERSION", DEMBOND_ABI_VERSION as usize);
    put("dembond_abi_version()", dembond_abi_version() as usize);
    put("DEMBOND_STATE_LEN", DEMBOND_STATE_LEN);
    put("DEMBOND_SLOT_FORCE_NORMAL", DEMBOND_SLOT_FORCE_NORMAL);
    put("DEMBOND_SLOT_FORCE_SHEAR", DEMBOND_SLOT_FORCE_SHEAR);
    put("DEMBOND_SLOT_DAMAGE", DEMBOND_SLOT_DAMAGE);
    put("DEMBOND_SLOT_BROKEN", DEMBOND_SLOT_BROKEN);
    put(
        "DEMBOND_SLOT_DISSIPATED_NORMAL",
        DEMBOND_SLOT_DISSIPATED_NORMAL,
    );
    put(
        "DEMBOND_SLOT_DISSIPATED_SHEAR",
        DEMBOND_SLOT_DISSIPATED_SHEAR,
    );
    put("DEMBOND_SLOT_FRICTION_WORK", DEMBOND_SLOT_FRICTION_WORK);
    put(
        "DEMBOND_LAW_KIND_CONTACT_BOND",
        LawKind::ContactBond as usize,
    );
    put(
        "DEMBOND_LAW_KIND_LINEAR_SOFTENING",
        LawKind::LinearSoftening as usize,
    );
    put(
        "DEMBOND_LAW_KIND_EXPONENTIAL_SOFTENING",
        LawKind::ExponentialSoftening as usize,
    );
    for (m, name) in InversionMethod::all().iter().zip([
        "PAPER",
        "PAPER_FROM_ESTIMATE",
        "LOG_NEWTON",
        "LAMBERT_W",
        "PAPER_FROM_FORCE",
    ]) {
        put(&format!("DEMBOND_INVERSION_METHOD_{name}"), *m as usize);
    }
    put("DEMBOND_STRENGTH_UNIT_FORCE", StrengthUnit::Force as usize);
    put(
        "DEMBOND_STRENGTH_UNIT_STRESS",
        StrengthUnit::Stress as usize,
    );
    put("DEMBOND_AREA_KIND_DISK2D", AreaKind::Disk2d as usize);
    put("DEMBOND_AREA_KIND_SPHERE", AreaKind::Sphere as usize);
    put("DEMBOND_AREA_KIND_GIVEN", AreaKind::Given as usize);
    let names = [
        "OK",
        "NULL_POINTER",
        "UNKNOWN_LAW",
        "INVALID_PARAMETER",
        "INVALID_GEOMETRY",
        "SNAP_BACK",
        "NON_FINITE_INPUT",
        "INVALID_STATE",
        "LAW_MISMATCH",
        "PANIC",
    ];
    for (s, name) in Status::all().iter().zip(names) {
        put(&format!("DEMBOND_STATUS_{name}"), *s as i32 as usize);
    }
    put("sizeof(DembondStatus)", size_of::<Status>());
    macro_rules! fields {
        ($c:literal, $t:ty, $($f:ident),*) => {
            put(concat!("sizeof(", $c, ")"), size_of::<$t>());
            $( put(concat!("offsetof(", $c, ".", stringify!($f), ")"), offset_of!($t, $f)); )*
        };
    }
    fields!(
        "DembondLawParams",
        LawParams,
        law,
        strength_unit,
        kn,
        ks,
        tensile_strength,
        shear_strength,
        friction,
        fracture_energy,
        newton_tolerance,
        newton_max_iterations,
        inversion
    );
    fields!(
        "DembondGeometry",
        Geometry,
        radius_1,
        radius_2,
        area_kind,
        reserved,
        thickness,
        area,
        overlap
    );
    fields!(
        "DembondResponse",
        Response,
        force_normal,
        force_shear,
        damage,
        elastic_energy,
        dissipated_normal,
        dissipated_shear,
        friction_work,
        stiffness_normal,
        stiffness_shear,
        broken,
        newton_iterations,
        newton_fallback,
        reserved
    );
    m
}

#[test]
fn header_rust_and_the_frozen_table_agree() {
    let exe = common::build_c_example("abi_layout");
    let out = std::process::Command::new(&exe)
        .output()
        .expect("abi_layout runs");
    assert!(out.status.success());
    let c = parse(&String::from_utf8(out.stdout).unwrap());
    let rust = rust_side();
    let table_path = format!(
        "{}/tests/data/abi_v{ABI_VERSION}.txt",
        env!("CARGO_MANIFEST_DIR")
    );
    let table = parse(&std::fs::read_to_string(&table_path).unwrap_or_else(|_| {
        panic!("no frozen table {table_path}: a new ABI version needs its own table")
    }));
    assert_eq!(c.len(), 68, "every fact printed");
    assert_eq!(c, rust, "the header (C) and the Rust types agree");
    assert_eq!(
        c, table,
        "the ABI changed without a new DEMBOND_ABI_VERSION: bump it and freeze a new table"
    );
}
