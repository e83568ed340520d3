//! Takes: a recorded flight replays to the bit for every preset and both integrators, a
//! re-recording keeps the other channels bit for bit, seeking lands on the same states, and bad
//! documents are refused by key.
#![cfg(feature = "serde")]
#![allow(missing_docs, clippy::unwrap_used)]

use std::collections::BTreeMap;

use glam::{DQuat, DVec3};
use physcam_dynamics::take::{Channels, Overdub, Player, Recorder, SceneRef, Take, same};
use physcam_dynamics::{CameraState, Drive, EmptyScene, FixedStepper, Integrator, PRESETS, Params};

/// A live session's frames: uneven display intervals and a drive that changes as a hand's would
/// (pushes that start and stop, a slow twist, the brake for a while).
fn frames() -> Vec<(f64, Drive)> {
    (0..240)
        .map(|i| {
            let t = f64::from(i) / 60.0;
            let dt = 1.0 / 60.0 + 0.004 * (f64::from(i) * 1.7).sin(); // 12.7–20.7 ms
            let push = if (30..90).contains(&i) { -3.0 } else { 0.0 };
            let lift = if (60..70).contains(&i) { 0.4 } else { 0.0 }; // a small, brief push
            let twist = 0.03 * (t * 2.0).sin();
            let mut d = Drive::new(DVec3::new(0.2 * (t * 3.0).cos(), lift, push), DVec3::new(0.01, twist, 0.0));
            d.brake = (150..170).contains(&i);
            (dt, d)
        })
        .collect()
}

fn scene_ref() -> SceneRef {
    SceneRef { name: "test".into(), url: None, scale: 1.75 }
}

/// Flies `params` live through a `FixedStepper` while recording; returns the take and the live
/// state after every frame with its step count.
fn record(params: &Params) -> (Take, Vec<(u64, CameraState)>) {
    let start = CameraState::at_rest(DVec3::new(0.5, 1.6, 8.0), DQuat::from_rotation_y(0.3));
    let mut recorder = Recorder::new(&start, params);
    let mut live = FixedStepper::new(*recorder.start(), 1.0 / 120.0);
    let mut seen = Vec::new();
    for (dt, drive) in frames() {
        live.advance(params, &drive, dt, &EmptyScene, |h, _| recorder.step(h, &drive));
        seen.push((recorder.steps(), *live.state()));
    }
    (recorder.finish("t".into(), BTreeMap::new(), scene_ref(), &EmptyScene), seen)
}

fn assert_same_state(a: &CameraState, b: &CameraState, what: &str) {
    let (pa, pb) = (a.position.to_array(), b.position.to_array());
    let (qa, qb) = (a.orientation.to_array(), b.orientation.to_array());
    assert!(pa.iter().zip(pb).all(|(x, y)| same(*x, y)), "{what}: position {pa:?} vs {pb:?}");
    assert!(qa.iter().zip(qb).all(|(x, y)| same(*x, y)), "{what}: orientation {qa:?} vs {qb:?}");
    assert!(same(a.linear_velocity.x, b.linear_velocity.x) && same(a.angular_velocity.y, b.angular_velocity.y), "{what}: velocity");
}

fn all_presets() -> Vec<(String, Params)> {
    let mut out = Vec::new();
    for p in PRESETS {
        for integrator in [Integrator::Stable, Integrator::Paper] {
            let mut params = (p.build)();
            params.integrator = integrator;
            out.push((format!("{} / {integrator:?}", p.name), params));
        }
    }
    out
}

#[test]
fn every_preset_and_integrator_replays_the_live_flight_to_the_bit() {
    for (name, params) in all_presets() {
        let (take, seen) = record(&params);
        // The stored path is a replay; it must equal the live camera at every frame it passes.
        let mut player = Player::new(&take);
        player.prepare(&take, &EmptyScene);
        for (k, state) in &seen {
            player.seek(&take, &EmptyScene, *k);
            assert_same_state(player.state(), state, &format!("{name}, step {k}"));
        }
        take.verify(&EmptyScene).unwrap_or_else(|m| panic!("{name}: {m}"));
        // Through the document and back, still to the bit.
        let back = Take::from_json(&take.to_json()).unwrap();
        assert_eq!(back.to_json(), take.to_json(), "{name}: the document round-trips");
        back.verify(&EmptyScene).unwrap_or_else(|m| panic!("{name} after JSON: {m}"));
        // The paper's integrator steps once per frame: its lengths are kept step by step.
        let each = matches!(take.steps, physcam_dynamics::take::Steps::Each(_));
        assert_eq!(each, params.integrator == Integrator::Paper, "{name}: step lengths");
    }
}

#[test]
fn the_path_is_in_world_metres_sampled_at_thirty_hertz_and_ends_at_the_last_step() {
    let (take, seen) = record(&physcam_dynamics::presets::velocity_control());
    assert_eq!(take.every, 4, "120 Hz steps, a sample every 4 (30 Hz)");
    let last = seen.last().unwrap().1;
    let end = take.path.last().unwrap();
    // World = rig × scale, the same multiplication the viewer's state() does.
    assert_eq!(end.position, last.position * 1.75);
    assert!((end.t - take.steps.count() as f64 / 120.0).abs() < 1e-9);
    assert!(take.path.windows(2).all(|w| w[1].t > w[0].t), "times increase");
}

#[test]
fn re_recording_orientation_keeps_positions_and_replays_to_the_bit() {
    let params = physcam_dynamics::presets::velocity_control();
    let (take, _) = record(&params);
    let mut dub = Overdub::new(&take, Channels::ORIENTATION, &physcam_dynamics::presets::tripod());
    let mut k = 0;
    while !dub.at_end() {
        // A different hand on the second pass: a steady yaw the first pass never had.
        let turn = Drive::new(DVec3::ZERO, DVec3::new(0.0, if k < 300 { 0.08 } else { 0.0 }, 0.0));
        dub.step(&turn, &EmptyScene);
        k += 1;
    }
    let new = dub.finish(&EmptyScene);
    assert_eq!(new.layers.len(), 2);
    assert_eq!(new.path.len(), take.path.len());
    for (a, b) in take.path.iter().zip(&new.path) {
        assert_eq!(a.position.to_array().map(f64::to_bits), b.position.to_array().map(f64::to_bits), "t={}: position kept to the bit", a.t);
    }
    let turned = take.path.iter().zip(&new.path).filter(|(a, b)| a.orientation != b.orientation).count();
    assert!(turned > take.path.len() / 2, "the orientation is the new pass's ({turned} samples differ)");
    new.verify(&EmptyScene).unwrap();
    Take::from_json(&new.to_json()).unwrap().verify(&EmptyScene).unwrap();
    // Undo gives back the first pass's path exactly.
    let undone = new.undo_layer(&EmptyScene).unwrap();
    assert_eq!(undone.path, take.path);
    assert!(take.undo_layer(&EmptyScene).is_none(), "a first pass has nothing to undo");
}

#[test]
fn re_recording_one_position_axis_keeps_the_other_two_and_the_orientation() {
    let (take, _) = record(&physcam_dynamics::presets::velocity_control());
    let mut dub = Overdub::new(&take, Channels::parse(["y"]).unwrap(), &physcam_dynamics::presets::velocity_control());
    while !dub.at_end() {
        dub.step(&Drive::new(DVec3::new(0.0, 0.5, 0.0), DVec3::ZERO), &EmptyScene);
    }
    let new = dub.finish(&EmptyScene);
    for (a, b) in take.path.iter().zip(&new.path) {
        assert!(same(a.position.x, b.position.x) && same(a.position.z, b.position.z), "x and z kept");
        assert_eq!(a.orientation, b.orientation, "orientation kept");
    }
    assert!(new.path.last().unwrap().position.y > take.path.last().unwrap().position.y + 0.5, "y rose under the new push");
    new.verify(&EmptyScene).unwrap();
}

#[test]
fn a_re_recording_stopped_early_goes_idle_and_still_replays() {
    let (take, _) = record(&physcam_dynamics::presets::velocity_control());
    let mut dub = Overdub::new(&take, Channels::ORIENTATION, &physcam_dynamics::presets::velocity_control());
    for _ in 0..100 {
        dub.step(&Drive::new(DVec3::ZERO, DVec3::new(0.0, 0.1, 0.0)), &EmptyScene);
    }
    let new = dub.finish(&EmptyScene);
    assert_eq!(new.layers[1].drives.last().unwrap().drive, Drive::IDLE, "idle from where it stopped");
    assert_eq!(new.layers[1].drives.last().unwrap().at, 100);
    new.verify(&EmptyScene).unwrap();
}

#[test]
fn yaw_pitch_roll_round_trips() {
    use physcam_dynamics::take::{from_yaw_pitch_roll, yaw_pitch_roll};
    for (y, p, r) in [(0.3, -0.2, 0.1), (-2.5, 1.2, -3.0), (0.0, 0.0, 0.0), (3.1, -1.5, 0.7)] {
        let q = DQuat::from_rotation_y(y) * DQuat::from_rotation_x(p) * DQuat::from_rotation_z(r);
        let a = yaw_pitch_roll(q);
        assert!((a[0] - y).abs() < 1e-12 && (a[1] - p).abs() < 1e-12 && (a[2] - r).abs() < 1e-12, "{a:?} vs {y} {p} {r}");
        assert!(from_yaw_pitch_roll(a).dot(q).abs() > 1.0 - 1e-15);
    }
}

#[test]
fn a_changed_stored_path_is_found_at_its_first_differing_sample() {
    let (mut take, _) = record(&physcam_dynamics::presets::velocity_control());
    take.path[7].position.x = f64::from_bits(take.path[7].position.x.to_bits() + 1); // one ulp
    let m = take.verify(&EmptyScene).unwrap_err();
    assert_eq!(m.index, 7);
    assert!(m.to_string().starts_with("sample 7 (t = "), "{m}");
    assert!(m.to_string().contains("px"), "{m}");
}

#[test]
fn seeking_anywhere_matches_playing_through() {
    let (take, _) = record(&physcam_dynamics::presets::hand_held());
    let mut through = Player::new(&take);
    let mut states = vec![*through.state()];
    for _ in 0..take.steps.count() {
        through.advance(&take, &EmptyScene, None);
        states.push(*through.state());
    }
    let mut p = Player::new(&take);
    p.prepare(&take, &EmptyScene);
    for k in [400, 3, 257, 256, 0, 480, 100, 479] {
        p.seek(&take, &EmptyScene, k);
        assert_eq!(p.state(), &states[k as usize], "step {k}");
    }
    assert_eq!(p.step_at(1.0), 120, "1 s at 120 Hz");
    assert_eq!(p.step_at(-1.0), 0);
}

#[test]
fn bad_documents_name_the_key_and_say_what_is_wrong() {
    let (take, _) = record(&physcam_dynamics::presets::velocity_control());
    let good = take.to_value();
    let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v = good.clone();
        edit(&mut v);
        Take::from_value(&v).unwrap_err().to_string()
    };
    assert_eq!(refused(&|v| v["take"] = 2.into()), "`take` is version 2, newer than this physcam reads (1); update physcam");
    let m = refused(&|v| v["colour"] = "red".into());
    assert!(m.starts_with("`colour` is not a take key"), "{m}");
    assert!(refused(&|v| v["path"]["samples"][3][2] = "x".into()).starts_with("`path.samples[3][2]` must be a number"));
    assert!(refused(&|v| v["path"]["samples"].as_array_mut().unwrap().pop().map(drop).unwrap()).starts_with("`path.samples` holds"));
    assert!(refused(&|v| v["drives"][1][0] = 0.into()).contains("not after the previous change"));
    assert!(refused(&|v| v["drives"][0][0] = 100_000.into()).contains("but the take has"));
    assert!(refused(&|v| v["drives"][0][3] = 1e7.into()).starts_with("`drives[0][3]` must be within"));
    assert!(refused(&|v| v["steps"]["dt"] = (-1.0).into()).starts_with("`steps.dt` must be within"));
    assert!(refused(&|v| v["params"]["mass"] = (-1.0).into()).starts_with("`params.mass`"));
    assert!(refused(&|v| v["start"]["orientation"] = serde_json::json!([2, 0, 0, 0])).contains("unit quaternion"));
    assert!(
        refused(&|v| v["layers"] = serde_json::json!([{"channels": ["up"], "params": {"version": 1}, "drives": []}]))
            .contains("unknown channel")
    );
    assert!(
        refused(&|v| {
            v.as_object_mut().unwrap().remove("start");
        })
        .starts_with("`start` is missing")
    );
    assert!(Take::from_json("{").unwrap_err().to_string().starts_with("This is not a take: it is not valid JSON"));
    assert!(Take::from_json("{\"version\": 1}").unwrap_err().to_string().starts_with("This is not a take"));
    // Non-finite numbers cannot be written as JSON; a huge literal parses as infinity and is refused.
    assert!(refused(&|v| v["scene"]["scale"] = serde_json::Value::from(0.0)).starts_with("`scene.scale` must be within"));
    let text = take.to_json().replacen("\"scale\":1.75", "\"scale\":1e999", 1);
    assert!(Take::from_json(&text).is_err());
}

#[test]
fn a_ten_minute_take_is_under_ten_megabytes_with_a_hand_on_the_device_all_the_time() {
    // Worst case for size: a new drive on all six axes every displayed frame (60 Hz), as a 3D
    // mouse held off centre gives.
    let params = physcam_dynamics::presets::velocity_control();
    let mut recorder = Recorder::new(&CameraState::default(), &params);
    let mut live = FixedStepper::new(*recorder.start(), 1.0 / 120.0);
    for i in 0..36_000u32 {
        let x = f64::from(i) * 0.001;
        let drive = Drive::new(DVec3::new(x.sin(), x.cos(), -1.0 - x.sin()), DVec3::new(0.01 * x.cos(), 0.02 * x.sin(), 0.003));
        live.advance(&params, &drive, 1.0 / 60.0, &EmptyScene, |h, _| recorder.step(h, &drive));
    }
    let take = recorder.finish("ten minutes".into(), BTreeMap::new(), scene_ref(), &EmptyScene);
    let bytes = take.to_json().len();
    println!("10-minute take, drive changing every frame on six axes: {:.2} MB", bytes as f64 / 1e6);
    assert!(bytes < 10_000_000, "{bytes} bytes");
    assert!((take.duration() - 600.0).abs() < 1e-6);
}

/// A take recorded before the ground held by default has no `floor` key in its parameters: it
/// reads as off (as it was flown), while a parameter document without the key gets the ground.
/// One with the key keeps it.
#[test]
fn a_take_without_the_floor_key_replays_without_the_floor() {
    let off = Params { floor: false, ..(PRESETS[0].build)() };
    let (take, _) = record(&off);
    let mut doc: serde_json::Value = serde_json::from_str(&take.to_json()).unwrap();
    doc["params"].as_object_mut().unwrap().remove("floor");
    let old = Take::from_json(&doc.to_string()).unwrap();
    assert!(!old.layers[0].params.floor);
    assert_eq!(old.to_json(), take.to_json(), "the same take once read");
    old.verify(&EmptyScene).unwrap();
    assert!(Params::from_value(&doc["params"]).unwrap().floor, "a parameter document without the key");
    let (on, _) = record(&Params { floor: true, ..off });
    assert!(Take::from_json(&on.to_json()).unwrap().layers[0].params.floor);
}
