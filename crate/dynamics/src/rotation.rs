//! Small rotations without trigonometry or square roots on the hot path.
//!
//! One physics step turns the camera by a few milliradians, so the half-angle sine and cosine are
//! evaluated by their Taylor series (exact to rounding below a quarter radian; a shorter one, inline,
//! for the usual half angle below 1/32 rad) instead of libm's `sin_cos`. Unit quaternions are
//! renormalised by one Newton step instead of a division by a square root, except after the free
//! body's split, whose Cayley factors are multiplied in unnormalised and removed by one exact
//! normalisation per step. The level (horizon-locked) head is kept as two half-angle pairs, yaw
//! about world up and pitch about body x, so it stays level by construction.

use glam::{DMat3, DQuat, DVec3};

/// Largest squared half angle (rad²) for which the series below are exact to rounding: at a
/// quarter radian the first omitted terms are below 1e-17 relative.
const SERIES_LIMIT: f64 = 0.0625;

/// Largest squared half angle (rad²) for the shorter series: a half angle of 1/32 rad.
const SHORT_SERIES_LIMIT: f64 = 1.0 / 1024.0;

/// `(cos x, sin x / x)` for `x² = x2`: series below [`SERIES_LIMIT`], libm above.
#[inline]
fn cos_sinc(x2: f64) -> (f64, f64) {
    if x2 < SHORT_SERIES_LIMIT {
        // The usual case (a step's half angle below 1/32 rad): the first omitted terms are below
        // 2.3e-17 and 2.5e-18.
        let c = 1.0 + x2 * (-1.0 / 2.0 + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0)));
        let s = 1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5_040.0)));
        (c, s)
    } else {
        cos_sinc_large(x2)
    }
}

/// [`cos_sinc`] for larger angles, out of line so that the usual case stays small enough to inline.
#[cold]
#[inline(never)]
fn cos_sinc_large(x2: f64) -> (f64, f64) {
    if x2 < SERIES_LIMIT {
        // Horner in x²; coefficients 1/(2n)! and 1/(2n+1)!.
        let c = 1.0
            + x2 * (-1.0 / 2.0
                + x2 * (1.0 / 24.0 + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0 + x2 * (1.0 / 479_001_600.0))))));
        let s = 1.0 + x2 * (-1.0 / 6.0 + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5_040.0 + x2 * (1.0 / 362_880.0 + x2 * (-1.0 / 39_916_800.0)))));
        (c, s)
    } else {
        let x = x2.sqrt();
        let (s, c) = crate::math::sin_cos(x);
        (c, s / x)
    }
}

/// `(cos(a/2), sin(a/2))` for a turn of `a` radians about one axis.
#[inline]
pub(crate) fn half_angle(a: f64) -> [f64; 2] {
    let h = 0.5 * a;
    let (c, sinc) = cos_sinc(h * h);
    [c, h * sinc]
}

/// The rotation by a body-frame rotation vector (axis × angle, rad).
#[inline]
pub(crate) fn from_rotation_vector(v: DVec3) -> DQuat {
    let h = 0.5 * v;
    let (c, sinc) = cos_sinc(h.length_squared());
    let s = h * sinc;
    DQuat::from_xyzw(s.x, s.y, s.z, c)
}

/// The half-angle pair `(cos, sin)` of `a + b` from those of `a` and `b`.
#[inline(always)]
pub(crate) fn rotate_pair(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[1] * b[0] + a[0] * b[1]]
}

/// Below this `s²` (half angles under ~11.5°, whole angles under ~23°) [`angle_per_half_sine`]
/// sums a series: its first dropped term is below 1e-17 there.
const HALF_SINE_SERIES_LIMIT: f64 = 0.04;

/// `asin(s)/s = Σ (2n)! / (4ⁿ (n!)² (2n+1)) s²ⁿ`, n = 0..=11.
const ASIN_SERIES: [f64; 12] = [
    1.0,
    1.0 / 6.0,
    3.0 / 40.0,
    5.0 / 112.0,
    35.0 / 1152.0,
    63.0 / 2816.0,
    231.0 / 13312.0,
    143.0 / 10240.0,
    6435.0 / 557056.0,
    12155.0 / 1245184.0,
    46189.0 / 5505024.0,
    88179.0 / 12058624.0,
];

/// `2 asin(s) / s` for the sine `s` of a half angle (`s2 = s²`, `c = cos`, `c ≥ 0`): the factor
/// from a half-angle sine to the whole angle. Static springs deflect little, so the usual case is
/// the series (no square root, division or arc tangent: this runs every step a gimbal is static),
/// summed by Estrin's scheme so its dependent chain is four multiply-adds deep, not twelve.
#[inline]
pub(crate) fn angle_per_half_sine(s2: f64, c: f64) -> f64 {
    if s2 < HALF_SINE_SERIES_LIMIT {
        let a = &ASIN_SERIES;
        let (x, x2) = (s2, s2 * s2);
        let x4 = x2 * x2;
        let pair = |i: usize| a[i] + x * a[i + 1];
        let low = pair(0) + x2 * pair(2);
        let mid = pair(4) + x2 * pair(6);
        let high = pair(8) + x2 * pair(10);
        2.0 * (low + x4 * (mid + x4 * high))
    } else {
        let s = s2.sqrt();
        2.0 * crate::math::atan2(s, c) / s
    }
}

/// The rotation vector (axis × angle, rad, the short way round) of a unit quaternion: the inverse
/// of [`from_rotation_vector`].
pub(crate) fn to_rotation_vector(q: DQuat) -> DVec3 {
    // q and −q are the same rotation; w ≥ 0 picks the angle in [0, π].
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    v * angle_per_half_sine(v.length_squared(), q.w)
}

/// `q` scaled back to unit length by one Newton step of `1/√n` about 1: exact to rounding for the
/// ~1e-15 drift a step leaves, with no square root or division.
#[inline]
pub(crate) fn renormalize(q: DQuat) -> DQuat {
    q * (1.5 - 0.5 * q.length_squared())
}

/// The rotation matrix of the unit quaternion along `q`, which need not be unit (one division).
#[inline]
pub(crate) fn matrix_of_direction(q: DQuat) -> DMat3 {
    let s = 2.0 / q.length_squared();
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    let (xs, ys, zs) = (x * s, y * s, z * s);
    let (wx, wy, wz) = (w * xs, w * ys, w * zs);
    let (xx, xy, xz) = (x * xs, x * ys, x * zs);
    let (yy, yz, zz) = (y * ys, y * zs, z * zs);
    DMat3::from_cols(
        DVec3::new(1.0 - (yy + zz), xy + wz, xz - wy),
        DVec3::new(xy - wz, 1.0 - (xx + zz), yz + wx),
        DVec3::new(xz + wy, yz - wx, 1.0 - (xx + yy)),
    )
}

/// `q` scaled to unit length (one square root and one division: for quaternions left scaled by
/// the Cayley factors of [`dlm_substep`] and [`spin`]).
#[inline]
pub(crate) fn normalize(q: DQuat) -> DQuat {
    q * (1.0 / q.length_squared().sqrt())
}

/// One free-body substep: the flow of `c L_I² / 2` over `τ`, a rotation about principal axis `I`
/// by `2·atan(u)` with `u = τ c L_I / 2` (`half_rate = τ c / 2`). This Cayley angle is still the
/// exact flow of a function of L_I alone, so a composition of such flows keeps |L| and world L
/// exactly, with no trigonometry. `q` is multiplied by the unnormalised factor `1 + u e_I`, which
/// scales it by `√(1 + u²)`; [`normalize`] removes the scale once per step. The quaternion product
/// is written out for an axis-aligned factor.
#[inline(always)]
pub(crate) fn dlm_substep<const I: usize>(q: &mut DQuat, l: &mut [f64; 3], half_rate: f64) {
    let u = half_rate * l[I];
    let inv_n2 = 1.0 / (1.0 + u * u);
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    *q = match I {
        0 => DQuat::from_xyzw(x + w * u, y + z * u, z - y * u, w - x * u),
        1 => DQuat::from_xyzw(x - z * u, y + w * u, z + x * u, w - y * u),
        _ => DQuat::from_xyzw(x + y * u, y - x * u, z + w * u, w - z * u),
    };
    // L in the body frame turns the opposite way by the full angle. Written as one division of
    // each numerator so the next substep's u waits on a single divide.
    let (j, k) = ((I + 1) % 3, (I + 2) % 3);
    let (lj, lk) = (l[j], l[k]);
    l[j] = (lj - u * (u * lj - 2.0 * lk)) * inv_n2;
    l[k] = (lk - u * (u * lk + 2.0 * lj)) * inv_n2;
}

/// The spin `S` of the free body over `τ`: the flow of `|L|² / 2I` (`rate = τ / I`), a rotation about
/// body L itself that leaves body L unchanged. Turned by the Cayley angle `2·atan(τ|L|/2I)` (the exact
/// flow of another function of |L|, so it still commutes with the per-axis flows), which needs no
/// trigonometry. As in [`dlm_substep`], `q` is multiplied by the unnormalised factor `1 + v`
/// (`v = τ L / 2I`); the quaternion product is written out.
#[inline(always)]
pub(crate) fn spin(q: &mut DQuat, l: &[f64; 3], rate: f64) {
    let h = 0.5 * rate;
    let (vx, vy, vz) = (h * l[0], h * l[1], h * l[2]);
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    *q = DQuat::from_xyzw(
        x + w * vx + y * vz - z * vy,
        y + w * vy - x * vz + z * vx,
        z + w * vz + x * vy - y * vx,
        w - x * vx - y * vy - z * vz,
    );
}

/// World up in the body frame for a unit quaternion `q` with no roll (its x component, zero for a
/// level `q`, is taken as exactly zero): the middle row of its rotation matrix.
#[inline]
pub(crate) fn level_up_in_body(q: DQuat) -> DVec3 {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    DVec3::new(0.0, 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x))
}

/// A level orientation: yaw `ψ` about world up, then pitch `θ` about body x, each held as the unit
/// pair `(cos, sin)` of its half angle. `q = yaw · pitch` has no roll relative to world up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Head {
    /// `(cos ψ/2, sin ψ/2)`.
    pub yaw: [f64; 2],
    /// `(cos θ/2, sin θ/2)`.
    pub pitch: [f64; 2],
}

/// Largest `|w z + x y|` (twice the sine of the roll residue, roughly) still taken as level.
const LEVEL_TOLERANCE: f64 = 1e-12;

impl Head {
    /// The head holding `q`, or `None` when `q` has roll (is not of the form yaw · pitch).
    pub fn of(q: DQuat) -> Option<Self> {
        let (w, x, y, z) = (q.w, q.x, q.y, q.z);
        if (w * z + x * y).abs() > LEVEL_TOLERANCE {
            return None;
        }
        // (w, y) = cos(θ/2)·yaw and (x, −z) = sin(θ/2)·yaw: take the yaw from the longer one.
        let (n1, n2) = (w * w + y * y, x * x + z * z);
        let head = if n1 >= n2 {
            let r = 1.0 / n1.sqrt();
            let (cy, sy) = (w * r, y * r);
            Self { yaw: [cy, sy], pitch: [n1 * r, x * cy - z * sy] }
        } else {
            let r = 1.0 / n2.sqrt();
            let (cy, sy) = (x * r, -z * r);
            Self { yaw: [cy, sy], pitch: [w * cy + y * sy, n2 * r] }
        };
        Some(head.renormalized())
    }

    /// Both pairs scaled back to unit length (one Newton step each).
    fn renormalized(self) -> Self {
        let fix = |p: [f64; 2]| {
            let k = 1.5 - 0.5 * (p[0] * p[0] + p[1] * p[1]);
            [p[0] * k, p[1] * k]
        };
        Self { yaw: fix(self.yaw), pitch: fix(self.pitch) }
    }

    /// The quaternion `yaw · pitch`.
    pub fn quat(self) -> DQuat {
        let ([cy, sy], [cx, sx]) = (self.yaw, self.pitch);
        DQuat::from_xyzw(cy * sx, sy * cx, -sy * sx, cy * cx)
    }

    /// World up in the body frame: `(0, cos θ, −sin θ)`.
    pub fn up_in_body(self) -> DVec3 {
        let [cx, sx] = self.pitch;
        DVec3::new(0.0, cx * cx - sx * sx, -2.0 * cx * sx)
    }

    /// The head after turning `yaw` radians about world up and `pitch` radians about body x, and
    /// the level rails half-way along the yaw turn, as columns: x horizontal right, world up, z
    /// horizontal backwards. The half-way heading comes from the quarter angle, and the turn's
    /// half angle from it by doubling, so the rails need no division and do not wait for the end.
    #[inline(always)]
    pub fn turned(self, yaw: f64, pitch: f64) -> (Self, DMat3) {
        let rot = rotate_pair;
        let [c, s] = half_angle(0.5 * yaw);
        let [hc, hs] = rot(self.yaw, [c, s]); // (cos, sin) of half the heading, half-way
        let (cos, sin) = (hc * hc - hs * hs, 2.0 * hc * hs);
        let rails = DMat3::from_cols(DVec3::new(cos, 0.0, -sin), DVec3::Y, DVec3::new(sin, 0.0, cos));
        let next = Self { yaw: rot(self.yaw, [c * c - s * s, 2.0 * c * s]), pitch: rot(self.pitch, half_angle(pitch)) };
        (next.renormalized(), rails)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vectors_round_trip_across_the_series_limit() {
        // The series and the arc tangent agree where they meet, and both invert the exponential.
        for angle in [0.0, 1e-9, 1e-4, 0.05, 0.1, 0.4, 0.4027, 0.4028, 0.5, 2.0, 3.1] {
            for axis in [DVec3::X, DVec3::new(0.3, -0.5, 0.8).normalize()] {
                let v = axis * angle;
                let back = to_rotation_vector(from_rotation_vector(v));
                assert!((back - v).length() <= 4e-16 * angle.max(1.0), "{angle}: {back:?} vs {v:?}");
                assert!((to_rotation_vector(-from_rotation_vector(v)) - v).length() <= 4e-16 * angle.max(1.0));
            }
        }
        let s2 = HALF_SINE_SERIES_LIMIT * (1.0 - 1e-12);
        let (series, exact) = (angle_per_half_sine(s2, (1.0 - s2).sqrt()), 2.0 * s2.sqrt().asin() / s2.sqrt());
        assert!((series - exact).abs() < 1e-15, "{series} vs {exact}");
    }

    #[test]
    fn small_rotations_match_glam() {
        for v in [DVec3::new(1e-3, -2e-3, 5e-4), DVec3::new(0.3, 0.1, -0.2), DVec3::new(0.0, 0.49, 0.0), DVec3::new(2.0, -1.0, 0.5)] {
            let ours = from_rotation_vector(v);
            let theirs = DQuat::from_scaled_axis(v);
            assert!((ours - theirs).length() < 2e-16, "{v}: {ours} vs {theirs}");
            let [c, s] = half_angle(v.x);
            assert!((c - (v.x / 2.0).cos()).abs() < 2e-16 && (s - (v.x / 2.0).sin()).abs() < 2e-16);
        }
        assert_eq!(from_rotation_vector(DVec3::ZERO), DQuat::IDENTITY);
        // Every tier of the series and both sides of each limit (half angles 1/32 and 1/4).
        for k in 0..=1200 {
            let a = f64::from(k) * 1e-3 - 0.6;
            let [c, s] = half_angle(a);
            assert!((c - (a / 2.0).cos()).abs() < 2.3e-16 && (s - (a / 2.0).sin()).abs() < 2e-16, "{a}");
        }
    }

    #[test]
    fn spin_turns_about_l_by_the_cayley_angle() {
        let q0 = DQuat::from_euler(glam::EulerRot::YXZ, 0.3, 0.2, -0.1);
        let l = [0.3, -0.5, 0.9];
        let mut q = q0;
        spin(&mut q, &l, 0.01);
        let lv = DVec3::from_array(l);
        let v = 0.01 * lv.length() / 2.0;
        // Scaled by the Cayley factor's length until normalised.
        assert!((q.length() - (1.0 + v * v).sqrt()).abs() < 1e-15);
        let q = normalize(q);
        let expect = q0 * DQuat::from_axis_angle(lv.normalize(), 2.0 * v.atan());
        assert!((q - expect).length() < 1e-15, "{q} vs {expect}");
        assert!((q.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn matrix_of_an_unnormalised_quaternion() {
        let q = DQuat::from_euler(glam::EulerRot::YXZ, 0.7, -0.3, 0.2);
        let m = matrix_of_direction(q * 3.7);
        assert!(m.abs_diff_eq(DMat3::from_quat(q), 1e-15));
        assert!((renormalize(q * (1.0 + 1e-9)).length() - 1.0).abs() < 1e-16);
        assert!((normalize(q * 3.7).length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn head_round_trips_and_finds_up() {
        for (yaw, pitch) in [(0.0, 0.0), (0.7, -0.4), (-2.9, 1.2), (3.1, -1.5), (1.0, 2.5), (-0.3, -3.0)] {
            let q = DQuat::from_rotation_y(yaw) * DQuat::from_rotation_x(pitch);
            for q in [q, -q] {
                let head = Head::of(q).expect("level");
                assert!(head.quat().dot(q).abs() > 1.0 - 1e-15, "yaw {yaw} pitch {pitch}");
                assert!(head.up_in_body().abs_diff_eq(q.inverse() * DVec3::Y, 1e-15));
                assert!(level_up_in_body(q).abs_diff_eq(q.inverse() * DVec3::Y, 1e-15));
                let turned = head.turned(0.01, -0.02).0.quat();
                let expect = DQuat::from_rotation_y(0.01) * q * DQuat::from_rotation_x(-0.02);
                assert!(turned.dot(expect).abs() > 1.0 - 1e-15);
            }
        }
        assert_eq!(Head::of(DQuat::from_rotation_z(0.1)), None, "roll is not level");
    }

    #[test]
    fn level_rails_follow_the_heading() {
        for (yaw, turn) in [(0.4, 0.2), (-3.0, -0.3), (3.1, 0.1), (1.0, 4.0)] {
            let a = Head::of(DQuat::from_rotation_y(yaw) * DQuat::from_rotation_x(0.3)).expect("level");
            let (next, rails) = a.turned(turn, -0.5);
            let expect = DMat3::from_quat(DQuat::from_rotation_y(yaw + turn / 2.0));
            assert!(rails.abs_diff_eq(expect, 1e-15), "{rails} vs {expect}");
            let q = DQuat::from_rotation_y(yaw + turn) * DQuat::from_rotation_x(-0.2);
            assert!(next.quat().dot(q).abs() > 1.0 - 1e-15);
        }
    }
}
