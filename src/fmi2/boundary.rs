//! The one checked boundary every export goes through: NULL instance, state mask, panic capture,
//! status mapping and logging. Also the typed pointer helpers (STYLE rule 4).

use super::instance::{Category, Instance};
use super::states::State;
use super::types::{fmi2Component, fmi2Status, fmi2String};
use crate::cosim::CosimError;
use std::ffi::CStr;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// An error raised inside an export: its status and the message for the log.
#[derive(Debug)]
pub struct FmiError {
    /// fmi2Warning, fmi2Discard, fmi2Error or fmi2Fatal.
    pub status: fmi2Status,
    /// What happened (the function name is prefixed by the boundary).
    pub message: String,
}

impl FmiError {
    /// An fmi2Error with `message`.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: fmi2Status::fmi2Error,
            message: message.into(),
        }
    }
}

impl From<CosimError> for FmiError {
    fn from(e: CosimError) -> Self {
        let status = match e {
            CosimError::Advance(_) => fmi2Status::fmi2Discard,
            _ => fmi2Status::fmi2Error,
        };
        Self {
            status,
            message: e.to_string(),
        }
    }
}

/// Result of the body of an export.
pub type FmiResult = Result<fmi2Status, FmiError>;

/// Runs `body` on the instance behind `c` if its state is in `mask`.
pub fn with_instance(
    c: fmi2Component,
    function: &'static str,
    mask: u32,
    body: impl FnOnce(&mut Instance) -> FmiResult,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status::fmi2Error;
    }
    // SAFETY: a non-NULL fmi2Component is, by the standard's contract, a pointer returned by our
    // fmi2Instantiate (Box<Instance>::into_raw) and not yet freed; the importer does not call one
    // instance from two threads at once.
    let inst = unsafe { &mut *c.cast::<Instance>() };
    if inst.state as u32 & mask == 0 {
        let status = if inst.state == State::Fatal {
            fmi2Status::fmi2Fatal
        } else {
            fmi2Status::fmi2Error
        };
        inst.log(
            status,
            Category::for_status(status),
            &format!(
                "{function}: illegal call sequence (state {})",
                inst.state.name()
            ),
        );
        return status;
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            inst.log(
                e.status,
                Category::for_status(e.status),
                &format!("{function}: {}", e.message),
            );
            match e.status {
                fmi2Status::fmi2Error => inst.state = State::Error,
                fmi2Status::fmi2Fatal => inst.state = State::Fatal,
                _ => {}
            }
            e.status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            inst.state = State::Fatal;
            inst.log(
                fmi2Status::fmi2Fatal,
                Category::Fatal,
                &format!("{function}: internal error ({what}); the instance is unusable, free it"),
            );
            fmi2Status::fmi2Fatal
        }
    }
}

/// Runs a function that has no instance argument, catching panics.
pub fn guard<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// The importer's array of `n` elements as a slice (empty for n == 0 without touching `p`).
///
/// # Errors
/// An fmi2Error when `p` is NULL and `n > 0`.
pub(crate) fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], FmiError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(FmiError::error(format!("{what} is NULL with {n} elements")));
    }
    // SAFETY: the standard requires `p` to point at `n` valid elements for the duration of the call;
    // the slice does not outlive it.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// The importer's output array of `n` elements (empty for n == 0 without touching `p`).
///
/// # Errors
/// An fmi2Error when `p` is NULL and `n > 0`.
pub(crate) fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], FmiError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(FmiError::error(format!("{what} is NULL with {n} elements")));
    }
    // SAFETY: as in `slice`, with exclusive access to the output array during the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// Writes an out-parameter.
///
/// # Errors
/// An fmi2Error when `p` is NULL.
pub(crate) fn write<T>(p: *mut T, value: T, what: &str) -> Result<(), FmiError> {
    if p.is_null() {
        return Err(FmiError::error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL out-parameter of the standard's type, valid for writes during the call.
    unsafe { p.write(value) };
    Ok(())
}

/// Copies a C string from the importer (None for NULL).
#[must_use]
pub(crate) fn string(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: a non-NULL fmi2String is a NUL-terminated string valid during the call; it is copied.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
