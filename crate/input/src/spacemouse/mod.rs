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

mod calibration;
mod device;

pub use self::calibration::{AxisMap, ButtonAction, Calibration, DeviceAxis};
pub use self::device::{ButtonEvent, SpaceMouse};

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
