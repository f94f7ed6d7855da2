//! `derivcheck fix FILE`: writes the document with its corrections applied (see `crate::fix`),
//! prints the unified diff of the source, and verifies the written copy again on the same
//! samples, saying which equations now hold and which still fail. The input is never
//! overwritten without `--in-place`; the copy is `FILE.fixed.tex` (`.md`) beside it unless
//! `--out` names it, and an included file that changes is copied beside itself the same way
//! (`sec.tex` → `sec.fixed.tex`, the copy's `\input` pointing there).

use super::{Failure, FixArgs};
use crate::check::findings::Verdict;
use crate::check::samples::Samples;
use crate::check::verify::{POINTS_PER_SCENE, fresh_samples, verify_program};
use crate::fix::{self, SourceEdit, diff};
use std::path::{Path, PathBuf};

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

pub fn run(a: &FixArgs, manifest: Option<&Path>) -> Result<(), Failure> {
    let bad = |message: String| Failure { message, code: 2 };
    if a.in_place && a.out.is_some() {
        return Err(bad("--in-place and --out exclude each other".into()));
    }
    if a.scenes == 0 {
        return Err(bad("--scenes must be at least 1".into()));
    }
    let p = super::read::programs(std::slice::from_ref(&a.file), a.notation.as_deref(), manifest)?.remove(0);
    let file = a.file.display().to_string();
    let tex = a.file.extension().is_some_and(|e| e == "tex");
    let only: Option<Vec<String>> = if a.only.is_empty() {
        None
    } else {
        Some(
            a.only
                .iter()
                .map(|x| {
                    p.doc
                        .named(x.trim())
                        .map(|e| e.id.clone())
                        .ok_or_else(|| bad(format!("--only: `{x}` names no equation of {file}")))
                })
                .collect::<Result<_, _>>()?,
        )
    };
    let out = if a.in_place { a.file.clone() } else { a.out.clone().unwrap_or_else(|| fix::fixed_name(&a.file)) };
    if !a.in_place && same_file(&out, &a.file) {
        return Err(bad(format!("{}: the copy would overwrite the input (--in-place does that)", out.display())));
    }
    let samples = Samples::random(a.seed, a.scenes, POINTS_PER_SCENE);
    let fresh = fresh_samples(a.seed, a.scenes);
    let report = verify_program(&p, &samples, &fresh);
    let mut decisions = fix::plan(&p, &report, only.as_deref(), tex);
    let corrected = fix::settle(&p.doc, &mut decisions, &p.notation, tex);
    let map = &p.doc.map;
    // The files to write: the root always (byte-identical when nothing changes), a changed
    // file, and every file that includes one (its copy must read the corrected copy).
    let n = map.files.len();
    let mut write: Vec<bool> = (0..n).map(|f| f == 0 || corrected[f] != map.files[f].text).collect();
    loop {
        let more: Vec<usize> =
            map.includes.iter().filter(|i| write[i.child] && !write[i.parent]).map(|i| i.parent).collect();
        if more.is_empty() {
            break;
        }
        more.into_iter().for_each(|f| write[f] = true);
    }
    let name = |f: usize| -> PathBuf {
        let path = map.files[f].path.clone().unwrap_or_else(|| PathBuf::from(&map.files[f].name));
        if f == 0 {
            out.clone()
        } else if a.in_place {
            path
        } else {
            fix::fixed_name(&path)
        }
    };
    let mut edits: Vec<SourceEdit> = decisions.iter().flat_map(|d| d.edits.iter().cloned()).collect();
    if !a.in_place {
        for i in map.includes.iter().filter(|i| i.child != 0 && write[i.child]) {
            let arg = map.files[i.parent].text[i.arg.start..i.arg.end].trim().to_string();
            edits.push(SourceEdit { file: i.parent, span: i.arg, with: fix::fixed_input(&arg) });
        }
    }
    let texts = fix::apply(map, &edits).map_err(|why| bad(format!("{file}: {why}")))?;
    for f in (0..n).filter(|&f| write[f]) {
        let to = name(f);
        if a.in_place && texts[f] == map.files[f].text {
            continue;
        }
        std::fs::write(&to, &texts[f]).map_err(|e| bad(format!("{}: cannot write: {e}", to.display())))?;
        print!("{}", diff::unified(&map.files[f].text, &texts[f], &map.files[f].name, &to.display().to_string(), 3));
    }
    // The written copy, verified again on the same samples.
    let again = super::read::programs(std::slice::from_ref(&out), a.notation.as_deref(), manifest)?.remove(0);
    let after = verify_program(&again, &samples, &fresh);
    let fixed: usize = decisions.iter().filter(|d| d.left.is_none()).count();
    println!(
        "derivcheck fix: wrote {} ({fixed} equation(s) corrected), verified again on the same samples:",
        out.display()
    );
    for d in &decisions {
        let now = after.equation(&d.id).map_or("missing from the copy", |e| match e.verdict {
            Verdict::Holds => "holds now",
            Verdict::Fails => "still fails",
            Verdict::NotCheckable => "not checkable",
            Verdict::Definition => "a definition",
        });
        match &d.left {
            None => {
                let lines: Vec<String> = d.lines.iter().map(|l| l.to_string()).collect();
                println!("  {}: corrected (line {}); {now}", d.id, lines.join(", "));
                for alt in &d.alternatives {
                    println!("      the other reading's correction is in a comment: {alt}");
                }
            }
            Some(why) => println!("  {}: left as printed ({why}); {now}", d.id),
        }
    }
    Ok(())
}
