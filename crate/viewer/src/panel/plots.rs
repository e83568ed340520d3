//! Live plots of the selected camera's input and motion over the last 10 s, per axis (the dock
//! below the views compares cameras; this shows one camera's every axis).

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, Plot, PlotPoints};
use physcam_core::Sample;

use super::{Context, Section};
use crate::style::{AXIS_COLORS, AXIS_NAMES};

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
        "Plots of the selected camera (last 10 s)"
    }
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) {
        let history = &cx.session.cameras.selected().history;
        let now = history.iter().last().map_or(0.0, |s| s.t);
        let recent: Vec<&Sample> = history.iter().filter(|s| s.t >= now - 10.0).collect();
        let series = |f: &dyn Fn(&Sample) -> f64| -> PlotPoints<'static> { recent.iter().map(|s| [s.t - now, f(s)]).collect() };
        let by_axis = |offset: usize, f: fn(&Sample, usize) -> f64| -> Lines {
            (0..3).map(|i| (AXIS_NAMES[offset + i].to_owned(), series(&|s| f(s, i)), AXIS_COLORS[offset + i])).collect()
        };
        plot(ui, "input force (N)", by_axis(0, |s, i| s.force[i]));
        plot(ui, "input torque (N·m)", by_axis(3, |s, i| s.torque[i]));
        plot(ui, "velocity along each rail (m/s)", by_axis(0, |s, i| s.velocity[i]));
        plot(ui, "turn rate about each gimbal (rad/s)", by_axis(3, |s, i| s.angular_velocity[i]));
        let names = AXIS_NAMES;
        let state_lines = (0..6)
            .map(|bit| {
                let pts: PlotPoints<'static> = recent
                    .iter()
                    .map(|s| [s.t - now, f64::from(bit as u8) * 1.5 + if s.static_mask & (1 << bit) != 0 { 1.0 } else { 0.0 }])
                    .collect();
                (names[bit].to_owned(), pts, AXIS_COLORS[bit])
            })
            .collect();
        plot(ui, "static (high) / dynamic (low) per axis", state_lines);
    }
}
