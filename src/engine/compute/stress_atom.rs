//! `compute stress/atom` (`compute_stress_atom.cpp`): each atom's stress times its volume, six columns (xx yy zz
//! xy xz yz), from its half of its pairs' virial terms (`Pair::vatom`), the fixes that tally a per-atom virial
//! (none a granular deck has in LAMMPS 29Sep2021) and its kinetic part, as -(virial + m v v).

use super::{region, Compute, ComputeError, Ctx};

/// Which parts the stress sums (`keflag`, `pairflag`, `fixflag`) and the temperature whose bias the kinetic part
/// removes.
#[derive(Clone, Debug, PartialEq)]
pub struct StressAtom {
    /// The temperature compute's ID, `None` for `NULL` (the kinetic part then has no bias).
    pub temp: Option<String>,
    pub ke: bool,
    pub pair: bool,
    pub fix: bool,
}

impl StressAtom {
    /// `compute_peratom`: the six columns, 0 outside the group. `bias`: the region of the temperature's temp/region
    /// bias, outside which an atom's velocity counts as 0 (`remove_bias`).
    pub fn columns(&self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<Vec<Vec<f64>>, ComputeError> {
        let (vatom, tallied) = ctx.virial_atom;
        if tallied != Some(ctx.step) {
            return Err(ComputeError("Per-atom virial was not tallied on needed timestep".into()));
        }
        let a = ctx.atoms;
        let n = a.len();
        let r = bias.map(|id| region(ctx, id, "temp/region")).transpose()?;
        let mut cols = vec![vec![0.0; n]; 6];
        for i in 0..n {
            if a.mask[i] & c.groupbit == 0 {
                continue;
            }
            let mut s = [0.0; 6];
            if self.pair {
                if let Some(v) = vatom.get(i) {
                    for (s, x) in s.iter_mut().zip(v) {
                        *s += x;
                    }
                }
            }
            // A biased atom outside the region has zero velocity for the sum: its terms add +0, which changes
            // nothing (the sums above start from +0, so they are never -0).
            if self.ke && r.is_none_or(|r| r.matches(&a.x[i])) {
                super::temp::add_mvv(&mut s, ctx.mvv2e * a.rmass[i], &a.v[i]);
            }
            // Stress times volume is minus the pressure times volume (nktv2p is 1 in lj and si): the product
            // with -1 makes a zero -0, as LAMMPS prints it.
            for (col, x) in cols.iter_mut().zip(s) {
                col[i] = x * -1.0;
            }
        }
        Ok(cols)
    }
}
