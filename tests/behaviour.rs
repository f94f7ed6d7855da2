//! Behaviour that only feeds charts or sampling, asserted so that a changed operator is
//! seen: the fd V curve the chart draws, the ideal-case test, shrinking, and the sampling
//! ranges the README promises.

use derivcheck::check::samples::is_ideal;
use derivcheck::check::sampling::{SceneOptions, random_scene, rng, uniform_scene};
use derivcheck::check::shrink::shrink;
use derivcheck::model::{Particle, Scene};
use derivcheck::study::cost::{chart_scene, v_curve};

/// The slope of log(error) against log(step) between two rows.
fn slope(a: (f64, f64), b: (f64, f64)) -> f64 {
    (b.1.ln() - a.1.ln()) / (b.0.ln() - a.0.ln())
}

/// The V curve: its minimum lies near the chosen step; the right arm rises like the
/// stencil's truncation (h² central, h⁴ five-point), the left arm like rounding (1/h).
#[test]
fn the_fd_v_curve_has_the_shape_the_chart_shows() {
    let (scene, points) = chart_scene();
    let (rows, chosen_c, chosen_5) = v_curve(&scene, points[3], 1);
    let central: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.1)).filter(|r| r.1.is_finite() && r.1 > 0.0).collect();
    let five: Vec<(f64, f64)> = rows.iter().map(|r| (r.0, r.2)).filter(|r| r.1.is_finite() && r.1 > 0.0).collect();
    let argmin = |v: &[(f64, f64)]| v.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap().0;
    // Within a decade and a half of the chosen step (the V is flat near its bottom).
    for (got, chosen) in [(argmin(&central), chosen_c), (argmin(&five), chosen_5)] {
        assert!((got / chosen).log10().abs() < 1.5, "minimum at {got:e}, chosen {chosen:e}");
    }
    let at = |v: &[(f64, f64)], h: f64| {
        *v.iter().min_by(|a, b| (a.0.ln() - h.ln()).abs().total_cmp(&(b.0.ln() - h.ln()).abs())).unwrap()
    };
    // Left arm, deep in rounding: error ∝ 1/h.
    let s = slope(at(&central, 1e-13), at(&central, 1e-10));
    assert!((-1.4..-0.6).contains(&s), "central left arm slope {s}");
    // Right arms: truncation.
    let s = slope(at(&central, 1e-3), at(&central, 1e-2));
    assert!((1.6..2.4).contains(&s), "central right arm slope {s}");
    let s = slope(at(&five, 3e-3), at(&five, 3e-2));
    assert!((3.3..4.7).contains(&s), "five-point right arm slope {s}");
}

#[test]
fn the_ideal_case_test_looks_at_every_particle() {
    let ps = vec![Particle::new([0.0, 0.0], [0.1, 0.0], 1.0), Particle::new([0.5, 0.0], [0.0, 0.2], 1.0)];
    let scene = |ps: Vec<Particle>| {
        Scene::new(1.3, 0.9, derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 2.5 }), ps)
            .unwrap()
    };
    assert!(is_ideal(&scene(ps.clone())));
    let mut bulk = ps.clone();
    bulk[1].s_over_sigma = 1.1;
    assert!(!is_ideal(&scene(bulk)));
    let mut rate = ps;
    rate[1].s_over_sigma_rate = 0.1;
    assert!(!is_ideal(&scene(rate)));
}

#[test]
fn shrinking_gives_a_smaller_scene_that_still_fails() {
    let mut r = rng(4);
    let scene = random_scene(&mut r, SceneOptions { max_particles: 12, bulk: true, max_speed: 0.9 });
    let n = scene.particles.len();
    // "Fails" while some particle has x > 0 and an acceleration.
    let fails = |s: &Scene| s.particles.iter().any(|p| p.position[0] > 0.0 && p.acceleration != [0.0; 2]);
    assert!(fails(&scene) && n > 1, "the seed's scene must exercise the shrink ({n} particles)");
    let small = shrink(&scene, [scene.tau0, 0.0, 0.0], true, fails);
    assert!(fails(&small));
    assert!(small.particles.len() <= n);
    assert_eq!(small.particles.len(), 1, "one particle suffices for this failure");
    // Simplifications that keep it failing are made: the rate of (s/σ) goes.
    assert_eq!(small.particles[0].s_over_sigma_rate, 0.0);
}

/// The README's sampling ranges: τ0 in [0.2, 10], h in [0.3, 2], κ in [0.5, 5], speeds
/// below the maximum; a uniform scene of n particles within h·sqrt(n/π), ν in [0.5, 1.5].
#[test]
fn the_sampling_ranges_are_the_promised_ones() {
    let mut r = rng(8);
    for _ in 0..200 {
        let s = random_scene(&mut r, SceneOptions { max_particles: 24, bulk: false, max_speed: 0.95 });
        assert!((0.2..10.0).contains(&s.tau0) && (0.3..2.0).contains(&s.h), "{} {}", s.tau0, s.h);
        let derivcheck::model::Eos::Conformal(c) = s.eos;
        assert!((0.5..5.0).contains(&c.kappa));
        assert!((1..=24).contains(&s.particles.len()));
        for p in &s.particles {
            assert!(p.velocity[0].hypot(p.velocity[1]) < 0.95);
            assert!(p.s_over_sigma == 1.0 && p.s_over_sigma_rate == 0.0);
        }
    }
    let u = uniform_scene(&mut r, 500, 0.9);
    assert_eq!(u.particles.len(), 500);
    let radius = u.h * (500.0f64 / std::f64::consts::PI).sqrt();
    for p in &u.particles {
        assert!(p.position[0].hypot(p.position[1]) <= radius);
        assert!(p.velocity[0].hypot(p.velocity[1]) < 0.9);
        assert!((0.5..1.5).contains(&p.nu));
    }
}

mod evaluation {
    //! The evaluator's rules that no excerpt equation reaches: nested and circular
    //! definitions, a dot between scalars, a second derivative of a tuple, the messages.
    use derivcheck::check::program::Program;
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::{Report, Verdict, fresh_samples, verify_program};
    use derivcheck::read::{Notation, document};

    fn run(text: &str, nt: Notation) -> Report {
        let doc = document::read(text, "e.md", false, &nt).unwrap();
        verify_program(&Program::new(doc, nt), &Samples::random(2, 4, 2), &fresh_samples(2, 4))
    }

    fn verdict_and_reason(r: &Report, id: &str) -> (Verdict, String) {
        let e = r.equation(id).unwrap();
        (e.verdict, e.reason.clone().unwrap_or_default())
    }

    /// a := b := … := q := s: nine nested definitions are evaluated, and used many times in
    /// one line; a definition that refers to itself is reported as a circle.
    #[test]
    fn nested_definitions_are_evaluated_and_a_circle_is_named() {
        let mut nt = Notation::default_notation();
        let mut text = String::from("<!-- derivcheck: premise = bulk -->\n");
        let names = ["a", "b", "d", "e", "f", "k", "m", "p", "q"];
        for (k, name) in names.iter().enumerate() {
            nt.definitions.insert(name.to_string(), format!("d{k}"));
            let next = names.get(k + 1).copied().unwrap_or("s");
            text += &format!("$${name} = {next} \\tag{{d{k}}}$$\n");
        }
        text += &format!("$${} = s^{{11}} \\tag{{many}}$$\n", [names[0]; 11].join(" "));
        let r = run(&text, nt.clone());
        assert_eq!(verdict_and_reason(&r, "d0").0, Verdict::Holds, "{:?}", verdict_and_reason(&r, "d0"));
        assert_eq!(verdict_and_reason(&r, "many").0, Verdict::Holds, "{:?}", verdict_and_reason(&r, "many"));
        nt.definitions.insert("a".into(), "loop".into());
        let r = run("<!-- derivcheck: premise = bulk -->\n$$a = 2 a \\tag{loop}$$\n", nt);
        let (v, why) = verdict_and_reason(&r, "loop");
        assert!(v == Verdict::NotCheckable && why.contains("in a circle"), "{v:?}: {why}");
    }

    #[test]
    fn a_dot_between_scalars_is_their_product() {
        let r = run(
            "<!-- derivcheck: premise = bulk -->\n$$s \\cdot \\tau = \\tau s \\tag{g}$$\n",
            Notation::default_notation(),
        );
        assert_eq!(verdict_and_reason(&r, "g").0, Verdict::Holds);
    }

    /// A derivative of a tuple one of whose entries is already a derivative is a second
    /// derivative, whichever entry it is; the reason names it.
    #[test]
    fn a_second_derivative_in_either_entry_of_a_tuple_is_not_checkable() {
        for tuple in ["\\frac{\\partial s}{\\partial x}, s", "s, \\frac{\\partial s}{\\partial x}"] {
            let text = format!(
                "<!-- derivcheck: premise = bulk -->\n$$\\frac{{\\partial}}{{\\partial x}} \\left({tuple}\\right) = \\left(0, 0\\right) \\tag{{g}}$$\n"
            );
            let r = run(&text, Notation::default_notation());
            let (v, why) = verdict_and_reason(&r, "g");
            assert!(v == Verdict::NotCheckable && why.contains("differentiates once"), "{tuple}: {v:?}: {why}");
        }
    }
}
