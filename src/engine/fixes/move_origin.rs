//! What every `fix move` style remembers from the moment it was defined (`FixMove::FixMove` in
//! `src/fix_move.cpp`): the unwrapped position of each group atom, kept by atom tag so it survives
//! re-sorting and lost atoms, and the timestep of creation (`time_origin`). Atoms created later get the
//! position their style's motion would have started them from (`FixMove::set_arrays`, `adopt`).

use rustc_hash::FxHashMap as HashMap;

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::Vec3;

#[derive(Clone, Debug, Default)]
pub struct MoveOrigin {
    /// By tag, for the atoms in the group when the fix was defined or when they were created.
    xoriginal: HashMap<i64, Vec3>,
    /// Step at which the fix was defined; `linear` and `wiggle` measure their time from it.
    pub time_origin: i64,
    /// `xoriginal` by storage slot for the current atom order (`x0` of every slot), refreshed by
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
        self.by_slot.clear();
        let xoriginal = &self.xoriginal;
        self.by_slot.extend(atoms.tag.iter().map(|&t| origin_of(xoriginal, t)));
        self.members.clear();
        self.members.extend((0..atoms.len()).filter(|&i| atoms.mask[i] & groupbit != 0).map(|i| i as u32));
    }

    /// The group's atoms by slot when `index` ran for these atoms, else None (test every atom's mask).
    pub fn members(&self, natoms: usize) -> Option<&[u32]> {
        (self.by_slot.len() == natoms).then_some(&self.members[..])
    }

    /// LAMMPS's `FixMove::set_arrays` for the atoms appended from slot `first` (create_atoms, fix pour): a new
    /// group atom created at the fix's own step keeps its unwrapped position; one created later is taken back
    /// along the motion to where it would have been at `time_origin` (`back(x, unwrapped x, elapsed time)`), so it
    /// moves in step with the others. A new atom outside the group gets no origin (LAMMPS stores 0 0 0: see
    /// `x0`). `back` gives None for `fix move variable`, which cannot take atoms after its step.
    #[allow(clippy::too_many_arguments)]
    fn adopt(&mut self, atoms: &Atoms, domain: &Domain, groupbit: u32, first: usize, step: i64, dt: f64, back: impl Fn(&Vec3, Vec3, f64) -> Option<Vec3>) -> Result<(), LateAtom> {
        let delta = self.elapsed(step, dt);
        for i in first..atoms.len() {
            if atoms.mask[i] & groupbit == 0 {
                // A tag freed by delete_atoms may come back: its old origin must not.
                self.xoriginal.remove(&atoms.tag[i]);
                continue;
            }
            let unwrapped = domain.unmap(&atoms.x[i], &atoms.image[i]);
            let x0 = if step == self.time_origin { unwrapped } else { back(&atoms.x[i], unwrapped, delta).ok_or(LateAtom)? };
            self.xoriginal.insert(atoms.tag[i], x0);
        }
        Ok(())
    }

    /// The creation position of atom `tag`. An atom without one was outside the group when the fix was
    /// defined or when it was created, and joined it later (`group`): LAMMPS's `xoriginal` holds 0 0 0 for it,
    /// so it jumps to the motion of an atom that started at the origin; we reproduce that on purpose.
    pub fn x0(&self, tag: i64) -> Vec3 {
        origin_of(&self.xoriginal, tag)
    }

    /// The creation position of the group atom in slot `i`: from the slot index when it matches the atoms
    /// (`index` ran since their order last changed), else by tag.
    #[inline]
    pub fn x0_at(&self, atoms: &Atoms, i: usize) -> Vec3 {
        self.slots(&atoms.tag).get(i)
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

/// `MoveOrigin::x0`'s rule, for the loops that hold the map alone.
fn origin_of(xoriginal: &HashMap<i64, Vec3>, tag: i64) -> Vec3 {
    xoriginal.get(&tag).copied().unwrap_or_else(Vec3::zeros)
}

/// `MoveOrigin::x0_at` for one set of atoms: by slot when the index matches them, else by tag.
pub struct Slots<'a> {
    origin: &'a MoveOrigin,
    by_slot: bool,
    tag: &'a [i64],
}

impl Slots<'_> {
    #[inline]
    pub fn get(&self, i: usize) -> Vec3 {
        if self.by_slot {
            self.origin.by_slot[i]
        } else {
            self.origin.x0(self.tag[i])
        }
    }
}

/// `fix move variable` was given an atom after its creation step ("Cannot add atoms to fix move variable").
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("Cannot add atoms to fix move variable")]
pub struct LateAtom;

/// A `fix move` style, as the atoms appended after its creation see it.
pub trait Backtrack {
    fn origin_mut(&mut self) -> &mut MoveOrigin;
    /// Where an atom now at `x` (`unwrapped` through its image) would have started for the motion to bring it
    /// here after `delta`; None when the style cannot say (`variable`).
    fn back_to_origin(&self, x: &Vec3, unwrapped: Vec3, delta: f64) -> Option<Vec3>;
}

/// `MoveOrigin::adopt` for the fix `m`: the origins are set aside while `m`'s motion takes the atoms back.
pub fn adopt<M: Backtrack>(m: &mut M, atoms: &Atoms, domain: &Domain, groupbit: u32, first: usize, step: i64, dt: f64) -> Result<(), LateAtom> {
    let mut origin = std::mem::take(m.origin_mut());
    let adopted = origin.adopt(atoms, domain, groupbit, first, step, dt, |x, u, t| m.back_to_origin(x, u, t));
    *m.origin_mut() = origin;
    adopted
}
