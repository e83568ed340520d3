//! The app's CPU time per frame: the median and the longest of the last 120 frames, as
//! `stats().frameMs` and `stats().frameMaxMs` report.

use std::collections::VecDeque;

/// Recent frame times.
#[derive(Debug, Default)]
pub struct FrameTimes {
    samples: VecDeque<f64>,
    median_ms: f64,
    longest_ms: f64,
    frames: u64,
}

impl FrameTimes {
    /// Two seconds at 60 Hz; also few enough that a software GPU (~4 frames a second) fills the
    /// window within a measurement's patience (`cargo xtask measure`).
    const KEPT: usize = 120;

    /// Adds one frame's time; the median is refreshed every 10 frames (sorting 120 values each
    /// frame would cost more than it tells).
    pub fn push(&mut self, ms: f64) {
        self.frames += 1;
        self.samples.push_back(ms);
        if self.samples.len() > Self::KEPT {
            self.samples.pop_front();
        }
        if self.frames.is_multiple_of(10) {
            let mut v: Vec<f64> = self.samples.iter().copied().collect();
            v.sort_by(f64::total_cmp);
            self.median_ms = v.get(v.len() / 2).copied().unwrap_or(0.0);
        }
        self.longest_ms = self.samples.iter().copied().fold(0.0, f64::max);
    }

    /// The median, ms.
    #[must_use]
    pub fn median_ms(&self) -> f64 {
        self.median_ms
    }

    /// The longest of the kept frames, ms (a load's slowest frame, while it is within the window).
    #[must_use]
    pub fn longest_ms(&self) -> f64 {
        self.longest_ms
    }

    /// The kept frame times, oldest first, ms.
    pub fn recent(&self) -> impl Iterator<Item = f64> + '_ {
        self.samples.iter().copied()
    }

    /// How many frame times the median is taken over.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.samples.len()
    }
}

/// Milliseconds from a monotonic clock (`performance.now()` on the web).
#[must_use]
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        web_sys::window().and_then(|w| w.performance()).map_or(0.0, |p| p.now())
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START.get_or_init(std::time::Instant::now).elapsed().as_secs_f64() * 1000.0
    }
}
