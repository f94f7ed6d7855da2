//! Named errors. Every bad input maps to one of these; the CLI prints it and exits with 2.

use thiserror::Error;

/// Where in a scene file a problem sits: the file, and where it applies, particle and key.
#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    pub file: String,
    pub particle: Option<usize>,
    pub key: Option<String>,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(i) = self.particle {
            write!(f, ": particle {i}")?;
        }
        if let Some(k) = &self.key {
            write!(f, ": key `{k}`")?;
        }
        Ok(())
    }
}

#[derive(Debug, Error, PartialEq)]
pub enum SceneError {
    #[error("{file}: cannot read scene file: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: malformed scene file: {message}")]
    Malformed { file: String, message: String },
    #[error("{at}: unknown key")]
    UnknownKey { at: Location },
    #[error("{at}: missing key")]
    MissingKey { at: Location },
    #[error("{at}: expected {expected}")]
    WrongType { at: Location, expected: &'static str },
    #[error("{at}: value is not finite")]
    NonFinite { at: Location },
    #[error("{at}: must be > 0, got {value}")]
    NotPositive { at: Location, value: f64 },
    #[error("{at}: speed |v| = {speed} must be < 1")]
    Superluminal { at: Location, speed: f64 },
    #[error("{file}: unknown EOS kind `{kind}` (known: conformal)")]
    UnknownEos { file: String, kind: String },
    #[error("{file}: the scene has no particles")]
    NoParticles { file: String },
    #[error("{at}: {value:e} is outside the range a scene may take: {range}")]
    OutOfRange { at: Location, value: f64, range: &'static str },
}

/// Why a field, or a derivative of it, is undefined at a point.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FieldError {
    #[error("tau = {tau:?} must be > 0 (Milne time)")]
    TauNotPositive { tau: f64 },
    #[error("point is not finite")]
    PointNotFinite,
    #[error("s = 0 at (tau, x, y) = ({tau:?}, {x:?}, {y:?}): the point is outside every kernel's support")]
    OutsideSupport { tau: f64, x: f64, y: f64 },
    #[error("s = {s} <= 0 at (tau, x, y) = ({tau:?}, {x:?}, {y:?}): T(s) is undefined")]
    EntropyNotPositive { tau: f64, x: f64, y: f64, s: f64 },
    #[error("vtilde = {vtilde} >= 1 at (tau, x, y) = ({tau:?}, {x:?}, {y:?}): gamma is undefined")]
    VtildeNotSubluminal { tau: f64, x: f64, y: f64, vtilde: f64 },
    #[error(
        "particle {particle} is at rest with nonzero acceleration at tau = {tau:?}: |v_i(tau)| has a kink, d|v|/dtau does not exist"
    )]
    SpeedKink { particle: usize, tau: f64 },
    #[error("finite difference step left the domain: {0}")]
    FdDomain(Box<FieldError>),
    /// A result or its error bound is not a finite f64: named, never printed as a number.
    #[error("{method}: {what} at (tau, x, y) = ({tau:?}, {x:?}, {y:?}) {why}")]
    NotFinite { method: &'static str, what: String, tau: f64, x: f64, y: f64, why: &'static str },
}

impl FieldError {
    /// `what` at `at` is not finite: overflowed, or lost all its digits (a NaN).
    pub fn not_finite(method: &'static str, what: impl Into<String>, value: f64, at: [f64; 3]) -> FieldError {
        FieldError::NotFinite {
            method,
            what: what.into(),
            tau: at[0],
            x: at[1],
            y: at[2],
            why: if value.is_nan() {
                "loses all its digits (an overflow cancelled by another, or 0/0, on the way)"
            } else {
                "overflows f64 (the scene's scales are too far apart)"
            },
        }
    }

    /// A non-finite value named as such; a finite one by the error `otherwise` builds.
    pub fn unless_finite(
        method: &'static str,
        what: &str,
        v: f64,
        at: [f64; 3],
        otherwise: impl FnOnce() -> FieldError,
    ) -> FieldError {
        if v.is_finite() { otherwise() } else { FieldError::not_finite(method, what, v, at) }
    }

    /// A kink found from Δ = τ − τ0 names the time τ.
    pub fn at_time_offset(self, tau0: f64) -> FieldError {
        match self {
            FieldError::SpeedKink { particle, tau } => FieldError::SpeedKink { particle, tau: tau + tau0 },
            e => e,
        }
    }
}

/// Why a normal vector is undefined.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum NormalError {
    #[error("|dT| = 0 to rounding: the isotherm has no normal here")]
    GradientVanishes,
    #[error(
        "the isotherm is null here: (d_tau T)^2 - |grad T|^2 is {relative_square:e} of |dT|^2, zero to rounding: no unit normal"
    )]
    NullSurface { relative_square: f64 },
    #[error(transparent)]
    Field(#[from] FieldError),
}

/// A command-line point `TAU,X,Y` that does not parse.
#[derive(Debug, Error, PartialEq)]
#[error("malformed point `{input}`: expected TAU,X,Y (three finite numbers, TAU > 0)")]
pub struct PointError {
    pub input: String,
}

/// A malformed errata gate file.
#[derive(Debug, Error, PartialEq)]
pub enum GateError {
    #[error("{file}: cannot read errata file: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: malformed errata file: {message}")]
    Malformed { file: String, message: String },
    #[error("{file}: unknown equation id `{id}`")]
    UnknownId { file: String, id: String },
}
