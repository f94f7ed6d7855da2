//! Equations of state T(s). the scene model (docs/conventions.md, "The fields") fixes the conformal one, s = κ T³.

use super::DualF64;

/// An equation of state gives T as a function of the entropy density s. Generic over dual
/// numbers so the dual path differentiates it; `dtemperature_ds` is the analytic path's.
pub trait EquationOfState {
    fn temperature<D: DualF64>(&self, s: D) -> D;
    fn dtemperature_ds(&self, s: f64) -> f64;
    /// s as a function of T, the inverse of `temperature` (a flow's fields start from T).
    fn entropy_density<D: DualF64>(&self, t: D) -> D;
}

/// s = κ T³, so T = (s/κ)^{1/3} and dT/ds = T/(3s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conformal {
    pub kappa: f64,
}

impl EquationOfState for Conformal {
    fn temperature<D: DualF64>(&self, s: D) -> D {
        (s / self.kappa).cbrt()
    }
    fn dtemperature_ds(&self, s: f64) -> f64 {
        self.temperature(s) / (3.0 * s)
    }
    fn entropy_density<D: DualF64>(&self, t: D) -> D {
        t * t * t * self.kappa
    }
}

/// The EOS kinds a scene file can name. A new EOS is a new variant and a trait impl.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eos {
    Conformal(Conformal),
}

impl EquationOfState for Eos {
    fn temperature<D: DualF64>(&self, s: D) -> D {
        match self {
            Eos::Conformal(e) => e.temperature(s),
        }
    }
    fn dtemperature_ds(&self, s: f64) -> f64 {
        match self {
            Eos::Conformal(e) => e.dtemperature_ds(s),
        }
    }
    fn entropy_density<D: DualF64>(&self, t: D) -> D {
        match self {
            Eos::Conformal(e) => e.entropy_density(t),
        }
    }
}

impl Eos {
    /// The name a scene file gives this kind (`[eos] kind = "conformal"`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Eos::Conformal(_) => "conformal",
        }
    }

    /// The parameters an EOS kind has, by the names a scene file and the notation use.
    pub fn parameters(kind: &str) -> Option<&'static [&'static str]> {
        match kind {
            "conformal" => Some(&["kappa"]),
            _ => None,
        }
    }

    /// The value of one of this EOS's parameters.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        match (self, name) {
            (Eos::Conformal(c), "kappa") => Some(c.kappa),
            _ => None,
        }
    }
}
