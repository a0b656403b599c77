//! The Model Exchange functions: exported because the standard's 44 must be, but FlexTrip is a
//! Co-Simulation FMU, so each returns fmi2Error with a log line.

use crate::fmi2::boundary::{FmiError, with_instance};
use crate::fmi2::states::mask;
use crate::fmi2::types::*;
use std::os::raw::c_void;

fn not_me(c: fmi2Component, function: &'static str) -> fmi2Status {
    with_instance(c, function, mask::MODEL_EXCHANGE, |_| {
        Err(FmiError::error(
            "FlexTrip implements Co-Simulation only; this is a Model Exchange function",
        ))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    not_me(c, "fmi2EnterEventMode")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, _info: *mut c_void) -> fmi2Status {
    not_me(c, "fmi2NewDiscreteStates")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    not_me(c, "fmi2EnterContinuousTimeMode")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_prior: fmi2Boolean,
    _enter_event_mode: *mut fmi2Boolean,
    _terminate: *mut fmi2Boolean,
) -> fmi2Status {
    not_me(c, "fmi2CompletedIntegratorStep")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    not_me(c, "fmi2SetTime")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _n: usize,
) -> fmi2Status {
    not_me(c, "fmi2SetContinuousStates")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _dx: *mut fmi2Real,
    _n: usize,
) -> fmi2Status {
    not_me(c, "fmi2GetDerivatives")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _z: *mut fmi2Real,
    _n: usize,
) -> fmi2Status {
    not_me(c, "fmi2GetEventIndicators")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _n: usize,
) -> fmi2Status {
    not_me(c, "fmi2GetContinuousStates")
}
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _n: usize,
) -> fmi2Status {
    not_me(c, "fmi2GetNominalsOfContinuousStates")
}
