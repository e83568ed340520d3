//! Mass and inertia (§3.1): how much the camera resists a push and a twist.

use egui::Ui;
use physcam_dynamics::schema;

use super::widgets::slider;
use super::{Context, Section};

/// The body section.
pub struct Body;

impl Section for Body {
    fn title(&self) -> &'static str {
        "Mass and inertia"
    }
    fn open_by_default(&self) -> bool {
        true
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        cx.session.cameras.edit_params(|p| {
            let mut changed = slider(ui, &schema::MASS, &mut p.mass, "mass");
            ui.label(schema::SIZE.label).on_hover_text(schema::SIZE.hover());
            ui.horizontal(|ui| {
                for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                    changed |= ui
                        .add(
                            egui::DragValue::new(&mut p.size[i])
                                .range(schema::SIZE.min..=schema::SIZE.max)
                                .speed(0.01)
                                .suffix(format!(" {}", schema::SIZE.unit))
                                .prefix(format!("{axis} ")),
                        )
                        .on_hover_text(schema::SIZE.hover())
                        .changed();
                }
            });
            let mut explicit = p.inertia.is_some();
            if ui.checkbox(&mut explicit, "give the inertia directly").on_hover_text(schema::INERTIA.hover()).changed() {
                p.inertia = explicit.then(|| p.principal_inertia());
                changed = true;
            }
            if let Some(i) = p.inertia.as_mut() {
                for (k, axis) in ["xx", "yy", "zz"].iter().enumerate() {
                    changed |= slider(ui, &schema::INERTIA, &mut i[k], &format!("I_{axis}"));
                }
            } else {
                let i = p.principal_inertia();
                ui.label(format!("I = ({:.4}, {:.4}, {:.4}) {}", i.x, i.y, i.z, schema::INERTIA.unit));
            }
            changed
        });
    }
}
