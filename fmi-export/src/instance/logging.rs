//! Failures, the logger a host provides and the log categories.

use std::sync::{Arc, Mutex};

use crate::types::Fmi2Status;

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// fmi2Error, fmi2Discard or fmi2Fatal.
    pub status: Fmi2Status,
    /// What went wrong, expected versus actual.
    pub message: String,
}

impl Failure {
    /// An fmi2Error with a message.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Error,
            message: message.into(),
        }
    }

    /// An fmi2Discard with a message (the call did nothing; the state is unchanged).
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Discard,
            message: message.into(),
        }
    }
}

/// Result of an instance method: Ok carries fmi2OK or fmi2Warning.
pub type CallResult<T = ()> = Result<T, Failure>;

/// Where log messages go (the host's logger callback in the C layer).
pub trait Logger {
    /// Logs one message.
    fn log(&self, status: Fmi2Status, category: &str, message: &str);
}

/// A logger that drops every message (for in-process hosts that check statuses only).
pub struct Quiet;

impl Logger for Quiet {
    fn log(&self, _: Fmi2Status, _: &str, _: &str) {}
}

/// One logged message.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Its status.
    pub status: Fmi2Status,
    /// Its log category.
    pub category: String,
    /// Its text.
    pub message: String,
}

/// A logger that keeps every message, for in-process hosts and tests (clones share them).
#[derive(Debug, Clone, Default)]
pub struct Captured(Arc<Mutex<Vec<Entry>>>);

impl Captured {
    /// Every message so far.
    pub fn entries(&self) -> Vec<Entry> {
        self.0.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// The messages' texts, one a line.
    pub fn messages(&self) -> String {
        self.entries()
            .iter()
            .map(|e| e.message.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Logger for Captured {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        self.0
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(Entry {
                status,
                category: category.to_owned(),
                message: message.to_owned(),
            });
    }
}

/// The log categories of modelDescription.xml, with what each covers.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Informational messages: initialisation, steps, resets",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that return fmi2Discard (failed integration)",
    ),
    ("logStatusError", "Calls that return fmi2Error"),
    (
        "logStatusFatal",
        "Calls that return fmi2Fatal (a caught panic)",
    ),
    ("logAll", "All of the above"),
];

pub(super) fn category_of(status: Fmi2Status) -> &'static str {
    match status {
        Fmi2Status::Ok | Fmi2Status::Pending => "logEvents",
        Fmi2Status::Warning => "logStatusWarning",
        Fmi2Status::Discard => "logStatusDiscard",
        Fmi2Status::Error => "logStatusError",
        Fmi2Status::Fatal => "logStatusFatal",
    }
}

pub(super) fn category_bit(name: &str) -> Option<u32> {
    LOG_CATEGORIES[..LOG_CATEGORIES.len() - 1]
        .iter()
        .position(|(n, _)| *n == name)
        .map(|i| 1 << i)
}

pub(super) const ALL_CATEGORIES: u32 = (1 << (LOG_CATEGORIES.len() - 1)) - 1;
