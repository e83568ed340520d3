//! The session in a room, with the server's relaying done by hand (the server's own behaviour is
//! tested in crate/server): a following student shows the lecturer's setup and cameras, moving
//! smoothly at its own frame rate and, once the lecturer's cameras are still, at their poses; a
//! student flying on its own reaches the lecturer's class; an allowed phone's drive moves the
//! lecturer's camera, and stops within half a second of the phone going quiet.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DQuat, DVec3};
use physcam_core::storage::MemoryStorage;
use physcam_core::{Command, Session};
use physcam_dynamics::presets;
use physcam_input::keyboard::Key;
use physcam_protocol::{ClientMessage, Member, Role, ServerMessage, read_client, write};

const CODE: &str = "ABCD2345";
const TOKEN: &str = "0123456789abcdef0123456789abcdef";

fn session() -> Session {
    Session::new(Box::new(MemoryStorage::default()))
}

/// The page connected: its hello out, the server's welcome in.
fn connect(s: &mut Session, id: u32, role: Role) {
    s.apply(Command::RoomOpened);
    let out = s.room.as_mut().unwrap().take_outbox();
    assert!(matches!(read_client(&out[0]).unwrap(), ClientMessage::Hello { role: r, .. } if r == role));
    s.room_message(&write(&ServerMessage::Welcome { version: physcam_protocol::VERSION, code: CODE.into(), id, role }));
}

/// What the server would pass on from `from`'s outbox to the lecturer or the students.
fn relay(from: &mut Session, from_id: u32) -> Vec<String> {
    from.room
        .as_mut()
        .unwrap()
        .take_outbox()
        .into_iter()
        .filter_map(|text| match read_client(&text).unwrap() {
            ClientMessage::State { state } => Some(write(&ServerMessage::State { state })),
            ClientMessage::Setup { setup } => Some(write(&ServerMessage::Setup { setup })),
            ClientMessage::Poses { cameras } => Some(write(&ServerMessage::Poses { id: from_id, name: "Bo".into(), cameras })),
            ClientMessage::Drive(drive) => Some(write(&ServerMessage::Drive { id: from_id, drive })),
            _ => None,
        })
        .collect()
}

/// A lecturer (member 1, Ada) with its room open and a student (member 2, Bo) in it, both connected.
fn lecturer_and_student() -> (Session, Session) {
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    connect(&mut lecturer, 1, Role::Lecturer);
    let mut student = session();
    student.join_room(CODE, Role::Student, "Bo".into()).unwrap();
    connect(&mut student, 2, Role::Student);
    (lecturer, student)
}

fn frame(s: &mut Session, t: &mut f64, dt: f64) {
    *t += dt;
    s.set_clock(*t);
    s.advance(&[], true, dt);
}

fn pose(s: &Session, i: usize) -> (DVec3, DQuat) {
    let w = s.cameras.all()[i].rig.display_world();
    (w.position, w.orientation)
}

#[test]
fn a_following_student_shows_the_lecturers_cameras_smoothly_and_exactly_at_rest() {
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    connect(&mut lecturer, 1, Role::Lecturer);
    lecturer.compare(vec![("fast".into(), presets::velocity_control()), ("slow".into(), presets::tripod())]).unwrap();
    let mut student = session();
    student.join_room(CODE, Role::Student, "Bo".into()).unwrap();
    connect(&mut student, 2, Role::Student);
    // The lecturer at 60 frames a second, the student at 45, each on its own clock (the student's
    // 3.7 s behind); messages arrive at once.
    let (mut tl, mut ts) = (0.0, 3.7);
    let mut last: Option<DVec3> = None;
    let mut top_step: f64 = 0.0;
    let mut lecturer_top: f64 = 0.0;
    for i in 0..240 {
        lecturer.live.keyboard.set(Key::Forward, i < 90);
        lecturer.live.keyboard.set(Key::YawLeft, (30..60).contains(&i));
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        lecturer_top = lecturer_top.max(lecturer.cameras.all()[0].rig.display_world().linear_velocity.length());
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        if i % 4 != 3 {
            frame(&mut student, &mut ts, 1.0 / 45.0);
            let p = pose(&student, 0).0;
            if let Some(q) = last {
                top_step = top_step.max(p.distance(q));
            }
            last = Some(p);
        }
    }
    lecturer.live.keyboard.set(Key::Forward, false);
    lecturer.live.keyboard.set(Key::YawLeft, false);
    // The same views, by name and parameters.
    let names = |s: &Session| s.cameras.all().iter().map(|c| (c.name.clone(), c.rig.params.clone())).collect::<Vec<_>>();
    assert_eq!(names(&student), names(&lecturer));
    // Smooth: no frame of the student's moves its camera further than the lecturer's top speed
    // covers in one of its frames (1/45 s), with a margin — no catching up in jumps.
    assert!(lecturer_top > 0.5, "the lecturer flew ({lecturer_top} m/s)");
    assert!(top_step <= 1.5 * lecturer_top / 45.0 + 1e-9, "a frame's step {top_step} m at {lecturer_top} m/s");
    // Still: the student's cameras are where the lecturer's are, to a millimetre and a milliradian.
    for _ in 0..60 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 45.0);
    }
    for i in 0..2 {
        let ((pl, ql), (ps, qs)) = (pose(&lecturer, i), pose(&student, i));
        assert!(pl.distance(ps) <= 1e-3, "camera {i}: {pl} vs {ps}");
        assert!(ql.angle_between(qs) <= 1e-3, "camera {i}: {} rad apart", ql.angle_between(qs));
    }
    // The lecturer goes to a viewpoint it saved: the student shows that one as the current.
    lecturer.save_viewpoint("door").unwrap();
    lecturer.go_to_viewpoint("door").unwrap();
    for _ in 0..3 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 45.0);
    }
    assert_eq!(student.viewpoints.current().map(|v| v.name.as_str()), Some("door"));
    // A late joiner is in step from the first state it gets (and the setup the server kept).
    let mut late = session();
    late.join_room(CODE, Role::Student, "Cy".into()).unwrap();
    connect(&mut late, 3, Role::Student);
    late.room_message(&write(&ServerMessage::Setup { setup: lecturer.shared().to_value() }));
    frame(&mut lecturer, &mut tl, 1.0 / 60.0);
    frame(&mut lecturer, &mut tl, 1.0 / 60.0);
    frame(&mut lecturer, &mut tl, 1.0 / 60.0);
    for text in relay(&mut lecturer, 1) {
        late.room_message(&text);
    }
    let mut tc = 100.0;
    frame(&mut late, &mut tc, 1.0 / 60.0);
    assert_eq!(names(&late), names(&lecturer));
    assert!(pose(&late, 1).0.distance(pose(&lecturer, 1).0) <= 1e-3);
}

#[test]
fn a_student_flying_on_its_own_reaches_the_lecturers_class_and_rejoins() {
    let (mut lecturer, mut student) = lecturer_and_student();
    let (mut tl, mut ts) = (0.0, 0.0);
    frame(&mut lecturer, &mut tl, 1.0 / 60.0);
    for text in relay(&mut lecturer, 1) {
        student.room_message(&text);
    }
    frame(&mut student, &mut ts, 1.0 / 60.0);
    let start = pose(&student, 0).0;
    student.follow(false).unwrap();
    let out = student.room.as_mut().unwrap().take_outbox();
    assert!(out.iter().any(|t| read_client(t).unwrap() == ClientMessage::Following { following: false }));
    student.live.keyboard.set(Key::Forward, true);
    let mut poses = 0;
    for _ in 0..60 {
        frame(&mut student, &mut ts, 1.0 / 60.0);
        let sent = relay(&mut student, 2);
        poses += sent.len();
        for text in sent {
            lecturer.room_message(&text);
        }
    }
    assert!((9..=11).contains(&poses), "about 10 Hz: {poses} in 1 s");
    assert!(pose(&student, 0).0.distance(start) > 0.1, "the student flies under its own keys");
    let class = lecturer.class_cameras();
    assert_eq!(class.len(), 1);
    assert_eq!(class[0].name, "Bo");
    assert!((DVec3::from_array(class[0].position) - pose(&student, 0).0).length() < 0.5, "the lecturer sees where it is");
    lecturer.room_message(&write(&ServerMessage::Landed { id: 2 }));
    assert!(lecturer.class_cameras().is_empty(), "following again, it leaves the class's cameras");
    assert!(student.follow(true).is_ok() && lecturer.follow(true).is_err(), "following is a student's");
}

#[test]
fn an_allowed_phones_drive_moves_the_lecturers_camera_and_stops_when_it_goes_quiet() {
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    connect(&mut lecturer, 1, Role::Lecturer);
    lecturer.cameras.set_params(presets::velocity_control());
    let mut phone = session();
    phone.join_room(CODE, Role::Phone, "phone".into()).unwrap();
    connect(&mut phone, 5, Role::Phone);
    let request = Member { id: 5, name: "phone".into(), role: Role::Phone, following: true, allowed: false };
    lecturer.room_message(&write(&ServerMessage::Members { members: vec![request.clone()] }));
    assert_eq!(lecturer.page_room("https://x/").unwrap().requests.len(), 1, "the lecturer sees the request");
    lecturer.allow_phone(5).unwrap();
    assert!(lecturer.room.as_mut().unwrap().take_outbox().iter().any(|t| read_client(t).unwrap() == ClientMessage::Allow { id: 5 }));
    assert!(lecturer.allow_phone(9).is_err(), "no such phone");
    lecturer.room_message(&write(&ServerMessage::Members { members: vec![Member { allowed: true, ..request }] }));
    // The phone flies forward with its keys (its touch pads and motion sum the same way) for 1 s.
    phone.live.keyboard.set(Key::Forward, true);
    let (mut tl, mut tp) = (0.0, 0.0);
    let start = pose(&lecturer, 0).0;
    let mut drives = 0;
    for _ in 0..60 {
        frame(&mut phone, &mut tp, 1.0 / 60.0);
        let sent = relay(&mut phone, 5);
        drives += sent.len();
        for text in sent {
            lecturer.room_message(&text);
        }
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
    }
    assert!(drives >= 30, "at least 30 Hz: {drives} in 1 s");
    let moved = pose(&lecturer, 0).0.distance(start);
    assert!(moved > 0.1, "the lecturer's camera moved {moved} m under the phone");
    // Quiet: within 0.5 s its drive is zero (velocity control then stops the camera).
    let mut zero_after = None;
    for i in 1..=60 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        if zero_after.is_none() && lecturer.cameras.all()[0].last_drive.wrench.force.length() == 0.0 {
            zero_after = Some(f64::from(i) / 60.0);
        }
    }
    let after = zero_after.expect("the drive went to zero");
    assert!(after <= 0.5 + 1.0 / 60.0, "zero after {after} s");
}

#[test]
fn the_lecturers_overview_from_above_frames_its_flying_students() {
    // A student 200 m away: the overview from above, which frames the lecturer's own cameras,
    // widens until the student is inside its view (|x − centre| ≤ height · tan(fov/2)).
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    connect(&mut lecturer, 1, Role::Lecturer);
    lecturer.apply(Command::SetOverview(physcam_core::overview::Overview::TopDown));
    let (before, _) = lecturer.overview_pose().unwrap();
    let far = physcam_protocol::Pose { name: "camera 1".into(), position: [200.0, 1.6, -40.0], orientation: [1.0, 0.0, 0.0, 0.0] };
    lecturer.room_message(&write(&ServerMessage::Poses { id: 2, name: "Bo".into(), cameras: vec![far] }));
    let (eye, look) = lecturer.overview_pose().unwrap();
    assert!(eye.y > before.y, "it rose to take the student in: {} → {}", before.y, eye.y);
    let reach = (eye.y - 1.6) * f64::from(physcam_core::FOV_Y * 0.5).tan();
    assert!((eye.x - 200.0).abs() <= reach && (eye.z + 40.0).abs() <= reach, "the student at (200, −40) within {reach} m of {eye}");
    assert!((look * DVec3::NEG_Z).y < -0.999, "still looking straight down");
}

#[test]
fn a_following_student_shows_the_lecturers_lesson_step_and_not_while_it_flies() {
    let (mut lecturer, mut student) = lecturer_and_student();
    let lesson = physcam_core::lesson::builtin();
    lecturer.start_lesson(lesson.clone());
    lecturer.lesson_step(2).unwrap();
    let (mut tl, mut ts) = (0.0, 0.0);
    for _ in 0..4 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 60.0);
    }
    let shown = student.lecturers_lesson().expect("the lecturer's step");
    assert_eq!((shown.title.as_str(), shown.step, shown.count), (lesson.title.as_str(), 2, lesson.steps.len()));
    assert_eq!((shown.step_title.as_str(), shown.text.as_str()), (lesson.steps[2].title.as_str(), lesson.steps[2].text.as_str()));
    assert!(student.classroom.lesson().is_none(), "shown, not opened: the student's own setup is the lecturer's");
    student.follow(false).unwrap();
    assert_eq!(student.lecturers_lesson(), None, "flying on its own, it shows its own page");
    assert_eq!(lecturer.lecturers_lesson(), None, "the lecturer has its own lesson bar");
}

#[test]
fn a_following_student_shows_the_lecturers_take_on_its_timeline_and_its_cameras_on_the_path() {
    // The lecturer records a second of flying forward and plays it: the student's page shows the
    // take (name, time advancing with the lecturer's) and its camera where the take puts the
    // lecturer's; once the lecturer pauses, exactly there.
    let (mut lecturer, mut student) = lecturer_and_student();
    lecturer.cameras.set_params(presets::velocity_control());
    let (mut tl, mut ts) = (0.0, 0.0);
    lecturer.start_recording().unwrap();
    lecturer.live.keyboard.set(Key::Forward, true);
    for _ in 0..60 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 60.0);
    }
    lecturer.live.keyboard.set(Key::Forward, false);
    lecturer.stop_recording().expect("a take");
    lecturer.play(1.0, false);
    let mut seen = Vec::new();
    for _ in 0..30 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 60.0);
        if let Some(take) = student.lecturers_take() {
            seen.push(take.time);
        }
    }
    let shown = student.lecturers_take().expect("the lecturer's take");
    let playing = lecturer.takes.playback().unwrap();
    assert_eq!(shown.name, playing.take.name);
    assert!((shown.duration - playing.duration()).abs() < 1e-9 && !shown.paused && shown.speed == 1.0);
    assert!(seen.len() >= 20 && seen.windows(2).all(|w| w[1] >= w[0]) && seen.last() > seen.first(), "its time runs: {seen:?}");
    // Paused: the lecturer's camera still, the student's at its pose.
    lecturer.takes.playback_mut().unwrap().paused = true;
    for _ in 0..20 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            student.room_message(&text);
        }
        frame(&mut student, &mut ts, 1.0 / 60.0);
    }
    assert!(student.lecturers_take().unwrap().paused);
    let (a, b) = (pose(&lecturer, 0), pose(&student, 0));
    assert!(a.0.distance(b.0) <= 1e-3 && a.1.angle_between(b.1) <= 1e-3, "lecturer {a:?}, student {b:?}");
    assert_eq!(lecturer.lecturers_take(), None, "the lecturer has its own timeline");
}

#[test]
fn a_phone_shows_the_view_it_drives_and_says_whether_it_may() {
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    let mut phone = session();
    phone.join_room(CODE, Role::Phone, "phone".into()).unwrap();
    assert_eq!(phone.phone_pairing(), Some(physcam_core::PhonePairing::Connecting(None)));
    connect(&mut lecturer, 1, Role::Lecturer);
    connect(&mut phone, 5, Role::Phone);
    let asking = Member { id: 5, name: "phone".into(), role: Role::Phone, following: true, allowed: false };
    phone.room_message(&write(&ServerMessage::Members { members: vec![asking.clone()] }));
    assert_eq!(phone.phone_pairing(), Some(physcam_core::PhonePairing::Asking));
    phone.room_message(&write(&ServerMessage::Members { members: vec![Member { allowed: true, ..asking }] }));
    assert_eq!(phone.phone_pairing(), Some(physcam_core::PhonePairing::Driving));
    // The lecturer compares two cameras and drives the second, somewhere else than the phone's
    // start: the phone shows that one camera alone, there; its own keys do not move it (they are
    // the lecturer's 3D mouse).
    lecturer.compare(vec![("velocity".into(), presets::velocity_control()), ("tripod".into(), presets::tripod())]).unwrap();
    lecturer.cameras.select_index(1);
    lecturer.cameras.selected_mut().rig.place(DVec3::new(3.0, 2.0, -5.0), DQuat::from_rotation_y(0.7));
    phone.live.keyboard.set(Key::Forward, true);
    let (mut tl, mut tp) = (0.0, 0.0);
    let mut drives = 0;
    for _ in 0..30 {
        frame(&mut lecturer, &mut tl, 1.0 / 60.0);
        for text in relay(&mut lecturer, 1) {
            phone.room_message(&text);
        }
        frame(&mut phone, &mut tp, 1.0 / 60.0);
        drives += relay(&mut phone, 5).len();
    }
    let names: Vec<&str> = phone.cameras.all().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["tripod"], "the camera it drives, alone");
    assert_eq!(phone.viewpoints.overview, physcam_core::Overview::Off);
    let (a, b) = (pose(&lecturer, 1), pose(&phone, 0));
    assert!(a.0.distance(b.0) <= 1e-3 && a.1.angle_between(b.1) <= 1e-3, "lecturer {a:?}, phone {b:?}");
    assert!(drives >= 12, "the phone still sends its drive while it shows the lecturer's view: {drives} in 0.5 s");
    phone.room.as_mut().unwrap().closed(Some("the server restarted".into()));
    assert_eq!(phone.phone_pairing(), Some(physcam_core::PhonePairing::Connecting(Some("the server restarted".into()))));
}

#[test]
fn the_lecturer_sends_its_setup_when_it_changes_and_again_after_a_reconnect() {
    let mut lecturer = session();
    lecturer.open_room(CODE.into(), TOKEN.into(), "Ada".into());
    connect(&mut lecturer, 1, Role::Lecturer);
    let mut t = 0.0;
    let mut sent = |s: &mut Session| {
        for _ in 0..4 {
            frame(s, &mut t, 1.0 / 60.0);
        }
        let out: Vec<ClientMessage> = s.room.as_mut().unwrap().take_outbox().iter().map(|m| read_client(m).unwrap()).collect();
        let setups = out.iter().filter(|m| matches!(m, ClientMessage::Setup { .. })).count();
        let states = out.iter().filter(|m| matches!(m, ClientMessage::State { .. })).count();
        (setups, states >= 1)
    };
    assert_eq!(sent(&mut lecturer), (1, true), "the setup first, with the states");
    assert_eq!(sent(&mut lecturer), (0, true), "unchanged: the states alone");
    lecturer.cameras.set_params(presets::tripod());
    assert_eq!(sent(&mut lecturer), (1, true), "changed: the setup again");
    // The server restarted: the page connects again, and the new server gets the setup.
    lecturer.room.as_mut().unwrap().closed(None);
    connect(&mut lecturer, 1, Role::Lecturer);
    assert_eq!(sent(&mut lecturer), (1, true));
}
