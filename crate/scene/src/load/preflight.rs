//! Before reading a file: parsing it, and refusing what the reader cannot read (required
//! extensions, missing buffers, sizes beyond the limits) with a message that names it.

use super::*;

pub(super) fn parse(bytes: &[u8]) -> Result<(gltf::Gltf, serde_json::Value), SceneError> {
    parse_with(bytes, true)
}

/// `reading`: refuse required extensions this reader does not handle (off when only listing the
/// files a compressed `.gltf` needs, which the page fetches before decoding it).
/// Also returns the document as JSON (`Null` when unreadable as such: gltf's reader says why),
/// for what gltf 1.4 does not expose (texture transforms on every texture).
pub(super) fn parse_with(bytes: &[u8], reading: bool) -> Result<(gltf::Gltf, serde_json::Value), SceneError> {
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
    let mut value = references_exist(bytes, is_glb, reading)?;
    let kind = if is_glb { "binary glTF (.glb)" } else { "glTF JSON" };
    let patched = give_textures_a_source(&mut value).then(|| with_json(bytes, is_glb, &value));
    let bytes = patched.as_deref().unwrap_or(bytes);
    let parsed = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| fail(format!("malformed {kind}: {e}")))?;
    // gltf validates `extensionsRequired` against its own list, which lacks KHR_mesh_quantization:
    // the ones read here are taken off before it validates the rest.
    let mut root = parsed.document.into_json();
    if !reading {
        // Listing files only: a compressed file's placeholders (accessors without data) are expected.
        return Ok((gltf::Gltf { document: gltf::Document::from_json_without_validation(root), blob: parsed.blob }, value));
    }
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
    Ok((gltf::Gltf { document, blob: parsed.blob }, value))
}

/// A texture whose image is only in `EXT_texture_webp` / `EXT_texture_avif` (no PNG or JPEG
/// fallback, as optimisers write them) has no core `source`, which gltf 1.4 requires: it is given
/// the extension's. Returns whether any was.
pub(super) fn give_textures_a_source(doc: &mut serde_json::Value) -> bool {
    let Some(textures) = doc.get_mut("textures").and_then(serde_json::Value::as_array_mut) else { return false };
    let mut changed = false;
    for texture in textures.iter_mut().filter(|t| t.get("source").is_none()) {
        let own = crate::material::IMAGE_EXTENSIONS
            .iter()
            .find_map(|e| texture.pointer(&format!("/extensions/{e}/source")).filter(|s| s.is_u64()).cloned());
        if let (Some(source), Some(t)) = (own, texture.as_object_mut()) {
            t.insert("source".into(), source);
            changed = true;
        }
    }
    changed
}

/// The file with its JSON replaced by `doc` (a .glb keeps its binary chunk).
pub(super) fn with_json(bytes: &[u8], is_glb: bool, doc: &serde_json::Value) -> Vec<u8> {
    let mut json = serde_json::to_vec(doc).unwrap_or_default();
    if !is_glb {
        return json;
    }
    json.resize(json.len().next_multiple_of(4), b' ');
    // The JSON chunk was read from these bytes (references_exist), so its length is in range.
    let old = bytes.get(12..16).map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
    let rest = bytes.get(20 + old..).unwrap_or_default();
    let total = 20 + json.len() + rest.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(&bytes[..8]);
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(rest);
    out
}

/// gltf 1.4 panics instead of reporting on a few malformed documents: its validation looks up each
/// primitive's POSITION accessor without a bounds check, and an image's source unwraps its
/// `mimeType` or `uri`. Those are checked first, in the JSON itself.
pub(super) fn references_exist(bytes: &[u8], is_glb: bool, reading: bool) -> Result<serde_json::Value, SceneError> {
    let json = if is_glb {
        let len = bytes.get(12..16).map_or(0, |b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        match bytes.get(20..20usize.saturating_add(len)) {
            Some(chunk) if bytes.get(16..20) == Some(b"JSON") => chunk,
            _ => return Ok(serde_json::Value::Null), // not a JSON chunk: gltf's reader says what is wrong
        }
    } else {
        bytes
    };
    // Lossy: gltf's reader accepts what serde_json reads from the bytes, bad UTF-8 included.
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&String::from_utf8_lossy(json)) else { return Ok(serde_json::Value::Null) };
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
    Ok(value)
}
