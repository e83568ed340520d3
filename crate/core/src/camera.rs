//! One camera of a session: a rig with its own parameter set, a name, whether it follows the live
//! input, and its recent history for the plots.

use physcam_dynamics::{DistanceField, Drive, PRESETS, Params};

use crate::history::{History, Sample};
use crate::rig::Rig;

/// Vertical field of view of every view, rad.
pub const FOV_Y: f32 = 1.0;

/// A camera's id, stable for the session (an index changes when a camera is removed).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CameraId(pub u32);

/// A camera of the session.
#[derive(Clone, Debug)]
pub struct Camera {
    /// Its id.
    pub id: CameraId,
    /// Its label in the panel and over its view.
    pub name: String,
    /// The body on its mount, in the viewer's loop.
    pub rig: Rig,
    /// The preset its parameters are, or `None` once edited (custom).
    pub preset: Option<&'static str>,
    /// Whether the live input (devices) drives it; a camera that does not follow receives no force.
    pub live: bool,
    /// The last seconds of its input and motion.
    pub history: History,
    /// What drove it in the last frame.
    pub last_drive: Drive,
}

impl Camera {
    /// A camera at rest with `params`, labelled with its preset when it is one.
    #[must_use]
    pub fn new(id: CameraId, name: String, rig: Rig) -> Self {
        let preset = matching_preset(&rig.params);
        Self { id, name, rig, preset, live: true, history: History::new(10.0), last_drive: Drive::IDLE }
    }

    /// Steps one displayed frame under `drive` and records a history sample.
    pub fn advance(&mut self, drive: &Drive, frame_dt: f64, scene: &dyn DistanceField) {
        self.rig.advance(drive, frame_dt, scene);
        self.last_drive = *drive;
        self.record_sample(drive);
    }

    /// Adds a plot sample of the rig's state now under `drive`.
    pub fn record_sample(&mut self, drive: &Drive) {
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
    }

    /// Replaces the parameters; `preset` names them when they are a preset's.
    pub fn set_params(&mut self, params: Params, preset: Option<&'static str>) {
        self.rig.params = params;
        self.preset = preset;
    }
}

/// The preset whose parameters are exactly `params`, if any (so a shared `rail` arrives as `rail`).
#[must_use]
pub fn matching_preset(params: &Params) -> Option<&'static str> {
    PRESETS.iter().find(|p| (p.build)() == *params).map(|p| p.name)
}
