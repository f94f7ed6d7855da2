//! The SPH fields of DESIGN.md, each definition written once, generic over dual numbers:
//! with f64 they are the values (and the finite-difference path's function), with a
//! 3-direction dual they carry (∂τ, ∂x, ∂y) (the dual path).

use super::DualF64;
use super::eos::EquationOfState;
use super::scene::Scene;
use crate::error::FieldError;

/// The six fields at one point, in the order of `FIELD_NAMES`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct Fields<D> {
    #[allow(non_snake_case)]
    pub T: D,
    pub s: D,
    pub s_star: D,
    pub sigma_star: D,
    pub vtilde: D,
    pub gamma: D,
}

pub const FIELD_NAMES: [&str; 6] = ["T", "s", "s_star", "sigma_star", "vtilde", "gamma"];

impl<D: Copy> Fields<D> {
    pub fn to_array(&self) -> [D; 6] {
        [
            self.T,
            self.s,
            self.s_star,
            self.sigma_star,
            self.vtilde,
            self.gamma,
        ]
    }
}

/// σ_i(τ) = Σ_j ν_j W(|r_i(τ) − r_j(τ)|), the particle's own SPH density (j = i included).
pub fn own_density<D: DualF64>(scene: &Scene, i: usize, tau: D) -> D {
    let dt = tau - scene.tau0;
    let kernel = scene.kernel();
    let ri = scene.particles[i].position_at(dt);
    let support2 = kernel.support() * kernel.support();
    // The self term: W(0), with no derivative (r_i − r_i ≡ 0).
    let mut sigma = D::from(scene.particles[i].nu * kernel.w_q(0.0));
    scene.for_each_candidate(tau.re(), [ri[0].re(), ri[1].re()], kernel.support(), |j| {
        if j == i {
            return;
        }
        let pj = &scene.particles[j];
        let rj = pj.position_at(dt);
        let (dx, dy) = (ri[0] - rj[0], ri[1] - rj[1]);
        let d2 = dx * dx + dy * dy;
        if d2.re() < support2 {
            sigma += kernel.w_of_d2(d2) * pj.nu;
        }
    });
    sigma
}

/// σ*, s*, ṽ (Eq. 310), γ (Eq. 311), s = s*/(τγ) and T(s) at (τ, x, y).
pub fn fields<D: DualF64>(scene: &Scene, tau: D, x: D, y: D) -> Result<Fields<D>, FieldError> {
    let (tau_re, x_re, y_re) = (tau.re(), x.re(), y.re());
    if !(tau_re.is_finite() && x_re.is_finite() && y_re.is_finite()) {
        return Err(FieldError::PointNotFinite);
    }
    if tau_re <= 0.0 {
        return Err(FieldError::TauNotPositive { tau: tau_re });
    }
    let dt = tau - scene.tau0;
    let kernel = scene.kernel();
    let support2 = kernel.support() * kernel.support();
    let (mut sigma_star, mut s_star, mut vtilde) = (D::zero(), D::zero(), D::zero());
    let mut kink = None;
    scene.for_each_candidate(tau_re, [x_re, y_re], kernel.support(), |i| {
        let p = &scene.particles[i];
        let ri = p.position_at(dt);
        let (dx, dy) = (x - ri[0], y - ri[1]);
        let d2 = dx * dx + dy * dy;
        if d2.re() >= support2 {
            return;
        }
        let nu_w = kernel.w_of_d2(d2) * p.nu;
        sigma_star += nu_w;
        s_star += nu_w * p.s_over_sigma_at(dt);
        match p.speed_at(dt, i) {
            // A particle at rest for good adds exactly nothing to ṽ; skip its σ_i.
            Ok(speed) if speed.re() == 0.0 => {}
            Ok(speed) => vtilde += nu_w * speed / own_density(scene, i, tau),
            Err(e) => {
                if kink.is_none() {
                    kink = Some(e);
                }
            }
        }
    });
    if let Some(e) = kink {
        return Err(e);
    }
    if sigma_star.re() == 0.0 {
        return Err(FieldError::OutsideSupport {
            tau: tau_re,
            x: x_re,
            y: y_re,
        });
    }
    if vtilde.re() >= 1.0 {
        return Err(FieldError::VtildeNotSubluminal {
            tau: tau_re,
            x: x_re,
            y: y_re,
            vtilde: vtilde.re(),
        });
    }
    let gamma = (D::one() - vtilde * vtilde).sqrt().recip();
    let s = s_star / (tau * gamma);
    if s.re() <= 0.0 {
        return Err(FieldError::EntropyNotPositive {
            tau: tau_re,
            x: x_re,
            y: y_re,
            s: s.re(),
        });
    }
    #[allow(non_snake_case)]
    let T = scene.eos.temperature(s);
    Ok(Fields {
        T,
        s,
        s_star,
        sigma_star,
        vtilde,
        gamma,
    })
}
