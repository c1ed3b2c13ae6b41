//! Viscosity models.

pub mod monaghan1992;
pub mod morris1997;
