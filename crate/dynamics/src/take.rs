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

use crate::document::kind;
use crate::params::Params;
use crate::state::{CameraState, Drive, MAX_DRIVE};
use crate::step::{DistanceField, PreparedStep};

/// The take document version this build reads and writes.
pub const VERSION: u64 = 1;

/// Steps between kept replay states: a seek replays at most this many steps per layer.
pub const CHECKPOINT: u64 = 256;

/// Most steps a take may hold (10 minutes at 120 Hz is 72 000; this is a day at 120 Hz).
pub const MAX_STEPS: u64 = 10_368_000;

/// Most layers (the first pass and its re-recordings).
pub const MAX_LAYERS: usize = 16;

/// Why a take document was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TakeError {
    /// The key path, e.g. `path.samples[3]`; empty for the document as a whole.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TakeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.key.is_empty() { write!(f, "{}", self.message) } else { write!(f, "`{}` {}", self.key, self.message) }
    }
}

impl std::error::Error for TakeError {}

fn err(key: impl Into<String>, message: impl Into<String>) -> TakeError {
    TakeError { key: key.into(), message: message.into() }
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
                            crate::text::quote(other),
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

/// A drive that holds from step `step` on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveChange {
    /// The first step it drives.
    pub step: u64,
    /// Force, torque and brake.
    pub drive: Drive,
}

/// One pass of recording.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// What it drives ([`Channels::ALL`] for the first pass).
    pub channels: Channels,
    /// The parameter set its camera ran with.
    pub params: Params,
    /// Its drives, by strictly increasing step (idle before the first).
    pub drives: Vec<DriveChange>,
}

impl Layer {
    /// The drive at step `k`.
    #[must_use]
    pub fn drive_at(&self, k: u64) -> Drive {
        match self.drives.partition_point(|d| d.step <= k) {
            0 => Drive::IDLE,
            n => self.drives[n - 1].drive,
        }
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

// ---- composing layers ----------------------------------------------------------------------

/// Yaw (about world +y), pitch (about the turned x) and roll (about the turned z) of `q`, the
/// order of a pan–tilt head: `q = Ry(yaw) Rx(pitch) Rz(roll)`.
#[must_use]
pub fn yaw_pitch_roll(q: DQuat) -> [f64; 3] {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    // Rotation matrix entries of Ry Rx Rz: m12 = −sin(pitch); m02 = sin(yaw) cos(pitch), m22 =
    // cos(yaw) cos(pitch); m10 = cos(pitch) sin(roll), m11 = cos(pitch) cos(roll).
    let m12 = 2.0 * (y * z - w * x);
    let pitch = crate::math::atan2(-m12, (1.0 - m12 * m12).max(0.0).sqrt());
    let yaw = crate::math::atan2(2.0 * (x * z + w * y), 1.0 - 2.0 * (x * x + y * y));
    let roll = crate::math::atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z));
    [yaw, pitch, roll]
}

/// The orientation of [`yaw_pitch_roll`] angles.
#[must_use]
pub fn from_yaw_pitch_roll([yaw, pitch, roll]: [f64; 3]) -> DQuat {
    let half = |a: f64| crate::math::sin_cos(0.5 * a);
    let ((sy, cy), (sp, cp), (sr, cr)) = (half(yaw), half(pitch), half(roll));
    let qy = DQuat::from_xyzw(0.0, sy, 0.0, cy);
    let qp = DQuat::from_xyzw(sp, 0.0, 0.0, cp);
    let qr = DQuat::from_xyzw(0.0, 0.0, sr, cr);
    qy * qp * qr
}

/// The state whose `channels` come from `own` (a layer's camera after its step) and whose other
/// channels are `below`'s (the layer underneath), bit for bit. The mount's state (spring rests,
/// deflections, static bits) and the velocities of a group with any chosen channel are `own`'s.
#[must_use]
pub fn compose(below: &CameraState, own: &CameraState, channels: Channels) -> CameraState {
    if channels == Channels::ALL {
        return *own;
    }
    let mut c = *below;
    let linear = channels.0 & Channels::POSITION.0;
    if linear != 0 {
        for i in 0..3 {
            if channels.has(i) {
                c.position[i] = own.position[i];
                c.linear_velocity[i] = own.linear_velocity[i];
            }
        }
        c.linear_deflection = own.linear_deflection;
        c.linear_rest = own.linear_rest;
        c.static_mask = (c.static_mask & !0b111) | (own.static_mask & 0b111);
        c.rest_mask = (c.rest_mask & !0b111) | (own.rest_mask & 0b111);
    }
    let angular = channels.0 & Channels::ORIENTATION.0;
    if angular != 0 {
        c.orientation = if angular == Channels::ORIENTATION.0 {
            own.orientation
        } else {
            let (b, o) = (yaw_pitch_roll(below.orientation), yaw_pitch_roll(own.orientation));
            from_yaw_pitch_roll([0, 1, 2].map(|i| if channels.has(3 + i) { o[i] } else { b[i] }))
        };
        c.angular_velocity = own.angular_velocity;
        c.angular_deflection = own.angular_deflection;
        c.angular_rest = own.angular_rest;
        c.static_mask = (c.static_mask & !0b111_000) | (own.static_mask & 0b111_000);
        c.rest_mask = (c.rest_mask & !0b111_000) | (own.rest_mask & 0b111_000);
    }
    c
}

// ---- replaying -----------------------------------------------------------------------------

/// One layer's stepping: its prepared coefficients for the last step length seen.
#[derive(Clone, Debug)]
struct LayerStepper {
    prepared: PreparedStep,
}

impl LayerStepper {
    fn new(params: &Params, dt: f64) -> Self {
        Self { prepared: PreparedStep::new(params, dt) }
    }

    /// The step the viewer's [`crate::FixedStepper`] takes (a prepared step gives the one-shot
    /// step's bits, so the paper's per-frame steps replay too).
    fn step(&mut self, params: &Params, state: &mut CameraState, drive: &Drive, dt: f64, scene: &dyn DistanceField) {
        if self.prepared.dt() != dt {
            self.prepared = PreparedStep::new(params, dt);
        }
        self.prepared.step_in_place(state, drive, scene);
    }
}

/// Replays a take step by step: every layer's state at step `k`, with kept states every
/// [`CHECKPOINT`] steps so that any step is reached by at most that many steps per layer.
#[derive(Clone, Debug)]
pub struct Player {
    step: u64,
    /// Each layer's composed state at `step`.
    states: Vec<CameraState>,
    steppers: Vec<LayerStepper>,
    checkpoints: Vec<Vec<CameraState>>,
    /// Time from the start at each step 0..=count.
    times: Vec<f64>,
}

impl Player {
    /// A player at step 0 of `take`; the kept states are filled as it goes, or at once by
    /// [`Player::prepare`].
    #[must_use]
    pub fn new(take: &Take) -> Self {
        let dt0 = if take.steps.count() > 0 { take.steps.dt(0) } else { crate::DEFAULT_STEP };
        let start = plus_zero_state(&take.start);
        // The step adds each dt to the state's time; the same sums give every step's time.
        let mut time = start.time;
        let mut times = Vec::with_capacity(take.steps.count() as usize + 1);
        times.push(0.0);
        for k in 0..take.steps.count() {
            time += take.steps.dt(k);
            times.push(time - start.time);
        }
        Self {
            step: 0,
            states: vec![start; take.layers.len()],
            steppers: take.layers.iter().map(|l| LayerStepper::new(&l.params, dt0)).collect(),
            checkpoints: vec![vec![start; take.layers.len()]],
            times,
        }
    }

    /// The step the player is at.
    #[must_use]
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The top layer's state now (the take's camera), rig units.
    #[must_use]
    pub fn state(&self) -> &CameraState {
        self.states.last().expect("a take has a layer")
    }

    /// Layer `i`'s composed state now.
    #[must_use]
    pub fn layer_state(&self, i: usize) -> &CameraState {
        &self.states[i]
    }

    /// Time from the start at step `k`.
    #[must_use]
    pub fn time_at(&self, k: u64) -> f64 {
        self.times.get(k as usize).copied().unwrap_or(f64::NAN)
    }

    /// The last step at or before `t` seconds from the start.
    #[must_use]
    pub fn step_at(&self, t: f64) -> u64 {
        (self.times.partition_point(|&x| x <= t).max(1) - 1) as u64
    }

    /// Advances one step; `top_drive` replaces the top layer's drive (a re-recording's live input).
    pub fn advance(&mut self, take: &Take, scene: &dyn DistanceField, top_drive: Option<Drive>) {
        let k = self.step;
        let dt = take.steps.dt(k);
        let top = take.layers.len() - 1;
        for (i, layer) in take.layers.iter().enumerate() {
            let drive = match top_drive {
                Some(d) if i == top => d,
                _ => layer.drive_at(k),
            };
            let mut own = self.states[i];
            self.steppers[i].step(&layer.params, &mut own, &drive, dt, scene);
            self.states[i] = if i == 0 { own } else { compose(&self.states[i - 1], &own, layer.channels) };
        }
        self.step = k + 1;
        if self.step.is_multiple_of(CHECKPOINT) && self.checkpoints.len() as u64 == self.step / CHECKPOINT {
            self.checkpoints.push(self.states.clone());
        }
    }

    /// Goes to step `k` (clamped to the take's end) from the nearest kept state at or before it.
    pub fn seek(&mut self, take: &Take, scene: &dyn DistanceField, k: u64) {
        let k = k.min(take.steps.count());
        if k < self.step || k - self.step > CHECKPOINT {
            let c = ((k / CHECKPOINT) as usize).min(self.checkpoints.len() - 1);
            self.states.clone_from(&self.checkpoints[c]);
            self.step = c as u64 * CHECKPOINT;
        }
        while self.step < k {
            self.advance(take, scene, None);
        }
    }

    /// Replays the whole take once, keeping states and step times, and returns to step 0.
    pub fn prepare(&mut self, take: &Take, scene: &dyn DistanceField) {
        self.seek(take, scene, take.steps.count());
        self.seek(take, scene, 0);
    }

    /// The path sample of the top layer's state now.
    #[must_use]
    pub fn sample(&self, take: &Take) -> PathSample {
        let s = self.state();
        PathSample { t: self.time_at(self.step), position: s.position * take.scene.scale, orientation: s.orientation }
    }
}

impl Take {
    /// Duration, s (the sum of the steps, as the player adds them).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.path.last().map_or(0.0, |s| s.t)
    }

    /// Whether step `k` carries a path sample.
    #[must_use]
    pub fn is_sample_step(&self, k: u64) -> bool {
        k.is_multiple_of(self.every.max(1)) || k == self.steps.count()
    }

    /// The path from the start state and the drives (in `scene`, rig units, for the viscosity
    /// field), every `every` steps and at the end.
    #[must_use]
    pub fn recompute(&self, scene: &dyn DistanceField) -> Vec<PathSample> {
        let mut player = Player::new(self);
        let mut path = vec![player.sample(self)];
        for k in 1..=self.steps.count() {
            player.advance(self, scene, None);
            if self.is_sample_step(k) {
                path.push(player.sample(self));
            }
        }
        path
    }

    /// Sets the path to the recomputation.
    pub fn recompute_path(&mut self, scene: &dyn DistanceField) {
        self.path = self.recompute(scene);
    }

    /// `Ok` when the stored path equals its recomputation to the bit (a zero's sign aside); else
    /// the first sample that differs.
    ///
    /// # Errors
    /// The first differing sample.
    pub fn verify(&self, scene: &dyn DistanceField) -> Result<(), Box<Mismatch>> {
        let computed = self.recompute(scene);
        let n = computed.len().max(self.path.len());
        match (0..n).find(|&i| match (self.path.get(i), computed.get(i)) {
            (Some(a), Some(b)) => !same_sample(a, b),
            _ => true,
        }) {
            None => Ok(()),
            Some(index) => Err(Box::new(Mismatch { index, stored: self.path.get(index).copied(), computed: computed.get(index).copied() })),
        }
    }

    /// Whether any layer needs the scene (the viscosity field reads distances to it, the floor its
    /// ground).
    #[must_use]
    pub fn needs_scene(&self) -> bool {
        self.layers.iter().any(|l| l.params.field.enabled || l.params.floor)
    }
}

// ---- recording -----------------------------------------------------------------------------

/// A first pass being recorded: the start, every step's length and the drives as they change.
/// Feed it each physics step before it is taken ([`crate::FixedStepper::advance`]'s `on_step`).
#[derive(Clone, Debug)]
pub struct Recorder {
    start: CameraState,
    params: Params,
    dts: Vec<f64>,
    drives: Vec<DriveChange>,
}

impl Recorder {
    /// Starts at `start` (made +0 where −0: start the live camera from [`Recorder::start`] too)
    /// with `params`.
    #[must_use]
    pub fn new(start: &CameraState, params: &Params) -> Self {
        Self { start: plus_zero_state(start), params: params.clone(), dts: Vec::new(), drives: Vec::new() }
    }

    /// The state it starts from.
    #[must_use]
    pub fn start(&self) -> &CameraState {
        &self.start
    }

    /// The parameters it records under (a change ends the take).
    #[must_use]
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Steps recorded.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.dts.len() as u64
    }

    /// Seconds recorded.
    #[must_use]
    pub fn seconds(&self) -> f64 {
        self.dts.iter().sum()
    }

    /// Records one step of `dt` seconds under `drive` (made +0 where −0, as the document keeps it:
    /// step with [`plus_zero_drive`] too).
    pub fn step(&mut self, dt: f64, drive: &Drive) {
        let drive = plus_zero_drive(drive);
        let k = self.dts.len() as u64;
        if self.drives.last().map_or(drive != Drive::IDLE, |d| d.drive != drive) {
            self.drives.push(DriveChange { step: k, drive });
        }
        self.dts.push(dt);
    }

    /// The take: its path replayed from the start in `field_scene` (rig units), sampled about 30
    /// times a second.
    #[must_use]
    pub fn finish(self, name: String, gains: BTreeMap<String, f64>, scene: SceneRef, field_scene: &dyn DistanceField) -> Take {
        let first = self.dts.first().copied().unwrap_or(crate::DEFAULT_STEP);
        let steps = if self.dts.iter().all(|&d| d.to_bits() == first.to_bits()) {
            Steps::Constant { dt: first, count: self.dts.len() as u64 }
        } else {
            Steps::Each(self.dts)
        };
        let every = ((1.0 / 30.0) / first).round().max(1.0) as u64;
        let layers = vec![Layer { channels: Channels::ALL, params: self.params, drives: self.drives }];
        let mut take = Take { name, gains, scene, start: self.start, steps, layers, every, path: Vec::new() };
        take.recompute_path(field_scene);
        take
    }
}

/// A re-recording in progress: a new layer over `take`, stepped in lockstep with its steps.
#[derive(Clone, Debug)]
pub struct Overdub {
    /// The take with the new layer on top (its drives grow as it records).
    pub take: Take,
    /// The player, at the step reached.
    pub player: Player,
}

impl Overdub {
    /// Starts re-recording `channels` of `take` with `params`, from its first step.
    #[must_use]
    pub fn new(take: &Take, channels: Channels, params: &Params) -> Self {
        let mut take = take.clone();
        take.layers.push(Layer { channels, params: params.clone(), drives: Vec::new() });
        // Not prepared: the new layer's drives arrive as it plays, so states kept now would be stale.
        let player = Player::new(&take);
        Self { take, player }
    }

    /// Whether the take's end is reached.
    #[must_use]
    pub fn at_end(&self) -> bool {
        self.player.step() >= self.take.steps.count()
    }

    /// Takes the next step with the live `drive` for the new layer.
    pub fn step(&mut self, drive: &Drive, scene: &dyn DistanceField) {
        if self.at_end() {
            return;
        }
        let drive = plus_zero_drive(drive);
        let k = self.player.step();
        let layer = self.take.layers.last_mut().expect("the new layer");
        if layer.drives.last().map_or(drive != Drive::IDLE, |d| d.drive != drive) {
            layer.drives.push(DriveChange { step: k, drive });
        }
        self.player.advance(&self.take, scene, None);
    }

    /// The new take: the rest of the pass (if stopped early) idle, the path recomputed.
    #[must_use]
    pub fn finish(mut self, scene: &dyn DistanceField) -> Take {
        let k = self.player.step();
        let layer = self.take.layers.last_mut().expect("the new layer");
        if k < self.take.steps.count() && layer.drives.last().is_some_and(|d| d.drive != Drive::IDLE) {
            layer.drives.push(DriveChange { step: k, drive: Drive::IDLE });
        }
        self.take.recompute_path(scene);
        self.take
    }
}

impl Take {
    /// The take without its last re-recording, its path recomputed; `None` for a first pass.
    #[must_use]
    pub fn undo_layer(&self, scene: &dyn DistanceField) -> Option<Self> {
        if self.layers.len() < 2 {
            return None;
        }
        let mut t = self.clone();
        t.layers.pop();
        t.recompute_path(scene);
        Some(t)
    }

    /// The path as CSV: `t,px,py,pz,qw,qx,qy,qz`, world metres, every sample.
    #[must_use]
    pub fn path_csv(&self) -> String {
        let mut out = String::from("t,px,py,pz,qw,qx,qy,qz\n");
        for s in &self.path {
            let v = s.values().map(plus_zero);
            out.push_str(&format!("{},{},{},{},{},{},{},{}\n", v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]));
        }
        out
    }
}

// ---- the document --------------------------------------------------------------------------

fn num(x: f64) -> Value {
    json!(plus_zero(x))
}

fn vec_value(v: DVec3) -> Value {
    json!([num(v.x), num(v.y), num(v.z)])
}

fn quat_value(q: DQuat) -> Value {
    json!([num(q.w), num(q.x), num(q.y), num(q.z)])
}

fn drives_value(drives: &[DriveChange]) -> Value {
    drives
        .iter()
        .map(|d| {
            let (f, t) = (d.drive.wrench.force, d.drive.wrench.torque);
            json!([d.step, num(f.x), num(f.y), num(f.z), num(t.x), num(t.y), num(t.z), u8::from(d.drive.brake)])
        })
        .collect()
}

fn state_value(s: &CameraState) -> Value {
    json!({
        "time": num(s.time),
        "position": vec_value(s.position),
        "orientation": quat_value(s.orientation),
        "velocity": vec_value(s.linear_velocity),
        "angular_velocity": vec_value(s.angular_velocity),
        "linear_deflection": vec_value(s.linear_deflection),
        "angular_deflection": vec_value(s.angular_deflection),
        "static_mask": s.static_mask,
        "linear_rest": s.linear_rest.iter().map(|v| vec_value(*v)).collect::<Vec<_>>(),
        "angular_rest": s.angular_rest.iter().map(|q| quat_value(*q)).collect::<Vec<_>>(),
        "rest_mask": s.rest_mask,
    })
}

impl Take {
    /// The document as JSON.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let steps = match &self.steps {
            Steps::Constant { dt, count } => json!({ "dt": num(*dt), "count": count }),
            Steps::Each(v) => json!({ "each": v.iter().map(|x| num(*x)).collect::<Vec<_>>() }),
        };
        let layers: Vec<Value> = self.layers[1..]
            .iter()
            .map(|l| json!({ "channels": l.channels.names(), "params": l.params.to_value(), "drives": drives_value(&l.drives) }))
            .collect();
        let samples: Vec<Value> = self.path.iter().map(|s| Value::Array(s.values().iter().map(|x| num(*x)).collect())).collect();
        json!({
            "take": VERSION,
            "name": self.name,
            "params": self.layers[0].params.to_value(),
            "gains": self.gains,
            "scene": { "name": self.scene.name, "url": self.scene.url, "scale": num(self.scene.scale) },
            "start": state_value(&self.start),
            "steps": steps,
            "drives": drives_value(&self.layers[0].drives),
            "layers": layers,
            "path": { "every": self.every, "samples": samples },
        })
    }

    /// The document as JSON text.
    #[must_use]
    pub fn to_json(&self) -> String {
        self.to_value().to_string()
    }

    /// Reads a take document.
    ///
    /// # Errors
    /// Not JSON, not a take, a newer version, an unknown key, a wrong type, a number that is not
    /// finite or out of range, or lengths that do not agree; the error names the key.
    pub fn from_json(text: &str) -> Result<Self, TakeError> {
        let value: Value = serde_json::from_str(text).map_err(|e| err("", format!("This is not a take: it is not valid JSON ({e}).")))?;
        Self::from_value(&value)
    }

    /// Reads a take document already parsed. See [`Take::from_json`].
    ///
    /// # Errors
    /// As [`Take::from_json`].
    pub fn from_value(value: &Value) -> Result<Self, TakeError> {
        let top = value.as_object().ok_or_else(|| err("", "This is not a take: the document is not a JSON object."))?;
        let version = top.get("take").ok_or_else(|| err("", "This is not a take: it has no `take` version key."))?;
        match version.as_u64() {
            Some(VERSION) => {}
            Some(v) if v > VERSION => {
                return Err(err("take", format!("is version {v}, newer than this physcam reads ({VERSION}); update physcam")));
            }
            _ => return Err(err("take", format!("must be the version number {VERSION}, got {version}"))),
        }
        known(top, "", &["take", "name", "params", "gains", "scene", "start", "steps", "drives", "layers", "path"])?;
        let name = match top.get("name") {
            None => String::new(),
            Some(v) => v.as_str().ok_or_else(|| err("name", "must be a string"))?.to_owned(),
        };
        let params = Params::from_value(field(top, "", "params")?).map_err(|e| err(key("params", &e.path), e.message))?;
        let gains = match top.get("gains") {
            None => BTreeMap::new(),
            Some(v) => {
                let map = v.as_object().ok_or_else(|| err("gains", "must be an object of numbers"))?;
                let mut g = BTreeMap::new();
                for (k, v) in map {
                    g.insert(k.clone(), number(v, &format!("gains.{k}"), 0.0, 1e6)?);
                }
                g
            }
        };
        let scene = read_scene(field(top, "", "scene")?)?;
        let start = read_state(field(top, "", "start")?)?;
        let steps = read_steps(field(top, "", "steps")?)?;
        let count = steps.count();
        let mut layers = vec![Layer { channels: Channels::ALL, params, drives: read_drives(field(top, "", "drives")?, "drives", count)? }];
        if let Some(extra) = top.get("layers") {
            let list = extra.as_array().ok_or_else(|| err("layers", "must be an array"))?;
            if list.len() + 1 > MAX_LAYERS {
                return Err(err("layers", format!("holds {} re-recordings; at most {} are allowed", list.len(), MAX_LAYERS - 1)));
            }
            for (i, l) in list.iter().enumerate() {
                let at = format!("layers[{i}]");
                let obj = l.as_object().ok_or_else(|| err(&at, "must be an object"))?;
                known(obj, &at, &["channels", "params", "drives"])?;
                let names =
                    field(obj, &at, "channels")?.as_array().ok_or_else(|| err(format!("{at}.channels"), "must be an array of names"))?;
                let names: Vec<&str> = names
                    .iter()
                    .map(|n| n.as_str().ok_or_else(|| err(format!("{at}.channels"), "must hold names (strings)")))
                    .collect::<Result<_, _>>()?;
                let channels = Channels::parse(names).map_err(|m| err(format!("{at}.channels"), m))?;
                let params =
                    Params::from_value(field(obj, &at, "params")?).map_err(|e| err(key(&format!("{at}.params"), &e.path), e.message))?;
                let drives = read_drives(field(obj, &at, "drives")?, &format!("{at}.drives"), count)?;
                layers.push(Layer { channels, params, drives });
            }
        }
        let path = field(top, "", "path")?.as_object().ok_or_else(|| err("path", "must be an object"))?;
        known(path, "path", &["every", "samples"])?;
        let every = field(path, "path", "every")?
            .as_u64()
            .filter(|&e| e >= 1)
            .ok_or_else(|| err("path.every", "must be a whole number of steps, at least 1"))?;
        let samples = field(path, "path", "samples")?.as_array().ok_or_else(|| err("path.samples", "must be an array"))?;
        // Steps 0, every, 2·every, … and the last.
        let expected = count / every + 1 + u64::from(count % every != 0);
        if samples.len() as u64 != expected {
            return Err(err(
                "path.samples",
                format!("holds {} samples, but {count} steps sampled every {every} make {expected}", samples.len()),
            ));
        }
        let mut list = Vec::with_capacity(samples.len());
        for (i, s) in samples.iter().enumerate() {
            let at = format!("path.samples[{i}]");
            let v = s.as_array().filter(|a| a.len() == 8).ok_or_else(|| err(&at, "must be [t, px, py, pz, qw, qx, qy, qz]"))?;
            let x: Vec<f64> =
                v.iter().enumerate().map(|(j, n)| number(n, &format!("{at}[{j}]"), -f64::MAX, f64::MAX)).collect::<Result<_, _>>()?;
            list.push(PathSample {
                t: x[0],
                position: DVec3::new(x[1], x[2], x[3]),
                orientation: DQuat::from_xyzw(x[5], x[6], x[7], x[4]),
            });
        }
        Ok(Self { name, gains, scene, start, steps, layers, every, path: list })
    }
}

fn key(parent: &str, child: &str) -> String {
    match (parent.is_empty(), child.is_empty()) {
        (_, true) => parent.to_owned(),
        (true, false) => child.to_owned(),
        (false, false) => format!("{parent}.{child}"),
    }
}

fn known(map: &Map<String, Value>, at: &str, keys: &[&str]) -> Result<(), TakeError> {
    match map.keys().find(|k| !keys.contains(&k.as_str())) {
        None => Ok(()),
        Some(k) => Err(err(key(at, k), format!("is not a take key; known here: {}", keys.join(", ")))),
    }
}

fn field<'a>(map: &'a Map<String, Value>, at: &str, name: &str) -> Result<&'a Value, TakeError> {
    map.get(name).ok_or_else(|| err(key(at, name), "is missing"))
}

fn number(v: &Value, at: &str, min: f64, max: f64) -> Result<f64, TakeError> {
    let x = v.as_f64().ok_or_else(|| err(at, format!("must be a number, got {}", kind(v))))?;
    if !x.is_finite() {
        return Err(err(at, "must be a finite number"));
    }
    if !(min..=max).contains(&x) {
        return Err(err(at, format!("must be within {min}…{max}, got {x}")));
    }
    Ok(x)
}

fn numbers(v: &Value, at: &str, n: usize) -> Result<Vec<f64>, TakeError> {
    let a = v.as_array().filter(|a| a.len() == n).ok_or_else(|| err(at, format!("must be an array of {n} numbers")))?;
    a.iter().enumerate().map(|(i, x)| number(x, &format!("{at}[{i}]"), -f64::MAX, f64::MAX)).collect()
}

fn vec3(v: &Value, at: &str) -> Result<DVec3, TakeError> {
    let x = numbers(v, at, 3)?;
    Ok(DVec3::new(x[0], x[1], x[2]))
}

fn quat(v: &Value, at: &str) -> Result<DQuat, TakeError> {
    let x = numbers(v, at, 4)?;
    let q = DQuat::from_xyzw(x[1], x[2], x[3], x[0]);
    if (q.length() - 1.0).abs() > 1e-6 {
        return Err(err(at, format!("must be a unit quaternion [w, x, y, z], its length is {}", q.length())));
    }
    Ok(q)
}

fn read_scene(v: &Value) -> Result<SceneRef, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("scene", "must be an object"))?;
    known(obj, "scene", &["name", "url", "scale"])?;
    let name = obj.get("name").map_or(Some(""), Value::as_str).ok_or_else(|| err("scene.name", "must be a string"))?.to_owned();
    let url = match obj.get("url") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(err("scene.url", "must be a string or null")),
    };
    let scale = number(field(obj, "scene", "scale")?, "scene.scale", 1e-4, 1e4)?;
    Ok(SceneRef { name, url, scale })
}

fn read_state(v: &Value) -> Result<CameraState, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("start", "must be an object"))?;
    let keys = [
        "time",
        "position",
        "orientation",
        "velocity",
        "angular_velocity",
        "linear_deflection",
        "angular_deflection",
        "static_mask",
        "linear_rest",
        "angular_rest",
        "rest_mask",
    ];
    known(obj, "start", &keys)?;
    let at = |k: &str| format!("start.{k}");
    let get = |k: &str| field(obj, "start", k);
    let mask = |k: &str| -> Result<u8, TakeError> {
        get(k)?.as_u64().filter(|&m| m < 64).map(|m| m as u8).ok_or_else(|| err(at(k), "must be a whole number 0…63 (six axis bits)"))
    };
    let rests = |k: &str| -> Result<&Vec<Value>, TakeError> {
        get(k)?.as_array().filter(|a| a.len() == 3).ok_or_else(|| err(at(k), "must be an array of 3"))
    };
    let lr = rests("linear_rest")?;
    let ar = rests("angular_rest")?;
    Ok(CameraState {
        time: number(get("time")?, &at("time"), 0.0, f64::MAX)?,
        position: vec3(get("position")?, &at("position"))?,
        orientation: quat(get("orientation")?, &at("orientation"))?,
        linear_velocity: vec3(get("velocity")?, &at("velocity"))?,
        angular_velocity: vec3(get("angular_velocity")?, &at("angular_velocity"))?,
        linear_deflection: vec3(get("linear_deflection")?, &at("linear_deflection"))?,
        angular_deflection: vec3(get("angular_deflection")?, &at("angular_deflection"))?,
        static_mask: mask("static_mask")?,
        linear_rest: [vec3(&lr[0], &at("linear_rest[0]"))?, vec3(&lr[1], &at("linear_rest[1]"))?, vec3(&lr[2], &at("linear_rest[2]"))?],
        angular_rest: [quat(&ar[0], &at("angular_rest[0]"))?, quat(&ar[1], &at("angular_rest[1]"))?, quat(&ar[2], &at("angular_rest[2]"))?],
        rest_mask: mask("rest_mask")?,
    })
}

fn read_steps(v: &Value) -> Result<Steps, TakeError> {
    let obj = v.as_object().ok_or_else(|| err("steps", "must be an object: {\"dt\": s, \"count\": n} or {\"each\": [s, …]}"))?;
    let step = |x: &Value, at: &str| number(x, at, 1e-5, crate::MAX_FRAME);
    if let Some(each) = obj.get("each") {
        known(obj, "steps", &["each"])?;
        let list = each.as_array().ok_or_else(|| err("steps.each", "must be an array of step lengths (s)"))?;
        if list.len() as u64 > MAX_STEPS {
            return Err(err("steps.each", format!("holds {} steps; at most {MAX_STEPS} are allowed", list.len())));
        }
        let v: Vec<f64> = list.iter().enumerate().map(|(i, x)| step(x, &format!("steps.each[{i}]"))).collect::<Result<_, _>>()?;
        return Ok(Steps::Each(v));
    }
    known(obj, "steps", &["dt", "count"])?;
    let dt = step(field(obj, "steps", "dt")?, "steps.dt")?;
    let count = field(obj, "steps", "count")?.as_u64().ok_or_else(|| err("steps.count", "must be a whole number of steps"))?;
    if count > MAX_STEPS {
        return Err(err("steps.count", format!("is {count}; at most {MAX_STEPS} steps are allowed")));
    }
    Ok(Steps::Constant { dt, count })
}

fn read_drives(v: &Value, at: &str, count: u64) -> Result<Vec<DriveChange>, TakeError> {
    let list = v.as_array().ok_or_else(|| err(at, "must be an array of [step, fx, fy, fz, tx, ty, tz, brake]"))?;
    let mut drives: Vec<DriveChange> = Vec::with_capacity(list.len());
    for (i, d) in list.iter().enumerate() {
        let here = format!("{at}[{i}]");
        let a = d.as_array().filter(|a| a.len() == 8).ok_or_else(|| err(&here, "must be [step, fx, fy, fz, tx, ty, tz, brake]"))?;
        let step = a[0].as_u64().ok_or_else(|| err(format!("{here}[0]"), "must be a whole step number"))?;
        if step >= count.max(1) {
            return Err(err(format!("{here}[0]"), format!("is step {step}, but the take has {count} steps")));
        }
        if let Some(prev) = drives.last()
            && step <= prev.step
        {
            return Err(err(format!("{here}[0]"), format!("is step {step}, not after the previous change's {}", prev.step)));
        }
        let x: Vec<f64> = (1..7).map(|j| number(&a[j], &format!("{here}[{j}]"), -MAX_DRIVE, MAX_DRIVE)).collect::<Result<_, _>>()?;
        let brake = match &a[7] {
            Value::Number(n) if n.as_u64() == Some(0) => false,
            Value::Number(n) if n.as_u64() == Some(1) => true,
            Value::Bool(b) => *b,
            _ => return Err(err(format!("{here}[7]"), "the brake must be 0 or 1")),
        };
        let mut drive = Drive::new(DVec3::new(x[0], x[1], x[2]), DVec3::new(x[3], x[4], x[5]));
        drive.brake = brake;
        drives.push(DriveChange { step, drive });
    }
    Ok(drives)
}
