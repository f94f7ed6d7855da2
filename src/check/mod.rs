//! Checking: agreement of the derivative paths, and the catalogue's verdicts.
pub mod agreement;
pub mod sampling;
