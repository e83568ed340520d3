//! Rooms over real WebSockets (tokio-tungstenite clients against the server on loopback): a late
//! joiner gets the latest state, a student that stops reading holds up no one, oversize, flooding,
//! binary and garbage messages and a wrong token close only their own connection with a reason, a
//! restarted server takes the lecturer's room back, phones drive only once allowed and stop when
//! they go, students' poses reach the lecturer, idle rooms close, a full room refuses.
#![allow(missing_docs, clippy::unwrap_used)]

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use physcam_protocol::{ClientMessage, Drive, MAX_MEMBERS, Member, Pose, Role, ServerMessage, VERSION, read_server, write};
use physcam_server::{Config, Rooms, router};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite::Message;

type Ws = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

const WAIT: Duration = Duration::from_secs(5);

async fn start(idle: Duration) -> (SocketAddr, Arc<Rooms>, tokio::task::JoinHandle<()>) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let (app, rooms) = router(&Config { roots: Vec::new(), idle });
    let task = tokio::spawn(async move {
        axum::serve(listener, app).await.unwrap();
    });
    (addr, rooms, task)
}

/// `POST /rooms`: the new room's code and token.
async fn open_room(addr: SocketAddr) -> (String, String) {
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    s.write_all(b"POST /rooms HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n").await.unwrap();
    let mut all = String::new();
    s.read_to_string(&mut all).await.unwrap();
    assert!(all.starts_with("HTTP/1.1 200"), "{all}");
    let body: serde_json::Value = serde_json::from_str(all.split("\r\n\r\n").nth(1).unwrap()).unwrap();
    (body["code"].as_str().unwrap().to_owned(), body["token"].as_str().unwrap().to_owned())
}

async fn connect(addr: SocketAddr, code: &str) -> Ws {
    tokio_tungstenite::connect_async(format!("ws://{addr}/room/{code}")).await.unwrap().0
}

async fn say(ws: &mut Ws, m: &ClientMessage) {
    ws.send(Message::text(write(m))).await.unwrap();
}

async fn join(addr: SocketAddr, code: &str, role: Role, name: &str, token: Option<&str>) -> (Ws, u32) {
    let mut ws = connect(addr, code).await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION, role, name: name.into(), token: token.map(Into::into) }).await;
    match next(&mut ws).await {
        ServerMessage::Welcome { id, role: r, code: c, .. } => {
            assert_eq!((r, c.as_str()), (role, code));
            (ws, id)
        }
        other => panic!("expected a welcome, got {other:?}"),
    }
}

/// The next server message (pings skipped), within a few seconds.
async fn next(ws: &mut Ws) -> ServerMessage {
    loop {
        let m = tokio::time::timeout(WAIT, ws.next()).await.expect("a message in time").expect("open").expect("no error");
        match m {
            Message::Text(t) => return read_server(&t).unwrap(),
            Message::Close(f) => panic!("closed: {f:?}"),
            _ => {}
        }
    }
}

/// The member list as a page keeps it: the whole list it gets first, then each change.
fn apply_roster(list: &mut Vec<Member>, m: &ServerMessage) {
    match m {
        ServerMessage::Members { members } => list.clone_from(members),
        ServerMessage::Member { member } => match list.iter_mut().find(|x| x.id == member.id) {
            Some(x) => *x = member.clone(),
            None => list.push(member.clone()),
        },
        ServerMessage::Left { id } => list.retain(|x| x.id != *id),
        _ => {}
    }
}

/// Reads until the member list (kept in `list` from what arrives) satisfies `want`.
async fn until_roster(ws: &mut Ws, list: &mut Vec<Member>, want: impl Fn(&[Member]) -> bool) {
    while !want(list) {
        let m = next(ws).await;
        apply_roster(list, &m);
    }
}

/// Reads until a message matches `want`; returns it.
async fn until(ws: &mut Ws, want: impl Fn(&ServerMessage) -> bool) -> ServerMessage {
    let deadline = Instant::now() + WAIT;
    loop {
        assert!(Instant::now() < deadline, "no matching message in time");
        let m = next(ws).await;
        if want(&m) {
            return m;
        }
    }
}

/// The close frame's code and reason (messages before it are skipped).
async fn closed(ws: &mut Ws) -> (u16, String) {
    loop {
        match tokio::time::timeout(WAIT, ws.next()).await.expect("closed in time") {
            Some(Ok(Message::Close(Some(f)))) => return (f.code.into(), f.reason.to_string()),
            Some(Ok(Message::Close(None))) | None => return (0, String::new()),
            Some(Ok(_)) => {}
            Some(Err(e)) => panic!("transport error instead of a close frame: {e}"),
        }
    }
}

fn state_n(m: &ServerMessage) -> Option<i64> {
    match m {
        ServerMessage::State { state } => state["n"].as_i64(),
        _ => None,
    }
}

async fn publish(ws: &mut Ws, n: i64) {
    say(ws, &ClientMessage::State { state: serde_json::json!({ "n": n }) }).await;
}

fn pose(x: f64) -> Pose {
    Pose { name: "camera".into(), position: [x, 1.6, 0.0], orientation: [1.0, 0.0, 0.0, 0.0] }
}

#[tokio::test]
async fn a_late_joiner_gets_the_latest_state_at_once_and_then_each_change() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    for n in 1..=50 {
        publish(&mut lecturer, n).await;
    }
    tokio::time::sleep(Duration::from_millis(100)).await;
    let joined = Instant::now();
    let (mut student, _) = join(addr, &code, Role::Student, "Bo", None).await;
    let first = until(&mut student, |m| state_n(m).is_some()).await;
    assert_eq!(state_n(&first), Some(50), "the latest state, not the history");
    assert!(joined.elapsed() < Duration::from_secs(1), "in step within a second: {:?}", joined.elapsed());
    publish(&mut lecturer, 51).await;
    assert_eq!(state_n(&until(&mut student, |m| state_n(m).is_some()).await), Some(51));
    // Both see each other in the member list.
    let mut members = Vec::new();
    until_roster(&mut lecturer, &mut members, |l| l.len() == 2).await;
    assert_eq!(members.iter().map(|m| (m.name.as_str(), m.role)).collect::<Vec<_>>(), [("Ada", Role::Lecturer), ("Bo", Role::Student)]);
}

#[tokio::test]
async fn a_student_that_stops_reading_holds_up_no_one_and_catches_up_to_the_latest() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    let (mut slow, _) = join(addr, &code, Role::Student, "slow", None).await;
    let (mut quick, _) = join(addr, &code, Role::Student, "quick", None).await;
    // 4 KB states, far more than the sockets buffer, while `slow` reads nothing (paced under the
    // flood limit: 150 a second).
    let pad = "x".repeat(4000);
    let last = 600;
    let reader = tokio::spawn(async move {
        let started = Instant::now();
        loop {
            if state_n(&next(&mut quick).await) == Some(last) {
                return started.elapsed();
            }
        }
    });
    for n in 1..=last {
        say(&mut lecturer, &ClientMessage::State { state: serde_json::json!({ "n": n, "pad": pad }) }).await;
        tokio::time::sleep(Duration::from_micros(6700)).await;
    }
    let quick_took = reader.await.unwrap();
    assert!(quick_took < Duration::from_secs(10), "the quick student kept up: {quick_took:?}");
    // The slow one now reads: it gets to the latest state, skipping most of those in between.
    let mut received = 0;
    loop {
        let m = next(&mut slow).await;
        if let Some(n) = state_n(&m) {
            received += 1;
            if n == last {
                break;
            }
        }
    }
    assert!(received < last, "it skipped to the latest ({received} of {last} states)");
}

#[tokio::test]
async fn oversize_flooding_binary_and_garbage_close_only_that_connection_with_a_reason() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    let (mut watcher, _) = join(addr, &code, Role::Student, "watcher", None).await;

    let (mut big, _) = join(addr, &code, Role::Student, "big", None).await;
    big.send(Message::text(format!(r#"{{"type":"following","following":true,"x":"{}"}}"#, "y".repeat(70_000)))).await.unwrap();
    let (c, reason) = closed(&mut big).await;
    assert_eq!(c, 1009, "{reason}");
    assert!(reason.contains("over the 65536-byte limit"), "{reason}");

    let (mut flood, _) = join(addr, &code, Role::Student, "flood", None).await;
    for i in 0..400 {
        if flood.send(Message::text(write(&ClientMessage::Poses { cameras: vec![pose(f64::from(i))] }))).await.is_err() {
            break;
        }
    }
    let (c, reason) = closed(&mut flood).await;
    assert_eq!((c, reason.as_str()), (1008, "more than 200 messages a second"));

    let (mut binary, _) = join(addr, &code, Role::Student, "binary", None).await;
    binary.send(Message::binary(vec![0u8, 159, 146, 150])).await.unwrap();
    let (c, reason) = closed(&mut binary).await;
    assert_eq!(c, 1003);
    assert!(reason.starts_with("not a room message: a binary message"), "{reason}");

    let (mut garbage, _) = join(addr, &code, Role::Student, "garbage", None).await;
    garbage.send(Message::text("{\"type\": \"state\", \"state\": ")).await.unwrap();
    let (c, reason) = closed(&mut garbage).await;
    assert_eq!(c, 1003);
    assert!(reason.starts_with("not a room message: "), "{reason}");

    // A student may not publish the room's state.
    let (mut impostor, _) = join(addr, &code, Role::Student, "impostor", None).await;
    say(&mut impostor, &ClientMessage::State { state: serde_json::json!({ "n": -1 }) }).await;
    let (c, reason) = closed(&mut impostor).await;
    assert_eq!(c, 1008);
    assert!(reason.starts_with("not allowed: a student sends its poses"), "{reason}");

    // The room goes on: the watcher still gets the lecturer's state, and only the lecturer's.
    publish(&mut lecturer, 7).await;
    assert_eq!(state_n(&until(&mut watcher, |m| state_n(m).is_some()).await), Some(7));
}

#[tokio::test]
async fn a_wrong_token_a_bad_code_and_no_room_are_refused() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, _) = open_room(addr).await;
    let mut ws = connect(addr, &code).await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION, role: Role::Lecturer, name: "Eve".into(), token: Some("0".repeat(32)) }).await;
    assert_eq!(closed(&mut ws).await, (1008, "joining as the lecturer needs the room's token".into()));
    let mut ws = connect(addr, &code).await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION, role: Role::Lecturer, name: "Eve".into(), token: None }).await;
    assert_eq!(closed(&mut ws).await.0, 1008);
    let mut ws = connect(addr, "NOPE").await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION, role: Role::Student, name: "x".into(), token: None }).await;
    assert!(closed(&mut ws).await.1.starts_with("not a room code"));
    let mut ws = connect(addr, "ABCDEFGH").await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION, role: Role::Student, name: "x".into(), token: None }).await;
    assert!(closed(&mut ws).await.1.starts_with("no such room"));
    let mut ws = connect(addr, &code).await;
    say(&mut ws, &ClientMessage::Hello { version: VERSION + 1, role: Role::Student, name: "x".into(), token: None }).await;
    assert!(closed(&mut ws).await.1.contains("reload the page"));
    let mut ws = connect(addr, &code).await;
    say(&mut ws, &ClientMessage::Following { following: true }).await;
    assert_eq!(closed(&mut ws).await, (1003, "the first message must be a hello".into()));
}

#[tokio::test]
async fn a_restarted_server_takes_the_lecturers_room_back_and_its_students_rejoin() {
    let (addr, _, first) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    publish(&mut lecturer, 1).await;
    first.abort();
    drop(lecturer);
    // A new server knows no rooms: the student is told, the lecturer opens the room again with
    // its code and token, the student's retry joins it and gets the state the lecturer resends.
    let (addr, rooms, _) = start(Duration::from_secs(60)).await;
    let mut early = connect(addr, &code).await;
    say(&mut early, &ClientMessage::Hello { version: VERSION, role: Role::Student, name: "Bo".into(), token: None }).await;
    assert!(closed(&mut early).await.1.starts_with("no such room"));
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    assert_eq!(rooms.len(), 1);
    publish(&mut lecturer, 2).await;
    let (mut student, _) = join(addr, &code, Role::Student, "Bo", None).await;
    assert_eq!(state_n(&until(&mut student, |m| state_n(m).is_some()).await), Some(2));
    // And the re-opened room keeps its token: another is refused.
    let mut eve = connect(addr, &code).await;
    say(&mut eve, &ClientMessage::Hello { version: VERSION, role: Role::Lecturer, name: "Eve".into(), token: Some("f".repeat(32)) }).await;
    assert_eq!(closed(&mut eve).await.0, 1008);
    // The lecturer's page reconnecting while its old connection lingers replaces it.
    let (mut again, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    assert!(closed(&mut lecturer).await.1.contains("opened this room again"));
    publish(&mut again, 3).await;
    assert_eq!(state_n(&until(&mut student, |m| state_n(m).is_some()).await), Some(3));
}

#[tokio::test]
async fn a_phone_drives_only_once_allowed_and_its_drive_is_zero_when_it_goes() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    let (mut phone, phone_id) = join(addr, &code, Role::Phone, "Bo's phone", None).await;
    let push = Drive { force: [0.0, 0.0, -2.0], torque: [0.0, 0.1, 0.0], brake: false };
    say(&mut phone, &ClientMessage::Drive(push.clone())).await;
    // The lecturer sees the request (a phone not yet allowed), and no drive.
    let mut members = Vec::new();
    until_roster(&mut lecturer, &mut members, |l| l.iter().any(|x| x.role == Role::Phone)).await;
    assert!(members.iter().any(|m| m.id == phone_id && !m.allowed && m.name == "Bo's phone"));
    say(&mut lecturer, &ClientMessage::Allow { id: phone_id }).await;
    let mut phones_list = Vec::new();
    until_roster(&mut phone, &mut phones_list, |l| l.iter().any(|x| x.id == phone_id && x.allowed)).await;
    // The phone shows the view it drives: it has the lecturer's state, as a student has it.
    publish(&mut lecturer, 7).await;
    assert_eq!(state_n(&until(&mut phone, |m| state_n(m).is_some()).await), Some(7));
    say(&mut phone, &ClientMessage::Drive(push.clone())).await;
    let got = until(&mut lecturer, |m| matches!(m, ServerMessage::Drive { .. })).await;
    assert_eq!(got, ServerMessage::Drive { id: phone_id, drive: push }, "the first drive to arrive is the one after the allow");
    let gone = Instant::now();
    drop(phone);
    let zero = until(&mut lecturer, |m| matches!(m, ServerMessage::Drive { .. })).await;
    assert_eq!(zero, ServerMessage::Drive { id: phone_id, drive: Drive::default() });
    assert!(gone.elapsed() < Duration::from_millis(500), "zero within 0.5 s: {:?}", gone.elapsed());
}

#[tokio::test]
async fn a_flying_students_poses_reach_the_lecturer_and_following_again_lands_it() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    let (mut student, id) = join(addr, &code, Role::Student, "Bo", None).await;
    say(&mut student, &ClientMessage::Poses { cameras: vec![pose(1.0)] }).await;
    say(&mut student, &ClientMessage::Poses { cameras: vec![pose(2.0)] }).await;
    // The lecturer gets the latest pose, and the member list saying the student flies (in
    // either order: they travel on separate channels).
    let (mut latest, mut list) = (None, Vec::new());
    while latest.is_none() || !list.iter().any(|x: &Member| x.id == id && !x.following) {
        match next(&mut lecturer).await {
            m @ ServerMessage::Poses { .. } => {
                latest = Some(m).filter(|m| matches!(m, ServerMessage::Poses { cameras, .. } if cameras[0].position[0] == 2.0))
            }
            m => apply_roster(&mut list, &m),
        }
    }
    assert_eq!(latest.unwrap(), ServerMessage::Poses { id, name: "Bo".into(), cameras: vec![pose(2.0)] });
    say(&mut student, &ClientMessage::Following { following: true }).await;
    assert_eq!(until(&mut lecturer, |m| matches!(m, ServerMessage::Landed { .. })).await, ServerMessage::Landed { id });
    // A pose that is not finite is refused (JSON has no NaN: a number too large for f64 is one).
    say(&mut student, &ClientMessage::Following { following: false }).await;
    student
        .send(Message::text(r#"{"type":"poses","cameras":[{"name":"c","position":[1e999,0,0],"orientation":[1,0,0,0]}]}"#))
        .await
        .unwrap();
    let (c, _) = closed(&mut student).await;
    assert!(c == 1003, "{c}");
}

#[tokio::test]
async fn an_empty_room_closes_after_its_idle_time_and_a_full_room_refuses() {
    let (addr, rooms, _) = start(Duration::from_millis(200)).await;
    let _ = open_room(addr).await;
    assert_eq!(rooms.len(), 1);
    let deadline = Instant::now() + WAIT;
    while !rooms.is_empty() {
        assert!(Instant::now() < deadline, "the idle room closed");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    // A room with someone in it stays however long.
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    tokio::time::sleep(Duration::from_millis(800)).await;
    assert_eq!(rooms.len(), 1, "an occupied room stays");
    let mut members = Vec::new();
    for i in 1..MAX_MEMBERS {
        members.push(join(addr, &code, Role::Student, &format!("s{i}"), None).await.0);
    }
    let mut one_more = connect(addr, &code).await;
    say(&mut one_more, &ClientMessage::Hello { version: VERSION, role: Role::Student, name: "late".into(), token: None }).await;
    assert_eq!(closed(&mut one_more).await, (1008, "the room is full (200 members)".into()));
    publish(&mut lecturer, 1).await;
    assert_eq!(state_n(&until(&mut members[0], |m| state_n(m).is_some()).await), Some(1), "the room still works");
}

#[tokio::test]
async fn a_member_gets_the_whole_list_once_and_then_each_change_alone() {
    // A class joining one by one: each member's messages stay one entry each, not the list.
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    let first = next(&mut lecturer).await;
    assert!(matches!(&first, ServerMessage::Members { members } if members.len() == 1), "the whole list first: {first:?}");
    let (mut bo, bo_id) = join(addr, &code, Role::Student, "Bo", None).await;
    let joined = next(&mut lecturer).await;
    assert!(matches!(&joined, ServerMessage::Member { member } if member.id == bo_id && member.name == "Bo"), "{joined:?}");
    let mut bos = Vec::new();
    until_roster(&mut bo, &mut bos, |l| l.len() == 2).await;
    say(&mut bo, &ClientMessage::Following { following: false }).await;
    let changed = until(&mut lecturer, |m| matches!(m, ServerMessage::Member { .. })).await;
    assert!(matches!(&changed, ServerMessage::Member { member } if member.id == bo_id && !member.following), "{changed:?}");
    drop(bo);
    assert_eq!(until(&mut lecturer, |m| matches!(m, ServerMessage::Left { .. })).await, ServerMessage::Left { id: bo_id });
}

#[tokio::test]
async fn the_setup_travels_apart_from_the_state_and_a_late_joiner_gets_it_first() {
    let (addr, _, _) = start(Duration::from_secs(60)).await;
    let (code, token) = open_room(addr).await;
    let (mut lecturer, _) = join(addr, &code, Role::Lecturer, "Ada", Some(&token)).await;
    say(&mut lecturer, &ClientMessage::Setup { setup: serde_json::json!({ "views": 2 }) }).await;
    for n in 1..=5 {
        publish(&mut lecturer, n).await;
    }
    tokio::time::sleep(Duration::from_millis(100)).await;
    let (mut student, _) = join(addr, &code, Role::Student, "Bo", None).await;
    let mut got = Vec::new();
    while got.len() < 2 {
        match next(&mut student).await {
            ServerMessage::Setup { setup } => got.push(format!("setup {}", setup["views"])),
            m @ ServerMessage::State { .. } => got.push(format!("state {}", state_n(&m).unwrap())),
            _ => {}
        }
    }
    assert_eq!(got, ["setup 2", "state 5"], "the setup, then the latest state");
    // Only the lecturer sets the room up.
    say(&mut student, &ClientMessage::Setup { setup: serde_json::json!({}) }).await;
    assert!(closed(&mut student).await.1.contains("a student sends"));
}
