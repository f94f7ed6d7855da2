//! Finite differences of the f64 field definitions, each with an error estimate:
//! - `central`: 2-point central stencil at the rounding/truncation balance step ε^{1/3} L;
//! - `five_point`: the 4th-order 5-point stencil at ε^{1/5} L;
//! - `richardson`: Ridders' extrapolation of central differences over a shrinking step,
//!   which returns the error estimate from its own tableau.
//!
//! L is the scale on which the fields vary: the kernel length h in x and y; min(τ, h) in τ
//! (the 1/τ of s = s*/(τγ), and kernel motion at |v| < 1). The fixed stencils' estimate is
//! a priori: the rounding at their step, which balances one ulp of rounding against a
//! truncation of order |f|(h/L)^k/L (derivatives of order |f|/L^k). With the value rounding
//! assumed below (VALUE_ROUNDING_ULPS), that truncation is 1/192 (central) and 1/1440
//! (five-point) of the rounding term at the step, so it is not added. Richardson's estimate
//! is a posteriori.

use super::{Estimated, FieldGradients};
use crate::error::FieldError;
use crate::model::{OwnDensities, Scene, fields_with};

const EPS: f64 = f64::EPSILON;

/// Field values (f64 path) at a point, with a rounding scale from the value itself.
fn eval(scene: &Scene, p: [f64; 3], cache: Option<&OwnDensities>) -> Result<[f64; 6], FieldError> {
    fields_with(scene, p[0], p[1], p[2], cache).map(|f| f.to_array()).map_err(|e| FieldError::FdDomain(Box::new(e)))
}

/// The three estimators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stencil {
    Central,
    FivePoint,
    Richardson,
}

/// `stencil`'s result at `point`, reusing the f64 own densities `cache` (taken at this τ,
/// `OwnDensities::values`) for the x and y steps.
pub fn estimate(
    scene: &Scene,
    point: [f64; 3],
    stencil: Stencil,
    cache: Option<&OwnDensities>,
) -> Result<Estimated, FieldError> {
    match stencil {
        Stencil::Central => fixed(scene, point, 1.0 / 3.0, &[(1.0, 1.0), (-1.0, -1.0)], 2.0, cache),
        Stencil::FivePoint => {
            fixed(scene, point, 1.0 / 5.0, &[(2.0, -1.0), (1.0, 8.0), (-1.0, -8.0), (-2.0, 1.0)], 12.0, cache)
        }
        Stencil::Richardson => ridders(scene, point, cache),
    }
}

/// Variation scale L per coordinate.
pub fn scales(scene: &Scene, point: [f64; 3]) -> [f64; 3] {
    [point[0].min(scene.h), scene.h, scene.h]
}

/// Makes `x + step` exactly representable relative to `x`, so the stencil spacing is exact.
fn exact_step(x: f64, step: f64) -> f64 {
    (x + step) - x
}

fn shifted(p: [f64; 3], k: usize, by: f64) -> [f64; 3] {
    let mut q = p;
    q[k] += by;
    q
}

/// Rounding in one value, relative: the field evaluation is a few dozen roundings deep.
const VALUE_ROUNDING_ULPS: f64 = 32.0;

/// The values' own error under that model.
fn value_rounding(values: &[f64; 6]) -> [f64; 6] {
    values.map(|v| VALUE_ROUNDING_ULPS * EPS * v.abs())
}

/// The fixed stencils share this shape: per coordinate, a combination of shifted values.
fn fixed(
    scene: &Scene,
    point: [f64; 3],
    step_exponent: f64,
    taps: &[(f64, f64)],
    divisor: f64,
    cache: Option<&OwnDensities>,
) -> Result<Estimated, FieldError> {
    let base = eval(scene, point, cache)?;
    let l = scales(scene, point);
    let mut grads = [[0.0; 3]; 6];
    let mut error = [[0.0; 3]; 6];
    for k in 0..3 {
        let h = exact_step(point[k], EPS.powf(step_exponent) * l[k]);
        let mut acc = [0.0; 6];
        let mut abs = [0.0; 6];
        for &(offset, weight) in taps {
            let v = eval(scene, shifted(point, k, offset * h), cache)?;
            for f in 0..6 {
                acc[f] += weight * v[f];
                abs[f] += (weight * v[f]).abs();
            }
        }
        for f in 0..6 {
            grads[f][k] = acc[f] / (divisor * h);
            error[f][k] = VALUE_ROUNDING_ULPS * EPS * abs[f] / (divisor * h);
        }
    }
    let out = Estimated { result: FieldGradients { values: base, grads }, error, value_error: value_rounding(&base) };
    super::finite("fd", &out.result, Some(&out.error), point)?;
    Ok(out)
}

/// Central difference (f(x+h) − f(x−h))/(2h). Truncation h²f'''/6 ≈ |f| (h/L)²/6 / L.
pub fn central(scene: &Scene, point: [f64; 3]) -> Result<Estimated, FieldError> {
    estimate(scene, point, Stencil::Central, None)
}

/// (−f(x+2h) + 8f(x+h) − 8f(x−h) + f(x−2h))/(12h). Truncation h⁴f⁽⁵⁾/30 ≈ |f| (h/L)⁴/30 / L.
pub fn five_point(scene: &Scene, point: [f64; 3]) -> Result<Estimated, FieldError> {
    estimate(scene, point, Stencil::FivePoint, None)
}

/// Ridders: step shrink factor and tableau depth (Numerical Recipes' choice).
const RIDDERS_SHRINK: f64 = 2.0;
const RIDDERS_DEPTH: usize = 20;
/// Initial step as a fraction of L: large enough for the tableau to have room to shrink.
const RIDDERS_FIRST_STEP: f64 = 0.1;
/// The finest rows, whose first extrapolations measure the values' rounding (see
/// `ridders_extrapolate`).
const NOISE_ROWS: usize = 6;

/// A sequence converging at least like h² (central differences of a C² function with a
/// bounded third derivative) has a remaining error ≤ |last change| / (1 − shrink⁻²).
const TAIL: f64 = 1.0 / (1.0 - 1.0 / RIDDERS_SHRINK / RIDDERS_SHRINK);

/// Central differences at a given step, with their rounding error.
fn central_at(
    scene: &Scene,
    point: [f64; 3],
    k: usize,
    h: f64,
    cache: Option<&OwnDensities>,
) -> Result<([f64; 6], [f64; 6]), FieldError> {
    let up = eval(scene, shifted(point, k, h), cache)?;
    let down = eval(scene, shifted(point, k, -h), cache)?;
    Ok((
        std::array::from_fn(|f| (up[f] - down[f]) / (2.0 * h)),
        std::array::from_fn(|f| VALUE_ROUNDING_ULPS * EPS * (up[f].abs() + down[f].abs()) / (2.0 * h)),
    ))
}

/// Ridders' extrapolation to step 0 of central differences, per field and coordinate,
/// with an error estimate from its own tableau (plus the rounding at the chosen step,
/// amplified by the extrapolation weights).
///
/// The fields are only C² (the third derivative of W jumps at the knots q = 1, 2, and |r|³
/// at q = 0). While a knot lies inside the stencil the tableau can converge smoothly to a
/// wrong limit, so an entry's estimate compares it with its neighbours on both sides in
/// step size: Ridders' diagonal one (one step larger, one order lower), plus the same order
/// at the next larger and the next smaller step. The whole tableau is built (down to
/// ~10⁻⁶ L) before choosing, so that the rows whose stencils no longer reach the knot take
/// part.
///
/// The rounding is not always the model's VALUE_ROUNDING_ULPS ε|f|: just inside the support
/// edge W ∝ (2 − q)³ is a cancellation, and a point alone in one particle's support there has
/// fields rounded ~ε/(2 − q) relative (5·10³ times the model at 2 − q = 2.5·10⁻⁶, where the
/// first step that stays in the support is 1.5·10⁻⁶). Its noise can happen to agree between
/// rows, so the tableau measures it in its finest rows and scales the model up to it.
pub fn richardson(scene: &Scene, point: [f64; 3]) -> Result<Estimated, FieldError> {
    estimate(scene, point, Stencil::Richardson, None)
}

fn ridders(scene: &Scene, point: [f64; 3], cache: Option<&OwnDensities>) -> Result<Estimated, FieldError> {
    let base = eval(scene, point, cache)?;
    let l = scales(scene, point);
    let mut grads = [[0.0; 3]; 6];
    let mut error = [[f64::INFINITY; 3]; 6];
    for k in 0..3 {
        let mut h = exact_step(point[k], RIDDERS_FIRST_STEP * l[k]);
        // Step adaptation: where the first stencil leaves the domain (ṽ ≥ 1 nearby, the
        // support's edge, τ ≤ 0), start the tableau at the first step that fits.
        let mut first = central_at(scene, point, k, h, cache);
        for _ in 0..RIDDERS_DEPTH {
            if first.is_ok() {
                break;
            }
            h = exact_step(point[k], h / RIDDERS_SHRINK);
            first = central_at(scene, point, k, h, cache);
        }
        let first = first?;
        let (g, e) = ridders_extrapolate(first, || {
            h = exact_step(point[k], h / RIDDERS_SHRINK);
            central_at(scene, point, k, h, cache)
        })?;
        for f in 0..6 {
            (grads[f][k], error[f][k]) = (g[f], e[f]);
        }
    }
    let out = Estimated { result: FieldGradients { values: base, grads }, error, value_error: value_rounding(&base) };
    super::finite("fd", &out.result, Some(&out.error), point)?;
    Ok(out)
}

/// Ridders' tableau over central differences at steps shrinking by `RIDDERS_SHRINK`: `first`
/// is the difference (and its rounding) at the first step, `next` gives those at each
/// following step. Per component, the entry with the smallest error estimate and that
/// estimate: its largest difference from its neighbours in the tableau times `TAIL`, plus
/// the rounding at its step amplified by the extrapolation weights — the given rounding, or
/// where the finest rows show more, scaled up to what they show.
pub fn ridders_extrapolate<const N: usize, E>(
    first: ([f64; N], [f64; N]),
    mut next: impl FnMut() -> Result<([f64; N], [f64; N]), E>,
) -> Result<([f64; N], [f64; N]), E> {
    let shrink2 = RIDDERS_SHRINK * RIDDERS_SHRINK;
    // table[i][j]: extrapolation of order j from steps i−j..=i; rounding[i]: the rounding of
    // the step-i central difference.
    let mut table = vec![[[0.0f64; N]; RIDDERS_DEPTH]; RIDDERS_DEPTH];
    let mut rounding = vec![[0.0f64; N]; RIDDERS_DEPTH];
    (table[0][0], rounding[0]) = first;
    for i in 0..RIDDERS_DEPTH {
        if i > 0 {
            (table[i][0], rounding[i]) = next()?;
        }
        let mut fac = shrink2;
        for j in 1..=i {
            for f in 0..N {
                table[i][j][f] = (table[i][j - 1][f] * fac - table[i - 1][j - 1][f]) / (fac - 1.0);
            }
            fac *= shrink2;
        }
    }
    // How far the values' real rounding exceeds the model, measured where nothing else is
    // left: in the finest rows' first extrapolations T[i][1] = (4 d_i − d_{i−1})/3 the h² term
    // is gone and the h⁴ one is below 10⁻²⁰ of the field's scale (steps ≤ 6·10⁻⁶ L), so a
    // change T[i][1] − T[i−1][1] is rounding: at most (4ρ_i + 5ρ_{i−1} + ρ_{i−2})/3 times
    // the factor by which the model falls short. The largest ratio is thus a lower bound on
    // that factor; the model's roundings are scaled by it where it exceeds 1. (A component
    // given no rounding, ρ = 0, has no model to scale.)
    let mut measured = [1.0f64; N];
    for i in RIDDERS_DEPTH - NOISE_ROWS..RIDDERS_DEPTH {
        for f in 0..N {
            let model = (shrink2 * rounding[i][f] + (shrink2 + 1.0) * rounding[i - 1][f] + rounding[i - 2][f])
                / (shrink2 - 1.0);
            if model > 0.0 {
                measured[f] = measured[f].max((table[i][1][f] - table[i - 1][1][f]).abs() / model);
            }
        }
    }
    let (mut best, mut error) = ([0.0; N], [f64::INFINITY; N]);
    for i in 2..RIDDERS_DEPTH - 1 {
        let mut fac = shrink2;
        let mut amplification = 1.0;
        for j in 1..i {
            amplification *= (fac + 1.0) / (fac - 1.0);
            fac *= shrink2;
            for f in 0..N {
                let t = table[i][j][f];
                // Ridders' diagonal neighbour (one step larger, one order lower) and the same
                // order one step larger and smaller. The same-step lower order is left out: by
                // the recurrence t − T[i−1][j−1] = fac⁽ʲ⁾ (t − T[i][j−1]), so it never decides.
                let e = [table[i - 1][j - 1][f], table[i - 1][j][f], table[i + 1][j][f]]
                    .iter()
                    .map(|n| (t - n).abs())
                    .fold(0.0, f64::max);
                let total = e * TAIL + rounding[i][f] * measured[f] * amplification;
                if total < error[f] {
                    error[f] = total;
                    best[f] = t;
                }
            }
        }
    }
    Ok((best, error))
}

/// The fd V curve: central (or 5-point) difference of T at an explicit step, for charts.
pub fn temperature_derivative_at_step(
    scene: &Scene,
    point: [f64; 3],
    k: usize,
    h: f64,
    five_point: bool,
) -> Result<f64, FieldError> {
    let t = |p| eval(scene, p, None).map(|v| v[0]);
    Ok(if five_point {
        (-t(shifted(point, k, 2.0 * h))? + 8.0 * t(shifted(point, k, h))? - 8.0 * t(shifted(point, k, -h))?
            + t(shifted(point, k, -2.0 * h))?)
            / (12.0 * h)
    } else {
        (t(shifted(point, k, h))? - t(shifted(point, k, -h))?) / (2.0 * h)
    })
}

/// The step the fixed stencils choose for coordinate k.
pub fn chosen_step(scene: &Scene, point: [f64; 3], k: usize, five_point: bool) -> f64 {
    let e = if five_point { 1.0 / 5.0 } else { 1.0 / 3.0 };
    exact_step(point[k], EPS.powf(e) * scales(scene, point)[k])
}
