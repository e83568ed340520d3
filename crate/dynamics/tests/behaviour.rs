//! Closed-form checks of each behaviour of the paper's camera (§2–§4).
//!
//! Each test drives the camera with a constant wrench and compares against the analytic solution of
//! the per-axis equation `m x'' + c x' + k x = F` (or its rotational analogue), or against an
//! invariant: world angular momentum and energy of a torque-free body, the level horizon, locks.
#![allow(missing_docs, clippy::unwrap_used, clippy::field_reassign_with_default)]

use glam::{DQuat, DVec3};
use physcam_dynamics::{
    AxisFriction, CameraState, Drive, FixedStepper, Integrator, Locks, Params, blend, kinetic_energy, presets, step, step_in,
    world_angular_momentum,
};

const DT: f64 = 1.0 / 120.0;

fn run(params: &Params, drive: &Drive, seconds: f64, dt: f64, mut s: CameraState) -> CameraState {
    let n = (seconds / dt).round() as usize;
    for _ in 0..n {
        s = step(&s, params, drive, dt);
    }
    s
}

fn force(x: f64, y: f64, z: f64) -> Drive {
    Drive::new(DVec3::new(x, y, z), DVec3::ZERO)
}

fn torque(x: f64, y: f64, z: f64) -> Drive {
    Drive::new(DVec3::ZERO, DVec3::new(x, y, z))
}

#[test]
fn acceleration_control_is_newtons_second_law() {
    let p = presets::acceleration_control();
    let s = run(&p, &force(0.0, 0.0, -2.0), 1.5, DT, CameraState::default());
    // x = F t² / 2m, v = F t / m, and no rotation.
    assert!((s.position.z + 2.0 * 1.5 * 1.5 / 2.0).abs() < 1e-9, "{:?}", s.position);
    assert!((s.linear_velocity.z + 3.0).abs() < 1e-9);
    assert!(s.position.x.abs() < 1e-12 && s.position.y.abs() < 1e-12);
    // Released, it keeps its velocity forever.
    let later = run(&p, &Drive::IDLE, 10.0, DT, s);
    assert!((later.linear_velocity.z + 3.0).abs() < 1e-9);
    assert!((later.position.z - (s.position.z - 30.0)).abs() < 1e-6);
}

#[test]
fn velocity_control_time_constant_and_terminal_speed() {
    let p = presets::velocity_control();
    let (m, c, f) = (p.mass, p.linear.viscous.z, 1.0);
    let tau = m / c;
    let s = run(&p, &force(0.0, 0.0, -f), tau, DT, CameraState::default());
    // After one time constant, 1 − 1/e of the terminal speed F/c.
    let expect = f / c * (1.0 - (-1.0f64).exp());
    assert!((s.linear_velocity.z + expect).abs() < 1e-9, "{} vs {}", s.linear_velocity.z, -expect);
    let s = run(&p, &force(0.0, 0.0, -f), 5.0, DT, s);
    assert!((s.speed() - f / c).abs() < 1e-6);
    // Released, it stops: speed decays by e every tau.
    let stopped = run(&p, &Drive::IDLE, 10.0 * tau, DT, s);
    assert!((stopped.speed() / s.speed() - (-10.0f64).exp()).abs() < 1e-9);
}

#[test]
fn static_hold_deflects_the_spring_then_pops_back() {
    let mut p = presets::acceleration_control();
    p.linear = AxisFriction {
        viscous: DVec3::splat(1.0),
        static_threshold: DVec3::splat(5.0),
        static_speed: DVec3::splat(1.0),
        spring: DVec3::splat(20.0),
        damping: DVec3::splat(2.0 * 20f64.sqrt()), // critical for 1 kg
    };
    let s = run(&p, &force(3.0, 0.0, 0.0), 5.0, DT, CameraState::default());
    // Below threshold: static, deflected by F/k.
    assert_eq!(s.static_mask & 0b111, 0b111);
    assert!((s.position.x - 3.0 / 20.0).abs() < 1e-6, "{}", s.position.x);
    // Released: back to where it entered the static state.
    let back = run(&p, &Drive::IDLE, 5.0, DT, s);
    assert!(back.position.length() < 1e-6, "{:?}", back.position);
    // Above threshold: breaks away and keeps going.
    let moving = run(&p, &force(6.0, 0.0, 0.0), 2.0, DT, back);
    assert_eq!(moving.static_mask & 1, 0);
    assert!(moving.position.x > 3.0, "{}", moving.position.x);
}

#[test]
fn zero_threshold_is_never_static() {
    let mut p = presets::acceleration_control();
    p.linear.spring = DVec3::splat(100.0);
    p.linear.static_speed = DVec3::splat(10.0); // force threshold stays 0
    let s = run(&p, &force(1.0, 0.0, 0.0), 1.0, DT, CameraState::default());
    assert_eq!(s.static_mask, 0);
    assert!((s.position.x - 0.5).abs() < 1e-9);
}

#[test]
fn rotational_static_spring_and_breakaway() {
    let mut p = presets::acceleration_control();
    let i = p.principal_inertia();
    p.angular = AxisFriction {
        viscous: DVec3::splat(0.1),
        static_threshold: DVec3::splat(0.5),
        static_speed: DVec3::splat(2.0),
        spring: DVec3::splat(2.0),
        damping: (i * 8.0).powf(0.5), // 2 sqrt(k I): critical
    };
    let s = run(&p, &torque(0.0, 0.2, 0.0), 5.0, DT, CameraState::default());
    let (axis, angle) = s.orientation.to_axis_angle();
    assert!((angle - 0.1).abs() < 1e-5 && (axis.y - 1.0).abs() < 1e-6, "deflection T/k = 0.1 rad, got {angle} about {axis}");
    assert_ne!(s.static_mask & (1 << 4), 0);
    let back = run(&p, &Drive::IDLE, 5.0, DT, s);
    assert!(back.orientation.angle_between(DQuat::IDENTITY) < 1e-5);
    let turning = run(&p, &torque(0.0, 0.6, 0.0), 1.0, DT, back);
    assert_eq!(turning.static_mask & (1 << 4), 0);
    assert!(turning.angular_velocity.y > 1.0);
}

#[test]
fn rotational_velocity_control() {
    let p = presets::velocity_control();
    let i = p.principal_inertia();
    let c = p.angular.viscous.x;
    let s = run(&p, &torque(0.05, 0.0, 0.0), i.x / c, DT, CameraState::default());
    let expect = 0.05 / c * (1.0 - (-1.0f64).exp());
    assert!((s.angular_velocity.x - expect).abs() < 1e-9, "{} vs {expect}", s.angular_velocity.x);
    // Pitching about body x only: the view tilts up, no yaw or roll.
    assert!(s.angular_velocity.y.abs() < 1e-12 && s.angular_velocity.z.abs() < 1e-12);
    assert!(s.forward().y > 0.0);
}

#[test]
fn locks_hold_exactly() {
    let mut p = presets::acceleration_control();
    p.locks = Locks { linear: [true, false, true], angular: [true, false, true], horizon: false };
    let d = Drive::new(DVec3::new(3.0, 1.0, -2.0), DVec3::new(0.3, 0.1, 0.2));
    let s = run(&p, &d, 3.0, DT, CameraState::default());
    assert_eq!(s.angular_velocity.x, 0.0);
    assert_eq!(s.angular_velocity.z, 0.0);
    // Only yaw: the orientation is a pure rotation about world y.
    assert_eq!(s.orientation.x, 0.0);
    assert_eq!(s.orientation.z, 0.0);
    // Only the body y rail moves, and body y stays world y under pure yaw.
    assert_eq!(s.position.x, 0.0);
    assert_eq!(s.position.z, 0.0);
    assert!(s.position.y > 1.0);
    // Tripod: no translation whatever the force.
    let t = presets::tripod();
    let s = run(&t, &d, 3.0, DT, CameraState::default());
    assert_eq!(s.position, DVec3::ZERO);
    assert_eq!(s.linear_velocity, DVec3::ZERO);
}

#[test]
fn rail_moves_along_one_line_only() {
    let p = presets::rail();
    let d = Drive::new(DVec3::new(3.0, 1.0, -2.0), DVec3::new(0.3, 0.1, 0.2));
    let s = run(&p, &d, 2.0, DT, CameraState::default());
    assert_eq!(s.orientation, DQuat::IDENTITY);
    assert_eq!((s.position.x, s.position.y), (0.0, 0.0));
    assert!(s.position.z < -0.5);
}

#[test]
fn body_frame_force_follows_the_turning_camera() {
    // Velocity control, yawing at a steady rate while pushing forward: the velocity stays along the
    // current view direction (lagging by the time constant), so the path curves.
    let mut p = presets::velocity_control();
    p.linear.viscous = DVec3::splat(200.0);
    let d = Drive::new(DVec3::new(0.0, 0.0, -200.0), DVec3::new(0.0, 0.1, 0.0));
    let s = run(&p, &d, 8.0, DT, CameraState::default());
    let v = s.linear_velocity.normalize();
    assert!(v.dot(s.forward()) > 0.999, "velocity {v} vs forward {}", s.forward());
    let yaw = s.angular_velocity.y * 8.0; // about 8 rad of turning
    assert!(yaw > 6.0);
    // Turned by more than a half circle: the camera came back towards its start.
    assert!(s.position.length() < 8.0 * 1.0, "path curves: {:?}", s.position);
}

#[test]
fn lock_horizon_keeps_the_horizon_level_while_yawing_and_pitching() {
    let mut p = presets::velocity_control();
    p.locks.horizon = true;
    let mut s = CameraState::default();
    let d = Drive::new(DVec3::new(0.5, 0.0, -1.0), DVec3::new(0.03, 0.05, 0.02));
    let mut max_roll: f64 = 0.0;
    let mut pitched = false;
    for k in 0..6000 {
        let d = if k % 1000 < 500 { d } else { Drive::new(DVec3::ZERO, DVec3::new(-0.04, 0.05, -0.03)) };
        s = step(&s, &p, &d, DT);
        let right = s.orientation * DVec3::X;
        max_roll = max_roll.max(right.y.abs());
        pitched |= s.forward().y.abs() > 0.2;
    }
    assert!(max_roll < 1e-12, "roll relative to world up: {max_roll}");
    assert!(pitched, "pitch stayed free");
    // Without the horizon lock, locking body roll alone lets the horizon drift.
    let mut p2 = presets::velocity_control();
    p2.locks.angular[2] = true;
    let mut s = CameraState::default();
    for _ in 0..1000 {
        s = step(&s, &p2, &Drive::new(DVec3::ZERO, DVec3::new(0.03, 0.05, 0.0)), DT);
    }
    assert!((s.orientation * DVec3::X).y.abs() > 0.05, "body roll lock alone drifts");
}

#[test]
fn walkthrough_keeps_eye_height_while_looking_down() {
    let p = presets::walkthrough();
    let s0 = CameraState::at_rest(DVec3::new(0.0, 1.7, 0.0), DQuat::from_rotation_x(-0.5));
    let s = run(&p, &force(0.0, 0.0, -4.0), 3.0, DT, s0);
    assert_eq!(s.position.y, 1.7);
    assert!(s.position.z < -1.0);
}

#[test]
fn torque_free_body_conserves_energy_and_momentum() {
    let p = Params { inertia: Some(DVec3::new(1.0, 2.0, 3.0)), ..presets::acceleration_control() };
    let mut s = CameraState::default();
    s.angular_velocity = DVec3::new(0.3, 0.02, 1.1);
    let e0 = kinetic_energy(&s, &p);
    let l0 = world_angular_momentum(&s, &p);
    let mut worst_e: f64 = 0.0;
    for _ in 0..120 * 600 {
        s = step(&s, &p, &Drive::IDLE, DT);
        worst_e = worst_e.max((kinetic_energy(&s, &p) - e0).abs() / e0);
    }
    let dl = (world_angular_momentum(&s, &p) - l0).length() / l0.length();
    assert!(worst_e < 1e-5, "energy error {worst_e} over 10 minutes");
    assert!(dl < 1e-10, "world angular momentum error {dl}");
}

#[test]
fn intermediate_axis_is_unstable() {
    let p = Params { inertia: Some(DVec3::new(1.0, 2.0, 3.0)), ..presets::acceleration_control() };
    let spin = |w: DVec3| {
        let mut s = CameraState::default();
        s.angular_velocity = w;
        let mut worst: f64 = 0.0;
        for _ in 0..120 * 60 {
            s = step(&s, &p, &Drive::IDLE, DT);
            worst = worst.max((s.angular_velocity.normalize() - w.normalize()).length());
        }
        worst
    };
    // Spinning about the smallest or largest axis (x, z) with a small wobble stays close.
    assert!(spin(DVec3::new(2.0, 0.01, 0.01)) < 0.05);
    assert!(spin(DVec3::new(0.01, 0.01, 2.0)) < 0.05);
    // About the intermediate axis (y) the wobble grows until the spin flips.
    assert!(spin(DVec3::new(0.01, 2.0, 0.01)) > 1.5);
}

#[test]
fn extreme_stiffness_and_friction_at_30_hz_stay_finite() {
    for &(mass, k) in &[(0.01, 1e6), (1.0, 1e6), (1e6, 1e6), (0.01, 0.0)] {
        let friction = AxisFriction {
            viscous: DVec3::splat(k),
            static_threshold: DVec3::splat(1e6),
            static_speed: DVec3::splat(1e6),
            spring: DVec3::splat(k),
            damping: DVec3::new(0.0, k, 1e-3),
        };
        let p = Params { mass, linear: friction, angular: friction, ..presets::acceleration_control() };
        let d = Drive::new(DVec3::splat(1e3), DVec3::splat(1e3));
        let mut s = CameraState::default();
        s.linear_velocity = DVec3::splat(100.0);
        for _ in 0..3000 {
            s = step(&s, &p, &d, 1.0 / 30.0);
            assert!(s.is_finite());
        }
        // An undamped stiff spring must not gain energy: the deflection stays bounded by its start.
        assert!(s.linear_deflection.x.abs() < 1e3 / k.max(1e-9) * 2.0 + 100.0 / (k / mass).sqrt().max(1e-9) + 1e3);
    }
}

#[test]
fn step_sizes_agree() {
    for preset in physcam_dynamics::PRESETS {
        let p = (preset.build)();
        let d = Drive::new(DVec3::new(0.4, 0.2, -1.0), DVec3::new(0.01, 0.02, 0.005));
        let a = run(&p, &d, 2.0, 1.0 / 120.0, CameraState::default());
        let b = run(&p, &d, 2.0, 1.0 / 960.0, CameraState::default());
        let scale = b.position.length().max(0.1);
        assert!((a.position - b.position).length() / scale < 2e-2, "{}: {:?} vs {:?}", preset.name, a.position, b.position);
        assert!(a.orientation.angle_between(b.orientation) < 2e-2, "{}", preset.name);
    }
}

#[test]
fn the_frame_rate_does_not_change_the_trajectory() {
    let p = presets::hand_held();
    let d = Drive::new(DVec3::new(1.0, 3.0, -4.0), DVec3::new(0.04, 0.08, 0.0));
    for hz in [30.0, 60.0, 144.0] {
        let mut st = FixedStepper::new(CameraState::default(), DT);
        let mut steps = 0;
        let mut frames = 0;
        while steps < 360 {
            steps += st.advance(&p, &d, 1.0 / hz, &physcam_dynamics::EmptyScene, |_, _| {});
            frames += 1;
        }
        // The physics state after N steps is bit-identical to stepping directly, whatever the rate.
        let direct = run(&p, &d, f64::from(steps) * DT, DT, CameraState::default());
        assert_eq!(st.state().position, direct.position, "{hz} Hz");
        assert_eq!(st.state().orientation, direct.orientation, "{hz} Hz");
        // The displayed pose is interpolated at the frame's time, within one step of physics time.
        let shown = st.display();
        let frame_time = f64::from(frames) / hz;
        assert!((shown.time - frame_time).abs() < 1e-9 + DT, "{hz} Hz: shown {} at {frame_time}", shown.time);
    }
}

#[test]
fn brake_stops_faster() {
    for p in [presets::velocity_control(), presets::acceleration_control()] {
        let moving = run(&p, &force(0.0, 0.0, -4.0), 1.0, DT, CameraState::default());
        let coast = run(&p, &Drive::IDLE, 0.5, DT, moving);
        let braked = run(&p, &Drive { brake: true, ..Drive::IDLE }, 0.5, DT, moving);
        assert!(braked.speed() < 0.2 * coast.speed().max(1e-9) || braked.speed() < 1e-3, "{} vs {}", braked.speed(), coast.speed());
    }
}

#[test]
fn viscosity_field_slows_the_camera_near_objects() {
    let mut p = presets::acceleration_control();
    p.field.enabled = true;
    let wall = |x: DVec3| (x.z + 10.0).abs(); // a wall at z = −10
    let d = force(0.0, 0.0, -1.0);
    let mut s = CameraState::default();
    for _ in 0..120 * 30 {
        s = step_in(&s, &p, &d, DT, &wall);
    }
    // Far away it accelerates freely; near the wall the field's friction caps speed at F/k_near.
    assert!(s.position.z > -10.0, "stopped before the wall: {}", s.position.z);
    assert!(s.speed() < 1.0 / p.field.linear * 1.01, "speed {}", s.speed());
    assert_eq!(p.field.weight(10.0), 0.0);
    assert_eq!(p.field.weight(0.1), 1.0);
    assert!(p.field.weight(1.5) > 0.0 && p.field.weight(1.5) < 1.0);
}

#[test]
fn paper_integrator_diverges_beyond_omega_dt_2() {
    let mut p = presets::position_control();
    p.integrator = Integrator::Paper;
    p.linear.damping = DVec3::ZERO;
    let k = p.linear.spring.x;
    let omega = (k / p.mass).sqrt();
    let amplitude = |dt: f64| {
        let mut s = step(&CameraState::default(), &p, &force(1.0, 0.0, 0.0), dt);
        let mut worst: f64 = 0.0;
        for _ in 0..400 {
            s = step(&s, &p, &Drive::IDLE, dt);
            worst = worst.max(s.position.x.abs());
        }
        worst
    };
    assert!(amplitude(1.9 / omega) < 1.0, "stable below the boundary");
    assert!(amplitude(2.1 / omega) > 1e6, "diverges above the boundary");
    // The stable integrator at the same steps stays bounded.
    p.integrator = Integrator::Stable;
    let s = run(&p, &force(1.0, 0.0, 0.0), 100.0, 2.1 / omega, CameraState::default());
    assert!(s.position.x.abs() < 1.0);
}

#[test]
fn paper_integrator_matches_the_stable_one_at_small_steps() {
    for preset in [presets::velocity_control(), presets::hand_held(), presets::acceleration_control()] {
        let mut paper = preset.clone();
        paper.integrator = Integrator::Paper;
        let d = force(0.5, 0.0, -1.0);
        let a = run(&paper, &d, 1.0, 1e-4, CameraState::default());
        let b = run(&preset, &d, 1.0, 1e-4, CameraState::default());
        assert!((a.position - b.position).length() < 1e-3 * b.position.length().max(0.01), "{:?} vs {:?}", a.position, b.position);
    }
}

#[test]
fn blend_sweeps_every_decade_and_keeps_the_ends() {
    let a = presets::acceleration_control();
    let mut b = presets::acceleration_control();
    b.linear.viscous = DVec3::splat(1e6);
    assert_eq!(blend(&a, &b, 0.0).linear.viscous.x, 0.0);
    assert!((blend(&a, &b, 1.0).linear.viscous.x - 1e6).abs() < 1e-3);
    let mut last = 0.0;
    for i in 1..=20 {
        let v = blend(&a, &b, f64::from(i) / 20.0).linear.viscous.x;
        assert!(v > last);
        // No jump bigger than a factor 10 between 5 % steps (apart from leaving zero).
        if last > 1e-2 {
            assert!(v / last < 10.0, "{last} -> {v}");
        }
        last = v;
    }
    let mid = blend(&presets::velocity_control(), &presets::dolly(), 0.5);
    assert!((mid.mass - 10f64.sqrt()).abs() < 1e-12);
}

#[test]
fn bad_dt_or_input_leaves_the_state_unchanged() {
    let p = Params::default();
    let s = CameraState { linear_velocity: DVec3::X, ..CameraState::default() };
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(step(&s, &p, &Drive::IDLE, dt), s);
    }
    assert_eq!(step(&s, &p, &force(f64::NAN, 0.0, 0.0), DT), s);
}
