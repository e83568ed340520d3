//! A phone's motion sensors as a 6-DOF device's rotation half: the phone's tilt away from a
//! neutral attitude is a torque on the camera, as a 3D mouse's twisted cap is. Not the camera's
//! attitude itself (three.js's former DeviceOrientationControls made it so, kinematically): the
//! tilt pushes, and the camera's mount decides how it moves.
//!
//! The browser's `deviceorientation` gives the phone's attitude as intrinsic Z-X'-Y'' Euler
//! angles α (0..360°), β (−180..180°), γ (−90..90°) of the device frame (x right across the screen,
//! y up along it, z out of the screen towards the user). The tilt is the rotation from the neutral
//! attitude N to the current one C, in N's frame: q = N⁻¹ C, as a rotation vector. Held upright in
//! portrait, the device frame is the camera's body frame (x right, y up, z back), so each tilt
//! turns the camera the same way: tilting the top edge away from you (about x, negative) pitches
//! it down, turning the phone to the left about its long axis (about y, positive) yaws it left,
//! rolling it anticlockwise as you look at the screen (about z, positive) rolls it left. In
//! landscape the vector is turned by the screen's angle into the screen's frame.
//!
//! Working from quaternions, α's wrap at 360° is a small tilt (359° → 1° is 2°), and the gimbal
//! lock of the Euler angles at β = 90° (the phone upright) does no harm.

use glam::{DQuat, DVec3};

use crate::Wrench;

/// Without an orientation event for this long the tilt pushes no more: a stopped sensor, a
/// hidden page, never a stuck torque.
pub const STALE_AFTER_S: f64 = 0.5;

/// One `deviceorientation` reading, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Attitude {
    /// About the world's vertical (compass heading), 0..360.
    pub alpha: f64,
    /// About the device's x (front-back tilt), −180..180.
    pub beta: f64,
    /// About the device's y (left-right tilt), −90..90.
    pub gamma: f64,
}

impl Attitude {
    /// Checks that each angle is a finite number in its range.
    ///
    /// # Errors
    /// The first angle that is not, named with its range.
    pub fn check(&self) -> Result<(), String> {
        for (name, value, range) in
            [("alpha", self.alpha, 0.0..=360.0), ("beta", self.beta, -180.0..=180.0), ("gamma", self.gamma, -90.0..=90.0)]
        {
            if !value.is_finite() {
                return Err(format!("the phone's motion sensor sent a reading without {name}; such readings are ignored"));
            }
            if !range.contains(&value) {
                return Err(format!(
                    "the phone's motion sensor sent {name} = {value}, not an angle from {} to {} degrees; such readings are ignored",
                    range.start(),
                    range.end()
                ));
            }
        }
        Ok(())
    }

    /// The attitude as a rotation, device frame to the world's (W3C: R = Rz(α) Rx(β) Ry(γ)).
    #[must_use]
    pub fn rotation(&self) -> DQuat {
        DQuat::from_rotation_z(self.alpha.to_radians())
            * DQuat::from_rotation_x(self.beta.to_radians())
            * DQuat::from_rotation_y(self.gamma.to_radians())
    }
}

/// How tilt becomes torque: the 3D mouse's calibration in angles.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
pub struct MotionCalibration {
    /// Torque per radian of tilt at full tilt (with the linear curve, per radian throughout),
    /// N·m/rad. Default 0.25: a 20° tilt turns the default (velocity-control) camera at about
    /// 40°/s.
    pub torque_per_rad: f64,
    /// The tilt past which the torque grows no more, degrees. Default 30.
    pub full_tilt_deg: f64,
    /// Tilt ignored around neutral, degrees (a hand's tremor, the sensor's noise). Default 3.
    pub deadzone_deg: f64,
    /// Response exponent, 1 (linear) to 3, on the tilt past the dead zone. Default 1.3.
    pub curve: f64,
    /// Only the largest of the three axes passes.
    pub dominant: bool,
    /// Reverse an axis: pitch (x), yaw (y), roll (z).
    pub invert: [bool; 3],
    /// Per axis gain multiplier (pitch, yaw, roll). Default 1; 0 turns an axis off.
    pub gain: [f64; 3],
}

impl Default for MotionCalibration {
    fn default() -> Self {
        Self {
            torque_per_rad: 0.25,
            full_tilt_deg: 30.0,
            deadzone_deg: 3.0,
            curve: 1.3,
            dominant: false,
            invert: [false; 3],
            gain: [1.0; 3],
        }
    }
}

impl MotionCalibration {
    /// The torque for a tilt (rotation vector, screen frame, radians).
    #[must_use]
    pub fn torque(&self, tilt: DVec3) -> DVec3 {
        let full = self.full_tilt_deg.clamp(1.0, 90.0);
        let dead = self.deadzone_deg.clamp(0.0, full - 0.5);
        let curve = self.curve.clamp(1.0, 3.0);
        let mut out = DVec3::ZERO;
        for i in 0..3 {
            let deg = tilt[i].to_degrees();
            let past = ((deg.abs() - dead) / (full - dead)).clamp(0.0, 1.0);
            let shaped = past.powf(curve) * full.to_radians();
            let sign = if self.invert[i] { -deg.signum() } else { deg.signum() };
            out[i] = sign * shaped * self.torque_per_rad * self.gain[i];
        }
        if self.dominant {
            let keep = (0..3).max_by(|&a, &b| out[a].abs().total_cmp(&out[b].abs())).unwrap_or(0);
            let value = out[keep];
            out = DVec3::ZERO;
            out[keep] = value;
        }
        if out.is_finite() { out } else { DVec3::ZERO }
    }
}

/// The phone's motion as a source: the neutral attitude, the latest reading and how long ago it
/// came.
#[derive(Clone, Debug, Default)]
pub struct Motion {
    neutral: Option<Attitude>,
    latest: Option<Attitude>,
    screen_angle_deg: f64,
    /// When the latest reading came, s on the page's clock.
    read_at_s: f64,
    /// `devicemotion`'s rotation rate where the phone has one (α, β, γ rates, °/s): shown, not
    /// summed (the tilt is the input).
    pub rate: Option<[f64; 3]>,
    /// Readings ignored as out of range or not numbers.
    pub ignored: u64,
}

impl Motion {
    /// A reading at the screen's orientation angle (`screen.orientation.angle`, degrees), taken
    /// at `time_s` on the page's clock. The first reading (and the first after a rotation of the
    /// screen) becomes the neutral attitude.
    ///
    /// # Errors
    /// A reading with an angle out of range or not a number: ignored, the state kept.
    pub fn reading(&mut self, attitude: Attitude, screen_angle_deg: f64, time_s: f64) -> Result<(), String> {
        if let Err(e) = attitude.check() {
            self.ignored += 1;
            return Err(e);
        }
        let angle = if screen_angle_deg.is_finite() { screen_angle_deg.rem_euclid(360.0) } else { 0.0 };
        if (angle - self.screen_angle_deg).abs() > 1e-9 {
            // Turning the phone to landscape is not a 90° tilt: the new attitude is the neutral one.
            self.neutral = None;
            self.screen_angle_deg = angle;
        }
        self.latest = Some(attitude);
        self.neutral.get_or_insert(attitude);
        self.read_at_s = time_s;
        Ok(())
    }

    /// The current attitude becomes the neutral one (the *re-centre* button).
    pub fn recentre(&mut self) {
        self.neutral = self.latest;
    }

    /// Readings stopped (the page was hidden, the source turned off): no torque from now on, and
    /// the next reading is the neutral attitude.
    pub fn stop(&mut self) {
        self.latest = None;
        self.neutral = None;
        self.rate = None;
    }

    /// Whether the last reading is recent enough at `now_s` (the page's clock) to push. `frame_s`,
    /// the last frame's length, is allowed on top: events cannot arrive while a frame runs, so on
    /// a page slower than two frames a second a live sensor's reading would look stale.
    #[must_use]
    pub fn live(&self, now_s: f64, frame_s: f64) -> bool {
        let grace = if frame_s.is_finite() { frame_s.clamp(0.0, 1.0) } else { 0.0 };
        self.latest.is_some() && now_s - self.read_at_s <= STALE_AFTER_S + grace
    }

    /// The latest reading, if any since the source started.
    #[must_use]
    pub fn latest(&self) -> Option<Attitude> {
        self.latest
    }

    /// The neutral attitude, if set.
    #[must_use]
    pub fn neutral(&self) -> Option<Attitude> {
        self.neutral
    }

    /// The tilt from neutral in the screen's frame as a rotation vector, radians (zero before a
    /// reading).
    #[must_use]
    pub fn tilt(&self) -> DVec3 {
        let (Some(n), Some(c)) = (self.neutral, self.latest) else { return DVec3::ZERO };
        let mut q = (n.rotation().inverse() * c.rotation()).normalize();
        if q.w < 0.0 {
            q = -q; // the shorter way round
        }
        let device = q.to_scaled_axis();
        // Device frame → screen frame: turned by the screen's angle about z.
        DQuat::from_rotation_z(self.screen_angle_deg.to_radians()) * device
    }

    /// The torque at `now_s` after a frame of `frame_s`: zero without a recent reading.
    #[must_use]
    pub fn wrench(&self, calibration: &MotionCalibration, now_s: f64, frame_s: f64) -> Wrench {
        if !self.live(now_s, frame_s) {
            return Wrench::ZERO;
        }
        Wrench { force: DVec3::ZERO, torque: calibration.torque(self.tilt()) }
    }
}
