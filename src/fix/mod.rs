//! `derivcheck fix`: the document with each proposed correction applied to the author's
//! source. Only corrections that hold on fresh scenes are applied, the first such for each
//! failing line; an equation is corrected whole or not at all (one failing line without
//! such a correction leaves it as printed, and says why). A normal's corrections are
//! alternatives (each alone repairs it, Eq. 307's n_y and n_x flips): the one for the
//! reading the notation's component names take is applied (lower indices: covariant), the
//! others are written in a comment on the line after.
//!
//! A correction is the printed line with a splice; the smallest replacement of the text
//! (common prefix and suffix kept) is carried to the source through the origin map: where
//! the text was written as is, or as an argument the macro's body places once, at that
//! place; where it is a whole macro call's expansion, in place of the call; inside a
//! macro's body, not at all (the equation is left, naming the macro). The corrected source
//! is read again, and an equation whose re-read text is not the corrected text is left too.

pub mod diff;

use crate::check::findings::{Correction, Report, Verdict};
use crate::check::program::{ClaimKind, Program};
use crate::check::source::{is_reading, line_span};
use crate::read::document::{self, Document, DocumentError};
use crate::read::origin::SourceMap;
use crate::read::splice::{smallest, spaced, to_source};
use crate::read::{Notation, Span};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A replacement in one of the document's files.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceEdit {
    pub file: usize,
    pub span: Span,
    pub with: String,
}

/// What `fix` does with one failing equation.
#[derive(Clone, Debug)]
pub struct Decision {
    pub id: String,
    /// The lines corrected (empty when left as printed).
    pub lines: Vec<usize>,
    /// Why it is left as printed.
    pub left: Option<String>,
    /// Alternative corrections, written in a comment.
    pub alternatives: Vec<String>,
    pub edits: Vec<SourceEdit>,
    /// The replacements in the document's (expanded) text.
    expanded: Vec<(Span, String)>,
}

impl Decision {
    fn leave(&mut self, why: String) {
        self.left = Some(why);
        self.lines.clear();
        self.alternatives.clear();
        self.edits.clear();
        self.expanded.clear();
    }
}

/// Whether the notation names a normal's components with upper indices (`n^\tau`): the
/// contravariant reading is then the one its text takes; lower indices, covariant.
pub fn prefers_contravariant(components: &[String]) -> bool {
    components.first().is_some_and(|c| c.contains("n^"))
}

/// The decisions for every failing equation of the report (`only`: these ids alone).
pub fn plan(p: &Program, report: &Report, only: Option<&[String]>, tex: bool) -> Vec<Decision> {
    let mut out = Vec::new();
    for r in report.equations.iter().filter(|r| r.verdict == Verdict::Fails) {
        if only.is_some_and(|o| !o.contains(&r.id)) {
            continue;
        }
        let (Some(c), Some(e)) = (p.equations.iter().find(|c| c.id == r.id), p.doc.equation(&r.id)) else {
            continue;
        };
        let mut d = Decision {
            id: r.id.clone(),
            lines: Vec::new(),
            left: None,
            alternatives: Vec::new(),
            edits: Vec::new(),
            expanded: Vec::new(),
        };
        let usable = |x: &&Correction| x.holds_on_fresh_samples && !is_reading(x);
        let mut chosen: Vec<&Correction> = Vec::new();
        let mut others: Vec<&Correction> = Vec::new();
        if let ClaimKind::Normal { components } = &c.kind {
            let fresh: Vec<&Correction> = r.corrections.iter().filter(usable).collect();
            let word = if prefers_contravariant(components) { "(contravariant" } else { "(covariant" };
            match fresh
                .iter()
                .position(|x| x.edits.iter().any(|e| e.contains(word)))
                .or((!fresh.is_empty()).then_some(0))
            {
                Some(k) => {
                    chosen.push(fresh[k]);
                    others.extend(fresh.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, x)| *x));
                }
                None => d.leave("no correction of it holds on fresh scenes".into()),
            }
        } else {
            for l in r.lines.iter().filter(|l| l.checkable && !l.holds) {
                if l.side_claim {
                    d.leave(format!(
                        "line {} is a side claim (\\underbrace), which is reported, not corrected",
                        l.index
                    ));
                    break;
                }
                match r.corrections.iter().find(|x| x.line == l.index && usable(x)) {
                    Some(x) => chosen.push(x),
                    None => {
                        // Say which: no edit found at all, or one found that fresh scenes refuted.
                        let tried = r.corrections.iter().any(|x| x.line == l.index);
                        d.leave(if tried {
                            format!("no correction of line {} holds on fresh scenes", l.index)
                        } else {
                            format!("no single edit or pair of edits of line {} makes it hold", l.index)
                        });
                        break;
                    }
                }
            }
        }
        if d.left.is_none() && chosen.is_empty() {
            d.leave("no failing line to correct".into());
        }
        if d.left.is_some() {
            out.push(d);
            continue;
        }
        for x in &chosen {
            let found = line_span(c, x.line).and_then(|s| smallest(&p.doc.text, s, &x.printed, &x.latex));
            let Some((span, with)) = found else {
                d.leave(format!("line {}: the correction's text is not the printed line's", x.line));
                break;
            };
            match to_source(&p.doc.map, span.start, span.end) {
                Ok((file, src)) => {
                    let text = &p.doc.map.files[file].text;
                    d.edits.push(SourceEdit { file, span: src, with: spaced(text, src, &with) });
                    d.expanded.push((span, with));
                    d.lines.push(x.line);
                }
                Err(why) => {
                    d.leave(format!("the correction of line {}: {why}", x.line));
                    break;
                }
            }
        }
        if d.left.is_none() {
            for x in others {
                let lhs = c
                    .chains
                    .iter()
                    .find(|ch| ch.steps.iter().any(|s| s.0 == x.line))
                    .map(|ch| p.doc.source(ch.lhs_span).trim().to_string())
                    .unwrap_or_default();
                let what = format!(
                    "derivcheck fix, alternative correction of line {} ({}): {lhs} = {}",
                    x.line,
                    x.edits.join("; "),
                    x.latex
                );
                d.alternatives.push(what.clone());
                if let Some(edit) = comment(&p.doc, e.span, d.edits.first(), &what, tex) {
                    d.edits.push(edit);
                }
            }
        }
        out.push(d);
    }
    out
}

/// A comment line after the line of the first edit (LaTeX), or after the display (Markdown,
/// where a comment inside a display would be read as mathematics).
fn comment(doc: &Document, display: Span, first: Option<&SourceEdit>, what: &str, tex: bool) -> Option<SourceEdit> {
    let (file, from) = if tex {
        let f = first?;
        (f.file, f.span.end)
    } else {
        let p = doc.map.place(display.end.saturating_sub(1), true)?;
        (p.file, p.offset)
    };
    let text = &doc.map.files[file].text;
    let eol = text[from..].find('\n').map_or(text.len(), |k| from + k);
    let line = if tex {
        format!("\n% {}", what.replace('\n', " "))
    } else {
        format!("\n<!-- {} -->", what.replace("--", "- -").replace('\n', " "))
    };
    Some(SourceEdit { file, span: Span { start: eol, end: eol }, with: line })
}

/// The files' texts with the edits made (edits that overlap an earlier one are refused).
pub fn apply(map: &SourceMap, edits: &[SourceEdit]) -> Result<Vec<String>, String> {
    let mut texts: Vec<String> = map.files.iter().map(|f| f.text.clone()).collect();
    let mut sorted: Vec<&SourceEdit> = edits.iter().collect();
    sorted.sort_by(|a, b| (b.file, b.span.start, b.span.end).cmp(&(a.file, a.span.start, a.span.end)));
    for w in sorted.windows(2) {
        if w[0].file == w[1].file && w[1].span.end > w[0].span.start {
            return Err("two corrections overlap in the source".into());
        }
    }
    for e in sorted {
        texts[e.file].replace_range(e.span.start..e.span.end, &e.with);
    }
    Ok(texts)
}

/// The document read again from corrected texts of its files.
pub fn reread(doc: &Document, texts: &[String], nt: &Notation, tex: bool) -> Result<Document, DocumentError> {
    if !tex {
        return document::read(&texts[0], &doc.file, false, nt);
    }
    let by_path: BTreeMap<PathBuf, &String> = doc
        .map
        .files
        .iter()
        .zip(texts)
        .filter_map(|(f, t)| f.path.as_ref().map(|p| (crate::read::latex::normalize(p), t)))
        .collect();
    let serve = |p: &Path| match by_path.get(&crate::read::latex::normalize(p)) {
        Some(t) => Ok((*t).clone()),
        None => std::fs::read_to_string(p),
    };
    crate::read::latex::read_with(&texts[0], &doc.file, nt, &serve)
}

/// The decisions made good: each correction's source edit re-read, and an equation whose
/// re-read text is not its corrected text left as printed (then the rest tried again).
/// Returns the files' corrected texts.
pub fn settle(doc: &Document, decisions: &mut [Decision], nt: &Notation, tex: bool) -> Vec<String> {
    loop {
        let edits: Vec<SourceEdit> = decisions.iter().flat_map(|d| d.edits.iter().cloned()).collect();
        let texts = match apply(&doc.map, &edits) {
            Ok(t) => t,
            Err(why) => {
                // Leave the last equation that has edits, and try again.
                if let Some(d) = decisions.iter_mut().rev().find(|d| !d.edits.is_empty()) {
                    d.leave(why);
                    continue;
                }
                return doc.map.files.iter().map(|f| f.text.clone()).collect();
            }
        };
        if edits.is_empty() {
            return texts;
        }
        let again = match reread(doc, &texts, nt, tex) {
            Ok(d) => d,
            Err(e) => {
                for d in decisions.iter_mut().filter(|d| !d.edits.is_empty()) {
                    d.leave(format!("the corrected copy does not read: {e}"));
                }
                continue;
            }
        };
        let mut wrong = false;
        for d in decisions.iter_mut().filter(|d| !d.edits.is_empty()) {
            let Some(old) = doc.equation(&d.id) else { continue };
            let mut expected = doc.text[old.span.start..old.span.end].to_string();
            let mut reps = d.expanded.clone();
            reps.sort_by(|a, b| b.0.start.cmp(&a.0.start));
            for (s, with) in reps {
                expected.replace_range(s.start - old.span.start..s.end - old.span.start, &with);
            }
            if again.equation(&d.id).is_none_or(|e| e.latex.trim() != expected.trim()) {
                d.leave("its corrected source does not read back as the corrected line".into());
                wrong = true;
            }
        }
        if !wrong {
            return texts;
        }
    }
}

/// `paper.tex` → `paper.fixed.tex` (beside it).
pub fn fixed_name(path: &Path) -> PathBuf {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    match path.extension() {
        Some(ext) => path.with_file_name(format!("{stem}.fixed.{}", ext.to_string_lossy())),
        None => path.with_file_name(format!("{stem}.fixed")),
    }
}

/// `\input{sec}` → `\input{sec.fixed}`: the name a corrected copy of an included file is
/// read by.
pub fn fixed_input(arg: &str) -> String {
    match arg.strip_suffix(".tex") {
        Some(stem) => format!("{stem}.fixed.tex"),
        None => format!("{arg}.fixed"),
    }
}
