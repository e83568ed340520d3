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
//! - [`motion`]: a phone's tilt from a neutral attitude as a torque, calibrated like a 3D mouse.
//!
//! Body frame: +x right, +y up, −z forward. A torque about +x pitches up, about +y yaws left, about
//! +z rolls left (right-hand rule).

pub mod gamepad;
pub mod keyboard;
pub mod motion;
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
    /// Mouse look torque per pixel-per-second of drag, N·m·s/px. Default 2e-4.
    pub drag_torque: f64,
    /// Mouse move force per pixel-per-second of drag, N·s/px. Default 0.01.
    pub drag_force: f64,
    /// Forward push per wheel notch (held for [`pointer::WHEEL_HOLD_S`]), N. Default 6 N.
    pub wheel_force: f64,
    /// Gamepad force at full stick, N. Default 5 N.
    pub pad_force: f64,
    /// Gamepad torque at full stick, N·m. Default 0.06 N·m.
    pub pad_torque: f64,
    /// Seconds a held key takes to reach its full force or torque (linearly), so that a tap
    /// pushes less than a press: 0.1 s of a 4 N key is 1 N, below `hand-held`'s 2 N threshold.
    /// 0: at once. Default 0.4 s.
    pub key_ramp: f64,
    /// One-finger look torque per pixel-per-second of swipe, N·m·s/px. Larger than the mouse's:
    /// a phone's screen is a few hundred pixels across, and a swipe across it should turn the
    /// default camera by a clearly visible amount (README, "Phones and tablets"). Default 5e-4.
    pub touch_torque: f64,
    /// Two-finger move force per pixel-per-second, N·s/px; a pinch pushes forward at twice it.
    /// Default 0.03.
    pub touch_force: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            key_force: 4.0,
            key_torque: 0.05,
            drag_torque: 2e-4,
            drag_force: 0.01,
            wheel_force: 6.0,
            pad_force: 5.0,
            pad_torque: 0.06,
            key_ramp: 0.4,
            touch_torque: 5e-4,
            touch_force: 0.03,
        }
    }
}

/// One gain's name, label, unit and largest value (each is at least 0): what the panel's sliders
/// offer and what a share link may carry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainRange {
    /// The key in the share link's `gains`.
    pub key: &'static str,
    /// The panel's label.
    pub label: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Largest value.
    pub max: f64,
}

impl Gains {
    /// Every gain, in the order of the struct's fields.
    pub const RANGES: [GainRange; 10] = [
        GainRange { key: "key_force", label: "keyboard force", unit: "N", max: 1e3 },
        GainRange { key: "key_torque", label: "keyboard torque", unit: "N·m", max: 10.0 },
        GainRange { key: "drag_torque", label: "mouse look", unit: "N·m·s/px", max: 0.1 },
        GainRange { key: "drag_force", label: "mouse move", unit: "N·s/px", max: 1.0 },
        GainRange { key: "wheel_force", label: "wheel push", unit: "N", max: 1e3 },
        GainRange { key: "pad_force", label: "gamepad force", unit: "N", max: 1e3 },
        GainRange { key: "pad_torque", label: "gamepad torque", unit: "N·m", max: 10.0 },
        GainRange { key: "key_ramp", label: "key force ramp", unit: "s", max: 5.0 },
        GainRange { key: "touch_torque", label: "touch look", unit: "N·m·s/px", max: 0.1 },
        GainRange { key: "touch_force", label: "touch move", unit: "N·s/px", max: 1.0 },
    ];

    /// The gains as a mutable array, in [`Gains::RANGES`]' order.
    pub fn values_mut(&mut self) -> [&mut f64; 10] {
        [
            &mut self.key_force,
            &mut self.key_torque,
            &mut self.drag_torque,
            &mut self.drag_force,
            &mut self.wheel_force,
            &mut self.pad_force,
            &mut self.pad_torque,
            &mut self.key_ramp,
            &mut self.touch_torque,
            &mut self.touch_force,
        ]
    }

    /// Checks every gain against [`Gains::RANGES`].
    ///
    /// # Errors
    /// The first gain out of its range (or not finite), named with its range.
    pub fn check(&self) -> Result<(), String> {
        let mut copy = *self;
        for (range, value) in Self::RANGES.iter().zip(copy.values_mut()) {
            if !(0.0..=range.max).contains(value) {
                return Err(format!("`{}` must be a number from 0 to {} {}, got {}", range.key, range.max, range.unit, value));
            }
        }
        Ok(())
    }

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
            key_ramp: self.key_ramp,
            touch_torque: self.touch_torque * torque,
            touch_force: self.touch_force * force,
        }
    }
}
