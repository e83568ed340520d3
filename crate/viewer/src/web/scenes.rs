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

/// Parses a scene now (throws with the message; the old scene stays) and shows it next frame.
/// `names` and `files` are the fetched external files, in the same order. Returns JSON
/// `{triangles, bounds: {min, max}, warnings}` (bounds in the file's metres).
///
/// # Errors
/// A malformed or unsupported file.
#[wasm_bindgen]
pub fn api_load_scene(
    bytes: &[u8],
    name: String,
    url: Option<String>,
    names: Vec<String>,
    files: Vec<js_sys::Uint8Array>,
) -> Result<String, JsError> {
    show(physcam_scene::load_with(bytes, &external(names, &files)), name, url)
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

/// In the scene worker: parses a scene and returns it as one buffer for [`api_load_parsed`].
/// Touches nothing of the page (the worker has no app).
///
/// # Errors
/// A malformed or unsupported file (the message `api_load_scene` would give, without the name).
#[wasm_bindgen]
pub fn api_parse_scene(bytes: &[u8], names: Vec<String>, files: Vec<js_sys::Uint8Array>) -> Result<Vec<u8>, JsError> {
    physcam_scene::load_with(bytes, &external(names, &files)).map(|s| s.to_transfer()).map_err(|e| JsError::new(&e.to_string()))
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
