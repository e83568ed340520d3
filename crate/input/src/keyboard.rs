//! Keyboard: held keys push the camera (W/S forward/back, A/D left/right, R/F up/down, arrows yaw
//! and pitch, Q/E roll, Space brake).

use glam::DVec3;

use crate::{Gains, Wrench};

/// A key that drives the camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// W: force −z.
    Forward,
    /// S: force +z.
    Back,
    /// A: force −x.
    Left,
    /// D: force +x.
    Right,
    /// R: force +y.
    Up,
    /// F: force −y.
    Down,
    /// Arrow left: torque +y.
    YawLeft,
    /// Arrow right: torque −y.
    YawRight,
    /// Arrow up: torque +x.
    PitchUp,
    /// Arrow down: torque −x.
    PitchDown,
    /// Q: torque +z.
    RollLeft,
    /// E: torque −z.
    RollRight,
    /// Space: the momentary brake.
    Brake,
}

impl Key {
    const ALL: [Key; 13] = [
        Key::Forward,
        Key::Back,
        Key::Left,
        Key::Right,
        Key::Up,
        Key::Down,
        Key::YawLeft,
        Key::YawRight,
        Key::PitchUp,
        Key::PitchDown,
        Key::RollLeft,
        Key::RollRight,
        Key::Brake,
    ];

    /// The key for a DOM `KeyboardEvent.code` (layout independent: W is where W is on QWERTY), or
    /// for the same name without the `Key` prefix (`"W"`, as egui names its physical keys).
    #[must_use]
    pub fn from_code(code: &str) -> Option<Self> {
        Some(match code.strip_prefix("Key").unwrap_or(code) {
            "W" => Key::Forward,
            "S" => Key::Back,
            "A" => Key::Left,
            "D" => Key::Right,
            "R" => Key::Up,
            "F" => Key::Down,
            "ArrowLeft" => Key::YawLeft,
            "ArrowRight" => Key::YawRight,
            "ArrowUp" => Key::PitchUp,
            "ArrowDown" => Key::PitchDown,
            "Q" => Key::RollLeft,
            "E" => Key::RollRight,
            "Space" => Key::Brake,
            _ => return None,
        })
    }

    fn index(self) -> usize {
        Self::ALL.iter().position(|k| *k == self).unwrap_or(0)
    }
}

/// Which driving keys are held, and for how long.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Keyboard {
    held: u16,
    /// Seconds each key has been held (by [`Keyboard::advance`]).
    held_for: [f64; 13],
    /// Keys pressed since the last [`Keyboard::end_frame`].
    pressed_now: u16,
    /// Keys released in the frame they were pressed: they count as held for that frame, so a
    /// tap shorter than a frame still pushes.
    release_later: u16,
}

impl Keyboard {
    /// Records a key going down or up.
    pub fn set(&mut self, key: Key, down: bool) {
        let bit = 1 << key.index();
        if down {
            if self.held & bit == 0 {
                self.held_for[key.index()] = 0.0;
                self.pressed_now |= bit;
            }
            self.release_later &= !bit;
            self.held |= bit;
        } else if self.pressed_now & bit != 0 {
            self.release_later |= bit;
        } else {
            self.held &= !bit;
        }
    }

    /// Whether `key` is held.
    #[must_use]
    pub fn is_held(&self, key: Key) -> bool {
        self.held & (1 << key.index()) != 0
    }

    /// Releases every key (on blur: the browser will not tell us about key-ups it did not see).
    pub fn release_all(&mut self) {
        self.held = 0;
        self.pressed_now = 0;
        self.release_later = 0;
    }

    /// The frame's drive has been taken: keys tapped within it are released now.
    pub fn end_frame(&mut self) {
        self.held &= !self.release_later;
        self.release_later = 0;
        self.pressed_now = 0;
    }

    /// Whether the brake key is held.
    #[must_use]
    pub fn brake(&self) -> bool {
        self.is_held(Key::Brake)
    }

    /// Lets `dt` seconds pass for the held keys (call once a frame, before [`Keyboard::wrench`]).
    pub fn advance(&mut self, dt: f64) {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        for k in Key::ALL {
            if self.is_held(k) {
                self.held_for[k.index()] += dt;
            }
        }
    }

    /// How much of its full force `key` pushes now, 0..=1: it ramps up linearly over
    /// `gains.key_ramp` seconds of holding (at once when that is 0).
    #[must_use]
    pub fn ramp(&self, key: Key, gains: &Gains) -> f64 {
        if !self.is_held(key) {
            0.0
        } else if gains.key_ramp > 0.0 {
            (self.held_for[key.index()] / gains.key_ramp).min(1.0)
        } else {
            1.0
        }
    }

    /// The wrench of the held keys: each adds up to `gains.key_force` N or `gains.key_torque` N·m,
    /// ramped over `gains.key_ramp` seconds.
    #[must_use]
    pub fn wrench(&self, gains: &Gains) -> Wrench {
        let axis = |plus: Key, minus: Key| self.ramp(plus, gains) - self.ramp(minus, gains);
        let force = DVec3::new(axis(Key::Right, Key::Left), axis(Key::Up, Key::Down), axis(Key::Back, Key::Forward));
        let torque = DVec3::new(axis(Key::PitchUp, Key::PitchDown), axis(Key::YawLeft, Key::YawRight), axis(Key::RollLeft, Key::RollRight));
        Wrench { force: force * gains.key_force, torque: torque * gains.key_torque }
    }
}
