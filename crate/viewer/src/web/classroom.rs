//! The page API of the classroom: cameras and their panes, comparisons, lessons, viewpoints,
//! the overview and the UI scale.

use wasm_bindgen::prelude::*;

use super::{bridge, push, to_js};
use crate::bridge::Command;
use physcam_core::Command as SessionCommand;

/// `physcam.cameras()`: each camera's state and parameter document.
#[wasm_bindgen]
#[must_use]
pub fn api_cameras() -> JsValue {
    to_js(&bridge().borrow().snapshot.cameras)
}

/// `physcam.compare(docs)`: `json` is a list of views (preset names, parameter documents, or
/// `{name, preset|params}`), validated now (throws; nothing changes), applied next frame.
///
/// # Errors
/// The list's first problem, with its place.
#[wasm_bindgen]
pub fn api_compare(json: &str) -> Result<(), JsError> {
    let value: serde_json::Value =
        serde_json::from_str(json).map_err(|e| JsError::new(&format!("compare takes a list of views: not JSON ({e})")))?;
    let views =
        physcam_core::lesson::parse_views(&value, "views").map_err(|e| JsError::new(&format!("The comparison cannot be set up: {e}.")))?;
    if views.is_empty() {
        return Err(JsError::new("The comparison cannot be set up: it needs 1 to 4 views."));
    }
    push(SessionCommand::Compare(views.into_iter().map(|v| (v.name, v.params)).collect()));
    Ok(())
}

/// `physcam.lesson(doc)`: `json` is a lesson document or `"builtin"`; opens it at `step`. A bad
/// one throws with the message (and shows it), changing nothing. `source`: the URL it came from
/// (share links reopen it).
///
/// # Errors
/// The document's first problem, with its place.
#[wasm_bindgen]
pub fn api_lesson(json: &str, step: u32, source: Option<String>) -> Result<(), JsError> {
    let lesson = if json.trim() == "builtin" {
        physcam_core::lesson::builtin()
    } else {
        match physcam_core::lesson::Lesson::from_json(json) {
            Ok(l) => l,
            Err(e) => {
                let message = format!("This lesson cannot be opened: {e}.");
                push(SessionCommand::Error(message.clone()));
                return Err(JsError::new(&message));
            }
        }
    };
    let step = (step as usize).min(lesson.steps.len() - 1);
    let source = source.or_else(|| (json.trim() == "builtin").then(|| "builtin".to_owned()));
    push(SessionCommand::OpenLesson { lesson: Box::new(lesson), step, source });
    Ok(())
}

/// A lesson file or URL that could not be read: shown over the view.
#[wasm_bindgen]
pub fn api_lesson_error(message: String) {
    push(SessionCommand::Error(message));
}

/// `physcam.lessonStep(i)`.
#[wasm_bindgen]
pub fn api_lesson_step(i: u32) {
    push(SessionCommand::LessonStep(i as usize));
}

/// `physcam.closeLesson()`: the setup from before the lesson comes back.
#[wasm_bindgen]
pub fn api_close_lesson() {
    push(SessionCommand::CloseLesson);
}

/// `physcam.lessonState()` (`null` without a lesson).
#[wasm_bindgen]
#[must_use]
pub fn api_lesson_state() -> JsValue {
    to_js(&bridge().borrow().snapshot.lesson)
}

/// The built-in lesson's document.
#[wasm_bindgen]
#[must_use]
pub fn api_builtin_lesson() -> JsValue {
    to_js(&physcam_core::lesson::builtin().to_value())
}

/// `physcam.viewpoints()`.
#[wasm_bindgen]
#[must_use]
pub fn api_viewpoints() -> JsValue {
    to_js(&bridge().borrow().snapshot.viewpoints)
}

/// `physcam.goToViewpoint(name)`.
#[wasm_bindgen]
pub fn api_go_to_viewpoint(name: String) {
    push(SessionCommand::GoToViewpoint(name));
}

/// `physcam.setOverview(kind)`: `"off"`, `"top-down"` or `"chase"`.
///
/// # Errors
/// Another kind.
#[wasm_bindgen]
pub fn api_set_overview(kind: &str) -> Result<(), JsError> {
    let kind: physcam_core::Overview = serde_json::from_value(serde_json::Value::String(kind.to_owned()))
        .map_err(|_| JsError::new(&format!("setOverview takes \"off\", \"top-down\" or \"chase\", not {kind:?}")))?;
    push(SessionCommand::SetOverview(kind));
    Ok(())
}

/// `physcam.setUiScale(x)`: 1 to 2.5.
///
/// # Errors
/// Not a number in that range.
#[wasm_bindgen]
pub fn api_set_ui_scale(x: f64) -> Result<(), JsError> {
    if !(1.0..=2.5).contains(&x) {
        return Err(JsError::new(&format!("setUiScale takes a scale from 1 to 2.5, not {x}")));
    }
    push(Command::SetUiScale(x as f32));
    Ok(())
}

/// The UI scale in use.
#[wasm_bindgen]
#[must_use]
pub fn api_ui_scale() -> f32 {
    bridge().borrow().snapshot.ui_scale
}

/// `physcam.panes()`: each view's place on the page (CSS pixels) and what it shows.
#[wasm_bindgen]
#[must_use]
pub fn api_panes() -> JsValue {
    to_js(&bridge().borrow().snapshot.panes)
}

/// `physcam.plot()`.
#[wasm_bindgen]
#[must_use]
pub fn api_plot() -> JsValue {
    to_js(&bridge().borrow().snapshot.plot)
}
