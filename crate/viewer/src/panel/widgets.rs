//! Controls built from the parameter schema: the range, scale, unit and hover text of every slider
//! come from `physcam_dynamics::schema`, as document validation does.

use egui::Ui;
use glam::DVec3;
use physcam_dynamics::schema::Key;

/// Smallest positive value a logarithmic slider that reaches 0 shows before 0.
const SMALLEST_POSITIVE: f64 = 1e-3;

const HIGHLIGHT: &str = "physcam highlighted keys";

/// Marks the parameter keys a lesson step points at, for this frame's controls.
pub fn set_highlight(ctx: &egui::Context, keys: &[String]) {
    ctx.data_mut(|d| d.insert_temp(egui::Id::unique(HIGHLIGHT), std::sync::Arc::new(keys.to_vec())));
}

/// `key`'s label, marked when the lesson step highlights it.
fn key_label(ui: &Ui, key: &Key, text: &str) -> egui::RichText {
    let marked = ui
        .data(|d| d.get_temp::<std::sync::Arc<Vec<String>>>(egui::Id::unique(HIGHLIGHT)))
        .is_some_and(|keys| keys.iter().any(|k| k == key.path));
    let t = egui::RichText::new(text);
    if marked { t.background_color(egui::Color32::from_rgb(255, 225, 110)).color(egui::Color32::BLACK).strong() } else { t }
}

/// A slider for one number of the document: `key`'s range, scale, unit and meaning.
pub fn slider(ui: &mut Ui, key: &Key, value: &mut f64, text: &str) -> bool {
    if key.log {
        // Eight decades on a rail: a drag multiplies (see `log_slider`), as fine in each decade.
        let label = if text.is_empty() { egui::RichText::new("") } else { key_label(ui, key, text) };
        return super::log_slider::log_slider(ui, value, key.min, key.max, SMALLEST_POSITIVE, key.unit, label)
            .on_hover_text(key.hover())
            .changed();
    }
    let mut s = egui::Slider::new(value, key.min..=key.max).max_decimals(4);
    if !key.unit.is_empty() {
        s = s.suffix(format!(" {}", key.unit));
    }
    if !text.is_empty() {
        s = s.text(key_label(ui, key, text));
    }
    ui.add(s).on_hover_text(key.hover()).changed()
}

/// One labelled row per axis for a `[x, y, z]` key, in a two-column grid.
pub fn triple(ui: &mut Ui, key: &Key, v: &mut DVec3, axes: [&str; 3]) -> bool {
    let mut changed = false;
    ui.label(key_label(ui, key, key.label)).on_hover_text(key.hover());
    ui.end_row();
    for (i, axis) in axes.iter().enumerate() {
        ui.label(format!("  {axis}"));
        changed |= slider(ui, key, &mut v[i], "");
        ui.end_row();
    }
    changed
}

/// A checkbox for a flag of the document.
pub fn flag(ui: &mut Ui, key: &Key, value: &mut bool) -> bool {
    let label = key_label(ui, key, key.label);
    ui.checkbox(value, label).on_hover_text(key.hover()).changed()
}

/// Checkboxes for a `[bool; 3]` key, named `names`.
pub fn flags(ui: &mut Ui, key: &Key, value: &mut [bool; 3], names: [&str; 3]) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(key_label(ui, key, key.label)).on_hover_text(key.hover());
        for (i, n) in names.iter().enumerate() {
            changed |= ui.checkbox(&mut value[i], *n).changed();
        }
    });
    changed
}
