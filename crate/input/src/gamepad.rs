//! Gamepads with the W3C standard mapping: left stick moves (x and forward), right stick yaws and
//! pitches, triggers go up and down, bumpers roll, A brakes.

use glam::DVec3;

use crate::{Gains, Wrench};

/// Stick deflection below which a stick counts as centred (worn sticks rest off-centre).
pub const STICK_DEADZONE: f64 = 0.12;

/// One gamepad's axes and buttons as the Gamepad API reports them (standard mapping).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PadReading {
    /// `axes`: 0 left x, 1 left y (up is −1), 2 right x, 3 right y.
    pub axes: Vec<f64>,
    /// `buttons[i].value`: 0 A, 4 LB, 5 RB, 6 LT, 7 RT.
    pub buttons: Vec<f64>,
}

fn dead(x: f64) -> f64 {
    if !x.is_finite() || x.abs() < STICK_DEADZONE {
        0.0
    } else {
        x.signum() * ((x.abs() - STICK_DEADZONE) / (1.0 - STICK_DEADZONE)).min(1.0)
    }
}

impl PadReading {
    fn axis(&self, i: usize) -> f64 {
        dead(self.axes.get(i).copied().unwrap_or(0.0))
    }

    fn button(&self, i: usize) -> f64 {
        self.buttons.get(i).copied().filter(|v| v.is_finite()).unwrap_or(0.0).clamp(0.0, 1.0)
    }

    /// The wrench of this pad; an unplugged pad simply has no reading (zero).
    #[must_use]
    pub fn wrench(&self, gains: &Gains) -> Wrench {
        let force = DVec3::new(self.axis(0), self.button(7) - self.button(6), self.axis(1)) * gains.pad_force;
        let torque = DVec3::new(-self.axis(3), -self.axis(2), self.button(4) - self.button(5)) * gains.pad_torque;
        Wrench { force, torque }
    }

    /// Whether A (the brake) is pressed.
    #[must_use]
    pub fn brake(&self) -> bool {
        self.button(0) > 0.5
    }
}
