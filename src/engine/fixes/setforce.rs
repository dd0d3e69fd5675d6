//! `fix setforce fx fy fz [region R]` and `fix aveforce fx fy fz [region R]` (`src/fix_setforce.cpp`,
//! `src/fix_aveforce.cpp`): in post_force (and at the setup's force pass) each component given (not NULL) is set
//! on the group's atoms, to a value (setforce) or to the group's average force plus a value (aveforce).
//! Equal-style variables are evaluated by the interpreter before the post_force fixes run.

use crate::engine::atoms::Atoms;
use crate::engine::region::Region;

/// One component of the force: left alone (NULL), a constant, or an equal-style variable's value at this step.
#[derive(Clone, Debug, PartialEq)]
pub enum Component {
    Null,
    Value(f64),
    /// An equal-style variable (named in the interpreter), its value put in `SetForce::values` before each use.
    Variable,
}

#[derive(Clone, Debug)]
pub struct SetForce {
    pub components: [Component; 3],
    /// The value each component sets (constants at creation; variables refreshed before each post_force).
    pub values: [f64; 3],
    pub region: Option<Region>,
    /// aveforce: the group's average force plus the value, instead of the value.
    pub average: bool,
}

impl SetForce {
    pub fn new(components: [Component; 3], region: Option<Region>, average: bool) -> SetForce {
        let values = std::array::from_fn(|k| if let Component::Value(v) = components[k] { v } else { 0.0 });
        SetForce { components, values, region, average }
    }

    fn selected(&self, atoms: &Atoms, i: usize, groupbit: u32) -> bool {
        atoms.mask[i] & groupbit != 0 && self.region.as_ref().is_none_or(|r| r.matches(&atoms.x[i]))
    }

    pub fn post_force(&self, atoms: &mut Atoms, groupbit: u32) {
        let set: [bool; 3] = std::array::from_fn(|k| self.components[k] != Component::Null);
        let mut value = self.values;
        if self.average {
            // FixAveForce: sum the participants' forces, then each gets sum / count + value.
            let mut sum = [0.0f64; 4];
            for i in 0..atoms.len() {
                if self.selected(atoms, i, groupbit) {
                    for k in 0..3 {
                        sum[k] += atoms.f[i][k];
                    }
                    sum[3] += 1.0;
                }
            }
            let ncount = sum[3] as i32;
            if ncount == 0 {
                return;
            }
            for k in 0..3 {
                // LAMMPS writes sum / count + value; the sum commutes, so the bits are the same.
                value[k] += sum[k] / ncount as f64;
            }
        }
        for i in 0..atoms.len() {
            if self.selected(atoms, i, groupbit) {
                for k in 0..3 {
                    if set[k] {
                        atoms.f[i][k] = value[k];
                    }
                }
            }
        }
    }
}
