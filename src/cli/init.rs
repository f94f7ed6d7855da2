//! `derivcheck init [DIR]`: a paper's folder made ready for `verify`, `read`, `fix` and the
//! gate with no argument — a manifest naming the documents found there, an overlay notation
//! skeleton (every table commented out) and an empty errata list. It never overwrites a file.

use super::Failure;
use std::path::{Path, PathBuf};

/// What `init` writes, in the folder it is given.
pub const MANIFEST: &str = "derivcheck.toml";
pub const OVERLAY: &str = "derivcheck-notation.toml";
pub const ERRATA: &str = "derivcheck-errata.toml";

/// Folders a paper's repository holds that are not the paper.
const SKIPPED: [&str; 3] = ["target", "node_modules", "build"];

pub fn run(dir: &Path, premise: &str) -> Result<(), Failure> {
    if !dir.is_dir() {
        return Err(Failure { message: format!("{}: not a folder", dir.display()), code: 2 });
    }
    if !crate::read::Notation::base().premises.contains_key(premise) {
        return Err(Failure {
            message: format!(
                "--premise `{premise}` is not one the base notation declares ({})",
                crate::read::Notation::base().premises.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
            code: 2,
        });
    }
    let mut documents = Vec::new();
    find_documents(dir, dir, &mut documents)
        .map_err(|e| Failure { message: format!("{}: {e}", dir.display()), code: 2 })?;
    documents.sort();
    if documents.is_empty() {
        return Err(Failure {
            message: format!(
                "{}: no document found (a .tex file with \\documentclass, or a .md file with a $$ display)",
                dir.display()
            ),
            code: 2,
        });
    }
    let files = [
        (MANIFEST, manifest_text(&documents, premise)),
        (OVERLAY, OVERLAY_TEXT.to_string()),
        (ERRATA, ERRATA_TEXT.to_string()),
    ];
    for (name, text) in &files {
        let path = dir.join(name);
        if path.exists() {
            println!("kept    {} (it exists; init never overwrites a file)", path.display());
            continue;
        }
        std::fs::write(&path, text).map_err(|e| Failure { message: format!("{}: {e}", path.display()), code: 2 })?;
        println!("wrote   {}", path.display());
    }
    println!("\ndocuments: {}", documents.join(", "));
    println!("next, in {}:", dir.display());
    println!("  derivcheck verify                            # the report on every document listed");
    println!("  derivcheck verify --gate                     # exit 1 on a failure {ERRATA} does not name");
    println!("  derivcheck read                              # how each equation was read");
    Ok(())
}

/// The paper's documents under `dir`, relative to `root`: LaTeX files that are documents (not
/// the parts they `\input`), Markdown files with a display.
fn find_documents(root: &Path, dir: &Path, out: &mut Vec<String>) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?.map(|e| e.map(|e| e.path())).collect::<Result<_, _>>()?;
    entries.sort();
    for path in entries {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with('.') {
            continue;
        }
        if path.is_dir() {
            if !SKIPPED.contains(&name.as_str()) {
                find_documents(root, &path, out)?;
            }
            continue;
        }
        let is = |ext: &str| path.extension().is_some_and(|e| e == ext);
        // `fix`'s copies (main.fixed.tex) are not the paper.
        if !(is("tex") || is("md")) || name.contains(".fixed.") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else { continue };
        let document = if is("tex") { text.contains("\\documentclass") } else { text.contains("$$") };
        if document {
            let rel = path.strip_prefix(root).unwrap_or(&path);
            out.push(rel.to_string_lossy().replace('\\', "/"));
        }
    }
    Ok(())
}

fn manifest_text(documents: &[String], premise: &str) -> String {
    let list = documents.iter().map(|d| format!("  \"{d}\",")).collect::<Vec<_>>().join("\n");
    format!(
        "# derivcheck's manifest for this folder (written by `derivcheck init`): what `derivcheck verify`,
# `read` and `fix` check when given no file, run here. Paths are relative to this file.

# The documents, read as one report, in this order.
documents = [
{list}
]

# The notation: the strict base notation built into derivcheck, with what this overlay adds
# (every table in it is commented out; uncomment what your paper needs).
notation = \"{OVERLAY}\"

# The premise of the equations no premise line states (`% derivcheck: premise = bulk` in
# LaTeX, `<!-- derivcheck: premise = bulk -->` in Markdown). general: decided on ideal and
# bulk scenes with no assumption on (s/sigma); ideal: (s/sigma) = 1; bulk: (s/sigma) changing
# in time; tensor: tensor identities over random 4-velocities.
premise = \"{premise}\"

# The errata the gate accepts: `derivcheck verify --gate` exits 1 on a failing equation this
# list does not name, or on a listed one that holds.
errata = \"{ERRATA}\"
"
    )
}

const OVERLAY_TEXT: &str = r#"# This paper's notation: an overlay on derivcheck's strict base notation (fields, particles,
# kernel, EOS, Milne metric, Christoffel symbols, ∂, D, ∇; `derivcheck read` shows how each
# symbol is bound). An overlay only adds. Everything below is commented out: uncomment what
# your paper needs. docs/reading.md ("Two layers") lists every table.
extends = "base"

# Symbols your paper defines for all its documents, in LaTeX (a symbol defined in the text
# with \equiv before its use needs no entry):
# [[definitions.latex]]
# latex = '\Theta \equiv \frac{1}{T}'
# prose = "the inverse temperature"

# A symbol defined by a numbered equation that is printed after its first use:
# [definitions.by_equation]
# "c" = "308"

# Lenient readings, each named, each listed by `read` where it is used (the base reads none):
# [indices]
# point = ['\alpha']                # a subscript that names the field point (T_\alpha)
# field_subscript_is_point = true   # a field's one-letter subscript names the field point
# free_index_in_sum = true          # W(|r - r_j|) under a sum over i reads j as i
# bare_sum_particles = true         # a bare \sum_i is over particles, not over x, y
# sum_upper = ['N_{SPH}']           # upper limits that mean every particle (the base has N)

# Section headings that put their equations under a premise:
# [sections]
# "Bulk viscosity" = "bulk"

# Your own words for a premise, printed in the report:
# [premises.bulk]
# prose = "Section 4: the entropy per particle changes in time."
"#;

const ERRATA_TEXT: &str =
    "# The errata the gate accepts (`derivcheck verify --gate derivcheck-errata.toml`): the numbers or
# labels of equations known to fail as printed. The gate exits 1 on a failing equation not
# named here, and on a named one that holds (a stale entry).
errata = []
";
