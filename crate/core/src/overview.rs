//! The overview beside the camera views: its kind, and each camera's trail that it draws.

use std::collections::VecDeque;

use glam::DVec3;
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

/// Where a camera has been over the last seconds, in world metres (the overview draws it).
#[derive(Clone, Debug)]
pub struct Trail {
    window_s: f64,
    /// Time, position, and whether the camera jumped to it (no line from the point before).
    points: VecDeque<(f64, DVec3, bool)>,
    /// The next point starts a new run.
    broken: bool,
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
        Self { window_s, points: VecDeque::new(), broken: false }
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
        let jump = std::mem::take(&mut self.broken);
        match self.points.back_mut() {
            Some(last) if several && !jump && last.1.distance(position) < 1e-3 => last.0 = t,
            _ => self.points.push_back((t, position, jump)),
        }
        while self.points.front().is_some_and(|(ft, _, _)| *ft < t - self.window_s) && self.points.len() > 1 {
            self.points.pop_front();
        }
    }

    /// The points, oldest first, with their times.
    pub fn iter(&self) -> impl Iterator<Item = (f64, DVec3)> + '_ {
        self.points.iter().map(|&(t, p, _)| (t, p))
    }

    /// The next point is where the camera was put, not where it moved: no line joins it to the
    /// one before.
    pub fn break_here(&mut self) {
        self.broken = true;
    }

    /// The points as the overview draws them: runs of continuous motion, oldest first.
    #[must_use]
    pub fn runs(&self) -> Vec<Vec<(f64, DVec3)>> {
        let mut runs: Vec<Vec<(f64, DVec3)>> = Vec::new();
        for &(t, p, jump) in &self.points {
            match runs.last_mut() {
                Some(run) if !jump => run.push((t, p)),
                _ => runs.push(vec![(t, p)]),
            }
        }
        runs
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
        self.broken = false;
    }
}
