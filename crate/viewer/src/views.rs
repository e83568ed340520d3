//! The camera views side by side and the overview: each pane renders one camera (or the overview)
//! and draws its label; the selected camera's pane shows its physics (the mount diagram and the
//! input bars); the overview draws every camera as a frustum with its trail, and the selected
//! camera's force, velocity and rest pose.

use egui::{Color32, Pos2, Rect, Stroke, Ui};
use glam::{DQuat, DVec3, Mat4, Vec4};
use physcam_core::page::PanePlace;
use physcam_core::{CameraId, FOV_Y, Session, grid};

use crate::overlay::{self, FrameInfo};
use crate::panel::ViewOptions;
use crate::render::{self, View};
use crate::style::{AXIS_COLORS, camera_color};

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

/// What [`show`] reports: the camera whose pane was clicked, the selected camera's pane and every
/// pane's place with its overlays.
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

/// Draws every pane into `rect`; with `hud` `None`, the scenes and frames only (the first frame:
/// text laid out for the first time is slow in wasm, and the scene should not wait for it). Each
/// overlay keeps to a quarter of its pane and off the others ([`crate::mount::MAX_SHARE`]).
pub fn show(
    ui: &Ui,
    rect: Rect,
    response: &egui::Response,
    session: &Session,
    options: &ViewOptions,
    gpu_ready: bool,
    hud: Option<&FrameInfo<'_>>,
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
    let place = |shows: &str, r: Rect| PanePlace { shows: shows.to_owned(), rect: css(r), ..PanePlace::default() };
    let painter = ui.painter();
    let inset_of = |r: Rect| if r.left() - rect.left() < 2.0 && r.top() - rect.top() < 2.0 { options.label_inset } else { 0.0 };
    for (i, c) in cameras.iter().enumerate() {
        let r = to_rect(i);
        let mut placed = place(&c.name, r);
        let world = c.rig.display_world();
        let field = &c.rig.params.field;
        let scale = c.rig.scale();
        let f = [(field.near * scale) as f32, (field.far * scale) as f32, if field.enabled { 1.0 } else { 0.0 }];
        let view = view_of(session, world.position, world.orientation, r, options, f);
        paint_scene(painter, r, view, i, gpu_ready);
        if c.id == selected {
            selected_rect = r;
        }
        if let Some(info) = hud {
            let clipped = painter.with_clip_rect(r);
            let label_rect = pane_label(&clipped, r, c, i, c.id == selected && n > 1, inset_of(r));
            placed.label = Some(css(label_rect));
            let shown = if c.id == selected {
                let hud = overlay::hud(&clipped, r, label_rect, session, info);
                mount = crate::mount::diagram(&clipped, r, hud.bottom().max(label_rect.bottom()), session, options);
                placed.mount = mount.map(css);
                hud
            } else {
                clipped.text(
                    r.left_bottom() + egui::vec2(8.0, -8.0),
                    egui::Align2::LEFT_BOTTOM,
                    format!("{:.2} m/s", c.rig.state_world().speed()),
                    egui::FontId::monospace(14.0),
                    Color32::from_gray(20),
                )
            };
            placed.hud = Some(css(shown));
        }
        places.push(placed);
        if response.clicked() && response.interact_pointer_pos().is_some_and(|p| r.contains(p)) {
            clicked = Some(c.id);
        }
    }
    if let Some((eye, orientation)) = overview {
        let i = cameras.len();
        let r = to_rect(i);
        let mut placed = place("overview", r);
        let view = view_of(session, eye, orientation, r, options, [0.0, 1.0, 0.0]);
        paint_scene(painter, r, view, i, gpu_ready);
        if hud.is_some() {
            let projector = Projector { view_proj: view.view_proj(), rect: r };
            let clipped = painter.with_clip_rect(r);
            let kind = session.viewpoints.overview.label();
            let label_rect = label(&clipped, r, &format!("overview · {kind}"), Color32::from_gray(30), false, inset_of(r));
            let legend = overview_legend(&clipped, r, label_rect.bottom() + 6.0);
            let mut keep_clear = vec![label_rect];
            keep_clear.extend(legend);
            placed.names = overview_overlay(&clipped, &projector, session, eye, &keep_clear).into_iter().map(css).collect();
            placed.label = Some(css(label_rect));
            placed.legend = legend.map(css);
        }
        places.push(placed);
    }
    Shown { clicked, selected: selected_rect, panes: places, mount }
}

/// A camera's pane label: its name, and its preset where that differs.
fn pane_label(painter: &egui::Painter, r: Rect, c: &physcam_core::Camera, slot: usize, framed: bool, inset: f32) -> Rect {
    let preset = c.preset.unwrap_or("custom");
    let same = c.name.replace(' ', "-") == preset;
    let text = if same { c.name.clone() } else { format!("{} · {preset}", c.name) };
    label(painter, r, &text, camera_color(slot), framed, inset)
}

fn paint_scene(painter: &egui::Painter, r: Rect, view: View, slot: usize, gpu_ready: bool) {
    if gpu_ready {
        painter.add(render::paint_callback(r, view, slot));
    } else {
        painter.rect_filled(r, 0.0, Color32::from_rgb(40, 44, 52));
    }
}

/// A pane's label, top left, on a light plate, shortened with "…" to fit the pane; the selected
/// pane also gets a frame. Returns the plate.
fn label(painter: &egui::Painter, r: Rect, text: &str, color: Color32, framed: bool, inset: f32) -> Rect {
    if framed {
        painter.rect_stroke(r.shrink(1.5), 0.0, Stroke::new(3.0, color), egui::StrokeKind::Inside);
    }
    let font = egui::FontId::proportional(if r.width() < 360.0 { 14.0 } else { 16.0 });
    let galley = fitted(painter, text, font, Color32::from_gray(15), r.width() - 16.0 - inset - 26.0);
    let plate = Rect::from_min_size(r.left_top() + egui::vec2(8.0 + inset, 8.0), galley.size() + egui::vec2(26.0, 8.0));
    painter.rect_filled(plate, 4.0, Color32::from_white_alpha(215));
    painter.circle_filled(plate.left_center() + egui::vec2(10.0, 0.0), 5.0, color);
    painter.galley(plate.min + egui::vec2(20.0, 4.0), galley, Color32::from_gray(15));
    plate
}

/// `text` on one line, shortened with "…" until it is at most `room` wide.
fn fitted(painter: &egui::Painter, text: &str, font: egui::FontId, color: Color32, room: f32) -> std::sync::Arc<egui::Galley> {
    let mut shown = text.to_owned();
    let mut galley = painter.layout_no_wrap(shown.clone(), font.clone(), color);
    while galley.size().x > room && shown.chars().count() > 1 {
        let mut chars: Vec<char> = shown.trim_end_matches('…').chars().collect();
        chars.pop();
        shown = format!("{}…", chars.into_iter().collect::<String>().trim_end());
        galley = painter.layout_no_wrap(shown.clone(), font.clone(), color);
    }
    galley
}

/// The overview's legend under its label at `top`: a swatch and a word for each thing drawn, in
/// as many rows as the pane's width needs; none where that would cover more than a quarter of it.
fn overview_legend(painter: &egui::Painter, r: Rect, top: f32) -> Option<Rect> {
    let entries = [
        (Color32::from_rgb(200, 30, 30), "force"),
        (Color32::from_rgb(150, 0, 120), "torque axis"),
        (Color32::from_rgb(20, 20, 20), "velocity"),
        (AXIS_COLORS[2], "rest X₀, θ₀"),
    ];
    let font = egui::FontId::proportional(12.0);
    let dark = Color32::from_gray(20);
    let galleys: Vec<_> = entries.iter().map(|(_, t)| painter.layout_no_wrap((*t).to_owned(), font.clone(), dark)).collect();
    let width = r.width() - 16.0;
    // Rows: entries flowed left to right, each a swatch (16) and its word.
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut x = 0.0;
    for (i, g) in galleys.iter().enumerate() {
        let w = 20.0 + g.size().x + 10.0;
        if x + w > width - 10.0 && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(Vec::new());
            x = 0.0;
        }
        rows.last_mut().unwrap_or_else(|| unreachable!()).push(i);
        x += w;
    }
    let row_h = 16.0;
    let w = rows.iter().map(|row| row.iter().map(|&i| 30.0 + galleys[i].size().x).sum::<f32>()).fold(0.0, f32::max) + 6.0;
    let plate = Rect::from_min_size(Pos2::new(r.left() + 8.0, top), egui::vec2(w.min(width), 6.0 + row_h * rows.len() as f32));
    if plate.area() > crate::mount::MAX_SHARE * r.area() || plate.bottom() > r.bottom() - 8.0 {
        return None;
    }
    painter.rect_filled(plate, 3.0, Color32::from_white_alpha(190));
    for (k, row) in rows.iter().enumerate() {
        let y = plate.top() + 3.0 + row_h * (k as f32 + 0.5);
        let mut x = plate.left() + 5.0;
        for &i in row {
            painter.line_segment([Pos2::new(x, y), Pos2::new(x + 14.0, y)], Stroke::new(3.0, entries[i].0));
            painter.galley(Pos2::new(x + 20.0, y - galleys[i].size().y / 2.0), galleys[i].clone(), dark);
            x += 30.0 + galleys[i].size().x;
        }
    }
    Some(plate)
}

/// Every camera's trail (fading with age) and frustum with its name (names moved apart where
/// they would overlap each other or `keep_clear`); the selected camera's input force, velocity
/// and spring rest pose X₀ (a cross joined to the camera by its rail's colour). Returns where the
/// names are.
fn overview_overlay(painter: &egui::Painter, pr: &Projector, session: &Session, eye: DVec3, keep_clear: &[Rect]) -> Vec<Rect> {
    let selected = session.cameras.selected().id;
    let now = session.cameras.all().iter().filter_map(|c| c.trail.iter().last().map(|(t, _)| t)).fold(0.0, f64::max);
    let mut names: Vec<Rect> = Vec::new();
    for (i, c) in session.cameras.all().iter().enumerate() {
        let color = camera_color(i);
        let window = c.trail.window().max(1.0);
        // A jump (a seek, a loop, a reset) starts a new run: no line across it.
        for run in c.trail.runs() {
            for w in run.windows(2) {
                let age = ((now - w[1].0) / window).clamp(0.0, 1.0) as f32;
                pr.line(painter, w[0].1, w[1].1, Stroke::new(2.5, color.gamma_multiply(1.0 - 0.8 * age)));
            }
        }
        let s = c.rig.display_world();
        let size = (s.position.distance(eye) * 0.06).max(1e-3);
        frustum(painter, pr, s.position, s.orientation, size, Stroke::new(if c.id == selected { 3.0 } else { 2.0 }, color));
        if let Some(p) = pr.point(s.position)
            && let Some(tag) = name_tag(painter, p, &c.name, color, &names, keep_clear, pr.rect)
        {
            names.push(tag);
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
    // The lecturer's flying students: each a named frustum with its trail, in one colour apart
    // from the cameras'.
    let class = Color32::from_rgb(120, 60, 170);
    for student in session.room.iter().flat_map(|r| r.class.values()) {
        for run in student.trail.runs() {
            for w in run.windows(2) {
                pr.line(painter, w[0].1, w[1].1, Stroke::new(1.5, class.gamma_multiply(0.6)));
            }
        }
        for (k, c) in student.cameras.iter().enumerate() {
            let position = DVec3::from_array(c.position);
            let [w, x, y, z] = c.orientation;
            let size = (position.distance(eye) * 0.05).max(1e-3);
            frustum(painter, pr, position, DQuat::from_xyzw(x, y, z, w).normalize(), size, Stroke::new(2.0, class));
            if k == 0
                && let Some(p) = pr.point(position)
                && let Some(tag) = name_tag(painter, p, &student.name, class, &names, keep_clear, pr.rect)
            {
                names.push(tag);
            }
        }
    }
    names
}

/// A camera's name beside its frustum at `p`, moved up (then down) in steps of its height until
/// it overlaps none of `taken` and `keep_clear` and stays in `pane`. Returns where it is.
fn name_tag(painter: &egui::Painter, p: Pos2, name: &str, color: Color32, taken: &[Rect], keep_clear: &[Rect], pane: Rect) -> Option<Rect> {
    let galley = fitted(painter, name, egui::FontId::proportional(14.0), color, pane.width() - 12.0);
    let size = galley.size() + egui::vec2(6.0, 2.0);
    let right = Rect::from_min_size(p + egui::vec2(8.0, -8.0 - size.y), size);
    let left = right.translate(egui::vec2(-16.0 - size.x, 0.0));
    let free = |r: &Rect| pane.shrink(2.0).contains_rect(*r) && !taken.iter().chain(keep_clear).any(|t| t.intersects(*r));
    // Right of the frustum, else left of it, each at the frustum's height and then further up
    // and down a line at a time; in a pane too small for that, anywhere along its edges; in one
    // too small for any free place, no name (the camera's colour is its pane's label's).
    let line = size.y + 2.0;
    let near = (0..40).flat_map(|k: i32| {
        let dy = ((k + 1) / 2 * if k % 2 == 1 { -1 } else { 1 }) as f32 * line;
        [right.translate(egui::vec2(0.0, dy)), left.translate(egui::vec2(0.0, dy))]
    });
    let rows = ((pane.height() / line) as i32).max(1);
    let edges = (0..rows).flat_map(|k| {
        let y = pane.top() + 2.0 + k as f32 * line;
        [Rect::from_min_size(egui::pos2(pane.left() + 4.0, y), size), Rect::from_min_size(egui::pos2(pane.right() - 4.0 - size.x, y), size)]
    });
    let at = near.chain(edges).find(|r| free(r))?;
    painter.rect_filled(at, 2.0, Color32::from_white_alpha(150));
    painter.galley(at.min + egui::vec2(3.0, 1.0), galley, color);
    Some(at)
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
