//! Which atoms `delete_atoms overlap` removes (`DeleteAtoms::delete_overlap` in
//! `src/delete_atoms.cpp`): for each atom of group 1 in storage order, the first partner of group 2
//! closer than the cutoff condemns it, unless that partner was itself condemned earlier.

use super::atoms::Atoms;
use super::domain::Domain;
use super::Vec3;

/// One flag per atom, true for the atoms to delete. LAMMPS walks a full neighbor list, owned atoms
/// in storage order; a partner is either an owned atom (then it condemns `i` only if it is not
/// already condemned) or a periodic image, a ghost (then, when the reverse pair is also a
/// candidate, only the atom with the smaller tag goes; otherwise `i` goes whatever happens to the
/// image's owner). Whether `i` goes depends only on whether some partner qualifies, not on the
/// order of the neighbor list, so a plain double loop over atoms and images decides the same.
/// Images one period away suffice: LAMMPS refuses cutoffs beyond the neighbor cutoff, which a
/// box must exceed.
pub fn condemned(atoms: &Atoms, domain: &Domain, cut: f64, bit1: u32, bit2: u32) -> Vec<bool> {
    let n = atoms.len();
    let cutsq = cut * cut;
    let prd = domain.hi - domain.lo;
    let shifts: Vec<[i32; 3]> = {
        let range = |k: usize| if domain.imaged(k) { -1..=1 } else { 0..=0 };
        let mut v = Vec::new();
        for sx in range(0) {
            for sy in range(1) {
                for sz in range(2) {
                    v.push([sx, sy, sz]);
                }
            }
        }
        v
    };
    let mut dead = vec![false; n];
    for i in 0..n {
        if atoms.mask[i] & bit1 == 0 {
            continue;
        }
        let xi = atoms.x[i];
        let tag_i = atoms.tag[i];
        'partners: for j in 0..n {
            if atoms.mask[j] & bit2 == 0 {
                continue;
            }
            for s in &shifts {
                let ghost = *s != [0, 0, 0];
                if !ghost && j == i {
                    continue;
                }
                // A ghost's coordinates as `AtomVec::pack_border` makes them: owner + period.
                let xj = Vec3::new(image_coord(atoms.x[j][0], s[0], prd[0]), image_coord(atoms.x[j][1], s[1], prd[1]), image_coord(atoms.x[j][2], s[2], prd[2]));
                // The difference taken from the lower tag, so both atoms of a pair see the same rsq.
                let d = if tag_i < atoms.tag[j] { xi - xj } else { xj - xi };
                let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if rsq >= cutsq {
                    continue;
                }
                if !ghost {
                    if dead[j] {
                        continue;
                    }
                } else if atoms.mask[i] & bit2 != 0 && atoms.mask[j] & bit1 != 0 && tag_i > atoms.tag[j] {
                    continue;
                }
                dead[i] = true;
                break 'partners;
            }
        }
    }
    dead
}

/// The coordinate of an image `s` periods away (the owner's own coordinate when `s` is 0).
fn image_coord(x: f64, s: i32, prd: f64) -> f64 {
    if s == 0 {
        x
    } else {
        x + s as f64 * prd
    }
}
