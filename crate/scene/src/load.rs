//! glTF 2.0 → [`Scene`].

use std::collections::HashMap;

use base64::Engine as _;
use glam::{Mat3, Mat4, Vec3};

use crate::{Bounds, Material, Mesh, Scene, SceneError, Texture};

/// Required extensions this reader handles: quantized attributes ([`read_f32`]) and the two
/// material extensions the renderer shades.
/// WebP and AVIF images (`EXT_texture_webp`, `EXT_texture_avif`) are the decoder's to read: the
/// page's browser reads both, a native build WebP.
pub const READ_HERE: &[&str] =
    &["KHR_mesh_quantization", "KHR_texture_transform", "KHR_materials_emissive_strength", "EXT_texture_webp", "EXT_texture_avif"];

/// Most triangles a scene may have (a browser tab has limited memory).
const MAX_TRIANGLES: usize = 20_000_000;

fn fail(message: impl Into<String>) -> SceneError {
    SceneError(message.into())
}

fn parse(bytes: &[u8]) -> Result<(gltf::Gltf, serde_json::Value), SceneError> {
    parse_with(bytes, true)
}

/// `reading`: refuse required extensions this reader does not handle (off when only listing the
/// files a compressed `.gltf` needs, which the page fetches before decoding it).
/// Also returns the document as JSON (`Null` when unreadable as such: gltf's reader says why),
/// for what gltf 1.4 does not expose (texture transforms on every texture).
fn parse_with(bytes: &[u8], reading: bool) -> Result<(gltf::Gltf, serde_json::Value), SceneError> {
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
fn give_textures_a_source(doc: &mut serde_json::Value) -> bool {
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
fn with_json(bytes: &[u8], is_glb: bool, doc: &serde_json::Value) -> Vec<u8> {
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
fn references_exist(bytes: &[u8], is_glb: bool, reading: bool) -> Result<serde_json::Value, SceneError> {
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

/// The external (non-data) URIs of buffers and images a `.gltf` refers to, for the caller to fetch
/// and pass to [`load_with`].
///
/// # Errors
/// The bytes are not a glTF document.
pub fn external_uris(bytes: &[u8]) -> Result<Vec<String>, SceneError> {
    let (gltf, _) = parse_with(bytes, false)?;
    let mut uris: Vec<String> = gltf
        .document
        .buffers()
        .filter_map(|b| match b.source() {
            gltf::buffer::Source::Uri(u) if !u.starts_with("data:") => Some(u.to_owned()),
            _ => None,
        })
        .chain(gltf.document.images().filter_map(|i| match i.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => Some(uri.to_owned()),
            _ => None,
        }))
        .collect();
    uris.dedup();
    Ok(uris)
}

/// Loads a `.glb` or a self-contained `.gltf` (buffers and images embedded or as data URIs).
///
/// # Errors
/// See [`load_with`].
pub fn load(bytes: &[u8]) -> Result<Scene, SceneError> {
    load_with(bytes, &HashMap::new())
}

/// The document's buffers: the .glb's binary chunk or external / data-URI files, each checked to
/// be as long as the file says and to hold its buffer views.
/// The .glb's binary chunk is moved out of `gltf` (not copied: a model's megabytes).
fn buffers(gltf: &mut gltf::Gltf, external: &HashMap<String, Vec<u8>>) -> Result<Vec<Vec<u8>>, SceneError> {
    let mut blob = gltf.blob.take();
    let doc = &gltf.document;
    let mut buffers: Vec<Vec<u8>> = Vec::new();
    for buffer in doc.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => blob.take().ok_or_else(|| fail("the .glb has no binary chunk but buffer 0 needs one"))?,
            gltf::buffer::Source::Uri(uri) => resolve(uri, external, &format!("buffer {}", buffer.index()))?,
        };
        if data.len() < buffer.length() {
            return Err(fail(format!("buffer {} holds {} bytes but the file says {}", buffer.index(), data.len(), buffer.length())));
        }
        buffers.push(data);
    }
    for view in doc.views() {
        let end = view.offset().saturating_add(view.length());
        if end > buffers.get(view.buffer().index()).map_or(0, Vec::len) {
            return Err(fail(format!("buffer view {} reaches byte {end}, past the end of buffer {}", view.index(), view.buffer().index())));
        }
    }
    Ok(buffers)
}

/// An image's encoded bytes: from its buffer view, a data URI or an external file.
fn image_bytes(image: &gltf::Image<'_>, buffers: &[Vec<u8>], external: &HashMap<String, Vec<u8>>) -> Result<Vec<u8>, SceneError> {
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let b = &buffers[view.buffer().index()];
            Ok(b[view.offset()..view.offset() + view.length()].to_vec())
        }
        gltf::image::Source::Uri { uri, .. } => resolve(uri, external, &format!("image {}", image.index())),
    }
}

/// An image decoded by the `image` crate (native builds; the page decodes with the browser's).
#[cfg(not(target_arch = "wasm32"))]
fn decode_image(encoded: &[u8]) -> Result<Texture, String> {
    let rgba = image::load_from_memory(encoded).map_err(|e| e.to_string())?.to_rgba8();
    Ok(Texture { width: rgba.width(), height: rgba.height(), rgba: rgba.into_raw() })
}

/// A wasm build has no decoders: its caller decodes ([`load_decoded`]).
#[cfg(target_arch = "wasm32")]
fn decode_image(_: &[u8]) -> Result<Texture, String> {
    Err("this build decodes no images (the page decodes them: load_decoded)".into())
}

fn data_uri(uri: &str) -> Result<Vec<u8>, SceneError> {
    let (head, data) = uri.split_once(',').ok_or_else(|| fail("a data URI has no `,` before its data"))?;
    if !head.ends_with(";base64") {
        return Err(fail(format!("unsupported data URI `{}…`: only base64 data URIs are supported", &head[..head.len().min(40)])));
    }
    base64::engine::general_purpose::STANDARD.decode(data.trim()).map_err(|e| fail(format!("a base64 data URI does not decode: {e}")))
}

fn resolve(uri: &str, external: &HashMap<String, Vec<u8>>, what: &str) -> Result<Vec<u8>, SceneError> {
    if uri.starts_with("data:") {
        return data_uri(uri);
    }
    external
        .get(uri)
        .cloned()
        .ok_or_else(|| fail(format!("{what} `{uri}` is an external file; load the scene from its URL (or as .glb) so it can be fetched")))
}

/// Loads a glTF with external files supplied by the caller, keyed by the URI as written in the file.
/// Images are decoded here (the `image` crate: PNG, JPEG, WebP; a wasm build has no decoders and
/// draws them untextured, with a warning: the page uses [`load_decoded`]).
///
/// # Errors
/// Not a glTF file, malformed JSON or binary chunks, a missing or short buffer, an unsupported
/// data URI, accessors out of range, or no triangles at all.
pub fn load_with(bytes: &[u8], external: &HashMap<String, Vec<u8>>) -> Result<Scene, SceneError> {
    load_decoded(bytes, external, &mut |_, encoded| decode_image(encoded))
}

/// An image's bytes as the file stores them, for a caller that decodes images itself (the web
/// page: the browser's decoders, which also read WebP and AVIF).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EncodedImage {
    /// The file's `mimeType` for the image, where it gives one.
    pub mime: Option<String>,
    /// The encoded image (PNG, JPEG, …).
    pub bytes: Vec<u8>,
}

/// Every image of the document in index order, as stored: for [`load_decoded`]'s caller to decode.
/// An image whose bytes cannot be had (a missing external file, a broken data URI) is the reason.
///
/// # Errors
/// As [`load_with`], for the document and its buffers.
pub fn encoded_images(bytes: &[u8], external: &HashMap<String, Vec<u8>>) -> Result<Vec<Result<EncodedImage, String>>, SceneError> {
    let (mut gltf, _) = parse(bytes)?;
    let buffers = buffers(&mut gltf, external)?;
    Ok(gltf
        .document
        .images()
        .map(|image| {
            let mime = match image.source() {
                gltf::image::Source::View { mime_type, .. } => Some(mime_type.to_owned()),
                gltf::image::Source::Uri { mime_type, .. } => mime_type.map(str::to_owned),
            };
            image_bytes(&image, &buffers, external).map(|bytes| EncodedImage { mime, bytes }).map_err(|e| e.0)
        })
        .collect())
}

/// Decodes image `index` of a document from its stored bytes: a texture, or why not.
pub type ImageDecoder<'a> = dyn FnMut(usize, &[u8]) -> Result<Texture, String> + 'a;

/// [`load_with`] with the images decoded by `decode(index, encoded)`.
///
/// # Errors
/// As [`load_with`].
pub fn load_decoded(bytes: &[u8], external: &HashMap<String, Vec<u8>>, decode: &mut ImageDecoder<'_>) -> Result<Scene, SceneError> {
    let (mut gltf, json) = parse(bytes)?;
    let buffers = buffers(&mut gltf, external)?;
    let doc = &gltf.document;
    let mut scene = Scene::default();
    let mut image_slot: HashMap<usize, usize> = HashMap::new();
    for image in doc.images() {
        let texture = image_bytes(&image, &buffers, external).and_then(|bytes| decode(image.index(), &bytes).map_err(fail)).and_then(|t| {
            let expected = (t.width as usize).checked_mul(t.height as usize).and_then(|n| n.checked_mul(4));
            if t.width == 0 || t.height == 0 || expected != Some(t.rgba.len()) {
                return Err(fail(format!("the decoder gave {} bytes for {}×{} pixels", t.rgba.len(), t.width, t.height)));
            }
            Ok(t)
        });
        match texture {
            Ok(t) => {
                image_slot.insert(image.index(), scene.textures.len());
                scene.textures.push(t);
            }
            Err(e) => scene.warnings.push(format!("image {} skipped (drawn untextured): {e}", image.index())),
        }
    }
    scene.materials.push(Material::default());
    scene.materials.extend(crate::material::read_all(&json, &image_slot, &mut scene.warnings));
    let roots: Vec<gltf::Node<'_>> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => doc.nodes().collect(), // no scene: every node is a root, as viewers commonly do
    };
    let mut stack: Vec<(gltf::Node<'_>, Mat4, usize)> = roots.into_iter().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    let quantized = doc.extensions_used().any(|e| e == "KHR_mesh_quantization");
    let mut triangles = 0usize;
    let mut viewpoints = Vec::new();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 256 {
            return Err(fail("the node hierarchy is deeper than 256 levels (a cycle?)"));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(camera) = node.camera() {
            let name = node.name().or_else(|| camera.name()).map_or_else(|| format!("viewpoint {}", node.index()), str::to_owned);
            viewpoints.extend(viewpoint(name, world).map(|v| (node.index(), v)));
        }
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                if primitive.mode() != gltf::mesh::Mode::Triangles {
                    scene.warnings.push(format!(
                        "mesh {} primitive {}: mode {:?} skipped (only triangles are drawn)",
                        mesh.index(),
                        primitive.index(),
                        primitive.mode()
                    ));
                    continue;
                }
                let m = read_primitive(&primitive, &buffers, world, quantized)
                    .map_err(|e| fail(format!("mesh {} primitive {}: {e}", mesh.index(), primitive.index())))?;
                triangles += m.indices.len() / 3;
                if triangles > MAX_TRIANGLES {
                    return Err(fail(format!("the scene has more than {MAX_TRIANGLES} triangles")));
                }
                scene.meshes.push(Mesh { material: primitive.material().index().map_or(0, |i| i + 1), ..m });
            }
        }
        stack.extend(node.children().map(|c| (c, world, depth + 1)));
    }
    finish(scene, viewpoints)
}

/// The scene's last steps: viewpoints in node order, meshes cut to size, bounds.
pub(crate) fn finish(mut scene: Scene, mut viewpoints: Vec<(usize, crate::Viewpoint)>) -> Result<Scene, SceneError> {
    viewpoints.sort_by_key(|(index, _)| *index);
    scene.viewpoints = viewpoints.into_iter().map(|(_, v)| v).collect();
    if scene.meshes.iter().all(|m| m.indices.is_empty()) {
        return Err(fail("the file has no triangle meshes to show"));
    }
    scene.meshes = scene.meshes.into_iter().flat_map(|m| m.split(crate::MAX_MESH_TRIANGLES)).collect();
    let mut bounds = Bounds::EMPTY;
    for m in &scene.meshes {
        m.positions.iter().for_each(|p| bounds.add(Vec3::from(*p)));
    }
    scene.bounds = bounds;
    Ok(scene)
}

/// A camera node's viewpoint, where its world transform is usable.
pub(crate) fn viewpoint(name: String, world: Mat4) -> Option<crate::Viewpoint> {
    let (_, rotation, position) = world.to_scale_rotation_translation();
    (position.is_finite() && rotation.is_finite() && rotation.length() > 0.5).then(|| crate::Viewpoint {
        name,
        position,
        rotation: rotation.normalize(),
    })
}

/// An accessor's element shape and component type.
type Layout = (gltf::accessor::Dimensions, gltf::accessor::DataType);

fn read_primitive(primitive: &gltf::Primitive<'_>, buffers: &[Vec<u8>], world: Mat4, quantized: bool) -> Result<Mesh, String> {
    use gltf::Semantic;
    use gltf::accessor::{DataType as T, Dimensions as D};
    for (semantic, accessor) in primitive.attributes() {
        check_accessor(&accessor, buffers).map_err(|e| format!("attribute {semantic:?}: {e}"))?;
        // The layouts glTF allows (gltf's readers panic on others), and KHR_mesh_quantization's
        // integer ones where the file declares it.
        let (core, quantization): (&[Layout], &[Layout]) = match semantic {
            Semantic::Positions => (&[(D::Vec3, T::F32)], &[(D::Vec3, T::I8), (D::Vec3, T::U8), (D::Vec3, T::I16), (D::Vec3, T::U16)]),
            Semantic::Normals => (&[(D::Vec3, T::F32)], &[(D::Vec3, T::I8), (D::Vec3, T::I16)]),
            Semantic::Tangents => (&[(D::Vec4, T::F32)], &[(D::Vec4, T::I8), (D::Vec4, T::I16)]),
            Semantic::TexCoords(_) => (&[(D::Vec2, T::F32), (D::Vec2, T::U8), (D::Vec2, T::U16)], &[(D::Vec2, T::I8), (D::Vec2, T::I16)]),
            _ => (&[], &[]),
        };
        check_layout(&accessor, core, quantization, quantized).map_err(|e| format!("attribute {semantic:?}: {e}"))?;
    }
    if let Some(a) = primitive.indices() {
        check_accessor(&a, buffers).map_err(|e| format!("indices: {e}"))?;
        check_layout(&a, &[(D::Scalar, T::U8), (D::Scalar, T::U16), (D::Scalar, T::U32)], &[], quantized)
            .map_err(|e| format!("indices: {e}"))?;
    }
    let attribute = |s: Semantic| primitive.get(&s);
    let positions: Vec<[f32; 3]> =
        read_f32(attribute(Semantic::Positions).ok_or("has no POSITION attribute")?, buffers).ok_or("its POSITION data cannot be read")?;
    let n = positions.len();
    let indices: Vec<u32> = read_indices(primitive, buffers).unwrap_or_else(|| (0..n as u32).collect());
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("index {bad} is out of range for {n} vertices"));
    }
    let normals = attribute(Semantic::Normals).and_then(|a| read_f32::<3>(a, buffers));
    let uvs: Vec<[f32; 2]> = match attribute(Semantic::TexCoords(0)) {
        Some(a) => read_f32(a, buffers).ok_or("its TEXCOORD_0 data cannot be read")?,
        None => vec![[0.0, 0.0]; n],
    };
    world_mesh(&positions, normals, uvs, indices, world)
}

/// A primitive's arrays (indices in range) placed in the world by `world`: normals transformed (or
/// made, where the file has none), and the winding kept counter-clockwise under a mirroring.
pub(crate) fn world_mesh(
    positions: &[[f32; 3]],
    normals: Option<Vec<[f32; 3]>>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
    world: Mat4,
) -> Result<Mesh, String> {
    let n = positions.len();
    if !indices.len().is_multiple_of(3) {
        return Err(format!("{} indices is not a whole number of triangles", indices.len()));
    }
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let world_positions: Vec<[f32; 3]> = positions.iter().map(|p| world.transform_point3(Vec3::from(*p)).to_array()).collect();
    if world_positions.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
        return Err("vertex positions are not finite".into());
    }
    if let Some(far) = world_positions.iter().flatten().find(|c| c.abs() > crate::MAX_EXTENT_M) {
        return Err(format!(
            "a vertex lies {far:e} m from the origin, beyond the {:e} m physcam can fly (its size would overflow)",
            crate::MAX_EXTENT_M
        ));
    }
    let normals: Vec<[f32; 3]> = match normals {
        Some(ns) if n > 0 => ns.into_iter().map(|v| (normal_matrix * Vec3::from(v)).normalize_or_zero().to_array()).collect(),
        _ => smooth_normals(&world_positions, &indices),
    };
    if normals.len() != n {
        return Err(format!("{} normals for {n} positions", normals.len()));
    }
    if uvs.len() != n {
        return Err(format!("{} texture coordinates for {n} positions", uvs.len()));
    }
    // A mirroring transform flips the winding; keep triangles counter-clockwise from outside.
    let mut indices = indices;
    if world.determinant() < 0.0 {
        indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    }
    Ok(Mesh { positions: world_positions, normals, uvs, indices, material: 0 })
}

fn check_accessor(a: &gltf::Accessor<'_>, buffers: &[Vec<u8>]) -> Result<(), String> {
    let Some(view) = a.view() else { return Ok(()) }; // sparse-only accessors read as zeros
    let elem = a.size();
    let stride = view.stride().unwrap_or(elem);
    let needed = if a.count() == 0 { 0 } else { a.offset() + stride * (a.count() - 1) + elem };
    if needed > view.length() {
        return Err(format!("accessor {} needs {needed} bytes but its buffer view has {}", a.index(), view.length()));
    }
    if buffers.get(view.buffer().index()).is_none() {
        return Err(format!("accessor {} refers to a missing buffer", a.index()));
    }
    Ok(())
}

/// Whether accessor `a` has one of the `core` layouts, or of the `quantization` ones in a file that
/// declares KHR_mesh_quantization (any layout when both are empty).
fn check_layout(a: &gltf::Accessor<'_>, core: &[Layout], quantization: &[Layout], quantized: bool) -> Result<(), String> {
    let layout = (a.dimensions(), a.data_type());
    if (core.is_empty() && quantization.is_empty()) || core.contains(&layout) || (quantized && quantization.contains(&layout)) {
        Ok(())
    } else if quantization.contains(&layout) {
        Err(format!(
            "accessor {} holds {:?} of {:?}, which glTF allows only with KHR_mesh_quantization (not declared)",
            a.index(),
            layout.0,
            layout.1
        ))
    } else {
        Err(format!("accessor {} holds {:?} of {:?}, which glTF does not allow here", a.index(), layout.0, layout.1))
    }
}

/// An accessor's elements as floats: `f32` as stored, integers as their value, normalized integers
/// mapped to [0, 1] (unsigned) or [−1, 1] (signed) as glTF §3.11 says (`max(c / 127, −1)` for
/// bytes). `None` when the data is missing or of another width than `N`.
fn read_f32<const N: usize>(a: gltf::Accessor<'_>, buffers: &[Vec<u8>]) -> Option<Vec<[f32; N]>>
where
    [f32; N]: gltf::accessor::Item,
    [i8; N]: gltf::accessor::Item,
    [u8; N]: gltf::accessor::Item,
    [i16; N]: gltf::accessor::Item,
    [u16; N]: gltf::accessor::Item,
    [u32; N]: gltf::accessor::Item,
    [f32; N]: bytemuck::Pod,
{
    use gltf::accessor::{DataType as T, Iter};
    if a.dimensions().multiplicity() != N {
        return None;
    }
    if a.data_type() == T::F32
        && let Some(bytes) = packed(&a, buffers)
    {
        return Some(bytemuck::pod_collect_to_vec(bytes));
    }
    let get = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(Vec::as_slice);
    let norm = a.normalized();
    fn each<E: Copy, const N: usize>(items: impl Iterator<Item = [E; N]>, f: impl Fn(E) -> f32) -> Vec<[f32; N]> {
        items.map(|v| v.map(&f)).collect()
    }
    Some(match a.data_type() {
        T::F32 => Iter::<[f32; N]>::new(a, get)?.collect(),
        T::I8 => each(Iter::<[i8; N]>::new(a, get)?, |c| if norm { (f32::from(c) / 127.0).max(-1.0) } else { f32::from(c) }),
        T::U8 => each(Iter::<[u8; N]>::new(a, get)?, |c| if norm { f32::from(c) / 255.0 } else { f32::from(c) }),
        T::I16 => each(Iter::<[i16; N]>::new(a, get)?, |c| if norm { (f32::from(c) / 32767.0).max(-1.0) } else { f32::from(c) }),
        T::U16 => each(Iter::<[u16; N]>::new(a, get)?, |c| if norm { f32::from(c) / 65535.0 } else { f32::from(c) }),
        T::U32 => each(Iter::<[u32; N]>::new(a, get)?, |c| c as f32),
    })
}

/// A dense accessor's bytes where its elements lie back to back, on a little-endian machine (the
/// usual layout): read with one copy. Iterating element by element was most of a model's parse in
/// the page (~10× native: wasm's baseline tier runs the iterator's calls; #13). `None` otherwise
/// (strided, sparse, without a view): the iterator, the reference this fast path is tested against.
fn packed<'b>(a: &gltf::Accessor<'_>, buffers: &'b [Vec<u8>]) -> Option<&'b [u8]> {
    let view = a.view()?;
    if !cfg!(target_endian = "little") || a.sparse().is_some() || view.stride().is_some_and(|s| s != a.size()) {
        return None;
    }
    let start = view.offset().checked_add(a.offset())?;
    let len = a.count().checked_mul(a.size())?;
    // In range: `check_accessor` and `buffers` checked the accessor against its view and buffer.
    buffers.get(view.buffer().index())?.get(start..start.checked_add(len)?)
}

/// A primitive's indices as `u32` (`None`: no index accessor).
fn read_indices(primitive: &gltf::Primitive<'_>, buffers: &[Vec<u8>]) -> Option<Vec<u32>> {
    use gltf::accessor::DataType as T;
    let a = primitive.indices()?;
    match (a.data_type(), packed(&a, buffers)) {
        (T::U32, Some(bytes)) => Some(bytemuck::pod_collect_to_vec(bytes)),
        (T::U16, Some(bytes)) => Some(bytes.chunks_exact(2).map(|b| u32::from(u16::from_le_bytes([b[0], b[1]]))).collect()),
        _ => primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice)).read_indices().map(|i| i.into_u32().collect()),
    }
}

fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(positions[t[k] as usize]));
        let n = (b - a).cross(c - a); // area-weighted
        for k in t {
            acc[*k as usize] += n;
        }
    }
    acc.into_iter().map(|n| n.normalize_or(Vec3::Y).to_array()).collect()
}
