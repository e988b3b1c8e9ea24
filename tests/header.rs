//! The committed C header must be what cbindgen generates from the sources today.

use std::path::Path;

#[test]
fn committed_header_is_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let generated = String::from_utf8(generated).expect("utf-8 header");
    let path = root.join("include/dembond.h");
    if std::env::var_os("DEMBOND_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write include/dembond.h");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/dembond.h is stale: regenerate it with `DEMBOND_BLESS=1 cargo test --test header`"
    );
}
