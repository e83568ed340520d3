//! Parses the WGSL the renderer uses (the scene's, the sky's, egui's) with naga and writes each
//! module as naga IR (postcard) to `OUT_DIR`: the WebGL2 build hands these to wgpu
//! (`src/prebuilt.rs`) instead of WGSL, so the browser runs no WGSL parser.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::var("OUT_DIR").map(std::path::PathBuf::from).unwrap_or_default();
    let shaders: [(&str, &[&str]); 3] = [
        ("scene", &["shaders/common.wgsl", "shaders/scene.wgsl"]),
        ("sky", &["shaders/common.wgsl", "shaders/sky.wgsl"]),
        ("egui", &["patches/egui-wgpu/src/egui.wgsl"]),
    ];
    for (name, parts) in shaders {
        let mut source = String::new();
        for part in parts {
            let path = root.join(part);
            println!("cargo:rerun-if-changed={}", path.display());
            match std::fs::read_to_string(&path) {
                Ok(text) => source.push_str(&text),
                Err(e) => panic!("{}: {e}", path.display()),
            }
        }
        let module = match naga::front::wgsl::parse_str(&source) {
            Ok(m) => m,
            Err(e) => panic!("{name}: {}", e.emit_to_string(&source)),
        };
        let bytes = match postcard::to_allocvec(&module) {
            Ok(b) => b,
            Err(e) => panic!("{name}: naga IR could not be written: {e}"),
        };
        if let Err(e) = std::fs::write(out.join(format!("{name}.naga")), bytes) {
            panic!("{name}: {e}");
        }
    }
}
