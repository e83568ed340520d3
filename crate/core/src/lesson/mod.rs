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
use serde_json::{Map, Value, json};

use crate::MAX_CAMERAS;
use crate::overview::Overview;

mod builtin;
mod document;

pub use self::builtin::builtin;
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
