//! The preset in use, resetting the camera, and the blend between two presets (§4).

use egui::Ui;
use physcam_dynamics::PRESETS;

use super::{Context, Section};

/// The preset picker and the blend.
pub struct Presets;

/// Room the blend slider leaves for its value box and the spacing before it, points.
const BLEND_VALUE_BOX: f32 = 80.0;

impl Section for Presets {
    fn title(&self) -> &'static str {
        "Preset"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        ui.horizontal(|ui| {
            let current = session.cameras.selected().preset;
            let shown = current.unwrap_or(if session.cameras.blend.active { "blend" } else { "custom" });
            egui::ComboBox::from_label("preset").selected_text(shown).show_ui(ui, |ui| {
                for (i, p) in PRESETS.iter().enumerate() {
                    if ui.selectable_label(current == Some(p.name), p.name).on_hover_text(p.comment).clicked() {
                        session.cameras.apply_preset(i);
                    }
                }
            });
            let several = session.cameras.all().len() > 1;
            let this = if several { format!("reset {}", session.cameras.selected().name) } else { "reset camera".into() };
            if ui.button(this).on_hover_text("The selected camera back to where the scene started it, at rest.").clicked() {
                session.apply(physcam_core::Command::ResetCamera);
            }
            if several && ui.button("reset all").on_hover_text("Every camera back to where the scene started it, at rest.").clicked() {
                session.apply(physcam_core::Command::ResetCameras);
            }
        });
        egui::CollapsingHeader::new("Blend two presets").show(ui, |ui| {
            ui.label(egui::RichText::new("One slider between two behaviours (§4).").small());
            let mut changed = false;
            let blend = &mut session.cameras.blend;
            for (label, idx) in [("from", &mut blend.a), ("to", &mut blend.b)] {
                egui::ComboBox::from_label(label).selected_text(PRESETS[*idx].name).show_ui(ui, |ui| {
                    for (i, p) in PRESETS.iter().enumerate() {
                        changed |= ui.selectable_value(idx, i, p.name).changed();
                    }
                });
            }
            // Wide enough to drag in front of a class: the panel's width less the value box beside
            // it. The label goes above: beside the rail it made the row wider than the panel, which
            // then widened itself to fit, frame after frame.
            ui.label("blend");
            ui.spacing_mut().slider_width = (ui.available_width() - BLEND_VALUE_BOX).max(80.0);
            changed |= ui
                .add(egui::Slider::new(&mut blend.s, 0.0..=1.0))
                .on_hover_text("§4: \"a continuously variable set of behaviors\". The slider moves evenly in how long a push coasts (the forward time constant m/k_vd, in its logarithm); positive values blend geometrically.")
                .changed();
            if changed {
                session.cameras.apply_blend();
            }
            if session.cameras.blend.active {
                let p = session.cameras.params();
                let tau = p.mass / p.linear.viscous.z;
                let text = if tau >= physcam_dynamics::FELT_TIME_CONSTANT_MAX {
                    "a push coasts on (acceleration control)".to_owned()
                } else {
                    format!("a push's speed lasts about {tau:.2} s (time constant m/k)")
                };
                ui.label(egui::RichText::new(text).small());
            }
        });
    }
}
