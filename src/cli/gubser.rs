//! `derivcheck gubser`: SPH particles sampled from Gubser flow against the exact solution.

use super::Failure;
use crate::model::gubser::Gubser;
use crate::study::gubser::{CHECK_RADIUS, ERRATA_H_RATIO, ERRATA_SPACING, HALF_WIDTH, Run, Stat, order, run};
use serde_json::json;

fn parse_list(s: &str, what: &str) -> Result<Vec<f64>, Failure> {
    let bad = || Failure { message: format!("--{what} `{s}`: expected positive numbers separated by commas"), code: 2 };
    let v: Vec<f64> = s.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
    if v.is_empty() || v.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(bad());
    }
    Ok(v)
}

/// The times the study takes (the flow's units, 1/q): an evolution from τ0 ≈ 0.4 to
/// freeze-out at 5–15, with a margin; past them T falls like τ^(−5/3) and the flow leaves
/// the checked region's relativistic regime.
const TAU0_RANGE: (f64, f64) = (0.1, 20.0);
/// Gubser's q (1/length): around 1 the checked region r ≤ 1.2 is relativistic at every time
/// of the range, far below it it is not (|v| ≲ q r), far above it only at early times.
const Q_RANGE: (f64, f64) = (0.1, 10.0);

/// `derivcheck gubser`'s inputs, as given on the command line.
pub struct Args<'a> {
    pub spacing: &'a str,
    pub h_ratio: &'a str,
    pub tau0: &'a str,
    pub q: f64,
    pub as_json: bool,
    pub chart: Option<&'a std::path::Path>,
    pub manifest: Option<&'a std::path::Path>,
}

fn ratio_or_none(x: &crate::study::gubser::Erratum) -> Option<f64> {
    let r = x.printed_error / x.sph_error;
    r.is_finite().then_some(r)
}

pub fn main(a: &Args) -> Result<(), Failure> {
    let spacings = parse_list(a.spacing, "spacing")?;
    let ratios = parse_list(a.h_ratio, "h-ratio")?;
    let tau0s = parse_list(a.tau0, "tau0")?;
    if let Some(d) = spacings.iter().find(|d| **d < 0.01 || **d > 0.5) {
        return Err(Failure { message: format!("--spacing {d}: the study takes spacings in [0.01, 0.5]"), code: 2 });
    }
    if let Some(r) = ratios.iter().find(|r| **r < 0.8 || **r > 4.0) {
        return Err(Failure { message: format!("--h-ratio {r}: the study takes h/Δ in [0.8, 4]"), code: 2 });
    }
    let (lo, hi) = TAU0_RANGE;
    if let Some(t) = tau0s.iter().find(|t| **t < lo || **t > hi) {
        return Err(Failure { message: format!("--tau0 {t}: the study takes tau0 in [{lo}, {hi}]"), code: 2 });
    }
    let (lo, hi) = Q_RANGE;
    if !(a.q >= lo && a.q <= hi) {
        return Err(Failure { message: format!("--q {}: the study takes q in [{lo}, {hi}]", a.q), code: 2 });
    }
    let flows: Vec<Gubser> = tau0s.iter().map(|&tau0| Gubser { tau0, q: a.q, ..Gubser::default() }).collect();
    let mut runs: Vec<Run> = Vec::new();
    let bar = super::progress::bar((flows.len() * (ratios.len() * spacings.len() + 1)) as u64, "gubser runs");
    for g in &flows {
        for &r in &ratios {
            for &d in &spacings {
                bar.set_message(format!("gubser: tau0 {}, spacing {d}, h/spacing {r}", g.tau0));
                runs.push(run(g, d, r)?);
                bar.inc(1);
            }
        }
    }
    if let Some(dir) = a.chart {
        let files = crate::study::chart::gubser_charts(dir, &runs)
            .map_err(|e| Failure { message: format!("{}: {e}", dir.display()), code: 2 })?;
        files.iter().for_each(|f| eprintln!("derivcheck: wrote {}", f.display()));
    }
    // Which errata matter: those the report on the manifest's documents finds, on the
    // Gubser scene of each τ0.
    let programs = crate::check::program::Program::load(&[], None, super::manifest(a.manifest)?.as_ref())?;
    let report = {
        use crate::check::samples::Samples;
        use crate::check::verify::{DEFAULT_SCENES, DEFAULT_SEED, POINTS_PER_SCENE, fresh_samples, verify_programs};
        verify_programs(
            &programs,
            &Samples::random(DEFAULT_SEED, DEFAULT_SCENES, POINTS_PER_SCENE),
            &fresh_samples(DEFAULT_SEED, DEFAULT_SCENES),
        )
    };
    let mut errata = Vec::new();
    for g in &flows {
        bar.set_message(format!("gubser: errata at tau0 {}", g.tau0));
        errata.extend(crate::study::gubser::errata(g, ERRATA_SPACING, ERRATA_H_RATIO, &programs, &report, 2));
        bar.inc(1);
    }
    bar.finish_and_clear();
    if let Some(dir) = a.chart {
        let file = crate::study::chart::gubser_errata_chart(dir, &errata)
            .map_err(|e| Failure { message: format!("{}: {e}", dir.display()), code: 2 })?;
        eprintln!("derivcheck: wrote {}", file.display());
    }
    let st = |s: &Stat| json!({"max_rel": s.max_rel, "median_rel": s.median_rel});
    if a.as_json {
        let out: Vec<_> = runs
            .iter()
            .map(|r| {
                json!({
                    "tau0": r.tau0, "spacing": r.spacing, "h_ratio": r.h_ratio, "h": r.h, "particles": r.particles, "checked": r.checked,
                    "T": st(&r.t),
                    "grad": {"analytic": st(&r.grad[0]), "dual": st(&r.grad[1]), "fd": st(&r.grad[2])},
                    "normal": st(&r.normal),
                    "dual_ns_per_particle": r.dual_ns_per_particle,
                    "undefined": r.undefined,
                })
            })
            .collect();
        let errata: Vec<_> = errata
            .iter()
            .map(|e| json!({"tau0": e.tau0, "id": e.id, "quantity": e.quantity, "line": e.line, "printed_error": e.printed_error, "sph_error": e.sph_error, "ratio": ratio_or_none(e)}))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({"q": a.q, "runs": out, "errata": errata})).expect("finite JSON")
        );
        return Ok(());
    }
    let times: Vec<String> = tau0s.iter().map(f64::to_string).collect();
    println!(
        "Gubser flow (q = {}, T0 = {}, kappa = {}) at tau0 = {}: SPH particles sampled at each tau0 on a lattice over |x|, |y| <= {HALF_WIDTH}, errors at the particles with r <= {CHECK_RADIUS}",
        a.q,
        Gubser::default().t_hat0,
        Gubser::default().kappa,
        times.join(", ")
    );
    println!(
        "relative errors: T |T - T_exact|/T_exact; grad max_c |d_c T - exact| / sum_c |exact|; normal max component error / largest exact component\n"
    );
    println!(
        "{:>5} {:>7} {:>5} {:>7} {:>9} {:>7}  {:>9} {:>9}  {:>9} {:>9} {:>9} {:>9}  {:>9} {:>9}  {:>8}",
        "tau0",
        "spacing",
        "h/D",
        "h",
        "particles",
        "checked",
        "T max",
        "T med",
        "grad an.",
        "grad dual",
        "grad fd",
        "dual med",
        "normal",
        "n. med",
        "ns/point"
    );
    let e = |x: f64| format!("{x:.2e}");
    for r in &runs {
        println!(
            "{:>5} {:>7} {:>5} {:>7.4} {:>9} {:>7}  {:>9} {:>9}  {:>9} {:>9} {:>9} {:>9}  {:>9} {:>9}  {:>8.0}",
            r.tau0,
            r.spacing,
            r.h_ratio,
            r.h,
            r.particles,
            r.checked,
            e(r.t.max_rel),
            e(r.t.median_rel),
            e(r.grad[0].max_rel),
            e(r.grad[1].max_rel),
            e(r.grad[2].max_rel),
            e(r.grad[1].median_rel),
            e(r.normal.max_rel),
            e(r.normal.median_rel),
            r.dual_ns_per_particle
        );
    }
    println!("\nobserved order of the largest error between successive spacings (fixed tau0 and h/D):");
    for &tau0 in &tau0s {
        for &ratio in &ratios {
            let rs: Vec<&Run> = runs.iter().filter(|r| r.tau0 == tau0 && r.h_ratio == ratio).collect();
            for w in rs.windows(2) {
                let o = |a: f64, b: f64| order(a, b, w[0].spacing, w[1].spacing);
                println!(
                    "  tau0 = {tau0}, h/D = {ratio}, spacing {} -> {}: T {:.2}, grad (dual) {:.2}, normal {:.2}",
                    w[0].spacing,
                    w[1].spacing,
                    o(w[0].t.max_rel, w[1].t.max_rel),
                    o(w[0].grad[1].max_rel, w[1].grad[1].max_rel),
                    o(w[0].normal.max_rel, w[1].normal.max_rel)
                );
            }
        }
    }
    if ratios.len() > 1 {
        println!("at fixed tau0 and spacing, as h/D grows (largest error of grad, dual):");
        for &tau0 in &tau0s {
            for &d in &spacings {
                let rs: Vec<String> = runs
                    .iter()
                    .filter(|r| r.tau0 == tau0 && r.spacing == d)
                    .map(|r| format!("h/D {} -> {:.2e}", r.h_ratio, r.grad[1].max_rel))
                    .collect();
                println!("  tau0 = {tau0}, spacing {d}: {}", rs.join(", "));
            }
        }
    }
    println!(
        "\nwhich errata matter, at spacing {ERRATA_SPACING} and h/D {ERRATA_H_RATIO} (largest error over the checked particles, relative to the largest value):"
    );
    println!(
        "{:>5} {:>5} {:>5}  {:>12} {:>12} {:>9}  quantity",
        "eq.", "tau0", "line", "printed form", "SPH error", "ratio"
    );
    // By equation, then by time: how each erratum grows or shrinks over the evolution.
    let mut ids: Vec<&str> = Vec::new();
    for x in &errata {
        if !ids.contains(&x.id.as_str()) {
            ids.push(&x.id);
        }
    }
    let ratio_text =
        |x: &crate::study::gubser::Erratum| ratio_or_none(x).map_or("-".to_string(), |r| format!("{r:.1}"));
    for id in &ids {
        for x in errata.iter().filter(|x| x.id == *id) {
            println!(
                "{:>5} {:>5} {:>5}  {:>12} {:>12} {:>9}  {}",
                x.id,
                x.tau0,
                x.line,
                format!("{:.2e}", x.printed_error),
                format!("{:.2e}", x.sph_error),
                ratio_text(x),
                x.quantity
            );
        }
    }
    if tau0s.len() > 1 {
        println!("\nratio (printed form's error over SPH's) by tau0:");
        println!("{:>5}  {}", "eq.", times.iter().map(|t| format!("{:>9}", format!("tau0 {t}"))).collect::<String>());
        for id in &ids {
            let cells: String = tau0s
                .iter()
                .map(|&t| {
                    let cell = errata.iter().find(|x| x.id == *id && x.tau0 == t).map_or("-".to_string(), ratio_text);
                    format!("{cell:>9}")
                })
                .collect();
            println!("{id:>5}  {cells}");
        }
    }
    let failing = report.equations.iter().filter(|e| e.verdict == crate::check::findings::Verdict::Fails && e.numbered);
    let missing: Vec<&str> = failing.map(|e| e.id.as_str()).filter(|id| !ids.contains(id)).collect();
    if !missing.is_empty() {
        println!(
            "  (not measured: {}: the printed form cannot be evaluated, its shapes do not fit)",
            missing.join(", ")
        );
    }
    for id in &ids {
        let absent: Vec<&str> = tau0s
            .iter()
            .zip(&times)
            .filter(|(t, _)| !errata.iter().any(|x| x.id == *id && x.tau0 == **t))
            .map(|(_, s)| s.as_str())
            .collect();
        if !absent.is_empty() {
            println!("  ({id} not measured at tau0 = {}: no particle where both sides evaluate)", absent.join(", "));
        }
    }
    Ok(())
}
