//! Loading a notation file: its TOML, what serde cannot check (`Notation::validate`), and
//! its LaTeX — the tensors' definitions and the defined symbols — read through the parser,
//! so that a notation that does not read is refused when it loads, naming the entry.

use super::lex::{Tok, Token, lex};
use super::notation::{Notation, NotationError, TensorDef};
use super::{Kind, parse};

/// The base notation of the field (derivations/base.toml), shipped inside the binary: what
/// every document is read through, and what an overlay (`extends = "base"`) adds to.
pub const BASE: &str = include_str!("../../../derivations/base.toml");

impl Notation {
    /// A notation file: a whole notation, or an overlay on the base (`extends = "base"`),
    /// which only adds to it (`overlay`).
    pub fn parse(text: &str, file: &str) -> Result<Notation, NotationError> {
        let malformed = |message: String| NotationError::Malformed { file: file.into(), message };
        let mut table: toml::Table = toml::from_str(text).map_err(|e| malformed(e.to_string()))?;
        let mut layers = Vec::new();
        match table.remove("extends") {
            None => {}
            Some(toml::Value::String(b)) if b == "base" => {
                let mut base: toml::Table = toml::from_str(BASE).expect("the base notation is TOML");
                overlay(&mut base, table, "").map_err(malformed)?;
                table = base;
                layers.push("base".to_string());
            }
            Some(v) => {
                return Err(malformed(format!("extends = {v}: only \"base\" (the base notation) can be extended")));
            }
        }
        layers.push(file.to_string());
        let mut n: Notation = table.try_into().map_err(|e: toml::de::Error| malformed(e.to_string()))?;
        n.layers = layers;
        n.validate().map_err(malformed)?;
        read_tensor_defs(&mut n).map_err(malformed)?;
        let (syms, _) = super::define::notation_symbols(&n).map_err(|m| malformed(format!("definitions: {m}")))?;
        n.flow_equations = read_flow_equations(&n, &syms).map_err(malformed)?;
        Ok(n)
    }

    /// The base notation alone (for documents no notation is named for).
    pub fn base() -> Notation {
        static BASE_READ: std::sync::OnceLock<Notation> = std::sync::OnceLock::new();
        BASE_READ
            .get_or_init(|| {
                let mut n = Notation::parse(BASE, "base").expect("the base notation reads");
                n.layers = vec!["base".to_string()];
                n
            })
            .clone()
    }

    pub fn load(path: &std::path::Path) -> Result<Notation, NotationError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| NotationError::Unreadable { file: file.clone(), message: e.to_string() })?;
        Notation::parse(&text, &file)
    }
}

/// An overlay's table laid over the base's: a new key is added, a table merged key by key, a
/// list extended by the entries it lacks, a switch turned on (false → true: a lenient reading
/// enabled), and prose (a `prose` key, a rule's entry under `[rules]`) replaced by the
/// overlay's words. Anything else the base declares cannot be changed: an error naming it.
fn overlay(base: &mut toml::Table, over: toml::Table, path: &str) -> Result<(), String> {
    for (key, v) in over {
        let at = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
        let Some(old) = base.get_mut(&key) else {
            base.insert(key, v);
            continue;
        };
        let prose = key == "prose" || path == "rules";
        match (old, v) {
            (toml::Value::Table(a), toml::Value::Table(b)) => overlay(a, b, &at)?,
            (toml::Value::Array(a), toml::Value::Array(b)) => {
                for x in b {
                    if !a.contains(&x) {
                        a.push(x);
                    }
                }
            }
            (toml::Value::Boolean(a), toml::Value::Boolean(true)) => *a = true,
            (toml::Value::String(a), toml::Value::String(b)) if prose => *a = b,
            (a, b) if *a == b => {}
            (a, b) => {
                return Err(format!(
                    "{at}: the base notation declares {a}; an overlay only adds to it (it cannot make it {b})"
                ));
            }
        }
    }
    Ok(())
}

fn read_tensor_defs(n: &mut Notation) -> Result<(), String> {
    let mut defs = Vec::new();
    for (symbol, t) in &n.tensors {
        for text in &t.definitions {
            let toks = lex(text, 0).map_err(|e| format!("tensors.\"{symbol}\": {}", e.message))?;
            let eq = toks
                .iter()
                .position(|t| t.tok == Tok::Eq)
                .ok_or_else(|| format!("tensors.\"{symbol}\": a definition needs `=`"))?;
            let read = |part: &[Token]| {
                parse::parse_side(part, text, n, None, &[])
                    .map(|(e, _)| e)
                    .map_err(|e| format!("tensors.\"{symbol}\": `{text}`: {}", e.message))
            };
            let lhs = read(&toks[..eq])?;
            let rhs = read(&toks[eq + 1..])?;
            let Kind::Tensor { symbol: s, indices, .. } = lhs.kind else {
                return Err(format!("tensors.\"{symbol}\": the left side of `{text}` is not the tensor"));
            };
            if &s != symbol {
                return Err(format!("tensors.\"{symbol}\": `{text}` defines `{s}`"));
            }
            defs.push(TensorDef { symbol: s, indices, rhs });
        }
    }
    n.tensor_defs = defs;
    static READ: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    n.tensor_defs_id = READ.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    Ok(())
}

/// Each flow premise's equations of motion, read through the parser with the notation's
/// symbols (T^{μν}, θ): an equation that does not read is refused, naming it.
fn read_flow_equations(
    n: &Notation,
    syms: &super::symbols::Symbols,
) -> Result<std::collections::BTreeMap<String, Vec<super::notation::FlowEquation>>, String> {
    let mut out = std::collections::BTreeMap::new();
    for (name, p) in n.premises.iter().filter(|(_, p)| p.scenes == super::notation::Scenes::Flow) {
        let mut eqs = Vec::new();
        for text in &p.equations {
            let at = |m: String| format!("premises.{name}.equations: `{text}`: {m}");
            let toks = lex(text, 0).map_err(|e| at(e.message))?;
            let eqs_at: Vec<usize> =
                toks.iter().enumerate().filter(|(_, t)| t.tok == Tok::Eq).map(|(k, _)| k).collect();
            let [eq] = eqs_at[..] else {
                return Err(at("an equation of motion is one `A = B`".into()));
            };
            let cx = parse::Context { nt: n, premise: None, point: &[], syms, at: usize::MAX };
            let read =
                |part: &[Token]| parse::parse_side_in(part, text, &cx).map(|(e, _)| e).map_err(|e| at(e.message));
            let (lhs, rhs) = (read(&toks[..eq])?, read(&toks[eq + 1..])?);
            eqs.push(super::notation::FlowEquation { latex: text.clone(), lhs, rhs });
        }
        out.insert(name.clone(), eqs);
    }
    Ok(out)
}
