//! Writes the model `cargo xtask measure` opens in physcam and in the three.js peer: a torus knot
//! of about 120 k triangles (the size of Khronos' 2CylinderEngine) on a plinth.
//! `cargo run -p physcam-scene --example write_measure_model -- OUT.glb`.
#![allow(missing_docs)]

use glam::Vec3;
use physcam_scene::{GlbBuilder, Place, Shape};

fn main() -> std::io::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "dist/measure/knot.glb".to_owned());
    let mut b = GlbBuilder::new();
    let bronze = b.material("bronze", [0.8, 0.48, 0.2, 1.0], None);
    let stone = b.material("stone", [0.7, 0.7, 0.66, 1.0], None);
    let knot = b.mesh("knot", &Shape::torus_knot(1.0, 0.18, 2.0, 3.0, 2000, 30), bronze);
    let plinth = b.mesh("plinth", &Shape::cuboid(Vec3::new(2.5, 1.0, 2.5)), stone);
    let k = b.node("knot", Some(knot), Place::at(Vec3::new(0.0, 2.4, 0.0)), &[]);
    let p = b.node("plinth", Some(plinth), Place::at(Vec3::new(0.0, 0.5, 0.0)), &[]);
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, b.finish(&[k, p]))?;
    println!("wrote {out}");
    Ok(())
}
