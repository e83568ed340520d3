//! The viewer app: what is about drawing and the browser. The session (cameras, input, sets,
//! messages) is `physcam_core::Session`; the panel's sections edit it; this file forwards the
//! page's commands to it, steps it once per frame, renders the selected camera and publishes the
//! page API's snapshot.

use std::sync::Arc;

use physcam_core::page::PageStats;
use physcam_core::storage::Storage;
use physcam_core::{Command as SessionCommand, Event, Level, Session};

use crate::bridge::{BridgeHandle, Command};
use crate::dock::Dock;
use crate::overlay::{self, FrameInfo};
use crate::panel::{Context, Panel, TakeLibrary, ViewOptions};
use crate::platform::Platform;
use crate::render;
use crate::scenes::{Pending, Scenes};
use crate::screen::{self, Screen};
use crate::stats::{FrameTimes, now_ms};

/// The UI scales presenter mode and Ctrl +/− allow.
const UI_SCALES: std::ops::RangeInclusive<f32> = 1.0..=2.5;

/// The viewer.
pub struct ViewerApp {
    platform: Box<dyn Platform>,
    bridge: BridgeHandle,
    session: Session,
    panel: Panel,
    view: ViewOptions,
    panel_visible: bool,
    /// The browser's take list, as the page last sent it.
    takes: TakeLibrary,
    scenes: Scenes,
    gpu_ready: bool,
    backend: String,
    times: FrameTimes,
    last_time: Option<f64>,
    frames: u64,
    messages_published: Option<u64>,
    /// The fragment the address bar is to show, held until the first frame with a scene is shown.
    fragment_for_address_bar: Option<String>,
    dock: Dock,
    screen: Screen,
    /// Presses of the pointer so far (which drag an edit belongs to).
    presses: u64,
}

impl ViewerApp {
    /// Creates the app: restores the session (share fragment first, then the autosave), sets up
    /// the renderer, loads the embedded default scene, and asks the page for the one scene URL to
    /// fetch (`query_scene`, `?scene=`, wins over the link's).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        platform: Box<dyn Platform>,
        storage: Box<dyn Storage>,
        bridge: BridgeHandle,
        fragment: &str,
        query_scene: Option<&str>,
    ) -> Self {
        let mut app = Self {
            platform,
            bridge,
            session: Session::new(storage),
            panel: Panel::default(),
            view: ViewOptions::default(),
            panel_visible: true,
            takes: TakeLibrary::default(),
            scenes: Scenes::default(),
            gpu_ready: false,
            backend: "unknown".into(),
            times: FrameTimes::default(),
            last_time: None,
            frames: 0,
            messages_published: None,
            fragment_for_address_bar: None,
            dock: Dock::default(),
            screen: Screen::default(),
            presses: 0,
        };
        install_fonts(&cc.egui_ctx);
        // Ctrl +/− are physcam's UI scale: the page maps them to `setUiScale` (1–2.5×), not egui's zoom.
        cc.egui_ctx.options_mut(|o| o.zoom_with_keyboard = false);
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            app.gpu_ready = render::init(rs).is_some();
            app.backend = match rs.adapter.get_info().backend {
                wgpu::Backend::BrowserWebGpu => "webgpu".into(),
                wgpu::Backend::Gl => "webgl2".into(),
                other => format!("{other:?}").to_lowercase(),
            };
        }
        let requested = app.session.restore(fragment, query_scene);
        app.scenes = Scenes::new(requested.is_some(), &mut app.session);
        if let Some(url) = requested {
            app.platform.load_scene_url(&url);
        }
        app
    }

    fn handle_commands(&mut self, frame: &eframe::Frame) {
        let commands = std::mem::take(&mut self.bridge.borrow_mut().commands);
        for c in commands {
            match c {
                Command::Session(c) => self.session.apply(c),
                Command::LoadScene { scene, name, url } => self.scenes.load(frame, &mut self.session, Pending { scene, name, url }),
                Command::SceneError(e) => self.scenes.not_loaded(frame, &mut self.session, Level::Error, &e),
                Command::SceneCancelled(e) => self.scenes.not_loaded(frame, &mut self.session, Level::Info, &e),
                Command::CancelUpload => self.scenes.cancel_upload(),
                Command::TakeList(list) => self.takes.entries = list,
                Command::SetUiScale(x) => self.view.ui_scale = x.clamp(*UI_SCALES.start(), *UI_SCALES.end()),
                Command::Panic => panic!("test panic requested through window.physcam.__panicForTest()"),
            }
        }
    }

    /// Carries out what the session asked of the browser: every take that finished is kept, once.
    fn handle_events(&mut self) {
        for event in self.session.drain_events() {
            match event {
                Event::TakeFinished(take) | Event::TakeKept(take) => self.platform.take_store("put", "", &take.to_json()),
            }
        }
    }

    /// Ctrl+R records or stops; Esc takes a take off the timeline.
    fn shortcuts(&mut self, ctx: &egui::Context) {
        // A discarded pass runs again with the same input: act on a key once.
        if ctx.egui_wants_keyboard_input() || ctx.current_pass_index() > 0 {
            return;
        }
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::CTRL, egui::Key::R)) {
            self.session.apply(SessionCommand::ToggleRecording);
        }
        if self.session.takes.playback().is_some() && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape)) {
            self.session.apply(SessionCommand::StopPlayback);
        }
        if self.session.classroom.script_time().is_some() && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape)) {
            self.session.apply(SessionCommand::StopScript);
        }
        // PageDown/PageUp step through a lesson (the arrows fly the camera).
        // Every press counts, also two in one frame.
        for _ in 0..ctx.input_mut(|i| i.count_and_consume_key(egui::Modifiers::NONE, egui::Key::PageDown)) {
            self.session.next_step();
        }
        for _ in 0..ctx.input_mut(|i| i.count_and_consume_key(egui::Modifiers::NONE, egui::Key::PageUp)) {
            self.session.previous_step();
        }
    }

    /// Refreshes what the page API reads; the document, link and messages only when they change.
    fn publish(&mut self) {
        self.frames += 1;
        let fragment = self.session.changed_fragment();
        let fragment_changed = fragment.is_some();
        if fragment.is_some() {
            self.fragment_for_address_bar = fragment;
        }
        // A frame later at the start: the page's first `history.replaceState` is slow, and the
        // first frame with the scene is what the start waits for.
        if self.first_frame_shown()
            && let Some(fragment) = self.fragment_for_address_bar.take()
        {
            self.platform.set_fragment(&fragment);
        }
        let stats = PageStats {
            frame_ms: self.times.median_ms(),
            backend: self.backend.clone(),
            triangles: self.session.triangles(),
            frames: self.frames,
            frame_samples: self.times.samples(),
            frame_max_ms: self.times.longest_ms(),
            recent_frames_ms: self.times.recent().skip(self.times.samples().saturating_sub(60)).collect(),
            scene_bytes: self.session.scene().map_or(0, |s| s.memory_bytes()),
            gpu_bytes: self.scenes.gpu_bytes(),
            uploading: self.scenes.upload_progress(),
        };
        let messages_changed = self.messages_published != Some(self.session.messages().posted());
        let mut b = self.bridge.borrow_mut();
        if fragment_changed {
            b.snapshot.params = self.session.cameras.params().to_value();
            b.snapshot.share_url = self.session.share_url(&self.platform.page_url());
        }
        b.snapshot.state = Some(self.session.page_state());
        b.snapshot.frames = stats.frames;
        b.snapshot.stats = Some(stats);
        if messages_changed {
            b.snapshot.messages = self.session.page_messages();
            self.messages_published = Some(self.session.messages().posted());
        }
        b.snapshot.cameras = self.session.page_cameras();
        if b.snapshot.viewpoints != self.session.viewpoints.all() {
            b.snapshot.viewpoints = self.session.viewpoints.all().to_vec();
        }
        b.snapshot.lesson = self.session.page_lesson();
        let page = self.platform.page_url();
        b.snapshot.room = self.session.page_room(page.split(['?', '#']).next().unwrap_or_default());
        b.snapshot.class_cameras = self.session.class_cameras();
        if let Some(out) = self.session.room.as_mut().map(physcam_core::room::RoomLink::take_outbox) {
            b.room_outbox.extend(out);
        }
        b.snapshot.ui_scale = self.view.ui_scale;
        b.snapshot.playback = Some(self.session.page_playback());
        b.snapshot.motion = Some(self.session.page_motion());
        if b.snapshot.take_serial != self.session.takes.serial() {
            b.snapshot.take = self.session.takes.current().map(|t| t.to_json()).unwrap_or_default();
            b.snapshot.take_serial = self.session.takes.serial();
        }
        if self.gpu_ready && self.session.scene().is_some() && b.snapshot.backend.is_none() {
            b.snapshot.backend = Some(self.backend.clone());
            drop(b);
            self.platform.first_frame(&self.backend);
        }
    }

    /// Whether the first frame with a scene has been drawn (the page's `ready`), or cannot be (no
    /// renderer: the panel and messages say so).
    fn first_frame_shown(&self) -> bool {
        !self.gpu_ready || self.bridge.borrow().snapshot.backend.is_some()
    }

    /// The camera views side by side (and the overview), with the HUD and the messages over
    /// them where `text` (not in the first frame). A click on a view selects its camera.
    fn view(&mut self, ui: &mut egui::Ui, dt: f64, time: f64, text: bool) {
        let rect = ui.max_rect();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        crate::input::read(ui.ctx(), &response, &mut self.session.live);
        let pads = self.platform.gamepads();
        self.session.advance(&pads, self.platform.page_active(), dt);
        // The panel's button sits top left while the panel is hidden: the pane labels make room.
        let button = text && !self.panel_visible;
        let options = ViewOptions { label_inset: if button { screen::BUTTON_PX + 8.0 } else { 0.0 }, ..self.view };
        let info = FrameInfo {
            frame_ms: self.times.median_ms(),
            backend: &self.backend,
            panel_visible: self.panel_visible,
            compact: self.screen.compact,
        };
        let shown = crate::views::show(ui, rect, &response, &self.session, &options, self.gpu_ready, text.then_some(&info));
        if let Some(id) = shown.clicked {
            self.session.cameras.select(id);
        }
        // What the views' overlays cover (points), for the frame time to keep off.
        let zoom = ui.ctx().zoom_factor();
        let covered: Vec<egui::Rect> = shown
            .panes
            .iter()
            .flat_map(|p| [p.label, p.hud, p.mount, p.legend].into_iter().flatten().chain(p.names.iter().copied()))
            .map(|[x, y, w, h]| egui::Rect::from_min_size(egui::pos2(x, y) / zoom, egui::vec2(w, h) / zoom))
            .collect();
        self.bridge.borrow_mut().snapshot.panes = shown.panes;
        self.screen.note_input(ui.ctx(), &self.session.live.last);
        if text {
            overlay::frame_time(ui, &info, &covered);
            overlay::take_badge(ui, rect, &self.session, &covered);
            // On a phone page the pairing banner holds the bottom; the messages keep above it.
            // The hint first: a message (news, for a few seconds) is drawn over it where they meet.
            if !self.screen.input_seen {
                screen::hint(ui, shown.selected, self.screen.touch, shown.mount);
            }
            let banner = overlay::phone_banner(ui, rect, &self.session);
            overlay::messages(ui, rect, &self.session, time, banner.or(shown.mount));
            if button {
                let open = screen::open_button(ui, rect);
                self.screen.button_at(ui.ctx(), open.rect);
                if open.clicked() {
                    self.panel_visible = true;
                }
                if self.screen.compact && *self.screen.motion_available.get_or_insert_with(|| self.platform.motion_status().available) {
                    screen::motion_buttons(ui, rect, &mut self.session, self.platform.as_ref());
                }
            }
        }
    }
}

/// Ubuntu Light (a subset: `assets/README.md`) for both proportional and monospace text, then the
/// few symbols it lacks (from DejaVu Sans) and egui's small icon font.
fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    // No hinting: the subset has no TrueType instructions, so egui would run skrifa's autohinter,
    // whose set-up and per-glyph fitting are a sizeable part of the first frame, for text that looks
    // the same at 1× (compared in screenshots) and on any high-DPI screen.
    let tweak = egui::FontTweak { hinting: Some(false), ..Default::default() };
    let font = |bytes: &'static [u8]| Arc::new(egui::FontData::from_static(bytes).tweak(tweak.clone()));
    fonts.font_data.insert("ubuntu".into(), font(include_bytes!("../assets/Ubuntu-Light-subset.ttf")));
    fonts.font_data.insert("symbols".into(), font(include_bytes!("../assets/DejaVuSans-symbols.ttf")));
    fonts.font_data.insert("icons".into(), font(epaint_default_fonts::EGUI_ICONS));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["ubuntu".into(), "symbols".into(), "icons".into()]);
    }
    ctx.set_fonts(fonts);
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = now_ms();
        let ctx = ui.ctx().clone();
        let time = ctx.input(|i| i.time);
        self.session.set_clock(time);
        // Commands first: a load cancelled since the last frame stops its upload before it ends.
        self.handle_commands(frame);
        self.scenes.frame(frame, &mut self.session);
        self.shortcuts(&ctx);
        let dt = self.last_time.map_or(0.0, |t| time - t);
        self.last_time = Some(time);

        if self.screen.update(&ctx, self.platform.css_width(), || self.platform.coarse_pointer()) {
            // A phone's screen is the view's: the panel, the plots and the mount diagram start
            // closed (the panel's button and its "Views" section open them).
            self.panel_visible = false;
            self.view.dock = false;
            self.view.physics = false;
        }
        // The modifiers the key was pressed with, not those held at the frame's end: a quick
        // Shift+Tab on a slow frame releases Shift before the frame reads it.
        let shift_tab = |i: &egui::InputState| {
            i.events.iter().any(|e| matches!(e, egui::Event::Key { key: egui::Key::Tab, pressed: true, modifiers, .. } if modifiers.shift))
        };
        if ctx.input(shift_tab) {
            self.panel_visible = !self.panel_visible;
        }
        if self.view.presenter {
            self.view.presenter = false;
            self.view.ui_scale = self.view.ui_scale.max(1.75);
            self.panel_visible = false;
            self.platform.fullscreen();
        }
        if (ctx.zoom_factor() - self.view.ui_scale).abs() > 1e-3 {
            ctx.set_zoom_factor(self.view.ui_scale);
        }
        crate::panel::set_highlight(&ctx, &self.session.classroom.highlight);
        // Each press of the pointer is one drag: the panel's edits while it is held, one plot marker.
        let (pressed, down) = ctx.input(|i| (i.pointer.any_pressed(), i.pointer.any_down()));
        self.presses += u64::from(pressed);
        self.session.cameras.drag = down.then_some(self.presses);
        // The first frame with a scene shows it alone: laying out the panel's (and any) text the
        // first time takes a few hundred milliseconds in wasm, and the scene should not wait for it.
        let text = self.first_frame_shown();
        if self.panel_visible && text {
            let mut cx =
                Context { session: &mut self.session, platform: self.platform.as_ref(), view: &mut self.view, takes: &mut self.takes };
            let (rect, close, close_rect) = self.panel.show(ui, self.screen.compact, &mut cx);
            self.screen.panel_at(&ctx, rect, self.panel.scroll);
            self.screen.button_at(&ctx, close_rect);
            if close {
                self.panel_visible = false;
            }
        }
        // The views keep at least half the height beside the panel: the lesson's text scrolls
        // within a quarter of it, the plots take at most a third (as dragged, or as they start).
        let height = ui.available_rect_before_wrap().height();
        if self.session.classroom.lesson().is_some() {
            egui::Panel::top("lesson").show(ui, |ui| crate::lesson_bar::show(ui, &mut self.session, height * 0.25));
        } else if let Some(lesson) = self.session.lecturers_lesson() {
            egui::Panel::top("lesson").show(ui, |ui| crate::lesson_bar::show_lecturers(ui, &lesson, height * 0.25));
        }
        if self.view.dock && text {
            let session = &self.session;
            let dock = &mut self.dock;
            let most = (height * 0.3).max(60.0);
            let shown = egui::Panel::bottom("plots")
                .resizable(true)
                .default_size(190.0f32.min(most))
                .size_range(60.0..=most)
                .show(ui, |ui| dock.ui(ui, session));
            self.screen.dock_at(&ctx, Some(shown.response.rect));
            self.bridge.borrow_mut().snapshot.plot = shown.inner;
        } else {
            self.screen.dock_at(&ctx, None);
            self.bridge.borrow_mut().snapshot.plot = physcam_core::page::PagePlot::default();
        }
        egui::CentralPanel::no_frame().show(ui, |ui| self.view(ui, dt, time, text));
        self.handle_events();
        self.bridge.borrow_mut().snapshot.layout = self.screen.layout.clone();
        self.publish();
        self.times.push(now_ms() - started);
        if self.session.scene().is_some() {
            ctx.request_repaint();
        } else {
            // Waiting for the first scene behind the loading screen: a slow redraw leaves the CPU
            // (and a software GPU) to the download and the parse. Commands are read each frame.
            ctx.request_repaint_after(std::time::Duration::from_millis(40));
        }
    }
}
