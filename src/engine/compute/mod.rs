//! The computes granular decks measure with (`src/compute_*.cpp`): global scalars and vectors (ke,
//! erotate/sphere, the temperatures, reduce) and per-atom vectors and arrays (ke/atom, property/atom,
//! contact/atom, coord/atom ...). Each value is a sum or a count over the atoms of a group in LAMMPS's
//! operation order, so thermo columns, dumps and `c_ID` in formulas carry LAMMPS's bits for the same state.
//! Nothing here runs unless an output asks for it at that step, as LAMMPS's invoked flags arrange.

pub mod chunk;
pub mod com_chunk;
pub mod local;
pub mod msd;
pub mod per_atom;
pub mod pressure;
pub mod reduce;
pub mod stress_atom;
pub mod temp;

use super::atoms::Atoms;
use super::domain::Domain;
use super::neighbor::PairList;
use super::region::Region;

pub use local::{CutStyle, GhostVelocities, PairCtx, PairLocal, PairProp, PairValue, PropertyLocal};
pub use per_atom::{Coord, Property};
pub use pressure::Pressure;
pub use stress_atom::StressAtom;
pub use reduce::{Reduce, ReduceInput, ReduceMode};
pub use temp::{Temp, TempStyle};

/// A per-atom attribute `compute reduce` reads directly (x y z vx vy vz fx fy fz).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomAttr {
    X(usize),
    V(usize),
    F(usize),
}

impl AtomAttr {
    pub fn from_name(s: &str) -> Option<AtomAttr> {
        Some(match s {
            "x" => AtomAttr::X(0),
            "y" => AtomAttr::X(1),
            "z" => AtomAttr::X(2),
            "vx" => AtomAttr::V(0),
            "vy" => AtomAttr::V(1),
            "vz" => AtomAttr::V(2),
            "fx" => AtomAttr::F(0),
            "fy" => AtomAttr::F(1),
            "fz" => AtomAttr::F(2),
            _ => return None,
        })
    }

    pub fn value(&self, atoms: &Atoms, i: usize) -> f64 {
        match *self {
            AtomAttr::X(k) => atoms.x[i][k],
            AtomAttr::V(k) => atoms.v[i][k],
            AtomAttr::F(k) => atoms.f[i][k],
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ComputeKind {
    /// Translational kinetic energy, 1/2 Σ m v².
    Ke,
    /// Rotational kinetic energy of spheres, 1/2 Σ (2/5) m r² ω².
    ErotateSphere,
    /// temp, temp/sphere, temp/region: a scalar temperature and the 6-vector of the kinetic energy tensor.
    Temp(Temp),
    /// ke/atom, erotate/sphere/atom, pe/atom, property/atom, contact/atom, coord/atom.
    KeAtom,
    ErotateSphereAtom,
    /// Granular pairs and walls tally no energy, so every atom's is 0 (as LAMMPS gives).
    PeAtom,
    PropertyAtom(Vec<Property>),
    ContactAtom,
    CoordAtom(Coord),
    /// reduce and reduce/region: a scalar for one input, a vector for several.
    Reduce(Reduce),
    /// pressure: a scalar and the 6-vector of the pressure tensor.
    Pressure(Pressure),
    /// stress/atom: six per-atom columns, each atom's stress times volume.
    StressAtom(StressAtom),
    /// pair/local and property/local: a row per listed pair.
    PairLocal(PairLocal),
    PropertyLocal(PropertyLocal),
    /// chunk/atom: a per-atom vector of chunk numbers, and Nchunk as its scalar.
    ChunkAtom(chunk::ChunkAtom),
    /// msd: the 4-vector of mean squared displacements.
    Msd(msd::Msd),
    /// com/chunk: a global array, a row (x, y, z) per chunk.
    ComChunk(com_chunk::ComChunk),
}

#[derive(Clone, Debug)]
pub struct Compute {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub kind: ComputeKind,
}

/// What a compute produces, as LAMMPS's `scalar_flag`, `size_vector`, `peratom_flag` and `size_peratom_cols`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    pub scalar: bool,
    /// Length of the global vector (0: none).
    pub vector: usize,
    /// Per-atom columns: `None` no per-atom output, `Some(0)` a per-atom vector, `Some(n)` an n-column array.
    pub peratom: Option<usize>,
    /// Local columns, as `peratom` (`local_flag`, `size_local_cols`).
    pub local: Option<usize>,
    /// Columns of a global array whose rows vary with the step (`array_flag`, `size_array_cols`,
    /// `size_array_rows_variable`); 0: none.
    pub array: usize,
}

/// What the computes read besides the atoms: the box, the regions, the pair list (contact/atom reads it as
/// LAMMPS's occasional half "size" list, which holds every pair in contact), the dimension and units.
pub struct Ctx<'a> {
    pub atoms: &'a Atoms,
    pub domain: &'a Domain,
    pub regions: &'a [Region],
    pub list: &'a PairList,
    pub dimension: usize,
    pub boltz: f64,
    /// `force->mvv2e`: 1 in the unit styles sablier runs (lj, si).
    pub mvv2e: f64,
    /// The pair style's per-atom virial as last tallied (`Pair::vatom`, owned atoms after the ghosts' sums), and
    /// the step that tallied it; empty before any.
    pub virial_atom: (&'a [[f64; 6]], Option<i64>),
    pub step: i64,
}

/// A compute's failure at the moment it is invoked, in LAMMPS's words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ComputeError(pub String);

pub(crate) fn region<'a>(ctx: &Ctx<'a>, id: &str, what: &str) -> Result<&'a Region, ComputeError> {
    ctx.regions.iter().find(|r| r.id == id).ok_or_else(|| ComputeError(format!("Region ID for compute {} does not exist", what)))
}

impl Compute {
    pub fn shape(&self) -> Shape {
        let cols = |n: usize| Some(if n == 1 { 0 } else { n });
        let local = match &self.kind {
            ComputeKind::PairLocal(p) => cols(p.values.len()),
            ComputeKind::PropertyLocal(p) => cols(p.values.len()),
            _ => None,
        };
        let (scalar, vector, peratom) = match &self.kind {
            ComputeKind::Ke | ComputeKind::ErotateSphere => (true, 0, None),
            ComputeKind::Temp(_) => (true, 6, None),
            ComputeKind::KeAtom | ComputeKind::ErotateSphereAtom | ComputeKind::PeAtom | ComputeKind::ContactAtom => (false, 0, Some(0)),
            ComputeKind::PropertyAtom(p) => (false, 0, Some(if p.len() == 1 { 0 } else { p.len() })),
            ComputeKind::CoordAtom(c) => (false, 0, Some(if c.ranges.len() == 1 { 0 } else { c.ranges.len() })),
            ComputeKind::Reduce(r) => (r.inputs.len() == 1, if r.inputs.len() == 1 { 0 } else { r.inputs.len() }, None),
            ComputeKind::Pressure(_) => (true, 6, None),
            ComputeKind::StressAtom(_) => (false, 0, Some(6)),
            ComputeKind::PairLocal(_) | ComputeKind::PropertyLocal(_) => (false, 0, None),
            ComputeKind::ChunkAtom(_) => (true, 0, Some(0)),
            ComputeKind::Msd(_) => (false, 4, None),
            ComputeKind::ComChunk(_) => (false, 0, None),
        };
        let array = if matches!(self.kind, ComputeKind::ComChunk(_)) { 3 } else { 0 };
        Shape { scalar, vector, peratom, local, array }
    }

    /// Whether thermo output divides the scalar by the atom count under `thermo_modify norm yes` (`extscalar`).
    pub fn extensive(&self) -> bool {
        match &self.kind {
            ComputeKind::Ke | ComputeKind::ErotateSphere => true,
            ComputeKind::Reduce(r) => r.mode.extensive(),
            _ => false,
        }
    }

    /// `extvector`: the temperatures' energy tensors are extensive, a reduce's sums are.
    pub fn extensive_vector(&self) -> bool {
        match &self.kind {
            ComputeKind::Temp(_) => true,
            ComputeKind::Reduce(r) => r.mode.extensive(),
            _ => false,
        }
    }

    /// Whether this compute is a temperature (`tempflag`), which thermo_modify temp and a bias need.
    pub fn temperature(&self) -> Option<&Temp> {
        match &self.kind {
            ComputeKind::Temp(t) => Some(t),
            _ => None,
        }
    }

    /// The global scalar of the computes that need only the atoms (ke, erotate/sphere); the temperatures and
    /// reduce go through their own functions, which need more.
    pub fn simple_scalar(&self, atoms: &Atoms, mvv2e: f64) -> Option<f64> {
        let sel = |i: usize| atoms.mask[i] & self.groupbit != 0;
        let n = atoms.len();
        match &self.kind {
            ComputeKind::Ke => {
                let mut ke = 0.0;
                for i in (0..n).filter(|&i| sel(i)) {
                    let v = &atoms.v[i];
                    ke += atoms.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                }
                Some(ke * (0.5 * mvv2e))
            }
            ComputeKind::ErotateSphere => {
                let mut e = 0.0;
                for i in (0..n).filter(|&i| sel(i)) {
                    let w = &atoms.omega[i];
                    e += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * atoms.radius[i] * atoms.radius[i] * atoms.rmass[i];
                }
                Some(e * (0.5 * mvv2e * 0.4))
            }
            _ => None,
        }
    }

    /// The per-atom columns of the computes that read only the state (not other computes or variables):
    /// `cols` vectors of one value per atom, 0 outside the group. `None` for the other kinds.
    pub fn peratom(&self, ctx: &Ctx) -> Option<Vec<Vec<f64>>> {
        per_atom::columns(self, ctx)
    }
}
