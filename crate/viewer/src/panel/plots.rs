//! Live plots of the selected camera's input and motion over the last 10 s.

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use physcam_core::Sample;

use super::{Context, Section};

const AXES: [&str; 3] = ["x", "y", "z"];
const COLORS: [Color32; 3] = [Color32::from_rgb(230, 80, 80), Color32::from_rgb(80, 190, 80), Color32::from_rgb(80, 120, 240)];

/// The plots section.
pub struct Plots;

type Lines = Vec<(String, PlotPoints<'static>, Color32)>;

fn plot(ui: &mut Ui, id: &str, lines: Lines) {
    ui.label(id);
    Plot::new(id).height(110.0).legend(Legend::default()).allow_scroll(false).allow_drag(false).show(ui, |p| {
        for (name, pts, c) in lines {
            p.line(Line::new(name, pts).color(c));
        }
    });
}

impl Section for Plots {
    fn title(&self) -> &'static str {
        "Plots (last 10 s)"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let history = &cx.session.selected().history;
        let series = |f: &dyn Fn(&Sample) -> f64| -> PlotPoints<'static> { history.iter().map(|s| [s.t, f(s)]).collect() };
        let by_axis = |name: &str, f: fn(&Sample, usize) -> f64| -> Lines {
            (0..3).map(|i| (format!("{name} {}", AXES[i]), series(&|s| f(s, i)), COLORS[i])).collect()
        };
        plot(ui, "input force (N)", by_axis("F", |s, i| s.force[i]));
        plot(ui, "input torque (N·m)", by_axis("T", |s, i| s.torque[i]));
        plot(ui, "velocity, body frame (rig m/s)", by_axis("v", |s, i| s.velocity[i]));
        plot(ui, "angular velocity (rad/s)", by_axis("ω", |s, i| s.angular_velocity[i]));
        let names = ["rail right", "rail up", "rail back", "gimbal pitch", "gimbal yaw", "gimbal roll"];
        let state_lines = (0..6)
            .map(|bit| {
                let pts: PlotPoints<'static> = history
                    .iter()
                    .map(|s| [s.t, f64::from(bit as u8) * 1.5 + if s.static_mask & (1 << bit) != 0 { 1.0 } else { 0.0 }])
                    .collect();
                (names[bit].to_owned(), pts, COLORS[bit % 3])
            })
            .collect();
        plot(ui, "static (high) / dynamic (low) per axis", state_lines);
    }
}
