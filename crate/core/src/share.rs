//! Share links: the parameter document, input gains and scene URL in the URL fragment.
//!
//! `#p=<base64url of JSON>`, where the JSON is `{"v": 1, "params": {...}, "gains": {...}, "scene":
//! "url"}` for one camera, and `{"v": 2, "views": [{"name": ..., "params": {...}}, ...],
//! "selected": i, "overview": "top-down", "viewpoint": {...}, "gains", "scene"}` for a comparison
//! (or a link that carries a viewpoint). Only keys that differ from the defaults are written, so
//! links stay short; reading fills the rest with defaults, exactly as a parameter document does.
//! Version 1 links are still read.

use std::fmt;

use base64::Engine as _;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use physcam_dynamics::Params;
use physcam_input::Gains;
use serde_json::{Map, Value, json};

use crate::MAX_CAMERAS;
use crate::overview::Overview;
use crate::viewpoint::Viewpoint;

/// The newest fragment format this build reads and writes (it also reads version 1).
pub const FRAGMENT_VERSION: u64 = 2;

/// One view of a shared comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedView {
    /// Its label.
    pub name: String,
    /// Its camera's parameters.
    pub params: Params,
}

/// What a share link carries.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Shared {
    /// The (selected) camera's parameters.
    pub params: Params,
    /// The input gains.
    pub gains: Gains,
    /// The scene's URL, when it was loaded from one.
    pub scene: Option<String>,
    /// Every view of a comparison (2–4); empty for one camera.
    pub views: Vec<SharedView>,
    /// Which of `views` the panel edits.
    pub selected: usize,
    /// The overview shown.
    pub overview: Overview,
    /// Where the cameras start.
    pub viewpoint: Option<Viewpoint>,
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
    /// The JSON carried by the fragment: version 1 for one camera and nothing else to say,
    /// version 2 otherwise.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let short = |p: &Params| {
            let mut params = diff(&p.to_value(), &Params::default().to_value()).unwrap_or_else(|| json!({}));
            params["version"] = json!(physcam_dynamics::document::VERSION);
            params
        };
        let mut v = if self.views.len() <= 1 && self.overview == Overview::Off && self.viewpoint.is_none() {
            json!({ "v": 1, "params": short(&self.params) })
        } else {
            let views: Vec<Value> = if self.views.is_empty() {
                vec![json!({ "name": "camera 1", "params": short(&self.params) })]
            } else {
                self.views.iter().map(|w| json!({ "name": w.name, "params": short(&w.params) })).collect()
            };
            let mut v = json!({ "v": FRAGMENT_VERSION, "views": views });
            if self.selected > 0 {
                v["selected"] = json!(self.selected);
            }
            if self.overview != Overview::Off {
                v["overview"] = json!(self.overview);
            }
            if let Some(p) = &self.viewpoint {
                v["viewpoint"] = json!(p);
            }
            v
        };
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
        let version = obj.get("v").and_then(Value::as_u64);
        let allowed: &[&str] = if version == Some(2) {
            &["v", "views", "selected", "overview", "viewpoint", "gains", "scene"]
        } else {
            &["v", "params", "gains", "scene"]
        };
        if let Some(k) = obj.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(ShareError(format!("the link has an unknown key `{k}`")));
        }
        match version {
            Some(1 | 2) => {}
            Some(n) if n > FRAGMENT_VERSION => {
                return Err(ShareError(format!(
                    "this link is version {n}, made by a newer physcam; this one reads version {FRAGMENT_VERSION}"
                )));
            }
            _ => return Err(ShareError(format!("the link has no valid version (`v`: {FRAGMENT_VERSION})"))),
        }
        let read_params = |p: Option<&Value>, what: &str| match p {
            None => Ok(Params::default()),
            Some(p) => Params::from_value(p).map_err(|e| ShareError(format!("{what} parameters are invalid: {e}"))),
        };
        let mut views = Vec::new();
        let mut selected = 0;
        let mut overview = Overview::Off;
        let mut viewpoint = None;
        let params = if version == Some(2) {
            let list = obj
                .get("views")
                .and_then(Value::as_array)
                .ok_or_else(|| ShareError("the link's `views` must be a list of views".into()))?;
            if list.is_empty() || list.len() > MAX_CAMERAS {
                return Err(ShareError(format!("the link has {} views; a comparison has 1 to {MAX_CAMERAS}", list.len())));
            }
            for (i, w) in list.iter().enumerate() {
                let o = w.as_object().ok_or_else(|| ShareError(format!("the link's view {} is not an object", i + 1)))?;
                if let Some(k) = o.keys().find(|k| !["name", "params"].contains(&k.as_str())) {
                    return Err(ShareError(format!("the link's view {} has an unknown key `{k}`", i + 1)));
                }
                let name = match o.get("name") {
                    Some(Value::String(s)) if !s.trim().is_empty() => s.trim().to_owned(),
                    None => format!("camera {}", i + 1),
                    _ => return Err(ShareError(format!("the link's view {} needs a name (a string)", i + 1))),
                };
                views.push(SharedView { params: read_params(o.get("params"), &format!("the link's view {}'s", i + 1))?, name });
            }
            selected = match obj.get("selected") {
                None => 0,
                Some(v) => v
                    .as_u64()
                    .map(|n| n as usize)
                    .filter(|n| *n < views.len())
                    .ok_or_else(|| ShareError(format!("the link's `selected` must be a view's index, 0 to {}", views.len() - 1)))?,
            };
            if let Some(o) = obj.get("overview") {
                overview = serde_json::from_value(o.clone())
                    .map_err(|_| ShareError("the link's `overview` must be \"off\", \"top-down\" or \"chase\"".into()))?;
            }
            if let Some(p) = obj.get("viewpoint") {
                let p: Viewpoint =
                    serde_json::from_value(p.clone()).map_err(|e| ShareError(format!("the link's viewpoint is not a viewpoint: {e}")))?;
                p.check().map_err(|e| ShareError(format!("the link's viewpoint is invalid: {e}")))?;
                viewpoint = Some(p);
            }
            let params = views[selected].params.clone();
            if views.len() == 1 {
                views.clear();
            }
            params
        } else {
            read_params(obj.get("params"), "the link's")?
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
        Ok(Self { params, gains, scene, views, selected, overview, viewpoint })
    }
}

/// `text` made safe inside a URL fragment's `key=value` (RFC 3986 unreserved characters, `/` and
/// `:` kept; everything else percent-encoded), as `decodeURIComponent` reads it back.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}
