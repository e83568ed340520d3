//! Takes in the session: record with the keyboard, play, scrub, re-record some channels, undo,
//! Esc, live input ignored while playing, bad files changing nothing, and the exports.
#![allow(missing_docs, clippy::unwrap_used)]

use physcam_core::Session;
use physcam_core::export::take_glb;
use physcam_core::storage::MemoryStorage;
use physcam_dynamics::take::{Channels, Take, same};
use physcam_dynamics::{EmptyScene, Integrator, PRESETS};
use physcam_input::keyboard::Key;

fn session() -> Session {
    Session::new(Box::new(MemoryStorage::default()))
}

/// Flies with the keyboard for `frames` frames of 1/60 s: forward, then a turn, then nothing.
fn fly(s: &mut Session, frames: usize) {
    for i in 0..frames {
        s.live.keyboard.set(Key::Forward, i < frames / 3);
        s.live.keyboard.set(Key::YawLeft, (frames / 4..frames / 2).contains(&i));
        s.advance(&[], true, 1.0 / 60.0);
    }
    s.live.keyboard.set(Key::Forward, false);
    s.live.keyboard.set(Key::YawLeft, false);
}

fn recorded(s: &mut Session, frames: usize) -> Take {
    s.start_recording().unwrap();
    fly(s, frames);
    s.stop_recording().unwrap()
}

#[test]
fn every_preset_and_both_integrators_record_and_replay_to_the_bit_in_the_session() {
    for p in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut s = session();
            let mut params = (p.build)();
            params.integrator = integrator;
            s.cameras.set_params(params);
            fly(&mut s, 20); // moving when recording starts
            s.start_recording().unwrap();
            let mut live = Vec::new();
            for i in 0..120 {
                s.live.keyboard.set(Key::Forward, i % 40 < 25);
                s.live.keyboard.set(Key::PitchUp, i % 30 < 5);
                s.advance(&[], true, 1.0 / 60.0 + 0.003 * f64::from(i % 3));
                live.push(s.page_state());
            }
            let take = s.stop_recording().unwrap();
            take.verify(&EmptyScene).unwrap_or_else(|m| panic!("{} {integrator:?}: {m}", p.name));
            let last = take.path.last().unwrap();
            let end = live.last().unwrap();
            assert_eq!(last.position.to_array(), end.position, "{} {integrator:?}: the replay ends where the flight did", p.name);
            // Playing it back puts the camera on the take's path: at the end, exactly there.
            s.play(1.0, false);
            s.seek(1e9);
            let shown = s.page_state();
            assert!(shown.position.iter().zip(last.position.to_array()).all(|(a, b)| same(*a, b)), "{}: {shown:?}", p.name);
        }
    }
}

#[test]
fn playback_follows_the_path_ignores_live_input_and_stops_on_esc() {
    let mut s = session();
    let take = recorded(&mut s, 180);
    s.play(1.0, false);
    let p = s.page_playback();
    assert!(p.active && !p.paused && (p.duration - take.duration()).abs() < 1e-12);
    // Frames of 1/30 s: every sample lands on a step with a stored sample (4 steps of 1/120 s).
    s.live.keyboard.set(Key::Back, true); // ignored while the take plays
    for i in 1..=30 {
        s.advance(&[], true, 1.0 / 30.0);
        let sample = take.path[i]; // sample i is step 4i
        let here = s.page_state();
        assert!(
            here.position.iter().zip(sample.position.to_array()).all(|(a, b)| same(*a, b)),
            "frame {i}: {:?} vs {:?}",
            here.position,
            sample.position
        );
    }
    s.live.keyboard.set(Key::Back, false);
    // Scrub back and forth: the same states.
    s.seek(0.5);
    let a = s.page_state().position;
    s.seek(2.5);
    s.seek(0.5);
    assert_eq!(s.page_state().position, a);
    // Speed and loop.
    s.takes.playback_mut().unwrap().set_speed(10.0);
    assert_eq!(s.page_playback().speed, 4.0, "clamped to 4×");
    s.takes.playback_mut().unwrap().looping = true;
    for _ in 0..60 {
        s.advance(&[], true, 1.0 / 30.0);
    }
    assert!(s.page_playback().active && !s.page_playback().paused, "looping keeps playing");
    // Esc: off the timeline, the camera stays where the take left it.
    let at = s.page_state().position;
    s.stop_playback();
    assert!(!s.page_playback().active);
    assert_eq!(s.page_state().position, at);
    // And it flies again under live input.
    fly(&mut s, 30);
    assert_ne!(s.page_state().position, at);
}

#[test]
fn a_non_looping_playback_pauses_at_the_end() {
    let mut s = session();
    let take = recorded(&mut s, 60);
    s.play(4.0, false);
    for _ in 0..30 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    let p = s.page_playback();
    assert!(p.paused && (p.t - take.duration()).abs() < 1e-12, "{p:?}");
}

#[test]
fn re_recording_orientation_keeps_the_positions_to_the_bit_and_undo_restores_the_take() {
    let mut s = session();
    let take = recorded(&mut s, 240);
    s.rerecord(Channels::ORIENTATION).unwrap();
    assert_eq!(s.page_playback().rerecording, Some(vec!["yaw", "pitch", "roll"]));
    s.live.keyboard.set(Key::PitchUp, true);
    let mut frames = 0;
    while s.page_playback().rerecording.is_some() {
        s.advance(&[], true, 1.0 / 60.0);
        frames += 1;
        assert!(frames < 1000);
    }
    s.live.keyboard.set(Key::PitchUp, false);
    let new = s.takes.current().unwrap().clone();
    assert_eq!(new.layers.len(), 2);
    for (a, b) in take.path.iter().zip(&new.path) {
        assert_eq!(a.position.to_array().map(f64::to_bits), b.position.to_array().map(f64::to_bits));
    }
    assert_ne!(new.path.last().unwrap().orientation, take.path.last().unwrap().orientation, "pitched up on the second pass");
    Take::from_json(&new.to_json()).unwrap().verify(&EmptyScene).unwrap();
    s.undo_layer().unwrap();
    assert_eq!(s.takes.current().unwrap().path, take.path);
    assert!(s.undo_layer().is_err(), "nothing left to undo");
}

#[test]
fn esc_during_a_re_recording_keeps_what_was_recorded() {
    let mut s = session();
    recorded(&mut s, 240);
    s.rerecord(Channels::parse(["yaw"]).unwrap()).unwrap();
    s.live.keyboard.set(Key::YawRight, true);
    for _ in 0..30 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    s.stop_playback();
    let t = s.takes.current().unwrap();
    assert_eq!(t.layers.len(), 2);
    assert_eq!(t.layers[1].drives.last().unwrap().drive, physcam_dynamics::Drive::IDLE);
    t.verify(&EmptyScene).unwrap();
}

#[test]
fn a_damaged_take_file_gives_a_message_and_changes_nothing() {
    let mut s = session();
    let take = recorded(&mut s, 60);
    let before = s.takes.serial();
    let text = take.to_json();
    for (bad, want) in [
        (text[..text.len() / 2].to_owned(), "This take cannot be opened: This is not a take: it is not valid JSON"),
        (text.replacen("\"take\":1", "\"take\":3", 1), "`take` is version 3, newer"),
        (text.replacen("\"name\":", "\"nmae\":", 1), "`nmae` is not a take key"),
        ("{\"take\":1}".to_owned(), "`params` is missing"),
    ] {
        let e = s.open_take(&bad).unwrap_err();
        assert!(e.contains(want), "{e}");
        assert_eq!(s.takes.serial(), before, "nothing changed");
        assert!(!s.page_playback().active);
    }
    s.open_take(&text).unwrap();
    assert!(s.page_playback().active && s.page_playback().paused, "opened ready to play");
}

#[test]
fn a_take_whose_path_was_changed_says_so_when_opened() {
    let mut s = session();
    let mut take = recorded(&mut s, 60);
    take.path[3].position.y += 1.0;
    s.open_take(&take.to_json()).unwrap();
    assert!(s.page_messages().iter().any(|m| m.text.contains("differs from its recomputation: sample 3")));
}

#[test]
fn recording_is_refused_while_a_take_plays_and_the_page_shows_the_seconds() {
    let mut s = session();
    s.start_recording().unwrap();
    fly(&mut s, 60);
    let secs = s.page_playback().recording.unwrap();
    assert!((secs - 1.0).abs() < 0.01, "{secs}");
    s.stop_recording();
    s.play(1.0, false);
    assert!(s.start_recording().is_err());
}

#[test]
fn the_glb_export_parses_and_its_animation_samples_are_the_path() {
    let mut s = session();
    let take = recorded(&mut s, 120);
    let bytes = take_glb(&take);
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = gltf.blob.clone().unwrap();
    let node = gltf.document.nodes().next().unwrap();
    assert!(node.camera().is_some(), "a camera node");
    let anim = gltf.document.animations().next().unwrap();
    let mut seen = 0;
    for channel in anim.channels() {
        assert_eq!(channel.target().node().index(), 0);
        let reader = channel.reader(|_| Some(&blob));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        assert_eq!(times.len(), take.path.len());
        for (t, s) in times.iter().zip(&take.path) {
            assert_eq!(*t, s.t as f32);
        }
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Translations(it) => {
                for (p, s) in it.zip(&take.path) {
                    assert_eq!(p, s.position.to_array().map(|x| x as f32));
                }
                seen |= 1;
            }
            gltf::animation::util::ReadOutputs::Rotations(r) => {
                for (q, s) in r.into_f32().zip(&take.path) {
                    let o = s.orientation;
                    assert_eq!(q, [o.x, o.y, o.z, o.w].map(|x| x as f32));
                }
                seen |= 2;
            }
            _ => panic!("only translation and rotation"),
        }
    }
    assert_eq!(seen, 3);
    // The CSV export: a header and a row per sample.
    let csv = take.path_csv();
    assert!(csv.starts_with("t,px,py,pz,qw,qx,qy,qz\n"));
    assert_eq!(csv.lines().count(), take.path.len() + 1);
    let row: Vec<f64> = csv.lines().nth(5).unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(row, take.path[4].values().to_vec());
}

/// Whether every step between consecutive trail points in each run is one the camera could have
/// flown: at most its top speed over the time between them (a frame of 1/60 s at 1× here), with
/// a margin for the speed changing within the frame.
fn runs_are_continuous(s: &Session, top_speed: f64) -> bool {
    s.cameras
        .selected()
        .trail
        .runs()
        .iter()
        .all(|run| run.windows(2).all(|w| w[0].1.distance(w[1].1) <= 1.5 * top_speed * (w[1].0 - w[0].0) + 1e-9))
}

#[test]
fn a_seek_a_loop_and_a_reset_break_the_plot_and_the_trail_where_motion_does_not() {
    let mut s = session();
    let take = recorded(&mut s, 240);
    let top_speed = take.path.windows(2).map(|w| w[0].position.distance(w[1].position) / (w[1].t - w[0].t)).fold(0.0, f64::max);
    assert!(top_speed > 0.1, "the take moves: {top_speed}");
    let runs = |s: &Session| (s.cameras.selected().history.runs().len(), s.cameras.selected().trail.runs().len());
    s.play(1.0, false);
    let (plot_at_play, trail_at_play) = runs(&s);
    for _ in 0..120 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    // Playing is motion: no new run.
    assert_eq!(runs(&s), (plot_at_play, trail_at_play), "playing adds no break");
    // Seek back from 2 s to 0.5 s: the camera is put there, so a new run starts at that sample.
    s.seek(0.5);
    let after_seek = runs(&s);
    assert_eq!(after_seek, (plot_at_play + 1, trail_at_play + 1), "a seek breaks the plot and the trail");
    let last = s.cameras.selected().history.runs().last().unwrap().clone();
    assert!(last.len() == 1 && last[0].jump, "the seek's sample starts its run");
    for _ in 0..30 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    assert_eq!(runs(&s), after_seek, "playing on from the seek is one run");
    // A loop: the 4 s take looping at 1× for 5 s goes back to its start once.
    s.takes.playback_mut().unwrap().looping = true;
    let before_loop = runs(&s);
    let frames_to_loop = ((take.duration() - 1.0) * 60.0).ceil() as usize + 30;
    for _ in 0..frames_to_loop {
        s.advance(&[], true, 1.0 / 60.0);
    }
    assert_eq!(runs(&s), (before_loop.0 + 1, before_loop.1 + 1), "the loop back to the start is one break");
    assert!(runs_are_continuous(&s, top_speed), "no trail run jumps farther than the camera flies");
    // A reset off the timeline: the plot breaks (the trail starts over).
    s.stop_playback();
    let before_reset = runs(&s).0;
    s.cameras.reset_all();
    s.advance(&[], true, 1.0 / 60.0);
    assert_eq!(runs(&s).0, before_reset + 1, "a reset breaks the plot");
    assert_eq!(runs(&s).1, 1, "the trail starts over at the reset");
}
