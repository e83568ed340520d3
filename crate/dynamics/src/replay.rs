//! Recorded input streams: time-stamped drives, their CSV form, and replaying them.
//!
//! The browser viewer records what its input sources produced at each physics step; `camsim`
//! replays the same stream through the same [`crate::step`], so both give the same path.
//!
//! CSV: header `t,fx,fy,fz,tx,ty,tz` with an optional eighth column `brake` (0 or 1). Force in N and
//! torque in N·m, body frame. Each row holds from its `t` until the next row's `t`; the last row's
//! `t` is the end of the run and its values are not used.

use std::fmt;

use glam::DVec3;

use crate::field::DistanceField;
use crate::params::Params;
use crate::state::{CameraState, Drive};
use crate::step::PreparedStep;
use crate::timeline::{DriveChange, DriveTimeline};

/// One row of an input stream: the drive that holds from `at` (s) until the next row.
pub type InputRow = DriveChange<f64>;

/// An input stream: its rows, the last row's time the end of the run.
pub type InputStream = DriveTimeline<f64>;

/// A CSV input stream that could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StreamError {
    /// 1-based line number; 0 for the file as a whole.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for StreamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 { write!(f, "{}", self.message) } else { write!(f, "line {}: {}", self.line, self.message) }
    }
}

impl std::error::Error for StreamError {}

/// The CSV header without and with the brake column.
pub const HEADER: &str = "t,fx,fy,fz,tx,ty,tz";
/// The CSV header of a stream that records the brake.
pub const HEADER_WITH_BRAKE: &str = "t,fx,fy,fz,tx,ty,tz,brake";

/// Reads an input stream from CSV text.
///
/// # Errors
/// A missing or wrong header, a row with the wrong number of fields, a field that is not a finite
/// number, a negative time, times that go backwards, or no rows at all.
pub fn parse_csv(text: &str) -> Result<InputStream, StreamError> {
    // Lone CR line ends (old Mac files) count as line ends too.
    let text: std::borrow::Cow<'_, str> =
        if text.contains('\r') { text.replace("\r\n", "\n").replace('\r', "\n").into() } else { text.into() };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(StreamError { line: 0, message: format!("empty input; expected the header `{HEADER}`") });
    };
    let header = header.trim().trim_start_matches('\u{feff}').replace(' ', "");
    let columns = match header.as_str() {
        HEADER => 7,
        HEADER_WITH_BRAKE => 8,
        _ => {
            return Err(StreamError {
                line: 1,
                message: format!("expected the header `{HEADER}` (optionally `,brake`), got {}", crate::quote::quote(&header)),
            });
        }
    };
    let mut rows = InputStream::new();
    for (index, line) in lines {
        let line_no = index + 1;
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns {
            return Err(StreamError { line: line_no, message: format!("expected {columns} fields, got {}", fields.len()) });
        }
        let mut v = [0.0; 8];
        for (i, field) in fields.iter().enumerate() {
            let name = HEADER_WITH_BRAKE.split(',').nth(i).unwrap_or("?");
            v[i] = field.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| StreamError {
                line: line_no,
                message: format!("`{name}` is not a finite number: {}", crate::quote::quote(field)),
            })?;
        }
        if let Some(i) = (1..7).find(|&i| v[i].abs() > crate::MAX_DRIVE) {
            let name = HEADER_WITH_BRAKE.split(',').nth(i).unwrap_or("?");
            let unit = if i < 4 { "N" } else { "N·m" };
            return Err(StreamError {
                line: line_no,
                message: format!("`{name}` must be within ±{} {unit} (the largest input physcam applies), got {}", crate::MAX_DRIVE, v[i]),
            });
        }
        if v[0] < 0.0 {
            return Err(StreamError { line: line_no, message: format!("time must not be negative, got {}", v[0]) });
        }
        if let Some(prev) = rows.last()
            && v[0] < prev.at
        {
            return Err(StreamError { line: line_no, message: format!("time goes backwards: {} after {}", v[0], prev.at) });
        }
        let drive = Drive::new(DVec3::new(v[1], v[2], v[3]), DVec3::new(v[4], v[5], v[6]));
        rows.push(v[0], Drive { brake: v[7] != 0.0, ..drive });
    }
    if rows.is_empty() {
        return Err(StreamError { line: 0, message: "no input rows after the header; the last row's t is the end of the run".into() });
    }
    Ok(rows)
}

/// Writes an input stream as CSV (with the brake column).
#[must_use]
pub fn to_csv(rows: &InputStream) -> String {
    let mut out = String::from(HEADER_WITH_BRAKE);
    out.push('\n');
    for r in rows {
        let (f, t) = (r.drive.wrench.force, r.drive.wrench.torque);
        out.push_str(&format!("{},{},{},{},{},{},{},{}\n", r.at, f.x, f.y, f.z, t.x, t.y, t.z, u8::from(r.drive.brake)));
    }
    out
}

/// Replays `rows` from `start` with physics steps of at most `dt` seconds, calling `output` at
/// t = start time, every `every` seconds (`None`: after every step), and at the end.
///
/// The stable integrator's steps end exactly on row boundaries and output times: between two such
/// events the interval is split into equal steps no longer than `dt`. With `every` a multiple of
/// `dt` and rows on step boundaries (as the viewer records them) every step is exactly `dt`.
///
/// The paper's integrator (eq. B3) depends on its Δt, so a split step would change the path: with
/// it every step is exactly `dt`, a row takes effect at the first step that starts at or after its
/// time, output comes at the first step end at or after each multiple of `every`, and the run ends
/// at the first step end at or after the last row's time.
pub fn replay(
    params: &Params,
    rows: &InputStream,
    start: CameraState,
    dt: f64,
    every: Option<f64>,
    scene: &dyn DistanceField,
    mut output: impl FnMut(&CameraState),
) -> CameraState {
    if params.integrator == crate::params::Integrator::Paper {
        return replay_fixed(params, rows, start, dt, every, scene, output);
    }
    let end = rows.last().map_or(0.0, |r| r.at);
    // Event times closer than this are one event.
    let tol = 1e-12 * end.max(1.0);
    let mut state = start;
    state.time = 0.0;
    output(&state);
    let mut t = 0.0;
    let mut prepared = PreparedStep::new(params, dt);
    // The next row and output times are found as the run goes (not collected first), so a long run
    // with many outputs needs no memory for them.
    let mut next_row = 0;
    while t < end - tol {
        while next_row < rows.len() && rows.changes[next_row].at <= t + tol {
            next_row += 1;
        }
        let row_time = rows.changes.get(next_row).map_or(end, |r| r.at).min(end);
        let output_time = every.map_or(end, |e| ((((t + tol) / e).floor() + 1.0) * e).min(end));
        let event = if end - row_time.min(output_time) <= tol { end } else { row_time.min(output_time) };
        let span = event - t;
        let n = (span / dt - 1e-9).ceil().max(1.0);
        let h = span / n;
        if prepared.dt() != h {
            prepared = PreparedStep::new(params, h);
        }
        for k in 0..n as u64 {
            let t0 = t + k as f64 * h;
            prepared.step_in_place(&mut state, &rows.drive_at(t0 + 1e-12 * h), scene);
            if every.is_none() && (k + 1) < n as u64 {
                output(&state);
            }
        }
        t = event;
        state.time = event;
        let on_output = every.is_none_or(|e| ((event / e) - (event / e).round()).abs() < 1e-9 || event == end);
        if on_output {
            output(&state);
        }
    }
    state
}

/// How many physics steps and output rows [`replay`] of `rows` with `dt` and `every` takes, about
/// (within the number of rows): for refusing runs beyond a limit before starting them.
#[must_use]
pub fn size(params: &Params, rows: &InputStream, dt: f64, every: Option<f64>) -> (f64, f64) {
    let end = rows.last().map_or(0.0, |r| r.at);
    let splits = if params.integrator == crate::params::Integrator::Paper { 0.0 } else { rows.len() as f64 };
    let steps = (end / dt).ceil() + splits;
    let outputs = every.map_or(steps, |e| (end / e).ceil()) + 2.0;
    (steps, outputs)
}

/// [`replay`] in steps of exactly `dt` (the paper's integrator).
fn replay_fixed(
    params: &Params,
    rows: &InputStream,
    start: CameraState,
    dt: f64,
    every: Option<f64>,
    scene: &dyn DistanceField,
    mut output: impl FnMut(&CameraState),
) -> CameraState {
    let end = rows.last().map_or(0.0, |r| r.at);
    // Step times are k·dt; a row or output time within a billionth of a step of one counts as on it.
    let slack = 1e-9 * dt;
    let steps = ((end - slack) / dt).ceil().max(0.0) as u64;
    let prepared = PreparedStep::new(params, dt);
    let mut state = start;
    state.time = 0.0;
    output(&state);
    let mut next_output = every.unwrap_or(0.0);
    for k in 0..steps {
        let t0 = k as f64 * dt;
        prepared.step_in_place(&mut state, &rows.drive_at(t0 + slack), scene);
        state.time = (k + 1) as f64 * dt;
        let due = match every {
            None => true,
            Some(e) => {
                let due = state.time >= next_output - slack;
                if due {
                    next_output = (((state.time + slack) / e).floor() + 1.0) * e;
                }
                due
            }
        };
        if due || k + 1 == steps {
            output(&state);
        }
    }
    state
}
