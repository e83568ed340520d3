//! Mouse and touch. Mouse: left-drag looks (torque), right-drag moves in the view plane (force),
//! the wheel pushes forward. Touch: one finger looks, two fingers move and pinch to go forward.
//!
//! Drags are turned into a force that lasts the frame: drag speed (px/s) times a gain, so a faster
//! drag pushes harder and a held-still pointer pushes not at all.

use glam::{DVec2, DVec3};

use crate::{Gains, Wrench};

/// How long one wheel notch keeps pushing, s.
pub const WHEEL_HOLD_S: f64 = 0.15;

/// Which pointer gesture a drag is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gesture {
    /// Left mouse button or one finger: torque (look around).
    Look,
    /// Right mouse button or two fingers: force in the view plane.
    Move,
}

/// Pointer motion gathered over one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pointer {
    look: DVec2,
    moved: DVec2,
    touch_look: DVec2,
    touch_moved: DVec2,
    pinch: f64,
    wheel_left_s: f64,
    wheel_dir: f64,
}

impl Pointer {
    /// Adds a drag of `delta` pixels (+x right, +y down) for `gesture`.
    pub fn drag(&mut self, gesture: Gesture, delta: DVec2) {
        add(&mut self.look, &mut self.moved, gesture, delta);
    }

    /// Adds a finger drag of `delta` pixels for `gesture` (one finger looks, two move), at the
    /// touch gains.
    pub fn touch(&mut self, gesture: Gesture, delta: DVec2) {
        add(&mut self.touch_look, &mut self.touch_moved, gesture, delta);
    }

    /// Adds a two-finger pinch: the change of finger distance in pixels (spreading is positive).
    pub fn pinch(&mut self, spread_px: f64) {
        if spread_px.is_finite() {
            self.pinch += spread_px;
        }
    }

    /// A wheel turn: negative `notches` (scrolling up, away) push forward.
    pub fn wheel(&mut self, notches: f64) {
        if notches.is_finite() && notches != 0.0 {
            self.wheel_dir = -notches.signum() * notches.abs().min(5.0);
            self.wheel_left_s = WHEEL_HOLD_S;
        }
    }

    /// The wrench for a frame of `dt` seconds, then clears the frame's drags.
    pub fn take_wrench(&mut self, gains: &Gains, dt: f64) -> Wrench {
        if dt.is_nan() || dt <= 0.0 {
            return Wrench::ZERO;
        }
        // Drag right yaws right (−y torque); drag down pitches down (−x torque).
        let turn = |look: DVec2| DVec3::new(-look.y, -look.x, 0.0) / dt;
        // Move drags grab the scene: dragging right moves the camera right, dragging up moves up.
        let slide = |moved: DVec2| DVec3::new(moved.x, -moved.y, 0.0) / dt;
        let torque = turn(self.look) * gains.drag_torque + turn(self.touch_look) * gains.touch_torque;
        let mut force = slide(self.moved) * gains.drag_force + slide(self.touch_moved) * gains.touch_force;
        force.z -= self.pinch / dt * gains.touch_force * 2.0;
        if self.wheel_left_s > 0.0 {
            force.z -= self.wheel_dir * gains.wheel_force;
            self.wheel_left_s -= dt;
        }
        self.look = DVec2::ZERO;
        self.moved = DVec2::ZERO;
        self.touch_look = DVec2::ZERO;
        self.touch_moved = DVec2::ZERO;
        self.pinch = 0.0;
        Wrench { force, torque }
    }

    /// Forgets everything (pointer left the canvas, focus lost).
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

/// One source's drag into its look or move sum; a non-finite delta is dropped.
fn add(look: &mut DVec2, moved: &mut DVec2, gesture: Gesture, delta: DVec2) {
    if !delta.is_finite() {
        return;
    }
    match gesture {
        Gesture::Look => *look += delta,
        Gesture::Move => *moved += delta,
    }
}
