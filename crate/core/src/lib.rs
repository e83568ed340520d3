//! # physcam-core
//!
//! What the viewer does that needs no browser, so it is tested natively (the ruffle pattern: the web
//! shell only maps browser events to these calls):
//! - [`Session`]: the cameras, the takes, the classroom, the viewpoints, the library and the live
//!   input as sub-states, the scene and the messages; every change as a [`Command`], and the
//!   [`Event`]s the shell carries out.
//! - [`Rig`]: one camera in the loop: fixed steps, scene scaling, the home pose, recording.
//! - [`live`]: the input sources and their sum; [`share`]: the share fragment; [`page`]: what
//!   `window.physcam` returns; [`storage`]: what outlives a page load; [`History`]: the plots' data.

pub mod camera;
pub mod export;
pub mod history;
pub mod lesson;
pub mod live;
pub mod messages;
pub mod overview;
pub mod page;
pub mod panes;
pub mod playback;
pub mod rig;
pub mod room;
pub mod session;
pub mod share;
pub mod storage;
pub mod typescript;
pub mod viewpoint;

pub use camera::{Camera, CameraId, FOV_Y};
pub use history::{History, Sample};
pub use messages::{Level, Message};
pub use overview::{Overview, Trail};
pub use panes::{Pane, grid};
pub use rig::{REFERENCE_SCENE_SIZE_M, Rig};
pub use session::{
    BlendState, Cameras, Classroom, Command, Event, LecturersLesson, LecturersTake, Library, MAX_CAMERAS, PhonePairing, Routing, Session,
    Takes, Viewpoints,
};
pub use share::{ShareError, Shared, SharedView};
pub use viewpoint::Viewpoint;
