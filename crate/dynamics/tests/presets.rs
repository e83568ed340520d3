//! Every preset keeps the promise of its comment: each number the comment states is computed here
//! from the parameters, and each behaviour it promises is checked on a run of the input-stream
//! replay that `camsim run` uses.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_dynamics::replay::{InputRow, InputStream, replay};
use physcam_dynamics::{AxisFriction, CameraState, DEFAULT_STEP, Drive, EmptyScene, PRESETS, Params, preset};

fn params(name: &str) -> Params {
    (preset(name).unwrap().build)()
}

/// The states of a camsim-style run of `rows` (each drive holds until the next row's time; the
/// last row's time is the end) from `start`, one per physics step.
fn run(p: &Params, rows: &[(f64, Drive)], start: CameraState) -> Vec<CameraState> {
    let rows = InputStream { changes: rows.iter().map(|&(at, drive)| InputRow { at, drive }).collect() };
    let mut out = Vec::new();
    replay(p, &rows, start, DEFAULT_STEP, None, &EmptyScene, |s| out.push(*s));
    out
}

fn comment(name: &str) -> &'static str {
    preset(name).unwrap().comment
}

/// Time constants `m/k` of the rails and `I/k` of the gimbals.
fn time_constants(p: &Params) -> ([f64; 3], [f64; 3]) {
    let i = p.principal_inertia();
    (std::array::from_fn(|a| p.mass / p.linear.viscous[a]), std::array::from_fn(|a| i[a] / p.angular.viscous[a]))
}

/// Damping ratios `ζ = k_vs / (2 √(k_ss m))` of the static springs.
fn damping_ratios(f: &AxisFriction, moments: DVec3) -> [f64; 3] {
    std::array::from_fn(|a| f.damping[a] / (2.0 * (f.spring[a] * moments[a]).sqrt()))
}

fn within(x: f64, lo: f64, hi: f64) -> bool {
    (lo..=hi).contains(&x)
}

/// How far a speed has decayed `seconds` after release, from a run: push until steady, let go.
fn decay_after(p: &Params, push: Drive, seconds: f64) -> f64 {
    let out = run(p, &[(0.0, push), (30.0, Drive::IDLE), (30.0 + seconds, Drive::IDLE)], CameraState::default());
    let released = out.iter().find(|s| s.time >= 30.0 - 1e-9).unwrap();
    out.last().unwrap().speed() / released.speed()
}

#[test]
fn acceleration_control_keeps_its_velocity() {
    // "every parameter but mass and inertia is zero": F = m a, and no force leaves v unchanged.
    let p = params("acceleration-control");
    assert_eq!((p.linear, p.angular), (AxisFriction::FREE, AxisFriction::FREE));
    let out = run(
        &p,
        &[(0.0, Drive::new(DVec3::new(0.0, 0.0, -2.0), DVec3::ZERO)), (1.0, Drive::IDLE), (3.0, Drive::IDLE)],
        CameraState::default(),
    );
    let at = |t: f64| out.iter().find(|s| s.time >= t - 1e-9).unwrap();
    assert!((at(1.0).linear_velocity.z + 2.0).abs() < 1e-12, "v = F t / m");
    assert_eq!(at(3.0).linear_velocity, at(1.0).linear_velocity, "it keeps its velocity");
}

#[test]
fn velocity_control_time_constants() {
    let p = params("velocity-control");
    let (lin, rot) = time_constants(&p);
    assert!(comment("velocity-control").contains("m/k_vd = 0.25 s") && comment("velocity-control").contains("I/k = 0.11–0.21 s"));
    assert!(lin.iter().all(|&t| (t - 0.25).abs() < 1e-12));
    assert!(rot.iter().all(|&t| within(t, 0.105, 0.215)), "{rot:?}");
    // From a run: one time constant after release, e⁻¹ of the speed is left.
    let left = decay_after(&p, Drive::new(DVec3::new(0.0, 0.0, -4.0), DVec3::ZERO), 0.25);
    assert!((left - (-1.0f64).exp()).abs() < 1e-6, "{left}");
}

#[test]
fn position_control_is_critically_damped_and_proportional() {
    let p = params("position-control");
    assert!(comment("position-control").contains("critically damped springs (k = 10 N/m, 0.5 N·m/rad)"));
    assert!(damping_ratios(&p.linear, DVec3::splat(p.mass)).iter().all(|z| (z - 1.0).abs() < 1e-12));
    assert!(damping_ratios(&p.angular, p.principal_inertia()).iter().all(|z| (z - 1.0).abs() < 1e-12));
    assert_eq!((p.linear.spring, p.angular.spring), (DVec3::splat(10.0), DVec3::splat(0.5)));
    // Displacement proportional to force: x = F/k at equilibrium, θ = T/k.
    let out =
        run(&p, &[(0.0, Drive::new(DVec3::new(3.0, 0.0, 0.0), DVec3::new(0.0, 0.05, 0.0))), (20.0, Drive::IDLE)], CameraState::default());
    let end = out.last().unwrap();
    // The stretch is measured along the rail as it points now (the camera turned by θ meanwhile).
    let stretch = (end.orientation * DVec3::X).dot(end.position);
    assert!((stretch - 0.3).abs() < 1e-6, "{stretch}");
    let (axis, angle) = end.orientation.to_axis_angle();
    assert!((angle - 0.1).abs() < 1e-6 && axis.y > 0.999999, "{angle} about {axis}");
}

#[test]
fn flying_vehicle_coasts_and_steers() {
    let p = params("flying-vehicle");
    assert_eq!(p.locks.linear, [true, true, false]);
    assert_eq!(p.mass, 2.0);
    let (lin, rot) = time_constants(&p);
    assert!(comment("flying-vehicle").contains("time constant 5 s") && comment("flying-vehicle").contains("I/k = 0.14–0.28 s"));
    assert!((lin[2] - 5.0).abs() < 1e-12);
    assert!(rot.iter().all(|&t| within(t, 0.135, 0.285)), "{rot:?}");
    let left = decay_after(&p, Drive::new(DVec3::new(0.0, 0.0, -0.4), DVec3::ZERO), 5.0);
    assert!((left - (-1.0f64).exp()).abs() < 1e-6, "{left}");
}

#[test]
fn walkthrough_dolly_and_rail_time_constants_and_locks() {
    let w = params("walkthrough");
    assert!(comment("walkthrough").contains("time constant 0.17 s"));
    assert!((time_constants(&w).0[0] - 0.17).abs() < 0.005);
    assert!(w.locks.horizon && w.locks.linear == [false, true, false] && w.locks.angular[2]);
    let d = params("dolly");
    assert!(comment("dolly").contains("10 kg camera with 5 N·s/m gives smooth 2 s glides"));
    assert!((time_constants(&d).0[0] - 2.0).abs() < 1e-12 && d.mass == 10.0);
    let left = decay_after(&d, Drive::new(DVec3::new(0.0, 0.0, -5.0), DVec3::ZERO), 2.0);
    assert!((left - (-1.0f64).exp()).abs() < 1e-6, "{left}");
    let r = params("rail");
    assert!(comment("rail").contains("time constant 2.5 s"));
    assert!((time_constants(&r).0[2] - 2.5).abs() < 1e-12);
    assert_eq!((r.locks.linear, r.locks.angular), ([true, true, false], [true; 3]));
    // Eye height stays, looking down and pushing forward (walkthrough); no rotation at all (rail).
    let look_down = CameraState::at_rest(DVec3::new(0.0, 1.6, 0.0), DQuat::from_rotation_x(-0.5));
    let out = run(&w, &[(0.0, Drive::new(DVec3::new(0.5, 1.0, -3.0), DVec3::new(0.0, 0.02, 0.0))), (3.0, Drive::IDLE)], look_down);
    assert!(out.iter().all(|s| s.position.y == 1.6));
    let out =
        run(&r, &[(0.0, Drive::new(DVec3::new(1.0, 1.0, -3.0), DVec3::new(0.1, 0.1, 0.1))), (3.0, Drive::IDLE)], CameraState::default());
    assert!(out.iter().all(|s| s.orientation == DQuat::IDENTITY && s.position.x == 0.0 && s.position.y == 0.0));
}

#[test]
fn hand_held_springs_are_lightly_damped() {
    let p = params("hand-held");
    assert!(comment("hand-held").contains("damping ratio 0.1") && comment("hand-held").contains("(2 N, 0.05 N·m)"));
    for z in damping_ratios(&p.linear, DVec3::splat(p.mass)).into_iter().chain(damping_ratios(&p.angular, p.principal_inertia())) {
        assert!((z - 0.1).abs() < 1e-12, "{z}");
    }
    assert_eq!((p.linear.static_threshold, p.angular.static_threshold), (DVec3::splat(2.0), DVec3::splat(0.05)));
    // "a larger one moves": above the threshold the camera breaks away and travels.
    let out = run(&p, &[(0.0, Drive::new(DVec3::new(2.5, 0.0, 0.0), DVec3::ZERO)), (2.0, Drive::IDLE)], CameraState::default());
    assert!(out.last().unwrap().position.x > 0.5, "{}", out.last().unwrap().position.x);
}

#[test]
fn tripod_never_translates() {
    let p = params("tripod");
    assert_eq!(p.locks.linear, [true; 3]);
    assert!(p.locks.horizon);
    // "threshold rate 0.1 rad/s, above 0.01 N·m over the damping 0.15".
    assert!(comment("tripod").contains("stay put below 0.01 N·m"));
    for a in 0..3 {
        assert!(p.angular.static_speed[a] > p.angular.static_threshold[a] / p.angular.damping[a]);
    }
    let out =
        run(&p, &[(0.0, Drive::new(DVec3::new(5.0, 5.0, -5.0), DVec3::new(0.05, 0.05, 0.0))), (2.0, Drive::IDLE)], CameraState::default());
    assert!(out.iter().all(|s| s.position == DVec3::ZERO));
}

/// Fourteen directions: the six axes and the eight diagonals.
fn directions() -> Vec<DVec3> {
    let mut d = vec![DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-1.0, 1.0] {
                d.push(DVec3::new(x, y, z).normalize());
            }
        }
    }
    d
}

#[test]
fn below_its_thresholds_every_preset_stays_put_and_returns_to_rest() {
    // A static axis under a constant force F below F_s moves towards F/k and back when released.
    // At its fastest the spring and damper balance F (the acceleration is zero there), so a
    // critically or over-damped axis never moves faster than F/k_vs; a lightly damped one peaks at
    // about F/√(k m) e^{−ζ π/2}. Each preset's threshold speed is above that bound, so input at 0.9
    // of the threshold, in any direction, never breaks away; released, every deflection decays
    // (ζ ω ≥ 0.6 s⁻¹ for every spring here: after 40 s, below e^{−24} of its start), so the
    // camera comes back to its rest pose. A threshold of 1e6 is a lock (§3.3), not a threshold.
    let mut checked = 0;
    for p in PRESETS {
        let params = (p.build)();
        for (side, f) in [("force", &params.linear), ("torque", &params.angular)] {
            let thresholds = f.static_threshold;
            let usable = (0..3).all(|a| thresholds[a] > 0.0 && thresholds[a] < 1e6 && f.static_speed[a] > 0.0);
            if !usable {
                continue;
            }
            for d in directions() {
                let input = thresholds * d * 0.9;
                let drive = if side == "force" { Drive::new(input, DVec3::ZERO) } else { Drive::new(DVec3::ZERO, input) };
                let start = CameraState::at_rest(DVec3::new(0.0, 1.0, 0.0), DQuat::from_rotation_y(0.2));
                let out = run(&params, &[(0.0, drive), (4.0, Drive::IDLE), (44.0, Drive::IDLE)], start);
                let bits = if side == "force" { 0b000_111 } else { 0b111_000 };
                let broke = out.iter().skip(1).find(|s| s.static_mask & bits != bits);
                assert!(broke.is_none(), "{} {side} {d}: broke away at t = {:?}", p.name, broke.map(|s| s.time));
                let end = out.last().unwrap();
                let moved = (end.position - start.position).length();
                let turned = 2.0 * (end.orientation.conjugate() * start.orientation).xyz().length().asin();
                assert!(moved < 1e-6 && turned < 1e-6, "{} {side} {d}: {moved} m, {turned} rad from rest", p.name);
                checked += 1;
            }
        }
    }
    assert!(checked >= 3 * 14, "hand-held (both sides) and tripod were checked: {checked}");
}

/// The felt blend: at a slider position `u` the forward time constant `τ = m/k_vd` (capped at
/// `FELT_TIME_CONSTANT_MAX` for a frictionless camera) is `τ_a^(1−u) τ_b^u`, so the middle of
/// acceleration → velocity control coasts for √(100 s × 0.25 s) = 5 s, not for the ≈ 7 s of the
/// raw s = 0.5 — and every quarter of the slider divides τ by the same factor.
#[test]
fn the_felt_blend_is_even_in_the_log_of_the_time_constant() {
    use physcam_dynamics::{FELT_TIME_CONSTANT_MAX, blend, felt_fraction, presets};
    let (a, b) = (presets::acceleration_control(), presets::velocity_control());
    let tau = |p: &physcam_dynamics::Params| (p.mass / p.linear.viscous.z).min(FELT_TIME_CONSTANT_MAX);
    let (ta, tb) = (FELT_TIME_CONSTANT_MAX, b.mass / b.linear.viscous.z);
    for u in [0.25, 0.5, 0.75] {
        let p = blend(&a, &b, felt_fraction(&a, &b, u));
        let want = ta.powf(1.0 - u) * tb.powf(u);
        assert!((tau(&p) / want - 1.0).abs() < 1e-6, "u {u}: τ {} want {want}", tau(&p));
    }
    assert_eq!(felt_fraction(&a, &b, 0.0), 0.0);
    assert_eq!(felt_fraction(&a, &b, 1.0), 1.0);
    // Equal time constants (same friction and mass): the slider is the raw fraction.
    let c = presets::velocity_control();
    assert_eq!(felt_fraction(&b, &c, 0.3), 0.3);
}
