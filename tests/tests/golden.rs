//! Golden trajectories: whole runs through the replay path compared with closed-form solutions.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::replay::{InputRow, InputStream, replay};
use physcam_dynamics::{CameraState, Drive, EmptyScene, presets};

fn rows(spec: &[(f64, [f64; 6])]) -> InputStream {
    let changes =
        spec.iter().map(|(t, w)| InputRow { at: *t, drive: Drive::new(DVec3::new(w[0], w[1], w[2]), DVec3::new(w[3], w[4], w[5])) });
    InputStream { changes: changes.collect() }
}

#[test]
fn velocity_control_step_response_at_every_output() {
    let p = presets::velocity_control();
    let (m, c, f) = (p.mass, p.linear.viscous.x, 2.0);
    let input = rows(&[(0.0, [f, 0.0, 0.0, 0.0, 0.0, 0.0]), (2.0, [0.0; 6]), (4.0, [0.0; 6])]);
    let mut out = Vec::new();
    replay(&p, &input, CameraState::default(), 1.0 / 120.0, Some(0.25), &EmptyScene, |s| out.push(*s));
    assert_eq!(out.len(), 17);
    let tau = m / c;
    for s in out {
        let t = s.time;
        let (x, v) = if t <= 2.0 {
            (f / c * (t - tau * (1.0 - (-t / tau).exp())), f / c * (1.0 - (-t / tau).exp()))
        } else {
            let v2 = f / c * (1.0 - (-2.0 / tau).exp());
            let x2 = f / c * (2.0 - tau * (1.0 - (-2.0 / tau).exp()));
            (x2 + v2 * tau * (1.0 - (-(t - 2.0) / tau).exp()), v2 * (-(t - 2.0) / tau).exp())
        };
        assert!((s.position.x - x).abs() < 1e-9, "t={t}: {} vs {x}", s.position.x);
        assert!((s.linear_velocity.x - v).abs() < 1e-9, "t={t}");
    }
}

#[test]
fn constant_yaw_rate_under_angular_velocity_control() {
    let mut p = presets::velocity_control();
    p.angular.viscous = DVec3::splat(1e3); // time constant ~2e-5 s: the rate is T/c at once
    let t_yaw = 0.5; // N·m → 5e-4 rad/s
    let input = rows(&[(0.0, [0.0, 0.0, 0.0, 0.0, t_yaw, 0.0]), (100.0, [0.0; 6])]);
    let end = replay(&p, &input, CameraState::default(), 1.0 / 120.0, None, &EmptyScene, |_| {});
    let expect = DQuat::from_rotation_y(t_yaw / 1e3 * 100.0);
    // Within one step's turn (the split lags a torque that switches on at t = 0 by under a step).
    let one_step = t_yaw / 1e3 / 120.0;
    assert!(end.orientation.angle_between(expect) <= one_step * 1.01, "{:?}", end.orientation);
}
