//! The status of an FMI call and its accumulation over the parts of a call.
#![deny(unsafe_code)]

/// FMI 2.0 and 3.0 status (the same five values), ordered from best to worst (the order of
/// the C enums).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The worse of two statuses (status accumulation over the parts of a call).
    pub fn worst(self, other: Status) -> Status {
        self.max(other)
    }

    pub(super) fn category(self) -> &'static str {
        match self {
            Status::Ok => "logEvents",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        }
    }
}
