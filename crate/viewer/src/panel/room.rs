//! Room: open one as the lecturer (a code, its join link and a QR code for the back of the room;
//! who is in it; phones asking to drive), or join one as a student (follow the lecturer, or fly
//! on your own) or as a phone. Off, with the reason, where the page has no room server.

use egui::{Color32, RichText, Ui};
use physcam_protocol::Role;

use super::{Context, Section};

/// The room section.
#[derive(Default)]
pub struct Room {
    code: String,
}

impl Section for Room {
    fn title(&self) -> &'static str {
        "Room: a class follows and flies"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let Some(room) = cx.session.page_room(cx.platform.page_url().split(['?', '#']).next().unwrap_or_default()) else {
            if let Some(why) = &cx.session.rooms_off {
                ui.label(why.as_str());
                return;
            }
            ui.label("A room lets a class follow this page on its own phones and laptops, fly on its own, and show up in your overview.");
            if ui.button("open a room").clicked() {
                cx.platform.room("open", "lecturer");
            }
            ui.horizontal(|ui| {
                ui.add(egui::TextEdit::singleline(&mut self.code).hint_text("code").desired_width(110.0).char_limit(8));
                if ui.add_enabled(physcam_protocol::is_code(&self.code.trim().to_ascii_uppercase()), egui::Button::new("join")).clicked() {
                    cx.platform.room("join", self.code.trim());
                }
            });
            return;
        };
        let status = if room.connected {
            RichText::new("connected").color(Color32::from_rgb(30, 120, 40))
        } else {
            RichText::new("reconnecting…").color(Color32::from_rgb(190, 90, 0))
        };
        ui.horizontal(|ui| {
            ui.label(RichText::new(&room.code).monospace().size(26.0).strong());
            ui.label(status);
        });
        if let Some(why) = &room.closed_because {
            ui.label(RichText::new(format!("last closed: {why}")).small());
        }
        match room.role.as_str() {
            "lecturer" => {
                ui.horizontal(|ui| {
                    ui.label(RichText::new(&room.url).small());
                    if ui.small_button("copy").clicked() {
                        cx.platform.copy_text(&room.url);
                    }
                });
                qr(ui, &room.url);
                ui.label(format!("{} in the room", room.members.len()));
                for m in room.members.iter().filter(|m| m.role != "lecturer") {
                    let what = match (m.role.as_str(), m.following) {
                        ("student", true) => "following",
                        ("student", false) => "flying",
                        ("phone", true) => "phone, driving",
                        _ => "phone, asking to drive",
                    };
                    ui.label(format!("{} · {what}", m.name));
                }
                for r in &room.requests {
                    ui.horizontal(|ui| {
                        ui.label(format!("{} asks to drive your cameras", r.name));
                        if ui.button("allow").clicked() {
                            cx.session.apply(physcam_core::Command::AllowPhone(r.id));
                        }
                    });
                }
            }
            "student" => {
                let mut following = room.following;
                ui.horizontal(|ui| {
                    ui.selectable_value(&mut following, true, "follow the lecturer");
                    ui.selectable_value(&mut following, false, "fly myself");
                });
                if following != room.following {
                    cx.session.apply(physcam_core::Command::Follow(following));
                }
                // What the lecturer is showing besides its cameras.
                let lesson = &room.lecturer["lesson"];
                if let Some(title) = lesson["title"].as_str() {
                    ui.label(format!("The lecturer's lesson: {title}, step {}", lesson["step"].as_u64().unwrap_or(0) + 1));
                }
                let take = &room.lecturer["take"];
                if let (Some(name), Some(t), Some(d)) = (take["name"].as_str(), take["t"].as_f64(), take["duration"].as_f64()) {
                    ui.label(format!("The lecturer plays the take {name}: {t:.1} of {d:.1} s"));
                }
            }
            _ => {
                let allowed = room.members.iter().any(|m| {
                    m.role == "phone"
                        && m.following
                        && cx.session.room.as_ref().is_some_and(|r| r.role == Role::Phone && r.id == Some(m.id))
                });
                ui.label(if allowed {
                    "This phone drives the lecturer's cameras: tilt it, or use the pads."
                } else {
                    "Waiting for the lecturer to allow this phone."
                });
            }
        }
        if ui.button(if room.role == "lecturer" { "close the room" } else { "leave the room" }).clicked() {
            cx.platform.room("leave", "");
        }
    }
}

/// `text` as a QR code as wide as the panel allows (up to 320 points), dark on white with its
/// quiet zone, so that a phone reads it off a projector.
fn qr(ui: &mut Ui, text: &str) {
    let Ok(code) = qrcode::QrCode::new(text.as_bytes()) else { return };
    let n = code.width();
    let colors = code.to_colors();
    let side = ui.available_width().min(320.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::hover());
    let painter = ui.painter();
    painter.rect_filled(rect, 0.0, Color32::WHITE);
    let cell = side / (n as f32 + 8.0);
    for (i, c) in colors.iter().enumerate() {
        if *c == qrcode::Color::Dark {
            let (x, y) = ((i % n) as f32 + 4.0, (i / n) as f32 + 4.0);
            painter.rect_filled(
                egui::Rect::from_min_size(rect.min + egui::vec2(x * cell, y * cell), egui::vec2(cell + 0.3, cell + 0.3)),
                0.0,
                Color32::BLACK,
            );
        }
    }
}
