//! The cameras of a session: the list and the selection, which of them the live input drives,
//! their parameters (presets and the blend between two), and the clock their plots and trails run on.

use physcam_dynamics::{PRESETS, Params, blend};

use crate::camera::{Camera, CameraId, matching_preset};
use crate::rig::Rig;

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

/// The cameras sub-state.
#[derive(Clone, Debug)]
pub struct Cameras {
    list: Vec<Camera>,
    selected: CameraId,
    next_id: u32,
    /// The preset blend of the panel.
    pub blend: BlendState,
    /// Seconds of frames since the session began: the plots' and trails' clock.
    elapsed: f64,
    /// Which press of the pointer is held now, if one is (the shell counts presses): edits
    /// meanwhile are one drag, one plot marker.
    pub drag: Option<u64>,
}

impl Default for Cameras {
    fn default() -> Self {
        Self {
            list: vec![Camera::new(CameraId(1), "camera 1".into(), Rig::default())],
            selected: CameraId(1),
            next_id: 2,
            blend: BlendState { active: false, a: 0, b: 1, s: 0.0 },
            elapsed: 0.0,
            drag: None,
        }
    }
}

impl Cameras {
    /// Every camera, in the order they were added.
    #[must_use]
    pub fn all(&self) -> &[Camera] {
        &self.list
    }

    /// Every camera, to change.
    pub fn all_mut(&mut self) -> &mut [Camera] {
        &mut self.list
    }

    /// The camera with `id`.
    #[must_use]
    pub fn get(&self, id: CameraId) -> Option<&Camera> {
        self.list.iter().find(|c| c.id == id)
    }

    /// The camera with `id`, to change.
    pub fn get_mut(&mut self, id: CameraId) -> Option<&mut Camera> {
        self.list.iter_mut().find(|c| c.id == id)
    }

    /// The camera the panel edits and the main view shows.
    #[must_use]
    pub fn selected(&self) -> &Camera {
        self.get(self.selected).unwrap_or(&self.list[0])
    }

    /// The selected camera's id.
    #[must_use]
    pub fn selected_id(&self) -> CameraId {
        self.selected().id
    }

    /// Where the selected camera is in the list.
    #[must_use]
    pub fn selected_index(&self) -> usize {
        self.list.iter().position(|c| c.id == self.selected).unwrap_or(0)
    }

    /// The selected camera, to change (its name, its rig's pose; parameters through
    /// [`Cameras::edit_params`], which keeps the preset label and the blend right).
    pub fn selected_mut(&mut self) -> &mut Camera {
        let index = self.selected_index();
        &mut self.list[index]
    }

    /// Selects camera `id`; false (nothing changes) when there is none.
    pub fn select(&mut self, id: CameraId) -> bool {
        let found = self.get(id).is_some();
        if found {
            self.selected = id;
        }
        found
    }

    /// Selects the camera at `index` in view order, if there is one.
    pub fn select_index(&mut self, index: usize) {
        if let Some(id) = self.list.get(index).map(|c| c.id) {
            self.selected = id;
        }
    }

    /// Seconds of frames since the session began (the plots' clock).
    #[must_use]
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// Moves the plots' clock on by one frame.
    pub(crate) fn tick(&mut self, frame_dt: f64) -> f64 {
        if frame_dt.is_finite() && frame_dt > 0.0 {
            self.elapsed += frame_dt;
        }
        self.elapsed
    }

    /// Adds a camera with `params` where the scene starts the selected one, following the live
    /// input, and selects it.
    ///
    /// # Errors
    /// The session already holds [`MAX_CAMERAS`].
    pub fn add(&mut self, params: Params) -> Result<CameraId, String> {
        if self.list.len() >= MAX_CAMERAS {
            return Err(format!("a session holds at most {MAX_CAMERAS} cameras; remove one first"));
        }
        let id = self.new_id();
        let mut rig = self.selected().rig.clone();
        let _ = rig.stop_take(); // the copy does not record
        rig.params = params;
        rig.reset();
        self.list.push(Camera::new(id, format!("camera {}", id.0), rig));
        self.selected = id;
        Ok(id)
    }

    fn new_id(&mut self) -> CameraId {
        let id = CameraId(self.next_id);
        self.next_id += 1;
        id
    }

    /// Removes camera `id`; the selection moves to the first camera if it was selected.
    ///
    /// # Errors
    /// No such camera, or it is the last one.
    pub fn remove(&mut self, id: CameraId) -> Result<(), String> {
        if self.get(id).is_none() {
            return Err(format!("there is no camera {}", id.0));
        }
        if self.list.len() == 1 {
            return Err("the last camera cannot be removed".into());
        }
        self.list.retain(|c| c.id != id);
        if self.selected == id {
            self.selected = self.list[0].id;
        }
        Ok(())
    }

    /// Renames camera `id` (blank names are refused: every view needs a label).
    ///
    /// # Errors
    /// No such camera, or a blank name.
    pub fn rename(&mut self, id: CameraId, name: &str) -> Result<(), String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("a camera's name cannot be blank".into());
        }
        let camera = self.get_mut(id).ok_or_else(|| format!("there is no camera {}", id.0))?;
        camera.name = name.to_owned();
        Ok(())
    }

    /// Checks a comparison's views: 1..=[`MAX_CAMERAS`], each named.
    ///
    /// # Errors
    /// No views, too many, or a blank name.
    pub fn check_views(views: &[(String, Params)]) -> Result<(), String> {
        if views.is_empty() || views.len() > MAX_CAMERAS {
            return Err(format!("a comparison has 1 to {MAX_CAMERAS} views, not {}", views.len()));
        }
        if let Some(i) = views.iter().position(|(n, _)| n.trim().is_empty()) {
            return Err(format!("view {} needs a name", i + 1));
        }
        Ok(())
    }

    /// Replaces the cameras with one per checked view, each starting where the selected camera is
    /// now, at rest; the first is selected. The caller has stopped what records or plays.
    pub(crate) fn replace_with(&mut self, views: Vec<(String, Params)>) {
        let template = self.selected().rig.clone();
        let world = template.state_world();
        let now = self.elapsed;
        let mut cameras = Vec::with_capacity(views.len());
        for (name, params) in views {
            let id = self.new_id();
            let mut rig = template.clone();
            let _ = rig.stop_take();
            rig.params = params;
            rig.place(world.position, world.orientation);
            let mut c = Camera::new(id, name.trim().to_owned(), rig);
            c.history.mark(now, c.preset.unwrap_or("custom"));
            cameras.push(c);
        }
        self.selected = cameras[0].id;
        self.list = cameras;
    }

    /// Routes the live input to one camera or to all.
    pub fn route(&mut self, routing: Routing) {
        for c in &mut self.list {
            c.live = match routing {
                Routing::All => true,
                Routing::Only(id) => c.id == id,
            };
        }
    }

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

    /// Edits the selected camera's parameters in place (the panel): `edit` returns whether it
    /// changed anything; if so the camera is custom unless the edit landed on a preset, and the
    /// blend lets go.
    pub fn edit_params(&mut self, edit: impl FnOnce(&mut Params) -> bool) -> bool {
        let changed = edit(&mut self.selected_mut().rig.params);
        if changed {
            let preset = matching_preset(self.params());
            let (now, held) = (self.elapsed, self.drag);
            let camera = self.selected_mut();
            camera.preset = preset;
            camera.history.mark_once(now, preset.unwrap_or("custom"), held);
            self.blend.active = false;
        }
        changed
    }

    /// Applies preset `index` to the selected camera.
    pub fn apply_preset(&mut self, index: usize) {
        if let Some(p) = PRESETS.get(index) {
            let now = self.elapsed;
            self.selected_mut().set_params((p.build)(), Some(p.name), now);
            self.blend.active = false;
        }
    }

    /// Applies the preset after the selected camera's (or the first); its name.
    pub fn next_preset(&mut self) -> &'static str {
        let current = self.selected().preset.and_then(|n| PRESETS.iter().position(|p| p.name == n));
        let next = current.map_or(0, |i| (i + 1) % PRESETS.len());
        self.apply_preset(next);
        PRESETS[next].name
    }

    /// Sets the selected camera's parameters from the blend.
    pub fn apply_blend(&mut self) {
        let (a, b) = (PRESETS.get(self.blend.a), PRESETS.get(self.blend.b));
        if let (Some(a), Some(b)) = (a, b) {
            let (a, b) = ((a.build)(), (b.build)());
            let params = blend(&a, &b, physcam_dynamics::felt_fraction(&a, &b, self.blend.s));
            let preset = matching_preset(&params);
            let (now, held) = (self.elapsed, self.drag);
            let camera = self.selected_mut();
            camera.rig.params = params;
            camera.preset = preset;
            camera.history.mark_once(now, "blend", held);
            self.blend.active = true;
        }
    }

    /// Puts the selected camera back where the scene started it.
    pub fn reset_selected(&mut self) {
        self.selected_mut().rig.reset();
    }

    /// Puts every camera back where the scene started it, its trail cleared.
    pub fn reset_all(&mut self) {
        for c in &mut self.list {
            c.rig.reset();
            c.trail.clear();
        }
    }

    /// Puts every camera at `position` (world m) with `orientation`, at rest, trails cleared.
    pub fn place_all(&mut self, position: glam::DVec3, orientation: glam::DQuat) {
        for c in &mut self.list {
            c.rig.place(position, orientation);
            c.trail.clear();
        }
    }
}
