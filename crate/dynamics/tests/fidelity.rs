//! The model against closed-form mechanics and invariants: a fixed rest pose (eq. 2, 5), the
//! gyroscopic term on a static gimbal (eq. 4), a level head that conserves energy and angular
//! momentum, and static friction that holds.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::{
    AxisFriction, CameraState, Drive, Integrator, Params, PreparedStep, kinetic_energy, presets, world_angular_momentum,
};

const DT: f64 = 1.0 / 120.0;

fn run(p: &Params, drive: &Drive, seconds: f64, dt: f64, mut s: CameraState) -> CameraState {
    let prepared = PreparedStep::new(p, dt);
    let n = (seconds / dt).round() as usize;
    for _ in 0..n {
        prepared.step_in_place(&mut s, drive, &physcam_dynamics::EmptyScene);
    }
    s
}

fn push(force: DVec3, torque: DVec3) -> Drive {
    Drive::new(force, torque)
}

#[test]
fn position_control_returns_exactly_to_its_rest_pose() {
    // Position control: thresholds of 1e6 keep every axis static from the first step, so X₀ is
    // the start and θ₀ the start orientation (eq. 2, 5). Each spring is critically damped
    // (k = 10 N/m on 1 kg: ω = √10 s⁻¹; k = 0.5 N·m/rad on I ≈ 0.01–0.02: ω ≈ 5–7 s⁻¹), so once the
    // input stops every deflection decays as (1 + ωt) e^{−ωt}: after 25 s below 1e-30 of its start.
    // The deflections are measured from the fixed rest pose along the axes as they point now, so
    // zero deflection on three independent axes is X = X₀ and q = q₀, whatever the path was.
    let p = presets::position_control();
    let start = CameraState::at_rest(DVec3::new(1.0, 2.0, 3.0), DQuat::from_rotation_y(0.4));
    let mut s = start;
    // Loops of sideways force while yawing, forward push while pitching, and back.
    for _ in 0..3 {
        for (f, t) in [
            (DVec3::new(4.0, 0.0, 0.0), DVec3::new(0.0, 0.3, 0.0)),
            (DVec3::new(0.0, 2.0, -3.0), DVec3::new(0.25, 0.0, 0.0)),
            (DVec3::new(-3.0, 0.0, 2.0), DVec3::new(0.0, -0.3, 0.2)),
            (DVec3::new(0.0, -2.0, 0.0), DVec3::new(-0.25, 0.1, -0.2)),
        ] {
            s = run(&p, &push(f, t), 0.7, DT, s);
        }
    }
    assert!((s.position - start.position).length() > 0.1, "the input moved the camera");
    let s = run(&p, &Drive::IDLE, 25.0, DT, s);
    assert!((s.position - start.position).length() < 1e-6, "back to X₀: {:?}", s.position - start.position);
    let angle = 2.0 * (s.orientation.conjugate() * start.orientation).xyz().length().asin();
    assert!(angle < 1e-6, "back to θ₀: {angle} rad");
}

/// Eqs. 4–6 for a body whose x gimbal is static (spring `k`, damping `c`) and whose y and z
/// gimbals are dynamic (viscous `v`): RK4 on `I ω' = −ω × Iω − F`, `q' = ½ q ω`. The free gimbals
/// carry the static one's rest pose with them, so writing `q = q_rest · R_x(φ)` with the rest
/// turning about y and z only, the static gimbal's deflection obeys `φ' = ω_x` (the x part of
/// `q' = ½ q ω`), and `F = (c ω_x + k φ, v ω_y, v ω_z)`.
fn reference_spin(inertia: DVec3, k: f64, c: f64, v: f64, w0: DVec3, seconds: f64, h: f64) -> (DQuat, DVec3) {
    let deriv = |q: DQuat, w: DVec3, phi: f64| {
        let gyro = w.cross(inertia * w);
        let friction = DVec3::new(c * w.x + k * phi, v * w.y, v * w.z);
        let dw = (-gyro - friction) / inertia;
        let dq = q * DQuat::from_xyzw(w.x, w.y, w.z, 0.0) * 0.5;
        (dq, dw, w.x)
    };
    let (mut q, mut w, mut phi) = (DQuat::IDENTITY, w0, 0.0);
    for _ in 0..(seconds / h).round() as usize {
        let (q1, w1, p1) = deriv(q, w, phi);
        let (q2, w2, p2) = deriv(q + q1 * (0.5 * h), w + w1 * (0.5 * h), phi + p1 * 0.5 * h);
        let (q3, w3, p3) = deriv(q + q2 * (0.5 * h), w + w2 * (0.5 * h), phi + p2 * 0.5 * h);
        let (q4, w4, p4) = deriv(q + q3 * h, w + w3 * h, phi + p3 * h);
        q = (q + (q1 + q2 * 2.0 + q3 * 2.0 + q4) * (h / 6.0)).normalize();
        w += (w1 + w2 * 2.0 + w3 * 2.0 + w4) * (h / 6.0);
        phi += (p1 + 2.0 * p2 + 2.0 * p3 + p4) * (h / 6.0);
    }
    (q, w)
}

#[test]
fn a_static_gimbal_keeps_the_gyroscopic_torque() {
    // A body spinning about y and z with its x gimbal static (thresholds too high to leave): eq. 4
    // keeps −(I_z − I_y) ω_y ω_z on x, which the spring and damper then resist. Both integrators
    // must converge to the same model as the step shrinks: at 1e-5 s they match an independent
    // fine RK4 integration of the equations to 1e-4.
    let mut p = presets::acceleration_control();
    let (k, c, v) = (0.5, 0.05, 0.01);
    p.angular = AxisFriction {
        viscous: DVec3::splat(v),
        static_threshold: DVec3::new(1e6, 0.0, 0.0),
        static_speed: DVec3::new(1e6, 0.0, 0.0),
        spring: DVec3::new(k, 0.0, 0.0),
        damping: DVec3::new(c, 0.0, 0.0),
    };
    let w0 = DVec3::new(0.0, 2.0, 1.5);
    let seconds = 1.0;
    let (q_ref, w_ref) = reference_spin(p.principal_inertia(), k, c, v, w0, seconds, 1e-5);
    assert!(w_ref.x.abs() > 1e-2, "the coupling drives the static gimbal: ω_x = {}", w_ref.x);
    for integrator in [Integrator::Stable, Integrator::Paper] {
        p.integrator = integrator;
        let s = run(&p, &Drive::IDLE, seconds, 1e-5, CameraState { angular_velocity: w0, ..CameraState::default() });
        assert_ne!(s.static_mask & 0b001_000, 0, "{integrator:?}: gimbal x is static");
        let dw = (s.angular_velocity - w_ref).length();
        let dq = (s.orientation - q_ref).length().min((s.orientation + q_ref).length());
        assert!(dw < 1e-4 && dq < 1e-4, "{integrator:?}: |Δω| = {dw:e}, |Δq| = {dq:e}");
    }
}

/// A level head (pitch θ, yaw ψ) at rest angle `pitch` with rates `pitch_rate` and `yaw_rate`.
fn head_state(pitch: f64, pitch_rate: f64, yaw_rate: f64) -> CameraState {
    let q = DQuat::from_rotation_y(0.3) * DQuat::from_rotation_x(pitch);
    let up = q.inverse() * DVec3::Y;
    CameraState { angular_velocity: DVec3::X * pitch_rate + up * yaw_rate, ..CameraState::at_rest(DVec3::ZERO, q) }
}

#[test]
fn a_frictionless_level_head_conserves_energy_and_momentum_about_up() {
    // The pan–tilt head's Lagrangian T = ½ I_x θ'² + ½ J(θ) ψ'² (J = I_y cos²θ + I_z sin²θ) has
    // no ψ in it, so p_ψ = J ψ' (the angular momentum about world up) is conserved, and with no
    // friction or torque so is T. Pitching while yawing changes J (I_y ≠ I_z), so ψ' must change
    // with it: a head that kept ψ' would gain or lose energy.
    let mut p = presets::acceleration_control();
    p.locks.horizon = true;
    let start = head_state(0.3, 0.9, 1.4);
    let (e0, l0) = (kinetic_energy(&start, &p), world_angular_momentum(&start, &p).y);
    let mut s = start;
    let mut yaw_rates = Vec::new();
    for _ in 0..1200 {
        s = run(&p, &Drive::IDLE, DT, DT, s);
        let (e, l) = (kinetic_energy(&s, &p), world_angular_momentum(&s, &p).y);
        assert!((e - e0).abs() < 1e-6 * e0, "energy {e} vs {e0} at t = {}", s.time);
        assert!((l - l0).abs() < 1e-6 * l0.abs(), "momentum about up {l} vs {l0} at t = {}", s.time);
        let roll = (s.orientation * DVec3::X).y;
        assert!(roll.abs() < 1e-12, "no roll: {roll}");
        yaw_rates.push(s.angular_velocity.dot(s.orientation.inverse() * DVec3::Y));
    }
    let (lo, hi) = yaw_rates.iter().fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(hi - lo > 0.05, "the yaw rate follows J(θ): {lo}..{hi}");

    // With friction the head only loses energy, and still never rolls.
    let mut damped = p.clone();
    damped.angular = AxisFriction::viscous(0.02);
    let mut s = start;
    let mut last = kinetic_energy(&s, &damped);
    for _ in 0..600 {
        s = run(&damped, &Drive::IDLE, DT, DT, s);
        let e = kinetic_energy(&s, &damped);
        assert!(e <= last * (1.0 + 1e-12), "friction only removes energy: {e} after {last}");
        assert!((s.orientation * DVec3::X).y.abs() < 1e-12);
        last = e;
    }
    assert!(last < 0.6 * kinetic_energy(&start, &damped));
}

#[test]
fn static_friction_holds_an_axis_with_no_spring() {
    // §3.3: below the threshold force "the camera will stay stationary". A static axis with no
    // spring and no damping has nothing else acting on it, so it stays exactly where it is.
    let mut p = presets::acceleration_control();
    p.linear = AxisFriction {
        viscous: DVec3::splat(1.0),
        static_threshold: DVec3::splat(2.0),
        static_speed: DVec3::splat(0.5),
        spring: DVec3::ZERO,
        damping: DVec3::ZERO,
    };
    let start = CameraState { linear_velocity: DVec3::new(0.3, 0.0, 0.0), ..CameraState::default() };
    // It entered the static state moving at 0.3 m/s (< v_s): held, it stops.
    let s = run(&p, &push(DVec3::new(1.5, 0.0, -1.0), DVec3::ZERO), 2.0, DT, start);
    assert_eq!(s.static_mask & 0b111, 0b111);
    assert_eq!(s.position, start.position, "held in place");
    assert_eq!(s.linear_velocity, DVec3::ZERO);
    // Above the threshold it breaks away.
    let s = run(&p, &push(DVec3::new(2.5, 0.0, 0.0), DVec3::ZERO), 1.0, DT, s);
    assert!(s.position.x > 0.5, "{}", s.position.x);
}

#[test]
fn the_paper_integrator_replays_in_steps_of_exactly_dt() {
    // Eq. B3's result depends on Δt, so a replay must not split steps at row or output times: it
    // equals stepping `step()` at exactly dt, each row taking effect at the first step that
    // starts at or after it.
    use physcam_dynamics::replay::{InputRow, InputStream, replay};
    let mut p = presets::hand_held();
    p.integrator = Integrator::Paper;
    let dt = 0.01;
    let rows = InputStream {
        changes: vec![
            InputRow { at: 0.0, drive: push(DVec3::new(1.0, 0.0, -3.0), DVec3::new(0.0, 0.06, 0.0)) },
            InputRow { at: 0.123, drive: push(DVec3::new(-1.0, 0.5, 0.0), DVec3::ZERO) },
            InputRow { at: 0.3, drive: Drive::IDLE },
            InputRow { at: 0.4567, drive: Drive::IDLE },
        ],
    };
    let mut times = Vec::new();
    let end = replay(&p, &rows, CameraState::default(), dt, Some(0.05), &physcam_dynamics::EmptyScene, |s| times.push(s.time));
    let mut s = CameraState::default();
    for k in 0..46 {
        let t0 = f64::from(k) * dt;
        // Row 0.123 first acts on the step starting at 0.13; row 0.3 on the step starting at 0.3.
        let drive = if t0 < 0.125 {
            rows.changes[0].drive
        } else if t0 < 0.295 {
            rows.changes[1].drive
        } else {
            Drive::IDLE
        };
        s = physcam_dynamics::step(&s, &p, &drive, dt);
    }
    assert_eq!(end.position, s.position, "46 steps of exactly dt, ending at the first step end after 0.4567");
    assert_eq!(end.orientation, s.orientation);
    assert!((end.time - 0.46).abs() < 1e-12);
    // Output at 0, at the first step end at or after each multiple of 0.05, and at the end.
    let expected = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.46];
    assert_eq!(times.len(), expected.len(), "{times:?}");
    for (t, e) in times.iter().zip(expected) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
}

#[test]
fn a_static_tilt_gimbal_holds_its_tilt_while_the_camera_pans_round() {
    // Pitch and roll static (below T_s), yaw free: the camera pans two full turns under a yaw
    // torque while a small pitch torque T deflects the pitch spring by T/k. The free yaw carries
    // the rest pose with it, so the spring measures the tilt alone however far the camera has
    // panned (from the fixed start orientation the tilt would be lost at half a turn), and on
    // release the camera comes back level: body x and z horizontal.
    let mut p = presets::acceleration_control();
    let i = p.principal_inertia();
    let k = 1.0;
    p.angular = AxisFriction {
        viscous: DVec3::splat(0.1),
        static_threshold: DVec3::new(0.05, 0.0, 0.05),
        static_speed: DVec3::new(0.8, 0.0, 0.8),
        spring: DVec3::splat(k),
        damping: (i * k).powf(0.5) * 2.0, // critical
    };
    let mut s = run(&p, &push(DVec3::ZERO, DVec3::new(0.02, 0.1, 0.0)), 2.0, DT, CameraState::default());
    let mut panned = 0.0;
    while panned < 4.0 * std::f64::consts::PI {
        let before = s.forward();
        s = run(&p, &push(DVec3::ZERO, DVec3::new(0.02, 0.1, 0.0)), DT, DT, s);
        panned += before.cross(s.forward()).y.abs().asin();
        assert_eq!(s.static_mask & 0b101_000, 0b101_000, "pitch and roll stay static");
        assert!((s.angular_deflection.x - 0.02 / k).abs() < 2e-3, "tilt T/k while panning: {}", s.angular_deflection.x);
    }
    let s = run(&p, &Drive::IDLE, 20.0, DT, s);
    let (right, back) = (s.orientation * DVec3::X, s.orientation * DVec3::Z);
    assert!(right.y.abs() < 1e-6 && back.y.abs() < 1e-6, "level again: {right:?} {back:?}");
}

#[test]
fn a_level_head_with_a_constant_yaw_moment_is_exact_per_axis() {
    // With I_y = I_z the yaw moment J(θ) = I_y cos²θ + I_z sin²θ is constant, so J' = 0 and the
    // head's equations decouple: I_x θ'' = τ − k θ' and J ψ'' = 0. With I_x = 1, k = 1 N·m·s/rad,
    // τ = ½ N·m from rest: θ' = ½ (1 − e^{−t}), θ = ½ (t − 1 + e^{−t}), while the frictionless yaw
    // keeps ψ' = 1 rad/s, ψ = t. The free head's flow and the viscous step then commute, so the
    // stable step is exact, as the per-axis steps of every other mount are.
    let mut p = presets::acceleration_control();
    p.locks.horizon = true;
    p.floor = false;
    p.inertia = Some(DVec3::new(1.0, 2.0, 2.0));
    p.angular = AxisFriction { viscous: DVec3::new(1.0, 0.0, 0.0), ..AxisFriction::FREE };
    let start = CameraState { angular_velocity: DVec3::Y, ..CameraState::default() };
    for dt in [1e-3, 1e-2] {
        let t = 2.0;
        let s = run(&p, &push(DVec3::ZERO, DVec3::new(0.5, 0.0, 0.0)), t, dt, start);
        let pitch = 0.5 * (t - 1.0 + (-t).exp());
        let pitch_rate = 0.5 * (1.0 - (-t).exp());
        let want = DQuat::from_rotation_y(t) * DQuat::from_rotation_x(pitch);
        let angle = 2.0 * (s.orientation.conjugate() * want).xyz().length().asin();
        let up = s.orientation.inverse() * DVec3::Y;
        let (rate, yaw_rate) = (s.angular_velocity.x, s.angular_velocity.dot(up));
        assert!(angle < 1e-9, "dt = {dt}: orientation off by {angle:e} rad");
        assert!((rate - pitch_rate).abs() < 1e-9, "dt = {dt}: pitch rate {rate} vs {pitch_rate}");
        assert!((yaw_rate - 1.0).abs() < 1e-9, "dt = {dt}: yaw rate {yaw_rate}");
    }
}
