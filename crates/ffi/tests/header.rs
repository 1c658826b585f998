//! `include/steerfeel.h` is what cbindgen generates from this crate now: the test regenerates it and
//! fails on any difference. `STEERFEEL_BLESS=1` rewrites the checked-in header instead.

use std::path::Path;

#[test]
fn the_checked_in_header_is_what_cbindgen_generates() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let bindings = cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = crate_dir.join("include/steerfeel.h");
    if std::env::var_os("STEERFEEL_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    // The header declares every exported function (a sanity check that the generation saw them).
    for f in [
        "steerfeel_controller_new_from_toml",
        "steerfeel_controller_new_for_vehicle",
        "steerfeel_controller_step",
        "steerfeel_controller_reset",
        "steerfeel_controller_free",
        "steerfeel_last_error",
    ] {
        assert!(generated.contains(f), "generated header lacks {f}");
    }
    assert!(
        checked_in == generated,
        "{} is stale: regenerate it with STEERFEEL_BLESS=1 cargo test -p steerfeel-ffi --test header",
        path.display()
    );
}
