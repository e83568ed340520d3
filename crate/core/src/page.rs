//! What `window.physcam` returns, as typed values: the web shell hands these to the page as
//! JavaScript values (the page's camelCase names), and `web/physcam.d.ts` declares them from these
//! very types ([`crate::typescript`]), so the page boundary has one definition.

use serde::{Deserialize, Serialize};
use ts_rs::TS;

/// `state()`: the selected camera in world metres.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageState {
    /// Simulated time, s.
    pub t: f64,
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
    /// World velocity, m/s.
    pub velocity: [f64; 3],
    /// Body angular velocity, rad/s.
    pub angular_velocity: [f64; 3],
    /// Static axes: bits 0–2 rails, 3–5 gimbals.
    pub static_mask: u8,
    /// Whether the brake was held in the last frame.
    pub brake: bool,
    /// World metres per rig metre.
    pub scale: f64,
    /// The selected camera's name.
    pub camera: String,
    /// Connected 3D mice.
    pub devices: Vec<PageDevice>,
    /// Interfaces of granted devices that do not feed the camera.
    pub ignored_interfaces: Vec<PageInterface>,
}

/// An interface in `state().ignoredInterfaces`.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
pub struct PageInterface {
    /// The device's name.
    pub name: String,
    /// Why it is ignored.
    pub reason: String,
}

/// A connected 3D mouse in `state().devices`.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
pub struct PageDevice {
    /// Display name.
    pub name: String,
    /// Report layout seen so far.
    pub layout: &'static str,
    /// Raw axis values x y z rx ry rz.
    pub raw: [i32; 6],
    /// Reports read.
    pub reports: u64,
    /// Reports ignored as malformed.
    pub ignored: u64,
}

/// The Rust half of `motion()` (the page adds whether the browser has the sensors, whether the
/// page is secure and the permission): degrees, N·m, N.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
pub struct PageMotion {
    /// The phone's motion is a source.
    pub active: bool,
    /// A reading came within the last half second: the tilt pushes.
    pub live: bool,
    /// The neutral attitude `[α, β, γ]`, once read.
    pub neutral: Option<[f64; 3]>,
    /// The latest reading `[α, β, γ]`.
    pub attitude: Option<[f64; 3]>,
    /// The tilt from neutral about the screen's x, y, z (pitch, yaw, roll), degrees.
    pub tilt: [f64; 3],
    /// The torque it applies now, body frame.
    pub torque: [f64; 3],
    /// The force it applies now (none: the tilt only turns; the fingers push).
    pub force: [f64; 3],
    /// `devicemotion`'s rotation rate (α, β, γ, °/s), where the phone has one.
    pub rate: Option<[f64; 3]>,
    /// Readings taken, and ignored as not numbers in range.
    pub readings: u64,
    /// See `readings`.
    pub ignored: u64,
    /// The calibration in use.
    pub calibration: physcam_input::motion::MotionCalibration,
}

/// `stats()`.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageStats {
    /// Median CPU time of the app's frame over the last 120 frames, ms.
    pub frame_ms: f64,
    /// The longest of those frames, ms.
    pub frame_max_ms: f64,
    /// The last frames' CPU times, oldest first, ms (up to 60: a load's frames, read right after it).
    pub recent_frames_ms: Vec<f64>,
    /// `webgpu` or `webgl2`.
    pub backend: String,
    /// Triangles of the scene shown.
    pub triangles: usize,
    /// Frames rendered.
    pub frames: u64,
    /// Frame times the median is taken over.
    pub frame_samples: usize,
    /// Bytes the shown scene holds in memory (meshes and textures; the wasm heap's share).
    pub scene_bytes: usize,
    /// Bytes of vertex, index and texture buffers the renderer holds for it.
    pub gpu_bytes: u64,
    /// A scene going up to the GPU: meshes uploaded and meshes in all.
    pub uploading: Option<(usize, usize)>,
}

/// One of `messages()`.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
pub struct PageMessage {
    /// Text.
    pub text: String,
    /// `info` or `error`.
    pub level: &'static str,
}

/// One of `presets()`.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
pub struct PagePreset {
    /// Name (kebab-case).
    pub name: &'static str,
    /// Why its values are what they are.
    pub comment: &'static str,
    /// Its parameter document.
    pub params: serde_json::Value,
}

/// `presets()`: every preset in the panel's order.
#[must_use]
pub fn presets() -> Vec<PagePreset> {
    physcam_dynamics::PRESETS.iter().map(|p| PagePreset { name: p.name, comment: p.comment, params: (p.build)().to_value() }).collect()
}

/// `playback()`: the timeline and the take.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PagePlayback {
    /// A take is on the timeline.
    pub active: bool,
    /// It stands still.
    pub paused: bool,
    /// Seconds from its start.
    pub t: f64,
    /// Its length, s.
    pub duration: f64,
    /// Playback speed.
    pub speed: f64,
    /// It starts over at the end.
    pub looping: bool,
    /// The channels being re-recorded, if re-recording.
    pub rerecording: Option<Vec<&'static str>>,
    /// Seconds recorded, while recording a take.
    pub recording: Option<f64>,
    /// Changes whenever the current take does.
    pub take_serial: u64,
    /// The current take's name, if any.
    pub take: Option<String>,
}

/// One of `cameras()`: a view's camera, its state in world metres and its parameter document.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageCamera {
    /// Its label.
    pub name: String,
    /// The preset its parameters are, if any.
    pub preset: Option<&'static str>,
    /// Whether the live input drives it.
    pub live: bool,
    /// Whether the panel edits it.
    pub selected: bool,
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`.
    pub orientation: [f64; 4],
    /// World velocity, m/s.
    pub velocity: [f64; 3],
    /// Speed, m/s.
    pub speed: f64,
    /// Static axes: bits 0–2 rails, 3–5 gimbals.
    pub static_mask: u8,
    /// Points in its trail.
    pub trail: usize,
    /// Runs its trail is drawn in (a new run where the camera jumped).
    pub trail_runs: usize,
    /// Its parameter document.
    pub params: serde_json::Value,
}

/// Where a lesson stands, for the page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageLesson {
    /// The lesson's title.
    pub title: String,
    /// The step shown, from 0.
    pub step: usize,
    /// Number of steps.
    pub steps: usize,
    /// The step's title.
    pub step_title: String,
    /// Seconds into the step's input (it loops), if it has one.
    pub input_t: Option<f64>,
    /// The input's length, s.
    pub input_duration: Option<f64>,
    /// Highlighted parameter keys.
    pub highlight: Vec<String>,
}

/// Where each pane is this frame: `[x, y, w, h]` with what it shows, for `panes()`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, TS)]
pub struct PanePlace {
    /// The camera's name, or `overview`.
    pub shows: String,
    /// `[x, y, width, height]`, CSS pixels.
    pub rect: [f32; 4],
    /// Where the mount diagram is drawn in it, the same way; only the selected camera's pane has one.
    pub mount: Option<[f32; 4]>,
    /// The pane's label (its camera's name and preset, or the overview's kind).
    pub label: Option<[f32; 4]>,
    /// The heads-up display (the selected camera's) or the speed (another camera's).
    pub hud: Option<[f32; 4]>,
    /// The overview's legend, where it has room for one.
    pub legend: Option<[f32; 4]>,
    /// In the overview: each camera's name beside its frustum, in view order.
    pub names: Vec<[f32; 4]>,
}

/// Where the panel and its button are this frame, CSS pixels, for `layout()`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageLayout {
    /// The panel's `[x, y, w, h]`, or `null` while it is hidden.
    pub panel: Option<[f32; 4]>,
    /// The button that opens the panel (over the view) or closes it (in its header).
    pub panel_button: Option<[f32; 4]>,
    /// How far the panel's sections are scrolled, CSS px.
    pub panel_scroll: f32,
    /// The plot dock's `[x, y, w, h]`, or `null` while it is not shown.
    pub dock: Option<[f32; 4]>,
    /// Laid out as on a phone: the view on the whole screen, the panel a drawer over it.
    pub compact: bool,
    /// The first screen's hint how to fly is shown (until the first input).
    pub hint: bool,
}

/// `plot()`: what the plot dock draws now, one entry per camera.
#[derive(Clone, Debug, Default, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PagePlot {
    /// The quantity shown, with its unit (as its selector says).
    pub quantity: String,
    /// Seconds of history shown.
    pub window: f64,
    /// Each camera's line.
    pub lines: Vec<PagePlotLine>,
}

/// One camera's line on the plot: runs of `[seconds before now, value]`, each drawn as one
/// polyline; a new run where the camera jumped (a seek, a loop, a reset, a viewpoint).
#[derive(Clone, Debug, Default, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PagePlotLine {
    /// The camera's name.
    pub camera: String,
    /// The runs, oldest first.
    pub runs: Vec<Vec<[f64; 2]>>,
}

/// `room()`: this page's room.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageRoom {
    /// The room's code.
    pub code: String,
    /// `lecturer`, `student` or `phone`.
    #[serde(rename = "as")]
    pub role: String,
    /// The join link (the lecturer's token is not in it).
    pub url: String,
    /// Connected and welcomed.
    pub connected: bool,
    /// A student showing the lecturer's cameras (others: true).
    pub following: bool,
    /// Everyone in the room.
    pub members: Vec<PageRoomMember>,
    /// Phones asking the lecturer to drive (not yet allowed).
    pub requests: Vec<PageRoomRequest>,
    /// Why the last connection ended, when the server said.
    pub closed_because: Option<String>,
    /// A student or phone: the lecturer's lesson (`{title, step, count, stepTitle, text, source}`)
    /// and take (`{name, t, duration, paused, speed, looping}`), or nulls.
    pub lecturer: serde_json::Value,
}

/// One member of the room.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageRoomMember {
    /// Its id.
    pub id: u32,
    /// Its name.
    pub name: String,
    /// `lecturer`, `student` or `phone`.
    #[serde(rename = "as")]
    pub role: String,
    /// A student following the lecturer; a phone allowed to drive.
    pub following: bool,
}

/// A phone asking to drive.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageRoomRequest {
    /// Its member id (for `allowPhone`).
    pub id: u32,
    /// Its name.
    pub name: String,
}

/// `classCameras()`: a flying student's camera, as the lecturer's overview draws it.
#[derive(Clone, Debug, PartialEq, Serialize, TS)]
#[serde(rename_all = "camelCase")]
pub struct PageClassCamera {
    /// The student's name (and the camera's, where it flies several).
    pub name: String,
    /// Position, world m.
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`.
    pub orientation: [f64; 4],
}
