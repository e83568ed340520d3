//! Writes the browser tests' glTF fixtures to `web/tests/fixtures/`:
//! `cargo run -p physcam-scene --example write_test_fixtures`.
#![allow(missing_docs)]

use glam::Vec3;
use physcam_scene::{GlbBuilder, Place, Shape};

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new("web/tests/fixtures");
    std::fs::create_dir_all(dir)?;
    let mut b = GlbBuilder::new();
    let m = b.material("orange", [1.0, 0.5, 0.1, 1.0], None);
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::new(0.02, 0.01, 0.03)), m);
    let n = b.node("part", Some(mesh), Place::at(Vec3::ZERO), &[]);
    // A 3 cm part as .gltf JSON with an external buffer, to check loading from a URL and scaling.
    let mut doc = b.json(&[n]);
    doc["buffers"][0]["uri"] = serde_json::json!("part.bin");
    std::fs::write(dir.join("part.gltf"), serde_json::to_string_pretty(&doc).unwrap_or_default())?;
    std::fs::write(dir.join("part.bin"), b.bin())?;
    // A large terrain-like slab as .glb: 1 km across.
    let mut t = GlbBuilder::new();
    let m = t.material("terrain", [0.4, 0.5, 0.3, 1.0], None);
    let mesh = t.mesh("slab", &Shape::cuboid(Vec3::new(1000.0, 20.0, 1000.0)), m);
    let n = t.node("terrain", Some(mesh), Place::at(Vec3::new(0.0, -10.0, 0.0)), &[]);
    std::fs::write(dir.join("terrain.glb"), t.finish(&[n]))?;
    // A box with a vertex 1e20 m out: its size would overflow f32, so it is refused.
    let mut f = GlbBuilder::new();
    let m = f.material("far", [0.8, 0.8, 0.8, 1.0], None);
    let mesh = f.mesh("far", &Shape::cuboid(Vec3::ONE), m);
    let n = f.node("far", Some(mesh), Place::at(Vec3::new(1e20, 0.0, 0.0)), &[]);
    std::fs::write(dir.join("far.glb"), f.finish(&[n]))?;
    // Not glTF at all, and a .glb cut in half.
    std::fs::write(dir.join("malformed.glb"), b"glTF\x02\x00\x00\x00garbage that is not a glb")?;
    let whole = physcam_scene::default_scene_glb();
    std::fs::write(dir.join("truncated.glb"), &whole[..whole.len() / 2])?;
    // Every material feature physcam shades, for the comparison with three.js.
    std::fs::write(dir.join("materials.glb"), physcam_scene::materials_glb())?;
    println!("wrote fixtures to {}", dir.display());
    Ok(())
}
