// Tells the tests which target they run on, so that they can find a C compiler for it with `cc`,
// and gives the shared library its versioned soname on Linux: `libdembond.so.N` with N the
// `DEMBOND_ABI_VERSION` of the ffi module (src/ffi/mod.rs or src/ffi.rs, read from the source, so
// that a bump of the ABI moves the soname with it; scripts/install.sh installs it under that name).
use std::path::Path;

fn main() {
    let target = std::env::var("TARGET").unwrap_or_default();
    println!("cargo:rustc-env=DEMBOND_TARGET={target}");
    println!("cargo:rerun-if-changed=build.rs");

    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() != Ok("linux") {
        return;
    }
    let (ffi, abi) = ["src/ffi/mod.rs", "src/ffi.rs"]
        .into_iter()
        .find_map(|path| Some((path, abi_version(&std::fs::read_to_string(path).ok()?)?)))
        .expect("src/ffi/mod.rs or src/ffi.rs defines `pub const DEMBOND_ABI_VERSION: u32 = N;`");
    println!("cargo:rerun-if-changed={ffi}");
    let soname = format!("libdembond.so.{abi}");
    println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,{soname}");
    link_soname_in_profile_dir(&soname);
}

/// The N of `pub const DEMBOND_ABI_VERSION: u32 = N;`.
fn abi_version(source: &str) -> Option<u32> {
    source.lines().find_map(|line| {
        let rest = line
            .trim()
            .strip_prefix("pub const DEMBOND_ABI_VERSION: u32 =")?;
        rest.trim()
            .strip_suffix(';')?
            .trim()
            .replace('_', "")
            .parse()
            .ok()
    })
}

/// A host linked in the build tree with `-L target/release -ldembond` records the soname as its
/// DT_NEEDED, so the loader looks for `libdembond.so.N` there: give it the link
/// `target/<profile>/libdembond.so.N -> libdembond.so`, as an install would. OUT_DIR is
/// `<target>/<profile>/build/dembond-<hash>/out`; nothing is written outside the profile dir.
fn link_soname_in_profile_dir(soname: &str) {
    let Some(out_dir) = std::env::var_os("OUT_DIR") else {
        return;
    };
    let Some(profile_dir) = Path::new(&out_dir).ancestors().nth(3) else {
        return;
    };
    if !profile_dir.join("build").is_dir() {
        return;
    }
    let points_here =
        |p: &Path| std::fs::read_link(p).is_ok_and(|t| t == Path::new("libdembond.so"));
    // A link left by an earlier ABI version would be a second, wrong name for this library.
    for entry in std::fs::read_dir(profile_dir)
        .into_iter()
        .flatten()
        .flatten()
    {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name.starts_with("libdembond.so.") && name != soname && points_here(&entry.path()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
    let link = profile_dir.join(soname);
    if points_here(&link) {
        return;
    }
    let _ = std::fs::remove_file(&link);
    #[cfg(unix)]
    let _ = std::os::unix::fs::symlink("libdembond.so", &link);
}
