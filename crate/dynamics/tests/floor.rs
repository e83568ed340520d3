//! Ground contact (`floor`): derived checks of the one rule it adds to the paper's dynamics.
//!
//! With `floor` on and a scene whose ground is at height `g`, after every step the camera's centre
//! is at least `g + d_y/2` (`d_y`: the box's height) and, where it was put back there, its
//! downward speed is gone. Elsewhere the step is the paper's, to the bit.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::{CameraState, DistanceField, Drive, EmptyScene, Params, PreparedStep, ScaledField, presets, step_in};

const DT: f64 = 1.0 / 120.0;

/// A flat ground at `y = height` (the distance is to that plane).
struct Ground(f64);

impl DistanceField for Ground {
    fn distance(&self, p: DVec3) -> f64 {
        (p.y - self.0).abs()
    }
    fn ground(&self) -> Option<f64> {
        Some(self.0)
    }
}

fn fly(params: &Params, drive: &Drive, steps: usize, scene: &dyn DistanceField, start: CameraState) -> CameraState {
    let prepared = PreparedStep::new(params, DT);
    let mut s = start;
    for _ in 0..steps {
        s = prepared.step(&s, drive, scene);
    }
    s
}

/// Acceleration control (no friction), a constant push down and forward from 1 m above the lowest
/// point: free, `y(t) = y₀ − F t²/(2m)` reaches the floor at `t* = √(2 m h / F)`; after that the
/// centre stays on it with no vertical speed, while along the ground `z(t) = z₀ − F t²/(2m)` as if
/// there were no floor (the contact has no friction).
#[test]
fn a_falling_camera_stops_on_the_floor_and_slides_on_as_without_it() {
    let params = Params { floor: true, ..presets::acceleration_control() };
    let (g, half) = (0.5, params.size.y * 0.5);
    let start = CameraState::at_rest(DVec3::new(0.0, g + half + 1.0, 0.0), DQuat::IDENTITY);
    let (f, m) = (2.0, params.mass);
    let drive = Drive::new(DVec3::new(0.0, -f, -f), DVec3::ZERO);
    let t_star = (2.0 * m * 1.0 / f).sqrt();
    // Before contact the floor changes nothing: the same bits as without a ground.
    let before = ((t_star / DT) as usize).saturating_sub(2);
    assert_eq!(fly(&params, &drive, before, &Ground(g), start), fly(&params, &drive, before, &EmptyScene, start));
    let steps = 360;
    let end = fly(&params, &drive, steps, &Ground(g), start);
    let t = steps as f64 * DT;
    assert!(t > t_star);
    assert_eq!(end.position.y, g + half, "on the floor");
    assert_eq!(end.linear_velocity.y, 0.0, "no vertical speed on the floor");
    let z = -f * t * t / (2.0 * m);
    assert!((end.position.z - z).abs() < 1e-9, "slides on: z {} vs {z}", end.position.z);
    assert!((end.linear_velocity.z + f * t / m).abs() < 1e-9);
}

/// Pulling up off the floor is free: a camera on it under an upward force rises as `F t²/(2m)`.
#[test]
fn the_floor_does_not_hold_a_camera_that_rises() {
    let params = Params { floor: true, ..presets::acceleration_control() };
    let lowest = params.size.y * 0.5;
    let start = CameraState::at_rest(DVec3::new(0.0, lowest, 0.0), DQuat::IDENTITY);
    let end = fly(&params, &Drive::new(DVec3::new(0.0, 1.0, 0.0), DVec3::ZERO), 120, &Ground(0.0), start);
    let rise = 1.0 / (2.0 * params.mass);
    assert!((end.position.y - lowest - rise).abs() < 1e-9, "{}", end.position.y);
}

/// Off (`"floor": false`), or with no ground to stand on, the paper's dynamics as written: the
/// camera goes through.
#[test]
fn without_the_floor_or_a_ground_the_camera_passes_below() {
    let start = CameraState::at_rest(DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY);
    let drive = Drive::new(DVec3::new(0.0, -4.0, 0.0), DVec3::ZERO);
    let off = Params { floor: false, ..presets::acceleration_control() };
    assert!(fly(&off, &drive, 240, &Ground(0.0), start).position.y < -1.0);
    let on = Params { floor: true, ..off };
    assert!(fly(&on, &drive, 240, &EmptyScene, start).position.y < -1.0);
}

/// The one-shot step and the prepared one agree with the floor too, and a scaled scene's ground
/// is in rig units (world ÷ scale).
#[test]
fn the_floor_is_the_same_in_every_step_and_at_every_scale() {
    let params = Params { floor: true, ..presets::walkthrough() };
    let start = CameraState::at_rest(DVec3::new(0.0, 0.2, 0.0), DQuat::from_rotation_x(-0.3));
    let drive = Drive::new(DVec3::new(0.0, -3.0, -3.0), DVec3::ZERO);
    let scene = Ground(0.0);
    let prepared = PreparedStep::new(&params, DT);
    let (mut a, mut b) = (start, start);
    for _ in 0..200 {
        a = step_in(&a, &params, &drive, DT, &scene);
        b = prepared.step(&b, &drive, &scene);
    }
    assert_eq!(a, b);
    let world = Ground(5.0);
    assert_eq!(ScaledField { scene: &world, scale: 10.0 }.ground(), Some(0.5));
}

/// Every preset and the default stand on the ground (a camera flown into it stops there); a
/// document turns it off.
#[test]
fn every_preset_and_the_default_have_the_floor_on() {
    for p in presets::PRESETS {
        assert!((p.build)().floor, "{}", p.name);
    }
    assert!(Params::default().floor);
}

/// The document writes and reads the key.
#[cfg(feature = "serde")]
#[test]
fn the_document_carries_the_floor() {
    let doc = presets::walkthrough().to_value();
    assert_eq!(doc["floor"], serde_json::json!(true));
    assert_eq!(Params::from_value(&doc).unwrap(), presets::walkthrough());
    // A document from before the default changed (no key) gets the ground; `false` stays off.
    let mut old = presets::acceleration_control().to_value();
    old.as_object_mut().unwrap().remove("floor");
    assert!(Params::from_value(&old).unwrap().floor);
    old["floor"] = serde_json::json!(false);
    assert!(!Params::from_value(&old).unwrap().floor);
}
