//! Scenes across the page boundary: parsed here on the main thread (small files), or in the scene
//! worker (`web/scene-worker.js`, big files: the worker runs this same module and sends the parsed
//! scene as one transferable buffer, `physcam_scene::Scene::to_transfer`).

use std::collections::HashMap;
use std::sync::Arc;

use physcam_scene::Scene;
use wasm_bindgen::prelude::*;

use super::push;
use crate::bridge::Command;

/// The external files a `.gltf` needs, for the page to fetch.
///
/// # Errors
/// The bytes are not glTF.
#[wasm_bindgen]
pub fn api_external_uris(bytes: &[u8]) -> Result<Vec<String>, JsError> {
    physcam_scene::external_uris(bytes).map_err(|e| JsError::new(&e.to_string()))
}

/// Every image of a scene as stored, for the page to decode with the browser's decoders (PNG, JPEG,
/// WebP, AVIF: the wasm carries none). An array, in image order, of `{mime, bytes}` or, for an
/// image whose bytes cannot be had, the reason (a string).
///
/// # Errors
/// The bytes are not a readable glTF (the load after this says so with the file's name).
#[wasm_bindgen]
pub fn api_scene_images(bytes: &[u8], names: Vec<String>, files: Vec<js_sys::Uint8Array>) -> Result<js_sys::Array, JsError> {
    let images = physcam_scene::encoded_images(bytes, &external(names, &files)).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(images
        .into_iter()
        .map(|image| -> JsValue {
            match image {
                Ok(image) => {
                    let o = js_sys::Object::new();
                    // Setting a fresh object's own data properties cannot fail.
                    let _ = js_sys::Reflect::set(&o, &"mime".into(), &image.mime.map_or(JsValue::NULL, |m| m.into()));
                    let _ = js_sys::Reflect::set(&o, &"bytes".into(), &js_sys::Uint8Array::from(image.bytes.as_slice()));
                    o.into()
                }
                Err(reason) => reason.into(),
            }
        })
        .collect())
}

/// Parses a scene now (throws with the message; the old scene stays) and shows it next frame.
/// `names` and `files` are the fetched external files, in the same order; `sizes` (width, height
/// per image), `pixels` (RGBA) and `errors` (empty where decoded) are the page's decoding of
/// [`api_scene_images`]' images. Returns JSON `{triangles, bounds: {min, max}, warnings}` (bounds
/// in the file's metres).
///
/// # Errors
/// A malformed or unsupported file.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn api_load_scene(
    bytes: &[u8],
    name: String,
    url: Option<String>,
    names: Vec<String>,
    files: Vec<js_sys::Uint8Array>,
    sizes: Vec<u32>,
    pixels: Vec<js_sys::Uint8Array>,
    errors: Vec<String>,
) -> Result<String, JsError> {
    let decoded = Decoded { sizes, pixels, errors };
    show(
        physcam_scene::load_decoded(bytes, &external(names, &files), &mut |i, _| decoded.texture(i)).map(|s| decoded.explain(s)),
        name,
        url,
    )
}

/// The page's decoding of a scene's images (see [`api_load_scene`]).
struct Decoded {
    sizes: Vec<u32>,
    pixels: Vec<js_sys::Uint8Array>,
    errors: Vec<String>,
}

impl Decoded {
    fn texture(&self, i: usize) -> Result<physcam_scene::Texture, String> {
        match (self.errors.get(i), self.sizes.get(2 * i..2 * i + 2), self.pixels.get(i)) {
            (Some(e), _, _) if !e.is_empty() => Err(e.clone()),
            (_, Some(&[width, height]), Some(p)) => Ok(physcam_scene::Texture { width, height, rgba: p.to_vec() }),
            _ => Err("the page did not decode it".into()),
        }
    }

    /// The page's reason for each image it could not have (its file's fetch failed: which file,
    /// what the server answered) in place of the reader's, which knows only that no bytes came.
    fn explain(&self, mut scene: Scene) -> Scene {
        for (i, why) in self.errors.iter().enumerate().filter(|(_, e)| !e.is_empty()) {
            let skipped = physcam_scene::image_skipped(i, "");
            if let Some(w) = scene.warnings.iter_mut().find(|w| w.starts_with(&skipped)) {
                *w = physcam_scene::image_skipped(i, why);
            }
        }
        scene
    }
}

fn external(names: Vec<String>, files: &[js_sys::Uint8Array]) -> HashMap<String, Vec<u8>> {
    names.into_iter().zip(files.iter().map(js_sys::Uint8Array::to_vec)).collect()
}

/// Hands a parsed scene to the app (or reports why there is none); returns `api_load_scene`'s JSON.
fn show(scene: Result<Scene, physcam_scene::SceneError>, name: String, url: Option<String>) -> Result<String, JsError> {
    match scene {
        Ok(scene) => {
            let info = serde_json::json!({
                "triangles": scene.triangle_count(),
                "bounds": { "min": scene.bounds.min.to_array(), "max": scene.bounds.max.to_array() },
                "warnings": scene.warnings,
            });
            push(Command::LoadScene { scene: Arc::new(scene), name, url });
            Ok(info.to_string())
        }
        Err(e) => {
            let message = format!("{name}: {e}");
            push(Command::SceneError(message.clone()));
            Err(JsError::new(&message))
        }
    }
}

/// In the scene worker: parses a scene (its images decoded by the worker, as for [`api_load_scene`])
/// and returns it as one buffer for [`api_load_parsed`].
/// Touches nothing of the page (the worker has no app).
///
/// # Errors
/// A malformed or unsupported file (the message `api_load_scene` would give, without the name).
#[wasm_bindgen]
pub fn api_parse_scene(
    bytes: &[u8],
    names: Vec<String>,
    files: Vec<js_sys::Uint8Array>,
    sizes: Vec<u32>,
    pixels: Vec<js_sys::Uint8Array>,
    errors: Vec<String>,
) -> Result<Vec<u8>, JsError> {
    let decoded = Decoded { sizes, pixels, errors };
    physcam_scene::load_decoded(bytes, &external(names, &files), &mut |i, _| decoded.texture(i))
        .map(|s| decoded.explain(s).to_transfer())
        .map_err(|e| JsError::new(&e.to_string()))
}

/// On the page: shows a scene the worker parsed ([`api_parse_scene`]'s buffer), as
/// [`api_load_scene`] does a file.
///
/// # Errors
/// The buffer does not hold a parsed scene.
#[wasm_bindgen]
pub fn api_load_parsed(parsed: js_sys::Uint8Array, name: String, url: Option<String>) -> Result<String, JsError> {
    show(Scene::from_transfer_in(&JsBytes(parsed)), name, url)
}

/// The worker's buffer, read from JS a piece at a time (not copied whole into the heap first).
struct JsBytes(js_sys::Uint8Array);

impl physcam_scene::TransferSource for JsBytes {
    fn byte_len(&self) -> usize {
        self.0.length() as usize
    }

    fn copy_into(&self, at: usize, out: &mut [u8]) {
        // Offsets fit in u32: a Uint8Array's length does (wasm32).
        self.0.subarray(at as u32, (at + out.len()) as u32).copy_to(out);
    }
}

/// Reports a scene that could not even be fetched.
#[wasm_bindgen]
pub fn api_scene_error(message: String) {
    push(Command::SceneError(message));
}

/// Reports a scene load that was cancelled (by the user, or by opening another scene).
#[wasm_bindgen]
pub fn api_scene_cancelled(message: String) {
    push(Command::SceneCancelled(message));
}

/// Stops uploading a scene still going up (its load was cancelled); the shown scene stays.
#[wasm_bindgen]
pub fn api_cancel_upload() {
    push(Command::CancelUpload);
}

/// The wasm heap's size, bytes (it grows and never shrinks; freed scenes' memory is reused).
#[wasm_bindgen]
#[must_use]
pub fn api_memory_bytes() -> f64 {
    (core::arch::wasm32::memory_size(0) * 65536) as f64
}
