//! The lecture plots: a dock below the views, as tall as the user drags it, that stays when the
//! panel hides. One trace per camera (so the metaphors overlay), one quantity at a time, a 10, 30
//! or 60 s window, pause, a marker where a camera's parameters changed, a minimum scale (so noise
//! stays noise) and the legend above the data, in world units.

use egui::{Color32, RichText, Ui};
use egui_plot::{Line, Plot, PlotPoint, PlotPoints, Text, VLine};
use physcam_core::page::{PagePlot, PagePlotLine};
use physcam_core::{Sample, Session, history::split_at_jumps};

use crate::style::{AXIS_NAMES, camera_color};

/// What the dock plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Speed, m/s.
    Speed,
    /// Velocity along a rail, m/s.
    Velocity,
    /// The input force on a rail, N.
    Force,
    /// The spring's force on a static rail, N.
    Spring,
    /// Viscous friction on a dynamic rail, N.
    Friction,
    /// The spring's deflection from X₀ on a static rail, m.
    Deflection,
    /// Turn rate, °/s.
    TurnRate,
}

impl Quantity {
    const ALL: [Quantity; 7] = [
        Quantity::Speed,
        Quantity::Velocity,
        Quantity::Force,
        Quantity::Spring,
        Quantity::Friction,
        Quantity::Deflection,
        Quantity::TurnRate,
    ];

    fn label(self) -> &'static str {
        match self {
            Quantity::Speed => "speed (m/s)",
            Quantity::Velocity => "velocity (m/s)",
            Quantity::Force => "input force (N)",
            Quantity::Spring => "spring force (N)",
            Quantity::Friction => "friction force (N)",
            Quantity::Deflection => "spring deflection (m)",
            Quantity::TurnRate => "turn rate (°/s)",
        }
    }

    fn hover(self) -> &'static str {
        match self {
            Quantity::Speed => "How fast each camera moves, world metres per second.",
            Quantity::Velocity => "Velocity along one rail of the camera (right, up or back), world m/s.",
            Quantity::Force => "The push of the input on one rail, in newtons as the physics feels it (at the reference scene size).",
            Quantity::Spring => {
                "−(k x + c v) on a static rail (eq. 2): the spring pulling the camera back to where it came to rest. 0 while the rail is free."
            }
            Quantity::Friction => "−k_vd v on a free rail (eq. 3; × the brake factor while braking). 0 while the rail is static.",
            Quantity::Deflection => "How far a static rail is from its rest point X₀, world metres. 0 while the rail is free.",
            Quantity::TurnRate => "How fast each camera turns, degrees per second.",
        }
    }

    fn per_axis(self) -> bool {
        !matches!(self, Quantity::Speed | Quantity::TurnRate)
    }

    /// The smallest half-height the plot shows: below it, values are noise around zero.
    fn min_scale(self) -> f64 {
        match self {
            Quantity::Speed | Quantity::Velocity | Quantity::Deflection => 0.1,
            Quantity::Force | Quantity::Spring | Quantity::Friction => 0.5,
            Quantity::TurnRate => 5.0,
        }
    }

    fn value(self, s: &Sample, axis: usize) -> f64 {
        match self {
            Quantity::Speed => s.speed,
            Quantity::Velocity => s.velocity[axis],
            Quantity::Force => s.force[axis],
            Quantity::Spring => s.spring[axis],
            Quantity::Friction => s.friction[axis],
            Quantity::Deflection => s.deflection[axis],
            Quantity::TurnRate => glam::DVec3::from_array(s.angular_velocity).length().to_degrees(),
        }
    }
}

/// One camera's trace, kept while paused.
#[derive(Clone)]
struct Trace {
    name: String,
    color: Color32,
    samples: Vec<Sample>,
    marks: Vec<(f64, String)>,
}

/// A line to draw: runs of points `[s before now, value]` (a new run where the camera jumped)
/// and the marks in the window.
struct Series {
    name: String,
    color: Color32,
    runs: Vec<Vec<[f64; 2]>>,
    marks: Vec<(f64, String)>,
}

/// The dock's settings and, while paused, what it froze.
pub struct Dock {
    quantity: Quantity,
    axis: usize,
    window: f64,
    paused: Option<(f64, Vec<Trace>)>,
}

impl Default for Dock {
    fn default() -> Self {
        Self { quantity: Quantity::Speed, axis: 2, window: 10.0, paused: None }
    }
}

/// A swatch and a camera's name as one widget, where the row has room for it; false where not.
fn legend_entry(ui: &mut Ui, color: Color32, name: &str) -> bool {
    let text_color = ui.visuals().text_color();
    let galley = ui.painter().layout_no_wrap(name.to_owned(), egui::TextStyle::Body.resolve(ui.style()), text_color);
    let size = egui::vec2(18.0 + 6.0 + galley.size().x, galley.size().y);
    if size.x > ui.available_width() {
        return false;
    }
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let swatch = egui::Rect::from_center_size(egui::pos2(rect.left() + 9.0, rect.center().y), egui::vec2(18.0, 4.0));
    ui.painter().rect_filled(swatch, 1.0, color);
    ui.painter().galley(egui::pos2(rect.left() + 24.0, rect.top()), galley, text_color);
    true
}

impl Dock {
    /// Draws the dock's controls and plot; returns what it drew.
    pub fn ui(&mut self, ui: &mut Ui, session: &Session) -> PagePlot {
        // One row, so that the plot keeps the dock's height: the window in a menu, and the legend
        // (each camera's colour, as on its pane's label) as far as there is room for it.
        // A narrow dock (a pane beside the panel at a large UI scale) drops the heading and shows
        // the pause as an icon, so that no control is cut off.
        let narrow = ui.available_width() < 320.0;
        ui.horizontal(|ui| {
            if !narrow {
                ui.label(RichText::new("Plots").strong());
            }
            egui::ComboBox::from_id_salt("dock quantity").selected_text(self.quantity.label()).show_ui(ui, |ui| {
                for q in Quantity::ALL {
                    ui.selectable_value(&mut self.quantity, q, q.label()).on_hover_text(q.hover());
                }
            });
            if self.quantity.per_axis() {
                for (i, name) in AXIS_NAMES[..3].iter().enumerate() {
                    ui.selectable_value(&mut self.axis, i, *name);
                }
            }
            egui::ComboBox::from_id_salt("dock window").width(0.0).selected_text(format!("{:.0} s", self.window)).show_ui(ui, |ui| {
                for w in [10.0, 30.0, 60.0] {
                    ui.selectable_value(&mut self.window, w, format!("{w:.0} s"));
                }
            });
            let label = match (self.paused.is_some(), narrow) {
                (true, false) => "▶ resume",
                (false, false) => "pause",
                (true, true) => "▶",
                (false, true) => "||",
            };
            if ui.button(label).on_hover_text("Freeze the plot to talk about it; the cameras go on.").clicked() {
                self.paused = match self.paused {
                    Some(_) => None,
                    None => Some(Self::capture(session)),
                };
            }
            // The legend, outside the data: one swatch per camera with its name.
            ui.separator();
            for (i, c) in session.cameras.all().iter().enumerate() {
                if !legend_entry(ui, camera_color(i), &c.name) {
                    break;
                }
            }
        });
        let (q, axis, window) = (self.quantity, self.axis, self.window);
        // Only the window's samples are read each frame (a paused dock holds its copy).
        let (now, traces) = match &self.paused {
            Some((t, traces)) => (
                *t,
                traces
                    .iter()
                    .map(|tr| Self::points(tr.name.clone(), tr.color, tr.samples.iter(), &tr.marks, *t, q, axis, window))
                    .collect::<Vec<_>>(),
            ),
            None => {
                let now = session.cameras.all().iter().filter_map(|c| c.history.iter().last().map(|s| s.t)).fold(0.0, f64::max);
                let traces = session
                    .cameras
                    .all()
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let marks: Vec<(f64, String)> = c.history.markers().cloned().collect();
                        Self::points(c.name.clone(), camera_color(i), c.history.iter(), &marks, now, q, axis, window)
                    })
                    .collect();
                (now, traces)
            }
        };
        let min = q.min_scale();
        let mut plot = Plot::new("lecture plot")
            .allow_scroll(false)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_boxed_zoom(false)
            .default_x_bounds(-window, 0.0)
            .auto_bounds([false, true])
            .include_y(min)
            // The quantity and its unit are in the selector above: no rotated y label to collide
            // with the heading. A tick every fifth of the window at most, labelled where there
            // is room for it (`label_spacing`), so a narrow or zoomed plot still reads its times.
            .custom_x_axes(vec![egui_plot::AxisHints::new_x().label("seconds ago").label_spacing(28.0..=40.0).formatter(move |mark, _| {
                // Only the two coarser steps are labelled; whole seconds without decimals.
                if mark.step_size < window / 10.0 - 1e-9 {
                    return String::new();
                }
                let v = if mark.value.abs() < 1e-9 { 0.0 } else { mark.value };
                if (v - v.round()).abs() < 1e-9 { format!("{v:.0}") } else { format!("{v:.1}") }
            })])
            .x_grid_spacer(egui_plot::uniform_grid_spacer(move |_| [window / 20.0, window / 10.0, window / 5.0]))
            // All the height the dock has: less would shrink the dock a little every frame (its
            // size is what its contents took).
            .height(ui.available_height().max(40.0));
        if q.per_axis() {
            plot = plot.include_y(-min);
        } else {
            plot = plot.include_y(0.0);
        }
        // Marks at one moment (a comparison sets every camera at once) share one line and label.
        let mut marks: Vec<(f64, Vec<String>, Color32)> = Vec::new();
        for tr in &traces {
            for (t, label) in &tr.marks {
                match marks.iter_mut().find(|(u, _, _)| (u - t).abs() < 0.05) {
                    Some((_, labels, color)) => {
                        if !labels.contains(label) {
                            labels.push(label.clone());
                        }
                        *color = Color32::from_gray(90);
                    }
                    None => marks.push((*t, vec![label.clone()], tr.color)),
                }
            }
        }
        let drawn = PagePlot {
            quantity: q.label().to_owned(),
            window,
            lines: traces.iter().map(|tr| PagePlotLine { camera: tr.name.clone(), runs: tr.runs.clone() }).collect(),
        };
        plot.show(ui, |p| {
            for tr in traces {
                // One polyline per run: a jump (a seek, a loop, a reset) is a gap, not a spike.
                for run in tr.runs {
                    p.line(Line::new(tr.name.clone(), PlotPoints::from(run)).color(tr.color).width(2.5));
                }
            }
            for (i, (t, labels, color)) in marks.iter().enumerate() {
                let text = labels.join(" / ");
                p.vline(VLine::new(format!("mark {i}"), t - now).color(color.gamma_multiply(0.8)).width(1.5));
                // Right of its line in the older half of the window, left of it in the newer half,
                // so that a long label runs into the plot rather than off its right edge.
                let (text, anchor) = if t - now < -window / 2.0 {
                    (format!(" {text}"), egui::Align2::LEFT_TOP)
                } else {
                    (format!("{text} "), egui::Align2::RIGHT_TOP)
                };
                p.text(
                    Text::new(format!("mark {i} label"), PlotPoint::new(t - now, min), RichText::new(text).size(13.0))
                        .color(*color)
                        .anchor(anchor),
                );
            }
        });
        drawn
    }

    /// One camera's line over the window ending at `now` (x: seconds before it) and its marks there.
    #[allow(clippy::too_many_arguments)]
    fn points<'a>(
        name: String,
        color: Color32,
        samples: impl Iterator<Item = &'a Sample>,
        marks: &[(f64, String)],
        now: f64,
        q: Quantity,
        axis: usize,
        window: f64,
    ) -> Series {
        Series {
            name,
            color,
            runs: split_at_jumps(samples.filter(|s| s.t >= now - window && s.t <= now).copied())
                .into_iter()
                .map(|run| run.iter().map(|s| [s.t - now, q.value(s, axis)]).collect())
                .collect(),
            marks: marks.iter().filter(|(t, _)| *t >= now - window && *t <= now).cloned().collect(),
        }
    }

    fn capture(session: &Session) -> (f64, Vec<Trace>) {
        let traces: Vec<Trace> = session
            .cameras
            .all()
            .iter()
            .enumerate()
            .map(|(i, c)| Trace {
                name: c.name.clone(),
                color: camera_color(i),
                samples: c.history.iter().copied().collect(),
                marks: c.history.markers().cloned().collect(),
            })
            .collect();
        let now = traces.iter().filter_map(|t| t.samples.last().map(|s| s.t)).fold(0.0, f64::max);
        (now, traces)
    }
}
