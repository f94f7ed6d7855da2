//! What a printed formula is evaluated against at one (scene, point): the reference fields
//! and gradients (dual path), their rounding scales (analytic path), and per particle in
//! support the ingredients the excerpt's sums use (σ_i, dσ_i/dτ, |v_i|, d|v_i|/dτ by dual;
//! W and ∇W with respect to the field point).

use crate::diff::dual::{ParticleAt, particle_at};
use crate::diff::{FieldGradients, analytic, dual, field_index};
use crate::error::FieldError;
use crate::model::{EquationOfState, Scene};

use super::terms::Value;

/// Particle i's share of a sum at the point.
#[derive(Clone, Debug)]
pub struct PCtx {
    pub index: usize,
    pub at: ParticleAt,
    pub w: f64,
    pub g: [f64; 2],
    /// dW/d|r − r_i|, the radial derivative (≤ 0).
    pub dw_dr: f64,
    /// Rounding scales of W and of each component of ∇W (separations are formed by
    /// cancellation of coordinates, see `diff::analytic`).
    pub w_scale: f64,
    pub g_scale: f64,
}

#[derive(Clone, Debug)]
pub struct SphCtx {
    pub tau: f64,
    pub point: [f64; 3],
    pub reference: FieldGradients,
    pub rounding: [[f64; 3]; 6],
    pub dt_ds: f64,
    pub particles: Vec<PCtx>,
    grad_sigma_star_field: [f64; 2],
    pub grad_sigma_star_scale: f64,
}

impl SphCtx {
    pub fn new(scene: &Scene, point: [f64; 3]) -> Result<SphCtx, FieldError> {
        let reference = dual::gradients(scene, point)?;
        let rounding = analytic::gradients(scene, point)?.error;
        let [tau, x, y] = point;
        let kernel = scene.kernel();
        let dt = tau - scene.tau0;
        let mut particles = Vec::new();
        let mut candidates = Vec::new();
        scene.for_each_candidate(tau, [x, y], kernel.support(), |i| candidates.push(i));
        candidates.sort_unstable();
        let (mut gs, mut gs_scale) = ([0.0; 2], 0.0);
        for i in candidates {
            let p = &scene.particles[i];
            let r = p.position_at(dt);
            let d = [x - r[0], y - r[1]];
            let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if dist >= kernel.support() {
                continue;
            }
            let at = particle_at(scene, i, tau)?;
            let (dw_dd, jac) = kernel.sensitivities(d);
            let pos =
                x.abs() + y.abs() + r[0].abs() + r[1].abs() + (p.velocity[0] * dt).abs() + (p.velocity[1] * dt).abs();
            let g = kernel.grad(d);
            let w = kernel.w(d);
            let g_scale = g[0].abs().max(g[1].abs()) + jac * pos;
            gs[0] += p.nu * g[0];
            gs[1] += p.nu * g[1];
            gs_scale += p.nu * g_scale;
            particles.push(PCtx { index: i, at, w, g, dw_dr: -dw_dd, w_scale: w + dw_dd * pos, g_scale });
        }
        let s = reference.values[field_index("s")];
        Ok(SphCtx {
            tau,
            point,
            reference,
            rounding,
            dt_ds: scene.eos.dtemperature_ds(s),
            particles,
            grad_sigma_star_field: gs,
            grad_sigma_star_scale: gs_scale,
        })
    }

    pub fn value(&self, field: &str) -> f64 {
        self.reference.values[field_index(field)]
    }
    pub fn gamma(&self) -> f64 {
        self.value("gamma")
    }
    pub fn grad(&self, field: &str) -> Value {
        let g = self.reference.grads[field_index(field)];
        Value::V([g[1], g[2]])
    }
    pub fn d_tau(&self, field: &str) -> Value {
        Value::S(self.reference.grads[field_index(field)][0])
    }
    pub fn rounding_scale(&self, field: &str, component: usize) -> f64 {
        self.rounding[field_index(field)][component]
    }
    /// Σ_j ν_j ∇W(|r − r_j|), with the convention's sign.
    pub fn grad_sigma_star(&self, particle_gradient: bool) -> [f64; 2] {
        let s = if particle_gradient { -1.0 } else { 1.0 };
        [s * self.grad_sigma_star_field[0], s * self.grad_sigma_star_field[1]]
    }
}
