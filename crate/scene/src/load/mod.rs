//! glTF 2.0 → [`Scene`].

use std::borrow::Cow;
use std::collections::HashMap;

use base64::Engine as _;
use glam::{Mat3, Mat4, Vec3};

use crate::{Bounds, Material, Mesh, Scene, SceneError, Texture};

mod accessor;
mod preflight;

#[cfg(feature = "writer")]
pub(crate) use self::accessor::world_mesh;
use self::accessor::*;
use self::preflight::*;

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

/// The external (non-data) URIs of buffers and images a `.gltf` refers to, for the caller to fetch
/// and pass to [`load_with`].
///
/// # Errors
/// The bytes are not a glTF document.
pub fn external_uris(bytes: &[u8]) -> Result<Vec<String>, SceneError> {
    let parsed = parse_with(bytes, false)?;
    let mut uris: Vec<String> = parsed
        .document
        .buffers()
        .filter_map(|b| match b.source() {
            gltf::buffer::Source::Uri(u) if !u.starts_with("data:") => Some(u.to_owned()),
            _ => None,
        })
        .chain(parsed.document.images().filter_map(|i| match i.source() {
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
/// The .glb's binary chunk and the external files are borrowed (not copied: a model's megabytes).
fn buffers<'a>(parsed: &mut Parsed<'a>, external: &'a HashMap<String, Vec<u8>>) -> Result<Vec<Cow<'a, [u8]>>, SceneError> {
    let mut blob = parsed.blob.take();
    let doc = &parsed.document;
    let mut buffers: Vec<Cow<'a, [u8]>> = Vec::new();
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
        if end > buffers.get(view.buffer().index()).map_or(0, |b| b.len()) {
            return Err(fail(format!("buffer view {} reaches byte {end}, past the end of buffer {}", view.index(), view.buffer().index())));
        }
    }
    Ok(buffers)
}

/// An image's encoded bytes: from its buffer view, a data URI or an external file.
fn image_bytes(image: &gltf::Image<'_>, buffers: &[Cow<'_, [u8]>], external: &HashMap<String, Vec<u8>>) -> Result<Vec<u8>, SceneError> {
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let b = &buffers[view.buffer().index()];
            Ok(b[view.offset()..view.offset() + view.length()].to_vec())
        }
        gltf::image::Source::Uri { uri, .. } => resolve(uri, external, &format!("image {}", image.index())).map(Cow::into_owned),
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

fn resolve<'a>(uri: &str, external: &'a HashMap<String, Vec<u8>>, what: &str) -> Result<Cow<'a, [u8]>, SceneError> {
    if uri.starts_with("data:") {
        return data_uri(uri).map(Cow::Owned);
    }
    external
        .get(uri)
        .map(|b| Cow::Borrowed(b.as_slice()))
        .ok_or_else(|| fail(format!("{what} `{uri}` is an external file; load the scene from its URL (or as .glb) so it can be fetched")))
}

/// The warning for image `index` left out of the scene, and why.
#[must_use]
pub fn image_skipped(index: usize, why: &str) -> String {
    format!("image {index} skipped (drawn untextured): {why}")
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
    let mut parsed = parse(bytes)?;
    let buffers = buffers(&mut parsed, external)?;
    Ok(parsed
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
    let mut parsed = parse(bytes)?;
    let buffers = buffers(&mut parsed, external)?;
    let (doc, json) = (&parsed.document, &parsed.json);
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
            Err(e) => scene.warnings.push(image_skipped(image.index(), &e.to_string())),
        }
    }
    scene.materials.push(Material::default());
    scene.materials.extend(crate::material::read_all(json, &image_slot, &mut scene.warnings));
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
