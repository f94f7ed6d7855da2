//! A flow: continuum fields of a fluid at one point of Milne coordinates, boost invariant (no
//! η component, no η dependence), given as jets — the value, the first and the second
//! derivatives in (τ, x, y), the Taylor coefficients of a local solution. The fields are the
//! temperature T, the transverse components u^x, u^y of the four-velocity (u^τ follows from
//! u·u = 1, u^η = 0), the bulk pressure Π and a conserved density σ. The spatial parts are
//! drawn (`random_data`); the τ parts are solved from a premise's equations of motion
//! (`eval::flow`), so a drawn flow with its solved parts obeys them at the point.

use super::eos::Eos;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// The variables of a flow, in the order of `Flow::jets`.
pub const FLOW_VARIABLES: [&str; 5] = ["T", "u^x", "u^y", "Pi", "sigma"];
pub const T: usize = 0;
pub const UX: usize = 1;
pub const UY: usize = 2;
pub const PI: usize = 3;
pub const SIGMA: usize = 4;

/// The printed names a notation gives the flow's fields (besides T and u), and their variable.
pub const FLOW_FIELD_NAMES: [(&str, usize); 2] = [("bulk_pressure", PI), ("density", SIGMA)];

/// A jet at the point: value, ∂_k (k = τ, x, y), ∂_k∂_l (symmetric).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet {
    pub v: f64,
    pub d: [f64; 3],
    pub h: [[f64; 3]; 3],
}

/// A flow at `point` = (τ, x, y): the EOS, the jets of `FLOW_VARIABLES`, the premise's
/// constants (ζ, τ_Π: drawn per flow), and the rounding scale of every jet part (the drawn
/// ones are exact: their own size; the solved ones the solve's error estimate).
#[derive(Clone, Debug, PartialEq)]
pub struct Flow {
    pub point: [f64; 3],
    pub eos: Eos,
    pub jets: [Jet; 5],
    pub scales: [Jet; 5],
    pub constants: Vec<(String, f64)>,
    /// Which variables the premise evolves; the others are zero with every derivative (Π in
    /// an ideal fluid).
    pub evolved: [bool; 5],
}

/// The ranges flows are drawn from: τ in [0.3, 4]; x, y in [−2, 2]; T in [0.15, 0.6];
/// transverse speed up to 0.95 (γ up to 3.2); σ in [0.5, 2]; Π up to a third of P; each
/// gradient of a field up to its own size per unit length (as the SPH scenes' are), second
/// derivatives alike.
pub const MAX_SPEED: f64 = 0.95;

/// Free data for a flow: values and spatial derivatives drawn, τ parts zero (to be solved).
/// `evolved`: the variables the premise evolves; `constants`: (name, lo, hi) drawn
/// log-uniformly; `bjorken`: u^x = u^y = 0 and every spatial derivative zero.
pub fn random_data(
    r: &mut ChaCha8Rng,
    eos: Eos,
    evolved: [bool; 5],
    constants: &[(String, f64, f64)],
    bjorken: bool,
) -> Flow {
    let point = [r.random_range(0.3..4.0), r.random_range(-2.0..2.0), r.random_range(-2.0..2.0)];
    let temperature: f64 = r.random_range(0.15..0.6);
    let speed = MAX_SPEED * r.random_range(0.0..1.0f64).sqrt();
    let phi = r.random_range(0.0..std::f64::consts::TAU);
    let gamma = 1.0 / (1.0 - speed * speed).sqrt();
    let (ux, uy) = (gamma * speed * phi.cos(), gamma * speed * phi.sin());
    let pressure = match eos {
        Eos::Conformal(c) => 0.25 * c.kappa * temperature.powi(4),
    };
    let values = [temperature, ux, uy, r.random_range(-1.0..1.0) * pressure / 3.0, r.random_range(0.5..2.0)];
    let mut jets = [Jet::default(); 5];
    for (k, jet) in jets.iter_mut().enumerate() {
        if !evolved[k] {
            continue;
        }
        // u's components get gradients of the size of γ (a velocity field varying by order
        // one per unit length); the others their own value's.
        let size = if k == UX || k == UY { gamma } else { values[k].abs() };
        jet.v = values[k];
        for c in 1..3 {
            jet.d[c] = size * r.random_range(-1.0..1.0);
        }
        for (a, b) in [(1, 1), (1, 2), (2, 2)] {
            let x = size * r.random_range(-1.0..1.0);
            jet.h[a][b] = x;
            jet.h[b][a] = x;
        }
    }
    let constants =
        constants.iter().map(|(n, lo, hi)| (n.clone(), lo * (hi / lo).powf(r.random_range(0.0..1.0)))).collect();
    // Bjorken's symmetry: at rest in the transverse plane, and uniform in it.
    if bjorken {
        for (k, jet) in jets.iter_mut().enumerate() {
            let v = if k == UX || k == UY { 0.0 } else { jet.v };
            *jet = Jet { v, ..Jet::default() };
        }
    }
    let scales = jets.map(|j| Jet { v: j.v.abs(), d: j.d.map(f64::abs), h: j.h.map(|row| row.map(f64::abs)) });
    Flow { point, eos, jets, scales, constants, evolved }
}

impl Flow {
    /// The constant `name` of this flow's premise.
    pub fn constant(&self, name: &str) -> Option<f64> {
        self.constants.iter().find(|(n, _)| n == name).map(|(_, x)| *x)
    }

    pub fn describe(&self) -> String {
        let [t, x, y] = self.point;
        let c: Vec<String> = self.constants.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        let extra = if c.is_empty() { String::new() } else { format!(", {}", c.join(", ")) };
        format!(
            "(tau, x, y) = ({t}, {x}, {y}), T = {}, u^x = {}, u^y = {}, Pi = {}, sigma = {}{extra}",
            self.jets[T].v, self.jets[UX].v, self.jets[UY].v, self.jets[PI].v, self.jets[SIGMA].v
        )
    }
}
