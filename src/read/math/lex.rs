//! Tokens of the declared LaTeX subset, each with its byte span in the display's source,
//! so that every error and every proposed edit points at a column of the printed text.

use crate::read::{ReadError, Span};

#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// `\name` (letters only).
    Cmd(String),
    /// One letter or one non-command character that names something (`x`, `T`, `*`).
    Letter(char),
    Num(f64),
    LBrace,
    RBrace,
    Caret,
    Under,
    LParen,
    RParen,
    LBrack,
    RBrack,
    /// `\{` and `\}`.
    LCurly,
    RCurly,
    Bar,
    Plus,
    Minus,
    Eq,
    /// `\equiv`, `:=` or `\coloneqq`: the left side is defined by the right.
    Define,
    Comma,
    Dot,
    Amp,
    Slash,
    /// `\\`, a row break.
    Newline,
    /// Words: `\text{…}`, `\textrm{…}`, `\operatorname{…}`, or `\mathrm{…}` of two letters or
    /// more (`\mathrm{d}` stays the derivative's d). Read only where a display's grammar says.
    Text(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    pub tok: Tok,
    pub span: Span,
}

/// Spacing commands carry no meaning.
const SPACING: [&str; 3] = ["nonumber", "displaystyle", "notag"];

/// The size commands of a bracket (`\big(` … `\big)`, with their l, r, m forms).
const SIZES: [&str; 16] = [
    "big", "Big", "bigg", "Bigg", "bigl", "Bigl", "biggl", "Biggl", "bigr", "Bigr", "biggr", "Biggr", "bigm", "Bigm",
    "biggm", "Biggm",
];

pub fn lex(src: &str, base: usize) -> Result<Vec<Token>, ReadError> {
    let bytes = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = src[i..].chars().next().expect("in bounds");
        let start = i;
        let one = |t: Tok| Token { tok: t, span: Span { start: base + start, end: base + start + c.len_utf8() } };
        match c {
            ' ' | '\t' | '\n' | '\r' => {
                i += 1;
                continue;
            }
            '\\' => {
                let rest = &src[i + 1..];
                let name: String = rest.chars().take_while(|ch| ch.is_ascii_alphabetic()).collect();
                if name.is_empty() {
                    let next = rest.chars().next();
                    let (tok, len) = match next {
                        Some('\\') => (Some(Tok::Newline), 2),
                        Some('{') => (Some(Tok::LCurly), 2),
                        Some('}') => (Some(Tok::RCurly), 2),
                        Some(',') | Some(';') | Some('!') | Some(' ') | Some(':') => (None, 2),
                        Some('|') => (Some(Tok::Bar), 2),
                        _ => {
                            return Err(ReadError::new(
                                Span { start: base + i, end: base + i + 1 + next.map_or(0, |c| c.len_utf8()) },
                                "a backslash that starts no command this notation reads",
                            ));
                        }
                    };
                    if let Some(t) = tok {
                        out.push(Token { tok: t, span: Span { start: base + i, end: base + i + len } });
                    }
                    i += len;
                    continue;
                }
                let end = i + 1 + name.len();
                // `\label{…}` and `\tag{…}` name the display; their text is no mathematics.
                if (name == "label" || name == "tag") && src[end..].starts_with('{') {
                    let close = src[end..].find('}').map_or(src.len(), |k| end + k + 1);
                    i = close;
                    continue;
                }
                // `\big(`, `\Bigl[`, `\biggr)`, …: the size of the bracket that follows, no
                // mathematics of its own.
                if SIZES.contains(&name.as_str()) {
                    let next = src[end..].trim_start();
                    let bracket = next.starts_with(['(', ')', '[', ']', '|'])
                        || next.starts_with("\\{")
                        || next.starts_with("\\}")
                        || next.starts_with("\\|");
                    if !bracket {
                        return Err(ReadError::new(
                            Span { start: base + i, end: base + end },
                            format!("`\\{name}` sizes a bracket, and no bracket follows it"),
                        ));
                    }
                    i = end;
                    continue;
                }
                // Words in a display: kept as one token, for the display's grammar to place.
                let words = ["text", "textrm", "textnormal", "operatorname", "mathrm"].contains(&name.as_str());
                let close = if words && src[end..].starts_with('{') { src[end..].find('}') } else { None };
                if let Some(c) = close.map(|k| end + k) {
                    let w = &src[end + 1..c];
                    // `\mathrm` is a word only of two letters or more (`\mathrm{d}` is the d of a derivative).
                    let word = name != "mathrm"
                        || (w.trim().chars().count() != 1 && w.chars().all(|ch| ch.is_ascii_alphabetic()));
                    if word {
                        out.push(Token {
                            tok: Tok::Text(w.to_string()),
                            span: Span { start: base + i, end: base + c + 1 },
                        });
                        i = c + 1;
                        continue;
                    }
                }
                let span = Span { start: base + i, end: base + end };
                if name == "equiv" || name == "coloneqq" {
                    out.push(Token { tok: Tok::Define, span });
                } else if !SPACING.contains(&name.as_str()) {
                    out.push(Token { tok: Tok::Cmd(name), span });
                }
                i = end;
                continue;
            }
            '0'..='9' => {
                let mut j = i;
                while j < bytes.len() && (bytes[j].is_ascii_digit() || bytes[j] == b'.') {
                    j += 1;
                }
                // A trailing '.' ends a sentence ("… W(|r − r_α|).") rather than a number.
                let mut text = &src[i..j];
                if text.ends_with('.') {
                    text = &text[..text.len() - 1];
                }
                let value: f64 = text.parse().map_err(|_| {
                    ReadError::new(Span { start: base + i, end: base + j }, format!("`{text}` is not a number"))
                })?;
                out.push(Token { tok: Tok::Num(value), span: Span { start: base + i, end: base + i + text.len() } });
                i += text.len();
                continue;
            }
            '{' => out.push(one(Tok::LBrace)),
            '}' => out.push(one(Tok::RBrace)),
            '^' => out.push(one(Tok::Caret)),
            '_' => out.push(one(Tok::Under)),
            '(' => out.push(one(Tok::LParen)),
            ')' => out.push(one(Tok::RParen)),
            '[' => out.push(one(Tok::LBrack)),
            ']' => out.push(one(Tok::RBrack)),
            '|' => out.push(one(Tok::Bar)),
            '+' => out.push(one(Tok::Plus)),
            '-' => out.push(one(Tok::Minus)),
            '=' => out.push(one(Tok::Eq)),
            ':' if src[i + 1..].starts_with('=') => {
                out.push(Token { tok: Tok::Define, span: Span { start: base + i, end: base + i + 2 } });
                i += 2;
                continue;
            }
            ',' => out.push(one(Tok::Comma)),
            '.' => out.push(one(Tok::Dot)),
            '&' => out.push(one(Tok::Amp)),
            '/' => out.push(one(Tok::Slash)),
            ';' if src[..i].trim_end().ends_with("_{") => {
                return Err(ReadError::new(
                    Span { start: base + i, end: base + i + 1 },
                    "the semicolon notation for a covariant derivative, X_{;\\mu}, is not read in this notation: write D_\\mu X",
                ));
            }
            c if c.is_ascii_alphabetic() || c == '*' || c == '\'' => out.push(one(Tok::Letter(c))),
            other => {
                return Err(ReadError::new(
                    Span { start: base + i, end: base + i + other.len_utf8() },
                    format!("the character `{other}` is outside the LaTeX subset this notation reads"),
                ));
            }
        }
        i += c.len_utf8();
    }
    Ok(out)
}
