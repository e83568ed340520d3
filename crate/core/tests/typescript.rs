//! `web/physcam.d.ts` is what `examples/page_types.rs` makes from `web/page/api.d.ts` and the page's
//! Rust types: a change to either without regenerating it fails here.
#![allow(missing_docs, clippy::unwrap_used)]

#[test]
fn the_committed_declarations_are_the_rust_types() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let api = std::fs::read_to_string(root.join("web/page/api.d.ts")).unwrap();
    let committed = std::fs::read_to_string(root.join("web/physcam.d.ts")).unwrap();
    let made = physcam_core::typescript::page_declarations(&api);
    assert!(
        committed == made,
        "web/physcam.d.ts differs from the Rust types: regenerate it with `cargo run -p physcam-core --example page_types`"
    );
}

#[test]
fn every_value_type_is_declared_with_the_page_names() {
    let decls = physcam_core::typescript::value_declarations();
    for name in ["PageState", "PageCamera", "PagePlayback", "PageMotion", "MotionCalibration", "PanePlace", "PageLayout", "Viewpoint"] {
        assert!(decls.contains(&format!("type {name} = ")), "{name} is declared:\n{decls}");
    }
    // The page's camelCase names, and counts as numbers (not BigInts).
    assert!(decls.contains("angularVelocity: [number, number, number]"), "{decls}");
    assert!(decls.contains("takeSerial: number"), "{decls}");
    assert!(!decls.contains("bigint"), "{decls}");
}
