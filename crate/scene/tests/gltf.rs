//! glTF loading on good and bad files.
#![allow(missing_docs, clippy::unwrap_used)]

use std::collections::HashMap;

use base64::Engine as _;
use glam::Vec3;
use physcam_scene::{GlbBuilder, Place, Shape, checker_png, default_scene_glb, external_uris, load, load_with};

fn one_box(at: Vec3) -> (GlbBuilder, usize) {
    let mut b = GlbBuilder::new();
    let m = b.material("red", [1.0, 0.0, 0.0, 1.0], None);
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let n = b.node("box", Some(mesh), Place::at(at), &[]);
    (b, n)
}

/// The same document as `.gltf` JSON with the buffer as a data URI (or an external name).
fn as_gltf(b: &GlbBuilder, roots: &[usize], uri: Option<&str>) -> Vec<u8> {
    let mut doc = b.json(roots);
    let data = format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(b.bin()));
    doc["buffers"][0]["uri"] = serde_json::json!(uri.map_or(data, str::to_owned));
    doc.to_string().into_bytes()
}

#[test]
fn the_committed_default_scene_is_current() {
    let committed = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/assets/default.glb")).unwrap();
    assert!(committed == default_scene_glb(), "regenerate: cargo run -p physcam-scene --example write_default_scene");
}

#[test]
fn default_scene_loads_with_texture_and_sensible_bounds() {
    let s = load(&default_scene_glb()).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(s.triangle_count() > 5_000, "{}", s.triangle_count());
    assert_eq!(s.textures.len(), 1);
    assert_eq!(s.textures[0].rgba.len(), 64 * 64 * 4);
    assert!(s.materials.iter().any(|m| m.base_color_texture.map(|t| t.texture) == Some(0)));
    let d = s.bounds.diagonal();
    assert!((100.0..250.0).contains(&d), "diagonal {d}");
    // The sculpture sits on a plinth at the origin: close to it, far from the towers.
    assert!(s.distance(Vec3::new(0.0, 1.0, 1.5)) < 1.5);
    assert!(s.distance(Vec3::new(0.0, 50.0, 0.0)) > 10.0);
}

#[test]
fn node_transforms_compose() {
    let mut b = GlbBuilder::new();
    let m = b.material("m", [1.0; 4], None);
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let child = b.node("child", Some(mesh), Place::at(Vec3::new(0.0, 0.0, 5.0)), &[]);
    let parent = b.node("parent", None, Place::at_yaw(Vec3::new(10.0, 0.0, 0.0), std::f32::consts::FRAC_PI_2), &[child]);
    let s = load(&b.finish(&[parent])).unwrap();
    // Yawing +90° takes +z to +x: the child ends at x = 15.
    let c = s.bounds.center();
    assert!((c - Vec3::new(15.0, 0.0, 0.0)).length() < 1e-4, "{c}");
    assert!(s.distance(Vec3::new(15.0, 0.0, 0.0)) > 0.0 && s.distance(Vec3::new(15.0, 0.0, 0.0)) < 0.51);
}

#[test]
fn gltf_json_with_data_uri_loads() {
    let (b, n) = one_box(Vec3::new(1.0, 2.0, 3.0));
    let s = load(&as_gltf(&b, &[n], None)).unwrap();
    assert_eq!(s.triangle_count(), 12);
    assert_eq!(s.materials[s.meshes[0].material].base_color, [1.0, 0.0, 0.0, 1.0]);
    assert!((s.bounds.center() - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-5);
}

#[test]
fn external_buffers_are_listed_and_supplied() {
    let (b, n) = one_box(Vec3::ZERO);
    let file = as_gltf(&b, &[n], Some("box.bin"));
    assert_eq!(external_uris(&file).unwrap(), vec!["box.bin".to_owned()]);
    let err = load(&file).unwrap_err().to_string();
    assert!(err.contains("buffer 0 `box.bin` is an external file"), "{err}");
    let mut files = HashMap::new();
    files.insert("box.bin".to_owned(), b.bin());
    assert_eq!(load_with(&file, &files).unwrap().triangle_count(), 12);
}

#[test]
fn textures_decode_and_bad_images_only_warn() {
    let mut b = GlbBuilder::new();
    let png = checker_png(2, 2, [255, 0, 0], [0, 0, 255]);
    let m = b.material("checker", [1.0; 4], Some(&png));
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let n = b.node("n", Some(mesh), Place::at(Vec3::ZERO), &[]);
    let s = load(&b.finish(&[n])).unwrap();
    assert_eq!((s.textures[0].width, s.textures[0].height), (4, 4));
    assert_eq!(&s.textures[0].rgba[..4], &[255, 0, 0, 255]);
    // 4×4 → 2×2 → 1×1; the 1×1 level is the average of red and blue.
    let (levels, chain) = s.textures[0].mip_chain();
    assert_eq!(levels, 3);
    assert_eq!(chain.len(), (16 + 4 + 1) * 4);
    assert_eq!(&chain[chain.len() - 4..], &[128, 0, 128, 255]);

    let mut b = GlbBuilder::new();
    let m = b.material("broken", [1.0; 4], Some(b"not a png"));
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let n = b.node("n", Some(mesh), Place::at(Vec3::ZERO), &[]);
    let s = load(&b.finish(&[n])).unwrap();
    assert!(s.textures.is_empty());
    assert!(s.warnings[0].contains("image 0 skipped"), "{:?}", s.warnings);
}

fn error(bytes: &[u8]) -> String {
    load(bytes).unwrap_err().to_string()
}

#[test]
fn malformed_files_are_refused_with_a_reason() {
    assert_eq!(error(b""), "the file is empty");
    assert!(error(b"\x89PNG\r\n").starts_with("not a glTF 2.0 file"));
    assert!(error(b"{\"asset\": ").starts_with("malformed glTF JSON"), "{}", error(b"{\"asset\": "));
    assert!(error(br#"{"asset": {"version": "2.0"}}"#).contains("no triangle meshes"));
    let (b, n) = one_box(Vec3::ZERO);
    let glb = b.finish(&[n]);
    // Truncated binary.
    let e = error(&glb[..glb.len() / 2]);
    assert!(e.starts_with("malformed binary glTF (.glb)"), "{e}");
    // Corrupt the header's length field.
    let mut bad = glb.clone();
    bad[8..12].copy_from_slice(&1u32.to_le_bytes());
    assert!(error(&bad).starts_with("malformed binary glTF"), "{}", error(&bad));

    // An index out of range.
    let (b, n) = one_box(Vec3::ZERO);
    let mut doc = b.json(&[n]);
    let mut bin = b.bin();
    let idx_view = doc["accessors"][3]["bufferView"].as_u64().unwrap() as usize;
    let off = doc["bufferViews"][idx_view]["byteOffset"].as_u64().unwrap() as usize;
    bin[off..off + 4].copy_from_slice(&999u32.to_le_bytes());
    doc["buffers"][0]["uri"] =
        serde_json::json!(format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&bin)));
    let e = error(doc.to_string().as_bytes());
    assert!(e.contains("index 999 is out of range for 24 vertices"), "{e}");

    // A buffer view past the end of its buffer.
    let (b, n) = one_box(Vec3::ZERO);
    let mut doc = b.json(&[n]);
    doc["bufferViews"][0]["byteLength"] = serde_json::json!(1_000_000);
    doc["buffers"][0]["uri"] =
        serde_json::json!(format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(b.bin())));
    let e = error(doc.to_string().as_bytes());
    assert!(e.contains("past the end of buffer 0") || e.contains("malformed"), "{e}");

    // A non-base64 data URI.
    let (b, n) = one_box(Vec3::ZERO);
    let mut doc = b.json(&[n]);
    doc["buffers"][0]["uri"] = serde_json::json!("data:text/plain,hello");
    assert!(error(doc.to_string().as_bytes()).contains("only base64 data URIs"));
}

#[test]
fn random_bytes_never_panic() {
    let glb = default_scene_glb();
    let mut seed = 7u64;
    for _ in 0..300 {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let mut bytes = glb[..(seed as usize % 4096).min(glb.len())].to_vec();
        let pos = (seed >> 20) as usize % bytes.len().max(1);
        if let Some(b) = bytes.get_mut(pos) {
            *b ^= (seed >> 40) as u8 | 1;
        }
        let _ = load(&bytes);
    }
}

#[test]
fn a_vertex_beyond_the_flyable_extent_is_refused() {
    // A vertex at x = 1e20 m: the diagonal's square overflows f32 (the camera's home would be
    // NaN), so the file is refused with the reason first; a scene within 1e9 m still loads.
    for (at, ok) in [(1e20f32, false), (5e8, true)] {
        let mut b = GlbBuilder::new();
        let m = b.material("grey", [0.5, 0.5, 0.5, 1.0], None);
        let mesh = b.mesh("box", &Shape::cuboid(Vec3::splat(1.0)), m);
        let n = b.node("far", Some(mesh), Place::at(Vec3::new(at, 0.0, 0.0)), &[]);
        let result = load(&b.finish(&[n]));
        match result {
            Ok(s) => assert!(ok && s.bounds.diagonal().is_finite()),
            Err(e) => assert!(!ok && e.to_string().contains("beyond the 1e9 m physcam can fly"), "{e}"),
        }
    }
}

mod damaged {
    use physcam_scene::{GlbBuilder, Place, Shape, load};
    use proptest::prelude::*;

    fn small_glb() -> Vec<u8> {
        let mut b = GlbBuilder::new();
        let m = b.material("grey", [0.5, 0.5, 0.5, 1.0], None);
        let mesh = b.mesh("box", &Shape::cuboid(glam::Vec3::splat(1.0)), m);
        let n = b.node("box", Some(mesh), Place::at(glam::Vec3::ZERO), &[]);
        b.finish(&[n])
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        #[test]
        fn damaged_files_are_refused_in_one_line_or_load_finite(edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8), cut in any::<prop::sample::Index>()) {
            // Random bytes changed and the file cut short anywhere: never a panic; a refusal is one
            // line; what loads has finite bounds.
            // Most edits land in the JSON chunk (after the 20 bytes of headers), where the structure is.
            let mut bytes = small_glb();
            let json = u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]) as usize;
            for (k, (at, value)) in edits.iter().enumerate() {
                let i = if k % 4 == 3 { at.index(bytes.len()) } else { 20 + at.index(json) };
                bytes[i] = *value;
            }
            let len = bytes.len();
            for data in [&bytes[..], &bytes[..cut.index(len)]] {
                match load(data) {
                    Ok(scene) => prop_assert!(scene.bounds.diagonal().is_finite()),
                    Err(e) => {
                        let m = e.to_string();
                        prop_assert!(!m.contains('\n') && m.len() < 2000, "{m}");
                    }
                }
            }
        }
    }
}

#[test]
fn documents_the_gltf_crate_would_panic_on_are_refused() {
    // gltf 1.4 panics (index out of bounds, unreachable, unwrap) on these instead of reporting;
    // the loader checks them first and says what is wrong.
    let (b, n) = one_box(Vec3::ZERO);
    let gltf = String::from_utf8(as_gltf(&b, &[n], None)).unwrap();
    let cases = [
        (gltf.replacen("\"accessors\"", "\"accessorz\"", 1), "takes its positions from accessor 0, which does not exist (the file has 0)"),
        (gltf.replacen("\"componentType\":5125", "\"componentType\":5126", 1), "indices: accessor 3 holds Scalar of F32"),
        (
            gltf.replacen("\"asset\"", "\"images\":[{\"bufferView\":0}],\"asset\"", 1),
            "image 0 has neither a `uri` nor a buffer view with a `mimeType`",
        ),
    ];
    for (text, want) in cases {
        let e = load(text.as_bytes()).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
        assert!(!e.contains('\n'));
    }
}

#[test]
fn refusals_say_the_reason_first() {
    let (b, n) = one_box(Vec3::ZERO);
    let gltf = String::from_utf8(as_gltf(&b, &[n], None)).unwrap();
    for (ext, hint) in [
        ("KHR_draco_mesh_compression", "without mesh compression"),
        ("EXT_meshopt_compression", "without mesh compression"),
        ("KHR_texture_basisu", "PNG or JPEG"),
        ("EXT_other", ""),
    ] {
        let text = gltf.replacen("\"asset\"", &format!("\"extensionsRequired\":[\"{ext}\"],\"extensionsUsed\":[\"{ext}\"],\"asset\""), 1);
        let e = load(text.as_bytes()).unwrap_err().to_string();
        assert!(e.starts_with(&format!("the file uses {ext}, which physcam does not read")), "{e}");
        assert!(e.contains(hint), "{e}");
    }
    // Many validation problems: the first, then how many more, in one line.
    let broken = gltf.replace("\"bufferView\":", "\"bufferVew\":");
    let e = load(broken.as_bytes()).unwrap_err().to_string();
    assert!(e.starts_with("malformed glTF JSON: "), "{e}");
    assert!(e.len() < 300 && !e.contains('\n'), "{} bytes: {e}", e.len());
}

/// Camera nodes become the scene's viewpoints, in document order, at their world pose: the
/// default scene starts at eye height at the gallery's doorway, looking at the sculpture.
#[test]
fn camera_nodes_are_the_scenes_viewpoints() {
    let scene = load(&default_scene_glb()).unwrap();
    let names: Vec<&str> = scene.viewpoints.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["gallery doorway", "inside the gallery", "colonnade", "before a tower", "overview"]);
    let first = &scene.viewpoints[0];
    assert!((first.position - glam::Vec3::new(0.0, 1.6, 13.0)).length() < 1e-5);
    // Body −z toward the sculpture (0, 1.3, 0), +x to the right (the horizon level).
    let forward = first.rotation * glam::Vec3::NEG_Z;
    let toward = (glam::Vec3::new(0.0, 1.3, 0.0) - first.position).normalize();
    assert!(forward.dot(toward) > 0.9999, "{forward}");
    assert!((first.rotation * glam::Vec3::X).y.abs() < 1e-6);
    // A parent's transform applies: a camera under a moved node is moved with it.
    let mut b = GlbBuilder::new();
    let m = b.material("m", [1.0; 4], None);
    let mesh = b.mesh("box", &Shape::cuboid(glam::Vec3::ONE), m);
    let cam = b.camera("cam", glam::Vec3::new(0.0, 0.0, 5.0), glam::Vec3::ZERO);
    let parent = b.node("parent", Some(mesh), Place::at(glam::Vec3::new(10.0, 0.0, 0.0)), &[cam]);
    let scene = load(&b.finish(&[parent])).unwrap();
    assert!((scene.viewpoints[0].position - glam::Vec3::new(10.0, 0.0, 5.0)).length() < 1e-5);
}

/// A builder document's packed 4-byte accessor as stored (f32 values; u32 indices as their bits).
fn stored_f32(doc: &serde_json::Value, bin: &[u8], accessor: &serde_json::Value, comps: usize) -> Vec<f32> {
    let view = &doc["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let start = view["byteOffset"].as_u64().unwrap_or(0) as usize + accessor["byteOffset"].as_u64().unwrap_or(0) as usize;
    let count = accessor["count"].as_u64().unwrap() as usize;
    (0..count * comps).map(|i| f32::from_le_bytes(bin[start + 4 * i..start + 4 * i + 4].try_into().unwrap())).collect()
}

/// KHR_mesh_quantization: a box whose positions are normalized i16 (scaled back by the node, as
/// gltfpack writes them), normals normalized i8 and texture coordinates normalized u16 loads as the
/// float box. Normalized signed c maps to max(c/32767, −1) (glTF §3.11), so each coordinate is off
/// by at most half a step, s/(2·32767) for a scale s; normals by 1/(2·127) per component.
#[test]
fn quantized_attributes_load_as_their_float_values() {
    let (b, n) = one_box(Vec3::new(3.0, 0.0, 0.0));
    let float = load(&as_gltf(&b, &[n], None)).unwrap();
    let quantize = |declared: bool| {
        let mut doc = b.json(&[n]);
        let mut bin = b.bin();
        let prim = doc["meshes"][0]["primitives"][0].clone();
        let read = |accessor: &serde_json::Value, comps: usize| stored_f32(&doc, &bin, accessor, comps);
        let attribute = |name: &str| &doc["accessors"][prim["attributes"][name].as_u64().unwrap() as usize];
        let (positions, normals, uvs) = (read(attribute("POSITION"), 3), read(attribute("NORMAL"), 3), read(attribute("TEXCOORD_0"), 2));
        let scale = positions.iter().fold(0f32, |m, c| m.max(c.abs()));
        let mut add = |bytes: Vec<u8>, stride: usize, component: u32, kind: &str, count: usize| {
            while bin.len() % 4 != 0 {
                bin.push(0);
            }
            let offset = bin.len();
            bin.extend_from_slice(&bytes);
            let views = doc["bufferViews"].as_array_mut().unwrap();
            views.push(
                serde_json::json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len(), "byteStride": stride, "target": 34962}),
            );
            let view = views.len() - 1;
            let accessors = doc["accessors"].as_array_mut().unwrap();
            accessors.push(
                serde_json::json!({"bufferView": view, "componentType": component, "normalized": true, "type": kind, "count": count}),
            );
            accessors.len() - 1
        };
        let count = positions.len() / 3;
        // i16 VEC3 padded to 8 bytes, i8 VEC3 padded to 4, u16 VEC2 (4): vertex elements are 4-byte aligned.
        let p: Vec<u8> = positions
            .chunks(3)
            .flat_map(|v| {
                v.iter().map(|c| ((c / scale) * 32767.0).round() as i16).chain([0]).flat_map(i16::to_le_bytes).collect::<Vec<_>>()
            })
            .collect();
        let nrm: Vec<u8> =
            normals.chunks(3).flat_map(|v| v.iter().map(|c| (c * 127.0).round() as i8 as u8).chain([0]).collect::<Vec<_>>()).collect();
        let uv: Vec<u8> = uvs.iter().flat_map(|c| ((c.clamp(0.0, 1.0) * 65535.0).round() as u16).to_le_bytes()).collect();
        let (pa, na, ua) = (add(p, 8, 5122, "VEC3", count), add(nrm, 4, 5120, "VEC3", count), add(uv, 4, 5123, "VEC2", count));
        // POSITION needs its bounds, in the stored (normalized) values.
        doc["accessors"][pa]["min"] = serde_json::json!([-1.0, -1.0, -1.0]);
        doc["accessors"][pa]["max"] = serde_json::json!([1.0, 1.0, 1.0]);
        let attributes = &mut doc["meshes"][0]["primitives"][0]["attributes"];
        attributes["POSITION"] = serde_json::json!(pa);
        attributes["NORMAL"] = serde_json::json!(na);
        attributes["TEXCOORD_0"] = serde_json::json!(ua);
        doc["nodes"][n]["scale"] = serde_json::json!([scale, scale, scale]);
        doc["buffers"][0]["byteLength"] = serde_json::json!(bin.len());
        if declared {
            doc["extensionsUsed"] = serde_json::json!(["KHR_mesh_quantization"]);
            doc["extensionsRequired"] = serde_json::json!(["KHR_mesh_quantization"]);
        }
        let data = format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&bin));
        doc["buffers"][0]["uri"] = serde_json::json!(data);
        (doc.to_string().into_bytes(), scale, uvs)
    };
    let (bytes, scale, uvs) = quantize(true);
    let q = load(&bytes).unwrap();
    assert_eq!(q.triangle_count(), float.triangle_count());
    let step = scale / 32767.0;
    for (a, b) in q.meshes[0].positions.iter().zip(&float.meshes[0].positions) {
        assert!((Vec3::from(*a) - Vec3::from(*b)).abs().max_element() <= step * 0.51 + 1e-6, "{a:?} vs {b:?}");
    }
    for (a, b) in q.meshes[0].normals.iter().zip(&float.meshes[0].normals) {
        assert!(Vec3::from(*a).dot(Vec3::from(*b)) > 0.999, "{a:?} vs {b:?}");
    }
    for (a, b) in q.meshes[0].uvs.iter().flatten().zip(uvs.iter()) {
        assert!((a - b.clamp(0.0, 1.0)).abs() <= 0.51 / 65535.0, "{a} vs {b}");
    }
    assert!((q.bounds.min - float.bounds.min).abs().max_element() <= step);
    assert!((q.bounds.max - float.bounds.max).abs().max_element() <= step);
    // The same integers in a file that does not declare the extension: refused, saying why.
    let e = load(&quantize(false).0).unwrap_err().to_string();
    assert!(e.contains("which glTF allows only with KHR_mesh_quantization"), "{e}");
}

/// Packed accessors are read with one copy (`packed` in load.rs), others element by element by
/// gltf's iterator, the reference: the same box written packed (as the builder does: f32 attributes
/// back to back, u32 indices), interleaved in one strided view with u16 indices, with u8 indices,
/// and with its positions as a sparse accessor over zeros must load as the same scene, value for
/// value (both paths read the same little-endian f32 bits; no arithmetic differs).
#[test]
fn packed_strided_sparse_and_narrow_index_layouts_load_the_same_arrays() {
    let (b, n) = one_box(Vec3::new(0.5, 2.0, -1.0));
    let packed = load(&as_gltf(&b, &[n], None)).unwrap();
    let doc = b.json(&[n]);
    let bin = b.bin();
    let prim = doc["meshes"][0]["primitives"][0].clone();
    let floats = |accessor: &serde_json::Value, comps: usize| stored_f32(&doc, &bin, accessor, comps);
    let attribute = |name: &str| doc["accessors"][prim["attributes"][name].as_u64().unwrap() as usize].clone();
    let (positions, normals, uvs) =
        (floats(&attribute("POSITION"), 3), floats(&attribute("NORMAL"), 3), floats(&attribute("TEXCOORD_0"), 2));
    let index_accessor = &doc["accessors"][prim["indices"].as_u64().unwrap() as usize];
    let indices: Vec<u32> = floats(index_accessor, 1).iter().map(|f| f.to_bits()).collect();
    let count = positions.len() / 3;
    let position_bounds = (attribute("POSITION")["min"].clone(), attribute("POSITION")["max"].clone());
    // A document of one primitive from `views` (bytes, stride) and `accessors` over them.
    let write = |views: Vec<(Vec<u8>, Option<usize>)>, accessors: Vec<serde_json::Value>, attributes: serde_json::Value, index: usize| {
        let mut out = doc.clone();
        let mut data = Vec::new();
        let mut view_docs = Vec::new();
        for (bytes, stride) in views {
            data.resize(data.len().next_multiple_of(4), 0);
            let mut v = serde_json::json!({"buffer": 0, "byteOffset": data.len(), "byteLength": bytes.len()});
            if let Some(s) = stride {
                v["byteStride"] = serde_json::json!(s);
            }
            view_docs.push(v);
            data.extend_from_slice(&bytes);
        }
        out["bufferViews"] = serde_json::json!(view_docs);
        out["accessors"] = serde_json::json!(accessors);
        out["meshes"][0]["primitives"][0]["attributes"] = attributes;
        out["meshes"][0]["primitives"][0]["indices"] = serde_json::json!(index);
        out["buffers"][0]["byteLength"] = serde_json::json!(data.len());
        out["buffers"][0]["uri"] =
            serde_json::json!(format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&data)));
        load(out.to_string().as_bytes()).unwrap()
    };
    let le = |v: &[f32]| -> Vec<u8> { v.iter().flat_map(|f| f.to_le_bytes()).collect() };
    let accessor = |view: usize, offset: usize, component: u32, kind: &str| {
        let mut a = serde_json::json!({"bufferView": view, "byteOffset": offset, "componentType": component, "type": kind, "count": count});
        if kind == "VEC3" && offset == 0 {
            a["min"] = position_bounds.0.clone();
            a["max"] = position_bounds.1.clone();
        }
        a
    };
    let attributes = serde_json::json!({"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2});
    // Interleaved: position, normal, uv in one 32-byte stride; u16 indices.
    let interleaved: Vec<u8> = (0..count)
        .flat_map(|i| [le(&positions[3 * i..3 * i + 3]), le(&normals[3 * i..3 * i + 3]), le(&uvs[2 * i..2 * i + 2])].concat())
        .collect();
    let u16s: Vec<u8> = indices.iter().flat_map(|&i| u16::try_from(i).unwrap().to_le_bytes()).collect();
    let mut index_u16 = serde_json::json!({"bufferView": 1, "componentType": 5123, "type": "SCALAR", "count": indices.len()});
    let strided = write(
        vec![(interleaved, Some(32)), (u16s, None)],
        vec![accessor(0, 0, 5126, "VEC3"), accessor(0, 12, 5126, "VEC3"), accessor(0, 24, 5126, "VEC2"), index_u16.clone()],
        attributes.clone(),
        3,
    );
    assert_same_arrays(&strided, &packed);
    // Packed attributes in their own views; u8 indices.
    let u8s: Vec<u8> = indices.iter().map(|&i| u8::try_from(i).unwrap()).collect();
    let narrow = write(
        vec![(le(&positions), None), (le(&normals), None), (le(&uvs), None), (u8s, None)],
        vec![accessor(0, 0, 5126, "VEC3"), accessor(1, 0, 5126, "VEC3"), accessor(2, 0, 5126, "VEC2"), {
            index_u16["bufferView"] = serde_json::json!(3);
            index_u16["componentType"] = serde_json::json!(5121);
            index_u16
        }],
        attributes.clone(),
        3,
    );
    assert_same_arrays(&narrow, &packed);
    // Positions as a sparse accessor (no view: zeros) naming every vertex.
    let all: Vec<u8> = (0..count as u32).flat_map(u32::to_le_bytes).collect();
    let u32s: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    let mut sparse_positions = serde_json::json!({"componentType": 5126, "type": "VEC3", "count": count,
        "sparse": {"count": count, "indices": {"bufferView": 3, "componentType": 5125}, "values": {"bufferView": 0}}});
    sparse_positions["min"] = position_bounds.0.clone();
    sparse_positions["max"] = position_bounds.1.clone();
    let index_u32 = serde_json::json!({"bufferView": 4, "componentType": 5125, "type": "SCALAR", "count": indices.len()});
    let sparse = write(
        vec![(le(&positions), None), (le(&normals), None), (le(&uvs), None), (all, None), (u32s, None)],
        vec![sparse_positions, accessor(1, 0, 5126, "VEC3"), accessor(2, 0, 5126, "VEC2"), index_u32],
        attributes,
        3,
    );
    assert_same_arrays(&sparse, &packed);
}

fn assert_same_arrays(a: &physcam_scene::Scene, b: &physcam_scene::Scene) {
    assert_eq!(a.meshes.len(), b.meshes.len());
    for (x, y) in a.meshes.iter().zip(&b.meshes) {
        assert_eq!(x.positions, y.positions);
        assert_eq!(x.normals, y.normals);
        assert_eq!(x.uvs, y.uvs);
        assert_eq!(x.indices, y.indices);
    }
}

/// A compressed `.gltf` (Draco placeholders: accessors without buffer views) still lists the files
/// it needs, for the page to fetch before it decodes; reading it here is refused in one sentence.
#[test]
fn a_compressed_gltf_lists_its_files_and_is_refused_here() {
    let (b, n) = one_box(Vec3::ZERO);
    let mut doc: serde_json::Value = serde_json::from_slice(&as_gltf(&b, &[n], Some("mesh.bin"))).unwrap();
    doc["accessors"][0].as_object_mut().unwrap().remove("bufferView");
    doc["extensionsUsed"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    doc["extensionsRequired"] = serde_json::json!(["KHR_draco_mesh_compression"]);
    let bytes = doc.to_string().into_bytes();
    assert_eq!(external_uris(&bytes).unwrap(), vec!["mesh.bin".to_owned()]);
    let e = load(&bytes).unwrap_err().to_string();
    assert!(e.starts_with("the file uses KHR_draco_mesh_compression, which physcam does not read; the web page decodes it"), "{e}");
}

/// The materials scene's materials arrive as written: factors, maps, alpha modes, double-sidedness,
/// emissive strength multiplied in, and KHR_texture_transform as M = T·R·S — for scale 3, rotation
/// 0.4, offset (0.25, 0): rows [3cos, 3sin, 0.25] and [−3sin, 3cos, 0].
#[test]
fn materials_read_every_metallic_roughness_feature() {
    use physcam_scene::AlphaMode;
    let s = load(&physcam_scene::materials_glb()).unwrap();
    let by_name = |n: &str| s.materials.iter().find(|m| m.name.as_deref() == Some(n)).unwrap_or_else(|| panic!("{n}"));
    let gold = by_name("gold roughness 0.25");
    assert_eq!((gold.metallic, gold.roughness), (1.0, 0.25));
    let bumpy = by_name("bumpy");
    assert!(bumpy.normal_texture.is_some() && bumpy.occlusion_texture.is_some());
    assert_eq!((bumpy.normal_scale, bumpy.occlusion_strength), (1.0, 1.0));
    let glow = by_name("glow");
    assert_eq!(glow.emissive, [1.0f32, 0.45, 0.1].map(|c| c * 3.0));
    assert!(glow.emissive_texture.is_some());
    let grille = by_name("grille");
    assert_eq!(grille.alpha, AlphaMode::Mask(0.5));
    assert!(grille.double_sided);
    assert_eq!(by_name("glass").alpha, AlphaMode::Blend);
    let tiled = by_name("tiled").base_color_texture.unwrap();
    assert_eq!(
        tiled.sampler,
        physcam_scene::Sampler {
            wrap_u: physcam_scene::Wrap::Clamp,
            wrap_v: physcam_scene::Wrap::Mirror,
            mag_linear: false,
            min_linear: true,
            mipmaps: Some(true)
        }
    );
    assert_eq!(by_name("glow").emissive_texture.unwrap().sampler, physcam_scene::Sampler::default());
    let t = tiled.transform;
    let (sin, cos) = 0.4f32.sin_cos();
    let want = [[3.0 * cos, 3.0 * sin, 0.25], [-3.0 * sin, 3.0 * cos, 0.0]];
    for (row, want) in t.iter().zip(want) {
        for (a, b) in row.iter().zip(want) {
            assert!((a - b).abs() < 1e-6, "{t:?}");
        }
    }
    // Without a material: the grey default; a material without factors: glTF's defaults.
    assert_eq!(s.materials[0].base_color, [0.8, 0.8, 0.8, 1.0]);
    let (b, n) = one_box(Vec3::ZERO);
    let mut doc: serde_json::Value = serde_json::from_slice(&as_gltf(&b, &[n], None)).unwrap();
    doc["materials"][0] = serde_json::json!({});
    let plain = load(doc.to_string().as_bytes()).unwrap();
    let m = &plain.materials[1];
    assert_eq!((m.base_color, m.metallic, m.roughness, m.alpha, m.double_sided), ([1.0; 4], 1.0, 1.0, AlphaMode::Opaque, false));
}

#[test]
fn the_committed_grass_texture_is_current() {
    assert!(physcam_scene::GRASS_PNG == physcam_scene::checker_png(8, 8, [118, 140, 96], [104, 126, 84]).as_slice());
}

/// `a` and `b` are the same scene: arrays in the same order, floats within `tol` (the reader and the
/// builder compose a node's transform from the same T, R, S in different ways).
fn assert_same_scene(a: &physcam_scene::Scene, b: &physcam_scene::Scene, tol: f32) {
    let close = |x: &[f32], y: &[f32], what: &str| {
        assert_eq!(x.len(), y.len(), "{what}");
        for (p, q) in x.iter().zip(y) {
            assert!((p - q).abs() <= tol * (1.0 + q.abs()), "{what}: {p} vs {q}");
        }
    };
    assert_eq!(a.meshes.len(), b.meshes.len());
    for (i, (m, n)) in a.meshes.iter().zip(&b.meshes).enumerate() {
        assert_eq!(m.material, n.material, "mesh {i} material");
        assert_eq!(m.indices, n.indices, "mesh {i} indices");
        assert_eq!(m.uvs, n.uvs, "mesh {i} uvs");
        close(m.positions.as_flattened(), n.positions.as_flattened(), &format!("mesh {i} positions"));
        close(m.normals.as_flattened(), n.normals.as_flattened(), &format!("mesh {i} normals"));
    }
    assert_eq!(a.materials, b.materials);
    assert_eq!(a.textures, b.textures);
    assert_eq!(a.warnings, b.warnings);
    close(
        &[a.bounds.min.to_array(), a.bounds.max.to_array()].concat(),
        &[b.bounds.min.to_array(), b.bounds.max.to_array()].concat(),
        "bounds",
    );
    assert_eq!(a.viewpoints.len(), b.viewpoints.len());
    for (v, w) in a.viewpoints.iter().zip(&b.viewpoints) {
        assert_eq!(v.name, w.name);
        close(&v.position.to_array(), &w.position.to_array(), "viewpoint position");
        // q and −q are the same rotation.
        let dot = v.rotation.dot(w.rotation).abs();
        assert!(dot > 1.0 - tol, "viewpoint {} rotation: {} vs {}", v.name, v.rotation, w.rotation);
    }
}

#[test]
fn the_default_scene_is_made_as_loading_its_file_gives_it() {
    // The viewer makes the default scene from the builder (`GlbBuilder::scene`), with
    // `grass_texture` in place of decoding GRASS_PNG: the same scene as `load` (which writes
    // nothing, decodes the PNG and reads the file) gives.
    let loaded = physcam_scene::load(&physcam_scene::default_scene_glb()).unwrap();
    let made = physcam_scene::default_scene().unwrap();
    assert_eq!((made.textures[0].width, made.textures[0].height), (64, 64));
    assert!(made.warnings.is_empty(), "{:?}", made.warnings);
    assert!(made.triangle_count() > 10_000 && made.viewpoints.len() == 5);
    assert_same_scene(&made, &loaded, 1e-6);
}

#[test]
fn a_builder_document_is_the_same_scene_made_or_written_and_read() {
    // What the default scene does not use: a mirrored node (the winding flips), scale and rotation
    // under a parent, a camera under a rotated parent, a sampler, an untextured material, an image
    // the decoder refuses (a warning in both).
    let mut b = GlbBuilder::new();
    let checker = checker_png(2, 4, [255, 0, 0], [0, 0, 255]);
    let textured = b.material("textured", [1.0, 1.0, 1.0, 1.0], Some(&checker));
    b.sample_with(0, serde_json::json!({ "wrapS": 33071, "magFilter": 9728 }));
    let refused = b.material("refused", [0.5, 0.5, 0.5, 1.0], Some(b"not an image"));
    let plain = b.material("plain", [0.2, 0.8, 0.2, 0.5], None);
    let cube = b.mesh("cube", &Shape::cuboid(Vec3::new(1.0, 2.0, 3.0)), textured);
    let ball = b.mesh("ball", &Shape::sphere(0.5, 8, 4), plain);
    let knot = b.mesh("knot", &Shape::torus_knot(0.5, 0.1, 2.0, 3.0, 32, 6), refused);
    let mirrored = Place { at: Vec3::new(2.0, 0.0, 0.0), rotation: glam::Quat::IDENTITY, scale: Vec3::new(-1.0, 1.0, 1.0) };
    let m = b.node("mirrored", Some(cube), mirrored, &[]);
    let eye = b.camera("under the turn", Vec3::new(0.0, 1.0, 5.0), Vec3::ZERO);
    let scaled = Place { at: Vec3::new(0.0, 1.0, 0.0), rotation: glam::Quat::from_rotation_x(0.7), scale: Vec3::splat(2.5) };
    let s = b.node("scaled", Some(knot), scaled, &[]);
    let turned = b.node("turned", Some(ball), Place::at_yaw(Vec3::new(-3.0, 0.0, 1.0), 1.1), &[s, eye]);
    let roots = [m, turned];
    let mut decode = |_: usize, bytes: &[u8]| -> Result<physcam_scene::Texture, String> {
        if bytes.starts_with(b"\x89PNG") {
            Ok(physcam_scene::Texture {
                width: 8,
                height: 8,
                rgba: image::load_from_memory(bytes).map_err(|e| e.to_string())?.to_rgba8().into_raw(),
            })
        } else {
            Err("not a PNG".into())
        }
    };
    let made = b.scene(&roots, &mut decode).unwrap();
    let read = physcam_scene::load_decoded(&b.finish(&roots), &HashMap::new(), &mut decode).unwrap();
    assert_eq!(made.meshes.len(), 3);
    assert_eq!(made.viewpoints.len(), 1);
    assert_eq!(made.warnings.len(), 1, "{:?}", made.warnings);
    assert_same_scene(&made, &read, 1e-5);
}

#[test]
fn images_can_be_listed_and_decoded_by_the_caller() {
    // `encoded_images` hands over each image as stored; `load_decoded` takes the caller's pixels,
    // checks their size, and a decoder's refusal is a warning (the mesh drawn untextured).
    let glb = physcam_scene::materials_glb();
    let images = physcam_scene::encoded_images(&glb, &HashMap::new()).unwrap();
    assert!(images.len() >= 2);
    for image in &images {
        let image = image.as_ref().unwrap();
        assert_eq!(image.mime.as_deref(), Some("image/png"));
        assert!(image.bytes.starts_with(b"\x89PNG"));
    }
    let reference = physcam_scene::load(&glb).unwrap();
    let mut seen = Vec::new();
    let same = physcam_scene::load_decoded(&glb, &HashMap::new(), &mut |i, bytes| {
        seen.push(i);
        assert_eq!(bytes, images[i].as_ref().unwrap().bytes.as_slice());
        let rgba = image::load_from_memory(bytes).map_err(|e| e.to_string())?.to_rgba8();
        Ok(physcam_scene::Texture { width: rgba.width(), height: rgba.height(), rgba: rgba.into_raw() })
    })
    .unwrap();
    assert_eq!(seen, (0..images.len()).collect::<Vec<_>>());
    assert_eq!(same.textures.len(), reference.textures.len());
    assert_eq!(same.materials, reference.materials);
    let wrong = physcam_scene::load_decoded(&glb, &HashMap::new(), &mut |i, _| {
        if i == 0 { Ok(physcam_scene::Texture { width: 2, height: 2, rgba: vec![0; 3] }) } else { Err("cannot decode this".into()) }
    })
    .unwrap();
    assert!(wrong.textures.is_empty());
    assert!(
        wrong.warnings.iter().any(|w| w.starts_with("image 0 skipped") && w.contains("3 bytes for 2×2 pixels")),
        "{:?}",
        wrong.warnings
    );
    assert!(wrong.warnings.iter().any(|w| w.starts_with("image 1 skipped") && w.contains("cannot decode this")), "{:?}", wrong.warnings);
}

#[test]
fn webp_and_avif_textures_use_their_own_image_or_the_fallback() {
    // A 2×1 WebP (lossless: the pixels come back exactly), one transparent pixel with a colour.
    let pixels = [10, 200, 30, 0, 250, 5, 60, 255];
    let mut webp = std::io::Cursor::new(Vec::new());
    image::DynamicImage::ImageRgba8(image::RgbaImage::from_raw(2, 1, pixels.to_vec()).unwrap())
        .write_to(&mut webp, image::ImageFormat::WebP)
        .unwrap();
    let mut b = GlbBuilder::new();
    let m = b.material("webp", [1.0; 4], Some(webp.get_ref()));
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let n = b.node("n", Some(mesh), Place::at(Vec3::ZERO), &[]);
    let mut doc = b.json(&[n]);
    // As optimisers write it: the image only in EXT_texture_webp, no core `source`, required.
    doc["images"][0]["mimeType"] = serde_json::json!("image/webp");
    doc["textures"][0] = serde_json::json!({ "extensions": { "EXT_texture_webp": { "source": 0 } } });
    doc["extensionsUsed"] = serde_json::json!(["EXT_texture_webp"]);
    doc["extensionsRequired"] = serde_json::json!(["EXT_texture_webp"]);
    for file in [physcam_scene::glb(&doc, &b.bin()), {
        let mut d = doc.clone();
        d["buffers"][0]["uri"] = serde_json::json!(format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(b.bin())
        ));
        d.to_string().into_bytes()
    }] {
        let s = load(&file).unwrap();
        assert_eq!(s.textures.len(), 1, "{:?}", s.warnings);
        assert_eq!(s.textures[0].rgba, pixels);
        assert_eq!(s.materials[1].base_color_texture.map(|t| t.texture), Some(0));
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
        // The page lists it with its type, to decode with the browser's decoder.
        let images = physcam_scene::encoded_images(&file, &HashMap::new()).unwrap();
        assert_eq!(images[0].as_ref().unwrap().mime.as_deref(), Some("image/webp"));
    }

    // AVIF with a PNG fallback: a native build reads no AVIF, so the fallback is drawn (and the
    // AVIF named in a warning); a decoder that reads it (the browser) draws the AVIF.
    let png = checker_png(1, 1, [0, 0, 255], [0, 0, 255]);
    let mut b = GlbBuilder::new();
    let m = b.material("avif", [1.0; 4], Some(&png));
    let avif = b.texture(b"\0\0\0\x1cftypavif not really");
    let mesh = b.mesh("box", &Shape::cuboid(Vec3::ONE), m);
    let n = b.node("n", Some(mesh), Place::at(Vec3::ZERO), &[]);
    let mut doc = b.json(&[n]);
    doc["images"][avif]["mimeType"] = serde_json::json!("image/avif");
    doc["textures"][0]["extensions"] = serde_json::json!({ "EXT_texture_avif": { "source": avif } });
    doc["extensionsUsed"] = serde_json::json!(["EXT_texture_avif"]);
    let file = physcam_scene::glb(&doc, &b.bin());
    let s = load(&file).unwrap();
    assert_eq!(s.textures.len(), 1);
    assert_eq!(&s.textures[0].rgba[..4], &[0, 0, 255, 255]);
    assert!(s.warnings.iter().any(|w| w.starts_with(&format!("image {avif} skipped"))), "{:?}", s.warnings);
    let s = physcam_scene::load_decoded(&file, &HashMap::new(), &mut |i, bytes| {
        if i == avif {
            Ok(physcam_scene::Texture { width: 1, height: 1, rgba: vec![9, 8, 7, 255] })
        } else {
            let rgba = image::load_from_memory(bytes).map_err(|e| e.to_string())?.to_rgba8();
            Ok(physcam_scene::Texture { width: rgba.width(), height: rgba.height(), rgba: rgba.into_raw() })
        }
    })
    .unwrap();
    let used = s.materials[1].base_color_texture.unwrap().texture;
    assert_eq!(s.textures[used].rgba, [9, 8, 7, 255]);
}
