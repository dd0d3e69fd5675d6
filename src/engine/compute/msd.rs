//! `compute msd` (`compute_msd.cpp`): the mean squared displacement of the group's atoms from the unwrapped
//! positions they had when the compute was defined, as the 4-vector (dx², dy², dz², total), optionally about
//! the centre of mass (`com yes`) or from a running average of the positions (`average yes`). LAMMPS keeps the
//! reference positions in a fix STORE that travels with its atoms; here they are kept by atom ID.

use std::cell::RefCell;
use std::collections::HashMap;

use super::Ctx;
use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug, PartialEq)]
pub struct MsdState {
    /// Each atom's reference position by ID (`xoriginal`): 0 for atoms outside the group when it was defined.
    reference: HashMap<i64, Vec3>,
    /// `average yes`: how many invocations the running average has seen.
    naverage: u64,
    /// The group's atom count and mass at the last run's init (`ComputeMSD::init`).
    nmsd: usize,
    masstotal: f64,
    /// The step and vector of the last invocation: LAMMPS computes the vector once per step however many
    /// outputs read it, which matters for `average yes`, whose every invocation moves the reference.
    last: Option<(i64, [f64; 4])>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Msd {
    pub com: bool,
    pub average: bool,
    pub state: RefCell<MsdState>,
}

/// `Group::mass`: the group's mass, summed in storage order.
fn group_mass(atoms: &Atoms, groupbit: u32) -> f64 {
    (0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0).map(|i| atoms.rmass[i]).fold(0.0, |s, m| s + m)
}

/// `Group::xcm`: the group's centre of mass from the unwrapped positions.
fn group_xcm(atoms: &Atoms, domain: &Domain, groupbit: u32, masstotal: f64) -> Vec3 {
    let mut cm = Vec3::zeros();
    for i in (0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0) {
        let u = domain.unmap(&atoms.x[i], &atoms.image[i]);
        let m = atoms.rmass[i];
        cm = Vec3::new(cm[0] + u[0] * m, cm[1] + u[1] * m, cm[2] + u[2] * m);
    }
    if masstotal > 0.0 {
        cm = Vec3::new(cm[0] / masstotal, cm[1] / masstotal, cm[2] / masstotal);
    }
    cm
}

impl Msd {
    /// The constructor: the group's unwrapped positions now, less their centre of mass with `com yes`.
    pub fn new(atoms: &Atoms, domain: &Domain, groupbit: u32, com: bool, average: bool) -> Msd {
        let mut reference = HashMap::with_capacity(atoms.len());
        let cm = com.then(|| group_xcm(atoms, domain, groupbit, group_mass(atoms, groupbit)));
        for i in 0..atoms.len() {
            let x = if atoms.mask[i] & groupbit != 0 {
                let u = domain.unmap(&atoms.x[i], &atoms.image[i]);
                match cm {
                    Some(c) => Vec3::new(u[0] - c[0], u[1] - c[1], u[2] - c[2]),
                    None => u,
                }
            } else {
                Vec3::zeros()
            };
            reference.insert(atoms.tag[i], x);
        }
        let state = MsdState { reference, naverage: 0, nmsd: 0, masstotal: 0.0, last: None };
        Msd { com, average, state: RefCell::new(state) }
    }

    /// `set_arrays` for atoms created after the compute: their reference is their position at creation, wrapped,
    /// without the centre of mass. Called at each run's setup, so it holds for atoms created between runs
    /// (create_atoms, read_data); an atom fix pour inserts during a run would get its position at the next run.
    pub fn created(&self, atoms: &Atoms) {
        let mut st = self.state.borrow_mut();
        for i in 0..atoms.len() {
            st.reference.entry(atoms.tag[i]).or_insert(atoms.x[i]);
        }
    }

    /// `ComputeMSD::init` at each run's setup: the count the sums are divided by, and the group's mass.
    pub fn init(&self, atoms: &Atoms, groupbit: u32) {
        let mut st = self.state.borrow_mut();
        st.nmsd = (0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0).count();
        st.masstotal = group_mass(atoms, groupbit);
        st.last = None;
    }

    /// `compute_vector`, once per step.
    pub fn vector(&self, cx: &Ctx, groupbit: u32) -> [f64; 4] {
        let mut st = self.state.borrow_mut();
        if let Some((step, v)) = st.last {
            if step == cx.step {
                return v;
            }
        }
        let (atoms, domain) = (cx.atoms, cx.domain);
        let cm = if self.com { group_xcm(atoms, domain, groupbit, st.masstotal) } else { Vec3::zeros() };
        let navfac = if self.average {
            st.naverage += 1;
            1.0 / (st.naverage + 1) as f64
        } else {
            0.0
        };
        let nav = st.naverage as f64;
        let p = domain.prd();
        let mut msd = [0.0; 4];
        for i in (0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0) {
            let x = &atoms.x[i];
            let b = atoms.image[i].map(|k| k as f64);
            let t = if domain.triclinic {
                [x[0] + p[0] * b[0] + domain.xy * b[1] + domain.xz * b[2] - cm[0], x[1] + p[1] * b[1] + domain.yz * b[2] - cm[1], x[2] + p[2] * b[2] - cm[2]]
            } else {
                [x[0] + b[0] * p[0] - cm[0], x[1] + b[1] * p[1] - cm[1], x[2] + b[2] * p[2] - cm[2]]
            };
            let r = st.reference.entry(atoms.tag[i]).or_insert(Vec3::zeros());
            if self.average {
                if domain.triclinic {
                    // LAMMPS's triclinic branch averages y and z from x's new reference and x's position (a
                    // slip in compute_msd.cpp kept on purpose: the same numbers as LAMMPS).
                    let r0 = (r[0] * nav + t[0]) * navfac;
                    let r1 = (r0 * nav + t[0]) * navfac;
                    *r = Vec3::new(r0, r1, r1);
                } else {
                    *r = Vec3::new((r[0] * nav + t[0]) * navfac, (r[1] * nav + t[1]) * navfac, (r[2] * nav + t[2]) * navfac);
                }
            }
            let (dx, dy, dz) = (t[0] - r[0], t[1] - r[1], t[2] - r[2]);
            msd[0] += dx * dx;
            msd[1] += dy * dy;
            msd[2] += dz * dz;
            msd[3] += dx * dx + dy * dy + dz * dz;
        }
        if st.nmsd > 0 {
            let n = st.nmsd as f64;
            for v in &mut msd {
                *v /= n;
            }
        }
        st.last = Some((cx.step, msd));
        msd
    }
}
