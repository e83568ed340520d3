//! 3Dconnexion SpaceMouse / Spaceball over HID: report parsing, calibration and mapping to the
//! camera's body frame.
//!
//! # Reports
//! WebHID hands over the report id separately from the data (the data does not start with it).
//! - Split layout (older devices): report 1 = translation x, y, z; report 2 = rotation rx, ry, rz;
//!   each three little-endian signed 16-bit values (6 bytes).
//! - Combined layout (newer devices): report 1 carries all six values (12 bytes).
//! - Report 3: buttons, a little-endian bitfield (bit 0 = button 1).
//!
//! Devices stop sending while the cap is held still, so [`SpaceMouse`] keeps the last value of each
//! axis until the next report. Values are nominally ±350 but real devices exceed it: they are
//! clamped to the full scale (from the report descriptor where it gives the logical range).
//!
//! # Mapping
//! Device frame: +x right, +y toward the user, +z down; rotations about the same axes. The body
//! frame is +x right, +y up, +z toward the user (the camera looks along −z), so the default mapping
//! is the frame change `body = (x, −z, y)` for both force and torque:
//!
//! | cap motion | device axis | body effect |
//! |---|---|---|
//! | slide right | +x | force +x (move right) |
//! | push forward (away from user) | −y | force −z (move forward) |
//! | lift up | −z | force +y (move up) |
//! | tilt forward | −rx | torque −x (pitch down) |
//! | twist clockwise, seen from above | +rz | torque −y (yaw right) |
//! | tilt sideways | ±ry | torque ±z (roll the same way) |
//!
//! Every body axis can take any device axis, inverted or not ([`AxisMap`]).

use std::fmt;

use glam::DVec3;

use crate::Wrench;

/// 3Dconnexion's current USB vendor id.
pub const VENDOR_3DCONNEXION: u16 = 0x256f;
/// Logitech's vendor id, used by the older 3Dconnexion devices.
pub const VENDOR_LOGITECH: u16 = 0x046d;
/// HID usage page "Generic Desktop".
pub const USAGE_PAGE_GENERIC_DESKTOP: u16 = 0x01;
/// HID usage "Multi-axis Controller" (on the Generic Desktop page): the 3D mouse's own collection.
pub const USAGE_MULTI_AXIS: u16 = 0x08;

/// One top-level HID collection of an interface, as WebHID lists it: its usage and the input report
/// ids it declares (its own and its children's).
#[derive(Clone, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "camelCase"))]
pub struct Collection {
    /// Usage page.
    pub usage_page: u16,
    /// Usage.
    pub usage: u16,
    /// Input report ids declared inside it.
    #[cfg_attr(feature = "serde", serde(default))]
    pub report_ids: Vec<u8>,
}

/// What an interface of a granted device may do. A receiver shows WebHID several interfaces with
/// the same vendor and product (mouse, keyboard, vendor pages); only the one with the multi-axis
/// collection feeds the camera, and only with the report ids that collection declares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Interface {
    /// The 3D mouse: these report ids (empty: the collection declares none, so any).
    MultiAxis(Vec<u8>),
    /// Another interface (a mouse, keyboard or vendor page): ignored, with the usages it has.
    Other(Vec<(u16, u16)>),
}

impl Interface {
    /// Classifies an interface by its collections. With none listed (a browser that does not say)
    /// the interface is taken as the 3D mouse, with any report id.
    #[must_use]
    pub fn of(collections: &[Collection]) -> Self {
        if collections.is_empty() {
            return Self::MultiAxis(Vec::new());
        }
        let multi: Vec<&Collection> =
            collections.iter().filter(|c| c.usage_page == USAGE_PAGE_GENERIC_DESKTOP && c.usage == USAGE_MULTI_AXIS).collect();
        if multi.is_empty() {
            return Self::Other(collections.iter().map(|c| (c.usage_page, c.usage)).collect());
        }
        let mut ids: Vec<u8> = multi.iter().flat_map(|c| c.report_ids.iter().copied()).collect();
        ids.sort_unstable();
        ids.dedup();
        Self::MultiAxis(ids)
    }

    /// Why an ignored interface is ignored, for the diagnostics.
    #[must_use]
    pub fn reason(&self) -> Option<String> {
        match self {
            Self::MultiAxis(_) => None,
            Self::Other(usages) => Some(format!(
                "no multi-axis collection (usages {})",
                usages.iter().map(|(p, u)| format!("{p:#04x}:{u:#04x}")).collect::<Vec<_>>().join(", ")
            )),
        }
    }
}

/// Nominal full-scale raw value when the descriptor does not say.
pub const NOMINAL_FULL_SCALE: i32 = 350;

/// Known products: (vendor, product, name). Unknown products of these vendors still work.
const KNOWN_PRODUCTS: &[(u16, u16, &str)] = &[
    (VENDOR_LOGITECH, 0xc603, "SpaceMouse Plus XT"),
    (VENDOR_LOGITECH, 0xc605, "CadMan"),
    (VENDOR_LOGITECH, 0xc606, "SpaceMouse Classic"),
    (VENDOR_LOGITECH, 0xc621, "SpaceBall 5000"),
    (VENDOR_LOGITECH, 0xc623, "SpaceTraveler"),
    (VENDOR_LOGITECH, 0xc625, "SpacePilot"),
    (VENDOR_LOGITECH, 0xc626, "SpaceNavigator"),
    (VENDOR_LOGITECH, 0xc627, "SpaceExplorer"),
    (VENDOR_LOGITECH, 0xc628, "SpaceNavigator for Notebooks"),
    (VENDOR_LOGITECH, 0xc629, "SpacePilot Pro"),
    (VENDOR_LOGITECH, 0xc62b, "SpaceMouse Pro"),
    (VENDOR_3DCONNEXION, 0xc62e, "SpaceMouse Wireless (cabled)"),
    (VENDOR_3DCONNEXION, 0xc62f, "SpaceMouse Wireless Receiver"),
    (VENDOR_3DCONNEXION, 0xc631, "SpaceMouse Pro Wireless (cabled)"),
    (VENDOR_3DCONNEXION, 0xc632, "SpaceMouse Pro Wireless Receiver"),
    (VENDOR_3DCONNEXION, 0xc633, "SpaceMouse Enterprise"),
    (VENDOR_3DCONNEXION, 0xc635, "SpaceMouse Compact"),
    (VENDOR_3DCONNEXION, 0xc636, "SpaceMouse Module"),
    (VENDOR_3DCONNEXION, 0xc652, "3Dconnexion Universal Receiver"),
    (VENDOR_3DCONNEXION, 0xc658, "SpaceMouse Wireless (Bluetooth)"),
];

/// A display name for a device.
#[must_use]
pub fn product_name(vendor: u16, product: u16) -> String {
    KNOWN_PRODUCTS
        .iter()
        .find(|(v, p, _)| *v == vendor && *p == product)
        .map_or_else(|| format!("3D mouse {vendor:04x}:{product:04x}"), |(_, _, n)| (*n).to_owned())
}

/// Whether a Gamepad API id names a 3D mouse. Chromium writes ids as
/// `"Name (Vendor: 256f Product: c635)"`; Logitech's vendor id also makes ordinary gamepads, so it
/// counts only with a `Space…` product name.
#[must_use]
pub fn is_3d_mouse_pad_id(id: &str) -> bool {
    let lower = id.to_lowercase();
    let vendor = |v: u16| lower.contains(&format!("{v:04x}"));
    lower.contains("3dconnexion") || vendor(VENDOR_3DCONNEXION) || (vendor(VENDOR_LOGITECH) && lower.contains("space"))
}

/// How the device lays out its axes, learned from the first motion report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Layout {
    /// Not yet seen a motion report.
    #[default]
    Unknown,
    /// Report 1 translation, report 2 rotation.
    Split,
    /// Report 1 carries all six axes.
    Combined,
}

impl Layout {
    /// A short name for the panel.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Unknown => "unknown",
            Self::Split => "split (reports 1 + 2)",
            Self::Combined => "combined (report 1)",
        }
    }
}

/// Field format of the axis values, from the HID report descriptor where available.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AxisFormat {
    /// Bits per value: 8 or 16 (signed, little-endian).
    pub bits: u8,
    /// Logical maximum: the raw value taken as full scale (clamped beyond).
    pub full_scale: i32,
}

impl Default for AxisFormat {
    fn default() -> Self {
        Self { bits: 16, full_scale: NOMINAL_FULL_SCALE }
    }
}

impl AxisFormat {
    /// From descriptor values (report size in bits, logical min and max). Falls back to the default
    /// for sizes other than 8 or 16 bits, or a non-positive range.
    #[must_use]
    pub fn from_descriptor(report_size: u32, logical_min: i32, logical_max: i32) -> Self {
        let bits = match report_size {
            8 => 8,
            16 => 16,
            _ => return Self::default(),
        };
        let full_scale = logical_max.max(logical_min.saturating_neg());
        if full_scale <= 0 { Self::default() } else { Self { bits, full_scale } }
    }

    fn bytes(self) -> usize {
        usize::from(self.bits / 8)
    }

    fn read(self, data: &[u8], i: usize) -> i32 {
        match self.bits {
            8 => i32::from(data[i] as i8),
            _ => i32::from(i16::from_le_bytes([data[2 * i], data[2 * i + 1]])),
        }
    }
}

/// What one input report said.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Report {
    /// Translation x, y, z (raw, device frame).
    Translation([i32; 3]),
    /// Rotation rx, ry, rz (raw, device frame).
    Rotation([i32; 3]),
    /// All six axes.
    Motion([i32; 6]),
    /// Button bitfield, bit 0 = button 1.
    Buttons(u32),
}

/// Why a report was ignored.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ReportError {
    /// A report id this parser does not know.
    UnknownId(u8),
    /// A report whose length fits no layout.
    BadLength {
        /// The report id.
        id: u8,
        /// The data length in bytes.
        len: usize,
    },
}

impl fmt::Display for ReportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownId(id) => write!(f, "unknown report id {id}"),
            Self::BadLength { id, len } => write!(f, "report {id} has {len} bytes, which fits no known layout"),
        }
    }
}

impl std::error::Error for ReportError {}

/// Parses one report (`id` and `data` as WebHID gives them: `data` without the id byte).
///
/// # Errors
/// An unknown report id, or a length that fits neither layout.
pub fn parse_report(id: u8, data: &[u8], format: AxisFormat) -> Result<Report, ReportError> {
    let n = format.bytes();
    let read3 = |offset: usize| [format.read(data, offset), format.read(data, offset + 1), format.read(data, offset + 2)];
    match id {
        1 if data.len() == 6 * n => {
            let (a, b) = (read3(0), read3(3));
            Ok(Report::Motion([a[0], a[1], a[2], b[0], b[1], b[2]]))
        }
        1 if data.len() == 3 * n => Ok(Report::Translation(read3(0))),
        2 if data.len() == 3 * n => Ok(Report::Rotation(read3(0))),
        3 if (1..=4).contains(&data.len()) => {
            let mut bytes = [0u8; 4];
            bytes[..data.len()].copy_from_slice(data);
            Ok(Report::Buttons(u32::from_le_bytes(bytes)))
        }
        1..=3 => Err(ReportError::BadLength { id, len: data.len() }),
        _ => Err(ReportError::UnknownId(id)),
    }
}

/// A device axis, in the order x, y, z, rx, ry, rz.
pub type DeviceAxis = usize;

/// Which device axis drives one body axis, and with which sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AxisMap {
    /// Device axis 0..=5 (x, y, z, rx, ry, rz).
    pub source: DeviceAxis,
    /// Whether to negate it.
    pub invert: bool,
}

/// What a device button does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ButtonAction {
    /// Nothing.
    #[default]
    None,
    /// The momentary brake while held (§4).
    Brake,
    /// Switch to the next preset on press.
    NextPreset,
    /// Put the camera back where the scene started it.
    ResetCamera,
    /// Toggle dominant-axis mode.
    ToggleDominant,
}

impl ButtonAction {
    /// Every action, for menus.
    pub const ALL: [ButtonAction; 5] =
        [ButtonAction::None, ButtonAction::Brake, ButtonAction::NextPreset, ButtonAction::ResetCamera, ButtonAction::ToggleDominant];

    /// A label for menus.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::None => "nothing",
            Self::Brake => "brake (hold)",
            Self::NextPreset => "next preset",
            Self::ResetCamera => "reset camera",
            Self::ToggleDominant => "toggle dominant axis",
        }
    }
}

/// Calibration of one device: physical full scale, shaping, and mapping. Saved per vendor:product.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Calibration {
    /// Force at full deflection, N (the paper's "force-calibrated input devices", §6). Default 8 N.
    pub full_scale_force: f64,
    /// Torque at full deflection, N·m. Default 0.1 N·m.
    pub full_scale_torque: f64,
    /// Per body axis (fx, fy, fz, tx, ty, tz): fraction of full scale ignored around centre, 0..1.
    /// Default 0.05.
    pub deadzone: [f64; 6],
    /// Per body axis gain multiplier. Default 1.
    pub gain: [f64; 6],
    /// Response exponent, 1 (linear) to 3 (cubic): `out = in^curve` on the normalised deflection.
    /// Default 1.5.
    pub curve: f64,
    /// Only the largest of the six axes passes (helps moving along one axis at a time, §3.3).
    pub dominant: bool,
    /// Pass translation (forces). Default true.
    pub translation: bool,
    /// Pass rotation (torques). Default true.
    pub rotation: bool,
    /// Source of each body axis (fx, fy, fz, tx, ty, tz).
    pub map: [AxisMap; 6],
    /// Actions of buttons 1, 2, … Default: button 1 brake, button 2 next preset.
    pub buttons: Vec<ButtonAction>,
}

impl Default for Calibration {
    fn default() -> Self {
        let m = |source, invert| AxisMap { source, invert };
        Self {
            full_scale_force: 8.0,
            full_scale_torque: 0.1,
            deadzone: [0.05; 6],
            gain: [1.0; 6],
            curve: 1.5,
            dominant: false,
            translation: true,
            rotation: true,
            map: [m(0, false), m(2, true), m(1, false), m(3, false), m(5, true), m(4, false)],
            buttons: vec![ButtonAction::Brake, ButtonAction::NextPreset],
        }
    }
}

impl Calibration {
    /// Shapes normalised device axes (−1..=1 each, x y z rx ry rz) into a body-frame wrench.
    #[must_use]
    pub fn wrench(&self, device: [f64; 6]) -> Wrench {
        let mut body = [0.0; 6];
        for (i, m) in self.map.iter().enumerate() {
            let raw = device.get(m.source).copied().unwrap_or(0.0);
            let raw = if raw.is_finite() { raw.clamp(-1.0, 1.0) } else { 0.0 };
            let dz = self.deadzone[i].clamp(0.0, 0.99);
            let mag = ((raw.abs() - dz) / (1.0 - dz)).max(0.0);
            let shaped = mag.powf(self.curve.clamp(1.0, 3.0)) * raw.signum();
            body[i] = if m.invert { -shaped } else { shaped } * self.gain[i];
        }
        if !self.translation {
            body[..3].fill(0.0);
        }
        if !self.rotation {
            body[3..].fill(0.0);
        }
        if self.dominant {
            let biggest = (0..6).max_by(|&a, &b| body[a].abs().total_cmp(&body[b].abs())).unwrap_or(0);
            for (i, v) in body.iter_mut().enumerate() {
                if i != biggest {
                    *v = 0.0;
                }
            }
        }
        Wrench {
            force: DVec3::new(body[0], body[1], body[2]) * self.full_scale_force,
            torque: DVec3::new(body[3], body[4], body[5]) * self.full_scale_torque,
        }
    }

    /// The action of button `index` (0-based).
    #[must_use]
    pub fn button_action(&self, index: usize) -> ButtonAction {
        self.buttons.get(index).copied().unwrap_or_default()
    }
}

/// What pressing or releasing buttons asks the viewer to do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ButtonEvent {
    /// The action.
    pub action: ButtonAction,
    /// Pressed (true) or released.
    pub pressed: bool,
}

/// One connected 3D mouse: its latest axis values, buttons, layout and counters.
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceMouse {
    /// USB vendor id.
    pub vendor: u16,
    /// USB product id.
    pub product: u16,
    /// Axis value format.
    pub format: AxisFormat,
    /// Latest raw axes, device frame: x, y, z, rx, ry, rz.
    pub raw: [i32; 6],
    /// Latest button bitfield.
    pub buttons: u32,
    /// Layout learned from the reports.
    pub layout: Layout,
    /// Reports parsed.
    pub reports: u64,
    /// Reports ignored (unknown id or length).
    pub ignored: u64,
    /// The last reason a report was ignored.
    pub last_error: Option<ReportError>,
    /// Time of the first and latest report, s (for the report rate).
    times: Option<(f64, f64)>,
    /// The report ids its multi-axis collection declares; empty: any.
    pub report_ids: Vec<u8>,
}

impl SpaceMouse {
    /// A device with all axes centred.
    #[must_use]
    pub fn new(vendor: u16, product: u16, format: AxisFormat) -> Self {
        Self {
            vendor,
            product,
            format,
            raw: [0; 6],
            buttons: 0,
            layout: Layout::Unknown,
            reports: 0,
            ignored: 0,
            last_error: None,
            times: None,
            report_ids: Vec::new(),
        }
    }

    /// The settings key, `vvvv:pppp` in hex.
    #[must_use]
    pub fn key(&self) -> String {
        format!("{:04x}:{:04x}", self.vendor, self.product)
    }

    /// Feeds one input report received at `time_s`. Returns the button changes it caused; a bad
    /// report changes nothing and is counted.
    pub fn on_report(&mut self, id: u8, data: &[u8], time_s: f64, calibration: &Calibration) -> Vec<ButtonEvent> {
        if !self.report_ids.is_empty() && !self.report_ids.contains(&id) {
            self.ignored += 1;
            self.last_error = Some(ReportError::UnknownId(id));
            return Vec::new();
        }
        match parse_report(id, data, self.format) {
            Err(e) => {
                self.ignored += 1;
                self.last_error = Some(e);
                Vec::new()
            }
            Ok(report) => {
                self.reports += 1;
                if time_s.is_finite() {
                    self.times = Some(self.times.map_or((time_s, time_s), |(first, _)| (first, time_s)));
                }
                match report {
                    Report::Translation(t) => {
                        self.layout = Layout::Split;
                        self.raw[..3].copy_from_slice(&t);
                    }
                    Report::Rotation(r) => {
                        self.layout = Layout::Split;
                        self.raw[3..].copy_from_slice(&r);
                    }
                    Report::Motion(m) => {
                        self.layout = Layout::Combined;
                        self.raw = m;
                    }
                    Report::Buttons(b) => {
                        let changed = b ^ self.buttons;
                        self.buttons = b;
                        return (0..32)
                            .filter(|i| changed & (1 << i) != 0)
                            .map(|i| ButtonEvent { action: calibration.button_action(i), pressed: b & (1 << i) != 0 })
                            .filter(|e| e.action != ButtonAction::None)
                            .collect();
                    }
                }
                Vec::new()
            }
        }
    }

    /// The axes normalised to −1..=1 by the full scale (clamped: real devices exceed it).
    #[must_use]
    pub fn normalised(&self) -> [f64; 6] {
        let scale = f64::from(self.format.full_scale.max(1));
        self.raw.map(|v| (f64::from(v) / scale).clamp(-1.0, 1.0))
    }

    /// The body-frame wrench of the current deflection.
    #[must_use]
    pub fn wrench(&self, calibration: &Calibration) -> Wrench {
        calibration.wrench(self.normalised())
    }

    /// Whether a button whose action is `Brake` is held.
    #[must_use]
    pub fn brake(&self, calibration: &Calibration) -> bool {
        (0..32).any(|i| self.buttons & (1 << i) != 0 && calibration.button_action(i) == ButtonAction::Brake)
    }

    /// Reports per second since the first report.
    #[must_use]
    pub fn report_rate(&self) -> f64 {
        match self.times {
            Some((first, last)) if last > first => (self.reports.saturating_sub(1)) as f64 / (last - first),
            _ => 0.0,
        }
    }

    /// Centres the axes and releases the buttons (the page lost focus or the device went away).
    pub fn release(&mut self) {
        self.raw = [0; 6];
        self.buttons = 0;
    }
}
