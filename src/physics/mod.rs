//! Electro-thermal-magnetic physics of the pole, as plain functions and small value types (paper
//! Section 4, Eqs. (10)-(16); DESIGN 5.3-5.6). Nothing here knows about FMI, time stepping or the
//! mechanism: the breaker model composes these pieces.

pub mod arc;
pub mod bimetal;
pub mod contact;
pub mod lorentz;
pub mod magnetic;
pub mod thermal;
