//! A uniform grid of points that answers "which stored points may lie within `reach` of this one": it never
//! leaves out a point closer than `reach` (the periodic distance along periodic axes), so a caller that runs its
//! own exact test on the candidates decides exactly as if it had tested every point. `fix pour` uses it for its
//! overlap test of each trial position against the particles near the insertion region, which LAMMPS runs against
//! all of them.

use super::Vec3;

pub struct ProximityGrid {
    lo: [f64; 3],
    cell: [f64; 3],
    n: [usize; 3],
    periodic: [bool; 3],
    /// Per cell: the last point stored in it, plus one (0: empty); per point: the previous point of its cell, plus one.
    head: Vec<u32>,
    next: Vec<u32>,
}

/// Cells per stored point at most (beyond that the cells grow): the grid costs no more memory than the points.
const CELLS_PER_POINT: usize = 4;

impl ProximityGrid {
    /// A grid over `lo..hi` along each axis: along a periodic one those are the box's bounds and the cells tile the
    /// period; along the others points beyond the range fall in the edge cells (which keeps every near pair in the
    /// same or adjacent cells). `expected` is about how many points will be stored.
    pub fn new(lo: Vec3, hi: Vec3, periodic: [bool; 3], reach: f64, expected: usize) -> ProximityGrid {
        // A cell a little wider than `reach`, so that rounding in the cell index never separates a near pair by
        // two cells.
        let mut width = reach.max(f64::MIN_POSITIVE) * (1.0 + 1e-9);
        let max_cells = (CELLS_PER_POINT * expected).max(64);
        loop {
            let n = [0, 1, 2].map(|k| {
                let span = hi[k] - lo[k];
                if span.is_finite() && span > 0.0 {
                    ((span / width).floor() as usize).clamp(1, max_cells)
                } else {
                    1
                }
            });
            if n.iter().product::<usize>() <= max_cells {
                let cell = [0, 1, 2].map(|k| if n[k] > 1 { (hi[k] - lo[k]) / n[k] as f64 } else { f64::INFINITY });
                return ProximityGrid { lo: [lo[0], lo[1], lo[2]], cell, n, periodic, head: vec![0; n.iter().product()], next: Vec::with_capacity(expected) };
            }
            width *= 2.0;
        }
    }

    fn coord(&self, k: usize, x: f64) -> usize {
        if self.n[k] == 1 {
            return 0;
        }
        let n = self.n[k] as f64;
        let c = ((x - self.lo[k]) / self.cell[k]).floor();
        let c = if self.periodic[k] { c.rem_euclid(n) } else { c.clamp(0.0, n - 1.0) };
        // NaN (a point with a NaN coordinate) lands in cell 0, and is then found by every query of that cell.
        (c as usize).min(self.n[k] - 1)
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.n[1] + c[1]) * self.n[0] + c[0]
    }

    /// Stores the next point (its index is the number stored before it).
    pub fn insert(&mut self, x: &[f64; 3]) {
        let cell = self.index([0, 1, 2].map(|k| self.coord(k, x[k])));
        self.next.push(self.head[cell]);
        self.head[cell] = self.next.len() as u32;
    }

    /// The cells along axis `k` that a point in cell `c` may have near points in.
    fn around(&self, k: usize, c: usize) -> impl Iterator<Item = usize> {
        let n = self.n[k];
        let (from, to, wrap) = if n < 3 {
            (0, n - 1, false)
        } else if self.periodic[k] {
            (c + n - 1, c + n + 1, true)
        } else {
            (c.saturating_sub(1), (c + 1).min(n - 1), false)
        };
        (from..=to).map(move |i| if wrap { i % n } else { i })
    }

    /// Whether `test` holds for some stored point that may lie within `reach` of `x` (every point within `reach`
    /// is tried; others may be).
    pub fn any_near(&self, x: &[f64; 3], mut test: impl FnMut(usize) -> bool) -> bool {
        let c = [0, 1, 2].map(|k| self.coord(k, x[k]));
        for cz in self.around(2, c[2]) {
            for cy in self.around(1, c[1]) {
                for cx in self.around(0, c[0]) {
                    let mut p = self.head[self.index([cx, cy, cz])];
                    while p != 0 {
                        if test(p as usize - 1) {
                            return true;
                        }
                        p = self.next[p as usize - 1];
                    }
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::random_park::RanPark;

    /// Against the plain double loop: the same pairs closer than `reach` (periodic along x and z), for points
    /// scattered over and a little beyond the box.
    #[test]
    fn every_pair_closer_than_reach_is_a_candidate() {
        let mut rng = RanPark::new(4242);
        let (lo, hi) = (Vec3::new(-3.0, 0.0, 1.0), Vec3::new(3.0, 5.0, 4.5));
        let periodic = [true, false, true];
        let prd = hi - lo;
        let reach = 0.7;
        let mut pts = Vec::new();
        // `expected` well above the points stored, so the cell cap does not widen the cells.
        let mut grid = ProximityGrid::new(lo, hi, periodic, reach, 4000);
        for _ in 0..400 {
            let p = [0, 1, 2].map(|k| lo[k] - 0.5 + (prd[k] + 1.0) * rng.uniform());
            grid.insert(&p);
            pts.push(p);
        }
        let dist = |a: &[f64; 3], b: &[f64; 3]| {
            let d = [0, 1, 2].map(|k| {
                let mut d = (a[k] - b[k]).abs();
                if periodic[k] {
                    d = d.rem_euclid(prd[k]);
                    d = d.min(prd[k] - d);
                }
                d
            });
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        };
        let (mut close, mut candidates) = (0, 0);
        for _ in 0..2000 {
            let q = [0, 1, 2].map(|k| lo[k] - 0.5 + (prd[k] + 1.0) * rng.uniform());
            let mut seen = vec![false; pts.len()];
            grid.any_near(&q, |i| {
                seen[i] = true;
                false
            });
            for (i, p) in pts.iter().enumerate() {
                if dist(&q, p) < reach {
                    close += 1;
                    assert!(seen[i], "{q:?} and {p:?} are {} apart, not a candidate", dist(&q, p));
                }
            }
            candidates += seen.iter().filter(|&&s| s).count();
        }
        // Non-vacuous, and a grid: far fewer candidates than points.
        assert!(close > 1000 && candidates < 2000 * pts.len() / 4, "{close} close, {candidates} candidates");
    }

    #[test]
    fn a_flat_range_and_a_huge_range_still_find_their_pairs() {
        let mut g = ProximityGrid::new(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1e12, 2.0, 0.0), [false; 3], 0.5, 3);
        for p in [[0.0, 0.0, 0.0], [1e12, 2.0, 0.0], [5.0, 1.0, 0.0]] {
            g.insert(&p);
        }
        let found = |q: [f64; 3]| {
            let mut v = Vec::new();
            g.any_near(&q, |i| {
                v.push(i);
                false
            });
            v
        };
        assert!(found([0.1, 0.3, 0.0]).contains(&0));
        assert!(found([1e12 - 0.1, 1.8, 0.0]).contains(&1));
        assert!(found([5.2, 0.8, 0.0]).contains(&2));
    }
}
