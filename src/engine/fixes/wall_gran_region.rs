//! `fix wall/gran/region` with the old-style `hooke` and `hooke/history` laws
//! (`src/GRANULAR/fix_wall_gran.cpp`, `fix_wall_gran_region.cpp`): a static region's surfaces push
//! on particles whose centre matches the region (inside for `side in`, outside for `side out`,
//! anywhere with open faces; see `Region::surface`), with per-particle, per-face shear history.
//! Operation order follows LAMMPS so single contacts agree bit for bit.

use crate::engine::atoms::Atoms;
use crate::engine::region::{Contact, Region, CMAX};
use crate::engine::Vec3;

/// The wall's law: one of the classic laws the pair styles `gran/*` use (`engine::contact::law::classic`).
pub use crate::engine::contact::law::Classic as WallModel;
use crate::engine::contact::law::{self, ClassicCoeffs, ClassicGeometry, HertzArm};

#[derive(Clone, Debug)]
pub struct WallGranRegion {
    pub model: WallModel,
    pub kn: f64,
    pub kt: f64,
    pub gamman: f64,
    pub gammat: f64,
    pub xmu: f64,
    pub limit_damping: bool,
    pub region: Region,
    /// Per atom (storage order): number of live contacts, their face ids and histories.
    ncontact: Vec<usize>,
    walls: Vec<[usize; 3]>,
    history: Vec<[[f64; 3]; 3]>,
    /// `Region::contact`: written from slot 0 by each surface query and kept between them.
    contacts: [Contact; CMAX],
    /// The atoms that can reach the wall before the next neighbor build, in storage order (`cull`); `None`:
    /// every atom is tested at every step, as LAMMPS does.
    near: Option<Vec<u32>>,
}

/// Culled atoms per task of the parallel wall pass: small enough to even out the threads, large enough that taking
/// a task (one atomic increment) costs nothing next to it.
const WALL_CHUNK: usize = 64;

/// Per-atom contact counts, face ids and shear vectors, borrowed for a restart file.
pub type WallHistory<'a> = (&'a [usize], &'a [[usize; 3]], &'a [[[f64; 3]; 3]]);

#[derive(Debug, thiserror::Error)]
pub enum WallError {
    #[error("Too many wall/gran/region contacts for one particle")]
    TooManyContacts,
}

impl WallGranRegion {
    #[allow(clippy::too_many_arguments)]
    pub fn new(model: WallModel, kn: f64, kt: f64, gamman: f64, gammat: f64, xmu: f64, limit_damping: bool, region: Region, natoms: usize) -> Self {
        WallGranRegion {
            model,
            kn,
            kt,
            gamman,
            gammat,
            xmu,
            limit_damping,
            region,
            ncontact: vec![0; natoms],
            walls: vec![[0; 3]; natoms],
            history: vec![[[0.0; 3]; 3]; natoms],
            contacts: [Contact::default(); CMAX],
            near: None,
        }
    }

    /// New atoms (create_atoms after the fix) start with no wall contact.
    pub fn grow(&mut self, natoms: usize) {
        self.ncontact.resize(natoms, 0);
        self.walls.resize(natoms, [0; 3]);
        self.history.resize(natoms, [[0.0; 3]; 3]);
    }

    /// After a neighbor build: keeps the group atoms that may touch the wall before the next build, given
    /// that none moves more than `reach` until then (`Some(skin / 2)` when the list is checked at every step;
    /// `None` keeps every atom). An atom is left out when it is inside the region and farther than its radius
    /// plus `reach` from every face; LAMMPS finds no contact for it at any step until the next build (each
    /// face's distance changes by at most the atom's displacement) and so clears its contact count, which is
    /// done here once. Only for closed regions: with open faces the contact buffer carries slots from one
    /// atom's query to the next (`Region::surface`), so every atom keeps its query.
    pub fn cull(&mut self, atoms: &Atoms, groupbit: u32, reach: Option<f64>) {
        let reach = match reach {
            Some(r) if !self.region.open_any() => r,
            _ => {
                self.near = None;
                return;
            }
        };
        // A little beyond the displacement bound, against rounding in the distances.
        let reach = reach * (1.0 + 1e-6);
        let mut near = Vec::new();
        let mut buf = [Contact::default(); CMAX];
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let x = atoms.x[i];
            if !self.region.matches(&x) || self.region.surface(&x, atoms.radius[i] + reach, &mut buf) > 0 {
                near.push(i as u32);
            } else {
                self.ncontact[i] = 0;
            }
        }
        self.near = Some(near);
    }

    /// Keeps per-atom history aligned with the atoms after a reorder or removal.
    pub fn permute(&mut self, order: &[usize]) {
        self.near = None;
        self.ncontact = order.iter().map(|&i| self.ncontact[i]).collect();
        self.walls = order.iter().map(|&i| self.walls[i]).collect();
        self.history = order.iter().map(|&i| self.history[i]).collect();
    }

    /// Per-atom contact history (contact count, face ids, shear vectors), for restart files
    /// (`FixWallGran::pack_restart`).
    pub fn history_state(&self) -> WallHistory<'_> {
        (&self.ncontact, &self.walls, &self.history)
    }

    /// Puts back what `history_state` returned (`FixWallGran::unpack_restart`); the caller checks
    /// that the arrays have one entry per atom.
    pub fn restore_history(&mut self, ncontact: Vec<usize>, walls: Vec<[usize; 3]>, history: Vec<[[f64; 3]; 3]>) {
        self.ncontact = ncontact;
        self.walls = walls;
        self.history = history;
    }

    pub fn post_force(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64, history_update: bool) -> Result<(), WallError> {
        let near = self.near.take();
        // The per-atom state leaves `self` for the loop, which reads the law's coefficients from it.
        let mut state = (std::mem::take(&mut self.ncontact), std::mem::take(&mut self.walls), std::mem::take(&mut self.history));
        let result = match near.as_deref() {
            // Culled atoms of a closed region: each atom's query writes the contact slots it reads, so threads
            // may each have their own buffer (`cull`).
            Some(near) if near.len() >= PARALLEL_MIN_NEAR && crate::engine::pool::pool().threads() > 1 => self.post_force_parallel(atoms, groupbit, dt, history_update, near, &mut state),
            _ => {
                let mut buf = self.contacts;
                let n = atoms.len();
                let Atoms { x, v, omega, radius, rmass, mask, f, torque, .. } = atoms;
                let (ncontact, walls, history) = (&mut state.0, &mut state.1, &mut state.2);
                let mut each = |i: usize| {
                    if mask[i] & groupbit == 0 {
                        return Ok(());
                    }
                    let g = Grain { x: x[i], v: v[i], omega: omega[i], radius: radius[i], rmass: rmass[i], f: &mut f[i], torque: &mut torque[i] };
                    let slot = Slot { ncontact: &mut ncontact[i], walls: &mut walls[i], history: &mut history[i] };
                    self.one_atom(g, slot, &mut buf, dt, history_update)
                };
                // In storage order, stopping at the first error, as LAMMPS's loop does.
                let result = match near.as_deref() {
                    Some(near) => near.iter().try_for_each(|&i| each(i as usize)),
                    None => (0..n).try_for_each(each),
                };
                self.contacts = buf;
                result
            }
        };
        (self.ncontact, self.walls, self.history) = state;
        self.near = near;
        result
    }

    /// The culled atoms shared between threads in chunks of `WALL_CHUNK` (each atom in one chunk, so its state is
    /// its chunk's alone).
    #[allow(clippy::type_complexity)]
    fn post_force_parallel(&self, atoms: &mut Atoms, groupbit: u32, dt: f64, history_update: bool, near: &[u32], state: &mut (Vec<usize>, Vec<[usize; 3]>, Vec<[[f64; 3]; 3]>)) -> Result<(), WallError> {
        use crate::engine::pool::{pool, SharedMut};
        let Atoms { x, v, omega, radius, rmass, mask, f, torque, .. } = atoms;
        let (x, v, omega, radius, rmass, mask) = (&*x, &*v, &*omega, &*radius, &*rmass, &*mask);
        let (pf, pt) = (SharedMut::new(f), SharedMut::new(torque));
        let (pn, pw, ph) = (SharedMut::new(&mut state.0), SharedMut::new(&mut state.1), SharedMut::new(&mut state.2));
        let failed = std::sync::atomic::AtomicBool::new(false);
        // Chunks of the culled atoms taken by whichever thread is free: the work per atom varies along `near`
        // (contacts, region tests), and equal halves left one thread waiting 47 us per step for the other on the
        // smooth cylinder's tap. Each atom's force, torque and wall slots are its own, so who computes which chunk
        // changes no bit.
        let chunks = near.len().div_ceil(WALL_CHUNK);
        pool().run(chunks, &|c| {
            let mut buf = [Contact::default(); CMAX];
            for &i in &near[c * WALL_CHUNK..((c + 1) * WALL_CHUNK).min(near.len())] {
                let i = i as usize;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                // SAFETY: every atom appears once in `near` and the threads take disjoint parts of it, so atom i's
                // force, torque and wall state are this thread's alone (all arrays have one entry per atom).
                let (g, slot) = unsafe {
                    (
                        Grain { x: x[i], v: v[i], omega: omega[i], radius: radius[i], rmass: rmass[i], f: &mut pf.chunk(i, i + 1)[0], torque: &mut pt.chunk(i, i + 1)[0] },
                        Slot { ncontact: &mut pn.chunk(i, i + 1)[0], walls: &mut pw.chunk(i, i + 1)[0], history: &mut ph.chunk(i, i + 1)[0] },
                    )
                };
                if self.one_atom(g, slot, &mut buf, dt, history_update).is_err() {
                    failed.store(true, std::sync::atomic::Ordering::Relaxed);
                    return;
                }
            }
        });
        if failed.into_inner() {
            return Err(WallError::TooManyContacts);
        }
        Ok(())
    }

    /// `FixWallGranRegion::post_force` for one group atom: its surface contacts (queried into `buf`), the
    /// history bookkeeping, and each contact's force and torque added to the atom.
    fn one_atom(&self, g: Grain, slot: Slot, buf: &mut [Contact; CMAX], dt: f64, history_update: bool) -> Result<(), WallError> {
        let Slot { ncontact, walls, history } = slot;
        let x = g.x;
        if !self.region.matches(&x) {
            return Ok(());
        }
        let nc = self.region.surface(&x, g.radius, buf);
        if nc > self.region.tmax() {
            return Err(WallError::TooManyContacts);
        }
        let contacts = *buf;
        let contacts = &contacts[..nc.min(CMAX)];
        let mut c2r = [0usize; 3];
        if self.model.keeps_history() {
            if nc == 0 {
                *ncontact = 0;
                return Ok(());
            }
            if nc == 1 {
                c2r[0] = 0;
                let iwall = contacts[0].iwall;
                if *ncontact == 0 {
                    *ncontact = 1;
                    walls[0] = iwall;
                    history[0] = [0.0; 3];
                } else if *ncontact > 1 || iwall != walls[0] {
                    update_contacts(ncontact, walls, history, contacts, &mut c2r);
                }
            } else {
                update_contacts(ncontact, walls, history, contacts, &mut c2r);
            }
        }
        let coeffs = ClassicCoeffs { kn: self.kn, kt: self.kt, gamman: self.gamman, gammat: self.gammat, xmu: self.xmu, dampflag: self.gammat != 0.0, limit_damping: self.limit_damping };
        let (v, omega, radius) = (g.v, g.omega, g.radius);
        for (ic, c) in contacts.iter().enumerate() {
            // Static region: the wall velocity is zero (LAMMPS subtracts it all the same).
            let geo = ClassicGeometry {
                del: c.del.into(),
                rsq: c.r * c.r,
                radsum: radius,
                vr: [v[0] - 0.0, v[1] - 0.0, v[2] - 0.0],
                wr: [radius * omega[0], radius * omega[1], radius * omega[2]],
                meff: g.rmass,
                arm: HertzArm::Wall { radius, rwall: 0.0 },
            };
            // LAMMPS fills c2r as slot -> contact but reads it as contact -> slot; for the at most 2 contacts of a
            // cylinder the map is its own inverse, for a block corner (3 faces) it is not. We read it the way
            // LAMMPS does. (Each read slot was written for this atom just above, so c2r need not outlive it.)
            let s = c2r[ic].min(2);
            let mut h = history[s];
            let out = law::classic(self.model, &coeffs, &geo, &mut h, dt, history_update);
            if self.model.keeps_history() {
                history[s] = h;
            }
            for d in 0..3 {
                g.f[d] += out.f[d];
            }
            for d in 0..3 {
                g.torque[d] -= radius * out.tor[d];
            }
        }
        Ok(())
    }
}

/// Below this many atoms near the wall the parallel pass costs more in scheduling than it saves (the small
/// test cylinder has 164 of its 248 atoms near the wall, so `tests/threads.rs` runs the parallel wall).
const PARALLEL_MIN_NEAR: usize = 128;

/// What a wall contact reads of one atom, and its force and torque, to which it adds.
struct Grain<'a> {
    x: Vec3,
    v: Vec3,
    omega: Vec3,
    radius: f64,
    rmass: f64,
    f: &'a mut Vec3,
    torque: &'a mut Vec3,
}

/// One atom's wall state: live contacts, their face ids and shear histories.
struct Slot<'a> {
    ncontact: &'a mut usize,
    walls: &'a mut [usize; 3],
    history: &'a mut [[f64; 3]; 3],
}

/// `FixWallGranRegion::update_contacts`: drop faces no longer touched (last slot copied over), add new ones
/// with zeroed history, and map slots to current contacts.
fn update_contacts(ncontact: &mut usize, walls: &mut [usize; 3], history: &mut [[f64; 3]; 3], contacts: &[Contact], c2r: &mut [usize; 3]) {
    let nc = contacts.len();
    let mut iold = 0;
    while iold < *ncontact {
        let found = contacts.iter().any(|c| c.iwall == walls[iold]);
        if !found {
            let ilast = *ncontact - 1;
            history[iold] = history[ilast];
            walls[iold] = walls[ilast];
            *ncontact -= 1;
        } else {
            iold += 1;
        }
    }
    let nold = *ncontact;
    for (inew, c) in contacts.iter().enumerate().take(nc) {
        match (0..nold).find(|&m| walls[m] == c.iwall) {
            Some(m) => c2r[m] = inew,
            None => {
                let iadd = *ncontact;
                c2r[iadd] = inew;
                history[iadd] = [0.0; 3];
                walls[iadd] = c.iwall;
                *ncontact += 1;
            }
        }
    }
}
