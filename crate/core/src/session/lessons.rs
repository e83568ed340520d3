//! The session's operations on lessons, which cross concerns: a step sets up the cameras, the
//! overview, the viewpoint and a scripted input; the scripted input drives every camera.

use physcam_dynamics::Drive;

use super::Session;
use super::cameras::Routing;
use super::classroom::ScriptRun;
use crate::lesson::{Lesson, LessonView, Script, Step};
use crate::messages::Level;
use crate::page::PageLesson;

impl Session {
    /// The scripted input's drive for this frame, advancing it; at its end it starts over, with
    /// every camera back where it started.
    pub(crate) fn script_drive(&mut self, frame_dt: f64) -> Option<Drive> {
        let run = self.classroom.script.as_mut()?;
        if run.t >= run.script.duration() {
            run.t = 0.0;
            let starts = run.starts.clone();
            for (id, p, q) in starts {
                if let Some(c) = self.cameras.get_mut(id) {
                    c.rig.place(p, q);
                    c.trail.clear();
                }
            }
        }
        let run = self.classroom.script.as_mut()?;
        let drive = run.script.drive_at(run.t);
        // The cameras step at most `MAX_FRAME` of a long frame (a stall, a hidden tab): the script
        // goes as far, or a stall would skip its pushes while the cameras stood.
        if frame_dt.is_finite() && frame_dt > 0.0 {
            run.t += frame_dt.min(physcam_dynamics::MAX_FRAME);
        }
        Some(drive)
    }

    /// Starts `script` driving every camera from where each is now (it loops from there).
    pub fn play_script(&mut self, script: Script) {
        self.stop_playback();
        let starts = self
            .cameras
            .all()
            .iter()
            .map(|c| {
                let w = c.rig.state_world();
                (c.id, w.position, w.orientation)
            })
            .collect();
        self.cameras.route(Routing::All);
        self.classroom.script = Some(ScriptRun { script, t: 0.0, starts });
    }

    /// Opens a lesson document at its first step. A bad document changes nothing.
    ///
    /// # Errors
    /// The document's first problem, with its place.
    pub fn open_lesson(&mut self, text: &str) -> Result<(), String> {
        let lesson = Lesson::from_json(text).map_err(|e| format!("This lesson cannot be opened: {e}."))?;
        self.start_lesson(lesson);
        Ok(())
    }

    /// Shows `lesson` from its first step. The setup it replaces is kept (the first lesson's, when
    /// one opens over another) and comes back when the lesson closes.
    pub fn start_lesson(&mut self, lesson: Lesson) {
        if self.classroom.before.is_none() {
            self.classroom.before = Some(self.setup());
        }
        self.classroom.lesson = Some((lesson, 0));
        self.classroom.set_source(None);
        self.apply_step(0);
    }

    /// Closes the lesson: the scripted input stops, and the cameras (names, parameters, poses,
    /// routing), the selection and the overview from before it opened come back.
    pub fn close_lesson(&mut self) {
        let Some(before) = self.classroom.close() else { return };
        self.stop_playback();
        let views = before.cameras.iter().map(|(name, params, ..)| (name.clone(), params.clone())).collect();
        if self.compare(views).is_ok() {
            for (c, (_, _, position, orientation, live)) in self.cameras.all_mut().iter_mut().zip(&before.cameras) {
                c.rig.place(*position, *orientation);
                c.live = *live;
            }
            self.cameras.select_index(before.selected);
        }
        self.viewpoints.overview = before.overview;
    }

    /// What a lesson replaces (see [`Session::close_lesson`]).
    fn setup(&self) -> super::classroom::Setup {
        let cameras = self
            .cameras
            .all()
            .iter()
            .map(|c| {
                let w = c.rig.state_world();
                (c.name.clone(), c.rig.params.clone(), w.position, w.orientation, c.live)
            })
            .collect();
        super::classroom::Setup { cameras, selected: self.cameras.selected_index(), overview: self.viewpoints.overview }
    }

    /// Shows step `i` of the lesson: its views, overview, viewpoint, input and highlights.
    ///
    /// # Errors
    /// No lesson, or no such step.
    pub fn lesson_step(&mut self, i: usize) -> Result<(), String> {
        let Some((lesson, _)) = self.classroom.lesson() else { return Err("no lesson is open".into()) };
        if i >= lesson.steps.len() {
            return Err(format!("the lesson has steps 1 to {}, not {}", lesson.steps.len(), i + 1));
        }
        self.apply_step(i);
        Ok(())
    }

    /// The next step (PageDown); at the last step nothing changes.
    pub fn next_step(&mut self) {
        if let Some((l, i)) = self.classroom.lesson()
            && i + 1 < l.steps.len()
        {
            self.apply_step(i + 1);
        }
    }

    /// The previous step (PageUp); at the first nothing changes.
    pub fn previous_step(&mut self) {
        if let Some((_, i)) = self.classroom.lesson()
            && i > 0
        {
            self.apply_step(i - 1);
        }
    }

    fn apply_step(&mut self, i: usize) {
        let Some(step) = self.classroom.lesson.as_mut().and_then(|(l, at)| {
            *at = i;
            l.steps.get(i).cloned()
        }) else {
            return;
        };
        self.stop_playback();
        self.classroom.stop_script();
        if !step.views.is_empty() {
            let views = step.views.iter().map(|w| (w.name.clone(), w.params.clone())).collect();
            if let Err(e) = self.compare(views) {
                self.post(Level::Error, format!("step {}: {e}", i + 1));
            }
        }
        self.viewpoints.overview = step.overview;
        match &step.viewpoint {
            Some(name) => {
                if let Err(e) = self.go_to_viewpoint(name) {
                    self.post(
                        Level::Error,
                        format!(
                            "Step {} starts from a viewpoint this scene lacks: {e}. The cameras start where the scene starts them.",
                            i + 1
                        ),
                    );
                    self.cameras.reset_all();
                }
            }
            None => self.cameras.reset_all(),
        }
        self.cameras.route(Routing::All);
        if let Some(script) = step.script() {
            self.play_script(script);
        }
        self.classroom.highlight = step.highlight.clone();
    }

    /// Adds the current setup — the cameras and their parameters, the overview, the viewpoint
    /// last jumped to, the scripted input — as a step of the lesson being built.
    pub fn add_step(&mut self, title: &str, text: &str) {
        let count = self.classroom.authoring().steps.len();
        let title = if title.trim().is_empty() { format!("step {}", count + 1) } else { title.trim().to_owned() };
        let views = self
            .cameras
            .all()
            .iter()
            .map(|c| LessonView { name: c.name.clone(), params: c.rig.params.clone(), preset: c.preset.map(str::to_owned) })
            .collect();
        let step = Step {
            title,
            text: text.trim().to_owned(),
            views,
            overview: self.viewpoints.overview,
            viewpoint: self.viewpoints.current().map(|v| v.name.clone()),
            input: self.classroom.script().cloned(),
            take: None,
            highlight: self.classroom.highlight.clone(),
        };
        self.classroom.authoring_mut().steps.push(step);
        self.post(Level::Info, format!("step {} added to the lesson being built", count + 1));
    }

    /// `window.physcam.lessonState()`.
    #[must_use]
    pub fn page_lesson(&self) -> Option<PageLesson> {
        let (l, i) = self.classroom.lesson()?;
        let step = &l.steps[i];
        let script = self.classroom.script_time();
        Some(PageLesson {
            title: l.title.clone(),
            step: i,
            steps: l.steps.len(),
            step_title: step.title.clone(),
            input_t: script.map(|(t, _)| t),
            input_duration: script.map(|(_, d)| d),
            highlight: self.classroom.highlight.clone(),
        })
    }
}
