//! Exact solution of one mount axis, `m x'' + c x' + k x = f`, over one step with constant `f`.
//!
//! Solving each axis in closed form (rather than with an explicit scheme) is what makes the default
//! integrator stable for every parameter the panel allows: the solution decays for any `c, k >= 0`
//! and any step, and stiff axes (friction or spring 1e6 on a 0.01 kg body) just settle within a step.
//! The formulas are arranged so that no term overflows or cancels catastrophically: the
//! over-damped case uses both roots in their stable forms and the near-critical case a series.

use crate::params::Integrator;

/// Largest `z = c Δt / m` for which [`AxisStep::exact`] sums the viscous step's series: below 1/8
/// the first omitted term is under 2e-18 relative.
const SERIES_LIMIT: f64 = 0.125;

/// One axis' motion over one step as a linear map: `x' = xx·x + xv·v + xf·f`,
/// `v' = vx·x + vv·v + vf·f`. It depends only on the axis' coefficients and the step, so it can be
/// prepared once per parameter change and applied with six multiply-adds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisStep {
    xx: f64,
    xv: f64,
    xf: f64,
    vx: f64,
    vv: f64,
    vf: f64,
}

impl AxisStep {
    /// A locked axis: it keeps its place (so it moves by nothing) and has no speed.
    pub const LOCKED: Self = Self { xx: 1.0, xv: 0.0, xf: 0.0, vx: 0.0, vv: 0.0, vf: 0.0 };

    /// The step of `integrator` for an axis of `mass`, `damping` and `stiffness` over `dt`.
    #[must_use]
    pub fn new(integrator: Integrator, mass: f64, damping: f64, stiffness: f64, dt: f64) -> Self {
        match integrator {
            Integrator::Stable => Self::exact(mass, damping, stiffness, dt),
            Integrator::Paper => Self::paper(mass, damping, stiffness, dt),
        }
    }

    /// The paper's eq. B3, `a x'' + b x' + c x = f` by central differences over `dt`, with
    /// `x_{t−Δt} = x − v Δt` and the new velocity the backward difference `(x_{t+Δt} − x)/Δt`:
    /// `x_{t+Δt} = (Δt² f − x (c Δt² − 2a) − x_{t−Δt} (a − b Δt/2)) / (a + b Δt/2)`, collected
    /// by `x`, `v` and `f`.
    #[must_use]
    pub fn paper(a: f64, b: f64, c: f64, dt: f64) -> Self {
        let d = a + dt / 2.0 * b;
        let lag = a - dt / 2.0 * b;
        Self { xx: 1.0 - c * dt * dt / d, xv: dt * lag / d, xf: dt * dt / d, vx: -c * dt / d, vv: lag / d, vf: dt / d }
    }

    /// The exact step of `mass` (kg or kg·m², > 0) and `damping` (N·s/m or N·m·s/rad, >= 0) over
    /// `dt` seconds with no spring (a dynamic axis), with the force held constant.
    #[must_use]
    pub fn viscous(mass: f64, damping: f64, dt: f64) -> Self {
        let inv_m = 1.0 / mass;
        let z = damping * inv_m * dt;
        // p1 = (1 − e^{−z})/z, p2 = (z − 1 + e^{−z})/z², em1 = e^{−z} − 1.
        let (p1, p2, em1) = if z < SERIES_LIMIT {
            // p2 = Σ (−z)ⁿ/(n+2)!, n < 10; p1 = 1 − z·p2 and em1 = −z·p1 follow from it exactly
            // (at z = 0, Newton's second law). Cheaper than `exp_m1` and two divisions, which
            // matters for the level head's yaw, whose moment changes every step; summed in pairs
            // (Estrin's scheme) so the chain of dependent operations is 4 deep, not 10.
            let (y, y2) = (-z, z * z);
            let y4 = y2 * y2;
            let pair = |a: f64, b: f64| a + y * b;
            let low = pair(1.0 / 2.0, 1.0 / 6.0) + y2 * pair(1.0 / 24.0, 1.0 / 120.0);
            let mid = pair(1.0 / 720.0, 1.0 / 5_040.0) + y2 * pair(1.0 / 40_320.0, 1.0 / 362_880.0);
            let high = pair(1.0 / 3_628_800.0, 1.0 / 39_916_800.0);
            let p2 = low + y4 * (mid + y4 * high);
            let p1 = 1.0 - z * p2;
            (p1, p2, -z * p1)
        } else {
            let em1 = crate::math::exp_m1(-z);
            (-em1 / z, (z + em1) / (z * z), em1)
        };
        Self { xx: 1.0, xv: dt * p1, xf: dt * dt * p2 * inv_m, vx: 0.0, vv: 1.0 + em1, vf: dt * p1 * inv_m }
    }

    /// A dynamic axis' step (no spring) with `integrator`: [`Self::viscous`] or eq. B3.
    #[must_use]
    pub fn dynamic(integrator: Integrator, mass: f64, damping: f64, dt: f64) -> Self {
        match integrator {
            Integrator::Stable => Self::viscous(mass, damping, dt),
            Integrator::Paper => Self::paper(mass, damping, 0.0, dt),
        }
    }

    /// The exact step of `mass` (kg or kg·m², > 0), `damping` (N·s/m or N·m·s/rad, >= 0) and
    /// `stiffness` (N/m or N·m/rad, >= 0) over `dt` seconds, with the force held constant.
    #[must_use]
    pub fn exact(mass: f64, damping: f64, stiffness: f64, dt: f64) -> Self {
        let inv_m = 1.0 / mass;
        let (a, w2) = (damping * inv_m, stiffness * inv_m);
        if w2 * dt * dt < 1e-12 {
            // A spring that changes by a negligible fraction over the step: its force is taken as
            // constant, added to the viscous step.
            let v = Self::viscous(mass, damping, dt);
            return Self { xx: 1.0 - stiffness * v.xf, vx: -stiffness * v.vf, ..v };
        }
        let beta = a / 2.0;
        let gamma2 = beta * beta - w2;
        let t = dt;
        // Transition matrix [[m11, m12], [m21, m22]] of (x − x_eq, v), x_eq = f / k.
        let (m11, m12, m22) = if gamma2.abs() * t * t < 1e-6 {
            let g = gamma2 * t * t;
            let eb = crate::math::exp(-beta * t);
            let cc = eb * (1.0 + g / 2.0 + g * g / 24.0);
            let ss = eb * t * (1.0 + g / 6.0 + g * g / 120.0);
            (cc + beta * ss, ss, cc - beta * ss)
        } else if gamma2 < 0.0 {
            let omega = (-gamma2).sqrt();
            let eb = crate::math::exp(-beta * t);
            let (sin, cos) = crate::math::sin_cos(omega * t);
            let (cc, ss) = (eb * cos, eb * sin / omega);
            (cc + beta * ss, ss, cc - beta * ss)
        } else {
            let gamma = gamma2.sqrt();
            let r1 = -w2 / (beta + gamma); // slow root, in the form that does not cancel
            let r2 = -(beta + gamma);
            let e1 = crate::math::exp(r1 * t);
            let e2 = crate::math::exp(r2 * t);
            let inv = 1.0 / (2.0 * gamma);
            ((-r2 * e1 + r1 * e2) * inv, (e1 - e2) * inv, (r1 * e1 - r2 * e2) * inv)
        };
        let m21 = -w2 * m12;
        Self { xx: m11, xv: m12, xf: (1.0 - m11) / stiffness, vx: m21, vv: m22, vf: m12 * inv_m }
    }

    /// Position and velocity after the step from `(x0, v0)` under `force`.
    #[inline]
    #[must_use]
    pub fn apply(&self, force: f64, x0: f64, v0: f64) -> (f64, f64) {
        (self.xx * x0 + self.xv * v0 + self.xf * force, self.vx * x0 + self.vv * v0 + self.vf * force)
    }

    /// The velocity after the step from an undeflected axis (`x0 = 0`) at `v0` under `force`.
    #[inline]
    #[must_use]
    pub fn velocity(&self, force: f64, v0: f64) -> f64 {
        self.vv * v0 + self.vf * force
    }
}

/// Position and velocity of one axis after `dt` seconds: [`AxisStep::exact`] applied once.
#[cfg(test)]
fn solve(mass: f64, damping: f64, stiffness: f64, force: f64, x0: f64, v0: f64, dt: f64) -> (f64, f64) {
    AxisStep::exact(mass, damping, stiffness, dt).apply(force, x0, v0)
}

#[cfg(test)]
mod tests {
    use super::solve;

    /// Reference: many tiny RK4 steps of the same ODE.
    fn rk4(m: f64, c: f64, k: f64, f: f64, x0: f64, v0: f64, dt: f64) -> (f64, f64) {
        let n = 20_000;
        let h = dt / f64::from(n);
        let acc = |x: f64, v: f64| (f - c * v - k * x) / m;
        let (mut x, mut v) = (x0, v0);
        for _ in 0..n {
            let (k1x, k1v) = (v, acc(x, v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        (x, v)
    }

    #[test]
    fn matches_fine_rk4_in_every_regime() {
        // (m, c, k): free, viscous, under-damped, critical, near-critical both sides, over-damped.
        let cases = [
            (1.0, 0.0, 0.0),
            (1.0, 3.0, 0.0),
            (1.0, 2.0, 0.0),
            (1.0, 0.5, 40.0),
            (2.0, 2.0 * (2.0f64 * 8.0).sqrt(), 8.0),
            (1.0, 2.0 * 10f64.sqrt() * (1.0 + 1e-5), 10.0),
            (1.0, 2.0 * 10f64.sqrt() * (1.0 - 1e-5), 10.0),
            (0.5, 30.0, 20.0),
            (1.0, 0.0, 1e-14),
        ];
        for &(m, c, k) in &cases {
            for &(f, x0, v0) in &[(0.0, 1.0, 0.0), (2.0, 0.0, 0.0), (-1.0, 0.3, 2.0)] {
                let dt = 0.05;
                let (x, v) = solve(m, c, k, f, x0, v0, dt);
                let (xr, vr) = rk4(m, c, k, f, x0, v0, dt);
                assert!((x - xr).abs() < 1e-9, "x {x} vs {xr} for m={m} c={c} k={k}");
                assert!((v - vr).abs() < 1e-8, "v {v} vs {vr} for m={m} c={c} k={k}");
            }
        }
    }

    #[test]
    fn viscous_series_agrees_with_exp_m1_across_its_limit() {
        // The viscous step sums a series below z = c Δt / m = 1/8 and uses exp_m1 above.
        let closed = |z: f64| {
            let em1 = crate::math::exp_m1(-z);
            (-em1 / z, (z + em1) / (z * z), 1.0 + em1)
        };
        for z in [0.01, 0.05, 0.1, 0.124_999, 0.125, 0.125_001] {
            let a = super::AxisStep::exact(1.0, z, 0.0, 1.0); // m = 1, Δt = 1: z = c
            let (p1, p2, vv) = closed(z);
            // The closed form's p2 cancels to about 2/z ulps; the series is exact to rounding.
            let tol = 4e-16 / z;
            assert!((a.xv - p1).abs() < tol && (a.vf - p1).abs() < tol, "z={z}: p1 {} vs {p1}", a.xv);
            assert!((a.xf - p2).abs() < tol, "z={z}: p2 {} vs {p2}", a.xf);
            assert!((a.vv - vv).abs() < 2e-16, "z={z}: e^-z {} vs {vv}", a.vv);
        }
        let tiny = super::AxisStep::exact(1.0, 1e-9, 0.0, 1.0);
        assert!((tiny.xf - (0.5 - 1e-9 / 6.0)).abs() < 1e-17 && (tiny.vv - (1.0 - 1e-9 + 5e-19)).abs() < 2e-16);
    }

    #[test]
    fn extreme_stiffness_settles_without_overflow() {
        // Heavily over-damped: the velocity's kick (m v0 / c = 1e-6 m) is absorbed at once and the
        // spring then creeps back with the slow time constant c/k = 1 s.
        let (x, v) = solve(0.01, 1e6, 1e6, 5.0, 1.0, 100.0, 1.0 / 30.0);
        let creep = 5e-6 + (1.0 - 5e-6 + 1e-6) * (-1.0f64 / 30.0).exp();
        assert!((x - creep).abs() < 1e-8 && (v + (creep - 5e-6)).abs() < 1e-6, "x={x} v={v}");
        let (x, v) = solve(0.01, 0.0, 1e6, 0.0, 1.0, 0.0, 1.0 / 30.0);
        assert!(x.abs() <= 1.0 + 1e-12 && v.is_finite(), "undamped spring keeps its energy: x={x}");
        let (x, v) = solve(0.01, 1e6, 0.0, 1.0, 0.0, 3.0, 1.0 / 30.0);
        assert!((v - 1e-6).abs() < 1e-15, "terminal speed f/c: v={v}");
        assert!((x - (3.0 * 1e-8 + 1e-6 / 30.0)).abs() < 1e-12, "x={x}");
    }
}
