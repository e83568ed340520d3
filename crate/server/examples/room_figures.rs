//! `cargo xtask measure room`: one room on loopback with a lecturer, 100 students and a phone,
//! against the release server binary in its own process (so its CPU time and memory are its own).
//! Prints the lecturer's change → every student has it (p50 / p99), the phone's drive → the
//! lecturer's socket has it (the page's physics takes it at its next frame), and the server's CPU
//! and resident memory: the first room's, and what a second room as busy adds (the process's own
//! start-up — its threads, allocator arenas, runtime — paid by then: the cost of one more room).
//! A benchmark: it prints figures and asserts nothing about them.
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stdout)]

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use physcam_protocol::{ClientMessage, Drive, Role, ServerMessage, VERSION, read_server, write};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite::Message;

type Ws = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

const STUDENTS: usize = 100;
/// The lecturer publishes at the page's rate (20 Hz), the phone drives at 40 Hz.
const STATE_HZ: f64 = 20.0;
const DRIVE_HZ: f64 = 40.0;
const SECONDS: f64 = 10.0;
/// About what the page's state document weighs (its clock, a few cameras' poses, the lesson
/// step's words, the take), with room to spare: the built-in lesson's steps send up to ~0.8 kB.
const STATE_BYTES: usize = 1000;
/// About what the page's setup weighs (views and their parameters, which the page sends as changes
/// from their presets: the built-in lesson's steps up to ~0.7 kB), generously; and how often it
/// changes here (a lecturer moving a slider changes it every frame; most of a lecture, seldom).
const SETUP_BYTES: usize = 2000;
const SETUP_EVERY_S: f64 = 2.0;

/// The server process's resident memory (kB) and CPU time (s), from /proc.
fn usage(pid: u32) -> (f64, f64) {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    let rss = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(f64::NAN);
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    // Fields after the command's closing parenthesis: utime and stime are the 12th and 13th.
    let fields: Vec<&str> = stat.rsplit_once(')').map_or("", |(_, rest)| rest).split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (rss, (ticks(11) + ticks(12)) / 100.0)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

async fn hello(addr: SocketAddr, code: &str, role: Role, name: &str, token: Option<&str>) -> (Ws, u32) {
    // A browser's WebSocket sets TCP_NODELAY too.
    let mut ws = tokio_tungstenite::connect_async_with_config(format!("ws://{addr}/room/{code}"), None, true).await.unwrap().0;
    let m = ClientMessage::Hello { version: VERSION, role, name: name.into(), token: token.map(Into::into) };
    ws.send(Message::text(write(&m))).await.unwrap();
    loop {
        if let Some(Ok(Message::Text(t))) = ws.next().await
            && let Ok(ServerMessage::Welcome { id, .. }) = read_server(&t)
        {
            return (ws, id);
        }
    }
}

/// One room's clients.
struct Class {
    lecturer: Ws,
    students: Vec<Ws>,
    phone: Ws,
}

/// What a room's traffic gave: latencies (ms), states sent, the most resident memory seen (kB),
/// the server's CPU time over it (s) and how long it ran (s).
struct Traffic {
    states_ms: Vec<f64>,
    drives_ms: Vec<f64>,
    sent: usize,
    rss_max: f64,
    cpu_s: f64,
    seconds: f64,
}

/// Opens a room and fills it: its lecturer, [`STUDENTS`] students, and an allowed phone.
async fn fill(addr: SocketAddr) -> Class {
    let mut s = tokio::net::TcpStream::connect(addr).await.unwrap();
    s.write_all(b"POST /rooms HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n").await.unwrap();
    let mut all = String::new();
    s.read_to_string(&mut all).await.unwrap();
    let body: serde_json::Value = serde_json::from_str(all.split("\r\n\r\n").nth(1).unwrap()).unwrap();
    let (code, token) = (body["code"].as_str().unwrap().to_owned(), body["token"].as_str().unwrap().to_owned());
    let (mut lecturer, _) = hello(addr, &code, Role::Lecturer, "lecturer", Some(&token)).await;
    let mut students = Vec::new();
    for i in 0..STUDENTS {
        students.push(hello(addr, &code, Role::Student, &format!("student {i}"), None).await.0);
    }
    let (phone, phone_id) = hello(addr, &code, Role::Phone, "phone", None).await;
    lecturer.send(Message::text(write(&ClientMessage::Allow { id: phone_id }))).await.unwrap();
    Class { lecturer, students, phone }
}

/// `seconds` of a lecture: the lecturer publishes, every student reads, the phone drives. The
/// clients stay connected (returned), so that a second room is measured beside a full first one.
async fn traffic(class: Class, seconds: f64, pid: u32) -> (Class, Traffic) {
    let Class { mut lecturer, students, mut phone } = class;
    let start = Instant::now();
    let micros = move || start.elapsed().as_secs_f64() * 1e6;
    // Every student reads; each state it sees gives one latency (a student that falls behind
    // gets the latest state, not each one: what it sees is what it would show).
    let states_ms = Arc::new(Mutex::new(Vec::new()));
    let mut readers = Vec::new();
    for mut ws in students {
        let out = states_ms.clone();
        readers.push(tokio::spawn(async move {
            while let Some(Ok(m)) = ws.next().await {
                if let Message::Text(t) = m
                    && let Ok(ServerMessage::State { state }) = read_server(&t)
                {
                    if state["end"].as_bool() == Some(true) {
                        break;
                    }
                    if let Some(sent) = state["sent"].as_f64() {
                        out.lock().unwrap().push((micros() - sent) / 1e3);
                    }
                }
            }
            ws
        }));
    }
    // The phone drives, its force x carrying the time it was sent.
    let driving = tokio::spawn(async move {
        let period = Duration::from_secs_f64(1.0 / DRIVE_HZ);
        let mut tick = tokio::time::interval(period);
        while start.elapsed().as_secs_f64() < seconds {
            tick.tick().await;
            let d = Drive { force: [micros(), 0.0, 0.0], torque: [0.0; 3], brake: false };
            phone.send(Message::text(write(&ClientMessage::Drive(d)))).await.unwrap();
        }
        phone
    });
    let (_, cpu0) = usage(pid);
    let pad = "x".repeat(STATE_BYTES);
    let setup_pad = "y".repeat(SETUP_BYTES);
    let setup_every = (SETUP_EVERY_S * STATE_HZ).round() as usize;
    let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / STATE_HZ));
    let mut drives_ms = Vec::new();
    let mut sent = 0;
    let mut rss_max = 0.0f64;
    while start.elapsed().as_secs_f64() < seconds {
        tokio::select! {
            _ = tick.tick() => {
                if sent % setup_every == 0 {
                    let setup = serde_json::json!({ "n": sent, "pad": setup_pad });
                    lecturer.send(Message::text(write(&ClientMessage::Setup { setup }))).await.unwrap();
                }
                let state = serde_json::json!({ "sent": micros(), "pad": pad });
                lecturer.send(Message::text(write(&ClientMessage::State { state }))).await.unwrap();
                sent += 1;
                rss_max = rss_max.max(usage(pid).0);
            }
            m = lecturer.next() => {
                if let Some(Ok(Message::Text(t))) = m
                    && let Ok(ServerMessage::Drive { drive, .. }) = read_server(&t)
                    && drive.force[0] > 0.0
                {
                    drives_ms.push((micros() - drive.force[0]) / 1e3);
                }
            }
        }
    }
    let (_, cpu1) = usage(pid);
    let busy = start.elapsed().as_secs_f64();
    lecturer.send(Message::text(write(&ClientMessage::State { state: serde_json::json!({ "end": true }) }))).await.unwrap();
    let mut students = Vec::new();
    for r in readers {
        students.push(tokio::time::timeout(Duration::from_secs(5), r).await.unwrap().unwrap());
    }
    let phone = driving.await.unwrap();
    let mut states_ms = states_ms.lock().unwrap().clone();
    states_ms.sort_by(f64::total_cmp);
    drives_ms.sort_by(f64::total_cmp);
    (Class { lecturer, students, phone }, Traffic { states_ms, drives_ms, sent, rss_max, cpu_s: cpu1 - cpu0, seconds: busy })
}

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    // The release server beside this example: target/release/examples/.. /physcam-server.
    let exe = std::env::current_exe().unwrap();
    let server_bin = exe.parent().and_then(|p| p.parent()).unwrap().join("physcam-server");
    let dist = std::env::temp_dir().join(format!("physcam-room-figures-{}", std::process::id()));
    std::fs::create_dir_all(&dist).unwrap();
    std::fs::write(dist.join("index.html"), b"<html>").unwrap();
    let mut server = Command::new(&server_bin)
        .args(["--dist"])
        .arg(&dist)
        .args(["--port", "0", "--bind", "127.0.0.1"])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{}: {e} (build it with cargo build --release -p physcam-server)", server_bin.display()));
    let pid = server.id();
    let mut line = String::new();
    BufReader::new(server.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port: u16 = line.trim().trim_end_matches('/').rsplit(':').next().unwrap().parse().unwrap();
    let addr = SocketAddr::from(([127, 0, 0, 1], port));
    let (rss_empty, _) = usage(pid);

    let first = fill(addr).await;
    let (rss_joined, _) = usage(pid);
    let (first, a) = traffic(first, SECONDS, pid).await;
    // A second room as full and as busy, beside the first (still connected).
    let second = fill(addr).await;
    let (second, b) = traffic(second, SECONDS / 2.0, pid).await;
    drop((first, second));
    let _ = server.kill();
    let _ = server.wait();
    let _ = std::fs::remove_dir_all(&dist);

    let members = (STUDENTS + 2) as f64;
    let added = b.rss_max.max(a.rss_max) - a.rss_max;
    println!(
        "room on loopback, 1 lecturer + {STUDENTS} students + 1 phone, {SECONDS} s: the lecturer's change ({STATE_BYTES} B at {STATE_HZ} Hz, its {SETUP_BYTES} B setup every {SETUP_EVERY_S} s) → a student has it: \
         p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms ({} of {} deliveries; a student behind skips to the latest); \
         the phone's drive ({DRIVE_HZ} Hz) → the lecturer's socket: p50 {:.2} ms, p99 {:.2} ms ({} drives); \
         server CPU {:.1} % of a core; resident memory {:.1} MB empty, {:.1} MB with the first room joined, {:.1} MB with it busy \
         ({:.1} MB for the first room with the process's start-up, {:.0} kB a member); a second room as busy beside it adds {:.2} MB ({:.1} kB a member)",
        percentile(&a.states_ms, 0.5),
        percentile(&a.states_ms, 0.99),
        a.states_ms.last().copied().unwrap_or(f64::NAN),
        a.states_ms.len(),
        a.sent * STUDENTS,
        percentile(&a.drives_ms, 0.5),
        percentile(&a.drives_ms, 0.99),
        a.drives_ms.len(),
        100.0 * a.cpu_s / a.seconds,
        rss_empty / 1e3,
        rss_joined / 1e3,
        a.rss_max / 1e3,
        (a.rss_max - rss_empty) / 1e3,
        (a.rss_max - rss_empty) / members,
        added / 1e3,
        added / members,
    );
}
