//! # physcam-core
//!
//! What the viewer does that needs no browser, so it is tested natively (the ruffle pattern: the web
//! shell only maps browser events to these calls):
//! - [`Rig`]: the camera in the loop: fixed steps, scene scaling, the home pose, recording.
//! - [`share`]: the parameter document, input gains and scene URL in a compact, versioned URL fragment.
//! - [`History`]: the last seconds of input and motion for the panel's plots.

pub mod history;
pub mod rig;
pub mod share;

pub use history::{History, Sample};
pub use rig::{REFERENCE_SCENE_SIZE_M, Recording, Rig};
pub use share::{ShareError, Shared};
