//! The session's operations on what is shared and saved, which cross concerns: a share link
//! carries the cameras, the overview, the viewpoint, the gains, the scene and the lesson; saved
//! sets hold the selected camera's parameters.

use super::Session;
use crate::messages::Level;
use crate::share::{Shared, SharedView, escape};

impl Session {
    /// What a share link carries: the selected camera's parameters (every camera's, in a
    /// comparison), the overview, the viewpoint jumped to, the gains and the scene URL.
    #[must_use]
    pub fn shared(&self) -> Shared {
        let all = self.cameras.all();
        let views = if all.len() > 1 {
            all.iter().map(|c| SharedView { name: c.name.clone(), params: c.rig.params.clone() }).collect()
        } else {
            Vec::new()
        };
        Shared {
            params: self.cameras.params().clone(),
            gains: self.live.gains,
            scene: self.world.url.clone(),
            views,
            selected: self.cameras.selected_index(),
            overview: self.viewpoints.overview,
            viewpoint: self.viewpoints.current().cloned(),
        }
    }

    /// The share link for the page at `page_url` (without fragment); with an open lesson that
    /// came from a URL (or is the built-in one), it opens that lesson at the step shown.
    #[must_use]
    pub fn share_url(&self, page_url: &str) -> String {
        let mut link = format!("{page_url}#{}", self.shared().to_fragment());
        if let (Some(source), Some((_, step))) = (self.classroom.source(), self.classroom.lesson()) {
            link.push_str(&format!("&lesson={}&step={}", escape(source), step + 1));
        }
        link
    }

    /// The share fragment when it changed since the last call (and autosaves it then), else `None`:
    /// the address bar and the autosave are written only when something shared changes.
    pub fn changed_fragment(&mut self) -> Option<String> {
        let shared = self.shared();
        self.library.autosave(shared)
    }

    /// Imports a parameter document for the selected camera; a bad one leaves the parameters and
    /// posts why.
    pub fn import_params(&mut self, text: &str) {
        match physcam_dynamics::Params::from_json(text) {
            Ok(p) => {
                self.cameras.set_params(p);
                self.post(Level::Info, "parameters imported");
            }
            Err(e) => self.post(Level::Error, format!("import refused: {e}")),
        }
    }

    /// Saves the selected camera's parameters as `name` (replacing a set of that name).
    ///
    /// # Errors
    /// A blank name.
    pub fn save_set(&mut self, name: &str) -> Result<(), String> {
        let name = self.library.save_set(name, self.cameras.params())?;
        self.post(Level::Info, format!("saved “{name}”"));
        Ok(())
    }

    /// Loads the saved set `name` into the selected camera.
    ///
    /// # Errors
    /// No such set, or it no longer validates (the parameters stay).
    pub fn load_set(&mut self, name: &str) -> Result<(), String> {
        let params = self.library.saved_set(name)?;
        self.cameras.set_params(params);
        Ok(())
    }
}
