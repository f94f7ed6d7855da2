//! One sample: a scene and a point (τ, x, y), with what every evaluation there reads: the
//! fields and their derivatives by the dual path, their rounding scales by the analytic
//! path, and each particle's quantities at τ as numbers with a τ-derivative.

use super::num::Num;
use crate::diff::{FieldGradients, analytic, dual};
use crate::error::FieldError;
use crate::model::{EquationOfState, Scene};
use std::sync::Arc;

pub use super::second::ParticleVals;

#[derive(Clone, Debug)]
pub struct Sample {
    pub scene: Arc<Scene>,
    pub point: [f64; 3],
    pub fields: FieldGradients,
    /// Rounding scales of the fields' derivatives (analytic path), [field][τ, x, y].
    pub rounding: [[f64; 3]; 6],
    /// The particles in the kernel's support at the point (sorted), and their quantities.
    support: Vec<usize>,
    cached: Vec<ParticleVals>,
    /// For an equation about every particle: the particle indices' variables, bound to
    /// particles of the scene.
    pub assignment: Vec<(usize, usize)>,
    /// The particle the point sits on (at r_a(τ)), whose position is the point: ∇ is ∇_a.
    pub point_particle: Option<usize>,
    /// Samples at other particles' positions (for T_b), made when first asked for.
    elsewhere: Arc<std::sync::Mutex<Vec<(usize, Result<Arc<Sample>, String>)>>>,
    /// The fields and the support's particle quantities to second order, made when an
    /// expression first takes a second derivative here.
    second: Arc<std::sync::OnceLock<Result<SecondOrder, String>>>,
    /// The fields are an exact solution's (`with_fields`), given to first order only.
    given_fields: bool,
    /// A flow's sample (`Sample::flow`): its fields to second order, and no particles.
    pub flow: Option<Arc<FlowFields>>,
}

/// A flow's fields at the point, as numbers to second order with their rounding scales:
/// the flow's variables (`model::flow::FLOW_VARIABLES`), u^μ = (u^τ, u^x, u^y, 0) with
/// u^τ = √(1 + (u^x)² + (u^y)²), and the six fields of the scene model made from them
/// (T; s = s(T) along the EOS; s* = τγs; σ* = τγσ; ṽ = |u⃗|/u^τ; γ = u^τ).
#[derive(Clone, Debug)]
pub struct FlowFields {
    pub flow: crate::model::flow::Flow,
    pub vars: [Num; 5],
    pub u: [Num; 4],
    pub fields: [Num; 6],
}

impl FlowFields {
    pub fn new(flow: crate::model::flow::Flow) -> FlowFields {
        use crate::model::EquationOfState;
        use crate::model::flow::{SIGMA, T, UX, UY};
        let vars: [Num; 5] = std::array::from_fn(|k| {
            let (j, sc) = (flow.jets[k], flow.scales[k]);
            Num::second_order(j.v, j.d, j.h, sc.v, sc.d, sc.h)
        });
        let one = Num::constant(1.0);
        let transverse2 = vars[UX].mul(&vars[UX]).add(&vars[UY].mul(&vars[UY]));
        let ut = one.add(&transverse2).powf(0.5).expect("1 + u² > 0");
        let u = [ut, vars[UX], vars[UY], Num::constant(0.0)];
        let t = vars[T];
        let s = {
            let d = flow.eos.entropy_density(num_dual::Dual3_64::from_re(t.v).derivative());
            t.unary(d.re, d.v1, d.v2, d.v3)
        };
        let tau = Num::variable(flow.point[0], 0);
        let tau_gamma = tau.mul(&ut);
        let speed = Num::norm(&[vars[UX], vars[UY]]).map_or(Num::constant(0.0).capped(0), |n| n.mul(&ut.recip()));
        let fields = [t, s, tau_gamma.mul(&s), tau_gamma.mul(&vars[SIGMA]), speed, ut];
        FlowFields { flow, vars, u, fields }
    }
}

#[derive(Clone, Debug)]
struct SecondOrder {
    fields: [Num; 6],
    particles: Vec<(usize, ParticleVals)>,
}

fn tau_num(v: f64, rate: f64, sv: f64, srate: f64) -> Num {
    Num::first_order(v, [rate, 0.0, 0.0], sv, [srate, 0.0, 0.0])
}

impl Sample {
    pub fn new(scene: Arc<Scene>, point: [f64; 3]) -> Result<Sample, FieldError> {
        let fields = dual::gradients(&scene, point)?;
        let rounding = analytic::gradients(&scene, point)?.error;
        let [tau, x, y] = point;
        let kernel = scene.kernel();
        let dt = tau - scene.tau0;
        let mut support = Vec::new();
        scene.for_each_candidate(tau, [x, y], kernel.support(), |i| {
            let r = scene.particles[i].position_at(dt);
            let d = [x - r[0], y - r[1]];
            if d[0] * d[0] + d[1] * d[1] < kernel.support() * kernel.support() {
                support.push(i);
            }
        });
        support.sort_unstable();
        let cached = support.iter().map(|&i| particle_vals(&scene, i, tau)).collect();
        Ok(Sample {
            scene,
            point,
            fields,
            rounding,
            support,
            cached,
            assignment: Vec::new(),
            point_particle: None,
            elsewhere: Arc::default(),
            second: Arc::default(),
            given_fields: false,
            flow: None,
        })
    }

    /// A flow's sample at its point: the fields are the flow's (to second order), and there
    /// are no particles (the evaluator refuses SPH constructs on it).
    pub fn flow(flow: crate::model::flow::Flow) -> Sample {
        let ff = FlowFields::new(flow);
        let point = ff.flow.point;
        let scene = Arc::new(Scene::without_particles(point[0], ff.flow.eos));
        let mut fields = FieldGradients { values: [0.0; 6], grads: [[0.0; 3]; 6] };
        let mut rounding = [[0.0; 3]; 6];
        for (k, n) in ff.fields.iter().enumerate() {
            fields.values[k] = n.v;
            fields.grads[k] = n.d;
            rounding[k] = n.sd;
        }
        Sample {
            scene,
            point,
            fields,
            rounding,
            support: Vec::new(),
            cached: Vec::new(),
            assignment: Vec::new(),
            point_particle: None,
            elsewhere: Arc::default(),
            second: Arc::default(),
            given_fields: false,
            flow: Some(Arc::new(ff)),
        }
    }

    /// The same sample with other field values and derivatives (an exact solution's), so
    /// that an expression of the fields alone is evaluated on those.
    pub fn with_fields(&self, fields: FieldGradients) -> Sample {
        Sample { fields, rounding: [[0.0; 3]; 6], given_fields: true, second: Arc::default(), ..self.clone() }
    }

    /// The sample at particle a's position r_a(τ), for an equation about every particle,
    /// with the particle indices bound as `assignment` says (its first is a).
    pub fn at_particle_of(scene: Arc<Scene>, tau: f64, assignment: Vec<(usize, usize)>) -> Result<Sample, FieldError> {
        let a = assignment[0].1;
        let r = scene.particles[a].position_at(tau - scene.tau0);
        let mut s = Sample::new(scene, [tau, r[0], r[1]])?;
        s.point_particle = Some(a);
        s.assignment = assignment;
        Ok(s)
    }

    /// The same point with another assignment of the particle indices (the point particle kept).
    pub fn with_assignment(&self, assignment: Vec<(usize, usize)>) -> Sample {
        Sample { assignment, ..self.clone() }
    }

    /// The sample at particle i's position at this τ (the fields there, for T_i).
    pub fn at_particle(&self, i: usize) -> Result<Arc<Sample>, String> {
        let mut memo = self.elsewhere.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, s)) = memo.iter().find(|(k, _)| *k == i) {
            return s.clone();
        }
        let tau = self.point[0];
        let r = self.scene.particles[i].position_at(tau - self.scene.tau0);
        let s = Sample::new(self.scene.clone(), [tau, r[0], r[1]])
            .map(Arc::new)
            .map_err(|e| format!("at particle {i}'s position: {e}"));
        memo.push((i, s.clone()));
        s
    }

    pub fn describe(&self) -> String {
        if let Some(f) = &self.flow {
            return format!("the flow at {}", f.flow.describe());
        }
        let [t, x, y] = self.point;
        match self.point_particle {
            Some(a) => format!("(tau, x, y) = ({t}, {x}, {y}), at particle {a}"),
            None => format!("(tau, x, y) = ({t}, {x}, {y})"),
        }
    }

    pub fn in_support(&self) -> &[usize] {
        &self.support
    }
    pub fn particle_count(&self) -> usize {
        self.scene.particles.len()
    }

    pub fn particle(&self, i: usize) -> ParticleVals {
        match self.support.binary_search(&i) {
            Ok(k) => self.cached[k],
            Err(_) => particle_vals(&self.scene, i, self.point[0]),
        }
    }

    fn second_order(&self) -> Result<&SecondOrder, String> {
        if self.given_fields {
            return Err("second derivatives of given fields (an exact solution's) are not carried".into());
        }
        self.second
            .get_or_init(|| {
                let tau = self.point[0];
                let particles: Vec<(usize, ParticleVals)> =
                    self.support.iter().map(|&i| (i, super::second::particle(&self.scene, i, tau))).collect();
                let fields = super::second::fields(&self.scene, self.point, &particles)?;
                Ok(SecondOrder { fields, particles })
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Field k carried to `order` (1: the dual path with the analytic path's rounding
    /// scales; 2: `second`).
    pub fn field_at(&self, k: usize, order: u8) -> Result<Num, String> {
        if let Some(f) = &self.flow {
            return Ok(f.fields[k].capped(order.max(1)));
        }
        if order < 2 {
            return Ok(self.field(k));
        }
        Ok(self.second_order()?.fields[k])
    }

    /// Particle i's quantities carried to `order`.
    pub fn particle_at(&self, i: usize, order: u8) -> Result<ParticleVals, String> {
        if order < 2 {
            return Ok(self.particle(i));
        }
        let second = self.second_order()?;
        Ok(match second.particles.binary_search_by_key(&i, |(k, _)| *k) {
            Ok(k) => second.particles[k].1,
            Err(_) => super::second::particle(&self.scene, i, self.point[0]),
        })
    }

    /// Field k at the point with its derivatives (dual path) and their rounding scales.
    pub fn field(&self, k: usize) -> Num {
        if let Some(f) = &self.flow {
            return f.fields[k].capped(1);
        }
        let (v, d) = (self.fields.values[k], self.fields.grads[k]);
        Num::first_order(v, d, v.abs(), [0, 1, 2].map(|c| d[c].abs() + self.rounding[k][c]))
    }

    /// W(√d2) from the model's generic kernel on a second-order dual (W, W', W'').
    pub fn kernel_of_d2(&self, d2: &Num) -> Num {
        let w = self.scene.kernel().w_of_d2(num_dual::Dual3_64::from_re(d2.v).derivative());
        d2.unary(w.re, w.v1, w.v2, w.v3)
    }

    /// dT/ds along the EOS at the field s, with its own derivatives (second-order dual).
    pub fn eos_derivative(&self) -> Num {
        let s = self.field(1);
        let t = self.scene.eos.temperature(num_dual::Dual3_64::from_re(s.v).derivative());
        // First order only: its second derivative would need the EOS's fourth.
        s.capped(1).unary(t.v1, t.v2, t.v3, 0.0)
    }
}

fn particle_vals(scene: &Scene, i: usize, tau: f64) -> ParticleVals {
    let p = &scene.particles[i];
    let dt = tau - scene.tau0;
    // σ_i and its rate by the dual path; the analytic one gives the rate's rounding scale.
    let (_, _, rate_scale) = analytic::own_density_rate(scene, i, tau);
    let sigma_dual = crate::model::own_density(scene, i, num_dual::Dual64::from_re(tau).derivative());
    let dt_scale = tau.abs() + scene.tau0.abs();
    let vel = p.velocity_at(dt);
    let pos = p.position_at(dt);
    let velocity = [0, 1].map(|k| {
        let a = p.acceleration[k];
        tau_num(vel[k], a, p.velocity[k].abs() + (a * dt).abs() + a.abs() * dt_scale, a.abs())
    });
    let position = [0, 1].map(|k| {
        let (v0, a) = (p.velocity[k], p.acceleration[k]);
        let scale =
            p.position[k].abs() + (v0 * dt).abs() + (0.5 * a * dt * dt).abs() + (v0.abs() + (a * dt).abs()) * dt_scale;
        tau_num(pos[k], vel[k], scale, v0.abs() + (a * dt).abs() + a.abs() * dt_scale)
    });
    let sos = p.s_over_sigma_at(dt);
    let rate_sos = p.s_over_sigma_rate;
    ParticleVals {
        nu: p.nu,
        sigma: tau_num(sigma_dual.re, sigma_dual.eps, sigma_dual.re.abs(), sigma_dual.eps.abs() + rate_scale),
        s_over_sigma: tau_num(
            sos,
            rate_sos,
            p.s_over_sigma.abs() + (rate_sos * dt).abs() + rate_sos.abs() * dt_scale,
            rate_sos.abs(),
        ),
        velocity,
        position,
    }
}
