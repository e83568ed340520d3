//! The phone's motion as a source: the *Use motion* button, re-centre, what the sensors read and
//! the torque they give, and the calibration (kept like a 3D mouse's).

use egui::{RichText, Ui};
use physcam_input::motion::MotionCalibration;

use super::{Context, Section};

/// The phone-motion section.
pub struct Motion;

/// The motion source's on/off button, and why it is off where it cannot be on. Also the view's
/// floating button on a phone.
pub fn toggle(ui: &mut Ui, cx: &mut Context<'_>) {
    let status = cx.platform.motion_status();
    let on = cx.session.live.motion_on;
    let why = if !status.available {
        Some("This browser has no motion sensors: phone motion works on a phone or tablet.")
    } else if !status.secure {
        Some("Phone motion needs a secure page: open physcam over HTTPS (or on localhost).")
    } else {
        None
    };
    ui.horizontal(|ui| {
        let label = if on { "Stop motion" } else { "Use motion" };
        let button = egui::Button::new(label).min_size(egui::vec2(120.0, 36.0));
        if let Some(why) = why.filter(|_| !on) {
            ui.add_enabled(false, button).on_disabled_hover_text(why);
        } else if ui.add(button).on_hover_text("Tilt the phone to turn the camera; the attitude now is the neutral one").clicked() {
            if on { cx.platform.disable_motion() } else { cx.platform.enable_motion() }
        }
        if on && ui.add(egui::Button::new("re-centre").min_size(egui::vec2(90.0, 36.0))).clicked() {
            cx.session.live.motion.recentre();
        }
    });
    if let Some(why) = why {
        ui.label(RichText::new(why).small());
    } else if status.permission == "denied" {
        ui.label(RichText::new("The browser denied the motion sensors: allow them in its settings for this site.").small());
    }
}

impl Section for Motion {
    fn title(&self) -> &'static str {
        "Phone motion (tilt)"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        ui.label(RichText::new("Held upright in portrait: tip the top edge away to pitch down, turn the phone left about its long axis to yaw left, roll it anticlockwise to roll left. The tilt from neutral is a torque; the fingers push at the same time.").small());
        toggle(ui, cx);
        let m = cx.session.page_motion();
        if m.active {
            let text = match m.attitude {
                Some(a) if m.live => format!(
                    "α {:.1}° β {:.1}° γ {:.1}°  ·  tilt {:+.1}° {:+.1}° {:+.1}°",
                    a[0], a[1], a[2], m.tilt[0], m.tilt[1], m.tilt[2]
                ),
                Some(_) => "no reading for half a second: no torque".to_owned(),
                None => "waiting for the first reading (a device without motion sensors sends none)".to_owned(),
            };
            ui.label(text);
            ui.label(format!(
                "torque {:+.3} {:+.3} {:+.3} N·m · {} readings, {} ignored",
                m.torque[0], m.torque[1], m.torque[2], m.readings, m.ignored
            ));
        }
        let mut c = cx.session.live.motion_calibration.clone();
        ui.add(
            egui::Slider::new(&mut c.torque_per_rad, 0.0..=5.0)
                .logarithmic(true)
                .smallest_positive(1e-3)
                .text("torque per radian")
                .suffix(" N·m/rad"),
        );
        ui.add(egui::Slider::new(&mut c.full_tilt_deg, 5.0..=90.0).text("full tilt").suffix("°"));
        ui.add(egui::Slider::new(&mut c.deadzone_deg, 0.0..=15.0).text("dead zone").suffix("°"));
        ui.add(egui::Slider::new(&mut c.curve, 1.0..=3.0).text("curve"));
        ui.horizontal(|ui| {
            ui.checkbox(&mut c.dominant, "dominant axis");
            ui.label("invert");
            for (i, name) in ["pitch", "yaw", "roll"].iter().enumerate() {
                ui.checkbox(&mut c.invert[i], *name);
            }
        });
        if ui.button("default calibration").clicked() {
            c = MotionCalibration::default();
        }
        if c != cx.session.live.motion_calibration {
            cx.session.set_motion_calibration(c);
        }
    }
}
