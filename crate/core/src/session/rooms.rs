//! The session in a room: what the lecturer publishes (its setup, its cameras' poses, its lesson
//! and take) and takes in (its phones' drives, its flying students), what a following student
//! shows, what a flying student and a phone send. [`crate::room::RoomLink`] holds the link; this
//! file crosses it with the cameras and the live input.

use glam::{DQuat, DVec3};
use physcam_dynamics::{Drive, Params, Wrench};
use physcam_protocol::{ClientMessage, Drive as WireDrive, Pose, Role};
use serde_json::{Value, json};

use super::Session;
use crate::messages::Level;
use crate::overview::Overview;
use crate::room::{DRIVE_EVERY_S, POSES_EVERY_S, RoomLink, STATE_EVERY_S, WirePose};
use crate::share::Shared;

impl Session {
    /// Opens room `code` as its lecturer, holding `token` (from the server's `POST /rooms`).
    pub fn open_room(&mut self, code: String, token: String, name: String) {
        self.room = Some(RoomLink::new(code, Role::Lecturer, name, Some(token)));
    }

    /// Joins room `code` as a student or a phone.
    ///
    /// # Errors
    /// Not a room code, or joining as the lecturer (that needs the token: [`Session::open_room`]).
    pub fn join_room(&mut self, code: &str, role: Role, name: String) -> Result<(), String> {
        let code = code.trim().to_ascii_uppercase();
        if !physcam_protocol::is_code(&code) {
            return Err(format!("`{code}` is not a room code: it has 8 letters and digits, as the lecturer's screen shows."));
        }
        if role == Role::Lecturer {
            return Err("Joining as the lecturer needs the room's token: open a room instead.".into());
        }
        self.room = Some(RoomLink::new(code, role, name, None));
        Ok(())
    }

    /// Leaves the room (the shell closes the socket); a student keeps the cameras where they are.
    pub fn leave_room(&mut self) {
        self.room = None;
    }

    /// A student follows the lecturer (true) or flies on its own from where the lecturer's
    /// cameras are now (false).
    ///
    /// # Errors
    /// Not a student in a room.
    pub fn follow(&mut self, following: bool) -> Result<(), String> {
        let room = self.room.as_mut().filter(|r| r.role == Role::Student).ok_or("Following is for a student in a room.")?;
        if room.following == following {
            return Ok(());
        }
        room.following = following;
        room.send(&ClientMessage::Following { following });
        if !following {
            // From the lecturer's poses, at rest: the student's own input takes over.
            for c in self.cameras.all_mut() {
                let s = c.rig.display_world();
                c.rig.place(s.position, s.orientation);
            }
        }
        Ok(())
    }

    /// The lecturer allows phone `id` to drive its cameras.
    ///
    /// # Errors
    /// Not the lecturer, or no such phone asking.
    pub fn allow_phone(&mut self, id: u32) -> Result<(), String> {
        let room = self.room.as_mut().filter(|r| r.role == Role::Lecturer).ok_or("Only the lecturer allows phones.")?;
        if !room.members.iter().any(|m| m.id == id && m.role == Role::Phone) {
            return Err(format!("No phone {id} is asking to drive."));
        }
        room.send(&ClientMessage::Allow { id });
        Ok(())
    }

    /// A message from the room's socket.
    pub fn room_message(&mut self, text: &str) {
        let now = self.clock;
        let Some(room) = self.room.as_mut() else { return };
        if let Err(e) = room.receive(text, now) {
            self.post(Level::Error, format!("The room server sent something physcam cannot read: {e}. The room goes on."));
        }
    }

    /// The lecturer's phones' drive added to `drive` (body frame, as a 3D mouse's).
    pub(crate) fn with_phones(&self, mut drive: Drive) -> Drive {
        if let Some(phones) = self.room.as_ref().filter(|r| r.role == Role::Lecturer).and_then(|r| r.phone_drive(self.clock)) {
            drive.wrench = drive.wrench.plus(Wrench { force: DVec3::from_array(phones.force), torque: DVec3::from_array(phones.torque) });
            drive.brake |= phones.brake;
        }
        drive
    }

    /// Whether the cameras show the lecturer's: a following student, or a phone (it shows the
    /// view it drives), with a state to show.
    pub(crate) fn following(&self) -> bool {
        self.room.as_ref().is_some_and(|r| r.shows_lecturer() && !r.snapshots.is_empty())
    }

    /// A following student's frame: the lecturer's setup where it changed, then its cameras'
    /// poses at this moment (with a plot sample each), no physics.
    pub(crate) fn show_lecturer(&mut self, now: f64) {
        let setup = self.room.as_mut().and_then(|r| r.setup.take());
        if let Some(setup) = setup {
            let text = setup.to_string();
            if self.room.as_ref().is_some_and(|r| r.applied_setup != text) {
                match Shared::from_value(&setup) {
                    Ok(shared) => {
                        self.apply_lecturer_setup(&shared);
                        if let Some(r) = self.room.as_mut() {
                            r.applied_setup = text;
                        }
                    }
                    Err(e) => self.post(Level::Error, format!("The lecturer's setup could not be shown: {e}.")),
                }
            }
        }
        let Some(mut poses) = self.room.as_ref().and_then(|r| r.follow_poses(self.clock)) else { return };
        if let Some(r) = self.room.as_ref().filter(|r| r.role == Role::Phone) {
            // A phone shows the one camera it drives: the lecturer's selected.
            poses = poses.get(r.lecturer_selected).map(|p| vec![*p]).unwrap_or_default();
        }
        for (c, p) in self.cameras.all_mut().iter_mut().zip(&poses) {
            let orientation = DQuat::from_xyzw(p[4], p[5], p[6], p[3]).normalize();
            c.rig.show_pose(DVec3::new(p[0], p[1], p[2]), orientation, DVec3::new(p[7], p[8], p[9]));
            c.last_drive = Drive::IDLE;
            c.record_sample(&Drive::IDLE, now);
        }
    }

    fn apply_lecturer_setup(&mut self, shared: &Shared) {
        // The lecturer's views (a single camera's parameters are the document's own).
        let mut views: Vec<(String, Params)> = if shared.views.len() > 1 {
            shared.views.iter().map(|v| (v.name.clone(), v.params.clone())).collect()
        } else {
            vec![(shared.views.first().map_or_else(|| "camera".to_owned(), |v| v.name.clone()), shared.params.clone())]
        };
        let selected = shared.selected.min(views.len() - 1);
        let phone = self.room.as_ref().is_some_and(|r| r.role == Role::Phone);
        if phone {
            // A phone is a pad for the lecturer's selected camera: that view alone, full screen.
            views = vec![views.swap_remove(selected)];
            if let Some(r) = self.room.as_mut() {
                r.lecturer_selected = selected;
            }
        }
        let same_views = views.len() == self.cameras.all().len()
            && views.iter().zip(self.cameras.all()).all(|((name, params), c)| *name == c.name && *params == c.rig.params);
        if !same_views && let Err(e) = self.compare(views) {
            self.post(Level::Error, format!("The lecturer's cameras could not be set up here: {e}."));
        }
        self.cameras.select_index(if phone { 0 } else { selected });
        self.viewpoints.overview = if phone { Overview::Off } else { shared.overview };
        // The viewpoint the lecturer last went to (the cameras' poses are the lecturer's anyway).
        self.viewpoints.current = shared.viewpoint.clone();
        self.live.gains = shared.gains;
    }

    /// What the room hears from this page this frame: the lecturer's state, a flying student's
    /// poses, a phone's drive (`drive`: this frame's live input).
    pub(crate) fn tell_room(&mut self, frame_dt: f64, drive: &Drive) {
        let Some(role) = self.room.as_ref().map(|r| r.role) else { return };
        match role {
            Role::Lecturer => {
                if self.room.as_mut().is_some_and(|r| r.due(frame_dt, STATE_EVERY_S)) {
                    let setup = self.shared().to_value();
                    let state = self.lecturer_state();
                    if let Some(r) = self.room.as_mut() {
                        if r.sent_setup.as_ref() != Some(&setup) {
                            r.send(&ClientMessage::Setup { setup: setup.clone() });
                            r.sent_setup = Some(setup);
                        }
                        r.send(&ClientMessage::State { state });
                    }
                }
            }
            Role::Student => {
                if self.room.as_ref().is_some_and(|r| !r.following) && self.room.as_mut().is_some_and(|r| r.due(frame_dt, POSES_EVERY_S)) {
                    // The selected camera: the one the student flies (the lecturer draws one
                    // frustum per student).
                    let c = self.cameras.selected();
                    let s = c.rig.display_world();
                    let cameras = vec![Pose { name: c.name.clone(), position: s.position.to_array(), orientation: quat(s.orientation) }];
                    if let Some(r) = self.room.as_mut() {
                        r.send(&ClientMessage::Poses { cameras });
                    }
                }
            }
            Role::Phone => {
                if let Some(r) = self.room.as_mut()
                    && r.due(frame_dt, DRIVE_EVERY_S)
                {
                    let w = drive.wrench;
                    r.send(&ClientMessage::Drive(WireDrive { force: w.force.to_array(), torque: w.torque.to_array(), brake: drive.brake }));
                }
            }
        }
    }

    /// The lecturer's state for its students: every camera's pose and velocity, the lesson and
    /// its step, the take on the timeline (the setup goes as its own message, when it changes).
    #[must_use]
    pub fn lecturer_state(&self) -> Value {
        let poses: Vec<WirePose> = self
            .cameras
            .all()
            .iter()
            .map(|c| {
                let s = c.rig.display_world();
                let q = quat(s.orientation);
                let v = s.linear_velocity;
                [s.position.x, s.position.y, s.position.z, q[0], q[1], q[2], q[3], v.x, v.y, v.z]
            })
            .collect();
        // The step's words too: a student shows them without having the lesson's document.
        let lesson = self.classroom.lesson().map(|(l, step)| {
            let s = &l.steps[step];
            json!({ "title": l.title, "step": step, "count": l.steps.len(), "stepTitle": s.title, "text": s.text, "source": self.classroom.source() })
        });
        let take = self.takes.playback().map(|p| {
            json!({ "name": p.take.name, "t": p.time, "duration": p.duration(), "paused": p.paused, "speed": p.speed, "looping": p.looping })
        });
        json!({ "t": self.cameras.elapsed(), "poses": poses, "lesson": lesson, "take": take })
    }
}

/// The lecturer's lesson step as a student's page shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct LecturersLesson {
    /// The lesson's title.
    pub title: String,
    /// The step (0-based) and how many there are.
    pub step: usize,
    /// How many steps the lesson has.
    pub count: usize,
    /// The step's title.
    pub step_title: String,
    /// The step's text.
    pub text: String,
}

/// The take on the lecturer's timeline as a follower's page shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct LecturersTake {
    /// The take's name.
    pub name: String,
    /// Where on its timeline, s.
    pub time: f64,
    /// How long it is, s.
    pub duration: f64,
    /// Paused there.
    pub paused: bool,
    /// Played at this speed.
    pub speed: f64,
    /// Played in a loop.
    pub looping: bool,
}

/// A phone page's place in pairing with its lecturer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PhonePairing {
    /// Not connected to the room (yet, or again): why, when the server said.
    Connecting(Option<String>),
    /// Asking the lecturer to let it drive.
    Asking,
    /// Allowed: its input drives the lecturer's camera.
    Driving,
}

impl Session {
    /// For a following student or a phone: the take on the lecturer's timeline and its time (the
    /// cameras show it moving: they follow the lecturer's).
    #[must_use]
    pub fn lecturers_take(&self) -> Option<LecturersTake> {
        let r = self.room.as_ref().filter(|r| r.shows_lecturer())?;
        let t = &r.extras["take"];
        Some(LecturersTake {
            name: t["name"].as_str()?.to_owned(),
            time: t["t"].as_f64()?,
            duration: t["duration"].as_f64()?,
            paused: t["paused"].as_bool().unwrap_or(false),
            speed: t["speed"].as_f64().unwrap_or(1.0),
            looping: t["looping"].as_bool().unwrap_or(false),
        })
    }

    /// For a phone page: whether it is connected, asking, or driving the lecturer's camera.
    #[must_use]
    pub fn phone_pairing(&self) -> Option<PhonePairing> {
        let r = self.room.as_ref().filter(|r| r.role == Role::Phone)?;
        if !r.connected {
            return Some(PhonePairing::Connecting(r.closed_because.clone()));
        }
        let allowed = r.members.iter().any(|m| Some(m.id) == r.id && m.allowed);
        Some(if allowed { PhonePairing::Driving } else { PhonePairing::Asking })
    }

    /// For a student following its lecturer: the lecturer's lesson step, if it has a lesson open.
    #[must_use]
    pub fn lecturers_lesson(&self) -> Option<LecturersLesson> {
        let r = self.room.as_ref().filter(|r| r.role == Role::Student && r.following)?;
        let l = &r.extras["lesson"];
        Some(LecturersLesson {
            title: l["title"].as_str()?.to_owned(),
            step: usize::try_from(l["step"].as_u64()?).ok()?,
            count: usize::try_from(l["count"].as_u64()?).ok()?,
            step_title: l["stepTitle"].as_str().unwrap_or_default().to_owned(),
            text: l["text"].as_str().unwrap_or_default().to_owned(),
        })
    }

    /// `room()`: this page's room for the page, its join link under `page_url` (the page's
    /// address without query or fragment).
    #[must_use]
    pub fn page_room(&self, page_url: &str) -> Option<crate::page::PageRoom> {
        use crate::page::{PageRoom, PageRoomMember, PageRoomRequest};
        let r = self.room.as_ref()?;
        let role = |role: Role| match role {
            Role::Lecturer => "lecturer",
            Role::Student => "student",
            Role::Phone => "phone",
        };
        Some(PageRoom {
            code: r.code.clone(),
            role: role(r.role).into(),
            url: format!("{page_url}?room={}", r.code),
            connected: r.connected,
            following: r.role != Role::Student || r.following,
            members: r
                .members
                .iter()
                .map(|m| PageRoomMember {
                    id: m.id,
                    name: m.name.clone(),
                    role: role(m.role).into(),
                    following: if m.role == Role::Phone { m.allowed } else { m.following },
                })
                .collect(),
            requests: r
                .members
                .iter()
                .filter(|m| m.role == Role::Phone && !m.allowed)
                .map(|m| PageRoomRequest { id: m.id, name: m.name.clone() })
                .collect(),
            closed_because: r.closed_because.clone(),
            lecturer: r.extras.clone(),
        })
    }

    /// `classCameras()`: the lecturer's flying students' cameras.
    #[must_use]
    pub fn class_cameras(&self) -> Vec<crate::page::PageClassCamera> {
        let Some(r) = self.room.as_ref().filter(|r| r.role == Role::Lecturer) else { return Vec::new() };
        r.class
            .values()
            .flat_map(|m| {
                let several = m.cameras.len() > 1;
                m.cameras.iter().map(move |c| crate::page::PageClassCamera {
                    name: if several { format!("{} · {}", m.name, c.name) } else { m.name.clone() },
                    position: c.position,
                    orientation: c.orientation,
                })
            })
            .collect()
    }
}

fn quat(q: DQuat) -> [f64; 4] {
    [q.w, q.x, q.y, q.z]
}
