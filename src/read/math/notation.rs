//! The notation file (TOML): what each printed symbol means. The parser consults it for
//! every symbol, subscript, function and derivative; what it does not declare is an error.
//! The reading rules the excerpt needs are named switches here, each with its prose, and
//! the report lists the rules that were used to read each equation. Loading it (reading its
//! LaTeX definitions through the parser) is `load`'s.

use serde::Deserialize;

pub use super::kinds::{Function, IndexRange, TensorKind};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Notation {
    /// Printed symbol → coordinate `tau`, `x` or `y`.
    pub coordinates: BTreeMap<String, String>,
    /// Printed symbol (base and star, e.g. `s^*`) → field at the field point.
    pub fields: BTreeMap<String, FieldSymbol>,
    /// Printed symbol → quantity of the particle its subscript names.
    pub particles: BTreeMap<String, ParticleSymbol>,
    /// Printed symbol → function of the model.
    pub functions: BTreeMap<String, Function>,
    /// `"T/s" = "eos"`: ∂T/∂s, the derivative along the equation of state (the one the
    /// model knows without the EOS's definitions).
    #[serde(default)]
    pub derivatives: BTreeMap<String, DerivativeKind>,
    /// Symbols defined by an equation of the document, and symbols the notation defines.
    #[serde(default)]
    pub definitions: Definitions,
    /// The equation of state: which fields are functions of the thermodynamic state, and
    /// each EOS kind's constants and definitions.
    #[serde(default)]
    pub eos: EosNotation,
    pub indices: Indices,
    pub gradient: Gradient,
    /// Section heading → premise of the equations under it.
    #[serde(default)]
    pub sections: BTreeMap<String, String>,
    pub premises: BTreeMap<String, Premise>,
    /// What the diagnosis may multiply or divide a summand by.
    pub diagnosis: Diagnosis,
    /// Per-equation declarations: the kind of a special claim, its prose.
    #[serde(default)]
    pub equations: BTreeMap<String, EquationNote>,
    /// The prose of each reading rule, by rule name (see `Rule`).
    pub rules: BTreeMap<String, String>,
    /// Printed symbol → tensor (Appendix A's index notation).
    #[serde(default)]
    pub tensors: BTreeMap<String, TensorSymbol>,
    /// Index notation on the fields: which index names range over the four coordinates and
    /// which over the plane, the coordinates as index names, the covariant derivative.
    #[serde(default)]
    pub index_notation: IndexNotation,
    /// The tensors' definitions, read from `tensors.*.definitions` when the file is loaded.
    #[serde(skip)]
    pub tensor_defs: Vec<TensorDef>,
    /// A number of its own for each notation read (its clones share it): the cache of
    /// defined tensors' values is keyed by it, so one notation's never serves another's.
    #[serde(skip)]
    pub tensor_defs_id: u64,
    /// The layers it was read from, base first (`base`, then the overlay's file).
    #[serde(skip)]
    pub layers: Vec<String>,
    /// Flows (continuum fields obeying a premise's equations of motion): their fields
    /// besides T and u, and the constants their premises' equations use.
    #[serde(default)]
    pub flow: FlowNotation,
    /// Each flow premise's equations of motion, read through the parser when the notation
    /// loads (`premises.*.equations`): (LaTeX, left side, right side).
    #[serde(skip)]
    pub flow_equations: BTreeMap<String, Vec<FlowEquation>>,
}

/// What flows add to the notation: printed symbol → flow field (`bulk_pressure`, Π;
/// `density`, the conserved σ), and printed constant → the range it is drawn from, per flow
/// (ζ, τ_Π), log-uniformly.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlowNotation {
    #[serde(default)]
    pub fields: BTreeMap<String, String>,
    #[serde(default)]
    pub constants: BTreeMap<String, [f64; 2]>,
    /// Printed symbols of the derivative along the flow, D X = u^μ D_μ X (bare: no index).
    #[serde(default)]
    pub comoving: Vec<String>,
    /// A second reading of d/dτ on a flow, checked beside the first (d/dτ along the flow,
    /// ∂_τ + v^i ∂_i): `comoving`, D = u^μ ∂_μ = γ d/dτ (the derivative in the fluid's proper
    /// time, which a text may write d/dt).
    pub alternative: Option<String>,
}

impl FlowNotation {
    /// The constant printed as `key` with subscript `sub` (`\tau_\Pi`, `\zeta`), by its printed name.
    pub fn constant(&self, key: &str, sub: Option<&str>) -> Option<&str> {
        let forms: Vec<String> = match sub {
            None => vec![key.to_string()],
            Some(s) => vec![format!("{key}_{s}"), format!("{key}_{{{s}}}")],
        };
        self.constants.keys().find(|k| forms.contains(k)).map(String::as_str)
    }
}

/// One equation of motion of a flow premise, as read.
#[derive(Clone, Debug)]
pub struct FlowEquation {
    pub latex: String,
    pub lhs: super::Expr,
    pub rhs: super::Expr,
}

/// Index notation on the fields (∂_μ T, g_{μν}, Γ^λ_{μν}, D_μ V^μ): the coordinates are
/// (τ, x, y, η), the metric Milne's at the field point, every field independent of η.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndexNotation {
    /// Index names that run over (τ, x, y, η).
    #[serde(default)]
    pub spacetime: Vec<String>,
    /// Index names that run over (x, y) only (a spatial index is a spacetime index with its τ
    /// and η components projected out).
    #[serde(default)]
    pub spatial: Vec<String>,
    /// The coordinates' names as indices, in the order τ, x, y, η: `\partial_\eta T`,
    /// `\Gamma^\tau_{\eta\eta}` name one component.
    #[serde(default)]
    pub components: Vec<String>,
    /// Printed symbols of the covariant derivative D_μ (with one Γ term per index).
    #[serde(default)]
    pub covariant: Vec<String>,
}

impl IndexNotation {
    /// The range of an index name, if the notation declares it.
    pub fn range(&self, name: &str) -> Option<IndexRange> {
        if let Some(k) = self.components.iter().position(|c| c == name) {
            return Some(IndexRange::Component(k));
        }
        if self.spacetime.iter().any(|c| c == name) {
            return Some(IndexRange::Spacetime);
        }
        self.spatial.iter().any(|c| c == name).then_some(IndexRange::Spatial)
    }
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Definitions {
    /// Printed symbol → the equation of the document that defines it (c_α by Eq. 308, which
    /// the excerpt prints after the Eq. 307 that uses it).
    #[serde(default)]
    pub by_equation: BTreeMap<String, String>,
    /// Definitions in LaTeX (`W_{ab} \equiv W(|\mathbf{r}_a - \mathbf{r}_b|)`), read like a
    /// definition in the text, in order: each may use the ones before it.
    #[serde(default)]
    pub latex: Vec<LatexDefinition>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatexDefinition {
    /// `symbol \equiv expression`.
    pub latex: String,
    /// What the symbol is, in words (shown by `read` and the notation reference).
    pub prose: String,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EosNotation {
    /// The fields that are functions of the local thermodynamic state alone (T(s)): a
    /// derivative ∂X/∂Y between expressions of these, the EOS constants and the EOS's
    /// definitions is taken along the equation of state.
    #[serde(default)]
    pub state: Vec<String>,
    /// EOS kind (as a scene file names it) → its printed constants and its definitions.
    #[serde(default)]
    pub kinds: BTreeMap<String, EosKind>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EosKind {
    /// Printed symbol → the EOS parameter it is (`\kappa` → `kappa`).
    #[serde(default)]
    pub constants: BTreeMap<String, String>,
    /// The quantities this EOS defines (P, ε, w, c_s²), in LaTeX, in order.
    #[serde(default)]
    pub definitions: Vec<LatexDefinition>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TensorSymbol {
    pub kind: TensorKind,
    /// `X^{..}_{..} = expression`, one per rank.
    #[serde(default)]
    pub definitions: Vec<String>,
}

/// The derivatives the model offers a notation to name: ∂T/∂s along the EOS.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum DerivativeKind {
    Eos,
}

/// How ∇ is read.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum GradientReading {
    /// ∂/∂r at fixed τ, the field point (docs/conventions.md).
    FieldPoint,
    /// ∂/∂r_i inside a sum over i, the particle's position.
    ParticlePosition,
}

/// The kind of claim an equation makes, when it is not a chain of equal expressions.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum NoteKind {
    Chain,
    Normal,
    Normalization,
    NotCheckable,
}

/// A tensor the notation defines: its left side's indices (name, upper?) and right side.
#[derive(Clone, Debug)]
pub struct TensorDef {
    pub symbol: String,
    pub indices: Vec<(String, bool)>,
    pub rhs: super::Expr,
}

impl Notation {
    /// The ranks a tensor symbol is declared with.
    pub fn tensor_ranks(&self, symbol: &str) -> Vec<usize> {
        match self.tensors.get(symbol).map(|t| t.kind) {
            // A bare g is the metric's determinant.
            Some(TensorKind::Metric) => vec![0, 2],
            Some(TensorKind::Velocity) => vec![1],
            Some(TensorKind::Kronecker) => vec![2],
            Some(TensorKind::Christoffel) => vec![3],
            // A defined tensor takes the ranks its definitions' left sides print.
            Some(_) => self.tensors[symbol]
                .definitions
                .iter()
                .filter_map(|d| {
                    let lhs = d.split('=').next()?;
                    let toks = super::lex::lex(lhs, 0).ok()?;
                    Some(
                        toks.iter()
                            .skip(1)
                            .filter(|t| matches!(t.tok, super::lex::Tok::Cmd(_) | super::lex::Tok::Letter(_)))
                            .count(),
                    )
                })
                .collect(),
            None => vec![],
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldSymbol {
    pub field: String,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleSymbol {
    pub quantity: String,
    /// Inside a sum, the unsubscripted symbol is the summed particle's (|v⃗| in Eq. 319).
    #[serde(default)]
    pub unsubscripted_in_sum: bool,
    /// Unsubscripted outside any sum it names the field point (r).
    #[serde(default)]
    pub unsubscripted_is_point: bool,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Indices {
    /// Subscripts that name the field point wherever they appear (α). The base declares none.
    #[serde(default)]
    pub point: Vec<String>,
    /// A subscript carried by a field symbol names the field point for the whole equation
    /// (ṽ_j in Eq. 310 makes r_j the field point there). Lenient: off in the base.
    #[serde(default)]
    pub field_subscript_is_point: bool,
    /// Inside a sum, an index bound nowhere is read as the innermost sum's index (the j of
    /// W(|r − r_j|) under Σ_i). Lenient: off in the base.
    #[serde(default)]
    pub free_index_in_sum: bool,
    /// A nested sum re-using the outer index is a separate index (Eq. 314). Lenient.
    #[serde(default)]
    pub nested_sum_shadows: bool,
    /// A bare sum over a letter that is no spacetime index is over the particles, even where
    /// the letter is also a spatial index (Σ_i). Lenient: off in the base, where such a sum is
    /// refused, naming both readings.
    #[serde(default)]
    pub bare_sum_particles: bool,
    /// Upper limits of a sum that mean "every particle" (N, N_{SPH}).
    #[serde(default)]
    pub sum_upper: Vec<String>,
    /// Particle indices (single letters, a and b): bound by no sum, such an index makes the
    /// equation a claim for every particle.
    #[serde(default)]
    pub particle: Vec<String>,
    /// Letters a sum may bind to the particles, besides `particle`'s.
    #[serde(default)]
    pub summed: Vec<String>,
    /// Printed text of the time argument (`t`): `(t)`, or `(τ)`, after a particle quantity
    /// is the quantity at the current time. Lenient: none in the base.
    #[serde(default)]
    pub time_argument: Option<String>,
}

impl Indices {
    /// Whether a sum may bind `name` to the particles.
    pub fn sums_particles(&self, name: &str) -> bool {
        self.particle.iter().chain(&self.summed).any(|p| p == name)
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gradient {
    /// `field-point`: ∇ = ∂/∂r at fixed τ (docs/conventions.md, "The gradient").
    pub reading: GradientReading,
    /// `particle-position`: ∇ inside a sum read as ∂/∂r_i, checked beside the chosen one.
    pub alternative: Option<GradientReading>,
}

/// The scenes on which a premise's equations are decided.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Scenes {
    /// Every scene.
    All,
    /// Only the scenes where what the premise `sets` holds ((s/σ)_i = 1 with no rate).
    Ideal,
    /// Flows that obey the premise's `equations` (no SPH scene).
    Flow,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Premise {
    pub scenes: Scenes,
    pub prose: String,
    /// Quantities the premise fixes to a constant ((s/σ)_i ≡ 1): printed, they read as that
    /// constant; a scene where a particle's differs (or changes in time) breaks the premise.
    #[serde(default)]
    pub sets: BTreeMap<String, f64>,
    /// Equations under this premise are not read: the reason.
    #[serde(default)]
    pub not_read: Option<String>,
    /// For `scenes = "flow"`: the flow's variables it evolves (`T`, `u`, `bulk_pressure`,
    /// `density`; the others are zero), and its equations of motion in LaTeX, each `A = B`,
    /// with free indices for a component per equation.
    #[serde(default)]
    pub evolves: Vec<String>,
    #[serde(default)]
    pub equations: Vec<String>,
    /// For `scenes = "flow"`: a symmetry the drawn data keeps (`bjorken`: no transverse
    /// velocity, no dependence on x and y).
    #[serde(default)]
    pub symmetry: Option<String>,
}

impl Premise {
    /// The flow variables (`model::flow::FLOW_VARIABLES` order) this premise evolves.
    pub fn evolved(&self) -> [bool; 5] {
        use crate::model::flow;
        let mut out = [false; 5];
        for v in &self.evolves {
            match v.as_str() {
                "T" => out[flow::T] = true,
                "u" => {
                    out[flow::UX] = true;
                    out[flow::UY] = true;
                }
                name => {
                    if let Some((_, k)) = flow::FLOW_FIELD_NAMES.iter().find(|(n, _)| *n == name) {
                        out[*k] = true;
                    }
                }
            }
        }
        out
    }
}

impl Premise {
    /// Why `scene` breaks this premise (the first particle whose value differs from what the
    /// premise sets, or changes in time), or None when it keeps it.
    pub fn broken_by(&self, scene: &crate::model::Scene) -> Option<String> {
        for (q, want) in &self.sets {
            // `validate` admits only s_over_sigma.
            for (k, p) in scene.particles.iter().enumerate() {
                if p.s_over_sigma != *want {
                    return Some(format!("particle {k} has {q} = {} (the premise sets it to {want})", p.s_over_sigma));
                }
                if p.s_over_sigma_rate != 0.0 {
                    return Some(format!(
                        "particle {k} has {q}_rate = {} (the premise holds {q} constant)",
                        p.s_over_sigma_rate
                    ));
                }
            }
        }
        None
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Diagnosis {
    /// Quantities a summand may be multiplied or divided by: fields, coordinates, or
    /// particle quantities (the latter inside sums only).
    pub factors: Vec<String>,
}

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquationNote {
    /// `chain` (default), `normal`, `normalization`, `not-checkable`.
    #[serde(default)]
    pub kind: Option<NoteKind>,
    pub claim: Option<String>,
    pub reason: Option<String>,
    /// For `normal`: the printed left-hand sides of the components τ, x, y.
    #[serde(default)]
    pub components: Vec<String>,
    /// For `normalization`: the equation whose vector it normalizes.
    pub of: Option<String>,
    /// The premise this equation is decided under, in place of its section's (an equation
    /// of Section VIII that rests on the equations of motion: decided on flows).
    pub premise: Option<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum NotationError {
    #[error("{file}: cannot read notation file: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: malformed notation file: {message}")]
    Malformed { file: String, message: String },
}

impl Notation {
    /// What serde cannot check: names that must exist in the model, and every rule's prose.
    pub(super) fn validate(&self) -> Result<(), String> {
        for (k, v) in &self.coordinates {
            if !["tau", "x", "y"].contains(&v.as_str()) {
                return Err(format!("coordinates.{k}: `{v}` is not tau, x or y"));
            }
        }
        for (k, f) in &self.fields {
            if !crate::model::FIELD_NAMES.contains(&f.field.as_str()) {
                return Err(format!("fields.\"{k}\": unknown field `{}`", f.field));
            }
        }
        for (k, p) in &self.particles {
            if super::expr::ParticleQ::from_name(&p.quantity).is_none() {
                return Err(format!("particles.\"{k}\": unknown particle quantity `{}`", p.quantity));
            }
        }
        for (kind, e) in &self.eos.kinds {
            let Some(params) = crate::model::Eos::parameters(kind) else {
                return Err(format!("eos.kinds.{kind}: unknown EOS kind (known: conformal)"));
            };
            for (sym, name) in &e.constants {
                if !params.contains(&name.as_str()) {
                    return Err(format!(
                        "eos.kinds.{kind}.constants.\"{sym}\": `{name}` is not a parameter of {kind} ({params:?})"
                    ));
                }
            }
        }
        for f in &self.eos.state {
            if !crate::model::FIELD_NAMES.contains(&f.as_str()) {
                return Err(format!("eos.state: unknown field `{f}`"));
            }
        }
        for p in self.indices.particle.iter().chain(&self.indices.summed) {
            if !one_latin_letter(p) {
                return Err(format!("indices.particle: `{p}` is not one letter"));
            }
            if self.indices.point.contains(p) {
                return Err(format!("indices.particle: `{p}` is also a point index"));
            }
        }
        let ix = &self.index_notation;
        if !ix.components.is_empty() && ix.components.len() != 4 {
            return Err(format!(
                "index_notation.components: {} names; the coordinates are four (tau, x, y, eta)",
                ix.components.len()
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for (list, names) in [("spacetime", &ix.spacetime), ("spatial", &ix.spatial), ("components", &ix.components)] {
            for n in names {
                if !seen.insert(n.clone()) {
                    return Err(format!("index_notation.{list}: `{n}` is named twice"));
                }
                if self.indices.point.contains(n) || self.indices.particle.contains(n) {
                    return Err(format!("index_notation.{list}: `{n}` is also a point or particle index"));
                }
            }
        }
        if let Some(d) = ix.covariant.iter().find(|d| self.tensors.contains_key(*d)) {
            return Err(format!(
                "index_notation.covariant: `{d}` is also a tensor: `{d}^{{\\mu\\nu}}` would read two ways"
            ));
        }
        if let Some(k) = self.derivatives.keys().find(|k| *k != "T/s") {
            return Err(format!(
                "derivatives.\"{k}\": only \"T/s\" is known (other derivatives along the EOS follow from [eos])"
            ));
        }
        if self.gradient.reading != GradientReading::FieldPoint {
            return Err("gradient.reading: only field-point is known".into());
        }
        if self.gradient.alternative.is_some_and(|a| a != GradientReading::ParticlePosition) {
            return Err("gradient.alternative: only particle-position is known".into());
        }
        // D X is read where a letter stands (a command is never taken for one): say so here
        // rather than leave a comoving `\mathcal{D}` unread.
        if let Some(c) = self.flow.comoving.iter().find(|c| !one_latin_letter(c)) {
            return Err(format!(
                "flow.comoving: `{c}` is not one Latin letter (the derivative along the flow is written D X)"
            ));
        }
        if let Some(a) = self.flow.alternative.as_deref().filter(|a| *a != "comoving") {
            return Err(format!("flow.alternative: `{a}` is not known (only comoving)"));
        }
        for (id, note) in &self.equations {
            if let Some(p) = note.premise.as_deref().filter(|p| !self.premises.contains_key(*p)) {
                let known: Vec<&String> = self.premises.keys().collect();
                return Err(format!(
                    "equations.\"{id}\".premise: unknown premise `{p}` (the notation declares {known:?})"
                ));
            }
        }
        for (name, p) in &self.premises {
            if let Some(q) = p.sets.keys().find(|q| *q != "s_over_sigma") {
                return Err(format!("premises.{name}.sets: `{q}` is not a quantity a premise can set (s_over_sigma)"));
            }
            if p.scenes == Scenes::Flow {
                if p.equations.is_empty() {
                    return Err(format!("premises.{name}: scenes = \"flow\" needs its `equations` of motion"));
                }
                let known =
                    |v: &str| v == "T" || v == "u" || crate::model::flow::FLOW_FIELD_NAMES.iter().any(|(n, _)| *n == v);
                if let Some(v) = p.evolves.iter().find(|v| !known(v)) {
                    return Err(format!(
                        "premises.{name}.evolves: `{v}` is not a flow variable (T, u, bulk_pressure, density)"
                    ));
                }
                if !p.evolves.iter().any(|v| v == "T") || !p.evolves.iter().any(|v| v == "u") {
                    return Err(format!("premises.{name}.evolves: a flow evolves at least T and u"));
                }
                if !p.sets.is_empty() {
                    return Err(format!("premises.{name}: a flow premise sets nothing (`sets` is for SPH scenes)"));
                }
                if let Some(sym) = p.symmetry.as_deref().filter(|s| *s != "bjorken") {
                    return Err(format!("premises.{name}.symmetry: `{sym}` is not a symmetry of flows (bjorken)"));
                }
                continue;
            }
            if !p.equations.is_empty() || !p.evolves.is_empty() || p.symmetry.is_some() {
                return Err(format!(
                    "premises.{name}: `equations`, `evolves` and `symmetry` belong to scenes = \"flow\" (equations of motion)"
                ));
            }
            // The ideal scenes are those that keep what the premise sets, and only those.
            if (p.scenes == Scenes::Ideal) == p.sets.is_empty() {
                return Err(format!(
                    "premises.{name}: scenes = \"ideal\" goes with `sets` (what holds on those scenes), scenes = \"all\" without"
                ));
            }
        }
        for (sym, f) in &self.flow.fields {
            if !crate::model::flow::FLOW_FIELD_NAMES.iter().any(|(n, _)| n == f) {
                return Err(format!("flow.fields.\"{sym}\": `{f}` is not a flow field (bulk_pressure, density)"));
            }
            if self.fields.contains_key(sym) || self.tensors.contains_key(sym) || self.coordinate(sym).is_some() {
                return Err(format!("flow.fields.\"{sym}\": `{sym}` is already a field, tensor or coordinate"));
            }
        }
        for (sym, [lo, hi]) in &self.flow.constants {
            if !(lo.is_finite() && hi.is_finite() && *lo > 0.0 && lo <= hi) {
                return Err(format!(
                    "flow.constants.\"{sym}\": the range [{lo}, {hi}] is not 0 < lo <= hi (drawn log-uniformly)"
                ));
            }
        }
        for (h, p) in &self.sections {
            if !self.premises.contains_key(p) {
                return Err(format!("sections.\"{h}\": unknown premise `{p}`"));
            }
        }
        for rule in super::rules::RULES {
            if !self.rules.contains_key(rule) {
                return Err(format!("rules: the prose of rule `{rule}` is missing"));
            }
        }
        Ok(())
    }

    pub fn coordinate(&self, key: &str) -> Option<usize> {
        self.coordinates.get(key).map(|c| match c.as_str() {
            "tau" => 0,
            "x" => 1,
            _ => 2,
        })
    }

    pub fn note(&self, id: &str) -> EquationNote {
        self.equations.get(id).cloned().unwrap_or_default()
    }
}

/// A particle index's or a comoving derivative's name: one Latin letter, as the lexer reads it.
fn one_latin_letter(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.next().is_none()
}
