//! Parser and mapping tests on byte vectors, and the fallback sources' sign conventions.
#![allow(missing_docs, clippy::unwrap_used)]

use glam::{DVec2, DVec3};
use physcam_input::Gains;
use physcam_input::gamepad::PadReading;
use physcam_input::keyboard::{Key, Keyboard};
use physcam_input::pointer::{Gesture, Pointer};
use physcam_input::spacemouse::*;

fn le(values: &[i16]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn no_shaping() -> Calibration {
    Calibration { deadzone: [0.0; 6], curve: 1.0, full_scale_force: 1.0, full_scale_torque: 1.0, ..Calibration::default() }
}

#[test]
fn split_layout_parses_with_signs() {
    assert_eq!(parse_report(1, &le(&[100, -200, 300]), AxisFormat::default()), Ok(Report::Translation([100, -200, 300])));
    assert_eq!(parse_report(2, &le(&[-1, 0, i16::MAX]), AxisFormat::default()), Ok(Report::Rotation([-1, 0, 32767])));
    assert_eq!(parse_report(2, &le(&[i16::MIN, 1, 2]), AxisFormat::default()), Ok(Report::Rotation([-32768, 1, 2])));
}

#[test]
fn combined_layout_parses() {
    assert_eq!(parse_report(1, &le(&[1, 2, 3, -4, -5, -6]), AxisFormat::default()), Ok(Report::Motion([1, 2, 3, -4, -5, -6])));
}

#[test]
fn buttons_parse_as_bitfield() {
    assert_eq!(parse_report(3, &[0b101], AxisFormat::default()), Ok(Report::Buttons(5)));
    assert_eq!(parse_report(3, &[0, 1], AxisFormat::default()), Ok(Report::Buttons(256)));
}

#[test]
fn bad_reports_are_errors_not_panics() {
    let f = AxisFormat::default();
    assert_eq!(parse_report(1, &[1, 2, 3], f), Err(ReportError::BadLength { id: 1, len: 3 }));
    assert_eq!(parse_report(1, &[0; 13], f), Err(ReportError::BadLength { id: 1, len: 13 }));
    assert_eq!(parse_report(2, &[], f), Err(ReportError::BadLength { id: 2, len: 0 }));
    assert_eq!(parse_report(2, &[0; 12], f), Err(ReportError::BadLength { id: 2, len: 12 }));
    assert_eq!(parse_report(3, &[0; 9], f), Err(ReportError::BadLength { id: 3, len: 9 }));
    assert_eq!(parse_report(7, &[0; 6], f), Err(ReportError::UnknownId(7)));
    assert_eq!(parse_report(0, &[], f), Err(ReportError::UnknownId(0)));
}

#[test]
fn descriptor_format_changes_size_and_scale() {
    let f = AxisFormat::from_descriptor(8, -127, 127);
    assert_eq!(parse_report(1, &[1, 0xff, 127], f), Ok(Report::Translation([1, -1, 127])));
    let mut m = SpaceMouse::new(1, 2, f);
    m.raw = [127, -127, 0, 0, 0, 0];
    assert_eq!(m.normalised()[..2], [1.0, -1.0]);
    assert_eq!(AxisFormat::from_descriptor(12, -500, 500), AxisFormat::default());
    assert_eq!(AxisFormat::from_descriptor(16, -500, 500).full_scale, 500);
}

#[test]
fn device_keeps_last_values_counts_errors_and_detects_layout() {
    let cal = Calibration::default();
    let mut m = SpaceMouse::new(VENDOR_3DCONNEXION, 0xc635, AxisFormat::default());
    m.on_report(1, &le(&[10, 20, 30]), 0.0, &cal);
    m.on_report(2, &le(&[40, 50, 60]), 0.01, &cal);
    assert_eq!(m.layout, Layout::Split);
    assert_eq!(m.raw, [10, 20, 30, 40, 50, 60]);
    // A malformed report changes nothing.
    m.on_report(1, &[1, 2, 3], 0.02, &cal);
    m.on_report(9, &le(&[1, 1, 1]), 0.03, &cal);
    assert_eq!(m.raw, [10, 20, 30, 40, 50, 60]);
    assert_eq!((m.reports, m.ignored), (2, 2));
    assert_eq!(m.last_error, Some(ReportError::UnknownId(9)));
    m.on_report(1, &le(&[1, 2, 3, 4, 5, 6]), 0.04, &cal);
    assert_eq!(m.layout, Layout::Combined);
    assert!((m.report_rate() - 2.0 / 0.04).abs() < 1e-9);
    assert_eq!(m.key(), "256f:c635");
    assert_eq!(product_name(0x256f, 0xc635), "SpaceMouse Compact");
    assert_eq!(product_name(0x256f, 0x1234), "3D mouse 256f:1234");
}

#[test]
fn default_mapping_follows_the_design_table() {
    let cal = no_shaping();
    let w = |d: [f64; 6]| cal.wrench(d);
    // push forward (−y) → force −z
    assert_eq!(w([0.0, -1.0, 0.0, 0.0, 0.0, 0.0]).force, DVec3::new(0.0, 0.0, -1.0));
    // lift (−z) → force +y
    assert_eq!(w([0.0, 0.0, -1.0, 0.0, 0.0, 0.0]).force, DVec3::new(0.0, 1.0, 0.0));
    // slide right → +x
    assert_eq!(w([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).force, DVec3::X);
    // tilt forward (−rx) → pitch down (−x torque)
    assert_eq!(w([0.0, 0.0, 0.0, -1.0, 0.0, 0.0]).torque, DVec3::new(-1.0, 0.0, 0.0));
    // twist clockwise from above (+rz) → yaw right (−y torque)
    assert_eq!(w([0.0, 0.0, 0.0, 0.0, 0.0, 1.0]).torque, DVec3::new(0.0, -1.0, 0.0));
    // tilt sideways (+ry) → roll about +z
    assert_eq!(w([0.0, 0.0, 0.0, 0.0, 1.0, 0.0]).torque, DVec3::new(0.0, 0.0, 1.0));
}

#[test]
fn units_deadzone_curve_gain_invert_dominant() {
    let mut cal = no_shaping();
    cal.full_scale_force = 8.0;
    cal.full_scale_torque = 0.2;
    let full = cal.wrench([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(full.force.x, 8.0);
    assert!((full.torque.x - 0.2).abs() < 1e-12);
    // Over-range input clamps to full scale.
    assert_eq!(cal.wrench([3.0, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x, 8.0);
    // Deadzone: inside is zero, the edge is continuous, full stays full.
    cal.deadzone = [0.1; 6];
    assert_eq!(cal.wrench([0.09, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x, 0.0);
    assert!((cal.wrench([0.55, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x - 4.0).abs() < 1e-12);
    assert_eq!(cal.wrench([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x, 8.0);
    // Cubic curve.
    cal.deadzone = [0.0; 6];
    cal.curve = 3.0;
    assert!((cal.wrench([-0.5, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x + 1.0).abs() < 1e-12);
    cal.curve = 1.0;
    // Gain and invert.
    cal.gain[0] = 2.0;
    cal.map[0].invert = true;
    assert_eq!(cal.wrench([0.5, 0.0, 0.0, 0.0, 0.0, 0.0]).force.x, -8.0);
    // Remap: body fx from device rz.
    cal.map[0] = AxisMap { source: 5, invert: false };
    assert_eq!(cal.wrench([0.0, 0.0, 0.0, 0.0, 0.0, 0.25]).force.x, 4.0);
    // Dominant axis: only the largest passes.
    let mut cal = no_shaping();
    cal.dominant = true;
    let w = cal.wrench([0.3, -0.6, 0.1, 0.2, 0.0, 0.5]);
    assert_eq!(w.force, DVec3::new(0.0, 0.0, -0.6));
    assert_eq!(w.torque, DVec3::ZERO);
    // Translation-only and rotation-only.
    let mut cal = no_shaping();
    cal.rotation = false;
    assert_eq!(cal.wrench([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).torque, DVec3::ZERO);
    cal.rotation = true;
    cal.translation = false;
    assert_eq!(cal.wrench([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]).force, DVec3::ZERO);
    // NaN never escapes.
    assert!(no_shaping().wrench([f64::NAN; 6]).is_finite());
}

#[test]
fn buttons_map_to_actions() {
    let cal = Calibration::default();
    let mut m = SpaceMouse::new(VENDOR_LOGITECH, 0xc626, AxisFormat::default());
    let ev = m.on_report(3, &[0b01], 0.0, &cal);
    assert_eq!(ev, vec![ButtonEvent { action: ButtonAction::Brake, pressed: true }]);
    assert!(m.brake(&cal));
    let ev = m.on_report(3, &[0b10], 0.1, &cal);
    assert_eq!(
        ev,
        vec![ButtonEvent { action: ButtonAction::Brake, pressed: false }, ButtonEvent { action: ButtonAction::NextPreset, pressed: true }]
    );
    assert!(!m.brake(&cal));
    m.release();
    assert_eq!(m.wrench(&cal), physcam_input::Wrench::ZERO);
}

#[test]
fn keyboard_signs_and_release_on_blur() {
    let g = Gains { key_ramp: 0.0, ..Gains::default() };
    let mut k = Keyboard::default();
    k.set(Key::from_code("KeyW").unwrap(), true);
    k.set(Key::from_code("ArrowLeft").unwrap(), true);
    k.set(Key::from_code("KeyQ").unwrap(), true);
    let w = k.wrench(&g);
    assert_eq!(w.force, DVec3::new(0.0, 0.0, -g.key_force));
    assert_eq!(w.torque, DVec3::new(0.0, g.key_torque, g.key_torque));
    k.set(Key::Back, true);
    assert_eq!(k.wrench(&g).force.z, 0.0, "W and S cancel");
    k.set(Key::Brake, true);
    assert!(k.brake());
    k.release_all();
    assert_eq!(k.wrench(&g), physcam_input::Wrench::ZERO);
    assert!(!k.brake());
    assert_eq!(Key::from_code("KeyZ"), None);
}

#[test]
fn pointer_drags_wheel_and_pinch() {
    let g = Gains::default();
    let mut p = Pointer::default();
    p.drag(Gesture::Look, DVec2::new(10.0, 0.0));
    let w = p.take_wrench(&g, 0.01);
    assert!(w.torque.y < 0.0, "drag right yaws right");
    assert_eq!(p.take_wrench(&g, 0.01), physcam_input::Wrench::ZERO, "cleared after the frame");
    p.drag(Gesture::Move, DVec2::new(0.0, -5.0));
    assert!(p.take_wrench(&g, 0.01).force.y > 0.0, "drag up moves up");
    p.wheel(-1.0);
    assert!(p.take_wrench(&g, 0.05).force.z < 0.0, "wheel away pushes forward");
    assert!(p.take_wrench(&g, 0.05).force.z < 0.0, "still held");
    let _ = p.take_wrench(&g, 0.05);
    assert_eq!(p.take_wrench(&g, 0.05).force.z, 0.0, "wheel push ends after its hold");
    p.pinch(20.0);
    assert!(p.take_wrench(&g, 0.01).force.z < 0.0, "spreading fingers goes forward");
    p.drag(Gesture::Look, DVec2::new(f64::NAN, 1.0));
    assert!(p.take_wrench(&g, 0.0).is_finite());
}

/// A finger drag pushes at the touch gains, a mouse drag at the mouse's: the torque of a drag of
/// d px over dt s is d/dt × gain, on the same axes (drag right yaws right, drag up moves up).
#[test]
fn touch_drags_use_the_touch_gains() {
    let g = Gains { drag_torque: 1e-4, touch_torque: 3e-3, drag_force: 0.01, touch_force: 0.05, ..Gains::default() };
    let mut p = Pointer::default();
    p.touch(Gesture::Look, DVec2::new(12.0, 0.0));
    let w = p.take_wrench(&g, 0.02);
    assert!((w.torque.y - (-12.0 / 0.02 * 3e-3)).abs() < 1e-12, "touch look torque {:?}", w.torque);
    p.drag(Gesture::Look, DVec2::new(12.0, 0.0));
    let m = p.take_wrench(&g, 0.02);
    assert!((m.torque.y - (-12.0 / 0.02 * 1e-4)).abs() < 1e-12, "mouse look torque {:?}", m.torque);
    p.touch(Gesture::Move, DVec2::new(0.0, -4.0));
    let f = p.take_wrench(&g, 0.02);
    assert!((f.force.y - 4.0 / 0.02 * 0.05).abs() < 1e-12, "two fingers up move up: {:?}", f.force);
    p.pinch(10.0);
    assert!((p.take_wrench(&g, 0.02).force.z - (-10.0 / 0.02 * 0.05 * 2.0)).abs() < 1e-12, "a pinch at twice the touch force");
    p.touch(Gesture::Move, DVec2::new(f64::INFINITY, 0.0));
    assert_eq!(p.take_wrench(&g, 0.02), physcam_input::Wrench::ZERO, "a non-finite finger delta is ignored");
}

#[test]
fn gamepad_standard_mapping() {
    let g = Gains::default();
    let pad = PadReading { axes: vec![0.0, -1.0, 1.0, 0.05], buttons: vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0] };
    let w = pad.wrench(&g);
    assert_eq!(w.force, DVec3::new(0.0, g.pad_force, -g.pad_force));
    assert_eq!(w.torque, DVec3::new(0.0, -g.pad_torque, g.pad_torque));
    assert!(pad.brake());
    assert_eq!(PadReading::default().wrench(&g), physcam_input::Wrench::ZERO);
    let broken = PadReading { axes: vec![f64::NAN], buttons: vec![f64::INFINITY] };
    assert!(broken.wrench(&g).is_finite());
}

proptest::proptest! {
    #[test]
    fn any_bytes_parse_or_error_without_panic(id in 0u8..=255, data in proptest::collection::vec(0u8..=255, 0..40)) {
        let cal = Calibration::default();
        let mut m = SpaceMouse::new(1, 2, AxisFormat::default());
        m.on_report(id, &data, 0.0, &cal);
        proptest::prop_assert!(m.wrench(&cal).is_finite());
        proptest::prop_assert_eq!(m.reports + m.ignored, 1);
    }
}

#[test]
fn gamepad_ids_of_3d_mice_are_recognised_by_vendor() {
    use physcam_input::spacemouse::is_3d_mouse_pad_id;
    // Chromium's id format, "Name (Vendor: vvvv Product: pppp)".
    assert!(is_3d_mouse_pad_id("SpaceMouse Compact (Vendor: 256f Product: c635)"));
    assert!(is_3d_mouse_pad_id("3Dconnexion Universal Receiver"));
    assert!(is_3d_mouse_pad_id("SpaceNavigator (Vendor: 046d Product: c626)"));
    // Logitech also makes ordinary gamepads: its vendor id alone is not enough.
    assert!(!is_3d_mouse_pad_id("Logitech F310 Gamepad (Vendor: 046d Product: c216)"));
    assert!(!is_3d_mouse_pad_id("Xbox Wireless Controller (Vendor: 045e Product: 0b13)"));
}

#[test]
fn egui_key_names_map_like_dom_codes() {
    // The viewer passes egui's physical key names, which are DOM codes without `Key`.
    for (dom, egui) in [("KeyW", "W"), ("KeyE", "E"), ("ArrowUp", "ArrowUp"), ("Space", "Space")] {
        assert_eq!(Key::from_code(dom), Key::from_code(egui), "{dom}");
        assert!(Key::from_code(egui).is_some(), "{egui}");
    }
}

#[test]
fn only_the_multi_axis_interface_of_a_receiver_feeds_the_camera() {
    use physcam_input::spacemouse::{Collection, Interface};
    let c = |usage_page, usage, report_ids: &[u8]| Collection { usage_page, usage, report_ids: report_ids.to_vec() };
    // A 3Dconnexion universal receiver (256f:c652): the 3D mouse, a mouse, a keyboard, a vendor page.
    assert_eq!(Interface::of(&[c(1, 8, &[1, 2, 3])]), Interface::MultiAxis(vec![1, 2, 3]));
    let mouse = Interface::of(&[c(1, 2, &[1])]);
    assert_eq!(mouse, Interface::Other(vec![(1, 2)]));
    assert!(mouse.reason().unwrap().contains("0x01:0x02"));
    assert!(matches!(Interface::of(&[c(1, 6, &[1]), c(0xff00, 1, &[1])]), Interface::Other(_)));
    // A multi-axis collection beside others: its own report ids only.
    assert_eq!(Interface::of(&[c(0xff00, 1, &[5]), c(1, 8, &[3, 1, 1])]), Interface::MultiAxis(vec![1, 3]));
    // No collections listed: taken as the 3D mouse, any report id.
    assert_eq!(Interface::of(&[]), Interface::MultiAxis(vec![]));
}

/// A held key's force rises linearly to the full gain over `key_ramp` seconds: after `t` it is
/// `F t / ramp` (then `F`), so a 0.1 s tap of a 4 N key pushes 1 N, a 0.5 s press the full 4 N.
/// Releasing and pressing again starts the ramp over.
#[test]
fn keys_ramp_their_force_over_the_ramp_time() {
    let g = Gains { key_force: 4.0, key_ramp: 0.4, ..Gains::default() };
    let mut k = Keyboard::default();
    k.set(Key::Forward, true);
    assert_eq!(k.wrench(&g).force.z, 0.0, "no time held yet");
    k.advance(0.1);
    assert!((k.wrench(&g).force.z + 1.0).abs() < 1e-12);
    k.advance(0.1);
    assert!((k.wrench(&g).force.z + 2.0).abs() < 1e-12);
    k.advance(1.0);
    assert_eq!(k.wrench(&g).force.z, -4.0, "capped at the gain");
    k.set(Key::Forward, true); // a repeat while held changes nothing
    assert_eq!(k.wrench(&g).force.z, -4.0);
    k.end_frame();
    k.set(Key::Forward, false);
    k.set(Key::Forward, true);
    k.advance(0.05);
    assert!((k.wrench(&g).force.z + 0.5).abs() < 1e-12, "starts over");
    // Torque keys ramp the same way.
    k.set(Key::YawLeft, true);
    k.advance(0.2);
    assert!((k.wrench(&g).torque.y - g.key_torque * 0.5).abs() < 1e-12);
}

/// A key pressed and released between two frames (a tap shorter than a frame, or a slow frame)
/// still pushes for the frame that sees it, then is released.
#[test]
fn a_tap_within_one_frame_still_pushes_once() {
    let g = Gains { key_ramp: 0.0, ..Gains::default() };
    let mut k = Keyboard::default();
    k.set(Key::Forward, true);
    k.set(Key::Forward, false);
    k.advance(1.0 / 60.0);
    assert_eq!(k.wrench(&g).force.z, -g.key_force, "the tap counts this frame");
    k.end_frame();
    assert_eq!(k.wrench(&g).force.z, 0.0, "and is released after it");
    // A key held across frames is released at once on its key-up.
    k.set(Key::Back, true);
    k.end_frame();
    k.set(Key::Back, false);
    assert_eq!(k.wrench(&g).force.z, 0.0);
}
