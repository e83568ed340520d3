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
        for (range, value) in physcam_input::Gains::RANGES.iter().zip(g.values_mut()) {
            super::log_slider::log_slider(ui, value, 0.0, range.max, 1e-5, range.unit, egui::RichText::new(range.label));
        }
        if ui.button("default gains").clicked() {
            *g = physcam_input::Gains::default();
        }
    }
}
