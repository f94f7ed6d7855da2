//! The normal of Eqs. 307–308: as printed and covariant; unit where defined, named errors
//! where not.

use crate::common;

use common::*;
use derivcheck::check::normal::printed_normal;
use derivcheck::check::program::Program;
use derivcheck::diff::dual;
use derivcheck::error::NormalError;
use derivcheck::model::normal::{covariant_unit_normal, minkowski_dot};
use proptest::prelude::*;

const EPS: f64 = f64::EPSILON;

proptest! {
    #[test]
    fn both_forms_are_unit_where_defined(scene in scene(20, true), spec in point_spec()) {
        let p = point(&scene, spec);
        let Ok(g) = dual::gradients(&scene, p) else { return Ok(()) };
        let dt = g.grad_T();
        // Eqs. 307-308 as read from the excerpt.
        let printed = printed_normal(&Program::excerpt(), &scene, p).unwrap();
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
}

#[test]
fn a_null_surface_has_no_unit_normal() {
    assert!(matches!(covariant_unit_normal([1.0, 0.6, 0.8], [0.0; 3]), Err(NormalError::NullSurface { .. })));
    // Null within the uncertainty of the gradient, though not exactly.
    assert!(matches!(covariant_unit_normal([1.0 + 1e-10, 0.6, 0.8], [1e-9; 3]), Err(NormalError::NullSurface { .. })));
    // The printed form normalizes with the Euclidean norm and is defined there.
}

#[test]
fn timelike_and_spacelike_normals() {
    let n = covariant_unit_normal([2.0, 0.3, 0.4], [0.0; 3]).unwrap();
    assert!(n.timelike);
    let n = covariant_unit_normal([0.1, 0.3, 0.4], [0.0; 3]).unwrap();
    assert!(!n.timelike);
}
