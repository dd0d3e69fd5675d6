//! The bridge from formulas to the simulation: `v_` references (with LAMMPS's `%.15g` round
//! trip), thermo keywords (`Thermo::evaluate_keyword`) and group functions (`Group::count` ...).

use crate::engine::compute::{Compute, Shape};
use crate::engine::fixes::values::Element;
use crate::engine::region::Region;
use crate::engine::system::System;
use crate::formats::cfmt;
use crate::script::formula::{self, EvalError, FormulaEnv, StepClock};

use super::variables::{VarStyle, Variables};

/// Where the current `run` stands, for elapsed, elaplong, swiggle and friends.
#[derive(Clone, Copy, Debug, Default)]
pub struct RunClock {
    pub running: bool,
    pub firststep: i64,
    pub beginstep: i64,
    pub endstep: i64,
    /// The step this run ends at (`update->laststep`), for `cpuremain`.
    pub laststep: i64,
    /// Wall-clock start of the current run, for the `cpu` thermo keyword.
    pub started: Option<std::time::Instant>,
}

/// Thermo's own computes (`Thermo::temperature`, `pressure`, `pe`), by index in `Invoked`'s arrays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThermoCompute {
    Temp = 0,
    Press = 1,
    Pe = 2,
}

impl ThermoCompute {
    pub fn name(self) -> &'static str {
        ["temp", "press", "pe"][self as usize]
    }

    /// The thermo computes a thermo keyword makes the style use (`Thermo::parse_fields`).
    pub fn used_by(keyword: &str) -> &'static [ThermoCompute] {
        use ThermoCompute::*;
        match keyword {
            "temp" | "ke" => &[Temp],
            "press" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => &[Press],
            "etotal" => &[Temp, Pe],
            "enthalpy" => &[Temp, Press, Pe],
            "pe" | "evdwl" | "ecoul" | "epair" | "ebond" | "eangle" | "edihed" | "eimp" | "emol" | "elong" | "etail" => &[Pe],
            _ => &[],
        }
    }
}

/// When computes were last invoked and what they gave, for formulas between runs. LAMMPS evaluates a compute in a
/// formula only during a run; between runs it hands back the value of its last invocation, and only if that was
/// at the current step ("... between runs is not current" otherwise): after a run, the values of its last thermo
/// line, even if a `velocity` command has changed the velocities since. Thermo's temperature, pressure and pe
/// computes are also only there for formulas once `Thermo::init` (a run, write_restart, write_data) has seen the
/// style use them, and a new `thermo_style` makes new ones.
#[derive(Debug, Default)]
pub struct Invoked {
    /// Per `ThermoCompute`: set by `Thermo::init`.
    ready: std::cell::Cell<[bool; 3]>,
    /// Per `ThermoCompute`: the step and scalar of its last invocation (the temperature's with its dof).
    thermo: std::cell::Cell<[Option<(i64, f64, f64)>; 3]>,
    /// User computes (`c_ID`) by ID: the step and scalar of the last invocation.
    user: std::cell::RefCell<std::collections::HashMap<String, (i64, f64)>>,
    /// Thermo's pressure tensor (`pxx` ... `pyz`): the step and vector of its last invocation.
    press_vector: std::cell::Cell<Option<(i64, [f64; 6])>>,
}

impl Invoked {
    /// `lmp->init()`: every compute starts uninvoked (`Modify::init`) and the style's keywords decide which thermo
    /// computes formulas may read (`Thermo::init`).
    pub fn init(&self, keywords: &[String]) {
        self.thermo.set([None; 3]);
        self.press_vector.set(None);
        self.user.borrow_mut().clear();
        let mut r = [false; 3];
        for k in keywords {
            for &c in ThermoCompute::used_by(k) {
                r[c as usize] = true;
            }
        }
        self.ready.set(r);
    }

    /// A new `thermo_style`: new thermo computes, not initialised, never invoked.
    pub fn new_style(&self) {
        self.ready.set([false; 3]);
        self.thermo.set([None; 3]);
        self.press_vector.set(None);
    }

    /// Thermo's pressure tensor for a `pxx` ... `pyz` keyword: as `thermo`, for the vector.
    fn press_vector(&self, running: bool, step: i64, compute: impl FnOnce() -> Result<[f64; 6], EvalError>) -> Result<[f64; 6], EvalError> {
        if !self.ready.get()[ThermoCompute::Press as usize] {
            return Err(err("Thermo keyword in variable requires thermo to use/init press"));
        }
        if running {
            let v = compute()?;
            self.press_vector.set(Some((step, v)));
            return Ok(v);
        }
        match self.press_vector.get() {
            Some((s, v)) if s == step => Ok(v),
            _ => Err(err("Compute used in variable thermo keyword between runs is not current")),
        }
    }

    /// `f` with every thermo compute usable: a `c_thermo_*` reference reads the compute LAMMPS always defines,
    /// whether or not the thermo style's keywords initialised it.
    fn by_id<T>(&self, f: impl FnOnce() -> T) -> T {
        let ready = self.ready.replace([true; 3]);
        let out = f();
        self.ready.set(ready);
        out
    }

    pub(crate) fn record(&self, c: ThermoCompute, step: i64, value: f64, dof: f64) {
        let mut t = self.thermo.get();
        t[c as usize] = Some((step, value, dof));
        self.thermo.set(t);
    }

    /// A user compute's value (formulas, thermo columns): computed and recorded during a run, the last
    /// invocation's between runs.
    pub fn user(&self, id: &str, running: bool, step: i64, compute: impl FnOnce() -> Result<f64, EvalError>) -> Result<f64, EvalError> {
        if running {
            let v = compute()?;
            self.user.borrow_mut().insert(id.to_string(), (step, v));
            return Ok(v);
        }
        match self.user.borrow().get(id) {
            Some(&(s, v)) if s == step => Ok(v),
            _ => Err(err("Compute used in variable between runs is not current")),
        }
    }

    /// A thermo compute's (value, dof) for a keyword: the LAMMPS errors first, then computed during a run (and
    /// recorded), the last invocation's between runs.
    fn thermo(&self, c: ThermoCompute, running: bool, step: i64, compute: impl FnOnce() -> Result<(f64, f64), EvalError>) -> Result<(f64, f64), EvalError> {
        if !self.ready.get()[c as usize] {
            return Err(err(format!("Thermo keyword in variable requires thermo to use/init {}", c.name())));
        }
        if running {
            let (v, dof) = compute()?;
            self.record(c, step, v, dof);
            return Ok((v, dof));
        }
        match self.thermo.get()[c as usize] {
            Some((s, v, dof)) if s == step => Ok((v, dof)),
            _ => Err(err("Compute used in variable thermo keyword between runs is not current")),
        }
    }
}

/// The computes LAMMPS defines with every box (`Output::Output`); `Env::thermo_compute` evaluates them.
pub const THERMO_COMPUTES: [&str; 3] = ["thermo_temp", "thermo_press", "thermo_pe"];

/// Thermo's pressure-tensor keywords, in the order of `thermo_press`'s vector.
pub const PRESS_TENSOR: [&str; 6] = ["pxx", "pyy", "pzz", "pxy", "pxz", "pyz"];

/// Whether `id` names one of LAMMPS's thermo computes and no user compute (a user one of that ID shadows it).
pub fn is_thermo_compute(computes: &[Compute], id: &str) -> bool {
    THERMO_COMPUTES.contains(&id) && !computes.iter().any(|c| c.id == id)
}

/// What compute `id` produces as a fix's input sees it: the user's compute of that ID, else one of the thermo
/// computes (thermo_temp and thermo_press a scalar and a 6-vector, thermo_pe a scalar); None for neither.
pub fn compute_shape(computes: &[Compute], id: &str) -> Option<Shape> {
    if let Some(c) = computes.iter().find(|c| c.id == id) {
        return Some(c.shape());
    }
    THERMO_COMPUTES.contains(&id).then(|| Shape { scalar: true, vector: if id == "thermo_pe" { 0 } else { 6 }, peratom: None, local: None, array: 0 })
}

pub struct Env<'a> {
    pub vars: &'a Variables,
    pub computes: &'a [Compute],
    pub sys: Option<&'a System>,
    pub regions: &'a [Region],
    pub clock: RunClock,
    /// The one generator of equal-style `random()` and `normal()` (LAMMPS's `RanMars`, seeded by the first call).
    pub rng: &'a mut crate::script::random::EqualRandom,
    /// `thermo_modify norm`: extensive thermo keywords (ke, pe, etotal, ...) are per atom, in formulas as in the
    /// thermo line (`Thermo::evaluate_keyword` divides them as the columns are).
    pub norm: bool,
    pub depth: usize,
    pub invoked: &'a Invoked,
    /// The atom-style generator (`random()` in atom-style variables, which a reduce or a dump may evaluate).
    pub atom_rng: &'a mut Option<crate::script::random::RanMars>,
    /// `thermo_modify temp ID`: the user temperature thermo's temp, ke and press use instead of thermo_temp.
    pub thermo_temp: Option<&'a str>,
    /// `thermo_modify press ID`: the user pressure thermo's press and pxx ... pyz use instead of thermo_press.
    pub thermo_press: Option<&'a str>,
    /// The fixes whose values formulas read as `f_ID` (`output_fixes.rs`).
    pub fixes: &'a [super::output_fixes::OutputFix],
    /// This partition's index from 0 (`universe->iworld`), the `part` keyword.
    pub part: usize,
}

fn err(msg: impl Into<String>) -> EvalError {
    EvalError::new(msg.into())
}

impl<'a> Env<'a> {
    /// Value of a variable as a number, the way `v_name` in a formula sees it.
    pub fn numeric_value(&mut self, name: &str) -> Result<f64, EvalError> {
        let v = self.vars.get(name).ok_or_else(|| err(format!("Invalid variable reference v_{} in variable formula", name)))?;
        match v {
            VarStyle::Equal { expr, .. } => {
                if self.depth > 64 {
                    return Err(err(format!("Variable {}: has a circular dependency", name)));
                }
                let expr = expr.clone().map_err(|m| err(name_variable_error(name, m)))?;
                self.depth += 1;
                let val = formula::eval(&expr, self).map_err(|e| err(name_variable_error(name, e.to_string())));
                self.depth -= 1;
                // LAMMPS retrieves equal variables as text (%.15g) and re-reads them with atof.
                Ok(atof(&cfmt::g(val?, 15)))
            }
            VarStyle::Internal(x) => Ok(*x),
            VarStyle::Atom { .. } | VarStyle::AtomFile { .. } => Err(err(format!("Atom-style variable {} in equal-style variable formula", name))),
            VarStyle::Format { .. } => {
                let text = self.format_value(name)?.ok_or_else(|| err(format!("Variable {}: Invalid variable evaluation in variable formula", name)))?;
                Ok(atof(&text))
            }
            other => Ok(atof(&string_value(other))),
        }
    }

    /// A format-style variable's text (`Variable::retrieve`): its equal-style variable evaluated at full precision
    /// and printed with its format; `None` when that variable is missing or not equal-style, as LAMMPS returns.
    pub fn format_value(&mut self, name: &str) -> Result<Option<String>, EvalError> {
        let Some(VarStyle::Format { var, fmt }) = self.vars.get(name) else { return Ok(None) };
        let x = match self.vars.get(var) {
            Some(VarStyle::Equal { expr, .. }) => {
                let expr = expr.clone().map_err(|m| err(name_variable_error(var, m)))?;
                formula::eval(&expr, self).map_err(|e| err(name_variable_error(var, e.to_string())))?
            }
            Some(VarStyle::Internal(x)) => *x,
            _ => return Ok(None),
        };
        cfmt::format_line(fmt, &[cfmt::Value::Float(x)]).map(Some).map_err(|_| err(format!("Variable {}: Incorrect conversion in format string", name)))
    }

    pub(crate) fn sys(&self) -> Result<&'a System, EvalError> {
        self.sys.ok_or_else(|| err("Variable evaluation before simulation box is defined"))
    }

    /// temp, ke, etotal, press, pe through thermo's computes (`Thermo::evaluate_keyword`), in its order of checks.
    /// The temperature is thermo_temp's or, after `thermo_modify temp ID`, that compute's, for press too.
    fn thermo_keyword(&mut self, word: &str, sys: &System) -> Result<f64, EvalError> {
        use ThermoCompute::*;
        let (running, step) = (self.clock.running, sys.step);
        let invoked = self.invoked;
        let temp = |env: &mut Self| invoked.thermo(Temp, running, step, || env.thermo_temperature(sys));
        let ke = |(t, dof): (f64, f64)| t * (0.5 * dof * sys.units.boltz);
        Ok(match word {
            "temp" => temp(self)?.0,
            "ke" => ke(temp(self)?),
            "pe" => invoked.thermo(Pe, running, step, || Ok((0.0, 0.0)))?.0,
            "etotal" => {
                let pe = invoked.thermo(Pe, running, step, || Ok((0.0, 0.0)))?.0;
                pe + ke(temp(self)?)
            }
            "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => {
                let k = PRESS_TENSOR.iter().position(|w| *w == word).unwrap_or(0);
                invoked.press_vector(running, step, || self.thermo_press_vector(sys))?[k]
            }
            "press" => {
                invoked
                    .thermo(Press, running, step, || {
                        if let Some(id) = self.thermo_press {
                            let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| err("Could not find thermo_modify pressure ID"))?;
                            return Ok((self.compute_scalar(c)?, 0.0));
                        }
                        // The pressure compute invokes the temperature it needs.
                        let (t, dof) = self.thermo_temperature(sys)?;
                        invoked.record(Temp, step, t, dof);
                        Ok((sys.pressure_with(dof, t), 0.0))
                    })
                    .and_then(|(p, _)| {
                        // LAMMPS's ComputePressure: during a run, only at a step whose forces tallied the virial.
                        if running && sys.virial_step != Some(step) {
                            Err(err("Virial was not tallied on needed timestep"))
                        } else {
                            Ok(p)
                        }
                    })?
            }
            _ => unreachable!("thermo_keyword is called for temp, ke, etotal, press, pe, pxx ... pyz"),
        })
    }

    /// Thermo's pressure tensor: thermo_press (every part, on thermo's temperature) or the `thermo_modify press`
    /// compute, at a step whose forces tallied the virial.
    fn thermo_press_vector(&mut self, sys: &System) -> Result<[f64; 6], EvalError> {
        if let Some(id) = self.thermo_press {
            let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| err("Could not find thermo_modify pressure ID"))?;
            let v = self.compute_vector(c)?;
            return Ok(std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)));
        }
        if sys.virial_step != Some(sys.step) {
            return Err(err("Virial was not tallied on needed timestep"));
        }
        let ke = match self.thermo_temp {
            Some(id) => self.ke_tensor_of(id)?,
            None => self.ke_tensor_of("thermo_temp")?,
        };
        Ok(crate::engine::compute::Pressure::THERMO.vector(sys.pair_virial(), Some(ke), &sys.domain))
    }

    /// Thermo's temperature and its dof: thermo_temp (`compute temp` on all) or the `thermo_modify temp` compute.
    /// `c_thermo_temp`, `c_thermo_press`, `c_thermo_pe` and their vector elements: the computes LAMMPS creates
    /// with the box (`Output::Output`: temp on all, pressure on thermo's temperature, pe), computed as thermo's
    /// keywords are. None for any other ID. `thermo_modify temp` changes the temperature of thermo_press (LAMMPS
    /// resets it there too) but not thermo_temp itself; `thermo_modify press` does not change thermo_press.
    pub fn thermo_compute(&mut self, id: &str, index: Option<usize>) -> Option<Result<f64, EvalError>> {
        if !THERMO_COMPUTES.contains(&id) {
            return None;
        }
        let sys = match self.sys() {
            Ok(s) => s,
            Err(e) => return Some(Err(e)),
        };
        let own_press = self.thermo_press.take();
        let invoked = self.invoked;
        let r = invoked.by_id(|| match (id, index) {
            ("thermo_pe", None) => self.thermo_keyword("pe", sys),
            ("thermo_pe", Some(_)) => Err(err("Mismatched compute in variable formula")),
            (_, Some(i)) if i == 0 || i > 6 => Err(err("Variable formula compute vector is accessed out-of-range")),
            ("thermo_temp", None) if self.thermo_temp.is_some() => Ok(sys.temperature()),
            ("thermo_temp", None) => self.thermo_keyword("temp", sys),
            ("thermo_temp", Some(i)) => self.ke_tensor_of("thermo_temp").map(|t| t[i - 1]),
            (_, None) => self.thermo_keyword("press", sys),
            (_, Some(i)) => self.thermo_keyword(PRESS_TENSOR[i - 1], sys),
        });
        self.thermo_press = own_press;
        Some(r)
    }

    fn thermo_temperature(&mut self, sys: &System) -> Result<(f64, f64), EvalError> {
        match self.thermo_temp {
            Some(id) => {
                let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| err("Could not find thermo_modify temperature ID"))?;
                self.temp_scalar(c)
            }
            None => Ok((sys.temperature(), sys.dof())),
        }
    }

    /// `f_ID`, `f_ID[I]`, `f_ID[I][J]` in a formula (`Variable::evaluate`'s checks, in its words).
    pub fn fix_reference(&self, id: &str, el: Element) -> Result<f64, EvalError> {
        let Some((fix, o)) = super::output_fixes::find(self.fixes, id) else {
            return Err(err(format!("Invalid fix ID '{}' in variable formula", id)));
        };
        let step = self.sys.map(|s| s.step).unwrap_or(0);
        el.check_equal(&o, self.clock.running, step).map_err(err)?;
        Ok(el.value(fix))
    }

    /// `f_ID` / `f_ID[I]` of a per-atom fix, for the atoms in storage order.
    pub fn fix_peratom(&self, id: &str, col: Option<usize>) -> Result<Vec<f64>, EvalError> {
        let sys = self.sys()?;
        let v = super::output_fixes::find(self.fixes, id).and_then(|(f, _)| f.peratom_values()).ok_or_else(|| err(format!("Fix {} does not calculate per-atom values", id)))?;
        Ok(v.column(&sys.atoms.tag, col.map_or(0, |k| k - 1)))
    }

    fn group_bit(&self, g: &str) -> Result<u32, EvalError> {
        self.sys()?.group_bit(g).ok_or_else(|| err(format!("Group ID '{}' in variable formula does not exist", g)))
    }
}

/// LAMMPS names the variable whose formula failed (`Variable a: Divide by 0 ...`), the innermost one when
/// formulas nest, except for a reference to a missing variable, which it reports bare (checked with lmp).
pub fn name_variable_error(name: &str, message: String) -> String {
    if message.starts_with("Variable ") || message.starts_with("Invalid variable reference") {
        message
    } else {
        format!("Variable {}: {}", name, message)
    }
}

/// The text `${name}` gives for non-equal styles.
pub fn string_value(v: &VarStyle) -> String {
    match v {
        VarStyle::Index { values, which } => values.get(*which).cloned().unwrap_or_default(),
        VarStyle::Loop { first, last, which, pad } => {
            let val = first + *which as i64;
            if *pad > 0 {
                let width = last.to_string().len();
                format!("{:0width$}", val, width = width)
            } else {
                val.to_string()
            }
        }
        VarStyle::Str(s) => s.clone(),
        VarStyle::Internal(x) => cfmt::g(*x, 15),
        VarStyle::Equal { text, .. } | VarStyle::Atom { text, .. } => text.clone(),
        VarStyle::World { values, which } | VarStyle::Universe { values, which } => values.get(*which).cloned().unwrap_or_default(),
        VarStyle::ULoop { which, pad, .. } => format!("{:0width$}", which + 1, width = *pad),
        VarStyle::Getenv(name) => std::env::var(name).unwrap_or_default(),
        VarStyle::File(r) => r.value.clone(),
        // Evaluated by `Env::format_value`; atomfile values are per atom.
        VarStyle::Format { .. } | VarStyle::AtomFile { .. } => String::new(),
    }
}

/// C `atof`: the longest numeric prefix, 0 when there is none.
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    let b = t.as_bytes();
    let mut end = 0;
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let lower = t.to_ascii_lowercase();
    let rest = &lower[i..];
    if rest.starts_with("inf") || rest.starts_with("nan") {
        let v = if rest.starts_with("inf") { f64::INFINITY } else { f64::NAN };
        return if b.first() == Some(&b'-') { -v } else { v };
    }
    let mut digits = false;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
        digits = true;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
            digits = true;
        }
    }
    if digits {
        end = i;
        if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut k = i + 1;
            if k < b.len() && (b[k] == b'+' || b[k] == b'-') {
                k += 1;
            }
            let ds = k;
            while k < b.len() && b[k].is_ascii_digit() {
                k += 1;
            }
            if k > ds {
                end = k;
            }
        }
    }
    t[..end].parse().unwrap_or(0.0)
}

impl FormulaEnv for Env<'_> {
    fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
        self.numeric_value(name)
    }

    fn keyword(&mut self, word: &str) -> Result<f64, EvalError> {
        let clock = self.clock;
        let sys = self.sys()?;
        let d = &sys.domain;
        Ok(match word {
            "step" => sys.step as f64,
            "elapsed" => {
                if !clock.running {
                    return Err(err("This variable thermo keyword cannot be used between runs"));
                }
                (sys.step - clock.firststep) as f64
            }
            "elaplong" => {
                if !clock.running {
                    return Err(err("This variable thermo keyword cannot be used between runs"));
                }
                (sys.step - clock.beginstep) as f64
            }
            "dt" => sys.dt,
            "cpu" => {
                if !clock.running {
                    return Err(err("This variable thermo keyword cannot be used between runs"));
                }
                clock.started.map(|t| t.elapsed().as_secs_f64()).unwrap_or(0.0)
            }
            "cpuremain" => {
                if !clock.running {
                    return Err(err("This variable thermo keyword cannot be used between runs"));
                }
                // `Thermo::compute_cpuremain`: the time so far scaled by the steps left over the steps done, 0 on
                // the run's first step.
                let done = sys.step - clock.firststep;
                let elapsed = clock.started.map(|t| t.elapsed().as_secs_f64()).unwrap_or(0.0);
                if done == 0 {
                    0.0
                } else {
                    elapsed * (clock.laststep - sys.step) as f64 / done as f64
                }
            }
            "part" => self.part as f64,
            "time" => sys.time(),
            "atoms" => sys.atoms.len() as f64,
            "temp" | "ke" | "etotal" | "press" | "pe" | "pxx" | "pyy" | "pzz" | "pxy" | "pxz" | "pyz" => return self.thermo_keyword(word, sys).map(|x| if self.norm && crate::outputs::thermo::column(word).is_some_and(|c| c.extensive) { x / sys.atoms.len().max(1) as f64 } else { x }),
            "evdwl" | "ecoul" | "epair" | "emol" | "ebond" | "eangle" | "edihed" | "eimp" | "elong" | "etail" => {
                // LAMMPS: the energy must have been tallied at this step (eflag; the same steps as the virial here),
                // then thermo must use pe (not for etail). Granular pairs have no energy.
                if sys.virial_step != Some(sys.step) {
                    return Err(err("Energy was not tallied on needed timestep"));
                }
                if word != "etail" && !self.invoked.ready.get()[ThermoCompute::Pe as usize] {
                    return Err(err("Thermo keyword in variable requires thermo to use/init pe"));
                }
                0.0
            }
            "vol" => d.volume(),
            "lx" => d.hi[0] - d.lo[0],
            "ly" => d.hi[1] - d.lo[1],
            "lz" => d.hi[2] - d.lo[2],
            "xlo" => d.lo[0],
            "xhi" => d.hi[0],
            "ylo" => d.lo[1],
            "yhi" => d.hi[1],
            "zlo" => d.lo[2],
            "zhi" => d.hi[2],
            "xy" => d.xy,
            "xz" => d.xz,
            "yz" => d.yz,
            w @ ("cella" | "cellb" | "cellc" | "cellalpha" | "cellbeta" | "cellgamma") => d.cell(w),
            "nbuild" => sys.neighbor.nbuilds as f64,
            "ndanger" => sys.neighbor.ndanger as f64,
            _ => return Err(err(format!("Invalid thermo keyword '{}' in variable formula", word))),
        })
        .map(|x| if self.norm && crate::outputs::thermo::column(word).is_some_and(|c| c.extensive) { x / sys.atoms.len().max(1) as f64 } else { x })
    }

    fn group_function(&mut self, func: &str, args: &[String]) -> Result<f64, EvalError> {
        let g = args.first().ok_or_else(|| err(format!("Invalid group function {}() in variable formula", func)))?;
        let bit = self.group_bit(g)?;
        // The optional region is the last argument: count(g,R), mass(g,R), ke(g,R), xcm(g,dim,R), vcm(g,dim,R),
        // fcm(g,dim,R), bound(g,xmin,R).
        let region_at = match (func, args.len()) {
            ("count" | "mass" | "ke", 2) => Some(1),
            ("xcm" | "vcm" | "fcm" | "bound", 3) => Some(2),
            _ => None,
        };
        let region = match region_at {
            Some(k) => {
                let r = self.regions.iter().find(|r| r.id == args[k]).ok_or_else(|| err(format!("Region ID '{}' in variable formula does not exist", args[k])))?;
                if r.dynamic() {
                    return Err(err(format!("sablier does not evaluate the moving region {} inside a variable formula", args[k])));
                }
                Some(r)
            }
            None => None,
        };
        let sys = self.sys()?;
        let a = &sys.atoms;
        let sel = |i: usize| a.mask[i] & bit != 0 && region.is_none_or(|r| r.matches(&a.x[i]));
        let dim = |k: usize| -> Result<usize, EvalError> {
            match args.get(k).map(|s| s.as_str()) {
                Some("x") => Ok(0),
                Some("y") => Ok(1),
                Some("z") => Ok(2),
                _ => Err(err(format!("Invalid group function {}() in variable formula", func))),
            }
        };
        let n = a.len();
        Ok(match func {
            "count" => (0..n).filter(|&i| sel(i)).count() as f64,
            "mass" => (0..n).filter(|&i| sel(i)).map(|i| a.rmass[i]).sum(),
            "ke" => 0.5 * (0..n).filter(|&i| sel(i)).map(|i| a.rmass[i] * a.v[i].norm_squared()).sum::<f64>(),
            "xcm" | "vcm" | "fcm" => {
                let k = dim(1)?;
                let mut s = 0.0;
                let mut m = 0.0;
                for i in (0..n).filter(|&i| sel(i)) {
                    match func {
                        "xcm" => {
                            let u = sys.domain.unmap(&a.x[i], &a.image[i]);
                            s += u[k] * a.rmass[i];
                            m += a.rmass[i];
                        }
                        "vcm" => {
                            s += a.v[i][k] * a.rmass[i];
                            m += a.rmass[i];
                        }
                        _ => {
                            s += a.f[i][k];
                            m = 1.0;
                        }
                    }
                }
                if m > 0.0 {
                    s / m
                } else {
                    0.0
                }
            }
            "bound" => {
                let which = args.get(1).map(|s| s.as_str()).unwrap_or("");
                let (k, hi) = match which {
                    "xmin" => (0, false),
                    "xmax" => (0, true),
                    "ymin" => (1, false),
                    "ymax" => (1, true),
                    "zmin" => (2, false),
                    "zmax" => (2, true),
                    _ => return Err(err("Invalid group function bound() in variable formula")),
                };
                let it = (0..n).filter(|&i| sel(i)).map(|i| a.x[i][k]);
                if hi {
                    it.fold(-1.0e20, f64::max)
                } else {
                    it.fold(1.0e20, f64::min)
                }
            }
            _ => return Err(err(format!("Invalid group function {}() in variable formula", func))),
        })
    }

    fn step_clock(&self) -> Result<StepClock, EvalError> {
        let sys = self.sys()?;
        if !self.clock.running {
            return Err(err("between runs"));
        }
        Ok(StepClock { step: sys.step, beginstep: self.clock.beginstep, endstep: self.clock.endstep, dt: sys.dt })
    }

    fn random_uniform(&mut self, seed: i64) -> f64 {
        self.rng.uniform(seed)
    }

    fn random_gaussian(&mut self, seed: i64) -> f64 {
        self.rng.gaussian(seed)
    }

    fn compute_or_fix(&mut self, kind: char, id: &str, index: Option<usize>) -> Result<f64, EvalError> {
        if kind == 'c' {
            if let Some(c) = self.computes.iter().find(|c| c.id == id) {
                // Variable::evaluate's cases for an equal-style formula, in its words.
                let shape = c.shape();
                match index {
                    None if shape.scalar => {}
                    None if shape.vector > 0 => return Err(err("Compute global vector in equal-style variable formula")),
                    None if shape.peratom.is_some() => return Err(err("Per-atom compute in equal-style variable formula")),
                    Some(i) if shape.vector > 0 && i > shape.vector => return Err(err("Variable formula compute vector is accessed out-of-range")),
                    Some(i) if shape.peratom == Some(0) => {
                        // c_ID[i] of a per-atom vector: the value of the atom with ID i (`peratom2global`), 0 if none.
                        let sys = self.sys()?;
                        let col = self.compute_peratom(c)?;
                        return Ok(sys.atoms.tag.iter().position(|&t| t == i as i64).map(|k| col[0][k]).unwrap_or(0.0));
                    }
                    Some(_) if shape.vector == 0 => return Err(err("Mismatched compute in variable formula")),
                    None => return Err(err("Mismatched compute in variable formula")),
                    _ => {}
                }
                return self.compute_reference(c, index);
            }
        }
        if kind == 'c' {
            if let Some(r) = self.thermo_compute(id, index) {
                return r;
            }
        }
        if kind == 'f' {
            let el = index.map_or(Element::Scalar, Element::Vector);
            return self.fix_reference(id, el);
        }
        let what = if kind == 'c' { "Compute" } else { "Fix" };
        Err(err(format!("Invalid {} ID '{}' in variable formula", what.to_lowercase(), id)))
    }

    fn compute_or_fix_array(&mut self, kind: char, id: &str, i: usize, j: usize) -> Result<f64, EvalError> {
        if kind == 'c' {
            if let Some(c) = self.computes.iter().find(|c| c.id == id) {
                let cols = c.shape().array;
                if cols == 0 {
                    return Err(err("Mismatched compute in variable formula"));
                }
                if j == 0 || j > cols {
                    return Err(err("Variable formula compute array is accessed out-of-range"));
                }
                return self.compute_array_element(c, i, j);
            }
            return Err(err(format!("Invalid compute ID '{}' in variable formula", id)));
        }
        if kind == 'f' {
            return self.fix_reference(id, Element::Array(i, j));
        }
        Err(err(format!("Array reference {kind}_{id}[][] in variable formula is not supported")))
    }
}
