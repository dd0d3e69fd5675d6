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

impl Default for WarningCap {
    fn default() -> Self {
        WarningCap { numwarn: 0, maxwarn: 100, allwarn: 0 }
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
}
