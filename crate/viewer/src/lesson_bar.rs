//! The lesson's bar over the views: the step, its text, what to look at, the step's input, and
//! previous / next / close; on a student's page that follows, the lecturer's step (the lecturer
//! turns the pages).

use physcam_core::Session;

/// The lesson's step over the views: where we are, what to look at, previous and next; the text
/// and what to look at scroll within `text_height` (points) where they need more.
pub fn show(ui: &mut egui::Ui, session: &mut Session, text_height: f32) {
    let Some((lesson, at)) = session.classroom.lesson() else { return };
    let step = &lesson.steps[at];
    let (count, title, text) = (lesson.steps.len(), step.title.clone(), step.text.clone());
    let highlight: Vec<&'static str> = step.highlight.iter().filter_map(|k| physcam_dynamics::schema::key(k)).map(|k| k.label).collect();
    let mut go: Option<isize> = None;
    let mut close = false;
    ui.horizontal_wrapped(|ui| {
        if ui.add_enabled(at > 0, egui::Button::new("◀ previous")).on_hover_text("PageUp").clicked() {
            go = Some(-1);
        }
        ui.label(egui::RichText::new(format!("step {} of {count}", at + 1)).size(15.0));
        if ui.add_enabled(at + 1 < count, egui::Button::new("next ▶")).on_hover_text("PageDown").clicked() {
            go = Some(1);
        }
        if ui.button("✖ close").on_hover_text("close the lesson; the views stay").clicked() {
            close = true;
        }
        ui.separator();
        ui.label(egui::RichText::new(title).size(20.0).strong());
    });
    egui::ScrollArea::vertical().max_height(text_height.max(40.0)).auto_shrink([false, true]).show(ui, |ui| {
        ui.label(egui::RichText::new(text).size(16.0));
        ui.horizontal_wrapped(|ui| {
            if !highlight.is_empty() {
                ui.label(
                    egui::RichText::new(format!("Look at: {}", highlight.join(", ")))
                        .size(14.0)
                        .color(egui::Color32::from_rgb(150, 100, 0)),
                );
            }
            if let Some((t, d)) = session.classroom.script_time() {
                ui.label(egui::RichText::new(format!("· the step's input: {t:.1} of {d:.1} s (Esc: use your own)")).size(14.0));
            }
        });
    });
    match go {
        Some(1) => session.next_step(),
        Some(_) => session.previous_step(),
        None => {}
    }
    if close {
        session.close_lesson();
    }
}

/// The lecturer's lesson step on a following student's page: the same words, no buttons.
pub fn show_lecturers(ui: &mut egui::Ui, lesson: &physcam_core::LecturersLesson, text_height: f32) {
    ui.horizontal_wrapped(|ui| {
        ui.label(egui::RichText::new(format!("the lecturer's lesson · step {} of {}", lesson.step + 1, lesson.count)).size(15.0));
        ui.separator();
        ui.label(egui::RichText::new(&lesson.step_title).size(20.0).strong());
    });
    egui::ScrollArea::vertical().max_height(text_height.max(40.0)).auto_shrink([false, true]).show(ui, |ui| {
        ui.label(egui::RichText::new(&lesson.text).size(16.0));
    });
}
