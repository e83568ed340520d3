//! Lessons: open the built-in one or a file, go to a step, and build one from the current setup.

use egui::Ui;
use physcam_core::Level;
use physcam_core::lesson::builtin;

use super::{Context, Section};

/// The lessons section: the step being written.
#[derive(Default)]
pub struct Lessons {
    title: String,
    text: String,
}

impl Section for Lessons {
    fn title(&self) -> &'static str {
        "Lessons"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        ui.horizontal(|ui| {
            if ui
                .button("the paper's metaphors")
                .on_hover_text("The built-in lesson: eight steps, each with its own input, so it runs with no device.")
                .clicked()
            {
                session.start_lesson(builtin());
                session.classroom.set_source(Some("builtin".into()));
            }
            if ui.button("open a lesson file…").clicked() {
                cx.platform.pick_file("lesson");
            }
        });
        let mut go = None;
        if let Some((lesson, at)) = session.classroom.lesson() {
            ui.label(egui::RichText::new(&lesson.title).strong());
            for (i, step) in lesson.steps.iter().enumerate() {
                if ui.selectable_label(i == at, format!("{}. {}", i + 1, step.title)).clicked() {
                    go = Some(i);
                }
            }
            let json = lesson.to_json();
            ui.horizontal(|ui| {
                if ui.button("export this lesson").clicked() {
                    cx.platform.download("physcam-lesson.json", "application/json", &json);
                }
                if ui.button("close the lesson").clicked() {
                    go = Some(usize::MAX);
                }
            });
        }
        match go {
            Some(usize::MAX) => session.close_lesson(),
            Some(i) => {
                if let Err(e) = session.lesson_step(i) {
                    session.post(Level::Error, e);
                }
            }
            None => {}
        }
        ui.separator();
        ui.label("Build a lesson: set up the views, then add them as a step.");
        ui.add(egui::TextEdit::singleline(&mut self.title).hint_text("step title").desired_width(f32::INFINITY));
        ui.add(
            egui::TextEdit::multiline(&mut self.text)
                .hint_text("what to look at, in a few sentences")
                .desired_rows(2)
                .desired_width(f32::INFINITY),
        );
        ui.horizontal(|ui| {
            if ui.button("add the current setup as a step").clicked() {
                session.add_step(&self.title, &self.text);
                self.title.clear();
                self.text.clear();
            }
        });
        let built = session.classroom.authoring().steps.len();
        if built > 0 {
            let json = session.classroom.authoring().to_json();
            ui.horizontal(|ui| {
                ui.label(format!("{built} step{}", if built == 1 { "" } else { "s" }));
                if ui.button("export").clicked() {
                    cx.platform.download("physcam-lesson.json", "application/json", &json);
                }
                if ui.button("present it").clicked() {
                    let lesson = session.classroom.authoring().clone();
                    session.start_lesson(lesson);
                }
                if ui.button("start over").clicked() {
                    session.classroom.clear_authoring();
                }
            });
        }
    }
}
