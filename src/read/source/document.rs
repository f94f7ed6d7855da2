//! A document: its displays, each split into claims and steps. Markdown displays are
//! `$$ … $$`; a `.tex` file's are the `equation`, `equation*`, `align`, `align*`
//! environments (an `aligned` inside is split the same way) and `\[ … \]`. A display is
//! numbered by `\tag{N}`, a trailing `\quad (N)`, or `\label{…}`; otherwise by position.
//! Rows split on `\\` (with `&` dropped), each `=` at the top level is a step, a row that
//! begins with `=` continues the chain above it, and clauses separated by `\quad` (each
//! with its own `=`) are separate claims.

use crate::read::Span;
use crate::read::math::lex::lex;
use crate::read::math::notation::Notation;

use super::claims::split_claims;
pub use super::claims::{Claim, Document, DocumentError, Equation, Side, Step};

pub fn load(path: &std::path::Path, nt: &Notation) -> Result<Document, DocumentError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| DocumentError::Unreadable { file: file.clone(), message: e.to_string() })?;
    let tex = path.extension().is_some_and(|e| e == "tex");
    if tex {
        return super::latex::read(&text, &file, nt);
    }
    read(&text, &file, tex, nt)
}

struct Display {
    body: Span,
    section: Option<String>,
    premise: Option<String>,
}

/// Finds the displays of a Markdown document and the section/premise in force at each (a
/// LaTeX document is read by `latex::read`).
fn displays(text: &str, file: &str, nt: &Notation) -> Result<Vec<Display>, DocumentError> {
    let mut out = Vec::new();
    let mut section: Option<String> = None;
    let mut premise: Option<String> = None;
    let mut i = 0;
    let comment = "<!--";
    let mut line_start = 0;
    while i <= text.len() {
        // At each line start: headings and premise comments.
        if i == line_start {
            let line_end = text[i..].find('\n').map_or(text.len(), |k| i + k);
            let line = text[i..line_end].trim();
            let heading = if line.starts_with('#') {
                Some(line.trim_start_matches('#').trim().to_string())
            } else if nt.sections.contains_key(line) {
                Some(line.to_string())
            } else {
                None
            };
            if let Some(h) = heading {
                if let Some(p) = nt.sections.get(&h) {
                    premise = Some(p.clone());
                }
                section = Some(h);
            }
            if let Some(rest) = line.strip_prefix(comment) {
                let rest = rest.trim().trim_end_matches("-->").trim();
                if let Some(v) = rest.strip_prefix("derivcheck:") {
                    let v = v.trim();
                    let Some(p) = v.strip_prefix("premise").map(|r| r.trim_start().trim_start_matches('=').trim())
                    else {
                        return Err(DocumentError::Malformed {
                            file: file.into(),
                            message: format!("line `{line}`: the only directive is `derivcheck: premise = NAME`"),
                        });
                    };
                    if !nt.premises.contains_key(p) {
                        let known: Vec<&String> = nt.premises.keys().collect();
                        return Err(DocumentError::Malformed {
                            file: file.into(),
                            message: format!("line `{line}`: unknown premise `{p}` (the notation declares {known:?})"),
                        });
                    }
                    premise = Some(p.to_string());
                }
            }
        }
        if i == text.len() {
            break;
        }
        let rest = &text[i..];
        if rest.starts_with("$$") {
            let (open, close) = ("$$", "$$");
            let body_start = i + open.len();
            let Some(k) = text[body_start..].find(close) else {
                let (line, col) = crate::read::line_col(text, i);
                return Err(DocumentError::Malformed {
                    file: file.into(),
                    message: format!("line {line}, column {col}: `{open}` is never closed by `{close}`"),
                });
            };
            // A display holds no blank line (LaTeX stops math mode at one, Markdown a
            // paragraph): a `$$` left open mid-edit would otherwise take the next display's
            // opening as its close, and the error would point at the last display.
            if let Some(blank) = blank_line(&text[body_start..body_start + k]) {
                let (line, col) = crate::read::line_col(text, i);
                let (blank_line, _) = crate::read::line_col(text, body_start + blank);
                return Err(DocumentError::Malformed {
                    file: file.into(),
                    message: format!(
                        "line {line}, column {col}: `{open}` is not closed before the blank line at line {blank_line} (a display holds no blank line)"
                    ),
                });
            }
            out.push(Display {
                body: Span { start: body_start, end: body_start + k },
                section: section.clone(),
                premise: premise.clone(),
            });
            i = body_start + k + close.len();
            continue;
        }
        let c = rest.chars().next().expect("in bounds");
        i += c.len_utf8();
        if c == '\n' {
            line_start = i;
        }
    }
    Ok(out)
}

/// The offset of the first blank line inside a display's body: a line between two line
/// breaks that holds only spaces.
fn blank_line(body: &str) -> Option<usize> {
    let mut at = 0;
    let pieces: Vec<&str> = body.split('\n').collect();
    for (k, piece) in pieces.iter().enumerate() {
        if k > 0 && k + 1 < pieces.len() && piece.trim().is_empty() {
            return Some(at);
        }
        at += piece.len() + 1;
    }
    None
}

pub fn read(text: &str, file: &str, tex: bool, nt: &Notation) -> Result<Document, DocumentError> {
    if tex {
        return super::latex::read(text, file, nt);
    }
    let mut equations = Vec::new();
    for (k, d) in displays(text, file, nt)?.into_iter().enumerate() {
        equations.push(equation(text, d, k + 1));
    }
    let mut seen = std::collections::BTreeSet::new();
    for e in &equations {
        if !seen.insert(e.id.clone()) {
            let (line, col) = crate::read::line_col(text, e.span.start);
            return Err(DocumentError::Malformed {
                file: file.into(),
                message: format!("line {line}, column {col}: equation ({}) is numbered twice", e.id),
            });
        }
    }
    Ok(Document {
        file: file.into(),
        text: text.into(),
        equations,
        map: super::origin::SourceMap::verbatim(file, text),
    })
}

/// The number of a display and the body without it.
fn number(text: &str, body: Span) -> (Option<String>, Span, bool) {
    let s = &text[body.start..body.end];
    if let Some(k) = s.rfind("\\tag{") {
        if let Some(close) = s[k..].find('}') {
            let id = s[k + 5..k + close].trim().to_string();
            return (Some(id), Span { start: body.start, end: body.start + k }, true);
        }
    }
    // A trailing `\quad (N)`.
    let trimmed = s.trim_end();
    if trimmed.ends_with(')') {
        if let Some(open) = trimmed.rfind('(') {
            let id = &trimmed[open + 1..trimmed.len() - 1];
            let before = trimmed[..open].trim_end();
            let is_number = !id.is_empty()
                && id.chars().all(|c| c.is_ascii_alphanumeric())
                && id.chars().any(|c| c.is_ascii_digit());
            if is_number && (before.ends_with("\\quad") || before.ends_with("\\qquad")) {
                let cut = before.rfind('\\').expect("ends with a command");
                return (Some(id.to_string()), Span { start: body.start, end: body.start + cut }, true);
            }
        }
    }
    if let Some(k) = s.find("\\label{") {
        if let Some(close) = s[k..].find('}') {
            let id = s[k + 7..k + close].trim().to_string();
            // The label is not part of the mathematics: blank it out of the body by splitting.
            return (Some(id), body, false);
        }
    }
    (None, body, false)
}

fn equation(text: &str, d: Display, position: usize) -> Equation {
    let (id, body, numbered) = number(text, d.body);
    let id = id.unwrap_or_else(|| format!("display-{position}"));
    let latex = text[d.body.start..d.body.end].to_string();
    let mut eq = Equation {
        id,
        numbered,
        latex,
        span: d.body,
        section: d.section,
        premise: d.premise,
        claims: Vec::new(),
        error: None,
        tokens: Vec::new(),
        label: None,
        line_numbers: Default::default(),
        aliases: Vec::new(),
    };
    match lex(&text[body.start..body.end], body.start).and_then(|t| split_claims(t)) {
        Ok((tokens, claims)) => {
            eq.tokens = tokens;
            eq.claims = claims;
        }
        Err(e) => eq.error = Some(e),
    }
    eq
}
