//! The rooms this server holds: each a code, its lecturer's token, who is in it, and the channels
//! that carry the lecturer's state to the students and the students' poses and phones' drives to
//! the lecturer. Everything a member receives is a *latest value* (a `watch` channel, or a map of
//! the latest message per sender): a slow member skips to the newest state and never holds up the
//! others, and the server's memory per room stays bounded.

use std::collections::{BTreeMap, HashMap, VecDeque};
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
    /// The lecturer's latest setup, as the students receive it (`ServerMessage::Setup`'s text).
    pub setup: watch::Sender<Option<Arc<str>>>,
    /// The member list's version: each member sends the changes after the one it has
    /// ([`Room::roster_since`]).
    pub roster: watch::Sender<u64>,
    /// Which lecturer connection is the room's: a new one closes the one before.
    pub lecturer: watch::Sender<u64>,
    /// What waits for the lecturer: the latest poses and drives per member, and who landed.
    inbox: Mutex<Inbox>,
    /// Wakes the lecturer's connection when its inbox has something.
    pub mail: Notify,
}

/// How many of the member list's latest changes a room keeps for members that are behind; one
/// further behind gets the whole list.
const ROSTER_LOG: usize = 64;
/// How many entries of the whole list go in its first message (the rest follow one a message).
const WHOLE_LIST_FIRST: usize = 16;

struct Members {
    next_id: u32,
    list: Vec<Member>,
    /// The list's version (a change each).
    version: u64,
    /// The latest changes (`ServerMessage::Member` / `Left` text), by the version each made.
    changes: VecDeque<(u64, Arc<str>)>,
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
            members: Mutex::new(Members {
                next_id: 1,
                list: Vec::new(),
                version: 0,
                changes: VecDeque::new(),
                empty_since: Some(Instant::now()),
            }),
            state: watch::Sender::new(None),
            setup: watch::Sender::new(None),
            roster: watch::Sender::new(0),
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
        let member = Member { id, name, role, following: true, allowed: false };
        m.list.push(member.clone());
        m.empty_since = None;
        self.changed(&mut m, &ServerMessage::Member { member });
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
        if gone.is_some() {
            self.changed(&mut m, &ServerMessage::Left { id });
        }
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

    /// Changes member `id` (following, allowed); everyone gets its new entry.
    pub fn update(&self, id: u32, change: impl FnOnce(&mut Member)) {
        let mut m = lock(&self.members);
        if let Some(x) = m.list.iter_mut().find(|x| x.id == id) {
            let before = x.clone();
            change(x);
            if *x != before {
                let member = x.clone();
                self.changed(&mut m, &ServerMessage::Member { member });
            }
        }
    }

    /// Logs a change to the member list and wakes every member's connection to send it.
    fn changed(&self, m: &mut Members, change: &ServerMessage) {
        m.version += 1;
        let version = m.version;
        m.changes.push_back((version, Arc::from(write(change))));
        while m.changes.len() > ROSTER_LOG {
            m.changes.pop_front();
        }
        self.roster.send_replace(version);
    }

    /// What a member that has the list at version `known` is sent to have it now: the changes
    /// since, or the whole list when it has none yet (`known` 0) or is further behind than the
    /// log reaches. Returns the version it then has.
    pub fn roster_since(&self, known: u64) -> (u64, Vec<Arc<str>>) {
        let m = lock(&self.members);
        let logged = m.changes.front().is_some_and(|(v, _)| *v <= known + 1);
        if known == 0 || !logged {
            // The list's first entries, then one message per further entry: no message larger than
            // the state's (the socket keeps its largest message's buffer).
            let (first, rest) = m.list.split_at(m.list.len().min(WHOLE_LIST_FIRST));
            let mut texts = vec![Arc::from(write(&ServerMessage::Members { members: first.to_vec() }))];
            texts.extend(rest.iter().map(|member| Arc::from(write(&ServerMessage::Member { member: member.clone() }))));
            return (m.version, texts);
        }
        (m.version, m.changes.iter().filter(|(v, _)| *v > known).map(|(_, t)| t.clone()).collect())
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
    fn a_member_behind_gets_the_changes_since_or_the_whole_list_past_the_log() {
        let room = Room::new("ABCD2345".into(), new_token().unwrap());
        for i in 0..(ROSTER_LOG + 6) {
            room.add(Role::Student, &format!("s{i}")).unwrap();
        }
        let version = *room.roster.borrow();
        assert_eq!(version, (ROSTER_LOG + 6) as u64);
        // The whole list: its first entries, then the others one by one, in order.
        let whole = |texts: &[Arc<str>]| {
            let mut list = Vec::new();
            for t in texts {
                match physcam_protocol::read_server(t).unwrap() {
                    ServerMessage::Members { members } => list = members,
                    ServerMessage::Member { member } => list.push(member),
                    other => panic!("{other:?}"),
                }
            }
            list.iter().map(|m| m.name.clone()).collect::<Vec<_>>() == (0..ROSTER_LOG + 6).map(|i| format!("s{i}")).collect::<Vec<_>>()
                && texts.len() == ROSTER_LOG + 6 - WHOLE_LIST_FIRST + 1
        };
        let (v, texts) = room.roster_since(0);
        assert!(v == version && whole(&texts), "a new member: the whole list");
        let (_, texts) = room.roster_since(version - 2);
        assert_eq!(texts.len(), 2, "two behind: the two changes");
        assert!(texts.iter().all(|t| matches!(physcam_protocol::read_server(t), Ok(ServerMessage::Member { .. }))));
        let (_, texts) = room.roster_since(3);
        assert!(whole(&texts), "further behind than the log: the whole list");
        assert!(room.roster_since(version).1.is_empty(), "up to date: nothing");
    }

    #[test]
    fn tokens_compare_exactly() {
        assert!(same_token("abc", "abc"));
        assert!(!same_token("abc", "abd") && !same_token("abc", "ab") && !same_token("", "a"));
    }
}
