//! The mathematics layer of reading: a side of a step as tokens (`lex`), a tree with source
//! spans (`parse`, `bind`, `index`, `define`), and the notation that decides every symbol
//! (`notation`, its layers `load`, the rules' names `rules`, the symbols a document defines
//! `symbols`). It knows nothing of files: it may be imported by `read::source` and by every
//! floor above `read` (check, report, cli), and imports only `crate::model` and
//! `crate::read`'s spans and errors.

pub mod bind;
pub mod define;
pub mod expr;
pub mod index;
pub mod kinds;
pub mod lex;
pub mod load;
pub mod notation;
pub mod parse;
pub mod rules;
pub mod symbols;
pub mod tree;

pub use crate::read::{ReadError, Span, line_col};
pub use expr::{Expr, Kind};
pub use notation::Notation;
