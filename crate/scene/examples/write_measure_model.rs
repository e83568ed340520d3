//! Writes the models `cargo xtask measure` opens in physcam and in the three.js peer:
//! - a torus knot of about 120 k triangles (the size of Khronos' 2CylinderEngine) on a plinth, one
//!   mesh and one material each;
//! - a CAD-like assembly of about 120 k triangles as a CAD export has them: 340 parts, each its own
//!   node, mesh and material, in 34 sub-assemblies (where per-mesh and per-material costs show).
//!
//! `cargo run -p physcam-scene --example write_measure_model -- KNOT.glb [CAD.glb]`.
#![allow(missing_docs)]

use glam::Vec3;
use physcam_scene::{GlbBuilder, Place, Shape};

fn write(out: &str, glb: &[u8]) -> std::io::Result<()> {
    if let Some(dir) = std::path::Path::new(out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(out, glb)?;
    println!("wrote {out}");
    Ok(())
}

fn knot() -> Vec<u8> {
    let mut b = GlbBuilder::new();
    let bronze = b.material("bronze", [0.8, 0.48, 0.2, 1.0], None);
    let stone = b.material("stone", [0.7, 0.7, 0.66, 1.0], None);
    let knot = b.mesh("knot", &Shape::torus_knot(1.0, 0.18, 2.0, 3.0, 2000, 30), bronze);
    let plinth = b.mesh("plinth", &Shape::cuboid(Vec3::new(2.5, 1.0, 2.5)), stone);
    let k = b.node("knot", Some(knot), Place::at(Vec3::new(0.0, 2.4, 0.0)), &[]);
    let p = b.node("plinth", Some(plinth), Place::at(Vec3::new(0.0, 0.5, 0.0)), &[]);
    b.finish(&[k, p])
}

fn cad() -> Vec<u8> {
    const GROUPS: usize = 34;
    const PARTS: usize = 10;
    let mut b = GlbBuilder::new();
    let mut groups = Vec::new();
    for g in 0..GROUPS {
        let mut parts = Vec::new();
        for i in 0..PARTS {
            let n = g * PARTS + i;
            // A colour of its own per part, as CAD exports give each body its material.
            let hue = n as f32 * 0.618_034 % 1.0;
            let rgba = [0.35 + 0.5 * hue, 0.4 + 0.4 * (1.0 - hue), 0.45 + 0.3 * (hue * 7.0 % 1.0), 1.0];
            let material = b.material(&format!("part {n}"), rgba, None);
            // Spheres, cylinders and small knots: 340 parts, about 120 k triangles.
            let shape = match n % 3 {
                0 => Shape::sphere(0.25, 18, 12),
                1 => Shape::cylinder(0.2, 0.6, 56),
                _ => Shape::torus_knot(0.22, 0.05, 2.0, 3.0, 60, 4),
            };
            let mesh = b.mesh(&format!("part {n}"), &shape, material);
            let at = Vec3::new((i % 5) as f32 * 0.7, 0.4 + (i / 5) as f32 * 0.7, 0.0);
            parts.push(b.node(&format!("part {n}"), Some(mesh), Place::at(at), &[]));
        }
        let at = Vec3::new((g % 6) as f32 * 4.0 - 10.0, 0.0, (g / 6) as f32 * 2.0 - 5.0);
        groups.push(b.node(&format!("sub-assembly {g}"), None, Place::at_yaw(at, g as f32 * 0.3), &parts));
    }
    let root = b.node("assembly", None, Place::at(Vec3::ZERO), &groups);
    b.finish(&[root])
}

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "dist/measure/knot.glb".to_owned());
    write(&out, &knot())?;
    if let Some(cad_out) = args.next() {
        write(&cad_out, &cad())?;
    }
    Ok(())
}
