//! Loading a notation file: its TOML, what serde cannot check (`Notation::validate`), and
//! its LaTeX — the tensors' definitions and the defined symbols — read through the parser,
//! so that a notation that does not read is refused when it loads, naming the entry.

use super::lex::{Tok, Token, lex};
use super::notation::{Notation, NotationError, TensorDef};
use super::{Kind, parse};

impl Notation {
    pub fn parse(text: &str, file: &str) -> Result<Notation, NotationError> {
        let malformed = |message: String| NotationError::Malformed { file: file.into(), message };
        let mut n: Notation = toml::from_str(text).map_err(|e| malformed(e.to_string()))?;
        n.validate().map_err(malformed)?;
        read_tensor_defs(&mut n).map_err(malformed)?;
        super::define::notation_symbols(&n).map_err(|m| malformed(format!("definitions: {m}")))?;
        Ok(n)
    }

    pub fn load(path: &std::path::Path) -> Result<Notation, NotationError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| NotationError::Unreadable { file: file.clone(), message: e.to_string() })?;
        Notation::parse(&text, &file)
    }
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
