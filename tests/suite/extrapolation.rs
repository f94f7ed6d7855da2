//! Ridders' tableau (`fd::ridders_extrapolate`) on sequences of central differences whose
//! tableau can be worked out by hand, steps h_i = 2^-i: each case pins which entry is
//! chosen and its estimate, and each makes one part of the estimate decide. Exact binary
//! values keep the tableau exact, so the expectations are the derivations' numbers.

use derivcheck::diff::fd::ridders_extrapolate;

/// The tableau's result for differences d[i] with roundings rho[i] (one component).
fn extrapolate(d: impl Fn(usize) -> f64, rho: impl Fn(usize) -> f64) -> (f64, f64) {
    let mut i = 0;
    let first = ([d(0)], [rho(0)]);
    let (best, error) = ridders_extrapolate::<1, ()>(first, || {
        i += 1;
        Ok(([d(i)], [rho(i)]))
    })
    .unwrap();
    (best[0], error[0])
}

const R: f64 = 1.0 / 1048576.0; // 2^-20, a rounding unit for the cases with rounding
const TAIL: f64 = 4.0 / 3.0; // 1 / (1 − 2^-2)
const A1: f64 = 5.0 / 3.0; // rounding amplified by one extrapolation: (4 + 1) / (4 − 1)

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 4.0 * f64::EPSILON * b.abs()
}

/// Clean h² convergence (d_i = a 4^-i, limit 0): every order ≥ 1 is exact, so (2, 1)'s
/// only disagreement is with (1, 0), Ridders' diagonal neighbour, at a/4; its estimate
/// a/4 · TAIL + 4R · A1 = 8R (a = 4R) beats (3, 1)'s 41R/3 and (3, 2)'s 8R · A1 · 17/15.
#[test]
fn clean_convergence_is_judged_by_the_diagonal_neighbour() {
    let a = 4.0 * R;
    let (best, error) = extrapolate(|i| a * 0.25f64.powi(i as i32), |i| R * 2f64.powi(i as i32));
    assert_eq!(best, 0.0);
    assert!(close(error, a / 4.0 * TAIL + 4.0 * R * A1), "{error:e} against {:e}", 8.0 * R);
}

/// Alternating noise (d_i = (−1)^i ε about the limit 0, no rounding given): the order-j
/// entries are ± ε A_j, each differing from its same-order neighbours by 2 ε A_j. The first
/// entry of order 1 is chosen, (5/3) ε, with the estimate 2 · (5/3) ε · TAIL = (40/9) ε:
/// the geometric tail's factor decides it.
#[test]
fn noise_is_judged_with_the_tail_factor() {
    let eps = R * R;
    let sign = |i: usize| if i % 2 == 0 { 1.0 } else { -1.0 };
    let (best, error) = extrapolate(|i| sign(i) * eps, |_| 0.0);
    assert!(close(best, A1 * eps), "{best:e}");
    assert!(close(error, 2.0 * A1 * eps * TAIL), "{error:e} against {:e}", 40.0 / 9.0 * eps);
}

/// A limit that changes at a smaller step (d = 1 for steps 0–2, then 2: a knot that leaves
/// the stencil): every entry from steps 0–2 alone agrees with its larger-step neighbours, and
/// only the next smaller step's entry, (3, 1) = 7/3, shows that (2, 1) = 1 is not the limit.
/// The first entry with no disagreement is (5, 1), the right limit 2, with estimate 0.
#[test]
fn a_limit_that_moves_at_smaller_steps_is_seen_by_the_smaller_step() {
    let (best, error) = extrapolate(|i| if i < 3 { 1.0 } else { 2.0 }, |_| 0.0);
    assert_eq!((best, error), (2.0, 0.0));
}

/// A spoiled first step (d_0 = 0, then 1): (2, 1) = 1 is right, but the larger step's
/// entry (1, 1) = 4/3 disagrees by 1/3, which the estimate counts; (3, 1) agrees with all
/// its neighbours and is chosen with its rounding alone, 8R · A1 (not (2, 1)'s 4R · A1).
#[test]
fn a_spoiled_larger_step_is_seen_by_the_larger_step() {
    let (best, error) = extrapolate(|i| if i == 0 { 0.0 } else { 1.0 }, |i| R * 2f64.powi(i as i32));
    assert_eq!(best, 1.0);
    assert_eq!(error, 8.0 * R * A1);
}

/// h² and h⁴ together (d_i = 4^-i + 16^-i, exact in binary for every step used): order 1
/// leaves −4 · 16^-i, order 2 removes it exactly (its factor is 16 = 4²), so the first entry
/// whose neighbours all agree is (4, 3), chosen with its rounding alone, amplified by three
/// extrapolations: 16R · (5/3)(17/15)(65/63). A tableau whose order-2 factor were not 4²
/// would reach exact agreement only at a higher order and a smaller step.
#[test]
fn a_second_order_term_is_removed_by_the_second_extrapolation() {
    let (best, error) = extrapolate(|i| 0.25f64.powi(i as i32) + 0.0625f64.powi(i as i32), |i| R * 2f64.powi(i as i32));
    assert_eq!(best, 0.0);
    let want = 16.0 * R * A1 * (17.0 / 15.0) * (65.0 / 63.0);
    assert!(close(error, want), "{error:e} against {want:e}");
}

/// Rounding that the model understates and the coarse rows do not show (d = 0 for steps
/// 0–13, then (−1)^i c R 2^i with c = 8 against the model's ρ_i = R 2^i: noise c times the
/// model's, seen only where the steps are smallest, as beside the support's edge). From row 16
/// on, where T[i][1] and T[i−1][1] are both noise, their difference is exactly c times its
/// bound from the model, (4ρ_i + 5ρ_{i−1} + ρ_{i−2})/3 = (9/4) R 2^i; rows 14–15 give less.
/// So the roundings are scaled by c: the chosen entry (2, 1) = 0, whose neighbours all agree,
/// has the estimate 4R · c · A1, not the model's 4R · A1.
#[test]
fn rounding_above_the_model_is_measured_in_the_finest_rows() {
    let c = 8.0;
    let sign = |i: usize| if i % 2 == 0 { 1.0 } else { -1.0 };
    let (best, error) =
        extrapolate(|i| if i < 14 { 0.0 } else { sign(i) * c * R * 2f64.powi(i as i32) }, |i| R * 2f64.powi(i as i32));
    assert_eq!(best, 0.0);
    assert!(close(error, 4.0 * R * c * A1), "{error:e} against {:e}", 4.0 * R * c * A1);
}
