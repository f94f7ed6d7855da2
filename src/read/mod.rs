//! Reading: the printed LaTeX is the input. Two layers, each a folder:
//! - `source`: the documents as files — Markdown and LaTeX displays, macros, `\input`, the
//!   origin map from the text read back to the author's files, and splicing a correction
//!   back; it splits a display into claims and steps.
//! - `math`: one side of a step as mathematics — lexing, parsing into a tree with source
//!   spans, binding each symbol through the notation (the base and its overlays), which alone
//!   decides what a printed symbol means.
//! `source` imports `math` (a display is lexed), never the reverse. Anything the notation
//! does not decide is a `ReadError` with its column, never a guess.

pub mod math;
pub mod source;

// The layers' modules by their short names, as the rest of the crate and the tests name them.
pub use math::{bind, define, expr, index, kinds, lex, load, notation, parse, rules, symbols, tree};
pub use source::{claims, document, latex, macros, manifest, origin, splice};

pub use document::{Claim, Document, Equation, Step};
pub use expr::{Expr, Kind};
pub use notation::{Notation, TensorKind};

/// A byte range in the source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Span {
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn join(self, o: Span) -> Span {
        Span { start: self.start.min(o.start), end: self.end.max(o.end) }
    }
}

/// Why a piece of printed LaTeX could not be read, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadError {
    pub span: Span,
    pub message: String,
}

impl ReadError {
    pub fn new(span: Span, message: impl Into<String>) -> Self {
        ReadError { span, message: message.into() }
    }

    /// "line L, column C: message" against the file the span points into.
    pub fn located(&self, file_text: &str) -> String {
        let (line, col) = line_col(file_text, self.span.start);
        format!("line {line}, column {col}: {}", self.message)
    }
}

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |k| k + 1);
    (line, text[line_start..offset].chars().count() + 1)
}
