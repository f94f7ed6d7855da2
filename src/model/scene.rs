//! The scene model (docs/conventions.md): SPH particles on known quadratic trajectories, τ0,
//! h and an EOS, with the value rules every scene keeps (`Scene::new`, and every file reader
//! through it). Reading and writing scene files is `scene_file`'s (and `columns`').

use super::DualF64;
use super::eos::{Conformal, Eos};
use super::kernel::CubicSpline2D;
use super::neighbours::{CellList, PLAIN_SUM_LIMIT};
use crate::error::{FieldError, Location, SceneError};

/// One SPH particle, described at τ0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Particle {
    pub position: [f64; 2],
    pub velocity: [f64; 2],
    pub acceleration: [f64; 2],
    /// SPH weight ν_i, constant in time (Eq. 312).
    pub nu: f64,
    pub s_over_sigma: f64,
    pub s_over_sigma_rate: f64,
}

impl Particle {
    /// Its numbers in the order of `PARTICLE_KEYS`.
    pub(crate) fn values(&self) -> [f64; 9] {
        let (p, v, a) = (self.position, self.velocity, self.acceleration);
        [p[0], p[1], v[0], v[1], a[0], a[1], self.nu, self.s_over_sigma, self.s_over_sigma_rate]
    }

    /// An ideal-fluid particle ((s/σ) = 1, no rate) with no acceleration.
    pub fn new(position: [f64; 2], velocity: [f64; 2], nu: f64) -> Self {
        Self { position, velocity, acceleration: [0.0; 2], nu, s_over_sigma: 1.0, s_over_sigma_rate: 0.0 }
    }

    /// r_i(τ) = p_i + v_i Δ + a_i Δ²/2, Δ = τ − τ0.
    pub fn position_at<D: DualF64>(&self, dt: D) -> [D; 2] {
        let half_dt2 = dt * dt * 0.5;
        [0, 1].map(|k| dt * self.velocity[k] + half_dt2 * self.acceleration[k] + self.position[k])
    }

    /// v_i(τ) = v_i + a_i Δ.
    pub fn velocity_at<D: DualF64>(&self, dt: D) -> [D; 2] {
        [0, 1].map(|k| dt * self.acceleration[k] + self.velocity[k])
    }

    /// |v_i(τ)|. At rest it is 0 with zero derivative if a_i = 0; with a_i ≠ 0 it has a kink.
    pub fn speed_at<D: DualF64>(&self, dt: D, index: usize) -> Result<D, FieldError> {
        let v = self.velocity_at(dt);
        let v2 = v[0] * v[0] + v[1] * v[1];
        if v2.re() > 0.0 {
            Ok(v2.sqrt())
        } else if self.acceleration == [0.0; 2] {
            Ok(D::zero())
        } else {
            // The caller names the time: `FieldError::at_time_offset`.
            Err(FieldError::SpeedKink { particle: index, tau: dt.re() })
        }
    }

    /// (s/σ)_i(τ) = (s/σ)_i + (s/σ)'_i Δ.
    pub fn s_over_sigma_at<D: DualF64>(&self, dt: D) -> D {
        dt * self.s_over_sigma_rate + self.s_over_sigma
    }
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub tau0: f64,
    pub h: f64,
    pub eos: Eos,
    pub particles: Vec<Particle>,
    kernel: CubicSpline2D,
    cells: Option<CellList>,
}

impl PartialEq for Scene {
    fn eq(&self, o: &Self) -> bool {
        self.tau0 == o.tau0 && self.h == o.h && self.eos == o.eos && self.particles == o.particles
    }
}

/// The ranges a scene may take. Every number's magnitude is at most 1e150, so that squares
/// and products of two (separations squared, ν·W, v·a) stay finite; the positive scales
/// (τ0, h, κ, ν, (s/σ)) are at least 1e-150, so that their reciprocals and squares do.
/// Inside these, a result that still overflows is named where it happens.
pub const MAX_MAGNITUDE: f64 = 1e150;
pub const MIN_SCALE: f64 = 1e-150;
const SCALE_RANGE: &str = "a positive scale must lie in [1e-150, 1e150]";
const MAGNITUDE_RANGE: &str = "every number's magnitude must be at most 1e150";

/// The keys of a particle, in the order its values are checked.
pub(crate) const PARTICLE_KEYS: [&str; 9] =
    ["x", "y", "vx", "vy", "ax", "ay", "nu", "s_over_sigma", "s_over_sigma_rate"];

impl Scene {
    /// A validated scene, by the same rules as a scene file (errors name "<scene>").
    pub fn new(tau0: f64, h: f64, eos: Eos, particles: Vec<Particle>) -> Result<Self, SceneError> {
        Self::validated(tau0, h, eos, particles, "<scene>")
    }

    /// The EOS and time a flow's sample reads, with no particles: a flow is continuum fields,
    /// and the evaluator refuses every SPH construct (sums, particles, the kernel) on it.
    pub(crate) fn without_particles(tau0: f64, eos: Eos) -> Self {
        Scene { tau0, h: 1.0, eos, particles: Vec::new(), kernel: CubicSpline2D::new(1.0), cells: None }
    }

    /// `validated`, for the file readers (`scene_file`, `columns`).
    pub(crate) fn validated_from(
        tau0: f64,
        h: f64,
        eos: Eos,
        particles: Vec<Particle>,
        file: &str,
    ) -> Result<Self, SceneError> {
        Self::validated(tau0, h, eos, particles, file)
    }

    /// The value rules of the scene model (docs/formats.md, "Scene files"), for files and for `new` alike.
    fn validated(tau0: f64, h: f64, eos: Eos, particles: Vec<Particle>, file: &str) -> Result<Self, SceneError> {
        let at = |particle, key: &str| Location { file: file.into(), particle, key: Some(key.into()) };
        let Eos::Conformal(Conformal { kappa }) = eos;
        // Finite first (the one place every reader checks it), then the ranges and signs.
        for (key, x) in [("tau0", tau0), ("h", h), ("eos.kappa", kappa)] {
            if !x.is_finite() {
                return Err(SceneError::NonFinite { at: at(None, key) });
            }
        }
        for (i, p) in particles.iter().enumerate() {
            if let Some((key, _)) = PARTICLE_KEYS.iter().zip(p.values()).find(|(_, x)| !x.is_finite()) {
                return Err(SceneError::NonFinite { at: at(Some(i), key) });
            }
        }
        for (key, value) in [("tau0", tau0), ("h", h), ("eos.kappa", kappa)] {
            if value <= 0.0 {
                return Err(SceneError::NotPositive { at: at(None, key), value });
            }
            if !(MIN_SCALE..=MAX_MAGNITUDE).contains(&value) {
                return Err(SceneError::OutOfRange { at: at(None, key), value, range: SCALE_RANGE });
            }
        }
        for (i, p) in particles.iter().enumerate() {
            if let Some((key, value)) = PARTICLE_KEYS.iter().zip(p.values()).find(|(_, x)| x.abs() > MAX_MAGNITUDE) {
                return Err(SceneError::OutOfRange { at: at(Some(i), key), value, range: MAGNITUDE_RANGE });
            }
            for (key, value) in [("nu", p.nu), ("s_over_sigma", p.s_over_sigma)] {
                if value > 0.0 && value < MIN_SCALE {
                    return Err(SceneError::OutOfRange { at: at(Some(i), key), value, range: SCALE_RANGE });
                }
            }
        }
        if particles.is_empty() {
            return Err(SceneError::NoParticles { file: file.to_string() });
        }
        for (i, p) in particles.iter().enumerate() {
            let speed = (p.velocity[0] * p.velocity[0] + p.velocity[1] * p.velocity[1]).sqrt();
            if speed >= 1.0 {
                return Err(SceneError::Superluminal { at: at(Some(i), "vx, vy"), speed });
            }
            for (key, value) in [("nu", p.nu), ("s_over_sigma", p.s_over_sigma)] {
                if value <= 0.0 {
                    return Err(SceneError::NotPositive { at: at(Some(i), key), value });
                }
            }
        }
        let mut scene = Scene { tau0, h, eos, particles, kernel: CubicSpline2D::new(h), cells: None };
        scene.build_cells();
        Ok(scene)
    }

    fn build_cells(&mut self) {
        self.cells = (self.particles.len() > PLAIN_SUM_LIMIT).then(|| {
            let pos: Vec<_> = self.particles.iter().map(|p| p.position).collect();
            let vel: Vec<_> = self.particles.iter().map(|p| p.velocity).collect();
            let acc: Vec<_> = self.particles.iter().map(|p| p.acceleration).collect();
            CellList::build(&pos, &vel, &acc, self.kernel.support())
        });
    }

    /// The same scene with its particles in cell order, and for each particle of `self` its
    /// index there. Within a cell the order of `self` is kept (the cell list's counting sort
    /// is stable), and the cell grid is the same, so every neighbour sum visits the same
    /// particles in the same order: results are the same to the bit, computed with
    /// neighbours next to each other in memory.
    pub fn sorted_by_cell(self) -> (Scene, Vec<u32>) {
        let order = self.cell_order();
        let mut rank = vec![0u32; order.len()];
        for (k, &i) in order.iter().enumerate() {
            rank[i] = k as u32;
        }
        if self.cells.is_none() {
            return (self, rank);
        }
        let particles = order.iter().map(|&i| self.particles[i]).collect();
        let sorted = self.with_particles(particles);
        (sorted, rank)
    }

    /// The particles in cell order (file order for a scene without a cell list).
    pub fn cell_order(&self) -> Vec<usize> {
        match &self.cells {
            Some(c) => c.order().collect(),
            None => (0..self.particles.len()).collect(),
        }
    }

    pub fn kernel(&self) -> &CubicSpline2D {
        &self.kernel
    }

    /// Calls `f(i)` for each particle that may be within `radius` of `p` at time `tau`.
    pub fn for_each_candidate(&self, tau: f64, p: [f64; 2], radius: f64, mut f: impl FnMut(usize)) {
        match &self.cells {
            Some(c) => c.for_each_candidate(tau - self.tau0, p, radius, f),
            None => (0..self.particles.len()).for_each(&mut f),
        }
    }

    /// The same scene rotated by `angle` about the origin (positions, velocities, accelerations).
    pub fn rotated(&self, angle: f64) -> Scene {
        let (sn, cs) = angle.sin_cos();
        let rot = |v: [f64; 2]| [cs * v[0] - sn * v[1], sn * v[0] + cs * v[1]];
        let particles = self
            .particles
            .iter()
            .map(|p| Particle {
                position: rot(p.position),
                velocity: rot(p.velocity),
                acceleration: rot(p.acceleration),
                ..*p
            })
            .collect();
        self.with_particles(particles)
    }

    /// The scene with particle subset `keep` (for shrinking a failing scene).
    pub fn subset(&self, keep: &[usize]) -> Scene {
        self.with_particles(keep.iter().map(|&i| self.particles[i]).collect())
    }

    /// A copy with its particles replaced (cells rebuilt); the caller keeps them valid.
    pub fn with_particles(&self, particles: Vec<Particle>) -> Scene {
        let mut s = Scene { tau0: self.tau0, h: self.h, eos: self.eos, particles, kernel: self.kernel, cells: None };
        s.build_cells();
        s
    }
}
