//! LAMMPS's limit on printed warnings.

/// LAMMPS's limit on warnings (`Error::warning`, `Thermo::lost_check`, `thermo_modify warn`): every warning is
/// counted; past `maxwarn` of them (100 by default), or once a thermo line has seen more (`allwarn`), none is
/// printed, and the next thermo line says so once. Kept across the whole input, as LAMMPS's `Error`.
#[derive(Clone, Debug)]
pub struct WarningCap {
    pub numwarn: i64,
    /// Negative: no warning is printed (`thermo_modify warn ignore`).
    pub maxwarn: i64,
    /// The count the last thermo line saw.
    pub allwarn: i64,
}

/// LAMMPS's default limit (`Error::maxwarn`).
const DEFAULT_MAXWARN: i64 = 100;

impl Default for WarningCap {
    fn default() -> Self {
        WarningCap { numwarn: 0, maxwarn: DEFAULT_MAXWARN, allwarn: 0 }
    }
}

impl WarningCap {
    /// Counts one warning and says whether LAMMPS prints it. With a limit of 0 (`thermo_modify warn always`)
    /// LAMMPS 29Sep2021's test (more warnings than the limit) holds for every warning, so none is printed, the
    /// opposite of what its documentation says: reproduced, and `thermo_modify` says so.
    pub fn count(&mut self) -> bool {
        self.numwarn += 1;
        !(self.numwarn > self.maxwarn || self.allwarn > self.maxwarn || self.maxwarn < 0)
    }

    /// `thermo_modify warn reset`: the count starts again (the last thermo line's count still holds, as LAMMPS's
    /// `allwarn`).
    pub fn reset(&mut self) {
        self.numwarn = 0;
    }

    /// `thermo_modify warn default`: the count starts again under the default limit.
    pub fn restore_default(&mut self) {
        self.numwarn = 0;
        self.maxwarn = DEFAULT_MAXWARN;
    }

    /// `Thermo::lost_check`'s part on warnings, at every thermo line: the count later warnings are tested against,
    /// and, once the count has passed the limit and this Thermo has not yet said so (`said`), LAMMPS's notice that
    /// later warnings will be suppressed (not itself a counted warning).
    pub fn thermo_check(&mut self, said: &mut bool) -> Option<String> {
        let notice = (self.maxwarn > 0 && !*said && self.numwarn > self.maxwarn).then(|| {
            *said = true;
            format!("Too many warnings: {} vs {}. All future warnings will be suppressed", self.numwarn, self.maxwarn)
        });
        self.allwarn = self.numwarn.min(i32::MAX as i64);
        notice
    }
}
