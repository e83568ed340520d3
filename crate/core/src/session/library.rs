//! The library sub-state: the one owner of the session's [`Storage`] — saved parameter sets,
//! device calibrations, viewpoint bookmarks and the autosaved share fragment.

use std::collections::BTreeMap;

use physcam_dynamics::Params;
use serde_json::Value;

use crate::share::Shared;
use crate::storage::{Storage, keys};
use crate::viewpoint::Viewpoint;

/// What a session keeps across page loads.
pub struct Library {
    storage: Box<dyn Storage>,
    saved_sets: BTreeMap<String, Value>,
    /// What the address bar and the autosave hold now.
    last_shared: Option<Shared>,
}

impl Library {
    /// A library over `storage`, its saved sets read.
    #[must_use]
    pub fn new(storage: Box<dyn Storage>) -> Self {
        let mut library = Self { storage, saved_sets: BTreeMap::new(), last_shared: None };
        if let Some(Value::Object(map)) = library.read(keys::SETS) {
            library.saved_sets = map.into_iter().collect();
        }
        library
    }

    /// The value stored under `key`, if it is JSON of the type asked for.
    #[must_use]
    pub fn read<T: serde::de::DeserializeOwned>(&self, key: &str) -> Option<T> {
        self.storage.get(key).and_then(|t| serde_json::from_str(&t).ok())
    }

    /// Stores `value` as JSON under `key`.
    pub fn write<T: serde::Serialize>(&self, key: &str, value: &T) {
        if let Ok(text) = serde_json::to_string(value) {
            self.storage.set(key, &text);
        }
    }

    /// The names of the saved sets, sorted.
    pub fn saved_set_names(&self) -> impl Iterator<Item = &String> {
        self.saved_sets.keys()
    }

    /// Saves `params` as `name` (replacing a set of that name); the name as saved.
    ///
    /// # Errors
    /// A blank name.
    pub fn save_set(&mut self, name: &str, params: &Params) -> Result<String, String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("a saved set needs a name".into());
        }
        self.saved_sets.insert(name.to_owned(), params.to_value());
        self.store_sets();
        Ok(name.to_owned())
    }

    /// The saved set `name`.
    ///
    /// # Errors
    /// No such set, or it no longer validates.
    pub fn saved_set(&self, name: &str) -> Result<Params, String> {
        let doc = self.saved_sets.get(name).ok_or_else(|| format!("there is no saved set “{name}”"))?;
        Params::from_value(doc).map_err(|e| format!("saved set “{name}” is invalid: {e}"))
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

    /// The user's bookmarks for the scene `scene`, those that still check.
    #[must_use]
    pub fn bookmarks(&self, scene: &str) -> Vec<Viewpoint> {
        let all: BTreeMap<String, Vec<Viewpoint>> = self.read(keys::VIEWPOINTS).unwrap_or_default();
        all.get(scene).cloned().unwrap_or_default().into_iter().filter(|v| v.check().is_ok()).collect()
    }

    /// Stores the user's bookmarks for the scene `scene` (the scene's own viewpoints are left out).
    pub fn store_bookmarks(&self, scene: &str, viewpoints: &[Viewpoint]) {
        let mut all: BTreeMap<String, Vec<Viewpoint>> = self.read(keys::VIEWPOINTS).unwrap_or_default();
        all.insert(scene.to_owned(), viewpoints.iter().filter(|v| !v.from_scene).cloned().collect());
        self.write(keys::VIEWPOINTS, &all);
    }

    /// The last session's autosaved share fragment.
    #[must_use]
    pub fn autosaved(&self) -> Option<String> {
        self.storage.get(keys::LAST)
    }

    /// The fragment of `shared` when it differs from the one last autosaved (and autosaves it).
    pub fn autosave(&mut self, shared: Shared) -> Option<String> {
        if self.last_shared.as_ref() == Some(&shared) {
            return None;
        }
        let fragment = shared.to_fragment();
        self.storage.set(keys::LAST, &fragment);
        self.last_shared = Some(shared);
        Some(fragment)
    }
}
