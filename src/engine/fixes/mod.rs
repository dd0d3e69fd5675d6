//! Fixes that act on the dynamics, called in LAMMPS's hook order by `system.rs`.
//! Output fixes (`fix print`) belong to the interpreter, which owns text.

pub mod ave_atom;
pub mod ave_chunk;
pub mod ave_histo;
pub mod ave_time;
pub mod enforce2d;
pub mod deform;
pub mod freeze;
pub mod balance;
pub mod gravity;
pub mod halt;
pub mod group_dynamic;
pub mod move_free;
pub mod move_linear;
pub mod move_origin;
pub mod move_rotate;
pub mod move_variable;
pub mod move_wiggle;
pub mod nve_limit;
pub mod nve_sphere;
pub mod nph_sphere;
pub mod pour;
pub mod sampling;
pub mod setforce;
pub mod values;
pub mod viscous;
pub mod wall_contact;
pub mod wall_gran;
pub mod wall_gran_region;

pub use deform::Deform;
pub use freeze::Freeze;
pub use balance::Balance;
pub use gravity::Gravity;
pub use group_dynamic::GroupDynamic;
pub use move_linear::MoveLinear;
pub use move_rotate::MoveRotate;
pub use move_variable::MoveVariable;
pub use move_wiggle::MoveWiggle;
pub use nve_limit::NveLimit;
pub use nve_sphere::NveSphere;
pub use nph_sphere::NphSphere;
pub use pour::Pour;
pub use setforce::SetForce;
pub use viscous::Viscous;
pub use wall_gran::WallGran;
pub use wall_gran_region::{WallGranRegion, WallModel};

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use move_origin::LateAtom;

/// The hooks of a timestep a fix takes part in: LAMMPS's `Fix::setmask` bits (`FixConst`), called in this order
/// within a step (`Verlet::run`), each in the fixes' definition order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Hooks(u32);

impl Hooks {
    pub const NONE: Hooks = Hooks(0);
    pub const INITIAL_INTEGRATE: Hooks = Hooks(1 << 0);
    pub const POST_INTEGRATE: Hooks = Hooks(1 << 1);
    /// At a re-neighboring step, before the atoms are wrapped and exchanged (where fix pour inserts).
    pub const PRE_EXCHANGE: Hooks = Hooks(1 << 2);
    pub const PRE_NEIGHBOR: Hooks = Hooks(1 << 3);
    pub const POST_FORCE: Hooks = Hooks(1 << 4);
    pub const FINAL_INTEGRATE: Hooks = Hooks(1 << 5);
    pub const END_OF_STEP: Hooks = Hooks(1 << 6);

    pub fn has(self, h: Hooks) -> bool {
        self.0 & h.0 == h.0 && h.0 != 0
    }
}

impl std::ops::BitOr for Hooks {
    type Output = Hooks;
    fn bitor(self, o: Hooks) -> Hooks {
        Hooks(self.0 | o.0)
    }
}

/// The closed set of dynamics fixes this engine implements.
#[derive(Clone, Debug)]
pub enum FixKind {
    NveSphere(NveSphere),
    Gravity(Gravity),
    MoveVariable(MoveVariable),
    MoveLinear(MoveLinear),
    MoveWiggle(MoveWiggle),
    MoveRotate(MoveRotate),
    WallGranRegion(WallGranRegion),
    WallGran(WallGran),
    Viscous(Viscous),
    Pour(Pour),
    /// `group ID dynamic`: LAMMPS's `FixGroup`, named `GROUP_ID`.
    GroupDynamic(GroupDynamic),
    /// `fix enforce2d` (no state: `enforce2d.rs`).
    Enforce2d,
    Deform(Deform),
    /// fix setforce and fix aveforce (`SetForce::average`).
    SetForce(SetForce),
    NveLimit(NveLimit),
    Freeze(Freeze),
    Balance(Balance),
    NphSphere(Box<NphSphere>),
}

impl FixKind {
    /// Whether the fix integrates its atoms' motion (LAMMPS's `time_integrate`): nve/sphere and move.
    pub fn integrates(&self) -> bool {
        matches!(self, FixKind::NveSphere(_) | FixKind::NphSphere(_) | FixKind::MoveVariable(_) | FixKind::MoveLinear(_) | FixKind::MoveWiggle(_) | FixKind::MoveRotate(_) | FixKind::NveLimit(_))
    }

    /// Which hooks the fix takes part in (its LAMMPS class's `setmask`); the system calls a fix at a hook only
    /// when its mask has it.
    pub fn setmask(&self) -> Hooks {
        match self {
            FixKind::NveSphere(_) | FixKind::MoveVariable(_) | FixKind::MoveLinear(_) | FixKind::MoveWiggle(_) | FixKind::MoveRotate(_) | FixKind::NveLimit(_) => Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE,
            FixKind::Gravity(_) | FixKind::WallGranRegion(_) | FixKind::WallGran(_) | FixKind::Viscous(_) | FixKind::Enforce2d | FixKind::SetForce(_) | FixKind::Freeze(_) => Hooks::POST_FORCE,
            FixKind::Pour(_) | FixKind::Balance(_) => Hooks::PRE_EXCHANGE,
            FixKind::GroupDynamic(_) => Hooks::POST_INTEGRATE,
            // Only a fix that may flip the box has a pre_exchange (`force_reneighbor`).
            FixKind::Deform(d) if d.may_flip() => Hooks::END_OF_STEP | Hooks::PRE_EXCHANGE,
            FixKind::Deform(_) => Hooks::END_OF_STEP,
            FixKind::NphSphere(n) if n.flips => Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE | Hooks::PRE_EXCHANGE,
            FixKind::NphSphere(_) => Hooks::INITIAL_INTEGRATE | Hooks::FINAL_INTEGRATE,
        }
    }

    /// Keeps the fix's per-atom state with its atoms when they are reordered or removed (new slot k takes old
    /// slot order[k]): LAMMPS's `Fix::copy_arrays`, called by `Atom::sort` and by `AtomVec::copy` for each atom
    /// that fills a hole. The one place each fix says what it stores per atom; `System::reorder` calls it.
    pub fn permute(&mut self, order: &[usize]) {
        match self {
            FixKind::WallGranRegion(w) => w.permute(order),
            FixKind::WallGran(w) => w.permute(order),
            // The others derive their per-slot data from the atoms (`System::layout_changed`).
            FixKind::NveSphere(_) | FixKind::Gravity(_) | FixKind::MoveVariable(_) | FixKind::MoveLinear(_) | FixKind::MoveWiggle(_) | FixKind::MoveRotate(_) | FixKind::Viscous(_) | FixKind::Pour(_) | FixKind::GroupDynamic(_) | FixKind::Enforce2d | FixKind::Deform(_) | FixKind::SetForce(_) | FixKind::NveLimit(_) | FixKind::Freeze(_) | FixKind::Balance(_) | FixKind::NphSphere(_) => {}
        }
    }

    /// Gives the atoms appended from slot `first` their per-atom state (LAMMPS's `Fix::grow_arrays` and
    /// `Fix::set_arrays`, called through `Modify::create_attribute`): a new atom starts with no wall contact, and
    /// a fix move gives it the origin its motion would have started it from (`move_origin.rs`).
    pub fn grow(&mut self, atoms: &Atoms, domain: &Domain, groupbit: u32, first: usize, step: i64, dt: f64) -> Result<(), LateAtom> {
        match self {
            FixKind::WallGranRegion(w) => w.grow(atoms.len()),
            FixKind::WallGran(w) => w.grow(atoms.len()),
            FixKind::MoveLinear(m) => move_origin::adopt(m, atoms, domain, groupbit, first, step, dt)?,
            FixKind::MoveWiggle(m) => move_origin::adopt(m, atoms, domain, groupbit, first, step, dt)?,
            FixKind::MoveRotate(m) => move_origin::adopt(m, atoms, domain, groupbit, first, step, dt)?,
            FixKind::MoveVariable(m) => move_origin::adopt(m, atoms, domain, groupbit, first, step, dt)?,
            FixKind::NveSphere(_) | FixKind::Gravity(_) | FixKind::Viscous(_) | FixKind::Pour(_) | FixKind::GroupDynamic(_) | FixKind::Enforce2d | FixKind::Deform(_) | FixKind::SetForce(_) | FixKind::NveLimit(_) | FixKind::Freeze(_) | FixKind::Balance(_) | FixKind::NphSphere(_) => {}
        }
        Ok(())
    }

    pub fn style(&self) -> &'static str {
        match self {
            FixKind::NveSphere(_) => "nve/sphere",
            FixKind::Gravity(_) => "gravity",
            FixKind::MoveVariable(_) | FixKind::MoveLinear(_) | FixKind::MoveWiggle(_) | FixKind::MoveRotate(_) => "move",
            FixKind::WallGranRegion(_) => "wall/gran/region",
            FixKind::WallGran(_) => "wall/gran",
            FixKind::Viscous(_) => "viscous",
            FixKind::Pour(_) => "pour",
            FixKind::GroupDynamic(_) => "GROUP",
            FixKind::Enforce2d => "enforce2d",
            FixKind::Deform(_) => "deform",
            FixKind::SetForce(s) if s.average => "aveforce",
            FixKind::SetForce(_) => "setforce",
            FixKind::NveLimit(_) => "nve/limit",
            FixKind::Freeze(_) => "freeze",
            FixKind::Balance(_) => "balance",
            FixKind::NphSphere(_) => "nph/sphere",
        }
    }
}

/// A fix as defined in the deck: its ID, group and behaviour.
#[derive(Clone, Debug)]
pub struct Fix {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub kind: FixKind,
}
