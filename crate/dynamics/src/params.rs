//! The camera's physical parameters (§2.1, §3 of the paper), one struct per concern.

use glam::DVec3;

use crate::schema;

/// Which integrator [`crate::step`] uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Exact per-axis solution plus a symplectic free-rotation split; stable for every allowed
    /// parameter and step. Stepped at a fixed rate by [`crate::FixedStepper`].
    #[default]
    Stable,
    /// The paper's explicit central-difference scheme (Appendix B, eq. B3), stepped once per
    /// displayed frame as in the paper. Diverges when `ω·Δt > 2` for `ω = sqrt(k/m)`.
    Paper,
}

impl Integrator {
    /// The name used in the parameter document.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Stable => "stable",
            Self::Paper => "paper",
        }
    }
}

/// Friction and spring coefficients of the three rails or the three gimbals of the mount, one
/// value per body axis (x, y, z). Units are for the rails; the gimbals use the rotational ones.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisFriction {
    /// Dynamic viscous friction `k_vd` (eq. 3, 6): N·s/m (rails) or N·m·s/rad (gimbals), 0..=1e6.
    /// Acts while the axis is dynamic. Zero everywhere gives pure acceleration control (§3.1);
    /// large values give velocity control (§3.2).
    pub viscous: DVec3,
    /// Static threshold force `F_s` (N) or torque `T_s` (N·m), 0..=1e6. The axis is static while the
    /// driving force is below it and the speed is below `static_speed`. Zero: never static.
    pub static_threshold: DVec3,
    /// Static threshold speed `v_s` (m/s) or `ω_s` (rad/s), 0..=1e6. Zero: never static.
    pub static_speed: DVec3,
    /// Spring constant `k_ss` (eq. 2, 5) acting while static: N/m or N·m/rad, 0..=1e6.
    pub spring: DVec3,
    /// Spring damping `k_vs` acting while static: N·s/m or N·m·s/rad, 0..=1e6.
    pub damping: DVec3,
}

impl AxisFriction {
    /// No friction and no springs on any axis: pure acceleration control.
    pub const FREE: Self =
        Self { viscous: DVec3::ZERO, static_threshold: DVec3::ZERO, static_speed: DVec3::ZERO, spring: DVec3::ZERO, damping: DVec3::ZERO };

    /// Only viscous friction, the same on all three axes.
    #[must_use]
    pub fn viscous(k: f64) -> Self {
        Self { viscous: DVec3::splat(k), ..Self::FREE }
    }
}

/// Degrees of freedom the mount holds fixed. A locked axis never moves: its speed is exactly zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Locks {
    /// Locked rails (x, y, z). With `horizon` set, the rails are level (see [`Locks::horizon`]).
    pub linear: [bool; 3],
    /// Locked gimbals (pitch about x, yaw about y, roll about z), body frame.
    pub angular: [bool; 3],
    /// Keep the horizon level: the camera never rolls relative to world up, while yaw and pitch
    /// stay free. Yaw then turns about world up, and the rails become level like a dolly's: x stays
    /// horizontal to the right, y is world up, z is horizontal backwards (forward is −z).
    pub horizon: bool,
}

/// The viscosity field (§4): viscous friction that rises near scene objects, so the camera moves
/// from acceleration control far away to velocity control close up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscosityField {
    /// Whether the field acts. Default false.
    pub enabled: bool,
    /// Distance (m) at and below which the full extra friction acts. Default 0.5 m, > 0.
    pub near: f64,
    /// Distance (m) at and beyond which no extra friction acts. Default 5 m, > `near`.
    pub far: f64,
    /// Extra linear viscous friction at `near`, N·s/m, added on every rail. Default 20.
    pub linear: f64,
    /// Extra angular viscous friction at `near`, N·m·s/rad, added on every gimbal. Default 0.2.
    pub angular: f64,
}

impl Default for ViscosityField {
    fn default() -> Self {
        Self { enabled: false, near: 0.5, far: 5.0, linear: 20.0, angular: 0.2 }
    }
}

impl ViscosityField {
    /// `far` must exceed `near` by at least this factor: the smoothstep divides by `ln(far/near)`.
    pub const MIN_SPAN: f64 = 1.0001;

    /// Whether `far` exceeds `near` by at least [`Self::MIN_SPAN`] (the one rule the document, the
    /// blend and the panel apply).
    #[must_use]
    pub fn is_ordered(&self) -> bool {
        self.far >= self.near * Self::MIN_SPAN
    }

    /// The same field with `far` raised to the smallest value the rule allows, if it is below it.
    #[must_use]
    pub fn ordered(self) -> Self {
        Self { far: self.far.max(self.near * Self::MIN_SPAN), ..self }
    }

    /// After `near` was moved: `far` is pushed out to keep the rule, and `near` held back where
    /// `far` would pass its largest allowed value.
    #[must_use]
    pub fn ordered_from_near(self) -> Self {
        let far = self.far.max(self.near * Self::MIN_SPAN).min(schema::FIELD_FAR.max);
        Self { far, near: self.near.min(far / Self::MIN_SPAN), ..self }
    }

    /// After `far` was moved: `near` is pulled in to keep the rule, and `far` held back where
    /// `near` would pass its smallest allowed value.
    #[must_use]
    pub fn ordered_from_far(self) -> Self {
        let near = self.near.min(self.far / Self::MIN_SPAN).max(schema::FIELD_NEAR.min);
        Self { near, far: self.far.max(near * Self::MIN_SPAN), ..self }
    }

    /// Weight of the extra friction at `distance` metres from the scene: 1 at or inside `near`, 0 at
    /// or beyond `far`, a smoothstep in log distance between (scenes span decades).
    #[must_use]
    pub fn weight(&self, distance: f64) -> f64 {
        if !self.enabled || !distance.is_finite() || distance >= self.far {
            return 0.0;
        }
        if distance <= self.near {
            return 1.0;
        }
        let ln = crate::math::ln;
        let s = (ln(self.far) - ln(distance)) / (ln(self.far) - ln(self.near));
        s * s * (3.0 - 2.0 * s)
    }
}

/// Everything that determines how the camera responds to forces.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Which integrator to use. Default [`Integrator::Stable`].
    pub integrator: Integrator,
    /// Camera mass `m`, kg, 0.01..=1e6. Default 1 kg.
    pub mass: f64,
    /// Camera box size `d_x, d_y, d_z` in metres, used for the inertia tensor (eq. A3) unless
    /// `inertia` is given. Each 1e-3..=1e3. Default 0.3 × 0.2 × 0.4 m.
    pub size: DVec3,
    /// Principal moments of inertia `I_xx, I_yy, I_zz`, kg·m², 1e-6..=1e6. `None`: from `size`.
    pub inertia: Option<DVec3>,
    /// The rails: translation along body x, y, z.
    pub linear: AxisFriction,
    /// The gimbals: rotation about body x, y, z.
    pub angular: AxisFriction,
    /// Locked axes and the level-horizon lock.
    pub locks: Locks,
    /// Momentary brake (§4): while engaged, viscous friction is multiplied by this factor,
    /// 1..=1e3. The multiplied friction is at least `mass × 1/s` (inertia × 1/s for the gimbals), so
    /// that the brake also stops a frictionless (acceleration-control) camera. Default 10.
    pub brake: f64,
    /// The viscosity field (§4).
    pub field: ViscosityField,
    /// Ground contact (not in the paper): the camera's box cannot pass below the scene's ground, so
    /// its centre stays at least half its height (`size` y) above it. On in every preset and by
    /// default (a document without the key gets it); off: the paper's dynamics as written. A take's
    /// parameters without the key read as off, as they were recorded.
    pub floor: bool,
}

impl Params {
    /// The principal moments of inertia in use: `inertia` if set, else the homogeneous box of
    /// eq. A3, `I_xx = m/12 (d_y² + d_z²)` and so on, clamped to the allowed range.
    #[must_use]
    pub fn principal_inertia(&self) -> DVec3 {
        self.inertia.unwrap_or_else(|| box_inertia(self.mass, self.size))
    }
}

/// Principal moments of inertia of a homogeneous box (eq. A3), clamped to the range of
/// [`schema::INERTIA`].
#[must_use]
pub fn box_inertia(mass: f64, size: DVec3) -> DVec3 {
    let d2 = size * size;
    (DVec3::new(d2.y + d2.z, d2.x + d2.z, d2.x + d2.y) * (mass / 12.0))
        .clamp(DVec3::splat(schema::INERTIA.min), DVec3::splat(schema::INERTIA.max))
}
