//! # physcam-input
//!
//! Turns what input devices report into a body-frame [`Wrench`] (force in N, torque in N·m) for the
//! dynamics crate, as the paper's Spaceball did (§5). Pure: bytes and axis values in, wrenches out;
//! the browser shell only forwards events.
//!
//! - [`spacemouse`]: 3Dconnexion SpaceMouse / Spaceball HID reports (both layouts), calibrated in
//!   physical units, with deadzone, response curve, dominant axis, remapping and buttons.
//! - [`keyboard`], [`pointer`] (mouse and touch), [`gamepad`]: the fallbacks, each with gains in N and
//!   N·m.
//!
//! Body frame: +x right, +y up, −z forward. A torque about +x pitches up, about +y yaws left, about
//! +z rolls left (right-hand rule).

pub mod gamepad;
pub mod keyboard;
pub mod pointer;
pub mod spacemouse;

pub use physcam_dynamics::Wrench;

/// Gains shared by the fallback sources: the force and torque a full input produces.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Gains {
    /// Keyboard force per held key, N. Default 4 N.
    pub key_force: f64,
    /// Keyboard torque per held key, N·m. Default 0.05 N·m.
    pub key_torque: f64,
    /// Mouse/touch look torque per pixel-per-second of drag, N·m·s/px. Default 2e-4.
    pub drag_torque: f64,
    /// Mouse/touch move force per pixel-per-second of drag, N·s/px. Default 0.01.
    pub drag_force: f64,
    /// Forward push per wheel notch (held for [`pointer::WHEEL_HOLD_S`]), N. Default 6 N.
    pub wheel_force: f64,
    /// Gamepad force at full stick, N. Default 5 N.
    pub pad_force: f64,
    /// Gamepad torque at full stick, N·m. Default 0.06 N·m.
    pub pad_torque: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self { key_force: 4.0, key_torque: 0.05, drag_torque: 2e-4, drag_force: 0.01, wheel_force: 6.0, pad_force: 5.0, pad_torque: 0.06 }
    }
}

impl Gains {
    /// Every gain multiplied: forces by `force`, torques by `torque` (scene scaling).
    #[must_use]
    pub fn scaled(&self, force: f64, torque: f64) -> Self {
        Self {
            key_force: self.key_force * force,
            key_torque: self.key_torque * torque,
            drag_torque: self.drag_torque * torque,
            drag_force: self.drag_force * force,
            wheel_force: self.wheel_force * force,
            pad_force: self.pad_force * force,
            pad_torque: self.pad_torque * torque,
        }
    }
}
