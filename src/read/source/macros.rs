//! The author's macros, expanded in the displays before they are read. `\newcommand`,
//! `\renewcommand`, `\providecommand` (with `[n]` arguments and an optional first argument's
//! `[default]`), `\def` with undelimited `#1…#9`, `\let`, and `\DeclareMathOperator` are
//! collected in document order; a display is expanded with the definitions made before it.
//! Expansion is TeX's: a call's arguments are taken unexpanded, its body with them put back
//! in front of the input and read again, so a body may end in a call that takes its
//! arguments from what follows. Tokens are made once, with TeX's standard categories (`@`
//! a letter between `\makeatletter` and `\makeatother`), so a body's `\partial#1` stays two
//! tokens whatever argument it gets.
//!
//! What the expander cannot follow is named, never guessed: a recursion past the depth
//! limit, a `\def` with delimited parameters, a definition or a catcode change inside a
//! display, a definition after a top-level `\catcode`, a call with too few arguments or
//! with an operator where an argument should be. The macro is then poisoned (defined but
//! unusable, with why), and a display that calls it is not checkable with that reason.

use super::origin::{How, Loc, SourceMap};
use crate::read::math::notation::Notation;
use std::collections::{BTreeMap, VecDeque};

/// A token: a control sequence, a character, a macro parameter, or text TeX skips (a
/// comment, and the line end and indentation after it).
#[derive(Clone, Debug, PartialEq)]
pub enum K {
    /// `\name` (a control word) or `\c` (a control symbol): the name without the backslash.
    Cs(String),
    Char(char),
    /// `#1`…`#9`.
    Param(u8),
    /// `%…` to the end of its line.
    Comment(String),
    /// The line end after a comment and the next line's indentation.
    Skip(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Tok {
    pub k: K,
    pub file: usize,
    /// Its first byte in that file.
    pub start: usize,
    pub ctx: usize,
}

impl Tok {
    /// The token as it is written.
    pub fn spelling(&self) -> String {
        match &self.k {
            K::Cs(n) => format!("\\{n}"),
            K::Char(c) => c.to_string(),
            K::Param(d) => format!("#{d}"),
            K::Comment(s) | K::Skip(s) => s.clone(),
        }
    }
    pub fn len(&self) -> usize {
        match &self.k {
            K::Cs(n) => 1 + n.len(),
            K::Char(c) => c.len_utf8(),
            K::Param(_) => 2,
            K::Comment(s) | K::Skip(s) => s.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn end(&self) -> usize {
        self.start + self.len()
    }
    pub fn is_cs(&self, name: &str) -> bool {
        matches!(&self.k, K::Cs(n) if n == name)
    }
    pub fn is_char(&self, c: char) -> bool {
        self.k == K::Char(c)
    }
    /// Text TeX does not see.
    pub fn ignored(&self) -> bool {
        matches!(self.k, K::Comment(_) | K::Skip(_))
    }
    pub fn is_space(&self) -> bool {
        matches!(self.k, K::Char(' ' | '\t' | '\n' | '\r'))
    }
    /// A control word (letters): a letter right after it would join its name.
    pub fn is_word(&self) -> bool {
        matches!(&self.k, K::Cs(n) if n.chars().next().is_some_and(|c| c.is_ascii_alphabetic() || c == '@'))
    }
}

/// A file's tokens. `\makeatletter` and `\makeatother` switch `@` to a letter and back as
/// TeX would, from the token after them.
pub fn tokenize(text: &str, file: usize) -> Vec<Tok> {
    let mut out = Vec::new();
    let mut at_letter = false;
    let mut i = 0;
    let b = text.as_bytes();
    let tok = |k: K, start: usize| Tok { k, file, start, ctx: 0 };
    while i < text.len() {
        let c = text[i..].chars().next().expect("in bounds");
        match c {
            '\\' => {
                let letter = |ch: u8| ch.is_ascii_alphabetic() || (at_letter && ch == b'@');
                let mut j = i + 1;
                while j < b.len() && letter(b[j]) {
                    j += 1;
                }
                if j > i + 1 {
                    let name = &text[i + 1..j];
                    match name {
                        "makeatletter" => at_letter = true,
                        "makeatother" => at_letter = false,
                        _ => {}
                    }
                    out.push(tok(K::Cs(name.to_string()), i));
                    i = j;
                } else if let Some(n) = text[i + 1..].chars().next() {
                    out.push(tok(K::Cs(n.to_string()), i));
                    i += 1 + n.len_utf8();
                } else {
                    out.push(tok(K::Char('\\'), i));
                    i += 1;
                }
            }
            '%' => {
                let end = text[i..].find('\n').map_or(text.len(), |k| i + k);
                out.push(tok(K::Comment(text[i..end].to_string()), i));
                if end < text.len() {
                    let mut j = end + 1;
                    while j < b.len() && (b[j] == b' ' || b[j] == b'\t') {
                        j += 1;
                    }
                    out.push(tok(K::Skip(text[end..j].to_string()), end));
                    i = j;
                } else {
                    i = end;
                }
            }
            '#' if i + 1 < b.len() && (b'1'..=b'9').contains(&b[i + 1]) => {
                out.push(tok(K::Param(b[i + 1] - b'0'), i));
                i += 2;
            }
            _ => {
                out.push(tok(K::Char(c), i));
                i += c.len_utf8();
            }
        }
    }
    out
}

/// What a name means.
#[derive(Clone, Debug)]
pub enum Meaning {
    /// `n` arguments, the first optional with `default` when given, and the body.
    Def { n: usize, default: Option<Vec<Tok>>, body: Vec<Tok> },
    /// `\let\a\b` of something that is not a macro: `\a` reads as that token.
    Alias(Tok),
    /// `\DeclareMathOperator{\op}{text}`.
    Operator(String),
    /// Defined in a way the expander does not follow: why.
    Poisoned(String),
}

#[derive(Clone, Debug)]
pub struct Macro {
    pub meaning: Meaning,
    /// Where its definition starts.
    pub defined: Loc,
}

/// LaTeX's own commands that `\providecommand` leaves alone and `\newcommand` refuses to
/// redefine: the math this reader meets, and the structure around it.
pub const BUILTIN: &[&str] = &[
    "frac",
    "dfrac",
    "tfrac",
    "sqrt",
    "partial",
    "nabla",
    "sum",
    "prod",
    "int",
    "left",
    "right",
    "cdot",
    "times",
    "tilde",
    "vec",
    "mathbf",
    "hat",
    "bar",
    "dot",
    "ddot",
    "boldsymbol",
    "mathrm",
    "mathit",
    "mathcal",
    "text",
    "operatorname",
    "underbrace",
    "overbrace",
    "quad",
    "qquad",
    "label",
    "tag",
    "nonumber",
    "notag",
    "begin",
    "end",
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
    "ldots",
    "cdots",
    "dots",
    "equiv",
    "approx",
    "sim",
    "leq",
    "geq",
    "neq",
    "infty",
    "exp",
    "log",
    "ln",
    "sin",
    "cos",
    "tan",
    "sinh",
    "cosh",
    "tanh",
    "section",
    "subsection",
    "input",
    "include",
    "ref",
    "eqref",
    "cite",
];

/// The definitions in force, in document order.
#[derive(Clone, Debug, Default)]
pub struct Macros {
    pub table: BTreeMap<String, Macro>,
    /// A top-level `\catcode` seen (where, described): every definition after it is poisoned.
    pub catcode: Option<String>,
}

/// Why a definition could not even be delimited (a missing name or body): the document
/// cannot be read past it.
#[derive(Debug)]
pub struct DefinitionError {
    pub at: usize,
    pub message: String,
}

/// Deepest nesting of macro bodies (a macro calling itself reaches it).
pub const MAX_DEPTH: usize = 64;
/// Most tokens one display may expand to.
pub const MAX_TOKENS: usize = 200_000;

fn skip_spaces(toks: &[Tok], mut i: usize) -> usize {
    while i < toks.len() && (toks[i].is_space() || toks[i].ignored()) {
        i += 1;
    }
    i
}

/// The balanced group opening at `i` (a `{`): its inner tokens and the index after its `}`.
pub fn group(toks: &[Tok], i: usize) -> Option<(Vec<Tok>, usize)> {
    if !toks.get(i)?.is_char('{') {
        return None;
    }
    let mut depth = 0usize;
    for (j, t) in toks.iter().enumerate().skip(i) {
        if t.is_char('{') {
            depth += 1;
        } else if t.is_char('}') {
            depth -= 1;
            if depth == 0 {
                return Some((toks[i + 1..j].to_vec(), j + 1));
            }
        }
    }
    None
}

/// `[ … ]` at `i` (brackets inside braces do not close it).
fn bracketed(toks: &[Tok], i: usize) -> Option<(Vec<Tok>, usize)> {
    if !toks.get(i)?.is_char('[') {
        return None;
    }
    let mut depth = 0i32;
    for (j, t) in toks.iter().enumerate().skip(i + 1) {
        if t.is_char('{') {
            depth += 1;
        } else if t.is_char('}') {
            depth -= 1;
        } else if t.is_char(']') && depth == 0 {
            return Some((toks[i + 1..j].to_vec(), j + 1));
        }
    }
    None
}

/// The text of tokens as written (the non-ignored ones).
pub fn text_of(toks: &[Tok]) -> String {
    toks.iter().filter(|t| !t.ignored()).map(Tok::spelling).collect()
}

/// A command name given as `\name` or `{\name}` at `i`: the name and the index after it.
fn command_name(toks: &[Tok], i: usize) -> Option<(String, usize)> {
    let i = skip_spaces(toks, i);
    match &toks.get(i)?.k {
        K::Cs(n) => Some((n.clone(), i + 1)),
        K::Char('{') => {
            let (inner, next) = group(toks, i)?;
            let inner: Vec<&Tok> = inner.iter().filter(|t| !t.is_space() && !t.ignored()).collect();
            match inner.as_slice() {
                [t] => match &t.k {
                    K::Cs(n) => Some((n.clone(), next)),
                    _ => None,
                },
                _ => None,
            }
        }
        _ => None,
    }
}

impl Macros {
    pub fn get(&self, name: &str) -> Option<&Macro> {
        self.table.get(name)
    }

    fn define(&mut self, name: String, meaning: Meaning, defined: Loc) {
        let meaning = match (&self.catcode, meaning) {
            (Some(at), Meaning::Def { .. } | Meaning::Alias(_)) => Meaning::Poisoned(format!(
                "it is defined after the \\catcode change at {at}, and the expander reads TeX's standard categories only"
            )),
            (_, m) => m,
        };
        self.table.insert(name, Macro { meaning, defined });
    }

    /// Reads the definition starting at token `i` (a `\newcommand`, `\def`, `\let`, …), if
    /// it is one: records it and returns the index after it.
    pub fn definition(&mut self, toks: &[Tok], i: usize) -> Result<Option<usize>, DefinitionError> {
        let K::Cs(cmd) = &toks[i].k else { return Ok(None) };
        let at = Loc { file: toks[i].file, span: crate::read::Span { start: toks[i].start, end: toks[i].end() } };
        let err = |message: String| DefinitionError { at: toks[i].start, message };
        match cmd.as_str() {
            "newcommand" | "renewcommand" | "providecommand" => {
                let mut j = i + 1;
                if toks.get(j).is_some_and(|t| t.is_char('*')) {
                    j += 1;
                }
                let Some((name, next)) = command_name(toks, j) else {
                    return Err(err(format!("\\{cmd} without the name of the command it defines")));
                };
                j = skip_spaces(toks, next);
                let mut n = 0usize;
                let mut poisoned: Option<String> = None;
                if let Some((count, next)) = bracketed(toks, j) {
                    match text_of(&count).trim().parse::<usize>() {
                        Ok(k) if k <= 9 => n = k,
                        _ => poisoned = Some(format!("its argument count `[{}]` is not 0 to 9", text_of(&count))),
                    }
                    j = skip_spaces(toks, next);
                }
                let mut default = None;
                if let Some((d, next)) = bracketed(toks, j) {
                    default = Some(d);
                    j = skip_spaces(toks, next);
                }
                let Some((body, next)) = group(toks, j) else {
                    return Err(err(format!("\\{cmd}{{\\{name}}} without its {{body}}")));
                };
                if default.is_some() && n == 0 && poisoned.is_none() {
                    poisoned = Some("it has a default for an optional argument but no arguments".into());
                }
                if poisoned.is_none() {
                    poisoned = check_body(&body, n);
                }
                let user = self.table.contains_key(&name);
                let builtin = BUILTIN.contains(&name.as_str());
                let meaning = match (cmd.as_str(), poisoned) {
                    ("providecommand", _) if user || builtin => return Ok(Some(next)),
                    ("newcommand", _) if user || builtin => Meaning::Poisoned(format!(
                        "\\newcommand defines \\{name}, which is already defined{}: LaTeX stops there (\\renewcommand redefines)",
                        if builtin { " by LaTeX" } else { "" }
                    )),
                    (_, Some(why)) => Meaning::Poisoned(why),
                    (_, None) => Meaning::Def { n, default, body },
                };
                self.define(name, meaning, at);
                Ok(Some(next))
            }
            "def" | "gdef" | "edef" | "xdef" => {
                let Some(t) = toks.get(i + 1) else { return Err(err(format!("\\{cmd} without a name"))) };
                let K::Cs(name) = &t.k else { return Err(err(format!("\\{cmd} without a name"))) };
                // The parameter text runs to the body's `{`.
                let Some(open) = (i + 2..toks.len()).find(|&k| toks[k].is_char('{')) else {
                    return Err(err(format!("\\{cmd}\\{name} without its {{body}}")));
                };
                let Some((body, next)) = group(toks, open) else {
                    return Err(err(format!("\\{cmd}\\{name}: its body's {{ is never closed")));
                };
                // Spaces after the name are no tokens to TeX; any other text before `{` is.
                let params: Vec<&Tok> = toks[skip_spaces(toks, i + 2)..open].iter().filter(|t| !t.ignored()).collect();
                let sequential = params.iter().enumerate().all(|(k, t)| t.k == K::Param(k as u8 + 1));
                let meaning = if cmd == "edef" || cmd == "xdef" {
                    Meaning::Poisoned(format!(
                        "\\{cmd} expands its body when it is defined, which the expander does not follow"
                    ))
                } else if !sequential {
                    Meaning::Poisoned(format!(
                        "\\def\\{name}{} has delimited parameters, which the expander does not follow",
                        params.iter().map(|t| t.spelling()).collect::<String>()
                    ))
                } else {
                    match check_body(&body, params.len()) {
                        Some(why) => Meaning::Poisoned(why),
                        None => Meaning::Def { n: params.len(), default: None, body },
                    }
                };
                self.define(name.clone(), meaning, at);
                Ok(Some(next))
            }
            "let" => {
                let Some((name, mut j)) = toks.get(i + 1).and_then(|t| match &t.k {
                    K::Cs(n) => Some((n.clone(), i + 2)),
                    _ => None,
                }) else {
                    return Err(err("\\let without a name".into()));
                };
                j = skip_spaces(toks, j);
                if toks.get(j).is_some_and(|t| t.is_char('=')) {
                    j += 1;
                    if toks.get(j).is_some_and(|t| t.is_char(' ')) {
                        j += 1;
                    }
                }
                let Some(target) = toks.get(j) else { return Err(err(format!("\\let\\{name} without its meaning"))) };
                let meaning = match &target.k {
                    K::Cs(other) => match self.table.get(other) {
                        Some(m) => m.meaning.clone(),
                        None => Meaning::Alias(target.clone()),
                    },
                    _ => Meaning::Alias(target.clone()),
                };
                self.define(name, meaning, at);
                Ok(Some(j + 1))
            }
            "DeclareMathOperator" => {
                let mut j = i + 1;
                if toks.get(j).is_some_and(|t| t.is_char('*')) {
                    j += 1;
                }
                let Some((name, next)) = command_name(toks, j) else {
                    return Err(err("\\DeclareMathOperator without the operator's name".into()));
                };
                let Some((text, next)) = group(toks, skip_spaces(toks, next)) else {
                    return Err(err(format!("\\DeclareMathOperator{{\\{name}}} without its {{text}}")));
                };
                self.table.insert(name, Macro { meaning: Meaning::Operator(text_of(&text)), defined: at });
                Ok(Some(next))
            }
            _ => Ok(None),
        }
    }
}

/// Why a body cannot be expanded as written: a parameter past the count, a catcode trick.
fn check_body(body: &[Tok], n: usize) -> Option<String> {
    for t in body {
        match &t.k {
            K::Param(k) if *k as usize > n => {
                return Some(format!("its body uses #{k} but it takes {n} argument(s)"));
            }
            K::Cs(c) if c == "catcode" || c == "makeatletter" || c == "makeatother" => {
                return Some(format!("its body changes catcodes (\\{c}), which the expander does not follow"));
            }
            _ => {}
        }
    }
    None
}

/// Commands a display may not hold: they define or change how TeX reads.
const NOT_IN_DISPLAYS: &[&str] = &[
    "newcommand",
    "renewcommand",
    "providecommand",
    "def",
    "gdef",
    "edef",
    "xdef",
    "let",
    "DeclareMathOperator",
    "catcode",
    "makeatletter",
    "makeatother",
];

/// Why a display's expansion stopped: the message, and the token (of the output) it names.
#[derive(Clone, Debug)]
pub struct ExpandError {
    pub at: usize,
    pub message: String,
}

/// Whether the notation declares a spelling (a math operator is kept as written then).
pub fn declares(nt: &Notation, spelling: &str) -> bool {
    nt.functions.contains_key(spelling)
        || nt.fields.contains_key(spelling)
        || nt.particles.contains_key(spelling)
        || nt.coordinates.contains_key(spelling)
        || nt.tensors.contains_key(spelling)
}

/// Expands `input` (a display's tokens) with `macros`: the output tokens, each with the
/// context it came by (new contexts and calls go into `map`), and the first error. A call
/// that fails is left in the output as written, so the rest still expands (the rows of a
/// display are still counted) and the error points at it.
pub fn expand(input: Vec<Tok>, macros: &Macros, nt: &Notation, map: &mut SourceMap) -> (Vec<Tok>, Option<ExpandError>) {
    let mut queue: VecDeque<Tok> = input.into_iter().collect();
    let mut out: Vec<Tok> = Vec::new();
    let mut error: Option<ExpandError> = None;
    let mut produced = 0usize;
    while let Some(t) = queue.pop_front() {
        if t.ignored() {
            continue;
        }
        let K::Cs(name) = &t.k else {
            out.push(t);
            continue;
        };
        let fail = |out: &mut Vec<Tok>, error: &mut Option<ExpandError>, t: Tok, message: String| {
            if error.is_none() {
                *error = Some(ExpandError { at: out.len(), message });
            }
            out.push(t);
        };
        if NOT_IN_DISPLAYS.contains(&name.as_str()) {
            let what = match queue.iter().find(|x| !x.is_space() && !x.ignored()).map(|x| &x.k) {
                Some(K::Cs(n)) if !name.starts_with("make") && name != "catcode" => format!(" \\{n}"),
                _ => String::new(),
            };
            let message = format!(
                "`\\{name}{what}` inside a display: definitions and catcode changes there are not followed (make them before the display)"
            );
            fail(&mut out, &mut error, t, message);
            continue;
        }
        let Some(m) = macros.get(name) else {
            out.push(t);
            continue;
        };
        if map.contexts[t.ctx].depth >= MAX_DEPTH {
            let message = format!(
                "macro `\\{name}` nests {MAX_DEPTH} expansions deep: it calls itself without end (recursion is not followed)"
            );
            // The rest of this runaway is dropped with it.
            fail(&mut out, &mut error, t, message);
            queue.retain(|x| map.contexts[x.ctx].depth < MAX_DEPTH);
            continue;
        }
        produced += 1;
        if produced > MAX_TOKENS || out.len() > MAX_TOKENS {
            let message = format!("macro `\\{name}` expands to more than {MAX_TOKENS} tokens: not followed");
            fail(&mut out, &mut error, t, message);
            queue.clear();
            continue;
        }
        match &m.meaning {
            Meaning::Poisoned(why) => {
                let message = format!("macro `\\{name}` cannot be expanded: {why}");
                fail(&mut out, &mut error, t, message);
            }
            Meaning::Operator(text) => {
                if declares(nt, &format!("\\{name}")) {
                    out.push(t);
                } else {
                    let message = format!(
                        "`\\{name}` is the math operator `{text}` (\\DeclareMathOperator), which the notation does not declare"
                    );
                    fail(&mut out, &mut error, t, message);
                }
            }
            Meaning::Alias(target) => {
                let call = new_call(map, &t, &t, name, m, vec![]);
                let ctx = map.context(How::Body { call }, t.ctx);
                queue.push_front(Tok { ctx, ..target.clone() });
            }
            Meaning::Def { n, default, body } => match arguments(&mut queue, *n, default.as_ref(), name) {
                Err(message) => fail(&mut out, &mut error, t, message),
                Ok((args, last)) => {
                    let uses: Vec<usize> =
                        (1..=*n).map(|k| body.iter().filter(|b| b.k == K::Param(k as u8)).count()).collect();
                    let call = new_call(map, &t, last.as_ref().unwrap_or(&t), name, m, uses);
                    let body_ctx = map.context(How::Body { call }, t.ctx);
                    let mut arg_ctx: BTreeMap<(usize, usize), usize> = BTreeMap::new();
                    let mut expansion = Vec::new();
                    for b in body {
                        match b.k {
                            K::Param(k) => {
                                for a in &args[k as usize - 1] {
                                    let ctx = *arg_ctx
                                        .entry((k as usize, a.ctx))
                                        .or_insert_with(|| map.context(How::Argument { call, k: k as usize }, a.ctx));
                                    expansion.push(Tok { ctx, ..a.clone() });
                                }
                            }
                            _ if b.ignored() => {}
                            _ => expansion.push(Tok { ctx: body_ctx, ..b.clone() }),
                        }
                    }
                    for x in expansion.into_iter().rev() {
                        queue.push_front(x);
                    }
                }
            },
        }
    }
    (out, error)
}

/// How far past a call the probe looks for its arguments (tokens).
const PROBE_WINDOW: usize = 512;

/// The expansion of the call at `toks[i]` alone, its arguments taken from the tokens after
/// it, and the index after the call: for telling whether a macro opens or closes a display
/// (`\be` for `\begin{equation}`). None for anything but a call that expands cleanly.
pub fn probe(toks: &[Tok], i: usize, macros: &Macros, nt: &Notation) -> Option<(Vec<Tok>, usize)> {
    let K::Cs(name) = &toks.get(i)?.k else { return None };
    let m = macros.get(name)?;
    let mut queue: VecDeque<Tok> = toks[i + 1..].iter().take(PROBE_WINDOW).cloned().collect();
    let before = queue.len();
    let body: Vec<Tok> = match &m.meaning {
        Meaning::Def { n, default, body } => {
            let (args, _) = arguments(&mut queue, *n, default.as_ref(), name).ok()?;
            let mut out = Vec::new();
            for b in body.iter().filter(|b| !b.ignored()) {
                match b.k {
                    K::Param(k) => out.extend(args[k as usize - 1].iter().cloned()),
                    _ => out.push(b.clone()),
                }
            }
            out
        }
        Meaning::Alias(t) => vec![t.clone()],
        _ => return None,
    };
    let after = i + 1 + before - queue.len();
    let mut scratch = SourceMap::new();
    let clean: Vec<Tok> = body.into_iter().map(|t| Tok { ctx: 0, ..t }).collect();
    let (out, err) = expand(clean, macros, nt, &mut scratch);
    err.is_none().then(|| (out.into_iter().filter(|t| !t.is_space()).collect(), after))
}

fn new_call(map: &mut SourceMap, first: &Tok, last: &Tok, name: &str, m: &Macro, uses: Vec<usize>) -> usize {
    // The call's span runs to its last argument when both ends are the same text.
    let end = if last.file == first.file && last.ctx == first.ctx && last.end() >= first.end() {
        last.end()
    } else {
        first.end()
    };
    map.calls.push(super::origin::Call {
        name: format!("\\{name}"),
        at: Loc { file: first.file, span: crate::read::Span { start: first.start, end } },
        ctx: first.ctx,
        defined: m.defined,
        uses,
    });
    map.calls.len() - 1
}

/// Takes a call's `n` arguments from the front of the queue: each a braced group (braces
/// dropped) or one letter, digit or command; the first one optional when `default` is
/// given (`[…]`). Returns them and the last token taken.
fn arguments(
    queue: &mut VecDeque<Tok>,
    n: usize,
    default: Option<&Vec<Tok>>,
    name: &str,
) -> Result<(Vec<Vec<Tok>>, Option<Tok>), String> {
    let mut args = Vec::new();
    let mut last = None;
    let skip = |q: &mut VecDeque<Tok>| {
        while q.front().is_some_and(|t| t.is_space() || t.ignored()) {
            q.pop_front();
        }
    };
    for k in 1..=n {
        if k == 1 {
            if let Some(d) = default {
                skip(queue);
                if queue.front().is_some_and(|t| t.is_char('[')) {
                    let toks: Vec<Tok> = queue.iter().cloned().collect();
                    let Some((inner, next)) = bracketed(&toks, 0) else {
                        return Err(format!("the optional argument of `\\{name}` has no closing `]`"));
                    };
                    last = Some(toks[next - 1].clone());
                    queue.drain(..next);
                    args.push(inner);
                } else {
                    args.push(d.clone());
                }
                continue;
            }
        }
        skip(queue);
        let found = |k: usize| format!("macro `\\{name}` takes {n} argument(s), the call gives {}", k - 1);
        let Some(front) = queue.front() else { return Err(found(k)) };
        match &front.k {
            K::Char('{') => {
                let toks: Vec<Tok> = queue.iter().cloned().collect();
                let Some((inner, next)) = group(&toks, 0) else {
                    return Err(format!("argument {k} of `\\{name}`: its {{ is never closed in the display"));
                };
                last = Some(toks[next - 1].clone());
                queue.drain(..next);
                args.push(inner);
            }
            K::Char('}') | K::Char('&') => return Err(found(k)),
            K::Cs(c) if c == "\\" || c == "end" => return Err(found(k)),
            K::Char(c) if c.is_ascii_alphanumeric() => {
                let t = queue.pop_front().expect("front");
                last = Some(t.clone());
                args.push(vec![t]);
            }
            K::Cs(c)
                if c.chars().all(|x| x.is_ascii_alphabetic()) && !["left", "right", "begin"].contains(&c.as_str()) =>
            {
                let t = queue.pop_front().expect("front");
                last = Some(t.clone());
                args.push(vec![t]);
            }
            _ => {
                return Err(format!(
                    "argument {k} of `\\{name}` would be `{}`: write the argument in braces",
                    front.spelling()
                ));
            }
        }
    }
    Ok((args, last))
}
