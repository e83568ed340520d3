//! 3D mice: connecting over WebHID, each device's live axes, and the calibration saved per device
//! (§6: force-calibrated devices make a parameter set feel the same on any hardware).

use egui::{RichText, Ui};
use physcam_input::spacemouse::{ButtonAction, Calibration};

use super::{Context, Section};

/// The 3D-mouse section.
pub struct SpaceMouse;

impl Section for SpaceMouse {
    fn title(&self) -> &'static str {
        "3D mouse (SpaceMouse / Spaceball)"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        match cx.platform.hid_available() {
            Ok(()) => {
                if ui.button("Connect 3D mouse").clicked() {
                    cx.platform.hid_request();
                }
            }
            Err(why) => {
                ui.add_enabled(false, egui::Button::new("Connect 3D mouse")).on_disabled_hover_text(why.clone());
                ui.label(RichText::new(why).small());
            }
        }
        let live = &mut cx.session.live;
        ui.checkbox(&mut live.ignore_unfocused, "ignore input while the page is hidden or unfocused");
        if live.devices.is_empty() {
            ui.label("no 3D mouse connected");
        }
        for d in &live.devices {
            let m = &d.mouse;
            ui.group(|ui| {
                ui.label(RichText::new(&d.name).strong());
                ui.label(format!("{} · layout {} · {:.0} reports/s · {} ignored", m.key(), m.layout.name(), m.report_rate(), m.ignored));
                if let Some(e) = &m.last_error {
                    ui.label(RichText::new(format!("last ignored report: {e}")).small());
                }
                let n = m.normalised();
                for (i, name) in ["x", "y", "z", "rx", "ry", "rz"].iter().enumerate() {
                    ui.horizontal(|ui| {
                        ui.label(format!("{name:>2}"));
                        ui.add(egui::ProgressBar::new(((n[i] + 1.0) / 2.0) as f32).desired_width(160.0).text(format!("{}", m.raw[i])));
                    });
                }
                ui.label(format!("buttons: {:#06b}", m.buttons));
            });
        }
        for (_, name, reason) in &live.ignored_interfaces {
            ui.label(RichText::new(format!("{name}: ignored interface — {reason}")).small()).on_hover_text(
                "A receiver shows the browser several interfaces; only the one with the multi-axis collection moves the camera.",
            );
        }
        let keys: Vec<String> = live.devices.iter().map(|d| d.mouse.key()).collect();
        if let Some(first) = keys.first()
            && !live.selected_device.as_ref().is_some_and(|k| keys.contains(k))
        {
            live.selected_device = Some(first.clone());
        }
        let Some(key) = live.selected_device.clone() else { return };
        ui.label(format!("calibration of {key} (saved per device)"));
        let mut cal = live.calibration(&key);
        let before = cal.clone();
        calibration_ui(ui, &mut cal);
        if cal != before {
            cx.session.set_calibration(key, cal);
        }
    }
}

fn calibration_ui(ui: &mut Ui, cal: &mut Calibration) {
    ui.add(egui::Slider::new(&mut cal.full_scale_force, 0.01..=1e3).logarithmic(true).text("full-scale force").suffix(" N"))
        .on_hover_text("§6: force-calibrated devices make a parameter set feel the same on any hardware.");
    ui.add(egui::Slider::new(&mut cal.full_scale_torque, 1e-4..=10.0).logarithmic(true).text("full-scale torque").suffix(" N·m"));
    ui.add(egui::Slider::new(&mut cal.curve, 1.0..=3.0).text("response curve (1 linear … 3 cubic)"));
    ui.checkbox(&mut cal.dominant, "dominant axis only")
        .on_hover_text("Only the largest of the six axes passes: moving along one axis at a time (§3.3).");
    ui.horizontal(|ui| {
        ui.checkbox(&mut cal.translation, "translation");
        ui.checkbox(&mut cal.rotation, "rotation");
    });
    let body = ["force x", "force y", "force z", "torque x", "torque y", "torque z"];
    let device = ["x", "y", "z", "rx", "ry", "rz"];
    egui::Grid::new("calibration").num_columns(5).show(ui, |ui| {
        for title in ["body", "from", "invert", "deadzone", "gain"] {
            ui.label(title);
        }
        ui.end_row();
        for i in 0..6 {
            ui.label(body[i]);
            egui::ComboBox::from_id_salt(("src", i)).width(48.0).selected_text(device[cal.map[i].source.min(5)]).show_ui(ui, |ui| {
                for (k, d) in device.iter().enumerate() {
                    ui.selectable_value(&mut cal.map[i].source, k, *d);
                }
            });
            ui.checkbox(&mut cal.map[i].invert, "");
            ui.add(egui::DragValue::new(&mut cal.deadzone[i]).range(0.0..=0.9).speed(0.005));
            ui.add(egui::DragValue::new(&mut cal.gain[i]).range(0.0..=100.0).speed(0.01));
            ui.end_row();
        }
    });
    for b in 0..4 {
        if cal.buttons.len() <= b {
            cal.buttons.resize(b + 1, ButtonAction::None);
        }
        egui::ComboBox::from_label(format!("button {}", b + 1)).selected_text(cal.buttons[b].label()).show_ui(ui, |ui| {
            for a in ButtonAction::ALL {
                ui.selectable_value(&mut cal.buttons[b], a, a.label());
            }
        });
    }
    if ui.button("default calibration").clicked() {
        *cal = Calibration::default();
    }
}
