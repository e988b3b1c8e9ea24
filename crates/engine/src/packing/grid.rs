//! The neighbour search of the generation and of the bonding: a uniform grid of cells, the
//! contact pairs it finds, and the surface particles of a rough boundary.

use crate::model::Particles;

/// A uniform grid of cells for neighbour search in linear time.
pub struct Grid {
    cell: f64,
    nx: usize,
    ny: usize,
    heads: Vec<u32>,
    next: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl Grid {
    /// A grid over `[0, size]` with cells of at least `cell` (m).
    pub fn new(size: [f64; 2], cell: f64) -> Self {
        let nx = ((size[0] / cell).floor() as usize).max(1);
        let ny = ((size[1] / cell).floor() as usize).max(1);
        Grid {
            cell: size[0] / nx as f64,
            nx,
            ny,
            heads: vec![NONE; nx * ny],
            next: vec![],
        }
    }

    fn index(&self, x: [f64; 2]) -> (usize, usize) {
        let cx = ((x[0] / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let cy = ((x[1] / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }

    /// Bin the points.
    pub fn fill(&mut self, x: &[[f64; 2]]) {
        self.heads.iter_mut().for_each(|h| *h = NONE);
        self.next.clear();
        self.next.resize(x.len(), NONE);
        for (q, p) in x.iter().enumerate() {
            let (cx, cy) = self.index(*p);
            let c = cy * self.nx + cx;
            self.next[q] = self.heads[c];
            self.heads[c] = q as u32;
        }
    }

    /// Call `f(a, b)` once for every pair in the same or adjacent cells (a < b not guaranteed).
    pub fn pairs(&self, mut f: impl FnMut(usize, usize)) {
        for cy in 0..self.ny {
            for cx in 0..self.nx {
                let mut a = self.heads[cy * self.nx + cx];
                while a != NONE {
                    // same cell: later entries only
                    let mut b = self.next[a as usize];
                    while b != NONE {
                        f(a as usize, b as usize);
                        b = self.next[b as usize];
                    }
                    // half of the neighbouring cells
                    for (ox, oy) in [(1i64, 0i64), (-1, 1), (0, 1), (1, 1)] {
                        let (x, y) = (cx as i64 + ox, cy as i64 + oy);
                        if x < 0 || y < 0 || x >= self.nx as i64 || y >= self.ny as i64 {
                            continue;
                        }
                        let mut b = self.heads[y as usize * self.nx + x as usize];
                        while b != NONE {
                            f(a as usize, b as usize);
                            b = self.next[b as usize];
                        }
                    }
                    a = self.next[a as usize];
                }
            }
        }
    }

    /// Call `f(b)` for every point in the cells around `x`.
    pub fn near(&self, x: [f64; 2], mut f: impl FnMut(usize)) {
        let (cx, cy) = self.index(x);
        for y in cy.saturating_sub(1)..(cy + 2).min(self.ny) {
            for xx in cx.saturating_sub(1)..(cx + 2).min(self.nx) {
                let mut b = self.heads[y * self.nx + xx];
                while b != NONE {
                    f(b as usize);
                    b = self.next[b as usize];
                }
            }
        }
    }
}

/// Contact pairs with overlap ≥ `-gap` (m) between particles of `p`.
pub fn contacts(p: &Particles, grid: &mut Grid, gap: f64) -> Vec<(usize, usize)> {
    grid.fill(&p.x);
    let mut out = Vec::new();
    grid.pairs(|a, b| {
        let [dx, dy] = [p.x[b][0] - p.x[a][0], p.x[b][1] - p.x[a][1]];
        let reach = p.r[a] + p.r[b] + gap;
        if dx * dx + dy * dy <= reach * reach {
            out.push((a.min(b), a.max(b)));
        }
    });
    out.sort_unstable();
    out
}

/// The surface particles of a rough boundary: for slices of width `slice` along the other axis
/// within `[lo, hi]`, the particle whose edge is outermost in direction `dir` along `axis`.
pub fn surface(p: &Particles, axis: usize, dir: f64, lo: f64, hi: f64, slice: f64) -> Vec<usize> {
    let other = 1 - axis;
    let n = (((hi - lo) / slice).ceil() as usize).max(1);
    let mut best: Vec<Option<usize>> = vec![None; n];
    let edge = |q: usize| dir * p.x[q][axis] + p.r[q];
    for q in 0..p.len() {
        let u = (p.x[q][other] - lo) / (hi - lo);
        if !(0.0..1.0).contains(&u) {
            continue;
        }
        let k = ((u * n as f64) as usize).min(n - 1);
        if best[k].is_none_or(|b| edge(q) > edge(b)) {
            best[k] = Some(q);
        }
    }
    let mut v: Vec<usize> = best.into_iter().flatten().collect();
    v.sort_unstable();
    v.dedup();
    v
}
