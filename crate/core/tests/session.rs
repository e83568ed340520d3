//! The session: cameras added and removed, live input routed to one or all, saved sets, messages,
//! restoring from links and storage, devices, recording.
#![allow(missing_docs, clippy::unwrap_used)]

use std::rc::Rc;

use glam::DVec3;
use physcam_core::live::PadInput;
use physcam_core::storage::{MemoryStorage, Storage, keys};
use physcam_core::{CameraId, Level, MAX_CAMERAS, Routing, Session, Shared};
use physcam_dynamics::{PRESETS, Params, presets};
use physcam_input::Gains;
use physcam_input::keyboard::Key;

/// A store the test keeps a handle on, to look at what the session wrote.
#[derive(Clone, Default)]
struct Shared_(Rc<MemoryStorage>);

impl Storage for Shared_ {
    fn get(&self, key: &str) -> Option<String> {
        self.0.get(key)
    }
    fn set(&self, key: &str, value: &str) {
        self.0.set(key, value);
    }
}

fn session() -> (Session, Shared_) {
    let store = Shared_::default();
    (Session::new(Box::new(store.clone())), store)
}

/// A 3Dconnexion interface with no descriptor figures.
fn hid(id: u32, product: u16, name: &str, collections: Vec<physcam_input::spacemouse::Collection>) -> physcam_core::live::HidInterface {
    physcam_core::live::HidInterface { id, vendor: 0x256f, product, name: name.into(), bits: 0, full_scale: 0, collections }
}

/// Holds W for `frames` frames of 1/60 s.
fn push_forward(s: &mut Session, frames: usize) {
    s.live.keyboard.set(Key::Forward, true);
    for _ in 0..frames {
        s.advance(&[], true, 1.0 / 60.0);
    }
    s.live.keyboard.set(Key::Forward, false);
}

#[test]
fn cameras_are_added_selected_renamed_and_removed() {
    let (mut s, _) = session();
    assert_eq!(s.cameras.all().len(), 1);
    let first = s.cameras.selected().id;
    let b = s.cameras.add(presets::acceleration_control()).unwrap();
    assert_eq!(s.cameras.selected().id, b, "a new camera is selected");
    assert_eq!(s.cameras.selected().preset, Some("acceleration-control"), "labelled with its preset");
    assert_ne!(b, first);
    for _ in 2..MAX_CAMERAS {
        s.cameras.add(Params::default()).unwrap();
    }
    let err = s.cameras.add(Params::default()).unwrap_err();
    assert!(err.contains("at most 4 cameras"), "{err}");
    assert_eq!(s.cameras.all().len(), MAX_CAMERAS);

    s.cameras.rename(b, "  drifting  ").unwrap();
    assert_eq!(s.cameras.get(b).unwrap().name, "drifting");
    assert!(s.cameras.rename(b, "   ").unwrap_err().contains("blank"));
    assert!(s.cameras.rename(CameraId(99), "x").is_err());

    assert!(s.cameras.select(first));
    assert!(!s.cameras.select(CameraId(99)), "selecting a missing camera changes nothing");
    assert_eq!(s.cameras.selected().id, first);
    s.remove_camera(first).unwrap();
    assert_ne!(s.cameras.selected().id, first, "the selection moves off a removed camera");
    assert!(s.cameras.get(first).is_none());
    while s.cameras.all().len() > 1 {
        let id = s.cameras.all()[0].id;
        s.remove_camera(id).unwrap();
    }
    let last = s.cameras.all()[0].id;
    assert!(s.remove_camera(last).unwrap_err().contains("last camera"));
    assert!(s.remove_camera(CameraId(99)).is_err());
}

#[test]
fn live_input_drives_the_routed_cameras_only() {
    let (mut s, _) = session();
    let a = s.cameras.selected().id;
    let b = s.cameras.add(presets::velocity_control()).unwrap();
    let start = |s: &Session, id| s.cameras.get(id).unwrap().rig.state().position;
    let (a0, b0) = (start(&s, a), start(&s, b));

    s.cameras.route(Routing::Only(a));
    push_forward(&mut s, 30);
    assert!((start(&s, a) - a0).length() > 1e-3, "the routed camera moved");
    assert_eq!(start(&s, b), b0, "the other camera received no force");

    s.cameras.route(Routing::All);
    let (a1, b1) = (start(&s, a), start(&s, b));
    push_forward(&mut s, 30);
    assert!((start(&s, a) - a1).length() > 1e-3);
    assert!((start(&s, b) - b1).length() > 1e-3, "routed to all, both move");
    assert!(s.cameras.all().iter().all(|c| c.live));
    // Every camera keeps its own history of what drove it.
    assert!(s.cameras.get(b).unwrap().history.iter().any(|h| h.force[2] < 0.0));
}

#[test]
fn two_metaphors_under_one_input_diverge() {
    // Acceleration control keeps the speed a push gave it; velocity control (time constant
    // m/k = 0.25 s) has lost all but e^-8 of it two seconds after release.
    let (mut s, _) = session();
    let accel = s.cameras.add(presets::acceleration_control()).unwrap();
    let velocity = s.cameras.all()[0].id;
    s.cameras.route(Routing::All);
    push_forward(&mut s, 30);
    for _ in 0..120 {
        s.advance(&[], true, 1.0 / 60.0);
    }
    let speed = |id| s.cameras.get(id).unwrap().rig.state().speed();
    assert!(speed(accel) > 1.0, "acceleration control drifts: {}", speed(accel));
    assert!(speed(velocity) < speed(accel) * 1e-3, "velocity control stopped: {}", speed(velocity));
}

#[test]
fn parameters_presets_and_blend_apply_to_the_selected_camera() {
    let (mut s, _) = session();
    let a = s.cameras.selected().id;
    let b = s.cameras.add(Params::default()).unwrap();
    s.cameras.apply_preset(PRESETS.iter().position(|p| p.name == "rail").unwrap());
    assert_eq!(s.cameras.get(b).unwrap().preset, Some("rail"));
    assert_eq!(s.cameras.get(a).unwrap().preset, Some("velocity-control"), "the other camera is untouched");
    assert!(s.cameras.edit_params(|p| {
        p.mass = 7.0;
        true
    }));
    assert_eq!(s.cameras.selected().preset, None, "edited: custom");
    s.cameras.set_params(presets::tripod());
    assert_eq!(s.cameras.selected().preset, Some("tripod"), "a document equal to a preset is labelled with it");
    s.next_preset();
    assert_eq!(s.cameras.selected().preset, Some("dolly"));
    s.cameras.blend = physcam_core::BlendState { active: false, a: 0, b: 1, s: 1.0 };
    s.cameras.apply_blend();
    assert!(s.cameras.blend.active);
    assert_eq!(*s.cameras.params(), presets::velocity_control(), "the blend's end is the preset itself");
    s.import_params("{\"version\": 1, \"mass\": -1}");
    assert_eq!(*s.cameras.params(), presets::velocity_control(), "a bad import changes nothing");
    let last = s.messages().all().last().unwrap();
    assert_eq!(last.level, Level::Error);
    assert!(last.text.starts_with("import refused: mass"), "{}", last.text);
}

#[test]
fn saved_sets_persist_and_refuse_bad_input() {
    let (mut s, store) = session();
    s.cameras.set_params(presets::hand_held());
    s.save_set(" bouncy ").unwrap();
    assert!(s.save_set("  ").unwrap_err().contains("needs a name"));
    assert_eq!(s.library.saved_set_names().collect::<Vec<_>>(), ["bouncy"]);
    assert!(store.get(keys::SETS).unwrap().contains("bouncy"));

    // A new session on the same storage finds the set; loading it sets the parameters.
    let mut again = Session::new(Box::new(store.clone()));
    again.restore("", None);
    again.load_set("bouncy").unwrap();
    assert_eq!(*again.cameras.params(), presets::hand_held());
    assert!(again.load_set("missing").unwrap_err().contains("no saved set"));

    // A stored set that no longer validates is refused with its name; the parameters stay.
    store.set(keys::SETS, r#"{"broken": {"version": 1, "mass": 0}}"#);
    let mut third = Session::new(Box::new(store.clone()));
    third.restore("", None);
    let before = third.cameras.params().clone();
    let e = third.load_set("broken").unwrap_err();
    assert!(e.starts_with("saved set “broken” is invalid: mass"), "{e}");
    assert_eq!(*third.cameras.params(), before);
    third.library.delete_set("broken");
    assert_eq!(third.library.saved_set_names().count(), 0);
    assert_eq!(store.get(keys::SETS).unwrap(), "{}");
}

#[test]
fn restore_prefers_the_link_then_the_autosave_and_fetches_one_scene() {
    let (mut s, store) = session();
    let link = Shared {
        params: presets::rail(),
        gains: Gains { key_force: 9.0, ..Gains::default() },
        scene: Some("/a.glb".into()),
        ..Shared::default()
    };
    assert_eq!(s.restore(&link.to_fragment(), None), Some("/a.glb".into()));
    assert_eq!(s.cameras.selected().preset, Some("rail"), "an exact preset arrives labelled, not custom");
    assert_eq!(s.live.gains.key_force, 9.0);
    // `?scene=` wins over the link's scene: one fetch.
    let (mut q, _) = session();
    assert_eq!(q.restore(&link.to_fragment(), Some("/b.glb")), Some("/b.glb".into()));

    // The autosave is written when something shared changes, and only then.
    assert!(s.changed_fragment().is_some());
    assert!(s.changed_fragment().is_none(), "nothing changed");
    let saved = store.get(keys::LAST).unwrap();
    s.cameras.set_params(presets::dolly());
    assert!(s.changed_fragment().is_some());
    assert_ne!(store.get(keys::LAST).unwrap(), saved);

    // No link: the autosave comes back.
    let mut next = Session::new(Box::new(store.clone()));
    next.restore("", None);
    assert_eq!(*next.cameras.params(), presets::dolly());

    // A damaged link: a message and the defaults.
    let (mut bad, _) = session();
    assert_eq!(bad.restore("#p=%%%", None), None);
    assert_eq!(*bad.cameras.params(), Params::default());
    let m = bad.messages().all().next().unwrap();
    assert_eq!(m.level, Level::Error);
    assert!(m.text.contains("damaged") && m.text.ends_with("Using the default parameters."), "{}", m.text);
}

#[test]
fn messages_are_kept_shown_for_a_while_and_counted() {
    let (mut s, _) = session();
    s.set_clock(100.0);
    s.post(Level::Info, "hello");
    s.post(Level::Error, "broken");
    assert_eq!(s.messages().posted(), 2);
    assert_eq!(s.messages().shown(101.0).count(), 2);
    assert_eq!(s.messages().shown(105.0).map(|m| m.text.as_str()).collect::<Vec<_>>(), ["broken"], "errors stay longer");
    assert_eq!(s.messages().shown(111.0).count(), 0);
    for i in 0..80 {
        s.post(Level::Info, format!("m{i}"));
    }
    assert_eq!(s.messages().all().count(), physcam_core::messages::Messages::KEPT);
    assert_eq!(s.messages().shown(100.0).count(), physcam_core::messages::Messages::SHOWN);
    let page = s.page_messages();
    assert_eq!(page.last().unwrap().text, "m79");
    assert_eq!(page.last().unwrap().level, "info");
}

#[test]
fn a_3d_mouse_pushes_until_it_is_unplugged_and_its_buttons_act() {
    let (mut s, store) = session();
    s.hid_connected(hid(7, 0xc635, "", vec![]));
    assert_eq!(s.live.devices.len(), 1);
    assert!(s.messages().all().last().unwrap().text.contains("SpaceMouse Compact"));
    // Report 1, six 16-bit little-endian axes: push forward (−y) at full scale.
    let mut data = vec![0u8; 12];
    data[2..4].copy_from_slice(&(-350i16).to_le_bytes());
    s.hid_report(7, 1, &data, 0.0);
    let d = s.advance(&[], true, 1.0 / 60.0);
    assert!(d.wrench.force.z < 0.0, "pushing forward: {:?}", d.wrench.force);
    let hidden = s.advance(&[], false, 1.0 / 60.0);
    assert_eq!(hidden.wrench.force, DVec3::ZERO, "ignored while the page is hidden");
    // Button 2 (next preset) pressed: report 3, bit 1.
    s.hid_report(7, 3, &[0b10, 0, 0, 0], 0.1);
    assert_eq!(s.cameras.selected().preset, Some("position-control"));
    s.hid_disconnected(7);
    assert!(s.live.devices.is_empty());
    assert_eq!(s.advance(&[], true, 1.0 / 60.0).wrench.force, DVec3::ZERO, "its force is gone at once");
    // Calibrations are saved per device.
    s.set_calibration("256f:c635".into(), physcam_input::spacemouse::Calibration { dominant: true, ..Default::default() });
    assert!(store.get(keys::DEVICES).unwrap().contains("256f:c635"));
    // A gamepad-API 3D mouse and a standard pad add up.
    let pads = [
        PadInput::SpaceMouse { name: "SpaceMouse (Vendor: 256f Product: c635)".into(), axes: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], buttons: 0 },
        PadInput::Standard(physcam_input::gamepad::PadReading { axes: vec![1.0, 0.0, 0.0, 0.0], buttons: vec![] }),
    ];
    let both = s.advance(&pads, true, 1.0 / 60.0);
    assert!(both.wrench.force.x > Gains::default().pad_force, "{:?}", both.wrench.force);
}

#[test]
fn the_page_state_is_the_selected_camera_in_world_metres() {
    let (mut s, _) = session();
    push_forward(&mut s, 20);
    let p = s.page_state();
    let world = s.cameras.selected().rig.state_world();
    assert_eq!(p.position, world.position.to_array());
    assert_eq!(p.camera, "camera 1");
    let json = serde_json::to_value(&p).unwrap();
    for key in ["t", "position", "orientation", "velocity", "angularVelocity", "staticMask", "brake", "scale", "devices"] {
        assert!(json.get(key).is_some(), "state() has `{key}`: {json}");
    }
}

#[test]
fn a_camera_that_stops_being_finite_is_put_back_home_with_a_message() {
    // Parameters can only arrive through the document (validated), but the state is guarded
    // anyway: a NaN mass set directly makes the step produce NaN, and the session resets it.
    let (mut s, _) = session();
    let home = s.cameras.selected().rig.state_world().position;
    s.cameras.selected_mut().rig.params.mass = f64::NAN;
    push_forward(&mut s, 3);
    assert!(s.cameras.selected().rig.state().is_finite());
    assert_eq!(s.cameras.selected().rig.state_world().position, home);
    let m = s.messages().all().last().unwrap();
    assert_eq!(m.level, Level::Error);
    assert!(m.text.starts_with("camera 1's state stopped being finite numbers"), "{}", m.text);
}

#[test]
fn extreme_gains_in_a_link_are_refused_and_the_summed_input_is_clamped() {
    let g = |json: &str| {
        let f = format!("p={}", base64::Engine::encode(&base64::engine::general_purpose::URL_SAFE_NO_PAD, json));
        Shared::from_fragment(&f).map(|s| s.map(|s| s.gains))
    };
    let e = g(r#"{"v": 1, "gains": {"key_force": 1e60}}"#).unwrap_err().to_string();
    assert!(e.contains("`key_force` must be a number from 0 to 1000 N"), "{e}");
    assert!(g(r#"{"v": 1, "gains": {"key_torque": -1}}"#).is_err());
    assert_eq!(g(r#"{"v": 1, "gains": {"key_force": 1000}}"#).unwrap().unwrap().key_force, 1000.0);
    // Gains set directly past their range (not through a link) are clamped at the physics' input.
    let (mut s, _) = session();
    s.live.gains.key_force = 1e60;
    s.live.keyboard.set(Key::Forward, true);
    let d = s.advance(&[], true, 1.0 / 60.0);
    assert_eq!(d.wrench.force.z, -physcam_dynamics::MAX_DRIVE);
    assert!(s.messages().all().any(|m| m.text.starts_with("The input is beyond")));
    assert!(s.cameras.selected().rig.state().is_finite());
}

mod fragments {
    use physcam_core::Shared;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn any_fragment_is_read_or_refused_in_one_line(text in "\\PC{0,200}", json in "\\PC{0,200}") {
            for f in [format!("p={text}"), format!("p={}", base64::Engine::encode(&base64::engine::general_purpose::URL_SAFE_NO_PAD, &json)), text.clone()] {
                if let Err(e) = Shared::from_fragment(&f) {
                    let m = e.to_string();
                    prop_assert!(!m.contains('\n') && m.len() < 600, "{m}");
                }
            }
        }
    }
}

#[test]
fn a_receivers_other_interfaces_never_move_the_camera() {
    use physcam_input::spacemouse::Collection;
    let c = |usage_page, usage, report_ids: &[u8]| Collection { usage_page, usage, report_ids: report_ids.to_vec() };
    let (mut s, _) = session();
    s.hid_connected(hid(1, 0xc652, "Universal Receiver", vec![c(1, 8, &[1, 2, 3])]));
    s.hid_connected(hid(2, 0xc652, "Universal Receiver", vec![c(1, 2, &[1])]));
    s.hid_connected(hid(3, 0xc652, "Universal Receiver", vec![c(0xff00, 1, &[1, 7])]));
    assert_eq!(s.live.devices.len(), 1, "one 3D mouse");
    assert_eq!(s.page_state().ignored_interfaces.len(), 2, "two interfaces listed as ignored");
    // Six-axis-sized reports 1 from the mouse and vendor interfaces, and an undeclared id 7 from the
    // 3D mouse: no force.
    let full = [0x5e, 0x01].repeat(6);
    s.hid_report(2, 1, &full, 0.0);
    s.hid_report(3, 1, &full, 0.0);
    s.hid_report(1, 7, &full, 0.0);
    assert_eq!(s.advance(&[], true, 1.0 / 60.0).wrench, physcam_dynamics::Wrench::ZERO);
    assert_eq!(s.live.devices[0].mouse.ignored, 1, "the undeclared id is counted as ignored");
    // The 3D mouse's own report 1 pushes.
    s.hid_report(1, 1, &full[..6], 0.1);
    assert_ne!(s.advance(&[], true, 1.0 / 60.0).wrench.force, DVec3::ZERO);
    s.hid_disconnected(2);
    assert_eq!(s.page_state().ignored_interfaces.len(), 1);
}

/// The phone's tilt through the session as the page drives it: a turn of the phone about its long
/// axis yaws the camera the same way (+y, left), noise and a stopped sensor leave it at rest, and a
/// bad reading is ignored with one message. Velocity control's rotation is viscous (I ω' = τ − k ω
/// from rest), so a steady torque gives ω(t) = τ/k (1 − e^{−kt/I}): positive, below τ/k.
#[test]
fn the_phones_tilt_turns_the_camera_and_stops_when_readings_stop() {
    use physcam_input::motion::Attitude;
    let (mut s, store) = session();
    let upright = Attitude { alpha: 0.0, beta: 60.0, gamma: 0.0 };
    let mut t = 0.0;
    let mut frame = |s: &mut Session, reading: Option<Attitude>| {
        t += 1.0 / 60.0;
        s.set_clock(t);
        if let Some(a) = reading {
            s.motion_reading(a, 0.0, t);
        }
        s.advance(&[], true, 1.0 / 60.0);
    };
    s.motion_reading(upright, 0.0, 0.0);
    assert_eq!(s.live.motion_readings, 0, "off: readings are not taken");
    s.set_motion(true);
    frame(&mut s, Some(upright));
    for _ in 0..30 {
        frame(&mut s, Some(Attitude { gamma: upright.gamma + 0.4, ..upright }));
    }
    assert!(s.page_state().angular_velocity.iter().all(|w| w.abs() < 1e-12), "noise inside the dead zone does not turn it");
    // γ = 20°: about the phone's y (its long axis, at β = 60° tilted back from vertical) by 20°.
    for _ in 0..30 {
        frame(&mut s, Some(Attitude { gamma: 20.0, ..upright }));
    }
    let m = s.page_motion();
    let (tau, k) = (m.torque[1], s.cameras.params().angular.viscous.y);
    let w = s.page_state().angular_velocity;
    let yaw = s.cameras.selected().rig.state().angular_velocity.y;
    assert!(tau > 0.0 && yaw > 0.0 && yaw < tau / k, "yaw rate {yaw} within (0, τ/k = {})", tau / k);
    assert!(w.iter().any(|v| v.abs() > 1e-3), "the camera turns: {w:?}");
    assert!(s.page_state().devices.iter().any(|d| d.name == "phone motion"), "state().devices lists it");
    // No reading for longer than half a second: no torque.
    for _ in 0..40 {
        frame(&mut s, None);
    }
    assert_eq!(s.page_motion().torque, [0.0; 3], "stopped readings push nothing");
    assert_eq!(s.live.last.wrench.torque, DVec3::ZERO);
    let before = s.page_motion();
    s.motion_reading(Attitude { beta: f64::NAN, ..upright }, 0.0, t);
    s.motion_reading(Attitude { gamma: 120.0, ..upright }, 0.0, t);
    assert_eq!(s.page_motion().attitude, before.attitude, "bad readings change nothing");
    let said: Vec<_> = s.messages().all().filter(|m| m.text.starts_with("the phone's motion sensor sent")).collect();
    assert_eq!(said.len(), 1, "said once");
    let cal = physcam_input::motion::MotionCalibration { torque_per_rad: 0.5, ..Default::default() };
    s.set_motion_calibration(cal.clone());
    let (mut again, _) = (Session::new(Box::new(store.clone())), ());
    again.restore("", None);
    assert_eq!(again.live.motion_calibration, cal, "the calibration is kept");
}

#[test]
fn a_slider_drag_is_one_plot_marker_however_long_it_lasts() {
    // The panel edits the blend every frame of a drag: frames of ¼ s (a software GPU) for 6 s are
    // one edit, so one mark; a second drag after a pause of 2 s is a second mark. While the pointer
    // is held (the shell says) even edits a second apart are one drag.
    let (mut s, _) = session();
    s.cameras.blend = physcam_core::BlendState { active: false, a: 0, b: 1, s: 0.0 };
    let drag = |s: &mut Session, frames: usize| {
        for i in 0..frames {
            s.cameras.blend.s = (i as f64 / frames as f64).min(1.0);
            s.cameras.apply_blend();
            s.advance(&[], true, 0.25);
        }
    };
    drag(&mut s, 24);
    let blends = |s: &Session| s.cameras.selected().history.markers().filter(|(_, l)| l == "blend").count();
    assert_eq!(blends(&s), 1, "one drag, one marker");
    for _ in 0..8 {
        s.advance(&[], true, 0.25);
    }
    drag(&mut s, 8);
    assert_eq!(blends(&s), 2, "a second drag after a pause");
    s.cameras.drag = Some(7);
    for i in 0..6 {
        s.cameras.blend.s = f64::from(i) / 6.0;
        s.cameras.apply_blend();
        s.advance(&[], true, 1.5); // frames slower than a second, the pointer held throughout
    }
    assert_eq!(blends(&s), 3, "one held drag, one marker, however slow its frames");
    s.cameras.drag = Some(8); // the next press: a new drag
    s.cameras.apply_blend();
    assert_eq!(blends(&s), 4, "the next press is the next marker");
}
