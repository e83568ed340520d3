//! The scene: what is loaded, its scale, and opening another.

use egui::Ui;

use super::{Context, Section};

/// The scene section.
pub struct SceneSection;

impl Section for SceneSection {
    fn title(&self) -> &'static str {
        "Scene"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let s = &*cx.session;
        ui.label(format!("{} — {} triangles", s.scene_name(), s.triangles()));
        ui.label(format!("scale: {:.3} m per rig metre", s.cameras.selected().rig.scale()))
            .on_hover_text("The physics runs as if the scene were 20 m across: a 1 cm part and a 1 km terrain fly alike.");
        if ui.button("open glTF / glb…").on_hover_text("Or drop a file on the page, or add ?scene=URL to the address.").clicked() {
            cx.platform.pick_file("scene");
        }
    }
}
