//! `fix halt` (`src/fix_halt.cpp`): every N steps an attribute is compared with a value; when the comparison
//! holds, the run stops after this step (LAMMPS forces its timer's timeout), or the program stops (`error hard`).
//! The interpreter evaluates the attribute; this is the comparison and the policy.

use crate::engine::comparison::Comparison;

/// `error hard|soft|continue`: stop the program, stop this run and skip the later ones, or stop this run only.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnHalt {
    Hard,
    Soft,
    Continue,
}

/// What fix halt compares.
#[derive(Clone, Debug, PartialEq)]
pub enum Attribute {
    /// `v_name`: an equal-style variable.
    Variable(String),
    /// `tlimit`: the seconds since the run's loop began (LAMMPS's `Timer::TOTAL`), looked at on projected steps.
    Tlimit,
    /// `diskfree`: the megabytes free on the file system of `path`.
    Diskfree,
}

#[derive(Clone, Debug)]
pub struct Halt {
    pub nevery: i64,
    pub attribute: Attribute,
    pub op: Comparison,
    pub value: f64,
    pub on_halt: OnHalt,
    pub message: bool,
    pub path: String,
    /// `tlimit`: the next step at which the clock is read, and how far to project (half the limit first).
    pub nextstep: i64,
    tratio: f64,
}

impl Halt {
    pub fn new(nevery: i64, attribute: Attribute, op: Comparison, value: f64) -> Halt {
        Halt { nevery, attribute, op, value, on_halt: OnHalt::Soft, message: true, path: ".".into(), nextstep: 0, tratio: 0.5 }
    }

    /// `FixHalt::init` at a run's setup.
    pub fn init(&mut self, step: i64) {
        self.nextstep = (step / self.nevery) * self.nevery + self.nevery;
        self.tratio = 0.5;
    }

    /// `FixHalt::tlimit`: with `cpu` seconds spent since `firststep`, projects the step at which to look again
    /// (half the limit first, then its end).
    pub fn project(&mut self, cpu: f64, step: i64, firststep: i64) {
        if cpu < self.value {
            let elapsed = step - firststep;
            let last = firststep + (self.tratio * self.value / cpu * elapsed as f64) as i64;
            self.nextstep = (last / self.nevery) * self.nevery + self.nevery;
            if self.nextstep == step {
                self.nextstep += self.nevery;
            }
            self.tratio = 1.0;
        }
    }

    /// The line LAMMPS prints (or stops with) when the condition holds.
    pub fn message(&self, id: &str, step: i64, x: f64) -> String {
        format!("Fix halt condition for fix-id {} met on step {} with value {}", id, step, crate::formats::cfmt::shortest(x))
    }
}
