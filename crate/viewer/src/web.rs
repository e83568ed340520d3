//! The web shell: starts eframe on the page's canvas and exports the functions that
//! `web/physcam.js` wraps into `window.physcam` and the WebHID shim.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::Arc;

use wasm_bindgen::prelude::*;

use crate::app::ViewerApp;
use crate::bridge::{Bridge, BridgeHandle, Command};
use crate::platform::{PadInput, Platform};
use physcam_dynamics::Params;
use physcam_input::gamepad::PadReading;

thread_local! {
    static BRIDGE: BridgeHandle = Rc::new(RefCell::new(Bridge::default()));
}

fn bridge() -> BridgeHandle {
    BRIDGE.with(Rc::clone)
}

fn push(c: Command) {
    bridge().borrow_mut().commands.push(c);
}

#[wasm_bindgen]
extern "C" {
    /// `web/physcam.js`: shows the error overlay.
    #[wasm_bindgen(js_namespace = physcamPage, js_name = showFatal)]
    fn show_fatal(title: &str, detail: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = pickFile)]
    fn js_pick_file(kind: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = loadSceneUrl)]
    fn js_load_scene_url(url: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = hidStatus)]
    fn js_hid_status() -> String;
    #[wasm_bindgen(js_namespace = physcamPage, js_name = hidRequest)]
    fn js_hid_request();
    #[wasm_bindgen(js_namespace = physcamPage, js_name = copyText)]
    fn js_copy_text(text: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = download)]
    fn js_download(name: &str, text: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = firstFrame)]
    fn js_first_frame(backend: &str);
}

/// The browser as the app's [`Platform`].
struct Browser;

impl Platform for Browser {
    fn storage_get(&self, key: &str) -> Option<String> {
        web_sys::window()?.local_storage().ok()??.get_item(key).ok()?
    }
    fn storage_set(&self, key: &str, value: &str) {
        if let Some(s) = web_sys::window().and_then(|w| w.local_storage().ok().flatten()) {
            let _ = s.set_item(key, value); // quota or privacy mode: autosave is best effort
        }
    }
    fn set_fragment(&self, fragment: &str) {
        if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}")));
        }
    }
    fn page_url(&self) -> String {
        let Some(loc) = web_sys::window().map(|w| w.location()) else { return String::new() };
        format!("{}{}{}", loc.origin().unwrap_or_default(), loc.pathname().unwrap_or_default(), loc.search().unwrap_or_default())
    }
    fn copy_text(&self, text: &str) {
        js_copy_text(text);
    }
    fn download(&self, name: &str, text: &str) {
        js_download(name, text);
    }
    fn pick_file(&self, kind: &str) {
        js_pick_file(kind);
    }
    fn load_scene_url(&self, url: &str) {
        js_load_scene_url(url);
    }
    fn hid_available(&self) -> Result<(), String> {
        let status = js_hid_status();
        if status == "ok" { Ok(()) } else { Err(status) }
    }
    fn hid_request(&self) {
        js_hid_request();
    }
    fn gamepads(&self) -> Vec<PadInput> {
        let Some(pads) = web_sys::window().and_then(|w| w.navigator().get_gamepads().ok()) else { return Vec::new() };
        let mut out = Vec::new();
        for pad in pads.iter() {
            if pad.is_null() || pad.is_undefined() {
                continue;
            }
            // Unchecked: page scripts (tests, polyfills) may supply plain objects with the same shape.
            let pad = pad.unchecked_into::<web_sys::Gamepad>();
            if !pad.connected() {
                continue;
            }
            let axes: Vec<f64> = pad.axes().iter().filter_map(|a| a.as_f64()).collect();
            let buttons: Vec<f64> = pad.buttons().iter().map(|b| b.unchecked_into::<web_sys::GamepadButton>().value()).collect();
            let id = pad.id();
            let lower = id.to_lowercase();
            // Chromium names pads "Name (Vendor: 256f Product: c635)"; Logitech's 046d also makes
            // ordinary gamepads, so it counts only with a Space… product name.
            let is_3d_mouse =
                lower.contains("3dconnexion") || lower.contains("256f") || (lower.contains("046d") && lower.contains("space"));
            if pad.mapping() != web_sys::GamepadMappingType::Standard && is_3d_mouse && axes.len() >= 6 {
                let mut a = [0.0; 6];
                a.copy_from_slice(&axes[..6]);
                let bits = buttons.iter().enumerate().filter(|(_, v)| **v > 0.5).fold(0u32, |acc, (i, _)| acc | (1 << i.min(31)));
                out.push(PadInput::SpaceMouse { name: id, axes: a, buttons: bits });
            } else {
                out.push(PadInput::Standard(PadReading { axes, buttons }));
            }
        }
        out
    }
    fn first_frame(&self, backend: &str) {
        js_first_frame(backend);
    }
    fn page_active(&self) -> bool {
        web_sys::window()
            .and_then(|w| w.document())
            .is_some_and(|d| d.visibility_state() == web_sys::VisibilityState::Visible && d.has_focus().unwrap_or(true))
    }
}

/// Starts the viewer on the canvas with id `canvas_id`. `force_webgl2` skips WebGPU.
///
/// # Errors
/// No canvas, or neither WebGPU nor WebGL2 could be initialised.
#[wasm_bindgen]
pub async fn start(canvas_id: String, force_webgl2: bool) -> Result<(), JsValue> {
    let _ = console_log();
    std::panic::set_hook(Box::new(|info| {
        let message = info.to_string();
        web_sys::console::error_1(&message.clone().into());
        show_fatal("physcam stopped: a Rust panic", &message);
    }));
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let canvas = document
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| format!("no element with id `{canvas_id}`"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    let mut options = eframe::WebOptions { depth_buffer: crate::render::DEPTH_BITS, ..Default::default() };
    if force_webgl2 && let eframe::egui_wgpu::WgpuSetup::CreateNew(ref mut create) = options.wgpu_options.wgpu_setup {
        create.instance_descriptor.backends = wgpu::Backends::GL;
    }
    let fragment = web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default();
    let runner = eframe::WebRunner::new();
    runner.start(canvas, options, Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, Box::new(Browser), bridge(), &fragment))))).await
}

fn console_log() -> Result<(), log::SetLoggerError> {
    struct Console;
    impl log::Log for Console {
        fn enabled(&self, m: &log::Metadata<'_>) -> bool {
            m.level() <= log::Level::Info
        }
        fn log(&self, r: &log::Record<'_>) {
            if self.enabled(r.metadata()) && r.target().starts_with("physcam") {
                web_sys::console::log_1(&format!("{}: {}", r.level(), r.args()).into());
            }
        }
        fn flush(&self) {}
    }
    static LOGGER: Console = Console;
    log::set_logger(&LOGGER).map(|()| log::set_max_level(log::LevelFilter::Info))
}

/// `physcam.state()` as JSON.
#[wasm_bindgen]
#[must_use]
pub fn api_state() -> String {
    bridge().borrow().snapshot.state.clone()
}

/// `physcam.params()` as JSON.
#[wasm_bindgen]
#[must_use]
pub fn api_params() -> String {
    bridge().borrow().snapshot.params.clone()
}

/// `physcam.presets()`: every preset with its comment and document, as JSON.
#[wasm_bindgen]
#[must_use]
pub fn api_presets() -> String {
    let list: Vec<serde_json::Value> = physcam_dynamics::PRESETS
        .iter()
        .map(|p| serde_json::json!({ "name": p.name, "comment": p.comment, "params": (p.build)().to_value() }))
        .collect();
    serde_json::Value::Array(list).to_string()
}

/// `physcam.messages()`: the messages shown over the view recently, as JSON.
#[wasm_bindgen]
#[must_use]
pub fn api_messages() -> String {
    bridge().borrow().snapshot.messages.clone()
}

/// `physcam.stats()` as JSON.
#[wasm_bindgen]
#[must_use]
pub fn api_stats() -> String {
    bridge().borrow().snapshot.stats.clone()
}

/// The share link's fragment (`p=…`).
#[wasm_bindgen]
#[must_use]
pub fn api_fragment() -> String {
    bridge().borrow().snapshot.fragment.clone()
}

/// The backend once the first frame with the scene was rendered, else empty.
#[wasm_bindgen]
#[must_use]
pub fn api_ready_backend() -> String {
    bridge().borrow().snapshot.backend.clone().unwrap_or_default()
}

/// `physcam.setParams(doc)`: validates now (throws with the message), applies next frame.
///
/// # Errors
/// The document is invalid; the message names the key.
#[wasm_bindgen]
pub fn api_set_params(json: &str) -> Result<(), JsError> {
    let p = Params::from_json(json).map_err(|e| JsError::new(&e.to_string()))?;
    let b = bridge();
    let mut b = b.borrow_mut();
    b.snapshot.params = p.to_value().to_string(); // params() reflects it at once
    b.commands.push(Command::SetParams(Box::new(p)));
    Ok(())
}

/// The external files a `.gltf` needs, for the page to fetch.
///
/// # Errors
/// The bytes are not glTF.
#[wasm_bindgen]
pub fn api_external_uris(bytes: &[u8]) -> Result<Vec<String>, JsError> {
    physcam_scene::external_uris(bytes).map_err(|e| JsError::new(&e.to_string()))
}

/// Parses a scene now (throws with the message; the old scene stays) and shows it next frame.
/// `names` and `files` are the fetched external files, in the same order.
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
) -> Result<u32, JsError> {
    let external: HashMap<String, Vec<u8>> = names.into_iter().zip(files.iter().map(js_sys::Uint8Array::to_vec)).collect();
    match physcam_scene::load_with(bytes, &external) {
        Ok(scene) => {
            let tris = scene.triangle_count() as u32;
            push(Command::LoadScene { scene: Arc::new(scene), name, url });
            Ok(tris)
        }
        Err(e) => {
            let message = format!("{name}: {e}");
            push(Command::SceneError(message.clone()));
            Err(JsError::new(&message))
        }
    }
}

/// Reports a scene that could not even be fetched.
#[wasm_bindgen]
pub fn api_scene_error(message: String) {
    push(Command::SceneError(message));
}

/// Imported parameter file text.
#[wasm_bindgen]
pub fn api_import_params(text: String) {
    push(Command::ImportParams(text));
}

/// Puts the camera back home.
#[wasm_bindgen]
pub fn api_reset_camera() {
    push(Command::ResetCamera);
}

/// Test hook: makes the app panic on its next frame.
#[wasm_bindgen]
pub fn api_test_panic() {
    push(Command::Panic);
}

/// WebHID: a device was opened. `bits` and `full_scale` come from the report descriptor (0: unknown).
#[wasm_bindgen]
pub fn hid_connected(id: u32, vendor: u16, product: u16, name: String, bits: u8, full_scale: i32) {
    push(Command::HidConnected { id, vendor, product, name, bits, full_scale });
}

/// WebHID: an input report (`data` without the id byte), at `time_ms` (event timeStamp).
#[wasm_bindgen]
pub fn hid_report(id: u32, report_id: u8, data: &[u8], time_ms: f64) {
    push(Command::HidReport { id, report_id, data: data.to_vec(), time_s: time_ms / 1000.0 });
}

/// WebHID: the device went away.
#[wasm_bindgen]
pub fn hid_disconnected(id: u32) {
    push(Command::HidDisconnected { id });
}

/// WebHID: a message to show (open() failed, permission denied).
#[wasm_bindgen]
pub fn hid_message(text: String) {
    push(Command::HidMessage(text));
}
