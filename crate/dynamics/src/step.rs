//! One time step of the camera: static/dynamic switching per axis (§2.2), then either integrator.
//!
//! # The stable integrator
//! Each axis of the mount solves `m x'' + c x' + k x = f` exactly over the step ([`crate::axis`]), so
//! it is stable for any friction and spring. That solution is linear in the axis' position,
//! velocity and force, with coefficients that depend only on the parameters and the step:
//! [`PreparedStep`] computes them once per parameter change, and a step then costs a few
//! multiply-adds per axis. [`step`] computes the ones it needs on the spot, with the same results
//! to the bit.
//!
//! Rotation of a free body on a frictional mount is a Strang split of the free rigid body (Euler's
//! equations with the gyroscopic term ω × Iω, eq. 4/A2) and the mount's exact step `M`. The free
//! body's kinetic energy is split, after Dullweber, Leimkuhler and McLachlan, into flows that each
//! depend on body L alone, `T = |L|²/2I_y + (1/I_x − 1/I_y) L_x²/2 + (1/I_z − 1/I_y) L_z²/2`:
//! `S`, a spin about L itself that leaves body L unchanged, and `X`, `Z`, rotations about one
//! principal axis (all by Cayley angles, so no trigonometry). A step is
//! `X(h/2) Z(h/2) S(h/2) M(h) S(h/2) Z(h/2) X(h/2)`: symmetric, so second order; world angular
//! momentum is kept exactly and energy within a bounded oscillation; and since `S` commutes with
//! `X` and `Z`, a torque-free step is `S(h) X(h/2) Z(h) X(h/2)`, one non-commuting pair. Only four
//! of the pieces change body L, which keeps the chain of dependent divisions short. When an axis is
//! static or locked the body is not free: the mount takes the gyroscopic coupling and each gimbal
//! turns by its own exact motion.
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

use crate::axis::AxisStep;
use crate::params::{AxisFriction, Integrator, Params};
use crate::rotation::{self, Head};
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
    advance(state, params, drive, dt, scene, None)
}

/// A run's parameters and physics step with the mount's per-axis coefficients computed once
/// (the exponentials and roots of the exact axis solution). The viewer's [`crate::FixedStepper`]
/// and `camsim`'s [`crate::replay::replay`] step through one; results equal [`step_in`]'s to the
/// bit.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedStep {
    params: Params,
    dt: f64,
    inertia: DVec3,
    inv_inertia: DVec3,
    /// Per rail, then per gimbal: the step in each [`Motion`].
    rails: [[AxisStep; MOTIONS]; 3],
    gimbals: [[AxisStep; MOTIONS]; 3],
}

/// How one axis moves during a step; indexes the prepared tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Motion {
    /// Dynamic: viscous friction only (§2.2).
    Free = 0,
    /// Dynamic with the brake held.
    Braked = 1,
    /// Static: the damped spring pulls it back towards where it entered the static state.
    Held = 2,
    /// Locked: it does not move.
    Locked = 3,
}

const MOTIONS: usize = 4;


impl PreparedStep {
    /// Prepares steps of `dt` seconds (> 0, finite; anything else makes [`Self::step`] return the
    /// state unchanged, as [`step`] does) with `params`.
    #[must_use]
    pub fn new(params: &Params, dt: f64) -> Self {
        let inertia = params.principal_inertia();
        let h = if dt > 0.0 && dt.is_finite() { dt } else { 1.0 };
        let mount = Mount { params, dt: h, brake: false, field: [0.0; 2], prepared: None };
        let table = |rail: bool, i: usize, moment: f64| {
            [Motion::Free, Motion::Braked, Motion::Held, Motion::Locked].map(|m| mount.compute(rail, i, m, moment))
        };
        Self {
            params: params.clone(),
            dt,
            inertia,
            inv_inertia: inertia.recip(),
            rails: std::array::from_fn(|i| table(true, i, params.mass)),
            gimbals: std::array::from_fn(|i| table(false, i, inertia[i])),
        }
    }

    /// The parameters prepared for.
    #[must_use]
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The physics step prepared for, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The camera after one step of `drive` in `scene`: [`step_in`] with the prepared parameters.
    #[inline]
    #[must_use]
    pub fn step(&self, state: &CameraState, drive: &Drive, scene: &dyn DistanceField) -> CameraState {
        advance(state, &self.params, drive, self.dt, scene, Some(self))
    }
}

/// Where one step's per-axis coefficients come from: the prepared ones where they apply, else
/// computed on the spot (the same function of the same numbers, so the same bits).
struct Mount<'a> {
    params: &'a Params,
    prepared: Option<&'a PreparedStep>,
    dt: f64,
    brake: bool,
    /// Extra viscous friction from the field this step (rails, gimbals); prepared coefficients
    /// for dynamic axes apply only where it is zero.
    field: [f64; 2],
}

impl Mount<'_> {
    /// Moves rail or gimbal `i` (`rail` picks which) of mass or moment `moment` one step in
    /// `motion` from `(x0, v0)` under `drive`. `fixed_moment` is false for the level head's yaw,
    /// whose moment about world up changes with pitch.
    #[inline]
    #[allow(clippy::too_many_arguments)] // one axis' inputs
    fn move_axis(&self, rail: bool, i: usize, motion: Motion, moment: f64, fixed_moment: bool, drive: f64, x0: f64, v0: f64) -> (f64, f64) {
        if let Some(p) = self.prepared {
            let dynamic = matches!(motion, Motion::Free | Motion::Braked);
            if fixed_moment && !(dynamic && self.field[usize::from(!rail)] != 0.0) {
                // Applied in place: copying the entry out costs store-forwarding stalls.
                let table = if rail { &p.rails } else { &p.gimbals };
                return table[i][motion as usize].apply(drive, x0, v0);
            }
        }
        self.compute(rail, i, motion, moment).apply(drive, x0, v0)
    }

    /// The step [`Self::move_axis`] applies, computed from the parameters.
    fn compute(&self, rail: bool, i: usize, motion: Motion, moment: f64) -> AxisStep {
        let p = self.params;
        let friction = if rail { &p.linear } else { &p.angular };
        let viscous = friction.viscous[i] + self.field[usize::from(!rail)];
        let (damping, spring) = match motion {
            Motion::Free => (viscous, 0.0),
            // At least `moment × 1/s` (with the principal moment, also for the level head's yaw)
            // so that the brake also stops a frictionless camera.
            Motion::Braked => (viscous.max(if rail { p.mass } else { p.principal_inertia()[i] }) * p.brake, 0.0),
            Motion::Held => (friction.damping[i], friction.spring[i]),
            Motion::Locked => return AxisStep::LOCKED,
        };
        AxisStep::new(p.integrator, moment, damping, spring, self.dt)
    }
}

/// Moves three axes one step with `move_axis(i, drive, x0, v0)`: each from its deflection `x0`
/// (the spring's stretch while static) and speed `v`. Returns how far each moved, the new speeds
/// and deflections (zero unless static), and the static mask bits (`bit(i)` for static and
/// locked axes).
#[inline]
fn move_axes(
    kind: &[Motion; 3],
    drive: [f64; 3],
    x0: [f64; 3],
    v: [f64; 3],
    bit: fn(usize) -> u8,
    move_axis: impl Fn(usize, f64, f64, f64) -> (f64, f64),
) -> ([f64; 3], [f64; 3], [f64; 3], u8) {
    let (mut moved, mut speed, mut deflection, mut mask) = ([0.0; 3], [0.0; 3], [0.0; 3], 0);
    for i in 0..3 {
        let (x, vel) = move_axis(i, drive[i], x0[i], v[i]);
        moved[i] = x - x0[i];
        speed[i] = vel;
        deflection[i] = if kind[i] == Motion::Held { x } else { 0.0 };
        if matches!(kind[i], Motion::Held | Motion::Locked) {
            mask |= bit(i);
        }
    }
    (moved, speed, deflection, mask)
}

/// One step, with coefficients from `prepared` where they apply.
#[inline]
fn advance(
    state: &CameraState,
    params: &Params,
    drive: &Drive,
    dt: f64,
    scene: &dyn DistanceField,
    prepared: Option<&PreparedStep>,
) -> CameraState {
    if !(dt > 0.0 && dt.is_finite() && drive.wrench.is_finite()) {
        return *state;
    }
    let weight = if params.field.enabled { params.field.weight(scene.distance(state.position)) } else { 0.0 };
    let mount = Mount { params, prepared, dt, brake: drive.brake, field: [params.field.linear * weight, params.field.angular * weight] };
    let inertia = prepared.map_or_else(|| params.principal_inertia(), |p| p.inertia);
    let torque = drive.wrench.torque;

    // Rotation; it also gives the mount's rail frame at mid-step.
    let turned = if params.locks.horizon {
        rotate_level(state, &mount, inertia, torque)
    } else {
        rotate_free(state, &mount, inertia, torque)
    };

    // Translation along the rails.
    let rails = turned.rails;
    let v_rail = rails.transpose() * state.linear_velocity;
    let kind = classify(&params.linear, &params.locks.linear, v_rail, drive.wrench.force, drive.brake);
    let (moved, v, deflection, mask) =
        move_axes(&kind, drive.wrench.force.to_array(), state.linear_deflection.to_array(), v_rail.to_array(), linear_bit, |i, f, x, v| {
            mount.move_axis(true, i, kind[i], params.mass, true, f, x, v)
        });
    CameraState {
        time: state.time + dt,
        position: state.position + rails * DVec3::from_array(moved),
        orientation: turned.orientation,
        linear_velocity: rails * DVec3::from_array(v),
        angular_velocity: turned.angular_velocity,
        linear_deflection: DVec3::from_array(deflection),
        angular_deflection: turned.deflection,
        static_mask: mask | turned.mask,
    }
}

/// The rotational half of a step.
struct Turned {
    orientation: DQuat,
    angular_velocity: DVec3,
    deflection: DVec3,
    mask: u8,
    /// The mount's rails (columns: world directions of rail x, y, z) at mid-step orientation.
    rails: DMat3,
}

/// The gimbals' per-axis solution over one step: new rates, new deflections, and the angle each
/// axis turned through (the exact integral of its rate, or eq. B3's difference).
struct Gimbals {
    omega: DVec3,
    deflection: DVec3,
    turn: DVec3,
    mask: u8,
}

/// Solves the three gimbals (or the level head's pitch and yaw, `level`) for one step; `gyro` is
/// the gyroscopic torque the paper's scheme holds constant over the step (zero otherwise).
#[inline]
#[allow(clippy::too_many_arguments)] // the mount's per-axis inputs, all needed
fn solve_gimbals(
    mount: &Mount<'_>,
    kind: &[Motion; 3],
    moment: DVec3,
    torque: DVec3,
    omega: DVec3,
    deflection: DVec3,
    gyro: DVec3,
    level: bool,
) -> Gimbals {
    let moment = moment.to_array();
    let (turn, w, d, mask) = move_axes(kind, (torque - gyro).to_array(), deflection.to_array(), omega.to_array(), angular_bit, |i, t, x, v| {
        mount.move_axis(false, i, kind[i], moment[i], !(level && i == 1), t, x, v)
    });
    Gimbals { omega: DVec3::from_array(w), deflection: DVec3::from_array(d), turn: DVec3::from_array(turn), mask }
}

/// Rotation of the body on three body-fixed gimbals (see the module docs).
#[inline(always)]
fn rotate_free(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
    let params = mount.params;
    let kind = classify(&params.angular, &params.locks.angular, state.angular_velocity, torque, mount.brake);
    let q0 = state.orientation;
    let w = state.angular_velocity;
    let (q, omega, g) = if params.integrator == Integrator::Stable && kind.iter().all(|m| matches!(m, Motion::Free | Motion::Braked)) {
        // A free body on a frictional mount (see the module docs):
        // X(h/2) Z(h/2) S(h/2) M(h) S(h/2) Z(h/2) X(h/2).
        let inv = mount.prepared.map_or_else(|| inertia.recip(), |p| p.inv_inertia);
        let spin = inv.y;
        let (ux, uz) = (0.25 * mount.dt * (inv.x - spin), 0.25 * mount.dt * (inv.z - spin)); // u = τ c L / 2, τ = h/2
        let mut q = q0;
        let mut l = (inertia * w).to_array();
        rotation::dlm_substep::<0>(&mut q, &mut l, ux);
        rotation::dlm_substep::<2>(&mut q, &mut l, uz);
        rotation::spin(&mut q, &l, 0.5 * mount.dt * spin);
        let g = solve_gimbals(mount, &kind, inertia, torque, DVec3::from_array(l) * inv, DVec3::ZERO, DVec3::ZERO, false);
        let mut l = (inertia * g.omega).to_array();
        rotation::spin(&mut q, &l, 0.5 * mount.dt * spin);
        rotation::dlm_substep::<2>(&mut q, &mut l, uz);
        rotation::dlm_substep::<0>(&mut q, &mut l, ux);
        (rotation::renormalize(q), DVec3::from_array(l) * inv, g)
    } else {
        // Some axis held (static or locked), or the paper's scheme: the mount takes the gyroscopic
        // coupling (the paper holds it constant over the step), and each gimbal turns by its own
        // exact (or eq. B3) motion.
        let gyro = if params.integrator == Integrator::Paper {
            DVec3::new((inertia.z - inertia.y) * w.y * w.z, (inertia.x - inertia.z) * w.x * w.z, (inertia.y - inertia.x) * w.x * w.y)
        } else {
            DVec3::ZERO
        };
        let g = solve_gimbals(mount, &kind, inertia, torque, w, state.angular_deflection, gyro, false);
        (rotation::renormalize(q0 * rotation::from_rotation_vector(g.turn)), g.omega, g)
    };
    let q_end = if q0.dot(q) < 0.0 { -q } else { q };
    Turned { orientation: q, angular_velocity: omega, deflection: g.deflection, mask: g.mask, rails: rotation::matrix_of_direction(q0 + q_end) }
}

/// Rotation on a level two-axis head (horizon locked): pitch about body x, yaw about world up, no
/// roll. Each head axis is solved like a gimbal, with the yaw axis' moment of inertia and torque
/// taken about world up; the head takes the gyroscopic coupling.
#[inline(always)]
fn rotate_level(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
    let head = Head::of(state.orientation).unwrap_or_else(|| {
        // Rolled (the lock was just switched on): level it first, keeping the view direction.
        let (mut q, mut w) = (state.orientation, state.angular_velocity);
        level(&mut q, &mut w);
        Head::of(q).unwrap_or(Head { yaw: [1.0, 0.0], pitch: [1.0, 0.0] })
    });
    let w = state.angular_velocity;
    let up = head.up_in_body(); // world up in the body frame; in the body y–z plane
    let head_inertia = DVec3::new(inertia.x, (inertia * up * up).element_sum().max(f64::MIN_POSITIVE), inertia.z);
    let head_rate = DVec3::new(w.x, w.dot(up), 0.0);
    let head_torque = DVec3::new(torque.x, torque.dot(up), 0.0);
    let mut locks = mount.params.locks.angular;
    locks[2] = true;
    let kind = classify(&mount.params.angular, &locks, head_rate, head_torque, mount.brake);
    let g = solve_gimbals(mount, &kind, head_inertia, head_torque, head_rate, state.angular_deflection, DVec3::ZERO, true);
    let next = head.turned(g.turn.y, g.turn.x);
    Turned {
        orientation: next.quat(),
        angular_velocity: DVec3::X * g.omega.x + next.up_in_body() * g.omega.y,
        deflection: g.deflection,
        mask: g.mask,
        rails: head.rails_between(next),
    }
}


/// §2.2: an axis is static while its speed is below the threshold speed and the driving force is
/// below the threshold force. A zero threshold means never static. Dynamic axes are braked while
/// `brake` is held.
#[inline]
fn classify(friction: &AxisFriction, locks: &[bool; 3], speed: DVec3, drive: DVec3, brake: bool) -> [Motion; 3] {
    let (speed, drive) = (speed.to_array(), drive.to_array());
    let (threshold_speed, threshold_drive) = (friction.static_speed.to_array(), friction.static_threshold.to_array());
    let dynamic = if brake { Motion::Braked } else { Motion::Free };
    std::array::from_fn(|i| {
        if locks[i] {
            Motion::Locked
        } else if speed[i].abs() < threshold_speed[i] && drive[i].abs() < threshold_drive[i] {
            Motion::Held
        } else {
            dynamic
        }
    })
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
