//! `fix ave/histo` (`src/fix_ave_histo.cpp`): values counted into bins between `lo` and `hi` every `nevery`
//! steps, `nrepeat` samples added and published at each multiple of `nfreq`, then combined over epochs (`ave
//! one|running|window M`). Its global vector is (total count, missing count, minimum, maximum), its array one row
//! per bin (coordinate, count, count / total). The interpreter evaluates the inputs and writes the file.

use super::ave_time::Ave;
use super::sampling::SampleClock;
use super::values::{Extensive, FixValues, Outputs};

/// What happens to a value outside [lo, hi] (`beyond`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beyond {
    /// Counted as missing.
    Ignore,
    /// Counted in the first or last bin.
    End,
    /// Counted in one extra bin at each end.
    Extra,
}

#[derive(Clone, Debug)]
pub struct AveHisto {
    pub clock: SampleClock,
    pub ave: Ave,
    pub beyond: Beyond,
    lo: f64,
    hi: f64,
    bininv: f64,
    pub coord: Vec<f64>,
    /// This epoch's (count, missing, min, max) and bins.
    stats: [f64; 4],
    bin: Vec<f64>,
    pub stats_total: [f64; 4],
    pub bin_total: Vec<f64>,
    stats_list: Vec<[f64; 4]>,
    bin_list: Vec<Vec<f64>>,
    iwindow: usize,
    window_full: bool,
}

/// The starting minimum and maximum of an epoch (LAMMPS's `BIG`).
const BIG: f64 = 1.0e20;

impl AveHisto {
    #[allow(clippy::too_many_arguments)]
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, lo: f64, hi: f64, nbins: usize, ave: Ave, startstep: i64, beyond: Beyond, step: i64) -> AveHisto {
        let n = if beyond == Beyond::Extra { nbins + 2 } else { nbins };
        let binsize = (hi - lo) / nbins as f64;
        let coord = if beyond == Beyond::Extra {
            (0..n).map(|i| if i == 0 { lo } else if i == n - 1 { hi } else { lo + ((i - 1) as f64 + 0.5) * binsize }).collect()
        } else {
            (0..n).map(|i| lo + (i as f64 + 0.5) * binsize).collect()
        };
        let window = match ave {
            Ave::Window(m) => m,
            _ => 0,
        };
        AveHisto {
            clock: SampleClock::new(nevery, nrepeat, nfreq, startstep, step),
            ave,
            beyond,
            lo,
            hi,
            bininv: 1.0 / binsize,
            coord,
            stats: [0.0; 4],
            bin: vec![0.0; n],
            stats_total: [0.0; 4],
            bin_total: vec![0.0; n],
            stats_list: vec![[0.0; 4]; window],
            bin_list: vec![vec![0.0; n]; window],
            iwindow: 0,
            window_full: false,
        }
    }

    pub fn nbins(&self) -> usize {
        self.bin.len()
    }

    /// Starts a sample at a due step: the counts restart with the epoch.
    pub fn begin_sample(&mut self) {
        if self.clock.begin_sample() {
            self.stats = [0.0, 0.0, BIG, -BIG];
            self.bin.iter_mut().for_each(|b| *b = 0.0);
        }
    }

    /// `FixAveHisto::bin_one`: counts one value.
    pub fn add(&mut self, value: f64) {
        self.add_weighted(value, 1.0);
    }

    /// `FixAveHistoWeight::bin_one_weights`: counts one value with its weight (`bin_one` is this with weight 1:
    /// the same additions).
    pub fn add_weighted(&mut self, value: f64, weight: f64) {
        self.stats[2] = self.stats[2].min(value);
        self.stats[3] = self.stats[3].max(value);
        let n = self.bin.len();
        if value < self.lo {
            if self.beyond == Beyond::Ignore {
                self.stats[1] += weight;
                return;
            }
            self.bin[0] += weight;
        } else if value > self.hi {
            if self.beyond == Beyond::Ignore {
                self.stats[1] += weight;
                return;
            }
            self.bin[n - 1] += weight;
        } else {
            // LAMMPS truncates toward zero and clamps to the last bin, extra bins included: with `beyond extra`
            // the value hi itself lands in the upper extra bin.
            let mut ibin = (((value - self.lo) * self.bininv) as i64).clamp(0, n as i64 - 1) as usize;
            if self.beyond == Beyond::Extra {
                ibin += 1;
            }
            // Only a rounding of (hi - lo) / binsize above nbins could step past the last bin (LAMMPS would write
            // beyond its array): keep it in.
            self.bin[ibin.min(n - 1)] += weight;
        }
        self.stats[0] += weight;
    }

    /// Ends a sample; true when the epoch ends here and the totals are new.
    pub fn end_sample(&mut self, step: i64) -> bool {
        if !self.clock.end_sample(step) {
            return false;
        }
        match self.ave {
            Ave::One => {
                self.stats_total = self.stats;
                self.bin_total.copy_from_slice(&self.bin);
            }
            Ave::Running => {
                self.stats_total[0] += self.stats[0];
                self.stats_total[1] += self.stats[1];
                self.stats_total[2] = self.stats_total[2].min(self.stats[2]);
                self.stats_total[3] = self.stats_total[3].max(self.stats[3]);
                self.bin_total.iter_mut().zip(&self.bin).for_each(|(t, b)| *t += b);
            }
            Ave::Window(nwindow) => {
                let w = self.iwindow;
                for k in 0..2 {
                    self.stats_total[k] += self.stats[k];
                    if self.window_full {
                        self.stats_total[k] -= self.stats_list[w][k];
                    }
                    self.stats_list[w][k] = self.stats[k];
                }
                let m = if self.window_full { nwindow } else { w + 1 };
                self.stats_list[w][2] = self.stats[2];
                self.stats_list[w][3] = self.stats[3];
                self.stats_total[2] = self.stats_list[..m].iter().skip(1).fold(self.stats_list[0][2], |a, s| a.min(s[2]));
                self.stats_total[3] = self.stats_list[..m].iter().skip(1).fold(self.stats_list[0][3], |a, s| a.max(s[3]));
                for ((t, b), l) in self.bin_total.iter_mut().zip(&self.bin).zip(self.bin_list[w].iter_mut()) {
                    *t += b;
                    if self.window_full {
                        *t -= *l;
                    }
                    *l = *b;
                }
                self.iwindow += 1;
                if self.iwindow == nwindow {
                    self.iwindow = 0;
                    self.window_full = true;
                }
            }
        }
        true
    }
}

impl FixValues for AveHisto {
    fn outputs(&self) -> Outputs {
        Outputs { vector: 4, extvector: Extensive::No, array: (self.bin.len(), 3), extarray: false, global_freq: self.clock.nfreq, ..Outputs::default() }
    }

    fn vector(&self, i: usize) -> f64 {
        self.stats_total.get(i).copied().unwrap_or(0.0)
    }

    /// `FixAveHisto::compute_array`: the bin's coordinate, count, and count over the total.
    fn array(&self, i: usize, j: usize) -> f64 {
        if i >= self.bin.len() {
            return 0.0;
        }
        match j {
            0 => self.coord[i],
            1 => self.bin_total[i],
            _ if self.stats_total[0] != 0.0 => self.bin_total[i] / self.stats_total[0],
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_fall_in_their_bins_and_hi_in_the_last() {
        let mut h = AveHisto::new(1, 1, 1, 0.0, 1.0, 4, Ave::One, 0, Beyond::Ignore, 0);
        h.begin_sample();
        for v in [0.1, 0.3, 1.0, 1.5, -0.2] {
            h.add(v);
        }
        assert!(h.end_sample(0));
        assert_eq!(h.bin_total, [1.0, 1.0, 0.0, 1.0]);
        assert_eq!(h.stats_total, [3.0, 2.0, -0.2, 1.5]);
    }

    #[test]
    fn extra_bins_catch_the_values_beyond() {
        let mut h = AveHisto::new(1, 1, 1, 0.0, 1.0, 2, Ave::One, 0, Beyond::Extra, 0);
        h.begin_sample();
        for v in [-1.0, 0.2, 0.7, 3.0] {
            h.add(v);
        }
        h.end_sample(0);
        assert_eq!(h.bin_total, [1.0, 1.0, 1.0, 1.0]);
        assert_eq!(h.coord, [0.0, 0.25, 0.75, 1.0]);
    }
}
