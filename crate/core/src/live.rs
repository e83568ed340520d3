//! The live input sources — keyboard, pointer, gamepads, 3D mice — and their sum, the drive that
//! the cameras following live input receive. The shell feeds events in; nothing here reads a
//! device itself.

use std::collections::HashMap;

use physcam_dynamics::{Drive, MAX_DRIVE, Wrench};
use physcam_input::Gains;
use physcam_input::gamepad::PadReading;
use physcam_input::keyboard::Keyboard;
use physcam_input::motion::{Motion, MotionCalibration};
use physcam_input::pointer::Pointer;
use physcam_input::spacemouse::{AxisFormat, ButtonAction, ButtonEvent, Calibration, Collection, Interface, SpaceMouse, product_name};

/// One gamepad as the Gamepad API shows it this frame.
#[derive(Clone, Debug)]
pub enum PadInput {
    /// A pad with the standard mapping.
    Standard(PadReading),
    /// A 3D mouse that the browser exposes as a gamepad: six normalised axes (x y z rx ry rz,
    /// device frame) and its buttons.
    SpaceMouse {
        /// The Gamepad API's id string.
        name: String,
        /// Axes, −1..=1.
        axes: [f64; 6],
        /// Button bitfield.
        buttons: u32,
    },
}

/// A HID interface of a granted device as WebHID opened it.
#[derive(Clone, Debug, PartialEq)]
pub struct HidInterface {
    /// The page's id for it.
    pub id: u32,
    /// USB vendor id.
    pub vendor: u16,
    /// USB product id.
    pub product: u16,
    /// The browser's product name (empty: physcam names it).
    pub name: String,
    /// Axis field size from the report descriptor, bits (0: unknown).
    pub bits: u8,
    /// Axis logical maximum from the report descriptor (0: unknown).
    pub full_scale: i32,
    /// Its top-level collections.
    pub collections: Vec<Collection>,
}

/// A connected 3D mouse (WebHID).
#[derive(Clone, Debug)]
pub struct Device {
    /// The page's id for it.
    pub id: u32,
    /// Display name.
    pub name: String,
    /// Parser state.
    pub mouse: SpaceMouse,
}

/// Every live source's state.
#[derive(Clone, Debug)]
pub struct LiveInput {
    /// The fallbacks' gains (keyboard, pointer, gamepad).
    pub gains: Gains,
    /// Held keys.
    pub keyboard: Keyboard,
    /// Mouse and touch gestures since the last frame.
    pub pointer: Pointer,
    /// Connected 3D mice, in the order they connected.
    pub devices: Vec<Device>,
    /// Interfaces of granted devices that do not feed the camera (a receiver's mouse or vendor
    /// interfaces): page id, name and why.
    pub ignored_interfaces: Vec<(u32, String, String)>,
    /// Calibrations by device key (`vendor:product`), saved per device.
    pub calibrations: HashMap<String, Calibration>,
    /// The device whose calibration the panel edits (and that a gamepad-API 3D mouse uses).
    pub selected_device: Option<String>,
    /// Ignore device input while the page is hidden or unfocused.
    pub ignore_unfocused: bool,
    /// The phone's tilt (`deviceorientation`), summed while [`LiveInput::motion_on`].
    pub motion: Motion,
    /// How the tilt becomes torque, saved like a 3D mouse's calibration.
    pub motion_calibration: MotionCalibration,
    /// The phone's motion is a source (the *Use motion* button).
    pub motion_on: bool,
    /// Orientation readings taken while on.
    pub motion_readings: u64,
    /// The last frame's length, s (the tilt's reading may be that much older: see
    /// `Motion::live`).
    pub frame_s: f64,
    /// A device button held as the brake.
    brake_from_device: bool,
    /// The last frame's summed drive (for the HUD and plots).
    pub last: Drive,
    clamped: bool,
}

impl Default for LiveInput {
    fn default() -> Self {
        Self {
            gains: Gains::default(),
            keyboard: Keyboard::default(),
            pointer: Pointer::default(),
            devices: Vec::new(),
            ignored_interfaces: Vec::new(),
            calibrations: HashMap::new(),
            selected_device: None,
            ignore_unfocused: true,
            motion: Motion::default(),
            motion_calibration: MotionCalibration::default(),
            motion_on: false,
            motion_readings: 0,
            frame_s: 0.0,
            brake_from_device: false,
            last: Drive::IDLE,
            clamped: false,
        }
    }
}

impl LiveInput {
    /// The calibration in use for a device key.
    #[must_use]
    pub fn calibration(&self, key: &str) -> Calibration {
        self.calibrations.get(key).cloned().unwrap_or_default()
    }

    /// A HID interface of a granted device was opened. Only an interface with the multi-axis
    /// collection becomes a 3D mouse (reading only the report ids it declares); others are listed
    /// as ignored. Returns the message to show.
    pub fn connect(&mut self, interface: HidInterface) -> String {
        let HidInterface { id, vendor, product, name, bits, full_scale, collections } = interface;
        let format = if bits == 0 { AxisFormat::default() } else { AxisFormat::from_descriptor(u32::from(bits), -full_scale, full_scale) };
        let name = if name.is_empty() { product_name(vendor, product) } else { name };
        self.devices.retain(|d| d.id != id);
        self.ignored_interfaces.retain(|(i, _, _)| *i != id);
        let interface = Interface::of(&collections);
        if let Some(reason) = interface.reason() {
            let text = format!("{name}: an interface without the 3D mouse's axes is ignored ({reason})");
            self.ignored_interfaces.push((id, name, reason));
            return text;
        }
        let mut mouse = SpaceMouse::new(vendor, product, format);
        if let Interface::MultiAxis(ids) = interface {
            mouse.report_ids = ids;
        }
        self.selected_device.get_or_insert_with(|| mouse.key());
        let text = format!("3D mouse connected: {name}");
        self.devices.push(Device { id, name, mouse });
        text
    }

    /// A 3D mouse went away: its force is no longer summed from this frame on. Returns its name.
    pub fn disconnect(&mut self, id: u32) -> Option<String> {
        let name = self.devices.iter().find(|d| d.id == id).map(|d| d.name.clone());
        self.devices.retain(|d| d.id != id);
        self.ignored_interfaces.retain(|(i, _, _)| *i != id);
        name
    }

    /// An input report from device `id`; returns the button changes. A report from an unknown
    /// device is ignored.
    pub fn report(&mut self, id: u32, report_id: u8, data: &[u8], time_s: f64) -> Vec<ButtonEvent> {
        let Some(index) = self.devices.iter().position(|d| d.id == id) else { return Vec::new() };
        let cal = self.calibration(&self.devices[index].mouse.key());
        let events = self.devices[index].mouse.on_report(report_id, data, time_s, &cal);
        for e in &events {
            if e.action == ButtonAction::Brake {
                self.brake_from_device = e.pressed;
            }
        }
        events
    }

    /// Flips dominant-axis mode on every connected device's calibration.
    pub fn toggle_dominant(&mut self) {
        for key in self.devices.iter().map(|d| d.mouse.key()).collect::<Vec<_>>() {
            let mut c = self.calibration(&key);
            c.dominant = !c.dominant;
            self.calibrations.insert(key, c);
        }
    }

    /// Sums every source for a frame of `dt` seconds ending at `now_s` on the page's clock (how
    /// old the tilt's reading is). `active`: the page is visible and focused (device input is
    /// dropped otherwise, unless [`LiveInput::ignore_unfocused`] is off).
    pub fn drive(&mut self, pads: &[PadInput], active: bool, dt: f64, now_s: f64) -> Drive {
        let gains = self.gains;
        self.frame_s = dt;
        self.keyboard.advance(dt);
        let mut wrench = self.keyboard.wrench(&gains).plus(self.pointer.take_wrench(&gains, dt));
        let mut brake = self.keyboard.brake() || self.brake_from_device;
        self.keyboard.end_frame();
        let active = active || !self.ignore_unfocused;
        for pad in pads {
            match pad {
                PadInput::Standard(p) => {
                    wrench = wrench.plus(p.wrench(&gains));
                    brake |= p.brake();
                }
                PadInput::SpaceMouse { axes, buttons, .. } if active => {
                    let cal = self.selected_device.as_deref().map(|k| self.calibration(k)).unwrap_or_default();
                    wrench = wrench.plus(cal.wrench(*axes));
                    brake |= (0..32).any(|i| buttons & (1 << i) != 0 && cal.button_action(i) == ButtonAction::Brake);
                }
                PadInput::SpaceMouse { .. } => {}
            }
        }
        if active {
            for d in &self.devices {
                let cal = self.calibration(&d.mouse.key());
                wrench = wrench.plus(d.mouse.wrench(&cal));
                brake |= d.mouse.brake(&cal);
            }
        }
        // With no reading for half a second (a stopped sensor, a hidden page) the tilt pushes no more.
        if self.motion_on && active {
            wrench = wrench.plus(self.motion.wrench(&self.motion_calibration, now_s, dt));
        }
        if !wrench.is_finite() {
            wrench = Wrench::ZERO;
        }
        // The physics takes at most MAX_DRIVE per component (its documented range).
        let limit = glam::DVec3::splat(MAX_DRIVE);
        let clamped = Wrench { force: wrench.force.clamp(-limit, limit), torque: wrench.torque.clamp(-limit, limit) };
        self.clamped = clamped != wrench;
        self.last = Drive { wrench: clamped, brake };
        self.last
    }

    /// Whether the last frame's summed input was beyond [`MAX_DRIVE`] and clamped to it.
    #[must_use]
    pub fn clamped(&self) -> bool {
        self.clamped
    }
}
