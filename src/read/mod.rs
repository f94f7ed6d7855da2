//! Reading: the printed LaTeX is the input. `document` finds the displays of a Markdown or
//! LaTeX file and splits them into claims and steps; `lex` and `parse` turn one side of a
//! step into an expression tree with source spans, bound by the `notation` file, which
//! alone decides what each printed symbol means. Anything the notation does not decide is
//! a `ReadError` with its column, never a guess.

pub mod bind;
pub mod define;
pub mod document;
pub mod expr;
pub mod index;
pub mod latex;
pub mod lex;
pub mod load;
pub mod macros;
pub mod manifest;
pub mod notation;
pub mod origin;
pub mod parse;
pub mod rules;
pub mod splice;
pub mod symbols;
pub mod tree;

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
