//! The browser-free state of a viewing session and every operation on it: the cameras (each with
//! its own parameter set and input routing), the live input sources and their calibrations, saved
//! sets, the preset/blend selection, recording, the scene and the messages. The eframe app draws a
//! `Session` and forwards the browser's events to it; tests drive it directly.

use std::collections::BTreeMap;
use std::sync::Arc;

use physcam_dynamics::take::{Channels, Recorder, SceneRef, Take};
use physcam_dynamics::{Drive, EmptyScene, MAX_DRIVE, PRESETS, Params, ScaledField, blend};
use physcam_input::spacemouse::{ButtonAction, ButtonEvent, Calibration};
use physcam_scene::Scene;
use serde_json::Value;

use crate::camera::{Camera, CameraId, FOV_Y, matching_preset};
use crate::lesson::{Lesson, PageLesson, Script, Step};
use crate::views::{Overview, Viewpoint};
use crate::share::SharedView;
use crate::live::{HidInterface, LiveInput, PadInput};
use crate::messages::{Level, Messages};
use crate::page::{PageDevice, PageInterface, PageMessage, PagePlayback, PageState};
use crate::playback::{Playback, Tick};
use crate::rig::Rig;
use crate::share::Shared;
use crate::storage::{Storage, keys};

/// The most cameras a session holds (four views side by side).
pub const MAX_CAMERAS: usize = 4;

/// The blend between two presets (§4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlendState {
    /// Whether moving the slider sets the selected camera's parameters.
    pub active: bool,
    /// Preset index at 0.
    pub a: usize,
    /// Preset index at 1.
    pub b: usize,
    /// The slider's position 0..=1, even in felt behaviour: the forward time constant moves
    /// evenly in its logarithm ([`physcam_dynamics::felt_fraction`]).
    pub s: f64,
}

/// Which cameras the live input drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Routing {
    /// Only this camera; the others receive no force.
    Only(CameraId),
    /// Every camera (a comparison under the same input).
    All,
}

/// The session.
pub struct Session {
    cameras: Vec<Camera>,
    selected: CameraId,
    next_id: u32,
    /// The live input sources.
    pub live: LiveInput,
    saved_sets: BTreeMap<String, Value>,
    /// The preset blend of the panel.
    pub blend: BlendState,
    messages: Messages,
    scene: Option<Arc<Scene>>,
    scene_name: String,
    scene_url: Option<String>,
    storage: Box<dyn Storage>,
    clock: f64,
    last_shared: Option<Shared>,
    /// The take last recorded, opened or re-recorded.
    take: Option<Take>,
    /// Bumped whenever `take` changes (the page waits on it).
    take_serial: u64,
    playback: Option<Playback>,
    takes_recorded: u32,
    /// The overview shown with the camera views.
    pub overview: Overview,
    /// The scene's viewpoints (its glTF cameras), then the user's bookmarks for this scene.
    viewpoints: Vec<Viewpoint>,
    /// The viewpoint the cameras last jumped to (a share link carries it).
    viewpoint: Option<Viewpoint>,
    /// Seconds of frames since the session began: the plots' and trails' clock.
    elapsed: f64,
    /// The lesson open and the step shown.
    lesson: Option<(Lesson, usize)>,
    /// The steps added with "add the current setup as a step".
    authoring: Lesson,
    /// A scripted input driving every camera instead of the live input.
    script: Option<ScriptRun>,
    /// Parameter keys the panel highlights (the lesson step's).
    pub highlight: Vec<String>,
    /// Where the open lesson came from (a URL, or `builtin`), for share links.
    lesson_source: Option<String>,
}

/// A scripted input playing: where it is, and where each camera started (it starts over there).
#[derive(Clone, Debug)]
struct ScriptRun {
    script: Script,
    t: f64,
    starts: Vec<(CameraId, glam::DVec3, glam::DQuat)>,
}

impl Session {
    /// A session with one camera (the default parameters) that keeps what outlives a page load in
    /// `storage`.
    #[must_use]
    pub fn new(storage: Box<dyn Storage>) -> Self {
        let first = Camera::new(CameraId(1), "camera 1".into(), Rig::default());
        Self {
            cameras: vec![first],
            selected: CameraId(1),
            next_id: 2,
            live: LiveInput::default(),
            saved_sets: BTreeMap::new(),
            blend: BlendState { active: false, a: 0, b: 1, s: 0.0 },
            messages: Messages::default(),
            scene: None,
            scene_name: String::new(),
            scene_url: None,
            storage,
            clock: 0.0,
            last_shared: None,
            take: None,
            take_serial: 0,
            playback: None,
            takes_recorded: 0,
            overview: Overview::Off,
            viewpoints: Vec::new(),
            viewpoint: None,
            elapsed: 0.0,
            lesson: None,
            authoring: Lesson { title: "my lesson".into(), steps: Vec::new() },
            script: None,
            highlight: Vec::new(),
            lesson_source: None,
        }
    }

    /// Restores saved sets and calibrations, then the parameters: the link's `fragment` first,
    /// else the last session's autosave (a damaged link gives a message and the defaults). Returns
    /// the one scene URL to fetch: `?scene=` (`query_scene`) wins over the link's or autosave's.
    pub fn restore(&mut self, fragment: &str, query_scene: Option<&str>) -> Option<String> {
        if let Some(text) = self.storage.get(keys::SETS)
            && let Ok(Value::Object(map)) = serde_json::from_str(&text)
        {
            self.saved_sets = map.into_iter().collect();
        }
        if let Some(text) = self.storage.get(keys::DEVICES)
            && let Ok(map) = serde_json::from_str(&text)
        {
            self.live.calibrations = map;
        }
        if let Some(text) = self.storage.get(keys::MOTION)
            && let Ok(calibration) = serde_json::from_str(&text)
        {
            self.live.motion_calibration = calibration;
        }
        let shared = match Shared::from_fragment(fragment) {
            Ok(Some(s)) => Some(s),
            Ok(None) => self.storage.get(keys::LAST).and_then(|f| Shared::from_fragment(&f).ok().flatten()),
            Err(e) => {
                self.post(Level::Error, format!("{e}. Using the default parameters."));
                None
            }
        };
        let mut scene = None;
        if let Some(s) = shared {
            if s.views.len() > 1 {
                let views = s.views.iter().map(|w| (w.name.clone(), w.params.clone())).collect();
                if let Err(e) = self.compare(views) {
                    self.post(Level::Error, format!("The link's comparison could not be set up: {e}"));
                }
                if let Some(id) = self.cameras.get(s.selected).map(|c| c.id) {
                    self.selected = id;
                }
            } else {
                let preset = matching_preset(&s.params);
                let now = self.elapsed;
                self.selected_mut().set_params(s.params, preset, now);
            }
            self.overview = s.overview;
            self.viewpoint = s.viewpoint;
            self.live.gains = s.gains;
            scene = s.scene;
        }
        query_scene.filter(|q| !q.is_empty()).map(str::to_owned).or(scene)
    }

    // ---- cameras ---------------------------------------------------------------------------

    /// Every camera, in the order they were added.
    #[must_use]
    pub fn cameras(&self) -> &[Camera] {
        &self.cameras
    }

    /// The camera with `id`.
    #[must_use]
    pub fn camera(&self, id: CameraId) -> Option<&Camera> {
        self.cameras.iter().find(|c| c.id == id)
    }

    /// The camera with `id`, to change.
    pub fn camera_mut(&mut self, id: CameraId) -> Option<&mut Camera> {
        self.cameras.iter_mut().find(|c| c.id == id)
    }

    /// The camera the panel edits and the main view shows.
    #[must_use]
    pub fn selected(&self) -> &Camera {
        self.camera(self.selected).unwrap_or(&self.cameras[0])
    }

    /// The selected camera, to change.
    pub fn selected_mut(&mut self) -> &mut Camera {
        let index = self.cameras.iter().position(|c| c.id == self.selected).unwrap_or(0);
        &mut self.cameras[index]
    }

    /// Selects camera `id`; false (nothing changes) when there is none.
    pub fn select(&mut self, id: CameraId) -> bool {
        let found = self.camera(id).is_some();
        if found {
            self.selected = id;
        }
        found
    }

    /// Adds a camera with `params` at the scene's home pose, following the live input, and selects
    /// it.
    ///
    /// # Errors
    /// The session already holds [`MAX_CAMERAS`].
    pub fn add_camera(&mut self, params: Params) -> Result<CameraId, String> {
        if self.cameras.len() >= MAX_CAMERAS {
            return Err(format!("a session holds at most {MAX_CAMERAS} cameras; remove one first"));
        }
        let id = CameraId(self.next_id);
        self.next_id += 1;
        let mut rig = self.selected().rig.clone();
        let _ = rig.stop_take(); // the copy does not record
        rig.params = params;
        rig.reset();
        self.cameras.push(Camera::new(id, format!("camera {}", id.0), rig));
        self.selected = id;
        Ok(id)
    }

    /// Removes camera `id`; the selection moves to the first camera if it was selected.
    ///
    /// # Errors
    /// No such camera, or it is the last one.
    pub fn remove_camera(&mut self, id: CameraId) -> Result<(), String> {
        if self.camera(id).is_none() {
            return Err(format!("there is no camera {}", id.0));
        }
        if self.cameras.len() == 1 {
            return Err("the last camera cannot be removed".into());
        }
        if self.playback.as_ref().is_some_and(|p| p.camera == id) {
            self.playback = None;
        }
        self.cameras.retain(|c| c.id != id);
        if self.selected == id {
            self.selected = self.cameras[0].id;
        }
        Ok(())
    }

    /// Renames camera `id` (blank names are refused: every view needs a label).
    ///
    /// # Errors
    /// No such camera, or a blank name.
    pub fn rename_camera(&mut self, id: CameraId, name: &str) -> Result<(), String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("a camera's name cannot be blank".into());
        }
        let camera = self.camera_mut(id).ok_or_else(|| format!("there is no camera {}", id.0))?;
        camera.name = name.to_owned();
        Ok(())
    }

    /// Replaces the cameras with one per `(name, params)` (1..=[`MAX_CAMERAS`]), all following
    /// the live input, each starting where the selected camera is now, at rest: a comparison
    /// under the same input. The first is selected. A bad list changes nothing.
    ///
    /// # Errors
    /// No views, too many, or a blank name.
    pub fn compare(&mut self, views: Vec<(String, Params)>) -> Result<(), String> {
        if views.is_empty() || views.len() > MAX_CAMERAS {
            return Err(format!("a comparison has 1 to {MAX_CAMERAS} views, not {}", views.len()));
        }
        if let Some(i) = views.iter().position(|(n, _)| n.trim().is_empty()) {
            return Err(format!("view {} needs a name", i + 1));
        }
        self.stop_playback();
        if self.is_recording() {
            let _ = self.stop_recording();
        }
        let template = self.selected().rig.clone();
        let world = template.state_world();
        let now = self.elapsed;
        let mut cameras = Vec::with_capacity(views.len());
        for (name, params) in views {
            let id = CameraId(self.next_id);
            self.next_id += 1;
            let mut rig = template.clone();
            let _ = rig.stop_take();
            rig.params = params;
            rig.place(world.position, world.orientation);
            let mut c = Camera::new(id, name.trim().to_owned(), rig);
            c.history.mark(now, c.preset.unwrap_or("custom"));
            cameras.push(c);
        }
        self.selected = cameras[0].id;
        self.cameras = cameras;
        Ok(())
    }

    /// Routes the live input to one camera or to all.
    pub fn route(&mut self, routing: Routing) {
        for c in &mut self.cameras {
            c.live = match routing {
                Routing::All => true,
                Routing::Only(id) => c.id == id,
            };
        }
    }

    // ---- the frame -------------------------------------------------------------------------

    /// Sets the session's clock (the app's time, s): messages are stamped with it.
    pub fn set_clock(&mut self, now: f64) {
        self.clock = now;
    }

    /// One displayed frame of `frame_dt` seconds: sums the live sources (`pads` this frame;
    /// `active`: the page is visible and focused) and steps every camera, those that follow the
    /// live input under its drive and the others under none. Returns the live drive.
    pub fn advance(&mut self, pads: &[PadInput], active: bool, frame_dt: f64) -> Drive {
        let was_clamped = self.live.clamped();
        let mut drive = self.live.drive(pads, active, frame_dt, self.clock);
        if self.live.clamped() && !was_clamped {
            self.post(Level::Error, format!("The input is beyond the ±{MAX_DRIVE:e} N / N·m physcam applies; it is clamped to that."));
        }
        if let Some(scripted) = self.script_drive(frame_dt) {
            drive = scripted;
        }
        self.step_cameras(&drive, frame_dt);
        drive
    }

    /// The scripted input's drive for this frame, advancing it; at its end it starts over, with
    /// every camera back where it started.
    fn script_drive(&mut self, frame_dt: f64) -> Option<Drive> {
        let run = self.script.as_mut()?;
        let duration = run.script.duration();
        if run.t >= duration {
            run.t = 0.0;
            let starts = run.starts.clone();
            for (id, p, q) in starts {
                if let Some(c) = self.camera_mut(id) {
                    c.rig.place(p, q);
                    c.trail.clear();
                }
            }
        }
        let run = self.script.as_mut()?;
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
            .iter()
            .map(|c| {
                let w = c.rig.state_world();
                (c.id, w.position, w.orientation)
            })
            .collect();
        self.route(Routing::All);
        self.script = Some(ScriptRun { script, t: 0.0, starts });
    }

    /// Drives every camera, each with its own parameters, with the current take's input (its
    /// first pass's drives, looping): a comparison under the same recorded input.
    ///
    /// # Errors
    /// No current take.
    pub fn drive_all_with_take(&mut self) -> Result<(), String> {
        let take = self.take.as_ref().ok_or("There is no take: record one or open a take file.")?;
        let script = Script::from_take(take);
        self.play_script(script);
        Ok(())
    }

    /// Stops the scripted input (Esc): the live input drives again.
    pub fn stop_script(&mut self) {
        self.script = None;
    }

    /// Whether a scripted input drives the cameras, and how far into it (s) and how long it is.
    #[must_use]
    pub fn script_time(&self) -> Option<(f64, f64)> {
        self.script.as_ref().map(|r| (r.t, r.script.duration()))
    }

    // ---- lessons ---------------------------------------------------------------------------

    /// Opens a lesson document at its first step. A bad document changes nothing.
    ///
    /// # Errors
    /// The document's first problem, with its place.
    pub fn open_lesson(&mut self, text: &str) -> Result<(), String> {
        let lesson = Lesson::from_json(text).map_err(|e| format!("This lesson cannot be opened: {e}."))?;
        self.start_lesson(lesson);
        Ok(())
    }

    /// Shows `lesson` from its first step.
    pub fn start_lesson(&mut self, lesson: Lesson) {
        self.lesson = Some((lesson, 0));
        self.lesson_source = None;
        self.apply_step(0);
    }

    /// Says where the open lesson came from (a URL, or `builtin`): share links then open it at
    /// the step shown.
    pub fn set_lesson_source(&mut self, source: Option<String>) {
        self.lesson_source = source;
    }

    /// The lesson open, and the step shown.
    #[must_use]
    pub fn lesson(&self) -> Option<(&Lesson, usize)> {
        self.lesson.as_ref().map(|(l, i)| (l, *i))
    }

    /// Closes the lesson (the views stay as they are; the scripted input stops).
    pub fn close_lesson(&mut self) {
        self.lesson = None;
        self.lesson_source = None;
        self.script = None;
        self.highlight.clear();
    }

    /// Shows step `i` of the lesson: its views, overview, viewpoint, input and highlights.
    ///
    /// # Errors
    /// No lesson, or no such step.
    pub fn lesson_step(&mut self, i: usize) -> Result<(), String> {
        let Some((lesson, _)) = &self.lesson else { return Err("no lesson is open".into()) };
        if i >= lesson.steps.len() {
            return Err(format!("the lesson has steps 1 to {}, not {}", lesson.steps.len(), i + 1));
        }
        self.apply_step(i);
        Ok(())
    }

    /// The next step (PageDown); at the last step nothing changes.
    pub fn next_step(&mut self) {
        if let Some((l, i)) = &self.lesson
            && i + 1 < l.steps.len()
        {
            let next = i + 1;
            self.apply_step(next);
        }
    }

    /// The previous step (PageUp); at the first nothing changes.
    pub fn previous_step(&mut self) {
        if let Some((_, i)) = &self.lesson
            && *i > 0
        {
            let prev = i - 1;
            self.apply_step(prev);
        }
    }

    fn apply_step(&mut self, i: usize) {
        let Some(step) = self.lesson.as_mut().and_then(|(l, at)| {
            *at = i;
            l.steps.get(i).cloned()
        }) else {
            return;
        };
        self.stop_playback();
        self.script = None;
        if !step.views.is_empty() {
            let views = step.views.iter().map(|w| (w.name.clone(), w.params.clone())).collect();
            if let Err(e) = self.compare(views) {
                self.post(Level::Error, format!("step {}: {e}", i + 1));
            }
        }
        self.overview = step.overview;
        match &step.viewpoint {
            Some(name) => {
                if let Err(e) = self.go_to_viewpoint(name) {
                    self.post(Level::Error, format!("Step {} starts from a viewpoint this scene lacks: {e}. The cameras start where the scene starts them.", i + 1));
                    self.reset_all();
                }
            }
            None => self.reset_all(),
        }
        self.route(Routing::All);
        if let Some(script) = step.script() {
            self.play_script(script);
        }
        self.highlight = step.highlight.clone();
    }

    fn reset_all(&mut self) {
        for c in &mut self.cameras {
            c.rig.reset();
            c.trail.clear();
        }
    }

    /// Adds the current setup — the cameras and their parameters, the overview, the viewpoint
    /// last jumped to, the scripted input — as a step of the lesson being built.
    pub fn add_step(&mut self, title: &str, text: &str) {
        let title = if title.trim().is_empty() { format!("step {}", self.authoring.steps.len() + 1) } else { title.trim().to_owned() };
        let views = self
            .cameras
            .iter()
            .map(|c| crate::lesson::LessonView {
                name: c.name.clone(),
                params: c.rig.params.clone(),
                preset: c.preset.map(str::to_owned),
            })
            .collect();
        self.authoring.steps.push(Step {
            title,
            text: text.trim().to_owned(),
            views,
            overview: self.overview,
            viewpoint: self.viewpoint.as_ref().map(|v| v.name.clone()),
            input: self.script.as_ref().map(|r| r.script.clone()),
            take: None,
            highlight: self.highlight.clone(),
        });
        self.post(Level::Info, format!("step {} added to the lesson being built", self.authoring.steps.len()));
    }

    /// The lesson being built.
    #[must_use]
    pub fn authoring(&self) -> &Lesson {
        &self.authoring
    }

    /// Starts the lesson being built over.
    pub fn clear_authoring(&mut self) {
        self.authoring.steps.clear();
    }

    /// `window.physcam.lessonState()`.
    #[must_use]
    pub fn page_lesson(&self) -> Option<PageLesson> {
        let (l, i) = self.lesson()?;
        let step = &l.steps[i];
        Some(PageLesson {
            title: l.title.clone(),
            step: i,
            steps: l.steps.len(),
            step_title: step.title.clone(),
            input_t: self.script.as_ref().map(|r| r.t),
            input_duration: self.script.as_ref().map(|r| r.script.duration()),
            highlight: self.highlight.clone(),
        })
    }

    /// Steps every camera one frame under `drive` (the cameras that follow the live input) and no
    /// force (the others). While a take plays, its camera follows the take (a re-recording takes
    /// `drive` for its channels) and no camera receives the live input.
    pub fn step_cameras(&mut self, drive: &Drive, frame_dt: f64) {
        if frame_dt.is_finite() && frame_dt > 0.0 {
            self.elapsed += frame_dt;
        }
        let now = self.elapsed;
        let playing = self.playback.as_ref().map(|p| p.camera);
        let scene = world(&self.scene);
        let mut lost = Vec::new();
        let mut ended = Vec::new();
        for c in &mut self.cameras {
            if Some(c.id) == playing {
                continue;
            }
            let d = if c.live && playing.is_none() { *drive } else { Drive::IDLE };
            c.advance(&d, frame_dt, scene, now);
            // Never show a camera that is not a place: put it back home and say so.
            if !c.rig.state().is_finite() {
                c.rig.reset();
                c.history.clear();
                c.trail.clear();
                lost.push(c.name.clone());
            }
            if let Some(r) = c.rig.take_ended() {
                ended.push((c.id, r));
            }
        }
        for name in lost {
            self.post(Level::Error, format!("{name}'s state stopped being finite numbers; it was put back home."));
        }
        for (id, r) in ended {
            self.post(Level::Info, "The take ended where the parameters changed or the camera was reset (a take has one parameter set).");
            self.finish_take(id, r);
        }
        if playing.is_some() {
            self.tick_playback(drive, frame_dt);
        }
    }

    /// Puts the selected camera back where the scene started it.
    pub fn reset_camera(&mut self) {
        self.selected_mut().rig.reset();
    }

    /// How much of the viscosity field's extra friction acts on camera `id` now (0..=1).
    #[must_use]
    pub fn field_weight(&self, id: CameraId) -> f64 {
        let (Some(c), Some(scene)) = (self.camera(id), &self.scene) else { return 0.0 };
        let field = &c.rig.params.field;
        if !field.enabled {
            return 0.0;
        }
        let world = c.rig.display_world();
        field.weight(physcam_dynamics::DistanceField::distance(scene.as_ref(), world.position) / c.rig.scale())
    }

    // ---- parameters ------------------------------------------------------------------------

    /// The selected camera's parameters.
    #[must_use]
    pub fn params(&self) -> &Params {
        &self.selected().rig.params
    }

    /// Replaces the selected camera's parameters (from the panel, a file or the API); they are
    /// labelled with the preset they equal, if any.
    pub fn set_params(&mut self, params: Params) {
        let preset = matching_preset(&params);
        let now = self.elapsed;
        self.selected_mut().set_params(params, preset, now);
    }

    /// The selected camera's parameters were edited in place (the panel): it is now custom unless
    /// the edit landed on a preset; the blend lets go.
    pub fn params_edited(&mut self) {
        let preset = matching_preset(self.params());
        let now = self.elapsed;
        let camera = self.selected_mut();
        camera.preset = preset;
        camera.history.mark_once(now, preset.unwrap_or("custom"));
        self.blend.active = false;
    }

    /// Applies preset `index` to the selected camera.
    pub fn apply_preset(&mut self, index: usize) {
        if let Some(p) = PRESETS.get(index) {
            let now = self.elapsed;
            self.selected_mut().set_params((p.build)(), Some(p.name), now);
            self.blend.active = false;
        }
    }

    /// Applies the preset after the selected camera's (or the first) and says which.
    pub fn next_preset(&mut self) {
        let current = self.selected().preset.and_then(|n| PRESETS.iter().position(|p| p.name == n));
        let next = current.map_or(0, |i| (i + 1) % PRESETS.len());
        self.apply_preset(next);
        self.post(Level::Info, format!("preset: {}", PRESETS[next].name));
    }

    /// Sets the selected camera's parameters from the blend.
    pub fn apply_blend(&mut self) {
        let (a, b) = (PRESETS.get(self.blend.a), PRESETS.get(self.blend.b));
        if let (Some(a), Some(b)) = (a, b) {
            let (a, b) = ((a.build)(), (b.build)());
            let params = blend(&a, &b, physcam_dynamics::felt_fraction(&a, &b, self.blend.s));
            let preset = matching_preset(&params);
            let now = self.elapsed;
            let camera = self.selected_mut();
            camera.rig.params = params;
            camera.preset = preset;
            camera.history.mark_once(now, "blend");
            self.blend.active = true;
        }
    }

    /// Imports a parameter document for the selected camera; a bad one leaves the parameters and
    /// posts why.
    pub fn import_params(&mut self, text: &str) {
        match Params::from_json(text) {
            Ok(p) => {
                self.set_params(p);
                self.post(Level::Info, "parameters imported");
            }
            Err(e) => self.post(Level::Error, format!("import refused: {e}")),
        }
    }

    // ---- saved sets ------------------------------------------------------------------------

    /// The names of the saved sets, sorted.
    pub fn saved_set_names(&self) -> impl Iterator<Item = &String> {
        self.saved_sets.keys()
    }

    /// Saves the selected camera's parameters as `name` (replacing a set of that name).
    ///
    /// # Errors
    /// A blank name.
    pub fn save_set(&mut self, name: &str) -> Result<(), String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("a saved set needs a name".into());
        }
        self.saved_sets.insert(name.to_owned(), self.params().to_value());
        self.store_sets();
        self.post(Level::Info, format!("saved “{name}”"));
        Ok(())
    }

    /// Loads the saved set `name` into the selected camera.
    ///
    /// # Errors
    /// No such set, or it no longer validates (the parameters stay).
    pub fn load_set(&mut self, name: &str) -> Result<(), String> {
        let doc = self.saved_sets.get(name).ok_or_else(|| format!("there is no saved set “{name}”"))?;
        let params = Params::from_value(doc).map_err(|e| format!("saved set “{name}” is invalid: {e}"))?;
        self.set_params(params);
        Ok(())
    }

    /// Deletes the saved set `name` (nothing happens when there is none).
    pub fn delete_set(&mut self, name: &str) {
        if self.saved_sets.remove(name).is_some() {
            self.store_sets();
        }
    }

    fn store_sets(&self) {
        let map: serde_json::Map<String, Value> = self.saved_sets.clone().into_iter().collect();
        self.storage.set(keys::SETS, &Value::Object(map).to_string());
    }

    /// Replaces the calibration of device `key` and saves the calibrations.
    pub fn set_calibration(&mut self, key: String, calibration: Calibration) {
        self.live.calibrations.insert(key, calibration);
        self.store_calibrations();
    }

    fn store_calibrations(&self) {
        if let Ok(text) = serde_json::to_string(&self.live.calibrations) {
            self.storage.set(keys::DEVICES, &text);
        }
    }

    // ---- devices ---------------------------------------------------------------------------

    /// Turns the phone's motion on or off as a source. On, the next reading is the neutral
    /// attitude; off, it pushes no more.
    pub fn set_motion(&mut self, on: bool) {
        if on != self.live.motion_on {
            self.live.motion.stop();
            self.live.motion_on = on;
            self.post(Level::Info, if on { "phone motion on: tilt the phone to turn the camera (re-centre sets the neutral attitude)" } else { "phone motion off" });
        }
    }

    /// A `deviceorientation` reading (degrees) at the screen's angle, taken at `time_s` on the
    /// session's clock. A reading that is not numbers in range is ignored, said once.
    pub fn motion_reading(&mut self, attitude: physcam_input::motion::Attitude, screen_angle_deg: f64, time_s: f64) {
        if !self.live.motion_on {
            return;
        }
        match self.live.motion.reading(attitude, screen_angle_deg, time_s) {
            Ok(()) => self.live.motion_readings += 1,
            Err(e) if self.live.motion.ignored == 1 => self.post(Level::Error, e),
            Err(_) => {}
        }
    }

    /// `motion()`'s Rust half.
    #[must_use]
    pub fn page_motion(&self) -> crate::page::PageMotion {
        let m = &self.live.motion;
        let (now, frame) = (self.clock, self.live.frame_s);
        let wrench = if self.live.motion_on { m.wrench(&self.live.motion_calibration, now, frame) } else { physcam_dynamics::Wrench::ZERO };
        let angles = |a: physcam_input::motion::Attitude| [a.alpha, a.beta, a.gamma];
        let tilt = m.tilt();
        crate::page::PageMotion {
            active: self.live.motion_on,
            live: self.live.motion_on && m.live(now, frame),
            neutral: m.neutral().map(angles),
            attitude: m.latest().map(angles),
            tilt: [tilt.x.to_degrees(), tilt.y.to_degrees(), tilt.z.to_degrees()],
            torque: wrench.torque.to_array(),
            force: wrench.force.to_array(),
            rate: m.rate,
            readings: self.live.motion_readings,
            ignored: m.ignored,
            calibration: self.live.motion_calibration.clone(),
        }
    }

    /// Replaces the motion source's calibration and saves it.
    pub fn set_motion_calibration(&mut self, calibration: physcam_input::motion::MotionCalibration) {
        self.live.motion_calibration = calibration;
        if let Ok(text) = serde_json::to_string(&self.live.motion_calibration) {
            self.storage.set(keys::MOTION, &text);
        }
    }

    /// A HID interface of a granted 3D mouse was opened (WebHID).
    pub fn hid_connected(&mut self, interface: HidInterface) {
        let text = self.live.connect(interface);
        self.post(Level::Info, text);
    }

    /// An input report from 3D mouse `id`; its buttons' actions are carried out.
    pub fn hid_report(&mut self, id: u32, report_id: u8, data: &[u8], time_s: f64) {
        for e in self.live.report(id, report_id, data, time_s) {
            self.button(e);
        }
    }

    /// 3D mouse `id` went away: its force is gone from this frame on.
    pub fn hid_disconnected(&mut self, id: u32) {
        if let Some(name) = self.live.disconnect(id) {
            self.post(Level::Info, format!("3D mouse disconnected: {name}"));
        }
    }

    fn button(&mut self, e: ButtonEvent) {
        if !e.pressed {
            return;
        }
        match e.action {
            ButtonAction::NextPreset => self.next_preset(),
            ButtonAction::ResetCamera => self.reset_camera(),
            ButtonAction::ToggleDominant => {
                self.live.toggle_dominant();
                self.store_calibrations();
            }
            ButtonAction::None | ButtonAction::Brake => {} // the brake is read from the held state
        }
    }

    // ---- scene -----------------------------------------------------------------------------

    /// Shows `scene` (already uploaded by the renderer): every camera is fitted to it and starts
    /// from its overview. `url`: where it came from, for share links.
    /// The cameras start from the scene's first viewpoint (a glTF camera) if it has one, else
    /// from an overview that fits it; a link's viewpoint then moves them there.
    pub fn show_scene(&mut self, scene: Arc<Scene>, name: String, url: Option<String>) {
        let (eye, look) = match scene.viewpoints.first() {
            Some(v) => (v.position.as_dvec3(), v.rotation.as_dquat()),
            None => {
                let (eye, target) = scene.overview(FOV_Y);
                (eye.as_dvec3(), crate::rig::look_at(eye.as_dvec3(), target.as_dvec3()))
            }
        };
        let diagonal = f64::from(scene.bounds.diagonal());
        for c in &mut self.cameras {
            c.rig.fit_scene(diagonal, eye, look);
            c.trail.clear();
        }
        self.viewpoints =
            scene.viewpoints.iter().map(|v| Viewpoint::new(v.name.clone(), v.position.as_dvec3(), v.rotation.as_dquat(), true)).collect();
        self.scene = Some(scene);
        self.scene_name = name;
        self.scene_url = url;
        self.viewpoints.extend(self.stored_viewpoints());
        if let Some(v) = self.viewpoint.clone() {
            self.place_all(&v);
        }
    }

    /// Where the overview looks from (world m) and its orientation, if it is on: from above,
    /// framing every camera and trail (at least a few metres of rig size across), or behind and
    /// above the selected camera, level, following it.
    #[must_use]
    pub fn overview_pose(&self) -> Option<(glam::DVec3, glam::DQuat)> {
        use glam::{DQuat, DVec3};
        let scale = self.selected().rig.scale();
        match self.overview {
            Overview::Off => None,
            Overview::TopDown => {
                let mut min = DVec3::splat(f64::INFINITY);
                let mut max = DVec3::splat(f64::NEG_INFINITY);
                for c in &self.cameras {
                    let p = c.rig.display_world().position;
                    for q in c.trail.iter().map(|(_, q)| *q).chain(std::iter::once(p)) {
                        min = min.min(q);
                        max = max.max(q);
                    }
                }
                let centre = (min + max) * 0.5;
                // Half the side to show: the cameras' spread with a margin, at least 1 rig m.
                let half = ((max.x - min.x).max(max.z - min.z) * 0.6).max(scale);
                let height = half / f64::from(FOV_Y * 0.5).tan();
                let eye = DVec3::new(centre.x, max.y + height, centre.z);
                // Looking straight down, with world −z (forward from the start) up the screen.
                Some((eye, DQuat::from_rotation_x(-std::f64::consts::FRAC_PI_2)))
            }
            Overview::Chase => {
                let s = self.selected().rig.display_world();
                let forward = s.orientation * DVec3::NEG_Z;
                let flat = DVec3::new(forward.x, 0.0, forward.z).try_normalize().unwrap_or(DVec3::NEG_Z);
                let d = 0.5 * scale;
                let eye = s.position - flat * d + DVec3::Y * (0.35 * d);
                Some((eye, crate::rig::look_at(eye, s.position + flat * (0.3 * d))))
            }
        }
    }

    // ---- viewpoints ------------------------------------------------------------------------

    /// The scene's viewpoints, then the user's bookmarks for it.
    #[must_use]
    pub fn viewpoints(&self) -> &[Viewpoint] {
        &self.viewpoints
    }

    /// The viewpoint the cameras last jumped to (the share link carries it).
    #[must_use]
    pub fn current_viewpoint(&self) -> Option<&Viewpoint> {
        self.viewpoint.as_ref()
    }

    fn stored_viewpoints(&self) -> Vec<Viewpoint> {
        let all: BTreeMap<String, Vec<Viewpoint>> =
            self.storage.get(keys::VIEWPOINTS).and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
        all.get(&self.scene_name).cloned().unwrap_or_default().into_iter().filter(|v| v.check().is_ok()).collect()
    }

    fn store_viewpoints(&self) {
        let mut all: BTreeMap<String, Vec<Viewpoint>> =
            self.storage.get(keys::VIEWPOINTS).and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_default();
        all.insert(self.scene_name.clone(), self.viewpoints.iter().filter(|v| !v.from_scene).cloned().collect());
        if let Ok(text) = serde_json::to_string(&all) {
            self.storage.set(keys::VIEWPOINTS, &text);
        }
    }

    /// Bookmarks the selected camera's pose as `name` (replacing the user's bookmark of that
    /// name), kept for this scene across visits.
    ///
    /// # Errors
    /// A blank name, or the name of one of the scene's own viewpoints.
    pub fn save_viewpoint(&mut self, name: &str) -> Result<(), String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("a viewpoint needs a name".into());
        }
        if self.viewpoints.iter().any(|v| v.from_scene && v.name == name) {
            return Err(format!("“{name}” is one of the scene's own viewpoints; choose another name"));
        }
        let s = self.selected().rig.state_world();
        let v = Viewpoint::new(name, s.position, s.orientation, false);
        self.viewpoints.retain(|w| w.name != name);
        self.viewpoints.push(v);
        self.store_viewpoints();
        self.post(Level::Info, format!("viewpoint “{name}” saved"));
        Ok(())
    }

    /// Removes the user's bookmark `name` (the scene's own viewpoints stay).
    pub fn delete_viewpoint(&mut self, name: &str) {
        self.viewpoints.retain(|v| v.from_scene || v.name != name);
        self.store_viewpoints();
    }

    /// Puts every camera at viewpoint `name`, at rest (they are compared from one place).
    ///
    /// # Errors
    /// No viewpoint of that name.
    pub fn go_to_viewpoint(&mut self, name: &str) -> Result<(), String> {
        let v = self.viewpoints.iter().find(|v| v.name == name).cloned().ok_or_else(|| {
            let names: Vec<&str> = self.viewpoints.iter().map(|v| v.name.as_str()).collect();
            format!("there is no viewpoint “{name}” (there are: {})", names.join(", "))
        })?;
        self.place_all(&v);
        self.viewpoint = Some(v);
        Ok(())
    }

    fn place_all(&mut self, v: &Viewpoint) {
        self.stop_playback();
        let (p, q) = (v.position(), v.orientation());
        for c in &mut self.cameras {
            c.rig.place(p, q);
            c.trail.clear();
        }
    }

    /// The scene shown, if any.
    #[must_use]
    pub fn scene(&self) -> Option<&Arc<Scene>> {
        self.scene.as_ref()
    }

    /// The scene's display name.
    #[must_use]
    pub fn scene_name(&self) -> &str {
        &self.scene_name
    }

    /// Triangles of the scene shown.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.scene.as_ref().map_or(0, |s| s.triangle_count())
    }

    // ---- sharing ---------------------------------------------------------------------------

    /// What a share link carries: the selected camera's parameters (every camera's, in a
    /// comparison), the overview, the viewpoint jumped to, the gains and the scene URL.
    #[must_use]
    pub fn shared(&self) -> Shared {
        let views = if self.cameras.len() > 1 {
            self.cameras.iter().map(|c| SharedView { name: c.name.clone(), params: c.rig.params.clone() }).collect()
        } else {
            Vec::new()
        };
        Shared {
            params: self.params().clone(),
            gains: self.live.gains,
            scene: self.scene_url.clone(),
            views,
            selected: self.cameras.iter().position(|c| c.id == self.selected).unwrap_or(0),
            overview: self.overview,
            viewpoint: self.viewpoint.clone(),
        }
    }

    /// The share link for the page at `page_url` (without fragment); with an open lesson that
    /// came from a URL (or is the built-in one), it opens that lesson at the step shown.
    #[must_use]
    pub fn share_url(&self, page_url: &str) -> String {
        let mut link = format!("{page_url}#{}", self.shared().to_fragment());
        if let (Some(source), Some((_, step))) = (&self.lesson_source, self.lesson()) {
            link.push_str(&format!("&lesson={}&step={}", crate::share::escape(source), step + 1));
        }
        link
    }

    /// The share fragment when it changed since the last call (and autosaves it then), else `None`:
    /// the address bar and the autosave are written only when something shared changes.
    pub fn changed_fragment(&mut self) -> Option<String> {
        let shared = self.shared();
        if self.last_shared.as_ref() == Some(&shared) {
            return None;
        }
        let fragment = shared.to_fragment();
        self.storage.set(keys::LAST, &fragment);
        self.last_shared = Some(shared);
        Some(fragment)
    }

    // ---- takes -----------------------------------------------------------------------------

    /// Starts recording a take of the selected camera.
    ///
    /// # Errors
    /// A take is playing or being re-recorded.
    pub fn start_recording(&mut self) -> Result<(), String> {
        if self.playback.is_some() {
            return Err("a take is playing; stop it (Esc) before recording".into());
        }
        self.selected_mut().rig.start_take();
        Ok(())
    }

    /// Whether the selected camera is recording.
    #[must_use]
    pub fn is_recording(&self) -> bool {
        self.selected().rig.recorder().is_some()
    }

    /// Seconds recorded so far by the selected camera.
    #[must_use]
    pub fn recording_seconds(&self) -> Option<f64> {
        self.selected().rig.recorder().map(Recorder::seconds)
    }

    /// Stops recording; the take (also the session's current take).
    pub fn stop_recording(&mut self) -> Option<Take> {
        let id = self.selected;
        let recorder = self.selected_mut().rig.stop_take()?;
        self.finish_take(id, recorder);
        self.take.clone()
    }

    fn finish_take(&mut self, id: CameraId, recorder: Recorder) {
        let Some(camera) = self.camera(id) else { return };
        let scale = camera.rig.scale();
        let live_end = *camera.rig.state();
        let steps = recorder.steps();
        self.takes_recorded += 1;
        let name = format!("take {}", self.takes_recorded);
        let gains = self.gains_map();
        let scene_ref = SceneRef { name: self.scene_name.clone(), url: self.scene_url.clone(), scale };
        let world = self.world_scene();
        let take = recorder.finish(name, gains, scene_ref, &ScaledField { scene: world, scale });
        // The stored path is the replay; the live camera must have flown the same (a check on
        // the recorder, which the tests make for every preset).
        let end = take.path.last().map(|s| s.position);
        if steps > 0 && end != Some(live_end.position * scale) {
            self.post(Level::Error, "The take's replay differs from the flight just recorded; please report this.");
        }
        self.post(Level::Info, format!("{}: {:.1} s recorded", take.name, take.duration()));
        self.set_take(take);
    }

    fn world_scene(&self) -> &dyn physcam_dynamics::DistanceField {
        world(&self.scene)
    }

    fn gains_map(&self) -> BTreeMap<String, f64> {
        let g = serde_json::to_value(self.live.gains).ok();
        g.and_then(|v| v.as_object().cloned())
            .map(|m| m.into_iter().filter_map(|(k, v)| Some((k, v.as_f64()?))).collect())
            .unwrap_or_default()
    }

    fn set_take(&mut self, take: Take) {
        self.take = Some(take);
        self.take_serial += 1;
    }

    /// The current take: the last recorded, opened or re-recorded.
    #[must_use]
    pub fn take(&self) -> Option<&Take> {
        self.take.as_ref()
    }

    /// A number that changes whenever the current take does.
    #[must_use]
    pub fn take_serial(&self) -> u64 {
        self.take_serial
    }

    /// Opens a take document as the current take, ready to play (paused at its start). A bad
    /// document changes nothing.
    ///
    /// # Errors
    /// The document's first problem, named by key.
    pub fn open_take(&mut self, text: &str) -> Result<(), String> {
        let take = Take::from_json(text).map_err(|e| format!("This take cannot be opened: {e}."))?;
        self.open(take, true);
        Ok(())
    }

    /// Makes `take` current and puts it on the timeline (paused at the start when `paused`),
    /// saying when its stored path differs from its recomputation here.
    pub fn open(&mut self, take: Take, paused: bool) {
        self.stop_playback();
        let scale = take.scene.scale;
        if take.needs_scene() && self.scene_name != take.scene.name {
            self.post(
                Level::Error,
                format!(
                    "This take uses the scene “{}” (its viscosity field or floor), but “{}” is shown; its replay may differ.",
                    take.scene.name, self.scene_name
                ),
            );
        }
        if let Err(m) = take.verify(&ScaledField { scene: self.world_scene(), scale }) {
            self.post(Level::Error, format!("This take's stored path differs from its recomputation: {m}. It plays as recomputed."));
        }
        self.set_take(take);
        self.play(1.0, false);
        if let Some(p) = &mut self.playback {
            p.paused = paused;
        }
    }

    /// Plays the current take on the selected camera from its start.
    pub fn play(&mut self, speed: f64, looping: bool) {
        let Some(take) = self.take.clone() else {
            self.post(Level::Error, "There is no take to play: record one or open a take file.");
            return;
        };
        if self.is_recording() {
            let _ = self.stop_recording();
        }
        let scale = take.scene.scale;
        let camera = self.selected;
        self.script = None;
        let p = Playback::play(take, camera, speed, looping, &ScaledField { scene: self.world_scene(), scale });
        self.playback = Some(p);
        self.show_playback();
    }

    /// Re-records `channels` of the current take on the selected camera with its parameters,
    /// from the start, under the live input.
    ///
    /// # Errors
    /// No current take, or recording.
    pub fn rerecord(&mut self, channels: Channels) -> Result<(), String> {
        let take = self.take.clone().ok_or("There is no take to re-record: record one or open a take file.")?;
        if self.is_recording() {
            return Err("stop recording before re-recording a take".into());
        }
        let params = self.params().clone();
        let scale = take.scene.scale;
        let camera = self.selected;
        self.playback = Some(Playback::overdub(take, camera, channels, &params, &ScaledField { scene: self.world_scene(), scale }));
        self.show_playback();
        Ok(())
    }

    /// Undoes the current take's last re-recording.
    ///
    /// # Errors
    /// Nothing to undo.
    pub fn undo_layer(&mut self) -> Result<(), String> {
        let take = self.take.as_ref().ok_or("There is no take.")?;
        let scale = take.scene.scale;
        let undone = take.undo_layer(&ScaledField { scene: self.world_scene(), scale }).ok_or("This take has no re-recording to undo.")?;
        self.post(Level::Info, "last re-recording undone");
        self.open(undone, true);
        Ok(())
    }

    /// The timeline, when a take is on it.
    #[must_use]
    pub fn playback(&self) -> Option<&Playback> {
        self.playback.as_ref()
    }

    /// The timeline, to pause, loop or change speed.
    pub fn playback_mut(&mut self) -> Option<&mut Playback> {
        self.playback.as_mut()
    }

    /// Goes to `t` s on the timeline.
    pub fn seek(&mut self, t: f64) {
        let Some(p) = self.playback.as_mut() else { return };
        let scale = p.take.scene.scale;
        let scene = world(&self.scene);
        p.seek(t, &ScaledField { scene, scale });
        self.show_playback();
    }

    /// Takes the take off the timeline (Esc): a re-recording keeps what it recorded, the rest of
    /// its pass idle. The camera stays where the take left it, at rest.
    pub fn stop_playback(&mut self) {
        let Some(mut p) = self.playback.take() else { return };
        let scale = p.take.scene.scale;
        let scene = world(&self.scene);
        if let Some(t) = p.finish_overdub(&ScaledField { scene, scale }) {
            self.post(Level::Info, format!("re-recording stopped at {:.1} s; the rest of the pass is idle", p.time));
            self.set_take(t);
        }
        let at = *p.state();
        if let Some(c) = self.camera_mut(p.camera) {
            let mut rest = at;
            rest.linear_velocity = glam::DVec3::ZERO;
            rest.angular_velocity = glam::DVec3::ZERO;
            c.rig.show(&rest, scale);
        }
    }

    fn tick_playback(&mut self, live: &Drive, frame_dt: f64) {
        let Some(p) = self.playback.as_mut() else { return };
        let scale = p.take.scene.scale;
        let scene = world(&self.scene);
        let tick = p.advance(frame_dt, live, &ScaledField { scene, scale });
        self.show_playback();
        match tick {
            Tick::Running => {}
            Tick::Ended => {
                if let Some(p) = self.playback.as_mut() {
                    p.paused = true;
                }
            }
            Tick::Recorded(take) => {
                self.post(
                    Level::Info,
                    format!("re-recorded {}", take.layers.last().map(|l| l.channels.names().join(", ")).unwrap_or_default()),
                );
                self.set_take(*take);
            }
        }
    }

    /// Puts the timeline's state on its camera, with a plot sample.
    fn show_playback(&mut self) {
        let now = self.elapsed;
        let Some(p) = &self.playback else { return };
        let (state, scale, drive, id) = (*p.state(), p.take.scene.scale, p.drive(), p.camera);
        if let Some(c) = self.camera_mut(id) {
            c.rig.show(&state, scale);
            c.last_drive = drive;
            c.record_sample(&drive, now);
        }
    }

    // ---- messages --------------------------------------------------------------------------

    /// Posts a message over the view (and to the log the page API reads).
    pub fn post(&mut self, level: Level, text: impl Into<String>) {
        self.messages.post(level, text.into(), self.clock);
    }

    /// The messages.
    #[must_use]
    pub fn messages(&self) -> &Messages {
        &self.messages
    }

    // ---- the page API ----------------------------------------------------------------------

    /// `window.physcam.state()`: the selected camera in world metres, and the devices.
    #[must_use]
    pub fn page_state(&self) -> PageState {
        let c = self.selected();
        let s = c.rig.state_world();
        let q = s.orientation;
        PageState {
            t: s.time,
            position: s.position.to_array(),
            orientation: [q.w, q.x, q.y, q.z],
            velocity: s.linear_velocity.to_array(),
            angular_velocity: s.angular_velocity.to_array(),
            static_mask: s.static_mask,
            brake: c.last_drive.brake,
            scale: c.rig.scale(),
            camera: c.name.clone(),
            devices: self
                .live
                .devices
                .iter()
                .map(|d| PageDevice {
                    name: d.name.clone(),
                    layout: d.mouse.layout.name(),
                    raw: d.mouse.raw,
                    reports: d.mouse.reports,
                    ignored: d.mouse.ignored,
                })
                .chain(self.live.motion_on.then(|| {
                    // The tilt as the rotation axes' raw values, hundredths of a degree.
                    let tilt = self.live.motion.tilt() * (100.0 * 180.0 / std::f64::consts::PI);
                    PageDevice {
                        name: "phone motion".into(),
                        layout: "tilt",
                        raw: [0, 0, 0, tilt.x.round() as i32, tilt.y.round() as i32, tilt.z.round() as i32],
                        reports: self.live.motion_readings,
                        ignored: self.live.motion.ignored,
                    }
                }))
                .collect(),
            ignored_interfaces: self
                .live
                .ignored_interfaces
                .iter()
                .map(|(_, name, reason)| PageInterface { name: name.clone(), reason: reason.clone() })
                .collect(),
        }
    }

    /// `window.physcam.cameras()`: every camera, in view order.
    #[must_use]
    pub fn page_cameras(&self) -> Vec<crate::page::PageCamera> {
        self.cameras
            .iter()
            .map(|c| {
                let s = c.rig.state_world();
                let q = s.orientation;
                crate::page::PageCamera {
                    name: c.name.clone(),
                    preset: c.preset,
                    live: c.live,
                    selected: c.id == self.selected,
                    position: s.position.to_array(),
                    orientation: [q.w, q.x, q.y, q.z],
                    velocity: s.linear_velocity.to_array(),
                    speed: s.speed(),
                    static_mask: s.static_mask,
                    trail: c.trail.len(),
                    params: c.rig.params.to_value(),
                }
            })
            .collect()
    }

    /// `window.physcam.playback()`.
    #[must_use]
    pub fn page_playback(&self) -> PagePlayback {
        let p = self.playback.as_ref();
        PagePlayback {
            active: p.is_some(),
            paused: p.is_some_and(|p| p.paused),
            t: p.map_or(0.0, |p| p.time),
            duration: p.map_or(0.0, Playback::duration),
            speed: p.map_or(1.0, |p| p.speed),
            looping: p.is_some_and(|p| p.looping),
            rerecording: p.and_then(Playback::overdub_channels).map(Channels::names),
            recording: self.recording_seconds(),
            take_serial: self.take_serial,
            take: self.take.as_ref().map(|t| t.name.clone()),
        }
    }

    /// `window.physcam.messages()`: the kept messages, oldest first.
    #[must_use]
    pub fn page_messages(&self) -> Vec<PageMessage> {
        self.messages.all().map(|m| PageMessage { text: m.text.clone(), level: m.level.name() }).collect()
    }
}

/// The scene's distance query in world metres (none: no scene yet). A free function so that it
/// borrows only the scene while the timeline is borrowed mutably.
fn world(scene: &Option<Arc<Scene>>) -> &dyn physcam_dynamics::DistanceField {
    match scene {
        Some(s) => s.as_ref(),
        None => &EmptyScene,
    }
}
