//! This page in a room ([`physcam_protocol`]): as the lecturer (it publishes its setup and its
//! cameras' poses, sees its flying students and takes its phones' drives), as a student (it shows
//! the lecturer's setup and cameras, or flies on its own and publishes its poses) or as a phone
//! (its input is the lecturer's 3D mouse). The socket is the shell's: it hands in what arrives
//! ([`RoomLink::receive`]) and sends what [`RoomLink::take_outbox`] gives.

use std::collections::{BTreeMap, VecDeque};

use glam::{DQuat, DVec3};
use physcam_protocol::{ClientMessage, Drive as WireDrive, Member, Pose, Role, ServerMessage, VERSION, read_server, write};
use serde_json::Value;

use crate::overview::Trail;

/// How often the lecturer publishes its state, s.
pub const STATE_EVERY_S: f64 = 0.05;
/// How often a flying student publishes its poses, s (≤ 10 Hz).
pub const POSES_EVERY_S: f64 = 0.1;
/// How often a phone sends its drive, s (≥ 30 Hz).
pub const DRIVE_EVERY_S: f64 = 1.0 / 40.0;
/// A phone's drive older than this pushes no more, s.
pub const DRIVE_STALE_S: f64 = 0.5;
/// How far behind the lecturer a follower shows its cameras, s: one state interval and some
/// network jitter, so that there is always a later state to move towards.
pub const FOLLOW_DELAY_S: f64 = 0.12;

/// One camera of the lecturer's state: `[px, py, pz, qw, qx, qy, qz, vx, vy, vz]`, world.
pub type WirePose = [f64; 10];

/// A state of the lecturer's cameras at its clock's `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The lecturer's clock, s.
    pub t: f64,
    /// One per camera, in view order.
    pub poses: Vec<WirePose>,
}

/// A flying student's cameras as the lecturer sees them.
#[derive(Clone, Debug)]
pub struct ClassMember {
    /// The student's name.
    pub name: String,
    /// Its cameras, latest.
    pub cameras: Vec<Pose>,
    /// Where its first camera has been.
    pub trail: Trail,
}

/// This page's place in a room.
#[derive(Clone, Debug)]
pub struct RoomLink {
    /// The room's code.
    pub code: String,
    /// As what this page is in it.
    pub role: Role,
    /// The name the others see.
    pub name: String,
    /// The lecturer's token (a lecturer only; never in a link).
    token: Option<String>,
    /// This page's member id, once welcomed.
    pub id: Option<u32>,
    /// The socket is open and the server welcomed it.
    pub connected: bool,
    /// A student shows the lecturer's cameras (false: flies on its own).
    pub following: bool,
    /// Everyone in the room.
    pub members: Vec<Member>,
    /// The lecturer: its flying students, by member id.
    pub class: BTreeMap<u32, ClassMember>,
    /// The lecturer: its allowed phones' latest drives and when they came (the page's clock).
    pub phones: BTreeMap<u32, (WireDrive, f64)>,
    /// A student: the lecturer's latest setup document, until applied.
    pub setup: Option<Value>,
    /// A student: the setup applied last (its text), so that an unchanged one is not re-applied.
    pub applied_setup: String,
    /// A student: the lecturer's recent snapshots, oldest first.
    pub snapshots: VecDeque<Snapshot>,
    /// A student: the lecturer's clock minus this page's, as small as seen (the fastest arrival).
    pub clock_offset: Option<f64>,
    /// The lecturer's extras a student shows: its lesson and step, its take on the timeline.
    pub extras: Value,
    /// A phone: which of the lecturer's cameras it shows (the selected: the one it drives).
    pub lecturer_selected: usize,
    /// Why the last connection ended, when the server said.
    pub closed_because: Option<String>,
    /// The lecturer: the setup it sent last, so that it sends one when it changes.
    pub sent_setup: Option<Value>,
    outbox: Vec<String>,
    since_sent: f64,
}

impl RoomLink {
    /// A link about to connect to room `code` as `role`; `token` for the lecturer.
    #[must_use]
    pub fn new(code: String, role: Role, name: String, token: Option<String>) -> Self {
        Self {
            code,
            role,
            name,
            token,
            id: None,
            connected: false,
            following: true,
            members: Vec::new(),
            class: BTreeMap::new(),
            phones: BTreeMap::new(),
            setup: None,
            applied_setup: String::new(),
            snapshots: VecDeque::new(),
            clock_offset: None,
            extras: Value::Null,
            lecturer_selected: 0,
            closed_because: None,
            sent_setup: None,
            outbox: Vec::new(),
            since_sent: f64::INFINITY,
        }
    }

    /// The lecturer's token (a lecturer only).
    #[must_use]
    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    /// Whether this page shows the lecturer's cameras: a following student, or a phone (the view
    /// it drives).
    #[must_use]
    pub fn shows_lecturer(&self) -> bool {
        self.role == Role::Phone || (self.role == Role::Student && self.following)
    }

    /// The socket opened: say hello (again, after a reconnect: the lecturer's room is opened
    /// again with its code and token, a student resyncs from the next state).
    pub fn opened(&mut self) {
        self.outbox.clear();
        self.snapshots.clear();
        self.clock_offset = None;
        self.closed_because = None;
        // A restarted server has no setup of this room: the lecturer sends it again.
        self.sent_setup = None;
        self.outbox.push(write(&ClientMessage::Hello {
            version: VERSION,
            role: self.role,
            name: self.name.clone(),
            token: self.token.clone(),
        }));
        if self.role == Role::Student && !self.following {
            self.since_sent = f64::INFINITY;
        }
    }

    /// The socket closed, with the server's reason if it gave one.
    pub fn closed(&mut self, reason: Option<String>) {
        self.connected = false;
        self.id = None;
        self.closed_because = reason.filter(|r| !r.is_empty());
        // A phone that is gone pushes no more.
        self.phones.clear();
    }

    /// Messages for the socket, in order.
    pub fn take_outbox(&mut self) -> Vec<String> {
        std::mem::take(&mut self.outbox)
    }

    /// Queues a message.
    pub fn send(&mut self, message: &ClientMessage) {
        if self.connected || matches!(message, ClientMessage::Hello { .. }) {
            self.outbox.push(write(message));
        }
    }

    /// Whether `every` seconds have passed since the last periodic message (then counts anew).
    pub fn due(&mut self, dt: f64, every: f64) -> bool {
        self.since_sent += dt;
        if self.connected && self.since_sent >= every {
            self.since_sent = 0.0;
            true
        } else {
            false
        }
    }

    /// Reads a message from the server at the page's clock `now`.
    ///
    /// # Errors
    /// Not a message of the protocol (the link is unchanged).
    pub fn receive(&mut self, text: &str, now: f64) -> Result<(), String> {
        match read_server(text)? {
            ServerMessage::Welcome { id, .. } => {
                self.id = Some(id);
                self.connected = true;
                if self.role == Role::Student && !self.following {
                    self.send(&ClientMessage::Following { following: false });
                }
            }
            ServerMessage::Members { members } => {
                self.members = members;
                self.members_changed();
            }
            ServerMessage::Member { member } => {
                match self.members.iter_mut().find(|m| m.id == member.id) {
                    Some(m) => *m = member,
                    None => self.members.push(member),
                }
                self.members_changed();
            }
            ServerMessage::Left { id } => {
                self.members.retain(|m| m.id != id);
                self.members_changed();
            }
            ServerMessage::State { state } => self.lecturer_state(state, now),
            ServerMessage::Setup { setup } => self.setup = Some(setup),
            ServerMessage::Poses { id, name, cameras } => {
                let entry = self.class.entry(id).or_insert_with(|| ClassMember {
                    name: name.clone(),
                    cameras: Vec::new(),
                    trail: Trail::default(),
                });
                entry.name = name;
                if let Some(first) = cameras.first() {
                    entry.trail.push(now, DVec3::from_array(first.position));
                }
                entry.cameras = cameras;
            }
            ServerMessage::Landed { id } => {
                self.class.remove(&id);
            }
            ServerMessage::Drive { id, drive } => {
                self.phones.insert(id, (drive, now));
            }
        }
        Ok(())
    }

    /// Who left takes its cameras along; a phone no longer allowed pushes no more.
    fn members_changed(&mut self) {
        let members = &self.members;
        self.class.retain(|id, _| members.iter().any(|m| m.id == *id));
        self.phones.retain(|id, _| members.iter().any(|m| m.id == *id && m.allowed));
    }

    fn lecturer_state(&mut self, state: Value, now: f64) {
        let t = state.get("t").and_then(Value::as_f64).unwrap_or(now);
        let poses: Vec<WirePose> = state
            .get("poses")
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(|p| serde_json::from_value::<WirePose>(p.clone()).ok()).collect())
            .unwrap_or_default();
        if poses.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
            return;
        }
        // The smallest offset seen is the fastest delivery: later states are shown that far behind.
        let offset = t - now;
        self.clock_offset = Some(self.clock_offset.map_or(offset, |o: f64| o.min(offset)));
        if self.snapshots.back().is_some_and(|s| t < s.t) {
            self.snapshots.clear(); // the lecturer's page reloaded: its clock started over
            self.clock_offset = Some(offset);
        }
        self.snapshots.push_back(Snapshot { t, poses });
        while self.snapshots.len() > 16 {
            self.snapshots.pop_front();
        }
        self.extras = serde_json::json!({ "lesson": state.get("lesson").cloned().unwrap_or(Value::Null), "take": state.get("take").cloned().unwrap_or(Value::Null) });
    }

    /// A follower's cameras at the page's clock `now`: between the two snapshots either side of
    /// the lecturer's time [`FOLLOW_DELAY_S`] ago (positions lerped, orientations slerped), or the
    /// latest when there is none later (a still lecturer: exactly its poses).
    #[must_use]
    pub fn follow_poses(&self, now: f64) -> Option<Vec<WirePose>> {
        let latest = self.snapshots.back()?;
        let at = now + self.clock_offset.unwrap_or(0.0) - FOLLOW_DELAY_S;
        let Some(i) = self.snapshots.iter().position(|s| s.t > at) else { return Some(latest.poses.clone()) };
        if i == 0 {
            return Some(self.snapshots[0].poses.clone());
        }
        let (a, b) = (&self.snapshots[i - 1], &self.snapshots[i]);
        if a.poses.len() != b.poses.len() {
            return Some(b.poses.clone());
        }
        let f = ((at - a.t) / (b.t - a.t)).clamp(0.0, 1.0);
        Some(a.poses.iter().zip(&b.poses).map(|(p, q)| blend(p, q, f)).collect())
    }

    /// The sum of the allowed phones' drives fresher than [`DRIVE_STALE_S`] at `now`.
    #[must_use]
    pub fn phone_drive(&self, now: f64) -> Option<WireDrive> {
        let fresh: Vec<&WireDrive> = self.phones.values().filter(|(_, at)| now - at <= DRIVE_STALE_S).map(|(d, _)| d).collect();
        if fresh.is_empty() {
            return None;
        }
        let mut sum = WireDrive::default();
        for d in fresh {
            for i in 0..3 {
                sum.force[i] += d.force[i];
                sum.torque[i] += d.torque[i];
            }
            sum.brake |= d.brake;
        }
        Some(sum)
    }
}

/// Between two poses: position and velocity lerped, orientation slerped (the shorter way).
fn blend(p: &WirePose, q: &WirePose, f: f64) -> WirePose {
    let pa = DVec3::new(p[0], p[1], p[2]);
    let pb = DVec3::new(q[0], q[1], q[2]);
    let qa = DQuat::from_xyzw(p[4], p[5], p[6], p[3]).normalize();
    let qb = DQuat::from_xyzw(q[4], q[5], q[6], q[3]).normalize();
    let va = DVec3::new(p[7], p[8], p[9]);
    let vb = DVec3::new(q[7], q[8], q[9]);
    let pos = pa.lerp(pb, f);
    let rot = qa.slerp(qb, f);
    let vel = va.lerp(vb, f);
    [pos.x, pos.y, pos.z, rot.w, rot.x, rot.y, rot.z, vel.x, vel.y, vel.z]
}
