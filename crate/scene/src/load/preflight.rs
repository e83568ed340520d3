//! Before reading a file: parsing it, and refusing what the reader cannot read (required
//! extensions, missing buffers, sizes beyond the limits) with a message that names it.

use std::borrow::Cow;

use serde::Deserialize as _;

use super::*;

pub(super) fn parse(bytes: &[u8]) -> Result<Parsed<'_>, SceneError> {
    parse_with(bytes, true)
}

/// A document read and checked: gltf's typed view, the JSON tree it was read from, and a `.glb`'s
/// binary chunk (gltf's `Glb::from_slice` borrows it from the file's bytes: a model's megabytes,
/// not copied).
pub(super) struct Parsed<'a> {
    pub document: gltf::Document,
    pub json: serde_json::Value,
    pub blob: Option<Cow<'a, [u8]>>,
}

/// `reading`: refuse required extensions this reader does not handle (off when only listing the
/// files a compressed `.gltf` needs, which the page fetches before decoding it).
/// Also returns the document as JSON, for what gltf 1.4 does not expose (texture transforms on
/// every texture).
pub(super) fn parse_with(bytes: &[u8], reading: bool) -> Result<Parsed<'_>, SceneError> {
    let first = bytes.iter().copied().find(|b| !b.is_ascii_whitespace());
    let is_glb = bytes.starts_with(b"glTF");
    if !is_glb && first != Some(b'{') {
        return Err(fail(if bytes.is_empty() {
            "the file is empty".to_owned()
        } else {
            "not a glTF 2.0 file: expected a binary .glb (starting with `glTF`) or a .gltf JSON document".to_owned()
        }));
    }
    if is_glb {
        // gltf's GLB reader subtracts the header size from the declared length unchecked.
        let declared = bytes.get(8..12).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        match declared {
            None => return Err(fail("malformed binary glTF (.glb): the 12-byte header is cut short")),
            Some(n) if n < 12 + 8 => {
                return Err(fail(format!("malformed binary glTF (.glb): declared length {n} is shorter than its headers")));
            }
            Some(n) if n > bytes.len() => {
                return Err(fail(format!("malformed binary glTF (.glb): the file ends after {} of {n} bytes (truncated?)", bytes.len())));
            }
            Some(_) => {}
        }
    }
    let kind = if is_glb { "binary glTF (.glb)" } else { "glTF JSON" };
    let (json, blob) = if is_glb {
        let glb = gltf::binary::Glb::from_slice(bytes).map_err(|e| fail(format!("malformed {kind}: {e}")))?;
        (glb.json, glb.bin)
    } else {
        (std::borrow::Cow::Borrowed(bytes), None)
    };
    // Lossy: serde_json reads the bytes as text, bad UTF-8 included, as gltf's reader did.
    let mut value =
        serde_json::from_str::<serde_json::Value>(&String::from_utf8_lossy(&json)).map_err(|e| fail(format!("malformed {kind}: {e}")))?;
    references_exist(&value, reading)?;
    give_textures_a_source(&mut value);
    // The typed document is read from the parsed tree, not from the text a second time (a CAD
    // export's JSON is hundreds of kB): the same serde impls as gltf's own reader
    // (`gltf::Gltf::from_slice_without_validation`, the reference the test below compares with).
    let mut root = gltf::json::Root::deserialize(&value).map_err(|e| fail(format!("malformed {kind}: {e}")))?;
    if !reading {
        // Listing files only: a compressed file's placeholders (accessors without data) are expected.
        return Ok(Parsed { document: gltf::Document::from_json_without_validation(root), json: value, blob });
    }
    // gltf validates `extensionsRequired` against its own list, which lacks KHR_mesh_quantization:
    // the ones read here are taken off before it validates the rest.
    root.extensions_required.retain(|e| !READ_HERE.contains(&e.as_str()));
    let document = gltf::Document::from_json(root).map_err(|e| match e {
        // The first problem first; a damaged file can list hundreds.
        gltf::Error::Validation(problems) if !problems.is_empty() => {
            let (path, what) = &problems[0];
            let more = match problems.len() - 1 {
                0 => String::new(),
                1 => " (and 1 more problem)".to_owned(),
                n => format!(" (and {n} more problems)"),
            };
            fail(format!("malformed {kind}: {path}: {what}{more}"))
        }
        e => fail(format!("malformed {kind}: {e}")),
    })?;
    Ok(Parsed { document, json: value, blob })
}

/// A texture whose image is only in `EXT_texture_webp` / `EXT_texture_avif` (no PNG or JPEG
/// fallback, as optimisers write them) has no core `source`, which gltf 1.4 requires: it is given
/// the extension's.
pub(super) fn give_textures_a_source(doc: &mut serde_json::Value) {
    let Some(textures) = doc.get_mut("textures").and_then(serde_json::Value::as_array_mut) else { return };
    for texture in textures.iter_mut().filter(|t| t.get("source").is_none()) {
        let own = crate::material::IMAGE_EXTENSIONS
            .iter()
            .find_map(|e| texture.pointer(&format!("/extensions/{e}/source")).filter(|s| s.is_u64()).cloned());
        if let (Some(source), Some(t)) = (own, texture.as_object_mut()) {
            t.insert("source".into(), source);
        }
    }
}

/// gltf 1.4 panics instead of reporting on a few malformed documents: its validation looks up each
/// primitive's POSITION accessor without a bounds check, and an image's source unwraps its
/// `mimeType` or `uri`. Those are checked first, in the parsed JSON.
pub(super) fn references_exist(value: &serde_json::Value, reading: bool) -> Result<(), SceneError> {
    // A required extension changes what the data means (compressed or quantized meshes): said first,
    // not as the hundred missing-data problems it causes further on.
    let required = value.get("extensionsRequired").and_then(serde_json::Value::as_array).map(Vec::as_slice).unwrap_or_default();
    if let Some(name) = required.iter().filter_map(serde_json::Value::as_str).find(|e| reading && !READ_HERE.contains(e)) {
        let hint = match name {
            // The page decodes these before the file reaches this reader (web/gltf-decode.js).
            "KHR_draco_mesh_compression" | "EXT_meshopt_compression" | "KHR_meshopt_compression" => {
                "; the web page decodes it, this build does not — export it without mesh compression"
            }
            "KHR_texture_basisu" => " (KTX2 / Basis Universal textures); export it with PNG or JPEG textures",
            _ => "",
        };
        return Err(fail(format!("the file uses {name}, which physcam does not read{hint}")));
    }
    let accessors = value.get("accessors").and_then(serde_json::Value::as_array).map_or(0, Vec::len);
    let meshes = value.get("meshes").and_then(serde_json::Value::as_array).map(Vec::as_slice).unwrap_or_default();
    for (m, mesh) in meshes.iter().enumerate() {
        let primitives = mesh.get("primitives").and_then(serde_json::Value::as_array).map(Vec::as_slice).unwrap_or_default();
        for (p, primitive) in primitives.iter().enumerate() {
            if let Some(i) = primitive.pointer("/attributes/POSITION").and_then(serde_json::Value::as_u64)
                && i as usize >= accessors
            {
                return Err(fail(format!(
                    "mesh {m} primitive {p} takes its positions from accessor {i}, which does not exist (the file has {accessors})"
                )));
            }
        }
    }
    let views = value.get("bufferViews").and_then(serde_json::Value::as_array).map_or(0, Vec::len);
    let images = value.get("images").and_then(serde_json::Value::as_array).map(Vec::as_slice).unwrap_or_default();
    for (i, image) in images.iter().enumerate() {
        let has_uri = image.get("uri").is_some_and(serde_json::Value::is_string);
        let view = image.get("bufferView").and_then(serde_json::Value::as_u64);
        let has_view = view.is_some_and(|v| (v as usize) < views) && image.get("mimeType").is_some_and(serde_json::Value::is_string);
        if !has_uri && !has_view {
            return Err(fail(format!("image {i} has neither a `uri` nor a buffer view with a `mimeType`")));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// gltf's own reader of the same bytes: the reference the tree-read document is compared with.
    fn reference(bytes: &[u8]) -> serde_json::Value {
        let gltf = gltf::Gltf::from_slice_without_validation(bytes).expect("gltf reads the file");
        serde_json::to_value(gltf.document.into_json()).expect("a document serialises")
    }

    #[test]
    #[cfg(feature = "writer")]
    fn the_document_read_from_the_tree_is_gltfs_own_reading() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
        let mut files: Vec<(String, Vec<u8>)> =
            ["web/assets/default.glb", "web/tests/fixtures/materials.glb", "web/tests/fixtures/terrain.glb", "web/tests/fixtures/far.glb"]
                .iter()
                .map(|f| (f.to_string(), std::fs::read(format!("{dir}/{f}")).expect("a committed file")))
                .collect();
        // A .gltf (JSON text with a data URI), and a CAD-like document: many nodes, meshes and
        // materials, names with escapes.
        let mut b = crate::builder::GlbBuilder::new();
        let mut roots = Vec::new();
        for i in 0..40 {
            let m = b.material(&format!("part \"{i}\" ü"), [0.1, 0.2 + i as f32 / 100.0, 0.3, 1.0], None);
            let mesh = b.mesh(&format!("mesh {i}"), &crate::shape::Shape::cuboid(glam::Vec3::splat(0.5 + i as f32)), m);
            roots.push(b.node(&format!("n{i}"), Some(mesh), crate::Place::at(glam::Vec3::new(i as f32, 0.25, -3.5)), &[]));
        }
        let doc = b.json(&roots);
        files.push(("built.glb".into(), crate::glb(&doc, &b.bin())));
        let mut text = doc.clone();
        text["buffers"][0]["uri"] = serde_json::json!(format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(b.bin())
        ));
        files.push(("built.gltf".into(), text.to_string().into_bytes()));
        for (name, bytes) in &files {
            let parsed = parse_with(bytes, false).unwrap_or_else(|e| panic!("{name}: {e}"));
            let read = serde_json::to_value(parsed.document.into_json()).expect("a document serialises");
            assert_eq!(read, reference(bytes), "{name}");
            assert!(read["meshes"].as_array().is_some_and(|m| !m.is_empty()), "{name} has meshes");
        }
    }

    #[test]
    fn a_glb_binary_chunk_and_external_files_are_borrowed_not_copied() {
        // A model's megabytes: read where they lie (the file's bytes, the caller's files), so that
        // reading a 100 MB model holds 100 MB, not 200.
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
        let bytes = std::fs::read(format!("{dir}/web/assets/default.glb")).expect("a committed file");
        let mut parsed = parse(&bytes).expect("the default scene parses");
        let external = HashMap::new();
        let buffers = super::super::buffers(&mut parsed, &external).expect("its buffers");
        let bin = &buffers[0];
        assert!(matches!(bin, Cow::Borrowed(_)), "the binary chunk is borrowed");
        let within = bytes.as_ptr_range();
        assert!(within.contains(&bin.as_ptr()), "from the file's own bytes");

        let text = br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"parts.bin","byteLength":4}]}"#;
        let mut parsed = parse(text).expect("a .gltf with an external buffer parses");
        let external = HashMap::from([("parts.bin".to_owned(), vec![1_u8, 2, 3, 4])]);
        let buffers = super::super::buffers(&mut parsed, &external).expect("its buffers");
        assert!(matches!(&buffers[0], Cow::Borrowed(b) if b.as_ptr() == external["parts.bin"].as_ptr()), "the caller's file, borrowed");
    }
}
