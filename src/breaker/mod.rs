//! The MCCB model: parameters, the electro-thermal pole, the settings calibration, the model state and
//! its advance, and the FMI variable table.

pub mod calibration;
pub mod mechanism;
pub mod model;
pub mod params;
pub mod pole;
pub mod variables;

pub use model::{
    AdvanceError, Breaker, BuildError, Event, RELEASE_CHECK_FIRST_CYCLE, RELEASE_CHECK_MULTIPLE,
    RELEASE_CHECK_SPAN, RELEASE_CHECK_STEP, State, TripCause,
};
pub use params::Params;
