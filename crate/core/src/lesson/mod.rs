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
use physcam_dynamics::timeline::DriveTimeline;
use physcam_dynamics::{Drive, Params, presets, schema};
use serde_json::{Map, Value, json};

use crate::MAX_CAMERAS;
use crate::overview::Overview;

mod builtin;
mod document;

pub use self::builtin::{DEFAULT_SCENE_SCALE, builtin};
pub use self::document::{LessonError, parse_views};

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

/// An input that plays by itself, then again from the start: drives over its seconds (the
/// document writes them as segments, each `for` some seconds).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Script {
    /// The drives, by the second they start.
    pub drives: DriveTimeline<f64>,
    /// Its length, s: idle from the last change's end to here, then it starts over.
    pub duration: f64,
}

impl Script {
    /// Segments one after another: `(seconds, drive)`, each held that long.
    #[must_use]
    pub fn from_segments(segments: impl IntoIterator<Item = (f64, Drive)>) -> Self {
        let mut script = Self::default();
        for (seconds, drive) in segments {
            script.drives.push(script.duration, drive);
            script.duration += seconds;
        }
        script
    }

    /// The segments again: `(seconds, drive)` for each change, held until the next (or the end).
    #[must_use]
    pub fn segments(&self) -> Vec<(f64, Drive)> {
        let changes = &self.drives.changes;
        changes.iter().enumerate().map(|(i, c)| (changes.get(i + 1).map_or(self.duration, |n| n.at) - c.at, c.drive)).collect()
    }

    /// Its length, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The drive `t` seconds from its start (idle past the end).
    #[must_use]
    pub fn drive_at(&self, t: f64) -> Drive {
        if t < self.duration { self.drives.drive_at(t) } else { Drive::IDLE }
    }

    /// The drives of a take's first pass, each held as long as the take held it: the same input
    /// for cameras with other parameters.
    #[must_use]
    pub fn from_take(take: &Take) -> Self {
        let Some(layer) = take.layers.first() else { return Self::default() };
        let time_of = |step: u64| -> f64 { (0..step.min(take.steps.count())).map(|k| take.steps.dt(k)).sum() };
        let mut drives = DriveTimeline::new();
        for d in &layer.drives {
            drives.push(time_of(d.at), d.drive);
        }
        Self { drives, duration: time_of(take.steps.count()) }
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
                s.segments()
                    .into_iter()
                    .map(|(seconds, drive)| {
                        let mut o = json!({ "for": seconds });
                        if drive.wrench.force != glam::DVec3::ZERO {
                            o["force"] = json!(drive.wrench.force.to_array());
                        }
                        if drive.wrench.torque != glam::DVec3::ZERO {
                            o["torque"] = json!(drive.wrench.torque.to_array());
                        }
                        if drive.brake {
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
