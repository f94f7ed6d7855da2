//! derivcheck's tests, one module a theme, built as one test binary: every module links the
//! same library, and one binary compiles and links it once instead of once a file (a changed
//! line of src costs a mutation run ~2.5 s less a mutant). `cargo test` runs them all;
//! `cargo test --test suite tightness::` runs one module.

mod common;

mod agreement;
mod appendix;
mod bad_input;
mod behaviour;
mod commands;
mod derivations;
mod dimensions;
mod documents;
mod every_token;
mod extrapolation;
mod fidelity;
mod flows;
mod fuzz;
mod gubser;
mod html;
mod index_notation;
mod kernel;
mod latex;
mod layout;
mod links;
mod normal;
mod outside;
mod parser;
mod snapshots;
mod stability;
mod strict;
mod surface;
mod tightness;
mod verdicts;
mod vocabulary;
mod watch;
