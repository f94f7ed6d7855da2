//! Eqs. 307–308 decided from the properties of a normal: orthogonality to the isotherm's
//! tangents (covariant or contravariant reading) and rotation with the scene.

use super::lines::tolerance;
use super::samples::SphSample;
use crate::catalogue::normal_vector::normal_with_signs;
use crate::diff::dual;

/// The fixed angle the rotation test turns every scene by (radians; no symmetry of the
/// square lattice or of the axes hides a wrong sign at this angle).
pub const ROTATION_ANGLE: f64 = 2.0;

/// What a sample contributes: ∂_μT at the point and at the rotated point, and the relative
/// rounding of those gradients.
#[derive(Clone, Debug)]
pub struct NormalSample {
    /// Index into the samples it was prepared from.
    pub sample: usize,
    pub grad: [f64; 3],
    pub rotated_grad: [f64; 3],
    pub tol: f64,
}

pub fn prepare(samples: &[SphSample]) -> Vec<NormalSample> {
    samples
        .iter()
        .enumerate()
        .filter_map(|(index, s)| {
            let grad = s.ctx.reference.grads[0];
            let (sn, cs) = ROTATION_ANGLE.sin_cos();
            let p = s.point;
            let rp = [p[0], cs * p[1] - sn * p[2], sn * p[1] + cs * p[2]];
            let rotated = dual::gradients(&s.scene.rotated(ROTATION_ANGLE), rp).ok()?;
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if norm == 0.0 {
                return None;
            }
            let rounding: f64 = s.ctx.rounding[0].iter().sum();
            Some(NormalSample {
                sample: index,
                grad,
                rotated_grad: rotated.grads[0],
                tol: tolerance() * (1.0 + rounding / norm),
            })
        })
        .collect()
}

/// The sample where the properties fail worst for `signs` (its covariant or rotation
/// residual, in tolerances), if any fails.
pub fn worst(samples: &[NormalSample], signs: [f64; 3]) -> Option<(&NormalSample, f64)> {
    samples
        .iter()
        .map(|s| {
            let (c, _, r) = residuals(std::slice::from_ref(s), signs);
            (s, c.max(r))
        })
        .filter(|(_, r)| *r > 1.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Largest residuals, relative to the tolerance of each sample, of the three properties
/// for component signs `signs`: (covariant orthogonality, contravariant, rotation).
pub fn residuals(samples: &[NormalSample], signs: [f64; 3]) -> (f64, f64, f64) {
    let r = raw_residuals(samples, signs, true);
    (r.0, r.1, r.2)
}

/// As `residuals`; `in_tolerances` false gives the plain largest |n·t| and |Δn| (n and t
/// are unit vectors, so these are relative residuals).
pub fn raw_residuals(samples: &[NormalSample], signs: [f64; 3], in_tolerances: bool) -> (f64, f64, f64) {
    let (mut cov, mut contra, mut rot) = (0.0f64, 0.0f64, 0.0f64);
    let (sn, cs) = ROTATION_ANGLE.sin_cos();
    for s in samples {
        let unit = if in_tolerances { s.tol } else { 1.0 };
        let (Ok(n), Ok(nr)) = (normal_with_signs(s.grad, signs), normal_with_signs(s.rotated_grad, signs)) else {
            continue;
        };
        for t in tangents(s.grad) {
            cov = cov.max((n[0] * t[0] + n[1] * t[1] + n[2] * t[2]).abs() / unit);
            contra = contra.max((n[0] * t[0] - n[1] * t[1] - n[2] * t[2]).abs() / unit);
        }
        let expected = [n[0], cs * n[1] - sn * n[2], sn * n[1] + cs * n[2]];
        let d = (0..3).map(|k| (nr[k] - expected[k]).abs()).fold(0.0, f64::max);
        rot = rot.max(d / (2.0 * unit));
    }
    (cov, contra, rot)
}

/// An orthonormal basis of the isotherm's tangent space {t : t^μ ∂_μT = 0} (Euclidean
/// Gram–Schmidt from the coordinate axes least aligned with ∂T).
pub fn tangents(grad: [f64; 3]) -> [[f64; 3]; 2] {
    let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
    let n = grad.map(|g| g / norm);
    let mut axes = [0, 1, 2];
    axes.sort_by(|a, b| n[*a].abs().total_cmp(&n[*b].abs()));
    let mut out = [[0.0; 3]; 2];
    let mut basis = vec![n];
    for (slot, &axis) in axes[..2].iter().enumerate() {
        let mut t = [0.0; 3];
        t[axis] = 1.0;
        for b in &basis {
            let d = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            for k in 0..3 {
                t[k] -= d * b[k];
            }
        }
        let l = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        let t = t.map(|x| x / l);
        out[slot] = t;
        basis.push(t);
    }
    out
}

/// Eq. 308: max |Σ n_μ² − 1| relative to the tolerance, and max ||g^{μν}n_μn_ν| − 1|.
pub fn normalization(samples: &[NormalSample]) -> (f64, f64) {
    let (mut euclid, mut minkowski) = (0.0f64, 0.0f64);
    for s in samples {
        let Ok(n) = normal_with_signs(s.grad, crate::catalogue::normal_vector::PRINTED_SIGNS) else {
            continue;
        };
        let e2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
        euclid = euclid.max((e2 - 1.0).abs() / tolerance());
        minkowski = minkowski.max(((n[0] * n[0] - n[1] * n[1] - n[2] * n[2]).abs() - 1.0).abs());
    }
    (euclid, minkowski)
}
