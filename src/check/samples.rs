//! The samples every verdict is computed from: random ideal and bulk scenes with points,
//! random timelike 4-velocities in two metrics, and, for an equation about every particle,
//! each particle of those scenes. Built once per run, in parallel.

use crate::eval::Sample;
use crate::eval::tensor::TensorCtx;
use crate::model::Scene;
use crate::model::random::{SceneOptions, random_points, random_scene, rng};
use rand::RngExt;
use rayon::prelude::*;
use std::sync::Arc;

/// One SPH sample: a scene, a point, and the context evaluated there.
#[derive(Clone, Debug)]
pub struct SphSample {
    /// Where it came from: `seed` of the run and the scene's index, or a user's file.
    pub origin: String,
    pub scene: Arc<Scene>,
    pub point: [f64; 3],
    pub sample: Sample,
}

#[derive(Clone, Debug, Default)]
pub struct Samples {
    pub ideal: Vec<SphSample>,
    pub bulk: Vec<SphSample>,
    pub projector: Vec<TensorCtx>,
    /// What the samples are, for the report.
    pub description: String,
    /// The run's seed, and how many flows a flow premise's equations are decided on.
    pub seed: u64,
    pub flow_count: usize,
    /// The flows of each flow premise, solved when an equation first asks for them (keyed by
    /// the notation's identity and the premise's name).
    flows: Arc<std::sync::Mutex<Vec<((u64, String), Arc<Result<Vec<SphSample>, String>>)>>>,
}

/// Flows drawn at random, their τ-derivatives solved from `premise`'s equations of motion.
pub fn flow_samples(seed: u64, count: usize, name: &str, nt: &crate::read::Notation) -> Result<Vec<SphSample>, String> {
    use crate::model::{Conformal, Eos};
    let premise = nt.premises.get(name).ok_or_else(|| format!("no premise `{name}`"))?;
    let eqs = nt.flow_equations.get(name).ok_or_else(|| format!("premise `{name}` has no equations of motion"))?;
    let (_, defs) = crate::read::define::notation_symbols(nt)?;
    // The constants its equations use (ζ and τ_Π in the bulk premise, none in the ideal one).
    let mut used = Vec::new();
    for eq in eqs {
        for side in [&eq.lhs, &eq.rhs] {
            side.walk(&mut |n| {
                if let crate::read::Kind::Constant { name, .. } = &n.kind {
                    used.push(name.clone());
                }
            });
        }
    }
    let constants: Vec<(String, f64, f64)> =
        nt.flow.constants.iter().filter(|(k, _)| used.contains(k)).map(|(k, [lo, hi])| (k.clone(), *lo, *hi)).collect();
    // The premise's name picks the stream, so two premises' flows differ.
    let kind = name.bytes().fold(4u64, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
    (0..count)
        .into_par_iter()
        .map(|i| {
            let s = scene_seed(seed, i, kind);
            let mut r = rng(s);
            let eos = Eos::Conformal(Conformal { kappa: r.random_range(0.5..5.0) });
            let data = crate::model::flow::random_data(
                &mut r,
                eos,
                premise.evolved(),
                &constants,
                premise.symmetry.as_deref() == Some("bjorken"),
            );
            let flow = crate::eval::flow::solve(data, eqs, &defs)?;
            let sample = Sample::flow(flow);
            Ok(SphSample {
                origin: format!("{name} flow {i} (flow seed {s})"),
                scene: sample.scene.clone(),
                point: sample.point,
                sample,
            })
        })
        .collect()
}

/// Speeds up to 0.95, up to 24 particles: large enough for overlapping kernels and
/// relativistic ṽ, small enough that a default run takes well under a second.
pub const MAX_PARTICLES: usize = 24;
pub const MAX_SPEED: f64 = 0.95;

/// A per-scene seed from the run's seed (SplitMix64 of seed, index and kind).
pub fn scene_seed(seed: u64, index: usize, kind: u64) -> u64 {
    let mut z = seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ kind.wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn sph_samples(seed: u64, scenes: usize, points: usize, bulk: bool) -> Vec<SphSample> {
    let kind = if bulk { 2 } else { 1 };
    let per_scene: Vec<Vec<SphSample>> = (0..scenes)
        .into_par_iter()
        .map(|i| {
            let s = scene_seed(seed, i, kind);
            let mut r = rng(s);
            let scene = Arc::new(random_scene(
                &mut r,
                SceneOptions { max_particles: MAX_PARTICLES, bulk, max_speed: MAX_SPEED },
            ));
            random_points(&scene, &mut r, points)
                .into_iter()
                .filter_map(|p| {
                    // Points where the fields are undefined (ṽ ≥ 1 …) are not samples.
                    let sample = Sample::new(scene.clone(), p).ok()?;
                    Some(SphSample {
                        origin: format!("{} scene {i} (scene seed {s})", if bulk { "bulk" } else { "ideal" }),
                        scene: scene.clone(),
                        point: p,
                        sample,
                    })
                })
                .collect()
        })
        .collect();
    per_scene.into_iter().flatten().collect()
}

/// 4-velocities with γ log-uniform in [1, 100], random directions; Milne τ in [0.2, 10].
fn projector_samples(seed: u64, count: usize) -> Vec<TensorCtx> {
    let mut r = rng(scene_seed(seed, 0, 3));
    let mut out = Vec::with_capacity(2 * count);
    for _ in 0..count {
        let gamma = 100f64.powf(r.random_range(0.0..1.0));
        let (z, phi) = (r.random_range(-1.0..1.0f64), r.random_range(0.0..std::f64::consts::TAU));
        let rho = (1.0 - z * z).sqrt();
        let dir = [rho * phi.cos(), rho * phi.sin(), z];
        out.push(TensorCtx::minkowski(gamma, dir));
        out.push(TensorCtx::milne(gamma, dir, r.random_range(0.2..10.0)));
    }
    out
}

impl Samples {
    /// The flows of the flow premise `name` of `nt` (solved once per run and notation).
    pub fn flows(&self, name: &str, nt: &crate::read::Notation) -> Arc<Result<Vec<SphSample>, String>> {
        let key = (nt.tensor_defs_id, name.to_string());
        let mut memo = self.flows.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, f)) = memo.iter().find(|(k, _)| *k == key) {
            return f.clone();
        }
        let f = Arc::new(flow_samples(self.seed, self.flow_count.max(1), name, nt));
        memo.push((key, f.clone()));
        f
    }

    pub fn random(seed: u64, scenes: usize, points_per_scene: usize) -> Samples {
        let (ideal, bulk) = rayon::join(
            || sph_samples(seed, scenes, points_per_scene, false),
            || sph_samples(seed, scenes, points_per_scene, true),
        );
        Samples {
            description: format!(
                "{scenes} ideal and {scenes} bulk random scenes (seed {seed}), {points_per_scene} points each: {} + {} usable points; {} 4-velocities (γ up to 100, Minkowski and Milne); {scenes} flows per flow premise, their τ-derivatives solved from its equations of motion",
                ideal.len(),
                bulk.len(),
                scenes * points_per_scene * 2,
            ),
            ideal,
            bulk,
            projector: projector_samples(seed, scenes * points_per_scene),
            seed,
            flow_count: scenes,
            flows: Arc::default(),
        }
    }

    /// One user scene at the given points; it serves both the ideal and the bulk entries
    /// (ideal ones only if the scene is ideal, see `is_ideal`).
    pub fn from_scene(
        scene: Scene,
        points: &[[f64; 3]],
        file: &str,
        seed: u64,
        projector: usize,
    ) -> (Samples, Vec<([f64; 3], String)>) {
        let scene = Arc::new(scene);
        let mut skipped = Vec::new();
        let mut samples = Vec::new();
        for &p in points {
            match Sample::new(scene.clone(), p) {
                Ok(sample) => {
                    samples.push(SphSample { origin: file.to_string(), scene: scene.clone(), point: p, sample })
                }
                Err(e) => skipped.push((p, e.to_string())),
            }
        }
        // An ideal scene's points serve every equation; a bulk scene's all but those that
        // depend on the ideal premise.
        let (ideal, samples) = if is_ideal(&scene) { (samples, Vec::new()) } else { (Vec::new(), samples) };
        (
            Samples {
                description: format!(
                    "scene {file} at {} point(s); {} 4-velocities for the tensor identities (seed {seed})",
                    samples.len() + ideal.len(),
                    2 * projector
                ),
                ideal,
                bulk: samples,
                projector: projector_samples(seed, projector),
                seed,
                flow_count: projector,
                flows: Arc::default(),
            },
            skipped,
        )
    }
}

/// The ideal case of Section VII A: (s/σ)_i = 1 and no rates.
pub fn is_ideal(scene: &Scene) -> bool {
    scene.particles.iter().all(|p| p.s_over_sigma == 1.0 && p.s_over_sigma_rate == 0.0)
}

/// How many sampled times of each scene an equation about every particle is checked at.
pub const PARTICLE_TIMES: usize = 2;
/// For a second particle index, the particles paired with each a: a itself, its nearest
/// neighbours (within the kernel's support), and one outside it.
pub const PAIRED_NEIGHBOURS: usize = 3;

/// The samples of an equation about every particle (its particle indices `letters`, the
/// first the one whose position is the point): for each scene of `base`, at the times of its
/// first `PARTICLE_TIMES` points, each particle a at r_a(τ), with the other indices bound to
/// a, its nearest neighbours and one particle beyond the support.
pub fn per_particle(base: &[&SphSample], letters: &[char]) -> Vec<SphSample> {
    use crate::read::expr::particle_var;
    let mut scenes: Vec<(&Arc<Scene>, Vec<f64>, &str)> = Vec::new();
    for s in base {
        match scenes.iter_mut().find(|(sc, _, _)| Arc::ptr_eq(sc, &s.scene)) {
            Some((_, taus, _)) => {
                if taus.len() < PARTICLE_TIMES && !taus.contains(&s.point[0]) {
                    taus.push(s.point[0]);
                }
            }
            None => scenes.push((&s.scene, vec![s.point[0]], &s.origin)),
        }
    }
    let jobs: Vec<(&Arc<Scene>, f64, &str, usize)> = scenes
        .iter()
        .flat_map(|(sc, taus, origin)| {
            taus.iter().flat_map(move |&t| (0..sc.particles.len()).map(move |a| (*sc, t, *origin, a)))
        })
        .collect();
    jobs.par_iter()
        .flat_map_iter(|&(scene, tau, origin, a)| {
            let first = vec![(particle_var(letters[0]), a)];
            let Ok(sample) = Sample::at_particle_of(scene.clone(), tau, first.clone()) else {
                return Vec::new();
            };
            let partners: Vec<Vec<(usize, usize)>> = match letters.get(1) {
                None => vec![first],
                Some(&b) => paired(scene, tau, a)
                    .into_iter()
                    .map(|j| vec![(particle_var(letters[0]), a), (particle_var(b), j)])
                    .collect(),
            };
            partners
                .into_iter()
                .map(|assignment| {
                    let names: Vec<String> =
                        letters.iter().zip(&assignment).map(|(l, (_, i))| format!("{l} = {i}")).collect();
                    SphSample {
                        origin: format!("{origin}, particle {}", names.join(", ")),
                        scene: scene.clone(),
                        point: sample.point,
                        sample: sample.with_assignment(assignment),
                    }
                })
                .collect()
        })
        .collect()
}

/// The particles paired with a: a, its `PAIRED_NEIGHBOURS` nearest within the support, and
/// the nearest beyond it.
fn paired(scene: &Scene, tau: f64, a: usize) -> Vec<usize> {
    let dt = tau - scene.tau0;
    let ra = scene.particles[a].position_at(dt);
    let mut by_distance: Vec<(f64, usize)> = (0..scene.particles.len())
        .filter(|&j| j != a)
        .map(|j| {
            let r = scene.particles[j].position_at(dt);
            ((r[0] - ra[0]).powi(2) + (r[1] - ra[1]).powi(2), j)
        })
        .collect();
    by_distance.sort_by(|x, y| x.0.total_cmp(&y.0));
    let support2 = scene.kernel().support().powi(2);
    let mut out = vec![a];
    out.extend(by_distance.iter().filter(|(d, _)| *d < support2).take(PAIRED_NEIGHBOURS).map(|(_, j)| *j));
    out.extend(by_distance.iter().find(|(d, _)| *d >= support2).map(|(_, j)| *j));
    out
}
