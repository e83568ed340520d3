//! The page's layout for the screen it is on: a desktop's side panel, or on a phone or tablet (a
//! narrow screen or a finger as the pointer) the view on the whole screen with the panel in a
//! drawer that a button opens. Also the panel's button and the first screen's flying hint.

use egui::{Color32, Rect, Ui};
pub use physcam_core::page::PageLayout;

/// Below this width (CSS pixels) the page is laid out as on a phone.
pub const COMPACT_BELOW_CSS_PX: f32 = 700.0;
/// The panel button's side, CSS pixels at UI scale 1: a finger's target (44 px or more).
pub const BUTTON_PX: f32 = 48.0;
/// The drawer's widest, points.
const DRAWER_MAX: f32 = 380.0;

/// The layout's state: decided once at the start from the screen, then kept (a rotation or a
/// resize keeps what the user opened and closed).
#[derive(Debug, Default)]
pub struct Screen {
    /// Laid out as on a phone (see [`COMPACT_BELOW_CSS_PX`]); a finger as the pointer counts too.
    pub compact: bool,
    /// The main pointer is a finger.
    pub touch: bool,
    started: bool,
    /// Input has arrived since the page opened: the hint is gone.
    pub input_seen: bool,
    /// This frame's places, for the page.
    pub layout: PageLayout,
    /// Whether the browser has orientation events (asked once: it does not change).
    pub motion_available: Option<bool>,
}

impl Screen {
    /// Reads the screen's width (CSS px: the host's, else points × zoom), and on the first frame
    /// the pointer kind (`coarse_pointer`, asked once). Returns true once, on the first frame,
    /// where the page starts compact (the caller then hides what a phone has no room for: the
    /// panel, the plots, the mount diagram).
    pub fn update(&mut self, ctx: &egui::Context, css_width: Option<f32>, coarse_pointer: impl FnOnce() -> bool) -> bool {
        let first = !self.started;
        if first {
            self.touch = coarse_pointer();
            self.started = true;
        }
        let css_width = css_width.unwrap_or_else(|| ctx.content_rect().width() * ctx.zoom_factor());
        self.compact = css_width < COMPACT_BELOW_CSS_PX || self.touch;
        self.layout = PageLayout { compact: self.compact, hint: !self.input_seen, ..PageLayout::default() };
        first && self.compact
    }

    /// The first input of any kind (a press, a key, a push from a device) ends the hint.
    pub fn note_input(&mut self, ctx: &egui::Context, drive: &physcam_dynamics::Drive) {
        let pressed = ctx.input(|i| {
            i.pointer.any_pressed()
                || i.events.iter().any(|e| matches!(e, egui::Event::Key { pressed: true, .. } | egui::Event::Touch { .. }))
        });
        if pressed || drive.wrench != physcam_dynamics::Wrench::ZERO || drive.brake {
            self.input_seen = true;
        }
    }

    /// The drawer's width on this screen, points: nearly all of a phone's, leaving a strip of the
    /// view to see what a change does.
    pub fn drawer_width(ctx: &egui::Context) -> f32 {
        (ctx.content_rect().width() - BUTTON_PX - 8.0).clamp(200.0, DRAWER_MAX)
    }

    /// Records where the panel is and how far its sections are scrolled (points).
    pub fn panel_at(&mut self, ctx: &egui::Context, rect: Rect, scroll: f32) {
        self.layout.panel = Some(css(ctx, rect));
        self.layout.panel_scroll = scroll * ctx.zoom_factor();
    }

    /// Records where the plot dock is (points), or that it is not shown.
    pub fn dock_at(&mut self, ctx: &egui::Context, rect: Option<Rect>) {
        self.layout.dock = rect.map(|r| css(ctx, r));
    }

    /// Records where the panel's button is (points).
    pub fn button_at(&mut self, ctx: &egui::Context, rect: Rect) {
        self.layout.panel_button = Some(css(ctx, rect));
    }
}

fn css(ctx: &egui::Context, r: Rect) -> [f32; 4] {
    let z = ctx.zoom_factor();
    [r.left() * z, r.top() * z, r.width() * z, r.height() * z]
}

/// The button over the view that opens the panel, top left of `view`: three bars, drawn (no
/// font has the glyph). Returns its response.
pub fn open_button(ui: &mut Ui, view: Rect) -> egui::Response {
    let r = Rect::from_min_size(view.left_top() + egui::vec2(8.0, 8.0), egui::vec2(BUTTON_PX, BUTTON_PX));
    let response = ui
        .put(r, egui::Button::new("").fill(Color32::from_white_alpha(225)).corner_radius(8.0))
        .on_hover_text("Open the panel (Shift+Tab)");
    let stroke = egui::Stroke::new(3.0, Color32::from_gray(40));
    for dy in [-8.0, 0.0, 8.0] {
        let y = r.center().y + dy;
        ui.painter().line_segment([egui::pos2(r.left() + 13.0, y), egui::pos2(r.right() - 13.0, y)], stroke);
    }
    response
}

/// On a phone, the motion source's buttons under the panel's: *tilt* turns it on (off when on)
/// and, while on, *re-centre*.
pub fn motion_buttons(ui: &mut Ui, view: Rect, session: &mut physcam_core::Session, platform: &dyn crate::platform::Platform) {
    let on = session.live.motion_on;
    let at = view.left_top() + egui::vec2(8.0, 8.0 + BUTTON_PX + 8.0);
    let fill = if on { Color32::from_rgb(200, 225, 255) } else { Color32::from_white_alpha(225) };
    let toggle = egui::Button::new(if on { "tilt on" } else { "tilt" }).fill(fill).corner_radius(8.0);
    let toggled =
        ui.put(Rect::from_min_size(at, egui::vec2(80.0, BUTTON_PX)), toggle).on_hover_text("Use the phone's tilt as a torque").clicked();
    let recentred = on
        && ui
            .put(
                Rect::from_min_size(at + egui::vec2(88.0, 0.0), egui::vec2(96.0, BUTTON_PX)),
                egui::Button::new("re-centre").fill(Color32::from_white_alpha(225)).corner_radius(8.0),
            )
            .clicked();
    if toggled {
        if on { platform.disable_motion() } else { platform.enable_motion() }
    }
    if recentred {
        session.live.motion.recentre();
    }
}

/// The button in the panel's header that hides it: a drawn cross.
pub fn close_button(ui: &mut Ui) -> egui::Response {
    let button = egui::Button::new("").min_size(egui::vec2(BUTTON_PX, BUTTON_PX)).corner_radius(8.0);
    let response = ui.add(button).on_hover_text("Hide the panel (Shift+Tab)");
    let c = response.rect.center();
    let stroke = egui::Stroke::new(2.5, Color32::from_gray(40));
    for (a, b) in [(egui::vec2(-9.0, -9.0), egui::vec2(9.0, 9.0)), (egui::vec2(9.0, -9.0), egui::vec2(-9.0, 9.0))] {
        ui.painter().line_segment([c + a, c + b], stroke);
    }
    response
}

/// How to fly with keys and a mouse, in two lines (the first screen's hint, the panel's help).
pub const FLY_KEYS: &str = "How to fly: W A S D move · R F up and down · arrows turn · Q E roll · Space brakes\nmouse: drag to look · right-drag to move · wheel forward";
/// How to fly on a touch screen.
pub const FLY_TOUCH: &str = "How to fly: one finger looks around · two fingers move · spread them to go forward\nthe button top left opens the panel; tilt makes the phone's tilt turn the camera";

/// How to fly, over the middle of `pane` until the first input: the keys and the mouse on a
/// desktop, the fingers on a touch screen. Kept above `mount` (the mount diagram) where they would
/// meet, as in a narrow view, but below the pane's label row.
pub fn hint(ui: &Ui, pane: Rect, touch: bool, mount: Option<Rect>) {
    let text = if touch { FLY_TOUCH } else { FLY_KEYS };
    let width = (pane.width() - 40.0).max(120.0);
    let galley = ui.painter().layout(text.to_owned(), egui::FontId::proportional(15.0), Color32::WHITE, width);
    let size = galley.size() + egui::vec2(24.0, 16.0);
    let mut centre = pane.top() + pane.height() * 0.62;
    if let Some(m) = mount.filter(|m| m.intersects(pane)) {
        centre = centre.min(m.top() - 8.0 - size.y / 2.0).max(pane.top() + 44.0 + size.y / 2.0);
    }
    let plate = Rect::from_center_size(egui::pos2(pane.center().x, centre), size);
    ui.painter().rect_filled(plate, 8.0, Color32::from_black_alpha(170));
    ui.painter().galley(plate.min + egui::vec2(12.0, 8.0), galley, Color32::WHITE);
}
