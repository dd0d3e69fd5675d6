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
    inner: Env<'a>,
    rng: &'b mut Option<RanMars>,
    i: usize,
    depth: usize,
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
        self.rng.get_or_insert_with(|| RanMars::new(seed)).uniform()
    }
    fn random_gaussian(&mut self, seed: i64) -> f64 {
        self.rng.get_or_insert_with(|| RanMars::new(seed)).gaussian()
    }
    fn compute_or_fix(&mut self, kind: char, id: &str, index: Option<usize>) -> Result<f64, EvalError> {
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

impl Interpreter {
    /// Values of atom-style variable `name` for every atom (0 outside the group bit), evaluated in
    /// storage order as LAMMPS does, which fixes the order random numbers are drawn in.
    pub fn eval_atom_variable(&mut self, name: &str, groupbit: u32) -> Result<Vec<f64>, DeckError> {
        let expr = match self.vars.get(name) {
            Some(VarStyle::Atom { expr, .. }) => expr.clone().map_err(|m| DeckError::new(ErrorKind::Script(super::env::name_variable_error(name, m))))?,
            _ => return Err(DeckError::illegal(format!("Variable {} is not atom-style", name))),
        };
        let n = self.sys.as_ref().map(|s| s.atoms.len()).unwrap_or(0);
        let mut out = vec![0.0; n];
        let norm = self.thermo_norm();
        for (i, slot) in out.iter_mut().enumerate() {
            let inside = self.sys.as_ref().is_some_and(|s| s.atoms.mask[i] & groupbit != 0);
            if !inside {
                continue;
            }
            let inner = Env { vars: &self.vars, computes: &self.computes, sys: self.sys.as_ref(), regions: &self.regions, clock: self.clock, rng: &mut self.rng, norm, depth: 0, invoked: &self.invoked };
            let mut env = AtomEnv { inner, rng: &mut self.atom_rng, i, depth: 0 };
            *slot = crate::script::formula::eval(&expr, &mut env).map_err(|e| DeckError::new(ErrorKind::Script(super::env::name_variable_error(name, e.to_string()))))?;
        }
        Ok(out)
    }

    /// Whether `name` is an atom-style variable (for `v_name` arguments of set, velocity ...).
    pub fn is_atom_variable(&self, name: &str) -> bool {
        matches!(self.vars.get(name), Some(VarStyle::Atom { .. }))
    }
}
