//! FlexTrip: an FMI 2.0 Co-Simulation model of the rigid-flexible trip mechanism of a moulded-case
//! low-voltage circuit breaker (MCCB).
//!
//! Layers (dependencies point downwards only, DESIGN section 3):
//! - [`fmi2`]: the C ABI, the only module with `unsafe`;
//! - [`cosim`]: the doStep driver, FMU state snapshots and their portable serialization;
//! - [`breaker`]: the MCCB model, its variable table and settings calibration;
//! - [`mbd`]: planar rigid-flexible multibody engine;
//! - [`flex`]: beam finite elements, Craig-Bampton reduction, floating-frame reduced bodies;
//! - [`physics`]: thermal network, magnetic release, electrodynamic forces, contact resistance, arc;
//! - [`math`]: shared aliases and small numerical helpers.
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod breaker;
pub mod cosim;
pub mod flex;
pub mod fmi2;
pub mod math;
pub mod mbd;
pub mod physics;
