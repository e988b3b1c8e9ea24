// Tells the tests which target they run on, so that they can find a C compiler for it with `cc`.
fn main() {
    let target = std::env::var("TARGET").unwrap_or_default();
    println!("cargo:rustc-env=DEMBOND_TARGET={target}");
    println!("cargo:rerun-if-changed=build.rs");
}
