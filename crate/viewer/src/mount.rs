//! The selected camera's mount over its view: three rails (a track with a block that slides by the
//! spring's deflection) and three gimbals (a ring with a tick turned by it), each drawn by its
//! state — free: hollow; static: filled; locked: crossed; braked: doubled — in its own colour, with
//! the input on each axis as a bar, and a legend. Where the pane has no room for that within a
//! quarter of its area (a projector's small panes, a large UI scale), a strip of the six states
//! (hover it for the whole diagram).

use egui::{Color32, Pos2, Rect, Stroke};
use physcam_core::Session;

use crate::panel::ViewOptions;
use crate::style::{AXIS_COLORS, AXIS_NAMES, AxisState, axis_states};

/// The most of its pane an overlay may cover.
pub const MAX_SHARE: f32 = 0.25;

/// Short axis names for the strip.
const SHORT: [&str; 6] = ["x", "y", "z", "pitch", "yaw", "roll"];

#[derive(Clone, Copy, PartialEq)]
enum Size {
    Full,
    Compact,
}

/// Draws the diagram bottom left of `pane`, below `top` (what is drawn above it: the label, the
/// HUD). Returns where it is drawn.
pub fn diagram(painter: &egui::Painter, pane: Rect, top: f32, session: &Session, options: &ViewOptions) -> Option<Rect> {
    if !options.physics {
        return None;
    }
    let fits = |w: f32, h: f32| w <= pane.width() - 16.0 && h <= pane.bottom() - 8.0 - (top + 8.0) && w * h <= MAX_SHARE * pane.area();
    for size in [Size::Full, Size::Compact] {
        let (w, h, bars) = full_size(pane, size);
        if fits(w, h) {
            return Some(full(painter, pane, session, size, w, h, bars));
        }
    }
    let (rows, w, h) = [6, 3, 2].into_iter().map(|per_row| strip_size(painter, per_row)).find(|(_, w, h)| fits(*w, *h))?;
    let r = Rect::from_min_size(Pos2::new(pane.left() + 8.0, pane.bottom() - h - 8.0), egui::vec2(w, h));
    // Hovered, the whole diagram shows (over the view, for as long as the pointer rests there).
    if painter.ctx().pointer_hover_pos().is_some_and(|p| r.contains(p)) {
        let (fw, fh, bars) = full_size(pane, Size::Compact);
        if fw <= pane.width() - 16.0 && fh <= pane.height() - 16.0 {
            full(painter, pane, session, Size::Compact, fw, fh, bars);
            return Some(r);
        }
    }
    strip(painter, r, &rows, session);
    Some(r)
}

/// The full diagram's width, height and whether it has the input bars.
fn full_size(pane: Rect, size: Size) -> (f32, f32, bool) {
    let (row_h, name_w) = if size == Size::Compact { (15.0, 84.0) } else { (22.0, 100.0) };
    let state_x = 8.0 + name_w + 30.0 + 42.0;
    let bar_x = state_x + 92.0;
    // Without the input bars where the pane is too narrow for them.
    let bars = pane.width() - 16.0 >= bar_x + 40.0;
    let legend_rows = if bars { 1.0 } else { 2.0 };
    (if bars { bar_x + 40.0 } else { state_x + 60.0 }, 30.0 + row_h * 6.0 + 8.0 + 18.0 * legend_rows, bars)
}

/// The strip's rows (axis indices) and size with at most `per_row` axes a row.
fn strip_size(painter: &egui::Painter, per_row: usize) -> (Vec<Vec<usize>>, f32, f32) {
    let font = egui::FontId::proportional(12.0);
    let cell = |i: usize| 16.0 + painter.layout_no_wrap(SHORT[i].to_owned(), font.clone(), Color32::BLACK).size().x + 8.0;
    let rows: Vec<Vec<usize>> = (0..6).collect::<Vec<_>>().chunks(per_row).map(<[usize]>::to_vec).collect();
    let title = painter.layout_no_wrap("mount".to_owned(), font.clone(), Color32::BLACK).size().x + 12.0;
    let w = rows.iter().map(|r| r.iter().map(|&i| cell(i)).sum::<f32>()).fold(0.0, f32::max) + title + 8.0;
    (rows.clone(), w, 8.0 + 18.0 * rows.len() as f32)
}

/// The strip: "mount", then each axis's state glyph in its colour and its short name.
fn strip(painter: &egui::Painter, r: Rect, rows: &[Vec<usize>], session: &Session) {
    let c = session.cameras.selected();
    let states = axis_states(&c.rig.params, c.rig.state().static_mask, c.last_drive.brake);
    let font = egui::FontId::proportional(12.0);
    let dark = Color32::from_gray(20);
    painter.rect_filled(r, 5.0, Color32::from_white_alpha(215));
    let title = painter.layout_no_wrap("mount".to_owned(), font.clone(), dark);
    let x0 = r.left() + 8.0 + title.size().x + 8.0;
    painter.galley(Pos2::new(r.left() + 6.0, r.top() + 4.0 + 9.0 - title.size().y / 2.0), title, dark);
    for (k, row) in rows.iter().enumerate() {
        let y = r.top() + 4.0 + 18.0 * k as f32 + 9.0;
        let mut x = x0;
        for &i in row {
            glyph(painter, Rect::from_center_size(Pos2::new(x + 6.0, y), egui::vec2(12.0, 10.0)), states[i], AXIS_COLORS[i]);
            let g = painter.layout_no_wrap(SHORT[i].to_owned(), font.clone(), AXIS_COLORS[i]);
            let gw = g.size().x;
            painter.galley(Pos2::new(x + 16.0, y - g.size().y / 2.0), g, AXIS_COLORS[i]);
            x += 16.0 + gw + 8.0;
        }
    }
}

/// The whole diagram, `w` × `h`, bottom left of `pane`.
fn full(painter: &egui::Painter, pane: Rect, session: &Session, size: Size, w: f32, h: f32, bars: bool) -> Rect {
    let c = session.cameras.selected();
    let s = c.rig.state();
    let states = axis_states(&c.rig.params, s.static_mask, c.last_drive.brake);
    let compact = size == Size::Compact;
    let (font_px, row_h, name_w) = if compact { (12.0, 15.0, 84.0) } else { (13.5, 22.0, 100.0) };
    let glyph_x = 8.0 + name_w + 30.0;
    let state_x = glyph_x + 42.0;
    let bar_x = state_x + 92.0;
    let legend_rows = if bars { 1.0 } else { 2.0 };
    let r = Rect::from_min_size(Pos2::new(pane.left() + 8.0, pane.bottom() - h - 8.0), egui::vec2(w, h));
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
    r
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
