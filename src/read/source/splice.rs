//! Carrying a replacement in a document's text (read through macros, or from several
//! files) back to the author's source through the origin map, and writing it so that it
//! reads as it was meant (no letter joining a command).

use super::origin::{How, SourceMap};
use crate::read::Span;
use std::collections::BTreeMap;

/// The smallest replacement turning the printed line at `span` into `corrected`: the
/// common prefix and suffix kept.
pub fn smallest(text: &str, span: Span, printed: &str, corrected: &str) -> Option<(Span, String)> {
    let raw = &text[span.start..span.end];
    let lead = raw.len() - raw.trim_start().len();
    if raw.trim() != printed {
        return None;
    }
    let pre: usize =
        printed.chars().zip(corrected.chars()).take_while(|(a, b)| a == b).map(|(a, _)| a.len_utf8()).sum();
    let suf: usize = printed[pre..]
        .chars()
        .rev()
        .zip(corrected[pre..].chars().rev())
        .take_while(|(a, b)| a == b)
        .map(|(a, _)| a.len_utf8())
        .sum();
    let start = span.start + lead + pre;
    let end = span.start + lead + printed.len() - suf;
    Some((Span { start, end }, corrected[pre..corrected.len() - suf].to_string()))
}

/// Where a byte of the text is, for editing: written by the author (maybe as an argument),
/// or produced by the body of a call (the outermost).
enum At {
    Author { file: usize, offset: usize, synthetic: bool },
    Body(usize),
}

/// An argument the body places other than once cannot be edited in one place.
fn arguments_once(map: &SourceMap, ctx: usize) -> Result<(), String> {
    for c in map.chain(ctx) {
        if let How::Argument { call, k } = map.contexts[c].how {
            let uses = map.calls[call].uses.get(k - 1).copied().unwrap_or(0);
            if uses != 1 {
                return Err(format!(
                    "it lies in argument {k} of `{}`, which the macro's body places {uses} times",
                    map.calls[call].name
                ));
            }
        }
    }
    Ok(())
}

fn at(map: &SourceMap, b: usize) -> Result<At, String> {
    let r = map.run(b).ok_or_else(|| "it lies outside the document".to_string())?;
    match map.outer_body(r.ctx) {
        None => {
            arguments_once(map, r.ctx)?;
            let offset = if r.synthetic { r.from } else { r.from + (b - r.at.start) };
            Ok(At::Author { file: r.file, offset, synthetic: r.synthetic })
        }
        Some(call) => {
            arguments_once(map, map.calls[call].ctx)?;
            Ok(At::Body(call))
        }
    }
}

fn inside(map: &SourceMap, call: usize) -> String {
    let c = &map.calls[call];
    format!(
        "it lands inside the body of macro `{}` (called at {})",
        c.name,
        map.describe_loc(c.at.file, c.at.span.start)
    )
}

/// The source span that the text's range x..y was written as.
pub fn to_source(map: &SourceMap, x: usize, y: usize) -> Result<(usize, Span), String> {
    let mut expansions: BTreeMap<usize, Span> = BTreeMap::new();
    let mut expansion =
        |call: usize| *expansions.entry(call).or_insert_with(|| map.expansion(call).unwrap_or_default());
    if x == y {
        // An insertion: at the byte after it, or after the byte before it.
        let after = at(map, x);
        if let Ok(At::Author { file, offset, .. }) = after {
            return Ok((file, Span { start: offset, end: offset }));
        }
        if let Ok(At::Body(t)) = after {
            if expansion(t).start == x {
                let c = map.calls[t].at;
                return Ok((c.file, Span { start: c.span.start, end: c.span.start }));
            }
        }
        if x > 0 {
            match at(map, x - 1)? {
                At::Author { file, offset, synthetic } => {
                    let o = offset + usize::from(!synthetic);
                    return Ok((file, Span { start: o, end: o }));
                }
                At::Body(t) if expansion(t).end == x => {
                    let c = map.calls[t].at;
                    return Ok((c.file, Span { start: c.span.end, end: c.span.end }));
                }
                At::Body(t) => return Err(inside(map, t)),
            }
        }
        return after.and(Err("it lies outside the document".into()));
    }
    let mut start = None;
    let mut end = None;
    for b in x..y {
        match at(map, b)? {
            At::Author { file, offset, synthetic } => {
                start.get_or_insert((file, offset));
                end = Some((file, offset + usize::from(!synthetic)));
            }
            At::Body(t) => {
                let e = expansion(t);
                if e.start < x || e.end > y {
                    return Err(inside(map, t));
                }
                let c = map.calls[t].at;
                start.get_or_insert((c.file, c.span.start));
                end = Some((c.file, c.span.end));
            }
        }
    }
    let ((f, s), (g, e)) = (start.expect("x < y"), end.expect("x < y"));
    if f != g || s > e {
        return Err("it spans two files, or text out of order".into());
    }
    Ok((f, Span { start: s, end: e }))
}

/// Whether a control word ends at `pos` of `text` (a letter written there would join it).
fn word_before(text: &str, pos: usize) -> bool {
    let head = &text[..pos];
    let letters = head.len() - head.trim_end_matches(|c: char| c.is_ascii_alphabetic()).len();
    letters > 0 && head[..pos - letters].ends_with('\\')
}

/// `with` as it must be written at `span` of `text`: a space where a letter would join a
/// command before it, or a command would swallow a letter after it.
pub fn spaced(text: &str, span: Span, with: &str) -> String {
    let mut w = with.to_string();
    let next = with.chars().next().or_else(|| text[span.end..].chars().next());
    if next.is_some_and(|c| c.is_ascii_alphabetic()) && word_before(text, span.start) {
        w.insert(0, ' ');
    }
    let ends_word = word_before(&w, w.len()) || (w.is_empty() && word_before(text, span.start));
    if ends_word && text[span.end..].starts_with(|c: char| c.is_ascii_alphabetic()) {
        w.push(' ');
    }
    w
}
