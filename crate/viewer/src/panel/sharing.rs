//! Sharing and keeping parameter sets: the share link, named sets in the browser, the JSON file.

use egui::Ui;
use physcam_core::Level;

use super::{Context, Section};

/// The sharing section: what the user typed and the texts it shows.
#[derive(Default)]
pub struct Sharing {
    set_name: String,
    share_text: String,
}

impl Section for Sharing {
    fn title(&self) -> &'static str {
        "Share, save, export"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        if ui.button("copy share link").clicked() {
            self.share_text = session.share_url(&cx.platform.page_url());
            cx.platform.copy_text(&self.share_text);
            session.post(Level::Info, "share link copied");
        }
        if !self.share_text.is_empty() {
            ui.add(egui::TextEdit::singleline(&mut self.share_text.as_str()).desired_width(f32::INFINITY));
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.set_name).hint_text("name").desired_width(120.0));
            if ui.button("save set").clicked()
                && let Err(e) = session.save_set(&self.set_name)
            {
                session.post(Level::Error, e);
            }
        });
        let mut load = None;
        let mut delete = None;
        for name in session.library.saved_set_names() {
            ui.horizontal(|ui| {
                ui.label(name);
                if ui.small_button("load").clicked() {
                    load = Some(name.clone());
                }
                if ui.small_button("delete").clicked() {
                    delete = Some(name.clone());
                }
            });
        }
        if let Some(name) = load
            && let Err(e) = session.load_set(&name)
        {
            session.post(Level::Error, e);
        }
        if let Some(name) = delete {
            session.library.delete_set(&name);
        }
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button("export JSON").clicked() {
                cx.platform.download("physcam-params.json", "application/json", &session.cameras.params().to_json());
            }
            if ui.button("import JSON…").clicked() {
                cx.platform.pick_file("params");
            }
        });
    }
}
