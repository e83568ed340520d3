//! The classroom: views side by side under one input, their layout, comparison links, viewpoints,
//! trails, lessons (the document, the built-in lesson, stepping), and the floor in the session.
#![allow(missing_docs, clippy::unwrap_used)]

use std::sync::Arc;

use physcam_core::lesson::{Lesson, Script, builtin};
use physcam_core::storage::MemoryStorage;
use physcam_core::{Overview, Session, Shared, grid};
use physcam_dynamics::{Params, presets};
use physcam_input::keyboard::Key;

fn session() -> Session {
    Session::new(Box::new(MemoryStorage::default()))
}

/// The session showing the default scene (its viewpoints and ground).
fn with_scene() -> Session {
    let mut s = session();
    let scene = physcam_scene::load(include_bytes!("../../../web/assets/default.glb")).unwrap();
    s.show_scene(Arc::new(scene), "default scene".into(), None);
    s
}

fn frames(s: &mut Session, n: usize) {
    for _ in 0..n {
        s.advance(&[], true, 1.0 / 60.0);
    }
}

#[test]
fn panes_tile_the_window_without_overlap() {
    // Two side by side, three in a row, four 2 × 2 in a 16:9 window; five (four and the overview)
    // as three over two.
    let rows = |n: usize| {
        let mut ys: Vec<u32> = grid(n, 16.0 / 9.0).iter().map(|p| (p.y * 1000.0) as u32).collect();
        ys.dedup();
        ys.len()
    };
    assert_eq!([rows(1), rows(2), rows(3), rows(4), rows(5)], [1, 1, 1, 2, 2]);
    // In a tall window two views stack.
    assert_eq!(grid(2, 0.6)[1].y, 0.5);
    for n in 1..=5 {
        for aspect in [0.5, 1.0, 16.0 / 9.0, 3.0] {
            let panes = grid(n, aspect);
            assert_eq!(panes.len(), n);
            let area: f32 = panes.iter().map(|p| p.w * p.h).sum();
            assert!((area - 1.0).abs() < 1e-5, "n {n}: covers {area}");
            for (i, a) in panes.iter().enumerate() {
                assert!(a.x >= 0.0 && a.y >= 0.0 && a.x + a.w <= 1.0 + 1e-6 && a.y + a.h <= 1.0 + 1e-6);
                for b in &panes[i + 1..] {
                    let overlap = (a.x + a.w).min(b.x + b.w) - a.x.max(b.x);
                    let overlap_y = (a.y + a.h).min(b.y + b.h) - a.y.max(b.y);
                    assert!(overlap <= 1e-6 || overlap_y <= 1e-6, "n {n}: panes overlap");
                }
            }
        }
    }
}

/// Acceleration control (no friction) keeps the speed a push gave it; velocity control
/// (`k_vd = 4`, `m = 1`: τ = 0.25 s) has lost all but e^(−8) of it 2 s after the push. Same keys,
/// same frames.
#[test]
fn two_cameras_under_one_keyboard_one_drifts_one_stops() {
    let mut s = with_scene();
    let views = vec![("accel".to_owned(), presets::acceleration_control()), ("velocity".to_owned(), presets::velocity_control())];
    s.compare(views).unwrap();
    assert_eq!(s.cameras.all().len(), 2);
    let start: Vec<_> = s.cameras.all().iter().map(|c| c.rig.state_world().position).collect();
    assert_eq!(start[0], start[1], "both start from one place");
    s.live.keyboard.set(Key::Forward, true);
    frames(&mut s, 60);
    s.live.keyboard.set(Key::Forward, false);
    frames(&mut s, 120);
    let speeds: Vec<f64> = s.cameras.all().iter().map(|c| c.rig.state_world().speed()).collect();
    assert!(speeds[0] > 1.0, "acceleration control drifts on: {speeds:?}");
    assert!(speeds[1] < speeds[0] * 1e-3, "velocity control stopped: {speeds:?}");
    // Their trails diverge.
    assert!(s.cameras.all().iter().all(|c| c.trail.len() > 10));
}

#[test]
fn a_comparison_link_round_trips_and_old_links_still_open() {
    let mut s = with_scene();
    s.compare(vec![("a".into(), presets::rail()), ("b".into(), presets::hand_held()), ("c".into(), presets::tripod())]).unwrap();
    s.viewpoints.overview = Overview::TopDown;
    s.go_to_viewpoint("colonnade").unwrap();
    let fragment = s.shared().to_fragment();
    let mut t = session();
    t.restore(&fragment, None);
    let names: Vec<_> = t.cameras.all().iter().map(|c| (c.name.clone(), c.preset)).collect();
    assert_eq!(
        names,
        [("a".to_owned(), Some("rail")), ("b".to_owned(), Some("hand-held")), ("c".to_owned(), Some("tripod"))],
        "exact presets arrive labelled"
    );
    assert_eq!(t.viewpoints.overview, Overview::TopDown);
    assert_eq!(t.shared(), s.shared());
    // The viewpoint applies when the scene arrives.
    let scene = physcam_scene::load(include_bytes!("../../../web/assets/default.glb")).unwrap();
    t.show_scene(Arc::new(scene), "default scene".into(), None);
    let p = t.cameras.selected().rig.state_world().position;
    assert!((p - glam::DVec3::new(15.0, 1.6, 15.0)).length() < 1e-6, "{p}");
    // A one-camera link is still version 1, and a version-1 link still opens.
    let one = Shared { params: presets::rail(), ..Shared::default() };
    assert!(one.to_value()["v"] == 1);
    let mut u = session();
    u.restore(&one.to_fragment(), None);
    assert_eq!(u.cameras.selected().preset, Some("rail"));
    // A damaged comparison says what is wrong.
    let bad = |json: &str| {
        let f = format!("p={}", base64::Engine::encode(&base64::engine::general_purpose::URL_SAFE_NO_PAD, json));
        Shared::from_fragment(&f).unwrap_err().to_string()
    };
    assert!(bad(r#"{"v": 2, "views": []}"#).contains("a comparison has 1 to 4"));
    assert!(
        bad(r#"{"v": 2, "views": [{"name": "a", "params": {"version": 1, "mass": 0}}]}"#).contains("view 1's parameters are invalid: mass")
    );
    assert!(bad(r#"{"v": 2, "views": [{"name": "a"}], "selected": 3}"#).contains("`selected` must be a view's index"));
    assert!(bad(r#"{"v": 2, "views": [{"name": "a"}], "overview": "sideways"}"#).contains("overview"));
}

#[test]
fn the_default_scene_starts_at_eye_height_and_viewpoints_are_kept() {
    let mut s = with_scene();
    let p = s.cameras.selected().rig.state_world().position;
    assert!((p.y - 1.6).abs() < 1e-6 && (p.z - 13.0).abs() < 1e-6, "starts at the gallery doorway at eye height: {p}");
    let names: Vec<_> = s.viewpoints.all().iter().map(|v| v.name.clone()).collect();
    assert!(names.contains(&"colonnade".to_owned()));
    // Save, jump elsewhere, jump back.
    s.live.keyboard.set(Key::Right, true);
    frames(&mut s, 30);
    s.live.keyboard.set(Key::Right, false);
    frames(&mut s, 60);
    let here = s.cameras.selected().rig.state_world().position;
    s.save_viewpoint("my spot").unwrap();
    s.go_to_viewpoint("colonnade").unwrap();
    assert!((s.cameras.selected().rig.state_world().position - here).length() > 1.0);
    s.go_to_viewpoint("my spot").unwrap();
    assert!((s.cameras.selected().rig.state_world().position - here).length() < 1e-9);
    assert!(s.save_viewpoint("colonnade").unwrap_err().contains("the scene's own"));
    assert!(s.go_to_viewpoint("nowhere").unwrap_err().starts_with("there is no viewpoint “nowhere”"));
    assert!(s.save_viewpoint("  ").is_err());
}

/// Walkthrough's floor: pitched down 60° and pushed forward, the camera glides along the ground
/// with its centre half the box's height (0.1 rig m) above it, never below.
#[test]
fn the_walkthrough_camera_stays_above_the_floor() {
    let mut s = with_scene();
    // Free the vertical rail (walkthrough locks it) to let it try to go down; the floor stays on.
    let mut p = presets::walkthrough();
    p.locks.linear = [false; 3];
    p.locks.horizon = false;
    p.linear.viscous = glam::DVec3::splat(0.5);
    s.cameras.set_params(p);
    let c = s.cameras.selected().rig.clone();
    let lowest = 0.1 * c.scale();
    s.live.keyboard.set(Key::Down, true);
    s.live.keyboard.set(Key::Forward, true);
    for _ in 0..600 {
        s.advance(&[], true, 1.0 / 60.0);
        let y = s.cameras.selected().rig.state_world().position.y;
        assert!(y >= lowest - 1e-6, "below the floor: {y} < {lowest}");
    }
    assert!((s.cameras.selected().rig.state_world().position.y - lowest).abs() < 1e-6, "it reached the floor and stays on it");
    // With the floor off (`"floor": false`, the paper's dynamics), the same keys take it under
    // the ground.
    let mut t = with_scene();
    t.cameras.set_params(Params { floor: false, ..presets::acceleration_control() });
    t.live.keyboard.set(Key::Down, true);
    frames(&mut t, 300);
    assert!(t.cameras.selected().rig.state_world().position.y < 0.0);
}

/// The ground holds by default (#28): every preset, from every viewpoint of the default scene,
/// held forward and pitched down (W and the down arrow, then W and F) for 5 s, never has its
/// centre below the ground plus half the box's height — the comparison's acceleration-control
/// camera included, which used to dive to y = −6 from the doorway.
#[test]
fn no_preset_under_the_keys_goes_below_the_ground() {
    let viewpoints: Vec<String> = with_scene().viewpoints.all().iter().map(|v| v.name.clone()).collect();
    assert!(viewpoints.len() >= 3);
    for preset in presets::PRESETS {
        for viewpoint in &viewpoints {
            for second in [Key::PitchDown, Key::Down] {
                let mut s = with_scene();
                s.cameras.set_params((preset.build)());
                s.go_to_viewpoint(viewpoint).unwrap();
                let lowest = s.cameras.selected().rig.params.size.y * 0.5 * s.cameras.selected().rig.scale();
                s.live.keyboard.set(Key::Forward, true);
                s.live.keyboard.set(second, true);
                for k in 0..300 {
                    s.advance(&[], true, 1.0 / 60.0);
                    let y = s.cameras.selected().rig.state_world().position.y;
                    assert!(y >= lowest - 1e-6, "{} from {viewpoint} with {second:?}, frame {k}: y {y} below {lowest}", preset.name);
                }
            }
        }
    }
}

#[test]
fn lesson_documents_round_trip_and_bad_ones_change_nothing() {
    let lesson = builtin();
    assert!(lesson.steps.len() >= 8);
    let text = lesson.to_json();
    assert_eq!(Lesson::from_json(&text).unwrap(), lesson);
    let mut s = with_scene();
    let before = s.shared();
    let err = |json: &str| {
        let mut s = with_scene();
        let e = s.open_lesson(json).unwrap_err();
        assert!(s.classroom.lesson().is_none());
        e
    };
    assert!(err("{").starts_with("This lesson cannot be opened: not a JSON document"));
    assert!(err(r#"{"lesson": 2, "steps": []}"#).contains("made by a newer physcam"));
    assert!(err(r#"{"lesson": 1, "steps": []}"#).contains("at least one step"));
    assert!(err(r#"{"lesson": 1, "steps": [{"text": "x"}]}"#).contains("steps[0]: `title` is missing"));
    assert!(
        err(r#"{"lesson": 1, "steps": [{"title": "a", "views": [{"name": "x", "preset": "zoom"}]}]}"#)
            .contains("steps[0].views[0].preset: there is no preset “zoom”")
    );
    assert!(err(r#"{"lesson": 1, "steps": [{"title": "a", "input": [{"for": -1}]}]}"#).contains("steps[0].input[0].for"));
    assert!(err(r#"{"lesson": 1, "steps": [{"title": "a", "highlight": ["mass", "speed"]}]}"#).contains("“speed” is not a parameter key"));
    assert!(err(r#"{"lesson": 1, "steps": [{"title": "a", "colour": 1}]}"#).contains("unknown key `colour`"));
    assert!(s.open_lesson("[]").is_err());
    assert_eq!(s.shared(), before, "nothing changed");
}

/// Every step of the built-in lesson applies what it says: its views with their presets, its
/// overview and viewpoint, its highlights and an input that plays by itself (no device): each
/// camera moves from where the step put it.
#[test]
fn the_builtin_lesson_steps_through_with_no_input_device() {
    let mut s = with_scene();
    s.start_lesson(builtin());
    let lesson = builtin();
    for (i, step) in lesson.steps.iter().enumerate() {
        s.lesson_step(i).unwrap();
        let page = s.page_lesson().unwrap();
        assert_eq!(page.step, i);
        assert_eq!(page.step_title, step.title);
        let names: Vec<_> = s.cameras.all().iter().map(|c| c.name.clone()).collect();
        let want: Vec<_> = step.views.iter().map(|w| w.name.clone()).collect();
        assert_eq!(names, want, "step {i}");
        for (c, w) in s.cameras.all().iter().zip(&step.views) {
            assert_eq!(c.rig.params, w.params, "step {i} {}", w.name);
            assert_eq!(c.preset.map(str::to_owned), w.preset, "step {i} {}", w.name);
        }
        assert_eq!(s.viewpoints.overview, step.overview);
        assert_eq!(s.classroom.highlight, step.highlight);
        assert_eq!(s.viewpoints.current().map(|v| v.name.clone()), step.viewpoint, "step {i}");
        let start: Vec<_> = s.cameras.all().iter().map(|c| c.rig.state_world()).collect();
        frames(&mut s, 90);
        let (t, duration) = s.classroom.script_time().unwrap();
        assert!(t > 1.0 && duration > t, "step {i}: the input plays ({t} of {duration} s)");
        let moved = s.cameras.all().iter().zip(&start).any(|(c, a)| {
            let b = c.rig.state_world();
            (b.position - a.position).length() > 1e-3 || b.orientation.angle_between(a.orientation) > 1e-3
        });
        assert!(moved, "step {i} ({}): no camera moved under its input", step.title);
    }
    // PageDown at the end and PageUp at the start stay put; in between they move one step.
    s.next_step();
    assert_eq!(s.classroom.lesson().unwrap().1, lesson.steps.len() - 1);
    s.previous_step();
    assert_eq!(s.classroom.lesson().unwrap().1, lesson.steps.len() - 2);
    s.lesson_step(0).unwrap();
    s.previous_step();
    assert_eq!(s.classroom.lesson().unwrap().1, 0);
    assert!(s.lesson_step(99).is_err());
}

/// The script loops, and at each start every camera is back where the step started it.
#[test]
fn a_scripted_input_starts_over_from_the_same_place() {
    let mut s = with_scene();
    let lesson = Lesson::from_json(
        r#"{"lesson": 1, "steps": [{"title": "push", "views": [{"name": "v", "preset": "velocity-control"}],
            "input": [{"for": 0.5, "force": [0, 0, -2]}, {"for": 0.5}]}]}"#,
    )
    .unwrap();
    s.start_lesson(lesson);
    let start = s.cameras.selected().rig.state_world().position;
    frames(&mut s, 59);
    assert!((s.cameras.selected().rig.state_world().position - start).length() > 0.01);
    frames(&mut s, 2);
    let (t, _) = s.classroom.script_time().unwrap();
    assert!(t < 0.1, "started over: {t}");
    // The step after the restart is the first frame of the script again.
    assert!((s.cameras.selected().rig.state_world().position - start).length() < 0.05);
    // Script from a take: each drive held as long as the take held it.
    let mut r = with_scene();
    r.start_recording().unwrap();
    r.live.keyboard.set(Key::Forward, true);
    frames(&mut r, 30);
    r.live.keyboard.set(Key::Forward, false);
    frames(&mut r, 30);
    let take = r.stop_recording().unwrap();
    let script = Script::from_take(&take);
    assert!((script.duration() - take.duration()).abs() < 1e-9);
    assert!(script.drive_at(0.25).wrench.force.z < 0.0);
    assert_eq!(script.drive_at(0.9).wrench.force.z, 0.0);
}

/// A stalled frame (5 s, a busy machine or a hidden tab) steps the cameras `MAX_FRAME` of it; the
/// script goes as far, so it neither skips its push nor starts over while the cameras stood:
/// after the stall both are where one frame of exactly `MAX_FRAME` puts them.
#[test]
fn a_stalled_frame_plays_the_script_as_far_as_the_cameras_go() {
    let lesson = || {
        Lesson::from_json(
            r#"{"lesson": 1, "steps": [{"title": "push", "views": [{"name": "v", "preset": "acceleration-control"}],
                "input": [{"for": 0.5, "force": [0, 0, -2]}, {"for": 0.5}]}]}"#,
        )
        .unwrap()
    };
    let (mut stalled, mut exact) = (with_scene(), with_scene());
    stalled.start_lesson(lesson());
    exact.start_lesson(lesson());
    stalled.advance(&[], true, 5.0);
    exact.advance(&[], true, physcam_dynamics::MAX_FRAME);
    let (t, duration) = stalled.classroom.script_time().unwrap();
    assert_eq!(t, physcam_dynamics::MAX_FRAME, "the script went as far as the cameras ({t} of {duration} s)");
    assert_eq!(stalled.cameras.selected().rig.state_world(), exact.cameras.selected().rig.state_world());
    // And the push went on: a second stall is still inside it (0.5 s), and the camera speeds up.
    let v1 = stalled.cameras.selected().rig.state_world().speed();
    stalled.advance(&[], true, 5.0);
    assert!(stalled.cameras.selected().rig.state_world().speed() > 1.5 * v1, "the push went on");
}

#[test]
fn the_current_setup_becomes_a_lesson_step() {
    let mut s = with_scene();
    s.compare(vec![("one".into(), presets::dolly()), ("two".into(), Params { mass: 3.0, ..presets::velocity_control() })]).unwrap();
    s.viewpoints.overview = Overview::Chase;
    s.go_to_viewpoint("inside the gallery").unwrap();
    s.add_step("My comparison", "Look at this.");
    let doc = s.classroom.authoring().to_json();
    let back = Lesson::from_json(&doc).unwrap();
    assert_eq!(back.steps.len(), 1);
    let step = &back.steps[0];
    assert_eq!(step.views[0].preset.as_deref(), Some("dolly"));
    assert_eq!(step.views[1].params.mass, 3.0);
    assert_eq!(step.overview, Overview::Chase);
    assert_eq!(step.viewpoint.as_deref(), Some("inside the gallery"));
    // Opening it shows it again.
    let mut t = with_scene();
    t.open_lesson(&doc).unwrap();
    assert_eq!(t.cameras.all()[1].rig.params.mass, 3.0);
}

/// Reset camera keeps the plots (they run on the session's clock) and a preset change is marked.
#[test]
fn plots_survive_a_reset_and_mark_parameter_changes() {
    let mut s = with_scene();
    frames(&mut s, 30);
    s.cameras.apply_preset(0);
    frames(&mut s, 30);
    let before = s.cameras.selected().history.len();
    s.cameras.reset_selected();
    frames(&mut s, 30);
    assert!(s.cameras.selected().history.len() > before, "the history goes on");
    let marks: Vec<_> = s.cameras.selected().history.markers().map(|(_, l)| l.clone()).collect();
    assert_eq!(marks, ["acceleration-control"]);
}

/// A take's input drives every camera, each under its own parameters: the velocity-control camera
/// that recorded it and an acceleration-control one move differently under the same drives.
#[test]
fn a_take_drives_every_view() {
    let mut s = with_scene();
    s.start_recording().unwrap();
    s.live.keyboard.set(Key::Forward, true);
    frames(&mut s, 40);
    s.live.keyboard.set(Key::Forward, false);
    frames(&mut s, 20);
    s.stop_recording().unwrap();
    s.compare(vec![("v".into(), presets::velocity_control()), ("a".into(), presets::acceleration_control())]).unwrap();
    let start = s.cameras.all()[0].rig.state_world().position;
    s.drive_all_with_take().unwrap();
    frames(&mut s, 55);
    let d: Vec<f64> = s.cameras.all().iter().map(|c| (c.rig.state_world().position - start).length()).collect();
    assert!(d[0] > 0.1 && d[1] > 2.0 * d[0], "both moved, acceleration control further: {d:?}");
    assert!(s.classroom.script_time().is_some());
}

#[test]
fn closing_a_lesson_puts_back_the_setup_from_before_it() {
    let mut s = with_scene();
    s.cameras.set_params(Params { mass: 3.0, ..presets::velocity_control() });
    let second = s.cameras.add(presets::tripod()).unwrap();
    s.cameras.rename(second, "on the tripod").unwrap();
    s.viewpoints.overview = Overview::Chase;
    s.live.keyboard.set(Key::Forward, true);
    frames(&mut s, 30);
    s.live.keyboard.set(Key::Forward, false);
    frames(&mut s, 120); // at rest again (velocity control stops; the tripod never moved)
    let before: Vec<_> = s.cameras.all().iter().map(|c| (c.name.clone(), c.rig.params.clone(), c.rig.state_world().position)).collect();
    let selected = s.cameras.selected_index();

    s.start_lesson(builtin());
    s.lesson_step(2).unwrap();
    frames(&mut s, 20);
    assert_ne!(s.cameras.all()[0].name, before[0].0, "the lesson set up its own views");
    // A second lesson over the first keeps the setup from before the first.
    s.start_lesson(builtin());
    s.close_lesson();

    assert!(s.classroom.lesson().is_none());
    let after: Vec<_> = s.cameras.all().iter().map(|c| (c.name.clone(), c.rig.params.clone(), c.rig.state_world().position)).collect();
    assert_eq!(after.len(), 2);
    for (a, b) in after.iter().zip(&before) {
        assert_eq!(a.0, b.0, "names");
        assert_eq!(a.1, b.1, "parameters");
        assert!((a.2 - b.2).length() < 1e-9, "{}: at {:?}, was {:?}", a.0, a.2, b.2);
    }
    assert_eq!(s.cameras.selected_index(), selected);
    assert_eq!(s.viewpoints.overview, Overview::Chase);
    assert!(s.classroom.script_time().is_none(), "the lesson's input stopped");
    // Closing with no lesson open changes nothing.
    s.close_lesson();
    assert_eq!(s.cameras.all().len(), 2);
}

#[test]
fn reset_all_puts_every_camera_where_the_scene_started_it() {
    let mut s = with_scene();
    s.compare(vec![("a".into(), presets::velocity_control()), ("b".into(), presets::acceleration_control())]).unwrap();
    // Where the scene starts a camera: one put back by itself.
    let home = {
        let mut t = with_scene();
        t.cameras.reset_selected();
        t.cameras.selected().rig.state_world().position
    };
    s.live.keyboard.set(Key::Forward, true);
    s.live.keyboard.set(Key::YawLeft, true);
    frames(&mut s, 40);
    assert!(s.cameras.all().iter().all(|c| (c.rig.state_world().position - home).length() > 0.1), "both moved");
    s.apply(physcam_core::Command::ResetCameras);
    for c in s.cameras.all() {
        let w = c.rig.state_world();
        assert!((w.position - home).length() < 1e-9, "{} at {:?}, home {home:?}", c.name, w.position);
        assert_eq!(w.speed(), 0.0, "{} at rest", c.name);
        assert_eq!(c.trail.len(), 0);
    }
}
