//! The session's operations on viewpoints, which cross concerns: a bookmark is the selected
//! camera's pose, kept in the library for the scene shown; a jump moves every camera.

use super::Session;
use crate::messages::Level;
use crate::viewpoint::Viewpoint;

impl Session {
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
        if self.viewpoints.all().iter().any(|v| v.from_scene && v.name == name) {
            return Err(format!("“{name}” is one of the scene's own viewpoints; choose another name"));
        }
        let s = self.cameras.selected().rig.state_world();
        let v = Viewpoint::new(name, s.position, s.orientation, false);
        self.viewpoints.list.retain(|w| w.name != name);
        self.viewpoints.list.push(v);
        self.library.store_bookmarks(&self.world.name, self.viewpoints.all());
        self.post(Level::Info, format!("viewpoint “{name}” saved"));
        Ok(())
    }

    /// Removes the user's bookmark `name` (the scene's own viewpoints stay).
    pub fn delete_viewpoint(&mut self, name: &str) {
        self.viewpoints.list.retain(|v| v.from_scene || v.name != name);
        self.library.store_bookmarks(&self.world.name, self.viewpoints.all());
    }

    /// Puts every camera at viewpoint `name`, at rest (they are compared from one place).
    ///
    /// # Errors
    /// No viewpoint of that name.
    pub fn go_to_viewpoint(&mut self, name: &str) -> Result<(), String> {
        let v = self.viewpoints.find(name)?;
        self.place_all(&v);
        self.viewpoints.current = Some(v);
        Ok(())
    }

    pub(crate) fn place_all(&mut self, v: &Viewpoint) {
        self.stop_playback();
        self.cameras.place_all(v.position(), v.orientation());
    }

    /// Where the overview looks from (world m) and its orientation, if it is on: from above it
    /// frames the lecturer's flying students too.
    #[must_use]
    pub fn overview_pose(&self) -> Option<(glam::DVec3, glam::DQuat)> {
        let class: Vec<glam::DVec3> = self.class_cameras().iter().map(|c| glam::DVec3::from_array(c.position)).collect();
        self.viewpoints.overview_pose(&self.cameras, &class)
    }
}
