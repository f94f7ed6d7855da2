//! The normal of Eqs. 307–308: as printed and covariant; unit where defined, named errors
//! where not.

use crate::common;

use common::*;
use derivcheck::check::normal::printed_normal;
use derivcheck::diff::dual;
use derivcheck::error::NormalError;
use derivcheck::model::normal::{covariant_unit_normal, minkowski_dot};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

proptest! {
    #![proptest_config(ProptestConfig { failure_persistence: persistence(), ..ProptestConfig::default() })]
    #[test]
    fn both_forms_are_unit_where_defined(scene in scene(20, true), spec in point_spec()) {
        let p = point(&scene, spec);
        let Ok(g) = dual::gradients(&scene, p) else { return Ok(()) };
        let dt = g.grad_T();
        // Eqs. 307-308 as read from the excerpt.
        let printed = printed_normal(&crate::common::excerpt(), &scene, p).unwrap();
        let e2: f64 = printed.iter().map(|x| x * x).sum();
        // A sum of three squares of correctly rounded quotients: a few ε.
        prop_assert!((e2 - 1.0).abs() <= 8.0 * EPS, "{e2}");
        match covariant_unit_normal(dt, [0.0; 3]) {
            Ok(n) => {
                let m2 = minkowski_dot(n.n, n.n);
                let sign = if n.timelike { 1.0 } else { -1.0 };
                // Relative to the Euclidean size of n, which can exceed 1 near null.
                let scale: f64 = n.n.iter().map(|x| x * x).sum();
                prop_assert!((m2 - sign).abs() <= 8.0 * EPS * scale, "{m2} vs {sign}");
            }
            Err(NormalError::NullSurface { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }
}

#[test]
fn a_vanishing_gradient_has_no_normal() {
    assert_eq!(covariant_unit_normal([0.0; 3], [0.0; 3]), Err(NormalError::GradientVanishes));
    // Smaller than its own uncertainty: indistinguishable from zero.
    assert_eq!(covariant_unit_normal([1e-20, 0.0, 0.0], [1e-18; 3]), Err(NormalError::GradientVanishes));
    // |∂T| against the norm of its uncertainty: equal is zero within it; 0.6 of it is not zero,
    // but the square 1 is then within its first-order slack 2·1·0.6: a null surface.
    assert_eq!(covariant_unit_normal([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]), Err(NormalError::GradientVanishes));
    assert_eq!(
        covariant_unit_normal([1.0, 0.0, 0.0], [0.6, 0.0, 0.0]),
        Err(NormalError::NullSurface { relative_square: 1.0 })
    );
    assert_eq!(
        covariant_unit_normal([0.0, 0.0, 1.0], [0.0, 0.0, 0.6]),
        Err(NormalError::NullSurface { relative_square: -1.0 })
    );
    // The square relative to |∂T|²: (2.25 − 0.5625)/(2.25 + 0.5625) = 0.6.
    assert_eq!(
        covariant_unit_normal([1.5, 0.75, 0.0], [0.9, 0.9, 0.0]),
        Err(NormalError::NullSurface { relative_square: 0.6 })
    );
}

#[test]
fn a_null_surface_has_no_unit_normal() {
    assert!(matches!(covariant_unit_normal([1.0, 0.6, 0.8], [0.0; 3]), Err(NormalError::NullSurface { .. })));
    // Null within the uncertainty of the gradient, though not exactly.
    assert!(matches!(covariant_unit_normal([1.0 + 1e-10, 0.6, 0.8], [1e-9; 3]), Err(NormalError::NullSurface { .. })));
    // The printed form normalizes with the Euclidean norm and is defined there.
}

/// The normal does not depend on the gradient's size, so a scene's units cannot break it:
/// gradients whose squares overflow or underflow f64 give the normal of the same direction
/// (a gradient of 10⁻¹⁷⁰ has no square in f64; exactly 0 and non-finite have no normal).
#[test]
fn the_normal_is_the_same_at_any_size_of_gradient() {
    for dir in [[3.0, 1.0, 2.0], [0.5, 1.0, -0.25], [1.0, 0.6, 0.7]] {
        let unit = covariant_unit_normal(dir, [0.0; 3]).unwrap();
        for size in [1e-320, 1e-170, 1e170, 1e300] {
            let n = covariant_unit_normal(dir.map(|c| c * size), [0.0; 3]).unwrap();
            assert_eq!(n.timelike, unit.timelike);
            // Each scaled component is one rounding off (the subnormal ones several ulps
            // of 1e-320, i.e. relative 1e-4): 4ε, or 1e-3 at 1e-320.
            let tol = if size < 1e-300 { 1e-3 } else { 4.0 * EPS };
            for k in 0..3 {
                assert!((n.n[k] - unit.n[k]).abs() <= tol * unit.n[k].abs(), "{dir:?} × {size}: {:?}", n.n);
            }
        }
        // The uncertainty scales with it: as uncertain as the gradient, no normal.
        let huge = dir.map(|c| c * 1e300);
        assert_eq!(covariant_unit_normal(huge, huge), Err(NormalError::GradientVanishes));
    }
    for bad in [[f64::NAN, 1.0, 0.0], [f64::INFINITY, 1.0, 0.0], [0.0, -0.0, 0.0]] {
        assert_eq!(covariant_unit_normal(bad, [0.0; 3]), Err(NormalError::GradientVanishes), "{bad:?}");
    }
    // Null at 10³⁰⁰: its square is reported relative to |dT|², finite.
    match covariant_unit_normal([1e300, 0.6e300, 0.8e300], [0.0; 3]) {
        Err(e @ NormalError::NullSurface { relative_square }) => {
            assert!(relative_square.abs() <= 8.0 * EPS, "{relative_square}");
            assert!(!e.to_string().contains("inf") && !e.to_string().contains("NaN"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn timelike_and_spacelike_normals() {
    let n = covariant_unit_normal([2.0, 0.3, 0.4], [0.0; 3]).unwrap();
    assert!(n.timelike);
    let n = covariant_unit_normal([0.1, 0.3, 0.4], [0.0; 3]).unwrap();
    assert!(!n.timelike);
}
