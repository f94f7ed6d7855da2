//! The reference: the field definitions evaluated once on a 3-direction dual number.

use super::FieldGradients;
use crate::error::FieldError;
use crate::model::{OwnDensities, Scene, fields_with, own_density};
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

/// Per-particle quantities at τ by the dual path: σ_i, dσ_i/dτ, |v_i|, d|v_i|/dτ.
/// The catalogue feeds these into the printed formulas, so that a check isolates the
/// printed algebra from the ingredients.
#[derive(Clone, Copy, Debug)]
pub struct ParticleAt {
    pub r: [f64; 2],
    pub v: [f64; 2],
    pub sigma: f64,
    pub dsigma_dtau: f64,
    pub speed: f64,
    pub dspeed_dtau: f64,
    pub s_over_sigma: f64,
    pub s_over_sigma_rate: f64,
    pub nu: f64,
}

pub fn particle_at(scene: &Scene, i: usize, tau: f64) -> Result<ParticleAt, FieldError> {
    use num_dual::Dual64;
    let p = &scene.particles[i];
    let t = Dual64::from_re(tau).derivative();
    let dt = t - scene.tau0;
    let sigma = own_density(scene, i, t);
    let speed = p.speed_at(dt, i).map_err(|e| e.at_time_offset(scene.tau0))?;
    let r = p.position_at(tau - scene.tau0);
    Ok(ParticleAt {
        r,
        v: p.velocity_at(tau - scene.tau0),
        sigma: sigma.re,
        dsigma_dtau: sigma.eps,
        speed: speed.re,
        dspeed_dtau: speed.eps,
        s_over_sigma: p.s_over_sigma_at(tau - scene.tau0),
        s_over_sigma_rate: p.s_over_sigma_rate,
        nu: p.nu,
    })
}
