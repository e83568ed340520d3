//! Reading a lesson document: every key checked, the first problem named by its place.

use physcam_dynamics::reader::{DocError, DocKind, unknown_key};

use super::*;

/// What is wrong with a lesson document: the place (`steps[2].views[0].preset`) and why (the one
/// error type of every document).
pub type LessonError = DocError;

fn fail(at: &str, why: impl std::fmt::Display) -> LessonError {
    DocError::new(DocKind::Lesson, at, why.to_string())
}

fn object<'a>(v: &'a Value, at: &str, keys: &[&str]) -> Result<&'a Map<String, Value>, LessonError> {
    let o = v.as_object().ok_or_else(|| fail(at, "must be an object"))?;
    if let Some(k) = unknown_key(o, keys) {
        return Err(fail(at, format!("unknown key `{k}` (allowed: {})", keys.join(", "))));
    }
    Ok(o)
}

fn text(o: &Map<String, Value>, key: &str, at: &str, required: bool) -> Result<String, LessonError> {
    match o.get(key) {
        Some(Value::String(s)) => Ok(s.clone()),
        None if !required => Ok(String::new()),
        None => Err(fail(at, format!("`{key}` is missing"))),
        Some(_) => Err(fail(&format!("{at}.{key}"), "must be a string")),
    }
}

fn triple(v: Option<&Value>, at: &str) -> Result<glam::DVec3, LessonError> {
    let Some(v) = v else { return Ok(glam::DVec3::ZERO) };
    let a = v.as_array().filter(|a| a.len() == 3).ok_or_else(|| fail(at, "must be three numbers [x, y, z]"))?;
    let mut out = [0.0; 3];
    for (i, x) in a.iter().enumerate() {
        let x = x.as_f64().filter(|x| x.is_finite()).ok_or_else(|| fail(at, "must be three finite numbers"))?;
        if x.abs() > physcam_dynamics::MAX_DRIVE {
            return Err(fail(at, format!("{x} is beyond the ±{:e} physcam applies", physcam_dynamics::MAX_DRIVE)));
        }
        out[i] = x;
    }
    Ok(glam::DVec3::from_array(out))
}

impl Lesson {
    /// Reads a lesson document.
    ///
    /// # Errors
    /// Not JSON, another version, an unknown key, a missing title, an unknown preset, invalid
    /// parameters, a bad input segment or take; the message names the place.
    pub fn from_json(text: &str) -> Result<Self, LessonError> {
        let v: Value = serde_json::from_str(text).map_err(|e| fail("", format!("not a JSON document ({e})")))?;
        Self::from_value(&v)
    }

    /// Reads a lesson document already parsed. See [`Lesson::from_json`].
    ///
    /// # Errors
    /// As [`Lesson::from_json`].
    pub fn from_value(v: &Value) -> Result<Self, LessonError> {
        let top = object(v, "", &["lesson", "title", "steps"])?;
        match top.get("lesson").and_then(Value::as_u64) {
            Some(LESSON_VERSION) => {}
            Some(n) if n > LESSON_VERSION => {
                return Err(fail(
                    "lesson",
                    format!("this lesson is version {n}, made by a newer physcam; this one reads version {LESSON_VERSION}"),
                ));
            }
            _ => {
                return Err(fail(
                    "lesson",
                    format!("missing or not {LESSON_VERSION}: a lesson document starts with \"lesson\": {LESSON_VERSION}"),
                ));
            }
        }
        let title = text(top, "title", "", false)?;
        let list = top.get("steps").and_then(Value::as_array).ok_or_else(|| fail("steps", "must be a list of steps"))?;
        if list.is_empty() {
            return Err(fail("steps", "a lesson needs at least one step"));
        }
        let steps = list.iter().enumerate().map(|(i, s)| step(s, &format!("steps[{i}]"))).collect::<Result<_, _>>()?;
        Ok(Self { title, steps })
    }

    /// The document.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let steps: Vec<Value> = self.steps.iter().map(Step::to_value).collect();
        json!({ "lesson": LESSON_VERSION, "title": self.title, "steps": steps })
    }

    /// The document as pretty JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).unwrap_or_default()
    }
}

fn step(v: &Value, at: &str) -> Result<Step, LessonError> {
    let o = object(v, at, &["title", "text", "views", "overview", "viewpoint", "input", "take", "highlight"])?;
    let title = text(o, "title", at, true)?;
    if title.trim().is_empty() {
        return Err(fail(&format!("{at}.title"), "must not be blank"));
    }
    let views = match o.get("views") {
        Some(list) => parse_views(list, &format!("{at}.views"))?,
        None => Vec::new(),
    };
    let overview = match o.get("overview") {
        None => Overview::Off,
        Some(v) => {
            serde_json::from_value(v.clone()).map_err(|_| fail(&format!("{at}.overview"), "must be \"off\", \"top-down\" or \"chase\""))?
        }
    };
    let viewpoint = match o.get("viewpoint") {
        None | Some(Value::Null) => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(_) => return Err(fail(&format!("{at}.viewpoint"), "must be a viewpoint's name")),
    };
    let input = match o.get("input") {
        None => None,
        Some(v) => {
            let list = v.as_array().ok_or_else(|| fail(&format!("{at}.input"), "must be a list of segments"))?;
            let mut segments = Vec::new();
            for (i, s) in list.iter().enumerate() {
                let sat = format!("{at}.input[{i}]");
                let so = object(s, &sat, &["for", "force", "torque", "brake"])?;
                let seconds = so
                    .get("for")
                    .and_then(Value::as_f64)
                    .filter(|t| t.is_finite() && *t > 0.0 && *t <= 600.0)
                    .ok_or_else(|| fail(&format!("{sat}.for"), "must be the seconds it lasts, more than 0 and at most 600"))?;
                let force = triple(so.get("force"), &format!("{sat}.force"))?;
                let torque = triple(so.get("torque"), &format!("{sat}.torque"))?;
                let brake = match so.get("brake") {
                    None => false,
                    Some(Value::Bool(b)) => *b,
                    Some(_) => return Err(fail(&format!("{sat}.brake"), "must be true or false")),
                };
                segments.push((seconds, Drive { brake, ..Drive::new(force, torque) }));
            }
            if segments.is_empty() {
                return Err(fail(&format!("{at}.input"), "needs at least one segment"));
            }
            Some(Script::from_segments(segments))
        }
    };
    let take = match o.get("take") {
        None => None,
        Some(t) => Some(Box::new(Take::from_value(t).map_err(|e| fail(&format!("{at}.take"), e))?)),
    };
    let highlight = match o.get("highlight") {
        None => Vec::new(),
        Some(v) => {
            let list = v.as_array().ok_or_else(|| fail(&format!("{at}.highlight"), "must be a list of parameter keys"))?;
            let mut keys = Vec::new();
            for k in list {
                let k = k.as_str().ok_or_else(|| fail(&format!("{at}.highlight"), "must be a list of parameter keys (strings)"))?;
                if schema::key(k).is_none() {
                    return Err(fail(&format!("{at}.highlight"), format!("“{k}” is not a parameter key")));
                }
                keys.push(k.to_owned());
            }
            keys
        }
    };
    Ok(Step { title, text: text(o, "text", at, false)?, views, overview, viewpoint, input, take, highlight })
}

/// A list of views as a lesson step (or `compare()`) gives them: each `{name, preset}` or
/// `{name, params}`, or — for `compare()` — just a preset's name or a parameter document (named
/// after its preset, or `camera N`).
///
/// # Errors
/// Not a list, more than [`MAX_CAMERAS`], an unknown preset, invalid parameters; with the place.
pub fn parse_views(list: &Value, at: &str) -> Result<Vec<LessonView>, LessonError> {
    let list = list.as_array().ok_or_else(|| fail(at, "must be a list of views"))?;
    if list.len() > MAX_CAMERAS {
        return Err(fail(at, format!("has {} views; a step shows 1 to {MAX_CAMERAS}", list.len())));
    }
    let preset_named = |p: &str, place: &str| {
        presets::preset(p).ok_or_else(|| {
            let names: Vec<&str> = physcam_dynamics::PRESETS.iter().map(|p| p.name).collect();
            fail(place, format!("there is no preset “{p}” (there are: {})", names.join(", ")))
        })
    };
    let mut views = Vec::new();
    for (i, w) in list.iter().enumerate() {
        let wat = format!("{at}[{i}]");
        // The shorthands: a preset's name, or a parameter document.
        if let Value::String(p) = w {
            let found = preset_named(p, &wat)?;
            views.push(LessonView { name: p.clone(), params: (found.build)(), preset: Some(p.clone()) });
            continue;
        }
        if w.get("version").is_some() {
            let params = Params::from_value(w).map_err(|e| fail(&wat, e))?;
            let preset = crate::camera::matching_preset(&params);
            let name = preset.map_or_else(|| format!("camera {}", i + 1), str::to_owned);
            views.push(LessonView { name, params, preset: preset.map(str::to_owned) });
            continue;
        }
        let wo = object(w, &wat, &["name", "preset", "params"])?;
        let name = text(wo, "name", &wat, true)?;
        if name.trim().is_empty() {
            return Err(fail(&format!("{wat}.name"), "must not be blank"));
        }
        let (params, preset) = match (wo.get("preset"), wo.get("params")) {
            (Some(_), Some(_)) => return Err(fail(&wat, "has both `preset` and `params`; give one")),
            (Some(Value::String(p)), None) => ((preset_named(p, &format!("{wat}.preset"))?.build)(), Some(p.clone())),
            (Some(_), None) => return Err(fail(&format!("{wat}.preset"), "must be a preset's name")),
            (None, Some(p)) => (Params::from_value(p).map_err(|e| fail(&format!("{wat}.params"), e))?, None),
            (None, None) => return Err(fail(&wat, "needs a `preset` or `params`")),
        };
        views.push(LessonView { name: name.trim().to_owned(), params, preset });
    }
    Ok(views)
}
