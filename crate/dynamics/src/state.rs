//! The camera's state and the input that drives it.

use glam::{DQuat, DVec3};

/// Where the camera is and how it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraState {
    /// Simulated time, s.
    pub time: f64,
    /// Position of the centre of mass in the world, m.
    pub position: DVec3,
    /// Orientation, a unit quaternion taking body vectors to world vectors.
    pub orientation: DQuat,
    /// Linear velocity in the world frame, m/s.
    pub linear_velocity: DVec3,
    /// Angular velocity in the body frame, rad/s.
    pub angular_velocity: DVec3,
    /// Spring deflection of each static rail (`X − X₀` of eq. 2 along the mount's rail axes), m,
    /// at the end of the last step. Zero on dynamic axes. Reported; the step derives it from
    /// [`CameraState::linear_rest`].
    pub linear_deflection: DVec3,
    /// Spring deflection of each static gimbal (`θ − θ₀` of eq. 5: the rotation from the rest
    /// orientation, as a rotation vector's components, or the level head's pitch and yaw angles),
    /// rad. Zero on dynamic axes. Reported; the step derives it from [`CameraState::angular_rest`].
    pub angular_deflection: DVec3,
    /// Static axes: bits 0–2 linear x, y, z; bits 3–5 angular x, y, z. Locked axes count as static.
    pub static_mask: u8,
    /// Where each rail entered the static state, `X₀` of eq. 2 (world, m): a fixed point, so the
    /// spring pulls back to the same place however the camera turned meanwhile. Set while the
    /// rail's bit of [`CameraState::rest_mask`] is.
    pub linear_rest: [DVec3; 3],
    /// The orientation at which each gimbal entered the static state, `θ₀` of eq. 5. Set while
    /// the gimbal's bit of [`CameraState::rest_mask`] is.
    pub angular_rest: [DQuat; 3],
    /// The axes whose rest pose is set: those static (not locked) at the end of the last step, bits
    /// as in [`CameraState::static_mask`].
    pub rest_mask: u8,
}

impl Default for CameraState {
    fn default() -> Self {
        Self::at_rest(DVec3::ZERO, DQuat::IDENTITY)
    }
}

impl CameraState {
    /// A camera at rest at `position` with `orientation`, time zero.
    #[must_use]
    pub fn at_rest(position: DVec3, orientation: DQuat) -> Self {
        Self {
            time: 0.0,
            position,
            orientation,
            linear_velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            linear_deflection: DVec3::ZERO,
            angular_deflection: DVec3::ZERO,
            static_mask: 0,
            linear_rest: [position; 3],
            angular_rest: [orientation; 3],
            rest_mask: 0,
        }
    }

    /// The view direction (body −z) in the world.
    #[must_use]
    pub fn forward(&self) -> DVec3 {
        self.orientation * DVec3::NEG_Z
    }

    /// Speed, m/s.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.linear_velocity.length()
    }

    /// Whether every component is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.position.is_finite()
            && self.orientation.is_finite()
            && self.linear_velocity.is_finite()
            && self.angular_velocity.is_finite()
            && self.linear_deflection.is_finite()
            && self.angular_deflection.is_finite()
    }

    /// The pose a fraction `s` (0..=1) of the way from `self` to `next`, for display between steps.
    #[must_use]
    pub fn interpolate(&self, next: &Self, s: f64) -> Self {
        Self {
            time: self.time + (next.time - self.time) * s,
            position: self.position.lerp(next.position, s),
            orientation: self.orientation.slerp(next.orientation, s),
            linear_velocity: self.linear_velocity.lerp(next.linear_velocity, s),
            angular_velocity: self.angular_velocity.lerp(next.angular_velocity, s),
            ..*next
        }
    }
}

/// The largest force (N) or torque (N·m) component an input may apply: input streams beyond it
/// are refused, and the viewer clamps its summed sources to it. It keeps every state the step
/// reaches finite for every allowed parameter set (the lightest camera, 0.01 kg, then accelerates
/// at 1e8 m/s²).
pub const MAX_DRIVE: f64 = 1e6;

/// A force and a torque on the camera, both in the body frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Wrench {
    /// Force, N, body frame (+x right, +y up, −z forward).
    pub force: DVec3,
    /// Torque, N·m, body frame (about +x pitches up, about +y yaws left, about +z rolls left).
    pub torque: DVec3,
}

impl Wrench {
    /// No force, no torque.
    pub const ZERO: Self = Self { force: DVec3::ZERO, torque: DVec3::ZERO };

    /// Sum of two wrenches.
    #[must_use]
    pub fn plus(self, other: Self) -> Self {
        Self { force: self.force + other.force, torque: self.torque + other.torque }
    }

    /// Whether both vectors are finite.
    #[must_use]
    #[allow(clippy::eq_op)] // x − x on purpose, see below
    pub fn is_finite(&self) -> bool {
        // x − x is 0 for finite x and NaN otherwise, so the sum is 0 exactly when all six are
        // finite (and it cannot overflow). One comparison instead of six, on every physics step.
        let (f, t) = (self.force, self.torque);
        ((f - f) + (t - t)).element_sum() == 0.0
    }
}

/// Everything the user does to the camera during one step: the summed wrench of all input
/// sources and whether the brake (§4) is held.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Drive {
    /// The summed body-frame wrench.
    pub wrench: Wrench,
    /// Whether the momentary brake is held.
    pub brake: bool,
}

impl Drive {
    /// No input.
    pub const IDLE: Self = Self { wrench: Wrench::ZERO, brake: false };

    /// A wrench with the brake released.
    #[must_use]
    pub fn new(force: DVec3, torque: DVec3) -> Self {
        Self { wrench: Wrench { force, torque }, brake: false }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrench_is_finite_unless_some_component_is_not() {
        assert!(Wrench::ZERO.is_finite());
        // Huge but finite values whose sum would overflow are still finite.
        assert!(Wrench { force: DVec3::splat(f64::MAX), torque: DVec3::splat(-f64::MAX) }.is_finite());
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for i in 0..6 {
                let mut v = [1.0; 6];
                v[i] = bad;
                let w = Wrench { force: DVec3::new(v[0], v[1], v[2]), torque: DVec3::new(v[3], v[4], v[5]) };
                assert!(!w.is_finite(), "{bad} at {i}");
            }
        }
    }
}
