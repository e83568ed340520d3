//! Recording: the first pass, and a re-recording of some channels over a take.

use super::*;

/// A first pass being recorded: the start, every step's length and the drives as they change.
/// Feed it each physics step before it is taken ([`crate::FixedStepper::advance`]'s `on_step`).
#[derive(Clone, Debug)]
pub struct Recorder {
    start: CameraState,
    params: Params,
    dts: Vec<f64>,
    drives: DriveTimeline<u64>,
}

impl Recorder {
    /// Starts at `start` (made +0 where −0: start the live camera from [`Recorder::start`] too)
    /// with `params`.
    #[must_use]
    pub fn new(start: &CameraState, params: &Params) -> Self {
        Self { start: plus_zero_state(start), params: params.clone(), dts: Vec::new(), drives: DriveTimeline::new() }
    }

    /// The state it starts from.
    #[must_use]
    pub fn start(&self) -> &CameraState {
        &self.start
    }

    /// The parameters it records under (a change ends the take).
    #[must_use]
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Steps recorded.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.dts.len() as u64
    }

    /// Seconds recorded.
    #[must_use]
    pub fn seconds(&self) -> f64 {
        self.dts.iter().sum()
    }

    /// Records one step of `dt` seconds under `drive` (made +0 where −0, as the document keeps it:
    /// step with [`plus_zero_drive`] too).
    pub fn step(&mut self, dt: f64, drive: &Drive) {
        let drive = plus_zero_drive(drive);
        let k = self.dts.len() as u64;
        self.drives.record(k, drive);
        self.dts.push(dt);
    }

    /// The take: its path replayed from the start in `field_scene` (rig units), sampled about 30
    /// times a second.
    #[must_use]
    pub fn finish(self, name: String, gains: BTreeMap<String, f64>, scene: SceneRef, field_scene: &dyn DistanceField) -> Take {
        let first = self.dts.first().copied().unwrap_or(crate::DEFAULT_STEP);
        let steps = if self.dts.iter().all(|&d| d.to_bits() == first.to_bits()) {
            Steps::Constant { dt: first, count: self.dts.len() as u64 }
        } else {
            Steps::Each(self.dts)
        };
        let every = ((1.0 / 30.0) / first).round().max(1.0) as u64;
        let layers = vec![Layer { channels: Channels::ALL, params: self.params, drives: self.drives }];
        let mut take = Take { name, gains, scene, start: self.start, steps, layers, every, path: Vec::new() };
        take.recompute_path(field_scene);
        take
    }
}

/// A re-recording in progress: a new layer over `take`, stepped in lockstep with its steps.
#[derive(Clone, Debug)]
pub struct Overdub {
    /// The take with the new layer on top (its drives grow as it records).
    pub take: Take,
    /// The player, at the step reached.
    pub player: Player,
}

impl Overdub {
    /// Starts re-recording `channels` of `take` with `params`, from its first step.
    #[must_use]
    pub fn new(take: &Take, channels: Channels, params: &Params) -> Self {
        let mut take = take.clone();
        take.layers.push(Layer { channels, params: params.clone(), drives: DriveTimeline::new() });
        // Not prepared: the new layer's drives arrive as it plays, so states kept now would be stale.
        let player = Player::new(&take);
        Self { take, player }
    }

    /// Whether the take's end is reached.
    #[must_use]
    pub fn at_end(&self) -> bool {
        self.player.step() >= self.take.steps.count()
    }

    /// Takes the next step with the live `drive` for the new layer.
    pub fn step(&mut self, drive: &Drive, scene: &dyn DistanceField) {
        if self.at_end() {
            return;
        }
        let drive = plus_zero_drive(drive);
        let k = self.player.step();
        let layer = self.take.layers.last_mut().expect("the new layer");
        layer.drives.record(k, drive);
        self.player.advance(&self.take, scene, None);
    }

    /// The new take: the rest of the pass (if stopped early) idle, the path recomputed.
    #[must_use]
    pub fn finish(mut self, scene: &dyn DistanceField) -> Take {
        let k = self.player.step();
        let layer = self.take.layers.last_mut().expect("the new layer");
        if k < self.take.steps.count() {
            layer.drives.record(k, Drive::IDLE);
        }
        self.take.recompute_path(scene);
        self.take
    }
}

impl Take {
    /// The take without its last re-recording, its path recomputed; `None` for a first pass.
    #[must_use]
    pub fn undo_layer(&self, scene: &dyn DistanceField) -> Option<Self> {
        if self.layers.len() < 2 {
            return None;
        }
        let mut t = self.clone();
        t.layers.pop();
        t.recompute_path(scene);
        Some(t)
    }

    /// The path as CSV: `t,px,py,pz,qw,qx,qy,qz`, world metres, every sample.
    #[must_use]
    pub fn path_csv(&self) -> String {
        let mut out = String::from("t,px,py,pz,qw,qx,qy,qz\n");
        for s in &self.path {
            let v = s.values().map(plus_zero);
            out.push_str(&format!("{},{},{},{},{},{},{},{}\n", v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]));
        }
        out
    }
}
