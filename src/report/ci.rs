//! The report in the forms CI systems display: GitHub Actions workflow commands (an
//! annotation at the document's own line of each failing row) and a JUnit XML report (a
//! test case per equation). With an errata list, a listed failure is expected and a listed
//! equation that no longer fails is stale, as the gate judges them.

use super::sci;
use crate::check::findings::{EquationReport, Report, Verdict};
use std::fmt::Write;

/// What the gate makes of one equation.
enum Judged {
    Holds,
    /// Fails, and the errata list names it.
    Expected,
    Unexpected,
    /// Listed, but no longer fails.
    Stale,
    NotCheckable,
    Definition,
}

fn judge(e: &EquationReport, errata: Option<&[String]>) -> Judged {
    let listed = errata.is_some_and(|l| e.numbered && l.iter().any(|x| *x == e.id));
    match (e.verdict, listed) {
        (Verdict::Fails, true) => Judged::Expected,
        (Verdict::Fails, false) => Judged::Unexpected,
        (_, true) => Judged::Stale,
        (Verdict::Holds, false) => Judged::Holds,
        (Verdict::NotCheckable, false) => Judged::NotCheckable,
        (Verdict::Definition, false) => Judged::Definition,
    }
}

/// Where an equation's finding is printed: the failing row's line and column, else the
/// display's.
fn place(e: &EquationReport) -> (usize, usize) {
    e.enters.and_then(|k| e.lines.iter().find(|l| l.index == k)).and_then(|l| l.at).unwrap_or(e.at)
}

/// One sentence: where the error enters, how large it is, the first correction.
pub fn summary(e: &EquationReport) -> String {
    let mut s = format!("Eq. {} {}", e.id, e.verdict.word());
    if let Some(k) = e.enters {
        s += &format!(" at line {k}");
    }
    if let Some(l) = e.enters.and_then(|k| e.lines.iter().find(|l| l.index == k)) {
        if l.max_rel_residual.is_nan() {
            s += ": its shapes do not fit (as printed)";
        } else {
            s += &format!(": residual {}", sci(l.max_rel_residual));
        }
        if let Some(x) = l.rel_error {
            s += &format!(", the printed side off by {}", percent(x));
        }
    }
    if let Some(c) = e.corrections.iter().find(|c| Some(c.line) == e.enters && c.preferred) {
        s += &format!("; proposed: {} ({})", c.latex, c.edits.join("; "));
    }
    if e.verdict == Verdict::NotCheckable {
        if let Some(r) = &e.reason {
            s += &format!(": {r}");
        }
    }
    s
}

/// A relative error in words a reader acts on: "3.2%", "2.0 times".
/// The printed side's error relative to the truth, in words: "3.20% of the truth", or
/// "12.5 times the truth" past ten.
pub fn percent(x: f64) -> String {
    if x < 10.0 { format!("{:.2}% of the truth", 100.0 * x) } else { format!("{x:.1} times the truth") }
}

/// GitHub Actions escapes a command's data and its properties.
fn data(s: &str) -> String {
    s.replace('%', "%25").replace('\r', "%0D").replace('\n', "%0A")
}

fn property(s: &str) -> String {
    data(s).replace(':', "%3A").replace(',', "%2C")
}

/// `::error file=…,line=…,col=…::…` for each unexpected verdict (every failure, without an
/// errata list), `::warning` for a stale erratum.
pub fn github(reports: &[Report], errata: Option<&[String]>) -> String {
    let mut s = String::new();
    for e in reports.iter().flat_map(|r| &r.equations) {
        let (line, col) = place(e);
        let (kind, message) = match judge(e, errata) {
            Judged::Unexpected => ("error", summary(e)),
            Judged::Stale => ("warning", format!("Eq. {} is listed as an erratum but {} now", e.id, e.verdict.word())),
            _ => continue,
        };
        let _ = writeln!(
            s,
            "::{kind} file={},line={line},col={col},title={}::{}",
            property(&e.file),
            property(&format!("derivcheck: Eq. {}", e.id)),
            data(&message)
        );
    }
    s
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A JUnit XML report: a suite per document, a test case per equation; a failure (with its
/// residual and the proposed correction) for each unexpected verdict, skipped for
/// not-checkable equations and definitions.
pub fn junit(reports: &[Report], errata: Option<&[String]>) -> String {
    let mut by_file: Vec<(String, Vec<&EquationReport>)> = Vec::new();
    for e in reports.iter().flat_map(|r| &r.equations) {
        match by_file.iter_mut().find(|(f, _)| *f == e.file) {
            Some((_, v)) => v.push(e),
            None => by_file.push((e.file.clone(), vec![e])),
        }
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"derivcheck\">\n");
    for (file, eqs) in &by_file {
        let failures = eqs.iter().filter(|e| matches!(judge(e, errata), Judged::Unexpected | Judged::Stale)).count();
        let skipped =
            eqs.iter().filter(|e| matches!(judge(e, errata), Judged::NotCheckable | Judged::Definition)).count();
        let _ = writeln!(
            s,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\">",
            xml(file),
            eqs.len()
        );
        for e in eqs {
            let (line, _) = place(e);
            let _ = write!(
                s,
                "    <testcase name=\"Eq. {}\" classname=\"{}\" file=\"{}\" line=\"{line}\"",
                xml(&e.id),
                xml(file),
                xml(file)
            );
            match judge(e, errata) {
                Judged::Holds => s.push_str("/>\n"),
                Judged::Expected => {
                    let _ = writeln!(
                        s,
                        ">\n      <system-out>{}</system-out>\n    </testcase>",
                        xml(&format!("a known erratum: {}", summary(e)))
                    );
                }
                Judged::Unexpected => {
                    let mut body = String::new();
                    for c in e.corrections.iter().filter(|c| Some(c.line) == e.enters) {
                        let _ =
                            writeln!(body, "printed:  {}\nproposed: {} ({})", c.printed, c.latex, c.edits.join("; "));
                    }
                    let _ = writeln!(
                        s,
                        ">\n      <failure message=\"{}\" type=\"{}\">{}</failure>\n    </testcase>",
                        xml(&summary(e)),
                        e.verdict.word(),
                        xml(&body)
                    );
                }
                Judged::Stale => {
                    let _ = writeln!(
                        s,
                        ">\n      <failure message=\"{}\" type=\"stale-erratum\"/>\n    </testcase>",
                        xml(&format!("listed as an erratum but {} now", e.verdict.word()))
                    );
                }
                Judged::NotCheckable => {
                    let _ = writeln!(s, ">\n      <skipped message=\"{}\"/>\n    </testcase>", xml(&summary(e)));
                }
                Judged::Definition => {
                    let _ = writeln!(s, ">\n      <skipped message=\"a definition (no claim)\"/>\n    </testcase>");
                }
            }
        }
        s.push_str("  </testsuite>\n");
    }
    s.push_str("</testsuites>\n");
    s
}
