//! The browser-free state of a viewing session, split by concern the way rerun's viewer splits
//! its `AppState`: each sub-state owns one concern and the operations that touch only it —
//! [`Cameras`] (list, selection, routing, parameters, presets, blend), [`Takes`] (the current
//! take and its timeline), [`Classroom`] (lessons, the scripted input, authoring), [`Viewpoints`]
//! (+ the overview), [`Library`] (the one owner of storage) and [`LiveInput`] (the devices).
//! `Session` holds them with the scene and the messages, and keeps the operations that cross
//! concerns (in the files named for them: `recording`, `lessons`, `devices`, `places`, `sharing`,
//! `page`). The shell changes it through [`Command`]s ([`Session::apply`]) and drains its
//! [`Event`]s; tests drive it directly.

mod cameras;
mod classroom;
mod command;
mod devices;
mod lessons;
mod library;
mod page;
mod places;
mod recording;
mod rooms;
mod sharing;
mod takes;
mod viewpoints;
pub use rooms::{LecturersLesson, LecturersTake, PhonePairing};

use std::sync::Arc;

use physcam_dynamics::{DistanceField, Drive, EmptyScene, MAX_DRIVE};
use physcam_scene::Scene;

pub use self::cameras::{BlendState, Cameras, MAX_CAMERAS, Routing};
pub use self::classroom::Classroom;
pub use self::command::{Command, Event, MotionEvent};
pub use self::library::Library;
pub use self::takes::Takes;
pub use self::viewpoints::Viewpoints;
use crate::camera::FOV_Y;
use crate::live::{LiveInput, PadInput};
use crate::messages::{Level, Messages};
use crate::share::Shared;
use crate::storage::{Storage, keys};
use crate::viewpoint::Viewpoint;

/// The scene shown: its geometry (the distance field the physics feels), its name and its URL.
#[derive(Default)]
pub(crate) struct World {
    pub scene: Option<Arc<Scene>>,
    pub name: String,
    pub url: Option<String>,
}

impl World {
    /// The scene's distance query in world metres (none: no scene yet).
    pub fn field(&self) -> &dyn DistanceField {
        match &self.scene {
            Some(s) => s.as_ref(),
            None => &EmptyScene,
        }
    }
}

/// The session.
pub struct Session {
    /// The cameras.
    pub cameras: Cameras,
    /// The current take and its timeline.
    pub takes: Takes,
    /// The lesson, the scripted input and the lesson being built.
    pub classroom: Classroom,
    /// The viewpoints and the overview.
    pub viewpoints: Viewpoints,
    /// What outlives a page load.
    pub library: Library,
    /// The live input sources (the devices) and their calibrations.
    pub live: LiveInput,
    /// The room this page is in, if any.
    pub room: Option<crate::room::RoomLink>,
    /// Why this page has no rooms (served without a room server), once the page has asked.
    pub rooms_off: Option<String>,
    world: World,
    messages: Messages,
    clock: f64,
    events: Vec<Event>,
}

impl Session {
    /// A session with one camera (the default parameters) that keeps what outlives a page load in
    /// `storage`.
    #[must_use]
    pub fn new(storage: Box<dyn Storage>) -> Self {
        Self {
            cameras: Cameras::default(),
            takes: Takes::default(),
            classroom: Classroom::default(),
            viewpoints: Viewpoints::default(),
            library: Library::new(storage),
            live: LiveInput::default(),
            room: None,
            rooms_off: None,
            world: World::default(),
            messages: Messages::default(),
            clock: 0.0,
            events: Vec::new(),
        }
    }

    /// Restores calibrations, then the parameters: the link's `fragment` first, else the last
    /// session's autosave (a damaged link gives a message and the defaults). Returns the one
    /// scene URL to fetch: `?scene=` (`query_scene`) wins over the link's or autosave's.
    pub fn restore(&mut self, fragment: &str, query_scene: Option<&str>) -> Option<String> {
        if let Some(map) = self.library.read(keys::DEVICES) {
            self.live.calibrations = map;
        }
        if let Some(calibration) = self.library.read(keys::MOTION) {
            self.live.motion_calibration = calibration;
        }
        let shared = match Shared::from_fragment(fragment) {
            Ok(Some(s)) => Some(s),
            Ok(None) => self.library.autosaved().and_then(|f| Shared::from_fragment(&f).ok().flatten()),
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
                self.cameras.select_index(s.selected);
            } else {
                self.cameras.set_params(s.params);
            }
            self.viewpoints.overview = s.overview;
            self.viewpoints.current = s.viewpoint;
            self.live.gains = s.gains;
            scene = s.scene;
        }
        query_scene.filter(|q| !q.is_empty()).map(str::to_owned).or(scene)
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
        let drive = self.with_phones(drive);
        if self.following() {
            let now = self.cameras.tick(frame_dt);
            self.show_lecturer(now);
        } else {
            self.step_cameras(&drive, frame_dt);
        }
        self.tell_room(frame_dt, &drive);
        drive
    }

    /// Steps every camera one frame under `drive` (the cameras that follow the live input) and no
    /// force (the others). While a take plays, its camera follows the take (a re-recording takes
    /// `drive` for its channels) and no camera receives the live input.
    pub fn step_cameras(&mut self, drive: &Drive, frame_dt: f64) {
        let now = self.cameras.tick(frame_dt);
        let playing = self.takes.playback().map(|p| p.camera);
        let scene = self.world.field();
        let mut lost = Vec::new();
        let mut ended = Vec::new();
        for c in self.cameras.all_mut() {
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

    // ---- messages and events ---------------------------------------------------------------

    /// Posts a message over the view (and to the log the page API reads).
    pub fn post(&mut self, level: Level, text: impl Into<String>) {
        self.messages.post(level, text.into(), self.clock);
    }

    /// The messages.
    #[must_use]
    pub fn messages(&self) -> &Messages {
        &self.messages
    }

    /// What happened since the last call that the shell carries out (keeping a finished take).
    pub fn drain_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    pub(crate) fn emit(&mut self, event: Event) {
        self.events.push(event);
    }

    // ---- the scene -------------------------------------------------------------------------

    /// Shows `scene` (already uploaded by the renderer): every camera is fitted to it. `url`:
    /// where it came from, for share links. The cameras start from the scene's first viewpoint
    /// (a glTF camera) if it has one, else from an overview that fits it; a link's viewpoint then
    /// moves them there.
    pub fn show_scene(&mut self, scene: Arc<Scene>, name: String, url: Option<String>) {
        let (eye, look) = match scene.viewpoints.first() {
            Some(v) => (v.position.as_dvec3(), v.rotation.as_dquat()),
            None => {
                let (eye, target) = scene.overview(FOV_Y);
                (eye.as_dvec3(), crate::rig::look_at(eye.as_dvec3(), target.as_dvec3()))
            }
        };
        let diagonal = f64::from(scene.bounds.diagonal());
        for c in self.cameras.all_mut() {
            c.rig.fit_scene(diagonal, eye, look);
            c.trail.clear();
        }
        self.viewpoints.list =
            scene.viewpoints.iter().map(|v| Viewpoint::new(v.name.clone(), v.position.as_dvec3(), v.rotation.as_dquat(), true)).collect();
        self.viewpoints.list.extend(self.library.bookmarks(&name));
        self.world = World { scene: Some(scene), name, url };
        if let Some(v) = self.viewpoints.current.clone() {
            self.place_all(&v);
        }
    }

    /// The scene shown, if any.
    #[must_use]
    pub fn scene(&self) -> Option<&Arc<Scene>> {
        self.world.scene.as_ref()
    }

    /// The scene's display name.
    #[must_use]
    pub fn scene_name(&self) -> &str {
        &self.world.name
    }

    /// Triangles of the scene shown.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.world.scene.as_ref().map_or(0, |s| s.triangle_count())
    }

    /// How much of the viscosity field's extra friction acts on camera `id` now (0..=1).
    #[must_use]
    pub fn field_weight(&self, id: crate::camera::CameraId) -> f64 {
        let (Some(c), Some(scene)) = (self.cameras.get(id), &self.world.scene) else { return 0.0 };
        let field = &c.rig.params.field;
        if !field.enabled {
            return 0.0;
        }
        let world = c.rig.display_world();
        field.weight(DistanceField::distance(scene.as_ref(), world.position) / c.rig.scale())
    }
}
