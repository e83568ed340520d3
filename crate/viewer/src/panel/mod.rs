//! The side panel: one section per concern, each its own type in its own file (the way
//! egui_demo_lib gives each demo a struct), drawing from and editing the [`Session`].

mod body;
mod cameras;
mod field;
mod friction;
mod gains;
mod integrator;
mod lessons;
mod locks;
mod log_slider;
pub mod motion;
mod plots;
mod presets;
mod room;
mod scene;
mod sharing;
mod spacemouse;
mod takes;
mod viewpoints;
mod views;
mod widgets;

use egui::{RichText, Ui};
use physcam_core::Session;

use crate::platform::Platform;
pub use takes::TakeLibrary;
pub use widgets::set_highlight;

/// View settings the panel changes and the renderer reads.
#[derive(Clone, Copy, Debug)]
pub struct ViewOptions {
    /// Tint surfaces within reach of the viscosity field.
    pub field_tint: bool,
    /// Draw the selected camera's mount diagram and input bars over its view.
    pub physics: bool,
    /// Show the plot dock below the views.
    pub dock: bool,
    /// The UI's zoom, 1..=2.5.
    pub ui_scale: f32,
    /// Presenter mode was asked for (the app applies it and clears this).
    pub presenter: bool,
    /// Room kept left of the top-left pane's label (for the panel's button), points.
    pub label_inset: f32,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self { field_tint: true, physics: true, dock: true, ui_scale: 1.0, presenter: false, label_inset: 0.0 }
    }
}

/// What a section works on.
pub struct Context<'a> {
    /// The session it shows and edits.
    pub session: &'a mut Session,
    /// The browser's services (file pickers, clipboard, downloads, WebHID).
    pub platform: &'a dyn Platform,
    /// The view settings.
    pub view: &'a mut ViewOptions,
    /// The takes kept in the browser.
    pub takes: &'a mut TakeLibrary,
}

/// One collapsible section of the panel.
pub trait Section {
    /// The header.
    fn title(&self) -> &'static str;
    /// Whether it starts open.
    fn open_by_default(&self) -> bool {
        false
    }
    /// Draws the section's contents.
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>);
}

/// The panel: its sections, in order.
pub struct Panel {
    sections: Vec<Box<dyn Section>>,
    /// The tallest the scrolled contents were while the pointer was over the panel: kept as
    /// blank space at their end, so that contents shrinking (a section's rows going) cannot pull
    /// the scroll back and move what is under the pointer.
    tallest: f32,
    /// How far the sections are scrolled, in points.
    pub scroll: f32,
}

impl Default for Panel {
    fn default() -> Self {
        Self {
            sections: vec![
                Box::new(presets::Presets),
                Box::new(cameras::Cameras::default()),
                Box::new(lessons::Lessons::default()),
                Box::new(views::Views),
                Box::new(viewpoints::Viewpoints::default()),
                Box::new(scene::SceneSection),
                Box::new(body::Body),
                Box::new(friction::Friction::RAILS),
                Box::new(friction::Friction::GIMBALS),
                Box::new(locks::Locks),
                Box::new(integrator::Integrator),
                Box::new(field::Field),
                Box::new(gains::Gains),
                Box::new(spacemouse::SpaceMouse),
                Box::new(motion::Motion),
                Box::new(takes::Takes::default()),
                Box::new(sharing::Sharing::default()),
                Box::new(room::Room::default()),
                Box::new(plots::Plots),
            ],
            tallest: 0.0,
            scroll: 0.0,
        }
    }
}

impl Panel {
    /// Shows the panel: on a desktop a resizable side panel, on a phone a drawer over the view's
    /// left side (the view keeps the whole screen). Returns where it is, whether its close button
    /// was clicked, and where that is.
    pub fn show(&mut self, ui: &mut Ui, compact: bool, cx: &mut Context<'_>) -> (egui::Rect, bool, egui::Rect) {
        let ctx = ui.ctx().clone();
        if compact {
            let screen = ctx.content_rect();
            let width = crate::screen::Screen::drawer_width(&ctx);
            let shown = egui::Area::new(egui::Id::unique("drawer")).fixed_pos(screen.min).order(egui::Order::Foreground).show(&ctx, |ui| {
                egui::Frame::side_top_panel(ui.style()).show(ui, |ui| {
                    ui.set_width(width);
                    ui.set_height(screen.height() - 12.0);
                    self.ui(ui, cx)
                })
            });
            let (close, at) = shown.inner.inner;
            (shown.response.rect, close, at)
        } else {
            // A fixed range, so opening a section never moves the click targets.
            let shown =
                egui::Panel::left("panel").resizable(true).default_size(340.0).size_range(340.0..=640.0).show(ui, |ui| self.ui(ui, cx));
            let (close, at) = shown.inner;
            (shown.response.rect, close, at)
        }
    }

    /// Draws the panel's contents. Returns whether its close button was clicked, and where that is.
    fn ui(&mut self, ui: &mut Ui, cx: &mut Context<'_>) -> (bool, egui::Rect) {
        // The header stays put above the scrolled sections: its button hides the panel (on a
        // phone, the only way to; Shift+Tab on a keyboard).
        let close = ui
            .horizontal(|ui| {
                ui.heading("physcam");
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), crate::screen::close_button).inner
            })
            .inner;
        // The keys stay a click away above the scrolled sections, once the first screen's hint is gone.
        egui::CollapsingHeader::new("How to fly").id_salt("how to fly").show(ui, |ui| {
            ui.label(RichText::new(crate::screen::FLY_KEYS.trim_start_matches("How to fly: ")).small());
            ui.label(RichText::new(crate::screen::FLY_TOUCH.trim_start_matches("How to fly: ")).small());
            ui.label(RichText::new("Shift+Tab hides the panel · PageDown / PageUp step a lesson · Ctrl+R records · Esc stops").small());
        });
        let panel = ui.max_rect();
        let pointer_here = ui.ctx().pointer_latest_pos().is_some_and(|p| panel.contains(p));
        let tallest = &mut self.tallest;
        let sections = &mut self.sections;
        let scrolled = egui::ScrollArea::vertical().auto_shrink([false; 2]).show(ui, |ui| {
            let top = ui.min_rect().top();
            ui.label(RichText::new("The camera is a rigid body on a mount with friction and springs (Turner et al. 1991).").small());
            ui.separator();
            for section in sections.iter_mut() {
                egui::CollapsingHeader::new(section.title()).default_open(section.open_by_default()).show(ui, |ui| section.ui(ui, cx));
            }
            ui.separator();
            ui.label(
                "Shift+Tab or the × button hides this panel. Keys: W/S A/D R/F move, arrows turn (yaw, pitch), Q/E roll, Space brake; a key's push grows over its ramp time, so a tap is small. Ctrl+R records a take, Esc stops a take or a lesson's input, PageDown/PageUp step through a lesson, Ctrl +/− scale the UI. Mouse: left-drag look, right-drag move, wheel forward. Touch: one finger looks, two move, spread them to go forward.",
            );
            let height = ui.min_rect().bottom() - top;
            *tallest = if pointer_here { tallest.max(height) } else { height };
            ui.add_space(*tallest - height);
        });
        self.scroll = scrolled.state.clamped_offset().y;
        (close.clicked(), close.rect)
    }
}
