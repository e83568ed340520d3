//! The session's operations on takes, which cross concerns: recording on the selected camera,
//! putting a take on the timeline, re-recording some of its channels — and the operations that
//! end a take (a comparison, removing its camera). Every take that finishes here is handed to the
//! shell once, as [`Event::TakeFinished`], however it ended.

use std::collections::BTreeMap;

use physcam_dynamics::take::{Channels, Recorder, SceneRef, Take};
use physcam_dynamics::{Drive, Params, ScaledField};

use super::{Event, Session};
use crate::camera::CameraId;
use crate::messages::Level;
use crate::playback::{Playback, Tick};

impl Session {
    /// Replaces the cameras with one per `(name, params)` (1..=[`super::MAX_CAMERAS`]), all
    /// following the live input, each starting where the selected camera is now, at rest: a
    /// comparison under the same input. The first is selected. A take being recorded finishes
    /// (and is kept); a bad list changes nothing.
    ///
    /// # Errors
    /// No views, too many, or a blank name.
    pub fn compare(&mut self, views: Vec<(String, Params)>) -> Result<(), String> {
        super::Cameras::check_views(&views)?;
        self.stop_playback();
        if self.is_recording() {
            let _ = self.stop_recording();
        }
        self.cameras.replace_with(views);
        Ok(())
    }

    /// Removes camera `id` (its take leaves the timeline first).
    ///
    /// # Errors
    /// No such camera, or it is the last one.
    pub fn remove_camera(&mut self, id: CameraId) -> Result<(), String> {
        if self.cameras.all().len() > 1 {
            if self.takes.playback().is_some_and(|p| p.camera == id) {
                self.takes.playback = None;
            }
            if let Some(recorder) = self.cameras.get_mut(id).and_then(|c| c.rig.stop_take()) {
                self.finish_take(id, recorder);
            }
        }
        self.cameras.remove(id)
    }

    /// Starts recording a take of the selected camera.
    ///
    /// # Errors
    /// A take is playing or being re-recorded.
    pub fn start_recording(&mut self) -> Result<(), String> {
        if self.takes.playback().is_some() {
            return Err("a take is playing; stop it (Esc) before recording".into());
        }
        self.cameras.selected_mut().rig.start_take();
        Ok(())
    }

    /// Whether the selected camera is recording.
    #[must_use]
    pub fn is_recording(&self) -> bool {
        self.cameras.selected().rig.recorder().is_some()
    }

    /// Seconds recorded so far by the selected camera.
    #[must_use]
    pub fn recording_seconds(&self) -> Option<f64> {
        self.cameras.selected().rig.recorder().map(Recorder::seconds)
    }

    /// Stops recording; the take (also the session's current take, and handed to the shell to
    /// keep).
    pub fn stop_recording(&mut self) -> Option<Take> {
        let id = self.cameras.selected_id();
        let recorder = self.cameras.selected_mut().rig.stop_take()?;
        self.finish_take(id, recorder);
        self.takes.current().cloned()
    }

    pub(crate) fn finish_take(&mut self, id: CameraId, recorder: Recorder) {
        let Some(camera) = self.cameras.get(id) else { return };
        let scale = camera.rig.scale();
        let live_end = *camera.rig.state();
        let steps = recorder.steps();
        let name = self.takes.next_name();
        let gains = self.gains_map();
        let scene_ref = SceneRef { name: self.world.name.clone(), url: self.world.url.clone(), scale };
        let take = recorder.finish(name, gains, scene_ref, &ScaledField { scene: self.world.field(), scale });
        // The stored path is the replay; the live camera must have flown the same (a check on
        // the recorder, which the tests make for every preset).
        let end = take.path.last().map(|s| s.position);
        if steps > 0 && end != Some(live_end.position * scale) {
            self.post(Level::Error, "The take's replay differs from the flight just recorded; please report this.");
        }
        self.post(Level::Info, format!("{}: {:.1} s recorded", take.name, take.duration()));
        self.finished(take);
    }

    /// A take made here (recorded or re-recorded) becomes current and is handed to the shell.
    fn finished(&mut self, take: Take) {
        self.takes.set(take.clone());
        self.takes.mark_kept();
        self.emit(Event::TakeFinished(Box::new(take)));
    }

    fn gains_map(&self) -> BTreeMap<String, f64> {
        let g = serde_json::to_value(self.live.gains).ok();
        g.and_then(|v| v.as_object().cloned())
            .map(|m| m.into_iter().filter_map(|(k, v)| Some((k, v.as_f64()?))).collect())
            .unwrap_or_default()
    }

    /// Opens a take document as the current take, ready to play (paused at its start). A bad
    /// document changes nothing.
    ///
    /// # Errors
    /// The document's first problem, named by key.
    pub fn open_take(&mut self, text: &str) -> Result<(), String> {
        let take = Take::from_json(text).map_err(|e| format!("This take cannot be opened: {e}."))?;
        self.open(take, true);
        Ok(())
    }

    /// Makes `take` current and puts it on the timeline (paused at the start when `paused`),
    /// saying when its stored path differs from its recomputation here.
    pub fn open(&mut self, take: Take, paused: bool) {
        self.stop_playback();
        let scale = take.scene.scale;
        if take.needs_scene() && self.world.name != take.scene.name {
            self.post(
                Level::Error,
                format!(
                    "This take uses the scene “{}” (its viscosity field or floor), but “{}” is shown; its replay may differ.",
                    take.scene.name, self.world.name
                ),
            );
        }
        if let Err(m) = take.verify(&ScaledField { scene: self.world.field(), scale }) {
            self.post(Level::Error, format!("This take's stored path differs from its recomputation: {m}. It plays as recomputed."));
        }
        self.takes.set(take);
        self.play(1.0, false);
        if let Some(p) = self.takes.playback_mut() {
            p.paused = paused;
        }
    }

    /// Plays the current take on the selected camera from its start (a take being recorded
    /// finishes first, and is kept).
    pub fn play(&mut self, speed: f64, looping: bool) {
        if self.is_recording() {
            let _ = self.stop_recording();
        }
        let Some(take) = self.takes.current().cloned() else {
            self.post(Level::Error, "There is no take to play: record one or open a take file.");
            return;
        };
        let scale = take.scene.scale;
        let camera = self.cameras.selected_id();
        self.classroom.stop_script();
        let p = Playback::play(take, camera, speed, looping, &ScaledField { scene: self.world.field(), scale });
        self.takes.playback = Some(p);
        self.show_playback(true);
    }

    /// Re-records `channels` of the current take on the selected camera with its parameters,
    /// from the start, under the live input.
    ///
    /// # Errors
    /// No current take, or recording.
    pub fn rerecord(&mut self, channels: Channels) -> Result<(), String> {
        let take = self.takes.current().cloned().ok_or("There is no take to re-record: record one or open a take file.")?;
        if self.is_recording() {
            return Err("stop recording before re-recording a take".into());
        }
        let params = self.cameras.params().clone();
        let scale = take.scene.scale;
        let camera = self.cameras.selected_id();
        self.takes.playback = Some(Playback::overdub(take, camera, channels, &params, &ScaledField { scene: self.world.field(), scale }));
        self.show_playback(true);
        Ok(())
    }

    /// Undoes the current take's last re-recording.
    ///
    /// # Errors
    /// Nothing to undo.
    pub fn undo_layer(&mut self) -> Result<(), String> {
        let take = self.takes.current().ok_or("There is no take.")?;
        let scale = take.scene.scale;
        let undone = take.undo_layer(&ScaledField { scene: self.world.field(), scale }).ok_or("This take has no re-recording to undo.")?;
        self.post(Level::Info, "last re-recording undone");
        self.open(undone, true);
        Ok(())
    }

    /// Drives every camera, each with its own parameters, with the current take's input (its
    /// first pass's drives, looping): a comparison under the same recorded input.
    ///
    /// # Errors
    /// No current take.
    pub fn drive_all_with_take(&mut self) -> Result<(), String> {
        let take = self.takes.current().ok_or("There is no take: record one or open a take file.")?;
        let script = crate::lesson::Script::from_take(take);
        self.play_script(script);
        Ok(())
    }

    /// Goes to `t` s on the timeline.
    pub fn seek(&mut self, t: f64) {
        let Some(p) = self.takes.playback.as_mut() else { return };
        let scale = p.take.scene.scale;
        p.seek(t, &ScaledField { scene: self.world.field(), scale });
        self.show_playback(true);
    }

    /// Takes the take off the timeline (Esc): a re-recording keeps what it recorded, the rest of
    /// its pass idle. The camera stays where the take left it, at rest.
    pub fn stop_playback(&mut self) {
        let Some(mut p) = self.takes.playback.take() else { return };
        let scale = p.take.scene.scale;
        if let Some(t) = p.finish_overdub(&ScaledField { scene: self.world.field(), scale }) {
            self.post(Level::Info, format!("re-recording stopped at {:.1} s; the rest of the pass is idle", p.time));
            self.finished(t);
        }
        let at = *p.state();
        if let Some(c) = self.cameras.get_mut(p.camera) {
            let mut rest = at;
            rest.linear_velocity = glam::DVec3::ZERO;
            rest.angular_velocity = glam::DVec3::ZERO;
            c.rig.show(&rest, scale);
        }
    }

    pub(crate) fn tick_playback(&mut self, live: &Drive, frame_dt: f64) {
        let Some(p) = self.takes.playback.as_mut() else { return };
        let scale = p.take.scene.scale;
        let before = p.time;
        let tick = p.advance(frame_dt, live, &ScaledField { scene: self.world.field(), scale });
        // A loop goes back to the start: a jump, not motion.
        let looped = p.time < before;
        self.show_playback(looped);
        match tick {
            Tick::Running => {}
            Tick::Ended => {
                if let Some(p) = self.takes.playback_mut() {
                    p.paused = true;
                }
            }
            Tick::Recorded(take) => {
                self.post(
                    Level::Info,
                    format!("re-recorded {}", take.layers.last().map(|l| l.channels.names().join(", ")).unwrap_or_default()),
                );
                self.finished(*take);
            }
        }
    }

    /// Puts the timeline's state on its camera, with a plot sample; `jump`: the timeline went
    /// there at once (a start, a seek, a loop), so the plots and trail do not join it.
    pub(crate) fn show_playback(&mut self, jump: bool) {
        let now = self.cameras.elapsed();
        let Some(p) = self.takes.playback() else { return };
        let (state, scale, drive, id) = (*p.state(), p.take.scene.scale, p.drive(), p.camera);
        if let Some(c) = self.cameras.get_mut(id) {
            c.rig.show(&state, scale);
            if jump {
                c.rig.mark_jump();
            }
            c.last_drive = drive;
            c.record_sample(&drive, now);
        }
    }
}
