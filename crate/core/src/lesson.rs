//! Lessons: a versioned JSON document of steps, each setting up the views (a parameter set per
//! camera), the overview, a viewpoint and the input that drives every view — a scripted input or
//! a take's drives — so a lecture runs with no input device at all.
//!
//! ```json
//! { "lesson": 1, "title": "…", "steps": [
//!   { "title": "Acceleration vs velocity control", "text": "…",
//!     "views": [ { "name": "acceleration", "preset": "acceleration-control" },
//!                { "name": "velocity", "params": { "version": 1, … } } ],
//!     "overview": "top-down", "viewpoint": "gallery doorway",
//!     "input": [ { "for": 1.5, "force": [0, 0, -0.5] }, { "for": 4 } ],
//!     "take": { "take": 1, … },
//!     "highlight": ["mass", "linear.viscous"] } ] }
//! ```

use physcam_dynamics::take::Take;
use physcam_dynamics::{Drive, Params, presets, schema};
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value, json};

use crate::MAX_CAMERAS;
use crate::views::Overview;

/// The lesson format this build reads and writes.
pub const LESSON_VERSION: u64 = 1;

/// One view of a step: a named camera with a preset's or its own parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct LessonView {
    /// Its label.
    pub name: String,
    /// Its parameters.
    pub params: Params,
    /// The preset they were given as, if any (the document keeps the name).
    pub preset: Option<String>,
}

/// A held input for some seconds: part of a scripted input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// How long, s.
    pub seconds: f64,
    /// What it pushes with (body frame).
    pub drive: Drive,
}

/// An input that plays by itself: segments one after another, then again from the start.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Script {
    /// The segments, in order.
    pub segments: Vec<Segment>,
}

impl Script {
    /// Its length, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(|s| s.seconds).sum()
    }

    /// The drive `t` seconds from its start (idle past the end).
    #[must_use]
    pub fn drive_at(&self, t: f64) -> Drive {
        let mut start = 0.0;
        for s in &self.segments {
            if t < start + s.seconds {
                return s.drive;
            }
            start += s.seconds;
        }
        Drive::IDLE
    }

    /// The drives of a take's first pass, each held as long as the take held it: the same input
    /// for cameras with other parameters.
    #[must_use]
    pub fn from_take(take: &Take) -> Self {
        let Some(layer) = take.layers.first() else { return Self::default() };
        let time_of = |step: u64| -> f64 { (0..step.min(take.steps.count())).map(|k| take.steps.dt(k)).sum() };
        let mut segments = Vec::new();
        let first = layer.drives.first().map_or(take.steps.count(), |d| d.step);
        if first > 0 {
            segments.push(Segment { seconds: time_of(first), drive: Drive::IDLE });
        }
        for (i, d) in layer.drives.iter().enumerate() {
            let end = layer.drives.get(i + 1).map_or(take.steps.count(), |n| n.step);
            segments.push(Segment { seconds: time_of(end) - time_of(d.step), drive: d.drive });
        }
        Self { segments }
    }
}

/// One step of a lesson.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Its title.
    pub title: String,
    /// A few sentences, in plain words.
    pub text: String,
    /// The views (1..=4); none: the views stay as they are.
    pub views: Vec<LessonView>,
    /// The overview shown.
    pub overview: Overview,
    /// The viewpoint the cameras start from, by name (none: where the scene starts them).
    pub viewpoint: Option<String>,
    /// The input that drives every view (none: the live input).
    pub input: Option<Script>,
    /// A take whose drives drive every view (its first pass), when there is no `input`.
    pub take: Option<Box<Take>>,
    /// Parameter keys the panel highlights (paths of the parameter schema).
    pub highlight: Vec<String>,
}

/// A lesson: a title and its steps.
#[derive(Clone, Debug, PartialEq)]
pub struct Lesson {
    /// Its title.
    pub title: String,
    /// Its steps, at least one.
    pub steps: Vec<Step>,
}

/// What is wrong with a lesson document: the place (`steps[2].views[0].preset`) and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LessonError(pub String);

impl std::fmt::Display for LessonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn fail(at: &str, why: impl std::fmt::Display) -> LessonError {
    LessonError(if at.is_empty() { why.to_string() } else { format!("{at}: {why}") })
}

fn object<'a>(v: &'a Value, at: &str, keys: &[&str]) -> Result<&'a Map<String, Value>, LessonError> {
    let o = v.as_object().ok_or_else(|| fail(at, "must be an object"))?;
    if let Some(k) = o.keys().find(|k| !keys.contains(&k.as_str())) {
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
                segments.push(Segment { seconds, drive: Drive { brake, ..Drive::new(force, torque) } });
            }
            if segments.is_empty() {
                return Err(fail(&format!("{at}.input"), "needs at least one segment"));
            }
            Some(Script { segments })
        }
    };
    let take = match o.get("take") {
        None => None,
        Some(t) => Some(Box::new(Take::from_json(&t.to_string()).map_err(|e| fail(&format!("{at}.take"), e))?)),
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

impl Step {
    /// The step's document.
    #[must_use]
    pub fn to_value(&self) -> Value {
        let mut v = json!({ "title": self.title, "text": self.text });
        if !self.views.is_empty() {
            v["views"] = json!(
                self.views
                    .iter()
                    .map(|w| match &w.preset {
                        Some(p) => json!({ "name": w.name, "preset": p }),
                        None => json!({ "name": w.name, "params": w.params.to_value() }),
                    })
                    .collect::<Vec<_>>()
            );
        }
        if self.overview != Overview::Off {
            v["overview"] = json!(self.overview);
        }
        if let Some(p) = &self.viewpoint {
            v["viewpoint"] = json!(p);
        }
        if let Some(s) = &self.input {
            v["input"] = json!(
                s.segments
                    .iter()
                    .map(|s| {
                        let mut o = json!({ "for": s.seconds });
                        if s.drive.wrench.force != glam::DVec3::ZERO {
                            o["force"] = json!(s.drive.wrench.force.to_array());
                        }
                        if s.drive.wrench.torque != glam::DVec3::ZERO {
                            o["torque"] = json!(s.drive.wrench.torque.to_array());
                        }
                        if s.drive.brake {
                            o["brake"] = json!(true);
                        }
                        o
                    })
                    .collect::<Vec<_>>()
            );
        }
        if let Some(t) = &self.take
            && let Ok(tv) = serde_json::from_str::<Value>(&t.to_json())
        {
            v["take"] = tv;
        }
        if !self.highlight.is_empty() {
            v["highlight"] = json!(self.highlight);
        }
        v
    }

    /// The input that drives every view: the script, else the take's drives.
    #[must_use]
    pub fn script(&self) -> Option<Script> {
        self.input.clone().or_else(|| self.take.as_deref().map(Script::from_take))
    }
}

/// Where a lesson stands, for the page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct PageLesson {
    /// The lesson's title.
    pub title: String,
    /// The step shown, from 0.
    pub step: usize,
    /// Number of steps.
    pub steps: usize,
    /// The step's title.
    pub step_title: String,
    /// Seconds into the step's input (it loops), if it has one.
    pub input_t: Option<f64>,
    /// The input's length, s.
    pub input_duration: Option<f64>,
    /// Highlighted parameter keys.
    pub highlight: Vec<String>,
}

fn view(name: &str, preset: fn() -> Params, preset_name: &str) -> LessonView {
    LessonView { name: name.to_owned(), params: preset(), preset: Some(preset_name.to_owned()) }
}

fn push(seconds: f64, force: [f64; 3]) -> Segment {
    Segment { seconds, drive: Drive::new(glam::DVec3::from_array(force), glam::DVec3::ZERO) }
}

fn twist(seconds: f64, force: [f64; 3], torque: [f64; 3]) -> Segment {
    Segment { seconds, drive: Drive::new(glam::DVec3::from_array(force), glam::DVec3::from_array(torque)) }
}

fn rest(seconds: f64) -> Segment {
    Segment { seconds, drive: Drive::IDLE }
}

#[allow(clippy::too_many_arguments)]
fn lesson_step(
    title: &str,
    text: &str,
    views: Vec<LessonView>,
    overview: Overview,
    viewpoint: &str,
    segments: Vec<Segment>,
    highlight: &[&str],
) -> Step {
    Step {
        title: title.to_owned(),
        text: text.to_owned(),
        views,
        overview,
        viewpoint: Some(viewpoint.to_owned()),
        input: Some(Script { segments }),
        take: None,
        highlight: highlight.iter().map(|s| (*s).to_owned()).collect(),
    }
}

/// The built-in lesson: the paper's metaphors, one step each, every step with its input (forces
/// in rig newtons, felt at the reference scene size), so it runs with no input device. The
/// forces are chosen from the presets' own thresholds, so "below" and "above" stay true if a
/// preset is retuned.
#[must_use]
pub fn builtin() -> Lesson {
    use presets as p;
    let hand = p::hand_held();
    let (below, above) = (hand.linear.static_threshold.z * 0.5, hand.linear.static_threshold.z * 2.0);
    let steps = vec![
        lesson_step(
            "Acceleration vs velocity control",
            "The same push moves both cameras. Without friction (left) the camera keeps its speed after the push ends: force sets acceleration. With viscous friction (right) it stops soon after: force sets speed. (§3.1–3.2)",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.6]), rest(3.0), push(0.8, [0.4, 0.0, 0.0]), rest(3.0)],
            &["mass", "linear.viscous"],
        ),
        lesson_step(
            "Static friction and position control",
            "A spring holds the position-control camera to where it rests: while pushed it moves a little, and when the push ends it springs back. The velocity-control camera moves on and stays where it stopped. (§3.3)",
            vec![
                view("position control", p::position_control, "position-control"),
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(2.0, [0.0, 0.0, -1.5]), rest(3.0), twist(1.5, [0.0, 0.0, 0.0], [0.0, 0.04, 0.0]), rest(3.0)],
            &["linear.static_force", "linear.spring", "linear.damping"],
        ),
        lesson_step(
            "Flying vehicle and walkthrough",
            "The flying vehicle moves only forward and back and turns to go elsewhere, like a plane. The walkthrough camera stays at eye height with a level horizon, like a person walking. (§3.4)",
            vec![view("flying vehicle", p::flying_vehicle, "flying-vehicle"), view("walkthrough", p::walkthrough, "walkthrough")],
            Overview::TopDown,
            "gallery doorway",
            vec![twist(3.0, [0.0, 0.0, -0.8], [0.01, 0.03, 0.0]), rest(3.0)],
            &["locks.linear", "locks.angular", "locks.horizon"],
        ),
        lesson_step(
            "Tripod, dolly and rail",
            "Locks make the mounts of film cameras: the tripod only turns, the dolly rolls on the ground and turns, the rail only slides along one line. The same push and twist drive all three. (§2)",
            vec![view("tripod", p::tripod, "tripod"), view("dolly", p::dolly, "dolly"), view("rail", p::rail, "rail")],
            Overview::TopDown,
            "colonnade",
            vec![twist(3.0, [0.6, 0.0, -1.2], [0.0, 0.03, 0.0]), rest(3.0)],
            &["locks.linear", "locks.angular"],
        ),
        lesson_step(
            "Hand-held",
            "Static friction and a soft spring: a small push (first) stays below the threshold, so the camera wobbles and returns, like a steady hand. A large push (second) breaks away and moves it. (§3.3)",
            vec![view("hand-held", p::hand_held, "hand-held"), view("velocity control", p::velocity_control, "velocity-control")],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.5, [below, 0.0, 0.0]), rest(2.5), push(0.8, [above, 0.0, 0.0]), rest(2.5)],
            &["linear.static_force", "linear.static_speed", "linear.spring"],
        ),
        lesson_step(
            "The blend",
            "One slider moves between two presets (§4: a continuously variable set of behaviours). Here: acceleration control, the middle of the blend, and velocity control, under one push. The middle coasts a few seconds.",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                LessonView {
                    name: "halfway".into(),
                    params: {
                        let (a, b) = (p::acceleration_control(), p::velocity_control());
                        physcam_dynamics::blend(&a, &b, physcam_dynamics::felt_fraction(&a, &b, 0.5))
                    },
                    preset: None,
                },
                view("velocity control", p::velocity_control, "velocity-control"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.6]), rest(5.0)],
            &["linear.viscous"],
        ),
        lesson_step(
            "The brake",
            "Holding the brake multiplies the friction: the coasting camera stops where the brake goes on (after the push, two seconds in). (§4)",
            vec![
                view("acceleration control", p::acceleration_control, "acceleration-control"),
                view("flying vehicle", p::flying_vehicle, "flying-vehicle"),
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(1.0, [0.0, 0.0, -0.6]), rest(1.0), Segment { seconds: 2.0, drive: Drive { brake: true, ..Drive::IDLE } }, rest(2.0)],
            &["brake"],
        ),
        lesson_step(
            "The viscosity field",
            "Near the scene's surfaces extra friction slows the camera (right), so it can fly fast in open space and still stop before it hits the wall. Without the field (left) it keeps its speed. (§4)",
            vec![
                view("velocity control", p::velocity_control, "velocity-control"),
                LessonView {
                    name: "with the field".into(),
                    params: physcam_dynamics::Params {
                        field: physcam_dynamics::ViscosityField { enabled: true, ..Default::default() },
                        ..p::velocity_control()
                    },
                    preset: None,
                },
            ],
            Overview::TopDown,
            "gallery doorway",
            vec![push(4.0, [0.0, 0.0, -2.0]), rest(3.0)],
            &["field.enabled", "field.near", "field.far", "field.linear"],
        ),
    ];
    Lesson { title: "The physical camera (Turner et al. 1991)".into(), steps }
}
