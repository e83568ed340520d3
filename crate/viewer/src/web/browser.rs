//! The browser's services: the page's JS helpers (`window.physcamPage`), `localStorage`, the
//! Gamepad API and page visibility, as the app's [`Platform`] and the session's [`Storage`].

use physcam_core::live::PadInput;
use physcam_core::storage::Storage;
use physcam_input::gamepad::PadReading;
use physcam_input::spacemouse::is_3d_mouse_pad_id;
use wasm_bindgen::prelude::*;

use crate::platform::Platform;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = physcamPage, js_name = pickFile)]
    fn js_pick_file(kind: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = fullscreen)]
    fn js_fullscreen();
    #[wasm_bindgen(js_namespace = physcamPage, js_name = loadSceneUrl)]
    fn js_load_scene_url(url: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = hidStatus)]
    fn js_hid_status() -> String;
    #[wasm_bindgen(js_namespace = physcamPage, js_name = hidRequest)]
    fn js_hid_request();
    #[wasm_bindgen(js_namespace = physcamPage, js_name = copyText)]
    fn js_copy_text(text: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = download)]
    fn js_download(name: &str, mime: &str, text: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = downloadBytes)]
    fn js_download_bytes(name: &str, mime: &str, bytes: &[u8]);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = takeStore)]
    fn js_take_store(op: &str, id: &str, arg: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = firstFrame)]
    fn js_first_frame(backend: &str);
    #[wasm_bindgen(js_namespace = physcamPage, js_name = enableMotion)]
    fn js_enable_motion();
    #[wasm_bindgen(js_namespace = physcamPage, js_name = disableMotion)]
    fn js_disable_motion();
    #[wasm_bindgen(js_namespace = physcamPage, js_name = motionStatus)]
    fn js_motion_status() -> String;
    #[wasm_bindgen(js_namespace = physcamPage, js_name = room)]
    fn js_room(op: &str, arg: &str);
}

/// The browser as the app's [`Platform`].
pub struct Browser;

/// `localStorage` as the session's [`Storage`].
pub struct LocalStorage;

impl Storage for LocalStorage {
    fn get(&self, key: &str) -> Option<String> {
        web_sys::window()?.local_storage().ok()??.get_item(key).ok()?
    }
    fn set(&self, key: &str, value: &str) {
        if let Some(s) = web_sys::window().and_then(|w| w.local_storage().ok().flatten()) {
            let _ = s.set_item(key, value); // quota or privacy mode: autosave is best effort
        }
    }
}

impl Platform for Browser {
    fn css_width(&self) -> Option<f32> {
        web_sys::window().and_then(|w| w.inner_width().ok()).and_then(|v| v.as_f64()).map(|v| v as f32)
    }
    fn motion_status(&self) -> crate::platform::MotionStatus {
        serde_json::from_str(&js_motion_status()).unwrap_or_default()
    }
    fn enable_motion(&self) {
        js_enable_motion();
    }
    fn disable_motion(&self) {
        js_disable_motion();
    }
    fn room(&self, op: &str, arg: &str) {
        js_room(op, arg);
    }
    fn coarse_pointer(&self) -> bool {
        web_sys::window().and_then(|w| w.match_media("(pointer: coarse)").ok().flatten()).is_some_and(|q| q.matches())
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
    fn download(&self, name: &str, mime: &str, text: &str) {
        js_download(name, mime, text);
    }
    fn download_bytes(&self, name: &str, mime: &str, bytes: &[u8]) {
        js_download_bytes(name, mime, bytes);
    }
    fn take_store(&self, op: &str, id: &str, arg: &str) {
        js_take_store(op, id, arg);
    }
    fn pick_file(&self, kind: &str) {
        js_pick_file(kind);
    }
    fn fullscreen(&self) {
        js_fullscreen();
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
            if pad.mapping() != web_sys::GamepadMappingType::Standard && is_3d_mouse_pad_id(&id) && axes.len() >= 6 {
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
