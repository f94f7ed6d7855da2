//! A LaTeX paper as its author wrote it: its files joined where `\input{…}` or
//! `\include{…}` names them (relative to the including file, `.tex` optional; a file
//! included twice, a missing file and a cycle are named errors), its macros expanded in the
//! displays (`macros`), and its equations numbered as LaTeX numbers them.
//!
//! The document's text is the files joined, with each display's body replaced by its
//! expansion; outside the displays it is the source as written. `origin::SourceMap` says
//! for each byte where it came from, so that errors name the author's file, line and column.
//!
//! Numbering, as LaTeX does it (the report's id is the number the PDF shows):
//! - `equation` and `multline` take one number, `align`, `flalign`, `alignat` and `gather`
//!   one per row (rows split on `\\` outside braces and inner environments, so a `split`
//!   or `aligned` inside is one row); a trailing `\\` makes an empty row, which LaTeX
//!   numbers too (the counter steps; no equation gets that number).
//! - `\nonumber` or `\notag` leaves a row unnumbered; `\tag{x}` (`\tag*{x}`) numbers it x
//!   without stepping the counter; starred environments, `\[ … \]` and `$$ … $$` are
//!   unnumbered unless tagged.
//! - `\numberwithin{equation}{section}` (or `{subsection}`) prefixes the section's number
//!   and resets the counter at each `\section`; after `\appendix` sections are lettered
//!   (A.1). `\setcounter`/`\addtocounter` on `equation` and `section` are followed, and
//!   `subequations` numbers its rows 4a, 4b, ….
//!
//! Equations from a display: a row beginning with `=` (or `+`, `−`) continues the chain of
//! the row above. Every numbered chain is one equation, id its first numbered row's number;
//! unnumbered chains belong to the next numbered chain below them (to the last one when
//! none follows), as a number printed at the end of a block stands for the block. A display
//! with no numbered row is one equation, `display-K` by its position, as in Markdown. Each
//! line of an equation keeps the number of its row (`Equation::line_numbers`), and its
//! `\label` is kept beside the number.

use super::claims::{Document, DocumentError, Equation, split_claims};
use super::macros::{self, K, Macros, Tok, group, text_of, tokenize};
use super::origin::{Include, SourceFile, SourceMap};
use crate::read::math::lex::{Tok as LTok, lex};
use crate::read::math::notation::Notation;
use crate::read::{ReadError, Span};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// How a file is read (the disk, or corrected copies in memory).
pub type ReadFile<'a> = &'a dyn Fn(&Path) -> std::io::Result<String>;

pub fn disk(p: &Path) -> std::io::Result<String> {
    std::fs::read_to_string(p)
}

pub fn load(path: &Path, nt: &Notation) -> Result<Document, DocumentError> {
    load_with(path, nt, &disk)
}

pub fn load_with(path: &Path, nt: &Notation, read_file: ReadFile) -> Result<Document, DocumentError> {
    let file = path.display().to_string();
    let text = read_file(path).map_err(|e| DocumentError::Unreadable { file: file.clone(), message: e.to_string() })?;
    read_with(&text, &file, nt, read_file)
}

/// A LaTeX text named `file`; its `\input`s are read from the disk beside it.
pub fn read(text: &str, file: &str, nt: &Notation) -> Result<Document, DocumentError> {
    read_with(text, file, nt, &disk)
}

pub fn read_with(text: &str, file: &str, nt: &Notation, read_file: ReadFile) -> Result<Document, DocumentError> {
    let mut w = Walker {
        nt,
        read_file,
        map: SourceMap::new(),
        text: String::new(),
        macros: Macros::default(),
        displays: Vec::new(),
        section: None,
        premise: None,
        numbering: Numbering::default(),
        stack: Vec::new(),
        seen: BTreeMap::new(),
        labels: BTreeMap::new(),
    };
    let root = PathBuf::from(file);
    w.map.files.push(SourceFile { name: file.to_string(), path: Some(root.clone()), text: text.to_string() });
    w.seen.insert(normalize(&root), 0);
    w.walk(0)?;
    let Walker { map, text, displays, .. } = w;
    let mut equations = Vec::new();
    for d in &displays {
        equations.extend(d.equations(&text));
    }
    let doc = Document { file: file.to_string(), text, equations, map };
    check_unique(&doc)?;
    Ok(doc)
}

/// Ids name one equation each (labels are checked as they are read).
fn check_unique(doc: &Document) -> Result<(), DocumentError> {
    let mut ids = BTreeSet::new();
    for e in &doc.equations {
        if !ids.insert(e.id.clone()) {
            return Err(DocumentError::Malformed {
                file: doc.file.clone(),
                message: format!("{}: equation ({}) is numbered twice", doc.map.where_is(e.span.start), e.id),
            });
        }
    }
    Ok(())
}

/// A path with `.` and `a/..` taken out, to tell two names of one file apart from two files.
pub fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Rows {
    /// One number for the display (`equation`, `multline`).
    One,
    /// One number a row (`align`, `gather`, …).
    Each,
}

/// The display environments: (name, rows, numbered).
const ENVIRONMENTS: [(&str, Rows, bool); 14] = [
    ("equation", Rows::One, true),
    ("equation*", Rows::One, false),
    ("multline", Rows::One, true),
    ("multline*", Rows::One, false),
    ("displaymath", Rows::One, false),
    ("align", Rows::Each, true),
    ("align*", Rows::Each, false),
    ("gather", Rows::Each, true),
    ("gather*", Rows::Each, false),
    ("flalign", Rows::Each, true),
    ("flalign*", Rows::Each, false),
    ("alignat", Rows::Each, true),
    ("alignat*", Rows::Each, false),
    ("eqnarray", Rows::Each, true),
];

#[derive(Clone, Debug, PartialEq)]
enum Delim {
    Env(String),
    Bracket,
    Dollars,
}

impl Delim {
    fn rows(&self) -> (Rows, bool) {
        match self {
            Delim::Env(n) => ENVIRONMENTS.iter().find(|e| e.0 == n).map_or((Rows::One, false), |e| (e.1, e.2)),
            _ => (Rows::One, false),
        }
    }
    fn opener(&self) -> String {
        match self {
            Delim::Env(n) => format!("\\begin{{{n}}}"),
            Delim::Bracket => "\\[".into(),
            Delim::Dollars => "$$".into(),
        }
    }
    fn closer(&self) -> String {
        match self {
            Delim::Env(n) => format!("\\end{{{n}}}"),
            Delim::Bracket => "\\]".into(),
            Delim::Dollars => "$$".into(),
        }
    }
}

/// `\begin{name}` at `i`: the name and the index after it.
fn environment(toks: &[Tok], i: usize, word: &str) -> Option<(String, usize)> {
    if !toks.get(i)?.is_cs(word) {
        return None;
    }
    let (inner, next) = group(toks, i + 1)?;
    Some((text_of(&inner).trim().to_string(), next))
}

/// A display delimiter written out at `i`: the delimiter and the index after it.
fn literal_opener(toks: &[Tok], i: usize) -> Option<(Delim, usize)> {
    let t = toks.get(i)?;
    if t.is_cs("[") {
        return Some((Delim::Bracket, i + 1));
    }
    if t.is_char('$') && toks.get(i + 1).is_some_and(|u| u.is_char('$') && u.start == t.start + 1) {
        return Some((Delim::Dollars, i + 2));
    }
    let (name, mut next) = environment(toks, i, "begin")?;
    if !ENVIRONMENTS.iter().any(|e| e.0 == name) {
        return None;
    }
    // alignat's column count is no mathematics.
    if name.starts_with("alignat") {
        if let Some((_, after)) = group(toks, next) {
            next = after;
        }
    }
    Some((Delim::Env(name), next))
}

fn literal_closer(toks: &[Tok], i: usize, d: &Delim) -> Option<usize> {
    let t = toks.get(i)?;
    match d {
        Delim::Bracket => t.is_cs("]").then_some(i + 1),
        Delim::Dollars => (t.is_char('$') && toks.get(i + 1).is_some_and(|u| u.is_char('$') && u.start == t.start + 1))
            .then_some(i + 2),
        Delim::Env(n) => environment(toks, i, "end").filter(|(m, _)| m == n).map(|(_, next)| next),
    }
}

#[derive(Default)]
struct Numbering {
    equation: i64,
    section: i64,
    subsection: i64,
    appendix: bool,
    /// 0: none, 1: section, 2: subsection.
    within: u8,
    /// Inside `subequations`: the parent number and the rows numbered so far.
    sub: Option<(String, u32)>,
}

impl Numbering {
    fn section_label(&self) -> String {
        if self.appendix && self.section > 0 {
            let mut n = self.section;
            let mut s = String::new();
            while n > 0 {
                n -= 1;
                s.insert(0, (b'A' + (n % 26) as u8) as char);
                n /= 26;
            }
            s
        } else {
            self.section.to_string()
        }
    }
    fn format(&self, n: i64) -> String {
        match self.within {
            1 => format!("{}.{n}", self.section_label()),
            2 => format!("{}.{}.{n}", self.section_label(), self.subsection),
            _ => n.to_string(),
        }
    }
    /// The next number LaTeX gives a numbered row.
    fn next(&mut self) -> String {
        if let Some((parent, k)) = &mut self.sub {
            *k += 1;
            return format!("{parent}{}", (b'a' + ((*k - 1) % 26) as u8) as char);
        }
        self.equation = self.equation.saturating_add(1);
        self.format(self.equation)
    }
}

/// One row of a display as numbered.
#[derive(Clone, Debug)]
struct RowRead {
    span: Span,
    number: Option<String>,
    label: Option<String>,
}

struct DisplayRead {
    body: Span,
    section: Option<String>,
    premise: Option<String>,
    position: usize,
    rows_kind: Rows,
    rows: Vec<RowRead>,
    /// `\tag{…}` and `\label{…}`: no mathematics, blanked before lexing.
    masks: Vec<Span>,
    error: Option<ReadError>,
}

struct Walker<'a> {
    nt: &'a Notation,
    read_file: ReadFile<'a>,
    map: SourceMap,
    text: String,
    macros: Macros,
    displays: Vec<DisplayRead>,
    section: Option<String>,
    premise: Option<String>,
    numbering: Numbering,
    /// The files being read, outermost first (for naming a cycle).
    stack: Vec<usize>,
    /// Every file read, by normalized path.
    seen: BTreeMap<PathBuf, usize>,
    /// Every `\label` given, and where.
    labels: BTreeMap<String, usize>,
}

impl Walker<'_> {
    fn malformed(&self, file: usize, at: usize, message: String) -> DocumentError {
        DocumentError::Malformed {
            file: self.map.files[0].name.clone(),
            message: format!("{}: {message}", self.map.describe_loc(file, at)),
        }
    }

    /// Copies a token of the source into the text as written.
    fn emit(&mut self, t: &Tok) {
        let at = self.text.len();
        self.text.push_str(&t.spelling());
        self.map.push(at, t.len(), t.file, t.start, t.ctx, false);
    }

    fn walk(&mut self, file: usize) -> Result<(), DocumentError> {
        self.stack.push(file);
        let text = self.map.files[file].text.clone();
        let toks = tokenize(&text, file);
        let mut i = 0;
        while i < toks.len() {
            let t = &toks[i];
            if let K::Comment(c) = &t.k {
                let line_start = text[..t.start].rfind('\n').map_or(0, |k| k + 1);
                if text[line_start..t.start].trim().is_empty() {
                    self.directive(c, file, t.start)?;
                }
            }
            if let Some((d, next)) = literal_opener(&toks, i) {
                i = self.display(&toks, i, next, d, false, file)?;
                continue;
            }
            if let K::Cs(name) = &t.k {
                if self.macros.get(name).is_some() {
                    let opener = macros::probe(&toks, i, &self.macros, self.nt)
                        .and_then(|(first, after)| literal_opener(&first, 0).map(|(d, _)| (d, after)));
                    if let Some((d, after)) = opener {
                        i = self.display(&toks, i, after, d, true, file)?;
                        continue;
                    }
                }
                match name.as_str() {
                    "input" | "include" => {
                        i = self.include(&toks, i, file)?;
                        continue;
                    }
                    "catcode" => {
                        let at = self.map.describe_loc(file, t.start);
                        self.macros.catcode.get_or_insert(at);
                    }
                    "section" | "subsection" | "subsubsection" => self.heading(&toks, i, name),
                    "appendix" => {
                        self.numbering.appendix = true;
                        self.numbering.section = 0;
                        self.numbering.subsection = 0;
                    }
                    "numberwithin" | "setcounter" | "addtocounter" | "stepcounter" | "refstepcounter" => {
                        self.counter(&toks, i, name, file)?
                    }
                    "begin" | "end" => {
                        if let Some((env, _)) = environment(&toks, i, name) {
                            if env == "subequations" {
                                if name == "begin" {
                                    let parent = self.numbering.next();
                                    self.numbering.sub = Some((parent, 0));
                                } else {
                                    self.numbering.sub = None;
                                }
                            }
                        }
                    }
                    _ => {}
                }
                match self.macros.definition(&toks, i) {
                    Err(e) => return Err(self.malformed(file, e.at, e.message)),
                    Ok(Some(next)) => {
                        for t in &toks[i..next] {
                            self.emit(t);
                        }
                        i = next;
                        continue;
                    }
                    Ok(None) => {}
                }
            }
            self.emit(&toks[i]);
            i += 1;
        }
        self.stack.pop();
        Ok(())
    }

    /// `% derivcheck: premise = NAME` at the start of a line.
    fn directive(&mut self, comment: &str, file: usize, at: usize) -> Result<(), DocumentError> {
        let rest = comment.trim_start_matches('%').trim();
        let Some(v) = rest.strip_prefix("derivcheck:") else { return Ok(()) };
        let line = comment.trim();
        let Some(p) = v.trim().strip_prefix("premise").map(|r| r.trim_start().trim_start_matches('=').trim()) else {
            return Err(self.malformed(
                file,
                at,
                format!("line `{line}`: the only directive is `derivcheck: premise = NAME`"),
            ));
        };
        if !self.nt.premises.contains_key(p) {
            let known: Vec<&String> = self.nt.premises.keys().collect();
            return Err(self.malformed(
                file,
                at,
                format!("line `{line}`: unknown premise `{p}` (the notation declares {known:?})"),
            ));
        }
        self.premise = Some(p.to_string());
        Ok(())
    }

    fn heading(&mut self, toks: &[Tok], i: usize, name: &str) {
        let mut j = i + 1;
        let starred = toks.get(j).is_some_and(|t| t.is_char('*'));
        if starred {
            j += 1;
        }
        if toks.get(j).is_some_and(|t| t.is_char('[')) {
            if let Some(k) = (j..toks.len()).find(|&k| toks[k].is_char(']')) {
                j = k + 1;
            }
        }
        let Some((title, _)) = group(toks, j) else { return };
        let title = text_of(&title).trim().to_string();
        if !starred {
            let n = &mut self.numbering;
            match name {
                "section" => {
                    n.section = n.section.saturating_add(1);
                    n.subsection = 0;
                    if n.within >= 1 {
                        n.equation = 0;
                    }
                }
                "subsection" => {
                    n.subsection = n.subsection.saturating_add(1);
                    if n.within == 2 {
                        n.equation = 0;
                    }
                }
                _ => {}
            }
        }
        if let Some(p) = self.nt.sections.get(&title) {
            self.premise = Some(p.clone());
        }
        self.section = Some(title);
    }

    fn counter(&mut self, toks: &[Tok], i: usize, name: &str, file: usize) -> Result<(), DocumentError> {
        let Some((counter, next)) = group(toks, i + 1) else { return Ok(()) };
        let counter = text_of(&counter).trim().to_string();
        let value = group(toks, next).map(|(v, _)| text_of(&v).trim().to_string());
        if name == "numberwithin" {
            if counter != "equation" {
                return Ok(());
            }
            self.numbering.within = match value.as_deref() {
                Some("section") => 1,
                Some("subsection") => 2,
                other => {
                    return Err(self.malformed(
                        file,
                        toks[i].start,
                        format!(
                            "\\numberwithin{{equation}}{{{}}}: only section and subsection are followed",
                            other.unwrap_or("")
                        ),
                    ));
                }
            };
            return Ok(());
        }
        let slot = match counter.as_str() {
            "equation" => &mut self.numbering.equation,
            "section" => &mut self.numbering.section,
            "subsection" => &mut self.numbering.subsection,
            _ => return Ok(()),
        };
        if name == "stepcounter" || name == "refstepcounter" {
            *slot = slot.saturating_add(1);
            return Ok(());
        }
        // TeX's counters are 32-bit integers.
        let Some(n) = value.as_deref().and_then(|v| v.parse::<i32>().ok()).map(i64::from) else {
            let v = value.unwrap_or_default();
            return Err(self.malformed(
                file,
                toks[i].start,
                format!("\\{name}{{{counter}}}{{{v}}}: the value is not a number the reader can follow"),
            ));
        };
        if name == "setcounter" {
            *slot = n;
        } else {
            *slot = slot.saturating_add(n);
        }
        Ok(())
    }

    fn include(&mut self, toks: &[Tok], i: usize, file: usize) -> Result<usize, DocumentError> {
        let cmd = toks[i].spelling();
        let Some((arg, next)) = group(toks, i + 1) else {
            return Err(self.malformed(file, toks[i].start, format!("{cmd} without {{…}}: write {cmd}{{file}}")));
        };
        let name = text_of(&arg).trim().to_string();
        let dir =
            self.map.files[file].path.as_ref().and_then(|p| p.parent().map(Path::to_path_buf)).unwrap_or_default();
        let tries: Vec<PathBuf> = if name.ends_with(".tex") {
            vec![dir.join(&name)]
        } else {
            vec![dir.join(format!("{name}.tex")), dir.join(&name)]
        };
        let mut found = None;
        let mut why = String::new();
        for p in &tries {
            match (self.read_file)(p) {
                Ok(text) => {
                    found = Some((p.clone(), text));
                    break;
                }
                Err(e) if why.is_empty() => why = e.to_string(),
                Err(_) => {}
            }
        }
        let Some((path, text)) = found else {
            let names: Vec<String> = tries.iter().map(|p| p.display().to_string()).collect();
            return Err(self.malformed(
                file,
                toks[i].start,
                format!("{cmd}{{{name}}}: no file {} ({why})", names.join(" or ")),
            ));
        };
        let key = normalize(&path);
        if let Some(&k) = self.seen.get(&key) {
            if self.stack.contains(&k) {
                let mut chain: Vec<String> = self.stack.iter().map(|f| self.map.files[*f].name.clone()).collect();
                chain.push(path.display().to_string());
                let from = chain.iter().position(|c| *c == self.map.files[k].name).unwrap_or(0);
                return Err(self.malformed(
                    file,
                    toks[i].start,
                    format!("{cmd}{{{name}}} closes a cycle of inputs: {}", chain[from..].join(" → ")),
                ));
            }
            return Err(self.malformed(
                file,
                toks[i].start,
                format!(
                    "{cmd}{{{name}}}: {} is included a second time (each file is read once; LaTeX would repeat its equations)",
                    path.display()
                ),
            ));
        }
        let child = self.map.files.len();
        self.map.files.push(SourceFile { name: path.display().to_string(), path: Some(path), text });
        self.seen.insert(key, child);
        let open = &toks[i + 1];
        self.map.includes.push(Include {
            parent: file,
            arg: Span { start: open.end(), end: toks[next - 1].start },
            child,
        });
        self.walk(child)?;
        Ok(next)
    }

    /// A display whose opener spans tokens `i..body` (`by_macro`: the opener is a call of a
    /// macro that expands to it): finds its closer, expands its body, numbers its rows.
    fn display(
        &mut self,
        toks: &[Tok],
        i: usize,
        body: usize,
        d: Delim,
        by_macro: bool,
        file: usize,
    ) -> Result<usize, DocumentError> {
        let closer = d.closer();
        let mut k = body;
        let (end, closer_by_macro) = loop {
            if k >= toks.len() {
                return Err(self.malformed(
                    file,
                    toks[i].start,
                    format!("`{}` is never closed by `{closer}`", d.opener()),
                ));
            }
            if let Some(after) = literal_closer(toks, k, &d) {
                break (after, false);
            }
            if let Some((first, after)) = macros::probe(toks, k, &self.macros, self.nt) {
                if (0..first.len()).any(|p| literal_closer(&first, p, &d).is_some()) {
                    break (after, true);
                }
            }
            k += 1;
        };
        for t in &toks[i..body] {
            self.emit(t);
        }
        // A delimiting macro is expanded with the body (what it puts inside the display
        // belongs to it), and its delimiter taken off the expansion.
        let from = if by_macro { i } else { body };
        let to = if closer_by_macro { end } else { k };
        let (mut out, err) = macros::expand(toks[from..to].to_vec(), &self.macros, self.nt, &mut self.map);
        let mut err_at = err.as_ref().map(|e| e.at);
        if closer_by_macro {
            if let Some(p) = (0..out.len()).rev().find(|&p| literal_closer(&out, p, &d).is_some()) {
                out.truncate(p);
            }
        }
        if by_macro {
            let first = out.iter().position(|t| !t.is_space()).unwrap_or(0);
            if let Some((_, after)) = literal_opener(&out, first) {
                out.drain(..after);
                err_at = err_at.map(|a| a.saturating_sub(after));
            }
        }
        // The expansion, a space put where a command would swallow the letter after it.
        let body_start = self.text.len();
        let mut spans = Vec::with_capacity(out.len());
        let mut prev: Option<&Tok> = None;
        for t in &out {
            if let Some(p) = prev.filter(|p| p.is_word() && matches!(t.k, K::Char(c) if c.is_ascii_alphabetic())) {
                let at = self.text.len();
                self.text.push(' ');
                self.map.push(at, 1, p.file, p.end(), p.ctx, true);
            }
            let at = self.text.len();
            self.text.push_str(&t.spelling());
            self.map.push(at, t.len(), t.file, t.start, t.ctx, false);
            spans.push(Span { start: at, end: self.text.len() });
            prev = Some(t);
        }
        let body_span = Span { start: body_start, end: self.text.len() };
        for t in &toks[k..end] {
            self.emit(t);
        }
        let mut error = err.map(|e| {
            let span =
                err_at.and_then(|a| spans.get(a).copied()).unwrap_or(Span { start: body_start, end: body_start });
            ReadError::new(span, e.message)
        });
        let (rows_kind, numbered) = d.rows();
        let (rows, masks, row_error) = self.rows(&out, &spans, body_span, rows_kind, numbered);
        if error.is_none() {
            error = row_error;
        }
        for r in &rows {
            if let Some(l) = &r.label {
                if let Some(first) = self.labels.insert(l.clone(), r.span.start) {
                    return Err(DocumentError::Malformed {
                        file: self.map.files[0].name.clone(),
                        message: format!(
                            "{}: \\label{{{l}}} is given twice (first at {})",
                            self.map.where_is(r.span.start),
                            self.map.where_is(first)
                        ),
                    });
                }
            }
        }
        self.displays.push(DisplayRead {
            body: body_span,
            section: self.section.clone(),
            premise: self.premise.clone(),
            position: self.displays.len() + 1,
            rows_kind,
            rows,
            masks,
            error,
        });
        Ok(end)
    }

    /// The rows of an expanded body, numbered; the spans of `\tag` and `\label`.
    fn rows(
        &mut self,
        out: &[Tok],
        spans: &[Span],
        body: Span,
        kind: Rows,
        numbered: bool,
    ) -> (Vec<RowRead>, Vec<Span>, Option<ReadError>) {
        struct Raw {
            span: Span,
            tag: Option<String>,
            label: Option<String>,
            nonumber: bool,
        }
        let mut raws =
            vec![Raw { span: Span { start: body.start, end: body.end }, tag: None, label: None, nonumber: false }];
        let mut masks = Vec::new();
        let mut error = None;
        let (mut braces, mut envs) = (0i32, 0i32);
        let mut k = 0;
        while k < out.len() {
            let t = &out[k];
            match &t.k {
                K::Char('{') => braces += 1,
                K::Char('}') => braces -= 1,
                K::Cs(c) if c == "begin" => envs += 1,
                K::Cs(c) if c == "end" => envs -= 1,
                K::Cs(c) if c == "\\" && braces == 0 && envs == 0 && kind == Rows::Each => {
                    raws.last_mut().expect("a row").span.end = spans[k].start;
                    let next = spans.get(k + 1).map_or(body.end, |s| s.start);
                    raws.push(Raw {
                        span: Span { start: next, end: body.end },
                        tag: None,
                        label: None,
                        nonumber: false,
                    });
                }
                K::Cs(c) if c == "nonumber" || c == "notag" => raws.last_mut().expect("a row").nonumber = true,
                K::Cs(c) if c == "tag" || c == "label" => {
                    let mut j = k + 1;
                    if c == "tag" && out.get(j).is_some_and(|x| x.is_char('*')) {
                        j += 1;
                    }
                    if let Some((inner, next)) = group(out, j) {
                        let value = text_of(&inner).trim().to_string();
                        masks.push(Span { start: spans[k].start, end: spans[next - 1].end });
                        let row = raws.last_mut().expect("a row");
                        let slot = if c == "tag" { &mut row.tag } else { &mut row.label };
                        if slot.is_some() && error.is_none() {
                            error = Some(ReadError::new(
                                spans[k],
                                format!("a second \\{c} in one row: LaTeX refuses it (one number, one label a row)"),
                            ));
                        }
                        *slot = Some(value);
                        k = next;
                        continue;
                    }
                }
                _ => {}
            }
            k += 1;
        }
        let rows = raws
            .into_iter()
            .map(|r| {
                let number = match (&r.tag, numbered && !r.nonumber) {
                    (Some(t), _) => Some(t.clone()),
                    (None, true) => Some(self.numbering.next()),
                    (None, false) => None,
                };
                RowRead { span: r.span, number, label: r.label }
            })
            .collect();
        (rows, masks, error)
    }
}

impl DisplayRead {
    /// The display's equations (see the module's rule).
    fn equations(&self, text: &str) -> Vec<Equation> {
        let mut masked = text[self.body.start..self.body.end].to_string().into_bytes();
        for m in &self.masks {
            for b in &mut masked[m.start - self.body.start..m.end - self.body.start] {
                *b = b' ';
            }
        }
        let masked = String::from_utf8(masked).expect("masks cover whole tokens, so spaces keep UTF-8 whole");
        let last = self.rows.len() - 1;
        let tokens = match self.error.clone().map_or_else(|| lex(&masked, self.body.start), Err) {
            Err(e) => {
                let id_row = self.rows.iter().position(|r| r.number.is_some());
                return vec![self.equation(text, (0, last), Vec::new(), Some(e), id_row, true)];
            }
            Ok(t) => t,
        };
        let in_row = |r: &RowRead, s: Span| r.span.start <= s.start && s.start < r.span.end;
        let row_tokens: Vec<Vec<&crate::read::math::lex::Token>> =
            self.rows.iter().map(|r| tokens.iter().filter(|t| in_row(r, t.span)).collect()).collect();
        // Chains: (first row, last row); a row that opens with `=`, `+` or `−` continues one.
        let mut chains: Vec<(usize, usize)> = Vec::new();
        for (k, toks) in row_tokens.iter().enumerate() {
            let first = toks.iter().find(|t| {
                !matches!(&t.tok, LTok::Amp) && !matches!(&t.tok, LTok::Cmd(c) if c == "quad" || c == "qquad")
            });
            let continues = matches!(first.map(|t| &t.tok), None | Some(LTok::Eq | LTok::Plus | LTok::Minus));
            match chains.last_mut() {
                Some(c) if continues => c.1 = k,
                _ => chains.push((k, k)),
            }
        }
        // A row numbers an equation when LaTeX numbers it and it holds mathematics.
        let id_row =
            |(a, b): (usize, usize)| (a..=b).find(|&k| self.rows[k].number.is_some() && !row_tokens[k].is_empty());
        let mut groups: Vec<(usize, usize)> = Vec::new();
        if self.rows_kind == Rows::One || chains.iter().all(|c| id_row(*c).is_none()) {
            groups.push((0, last));
        } else {
            let mut pending: Option<usize> = None;
            for &(a, b) in &chains {
                let from = pending.take().unwrap_or(a);
                if id_row((a, b)).is_some() {
                    groups.push((from, b));
                } else {
                    pending = Some(from);
                }
            }
            if pending.is_some() {
                groups.last_mut().expect("a numbered chain").1 = last;
            }
        }
        let whole = groups.len() == 1;
        groups
            .into_iter()
            .map(|g| {
                let span = Span { start: self.rows[g.0].span.start, end: self.rows[g.1].span.end };
                let toks: Vec<crate::read::math::lex::Token> =
                    tokens.iter().filter(|t| span.start <= t.span.start && t.span.start < span.end).cloned().collect();
                // A display with no mathematics keeps the number LaTeX prints beside it.
                let numbered_row = || self.rows.iter().position(|r| r.number.is_some());
                let id = if toks.is_empty() { id_row(g).or_else(numbered_row) } else { id_row(g) };
                self.equation(text, g, toks, None, id, whole)
            })
            .collect()
    }

    /// The equation of rows a..=b (`whole`: the display's only one, its text the body's).
    fn equation(
        &self,
        text: &str,
        (a, b): (usize, usize),
        toks: Vec<crate::read::math::lex::Token>,
        error: Option<ReadError>,
        id_row: Option<usize>,
        whole: bool,
    ) -> Equation {
        let span = if whole { self.body } else { Span { start: self.rows[a].span.start, end: self.rows[b].span.end } };
        let latex =
            if whole { text[span.start..span.end].to_string() } else { text[span.start..span.end].trim().to_string() };
        let rows = &self.rows[a..=b];
        let id = id_row.and_then(|k| self.rows[k].number.clone());
        let label =
            id_row.and_then(|k| self.rows[k].label.clone()).or_else(|| rows.iter().find_map(|r| r.label.clone()));
        // The other numbers and labels its rows carry also name it (for the gate, --only).
        let mut aliases: Vec<String> = Vec::new();
        for r in rows {
            for x in r.number.iter().chain(r.label.iter()) {
                if Some(x) != id.as_ref() && Some(x) != label.as_ref() && !aliases.contains(x) {
                    aliases.push(x.clone());
                }
            }
        }
        let mut e = Equation {
            numbered: id.is_some(),
            id: id.unwrap_or_else(|| format!("display-{}", self.position)),
            latex,
            span,
            section: self.section.clone(),
            premise: self.premise.clone(),
            claims: Vec::new(),
            error,
            tokens: Vec::new(),
            label,
            line_numbers: BTreeMap::new(),
            aliases,
        };
        if e.error.is_some() {
            return e;
        }
        match split_claims(toks) {
            Ok((tokens, claims)) => {
                if self.rows_kind == Rows::Each {
                    for s in claims.iter().flat_map(|c| c.steps.iter()) {
                        let at = s.side.span.start;
                        let row = rows.iter().find(|r| r.span.start <= at && at < r.span.end);
                        if let Some(n) = row.and_then(|r| r.number.clone()) {
                            e.line_numbers.insert(s.line, n);
                        }
                    }
                }
                e.tokens = tokens;
                e.claims = claims;
            }
            Err(err) => e.error = Some(err),
        }
        e
    }
}
