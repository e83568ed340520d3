//! The session's operations on the input devices that cross concerns: a 3D mouse's buttons act
//! on the cameras, connections and bad readings are said, calibrations are kept in the library.

use physcam_input::motion::{Attitude, MotionCalibration};
use physcam_input::spacemouse::{ButtonAction, ButtonEvent, Calibration};

use super::Session;
use crate::live::HidInterface;
use crate::messages::Level;
use crate::page::PageMotion;
use crate::storage::keys;

impl Session {
    /// Applies preset after the selected camera's and says which.
    pub fn next_preset(&mut self) {
        let name = self.cameras.next_preset();
        self.post(Level::Info, format!("preset: {name}"));
    }

    /// Replaces the calibration of device `key` and saves the calibrations.
    pub fn set_calibration(&mut self, key: String, calibration: Calibration) {
        self.live.calibrations.insert(key, calibration);
        self.library.write(keys::DEVICES, &self.live.calibrations);
    }

    /// Turns the phone's motion on or off as a source. On, the next reading is the neutral
    /// attitude; off, it pushes no more.
    pub fn set_motion(&mut self, on: bool) {
        if on != self.live.motion_on {
            self.live.motion.stop();
            self.live.motion_on = on;
            self.post(
                Level::Info,
                if on {
                    "phone motion on: tilt the phone to turn the camera (re-centre sets the neutral attitude)"
                } else {
                    "phone motion off"
                },
            );
        }
    }

    /// A `deviceorientation` reading (degrees) at the screen's angle, taken at `time_s` on the
    /// session's clock. A reading that is not numbers in range is ignored, said once.
    pub fn motion_reading(&mut self, attitude: Attitude, screen_angle_deg: f64, time_s: f64) {
        if !self.live.motion_on {
            return;
        }
        match self.live.motion.reading(attitude, screen_angle_deg, time_s) {
            Ok(()) => self.live.motion_readings += 1,
            Err(e) if self.live.motion.ignored == 1 => self.post(Level::Error, e),
            Err(_) => {}
        }
    }

    /// `motion()`'s Rust half.
    #[must_use]
    pub fn page_motion(&self) -> PageMotion {
        let m = &self.live.motion;
        let (now, frame) = (self.clock, self.live.frame_s);
        let wrench = if self.live.motion_on { m.wrench(&self.live.motion_calibration, now, frame) } else { physcam_dynamics::Wrench::ZERO };
        let angles = |a: Attitude| [a.alpha, a.beta, a.gamma];
        let tilt = m.tilt();
        PageMotion {
            active: self.live.motion_on,
            live: self.live.motion_on && m.live(now, frame),
            neutral: m.neutral().map(angles),
            attitude: m.latest().map(angles),
            tilt: [tilt.x.to_degrees(), tilt.y.to_degrees(), tilt.z.to_degrees()],
            torque: wrench.torque.to_array(),
            force: wrench.force.to_array(),
            rate: m.rate,
            readings: self.live.motion_readings,
            ignored: m.ignored,
            calibration: self.live.motion_calibration.clone(),
        }
    }

    /// Replaces the motion source's calibration and saves it.
    pub fn set_motion_calibration(&mut self, calibration: MotionCalibration) {
        self.live.motion_calibration = calibration;
        self.library.write(keys::MOTION, &self.live.motion_calibration);
    }

    /// A HID interface of a granted 3D mouse was opened (WebHID).
    pub fn hid_connected(&mut self, interface: HidInterface) {
        let text = self.live.connect(interface);
        self.post(Level::Info, text);
    }

    /// An input report from 3D mouse `id`; its buttons' actions are carried out.
    pub fn hid_report(&mut self, id: u32, report_id: u8, data: &[u8], time_s: f64) {
        for e in self.live.report(id, report_id, data, time_s) {
            self.button(e);
        }
    }

    /// 3D mouse `id` went away: its force is gone from this frame on.
    pub fn hid_disconnected(&mut self, id: u32) {
        if let Some(name) = self.live.disconnect(id) {
            self.post(Level::Info, format!("3D mouse disconnected: {name}"));
        }
    }

    fn button(&mut self, e: ButtonEvent) {
        if !e.pressed {
            return;
        }
        match e.action {
            ButtonAction::NextPreset => self.next_preset(),
            ButtonAction::ResetCamera => self.cameras.reset_selected(),
            ButtonAction::ToggleDominant => {
                self.live.toggle_dominant();
                self.library.write(keys::DEVICES, &self.live.calibrations);
            }
            ButtonAction::None | ButtonAction::Brake => {} // the brake is read from the held state
        }
    }
}
