//! The grammar: a recursive-descent parser for the declared LaTeX subset that keeps every
//! node's source span, binding each symbol through the notation as it goes (`bind`). Scope
//! rules (docs/reading.md, "Scope rules"):
//! - a sum Σ reaches over the rest of its term: the factors that follow it, up to the next
//!   `+` or `−` at the same bracket level, a closing bracket, or the end of the side;
//! - ∇, ∇_α and the operator forms ∂/∂τ, d/dτ act on the next factor only;
//! - `\cdot` binds its two neighbouring factors, tighter than juxtaposition;
//! - juxtaposition is the product; what a bare `(` after a symbol means the notation decides
//!   (a function's argument, a field's arguments, a time argument, or a product).

use super::expr::{Expr, Kind};
use super::lex::{Tok, Token};
use super::notation::{Notation, Premise};
use super::symbols::Symbols;
use crate::read::{ReadError, Span};
use std::collections::BTreeSet;

pub use super::rules::RULES;
use super::tree::{depends_on_field_point, kernel_weighted, squash};

pub(super) const GREEK: [&str; 43] = [
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "varkappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "varpi",
    "rho",
    "varrho",
    "sigma",
    "varsigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
    "ell",
    "hbar",
];
const ACCENTS: [&str; 9] = ["tilde", "vec", "mathbf", "hat", "bar", "boldsymbol", "mathrm", "mathcal", "dot"];

/// How one printed symbol was bound (for `derivcheck read`).
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    pub span: Span,
    pub meaning: String,
}

/// What reading one side produced besides its tree.
#[derive(Clone, Debug, Default)]
pub struct Reading {
    pub rules: BTreeSet<&'static str>,
    pub bindings: Vec<Binding>,
    /// Every subscript read as an index: its text and span.
    pub subscripts: Vec<(String, Span)>,
    /// Each index the reader renamed (rule `free-index-in-sum`): the subscript's text, its
    /// span, and the name it was read as.
    pub renamed: Vec<(String, Span, String)>,
    /// The particle indices (a, b) used bound by no sum: the equation is about every particle.
    pub particles: BTreeSet<char>,
    /// The subscripts printed on ∇ (∇_a, ∇_α, ∇_i), with their spans.
    pub nabla_subscripts: Vec<(String, Span)>,
    /// The defined symbols used, each once: (as printed, where it is defined).
    pub definitions: Vec<(String, String)>,
    /// Each token read by a lenient reading an overlay enables (never by the base): the
    /// notation key that enables it (`indices.point`, `indices.free_index_in_sum` …) and the
    /// token's span. A change of such a token may leave the tree unchanged; of any other, not.
    pub lenient: Vec<(&'static str, Span)>,
}

/// What a side is read in: the notation, the premise, the indices naming the field point,
/// the defined symbols, and the position of the equation in its document (a symbol defined
/// later is an error there).
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub nt: &'a Notation,
    pub premise: Option<&'a Premise>,
    pub point: &'a [String],
    pub syms: &'a Symbols,
    pub at: usize,
}

pub(super) static NO_SYMBOLS: Symbols = Symbols { entries: Vec::new() };

/// `X_{,\mu}`, refused wherever it stands (a subscript's text, an index list).
pub(super) const COMMA_DERIVATIVE: &str =
    "the comma notation for a derivative, X_{,\\mu}, is not read in this notation: write \\partial_\\mu X";

/// Sum variables at or above this are positions waiting for their kernel (see `kernel`).
pub(super) const PENDING: usize = 1 << 40;

/// A symbol as printed: base, subscript, star, power.
pub(super) struct Pres {
    pub(super) key: String,
    pub(super) sub: Option<(String, Span)>,
    pub(super) power: Option<Expr>,
    pub(super) span: Span,
    /// A tensor's indices, in printed order (name, upper?).
    pub(super) indices: Option<Vec<(String, bool)>>,
}

pub struct Parser<'a> {
    pub(super) toks: &'a [Token],
    pub(super) pos: usize,
    pub(super) src: &'a str,
    pub(super) nt: &'a Notation,
    pub(super) premise: Option<&'a Premise>,
    pub(super) point: Vec<String>,
    pub(super) syms: &'a Symbols,
    pub(super) at: usize,
    pub(super) scopes: Vec<(String, usize)>,
    pub(super) next_var: usize,
    pub(super) abs_depth: usize,
    /// Free-index positions read inside a kernel's argument, not yet resolved: (index, its
    /// span, the innermost sum's variable, the position's span).
    pub(super) pending: Vec<(String, Span, usize, Span)>,
    pub(super) kernel_depth: usize,
    /// The closing brace of `{\Gamma^\tau}_{\eta\eta}`, while the tensor inside is read.
    pub(super) braced_tensor: Option<usize>,
    pub reading: Reading,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Cmd(c) => format!("\\{c}"),
        Tok::Letter(c) => c.to_string(),
        Tok::Num(x) => super::expr::format_num(*x),
        Tok::LBrace => "{".into(),
        Tok::RBrace => "}".into(),
        Tok::Caret => "^".into(),
        Tok::Under => "_".into(),
        Tok::LParen => "(".into(),
        Tok::RParen => ")".into(),
        Tok::LBrack => "[".into(),
        Tok::RBrack => "]".into(),
        Tok::LCurly => "\\{".into(),
        Tok::RCurly => "\\}".into(),
        Tok::Bar => "|".into(),
        Tok::Plus => "+".into(),
        Tok::Minus => "-".into(),
        Tok::Eq => "=".into(),
        Tok::Define => "\\equiv".into(),
        Tok::Comma => ",".into(),
        Tok::Dot => ".".into(),
        Tok::Amp => "&".into(),
        Tok::Slash => "/".into(),
        Tok::Newline => "\\\\".into(),
        Tok::Text(w) => format!("\\text{{{w}}}"),
    }
}

/// Reads one side (a token slice) to a bound tree. `point` are the indices that name the
/// field point in this equation (see `point_indices`).
pub fn parse_side(
    toks: &[Token],
    src: &str,
    nt: &Notation,
    premise: Option<&Premise>,
    point: &[String],
) -> Result<(Expr, Reading), ReadError> {
    let cx = Context { nt, premise, point, syms: &NO_SYMBOLS, at: usize::MAX };
    parse_side_in(toks, src, &cx)
}

/// `parse_side` with the defined symbols and the equation's position.
pub fn parse_side_in(toks: &[Token], src: &str, cx: &Context) -> Result<(Expr, Reading), ReadError> {
    let mut p = Parser::new(toks, src, cx);
    if toks.is_empty() {
        return Err(ReadError::new(Span::default(), "an empty side"));
    }
    let e = p.expr()?;
    if let Some(t) = p.toks.get(p.pos) {
        return Err(ReadError::new(t.span, format!("unexpected `{}` after a complete expression", describe(&t.tok))));
    }
    p.resolve_pending()?;
    Ok((e, p.reading))
}

/// The left side of a definition: a symbol's base, its subscript, and a numeric power.
#[derive(Clone, Debug)]
pub struct Definiendum {
    pub base: String,
    pub sub: Option<(String, Span)>,
    pub power: Option<f64>,
    pub span: Span,
    /// A tensor's indices (V^μ): each a free index the notation's index notation declares.
    pub indices: Vec<super::expr::FieldIndex>,
}

/// Reads a definition's left side: one symbol (`\mathcal{F}`, `c_s^2`, `W_{ab}`), nothing else.
pub fn definiendum(toks: &[Token], src: &str, nt: &Notation) -> Result<Definiendum, ReadError> {
    let cx = Context { nt, premise: None, point: &[], syms: &NO_SYMBOLS, at: usize::MAX };
    let mut p = Parser::new(toks, src, &cx);
    let whole = match (toks.first(), toks.last()) {
        (Some(a), Some(b)) => a.span.join(b.span),
        _ => Span::default(),
    };
    // A base with index scripts (V^μ, n_μ) defines a tensor.
    if let Some(d) = p.tensor_definiendum()? {
        if let Some(t) = p.toks.get(p.pos) {
            return Err(ReadError::new(t.span, "a definition's left side is one symbol (with its indices)"));
        }
        return Ok(d);
    }
    let pres = p.presentation(true)?.ok_or_else(|| ReadError::new(whole, "a definition's left side is one symbol"))?;
    if let Some(t) = p.toks.get(p.pos) {
        return Err(ReadError::new(t.span, "a definition's left side is one symbol (with its subscripts and a power)"));
    }
    if pres.indices.is_some() {
        return Err(ReadError::new(
            pres.span,
            format!("`{}` is a tensor of the notation; a tensor is not defined in the text", pres.key),
        ));
    }
    let power = match &pres.power {
        None => None,
        Some(Expr { kind: Kind::Num(x), .. }) => Some(*x),
        Some(e) => return Err(ReadError::new(e.span, "a definition's power is a number (c_s^2)")),
    };
    Ok(Definiendum { base: pres.key, sub: pres.sub, power, span: pres.span, indices: Vec::new() })
}

/// The indices that name the field point in an equation: the notation's (α), and, by rule
/// `field-subscript`, any subscript a field symbol carries anywhere in it (ṽ_j).
pub fn point_indices(toks: &[Token], src: &str, nt: &Notation) -> Vec<String> {
    let mut point = nt.indices.point.clone();
    if !nt.indices.field_subscript_is_point {
        return point;
    }
    let cx = Context { nt, premise: None, point: &[], syms: &NO_SYMBOLS, at: usize::MAX };
    let mut p = Parser::new(toks, src, &cx);
    while p.pos < toks.len() {
        let at = p.pos;
        if let Ok(Some(pres)) = p.presentation(false) {
            if let (true, Some((sub, _))) = (nt.fields.contains_key(&pres.key), pres.sub) {
                // A particle index names its particle, not the field point (T_a); a spacetime
                // index or a coordinate's name is an index, never the point (T_μ, ṽ_x).
                let index = matches!(
                    nt.index_notation.range(&sub),
                    Some(super::notation::IndexRange::Spacetime | super::notation::IndexRange::Component(_))
                );
                if !index && !point.contains(&sub) && !nt.indices.particle.contains(&sub) {
                    point.push(sub);
                }
            }
        }
        if p.pos == at {
            p.pos += 1;
        }
    }
    point
}

impl<'a> Parser<'a> {
    pub(super) fn new(toks: &'a [Token], src: &'a str, cx: &Context<'a>) -> Self {
        Parser {
            toks,
            pos: 0,
            src,
            nt: cx.nt,
            premise: cx.premise,
            point: cx.point.to_vec(),
            syms: cx.syms,
            at: cx.at,
            scopes: Vec::new(),
            next_var: 0,
            abs_depth: 0,
            pending: Vec::new(),
            kernel_depth: 0,
            braced_tensor: None,
            reading: Reading::default(),
        }
    }

    pub(super) fn peek(&self) -> Option<&'a Tok> {
        self.skip_quads_peek().map(|t| &t.tok)
    }
    pub(super) fn skip_quads_peek(&self) -> Option<&'a Token> {
        let mut k = self.pos;
        while let Some(t) = self.toks.get(k) {
            if matches!(&t.tok, Tok::Cmd(c) if c == "quad" || c == "qquad") {
                k += 1;
            } else {
                return Some(t);
            }
        }
        None
    }
    fn skip_quads(&mut self) {
        while matches!(self.toks.get(self.pos).map(|t| &t.tok), Some(Tok::Cmd(c)) if c == "quad" || c == "qquad") {
            self.pos += 1;
        }
    }
    pub(super) fn here(&self) -> Span {
        self.skip_quads_peek().map(|t| t.span).unwrap_or_else(|| {
            let end = self.toks.last().map_or(0, |t| t.span.end);
            Span { start: end, end }
        })
    }
    pub(super) fn bump(&mut self) -> &'a Token {
        self.skip_quads();
        let t = &self.toks[self.pos];
        self.pos += 1;
        t
    }
    pub(super) fn is(&self, t: &Tok) -> bool {
        self.peek() == Some(t)
    }
    pub(super) fn is_cmd(&self, name: &str) -> bool {
        matches!(self.peek(), Some(Tok::Cmd(c)) if c == name)
    }
    pub(super) fn expect(&mut self, t: Tok, context: &str) -> Result<Span, ReadError> {
        if self.is(&t) {
            Ok(self.bump().span)
        } else {
            let found = self.peek().map_or("the end of the side".to_string(), |f| format!("`{}`", describe(f)));
            Err(ReadError::new(self.here(), format!("expected `{}` {context}, found {found}", describe(&t))))
        }
    }
    pub(super) fn prev_end(&self) -> usize {
        self.toks[self.pos - 1].span.end
    }
    pub(super) fn text(&self, s: Span) -> &'a str {
        &self.src[s.start..s.end]
    }
    pub(super) fn rule(&mut self, r: &'static str) {
        self.reading.rules.insert(r);
    }
    /// A subscript read as the field point: by the notation's point indices (α), or by its
    /// switch that a field's subscript names the point (ṽ_j).
    pub(super) fn lenient_point(&mut self, index: &str, span: Span) {
        let key = if self.nt.indices.point.iter().any(|p| p == index) {
            "indices.point"
        } else {
            "indices.field_subscript_is_point"
        };
        self.reading.lenient.push((key, span));
    }
    pub(super) fn bind(&mut self, span: Span, meaning: String) {
        self.reading.bindings.push(Binding { span, meaning });
    }

    pub(super) fn at_terminator(&self) -> bool {
        match self.peek() {
            None => true,
            Some(Tok::Plus | Tok::Minus | Tok::RParen | Tok::RBrack | Tok::RBrace | Tok::RCurly | Tok::Comma) => true,
            Some(Tok::Eq | Tok::Define | Tok::Newline | Tok::Amp) => true,
            Some(Tok::Bar) => self.abs_depth > 0,
            Some(Tok::Cmd(c)) => c == "right",
            _ => false,
        }
    }

    /// expr := [±] term (± term)*
    pub(super) fn expr(&mut self) -> Result<Expr, ReadError> {
        let start = self.here();
        let mut terms = Vec::new();
        let mut neg = false;
        if self.is(&Tok::Minus) || self.is(&Tok::Plus) {
            neg = self.bump().tok == Tok::Minus;
        }
        loop {
            let t = self.term()?;
            terms.push((neg, t));
            if self.is(&Tok::Plus) || self.is(&Tok::Minus) {
                neg = self.bump().tok == Tok::Minus;
            } else {
                break;
            }
        }
        if terms.len() == 1 && !terms[0].0 {
            return Ok(terms.pop().expect("one term").1);
        }
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        Ok(Expr::new(Kind::Sum(terms), span))
    }

    /// term := factor+ (a sum takes the rest of the term as its summand)
    fn term(&mut self) -> Result<Expr, ReadError> {
        let start = self.here();
        let mut factors: Vec<Expr> = Vec::new();
        while !self.at_terminator() {
            if self.is_cmd("sum") {
                factors.push(self.sum()?);
                break;
            }
            if self.is(&Tok::Slash) {
                let slash = self.bump().span;
                let den = self.dotted()?;
                let num = factors.pop();
                match (num, &den.kind) {
                    (Some(n @ Expr { kind: Kind::Num(_), .. }), Kind::Num(_)) => {
                        let span = n.span.join(den.span);
                        factors.push(Expr::new(Kind::Frac(Box::new(n), Box::new(den)), span));
                    }
                    _ => {
                        return Err(ReadError::new(
                            slash,
                            "an inline `/` between products is ambiguous (a b / c d); write \\frac{…}{…}",
                        ));
                    }
                }
                continue;
            }
            factors.push(self.dotted()?);
        }
        if factors.is_empty() {
            let found = self.peek().map_or("the end of the side".to_string(), |f| format!("`{}`", describe(f)));
            return Err(ReadError::new(self.here(), format!("expected a term, found {found}")));
        }
        if factors.len() == 1 {
            return Ok(factors.pop().expect("one factor"));
        }
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        Ok(Expr::new(Kind::Prod(factors), span))
    }

    /// dotted := factor (\cdot factor)*
    fn dotted(&mut self) -> Result<Expr, ReadError> {
        let mut a = self.factor()?;
        while self.is_cmd("cdot") {
            self.bump();
            if self.at_terminator() {
                return Err(ReadError::new(self.here(), "`\\cdot` with nothing after it"));
            }
            let b = self.factor()?;
            let span = a.span.join(b.span);
            a = Expr::new(Kind::Dot(Box::new(a), Box::new(b)), span);
        }
        Ok(a)
    }

    /// factor := atom (^ exponent)*
    pub(super) fn factor(&mut self) -> Result<Expr, ReadError> {
        let mut a = self.atom()?;
        while self.is(&Tok::Caret) {
            let caret = self.bump().span;
            let e = self.exponent(caret)?;
            // To the last token read: a braced exponent's `}` belongs to the power.
            let span = a.span.join(Span { start: e.span.start, end: self.prev_end() });
            a = Expr::new(Kind::Pow(Box::new(a), Box::new(e)), span);
        }
        Ok(a)
    }

    fn exponent(&mut self, caret: Span) -> Result<Expr, ReadError> {
        match self.peek() {
            Some(Tok::LBrace) => {
                self.bump();
                let e = self.expr()?;
                self.expect(Tok::RBrace, "to close the exponent")?;
                Ok(e)
            }
            Some(Tok::Num(_)) => {
                let t = self.bump();
                let Tok::Num(x) = t.tok else { unreachable!() };
                if self.text(t.span).len() > 1 {
                    return Err(ReadError::new(
                        t.span,
                        format!("`^{}`: LaTeX raises only the first digit; write braces", self.text(t.span)),
                    ));
                }
                Ok(Expr::new(Kind::Num(x), t.span))
            }
            Some(Tok::Letter(_) | Tok::Cmd(_)) => self.atom(),
            _ => Err(ReadError::new(caret, "`^` with no exponent")),
        }
    }

    pub(super) fn atom(&mut self) -> Result<Expr, ReadError> {
        let span = self.here();
        let Some(tok) = self.peek() else {
            return Err(ReadError::new(span, "expected a term, found the end of the side"));
        };
        match tok {
            Tok::Num(x) => {
                let x = *x;
                let s = self.bump().span;
                Ok(Expr::new(Kind::Num(x), s))
            }
            Tok::LParen | Tok::LBrack | Tok::LCurly => self.group(false),
            Tok::Bar => {
                self.bump();
                self.abs_depth += 1;
                let inner = self.expr()?;
                self.abs_depth -= 1;
                self.expect(Tok::Bar, "to close |…|")?;
                let s = span.join(Span { start: span.start, end: self.prev_end() });
                Ok(Expr::new(Kind::Abs(Box::new(inner)), s))
            }
            Tok::LBrace => {
                // `{\Gamma^\tau}_{\eta\eta}`: a tensor and its first scripts in a group, the
                // rest after it — one tensor, its indices in printed order.
                let mut depth = 0usize;
                let close = self.toks[self.pos..].iter().position(|t| {
                    match t.tok {
                        Tok::LBrace => depth += 1,
                        Tok::RBrace => depth -= 1,
                        _ => {}
                    }
                    depth == 0
                });
                if let Some(close) = close.map(|k| self.pos + k) {
                    let name = self.toks.get(self.pos + 1).map(|t| describe(&t.tok));
                    let after = matches!(self.toks.get(close + 1).map(|t| &t.tok), Some(Tok::Under | Tok::Caret));
                    if after && name.is_some_and(|n| self.nt.tensors.contains_key(&n)) {
                        self.bump();
                        self.braced_tensor = Some(close);
                        let t = self.symbol();
                        if self.braced_tensor.take().is_some() {
                            return Err(ReadError::new(
                                self.here(),
                                "a tensor's group `{…}` closes before its other scripts",
                            ));
                        }
                        return t;
                    }
                }
                self.bump();
                let inner = self.expr()?;
                self.expect(Tok::RBrace, "to close the group")?;
                Ok(inner)
            }
            Tok::Cmd(c) => match c.as_str() {
                "left" => self.group(true),
                "frac" | "dfrac" | "tfrac" => self.frac(),
                "sqrt" => {
                    self.bump();
                    if self.is(&Tok::LBrack) {
                        return Err(ReadError::new(self.here(), "\\sqrt[n]{…} is outside the subset"));
                    }
                    self.expect(Tok::LBrace, "after \\sqrt")?;
                    let inner = self.expr()?;
                    self.expect(Tok::RBrace, "to close \\sqrt{…}")?;
                    let s = span.join(Span { start: span.start, end: self.prev_end() });
                    Ok(Expr::new(Kind::Sqrt(Box::new(inner)), s))
                }
                "nabla" => match self.covariant_ahead() {
                    Some(op) => self.covariant(op),
                    None => self.nabla(),
                },
                "sum" => self.sum(),
                "Box" | "square" => self.dalembertian(),
                "det" => self.determinant(),
                "underbrace" => self.underbrace(),
                "partial" => self.partial(),
                "cdot" => Err(ReadError::new(span, "`\\cdot` with nothing before it")),
                "ldots" | "cdots" | "dots" => {
                    Err(ReadError::new(span, "an ellipsis: the terms it stands for are not printed, so not checkable"))
                }
                _ => match self.covariant_ahead() {
                    Some(op) => self.covariant(op),
                    None => self.symbol(),
                },
            },
            Tok::Letter(c) if c.is_ascii_alphabetic() => match (self.covariant_ahead(), self.comoving_ahead()) {
                (Some(op), _) => self.covariant(op),
                (None, Some(op)) => self.comoving(op),
                (None, None) => self.symbol(),
            },
            Tok::Text(w) if w.trim() == "diag" => Err(ReadError::new(
                span,
                "`\\mathrm{diag}(…)`: a matrix is not read; the metric is the notation's g_{\\mu\\nu} (Milne's, diag(1, -1, -1, -\\tau^2), at the field point): write its components, g_{\\tau\\tau} = 1",
            )),
            Tok::Text(w) => Err(ReadError::new(
                span,
                format!(
                    "`{}`: words in a display are read only as `\\text{{and}}` between two clauses, or `\\text{{for every particle}} a` after one",
                    describe(&Tok::Text(w.clone()))
                ),
            )),
            other => Err(ReadError::new(span, format!("expected a term, found `{}`", describe(other)))),
        }
    }

    /// ( … ), [ … ], \{ … \} and their \left…\right forms; a tuple (a, b); a bracket with a
    /// subscript is a composite symbol the notation may declare ((s/σ)_i).
    pub(super) fn group(&mut self, sized: bool) -> Result<Expr, ReadError> {
        // A bracket with a subscript may be one printed symbol ((s/σ)_i): look it up by its
        // text before reading its inside.
        if let Some(close) = self.matching_close() {
            if matches!(self.toks.get(close + 1).map(|t| &t.tok), Some(Tok::Under)) {
                let span = self.toks[self.pos].span.join(self.toks[close].span);
                if self.nt.particles.contains_key(&squash(self.text(span))) {
                    self.pos = close + 1;
                    return self.composite(span);
                }
            }
        }
        let open = self.bump();
        let mut open_tok = open.tok.clone();
        let start = open.span;
        if sized {
            let t = self.bump_any("after \\left")?;
            open_tok = t.tok.clone();
            if !matches!(open_tok, Tok::LParen | Tok::LBrack | Tok::LCurly | Tok::Bar) {
                return Err(ReadError::new(t.span, format!("`\\left{}` is outside the subset", describe(&open_tok))));
            }
        }
        let close = match open_tok {
            Tok::LParen => Tok::RParen,
            Tok::LBrack => Tok::RBrack,
            Tok::LCurly => Tok::RCurly,
            _ => Tok::Bar,
        };
        let saved_abs = self.abs_depth;
        self.abs_depth = 0;
        let first = self.expr()?;
        let mut items = vec![first];
        while self.is(&Tok::Comma) {
            self.bump();
            items.push(self.expr()?);
        }
        self.abs_depth = saved_abs;
        if sized {
            if !self.is_cmd("right") {
                return Err(ReadError::new(self.here(), "expected `\\right` to close `\\left`"));
            }
            self.bump();
            let t = self.bump_any("after \\right")?;
            if t.tok != close {
                return Err(ReadError::new(
                    t.span,
                    format!("`\\right{}` does not match `\\left{}`", describe(&t.tok), describe(&open_tok)),
                ));
            }
        } else {
            self.expect(close.clone(), "to close the bracket")?;
        }
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        if close == Tok::Bar {
            if items.len() > 1 {
                return Err(ReadError::new(span, "a comma inside |…|"));
            }
            return Ok(Expr::new(Kind::Abs(Box::new(items.pop().expect("one"))), span));
        }
        if items.len() > 1 {
            if close != Tok::RParen {
                return Err(ReadError::new(span, "a tuple must be written in parentheses"));
            }
            return Ok(Expr::new(Kind::Tuple(items), span));
        }
        if self.is(&Tok::Under) {
            return self.composite(span);
        }
        // A bracket only groups; the node it groups answers for the brackets' text too.
        let mut inner = items.pop().expect("one item");
        inner.span = span;
        Ok(inner)
    }

    pub(super) fn bump_any(&mut self, context: &str) -> Result<&'a Token, ReadError> {
        if self.peek().is_none() {
            return Err(ReadError::new(self.here(), format!("the side ends {context}")));
        }
        Ok(self.bump())
    }

    /// The index of the token closing the bracket that opens at `pos`.
    pub(super) fn matching_close(&self) -> Option<usize> {
        let mut depth = 0i32;
        let mut k = self.pos;
        while let Some(t) = self.toks.get(k) {
            match &t.tok {
                Tok::Cmd(c) if c == "left" => {
                    depth += 1;
                    k += 1;
                }
                Tok::Cmd(c) if c == "right" => {
                    depth -= 1;
                    k += 1;
                    if depth == 0 {
                        return Some(k);
                    }
                }
                Tok::LParen | Tok::LBrack | Tok::LCurly => depth += 1,
                Tok::RParen | Tok::RBrack | Tok::RCurly => {
                    depth -= 1;
                    if depth == 0 {
                        return Some(k);
                    }
                }
                _ => {}
            }
            k += 1;
        }
        None
    }

    /// `(…)_i` read as one printed symbol, looked up by its text.
    pub(super) fn composite(&mut self, group: Span) -> Result<Expr, ReadError> {
        let key = squash(self.text(group));
        self.bump(); // `_`
        let sub = self.index()?;
        let Some(sym) = self.nt.particles.get(&key) else {
            return Err(ReadError::new(
                group.join(sub.1),
                format!("`{key}` with a subscript is not a symbol the notation declares"),
            ));
        };
        let sym = sym.clone();
        let span = group.join(sub.1);
        let pres = Pres { key, sub: Some(sub), power: None, span, indices: None };
        self.bind_particle(&pres, &sym)
    }

    /// A subscript: one token, or a braced group read as text.
    pub(super) fn index(&mut self) -> Result<(String, Span), ReadError> {
        match self.peek() {
            Some(Tok::LBrace) => {
                let open = self.bump().span;
                let mut depth = 1;
                let mut text = String::new();
                while depth > 0 {
                    let t = self.bump_any("inside a subscript")?;
                    match t.tok {
                        Tok::LBrace => depth += 1,
                        Tok::RBrace => depth -= 1,
                        _ => {}
                    }
                    if depth > 0 {
                        text.push_str(&describe(&t.tok));
                    }
                }
                let span = open.join(Span { start: open.start, end: self.prev_end() });
                if text.starts_with(',') {
                    return Err(ReadError::new(span, COMMA_DERIVATIVE));
                }
                self.reading.subscripts.push((text.clone(), span));
                Ok((text, span))
            }
            Some(Tok::Letter(_) | Tok::Num(_) | Tok::Cmd(_)) => {
                let t = self.bump();
                self.reading.subscripts.push((describe(&t.tok), t.span));
                Ok((describe(&t.tok), t.span))
            }
            _ => Err(ReadError::new(self.here(), "`_` with no subscript")),
        }
    }

    /// Reads a symbol's base and scripts. `exponents`: parse a power (false when scanning).
    pub(super) fn presentation(&mut self, exponents: bool) -> Result<Option<Pres>, ReadError> {
        let start = self.here();
        let Some(key) = self.base_key()? else { return Ok(None) };
        // A tensor the text defines takes index scripts (V^\mu), not a subscript and a power.
        let defined_tensor =
            self.syms.with_base(&key).any(|e| !e.indices.is_empty()) && self.index_scripts_ahead(false);
        if defined_tensor {
            // Over a field's letter (T^{μν}, T the temperature), only the tensor's own number of
            // indices makes it the tensor: T_μ is the field with an index (refused below), T_i
            // a particle's temperature.
            let over_field = self.nt.fields.contains_key(&key);
            let (at, reading) = (self.pos, over_field.then(|| self.reading.clone()));
            let read = self.field_indices();
            let indices: Option<Vec<(String, bool)>> = match read {
                Ok(list) => Some(list.into_iter().map(|i| (i.name, i.up)).collect()),
                Err(_) if over_field => None,
                Err(e) => return Err(e),
            };
            let fits = |ix: &Vec<(String, bool)>| {
                !over_field || self.syms.with_base(&key).any(|e| e.indices.len() == ix.len())
            };
            match indices {
                Some(indices) if fits(&indices) => {
                    let span = start.join(Span { start: start.start, end: self.prev_end() });
                    return Ok(Some(Pres { key, sub: None, power: None, span, indices: Some(indices) }));
                }
                _ => {
                    self.pos = at;
                    if let Some(r) = reading {
                        self.reading = r;
                    }
                }
            }
        }
        if self.nt.tensors.contains_key(&key) {
            let indices = self.tensor_indices()?;
            let span = start.join(Span { start: start.start, end: self.prev_end() });
            return Ok(Some(Pres { key, sub: None, power: None, span, indices: Some(indices) }));
        }
        let mut key = key;
        let mut sub = None;
        let mut power = None;
        loop {
            if self.is(&Tok::Under) && sub.is_none() {
                self.bump();
                sub = Some(self.index()?);
            } else if self.is(&Tok::Caret) && power.is_none() {
                // T^μ: a field takes no index (a power is a number or an expression of symbols).
                if let Some(f) = self.nt.fields.get(&key).filter(|_| self.index_scripts_ahead(true)) {
                    let name = self.toks.get(self.pos + 1).map(|t| describe(&t.tok)).unwrap_or_default();
                    let name = if name == "{" {
                        self.toks.get(self.pos + 2).map(|t| describe(&t.tok)).unwrap_or_default()
                    } else {
                        name
                    };
                    let at = self.toks[self.pos].span;
                    return Err(ReadError::new(at, self.field_takes_no_index(&key, &f.field, &name)));
                }
                // A^μ of a symbol that is no tensor: say what a tensor needs, not that μ is unbound.
                // (Read without powers, the caller decides: ∂/∂x^μ is the coordinate x^μ.)
                if exponents && self.index_scripts_ahead(true) {
                    let what = if self.declares(&key) {
                        format!("`{key}` takes no index, and its superscript is an index")
                    } else {
                        format!("`{key}` is not declared, and its superscript is an index")
                    };
                    return Err(ReadError::new(
                        start.join(self.toks[self.pos].span),
                        format!(
                            "{what}: a tensor is one the notation declares or one the document defines before its use (`{key}^{{\\mu}} \\equiv …`)"
                        ),
                    ));
                }
                let caret = self.bump().span;
                let star = matches!(self.peek(), Some(Tok::Letter('*')))
                    || (self.is(&Tok::LBrace)
                        && matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::Letter('*')))
                        && matches!(self.toks.get(self.pos + 2).map(|t| &t.tok), Some(Tok::RBrace)));
                // `^{*2}`: the star, and a power in the same script.
                let star_power = !star
                    && exponents
                    && self.is(&Tok::LBrace)
                    && matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::Letter('*')));
                if star_power {
                    let open = self.bump().span; // {
                    self.bump(); // *
                    key.push_str("^*");
                    let e = self.expr()?;
                    self.expect(Tok::RBrace, "to close the exponent")?;
                    let _ = open;
                    power = Some(e);
                    continue;
                }
                if star {
                    if self.is(&Tok::LBrace) {
                        self.bump();
                        self.bump();
                        self.bump();
                    } else {
                        self.bump();
                    }
                    key.push_str("^*");
                } else if exponents {
                    power = Some(self.exponent(caret)?);
                } else {
                    break;
                }
            } else {
                break;
            }
        }
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        Ok(Some(Pres { key, sub, power, span, indices: None }))
    }

    /// A symbol's base as the notation keys it: a letter, a Greek letter, or an accent over
    /// one (`\tilde{v}`); `\dot` over any base (`\dot{\vec{r}}`).
    pub(super) fn base_key(&mut self) -> Result<Option<String>, ReadError> {
        let start = self.here();
        Ok(Some(match self.peek() {
            Some(Tok::Letter(c)) if c.is_ascii_alphabetic() => {
                let c = *c;
                self.bump();
                c.to_string()
            }
            Some(Tok::Cmd(c)) if GREEK.contains(&c.as_str()) || self.nt.functions.contains_key(&format!("\\{c}")) => {
                let c = c.clone();
                self.bump();
                format!("\\{c}")
            }
            Some(Tok::Cmd(c)) if ACCENTS.contains(&c.as_str()) => {
                let c = c.clone();
                self.bump();
                self.expect(Tok::LBrace, &format!("after \\{c}"))?;
                let inner = match self.peek() {
                    Some(Tok::Cmd(a)) if c == "dot" && ACCENTS.contains(&a.as_str()) => {
                        self.base_key()?.expect("an accent starts a base")
                    }
                    Some(Tok::Letter(l)) => {
                        let l = l.to_string();
                        self.bump();
                        l
                    }
                    Some(Tok::Cmd(g)) if GREEK.contains(&g.as_str()) => {
                        let g = format!("\\{g}");
                        self.bump();
                        g
                    }
                    _ => return Err(ReadError::new(self.here(), format!("\\{c}{{…}} takes one letter here"))),
                };
                self.expect(Tok::RBrace, &format!("to close \\{c}{{…}}"))?;
                format!("\\{c}{{{inner}}}")
            }
            Some(Tok::Cmd(c)) => {
                return Err(ReadError::new(start, format!("`\\{c}` is a command outside the subset")));
            }
            _ => return Ok(None),
        }))
    }

    /// A tensor's scripts: each `_` or `^` with one index or a braced list of them.
    pub(super) fn tensor_indices(&mut self) -> Result<Vec<(String, bool)>, ReadError> {
        let mut out = Vec::new();
        let script = |k: usize| matches!(self.toks.get(k).map(|t| &t.tok), Some(Tok::Under | Tok::Caret));
        loop {
            // `\Gamma^{\tau}{}_{\eta\eta}`: an empty group only spaces the scripts.
            if self.is(&Tok::LBrace)
                && matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::RBrace))
                && script(self.pos + 2)
                && !out.is_empty()
            {
                self.pos += 2;
            }
            // `{\Gamma^\tau}_{\eta\eta}`: the group around the symbol and its first scripts.
            if self.braced_tensor.is_some_and(|c| c == self.pos) && script(self.pos + 1) {
                self.braced_tensor = None;
                self.pos += 1;
            }
            if !(self.is(&Tok::Under) || self.is(&Tok::Caret)) {
                break;
            }
            let up = self.bump().tok == Tok::Caret;
            let braced = self.is(&Tok::LBrace);
            if braced {
                self.bump();
            }
            loop {
                let t = self.bump_any("in an index list")?;
                match &t.tok {
                    Tok::Letter(c) if c.is_ascii_alphabetic() => out.push((c.to_string(), up)),
                    Tok::Cmd(c) if GREEK.contains(&c.as_str()) => out.push((format!("\\{c}"), up)),
                    other => {
                        return Err(ReadError::new(
                            t.span,
                            format!("`{}` is not an index (a letter or a Greek letter)", describe(other)),
                        ));
                    }
                }
                if !braced {
                    break;
                }
                if self.is(&Tok::RBrace) {
                    self.bump();
                    break;
                }
            }
        }
        Ok(out)
    }

    fn sum(&mut self) -> Result<Expr, ReadError> {
        use super::notation::IndexRange;
        let start = self.bump().span;
        if !self.is(&Tok::Under) {
            return Err(ReadError::new(start, "a sum needs its index: \\sum_b"));
        }
        self.bump();
        let (index_text, index_span) = self.index()?;
        // `\sum_{b \neq a}`: a sum with an exclusion, which no scene's sum is.
        if let Some((b, a)) = index_text.split_once("\\neq").or_else(|| index_text.split_once("\\ne")) {
            return Err(ReadError::new(
                start.join(index_span),
                format!(
                    "`{}`: a sum that leaves a particle out is not read: write the sum over every {b} and subtract its {b} = {a} term (\\sum_{b} X_{b} - X_{a})",
                    self.text(start.join(index_span))
                ),
            ));
        }
        // `\alpha=1` as lower limit: the index and its lower limit.
        let (name, lower) = match index_text.split_once('=') {
            Some((n, lo)) => (n.to_string(), Some(lo.to_string())),
            None => (index_text, None),
        };
        let upper = if self.is(&Tok::Caret) {
            self.bump();
            Some(self.index()?)
        } else {
            None
        };
        let range = self.nt.index_notation.range(&name);
        let particles = self.nt.indices.sums_particles(&name);
        let every_particle = upper.as_ref().is_some_and(|(u, _)| self.nt.indices.sum_upper.contains(u));
        let numeric = |t: &Option<String>| t.as_deref().and_then(|t| t.parse::<u32>().ok());
        // A sum over coordinates: a spacetime index from 0 to 3, a spatial one from 1 to 2, or
        // bare; and a letter that is also a particle index only with those limits.
        let over_coordinates = match range {
            Some(IndexRange::Spacetime) => !every_particle,
            Some(IndexRange::Spatial) if every_particle => false,
            Some(IndexRange::Spatial) if upper.is_some() => true,
            Some(IndexRange::Spatial) => {
                if particles {
                    return Err(ReadError::new(
                        index_span,
                        format!(
                            "`\\sum_{name}`: `{name}` is both a spatial index (a sum over x, y) and a particle index (a sum over the particles) in this notation: write \\sum_{{{name}=1}}^{{2}} or \\sum_{{{name}=1}}^{{N}}"
                        ),
                    ));
                }
                !self.nt.indices.bare_sum_particles
            }
            Some(IndexRange::Component(_)) => {
                return Err(ReadError::new(
                    index_span,
                    format!("`\\sum_{name}`: `{name}` names one coordinate, not an index to sum over"),
                ));
            }
            None => false,
        };
        if over_coordinates {
            let (lo, hi) = if range == Some(IndexRange::Spatial) { (1, 2) } else { (0, 3) };
            let limits_ok = match (&lower, &upper) {
                (None, None) => true,
                (Some(_), Some((u, _))) => numeric(&lower) == Some(lo) && u.parse::<u32>().ok() == Some(hi),
                _ => false,
            };
            if !limits_ok {
                return Err(ReadError::new(
                    index_span.join(upper.as_ref().map_or(index_span, |u| u.1)),
                    format!(
                        "`\\sum_{name}`: a sum over {} runs from {lo} to {hi} (\\sum_{{{name}={lo}}}^{{{hi}}}, or bare \\sum_{name})",
                        if lo == 1 { "a spatial index (x, y)" } else { "a spacetime index (τ, x, y, η)" }
                    ),
                ));
            }
            return self.index_sum(start, &name, index_span, range.expect("an index"));
        }
        if range.is_none() && !particles && !self.nt.indices.bare_sum_particles {
            return Err(ReadError::new(
                index_span,
                format!(
                    "`{}`: `{name}` is neither a particle index ({}) nor an index of index notation in this notation",
                    self.text(start.join(index_span)),
                    self.nt
                        .indices
                        .particle
                        .iter()
                        .chain(&self.nt.indices.summed)
                        .cloned()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        if range.is_some() && every_particle {
            self.bind(index_span, format!("a sum over the particles (`{name}` is also a spatial index: its upper limit makes it the particles')"));
        } else if range.is_some() {
            // A lenient reading, shown by `read` at its position (not among the report's rules,
            // so the excerpt's records keep their prose).
            self.bind(
                index_span,
                format!(
                    "a sum over the particles (lenient reading bare-sum-particles: `{name}` is also a spatial index)"
                ),
            );
            self.reading.lenient.push(("indices.bare_sum_particles", index_span));
        }
        if let Some(lo) = &lower {
            if lo != "1" {
                return Err(ReadError::new(index_span, format!("a sum from {lo}: only sums from 1 are read")));
            }
        }
        if let Some((u, upper_span)) = &upper {
            if !every_particle {
                return Err(ReadError::new(
                    *upper_span,
                    format!("upper limit `{u}`: the notation does not declare it as every particle"),
                ));
            }
            self.rule("sum-upper");
        }
        if self.lookup_var(&name).is_some() {
            if !self.nt.indices.nested_sum_shadows {
                return Err(ReadError::new(index_span, format!("a nested sum re-uses the index `{name}`")));
            }
            self.rule("nested-sum-shadows");
            self.reading.lenient.push(("indices.nested_sum_shadows", index_span));
        }
        let var = self.next_var;
        self.next_var += 1;
        self.scopes.push((name, var));
        if self.at_terminator() {
            return Err(ReadError::new(self.here(), "a sum with no summand"));
        }
        let body = self.term();
        self.scopes.pop();
        let body = body?;
        let kernel_weighted = kernel_weighted(&body, var);
        let span = start.join(body.span);
        Ok(Expr::new(Kind::SphSum { var, body: Box::new(body), kernel_weighted }, span))
    }

    /// `\Box X`: the d'Alembertian D_μ D^μ X of the Milne metric.
    fn dalembertian(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        if self.at_terminator() || self.is(&Tok::Under) || self.is(&Tok::Caret) {
            return Err(ReadError::new(start, "`\\Box` takes no scripts and acts on the next factor: \\Box T"));
        }
        self.rule("index-notation");
        self.rule("covariant-derivative");
        self.bind(start, "the d'Alembertian D_mu D^mu of the Milne metric".into());
        let of = self.factor()?;
        let span = start.join(of.span);
        let op = self.nt.index_notation.covariant.first().cloned().unwrap_or_else(|| "D".into());
        // One index, contracted: a name no document can print.
        let index = |up| super::expr::FieldIndex {
            name: super::expr::BOX_INDEX.into(),
            up,
            range: super::notation::IndexRange::Spacetime,
        };
        let inner = Expr::new(Kind::Covariant { of: Box::new(of), index: index(true), op: op.clone() }, span);
        Ok(Expr::new(Kind::Covariant { of: Box::new(inner), index: index(false), op }, span))
    }

    /// `\det g` (or `\det g_{\mu\nu}`, `\det(g_{\mu\nu})`): the metric's determinant.
    fn determinant(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        let paren = self.is(&Tok::LParen);
        if paren {
            self.bump();
        }
        let at = self.here();
        let name = self.peek().map(describe).unwrap_or_default();
        let metric = self.nt.tensors.get(&name).is_some_and(|t| t.kind == super::notation::TensorKind::Metric);
        if !metric {
            return Err(ReadError::new(at, "`\\det` is read of the metric only: \\det g"));
        }
        self.bump();
        let scripts = self.tensor_indices()?;
        if !(scripts.is_empty() || scripts.len() == 2 && scripts.iter().all(|i| !i.1)) {
            return Err(ReadError::new(at, "`\\det` of the metric: \\det g or \\det g_{\\mu\\nu}"));
        }
        if paren {
            self.expect(Tok::RParen, "to close \\det(…)")?;
        }
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        self.bind(span, format!("the determinant of the metric {name}"));
        Ok(Expr::new(Kind::MetricDet { symbol: name }, span))
    }

    /// Σ_μ X over a coordinate index: the sum made explicit (`Kind::IndexSum`).
    fn index_sum(
        &mut self,
        start: Span,
        name: &str,
        span: Span,
        range: super::notation::IndexRange,
    ) -> Result<Expr, ReadError> {
        if self.lookup_var(name).is_some() {
            return Err(ReadError::new(span, format!("`{name}` is also the index of a sum around this one")));
        }
        if self.at_terminator() {
            return Err(ReadError::new(self.here(), "a sum with no summand"));
        }
        self.rule("index-sum");
        self.rule("index-notation");
        let body = self.term()?;
        let span = start.join(body.span);
        let index = super::expr::FieldIndex { name: name.to_string(), up: false, range };
        Ok(Expr::new(Kind::IndexSum { index, body: Box::new(body) }, span))
    }

    fn nabla(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        // ∇_a names its particle's position: no other reading of it is checked. ∇_i of a
        // sum's i names that particle (in an equation about every particle, only a's is read).
        let mut explicit = false;
        let mut wrt = None;
        let subscripted = self.is(&Tok::Under);
        // ∇^μ: ∇ is the spatial gradient at fixed τ, with no upper index (∇² is the Laplacian).
        let squared = matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::Num(x)) if *x == 2.0);
        if self.is(&Tok::Caret) && !squared {
            return Err(ReadError::new(
                start.join(self.here()),
                "`\\nabla^…`: ∇ is the spatial gradient ∂/∂r at fixed τ and takes no upper index; write \\partial^\\mu X for the vector of derivatives",
            ));
        }
        if subscripted {
            self.bump();
            let (sub, span) = self.index()?;
            explicit = self.nt.indices.particle.contains(&sub);
            wrt = match self.lookup_var(&sub) {
                Some(v) => Some(v),
                None if explicit => {
                    let c = sub.chars().next().expect("one letter");
                    self.reading.particles.insert(c);
                    self.rule("particle-index");
                    Some(super::expr::particle_var(c))
                }
                None if self.point.contains(&sub) => {
                    self.lenient_point(&sub, span);
                    None
                }
                None => return self.nabla_component(start, &sub, span),
            };
            self.reading.nabla_subscripts.push((sub, span));
        }
        let in_sum = !self.scopes.is_empty() && !explicit;
        // ∇ · X, the divergence; ∇² X = ∇ · ∇X, the Laplacian (in the plane).
        let divergence = !subscripted && self.is_cmd("cdot");
        let laplacian = !subscripted
            && self.is(&Tok::Caret)
            && matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::Num(x)) if *x == 2.0);
        if divergence || laplacian {
            self.bump();
            if laplacian {
                self.bump();
            }
            if self.at_terminator() {
                return Err(ReadError::new(start, "`\\nabla` with nothing to act on"));
            }
            self.rule("vector-calculus");
            let of = self.factor()?;
            let span = start.join(of.span);
            let of = if laplacian { Expr::new(Kind::Grad { of: Box::new(of), in_sum, wrt: None }, span) } else { of };
            return Ok(Expr::new(Kind::Div { of: Box::new(of), in_sum }, span));
        }
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(start, "`\\nabla` with nothing to act on"));
        }
        self.rule("gradient");
        let of = self.factor()?;
        let span = start.join(of.span);
        Ok(Expr::new(Kind::Grad { of: Box::new(of), in_sum: !self.scopes.is_empty() && !explicit, wrt }, span))
    }

    /// `∇_x X`, `∇_i X` (a subscript that names no particle and no point): a component of
    /// the spatial gradient, ∂_x X (∂_i X); a time-like or spacetime subscript has no reading.
    fn nabla_component(&mut self, start: Span, sub: &str, span: Span) -> Result<Expr, ReadError> {
        use super::notation::IndexRange;
        let range = match self.nt.index_notation.range(sub) {
            Some(r @ (IndexRange::Component(1 | 2) | IndexRange::Spatial)) => r,
            Some(IndexRange::Component(_)) => {
                return Err(ReadError::new(
                    span,
                    format!(
                        "`\\nabla_{sub}`: ∇ is the spatial gradient (x, y) at fixed τ; write \\partial_{{{sub}}} X for this component"
                    ),
                ));
            }
            Some(_) => {
                return Err(ReadError::new(
                    span,
                    format!(
                        "`\\nabla_{sub}`: ∇ is the spatial gradient (x, y) at fixed τ, and `{sub}` a spacetime index; write \\partial_{{{sub}}} X (or a spatial index: \\nabla_i X)"
                    ),
                ));
            }
            None => {
                return Err(ReadError::new(
                    span,
                    format!(
                        "`\\nabla_{sub}`: `{sub}` names no particle ({}), no point, no coordinate and no index the notation declares",
                        self.nt.indices.particle.join(", ")
                    ),
                ));
            }
        };
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(start, "`\\nabla` with nothing to act on"));
        }
        self.rule("nabla-component");
        self.rule("index-notation");
        let index = super::expr::FieldIndex { name: sub.to_string(), up: false, range };
        let of = self.factor()?;
        let span = start.join(of.span);
        Ok(Expr::new(Kind::Partial { of: Box::new(of), index }, span))
    }

    fn underbrace(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        self.expect(Tok::LBrace, "after \\underbrace")?;
        let inner = self.expr()?;
        self.expect(Tok::RBrace, "to close \\underbrace{…}")?;
        self.expect(Tok::Under, "after \\underbrace{…}: the value it claims, _{=k}")?;
        self.expect(Tok::LBrace, "before the claimed value")?;
        self.expect(Tok::Eq, "before the claimed value")?;
        let value = self.expr()?;
        self.expect(Tok::RBrace, "to close the claimed value")?;
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        Ok(Expr::new(Kind::Underbrace(Box::new(inner), Box::new(value)), span))
    }

    /// \frac{a}{b}, or a derivative: \frac{\partial X}{\partial v}, \frac{\partial}{\partial v} F,
    /// \frac{dX}{dτ}, \frac{d}{dτ} F.
    /// `\partial`, `d` or `\mathrm{d}` at token `k`: (total?, its length in tokens).
    fn op_at(&self, k: usize) -> Option<(bool, usize)> {
        match self.toks.get(k).map(|t| &t.tok) {
            Some(Tok::Cmd(c)) if c == "partial" => Some((false, 1)),
            Some(Tok::Letter('d')) => Some((true, 1)),
            Some(Tok::Cmd(c)) if c == "mathrm" => {
                let d = matches!(self.toks.get(k + 1).map(|t| &t.tok), Some(Tok::LBrace))
                    && matches!(self.toks.get(k + 2).map(|t| &t.tok), Some(Tok::Letter('d')))
                    && matches!(self.toks.get(k + 3).map(|t| &t.tok), Some(Tok::RBrace));
                d.then_some((true, 4))
            }
            _ => None,
        }
    }

    /// \frac{a}{b}, or a derivative: \frac{\partial X}{\partial v}, \frac{\partial}{\partial v} F,
    /// \frac{dX}{dτ} (or \mathrm{d}), \frac{d}{dτ} F.
    fn frac(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        // Where the denominator starts: after the numerator's matching brace.
        let num_op = if self.is(&Tok::LBrace) { self.op_at(self.pos + 1) } else { None };
        let den_op = num_op.and_then(|_| {
            let mut depth = 0;
            let mut k = self.pos;
            while let Some(t) = self.toks.get(k) {
                match t.tok {
                    Tok::LBrace => depth += 1,
                    Tok::RBrace => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    _ => {}
                }
                k += 1;
            }
            if matches!(self.toks.get(k + 1).map(|t| &t.tok), Some(Tok::LBrace)) { self.op_at(k + 2) } else { None }
        });
        if let (Some(a), Some(b)) = (num_op, den_op) {
            if a.0 == b.0 {
                return self.derivative(start, a, b.1);
            }
        }
        self.expect(Tok::LBrace, "after \\frac")?;
        let num = self.expr()?;
        self.expect(Tok::RBrace, "to close the numerator")?;
        self.expect(Tok::LBrace, "before the denominator")?;
        let den = self.expr()?;
        self.expect(Tok::RBrace, "to close the denominator")?;
        let span = start.join(Span { start: start.start, end: self.prev_end() });
        Ok(Expr::new(Kind::Frac(Box::new(num), Box::new(den)), span))
    }

    /// `\frac{\partial^2 X}{\partial x \partial y}` and `\frac{\partial^2 X}{\partial \tau^2}`
    /// (or with X after the fraction): two partial derivatives in the coordinates, the
    /// denominator's second variable applied first (they commute).
    fn second_derivative(&mut self, start: Span, total: bool, den_len: usize) -> Result<Expr, ReadError> {
        const ONLY: &str = "only second partial derivatives in the coordinates are read: \\frac{\\partial^2 X}{\\partial x \\partial y}, \\frac{\\partial^2 X}{\\partial \\tau^2}";
        let caret = self.here();
        self.bump(); // ^
        let braced = self.is(&Tok::LBrace);
        if braced {
            self.bump();
        }
        if total || !matches!(self.toks.get(self.pos).map(|t| &t.tok), Some(Tok::Num(x)) if *x == 2.0) {
            return Err(ReadError::new(caret, ONLY));
        }
        self.bump();
        if braced {
            self.expect(Tok::RBrace, "to close the derivative's order")?;
        }
        let of = if self.is(&Tok::RBrace) { None } else { Some(self.expr()?) };
        self.expect(Tok::RBrace, "to close the derivative's numerator")?;
        self.bump(); // {
        self.pos += den_len;
        // A coordinate, and whether it is squared (`\tau^2`, read as its power).
        let coordinate = |p: &mut Self| -> Result<(usize, Span, bool), ReadError> {
            let at = p.here();
            let var =
                p.presentation(true)?.ok_or_else(|| ReadError::new(at, "a derivative with respect to nothing"))?;
            let squared = match &var.power {
                None => false,
                Some(e) if matches!(e.kind, Kind::Num(x) if x == 2.0) => true,
                Some(e) => {
                    return Err(ReadError::new(e.span, "the numerator says ∂²: the denominator is ∂v² or ∂v ∂w"));
                }
            };
            match p.nt.coordinate(&var.key) {
                Some(k) if var.sub.is_none() => Ok((k, var.span, squared)),
                _ => Err(ReadError::new(var.span, ONLY)),
            }
        };
        let (first, first_span, squared) = coordinate(self)?;
        let second = if squared {
            first
        } else if self.is(&Tok::Caret) {
            let at = self.here();
            self.bump();
            let braced = self.is(&Tok::LBrace);
            if braced {
                self.bump();
            }
            if !matches!(self.toks.get(self.pos).map(|t| &t.tok), Some(Tok::Num(x)) if *x == 2.0) {
                return Err(ReadError::new(at, "the numerator says ∂²: the denominator is ∂v² or ∂v ∂w"));
            }
            self.bump();
            if braced {
                self.expect(Tok::RBrace, "to close the power")?;
            }
            first
        } else if self.op_at(self.pos).is_some_and(|(d, _)| !d) {
            self.pos += 1;
            let (k, at, squared) = coordinate(self)?;
            if squared {
                return Err(ReadError::new(at, "the numerator says ∂²: the denominator is ∂v² or ∂v ∂w"));
            }
            k
        } else {
            return Err(ReadError::new(first_span, "the numerator says ∂²: the denominator is ∂v² or ∂v ∂w"));
        };
        self.expect(Tok::RBrace, "after the variables of differentiation")?;
        let frac_span = start.join(Span { start: start.start, end: self.prev_end() });
        let of = match of {
            Some(e) => e,
            None => {
                if self.at_terminator() {
                    return Err(ReadError::new(frac_span, "a derivative operator with nothing to act on"));
                }
                self.factor()?
            }
        };
        let span = frac_span.join(of.span);
        let inner = Expr::new(Kind::Deriv { wrt: second, of: Box::new(of), total: false }, span);
        Ok(Expr::new(Kind::Deriv { wrt: first, of: Box::new(inner), total: false }, span))
    }

    fn derivative(&mut self, start: Span, (total, num_len): (bool, usize), den_len: usize) -> Result<Expr, ReadError> {
        self.bump(); // {
        self.pos += num_len; // \partial, d or \mathrm{d}
        if self.is(&Tok::Caret) {
            return self.second_derivative(start, total, den_len);
        }
        let of = if self.is(&Tok::RBrace) { None } else { Some(self.expr()?) };
        self.expect(Tok::RBrace, "to close the derivative's numerator")?;
        self.bump(); // {
        self.pos += den_len;
        let var = self
            .presentation(false)?
            .ok_or_else(|| ReadError::new(self.here(), "a derivative with respect to nothing"))?;
        // ∂X/∂x^μ: the coordinate x^μ, so ∂_μ X (a lower index).
        // (A presentation read without powers stops past the `^` it finds. It read at least
        // the variable's letter, after the `\frac{…}{`, so pos - 1 is a token of the variable.)
        if var.key == "x" && var.sub.is_none() && self.toks[self.pos - 1].tok == Tok::Caret {
            self.pos -= 1;
        }
        if var.key == "x" && var.sub.is_none() && self.is(&Tok::Caret) && self.index_scripts_ahead(true) {
            let here = self.here();
            let list = self.field_indices()?;
            let [index] = list.as_slice() else {
                return Err(ReadError::new(here, "∂/∂x^μ takes one index"));
            };
            let index = super::expr::FieldIndex { up: false, ..index.clone() };
            self.expect(Tok::RBrace, "after the variable of differentiation")?;
            let frac_span = start.join(Span { start: start.start, end: self.prev_end() });
            let of = match of {
                Some(e) => e,
                None if self.at_terminator() => {
                    return Err(ReadError::new(frac_span, "a derivative operator with nothing to act on"));
                }
                None => self.factor()?,
            };
            self.rule("index-notation");
            let span = frac_span.join(of.span);
            return Ok(Expr::new(Kind::Partial { of: Box::new(of), index }, span));
        }
        self.expect(Tok::RBrace, "after the variable of differentiation")?;
        let frac_span = start.join(Span { start: start.start, end: self.prev_end() });
        let var_text = self.text(var.span).to_string();
        let operand = |p: &mut Self, of: Option<Expr>| -> Result<Expr, ReadError> {
            match of {
                Some(e) => Ok(e),
                None => {
                    if p.at_terminator() {
                        return Err(ReadError::new(frac_span, "a derivative operator with nothing to act on"));
                    }
                    p.factor()
                }
            }
        };
        // d/dt where the notation names t the time argument ((s/σ)_i(t)): t is τ there.
        let time_argument = var.sub.is_none() && self.nt.indices.time_argument.as_deref() == Some(var.key.as_str());
        if time_argument {
            self.rule("time-derivative");
        }
        if let Some(wrt) = self.nt.coordinate(&var.key).or(time_argument.then_some(0)) {
            if var.sub.is_some() {
                return Err(ReadError::new(var.span, format!("∂/∂{var_text}: the coordinate takes no subscript")));
            }
            if total && wrt != 0 {
                return Err(ReadError::new(var.span, "d/dx and d/dy are not declared; write ∂/∂x"));
            }
            let of = operand(self, of)?;
            let on_flows = self.premise.is_some_and(|p| p.scenes == super::notation::Scenes::Flow);
            if total && on_flows {
                // A flow has a velocity at every point: d/dτ follows it (DESIGN: d/dτ along
                // the flow = ∂_τ + v^i ∂_i).
                self.rule("along-the-flow");
                self.bind(
                    frac_span,
                    format!("d/d{var_text} along the flow, ∂_τ + v^i ∂_i with v^i = u^i/u^τ (D/γ on a scalar)"),
                );
                let span = frac_span.join(of.span);
                return Ok(Expr::new(Kind::Deriv { wrt, of: Box::new(of), total }, span));
            }
            if total && depends_on_field_point(&of) {
                return Err(ReadError::new(
                    of.span,
                    "d/dτ of a quantity at the field point: total (along what flow?) or partial? The notation declares d/dτ for particle quantities and quantities at a particle (X_a); write ∂/∂τ",
                ));
            }
            if total {
                self.rule("total-derivative");
            }
            let span = frac_span.join(of.span);
            return Ok(Expr::new(Kind::Deriv { wrt, of: Box::new(of), total }, span));
        }
        if total {
            return Err(ReadError::new(var.span, format!("d/d{var_text}: only d/dτ is declared")));
        }
        // ∂X/∂Y between functions of the thermodynamic state alone: along the EOS (∂T/∂s the
        // model's own; a particle's state when both carry its subscript, ∂T_a/∂s_a).
        let not_declared = || {
            ReadError::new(
                var.span,
                format!(
                    "a derivative with respect to `{var_text}`: the notation declares ∂/∂τ, ∂/∂x, ∂/∂y, and derivatives between functions of the thermodynamic state ({}) only",
                    self.nt.eos.state.join(", ")
                ),
            )
        };
        let Ok((wrt, _)) = self.bind_symbol(&var) else { return Err(not_declared()) };
        let of = operand(self, of)?;
        let (of_in, wrt_in, at) = match (&of.kind, &wrt.kind) {
            (Kind::At { of: x, var: a }, Kind::At { of: y, var: b }) if a == b => {
                ((**x).clone(), (**y).clone(), Some(*a))
            }
            _ => (of.clone(), wrt.clone(), None),
        };
        if !self.thermo(&wrt_in) {
            return Err(not_declared());
        }
        if !self.thermo(&of_in) {
            return Err(ReadError::new(
                of.span,
                format!(
                    "∂/∂{var_text} of a quantity that is not a function of the thermodynamic state alone ({}, at the same point): no derivative along the EOS is declared",
                    self.nt.eos.state.join(", ")
                ),
            ));
        }
        let span = frac_span.join(of.span);
        let t_by_s = matches!(of_in.kind, Kind::Field(0))
            && matches!(wrt_in.kind, Kind::Field(1))
            && self.nt.derivatives.get("T/s") == Some(&super::notation::DerivativeKind::Eos);
        let inner = if t_by_s {
            self.rule("eos-derivative");
            self.bind(frac_span, "dT/ds along the equation of state".into());
            Expr::new(Kind::EosDeriv, frac_span)
        } else {
            self.rule("eos");
            self.bind(frac_span, format!("∂/∂{var_text} along the equation of state"));
            Expr::new(Kind::ThermoDeriv { of: Box::new(of_in), wrt: Box::new(wrt_in) }, span)
        };
        Ok(match at {
            Some(var) => Expr::new(Kind::At { of: Box::new(inner), var }, span),
            None => inner,
        })
    }
}
