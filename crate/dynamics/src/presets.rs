//! Named parameter sets for the paper's camera metaphors, and continuous blending between any two
//! (§4). All presets use a 1 kg camera unless said otherwise, so input gains of a few newtons fly
//! at walking-to-running speeds; the viewer scales forces to the scene's size.

use glam::DVec3;

use crate::params::{AxisFriction, Integrator, Locks, Params, ViscosityField};

/// A named preset with a one-line reason for its values.
#[derive(Clone, Copy, Debug)]
pub struct Preset {
    /// Name used by the panel, camsim and share URLs (kebab-case).
    pub name: &'static str,
    /// Why the values are what they are.
    pub comment: &'static str,
    /// Builds the parameter set.
    pub build: fn() -> Params,
}

/// Every preset, in the order the panel lists them.
pub const PRESETS: [Preset; 9] = [
    Preset {
        name: "acceleration-control",
        comment: "§3.1: every parameter but mass and inertia is zero, so the camera keeps its velocity and input changes it: pure acceleration control.",
        build: acceleration_control,
    },
    Preset {
        name: "velocity-control",
        comment: "§3.2: viscous friction dominates mass (time constant m/k_vd = 0.25 s; I/k = 0.11–0.21 s in rotation), so speed follows force: pure velocity control for close work.",
        build: velocity_control,
    },
    Preset {
        name: "position-control",
        comment: "§3.4: static thresholds of 1e6 keep every axis static, so the critically damped springs (k = 10 N/m, 0.5 N·m/rad) make displacement proportional to force: position control.",
        build: position_control,
    },
    Preset {
        name: "flying-vehicle",
        comment: "§3.3: rails x and y locked so the camera only moves along its view; heavy (2 kg) with little friction so it coasts like a vehicle (time constant 5 s); damped rotation steers (I/k = 0.14–0.28 s).",
        build: flying_vehicle,
    },
    Preset {
        name: "walkthrough",
        comment: "§3.2-3.3: level horizon, height rail locked (eye height fixed), roll locked; viscous 6 N·s/m on 1 kg (time constant 0.17 s) mixes mostly velocity with a little acceleration control.",
        build: walkthrough,
    },
    Preset {
        name: "tripod",
        comment: "§2.1: all three rails locked (no translation); level horizon; damped pan and tilt that stay put below 0.01 N·m and spring back to where you left them (threshold rate 0.1 rad/s, above 0.01 N·m over the damping 0.15, so a small twist cannot break away).",
        build: tripod,
    },
    Preset {
        name: "dolly",
        comment: "§2.1: translation in the ground plane only (level rails, height locked); a 10 kg camera with 5 N·s/m gives smooth 2 s glides.",
        build: dolly,
    },
    Preset {
        name: "rail",
        comment: "§2.1: one rail (forward/back along the start view) and no rotation at all; 5 kg for steady tracking shots (time constant 2.5 s).",
        build: rail,
    },
    Preset {
        name: "hand-held",
        comment: "§3.4: static thresholds (2 N, 0.05 N·m) with stiff, lightly damped springs (damping ratio 0.1) so a push below them bobs and pops back, a larger one moves: a bouncy hand-held camera.",
        build: hand_held,
    },
];

/// Finds a preset by name.
#[must_use]
pub fn preset(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

fn base() -> Params {
    Params {
        integrator: Integrator::Stable,
        mass: 1.0,
        size: DVec3::new(0.3, 0.2, 0.4),
        inertia: None,
        linear: AxisFriction::FREE,
        angular: AxisFriction::FREE,
        locks: Locks::default(),
        brake: 10.0,
        field: ViscosityField::default(),
        floor: true,
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn acceleration_control() -> Params {
    base()
}

/// See [`PRESETS`]. Also the default parameter set.
#[must_use]
pub fn velocity_control() -> Params {
    Params { linear: AxisFriction::viscous(4.0), angular: AxisFriction::viscous(0.1), ..base() }
}

/// The default parameter set is the velocity-control preset: the gentlest to fly.
impl Default for Params {
    fn default() -> Self {
        velocity_control()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn position_control() -> Params {
    let p = base();
    let i = p.principal_inertia();
    let k_rot = 0.5;
    Params {
        linear: AxisFriction {
            viscous: DVec3::splat(4.0),
            static_threshold: DVec3::splat(1e6),
            static_speed: DVec3::splat(1e6),
            spring: DVec3::splat(10.0),
            damping: DVec3::splat(2.0 * (10.0 * p.mass).sqrt()),
        },
        angular: AxisFriction {
            viscous: DVec3::splat(0.1),
            static_threshold: DVec3::splat(1e6),
            static_speed: DVec3::splat(1e6),
            spring: DVec3::splat(k_rot),
            damping: (i * k_rot * 4.0).map(f64::sqrt),
        },
        ..p
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn flying_vehicle() -> Params {
    Params {
        mass: 2.0,
        linear: AxisFriction { viscous: DVec3::new(0.0, 0.0, 0.4), ..AxisFriction::FREE },
        angular: AxisFriction::viscous(0.15),
        locks: Locks { linear: [true, true, false], ..Locks::default() },
        ..base()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn walkthrough() -> Params {
    Params {
        linear: AxisFriction::viscous(6.0),
        angular: AxisFriction::viscous(0.12),
        locks: Locks { linear: [false, true, false], angular: [false, false, true], horizon: true },
        ..base()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn tripod() -> Params {
    Params {
        angular: AxisFriction {
            viscous: DVec3::splat(0.15),
            static_threshold: DVec3::splat(0.01),
            // A static axis under a torque T never turns faster than T/k_vs (at its fastest the
            // spring and damper balance T), so a rate threshold above T_s/k_vs = 0.067 rad/s
            // keeps every twist below T_s from breaking away through the rate.
            static_speed: DVec3::splat(0.1),
            spring: DVec3::splat(0.2),
            damping: DVec3::splat(0.15),
        },
        locks: Locks { linear: [true; 3], angular: [false, false, true], horizon: true },
        ..base()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn dolly() -> Params {
    Params {
        mass: 10.0,
        linear: AxisFriction::viscous(5.0),
        angular: AxisFriction::viscous(0.6),
        locks: Locks { linear: [false, true, false], angular: [false, false, true], horizon: true },
        ..base()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn rail() -> Params {
    Params {
        mass: 5.0,
        linear: AxisFriction::viscous(2.0),
        locks: Locks { linear: [true, true, false], angular: [true; 3], horizon: false },
        ..base()
    }
}

/// See [`PRESETS`].
#[must_use]
pub fn hand_held() -> Params {
    let p = Params { mass: 0.8, ..base() };
    let (mass, inertia, ratio) = (p.mass, p.principal_inertia(), 0.1);
    let (k, k_rot) = (30.0, 1.0);
    Params {
        linear: AxisFriction {
            viscous: DVec3::splat(3.0),
            static_threshold: DVec3::splat(2.0),
            // The fastest a lightly damped static rail moves under a step below F_s is about
            // F_s/√(k m) e^{−ζ π/2} ≈ 0.31 m/s here (and again when released): the rate threshold
            // stays above it, so a push below F_s never breaks away.
            static_speed: DVec3::splat(0.5),
            spring: DVec3::splat(k),
            damping: DVec3::splat(2.0 * ratio * (k * mass).sqrt()),
        },
        angular: AxisFriction {
            viscous: DVec3::splat(0.1),
            static_threshold: DVec3::splat(0.05),
            // As for the rails: at most ≈ T_s/√(k I) e^{−ζ π/2} ≈ 0.46 rad/s on the lightest axis.
            static_speed: DVec3::splat(0.8),
            spring: DVec3::splat(k_rot),
            damping: (inertia * k_rot).map(f64::sqrt) * (2.0 * ratio),
        },
        ..p
    }
}

/// Reference below which a non-negative coefficient counts as "about zero" when blending, so that
/// a sweep from 0 to 1e6 moves through every decade instead of jumping at the end.
const BLEND_FLOOR: f64 = 1e-3;

/// Geometric blend of non-negative quantities: linear in `ln(1 + x/floor)`.
fn blend_positive(a: f64, b: f64, s: f64) -> f64 {
    let la = crate::math::ln_1p(a / BLEND_FLOOR);
    let lb = crate::math::ln_1p(b / BLEND_FLOOR);
    crate::math::exp_m1(la + (lb - la) * s) * BLEND_FLOOR
}

fn blend_vec(a: DVec3, b: DVec3, s: f64) -> DVec3 {
    DVec3::new(blend_positive(a.x, b.x, s), blend_positive(a.y, b.y, s), blend_positive(a.z, b.z, s))
}

fn blend_friction(a: &AxisFriction, b: &AxisFriction, s: f64) -> AxisFriction {
    AxisFriction {
        viscous: blend_vec(a.viscous, b.viscous, s),
        static_threshold: blend_vec(a.static_threshold, b.static_threshold, s),
        static_speed: blend_vec(a.static_speed, b.static_speed, s),
        spring: blend_vec(a.spring, b.spring, s),
        damping: blend_vec(a.damping, b.damping, s),
    }
}

/// A parameter set a fraction `s` (clamped to 0..=1) of the way from `a` to `b` (§4, continuous
/// variation). Positive quantities blend geometrically (mass and inertia purely, coefficients in
/// `ln(1 + x/1e-3)`), so a friction sweep from 0 to 1e6 passes smoothly through each decade.
/// Discrete choices (locks, integrator, field on/off) take the nearer end's value.
#[must_use]
pub fn blend(a: &Params, b: &Params, s: f64) -> Params {
    let s = if s.is_finite() { s.clamp(0.0, 1.0) } else { 0.0 };
    // The ends are the presets themselves, exactly (the logarithms below round in the last bit).
    if s == 0.0 || s == 1.0 {
        return if s == 0.0 { a.clone() } else { b.clone() };
    }
    let near = if s < 0.5 { a } else { b };
    let geo = |x: f64, y: f64| crate::math::powf(x, 1.0 - s) * crate::math::powf(y, s);
    let inertia = match (a.inertia, b.inertia) {
        (None, None) => None,
        _ => {
            let (ia, ib) = (a.principal_inertia(), b.principal_inertia());
            Some(DVec3::new(geo(ia.x, ib.x), geo(ia.y, ib.y), geo(ia.z, ib.z)))
        }
    };
    Params {
        integrator: near.integrator,
        mass: geo(a.mass, b.mass),
        size: DVec3::new(geo(a.size.x, b.size.x), geo(a.size.y, b.size.y), geo(a.size.z, b.size.z)),
        inertia,
        linear: blend_friction(&a.linear, &b.linear, s),
        angular: blend_friction(&a.angular, &b.angular, s),
        locks: near.locks,
        brake: geo(a.brake, b.brake),
        field: ViscosityField {
            enabled: near.field.enabled,
            near: geo(a.field.near, b.field.near),
            far: geo(a.field.far, b.field.far),
            linear: blend_positive(a.field.linear, b.field.linear, s),
            angular: blend_positive(a.field.angular, b.field.angular, s),
        }
        .ordered(),
        floor: near.floor,
    }
}

/// The longest forward time constant `m / k_vd` the felt blend tells apart, s: a camera that
/// coasts for longer than this feels like acceleration control (no friction, τ = ∞) to a person.
pub const FELT_TIME_CONSTANT_MAX: f64 = 100.0;

/// The forward rail's time constant `m / k_vd` (s; how long a push's speed lasts), capped at
/// [`FELT_TIME_CONSTANT_MAX`].
fn time_constant(mass: f64, viscous: f64) -> f64 {
    if viscous * FELT_TIME_CONSTANT_MAX <= mass { FELT_TIME_CONSTANT_MAX } else { mass / viscous }
}

/// The blend fraction `s` (for [`blend`]) at which the forward time constant is a fraction `u`
/// of the way from `a`'s to `b`'s *in its logarithm*: a slider over `u` feels even, the middle of
/// acceleration → velocity control coasting for the geometric mean of the two (capped) time
/// constants. The raw `s` is geometric in the coefficients, so most of its range still coasts.
/// Where the two time constants are equal, `s = u`.
#[must_use]
pub fn felt_fraction(a: &Params, b: &Params, u: f64) -> f64 {
    let u = if u.is_finite() { u.clamp(0.0, 1.0) } else { 0.0 };
    let tau = |s: f64| {
        let mass = crate::math::powf(a.mass, 1.0 - s) * crate::math::powf(b.mass, s);
        crate::math::ln(time_constant(mass, blend_positive(a.linear.viscous.z, b.linear.viscous.z, s)))
    };
    let (t0, t1) = (tau(0.0), tau(1.0));
    if (t1 - t0).abs() < 1e-9 || u == 0.0 || u == 1.0 {
        return u;
    }
    let target = t0 + (t1 - t0) * u;
    // ln τ(s) is monotone in s (mass and friction each move one way), so bisection finds it.
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (tau(mid) - target) * (t1 - t0) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}
