//! One time step of the camera: static/dynamic switching per axis (§2.2), then either integrator.
//!
//! # The stable integrator
//! Rotation is a Strang split: half a step of the free rigid body (Euler's equations with the
//! gyroscopic term ω × Iω, eq. 4/A2), the mount's per-axis forces over a whole step, then the other
//! half of the free body. The free body is integrated by the splitting of Dullweber, Leimkuhler and
//! McLachlan (rotations about one principal axis at a time), which keeps world angular momentum
//! exactly and energy to within a bounded oscillation. The mount part solves each gimbal's
//! `I ω' = T − c ω − k θ` exactly ([`crate::axis`]), so it is stable for any friction and spring.
//! When an axis is static or locked the body is not free: the gyroscopic coupling is taken by the
//! mount and only the dynamic axes turn. Static axes turn by their exact spring deflection.
//!
//! Translation solves each rail exactly in the mount's frame at mid-step orientation: the body frame,
//! or with the horizon locked the level (heading) frame.
//!
//! # The paper's integrator
//! Eq. B3 for each of the six axes, with `a` the mass or moment, `b` the viscous or spring damping,
//! `c` the spring constant while static, and `d` the gyroscopic term held constant over the step
//! (Appendix B). The previous position `x_{t−Δt}` is recovered from the stored velocity as
//! `x_t − v Δt`, and the new velocity is the backward difference `(x_{t+Δt} − x_t)/Δt`.

use glam::{DMat3, DQuat, DVec3};

use crate::axis;
use crate::params::{AxisFriction, Integrator, Params};
use crate::state::{CameraState, Drive, angular_bit, linear_bit};

/// The distance from a point to the scene's geometry, for parameter fields (§4).
pub trait DistanceField {
    /// Distance in metres from `point` (world) to the nearest scene surface; `f64::INFINITY` if none.
    fn distance(&self, point: DVec3) -> f64;
}

/// A scene with nothing in it.
#[derive(Clone, Copy, Debug, Default)]
pub struct EmptyScene;

impl DistanceField for EmptyScene {
    fn distance(&self, _point: DVec3) -> f64 {
        f64::INFINITY
    }
}

impl<F: Fn(DVec3) -> f64> DistanceField for F {
    fn distance(&self, point: DVec3) -> f64 {
        self(point)
    }
}

/// The camera after `dt` seconds of `drive`, with no scene (so no viscosity field).
///
/// `dt` must be > 0 and finite; a non-positive or non-finite `dt`, or a non-finite drive, returns the
/// state unchanged (the caller's clock went wrong; the camera should not).
#[must_use]
pub fn step(state: &CameraState, params: &Params, drive: &Drive, dt: f64) -> CameraState {
    step_in(state, params, drive, dt, &EmptyScene)
}

/// [`step`] in a scene whose distance query drives the viscosity field.
#[must_use]
pub fn step_in(state: &CameraState, params: &Params, drive: &Drive, dt: f64, scene: &dyn DistanceField) -> CameraState {
    if !(dt > 0.0 && dt.is_finite() && drive.wrench.is_finite()) {
        return *state;
    }
    let weight = if params.field.enabled { params.field.weight(scene.distance(state.position)) } else { 0.0 };
    let inertia = params.principal_inertia();
    let viscous_linear =
        effective_viscous(&params.linear, params.field.linear * weight, DVec3::splat(params.mass), drive.brake, params.brake);
    let viscous_angular = effective_viscous(&params.angular, params.field.angular * weight, inertia, drive.brake, params.brake);
    let torque = drive.wrench.torque;
    let mut next = *state;
    next.time = state.time + dt;
    next.static_mask = 0;

    // Rotation.
    let (q, omega, deflection, mask) = if params.locks.horizon {
        rotate_level(state, params, inertia, viscous_angular, torque, dt)
    } else {
        rotate_free(state, params, inertia, viscous_angular, torque, dt)
    };
    next.static_mask |= mask;
    next.orientation = q;
    next.angular_velocity = omega;
    next.angular_deflection = deflection;

    // Translation, in the mount's rail frame at mid-step.
    // Normalised lerp: per-step rotations are small, and it costs no trigonometry.
    let rails = rail_frame(mid_orientation(state.orientation, q), params.locks.horizon);
    let force = drive.wrench.force.to_array();
    let v_rail = rails.transpose() * state.linear_velocity;
    let linear = classify(&params.linear, &params.locks.linear, v_rail, drive.wrench.force);
    // Plain arrays in the per-axis loop (glam's runtime indexing is a match per access).
    let (viscous, damping, spring) = (viscous_linear.to_array(), params.linear.damping.to_array(), params.linear.spring.to_array());
    let mut v = v_rail.to_array();
    let mut moved = [0.0; 3];
    let mut deflection = state.linear_deflection.to_array();
    let paper = params.integrator == Integrator::Paper;
    for i in 0..3 {
        let (b, c) = match linear[i] {
            AxisKind::Locked => {
                v[i] = 0.0;
                deflection[i] = 0.0;
                next.static_mask |= linear_bit(i);
                continue;
            }
            AxisKind::Dynamic => (viscous[i], 0.0),
            AxisKind::Static => (damping[i], spring[i]),
        };
        let x0 = deflection[i];
        let x = if paper {
            let x = paper_b3(params.mass, b, c, 0.0, force[i], x0, v[i], dt);
            v[i] = (x - x0) / dt;
            x
        } else {
            let (x, vel) = axis::solve(params.mass, b, c, force[i], x0, v[i], dt);
            v[i] = vel;
            x
        };
        moved[i] = x - x0;
        if linear[i] == AxisKind::Static {
            deflection[i] = x;
            next.static_mask |= linear_bit(i);
        } else {
            deflection[i] = 0.0;
        }
    }
    let (moved, v, deflection) = (DVec3::from_array(moved), DVec3::from_array(v), DVec3::from_array(deflection));
    next.position = state.position + rails * moved;
    next.linear_velocity = rails * v;
    next.linear_deflection = deflection;
    next
}

/// The gimbals' per-axis solution over one step: new rates, new deflections, and the angle each
/// axis turned through (the exact integral of its rate, or eq. B3's difference).
struct Gimbals {
    omega: DVec3,
    deflection: DVec3,
    turn: DVec3,
    mask: u8,
}

#[allow(clippy::too_many_arguments)] // the mount's per-axis coefficients, all needed
fn solve_gimbals(
    params: &Params,
    kind: &[AxisKind; 3],
    inertia: DVec3,
    viscous: DVec3,
    torque: DVec3,
    omega: DVec3,
    deflection: DVec3,
    gyro: DVec3,
    dt: f64,
) -> Gimbals {
    // Plain arrays: glam's runtime indexing is a match per access, and this is the hot loop.
    let (inertia, viscous, torque, gyro) = (inertia.to_array(), viscous.to_array(), torque.to_array(), gyro.to_array());
    let (damping, spring) = (params.angular.damping.to_array(), params.angular.spring.to_array());
    let (mut w, mut d, mut turn, mut mask) = (omega.to_array(), deflection.to_array(), [0.0; 3], 0u8);
    let paper = params.integrator == Integrator::Paper;
    for i in 0..3 {
        let (b, c, x0) = match kind[i] {
            AxisKind::Locked => {
                w[i] = 0.0;
                d[i] = 0.0;
                mask |= angular_bit(i);
                continue;
            }
            AxisKind::Dynamic => (viscous[i], 0.0, 0.0),
            AxisKind::Static => (damping[i], spring[i], d[i]),
        };
        let x = if paper {
            let x = paper_b3(inertia[i], b, c, gyro[i], torque[i], x0, w[i], dt);
            w[i] = (x - x0) / dt;
            x
        } else {
            let (x, v) = axis::solve(inertia[i], b, c, torque[i], x0, w[i], dt);
            w[i] = v;
            x
        };
        turn[i] = x - x0;
        if kind[i] == AxisKind::Static {
            d[i] = x;
            mask |= angular_bit(i);
        } else {
            d[i] = 0.0;
        }
    }
    Gimbals { omega: DVec3::from_array(w), deflection: DVec3::from_array(d), turn: DVec3::from_array(turn), mask }
}

/// Rotation of the body on three body-fixed gimbals (see the module docs).
fn rotate_free(state: &CameraState, params: &Params, inertia: DVec3, viscous: DVec3, torque: DVec3, dt: f64) -> (DQuat, DVec3, DVec3, u8) {
    let kind = classify(&params.angular, &params.locks.angular, state.angular_velocity, torque);
    let dynamic = kind.map(|k| k == AxisKind::Dynamic);
    let w = state.angular_velocity;
    match params.integrator {
        Integrator::Stable => {
            // Strang split: free body for half a step, the mount's exact per-axis step, free body for
            // the other half.
            let mut q = state.orientation;
            let mut omega = w;
            free_rotation(&mut q, &mut omega, inertia, dynamic, dt / 2.0);
            let g = solve_gimbals(params, &kind, inertia, viscous, torque, omega, state.angular_deflection, DVec3::ZERO, dt);
            turn_static(&mut q, g.turn, dynamic);
            let mut omega = g.omega;
            free_rotation(&mut q, &mut omega, inertia, dynamic, dt / 2.0);
            (q, omega, g.deflection, g.mask)
        }
        Integrator::Paper => {
            let gyro =
                DVec3::new((inertia.z - inertia.y) * w.y * w.z, (inertia.x - inertia.z) * w.x * w.z, (inertia.y - inertia.x) * w.x * w.y);
            let g = solve_gimbals(params, &kind, inertia, viscous, torque, w, state.angular_deflection, gyro, dt);
            ((state.orientation * rotation_vector(g.turn)).normalize(), g.omega, g.deflection, g.mask)
        }
    }
}

/// Rotation on a level two-axis head (horizon locked): pitch about body x, yaw about world up, no
/// roll. Each head axis is solved like a gimbal, with the yaw axis' moment of inertia and torque
/// taken about world up; the head takes the gyroscopic coupling.
fn rotate_level(state: &CameraState, params: &Params, inertia: DVec3, viscous: DVec3, torque: DVec3, dt: f64) -> (DQuat, DVec3, DVec3, u8) {
    let mut q = state.orientation;
    let mut w = state.angular_velocity;
    level(&mut q, &mut w);
    let up = q.inverse() * DVec3::Y; // world up in the body frame; in the body y–z plane
    let head_inertia = DVec3::new(inertia.x, (inertia * up * up).element_sum().max(f64::MIN_POSITIVE), inertia.z);
    let head_rate = DVec3::new(w.x, w.dot(up), 0.0);
    let head_torque = DVec3::new(torque.x, torque.dot(up), 0.0);
    let mut locks = params.locks.angular;
    locks[2] = true;
    let kind = classify(&params.angular, &locks, head_rate, head_torque);
    let g = solve_gimbals(params, &kind, head_inertia, viscous, head_torque, head_rate, state.angular_deflection, DVec3::ZERO, dt);
    q = (DQuat::from_rotation_y(g.turn.y) * q * DQuat::from_rotation_x(g.turn.x)).normalize();
    let mut omega = DVec3::X * g.omega.x + (q.inverse() * DVec3::Y) * g.omega.y;
    level(&mut q, &mut omega);
    (q, omega, g.deflection, g.mask)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AxisKind {
    Dynamic,
    Static,
    Locked,
}

/// §2.2: an axis is static while its speed is below the threshold speed and the driving force is
/// below the threshold force. A zero threshold means never static.
fn classify(friction: &AxisFriction, locks: &[bool; 3], speed: DVec3, drive: DVec3) -> [AxisKind; 3] {
    let (speed, drive) = (speed.to_array(), drive.to_array());
    let (threshold_speed, threshold_drive) = (friction.static_speed.to_array(), friction.static_threshold.to_array());
    let mut kind = [AxisKind::Dynamic; 3];
    for i in 0..3 {
        kind[i] = if locks[i] {
            AxisKind::Locked
        } else if speed[i].abs() < threshold_speed[i] && drive[i].abs() < threshold_drive[i] {
            AxisKind::Static
        } else {
            AxisKind::Dynamic
        };
    }
    kind
}

/// Viscous friction per axis after the field and the brake.
fn effective_viscous(friction: &AxisFriction, field_extra: f64, brake_floor: DVec3, brake: bool, factor: f64) -> DVec3 {
    let k = friction.viscous + DVec3::splat(field_extra);
    if brake { k.max(brake_floor) * factor } else { k }
}

/// Eq. B3 for one axis, with the spring measured from the static anchor: returns `x_{t+Δt}` given
/// `x_t = x0` and `x_{t−Δt} = x0 − v Δt`.
#[allow(clippy::too_many_arguments)] // the equation's own coefficients
fn paper_b3(a: f64, b: f64, c: f64, d: f64, f: f64, x0: f64, v: f64, dt: f64) -> f64 {
    let x_prev = x0 - v * dt;
    let dt2 = dt * dt;
    (dt2 * f - dt2 * d - x0 * (-2.0 * a + c * dt2) - x_prev * (a - dt / 2.0 * b)) / (a + dt / 2.0 * b)
}

/// The rotation by a body-frame rotation vector (axis × angle, rad).
fn rotation_vector(v: DVec3) -> DQuat {
    let angle = v.length();
    if angle < 1e-300 { DQuat::IDENTITY } else { DQuat::from_axis_angle(v / angle, angle) }
}

/// Free rigid-body motion over `h` for the axes marked dynamic. With all three dynamic this is the
/// DLM splitting `x(h/2) y(h/2) z(h) y(h/2) x(h/2)`; otherwise the mount takes the gyroscopic
/// torque and the dynamic axes just turn at their rates.
fn free_rotation(q: &mut DQuat, omega: &mut DVec3, inertia: DVec3, dynamic: [bool; 3], h: f64) {
    if dynamic == [true; 3] {
        if *omega == DVec3::ZERO {
            return;
        }
        let mut l = (inertia * *omega).to_array();
        let inv = inertia.recip().to_array();
        dlm_substep::<0>(q, &mut l, &inv, h / 2.0);
        dlm_substep::<1>(q, &mut l, &inv, h / 2.0);
        dlm_substep::<2>(q, &mut l, &inv, h);
        dlm_substep::<1>(q, &mut l, &inv, h / 2.0);
        dlm_substep::<0>(q, &mut l, &inv, h / 2.0);
        *q = q.normalize();
        *omega = DVec3::from_array(l) * DVec3::from_array(inv);
    } else {
        let mut turn = *omega * h;
        for i in 0..3 {
            if !dynamic[i] {
                turn[i] = 0.0;
            }
        }
        if turn != DVec3::ZERO {
            *q = (*q * rotation_vector(turn)).normalize();
        }
    }
}

/// The orientation half-way through a step.
fn mid_orientation(a: DQuat, b: DQuat) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    (a + b).normalize()
}

/// One DLM substep: the free flow of `L_I² / 2 I_I` over `tau`, a rotation about principal axis `I`.
/// The angle is 2·atan(τ L_I / 2 I_I), the Cayley form of τ L_I / I_I: still the exact flow of a
/// function of L_I alone, so the composition stays a Poisson map that keeps |L| and world L exactly,
/// with no trigonometry. The quaternion product is written out for an axis-aligned factor.
#[inline(always)]
fn dlm_substep<const I: usize>(q: &mut DQuat, l: &mut [f64; 3], inv_inertia: &[f64; 3], tau: f64) {
    let u = 0.5 * tau * l[I] * inv_inertia[I];
    let inv_n2 = 1.0 / (1.0 + u * u);
    let c = inv_n2.sqrt(); // cos and sin of the half angle
    let s = c * u;
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    *q = match I {
        0 => DQuat::from_xyzw(x * c + w * s, y * c + z * s, z * c - y * s, w * c - x * s),
        1 => DQuat::from_xyzw(x * c - z * s, y * c + w * s, z * c + x * s, w * c - y * s),
        _ => DQuat::from_xyzw(x * c + y * s, y * c - x * s, z * c + w * s, w * c - z * s),
    };
    // L in the body frame turns the opposite way by the full angle.
    let (cr, sr) = ((1.0 - u * u) * inv_n2, 2.0 * u * inv_n2);
    let (j, k) = ((I + 1) % 3, (I + 2) % 3);
    let (lj, lk) = (l[j], l[k]);
    l[j] = cr * lj + sr * lk;
    l[k] = -sr * lj + cr * lk;
}

/// Turns the body by the static axes' exact spring motion (dynamic axes turn in the free body).
fn turn_static(q: &mut DQuat, turn: DVec3, dynamic: [bool; 3]) {
    let t = DVec3::select(glam::BVec3::from(dynamic), DVec3::ZERO, turn);
    if t != DVec3::ZERO {
        *q = (*q * rotation_vector(t)).normalize();
    }
}

/// The mount's rail axes as columns (world directions of rail x, y, z).
fn rail_frame(q: DQuat, level: bool) -> DMat3 {
    if !level {
        return DMat3::from_quat(q);
    }
    let right = q * DVec3::X;
    let flat = DVec3::new(right.x, 0.0, right.z);
    let x = if flat.length_squared() > 1e-12 { flat.normalize() } else { DVec3::X };
    let z = x.cross(DVec3::Y);
    DMat3::from_cols(x, DVec3::Y, z)
}

/// Removes roll relative to world up: body x made horizontal, and the angular velocity restricted
/// to pitch (body x) and yaw about world up.
fn level(q: &mut DQuat, omega: &mut DVec3) {
    let m = DMat3::from_quat(*q);
    let flat = DVec3::new(m.x_axis.x, 0.0, m.x_axis.z);
    let x = if flat.length_squared() > 1e-12 {
        flat.normalize()
    } else {
        // Body x vertical (rolled a quarter turn): pick the level direction nearest the view's right.
        let f = m.z_axis;
        DVec3::new(f.z, 0.0, -f.x).try_normalize().unwrap_or(DVec3::X)
    };
    let z_raw = m.z_axis - x * m.z_axis.dot(x);
    let z = z_raw.try_normalize().unwrap_or_else(|| x.cross(DVec3::Y));
    let y = z.cross(x);
    *q = DQuat::from_mat3(&DMat3::from_cols(x, y, z)).normalize();
    let up_body = q.inverse() * DVec3::Y; // lies in the body y–z plane
    *omega = DVec3::X * omega.x + up_body * omega.dot(up_body);
}
