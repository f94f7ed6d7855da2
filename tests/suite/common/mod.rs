//! Proptest strategies for scenes and points, shared by the test files.
#![allow(dead_code)]

use derivcheck::model::{Conformal, Eos, Particle, Scene};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A particle in units of h: position within a disc that keeps the scene overlapping,
/// speed up to 0.95 (a tenth at rest), acceleration up to 0.3, optional bulk rates.
fn particle(spread: f64, bulk: bool) -> impl Strategy<Value = Particle> {
    (
        (0.0..1.0f64, 0.0..2.0 * PI),
        (0.0..1.0f64, 0.0..0.95f64, 0.0..2.0 * PI),
        (0.0..0.3f64, 0.0..2.0 * PI),
        0.3..2.0f64,
        (0.5..1.5f64, -0.3..0.3f64),
    )
        .prop_map(move |((rr, ra), (rest, speed, va), (am, aa), nu, (sos, rate))| {
            let at_rest = rest < 0.1;
            let r = spread * rr.sqrt();
            let speed = if at_rest { 0.0 } else { speed };
            Particle {
                position: [r * ra.cos(), r * ra.sin()],
                velocity: [speed * va.cos(), speed * va.sin()],
                // At rest with an acceleration |v(τ)| has a kink at τ0; that case has its own test.
                acceleration: if at_rest { [0.0; 2] } else { [am * aa.cos(), am * aa.sin()] },
                nu,
                s_over_sigma: if bulk { sos } else { 1.0 },
                s_over_sigma_rate: if bulk { rate } else { 0.0 },
            }
        })
}

/// Scenes of 1–`max_n` particles, τ0 in [0.2, 10], h in [0.3, 2], κ in [0.5, 5].
pub fn scene(max_n: usize, bulk: bool) -> impl Strategy<Value = Scene> {
    (1..=max_n, 0.2..10.0f64, 0.3..2.0f64, 0.5..5.0f64).prop_flat_map(move |(n, tau0, h, kappa)| {
        let spread = 0.8 * (n as f64).sqrt();
        proptest::collection::vec(particle(spread, bulk), n).prop_map(move |ps| {
            let ps = ps.into_iter().map(|p| Particle { position: p.position.map(|c| c * h), ..p }).collect();
            Scene::new(tau0, h, Eos::Conformal(Conformal { kappa }), ps).expect("strategy makes valid scenes")
        })
    })
}

/// Where a point sits relative to a chosen particle.
#[derive(Clone, Copy, Debug)]
pub enum Spot {
    OnParticle,
    Inside(f64),
    /// Just off a kernel knot: q = knot · (1 + offset).
    NearKnot {
        knot: f64,
        offset: f64,
    },
}

pub fn spot() -> impl Strategy<Value = Spot> {
    prop_oneof![
        1 => Just(Spot::OnParticle),
        4 => (0.0..1.99f64).prop_map(Spot::Inside),
        1 => (prop_oneof![Just(1.0), Just(2.0)], -1e-3..1e-3f64)
            .prop_map(|(knot, offset)| Spot::NearKnot { knot, offset: if knot == 2.0 { -offset.abs() - 1e-6 } else { offset } }),
    ]
}

/// (particle selector, spot, direction, Δτ as a fraction of its allowed range).
pub fn point_spec() -> impl Strategy<Value = (prop::sample::Index, Spot, f64, f64)> {
    (any::<prop::sample::Index>(), spot(), 0.0..2.0 * PI, -1.0..1.0f64)
}

/// The point (τ, x, y) a spec names in a scene. Δτ stays within ±0.1 (and τ > 0.8 τ0), so
/// |v_i(τ)| < 0.95 + 0.3·0.1 < 1.
pub fn point(scene: &Scene, (idx, spot, dir, dtau): (prop::sample::Index, Spot, f64, f64)) -> [f64; 3] {
    let dt = dtau * if dtau < 0.0 { (0.2 * scene.tau0).min(0.1) } else { 0.1 };
    let p = &scene.particles[idx.index(scene.particles.len())];
    let r = p.position_at(dt);
    let q = match spot {
        Spot::OnParticle => 0.0,
        Spot::Inside(q) => q,
        Spot::NearKnot { knot, offset } => knot * (1.0 + offset),
    };
    [scene.tau0 + dt, r[0] + q * scene.h * dir.cos(), r[1] + q * scene.h * dir.sin()]
}

pub fn conformal(kappa: f64) -> Eos {
    Eos::Conformal(Conformal { kappa })
}

/// Where a `proptest!` keeps the failures it shrinks, and reads them back first: beside its
/// source file, tests/suite/<module>.proptest-regressions. (Proptest's default, a parallel
/// tests/proptest-regressions/<module>.txt, would never read the files kept here.)
pub fn persistence() -> Option<Box<dyn proptest::test_runner::FailurePersistence>> {
    Some(Box::new(proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions")))
}

/// A Markdown text's report over `scenes` random scenes of each kind (4 points each) from
/// `seed`, read through the project's notation.
pub fn verify_text(text: &str, seed: u64, scenes: usize) -> derivcheck::check::findings::Report {
    use derivcheck::check::{program::Program, samples::Samples, verify};
    let nt = notation();
    let doc = derivcheck::read::document::read(text, "t.md", false, &nt).unwrap();
    verify::verify_program(
        &Program::new(doc, nt),
        &Samples::random(seed, scenes, 4),
        &verify::fresh_samples(seed, scenes),
    )
}

/// A normal, Eq. 307, from three rows `(component, right side)`, and its normalization,
/// Eq. 308 as the excerpt prints it.
pub fn normal_document(rows: [(&str, &str); 3]) -> String {
    let rows: Vec<String> = rows.iter().map(|(name, rhs)| format!("({name})_\\alpha &= {rhs}")).collect();
    format!(
        "$$\\begin{{aligned}}{}\\end{{aligned}}\\tag{{307}}$$\n\n$$c_\\alpha = \\frac{{1}}{{\\sqrt{{\\left(\\frac{{\\partial T_\\alpha}}{{\\partial \\tau}}\\right)^2 + \\left(\\frac{{\\partial T_\\alpha}}{{\\partial x}}\\right)^2 + \\left(\\frac{{\\partial T_\\alpha}}{{\\partial y}}\\right)^2}}}}\\tag{{308}}$$\n",
        rows.join(" \\\\ ")
    )
}

/// c_α ∂T_α/∂k, the right side of a normal's component as Eq. 307 prints it.
pub fn c_dt(coordinate: &str) -> String {
    format!("c_\\alpha \\frac{{\\partial T_\\alpha}}{{\\partial {coordinate}}}")
}

/// The repository's manifest, as a run from the checkout's root reads it (the tests run there).
pub fn manifest() -> derivcheck::read::manifest::Manifest {
    derivcheck::read::manifest::Manifest::load(std::path::Path::new(derivcheck::read::manifest::DEFAULT_PATHS[1]))
        .expect("the repository's manifest")
}

/// The excerpt's notation, derivations/notation.toml.
pub fn notation() -> derivcheck::read::Notation {
    static N: std::sync::OnceLock<derivcheck::read::Notation> = std::sync::OnceLock::new();
    N.get_or_init(|| {
        let m = manifest();
        derivcheck::read::Notation::load(&m.path(m.notation.as_deref().expect("the repository names its notation")))
            .expect("the repository's notation")
    })
    .clone()
}

/// The manifest's programs: the excerpt, and the identities its Appendix A names.
pub fn defaults() -> Vec<derivcheck::check::program::Program> {
    derivcheck::check::program::Program::load(&[], None, Some(&manifest())).expect("the repository's documents")
}

/// The excerpt alone (the manifest's first document).
pub fn excerpt() -> derivcheck::check::program::Program {
    defaults().remove(0)
}

/// The text of the excerpt, derivations/excerpt.md.
pub fn excerpt_text() -> String {
    std::fs::read_to_string("derivations/excerpt.md").expect("the excerpt")
}

/// The default run's report (the manifest's documents as one report).
pub fn verify_defaults(
    samples: &derivcheck::check::samples::Samples,
    fresh: &derivcheck::check::samples::Samples,
) -> derivcheck::check::findings::Report {
    derivcheck::check::verify::verify_programs(&defaults(), samples, fresh)
}
