//! camsim end to end: the documented output, closed-form trajectories, and every kind of bad input.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

fn camsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_camsim")).args(args).output().unwrap()
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("camsim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn rows(out: &Output) -> Vec<Vec<f64>> {
    let text = String::from_utf8(out.stdout.clone()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,px,py,pz,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,static_mask");
    lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect()
}

fn fails_with(args: &[&str], want: &str) {
    let out = camsim(args);
    assert!(!out.status.success(), "{args:?} should fail");
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains(want), "{args:?}: stderr `{err}` lacks `{want}`");
    assert_eq!(err.trim().lines().count().min(1), 1);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty() || !String::from_utf8_lossy(&out.stdout).contains("panicked"));
}

#[test]
fn acceleration_control_trajectory_is_closed_form() {
    let preset = camsim(&["preset", "acceleration-control"]);
    assert!(preset.status.success());
    let params = temp("accel.json", std::str::from_utf8(&preset.stdout).unwrap());
    let input = temp("push.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,-2,0,0,0\n1,0,0,0,0,0,0\n3,0,0,0,0,0,0\n");
    let out = camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--every", "0.5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = rows(&out);
    let times: Vec<f64> = r.iter().map(|row| row[0]).collect();
    assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
    for row in &r {
        let t = row[0];
        // 2 N on 1 kg for 1 s, then coasting at 2 m/s.
        let z = if t <= 1.0 { -t * t } else { -1.0 - 2.0 * (t - 1.0) };
        assert!((row[3] - z).abs() < 1e-9, "t={t}: pz {} vs {z}", row[3]);
        assert_eq!(row[14], 0.0);
    }
}

/// The ground holds by default in camsim too, given the scene: acceleration control pushed down
/// from `h` = 2 m above the ground at 5 N reaches it at `t* = √(2 m h / F)` ≈ 0.89 s and stays
/// with its centre half the box's height above it (and no vertical speed); without the scene
/// (empty space) or with `"floor": false` it falls as `y₀ − F t²/(2m)`, 22.5 m in 3 s.
#[test]
fn the_floor_holds_in_a_scene_and_is_off_when_the_document_says_so() {
    use physcam_dynamics::DistanceField;
    let glb = concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/assets/default.glb");
    let ground = physcam_scene::load(&std::fs::read(glb).unwrap()).unwrap().ground().unwrap();
    let preset = camsim(&["preset", "acceleration-control"]);
    let on = temp("floor-on.json", std::str::from_utf8(&preset.stdout).unwrap());
    let mut doc: serde_json::Value = serde_json::from_slice(&preset.stdout).unwrap();
    assert_eq!(doc["floor"], serde_json::json!(true));
    doc["floor"] = serde_json::json!(false);
    let off = temp("floor-off.json", &doc.to_string());
    let input = temp("down.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,-5,0,0,0,0\n3,0,-5,0,0,0,0\n");
    let start = format!("30,{},30,1,0,0,0", ground + 0.1 + 2.0);
    let run = |params: &PathBuf, scene: bool| {
        let mut args =
            vec!["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--every", "0.5", "--start", &start];
        if scene {
            args.extend(["--scene", glb]);
        }
        let out = camsim(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        rows(&out)
    };
    let held = run(&on, true);
    let last = held.last().unwrap();
    assert_eq!(last[0], 3.0);
    assert!((last[2] - (ground + 0.1)).abs() < 1e-9 && last[9] == 0.0, "on the ground: {last:?}");
    assert!(held.iter().all(|r| r[2] >= ground + 0.1 - 1e-9));
    for fell in [run(&on, false), run(&off, true)] {
        let y = fell.last().unwrap()[2];
        assert!((y - (ground + 2.1 - 22.5)).abs() < 1e-9, "falls through: {y}");
    }
}

#[test]
fn start_sets_the_initial_pose_and_motion() {
    let params = temp("accel2.json", r#"{"version": 1, "linear": {"viscous": [0, 0, 0]}, "angular": {"viscous": [0, 0, 0]}}"#);
    let input = temp("idle.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,0,0,0,0\n2,0,0,0,0,0,0\n");
    // Facing +x (yawed −90°), moving at 1 m/s along world x: after 2 s, 2 m further.
    let q = [std::f64::consts::FRAC_1_SQRT_2, 0.0, -std::f64::consts::FRAC_1_SQRT_2, 0.0];
    let start = format!("1,2,3,{},{},{},{},1,0,0,0,0,0", q[0], q[1], q[2], q[3]);
    let out = camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--every", "1", "--start", &start]);
    let r = rows(&out);
    assert_eq!(r[0][1..4], [1.0, 2.0, 3.0]);
    let last = r.last().unwrap();
    assert!((last[1] - 3.0).abs() < 1e-9 && (last[2] - 2.0).abs() < 1e-12, "{last:?}");
    assert!((last[4] - q[0]).abs() < 1e-12 && (last[6] - q[2]).abs() < 1e-12);
}

#[test]
fn default_every_prints_every_step_and_the_end() {
    let params = temp("default.json", r#"{"version": 1}"#);
    let input = temp("short.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0,0\n0.1,0,0,0,0,0,0\n");
    let out = camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--dt", "0.01"]);
    let r = rows(&out);
    assert_eq!(r.len(), 11);
    assert!((r[10][0] - 0.1).abs() < 1e-12);
    assert!(r[10][1] > 0.0);
}

#[test]
fn static_mask_reports_static_axes() {
    let p = camsim(&["preset", "position-control"]);
    let params = temp("pos.json", std::str::from_utf8(&p.stdout).unwrap());
    let input = temp("hold.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0,0\n5,0,0,0,0,0,0\n");
    let r = rows(&camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--every", "1"]));
    let last = r.last().unwrap();
    assert_eq!(last[14], 63.0);
    // Deflected by F/k = 1/10 m.
    assert!((last[1] - 0.1).abs() < 1e-4, "{}", last[1]);
}

#[test]
fn presets_are_listed_and_printed() {
    let out = camsim(&["presets"]);
    let text = String::from_utf8(out.stdout).unwrap();
    for name in [
        "acceleration-control",
        "velocity-control",
        "position-control",
        "flying-vehicle",
        "walkthrough",
        "tripod",
        "dolly",
        "rail",
        "hand-held",
    ] {
        assert!(text.contains(name), "{name}");
        let doc = camsim(&["preset", name]);
        assert!(doc.status.success());
        assert!(String::from_utf8(doc.stdout).unwrap().contains("\"version\": 1"));
    }
}

#[test]
fn bad_input_gives_one_clear_line() {
    let good = temp("good.json", r#"{"version": 1}"#);
    let good = good.to_str().unwrap();
    let input = temp("good.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    let input = input.to_str().unwrap();
    let bad_json = temp("bad.json", r#"{"version": 1, "mass": -1}"#);
    let truncated = temp("trunc.json", r#"{"version": 1, "mass""#);
    let newer = temp("newer.json", r#"{"version": 9}"#);
    let bad_header = temp("h.csv", "time,fx\n0,1\n");
    let short_row = temp("s.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,2\n");
    let nan = temp("n.csv", "t,fx,fy,fz,tx,ty,tz\n0,NaN,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    let back = temp("b.csv", "t,fx,fy,fz,tx,ty,tz\n1,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n");
    let empty = temp("e.csv", "");
    let only_header = temp("o.csv", "t,fx,fy,fz,tx,ty,tz\n");
    let binary = temp("bin.csv", "\u{0}\u{1}garbage");
    let p = |x: &PathBuf| x.to_str().unwrap().to_owned();
    fails_with(&["run", "--params", &p(&bad_json), "--input", input], "mass: must be a number from 0.01");
    fails_with(&["run", "--params", &p(&truncated), "--input", input], "not a valid JSON document");
    fails_with(&["run", "--params", &p(&newer), "--input", input], "newer physcam");
    fails_with(&["run", "--params", "/nonexistent/p.json", "--input", input], "cannot read /nonexistent/p.json");
    fails_with(&["run", "--params", good, "--input", &p(&bad_header)], "line 1: expected the header");
    fails_with(&["run", "--params", good, "--input", &p(&short_row)], "line 2: expected 7 fields, got 3");
    fails_with(&["run", "--params", good, "--input", &p(&nan)], "line 2: `fx` is not a finite number");
    fails_with(&["run", "--params", good, "--input", &p(&back)], "line 3: time goes backwards");
    fails_with(&["run", "--params", good, "--input", &p(&empty)], "empty input");
    fails_with(&["run", "--params", good, "--input", &p(&only_header)], "no input rows");
    fails_with(&["run", "--params", good, "--input", &p(&binary)], "expected the header");
    fails_with(&["run", "--params", good, "--input", input, "--dt", "0"], "--dt must be a number of seconds above 0");
    fails_with(&["run", "--params", good, "--input", input, "--dt", "abc"], "--dt must be");
    fails_with(&["run", "--params", good, "--input", input, "--every"], "--every needs a value");
    fails_with(&["run", "--params", good], "run needs --input");
    fails_with(&["run", "--input", input], "run needs --params");
    fails_with(&["run", "--params", good, "--input", input, "--bogus"], "unknown argument `--bogus`");
    fails_with(&["preset", "nope"], "no preset named `nope`");
    fails_with(&["frobnicate"], "unknown command `frobnicate`");
    fails_with(&[], "usage: camsim");
    fails_with(&["run", "--params", good, "--input", input, "--start", "1,2,3"], "--start must be 7 or 13 numbers");
    fails_with(&["run", "--params", good, "--input", input, "--start", "0,0,0,0,0,0,0"], "must not be zero");
    fails_with(&["run", "--params", good, "--input", input, "--start", "a,b"], "--start must be 7 or 13 finite numbers");
}

#[test]
fn the_paper_integrator_runs_in_steps_of_exactly_dt() {
    // Acceleration control under the paper's scheme: B3 with no friction or spring is exact for a
    // constant force, x = F t²/2m at step ends. With --dt 0.1 and a row at 0.25, the push lasts the
    // three steps starting at 0, 0.1, 0.2 and stops from the step starting at 0.3; the end row at
    // 0.55 ends the run at the first step end after it, 0.6. Output at each 0.2 multiple's first
    // step end, and at the end.
    let params =
        temp("paper.json", r#"{"version": 1, "integrator": "paper", "linear": {"viscous": [0, 0, 0]}, "angular": {"viscous": [0, 0, 0]}}"#);
    let input = temp("paper.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,-2,0,0,0\n0.25,0,0,0,0,0,0\n0.55,0,0,0,0,0,0\n");
    let out = camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--dt", "0.1", "--every", "0.2"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = rows(&out);
    let times: Vec<f64> = r.iter().map(|row| row[0]).collect();
    let want = [0.0, 0.2, 0.4, 0.6];
    assert_eq!(times.len(), want.len(), "{times:?}");
    for (t, w) in times.iter().zip(want) {
        assert!((t - w).abs() < 1e-12, "{times:?}");
    }
    // Velocity after three steps of 2 N on 1 kg: 0.6 m/s, then constant.
    assert!((r[3][10] + 0.6).abs() < 1e-12, "vz {}", r[3][10]);
}

#[test]
fn work_is_bounded_and_refused_in_one_line_beyond_the_limits() {
    let params = temp("bound.json", r#"{"version": 1}"#);
    let short = temp("short.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    let long = temp("long.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0,0\n1e9,0,0,0,0,0,0\n");
    let forever = temp("forever.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0,0\n1e12,0,0,0,0,0,0\n");
    let (p, s) = (params.to_str().unwrap(), short.to_str().unwrap());
    let started = std::time::Instant::now();
    for dt in ["1e-9", "5e-324"] {
        fails_with(
            &["run", "--params", p, "--input", s, "--dt", dt],
            "more than the limit of 100000000; use a larger --dt or raise --max-steps",
        );
    }
    fails_with(&["run", "--params", p, "--input", long.to_str().unwrap()], "raise --max-steps");
    fails_with(&["run", "--params", p, "--input", forever.to_str().unwrap(), "--every", "1"], "raise --max-steps");
    fails_with(&["run", "--params", p, "--input", s, "--every", "1e-9", "--dt", "10"], "use a larger --every or raise --max-rows");
    assert!(started.elapsed().as_secs() < 5, "refused before running: {:?}", started.elapsed());
    // Raising the limit lets a run through.
    let out = camsim(&["run", "--params", p, "--input", s, "--dt", "1e-5", "--every", "0.5", "--max-steps", "200000"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    fails_with(&["run", "--params", p, "--input", s, "--max-steps", "0"], "--max-steps must be a number of at least 1");
}

#[test]
fn errors_are_one_line_with_user_text_escaped_and_short() {
    let params = temp("esc.json", r#"{"version": 1}"#);
    let p = params.to_str().unwrap();
    let one_line = |args: &[&str]| {
        let out = camsim(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.len() < 400, "{args:?}: {} bytes", err.len());
        assert!(!err.contains("usage:\n") && !err.contains("camsim presets\n"), "no usage text: {err}");
        err
    };
    one_line(&["frobnicate"]);
    one_line(&["run", "--params", p, "--bogus"]);
    let e = one_line(&["run", "--params", p, "--input", "x.csv", "--dt", "0.1\n\nrm -rf"]);
    assert!(e.contains("`0.1\\n\\nrm -rf`"), "{e}");
    let key = temp("key.json", "{\"version\": 1, \"ma\\nss\": 1}");
    let input = temp("ok.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
    let e = one_line(&["run", "--params", key.to_str().unwrap(), "--input", input.to_str().unwrap()]);
    assert!(e.contains("`ma\\nss`: unknown key"), "{e}");
    // Lone CR line ends are line ends; a huge garbage header is not echoed whole.
    let cr = temp("cr.csv", "t,fx,fy,fz,tx,ty,tz\r0,1,0,0,0,0,0\r1,0,0,0,0,0,0\r");
    let out = camsim(&["run", "--params", p, "--input", cr.to_str().unwrap(), "--every", "0.5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let garbage = temp("garbage.csv", &"x".repeat(10_000_000));
    let e = one_line(&["run", "--params", p, "--input", garbage.to_str().unwrap()]);
    assert!(e.contains("(10000000 characters)"), "{e}");
    // Forces beyond the documented range are refused with the line and the limit.
    let huge = temp("huge.csv", "t,fx,fy,fz,tx,ty,tz\n0,0,0,0,1e50,0,0\n1,0,0,0,0,0,0\n");
    let e = one_line(&["run", "--params", p, "--input", huge.to_str().unwrap()]);
    assert!(e.contains("line 2: `tx` must be within ±1000000 N·m"), "{e}");
    // --help still prints the whole usage, on stdout.
    let help = camsim(&["--help"]);
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("--max-steps"));
}

#[test]
fn extreme_start_states_are_refused_or_normalised() {
    let params = temp("start.json", r#"{"version": 1}"#);
    let input = temp("start.csv", "t,fx,fy,fz,tx,ty,tz\n0,1,0,0,0,0.01,0\n1,0,0,0,0,0,0\n");
    let (p, i) = (params.to_str().unwrap(), input.to_str().unwrap());
    // Quaternion components of 1e154 (their squares overflow) normalise to the same rotation.
    let big = camsim(&["run", "--params", p, "--input", i, "--start", "0,0,0,1e154,0,1e154,0"]);
    let small = camsim(&["run", "--params", p, "--input", i, "--start", "0,0,0,1,0,1,0"]);
    assert!(big.status.success(), "{}", String::from_utf8_lossy(&big.stderr));
    assert_eq!(rows(&big), rows(&small));
    assert!(rows(&big).iter().flatten().all(|x| x.is_finite()));
    fails_with(&["run", "--params", p, "--input", i, "--start", "1.7e308,0,0,1,0,0,0"], "--start: a position component must be within");
    fails_with(&["run", "--params", p, "--input", i, "--start", "0,0,0,1,0,0,0,1e300,0,0,0,0,0"], "velocity or body rate");
}

mod start_property {
    use super::{camsim, temp};
    use proptest::prelude::*;

    fn number() -> impl Strategy<Value = String> {
        prop_oneof![
            any::<f64>().prop_map(|x| format!("{x:e}")),
            (-1e3..1e3f64).prop_map(|x| x.to_string()),
            Just("1e308".to_owned()),
            Just("-0".to_owned()),
            "[0-9a-z.e+-]{0,6}",
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        #[test]
        fn any_start_runs_finite_or_is_refused_in_one_line(parts in proptest::collection::vec(number(), 1..15)) {
            let params = temp("prop.json", r#"{"version": 1, "linear": {"viscous": [0, 0, 0]}}"#);
            let input = temp("prop.csv", "t,fx,fy,fz,tx,ty,tz\n0,1000000,0,0,0,1000000,0\n0.5,0,0,0,0,0,0\n");
            let start = parts.join(",");
            let out = camsim(&["run", "--params", params.to_str().unwrap(), "--input", input.to_str().unwrap(), "--every", "0.1", "--start", &start]);
            let err = String::from_utf8_lossy(&out.stderr).into_owned();
            if out.status.success() {
                let text = String::from_utf8(out.stdout).unwrap();
                for line in text.lines().skip(1) {
                    prop_assert!(line.split(',').all(|f| f.parse::<f64>().is_ok_and(f64::is_finite)), "{start}: {line}");
                }
            } else {
                prop_assert_eq!(out.status.code(), Some(2));
                prop_assert_eq!(err.lines().count(), 1, "{}", err);
                prop_assert!(err.len() < 400 && !err.contains("panicked"), "{}", err);
            }
        }
    }
}

mod takes {
    use super::{camsim, fails_with, rows, temp};
    use glam::DVec3;
    use physcam_dynamics::take::{Recorder, SceneRef, Take};
    use physcam_dynamics::{CameraState, Drive, EmptyScene, FixedStepper, presets};
    use physcam_scene::DEFAULT_SCENE_NAME;

    /// Two seconds flown live under a push and a twist, recorded as the viewer records, on the
    /// scene named `scene` (it stays well above its ground: the floor never acts).
    fn take(field: bool, scene: &str) -> Take {
        let mut params = presets::velocity_control();
        params.field.enabled = field;
        let mut recorder = Recorder::new(&CameraState::at_rest(DVec3::new(1.0, 2.0, 3.0), glam::DQuat::IDENTITY), &params);
        let mut live = FixedStepper::new(*recorder.start(), 1.0 / 120.0);
        for i in 0..120 {
            let d = Drive::new(DVec3::new(0.0, 0.0, if i < 60 { -2.0 } else { 0.0 }), DVec3::new(0.0, 0.02, 0.0));
            live.advance(&params, &d, 1.0 / 60.0, &EmptyScene, |h, _| recorder.step(h, &d));
        }
        recorder.finish("t".into(), Default::default(), SceneRef { name: scene.into(), url: None, scale: 2.5 }, &EmptyScene)
    }

    #[test]
    fn verify_accepts_a_take_to_the_bit_and_finds_the_first_changed_sample() {
        let t = take(false, DEFAULT_SCENE_NAME);
        let good = temp("take.json", &t.to_json());
        let out = camsim(&["verify", good.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(String::from_utf8_lossy(&out.stdout).starts_with("ok: 61 samples"));
        let mut bad = t.clone();
        bad.path[10].orientation.y += 1e-15;
        let bad = temp("take-changed.json", &bad.to_json());
        let out = camsim(&["verify", bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("sample 10 (t = 0.3333") && err.contains("qy"), "{err}");
        assert_eq!(err.trim().lines().count(), 1);
    }

    #[test]
    fn replay_prints_the_takes_samples_in_world_metres() {
        let t = take(false, DEFAULT_SCENE_NAME);
        let path = temp("take-replay.json", &t.to_json());
        let out = camsim(&["replay", path.to_str().unwrap()]);
        assert!(out.status.success());
        let r = rows(&out);
        assert_eq!(r.len(), t.path.len());
        for (row, s) in r.iter().zip(&t.path) {
            assert_eq!(row[..8].iter().map(|x| x.to_bits()).collect::<Vec<_>>(), s.values().map(f64::to_bits).to_vec(), "t={}", s.t);
        }
        let out = camsim(&["replay", path.to_str().unwrap(), "--every", "0.5"]);
        let r = rows(&out);
        assert_eq!(r.iter().map(|x| (x[0] * 2.0).round() / 2.0).collect::<Vec<_>>(), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    }

    #[test]
    fn a_viscosity_field_take_verifies_against_its_scene() {
        // Recorded as the viewer does: the scene's distances seen in rig units (÷ the scale).
        let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/assets/default.glb")).unwrap();
        let scene = physcam_scene::load(&bytes).unwrap();
        let mut params = presets::velocity_control();
        params.field.enabled = true;
        let scale = 2.5;
        let field = physcam_dynamics::ScaledField { scene: &scene, scale };
        let mut recorder = Recorder::new(&CameraState::at_rest(DVec3::new(0.0, 1.0, 4.0), glam::DQuat::IDENTITY), &params);
        let mut live = FixedStepper::new(*recorder.start(), 1.0 / 120.0);
        for _ in 0..90 {
            let d = Drive::new(DVec3::new(0.0, 0.0, -3.0), DVec3::ZERO);
            live.advance(&params, &d, 1.0 / 60.0, &field, |h, _| recorder.step(h, &d));
        }
        let t = recorder.finish("field".into(), Default::default(), SceneRef { name: "default".into(), url: None, scale }, &field);
        assert_ne!(t.recompute(&EmptyScene), t.path, "the field changed the path");
        let path = temp("take-field-scene.json", &t.to_json());
        let glb = concat!(env!("CARGO_MANIFEST_DIR"), "/../../web/assets/default.glb");
        let out = camsim(&["verify", path.to_str().unwrap(), "--scene", glb]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    }

    #[test]
    fn bad_takes_exit_2_with_one_line() {
        let t = take(false, DEFAULT_SCENE_NAME);
        fails_with(&["verify"], "verify needs a take file");
        fails_with(&["verify", "/no/such/take.json"], "cannot read");
        let broken = temp("take-broken.json", &t.to_json()[..500]);
        fails_with(&["verify", broken.to_str().unwrap()], "This is not a take: it is not valid JSON");
        let newer = temp("take-newer.json", &t.to_json().replacen("\"take\":1", "\"take\":7", 1));
        fails_with(&["replay", newer.to_str().unwrap()], "`take` is version 7, newer than this physcam reads");
        for args in [["verify", broken.to_str().unwrap()], ["replay", newer.to_str().unwrap()]] {
            assert_eq!(camsim(&args).status.code(), Some(2));
        }
        let field = temp("take-field.json", &take(true, "gallery").to_json());
        fails_with(&["verify", field.to_str().unwrap()], "pass it with --scene FILE.glb");
        // The ground holds by default, so a take on a scene camsim does not have needs it too.
        let floor = temp("take-floor.json", &take(false, "gallery").to_json());
        fails_with(&["verify", floor.to_str().unwrap()], "the take uses the floor, which stands on the ground of its scene");
        fails_with(&["replay", field.to_str().unwrap(), "--scene", "/no/scene.glb"], "cannot read");
    }
}
