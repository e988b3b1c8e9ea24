//! ABI stability: the committed header, the Rust types and the table frozen for this ABI version
//! (tests/data/abi_v<N>.txt) agree on the version, the state length, every enum value, and the
//! size and field offsets of every public struct. Changing any of them without a new ABI version
//! (and a new table) fails here.

mod common;

use dembond::api::{
    AreaKind, BondProperties, DirectionLimits, Geometry, LawParams, Response, Status, StrengthUnit,
    ABI_VERSION,
};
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

/// The constants: version, state length and slots, enum values.
fn constants(put: &mut impl FnMut(&str, usize)) {
    put("DEMBOND_ABI_VERSION", DEMBOND_ABI_VERSION as usize);
    put("dembond_abi_version()", dembond_abi_version() as usize);
    put("DEMBOND_STATE_LEN", DEMBOND_STATE_LEN);
    let slots = [
        ("TAG", DEMBOND_SLOT_TAG),
        ("FORCE_NORMAL", DEMBOND_SLOT_FORCE_NORMAL),
        ("FORCE_SHEAR", DEMBOND_SLOT_FORCE_SHEAR),
        ("APPROACH", DEMBOND_SLOT_APPROACH),
        ("DAMAGE", DEMBOND_SLOT_DAMAGE),
        ("BROKEN", DEMBOND_SLOT_BROKEN),
        ("STRENGTH_NORMAL", DEMBOND_SLOT_STRENGTH_NORMAL),
        ("STRENGTH_SHEAR", DEMBOND_SLOT_STRENGTH_SHEAR),
        ("DISSIPATED_NORMAL", DEMBOND_SLOT_DISSIPATED_NORMAL),
        ("DISSIPATED_SHEAR", DEMBOND_SLOT_DISSIPATED_SHEAR),
        ("FRICTION_WORK", DEMBOND_SLOT_FRICTION_WORK),
        ("APPROACH_REFERENCE", DEMBOND_SLOT_APPROACH_REFERENCE),
        ("APPROACH_PLASTIC", DEMBOND_SLOT_APPROACH_PLASTIC),
        ("AREA", DEMBOND_SLOT_AREA),
    ];
    for (name, slot) in slots {
        put(&format!("DEMBOND_SLOT_{name}"), slot);
    }
    let newton = DEMBOND_NEWTON_DEFAULT_MAX_ITERATIONS as usize;
    put("DEMBOND_NEWTON_DEFAULT_MAX_ITERATIONS", newton);
    put(
        "DEMBOND_NEWTON_MAX_ITERATIONS",
        DEMBOND_NEWTON_MAX_ITERATIONS as usize,
    );
    for kind in LawKind::all() {
        let name = kind.key().to_uppercase();
        put(&format!("DEMBOND_LAW_KIND_{name}"), kind as usize);
    }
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
        "PARAMETER_MISMATCH",
    ];
    assert_eq!(names.len(), Status::all().len());
    for (s, name) in Status::all().iter().zip(names) {
        put(&format!("DEMBOND_STATUS_{name}"), *s as i32 as usize);
    }
    put("sizeof(DembondStatus)", size_of::<Status>());
}

/// sizeof and the field offsets of every public struct.
fn layouts(put: &mut impl FnMut(&str, usize)) {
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
        newton_relative_tolerance,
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
        status
    );
    fields!(
        "DembondBondProperties",
        BondProperties,
        strength_normal,
        strength_shear,
        area,
        fracture_work,
        law,
        broken
    );
    fields!(
        "DembondDirectionLimits",
        DirectionLimits,
        alpha,
        stiffness,
        strength,
        elastic_limit,
        softening_limit,
        fracture_energy
    );
}

fn rust_side() -> BTreeMap<String, u64> {
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: usize| {
        m.insert(k.to_string(), v as u64);
    };
    constants(&mut put);
    layouts(&mut put);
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
    assert_eq!(c.len(), rust.len(), "every fact printed");
    assert_eq!(c, rust, "the header (C) and the Rust types agree");
    assert_eq!(
        c, table,
        "the ABI changed without a new DEMBOND_ABI_VERSION: bump it and freeze a new table"
    );
}
