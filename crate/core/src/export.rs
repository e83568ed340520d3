//! A take's camera path as glTF 2.0 (`.glb`): one camera node animated by translation and rotation
//! channels at the take's own sample times, which Blender's and three.js's importers play.

use physcam_dynamics::take::Take;
use serde_json::json;

use crate::camera::FOV_Y;

/// The `.glb` bytes of `take`'s path: a perspective camera (the viewer's vertical field of view)
/// on a node named after the take, with a linear animation. glTF stores `f32`, so times and
/// positions are rounded to single precision; samples whose rounded times do not increase are
/// dropped (glTF requires strictly increasing times).
#[must_use]
pub fn take_glb(take: &Take) -> Vec<u8> {
    let mut times: Vec<f32> = Vec::with_capacity(take.path.len());
    let mut translations: Vec<f32> = Vec::new();
    let mut rotations: Vec<f32> = Vec::new();
    for s in &take.path {
        let t = s.t as f32;
        if times.last().is_some_and(|&last| t <= last) {
            continue;
        }
        times.push(t);
        translations.extend(s.position.to_array().map(|x| x as f32));
        let q = s.orientation.normalize();
        rotations.extend([q.x, q.y, q.z, q.w].map(|x| x as f32)); // glTF order: x, y, z, w
    }
    let n = times.len();
    let mut bin: Vec<u8> = Vec::with_capacity(n * 32);
    for x in times.iter().chain(&translations).chain(&rotations) {
        bin.extend_from_slice(&x.to_le_bytes());
    }
    let (t_len, p_len, r_len) = (n * 4, n * 12, n * 16);
    let bounds = |values: &[f32], stride: usize| -> (Vec<f32>, Vec<f32>) {
        let mut lo = vec![f32::INFINITY; stride];
        let mut hi = vec![f32::NEG_INFINITY; stride];
        for chunk in values.chunks(stride) {
            for (i, v) in chunk.iter().enumerate() {
                lo[i] = lo[i].min(*v);
                hi[i] = hi[i].max(*v);
            }
        }
        (lo, hi)
    };
    let (t_min, t_max) = bounds(&times, 1);
    let (p_min, p_max) = bounds(&translations, 3);
    let name = if take.name.trim().is_empty() { "physcam take".to_owned() } else { take.name.clone() };
    let first_t: Vec<f32> = translations.get(0..3).map_or(vec![0.0; 3], <[f32]>::to_vec);
    let first_r: Vec<f32> = rotations.get(0..4).map_or(vec![0.0, 0.0, 0.0, 1.0], <[f32]>::to_vec);
    let doc = json!({
        "asset": { "version": "2.0", "generator": "physcam" },
        "scene": 0,
        "scenes": [{ "name": name, "nodes": [0] }],
        "nodes": [{ "name": name, "camera": 0, "translation": first_t, "rotation": first_r }],
        "cameras": [{ "type": "perspective", "name": name, "perspective": { "yfov": FOV_Y, "znear": 0.01 } }],
        "buffers": [{ "byteLength": bin.len() }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": t_len },
            { "buffer": 0, "byteOffset": t_len, "byteLength": p_len },
            { "buffer": 0, "byteOffset": t_len + p_len, "byteLength": r_len },
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": n, "type": "SCALAR", "min": t_min, "max": t_max },
            { "bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3", "min": p_min, "max": p_max },
            { "bufferView": 2, "componentType": 5126, "count": n, "type": "VEC4" },
        ],
        "animations": [{
            "name": name,
            "samplers": [
                { "input": 0, "output": 1, "interpolation": "LINEAR" },
                { "input": 0, "output": 2, "interpolation": "LINEAR" },
            ],
            "channels": [
                { "sampler": 0, "target": { "node": 0, "path": "translation" } },
                { "sampler": 1, "target": { "node": 0, "path": "rotation" } },
            ],
        }],
    });
    physcam_scene::glb(&doc, &bin)
}
