//! One FMU instance: the importer's callbacks (copied), the logging switches, the state of the FMI
//! state machine and the co-simulation driver.

use super::description::LOG_CATEGORIES;
use super::states::State;
use super::types::{fmi2CallbackFunctions, fmi2Status};
use crate::cosim::Simulation;
use std::ffi::CString;
use std::path::PathBuf;

/// Index of a category in [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// logEvents
    Events = 0,
    /// logStatusWarning
    Warning = 1,
    /// logStatusDiscard
    Discard = 2,
    /// logStatusError
    Error = 3,
    /// logStatusFatal
    Fatal = 4,
    /// logModel
    Model = 5,
    /// logAll
    All = 6,
}

impl Category {
    /// The category of a message with this status.
    #[must_use]
    pub fn for_status(s: fmi2Status) -> Self {
        match s {
            fmi2Status::fmi2Warning => Self::Warning,
            fmi2Status::fmi2Discard => Self::Discard,
            fmi2Status::fmi2Error => Self::Error,
            fmi2Status::fmi2Fatal => Self::Fatal,
            _ => Self::All,
        }
    }
}

/// An FMU state handed to the importer by fmi2GetFMUstate.
pub type Snapshot = Box<Simulation>;

/// The instance behind an fmi2Component.
pub struct Instance {
    /// Instance name (copied).
    pub name: CString,
    /// The importer's callbacks (copied).
    pub callbacks: fmi2CallbackFunctions,
    /// fmi2Instantiate's loggingOn, changed by fmi2SetDebugLogging.
    pub logging_on: bool,
    /// Enabled categories, indexed by [`Category`].
    pub categories: [bool; LOG_CATEGORIES.len()],
    /// State of the FMI state machine.
    pub state: State,
    /// The co-simulation driver.
    pub sim: Simulation,
    /// Local directory of the resources, if a location was given.
    pub resources: Option<PathBuf>,
    /// Addresses of the FMU states this instance has handed out and not yet freed.
    pub snapshots: Vec<usize>,
    /// The status of the last doStep (for fmi2GetStatus(fmi2DoStepStatus)).
    pub last_step_status: fmi2Status,
}

impl Instance {
    /// Whether a message of `category` reaches the logger (non-OK statuses always do).
    #[must_use]
    pub fn enabled(&self, category: Category, status: fmi2Status) -> bool {
        if status != fmi2Status::fmi2OK {
            return true;
        }
        self.logging_on
            && (self.categories[category as usize] || self.categories[Category::All as usize])
    }

    /// Sends `message` to the importer's logger if the category is enabled: as `"%s"` + message so a
    /// `%` in it is never interpreted.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.enabled(category, status) {
            return;
        }
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let cat = LOG_CATEGORIES[category as usize].0;
        // interior NULs cannot cross the C boundary: replace them
        let msg = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        let cat = CString::new(cat).unwrap_or_default();
        // SAFETY: the logger is the importer's function of the standard's variadic signature; every
        // pointer passed is a valid NUL-terminated string that lives until the call returns, and the
        // format "%s" consumes exactly the one string argument passed.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}

/// Logs through the importer's logger before any instance exists (fmi2Instantiate failures).
pub fn log_without_instance(
    callbacks: &fmi2CallbackFunctions,
    name: &CString,
    status: fmi2Status,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let msg = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
    let cat =
        CString::new(LOG_CATEGORIES[Category::for_status(status) as usize].0).unwrap_or_default();
    // SAFETY: as in `Instance::log`.
    unsafe {
        logger(
            callbacks.componentEnvironment,
            name.as_ptr(),
            status,
            cat.as_ptr(),
            c"%s".as_ptr(),
            msg.as_ptr(),
        );
    }
}
