//! Writes the embedded default scene: `cargo run -p physcam-scene --example write_default_scene`.
#![allow(missing_docs)]

fn main() -> std::io::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "web/assets/default.glb".to_owned());
    let glb = physcam_scene::default_scene_glb();
    std::fs::write(&path, &glb)?;
    println!("wrote {path}: {} bytes", glb.len());
    Ok(())
}
