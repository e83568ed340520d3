//! The viewer's core: share fragments, scene scaling, recording, history.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::DVec3;
use physcam_core::share::Shared;
use physcam_core::{History, REFERENCE_SCENE_SIZE_M, Rig, Sample};
use physcam_dynamics::{Drive, EmptyScene, Params, presets};
use physcam_input::Gains;

#[test]
fn share_fragments_round_trip_and_stay_short() {
    let default = Shared::default();
    let f = default.to_fragment();
    assert!(f.len() < 60, "{f}");
    assert_eq!(Shared::from_fragment(&format!("#{f}")).unwrap().unwrap(), default);
    for p in physcam_dynamics::PRESETS {
        let s = Shared {
            params: (p.build)(),
            gains: Gains { key_force: 7.5, ..Gains::default() },
            scene: Some("https://example.org/a b.glb".into()),
            ..Shared::default()
        };
        let back = Shared::from_fragment(&s.to_fragment()).unwrap().unwrap();
        assert_eq!(back, s, "{}", p.name);
        assert!(s.to_fragment().len() < 900, "{}: {}", p.name, s.to_fragment().len());
    }
    assert_eq!(Shared::from_fragment("#other=1").unwrap(), None);
    assert_eq!(Shared::from_fragment("").unwrap(), None);
}

#[test]
fn bad_fragments_say_what_is_wrong() {
    let enc = |json: &str| format!("p={}", base64::Engine::encode(&base64::engine::general_purpose::URL_SAFE_NO_PAD, json));
    let err = |f: &str| Shared::from_fragment(f).unwrap_err().to_string();
    assert!(err("p=%%%").contains("not base64url"));
    assert!(err(&enc("{nope")).contains("not JSON"));
    assert!(err(&enc(r#"{"v": 3}"#)).contains("made by a newer physcam"));
    assert!(err(&enc(r#"{"params": {}}"#)).contains("no valid version"));
    assert!(err(&enc(r#"{"v": 1, "params": {"version": 1, "mass": -1}}"#)).contains("mass: must be a number from 0.01"));
    assert!(err(&enc(r#"{"v": 1, "gains": {"key_force": "x"}}"#)).contains("input gains are invalid"));
    assert!(err(&enc(r#"{"v": 1, "gains": {"nope": 1}}"#)).contains("input gains are invalid"));
    assert!(err(&enc(r#"{"v": 1, "x": 1}"#)).contains("unknown key `x`"));
    assert!(err(&enc(r#"{"v": 1, "scene": 5}"#)).contains("scene must be a URL string"));
}

#[test]
fn the_rig_scales_to_the_scene() {
    // The same push moves a 1 km scene's camera 50 000 times further than a 2 cm scene's, in the same time.
    let push = Drive::new(DVec3::new(0.0, 0.0, -2.0), DVec3::ZERO);
    let mut moved = Vec::new();
    for diagonal in [0.02, REFERENCE_SCENE_SIZE_M, 1000.0] {
        let mut rig = Rig::new(presets::velocity_control());
        rig.fit_scene(diagonal, DVec3::new(0.0, 0.0, diagonal), physcam_core::rig::look_at(DVec3::new(0.0, 0.0, diagonal), DVec3::ZERO));
        let start = rig.state_world().position;
        assert!((start.z - diagonal).abs() < 1e-9 * diagonal.max(1.0));
        for _ in 0..60 {
            rig.advance(&push, 1.0 / 60.0, &EmptyScene);
        }
        moved.push((rig.state_world().position - start).length());
        // Looking at the target: forward is −z.
        assert!((rig.state_world().forward() - DVec3::NEG_Z).length() < 1e-9);
    }
    assert!((moved[2] / moved[0] - 1000.0 / 0.02).abs() < 1e-6 * 50_000.0);
    assert!((moved[1] / moved[0] - REFERENCE_SCENE_SIZE_M / 0.02).abs() < 1e-3);
}

#[test]
fn a_take_recorded_on_the_rig_replays_to_the_bit() {
    use physcam_dynamics::take::SceneRef;
    let mut rig = Rig::new(presets::hand_held());
    rig.fit_scene(35.0, DVec3::new(3.0, 2.0, 9.0), physcam_core::rig::look_at(DVec3::new(3.0, 2.0, 9.0), DVec3::ZERO)); // a scale of 1.75
    for _ in 0..17 {
        rig.advance(&Drive::new(DVec3::X, DVec3::new(0.0, 0.01, 0.0)), 1.0 / 60.0, &EmptyScene); // not at rest when recording starts
    }
    rig.start_take();
    let frames = [
        (Drive::new(DVec3::new(3.0, 0.0, -1.0), DVec3::new(0.0, 0.02, 0.0)), 40),
        (Drive::IDLE, 30),
        (Drive { brake: true, ..Drive::new(DVec3::X, DVec3::ZERO) }, 20),
    ];
    for (drive, n) in frames {
        for _ in 0..n {
            rig.advance(&drive, 1.0 / 61.0, &EmptyScene);
        }
    }
    let recorder = rig.stop_take().unwrap();
    // Moving when the take started: the start carries the velocities too.
    assert!(recorder.start().speed() > 0.0);
    let take =
        recorder.finish("t".into(), Default::default(), SceneRef { name: String::new(), url: None, scale: rig.scale() }, &EmptyScene);
    let end = take.path.last().unwrap();
    assert_eq!(end.position, rig.state_world().position, "the replay ends where the live camera is, to the bit");
    assert_eq!(end.orientation, rig.state_world().orientation);
    take.verify(&EmptyScene).unwrap();
}

#[test]
fn changing_the_parameters_or_resetting_ends_a_take() {
    let mut rig = Rig::new(presets::velocity_control());
    rig.start_take();
    rig.advance(&Drive::new(DVec3::X, DVec3::ZERO), 1.0 / 60.0, &EmptyScene);
    rig.params.mass = 2.0;
    rig.advance(&Drive::new(DVec3::X, DVec3::ZERO), 1.0 / 60.0, &EmptyScene);
    let ended = rig.take_ended().expect("ended by the parameter change");
    assert_eq!(ended.steps(), 2, "two steps of 1/120 s before the change");
    assert!(rig.recorder().is_none());
    rig.start_take();
    rig.reset();
    assert!(rig.take_ended().is_some() && rig.recorder().is_none());
}

#[test]
fn history_keeps_a_window() {
    let mut h = History::new(10.0);
    for i in 0..3000 {
        h.push(Sample { t: f64::from(i) / 120.0, ..Sample::default() });
    }
    let first = h.iter().next().unwrap().t;
    assert!((first - (2999.0 / 120.0 - 10.0)).abs() < 1.0 / 120.0 + 1e-9);
    h.push(Sample { t: 0.0, ..Sample::default() });
    assert_eq!(h.len(), 1);
    let _ = Params::default();
}
