//! Turning the body over one step: the free body's split (see the step's module docs) and the
//! level head, each with the mount's exact step between its halves, and the gimbals' rests.

use super::*;

/// The free body's split for one step (see the module docs), from the principal moments and the
/// step alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FreeSplit {
    /// The inverse principal moments, 1/(kg·m²).
    inv: DVec3,
    /// `τ c / 2` of the `X` and `Z` substeps (τ = h/2, c = 1/I_x − 1/I_y or 1/I_z − 1/I_y).
    ux: f64,
    uz: f64,
    /// `τ / I_y` of the spin `S` (τ = h/2).
    spin: f64,
}

impl FreeSplit {
    pub(super) fn new(inertia: DVec3, dt: f64) -> Self {
        let inv = inertia.recip();
        let tau = 0.5 * dt;
        Self { inv, ux: 0.5 * tau * (inv.x - inv.y), uz: 0.5 * tau * (inv.z - inv.y), spin: tau * inv.y }
    }
}

/// The rotational half of a step.
pub(super) struct Turned {
    pub(super) orientation: DQuat,
    pub(super) angular_velocity: DVec3,
    pub(super) deflection: DVec3,
    /// The static and locked gimbals, bit `i` for axis `i`.
    pub(super) fixed: u8,
    /// The static (not locked) gimbals, bit `i` for axis `i`, and their rest orientations.
    pub(super) held: u8,
    pub(super) rest: [DQuat; 3],
    /// The mount's rails (columns: world directions of rail x, y, z) at mid-step orientation.
    pub(super) rails: DMat3,
}

/// Rotation of the body on three body-fixed gimbals (see the module docs).
#[inline(always)]
pub(super) fn rotate_free(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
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
/// constant over the step (as the paper holds the gyroscopic term); so is a head whose `J` is
/// constant (`I_y = I_z`), where there is no coupling and the per-axis steps are exact.
#[inline(always)]
pub(super) fn rotate_level(state: &CameraState, mount: &Mount<'_>, inertia: DVec3, torque: DVec3) -> Turned {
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
    // With I_y = I_z, J is constant: the head's flows commute and the per-axis steps below are
    // exact, where the split would be second order only.
    let varying = inertia.y != inertia.z;
    let step = if mount.params.integrator == Integrator::Stable && kinds.fixed() & 0b11 == 0 && varying {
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
pub(super) struct HeadStep {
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
pub(super) fn head_rests(held: u8, resting: u8, head: Head, rest: [DQuat; 3]) -> ([f64; 2], [DQuat; 3]) {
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
