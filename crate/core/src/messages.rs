//! Messages shown over the view for a while, and the log `window.physcam.messages()` reads.

use std::collections::VecDeque;

/// How serious a message is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Information.
    Info,
    /// Something went wrong; the app carries on.
    Error,
}

impl Level {
    /// The name the page API uses: `info` or `error`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Info => "info",
            Self::Error => "error",
        }
    }

    /// How long a message of this level stays over the view, s: errors stay longer.
    #[must_use]
    pub fn shown_for_s(self) -> f64 {
        match self {
            Self::Info => 4.0,
            Self::Error => 10.0,
        }
    }
}

/// One message.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// Text; its first sentence says what happened.
    pub text: String,
    /// Severity.
    pub level: Level,
    /// When it was posted (the session's clock, s).
    pub at: f64,
}

/// The recent messages: the last [`Messages::KEPT`] for the API, of which the newest few are shown.
#[derive(Clone, Debug, Default)]
pub struct Messages {
    log: VecDeque<Message>,
    posted: u64,
}

impl Messages {
    /// How many messages the log keeps.
    pub const KEPT: usize = 50;
    /// How many are shown over the view at once.
    pub const SHOWN: usize = 6;

    /// Adds a message posted at `at`.
    pub fn post(&mut self, level: Level, text: String, at: f64) {
        self.log.push_back(Message { text, level, at });
        self.posted += 1;
        while self.log.len() > Self::KEPT {
            self.log.pop_front();
        }
    }

    /// Every kept message, oldest first.
    pub fn all(&self) -> impl Iterator<Item = &Message> {
        self.log.iter()
    }

    /// The messages to show at time `now`: at most [`Messages::SHOWN`], each for its level's time.
    pub fn shown(&self, now: f64) -> impl Iterator<Item = &Message> {
        let first = self.log.len().saturating_sub(Self::SHOWN);
        self.log.iter().skip(first).filter(move |m| now - m.at < m.level.shown_for_s())
    }

    /// How many messages were ever posted (changes whenever a message is added).
    #[must_use]
    pub fn posted(&self) -> u64 {
        self.posted
    }
}
