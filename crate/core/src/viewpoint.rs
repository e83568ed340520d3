//! A named pose to look from: the scene's own (its glTF cameras) or a user's bookmark.

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// A named pose to look from, in world metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ts_rs::TS)]
pub struct Viewpoint {
    /// Its name.
    pub name: String,
    /// Where, world m.
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`, body → world.
    pub orientation: [f64; 4],
    /// Whether it came with the scene (a glTF camera) rather than saved by the user.
    #[serde(default)]
    pub from_scene: bool,
}

impl Viewpoint {
    /// A viewpoint at `position` with `orientation`.
    #[must_use]
    pub fn new(name: impl Into<String>, position: DVec3, orientation: DQuat, from_scene: bool) -> Self {
        let q = orientation.normalize();
        Self { name: name.into(), position: position.to_array(), orientation: [q.w, q.x, q.y, q.z], from_scene }
    }

    /// The position.
    #[must_use]
    pub fn position(&self) -> DVec3 {
        DVec3::from_array(self.position)
    }

    /// The orientation (normalised; identity when it is not a rotation).
    #[must_use]
    pub fn orientation(&self) -> DQuat {
        let [w, x, y, z] = self.orientation;
        let q = DQuat::from_xyzw(x, y, z, w);
        if q.is_finite() && q.length() > 1e-6 { q.normalize() } else { DQuat::IDENTITY }
    }

    /// Whether it is a place: finite numbers and a name.
    ///
    /// # Errors
    /// What is wrong, in a sentence.
    pub fn check(&self) -> Result<(), String> {
        if self.name.trim().is_empty() {
            return Err("a viewpoint needs a name".into());
        }
        if !self.position.iter().chain(&self.orientation).all(|v| v.is_finite()) {
            return Err(format!("the viewpoint “{}” has a position or orientation that is not finite numbers", self.name));
        }
        if DQuat::from_array(self.orientation).length() < 1e-6 {
            return Err(format!("the viewpoint “{}” has a zero orientation", self.name));
        }
        Ok(())
    }
}
