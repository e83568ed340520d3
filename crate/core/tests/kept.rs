//! Every take that finishes in the session is handed to the shell to keep exactly once, however
//! it ended: stopped, a parameter change, a camera reset, a comparison, playing, removing its
//! camera, a re-recording — the defect was that only the viewer's stop button kept a take, so
//! recording a second take after a parameter change lost the first.
#![allow(missing_docs, clippy::unwrap_used)]

use physcam_core::storage::MemoryStorage;
use physcam_core::{Command, Event, Session};
use physcam_dynamics::take::{Channels, Take};
use physcam_dynamics::{PRESETS, presets};
use physcam_input::keyboard::Key;

fn session() -> Session {
    Session::new(Box::new(MemoryStorage::default()))
}

fn fly(s: &mut Session, frames: usize) {
    s.live.keyboard.set(Key::Forward, true);
    for _ in 0..frames {
        s.advance(&[], true, 1.0 / 60.0);
    }
    s.live.keyboard.set(Key::Forward, false);
}

/// The takes the shell was asked to keep since the last call, by name and length in steps.
fn kept(s: &mut Session) -> Vec<(String, usize)> {
    s.drain_events()
        .into_iter()
        .map(|e| match e {
            Event::TakeFinished(t) | Event::TakeKept(t) => (t.name.clone(), t.path.len()),
        })
        .collect()
}

fn record(s: &mut Session, frames: usize) {
    s.apply(Command::RecordStart);
    fly(s, frames);
}

#[test]
fn a_take_stopped_by_hand_is_kept_once() {
    let mut s = session();
    record(&mut s, 30);
    s.apply(Command::RecordStop);
    let k = kept(&mut s);
    assert_eq!(k.len(), 1, "{k:?}");
    assert_eq!(k[0].0, "take 1");
    assert!(k[0].1 > 1, "the take has its path: {k:?}");
    assert!(s.takes.current_is_kept());
    s.apply(Command::RecordStop); // nothing records: nothing more is kept
    s.apply(Command::KeepTake); // already kept: the shell may still be asked, the panel disables it
    assert_eq!(kept(&mut s).len(), 1, "keeping by hand is one more, asked for");
}

#[test]
fn record_change_a_parameter_record_again_keeps_both() {
    let mut s = session();
    record(&mut s, 30);
    // The panel's edit: a take has one parameter set, so it ends at the next frame.
    s.cameras.edit_params(|p| {
        p.mass *= 2.0;
        true
    });
    s.advance(&[], true, 1.0 / 60.0);
    record(&mut s, 20);
    s.apply(Command::RecordStop);
    let names: Vec<String> = kept(&mut s).into_iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["take 1", "take 2"]);
}

#[test]
fn a_reset_a_comparison_and_play_each_keep_the_take_they_end() {
    let mut s = session();
    record(&mut s, 20);
    s.apply(Command::ResetCamera);
    s.advance(&[], true, 1.0 / 60.0);
    assert_eq!(kept(&mut s).len(), 1, "reset");

    record(&mut s, 20);
    s.apply(Command::Compare(vec![("a".into(), presets::velocity_control()), ("b".into(), presets::tripod())]));
    assert_eq!(kept(&mut s).len(), 1, "compare");

    record(&mut s, 20);
    s.apply(Command::Play { speed: 1.0, looping: false });
    let k = kept(&mut s);
    assert_eq!(k.len(), 1, "play");
    assert_eq!(s.takes.current().map(|t| t.name.clone()), Some(k[0].0.clone()), "play plays the take just finished");

    s.apply(Command::StopPlayback);
    s.apply(Command::Select(s.cameras.all()[1].id));
    record(&mut s, 20);
    s.apply(Command::RemoveCamera(s.cameras.selected_id()));
    assert_eq!(kept(&mut s).len(), 1, "removing the recording camera");
    assert_eq!(s.cameras.all().len(), 1);
}

#[test]
fn a_preset_and_a_loaded_document_end_the_take_and_keep_it() {
    let mut s = session();
    record(&mut s, 20);
    s.apply(Command::ApplyPreset(PRESETS.iter().position(|p| p.name == "rail").unwrap()));
    s.advance(&[], true, 1.0 / 60.0);
    record(&mut s, 20);
    s.apply(Command::SetParams(Box::new(presets::walkthrough())));
    s.advance(&[], true, 1.0 / 60.0);
    assert_eq!(kept(&mut s).len(), 2);
}

#[test]
fn a_rerecording_is_kept_when_it_ends_and_when_it_is_stopped() {
    let mut s = session();
    record(&mut s, 30);
    s.apply(Command::RecordStop);
    let first = kept(&mut s);
    assert_eq!(first.len(), 1);
    // To its end: the pass is recorded and kept.
    s.apply(Command::Rerecord { take: None, channels: Channels::ORIENTATION });
    for _ in 0..120 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    let k = kept(&mut s);
    assert_eq!(k.len(), 1, "{k:?}");
    assert_eq!(s.takes.current().map(|t| t.layers.len()), Some(2));
    // Stopped half way (Esc): what it recorded is kept.
    s.apply(Command::Rerecord { take: None, channels: Channels::POSITION });
    for _ in 0..10 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    s.apply(Command::StopPlayback);
    assert_eq!(kept(&mut s).len(), 1);
    assert_eq!(s.takes.current().map(|t| t.layers.len()), Some(3));
}

#[test]
fn an_opened_take_is_not_kept_until_asked() {
    let mut s = session();
    record(&mut s, 20);
    s.apply(Command::RecordStop);
    let take: Take = s.takes.current().cloned().unwrap();
    let _ = kept(&mut s);
    s.apply(Command::OpenTake { take: Box::new(take), play: None });
    assert!(kept(&mut s).is_empty(), "opening is not finishing");
    assert!(!s.takes.current_is_kept());
    s.apply(Command::KeepTake);
    assert_eq!(kept(&mut s).len(), 1);
    assert!(s.takes.current_is_kept());
}

#[test]
fn a_command_that_fails_says_why_and_changes_nothing() {
    let mut s = session();
    let before = s.messages().posted();
    s.apply(Command::UndoLayer);
    s.apply(Command::LessonStep(3));
    s.apply(Command::RemoveCamera(s.cameras.selected_id()));
    let texts: Vec<String> = s.page_messages().into_iter().map(|m| m.text).collect();
    assert_eq!(s.messages().posted(), before + 3, "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("There is no take")), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("no lesson is open")), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("the last camera cannot be removed")), "{texts:?}");
    assert_eq!(s.cameras.all().len(), 1);
}
