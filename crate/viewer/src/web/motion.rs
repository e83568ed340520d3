//! The phone's motion sensors: what `web/motion.js` hands over from `deviceorientation` and
//! `devicemotion`, and `motion()`'s Rust half.

use wasm_bindgen::prelude::*;

use super::{bridge, push, to_js};
use physcam_core::Command as SessionCommand;
use physcam_core::session::MotionEvent;
use physcam_input::motion::Attitude;

/// A `deviceorientation` reading (degrees; a null angle arrives as NaN) at the screen's angle,
/// at `time_ms` (the event's `timeStamp`: the clock egui's frames run on).
#[wasm_bindgen]
pub fn motion_reading(alpha: f64, beta: f64, gamma: f64, screen_angle: f64, time_ms: f64) {
    push(SessionCommand::Motion(MotionEvent::Reading(Attitude { alpha, beta, gamma }, screen_angle, time_ms / 1000.0)));
}

/// `devicemotion`'s rotation rate (°/s).
#[wasm_bindgen]
pub fn motion_rate(alpha: f64, beta: f64, gamma: f64) {
    if [alpha, beta, gamma].iter().all(|v| v.is_finite()) {
        push(SessionCommand::Motion(MotionEvent::Rate([alpha, beta, gamma])));
    }
}

/// The motion source on (`enableMotion()`, after any permission) or off.
#[wasm_bindgen]
pub fn motion_set(on: bool) {
    push(SessionCommand::Motion(MotionEvent::On(on)));
}

/// The readings stopped (the page was hidden): no torque until the next one, which is neutral.
#[wasm_bindgen]
pub fn motion_stop() {
    push(SessionCommand::Motion(MotionEvent::Stop));
}

/// `recentreMotion()`: the current attitude becomes neutral.
#[wasm_bindgen]
pub fn motion_recentre() {
    push(SessionCommand::Motion(MotionEvent::Recentre));
}

/// A message about the motion source (no HTTPS, a denied permission), shown over the view.
#[wasm_bindgen]
pub fn motion_message(text: String) {
    push(SessionCommand::Motion(MotionEvent::Message(text)));
}

/// `motion()`'s Rust half: on, live, attitudes, tilt, torque, force, calibration.
#[wasm_bindgen]
#[must_use]
pub fn api_motion() -> JsValue {
    to_js(&bridge().borrow().snapshot.motion)
}
