//! The committed header `capi/include/grasp_kernel.h` is what cbindgen
//! generates from `capi/src` now. `GK_WRITE_HEADER=1` writes it instead
//! (`scripts/capi-header.sh`).
#![allow(clippy::expect_used)]

use std::path::Path;

fn generate() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    String::from_utf8(out).expect("the header is UTF-8")
}

#[test]
fn committed_header_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/grasp_kernel.h");
    let fresh = generate();
    if std::env::var_os("GK_WRITE_HEADER").is_some() {
        std::fs::write(&path, &fresh).expect("write the header");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "capi/include/grasp_kernel.h differs from a fresh cbindgen generation; \
         regenerate it with scripts/capi-header.sh and commit it"
    );
}
