//! The camera views side by side and the overview: each pane renders one camera (or the overview)
//! and draws its label; the selected camera's pane shows its physics (the mount diagram and the
//! input bars); the overview draws every camera as a frustum with its trail, and the selected
//! camera's force, velocity and rest pose.

use egui::{Color32, Pos2, Rect, Stroke, Ui};
use glam::{DQuat, DVec3, Mat4, Vec4};
use physcam_core::page::PanePlace;
use physcam_core::{CameraId, FOV_Y, Session, grid};

use crate::panel::ViewOptions;
use crate::render::{self, View};
use crate::style::{AXIS_COLORS, AXIS_NAMES, AxisState, axis_states, camera_color};

/// A pane's projection: world → pixels.
struct Projector {
    view_proj: Mat4,
    rect: Rect,
}

impl Projector {
    fn point(&self, world: DVec3) -> Option<Pos2> {
        let c = self.view_proj * Vec4::from((world.as_vec3(), 1.0));
        if c.w <= 1e-6 {
            return None;
        }
        let n = c.truncate() / c.w;
        if n.z > 1.0 {
            return None;
        }
        Some(Pos2::new(self.rect.left() + (n.x + 1.0) * 0.5 * self.rect.width(), self.rect.top() + (1.0 - n.y) * 0.5 * self.rect.height()))
    }

    fn line(&self, painter: &egui::Painter, a: DVec3, b: DVec3, stroke: Stroke) {
        if let (Some(p), Some(q)) = (self.point(a), self.point(b)) {
            painter.line_segment([p, q], stroke);
        }
    }

    fn arrow(&self, painter: &egui::Painter, from: DVec3, to: DVec3, stroke: Stroke) {
        if let (Some(p), Some(q)) = (self.point(from), self.point(to)) {
            let d = q - p;
            if d.length() < 2.0 {
                return;
            }
            painter.arrow(p, d, stroke);
        }
    }
}

/// The view of a pose into `rect`.
fn view_of(session: &Session, eye: DVec3, orientation: DQuat, rect: Rect, options: &ViewOptions, field: [f32; 3]) -> View {
    let (floor, size) = session.scene().map_or((0.0, 20.0), |sc| (sc.bounds.min.y, sc.bounds.diagonal().max(1e-4)));
    View {
        eye: eye.as_vec3(),
        orientation: orientation.as_quat(),
        fov_y: FOV_Y,
        aspect: rect.width() / rect.height().max(1.0),
        scene_size: size,
        floor: floor - size * 2e-3, // below the scene: the ground mesh must win the depth test
        field: if options.field_tint { field } else { [field[0], field[1], 0.0] },
    }
}

/// What [`show`] reports: the camera whose pane was clicked, the selected camera's pane (where
/// the HUD goes) and every pane's place.
pub struct Shown {
    /// The camera whose pane was clicked, if any.
    pub clicked: Option<CameraId>,
    /// The selected camera's pane.
    pub selected: Rect,
    /// Every pane, in view order (the overview last).
    pub panes: Vec<PanePlace>,
    /// Where the selected camera's mount diagram is drawn, if it is (messages keep clear of it).
    pub mount: Option<Rect>,
}

/// Draws every pane into `rect`; with `text` false, the scenes and frames only (the first frame:
/// text laid out for the first time is slow in wasm, and the scene should not wait for it).
pub fn show(
    ui: &Ui,
    rect: Rect,
    response: &egui::Response,
    session: &Session,
    options: &ViewOptions,
    gpu_ready: bool,
    text: bool,
) -> Shown {
    let cameras = session.cameras.all();
    let overview = session.overview_pose();
    let n = cameras.len() + usize::from(overview.is_some());
    let panes = grid(n, rect.width() / rect.height().max(1.0));
    let to_rect = |i: usize| {
        let p = panes[i];
        Rect::from_min_size(
            Pos2::new(rect.left() + p.x * rect.width(), rect.top() + p.y * rect.height()),
            egui::vec2(p.w * rect.width(), p.h * rect.height()),
        )
        .shrink(if n > 1 { 1.0 } else { 0.0 })
    };
    let selected = session.cameras.selected().id;
    let mut clicked = None;
    let mut selected_rect = rect;
    let mut mount = None;
    let mut places = Vec::with_capacity(n);
    let zoom = ui.ctx().zoom_factor();
    let css = |r: Rect| [r.left() * zoom, r.top() * zoom, r.width() * zoom, r.height() * zoom];
    let place = |shows: &str, r: Rect| PanePlace { shows: shows.to_owned(), rect: css(r), mount: None };
    let painter = ui.painter();
    for (i, c) in cameras.iter().enumerate() {
        let r = to_rect(i);
        places.push(place(&c.name, r));
        let world = c.rig.display_world();
        let field = &c.rig.params.field;
        let scale = c.rig.scale();
        let f = [(field.near * scale) as f32, (field.far * scale) as f32, if field.enabled { 1.0 } else { 0.0 }];
        let view = view_of(session, world.position, world.orientation, r, options, f);
        paint_scene(painter, r, view, i, gpu_ready);
        if c.id == selected {
            selected_rect = r;
        }
        if text {
            let inset = if r.left() - rect.left() < 2.0 && r.top() - rect.top() < 2.0 { options.label_inset } else { 0.0 };
            pane_label(painter, r, c, i, c.id == selected && n > 1, inset);
            if c.id == selected {
                mount = mount_diagram(painter, r, session, options);
                if let Some(place) = places.last_mut() {
                    place.mount = mount.map(css);
                }
            } else {
                painter.text(
                    r.left_bottom() + egui::vec2(8.0, -8.0),
                    egui::Align2::LEFT_BOTTOM,
                    format!("{:.2} m/s", c.rig.state_world().speed()),
                    egui::FontId::monospace(14.0),
                    Color32::from_gray(20),
                );
            }
        }
        if response.clicked() && response.interact_pointer_pos().is_some_and(|p| r.contains(p)) {
            clicked = Some(c.id);
        }
    }
    if let Some((eye, orientation)) = overview {
        let i = cameras.len();
        let r = to_rect(i);
        places.push(place("overview", r));
        let view = view_of(session, eye, orientation, r, options, [0.0, 1.0, 0.0]);
        paint_scene(painter, r, view, i, gpu_ready);
        if text {
            let projector = Projector { view_proj: view.view_proj(), rect: r };
            let clipped = painter.with_clip_rect(r);
            overview_overlay(&clipped, &projector, session, eye);
            let kind = session.viewpoints.overview.label();
            let inset = if r.left() - rect.left() < 2.0 && r.top() - rect.top() < 2.0 { options.label_inset } else { 0.0 };
            label(painter, r, &format!("overview · {kind}"), Color32::from_gray(30), false, inset);
        }
    }
    Shown { clicked, selected: selected_rect, panes: places, mount }
}

/// A camera's pane label: its name, and its preset where that differs.
fn pane_label(painter: &egui::Painter, r: Rect, c: &physcam_core::Camera, slot: usize, framed: bool, inset: f32) {
    let preset = c.preset.unwrap_or("custom");
    let same = c.name.replace(' ', "-") == preset;
    let text = if same { c.name.clone() } else { format!("{} · {preset}", c.name) };
    label(painter, r, &text, camera_color(slot), framed, inset);
}

fn paint_scene(painter: &egui::Painter, r: Rect, view: View, slot: usize, gpu_ready: bool) {
    if gpu_ready {
        painter.add(render::paint_callback(r, view, slot));
    } else {
        painter.rect_filled(r, 0.0, Color32::from_rgb(40, 44, 52));
    }
}

/// A pane's label, top left, on a light plate; the selected pane also gets a frame.
fn label(painter: &egui::Painter, r: Rect, text: &str, color: Color32, framed: bool, inset: f32) {
    if framed {
        painter.rect_stroke(r.shrink(1.5), 0.0, Stroke::new(3.0, color), egui::StrokeKind::Inside);
    }
    let galley = painter.layout_no_wrap(text.to_owned(), egui::FontId::proportional(16.0), Color32::from_gray(15));
    let plate = Rect::from_min_size(r.left_top() + egui::vec2(8.0 + inset, 8.0), galley.size() + egui::vec2(26.0, 8.0));
    painter.rect_filled(plate, 4.0, Color32::from_white_alpha(215));
    painter.circle_filled(plate.left_center() + egui::vec2(10.0, 0.0), 5.0, color);
    painter.galley(plate.min + egui::vec2(20.0, 4.0), galley, Color32::from_gray(15));
}

/// Every camera's trail (fading with age) and frustum; the selected camera's input force,
/// velocity and spring rest pose X₀ (a cross joined to the camera by its rail's colour).
fn overview_overlay(painter: &egui::Painter, pr: &Projector, session: &Session, eye: DVec3) {
    let selected = session.cameras.selected().id;
    let now = session.cameras.all().iter().filter_map(|c| c.trail.iter().last().map(|(t, _)| *t)).fold(0.0, f64::max);
    for (i, c) in session.cameras.all().iter().enumerate() {
        let color = camera_color(i);
        let window = c.trail.window().max(1.0);
        let points: Vec<_> = c.trail.iter().copied().collect();
        for w in points.windows(2) {
            let age = ((now - w[1].0) / window).clamp(0.0, 1.0) as f32;
            pr.line(painter, w[0].1, w[1].1, Stroke::new(2.5, color.gamma_multiply(1.0 - 0.8 * age)));
        }
        let s = c.rig.display_world();
        let size = (s.position.distance(eye) * 0.06).max(1e-3);
        frustum(painter, pr, s.position, s.orientation, size, Stroke::new(if c.id == selected { 3.0 } else { 2.0 }, color));
        if let Some(p) = pr.point(s.position) {
            painter.text(p + egui::vec2(8.0, -8.0), egui::Align2::LEFT_BOTTOM, &c.name, egui::FontId::proportional(14.0), color);
        }
        if c.id != selected {
            continue;
        }
        let scale = c.rig.scale();
        let f = s.orientation * c.last_drive.wrench.force;
        let gain = session.live.gains.key_force.max(1e-3);
        pr.arrow(painter, s.position, s.position + f / gain * size * 2.5, Stroke::new(3.0, Color32::from_rgb(200, 30, 30)));
        pr.arrow(painter, s.position, s.position + s.linear_velocity * 0.5, Stroke::new(3.0, Color32::from_rgb(20, 20, 20)));
        // The input torque as an arrow along its axis (right-hand rule), full at the key's torque.
        let t = s.orientation * c.last_drive.wrench.torque;
        let t_gain = session.live.gains.key_torque.max(1e-6);
        pr.arrow(painter, s.position, s.position + t / t_gain * size * 2.0, Stroke::new(3.0, Color32::from_rgb(150, 0, 120)));
        let state = c.rig.state();
        for (rail, (rest, color)) in state.linear_rest.iter().zip(AXIS_COLORS).enumerate() {
            if state.rest_mask & (1 << rail) != 0 && !c.rig.params.locks.linear[rail] {
                let rest = *rest * scale;
                cross(painter, pr, rest, size * 0.3, Stroke::new(2.0, color));
                pr.line(painter, rest, s.position, Stroke::new(2.0, color));
            }
        }
        for gimbal in 0..3 {
            if state.rest_mask & (8 << gimbal) != 0 {
                let ahead = state.angular_rest[gimbal] * DVec3::NEG_Z * size * 2.0;
                pr.line(painter, s.position, s.position + ahead, Stroke::new(1.5, AXIS_COLORS[3 + gimbal]));
            }
        }
    }
    let legend = "red: input force · purple: input torque (its axis) · black: velocity · cross: spring rest point X₀; a thin line: where a static gimbal rests (θ₀)";
    let galley = painter.layout(legend.to_owned(), egui::FontId::proportional(13.0), Color32::from_gray(20), pr.rect.width() - 24.0);
    let plate = Rect::from_min_size(pr.rect.left_top() + egui::vec2(8.0, 40.0), galley.size() + egui::vec2(10.0, 6.0));
    painter.rect_filled(plate, 3.0, Color32::from_white_alpha(190));
    painter.galley(plate.min + egui::vec2(5.0, 3.0), galley, Color32::from_gray(20));
}

/// A camera as a small pyramid: apex at the eye, the image rectangle `size` ahead.
fn frustum(painter: &egui::Painter, pr: &Projector, p: DVec3, q: DQuat, size: f64, stroke: Stroke) {
    let h = (f64::from(FOV_Y) * 0.5).tan() * size;
    let w = h * 4.0 / 3.0;
    let corners = [(-w, -h), (w, -h), (w, h), (-w, h)].map(|(x, y)| p + q * DVec3::new(x, y, -size));
    for k in 0..4 {
        pr.line(painter, p, corners[k], stroke);
        pr.line(painter, corners[k], corners[(k + 1) % 4], stroke);
    }
    // The top edge thicker: which way is up.
    pr.line(painter, corners[2], corners[3], Stroke::new(stroke.width * 2.0, stroke.color));
}

fn cross(painter: &egui::Painter, pr: &Projector, at: DVec3, size: f64, stroke: Stroke) {
    for d in [DVec3::X, DVec3::Y, DVec3::Z] {
        pr.line(painter, at - d * size, at + d * size, stroke);
    }
}

/// The mount of the selected camera, bottom left of its pane: three rails (a track with a block
/// that slides by the spring's deflection) and three gimbals (a ring with a tick turned by it),
/// each drawn by its state — free: hollow; static: filled; locked: crossed; braked: doubled — in
/// its own colour, with the input on each axis as a bar, and a legend. Returns where it is drawn.
fn mount_diagram(painter: &egui::Painter, pane: Rect, session: &Session, options: &ViewOptions) -> Option<Rect> {
    if !options.physics {
        return None;
    }
    let c = session.cameras.selected();
    let s = c.rig.state();
    let states = axis_states(&c.rig.params, s.static_mask, c.last_drive.brake);
    // Full size where the pane has room for it in 40 % of its height, else compact (smaller
    // rows, same 12 px text): legible on a projector either way.
    let compact = pane.height() * 0.4 < 196.0;
    let (font_px, row_h, name_w) = if compact { (12.0, 15.0, 84.0) } else { (13.5, 22.0, 100.0) };
    let glyph_x = 8.0 + name_w + 30.0;
    let state_x = glyph_x + 42.0;
    let bar_x = state_x + 92.0;
    // Without the input bars where the pane is too narrow for them.
    let bars = pane.width() - 16.0 >= bar_x + 40.0;
    let legend_rows = if bars { 1.0 } else { 2.0 };
    let (w, h) = (if bars { bar_x + 40.0 } else { state_x + 60.0 }, 30.0 + row_h * 6.0 + 8.0 + 18.0 * legend_rows);
    let r = Rect::from_min_size(Pos2::new(pane.left() + 8.0, pane.bottom() - h - 8.0), egui::vec2(w, h));
    if r.top() < pane.top() + 40.0 || r.right() > pane.right() - 8.0 {
        return None; // too small a pane for it
    }
    painter.rect_filled(r, 6.0, Color32::from_white_alpha(215));
    let font = egui::FontId::proportional(font_px);
    let dark = Color32::from_gray(20);
    let title_y = r.top() + 14.0;
    painter.text(Pos2::new(r.left() + 8.0, title_y), egui::Align2::LEFT_CENTER, ground_title(session), font.clone(), dark);
    if bars {
        painter.text(Pos2::new(r.left() + bar_x, title_y), egui::Align2::CENTER_CENTER, "input", font.clone(), dark);
    }
    let drive = c.last_drive.wrench;
    let gains = &session.live.gains;
    let scale = if compact { 0.75 } else { 1.0 };
    for i in 0..6 {
        let y = r.top() + 30.0 + row_h * (i as f32 + 0.5);
        let color = AXIS_COLORS[i];
        painter.text(Pos2::new(r.left() + 8.0, y), egui::Align2::LEFT_CENTER, AXIS_NAMES[i], font.clone(), color);
        let centre = Pos2::new(r.left() + glyph_x, y);
        if i < 3 {
            // The track and the block, moved by the deflection (±0.5 rig m at the ends).
            painter.line_segment([centre - egui::vec2(24.0, 0.0), centre + egui::vec2(24.0, 0.0)], Stroke::new(2.0, color));
            let dx = (s.linear_deflection[i] / 0.5).clamp(-1.0, 1.0) as f32 * 20.0;
            glyph(painter, Rect::from_center_size(centre + egui::vec2(dx, 0.0), egui::vec2(14.0, 11.0) * scale), states[i], color);
        } else {
            let a = (s.angular_deflection[i - 3].clamp(-1.5, 1.5) as f32) - std::f32::consts::FRAC_PI_2;
            let radius = 9.0 * scale;
            painter.circle_stroke(centre, radius, Stroke::new(2.0, color));
            let tip = centre + egui::vec2(a.cos(), a.sin()) * radius;
            glyph(painter, Rect::from_center_size(tip, egui::vec2(9.0, 9.0) * scale), states[i], color);
        }
        painter.text(Pos2::new(r.left() + state_x, y), egui::Align2::LEFT_CENTER, states[i].label(), font.clone(), dark);
        if !bars {
            continue;
        }
        // The input on this axis, as a bar (full at the keyboard's gain).
        let (value, full) = if i < 3 { (drive.force[i], gains.key_force) } else { (drive.torque[i - 3], gains.key_torque) };
        let frac = (value / full.max(1e-9)).clamp(-1.0, 1.0) as f32;
        let bar_c = Pos2::new(r.left() + bar_x, y);
        painter.line_segment([bar_c - egui::vec2(28.0, 0.0), bar_c + egui::vec2(28.0, 0.0)], Stroke::new(1.0, Color32::from_gray(160)));
        painter.rect_filled(Rect::from_two_pos(bar_c - egui::vec2(0.0, 4.0), bar_c + egui::vec2(frac * 28.0, 4.0)), 1.0, color);
    }
    let mut legend_y = r.bottom() - 13.0 - 18.0 * (legend_rows - 1.0);
    let mut lx = r.left() + 8.0;
    for state in [AxisState::Free, AxisState::Static, AxisState::Locked, AxisState::Braked] {
        let g = painter.layout_no_wrap(state.label().to_owned(), font.clone(), dark);
        let width = g.size().x;
        if lx + 16.0 + width > r.right() {
            lx = r.left() + 8.0;
            legend_y += 18.0;
        }
        glyph(painter, Rect::from_center_size(Pos2::new(lx + 6.0, legend_y), egui::vec2(12.0, 10.0)), state, dark);
        painter.galley(Pos2::new(lx + 16.0, legend_y - g.size().y / 2.0), g, dark);
        lx += 26.0 + width;
    }
    Some(r)
}

/// The diagram's title, with the ground contact (not in the paper): whether the floor holds the
/// selected camera, and whether it stands on it now.
fn ground_title(session: &Session) -> &'static str {
    use physcam_dynamics::DistanceField;
    let c = session.cameras.selected();
    let ground = session.scene().and_then(|sc| sc.ground());
    match (c.rig.params.floor, ground) {
        (false, _) => "the mount · no ground",
        (true, None) => "the mount",
        (true, Some(g)) => {
            let lowest = g / c.rig.scale() + c.rig.params.size.y * 0.5;
            if c.rig.state().position.y <= lowest + 1e-9 { "the mount · on the ground" } else { "the mount" }
        }
    }
}

/// A state's glyph: free hollow, static filled, locked crossed, braked doubled.
fn glyph(painter: &egui::Painter, r: Rect, state: AxisState, color: Color32) {
    match state {
        AxisState::Free => {
            painter.rect_filled(r, 2.0, Color32::WHITE);
            painter.rect_stroke(r, 2.0, Stroke::new(2.0, color), egui::StrokeKind::Inside);
        }
        AxisState::Static => {
            painter.rect_filled(r, 2.0, color);
        }
        AxisState::Locked => {
            painter.rect_filled(r, 2.0, Color32::from_gray(70));
            painter.line_segment([r.left_top(), r.right_bottom()], Stroke::new(2.0, color));
            painter.line_segment([r.right_top(), r.left_bottom()], Stroke::new(2.0, color));
        }
        AxisState::Braked => {
            painter.rect_filled(r, 2.0, Color32::WHITE);
            painter.rect_stroke(r, 2.0, Stroke::new(1.5, color), egui::StrokeKind::Inside);
            painter.rect_stroke(r.shrink(3.0), 1.0, Stroke::new(1.5, color), egui::StrokeKind::Inside);
        }
    }
}
