//! The FMI 2.0 Co-Simulation C ABI: the only module with `unsafe`, C types and FMI spellings.
//!
//! Every export in [`exports`] is a shim: it names its allowed-state mask from [`states`] and hands a
//! closure on the instance to [`boundary`], which does the NULL check, the state check, catches panics,
//! maps errors to statuses and logs through the importer's logger (always as `"%s"` + message).
//!
//! Conventions: out-parameters are written only on success; with `n == 0` no array pointer is touched;
//! every string from the importer is copied; no reference to importer memory is kept after a call.
//! After `fmi2Error` the instance is in the Error state (get functions, FMU-state restore, reset and
//! free remain); `fmi2Reset` recovers. A caught panic is `fmi2Fatal` and poisons the instance.
#![allow(unsafe_code)]

pub mod boundary;
pub mod description;
pub mod documentation;
pub mod exports;
pub mod instance;
pub mod package;
pub mod states;
pub mod types;
pub mod uri;
