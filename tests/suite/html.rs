//! The HTML report (issue 32 §4): MathML laid out from the reader's tokens, each correction's
//! edit marked, one self-contained page; and the page rendered by a real browser (headless
//! Chromium, where installed: .ci/run installs it and lists it in DERIVCHECK_CI_HAS, so it must run).

use derivcheck::report::mathml::{edit_marks, render};
use std::path::Path;
use std::process::Command;

#[test]
fn mathml_lays_out_what_was_printed() {
    let m = render("\\frac{\\partial T}{\\partial \\tau} = -\\frac{T}{3\\tau}", &[]);
    assert!(m.starts_with("<math display=\"block\">"), "{m}");
    assert_eq!(m.matches("<mfrac>").count(), 2, "{m}");
    assert!(
        m.contains("<mi mathvariant=\"normal\">∂</mi>") && m.contains("<mi>τ</mi>") && m.contains("<mo>−</mo>"),
        "{m}"
    );
    let m = render("\\Gamma^\\mu_{\\mu\\tau} \\tilde{v}_x \\sqrt{-g}", &[]);
    assert!(
        m.contains("<msubsup><mi mathvariant=\"normal\">Γ</mi><mrow><mi>μ</mi><mi>τ</mi></mrow><mi>μ</mi></msubsup>"),
        "{m}"
    );
    assert!(m.contains("<mover accent=\"true\"><mrow><mi>v</mi></mrow><mo>~</mo></mover>"), "{m}");
    assert!(m.contains("<msqrt>"), "{m}");
    // Rows of an aligned display are rows of a table; a number keeps its printed digits.
    let m = render("a &= 2.50 \\\\ &= b", &[]);
    assert!(m.contains("<mtable") && m.matches("<mtr>").count() == 2 && m.contains("<mn>2.50</mn>"), "{m}");
    // What it has no glyph for is shown as its LaTeX; what does not lex, as its source.
    assert!(render("\\foo x", &[]).contains("<mtext>\\foo</mtext>"));
    assert!(render("σ = 1", &[]).contains("<mtext>σ = 1</mtext>"));
}

#[test]
fn a_corrections_edit_is_marked_on_both_sides() {
    let (removed, added) = edit_marks("\\partial_{\\mu} \\partial^\\mu T", "D_{\\mu} \\partial^\\mu T");
    assert_eq!(removed.iter().filter(|m| **m).count(), 1, "{removed:?}");
    assert!(removed[0] && added[0] && added.iter().filter(|m| **m).count() == 1, "{added:?}");
    let m = render("D_{\\mu} \\partial^\\mu T", &added);
    assert!(m.contains("<msub><mrow class=\"edit\"><mi>D</mi></mrow>"), "{m}");
    // A term dropped: only it is marked, in the printed.
    let (removed, added) = edit_marks("a + b - c", "a - c");
    assert_eq!(removed, [false, true, true, false, false]);
    assert!(added.iter().all(|m| !m));
}

fn excerpt_page() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["verify", "--format", "html"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// One page, nothing fetched: a section and a rendered box per equation, a summary row linking
/// to each, each failing equation's entering line marked.
#[test]
fn the_page_is_self_contained_with_every_equation() {
    let page = excerpt_page();
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(!page.contains("<script") && !page.contains("http://") && !page.contains("https://"));
    assert!(!page.contains("src=") && !page.contains("<link"));
    let j: serde_json::Value = serde_json::from_str(
        &String::from_utf8(
            Command::new(env!("CARGO_BIN_EXE_derivcheck"))
                .args(["verify", "--json"])
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .output()
                .unwrap()
                .stdout,
        )
        .unwrap(),
    )
    .unwrap();
    let eqs = j["equations"].as_array().unwrap();
    assert_eq!(page.matches("<section id=\"eq-").count(), eqs.len());
    for e in eqs {
        let id = e["id"].as_str().unwrap();
        assert!(page.contains(&format!("<a href=\"#eq-{id}\">")), "{id}");
        let section =
            page.split(&format!("<section id=\"eq-{id}\"")).nth(1).unwrap().split("</section>").next().unwrap();
        assert!(section.contains("<math display=\"block\">"), "{id}");
        if e["verdict"] == "fails" && !e["line"].is_null() {
            assert!(section.contains("<tr class=\"enters\">"), "{id}");
        } else {
            assert!(!section.contains("<tr class=\"enters\">"), "{id}");
        }
    }
    // The planted n_y sign of Eq. 307 and 313's correction, marked.
    assert!(page.contains("<mrow class=\"edit\">"));
}

/// The page in a real browser: every equation's MathML box has a size, the failing rows are
/// marked as laid out, and the console has no error.
#[test]
fn the_page_renders_in_a_browser() {
    let chromium = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| Command::new(c).arg("--version").output().is_ok_and(|o| o.status.success()));
    let Some(chromium) = chromium else {
        assert!(
            !std::env::var("DERIVCHECK_CI_HAS").unwrap_or_default().split_whitespace().any(|t| t == "chromium"),
            "DERIVCHECK_CI_HAS lists chromium but no Chromium is installed"
        );
        eprintln!("no Chromium installed: the page was not rendered in a browser");
        return;
    };
    let page = excerpt_page();
    // A copy with a probe at its end: the report itself has no script.
    let probe = "<script>\n\
        const s = [...document.querySelectorAll('section.equation')];\n\
        const empty = s.filter(x => { const m = x.querySelector('math'); if (!m) return true; const r = m.getBoundingClientRect(); return !(r.width > 0 && r.height > 0); }).map(x => x.id);\n\
        const marked = [...document.querySelectorAll('tr.enters')].filter(t => getComputedStyle(t).backgroundColor !== 'rgba(0, 0, 0, 0)').length;\n\
        const out = document.createElement('pre'); out.id = 'probe';\n\
        out.textContent = JSON.stringify({sections: s.length, empty: empty, enters: document.querySelectorAll('tr.enters').length, marked: marked});\n\
        document.body.appendChild(out);\n\
        </script>\n</body>";
    let dir = std::env::temp_dir().join(format!("derivcheck-html-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("report.html");
    std::fs::write(&file, page.replace("</body>", probe)).unwrap();
    let out = Command::new(chromium)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0", "--dump-dom"])
        .arg(format!("file://{}", file.display()))
        .output()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr);
    let probe = dom
        .split("<pre id=\"probe\">")
        .nth(1)
        .and_then(|x| x.split("</pre>").next())
        .unwrap_or_else(|| panic!("{err}"));
    let v: serde_json::Value = serde_json::from_str(probe).unwrap();
    assert!(v["sections"].as_u64().unwrap() > 25, "{v}");
    assert_eq!(v["empty"], serde_json::json!([]), "{v}");
    assert!(v["enters"].as_u64().unwrap() >= 10 && v["enters"] == v["marked"], "{v}");
    let console_errors: Vec<&str> =
        err.lines().filter(|l| l.contains("CONSOLE") && (l.contains("rror") || l.contains("Uncaught"))).collect();
    assert!(console_errors.is_empty(), "{console_errors:?}");
    let _ = Path::new(".");
}
