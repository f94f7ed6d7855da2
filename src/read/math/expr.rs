//! The expression tree of one printed side, bound to the model by the notation. Groups are
//! transparent (a bracket only groups); every node keeps the span of its printed text.

use super::Span;
pub use super::kinds::{Function, IndexRange, TensorKind};

/// A quantity of particle i inside an SPH sum (docs/conventions.md, "The scene model").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParticleQ {
    /// ν_i, the constant weight (Eq. 312).
    Nu,
    /// σ_i(τ) = Σ_j ν_j W(|r_i(τ) − r_j(τ)|), the particle's own density.
    Sigma,
    /// v_i(τ) = dr_i/dτ, a 2-vector.
    Velocity,
    /// r_i(τ), a 2-vector.
    Position,
    /// (s/σ)_i(τ).
    SOverSigma,
}

impl ParticleQ {
    pub fn name(self) -> &'static str {
        match self {
            ParticleQ::Nu => "nu",
            ParticleQ::Sigma => "sigma",
            ParticleQ::Velocity => "velocity",
            ParticleQ::Position => "position",
            ParticleQ::SOverSigma => "s_over_sigma",
        }
    }
    pub fn from_name(s: &str) -> Option<Self> {
        [ParticleQ::Nu, ParticleQ::Sigma, ParticleQ::Velocity, ParticleQ::Position, ParticleQ::SOverSigma]
            .into_iter()
            .find(|q| q.name() == s)
    }
    /// The canonical spelling (re-read by the default notation).
    fn latex(self) -> &'static str {
        match self {
            ParticleQ::Nu => r"\nu",
            ParticleQ::Sigma => r"\sigma",
            ParticleQ::Velocity => r"\vec{v}",
            ParticleQ::Position => r"\mathbf{r}",
            ParticleQ::SOverSigma => r"\left(\frac{s}{\sigma}\right)",
        }
    }
}

/// The fields at the field point (docs/conventions.md, "The fields"), in `model::FIELD_NAMES` order.
pub const FIELD_LATEX: [(&str, &str); 6] = [
    ("T", "T"),
    ("s", "s"),
    ("s_star", "s^*"),
    ("sigma_star", r"\sigma^*"),
    ("vtilde", r"\tilde{v}"),
    ("gamma", r"\gamma"),
];

pub const COORD_LATEX: [&str; 3] = [r"\tau", "x", "y"];

/// An index of index notation on the fields: its printed name, whether it is upper, and
/// what it ranges over (the notation's `index_notation`).
#[derive(Clone, Debug, PartialEq)]
pub struct FieldIndex {
    pub name: String,
    pub up: bool,
    pub range: IndexRange,
}

impl FieldIndex {
    pub fn script(&self) -> String {
        format!("{}{{{}}}", if self.up { "^" } else { "_" }, self.name)
    }
}

/// Indices in printed order, consecutive ones of one position in one script (`^{\mu\nu}`:
/// `T^{\mu}^{\nu}` would not read back).
fn write_indices(s: &mut String, indices: &[(String, bool)]) {
    let mut k = 0;
    while k < indices.len() {
        let up = indices[k].1;
        let mut group = String::new();
        let mut after_command = false;
        while k < indices.len() && indices[k].1 == up {
            // `\mu x`, not `\mux` (a command the reader would not know).
            if after_command && indices[k].0.starts_with(|c: char| c.is_ascii_alphabetic()) {
                group.push(' ');
            }
            after_command = indices[k].0.starts_with('\\');
            group.push_str(&indices[k].0);
            k += 1;
        }
        s.push_str(&format!("{}{{{group}}}", if up { "^" } else { "_" }));
    }
}

/// The contracted index of `\Box X` = D_μ D^μ X: a name no document can print.
pub const BOX_INDEX: &str = "\\Box";

#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    Num(f64),
    /// τ, x or y (0, 1, 2) as a value.
    Coord(usize),
    /// A field at the field point, by index into `model::FIELD_NAMES`.
    Field(usize),
    /// A field of a flow besides T and u (Π, the conserved σ), by index into
    /// `model::flow::FLOW_VARIABLES`, as printed.
    FlowField {
        var: usize,
        latex: String,
    },
    /// D X = u^μ D_μ X, the derivative along the flow (comoving), `op` as printed.
    Comoving {
        of: Box<Expr>,
        op: String,
    },
    /// r, the field point (x, y).
    Point,
    /// A quantity of the particle bound by the sum with this variable id.
    Particle(ParticleQ, usize),
    /// A quantity at the field point (a field, or a symbol defined from fields), taken at the
    /// position of the particle bound to `var` (T_a, P_b).
    At {
        of: Box<Expr>,
        var: usize,
    },
    /// A constant of the scene's equation of state (κ), by its parameter name, as printed.
    Constant {
        name: String,
        latex: String,
    },
    /// A defined symbol: `key` names its definition in the program (c_α by Eq. 308, a symbol
    /// the text defines with `\equiv`, the notation's P or W_{ab}); `args` bind the
    /// definition's particle indices (its variables) to the use's (sum or particle variables).
    Def {
        symbol: String,
        key: String,
        args: Vec<(usize, usize)>,
        /// A tensor the text defines (V^μ ≡ ∂^μ T): the use's indices.
        indices: Vec<FieldIndex>,
    },
    /// A signed sum: (negative?, summand).
    Sum(Vec<(bool, Expr)>),
    Prod(Vec<Expr>),
    Dot(Box<Expr>, Box<Expr>),
    Frac(Box<Expr>, Box<Expr>),
    Pow(Box<Expr>, Box<Expr>),
    Sqrt(Box<Expr>),
    Abs(Box<Expr>),
    Tuple(Vec<Expr>),
    /// Σ over every particle; `kernel_weighted`: the summand carries W(|r − r_i|) as a
    /// factor, so particles outside the kernel's support add exactly zero.
    SphSum {
        var: usize,
        body: Box<Expr>,
        kernel_weighted: bool,
    },
    /// Σ_μ X over a coordinate index (spacetime or spatial): over the index's components
    /// where it is free in X, X itself where X contracts it, X times the range's size where
    /// it does not appear.
    IndexSum {
        index: FieldIndex,
        body: Box<Expr>,
    },
    /// The SPH kernel W of its argument (a separation's norm).
    Kernel(Box<Expr>),
    /// ∇: the gradient with respect to the field point at fixed τ; `in_sum` marks a ∇
    /// inside an SPH sum, which the particle-position reading flips.
    Grad {
        of: Box<Expr>,
        in_sum: bool,
        /// The particle its subscript names (∇_a, or ∇_i of a sum's i), if any: in an
        /// equation about particle a, ∇ is the gradient with respect to r_a only.
        wrt: Option<usize>,
    },
    /// ∂/∂(coordinate) (`total` for d/dτ, allowed on particle quantities only).
    Deriv {
        wrt: usize,
        of: Box<Expr>,
        total: bool,
    },
    /// ∂T/∂s along the equation of state.
    EosDeriv,
    /// ∂X/∂Y along the equation of state, X and Y functions of the thermodynamic state alone
    /// (∂P/∂ε, ∂P/∂T).
    ThermoDeriv {
        of: Box<Expr>,
        wrt: Box<Expr>,
    },
    /// \underbrace{X}_{=k}: X, with the side claim X = k.
    Underbrace(Box<Expr>, Box<Expr>),
    /// A tensor the notation declares, with its indices in printed order (name, upper?), and
    /// each index's range on the fields (None: a name index notation on the fields does not
    /// declare, read only in a tensor identity).
    Tensor {
        symbol: String,
        indices: Vec<(String, bool)>,
        ranges: Vec<Option<IndexRange>>,
        kind: TensorKind,
    },
    /// ∂_μ X (∂^μ X): the covector (vector) of X's derivatives in (τ, x, y, η); X may carry
    /// indices of its own, after μ.
    Partial {
        of: Box<Expr>,
        index: FieldIndex,
    },
    /// D_μ X: the covariant derivative, with one Christoffel term per index of X.
    Covariant {
        of: Box<Expr>,
        index: FieldIndex,
        op: String,
    },
    /// A bare metric symbol: the determinant of the metric (−τ² for Milne's).
    MetricDet {
        symbol: String,
    },
    /// ∇ · X, the divergence of a 2-vector expression in the plane; `in_sum` as for ∇.
    Div {
        of: Box<Expr>,
        in_sum: bool,
    },
    /// ln X or e^X, as the notation names them.
    Func {
        f: Function,
        name: String,
        arg: Box<Expr>,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    pub kind: Kind,
    pub span: Span,
}

impl Expr {
    pub fn new(kind: Kind, span: Span) -> Self {
        Expr { kind, span }
    }

    /// The children, in printed order.
    pub fn children(&self) -> Vec<&Expr> {
        match &self.kind {
            Kind::Sum(ts) => ts.iter().map(|(_, t)| t).collect(),
            Kind::Prod(fs) | Kind::Tuple(fs) => fs.iter().collect(),
            Kind::Dot(a, b) | Kind::Frac(a, b) | Kind::Pow(a, b) | Kind::Underbrace(a, b) => vec![a, b],
            Kind::ThermoDeriv { of, wrt } => vec![of, wrt],
            Kind::Sqrt(a) | Kind::Abs(a) | Kind::Kernel(a) => vec![a],
            Kind::SphSum { body, .. } | Kind::IndexSum { body, .. } => vec![body],
            Kind::Grad { of, .. } | Kind::Deriv { of, .. } | Kind::At { of, .. } => vec![of],
            Kind::Partial { of, .. } | Kind::Covariant { of, .. } | Kind::Div { of, .. } => vec![of],
            Kind::Comoving { of, .. } => vec![of],
            Kind::Func { arg, .. } => vec![arg],
            _ => vec![],
        }
    }

    /// `children`, mutable: the same children in the same order.
    pub fn children_mut(&mut self) -> Vec<&mut Expr> {
        match &mut self.kind {
            Kind::Sum(ts) => ts.iter_mut().map(|(_, t)| t).collect(),
            Kind::Prod(fs) | Kind::Tuple(fs) => fs.iter_mut().collect(),
            Kind::Dot(a, b) | Kind::Frac(a, b) | Kind::Pow(a, b) | Kind::Underbrace(a, b) => vec![a, b],
            Kind::ThermoDeriv { of, wrt } => vec![of, wrt],
            Kind::Sqrt(a) | Kind::Abs(a) | Kind::Kernel(a) => vec![a],
            Kind::SphSum { body, .. } | Kind::IndexSum { body, .. } => vec![body],
            Kind::Grad { of, .. } | Kind::Deriv { of, .. } | Kind::At { of, .. } => vec![of],
            Kind::Partial { of, .. } | Kind::Covariant { of, .. } | Kind::Div { of, .. } => vec![of],
            Kind::Comoving { of, .. } => vec![of],
            Kind::Func { arg, .. } => vec![arg],
            _ => vec![],
        }
    }

    /// Every node, depth first (self first).
    pub fn walk<'a>(&'a self, f: &mut impl FnMut(&'a Expr)) {
        f(self);
        for c in self.children() {
            c.walk(f);
        }
    }

    /// Equal as trees (spans ignored).
    pub fn same_tree(&self, o: &Expr) -> bool {
        self.canonical() == o.canonical()
    }

    /// Fully parenthesized canonical LaTeX, which the default notation reads back to the
    /// same tree: every sum, product, dot, power and operand in its own \left( \right).
    pub fn canonical(&self) -> String {
        let mut s = String::new();
        self.write_canonical(&mut s);
        s
    }

    fn write_canonical(&self, s: &mut String) {
        let wrap = |s: &mut String, e: &Expr| {
            s.push_str(r"\left(");
            e.write_canonical(s);
            s.push_str(r"\right)");
        };
        match &self.kind {
            Kind::Num(x) => s.push_str(&format_num(*x)),
            Kind::Coord(k) => s.push_str(COORD_LATEX[*k]),
            Kind::Field(k) => s.push_str(FIELD_LATEX[*k].1),
            Kind::Point => s.push_str(r"\mathbf{r}"),
            Kind::FlowField { latex, .. } => {
                s.push_str(latex);
                s.push(' ');
            }
            Kind::Comoving { of, op } => {
                s.push_str(op);
                s.push(' ');
                wrap(s, of);
            }
            Kind::Particle(q, var) => {
                s.push_str(q.latex());
                s.push_str(&format!("_{{{}}}", var_name(*var)));
            }
            Kind::At { of, var } => {
                of.write_canonical(s);
                s.push_str(&format!("_{{{}}}", var_name(*var)));
            }
            Kind::Constant { latex, .. } => {
                s.push_str(latex);
                s.push(' ');
            }
            Kind::Def { symbol, args, indices, .. } => {
                s.push_str(symbol);
                if !args.is_empty() {
                    let names: Vec<String> = args.iter().map(|(_, v)| var_name(*v)).collect();
                    s.push_str(&format!("_{{{}}}", names.join(" ")));
                }
                let pairs: Vec<(String, bool)> = indices.iter().map(|i| (i.name.clone(), i.up)).collect();
                write_indices(s, &pairs);
                s.push(' ');
            }
            Kind::Partial { of, index } => {
                s.push_str(&format!(r"\partial{} ", index.script()));
                wrap(s, of);
            }
            // \Box X is read as D_μ D^μ X with an index no document can print: printed as read.
            // (`dalembertian` builds that pair only, the inner D^□ inside the outer D_□.)
            Kind::Covariant { of, index, op } if index.name == BOX_INDEX && !index.up => match &of.kind {
                Kind::Covariant { of: inner, .. } => {
                    s.push_str(r"\Box ");
                    wrap(s, inner);
                }
                _ => {
                    s.push_str(&format!("{op}{} ", index.script()));
                    wrap(s, of);
                }
            },
            Kind::Covariant { of, index, op } => {
                s.push_str(&format!("{op}{} ", index.script()));
                wrap(s, of);
            }
            Kind::MetricDet { symbol } => {
                s.push_str(symbol);
                s.push(' ');
            }
            Kind::Div { of, .. } => {
                s.push_str(r"\nabla \cdot ");
                wrap(s, of);
            }
            Kind::Func { name, arg, .. } => {
                s.push_str(name);
                wrap(s, arg);
            }
            Kind::Sum(ts) => {
                s.push_str(r"\left(");
                for (k, (neg, t)) in ts.iter().enumerate() {
                    if *neg {
                        s.push_str(" - ");
                    } else if k > 0 {
                        s.push_str(" + ");
                    }
                    t.write_canonical(s);
                }
                s.push_str(r"\right)");
            }
            Kind::Prod(fs) => {
                s.push_str(r"\left(");
                for (k, f) in fs.iter().enumerate() {
                    if k > 0 {
                        s.push(' ');
                    }
                    wrap(s, f);
                }
                s.push_str(r"\right)");
            }
            Kind::Dot(a, b) => {
                s.push_str(r"\left(");
                wrap(s, a);
                s.push_str(r" \cdot ");
                wrap(s, b);
                s.push_str(r"\right)");
            }
            Kind::Frac(a, b) => {
                s.push_str(r"\frac{");
                a.write_canonical(s);
                s.push_str("}{");
                b.write_canonical(s);
                s.push('}');
            }
            Kind::Pow(a, b) => {
                wrap(s, a);
                s.push_str("^{");
                b.write_canonical(s);
                s.push('}');
            }
            Kind::Sqrt(a) => {
                s.push_str(r"\sqrt{");
                a.write_canonical(s);
                s.push('}');
            }
            Kind::Abs(a) => {
                s.push_str(r"\left|");
                a.write_canonical(s);
                s.push_str(r"\right|");
            }
            Kind::Tuple(fs) => {
                s.push_str(r"\left(");
                for (k, f) in fs.iter().enumerate() {
                    if k > 0 {
                        s.push_str(", ");
                    }
                    f.write_canonical(s);
                }
                s.push_str(r"\right)");
            }
            // With its limits: a bare \sum_i is a sum over the coordinate index i in the base.
            Kind::SphSum { var, body, .. } => {
                s.push_str(&format!(r"\sum_{{{}=1}}^{{N}} ", var_name(*var)));
                wrap(s, body);
            }
            Kind::IndexSum { index, body } => {
                s.push_str(&format!(r"\sum_{{{}}} ", index.name));
                wrap(s, body);
            }
            Kind::Kernel(a) => {
                s.push('W');
                wrap(s, a);
            }
            Kind::Grad { of, wrt, .. } => {
                s.push_str(r"\nabla");
                if let Some(v) = wrt {
                    s.push_str(&format!("_{{{}}}", var_name(*v)));
                }
                s.push(' ');
                wrap(s, of);
            }
            Kind::Deriv { wrt, of, total } => {
                let d = if *total { "d" } else { r"\partial" };
                s.push_str(&format!(r"\frac{{{d}}}{{{d} {}}} ", COORD_LATEX[*wrt]));
                wrap(s, of);
            }
            Kind::EosDeriv => s.push_str(r"\frac{\partial T}{\partial s}"),
            Kind::ThermoDeriv { of, wrt } => {
                s.push_str(r"\frac{\partial ");
                wrap(s, of);
                s.push_str(r"}{\partial ");
                wrap(s, wrt);
                s.push('}');
            }
            Kind::Tensor { symbol, indices, .. } => {
                s.push_str(symbol);
                write_indices(s, indices);
                s.push(' ');
            }
            Kind::Underbrace(a, b) => {
                s.push_str(r"\underbrace{");
                a.write_canonical(s);
                s.push_str("}_{=");
                b.write_canonical(s);
                s.push('}');
            }
        }
    }
}

/// The variable of a particle index the notation declares (a, b): this plus the letter's
/// code, the same in every side and definition. Sum variables are numbered from 0.
pub const PARTICLE_VAR: usize = 1 << 32;

/// The variable of the particle index `letter`.
pub fn particle_var(letter: char) -> usize {
    PARTICLE_VAR + letter as usize
}

/// The particle index a variable stands for, if it is one (not a sum's).
pub fn particle_letter(var: usize) -> Option<char> {
    var.checked_sub(PARTICLE_VAR).and_then(|c| u32::try_from(c).ok()).and_then(char::from_u32)
}

/// Sum variables are numbered in order of appearance; printed i, j, k, l, m, then n5 …;
/// a particle index prints as itself.
pub fn var_name(var: usize) -> String {
    const NAMES: [&str; 5] = ["i", "j", "k", "l", "m"];
    if let Some(c) = particle_letter(var) {
        return c.to_string();
    }
    NAMES.get(var).map_or_else(|| format!("n{var}"), |n| n.to_string())
}

/// Numbers print exactly (shortest round-trip form; Display never writes an exponent), and −0 as 0.
pub fn format_num(x: f64) -> String {
    if x == 0.0 { "0".into() } else { format!("{x}") }
}
