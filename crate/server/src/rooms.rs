//! The rooms this server holds: each a code, its lecturer's token, who is in it, and the channels
//! that carry the lecturer's state to the students and the students' poses and phones' drives to
//! the lecturer. Everything a member receives is a *latest value* (a `watch` channel, or a map of
//! the latest message per sender): a slow member skips to the newest state and never holds up the
//! others, and the server's memory per room stays bounded.

use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, MutexGuard, Weak};
use std::time::{Duration, Instant};

use physcam_protocol::{CODE_ALPHABET, CODE_LEN, MAX_MEMBERS, Member, Refusal, Role, ServerMessage, write};
use tokio::sync::{Notify, watch};

/// Every room, by code.
pub struct Rooms {
    rooms: Mutex<HashMap<String, Arc<Room>>>,
    idle: Duration,
}

/// One room.
pub struct Room {
    /// Its code.
    pub code: String,
    token: String,
    members: Mutex<Members>,
    /// The lecturer's latest state, as the students receive it (`ServerMessage::State`'s text).
    pub state: watch::Sender<Option<Arc<str>>>,
    /// The member list, as everyone receives it (`ServerMessage::Members`'s text).
    pub roster: watch::Sender<Arc<str>>,
    /// Which lecturer connection is the room's: a new one closes the one before.
    pub lecturer: watch::Sender<u64>,
    /// What waits for the lecturer: the latest poses and drives per member, and who landed.
    inbox: Mutex<Inbox>,
    /// Wakes the lecturer's connection when its inbox has something.
    pub mail: Notify,
}

struct Members {
    next_id: u32,
    list: Vec<Member>,
    /// When the room last had no one in it (None while someone is).
    empty_since: Option<Instant>,
}

/// The lecturer's inbox: per member, its latest message (text), in member order.
#[derive(Default)]
pub struct Inbox {
    /// Messages to send, latest per member (poses, drives, landings).
    pub latest: BTreeMap<u32, Arc<str>>,
}

/// Takes a lock even if a thread panicked holding it (the data is still consistent: each update
/// is one assignment).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// `n` bytes from the operating system's CSPRNG.
fn random_bytes<const N: usize>() -> Result<[u8; N], String> {
    let mut b = [0u8; N];
    getrandom::fill(&mut b).map_err(|e| format!("the system's random number generator failed: {e}"))?;
    Ok(b)
}

/// A fresh room code: uniform over the alphabet (bytes past the last whole multiple of its size
/// are drawn again, so no character is likelier).
fn new_code() -> Result<String, String> {
    let n = CODE_ALPHABET.len();
    let limit = 256 - 256 % n;
    let mut code = String::with_capacity(CODE_LEN);
    while code.len() < CODE_LEN {
        for b in random_bytes::<16>()? {
            if usize::from(b) < limit && code.len() < CODE_LEN {
                code.push(char::from(CODE_ALPHABET[usize::from(b) % n]));
            }
        }
    }
    Ok(code)
}

/// A lecturer's token: 128 random bits as hex.
fn new_token() -> Result<String, String> {
    Ok(random_bytes::<16>()?.iter().map(|b| format!("{b:02x}")).collect())
}

/// Whether two tokens are equal, in time that does not depend on where they differ.
fn same_token(a: &str, b: &str) -> bool {
    a.len() == b.len() && a.bytes().zip(b.bytes()).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

impl Rooms {
    /// No rooms; an empty room closes after `idle`.
    #[must_use]
    pub fn new(idle: Duration) -> Self {
        Self { rooms: Mutex::new(HashMap::new()), idle }
    }

    /// Opens a room: its code and the lecturer's token.
    ///
    /// # Errors
    /// The random number generator failed.
    pub fn open(&self) -> Result<(String, String), String> {
        let token = new_token()?;
        let mut rooms = lock(&self.rooms);
        let code = loop {
            let code = new_code()?;
            if !rooms.contains_key(&code) {
                break code;
            }
        };
        rooms.insert(code.clone(), Arc::new(Room::new(code.clone(), token.clone())));
        Ok((code, token))
    }

    /// How many rooms are open.
    #[must_use]
    pub fn len(&self) -> usize {
        lock(&self.rooms).len()
    }

    /// Whether none is.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Joins room `code` as `role` named `name`: the room and the member's id.
    ///
    /// # Errors
    /// No such room (a lecturer with a token opens it again: the server restarted), the wrong
    /// token, or a full room.
    pub fn join(&self, code: &str, role: Role, name: &str, token: Option<&str>) -> Result<(Arc<Room>, u32), Refusal> {
        let room = {
            let mut rooms = lock(&self.rooms);
            match (rooms.get(code), role, token) {
                (Some(room), Role::Lecturer, Some(t)) if same_token(&room.token, t) => room.clone(),
                (Some(_), Role::Lecturer, _) => return Err(Refusal::WrongToken),
                (Some(room), _, _) => room.clone(),
                // A server that restarted forgot its rooms: the lecturer's page opens its room
                // again with the code and token it holds (a token as this server makes them).
                (None, Role::Lecturer, Some(t)) if t.len() == 32 && t.bytes().all(|b| b.is_ascii_hexdigit()) => {
                    let room = Arc::new(Room::new(code.to_owned(), t.to_owned()));
                    rooms.insert(code.to_owned(), room.clone());
                    room
                }
                (None, Role::Lecturer, _) => return Err(Refusal::WrongToken),
                (None, _, _) => return Err(Refusal::NoRoom),
            }
        };
        let id = room.add(role, name)?;
        Ok((room, id))
    }

    /// Closes the rooms empty for longer than `idle`, every few seconds, while the rooms exist.
    pub async fn sweep(rooms: Weak<Rooms>) {
        loop {
            let Some(every) = rooms.upgrade().map(|r| (r.idle / 4).clamp(Duration::from_millis(50), Duration::from_secs(30))) else {
                return;
            };
            tokio::time::sleep(every).await;
            let Some(rooms) = rooms.upgrade() else { return };
            let idle = rooms.idle;
            lock(&rooms.rooms).retain(|_, room| lock(&room.members).empty_since.is_none_or(|t| t.elapsed() <= idle));
        }
    }
}

impl Room {
    fn new(code: String, token: String) -> Self {
        Self {
            code,
            token,
            members: Mutex::new(Members { next_id: 1, list: Vec::new(), empty_since: Some(Instant::now()) }),
            state: watch::Sender::new(None),
            roster: watch::Sender::new(Arc::from(write(&ServerMessage::Members { members: Vec::new() }))),
            lecturer: watch::Sender::new(0),
            inbox: Mutex::new(Inbox::default()),
            mail: Notify::new(),
        }
    }

    fn add(&self, role: Role, name: &str) -> Result<u32, Refusal> {
        let mut m = lock(&self.members);
        if m.list.len() >= MAX_MEMBERS {
            return Err(Refusal::Full);
        }
        let id = m.next_id;
        m.next_id += 1;
        let name: String = name.chars().filter(|c| !c.is_control()).take(40).collect();
        let name = if name.trim().is_empty() { format!("{} {id}", role_name(role)) } else { name };
        m.list.push(Member { id, name, role, following: true, allowed: false });
        m.empty_since = None;
        self.publish_roster(&m);
        drop(m);
        if role == Role::Lecturer {
            self.lecturer.send_modify(|g| *g += 1);
        }
        Ok(id)
    }

    /// Takes member `id` out; what the lecturer held of it goes (a phone's drive becomes zero).
    pub fn remove(&self, id: u32) {
        let mut m = lock(&self.members);
        let gone = m.list.iter().position(|x| x.id == id).map(|i| m.list.remove(i));
        if m.list.is_empty() {
            m.empty_since = Some(Instant::now());
        }
        self.publish_roster(&m);
        drop(m);
        match gone {
            Some(Member { role: Role::Phone, allowed: true, .. }) => {
                self.to_lecturer(id, &ServerMessage::Drive { id, drive: physcam_protocol::Drive::default() });
            }
            Some(Member { role: Role::Student, following: false, .. }) => self.to_lecturer(id, &ServerMessage::Landed { id }),
            _ => {}
        }
    }

    /// Member `id`'s entry now.
    #[must_use]
    pub fn member(&self, id: u32) -> Option<Member> {
        lock(&self.members).list.iter().find(|x| x.id == id).cloned()
    }

    /// Changes member `id` (following, allowed); everyone gets the new list.
    pub fn update(&self, id: u32, change: impl FnOnce(&mut Member)) {
        let mut m = lock(&self.members);
        if let Some(x) = m.list.iter_mut().find(|x| x.id == id) {
            let before = x.clone();
            change(x);
            if *x != before {
                self.publish_roster(&m);
            }
        }
    }

    fn publish_roster(&self, m: &Members) {
        self.roster.send_replace(Arc::from(write(&ServerMessage::Members { members: m.list.clone() })));
    }

    /// Puts `message` for the lecturer as member `id`'s latest (replacing the one before) and
    /// wakes the lecturer's connection.
    pub fn to_lecturer(&self, id: u32, message: &ServerMessage) {
        lock(&self.inbox).latest.insert(id, Arc::from(write(message)));
        self.mail.notify_one();
    }

    /// What waits for the lecturer, emptied.
    pub fn take_mail(&self) -> Vec<Arc<str>> {
        std::mem::take(&mut lock(&self.inbox).latest).into_values().collect()
    }
}

fn role_name(role: Role) -> &'static str {
    match role {
        Role::Lecturer => "lecturer",
        Role::Student => "student",
        Role::Phone => "phone",
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_well_formed_and_tokens_long() {
        for _ in 0..100 {
            assert!(physcam_protocol::is_code(&new_code().unwrap()));
            let t = new_token().unwrap();
            assert!(t.len() == 32 && t.bytes().all(|b| b.is_ascii_hexdigit()));
        }
    }

    #[test]
    fn tokens_compare_exactly() {
        assert!(same_token("abc", "abc"));
        assert!(!same_token("abc", "abd") && !same_token("abc", "ab") && !same_token("", "a"));
    }
}
