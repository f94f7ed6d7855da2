//! Auditing a freeze-out surface from its geometry alone. The covariant normal n_μ of a
//! hypersurface satisfies n_μ t^μ = 0 for every tangent t — a contraction with no metric in
//! it — so n_μ, as a vector of coordinate components, must be the ordinary normal of the
//! cloud of surface points in (τ, x, y). Each element's tangent plane is fitted to its k
//! nearest elements (principal components), and the angle between that plane's normal and
//! the code's normal is measured under four readings: as written, n_x flipped, n_y flipped,
//! and the spatial part flipped (a contravariant n^μ = g^{μν}n_ν stored as covariant, which
//! up to an overall sign is the same line as n_τ flipped).
//!
//! Formats (detected, or forced): CCAKE `freeze_out.dat` in its 24-column layout without a
//! header and its 40-column layout after a `#` line (columns confirmed from CCAKE's
//! `print_freeze_out`: n_τ n_x n_y at 0–2, γ at 3, u^x u^y at 4–5, τ at 13, x y at 14–15);
//! v-USPhydro's freeze-out files (its `FOprint`, `vFOprint`, `svFOprint`: the same first six
//! columns, τ at 7, 8 or 13); and derivcheck's own columns, a `# columns:` line naming at
//! least tau x y n_tau n_x n_y (optionally ux uy, the spatial 4-velocity, and gamma).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use std::collections::HashMap;

/// How many nearest elements the tangent plane is fitted to.
pub const NEIGHBOURS: usize = 12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    pub tau: f64,
    pub x: f64,
    pub y: f64,
    /// (n_τ, n_x, n_y) as written.
    pub n: [f64; 3],
    /// (γ, u^x, u^y) where the file gives the flow.
    pub u: Option<[f64; 3]>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Ccake24,
    Ccake40,
    /// v-USPhydro's `freezeout_ev*.dat` (ideal), `bvfreezeout_ev*.dat` (bulk) and
    /// `sbvfreezeout_ev*.dat` (shear and bulk), 2+1D.
    VusphydroIdeal,
    VusphydroBulk,
    VusphydroShearBulk,
    Columns,
}

const ALL_FORMATS: [Format; 6] = [
    Format::Ccake24,
    Format::Ccake40,
    Format::VusphydroIdeal,
    Format::VusphydroBulk,
    Format::VusphydroShearBulk,
    Format::Columns,
];

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Ccake24 => "ccake-24",
            Format::Ccake40 => "ccake-40",
            Format::VusphydroIdeal => "vusphydro-ideal",
            Format::VusphydroBulk => "vusphydro-bulk",
            Format::VusphydroShearBulk => "vusphydro-shear-bulk",
            Format::Columns => "columns",
        }
    }
    pub fn from_name(s: &str) -> Option<Format> {
        ALL_FORMATS.into_iter().find(|f| f.name() == s)
    }
    pub fn names() -> String {
        ALL_FORMATS.map(|f| f.name()).join(", ")
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SurfaceError {
    #[error("{file}: cannot read surface file: {message}")]
    Unreadable { file: String, message: String },
    #[error("{file}: line {line}, column {column}: {message}")]
    Malformed { file: String, line: usize, column: usize, message: String },
    #[error("{file}: {message}")]
    Layout { file: String, message: String },
}

fn number(file: &str, line: usize, column: usize, tok: &str) -> Result<f64, SurfaceError> {
    let x: f64 = tok.parse().map_err(|_| SurfaceError::Malformed {
        file: file.into(),
        line,
        column,
        message: format!("`{tok}` is not a number"),
    })?;
    if !x.is_finite() {
        return Err(SurfaceError::Malformed {
            file: file.into(),
            line,
            column,
            message: "the value is not finite".into(),
        });
    }
    Ok(x)
}

/// The whitespace-separated tokens of a line with their 1-based columns.
fn tokens(line: &str) -> Vec<(usize, &str)> {
    let b = line.as_bytes();
    let (mut out, mut at) = (Vec::new(), 0);
    while at < b.len() {
        while at < b.len() && b[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while at < b.len() && !b[at].is_ascii_whitespace() {
            at += 1;
        }
        if at > start {
            out.push((start + 1, &line[start..at]));
        }
    }
    out
}

pub fn read(text: &str, file: &str, forced: Option<Format>) -> Result<(Format, Vec<Element>), SurfaceError> {
    let layout = |m: String| SurfaceError::Layout { file: file.into(), message: m };
    let columns_line = text.lines().position(|l| l.trim_start().starts_with("# columns:"));
    let first_data = text.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#'));
    let has_hash = text.lines().map(str::trim).find(|l| !l.is_empty()).is_some_and(|l| l.starts_with('#'));
    let format = match forced {
        Some(f) => f,
        None if columns_line.is_some() => Format::Columns,
        None => match first_data.map(|l| tokens(l).len()) {
            Some(24) => Format::Ccake24,
            Some(40) if has_hash => Format::Ccake40,
            Some(12) => Format::VusphydroIdeal,
            Some(13) => Format::VusphydroBulk,
            Some(18) => Format::VusphydroShearBulk,
            Some(25) => {
                return Err(layout("25 columns: CCAKE's legacy layout with three spatial normal components, whose columns could not be confirmed from its writer; give the surface in derivcheck's columns format".into()));
            }
            Some(n) => {
                return Err(layout(format!(
                    "{n} columns: not a known layout (CCAKE 24, CCAKE 40 after a `#` line, or a `# columns:` header)"
                )));
            }
            None => return Err(layout("no surface elements".into())),
        },
    };
    // Column positions: τ, x, y, n_τ, n_x, n_y, and optionally γ, u^x, u^y.
    let (width, pos, flow): (Option<usize>, [usize; 6], Option<[usize; 3]>) = match format {
        Format::Ccake24 => (Some(24), [13, 14, 15, 0, 1, 2], Some([3, 4, 5])),
        Format::Ccake40 => (Some(40), [13, 14, 15, 0, 1, 2], Some([3, 4, 5])),
        // v-USPhydro's FOprint, vFOprint, svFOprint: divTtemp divT_x divT_y gsub u^x u^y
        // swsub [bulksub [π00 π11 π22 π33 π12]] τ x y sFO Tfluc.
        Format::VusphydroIdeal => (Some(12), [7, 8, 9, 0, 1, 2], Some([3, 4, 5])),
        Format::VusphydroBulk => (Some(13), [8, 9, 10, 0, 1, 2], Some([3, 4, 5])),
        Format::VusphydroShearBulk => (Some(18), [13, 14, 15, 0, 1, 2], Some([3, 4, 5])),
        Format::Columns => {
            let k = columns_line.ok_or_else(|| layout("no `# columns:` line".into()))?;
            let names: Vec<&str> = text
                .lines()
                .nth(k)
                .unwrap_or("")
                .trim_start()
                .trim_start_matches("# columns:")
                .split_whitespace()
                .collect();
            let at = |n: &str| names.iter().position(|c| *c == n);
            let mut p = [0; 6];
            for (slot, n) in ["tau", "x", "y", "n_tau", "n_x", "n_y"].iter().enumerate() {
                p[slot] = at(n).ok_or_else(|| SurfaceError::Malformed {
                    file: file.into(),
                    line: k + 1,
                    column: 1,
                    message: format!("the `# columns:` line names no `{n}`"),
                })?;
            }
            if let Some(unknown) =
                names.iter().find(|n| !["tau", "x", "y", "n_tau", "n_x", "n_y", "ux", "uy", "gamma", "-"].contains(n))
            {
                return Err(SurfaceError::Malformed {
                    file: file.into(),
                    line: k + 1,
                    column: 1,
                    message: format!(
                        "unknown column `{unknown}` (known: tau x y n_tau n_x n_y ux uy gamma, or - to skip)"
                    ),
                });
            }
            let flow = match (at("ux"), at("uy")) {
                (Some(ux), Some(uy)) => at("gamma").map(|g| [g, ux, uy]).or(Some([usize::MAX, ux, uy])),
                _ => None,
            };
            (Some(names.len()), p, flow)
        }
    };
    let mut out = Vec::new();
    let mut header_seen = false;
    for (k, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with('#') {
            if format == Format::Ccake40 && header_seen && !out.is_empty() {
                return Err(SurfaceError::Malformed {
                    file: file.into(),
                    line: k + 1,
                    column: 1,
                    message: "a `#` line among the elements".into(),
                });
            }
            header_seen = true;
            continue;
        }
        let toks = tokens(line);
        if let Some(w) = width {
            if toks.len() != w {
                let column = toks.get(w).map_or(line.len() + 1, |t| t.0);
                return Err(SurfaceError::Malformed {
                    file: file.into(),
                    line: k + 1,
                    column,
                    message: format!("{} columns where the layout has {w}", toks.len()),
                });
            }
        }
        let val = |i: usize| number(file, k + 1, toks[i].0, toks[i].1);
        let mut v = [0.0; 6];
        for s in 0..6 {
            v[s] = val(pos[s])?;
        }
        // The other numeric columns must read too (nothing is skipped silently); CCAKE 40's
        // last is the EOS type, an integer.
        for (i, (col, tok)) in toks.iter().enumerate() {
            if !pos.contains(&i) {
                number(file, k + 1, *col, tok)?;
            }
        }
        let u = match flow {
            Some([g, ux, uy]) => {
                let (ux, uy) = (val(ux)?, val(uy)?);
                let gamma = if g == usize::MAX { (1.0 + ux * ux + uy * uy).sqrt() } else { val(g)? };
                Some([gamma, ux, uy])
            }
            None => None,
        };
        out.push(Element { tau: v[0], x: v[1], y: v[2], n: [v[3], v[4], v[5]], u });
    }
    if out.len() <= NEIGHBOURS {
        return Err(layout(format!("{} elements: a tangent plane needs more than {NEIGHBOURS}", out.len())));
    }
    Ok((format, out))
}

/// A reading of the written normal: a sign per component.
pub const READINGS: [(&str, [f64; 3]); 4] = [
    ("as written", [1.0, 1.0, 1.0]),
    ("n_x flipped", [1.0, -1.0, 1.0]),
    ("n_y flipped", [1.0, 1.0, -1.0]),
    ("contravariant", [1.0, -1.0, -1.0]),
];

#[derive(Clone, Debug, PartialEq)]
pub struct ReadingStat {
    pub name: &'static str,
    pub median_deg: f64,
    pub p90_deg: f64,
    pub max_deg: f64,
}

#[derive(Clone, Debug)]
pub struct Audit {
    pub elements: usize,
    /// τ is scaled by this so that τ and x, y weigh alike.
    pub tau_scale: f64,
    pub readings: Vec<ReadingStat>,
    pub best: &'static str,
    pub consistent: bool,
    /// The fit's own scatter: the median tilt its residuals allow (degrees).
    pub scatter_deg: f64,
    /// Elements whose as-written angle is far outside the distribution: (index, degrees).
    pub flagged: Vec<(usize, f64)>,
    /// Elements whose neighbourhood is not two-dimensional (a line or a point).
    pub degenerate: Vec<usize>,
    pub minkowski_unit: usize,
    pub timelike: usize,
    pub spacelike: usize,
    pub with_flow: usize,
    pub negative_flux: usize,
    /// Elements whose normal points against most of its neighbours'.
    pub sign_flips: usize,
    /// Per reading (in `READINGS` order), the angle of every fitted element (degrees).
    pub angles: Vec<Vec<f64>>,
    /// Per element, the angle as written (None where its neighbourhood is degenerate).
    pub element_angle: Vec<Option<f64>>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The grid's origin and cell size for `nearest`: cells of ~2 elements, taking a surface's
/// area as about the sum of its bounding box's face areas / 2. Only the cost depends on it:
/// `nearest` finds the same neighbours with any cell size (the grid prunes, it does not
/// decide).
fn grid_cell(pts: &[[f64; 3]]) -> ([f64; 3], f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in pts {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let ext = [0, 1, 2].map(|c| (hi[c] - lo[c]).max(1e-300));
    let area = (ext[0] * ext[1] + ext[0] * ext[2] + ext[1] * ext[2]) / 2.0;
    (lo, (2.0 * area / pts.len() as f64).sqrt().max(1e-300))
}

/// Squared distance, then index: a total order, so that ties between equidistant elements
/// are broken the same way whatever order the grid visits them in.
fn by_distance(a: &(f64, usize), b: &(f64, usize)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

/// Whether searching ring `ring` would visit more cells than there are elements: comparing
/// with every element is then cheaper (an element far from every other, as in a surface of
/// separate clusters). Like the cell size, this only decides the cost.
fn past_ring_cap(ring: i64, n: usize) -> bool {
    (2 * ring + 1).pow(3) > n as i64
}

/// The k nearest elements of each (nearest first, ties by index), by a uniform grid. Exact:
/// the grid's rings grow until the k-th nearest lies within the distance they are known to
/// cover, or, past a cap, the element is compared with every other.
pub fn nearest(pts: &[[f64; 3]], k: usize) -> Vec<Vec<usize>> {
    let n = pts.len();
    let (lo, cell) = grid_cell(pts);
    let key = |p: &[f64; 3]| grid_key(p, &lo, cell);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, p) in pts.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let distance2 = |i: usize, j: usize| -> f64 { (0..3).map(|q| (pts[j][q] - pts[i][q]).powi(2)).sum() };
    use rayon::prelude::*;
    (0..n)
        .into_par_iter()
        .map(|i| {
            let c = key(&pts[i]);
            let mut found: Vec<(f64, usize)> = Vec::new();
            let mut ring = 0i64;
            loop {
                if past_ring_cap(ring, n) {
                    found = (0..n).filter(|&j| j != i).map(|j| (distance2(i, j), j)).collect();
                    found.sort_by(by_distance);
                    break;
                }
                for dx in -ring..=ring {
                    for dy in -ring..=ring {
                        for dz in -ring..=ring {
                            if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                                continue;
                            }
                            if let Some(v) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                                found.extend(v.iter().filter(|&&j| j != i).map(|&j| (distance2(i, j), j)));
                            }
                        }
                    }
                }
                found.sort_by(by_distance);
                // Every element within `ring` cells' distance is found: the k-th is final
                // once it lies within that distance. (Fewer than k others in reach: the cap's
                // fallback ends the search.)
                let reach = ring as f64 * cell;
                if found.len() >= k && found[k - 1].0.sqrt() <= reach {
                    break;
                }
                ring += 1;
            }
            found.truncate(k);
            found.into_iter().map(|(_, j)| j).collect()
        })
        .collect()
}

pub fn audit(elements: &[Element]) -> Audit {
    let n = elements.len();
    // Scale τ so that it spreads like x and y: a = (σ_x + σ_y) / (2 σ_τ), each σ taken as the
    // root of the sum of squared deviations (the common 1/√n cancels in the ratio).
    let spread = |f: &dyn Fn(&Element) -> f64| {
        let m = elements.iter().map(f).sum::<f64>() / n as f64;
        elements.iter().map(|e| (f(e) - m).powi(2)).sum::<f64>().sqrt()
    };
    let (st, sx, sy) = (spread(&|e| e.tau), spread(&|e| e.x), spread(&|e| e.y));
    let tau_scale = if st > 0.0 && sx + sy > 0.0 { (sx + sy) / (2.0 * st) } else { 1.0 };
    let pts: Vec<[f64; 3]> = elements.iter().map(|e| [e.tau * tau_scale, e.x, e.y]).collect();
    let nb = nearest(&pts, NEIGHBOURS);
    // A written normal in the scaled coordinates: n_μ t^μ is invariant, so n'_τ = n_τ / a.
    let scaled = |n: [f64; 3]| Vector3::new(n[0] / tau_scale, n[1], n[2]);
    // The plane of each neighbourhood (with the element itself).
    let mut planes: Vec<Option<(Vector3<f64>, f64)>> = Vec::with_capacity(n);
    let mut degenerate = Vec::new();
    for i in 0..n {
        let idx: Vec<usize> = std::iter::once(i).chain(nb[i].iter().copied()).collect();
        let m = idx.iter().fold(Vector3::zeros(), |a, &j| a + Vector3::from(pts[j])) / idx.len() as f64;
        let mut cov = Matrix3::zeros();
        for &j in &idx {
            let d = Vector3::from(pts[j]) - m;
            cov += d * d.transpose();
        }
        let eig = SymmetricEigen::new(cov);
        let mut order = [0, 1, 2];
        order.sort_by(|a, b| eig.eigenvalues[*a].total_cmp(&eig.eigenvalues[*b]));
        let (l0, l1, l2) = (eig.eigenvalues[order[0]].max(0.0), eig.eigenvalues[order[1]], eig.eigenvalues[order[2]]);
        // Two-dimensional: the middle spread is not negligible beside the largest (l1 ≤ l2,
        // so this also refuses l2 ≤ 0, all points on one spot).
        if !(l1 > 1e-6 * l2) {
            degenerate.push(i);
            planes.push(None);
            continue;
        }
        let normal = eig.eigenvectors.column(order[0]).into_owned();
        planes.push(Some((normal, (l0 / l1).sqrt().atan().to_degrees())));
    }
    let angle = |i: usize, signs: [f64; 3]| -> Option<f64> {
        let (p, _) = planes[i]?;
        let e = &elements[i];
        let m = scaled([0, 1, 2].map(|c| signs[c] * e.n[c]));
        let norm = m.norm();
        (norm > 0.0).then(|| (m.dot(&p).abs() / norm).min(1.0).acos().to_degrees())
    };
    let mut readings = Vec::new();
    let mut as_written: Vec<(usize, f64)> = Vec::new();
    let mut angles = Vec::new();
    for (name, signs) in READINGS {
        let mut a: Vec<f64> = (0..n).filter_map(|i| angle(i, signs)).collect();
        angles.push(a.clone());
        if name == "as written" {
            as_written = (0..n).filter_map(|i| angle(i, signs).map(|x| (i, x))).collect();
        }
        a.sort_by(f64::total_cmp);
        readings.push(ReadingStat {
            name,
            median_deg: quantile(&a, 0.5),
            p90_deg: quantile(&a, 0.9),
            max_deg: *a.last().unwrap_or(&0.0),
        });
    }
    let best = readings.iter().min_by(|a, b| a.median_deg.total_cmp(&b.median_deg)).expect("four readings").name;
    let mut tilts: Vec<f64> = planes.iter().flatten().map(|p| p.1).collect();
    tilts.sort_by(f64::total_cmp);
    let scatter_deg = quantile(&tilts, 0.5);
    // Far outside: beyond the median by six times the fit's own scatter (a robust centre and
    // a spread that a minority of wrong elements does not inflate), and at least 5°.
    let threshold = (readings[0].median_deg + 6.0 * scatter_deg).max(5.0);
    let flagged: Vec<(usize, f64)> = as_written.iter().copied().filter(|(_, a)| *a > threshold).collect();
    let consistent = best == "as written"
        && readings[0].median_deg <= 3.0 * scatter_deg.max(1e-3)
        && (flagged.len() as f64) <= 0.01 * n as f64;
    let mut minkowski_unit = 0;
    let (mut timelike, mut spacelike, mut with_flow, mut negative_flux) = (0, 0, 0, 0);
    for e in elements {
        let m2 = e.n[0] * e.n[0] - e.n[1] * e.n[1] - e.n[2] * e.n[2];
        if (m2.abs() - 1.0).abs() <= 1e-6 {
            minkowski_unit += 1;
        }
        if m2 > 0.0 {
            timelike += 1
        } else if m2 < 0.0 {
            spacelike += 1
        }
        if let Some([g, ux, uy]) = e.u {
            with_flow += 1;
            if e.n[0] * g + e.n[1] * ux + e.n[2] * uy < 0.0 {
                negative_flux += 1;
            }
        }
    }
    let sign_flips = (0..n)
        .filter(|&i| {
            let own = scaled(elements[i].n);
            let against = nb[i].iter().filter(|&&j| own.dot(&scaled(elements[j].n)) < 0.0).count();
            2 * against > nb[i].len()
        })
        .count();
    let element_angle = (0..n).map(|i| angle(i, READINGS[0].1)).collect();
    Audit {
        angles,
        element_angle,
        elements: n,
        tau_scale,
        readings,
        best,
        consistent,
        scatter_deg,
        flagged,
        degenerate,
        minkowski_unit,
        timelike,
        spacelike,
        with_flow,
        negative_flux,
        sign_flips,
    }
}

/// Elements on the exact isotherm T = `t_fo` of Gubser flow, at `count` scattered points
/// over r ≤ `radius` (τ found by bisection in [1, 8]), with the exact covariant unit normal
/// n_μ = −∂_μT / sqrt(|(∂τT)² − |∇T|²|) (pointing away from the hot region, normalized as
/// CCAKE does) and the flow (γ, u^x, u^y).
pub fn gubser_isotherm(
    g: &crate::model::gubser::Gubser,
    t_fo: f64,
    radius: f64,
    count: usize,
    seed: u64,
) -> Vec<Element> {
    use rand::RngExt;
    let mut r = crate::check::sampling::rng(seed);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let (rho, phi) = (radius * r.random_range(0.0..1.0f64).sqrt(), r.random_range(0.0..std::f64::consts::TAU));
        let (x, y) = (rho * phi.cos(), rho * phi.sin());
        let f = |tau: f64| g.temperature(tau, x, y) - t_fo;
        let (mut a, mut b) = (1.0, 8.0);
        if !(f(a) > 0.0 && f(b) < 0.0) {
            continue;
        }
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if f(m) > 0.0 { a = m } else { b = m }
        }
        let tau = 0.5 * (a + b);
        let (_, grad) = g.temperature_gradient([tau, x, y]);
        let norm = (grad[0] * grad[0] - grad[1] * grad[1] - grad[2] * grad[2]).abs().sqrt();
        let v = g.velocity(tau, x, y);
        let gamma = 1.0 / (1.0 - v[0] * v[0] - v[1] * v[1]).sqrt();
        out.push(Element { tau, x, y, n: grad.map(|c| -c / norm), u: Some([gamma, gamma * v[0], gamma * v[1]]) });
    }
    out
}

/// derivcheck's own columns format.
pub fn write_columns(elements: &[Element]) -> String {
    let mut s = String::from(
        "# a freeze-out surface: tau x y, the covariant normal, the flow\n# columns: tau x y n_tau n_x n_y gamma ux uy\n",
    );
    for e in elements {
        let [g, ux, uy] = e.u.unwrap_or([1.0, 0.0, 0.0]);
        s.push_str(&format!(
            "{:?} {:?} {:?} {:?} {:?} {:?} {g:?} {ux:?} {uy:?}\n",
            e.tau, e.x, e.y, e.n[0], e.n[1], e.n[2]
        ));
    }
    s
}

/// CCAKE's 24-column layout (the columns this audit does not use are filled with zeros
/// and plausible constants).
pub fn write_ccake24(elements: &[Element]) -> String {
    let mut s = String::new();
    for e in elements {
        let [g, ux, uy] = e.u.unwrap_or([1.0, 0.0, 0.0]);
        s.push_str(&format!(
            "{:?} {:?} {:?} {g:?} {ux:?} {uy:?} 1 0 0 0 0 0 0 {:?} {:?} {:?} 1 1 0.15 0 0 0 1 0.333\n",
            e.n[0], e.n[1], e.n[2], e.tau, e.x, e.y
        ));
    }
    s
}

/// v-USPhydro's layouts (ideal 12, bulk 13, shear and bulk 18 columns).
pub fn write_vusphydro(elements: &[Element], format: Format) -> String {
    let extra = match format {
        Format::VusphydroIdeal => "",
        Format::VusphydroBulk => " 0",
        _ => " 0 0 0 0 0 0",
    };
    let mut s = String::new();
    for e in elements {
        let [g, ux, uy] = e.u.unwrap_or([1.0, 0.0, 0.0]);
        s.push_str(&format!(
            "{:?} {:?} {:?}  {g:?} {ux:?} {uy:?}  1{extra} {:?} {:?} {:?}  1 0.15\n",
            e.n[0], e.n[1], e.n[2], e.tau, e.x, e.y
        ));
    }
    s
}

/// The grid cell of `p`: counted from the lowest corner, so that the keys stay small. Any
/// origin gives the same k nearest (a ring's reach is measured from the element itself, not
/// from its cell's corner), so, like the cell size, the origin decides only the cost.
fn grid_key(p: &[f64; 3], lo: &[f64; 3], cell: f64) -> [i64; 3] {
    [0, 1, 2].map(|c| ((p[c] - lo[c]) / cell).floor() as i64)
}
