//! What a display says: its claims and steps (a row that begins with `=` continues the chain
//! above it, clauses split on `\\quad` and `\\text{and}`), and the document they make up.
//! Both readers of files, `document` (Markdown) and `latex`, build these; this module imports
//! neither.

use crate::read::math::lex::{Tok, Token};
use crate::read::{ReadError, Span};

#[derive(Clone, Debug)]
pub struct Side {
    pub tokens: Vec<Token>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Step {
    /// 1-based line number within the equation, counted over all its claims.
    pub line: usize,
    pub side: Side,
}

/// A chain lhs = step 1 = step 2 …, or, where its first relation is `\equiv` (`:=`,
/// `\coloneqq`), a definition lhs ≡ step 1 whose later steps are claims about it.
#[derive(Clone, Debug)]
pub struct Claim {
    pub lhs: Side,
    pub steps: Vec<Step>,
    pub defines: bool,
    /// `\text{for every particle} a` after the claim: each letter, and where it is printed.
    pub quantified: Vec<(char, Span)>,
}

#[derive(Clone, Debug)]
pub struct Equation {
    pub id: String,
    pub numbered: bool,
    /// The display's text exactly as printed (between the delimiters).
    pub latex: String,
    pub span: Span,
    pub section: Option<String>,
    pub premise: Option<String>,
    pub claims: Vec<Claim>,
    /// Why the display could not be split into claims.
    pub error: Option<ReadError>,
    /// The whole display's tokens (for index scans).
    pub tokens: Vec<Token>,
    /// LaTeX's `\label` of the equation (a `.tex` document; in Markdown the label is the id).
    pub label: Option<String>,
    /// The number LaTeX gives the row of each line that has one (1-based line → number).
    pub line_numbers: std::collections::BTreeMap<usize, String>,
    /// Other numbers and labels its rows carry, by which it may be named too.
    pub aliases: Vec<String>,
}

#[derive(Clone, Debug)]
pub struct Document {
    pub file: String,
    /// What every `Span` indexes: the source, or for LaTeX the files joined with each
    /// display's macros expanded (`map` says where each byte was written).
    pub text: String,
    pub equations: Vec<Equation>,
    pub map: super::origin::SourceMap,
}

impl Document {
    pub fn equation(&self, id: &str) -> Option<&Equation> {
        self.equations.iter().find(|e| e.id == id)
    }
    /// The equation a name means: its id, else its `\label` or another of its rows' numbers.
    pub fn named(&self, name: &str) -> Option<&Equation> {
        self.equation(name).or_else(|| {
            self.equations.iter().find(|e| e.label.as_deref() == Some(name) || e.aliases.iter().any(|a| a == name))
        })
    }
    pub fn source(&self, s: Span) -> &str {
        &self.text[s.start..s.end]
    }
    /// "line L, column C: message", at the author's position of the error.
    pub fn located(&self, e: &ReadError) -> String {
        self.map.located(e)
    }
    /// The author's text behind a span of the text, where it differs from the text.
    pub fn written(&self, s: Span) -> Option<String> {
        let (file, span) = self.map.written(s)?;
        let w = &self.map.files[file].text[span.start..span.end];
        (w.trim() != self.source(s).trim()).then(|| w.trim().to_string())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    #[error("{file}: cannot read document: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: {message}")]
    Malformed { file: String, message: String },
}

/// A display's tokens split into claims, as for a Markdown display (`latex` splits its rows).
pub(crate) fn split_claims(toks: Vec<Token>) -> Result<(Vec<Token>, Vec<Claim>), ReadError> {
    claims(strip_environment(toks)?)
}

/// Drops `\begin{aligned}` … `\end{aligned}` (and align, split) and `\label{…}`.
fn strip_environment(toks: Vec<Token>) -> Result<Vec<Token>, ReadError> {
    let mut out = Vec::with_capacity(toks.len());
    let mut k = 0;
    while k < toks.len() {
        if let Tok::Cmd(c) = &toks[k].tok {
            if c == "begin" || c == "end" {
                // Skip the braced argument.
                let j = k + 1;
                if !matches!(toks.get(j).map(|t| &t.tok), Some(Tok::LBrace)) {
                    return Err(ReadError::new(toks[k].span, format!("\\{c} without its {{…}}")));
                }
                let Some(j) = (j..toks.len()).find(|&i| toks[i].tok == Tok::RBrace) else {
                    return Err(ReadError::new(toks[j].span, format!("\\{c}{{ without its closing }}")));
                };
                let name: String = toks[k + 2..j]
                    .iter()
                    .map(|t| match &t.tok {
                        Tok::Letter(ch) => ch.to_string(),
                        _ => String::new(),
                    })
                    .collect();
                if !["aligned", "align", "split", "gathered", "equation"].contains(&name.as_str()) {
                    return Err(ReadError::new(
                        toks[k].span,
                        format!("the environment `{name}` is outside the subset"),
                    ));
                }
                k = j + 1;
                continue;
            }
        }
        out.push(toks[k].clone());
        k += 1;
    }
    Ok(out)
}

/// Positions of top-level tokens satisfying `pred` (outside every bracket and \left…\right).
fn top_level(toks: &[Token], pred: impl Fn(&Tok) -> bool) -> Vec<usize> {
    let mut depth = 0i32;
    let mut out = Vec::new();
    let mut k = 0;
    while k < toks.len() {
        match &toks[k].tok {
            Tok::LBrace | Tok::LParen | Tok::LBrack | Tok::LCurly => depth += 1,
            Tok::RBrace | Tok::RParen | Tok::RBrack | Tok::RCurly => depth -= 1,
            Tok::Cmd(c) if c == "left" => {
                depth += 1;
                k += 2;
                continue;
            }
            Tok::Cmd(c) if c == "right" => {
                depth -= 1;
                k += 2;
                continue;
            }
            t if depth == 0 && pred(t) => out.push(k),
            _ => {}
        }
        k += 1;
    }
    out
}

/// The first group left open in `toks` (a `{`, a bracket, a `\left`), where a relation sits
/// inside the row: the reason its `=` is not at the top level.
fn unclosed(toks: &[Token]) -> Option<Span> {
    if !toks.iter().any(|t| is_relation(&t.tok)) {
        return None;
    }
    let mut open: Vec<Span> = Vec::new();
    let mut k = 0;
    while k < toks.len() {
        match &toks[k].tok {
            Tok::LBrace | Tok::LParen | Tok::LBrack | Tok::LCurly => open.push(toks[k].span),
            Tok::RBrace | Tok::RParen | Tok::RBrack | Tok::RCurly => {
                open.pop();
            }
            Tok::Cmd(c) if c == "left" => {
                open.push(toks[k].span);
                k += 2;
                continue;
            }
            Tok::Cmd(c) if c == "right" => {
                open.pop();
                k += 2;
                continue;
            }
            _ => {}
        }
        k += 1;
    }
    open.first().copied()
}

fn split_at(toks: &[Token], cuts: &[usize]) -> Vec<Vec<Token>> {
    let mut out = Vec::new();
    let mut from = 0;
    for &c in cuts {
        out.push(toks[from..c].to_vec());
        from = c + 1;
    }
    out.push(toks[from..].to_vec());
    out
}

fn side(tokens: Vec<Token>) -> Side {
    let span = match (tokens.first(), tokens.last()) {
        (Some(a), Some(b)) => a.span.join(b.span),
        _ => Span::default(),
    };
    Side { tokens, span }
}

fn is_relation(t: &Tok) -> bool {
    matches!(t, Tok::Eq | Tok::Define)
}

fn is_quad(t: &Tok) -> bool {
    matches!(t, Tok::Cmd(c) if c == "quad" || c == "qquad")
}

/// `\text{and}` between two clauses is a clause break, as `\quad` is.
fn is_and(t: &Tok) -> bool {
    matches!(t, Tok::Text(w) if w.trim() == "and")
}

/// `\text{for every particle} a` (for all, for each, for every, …) after a clause: the
/// quantifier over a particle index that the claim states anyway (checked when it is read).
fn quantifier(w: &str) -> bool {
    let w = w.trim().trim_end_matches(['s', ' ']);
    [
        "for every particle",
        "for all particle",
        "for each particle",
        "for every",
        "for all",
        "for each",
        "for any particle",
        "for any",
    ]
    .iter()
    .any(|q| w == q.trim_end_matches('s'))
}

/// A word that makes what follows a condition on the claim.
fn condition(w: &str) -> bool {
    let first = w.trim().split_whitespace().next().unwrap_or("").trim_end_matches(',');
    ["if", "iff", "when", "whenever", "where", "unless", "provided", "assuming", "given", "since", "because"]
        .contains(&first.to_lowercase().as_str())
}

fn claims(toks: Vec<Token>) -> Result<(Vec<Token>, Vec<Claim>), ReadError> {
    let all = toks.clone();
    let toks: Vec<Token> = toks
        .into_iter()
        .filter(|t| t.tok != Tok::Amp)
        .map(|t| if is_and(&t.tok) { Token { tok: Tok::Cmd("quad".into()), span: t.span } } else { t })
        .collect();
    let rows = split_at(&toks, &top_level(&toks, |t| *t == Tok::Newline));
    let mut out: Vec<Claim> = Vec::new();
    let mut line = 0;
    for row in rows {
        if row.is_empty() {
            continue;
        }
        // Clauses: a top-level \quad (with an optional comma before it) between two parts
        // that each contain a top-level `=`.
        let mut clauses: Vec<Vec<Token>> = Vec::new();
        let mut current: Vec<Token> = Vec::new();
        let quads = top_level(&row, is_quad);
        let mut from = 0;
        for &q in &quads {
            let left: Vec<Token> = row[from..q].to_vec();
            // What follows the `\quad`, from it (a `\quad` holds no `=`).
            let right = &row[q..];
            let has_eq = |t: &[Token]| !top_level(t, is_relation).is_empty();
            let mut candidate = current.clone();
            candidate.extend(left.iter().cloned());
            if has_eq(&candidate) && has_eq(right) {
                if candidate.last().is_some_and(|t| t.tok == Tok::Comma) {
                    candidate.pop();
                }
                clauses.push(candidate);
                current = Vec::new();
            } else {
                current = candidate;
            }
            // The `\quad` at q goes when the clause is read (below), with every other.
            from = q;
        }
        current.extend(row[from..].iter().cloned());
        clauses.push(current);
        for clause in clauses {
            let mut clause: Vec<Token> = clause.into_iter().filter(|t| !is_quad(&t.tok)).collect();
            // An enumeration label, `1.` before the claim (Appendix A's "1. \quad …").
            if clause.len() > 2 && matches!(clause[0].tok, Tok::Num(_)) && clause[1].tok == Tok::Dot {
                clause.drain(..2);
            }
            // Sentence punctuation after the last side.
            while clause.last().is_some_and(|t| matches!(t.tok, Tok::Dot | Tok::Comma)) {
                clause.pop();
            }
            // A trailing quantifier, `\text{for every particle } a`: kept on the claim.
            let mut quantified = Vec::new();
            if let [.., Token { tok: Tok::Text(w), span: ws }, Token { tok: Tok::Letter(c), span: cs }] =
                clause.as_slice()
            {
                if quantifier(w) && c.is_ascii_alphabetic() {
                    quantified.push((*c, ws.join(*cs)));
                    clause.truncate(clause.len() - 2);
                    while clause.last().is_some_and(|t| matches!(t.tok, Tok::Comma)) {
                        clause.pop();
                    }
                }
            }
            if clause.is_empty() {
                continue;
            }
            // `A = B \text{ if } C = D`: a condition makes the claim another claim; the sides
            // around it are not read apart (B = C would be checked as if it were printed).
            if let Some(&k) = top_level(&clause, |t| matches!(t, Tok::Text(w) if condition(w))).first() {
                return Err(ReadError::new(
                    clause[k].span,
                    "a condition in words (if, when, where, unless, …): the claim it qualifies is not read apart from it; state the claim alone, or choose a premise that holds it",
                ));
            }
            let eqs = top_level(&clause, is_relation);
            let sides = split_at(&clause, &eqs);
            // `T = ` with nothing after: at the relation (the first side may be empty: an
            // aligned row's `&= …` continues the chain above).
            if let Some(k) = (1..sides.len()).find(|&k| sides[k].is_empty()) {
                return Err(ReadError::new(
                    clause[eqs[k - 1]].span,
                    "an empty side of `=`: nothing after this relation",
                ));
            }
            // A definition's `≡` comes first: `X ≡ A = B` defines X and claims X = B.
            let defines = eqs.first().is_some_and(|&k| clause[k].tok == Tok::Define);
            if let Some(&k) = eqs.iter().skip(1).find(|&&k| clause[k].tok == Tok::Define) {
                return Err(ReadError::new(
                    clause[k].span,
                    "a definition (`\\equiv`, `:=`) after an `=`: a definition's relation comes first",
                ));
            }
            if eqs.is_empty() {
                // A row continuing the last side's expression (`+ …`).
                if matches!(clause[0].tok, Tok::Plus | Tok::Minus) {
                    if let Some(last) = out.last_mut().and_then(|c| c.steps.last_mut()) {
                        last.side.tokens.extend(clause.iter().cloned());
                        last.side = side(std::mem::take(&mut last.side.tokens));
                        continue;
                    }
                }
                // An `=` inside a group left open is not at the top level: name the group.
                if let Some(open) = unclosed(&clause) {
                    return Err(ReadError::new(
                        open,
                        "a group opened here is not closed in this row (a `{` or `\\left` without its `}` or `\\right`), so its `=` is not a relation",
                    ));
                }
                return Err(ReadError::new(
                    clause[0].span.join(clause[clause.len() - 1].span),
                    "a row with no `=`: not a claim",
                ));
            }
            let mut sides = sides.into_iter();
            let first = sides.next().expect("split gives one part at least");
            if first.is_empty() {
                if defines {
                    return Err(ReadError::new(
                        clause[0].span,
                        "a row starts with a definition's `\\equiv`: a definition names its symbol first",
                    ));
                }
                let Some(chain) = out.last_mut() else {
                    return Err(ReadError::new(clause[0].span, "a row starts with `=` but no chain is open above it"));
                };
                for s in sides {
                    line += 1;
                    chain.steps.push(Step { line, side: side(s) });
                }
                chain.quantified.extend(quantified);
            } else {
                let mut steps = Vec::new();
                for s in sides {
                    line += 1;
                    steps.push(Step { line, side: side(s) });
                }
                out.push(Claim { lhs: side(first), steps, defines, quantified });
            }
        }
    }
    for c in &out {
        for s in std::iter::once(&c.lhs).chain(c.steps.iter().map(|s| &s.side)) {
            if s.tokens.is_empty() {
                return Err(ReadError::new(s.span, "an empty side of `=`"));
            }
        }
    }
    Ok((all, out))
}
