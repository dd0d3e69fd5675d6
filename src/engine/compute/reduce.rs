//! `compute reduce` and `reduce/region` (`compute_reduce.cpp`, `compute_reduce_region.cpp`): per-atom inputs
//! (x y z vx vy vz fx fy fz, per-atom computes, atom-style variables) reduced over the group (and region) to a
//! scalar, or to a vector with several inputs; `replace` takes a column's value at the atom where another
//! column has its min or max.

/// `sum`, `sumsq`, `min`, `max`, `ave`, `avesq`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceMode {
    Sum,
    SumSq,
    Min,
    Max,
    Ave,
    AveSq,
}

/// LAMMPS starts min and max from ±1e20 (`BIG`), not from ±infinity: a min over values all above 1e20, or over
/// an empty group, is 1e20.
const BIG: f64 = 1.0e20;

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

    /// Sums are extensive (thermo divides them under `norm yes`), the others not.
    pub fn extensive(self) -> bool {
        matches!(self, ReduceMode::Sum | ReduceMode::SumSq)
    }
}

/// One input of a reduce: `x`..`fz`, `c_ID` / `c_ID[N]` (N from 1) of a per-atom compute, `v_name` of an
/// atom-style variable.
#[derive(Clone, Debug, PartialEq)]
pub enum ReduceInput {
    Attr(super::AtomAttr),
    Compute { id: String, col: Option<usize> },
    /// `f_ID` / `f_ID[N]`: a fix's per-atom vector or column (fix ave/atom, store/state), read as it last stored it.
    Fix { id: String, col: Option<usize> },
    Variable(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Reduce {
    pub mode: ReduceMode,
    pub inputs: Vec<ReduceInput>,
    /// `replace col1 col2` (0-based): `replace[col1] = Some(col2)`.
    pub replace: Vec<Option<usize>>,
    /// reduce/region: only atoms inside this region count.
    pub region: Option<String>,
}

impl Reduce {
    /// `compute_one` over the selected atoms in storage order: the reduced value and, for min and max, the atom
    /// that won (the first to reach it).
    pub fn one(&self, values: &[f64], selected: &[bool]) -> (f64, Option<usize>) {
        let mut one = match self.mode {
            ReduceMode::Min => BIG,
            ReduceMode::Max => -BIG,
            _ => 0.0,
        };
        let mut index = None;
        for (i, &two) in values.iter().enumerate() {
            if !selected[i] {
                continue;
            }
            match self.mode {
                ReduceMode::Sum | ReduceMode::Ave => one += two,
                ReduceMode::SumSq | ReduceMode::AveSq => one += two * two,
                ReduceMode::Min => {
                    if two < one {
                        one = two;
                        index = Some(i);
                    }
                }
                ReduceMode::Max => {
                    if two > one {
                        one = two;
                        index = Some(i);
                    }
                }
            }
        }
        (one, index)
    }

    /// The scalar or vector from each input's per-atom values (`compute_scalar` / `compute_vector`);
    /// `count`: the atoms selected, which `ave` and `avesq` divide by (nothing when there are none).
    pub fn values(&self, inputs: &[Vec<f64>], selected: &[bool]) -> Vec<f64> {
        let count = selected.iter().filter(|&&s| s).count();
        let ones: Vec<(f64, Option<usize>)> = inputs.iter().map(|v| self.one(v, selected)).collect();
        (0..inputs.len())
            .map(|m| {
                if let Some(by) = self.replace.get(m).copied().flatten() {
                    // The value at the winner of column `by`; when no atom won, LAMMPS's `compute_one(m, -1)`
                    // reduces column m itself.
                    return ones[by].1.map(|i| inputs[m][i]).unwrap_or(ones[m].0);
                }
                let v = ones[m].0;
                match self.mode {
                    ReduceMode::Ave | ReduceMode::AveSq if count > 0 => v / count as f64,
                    _ => v,
                }
            })
            .collect()
    }
}
