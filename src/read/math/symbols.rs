//! Defined symbols: those a document defines (with `\equiv`, `:=`, `\coloneqq`, or by an
//! equation the notation names, c_α by Eq. 308) and those the notation defines in LaTeX
//! (W_{ab}; P, ε, w, c_s² for the scene's equation of state). The parser binds a use of one
//! to its entry here; the evaluator reads it through its `Definition`.

use super::{Expr, Span};

/// What a defined symbol's subscript is.
#[derive(Clone, Debug, PartialEq)]
pub enum SubPattern {
    /// None, or one that names the field point (c_α): the symbol is a quantity at the point.
    Plain,
    /// Part of the name (the s of c_s).
    Literal(String),
    /// Particle indices the definition is written in (W_{ab}): each use binds them to its own.
    Params(Vec<char>),
}

/// One defined symbol, as the parser sees it.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The definition's key in the program.
    pub key: String,
    /// The printed base (`c`, `\mathcal{F}`, `W`).
    pub base: String,
    pub sub: SubPattern,
    /// The power it is defined with (c_s^2): a use with another power raises it.
    pub power: Option<f64>,
    /// A function of the thermodynamic state alone (so a derivative along the EOS applies).
    pub thermo: bool,
    /// Where it is defined, in words ("Eq. 12", "the notation").
    pub origin: String,
    /// The equation (by position in the document) that defines it; None for the notation and
    /// for a symbol the notation says an equation defines (usable anywhere).
    pub at: Option<usize>,
    /// The definiendum's span in the document.
    pub span: Option<Span>,
    /// Why its right side does not read (a use is then an error naming it).
    pub broken: Option<String>,
    /// A tensor the text defines (V^μ ≡ ∂^μ T): the definiendum's indices.
    pub indices: Vec<super::expr::FieldIndex>,
}

impl Entry {
    /// The symbol as printed in words: base, subscript, power.
    pub fn spelled(&self) -> String {
        let mut s = self.base.clone();
        match &self.sub {
            SubPattern::Plain => {}
            SubPattern::Literal(l) => s.push_str(&format!("_{l}")),
            SubPattern::Params(ps) => s.push_str(&format!("_{{{}}}", ps.iter().collect::<String>())),
        }
        // As LaTeX writes it: a run of upper (lower) indices is one superscript (subscript).
        let mut k = 0;
        while k < self.indices.len() {
            let up = self.indices[k].up;
            let run = self.indices[k..].iter().take_while(|i| i.up == up).count();
            let names: String = self.indices[k..k + run].iter().map(|i| i.name.as_str()).collect();
            s.push_str(&format!("{}{{{names}}}", if up { "^" } else { "_" }));
            k += run;
        }
        if let Some(p) = self.power {
            s.push_str(&format!("^{}", super::expr::format_num(p)));
        }
        s
    }
}

/// The defined symbols of one program.
#[derive(Clone, Debug, Default)]
pub struct Symbols {
    pub entries: Vec<Entry>,
}

impl Symbols {
    /// The entries printed with `base`.
    pub fn with_base<'a>(&'a self, base: &'a str) -> impl Iterator<Item = &'a Entry> + 'a {
        self.entries.iter().filter(move |e| e.base == base)
    }
}

/// A definition as the evaluator reads it: the variables of its particle indices, and its
/// right side, for any EOS or for each EOS kind it is defined for.
#[derive(Clone, Debug)]
pub struct Definition {
    pub symbol: String,
    pub params: Vec<usize>,
    /// (EOS kind, right side); None: for every EOS.
    pub bodies: Vec<(Option<String>, Expr)>,
    /// A tensor's indices, as its left side prints them (its right side's free indices).
    pub indices: Vec<super::expr::FieldIndex>,
}

impl Definition {
    /// The right side for a scene whose EOS is `eos_kind`.
    pub fn body(&self, eos_kind: &str) -> Option<&Expr> {
        self.bodies.iter().find(|(k, _)| k.as_deref().is_none_or(|k| k == eos_kind)).map(|(_, e)| e)
    }
}

/// The key of a notation tensor's definition of `rank` (Δ^{μν}) among a program's definitions.
pub fn defined_tensor_key(symbol: &str, rank: usize) -> String {
    format!("notation tensor: {symbol} of rank {rank}")
}

/// A subscript's indices: `ab` → [a, b]; `\alpha\beta` → [\alpha, \beta].
pub fn split_indices(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\\' {
            let mut name = String::from("\\");
            while let Some(&n) = chars.peek() {
                if !n.is_ascii_alphabetic() {
                    break;
                }
                name.push(n);
                chars.next();
            }
            out.push(name);
        } else if !c.is_whitespace() {
            out.push(c.to_string());
        }
    }
    out
}
