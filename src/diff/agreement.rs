//! Do the three derivative paths agree? Decided from error estimates, not fixed tolerances:
//! - analytic vs dual: within AGREEMENT_ULPS · ε times the rounding scale of the terms;
//! - fd vs dual: within the fd method's own error estimate (trusted to FD_ESTIMATE_TRUST),
//!   plus the same rounding floor.

use crate::diff::{Estimated, FieldGradients, analytic, dual, fd};
use crate::error::FieldError;
use crate::model::{FIELD_NAMES, Scene};

/// Both the analytic and dual results carry rounding of order ε per operation relative to
/// the terms' scale; the longest chain (T ← s ← γ ← ṽ ← σ_i) is ≲ 16 roundings deep per
/// method, two methods: 32.
pub const AGREEMENT_ULPS: f64 = 32.0;

/// The bound on the rounding difference between two exact paths whose terms have rounding
/// scale `scale` (see AGREEMENT_ULPS).
pub fn rounding_bound(scale: f64) -> f64 {
    AGREEMENT_ULPS * f64::EPSILON * scale
}

/// How far an fd error estimate is trusted: the project's stated accuracy target for
/// Richardson is "actual error within 10× of its own estimate" (docs/performance.md, "Against the targets", measured by
/// `tests/suite/stability.rs`: over ~36,000 sampled components the largest ratio is 1.5,
/// just inside the support edge. There W ∝ (2 − q)³ rounds far worse than the fd rounding
/// model assumes, and the tableau measures that rounding; before it did, the same sample
/// reached 50 there).
pub const FD_ESTIMATE_TRUST: f64 = 10.0;

pub const COMPONENTS: [&str; 3] = ["d_tau", "d_x", "d_y"];

/// One field component on which two paths disagree beyond their error bound.
#[derive(Clone, Debug, PartialEq)]
pub struct Disagreement {
    pub field: &'static str,
    pub component: &'static str,
    /// The method compared against the dual reference.
    pub method: &'static str,
    pub analytic: f64,
    pub dual: f64,
    pub fd: f64,
    pub bound: f64,
    /// A scene file and point that reproduce it.
    pub scene_toml: String,
    pub point: [f64; 3],
}

impl std::fmt::Display for Disagreement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} {} ({} vs dual): analytic {:e}, dual {:e}, fd {:e}, allowed {:e}\nat (tau, x, y) = {:?} in scene:\n{}",
            self.field,
            self.component,
            self.method,
            self.analytic,
            self.dual,
            self.fd,
            self.bound,
            self.point,
            self.scene_toml
        )
    }
}

/// The three results at one point.
#[derive(Clone, Copy, Debug)]
pub struct ThreeWays {
    pub analytic: Estimated,
    pub dual: FieldGradients,
    pub fd: Estimated,
}

pub fn three_ways(scene: &Scene, point: [f64; 3]) -> Result<ThreeWays, FieldError> {
    Ok(ThreeWays {
        analytic: analytic::gradients(scene, point)?,
        dual: dual::gradients(scene, point)?,
        fd: fd::richardson(scene, point)?,
    })
}

/// Compares `analytic` and `fd` each against `dual`; an empty list means agreement.
pub fn disagreements(scene: &Scene, point: [f64; 3], w: &ThreeWays) -> Vec<Disagreement> {
    let mut out = Vec::new();
    for f in 0..6 {
        for k in 0..3 {
            let (a, d, x) = (w.analytic.result.grads[f][k], w.dual.grads[f][k], w.fd.result.grads[f][k]);
            let rounding = rounding_bound(w.analytic.error[f][k]);
            let checks = [("analytic", a, rounding), ("fd", x, FD_ESTIMATE_TRUST * w.fd.error[f][k] + rounding)];
            for (method, value, bound) in checks {
                // `!(≤)` so that a NaN anywhere counts as disagreement.
                if !((value - d).abs() <= bound) {
                    out.push(Disagreement {
                        field: FIELD_NAMES[f],
                        component: COMPONENTS[k],
                        method,
                        analytic: a,
                        dual: d,
                        fd: x,
                        bound,
                        scene_toml: scene.to_toml(),
                        point,
                    });
                }
            }
        }
    }
    out
}

/// Evaluates the three paths at `point` and compares them.
pub fn check_point(scene: &Scene, point: [f64; 3]) -> Result<Vec<Disagreement>, FieldError> {
    Ok(disagreements(scene, point, &three_ways(scene, point)?))
}
