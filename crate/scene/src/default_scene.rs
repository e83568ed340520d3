//! The embedded default scene: what the viewer shows before any file, made with the writer.

use std::f32::consts::{PI, TAU};

use glam::{Quat, Vec3};

use crate::builder::GlbBuilder;
use crate::shape::{Place, Shape};

/// The default scene's ground texture, `checker_png(8, 8, [118, 140, 96], [104, 126, 84])` as
/// committed (a test checks), so the viewer builds the scene without linking a PNG encoder.
pub const GRASS_PNG: &[u8] = include_bytes!("../assets/grass.png");

/// [`GRASS_PNG`] decoded: the same 64 × 64 checkerboard made directly (a test checks), so the
/// viewer shows the default scene without linking a PNG decoder (the page decodes with the browser's).
#[must_use]
pub fn grass_texture() -> crate::Texture {
    let ([a, b], cell): ([[u8; 3]; 2], u32) = ([[118, 140, 96], [104, 126, 84]], 8);
    let size = 8 * cell;
    let rgba = (0..size * size)
        .flat_map(|i| {
            let (x, y) = (i % size, i / size);
            let [r, g, b] = if (x / cell + y / cell).is_multiple_of(2) { a } else { b };
            [r, g, b, 255]
        })
        .collect();
    crate::Texture { width: size, height: size, rgba }
}

/// [`default_scene_glb`] as a scene, made without writing and reading the file ([`GlbBuilder::scene`];
/// a test checks it equals the file loaded), its ground texture [`grass_texture`] (no image decoder).
///
/// # Errors
/// None in practice: the scene is made here (the error is the reader's, should it change).
pub fn default_scene() -> Result<crate::Scene, crate::SceneError> {
    let (b, roots) = default_scene_document();
    b.scene(&roots, &mut grass_decoder)
}

/// Decodes the default scene's one image, [`GRASS_PNG`], without a PNG decoder.
///
/// # Errors
/// For any other image.
pub fn grass_decoder(_: usize, encoded: &[u8]) -> Result<crate::Texture, String> {
    if encoded == GRASS_PNG { Ok(grass_texture()) } else { Err("the default scene has only the grass texture".into()) }
}

/// The embedded default scene: a textured ground, an open-air gallery to walk through, a torus-knot
/// sculpture on a plinth to inspect close up, a ring of columns, and towers far away. About 120 m
/// across; the sculpture is at the origin.
#[must_use]
pub fn default_scene_glb() -> Vec<u8> {
    let (b, roots) = default_scene_document();
    b.finish(&roots)
}

/// The default scene's document and its root nodes.
fn default_scene_document() -> (GlbBuilder, Vec<usize>) {
    let mut b = GlbBuilder::new();
    let ground_m = b.material("ground", [1.0, 1.0, 1.0, 1.0], Some(GRASS_PNG));
    let stone = b.material("stone", [0.72, 0.70, 0.66, 1.0], None);
    let wall = b.material("wall", [0.86, 0.82, 0.74, 1.0], None);
    let bronze = b.material_json(serde_json::json!({
        "name": "bronze",
        "pbrMetallicRoughness": { "baseColorFactor": [0.80, 0.50, 0.24, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.35 },
    }));
    let tower_colors = [[0.30, 0.42, 0.62, 1.0], [0.62, 0.30, 0.28, 1.0], [0.35, 0.55, 0.38, 1.0], [0.55, 0.50, 0.30, 1.0]];
    let tower_m: Vec<usize> = tower_colors.iter().enumerate().map(|(i, c)| b.material(&format!("tower {i}"), *c, None)).collect();
    let marker = b.material("marker", [0.9, 0.9, 0.2, 1.0], None);

    // Viewpoints at eye height (1.6 m) but one, the first where the view starts: the gallery's doorway
    // with the sculpture inside and the colonnade around, at the scale a visitor sees it.
    let mut roots = vec![
        b.camera("gallery doorway", Vec3::new(0.0, 1.6, 13.0), Vec3::new(0.0, 1.3, 0.0)),
        b.camera("inside the gallery", Vec3::new(3.5, 1.6, 4.0), Vec3::new(0.0, 1.1, 0.0)),
        b.camera("colonnade", Vec3::new(15.0, 1.6, 15.0), Vec3::new(0.0, 2.0, 0.0)),
        // Level, 6 m up, 19 m of open air from the nearest tower's face: room to fly fast and
        // stop (the lesson's viscosity-field step).
        b.camera("before a tower", Vec3::new(33.94, 6.0, 12.0), Vec3::new(33.94, 6.0, 33.94)),
        b.camera("overview", Vec3::new(0.0, 30.0, 62.0), Vec3::new(0.0, 0.0, 0.0)),
    ];
    let g = b.mesh("ground", &Shape::ground(120.0, 30.0), ground_m);
    roots.push(b.node("ground", Some(g), Place::at(Vec3::ZERO), &[]));

    // Sculpture on a plinth at the origin.
    let plinth = b.mesh("plinth", &Shape::cuboid(Vec3::new(1.2, 1.0, 1.2)), stone);
    let knot = b.mesh("sculpture", &Shape::torus_knot(0.5, 0.09, 2.0, 3.0, 256, 16), bronze);
    let k = b.node("sculpture", Some(knot), Place::at(Vec3::new(0.0, 1.0, 0.0)), &[]);
    roots.push(b.node("plinth", Some(plinth), Place::at(Vec3::new(0.0, 0.5, 0.0)), &[k]));

    // Gallery: four walls around the plinth, each with a doorway, no roof.
    let long = b.mesh("wall segment", &Shape::cuboid(Vec3::new(4.5, 4.0, 0.3)), wall);
    let lintel = b.mesh("lintel", &Shape::cuboid(Vec3::new(3.0, 1.2, 0.3)), wall);
    let mut gallery = Vec::new();
    for side in 0..4 {
        let yaw = side as f32 * PI / 2.0;
        let rot = Quat::from_rotation_y(yaw);
        for x in [-3.75f32, 3.75] {
            let at = rot * Vec3::new(x, 2.0, 6.0);
            gallery.push(b.node("wall", Some(long), Place::at_yaw(at, yaw), &[]));
        }
        gallery.push(b.node("lintel", Some(lintel), Place::at_yaw(rot * Vec3::new(0.0, 3.4, 6.0), yaw), &[]));
    }
    roots.push(b.node("gallery", None, Place::at(Vec3::ZERO), &gallery));

    // Ring of columns.
    let column = b.mesh("column", &Shape::cylinder(0.4, 6.0, 24), stone);
    let cap = b.mesh("capital", &Shape::cuboid(Vec3::new(1.1, 0.3, 1.1)), stone);
    let mut ring = Vec::new();
    for i in 0..12 {
        let a = TAU * i as f32 / 12.0;
        let c = b.node("capital", Some(cap), Place::at(Vec3::new(0.0, 6.15, 0.0)), &[]);
        ring.push(b.node("column", Some(column), Place::at(Vec3::new(20.0 * a.cos(), 0.0, 20.0 * a.sin())), &[c]));
    }
    roots.push(b.node("colonnade", None, Place::at(Vec3::ZERO), &ring));

    // Markers: small spheres and boxes scattered at middle distance.
    let ball = b.mesh("ball", &Shape::sphere(0.5, 24, 12), marker);
    let crate_mesh = b.mesh("crate", &Shape::cuboid(Vec3::splat(1.0)), tower_m[3]);
    for i in 0..10 {
        let a = 1.3 + i as f32 * 0.61;
        let r = 11.0 + (i % 3) as f32 * 3.0;
        let (mesh, y) = if i % 2 == 0 { (ball, 0.5) } else { (crate_mesh, 0.5) };
        roots.push(b.node("marker", Some(mesh), Place::at_yaw(Vec3::new(r * a.cos(), y, r * a.sin()), a), &[]));
    }

    // Towers far away, for a sense of depth and a target to fly to.
    for (i, (dist, height)) in [(48.0f32, 24.0f32), (55.0, 36.0), (44.0, 18.0), (58.0, 30.0)].iter().enumerate() {
        let a = PI / 4.0 + i as f32 * PI / 2.0;
        let tower = b.mesh("tower", &Shape::cuboid(Vec3::new(5.0, *height, 5.0)), tower_m[i]);
        roots.push(b.node("tower", Some(tower), Place::at(Vec3::new(dist * a.cos(), height / 2.0, dist * a.sin())), &[]));
    }
    (b, roots)
}
