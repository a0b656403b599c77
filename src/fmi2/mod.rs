//! FMI layer
pub mod description;
