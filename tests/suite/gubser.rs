//! SPH against Gubser flow: the closed form itself solves ideal hydrodynamics, the SPH
//! weights reproduce τγs, T converges at second order as the spacing shrinks, a larger h/Δ
//! lowers the gradient's error once the spacing is fine, and the three derivative paths
//! agree on a Gubser scene as on random ones. The study over several τ0: at τ0 = 1 it is the
//! single-time study, Eq. 317's printed form is τ0 times the truth, and bad times are named.

use derivcheck::diff::agreement::check_point;
use derivcheck::diff::dual;
use derivcheck::model::OwnDensities;
use derivcheck::model::gubser::Gubser;
use derivcheck::study::gubser::{
    ERRATA_H_RATIO, ERRATA_SPACING, HALF_WIDTH, checked_points, errata, gradient_error, order, printed_against_truth,
    run,
};
use num_dual::{DualNum, DualSVec64};

const EPS: f64 = f64::EPSILON;

/// ∂_μ(τ s u^μ) = ∂τ(τsγ) + ∂x(τsγv_x) + ∂y(τsγv_y): the entropy current is conserved, for
/// the standard q = 1 and for another q (where factors of q that are 1 at q = 1 count).
#[test]
fn the_closed_form_conserves_entropy() {
    for q in [1.0, 0.7] {
        entropy_is_conserved(Gubser { q, ..Gubser::default() });
    }
}

fn entropy_is_conserved(g: Gubser) {
    let mut worst = 0.0f64;
    let mut scale_seen = 0.0f64;
    for i in 0..20 {
        for j in 0..20 {
            let p = [0.4 + 0.09 * i as f64, -1.9 + 0.2 * j as f64, 0.7 - 0.07 * j as f64];
            let [t, x, y] = [0, 1, 2].map(|k| DualSVec64::<3>::from_re(p[k]).derivative(k));
            let v = g.velocity(t, x, y);
            let gamma = (-(v[0] * v[0] + v[1] * v[1]) + 1.0).sqrt().recip();
            let a = t * g.entropy(t, x, y) * gamma;
            let (bx, by) = (a * v[0], a * v[1]);
            let part = |d: &DualSVec64<3>, k: usize| d.eps.unwrap_generic(nalgebra::U3, nalgebra::U1)[k];
            let terms = [part(&a, 0), part(&bx, 1), part(&by, 2)];
            let residual: f64 = terms.iter().sum();
            let scale: f64 = terms.iter().map(|x| x.abs()).sum();
            worst = worst.max(residual.abs() / scale);
            scale_seen = scale_seen.max(scale);
        }
    }
    // Rounding of a few dozen operations per term: 64 ε of their magnitudes, as elsewhere.
    assert!(worst <= 64.0 * EPS, "q = {}: {worst:e}", g.q);
    // And not a bound far above what happens: the residual is rounding, not exactly zero.
    assert!(worst > 0.1 * EPS, "q = {}: {worst:e}", g.q);
    assert!(scale_seen > 1.0);
}

/// σ* at the particles approximates τγs to the interpolation error, which falls at second
/// order with the spacing.
#[test]
fn the_weights_reproduce_tau_gamma_s() {
    let g = Gubser::default();
    let err = |spacing: f64| {
        let scene = g.scene(spacing, 1.3, HALF_WIDTH).unwrap();
        let mut worst = 0.0f64;
        for p in checked_points(&scene) {
            let f = derivcheck::model::fields(&scene, p[0], p[1], p[2]).unwrap();
            let v = g.velocity(p[0], p[1], p[2]);
            let want = p[0] * g.entropy(p[0], p[1], p[2]) / (1.0 - v[0] * v[0] - v[1] * v[1]).sqrt();
            worst = worst.max((f.sigma_star - want).abs() / want);
        }
        worst
    };
    let (coarse, fine) = (err(0.1), err(0.05));
    assert!(coarse < 2e-2 && fine < coarse, "{coarse:e} {fine:e}");
    assert!(order(coarse, fine, 0.1, 0.05) >= 1.7, "{coarse:e} {fine:e}");
}

/// The largest relative error of T at the checked particles.
fn t_error(g: &Gubser, spacing: f64, h_ratio: f64) -> f64 {
    let scene = g.scene(spacing, h_ratio, HALF_WIDTH).unwrap();
    checked_points(&scene)
        .iter()
        .map(|&p| {
            let f = derivcheck::model::fields(&scene, p[0], p[1], p[2]).unwrap();
            let (t, _) = g.temperature_gradient(p);
            (f.T - t).abs() / t
        })
        .fold(0.0, f64::max)
}

#[test]
fn temperature_converges_at_second_order() {
    let g = Gubser::default();
    let (e1, e2) = (t_error(&g, 0.1, 1.3), t_error(&g, 0.05, 1.3));
    // Measured 3.6e-3 and 9.4e-4: order 1.94.
    assert!(order(e1, e2, 0.1, 0.05) >= 1.7, "{e1:e} {e2:e}");
}

/// The gradient's error at the fine spacing falls from h/Δ = 1.3 to 2.0 (its discrete-sum
/// part, set by h/Δ, dominates there; at Δ = 0.05 the smoothing part already dominates and
/// the error grows instead, 6.2e-3 → 7.9e-3, as `derivcheck gubser` shows).
#[test]
fn a_larger_h_over_spacing_lowers_the_gradient_error_at_fine_spacing() {
    let g = Gubser::default();
    let err = |h_ratio: f64| {
        let scene = g.scene(0.025, h_ratio, HALF_WIDTH).unwrap();
        let cache = OwnDensities::dual(&scene, scene.tau0);
        checked_points(&scene)
            .iter()
            .step_by(3)
            .map(|&p| {
                let d = dual::gradients_with(&scene, p, Some(&cache)).unwrap();
                gradient_error(d.grads[0], g.temperature_gradient(p).1)
            })
            .fold(0.0, f64::max)
    };
    let (e13, e20) = (err(1.3), err(2.0));
    assert!(e20 < 0.5 * e13, "{e13:e} {e20:e}");
}

#[test]
fn the_three_paths_agree_on_a_gubser_scene() {
    let g = Gubser::default();
    let scene = g.scene(0.1, 1.3, HALF_WIDTH).unwrap();
    for p in checked_points(&scene).iter().step_by(11) {
        assert_eq!(check_point(&scene, *p).unwrap(), vec![], "at {p:?}");
    }
}

/// The errata measured against SPH's own error: a sign slip in ∂τT costs more than SPH does;
/// Eq. 317's missing 1/τ costs nothing on these particles, which sit at τ0 = 1.
#[test]
fn which_errata_matter_on_a_gubser_scene() {
    let g = Gubser::default();
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::{fresh_samples, verify_programs};
    let programs = crate::common::defaults();
    let report = verify_programs(&programs, &Samples::random(3, 12, 4), &fresh_samples(3, 12));
    let rows = derivcheck::study::gubser::errata(&g, 0.1, 1.3, &programs, &report, 3);
    let row = |id: &str| rows.iter().find(|r| r.id == id).unwrap_or_else(|| panic!("no row for {id}"));
    assert!(row("315").printed_error > 5.0 * row("315").sph_error, "{:?}", row("315"));
    assert_eq!(row("317").printed_error, 0.0);
    assert!(row("307").printed_error > 0.1 && row("307").sph_error < 0.1, "{:?}", row("307"));
}

#[test]
fn the_gubser_command_has_the_promised_json_shape() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["gubser", "--spacing", "0.1", "--h-ratio", "1.3", "--tau0", "1", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["runs"][0];
    assert!(v["q"].is_f64() && v["errata"][0]["tau0"].is_f64(), "{v}");
    for key in ["tau0", "spacing", "h_ratio", "h", "particles", "checked"] {
        assert!(r[key].is_number(), "{key}: {r}");
    }
    for m in ["analytic", "dual", "fd"] {
        assert!(r["grad"][m]["max_rel"].is_f64() && r["grad"][m]["median_rel"].is_f64(), "{r}");
    }
    assert!(r["T"]["max_rel"].as_f64().unwrap() < 1e-2 && r["normal"]["max_rel"].is_f64());
    assert!(v["errata"].as_array().is_some_and(|a| a.len() >= 8), "{}", v["errata"]);
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["gubser", "--spacing", "0,x"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

/// An exact solution's fields replace the SPH ones in a sample: each field read through it
/// is the closed form's value and derivatives, with no SPH rounding scale carried (the
/// errata study compares the printed formulas on both).
#[test]
fn a_sample_with_the_exact_fields_reads_the_exact_fields() {
    use derivcheck::eval::Sample;
    let g = Gubser::default();
    let scene = std::sync::Arc::new(g.scene(0.1, 1.3, HALF_WIDTH).unwrap());
    let pt = checked_points(&scene)[0];
    let sph = Sample::new(scene, pt).unwrap();
    let exact_fields = g.fields(pt).unwrap();
    let exact = sph.with_fields(exact_fields);
    let mut differs = false;
    for k in 0..6 {
        let (s, e) = (sph.field(k), exact.field(k));
        assert_eq!(e.v, exact_fields.values[k], "field {k}");
        assert_eq!(e.d, exact_fields.grads[k], "field {k}");
        assert_eq!(e.sd, e.d.map(f64::abs), "field {k}: an exact solution carries no rounding");
        differs |= s.v != e.v;
        assert!(s.sd.iter().zip(&s.d).any(|(sd, d)| sd > &d.abs()), "field {k}: SPH rounding is carried");
    }
    assert!(differs, "the SPH fields differ from the exact ones at spacing 0.1");
    assert_eq!(exact.point, sph.point);
}

/// The closed form's values, not only its conservation (which cannot see a constant factor):
/// at τ = 1, r = 0 the bracket is (1 + q²)², so T = T̂0 (2q/(1 + q²))^{2/3}; elsewhere Gubser's
/// energy density ε = ε̂0 (2q)^{8/3} / (τ^{4/3} [1 + 2q²(τ² + r²) + q⁴(τ² − r²)²]^{4/3}) gives
/// T = T̂0 (ε/ε̂0)^{1/4}, and v_r = 2q²τr / (1 + q²τ² + q²r²). At q ≠ 1 and τ ≠ 1, where
/// factors that are 1 at the standard setup count.
#[test]
fn the_closed_form_has_gubsers_values() {
    // The two sides round differently in a dozen operations: 8–16 ε of the value, where a
    // wrong factor or power of q or τ is a relative error of order one.
    for q in [1.0, 0.7, 1.9] {
        let g = Gubser { q, ..Gubser::default() };
        let origin = g.temperature(1.0, 0.0, 0.0);
        let expected = g.t_hat0 * (2.0 * q / (1.0 + q * q)).powf(2.0 / 3.0);
        assert!((origin - expected).abs() <= 8.0 * EPS * expected, "q = {q}: {origin} vs {expected}");
        for (tau, x, y) in [(0.6, 0.3, -0.4), (1.7, -1.1, 0.2), (2.4, 0.5, 1.3)] {
            let r2: f64 = x * x + y * y;
            let bracket = 1.0 + 2.0 * q * q * (tau * tau + r2) + q.powi(4) * (tau * tau - r2).powi(2);
            let eps_ratio = (2.0 * q).powf(8.0 / 3.0) / (tau.powf(4.0 / 3.0) * bracket.powf(4.0 / 3.0));
            let t_exact = g.t_hat0 * eps_ratio.powf(0.25);
            let t = g.temperature(tau, x, y);
            assert!((t - t_exact).abs() <= 16.0 * EPS * t_exact, "q = {q} at ({tau}, {x}, {y}): {t} vs {t_exact}");
            let v_r = 2.0 * q * q * tau * r2.sqrt() / (1.0 + q * q * tau * tau + q * q * r2);
            let v = g.velocity(tau, x, y);
            let r = r2.sqrt();
            for (c, along) in [(0, x / r), (1, y / r)] {
                assert!((v[c] - v_r * along).abs() <= 8.0 * EPS * v_r, "q = {q}: v[{c}] = {} vs {}", v[c], v_r * along);
            }
        }
    }
}

/// The six fields of the exact solution as the scene model defines them: s = κT³,
/// s* = σ* = τγs (ideal fluid), ṽ = |v|, γ = 1/sqrt(1 − v²), at a point off the axis and τ ≠ 1.
#[test]
fn the_exact_fields_are_the_scene_models() {
    let g = Gubser { q: 0.7, ..Gubser::default() };
    let (tau, x, y) = (1.6, 0.5, -0.8);
    let f = g.fields([tau, x, y]).expect("off the axis");
    let t = g.temperature(tau, x, y);
    let v = g.velocity(tau, x, y);
    let speed = v[0].hypot(v[1]);
    let gamma = 1.0 / (1.0 - speed * speed).sqrt();
    let s = g.kappa * t * t * t;
    let expected = [t, s, tau * gamma * s, tau * gamma * s, speed, gamma];
    for (k, (got, want)) in f.values.iter().zip(expected).enumerate() {
        assert!((got - want).abs() <= 8.0 * EPS * want.abs(), "{}: {got} vs {want}", derivcheck::model::FIELD_NAMES[k]);
    }
}

/// The command's JSON (a small lattice: one spacing, one h/Δ; the errata on their own scene).
fn gubser_json(tau0: &str) -> serde_json::Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
        .args(["gubser", "--spacing", "0.1", "--h-ratio", "1.3", "--tau0", tau0, "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The same f64 after a trip through the command's JSON: serde_json writes the shortest
/// digits that round-trip, but its default parser is not correctly rounded and may land one
/// ulp off, so "the same" is within one ulp (any other run differs in far more digits).
fn json_same(v: &serde_json::Value, want: f64) -> bool {
    v.as_f64().is_some_and(|x| (x - want).abs() <= EPS * want.abs())
}

/// At τ0 = 1 and the default q, `--tau0` gives the study as it was at one time: its run and
/// its errata are those of the single-time entry points on `Gubser::default()` (τ0 = 1, q = 1),
/// with the report the command makes. And a time's rows do not depend on the other
/// times asked for: τ0 = 1 among 2.5 and 1 gives the same rows again.
#[test]
fn at_tau0_1_the_command_is_the_single_time_study() {
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify_programs};
    let g = Gubser::default();
    assert_eq!((g.tau0, g.q), (1.0, 1.0), "the default is the single-time study's flow");
    let old = run(&g, 0.1, 1.3).unwrap();
    let programs = crate::common::defaults();
    let report = verify_programs(
        &programs,
        &Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE),
        &fresh_samples(DEFAULT_SEED, DEFAULT_SCENES),
    );
    let old_errata = errata(&g, ERRATA_SPACING, ERRATA_H_RATIO, &programs, &report, 2);
    assert!(old_errata.len() >= 8, "{old_errata:?}");
    let one = gubser_json("1");
    let both = gubser_json("2.5,1");
    assert_eq!(one["q"], 1.0);
    for v in [&one, &both] {
        let runs: Vec<&serde_json::Value> = v["runs"].as_array().unwrap().iter().filter(|r| r["tau0"] == 1.0).collect();
        assert_eq!(runs.len(), 1, "{v}");
        let r = runs[0];
        assert_eq!(r["particles"], old.particles);
        assert_eq!(r["checked"], old.checked);
        assert_eq!(r["h"], old.h);
        assert_eq!(r["undefined"], old.undefined);
        let stat = |s: &serde_json::Value, want: derivcheck::study::gubser::Stat| {
            assert!(
                json_same(&s["max_rel"], want.max_rel) && json_same(&s["median_rel"], want.median_rel),
                "{s} {want:?}"
            );
        };
        stat(&r["T"], old.t);
        stat(&r["normal"], old.normal);
        for (k, m) in ["analytic", "dual", "fd"].iter().enumerate() {
            stat(&r["grad"][m], old.grad[k]);
        }
        let rows: Vec<&serde_json::Value> =
            v["errata"].as_array().unwrap().iter().filter(|e| e["tau0"] == 1.0).collect();
        assert_eq!(rows.len(), old_errata.len(), "{v}");
        for (row, e) in rows.iter().zip(&old_errata) {
            assert_eq!(row["id"], e.id.as_str());
            assert_eq!(row["line"], e.line);
            assert!(json_same(&row["printed_error"], e.printed_error), "{}: {row} {e:?}", e.id);
            assert!(json_same(&row["sph_error"], e.sph_error), "{}: {row} {e:?}", e.id);
        }
    }
    // The other time is measured too, at its own τ0.
    let runs = both["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["tau0"], 2.5);
    assert_ne!(runs[0]["T"], runs[1]["T"], "τ0 = 2.5 samples another flow state");
}

/// Eq. 317 as printed, s = σ*/γ (s/σ)_i, against s = s*/(τγ) (s* = σ*, (s/σ)_i = 1 here): at
/// every particle the printed value is τ0 times the truth, to rounding. Each side is a couple
/// of roundings (s*/(τγ): a product and a quotient; σ*/γ·1: a quotient) and the test's τ0·s one
/// more, so the sides agree to a few ulps of the value: 8 ε |printed|. The same tolerance
/// rejects a factor of 1 (the printed form right), τ0² or 1/τ0 (a power of τ wrong): each
/// is a relative error of order |τ0 − 1| at these times.
#[test]
fn eq_317_as_printed_is_tau0_times_the_truth() {
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::{fresh_samples, verify_programs};
    let programs = crate::common::defaults();
    let report = verify_programs(&programs, &Samples::random(3, 12, 4), &fresh_samples(3, 12));
    for tau0 in [2.5, 0.6] {
        let g = Gubser { tau0, ..Gubser::default() };
        let rows = errata(&g, 0.1, 1.3, &programs, &report, 3);
        let row = rows.iter().find(|r| r.id == "317").expect("317 is measured");
        assert_eq!(row.tau0, tau0);
        let pairs = printed_against_truth(&g, 0.1, 1.3, &programs, "317", row.line, 3).expect("317 is a scalar chain");
        assert!(pairs.len() > 100, "{} particles", pairs.len());
        let factor_holds =
            |f: f64| pairs.iter().all(|&(truth, printed)| (printed - f * truth).abs() <= 8.0 * EPS * printed.abs());
        assert!(factor_holds(tau0), "τ0 = {tau0}: {:?}", &pairs[..3]);
        for wrong in [1.0, tau0 * tau0, 1.0 / tau0] {
            assert!(!factor_holds(wrong), "τ0 = {tau0}: the tolerance also accepts the factor {wrong}");
        }
        // The table's entry follows: max |printed − truth| / max |truth| = |τ0 − 1|, to the
        // same rounding (8 ε of τ0 |truth| at the largest point, over max |truth|).
        let want = (tau0 - 1.0).abs();
        assert!((row.printed_error - want).abs() <= 8.0 * EPS * tau0, "τ0 = {tau0}: {row:?}");
    }
}

/// Bad times and bad q: each a named error, exit code 2, nothing on stdout, no panic.
#[test]
fn bad_tau0_and_q_are_named_errors() {
    let cases: [(&[&str], &str); 12] = [
        (&["--tau0", "0"], "--tau0"),
        (&["--tau0=-1"], "--tau0"),
        (&["--tau0", "NaN"], "--tau0"),
        (&["--tau0", "inf"], "--tau0"),
        (&["--tau0", ""], "--tau0"),
        (&["--tau0", "1,"], "--tau0"),
        (&["--tau0", "1,x"], "--tau0"),
        (&["--tau0", "30"], "--tau0 30"),
        (&["--q", "0"], "--q 0"),
        (&["--q", "NaN"], "--q NaN"),
        (&["--q", "20"], "--q 20"),
        (&["--tau0", "0.05"], "--tau0 0.05"),
    ];
    for (args, needle) in cases {
        let out =
            std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck")).arg("gubser").args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle) && !err.contains("panicked"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

/// The text tables at two times: a τ0 column in both tables, each erratum at each τ0 (by
/// equation, then time), the ratio-by-τ0 table, and no time where a measured erratum is
/// missing. At one time, no ratio-by-τ0 table. The JSON's ratio is the quotient of its errors.
#[test]
fn the_text_tables_have_a_row_per_tau0() {
    let text = |tau0: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
            .args(["gubser", "--spacing", "0.1", "--h-ratio", "1.3", "--tau0", tau0])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let two = text("1,2.5");
    assert!(two.contains("at tau0 = 1, 2.5:"), "{two}");
    let header = two.lines().find(|l| l.contains("spacing") && l.contains("particles")).unwrap();
    assert!(header.split_whitespace().next() == Some("tau0"), "{header}");
    let rows: Vec<&str> = two.lines().filter(|l| l.split_whitespace().nth(1) == Some("0.1")).collect();
    assert_eq!(rows.iter().map(|l| l.split_whitespace().next().unwrap()).collect::<Vec<_>>(), ["1", "2.5"]);
    let errata: Vec<(&str, &str)> = two
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() > 6 && w[0].len() == 3 && w[0].parse::<u32>().is_ok()).then(|| (w[0], w[1]))
        })
        .collect();
    let i317 = errata.iter().position(|r| *r == ("317", "1")).expect("317 at tau0 = 1");
    assert_eq!(errata[i317 + 1], ("317", "2.5"), "by equation, then by time: {errata:?}");
    assert!(two.contains("ratio (printed form's error over SPH's) by tau0:"), "{two}");
    let by_tau0 = two.lines().skip_while(|l| !l.starts_with("ratio (printed")).collect::<Vec<_>>();
    let row317: Vec<&str> =
        by_tau0.iter().find(|l| l.trim_start().starts_with("317 ")).unwrap().split_whitespace().collect();
    assert_eq!(row317.len(), 3, "{row317:?}");
    assert_eq!(row317[1], "0.0", "317 makes no error at tau0 = 1");
    assert!(row317[2].parse::<f64>().unwrap() > 1.0, "{row317:?}");
    assert!(two.contains("(not measured: 323"), "{two}");
    assert!(!two.contains("not measured at tau0"), "{two}");
    let one = text("1");
    assert!(!one.contains("by tau0:"), "{one}");
    let v = gubser_json("2.5");
    for e in v["errata"].as_array().unwrap() {
        let want = e["printed_error"].as_f64().unwrap() / e["sph_error"].as_f64().unwrap();
        assert!(json_same(&e["ratio"], want), "{e}");
    }
}

/// The ends of the ranges are taken: τ0 = 0.1 and 20, q = 0.1 and 10.
#[test]
fn the_ends_of_the_tau0_and_q_ranges_run() {
    for (tau0, q) in [("0.1,20", "0.1"), ("1", "10")] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_derivcheck"))
            .args(["gubser", "--spacing", "0.5", "--h-ratio", "4", "--tau0", tau0, "--q", q, "--json"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "--tau0 {tau0} --q {q}: {}", String::from_utf8_lossy(&out.stderr));
    }
}
