//! Speed of a whole check, measured (never asserted in tests): `verify` over the manifest's
//! documents, twenty first-order equations, and twenty in index notation on the fields
//! (second derivatives, Christoffel symbols, covariant derivatives), and the steps of
//! tests/documents/flows.md under the equations of motion, on flows. Each run builds its
//! samples afresh, so that the second-order fields, computed lazily on first use, are
//! counted. Ratios are read off one run (docs/performance.md, "Index notation").

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify_program};
use derivcheck::read::document;
use derivcheck::read::manifest::{DEFAULT_PATHS, Manifest};
use std::hint::black_box;
use std::path::Path;

fn programs() -> Vec<(&'static str, Vec<Program>)> {
    let m = Manifest::load(Path::new(DEFAULT_PATHS[1])).expect("the repository's manifest");
    let defaults = Program::load(&[], None, Some(&m)).expect("the manifest's documents");
    let nt = defaults[0].notation.clone();
    let one = |file: &str| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/documents").join(file);
        vec![Program::new(document::load(&path, &nt).expect("a bench document"), nt.clone())]
    };
    // Steps under the equations of motion, decided on flows (solved per premise on first use,
    // so counted in each run): the test document, read through the base.
    let base = derivcheck::read::Notation::base();
    let flows_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/flows.md");
    let flows = vec![Program::new(document::load(&flows_path, &base).expect("the flows document"), base.clone())];
    vec![
        ("defaults", defaults),
        ("first_order_20", one("first_order.md")),
        ("index_notation_20", one("index.md")),
        ("flows", flows),
    ]
}

fn verify(c: &mut Criterion) {
    let mut group = c.benchmark_group("verify");
    group.sample_size(10);
    for (name, ps) in programs() {
        group.bench_function(name, |b| {
            b.iter_batched(
                || {
                    (
                        Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE),
                        fresh_samples(DEFAULT_SEED, DEFAULT_SCENES),
                    )
                },
                |(samples, fresh)| {
                    for p in &ps {
                        black_box(verify_program(p, &samples, &fresh).equations.len());
                    }
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, verify);
criterion_main!(benches);
