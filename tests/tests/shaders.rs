//! Every shader in `shaders/` parses and validates with naga, so CI needs no GPU. `common.wgsl` is
//! prepended to each, as the renderer does.
#![allow(missing_docs, clippy::unwrap_used)]

use naga::valid::{Capabilities, ValidationFlags, Validator};

#[test]
fn every_shader_validates() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../shaders");
    let common = std::fs::read_to_string(format!("{dir}/common.wgsl")).unwrap();
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "wgsl") || path.ends_with("common.wgsl") {
            continue;
        }
        let source = common.clone() + &std::fs::read_to_string(&path).unwrap();
        let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        // WebGL2 is the weakest target: validate without extra capabilities.
        Validator::new(ValidationFlags::all(), Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
        let also: &[&str] = match path.file_name().and_then(|n| n.to_str()) {
            Some("scene.wgsl") => &["fs_opaque"],
            Some("sky.wgsl") => &["fs_behind"],
            _ => &[],
        };
        for ep in ["vs_main", "fs_main"].iter().chain(also) {
            assert!(module.entry_points.iter().any(|e| e.name == *ep), "{}: no {ep}", path.display());
        }
        count += 1;
    }
    assert!(count >= 2, "found {count} shaders");
}
