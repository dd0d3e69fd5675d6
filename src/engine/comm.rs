//! What LAMMPS's communication (`CommBrick`) would do on one process, for the output that reports it. sablier
//! makes no ghost atoms (a pair through a periodic image carries its shift), but LAMMPS's run summary counts
//! them (Nghost) and its warnings follow its communication cutoff.

use super::system::System;
use super::Vec3;

/// `Comm::get_comm_cutoff`: the larger of `comm_modify cutoff` and LAMMPS's neighbor cutoff
/// (`System::lammps_cutneighmax`: 0 without a pair style).
pub fn comm_cutoff(sys: &System) -> f64 {
    sys.lammps_cutneighmax().max(sys.neighbor.settings.ghost_cutoff)
}

/// How many ghost atoms LAMMPS holds on one process after the last re-neighboring (`atom->nghost`, the run
/// summary's Nghost): `CommBrick::borders` with the swaps of `CommBrick::setup`, from the positions and box of the
/// last build. Along each periodic axis there are 2 x maxneed swaps, maxneed = int(cutghost / L) + 1: even ones
/// copy the atoms in [-BIG, lo + cutghost] (after the first pair: [mid, lo + cutghost]) to x + L, odd ones those
/// in [hi - cutghost, BIG] (after the first pair: [hi - cutghost, mid]) to x - L, bounds included. The first pair
/// of an axis looks at the atoms and every ghost made along earlier axes, each later pair at the ghosts the pair
/// before made. Non-periodic axes have no swaps on one process.
///
/// A ghost made along one axis keeps its atom's coordinates along the others, so each copy of an atom makes the
/// same images along a later axis: an atom ends with the product over axes of its images along each, counted
/// per atom along one axis at a time, without making the ghosts.
///
/// With `comm_modify mode multi` the number of swaps is the same, but each atom's slabs are its collection's
/// (`CommBrick::setup`: `cutghostmulti`, the largest cutoff between its collection and any other, or with
/// `reduce/multi` any of a cutoff no larger; at least its `cutoff/multi`), and a ghost keeps its atom's collection.
///
/// A tilted box is bordered in fractional coordinates (the box [0, 1) along each edge, a ghost one period away
/// along its edge only), each cutoff scaled by the box's inverse edge matrix at that build (its length along x:
/// the norm of the inverse's first row, along y of the second, along z the zz term), so these are counted there.
pub fn ghost_count(sys: &System) -> usize {
    let cutghost = comm_cutoff(sys);
    let (xhold, lo, hi) = sys.neighbor.hold_state();
    let (x, lo, hi, scale) = match sys.neighbor.tilted_hold() {
        Some((lamda, hi_inv)) => {
            let len = [
                (hi_inv[0] * hi_inv[0] + hi_inv[5] * hi_inv[5] + hi_inv[4] * hi_inv[4]).sqrt(),
                (hi_inv[1] * hi_inv[1] + hi_inv[3] * hi_inv[3]).sqrt(),
                hi_inv[2],
            ];
            (lamda, Vec3::zeros(), Vec3::repeat(1.0), len)
        }
        None => (xhold, lo, hi, [1.0; 3]),
    };
    let axes: Vec<usize> = (0..3).filter(|&d| sys.domain.imaged(d)).collect();
    let slabs = multi_slabs(sys);
    let a = &sys.atoms;
    let mut line = Vec::new();
    let copies: usize = x
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let slab = match (&slabs, &sys.neighbor.multi) {
                (Some(s), Some(p)) if i < a.len() => s[p.collection(a.kind[i], a.radius[i])],
                _ => cutghost,
            };
            axes.iter().map(|&d| copies_along(x[d], lo[d], hi[d], cutghost * scale[d], slab * scale[d], &mut line)).product::<usize>()
        })
        .sum();
    copies - x.len()
}

/// `cutghostmulti` of each collection under `comm_modify mode multi` (`None` in mode single).
fn multi_slabs(sys: &System) -> Option<Vec<f64>> {
    let m = sys.neighbor.settings.comm_multi.as_ref()?;
    let plan = sys.neighbor.multi.as_ref()?;
    let n = plan.cutsq.len();
    Some(
        (0..n)
            .map(|i| {
                let user = if m.user.len() == n { m.user[i] } else { 0.0 };
                (0..n).filter(|&j| !(m.reduce && plan.cutsq[j][j] > plan.cutsq[i][i])).fold(user, |c, j| c.max(plan.cutsq[i][j].sqrt()))
            })
            .collect(),
    )
}

/// The copies (the atom itself and its ghosts) that the swaps along one periodic axis make of a coordinate `c`:
/// `cutghost` sets the number of swaps, `slab` (the same in mode single) how far from each face atoms are sent;
/// `line` is scratch space.
fn copies_along(c: f64, lo: f64, hi: f64, cutghost: f64, slab: f64, line: &mut Vec<f64>) -> usize {
    const BIG: f64 = 1.0e20;
    let prd = hi - lo;
    let maxneed = (cutghost / prd) as usize + 1;
    let mid = 0.5 * (lo + hi);
    line.clear();
    line.push(c);
    let (mut nfirst, mut nlast) = (0, 0);
    for ineed in 0..2 * maxneed {
        if ineed % 2 == 0 {
            nfirst = nlast;
            nlast = line.len();
        }
        let (slo, shi, shift) = if ineed % 2 == 0 {
            (if ineed < 2 { -BIG } else { mid }, lo + slab, prd)
        } else {
            (hi - slab, if ineed < 2 { BIG } else { mid }, -prd)
        };
        for i in nfirst..nlast {
            let x = line[i];
            if x >= slo && x <= shi {
                line.push(x + shift);
            }
        }
    }
    line.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Along one axis of [0, 3]: a 1.2 cutoff copies an atom at 0 or 1 once (to x + 3), one at 2 once (to x - 3),
    /// one at 1.5 not at all; a 3.5 cutoff (two swap pairs) sends the first pair's copies on again.
    #[test]
    fn copies_follow_the_slabs() {
        let mut line = Vec::new();
        assert_eq!(copies_along(0.0, 0.0, 3.0, 1.2, 1.2, &mut line), 2);
        assert_eq!(copies_along(1.2, 0.0, 3.0, 1.2, 1.2, &mut line), 2, "the slab's bound is included");
        assert_eq!(copies_along(1.5, 0.0, 3.0, 1.2, 1.2, &mut line), 1);
        assert_eq!(copies_along(2.0, 0.0, 3.0, 1.2, 1.2, &mut line), 2);
        // Cutoff 3.5 > L: x = 0 goes to 3 (first even swap: x <= 3.5) and to -3 (first odd swap: x >= -0.5);
        // the second pair looks at 3 and -3 only: 3 is in [1.5, 3.5] -> 6; -3 in neither [-0.5, 1.5] nor above.
        assert_eq!(copies_along(0.0, 0.0, 3.0, 3.5, 3.5, &mut line), 4);
    }
}
