//! The three derivative paths agree on random relativistic scenes, and the check has teeth.

use crate::common;

use common::*;
use derivcheck::diff::agreement::{ThreeWays, check_point, disagreements};
use derivcheck::diff::analytic::{Fault, gradients_with_fault};
use derivcheck::diff::{dual, fd};
use derivcheck::error::FieldError;
use derivcheck::model::{Particle, Scene};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Points where a field is legitimately undefined (ṽ ≥ 1 from overlapping fast particles, or
/// an fd stencil leaving the support) are skipped; every other outcome is checked.
fn skip(e: &FieldError) -> bool {
    matches!(e, FieldError::VtildeNotSubluminal { .. } | FieldError::FdDomain(_))
}

fn agree(scene: &Scene, p: [f64; 3]) -> Result<(), TestCaseError> {
    match check_point(scene, p) {
        Ok(d) => prop_assert!(d.is_empty(), "{}", d[0]),
        Err(e) => {
            prop_assert!(skip(&e), "unexpected error {}", e);
            prop_assume!(false);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: persistence(), ..ProptestConfig::default() })]

    #[test]
    fn analytic_dual_fd_agree_ideal(scene in scene(40, false), spec in point_spec()) {
        agree(&scene, point(&scene, spec))?;
    }

    #[test]
    fn analytic_dual_fd_agree_bulk(scene in scene(40, true), spec in point_spec()) {
        agree(&scene, point(&scene, spec))?;
    }
}

fn relativistic_scene() -> Scene {
    let ps = vec![
        Particle::new([0.0, 0.0], [0.7, 0.2], 1.0),
        Particle::new([0.5, 0.2], [-0.5, 0.5], 0.8),
        Particle::new([-0.3, 0.6], [0.2, -0.7], 1.2),
    ];
    Scene::new(2.7, 0.8, conformal(2.5), ps).unwrap()
}

fn with_fault(scene: &Scene, p: [f64; 3], fault: Fault) -> ThreeWays {
    ThreeWays {
        analytic: gradients_with_fault(scene, p, fault).unwrap(),
        dual: dual::gradients(scene, p).unwrap(),
        fd: fd::richardson(scene, p).unwrap(),
    }
}

#[test]
fn a_flipped_sign_in_the_analytic_chain_rule_is_caught() {
    let scene = relativistic_scene();
    let p = [2.8, 0.1, 0.2];
    assert!(check_point(&scene, p).unwrap().is_empty());
    let found = disagreements(&scene, p, &with_fault(&scene, p, Fault::FlipGammaTermSign));
    // The fault is in ∂s, so s and T disagree, on every component, and nothing else does.
    let mut fields: Vec<_> = found.iter().filter(|d| d.method == "analytic").map(|d| d.field).collect();
    fields.dedup();
    assert_eq!(fields, ["T", "s"], "{found:?}");
    assert_eq!(found.len(), 6);
}

#[test]
fn a_dropped_factor_in_the_analytic_chain_rule_is_caught() {
    let scene = relativistic_scene();
    let p = [2.8, 0.1, 0.2];
    let found = disagreements(&scene, p, &with_fault(&scene, p, Fault::DropInverseGamma));
    assert!(found.iter().any(|d| d.field == "T" && d.method == "analytic"));
    assert!(found.iter().all(|d| d.field == "T" || d.field == "s"));
}

/// Why the samplers avoid zero velocities: with every particle at rest ∇γ = 0, so both
/// planted faults multiply zero and no check at such a scene can see them.
#[test]
fn zero_velocities_hide_the_same_faults() {
    let ps = vec![Particle::new([0.0, 0.0], [0.0, 0.0], 1.0), Particle::new([0.5, 0.2], [0.0, 0.0], 0.8)];
    let scene = Scene::new(2.7, 0.8, conformal(2.5), ps).unwrap();
    let p = [2.8, 0.1, 0.2];
    for fault in [Fault::FlipGammaTermSign, Fault::DropInverseGamma] {
        assert!(disagreements(&scene, p, &with_fault(&scene, p, fault)).is_empty());
    }
}

#[test]
fn a_particle_at_rest_with_acceleration_is_a_kink_in_tau() {
    let ps = vec![
        Particle { acceleration: [0.3, 0.1], ..Particle::new([0.0, 0.0], [0.0, 0.0], 1.0) },
        Particle::new([0.4, 0.1], [0.5, 0.2], 1.0),
    ];
    let scene = Scene::new(1.7, 0.8, conformal(2.5), ps).unwrap();
    let at_tau0 = [1.7, 0.1, 0.0];
    assert!(matches!(check_point(&scene, at_tau0), Err(FieldError::SpeedKink { particle: 0, .. })));
    // Either side of the kink the fields are smooth and the three paths agree.
    for dt in [-1e-3, 1e-3] {
        let p = [1.7 + dt, 0.1, 0.0];
        assert_eq!(check_point(&scene, p).unwrap(), vec![]);
    }
}

#[test]
fn particles_exactly_at_the_point_and_on_knots_are_finite() {
    let h = 0.8;
    let ps = vec![
        Particle::new([0.0, 0.0], [0.7, 0.1], 1.0),
        Particle::new([h, 0.0], [0.0, 0.0], 1.0),       // q = 1 from the origin
        Particle::new([0.0, 2.0 * h], [0.3, 0.0], 1.0), // q = 2: on the support edge
    ];
    let scene = Scene::new(1.4, h, conformal(2.5), ps).unwrap();
    let p = [1.4, 0.0, 0.0];
    let w = derivcheck::diff::agreement::three_ways(&scene, p).unwrap();
    for g in [w.analytic.result.grads, w.dual.grads, w.fd.result.grads] {
        assert!(g.iter().flatten().all(|x| x.is_finite()));
    }
    assert_eq!(disagreements(&scene, p, &w), vec![]);
}

/// The definitions are generic over any dual type, not only the first-order ones that take
/// the lifted shortcut for τ-only quantities: a second-order dual (the general path) gives
/// the same first derivatives, in τ and in x, to rounding, and a second derivative that
/// matches a central difference of the first.
#[test]
fn a_second_order_dual_takes_the_general_path_and_agrees() {
    use derivcheck::model::fields;
    use num_dual::Dual2_64;
    let scene = relativistic_scene();
    let p = [2.8, 0.1, 0.2];
    let first = dual::gradients(&scene, p).unwrap();
    let est = derivcheck::diff::analytic::gradients(&scene, p).unwrap();
    let bound = |f: usize, k: usize| derivcheck::diff::agreement::rounding_bound(est.error[f][k]);
    let t =
        fields(&scene, Dual2_64::from_re(p[0]).derivative(), Dual2_64::from_re(p[1]), Dual2_64::from_re(p[2])).unwrap();
    let x =
        fields(&scene, Dual2_64::from_re(p[0]), Dual2_64::from_re(p[1]).derivative(), Dual2_64::from_re(p[2])).unwrap();
    for (f, (dt, dx)) in t.to_array().iter().zip(x.to_array().iter()).enumerate() {
        assert!((dt.v1 - first.grads[f][0]).abs() <= bound(f, 0), "field {f} d_tau");
        assert!((dx.v1 - first.grads[f][1]).abs() <= bound(f, 1), "field {f} d_x");
    }
    // ∂²T/∂x² against central differences of the dual's ∂T/∂x: no knot lies within the
    // steps of this point, so the difference must shrink like h² (4× per halving).
    let dtx = |xx: f64| dual::gradients(&scene, [p[0], xx, p[2]]).unwrap().grad_T()[1];
    let err = |h: f64| (x.T.v2 - (dtx(p[1] + h) - dtx(p[1] - h)) / (2.0 * h)).abs();
    let (e1, e2) = (err(2e-3), err(1e-3));
    // A wrong second derivative would leave a constant error: the ratio would tend to 1.
    assert!(e2 < e1 / 3.0, "{e1:e} {e2:e} (T'' = {})", x.T.v2);
}

/// In τ the general path is exact to second order too, where the τ-only particle quantities
/// are not linear in τ (accelerations, a rate of s/σ): ∂²T/∂τ² of a second-order dual
/// matches a central difference of the dual's ∂T/∂τ, the difference shrinking like h².
#[test]
fn a_second_order_dual_in_tau_sees_accelerations() {
    use derivcheck::model::fields;
    use num_dual::Dual2_64;
    let moving = [([0.3, -0.2], 0.1), ([-0.25, 0.1], -0.2), ([0.1, 0.3], 0.05)];
    let mut ps = relativistic_scene().particles;
    for (p, (a, rate)) in ps.iter_mut().zip(moving) {
        p.acceleration = a;
        p.s_over_sigma_rate = rate;
    }
    let scene = Scene::new(2.7, 0.8, conformal(2.5), ps).unwrap();
    let p = [2.8, 0.1, 0.2];
    let first = dual::gradients(&scene, p).unwrap();
    let est = derivcheck::diff::analytic::gradients(&scene, p).unwrap();
    let t =
        fields(&scene, Dual2_64::from_re(p[0]).derivative(), Dual2_64::from_re(p[1]), Dual2_64::from_re(p[2])).unwrap();
    for (f, d) in t.to_array().iter().enumerate() {
        let bound = derivcheck::diff::agreement::rounding_bound(est.error[f][0]);
        assert!((d.v1 - first.grads[f][0]).abs() <= bound, "field {f} d_tau");
    }
    let dt = |tau: f64| dual::gradients(&scene, [tau, p[1], p[2]]).unwrap().grad_T()[0];
    let err = |h: f64| (t.T.v2 - (dt(p[0] + h) - dt(p[0] - h)) / (2.0 * h)).abs();
    let (e1, e2) = (err(2e-3), err(1e-3));
    assert!(e2 < e1 / 3.0, "{e1:e} {e2:e} (T'' = {})", t.T.v2);
}

/// The agreement bounds decide, both ways: moving a method's result to 1.5× its bound from
/// the dual one is reported (with everything a reader needs to reproduce it), to 0.5× not.
#[test]
fn a_disagreement_is_reported_beyond_the_bound_and_not_within() {
    use derivcheck::diff::agreement::{FD_ESTIMATE_TRUST, rounding_bound};
    let scene = relativistic_scene();
    let p = [2.75, 0.1, 0.2];
    let w = with_fault(&scene, p, Fault::None);
    assert!(disagreements(&scene, p, &w).is_empty());
    let (f, k) = (0, 1); // ∂T/∂x
    let rounding = rounding_bound(w.analytic.error[f][k]);
    let bounds = [("analytic", rounding), ("fd", FD_ESTIMATE_TRUST * w.fd.error[f][k] + rounding)];
    for (method, bound) in bounds {
        assert!(bound > 0.0 && bound < 1e-3 * w.dual.grads[f][k].abs(), "{method}: {bound:e}");
        for (factor, reported) in [(1.5, true), (0.5, false)] {
            let mut moved = w;
            let target = if method == "analytic" { &mut moved.analytic } else { &mut moved.fd };
            target.result.grads[f][k] = w.dual.grads[f][k] + factor * bound;
            let d = disagreements(&scene, p, &moved);
            assert_eq!(
                d.iter().any(|x| x.method == method && x.field == "T" && x.component == "d_x"),
                reported,
                "{method} at {factor}× its bound: {d:?}"
            );
            if reported {
                let text = d[0].to_string();
                for part in ["T d_x", method, "allowed", "tau0"] {
                    assert!(text.contains(part), "`{part}` missing from: {text}");
                }
            }
        }
    }
}

/// A cache of own densities taken at another τ is not used: the result is the uncached one.
#[test]
fn own_densities_from_another_time_are_ignored() {
    use derivcheck::diff::analytic::{gradients, gradients_with, own_densities};
    let scene = relativistic_scene();
    let p = [2.75, 0.1, 0.2];
    let plain = gradients(&scene, p).unwrap();
    let same = gradients_with(&scene, p, Fault::None, Some(&own_densities(&scene, p[0]))).unwrap();
    let other = gradients_with(&scene, p, Fault::None, Some(&own_densities(&scene, p[0] + 0.05))).unwrap();
    assert_eq!(same.result, plain.result);
    assert_eq!(other.result, plain.result);
    assert_eq!(other.error, plain.error);
}

/// The three paths' field values agree too (the checks compare derivatives; a report of the
/// fields themselves must not differ by path): within the rounding bound of the analytic
/// value's scale (near the support's edge W ∝ (2 − q)³ is formed by cancellation, and the
/// scale says so), over relativistic scenes of both kinds.
#[test]
fn the_three_paths_give_the_same_field_values() {
    use derivcheck::diff::agreement::rounding_bound;
    use derivcheck::model::random::{SceneOptions, random_points, random_scene, rng};
    let mut r = rng(31);
    let mut n = 0;
    for k in 0..30 {
        let scene = random_scene(&mut r, SceneOptions { max_particles: 24, bulk: k % 2 == 0, max_speed: 0.95 });
        for p in random_points(&scene, &mut r, 3) {
            let Ok(w) = derivcheck::diff::agreement::three_ways(&scene, p) else { continue };
            for f in 0..6 {
                let d = w.dual.values[f];
                assert!(d.is_finite());
                for (method, v) in [("analytic", w.analytic.result.values[f]), ("fd", w.fd.result.values[f])] {
                    let bound = rounding_bound(w.analytic.value_error[f]);
                    assert!((v - d).abs() <= bound, "{method} field {f}: {v} against {d} (bound {bound:e})");
                }
                // fd's own bound of its value (its rounding model, VALUE_ROUNDING_ULPS ε|v|) bounds
                // it too, and is no looser than the analytic path's propagated scale of the value.
                let own = w.fd.value_error[f];
                assert!((w.fd.result.values[f] - d).abs() <= own, "fd field {f}: own bound {own:e}");
                assert!(own <= rounding_bound(w.analytic.value_error[f]), "fd field {f}: own bound {own:e}");
                // And no smaller than the half ulp that rounding the value once leaves.
                assert!(own >= 0.5 * f64::EPSILON * d.abs(), "fd field {f}: own bound {own:e}");
            }
            n += 1;
        }
    }
    assert!(n > 40, "{n}");
}

/// Each planted fault is exactly the slip its name says, in ∂s alone: flipping the sign of
/// s ∂γ/γ adds 2 s ∂γ/γ; dropping its 1/γ adds s ∂γ/γ − s ∂γ (to the rounding of the terms).
#[test]
fn the_planted_faults_are_the_slips_they_name() {
    let scene = relativistic_scene();
    let p = [2.8, 0.1, 0.2];
    let (s, gamma) = (1, 5);
    let right = gradients_with_fault(&scene, p, Fault::None).unwrap().result;
    let (sv, g) = (right.values[s], right.values[gamma]);
    assert!(g > 1.2, "a relativistic point: γ = {g}");
    for (fault, slip) in [(Fault::FlipGammaTermSign, 2.0 * sv / g), (Fault::DropInverseGamma, sv / g - sv)] {
        let wrong = gradients_with_fault(&scene, p, fault).unwrap().result;
        for k in 0..3 {
            let dg = right.grads[gamma][k];
            let want = slip * dg;
            let got = wrong.grads[s][k] - right.grads[s][k];
            let scale = wrong.grads[s][k].abs() + right.grads[s][k].abs() + want.abs();
            assert!(want.abs() > 1e-3 * scale, "{fault:?} {k}: the slip is visible");
            assert!((got - want).abs() <= 64.0 * f64::EPSILON * scale, "{fault:?} {k}: {got:e} against {want:e}");
        }
        assert_eq!(wrong.values, right.values, "{fault:?}");
        for f in [2, 3, 4, 5] {
            assert_eq!(wrong.grads[f], right.grads[f], "{fault:?}: field {f} untouched");
        }
    }
}
