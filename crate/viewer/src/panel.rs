//! The egui panel: every parameter of the document, presets and blending, sharing and saved sets,
//! input gains, the 3D-mouse section and live plots; plus the HUD and messages over the view.

use egui::{Color32, RichText, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use glam::DVec3;
use physcam_dynamics::{AxisFriction, Integrator, MAX_COEFFICIENT, MAX_INERTIA, MAX_MASS, MIN_INERTIA, MIN_MASS, PRESETS, Params};
use physcam_input::spacemouse::{ButtonAction, Calibration};

use crate::app::{Level, ViewerApp};

const AXES: [&str; 3] = ["x", "y", "z"];

/// A log slider for a non-negative coefficient, with 0 reachable.
fn coefficient(ui: &mut Ui, value: &mut f64, max: f64, unit: &str, help: &str) -> bool {
    ui.add(egui::Slider::new(value, 0.0..=max).logarithmic(true).smallest_positive(1e-3).suffix(format!(" {unit}")).max_decimals(4))
        .on_hover_text(help)
        .changed()
}

fn vec3_row(ui: &mut Ui, label: &str, v: &mut DVec3, max: f64, unit: &str, help: &str) -> bool {
    let mut changed = false;
    ui.label(label).on_hover_text(help);
    ui.end_row();
    for (i, axis) in AXES.iter().enumerate() {
        ui.label(format!("  {axis}"));
        changed |= coefficient(ui, &mut v[i], max, unit, help);
        ui.end_row();
    }
    changed
}

fn friction(ui: &mut Ui, id: &str, f: &mut AxisFriction, rotational: bool) -> bool {
    let (visc, thr, speed, spring, damping) =
        if rotational { ("N·m·s/rad", "N·m", "rad/s", "N·m/rad", "N·m·s/rad") } else { ("N·s/m", "N", "m/s", "N/m", "N·s/m") };
    let mut changed = false;
    egui::Grid::new(id).num_columns(2).show(ui, |ui| {
        changed |= vec3_row(ui, "viscous friction k_vd", &mut f.viscous, MAX_COEFFICIENT, visc,
            "§3.2: \"The viscous friction parameter specifies the degree of velocity control.\" Acts while the axis is dynamic.");
        changed |= vec3_row(ui, if rotational { "static threshold torque T_s" } else { "static threshold force F_s" }, &mut f.static_threshold, MAX_COEFFICIENT, thr,
            "§3.3: \"A small static friction parameter establishes a threshold force below which the camera will stay stationary.\" 0 = never static; 1e6 locks the axis in the static state (position control).");
        changed |= vec3_row(ui, "static threshold speed", &mut f.static_speed, MAX_COEFFICIENT, speed,
            "§3.3: \"A small threshold velocity provides a breaking force that brings the camera to rest more rapidly than the viscous friction forces.\" 0 = never static.");
        changed |= vec3_row(ui, "spring k_ss", &mut f.spring, MAX_COEFFICIENT, spring,
            "§3.4: \"a small applied force will move the camera slightly, but it will pop back to its rest position.\" Acts only while static.");
        changed |= vec3_row(ui, "spring damping k_vs", &mut f.damping, MAX_COEFFICIENT, damping,
            "§3.4: \"if the damping factor is set low, a genuinely bouncy camera motion can be created.\" Acts only while static.");
    });
    changed
}

fn locks(ui: &mut Ui, label: &str, l: &mut [bool; 3], names: [&str; 3]) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(label);
        for (i, n) in names.iter().enumerate() {
            changed |= ui.checkbox(&mut l[i], *n).changed();
        }
    });
    changed
}

/// The side panel.
pub fn panel(app: &mut ViewerApp, ui: &mut Ui) {
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.heading("physcam");
        ui.label(RichText::new("The camera is a rigid body on a mount with friction and springs (Turner et al. 1991).").small());
        ui.separator();
        presets(app, ui);
        scene_section(app, ui);
        let mut changed = false;
        let p = &mut app.rig.params;
        egui::CollapsingHeader::new("Mass and inertia").default_open(true).show(ui, |ui| {
            changed |= ui
                .add(egui::Slider::new(&mut p.mass, MIN_MASS..=MAX_MASS).logarithmic(true).text("mass").suffix(" kg"))
                .on_hover_text("§3.1: \"The camera mass parameter determines the degree of acceleration control.\" Higher mass gives smoother motion but is harder to stop.")
                .changed();
            ui.label("box size (eq. A3)");
            ui.horizontal(|ui| {
                for (i, axis) in AXES.iter().enumerate() {
                    changed |= ui.add(egui::DragValue::new(&mut p.size[i]).range(1e-3..=1e3).speed(0.01).suffix(" m").prefix(format!("{axis} "))).changed();
                }
            });
            let mut explicit = p.inertia.is_some();
            if ui.checkbox(&mut explicit, "give the inertia directly").on_hover_text("§3.1: \"the inertia tensor determines the degree of torque control by the user over the camera orientation.\"").changed() {
                p.inertia = explicit.then(|| p.principal_inertia());
                changed = true;
            }
            if let Some(i) = p.inertia.as_mut() {
                for k in 0..3 {
                    changed |= ui
                        .add(egui::Slider::new(&mut i[k], MIN_INERTIA..=MAX_INERTIA).logarithmic(true).text(format!("I_{}{}", AXES[k], AXES[k])).suffix(" kg·m²"))
                        .changed();
                }
            } else {
                let i = p.principal_inertia();
                ui.label(format!("I = ({:.4}, {:.4}, {:.4}) kg·m²", i.x, i.y, i.z));
            }
        });
        egui::CollapsingHeader::new("Translation (rails x, y, z)").show(ui, |ui| changed |= friction(ui, "linear", &mut p.linear, false));
        egui::CollapsingHeader::new("Rotation (gimbals x, y, z)").show(ui, |ui| changed |= friction(ui, "angular", &mut p.angular, true));
        egui::CollapsingHeader::new("Locks").default_open(true).show(ui, |ui| {
            changed |= locks(ui, "rails", &mut p.locks.linear, ["x", "y", "z"]);
            changed |= locks(ui, "gimbals", &mut p.locks.angular, ["pitch", "yaw", "roll"]);
            changed |= ui
                .checkbox(&mut p.locks.horizon, "lock horizon")
                .on_hover_text("Keeps the horizon level (no roll relative to world up) while yaw and pitch stay free; the rails become level like a dolly's.")
                .changed();
        });
        egui::CollapsingHeader::new("Integrator and brake").show(ui, |ui| {
            ui.horizontal(|ui| {
                changed |= ui.radio_value(&mut p.integrator, Integrator::Stable, "stable").on_hover_text("Exact per-axis solution at a fixed 120 Hz step: stable for any parameters, independent of the frame rate.").changed();
                changed |= ui.radio_value(&mut p.integrator, Integrator::Paper, "paper (B3)").on_hover_text("The paper's explicit central differences, stepped once per displayed frame. Diverges when ω·Δt > 2.").changed();
            });
            changed |= ui
                .add(egui::Slider::new(&mut p.brake, 1.0..=1e3).logarithmic(true).text("brake factor"))
                .on_hover_text("§4: \"a mouse button or foot pedal can be set to momentarily increase the amount of viscous friction, acting as a kind of break.\" Hold Space, gamepad A or 3D-mouse button 1.")
                .changed();
        });
        egui::CollapsingHeader::new("Viscosity field").show(ui, |ui| {
            let f = &mut p.field;
            changed |= ui.checkbox(&mut f.enabled, "viscosity rises near objects").on_hover_text("§4: \"the camera viscous friction parameter increases in the vicinity of objects\": acceleration control far away, velocity control close up.").changed();
            changed |= ui.add(egui::Slider::new(&mut f.near, 1e-3..=100.0).logarithmic(true).text("near").suffix(" m")).changed();
            changed |= ui.add(egui::Slider::new(&mut f.far, 1e-2..=1000.0).logarithmic(true).text("far").suffix(" m")).changed();
            f.far = f.far.max(f.near * 1.01);
            changed |= coefficient(ui, &mut f.linear, MAX_COEFFICIENT, "N·s/m at near", "extra linear viscous friction at the near distance");
            changed |= coefficient(ui, &mut f.angular, MAX_COEFFICIENT, "N·m·s/rad at near", "extra angular viscous friction at the near distance");
            ui.checkbox(&mut app.field_tint, "tint surfaces within reach of the field");
            ui.label(format!("field now: {:.0} % of the extra friction", app.field_weight * 100.0));
            ui.label(RichText::new("Distances are at the reference scene size (20 m); the viewer scales them with the scene.").small());
        });
        if changed {
            app.preset_name = None;
            app.blend.active = false;
        }
        gains(app, ui);
        spacemouse(app, ui);
        sharing(app, ui);
        plots(app, ui);
        ui.separator();
        ui.label(RichText::new("Shift+Tab hides this panel. Keys: W/S A/D R/F move, arrows yaw/pitch, Q/E roll, Space brake. Mouse: left-drag look, right-drag move, wheel forward.").small());
    });
}

fn presets(app: &mut ViewerApp, ui: &mut Ui) {
    ui.horizontal(|ui| {
        let current = app.preset_name.unwrap_or("custom");
        egui::ComboBox::from_label("preset").selected_text(current).show_ui(ui, |ui| {
            for (i, p) in PRESETS.iter().enumerate() {
                if ui.selectable_label(app.preset_name == Some(p.name), p.name).on_hover_text(p.comment).clicked() {
                    app.apply_preset(i);
                    app.blend.active = false;
                }
            }
        });
        if ui.button("reset camera").clicked() {
            app.rig.reset();
        }
    });
    egui::CollapsingHeader::new("Blend two presets (§4)").show(ui, |ui| {
        let mut changed = false;
        for (label, idx) in [("from", &mut app.blend.a), ("to", &mut app.blend.b)] {
            egui::ComboBox::from_label(label).selected_text(PRESETS[*idx].name).show_ui(ui, |ui| {
                for (i, p) in PRESETS.iter().enumerate() {
                    changed |= ui.selectable_value(idx, i, p.name).changed();
                }
            });
        }
        changed |= ui
            .add(egui::Slider::new(&mut app.blend.s, 0.0..=1.0).text("blend"))
            .on_hover_text("§4: \"a continuously variable set of behaviors\": positive values blend geometrically.")
            .changed();
        if changed {
            app.blend.active = true;
        }
        if changed && app.blend.active {
            app.apply_blend();
        }
    });
}

fn scene_section(app: &mut ViewerApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Scene").show(ui, |ui| {
        ui.label(format!("{} — {} triangles", app.scene_name, app.scene.as_ref().map_or(0, |s| s.triangle_count())));
        ui.label(format!("scale: {:.3} m per rig metre", app.rig.scale()));
        if ui.button("open glTF / glb…").on_hover_text("Or drop a file on the page, or add ?scene=URL to the address.").clicked() {
            app.platform.pick_file("scene");
        }
    });
}

fn gains(app: &mut ViewerApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Input gains").show(ui, |ui| {
        let g = &mut app.gains;
        let row = |ui: &mut Ui, v: &mut f64, max: f64, text: &str, unit: &str| {
            ui.add(egui::Slider::new(v, 0.0..=max).logarithmic(true).smallest_positive(1e-5).text(text).suffix(format!(" {unit}")));
        };
        row(ui, &mut g.key_force, 1e3, "keyboard force", "N");
        row(ui, &mut g.key_torque, 10.0, "keyboard torque", "N·m");
        row(ui, &mut g.drag_torque, 0.1, "mouse look", "N·m·s/px");
        row(ui, &mut g.drag_force, 1.0, "mouse move", "N·s/px");
        row(ui, &mut g.wheel_force, 1e3, "wheel push", "N");
        row(ui, &mut g.pad_force, 1e3, "gamepad force", "N");
        row(ui, &mut g.pad_torque, 10.0, "gamepad torque", "N·m");
        if ui.button("default gains").clicked() {
            *g = physcam_input::Gains::default();
        }
    });
}

fn spacemouse(app: &mut ViewerApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("3D mouse (SpaceMouse / Spaceball)").show(ui, |ui| {
        match app.platform.hid_available() {
            Ok(()) => {
                if ui.button("Connect 3D mouse").clicked() {
                    app.platform.hid_request();
                }
            }
            Err(why) => {
                ui.add_enabled(false, egui::Button::new("Connect 3D mouse")).on_disabled_hover_text(why.clone());
                ui.label(RichText::new(why).small());
            }
        }
        ui.checkbox(&mut app.ignore_unfocused, "ignore input while the page is hidden or unfocused");
        if app.devices.is_empty() {
            ui.label("no 3D mouse connected");
        }
        let mut keys = Vec::new();
        for d in &app.devices {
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
            keys.push(m.key());
        }
        if let Some(first) = keys.first()
            && !app.selected_device.as_ref().is_some_and(|k| keys.contains(k))
        {
            app.selected_device = Some(first.clone());
        }
        let Some(key) = app.selected_device.clone() else { return };
        ui.label(format!("calibration of {key} (saved per device)"));
        let mut cal = app.calibration(&key);
        let before = cal.clone();
        calibration_ui(ui, &mut cal);
        if cal != before {
            app.calibrations.insert(key, cal);
            app.save_calibrations();
        }
    });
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
        ui.label("body");
        ui.label("from");
        ui.label("invert");
        ui.label("deadzone");
        ui.label("gain");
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

fn sharing(app: &mut ViewerApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Share, save, export").show(ui, |ui| {
        if ui.button("copy share link").clicked() {
            app.share_text = app.share_url();
            app.platform.copy_text(&app.share_text);
            app.post(Level::Info, "share link copied");
        }
        if !app.share_text.is_empty() {
            ui.add(egui::TextEdit::singleline(&mut app.share_text.as_str()).desired_width(f32::INFINITY));
        }
        ui.horizontal(|ui| {
            ui.add(egui::TextEdit::singleline(&mut app.set_name).hint_text("name").desired_width(120.0));
            if ui.button("save set").clicked() && !app.set_name.trim().is_empty() {
                app.saved_sets.insert(app.set_name.trim().to_owned(), app.rig.params.to_value());
                app.save_sets();
                app.post(Level::Info, format!("saved “{}”", app.set_name.trim()));
            }
        });
        let mut load = None;
        let mut delete = None;
        for name in app.saved_sets.keys() {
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
            && let Some(doc) = app.saved_sets.get(&name).cloned()
        {
            match Params::from_value(&doc) {
                Ok(p) => app.set_params(p, None),
                Err(e) => app.post(Level::Error, format!("saved set “{name}” is invalid: {e}")),
            }
        }
        if let Some(name) = delete {
            app.saved_sets.remove(&name);
            app.save_sets();
        }
        ui.separator();
        if app.rig.is_recording() {
            if ui.button("■ stop recording and save the input CSV").clicked()
                && let Some(rec) = app.rig.stop_recording()
            {
                app.platform.download("physcam-input.csv", &physcam_dynamics::replay::to_csv(&rec.rows));
                app.replay_command =
                    format!("camsim run --params physcam-params.json --input physcam-input.csv --start {}", rec.start_arg());
                if app.rig.params.field.enabled {
                    app.post(Level::Error, "camsim has no scene: the viscosity field is not replayed");
                }
            }
        } else if ui
            .button("● record input")
            .on_hover_text("Records the summed force and torque at each physics step, for camsim to replay the same path (in rig units).")
            .clicked()
        {
            app.rig.start_recording();
            app.replay_command.clear();
        }
        if !app.replay_command.is_empty() {
            ui.label("replay it headless (export the parameters as physcam-params.json too):");
            ui.add(egui::TextEdit::multiline(&mut app.replay_command.as_str()).desired_rows(2).desired_width(f32::INFINITY));
        }
        ui.horizontal(|ui| {
            if ui.button("export JSON").clicked() {
                app.platform.download("physcam-params.json", &app.rig.params.to_json());
            }
            if ui.button("import JSON…").clicked() {
                app.platform.pick_file("params");
            }
        });
    });
}

fn plots(app: &mut ViewerApp, ui: &mut Ui) {
    egui::CollapsingHeader::new("Plots (last 10 s)").default_open(false).show(ui, |ui| {
        let series =
            |f: &dyn Fn(&physcam_core::Sample) -> f64| -> PlotPoints<'static> { app.history.iter().map(|s| [s.t, f(s)]).collect() };
        let colors = [Color32::from_rgb(230, 80, 80), Color32::from_rgb(80, 190, 80), Color32::from_rgb(80, 120, 240)];
        let plot = |ui: &mut Ui, id: &str, lines: Vec<(String, PlotPoints<'static>, Color32)>| {
            ui.label(id);
            Plot::new(id).height(110.0).legend(Legend::default()).allow_scroll(false).allow_drag(false).show(ui, |p| {
                for (name, pts, c) in lines {
                    p.line(Line::new(name, pts).color(c));
                }
            });
        };
        let by_axis = |name: &str, f: fn(&physcam_core::Sample, usize) -> f64| -> Vec<(String, PlotPoints<'static>, Color32)> {
            (0..3).map(|i| (format!("{name} {}", AXES[i]), series(&|s| f(s, i)), colors[i])).collect()
        };
        plot(ui, "input force (N)", by_axis("F", |s, i| s.force[i]));
        plot(ui, "input torque (N·m)", by_axis("T", |s, i| s.torque[i]));
        plot(ui, "velocity, body frame (rig m/s)", by_axis("v", |s, i| s.velocity[i]));
        plot(ui, "angular velocity (rad/s)", by_axis("ω", |s, i| s.angular_velocity[i]));
        let mut state_lines = Vec::new();
        for bit in 0..6 {
            let name = if bit < 3 { format!("rail {}", AXES[bit]) } else { format!("gimbal {}", AXES[bit - 3]) };
            let pts: PlotPoints<'static> = app
                .history
                .iter()
                .map(|s| [s.t, f64::from(bit as u8) * 1.5 + if s.static_mask & (1 << bit) != 0 { 1.0 } else { 0.0 }])
                .collect();
            state_lines.push((name, pts, colors[bit % 3]));
        }
        plot(ui, "static (high) / dynamic (low) per axis", state_lines);
    });
}

/// The heads-up display over the view.
pub fn hud(app: &ViewerApp, ui: &mut Ui, rect: egui::Rect) {
    let s = app.rig.state_world();
    let mode = app.preset_name.unwrap_or(if app.blend.active { "blend" } else { "custom" });
    let statics: String = (0..6).map(|b| if s.static_mask & (1 << b) != 0 { 'S' } else { '·' }).collect();
    let text = format!(
        "{:.2} m/s · {:.0}°/s\n{mode}{}\nstatic {statics}\n{:.2} ms/frame · {}",
        s.speed(),
        s.angular_velocity.length().to_degrees(),
        if app.last_brake { " · BRAKE" } else { "" },
        app.frame_ms,
        app.backend,
    );
    let pos = egui::pos2(rect.right() - 8.0, rect.top() + 8.0);
    ui.painter().text(pos, egui::Align2::RIGHT_TOP, text, egui::FontId::monospace(12.0), Color32::from_rgba_unmultiplied(20, 20, 20, 230));
    if app.field_weight > 0.0 {
        let pos = egui::pos2(rect.right() - 8.0, rect.top() + 80.0);
        ui.painter().text(
            pos,
            egui::Align2::RIGHT_TOP,
            format!("field {:.0} %", app.field_weight * 100.0),
            egui::FontId::monospace(12.0),
            Color32::from_rgb(40, 90, 200),
        );
    }
    if !app.panel_visible {
        ui.painter().text(
            rect.left_top() + egui::vec2(8.0, 8.0),
            egui::Align2::LEFT_TOP,
            "Shift+Tab: panel",
            egui::FontId::proportional(12.0),
            Color32::from_gray(40),
        );
    }
}

/// Messages over the bottom of the view; errors stay longer.
pub fn messages(app: &mut ViewerApp, ui: &mut Ui, rect: egui::Rect, now: f64) {
    app.messages.retain(|m| now - m.at < if m.level == Level::Error { 10.0 } else { 4.0 });
    let mut y = rect.bottom() - 12.0;
    for m in app.messages.iter().rev() {
        let color = if m.level == Level::Error { Color32::from_rgb(150, 20, 20) } else { Color32::from_rgb(20, 60, 20) };
        let galley = ui.painter().layout(m.text.clone(), egui::FontId::proportional(14.0), Color32::WHITE, rect.width() - 40.0);
        let r = egui::Rect::from_min_size(egui::pos2(rect.left() + 12.0, y - galley.size().y - 8.0), galley.size() + egui::vec2(16.0, 8.0));
        ui.painter().rect_filled(r, 4.0, color.gamma_multiply(0.9));
        ui.painter().galley(r.min + egui::vec2(8.0, 4.0), galley, Color32::WHITE);
        y = r.top() - 6.0;
    }
}
