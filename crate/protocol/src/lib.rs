//! The rooms protocol: what a page (lecturer, student or phone) and the room server say to each
//! other over the WebSocket at `/room/CODE`, as JSON text messages. One definition, used by the
//! server and the wasm alike, versioned by [`VERSION`]: a page speaking another version is told so
//! and closed, rather than misread.
//!
//! A connection starts with the page's [`ClientMessage::Hello`]; the server answers
//! [`ServerMessage::Welcome`] (or closes with a reason). From then on:
//! - the lecturer publishes the room's state ([`ClientMessage::State`]: its cameras' poses, lesson,
//!   take, as the page's own document; the server does not read it), its setup when that changes
//!   ([`ClientMessage::Setup`]: its views and their parameters) and allows phones;
//! - a student receives that state (the latest only: a slow student skips to it) and, flying on its
//!   own, publishes its cameras' poses ([`ClientMessage::Poses`]), which reach the lecturer;
//! - a phone receives the state too (it shows the view it drives) and, once allowed, publishes
//!   its drive ([`ClientMessage::Drive`]), which reaches the lecturer's live input.
//!
//! Everyone receives the member list ([`ServerMessage::Members`]) when it joins, and each change
//! to it after that ([`ServerMessage::Member`], [`ServerMessage::Left`]).

use serde::{Deserialize, Serialize};

/// The protocol's version: a [`ClientMessage::Hello`] with another is refused.
pub const VERSION: u32 = 2;
/// The largest message a page may send, bytes.
pub const MAX_MESSAGE_BYTES: usize = 64 * 1024;
/// The most messages a connection may send in a second (a burst of that many, refilled over a second).
pub const MAX_MESSAGES_PER_SECOND: u32 = 200;
/// The most members (lecturer, students and phones) in one room.
pub const MAX_MEMBERS: usize = 200;
/// A room code's length.
pub const CODE_LEN: usize = 8;
/// The characters of a room code: capitals and digits without the ones read as each other
/// (0/O, 1/I/L), so a code read off a projector is typed right.
pub const CODE_ALPHABET: &[u8] = b"23456789ABCDEFGHJKMNPQRSTUVWXYZ";

/// Whether `code` is a well-formed room code.
#[must_use]
pub fn is_code(code: &str) -> bool {
    code.len() == CODE_LEN && code.bytes().all(|b| CODE_ALPHABET.contains(&b))
}

/// What a member is in its room.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Role {
    /// Opened the room and holds its token: publishes its state, allows phones.
    Lecturer,
    /// Follows the lecturer, or flies on its own.
    Student,
    /// A phone as the lecturer's wireless 3D mouse, once allowed.
    Phone,
}

/// A camera's pose, world metres; orientation `[w, x, y, z]`, body → world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// The camera's name.
    pub name: String,
    /// Position, m.
    pub position: [f64; 3],
    /// Orientation `[w, x, y, z]`.
    pub orientation: [f64; 4],
}

/// A phone's drive, as a 3D mouse's: body-frame force (N) and torque (N·m), and the brake.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Drive {
    /// Force, N, body frame.
    pub force: [f64; 3],
    /// Torque, N·m, body frame.
    pub torque: [f64; 3],
    /// The brake held.
    #[serde(default)]
    pub brake: bool,
}

/// From a page to the server.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "camelCase", deny_unknown_fields)]
pub enum ClientMessage {
    /// The first message: who this is. A lecturer gives the room's token (a room the server does
    /// not know, after a restart, is opened again with that code and token).
    Hello {
        /// [`VERSION`].
        version: u32,
        /// As what it joins.
        role: Role,
        /// The name shown to the others (at most 40 characters are kept).
        name: String,
        /// The lecturer's token.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        token: Option<String>,
    },
    /// The lecturer's state for the students, the page's own document (the server passes it on):
    /// what changes every frame (its cameras' poses, its clock, its lesson step and take).
    State {
        /// The document.
        state: serde_json::Value,
    },
    /// The lecturer's setup (its views, their parameters, the selection, the overview), sent when
    /// it changes: it is most of what a student shows, and seldom changes while the poses do.
    Setup {
        /// The setup document (the share link's).
        setup: serde_json::Value,
    },
    /// A student's cameras while it flies on its own.
    Poses {
        /// Its cameras.
        cameras: Vec<Pose>,
    },
    /// A student follows the lecturer again (true) or flies on its own (false).
    Following {
        /// Following.
        following: bool,
    },
    /// A phone's drive (ignored until the lecturer allows the phone).
    Drive(Drive),
    /// The lecturer allows the phone `id` to drive.
    Allow {
        /// The phone's member id.
        id: u32,
    },
}

/// One member as the others see it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Member {
    /// Its id in the room.
    pub id: u32,
    /// Its name.
    pub name: String,
    /// As what it joined.
    #[serde(rename = "as")]
    pub role: Role,
    /// A student following the lecturer (false: flying on its own); a lecturer or phone: true.
    pub following: bool,
    /// A phone the lecturer allowed to drive (others: false).
    pub allowed: bool,
}

/// From the server to a page.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "camelCase")]
pub enum ServerMessage {
    /// The answer to [`ClientMessage::Hello`].
    Welcome {
        /// [`VERSION`].
        version: u32,
        /// The room's code.
        code: String,
        /// This member's id.
        id: u32,
        /// As what it joined.
        #[serde(rename = "as")]
        role: Role,
    },
    /// The lecturer's latest state (to students, and to phones: a phone shows the view it drives).
    State {
        /// The lecturer's document.
        state: serde_json::Value,
    },
    /// The lecturer's latest setup (to students and phones: on joining, and when it changes).
    Setup {
        /// The setup document.
        setup: serde_json::Value,
    },
    /// Who is in the room: every member, to a member that joined (or fell behind the changes).
    Members {
        /// Every member, in joining order.
        members: Vec<Member>,
    },
    /// A member joined, or changed (following, allowed): its entry, new or in place of the old.
    /// (One member per change, not the whole list: a class of a hundred joining would otherwise
    /// send each member a list of up to a hundred each time.)
    Member {
        /// The entry.
        member: Member,
    },
    /// A member left.
    Left {
        /// Its id.
        id: u32,
    },
    /// A student's cameras (to the lecturer), the latest only.
    Poses {
        /// The student.
        id: u32,
        /// Its name.
        name: String,
        /// Its cameras.
        cameras: Vec<Pose>,
    },
    /// A student stopped flying on its own, or left: its cameras go (to the lecturer).
    Landed {
        /// The student.
        id: u32,
    },
    /// An allowed phone's drive (to the lecturer), the latest only; zero when the phone left.
    Drive {
        /// The phone.
        id: u32,
        /// Its drive.
        drive: Drive,
    },
}

/// Why the server closes a connection: said in the WebSocket close frame's reason (a sentence).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// The first message was not a hello.
    NoHello,
    /// Another protocol version.
    Version(u32),
    /// Not a room code.
    BadCode,
    /// No such room (and not its lecturer, who would open it again).
    NoRoom,
    /// A lecturer without the room's token.
    WrongToken,
    /// The room has [`MAX_MEMBERS`].
    Full,
    /// A message over [`MAX_MESSAGE_BYTES`].
    TooLarge(usize),
    /// More than [`MAX_MESSAGES_PER_SECOND`].
    TooMany,
    /// Not a message of this protocol.
    Malformed(String),
    /// A message this member may not send.
    NotAllowed(&'static str),
    /// The room's lecturer opened it again elsewhere.
    Replaced,
}

impl Refusal {
    /// The close frame's reason (a close reason is at most 123 bytes).
    #[must_use]
    pub fn reason(&self) -> String {
        let text = match self {
            Refusal::NoHello => "the first message must be a hello".to_owned(),
            Refusal::Version(v) => format!("this server speaks protocol {VERSION}, not {v}: reload the page"),
            Refusal::BadCode => format!("not a room code ({CODE_LEN} letters and digits)"),
            Refusal::NoRoom => "no such room: check the code, or wait for the lecturer to open it".to_owned(),
            Refusal::WrongToken => "joining as the lecturer needs the room's token".to_owned(),
            Refusal::Full => format!("the room is full ({MAX_MEMBERS} members)"),
            Refusal::TooLarge(n) => format!("a message of {n} bytes is over the {MAX_MESSAGE_BYTES}-byte limit"),
            Refusal::TooMany => format!("more than {MAX_MESSAGES_PER_SECOND} messages a second"),
            Refusal::Malformed(why) => format!("not a room message: {why}"),
            Refusal::NotAllowed(what) => format!("not allowed: {what}"),
            Refusal::Replaced => "the lecturer opened this room again elsewhere".to_owned(),
        };
        truncate(text, 123)
    }

    /// The close frame's code: 1008 (policy) for a refusal, 1009 for a message too large, 1003
    /// for one that is not of this protocol.
    #[must_use]
    pub fn close_code(&self) -> u16 {
        match self {
            Refusal::TooLarge(_) => 1009,
            Refusal::Malformed(_) | Refusal::NoHello => 1003,
            _ => 1008,
        }
    }
}

/// `text` cut to at most `bytes` bytes on a character boundary.
fn truncate(mut text: String, bytes: usize) -> String {
    if text.len() > bytes {
        let mut end = bytes;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        text.truncate(end);
    }
    text
}

/// Reads a page's message.
///
/// # Errors
/// Not JSON, or not one of [`ClientMessage`]'s: the refusal, with serde's reason.
pub fn read_client(text: &str) -> Result<ClientMessage, Refusal> {
    serde_json::from_str(text).map_err(|e| Refusal::Malformed(e.to_string()))
}

/// Reads the server's message (the wasm's side).
///
/// # Errors
/// Not one of [`ServerMessage`]'s.
pub fn read_server(text: &str) -> Result<ServerMessage, String> {
    serde_json::from_str(text).map_err(|e| format!("not a room server message: {e}"))
}

/// A message as its JSON text.
#[must_use]
pub fn write<T: Serialize>(message: &T) -> String {
    // The protocol's types hold only strings, numbers, bools and JSON values: always serialisable.
    serde_json::to_string(message).unwrap_or_default()
}
