//! Services the browser provides, behind a trait so the app's logic has no web-sys in it. Storage
//! is `physcam_core::storage::Storage`, a trait of its own, since the session owns it.

use physcam_core::live::PadInput;

/// What the app asks of its host page.
pub trait Platform {
    /// Replaces the URL fragment without adding history (`history.replaceState`).
    fn set_fragment(&self, fragment: &str);
    /// The page URL without its fragment.
    fn page_url(&self) -> String;
    /// Copies text to the clipboard.
    fn copy_text(&self, text: &str);
    /// Offers a file for download: `name` with its extension, `mime` its media type.
    fn download(&self, name: &str, mime: &str, text: &str);
    /// Offers binary data for download (a `.glb`).
    fn download_bytes(&self, name: &str, mime: &str, bytes: &[u8]);
    /// The browser's take list (IndexedDB): `"put"` (`arg`: the take document), `"delete"`,
    /// `"rename"` (`arg`: the new name), `"open"` (the page hands it back to the app), `"download"`.
    /// The new list arrives as a bridge command.
    fn take_store(&self, op: &str, id: &str, arg: &str);
    /// Opens a file picker: `"scene"` (glTF), `"params"`, `"take"` or `"lesson"` (JSON).
    fn pick_file(&self, kind: &str);
    /// Asks for full screen (must follow a user gesture).
    fn fullscreen(&self);
    /// Fetches and loads a scene from a URL (the result arrives as a bridge command).
    fn load_scene_url(&self, url: &str);
    /// Why WebHID cannot be used here, or `Ok` when it can.
    fn hid_available(&self) -> Result<(), String>;
    /// Asks the browser for a 3D mouse (must follow a user gesture).
    fn hid_request(&self);
    /// The connected gamepads.
    fn gamepads(&self) -> Vec<PadInput>;
    /// Whether the page is visible and focused.
    fn page_active(&self) -> bool;
    /// The first frame with the scene is being drawn on `backend`; the page may announce readiness
    /// once the current frame has been painted.
    fn first_frame(&self, backend: &str);
    /// Whether the main pointer is a finger (`(pointer: coarse)`): a phone or tablet.
    fn coarse_pointer(&self) -> bool {
        false
    }
    /// The page's width in CSS pixels, where the host knows it (the canvas's drawing buffer can
    /// lag a change of pixel ratio by a frame; the layout is chosen from this).
    fn css_width(&self) -> Option<f32> {
        None
    }
    /// What the browser offers for the phone's motion.
    fn motion_status(&self) -> MotionStatus {
        MotionStatus { available: false, secure: false, permission: "unneeded".into() }
    }
    /// Starts the motion source, asking for permission where the browser does (must follow a
    /// tap); a refusal is said over the view.
    fn enable_motion(&self) {}
    /// Stops the motion source.
    fn disable_motion(&self) {}
    /// The room's socket: `"open"` a room as lecturer (`arg`: the name), `"join"` one (`arg`: the
    /// code), `"leave"`.
    fn room(&self, _op: &str, _arg: &str) {}
}

/// The browser's side of the phone's motion (`motion()`'s first three fields).
#[derive(Clone, Debug, Default, serde::Deserialize)]
pub struct MotionStatus {
    /// The browser has orientation events.
    pub available: bool,
    /// The page is a secure context (HTTPS or localhost): motion needs it.
    pub secure: bool,
    /// `granted`, `denied`, `prompt` (iOS, not asked yet) or `unneeded`.
    pub permission: String,
}

/// A host with none of these services (native builds, tests).
#[derive(Debug, Default)]
pub struct NoPlatform;

impl Platform for NoPlatform {
    fn set_fragment(&self, _fragment: &str) {}
    fn page_url(&self) -> String {
        "http://127.0.0.1:8080/".into()
    }
    fn copy_text(&self, _text: &str) {}
    fn download(&self, _name: &str, _mime: &str, _text: &str) {}
    fn download_bytes(&self, _name: &str, _mime: &str, _bytes: &[u8]) {}
    fn take_store(&self, _op: &str, _id: &str, _arg: &str) {}
    fn pick_file(&self, _kind: &str) {}
    fn fullscreen(&self) {}
    fn load_scene_url(&self, _url: &str) {}
    fn hid_available(&self) -> Result<(), String> {
        Err("WebHID is only available in the browser".into())
    }
    fn hid_request(&self) {}
    fn gamepads(&self) -> Vec<PadInput> {
        Vec::new()
    }
    fn page_active(&self) -> bool {
        true
    }
    fn first_frame(&self, _backend: &str) {}
}
