//! Takes: record a flight, play it on a timeline, re-record some channels, keep takes in the
//! browser, and export the path (glTF for Blender and three.js, CSV).

use egui::{RichText, Ui};
use physcam_core::export::take_glb;
use physcam_core::{Command, Level};
use physcam_dynamics::take::Channels;

use super::{Context, Section};
use crate::bridge::TakeEntry;

/// The takes kept in the browser (IndexedDB), as the page lists them.
#[derive(Default)]
pub struct TakeLibrary {
    /// The list, newest first.
    pub entries: Vec<TakeEntry>,
    /// The entry being renamed and the name typed.
    renaming: Option<(String, String)>,
}

/// The takes section.
pub struct Takes {
    channels: Channels,
}

impl Default for Takes {
    fn default() -> Self {
        Self { channels: Channels::ORIENTATION }
    }
}

fn file_name(name: &str, ext: &str) -> String {
    let base: String = name.chars().map(|c| if c.is_alphanumeric() || c == '-' { c } else { '_' }).collect();
    format!("physcam-{}.{ext}", if base.is_empty() { "take".into() } else { base })
}

impl Section for Takes {
    fn title(&self) -> &'static str {
        "Takes: record, replay, re-record"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        // Recording.
        if let Some(secs) = session.recording_seconds() {
            ui.horizontal(|ui| {
                ui.label(RichText::new(format!("● recording {secs:.1} s")).color(egui::Color32::from_rgb(200, 30, 30)).strong());
                if ui.button("■ stop (Ctrl+R)").on_hover_text("The take is kept in the list below.").clicked() {
                    session.apply(Command::RecordStop);
                }
            });
        } else if ui
            .add_enabled(session.takes.playback().is_none(), egui::Button::new("● record a take (Ctrl+R)"))
            .on_hover_text("Records every physics step's input from every source (keys, mouse, gamepad, 3D mouse, the brake) so the flight replays exactly. Changing the parameters ends the take.")
            .clicked()
            && let Err(e) = session.start_recording()
        {
            session.post(Level::Error, e);
        }
        // The current take on its timeline.
        if let Some(take) = session.takes.current() {
            let (name, layers, duration) = (take.name.clone(), take.layers.len(), take.duration());
            ui.label(format!("{name}: {duration:.1} s, {} pass{}", layers, if layers == 1 { "" } else { "es" }));
        }
        if session.takes.current().is_some() {
            self.timeline(ui, cx);
        }
        self.library(ui, cx);
    }
}

impl Takes {
    fn timeline(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let session = &mut *cx.session;
        let overdub = session.takes.playback().and_then(|p| p.overdub_channels());
        ui.horizontal(|ui| match session.takes.playback().map(|p| p.paused) {
            None => {
                if ui.button("▶ play").clicked() {
                    session.play(1.0, false);
                }
                if ui
                    .button("▶ as every view's input")
                    .on_hover_text("The take's input drives every camera, each with its own parameters, in a loop (Esc stops).")
                    .clicked()
                    && let Err(e) = session.drive_all_with_take()
                {
                    session.post(physcam_core::Level::Error, e);
                }
            }
            Some(paused) => {
                if ui.button("|◀ start").on_hover_text("to the start").clicked() {
                    session.seek(0.0);
                }
                if overdub.is_none()
                    && ui.button(if paused { "▶ play" } else { "pause" }).on_hover_text("play / pause").clicked()
                    && let Some(p) = session.takes.playback_mut()
                {
                    if paused && p.time >= p.duration() {
                        p.time = 0.0;
                    }
                    p.paused = !paused;
                }
                if ui.button("end ▶|").on_hover_text("to the end").clicked() {
                    session.seek(f64::INFINITY.min(1e12));
                }
                if ui.button("■ stop (Esc)").clicked() {
                    session.stop_playback();
                }
            }
        });
        // The timeline's rows are there whether or not the take is on it (greyed while it is
        // not), so that playing or a re-record ending moves nothing under the pointer.
        let on_timeline = session.takes.playback().map(|p| (p.time, p.duration(), p.speed, p.looping));
        let duration = session.takes.current().map_or(0.0, physcam_dynamics::take::Take::duration);
        let (mut t, duration, mut speed, mut looping) = on_timeline.unwrap_or((0.0, duration, 1.0, false));
        let scrub = ui.add_enabled(
            on_timeline.is_some() && overdub.is_none(),
            egui::Slider::new(&mut t, 0.0..=duration.max(1e-6)).suffix(" s").text("time"),
        );
        if scrub.changed() {
            session.seek(t);
        }
        ui.add_enabled_ui(on_timeline.is_some(), |ui| {
            ui.horizontal(|ui| {
                if ui.add(egui::Slider::new(&mut speed, 0.25..=4.0).logarithmic(true).suffix("×").text("speed")).changed()
                    && let Some(p) = session.takes.playback_mut()
                {
                    p.set_speed(speed);
                }
                if ui.checkbox(&mut looping, "loop").changed()
                    && let Some(p) = session.takes.playback_mut()
                {
                    p.looping = looping;
                }
            });
        });
        ui.separator();
        // Re-recording some channels.
        // The same rows while re-recording (greyed), so that its start and end move nothing.
        if let Some(ch) = overdub {
            ui.add(
                egui::Label::new(
                    RichText::new(format!("● re-recording {} — the take gives the rest", ch.names().join(", ")))
                        .color(egui::Color32::from_rgb(200, 30, 30)),
                )
                .truncate(),
            );
        } else {
            ui.add(egui::Label::new("Re-record, with the live input and this camera's parameters:").truncate());
        }
        ui.add_enabled_ui(overdub.is_none(), |ui| {
            ui.horizontal(|ui| {
                if ui.selectable_label(self.channels == Channels::POSITION, "position").clicked() {
                    self.channels = Channels::POSITION;
                }
                if ui.selectable_label(self.channels == Channels::ORIENTATION, "orientation").clicked() {
                    self.channels = Channels::ORIENTATION;
                }
            });
            ui.horizontal(|ui| {
                for (i, name) in Channels::NAMES.iter().enumerate() {
                    let mut on = self.channels.has(i);
                    if ui.checkbox(&mut on, *name).changed() {
                        let bits = if on { self.channels.0 | (1 << i) } else { self.channels.0 & !(1 << i) };
                        if bits != 0 {
                            self.channels = Channels(bits);
                        }
                    }
                }
            });
            ui.horizontal(|ui| {
                if ui.button("● re-record").on_hover_text("Plays the take from its start; the chosen channels follow the physics under your input, the others the take, exactly.").clicked()
                    && let Err(e) = session.rerecord(self.channels)
                {
                    session.post(Level::Error, e);
                }
                let layers = session.takes.current().map_or(0, |t| t.layers.len());
                if ui.add_enabled(layers > 1, egui::Button::new("undo last pass")).clicked()
                    && let Err(e) = session.undo_layer()
                {
                    session.post(Level::Error, e);
                }
            });
        });
        // Exports.
        let kept = session.takes.current_is_kept();
        let mut keep = false;
        if let Some(take) = session.takes.current() {
            ui.horizontal(|ui| {
                if ui
                    .button("take .json")
                    .on_hover_text("The take itself: replays to the bit here and in camsim (camsim verify).")
                    .clicked()
                {
                    cx.platform.download(&file_name(&take.name, "json"), "application/json", &take.to_json());
                }
                if ui.button("path .glb").on_hover_text("glTF 2.0: an animated camera for Blender, three.js and other tools.").clicked() {
                    cx.platform.download_bytes(&file_name(&take.name, "glb"), "model/gltf-binary", &take_glb(take));
                }
                if ui.button("path .csv").on_hover_text("t,px,py,pz,qw,qx,qy,qz in world metres.").clicked() {
                    cx.platform.download(&file_name(&take.name, "csv"), "text/csv", &take.path_csv());
                }
                if ui
                    .add_enabled(!kept, egui::Button::new(if kept { "kept" } else { "keep" }))
                    .on_hover_text("Adds this take to the list below (kept in this browser). Every take recorded or re-recorded here is kept on its own.")
                    .on_disabled_hover_text("This take is in the list below: every take recorded or re-recorded here is kept on its own.")
                    .clicked()
                {
                    keep = true;
                }
            });
        }
        if keep {
            session.apply(Command::KeepTake);
        }
    }

    fn library(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        ui.separator();
        ui.horizontal(|ui| {
            ui.label(format!("Kept in this browser ({})", cx.takes.entries.len()));
            if ui.button("open take file…").clicked() {
                cx.platform.pick_file("take");
            }
        });
        let mut finished_rename = None;
        for e in &cx.takes.entries {
            ui.horizontal(|ui| match &mut cx.takes.renaming {
                Some((id, text)) if *id == e.id => {
                    let r = ui.add(egui::TextEdit::singleline(text).desired_width(110.0));
                    if r.lost_focus() || ui.small_button("ok").clicked() {
                        finished_rename = Some((id.clone(), text.clone()));
                    }
                }
                _ => {
                    ui.label(format!(
                        "{} · {:.1} s{}",
                        e.name,
                        e.duration,
                        if e.layers > 1 { format!(" · {} passes", e.layers) } else { String::new() }
                    ));
                    if ui.small_button("open").clicked() {
                        cx.platform.take_store("open", &e.id, "");
                    }
                    if ui.small_button("rename").clicked() {
                        cx.takes.renaming = Some((e.id.clone(), e.name.clone()));
                    }
                    if ui.small_button("⬇").on_hover_text("download the take").clicked() {
                        cx.platform.take_store("download", &e.id, "");
                    }
                    if ui.small_button("delete").clicked() {
                        cx.platform.take_store("delete", &e.id, "");
                    }
                }
            });
        }
        if let Some((id, name)) = finished_rename {
            cx.takes.renaming = None;
            if name.trim().is_empty() {
                cx.session.post(Level::Error, "a take's name cannot be blank");
            } else {
                cx.platform.take_store("rename", &id, name.trim());
            }
        }
    }
}
