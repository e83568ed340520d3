//! The viewer app: input sources → rig → renderer, the panel, sharing and the page bridge.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use physcam_core::share::Shared;
use physcam_core::{History, Rig, Sample};
use physcam_dynamics::{Drive, EmptyScene, PRESETS, Params, Wrench, blend};
use physcam_input::Gains;
use physcam_input::keyboard::{Key, Keyboard};
use physcam_input::pointer::{Gesture, Pointer};
use physcam_input::spacemouse::{AxisFormat, ButtonAction, Calibration, SpaceMouse, product_name};
use physcam_scene::Scene;

use crate::bridge::{BridgeHandle, Command};
use crate::platform::{PadInput, Platform};
use crate::render;

/// Vertical field of view, rad.
pub const FOV_Y: f32 = 1.0;
const STORAGE_LAST: &str = "physcam.last";
const STORAGE_SETS: &str = "physcam.sets";
const STORAGE_DEVICES: &str = "physcam.devices";

/// How serious a message is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Information.
    Info,
    /// Something went wrong; the app carries on.
    Error,
}

/// A message shown over the view for a while.
#[derive(Clone, Debug)]
pub struct Message {
    /// Text.
    pub text: String,
    /// Severity.
    pub level: Level,
    /// When it was posted (egui time, s).
    pub at: f64,
}

/// A connected 3D mouse.
pub struct Device {
    /// The page's id for it.
    pub id: u32,
    /// Display name.
    pub name: String,
    /// Parser state.
    pub mouse: SpaceMouse,
}

/// The blend between two presets (§4).
#[derive(Clone, Copy, Debug)]
pub struct BlendState {
    /// Whether moving the slider sets the parameters.
    pub active: bool,
    /// Preset index at 0.
    pub a: usize,
    /// Preset index at 1.
    pub b: usize,
    /// Position 0..=1.
    pub s: f64,
}

/// The viewer.
pub struct ViewerApp {
    pub(crate) platform: Box<dyn Platform>,
    bridge: BridgeHandle,
    pub(crate) rig: Rig,
    pub(crate) gains: Gains,
    pub(crate) scene: Option<Arc<Scene>>,
    pub(crate) scene_name: String,
    pub(crate) scene_url: Option<String>,
    pending_scene: Option<Arc<Scene>>,
    pub(crate) keyboard: Keyboard,
    pointer: Pointer,
    pub(crate) devices: Vec<Device>,
    pub(crate) calibrations: HashMap<String, Calibration>,
    pub(crate) selected_device: Option<String>,
    pub(crate) ignore_unfocused: bool,
    pub(crate) history: History,
    pub(crate) blend: BlendState,
    pub(crate) preset_name: Option<&'static str>,
    pub(crate) messages: Vec<Message>,
    pub(crate) panel_visible: bool,
    pub(crate) field_tint: bool,
    pub(crate) saved_sets: BTreeMap<String, serde_json::Value>,
    pub(crate) set_name: String,
    pub(crate) share_text: String,
    pub(crate) replay_command: String,
    pub(crate) last_wrench: Wrench,
    pub(crate) last_brake: bool,
    pub(crate) field_weight: f64,
    pub(crate) backend: String,
    pub(crate) frame_ms: f64,
    frame_ms_samples: std::collections::VecDeque<f64>,
    message_log: Vec<(String, &'static str)>,
    message_count: u64,
    message_log_published: u64,
    last_time: Option<f64>,
    last_shared: Option<(Params, Gains, Option<String>)>,
    frames: u64,
    gpu_ready: bool,
    brake_from_device: bool,
}

fn egui_key(key: egui::Key) -> Option<Key> {
    use egui::Key as K;
    Some(match key {
        K::W => Key::Forward,
        K::S => Key::Back,
        K::A => Key::Left,
        K::D => Key::Right,
        K::R => Key::Up,
        K::F => Key::Down,
        K::ArrowLeft => Key::YawLeft,
        K::ArrowRight => Key::YawRight,
        K::ArrowUp => Key::PitchUp,
        K::ArrowDown => Key::PitchDown,
        K::Q => Key::RollLeft,
        K::E => Key::RollRight,
        K::Space => Key::Brake,
        _ => return None,
    })
}

impl ViewerApp {
    /// Creates the app: restores parameters (share fragment first, then the autosave), sets up the
    /// renderer and loads the embedded default scene through the glTF loader.
    pub fn new(cc: &eframe::CreationContext<'_>, platform: Box<dyn Platform>, bridge: BridgeHandle, fragment: &str) -> Self {
        let mut app = Self {
            platform,
            bridge,
            rig: Rig::default(),
            gains: Gains::default(),
            scene: None,
            scene_name: String::new(),
            scene_url: None,
            pending_scene: None,
            keyboard: Keyboard::default(),
            pointer: Pointer::default(),
            devices: Vec::new(),
            calibrations: HashMap::new(),
            selected_device: None,
            ignore_unfocused: true,
            history: History::new(10.0),
            blend: BlendState { active: false, a: 0, b: 1, s: 0.0 },
            preset_name: Some("velocity-control"),
            messages: Vec::new(),
            panel_visible: true,
            field_tint: true,
            saved_sets: BTreeMap::new(),
            set_name: String::new(),
            share_text: String::new(),
            replay_command: String::new(),
            last_wrench: Wrench::ZERO,
            last_brake: false,
            field_weight: 0.0,
            backend: "unknown".into(),
            frame_ms: 0.0,
            frame_ms_samples: std::collections::VecDeque::new(),
            message_log: Vec::new(),
            message_count: 0,
            message_log_published: u64::MAX,
            last_time: None,
            last_shared: None,
            frames: 0,
            gpu_ready: false,
            brake_from_device: false,
        };
        install_fonts(&cc.egui_ctx);
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            app.gpu_ready = render::init(rs).is_some();
            app.backend = match rs.adapter.get_info().backend {
                wgpu::Backend::BrowserWebGpu => "webgpu".into(),
                wgpu::Backend::Gl => "webgl2".into(),
                other => format!("{other:?}").to_lowercase(),
            };
        }
        app.restore(fragment);
        app
    }

    fn restore(&mut self, fragment: &str) {
        if let Some(text) = self.platform.storage_get(STORAGE_SETS)
            && let Ok(serde_json::Value::Object(map)) = serde_json::from_str(&text)
        {
            self.saved_sets = map.into_iter().collect();
        }
        if let Some(text) = self.platform.storage_get(STORAGE_DEVICES)
            && let Ok(map) = serde_json::from_str::<HashMap<String, Calibration>>(&text)
        {
            self.calibrations = map;
        }
        let from_link = Shared::from_fragment(fragment);
        let shared = match from_link {
            Ok(Some(s)) => Some(s),
            Ok(None) => self.platform.storage_get(STORAGE_LAST).and_then(|f| Shared::from_fragment(&f).ok().flatten()),
            Err(e) => {
                self.post(Level::Error, format!("{e}. Using the default parameters."));
                None
            }
        };
        let mut scene_url: Option<String> = None;
        if let Some(s) = shared {
            self.rig.params = s.params;
            self.gains = s.gains;
            self.preset_name = None;
            scene_url = s.scene;
        }
        match physcam_scene::load(physcam_scene_default()) {
            Ok(scene) => self.pending_scene = Some(Arc::new(scene)),
            Err(e) => self.post(Level::Error, format!("the embedded scene failed to load: {e}")),
        }
        self.scene_name = "default scene".into();
        if let Some(url) = scene_url {
            self.platform.load_scene_url(&url);
        }
    }

    /// Posts a message over the view.
    pub fn post(&mut self, level: Level, text: impl Into<String>) {
        let text = text.into();
        match level {
            Level::Error => log::warn!("{text}"),
            Level::Info => log::info!("{text}"),
        }
        self.message_log.push((text.clone(), if level == Level::Error { "error" } else { "info" }));
        self.message_count += 1;
        if self.message_log.len() > 50 {
            self.message_log.remove(0);
        }
        self.messages.push(Message { text, level, at: self.last_time.unwrap_or(0.0) });
        if self.messages.len() > 6 {
            self.messages.remove(0);
        }
    }

    /// Replaces the parameters (from a preset, the panel, a file or the API).
    pub fn set_params(&mut self, params: Params, preset: Option<&'static str>) {
        self.rig.params = params;
        self.preset_name = preset;
    }

    /// Applies preset `index`.
    pub fn apply_preset(&mut self, index: usize) {
        if let Some(p) = PRESETS.get(index) {
            self.set_params((p.build)(), Some(p.name));
        }
    }

    /// Recomputes the blended parameters.
    pub fn apply_blend(&mut self) {
        let (a, b) = (PRESETS.get(self.blend.a), PRESETS.get(self.blend.b));
        if let (Some(a), Some(b)) = (a, b) {
            self.rig.params = blend(&(a.build)(), &(b.build)(), self.blend.s);
            self.preset_name = None;
        }
    }

    /// The calibration in use for a device key.
    pub fn calibration(&self, key: &str) -> Calibration {
        self.calibrations.get(key).cloned().unwrap_or_default()
    }

    /// Saves the per-device calibrations.
    pub fn save_calibrations(&self) {
        if let Ok(text) = serde_json::to_string(&self.calibrations) {
            self.platform.storage_set(STORAGE_DEVICES, &text);
        }
    }

    /// Saves the named sets.
    pub fn save_sets(&self) {
        let map: serde_json::Map<String, serde_json::Value> = self.saved_sets.clone().into_iter().collect();
        self.platform.storage_set(STORAGE_SETS, &serde_json::Value::Object(map).to_string());
    }

    /// Imports a parameter document; a bad one leaves the current parameters.
    pub fn import_params(&mut self, text: &str) {
        match Params::from_json(text) {
            Ok(p) => {
                self.set_params(p, None);
                self.post(Level::Info, "parameters imported");
            }
            Err(e) => self.post(Level::Error, format!("import refused: {e}")),
        }
    }

    /// The share link for the current state.
    #[must_use]
    pub fn share_url(&self) -> String {
        format!("{}#{}", self.platform.page_url(), self.shared().to_fragment())
    }

    fn shared(&self) -> Shared {
        Shared { params: self.rig.params.clone(), gains: self.gains, scene: self.scene_url.clone() }
    }

    fn show_scene(&mut self, frame: &eframe::Frame, scene: Arc<Scene>) {
        let Some(rs) = frame.wgpu_render_state() else {
            self.pending_scene = Some(scene);
            return;
        };
        for w in render::upload(rs, &scene).into_iter().chain(scene.warnings.iter().cloned()) {
            self.post(Level::Error, w);
        }
        let (eye, target) = scene.overview(FOV_Y);
        self.rig.fit_scene(f64::from(scene.bounds.diagonal()), eye.as_dvec3(), target.as_dvec3());
        self.history.clear();
        self.scene = Some(scene);
    }

    fn handle_commands(&mut self, frame: &eframe::Frame) {
        let commands = std::mem::take(&mut self.bridge.borrow_mut().commands);
        for c in commands {
            match c {
                Command::SetParams(p) => self.set_params(*p, None),
                Command::LoadScene { scene, name, url } => {
                    let tris = scene.triangle_count();
                    self.show_scene(frame, scene);
                    self.post(Level::Info, format!("loaded {name} ({tris} triangles)"));
                    self.scene_name = name;
                    self.scene_url = url;
                }
                Command::SceneError(e) => self.post(Level::Error, format!("scene not loaded: {e} (the previous scene stays)")),
                Command::ImportParams(text) => self.import_params(&text),
                Command::HidConnected { id, vendor, product, name, bits, full_scale } => {
                    let format = if bits == 0 {
                        AxisFormat::default()
                    } else {
                        AxisFormat::from_descriptor(u32::from(bits), -full_scale, full_scale)
                    };
                    let name = if name.is_empty() { product_name(vendor, product) } else { name };
                    self.devices.retain(|d| d.id != id);
                    let mouse = SpaceMouse::new(vendor, product, format);
                    self.selected_device.get_or_insert_with(|| mouse.key());
                    self.post(Level::Info, format!("3D mouse connected: {name}"));
                    self.devices.push(Device { id, name, mouse });
                }
                Command::HidReport { id, report_id, data, time_s } => {
                    let Some(index) = self.devices.iter().position(|d| d.id == id) else { continue };
                    let cal = self.calibration(&self.devices[index].mouse.key());
                    let events = self.devices[index].mouse.on_report(report_id, &data, time_s, &cal);
                    for e in events {
                        self.button_action(e.action, e.pressed);
                    }
                }
                Command::HidDisconnected { id } => {
                    // Its force disappears now: it is no longer summed.
                    if let Some(d) = self.devices.iter().find(|d| d.id == id) {
                        let text = format!("3D mouse disconnected: {}", d.name);
                        self.post(Level::Info, text);
                    }
                    self.devices.retain(|d| d.id != id);
                }
                Command::HidMessage(text) => self.post(Level::Error, text),
                Command::ResetCamera => self.rig.reset(),
                Command::Panic => panic!("test panic requested through window.physcam.__panicForTest()"),
            }
        }
    }

    fn button_action(&mut self, action: ButtonAction, pressed: bool) {
        match action {
            ButtonAction::None => {}
            ButtonAction::Brake => self.brake_from_device = pressed,
            ButtonAction::NextPreset if pressed => {
                let current = match self.preset_name {
                    Some(n) => PRESETS.iter().position(|p| p.name == n),
                    None => PRESETS.iter().position(|p| (p.build)() == self.rig.params),
                };
                let next = current.map_or(0, |i| (i + 1) % PRESETS.len());
                self.apply_preset(next);
                self.post(Level::Info, format!("preset: {}", PRESETS[next].name));
            }
            ButtonAction::ResetCamera if pressed => self.rig.reset(),
            ButtonAction::ToggleDominant if pressed => {
                for key in self.devices.iter().map(|d| d.mouse.key()).collect::<Vec<_>>() {
                    let mut c = self.calibration(&key);
                    c.dominant = !c.dominant;
                    self.calibrations.insert(key, c);
                }
                self.save_calibrations();
            }
            _ => {}
        }
    }

    fn read_keyboard(&mut self, ctx: &egui::Context) {
        let typing = ctx.egui_wants_keyboard_input();
        let focused = ctx.input(|i| i.focused);
        ctx.input(|i| {
            for e in &i.events {
                match e {
                    egui::Event::Key { key, physical_key, pressed, .. } => {
                        if let Some(k) = egui_key(physical_key.unwrap_or(*key))
                            && (!pressed || !typing)
                        {
                            self.keyboard.set(k, *pressed);
                        }
                    }
                    egui::Event::WindowFocused(false) => self.keyboard.release_all(),
                    _ => {}
                }
            }
        });
        if !focused {
            self.keyboard.release_all();
        }
    }

    /// The summed wrench and brake of every source for this frame.
    fn gather(&mut self, ctx: &egui::Context, view: &egui::Response, dt: f64) -> Drive {
        self.read_keyboard(ctx);
        let multi = ctx.multi_touch().filter(|m| m.num_touches >= 2);
        if let Some(m) = multi {
            self.pointer.drag(Gesture::Move, glam::DVec2::new(f64::from(m.translation_delta.x), f64::from(m.translation_delta.y)));
            self.pointer.pinch(f64::from(m.zoom_delta - 1.0) * 300.0);
        } else if view.dragged_by(egui::PointerButton::Primary) {
            let d = view.drag_delta();
            self.pointer.drag(Gesture::Look, glam::DVec2::new(f64::from(d.x), f64::from(d.y)));
        } else if view.dragged_by(egui::PointerButton::Secondary) || view.dragged_by(egui::PointerButton::Middle) {
            let d = view.drag_delta();
            self.pointer.drag(Gesture::Move, glam::DVec2::new(f64::from(d.x), f64::from(d.y)));
        }
        if view.hovered() {
            let scroll = ctx.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.pointer.wheel(-f64::from(scroll) / 50.0);
            }
        }
        let mut wrench = self.keyboard.wrench(&self.gains).plus(self.pointer.take_wrench(&self.gains, dt));
        let mut brake = self.keyboard.brake() || self.brake_from_device;
        let active = self.platform.page_active() || !self.ignore_unfocused;
        for pad in self.platform.gamepads() {
            match pad {
                PadInput::Standard(p) => {
                    wrench = wrench.plus(p.wrench(&self.gains));
                    brake |= p.brake();
                }
                PadInput::SpaceMouse { axes, buttons, .. } if active => {
                    let cal = self.selected_device.as_deref().map(|k| self.calibration(k)).unwrap_or_default();
                    wrench = wrench.plus(cal.wrench(axes));
                    brake |= (0..32).any(|i| buttons & (1 << i) != 0 && cal.button_action(i) == ButtonAction::Brake);
                }
                PadInput::SpaceMouse { .. } => {}
            }
        }
        if active {
            for d in &self.devices {
                let cal = self.calibration(&d.mouse.key());
                wrench = wrench.plus(d.mouse.wrench(&cal));
                brake |= d.mouse.brake(&cal);
            }
        }
        if !wrench.is_finite() {
            wrench = Wrench::ZERO;
        }
        self.last_wrench = wrench;
        self.last_brake = brake;
        Drive { wrench, brake }
    }

    fn publish(&mut self) {
        self.frames += 1;
        let s = self.rig.state_world();
        // The document, the link and the autosave only change when the parameters, gains or scene do.
        let changed = self.last_shared.as_ref().is_none_or(|(p, g, u)| *p != self.rig.params || *g != self.gains || *u != self.scene_url);
        if changed {
            let shared = self.shared();
            let fragment = shared.to_fragment();
            self.platform.set_fragment(&fragment);
            self.platform.storage_set(STORAGE_LAST, &fragment);
            let mut b = self.bridge.borrow_mut();
            b.snapshot.params = shared.params.to_value().to_string();
            b.snapshot.fragment = fragment;
            drop(b);
            self.last_shared = Some((shared.params, shared.gains, shared.scene));
        }
        let q = s.orientation;
        let state = serde_json::json!({
            "t": s.time,
            "position": s.position.to_array(),
            "orientation": [q.w, q.x, q.y, q.z],
            "velocity": s.linear_velocity.to_array(),
            "angularVelocity": s.angular_velocity.to_array(),
            "staticMask": s.static_mask,
            "brake": self.last_brake,
            "scale": self.rig.scale(),
            "devices": self.devices.iter().map(|d| serde_json::json!({
                "name": d.name, "layout": d.mouse.layout.name(), "raw": d.mouse.raw,
                "reports": d.mouse.reports, "ignored": d.mouse.ignored })).collect::<Vec<_>>(),
        });
        let stats = serde_json::json!({
            "frameMs": self.frame_ms,
            "backend": self.backend,
            "triangles": self.scene.as_ref().map_or(0, |s| s.triangle_count()),
            "frames": self.frames,
            "frameSamples": self.frame_ms_samples.len(),
        });
        let mut b = self.bridge.borrow_mut();
        b.snapshot.state = state.to_string();
        b.snapshot.stats = stats.to_string();
        if self.message_log_published != self.message_count {
            b.snapshot.messages =
                serde_json::Value::Array(self.message_log.iter().map(|(t, l)| serde_json::json!({ "text": t, "level": l })).collect())
                    .to_string();
            self.message_log_published = self.message_count;
        }
        b.snapshot.frames = self.frames;
        if self.gpu_ready && self.scene.is_some() && b.snapshot.backend.is_none() {
            b.snapshot.backend = Some(self.backend.clone());
            drop(b);
            self.platform.first_frame(&self.backend);
        }
    }

    /// Median CPU time of the last 300 frames' `ui` (input, physics, panel, publishing).
    fn frame_time(&mut self, started: f64) {
        self.frame_ms_samples.push_back(now_ms() - started);
        if self.frame_ms_samples.len() > 300 {
            self.frame_ms_samples.pop_front();
        }
        if self.frames.is_multiple_of(10) {
            let mut v: Vec<f64> = self.frame_ms_samples.iter().copied().collect();
            v.sort_by(f64::total_cmp);
            self.frame_ms = v.get(v.len() / 2).copied().unwrap_or(0.0);
        }
    }
}

/// Ubuntu Light for both proportional and monospace text, plus egui's small icon font.
fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert("ubuntu".into(), Arc::new(egui::FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)));
    fonts.font_data.insert("icons".into(), Arc::new(egui::FontData::from_static(epaint_default_fonts::EGUI_ICONS)));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(family, vec!["ubuntu".into(), "icons".into()]);
    }
    ctx.set_fonts(fonts);
}

/// The embedded default scene's bytes.
fn physcam_scene_default() -> &'static [u8] {
    include_bytes!("../../../web/assets/default.glb")
}

/// Milliseconds from a monotonic clock (`performance.now()` on the web).
fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1000.0
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = now_ms();
        let ctx = ui.ctx().clone();
        if let Some(scene) = self.pending_scene.take() {
            self.show_scene(frame, scene);
        }
        self.handle_commands(frame);
        let time = ctx.input(|i| i.time);
        let dt = self.last_time.map_or(0.0, |t| time - t);
        self.last_time = Some(time);

        if ctx.input(|i| i.key_pressed(egui::Key::Tab) && i.modifiers.shift) {
            self.panel_visible = !self.panel_visible;
        }
        // The first frame shows the scene alone: laying out the panel's text the first time takes a
        // few hundred milliseconds in wasm, and the scene should not wait for it.
        if self.panel_visible && self.frames > 0 {
            egui::Panel::left("panel").resizable(true).default_size(330.0).show(ui, |ui| crate::panel::panel(self, ui));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let rect = ui.max_rect();
            let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
            let drive = self.gather(&ctx, &response, dt);
            let scene: &dyn physcam_dynamics::DistanceField = match &self.scene {
                Some(s) => s.as_ref(),
                None => &EmptyScene,
            };
            self.rig.advance(&drive, dt, scene);
            let s = self.rig.state();
            let body_v = s.orientation.inverse() * s.linear_velocity;
            self.history.push(Sample {
                t: s.time,
                force: drive.wrench.force.to_array(),
                torque: drive.wrench.torque.to_array(),
                velocity: body_v.to_array(),
                angular_velocity: s.angular_velocity.to_array(),
                static_mask: s.static_mask,
            });
            let world = self.rig.display_world();
            let scale = self.rig.scale();
            let field = &self.rig.params.field;
            self.field_weight = match &self.scene {
                Some(sc) if field.enabled => field.weight(physcam_dynamics::DistanceField::distance(sc.as_ref(), world.position) / scale),
                _ => 0.0,
            };
            let (floor, size) = self.scene.as_ref().map_or((0.0, 20.0), |sc| (sc.bounds.min.y, sc.bounds.diagonal().max(1e-4)));
            let view = render::View {
                eye: world.position.as_vec3(),
                orientation: world.orientation.as_quat(),
                fov_y: FOV_Y,
                aspect: rect.width() / rect.height().max(1.0),
                scene_size: size,
                floor: floor - size * 2e-3, // below the scene: the ground mesh must win the depth test
                field: [(field.near * scale) as f32, (field.far * scale) as f32, if field.enabled && self.field_tint { 1.0 } else { 0.0 }],
            };
            if self.gpu_ready {
                ui.painter().add(render::paint_callback(rect, view));
            } else {
                ui.painter().rect_filled(rect, 0.0, egui::Color32::from_rgb(40, 44, 52));
            }
            crate::panel::hud(self, ui, rect);
            crate::panel::messages(self, ui, rect, time);
        });
        self.publish();
        self.frame_time(started);
        ctx.request_repaint();
    }
}
