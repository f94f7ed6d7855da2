//! `derivcheck verify` (the default) and `derivcheck check`.

use super::{Failure, VerifyArgs, parse_point};
use crate::check::gate;
use crate::check::samples::Samples;
use crate::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, Verdict, fresh_samples, verify};
use crate::model::Scene;
use crate::report::{derivations, json, text};
use std::path::Path;

pub fn run(args: &VerifyArgs) -> Result<(), Failure> {
    if args.scenes == 0 {
        return Err(Failure { message: "--scenes must be at least 1".into(), code: 2 });
    }
    // Read the gate file first: a malformed one is bad input, before any work.
    let errata = args.gate.as_deref().map(gate::load).transpose()?;
    let samples = Samples::random(args.seed, args.scenes, POINTS_PER_SCENE);
    let report = verify(&samples, &fresh_samples(args.seed, args.scenes));
    if args.json {
        println!("{}", serde_json::to_string_pretty(&json::render(&report)).expect("finite JSON"));
    } else {
        print!("{}", text::render(&report));
    }
    if args.write_derivations {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations");
        derivations::write(&report, &dir)
            .map_err(|e| Failure { message: format!("{}: {e}", dir.display()), code: 2 })?;
        eprintln!("derivcheck: wrote {}", dir.display());
    }
    if let (Some(errata), Some(path)) = (errata, &args.gate) {
        let outcome = gate::judge(&report, &errata);
        if !outcome.passed() {
            let mut msg = format!("errata gate {} failed:", path.display());
            if !outcome.unlisted_failures.is_empty() {
                msg += &format!(" fails but not listed: {};", outcome.unlisted_failures.join(", "));
            }
            if !outcome.stale.is_empty() {
                msg += &format!(" listed but no longer fails (stale): {};", outcome.stale.join(", "));
            }
            return Err(Failure { message: msg, code: 1 });
        }
        eprintln!("derivcheck: errata gate {} passed ({} known errata)", path.display(), errata.len());
    }
    Ok(())
}

pub fn check(scene_path: &Path, at: &[String], as_json: bool) -> Result<(), Failure> {
    let scene = Scene::load(scene_path)?;
    let points: Vec<[f64; 3]> = if at.is_empty() {
        scene.particles.iter().map(|p| [scene.tau0, p.position[0], p.position[1]]).collect()
    } else {
        at.iter().map(|a| parse_point(a)).collect::<Result<_, _>>()?
    };
    let file = scene_path.display().to_string();
    let (samples, skipped) = Samples::from_scene(scene, &points, &file, DEFAULT_SEED, 64);
    if samples.bulk.is_empty() {
        let why = skipped.first().map_or(String::new(), |(p, e)| format!(" (at {p:?}: {e})"));
        return Err(Failure {
            message: format!("{file}: the fields are undefined at every point given{why}"),
            code: 2,
        });
    }
    let generic = Samples::random(DEFAULT_SEED, DEFAULT_SCENES / 2, POINTS_PER_SCENE);
    let fresh = fresh_samples(DEFAULT_SEED, DEFAULT_SCENES / 2);
    let mut report = verify(&samples, &fresh);
    let general = verify(&generic, &fresh);
    for e in report.equations.iter_mut() {
        let in_general = general.equation(&e.id).map(|g| g.verdict);
        if e.verdict == Verdict::Holds && in_general == Some(Verdict::Fails) {
            e.notes.push("holds on this scene, but fails on generic scenes (derivcheck verify): the error term vanishes here (e.g. ∇γ = 0 when every particle is at rest)".into());
        }
    }
    for (p, why) in &skipped {
        report.samples += &format!("; skipped point {p:?}: {why}");
    }
    if as_json {
        println!("{}", serde_json::to_string_pretty(&json::render(&report)).expect("finite JSON"));
    } else {
        print!("{}", text::render(&report));
        for e in report.equations.iter().filter(|e| e.notes.iter().any(|n| n.starts_with("holds on this scene"))) {
            println!(
                "note: Eq. {} holds on this scene but fails on generic scenes: its error term vanishes here",
                e.id
            );
        }
    }
    Ok(())
}
