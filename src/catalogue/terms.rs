//! The pieces printed formulas are made of. A printed line is a signed sum of terms; a term
//! is a product of global factors (γ, τ, s, ∇γ, …, taken from the reference) and at most one
//! SPH sum Σ_i ν_i Π(particle factors) × (kernel part). Keeping that structure (instead of
//! opaque closures) is what lets the diagnosis edit one factor of one term and print the
//! edited LaTeX.

use super::appendix_a::AppCtx;
use super::context::{PCtx, SphCtx};
use nalgebra::DMatrix;

/// A value a term can take: scalar, spatial 2-vector (a gradient ∇), or a tensor laid out
/// as a matrix (Appendix A: 4×4, or 16×16 for the rank-4 projector).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    S(f64),
    V([f64; 2]),
    M(DMatrix<f64>),
}

/// The evaluation context of a line: an SPH scene at a point, or a metric and a 4-velocity.
pub enum Ctx<'a> {
    Sph(&'a SphCtx),
    App(&'a AppCtx),
}

/// A term of Appendix A, computed from (g, u): value and rounding scale.
pub type AppFn = fn(&AppCtx) -> (Value, f64);

impl Value {
    pub fn zero_like(&self) -> Value {
        match self {
            Value::S(_) => Value::S(0.0),
            Value::V(_) => Value::V([0.0; 2]),
            Value::M(m) => Value::M(DMatrix::zeros(m.nrows(), m.ncols())),
        }
    }

    pub fn scale(&self, k: f64) -> Value {
        match self {
            Value::S(a) => Value::S(k * a),
            Value::V(v) => Value::V([k * v[0], k * v[1]]),
            Value::M(m) => Value::M(m * k),
        }
    }

    pub fn sub(&self, o: &Value) -> Value {
        self.clone().add(o.scale(-1.0))
    }

    pub fn mul(self, o: Value) -> Value {
        match (self, o) {
            (Value::S(a), b) => b.scale(a),
            (a, Value::S(b)) => a.scale(b),
            _ => panic!("catalogue bug: product of two non-scalars"),
        }
    }

    pub fn add(self, o: Value) -> Value {
        match (self, o) {
            (Value::S(a), Value::S(b)) => Value::S(a + b),
            (Value::V(a), Value::V(b)) => Value::V([a[0] + b[0], a[1] + b[1]]),
            (Value::M(a), Value::M(b)) => Value::M(a + b),
            _ => panic!("catalogue bug: sum of values of different shapes"),
        }
    }

    /// Largest absolute component.
    pub fn norm_inf(&self) -> f64 {
        match self {
            Value::S(a) => a.abs(),
            Value::V(v) => v[0].abs().max(v[1].abs()),
            Value::M(m) => m.amax(),
        }
    }
}

/// Factors outside any sum, from the reference (dual) fields at the point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum G {
    Gamma,
    InvGamma,
    InvGamma2,
    Tau,
    InvTau,
    InvTau2,
    S,
    SStar,
    SigmaStar,
    Vtilde,
    /// 1/sqrt(1 − ṽ²) formed from the reference ṽ (Eq. 311 as printed).
    GammaOfVtilde,
    /// ∂T/∂s from the EOS.
    DTdS,
    /// ṽ / (1 − ṽ²)^{3/2}, printed in Eqs. 314, 318, 325.
    VtildeFactor,
    GradGamma,
    DGammaDTau,
    GradVtilde,
    DVtildeDTau,
    GradS,
    DsDTau,
    GradT,
    DTdTau,
    DSStarDTau,
    DSigmaStarDTau,
    /// ∇(s*/(τγ)) by the quotient rule on the reference ∇s*, ∇γ (Eqs. 309, 320 line 3).
    GradOfSStarOverTauGamma,
    /// ∂τ(s*/(τγ)) by the quotient rule on the reference ∂τs*, ∂τγ (Eq. 315 line 2).
    DTauOfSStarOverTauGamma,
}

impl G {
    pub fn latex(self) -> &'static str {
        match self {
            G::Gamma => r"\gamma",
            G::InvGamma => r"\frac{1}{\gamma}",
            G::InvGamma2 => r"\frac{1}{\gamma^2}",
            G::Tau => r"\tau",
            G::InvTau => r"\frac{1}{\tau}",
            G::InvTau2 => r"\frac{1}{\tau^2}",
            G::S => "s",
            G::SStar => "s^*",
            G::SigmaStar => r"\sigma^*",
            G::Vtilde => r"\tilde{v}",
            G::GammaOfVtilde => r"\frac{1}{\sqrt{1-\tilde{v}^2}}",
            G::DTdS => r"\frac{\partial T}{\partial s}",
            G::VtildeFactor => r"\frac{\tilde{v}}{(1-\tilde{v}^2)^{3/2}}",
            G::GradGamma => r"\nabla\gamma",
            G::DGammaDTau => r"\frac{\partial\gamma}{\partial\tau}",
            G::GradVtilde => r"\nabla\tilde{v}",
            G::DVtildeDTau => r"\frac{\partial\tilde{v}}{\partial\tau}",
            G::GradS => r"\nabla s",
            G::DsDTau => r"\frac{\partial s}{\partial\tau}",
            G::GradT => r"\nabla T",
            G::DTdTau => r"\frac{\partial T}{\partial\tau}",
            G::DSStarDTau => r"\frac{\partial s^*}{\partial\tau}",
            G::DSigmaStarDTau => r"\frac{\partial\sigma^*}{\partial\tau}",
            G::GradOfSStarOverTauGamma => r"\nabla\left(\frac{s^*}{\tau\gamma}\right)",
            G::DTauOfSStarOverTauGamma => r"\frac{\partial}{\partial\tau}\left(\frac{s^*}{\tau\gamma}\right)",
        }
    }

    pub fn value(self, c: &SphCtx) -> Value {
        let (g, t) = (c.gamma(), c.tau);
        match self {
            G::Gamma => Value::S(g),
            G::InvGamma => Value::S(1.0 / g),
            G::InvGamma2 => Value::S(1.0 / (g * g)),
            G::Tau => Value::S(t),
            G::InvTau => Value::S(1.0 / t),
            G::InvTau2 => Value::S(1.0 / (t * t)),
            G::S => Value::S(c.value("s")),
            G::SStar => Value::S(c.value("s_star")),
            G::SigmaStar => Value::S(c.value("sigma_star")),
            G::Vtilde => Value::S(c.value("vtilde")),
            G::GammaOfVtilde => {
                let v = c.value("vtilde");
                Value::S(1.0 / (1.0 - v * v).sqrt())
            }
            G::DTdS => Value::S(c.dt_ds),
            G::VtildeFactor => {
                let v = c.value("vtilde");
                Value::S(v / (1.0 - v * v).powf(1.5))
            }
            G::GradGamma => c.grad("gamma"),
            G::DGammaDTau => c.d_tau("gamma"),
            G::GradVtilde => c.grad("vtilde"),
            G::DVtildeDTau => c.d_tau("vtilde"),
            G::GradS => c.grad("s"),
            G::DsDTau => c.d_tau("s"),
            G::GradT => c.grad("T"),
            G::DTdTau => c.d_tau("T"),
            G::DSStarDTau => c.d_tau("s_star"),
            G::DSigmaStarDTau => c.d_tau("sigma_star"),
            G::GradOfSStarOverTauGamma => {
                let (ss, gs) = (c.value("s_star"), c.grad("s_star"));
                let Value::V(a) = gs else { unreachable!() };
                let Value::V(b) = c.grad("gamma") else { unreachable!() };
                Value::V([0, 1].map(|k| a[k] / (t * g) - ss * b[k] / (t * g * g)))
            }
            G::DTauOfSStarOverTauGamma => {
                let ss = c.value("s_star");
                let (Value::S(a), Value::S(b)) = (c.d_tau("s_star"), c.d_tau("gamma")) else { unreachable!() };
                Value::S(a / (t * g) - ss / (t * t * g) - ss * b / (t * g * g))
            }
        }
    }

    /// Rounding scale of the factor (its magnitude plus the reference's own rounding scale).
    pub fn scale(self, c: &SphCtx) -> f64 {
        let rounding = |f: &str, k: usize| c.rounding_scale(f, k);
        let v = self.value(c).norm_inf();
        v + match self {
            G::GradGamma => rounding("gamma", 1).max(rounding("gamma", 2)),
            G::DGammaDTau => rounding("gamma", 0),
            G::GradVtilde => rounding("vtilde", 1).max(rounding("vtilde", 2)),
            G::DVtildeDTau => rounding("vtilde", 0),
            G::GradS => rounding("s", 1).max(rounding("s", 2)),
            G::DsDTau => rounding("s", 0),
            G::GradT => rounding("T", 1).max(rounding("T", 2)),
            G::DTdTau => rounding("T", 0),
            G::DSStarDTau => rounding("s_star", 0),
            G::DSigmaStarDTau => rounding("sigma_star", 0),
            G::GradOfSStarOverTauGamma => rounding("s", 1).max(rounding("s", 2)),
            G::DTauOfSStarOverTauGamma => rounding("s", 0),
            _ => 0.0,
        }
    }
}

/// Factors inside an SPH sum, of particle i.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum P {
    Speed,
    SpeedRate,
    SigmaI,
    InvSigmaI,
    InvSigmaI2,
    SigmaIRate,
    SOverSigma,
    SOverSigmaRate,
}

impl P {
    pub fn latex(self) -> &'static str {
        match self {
            P::Speed => r"|\vec{v}_i|",
            P::SpeedRate => r"\frac{\partial |\vec{v}_i|}{\partial \tau}",
            P::SigmaI => r"\sigma_i",
            P::InvSigmaI => r"\frac{1}{\sigma_i}",
            P::InvSigmaI2 => r"\frac{1}{\sigma_i^2}",
            P::SigmaIRate => r"\frac{\partial \sigma_i}{\partial \tau}",
            P::SOverSigma => r"\left(\frac{s}{\sigma}\right)_i",
            P::SOverSigmaRate => r"\frac{\partial}{\partial\tau}\left(\frac{s}{\sigma}\right)_i",
        }
    }

    pub fn value(self, p: &PCtx) -> f64 {
        let q = &p.at;
        match self {
            P::Speed => q.speed,
            P::SpeedRate => q.dspeed_dtau,
            P::SigmaI => q.sigma,
            P::InvSigmaI => 1.0 / q.sigma,
            P::InvSigmaI2 => 1.0 / (q.sigma * q.sigma),
            P::SigmaIRate => q.dsigma_dtau,
            P::SOverSigma => q.s_over_sigma,
            P::SOverSigmaRate => q.s_over_sigma_rate,
        }
    }
}

/// The kernel part of an SPH sum term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum K {
    /// W(|r − r_i|)
    W,
    /// ∇W(|r − r_i|) (a vector)
    GradW,
    /// v⃗_i · ∇W
    VelDotGradW,
    /// |v⃗_i| · ∇W read as a scalar: |v_i| times the radial derivative dW/d|r − r_i|
    /// (the one reading of the printed "|v⃗|·∇W" in Eq. 323 that is a scalar).
    SpeedRadialW,
    /// (Σ_j ν_j ∇W(|r − r_j|)) W(|r − r_i|) = ∇σ* W_i: the nested sum of Eq. 314.
    GradSigmaStarW,
}

impl K {
    /// Contains a kernel gradient, so its sign depends on the gradient convention.
    pub fn has_gradient(self) -> bool {
        !matches!(self, K::W)
    }

    pub fn latex(self) -> &'static str {
        match self {
            K::W => r"W(|\mathbf{r}-\mathbf{r}_i|)",
            K::GradW => r"\nabla W(|\mathbf{r}-\mathbf{r}_i|)",
            K::VelDotGradW => r"\vec{v}_i\cdot\nabla W(|\mathbf{r}-\mathbf{r}_i|)",
            K::SpeedRadialW => r"|\vec{v}_i|\cdot\nabla W(|\mathbf{r}-\mathbf{r}_i|)",
            K::GradSigmaStarW => {
                r"\left(\sum_j \nu_j \nabla W(|\mathbf{r}-\mathbf{r}_j|)\right) W(|\mathbf{r}-\mathbf{r}_i|)"
            }
        }
    }

    /// Value and rounding scale for particle i; `particle_gradient` reads ∇ as ∂/∂r_i.
    pub fn value(self, p: &PCtx, c: &SphCtx, particle_gradient: bool) -> (Value, f64) {
        let sgn = if particle_gradient && self.has_gradient() { -1.0 } else { 1.0 };
        match self {
            K::W => (Value::S(p.w), p.w_scale),
            K::GradW => (Value::V([sgn * p.g[0], sgn * p.g[1]]), p.g_scale),
            K::VelDotGradW => {
                let v = p.at.v;
                (Value::S(sgn * (v[0] * p.g[0] + v[1] * p.g[1])), (v[0].abs() + v[1].abs()) * p.g_scale)
            }
            K::SpeedRadialW => (Value::S(sgn * p.at.speed * p.dw_dr), p.at.speed * p.g_scale),
            K::GradSigmaStarW => {
                let gs = c.grad_sigma_star(particle_gradient);
                (
                    Value::V([gs[0] * p.w, gs[1] * p.w]),
                    c.grad_sigma_star_scale * p.w + (gs[0].abs() + gs[1].abs()) * p.w_scale,
                )
            }
        }
    }
}

/// One printed term: sign × Π globals × [Σ_i ν_i Π particle factors × kernel].
#[derive(Clone, Debug)]
pub struct Term {
    pub sign: f64,
    pub globals: Vec<G>,
    pub sum: Option<(Vec<P>, K)>,
    /// Appendix A terms are computed from (g, u) instead.
    pub app: Option<AppFn>,
    /// The term as printed, without its sign.
    pub latex: String,
}

/// A shorthand for writing the catalogue: sign, globals, sum, LaTeX.
pub fn term(sign: f64, globals: &[G], sum: Option<(&[P], K)>, latex: &str) -> Term {
    Term {
        sign,
        globals: globals.to_vec(),
        sum: sum.map(|(p, k)| (p.to_vec(), k)),
        app: None,
        latex: latex.to_string(),
    }
}

/// A term of Appendix A.
pub fn app_term(sign: f64, f: AppFn, latex: &str) -> Term {
    Term { sign, globals: Vec::new(), sum: None, app: Some(f), latex: latex.to_string() }
}

impl Term {
    /// Value and rounding scale (magnitudes of every product formed, summed).
    pub fn eval(&self, ctx: &Ctx, particle_gradient: bool) -> (Value, f64) {
        let c = match (ctx, self.app) {
            (Ctx::App(a), Some(f)) => {
                let (v, s) = f(a);
                return (v.scale(self.sign), s);
            }
            (Ctx::Sph(c), None) => *c,
            _ => panic!("catalogue bug: term evaluated in the wrong context"),
        };
        let mut value = Value::S(self.sign);
        let mut scale = 1.0;
        for g in &self.globals {
            value = value.mul(g.value(c));
            scale *= g.scale(c);
        }
        if let Some((factors, kernel)) = &self.sum {
            let mut total: Option<Value> = None;
            let mut abs_total = 0.0;
            for p in &c.particles {
                let coeff: f64 = p.at.nu * factors.iter().map(|f| f.value(p)).product::<f64>();
                let (kv, ks) = kernel.value(p, c, particle_gradient);
                let contribution = kv.scale(coeff);
                total = Some(match total {
                    None => contribution,
                    Some(t) => t.add(contribution),
                });
                abs_total += coeff.abs() * ks;
            }
            let sum = total.unwrap_or(if matches!(kernel, K::GradW | K::GradSigmaStarW) {
                Value::V([0.0; 2])
            } else {
                Value::S(0.0)
            });
            value = value.mul(sum);
            scale *= abs_total;
        }
        (value, scale)
    }
}
