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
use crate::params::{AxisFriction, Integrator, Params};
use crate::rotation::{self, Head};
use crate::state::{CameraState, Drive};

/// The distance from a point to the scene's geometry, for parameter fields (§4).
pub trait DistanceField {
    /// Distance in metres from `point` (world) to the nearest scene surface; `f64::INFINITY` if none.
    fn distance(&self, point: DVec3) -> f64;

    /// The height (world y, m) of the scene's ground, where it has one: the floor of
    /// [`Params::floor`]. `None`: no ground, no floor.
    fn ground(&self) -> Option<f64> {
        None
    }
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

/// A scene's distance query seen at another scale: the viewer runs the physics in *rig units*
/// (world ÷ `scale`), so distances are measured in the world and divided by the scale.
pub struct ScaledField<'a> {
    /// The scene, in world metres.
    pub scene: &'a dyn DistanceField,
    /// World metres per rig metre.
    pub scale: f64,
}

impl DistanceField for ScaledField<'_> {
    fn distance(&self, point: DVec3) -> f64 {
        self.scene.distance(point * self.scale) / self.scale
    }

    fn ground(&self) -> Option<f64> {
        self.scene.ground().map(|g| g / self.scale)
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

/// How one unlocked axis moves during a step, and its index in the prepared tables: bit 1 is set
/// while it is static (§2.2: the damped spring pulls it back towards where it entered the static
/// state), bit 0 while the brake is held; a dynamic axis has viscous friction only, and a static
/// one ignores the brake. Built without branches, as `held << 1 | brake`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Motion(u8);

impl Motion {
    /// Every motion, in table order.
    const ALL: [Self; MOTIONS] = [Self(0), Self(1), Self(2), Self(3)];

    fn held(self) -> bool {
        self.0 & 2 != 0
    }

    fn braked(self) -> bool {
        self.0 == 1
    }
}

const MOTIONS: usize = 4;

/// For rails, gimbals and the level head's axes: which the parameters lock, and which can be
/// static at all (both thresholds above zero), as bit masks (bit `i` for axis `i`). They depend on
/// the parameters alone, so a step that cannot hold any axis skips the comparisons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Holds {
    rails: AxisHolds,
    gimbals: AxisHolds,
    /// The level head: the gimbals with roll locked.
    head: AxisHolds,
}

/// One side's locked and holdable axes, bit `i` for axis `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct AxisHolds {
    locked: u8,
    can_hold: u8,
}

impl AxisHolds {
    fn of(friction: &AxisFriction, locks: &[bool; 3]) -> Self {
        let (mut locked, mut can_hold) = (0, 0);
        for (i, &lock) in locks.iter().enumerate() {
            if lock {
                locked |= 1 << i;
            } else if friction.static_speed[i] > 0.0 && friction.static_threshold[i] > 0.0 {
                can_hold |= 1 << i;
            }
        }
        Self { locked, can_hold }
    }
}

impl Holds {
    fn of(params: &Params) -> Self {
        let gimbals = AxisHolds::of(&params.angular, &params.locks.angular);
        let roll = 1 << 2;
        Self {
            rails: AxisHolds::of(&params.linear, &params.locks.linear),
            gimbals,
            head: AxisHolds { locked: gimbals.locked | roll, can_hold: gimbals.can_hold & !roll },
        }
    }
}

/// How each axis of one side moves this step (§2.2), as masks.
#[derive(Clone, Copy, Debug)]
struct Kinds {
    held: u8,
    locked: u8,
    brake: bool,
}

impl Kinds {
    /// Axis `i`'s motion (locked axes are handled by their steps, not here).
    fn motion(self, i: usize) -> Motion {
        Motion((self.held >> i & 1) << 1 | u8::from(self.brake))
    }

    /// The motion of the dynamic axes.
    fn dynamic(self) -> Motion {
        Motion(u8::from(self.brake))
    }

    /// The static and locked axes, bit `i` for axis `i`.
    fn fixed(self) -> u8 {
        self.held | self.locked
    }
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

/// Where one step's per-axis coefficients come from: the prepared ones where they apply, else
/// computed on the spot (the same function of the same numbers, so the same bits).
struct Mount<'a> {
    params: &'a Params,
    prepared: Option<&'a PreparedStep>,
    holds: Holds,
    dt: f64,
    brake: bool,
    /// Extra viscous friction from the field this step (rails, gimbals); prepared coefficients
    /// for dynamic axes apply only where it is zero.
    field: [f64; 2],
}

impl Mount<'_> {
    /// The prepared step of rail or gimbal `i` (`rail` picks which) in `motion`, where one applies:
    /// not with the field's extra friction on a dynamic axis, nor for a moment that changes each
    /// step (`fixed_moment` is false for the level head's yaw, whose moment about world up changes
    /// with pitch). Read in place: copying an entry out costs store-forwarding stalls.
    #[inline(always)]
    fn prepared_axis(&self, rail: bool, i: usize, motion: Motion, fixed_moment: bool) -> Option<&AxisStep> {
        let p = self.prepared?;
        if fixed_moment && (motion.held() || self.field[usize::from(!rail)] == 0.0) {
            let table = if rail { &p.rails } else { &p.gimbals };
            Some(&table[i][usize::from(motion.0)])
        } else {
            None
        }
    }

    /// Axis `i` (`rail` picks the side) of mass or moment `moment` moved one step in `motion` from
    /// `(x0, v0)` under `force`: [`AxisStep::apply`] of the prepared step, or of one computed here.
    /// Plain methods rather than a closure handed the step: wasm's inliner left such closures as
    /// calls, with their arrays in memory (the step ran 1.8× native in Chromium; #13).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn apply(&self, rail: bool, i: usize, motion: Motion, moment: f64, fixed_moment: bool, force: f64, x0: f64, v0: f64) -> (f64, f64) {
        match self.prepared_axis(rail, i, motion, fixed_moment) {
            Some(a) => a.apply(force, x0, v0),
            None => self.compute(rail, i, motion, moment).apply(force, x0, v0),
        }
    }

    /// [`Self::apply`]'s velocity from an undeflected axis ([`AxisStep::velocity`]).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn velocity(&self, rail: bool, i: usize, motion: Motion, moment: f64, fixed_moment: bool, force: f64, v0: f64) -> f64 {
        match self.prepared_axis(rail, i, motion, fixed_moment) {
            Some(a) => a.velocity(force, v0),
            None => self.compute(rail, i, motion, moment).velocity(force, v0),
        }
    }

    /// The step [`Self::apply`] applies where none is prepared, computed from the parameters.
    fn compute(&self, rail: bool, i: usize, motion: Motion, moment: f64) -> AxisStep {
        let p = self.params;
        let (friction, holds) = if rail { (&p.linear, self.holds.rails) } else { (&p.angular, self.holds.gimbals) };
        let viscous = friction.viscous[i] + self.field[usize::from(!rail)];
        if holds.locked >> i & 1 != 0 {
            AxisStep::LOCKED
        } else if motion.held() && friction.spring[i] == 0.0 && friction.damping[i] == 0.0 {
            // §3.3: below the thresholds static friction holds the axis ("the camera will stay
            // stationary"); with no spring and no damping nothing else acts, so it stays put.
            AxisStep::LOCKED
        } else if motion.held() {
            AxisStep::new(p.integrator, moment, friction.damping[i], friction.spring[i], self.dt)
        } else if motion.braked() {
            // At least `moment × 1/s` (with the principal moment, also for the level head's yaw)
            // so that the brake also stops a frictionless camera.
            let floor = if rail { p.mass } else { p.principal_inertia()[i] };
            AxisStep::dynamic(p.integrator, moment, viscous.max(floor) * p.brake, self.dt)
        } else {
            AxisStep::dynamic(p.integrator, moment, viscous, self.dt)
        }
    }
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

/// Ground contact: a camera whose centre ended the step below `lowest` is put back on it and
/// loses its downward speed (an inelastic contact: no bounce, no friction along the ground, which
/// the rails' own friction already gives).
#[inline(always)]
fn stay_above(state: &mut CameraState, lowest: f64) {
    if state.position.y < lowest {
        state.position.y = lowest;
        state.linear_velocity.y = state.linear_velocity.y.max(0.0);
    }
}

/// For the `held` rails: each one's stretch along its rail now (`rails`' columns) from its rest
/// point, and the rest points, a rail that was not resting (bit clear in `resting`) coming to rest
/// at `position` with no stretch.
#[inline(always)]
fn rail_rests(held: u8, resting: u8, rails: DMat3, position: DVec3, rest: [DVec3; 3]) -> ([f64; 3], [DVec3; 3]) {
    let mut stretch = [0.0; 3];
    let mut out = rest;
    for i in 0..3 {
        if held >> i & 1 == 0 {
            continue;
        }
        if resting >> i & 1 == 0 {
            out[i] = position;
        } else {
            stretch[i] = rails.col(i).dot(position - rest[i]);
        }
    }
    (stretch, out)
}

/// For the `held` gimbals: each one's deflection from its rest orientation (the component along
/// its axis of the rotation vector of `q₀⁻¹ q`), and the rest orientations, a gimbal that was not
/// resting coming to rest at `q`.
#[inline(always)]
fn gimbal_rests(held: u8, resting: u8, q: DQuat, rest: [DQuat; 3]) -> ([f64; 3], [DQuat; 3], [DVec3; 3]) {
    let mut deflection = [0.0; 3];
    let mut out = rest;
    let mut vectors = [DVec3::ZERO; 3];
    // Gimbals that came to rest together share θ₀: one rotation vector serves them all.
    let mut last: Option<(DQuat, DVec3)> = None;
    for i in 0..3 {
        if held >> i & 1 == 0 {
            continue;
        }
        if resting >> (i + 3) & 1 == 0 {
            out[i] = q;
        } else {
            let v = match last {
                Some((at, v)) if at == rest[i] => v,
                _ => rotation::to_rotation_vector(rest[i].conjugate() * q),
            };
            last = Some((rest[i], v));
            deflection[i] = v[i];
            vectors[i] = v;
        }
    }
    (deflection, out, vectors)
}

/// The free body's split for one step (see the module docs), from the principal moments and the
/// step alone.
#[derive(Clone, Copy, Debug, PartialEq)]
struct FreeSplit {
    /// The inverse principal moments, 1/(kg·m²).
    inv: DVec3,
    /// `τ c / 2` of the `X` and `Z` substeps (τ = h/2, c = 1/I_x − 1/I_y or 1/I_z − 1/I_y).
    ux: f64,
    uz: f64,
    /// `τ / I_y` of the spin `S` (τ = h/2).
    spin: f64,
}

impl FreeSplit {
    fn new(inertia: DVec3, dt: f64) -> Self {
        let inv = inertia.recip();
        let tau = 0.5 * dt;
        Self { inv, ux: 0.5 * tau * (inv.x - inv.y), uz: 0.5 * tau * (inv.z - inv.y), spin: tau * inv.y }
    }
}

/// The rotational half of a step.
struct Turned {
    orientation: DQuat,
    angular_velocity: DVec3,
    deflection: DVec3,
    /// The static and locked gimbals, bit `i` for axis `i`.
    fixed: u8,
    /// The static (not locked) gimbals, bit `i` for axis `i`, and their rest orientations.
    held: u8,
    rest: [DQuat; 3],
    /// The mount's rails (columns: world directions of rail x, y, z) at mid-step orientation.
    rails: DMat3,
}

/// Rotation of the body on three body-fixed gimbals (see the module docs).
#[inline(always)]
fn rotate_free(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
    let params = mount.params;
    let kinds = classify(mount.holds.gimbals, &params.angular, state.angular_velocity, torque, mount.brake);
    let q0 = state.orientation;
    let w = state.angular_velocity;
    if params.integrator == Integrator::Stable && kinds.fixed() == 0 {
        // A free body on a frictional mount (see the module docs):
        // X(h/2) Z(h/2) S(h/2) M(h) S(h/2) Z(h/2) X(h/2). The substeps leave q scaled by their
        // Cayley factors' lengths; it is normalised once at the end.
        let FreeSplit { inv, ux, uz, spin } = mount.prepared.map_or_else(|| FreeSplit::new(inertia, mount.dt), |p| p.split);
        let mut q = q0;
        let mut l = (inertia * w).to_array();
        rotation::dlm_substep::<0>(&mut q, &mut l, ux);
        rotation::dlm_substep::<2>(&mut q, &mut l, uz);
        rotation::spin(&mut q, &l, spin);
        // The orientation between the split's halves: the rails' frame. It is also what a step
        // backwards from the end would reach half-way, so translation stays time-symmetric, and
        // it is ready early, so translation need not wait for the second half.
        let mid = q;
        let (t, moment, inv) = (torque.to_array(), inertia.to_array(), inv.to_array());
        let mut l: [f64; 3] = std::array::from_fn(|i| {
            let w = mount.velocity(false, i, kinds.dynamic(), moment[i], true, t[i], l[i] * inv[i]);
            moment[i] * w
        });
        rotation::spin(&mut q, &l, spin);
        rotation::dlm_substep::<2>(&mut q, &mut l, uz);
        rotation::dlm_substep::<0>(&mut q, &mut l, ux);
        return Turned {
            orientation: rotation::normalize(q),
            angular_velocity: DVec3::from_array(l) * DVec3::from_array(inv),
            deflection: DVec3::ZERO,
            fixed: 0,
            held: 0,
            rest: state.angular_rest,
            rails: rotation::matrix_of_direction(mid),
        };
    }
    // Some axis held (static or locked), or the paper's scheme: the mount takes the gyroscopic
    // coupling of eq. 4, −ω × Iω, as a force held over the step, and each gimbal turns by its own
    // exact (or eq. B3) motion. On a locked gimbal the coupling of the other two vanishes (its rate
    // is zero), so locking stays exact. A static gimbal's spring pulls towards the orientation θ₀
    // at which it became static (eq. 5).
    let gyro = if params.integrator == Integrator::Paper {
        // The paper holds the term itself constant (Appendix B).
        DVec3::new((inertia.z - inertia.y) * w.y * w.z, (inertia.x - inertia.z) * w.x * w.z, (inertia.y - inertia.x) * w.x * w.y)
    } else {
        // The term only turns body L about ω (it keeps |L|): the force is that turn over the step,
        // made by a Cayley rotation, so it cannot feed itself as −ω × Iω held explicitly does when
        // the moments differ by decades.
        let l = inertia * w;
        let a = w * (-0.5 * mount.dt);
        let turned = l + (a.cross(l) + a.cross(a.cross(l))) * (2.0 / (1.0 + a.length_squared()));
        (l - turned) * (1.0 / mount.dt)
    };
    let (deflection, rest, from_rest) = if kinds.held == 0 {
        ([0.0; 3], state.angular_rest, [DVec3::ZERO; 3])
    } else {
        gimbal_rests(kinds.held, state.rest_mask, q0, state.angular_rest)
    };
    let moment = inertia.to_array();
    let m = move_axes(mount, false, kinds, moment, [true; 3], (torque - gyro).to_array(), deflection, w.to_array());
    let turn = DVec3::from_array(m.moved);
    let q = rotation::renormalize(q0 * rotation::from_rotation_vector(turn));
    // The rails half-way along the turn, computed alongside it rather than after it.
    let mid = q0 * rotation::from_rotation_vector(0.5 * turn);
    // The gimbals that turn freely carry the static ones' rest with them (a static pitch gimbal
    // holds its pitch while the camera pans): the rest turns by the free axes' part of the step
    // and of its rotation to the camera (what small loops of the static axes leave about the free
    // ones), so a deflection is the static axes' own and stays small.
    let free = !kinds.fixed() & 0b111;
    let mut rest = rest;
    if kinds.held != 0 && free != 0 {
        let free_part = |v: DVec3| DVec3::from_array(std::array::from_fn(|i| if free >> i & 1 != 0 { v[i] } else { 0.0 }));
        let mut last: Option<(DQuat, DQuat)> = None;
        for i in (0..3).filter(|i| kinds.held >> i & 1 != 0) {
            let moved = match last {
                Some((from, to)) if from == rest[i] => to,
                _ => rotation::renormalize(rest[i] * rotation::from_rotation_vector(free_part(turn + from_rest[i]))),
            };
            last = Some((rest[i], moved));
            rest[i] = moved;
        }
    }
    Turned {
        orientation: q,
        angular_velocity: DVec3::from_array(m.speed),
        deflection: DVec3::from_array(m.deflection),
        fixed: kinds.fixed(),
        held: kinds.held,
        rest,
        rails: DMat3::from_quat(mid),
    }
}

/// Rotation on a level two-axis head (horizon locked): pitch θ about body x, yaw ψ about world up,
/// no roll. A pan–tilt head is a two-axis mechanism: with world up `u = (0, cos θ, −sin θ)` in the
/// body, its energy is `T = ½ I_x θ'² + ½ J(θ) ψ'²` with the yaw moment `J(θ) = I_y cos²θ +
/// I_z sin²θ`, and Lagrange's equations (friction and torques as generalised forces) are
///
/// `I_x θ'' = τ_θ + ½ J'(θ) ψ'²`, `d/dt (J(θ) ψ') = τ_ψ`,
///
/// so `p_ψ = J ψ'`, the angular momentum about world up, is conserved with no torque and friction.
/// The stable integrator splits a step as `A(h/2) B(h) A(h/2)`: `A` is the frictionless head
/// (Störmer–Verlet in θ with `p_ψ` fixed, then `θ'` set from the energy, so `A` keeps energy and
/// `p_ψ` to rounding) and `B` the mount's exact viscous step of both rates with `J` held. With an
/// axis static, or with the paper's scheme, each axis is solved on its own with the coupling held
/// constant over the step (as the paper holds the gyroscopic term).
#[inline(always)]
fn rotate_level(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
    // World up in the body frame (in the body y–z plane), straight from the quaternion when it is
    // level, so the moment about it need not wait for the head's square root.
    let (head, up) = match Head::of(state.orientation) {
        Some(head) => (head, rotation::level_up_in_body(state.orientation)),
        None => {
            // Rolled (the lock was just switched on): level it first, keeping the view direction.
            let (mut q, mut w) = (state.orientation, state.angular_velocity);
            level(&mut q, &mut w);
            let head = Head::of(q).unwrap_or(Head { yaw: [1.0, 0.0], pitch: [1.0, 0.0] });
            (head, head.up_in_body())
        }
    };
    let w = state.angular_velocity;
    let yaw_moment = |up: DVec3| (inertia * up * up).element_sum().max(f64::MIN_POSITIVE);
    let moment = [inertia.x, yaw_moment(up)];
    let head_rate = DVec3::new(w.x, w.dot(up), 0.0);
    let head_torque = DVec3::new(torque.x, torque.dot(up), 0.0);
    let kinds = classify(mount.holds.head, &mount.params.angular, head_rate, head_torque, mount.brake);
    // dJ/dθ = 2 (I_z − I_y) sin θ cos θ, with (cos θ, −sin θ) = (up.y, up.z).
    let slope = |up: DVec3| -2.0 * (inertia.z - inertia.y) * up.y * up.z;
    let step = if mount.params.integrator == Integrator::Stable && kinds.fixed() & 0b11 == 0 {
        // Störmer–Verlet for the free head with the mount's step B in the middle of its drift:
        // K(h/2) D(h/2) B(h) D(h/2) K(h/2), where K kicks p_θ by the generalised force
        // ½ J'(θ) ψ'² = p_ψ² J'/(2 J²) and D drifts θ and ψ. The sequence is a palindrome of exact
        // (or second-order) flows, so the step is second order. Energy is then restored once at
        // the end: the free head keeps it, and B's change is known exactly (its moments are held),
        // so the end energy is the start's plus B's.
        let (i_x, inv_x, half) = (inertia.x, 1.0 / inertia.x, 0.5 * mount.dt);
        let kick = |up: DVec3, p2: f64, inv_j: f64| 0.25 * mount.dt * p2 * slope(up) * inv_j * inv_j;
        let drift = |pitch: [f64; 2], p: f64| {
            let turn = half * p * inv_x;
            let pitch = rotation::rotate_pair(pitch, rotation::half_angle(turn));
            (turn, pitch, Head { yaw: [1.0, 0.0], pitch }.up_in_body())
        };
        let (p_yaw, inv_j0) = (moment[1] * head_rate.y, 1.0 / moment[1]);
        let p2 = p_yaw * p_yaw;
        let energy = 0.5 * (i_x * head_rate.x * head_rate.x + p2 * inv_j0);
        let p = i_x * head_rate.x + kick(up, p2, inv_j0);
        let (pitch1, pitch_mid, up_mid) = drift(head.pitch, p);
        let j_mid = yaw_moment(up_mid);
        let inv_mid = 1.0 / j_mid;
        let yaw1 = 0.5 * half * p_yaw * (inv_j0 + inv_mid);
        // B(h): both rates' viscous steps, the yaw moment held at its mid-step value.
        let (rate, yaw_rate) = (p * inv_x, p_yaw * inv_mid);
        let rate_b = mount.velocity(false, 0, kinds.dynamic(), moment[0], true, head_torque.x, rate);
        let yaw_b = mount.velocity(false, 1, kinds.dynamic(), j_mid, false, torque.dot(up_mid), yaw_rate);
        let energy = energy + 0.5 * (i_x * (rate_b * rate_b - rate * rate) + j_mid * (yaw_b * yaw_b - yaw_rate * yaw_rate));
        let p_yaw = j_mid * yaw_b;
        let p2 = p_yaw * p_yaw;
        let p = i_x * rate_b;
        let (pitch2, _, up_end) = drift(pitch_mid, p);
        let inv_end = 1.0 / yaw_moment(up_end);
        let p = p + kick(up_end, p2, inv_end);
        let kinetic = energy - 0.5 * p2 * inv_end;
        let rate = if kinetic > 0.0 { (2.0 * kinetic * inv_x).sqrt().copysign(p) } else { p * inv_x };
        let yaw2 = 0.5 * half * p_yaw * (inv_mid + inv_end);
        HeadStep {
            yaw: yaw1 + yaw2,
            pitch: pitch1 + pitch2,
            pitch_rate: rate,
            yaw_rate: p_yaw * inv_end,
            deflection: [0.0; 2],
            rest: state.angular_rest,
        }
    } else {
        // Pitch and yaw each on their own (the head has no roll axis: its bit is locked in
        // `Holds::head`); a static axis' spring pulls towards the head angle at which it became
        // static. The yaw is solved for its momentum J ψ' (what torques change), and its rate at
        // the end follows from the end pitch's moment, so J's change needs no explicit force; the
        // pitch takes ½ J'(θ) ψ'² held at its start value. (Both held explicitly feed each other
        // and grow without bound when the moments differ by decades.)
        let coupling = [0.5 * slope(up) * head_rate.y * head_rate.y, 0.0];
        let (stretch, rest) = if kinds.held == 0 {
            ([0.0; 2], state.angular_rest)
        } else {
            head_rests(kinds.held, state.rest_mask, head, state.angular_rest)
        };
        let drive = [head_torque.x + coupling[0], head_torque.y + coupling[1]];
        let m = move_axes(mount, false, kinds, moment, [true, false], drive, stretch, [head_rate.x, head_rate.y]);
        let end_up = Head { yaw: [1.0, 0.0], pitch: rotation::rotate_pair(head.pitch, rotation::half_angle(m.moved[0])) }.up_in_body();
        let yaw_rate = m.speed[1] * moment[1] / yaw_moment(end_up);
        HeadStep { yaw: m.moved[1], pitch: m.moved[0], pitch_rate: m.speed[0], yaw_rate, deflection: m.deflection, rest }
    };
    let (next, rails) = head.turned(step.yaw, step.pitch);
    Turned {
        orientation: next.quat(),
        angular_velocity: DVec3::X * step.pitch_rate + next.up_in_body() * step.yaw_rate,
        deflection: DVec3::new(step.deflection[0], step.deflection[1], 0.0),
        fixed: kinds.fixed(),
        held: kinds.held,
        rest: step.rest,
        rails,
    }
}

/// One step of the level head: how far it yawed and pitched, the rates at the end and the static
/// axes' springs.
struct HeadStep {
    yaw: f64,
    pitch: f64,
    pitch_rate: f64,
    yaw_rate: f64,
    deflection: [f64; 2],
    rest: [DQuat; 3],
}

/// For the level head's `held` axes (bit 0 pitch, bit 1 yaw): each one's angle from the head
/// angle at which it came to rest, and the rest orientations (pitch's in slot 0, yaw's in slot 1),
/// an axis that was not resting coming to rest at `head`.
#[inline(never)]
fn head_rests(held: u8, resting: u8, head: Head, rest: [DQuat; 3]) -> ([f64; 2], [DQuat; 3]) {
    let mut angle = [0.0; 2];
    let mut out = rest;
    // Axes that came to rest together share the rest head: it is read once.
    let mut last: Option<(DQuat, Option<Head>)> = None;
    for i in 0..2 {
        if held >> i & 1 == 0 {
            continue;
        }
        if resting >> (i + 3) & 1 == 0 {
            out[i] = head.quat();
            continue;
        }
        let at_rest = match last {
            Some((at, h)) if at == rest[i] => h,
            _ => Head::of(rest[i]),
        };
        last = Some((rest[i], at_rest));
        if let Some(at_rest) = at_rest {
            let (now, then) = if i == 0 { (head.pitch, at_rest.pitch) } else { (head.yaw, at_rest.yaw) };
            // The half-angle pair of now − then; the angle the short way round.
            let [c, s] = rotation::rotate_pair(now, [then[0], -then[1]]);
            let [c, s] = if c < 0.0 { [-c, -s] } else { [c, s] };
            angle[i] = s * rotation::angle_per_half_sine(s * s, c);
        }
    }
    (angle, out)
}

/// §2.2: an axis is static while its speed is below the threshold speed and the driving force is
/// below the threshold force. A zero threshold means never static. Dynamic axes are braked while
/// `brake` is held.
#[inline(always)]
fn classify(holds: AxisHolds, friction: &AxisFriction, speed: DVec3, drive: DVec3, brake: bool) -> Kinds {
    let mut held = 0;
    if holds.can_hold != 0 {
        let (speed, drive) = (speed.to_array(), drive.to_array());
        let (threshold_speed, threshold_drive) = (friction.static_speed.to_array(), friction.static_threshold.to_array());
        for i in 0..3 {
            held |= u8::from((speed[i].abs() < threshold_speed[i]) & (drive[i].abs() < threshold_drive[i])) << i;
        }
        held &= holds.can_hold;
    }
    Kinds { held, locked: holds.locked, brake }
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
