//! Fixed physics steps driven by the display's frame times, with interpolated poses for display.

use crate::field::DistanceField;
use crate::params::{Integrator, Params};
use crate::state::{CameraState, Drive};
use crate::step::{PreparedStep, step_in};

/// The viewer's physics step, s (120 Hz).
pub const DEFAULT_STEP: f64 = 1.0 / 120.0;

/// Longest frame the stepper accepts, s; longer gaps (a hidden tab, a debugger) are clamped so the
/// camera does not jump.
pub const MAX_FRAME: f64 = 0.25;

/// Runs the camera at a fixed step whatever the display rate, so the same input gives the same
/// trajectory at 30, 60 or 144 Hz. With [`Integrator::Paper`] it steps once per frame instead, at the
/// frame interval, as the paper does (so its instability at low frame rates can be shown).
#[derive(Clone, Debug)]
pub struct FixedStepper {
    step: f64,
    accumulator: f64,
    previous: CameraState,
    current: CameraState,
    /// The mount's coefficients for the last parameters seen, rebuilt when they change.
    prepared: Option<PreparedStep>,
}

impl FixedStepper {
    /// A stepper starting from `state` with a physics step of `step` seconds (clamped to
    /// 1e-4..=0.1 s; a non-finite step gives [`DEFAULT_STEP`]).
    #[must_use]
    pub fn new(state: CameraState, step: f64) -> Self {
        let step = if step.is_finite() { step.clamp(1e-4, 0.1) } else { DEFAULT_STEP };
        Self { step, accumulator: 0.0, previous: state, current: state, prepared: None }
    }

    /// The physics step, s.
    #[must_use]
    pub fn step_size(&self) -> f64 {
        self.step
    }

    /// The latest simulated state (not interpolated).
    #[must_use]
    pub fn state(&self) -> &CameraState {
        &self.current
    }

    /// Replaces the state (reset, teleport) and forgets the partial step.
    pub fn reset(&mut self, state: CameraState) {
        self.previous = state;
        self.current = state;
        self.accumulator = 0.0;
    }

    /// Advances by one displayed frame of `frame_dt` seconds under `drive`, calling `on_step` with
    /// the step size before each physics step (for recording input streams). Returns the number of
    /// physics steps taken.
    pub fn advance(
        &mut self,
        params: &Params,
        drive: &Drive,
        frame_dt: f64,
        scene: &dyn DistanceField,
        mut on_step: impl FnMut(f64, &CameraState),
    ) -> u32 {
        if frame_dt.is_nan() || frame_dt <= 0.0 {
            return 0;
        }
        let frame_dt = frame_dt.min(MAX_FRAME);
        if params.integrator == Integrator::Paper {
            on_step(frame_dt, &self.current);
            self.previous = step_in(&self.current, params, drive, frame_dt, scene);
            self.current = self.previous;
            self.accumulator = 0.0;
            return 1;
        }
        self.accumulator += frame_dt;
        if self.accumulator < self.step {
            return 0;
        }
        // Comparing the parameters costs far less than one step's exponentials.
        let prepared = match &mut self.prepared {
            Some(p) if p.params() == params => p,
            slot => slot.insert(PreparedStep::new(params, self.step)),
        };
        let mut steps = 0;
        while self.accumulator >= self.step {
            on_step(self.step, &self.current);
            self.previous = self.current;
            prepared.step_in_place(&mut self.current, drive, scene);
            self.accumulator -= self.step;
            steps += 1;
        }
        steps
    }

    /// The pose to display now: between the last two steps by the fraction of a step accumulated.
    #[must_use]
    pub fn display(&self) -> CameraState {
        self.previous.interpolate(&self.current, (self.accumulator / self.step).clamp(0.0, 1.0))
    }
}
