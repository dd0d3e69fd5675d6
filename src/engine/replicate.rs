//! `replicate nx ny nz` (`src/replicate.cpp`, single process, no `bbox`): the box grows to n times its
//! length along each axis and every atom gets one copy per image, placed, numbered and ordered as LAMMPS
//! does, so a replicated deck runs the same arithmetic in both programs (used to build the 10^5 and 10^6
//! particle boxes of the scaling benchmark from the shipped 10^4 one).

use super::atoms::Atoms;
use super::domain::Domain;
use super::Vec3;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ReplicateError {
    #[error("Replicated system atom IDs are too big")]
    TagsTooBig,
    #[error("Replicate did not assign all atoms correctly")]
    AtomOutside,
}

/// The replicated atoms and the new box. Copies are made image by image (x outermost, z innermost), each
/// in the old storage order; copy (ix, iy, iz) of atom `tag` gets `tag + (iz*ny*nx + iy*nx + ix) * maxtag`,
/// zero image flags, then is wrapped into the new box along periodic axes.
pub fn replicate(atoms: &Atoms, domain: &Domain, n: [usize; 3]) -> Result<(Atoms, Domain), ReplicateError> {
    let maxtag = atoms.tag.iter().copied().max().unwrap_or(0);
    let nrep = (n[0] * n[1] * n[2]) as i64;
    if maxtag.checked_mul(nrep).is_none_or(|t| t > i32::MAX as i64) {
        return Err(ReplicateError::TagsTooBig);
    }
    let old_prd = domain.prd();
    let lo = domain.lo;
    let hi = Vec3::new(lo[0] + n[0] as f64 * old_prd[0], lo[1] + n[1] as f64 * old_prd[1], lo[2] + n[2] as f64 * old_prd[2]);
    let mut new = Domain::new(domain.boundary, lo, hi);
    new.dimension = domain.dimension;
    let unmapped: Vec<Vec3> = (0..atoms.len()).map(|i| domain.unmap(&atoms.x[i], &atoms.image[i])).collect();
    let mut out = Atoms::default();
    for ix in 0..n[0] {
        for iy in 0..n[1] {
            for iz in 0..n[2] {
                let offset = ((iz * n[1] * n[0] + iy * n[0] + ix) as i64) * maxtag;
                for (i, u) in unmapped.iter().enumerate() {
                    let mut x = Vec3::new(u[0] + ix as f64 * old_prd[0], u[1] + iy as f64 * old_prd[1], u[2] + iz as f64 * old_prd[2]);
                    let mut image = [0i32; 3];
                    new.remap(&mut x, &mut image);
                    if (0..3).any(|k| x[k] < new.lo[k] || x[k] >= new.hi[k]) {
                        return Err(ReplicateError::AtomOutside);
                    }
                    out.push(atoms.tag[i] + offset, atoms.kind[i], x, atoms.radius[i], atoms.rmass[i], image);
                    let k = out.len() - 1;
                    out.mask[k] = atoms.mask[i];
                    out.v[k] = atoms.v[i];
                    out.omega[k] = atoms.omega[i];
                }
            }
        }
    }
    Ok((out, new))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::domain::Side;

    #[test]
    fn copies_are_numbered_placed_and_wrapped_as_lammps_does() {
        let b = [[Side::Periodic; 2], [Side::Periodic; 2], [Side::Fixed; 2]];
        let d = Domain::new(b, Vec3::zeros(), Vec3::new(2.0, 2.0, 2.0));
        let mut a = Atoms::default();
        // atom 1 sits one period to the right of the box by its image flag: unmapped at x = 2.5.
        a.push(1, 1, Vec3::new(0.5, 0.5, 0.5), 0.5, 1.0, [1, 0, 0]);
        a.push(3, 2, Vec3::new(1.5, 1.0, 1.0), 0.25, 0.5, [0, 0, 0]);
        let (r, nd) = replicate(&a, &d, [2, 1, 1]).unwrap();
        assert_eq!(nd.hi, Vec3::new(4.0, 2.0, 2.0));
        assert_eq!(r.tag, vec![1, 3, 4, 6]);
        // copy ix=0 of atom 1: 2.5 (inside the new box); copy ix=1: 4.5 wraps to 0.5 with image +1.
        assert_eq!(r.x[0][0], 2.5);
        assert_eq!(r.image[0], [0, 0, 0]);
        assert_eq!(r.x[2][0], 0.5);
        assert_eq!(r.image[2], [1, 0, 0]);
        assert_eq!(r.x[3][0], 3.5);
        assert_eq!(r.kind, vec![1, 2, 1, 2]);
    }
}
