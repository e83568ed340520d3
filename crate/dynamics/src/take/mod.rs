//! Takes: a recorded flight that replays to the bit, re-recorded channel by channel (§6: "record
//! this camera motion and then edit it … re-record only the orientation information").
//!
//! A take holds the start state, the length of every physics step and, per *layer*, the parameter
//! set and the drives as they changed. Layer 0 is the first pass and drives every channel. Each
//! later layer re-records some channels (world x/y/z of the position; yaw/pitch/roll of the
//! orientation): its own copy of the camera is stepped under its own drives, and after every step
//! its chosen channels replace those of the layer below, whose other channels pass through
//! unchanged. The path is the top layer's; [`Take::recompute`] derives it again from the inputs,
//! and a take whose stored path differs from its recomputation says so ([`Take::verify`]).
//!
//! The document (`"take": 1`, JSON):
//! ```json
//! { "take": 1, "name": "over the gallery",
//!   "params": { "version": 1, … }, "gains": { "key_force": 4, … },
//!   "scene": { "name": "gallery", "url": null, "scale": 1.7 },
//!   "start": { "time": 0, "position": [0,1.6,8], "orientation": [1,0,0,0], … },
//!   "steps": { "dt": 0.008333333333333333, "count": 1200 },      // or { "each": [0.016, …] }
//!   "drives": [[0, 0,0,-4, 0,0,0, 0], [240, 0,0,0, 0,0.05,0, 0]],   // step, force, torque, brake
//!   "layers": [{ "channels": ["yaw","pitch","roll"], "params": {…}, "drives": […] }],
//!   "path": { "every": 4, "samples": [[t, px,py,pz, qw,qx,qy,qz], …] } }
//! ```
//! The start state is the physics state in rig units; the path is in world metres (rig ×
//! `scene.scale`), times from the take's start, a sample every `every` steps and at the last step.
//! Numbers are written so that they read back to the same bits; a zero's sign is not kept (JSON in
//! JavaScript drops it), so every zero is written and replayed as +0.

use std::collections::BTreeMap;
use std::fmt;

use glam::{DQuat, DVec3};
use serde_json::{Map, Value, json};

use crate::field::DistanceField;
use crate::params::Params;
use crate::reader::{DocError, DocKind};
use crate::state::{CameraState, Drive, MAX_DRIVE};
use crate::step::PreparedStep;
use crate::timeline::DriveTimeline;

mod compose;
mod document;
mod player;
mod record;

pub use self::compose::{compose, from_yaw_pitch_roll, yaw_pitch_roll};
pub use self::player::Player;
pub use self::record::{Overdub, Recorder};

/// The take document version this build reads and writes.
pub const VERSION: u64 = 1;

/// Steps between kept replay states: a seek replays at most this many steps per layer.
pub const CHECKPOINT: u64 = 256;

/// Most steps a take may hold (10 minutes at 120 Hz is 72 000; this is a day at 120 Hz).
pub const MAX_STEPS: u64 = 10_368_000;

/// Most layers (the first pass and its re-recordings).
pub const MAX_LAYERS: usize = 16;

/// Why a take document was refused: where and why (the one error type of every document).
pub type TakeError = DocError;

fn err(key: impl Into<String>, message: impl Into<String>) -> TakeError {
    DocError::new(DocKind::Take, key, message)
}

/// Which channels a layer drives: bits 0–2 world x, y, z of the position; bits 3–5 yaw (about
/// world up), pitch and roll of the orientation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Channels(pub u8);

impl Channels {
    /// Every channel (the first pass).
    pub const ALL: Self = Self(0b11_1111);
    /// The position's three.
    pub const POSITION: Self = Self(0b00_0111);
    /// The orientation's three.
    pub const ORIENTATION: Self = Self(0b11_1000);
    /// The names, bit by bit.
    pub const NAMES: [&'static str; 6] = ["x", "y", "z", "yaw", "pitch", "roll"];

    /// Whether channel `i` (0..6) is chosen.
    #[must_use]
    pub fn has(self, i: usize) -> bool {
        self.0 & (1 << i) != 0
    }

    /// The chosen channels' names.
    #[must_use]
    pub fn names(self) -> Vec<&'static str> {
        (0..6).filter(|&i| self.has(i)).map(|i| Self::NAMES[i]).collect()
    }

    /// Reads names (`x`, `y`, `z`, `yaw`, `pitch`, `roll`, or the groups `position`,
    /// `orientation`, `all`).
    ///
    /// # Errors
    /// An unknown name, or none at all.
    pub fn parse<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<Self, String> {
        let mut bits = 0;
        for name in names {
            bits |= match name {
                "position" => Self::POSITION.0,
                "orientation" => Self::ORIENTATION.0,
                "all" => Self::ALL.0,
                other => match Self::NAMES.iter().position(|n| *n == other) {
                    Some(i) => 1 << i,
                    None => {
                        return Err(format!(
                            "has an unknown channel {}; known: position, orientation, {}",
                            crate::quote::quote(other),
                            Self::NAMES.join(", ")
                        ));
                    }
                },
            };
        }
        if bits == 0 {
            Err("names no channel; choose position, orientation or some of x, y, z, yaw, pitch, roll".into())
        } else {
            Ok(Self(bits))
        }
    }
}

/// The physics step lengths of a take.
#[derive(Clone, Debug, PartialEq)]
pub enum Steps {
    /// `count` steps of `dt` seconds (the stable integrator's fixed step).
    Constant {
        /// Step, s.
        dt: f64,
        /// Number of steps.
        count: u64,
    },
    /// Each step's length (the paper's integrator steps once per displayed frame).
    Each(Vec<f64>),
}

impl Steps {
    /// Number of steps.
    #[must_use]
    pub fn count(&self) -> u64 {
        match self {
            Self::Constant { count, .. } => *count,
            Self::Each(v) => v.len() as u64,
        }
    }

    /// Step `k`'s length, s.
    #[must_use]
    pub fn dt(&self, k: u64) -> f64 {
        match self {
            Self::Constant { dt, .. } => *dt,
            Self::Each(v) => v[k as usize],
        }
    }
}

/// A drive that holds from step `at` on.
pub type DriveChange = crate::timeline::DriveChange<u64>;

/// One pass of recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// What it drives ([`Channels::ALL`] for the first pass).
    pub channels: Channels,
    /// The parameter set its camera ran with.
    pub params: Params,
    /// Its drives, by strictly increasing step (idle before the first).
    pub drives: DriveTimeline<u64>,
}

impl Layer {
    /// The drive at step `k`.
    #[must_use]
    pub fn drive_at(&self, k: u64) -> Drive {
        self.drives.drive_at(k)
    }
}

/// Where a take was recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneRef {
    /// The scene's display name.
    pub name: String,
    /// Where it was loaded from, if a URL.
    pub url: Option<String>,
    /// World metres per rig metre.
    pub scale: f64,
}

/// One sample of the camera path, world metres, time from the take's start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSample {
    /// Time, s.
    pub t: f64,
    /// Position, m.
    pub position: DVec3,
    /// Orientation (body to world).
    pub orientation: DQuat,
}

impl PathSample {
    /// The eight numbers as written: `t, px, py, pz, qw, qx, qy, qz`.
    #[must_use]
    pub fn values(&self) -> [f64; 8] {
        let (p, q) = (self.position, self.orientation);
        [self.t, p.x, p.y, p.z, q.w, q.x, q.y, q.z]
    }
}

/// A take.
#[derive(Clone, Debug, PartialEq)]
pub struct Take {
    /// Its name in the list.
    pub name: String,
    /// The input gains in force when recorded (key → value, as a share link's `gains`).
    pub gains: BTreeMap<String, f64>,
    /// Where it was recorded.
    pub scene: SceneRef,
    /// The physics state when it began (rig units).
    pub start: CameraState,
    /// Every step's length.
    pub steps: Steps,
    /// The first pass, then each re-recording.
    pub layers: Vec<Layer>,
    /// Steps between path samples.
    pub every: u64,
    /// The camera path.
    pub path: Vec<PathSample>,
}

/// Where a take's stored path and its recomputation first differ.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// The sample's index.
    pub index: usize,
    /// The stored sample, if there is one.
    pub stored: Option<PathSample>,
    /// The recomputed sample, if there is one.
    pub computed: Option<PathSample>,
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.stored, self.computed) {
            (Some(s), Some(c)) => {
                let names = ["t", "px", "py", "pz", "qw", "qx", "qy", "qz"];
                let (a, b) = (s.values(), c.values());
                let i = (0..8).find(|&i| !same(a[i], b[i])).unwrap_or(0);
                write!(f, "sample {} (t = {} s) differs: {} is {:?} recomputed, {:?} stored", self.index, s.t, names[i], b[i], a[i])
            }
            (Some(s), None) => write!(f, "sample {} (t = {} s) is stored but the recomputation ends before it", self.index, s.t),
            (None, Some(c)) => write!(f, "sample {} (t = {} s) is recomputed but the stored path ends before it", self.index, c.t),
            (None, None) => write!(f, "sample {} differs", self.index),
        }
    }
}

/// Equal to the bit, a zero's sign aside.
#[must_use]
pub fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0)
}

fn same_sample(a: &PathSample, b: &PathSample) -> bool {
    a.values().iter().zip(b.values()).all(|(x, y)| same(*x, y))
}

fn plus_zero(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

fn plus_zero3(v: DVec3) -> DVec3 {
    DVec3::new(plus_zero(v.x), plus_zero(v.y), plus_zero(v.z))
}

fn plus_zero_q(q: DQuat) -> DQuat {
    DQuat::from_xyzw(plus_zero(q.x), plus_zero(q.y), plus_zero(q.z), plus_zero(q.w))
}

/// `state` with every −0 made +0 (what its document reads back as).
#[must_use]
pub fn plus_zero_state(s: &CameraState) -> CameraState {
    CameraState {
        time: plus_zero(s.time),
        position: plus_zero3(s.position),
        orientation: plus_zero_q(s.orientation),
        linear_velocity: plus_zero3(s.linear_velocity),
        angular_velocity: plus_zero3(s.angular_velocity),
        linear_deflection: plus_zero3(s.linear_deflection),
        angular_deflection: plus_zero3(s.angular_deflection),
        static_mask: s.static_mask,
        linear_rest: s.linear_rest.map(plus_zero3),
        angular_rest: s.angular_rest.map(plus_zero_q),
        rest_mask: s.rest_mask,
    }
}

/// `drive` with every −0 made +0.
#[must_use]
pub fn plus_zero_drive(d: &Drive) -> Drive {
    let mut d = *d;
    d.wrench.force = plus_zero3(d.wrench.force);
    d.wrench.torque = plus_zero3(d.wrench.torque);
    d
}
