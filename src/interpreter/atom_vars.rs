//! Atom-style variables evaluated atom by atom (`Variable::compute_atom`): the formula sees each atom's
//! own `x`, `radius`, `type` … and `random()`/`normal()` draw from the separate atom generator, one
//! number per atom in storage order, so a deck's random diameters and velocities follow LAMMPS's recipe.

use crate::script::eval::{EvalError, FormulaEnv, StepClock};
use crate::script::random::RanMars;

use super::env::Env;
use super::error::{DeckError, ErrorKind};
use super::variables::VarStyle;
use super::Interpreter;

struct AtomEnv<'a, 'b> {
    inner: &'b mut Env<'a>,
    i: usize,
    depth: usize,
    /// The per-atom computes the formula has read, computed once for all atoms (LAMMPS invokes them once).
    peratom: &'b mut std::collections::HashMap<String, Vec<Vec<f64>>>,
}

impl FormulaEnv for AtomEnv<'_, '_> {
    fn variable(&mut self, name: &str) -> Result<f64, EvalError> {
        if let Some(VarStyle::Atom { expr, .. }) = self.inner.vars.get(name) {
            if self.depth > 64 {
                return Err(EvalError::new(format!("Variable {} references itself", name)));
            }
            let expr = expr.clone().map_err(|m| EvalError::new(super::env::name_variable_error(name, m)))?;
            self.depth += 1;
            let v = crate::script::formula::eval(&expr, self);
            self.depth -= 1;
            return v;
        }
        if let Some(VarStyle::AtomFile { values, .. }) = self.inner.vars.get(name) {
            let tag = self.inner.sys()?.atoms.tag[self.i];
            return Ok(values.get(&tag).copied().unwrap_or(0.0));
        }
        self.inner.variable(name)
    }
    fn keyword(&mut self, word: &str) -> Result<f64, EvalError> {
        self.inner.keyword(word)
    }
    fn group_function(&mut self, func: &str, args: &[String]) -> Result<f64, EvalError> {
        self.inner.group_function(func, args)
    }
    fn step_clock(&self) -> Result<StepClock, EvalError> {
        self.inner.step_clock()
    }
    fn random_uniform(&mut self, seed: i64) -> f64 {
        self.inner.atom_rng.get_or_insert_with(|| RanMars::new(seed)).uniform()
    }
    fn random_gaussian(&mut self, seed: i64) -> f64 {
        self.inner.atom_rng.get_or_insert_with(|| RanMars::new(seed)).gaussian()
    }
    fn compute_or_fix(&mut self, kind: char, id: &str, index: Option<usize>) -> Result<f64, EvalError> {
        // A per-atom compute gives this atom's value: `c_ID` of a per-atom vector, `c_ID[N]` of an array's column.
        let computes = self.inner.computes;
        if let Some(c) = computes.iter().filter(|_| kind == 'c').find(|c| c.id == id) {
            // `Variable::evaluate` tries a global scalar before a per-atom vector: `c_ID` of a chunk/atom (which has
            // both) is Nchunk for every atom, as in LAMMPS.
            let scalar_first = index.is_none() && c.shape().scalar;
            if let Some(cols) = c.shape().peratom.filter(|_| !scalar_first) {
                let k = match (cols, index) {
                    (0, None) => 0,
                    (n, Some(k)) if n > 0 && (1..=n).contains(&k) => k - 1,
                    (n, Some(_)) if n > 0 => return Err(EvalError::new("Variable formula compute array is accessed out-of-range")),
                    _ => return Err(EvalError::new("Mismatched compute in variable formula")),
                };
                if !self.peratom.contains_key(id) {
                    let v = self.inner.compute_peratom(c)?;
                    self.peratom.insert(id.to_string(), v);
                }
                return Ok(self.peratom[id][k][self.i]);
            }
        }
        // A per-atom fix (ave/atom, store/state) likewise, current at multiples of its `peratom_freq` during a run.
        if let Some(o) = super::output_fixes::find(self.inner.fixes, id).map(|(_, o)| o).filter(|o| kind == 'f' && o.peratom.is_some()) {
            let cols = o.peratom.unwrap_or(0);
            let k = match (cols, index) {
                (0, None) => 0,
                (n, Some(k)) if n > 0 && (1..=n).contains(&k) => k - 1,
                (n, Some(_)) if n > 0 => return Err(EvalError::new("Variable formula fix array is accessed out-of-range")),
                _ => return Err(EvalError::new("Mismatched fix in variable formula")),
            };
            let step = self.inner.sys()?.step;
            if self.inner.clock.running && o.peratom_freq > 0 && step % o.peratom_freq != 0 {
                return Err(EvalError::new("Fix in variable not computed at compatible time"));
            }
            // Fix IDs hold no spaces, so this key cannot be a compute's.
            let key = format!("fix {id}");
            if !self.peratom.contains_key(&key) {
                let v = (0..cols.max(1)).map(|c| self.inner.fix_peratom(id, Some(c + 1))).collect::<Result<Vec<_>, _>>()?;
                self.peratom.insert(key.clone(), v);
            }
            return Ok(self.peratom[&key][k][self.i]);
        }
        self.inner.compute_or_fix(kind, id, index)
    }
    fn atom_value(&mut self, name: &str, id: usize) -> Result<f64, EvalError> {
        self.inner.atom_value(name, id)
    }
    fn atom_vector(&mut self, name: &str) -> Result<f64, EvalError> {
        let sys = self.inner.sys.ok_or_else(|| EvalError::new("Variable evaluation before simulation box is defined"))?;
        let a = &sys.atoms;
        let i = self.i;
        Ok(match name {
            "id" => a.tag[i] as f64,
            "type" => a.kind[i] as f64,
            "mass" => a.rmass[i],
            "radius" => a.radius[i],
            "x" => a.x[i][0],
            "y" => a.x[i][1],
            "z" => a.x[i][2],
            "vx" => a.v[i][0],
            "vy" => a.v[i][1],
            "vz" => a.v[i][2],
            "fx" => a.f[i][0],
            "fy" => a.f[i][1],
            "fz" => a.f[i][2],
            _ => return Err(EvalError::new(format!("Invalid atom vector {} in variable formula", name))),
        })
    }
}

impl Env<'_> {
    /// Values of atom-style variable `name` for every atom (0 outside the group bit), evaluated in storage order
    /// as LAMMPS does (`Variable::compute_atom`), which fixes the order random numbers are drawn in.
    pub fn atom_values(&mut self, name: &str, groupbit: u32) -> Result<Vec<f64>, EvalError> {
        let expr = match self.vars.get(name) {
            Some(VarStyle::Atom { expr, .. }) => expr.clone().map_err(|m| EvalError::new(super::env::name_variable_error(name, m)))?,
            Some(VarStyle::AtomFile { values, .. }) => {
                let a = &self.sys()?.atoms;
                return Ok((0..a.len()).map(|i| if a.mask[i] & groupbit == 0 { 0.0 } else { values.get(&a.tag[i]).copied().unwrap_or(0.0) }).collect());
            }
            _ => return Err(EvalError::new(format!("Variable {} is not atom-style", name))),
        };
        let sys = self.sys()?;
        let n = sys.atoms.len();
        let mut out = vec![0.0; n];
        let mut peratom = std::collections::HashMap::new();
        for (i, slot) in out.iter_mut().enumerate() {
            if sys.atoms.mask[i] & groupbit == 0 {
                continue;
            }
            let mut env = AtomEnv { inner: self, i, depth: 0, peratom: &mut peratom };
            *slot = crate::script::formula::eval(&expr, &mut env).map_err(|e| EvalError::new(super::env::name_variable_error(name, e.to_string())))?;
        }
        Ok(out)
    }
}

impl Interpreter {
    /// Values of atom-style variable `name` for every atom (0 outside the group bit), `Env::atom_values`.
    pub fn eval_atom_variable(&mut self, name: &str, groupbit: u32) -> Result<Vec<f64>, DeckError> {
        if !self.is_atom_variable(name) {
            return Err(DeckError::illegal(format!("Variable {} is not atom-style", name)));
        }
        self.env().atom_values(name, groupbit).map_err(|e| DeckError::new(ErrorKind::Script(e.message)))
    }

    /// Whether `name` is an atom-style variable (for `v_name` arguments of set, velocity ...).
    pub fn is_atom_variable(&self, name: &str) -> bool {
        matches!(self.vars.get(name), Some(VarStyle::Atom { .. } | VarStyle::AtomFile { .. }))
    }
}
