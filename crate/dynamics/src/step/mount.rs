//! The mount's side of a step: which axes are held by static friction or locked (§2.2), and the
//! rests of the springs that act on a held axis.

use super::*;

/// How one unlocked axis moves during a step, and its index in the prepared tables: bit 1 is set
/// while it is static (§2.2: the damped spring pulls it back towards where it entered the static
/// state), bit 0 while the brake is held; a dynamic axis has viscous friction only, and a static
/// one ignores the brake. Built without branches, as `held << 1 | brake`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Motion(pub(super) u8);

impl Motion {
    /// Every motion, in table order.
    pub(super) const ALL: [Self; MOTIONS] = [Self(0), Self(1), Self(2), Self(3)];

    pub(super) fn held(self) -> bool {
        self.0 & 2 != 0
    }

    pub(super) fn braked(self) -> bool {
        self.0 == 1
    }
}

pub(super) const MOTIONS: usize = 4;

/// For rails, gimbals and the level head's axes: which the parameters lock, and which can be
/// static at all (both thresholds above zero), as bit masks (bit `i` for axis `i`). They depend on
/// the parameters alone, so a step that cannot hold any axis skips the comparisons.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Holds {
    pub(super) rails: AxisHolds,
    pub(super) gimbals: AxisHolds,
    /// The level head: the gimbals with roll locked.
    pub(super) head: AxisHolds,
}

/// One side's locked and holdable axes, bit `i` for axis `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct AxisHolds {
    pub(super) locked: u8,
    pub(super) can_hold: u8,
}

impl AxisHolds {
    pub(super) fn of(friction: &AxisFriction, locks: &[bool; 3]) -> Self {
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
    pub(super) fn of(params: &Params) -> Self {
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
pub(super) struct Kinds {
    pub(super) held: u8,
    pub(super) locked: u8,
    pub(super) brake: bool,
}

impl Kinds {
    /// Axis `i`'s motion (locked axes are handled by their steps, not here).
    pub(super) fn motion(self, i: usize) -> Motion {
        Motion((self.held >> i & 1) << 1 | u8::from(self.brake))
    }

    /// The motion of the dynamic axes.
    pub(super) fn dynamic(self) -> Motion {
        Motion(u8::from(self.brake))
    }

    /// The static and locked axes, bit `i` for axis `i`.
    pub(super) fn fixed(self) -> u8 {
        self.held | self.locked
    }
}

/// Where one step's per-axis coefficients come from: the prepared ones where they apply, else
/// computed on the spot (the same function of the same numbers, so the same bits).
pub(super) struct Mount<'a> {
    pub(super) params: &'a Params,
    pub(super) prepared: Option<&'a PreparedStep>,
    pub(super) holds: Holds,
    pub(super) dt: f64,
    pub(super) brake: bool,
    /// Extra viscous friction from the field this step (rails, gimbals); prepared coefficients
    /// for dynamic axes apply only where it is zero.
    pub(super) field: [f64; 2],
}

impl Mount<'_> {
    /// The prepared step of rail or gimbal `i` (`rail` picks which) in `motion`, where one applies:
    /// not with the field's extra friction on a dynamic axis, nor for a moment that changes each
    /// step (`fixed_moment` is false for the level head's yaw, whose moment about world up changes
    /// with pitch). Read in place: copying an entry out costs store-forwarding stalls.
    #[inline(always)]
    pub(super) fn prepared_axis(&self, rail: bool, i: usize, motion: Motion, fixed_moment: bool) -> Option<&AxisStep> {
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
    /// calls, with their arrays in memory.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn apply(
        &self,
        rail: bool,
        i: usize,
        motion: Motion,
        moment: f64,
        fixed_moment: bool,
        force: f64,
        x0: f64,
        v0: f64,
    ) -> (f64, f64) {
        match self.prepared_axis(rail, i, motion, fixed_moment) {
            Some(a) => a.apply(force, x0, v0),
            None => self.compute(rail, i, motion, moment).apply(force, x0, v0),
        }
    }

    /// [`Self::apply`]'s velocity from an undeflected axis ([`AxisStep::velocity`]).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn velocity(&self, rail: bool, i: usize, motion: Motion, moment: f64, fixed_moment: bool, force: f64, v0: f64) -> f64 {
        match self.prepared_axis(rail, i, motion, fixed_moment) {
            Some(a) => a.velocity(force, v0),
            None => self.compute(rail, i, motion, moment).velocity(force, v0),
        }
    }

    /// The step [`Self::apply`] applies where none is prepared, computed from the parameters.
    pub(super) fn compute(&self, rail: bool, i: usize, motion: Motion, moment: f64) -> AxisStep {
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

/// Ground contact: a camera whose centre ended the step below `lowest` is put back on it and
/// loses its downward speed (an inelastic contact: no bounce, no friction along the ground, which
/// the rails' own friction already gives).
#[inline(always)]
pub(super) fn stay_above(state: &mut CameraState, lowest: f64) {
    if state.position.y < lowest {
        state.position.y = lowest;
        state.linear_velocity.y = state.linear_velocity.y.max(0.0);
    }
}

/// For the `held` rails: each one's stretch along its rail now (`rails`' columns) from its rest
/// point, and the rest points, a rail that was not resting (bit clear in `resting`) coming to rest
/// at `position` with no stretch.
#[inline(always)]
pub(super) fn rail_rests(held: u8, resting: u8, rails: DMat3, position: DVec3, rest: [DVec3; 3]) -> ([f64; 3], [DVec3; 3]) {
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
pub(super) fn gimbal_rests(held: u8, resting: u8, q: DQuat, rest: [DQuat; 3]) -> ([f64; 3], [DQuat; 3], [DVec3; 3]) {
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

/// §2.2: an axis is static while its speed is below the threshold speed and the driving force is
/// below the threshold force. A zero threshold means never static. Dynamic axes are braked while
/// `brake` is held.
#[inline(always)]
pub(super) fn classify(holds: AxisHolds, friction: &AxisFriction, speed: DVec3, drive: DVec3, brake: bool) -> Kinds {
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
