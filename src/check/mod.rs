//! Checking: agreement of the derivative paths, and the catalogue's verdicts.
pub mod agreement;
pub mod diagnosis;
pub mod gate;
pub mod lines;
pub mod normal_checks;
pub mod samples;
pub mod sampling;
pub mod shrink;
pub mod verify;
