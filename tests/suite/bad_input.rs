//! Every bad input has its own named error: through the library, and through the binary
//! (message names the file, particle and key; exit code 2; no panic, no NaN).

use derivcheck::cli::parse_point;
use derivcheck::diff::Method;
use derivcheck::error::{FieldError, SceneError};
use derivcheck::model::{Scene, fields};
use std::path::PathBuf;
use std::process::Command;

const GOOD: &str = r#"
tau0 = 1.3
h = 0.9
[eos]
kind = "conformal"
kappa = 2.5
[[particles]]
x = 0.1
y = -0.2
vx = 0.3
vy = 0.1
nu = 1.0
"#;

fn with(from: &str, to: &str) -> String {
    assert!(GOOD.contains(from), "{from}");
    GOOD.replacen(from, to, 1)
}

/// Each call writes its own file: tests run in parallel.
fn write(name: &str, text: &str) -> PathBuf {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("derivcheck-bad-input-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn load(text: &str) -> Result<Scene, SceneError> {
    Scene::from_toml_str(text, "scene.toml")
}

/// Runs the binary; returns (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The binary on a bad scene file: exit 2, a message with every `needle`, no panic.
fn binary_rejects(name: &str, text: &str, needles: &[&str]) {
    let p = write(name, text);
    let (code, out, err) = run(&["eval", "--scene", p.to_str().unwrap(), "--at", "1.3,0.1,-0.2"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

#[test]
fn the_good_scene_loads_and_evaluates() {
    let s = load(GOOD).unwrap();
    assert_eq!(s.particles.len(), 1);
    assert_eq!(s.particles[0].acceleration, [0.0; 2]);
    assert_eq!(s.particles[0].s_over_sigma, 1.0);
    let (code, out, err) =
        run(&["eval", "--scene", write("good.toml", GOOD).to_str().unwrap(), "--at", "1.3,0.1,-0.2", "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("NaN") && !out.contains("nan"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for f in ["T", "s", "s_star", "sigma_star", "vtilde", "gamma"] {
        for m in ["analytic", "dual", "fd"] {
            assert_eq!(v["fields"][f]["grad"][m].as_array().unwrap().len(), 3, "{f} {m}");
        }
    }
}

#[test]
fn json_scene_files_load_too() {
    let json = r#"{"tau0": 1.3, "h": 0.9, "eos": {"kind": "conformal", "kappa": 2.5},
                   "particles": [{"x": 0.1, "y": -0.2, "vx": 0.3, "vy": 0.1, "nu": 1.0}]}"#;
    assert_eq!(Scene::from_json_str(json, "s.json").unwrap(), load(GOOD).unwrap());
    let (code, _, err) = run(&["eval", "--scene", write("s.json", json).to_str().unwrap(), "--at", "1.3,0,0"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn non_finite_numbers() {
    let t = with("vx = 0.3", "vx = nan");
    assert!(
        matches!(load(&t), Err(SceneError::NonFinite { at }) if at.particle == Some(0) && at.key.as_deref() == Some("vx"))
    );
    binary_rejects("nonfinite.toml", &t, &["nonfinite.toml", "particle 0", "`vx`", "not finite"]);
    let t = with("h = 0.9", "h = inf");
    assert!(matches!(load(&t), Err(SceneError::NonFinite { .. })));
}

#[test]
fn h_not_positive() {
    let t = with("h = 0.9", "h = 0.0");
    assert!(matches!(load(&t), Err(SceneError::NotPositive { at, .. }) if at.key.as_deref() == Some("h")));
    binary_rejects("h.toml", &t, &["h.toml", "`h`", "> 0"]);
}

#[test]
fn tau0_not_positive() {
    let t = with("tau0 = 1.3", "tau0 = -1.0");
    assert!(matches!(load(&t), Err(SceneError::NotPositive { at, .. }) if at.key.as_deref() == Some("tau0")));
    binary_rejects("tau0.toml", &t, &["tau0.toml", "`tau0`"]);
}

#[test]
fn nu_not_positive() {
    let t = with("nu = 1.0", "nu = 0.0");
    assert!(matches!(load(&t), Err(SceneError::NotPositive { at, .. }) if at.particle == Some(0)));
    binary_rejects("nu.toml", &t, &["nu.toml", "particle 0", "`nu`"]);
}

#[test]
fn kappa_not_positive() {
    let t = with("kappa = 2.5", "kappa = -2.5");
    assert!(matches!(load(&t), Err(SceneError::NotPositive { at, .. }) if at.key.as_deref() == Some("eos.kappa")));
    binary_rejects("kappa.toml", &t, &["kappa.toml", "`eos.kappa`"]);
}

#[test]
fn superluminal_particle() {
    let t = with("vx = 0.3", "vx = 0.9999");
    assert!(matches!(load(&t), Err(SceneError::Superluminal { .. })));
    binary_rejects("fast.toml", &t, &["fast.toml", "particle 0", "< 1"]);
}

#[test]
fn no_particles() {
    let t = GOOD[..GOOD.find("[[particles]]").unwrap()].to_string();
    assert!(matches!(load(&t), Err(SceneError::NoParticles { .. })));
    binary_rejects("empty.toml", &t, &["empty.toml", "no particles"]);
    assert!(matches!(load(&format!("particles = []\n{t}")), Err(SceneError::NoParticles { .. })));
}

#[test]
fn unknown_key() {
    let t = with("nu = 1.0", "nu = 1.0\nmass = 2.0");
    assert!(matches!(load(&t), Err(SceneError::UnknownKey { at }) if at.key.as_deref() == Some("mass")));
    binary_rejects("key.toml", &t, &["key.toml", "particle 0", "`mass`", "unknown key"]);
    let t = with("h = 0.9", "h = 0.9\nsmoothing = 1");
    assert!(matches!(load(&t), Err(SceneError::UnknownKey { .. })));
}

#[test]
fn unknown_eos_kind() {
    let t = with("kind = \"conformal\"", "kind = \"bag\"");
    assert!(matches!(load(&t), Err(SceneError::UnknownEos { .. })));
    binary_rejects("eos.toml", &t, &["eos.toml", "`bag`"]);
}

#[test]
fn malformed_file() {
    let t = "tau0 = = 1\n";
    assert!(matches!(load(t), Err(SceneError::Malformed { .. })));
    binary_rejects("malformed.toml", t, &["malformed.toml", "malformed"]);
    assert!(matches!(Scene::from_json_str("{\"tau0\": ", "x.json"), Err(SceneError::Malformed { .. })));
}

/// A scene file's format comes from its name: `.txt` and `.dat` (in any case) are columns,
/// `.json` or a text that starts with `{` is JSON, anything else TOML; each reading of one
/// scene gives the same scene, and a columns text under a TOML name is a TOML error.
#[test]
fn a_scene_file_is_read_by_its_name() {
    let columns =
        "# tau0 = 1.3\n# h = 0.9\n# eos = conformal\n# kappa = 2.5\n# columns: x y vx vy nu\n0.1 -0.2 0.3 0.1 1.0\n";
    let want = derivcheck::model::columns::from_columns_str(columns, "c.txt").unwrap();
    let at = |name: &str, text: &str| Scene::load(&write(name, text));
    for name in ["c.txt", "c.dat", "c.DAT", "c.Txt"] {
        assert_eq!(at(name, columns).unwrap(), want, "{name}");
    }
    assert!(matches!(at("c.toml", columns), Err(SceneError::Malformed { .. })));
    let json = as_json(&want.to_toml());
    for name in ["c.json", "c.JSON", "c.scene"] {
        assert_eq!(at(name, &json).unwrap(), want, "{name}");
    }
    assert_eq!(at("c.toml", &want.to_toml()).unwrap(), want);
}

#[test]
fn missing_file() {
    let p = std::env::temp_dir().join("derivcheck-no-such-scene.toml");
    assert!(matches!(Scene::load(&p), Err(SceneError::Unreadable { .. })));
    let (code, _, err) = run(&["eval", "--scene", p.to_str().unwrap(), "--at", "1,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("derivcheck-no-such-scene.toml"), "{err}");
}

#[test]
fn missing_key_and_wrong_type() {
    let t = with("vy = 0.1\n", "");
    assert!(matches!(load(&t), Err(SceneError::MissingKey { at }) if at.key.as_deref() == Some("vy")));
    let t = with("vy = 0.1", "vy = \"fast\"");
    assert!(matches!(load(&t), Err(SceneError::WrongType { .. })));
    // Types are read first, then the scene's value rules (finite first, in one place): a
    // wrong type is named before a non-finite value elsewhere, and a non-finite value is
    // named as such when the generic reading reads the file (the typed one failed on an
    // integer after it).
    let t2 = t.replacen("x = 0.1", "x = nan", 1);
    assert!(
        matches!(load(&t2), Err(SceneError::WrongType { at, .. }) if at.key.as_deref() == Some("vy")),
        "{:?}",
        load(&t2)
    );
    let t3 = with("vy = 0.1", "vy = 0").replacen("x = 0.1", "x = nan", 1);
    assert!(
        matches!(load(&t3), Err(SceneError::NonFinite { at }) if at.key.as_deref() == Some("x")),
        "{:?}",
        load(&t3)
    );
    // Named at its key, past integers (TOML's `1` is a number too), in TOML and in JSON.
    let t = t.replacen("tau0 = 1.3", "tau0 = 2", 1).replacen("x = 0.1", "x = 1", 1);
    let wrong_at_vy = |r: Result<Scene, SceneError>| matches!(r, Err(SceneError::WrongType { at, .. }) if at.key.as_deref() == Some("vy") && at.particle == Some(0));
    assert!(wrong_at_vy(load(&t)), "{:?}", load(&t));
    let json = as_json(&t);
    assert!(json.contains("\"x\":1,") && wrong_at_vy(Scene::from_json_str(&json, "s.json")), "{json}");
}

#[test]
fn malformed_point() {
    for bad in ["1,2", "a,b,c", "1,2,3,4", "0,0,0", "-1,0,0", "nan,0,0", "1,inf,0", ""] {
        assert!(parse_point(bad).is_err(), "{bad}");
        let (code, _, err) = run(&["eval", "--scene", write("good.toml", GOOD).to_str().unwrap(), "--at", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("malformed point"), "{err}");
    }
}

/// Every way to differentiate (the `--method` values).
fn every_method() -> &'static [Method] {
    <Method as clap::ValueEnum>::value_variants()
}

/// A TOML scene's text as JSON.
fn as_json(toml_text: &str) -> String {
    serde_json::to_string(&toml::from_str::<toml::Value>(toml_text).unwrap()).unwrap()
}

/// The error of a path; finite differences name it as the domain error of a point they evaluate.
fn domain_error<T: std::fmt::Debug>(r: Result<T, FieldError>) -> FieldError {
    match r {
        Err(FieldError::FdDomain(e)) => *e,
        other => other.unwrap_err(),
    }
}

/// The library refuses a non-finite point too, whichever coordinate it is, on every path
/// (the binary refuses it earlier, as a malformed point).
#[test]
fn a_point_with_one_coordinate_not_finite_is_refused() {
    let s = load(GOOD).unwrap();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for at in [[bad, 0.1, -0.2], [1.3, bad, -0.2], [1.3, 0.1, bad]] {
            assert!(matches!(fields(&s, at[0], at[1], at[2]), Err(FieldError::PointNotFinite)), "{at:?}");
            for &m in every_method() {
                let e = domain_error(m.gradients(&s, at));
                assert!(matches!(e, FieldError::PointNotFinite), "{} {at:?}: {e:?}", m.name());
            }
        }
    }
}

/// GOOD with its particle's `key` set to `value` (added where GOOD leaves it out).
fn with_particle_key(key: &str, value: &str) -> String {
    let kept: String = GOOD.lines().filter(|l| !l.starts_with(&format!("{key} ="))).map(|l| format!("{l}\n")).collect();
    format!("{kept}{key} = {value}\n")
}

/// Every number of a particle is at most 1e150 in magnitude (beyond it, products of two
/// overflow): 1e150 itself is accepted, ±1e151 is out of range, named by particle and key,
/// before any other check of it (a speed of 1e151 is not called superluminal). The positive
/// scales ν and s/σ are at least 1e-150 (1e-150 itself accepted).
#[test]
fn a_particle_number_beyond_1e150_is_out_of_range() {
    let keys = ["x", "y", "vx", "vy", "ax", "ay", "nu", "s_over_sigma", "s_over_sigma_rate"];
    let cases = keys
        .iter()
        .flat_map(|k| [(*k, "1e151", "at most 1e150"), (*k, "-1e151", "at most 1e150")])
        .chain(["nu", "s_over_sigma"].map(|k| (k, "1e-151", "[1e-150, 1e150]")));
    for (key, value, range_says) in cases {
        match load(&with_particle_key(key, value)) {
            Err(SceneError::OutOfRange { at, range, .. }) => {
                assert_eq!((at.particle, at.key.as_deref()), (Some(0), Some(key)), "{key} = {value}");
                assert!(range.contains(range_says), "{key} = {value}: {range}");
            }
            other => panic!("{key} = {value}: {other:?}"),
        }
    }
    for (key, value) in [
        ("x", "1e150"),
        ("nu", "1e150"),
        ("ax", "1e150"),
        ("s_over_sigma_rate", "1e150"),
        ("nu", "1e-150"),
        ("s_over_sigma", "1e-150"),
    ] {
        assert!(load(&with_particle_key(key, value)).is_ok(), "{key} = {value}");
    }
}

#[test]
fn point_outside_every_kernel() {
    let s = load(GOOD).unwrap();
    assert!(matches!(fields(&s, 1.3, 5.0, 5.0), Err(FieldError::OutsideSupport { .. })));
    let (code, _, err) = run(&["eval", "--scene", write("good.toml", GOOD).to_str().unwrap(), "--at", "1.3,5,5"]);
    assert_eq!(code, 2);
    assert!(err.contains("outside every kernel"), "{err}");
}

#[test]
fn vtilde_reaching_one() {
    // Six particles at speed 0.95 on a ring of radius 0.9h: at the centre the SPH sum
    // Σ ν|v|W/σ_i is 0.95 · 6 W(0.9)/σ_i ≈ 1.107 (the partition of unity exceeds 1 there).
    let h = 0.9;
    let mut t = String::from("tau0 = 1.3\nh = 0.9\n[eos]\nkind = \"conformal\"\nkappa = 2.5\n");
    for k in 0..6 {
        let a = k as f64 * std::f64::consts::PI / 3.0;
        t += &format!(
            "[[particles]]\nx = {}\ny = {}\nvx = 0.95\nvy = 0.0\nnu = 1.0\n",
            0.9 * h * a.cos(),
            0.9 * h * a.sin()
        );
    }
    let s = load(&t).unwrap();
    assert!(matches!(fields(&s, 1.3, 0.0, 0.0), Err(FieldError::VtildeNotSubluminal { vtilde, .. }) if vtilde > 1.1));
    let (code, _, err) = run(&["eval", "--scene", write("vt.toml", &t).to_str().unwrap(), "--at", "1.3,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("vtilde"), "{err}");
}

/// ṽ = 1 exactly is not subluminal either: on the ring above with the speed tuned ulp by ulp
/// until the analytic path's ṽ rounds to exactly 1, that path names ṽ (not γ = ∞ after it).
#[test]
fn vtilde_exactly_one_is_named_as_vtilde() {
    let h = 0.9;
    let ring = |speed: f64| {
        let ps = (0..6)
            .map(|k| {
                let a = k as f64 * std::f64::consts::PI / 3.0;
                derivcheck::model::Particle::new([0.9 * h * a.cos(), 0.9 * h * a.sin()], [speed, 0.0], 1.0)
            })
            .collect();
        Scene::new(1.3, h, derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 2.5 }), ps).unwrap()
    };
    let at = [1.3, 0.0, 0.0];
    let vtilde = |speed: f64| match derivcheck::diff::analytic::gradients(&ring(speed), at) {
        Ok(g) => Ok(g.result.values[4]),
        Err(FieldError::VtildeNotSubluminal { vtilde, .. }) => Err(vtilde),
        Err(e) => panic!("at speed {speed}: {e}"),
    };
    // ṽ is linear in the speed and its rounding monotone: bisect on the bits for the
    // slowest ring that is not subluminal.
    let (mut lo, mut hi) = (0.5f64.to_bits(), 0.99f64.to_bits());
    assert!(vtilde(f64::from_bits(lo)).is_ok() && vtilde(f64::from_bits(hi)).is_err());
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if vtilde(f64::from_bits(mid)).is_ok() { lo = mid } else { hi = mid }
    }
    assert_eq!(vtilde(f64::from_bits(hi)), Err(1.0), "below: {:?}", vtilde(f64::from_bits(lo)));
}

/// A gradient that overflows while every value is finite (h = 1e-150, ν = 1: W ~ 1e299, ∇W
/// ~ 1e449) is named by the quantity that is not finite — a derivative part, never a field
/// value that is fine.
#[test]
fn an_overflowing_gradient_is_named_by_its_part() {
    let p = derivcheck::model::Particle::new([0.0, 0.0], [0.3, 0.1], 1.0);
    let h = 1e-150;
    let scene =
        Scene::new(1.3, h, derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 2.5 }), vec![p])
            .unwrap();
    let at = [1.3, 0.5 * h, 0.25 * h];
    let f = fields(&scene, at[0], at[1], at[2]).unwrap();
    assert!(f.to_array().iter().all(|x| x.is_finite()), "{f:?}");
    match derivcheck::diff::analytic::gradients(&scene, at) {
        Err(FieldError::NotFinite { what, .. }) => {
            assert!(what.starts_with("d_") || what.starts_with("the error bound of d_"), "{what}")
        }
        other => panic!("{other:?}"),
    }
}

/// The kernel W is a function of its bracket only: a subscript or a power on it, alone or
/// together, is refused where it stands.
#[test]
fn a_function_with_scripts_is_refused() {
    let nt = crate::common::notation();
    for src in ["W_i(|\\mathbf{r}|)", "W^2(|\\mathbf{r}|)", "W_i^2(|\\mathbf{r}|)"] {
        let toks = derivcheck::read::lex::lex(src, 0).unwrap();
        let e = derivcheck::read::parse::parse_side(&toks, src, &nt, None, &[]).expect_err(src);
        assert!(e.message.contains("the function `W` takes no scripts"), "{src}: {}", e.message);
        assert_eq!(e.span.start, 0, "{src}");
    }
}

/// Scales each within the accepted range whose product is not: ν = s/σ = 1e-150 and h = 1e15
/// (W ≈ 1e-31) make s* = Σ ν (s/σ) W round to 0 while σ* does not. Every path names s not
/// positive, at the particle and beside it, and the binary says so; none goes on to T = 0
/// or a NaN.
#[test]
fn an_entropy_that_underflows_to_zero_is_named() {
    let t = with("nu = 1.0", "nu = 1e-150\ns_over_sigma = 1e-150").replacen("h = 0.9", "h = 1e15", 1);
    let s = load(&t).unwrap();
    for at in [[1.3, 0.1, -0.2], [1.3, 3e14, 0.0]] {
        let r = s.particles[0].position;
        assert!(s.particles[0].nu * s.kernel().w([at[1] - r[0], at[2] - r[1]]) > 0.0);
        assert!(matches!(fields(&s, at[0], at[1], at[2]), Err(FieldError::EntropyNotPositive { .. })));
        for &m in every_method() {
            let e = domain_error(m.gradients(&s, at));
            assert!(matches!(e, FieldError::EntropyNotPositive { s, .. } if s == 0.0), "{}: {e:?}", m.name());
        }
    }
    let (code, _, err) = run(&["eval", "--scene", write("s0.toml", &t).to_str().unwrap(), "--at", "1.3,0.1,-0.2"]);
    assert_eq!(code, 2);
    assert!(!err.contains("NaN") && err.contains("s = 0 <= 0") && err.contains("T(s) is undefined"), "{err}");
}

/// Documents and notation files: each bad one is a named error with exit code 2.
#[test]
fn bad_documents_and_notations_are_named_errors() {
    let cases: [(&str, &str, &[&str], &str); 6] = [
        ("unclosed.md", "$$ s = \\gamma\n", &[], "is never closed"),
        // A `$$` left open before other displays: named where it opens, not at the last one.
        (
            "open.md",
            "$$s = s \\tag{1}$$\n\n$$\\epsilon = 3 P\n\nText.\n\n$$s = s \\tag{2}$$\n\n$$s = s \\tag{3}$$\n",
            &[],
            "line 3, column 1: `$$` is not closed before the blank line at line 4",
        ),
        ("premise.md", "<!-- derivcheck: premise = fluffy -->\n$$s = s \\tag{1}$$\n", &[], "unknown premise `fluffy`"),
        ("twice.md", "$$s = s \\tag{1}$$ $$s = s \\tag{1}$$\n", &[], "numbered twice"),
        ("directive.md", "<!-- derivcheck: shrug -->\n", &[], "the only directive"),
        ("ok.md", "$$s = s \\tag{1}$$\n", &["--notation"], "malformed notation file"),
    ];
    for (name, text, extra, expect) in cases {
        let doc = write(name, text);
        let bad_notation = write(&format!("{name}.notation.toml"), "coordinates = 3\n");
        let mut args = vec!["verify".to_string(), doc.display().to_string()];
        if !extra.is_empty() {
            args.push("--notation".into());
            args.push(bad_notation.display().to_string());
        }
        let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(expect), "{name}: {err}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_derivcheck")).args(["read", "/nonexistent/doc.md"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read document"));
}

/// A JSON scene with a mistake gets the error the same mistake gets in TOML (the generic
/// reading that names errors is shared; the typed fast path only reads good files).
#[test]
fn json_and_toml_name_the_same_mistakes_alike() {
    let json = r#"{"tau0": 1.3, "h": 0.9, "eos": {"kind": "conformal", "kappa": 2.5},
                   "particles": [{"x": 0.1, "y": -0.2, "vx": 0.3, "vy": 0.1, "nu": 1.0}]}"#;
    let cases = [
        (("kind = \"conformal\"", "kind = \"bag\""), ("\"conformal\"", "\"bag\"")),
        (("vy = 0.1\n", "vy = 0.1\ncolor = 1\n"), ("\"vy\": 0.1", "\"vy\": 0.1, \"color\": 1")),
        (("vy = 0.1\n", ""), (", \"vy\": 0.1", "")),
        (("vy = 0.1", "vy = \"fast\""), ("\"vy\": 0.1", "\"vy\": \"fast\"")),
        (("kind = \"conformal\"", "kind = 3"), ("\"conformal\"", "3")),
        (("nu = 1.0", "nu = -1.0"), ("\"nu\": 1.0", "\"nu\": -1.0")),
    ];
    for ((tf, tt), (jf, jt)) in cases {
        let t = Scene::from_toml_str(&with(tf, tt), "scene").unwrap_err().to_string();
        let j = Scene::from_json_str(&json.replace(jf, jt), "scene").unwrap_err().to_string();
        assert_eq!(j, t, "{tt:?}");
    }
}

/// A parser's message keeps its location and description but never echoes the file's lines
/// (they may hold any text).
#[test]
fn a_malformed_file_is_not_echoed() {
    let e = load("tau0 = 1.3\nh = = secret_word\n").unwrap_err().to_string();
    assert!(!e.contains("secret_word"), "{e}");
    assert!(e.contains("line 2"), "{e}");
}

/// The parser's description stays; only the echoed source lines go, `|` in them or not.
#[test]
fn a_malformed_file_keeps_the_parsers_description() {
    let e = load("\"a|b\" = 1\n\"a|b\" = 2\n").unwrap_err().to_string();
    assert!(e.contains("duplicate key"), "{e}");
}

/// The columns format names each required column that its `# columns:` line leaves out.
#[test]
fn a_columns_file_without_a_required_column_is_named() {
    let head = "# tau0 = 1.3\n# h = 0.9\n# eos = conformal\n# kappa = 2.5\n";
    let read = |cols: &str, row: &str| {
        derivcheck::model::columns::from_columns_str(&format!("{head}# columns: {cols}\n{row}\n"), "c.txt")
    };
    assert_eq!(read("x y vx vy nu", "0.1 -0.2 0.3 0.1 1.0").unwrap(), load(GOOD).unwrap());
    for (cols, row, missing) in [("x y vx vy", "0.1 -0.2 0.3 0.1", "nu"), ("y vx vy nu", "-0.2 0.3 0.1 1", "x")] {
        let e = read(cols, row).unwrap_err().to_string();
        assert!(e.contains(&format!("the required column `{missing}` is missing")), "{e}");
    }
}

/// A columns row too short is named at the column after its end, one too long at its extra
/// value, a word at the word (columns count from 1).
#[test]
fn a_columns_row_of_the_wrong_length_is_named_where_it_goes_wrong() {
    let head = "# tau0 = 1.3\n# h = 0.9\n# eos = conformal\n# kappa = 2.5\n# columns: x y vx vy nu\n";
    let read = |row: &str| {
        derivcheck::model::columns::from_columns_str(&format!("{head}0.1 -0.2 0.3 0.1 1.0\n{row}\n"), "c.txt")
            .unwrap_err()
            .to_string()
    };
    let short = read("0.1 -0.2 0.3 0.1");
    assert!(short.contains("line 7, column 17:") && short.contains("4 of the 5 columns named"), "{short}");
    let long = read("0.1 -0.2 0.3 0.1 1.0 7");
    assert!(long.contains("line 7, column 22:") && long.contains("more than the 5 columns named"), "{long}");
    let word = read("0.1 -0.2 fast 0.1 1.0");
    assert!(word.contains("line 7, column 10:") && word.contains("`fast` is not a number (column `vx`)"), "{word}");
    // A header line's column counts the spaces after `#`.
    let e = derivcheck::model::columns::from_columns_str(
        "# tau0 = 1.3\n# h = 0.9\n# eos = conformal\n# kappa = 2.5\n#   columns: x y vx vy nu mass\n",
        "c.txt",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("line 5, column 5:") && e.contains("unknown column `mass`"), "{e}");
    let inf = read("0.1 -0.2 0.3 inf 1.0");
    assert!(inf.contains("line 7, column 14:") && inf.contains("column `vy` is not finite"), "{inf}");
}

/// A notation file may only declare what derivcheck knows: each unknown entry is named.
#[test]
fn a_notation_declaring_the_unknown_is_named() {
    use derivcheck::read::Notation;
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/derivations/base.toml")).unwrap();
    assert!(Notation::parse(&text, "n.toml").is_ok());
    for (from, to, expect) in [
        ("\"T/s\" = \"eos\"", "\"T/s\" = \"table\"", "unknown variant `table`, expected `eos`"),
        ("\"T/s\" = \"eos\"", "\"T/v\" = \"eos\"", "only \"T/s\" is known"),
        ("\"W\" = \"kernel\"", "\"W\" = \"spline\"", "unknown variant `spline`, expected one of `kernel`, `ln`, `exp`"),
        ("kind = \"metric\"", "kind = \"metrik\"", "unknown variant `metrik`"),
        ("[eos.kinds.conformal]", "[eos.kinds.stiff]", "eos.kinds.stiff: unknown EOS kind"),
        ("'\\kappa' = \"kappa\"", "'\\kappa' = \"kapa\"", "`kapa` is not a parameter of conformal"),
        ("particle = ['a', 'b']", "particle = ['a', 'bb']", "indices.particle: `bb` is not one letter"),
        ("latex = 'P \\equiv", "latex = 'P \\equi", "definitions:"),
        // A definition may not take a field's or a tensor's name (mutant define.rs `&&` → `||`).
        ("latex = 'P \\equiv", "latex = 'T \\equiv", "`T` is already a field in the notation"),
        (
            "latex = 'P \\equiv",
            "latex = 'g_{\\mu\\nu} \\equiv",
            "`g` is a tensor of the notation; a tensor is not defined in the text",
        ),
        ("covariant = ['D']", "covariant = ['g']", "`g` is also a tensor"),
        ("comoving = ['D']", "comoving = ['\\mathcal{D}']", "flow.comoving: `\\mathcal{D}` is not one Latin letter"),
        // A flow premise's variables and a flow field's name (mutants of `validate`, pass 17).
        (
            "evolves = [\"T\", \"u\", \"density\"]",
            "evolves = [\"T\", \"u\", \"pressure\"]",
            "`pressure` is not a flow variable",
        ),
        ("evolves = [\"T\", \"u\", \"density\"]", "evolves = [\"u\", \"density\"]", "a flow evolves at least T and u"),
        ("evolves = [\"T\", \"u\", \"density\"]", "evolves = [\"T\", \"density\"]", "a flow evolves at least T and u"),
        (
            "scenes = \"all\"\nprose = \"No",
            "scenes = \"all\"\nevolves = [\"T\", \"u\"]\nprose = \"No",
            "premises.general: `equations`, `evolves` and `symmetry` belong to scenes = \"flow\"",
        ),
        (
            "scenes = \"all\"\nprose = \"No",
            "scenes = \"all\"\nsymmetry = \"bjorken\"\nprose = \"No",
            "premises.general: `equations`, `evolves` and `symmetry` belong to scenes = \"flow\"",
        ),
        (
            "scenes = \"all\"\nprose = \"No",
            "scenes = \"all\"\nequations = ['T = 0']\nprose = \"No",
            "premises.general: `equations`, `evolves` and `symmetry` belong to scenes = \"flow\"",
        ),
        (
            "'\\sigma' = \"density\" }",
            "'\\sigma' = \"entropy\" }",
            "flow.fields.\"\\sigma\": `entropy` is not a flow field",
        ),
        ("'\\Pi' = \"bulk_pressure\"", "'T' = \"bulk_pressure\"", "`T` is already a field, tensor or coordinate"),
        ("'\\Pi' = \"bulk_pressure\"", "'g' = \"bulk_pressure\"", "`g` is already a field, tensor or coordinate"),
        ("'\\Pi' = \"bulk_pressure\"", "'x' = \"bulk_pressure\"", "`x` is already a field, tensor or coordinate"),
    ] {
        assert!(text.contains(from), "{from}");
        let e = Notation::parse(&text.replacen(from, to, 1), "n.toml").unwrap_err().to_string();
        assert!(e.contains(expect) && e.contains("n.toml"), "{to}: {e}");
    }
    // A flow constant is drawn log-uniformly in [lo, hi]: 0 < lo <= hi, both finite (pass 17).
    let zeta = "'\\zeta' = [0.05, 0.5]";
    assert!(text.contains(zeta));
    for range in ["[0.0, 0.5]", "[-0.1, 0.5]", "[0.5, 0.1]", "[0.05, inf]", "[nan, 0.5]", "[inf, inf]"] {
        let e = Notation::parse(&text.replacen(zeta, &format!("'\\zeta' = {range}"), 1), "n.toml").unwrap_err();
        assert!(e.to_string().contains("is not 0 < lo <= hi"), "{range}: {e}");
    }
    assert!(Notation::parse(&text.replacen(zeta, "'\\zeta' = [0.5, 0.5]", 1), "n.toml").is_ok());
}

/// A particle at rest for good adds exactly nothing to ṽ, even where its own density σ_i
/// underflows to 0 (ν_i = 1e-150, h = 1e100: ν_i W(0) ~ 1e-351) so that its ν W |v| / σ_i
/// would be 0/0: the field point between it and a moving particle (2.5 h apart, so neither
/// is in the other's support) has the moving particle's ṽ on every path.
#[test]
fn a_particle_at_rest_with_an_underflowing_own_density_adds_nothing() {
    use derivcheck::model::{Conformal, Eos, Particle};
    let h = 1e100;
    let resting = Particle::new([0.0, 0.0], [0.0, 0.0], 1e-150);
    let moving = Particle::new([2.5 * h, 0.0], [0.3, 0.0], 1.0);
    let eos = Eos::Conformal(Conformal { kappa: 2.5 });
    let scene = Scene::new(1.3, h, eos, vec![resting, moving]).unwrap();
    let alone = Scene::new(1.3, h, eos, vec![moving]).unwrap();
    let at = [1.3, 1.25 * h, 0.0];
    assert_eq!(derivcheck::model::own_density(&scene, 0, 1.3), 0.0, "σ_i must underflow for this test");
    let f = fields(&scene, at[0], at[1], at[2]).unwrap();
    let expected = fields(&alone, at[0], at[1], at[2]).unwrap();
    assert!(f.vtilde > 0.0 && f.vtilde.is_finite(), "{f:?}");
    assert_eq!(f.to_array(), expected.to_array());
    let dual = derivcheck::diff::dual::gradients(&scene, at).unwrap();
    assert_eq!(dual, derivcheck::diff::dual::gradients(&alone, at).unwrap());
    // The analytic path's error bounds leave f64 at this h (its ∂W sensitivities go as h⁻⁴):
    // it refuses by name rather than give a value.
    match derivcheck::diff::analytic::gradients(&scene, at) {
        Ok(a) => assert_eq!(a.result, derivcheck::diff::analytic::gradients(&alone, at).unwrap().result),
        Err(e) => assert!(matches!(e, FieldError::NotFinite { .. }), "{e:?}"),
    }
}

/// The fields and their gradients are homogeneous in the scene's unit of length: with every
/// position and h times L = 2^k (exact in binary), at τ0 and for ideal particles at constant
/// velocity, σ*, s*, s are L⁻² times themselves and their gradients L⁻³ times (∂τ of s
/// aside: s = s*/(τγ) has a τ that is not scaled); ṽ and γ are unchanged, their gradients
/// L⁻¹ times. Exactly, wherever those numbers are normal f64 (|k| ≤ 320 keeps ∂σ* within
/// 2^±1000): so no intermediate may underflow or overflow on the way. The dual path dropped
/// ṽ's gradient from h ~ 1e65 (the quotient rule's σ_i² underflowed) and returned 0 for it
/// below h ~ 1e-77 (σ_i² overflowed); the analytic path lost digits from h ~ 1e78 (∇W
/// formed as (W'/q h²) d, subnormal). T = T(s) is a cube root, exact only to pow's rounding.
#[test]
fn fields_are_homogeneous_in_the_unit_of_length_across_f64s_range() {
    use derivcheck::model::random::{SceneOptions, random_scene, rng};
    use derivcheck::model::{FIELD_NAMES, Particle};
    use rand::RngExt;
    let mut r = rng(61);
    let (mut dual_compared, mut analytic_compared) = (0, 0);
    for _ in 0..6 {
        let random = random_scene(&mut r, SceneOptions { max_particles: 12, bulk: false, max_speed: 0.95 });
        let ps: Vec<Particle> = random.particles.iter().map(|p| Particle::new(p.position, p.velocity, p.nu)).collect();
        let at_unit = |l: f64| {
            let ps = ps.iter().map(|p| Particle::new(p.position.map(|x| x * l), p.velocity, p.nu)).collect();
            Scene::new(random.tau0, random.h * l, random.eos, ps).unwrap()
        };
        let base = at_unit(1.0);
        let points: Vec<[f64; 3]> = (0..4)
            .map(|_| {
                let q = ps[r.random_range(0..ps.len())].position;
                [random.tau0, q[0] + r.random_range(-0.5..0.5) * random.h, q[1] + r.random_range(-0.5..0.5) * random.h]
            })
            .collect();
        for k in [-320, -300, -260, -230, -100, 100, 230, 260, 270, 300, 320] {
            let l = 2f64.powi(k);
            let scaled = at_unit(l);
            for p in &points {
                let q = [p[0], p[1] * l, p[2] * l];
                // Degrees of (value, ∂τ, ∂x, ∂y) per field s, s*, σ*, ṽ, γ (FIELD_NAMES 1..6);
                // None where it is not homogeneous.
                let (l2, l3) = (l.powi(-2), l.powi(-3));
                let s_degrees = [Some(l2), None, Some(l3), Some(l3)];
                let density = [Some(l2), Some(l3), Some(l3), Some(l3)];
                let unitless = [Some(1.0), Some(1.0 / l), Some(1.0 / l), Some(1.0 / l)];
                let degrees = [s_degrees, density, density, unitless, unitless];
                let same = |a: &derivcheck::diff::FieldGradients, b: &derivcheck::diff::FieldGradients, what: &str| {
                    for (f, deg) in (1..6).zip(degrees) {
                        let (x, y) = (
                            [a.values[f], a.grads[f][0], a.grads[f][1], a.grads[f][2]],
                            [b.values[f], b.grads[f][0], b.grads[f][1], b.grads[f][2]],
                        );
                        for c in 0..4 {
                            if let Some(d) = deg[c] {
                                assert_eq!(y[c], x[c] * d, "{what}: {} part {c} at 2^{k}, {p:?}", FIELD_NAMES[f]);
                            }
                        }
                    }
                };
                if let (Ok(a), Ok(b)) =
                    (derivcheck::diff::dual::gradients(&base, *p), derivcheck::diff::dual::gradients(&scaled, q))
                {
                    same(&a, &b, "dual");
                    dual_compared += 1;
                }
                if let Ok(a) = derivcheck::diff::analytic::gradients(&base, *p) {
                    match derivcheck::diff::analytic::gradients(&scaled, q) {
                        Ok(b) => {
                            same(&a.result, &b.result, "analytic");
                            analytic_compared += 1;
                        }
                        Err(e) => assert!(matches!(e, FieldError::NotFinite { .. }) && k.abs() > 230, "2^{k}: {e:?}"),
                    }
                }
            }
        }
    }
    // Every point of every scale on the dual path; on the analytic path, every point of the
    // scales up to 2^±230 (~1e±69) and of 2^260 (~1e78), where the old ∇W lost digits.
    assert_eq!(dual_compared, 6 * 4 * 11);
    assert!(analytic_compared >= 6 * 4 * 5, "{analytic_compared}");
}

/// A row whose `=` sits inside a group left open is named by the group's column, not called
/// a row without `=` (a new user's report).
#[test]
fn an_unclosed_group_is_named_where_it_opens() {
    for (row, column) in [("\\frac{T}{\\tau = 0", 9), ("\\partial_{\\mu T = 0", 10), ("\\left( T = 0", 1)] {
        let r = crate::common::verify_text(&format!("$${row} \\tag{{u}}$$\n"), 1, 2);
        let why = r.equation("u").unwrap().reason.clone().unwrap_or_default();
        assert!(
            why.contains("is not closed in this row") && why.contains(&format!("column {}", column + 2)),
            "{row}: {why}"
        );
    }
    // A row with no `=` at all keeps its own message.
    let r = crate::common::verify_text("$$T + s \\tag{u}$$\n", 1, 2);
    assert!(r.equation("u").unwrap().reason.clone().unwrap_or_default().contains("a row with no `=`"));
}
