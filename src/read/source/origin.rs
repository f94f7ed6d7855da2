//! Where each byte of a document's text comes from. A LaTeX document's text is its files
//! joined where `\input` names them, with every display's macros expanded (outside the
//! displays the text is the source as written). Each run of that text keeps the file and
//! the source bytes it was copied from, and how it got there: as written, from the body of
//! a macro called at some place, or as argument k of a call. Errors, `derivcheck read` and
//! `derivcheck fix` report and edit the author's files through it, never the expanded text.
//! A Markdown document is one file copied as written: one run, and the same lines and
//! columns as before the map existed.

use crate::read::{ReadError, Span, line_col};

#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The file as named to the user (the path given, or as `\input` resolved it).
    pub name: String,
    pub path: Option<std::path::PathBuf>,
    pub text: String,
}

/// A span of one of the files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Loc {
    pub file: usize,
    pub span: Span,
}

/// How a run of the text got there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum How {
    /// As the author wrote it.
    Verbatim,
    /// From the body of the macro of call `call`.
    Body { call: usize },
    /// Argument `k` (1-based) of call `call`, as the call wrote it.
    Argument { call: usize, k: usize },
}

/// A context is a `How` inside the context its text came from (a body inside an argument of
/// an outer call, …): the chain of parents ends at context 0, `Verbatim`.
#[derive(Clone, Copy, Debug)]
pub struct Context {
    pub how: How,
    pub parent: usize,
    /// Bodies on the way to the author's text: the expander's depth limit counts these.
    pub depth: usize,
}

/// One expansion of a macro.
#[derive(Clone, Debug)]
pub struct Call {
    /// `\name`.
    pub name: String,
    /// The call as written, from the name to the end of its last argument. Where the call
    /// itself comes from a macro body, the span of that body's copy of it.
    pub at: Loc,
    /// The context the call's name came from.
    pub ctx: usize,
    /// Where the macro's definition starts.
    pub defined: Loc,
    /// How many times the body places each argument (argument k at k − 1).
    pub uses: Vec<usize>,
}

/// A stretch of the text copied from consecutive bytes of one file (`synthetic`: a space the
/// expander put between a command and a letter, mapped to the position it stands at).
#[derive(Clone, Copy, Debug)]
pub struct Run {
    pub at: Span,
    pub file: usize,
    pub from: usize,
    pub ctx: usize,
    pub synthetic: bool,
}

/// `\input{…}`: the parent file, the span of the name between the braces, the file read.
#[derive(Clone, Debug)]
pub struct Include {
    pub parent: usize,
    pub arg: Span,
    pub child: usize,
}

#[derive(Clone, Debug)]
pub struct SourceMap {
    pub files: Vec<SourceFile>,
    /// In order of `at`, covering the text without gaps.
    pub runs: Vec<Run>,
    pub contexts: Vec<Context>,
    pub calls: Vec<Call>,
    pub includes: Vec<Include>,
}

/// Where a byte of the text is, in the author's terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    pub file: usize,
    pub offset: usize,
    /// The outermost macro call whose body produced the byte (None: the author wrote it, maybe
    /// as an argument): `offset` is then the call's position.
    pub in_body: Option<usize>,
}

impl SourceMap {
    /// One file copied as written.
    pub fn verbatim(name: &str, text: &str) -> SourceMap {
        let mut m = SourceMap::new();
        m.files.push(SourceFile { name: name.to_string(), path: None, text: text.to_string() });
        if !text.is_empty() {
            m.runs.push(Run { at: Span { start: 0, end: text.len() }, file: 0, from: 0, ctx: 0, synthetic: false });
        }
        m
    }

    pub fn new() -> SourceMap {
        SourceMap {
            files: Vec::new(),
            runs: Vec::new(),
            contexts: vec![Context { how: How::Verbatim, parent: 0, depth: 0 }],
            calls: Vec::new(),
            includes: Vec::new(),
        }
    }

    /// Appends `len` bytes of text copied from `file` at `from` in context `ctx`, joining
    /// the run before when it continues it.
    pub fn push(&mut self, at: usize, len: usize, file: usize, from: usize, ctx: usize, synthetic: bool) {
        if len == 0 {
            return;
        }
        if let Some(last) = self.runs.last_mut() {
            let continues = last.at.end == at
                && last.file == file
                && last.ctx == ctx
                && !last.synthetic
                && !synthetic
                && last.from + last.at.end - last.at.start == from;
            if continues {
                last.at.end += len;
                return;
            }
        }
        self.runs.push(Run { at: Span { start: at, end: at + len }, file, from, ctx, synthetic });
    }

    /// A new context for text that comes by `how` from text in context `parent`.
    pub fn context(&mut self, how: How, parent: usize) -> usize {
        let depth = self.contexts[parent].depth + usize::from(matches!(how, How::Body { .. }));
        self.contexts.push(Context { how, parent, depth });
        self.contexts.len() - 1
    }

    /// The run holding byte `offset` (the last run for the end of the text).
    pub fn run(&self, offset: usize) -> Option<&Run> {
        let k = self.runs.partition_point(|r| r.at.start <= offset);
        (k > 0).then(|| &self.runs[k - 1])
    }

    /// The file and source offset a byte was copied from (no climbing out of macro bodies).
    pub fn copied_from(&self, offset: usize) -> Option<(usize, usize, usize)> {
        let r = self.run(offset)?;
        let off = if r.synthetic { r.from } else { r.from + (offset - r.at.start) };
        Some((r.file, off.min(self.files[r.file].text.len()), r.ctx))
    }

    /// The contexts from `ctx` out to the author's text (context 0 excluded).
    pub fn chain(&self, mut ctx: usize) -> Vec<usize> {
        let mut out = Vec::new();
        while ctx != 0 {
            out.push(ctx);
            ctx = self.contexts[ctx].parent;
        }
        out
    }

    /// The outermost call whose body a context lies in.
    pub fn outer_body(&self, ctx: usize) -> Option<usize> {
        self.chain(ctx).into_iter().rev().find_map(|c| match self.contexts[c].how {
            How::Body { call } => Some(call),
            _ => None,
        })
    }

    /// Where byte `offset` is in the author's terms: its own position when the author wrote
    /// it (argument text included), else the position of the outermost call that produced it
    /// (its start; its end when `end`).
    pub fn place(&self, offset: usize, end: bool) -> Option<Place> {
        let (file, off, ctx) = self.copied_from(offset)?;
        match self.outer_body(ctx) {
            None => Some(Place { file, offset: off, in_body: None }),
            Some(call) => {
                let at = self.calls[call].at;
                Some(Place {
                    file: at.file,
                    offset: if end { at.span.end } else { at.span.start },
                    in_body: Some(call),
                })
            }
        }
    }

    /// The author's file, line and column (1-based) of a byte of the text.
    pub fn line_col(&self, offset: usize) -> (usize, usize, usize) {
        match self.place(offset, false) {
            Some(p) => {
                let (l, c) = line_col(&self.files[p.file].text, p.offset);
                (p.file, l, c)
            }
            None => (0, 1, 1),
        }
    }

    /// "line L, column C" of a byte of the text in its file, the file named when the
    /// document has several.
    pub fn where_is(&self, offset: usize) -> String {
        let Some(p) = self.place(offset, false) else { return "line 1, column 1".into() };
        self.describe_loc(p.file, p.offset)
    }

    pub fn describe_loc(&self, file: usize, offset: usize) -> String {
        let (line, col) = line_col(&self.files[file].text, offset);
        if self.files.len() > 1 {
            format!("{}: line {line}, column {col}", self.files[file].name)
        } else {
            format!("line {line}, column {col}")
        }
    }

    /// The line (1-based) of a file offset, with the file named when there are several.
    pub fn describe_line(&self, file: usize, offset: usize) -> String {
        let (line, _) = line_col(&self.files[file].text, offset);
        if self.files.len() > 1 { format!("{} line {line}", self.files[file].name) } else { format!("line {line}") }
    }

    /// "line L, column C: message" at the author's position of the error, saying when it
    /// lies in a macro's body (whose call is the position given).
    pub fn located(&self, e: &ReadError) -> String {
        let mut s = format!("{}: {}", self.where_is(e.span.start), e.message);
        if let Some(call) = self.place(e.span.start, false).and_then(|p| p.in_body) {
            let c = &self.calls[call];
            s += &format!(
                " (inside the body of macro `{}`, defined at {})",
                c.name,
                self.describe_line(c.defined.file, c.defined.span.start)
            );
        }
        s
    }

    /// The author's text a span of the text stands for: the file and its span there. None
    /// where the two ends lie in different files or out of order.
    pub fn written(&self, span: Span) -> Option<(usize, Span)> {
        if span.end <= span.start {
            return None;
        }
        let a = self.place(span.start, false)?;
        let b = self.place(span.end - 1, true)?;
        let end = if b.in_body.is_some() { b.offset } else { b.offset + 1 };
        let end = end.min(self.files[b.file].text.len());
        (a.file == b.file && a.offset <= end).then_some((a.file, Span { start: a.offset, end }))
    }

    /// The range of the text a call's expansion fills (its body and its arguments).
    pub fn expansion(&self, call: usize) -> Option<Span> {
        let mut out: Option<Span> = None;
        for r in &self.runs {
            let ours = self.chain(r.ctx).into_iter().any(|c| match self.contexts[c].how {
                How::Body { call: k } | How::Argument { call: k, .. } => k == call,
                How::Verbatim => false,
            });
            if ours {
                out = Some(out.map_or(r.at, |s| s.join(r.at)));
            }
        }
        out
    }

    /// Whether the text was all copied as written from one file (a Markdown document, a
    /// LaTeX file without macros or `\input`).
    pub fn is_verbatim(&self) -> bool {
        self.files.len() == 1 && self.runs.iter().all(|r| r.ctx == 0 && !r.synthetic && r.from == r.at.start)
    }
}

impl Default for SourceMap {
    fn default() -> Self {
        SourceMap::new()
    }
}
