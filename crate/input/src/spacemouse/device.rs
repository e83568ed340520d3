//! A connected 3D mouse: the last value of every axis and button, and its wrench in the body frame.

use super::*;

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
