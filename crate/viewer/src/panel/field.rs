//! The viscosity field (§4): friction that rises near scene objects.

use egui::Ui;
use physcam_dynamics::schema;

use super::widgets::{flag, slider};
use super::{Context, Section};

/// The viscosity field section.
pub struct Field;

impl Section for Field {
    fn title(&self) -> &'static str {
        "Viscosity field"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let id = cx.session.cameras.selected().id;
        let weight = cx.session.field_weight(id);
        cx.session.cameras.edit_params(|p| {
            let f = &mut p.field;
            let mut changed = flag(ui, &schema::FIELD_ENABLED, &mut f.enabled);
            let near = slider(ui, &schema::FIELD_NEAR, &mut f.near, schema::FIELD_NEAR.label);
            let far = slider(ui, &schema::FIELD_FAR, &mut f.far, schema::FIELD_FAR.label);
            // The document's rule (far exceeds near): the end being dragged pushes the other.
            if near {
                *f = f.ordered_from_near();
            } else if far {
                *f = f.ordered_from_far();
            }
            changed |= near || far;
            changed |= slider(ui, &schema::FIELD_LINEAR, &mut f.linear, schema::FIELD_LINEAR.label);
            changed |= slider(ui, &schema::FIELD_ANGULAR, &mut f.angular, schema::FIELD_ANGULAR.label);
            ui.checkbox(&mut cx.view.field_tint, "tint surfaces within reach of the field");
            ui.label(format!("field now: {:.0} % of the extra friction", weight * 100.0));
            ui.label(
                egui::RichText::new("Distances are at the reference scene size (20 m); the viewer scales them with the scene.").small(),
            );
            changed
        });
    }
}
