//! The integrator and the momentary brake (§4).

use egui::Ui;
use physcam_dynamics::schema;

use super::widgets::slider;
use super::{Context, Section};

/// The integrator and brake section.
pub struct Integrator;

impl Section for Integrator {
    fn title(&self) -> &'static str {
        "Integrator and brake"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        use physcam_dynamics::Integrator as I;
        cx.session.cameras.edit_params(|p| {
            let mut changed = false;
            ui.horizontal(|ui| {
                changed |= ui
                    .radio_value(&mut p.integrator, I::Stable, "stable")
                    .on_hover_text(
                        "Exact per-axis solution at a fixed 120 Hz step: stable for any parameters, independent of the frame rate.",
                    )
                    .changed();
                changed |= ui
                    .radio_value(&mut p.integrator, I::Paper, "paper (B3)")
                    .on_hover_text("The paper's explicit central differences, stepped once per displayed frame. Diverges when ω·Δt > 2.")
                    .changed();
            })
            .response
            .on_hover_text(schema::INTEGRATOR.hover());
            changed |= slider(ui, &schema::BRAKE, &mut p.brake, "brake factor");
            ui.label(egui::RichText::new("Hold Space, gamepad A or 3D-mouse button 1 to brake.").small());
            changed
        });
    }
}
