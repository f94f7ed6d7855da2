//! Verdicts, computed on every run from the samples: each line against the truth and the
//! line before, where an error enters, the worst (and shrunk) scene, corrections proposed by
//! the edit search and re-checked on fresh samples, the other gradient convention, the
//! alternative readings, and for Appendix A the residual as γ grows.

use super::diagnosis::{Edit, apply, search};
use super::lines::{Variant, absolute_residual, relative_residual, relative_step, tolerance};
use super::normal_checks::{self, NormalSample};
use super::samples::{Samples, SphSample};
use super::shrink::shrink;
use crate::catalogue::normal_vector::{COMPONENT_LATEX, PRINTED_SIGNS};
use crate::catalogue::terms::Ctx;
use crate::catalogue::{Check, Domain, Entry, Group, Line, catalogue};
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Holds,
    Fails,
    NotCheckable,
}

impl Verdict {
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::NotCheckable => "not-checkable",
        }
    }
}

#[derive(Clone, Debug)]
pub struct LineReport {
    /// 1-based.
    pub index: usize,
    pub latex: String,
    pub side_claim: bool,
    pub holds: bool,
    pub max_rel_residual: f64,
    /// Against the line before (None for the first line of a chain).
    pub consistent_with_previous: Option<bool>,
}

#[derive(Clone, Debug)]
pub struct Correction {
    pub line: usize,
    pub edits: Vec<String>,
    /// The corrected line (or, for Eq. 307, the corrected equation) in LaTeX.
    pub latex: String,
    /// Re-checked on fresh samples (another seed): holds there too.
    pub holds_on_fresh_samples: bool,
}

#[derive(Clone, Debug)]
pub struct Worst {
    pub origin: String,
    pub point: [f64; 3],
    pub rel_residual: f64,
    pub particles: usize,
    /// The smallest sub-scene (particles removed, accelerations and rates zeroed where
    /// the failure survives) that still fails at the point, as a scene file.
    pub shrunk_toml: String,
    pub shrunk_particles: usize,
}

#[derive(Clone, Debug)]
pub struct Alternative {
    pub name: String,
    pub verdict: Verdict,
    pub max_rel_residual: f64,
}

/// Appendix A: the largest residual among samples with γ in [lo, hi).
#[derive(Clone, Debug)]
pub struct GammaBin {
    pub lo: f64,
    pub hi: f64,
    pub samples: usize,
    pub max_abs_residual: f64,
    pub max_rel_residual: f64,
}

#[derive(Clone, Debug)]
pub struct EquationReport {
    pub id: &'static str,
    pub numbered: bool,
    pub group: Group,
    pub latex: &'static str,
    pub claim: &'static str,
    pub reading: &'static str,
    pub domain: Domain,
    pub verdict: Verdict,
    pub max_rel_residual: Option<f64>,
    pub samples: usize,
    pub lines: Vec<LineReport>,
    /// 1-based line where the error enters.
    pub enters: Option<usize>,
    pub reason: Option<String>,
    pub corrections: Vec<Correction>,
    pub worst: Option<Worst>,
    /// The verdict with ∇W read as the gradient with respect to the particle position.
    pub particle_gradient: Option<Verdict>,
    pub alternatives: Vec<Alternative>,
    pub notes: Vec<String>,
    pub gamma_profile: Vec<GammaBin>,
}

#[derive(Clone, Debug)]
pub struct ConventionSummary {
    pub field_point_fails: Vec<&'static str>,
    pub particle_position_fails: Vec<&'static str>,
    /// The convention (if any) under which no SPH equation fails.
    pub consistent: Option<&'static str>,
}

#[derive(Clone, Debug)]
pub struct Report {
    pub samples: String,
    pub equations: Vec<EquationReport>,
    pub conventions: ConventionSummary,
}

impl Report {
    pub fn equation(&self, id: &str) -> Option<&EquationReport> {
        self.equations.iter().find(|e| e.id == id)
    }
}

/// The contexts an entry is evaluated on.
pub fn contexts<'a>(samples: &'a Samples, domain: Domain) -> Vec<Ctx<'a>> {
    match domain {
        Domain::Ideal => samples.ideal.iter().map(|s| Ctx::Sph(&s.ctx)).collect(),
        Domain::Bulk => samples.bulk.iter().map(|s| Ctx::Sph(&s.ctx)).collect(),
        Domain::Projector => samples.projector.iter().map(Ctx::App).collect(),
    }
}

fn sph<'a>(samples: &'a Samples, domain: Domain) -> &'a [SphSample] {
    match domain {
        Domain::Ideal => &samples.ideal,
        _ => &samples.bulk,
    }
}

/// (largest relative residual, index of the sample where it occurs).
fn worst_residual(v: &Variant, ctxs: &[Ctx]) -> (f64, usize) {
    ctxs.iter()
        .enumerate()
        .map(|(i, c)| (relative_residual(v, c), i))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

pub fn holds_on(v: &Variant, ctxs: &[Ctx]) -> bool {
    ctxs.iter().all(|c| relative_residual(v, c) <= tolerance())
}

fn as_printed(line: &Line) -> Variant {
    Variant { line: line.clone(), particle_gradient: false }
}

/// Verdict of a list of lines under one convention.
fn lines_verdict(lines: &[Line], ctxs: &[Ctx], particle_gradient: bool) -> (Verdict, f64) {
    let worst = lines
        .iter()
        .map(|l| worst_residual(&Variant { line: l.clone(), particle_gradient }, ctxs).0)
        .fold(0.0, f64::max);
    (if worst <= tolerance() { Verdict::Holds } else { Verdict::Fails }, worst)
}

/// Everything the report needs for one entry.
pub fn check_entry(entry: &Entry, samples: &Samples, fresh: &Samples) -> EquationReport {
    let mut r = EquationReport {
        id: entry.id,
        numbered: entry.numbered,
        group: entry.group,
        latex: entry.latex,
        claim: entry.claim,
        reading: entry.reading,
        domain: entry.domain,
        verdict: Verdict::NotCheckable,
        max_rel_residual: None,
        samples: 0,
        lines: Vec::new(),
        enters: None,
        reason: None,
        corrections: Vec::new(),
        worst: None,
        particle_gradient: None,
        alternatives: Vec::new(),
        notes: Vec::new(),
        gamma_profile: Vec::new(),
    };
    match &entry.check {
        Check::NotCheckable(reason) => r.reason = Some(reason.to_string()),
        Check::Lines(lines) => check_lines(&mut r, entry, lines, samples, fresh),
        Check::NormalProperties => check_normal(&mut r, samples, fresh),
        Check::Normalization => check_normalization(&mut r, samples),
    }
    r
}

fn check_lines(r: &mut EquationReport, entry: &Entry, lines: &[Line], samples: &Samples, fresh: &Samples) {
    let ctxs = contexts(samples, entry.domain);
    r.samples = ctxs.len();
    if ctxs.is_empty() {
        r.reason = Some(match entry.domain {
            Domain::Ideal => {
                "no sample of the ideal case: the scene has (s/σ)_i ≠ 1 or rates (Section VII A assumes (s/σ) = 1)"
                    .into()
            }
            _ => "no point where the fields are defined".into(),
        });
        return;
    }
    let fresh_ctxs = contexts(fresh, entry.domain);
    let mut worst_all = 0.0f64;
    for (k, line) in lines.iter().enumerate() {
        let v = as_printed(line);
        let (worst, _) = worst_residual(&v, &ctxs);
        worst_all = worst_all.max(worst);
        let chained = k > 0 && !line.side_claim;
        let consistent = chained.then(|| {
            let prev = as_printed(&lines[k - 1]);
            ctxs.iter().all(|c| relative_step(&prev, &v, c) <= tolerance())
        });
        r.lines.push(LineReport {
            index: k + 1,
            latex: line.latex.clone(),
            side_claim: line.side_claim,
            holds: worst <= tolerance(),
            max_rel_residual: worst,
            consistent_with_previous: consistent,
        });
    }
    r.max_rel_residual = Some(worst_all);
    r.verdict = if r.lines.iter().all(|l| l.holds) { Verdict::Holds } else { Verdict::Fails };
    r.enters = r.lines.iter().find(|l| !l.holds).map(|l| l.index);
    let has_kernel_gradient =
        lines.iter().flat_map(|l| &l.terms).any(|t| t.sum.as_ref().is_some_and(|(_, k)| k.has_gradient()));
    if has_kernel_gradient {
        r.particle_gradient = Some(lines_verdict(lines, &ctxs, true).0);
    }
    for alt in &entry.alternatives {
        let (verdict, worst) = lines_verdict(&alt.lines, &ctxs, false);
        r.alternatives.push(Alternative { name: alt.name.to_string(), verdict, max_rel_residual: worst });
    }
    if entry.domain == Domain::Projector {
        r.gamma_profile = gamma_profile(lines, samples);
    }
    if r.verdict != Verdict::Fails {
        return;
    }
    // Diagnose every failing line: the one where the error enters, and those carrying it.
    for l in r.lines.clone().iter().filter(|l| !l.holds) {
        let line = &lines[l.index - 1];
        for edits in search(line, |v| holds_on(v, &ctxs)).into_iter().take(4) {
            let v = apply(line, &edits);
            r.corrections.push(Correction {
                line: l.index,
                edits: edits.iter().map(|e: &Edit| e.describe(line)).collect(),
                latex: v.line.latex.clone()
                    + if v.particle_gradient {
                        r"\quad (\nabla W \equiv \partial W/\partial \mathbf{r}_i)"
                    } else {
                        ""
                    },
                holds_on_fresh_samples: holds_on(&v, &fresh_ctxs),
            });
        }
    }
    // The worst sample of the entering line, and a minimal scene that still fails there.
    let entering = as_printed(&lines[r.enters.expect("a failing line") - 1]);
    let (rel, at) = worst_residual(&entering, &ctxs);
    if entry.domain != Domain::Projector {
        let s = &sph(samples, entry.domain)[at];
        let bulk = entry.domain == Domain::Bulk;
        let small = shrink(&s.scene, s.point, bulk, |scene| {
            crate::catalogue::context::SphCtx::new(scene, s.point)
                .is_ok_and(|c| relative_residual(&entering, &Ctx::Sph(&c)) > tolerance())
        });
        r.worst = Some(Worst {
            origin: s.origin.clone(),
            point: s.point,
            rel_residual: rel,
            particles: s.scene.particles.len(),
            shrunk_particles: small.particles.len(),
            shrunk_toml: small.to_toml(),
        });
    }
}

fn gamma_profile(lines: &[Line], samples: &Samples) -> Vec<GammaBin> {
    let edges = [1.0, 3.0, 10.0, 30.0, 100.0 + 1e-9];
    edges
        .windows(2)
        .map(|w| {
            let in_bin: Vec<_> = samples.projector.iter().filter(|c| c.gamma >= w[0] && c.gamma < w[1]).collect();
            let (mut abs, mut rel) = (0.0f64, 0.0f64);
            for c in &in_bin {
                for l in lines {
                    let v = as_printed(l);
                    abs = abs.max(absolute_residual(&v, &Ctx::App(c)));
                    rel = rel.max(relative_residual(&v, &Ctx::App(c)));
                }
            }
            GammaBin { lo: w[0], hi: w[1].floor(), samples: in_bin.len(), max_abs_residual: abs, max_rel_residual: rel }
        })
        .collect()
}

/// Eq. 307 with `signs`: which readings hold (covariant, contravariant), and the worst
/// residual of the printed (covariant) reading in units of the tolerance.
fn normal_readings(ns: &[NormalSample], signs: [f64; 3]) -> (bool, bool, f64) {
    let (cov, contra, rot) = normal_checks::residuals(ns, signs);
    (cov.max(rot) <= 1.0, contra.max(rot) <= 1.0, cov.max(rot))
}

fn check_normal(r: &mut EquationReport, samples: &Samples, fresh: &Samples) {
    let ns = normal_checks::prepare(&samples.bulk);
    let fresh_ns = normal_checks::prepare(&fresh.bulk);
    r.samples = ns.len();
    if ns.is_empty() {
        r.reason = Some("no point with a nonzero ∂T".into());
        return;
    }
    let (cov, contra, _) = normal_readings(&ns, PRINTED_SIGNS);
    let (raw_cov, raw_contra, raw_rot) = normal_checks::raw_residuals(&ns, PRINTED_SIGNS, false);
    let worst = raw_cov.max(raw_rot);
    r.max_rel_residual = Some(worst);
    r.verdict = if cov || contra { Verdict::Holds } else { Verdict::Fails };
    r.alternatives.push(Alternative {
        name: "contravariant reading: g_{μν} n^μ t^ν = 0".into(),
        verdict: if contra { Verdict::Holds } else { Verdict::Fails },
        max_rel_residual: raw_contra.max(raw_rot),
    });
    // Single sign flips, as the diagnosis edits.
    let names = ["n_τ", "n_x", "n_y"];
    let mut repairs_printed = None;
    for k in 0..3 {
        let mut signs = PRINTED_SIGNS;
        signs[k] = -signs[k];
        let (c, ct, _) = normal_readings(&ns, signs);
        if !(c || ct) {
            continue;
        }
        if c && repairs_printed.is_none() {
            repairs_printed = Some(k);
        }
        let (fc, fct, _) = normal_readings(&fresh_ns, signs);
        let comps: Vec<String> = (0..3)
            .map(|j| {
                let sign = if signs[j] < 0.0 { "-" } else { "" };
                let (lo, d) = [(r"\tau", r"\tau"), ("x", "x"), ("y", "y")][j];
                format!(r"(n_{lo})_\alpha = {sign}c_\alpha \frac{{\partial T_\alpha}}{{\partial {d}}}")
            })
            .collect();
        r.corrections.push(Correction {
            line: k + 1,
            edits: vec![format!(
                "flip the sign of {} ({} reading holds)",
                names[k],
                if c { "covariant n_μ = c ∂_μT" } else { "contravariant n^μ = c g^{μν}∂_νT" }
            )],
            latex: comps.join(r",\quad "),
            holds_on_fresh_samples: if c { fc } else { fct },
        });
    }
    for (k, latex) in COMPONENT_LATEX.iter().enumerate() {
        r.lines.push(LineReport {
            index: k + 1,
            latex: latex.to_string(),
            side_claim: true,
            holds: r.verdict == Verdict::Holds || repairs_printed != Some(k),
            max_rel_residual: if repairs_printed == Some(k) { worst } else { 0.0 },
            consistent_with_previous: None,
        });
    }
    if r.verdict == Verdict::Fails {
        r.enters = repairs_printed.map(|k| k + 1);
        if let Some((w, rel)) = normal_checks::worst(&ns, PRINTED_SIGNS) {
            let s = &samples.bulk[w.sample];
            // A sub-scene still fails if, at the same point, the printed normal is orthogonal
            // under neither reading or does not rotate with the scene.
            let small = shrink(&s.scene, s.point, true, |scene| {
                crate::catalogue::context::SphCtx::new(scene, s.point).is_ok_and(|ctx| {
                    let one = SphSample {
                        origin: String::new(),
                        scene: std::sync::Arc::new(scene.clone()),
                        point: s.point,
                        ctx,
                    };
                    let prepared = normal_checks::prepare(std::slice::from_ref(&one));
                    let (c, ct, _) = normal_readings(&prepared, PRINTED_SIGNS);
                    !prepared.is_empty() && !(c || ct)
                })
            });
            r.worst = Some(Worst {
                origin: s.origin.clone(),
                point: s.point,
                rel_residual: rel * w.tol,
                particles: s.scene.particles.len(),
                shrunk_particles: small.particles.len(),
                shrunk_toml: small.to_toml(),
            });
        }
        r.notes.push(format!(
            "the printed normal is orthogonal to the isotherm under neither reading, and rotating the scene by {} rad does not rotate (n_x, n_y) with it",
            normal_checks::ROTATION_ANGLE
        ));
    }
}

fn check_normalization(r: &mut EquationReport, samples: &Samples) {
    let ns = normal_checks::prepare(&samples.bulk);
    r.samples = ns.len();
    let (euclid, minkowski) = normal_checks::normalization(&ns);
    r.max_rel_residual = Some(euclid * tolerance());
    r.verdict = if euclid <= 1.0 { Verdict::Holds } else { Verdict::Fails };
    r.lines.push(LineReport {
        index: 1,
        latex: r"\sum_\mu n_\mu^2 = 1".into(),
        side_claim: false,
        holds: euclid <= 1.0,
        max_rel_residual: euclid * tolerance(),
        consistent_with_previous: None,
    });
    r.notes.push(format!(
        "Euclidean normalization: the Minkowski square |g^{{μν}} n_μ n_ν| of the printed vector differs from 1 by up to {minkowski:.2e} on these samples; a covariant unit normal divides by sqrt(|(∂τT)² − |∇T|²|) instead"
    ));
}

/// The whole report over `samples`; corrections are re-checked on `fresh`.
pub fn verify(samples: &Samples, fresh: &Samples) -> Report {
    let entries = catalogue();
    let equations: Vec<EquationReport> = entries.par_iter().map(|e| check_entry(e, samples, fresh)).collect();
    let sph_fails = |pick: &dyn Fn(&EquationReport) -> Option<Verdict>| -> Vec<&'static str> {
        equations
            .iter()
            .filter(|e| e.domain != Domain::Projector && pick(e) == Some(Verdict::Fails))
            .map(|e| e.id)
            .collect()
    };
    let field_point_fails = sph_fails(&|e| Some(e.verdict));
    // Equations without kernel gradients do not depend on the convention.
    let particle_position_fails = sph_fails(&|e| e.particle_gradient.or(Some(e.verdict)));
    let consistent = if field_point_fails.is_empty() {
        Some("field point")
    } else if particle_position_fails.is_empty() {
        Some("particle position")
    } else {
        None
    };
    Report {
        samples: samples.description.clone(),
        equations,
        conventions: ConventionSummary { field_point_fails, particle_position_fails, consistent },
    }
}

/// Defaults of `derivcheck verify`.
pub const DEFAULT_SCENES: usize = 48;
pub const DEFAULT_SEED: u64 = 1;
pub const POINTS_PER_SCENE: usize = 4;

/// Fresh samples for re-checking corrections: another seed, as many scenes.
pub fn fresh_samples(seed: u64, scenes: usize) -> Samples {
    Samples::random(seed ^ 0xF2E5_11E5, scenes.max(8), POINTS_PER_SCENE)
}
