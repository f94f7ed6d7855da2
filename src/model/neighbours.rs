//! Which particles can be within a radius of a point at time τ. Small scenes are summed
//! plainly; large ones use a cell list built from the positions at τ0, searched with a margin
//! that bounds how far any particle can have moved since (|v|·|Δτ| + |a|·Δτ²/2).

/// Below this many particles a plain loop is cheaper than the cell bookkeeping.
pub const PLAIN_SUM_LIMIT: usize = 64;

#[derive(Clone, Debug)]
pub struct CellList {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    /// `starts[c]..starts[c + 1]` indexes `members` for cell c (counting sort).
    starts: Vec<u32>,
    members: Vec<u32>,
    /// Positions at τ0 in member order, so the search can reject by distance itself.
    member_positions: Vec<[f64; 2]>,
    max_speed: f64,
    max_accel: f64,
}

impl CellList {
    /// `positions` at τ0, `cell` the preferred cell size (the kernel support).
    pub fn build(positions: &[[f64; 2]], velocities: &[[f64; 2]], accels: &[[f64; 2]], cell: f64) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in positions {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        // Cap the grid at ~4 cells a particle, so a sparse, wide scene stays cheap.
        let n = positions.len();
        let mut cell = cell;
        let cells_for = |c: f64| ((hi[0] - lo[0]) / c + 1.0).floor() * ((hi[1] - lo[1]) / c + 1.0).floor();
        while cells_for(cell) > (4 * n + 16) as f64 {
            cell *= 2.0;
        }
        let nx = ((hi[0] - lo[0]) / cell).floor() as usize + 1;
        let ny = ((hi[1] - lo[1]) / cell).floor() as usize + 1;
        let index = |p: &[f64; 2]| {
            let ix = (((p[0] - lo[0]) / cell).floor() as usize).min(nx - 1);
            let iy = (((p[1] - lo[1]) / cell).floor() as usize).min(ny - 1);
            iy * nx + ix
        };
        let mut counts = vec![0u32; nx * ny + 1];
        for p in positions {
            counts[index(p) + 1] += 1;
        }
        for c in 1..counts.len() {
            counts[c] += counts[c - 1];
        }
        let mut fill = counts.clone();
        let mut members = vec![0u32; n];
        for (i, p) in positions.iter().enumerate() {
            let c = index(p);
            members[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        let norm = |v: &[f64; 2]| (v[0] * v[0] + v[1] * v[1]).sqrt();
        let member_positions = members.iter().map(|&m| positions[m as usize]).collect();
        Self {
            origin: lo,
            cell,
            nx,
            ny,
            starts: counts,
            members,
            member_positions,
            max_speed: velocities.iter().map(norm).fold(0.0, f64::max),
            max_accel: accels.iter().map(norm).fold(0.0, f64::max),
        }
    }

    /// The number of cells (at most ~4 a particle, whatever the scene's extent).
    pub fn cell_count(&self) -> usize {
        self.nx * self.ny
    }

    /// Particle indices grouped by cell, cells row by row: an order in which consecutive
    /// particles are neighbours, so their neighbourhoods share the cache.
    pub fn order(&self) -> impl Iterator<Item = usize> + '_ {
        self.members.iter().map(|&m| m as usize)
    }

    /// Calls `f(i)` for every particle that may lie within `radius` of `p` at τ0 + `dt`
    /// (a superset: those within `radius` + the motion bound at τ0; the caller tests the
    /// exact distance at τ).
    pub fn for_each_candidate(&self, dt: f64, p: [f64; 2], radius: f64, mut f: impl FnMut(usize)) {
        let margin = self.max_speed * dt.abs() + 0.5 * self.max_accel * dt * dt;
        let r = radius + margin;
        let range = |x: f64, o: f64, n: usize| {
            let lo = ((x - r - o) / self.cell).floor();
            let hi = ((x + r - o) / self.cell).floor();
            if hi < 0.0 || lo > (n - 1) as f64 { None } else { Some((lo.max(0.0) as usize, (hi as usize).min(n - 1))) }
        };
        let (Some((x0, x1)), Some((y0, y1))) =
            (range(p[0], self.origin[0], self.nx), range(p[1], self.origin[1], self.ny))
        else {
            return;
        };
        let r2 = r * r;
        for iy in y0..=y1 {
            for ix in x0..=x1 {
                let c = iy * self.nx + ix;
                let span = self.starts[c] as usize..self.starts[c + 1] as usize;
                for (&m, q) in self.members[span.clone()].iter().zip(&self.member_positions[span]) {
                    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                    if dx * dx + dy * dy <= r2 {
                        f(m as usize);
                    }
                }
            }
        }
    }
}
