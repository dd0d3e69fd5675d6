//! What every `fix move` style remembers from the moment it was defined (`FixMove::FixMove` in
//! `src/fix_move.cpp`): the unwrapped position of each group atom, kept by atom tag so it survives
//! re-sorting and lost atoms, and the timestep of creation (`time_origin`).

use rustc_hash::FxHashMap as HashMap;

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug)]
pub struct MoveOrigin {
    xoriginal: HashMap<i64, Vec3>,
    /// Step at which the fix was defined; `linear` and `wiggle` measure their time from it.
    pub time_origin: i64,
    /// `xoriginal` by storage slot for the current atom order (NaN for atoms outside the group), refreshed by
    /// `index` whenever the order changes; a hash lookup per group atom and step was 4.5 % of a tap step (perf).
    by_slot: Vec<Vec3>,
    /// The slots of the group's atoms, refreshed with `by_slot`: the loops visit these instead of testing the
    /// mask of every atom (most atoms are grains, the moving group is the base).
    members: Vec<u32>,
}

impl MoveOrigin {
    pub fn capture(atoms: &Atoms, domain: &Domain, groupbit: u32, step: i64) -> MoveOrigin {
        let mut xoriginal = HashMap::default();
        for i in 0..atoms.len() {
            if atoms.mask[i] & groupbit != 0 {
                xoriginal.insert(atoms.tag[i], domain.unmap(&atoms.x[i], &atoms.image[i]));
            }
        }
        MoveOrigin { xoriginal, time_origin: step, by_slot: Vec::new(), members: Vec::new() }
    }

    /// Re-reads the origins into storage order, for atoms whose order or number has changed (run setup, sort,
    /// lost atoms).
    pub fn index(&mut self, atoms: &Atoms, groupbit: u32) {
        let missing = Vec3::repeat(f64::NAN);
        self.by_slot.clear();
        self.by_slot.extend(atoms.tag.iter().map(|t| self.xoriginal.get(t).copied().unwrap_or(missing)));
        self.members.clear();
        self.members.extend((0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0).map(|i| i as u32));
    }

    /// The group's atoms by slot when `index` ran for these atoms, else None (test every atom's mask).
    pub fn members(&self, natoms: usize) -> Option<&[u32]> {
        (self.by_slot.len() == natoms).then_some(&self.members[..])
    }

    /// The creation position of atom `tag`. Group membership is fixed and atoms are never created
    /// during a run, so a group atom always has one; `fallback` only keeps this total.
    pub fn x0(&self, tag: i64, fallback: Vec3) -> Vec3 {
        self.xoriginal.get(&tag).copied().unwrap_or(fallback)
    }

    /// The creation position of the group atom in slot `i`: from the slot index when it matches the atoms
    /// (`index` ran since their order last changed), else by tag.
    #[inline]
    pub fn x0_at(&self, atoms: &Atoms, i: usize, fallback: Vec3) -> Vec3 {
        self.slots(&atoms.tag).get(i, fallback)
    }

    /// The origins of the atoms with these tags (in storage order) by slot, for loops that no longer hold the
    /// atoms whole.
    pub fn slots<'a>(&'a self, tag: &'a [i64]) -> Slots<'a> {
        Slots { origin: self, by_slot: self.by_slot.len() == tag.len(), tag }
    }

    /// `delta` of `FixMove::initial_integrate`: elapsed time since creation, with the current dt
    /// for every step (LAMMPS multiplies the step difference by today's dt).
    pub fn elapsed(&self, step: i64, dt: f64) -> f64 {
        (step - self.time_origin) as f64 * dt
    }

    /// The stored positions sorted by tag, for restart files (`FixMove::pack_restart`).
    pub fn entries(&self) -> Vec<(i64, Vec3)> {
        let mut v: Vec<(i64, Vec3)> = self.xoriginal.iter().map(|(&t, &x)| (t, x)).collect();
        v.sort_by_key(|e| e.0);
        v
    }

    /// An origin read back from a restart file (`FixMove::restart` + `unpack_restart`).
    pub fn from_entries(entries: Vec<(i64, Vec3)>, time_origin: i64) -> MoveOrigin {
        MoveOrigin { xoriginal: entries.into_iter().collect(), time_origin, by_slot: Vec::new(), members: Vec::new() }
    }
}

/// `MoveOrigin::x0_at` for one set of atoms: by slot when the index matches them, else by tag.
pub struct Slots<'a> {
    origin: &'a MoveOrigin,
    by_slot: bool,
    tag: &'a [i64],
}

impl Slots<'_> {
    #[inline]
    pub fn get(&self, i: usize, fallback: Vec3) -> Vec3 {
        if self.by_slot {
            let o = self.origin.by_slot[i];
            // An atom without a stored origin (NaN) takes the fallback, as in `x0`.
            if o[0].is_nan() {
                fallback
            } else {
                o
            }
        } else {
            self.origin.x0(self.tag[i], fallback)
        }
    }
}
