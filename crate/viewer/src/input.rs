//! egui's keyboard, pointer and touch events into the session's live sources.

use physcam_core::live::LiveInput;
use physcam_input::keyboard::Key;
use physcam_input::pointer::Gesture;

/// Reads this frame's keys (not while a text field has focus), drags, pinches and wheel over
/// `view` into `live`. Keys are released when the page loses focus.
pub fn read(ctx: &egui::Context, view: &egui::Response, live: &mut LiveInput) {
    let typing = ctx.egui_wants_keyboard_input();
    let focused = ctx.input(|i| i.focused);
    ctx.input(|i| {
        for e in &i.events {
            match e {
                egui::Event::Key { key, physical_key, pressed, .. } => {
                    // egui's key names are the DOM codes without `Key` ("W", "ArrowLeft", "Space").
                    if let Some(k) = Key::from_code(&format!("{:?}", physical_key.unwrap_or(*key)))
                        && (!pressed || !typing)
                    {
                        live.keyboard.set(k, *pressed);
                    }
                }
                egui::Event::WindowFocused(false) => live.keyboard.release_all(),
                _ => {}
            }
        }
    });
    if !focused {
        live.keyboard.release_all();
    }
    let pointer = &mut live.pointer;
    let vec = |v: egui::Vec2| glam::DVec2::new(f64::from(v.x), f64::from(v.y));
    // A finger's drag is at the touch gains (egui reports one finger as the primary button too).
    let finger = ctx.input(egui::InputState::any_touches);
    if let Some(m) = ctx.multi_touch().filter(|m| m.num_touches >= 2) {
        pointer.touch(Gesture::Move, vec(m.translation_delta));
        pointer.pinch(f64::from(m.zoom_delta - 1.0) * 300.0);
    } else if view.dragged_by(egui::PointerButton::Primary) && finger {
        pointer.touch(Gesture::Look, vec(view.drag_delta()));
    } else if view.dragged_by(egui::PointerButton::Primary) {
        pointer.drag(Gesture::Look, vec(view.drag_delta()));
    } else if view.dragged_by(egui::PointerButton::Secondary) || view.dragged_by(egui::PointerButton::Middle) {
        pointer.drag(Gesture::Move, vec(view.drag_delta()));
    }
    if view.hovered() {
        let scroll = ctx.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            pointer.wheel(-f64::from(scroll) / 50.0);
        }
    }
}
