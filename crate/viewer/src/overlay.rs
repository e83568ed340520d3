//! What is drawn over the 3D view: the heads-up display and the messages.

use egui::{Color32, Ui};
use physcam_core::{Level, Session};

/// The frame figures the HUD shows.
pub struct FrameInfo<'a> {
    /// Median CPU time per frame, ms.
    pub frame_ms: f64,
    /// Rendering backend.
    pub backend: &'a str,
    /// Whether the panel is shown (else the HUD says how to bring it back).
    pub panel_visible: bool,
    /// A phone's layout: the HUD in one short line, without the frame figures.
    pub compact: bool,
}

/// The heads-up display of the selected camera, top right of its pane (under its `label` where
/// the pane is too narrow): speed and turn rate in world units, the preset, the input's force and
/// torque (the keys ramp up), the brake, the field's strength. In one short line on a phone and
/// wherever the full one would cover more than a tenth of the pane. Returns where it is drawn.
pub fn hud(painter: &egui::Painter, rect: egui::Rect, label: egui::Rect, session: &Session, info: &FrameInfo<'_>) -> egui::Rect {
    let camera = session.cameras.selected();
    let s = camera.rig.state_world();
    let mode = camera.preset.unwrap_or(if session.cameras.blend.active { "blend" } else { "custom" });
    let drive = camera.last_drive;
    let brake = if drive.brake { " · BRAKE" } else { "" };
    let short = format!("{:.2} m/s · {:.0}°/s{brake}", s.speed(), s.angular_velocity.length().to_degrees());
    // The preset is in the pane's label, unless a blend or an edit made the parameters custom.
    let mode = if camera.preset.is_some() { String::new() } else { format!("\n{mode}") };
    let long = format!("{short}{mode}\nforce {:.2} N · torque {:.3} N·m", drive.wrench.force.length(), drive.wrench.torque.length());
    let font = egui::FontId::monospace(if rect.width() < 600.0 { 12.5 } else { 14.0 });
    // The fullest text that fits the pane's width and a tenth of its area: all of it, one line,
    // or the speed alone in a small pane.
    let speed_only = format!("{:.2} m/s{brake}", s.speed());
    let texts = if info.compact { vec![short, speed_only] } else { vec![long, short, speed_only] };
    let fits = |g: &std::sync::Arc<egui::Galley>| {
        let size = g.size() + egui::vec2(12.0, 8.0);
        size.x <= rect.width() - 16.0 && size.x * size.y <= 0.1 * rect.area()
    };
    let galleys: Vec<_> = texts.into_iter().map(|t| painter.layout_no_wrap(t, font.clone(), Color32::from_gray(15))).collect();
    let Some(galley) = galleys.iter().find(|g| fits(g)).or(galleys.last()).cloned() else { return egui::Rect::NOTHING };
    let size = galley.size() + egui::vec2(12.0, 8.0);
    // Top right, right of the label where there is room; else under the label, inside the pane.
    let right = egui::pos2(rect.right() - size.x - 8.0, rect.top() + 8.0);
    let under = egui::pos2(label.left().min(rect.right() - size.x - 8.0).max(rect.left() + 2.0), label.bottom() + 6.0);
    let at = if right.x >= label.right() + 8.0 { right } else { under };
    let plate = egui::Rect::from_min_size(at, size);
    let painter = painter.with_clip_rect(rect);
    painter.rect_filled(plate, 4.0, Color32::from_white_alpha(200));
    painter.galley(plate.min + egui::vec2(6.0, 4.0), galley, Color32::from_gray(15));
    let weight = session.field_weight(camera.id);
    if weight <= 0.0 {
        return plate;
    }
    let field = painter.text(
        egui::pos2(plate.right(), plate.bottom() + 4.0),
        egui::Align2::RIGHT_TOP,
        format!("field {:.0} %", weight * 100.0),
        egui::FontId::monospace(13.0),
        Color32::from_rgb(40, 90, 200),
    );
    plate.union(field)
}

/// The frame time and backend, bottom right of the views (not on a phone), and how to bring back
/// a hidden panel; each only where it covers none of the views' overlays (`covered`).
pub fn frame_time(ui: &Ui, info: &FrameInfo<'_>, covered: &[egui::Rect]) {
    if info.compact {
        return;
    }
    let painter = ui.painter();
    let corner = ui.max_rect().right_bottom();
    let put = |at: egui::Pos2, text: String, font: egui::FontId, color: Color32| {
        let galley = painter.layout_no_wrap(text, font, color);
        let rect = egui::Align2::RIGHT_BOTTOM.anchor_size(at, galley.size());
        if !covered.iter().any(|c| c.intersects(rect)) {
            painter.galley(rect.min, galley, color);
        }
    };
    put(
        corner + egui::vec2(-8.0, -6.0),
        format!("{:.2} ms/frame · {}", info.frame_ms, info.backend),
        egui::FontId::monospace(12.0),
        Color32::from_gray(30),
    );
    if !info.panel_visible {
        put(corner + egui::vec2(-8.0, -24.0), "Shift+Tab: panel".into(), egui::FontId::proportional(14.0), Color32::from_gray(40));
    }
}

/// Recording or the timeline, top centre, below the panes' labels and readouts it would cover
/// (`covered`): what is happening and for how long.
pub fn take_badge(ui: &Ui, rect: egui::Rect, session: &Session, covered: &[egui::Rect]) {
    let text = if let Some(secs) = session.recording_seconds() {
        format!("● REC {secs:.1} s   Ctrl+R stops")
    } else if let Some(p) = session.takes.playback() {
        let what = match p.overdub_channels() {
            Some(ch) => format!("● re-recording {}", ch.names().join(" ")),
            None if p.paused => "paused: take".to_owned(),
            None => "▶ take".to_owned(),
        };
        format!("{what}  {:.1} / {:.1} s  ×{:.2}{}   Esc stops", p.time, p.duration(), p.speed, if p.looping { " loop" } else { "" })
    } else if let Some(t) = session.lecturers_take() {
        // A follower's cameras show the lecturer's take moving; this says which, and where.
        let what = if t.paused { "the lecturer paused" } else { "▶ the lecturer plays" };
        format!("{what} “{}”  {:.1} / {:.1} s  ×{:.2}{}", t.name, t.time, t.duration, t.speed, if t.looping { " loop" } else { "" })
    } else {
        return;
    };
    let red = session.recording_seconds().is_some() || session.takes.playback().is_some_and(|p| p.overdub_channels().is_some());
    let color = if red { Color32::from_rgb(170, 20, 20) } else { Color32::from_rgb(30, 60, 120) };
    let galley = ui.painter().layout_no_wrap(text, egui::FontId::proportional(15.0), Color32::WHITE);
    let mut r = egui::Rect::from_center_size(egui::pos2(rect.center().x, rect.top() + 20.0), galley.size() + egui::vec2(20.0, 10.0));
    while let Some(below) = covered.iter().filter(|c| c.intersects(r)).map(|c| c.bottom()).reduce(f32::max) {
        r = r.translate(egui::vec2(0.0, below + 4.0 - r.top()));
    }
    ui.painter().rect_filled(r, 6.0, color.gamma_multiply(0.92));
    ui.painter().galley(r.min + egui::vec2(10.0, 5.0), galley, Color32::WHITE);
}

/// The messages still shown at `now`, over the bottom of the view, newest lowest: beside the mount
/// diagram (`mount`) where there is room for a readable column, else above it, never over it.
pub fn messages(ui: &Ui, rect: egui::Rect, session: &Session, now: f64, mount: Option<egui::Rect>) {
    // Room kept on the right of the bottom line for the frame-time label.
    const LABEL_W: f32 = 190.0;
    const MIN_COLUMN: f32 = 260.0;
    // Only a diagram on the view's bottom edge is in the way (in a grid of views a top pane's is not).
    let (left, mut y, right) = match mount.filter(|m| m.bottom() > rect.bottom() - 40.0) {
        Some(m) if rect.right() - LABEL_W - (m.right() + 12.0) >= MIN_COLUMN => {
            (m.right() + 12.0, rect.bottom() - 12.0, rect.right() - LABEL_W)
        }
        Some(m) => (rect.left() + 12.0, m.top() - 6.0, rect.right() - 12.0),
        None => (rect.left() + 12.0, rect.bottom() - 12.0, rect.right() - 12.0),
    };
    let shown: Vec<_> = session.messages().shown(now).collect();
    for m in shown.iter().rev() {
        let color = if m.level == Level::Error { Color32::from_rgb(150, 20, 20) } else { Color32::from_rgb(20, 60, 20) };
        let galley = ui.painter().layout(m.text.clone(), egui::FontId::proportional(14.0), Color32::WHITE, right - left - 16.0);
        let r = egui::Rect::from_min_size(egui::pos2(left, y - galley.size().y - 8.0), galley.size() + egui::vec2(16.0, 8.0));
        ui.painter().rect_filled(r, 4.0, color.gamma_multiply(0.9));
        ui.painter().galley(r.min + egui::vec2(8.0, 4.0), galley, Color32::WHITE);
        y = r.top() - 6.0;
    }
}

/// A phone page's pairing with the lecturer, over the bottom of the view: connecting, asking to
/// drive, or driving (and how). Returns the plate's rect, for the messages to keep above it.
pub fn phone_banner(ui: &Ui, rect: egui::Rect, session: &Session) -> Option<egui::Rect> {
    use physcam_core::PhonePairing;
    let room = session.room.as_ref()?;
    let lecturer = room.members.iter().find(|m| m.role == physcam_protocol::Role::Lecturer).map_or("the lecturer", |m| m.name.as_str());
    let (text, color) = match session.phone_pairing()? {
        PhonePairing::Connecting(None) => (format!("Connecting to room {}…", room.code), Color32::from_gray(60)),
        PhonePairing::Connecting(Some(why)) => {
            (format!("Not connected to room {}: {why}. Trying again…", room.code), Color32::from_rgb(150, 20, 20))
        }
        PhonePairing::Asking => (
            format!("Asking {lecturer} to let this phone drive (room {}). They allow it in their panel's Room section.", room.code),
            Color32::from_rgb(30, 60, 120),
        ),
        PhonePairing::Driving if session.live.motion_on => {
            (format!("Driving {lecturer}'s camera: tilt the phone to turn it, fingers to move it."), Color32::from_rgb(20, 90, 40))
        }
        PhonePairing::Driving => (
            format!("Driving {lecturer}'s camera with your fingers; tap tilt (top left) to turn it by tilting the phone."),
            Color32::from_rgb(20, 90, 40),
        ),
    };
    let width = (rect.width() - 24.0).max(120.0);
    let galley = ui.painter().layout(text, egui::FontId::proportional(15.0), Color32::WHITE, width - 20.0);
    let plate = egui::Rect::from_min_size(
        egui::pos2(rect.left() + 12.0, rect.bottom() - 12.0 - galley.size().y - 12.0),
        egui::vec2(width, galley.size().y + 12.0),
    );
    ui.painter().rect_filled(plate, 8.0, color.gamma_multiply(0.92));
    ui.painter().galley(plate.min + egui::vec2(10.0, 6.0), galley, Color32::WHITE);
    Some(plate)
}
