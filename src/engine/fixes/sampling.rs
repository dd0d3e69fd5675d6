//! The sampling clock the averaging fixes share (`fix ave/time`, `ave/histo`, `ave/atom`, `ave/chunk`): samples
//! `nevery` steps apart, `nrepeat` of them ending on each multiple of `nfreq`, none before `start`.

/// Why a step cannot be sampled: the clock was reset behind the last sample or past the next one.
#[derive(Debug, PartialEq, Eq)]
pub struct InvalidReset;

/// LAMMPS's `nextvalid` of these fixes: the first step from `step` that samples. That is `step` itself when it is
/// a multiple of `nfreq` and one sample is enough, else the first sample of the next epoch at or after `start`
/// (0 for the fixes without a `start` keyword).
pub fn next_valid(step: i64, nevery: i64, nrepeat: i64, nfreq: i64, start: i64) -> i64 {
    let mut nvalid = (step / nfreq) * nfreq + nfreq;
    while nvalid < start {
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

/// Whether `step` samples (each fix's first check in `end_of_step`).
pub fn due(step: i64, nvalid_last: i64, nvalid: i64) -> Result<bool, InvalidReset> {
    if step < nvalid_last || step > nvalid {
        return Err(InvalidReset);
    }
    Ok(step == nvalid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epochs_end_on_multiples_of_nfreq() {
        // nevery 10, nrepeat 5, nfreq 100: samples at 60 70 80 90 100, then 160 ...
        assert_eq!(next_valid(0, 10, 5, 100, 0), 60);
        assert_eq!(next_valid(61, 10, 5, 100, 0), 160);
        // One sample per epoch: a step on a multiple of nfreq samples at once.
        assert_eq!(next_valid(200, 1, 1, 100, 0), 200);
        // `start` pushes the first epoch's end to or past it.
        assert_eq!(next_valid(0, 10, 5, 100, 250), 260);
        assert_eq!(due(60, -1, 60), Ok(true));
        assert_eq!(due(61, -1, 60), Err(InvalidReset));
    }
}
