//! The parameter document: versioned JSON used by presets, saved sets, share URLs and camsim.
//!
//! ```json
//! { "version": 1, "integrator": "stable",
//!   "mass": 1, "size": [0.3, 0.2, 0.4], "inertia": [0.017, 0.021, 0.011],
//!   "linear":  { "viscous": [4,4,4], "static_force": [0,0,0], "static_speed": [0,0,0],
//!                "spring": [0,0,0], "damping": [0,0,0] },
//!   "angular": { "viscous": [0.1,0.1,0.1], "static_torque": [0,0,0], "static_speed": [0,0,0],
//!                "spring": [0,0,0], "damping": [0,0,0] },
//!   "locks": { "linear": [false,false,false], "angular": [false,false,false], "horizon": false },
//!   "brake": 10,
//!   "field": { "enabled": false, "near": 0.5, "far": 5, "linear": 20, "angular": 0.2 } }
//! ```
//! Every key but `version` is optional and takes its default ([`Params::default`]). An unknown
//! key, a wrong type or a value out of range is an error that names the key and the allowed range.

use glam::DVec3;
use serde_json::{Map, Value, json};

use crate::params::{AxisFriction, Integrator, Locks, Params, ViscosityField};
use crate::reader::{DocError, DocKind, child, value_kind as kind};
use crate::schema::{self, Key};

/// The document version this build reads and writes.
pub const VERSION: u64 = 1;

/// Why a parameter document was refused: where and why (the one error type of every document).
pub type DocumentError = DocError;

fn err(path: &str, message: impl Into<String>) -> DocumentError {
    DocError::new(DocKind::Parameters, path, message)
}

/// A JSON object being read, which checks that every key it holds was asked for.
struct Obj<'a> {
    path: String,
    map: &'a Map<String, Value>,
    known: &'static [&'static str],
}

impl<'a> Obj<'a> {
    fn new(path: String, v: &'a Value, known: &'static [&'static str]) -> Result<Self, DocumentError> {
        let map = v.as_object().ok_or_else(|| err(&path, format!("expected an object, got {}", kind(v))))?;
        if let Some(k) = map.keys().find(|k| !known.contains(&k.as_str())) {
            let place = if path.is_empty() { "the document".to_owned() } else { format!("`{path}`") };
            // A key that is not a plain name is quoted: escaped and shortened.
            let plain = k.len() <= crate::quote::QUOTED_CHARS && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            let shown = if plain { k.clone() } else { crate::quote::quote(k) };
            return Err(err(&child(&path, &shown), format!("unknown key in {place}; known keys: {}", known.join(", "))));
        }
        Ok(Self { path, map, known })
    }

    fn get(&self, key: &str) -> Option<(String, &'a Value)> {
        debug_assert!(self.known.contains(&key));
        self.map.get(key).map(|v| (child(&self.path, key), v))
    }

    fn number(&self, key: &Key, default: f64) -> Result<f64, DocumentError> {
        match self.get(key.name()) {
            None => Ok(default),
            Some((path, v)) => number(&path, v, key.min, key.max),
        }
    }

    fn vec3(&self, key: &Key, default: DVec3) -> Result<DVec3, DocumentError> {
        match self.get(key.name()) {
            None => Ok(default),
            Some((path, v)) => vec3(&path, v, key.min, key.max),
        }
    }

    fn boolean(&self, key: &str, default: bool) -> Result<bool, DocumentError> {
        match self.get(key) {
            None => Ok(default),
            Some((path, v)) => v.as_bool().ok_or_else(|| err(&path, format!("expected true or false, got {}", kind(v)))),
        }
    }

    fn bools(&self, key: &str, default: [bool; 3]) -> Result<[bool; 3], DocumentError> {
        let Some((path, v)) = self.get(key) else { return Ok(default) };
        let items = triple(&path, v)?;
        let mut out = [false; 3];
        for (i, item) in items.iter().enumerate() {
            out[i] = item.as_bool().ok_or_else(|| err(&format!("{path}[{i}]"), format!("expected true or false, got {}", kind(item))))?;
        }
        Ok(out)
    }
}

fn number(path: &str, v: &Value, min: f64, max: f64) -> Result<f64, DocumentError> {
    crate::reader::number(DocKind::Parameters, v, path, min, max)
}

fn triple<'a>(path: &str, v: &'a Value) -> Result<&'a [Value], DocumentError> {
    let items = v.as_array().ok_or_else(|| err(path, format!("expected an array of 3 values [x, y, z], got {}", kind(v))))?;
    if items.len() != 3 {
        return Err(err(path, format!("expected 3 values [x, y, z], got {}", items.len())));
    }
    Ok(items)
}

fn vec3(path: &str, v: &Value, min: f64, max: f64) -> Result<DVec3, DocumentError> {
    let items = triple(path, v)?;
    let mut out = DVec3::ZERO;
    for (i, item) in items.iter().enumerate() {
        out[i] = number(&format!("{path}[{i}]"), item, min, max)?;
    }
    Ok(out)
}

/// The five keys of the rails (`linear`) or the gimbals (`angular`): viscous, threshold, speed,
/// spring, damping.
type FrictionKeys = [&'static Key; 5];
const LINEAR_KEYS: FrictionKeys =
    [&schema::LINEAR_VISCOUS, &schema::LINEAR_STATIC_FORCE, &schema::LINEAR_STATIC_SPEED, &schema::LINEAR_SPRING, &schema::LINEAR_DAMPING];
const ANGULAR_KEYS: FrictionKeys = [
    &schema::ANGULAR_VISCOUS,
    &schema::ANGULAR_STATIC_TORQUE,
    &schema::ANGULAR_STATIC_SPEED,
    &schema::ANGULAR_SPRING,
    &schema::ANGULAR_DAMPING,
];

fn friction(parent: &Obj<'_>, key: &str, keys: FrictionKeys, default: &AxisFriction) -> Result<AxisFriction, DocumentError> {
    let Some((path, v)) = parent.get(key) else { return Ok(*default) };
    let known: &'static [&'static str] = if keys[1].name() == "static_force" {
        &["viscous", "static_force", "static_speed", "spring", "damping"]
    } else {
        &["viscous", "static_torque", "static_speed", "spring", "damping"]
    };
    let o = Obj::new(path, v, known)?;
    Ok(AxisFriction {
        viscous: o.vec3(keys[0], default.viscous)?,
        static_threshold: o.vec3(keys[1], default.static_threshold)?,
        static_speed: o.vec3(keys[2], default.static_speed)?,
        spring: o.vec3(keys[3], default.spring)?,
        damping: o.vec3(keys[4], default.damping)?,
    })
}

impl Params {
    /// Reads a parameter document. Missing keys take the defaults of [`Params::default`].
    ///
    /// # Errors
    /// Malformed JSON, a missing or unsupported `version`, an unknown key, a wrong type or a value
    /// out of range; the error names the key and what is allowed.
    pub fn from_json(text: &str) -> Result<Self, DocumentError> {
        let value: Value = serde_json::from_str(text).map_err(|e| err("", format!("not a valid JSON document: {e}")))?;
        Self::from_value(&value)
    }

    /// Reads a parameter document already parsed as JSON. See [`Params::from_json`].
    ///
    /// # Errors
    /// As [`Params::from_json`].
    pub fn from_value(value: &Value) -> Result<Self, DocumentError> {
        let top = Obj::new(
            String::new(),
            value,
            &["version", "integrator", "mass", "size", "inertia", "linear", "angular", "locks", "brake", "field", "floor"],
        )?;
        match top.get("version") {
            None => return Err(err("version", format!("missing; a parameter document starts with \"version\": {VERSION}"))),
            Some((path, v)) => match v.as_u64() {
                Some(VERSION) => {}
                Some(n) if n > VERSION => {
                    return Err(err(
                        &path,
                        format!("this document is version {n}, from a newer physcam; this one reads version {VERSION}"),
                    ));
                }
                _ => return Err(err(&path, format!("must be {VERSION}, got {}", crate::quote::quote(&v.to_string())))),
            },
        }
        let d = Params::default();
        let integrator = match top.get("integrator") {
            None => d.integrator,
            Some((path, v)) => match v.as_str() {
                Some("stable") => Integrator::Stable,
                Some("paper") => Integrator::Paper,
                _ => {
                    let options = schema::INTEGRATOR.options().iter().map(|o| format!("\"{o}\"")).collect::<Vec<_>>().join(" or ");
                    return Err(err(&path, format!("must be {options}, got {}", crate::quote::quote(&v.to_string()))));
                }
            },
        };
        let mass = top.number(&schema::MASS, d.mass)?;
        let size = top.vec3(&schema::SIZE, d.size)?;
        let inertia = match top.get("inertia") {
            None => None,
            Some((path, v)) => Some(vec3(&path, v, schema::INERTIA.min, schema::INERTIA.max)?),
        };
        let linear = friction(&top, "linear", LINEAR_KEYS, &d.linear)?;
        let angular = friction(&top, "angular", ANGULAR_KEYS, &d.angular)?;
        let locks = match top.get("locks") {
            None => d.locks,
            Some((path, v)) => {
                let o = Obj::new(path, v, &["linear", "angular", "horizon"])?;
                Locks {
                    linear: o.bools("linear", d.locks.linear)?,
                    angular: o.bools("angular", d.locks.angular)?,
                    horizon: o.boolean("horizon", d.locks.horizon)?,
                }
            }
        };
        let brake = top.number(&schema::BRAKE, d.brake)?;
        let field = match top.get("field") {
            None => d.field,
            Some((path, v)) => {
                let o = Obj::new(path.clone(), v, &["enabled", "near", "far", "linear", "angular"])?;
                let df = ViscosityField::default();
                let field = ViscosityField {
                    enabled: o.boolean("enabled", df.enabled)?,
                    near: o.number(&schema::FIELD_NEAR, df.near)?,
                    far: o.number(&schema::FIELD_FAR, df.far)?,
                    linear: o.number(&schema::FIELD_LINEAR, df.linear)?,
                    angular: o.number(&schema::FIELD_ANGULAR, df.angular)?,
                };
                if !field.is_ordered() {
                    return Err(err(
                        &child(&path, "far"),
                        format!("must be greater than near ({}) by at least 0.01 %, got {}", field.near, field.far),
                    ));
                }
                field
            }
        };
        let floor = top.boolean("floor", d.floor)?;
        Ok(Params { integrator, mass, size, inertia, linear, angular, locks, brake, field, floor })
    }

    /// The full document (every key written) as a JSON value.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let v = |x: DVec3| json!([x.x, x.y, x.z]);
        let fr = |f: &AxisFriction, threshold: &str| {
            let mut m = Map::new();
            m.insert("viscous".into(), v(f.viscous));
            m.insert(threshold.into(), v(f.static_threshold));
            m.insert("static_speed".into(), v(f.static_speed));
            m.insert("spring".into(), v(f.spring));
            m.insert("damping".into(), v(f.damping));
            Value::Object(m)
        };
        let mut doc = json!({
            "version": VERSION,
            "integrator": self.integrator.name(),
            "mass": self.mass,
            "size": v(self.size),
            "linear": fr(&self.linear, "static_force"),
            "angular": fr(&self.angular, "static_torque"),
            "locks": { "linear": self.locks.linear, "angular": self.locks.angular, "horizon": self.locks.horizon },
            "brake": self.brake,
            "field": { "enabled": self.field.enabled, "near": self.field.near, "far": self.field.far,
                       "linear": self.field.linear, "angular": self.field.angular },
            "floor": self.floor,
        });
        if let (Some(i), Some(map)) = (self.inertia, doc.as_object_mut()) {
            map.insert("inertia".into(), v(i));
        }
        doc
    }

    /// The full document as pretty-printed JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).unwrap_or_default()
    }
}

/// The parameter table of docs/parameters.md (markdown), from [`schema::KEYS`] and the default document: key,
/// unit, range, default, meaning. `tests/document.rs` fails when that copy differs.
#[must_use]
pub fn parameter_table() -> String {
    let defaults = Params::default().to_value();
    let mut out = String::from("| key | unit | range | default | meaning |\n|---|---|---|---|---|\n");
    for key in schema::KEYS {
        let default = key.path.split('.').try_fold(&defaults, |v, k| v.get(k)).map_or_else(
            || key.default_text.to_owned(),
            |v| match v {
                Value::Array(items) if items.windows(2).all(|w| w[0] == w[1]) && !items.is_empty() => format!("{} each", cell(&items[0])),
                Value::Array(items) => items.iter().map(cell).collect::<Vec<_>>().join(", "),
                other => cell(other),
            },
        );
        out.push_str(&format!("| `{}` | {} | {} | {} | {} |\n", key.path, key.unit, key.range_text(), default, key.meaning));
    }
    out
}

fn cell(v: &Value) -> String {
    match v {
        Value::Number(n) => n.as_f64().map_or_else(|| n.to_string(), schema::short_number),
        Value::String(s) => format!("`\"{s}\"`"),
        other => other.to_string(),
    }
}
