//! What the window shows: how the camera views and the overview share it, the overview's kind,
//! named viewpoints, and each camera's trail. Browser-free, so the layout is tested natively.

use std::collections::VecDeque;

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// The overview: every camera drawn as a frustum with its trail, seen from outside.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Overview {
    /// Not shown.
    #[default]
    Off,
    /// From above the scene, looking down.
    TopDown,
    /// Behind and above the selected camera, following it.
    Chase,
}

impl Overview {
    /// Every kind, in the order the panel offers them.
    pub const ALL: [Overview; 3] = [Overview::Off, Overview::TopDown, Overview::Chase];

    /// Its name in the panel.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Overview::Off => "off",
            Overview::TopDown => "from above",
            Overview::Chase => "chase",
        }
    }
}

/// A pane of the window, as fractions of its width and height from the top left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pane {
    /// Left edge, 0..1.
    pub x: f32,
    /// Top edge, 0..1.
    pub y: f32,
    /// Width, 0..1.
    pub w: f32,
    /// Height, 0..1.
    pub h: f32,
}

/// The aspect (width / height) panes aim for: a little wider than square, like a camera's view.
const PANE_ASPECT: f32 = 4.0 / 3.0;

/// `n` panes (1..=5: up to four cameras and the overview) tiled over a window of `aspect`
/// (width / height): a grid whose panes come closest to [`PANE_ASPECT`] — two side by side in a
/// wide window, three in a row, four 2 × 2 —, with a short last row stretched to the full width.
/// In reading order; no pane overlaps another and together they cover the window.
#[must_use]
pub fn grid(n: usize, aspect: f32) -> Vec<Pane> {
    let n = n.max(1);
    let aspect = if aspect.is_finite() && aspect > 0.0 { aspect } else { 1.0 };
    let cost = |a: f32| (a / PANE_ASPECT).ln().abs();
    let mut best = (f32::INFINITY, 1);
    for cols in 1..=n {
        let rows = n.div_ceil(cols);
        if cols * rows - n >= cols {
            continue; // an empty row
        }
        let last = n - cols * (rows - 1);
        // The worst pane decides: a full row's or the stretched last row's.
        let worst = cost(aspect * rows as f32 / cols as f32).max(cost(aspect * rows as f32 / last as f32));
        if worst < best.0 - 1e-6 {
            best = (worst, cols);
        }
    }
    let cols = best.1;
    let rows = n.div_ceil(cols);
    let h = 1.0 / rows as f32;
    let mut panes = Vec::with_capacity(n);
    for r in 0..rows {
        let in_row = if r + 1 == rows { n - cols * (rows - 1) } else { cols };
        let w = 1.0 / in_row as f32;
        for c in 0..in_row {
            panes.push(Pane { x: c as f32 * w, y: r as f32 * h, w, h });
        }
    }
    panes
}

/// A named pose to look from, in world metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

/// Where a camera has been over the last seconds, in world metres (the overview draws it).
#[derive(Clone, Debug)]
pub struct Trail {
    window_s: f64,
    points: VecDeque<(f64, DVec3)>,
}

impl Default for Trail {
    fn default() -> Self {
        Self::new(20.0)
    }
}

impl Trail {
    /// An empty trail keeping `window_s` seconds.
    #[must_use]
    pub fn new(window_s: f64) -> Self {
        Self { window_s, points: VecDeque::new() }
    }

    /// Seconds kept.
    #[must_use]
    pub fn window(&self) -> f64 {
        self.window_s
    }

    /// Keeps `window_s` seconds from now on (older points go at the next push).
    pub fn set_window(&mut self, window_s: f64) {
        self.window_s = if window_s.is_finite() { window_s.clamp(1.0, 600.0) } else { 20.0 };
    }

    /// Adds the camera's position at session time `t`; drops points older than the window. A
    /// point closer than 1 mm to the last one only moves its time (a camera at rest adds nothing).
    pub fn push(&mut self, t: f64, position: DVec3) {
        if !position.is_finite() {
            return;
        }
        let several = self.points.len() > 1;
        match self.points.back_mut() {
            Some(last) if several && last.1.distance(position) < 1e-3 => last.0 = t,
            _ => self.points.push_back((t, position)),
        }
        while self.points.front().is_some_and(|(ft, _)| *ft < t - self.window_s) && self.points.len() > 1 {
            self.points.pop_front();
        }
    }

    /// The points, oldest first, with their times.
    pub fn iter(&self) -> impl Iterator<Item = &(f64, DVec3)> {
        self.points.iter()
    }

    /// Number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Forgets the trail (the camera jumped).
    pub fn clear(&mut self) {
        self.points.clear();
    }
}
