//! The camera in the viewer's loop.
//!
//! The physics runs in *rig units*: the scene is scaled so that its bounding box is about
//! [`REFERENCE_SCENE_SIZE_M`] across, whatever its real size, so one parameter set flies a 1 cm part
//! and a 1 km terrain alike. World position = rig position × [`Rig::scale`]. Forces, thresholds,
//! springs and field distances are all felt at the reference size.

use glam::{DQuat, DVec3};
use physcam_dynamics::replay::InputRow;
use physcam_dynamics::{CameraState, DEFAULT_STEP, DistanceField, Drive, FixedStepper, Params, ScaledField};

/// The scene size (bounding-box diagonal, m) at which parameters are felt as written.
pub const REFERENCE_SCENE_SIZE_M: f64 = 20.0;

/// An input stream being recorded: where the camera was when it started, and the drives since, with
/// times relative to the start (as `camsim run --start … --input …` reads them).
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The physics state (rig units) when recording began.
    pub start: CameraState,
    /// Each change of drive, time from the start (s).
    pub rows: Vec<InputRow>,
}

impl Recording {
    /// The `--start` argument for camsim: `px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz` (rig units).
    #[must_use]
    pub fn start_arg(&self) -> String {
        let s = &self.start;
        let (p, q, v, w) = (s.position, s.orientation, s.linear_velocity, s.angular_velocity);
        [p.x, p.y, p.z, q.w, q.x, q.y, q.z, v.x, v.y, v.z, w.x, w.y, w.z].map(|x| format!("{x:?}")).join(",")
    }
}

/// The camera, its parameters and where it starts.
#[derive(Clone, Debug)]
pub struct Rig {
    /// The parameter set in use.
    pub params: Params,
    stepper: FixedStepper,
    scale: f64,
    home: CameraState,
    recording: Option<Recording>,
    last_drive: Option<Drive>,
}

impl Default for Rig {
    fn default() -> Self {
        Self::new(Params::default())
    }
}

impl Rig {
    /// A rig at the origin with unit scale.
    #[must_use]
    pub fn new(params: Params) -> Self {
        let home = CameraState::at_rest(DVec3::new(0.0, 1.6, 8.0), DQuat::IDENTITY);
        Self { params, stepper: FixedStepper::new(home, DEFAULT_STEP), scale: 1.0, home, recording: None, last_drive: None }
    }

    /// Metres of world per rig metre.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Fits the rig to a scene of `diagonal_m` and moves home to `eye` looking at `target` (world
    /// metres), then resets the camera there.
    pub fn fit_scene(&mut self, diagonal_m: f64, eye: DVec3, target: DVec3) {
        self.scale = if diagonal_m.is_finite() && diagonal_m > 0.0 { (diagonal_m / REFERENCE_SCENE_SIZE_M).clamp(1e-4, 1e4) } else { 1.0 };
        let look = look_at(eye, target);
        self.home = CameraState::at_rest(eye / self.scale, look);
        self.reset();
    }

    /// Puts the camera back home, at rest.
    pub fn reset(&mut self) {
        self.stepper.reset(self.home);
    }

    /// Advances one displayed frame. Returns the physics steps taken.
    pub fn advance(&mut self, drive: &Drive, frame_dt: f64, scene: &dyn DistanceField) -> u32 {
        let scaled = ScaledField { scene, scale: self.scale };
        let recording = &mut self.recording;
        let last = &mut self.last_drive;
        self.stepper.advance(&self.params, drive, frame_dt, &scaled, |_, s| {
            if let Some(r) = recording.as_mut()
                && *last != Some(*drive)
            {
                r.rows.push(InputRow { t: s.time - r.start.time, drive: *drive });
                *last = Some(*drive);
            }
        })
    }

    /// The physics state in rig units.
    #[must_use]
    pub fn state(&self) -> &CameraState {
        self.stepper.state()
    }

    /// The displayed (interpolated) state in world metres.
    #[must_use]
    pub fn display_world(&self) -> CameraState {
        self.to_world(self.stepper.display())
    }

    /// The latest physics state in world metres.
    #[must_use]
    pub fn state_world(&self) -> CameraState {
        self.to_world(*self.stepper.state())
    }

    fn to_world(&self, mut s: CameraState) -> CameraState {
        s.position *= self.scale;
        s.linear_velocity *= self.scale;
        s.linear_deflection *= self.scale;
        s.linear_rest = s.linear_rest.map(|p| p * self.scale);
        s
    }

    /// Starts recording the input stream (time-stamped drives in rig units), from the next step.
    pub fn start_recording(&mut self) {
        self.recording = Some(Recording { start: *self.stepper.state(), rows: Vec::new() });
        self.last_drive = None;
    }

    /// Whether a recording is running.
    #[must_use]
    pub fn is_recording(&self) -> bool {
        self.recording.is_some()
    }

    /// Stops recording; returns it, the stream closed by a row at the current time (the end).
    pub fn stop_recording(&mut self) -> Option<Recording> {
        let mut r = self.recording.take()?;
        r.rows.push(InputRow { t: self.stepper.state().time - r.start.time, drive: Drive::IDLE });
        Some(r)
    }
}

/// The orientation that looks from `eye` toward `target` with +y up (body −z forward).
#[must_use]
pub fn look_at(eye: DVec3, target: DVec3) -> DQuat {
    let forward = (target - eye).try_normalize().unwrap_or(DVec3::NEG_Z);
    let right = forward.cross(DVec3::Y).try_normalize().unwrap_or(DVec3::X);
    let up = right.cross(forward);
    DQuat::from_mat3(&glam::DMat3::from_cols(right, up, -forward)).normalize()
}
