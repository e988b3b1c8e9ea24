//! Helpers shared by the integration tests of every crate of the workspace (the members'
//! tests include this file by path).
#![allow(dead_code)]

use dembond::api::{Geometry, LawParams};
use dembond::laws::LawKind;

/// The paper's tables (reference/paper_data.toml, a copy of the transcription in shared/).
pub fn paper() -> toml::Table {
    let text = include_str!("../../reference/paper_data.toml");
    text.parse().expect("paper_data.toml parses")
}

/// Section 3.1 parameters for a law.
pub fn section31(kind: LawKind) -> (LawParams, Geometry) {
    (
        LawParams::new(kind, 33e9, 16.5e9, 35e3, 35e3, 0.5, 25.0),
        Geometry::disk_2d(5e-3, 5e-3, 1.0),
    )
}

/// Bit-exact copy of a state block, for "untouched" checks.
pub fn bits(state: &[f64]) -> Vec<u64> {
    state.iter().map(|v| v.to_bits()).collect()
}

/// The cargo output folder of this test build (target/debug or target/release).
pub fn target_dir() -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>")
        .to_path_buf()
}

/// The workspace root (where `include/` and `c_examples/` are), from this crate's manifest.
pub fn workspace_root() -> std::path::PathBuf {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    here.ancestors()
        .find(|d| d.join("include").join("dembond.h").exists())
        .expect("the workspace root holds include/dembond.h")
        .to_path_buf()
}

/// Compile a C file of `c_examples/` against the static library with the flags the project
/// promises (`-std=c99 -Wall -Wextra -Werror`), returning the executable.
pub fn build_c_example(name: &str) -> std::path::PathBuf {
    let root = workspace_root();
    let target = env!("DEMBOND_TARGET");
    let compiler = cc::Build::new()
        .target(target)
        .host(target)
        .opt_level(2)
        .cargo_metadata(false)
        .get_compiler();
    let lib = static_library();
    let out = target_dir().join(format!("c_{name}"));
    let status = compiler
        .to_command()
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"])
        .arg("-I")
        .arg(root.join("include"))
        .arg(root.join("c_examples").join(format!("{name}.c")))
        .arg(&lib)
        .args([
            "-lgcc_s",
            "-lutil",
            "-lrt",
            "-lpthread",
            "-lm",
            "-ldl",
            "-lc",
            "-o",
        ])
        .arg(&out)
        .status()
        .expect("the C compiler runs");
    assert!(
        status.success(),
        "{name}.c compiles with -std=c99 -Wall -Wextra -Werror"
    );
    out
}

/// Build (if needed) and return the root crate's static library of this profile: `cargo test`
/// builds only the rlib, so ask cargo for the staticlib and cdylib too.
pub fn static_library() -> std::path::PathBuf {
    let dir = target_dir();
    let release = dir.file_name().is_some_and(|n| n == "release");
    let mut cargo = std::process::Command::new(env!("CARGO"));
    cargo
        .args(["build", "-p", "dembond", "--lib", "--quiet"])
        .current_dir(workspace_root());
    if release {
        cargo.arg("--release");
    }
    let status = cargo.status().expect("cargo runs");
    assert!(status.success(), "cargo build --lib");
    let lib = dir.join("libdembond.a");
    assert!(lib.exists(), "{} is built", lib.display());
    lib
}
