//! Per-atom state as a struct of arrays, `atom_style sphere` (`src/atom_vec_sphere.cpp`).

use super::Vec3;

/// All atoms owned by this (single) process. Index order is storage order, which is what
/// unsorted dumps and `write_data` show, as in LAMMPS.
#[derive(Clone, Debug, Default)]
pub struct Atoms {
    pub tag: Vec<i64>,
    /// Atom type, 1-based as in LAMMPS.
    pub kind: Vec<usize>,
    /// Group membership bits; bit 0 is `all`.
    pub mask: Vec<u32>,
    pub x: Vec<Vec3>,
    pub v: Vec<Vec3>,
    pub f: Vec<Vec3>,
    pub omega: Vec<Vec3>,
    pub torque: Vec<Vec3>,
    pub radius: Vec<f64>,
    pub rmass: Vec<f64>,
    pub image: Vec<[i32; 3]>,
}

impl Atoms {
    /// Bytes of one atom in these arrays: a floor under what an atom costs a run (neighbor lists, bins and contact
    /// history come on top), so a count whose atoms would not fit even so is refused before any is made.
    pub const BYTES_PER_ATOM: usize = std::mem::size_of::<i64>()
        + std::mem::size_of::<usize>()
        + std::mem::size_of::<u32>()
        + 5 * std::mem::size_of::<Vec3>()
        + 2 * std::mem::size_of::<f64>()
        + std::mem::size_of::<[i32; 3]>();

    pub fn len(&self) -> usize {
        self.tag.len()
    }

    pub fn is_empty(&self) -> bool {
        self.tag.is_empty()
    }

    #[allow(clippy::too_many_arguments)]
    pub fn push(&mut self, tag: i64, kind: usize, x: Vec3, radius: f64, rmass: f64, image: [i32; 3]) {
        self.tag.push(tag);
        self.kind.push(kind);
        self.mask.push(1);
        self.x.push(x);
        self.v.push(Vec3::zeros());
        self.f.push(Vec3::zeros());
        self.omega.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.radius.push(radius);
        self.rmass.push(rmass);
        self.image.push(image);
    }

    /// Reorders every array by `order` (new index k takes old index order[k]).
    pub fn permute(&mut self, order: &[usize]) {
        fn apply<T: Clone>(v: &mut Vec<T>, order: &[usize]) {
            let old = std::mem::take(v);
            v.extend(order.iter().map(|&i| old[i].clone()));
        }
        apply(&mut self.tag, order);
        apply(&mut self.kind, order);
        apply(&mut self.mask, order);
        apply(&mut self.x, order);
        apply(&mut self.v, order);
        apply(&mut self.f, order);
        apply(&mut self.omega, order);
        apply(&mut self.torque, order);
        apply(&mut self.radius, order);
        apply(&mut self.rmass, order);
        apply(&mut self.image, order);
    }

    /// Mass of a sphere from diameter and density, in LAMMPS's operation order
    /// (`AtomVecSphere::data_atom_post`: `rmass *= 4.0*MY_PI/3.0 * r*r*r`, i.e. density times the whole
    /// (((4*PI/3)*r)*r)*r), or density itself for d = 0. Multiplying density in before the last `* r`
    /// changes the last bit for some diameters (write_data then prints another density than lmp's).
    pub fn sphere_mass(diameter: f64, density: f64) -> f64 {
        let r = 0.5 * diameter;
        if r > 0.0 {
            density * ((((4.0 * std::f64::consts::PI / 3.0) * r) * r) * r)
        } else {
            density
        }
    }

    /// Index of each tag, for callers that address atoms by ID.
    pub fn index_of_tag(&self) -> std::collections::HashMap<i64, usize> {
        self.tag.iter().enumerate().map(|(i, &t)| (t, i)).collect()
    }
}
