//! Every change the page and the panel ask of a session, as one enum applied in one place
//! ([`Session::apply`]), which posts its own errors — and the events the shell drains and carries
//! out (the browser's services: keeping a take in IndexedDB).

use physcam_dynamics::Params;
use physcam_dynamics::take::{Channels, Take};
use physcam_input::motion::{Attitude, MotionCalibration};
use physcam_input::spacemouse::Calibration;

use super::Session;
use super::cameras::Routing;
use crate::camera::CameraId;
use crate::lesson::Lesson;
use crate::live::HidInterface;
use crate::messages::Level;
use crate::overview::Overview;

/// What the phone's motion source reports.
#[derive(Clone, Debug)]
pub enum MotionEvent {
    /// The source on or off.
    On(bool),
    /// A `deviceorientation` reading at the screen's angle (degrees), at a time (s, page clock).
    Reading(Attitude, f64, f64),
    /// `devicemotion`'s rotation rate, °/s.
    Rate([f64; 3]),
    /// Readings stopped (the page was hidden).
    Stop,
    /// The current attitude becomes neutral.
    Recentre,
    /// A message to show.
    Message(String),
}

/// A change asked of the session.
#[derive(Clone, Debug)]
#[allow(missing_docs)] // variant fields are named for what they hold
pub enum Command {
    // ---- cameras
    /// Replace the selected camera's parameters (already validated).
    SetParams(Box<Params>),
    /// A parameter document's text to import for the selected camera.
    ImportParams(String),
    /// Apply preset `n` to the selected camera.
    ApplyPreset(usize),
    /// Apply the next preset (a 3D mouse button, a key).
    NextPreset,
    /// Set the selected camera's parameters from the blend.
    ApplyBlend,
    /// Replace the cameras with these views (a comparison under one input).
    Compare(Vec<(String, Params)>),
    /// Add a camera with these parameters.
    AddCamera(Box<Params>),
    RemoveCamera(CameraId),
    RenameCamera(CameraId, String),
    Select(CameraId),
    /// Route the live input to one camera or all.
    Route(Routing),
    /// Put the selected camera back where the scene started it.
    ResetCamera,
    /// Put every camera back where the scene started it (a take on the timeline leaves it).
    ResetCameras,
    // ---- takes
    RecordStart,
    RecordStop,
    /// Start recording, or stop (Ctrl+R).
    ToggleRecording,
    /// Open a take (already validated), paused at its start; `play` starts it.
    OpenTake {
        take: Box<Take>,
        play: Option<(f64, bool)>,
    },
    /// Play the current take from its start.
    Play {
        speed: f64,
        looping: bool,
    },
    /// Go to this many seconds on the timeline.
    Seek(f64),
    /// Re-record these channels of the current take (or of `take`, opened first).
    Rerecord {
        take: Option<Box<Take>>,
        channels: Channels,
    },
    UndoLayer,
    /// Take the take off the timeline (Esc).
    StopPlayback,
    /// The current take's input drives every camera.
    DriveAllWithTake,
    /// Keep the current take (one opened from a file) in the shell's list.
    KeepTake,
    // ---- the classroom
    /// Open a lesson (already validated) at `step`; `source` is its URL (or `builtin`), for links.
    OpenLesson {
        lesson: Box<Lesson>,
        step: usize,
        source: Option<String>,
    },
    LessonStep(usize),
    NextStep,
    PreviousStep,
    CloseLesson,
    /// Stop the scripted input (Esc).
    StopScript,
    /// Add the current setup as a step of the lesson being built.
    AddStep {
        title: String,
        text: String,
    },
    ClearAuthoring,
    // ---- viewpoints
    GoToViewpoint(String),
    SaveViewpoint(String),
    DeleteViewpoint(String),
    SetOverview(Overview),
    // ---- the library
    SaveSet(String),
    LoadSet(String),
    DeleteSet(String),
    // ---- devices
    HidConnected(HidInterface),
    /// An input report from a 3D mouse (data without the report id byte).
    HidReport {
        id: u32,
        report_id: u8,
        data: Vec<u8>,
        time_s: f64,
    },
    HidDisconnected {
        id: u32,
    },
    SetCalibration {
        key: String,
        calibration: Box<Calibration>,
    },
    /// The phone's motion sensors.
    Motion(MotionEvent),
    SetMotionCalibration(Box<MotionCalibration>),
    // ---- the room
    /// Open room `code` as its lecturer with `token` (the server's answer to `POST /rooms`).
    OpenRoom {
        code: String,
        token: String,
        name: String,
    },
    /// Join room `code` as a student or a phone.
    JoinRoom {
        code: String,
        role: physcam_protocol::Role,
        name: String,
    },
    LeaveRoom,
    /// Whether the page's server has rooms: why they are off (`None`: they are on).
    RoomsOff(Option<String>),
    /// A student follows the lecturer (true) or flies on its own (false).
    Follow(bool),
    /// The lecturer allows a phone to drive.
    AllowPhone(u32),
    /// The room's socket opened.
    RoomOpened,
    /// The room's socket closed, with the server's reason if it gave one.
    RoomClosed(Option<String>),
    /// A message from the room's socket.
    RoomMessage(String),
    // ---- messages
    /// A problem the shell met (a file that could not be read, no WebHID): shown as an error.
    Error(String),
}

/// What the shell carries out after the session changed.
#[derive(Clone, Debug)]
pub enum Event {
    /// A take finished here (recording stopped however it ended, a re-recording ended): keep it.
    /// Each such take is emitted exactly once.
    TakeFinished(Box<Take>),
    /// The current take, kept by hand (one opened from a file).
    TakeKept(Box<Take>),
}

impl Session {
    /// Carries out `command`; what goes wrong is posted as a message.
    pub fn apply(&mut self, command: Command) {
        if let Err(e) = self.try_apply(command) {
            self.post(Level::Error, e);
        }
    }

    fn try_apply(&mut self, command: Command) -> Result<(), String> {
        match command {
            Command::SetParams(p) => self.cameras.set_params(*p),
            Command::ImportParams(text) => self.import_params(&text),
            Command::ApplyPreset(i) => self.cameras.apply_preset(i),
            Command::NextPreset => self.next_preset(),
            Command::ApplyBlend => self.cameras.apply_blend(),
            Command::Compare(views) => self.compare(views).map_err(|e| format!("comparison not set up: {e}"))?,
            Command::AddCamera(p) => {
                self.cameras.add(*p)?;
            }
            Command::RemoveCamera(id) => self.remove_camera(id)?,
            Command::RenameCamera(id, name) => self.cameras.rename(id, &name)?,
            Command::Select(id) => {
                self.cameras.select(id);
            }
            Command::Route(routing) => self.cameras.route(routing),
            Command::ResetCamera => self.cameras.reset_selected(),
            Command::ResetCameras => {
                self.stop_playback();
                self.cameras.reset_all();
            }
            Command::RecordStart => self.start_recording()?,
            Command::RecordStop => {
                let _ = self.stop_recording();
            }
            Command::ToggleRecording => {
                if self.is_recording() {
                    let _ = self.stop_recording();
                } else {
                    self.start_recording()?;
                }
            }
            Command::OpenTake { take, play } => {
                self.open(*take, play.is_none());
                if let Some((speed, looping)) = play {
                    self.play(speed, looping);
                }
            }
            Command::Play { speed, looping } => self.play(speed, looping),
            Command::Seek(t) => self.seek(t),
            Command::Rerecord { take, channels } => {
                if let Some(take) = take {
                    self.open(*take, true);
                }
                self.rerecord(channels)?;
            }
            Command::UndoLayer => self.undo_layer()?,
            Command::StopPlayback => self.stop_playback(),
            Command::DriveAllWithTake => self.drive_all_with_take()?,
            Command::KeepTake => {
                let take = self.takes.current().cloned().ok_or("There is no take to keep.")?;
                self.takes.mark_kept();
                self.emit(super::Event::TakeKept(Box::new(take)));
            }
            Command::OpenLesson { lesson, step, source } => {
                self.start_lesson(*lesson);
                self.classroom.set_source(source);
                if step > 0 {
                    self.lesson_step(step)?;
                }
            }
            Command::LessonStep(i) => self.lesson_step(i)?,
            Command::NextStep => self.next_step(),
            Command::PreviousStep => self.previous_step(),
            Command::CloseLesson => self.close_lesson(),
            Command::StopScript => {
                if self.classroom.script_time().is_some() {
                    self.classroom.stop_script();
                    self.post(Level::Info, "the lesson's input stopped: the keys and devices drive the cameras");
                }
            }
            Command::AddStep { title, text } => self.add_step(&title, &text),
            Command::ClearAuthoring => self.classroom.clear_authoring(),
            Command::GoToViewpoint(name) => self.go_to_viewpoint(&name)?,
            Command::SaveViewpoint(name) => self.save_viewpoint(&name)?,
            Command::DeleteViewpoint(name) => self.delete_viewpoint(&name),
            Command::SetOverview(kind) => self.viewpoints.overview = kind,
            Command::SaveSet(name) => self.save_set(&name)?,
            Command::LoadSet(name) => self.load_set(&name)?,
            Command::DeleteSet(name) => self.library.delete_set(&name),
            Command::HidConnected(interface) => self.hid_connected(interface),
            Command::HidReport { id, report_id, data, time_s } => self.hid_report(id, report_id, &data, time_s),
            Command::HidDisconnected { id } => self.hid_disconnected(id),
            Command::SetCalibration { key, calibration } => self.set_calibration(key, *calibration),
            Command::Motion(event) => match event {
                MotionEvent::On(on) => self.set_motion(on),
                MotionEvent::Reading(attitude, angle, time) => self.motion_reading(attitude, angle, time),
                MotionEvent::Rate(rate) => self.live.motion.rate = Some(rate),
                MotionEvent::Stop => self.live.motion.stop(),
                MotionEvent::Recentre => self.live.motion.recentre(),
                MotionEvent::Message(text) => return Err(text),
            },
            Command::SetMotionCalibration(c) => self.set_motion_calibration(*c),
            Command::OpenRoom { code, token, name } => self.open_room(code, token, name),
            Command::JoinRoom { code, role, name } => self.join_room(&code, role, name)?,
            Command::LeaveRoom => self.leave_room(),
            Command::RoomsOff(why) => self.rooms_off = why,
            Command::Follow(following) => self.follow(following)?,
            Command::AllowPhone(id) => self.allow_phone(id)?,
            Command::RoomOpened => {
                if let Some(r) = self.room.as_mut() {
                    r.opened();
                }
            }
            Command::RoomClosed(reason) => {
                if let Some(r) = self.room.as_mut() {
                    r.closed(reason.clone());
                }
                if let Some(reason) = reason.filter(|r| !r.is_empty()) {
                    self.post(Level::Error, format!("The room closed the connection: {reason}."));
                }
            }
            Command::RoomMessage(text) => self.room_message(&text),
            Command::Error(text) => return Err(text),
        }
        Ok(())
    }
}
