//! Behaviour that only feeds charts or sampling, asserted so that a changed operator is
//! seen: the fd V curve the chart draws, the ideal-case test, shrinking, and the sampling
//! ranges of docs/verdicts.md, "The samples".

use derivcheck::check::samples::is_ideal;
use derivcheck::check::shrink::shrink;
use derivcheck::model::random::{SceneOptions, random_scene, rng, uniform_scene};
use derivcheck::model::{Particle, Scene};
use derivcheck::study::methods::cost::{chart_scene, v_curve};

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

/// The fixed stencils' step is ε^(1/3) (central) or ε^(1/5) (five-point) times the
/// coordinate's scale, min(τ, h) for τ and h for x and y, rounded so that x + step is exact
/// (which moves it by at most ε(|x| + step)); smoothing lengths far from 1 tell the scale's
/// factor from its inverse.
#[test]
fn the_fixed_stencils_step_is_the_scale_times_a_root_of_epsilon() {
    use derivcheck::diff::fd::chosen_step;
    for (h, tau) in [(8.0, 3.0), (0.125, 3.0), (8.0, 20.0)] {
        let ps = vec![Particle::new([0.0, 0.0], [0.1, 0.0], 1.0)];
        let scene =
            Scene::new(1.3, h, derivcheck::model::Eos::Conformal(derivcheck::model::Conformal { kappa: 2.5 }), ps)
                .unwrap();
        let point = [tau, 0.3 * h, -0.2 * h];
        for k in 0..3 {
            let scale = if k == 0 { f64::min(tau, h) } else { h };
            for (five, root) in [(false, 3.0), (true, 5.0)] {
                let want = f64::EPSILON.powf(1.0 / root) * scale;
                let got = chosen_step(&scene, point, k, five);
                let bound = f64::EPSILON * (point[k].abs() + want);
                assert!((got - want).abs() <= bound, "h = {h}, τ = {tau}, k = {k}, five = {five}: {got:e} vs {want:e}");
            }
        }
    }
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

/// Two scenes are equal when τ0, h, the equation of state and every particle are (the shrunk
/// and round-tripped scenes are compared so); any one of them differing makes them differ.
#[test]
fn scenes_differ_when_any_of_their_parts_does() {
    use derivcheck::model::{Conformal, Eos};
    let ps = vec![Particle::new([0.0, 0.0], [0.1, 0.0], 1.0), Particle::new([0.5, 0.0], [0.0, 0.2], 1.0)];
    let scene = |tau0: f64, h: f64, kappa: f64, ps: Vec<Particle>| {
        Scene::new(tau0, h, Eos::Conformal(Conformal { kappa }), ps).unwrap()
    };
    let base = scene(1.3, 0.9, 2.5, ps.clone());
    assert_eq!(base, scene(1.3, 0.9, 2.5, ps.clone()));
    assert_ne!(base, scene(1.4, 0.9, 2.5, ps.clone()));
    assert_ne!(base, scene(1.3, 0.8, 2.5, ps.clone()));
    assert_ne!(base, scene(1.3, 0.9, 2.4, ps.clone()));
    assert_ne!(base, scene(1.3, 0.9, 2.5, ps[..1].to_vec()));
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

/// The sampling ranges of docs/verdicts.md, "The samples": τ0 in [0.2, 10], h in [0.3, 2],
/// κ in [0.5, 5], speeds below the maximum; and a uniform scene of docs/performance.md,
/// "Speed and accuracy": n particles within h·sqrt(n/π), ν in [0.5, 1.5].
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
    // Directions are uniform, of velocities and of positions about the centre: each quadrant
    // holds about a quarter (500 draws: a quarter ± 4.5 standard deviations is 62 to 188).
    for of in [|p: &derivcheck::model::Particle| p.velocity, |p: &derivcheck::model::Particle| p.position] {
        let mut quadrants = [0; 4];
        for p in &u.particles {
            let d = of(p);
            quadrants[usize::from(d[0] < 0.0) + 2 * usize::from(d[1] < 0.0)] += 1;
        }
        assert!(quadrants.iter().all(|q| (62..=188).contains(q)), "{quadrants:?}");
    }
}

/// Corrections are re-checked on fresh samples: scenes other than those they were found
/// on, whatever the seed (a fresh seed that could equal the run's would re-check nothing).
#[test]
fn fresh_samples_are_other_scenes() {
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::fresh_samples;
    for seed in [0, 1, 3, 7, 0xF2E5_11E5, u64::MAX] {
        let (run, fresh) = (Samples::random(seed, 8, 4), fresh_samples(seed, 8));
        assert!(!run.ideal.is_empty() && !run.bulk.is_empty());
        for (a, b) in run.ideal.iter().zip(&fresh.ideal).chain(run.bulk.iter().zip(&fresh.bulk)) {
            assert_ne!(a.scene.to_toml(), b.scene.to_toml(), "seed {seed}");
        }
    }
}

mod evaluation {
    //! The evaluator's rules that no excerpt equation reaches: nested and circular
    //! definitions, a dot between scalars, a second derivative of a tuple, the messages.
    use derivcheck::check::findings::{Report, Verdict};
    use derivcheck::check::program::Program;
    use derivcheck::check::samples::Samples;
    use derivcheck::check::verify::{fresh_samples, verify_program};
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
        let mut nt = crate::common::notation();
        let mut text = String::from("<!-- derivcheck: premise = bulk -->\n");
        let names = ["a", "b", "d", "e", "f", "k", "m", "p", "q"];
        for (k, name) in names.iter().enumerate() {
            nt.definitions.by_equation.insert(name.to_string(), format!("d{k}"));
            let next = names.get(k + 1).copied().unwrap_or("s");
            text += &format!("$${name} = {next} \\tag{{d{k}}}$$\n");
        }
        text += &format!("$${} = s^{{11}} \\tag{{many}}$$\n", [names[0]; 11].join(" "));
        let r = run(&text, nt.clone());
        assert_eq!(verdict_and_reason(&r, "d0").0, Verdict::Holds, "{:?}", verdict_and_reason(&r, "d0"));
        assert_eq!(verdict_and_reason(&r, "many").0, Verdict::Holds, "{:?}", verdict_and_reason(&r, "many"));
        nt.definitions.by_equation.insert("a".into(), "loop".into());
        let r = run("<!-- derivcheck: premise = bulk -->\n$$a = 2 a \\tag{loop}$$\n", nt);
        let (v, why) = verdict_and_reason(&r, "loop");
        assert!(v == Verdict::NotCheckable && why.contains("in a circle"), "{v:?}: {why}");
    }

    #[test]
    fn a_dot_between_scalars_is_their_product() {
        let r = run(
            "<!-- derivcheck: premise = bulk -->\n$$s \\cdot \\tau = \\tau s \\tag{g}$$\n",
            crate::common::notation(),
        );
        assert_eq!(verdict_and_reason(&r, "g").0, Verdict::Holds);
    }

    /// A derivative of a tuple one of whose entries is already a second derivative is a third
    /// derivative, whichever entry it is; the reason names the operator. One derivative inside
    /// is a second derivative, and it is computed (both entries at second order).
    #[test]
    fn a_third_derivative_in_either_entry_of_a_tuple_is_not_checkable() {
        let second = "\\frac{\\partial}{\\partial x} \\frac{\\partial s}{\\partial x}";
        for tuple in [format!("{second}, s"), format!("s, {second}")] {
            let text = format!(
                "<!-- derivcheck: premise = bulk -->\n$$\\frac{{\\partial}}{{\\partial x}} \\left({tuple}\\right) = \\left(0, 0\\right) \\tag{{g}}$$\n"
            );
            let r = run(&text, crate::common::notation());
            let (v, why) = verdict_and_reason(&r, "g");
            assert!(
                v == Verdict::NotCheckable && why.contains("takes a third derivative") && why.contains("column"),
                "{tuple}: {v:?}: {why}"
            );
        }
        let text = format!(
            "<!-- derivcheck: premise = bulk -->\n$$\\frac{{\\partial}}{{\\partial x}} \\left(\\frac{{\\partial s}}{{\\partial x}}, s\\right) = \\left({second}, \\frac{{\\partial s}}{{\\partial x}}\\right) \\tag{{g}}$$\n"
        );
        let r = run(&text, crate::common::notation());
        assert_eq!(verdict_and_reason(&r, "g").0, Verdict::Holds, "{:?}", verdict_and_reason(&r, "g"));
    }
}

mod num_rules {
    //! The evaluator's number, operation by operation: values, dual parts and scales exactly,
    //! and the points where an operation is undefined (kinks, 0 to a negative power).
    use derivcheck::eval::{Num, Val, num::relative_residual};

    fn n(v: f64, d: [f64; 3], sv: f64, sd: [f64; 3]) -> Num {
        Num::first_order(v, d, sv, sd)
    }

    #[test]
    fn sums_and_products_carry_parts_and_scales() {
        let a = n(2.0, [1.0, -1.0, 0.5], 3.0, [0.5, 0.25, 0.0]);
        let b = n(-4.0, [0.0, 2.0, -1.0], 5.0, [1.0, 0.0, 2.0]);
        let s = a.add(&b);
        assert_eq!((s.v, s.d, s.sv, s.sd), (-2.0, [1.0, 1.0, -0.5], 8.0, [1.5, 0.25, 2.0]));
        let p = a.mul(&b);
        assert_eq!(p.v, -8.0);
        assert_eq!(p.d, [-4.0, 8.0, -4.0]);
        assert_eq!(p.sv, 3.0 * 4.0 + 2.0 * 5.0);
        // sd = sd_a|b| + |d_a| sv_b + sv_a |d_b| + |a| sd_b
        assert_eq!(p.sd, [0.5 * 4.0 + 5.0 + 0.0 + 2.0, 0.25 * 4.0 + 5.0 + 6.0 + 0.0, 0.0 + 2.5 + 3.0 + 4.0]);
        let m = a.neg();
        assert_eq!((m.v, m.d, m.sv, m.sd), (-2.0, [-1.0, 1.0, -0.5], 3.0, [0.5, 0.25, 0.0]));
        assert!(!a.add(&b.capped(0)).exact() && !a.mul(&b.capped(0)).exact());
        // Finite only if the value, the parts and every scale are.
        assert!(a.is_finite());
        for broken in [
            Num { v: f64::NAN, ..a },
            Num { sv: f64::INFINITY, ..a },
            Num { d: [0.0, f64::INFINITY, 0.0], ..a },
            Num { sd: [0.0, 0.0, f64::NAN], ..a },
        ] {
            assert!(!broken.is_finite(), "{broken:?}");
            assert!(!Val::S(broken).is_finite());
        }
    }

    #[test]
    fn functions_carry_the_chain_rule_on_parts_and_scales() {
        let x = n(2.0, [1.0, 0.0, -2.0], 2.0, [0.0, 1.0, 0.0]);
        // f = x², f' = 4, f'' = 2.
        let f = x.powf(2.0).unwrap();
        assert_eq!((f.v, f.d, f.sv), (4.0, [4.0, 0.0, -8.0], 4.0 * 2.0 + 4.0));
        // sd = |f'| sd + |f'' d| sv + |f' d|
        assert_eq!(f.sd, [0.0 + 2.0 * 2.0 + 4.0, 4.0, 8.0 + 8.0]);
        let r = x.recip();
        assert_eq!((r.v, r.d, r.sv), (0.5, [-0.25, 0.0, 0.5], 0.25 * 2.0 + 0.5));
        let h = x.powf(0.5).unwrap();
        assert!((h.v - 2f64.sqrt()).abs() < 1e-15 && (h.d[0] - 0.5 / 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(x.powf(1.0).unwrap(), x);
        let c = x.powf(0.0).unwrap();
        assert_eq!((c.v, c.d), (1.0, [0.0; 3]));
        // x⁰ = 1 at x = 0 too (only a negative power of 0 is undefined).
        let zero = n(0.0, [1.0, 0.0, 0.0], 0.0, [0.0; 3]);
        assert_eq!(zero.powf(0.0).map(|c| (c.v, c.d)), Some((1.0, [0.0; 3])));
        let inv = x.powf(-1.0).unwrap();
        assert_eq!((inv.v, inv.d), (0.5, [-0.25, 0.0, 0.5]));
    }

    #[test]
    fn undefined_points_are_none_and_flat_zeros_are_defined() {
        let zero_moving = n(0.0, [1.0, 0.0, 0.0], 0.0, [0.0; 3]);
        let zero_flat = n(0.0, [0.0; 3], 0.0, [0.0; 3]);
        assert!(zero_moving.abs().is_none(), "|x| at a kink");
        assert_eq!(zero_flat.abs(), Some(zero_flat));
        assert_eq!(n(-3.0, [1.0, 2.0, 0.0], 3.0, [0.0; 3]).abs().unwrap().d, [-1.0, -2.0, 0.0]);
        assert!(zero_flat.powf(-2.0).is_none(), "0 to a negative power");
        assert!(n(-1.0, [0.0; 3], 1.0, [0.0; 3]).powf(0.5).is_none(), "a negative base, fractional power");
        assert!(zero_moving.powf(0.5).is_none(), "√x at 0 with x varying");
        let z = zero_flat.powf(0.5).unwrap();
        assert_eq!((z.v, z.d, z.sv), (0.0, [0.0; 3], 0.0));
        assert_eq!(zero_moving.powf(1.5).unwrap().v, 0.0);
        assert!(Num::norm(&[zero_moving, zero_flat]).is_none(), "|v| at 0 with v varying");
        assert_eq!(Num::norm(&[zero_flat, zero_flat]).unwrap().v, 0.0);
        // The flat zero is exact only if both components are.
        let inexact = zero_flat.capped(0);
        assert!(Num::norm(&[zero_flat, zero_flat]).unwrap().exact());
        assert!(
            !Num::norm(&[zero_flat, inexact]).unwrap().exact() && !Num::norm(&[inexact, zero_flat]).unwrap().exact()
        );
        let v = Num::norm(&[n(3.0, [1.0, 0.0, 0.0], 3.0, [0.0; 3]), n(4.0, [0.0; 3], 4.0, [0.0; 3])]).unwrap();
        assert!((v.v - 5.0).abs() < 1e-15 && (v.d[0] - 0.6).abs() < 1e-15);
    }

    #[test]
    fn residuals_are_relative_to_both_scales() {
        let a = Val::S(n(1.0, [0.0; 3], 3.0, [0.0; 3]));
        let b = Val::S(n(1.5, [0.0; 3], 2.0, [0.0; 3]));
        assert_eq!(relative_residual(&a, &b), Ok(0.5 / 5.0));
        assert_eq!(relative_residual(&a, &a), Ok(0.0));
        let exact_but_different = Val::S(n(2.0, [0.0; 3], 0.0, [0.0; 3]));
        let zero_scale = Val::S(n(1.0, [0.0; 3], 0.0, [0.0; 3]));
        assert_eq!(relative_residual(&zero_scale, &exact_but_different), Ok(f64::MAX));
        let v = Val::V([n(1.0, [0.0; 3], 1.0, [0.0; 3]), n(0.0, [0.0; 3], 1.0, [0.0; 3])]);
        let w = Val::V([n(1.0, [0.0; 3], 1.0, [0.0; 3]), n(0.5, [0.0; 3], 1.0, [0.0; 3])]);
        assert_eq!(relative_residual(&v, &w), Ok(0.25));
        assert!(relative_residual(&a, &v).is_err());
    }
}

/// A bare 0 stands for the zero tensor of the other side's indices; a scalar side that is
/// zero is compared as the scalar it is, with its own rounding scale (a computed x − x is
/// 0 with the scale of x, and a tiny right side is within that scale).
#[test]
fn a_scalar_zero_keeps_its_rounding_scale() {
    use derivcheck::eval::tensor::{Tensor, relative_residual};
    let span = derivcheck::read::Span { start: 0, end: 1 };
    let scalar = |v: f64, s: f64| Tensor::number(v, s);
    let r = relative_residual(&scalar(0.0, 1e-16), &scalar(1e-17, 0.0), span).unwrap();
    assert!((r - 0.1).abs() < 1e-3, "{r}");
    let r = relative_residual(&scalar(1e-17, 0.0), &scalar(0.0, 1e-16), span).unwrap();
    assert!((r - 0.1).abs() < 1e-3, "{r}");
}

/// A line's outcome over its samples: the worst residual and where it is; stopping early
/// (the correction search) stops at the first sample that fails, never at one that holds,
/// so an edit that holds on one sample and fails on a later one is not taken for a fix.
#[test]
fn a_line_fails_at_any_sample_and_stops_only_at_a_failure() {
    use derivcheck::check::steps::{Outcome, fold};
    use derivcheck::check::tolerance::tolerance;
    let (ok, bad, worse) = (0.5 * tolerance(), 1e3 * tolerance(), 1e6 * tolerance());
    for stop_early in [false, true] {
        let o = fold([Ok(ok), Ok(bad), Ok(ok)].into_iter(), stop_early);
        assert!(matches!(o, Outcome::Residual(x, 1) if x == bad), "{o:?}");
        let o = fold([Ok(ok), Ok(ok)].into_iter(), stop_early);
        assert!(matches!(o, Outcome::Residual(x, 0) if x == ok), "{o:?}");
    }
    // Stopped at the first failure, the later worse one is not seen; without stopping it is.
    assert!(matches!(fold([Ok(bad), Ok(worse)].into_iter(), true), Outcome::Residual(x, 0) if x == bad));
    assert!(matches!(fold([Ok(bad), Ok(worse)].into_iter(), false), Outcome::Residual(x, 1) if x == worse));
}

/// Findings of the mutation pass over issues 23 and 24, each a behaviour of its own.
mod pass_8 {
    use crate::common::verify_text;
    use derivcheck::check::findings::Verdict;

    /// Only a bare 0 is the zero of the other side's shape: a vector set equal to 2 fails by
    /// its shapes, not by a residual against the zero vector.
    #[test]
    fn only_zero_takes_the_other_sides_shape() {
        let r = verify_text("<!-- derivcheck: premise = bulk -->\n$$\\nabla \\sigma^* = 2 \\tag{z}$$\n", 1, 4);
        let e = r.equation("z").unwrap();
        assert_eq!(e.verdict, Verdict::Fails);
        assert!(e.lines[0].max_rel_residual.is_nan(), "{:?}", e.lines[0]);
        assert!(e.lines[0].note.as_deref().unwrap_or_default().contains("set equal to"), "{:?}", e.lines[0].note);
    }

    /// A truth that is exactly 0 (∂_η T) has no size: the line fails, with no relative error
    /// (0/0 would print NaN).
    #[test]
    fn a_zero_truth_has_no_relative_error() {
        let r = verify_text("<!-- derivcheck: premise = bulk -->\n$$\\partial_\\eta T = 1 \\tag{z}$$\n", 1, 4);
        let e = r.equation("z").unwrap();
        assert_eq!(e.verdict, Verdict::Fails);
        assert_eq!(e.lines[0].rel_error, None);
    }

    /// Two definitions side by side in one display (`X ≡ …, \quad Y ≡ …`): each claim finds
    /// its own symbol's entry, and later equations read both through their own definitions.
    #[test]
    fn two_definitions_in_one_display_keep_their_own_bodies() {
        let text = "<!-- derivcheck: premise = bulk -->\n$$X \\equiv \\tau, \\quad Y \\equiv 2 \\tau \\tag{d}$$\n\n$$Y = 2 X \\tag{e}$$\n\n$$Y = X \\tag{f}$$\n\n$$X = \\tau \\tag{g}$$\n";
        let r = verify_text(text, 1, 4);
        assert_eq!(r.equation("d").unwrap().verdict, Verdict::Definition);
        assert_eq!(r.equation("e").unwrap().verdict, Verdict::Holds, "{:?}", r.equation("e").unwrap().reason);
        assert_eq!(r.equation("f").unwrap().verdict, Verdict::Fails);
        assert_eq!(r.equation("g").unwrap().verdict, Verdict::Holds);
    }
}
