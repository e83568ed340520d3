//! What the physics asks of a scene: the distance to its geometry (for the viscosity field, §4)
//! and the height of its ground (for the floor).

use glam::DVec3;

/// The distance from a point to the scene's geometry, for parameter fields (§4).
pub trait DistanceField {
    /// Distance in metres from `point` (world) to the nearest scene surface; `f64::INFINITY` if none.
    fn distance(&self, point: DVec3) -> f64;

    /// The height (world y, m) of the scene's ground, where it has one: the floor of
    /// [`crate::Params::floor`]. `None`: no ground, no floor.
    fn ground(&self) -> Option<f64> {
        None
    }
}

/// A scene with nothing in it.
#[derive(Clone, Copy, Debug, Default)]
pub struct EmptyScene;

impl DistanceField for EmptyScene {
    fn distance(&self, _point: DVec3) -> f64 {
        f64::INFINITY
    }
}

impl<F: Fn(DVec3) -> f64> DistanceField for F {
    fn distance(&self, point: DVec3) -> f64 {
        self(point)
    }
}

/// A scene's distance query seen at another scale: the viewer runs the physics in *rig units*
/// (world ÷ `scale`), so distances are measured in the world and divided by the scale.
pub struct ScaledField<'a> {
    /// The scene, in world metres.
    pub scene: &'a dyn DistanceField,
    /// World metres per rig metre.
    pub scale: f64,
}

impl DistanceField for ScaledField<'_> {
    fn distance(&self, point: DVec3) -> f64 {
        self.scene.distance(point * self.scale) / self.scale
    }

    fn ground(&self) -> Option<f64> {
        self.scene.ground().map(|g| g / self.scale)
    }
}
