//! What the page (JavaScript API, WebHID shim, file pickers) hands to the app, and what the app
//! publishes back. The app drains [`Bridge::commands`] at the start of each frame and refreshes
//! [`Bridge::snapshot`] at the end.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use physcam_core::live::HidInterface;
use physcam_dynamics::Params;
use physcam_dynamics::take::{Channels, Take};
use physcam_scene::Scene;

/// A request from the page.
#[allow(missing_docs)] // variant fields are named for what they hold
pub enum Command {
    /// Replace the parameter document (already validated).
    SetParams(Box<Params>),
    /// Show a parsed scene. `url` is where it came from, if a URL.
    LoadScene { scene: Arc<Scene>, name: String, url: Option<String> },
    /// A scene failed to load; show the message (the old scene stays).
    SceneError(String),
    /// A scene load the user cancelled (or replaced by another): said as information.
    SceneCancelled(String),
    /// A load was cancelled while its scene went up to the GPU: drop that upload.
    CancelUpload,
    /// Imported parameter JSON text from a file.
    ImportParams(String),
    /// A 3D mouse was opened.
    HidConnected(HidInterface),
    /// An input report from a 3D mouse (data without the report id byte).
    HidReport { id: u32, report_id: u8, data: Vec<u8>, time_s: f64 },
    /// A 3D mouse went away.
    HidDisconnected { id: u32 },
    /// A WebHID message to show (an `open()` failure, no WebHID).
    HidMessage(String),
    /// Reset the camera to the scene's home pose.
    ResetCamera,
    /// Open a take (already validated), paused at its start; `play` starts it.
    OpenTake { take: Box<Take>, play: Option<(f64, bool)> },
    /// A take file that could not be read: show the message.
    TakeError(String),
    /// Start recording a take.
    RecordStart,
    /// Stop recording a take.
    RecordStop,
    /// Go to this many seconds on the timeline.
    Seek(f64),
    /// Re-record these channels of the current take (or of `take`, opened first).
    Rerecord { take: Option<Box<Take>>, channels: Channels },
    /// Take the take off the timeline (Esc).
    StopPlayback,
    /// The page's take list (IndexedDB) changed.
    TakeList(Vec<TakeEntry>),
    /// Replace the cameras with these views (a comparison under one input).
    Compare(Vec<(String, Params)>),
    /// Open a lesson (already validated) at `step`; `source` is its URL (or `builtin`), for links.
    OpenLesson { lesson: Box<physcam_core::lesson::Lesson>, step: usize, source: Option<String> },
    /// A lesson that could not be read: show the message.
    LessonError(String),
    /// Go to a step of the open lesson.
    LessonStep(usize),
    /// Set the UI scale (1..=2.5).
    SetUiScale(f32),
    /// Put every camera at a viewpoint.
    GoToViewpoint(String),
    /// Show this overview.
    SetOverview(physcam_core::Overview),
    /// The phone's motion sensors.
    Motion(MotionEvent),
    /// Test hook: panic inside the app, to check the panic overlay.
    Panic,
}

/// What the page's motion source reports.
pub enum MotionEvent {
    /// The source on or off.
    On(bool),
    /// A `deviceorientation` reading at the screen's angle (degrees), at a time (s, page clock).
    Reading(physcam_input::motion::Attitude, f64, f64),
    /// `devicemotion`'s rotation rate, °/s.
    Rate([f64; 3]),
    /// Readings stopped (the page was hidden).
    Stop,
    /// The current attitude becomes neutral.
    Recentre,
    /// A message to show.
    Message(String),
}

impl MotionEvent {
    /// Carries the event out on the session.
    pub fn apply(self, session: &mut physcam_core::Session) {
        match self {
            MotionEvent::On(on) => session.set_motion(on),
            MotionEvent::Reading(attitude, angle, time) => session.motion_reading(attitude, angle, time),
            MotionEvent::Rate(rate) => session.live.motion.rate = Some(rate),
            MotionEvent::Stop => session.live.motion.stop(),
            MotionEvent::Recentre => session.live.motion.recentre(),
            MotionEvent::Message(text) => session.post(physcam_core::Level::Error, text),
        }
    }
}

/// The app's state as the page reads it: JSON of the typed values in `physcam_core::page`, ready
/// for `JSON.parse`.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// `state()`: a `PageState`.
    pub state: String,
    /// `params()`: the parameter document.
    pub params: String,
    /// `shareUrl()`: the whole link, built by the session.
    pub share_url: String,
    /// `stats()`: a `PageStats`.
    pub stats: String,
    /// `messages()`: `PageMessage`s, newest last.
    pub messages: String,
    /// The rendering backend once known: `webgpu` or `webgl2`.
    pub backend: Option<String>,
    /// Frames rendered.
    pub frames: u64,
    /// `playback()`: a `PagePlayback`.
    pub playback: String,
    /// The current take's document, refreshed when it changes.
    pub take: String,
    /// Which take `take` holds (the session's serial).
    pub take_serial: u64,
    /// `cameras()`: `PageCamera`s.
    pub cameras: String,
    /// `viewpoints()`: the session's viewpoints.
    pub viewpoints: String,
    /// `lessonState()`: a `PageLesson`, or `null`.
    pub lesson: String,
    /// The UI scale in use.
    pub ui_scale: f32,
    /// `panes()`: where each view is, `PanePlace`s.
    pub panes: String,
    /// `layout()`: where the panel and its button are, a `PageLayout`.
    pub layout: String,
    /// `motion()`'s Rust half: a `PageMotion`.
    pub motion: String,
}

/// A take kept in the browser (IndexedDB), as the page lists it.
#[derive(Clone, Debug, Default, PartialEq, serde::Deserialize)]
pub struct TakeEntry {
    /// The store's key.
    pub id: String,
    /// Its name.
    pub name: String,
    /// Its length, s.
    pub duration: f64,
    /// First pass plus re-recordings.
    pub layers: u32,
}

/// The shared mailbox.
#[derive(Default)]
pub struct Bridge {
    /// Requests waiting for the next frame.
    pub commands: Vec<Command>,
    /// The latest published state.
    pub snapshot: Snapshot,
}

/// A handle both sides hold.
pub type BridgeHandle = Rc<RefCell<Bridge>>;
