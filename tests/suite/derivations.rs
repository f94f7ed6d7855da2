//! The committed derivations/ records are what the code produces now.

use derivcheck::check::samples::Samples;
use derivcheck::check::verify::Group;
use derivcheck::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify};
use derivcheck::report::derivations::render_group;
use std::path::Path;

#[test]
fn derivation_records_are_not_stale() {
    let samples = Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE);
    let report = verify(&samples, &fresh_samples(DEFAULT_SEED, DEFAULT_SCENES));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations");
    for g in Group::ALL {
        let path = dir.join(g.file());
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == render_group(&report, g),
            "{} is stale: run `cargo run --release -- verify --write-derivations` and review the diff",
            path.display()
        );
    }
}

#[test]
fn the_readme_shows_the_current_summary_table() {
    let samples = Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE);
    let report = verify(&samples, &fresh_samples(DEFAULT_SEED, DEFAULT_SCENES));
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let table = derivcheck::report::text::summary_table(&report);
    assert!(
        readme.contains(&format!("<!-- summary:start -->\n```\n{table}```\n<!-- summary:end -->")),
        "README.md's summary table is stale:\n{table}"
    );
}
