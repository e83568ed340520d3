//! A drive over time, the one type behind camsim's input rows (keyed by seconds), a lesson's
//! scripted input (seconds) and each layer of a take (physics steps): changes in order, each
//! holding from where it starts until the next; idle before the first.

use crate::state::Drive;

/// A drive that holds from `at` on (a time in seconds, or a step's index).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveChange<At> {
    /// Where it starts to hold.
    pub at: At,
    /// Force, torque and brake.
    pub drive: Drive,
}

/// Drives over time: changes by non-decreasing `at` (a later change at the same place wins).
#[derive(Clone, Debug, PartialEq)]
pub struct DriveTimeline<At> {
    /// The changes, in order.
    pub changes: Vec<DriveChange<At>>,
}

impl<At> Default for DriveTimeline<At> {
    fn default() -> Self {
        Self { changes: Vec::new() }
    }
}

impl<At: Copy + PartialOrd> DriveTimeline<At> {
    /// No changes: idle throughout.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The drive that holds at `at`: the last change at or before it, else idle.
    #[must_use]
    pub fn drive_at(&self, at: At) -> Drive {
        match self.changes.partition_point(|c| c.at <= at) {
            0 => Drive::IDLE,
            n => self.changes[n - 1].drive,
        }
    }

    /// The drive from `at` on is `drive`: a change is added only where it differs from what
    /// holds (so a recording keeps one change per change of input). `at` must not go back.
    pub fn record(&mut self, at: At, drive: Drive) {
        let holding = self.changes.last().map_or(Drive::IDLE, |c| c.drive);
        if drive != holding {
            self.changes.push(DriveChange { at, drive });
        }
    }

    /// Appends a change as it is (a document's, a CSV row's: kept even where it repeats).
    pub fn push(&mut self, at: At, drive: Drive) {
        self.changes.push(DriveChange { at, drive });
    }

    /// The last change, if any.
    #[must_use]
    pub fn last(&self) -> Option<&DriveChange<At>> {
        self.changes.last()
    }

    /// The first change, if any.
    #[must_use]
    pub fn first(&self) -> Option<&DriveChange<At>> {
        self.changes.first()
    }

    /// How many changes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.changes.len()
    }

    /// No changes at all.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.changes.is_empty()
    }

    /// The changes, in order.
    pub fn iter(&self) -> std::slice::Iter<'_, DriveChange<At>> {
        self.changes.iter()
    }
}

impl<'a, At> IntoIterator for &'a DriveTimeline<At> {
    type Item = &'a DriveChange<At>;
    type IntoIter = std::slice::Iter<'a, DriveChange<At>>;
    fn into_iter(self) -> Self::IntoIter {
        self.changes.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn push(x: f64) -> Drive {
        Drive::new(DVec3::new(x, 0.0, 0.0), DVec3::ZERO)
    }

    #[test]
    fn a_change_holds_until_the_next_and_idle_comes_before_the_first() {
        let mut t = DriveTimeline::new();
        t.push(1.0, push(1.0));
        t.push(2.0, push(2.0));
        assert_eq!(t.drive_at(0.5), Drive::IDLE);
        assert_eq!(t.drive_at(1.0), push(1.0), "a change holds from where it starts");
        assert_eq!(t.drive_at(1.999), push(1.0));
        assert_eq!(t.drive_at(2.0), push(2.0));
        assert_eq!(t.drive_at(1e9), push(2.0), "the last holds on");
    }

    #[test]
    fn a_later_change_at_the_same_place_wins() {
        // A zero-length segment of a script is skipped.
        let mut t = DriveTimeline::new();
        t.push(0_u64, push(1.0));
        t.push(0, push(2.0));
        assert_eq!(t.drive_at(0), push(2.0));
    }

    #[test]
    fn recording_keeps_one_change_per_change_of_input() {
        let mut t = DriveTimeline::new();
        for (k, x) in [(0_u64, 0.0), (1, 0.0), (2, 1.0), (3, 1.0), (4, 0.0)] {
            t.record(k, if x == 0.0 { Drive::IDLE } else { push(x) });
        }
        let at: Vec<u64> = t.iter().map(|c| c.at).collect();
        assert_eq!(at, [2, 4], "idle at the start is no change; a repeat is none either");
        assert_eq!(t.drive_at(3), push(1.0));
        assert_eq!(t.drive_at(4), Drive::IDLE);
    }
}
