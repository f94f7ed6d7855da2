//! Appendix A as property tests over random timelike u (γ up to 100) in the Minkowski and
//! Milne metrics, with tolerances scaled to the size of the terms (they grow like γ⁴).

use derivcheck::catalogue::appendix_a::AppCtx;
use derivcheck::catalogue::{Check, appendix};
use derivcheck::check::lines::{absolute_residual, relative_residual, tolerance};
use proptest::prelude::*;

fn velocity() -> impl Strategy<Value = (f64, [f64; 3], f64)> {
    (0.0..2.0f64, -1.0..1.0f64, 0.0..std::f64::consts::TAU, 0.2..10.0f64).prop_map(|(lg, z, phi, tau)| {
        let rho = (1.0 - z * z).sqrt();
        (10f64.powf(lg), [rho * phi.cos(), rho * phi.sin(), z], tau)
    })
}

fn all_lines() -> Vec<(String, derivcheck::catalogue::Line)> {
    appendix()
        .into_iter()
        .flat_map(|e| {
            let Check::Lines(lines) = e.check;
            lines.into_iter().enumerate().map(move |(k, l)| (format!("{} line {}", e.id, k + 1), l))
        })
        .collect()
}

proptest! {
    #[test]
    fn every_line_holds_to_the_scale_of_its_terms((gamma, dir, tau) in velocity()) {
        for ctx in [AppCtx::minkowski(gamma, dir), AppCtx::milne(gamma, dir, tau)] {
            let c = ctx.u.dot(&ctx.ul);
            prop_assert!((c - 1.0).abs() <= 8.0 * f64::EPSILON * ctx.u.abs().dot(&ctx.ul.abs()), "u·u = {c}");
            for (name, line) in all_lines() {
                let rel = relative_residual(&line, &ctx);
                prop_assert!(rel <= tolerance(), "{name} in {} at γ = {gamma}: {rel:e}", ctx.metric);
            }
        }
    }
}

/// Where accuracy goes as γ grows: absolute residuals grow (like γ⁴ for A1, faster for the
/// rank-4 projector), relative to the terms they stay at rounding.
#[test]
fn absolute_accuracy_is_lost_as_gamma_grows_relative_is_not() {
    let a1 = all_lines().into_iter().find(|(n, _)| n == "A1 line 2").unwrap().1;
    let dir = [0.48, 0.6, 0.64];
    let at = |g: f64| {
        let c = AppCtx::minkowski(g, dir);
        (absolute_residual(&a1, &c), relative_residual(&a1, &c))
    };
    let (abs_low, rel_low) = at(1.5);
    let (abs_high, rel_high) = at(100.0);
    assert!(abs_high > abs_low, "{abs_low:e} {abs_high:e}");
    assert!(abs_high <= 64.0 * f64::EPSILON * 100f64.powi(4) * 4.0, "{abs_high:e}");
    assert!(rel_low <= tolerance() && rel_high <= tolerance());
}
