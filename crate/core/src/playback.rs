//! A take on the timeline: played back (with play/pause, scrubbing, speed and loop) or
//! re-recorded, some channels from the live input and the rest from the take.

use physcam_dynamics::take::{Channels, Overdub, Player, Take};
use physcam_dynamics::{CameraState, DistanceField, Drive};

use crate::camera::CameraId;

/// Slowest and fastest playback.
pub const SPEEDS: std::ops::RangeInclusive<f64> = 0.25..=4.0;

/// What the timeline does.
#[derive(Clone, Debug)]
enum Mode {
    /// Plays the take.
    Play(Box<Player>),
    /// Re-records channels over it.
    Overdub(Box<Overdub>),
}

/// A take on the timeline of one camera.
#[derive(Clone, Debug)]
pub struct Playback {
    /// The take (for a re-recording, the one underneath).
    pub take: Take,
    /// The camera that shows it.
    pub camera: CameraId,
    /// Seconds from the take's start.
    pub time: f64,
    /// Playback speed, 0.25–4.
    pub speed: f64,
    /// Start over at the end.
    pub looping: bool,
    /// Stopped on the current time.
    pub paused: bool,
    mode: Mode,
}

/// How a frame of the timeline ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Tick {
    /// Still going.
    Running,
    /// A playback reached the end (not looping).
    Ended,
    /// A re-recording reached the end: the new take.
    Recorded(Box<Take>),
}

impl Playback {
    /// Plays `take` on `camera` from its start; its kept states are prepared in `scene` (rig
    /// units).
    #[must_use]
    pub fn play(take: Take, camera: CameraId, speed: f64, looping: bool, scene: &dyn DistanceField) -> Self {
        let mut player = Player::new(&take);
        player.prepare(&take, scene);
        Self { take, camera, time: 0.0, speed: clamp_speed(speed), looping, paused: false, mode: Mode::Play(Box::new(player)) }
    }

    /// Re-records `channels` of `take` on `camera` with `params`, from its start.
    #[must_use]
    pub fn overdub(take: Take, camera: CameraId, channels: Channels, params: &physcam_dynamics::Params, scene: &dyn DistanceField) -> Self {
        let mut p = Self::play(take, camera, 1.0, false, scene);
        p.mode = Mode::Overdub(Box::new(Overdub::new(&p.take, channels, params)));
        p
    }

    /// Whether it is re-recording, and which channels.
    #[must_use]
    pub fn overdub_channels(&self) -> Option<Channels> {
        match &self.mode {
            Mode::Overdub(o) => o.take.layers.last().map(|l| l.channels),
            Mode::Play(_) => None,
        }
    }

    /// The take's length, s.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.player().time_at(self.take.steps.count())
    }

    fn player(&self) -> &Player {
        match &self.mode {
            Mode::Play(p) => p,
            Mode::Overdub(o) => &o.player,
        }
    }

    /// The step shown.
    #[must_use]
    pub fn step(&self) -> u64 {
        self.player().step()
    }

    /// The camera's state now (rig units at the take's scale).
    #[must_use]
    pub fn state(&self) -> &CameraState {
        self.player().state()
    }

    /// The drive the top layer applies at the step shown (what the plots show).
    #[must_use]
    pub fn drive(&self) -> Drive {
        let k = self.step().saturating_sub(1);
        match &self.mode {
            Mode::Play(_) => self.take.layers.last().map_or(Drive::IDLE, |l| l.drive_at(k)),
            Mode::Overdub(o) => o.take.layers.last().map_or(Drive::IDLE, |l| l.drive_at(k)),
        }
    }

    /// The last step at or before `t` (a step within a nanosecond of it counts: frame times and
    /// step times are sums of different numbers).
    fn step_at(&self, t: f64) -> u64 {
        self.player().step_at(t + 1e-9)
    }

    /// Goes to `t` seconds (clamped to the take); a re-recording cannot seek.
    pub fn seek(&mut self, t: f64, scene: &dyn DistanceField) {
        if matches!(self.mode, Mode::Overdub(_)) {
            return;
        }
        self.time = if t.is_finite() { t.clamp(0.0, self.duration()) } else { 0.0 };
        let k = self.step_at(self.time);
        if let Mode::Play(p) = &mut self.mode {
            p.seek(&self.take, scene, k);
        }
    }

    /// Sets the speed (clamped to [`SPEEDS`]).
    pub fn set_speed(&mut self, speed: f64) {
        self.speed = clamp_speed(speed);
    }

    /// Advances the timeline one displayed frame of `frame_dt` s; `live` drives a re-recording.
    pub fn advance(&mut self, frame_dt: f64, live: &Drive, scene: &dyn DistanceField) -> Tick {
        if self.paused || frame_dt.is_nan() || frame_dt <= 0.0 {
            return Tick::Running;
        }
        let end = self.duration();
        let mut t = self.time + frame_dt.min(physcam_dynamics::MAX_FRAME) * self.speed;
        let mut ended = false;
        if t >= end {
            if self.looping && matches!(self.mode, Mode::Play(_)) && end > 0.0 {
                t = 0.0;
            } else {
                t = end;
                ended = true;
            }
        }
        self.time = t;
        let k = self.step_at(t);
        match &mut self.mode {
            Mode::Play(p) => {
                p.seek(&self.take, scene, k);
                if ended { Tick::Ended } else { Tick::Running }
            }
            Mode::Overdub(o) => {
                while o.player.step() < k {
                    o.step(live, scene);
                }
                if o.at_end() { Tick::Recorded(Box::new(self.finish_overdub(scene).expect("re-recording"))) } else { Tick::Running }
            }
        }
    }

    /// Ends a re-recording where it is (the rest of the pass idle): the new take.
    pub fn finish_overdub(&mut self, scene: &dyn DistanceField) -> Option<Take> {
        let Mode::Overdub(o) = &self.mode else { return None };
        let take = (**o).clone().finish(scene);
        let mut player = Player::new(&take);
        player.prepare(&take, scene);
        player.seek(&take, scene, self.step_at(self.time));
        self.take = take.clone();
        self.mode = Mode::Play(Box::new(player));
        self.paused = true;
        Some(take)
    }
}

fn clamp_speed(speed: f64) -> f64 {
    if speed.is_finite() { speed.clamp(*SPEEDS.start(), *SPEEDS.end()) } else { 1.0 }
}
