//! The sampling clock the averaging fixes share (`fix ave/time`, `ave/histo`, `ave/atom`, `ave/chunk`): samples
//! `nevery` steps apart, `nrepeat` of them ending on each multiple of `nfreq`, none before `start`. LAMMPS writes
//! it in each fix (`nextvalid`, the checks at the top of `end_of_step`, the `irepeat` bookkeeping); it is one
//! struct here so the four fixes cannot drift apart.

/// How the epochs combine (`ave one|running|window M`): the last one, all so far, or the last M.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ave {
    One,
    Running,
    Window(usize),
}

/// Why a step cannot be sampled: the clock was reset behind the last sample or past the next one.
#[derive(Debug, PartialEq, Eq)]
pub struct InvalidReset;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct SampleClock {
    pub nevery: i64,
    pub nrepeat: i64,
    pub nfreq: i64,
    /// `start`: the first multiple of nfreq that may publish (0 for the fixes without the keyword).
    pub start: i64,
    /// How many samples of the current epoch are taken.
    irepeat: i64,
    /// The next step that samples (LAMMPS's `nvalid`) and the last one that did (`nvalid_last`, -1 before any).
    pub nvalid: i64,
    nvalid_last: i64,
}

impl SampleClock {
    /// The clock of a fix defined at `step`.
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, start: i64, step: i64) -> SampleClock {
        let mut c = SampleClock { nevery, nrepeat, nfreq, start, irepeat: 0, nvalid: 0, nvalid_last: -1 };
        c.nvalid = c.next_valid(step);
        c
    }

    /// LAMMPS's `nextvalid`: the first step from `step` that samples. That is `step` itself when it is a multiple
    /// of `nfreq` and one sample is enough, else the first sample of the next epoch at or after `start`.
    pub fn next_valid(&self, step: i64) -> i64 {
        let (nevery, nrepeat, nfreq) = (self.nevery, self.nrepeat, self.nfreq);
        let mut nvalid = (step / nfreq) * nfreq + nfreq;
        while nvalid < self.start {
            nvalid += nfreq;
        }
        if nvalid - nfreq == step && nrepeat == 1 {
            nvalid = step;
        } else {
            nvalid -= (nrepeat - 1) * nevery;
        }
        if nvalid < step {
            nvalid += nfreq;
        }
        nvalid
    }

    /// The fixes' `init` at a run's setup: a clock left behind the current step starts a new epoch.
    pub fn init(&mut self, step: i64) {
        if self.nvalid < step {
            self.irepeat = 0;
            self.nvalid = self.next_valid(step);
        }
    }

    /// Whether `step` samples; an error when the clock was moved back behind the last sample or past the next.
    pub fn due(&self, step: i64) -> Result<bool, InvalidReset> {
        if step < self.nvalid_last || step > self.nvalid {
            return Err(InvalidReset);
        }
        Ok(step == self.nvalid)
    }

    /// Whether the sample about to be taken is its epoch's first (the fixes then clear their sums).
    pub fn epoch_starts(&self) -> bool {
        self.irepeat == 0
    }

    /// Marks the due step as sampled; returns whether it is its epoch's first sample.
    pub fn begin_sample(&mut self) -> bool {
        self.nvalid_last = self.nvalid;
        self.irepeat == 0
    }

    /// Counts the sample taken at `step` and moves to the next; true when it ended an epoch (the step is then a
    /// multiple of nfreq and the next sample is `nrepeat - 1` strides before the next one).
    pub fn end_sample(&mut self, step: i64) -> bool {
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid += self.nevery;
            return false;
        }
        self.irepeat = 0;
        self.nvalid = step + self.nfreq - (self.nrepeat - 1) * self.nevery;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epochs_end_on_multiples_of_nfreq() {
        // nevery 10, nrepeat 5, nfreq 100: samples at 60 70 80 90 100, then 160 ...
        let c = SampleClock::new(10, 5, 100, 0, 0);
        assert_eq!(c.nvalid, 60);
        assert_eq!(c.next_valid(61), 160);
        // One sample per epoch: a step on a multiple of nfreq samples at once.
        assert_eq!(SampleClock::new(1, 1, 100, 0, 200).nvalid, 200);
        // `start` pushes the first epoch's end to or past it.
        assert_eq!(SampleClock::new(10, 5, 100, 250, 0).nvalid, 260);
        assert_eq!(c.due(60), Ok(true));
        assert_eq!(c.due(61), Err(InvalidReset));
    }

    #[test]
    fn an_epoch_is_nrepeat_samples_nevery_apart() {
        let mut c = SampleClock::new(10, 3, 100, 0, 0);
        let mut taken = Vec::new();
        for step in 0..=200 {
            if c.due(step) == Ok(true) {
                let first = c.begin_sample();
                taken.push((step, first, c.end_sample(step)));
            }
        }
        assert_eq!(taken, [(80, true, false), (90, false, false), (100, false, true), (180, true, false), (190, false, false), (200, false, true)]);
        // Reset behind the last sample is an error, as LAMMPS's "Invalid timestep reset".
        assert_eq!(c.due(150), Err(InvalidReset));
    }
}
