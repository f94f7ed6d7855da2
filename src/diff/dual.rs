//! The reference: the field definitions evaluated once on a 3-direction dual number.

use super::FieldGradients;
use crate::error::FieldError;
use crate::model::{OwnDensities, Scene, fields_with};
use nalgebra::{U1, U3};
use num_dual::DualSVec64;

type D3 = DualSVec64<3>;

fn split(d: D3) -> (f64, [f64; 3]) {
    let e = d.eps.unwrap_generic(U3, U1);
    (d.re, [e[0], e[1], e[2]])
}

pub fn gradients(scene: &Scene, point: [f64; 3]) -> Result<FieldGradients, FieldError> {
    gradients_with(scene, point, None)
}

/// `gradients` with own densities precomputed at this τ (`OwnDensities::dual`).
pub fn gradients_with(
    scene: &Scene,
    point: [f64; 3],
    cache: Option<&OwnDensities>,
) -> Result<FieldGradients, FieldError> {
    let [tau, x, y] = [0, 1, 2].map(|k| D3::from_re(point[k]).derivative(k));
    let f = fields_with(scene, tau, x, y, cache)?;
    let mut out = FieldGradients { values: [0.0; 6], grads: [[0.0; 3]; 6] };
    for (k, d) in f.to_array().into_iter().enumerate() {
        (out.values[k], out.grads[k]) = split(d);
    }
    super::finite("dual", &out, None, point)?;
    Ok(out)
}
