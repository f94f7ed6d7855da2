//! The grammar of index notation on the fields: ∂_μ X and ∂^μ X, the covariant derivative
//! D_μ X (its symbols as the notation declares), a tensor the text defines (V^μ ≡ …) and its
//! uses, and the indices themselves — each a name the notation's `index_notation` declares
//! (a spacetime index, a spatial one, or a coordinate's name for one component). A name it
//! does not declare is an error at its column, never a guess.

use super::ReadError;
use super::expr::{FieldIndex, IndexRange};
use super::lex::Tok;
use super::parse::{Definiendum, GREEK, Parser};
use super::{Expr, Kind, Span};

impl Parser<'_> {
    /// The name of an index token (a letter or a Greek letter), if it is one.
    fn index_name(&self, k: usize) -> Option<String> {
        match self.toks.get(k).map(|t| &t.tok) {
            Some(Tok::Letter(c)) if c.is_ascii_alphabetic() => Some(c.to_string()),
            Some(Tok::Cmd(c)) if GREEK.contains(&c.as_str()) => Some(format!("\\{c}")),
            _ => None,
        }
    }

    /// Whether scripts start here (`_` or `^`) and hold only names the notation declares as
    /// indices (`free`: spacetime or spatial ones only, no component names).
    pub(super) fn index_scripts_ahead(&self, free: bool) -> bool {
        self.index_scripts_at(self.pos, free)
    }

    fn index_scripts_at(&self, mut k: usize, free: bool) -> bool {
        let mut any = false;
        let declared = |name: &str| match self.nt.index_notation.range(name) {
            Some(IndexRange::Component(_)) => !free,
            Some(_) => true,
            None => false,
        };
        while matches!(self.toks.get(k).map(|t| &t.tok), Some(Tok::Under | Tok::Caret)) {
            k += 1;
            if matches!(self.toks.get(k).map(|t| &t.tok), Some(Tok::LBrace)) {
                k += 1;
                let mut n = 0;
                while let Some(name) = self.index_name(k) {
                    if !declared(&name) {
                        return false;
                    }
                    n += 1;
                    k += 1;
                }
                if n == 0 || !matches!(self.toks.get(k).map(|t| &t.tok), Some(Tok::RBrace)) {
                    return false;
                }
                k += 1;
            } else {
                match self.index_name(k) {
                    Some(name) if declared(&name) => k += 1,
                    _ => return false,
                }
            }
            any = true;
        }
        any
    }

    /// One index name as the notation's index notation reads it.
    fn field_index(&self, name: &str, up: bool, span: Span) -> Result<FieldIndex, ReadError> {
        let ix = &self.nt.index_notation;
        let Some(range) = ix.range(name) else {
            let what = if self.point.iter().any(|p| p == name) || self.nt.indices.particle.iter().any(|p| p == name) {
                format!("`{name}` is the notation's point or particle index, not an index of index notation")
            } else {
                format!("`{name}` is not an index the notation declares")
            };
            return Err(ReadError::new(
                span,
                format!(
                    "{what} (spacetime: {}; spatial: {}; components: {})",
                    ix.spacetime.join(" "),
                    ix.spatial.join(" "),
                    ix.components.join(" ")
                ),
            ));
        };
        if range == IndexRange::Spatial && self.lookup_var(name).is_some() {
            return Err(ReadError::new(
                span,
                format!(
                    "`{name}` is both a spatial index and the index of a sum around it: rename one (the notation decides neither)"
                ),
            ));
        }
        Ok(FieldIndex { name: name.to_string(), up, range })
    }

    /// Scripts of indices: each `_` or `^` with one index or a braced list.
    pub(super) fn field_indices(&mut self) -> Result<Vec<FieldIndex>, ReadError> {
        let mut out = Vec::new();
        while self.is(&Tok::Under) || self.is(&Tok::Caret) {
            let up = self.bump().tok == Tok::Caret;
            let braced = self.is(&Tok::LBrace);
            if braced {
                self.bump();
            }
            loop {
                let span = self.here();
                let Some(name) = self.index_name(self.pos) else {
                    let what = match self.peek() {
                        Some(Tok::LParen | Tok::RParen) => {
                            "symmetrization over indices, (\\mu\\nu), is not read: write its terms out, \\frac{1}{2}(\\partial_\\mu V_\\nu + \\partial_\\nu V_\\mu)"
                        }
                        Some(Tok::LBrack | Tok::RBrack) => {
                            "antisymmetrization over indices, [\\mu\\nu], is not read: write its terms out, \\frac{1}{2}(\\partial_\\mu V_\\nu - \\partial_\\nu V_\\mu)"
                        }
                        Some(Tok::Comma) => super::parse::COMMA_DERIVATIVE,
                        Some(Tok::Num(_)) if !up => "a number is no index here",
                        Some(Tok::Num(_)) => {
                            "a power of an operator (\\partial^2) is not read: write \\partial_\\mu \\partial^\\mu X (or \\Box X), or \\nabla^2 X for the Laplacian in the plane"
                        }
                        _ => "expected an index (a letter or a Greek letter)",
                    };
                    return Err(ReadError::new(span, what));
                };
                self.bump();
                out.push(self.field_index(&name, up, span)?);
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

    /// A definition's left side with index scripts (V^μ, n_μ): a tensor the text defines.
    /// None (nothing read) for any other left side.
    pub(super) fn tensor_definiendum(&mut self) -> Result<Option<Definiendum>, ReadError> {
        let start = self.pos;
        let span0 = self.here();
        let Some(base) = self.base_key()? else { return Ok(None) };
        if self.nt.tensors.contains_key(&base) || !self.index_scripts_ahead(true) {
            self.pos = start;
            return Ok(None);
        }
        let indices = self.field_indices()?;
        let mut names: Vec<&str> = indices.iter().map(|i| i.name.as_str()).collect();
        names.sort_unstable();
        if names.windows(2).any(|w| w[0] == w[1]) {
            return Err(ReadError::new(span0, "a defined tensor's indices are distinct"));
        }
        let span = span0.join(Span { start: span0.start, end: self.prev_end() });
        Ok(Some(Definiendum { base, sub: None, power: None, span, indices }))
    }

    /// `\partial_μ X`, `\partial^μ X`: acts on the next factor, as ∇ does.
    pub(super) fn partial(&mut self) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        if !(self.is(&Tok::Under) || self.is(&Tok::Caret)) {
            return Err(ReadError::new(
                start,
                "`\\partial` outside a \\frac{\\partial …}{\\partial …} needs an index: \\partial_\\mu X",
            ));
        }
        let index = self.one_index(start)?;
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(start, "`\\partial` with nothing to act on"));
        }
        self.rule("index-notation");
        let of = self.factor()?;
        let span = start.join(of.span);
        Ok(Expr::new(Kind::Partial { of: Box::new(of), index }, span))
    }

    /// `D_μ X` (a symbol the notation declares covariant): the covariant derivative.
    pub(super) fn covariant(&mut self, op: String) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        let index = self.one_index(start)?;
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(start, format!("`{op}` with nothing to act on")));
        }
        self.rule("index-notation");
        self.rule("covariant-derivative");
        let of = self.factor()?;
        let span = start.join(of.span);
        Ok(Expr::new(Kind::Covariant { of: Box::new(of), index, op }, span))
    }

    /// `D X` (a symbol the notation declares comoving, with no index): u^μ D_μ X.
    pub(super) fn comoving(&mut self, op: String) -> Result<Expr, ReadError> {
        let start = self.bump().span;
        if self.at_terminator() || self.is_cmd("cdot") {
            return Err(ReadError::new(start, format!("`{op}` with nothing to act on")));
        }
        self.rule("comoving");
        let of = self.factor()?;
        let span = start.join(of.span);
        self.bind(start, format!("the derivative along the flow, {op} X = u^mu D_mu X"));
        Ok(Expr::new(Kind::Comoving { of: Box::new(of), op }, span))
    }

    /// Whether a comoving-derivative symbol without an index starts here (`D \epsilon`): a
    /// letter (the notation's check holds its entries to one).
    pub(super) fn comoving_ahead(&self) -> Option<String> {
        let Some(Tok::Letter(c)) = self.toks.get(self.pos).map(|t| &t.tok) else {
            return None;
        };
        let name = c.to_string();
        let declared = self.nt.flow.comoving.iter().any(|c| *c == name);
        let scripted = matches!(self.toks.get(self.pos + 1).map(|t| &t.tok), Some(Tok::Under | Tok::Caret));
        (declared && !scripted).then_some(name)
    }

    /// The one index of an operator's script (`_\mu`, `^{\nu}`).
    fn one_index(&mut self, op: Span) -> Result<FieldIndex, ReadError> {
        let here = self.here();
        let list = self.field_indices()?;
        match list.as_slice() {
            [one] => Ok(one.clone()),
            _ => Err(ReadError::new(
                here.join(Span { start: here.start, end: self.prev_end() }).join(op),
                "a derivative takes one index: write \\partial_\\mu \\partial_\\nu for two",
            )),
        }
    }

    /// Whether a covariant-derivative symbol with its index starts here (`D_\mu`).
    pub(super) fn covariant_ahead(&self) -> Option<String> {
        let name = match self.toks.get(self.pos).map(|t| &t.tok) {
            Some(Tok::Letter(c)) => c.to_string(),
            Some(Tok::Cmd(c)) => format!("\\{c}"),
            _ => return None,
        };
        let declared = self.nt.index_notation.covariant.iter().any(|c| *c == name);
        (declared && self.index_scripts_at(self.pos + 1, false)).then_some(name)
    }
}
