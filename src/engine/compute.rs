//! Global scalar computes the fill decks print and test (`compute_ke.cpp`, `compute_erotate_sphere.cpp`,
//! `compute_reduce.cpp`): each is a sum over the atoms of a group, in LAMMPS's operation order, so thermo
//! columns and `c_ID` in formulas carry LAMMPS's bits for the same state.

use super::atoms::Atoms;

/// A per-atom attribute `compute reduce` can reduce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtomAttr {
    X(usize),
    V(usize),
    F(usize),
    Radius,
    Mass,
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

    fn value(&self, atoms: &Atoms, i: usize) -> f64 {
        match *self {
            AtomAttr::X(k) => atoms.x[i][k],
            AtomAttr::V(k) => atoms.v[i][k],
            AtomAttr::F(k) => atoms.f[i][k],
            AtomAttr::Radius => atoms.radius[i],
            AtomAttr::Mass => atoms.rmass[i],
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceMode {
    Sum,
    SumSq,
    Min,
    Max,
    Ave,
    AveSq,
}

impl ReduceMode {
    pub fn from_name(s: &str) -> Option<ReduceMode> {
        Some(match s {
            "sum" => ReduceMode::Sum,
            "sumsq" => ReduceMode::SumSq,
            "min" => ReduceMode::Min,
            "max" => ReduceMode::Max,
            "ave" => ReduceMode::Ave,
            "avesq" => ReduceMode::AveSq,
            _ => return None,
        })
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum ComputeKind {
    /// Translational kinetic energy, 1/2 Σ m v².
    Ke,
    /// Rotational kinetic energy of spheres, 1/2 Σ (2/5) m r² ω².
    ErotateSphere,
    /// One attribute reduced over the group (a scalar; LAMMPS gives a vector for several inputs).
    Reduce { mode: ReduceMode, attr: AtomAttr },
}

#[derive(Clone, Debug)]
pub struct Compute {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub kind: ComputeKind,
}

impl Compute {
    /// Whether thermo output divides the value by the atom count under `thermo_modify norm yes`.
    pub fn extensive(&self) -> bool {
        match &self.kind {
            ComputeKind::Ke | ComputeKind::ErotateSphere => true,
            ComputeKind::Reduce { mode, .. } => matches!(mode, ReduceMode::Sum | ReduceMode::SumSq),
        }
    }

    /// The global scalar. `mvv2e` is 1 in the si and lj unit styles.
    pub fn scalar(&self, atoms: &Atoms, mvv2e: f64) -> f64 {
        let sel = |i: usize| atoms.mask[i] & self.groupbit != 0;
        let n = atoms.len();
        match &self.kind {
            ComputeKind::Ke => {
                let mut ke = 0.0;
                for i in (0..n).filter(|&i| sel(i)) {
                    let v = &atoms.v[i];
                    ke += atoms.rmass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                }
                ke * (0.5 * mvv2e)
            }
            ComputeKind::ErotateSphere => {
                let mut e = 0.0;
                for i in (0..n).filter(|&i| sel(i)) {
                    let w = &atoms.omega[i];
                    e += (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * atoms.radius[i] * atoms.radius[i] * atoms.rmass[i];
                }
                e * (0.5 * mvv2e * 0.4)
            }
            ComputeKind::Reduce { mode, attr } => {
                let mut count = 0usize;
                let mut acc = match mode {
                    ReduceMode::Min => f64::MAX,
                    ReduceMode::Max => -f64::MAX,
                    _ => 0.0,
                };
                for i in (0..n).filter(|&i| sel(i)) {
                    let v = attr.value(atoms, i);
                    count += 1;
                    match mode {
                        ReduceMode::Sum | ReduceMode::Ave => acc += v,
                        ReduceMode::SumSq | ReduceMode::AveSq => acc += v * v,
                        ReduceMode::Min => acc = acc.min(v),
                        ReduceMode::Max => acc = acc.max(v),
                    }
                }
                match mode {
                    ReduceMode::Ave | ReduceMode::AveSq if count > 0 => acc / count as f64,
                    ReduceMode::Ave | ReduceMode::AveSq => 0.0,
                    _ => acc,
                }
            }
        }
    }
}
