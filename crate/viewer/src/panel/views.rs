//! What the window shows: the overview, the trails, the visible physics, the plot dock, the UI
//! scale and presenter mode.

use egui::Ui;
use physcam_core::Overview;

use super::{Context, Section};

/// The views section.
pub struct Views;

impl Section for Views {
    fn title(&self) -> &'static str {
        "Views and presenting"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        ui.horizontal(|ui| {
            ui.label("overview").on_hover_text(
                "An extra view with every camera drawn as a small frustum and its trail, from above or following the selected camera.",
            );
            for kind in Overview::ALL {
                ui.selectable_value(&mut session.viewpoints.overview, kind, kind.label());
            }
        });
        let mut trail = session.cameras.all().first().map_or(20.0, |c| c.trail.window());
        if ui.add(egui::Slider::new(&mut trail, 2.0..=120.0).logarithmic(true).suffix(" s").text("trail")).changed() {
            for id in session.cameras.all().iter().map(|c| c.id).collect::<Vec<_>>() {
                if let Some(c) = session.cameras.get_mut(id) {
                    c.trail.set_window(trail);
                }
            }
        }
        let v = &mut *cx.view;
        ui.checkbox(&mut v.physics, "show the mount (free / static / locked / braked) and the input")
            .on_hover_text("The selected camera's three rails and three gimbals, and the input on each, over its view.");
        ui.checkbox(&mut v.dock, "plots below the views");
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut v.ui_scale, 1.0..=2.5).step_by(0.05).text("UI scale")).on_hover_text("Ctrl + and Ctrl − too.");
        });
        ui.horizontal(|ui| {
            if ui.button("presenter mode").on_hover_text("Large text, panel hidden (Shift+Tab brings it back), full screen.").clicked() {
                v.presenter = true;
            }
            if ui.button("full screen").clicked() {
                cx.platform.fullscreen();
            }
        });
    }
}
