//! The plain-text format SPH codes write: whitespace-separated columns, one particle per
//! line, after a header of `#` lines:
//!
//! ```text
//! # tau0 = 1.0
//! # h = 0.9
//! # eos = conformal
//! # kappa = 2.5
//! # columns: x y vx vy ax ay nu s_over_sigma s_over_sigma_rate
//! 0.1 -0.2 0.3 0.1 0 0 1.0 1 0
//! ```
//!
//! `ax`, `ay`, `s_over_sigma` and `s_over_sigma_rate` are optional columns (defaults as in
//! TOML); any other `#` line is a comment. Every error names its line and column.

use super::eos::{Conformal, Eos};
use super::scene::{Particle, Scene};
use crate::error::SceneError;

const REQUIRED: [&str; 5] = ["x", "y", "vx", "vy", "nu"];
const KNOWN: [&str; 9] = ["x", "y", "vx", "vy", "ax", "ay", "nu", "s_over_sigma", "s_over_sigma_rate"];
const HEADER_KEYS: [&str; 4] = ["tau0", "h", "eos", "kappa"];

fn malformed(file: &str, line: usize, col: usize, m: impl std::fmt::Display) -> SceneError {
    SceneError::Malformed { file: file.to_string(), message: format!("line {line}, column {col}: {m}") }
}

pub fn from_columns_str(text: &str, file: &str) -> Result<Scene, SceneError> {
    let (mut tau0, mut h, mut eos, mut kappa) = (None, None, None::<String>, None);
    let mut columns: Option<Vec<usize>> = None;
    let mut particles = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let trimmed = raw.trim_start();
        let indent = raw.len() - trimmed.len();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(rest) = trimmed.strip_prefix('#') {
            let body = rest.trim();
            let col = indent + 1 + (rest.len() - rest.trim_start().len()) + 1;
            if let Some(list) = body.strip_prefix("columns:") {
                if columns.is_some() {
                    return Err(malformed(file, line, col, "a second `# columns:` line"));
                }
                let mut map = Vec::new();
                for name in list.split_whitespace() {
                    let k = KNOWN.iter().position(|c| *c == name).ok_or_else(|| {
                        malformed(file, line, col, format!("unknown column `{name}` (known: {})", KNOWN.join(" ")))
                    })?;
                    if map.contains(&k) {
                        return Err(malformed(file, line, col, format!("column `{name}` named twice")));
                    }
                    map.push(k);
                }
                if let Some(missing) = REQUIRED.iter().find(|r| !map.iter().any(|&k| KNOWN[k] == **r)) {
                    return Err(malformed(file, line, col, format!("the required column `{missing}` is missing")));
                }
                columns = Some(map);
                continue;
            }
            let first = body.split(|c: char| c.is_whitespace() || c == '=').next().unwrap_or("");
            if HEADER_KEYS.contains(&first) {
                let Some((key, value)) = body.split_once('=') else {
                    return Err(malformed(file, line, col, format!("expected `# {first} = VALUE`")));
                };
                let (key, value) = (key.trim(), value.trim());
                if key == "eos" {
                    eos = Some(value.to_string());
                    continue;
                }
                let x: f64 = value
                    .parse()
                    .map_err(|_| malformed(file, line, col, format!("`{key}`: `{value}` is not a number")))?;
                if !x.is_finite() {
                    return Err(malformed(file, line, col, format!("`{key}`: the value is not finite")));
                }
                let slot = match key {
                    "tau0" => &mut tau0,
                    "h" => &mut h,
                    _ => &mut kappa,
                };
                if slot.replace(x).is_some() {
                    return Err(malformed(file, line, col, format!("`{key}` given twice")));
                }
            }
            continue;
        }
        let Some(map) = &columns else {
            return Err(malformed(file, line, indent + 1, "a particle line before the `# columns:` line"));
        };
        let mut values = [f64::NAN; 9];
        let mut fields = 0;
        // Tokens and their columns by one scan of the bytes (no substring searches).
        let bytes = raw.as_bytes();
        let mut at = 0;
        loop {
            while at < bytes.len() && bytes[at].is_ascii_whitespace() {
                at += 1;
            }
            if at == bytes.len() {
                break;
            }
            let start = at;
            while at < bytes.len() && !bytes[at].is_ascii_whitespace() {
                at += 1;
            }
            let tok = &raw[start..at];
            if fields == map.len() {
                return Err(malformed(file, line, start + 1, format!("more than the {} columns named", map.len())));
            }
            let x: f64 = tok.parse().map_err(|_| {
                malformed(file, line, start + 1, format!("`{tok}` is not a number (column `{}`)", KNOWN[map[fields]]))
            })?;
            if !x.is_finite() {
                return Err(malformed(file, line, start + 1, format!("column `{}` is not finite", KNOWN[map[fields]])));
            }
            values[map[fields]] = x;
            fields += 1;
        }
        if fields < map.len() {
            return Err(malformed(file, line, raw.len() + 1, format!("{fields} of the {} columns named", map.len())));
        }
        let v = |k: usize, default: f64| if values[k].is_nan() { default } else { values[k] };
        particles.push(Particle {
            position: [values[0], values[1]],
            velocity: [values[2], values[3]],
            acceleration: [v(4, 0.0), v(5, 0.0)],
            nu: values[6],
            s_over_sigma: v(7, 1.0),
            s_over_sigma_rate: v(8, 0.0),
        });
    }
    let need = |x: Option<f64>, key: &str| {
        x.ok_or_else(|| SceneError::Malformed {
            file: file.to_string(),
            message: format!("the header has no `# {key} = …`"),
        })
    };
    let (tau0, h, kappa) = (need(tau0, "tau0")?, need(h, "h")?, need(kappa, "kappa")?);
    match eos.as_deref() {
        None | Some("conformal") => {}
        Some(kind) => return Err(SceneError::UnknownEos { file: file.to_string(), kind: kind.to_string() }),
    }
    if particles.is_empty() {
        return Err(SceneError::NoParticles { file: file.to_string() });
    }
    Scene::validated_from(tau0, h, Eos::Conformal(Conformal { kappa }), particles, file)
}
