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
//! Translation solves each rail exactly in the mount's frame at mid-step orientation: the body frame
//! (for the free body, the orientation between the split's two halves), or with the horizon locked
//! the level (heading) frame.
//!
//! # Cost
//! The viewer and replay run [`PreparedStep::step_in_place`]: one out-of-line function, so the
//! benchmark measures the code they run. Static and locked axes are bit masks, fixed per
//! parameter set where they can be (a set that cannot hold any axis skips the comparisons), and a
//! locked axis' prepared steps are [`AxisStep::LOCKED`], so an axis' table index is built without
//! branches. The order of operations keeps the dependent chains short: the rails' frame is ready
//! half-way through the rotation, and the level head's moment about world up comes straight from
//! the quaternion.
//!
//! # The paper's integrator
//! Eq. B3 for each of the six axes, with `a` the mass or moment, `b` the viscous or spring damping,
//! `c` the spring constant while static, and `d` the gyroscopic term held constant over the step
//! (Appendix B). The previous position `x_{t−Δt}` is recovered from the stored velocity as
//! `x_t − v Δt`, and the new velocity is the backward difference `(x_{t+Δt} − x_t)/Δt`.

use glam::{DMat3, DQuat, DVec3};

use crate::axis::AxisStep;
use crate::field::{DistanceField, EmptyScene};
use crate::params::{AxisFriction, Integrator, Params};
use crate::rotation::{self, Head};
use crate::state::{CameraState, Drive};

mod mount;
mod turn;

use self::mount::*;
use self::turn::*;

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
    let mut next = *state;
    if params.integrator == Integrator::Paper {
        paper_checked(&mut next, params, drive, dt, scene, None);
    } else {
        stable(&mut next, params, drive, dt, scene, None);
    }
    next
}

/// [`advance`] with the stable integrator (out of line, like [`paper_checked`], so each is laid
/// out on its own).
#[inline(never)]
fn stable(next: &mut CameraState, params: &Params, drive: &Drive, dt: f64, scene: &dyn DistanceField, prepared: Option<&PreparedStep>) {
    advance(next, params, drive, dt, scene, prepared);
}

/// [`advance`] for the paper's scheme, which diverges by design where ω·Δt > 2 (Appendix B): it
/// may grow without bound, but never past finite numbers; a step that would overflow leaves the
/// camera where it was, at rest. (The stable integrator stays finite for every allowed input, as
/// `tests/hardening.rs` checks, so its hot path carries no such test.)
#[inline(never)]
fn paper_checked(
    next: &mut CameraState,
    params: &Params,
    drive: &Drive,
    dt: f64,
    scene: &dyn DistanceField,
    prepared: Option<&PreparedStep>,
) {
    let (time, position, orientation) = (next.time, next.position, next.orientation);
    advance(next, params, drive, dt, scene, prepared);
    let finite =
        next.position.is_finite() && next.orientation.is_finite() && next.linear_velocity.is_finite() && next.angular_velocity.is_finite();
    if !finite && position.is_finite() && orientation.is_finite() {
        *next = CameraState { time: time + dt, ..CameraState::at_rest(position, orientation) };
    }
}

/// A run's parameters and physics step with the mount's per-axis coefficients computed once
/// (the exponentials and roots of the exact axis solution). The viewer's [`crate::FixedStepper`]
/// and `camsim`'s [`crate::replay::replay`] step through one; results equal [`step_in`]'s to the
/// bit.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedStep {
    params: Params,
    dt: f64,
    /// Whether `dt` is > 0 and finite.
    dt_ok: bool,
    inertia: DVec3,
    split: FreeSplit,
    holds: Holds,
    /// Per rail, then per gimbal: the step in each [`Motion`] (all [`AxisStep::LOCKED`] for a
    /// locked axis).
    rails: [[AxisStep; MOTIONS]; 3],
    gimbals: [[AxisStep; MOTIONS]; 3],
}

impl PreparedStep {
    /// Prepares steps of `dt` seconds (> 0, finite; anything else makes [`Self::step`] return the
    /// state unchanged, as [`step`] does) with `params`.
    #[must_use]
    pub fn new(params: &Params, dt: f64) -> Self {
        let inertia = params.principal_inertia();
        let h = if valid_step(dt) { dt } else { 1.0 };
        let holds = Holds::of(params);
        let mount = Mount { params, dt: h, brake: false, field: [0.0; 2], prepared: None, holds };
        let table = |rail: bool, i: usize, moment: f64| Motion::ALL.map(|m| mount.compute(rail, i, m, moment));
        Self {
            params: params.clone(),
            dt,
            dt_ok: valid_step(dt),
            inertia,
            split: FreeSplit::new(inertia, h),
            holds,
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
        let mut next = *state;
        self.step_in_place(&mut next, drive, scene);
        next
    }

    /// [`Self::step`] with the new state written over `state`, as the viewer's stepper and replay
    /// take it (it saves copying the returned state). Never inlined, so every caller runs the
    /// same machine code and the benchmark measures what the viewer runs.
    #[inline(never)]
    pub fn step_in_place(&self, state: &mut CameraState, drive: &Drive, scene: &dyn DistanceField) {
        if self.params.integrator == Integrator::Paper {
            paper_checked(state, &self.params, drive, self.dt, scene, Some(self));
        } else {
            stable(state, &self.params, drive, self.dt, scene, Some(self));
        }
    }
}

/// Whether `dt` is a usable step: > 0 and finite.
fn valid_step(dt: f64) -> bool {
    dt > 0.0 && dt.is_finite()
}

/// `N` axes after one step: how far each moved, the new speeds, and the new deflections (the
/// spring's stretch; zero unless static).
struct Moved<const N: usize> {
    moved: [f64; N],
    speed: [f64; N],
    deflection: [f64; N],
}

/// Moves `N` axes of one side (`rail`) one step, each from its deflection `x0` and speed `v` under
/// `drive`, with mass or moment `moment[i]` (`fixed_moment`: see [`Mount::prepared_axis`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn move_axes<const N: usize>(
    mount: &Mount<'_>,
    rail: bool,
    kinds: Kinds,
    moment: [f64; N],
    fixed_moment: [bool; N],
    drive: [f64; N],
    x0: [f64; N],
    v: [f64; N],
) -> Moved<N> {
    let mut out = Moved { moved: [0.0; N], speed: [0.0; N], deflection: [0.0; N] };
    for i in 0..N {
        let (x, vel) = mount.apply(rail, i, kinds.motion(i), moment[i], fixed_moment[i], drive[i], x0[i], v[i]);
        out.moved[i] = x - x0[i];
        out.speed[i] = vel;
        // Held axes are never locked (`AxisHolds`), so this keeps the stretch of static ones only.
        out.deflection[i] = if kinds.held >> i & 1 != 0 { x } else { 0.0 };
    }
    out
}

/// One step of `state`, in place (so the new state is stored once, not built and copied), with
/// coefficients from `prepared` where they apply.
#[inline(always)]
fn advance(next: &mut CameraState, params: &Params, drive: &Drive, dt: f64, scene: &dyn DistanceField, prepared: Option<&PreparedStep>) {
    let dt_ok = prepared.map_or_else(|| valid_step(dt), |p| p.dt_ok);
    if !(dt_ok && drive.wrench.is_finite()) {
        return;
    }
    let state: &CameraState = next;
    let weight = if params.field.enabled { params.field.weight(scene.distance(state.position)) } else { 0.0 };
    let holds = prepared.map_or_else(|| Holds::of(params), |p| p.holds);
    let mount =
        Mount { params, prepared, holds, dt, brake: drive.brake, field: [params.field.linear * weight, params.field.angular * weight] };
    let inertia = prepared.map_or_else(|| params.principal_inertia(), |p| p.inertia);
    let torque = drive.wrench.torque;

    // Rotation; it also gives the mount's rail frame at mid-step.
    let turned =
        if params.locks.horizon { rotate_level(state, &mount, inertia, torque) } else { rotate_free(state, &mount, inertia, torque) };

    // Translation along the rails. A static rail's spring stretch is measured from the fixed point
    // X₀ where it became static (eq. 2), along the rail as it points now.
    let rails = turned.rails;
    let v_rail = rails.transpose() * state.linear_velocity;
    let kinds = classify(holds.rails, &params.linear, v_rail, drive.wrench.force, drive.brake);
    let (stretch, linear_rest) = if kinds.held == 0 {
        ([0.0; 3], state.linear_rest)
    } else {
        rail_rests(kinds.held, state.rest_mask, rails, state.position, state.linear_rest)
    };
    let m = move_axes(&mount, true, kinds, [params.mass; 3], [true; 3], drive.wrench.force.to_array(), stretch, v_rail.to_array());
    *next = CameraState {
        time: state.time + dt,
        position: state.position + rails * DVec3::from_array(m.moved),
        orientation: turned.orientation,
        linear_velocity: rails * DVec3::from_array(m.speed),
        angular_velocity: turned.angular_velocity,
        linear_deflection: DVec3::from_array(m.deflection),
        angular_deflection: turned.deflection,
        static_mask: kinds.fixed() | turned.fixed << 3,
        linear_rest,
        angular_rest: turned.rest,
        rest_mask: kinds.held | turned.held << 3,
    };
    if params.floor
        && let Some(ground) = scene.ground()
    {
        stay_above(next, ground + params.size.y * 0.5);
    }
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
