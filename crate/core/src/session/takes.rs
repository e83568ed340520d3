//! The takes sub-state: the current take (the last recorded, opened or re-recorded), the timeline
//! it plays on, and which takes the shell has been handed to keep.

use physcam_dynamics::take::Take;

use crate::playback::Playback;

/// The takes of a session.
#[derive(Default)]
pub struct Takes {
    current: Option<Take>,
    /// Bumped whenever `current` changes (the page waits on it).
    serial: u64,
    pub(crate) playback: Option<Playback>,
    /// Takes recorded this session (their default names count them).
    recorded: u32,
    /// The serial of the last take handed to the shell to keep.
    kept: Option<u64>,
}

impl Takes {
    /// The current take: the last recorded, opened or re-recorded.
    #[must_use]
    pub fn current(&self) -> Option<&Take> {
        self.current.as_ref()
    }

    /// A number that changes whenever the current take does.
    #[must_use]
    pub fn serial(&self) -> u64 {
        self.serial
    }

    /// The timeline, when a take is on it.
    #[must_use]
    pub fn playback(&self) -> Option<&Playback> {
        self.playback.as_ref()
    }

    /// The timeline, to pause, loop or change speed.
    pub fn playback_mut(&mut self) -> Option<&mut Playback> {
        self.playback.as_mut()
    }

    /// Whether the current take is among those kept (it was finished here, or kept by hand).
    #[must_use]
    pub fn current_is_kept(&self) -> bool {
        self.current.is_some() && self.kept == Some(self.serial)
    }

    /// Notes that the current take was kept.
    pub fn mark_kept(&mut self) {
        if self.current.is_some() {
            self.kept = Some(self.serial);
        }
    }

    pub(crate) fn set(&mut self, take: Take) {
        self.current = Some(take);
        self.serial += 1;
    }

    /// The name of the next take recorded.
    pub(crate) fn next_name(&mut self) -> String {
        self.recorded += 1;
        format!("take {}", self.recorded)
    }
}
