//! Viewpoints: the scene's own (its glTF cameras) and the user's bookmarks — jump to one (every
//! camera goes there), save the current pose, share one as a link.

use egui::Ui;
use physcam_core::Level;

use super::{Context, Section};

/// The viewpoints section: the name being typed.
#[derive(Default)]
pub struct Viewpoints {
    name: String,
}

impl Section for Viewpoints {
    fn title(&self) -> &'static str {
        "Viewpoints"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        let mut go = None;
        let mut delete = None;
        let current = session.viewpoints.current().map(|v| v.name.clone());
        for v in session.viewpoints.all() {
            ui.horizontal(|ui| {
                let text = if current.as_deref() == Some(v.name.as_str()) { format!("▸ {}", v.name) } else { v.name.clone() };
                if ui.button(text).on_hover_text("every camera goes here, at rest").clicked() {
                    go = Some(v.name.clone());
                }
                if v.from_scene {
                    ui.label(egui::RichText::new("from the scene").small());
                } else if ui.small_button("✖").on_hover_text("delete this bookmark").clicked() {
                    delete = Some(v.name.clone());
                }
            });
        }
        if session.viewpoints.all().is_empty() {
            ui.label("This scene has no viewpoints of its own; save one below.");
        }
        if let Some(name) = go
            && let Err(e) = session.go_to_viewpoint(&name)
        {
            session.post(Level::Error, e);
        }
        if let Some(name) = delete {
            session.delete_viewpoint(&name);
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut self.name).hint_text("name").desired_width(140.0));
            if ui.button("save this view").clicked() {
                match session.save_viewpoint(&self.name) {
                    Ok(()) => self.name.clear(),
                    Err(e) => session.post(Level::Error, e),
                }
            }
        });
        if current.is_some() && ui.button("copy a link that starts here").clicked() {
            cx.platform.copy_text(&session.share_url(&cx.platform.page_url()));
            session.post(Level::Info, "link copied: it opens at this viewpoint");
        }
    }
}
