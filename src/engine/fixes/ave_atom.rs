//! `fix ave/atom` (`src/fix_ave_atom.cpp`) and `fix store/state` (`src/fix_store_state.cpp`): per-atom values
//! kept by a fix. ave/atom sums `nrepeat` samples taken `nevery` steps apart and divides them at each multiple of
//! `nfreq`; store/state copies its inputs once, or every N steps. The interpreter evaluates the inputs; this is
//! the storage, the clock and the arithmetic.

use super::sampling::SampleClock;
use super::values::{FixValues, Outputs};

/// Per-atom rows that follow their atoms by tag, so that sorting and losing atoms, which reorder the atom
/// arrays, leave each atom its own values (LAMMPS's `grow_arrays` / `copy_arrays` callbacks).
#[derive(Clone, Debug, Default)]
pub struct PerAtomValues {
    pub ncols: usize,
    tags: Vec<i64>,
    /// Row major, one row of `ncols` per entry of `tags`.
    data: Vec<f64>,
}

impl PerAtomValues {
    pub fn new(ncols: usize) -> PerAtomValues {
        PerAtomValues { ncols, tags: Vec::new(), data: Vec::new() }
    }

    /// Reorders the rows to follow `tags` (the atoms' current storage order): the rows of atoms gone are dropped,
    /// atoms new to the fix get rows of zeros.
    pub fn align(&mut self, tags: &[i64]) {
        if self.tags == tags {
            return;
        }
        let nc = self.ncols;
        let old: std::collections::HashMap<i64, usize> = self.tags.iter().enumerate().map(|(r, &t)| (t, r)).collect();
        let mut data = vec![0.0; tags.len() * nc];
        for (r, t) in tags.iter().enumerate() {
            if let Some(&o) = old.get(t) {
                data[r * nc..(r + 1) * nc].copy_from_slice(&self.data[o * nc..(o + 1) * nc]);
            }
        }
        self.tags = tags.to_vec();
        self.data = data;
    }

    /// Column `col` (from 0) for the atoms in the order of `tags`, 0 for an atom the fix has not seen.
    pub fn column(&self, tags: &[i64], col: usize) -> Vec<f64> {
        let nc = self.ncols;
        if self.tags == tags {
            return (0..tags.len()).map(|r| self.data[r * nc + col]).collect();
        }
        let rows: std::collections::HashMap<i64, usize> = self.tags.iter().enumerate().map(|(r, &t)| (t, r)).collect();
        tags.iter().map(|t| rows.get(t).map_or(0.0, |&r| self.data[r * nc + col])).collect()
    }

    /// After `align`: adds `values` to column `col` of the selected atoms.
    pub fn add(&mut self, col: usize, values: &[f64], selected: &[bool]) {
        let nc = self.ncols;
        for (r, (&v, &s)) in values.iter().zip(selected).enumerate() {
            if s {
                self.data[r * nc + col] += v;
            }
        }
    }

    /// After `align`: sets column `col` of the selected atoms to `values`, of the others to `others` (None: kept).
    pub fn set(&mut self, col: usize, values: &[f64], selected: &[bool], others: Option<f64>) {
        let nc = self.ncols;
        for (r, (&v, &s)) in values.iter().zip(selected).enumerate() {
            match (s, others) {
                (true, _) => self.data[r * nc + col] = v,
                (false, Some(o)) => self.data[r * nc + col] = o,
                (false, None) => {}
            }
        }
    }

    fn zero(&mut self) {
        self.data.iter_mut().for_each(|x| *x = 0.0);
    }

    fn divide(&mut self, by: f64) {
        self.data.iter_mut().for_each(|x| *x /= by);
    }
}

#[derive(Clone, Debug)]
pub struct AveAtom {
    pub clock: SampleClock,
    /// The running sums during an epoch, the averages after it (LAMMPS publishes the one array).
    pub values: PerAtomValues,
}

impl AveAtom {
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, ncols: usize, step: i64) -> AveAtom {
        AveAtom { clock: SampleClock::new(nevery, nrepeat, nfreq, 0, step), values: PerAtomValues::new(ncols) }
    }

    /// Starts a sample at a due step for the atoms `tags`: the sums restart with the epoch.
    pub fn begin_sample(&mut self, tags: &[i64]) {
        self.values.align(tags);
        if self.clock.begin_sample() {
            self.values.zero();
        }
    }

    /// Ends a sample (after `values.add` of each input): at the epoch's last sample the sums become averages.
    pub fn end_sample(&mut self, step: i64) {
        if self.clock.end_sample(step) {
            self.values.divide(self.clock.nrepeat as f64);
        }
    }
}

fn peratom_outputs(ncols: usize, freq: i64) -> Outputs {
    Outputs { peratom: Some(if ncols == 1 { 0 } else { ncols }), global_freq: 1, peratom_freq: freq, ..Outputs::default() }
}

impl FixValues for AveAtom {
    fn outputs(&self) -> Outputs {
        peratom_outputs(self.values.ncols, self.clock.nfreq)
    }

    fn peratom_values(&self) -> Option<&PerAtomValues> {
        Some(&self.values)
    }
}

/// `fix store/state N ...`: the values are current at every step (LAMMPS's `peratom_freq = 1`).
#[derive(Clone, Debug)]
pub struct StoreState {
    /// 0: store once, at the definition (attributes) and the first run's setup (computes, fixes, variables).
    pub nevery: i64,
    /// Whether the computes, fixes and variables are still to be stored at a run's setup (`firstflag`).
    pub first: bool,
    pub values: PerAtomValues,
}

impl StoreState {
    pub fn new(nevery: i64, ncols: usize) -> StoreState {
        StoreState { nevery, first: true, values: PerAtomValues::new(ncols) }
    }

    /// Whether the values are stored at the end of `step` (`Modify::end_of_step` at multiples of N > 0).
    pub fn due(&self, step: i64) -> bool {
        self.nevery > 0 && step % self.nevery == 0
    }
}

impl FixValues for StoreState {
    fn outputs(&self) -> Outputs {
        peratom_outputs(self.values.ncols, 1)
    }

    fn peratom_values(&self) -> Option<&PerAtomValues> {
        Some(&self.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_follow_their_atoms_when_the_order_changes() {
        let mut v = PerAtomValues::new(2);
        v.align(&[1, 2, 3]);
        v.set(0, &[10.0, 20.0, 30.0], &[true, true, true], None);
        v.set(1, &[1.0, 2.0, 3.0], &[true, false, true], Some(0.0));
        assert_eq!(v.column(&[3, 1], 0), [30.0, 10.0]);
        v.align(&[3, 4, 1]);
        assert_eq!(v.column(&[3, 4, 1], 1), [3.0, 0.0, 1.0]);
    }

    #[test]
    fn an_epoch_divides_its_sum_by_nrepeat() {
        let mut a = AveAtom::new(1, 2, 2, 1, 0);
        assert_eq!(a.clock.nvalid, 1);
        for step in [1, 2] {
            assert_eq!(a.clock.due(step), Ok(true));
            a.begin_sample(&[7]);
            a.values.add(0, &[step as f64], &[true]);
            a.end_sample(step);
        }
        assert_eq!(a.values.column(&[7], 0), [1.5]);
        assert_eq!(a.clock.nvalid, 3);
    }
}
