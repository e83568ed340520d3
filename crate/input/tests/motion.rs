//! The phone's tilt as a torque (`physcam_input::motion`). Each expected value is derived from
//! the definition: attitudes are made as rotations N·R_axis(θ) about the phone's own axes and
//! written as the W3C's Z-X'-Y'' Euler angles, so the tilt read back must be θ on that axis, and
//! the torque the calibration's closed form of it.
#![allow(clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_input::motion::{Attitude, Motion, MotionCalibration, STALE_AFTER_S};

/// The W3C angles of a rotation R = Rz(α) Rx(β) Ry(γ): from its matrix, β = asin(R₃₂),
/// α = atan2(−R₁₂, R₂₂), γ = atan2(−R₃₁, R₃₃) (β within ±90°, away from gimbal lock here); then
/// the same rotation as (α + 180°, 180° − β, γ ∓ 180°) where γ is past ±90°, the W3C's ranges.
fn euler(q: DQuat) -> Attitude {
    let m = glam::DMat3::from_quat(q);
    let (r12, r22, r31, r32, r33) = (m.y_axis.x, m.y_axis.y, m.x_axis.z, m.y_axis.z, m.z_axis.z);
    let (mut alpha, mut beta, mut gamma) =
        ((-r12).atan2(r22).to_degrees(), r32.clamp(-1.0, 1.0).asin().to_degrees(), (-r31).atan2(r33).to_degrees());
    if gamma.abs() > 90.0 {
        alpha += 180.0;
        beta = 180.0 - beta;
        gamma -= 180f64.copysign(gamma);
    }
    Attitude { alpha: alpha.rem_euclid(360.0), beta: (beta + 180.0).rem_euclid(360.0) - 180.0, gamma }
}

/// A phone held as people do: leaning back 60° from upright towards flat, heading 20°.
fn neutral() -> Attitude {
    Attitude { alpha: 20.0, beta: 60.0, gamma: 0.0 }
}

fn tilted(axis: DVec3, degrees: f64) -> Attitude {
    euler(neutral().rotation() * DQuat::from_axis_angle(axis, degrees.to_radians()))
}

/// The calibration's closed form for one axis: past the dead zone, normalised to the full tilt,
/// raised to the curve, times the full tilt in radians and the torque per radian.
fn closed_form(c: &MotionCalibration, degrees: f64) -> f64 {
    let past = ((degrees.abs() - c.deadzone_deg) / (c.full_tilt_deg - c.deadzone_deg)).clamp(0.0, 1.0);
    degrees.signum() * past.powf(c.curve) * c.full_tilt_deg.to_radians() * c.torque_per_rad
}

#[test]
fn the_euler_helper_round_trips() {
    for a in [neutral(), Attitude { alpha: 300.0, beta: -30.0, gamma: 45.0 }] {
        let back = euler(a.rotation());
        assert!(back.rotation().angle_between(a.rotation()) < 1e-9, "{a:?} → {back:?}");
    }
}

#[test]
fn each_axis_of_the_phone_turns_its_own_camera_axis() {
    let cal = MotionCalibration::default();
    for (axis, name) in [(DVec3::X, "pitch"), (DVec3::Y, "yaw"), (DVec3::Z, "roll")] {
        for degrees in [12.0, -12.0, 45.0] {
            let mut m = Motion::default();
            m.reading(neutral(), 0.0, 0.0).unwrap();
            m.reading(tilted(axis, degrees), 0.0, 0.0).unwrap();
            let tilt = m.tilt();
            assert!((tilt - axis * degrees.to_radians()).length() < 1e-9, "{name} {degrees}°: tilt {tilt:?}");
            let torque = m.wrench(&cal, 0.0, 0.0).torque;
            let expected = axis * closed_form(&cal, degrees);
            assert!((torque - expected).length() < 1e-12, "{name} {degrees}°: torque {torque:?}, expected {expected:?}");
            assert_eq!(m.wrench(&cal, 0.0, 0.0).force, DVec3::ZERO, "the tilt pushes no force");
        }
    }
    // The documented signs: the top edge tipped away (a negative turn about x) pitches down.
    let mut m = Motion::default();
    m.reading(neutral(), 0.0, 0.0).unwrap();
    m.reading(Attitude { beta: neutral().beta - 10.0, ..neutral() }, 0.0, 0.0).unwrap();
    assert!(m.wrench(&cal, 0.0, 0.0).torque.x < 0.0, "β falling (top edge away) pitches the camera down");
}

#[test]
fn alphas_wrap_is_a_small_tilt() {
    // Neutral at α = 359.5°, then 0.5°: a turn of 1° about the world's vertical, whichever way
    // the numbers wrap.
    let cal = MotionCalibration { deadzone_deg: 0.0, curve: 1.0, ..MotionCalibration::default() };
    let mut m = Motion::default();
    m.reading(Attitude { alpha: 359.5, ..neutral() }, 0.0, 0.0).unwrap();
    m.reading(Attitude { alpha: 0.5, ..neutral() }, 0.0, 0.0).unwrap();
    assert!((m.tilt().length().to_degrees() - 1.0).abs() < 1e-9, "tilt {:?}", m.tilt());
    // Linear, no dead zone: the torque is the tilt times the torque per radian.
    let torque = m.wrench(&cal, 0.0, 0.0).torque.length();
    assert!((torque - 1f64.to_radians() * cal.torque_per_rad).abs() < 1e-12, "torque {torque}");
}

#[test]
fn noise_around_neutral_does_not_push() {
    let cal = MotionCalibration::default();
    let mut m = Motion::default();
    m.reading(neutral(), 0.0, 0.0).unwrap();
    let mut t = 0.0;
    // ±0.5° on every angle, a fixed pseudo-random walk (a linear congruential generator).
    let mut seed = 12345u64;
    let mut noise = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1.0
    };
    for _ in 0..1000 {
        let a = neutral();
        t += 1.0 / 60.0;
        m.reading(Attitude { alpha: a.alpha + noise(), beta: a.beta + noise(), gamma: a.gamma + noise() }, 0.0, t).unwrap();
        assert_eq!(m.wrench(&cal, t, 0.0).torque, DVec3::ZERO, "tilt {:?}", m.tilt());
    }
}

#[test]
fn readings_that_stop_stop_pushing() {
    let cal = MotionCalibration::default();
    let mut m = Motion::default();
    m.reading(neutral(), 0.0, 0.0).unwrap();
    m.reading(tilted(DVec3::Y, 20.0), 0.0, 10.0).unwrap();
    assert!(m.wrench(&cal, 10.0 + STALE_AFTER_S * 0.6, 0.0).torque.y > 0.0, "still pushing shortly after the reading");
    assert_eq!(
        m.wrench(&cal, 10.0 + STALE_AFTER_S * 1.2, 0.0).torque,
        DVec3::ZERO,
        "nothing more than {STALE_AFTER_S} s after the last reading"
    );
    m.reading(tilted(DVec3::Y, 20.0), 0.0, 11.0).unwrap();
    assert!(m.wrench(&cal, 11.0, 0.0).torque.y > 0.0, "a new reading pushes again");
    // A slow page (a frame of 0.4 s) gets that much longer: events could not arrive meanwhile.
    assert!(m.wrench(&cal, 11.0 + STALE_AFTER_S + 0.3, 0.4).torque.y > 0.0, "within the slow frame's grace");
    assert_eq!(m.wrench(&cal, 11.0 + STALE_AFTER_S + 0.5, 0.4).torque, DVec3::ZERO, "past it");
    m.stop();
    assert_eq!(m.wrench(&cal, 11.0, 0.0).torque, DVec3::ZERO, "stopped");
    m.reading(tilted(DVec3::Y, 20.0), 0.0, 0.0).unwrap();
    assert_eq!(m.tilt(), DVec3::ZERO, "after a stop the next reading is the neutral attitude");
}

#[test]
fn bad_readings_are_ignored() {
    let mut m = Motion::default();
    m.reading(neutral(), 0.0, 0.0).unwrap();
    m.reading(tilted(DVec3::X, 15.0), 0.0, 0.0).unwrap();
    let before = m.tilt();
    for bad in [
        Attitude { alpha: f64::NAN, ..neutral() },
        Attitude { beta: 200.0, ..neutral() },
        Attitude { gamma: -91.0, ..neutral() },
        Attitude { alpha: f64::INFINITY, ..neutral() },
    ] {
        let e = m.reading(bad, 0.0, 0.0).unwrap_err();
        assert!(e.starts_with("the phone's motion sensor sent "), "{e}");
    }
    assert_eq!(m.tilt(), before, "the state is kept");
    assert_eq!(m.ignored, 4);
}

#[test]
fn landscape_turns_the_tilt_into_the_screens_frame() {
    // screen.orientation.angle 90: the phone turned anticlockwise onto its side, so its x axis
    // points up the screen and its y axis to the screen's left: v_screen = Rz(90°) v_device.
    let mut m = Motion::default();
    m.reading(neutral(), 90.0, 0.0).unwrap();
    m.reading(tilted(DVec3::X, 10.0), 90.0, 0.0).unwrap();
    assert!((m.tilt() - DVec3::Y * 10f64.to_radians()).length() < 1e-9, "about the phone's x = the screen's vertical: yaw; {:?}", m.tilt());
    m.reading(tilted(DVec3::Y, 10.0), 90.0, 0.0).unwrap();
    assert!((m.tilt() + DVec3::X * 10f64.to_radians()).length() < 1e-9, "about the phone's y = the screen's −x; {:?}", m.tilt());
    // Rotating the screen back is not a 90° tilt: the reading after it is the new neutral.
    m.reading(tilted(DVec3::Y, 10.0), 0.0, 0.0).unwrap();
    assert_eq!(m.tilt(), DVec3::ZERO);
}

#[test]
fn recentre_dominant_and_invert() {
    let mut m = Motion::default();
    m.reading(neutral(), 0.0, 0.0).unwrap();
    let both = euler(neutral().rotation() * DQuat::from_rotation_x(10f64.to_radians()) * DQuat::from_rotation_y(20f64.to_radians()));
    m.reading(both, 0.0, 0.0).unwrap();
    let dominant = MotionCalibration { dominant: true, ..MotionCalibration::default() };
    let t = m.wrench(&dominant, 0.0, 0.0).torque;
    assert!(t.x == 0.0 && t.z == 0.0 && t.y > 0.0, "only the larger (yaw) passes: {t:?}");
    let inverted = MotionCalibration { invert: [false, true, false], ..MotionCalibration::default() };
    assert!(m.wrench(&inverted, 0.0, 0.0).torque.y < 0.0, "yaw inverted");
    m.recentre();
    assert!(m.tilt().length() < 1e-12, "re-centred: this attitude is neutral");
    assert_eq!(m.neutral(), Some(both));
}
