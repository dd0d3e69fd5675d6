//! Storage order of the atoms: LAMMPS's spatial sort (`Atom::sort`, `Atom::setup_sort_bins`,
//! `atom_modify sort`) and the order in which `Comm::exchange` drops atoms lost through fixed sides.
//!
//! Storage order is physics-neutral but not bit-neutral: it is the order of the pair list and so of
//! every force sum, and it is the row order of unsorted dumps and `write_data`. Reproducing LAMMPS's
//! order keeps sablier's sums identical to `lmp`'s past the first sort (step 1000 by default), and the
//! sort gives the force loop the cache locality it gives LAMMPS.

use super::atoms::Atoms;
use super::domain::Domain;

/// `atom_modify sort Nfreq binsize`: LAMMPS's default is every 1000 steps, bins of half the neighbor
/// cutoff.
#[derive(Clone, Debug)]
pub struct SpatialSort {
    /// Sort period in steps; 0 turns sorting off.
    pub every: i64,
    /// Bin size from `atom_modify sort`; 0 means half of the neighbor cutoff.
    pub user_binsize: f64,
    /// First step at which a re-neighboring sorts again (`Atom::nextsort`).
    pub nextsort: i64,
}

impl Default for SpatialSort {
    fn default() -> Self {
        SpatialSort { every: 1000, user_binsize: 0.0, nextsort: 0 }
    }
}

impl SpatialSort {
    /// Whether a re-neighboring at `step` sorts (Verlet::run: `ntimestep >= nextsort`).
    pub fn due(&self, step: i64) -> bool {
        self.every > 0 && step >= self.nextsort
    }

    /// The sorted order (new index k holds old index order[k]) at `step`, or None when sorting is off,
    /// there is a single bin, or the order is unchanged. Always advances `nextsort`, as LAMMPS does
    /// before it looks at the bins. `Err(TooManyBins)` where LAMMPS stops with "Too many atom sorting bins"
    /// (more than INT_MAX bins, a box huge against the cutoff) or the bin heads cannot be allocated.
    pub fn order(&mut self, step: i64, atoms: &Atoms, domain: &Domain, cutneighmax: f64) -> Result<Option<Vec<usize>>, TooManyBins> {
        if self.every <= 0 {
            return Ok(None);
        }
        self.nextsort = (step / self.every) * self.every + self.every;
        let binsize = if self.user_binsize > 0.0 { self.user_binsize } else { 0.5 * cutneighmax };
        if binsize <= 0.0 {
            return Ok(None);
        }
        let bininv = 1.0 / binsize;
        // A tilted box's bins are laid on the bounding box of its corners (`Domain::bbox`), but LAMMPS sorts while
        // the atoms are in fractional coordinates (Verlet converts them before exchange and sort): its quirk, kept.
        let (lo, hi) = if domain.triclinic { domain.bbox(&super::Vec3::zeros(), &super::Vec3::repeat(1.0)) } else { (domain.lo, domain.hi) };
        let mut nbin = [1usize; 3];
        let mut inv = [0.0f64; 3];
        let mut total = 1.0f64;
        for k in 0..3 {
            // C's static_cast<int> truncates toward zero; lengths are positive.
            // A 2-D box is sorted in one z layer (`Atom::setup_sort_bins`).
            let b = if k < domain.dimension { ((hi[k] - lo[k]) * bininv).max(1.0) } else { 1.0 };
            total *= b.trunc();
            nbin[k] = (b as usize).max(1);
            inv[k] = nbin[k] as f64 / (hi[k] - lo[k]);
        }
        if total > i32::MAX as f64 {
            return Err(TooManyBins);
        }
        let nbins = nbin[0] * nbin[1] * nbin[2];
        if nbins == 1 {
            return Ok(None);
        }
        let n = atoms.len();
        let mut head = Vec::new();
        head.try_reserve_exact(nbins).map_err(|_| TooManyBins)?;
        head.resize(nbins, usize::MAX);
        let mut next = vec![usize::MAX; n];
        // Reverse insertion so each bin's list runs in increasing storage index, as LAMMPS's does.
        for i in (0..n).rev() {
            let x = atoms.x[i];
            let mut c = [0usize; 3];
            for k in 0..3 {
                let b = ((x[k] - lo[k]) * inv[k]) as i64; // truncation toward zero, then clamped
                c[k] = b.clamp(0, nbin[k] as i64 - 1) as usize;
            }
            let b = (c[2] * nbin[1] + c[1]) * nbin[0] + c[0];
            next[i] = head[b];
            head[b] = i;
        }
        let mut order = Vec::with_capacity(n);
        for &h in &head {
            let mut i = h;
            while i != usize::MAX {
                order.push(i);
                i = next[i];
            }
        }
        if order.iter().enumerate().all(|(k, &i)| k == i) {
            Ok(None)
        } else {
            Ok(Some(order))
        }
    }
}

/// More sort bins than LAMMPS allows (or than memory holds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TooManyBins;

/// The storage order after `Comm::exchange` on one process drops the atoms outside the box: axis by axis, each lost atom's slot is refilled by the last atom (LAMMPS's
/// `avec->copy(nlocal-1, i)`), so survivors do not keep their relative order. None when none is lost.
pub fn exchange_order(atoms: &Atoms, domain: &Domain) -> Option<Vec<usize>> {
    // A tilted box's atoms are in fractional coordinates here, as in LAMMPS's exchange.
    let outside = |x: &super::Vec3| if domain.triclinic { Domain::outside_lamda(x) } else { domain.outside(x) };
    if !(0..atoms.len()).any(|i| outside(&atoms.x[i])) {
        return None;
    }
    let mut slots: Vec<usize> = (0..atoms.len()).collect();
    // Every axis, periodic ones too: `pbc` wraps by one period only, so an atom that crossed more than a
    // box length in one step is still outside and lost (`Domain::outside`).
    for k in 0..3 {
        let (lo, hi) = if domain.triclinic { (0.0, 1.0) } else { (domain.lo[k], domain.hi[k]) };
        let mut i = 0;
        while i < slots.len() {
            let x = atoms.x[slots[i]][k];
            if x < lo || x >= hi {
                let last = slots.len() - 1;
                slots.swap(i, last);
                slots.pop();
            } else {
                i += 1;
            }
        }
    }
    Some(slots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::domain::Side;
    use crate::engine::Vec3;

    fn atoms_at(xs: &[[f64; 3]]) -> Atoms {
        let mut a = Atoms::default();
        for (k, x) in xs.iter().enumerate() {
            a.push(k as i64 + 1, 1, Vec3::new(x[0], x[1], x[2]), 0.5, 1.0, [0; 3]);
        }
        a
    }

    #[test]
    fn sorts_by_z_major_bins_and_keeps_index_order_within_a_bin() {
        let d = Domain::new([[Side::Fixed; 2]; 3], Vec3::zeros(), Vec3::new(2.0, 2.0, 2.0));
        // cutneighmax 2 -> bins of 1: 2 x 2 x 2 bins.
        let a = atoms_at(&[[1.5, 0.5, 1.5], [0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [0.2, 0.2, 0.2], [0.5, 1.5, 1.5]]);
        let mut s = SpatialSort::default();
        let o = s.order(0, &a, &d, 2.0).unwrap().unwrap();
        assert_eq!(o, vec![1, 3, 2, 0, 4]);
        assert_eq!(s.nextsort, 1000);
        s.order(1500, &a, &d, 2.0).unwrap();
        assert_eq!(s.nextsort, 2000);
        // A box 1e6 cutoffs wide: ~1e18 bins, LAMMPS's "Too many atom sorting bins", not an allocation abort.
        let huge = Domain::new([[Side::Fixed; 2]; 3], Vec3::zeros(), Vec3::new(1e6, 1e6, 1e6));
        assert_eq!(SpatialSort::default().order(0, &a, &huge, 2.0), Err(TooManyBins));
    }

    #[test]
    fn lost_atoms_are_replaced_by_the_last_one() {
        let d = Domain::new([[Side::Fixed; 2]; 3], Vec3::zeros(), Vec3::new(2.0, 2.0, 2.0));
        let a = atoms_at(&[[3.0, 0.5, 0.5], [0.5, 0.5, 0.5], [1.0, 1.0, 1.0], [0.5, 0.5, -1.0], [1.5, 1.5, 1.5]]);
        // axis x drops 0 (replaced by 4); axis z drops 3 (replaced by nothing: it is last).
        assert_eq!(exchange_order(&a, &d).unwrap(), vec![4, 1, 2]);
    }
}
