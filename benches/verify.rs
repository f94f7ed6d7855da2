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

/// `derivcheck watch`: a 200-equation document (the twenty first-order equations ten times)
/// re-reported after an edit to one equation, with the memo of the run before, against a full
/// `verify` of the same edited document; both read the text afresh, as watch does.
fn watch(c: &mut Criterion) {
    use derivcheck::check::verify::{Memo, verify_programs, verify_programs_memo};
    let base = derivcheck::read::Notation::base();
    let twenty =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/documents/first_order.md"))
            .expect("the bench document");
    let copies: Vec<String> = (0..10).map(|k| twenty.replace("\\tag{", &format!("\\tag{{{k}."))).collect();
    let doc = copies.join("\n");
    // A sign slip in one equation of the last copy.
    let at = doc.rfind("\\nabla T = \\frac{\\partial T}{\\partial s} \\nabla s").expect("an equation to edit");
    let edited = format!("{}-{}", &doc[..at + "\\nabla T = ".len()], &doc[at + "\\nabla T = ".len()..]);
    let read =
        |text: &str| vec![Program::new(document::read(text, "watch.md", false, &base).expect("reads"), base.clone())];
    assert_eq!(read(&doc)[0].equations.len(), 200);
    let samples = Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE);
    let fresh = fresh_samples(DEFAULT_SEED, DEFAULT_SCENES);
    let mut group = c.benchmark_group("watch");
    group.sample_size(10);
    group.bench_function("full_verify_200", |b| {
        b.iter(|| black_box(verify_programs(&read(&edited), &samples, &fresh).equations.len()))
    });
    group.bench_function("one_edit_200", |b| {
        b.iter_batched(
            || {
                let mut memo = Memo::default();
                verify_programs_memo(&read(&doc), &samples, &fresh, &mut memo);
                memo
            },
            |mut memo| {
                let r = verify_programs_memo(&read(&edited), &samples, &fresh, &mut memo);
                assert_eq!(memo.decided, 1);
                black_box(r.equations.len())
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, verify, watch);
criterion_main!(benches);
