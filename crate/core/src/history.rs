//! A ring of recent samples for the panel's plots.

use std::collections::VecDeque;

/// One moment of the camera and its input.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Input force, N, body frame.
    pub force: [f64; 3],
    /// Input torque, N·m, body frame.
    pub torque: [f64; 3],
    /// Velocity in the body frame, world m/s.
    pub velocity: [f64; 3],
    /// Speed, world m/s.
    pub speed: f64,
    /// The springs' force on each static rail, `−(k x + c v)` (eq. 2), N (felt at the reference
    /// scene size); 0 on a dynamic rail.
    pub spring: [f64; 3],
    /// Viscous friction on each dynamic rail, `−k_vd v` (eq. 3; × the brake while braking), N; 0
    /// on a static rail.
    pub friction: [f64; 3],
    /// The springs' deflection on each static rail (how far from the rest point X₀), world m.
    pub deflection: [f64; 3],
    /// Angular velocity, body frame, rad/s.
    pub angular_velocity: [f64; 3],
    /// Static axes mask (bits 0–2 linear, 3–5 angular).
    pub static_mask: u8,
    /// The camera was put here (a seek, a take's loop, a reset, a viewpoint) rather than moving
    /// here: a plot's line is not drawn from the sample before.
    pub jump: bool,
}

/// The last `window_s` seconds of samples, and the moments the parameters changed.
#[derive(Clone, Debug)]
pub struct History {
    window_s: f64,
    samples: VecDeque<Sample>,
    markers: VecDeque<(f64, String)>,
    /// The last edit [`History::mark_once`] saw, marked or not: when and to what.
    last_edit: Option<(f64, String, Option<u64>)>,
}

impl History {
    /// An empty history keeping `window_s` seconds.
    #[must_use]
    pub fn new(window_s: f64) -> Self {
        Self { window_s, samples: VecDeque::new(), markers: VecDeque::new(), last_edit: None }
    }

    /// Adds a sample; drops the ones older than the window; a time going backwards (a reset)
    /// starts over.
    pub fn push(&mut self, s: Sample) {
        if self.samples.back().is_some_and(|last| s.t < last.t) {
            self.samples.clear();
        }
        self.samples.push_back(s);
        while self.samples.front().is_some_and(|f| f.t < s.t - self.window_s) {
            self.samples.pop_front();
        }
        while self.markers.front().is_some_and(|(t, _)| *t < s.t - self.window_s) {
            self.markers.pop_front();
        }
    }

    /// Marks session time `t` with `label` (the parameters changed to it).
    pub fn mark(&mut self, t: f64, label: impl Into<String>) {
        self.markers.push_back((t, label.into()));
    }

    /// Marks `t` with `label` once per edit: a slider drag edits every frame, for as long as it
    /// lasts, and is one mark where it began. `drag`: which press of the pointer this edit belongs
    /// to while it is held (the shell counts presses), so one drag is one mark however slow its
    /// frames; without one, an edit to the same label within a second of the last (keys, typed
    /// values) continues it.
    pub fn mark_once(&mut self, t: f64, label: &str, drag: Option<u64>) {
        let continues = self.last_edit.as_ref().is_some_and(|(last, l, last_drag)| {
            l == label
                && match drag {
                    Some(press) => *last_drag == Some(press),
                    None => t - last < 1.0,
                }
        });
        if !continues {
            self.mark(t, label);
        }
        self.last_edit = Some((t, label.to_owned(), drag));
    }

    /// The marks still in the window, oldest first.
    pub fn markers(&self) -> impl Iterator<Item = &(f64, String)> {
        self.markers.iter()
    }

    /// The samples, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter()
    }

    /// The samples as the plots draw them: runs of continuous motion, split where the camera
    /// jumped, oldest first.
    #[must_use]
    pub fn runs(&self) -> Vec<Vec<Sample>> {
        split_at_jumps(self.samples.iter().copied())
    }

    /// Number of samples held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Forgets everything.
    pub fn clear(&mut self) {
        self.samples.clear();
        self.markers.clear();
    }
}

/// `samples` split into runs of continuous motion: a new run at each sample marked as a jump.
pub fn split_at_jumps(samples: impl IntoIterator<Item = Sample>) -> Vec<Vec<Sample>> {
    let mut runs: Vec<Vec<Sample>> = Vec::new();
    for s in samples {
        match runs.last_mut() {
            Some(run) if !s.jump => run.push(s),
            _ => runs.push(vec![s]),
        }
    }
    runs
}
