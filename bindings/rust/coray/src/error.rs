//! `Status` (every `CorayStatus`) and `Error` (a status plus `coray_last_error()`).

use std::ffi::CStr;
use std::fmt;

use coray_sys as sys;

/// The status of a coray call: every `CorayStatus` value of `coray.h`.
///
/// New codes may be added by newer libraries; they arrive as [`Status::Unknown`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `CORAY_OK`
    Ok,
    /// `CORAY_ERROR_INVALID_ARGUMENT`: a NULL, dead or wrong-type handle, a bad value.
    InvalidArgument,
    /// `CORAY_ERROR_INVALID_OPERATION`: right arguments, wrong state (query before commit).
    InvalidOperation,
    /// `CORAY_ERROR_OUT_OF_MEMORY`
    OutOfMemory,
    /// `CORAY_ERROR_UNSUPPORTED`: e.g. an ISA this CPU or build lacks.
    Unsupported,
    /// `CORAY_ERROR_IO`
    Io,
    /// `CORAY_ERROR_PARSE`
    Parse,
    /// `CORAY_ERROR_CANCELLED`: a progress callback asked to stop.
    Cancelled,
    /// `CORAY_ERROR_INTERNAL`: a bug in coray.
    Internal,
    /// A value this binding does not know.
    Unknown(u32),
}

impl Status {
    /// The status of a raw `CorayStatus` value.
    pub fn from_raw(raw: sys::CorayStatus) -> Status {
        match raw {
            sys::CORAY_OK => Status::Ok,
            sys::CORAY_ERROR_INVALID_ARGUMENT => Status::InvalidArgument,
            sys::CORAY_ERROR_INVALID_OPERATION => Status::InvalidOperation,
            sys::CORAY_ERROR_OUT_OF_MEMORY => Status::OutOfMemory,
            sys::CORAY_ERROR_UNSUPPORTED => Status::Unsupported,
            sys::CORAY_ERROR_IO => Status::Io,
            sys::CORAY_ERROR_PARSE => Status::Parse,
            sys::CORAY_ERROR_CANCELLED => Status::Cancelled,
            sys::CORAY_ERROR_INTERNAL => Status::Internal,
            other => Status::Unknown(other),
        }
    }

    /// The raw `CorayStatus` value.
    pub fn to_raw(self) -> sys::CorayStatus {
        match self {
            Status::Ok => sys::CORAY_OK,
            Status::InvalidArgument => sys::CORAY_ERROR_INVALID_ARGUMENT,
            Status::InvalidOperation => sys::CORAY_ERROR_INVALID_OPERATION,
            Status::OutOfMemory => sys::CORAY_ERROR_OUT_OF_MEMORY,
            Status::Unsupported => sys::CORAY_ERROR_UNSUPPORTED,
            Status::Io => sys::CORAY_ERROR_IO,
            Status::Parse => sys::CORAY_ERROR_PARSE,
            Status::Cancelled => sys::CORAY_ERROR_CANCELLED,
            Status::Internal => sys::CORAY_ERROR_INTERNAL,
            Status::Unknown(raw) => raw,
        }
    }

    /// The enumerator's name as the C API spells it, e.g. `"CORAY_ERROR_PARSE"`
    /// (`coray_status_name`; `"CORAY_STATUS_UNKNOWN"` for unknown values).
    ///
    /// ```
    /// assert_eq!(coray::Status::Parse.name(), "CORAY_ERROR_PARSE");
    /// assert_eq!(coray::Status::from_name("CORAY_OK"), Some(coray::Status::Ok));
    /// ```
    pub fn name(self) -> &'static str {
        // SAFETY: coray_status_name accepts any value and returns a static string.
        let name = unsafe { CStr::from_ptr(sys::coray_status_name(self.to_raw())) };
        name.to_str().unwrap_or("CORAY_STATUS_UNKNOWN")
    }

    /// The status whose C enumerator name is `name`, if any.
    pub fn from_name(name: &str) -> Option<Status> {
        (0..=8).map(Status::from_raw).find(|s| s.name() == name)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error of a failing coray call: its [`Status`] and the message that
/// `coray_last_error()` gave right after it (naming the argument and the value).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    status: Status,
    message: String,
}

/// `std::result::Result` with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An error made on the Rust side (e.g. slices of different lengths).
    pub fn new(status: Status, message: impl Into<String>) -> Error {
        Error { status, message: message.into() }
    }

    /// The status of the failing call.
    pub fn status(&self) -> Status {
        self.status
    }

    /// The message of the failing call.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.message.is_empty() {
            write!(f, "{}", self.status)
        } else {
            write!(f, "{}: {}", self.status, self.message)
        }
    }
}

impl std::error::Error for Error {}

/// This thread's `coray_last_error()`, copied.
pub(crate) fn last_error_message() -> String {
    // SAFETY: coray_last_error never returns NULL; the string is valid until the
    // next failing call on this thread, and we copy it at once.
    unsafe {
        let p = sys::coray_last_error();
        if p.is_null() {
            String::new()
        } else {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        }
    }
}

/// `Ok(())` for `CORAY_OK`, else an [`Error`] with this thread's last message.
/// Call it directly after the C call, on the same thread.
pub(crate) fn check(raw: sys::CorayStatus) -> Result<()> {
    if raw == sys::CORAY_OK {
        Ok(())
    } else {
        Err(Error { status: Status::from_raw(raw), message: last_error_message() })
    }
}
