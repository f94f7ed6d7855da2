//! derivcheck: checks the freeze-out normal derivation of a 2+1D SPH relativistic
//! hydrodynamics excerpt numerically. See README.md and ../shared/DESIGN.md.

pub mod catalogue;
pub mod check;
pub mod cli;
pub mod diff;
pub mod error;
pub mod model;
pub mod report;
pub mod study;
