//! The materials test scene (`web/tests/fixtures/materials.glb`): every glTF material feature
//! physcam shades, laid out like Khronos' MetalRoughSpheres, for the side-by-side comparison with
//! three.js and for native tests of the material reader.

use std::f32::consts::FRAC_PI_2;

use glam::{Quat, Vec3};
use serde_json::json;

use crate::builder::GlbBuilder;
use crate::shape::{Place, Shape};

/// An RGBA PNG of `size × size` pixels from `pixel(x, y)`.
#[must_use]
pub fn rgba_png(size: u32, pixel: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    crate::builder::png(image::RgbaImage::from_fn(size, size, |x, y| image::Rgba(pixel(x, y))).into())
}

/// A tangent-space normal map of 4 × 4 round bumps (hemispheres), and its occlusion (darker in
/// the creases between bumps).
fn bumps() -> (Vec<u8>, Vec<u8>) {
    let size = 128;
    let cell = size / 4;
    let bump = |x: u32, y: u32| {
        let (u, v) = ((x % cell) as f32 / cell as f32 * 2.0 - 1.0, (y % cell) as f32 / cell as f32 * 2.0 - 1.0);
        let r2 = u * u + v * v;
        if r2 < 0.8 { Vec3::new(u, -v, (1.0 - r2).max(0.0).sqrt()).normalize() } else { Vec3::Z }
    };
    let normal = rgba_png(size, |x, y| {
        let n = bump(x, y) * 0.5 + 0.5;
        [(n.x * 255.0) as u8, (n.y * 255.0) as u8, (n.z * 255.0) as u8, 255]
    });
    let occlusion = rgba_png(size, |x, y| {
        let ao = (bump(x, y).z * 0.6 + 0.4).min(1.0);
        let g = (ao * 255.0) as u8;
        [g, g, g, 255]
    });
    (normal, occlusion)
}

/// The materials scene: metal and dielectric spheres from smooth to rough; a normal- and
/// occlusion-mapped box; an emissive panel (KHR_materials_emissive_strength); an alpha-masked,
/// double-sided grille seen from behind; a blended glass box; a checker panel under
/// KHR_texture_transform and a clamped / mirrored sampler; a camera node "materials" framing it all.
#[must_use]
pub fn materials_glb() -> Vec<u8> {
    let mut b = GlbBuilder::new();
    b.use_extension("KHR_materials_emissive_strength", false);
    b.use_extension("KHR_texture_transform", false);
    let mut roots = vec![b.camera("materials", Vec3::new(0.0, 1.6, 6.5), Vec3::new(0.0, 1.2, 0.0))];
    let floor = b.material("floor", [0.35, 0.36, 0.38, 1.0], None);
    let g = b.mesh("floor", &Shape::ground(20.0, 1.0), floor);
    roots.push(b.node("floor", Some(g), Place::at(Vec3::ZERO), &[]));
    let sphere = Shape::sphere(0.4, 48, 24);
    for (row, (y, color, metallic)) in [(2.3, [1.0, 0.78, 0.34, 1.0], 1.0), (1.35, [0.75, 0.08, 0.06, 1.0], 0.0)].into_iter().enumerate() {
        for k in 0..5 {
            let roughness = [0.05, 0.25, 0.5, 0.75, 1.0][k];
            let m = b.material_json(json!({
                "name": format!("{} roughness {roughness}", if row == 0 { "gold" } else { "red plastic" }),
                "pbrMetallicRoughness": { "baseColorFactor": color, "metallicFactor": metallic, "roughnessFactor": roughness },
            }));
            let mesh = b.mesh("sphere", &sphere, m);
            roots.push(b.node("sphere", Some(mesh), Place::at(Vec3::new(-2.0 + k as f32, y, 0.0)), &[]));
        }
    }
    let (normal, occlusion) = bumps();
    let (nt, ot) = (b.texture(&normal), b.texture(&occlusion));
    let bumpy = b.material_json(json!({
        "name": "bumpy", "normalTexture": { "index": nt, "scale": 1.0 }, "occlusionTexture": { "index": ot, "strength": 1.0 },
        "pbrMetallicRoughness": { "baseColorFactor": [0.6, 0.62, 0.66, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.45 },
    }));
    let stripes = b.texture(&rgba_png(64, |_, y| if (y / 8) % 2 == 0 { [255, 255, 255, 255] } else { [40, 40, 40, 255] }));
    let glow = b.material_json(json!({
        "name": "glow", "emissiveFactor": [1.0, 0.45, 0.1], "emissiveTexture": { "index": stripes },
        "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 3.0 } },
        "pbrMetallicRoughness": { "baseColorFactor": [0.05, 0.05, 0.05, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9 },
    }));
    let holes = b.texture(&rgba_png(64, |x, y| {
        let hole = (x % 16 < 10) && (y % 16 < 10);
        [60, 150, 90, if hole { 0 } else { 255 }]
    }));
    let grille = b.material_json(json!({
        "name": "grille", "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": true,
        "pbrMetallicRoughness": { "baseColorTexture": { "index": holes }, "metallicFactor": 0.0, "roughnessFactor": 0.6 },
    }));
    let glass = b.material_json(json!({
        "name": "glass", "alphaMode": "BLEND",
        "pbrMetallicRoughness": { "baseColorFactor": [0.3, 0.55, 0.95, 0.35], "metallicFactor": 0.0, "roughnessFactor": 0.1 },
    }));
    let checker = b.texture(&crate::builder::checker_png(2, 16, [230, 230, 230], [30, 60, 160]));
    // Clamped along u (the last column stretches), mirrored along v, nearest when magnified.
    b.sample_with(checker, json!({ "wrapS": 33071, "wrapT": 33648, "magFilter": 9728, "minFilter": 9987 }));
    let tiled = b.material_json(json!({
        "name": "tiled",
        "pbrMetallicRoughness": { "baseColorTexture": { "index": checker, "extensions": {
            "KHR_texture_transform": { "scale": [3.0, 3.0], "rotation": 0.4, "offset": [0.25, 0.0] } } },
            "metallicFactor": 0.0, "roughnessFactor": 0.7 },
    }));
    let cube = Shape::cuboid(Vec3::splat(0.7));
    let panel = Shape::ground(0.8, 1.0); // a square facing +y, stood up below
    let standing = |at: Vec3, toward_camera: bool| Place {
        at,
        rotation: Quat::from_rotation_x(if toward_camera { FRAC_PI_2 } else { -FRAC_PI_2 }),
        scale: Vec3::ONE,
    };
    let items = [
        (b.mesh("bumpy box", &cube, bumpy), Place::at(Vec3::new(-2.5, 0.35, 0.6))),
        (b.mesh("glow panel", &panel, glow), standing(Vec3::new(-1.25, 0.45, 0.6), true)),
        // Faces away from the camera: only double-sidedness shows it.
        (b.mesh("grille", &panel, grille), standing(Vec3::new(0.0, 0.45, 0.6), false)),
        (b.mesh("glass box", &cube, glass), Place::at(Vec3::new(1.25, 0.35, 0.6))),
        (b.mesh("tiled panel", &panel, tiled), standing(Vec3::new(2.5, 0.45, 0.6), true)),
    ];
    for (mesh, place) in items {
        roots.push(b.node("item", Some(mesh), place, &[]));
    }
    b.finish(&roots)
}
