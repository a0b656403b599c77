//! The 44 exported functions of the FMI 2.0 standard, grouped as the standard groups them. Each is
//! a shim into [`super::boundary::with_instance`]; `signatures` checks every one at compile time
//! against the function types of fmi2FunctionTypes.h.

mod common;
mod cosimulation;
mod fmu_state;
mod model_exchange;
mod signatures;
mod values;
