//! `derivcheck verify [FILE ...]` (the default: the manifest's documents) and `derivcheck check`.

use super::{Failure, VerifyArgs, parse_point};
use crate::check::findings::{Report, Verdict};
use crate::check::gate;
use crate::check::samples::Samples;
use crate::check::verify::{
    DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify_program, verify_programs,
};
use crate::model::Scene;
use crate::report::{derivations, json, text};
use std::path::Path;

fn print(report: &Report, as_json: bool, scenes: bool) {
    if as_json {
        println!("{}", serde_json::to_string_pretty(&json::render(report)).expect("finite JSON"));
    } else {
        print!("{}", text::render_with(report, text::Options { scenes }));
    }
}

/// Past this many scenes of each kind a run shows a spinner (the default, 48, takes under a second).
const LONG_RUN_SCENES: usize = 200;

pub fn run(args: &VerifyArgs) -> Result<(), Failure> {
    if args.scenes == 0 {
        return Err(Failure { message: "--scenes must be at least 1".into(), code: 2 });
    }
    // Read the gate file and the documents first: malformed input is bad input, before any work.
    let bare_gate = matches!(args.gate, Some(None));
    let manifest = if args.files.is_empty() || args.notation.is_none() || args.write_derivations || bare_gate {
        super::manifest(args.manifest.as_deref())?
    } else {
        None
    };
    // A bare `--gate`: the errata list the manifest names.
    let gate_path = match (&args.gate, &manifest) {
        (Some(Some(g)), _) => Some(g.clone()),
        (Some(_), Some(m)) => match &m.errata {
            Some(e) => Some(m.path(e)),
            None => {
                return Err(Failure {
                    message: format!("--gate: the manifest {} names no errata list", m.file),
                    code: 2,
                });
            }
        },
        (Some(_), None) => {
            return Err(Failure {
                message: "--gate with no file: no manifest here to name the errata list (give --gate FILE)".into(),
                code: 2,
            });
        }
        (None, _) => None,
    };
    let errata = gate_path.as_deref().map(gate::load).transpose()?;
    let programs = crate::check::program::Program::load(&args.files, args.notation.as_deref(), manifest.as_ref())?;
    for p in programs.iter().filter(|p| p.equations.is_empty()) {
        // Inline `$…$` math is prose: a document of it alone has nothing to check.
        eprintln!(
            "derivcheck: note: {} has no displayed equation ($$…$$, \\[…\\], or an equation environment)",
            p.doc.file
        );
    }
    // A long run (many scenes) shows that it runs, on a terminal's stderr.
    let spinner = (args.scenes > LONG_RUN_SCENES)
        .then(|| super::progress::spinner(&format!("verify: {} + {} scenes", args.scenes, args.scenes)));
    let samples = Samples::random(args.seed, args.scenes, POINTS_PER_SCENE);
    let fresh = fresh_samples(args.seed, args.scenes);
    // The manifest's documents are read as one report; named files each as its own.
    let reports: Vec<Report> = if args.files.is_empty() {
        vec![verify_programs(&programs, &samples, &fresh)]
    } else {
        programs.iter().map(|p| verify_program(p, &samples, &fresh)).collect()
    };
    if let Some(s) = spinner {
        s.finish_and_clear();
    }
    // An erratum may name an equation by its LaTeX `\label` (or another of its rows' numbers):
    // the gate and the CI formats judge by the number the report shows.
    let errata: Option<Vec<String>> = errata.map(|list| {
        list.iter()
            .map(|x| programs.iter().find_map(|p| p.doc.named(x)).map_or_else(|| x.clone(), |e| e.id.clone()))
            .collect()
    });
    let format = if args.json { super::Format::Json } else { args.format };
    match format {
        super::Format::Json if reports.len() > 1 => {
            let all: Vec<_> = reports.iter().map(json::render).collect();
            println!("{}", serde_json::to_string_pretty(&all).expect("finite JSON"));
        }
        super::Format::Json | super::Format::Text => {
            for r in &reports {
                print(r, format == super::Format::Json, args.show_scenes);
            }
        }
        super::Format::Github => print!("{}", crate::report::ci::github(&reports, errata.as_deref())),
        super::Format::Junit => print!("{}", crate::report::ci::junit(&reports, errata.as_deref())),
        super::Format::Html => {
            let page = crate::report::html::page(&reports);
            match (&args.out, args.write_derivations) {
                (Some(_), true) => {
                    return Err(Failure {
                        message:
                            "--out names the records' folder with --write-derivations; print the HTML page with > FILE"
                                .into(),
                        code: 2,
                    });
                }
                (Some(file), false) => {
                    std::fs::write(file, page)
                        .map_err(|e| Failure { message: format!("{}: {e}", file.display()), code: 2 })?;
                    eprintln!("derivcheck: wrote {}", file.display());
                }
                (None, _) => print!("{page}"),
            }
        }
    }
    if args.write_derivations {
        let dir = match (&args.out, &manifest) {
            (Some(d), _) => d.clone(),
            (None, Some(m)) => m.dir.clone(),
            (None, None) => {
                return Err(Failure {
                    message: "--write-derivations: no manifest here; give --out DIR".into(),
                    code: 2,
                });
            }
        };
        let records = match (&manifest, args.files.is_empty()) {
            (Some(m), true) => derivations::records(&reports[0], m),
            _ => {
                let named: Vec<(String, &Report)> =
                    programs.iter().zip(&reports).map(|(p, r)| (p.doc.file.clone(), r)).collect();
                derivations::records_by_document(&named)
            }
        };
        derivations::write(&records, &dir)
            .map_err(|e| Failure { message: format!("{}: {e}", dir.display()), code: 2 })?;
        eprintln!("derivcheck: wrote {} record(s) into {}", records.len(), dir.display());
    }
    if let (Some(errata), Some(path)) = (errata, &gate_path) {
        let file = path.display().to_string();
        let mut outcome = gate::GateOutcome::default();
        for r in &reports {
            let o = gate::judge(r, &errata);
            outcome.unlisted_failures.extend(o.unlisted_failures);
            outcome.stale.extend(o.stale);
        }
        // An erratum naming no equation of any document is a typo, not a pass.
        if let Some(id) = errata.iter().find(|x| reports.iter().all(|r| r.equation(x).is_none())) {
            return Err(Failure {
                message: format!("{file}: erratum `{id}` names no equation of the document(s)"),
                code: 2,
            });
        }
        if !outcome.passed() {
            let (unlisted, stale) = (&outcome.unlisted_failures, &outcome.stale);
            let mut parts = Vec::new();
            if !unlisted.is_empty() {
                parts.push(format!("fails but not listed: {}", unlisted.join(", ")));
            }
            if !stale.is_empty() {
                parts.push(format!("listed but no longer fails (stale): {}", stale.join(", ")));
            }
            let msg = format!("errata gate {file} failed: {}", parts.join("; "));
            return Err(Failure { message: msg, code: 1 });
        }
        eprintln!("derivcheck: errata gate {file} passed ({} known errata)", errata.len());
    }
    Ok(())
}

pub fn check(
    scene_path: &Path,
    equations: Option<&Path>,
    notation: Option<&Path>,
    at: &[String],
    as_json: bool,
    manifest: Option<&Path>,
) -> Result<(), Failure> {
    let files: Vec<std::path::PathBuf> = equations.map(|e| e.to_path_buf()).into_iter().collect();
    let programs = super::read::programs(&files, notation, manifest)?;
    let scene = Scene::load(scene_path)?;
    let points: Vec<[f64; 3]> = if at.is_empty() {
        scene.particles.iter().map(|p| [scene.tau0, p.position[0], p.position[1]]).collect()
    } else {
        at.iter().map(|a| parse_point(a)).collect::<Result<_, _>>()?
    };
    let file = scene_path.display().to_string();
    let (samples, skipped) = Samples::from_scene(scene, &points, &file, DEFAULT_SEED, 64);
    if samples.bulk.is_empty() && samples.ideal.is_empty() {
        let why = skipped.first().map_or(String::new(), |(p, e)| format!(" (at {p:?}: {e})"));
        return Err(Failure {
            message: format!("{file}: the fields are undefined at every point given{why}"),
            code: 2,
        });
    }
    let generic = Samples::random(DEFAULT_SEED, DEFAULT_SCENES / 2, POINTS_PER_SCENE);
    let fresh = fresh_samples(DEFAULT_SEED, DEFAULT_SCENES / 2);
    let mut report = verify_programs(&programs, &samples, &fresh);
    let general = verify_programs(&programs, &generic, &fresh);
    for e in report.equations.iter_mut() {
        let in_general = general.equation(&e.id).map(|g| g.verdict);
        if e.verdict == Verdict::Holds && in_general == Some(Verdict::Fails) {
            e.notes.push("holds on this scene, but fails on generic scenes (derivcheck verify): the error term vanishes here (e.g. ∇γ = 0 when every particle is at rest)".into());
        }
    }
    for (p, why) in &skipped {
        report.samples += &format!("; skipped point {p:?}: {why}");
    }
    print(&report, as_json, false);
    if !as_json {
        for e in report.equations.iter().filter(|e| e.notes.iter().any(|n| n.starts_with("holds on this scene"))) {
            println!(
                "note: Eq. {} holds on this scene but fails on generic scenes: its error term vanishes here",
                e.id
            );
        }
    }
    Ok(())
}
