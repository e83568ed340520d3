//! The fallback sources' gains: how hard a key, a drag, the wheel or a stick pushes.

use egui::Ui;

use super::{Context, Section};

/// The gains section.
pub struct Gains;

impl Section for Gains {
    fn title(&self) -> &'static str {
        "Input gains"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let g = &mut cx.session.live.gains;
        let row = |ui: &mut Ui, v: &mut f64, max: f64, text: &str, unit: &str| {
            ui.add(egui::Slider::new(v, 0.0..=max).logarithmic(true).smallest_positive(1e-5).text(text).suffix(format!(" {unit}")));
        };
        row(ui, &mut g.key_force, 1e3, "keyboard force", "N");
        row(ui, &mut g.key_torque, 10.0, "keyboard torque", "N·m");
        row(ui, &mut g.drag_torque, 0.1, "mouse look", "N·m·s/px");
        row(ui, &mut g.drag_force, 1.0, "mouse move", "N·s/px");
        row(ui, &mut g.wheel_force, 1e3, "wheel push", "N");
        row(ui, &mut g.pad_force, 1e3, "gamepad force", "N");
        row(ui, &mut g.pad_torque, 10.0, "gamepad torque", "N·m");
        if ui.button("default gains").clicked() {
            *g = physcam_input::Gains::default();
        }
    }
}
