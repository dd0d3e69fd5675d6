//! `fix wall/gran/region` (`src/GRANULAR/fix_wall_gran_region.cpp`): a region's surfaces push on particles whose
//! centre matches the region (inside for `side in`, outside for `side out`, anywhere with open faces; see
//! `Region::surface`), with per-particle, per-face history, the surface's curvature for the Hertzian laws and, for a
//! moving region, its velocity at the contact. The law is the walls' (`wall_contact`). Operation order follows
//! LAMMPS so single contacts agree bit for bit.

use super::wall_contact::{Grain as LawGrain, WallHistory, WallLaw, WallPoint};
use crate::engine::atoms::Atoms;
use crate::engine::region::{Contact, Region, Scratch};
use crate::engine::Vec3;

/// The classic laws, by name (`hooke`, `hooke/history`, `hertz/history`).
pub use crate::engine::contact::law::Classic as WallModel;

#[derive(Clone, Debug)]
pub struct WallGranRegion {
    pub law: WallLaw,
    pub region: Region,
    /// Most contacts of one atom: the region's `tmax` when the fix was defined (LAMMPS sizes its arrays then).
    tmax: usize,
    /// Per atom (storage order): number of live contacts; per atom and slot (`tmax` slots each): face ids and
    /// histories.
    ncontact: Vec<usize>,
    walls: Vec<usize>,
    history: Vec<WallHistory>,
    /// `Region::contact` of the region and its parts: written by each surface query and kept between them.
    scratch: Scratch,
    /// The atoms that can reach the wall before the next neighbor build, in storage order (`cull`); `None`:
    /// every atom is tested at every step, as LAMMPS does.
    near: Option<Vec<u32>>,
    /// When the neighbor list's own check does not bound how far atoms move between builds (`delay`, `every`,
    /// `check no`): the largest displacement the cull allowed and the positions it was made from, checked at each
    /// step (`Reach::Tracked`).
    tracked: Option<(f64, Vec<Vec3>)>,
}

/// How far an atom may move between two culls of the wall's atoms (`WallGranRegion::cull`).
#[derive(Clone, Copy, Debug)]
pub enum Reach {
    /// The neighbor list is checked at every step and rebuilt when an atom has moved half the skin: this is that
    /// bound, which nothing else need check.
    Bounded(f64),
    /// The same distance, which the wall checks itself at each step, culling again from where the atoms are once
    /// one has moved farther.
    Tracked(f64),
}

/// Culled atoms per task of the parallel wall pass: small enough to even out the threads, large enough that taking
/// a task (one atomic increment) costs nothing next to it.
const WALL_CHUNK: usize = 64;

/// Per-atom contact counts, and per atom and slot the face ids and histories, borrowed for a restart file, with
/// the number of slots per atom.
pub type WallSlots<'a> = (usize, &'a [usize], &'a [usize], &'a [WallHistory]);

#[derive(Debug, thiserror::Error)]
pub enum WallError {
    #[error("Too many wall/gran/region contacts for one particle")]
    TooManyContacts,
}

impl WallGranRegion {
    pub fn new(law: WallLaw, region: Region, natoms: usize) -> Self {
        let tmax = region.tmax();
        let scratch = region.scratch();
        WallGranRegion { law, region, tmax, ncontact: vec![0; natoms], walls: vec![0; natoms * tmax], history: vec![[0.0; 9]; natoms * tmax], scratch, near: None, tracked: None }
    }

    /// New atoms (create_atoms after the fix) start with no wall contact.
    pub fn grow(&mut self, natoms: usize) {
        // The cull knows only the atoms it saw: every atom is tested until the next build culls again.
        self.forget_cull();
        self.ncontact.resize(natoms, 0);
        self.walls.resize(natoms * self.tmax, 0);
        self.history.resize(natoms * self.tmax, [0.0; 9]);
    }

    /// `FixWallGranRegion::init` at each run: the region as the deck now defines it (`Region::refresh`; an error
    /// names a region that no longer exists) and the law's per-run conversion. Returns LAMMPS's warning when the
    /// region changed style or parts, whose motion then starts afresh.
    pub fn init(&mut self, table: &[Region]) -> Result<Option<String>, String> {
        self.law.init();
        let before = (self.region.style(), self.region.parts());
        self.region.refresh(table)?;
        self.scratch = self.region.scratch();
        self.forget_cull();
        if before != (self.region.style(), self.region.parts()) {
            self.region.reset_velocity();
            return Ok(Some(format!("Region properties for region {} changed between runs, resetting its motion", self.region.id)));
        }
        Ok(None)
    }

    /// After a neighbor build: keeps the group atoms that may touch the wall before the next build, given
    /// that none moves more than `reach` until then (half the skin: `Reach::Bounded` when the list is checked at
    /// every step, else `Reach::Tracked`, checked by `post_force`). An atom is left out when it is inside the region and farther than its radius
    /// plus `reach` from every face; LAMMPS finds no contact for it at any step until the next build (each
    /// face's distance changes by at most the atom's displacement) and so clears its contact count, which is
    /// done here once. Only for regions that stay still or turn onto themselves (`turns_in_place`): any other
    /// moving region can come to any atom. With open faces the contact buffer carries slots from one atom's query
    /// to the next (`Region::surface`): an atom is then left out only when no face of any part, from either side,
    /// comes within its reach (`far_from_every_face`), so the kept atoms' queries see the buffers LAMMPS's do, and
    /// they run in storage order through the one buffer (never in parallel).
    pub fn cull(&mut self, atoms: &Atoms, groupbit: u32, reach: Reach) {
        self.forget_cull();
        if self.region.dynamic() && !self.region.turns_in_place() {
            return;
        }
        let reach = match reach {
            Reach::Bounded(r) => r,
            Reach::Tracked(r) => {
                self.tracked = Some((r, atoms.x.clone()));
                r
            }
        };
        // A little beyond the displacement bound, against rounding in the distances.
        let reach = reach * (1.0 + 1e-6);
        let mut near = Vec::new();
        let mut s = self.region.scratch();
        let carries = self.region.carries_slots();
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let x = atoms.x[i];
            let cutoff = self.law.reach(atoms.radius[i]) + reach;
            if carries {
                // A point far from every face cannot start or stop matching before the next build (that needs a
                // face crossed); LAMMPS clears the count of a matching one and leaves a non-matching one's.
                if !self.region.far_from_every_face(&x, cutoff, &mut s) {
                    near.push(i as u32);
                } else if self.region.matches(&x) {
                    self.ncontact[i] = 0;
                }
            } else if self.region.match_surface(&x, cutoff, &mut s) != Some(0) {
                near.push(i as u32);
            } else {
                self.ncontact[i] = 0;
            }
        }
        self.near = Some(near);
    }

    /// Drops the cull (its atom indices and positions), so every atom is tested until the next one.
    fn forget_cull(&mut self) {
        self.near = None;
        self.tracked = None;
    }

    /// Keeps per-atom history aligned with the atoms after a reorder or removal.
    pub fn permute(&mut self, order: &[usize]) {
        self.forget_cull();
        let t = self.tmax;
        self.ncontact = order.iter().map(|&i| self.ncontact[i]).collect();
        self.walls = order.iter().flat_map(|&i| self.walls[i * t..(i + 1) * t].iter().copied()).collect();
        self.history = order.iter().flat_map(|&i| self.history[i * t..(i + 1) * t].iter().copied()).collect();
    }

    /// Per-atom contact history (contact count, face ids, histories), for restart files
    /// (`FixWallGran::pack_restart`).
    pub fn history_state(&self) -> WallSlots<'_> {
        (self.tmax, &self.ncontact, &self.walls, &self.history)
    }

    /// Puts back what `history_state` returned (`FixWallGran::unpack_restart`); false when it does not fit this
    /// fix (other slot count or atoms).
    pub fn restore_history(&mut self, tmax: usize, ncontact: Vec<usize>, walls: Vec<usize>, history: Vec<WallHistory>) -> bool {
        let n = ncontact.len();
        if tmax != self.tmax || walls.len() != n * tmax || history.len() != n * tmax || ncontact.iter().any(|&c| c > tmax) {
            return false;
        }
        self.ncontact = ncontact;
        self.walls = walls;
        self.history = history;
        true
    }

    /// The equal-style variables a moving region reads at every step (empty for a still one).
    pub fn motion_variables(&self) -> Vec<String> {
        let mut v = Vec::new();
        self.region.motion_variables(&mut v);
        v
    }

    /// `FixWallGranRegion::post_force` at `step`: a moving region's velocity first (its pose was set for this step
    /// by the caller, `Region::set_pose`), then each group atom's contacts.
    pub fn post_force(&mut self, atoms: &mut Atoms, groupbit: u32, dt: f64, step: i64, history_update: bool) -> Result<(), WallError> {
        if self.region.dynamic() {
            self.region.set_velocity(step, dt);
        }
        if let Some((reach, from)) = &self.tracked {
            let limit = reach * reach;
            let moved = |i: usize| {
                let d = atoms.x[i] - from[i];
                atoms.mask[i] & groupbit != 0 && d.norm_squared() > limit
            };
            if (0..atoms.len()).any(moved) {
                let reach = Reach::Tracked(*reach);
                self.cull(atoms, groupbit, reach);
            }
        }
        let near = self.near.take();
        // The per-atom state leaves `self` for the loop, which reads the law and the region from it.
        let mut state = (std::mem::take(&mut self.ncontact), std::mem::take(&mut self.walls), std::mem::take(&mut self.history));
        let result = match near.as_deref() {
            // Culled atoms of a closed region: each atom's query writes the contact slots it reads, so threads
            // may each have their own buffer (`cull`).
            Some(near) if near.len() >= PARALLEL_MIN_NEAR && crate::engine::pool::pool().threads() > 1 && !self.region.carries_slots() => self.post_force_parallel(atoms, groupbit, dt, history_update, near, &mut state),
            _ => {
                let mut scratch = std::mem::replace(&mut self.scratch, Scratch::empty());
                let n = atoms.len();
                let t = self.tmax;
                let Atoms { x, v, omega, radius, rmass, mask, f, torque, .. } = atoms;
                let (ncontact, walls, history) = (&mut state.0, &mut state.1, &mut state.2);
                let mut each = |i: usize| {
                    if mask[i] & groupbit == 0 {
                        return Ok(());
                    }
                    let g = Grain { x: x[i], v: v[i], omega: omega[i], radius: radius[i], rmass: rmass[i], f: &mut f[i], torque: &mut torque[i] };
                    let slot = Slot { ncontact: &mut ncontact[i], walls: &mut walls[i * t..(i + 1) * t], history: &mut history[i * t..(i + 1) * t] };
                    self.one_atom(g, slot, &mut scratch, dt, history_update)
                };
                // In storage order, stopping at the first error, as LAMMPS's loop does.
                let result = match near.as_deref() {
                    Some(near) => near.iter().try_for_each(|&i| each(i as usize)),
                    None => (0..n).try_for_each(each),
                };
                self.scratch = scratch;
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
    fn post_force_parallel(&self, atoms: &mut Atoms, groupbit: u32, dt: f64, history_update: bool, near: &[u32], state: &mut (Vec<usize>, Vec<usize>, Vec<WallHistory>)) -> Result<(), WallError> {
        use crate::engine::pool::{pool, SharedMut};
        let t = self.tmax;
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
            let mut scratch = self.region.scratch();
            for &i in &near[c * WALL_CHUNK..((c + 1) * WALL_CHUNK).min(near.len())] {
                let i = i as usize;
                if mask[i] & groupbit == 0 {
                    continue;
                }
                // SAFETY: every atom appears once in `near` and the threads take disjoint parts of it, so atom i's
                // force, torque and wall state are this thread's alone (all arrays have one entry, or `tmax`
                // consecutive slots, per atom).
                let (g, slot) = unsafe {
                    (
                        Grain { x: x[i], v: v[i], omega: omega[i], radius: radius[i], rmass: rmass[i], f: &mut pf.chunk(i, i + 1)[0], torque: &mut pt.chunk(i, i + 1)[0] },
                        Slot { ncontact: &mut pn.chunk(i, i + 1)[0], walls: pw.chunk(i * t, (i + 1) * t), history: ph.chunk(i * t, (i + 1) * t) },
                    )
                };
                if self.one_atom(g, slot, &mut scratch, dt, history_update).is_err() {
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

    /// `FixWallGranRegion::post_force` for one group atom: its surface contacts (queried into `scratch`), the
    /// history bookkeeping, and each contact's force and torque added to the atom.
    fn one_atom(&self, g: Grain, slot: Slot, scratch: &mut Scratch, dt: f64, history_update: bool) -> Result<(), WallError> {
        let Slot { ncontact, walls, history } = slot;
        let x = g.x;
        let Some(nc) = self.region.match_surface(&x, self.law.reach(g.radius), scratch) else { return Ok(()) };
        if nc > self.tmax {
            return Err(WallError::TooManyContacts);
        }
        let contacts = &scratch.c[..nc];
        let mut c2r = [0usize; TMAX_MAX];
        if self.law.keeps_history() {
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
                    history[0] = [0.0; 9];
                } else if *ncontact > 1 || iwall != walls[0] {
                    update_contacts(ncontact, walls, history, contacts, &mut c2r);
                }
            } else {
                update_contacts(ncontact, walls, history, contacts, &mut c2r);
            }
        }
        let dynamic = self.region.dynamic();
        let jkr = self.law.jkr();
        let radius = g.radius;
        for (ic, c) in contacts.iter().enumerate() {
            // LAMMPS fills c2r as slot -> contact but reads it as contact -> slot; for the at most 2 contacts of a
            // cylinder the map is its own inverse, for a block corner (3 faces) it is not. We read it the way
            // LAMMPS does. (Each read slot was written for this atom just above, so c2r need not outlive it.)
            let s = c2r[ic].min(self.tmax - 1);
            let rsq = c.r * c.r;
            // JKR: a grain not yet touching meets the wall at its radius; LAMMPS then clears the first slot's
            // history, whichever slot this contact has (reproduced).
            if jkr && history[s][0] == 0.0 && rsq > radius * radius {
                history[0] = [0.0; 9];
                continue;
            }
            // A still region's velocity is zero (LAMMPS subtracts it all the same).
            let vwall = if dynamic { self.region.velocity_contact(&x, c) } else { [0.0; 3] };
            let p = WallPoint { del: c.del.into(), rsq, rwall: c.radius, vwall };
            let mut h = history[s];
            let lg = LawGrain { v: g.v, omega: g.omega, radius, meff: g.rmass, f: &mut *g.f, torque: &mut *g.torque };
            self.law.touch(&p, lg, &mut h, dt, history_update);
            if self.law.keeps_history() {
                history[s] = h;
            }
        }
        Ok(())
    }
}

/// The most slots an atom can have: a union or intersection of a few regions (the mixer's blades in a cylinder need
/// 4); `fix wall/gran/region` refuses regions with more.
pub const TMAX_MAX: usize = 12;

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
    walls: &'a mut [usize],
    history: &'a mut [WallHistory],
}

/// `FixWallGranRegion::update_contacts`: drop faces no longer touched (last slot copied over), add new ones
/// with zeroed history, and map slots to current contacts.
fn update_contacts(ncontact: &mut usize, walls: &mut [usize], history: &mut [WallHistory], contacts: &[Contact], c2r: &mut [usize; TMAX_MAX]) {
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
                history[iadd] = [0.0; 9];
                walls[iadd] = c.iwall;
                *ncontact += 1;
            }
        }
    }
}
