//! Where the session keeps what outlives a page load (saved sets, device calibrations, the last
//! parameters): `localStorage` in the browser, memory in tests. One trait per browser service, so
//! the core has no web dependency.

use std::cell::RefCell;
use std::collections::BTreeMap;

/// Keys the session stores under.
pub mod keys {
    /// The last share fragment (parameters, gains, scene), restored on the next visit.
    pub const LAST: &str = "physcam.last";
    /// Saved parameter sets, a JSON object name → document.
    pub const SETS: &str = "physcam.sets";
    /// Per-device calibrations, a JSON object `vendor:product` → calibration.
    pub const DEVICES: &str = "physcam.devices";
    /// The phone motion source's calibration, a JSON `MotionCalibration`.
    pub const MOTION: &str = "physcam.motion";
    /// The user's viewpoint bookmarks, a JSON object scene name → list of viewpoints.
    pub const VIEWPOINTS: &str = "physcam.viewpoints";
}

/// A string key-value store that may be unavailable (private mode, quota): writes are best effort.
pub trait Storage {
    /// The value stored under `key`.
    fn get(&self, key: &str) -> Option<String>;
    /// Stores `value` under `key`; failures are ignored.
    fn set(&self, key: &str, value: &str);
}

/// A store in memory (tests, native builds).
#[derive(Debug, Default)]
pub struct MemoryStorage(RefCell<BTreeMap<String, String>>);

impl Storage for MemoryStorage {
    fn get(&self, key: &str) -> Option<String> {
        self.0.borrow().get(key).cloned()
    }
    fn set(&self, key: &str, value: &str) {
        self.0.borrow_mut().insert(key.to_owned(), value.to_owned());
    }
}
