//! One member's WebSocket: its hello, then what it sends (checked against its role, the size and
//! rate limits) and what the room has for it (the latest state, the member list, the lecturer's
//! mail). A refusal closes this connection with its reason — never the room, never another member.

use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::extract::ws::{CloseFrame, Message, WebSocket};
use physcam_protocol::{
    ClientMessage, MAX_MESSAGE_BYTES, MAX_MESSAGES_PER_SECOND, Refusal, Role, ServerMessage, VERSION, is_code, read_client, write,
};

use crate::rooms::{Room, Rooms};

/// How long a new connection has to say hello.
const HELLO_WITHIN: Duration = Duration::from_secs(10);
/// The most cameras a student's poses may carry (a page shows at most four views).
const MAX_CAMERAS: usize = 8;

/// Runs the connection to its end; a refusal is said in the close frame.
pub async fn run(mut socket: WebSocket, code: String, rooms: Arc<Rooms>) {
    if let Err(refusal) = serve(&mut socket, &code, &rooms).await {
        let frame = CloseFrame { code: refusal.close_code(), reason: refusal.reason().into() };
        let _ = socket.send(Message::Close(Some(frame))).await;
    }
}

/// A token bucket: [`MAX_MESSAGES_PER_SECOND`] at once, refilled at that rate.
struct Bucket {
    tokens: f64,
    last: Instant,
}

impl Bucket {
    fn new() -> Self {
        Self { tokens: f64::from(MAX_MESSAGES_PER_SECOND), last: Instant::now() }
    }

    fn take(&mut self) -> bool {
        let rate = f64::from(MAX_MESSAGES_PER_SECOND);
        let now = Instant::now();
        self.tokens = (self.tokens + now.duration_since(self.last).as_secs_f64() * rate).min(rate);
        self.last = now;
        if self.tokens >= 1.0 {
            self.tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

/// The next text message, within the limits; `None` once the page has gone.
async fn next_text(socket: &mut WebSocket, bucket: &mut Bucket) -> Result<Option<String>, Refusal> {
    loop {
        let message = match socket.recv().await {
            Some(Ok(m)) => m,
            // Gone (or the transport failed): nothing to say to it.
            Some(Err(_)) | None => return Ok(None),
        };
        match message {
            Message::Text(text) => {
                if !bucket.take() {
                    return Err(Refusal::TooMany);
                }
                if text.len() > MAX_MESSAGE_BYTES {
                    return Err(Refusal::TooLarge(text.len()));
                }
                return Ok(Some(text.as_str().to_owned()));
            }
            Message::Binary(bytes) => {
                if bytes.len() > MAX_MESSAGE_BYTES {
                    return Err(Refusal::TooLarge(bytes.len()));
                }
                return Err(Refusal::Malformed("a binary message (the protocol is JSON text)".into()));
            }
            Message::Close(_) => return Ok(None),
            Message::Ping(_) | Message::Pong(_) => {
                if !bucket.take() {
                    return Err(Refusal::TooMany);
                }
            }
        }
    }
}

async fn serve(socket: &mut WebSocket, code: &str, rooms: &Rooms) -> Result<(), Refusal> {
    if !is_code(code) {
        return Err(Refusal::BadCode);
    }
    let mut bucket = Bucket::new();
    let Some(first) = tokio::time::timeout(HELLO_WITHIN, next_text(socket, &mut bucket)).await.map_err(|_| Refusal::NoHello)?? else {
        return Ok(());
    };
    let ClientMessage::Hello { version, role, name, token } = read_client(&first)? else { return Err(Refusal::NoHello) };
    if version != VERSION {
        return Err(Refusal::Version(version));
    }
    let (room, id) = rooms.join(code, role, &name, token.as_deref())?;
    let result = member(socket, &room, id, role, &mut bucket).await;
    room.remove(id);
    result
}

/// Sends `text`; false when the page has gone.
async fn send(socket: &mut WebSocket, text: &str) -> bool {
    socket.send(Message::Text(text.to_owned().into())).await.is_ok()
}

async fn member(socket: &mut WebSocket, room: &Room, id: u32, role: Role, bucket: &mut Bucket) -> Result<(), Refusal> {
    if !send(socket, &write(&ServerMessage::Welcome { version: VERSION, code: room.code.clone(), id, role })).await {
        return Ok(());
    }
    // Each receiver starts "changed", so a late joiner gets the latest at once.
    let mut roster = room.roster.subscribe();
    roster.mark_changed();
    // The member list's version this page has (0: none yet, so it gets the whole list first).
    let mut known = 0;
    let mut state = room.state.subscribe();
    state.mark_changed();
    let mut setup = room.setup.subscribe();
    setup.mark_changed();
    let mut lecturer = room.lecturer.subscribe();
    let me = *lecturer.borrow_and_update();
    loop {
        tokio::select! {
            // In this order, so that a setup goes out before the state that goes with it.
            biased;
            incoming = next_text(socket, bucket) => {
                let Some(text) = incoming? else { return Ok(()) };
                handle(room, id, role, read_client(&text)?)?;
            }
            Ok(()) = roster.changed() => {
                roster.mark_unchanged();
                let (version, texts) = room.roster_since(known);
                known = version;
                for text in texts {
                    if !send(socket, &text).await {
                        return Ok(());
                    }
                }
            }
            // A phone shows the lecturer's view it drives, as a student shows it.
            Ok(()) = setup.changed(), if role != Role::Lecturer => {
                let text = setup.borrow_and_update().clone();
                if let Some(text) = text && !send(socket, &text).await {
                    return Ok(());
                }
            }
            Ok(()) = state.changed(), if role != Role::Lecturer => {
                let text = state.borrow_and_update().clone();
                if let Some(text) = text && !send(socket, &text).await {
                    return Ok(());
                }
            }
            () = room.mail.notified(), if role == Role::Lecturer => {
                for text in room.take_mail() {
                    if !send(socket, &text).await {
                        return Ok(());
                    }
                }
            }
            Ok(()) = lecturer.changed(), if role == Role::Lecturer => {
                if *lecturer.borrow_and_update() != me {
                    return Err(Refusal::Replaced);
                }
            }
        }
    }
}

/// Applies one message from member `id`.
fn handle(room: &Room, id: u32, role: Role, message: ClientMessage) -> Result<(), Refusal> {
    match (role, message) {
        (_, ClientMessage::Hello { .. }) => Err(Refusal::NotAllowed("a second hello")),
        (Role::Lecturer, ClientMessage::Setup { setup }) => {
            room.setup.send_replace(Some(Arc::from(write(&ServerMessage::Setup { setup }))));
            Ok(())
        }
        (Role::Lecturer, ClientMessage::State { state }) => {
            room.state.send_replace(Some(Arc::from(write(&ServerMessage::State { state }))));
            Ok(())
        }
        (Role::Lecturer, ClientMessage::Allow { id: phone }) => {
            // An id that is not a phone here (it left, or never was) changes nothing.
            if room.member(phone).is_some_and(|m| m.role == Role::Phone) {
                room.update(phone, |m| m.allowed = true);
            }
            Ok(())
        }
        (Role::Student, ClientMessage::Poses { cameras }) => {
            if cameras.len() > MAX_CAMERAS {
                return Err(Refusal::NotAllowed("more than 8 cameras in a pose"));
            }
            if cameras.iter().any(|c| !c.position.iter().chain(&c.orientation).all(|v| v.is_finite())) {
                return Err(Refusal::Malformed("a pose that is not finite".into()));
            }
            room.update(id, |m| m.following = false);
            let name = room.member(id).map(|m| m.name).unwrap_or_default();
            room.to_lecturer(id, &ServerMessage::Poses { id, name, cameras });
            Ok(())
        }
        (Role::Student, ClientMessage::Following { following }) => {
            room.update(id, |m| m.following = following);
            if following {
                room.to_lecturer(id, &ServerMessage::Landed { id });
            }
            Ok(())
        }
        (Role::Phone, ClientMessage::Drive(drive)) => {
            // Before the lecturer allows it, a phone's drive goes nowhere.
            if room.member(id).is_some_and(|m| m.allowed) {
                room.to_lecturer(id, &ServerMessage::Drive { id, drive });
            }
            Ok(())
        }
        (Role::Lecturer, _) => Err(Refusal::NotAllowed("a lecturer sends its state and allows phones")),
        (Role::Student, _) => Err(Refusal::NotAllowed("a student sends its poses and whether it follows")),
        (Role::Phone, _) => Err(Refusal::NotAllowed("a phone sends its drive")),
    }
}
