//! The camera in the viewer's loop.
//!
//! The physics runs in *rig units*: the scene is scaled so that its bounding box is about
//! [`REFERENCE_SCENE_SIZE_M`] across, whatever its real size, so one parameter set flies a 1 cm part
//! and a 1 km terrain alike. World position = rig position × [`Rig::scale`]. Forces, thresholds,
//! springs and field distances are all felt at the reference size.

use glam::{DQuat, DVec3};
use physcam_dynamics::take::{Recorder, plus_zero_drive};
use physcam_dynamics::{CameraState, DEFAULT_STEP, DistanceField, Drive, FixedStepper, Params, ScaledField};

/// The scene size (bounding-box diagonal, m) at which parameters are felt as written.
pub const REFERENCE_SCENE_SIZE_M: f64 = 20.0;

/// The camera, its parameters and where it starts.
#[derive(Clone, Debug)]
pub struct Rig {
    /// The parameter set in use.
    pub params: Params,
    stepper: FixedStepper,
    scale: f64,
    home: CameraState,
    recorder: Option<Recorder>,
    /// A take that ended on its own (parameters changed, the camera was reset).
    ended: Option<Recorder>,
    /// The camera was put somewhere rather than moving there (placed, reset, a take's seek or
    /// loop) since the last plot sample: its plots and trail do not join across it.
    jumped: bool,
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
        Self { params, stepper: FixedStepper::new(home, DEFAULT_STEP), scale: 1.0, home, recorder: None, ended: None, jumped: false }
    }

    /// Metres of world per rig metre.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Fits the rig to a scene of `diagonal_m` and moves home to `eye` (world metres) with
    /// orientation `look`, then resets the camera there.
    pub fn fit_scene(&mut self, diagonal_m: f64, eye: DVec3, look: DQuat) {
        self.scale = if diagonal_m.is_finite() && diagonal_m > 0.0 { (diagonal_m / REFERENCE_SCENE_SIZE_M).clamp(1e-4, 1e4) } else { 1.0 };
        self.home = CameraState::at_rest(eye / self.scale, look.normalize());
        self.reset();
    }

    /// Puts the camera at `position` (world m) with `orientation`, at rest (a jump to a
    /// viewpoint; a take being recorded ends). Home stays where the scene started it.
    pub fn place(&mut self, position: DVec3, orientation: DQuat) {
        self.end_take();
        let mut s = CameraState::at_rest(position / self.scale, orientation.normalize());
        s.time = self.stepper.state().time;
        self.stepper.reset(s);
        self.jumped = true;
    }

    /// Puts the camera back home, at rest (a take being recorded ends there).
    pub fn reset(&mut self) {
        self.end_take();
        self.stepper.reset(self.home);
        self.jumped = true;
    }

    /// Shows the camera at `position` (world m) with `orientation`, moving at `velocity` (world
    /// m/s), without stepping: a follower shows the lecturer's camera there (not a jump).
    pub fn show_pose(&mut self, position: DVec3, orientation: DQuat, velocity: DVec3) {
        let mut s = CameraState::at_rest(position / self.scale, orientation.normalize());
        s.linear_velocity = velocity / self.scale;
        s.time = self.stepper.state().time;
        self.stepper.reset(s);
    }

    /// Says the state shown next is not where the camera moved to but where it was put (a
    /// take's seek or loop): the plots and trail break there.
    pub fn mark_jump(&mut self) {
        self.jumped = true;
    }

    /// Whether the camera jumped since the last call (the next plot sample starts a new line).
    pub fn take_jump(&mut self) -> bool {
        std::mem::take(&mut self.jumped)
    }

    /// Shows `state` (rig units at `scale`, a take's) without stepping: the player drives it.
    pub fn show(&mut self, state: &CameraState, scale: f64) {
        let mut s = *state;
        if scale != self.scale {
            let f = scale / self.scale;
            s.position *= f;
            s.linear_velocity *= f;
            s.linear_deflection *= f;
            s.linear_rest = s.linear_rest.map(|p| p * f);
        }
        self.stepper.reset(s);
    }

    fn end_take(&mut self) {
        if let Some(r) = self.recorder.take() {
            self.ended = Some(r);
        }
    }

    /// Advances one displayed frame. Returns the physics steps taken. A take being recorded
    /// records every step; changed parameters end it first (a take has one parameter set).
    pub fn advance(&mut self, drive: &Drive, frame_dt: f64, scene: &dyn DistanceField) -> u32 {
        if self.recorder.as_ref().is_some_and(|r| r.params() != &self.params) {
            self.end_take();
        }
        let scaled = ScaledField { scene, scale: self.scale };
        let Some(recorder) = self.recorder.as_mut() else {
            return self.stepper.advance(&self.params, drive, frame_dt, &scaled, |_, _| {});
        };
        // The take keeps no zero's sign; stepping with the drive it keeps makes the live camera its replay.
        let drive = plus_zero_drive(drive);
        self.stepper.advance(&self.params, &drive, frame_dt, &scaled, |dt, _| recorder.step(dt, &drive))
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

    /// Starts recording a take from the current state (a −0 in it made +0, as the take keeps it).
    pub fn start_take(&mut self) {
        let recorder = Recorder::new(self.stepper.state(), &self.params);
        self.stepper.reset(*recorder.start());
        self.recorder = Some(recorder);
        self.ended = None;
    }

    /// The take being recorded.
    #[must_use]
    pub fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    /// Stops recording; the recorder, to finish into a take.
    pub fn stop_take(&mut self) -> Option<Recorder> {
        self.recorder.take()
    }

    /// A take that ended on its own since the last call (parameters changed, camera reset).
    pub fn take_ended(&mut self) -> Option<Recorder> {
        self.ended.take()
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
