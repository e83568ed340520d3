//! A 3D mouse's calibration: which device axis drives each body axis, the gains, dead zone and
//! curve, and what its buttons do. Kept per device in the browser.

use super::*;

/// A device axis, in the order x, y, z, rx, ry, rz.
pub type DeviceAxis = usize;

/// Which device axis drives one body axis, and with which sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AxisMap {
    /// Device axis 0..=5 (x, y, z, rx, ry, rz).
    pub source: DeviceAxis,
    /// Whether to negate it.
    pub invert: bool,
}

/// What a device button does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ButtonAction {
    /// Nothing.
    #[default]
    None,
    /// The momentary brake while held (§4).
    Brake,
    /// Switch to the next preset on press.
    NextPreset,
    /// Put the camera back where the scene started it.
    ResetCamera,
    /// Toggle dominant-axis mode.
    ToggleDominant,
}

impl ButtonAction {
    /// Every action, for menus.
    pub const ALL: [ButtonAction; 5] =
        [ButtonAction::None, ButtonAction::Brake, ButtonAction::NextPreset, ButtonAction::ResetCamera, ButtonAction::ToggleDominant];

    /// A label for menus.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::None => "nothing",
            Self::Brake => "brake (hold)",
            Self::NextPreset => "next preset",
            Self::ResetCamera => "reset camera",
            Self::ToggleDominant => "toggle dominant axis",
        }
    }
}

/// Calibration of one device: physical full scale, shaping, and mapping. Saved per vendor:product.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Calibration {
    /// Force at full deflection, N (the paper's "force-calibrated input devices", §6). Default 8 N.
    pub full_scale_force: f64,
    /// Torque at full deflection, N·m. Default 0.1 N·m.
    pub full_scale_torque: f64,
    /// Per body axis (fx, fy, fz, tx, ty, tz): fraction of full scale ignored around centre, 0..1.
    /// Default 0.05.
    pub deadzone: [f64; 6],
    /// Per body axis gain multiplier. Default 1.
    pub gain: [f64; 6],
    /// Response exponent, 1 (linear) to 3 (cubic): `out = in^curve` on the normalised deflection.
    /// Default 1.5.
    pub curve: f64,
    /// Only the largest of the six axes passes (helps moving along one axis at a time, §3.3).
    pub dominant: bool,
    /// Pass translation (forces). Default true.
    pub translation: bool,
    /// Pass rotation (torques). Default true.
    pub rotation: bool,
    /// Source of each body axis (fx, fy, fz, tx, ty, tz).
    pub map: [AxisMap; 6],
    /// Actions of buttons 1, 2, … Default: button 1 brake, button 2 next preset.
    pub buttons: Vec<ButtonAction>,
}

impl Default for Calibration {
    fn default() -> Self {
        let m = |source, invert| AxisMap { source, invert };
        Self {
            full_scale_force: 8.0,
            full_scale_torque: 0.1,
            deadzone: [0.05; 6],
            gain: [1.0; 6],
            curve: 1.5,
            dominant: false,
            translation: true,
            rotation: true,
            map: [m(0, false), m(2, true), m(1, false), m(3, false), m(5, true), m(4, false)],
            buttons: vec![ButtonAction::Brake, ButtonAction::NextPreset],
        }
    }
}

impl Calibration {
    /// Shapes normalised device axes (−1..=1 each, x y z rx ry rz) into a body-frame wrench.
    #[must_use]
    pub fn wrench(&self, device: [f64; 6]) -> Wrench {
        let mut body = [0.0; 6];
        for (i, m) in self.map.iter().enumerate() {
            let raw = device.get(m.source).copied().unwrap_or(0.0);
            let raw = if raw.is_finite() { raw.clamp(-1.0, 1.0) } else { 0.0 };
            let dz = self.deadzone[i].clamp(0.0, 0.99);
            let mag = ((raw.abs() - dz) / (1.0 - dz)).max(0.0);
            let shaped = mag.powf(self.curve.clamp(1.0, 3.0)) * raw.signum();
            body[i] = if m.invert { -shaped } else { shaped } * self.gain[i];
        }
        if !self.translation {
            body[..3].fill(0.0);
        }
        if !self.rotation {
            body[3..].fill(0.0);
        }
        if self.dominant {
            let biggest = (0..6).max_by(|&a, &b| body[a].abs().total_cmp(&body[b].abs())).unwrap_or(0);
            for (i, v) in body.iter_mut().enumerate() {
                if i != biggest {
                    *v = 0.0;
                }
            }
        }
        Wrench {
            force: DVec3::new(body[0], body[1], body[2]) * self.full_scale_force,
            torque: DVec3::new(body[3], body[4], body[5]) * self.full_scale_torque,
        }
    }

    /// The action of button `index` (0-based).
    #[must_use]
    pub fn button_action(&self, index: usize) -> ButtonAction {
        self.buttons.get(index).copied().unwrap_or_default()
    }
}
