//! What the page (JavaScript API, WebHID shim, file pickers) hands to the app, and what the app
//! publishes back. The app drains [`Bridge::commands`] at the start of each frame and refreshes
//! [`Bridge::snapshot`] at the end.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::Arc;

use physcam_core::Command as SessionCommand;
use physcam_core::Viewpoint;
use physcam_core::page::{
    PageCamera, PageClassCamera, PageLayout, PageLesson, PageMessage, PageMotion, PagePlayback, PagePlot, PageRoom, PageState, PageStats,
    PanePlace,
};
use physcam_scene::Scene;

/// A request from the page: a change of the session (applied by [`physcam_core::Session::apply`])
/// or one of the shell's own (scenes, the kept takes' list, the UI scale).
#[allow(missing_docs)] // variant fields are named for what they hold
pub enum Command {
    /// A change of the session.
    Session(SessionCommand),
    /// Show a parsed scene. `url` is where it came from, if a URL.
    LoadScene { scene: Arc<Scene>, name: String, url: Option<String> },
    /// A scene failed to load; show the message (the old scene stays).
    SceneError(String),
    /// A scene load the user cancelled (or replaced by another): said as information.
    SceneCancelled(String),
    /// A load was cancelled while its scene went up to the GPU: drop that upload.
    CancelUpload,
    /// The page's take list (IndexedDB) changed.
    TakeList(Vec<TakeEntry>),
    /// Set the UI scale (1..=2.5).
    SetUiScale(f32),

    /// Test hook: panic inside the app, to check the panic overlay.
    Panic,
}

impl From<SessionCommand> for Command {
    fn from(c: SessionCommand) -> Self {
        Command::Session(c)
    }
}

/// The app's state as the page reads it: the typed values of `physcam_core::page`, handed to the
/// page as JavaScript values only when it asks (`web/mod.rs`'s `to_js`), not serialised each frame.
#[derive(Clone, Debug, Default)]
pub struct Snapshot {
    /// `state()`.
    pub state: Option<PageState>,
    /// `params()`: the parameter document.
    pub params: serde_json::Value,
    /// `shareUrl()`: the whole link, built by the session.
    pub share_url: String,
    /// `stats()`.
    pub stats: Option<PageStats>,
    /// `messages()`, newest last.
    pub messages: Vec<PageMessage>,
    /// The rendering backend once known: `webgpu` or `webgl2`.
    pub backend: Option<String>,
    /// Frames rendered.
    pub frames: u64,
    /// `playback()`.
    pub playback: Option<PagePlayback>,
    /// The current take's document, refreshed when it changes.
    pub take: String,
    /// Which take `take` holds (the session's serial).
    pub take_serial: u64,
    /// `cameras()`.
    pub cameras: Vec<PageCamera>,
    /// `viewpoints()`: the session's viewpoints.
    pub viewpoints: Vec<Viewpoint>,
    /// `lessonState()`, or `None`.
    pub lesson: Option<PageLesson>,
    /// The UI scale in use.
    pub ui_scale: f32,
    /// `panes()`: where each view is.
    pub panes: Vec<PanePlace>,
    /// `layout()`: where the panel and its button are.
    pub layout: PageLayout,
    /// `motion()`'s Rust half.
    pub motion: Option<PageMotion>,
    /// `plot()`: what the dock draws.
    pub plot: PagePlot,
    /// `room()`.
    pub room: Option<PageRoom>,
    /// `classCameras()`.
    pub class_cameras: Vec<PageClassCamera>,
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
    /// What the session has said to the room since the page last took it.
    pub room_outbox: Vec<String>,
}

/// A handle both sides hold.
pub type BridgeHandle = Rc<RefCell<Bridge>>;
