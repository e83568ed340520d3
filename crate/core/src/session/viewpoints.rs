//! The viewpoints sub-state: the scene's own viewpoints (its glTF cameras) then the user's
//! bookmarks, the one the cameras last jumped to, and the overview shown beside the views.

use glam::{DQuat, DVec3};

use crate::camera::FOV_Y;
use crate::overview::Overview;
use crate::session::cameras::Cameras;
use crate::viewpoint::Viewpoint;

/// The viewpoints of a session.
#[derive(Default)]
pub struct Viewpoints {
    pub(crate) list: Vec<Viewpoint>,
    /// The viewpoint the cameras last jumped to (a share link carries it).
    pub(crate) current: Option<Viewpoint>,
    /// The overview shown with the camera views.
    pub overview: Overview,
}

impl Viewpoints {
    /// The scene's viewpoints, then the user's bookmarks for it.
    #[must_use]
    pub fn all(&self) -> &[Viewpoint] {
        &self.list
    }

    /// The viewpoint the cameras last jumped to (the share link carries it).
    #[must_use]
    pub fn current(&self) -> Option<&Viewpoint> {
        self.current.as_ref()
    }

    /// The viewpoint `name`.
    ///
    /// # Errors
    /// No viewpoint of that name (the message lists those there are).
    pub fn find(&self, name: &str) -> Result<Viewpoint, String> {
        self.list.iter().find(|v| v.name == name).cloned().ok_or_else(|| {
            let names: Vec<&str> = self.list.iter().map(|v| v.name.as_str()).collect();
            format!("there is no viewpoint “{name}” (there are: {})", names.join(", "))
        })
    }

    /// Where the overview looks from (world m) and its orientation, if it is on: from above,
    /// framing every camera and trail and the points in `also` (a room's flying students; at
    /// least a few metres of rig size across), or behind and above the selected camera, level,
    /// following it.
    #[must_use]
    pub fn overview_pose(&self, cameras: &Cameras, also: &[DVec3]) -> Option<(DVec3, DQuat)> {
        let scale = cameras.selected().rig.scale();
        match self.overview {
            Overview::Off => None,
            Overview::TopDown => {
                let mut min = DVec3::splat(f64::INFINITY);
                let mut max = DVec3::splat(f64::NEG_INFINITY);
                for c in cameras.all() {
                    let p = c.rig.display_world().position;
                    for q in c.trail.iter().map(|(_, q)| q).chain(std::iter::once(p)) {
                        min = min.min(q);
                        max = max.max(q);
                    }
                }
                for &q in also.iter().filter(|q| q.is_finite()) {
                    min = min.min(q);
                    max = max.max(q);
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
                let s = cameras.selected().rig.display_world();
                let forward = s.orientation * DVec3::NEG_Z;
                let flat = DVec3::new(forward.x, 0.0, forward.z).try_normalize().unwrap_or(DVec3::NEG_Z);
                let d = 0.5 * scale;
                let eye = s.position - flat * d + DVec3::Y * (0.35 * d);
                Some((eye, crate::rig::look_at(eye, s.position + flat * (0.3 * d))))
            }
        }
    }
}
