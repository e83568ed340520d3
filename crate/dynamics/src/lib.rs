//! # physcam-dynamics
//!
//! The physically-based camera of Turner, Balaguer, Gobbetti & Thalmann (1991): a rigid body on a
//! massless mount of three rails and three gimbals, each with viscous friction, static friction
//! (threshold force and speed) and a damped spring that acts while the axis is static (§2).
//! Forces and torques from the input devices drive it; its parameters select the metaphor.
//!
//! ## Conventions
//! - SI units throughout: metres, seconds, kilograms, newtons, newton-metres, radians.
//! - World: right-handed, +y up. Body: +x right, +y up, the camera looks along −z (glTF).
//! - Orientation is a unit quaternion taking body vectors to world vectors (no Euler angles, so no
//!   gimbal lock). Linear velocity is in the world frame; angular velocity in the body frame.
//! - Forces and torques are given in the body frame, as in the paper (§2.2).
//!
//! ## Use
//! ```
//! use physcam_dynamics::{CameraState, Drive, Params, step};
//! use glam::DVec3;
//! let params = Params::default();
//! let push = Drive::new(DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO); // 1 N forward
//! let mut s = CameraState::default();
//! for _ in 0..120 { s = step(&s, &params, &push, 1.0 / 120.0); }
//! assert!(s.position.z < 0.0);
//! ```
//! [`step`] reads no clock: the caller passes `dt`. [`FixedStepper`] turns display frames into fixed
//! steps with interpolation, so the trajectory does not depend on the frame rate. For many steps
//! with the same parameters, [`PreparedStep::step_in_place`] computes the mount's coefficients once
//! and gives the same results to the bit.

mod axis;
#[cfg(feature = "serde")]
pub mod document;
mod field;
pub mod math;
mod params;
pub mod presets;
pub mod quote;
#[cfg(feature = "serde")]
pub mod reader;
pub mod replay;
mod rotation;
pub mod schema;
mod state;
mod step;
mod stepper;
#[cfg(feature = "serde")]
pub mod take;
pub mod timeline;

pub use field::{DistanceField, EmptyScene, ScaledField};
pub use params::{AxisFriction, Integrator, Locks, Params, ViscosityField, box_inertia};
pub use presets::{FELT_TIME_CONSTANT_MAX, PRESETS, Preset, blend, felt_fraction, preset};
pub use state::{CameraState, Drive, MAX_DRIVE, Wrench};
pub use step::{PreparedStep, step, step_in};
pub use stepper::{DEFAULT_STEP, FixedStepper, MAX_FRAME};

/// Kinetic energy of the camera, J: `½ m v² + ½ ωᵀ I ω`.
#[must_use]
pub fn kinetic_energy(state: &CameraState, params: &Params) -> f64 {
    let i = params.principal_inertia();
    0.5 * params.mass * state.linear_velocity.length_squared() + 0.5 * (i * state.angular_velocity).dot(state.angular_velocity)
}

/// Angular momentum in the world frame, kg·m²/s: `q (I ω)`.
#[must_use]
pub fn world_angular_momentum(state: &CameraState, params: &Params) -> glam::DVec3 {
    state.orientation * (params.principal_inertia() * state.angular_velocity)
}
