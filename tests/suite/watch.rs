//! `derivcheck watch` and the memo under it: an equation whose reading is unchanged keeps its
//! report, every other is decided afresh, and the report after an edit is the report a full
//! `verify` of the edited document gives.

use derivcheck::check::findings::Report;
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{Memo, fresh_samples, verify_programs, verify_programs_memo};
use derivcheck::read::{Notation, document};

const DOC: &str = concat!(
    "<!-- derivcheck: premise = bulk -->\n\n",
    "$$\\mathcal{F} \\equiv \\epsilon - T s \\tag{1}$$\n\n",
    "$$\\nabla \\mathcal{F} = -s \\nabla T \\tag{2}$$\n\n",
    "$$\\frac{\\partial s}{\\partial \\tau} = \\frac{\\partial}{\\partial \\tau} \\left( \\frac{s^*}{\\tau \\gamma} \\right) \\tag{3}$$\n\n",
    "$$\\nabla s = \\nabla \\left( \\frac{s^*}{\\tau \\gamma} \\right) \\tag{4}$$\n\n",
    "$$\\gamma^2 (1 - \\tilde{v}^2) = 1 \\tag{5}$$\n",
);

fn programs(text: &str) -> Vec<Program> {
    let nt = Notation::base();
    vec![Program::new(document::read(text, "w.md", false, &nt).unwrap(), nt)]
}

/// Everything a report says of each equation, as text (residuals to the bit).
fn said(r: &Report) -> Vec<String> {
    r.equations
        .iter()
        .map(|e| {
            let lines: Vec<String> =
                e.lines.iter().map(|l| format!("{:?}", (l.at, l.max_rel_residual, &l.latex))).collect();
            let fixes: Vec<&str> = e.corrections.iter().map(|c| c.latex.as_str()).collect();
            format!(
                "{} {:?} {:?} {:?} {:?} {lines:?} {fixes:?} {:?}",
                e.id, e.verdict, e.at, e.max_rel_residual, e.enters, e.reason
            )
        })
        .collect()
}

#[test]
fn an_edit_re_decides_what_it_touches_and_the_report_is_a_full_runs() {
    let (samples, fresh) = (Samples::random(3, 8, 2), fresh_samples(3, 8));
    let mut memo = Memo::default();
    let first = verify_programs_memo(&programs(DOC), &samples, &fresh, &mut memo);
    assert_eq!((memo.decided, memo.kept), (5, 0));
    assert_eq!(said(&first), said(&verify_programs(&programs(DOC), &samples, &fresh)));
    // Nothing changed: every report kept.
    verify_programs_memo(&programs(DOC), &samples, &fresh, &mut memo);
    assert_eq!((memo.decided, memo.kept), (0, 5));
    // One equation edited in place (a sign slip in 2): only it is decided, and the report is
    // what a full run of the edited text says.
    let edited = DOC.replace("= -s \\nabla T", "= s \\nabla T");
    let after = verify_programs_memo(&programs(&edited), &samples, &fresh, &mut memo);
    assert_eq!((memo.decided, memo.kept), (1, 4));
    assert_eq!(said(&after), said(&verify_programs(&programs(&edited), &samples, &fresh)));
    assert_eq!(after.equation("2").unwrap().verdict.word(), "fails");
    // A definition edited: the equations that read through it are decided again (1 and 2
    // here: every equation, as the memo knows the document's definitions as a whole).
    let redefined = edited.replace("\\epsilon - T s", "\\epsilon + T s");
    let again = verify_programs_memo(&programs(&redefined), &samples, &fresh, &mut memo);
    assert_eq!(memo.decided, 5);
    assert_eq!(said(&again), said(&verify_programs(&programs(&redefined), &samples, &fresh)));
    // A line inserted above moves every equation below: each is decided again, at its new line.
    let moved = redefined.replacen("\n\n", "\n\nA sentence.\n\n", 1);
    let there = verify_programs_memo(&programs(&moved), &samples, &fresh, &mut memo);
    assert_eq!(memo.decided, 5);
    assert_eq!(said(&there), said(&verify_programs(&programs(&moved), &samples, &fresh)));
    assert_ne!(there.equation("5").unwrap().at, again.equation("5").unwrap().at);
}

/// Runs `derivcheck watch FILES --runs 2`, waits for the first report to contain `ready`,
/// saves `edit` into `file`, and returns what the second run printed. A guard, not a timing:
/// a watcher that never sees the save must not hang the suite.
fn watch_one_save(files: &[&std::path::Path], ready: &[&str], file: &std::path::Path, edit: &str) -> String {
    use std::io::{BufRead, BufReader};
    let mut args = vec!["watch".to_string()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend(["--runs", "2", "--scenes", "8"].map(String::from));
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(&args)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut text = String::new();
    // The first report is printed once the files are watched: then the save.
    while !ready.iter().all(|r| text.contains(r)) {
        let mut line = String::new();
        assert!(out.read_line(&mut line).unwrap() > 0, "watch ended before its first report: {text}");
        text += &line;
    }
    std::fs::write(file, edit).unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut rest = String::new();
        let _ = std::io::Read::read_to_string(&mut out, &mut rest);
        let _ = tx.send(rest);
    });
    let rest = match rx.recv_timeout(std::time::Duration::from_secs(300)) {
        Ok(rest) => rest,
        Err(_) => {
            let _ = child.kill();
            panic!("no report after the save: {text}");
        }
    };
    assert!(child.wait().unwrap().success());
    rest
}

/// The command: the first report, then one per save with what changed; `--runs` ends it.
#[test]
fn watch_reports_again_on_save_with_what_changed() {
    let dir = std::env::temp_dir().join(format!("derivcheck-watch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("w.md");
    std::fs::write(&file, DOC).unwrap();
    let rest = watch_one_save(&[&file], &["run 1"], &file, &DOC.replace("= -s \\nabla T", "= s \\nabla T"));
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(rest.contains("run 2, ") && rest.contains("1 re-checked, 4 kept"), "{rest}");
    assert!(rest.contains("changed since the last run:\n  2: holds → fails (the error enters at line 1)"), "{rest}");
    assert!(rest.lines().any(|l| l.starts_with("2 ") && l.contains("fails")), "{rest}");
}

/// Files named together are reported each on its own (as `verify` reports them), and a
/// residual that changes with the same verdict is said.
#[test]
fn watch_reports_each_file_and_a_changed_residual() {
    let dir = std::env::temp_dir().join(format!("derivcheck-watch-two-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.md"), dir.join("b.md"));
    std::fs::write(&a, DOC).unwrap();
    std::fs::write(&b, DOC.replace("= -s \\nabla T", "= s \\nabla T")).unwrap();
    // Only b changes: 2 still fails, by another amount.
    let rest = watch_one_save(&[&a, &b], &["run 1, ", "b.md: "], &b, &DOC.replace("= -s \\nabla T", "= 2 s \\nabla T"));
    std::fs::remove_dir_all(&dir).unwrap();
    let a_part = &rest[rest.find("a.md: ").unwrap()..rest.find("b.md: ").unwrap()];
    assert!(a_part.contains("0 re-checked, 5 kept") && a_part.contains("nothing changed"), "{rest}");
    let b_part = &rest[rest.find("b.md: ").unwrap()..];
    assert!(b_part.contains("1 re-checked, 4 kept"), "{rest}");
    assert!(b_part.contains("  2: fails, its worst residual "), "{rest}");
}
