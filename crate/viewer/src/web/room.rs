//! `window.physcam`'s room members (the socket is `web/page/room.js`'s; the protocol the
//! session's, `physcam_core::room`).

use physcam_core::Command as SessionCommand;
use physcam_protocol::Role;
use wasm_bindgen::prelude::*;

use super::{bridge, push, to_js};

/// The lecturer's room opened on the server (`POST /rooms`' answer).
#[wasm_bindgen]
pub fn api_room_open(code: String, token: String, name: String) {
    push(SessionCommand::OpenRoom { code, token, name });
}

/// Joins room `code` as `role` (`student` or `phone`).
///
/// # Errors
/// Not a room code, or another role.
#[wasm_bindgen]
pub fn api_room_join(code: &str, role: &str, name: String) -> Result<(), JsError> {
    let role = match role {
        "student" => Role::Student,
        "phone" => Role::Phone,
        other => {
            return Err(JsError::new(&format!(
                "`{other}` is not a way to join a room: `student` or `phone` (the lecturer opens the room: openRoom())."
            )));
        }
    };
    let code = code.trim().to_ascii_uppercase();
    if !physcam_protocol::is_code(&code) {
        return Err(JsError::new(&format!("`{code}` is not a room code: it has 8 letters and digits, as the lecturer's screen shows.")));
    }
    push(SessionCommand::JoinRoom { code, role, name });
    Ok(())
}

/// Leaves the room.
#[wasm_bindgen]
pub fn api_room_leave() {
    push(SessionCommand::LeaveRoom);
}

/// `physcam.follow(on)`.
#[wasm_bindgen]
pub fn api_follow(on: bool) {
    push(SessionCommand::Follow(on));
}

/// `physcam.allowPhone(id)`.
#[wasm_bindgen]
pub fn api_allow_phone(id: u32) {
    push(SessionCommand::AllowPhone(id));
}

/// The socket opened.
#[wasm_bindgen]
pub fn api_room_opened() {
    push(SessionCommand::RoomOpened);
}

/// The socket closed (`reason`: the server's, if it gave one).
#[wasm_bindgen]
pub fn api_room_closed(reason: Option<String>) {
    push(SessionCommand::RoomClosed(reason));
}

/// A message arrived.
#[wasm_bindgen]
pub fn api_room_message(text: String) {
    push(SessionCommand::RoomMessage(text));
}

/// Whether the page's server has rooms: `why` they are off (one sentence), or none.
#[wasm_bindgen]
pub fn api_rooms_off(why: Option<String>) {
    push(SessionCommand::RoomsOff(why));
}

/// Something about the room went wrong on the page (shown over the view).
#[wasm_bindgen]
pub fn api_room_error(text: String) {
    push(SessionCommand::Error(text));
}

/// What the session has to say to the room, in order (taken).
#[wasm_bindgen]
#[must_use]
pub fn api_room_outbox() -> Vec<String> {
    std::mem::take(&mut bridge().borrow_mut().room_outbox)
}

/// `physcam.room()`.
#[wasm_bindgen]
#[must_use]
pub fn api_room() -> JsValue {
    to_js(&bridge().borrow().snapshot.room)
}

/// `physcam.classCameras()`.
#[wasm_bindgen]
#[must_use]
pub fn api_class_cameras() -> JsValue {
    to_js(&bridge().borrow().snapshot.class_cameras)
}
