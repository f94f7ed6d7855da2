//! `derivcheck watch [FILE ...]`: verify again on every save, printing the summary and what
//! changed since the last run. The documents are read afresh each time; an equation whose
//! reading is unchanged keeps its report (`check::verify::Memo`), so an edit to one equation
//! re-decides that one. File events come from the operating system (the `notify` crate).

use super::{Failure, WatchArgs};
use crate::check::findings::{Report, Verdict};
use crate::check::program::Program;
use crate::check::samples::Samples;
use crate::check::verify::{Memo, POINTS_PER_SCENE, fresh_samples, verify_programs_memo};
use notify::{EventKind, RecursiveMode, Watcher};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How long events are gathered after the first before a run: an editor's save is often a
/// write, a rename and a metadata change.
const SETTLE: Duration = Duration::from_millis(150);

/// One equation's outcome as the summary shows it.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub id: String,
    pub verdict: Verdict,
    pub enters: Option<usize>,
    /// The worst residual as the summary prints it.
    pub residual: Option<String>,
}

pub fn outcomes(report: &Report) -> Vec<Outcome> {
    report
        .equations
        .iter()
        .map(|e| Outcome {
            id: e.id.clone(),
            verdict: e.verdict,
            enters: e.enters,
            residual: e.max_rel_residual.map(crate::check::findings::sci),
        })
        .collect()
}

/// What changed between two runs, one line each: a verdict that flipped, a failing line that
/// moved, a worst residual that changed, an equation new or gone.
pub fn changes(before: &[Outcome], now: &[Outcome]) -> Vec<String> {
    let line = |o: &Outcome| o.enters.map(|k| format!(" (the error enters at line {k})")).unwrap_or_default();
    let mut out = Vec::new();
    for o in now {
        match before.iter().find(|b| b.id == o.id) {
            None => out.push(format!("new: {} {}{}", o.id, o.verdict.word(), line(o))),
            Some(b) if b.verdict != o.verdict => {
                out.push(format!("{}: {} → {}{}", o.id, b.verdict.word(), o.verdict.word(), line(o)))
            }
            Some(b) if b.enters != o.enters => {
                out.push(format!("{}: {} now at another line{}", o.id, o.verdict.word(), line(o)))
            }
            Some(b) if b.residual != o.residual => out.push(format!(
                "{}: {}, its worst residual {} → {}",
                o.id,
                o.verdict.word(),
                b.residual.as_deref().unwrap_or("-"),
                o.residual.as_deref().unwrap_or("-")
            )),
            Some(_) => {}
        }
    }
    for b in before.iter().filter(|b| !now.iter().any(|o| o.id == b.id)) {
        out.push(format!("gone: {}", b.id));
    }
    out
}

/// The files a run read: each document's files (a LaTeX paper's `\input`s among them) and the
/// notation's overlay.
fn read_files(ps: &[Program], given: &[PathBuf], notation: Option<&Path>) -> BTreeSet<PathBuf> {
    let mut files: BTreeSet<PathBuf> = given.iter().cloned().collect();
    files.extend(notation.map(Path::to_path_buf));
    for p in ps {
        files.extend(p.doc.map.files.iter().filter_map(|f| f.path.clone()));
        if p.doc.map.files.is_empty() {
            files.insert(PathBuf::from(&p.doc.file));
        }
        files.extend(p.notation.layers.iter().skip(1).map(PathBuf::from));
    }
    files.into_iter().map(|f| f.canonicalize().unwrap_or(f)).collect()
}

pub fn run(args: &WatchArgs, manifest: Option<&Path>) -> Result<(), Failure> {
    if args.scenes == 0 {
        return Err(Failure { message: "--scenes must be at least 1".into(), code: 2 });
    }
    let m = if args.files.is_empty() || args.notation.is_none() { super::manifest(manifest)? } else { None };
    // The first read must succeed (a missing file is bad input); later ones may fail mid-edit.
    let first = Program::load(&args.files, args.notation.as_deref(), m.as_ref())?;
    let (tx, rx) = mpsc::channel();
    let mut watcher = notify::recommended_watcher(move |ev| {
        let _ = tx.send(ev);
    })
    .map_err(|e| Failure { message: format!("watch: cannot watch files: {e}"), code: 2 })?;
    let mut watched_dirs = BTreeSet::new();
    let mut files = read_files(&first, &args.files, args.notation.as_deref());
    let samples = Samples::random(args.seed, args.scenes, POINTS_PER_SCENE);
    let fresh = fresh_samples(args.seed, args.scenes);
    // Named files are reported each on its own, as `verify` does; the manifest's as one.
    let one_report = args.files.is_empty();
    let mut memos: Vec<Memo> = Vec::new();
    let mut last: Vec<Option<Vec<Outcome>>> = Vec::new();
    let mut programs = Some(first);
    let mut notation = notation_text(&files, &args.files);
    for run in 1.. {
        // Editors save by replacing the file: its folder is watched, and events filtered by name.
        for dir in files.iter().filter_map(|f| f.parent().map(Path::to_path_buf)) {
            if watched_dirs.insert(dir.clone()) {
                watcher
                    .watch(&dir, RecursiveMode::NonRecursive)
                    .map_err(|e| Failure { message: format!("watch: cannot watch {}: {e}", dir.display()), code: 2 })?;
            }
        }
        let started = Instant::now();
        let loaded = match programs.take() {
            Some(ps) => Ok(ps),
            None => Program::load(&args.files, args.notation.as_deref(), m.as_ref()).map_err(|e| e.to_string()),
        };
        match loaded {
            Ok(ps) => {
                files = read_files(&ps, &args.files, args.notation.as_deref());
                let groups: Vec<&[Program]> =
                    if one_report { vec![&ps[..]] } else { ps.iter().map(std::slice::from_ref).collect() };
                memos.resize_with(groups.len(), Memo::default);
                last.resize(groups.len(), None);
                for (k, group) in groups.into_iter().enumerate() {
                    let memo = &mut memos[k];
                    let report = verify_programs_memo(group, &samples, &fresh, memo);
                    let now = outcomes(&report);
                    println!(
                        "derivcheck watch: run {run}, {}: {} re-checked, {} kept ({:.2} s)",
                        report.document,
                        memo.decided,
                        memo.kept,
                        started.elapsed().as_secs_f64()
                    );
                    if let Some(before) = &last[k] {
                        let changed = changes(before, &now);
                        if changed.is_empty() {
                            println!("nothing changed");
                        } else {
                            println!("changed since the last run:");
                            for c in changed {
                                println!("  {c}");
                            }
                        }
                    }
                    print!("{}", crate::report::text::summary_table(&report));
                    last[k] = Some(now);
                }
            }
            // A save mid-edit may not read: say so and wait for the next.
            Err(e) => println!("derivcheck watch: run {run}: {e} (waiting for the next save)"),
        }
        use std::io::Write;
        let _ = std::io::stdout().flush();
        if args.runs.is_some_and(|n| run >= n) {
            break;
        }
        wait_for_change(&rx, &files)?;
        // The notation is read afresh with the documents; a change to it keeps no report.
        let text = notation_text(&files, &args.files);
        if text != notation {
            memos.iter_mut().for_each(Memo::clear);
            notation = text;
        }
    }
    Ok(())
}

/// The text of every file read that is not a document named on the command line: the
/// notation's overlay (and a paper's `\input`s, which are read afresh anyway).
fn notation_text(files: &BTreeSet<PathBuf>, given: &[PathBuf]) -> String {
    let given: BTreeSet<PathBuf> = given.iter().map(|f| f.canonicalize().unwrap_or_else(|_| f.clone())).collect();
    files
        .iter()
        .filter(|f| !given.contains(*f) && f.extension().is_some_and(|e| e == "toml"))
        .map(|f| std::fs::read_to_string(f).unwrap_or_default())
        .collect()
}

/// Blocks until an event touches one of `files`, then lets the save settle.
fn wait_for_change(
    rx: &mpsc::Receiver<notify::Result<notify::Event>>,
    files: &BTreeSet<PathBuf>,
) -> Result<(), Failure> {
    let touches = |ev: &notify::Event| {
        matches!(ev.kind, EventKind::Create(_) | EventKind::Modify(_) | EventKind::Remove(_))
            && ev
                .paths
                .iter()
                .any(|p| files.contains(&p.canonicalize().unwrap_or_else(|_| p.clone())) || files.contains(p))
    };
    loop {
        match rx.recv() {
            Ok(Ok(ev)) if touches(&ev) => break,
            Ok(_) => continue,
            Err(_) => return Err(Failure { message: "watch: the file watcher stopped".into(), code: 2 }),
        }
    }
    while rx.recv_timeout(SETTLE).is_ok() {}
    Ok(())
}
