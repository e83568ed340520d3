//! The mount's friction and springs (§3.2–3.4): the three rails or the three gimbals.

use egui::Ui;
use physcam_dynamics::schema::{self, Key};

use super::widgets::triple;
use super::{Context, Section};

/// The rails' or the gimbals' section.
pub struct Friction {
    title: &'static str,
    rotational: bool,
    axes: [&'static str; 3],
    keys: [&'static Key; 5],
}

impl Friction {
    /// Translation along the rails.
    pub const RAILS: Self = Self {
        title: "Translation (rails: right, up, back)",
        rotational: false,
        axes: ["right (x)", "up (y)", "back (z)"],
        keys: [
            &schema::LINEAR_VISCOUS,
            &schema::LINEAR_STATIC_FORCE,
            &schema::LINEAR_STATIC_SPEED,
            &schema::LINEAR_SPRING,
            &schema::LINEAR_DAMPING,
        ],
    };
    /// Rotation about the gimbals.
    pub const GIMBALS: Self = Self {
        title: "Rotation (gimbals: pitch, yaw, roll)",
        rotational: true,
        axes: ["pitch (x)", "yaw (y)", "roll (z)"],
        keys: [
            &schema::ANGULAR_VISCOUS,
            &schema::ANGULAR_STATIC_TORQUE,
            &schema::ANGULAR_STATIC_SPEED,
            &schema::ANGULAR_SPRING,
            &schema::ANGULAR_DAMPING,
        ],
    };
}

impl Section for Friction {
    fn title(&self) -> &'static str {
        self.title
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        cx.session.cameras.edit_params(|p| {
            let f = if self.rotational { &mut p.angular } else { &mut p.linear };
            let mut changed = false;
            let [viscous, threshold, speed, spring, damping] = self.keys;
            egui::Grid::new(self.title).num_columns(2).show(ui, |ui| {
                changed |= triple(ui, viscous, &mut f.viscous, self.axes);
                changed |= triple(ui, threshold, &mut f.static_threshold, self.axes);
                changed |= triple(ui, speed, &mut f.static_speed, self.axes);
                changed |= triple(ui, spring, &mut f.spring, self.axes);
                changed |= triple(ui, damping, &mut f.damping, self.axes);
            });
            changed
        });
    }
}
