//! Composing layers: a re-recording's chosen channels over the layer below, bit for bit.

use super::*;

/// Yaw (about world +y), pitch (about the turned x) and roll (about the turned z) of `q`, the
/// order of a pan–tilt head: `q = Ry(yaw) Rx(pitch) Rz(roll)`.
#[must_use]
pub fn yaw_pitch_roll(q: DQuat) -> [f64; 3] {
    let (w, x, y, z) = (q.w, q.x, q.y, q.z);
    // Rotation matrix entries of Ry Rx Rz: m12 = −sin(pitch); m02 = sin(yaw) cos(pitch), m22 =
    // cos(yaw) cos(pitch); m10 = cos(pitch) sin(roll), m11 = cos(pitch) cos(roll).
    let m12 = 2.0 * (y * z - w * x);
    let pitch = crate::math::atan2(-m12, (1.0 - m12 * m12).max(0.0).sqrt());
    let yaw = crate::math::atan2(2.0 * (x * z + w * y), 1.0 - 2.0 * (x * x + y * y));
    let roll = crate::math::atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z));
    [yaw, pitch, roll]
}

/// The orientation of [`yaw_pitch_roll`] angles.
#[must_use]
pub fn from_yaw_pitch_roll([yaw, pitch, roll]: [f64; 3]) -> DQuat {
    let half = |a: f64| crate::math::sin_cos(0.5 * a);
    let ((sy, cy), (sp, cp), (sr, cr)) = (half(yaw), half(pitch), half(roll));
    let qy = DQuat::from_xyzw(0.0, sy, 0.0, cy);
    let qp = DQuat::from_xyzw(sp, 0.0, 0.0, cp);
    let qr = DQuat::from_xyzw(0.0, 0.0, sr, cr);
    qy * qp * qr
}

/// The state whose `channels` come from `own` (a layer's camera after its step) and whose other
/// channels are `below`'s (the layer underneath), bit for bit. The mount's state (spring rests,
/// deflections, static bits) and the velocities of a group with any chosen channel are `own`'s.
#[must_use]
pub fn compose(below: &CameraState, own: &CameraState, channels: Channels) -> CameraState {
    if channels == Channels::ALL {
        return *own;
    }
    let mut c = *below;
    let linear = channels.0 & Channels::POSITION.0;
    if linear != 0 {
        for i in 0..3 {
            if channels.has(i) {
                c.position[i] = own.position[i];
                c.linear_velocity[i] = own.linear_velocity[i];
            }
        }
        c.linear_deflection = own.linear_deflection;
        c.linear_rest = own.linear_rest;
        c.static_mask = (c.static_mask & !0b111) | (own.static_mask & 0b111);
        c.rest_mask = (c.rest_mask & !0b111) | (own.rest_mask & 0b111);
    }
    let angular = channels.0 & Channels::ORIENTATION.0;
    if angular != 0 {
        c.orientation = if angular == Channels::ORIENTATION.0 {
            own.orientation
        } else {
            let (b, o) = (yaw_pitch_roll(below.orientation), yaw_pitch_roll(own.orientation));
            from_yaw_pitch_roll([0, 1, 2].map(|i| if channels.has(3 + i) { o[i] } else { b[i] }))
        };
        c.angular_velocity = own.angular_velocity;
        c.angular_deflection = own.angular_deflection;
        c.angular_rest = own.angular_rest;
        c.static_mask = (c.static_mask & !0b111_000) | (own.static_mask & 0b111_000);
        c.rest_mask = (c.rest_mask & !0b111_000) | (own.rest_mask & 0b111_000);
    }
    c
}
