//! Flows that obey the equations of motion (docs/reading.md, "Flows"): the τ-derivatives the
//! solver finds from the notation's equations, against exact solutions it never sees —
//! Bjorken flow (ideal: T ∝ τ^(−1/3); with bulk viscosity, the ODE pair for T and Π
//! differentiated by hand) and Gubser flow (the closed form of `model::gubser`) — at first
//! and second order; a perturbed equation of motion is caught by the same comparison; and
//! the verdicts of tests/documents/flows.md, right steps and planted errors under both
//! premises.

use derivcheck::check::program::Program;
use derivcheck::check::samples::Samples;
use derivcheck::check::verify::{fresh_samples, verify_program};
use derivcheck::eval::flow::solve;
use derivcheck::model::flow::{Flow, Jet, PI, SIGMA, T, UX, UY};
use derivcheck::model::gubser::Gubser;
use derivcheck::model::{Conformal, Eos};
use derivcheck::read::Notation;
use derivcheck::read::define::notation_symbols;
use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum, hessian};

/// The rounding bound of a solved part: 64 ε of its scale (the verdicts' bound).
fn bound(scale: f64) -> f64 {
    64.0 * f64::EPSILON * scale
}

fn solved(flow: Flow, nt: &Notation, premise: &str) -> Result<Flow, String> {
    let (_, defs) = notation_symbols(nt).unwrap();
    solve(flow, &nt.flow_equations[premise], &defs)
}

/// A flow with these jets' spatial parts (τ parts zeroed: the solver's to find).
fn data(point: [f64; 3], kappa: f64, exact: [Jet; 5], evolved: [bool; 5], constants: Vec<(String, f64)>) -> Flow {
    let jets = exact.map(|mut j| {
        j.d[0] = 0.0;
        for k in 0..3 {
            j.h[0][k] = 0.0;
            j.h[k][0] = 0.0;
        }
        j
    });
    let scales = jets.map(|j| Jet { v: j.v.abs(), d: j.d.map(f64::abs), h: j.h.map(|r| r.map(f64::abs)) });
    Flow { point, eos: Eos::Conformal(Conformal { kappa }), jets, scales, constants, evolved }
}

/// Each τ part of the solved flow against the exact one: (worst error / bound, worst error
/// relative to the largest exact τ part of the same order), over the evolved variables.
fn compare(solved: &Flow, exact: &[Jet; 5]) -> (f64, f64) {
    let (mut worst_ratio, mut worst_rel) = (0.0f64, 0.0f64);
    let first = (0..5).map(|v| exact[v].d[0].abs()).fold(0.0, f64::max);
    let second = (0..5).flat_map(|v| (0..3).map(move |k| exact[v].h[0][k].abs())).fold(0.0, f64::max);
    for v in 0..5 {
        if !solved.evolved[v] {
            continue;
        }
        let parts = [
            (solved.jets[v].d[0], solved.scales[v].d[0], exact[v].d[0], first),
            (solved.jets[v].h[0][0], solved.scales[v].h[0][0], exact[v].h[0][0], second),
            (solved.jets[v].h[0][1], solved.scales[v].h[0][1], exact[v].h[0][1], second),
            (solved.jets[v].h[0][2], solved.scales[v].h[0][2], exact[v].h[0][2], second),
        ];
        for (got, scale, want, size) in parts {
            let err = (got - want).abs();
            worst_ratio = worst_ratio.max(err / bound(scale + want.abs()));
            worst_rel = worst_rel.max(err / size);
        }
    }
    (worst_ratio, worst_rel)
}

const IDEAL: [bool; 5] = [true, true, true, false, true];
const BULK: [bool; 5] = [true, true, true, true, true];

/// Bjorken flow: u = (1, 0, 0, 0), T = C τ^(−1/3), σ = C' / τ, uniform in x and y.
fn bjorken(tau: f64, t0: f64, sigma0: f64) -> [Jet; 5] {
    let mut j = [Jet::default(); 5];
    j[T] = Jet {
        v: t0,
        d: [-t0 / (3.0 * tau), 0.0, 0.0],
        h: [[4.0 * t0 / (9.0 * tau * tau), 0.0, 0.0], [0.0; 3], [0.0; 3]],
    };
    j[SIGMA] = Jet {
        v: sigma0,
        d: [-sigma0 / tau, 0.0, 0.0],
        h: [[2.0 * sigma0 / (tau * tau), 0.0, 0.0], [0.0; 3], [0.0; 3]],
    };
    j
}

#[test]
fn bjorken_ideal_tau_derivatives_are_solved_to_rounding() {
    let nt = Notation::base();
    for (tau, t0, kappa) in [(0.4, 0.3, 2.5), (1.0, 0.2, 0.7), (3.7, 0.55, 4.1)] {
        let exact = bjorken(tau, t0, 1.3);
        let f = solved(data([tau, 0.3, -1.1], kappa, exact, IDEAL, vec![]), &nt, "ideal-hydro").unwrap();
        let (ratio, rel) = compare(&f, &exact);
        assert!(ratio <= 1.0, "tau {tau}: error {ratio} times the bound");
        assert!(rel < 1e-13, "tau {tau}: relative error {rel}");
    }
}

/// Bjorken flow with bulk pressure (θ = 1/τ): ε' = −(ε + P + Π)/τ, τ_Π Π' + Π = −ζ/τ;
/// conformal, ε = 3P = ¾κT⁴, so T' = −(κT⁴ + Π)/(3κT³τ); second derivatives by hand.
fn bjorken_bulk(tau: f64, t: f64, pi: f64, kappa: f64, zeta: f64, tau_pi: f64) -> [Jet; 5] {
    let a = kappa * t.powi(4) + pi;
    let b = 3.0 * kappa * t.powi(3) * tau;
    let dt = -a / b;
    let dpi = (-zeta / tau - pi) / tau_pi;
    let da = 4.0 * kappa * t.powi(3) * dt + dpi;
    let db = 9.0 * kappa * t * t * dt * tau + 3.0 * kappa * t.powi(3);
    let ddt = -(da * b - a * db) / (b * b);
    let ddpi = (zeta / (tau * tau) - dpi) / tau_pi;
    let mut j = bjorken(tau, t, 0.8);
    j[T] = Jet { v: t, d: [dt, 0.0, 0.0], h: [[ddt, 0.0, 0.0], [0.0; 3], [0.0; 3]] };
    j[PI] = Jet { v: pi, d: [dpi, 0.0, 0.0], h: [[ddpi, 0.0, 0.0], [0.0; 3], [0.0; 3]] };
    j
}

#[test]
fn bjorken_bulk_tau_derivatives_match_the_ode_pair() {
    let nt = Notation::base();
    for (tau, t, pi, kappa, zeta, tau_pi) in
        [(0.5, 0.3, -0.004, 2.5, 0.2, 0.6), (2.2, 0.45, 0.01, 1.1, 0.07, 1.7), (1.0, 0.2, 0.0, 3.0, 0.4, 0.3)]
    {
        let exact = bjorken_bulk(tau, t, pi, kappa, zeta, tau_pi);
        let constants = vec![("\\zeta".to_string(), zeta), ("\\tau_\\Pi".to_string(), tau_pi)];
        let f = solved(data([tau, -0.4, 0.9], kappa, exact, BULK, constants), &nt, "bulk-hydro").unwrap();
        let (ratio, rel) = compare(&f, &exact);
        assert!(ratio <= 1.0, "tau {tau}: error {ratio} times the bound");
        assert!(rel < 1e-12, "tau {tau}: relative error {rel}");
    }
}

/// Gubser flow's jets at a point: T, u^x = γv_x, u^y = γv_y, σ = s = κT³ (entropy is
/// conserved in an ideal flow), by second-order duals of the closed form.
fn gubser_jets(g: &Gubser, point: [f64; 3]) -> [Jet; 5] {
    type D = Dual2SVec64<3>;
    let jet = |f: &dyn Fn(D, D, D) -> D| {
        let (v, d, h) = hessian(|x: SVector<D, 3>| f(x[0], x[1], x[2]), &SVector::from(point));
        Jet { v, d: [d[0], d[1], d[2]], h: [0, 1, 2].map(|k| [0, 1, 2].map(|l| h[(k, l)])) }
    };
    let gamma = |t: D, x: D, y: D| {
        let v = g.velocity(t, x, y);
        (-(v[0] * v[0] + v[1] * v[1]) + 1.0).sqrt().recip()
    };
    let mut j = [Jet::default(); 5];
    j[T] = jet(&|t, x, y| g.temperature(t, x, y));
    j[UX] = jet(&|t, x, y| gamma(t, x, y) * g.velocity(t, x, y)[0]);
    j[UY] = jet(&|t, x, y| gamma(t, x, y) * g.velocity(t, x, y)[1]);
    j[SIGMA] = jet(&|t, x, y| g.entropy(t, x, y));
    j
}

#[test]
fn gubser_tau_derivatives_are_solved_to_rounding_first_and_second_order() {
    let nt = Notation::base();
    let g = Gubser { q: 1.0, t_hat0: 1.2, tau0: 1.0, kappa: 2.5 };
    let mut worst = (0.0f64, 0.0f64);
    for point in [[0.7, 0.4, -0.9], [1.6, -1.3, 0.2], [2.9, 0.8, 1.7], [0.35, -0.1, 0.05], [1.0, 2.0, 0.0]] {
        let exact = gubser_jets(&g, point);
        let f = solved(data(point, g.kappa, exact, IDEAL, vec![]), &nt, "ideal-hydro").unwrap();
        let (ratio, rel) = compare(&f, &exact);
        worst = (worst.0.max(ratio), worst.1.max(rel));
        // The solved spatial parts stay the drawn ones.
        assert_eq!(f.jets[T].h[1][2], exact[T].h[1][2]);
    }
    // The bound holds, and it is not much larger than the error: the worst point's error is
    // more than a thousandth of it.
    assert!(worst.0 <= 1.0, "error {} times the bound", worst.0);
    assert!(worst.0 > 1e-3, "the bound is {} times the worst error: no teeth", 1.0 / worst.0);
    assert!(worst.1 < 1e-11, "relative error {}", worst.1);
}

/// A notation whose premise's equations of motion are perturbed: each perturbation is
/// caught against the exact solution.
fn perturbed(premise: &str, equations: &[&str]) -> Notation {
    let list: Vec<String> = equations.iter().map(|e| format!("'{e}'")).collect();
    let evolves =
        if premise == "bulk-hydro" { r#"["T", "u", "bulk_pressure", "density"]"# } else { r#"["T", "u", "density"]"# };
    let text = format!(
        "extends = \"base\"\n[premises.test-{premise}]\nscenes = \"flow\"\nprose = \"a perturbed premise\"\nevolves = {evolves}\nequations = [{}]\n",
        list.join(", ")
    );
    Notation::parse(&text, "perturbed.toml").unwrap()
}

#[test]
fn a_perturbed_equation_of_motion_is_caught_by_the_exact_solutions() {
    let g = Gubser { q: 1.0, t_hat0: 1.2, tau0: 1.0, kappa: 2.5 };
    let point = [1.6, -1.3, 0.2];
    let exact = gubser_jets(&g, point);
    for eqs in [
        // The Christoffel terms dropped: ∂ for D.
        [r"\partial_\mu T^{\mu\nu} = 0", r"D_\mu (\sigma u^\mu) = 0"],
        // A sign in the energy-momentum tensor.
        [r"D_\mu ((\epsilon + P) u^\mu u^\nu + P g^{\mu\nu}) = 0", r"D_\mu (\sigma u^\mu) = 0"],
        // A factor in the conservation law.
        [r"D_\mu T^{\mu\nu} = 0", r"D_\mu (\sigma u^\mu) = \frac{\sigma}{\tau}"],
    ] {
        let nt = perturbed("ideal-hydro", &eqs);
        let f = solved(data(point, g.kappa, exact, IDEAL, vec![]), &nt, "test-ideal-hydro").unwrap();
        let (ratio, rel) = compare(&f, &exact);
        assert!(ratio > 1e6 && rel > 1e-6, "{eqs:?}: not caught (ratio {ratio}, relative {rel})");
    }
    // The bulk relaxation equation with a flipped sign, against Bjorken's ODE pair.
    let (tau, t, pi, kappa, zeta, tau_pi) = (0.8, 0.3, 0.003, 2.0, 0.2, 0.6);
    let exact = bjorken_bulk(tau, t, pi, kappa, zeta, tau_pi);
    let constants = vec![("\\zeta".to_string(), zeta), ("\\tau_\\Pi".to_string(), tau_pi)];
    let nt = perturbed(
        "bulk-hydro",
        &[
            r"D_\mu T^{\mu\nu} = 0",
            r"\tau_\Pi u^\mu \partial_\mu \Pi + \Pi = \zeta \theta",
            r"D_\mu (\sigma u^\mu) = 0",
        ],
    );
    let f = solved(data([tau, 0.1, 0.2], kappa, exact, BULK, constants), &nt, "test-bulk-hydro").unwrap();
    assert!(compare(&f, &exact).0 > 1e6, "the relaxation equation's sign is not caught");
}

#[test]
fn equations_the_solver_cannot_handle_are_errors_naming_them() {
    let g = Gubser { q: 1.0, t_hat0: 1.2, tau0: 1.0, kappa: 2.5 };
    let point = [1.6, -1.3, 0.2];
    let exact = gubser_jets(&g, point);
    let try_with = |eqs: &[&str]| {
        let nt = perturbed("ideal-hydro", eqs);
        solved(data(point, g.kappa, exact, IDEAL, vec![]), &nt, "test-ideal-hydro").unwrap_err()
    };
    // Not quasi-linear: a square of a τ-derivative.
    let e = try_with(&[r"D_\mu T^{\mu\nu} = 0", r"(u^\mu \partial_\mu \sigma)^2 = \sigma^2 \theta^2"]);
    assert!(e.contains("not quasi-linear") && e.contains(r"(u^\mu \partial_\mu \sigma)^2"), "{e}");
    // Too few equations for what the premise evolves: σ is not determined.
    let e = try_with(&[r"D_\mu T^{\mu\nu} = 0"]);
    assert!(e.contains("singular") && e.contains("sigma"), "{e}");
    // Second order in τ: its derivatives are not carried.
    let e = try_with(&[r"D_\mu T^{\mu\nu} = 0", r"\partial_\tau \partial_\tau \sigma = 0"]);
    assert!(e.contains(r"\partial_\tau \partial_\tau \sigma"), "{e}");
}

/// tests/documents/flows.md: every verdict, as the author of each step decided it.
#[test]
fn steps_that_use_the_equations_of_motion_get_the_right_verdicts() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/flows.md");
    let nt = Notation::base();
    let doc = derivcheck::read::document::load(&path, &nt).unwrap();
    let report = verify_program(&Program::new(doc, nt), &Samples::random(1, 16, 4), &fresh_samples(1, 16));
    let expect = |ids: &[&str], want: &str| {
        for id in ids {
            let e = report.equation(id).unwrap_or_else(|| panic!("no equation {id}"));
            assert_eq!(e.verdict.word(), want, "{id}: {:?}", e.reason);
        }
    };
    expect(&["r1", "r2", "r3", "r4", "r5", "r6", "r7", "b2", "r8", "r9", "r10", "r11"], "holds");
    expect(&["w1", "w2", "w3", "w4", "w6", "b1", "b3", "w8", "w9", "w11"], "fails");
    expect(&["n1"], "not-checkable");
    let n1 = report.equation("n1").unwrap().reason.clone().unwrap_or_default();
    assert!(n1.contains("a flow has no particles"), "{n1}");
    // Each failing step is decided on flows, and its worst sample names the flow.
    let w1 = report.equation("w1").unwrap();
    let worst = w1.worst.as_ref().expect("a worst sample");
    assert!(worst.origin.contains("ideal-hydro flow") && worst.flow.as_ref().is_some_and(|f| f.contains("u^x")));
    // ∂ for D in θ: the correction found is the covariant derivative.
    assert!(w1.corrections.iter().any(|c| c.latex.contains("D_{\\mu} u^\\mu")), "{:?}", w1.corrections);
    // w4's sign is found and proposed.
    assert!(!report.equation("w4").unwrap().corrections.is_empty());
}

/// A planted error of one part in 10^11 is caught on flows (the tolerance has teeth), and
/// the same step without it holds.
#[test]
fn a_small_planted_error_is_caught_on_flows() {
    let doc = "<!-- derivcheck: premise = ideal-hydro -->\n\n$$D \\epsilon = -1.00000000001 (\\epsilon + P) \\theta \\tag{t1}$$\n\n$$D \\epsilon = -1.0000000000000 (\\epsilon + P) \\theta \\tag{t2}$$\n";
    let report = crate::common::verify_text(doc, 3, 16);
    assert_eq!(report.equation("t1").unwrap().verdict.word(), "fails");
    assert_eq!(report.equation("t2").unwrap().verdict.word(), "holds");
}

/// d/dτ on a flow (the excerpt's d/dt, Eq. 324) is the derivative along the flow, ∂_τ + v^i ∂_i,
/// and the overlay checks the comoving D = u^μ ∂_μ beside it: each reading decides the
/// statement that is true under it, and only that one.
#[test]
fn the_rate_along_the_flow_and_the_comoving_rate_are_told_apart() {
    let doc = concat!(
        "<!-- derivcheck: premise = bulk-hydro -->\n\n",
        // From T D_μ(s u^μ) = −Πθ and D_μ(σ u^μ) = 0: D(s/σ) = −Πθ/(Tσ); d/dτ = D/γ, σ* = τγσ.
        "$$\\frac{d}{dt} \\left(\\frac{s}{\\sigma} \\right) = -\\frac{\\tau}{T} \\frac{\\Pi}{\\sigma^*} \\theta \\tag{a1}$$\n\n",
        "$$\\frac{d}{dt} \\left(\\frac{s}{\\sigma} \\right) = -\\frac{1}{T} \\frac{\\Pi}{\\sigma} \\theta \\tag{a2}$$\n\n",
        "$$\\frac{d}{dt} \\left(\\frac{s}{\\sigma} \\right) = -\\frac{1}{T} \\frac{\\Pi}{\\sigma^*} \\partial_\\mu u^\\mu \\tag{a3}$$\n\n",
        "$$\\frac{d T}{d\\tau} = \\partial_\\tau T + \\frac{u^x}{u^\\tau} \\partial_x T + \\frac{u^y}{u^\\tau} \\partial_y T \\tag{a4}$$\n\n",
        "$$\\frac{d T}{d\\tau} = \\partial_\\tau T + \\frac{u^x}{u^\\tau} \\partial_x T - \\frac{u^y}{u^\\tau} \\partial_y T \\tag{a5}$$\n\n",
        "$$\\gamma \\frac{d T}{d\\tau} = D T \\tag{a6}$$\n\n",
        "$$\\left(\\frac{s}{\\sigma} \\right) = \\frac{s}{\\sigma} \\tag{a7}$$\n",
    );
    let report = crate::common::verify_text(doc, 5, 16);
    let verdicts = |id: &str| {
        let e = report.equation(id).unwrap_or_else(|| panic!("{id}"));
        let alt = e.alternatives.iter().find(|a| a.name.contains("comoving")).map(|a| a.verdict.word());
        (e.verdict.word(), alt)
    };
    assert_eq!(verdicts("a1"), ("holds", Some("fails")));
    assert_eq!(verdicts("a2"), ("fails", Some("holds")));
    assert_eq!(verdicts("a3"), ("fails", Some("fails")));
    assert_eq!(verdicts("a4"), ("holds", Some("fails")));
    assert_eq!(verdicts("a5"), ("fails", Some("fails")));
    assert_eq!(verdicts("a6"), ("holds", Some("fails")));
    // No d/dτ: no second reading.
    assert_eq!(verdicts("a7"), ("holds", None));
    // Eq. 324 as printed: the factor τ and θ for ∂_μu^μ, found together.
    let a3 = report.equation("a3").unwrap();
    assert!(
        a3.corrections.iter().any(|c| c.latex.contains("\\tau") && c.latex.contains("D_{\\mu} u^\\mu")),
        "{:?}",
        a3.corrections
    );
    // The conventions section names the reading that decided each.
    let along: Vec<&str> = report.conventions.flow_readings.iter().map(|x| x.id.as_str()).collect();
    assert_eq!(along, ["a1", "a2", "a3", "a4", "a5", "a6"]);
    assert!(report.conventions.flow_readings.iter().all(|x| x.premise == "bulk-hydro"));
}

/// Without the overlay's alternative (the base), d/dτ on a flow has one reading; on the SPH
/// scenes d/dτ of a field stays refused (along what?).
#[test]
fn the_base_reads_d_dtau_on_flows_only() {
    let flows = "<!-- derivcheck: premise = ideal-hydro -->\n\n$$\\frac{d T}{d\\tau} = \\partial_\\tau T + \\frac{u^x}{u^\\tau} \\partial_x T + \\frac{u^y}{u^\\tau} \\partial_y T \\tag{f1}$$\n";
    let scenes = "$$\\frac{d T}{d\\tau} = \\partial_\\tau T \\tag{s1}$$\n";
    let nt = Notation::base();
    for (text, id, want) in [(flows, "f1", "holds"), (scenes, "s1", "not-checkable")] {
        let doc = derivcheck::read::document::read(text, "t.md", false, &nt).unwrap();
        let r = verify_program(&Program::new(doc, nt.clone()), &Samples::random(2, 8, 2), &fresh_samples(2, 8));
        let e = r.equation(id).unwrap();
        assert_eq!(e.verdict.word(), want, "{id}: {:?}", e.reason);
        assert!(e.alternatives.is_empty());
    }
}

/// A value below the smallest normal number has lost its digits: the sample is undefined,
/// never a pass (both sides of x^{10^6} = 2 x^{10^6} are 0); above it, verdicts as usual.
#[test]
fn an_underflow_is_no_pass() {
    let doc = concat!(
        "<!-- derivcheck: premise = ideal-hydro -->\n\n",
        "$$T^{1000000} = 2 T^{1000000} \\tag{u1}$$\n\n",
        "$$\\exp(-10000 T) = 2 \\exp(-10000 T) \\tag{u2}$$\n\n",
        // Each factor a normal number, their product not: the product underflows.
        "$$10^{-200} T \\cdot 10^{-200} = 2 \\cdot 10^{-200} T \\cdot 10^{-200} \\tag{u3}$$\n\n",
        "$$T^{300} = 2 T^{300} \\tag{u4}$$\n\n",
        "$$T^{100} T^{100} = T^{200} \\tag{u5}$$\n\n",
        // The boundary: the smallest normal number is a number; the one below it is not.
        "$$2^{-1022} \\cdot 2 = 2^{-1021} \\tag{u6}$$\n\n",
        "$$2^{-1023} \\cdot 2 = 2^{-1022} \\tag{u7}$$\n\n",
        // An integer power small enough to be taken by multiplication, and below the normals.
        "$$(10^{-6} T)^{60} = 2 (10^{-6} T)^{60} \\tag{u8}$$\n",
    );
    let report = crate::common::verify_text(doc, 4, 8);
    assert_eq!(report.equation("u6").unwrap().verdict.word(), "holds");
    for id in ["u1", "u2", "u3", "u7", "u8"] {
        let e = report.equation(id).unwrap();
        assert_eq!(e.verdict.word(), "not-checkable", "{id}");
        let why = e.reason.clone().unwrap_or_default();
        assert!(why.contains("underflows"), "{id}: {why}");
    }
    // T in [0.15, 0.6]: T^300 ≥ 1e-248 is a normal number, and the false step fails.
    assert_eq!(report.equation("u4").unwrap().verdict.word(), "fails");
    assert_eq!(report.equation("u5").unwrap().verdict.word(), "holds");
}

/// What a flow cannot read, and a flow's symbol misused, are said where they stand.
#[test]
fn what_a_flow_cannot_read_is_said_where() {
    let doc = concat!(
        "<!-- derivcheck: premise = ideal-hydro -->\n\n",
        "$$D \\sigma_a = 0 \\tag{p1}$$\n\n",
        "$$\\sum_b \\nu_b W_{ab} = \\sigma_a \\tag{p2}$$\n\n",
        "$$D_\\alpha u^\\alpha = \\theta \\tag{p3}$$\n\n",
        "$$\\Pi_a = 0 \\tag{p4}$$\n\n",
        "$$D T = 0 \\text{ if } \\theta = 0 \\tag{p5}$$\n\n",
        "<!-- derivcheck: premise = bulk -->\n\n",
        "$$D_\\mu T^{\\mu\\nu} = 0 \\tag{p6}$$\n",
    );
    let nt = Notation::base();
    let d = derivcheck::read::document::read(doc, "t.md", false, &nt).unwrap();
    let report = verify_program(&Program::new(d, nt), &Samples::random(2, 8, 2), &fresh_samples(2, 8));
    let why = |id: &str| {
        let e = report.equation(id).unwrap();
        assert_eq!(e.verdict.word(), "not-checkable", "{id}");
        e.reason.clone().unwrap_or_default()
    };
    assert!(why("p1").contains("`\\sigma_a` (line 3, column 5): a flow has no particles"), "{}", why("p1"));
    assert!(why("p2").contains("(line 5, column 3): a flow has no particles"), "{}", why("p2"));
    assert!(why("p3").contains("`\\alpha` is not one"), "{}", why("p3"));
    assert!(why("p4").contains("is a field of flows, and takes no subscript"), "{}", why("p4"));
    assert!(why("p5").contains("line 11, column 11: a condition in words"), "{}", why("p5"));
    assert!(why("p6").contains("through its definition: `\\Pi`"), "{}", why("p6"));
}

/// tests/documents/hydro: 121 steps a new user wrote and decided by hand (expected.tsv: TRUE
/// must hold, FALSE fail), under the three flow premises, in Markdown and LaTeX; and their
/// ill-formed inputs, each refused.
#[test]
fn a_new_users_hydrodynamics_gets_the_hand_verdicts() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/documents/hydro");
    let table = std::fs::read_to_string(dir.join("expected.tsv")).unwrap();
    let nt = Notation::base();
    let mut reports = std::collections::BTreeMap::new();
    let mut checked = 0;
    for row in table.lines().skip(1) {
        let cols: Vec<&str> = row.split('\t').collect();
        let (file, id, hand) = (cols[0], cols[1], cols[2]);
        let report = reports.entry(file.to_string()).or_insert_with(|| {
            let doc = derivcheck::read::document::load(&dir.join(file), &nt).unwrap();
            verify_program(&Program::new(doc, nt.clone()), &Samples::random(1, 16, 4), &fresh_samples(1, 16))
        });
        let e = report.equation(id).unwrap_or_else(|| panic!("{file}: no equation {id}"));
        let want = if hand == "TRUE" { "holds" } else { "fails" };
        assert_eq!(e.verdict.word(), want, "{file} {id}: {:?}", e.reason);
        checked += 1;
    }
    assert_eq!(checked, 121);
    let doc = derivcheck::read::document::load(&dir.join("errors.md"), &nt).unwrap();
    let report = verify_program(&Program::new(doc, nt), &Samples::random(1, 8, 2), &fresh_samples(1, 8));
    for e in &report.equations {
        let want = if e.id == "E17" { "holds" } else { "not-checkable" };
        assert_eq!(e.verdict.word(), want, "errors.md {}: {:?}", e.id, e.reason);
        assert!(e.verdict.word() == "holds" || e.reason.as_ref().is_some_and(|r| !r.is_empty()));
    }
    assert_eq!(report.equations.len(), 18);
}

/// An exponent the EOS makes constant (c_s^2 = 1/3, conformal) is read as one; a varying one
/// is refused; and a wrong constant exponent fails.
#[test]
fn a_constant_of_the_eos_is_a_constant_exponent() {
    let doc = concat!(
        "<!-- derivcheck: premise = bjorken-hydro -->\n\n",
        "$$\\frac{\\partial}{\\partial \\tau} \\left( \\tau^{c_s^2} T \\right) = 0 \\tag{x1}$$\n\n",
        "$$\\frac{\\partial}{\\partial \\tau} \\left( \\tau^{c_s^2 + 0.1} T \\right) = 0 \\tag{x2}$$\n\n",
        "$$\\frac{\\partial}{\\partial \\tau} \\left( \\tau^{T} \\right) = 0 \\tag{x3}$$\n\n",
        // A small exponent that varies all the same: its derivative is far above its rounding.
        "$$\\tau^{10^{-8} T} = \\tau^{10^{-8} T} \\tag{x4}$$\n",
    );
    let nt = Notation::base();
    let d = derivcheck::read::document::read(doc, "t.md", false, &nt).unwrap();
    let report = verify_program(&Program::new(d, nt), &Samples::random(2, 8, 2), &fresh_samples(2, 8));
    assert_eq!(report.equation("x1").unwrap().verdict.word(), "holds");
    assert_eq!(report.equation("x2").unwrap().verdict.word(), "fails");
    let x3 = report.equation("x3").unwrap();
    assert_eq!(x3.verdict.word(), "not-checkable");
    assert!(x3.reason.as_ref().is_some_and(|r| r.contains("an exponent that varies")), "{:?}", x3.reason);
    let x4 = report.equation("x4").unwrap();
    assert!(x4.reason.as_ref().is_some_and(|r| r.contains("an exponent that varies")), "{:?}", x4.reason);
}

/// `Num::is_zero` (a Christoffel term skipped in D_μ adds nothing): zero only with every part
/// and scale zero; a value, a part or a scale alone makes it nonzero; second parts count only
/// where they are carried.
#[test]
fn a_number_is_zero_only_with_every_part_and_scale() {
    use derivcheck::eval::Num;
    let h = [[0.0; 3]; 3];
    let mut one_h = h;
    one_h[1][2] = 1.0;
    assert!(Num::second_order(0.0, [0.0; 3], h, 0.0, [0.0; 3], h).is_zero());
    for n in [
        Num::second_order(1.0, [0.0; 3], h, 0.0, [0.0; 3], h),
        Num::second_order(0.0, [0.0; 3], h, 1.0, [0.0; 3], h),
        Num::second_order(0.0, [0.0, 1.0, 0.0], h, 0.0, [0.0; 3], h),
        Num::second_order(0.0, [0.0; 3], h, 0.0, [0.0, 0.0, 1.0], h),
        Num::second_order(0.0, [0.0; 3], one_h, 0.0, [0.0; 3], h),
        Num::second_order(0.0, [0.0; 3], h, 0.0, [0.0; 3], one_h),
    ] {
        assert!(!n.is_zero(), "{n:?}");
    }
    // Known to first order: its second parts are not derivatives, and do not count.
    assert!(Num::second_order(0.0, [0.0; 3], one_h, 0.0, [0.0; 3], one_h).capped(1).is_zero());
}

/// An overlay's flow reading and an equation's own premise are checked when the notation
/// loads: an unknown one is a named error.
#[test]
fn an_unknown_flow_reading_or_equation_premise_is_a_named_error() {
    let ok = "extends = \"base\"\n[flow]\nalternative = \"comoving\"\n[equations.\"1\"]\npremise = \"bulk-hydro\"\n";
    assert!(Notation::parse(ok, "ok.toml").is_ok());
    let err = |text: &str| Notation::parse(text, "n.toml").err().map(|e| e.to_string()).unwrap_or_default();
    let e = err("extends = \"base\"\n[flow]\nalternative = \"proper\"\n");
    assert!(e.contains("flow.alternative: `proper` is not known (only comoving)"), "{e}");
    let e = err("extends = \"base\"\n[equations.\"1\"]\npremise = \"wet\"\n");
    assert!(e.contains("equations.\"1\".premise: unknown premise `wet`"), "{e}");
}
