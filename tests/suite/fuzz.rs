//! Hostile input: random scenes built from edge numbers (0, −0, subnormals, 1e±300,
//! f64::MAX, speeds 1 − 1e-16, tiny and huge h and τ0, coincident particles), written as
//! TOML, JSON and columns, then byte-mutated, and random points far from τ0, through the
//! library and the binary. The assertions: no panic, exit code 0, 1 or 2, no non-finite
//! number in any output or error message, and every run ends within a generous bound.
//!
//! `cargo test` runs a bounded number of cases (seconds). The long run:
//! `FUZZ_CASES=100000 cargo test --release --test suite -- --ignored fuzz::`.
//! Failures proptest finds are shrunk and kept in `tests/suite/fuzz.proptest-regressions`.

use crate::common::persistence;
use derivcheck::diff::{analytic, dual, fd};
use derivcheck::model::Scene;
use proptest::prelude::*;
use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const EDGE: [f64; 20] = [
    0.0,
    -0.0,
    5e-324,
    2.2250738585072014e-308,
    1e-300,
    1e-150,
    1e-12,
    0.5,
    1.0,
    1.0 - 1e-16,
    -0.9,
    2.0,
    1e12,
    1e150,
    1e300,
    f64::MAX,
    -f64::MAX,
    1.3,
    -2.6,
    0.999,
];

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![3 => -3.0..3.0f64, 1 => prop::sample::select(EDGE.to_vec())]
}

fn positive() -> impl Strategy<Value = f64> {
    prop_oneof![3 => 0.05..5.0f64, 1 => prop::sample::select(EDGE.to_vec())]
}

#[derive(Clone, Debug)]
struct Hostile {
    tau0: f64,
    h: f64,
    kappa: f64,
    particles: Vec<[f64; 9]>,
}

fn hostile() -> impl Strategy<Value = Hostile> {
    let particle =
        (number(), number(), -0.7..0.7f64, -0.7..0.7f64, number(), number(), positive(), positive(), number())
            .prop_map(|(x, y, vx, vy, ax, ay, nu, sos, rate)| [x, y, vx, vy, ax * 0.1, ay * 0.1, nu, sos, rate * 0.1]);
    let speeds = prop::sample::select(vec![0.0, 0.3, 1.0 - 1e-16, 0.999_999_999]);
    (positive(), positive(), positive(), proptest::collection::vec(particle, 1..6), speeds, any::<bool>()).prop_map(
        |(tau0, h, kappa, mut particles, speed, coincide)| {
            particles[0][2] = speed;
            particles[0][3] = 0.0;
            if coincide && particles.len() > 1 {
                let (x, y) = (particles[0][0], particles[0][1]);
                particles[1][0] = x;
                particles[1][1] = y;
            }
            Hostile { tau0, h, kappa, particles }
        },
    )
}

const KEYS: [&str; 9] = ["x", "y", "vx", "vy", "ax", "ay", "nu", "s_over_sigma", "s_over_sigma_rate"];

fn fmt(x: f64) -> String {
    // Rust's `{:?}` round-trips every f64 and is valid TOML, JSON and columns alike.
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") { s } else { format!("{s}.0") }
}

fn toml(s: &Hostile) -> String {
    let mut t =
        format!("tau0 = {}\nh = {}\n[eos]\nkind = \"conformal\"\nkappa = {}\n", fmt(s.tau0), fmt(s.h), fmt(s.kappa));
    for p in &s.particles {
        t.push_str("[[particles]]\n");
        for (k, v) in KEYS.iter().zip(p) {
            t.push_str(&format!("{k} = {}\n", fmt(*v)));
        }
    }
    t
}

fn json(s: &Hostile) -> String {
    let ps: Vec<String> = s
        .particles
        .iter()
        .map(|p| {
            format!(
                "{{{}}}",
                KEYS.iter().zip(p).map(|(k, v)| format!("\"{k}\": {}", fmt(*v))).collect::<Vec<_>>().join(", ")
            )
        })
        .collect();
    format!(
        "{{\"tau0\": {}, \"h\": {}, \"eos\": {{\"kind\": \"conformal\", \"kappa\": {}}}, \"particles\": [{}]}}",
        fmt(s.tau0),
        fmt(s.h),
        fmt(s.kappa),
        ps.join(", ")
    )
}

fn columns(s: &Hostile) -> String {
    let mut t = format!(
        "# tau0 = {}\n# h = {}\n# eos = conformal\n# kappa = {}\n# columns: {}\n",
        fmt(s.tau0),
        fmt(s.h),
        fmt(s.kappa),
        KEYS.join(" ")
    );
    for p in &s.particles {
        t.push_str(&p.iter().map(|v| fmt(*v)).collect::<Vec<_>>().join(" "));
        t.push('\n');
    }
    t
}

/// Byte mutations: flip, delete, duplicate, insert characters that matter to the formats.
fn mutate(text: &str, ops: &[(u8, usize, usize)]) -> String {
    let mut b = text.as_bytes().to_vec();
    const INSERT: &[u8] = b"0123456789.-+eE#=[]{}\",: \nxinfNa";
    for &(op, at, len) in ops {
        if b.is_empty() {
            break;
        }
        let at = at % b.len();
        let len = 1 + len % 8;
        match op % 4 {
            0 => b[at] ^= 1 << (len % 7),
            1 => {
                let end = (at + len).min(b.len());
                b.drain(at..end);
            }
            2 => {
                let end = (at + len).min(b.len());
                let piece = b[at..end].to_vec();
                b.splice(at..at, piece);
            }
            _ => b.insert(at, INSERT[len * 7 % INSERT.len()]),
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// A word of the text that spells a non-finite number.
fn non_finite_token(text: &str) -> Option<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .find(|w| matches!(w.to_ascii_lowercase().as_str(), "inf" | "nan" | "infinity"))
        .map(|w| w.to_string())
}

fn load(kind: usize, text: &str) -> Result<Scene, derivcheck::error::SceneError> {
    match kind {
        0 => Scene::from_toml_str(text, "fuzz.toml"),
        1 => Scene::from_json_str(text, "fuzz.json"),
        _ => derivcheck::model::columns::from_columns_str(text, "fuzz.txt"),
    }
}

/// Every path at every point: a finite result or a named error without a non-finite word.
fn through_the_library(scene: &Scene, points: &[[f64; 3]]) -> Result<(), TestCaseError> {
    for &p in points {
        let numbers = |g: &derivcheck::diff::Estimated| -> Vec<f64> {
            g.result
                .values
                .iter()
                .chain(g.result.grads.iter().flatten())
                .chain(g.error.iter().flatten())
                .copied()
                .collect()
        };
        let results: Vec<Result<Vec<f64>, String>> = vec![
            dual::gradients(scene, p)
                .map(|g| g.values.iter().chain(g.grads.iter().flatten()).copied().collect())
                .map_err(|e| e.to_string()),
            analytic::gradients(scene, p).map(|g| numbers(&g)).map_err(|e| e.to_string()),
            fd::richardson(scene, p).map(|g| numbers(&g)).map_err(|e| e.to_string()),
        ];
        for r in results {
            match r {
                Ok(v) => prop_assert!(v.iter().all(|x| x.is_finite()), "a non-finite result at {p:?}: {v:?}"),
                Err(m) => prop_assert!(non_finite_token(&m).is_none(), "{m}"),
            }
        }
    }
    Ok(())
}

fn points(scene: &Scene, offsets: &[(f64, f64, f64)]) -> Vec<[f64; 3]> {
    let p = scene.particles[0].position;
    offsets.iter().map(|&(dt, dx, dy)| [scene.tau0 * (1.0 + dt), p[0] + dx * scene.h, p[1] + dy * scene.h]).collect()
}

fn offsets() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    proptest::collection::vec(
        (prop_oneof![3 => -0.2..0.2f64, 1 => Just(40.0), 1 => Just(-0.999)], -2.5..2.5f64, -2.5..2.5f64),
        1..4,
    )
}

// Shrunk failures are kept beside this file, in tests/suite/fuzz.proptest-regressions
// (`common::persistence`).

/// The same file for the runners built by hand (they know no source file).
fn persistence_direct() -> Option<Box<dyn proptest::test_runner::FailurePersistence>> {
    Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/suite/fuzz.proptest-regressions"
    ))))
}

fn cases() -> u32 {
    std::env::var("FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300)
}

fn library_case(
    s: &Hostile,
    kind: usize,
    ops: &[(u8, usize, usize)],
    offs: &[(f64, f64, f64)],
) -> Result<(), TestCaseError> {
    let text = [toml, json, columns][kind](s);
    for text in [text.clone(), mutate(&text, ops)] {
        match load(kind, &text) {
            Ok(scene) => through_the_library(&scene, &points(&scene, offs))?,
            Err(e) => prop_assert!(non_finite_token(&e.to_string()).is_none(), "{e}"),
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: persistence(), ..ProptestConfig::default() })]
    #[test]
    fn hostile_and_mutated_scenes_through_the_library(
        s in hostile(), kind in 0usize..3, ops in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..6), offs in offsets()
    ) {
        library_case(&s, kind, &ops, &offs)?;
    }
}

/// Runs the binary with a generous time bound; (exit code, stdout + stderr).
fn run(args: &[&str]) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut out = String::new();
            child.stdout.take().unwrap().read_to_string(&mut out).unwrap();
            child.stderr.take().unwrap().read_to_string(&mut out).unwrap();
            return (status.code().unwrap_or(-1), out);
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("derivcheck {args:?} ran past 120 s");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: persistence(), ..ProptestConfig::default() })]
    #[test]
    fn hostile_and_mutated_files_through_the_binary(
        s in hostile(), kind in 0usize..3, mutated in any::<bool>(),
        ops in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..4), offs in offsets()
    ) {
        let ext = ["toml", "json", "txt"][kind];
        let mut text = [toml, json, columns][kind](&s);
        if mutated {
            text = mutate(&text, &ops);
        }
        let dir = std::env::temp_dir().join(format!("derivcheck-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(format!("case.{ext}"));
        std::fs::write(&file, &text).unwrap();
        let f = file.to_str().unwrap();
        let p = match load(kind, &text) {
            Ok(scene) => points(&scene, &offs)[0],
            Err(_) => [1.0, 0.0, 0.0],
        };
        let at = format!("{:?},{:?},{:?}", p[0], p[1], p[2]);
        for args in [vec!["eval", "--scene", f, "--at", &at], vec!["normals", "--scene", f], vec!["normals", "--scene", f, "--json"]] {
            let (code, out) = run(&args);
            prop_assert!([0, 1, 2].contains(&code), "{args:?}: exit {code}\n{out}");
            prop_assert!(!out.contains("panicked"), "{args:?}: {out}");
            prop_assert!(non_finite_token(&out).is_none(), "{args:?}: {:?} in\n{out}", non_finite_token(&out));
        }
    }
}

#[test]
fn check_on_hostile_scenes_prints_no_non_finite_number() {
    // A few whole `check` runs (each also verifies generic scenes): κ far from 1, a point far
    // from τ0, a speed of 1 − 1e-16, coincident particles.
    let base = "tau0 = 2.216\nh = 0.9\n[eos]\nkind = \"conformal\"\n";
    let cases = [
        format!("{base}kappa = 1e-12\n[[particles]]\nx = 0.0\ny = 0.0\nvx = 0.3\nvy = 0.1\nnu = 1e150\n"),
        format!(
            "{base}kappa = 2.5\n[[particles]]\nx = 0.0\ny = 0.0\nvx = 0.9999999999999999\nvy = 0.0\nnu = 1.0\n[[particles]]\nx = 0.0\ny = 0.0\nvx = 0.0\nvy = 0.2\nnu = 1.0\n"
        ),
    ];
    let dir = std::env::temp_dir().join(format!("derivcheck-fuzz-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (k, text) in cases.iter().enumerate() {
        let f = dir.join(format!("c{k}.toml"));
        std::fs::write(&f, text).unwrap();
        for at in ["2.216,0.1,0.0", "90.0,0.1,0.0"] {
            let (code, out) = run(&["check", "--scene", f.to_str().unwrap(), "--at", at]);
            assert!([0, 2].contains(&code), "{code}\n{out}");
            assert!(non_finite_token(&out).is_none(), "{:?} in\n{out}", non_finite_token(&out));
        }
    }
}

/// The long run (ignored by default): `FUZZ_CASES` library cases.
#[test]
#[ignore]
fn long_run() {
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: cases(),
        failure_persistence: persistence_direct(),
        ..ProptestConfig::default()
    });
    let strategy = (
        hostile(),
        0usize..3,
        proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..6),
        offsets(),
    );
    runner.run(&strategy, |(s, kind, ops, offs)| library_case(&s, kind, &ops, &offs)).unwrap();
}

/// Hostile documents: byte-mutated copies of the excerpt through the document reader, the
/// parser and the evaluator (every parsed side at one sample, and the tensor sides at one
/// velocity): no panic, and every error message free of non-finite words.
#[test]
fn mutated_documents_through_the_reader() {
    use derivcheck::check::program::Program;
    use derivcheck::eval::tensor::{TensorCtx, TensorEnv};
    use derivcheck::eval::{Env, Sample};
    use derivcheck::read::document;
    let nt = crate::common::notation();
    let base = include_str!("../../derivations/excerpt.md");
    let scene = std::sync::Arc::new(derivcheck::model::gubser::Gubser::default().scene(0.2, 1.3, 1.0).unwrap());
    let sample = Sample::new(scene, [1.1, 0.1, -0.2]).unwrap();
    let tensor = TensorCtx::milne(3.0, [0.6, 0.0, 0.8], 1.7);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: (cases() / 4).max(16),
        failure_persistence: persistence_direct(),
        ..ProptestConfig::default()
    });
    let ops = proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..12);
    runner
        .run(&ops, |ops| {
            let text = mutate(base, &ops);
            let doc = match document::read(&text, "mutated.md", false, &nt) {
                Ok(d) => d,
                Err(e) => {
                    prop_assert!(non_finite_token(&e.to_string()).is_none(), "{e}");
                    return Ok(());
                }
            };
            let p = Program::new(doc, nt.clone());
            for c in &p.equations {
                for ch in &c.chains {
                    let sides = std::iter::once(&ch.lhs).chain(ch.steps.iter().map(|s| &s.2));
                    for side in sides {
                        match side {
                            Ok(s) => {
                                if let Err(e) = Env::new(&sample, &p.defs, false).eval(&s.expr) {
                                    prop_assert!(non_finite_token(e.message()).is_none(), "{}", e.message());
                                }
                                let _ = TensorEnv { ctx: &tensor, nt: &p.notation }.eval(&s.expr);
                            }
                            Err(e) => prop_assert!(non_finite_token(&p.located(e)).is_none(), "{}", p.located(e)),
                        }
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}
