//! A slider for a value that spans decades (a mass from 0.01 kg to 1e6 kg, a gain, a distance): a
//! rail that shows where the value lies between its bounds, in its logarithm, and a drag that
//! multiplies the value by a fixed factor per pixel wherever the rail was grabbed, so that every
//! decade is as fine to set as the next (egui's slider maps its decades onto the rail's ~200 px, and
//! 10 px of a drag moved the mass ×6). Shift drags ten times finer; the box beside the rail takes a
//! typed value.

use egui::{Sense, Ui, vec2};

/// The factor a pixel of drag multiplies the value by: ×1.48 for 10 px.
pub const PER_PX: f64 = 1.04;
/// With Shift held: ×1.04 for 10 px.
pub const FINE_PER_PX: f64 = 1.004;

/// The value after a drag of `dx` pixels from `value`, in `lo..=max` (`lo`: the smallest positive
/// value shown; a range that reaches 0 goes there from `lo` when dragged below it, and comes back to
/// `lo` when dragged up from it). The plain calculation the widget makes, so it is checked alone.
#[must_use]
pub fn dragged(value: f64, dx: f64, fine: bool, min: f64, lo: f64, max: f64) -> f64 {
    if dx == 0.0 || !dx.is_finite() {
        return value;
    }
    let per_px = if fine { FINE_PER_PX } else { PER_PX };
    let from = if value < lo { lo } else { value };
    let next = from * per_px.powf(dx);
    if value < lo && dx > 0.0 {
        return lo.max(next.min(max)).min(max);
    }
    if next < lo { if min <= 0.0 { 0.0 } else { lo } } else { next.min(max) }
}

/// `v` with four significant digits at most, without trailing zeros (`1`, `0.0257`, `1.2e5`).
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return format!("{v:.3e}").replace(".000e", "e").replace("00e", "e").replace("0e", "e");
    }
    let decimals = (3.0 - magnitude).max(0.0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
}

/// Where `value` lies on the rail, 0..=1, in its logarithm from `lo` to `max`.
fn position(value: f64, lo: f64, max: f64) -> f32 {
    if value <= lo || max <= lo { 0.0 } else { ((value / lo).ln() / (max / lo).ln()).clamp(0.0, 1.0) as f32 }
}

/// The slider: `value` in `min..=max` (`min` may be 0: `smallest_positive` is then the rail's left
/// end), shown with `unit` and labelled `label`. Whether the value changed.
pub fn log_slider(
    ui: &mut Ui,
    value: &mut f64,
    min: f64,
    max: f64,
    smallest_positive: f64,
    unit: &str,
    label: egui::RichText,
) -> egui::Response {
    let lo = if min > 0.0 { min } else { smallest_positive.min(max) };
    let mut changed = false;
    let inner = ui.horizontal(|ui| {
        let size = vec2(ui.spacing().slider_width, ui.spacing().interact_size.y);
        let (rect, rail) = ui.allocate_exact_size(size, Sense::drag());
        if rail.dragged() {
            let fine = ui.input(|i| i.modifiers.shift);
            let next = dragged(*value, f64::from(rail.drag_delta().x), fine, min, lo, max);
            if next != *value {
                *value = next;
                changed = true;
            }
        }
        if ui.is_rect_visible(rect) {
            let visuals = ui.style().interact(&rail);
            let y = rect.center().y;
            let rail_rect = egui::Rect::from_min_max(egui::pos2(rect.left(), y - 2.0), egui::pos2(rect.right(), y + 2.0));
            ui.painter().rect_filled(rail_rect, 2.0, ui.visuals().widgets.inactive.bg_fill);
            let x = egui::lerp(rect.left() + 6.0..=rect.right() - 6.0, position(*value, lo, max));
            ui.painter().circle(egui::pos2(x, y), 6.0, visuals.bg_fill, visuals.fg_stroke);
        }
        let suffix = if unit.is_empty() { String::new() } else { format!(" {unit}") };
        let typed = ui.add(egui::DragValue::new(value).range(min..=max).speed(0.0).custom_formatter(|v, _| significant(v)).suffix(suffix));
        changed |= typed.changed();
        ui.label(label);
        rail.union(typed)
    });
    let mut response = inner.inner;
    if changed {
        response.mark_changed();
    }
    response
}
