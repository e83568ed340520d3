//! The session's cameras: which one the panel edits and the view shows, which follow the live
//! input, adding (from a preset), renaming and removing.

use egui::Ui;
use physcam_core::{CameraId, Level, MAX_CAMERAS, Routing};
use physcam_dynamics::PRESETS;

use super::{Context, Section};

/// The camera list.
#[derive(Default)]
pub struct Cameras {
    renaming: Option<(CameraId, String)>,
    new_preset: usize,
}

impl Section for Cameras {
    fn title(&self) -> &'static str {
        "Cameras"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        let selected = session.cameras.selected().id;
        let mut select = None;
        let mut remove = None;
        let mut follow = Vec::new();
        for c in session.cameras.all() {
            ui.horizontal(|ui| {
                if ui.radio(c.id == selected, "").on_hover_text("edit this camera and show its view").clicked() {
                    select = Some(c.id);
                }
                match &mut self.renaming {
                    Some((id, text)) if *id == c.id => {
                        ui.add(egui::TextEdit::singleline(text).desired_width(110.0));
                    }
                    _ => {
                        ui.label(&c.name);
                    }
                }
                ui.label(egui::RichText::new(c.preset.unwrap_or("custom")).small());
                let mut live = c.live;
                if ui.checkbox(&mut live, "input").on_hover_text("the live input (keys, mouse, devices) drives this camera").changed() {
                    follow.push((c.id, live));
                }
                if ui.small_button("✏").on_hover_text("rename").clicked() {
                    self.renaming = Some((c.id, c.name.clone()));
                }
                if ui.small_button("✖").on_hover_text("remove").clicked() {
                    remove = Some(c.id);
                }
            });
        }
        if let Some(id) = select {
            session.cameras.select(id);
        }
        for (id, live) in follow {
            if let Some(c) = session.cameras.get_mut(id) {
                c.live = live;
            }
        }
        if let Some(id) = remove
            && let Err(e) = session.remove_camera(id)
        {
            session.post(Level::Error, format!("camera not removed: {e}"));
        }
        if let Some((id, text)) = &self.renaming
            && ui.button("rename").clicked()
        {
            if let Err(e) = session.cameras.rename(*id, text) {
                session.post(Level::Error, format!("camera not renamed: {e}"));
            }
            self.renaming = None;
        }
        ui.horizontal(|ui| {
            if ui.button("input to all").clicked() {
                session.cameras.route(Routing::All);
            }
            if ui.button("input to this one only").clicked() {
                session.cameras.route(Routing::Only(selected));
            }
        });
        ui.horizontal(|ui| {
            egui::ComboBox::from_id_salt("new camera preset").selected_text(PRESETS[self.new_preset].name).show_ui(ui, |ui| {
                for (i, p) in PRESETS.iter().enumerate() {
                    ui.selectable_value(&mut self.new_preset, i, p.name);
                }
            });
            let can_add = session.cameras.all().len() < MAX_CAMERAS;
            if ui
                .add_enabled(can_add, egui::Button::new("add camera"))
                .on_disabled_hover_text(format!("at most {MAX_CAMERAS} cameras"))
                .clicked()
                && let Err(e) = session.cameras.add((PRESETS[self.new_preset].build)())
            {
                session.post(Level::Error, e);
            }
        });
    }
}
