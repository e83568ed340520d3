//! One camera of a session: a rig with its own parameter set, a name, whether it follows the live
//! input, and its recent history for the plots.

use physcam_dynamics::{DistanceField, Drive, PRESETS, Params};

use crate::history::{History, Sample};
use crate::overview::Trail;
use crate::rig::Rig;

/// Seconds of history kept for the plots (their longest window).
pub const HISTORY_S: f64 = 60.0;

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
    /// Where it has been (world m), for the overview.
    pub trail: Trail,
}

impl Camera {
    /// A camera at rest with `params`, labelled with its preset when it is one.
    #[must_use]
    pub fn new(id: CameraId, name: String, rig: Rig) -> Self {
        let preset = matching_preset(&rig.params);
        Self { id, name, rig, preset, live: true, history: History::new(HISTORY_S), last_drive: Drive::IDLE, trail: Trail::default() }
    }

    /// Steps one displayed frame under `drive` and records a history sample and a trail point at
    /// session time `now`.
    pub fn advance(&mut self, drive: &Drive, frame_dt: f64, scene: &dyn DistanceField, now: f64) {
        self.rig.advance(drive, frame_dt, scene);
        self.last_drive = *drive;
        self.record_sample(drive, now);
    }

    /// Adds a plot sample and a trail point of the rig's state now under `drive`, at session
    /// time `now` (the plots run on the session's clock, so a reset does not clear them).
    pub fn record_sample(&mut self, drive: &Drive, now: f64) {
        let jump = self.rig.take_jump();
        let s = self.rig.state();
        let scale = self.rig.scale();
        let p = &self.rig.params;
        let body_v = s.orientation.inverse() * s.linear_velocity;
        let mut spring = [0.0; 3];
        let mut friction = [0.0; 3];
        let mut deflection = [0.0; 3];
        for i in 0..3 {
            if s.static_mask & (1 << i) != 0 && !p.locks.linear[i] {
                spring[i] = -(p.linear.spring[i] * s.linear_deflection[i] + p.linear.damping[i] * body_v[i]);
                deflection[i] = s.linear_deflection[i] * scale;
            } else if s.static_mask & (1 << i) == 0 {
                let brake = if drive.brake { p.brake } else { 1.0 };
                friction[i] = -p.linear.viscous[i] * brake * body_v[i];
            }
        }
        self.history.push(Sample {
            t: now,
            force: drive.wrench.force.to_array(),
            torque: drive.wrench.torque.to_array(),
            velocity: (body_v * scale).to_array(),
            speed: s.linear_velocity.length() * scale,
            spring,
            friction,
            deflection,
            angular_velocity: s.angular_velocity.to_array(),
            static_mask: s.static_mask,
            jump,
        });
        if jump {
            self.trail.break_here();
        }
        self.trail.push(now, s.position * scale);
    }

    /// Replaces the parameters; `preset` names them when they are a preset's. Marked on the
    /// plots at session time `now`.
    pub fn set_params(&mut self, params: Params, preset: Option<&'static str>, now: f64) {
        self.rig.params = params;
        self.preset = preset;
        self.history.mark(now, preset.unwrap_or("custom"));
    }
}

/// The preset whose parameters are exactly `params`, if any (so a shared `rail` arrives as `rail`).
#[must_use]
pub fn matching_preset(params: &Params) -> Option<&'static str> {
    PRESETS.iter().find(|p| (p.build)() == *params).map(|p| p.name)
}
