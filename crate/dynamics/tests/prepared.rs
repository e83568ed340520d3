//! The prepared step against the one-shot step, and the order of accuracy of the integrator.
//!
//! [`PreparedStep`] computes the mount's per-axis coefficients once; [`step_in`] computes the ones
//! it needs each call. They must agree to the bit in every regime (otherwise a path recorded in the
//! viewer, which steps prepared, would replay differently), and the integrator they share must be
//! second order: halving the step quarters the error, with the gyroscopic coupling, the mount's
//! friction and body-frame forces all acting at once.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::{CameraState, Drive, FixedStepper, Integrator, PRESETS, Params, PreparedStep, presets, step, step_in};

/// A deterministic wandering drive: pushes and twists that change every few steps, crossing the
/// static thresholds, with the brake held now and then.
fn drive_at(k: usize) -> Drive {
    let t = k as f64 * 0.37;
    let force = DVec3::new((t * 0.9).sin() * 3.0, (t * 0.5).cos() * 1.5, -(t * 0.3).sin().abs() * 4.0);
    let torque = DVec3::new((t * 0.7).cos() * 0.06, (t * 1.1).sin() * 0.08, (t * 0.4).sin() * 0.03);
    let scale = if (k / 40).is_multiple_of(3) { 0.1 } else { 1.0 }; // below the thresholds part of the time
    Drive { wrench: physcam_dynamics::Wrench { force: force * scale, torque: torque * scale }, brake: (k / 55) % 4 == 1 }
}

fn variants() -> Vec<(String, Params)> {
    let mut out = Vec::new();
    for preset in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut p = (preset.build)();
            p.integrator = integrator;
            out.push((format!("{}/{}", preset.name, integrator.name()), p.clone()));
            let mut field = p.clone();
            field.field.enabled = true;
            out.push((format!("{}/{}/field", preset.name, integrator.name()), field));
            let mut level = p;
            level.locks.horizon = !level.locks.horizon;
            out.push((format!("{}/{}/horizon toggled", preset.name, integrator.name()), level));
        }
    }
    out
}

#[test]
fn prepared_and_one_shot_steps_agree_to_the_bit() {
    // A floor 2 m below the start, so the field's weight changes along the path.
    let floor = |p: DVec3| (p.y + 2.0).abs();
    for (name, params) in variants() {
        let dt = 1.0 / 120.0;
        let prepared = PreparedStep::new(&params, dt);
        let start = CameraState::at_rest(DVec3::ZERO, DQuat::from_rotation_z(0.2) * DQuat::from_rotation_x(-0.3));
        let (mut a, mut b, mut c) = (start, start, start);
        for k in 0..600 {
            let d = drive_at(k);
            a = prepared.step(&a, &d, &floor);
            b = step_in(&b, &params, &d, dt, &floor);
            prepared.step_in_place(&mut c, &d, &floor);
            assert!(a == b, "{name}: differ at step {k}:\n{a:?}\n{b:?}");
            assert!(a == c, "{name}: in place differs at step {k}");
        }
        assert!(a.is_finite(), "{name}");
        assert!(a != start, "{name}: the drive moved the camera");
    }
}

#[test]
fn the_stepper_prepares_again_when_the_parameters_change() {
    let mut p = presets::velocity_control();
    let mut stepper = FixedStepper::new(CameraState::default(), 1.0 / 120.0);
    let mut direct = CameraState::default();
    for frame in 0..240 {
        if frame == 120 {
            p = presets::hand_held(); // switched mid-run, as the panel does
        }
        let d = drive_at(frame);
        let n = stepper.advance(&p, &d, 1.0 / 60.0, &physcam_dynamics::EmptyScene, |_, _| {});
        for _ in 0..n {
            direct = step(&direct, &p, &d, 1.0 / 120.0);
        }
        assert!(*stepper.state() == direct, "frame {frame}");
    }
}

/// Error of the state after `seconds` at step `dt` against a run at a 64× finer step.
fn error_at(params: &Params, drive: &Drive, start: CameraState, seconds: f64, dt: f64) -> (f64, f64) {
    let run = |h: f64| {
        let prepared = PreparedStep::new(params, h);
        let mut s = start;
        for _ in 0..(seconds / h).round() as usize {
            s = prepared.step(&s, drive, &physcam_dynamics::EmptyScene);
        }
        s
    };
    let (coarse, fine) = (run(dt), run(dt / 64.0));
    (coarse.orientation.angle_between(fine.orientation), (coarse.position - fine.position).length())
}

#[test]
fn the_stable_integrator_is_second_order() {
    // An asymmetric body spinning about all three axes (strong gyroscopic coupling) on a mount
    // with light friction, twisted and pushed in its own frame: every part of the split acts.
    let mut p = presets::velocity_control();
    p.inertia = Some(DVec3::new(0.02, 0.035, 0.05));
    p.angular.viscous = DVec3::new(0.004, 0.006, 0.002);
    p.linear.viscous = DVec3::splat(0.5);
    let d = Drive::new(DVec3::new(0.4, 0.2, -1.0), DVec3::new(0.01, -0.02, 0.015));
    let start = CameraState { angular_velocity: DVec3::new(1.5, 0.4, -2.0), ..CameraState::default() };
    let errors: Vec<(f64, f64)> = [1.0 / 30.0, 1.0 / 60.0, 1.0 / 120.0].iter().map(|&dt| error_at(&p, &d, start, 2.0, dt)).collect();
    for pair in errors.windows(2) {
        let (angle_ratio, position_ratio) = (pair[0].0 / pair[1].0, pair[0].1 / pair[1].1);
        assert!((3.2..5.0).contains(&angle_ratio), "orientation error ratio {angle_ratio} (errors {errors:?})");
        assert!((3.2..5.0).contains(&position_ratio), "position error ratio {position_ratio} (errors {errors:?})");
    }
    assert!(errors[2].0 < 1e-3, "orientation error at 120 Hz: {errors:?}");
}
