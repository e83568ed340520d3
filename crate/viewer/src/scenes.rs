//! The scene shown and the one on its way: a scene parsed before the renderer existed, a scene
//! going up to the GPU a few meshes per frame (the previous one is drawn until it is all up), and
//! the default scene, shown at start unless another was asked for (then only if that one fails or
//! is late).

use std::cell::RefCell;
use std::sync::Arc;

use physcam_core::{Level, Session};
use physcam_scene::{Scene, SceneError};

use crate::render;
use crate::stats::now_ms;
use crate::upload;

/// How long the viewer waits for a requested scene (`?scene=` or the link's) before it shows the
/// default scene instead, ms. Until then the page's loading screen stays: showing the default scene
/// first would cost the requested one two or three frames (a quarter second each on a software GPU).
const REQUESTED_SCENE_WAIT_MS: f64 = 4000.0;

/// How much of a frame uploading a scene's meshes may take, ms (one mesh at least: a loaded mesh
/// has at most `physcam_scene::MAX_MESH_TRIANGLES` triangles, well within it on a software GPU).
const UPLOAD_BUDGET_MS: f64 = 25.0;

/// The same while no scene is shown yet (the loading screen is up, so there is no flight to keep
/// smooth): a model of many small meshes goes up in one or two frames instead of one frame for
/// every few meshes, each frame costing a whole draw. Bounded still, so the loading screen's
/// progress moves for a very big model.
const FIRST_UPLOAD_BUDGET_MS: f64 = 250.0;

thread_local! {
    /// The default scene made ahead of the app ([`make_default_scene_early`]) until the app takes it.
    static EARLY: RefCell<Early> = const { RefCell::new(Early::NotMade) };
}

enum Early {
    NotMade,
    Made(Result<Scene, SceneError>),
    /// The app has asked for it (made or not): a later `make_default_scene_early` does nothing.
    Taken,
}

/// Makes the default scene before the app asks for it: the page calls this while the browser sets
/// up the GPU device, time this thread would otherwise wait. Does
/// nothing once the app has asked for the scene.
pub fn make_default_scene_early() {
    EARLY.with_borrow_mut(|early| {
        if matches!(early, Early::NotMade) {
            *early = Early::Made(physcam_scene::default_scene());
        }
    });
}

/// A parsed scene with what the session records of it.
pub struct Pending {
    pub scene: Arc<Scene>,
    pub name: String,
    pub url: Option<String>,
}

/// The viewer's scenes on their way to the screen.
#[derive(Default)]
pub struct Scenes {
    /// Parsed before the renderer existed (shown in the first frame that has one).
    pending: Option<Pending>,
    /// Going up to the GPU (shown when all its meshes are up).
    uploading: Option<(upload::Upload, Pending)>,
    /// What the shown scene takes on the GPU.
    gpu_bytes: u64,
    /// While a requested scene is awaited: when (`now_ms`) the default scene is shown anyway.
    default_due: Option<f64>,
}

impl Scenes {
    /// At start: waits for the requested scene if there is one, else shows the default scene.
    pub fn new(requested: bool, session: &mut Session) -> Self {
        let mut scenes = Self::default();
        if requested {
            scenes.default_due = Some(now_ms() + REQUESTED_SCENE_WAIT_MS);
        } else {
            scenes.pending = scenes.default_scene(session);
        }
        scenes
    }

    /// The default scene, built here rather than embedded: the generator is a fraction of its
    /// 287 KB .glb, and its texture is made rather than decoded; it is made from its builder,
    /// without writing and reading the file.
    fn default_scene(&mut self, session: &mut Session) -> Option<Pending> {
        self.default_due = None;
        let made = EARLY.with_borrow_mut(|early| match std::mem::replace(early, Early::Taken) {
            Early::Made(scene) => Some(scene),
            Early::NotMade | Early::Taken => None,
        });
        match made.unwrap_or_else(physcam_scene::default_scene) {
            Ok(scene) => Some(Pending { scene: Arc::new(scene), name: physcam_scene::DEFAULT_SCENE_NAME.into(), url: None }),
            Err(e) => {
                session.post(Level::Error, format!("the embedded scene failed to load: {e}"));
                None
            }
        }
    }

    /// Starts uploading a parsed scene (shown once it is up, this frame for a small one), or keeps
    /// it for when the renderer exists. Replaces a scene still going up.
    pub fn load(&mut self, frame: &eframe::Frame, session: &mut Session, pending: Pending) {
        let Some(rs) = frame.wgpu_render_state() else {
            self.pending = Some(pending);
            return;
        };
        match upload::start_upload(rs, Arc::clone(&pending.scene)) {
            Ok((upload, warnings)) => {
                for w in warnings.into_iter().chain(pending.scene.warnings.iter().cloned()) {
                    session.post(Level::Error, w);
                }
                self.uploading = Some((upload, pending));
            }
            Err(e) => session.post(Level::Error, format!("{} not shown: {e}", pending.name)),
        }
    }

    /// A scene that was not loaded (`Level::Error`: it could not be; `Level::Info`: its load was
    /// cancelled): said, and the default scene shown if there is no other.
    pub fn not_loaded(&mut self, frame: &eframe::Frame, session: &mut Session, level: Level, message: &str) {
        if session.scene().is_some() || self.pending.is_some() || self.uploading.is_some() {
            session.post(level, format!("scene not loaded: {message} (the previous scene stays)"));
        } else {
            session.post(level, format!("scene not loaded: {message} (showing the default scene)"));
            if let Some(pending) = self.default_scene(session) {
                self.load(frame, session, pending);
            }
        }
    }

    /// Stops the upload in progress (its load was cancelled); the shown scene stays.
    pub fn cancel_upload(&mut self) {
        self.uploading = None;
    }

    /// This frame's share: the scene kept for the renderer, a part of the upload, and the default
    /// scene once the requested one is late. Run after the frame's commands, so that a cancelled
    /// load's upload stops before it ends.
    pub fn frame(&mut self, frame: &eframe::Frame, session: &mut Session) {
        if let Some(pending) = self.pending.take() {
            self.load(frame, session, pending);
        }
        let budget = if session.scene().is_none() { FIRST_UPLOAD_BUDGET_MS } else { UPLOAD_BUDGET_MS };
        if let (Some(rs), Some((upload, _))) = (frame.wgpu_render_state(), self.uploading.as_mut())
            && upload::continue_upload(rs, upload, budget)
            && let Some((_, pending)) = self.uploading.take()
        {
            let text = format!("loaded {} ({} triangles)", pending.name, pending.scene.triangle_count());
            self.gpu_bytes = render::gpu_bytes(rs);
            session.show_scene(pending.scene, pending.name, pending.url);
            session.post(Level::Info, text);
        }
        if session.scene().is_some() || self.uploading.is_some() {
            self.default_due = None;
        } else if self.default_due.is_some_and(|due| now_ms() >= due)
            && let Some(pending) = self.default_scene(session)
        {
            session.post(Level::Info, "the requested scene is still loading; the default scene is shown until it arrives");
            self.load(frame, session, pending);
        }
    }

    /// A scene going up to the GPU: (meshes up, meshes), for the page's progress bar.
    #[must_use]
    pub fn upload_progress(&self) -> Option<(usize, usize)> {
        self.uploading.as_ref().map(|(u, _)| u.progress())
    }

    /// What the shown scene takes on the GPU, bytes.
    #[must_use]
    pub fn gpu_bytes(&self) -> u64 {
        self.gpu_bytes
    }
}
