//! A document compiled for checking: each equation's claims parsed through the notation,
//! with the kind of claim it makes, the premise it sits under, whether it is a tensor
//! identity, and the rules its reading used.

use crate::read::define;
use crate::read::document::{Document, Side};
use crate::read::manifest::Manifest;
use crate::read::notation::{IndexRange, Notation, NoteKind, TensorKind};
use crate::read::parse::{self, Binding, Context, Reading};
use crate::read::symbols::{Definition, Entry, SubPattern, Symbols};
use crate::read::{Expr, Kind, ReadError, Span};
use std::collections::{BTreeMap, BTreeSet};

/// One parsed side.
#[derive(Clone, Debug)]
pub struct Parsed {
    pub expr: Expr,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct ChainRead {
    /// A definition's right side (`X ≡ A = B`: A; the chain is then X = B, with A for X).
    pub definition: Option<Result<Parsed, ReadError>>,
    /// The key of the symbol a definition's chain defines.
    pub defines_key: Option<String>,
    pub lhs: Result<Parsed, ReadError>,
    pub lhs_span: Span,
    /// (1-based line, the side).
    pub steps: Vec<(usize, Span, Result<Parsed, ReadError>)>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ClaimKind {
    Chain,
    Normal { components: Vec<String> },
    Normalization { of: String },
    NotCheckable(String),
}

#[derive(Clone, Debug)]
pub struct Compiled {
    pub id: String,
    /// The display's text in the document.
    pub span: Span,
    pub numbered: bool,
    pub latex: String,
    pub premise: Option<String>,
    pub section: Option<String>,
    pub claim: Option<String>,
    pub kind: ClaimKind,
    pub chains: Vec<ChainRead>,
    pub rules: BTreeSet<&'static str>,
    pub bindings: Vec<Binding>,
    /// The tokens read by an overlay's lenient readings: (the notation key, the token's span).
    pub lenient: Vec<(&'static str, Span)>,
    /// Every side is made of the notation's tensors and numbers (at least one tensor): a
    /// tensor identity, checked over sampled u and metrics whatever the premise.
    pub tensor_identity: bool,
    /// The premise says not to read these equations (Appendix A's tensor notation), why.
    pub not_read: Option<String>,
    pub error: Option<ReadError>,
    /// The indices that name the field point in this equation.
    pub point: Vec<String>,
    /// The position of the equation in its document (for the symbols defined before it).
    pub position: usize,
    /// The symbols this equation defines (`X \equiv …`, one per claim), as printed, with
    /// their definitions' keys.
    pub defines: Vec<(String, String)>,
    /// The particle indices bound by no sum: the equation is a claim for every particle.
    pub particles: Vec<char>,
    /// Each index the reader renamed: (the subscript's span, `j read as i`).
    pub renamed: Vec<(Span, String)>,
    /// The defined symbols the equation uses: (as printed, where defined).
    pub definitions_used: Vec<(String, String)>,
    /// The chains read without what the premise sets (where it set something), for the
    /// scenes that break the premise.
    pub unset_chains: Option<(Vec<ChainRead>, Vec<char>)>,
}

impl Compiled {
    /// The equation as read where its premise does not hold: without what the premise sets.
    pub fn without_premise(&self) -> std::borrow::Cow<'_, Compiled> {
        match &self.unset_chains {
            None => std::borrow::Cow::Borrowed(self),
            Some((ch, particles)) => std::borrow::Cow::Owned(Compiled {
                chains: ch.clone(),
                particles: particles.clone(),
                unset_chains: None,
                ..self.clone()
            }),
        }
    }
}

pub struct Program {
    pub doc: Document,
    pub notation: Notation,
    pub equations: Vec<Compiled>,
    /// Every definition by its key: c_α by Eq. 308 (`Eq. 308`), the notation's, the text's.
    pub defs: BTreeMap<String, Definition>,
    /// The defined symbols, as the parser binds them.
    pub symbols: Symbols,
}

impl Program {
    pub fn new(doc: Document, notation: Notation) -> Program {
        // The notation's definitions read when the notation loads (`Notation::parse`).
        let (mut symbols, mut defs) = define::notation_symbols(&notation).unwrap_or_default();
        // The document's definienda first, so that a use before its definition is named as such.
        let mut redefined: BTreeMap<usize, ReadError> = BTreeMap::new();
        for (k, e) in doc.equations.iter().enumerate() {
            for claim in e.claims.iter().filter(|c| c.defines) {
                match text_entry(claim, k, e, &doc, &notation, &symbols) {
                    Ok(entry) => symbols.entries.push(entry),
                    Err(err) => {
                        redefined.entry(k).or_insert(err);
                    }
                }
            }
        }
        let mut equations = Vec::new();
        for (k, e) in doc.equations.iter().enumerate() {
            let mut c = compile(e, k, &doc, &notation, &symbols);
            beyond_order(&mut c, &doc, &defs);
            if let Some(err) = redefined.remove(&k) {
                c.error = Some(err);
                c.chains.clear();
            }
            // A text definition: its right side, or why it does not read, for the equations after it.
            let mut mismatch = None;
            for ch in &c.chains {
                let (Some(key), Some(body)) = (&ch.defines_key, &ch.definition) else { continue };
                let mut body = Some(body.clone());
                // The right side's free indices are the left side's (V^μ ≡ ∂^μ T), checked here.
                if let (Some(Ok(p)), Some(entry)) = (&body, symbols.entries.iter().find(|x| &x.key == key)) {
                    let mut want: Vec<(String, bool)> = entry
                        .indices
                        .iter()
                        .filter(|i| !matches!(i.range, crate::read::notation::IndexRange::Component(_)))
                        .map(|i| (i.name.clone(), i.up))
                        .collect();
                    want.sort();
                    if let Some(got) = crate::read::tree::free_indices(&p.expr).filter(|got| *got != want) {
                        let show = |v: &[(String, bool)]| {
                            let names: Vec<String> = v.iter().map(crate::eval::index::pos_name).collect();
                            if names.is_empty() { "none".to_string() } else { format!("{{{}}}", names.join(" ")) }
                        };
                        let err = ReadError::new(
                            p.span,
                            format!(
                                "ill-formed index notation: the definition of `{}` has free indices {} on its right side and {} on its left",
                                entry.spelled(),
                                show(&got),
                                show(&want)
                            ),
                        );
                        mismatch = Some(err.clone());
                        body = Some(Err(err));
                    }
                }
                let thermo = matches!(&body, Some(Ok(p)) if crate::read::tree::is_thermo(&p.expr, &notation, &symbols));
                let entry = symbols.entries.iter_mut().find(|x| &x.key == key).expect("entered above");
                match body {
                    Some(Ok(p)) => {
                        entry.thermo = thermo;
                        let params = match &entry.sub {
                            SubPattern::Params(ps) => ps.iter().map(|c| crate::read::expr::particle_var(*c)).collect(),
                            _ => Vec::new(),
                        };
                        defs.insert(
                            key.clone(),
                            Definition {
                                symbol: entry.spelled(),
                                params,
                                bodies: vec![(None, p.expr)],
                                indices: entry.indices.clone(),
                            },
                        );
                    }
                    Some(Err(err)) => entry.broken = Some(doc.located(&err)),
                    None => {}
                }
            }
            if let Some(err) = mismatch {
                c.error = Some(err);
                c.chains.clear();
            }
            equations.push(c);
        }
        for (sym, id) in &notation.definitions.by_equation {
            let step = equations
                .iter()
                .find(|e| &e.id == id)
                .and_then(|e| e.chains.first())
                .and_then(|c| c.steps.first())
                .and_then(|s| s.2.as_ref().ok());
            if let Some(p) = step {
                let key = format!("Eq. {id}");
                defs.insert(
                    key,
                    Definition {
                        symbol: sym.clone(),
                        params: Vec::new(),
                        bodies: vec![(None, p.expr.clone())],
                        indices: Vec::new(),
                    },
                );
            }
        }
        Program { doc, notation, equations, defs, symbols }
    }

    /// The programs of the documents `files` (default: the manifest's), each read through the
    /// notation `notation` where one is named; else a document the manifest lists through the
    /// manifest's notation, and any other through the base notation alone.
    pub fn load(
        files: &[std::path::PathBuf],
        notation: Option<&std::path::Path>,
        manifest: Option<&Manifest>,
    ) -> Result<Vec<Program>, LoadError> {
        let named = notation.map(Notation::load).transpose()?;
        let files: Vec<std::path::PathBuf> = match (files.is_empty(), manifest) {
            (false, _) => files.to_vec(),
            (true, Some(m)) => m.documents.iter().map(|d| m.path(d)).collect(),
            (true, None) => return Err(LoadError::NoManifest("no document given (FILE)")),
        };
        let mut of_manifest = None;
        let mut out = Vec::with_capacity(files.len());
        for f in &files {
            let listed = manifest.filter(|m| m.lists(f));
            let nt = match (&named, listed) {
                (Some(n), _) => n.clone(),
                (None, Some(Manifest { notation: Some(file), .. })) => match &of_manifest {
                    Some(n) => Clone::clone(n),
                    None => of_manifest.insert(Notation::load(&listed.expect("listed").path(file))?).clone(),
                },
                (None, _) => Notation::base(),
            };
            let mut doc = crate::read::document::load(f, &nt)?;
            // The manifest's premise, for the equations no premise line puts under one.
            if let Some((m, premise)) = listed.and_then(|m| m.premise.as_ref().map(|p| (m, p))) {
                if !nt.premises.contains_key(premise) {
                    return Err(LoadError::Manifest(crate::read::manifest::ManifestError::Malformed {
                        file: m.file.clone(),
                        message: format!(
                            "premise `{premise}` is not one the notation declares ({})",
                            nt.premises.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    }));
                }
                for e in doc.equations.iter_mut().filter(|e| e.premise.is_none()) {
                    e.premise = Some(premise.clone());
                }
            }
            out.push(Program::new(doc, nt));
        }
        Ok(out)
    }

    pub fn source(&self, s: Span) -> &str {
        self.doc.source(s)
    }

    pub fn located(&self, e: &ReadError) -> String {
        self.doc.located(e)
    }
}

/// The first unsubscripted field point r in chains that also print the position of one of
/// the particles `free` (an equation's particle indices): its span, and that particle.
fn field_point_beside(chains: &[ChainRead], free: &[usize]) -> Option<(Span, usize)> {
    let (mut point, mut particle) = (None, None);
    for ch in chains {
        let parts = std::iter::once(&ch.lhs).chain(ch.steps.iter().map(|s| &s.2)).chain(ch.definition.iter());
        for p in parts.flatten() {
            p.expr.walk(&mut |n| match n.kind {
                crate::read::Kind::Point if point.is_none() => point = Some(n.span),
                crate::read::Kind::Particle(crate::read::expr::ParticleQ::Position, v)
                    if particle.is_none() && free.contains(&v) =>
                {
                    particle = Some(v)
                }
                _ => {}
            });
        }
    }
    point.zip(particle)
}

/// The entry of a symbol a claim defines (`X ≡ …`), or why it cannot be defined there.
fn text_entry(
    claim: &crate::read::document::Claim,
    at: usize,
    e: &crate::read::Equation,
    doc: &Document,
    nt: &Notation,
    syms: &Symbols,
) -> Result<Entry, ReadError> {
    let d = parse::definiendum(&claim.lhs.tokens, &doc.text, nt)?;
    let sub = define::pattern(d.sub.as_ref().map(|s| s.0.as_str()), nt);
    if let Some(what) = define::bound_by_notation(&d.base, &sub, nt) {
        return Err(ReadError::new(
            d.span,
            format!("`{}` is already {what} in the notation: it cannot be redefined", doc.source(d.span)),
        ));
    }
    let mut entry = Entry {
        key: String::new(),
        base: d.base.clone(),
        sub,
        power: d.power,
        thermo: false,
        origin: String::new(),
        at: Some(at),
        span: Some(d.span),
        broken: None,
        indices: d.indices.clone(),
    };
    let spelled = entry.spelled();
    if let Some(old) = syms.entries.iter().find(|x| x.base == entry.base && x.sub == entry.sub) {
        return Err(ReadError::new(
            d.span,
            format!("`{}` is defined again: it is already defined by {}", doc.source(d.span), old.origin),
        ));
    }
    // Where the author wrote it: the file's own line and column (named when there are several).
    entry.key = format!("Eq. {}: {spelled}", e.id);
    entry.origin = format!("Eq. {} ({})", e.id, doc.map.where_is(d.span.start));
    Ok(entry)
}

fn parse_side(side: &Side, doc: &Document, cx: &Context, acc: &mut Reading) -> Result<Parsed, ReadError> {
    parse_side_reading(side, doc, cx, acc).map(|(p, _)| p)
}

/// `parse_side`, and the particle indices this side uses.
fn parse_side_reading(
    side: &Side,
    doc: &Document,
    cx: &Context,
    acc: &mut Reading,
) -> Result<(Parsed, BTreeSet<char>), ReadError> {
    let (expr, reading) = parse::parse_side_in(&side.tokens, &doc.text, cx)
        .map_err(|e| if e.span == Span::default() { ReadError::new(side.span, e.message) } else { e })?;
    let particles = reading.particles.clone();
    acc.rules.extend(reading.rules.iter().copied());
    acc.bindings.extend(reading.bindings);
    acc.subscripts.extend(reading.subscripts);
    acc.renamed.extend(reading.renamed);
    acc.particles.extend(reading.particles);
    acc.nabla_subscripts.extend(reading.nabla_subscripts);
    acc.lenient.extend(reading.lenient);
    for d in reading.definitions {
        if !acc.definitions.contains(&d) {
            acc.definitions.push(d);
        }
    }
    Ok((Parsed { expr, span: side.span }, particles))
}

fn compile(e: &crate::read::Equation, position: usize, doc: &Document, nt: &Notation, syms: &Symbols) -> Compiled {
    let note = nt.note(&e.id);
    // The notation may decide an equation under a premise of its own (Eq. 324 on flows).
    let premise_name = note.premise.clone().or_else(|| e.premise.clone());
    let premise = premise_name.as_ref().and_then(|p| nt.premises.get(p));
    let kind = match note.kind {
        Some(NoteKind::Normal) => ClaimKind::Normal { components: note.components.clone() },
        Some(NoteKind::Normalization) => ClaimKind::Normalization { of: note.of.clone().unwrap_or_default() },
        Some(NoteKind::NotCheckable) => {
            ClaimKind::NotCheckable(note.reason.clone().unwrap_or_else(|| "declared not checkable".into()))
        }
        Some(NoteKind::Chain) | None => ClaimKind::Chain,
    };
    let mut c = Compiled {
        id: e.id.clone(),
        span: e.span,
        numbered: e.numbered,
        latex: e.latex.clone(),
        premise: premise_name.clone(),
        section: e.section.clone(),
        claim: note.claim.clone(),
        kind,
        chains: Vec::new(),
        rules: BTreeSet::new(),
        bindings: Vec::new(),
        lenient: Vec::new(),
        tensor_identity: false,
        not_read: premise.and_then(|p| p.not_read.clone()),
        error: e.error.clone(),
        point: Vec::new(),
        position,
        defines: Vec::new(),
        particles: Vec::new(),
        renamed: Vec::new(),
        definitions_used: Vec::new(),
        unset_chains: None,
    };
    if c.not_read.is_some() || c.error.is_some() {
        return c;
    }
    let point = parse::point_indices(&e.tokens, &doc.text, nt);
    let cx = Context { nt, premise, point: &point, syms, at: position };
    let mut acc = Reading::default();
    let normal = matches!(c.kind, ClaimKind::Normal { .. });
    let mut defines = Vec::new();
    c.chains = read_claims(e, doc, &cx, normal, &mut acc, &mut defines);
    c.defines = defines;
    // Read again without what the premise sets, to evaluate where the premise breaks
    // ((s/σ)_i printed stays (s/σ)_i there, not the premise's 1).
    if acc.rules.contains("premise-sets") {
        let bare = Context { premise: None, ..cx };
        let mut unset = Reading::default();
        let chains = read_claims(e, doc, &bare, normal, &mut unset, &mut Vec::new());
        c.unset_chains = Some((chains, unset.particles.iter().copied().collect()));
    }
    c.point = point;
    if let Some(err) = index_conflicts(&acc, nt) {
        c.error = Some(err);
    }
    // `\text{for every particle} a`: a particle index the claim is about.
    for (letter, span) in e.claims.iter().flat_map(|cl| cl.quantified.iter()) {
        if c.error.is_none() && !acc.particles.contains(letter) {
            c.error = Some(ReadError::new(
                *span,
                format!(
                    "`{}`: `{letter}` is not a particle index this equation is about (its particle indices: {})",
                    doc.source(*span),
                    if acc.particles.is_empty() {
                        "none".to_string()
                    } else {
                        acc.particles.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
                    }
                ),
            ));
        }
    }
    // In an equation about every particle, the field point sits on the particle (r = r_a):
    // an unsubscripted r beside the position of a particle the equation is about would make
    // r − r_b ≡ 0 there, and any claim about W(|r − r_b|) hold (or fail) for no reason.
    if c.error.is_none() && !acc.particles.is_empty() {
        let free: Vec<usize> = acc.particles.iter().map(|p| crate::read::expr::particle_var(*p)).collect();
        if let Some((span, p)) = field_point_beside(&c.chains, &free) {
            let letter =
                acc.particles.iter().find(|q| crate::read::expr::particle_var(**q) == p).copied().unwrap_or('a');
            c.error = Some(ReadError::new(
                span,
                format!(
                    "`{}` beside r_{letter}: in an equation about every particle {letter} (bound by no sum) the field point is a particle's position, so r − r_{letter} is not a separation to vary; bind {letter} by a sum (\\sum_{letter}), or write the claim between two particles (W_{{a{letter}}}, \\nabla_a)",
                    doc.source(span),
                ),
            ));
        }
    }
    c.renamed =
        acc.renamed.iter().map(|(name, span, as_name)| (*span, format!("`{}` read as `{as_name}`", name))).collect();
    c.particles = acc.particles.iter().copied().collect();
    c.definitions_used = acc.definitions.clone();
    c.rules = acc.rules;
    c.bindings = acc.bindings;
    c.lenient = acc.lenient;
    c.tensor_identity = is_tensor_identity(&c);
    c
}

/// The claims of an equation read in `cx`: the chains, and the symbol it defines (with its
/// key), the reading gathered in `acc`.
fn read_claims(
    e: &crate::read::Equation,
    doc: &Document,
    cx: &Context,
    normal: bool,
    acc: &mut Reading,
    defines: &mut Vec<(String, String)>,
) -> Vec<ChainRead> {
    let (syms, position) = (cx.syms, cx.at);
    let mut chains = Vec::new();
    for claim in &e.claims {
        if claim.defines {
            // X ≡ A = B …: A defines X (not a claim); B … are claims about X, checked against A.
            let mut key = None;
            if let Some(entry) = syms.entries.iter().find(|x| {
                x.at == Some(position)
                    && x.span.is_some_and(|s| claim.lhs.span.start <= s.start && s.end <= claim.lhs.span.end)
            }) {
                defines.push((doc.source(claim.lhs.span).trim().to_string(), entry.key.clone()));
                key = Some(entry.key.clone());
            }
            let mut steps = claim.steps.iter();
            let first = steps.next().expect("a definition has a right side");
            let sub = syms.entries.iter().find(|x| Some(&x.key) == key.as_ref()).map(|x| x.sub.clone());
            let body = parse_side_reading(&first.side, doc, cx, acc).and_then(|(b, particles)| {
                let reading = Reading { particles, ..Reading::default() };
                match &sub {
                    Some(sub) => define::check_parameters(sub, &reading)
                        .map(|_| b)
                        .map_err(|m| ReadError::new(first.side.span, m)),
                    None => Ok(b),
                }
            });
            // A definition's particle indices are its parameters, not the equation's.
            if let Some(SubPattern::Params(ps)) = &sub {
                acc.particles.retain(|c| !ps.contains(c));
            }
            let rest = steps.map(|s| (s.line, s.side.span, parse_side(&s.side, doc, cx, acc))).collect();
            chains.push(ChainRead {
                definition: Some(body.clone()),
                defines_key: key,
                lhs: body,
                lhs_span: claim.lhs.span,
                steps: rest,
            });
            continue;
        }
        // A normal's components are named, not evaluated, on the left.
        let lhs = if normal {
            Err(ReadError::new(claim.lhs.span, "a component name"))
        } else {
            parse_side(&claim.lhs, doc, cx, acc)
        };
        let steps = claim.steps.iter().map(|s| (s.line, s.side.span, parse_side(&s.side, doc, cx, acc))).collect();
        chains.push(ChainRead { definition: None, defines_key: None, lhs, lhs_span: claim.lhs.span, steps });
    }
    chains
}

/// Readings that cannot stand together in one equation: an index renamed by rule
/// `free-index-in-sum` that appears elsewhere too. (A ∇ with respect to a particle other
/// than the one the equation is checked at is refused where it is evaluated.)
fn index_conflicts(acc: &Reading, nt: &Notation) -> Option<ReadError> {
    for (name, span, as_name) in &acc.renamed {
        let renamed_here = |s: &Span| acc.renamed.iter().any(|(_, r, _)| r == s);
        if let Some((_, other)) = acc.subscripts.iter().find(|(n, s)| n == name && !renamed_here(s)) {
            let _ = span;
            return Some(ReadError::new(
                *other,
                format!(
                    "the index `{name}` is read as `{as_name}` in a kernel's argument (rule free-index-in-sum) only where it appears nowhere else; here it appears again: write the sum's index"
                ),
            ));
        }
    }
    let _ = nt;
    None
}

/// A side that would need a third derivative is not read: the error names the operator
/// (values carry derivatives up to second order).
fn beyond_order(c: &mut Compiled, doc: &Document, defs: &BTreeMap<String, Definition>) {
    let refuse = |side: &mut Result<Parsed, ReadError>| {
        if let Ok(p) = side {
            if let Some(at) = crate::eval::beyond_order(&p.expr, defs) {
                *side = Err(ReadError::new(
                    at,
                    format!(
                        "`{}` takes a third derivative: values carry derivatives up to second order",
                        doc.source(at).trim()
                    ),
                ));
            }
        }
    };
    for ch in &mut c.chains {
        if let Some(d) = &mut ch.definition {
            refuse(d);
        }
        refuse(&mut ch.lhs);
        for st in &mut ch.steps {
            refuse(&mut st.2);
        }
    }
}

/// Every side read, each made of tensors and numbers only, and a tensor among them.
fn is_tensor_identity(c: &Compiled) -> bool {
    let mut sides = Vec::new();
    for ch in &c.chains {
        sides.push(&ch.lhs);
        sides.extend(ch.steps.iter().map(|s| &s.2));
    }
    let (mut tensor, mut other) = (false, false);
    for side in sides {
        let Ok(p) = side else { return false };
        p.expr.walk(&mut |n| match &n.kind {
            // Γ needs the metric's derivatives, a coordinate's name a field point: fields.
            Kind::Tensor { kind: TensorKind::Christoffel, .. } => other = true,
            Kind::Tensor { ranges, .. } if ranges.iter().flatten().any(|r| !matches!(r, IndexRange::Spacetime)) => {
                other = true
            }
            Kind::Tensor { .. } => tensor = true,
            // `\cdot` too: the tensor evaluator names it (the indices decide contractions).
            Kind::Num(_)
            | Kind::Sum(_)
            | Kind::Prod(_)
            | Kind::Frac(..)
            | Kind::Pow(..)
            | Kind::Underbrace(..)
            | Kind::Dot(..) => {}
            _ => other = true,
        });
    }
    tensor && !other
}

/// Every ∇ inside an SPH sum (the particle-position reading changes these).
pub fn has_gradient_in_sum(e: &Expr) -> bool {
    let mut found = false;
    e.walk(&mut |n| {
        if matches!(n.kind, Kind::Grad { in_sum: true, .. }) {
            found = true;
        }
    });
    found
}

/// Why the programs of a run could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error(transparent)]
    Notation(#[from] crate::read::notation::NotationError),
    #[error(transparent)]
    Document(#[from] crate::read::document::DocumentError),
    #[error(transparent)]
    Manifest(#[from] crate::read::manifest::ManifestError),
    #[error(
        "{0}, and no manifest to take it from: run where a derivcheck.toml is (`derivcheck init` writes one), or give --manifest FILE"
    )]
    NoManifest(&'static str),
}
