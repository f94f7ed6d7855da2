//! A flow's τ-derivatives solved from a premise's equations of motion, order by order: the
//! equations are the notation's LaTeX (read when it loads), evaluated here on the flow's
//! sample like any printed side. They are quasi-linear and first order in τ, so the
//! residual's value is affine in the first τ-derivatives (∂_τ of each evolved variable),
//! and the residual's derivatives are affine in the second (∂_τ∂_x, ∂_τ∂_y, ∂_τ²): each
//! order is one linear solve, its matrix found by unit perturbations of the unknowns, and the
//! residual after the solve is checked (a system that is not affine, not first order in τ,
//! or singular at the point is an error naming the equations). Such jets are the Taylor
//! coefficients of a local solution (Cauchy–Kovalevskaya), so a step that follows from the
//! equations of motion or their first derivatives holds on them to rounding.

use super::{Env, Num, Sample};
use crate::model::flow::{FLOW_VARIABLES, Flow};
use crate::read::notation::FlowEquation;
use crate::read::symbols::Definition;
use crate::read::{Expr, Kind};
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;

/// Roundings allowed in a residual after the solve, relative to its terms' magnitudes (the
/// verdicts' own bound, `check::tolerance`: 64 ε).
const RESIDUAL_ULPS: f64 = 64.0;

/// A singular value below this fraction of the largest is a direction the equations do not
/// determine (a singular system at the point).
const RANK_CUTOFF: f64 = 1e-12;

/// One scalar equation: its value and rounding scale, at the flow as it stands.
#[derive(Clone, Copy, Debug)]
struct Row {
    value: f64,
    scale: f64,
}

/// Every component of every equation (lhs − rhs), as numbers carried to `order`.
fn residuals(
    flow: &Flow,
    eqs: &[FlowEquation],
    defs: &BTreeMap<String, Definition>,
    order: u8,
) -> Result<Vec<(usize, Num)>, String> {
    let sample = Sample::flow(flow.clone());
    let mut out = Vec::new();
    for (k, eq) in eqs.iter().enumerate() {
        let side = |e: &Expr| {
            Env::new(&sample, defs, false).at_order(order).eval(e).map_err(|err| {
                format!("the equation of motion `{}` does not evaluate on a flow: {}", eq.latex, err.message())
            })
        };
        let lhs = side(&eq.lhs)?;
        // A bare 0 is the zero of the other side's shape.
        let diff = if matches!(eq.rhs.kind, Kind::Num(x) if x == 0.0) {
            lhs
        } else {
            let rhs = side(&eq.rhs)?;
            lhs.add(&rhs.neg()).map_err(|err| {
                format!("the equation of motion `{}`: its sides do not fit: {}", eq.latex, err.message())
            })?
        };
        if order >= 2 && diff.components().iter().any(|n| !n.exact()) {
            return Err(format!(
                "the equation of motion `{}` is not first order: its derivatives are not carried",
                eq.latex
            ));
        }
        out.extend(diff.components().into_iter().map(|n| (k, *n)));
    }
    Ok(out)
}

/// The unknowns of one order: (variable, (k, l)) for ∂_k∂_l, or (variable, (0, 3)) for ∂_τ.
type Unknown = (usize, (usize, usize));
const FIRST: (usize, usize) = (0, 3);

/// The part of a jet an unknown names (both halves of a mixed second derivative).
fn put(jet: &mut crate::model::flow::Jet, (k, l): (usize, usize), x: f64) {
    if l == 3 {
        jet.d[k] = x;
    } else {
        jet.h[k][l] = x;
        jet.h[l][k] = x;
    }
}

fn set(flow: &mut Flow, (var, at): Unknown, x: f64) {
    put(&mut flow.jets[var], at, x);
}

fn set_scale(flow: &mut Flow, (var, at): Unknown, x: f64) {
    put(&mut flow.scales[var], at, x);
}

/// The scalar rows of one order: order 1, each residual's value; order 2, its three
/// derivative parts.
fn rows(
    flow: &Flow,
    eqs: &[FlowEquation],
    defs: &BTreeMap<String, Definition>,
    order: u8,
) -> Result<Vec<(usize, Row)>, String> {
    let res = residuals(flow, eqs, defs, order)?;
    Ok(if order == 1 {
        res.into_iter().map(|(k, n)| (k, Row { value: n.v, scale: n.sv })).collect()
    } else {
        res.into_iter().flat_map(|(k, n)| (0..3).map(move |c| (k, Row { value: n.d[c], scale: n.sd[c] }))).collect()
    })
}

/// Solves one order in place: the unknowns set so that every row vanishes, and each one's
/// rounding scale (its size plus the rows' scales carried through the pseudo-inverse).
fn solve_order(
    flow: &mut Flow,
    unknowns: &[Unknown],
    eqs: &[FlowEquation],
    defs: &BTreeMap<String, Definition>,
    order: u8,
) -> Result<(), String> {
    for &u in unknowns {
        set(flow, u, 0.0);
        set_scale(flow, u, 0.0);
    }
    let base = rows(flow, eqs, defs, order)?;
    let m = base.len();
    let mut jac = DMatrix::<f64>::zeros(m, unknowns.len());
    // Each column's own rounding: the perturbed rows' scales (a difference of two rows).
    let mut jac_scale = DMatrix::<f64>::zeros(m, unknowns.len());
    for (j, &u) in unknowns.iter().enumerate() {
        // A unit value with its own size as its scale, so that the row's scale counts the
        // terms it multiplies.
        set(flow, u, 1.0);
        set_scale(flow, u, 1.0);
        let r = rows(flow, eqs, defs, order)?;
        set(flow, u, 0.0);
        set_scale(flow, u, 0.0);
        for i in 0..m {
            jac[(i, j)] = r[i].1.value - base[i].1.value;
            jac_scale[(i, j)] = r[i].1.scale + base[i].1.scale;
        }
    }
    let rhs = DVector::from_iterator(m, base.iter().map(|(_, r)| -r.value));
    let svd = jac.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let rank = svd.singular_values.iter().filter(|&&s| s > RANK_CUTOFF * largest).count();
    if largest == 0.0 || rank < unknowns.len() {
        let names: Vec<String> = eqs.iter().map(|e| format!("`{}`", e.latex)).collect();
        let what = if order == 1 { "first τ-derivatives" } else { "second τ-derivatives" };
        return Err(format!(
            "the equations of motion {} do not determine the {what} of {} at {} (a singular system: rank {rank} of {})",
            names.join(", "),
            unknown_names(unknowns),
            flow.describe(),
            unknowns.len()
        ));
    }
    let smallest = svd.singular_values.iter().copied().filter(|&s| s > RANK_CUTOFF * largest).fold(largest, f64::min);
    let pinv = svd.pseudo_inverse(RANK_CUTOFF * largest).map_err(|e| e.to_string())?;
    let mut x = &pinv * &rhs;
    let n = unknowns.len();
    let set_all = |flow: &mut Flow, x: &DVector<f64>| {
        for (j, &u) in unknowns.iter().enumerate() {
            set(flow, u, x[j]);
            set_scale(flow, u, x[j].abs());
        }
    };
    set_all(flow, &x);
    let mut after = rows(flow, eqs, defs, order)?;
    // Each row's terms: its scale with the unknowns at their size, and the matrix's own
    // rounding times the unknowns.
    let terms_of = |after: &[(usize, Row)], x: &DVector<f64>| -> Vec<f64> {
        (0..m).map(|i| after[i].1.scale + (0..n).map(|k| jac_scale[(i, k)] * x[k].abs()).sum::<f64>()).collect()
    };
    let within = |after: &[(usize, Row)], terms: &[f64], scales: &[f64], extra: f64| {
        after
            .iter()
            .enumerate()
            .find(|(i, (_, row))| {
                let bound = terms[*i] + (0..n).map(|j| jac[(*i, j)].abs() * scales[j]).sum::<f64>() + extra;
                row.value.abs() > RESIDUAL_ULPS * f64::EPSILON * bound
            })
            .map(|(_, (k, row))| (*k, *row))
    };
    // Affine, first order in τ: after one solve the rows vanish to the rounding of a
    // backward-stable solve (normwise: ‖J‖ ‖x‖, and κ(J) ‖x‖ in every unknown).
    let terms = terms_of(&after, &x);
    let norm_x = x.norm();
    let loose: Vec<f64> = (0..n)
        .map(|j| x[j].abs() + (0..m).map(|i| pinv[(j, i)].abs() * terms[i]).sum::<f64>() + largest / smallest * norm_x)
        .collect();
    if let Some((k, row)) = within(&after, &terms, &loose, largest * norm_x) {
        return Err(format!(
            "the equation of motion `{}` still has residual {:.1e} (scale {:.1e}) after the linear solve of its {}: it is not quasi-linear and first order in τ",
            eqs[k].latex,
            row.value,
            row.scale,
            if order == 1 { "first τ-derivatives" } else { "second τ-derivatives" }
        ));
    }
    // Refined with the rows as evaluated, the solve's own error is gone: what is left is the
    // rows' rounding carried through the pseudo-inverse. If a row still exceeds that, the
    // backward-stable estimate stands.
    for _ in 0..2 {
        let r = DVector::from_iterator(m, after.iter().map(|(_, r)| -r.value));
        x += &pinv * r;
        set_all(flow, &x);
        after = rows(flow, eqs, defs, order)?;
    }
    // (The matrix's rounding is gone with the refinement: the rows are evaluated, not formed
    // from the matrix.)
    let terms: Vec<f64> = after.iter().map(|(_, r)| r.scale).collect();
    let tight: Vec<f64> =
        (0..n).map(|j| x[j].abs() + (0..m).map(|i| pinv[(j, i)].abs() * terms[i]).sum::<f64>()).collect();
    let scales = if within(&after, &terms, &tight, 0.0).is_none() { tight } else { loose };
    for (j, &u) in unknowns.iter().enumerate() {
        set_scale(flow, u, scales[j]);
    }
    Ok(())
}

fn unknown_names(unknowns: &[Unknown]) -> String {
    let mut vars: Vec<&str> = unknowns.iter().map(|(v, _)| FLOW_VARIABLES[*v]).collect();
    vars.dedup();
    vars.join(", ")
}

/// The flow with its τ-derivatives solved from `eqs`: first ∂_τ of each evolved variable,
/// then ∂_τ∂_x, ∂_τ∂_y and ∂_τ².
pub fn solve(mut flow: Flow, eqs: &[FlowEquation], defs: &BTreeMap<String, Definition>) -> Result<Flow, String> {
    let evolved: Vec<usize> = (0..FLOW_VARIABLES.len()).filter(|&v| flow.evolved[v]).collect();
    let first: Vec<Unknown> = evolved.iter().map(|&v| (v, FIRST)).collect();
    solve_order(&mut flow, &first, eqs, defs, 1)?;
    let second: Vec<Unknown> = evolved.iter().flat_map(|&v| [(v, (0, 0)), (v, (0, 1)), (v, (0, 2))]).collect();
    solve_order(&mut flow, &second, eqs, defs, 2)?;
    Ok(flow)
}

/// The residual of each equation of motion at a flow, relative to its scale: (equation,
/// worst relative residual over its components and, at `order` 2, their derivatives).
pub fn residual_report(
    flow: &Flow,
    eqs: &[FlowEquation],
    defs: &BTreeMap<String, Definition>,
    order: u8,
) -> Result<Vec<f64>, String> {
    let r = rows(flow, eqs, defs, order)?;
    let mut worst = vec![0.0f64; eqs.len()];
    for (k, row) in r {
        let rel = if row.scale == 0.0 { row.value.abs() } else { row.value.abs() / row.scale };
        worst[k] = worst[k].max(rel);
    }
    Ok(worst)
}
