//! Locked rails and gimbals, the level horizon (§2.1: tripod, dolly, rail) and the floor.

use egui::Ui;
use physcam_dynamics::schema;

use super::widgets::{flag, flags};
use super::{Context, Section};

/// The locks section.
pub struct Locks;

impl Section for Locks {
    fn title(&self) -> &'static str {
        "Locks"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        cx.session.cameras.edit_params(|p| {
            let l = &mut p.locks;
            let mut changed = flags(ui, &schema::LOCKS_LINEAR, &mut l.linear, ["right", "up", "back"]);
            changed |= flags(ui, &schema::LOCKS_ANGULAR, &mut l.angular, ["pitch", "yaw", "roll"]);
            changed |= flag(ui, &schema::LOCKS_HORIZON, &mut l.horizon);
            changed |= flag(ui, &schema::FLOOR, &mut p.floor);
            changed
        });
    }
}
