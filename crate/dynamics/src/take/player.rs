//! Replaying a take step by step, every layer in lockstep, with kept states for seeking.

use super::*;

/// One layer's stepping: its prepared coefficients for the last step length seen.
#[derive(Clone, Debug)]
struct LayerStepper {
    prepared: PreparedStep,
}

impl LayerStepper {
    fn new(params: &Params, dt: f64) -> Self {
        Self { prepared: PreparedStep::new(params, dt) }
    }

    /// The step the viewer's [`crate::FixedStepper`] takes (a prepared step gives the one-shot
    /// step's bits, so the paper's per-frame steps replay too).
    fn step(&mut self, params: &Params, state: &mut CameraState, drive: &Drive, dt: f64, scene: &dyn DistanceField) {
        if self.prepared.dt() != dt {
            self.prepared = PreparedStep::new(params, dt);
        }
        self.prepared.step_in_place(state, drive, scene);
    }
}

/// Replays a take step by step: every layer's state at step `k`, with kept states every
/// [`CHECKPOINT`] steps so that any step is reached by at most that many steps per layer.
#[derive(Clone, Debug)]
pub struct Player {
    step: u64,
    /// Each layer's composed state at `step`.
    states: Vec<CameraState>,
    steppers: Vec<LayerStepper>,
    checkpoints: Vec<Vec<CameraState>>,
    /// Time from the start at each step 0..=count.
    times: Vec<f64>,
}

impl Player {
    /// A player at step 0 of `take`; the kept states are filled as it goes, or at once by
    /// [`Player::prepare`].
    #[must_use]
    pub fn new(take: &Take) -> Self {
        let dt0 = if take.steps.count() > 0 { take.steps.dt(0) } else { crate::DEFAULT_STEP };
        let start = plus_zero_state(&take.start);
        // The step adds each dt to the state's time; the same sums give every step's time.
        let mut time = start.time;
        let mut times = Vec::with_capacity(take.steps.count() as usize + 1);
        times.push(0.0);
        for k in 0..take.steps.count() {
            time += take.steps.dt(k);
            times.push(time - start.time);
        }
        Self {
            step: 0,
            states: vec![start; take.layers.len()],
            steppers: take.layers.iter().map(|l| LayerStepper::new(&l.params, dt0)).collect(),
            checkpoints: vec![vec![start; take.layers.len()]],
            times,
        }
    }

    /// The step the player is at.
    #[must_use]
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The top layer's state now (the take's camera), rig units.
    #[must_use]
    pub fn state(&self) -> &CameraState {
        self.states.last().expect("a take has a layer")
    }

    /// Layer `i`'s composed state now.
    #[must_use]
    pub fn layer_state(&self, i: usize) -> &CameraState {
        &self.states[i]
    }

    /// Time from the start at step `k`.
    #[must_use]
    pub fn time_at(&self, k: u64) -> f64 {
        self.times.get(k as usize).copied().unwrap_or(f64::NAN)
    }

    /// The last step at or before `t` seconds from the start.
    #[must_use]
    pub fn step_at(&self, t: f64) -> u64 {
        (self.times.partition_point(|&x| x <= t).max(1) - 1) as u64
    }

    /// Advances one step; `top_drive` replaces the top layer's drive (a re-recording's live input).
    pub fn advance(&mut self, take: &Take, scene: &dyn DistanceField, top_drive: Option<Drive>) {
        let k = self.step;
        let dt = take.steps.dt(k);
        let top = take.layers.len() - 1;
        for (i, layer) in take.layers.iter().enumerate() {
            let drive = match top_drive {
                Some(d) if i == top => d,
                _ => layer.drive_at(k),
            };
            let mut own = self.states[i];
            self.steppers[i].step(&layer.params, &mut own, &drive, dt, scene);
            self.states[i] = if i == 0 { own } else { compose(&self.states[i - 1], &own, layer.channels) };
        }
        self.step = k + 1;
        if self.step.is_multiple_of(CHECKPOINT) && self.checkpoints.len() as u64 == self.step / CHECKPOINT {
            self.checkpoints.push(self.states.clone());
        }
    }

    /// Goes to step `k` (clamped to the take's end) from the nearest kept state at or before it.
    pub fn seek(&mut self, take: &Take, scene: &dyn DistanceField, k: u64) {
        let k = k.min(take.steps.count());
        if k < self.step || k - self.step > CHECKPOINT {
            let c = ((k / CHECKPOINT) as usize).min(self.checkpoints.len() - 1);
            self.states.clone_from(&self.checkpoints[c]);
            self.step = c as u64 * CHECKPOINT;
        }
        while self.step < k {
            self.advance(take, scene, None);
        }
    }

    /// Replays the whole take once, keeping states and step times, and returns to step 0.
    pub fn prepare(&mut self, take: &Take, scene: &dyn DistanceField) {
        self.seek(take, scene, take.steps.count());
        self.seek(take, scene, 0);
    }

    /// The path sample of the top layer's state now.
    #[must_use]
    pub fn sample(&self, take: &Take) -> PathSample {
        let s = self.state();
        PathSample { t: self.time_at(self.step), position: s.position * take.scene.scale, orientation: s.orientation }
    }
}

impl Take {
    /// Duration, s (the sum of the steps, as the player adds them).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.path.last().map_or(0.0, |s| s.t)
    }

    /// Whether step `k` carries a path sample.
    #[must_use]
    pub fn is_sample_step(&self, k: u64) -> bool {
        k.is_multiple_of(self.every.max(1)) || k == self.steps.count()
    }

    /// The path from the start state and the drives (in `scene`, rig units, for the viscosity
    /// field), every `every` steps and at the end.
    #[must_use]
    pub fn recompute(&self, scene: &dyn DistanceField) -> Vec<PathSample> {
        let mut player = Player::new(self);
        let mut path = vec![player.sample(self)];
        for k in 1..=self.steps.count() {
            player.advance(self, scene, None);
            if self.is_sample_step(k) {
                path.push(player.sample(self));
            }
        }
        path
    }

    /// Sets the path to the recomputation.
    pub fn recompute_path(&mut self, scene: &dyn DistanceField) {
        self.path = self.recompute(scene);
    }

    /// `Ok` when the stored path equals its recomputation to the bit (a zero's sign aside); else
    /// the first sample that differs.
    ///
    /// # Errors
    /// The first differing sample.
    pub fn verify(&self, scene: &dyn DistanceField) -> Result<(), Box<Mismatch>> {
        let computed = self.recompute(scene);
        let n = computed.len().max(self.path.len());
        match (0..n).find(|&i| match (self.path.get(i), computed.get(i)) {
            (Some(a), Some(b)) => !same_sample(a, b),
            _ => true,
        }) {
            None => Ok(()),
            Some(index) => Err(Box::new(Mismatch { index, stored: self.path.get(index).copied(), computed: computed.get(index).copied() })),
        }
    }

    /// Whether any layer needs the scene (the viscosity field reads distances to it, the floor its
    /// ground).
    #[must_use]
    pub fn needs_scene(&self) -> bool {
        self.layers.iter().any(|l| l.params.field.enabled || l.params.floor)
    }
}
