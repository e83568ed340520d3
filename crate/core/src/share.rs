//! Share links: the parameter document, input gains and scene URL in the URL fragment.
//!
//! `#p=<base64url of JSON>`, where the JSON is `{"v": 1, "params": {...}, "gains": {...}, "scene":
//! "url"}`. Only keys that differ from the defaults are written, so links stay short; reading fills
//! the rest with defaults, exactly as a parameter document does.

use std::fmt;

use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use physcam_dynamics::Params;
use physcam_input::Gains;
use serde_json::{Map, Value, json};

/// The fragment format this build reads and writes.
pub const FRAGMENT_VERSION: u64 = 1;

/// What a share link carries.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Shared {
    /// The camera's parameters.
    pub params: Params,
    /// The input gains.
    pub gains: Gains,
    /// The scene's URL, when it was loaded from one.
    pub scene: Option<String>,
}

/// Why a fragment could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShareError(pub String);

impl fmt::Display for ShareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ShareError {}

/// `value` without the keys whose values equal those in `default` (recursively for objects).
fn diff(value: &Value, default: &Value) -> Option<Value> {
    match (value, default) {
        (Value::Object(v), Value::Object(d)) => {
            let mut out = Map::new();
            for (k, x) in v {
                match d.get(k) {
                    Some(dx) => {
                        if let Some(changed) = diff(x, dx) {
                            out.insert(k.clone(), changed);
                        }
                    }
                    None => {
                        out.insert(k.clone(), x.clone());
                    }
                }
            }
            (!out.is_empty()).then_some(Value::Object(out))
        }
        _ => (value != default).then(|| value.clone()),
    }
}

fn gains_value(g: &Gains) -> Value {
    serde_json::to_value(g).unwrap_or(Value::Null)
}

impl Shared {
    /// The JSON carried by the fragment.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let mut params = diff(&self.params.to_value(), &Params::default().to_value()).unwrap_or_else(|| json!({}));
        params["version"] = json!(physcam_dynamics::document::VERSION);
        let mut v = json!({ "v": FRAGMENT_VERSION, "params": params });
        if let Some(g) = diff(&gains_value(&self.gains), &gains_value(&Gains::default())) {
            v["gains"] = g;
        }
        if let Some(scene) = &self.scene {
            v["scene"] = json!(scene);
        }
        v
    }

    /// The fragment, without the leading `#`: `p=…`.
    #[must_use]
    pub fn to_fragment(&self) -> String {
        format!("p={}", URL_SAFE_NO_PAD.encode(self.to_value().to_string()))
    }

    /// Reads a fragment (with or without the leading `#`). `Ok(None)` when it carries no `p=`.
    ///
    /// # Errors
    /// The data is not base64url, not JSON, from a newer version, or holds an invalid document.
    pub fn from_fragment(fragment: &str) -> Result<Option<Self>, ShareError> {
        let fragment = fragment.trim_start_matches('#');
        let Some(data) = fragment.split('&').find_map(|kv| kv.strip_prefix("p=")) else { return Ok(None) };
        let bytes = URL_SAFE_NO_PAD
            .decode(data.trim_end_matches('='))
            .map_err(|e| ShareError(format!("the link's parameters are damaged (not base64url: {e})")))?;
        let value: Value =
            serde_json::from_slice(&bytes).map_err(|e| ShareError(format!("the link's parameters are damaged (not JSON: {e})")))?;
        Self::from_value(&value).map(Some)
    }

    /// Reads the fragment's JSON.
    ///
    /// # Errors
    /// As [`Shared::from_fragment`].
    pub fn from_value(value: &Value) -> Result<Self, ShareError> {
        let obj = value.as_object().ok_or_else(|| ShareError("the link's parameters are not a JSON object".into()))?;
        if let Some(k) = obj.keys().find(|k| !["v", "params", "gains", "scene"].contains(&k.as_str())) {
            return Err(ShareError(format!("the link has an unknown key `{k}`")));
        }
        match obj.get("v").and_then(Value::as_u64) {
            Some(FRAGMENT_VERSION) => {}
            Some(n) if n > FRAGMENT_VERSION => {
                return Err(ShareError(format!(
                    "this link is version {n}, made by a newer physcam; this one reads version {FRAGMENT_VERSION}"
                )));
            }
            _ => return Err(ShareError(format!("the link has no valid version (`v`: {FRAGMENT_VERSION})"))),
        }
        let params = match obj.get("params") {
            None => Params::default(),
            Some(p) => Params::from_value(p).map_err(|e| ShareError(format!("the link's parameters are invalid: {e}")))?,
        };
        let gains: Gains = match obj.get("gains") {
            None => Gains::default(),
            Some(g) => serde_json::from_value(g.clone()).map_err(|e| ShareError(format!("the link's input gains are invalid: {e}")))?,
        };
        gains.check().map_err(|e| ShareError(format!("the link's input gains are invalid: {e}")))?;
        let scene = match obj.get("scene") {
            None | Some(Value::Null) => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(_) => return Err(ShareError("the link's scene must be a URL string".into())),
        };
        Ok(Self { params, gains, scene })
    }
}
