//! The classroom sub-state: the lesson open and its step, the lesson being built, the scripted
//! input driving every camera, and the parameters the panel highlights.

use glam::{DQuat, DVec3};

use crate::camera::CameraId;
use crate::lesson::{Lesson, Script};

/// A scripted input playing: where it is, and where each camera started (it starts over there).
#[derive(Clone, Debug)]
pub(crate) struct ScriptRun {
    pub script: Script,
    pub t: f64,
    pub starts: Vec<(CameraId, DVec3, DQuat)>,
}

/// What a lesson replaces, kept to put back when it closes: each camera's name, parameters,
/// pose and input routing, the selection and the overview.
#[derive(Clone, Debug)]
pub(crate) struct Setup {
    pub cameras: Vec<(String, physcam_dynamics::Params, DVec3, DQuat, bool)>,
    pub selected: usize,
    pub overview: crate::overview::Overview,
}

/// The classroom of a session.
pub struct Classroom {
    /// The lesson open and the step shown.
    pub(crate) lesson: Option<(Lesson, usize)>,
    /// The steps added with "add the current setup as a step".
    authoring: Lesson,
    /// A scripted input driving every camera instead of the live input.
    pub(crate) script: Option<ScriptRun>,
    /// Parameter keys the panel highlights (the lesson step's).
    pub highlight: Vec<String>,
    /// Where the open lesson came from (a URL, or `builtin`), for share links.
    source: Option<String>,
    /// The setup from before the lesson opened.
    pub(crate) before: Option<Setup>,
}

impl Default for Classroom {
    fn default() -> Self {
        Self {
            lesson: None,
            authoring: Lesson { title: "my lesson".into(), steps: Vec::new() },
            script: None,
            highlight: Vec::new(),
            source: None,
            before: None,
        }
    }
}

impl Classroom {
    /// The lesson open, and the step shown.
    #[must_use]
    pub fn lesson(&self) -> Option<(&Lesson, usize)> {
        self.lesson.as_ref().map(|(l, i)| (l, *i))
    }

    /// Says where the open lesson came from (a URL, or `builtin`): share links then open it at
    /// the step shown.
    pub fn set_source(&mut self, source: Option<String>) {
        self.source = source;
    }

    /// Where the open lesson came from.
    #[must_use]
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }

    /// The lesson being built.
    #[must_use]
    pub fn authoring(&self) -> &Lesson {
        &self.authoring
    }

    pub(crate) fn authoring_mut(&mut self) -> &mut Lesson {
        &mut self.authoring
    }

    /// Starts the lesson being built over.
    pub fn clear_authoring(&mut self) {
        self.authoring.steps.clear();
    }

    /// Whether a scripted input drives the cameras, and how far into it (s) and how long it is.
    #[must_use]
    pub fn script_time(&self) -> Option<(f64, f64)> {
        self.script.as_ref().map(|r| (r.t, r.script.duration()))
    }

    /// The scripted input, if one plays.
    #[must_use]
    pub fn script(&self) -> Option<&Script> {
        self.script.as_ref().map(|r| &r.script)
    }

    /// Stops the scripted input (Esc): the live input drives again.
    pub fn stop_script(&mut self) {
        self.script = None;
    }

    /// Closes the lesson: the scripted input stops; the setup from before it opened, if any, is
    /// handed back to be put back.
    pub(crate) fn close(&mut self) -> Option<Setup> {
        self.lesson = None;
        self.source = None;
        self.script = None;
        self.highlight.clear();
        self.before.take()
    }
}
