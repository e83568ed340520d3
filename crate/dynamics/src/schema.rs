//! One description of every key of the parameter document: its unit, range, slider scale and
//! meaning (with the paper's equation). Document validation, the viewer's sliders and hover text,
//! and the parameter table of docs/parameters.md are all read from here, so they cannot disagree.
//!
//! Defaults are not repeated here: they are [`crate::Params::default`]'s values (the table reads
//! them from the default document).

/// What a key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// One number.
    Number,
    /// Three numbers `[x, y, z]`, one per body axis.
    Triple,
    /// `true` or `false`.
    Flag,
    /// Three booleans `[x, y, z]`.
    Flags,
    /// One of a few strings.
    Choice(&'static [&'static str]),
}

/// One key of the parameter document.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// The key's path in the document, e.g. `linear.viscous`.
    pub path: &'static str,
    /// What it holds.
    pub kind: Kind,
    /// SI unit; empty for pure numbers and flags.
    pub unit: &'static str,
    /// Smallest allowed value (numbers only).
    pub min: f64,
    /// Largest allowed value (numbers only).
    pub max: f64,
    /// Whether a slider for it is logarithmic (the value spans decades).
    pub log: bool,
    /// A short name in plain words, for the panel.
    pub label: &'static str,
    /// What it does, one line, with the paper's section or equation.
    pub meaning: &'static str,
    /// The default in words when the default document does not write the key (e.g. `inertia`).
    pub default_text: &'static str,
}

/// Largest value of a friction, spring or threshold. A static threshold this large holds any force
/// the input devices can produce ("lock" by very high static friction, §3.3).
pub const MAX_COEFFICIENT: f64 = 1e6;

const fn coefficient(path: &'static str, unit: &'static str, label: &'static str, meaning: &'static str) -> Key {
    Key { path, kind: Kind::Triple, unit, min: 0.0, max: MAX_COEFFICIENT, log: true, label, meaning, default_text: "" }
}

/// `integrator`.
pub const INTEGRATOR: Key = Key {
    path: "integrator",
    kind: Kind::Choice(&["stable", "paper"]),
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "integrator",
    meaning: "`stable`: exact per-axis solution at a fixed 120 Hz step, stable for every value below and independent of the frame rate. `paper`: the paper's explicit central differences (eq. B3), stepped once per displayed frame; diverges when ω·Δt > 2",
    default_text: "",
};
/// `mass`.
pub const MASS: Key = Key {
    path: "mass",
    kind: Kind::Number,
    unit: "kg",
    min: 0.01,
    max: 1e6,
    log: true,
    label: "mass",
    meaning: "§3.1: the degree of acceleration control; a heavier camera is smoother and harder to stop",
    default_text: "",
};
/// `size`.
pub const SIZE: Key = Key {
    path: "size",
    kind: Kind::Triple,
    unit: "m",
    min: 1e-3,
    max: 1e3,
    log: true,
    label: "box size",
    meaning: "the camera box, for the inertia tensor (eq. A3)",
    default_text: "",
};
/// `inertia`.
pub const INERTIA: Key = Key {
    path: "inertia",
    kind: Kind::Triple,
    unit: "kg·m²",
    min: 1e-6,
    max: 1e6,
    log: true,
    label: "inertia",
    meaning: "§3.1: principal moments (the degree of torque control); overrides `size`",
    default_text: "from `size`",
};
/// `linear.viscous`.
pub const LINEAR_VISCOUS: Key = coefficient("linear.viscous", "N·s/m", "viscous friction", "k_vd (eq. 3): velocity control, while dynamic");
/// `linear.static_force`.
pub const LINEAR_STATIC_FORCE: Key = coefficient(
    "linear.static_force",
    "N",
    "static threshold force",
    "F_s (§3.3): a rail is static while the driving force is below it and the speed below `static_speed`; 0 = never static",
);
/// `linear.static_speed`.
pub const LINEAR_STATIC_SPEED: Key = coefficient(
    "linear.static_speed",
    "m/s",
    "static threshold speed",
    "v_s (§3.3): below it (and below F_s) a rail stops; 0 = never static",
);
/// `linear.spring`.
pub const LINEAR_SPRING: Key = coefficient(
    "linear.spring",
    "N/m",
    "spring",
    "k_ss (eq. 2): pulls a static rail back to the fixed point X₀ where it became static; with no spring and no damping a static rail is held where it is",
);
/// `linear.damping`.
pub const LINEAR_DAMPING: Key = coefficient("linear.damping", "N·s/m", "spring damping", "k_vs (eq. 2): damps the spring, while static");
/// `angular.viscous`.
pub const ANGULAR_VISCOUS: Key = coefficient(
    "angular.viscous",
    "N·m·s/rad",
    "viscous friction",
    "k_vd of the gimbals (eq. 6): velocity control of turning, while dynamic",
);
/// `angular.static_torque`.
pub const ANGULAR_STATIC_TORQUE: Key = coefficient(
    "angular.static_torque",
    "N·m",
    "static threshold torque",
    "T_s (§3.3): a gimbal is static while the driving torque is below it and the rate below `static_speed`; 0 = never static",
);
/// `angular.static_speed`.
pub const ANGULAR_STATIC_SPEED: Key = coefficient(
    "angular.static_speed",
    "rad/s",
    "static threshold rate",
    "ω_s (§3.3): below it (and below T_s) a gimbal stops; 0 = never static",
);
/// `angular.spring`.
pub const ANGULAR_SPRING: Key = coefficient(
    "angular.spring",
    "N·m/rad",
    "spring",
    "k_ss of the gimbals (eq. 5): turns a static gimbal back to the orientation θ₀ where it became static; with no spring and no damping a static gimbal is held where it is",
);
/// `angular.damping`.
pub const ANGULAR_DAMPING: Key =
    coefficient("angular.damping", "N·m·s/rad", "spring damping", "k_vs of the gimbals (eq. 5): damps the spring, while static");
/// `locks.linear`.
pub const LOCKS_LINEAR: Key = Key {
    path: "locks.linear",
    kind: Kind::Flags,
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "locked rails",
    meaning: "§2.1: a locked rail (right, up, back) never moves (exactly)",
    default_text: "",
};
/// `locks.angular`.
pub const LOCKS_ANGULAR: Key = Key {
    path: "locks.angular",
    kind: Kind::Flags,
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "locked gimbals",
    meaning: "§2.1: a locked gimbal (pitch, yaw, roll) never turns (exactly)",
    default_text: "",
};
/// `locks.horizon`.
pub const LOCKS_HORIZON: Key = Key {
    path: "locks.horizon",
    kind: Kind::Flag,
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "level horizon",
    meaning: "keep the horizon level: no roll relative to world up while yaw and pitch stay free; yaw turns about world up and the rails become level (x and z in the ground plane, y world up)",
    default_text: "",
};
/// `brake`.
pub const BRAKE: Key = Key {
    path: "brake",
    kind: Kind::Number,
    unit: "×",
    min: 1.0,
    max: 1e3,
    log: true,
    label: "brake factor",
    meaning: "§4: viscous friction is multiplied by this while the brake is held (at least mass × 1/s, so it also stops a frictionless camera)",
    default_text: "",
};
/// `field.enabled`.
pub const FIELD_ENABLED: Key = Key {
    path: "field.enabled",
    kind: Kind::Flag,
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "viscosity rises near objects",
    meaning: "§4: the viscosity field — friction rises near scene objects (acceleration control far away, velocity control close up)",
    default_text: "",
};
/// `field.near`.
pub const FIELD_NEAR: Key = Key {
    path: "field.near",
    kind: Kind::Number,
    unit: "m",
    min: 1e-6,
    max: 1e6,
    log: true,
    label: "near",
    meaning: "full extra friction at and inside this distance (a smoothstep in log distance out to `far`)",
    default_text: "",
};
/// `field.far`.
pub const FIELD_FAR: Key = Key {
    path: "field.far",
    kind: Kind::Number,
    unit: "m",
    min: 1e-6,
    max: 1e6,
    log: true,
    label: "far",
    meaning: "no extra friction at and beyond this distance; must exceed `near` (by at least 0.01 %)",
    default_text: "",
};
/// `field.linear`.
pub const FIELD_LINEAR: Key = Key {
    path: "field.linear",
    kind: Kind::Number,
    unit: "N·s/m",
    min: 0.0,
    max: MAX_COEFFICIENT,
    log: true,
    label: "extra linear friction at near",
    meaning: "extra viscous friction on every rail at `near`",
    default_text: "",
};
/// `field.angular`.
pub const FIELD_ANGULAR: Key = Key {
    path: "field.angular",
    kind: Kind::Number,
    unit: "N·m·s/rad",
    min: 0.0,
    max: MAX_COEFFICIENT,
    log: true,
    label: "extra angular friction at near",
    meaning: "extra viscous friction on every gimbal at `near`",
    default_text: "",
};

/// `floor`.
pub const FLOOR: Key = Key {
    path: "floor",
    kind: Kind::Flag,
    unit: "",
    min: 0.0,
    max: 0.0,
    log: false,
    label: "stay above the ground",
    meaning: "not in the paper: the camera's box cannot go below the scene's ground (its lowest point); its centre stays half its height above it, and a downward speed there stops (the sliding along it keeps its friction). On by default; `false`: the paper's dynamics as written",
    default_text: "",
};

/// Every key, in the order of the document and of the documented table.
pub const KEYS: [&Key; 24] = [
    &INTEGRATOR,
    &MASS,
    &SIZE,
    &INERTIA,
    &LINEAR_VISCOUS,
    &LINEAR_STATIC_FORCE,
    &LINEAR_STATIC_SPEED,
    &LINEAR_SPRING,
    &LINEAR_DAMPING,
    &ANGULAR_VISCOUS,
    &ANGULAR_STATIC_TORQUE,
    &ANGULAR_STATIC_SPEED,
    &ANGULAR_SPRING,
    &ANGULAR_DAMPING,
    &LOCKS_LINEAR,
    &LOCKS_ANGULAR,
    &LOCKS_HORIZON,
    &BRAKE,
    &FIELD_ENABLED,
    &FIELD_NEAR,
    &FIELD_FAR,
    &FIELD_LINEAR,
    &FIELD_ANGULAR,
    &FLOOR,
];

/// The key at `path`, if the document has one.
#[must_use]
pub fn key(path: &str) -> Option<&'static Key> {
    KEYS.iter().copied().find(|k| k.path == path)
}

/// A number as the docs and messages write it: plain from 0.01 to 9999, else as a power of ten
/// (`1e6`, `1e-6`) when it is one.
#[must_use]
pub fn short_number(x: f64) -> String {
    let exponent = x.abs().log10().round();
    if x != 0.0 && !(1e-2..1e4).contains(&x.abs()) && (10f64.powf(exponent) - x.abs()).abs() <= x.abs() * 1e-12 {
        format!("{}1e{exponent}", if x < 0.0 { "-" } else { "" })
    } else {
        format!("{x}")
    }
}

impl Key {
    /// The strings a choice allows; empty for other kinds.
    #[must_use]
    pub fn options(&self) -> &'static [&'static str] {
        if let Kind::Choice(options) = self.kind { options } else { &[] }
    }

    /// The last part of the path, e.g. `viscous` for `linear.viscous`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        self.path.rsplit('.').next().unwrap_or(self.path)
    }

    /// The allowed values in words, e.g. `0 – 1e6`, `booleans (x, y, z)`.
    #[must_use]
    pub fn range_text(&self) -> String {
        match self.kind {
            Kind::Number => format!("{} – {}", short_number(self.min), short_number(self.max)),
            Kind::Triple => format!("{} – {} each", short_number(self.min), short_number(self.max)),
            Kind::Flag => "boolean".into(),
            Kind::Flags => "booleans (x, y, z)".into(),
            Kind::Choice(options) => options.iter().map(|o| format!("`\"{o}\"`")).collect::<Vec<_>>().join(", "),
        }
    }

    /// Hover text for a control: the meaning, the unit and the allowed range.
    #[must_use]
    pub fn hover(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        match self.kind {
            Kind::Number | Kind::Triple => format!("{}\n`{}`: {}{unit}", self.meaning, self.path, self.range_text()),
            _ => format!("{}\n`{}`", self.meaning, self.path),
        }
    }
}
