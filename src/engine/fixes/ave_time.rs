//! `fix ave/time` (`src/fix_ave_time.cpp`): values sampled every `nevery` steps, `nrepeat` samples averaged and
//! published at each multiple of `nfreq`, then combined over epochs (`ave one|running|window M`). This is the
//! arithmetic and the clock; the interpreter evaluates the inputs and writes the file.

use super::values::{Extensive, FixValues, Outputs};

#[derive(Clone, Debug)]
pub struct AveTime {
    pub clock: SampleClock,
    pub ave: Ave,
    /// `mode vector`: each input is a column of `nrows` rows.
    pub vector_mode: bool,
    /// Columns given to `off`: not averaged, their last sample published as it is.
    pub off: Vec<bool>,
    /// Whether each input is extensive (the fix's own `extscalar` / `extlist`, `extvector` / `extarray`).
    pub ext: Vec<bool>,
    pub nrows: usize,
    /// This epoch's sums, `nrows` x `nvalues`, row major.
    sum: Vec<f64>,
    total: Vec<f64>,
    /// The window's epochs (`ave window`).
    window: Vec<Vec<f64>>,
    iwindow: usize,
    window_full: bool,
    norm: usize,
}

pub use super::sampling::InvalidReset;
pub use super::sampling::Ave;
use super::sampling::SampleClock;

impl AveTime {
    #[allow(clippy::too_many_arguments)]
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, ave: Ave, startstep: i64, vector_mode: bool, off: Vec<bool>, ext: Vec<bool>, nrows: usize, step: i64) -> AveTime {
        let n = off.len() * nrows;
        let clock = SampleClock::new(nevery, nrepeat, nfreq, startstep, step);
        AveTime { clock, ave, vector_mode, off, ext, nrows, sum: vec![0.0; n], total: vec![0.0; n], window: Vec::new(), iwindow: 0, window_full: false, norm: 0 }
    }

    fn nvalues(&self) -> usize {
        self.off.len()
    }

    /// Adds one sample: `values` row major, `nrows` x `nvalues`. Returns true when the epoch ends here, the
    /// published values (`published`) then being new.
    pub fn sample(&mut self, step: i64, values: &[f64]) -> bool {
        let nv = self.nvalues();
        if self.clock.begin_sample() {
            self.sum.iter_mut().for_each(|s| *s = 0.0);
        }
        for (k, (s, &v)) in self.sum.iter_mut().zip(values).enumerate() {
            if self.off[k % nv] {
                *s = v;
            } else {
                *s += v;
            }
        }
        if !self.clock.end_sample(step) {
            return false;
        }
        let repeat = self.clock.nrepeat as f64;
        for (k, s) in self.sum.iter_mut().enumerate() {
            if !self.off[k % nv] {
                *s /= repeat;
            }
        }
        match self.ave {
            Ave::One => {
                self.total.copy_from_slice(&self.sum);
                self.norm = 1;
            }
            Ave::Running => {
                self.total.iter_mut().zip(&self.sum).for_each(|(t, s)| *t += s);
                self.norm += 1;
            }
            Ave::Window(n) => {
                if self.window.len() < n {
                    self.window.resize(n, vec![0.0; self.sum.len()]);
                }
                let slot = &mut self.window[self.iwindow];
                for ((t, s), w) in self.total.iter_mut().zip(&self.sum).zip(slot.iter_mut()) {
                    *t += s;
                    if self.window_full {
                        *t -= *w;
                    }
                    *w = *s;
                }
                self.iwindow += 1;
                if self.iwindow == n {
                    self.iwindow = 0;
                    self.window_full = true;
                }
                self.norm = if self.window_full { n } else { self.iwindow };
            }
        }
        // An `off` column publishes its last sample: its total is norm times it.
        let norm = self.norm as f64;
        for (k, (t, s)) in self.total.iter_mut().zip(&self.sum).enumerate() {
            if self.off[k % nv] {
                *t = norm * s;
            }
        }
        true
    }

    /// The published value of row `i`, column `j` (`vector_total / norm`, 0 before the first epoch ends).
    pub fn published(&self, i: usize, j: usize) -> f64 {
        if self.norm == 0 || i >= self.nrows {
            return 0.0;
        }
        self.total[i * self.nvalues() + j] / self.norm as f64
    }
}

impl FixValues for AveTime {
    /// `mode scalar`: one input gives a scalar, several a vector; `mode vector`: one input gives a vector, several
    /// an array (the constructor's output flags).
    fn outputs(&self) -> Outputs {
        let nv = self.nvalues();
        let mut o = Outputs { global_freq: self.clock.nfreq, peratom_freq: 0, ..Outputs::default() };
        match (self.vector_mode, nv) {
            (false, 1) => {
                o.scalar = true;
                o.extscalar = self.ext[0];
            }
            (false, _) => {
                o.vector = nv;
                o.extvector = Extensive::Each(self.ext.clone());
            }
            (true, 1) => {
                o.vector = self.nrows;
                o.extvector = if self.ext[0] { Extensive::Yes } else { Extensive::No };
            }
            (true, _) => {
                o.array = (self.nrows, nv);
                o.extarray = self.ext[0];
            }
        }
        o
    }

    fn scalar(&self) -> f64 {
        self.published(0, 0)
    }

    fn vector(&self, i: usize) -> f64 {
        if self.vector_mode {
            self.published(i, 0)
        } else if i < self.nvalues() {
            self.published(0, i)
        } else {
            0.0
        }
    }

    fn array(&self, i: usize, j: usize) -> f64 {
        self.published(i, j)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_sample_backs_up_from_the_next_multiple_of_nfreq() {
        let a = AveTime::new(10, 5, 100, Ave::One, 0, false, vec![false], vec![false], 1, 0);
        assert_eq!(a.clock.nvalid, 60);
        let b = AveTime::new(100, 1, 100, Ave::One, 0, false, vec![false], vec![false], 1, 0);
        assert_eq!(b.clock.nvalid, 0);
        let c = AveTime::new(10, 1, 100, Ave::One, 250, false, vec![false], vec![false], 1, 0);
        assert_eq!(c.clock.nvalid, 300);
    }

    #[test]
    fn a_window_averages_its_last_epochs() {
        let mut a = AveTime::new(1, 1, 1, Ave::Window(2), 0, false, vec![false], vec![false], 1, 0);
        for (step, v) in [(0, 1.0), (1, 3.0), (2, 5.0)] {
            assert!(a.sample(step, &[v]));
        }
        assert_eq!(a.scalar(), 4.0);
    }
}
