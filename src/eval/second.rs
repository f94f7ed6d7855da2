//! The fields and the particle quantities to second order in (τ, x, y), for an expression
//! that takes two derivatives (∇²T, ∂_μ∂^μ s, D_μ V^μ with V^μ ≡ ∂^μ T). They are the scene
//! model's definitions (docs/conventions.md: σ* and s* as kernel sums, ṽ by Eq. 310, γ by
//! Eq. 311, s = s*/(τγ), T(s) by the EOS) composed in the evaluator's own arithmetic, so that
//! each second-order part carries its rounding scale; `tests/suite/index_notation.rs` holds
//! them to num-dual's second-order duals of the model's generic definitions and to finite
//! differences of the first derivatives. The trajectories are quadratic in τ and the kernel
//! is C², so every part is exact (W''' jumps at q = 1, 2 and enters only the scales).

use super::num::Num;
use crate::model::{EquationOfState, Scene};

/// Particle i at a sample's τ: each quantity with its τ-derivatives (particle quantities do
/// not depend on the field point). Made here, to second order, and by `sample` to first.
#[derive(Clone, Copy, Debug)]
pub struct ParticleVals {
    pub nu: f64,
    pub sigma: Num,
    pub s_over_sigma: Num,
    pub velocity: [Num; 2],
    pub position: [Num; 2],
}

/// Δτ = τ − τ0 as a number of τ.
fn elapsed(scene: &Scene, tau: f64) -> Num {
    Num::variable(tau, 0).add(&Num::constant(-scene.tau0))
}

fn position(scene: &Scene, i: usize, dt: &Num) -> [Num; 2] {
    let p = &scene.particles[i];
    let half_dt2 = dt.mul(dt).mul(&Num::constant(0.5));
    [0, 1].map(|k| {
        dt.mul(&Num::constant(p.velocity[k]))
            .add(&half_dt2.mul(&Num::constant(p.acceleration[k])))
            .add(&Num::constant(p.position[k]))
    })
}

fn velocity(scene: &Scene, i: usize, dt: &Num) -> [Num; 2] {
    let p = &scene.particles[i];
    [0, 1].map(|k| dt.mul(&Num::constant(p.acceleration[k])).add(&Num::constant(p.velocity[k])))
}

/// W(√d2) with W, W', W'' and W''' from the model's generic kernel.
pub fn kernel_of_d2(scene: &Scene, d2: &Num) -> Num {
    let w = scene.kernel().w_of_d2(num_dual::Dual3_64::from_re(d2.v).derivative());
    d2.unary(w.re, w.v1, w.v2, w.v3)
}

/// σ_i(τ) = Σ_j ν_j W(|r_i(τ) − r_j(τ)|), j = i included (its W(0) has no derivative).
fn own_density(scene: &Scene, i: usize, tau: f64) -> Num {
    let dt = elapsed(scene, tau);
    let kernel = scene.kernel();
    let ri = position(scene, i, &dt);
    let support2 = kernel.support() * kernel.support();
    let mut sigma = Num::constant(scene.particles[i].nu * kernel.w_q(0.0));
    scene.for_each_candidate(tau, [ri[0].v, ri[1].v], kernel.support(), |j| {
        if j == i {
            return;
        }
        let rj = position(scene, j, &dt);
        let d = [ri[0].add(&rj[0].neg()), ri[1].add(&rj[1].neg())];
        let d2 = d[0].mul(&d[0]).add(&d[1].mul(&d[1]));
        if d2.v >= support2 {
            return;
        }
        sigma = sigma.add(&kernel_of_d2(scene, &d2).mul(&Num::constant(scene.particles[j].nu)));
    });
    sigma
}

/// Particle i's quantities at τ to second order in τ.
pub fn particle(scene: &Scene, i: usize, tau: f64) -> ParticleVals {
    let p = &scene.particles[i];
    let dt = elapsed(scene, tau);
    ParticleVals {
        nu: p.nu,
        sigma: own_density(scene, i, tau),
        s_over_sigma: dt.mul(&Num::constant(p.s_over_sigma_rate)).add(&Num::constant(p.s_over_sigma)),
        velocity: velocity(scene, i, &dt),
        position: position(scene, i, &dt),
    }
}

/// The six fields at `point`, in `model::FIELD_NAMES` order (T, s, s*, σ*, ṽ, γ), to
/// second order; Err where they are undefined (as the model says: outside every kernel,
/// ṽ ≥ 1, s ≤ 0, a particle whose speed has a kink).
pub fn fields(scene: &Scene, point: [f64; 3], particles: &[(usize, ParticleVals)]) -> Result<[Num; 6], String> {
    let [tau, x, y] = point;
    let at = format!("(tau, x, y) = ({tau}, {x}, {y})");
    let (xn, yn, taun) = (Num::variable(x, 1), Num::variable(y, 2), Num::variable(tau, 0));
    let support2 = scene.kernel().support() * scene.kernel().support();
    let zero = Num::constant(0.0);
    let (mut sigma_star, mut s_star, mut vtilde) = (zero, zero, zero);
    for (i, q) in particles {
        let d = [xn.add(&q.position[0].neg()), yn.add(&q.position[1].neg())];
        let d2 = d[0].mul(&d[0]).add(&d[1].mul(&d[1]));
        if d2.v >= support2 {
            continue;
        }
        let nu_w = kernel_of_d2(scene, &d2).mul(&Num::constant(q.nu));
        sigma_star = sigma_star.add(&nu_w);
        s_star = s_star.add(&nu_w.mul(&q.s_over_sigma));
        let speed = Num::norm(&q.velocity).ok_or_else(|| {
            format!("particle {i} is at rest with an acceleration at τ = {tau}: its speed has a kink")
        })?;
        // A particle at rest for good adds exactly nothing to ṽ.
        if speed.v != 0.0 || speed.d != [0.0; 3] {
            vtilde = vtilde.add(&nu_w.mul(&speed).mul(&q.sigma.recip()));
        }
    }
    if sigma_star.v == 0.0 {
        return Err(format!("the point is outside every kernel ({at})"));
    }
    if vtilde.v >= 1.0 {
        return Err(format!("ṽ = {} ≥ 1 at {at}", vtilde.v));
    }
    let one = Num::constant(1.0);
    let gamma = one.add(&vtilde.mul(&vtilde).neg()).powf(-0.5).ok_or_else(|| format!("γ is undefined at {at}"))?;
    let s = s_star.mul(&taun.mul(&gamma).recip());
    if !(s.v > 0.0) {
        return Err(format!("s = {} is not positive at {at}", s.v));
    }
    let t = scene.eos.temperature(num_dual::Dual3_64::from_re(s.v).derivative());
    #[allow(non_snake_case)]
    let T = s.unary(t.re, t.v1, t.v2, t.v3);
    let out = [T, s, s_star, sigma_star, vtilde, gamma];
    if !out.iter().all(Num::is_finite) {
        return Err(format!("a field overflows at {at}"));
    }
    Ok(out)
}
