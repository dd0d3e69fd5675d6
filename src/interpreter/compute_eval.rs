//! Invoking the computes for outputs and formulas (`Compute::compute_scalar`, `compute_vector`,
//! `compute_peratom` as thermo, dumps, variables and `compute reduce` call them): the engine's sums over the
//! state, with what only the interpreter has (other computes, atom-style variables, the run's clock).
//! A compute is evaluated when an output or a formula asks for it, never otherwise.

use crate::engine::compute::{Compute, ComputeError, ComputeKind, Ctx, ReduceInput, TempStyle};
use crate::engine::system::System;
use crate::script::eval::EvalError;

use super::env::Env;
use super::error::DeckError;
use super::Interpreter;

fn err(e: ComputeError) -> EvalError {
    EvalError::new(e.0)
}

pub fn ctx<'a>(sys: &'a System, regions: &'a [crate::engine::region::Region]) -> Ctx<'a> {
    Ctx {
        atoms: &sys.atoms,
        domain: &sys.domain,
        regions,
        list: &sys.neighbor.list,
        dimension: sys.domain.dimension,
        boltz: sys.units.boltz,
        mvv2e: 1.0,
        virial_atom: (&sys.virial_atom, sys.virial_atom_step),
        step: sys.step,
    }
}

/// The region of a temp/sphere's temp/region bias (`ComputeTempSphere::init`'s checks, in its words).
fn bias_region<'a>(computes: &'a [Compute], c: &Compute) -> Result<Option<&'a str>, String> {
    let ComputeKind::Temp(t) = &c.kind else { return Ok(None) };
    let TempStyle::Sphere { bias: Some(id), .. } = &t.style else { return Ok(None) };
    let b = computes.iter().find(|k| &k.id == id).ok_or("Could not find compute ID for temperature bias")?;
    let Some(bt) = b.temperature() else { return Err("Bias compute does not calculate temperature".into()) };
    let TempStyle::Region(rid) = &bt.style else { return Err("Bias compute does not calculate a velocity bias".into()) };
    if b.groupbit != c.groupbit {
        return Err("Bias compute group does not match compute group".into());
    }
    Ok(Some(rid))
}

impl Env<'_> {
    /// A temperature's scalar and degrees of freedom.
    pub fn temp_scalar(&mut self, c: &Compute) -> Result<(f64, f64), EvalError> {
        let sys = self.sys()?;
        let ComputeKind::Temp(t) = &c.kind else { return Err(EvalError::new("Thermo_modify temperature ID does not compute temperature")) };
        let bias = bias_region(self.computes, c).map_err(EvalError::new)?;
        t.scalar(c, &ctx(sys, self.regions), bias).map_err(err)
    }

    /// `c_ID` (index None) or `c_ID[i]` (1-based) of a global scalar or vector, computed during a run and
    /// recorded, the recorded value between runs (`Invoked::user`).
    pub fn compute_reference(&mut self, c: &Compute, index: Option<usize>) -> Result<f64, EvalError> {
        let sys = self.sys()?;
        let key = match index {
            Some(i) => format!("{}[{}]", c.id, i),
            None => c.id.clone(),
        };
        let invoked = self.invoked;
        let (running, step) = (self.clock.running, sys.step);
        invoked.user(&key, running, step, || match index {
            None => self.compute_scalar(c),
            Some(i) => self.compute_vector(c)?.get(i.wrapping_sub(1)).copied().ok_or_else(|| EvalError::new("Compute vector is accessed out-of-range")),
        })
    }

    /// `c_ID` / `c_ID[i]` of a fix's input (ave/time, ave/histo): the user's compute of that ID, else a thermo
    /// compute (`Env::thermo_compute`).
    pub fn compute_by_id(&mut self, id: &str, index: Option<usize>) -> Result<f64, EvalError> {
        if let Some(c) = self.computes.iter().find(|c| c.id == id) {
            return self.compute_reference(c, index);
        }
        self.thermo_compute(id, index).unwrap_or_else(|| Err(EvalError::new(format!("Could not find compute ID {}", id))))
    }

    /// The global vector of compute `id` as a `mode vector` input reads it: the user's compute of that ID, else
    /// thermo_temp's or thermo_press's six elements.
    pub fn compute_vector_by_id(&mut self, id: &str) -> Result<Vec<f64>, EvalError> {
        if let Some(c) = self.computes.iter().find(|c| c.id == id) {
            return self.compute_vector(c);
        }
        (1..=6).map(|i| self.compute_by_id(id, Some(i))).collect()
    }

    /// `c_ID[i][j]` (1-based) of a global array, computed during a run, the last invocation's array between runs
    /// if it was at this step (any element of it: LAMMPS's `invoked_array` is the compute's, not the element's);
    /// a row beyond the array's current rows is 0 (arrays whose rows vary with the step, as LAMMPS reads them
    /// in thermo and formulas).
    pub fn compute_array_element(&mut self, c: &Compute, i: usize, j: usize) -> Result<f64, EvalError> {
        let sys = self.sys()?;
        let rows = match &c.kind {
            ComputeKind::ComChunk(cc) if !self.clock.running => cc.current(sys.step).ok_or_else(|| EvalError::new("Compute used in variable between runs is not current"))?,
            _ => self.compute_array(c)?,
        };
        Ok(rows.get(i.wrapping_sub(1)).and_then(|r| r.get(j.wrapping_sub(1))).copied().unwrap_or(0.0))
    }

    /// The global array (`compute_array`): a row per chunk.
    pub fn compute_array(&mut self, c: &Compute) -> Result<Vec<[f64; 3]>, EvalError> {
        let ComputeKind::ComChunk(cc) = &c.kind else { return Err(EvalError::new(format!("Compute {} does not compute a global array", c.id))) };
        let ch = self.computes.iter().find(|k| k.id == cc.chunk).ok_or_else(|| EvalError::new("Chunk/atom compute does not exist for compute com/chunk"))?;
        let ComputeKind::ChunkAtom(chunk) = &ch.kind else { return Err(EvalError::new("Compute com/chunk does not use chunk/atom compute")) };
        let values = self.chunk_values(chunk.source(), ch.groupbit)?;
        let sys = self.sys()?;
        Ok(cc.array(&ctx(sys, self.regions), c.groupbit, chunk, values.as_deref()))
    }

    /// The global scalar (`compute_scalar`).
    pub fn compute_scalar(&mut self, c: &Compute) -> Result<f64, EvalError> {
        let sys = self.sys()?;
        if let Some(x) = c.simple_scalar(&sys.atoms, 1.0) {
            return Ok(x);
        }
        match &c.kind {
            ComputeKind::Temp(_) => Ok(self.temp_scalar(c)?.0),
            ComputeKind::Reduce(r) if r.inputs.len() == 1 => Ok(self.reduce(c)?[0]),
            ComputeKind::ChunkAtom(ch) => {
                let values = self.chunk_values(ch.source(), c.groupbit)?;
                let sys = self.sys()?;
                let cx = ctx(sys, self.regions);
                ch.peratom(&cx, values.as_deref());
                Ok(ch.state.borrow().nchunk as f64)
            }
            ComputeKind::Pressure(p) => {
                virial_tallied(sys)?;
                let kinetic = match (&p.temp, p.ke) {
                    (Some(id), true) => Some(self.temperature_of(id)?),
                    _ => None,
                };
                Ok(p.scalar(sys.pair_virial(), kinetic, sys.units.boltz, &sys.domain))
            }
            _ => Err(EvalError::new(format!("Compute {} does not compute a global scalar", c.id))),
        }
    }

    /// The global vector (`compute_vector`).
    pub fn compute_vector(&mut self, c: &Compute) -> Result<Vec<f64>, EvalError> {
        let sys = self.sys()?;
        match &c.kind {
            ComputeKind::Temp(t) => {
                let bias = bias_region(self.computes, c).map_err(EvalError::new)?;
                Ok(t.vector(c, &ctx(sys, self.regions), bias).map_err(err)?.to_vec())
            }
            ComputeKind::Reduce(r) if r.inputs.len() > 1 => self.reduce(c),
            ComputeKind::Msd(m) => Ok(m.vector(&ctx(sys, self.regions), c.groupbit).to_vec()),
            ComputeKind::Pressure(p) => {
                virial_tallied(sys)?;
                let ke = match (&p.temp, p.ke) {
                    (Some(id), true) => Some(self.ke_tensor_of(id)?),
                    _ => None,
                };
                Ok(p.vector(sys.pair_virial(), ke, &sys.domain).to_vec())
            }
            _ => Err(EvalError::new(format!("Compute {} does not compute a global vector", c.id))),
        }
    }

    /// A temperature by ID for a pressure or stress (`thermo_temp` is thermo's own, `compute temp` on all): its
    /// scalar and degrees of freedom.
    pub fn temperature_of(&mut self, id: &str) -> Result<(f64, f64), EvalError> {
        let sys = self.sys()?;
        if id == "thermo_temp" {
            return Ok((sys.temperature(), sys.dof()));
        }
        let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| EvalError::new("Could not find compute pressure temperature ID"))?;
        self.temp_scalar(c)
    }

    /// A temperature's kinetic energy tensor by ID (`compute_vector`), `thermo_temp` included.
    pub fn ke_tensor_of(&mut self, id: &str) -> Result<[f64; 6], EvalError> {
        let sys = self.sys()?;
        if id == "thermo_temp" {
            let all = Compute { id: id.to_string(), group: "all".into(), groupbit: 1, kind: ComputeKind::Temp(crate::engine::compute::Temp::new(TempStyle::Plain, sys.domain.dimension)) };
            let ComputeKind::Temp(t) = &all.kind else { return Ok([0.0; 6]) };
            return t.vector(&all, &ctx(sys, self.regions), None).map_err(err);
        }
        let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| EvalError::new("Could not find compute pressure temperature ID"))?;
        let v = self.compute_vector(c)?;
        Ok(std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0)))
    }

    /// The region of a temperature's velocity bias (temp/region, or temp/sphere's temp/region bias), for the
    /// kinetic part of a stress/atom (`remove_bias`).
    fn bias_of(&self, id: &str) -> Result<Option<&str>, EvalError> {
        let Some(c) = self.computes.iter().find(|c| c.id == id) else { return Ok(None) };
        match &c.kind {
            ComputeKind::Temp(t) => match &t.style {
                TempStyle::Region(rid) => Ok(Some(rid)),
                _ => bias_region(self.computes, c).map_err(EvalError::new),
            },
            _ => Ok(None),
        }
    }

    /// The per-atom columns (`compute_peratom`): one vector per column, one value per stored atom.
    pub fn compute_peratom(&mut self, c: &Compute) -> Result<Vec<Vec<f64>>, EvalError> {
        let sys = self.sys()?;
        if let ComputeKind::StressAtom(st) = &c.kind {
            let bias = match &st.temp {
                Some(id) if st.ke => self.bias_of(id)?,
                _ => None,
            };
            return st.columns(c, &ctx(sys, self.regions), bias).map_err(err);
        }
        if let ComputeKind::ChunkAtom(ch) = &c.kind {
            let values = self.chunk_values(ch.source(), c.groupbit)?;
            let sys = self.sys()?;
            return Ok(vec![ch.peratom(&ctx(sys, self.regions), values.as_deref())]);
        }
        c.peratom(&ctx(sys, self.regions)).ok_or_else(|| EvalError::new(format!("Compute {} does not compute per-atom values", c.id)))
    }

    /// One per-atom column: `c_ID` (col None: the vector, or an array's first column) or `c_ID[col]` (1-based).
    pub fn peratom_column(&mut self, id: &str, col: Option<usize>) -> Result<Vec<f64>, EvalError> {
        let c = self.computes.iter().find(|c| c.id == id).ok_or_else(|| EvalError::new(format!("Could not find compute ID {}", id)))?;
        let mut cols = self.compute_peratom(c)?;
        let k = col.unwrap_or(1).wrapping_sub(1);
        if k >= cols.len() {
            return Err(EvalError::new("Compute array is accessed out-of-range"));
        }
        Ok(cols.swap_remove(k))
    }

    /// compute reduce / reduce/region: each input's per-atom values, then the reduction over the selected atoms.
    fn reduce(&mut self, c: &Compute) -> Result<Vec<f64>, EvalError> {
        let ComputeKind::Reduce(r) = &c.kind else { return Err(EvalError::new("not a reduce")) };
        let sys = self.sys()?;
        let a = &sys.atoms;
        let region = match &r.region {
            Some(id) => Some(self.regions.iter().find(|g| &g.id == id).ok_or_else(|| EvalError::new("Region ID for compute reduce/region does not exist"))?),
            None => None,
        };
        let selected: Vec<bool> = (0..a.len()).map(|i| a.mask[i] & c.groupbit != 0 && region.is_none_or(|g| g.matches(&a.x[i]))).collect();
        let mut inputs = Vec::with_capacity(r.inputs.len());
        for input in &r.inputs {
            inputs.push(match input {
                ReduceInput::Attr(attr) => (0..a.len()).map(|i| attr.value(a, i)).collect(),
                ReduceInput::Compute { id, col } => self.peratom_column(id, *col)?,
                ReduceInput::Fix { id, col } => {
                    // `ComputeReduce::compute_one`: a fix's per-atom values are current only on its own steps.
                    let freq = super::output_fixes::find(self.fixes, id).map(|(_, o)| o.peratom_freq).ok_or_else(|| EvalError::new("Fix ID for compute reduce does not exist"))?;
                    if freq > 0 && sys.step % freq != 0 {
                        return Err(EvalError::new("Fix used in compute reduce not computed at compatible time"));
                    }
                    self.fix_peratom(id, *col)?
                }
                ReduceInput::Variable(name) => self.atom_values(name, c.groupbit)?,
            });
        }
        Ok(r.values(&inputs, &selected))
    }
}

/// `ComputePressure`'s check: the forces of this step tallied the virial (`update->vflag_global`).
fn virial_tallied(sys: &System) -> Result<(), EvalError> {
    match sys.virial_step == Some(sys.step) {
        true => Ok(()),
        false => Err(EvalError::new("Virial was not tallied on needed timestep")),
    }
}

/// A dump column or reduce input that the interpreter evaluates: `c_ID`, `c_ID[N]`, `v_name`.
#[derive(Clone, Debug, PartialEq)]
pub enum AtomSource {
    Compute { id: String, col: Option<usize> },
    Fix { id: String, col: Option<usize> },
    Variable(String),
}

impl AtomSource {
    /// `c_ID`, `c_ID[N]`, `f_ID`, `f_ID[N]` or `v_name`; None for other words. `[*]` is expanded by the caller.
    pub fn parse(word: &str) -> Option<AtomSource> {
        if let Some(name) = word.strip_prefix("v_") {
            return Some(AtomSource::Variable(name.to_string()));
        }
        let (fix, rest) = match word.strip_prefix("c_") {
            Some(rest) => (false, rest),
            None => (true, word.strip_prefix("f_")?),
        };
        let (id, col) = match rest.split_once('[') {
            Some((id, tail)) => (id.to_string(), Some(tail.strip_suffix(']')?.parse().ok()?)),
            None => (rest.to_string(), None),
        };
        Some(if fix { AtomSource::Fix { id, col } } else { AtomSource::Compute { id, col } })
    }

    pub fn values(&self, env: &mut Env, groupbit: u32) -> Result<Vec<f64>, EvalError> {
        match self {
            AtomSource::Compute { id, col } => env.peratom_column(id, *col),
            AtomSource::Fix { id, col } => env.fix_peratom(id, *col),
            AtomSource::Variable(name) => env.atom_values(name, groupbit),
        }
    }
}

/// What is wrong with a per-atom reference `c_ID` / `c_ID[N]`, if anything; the callers word it as LAMMPS does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeratomProblem {
    Missing,
    NotPeratom,
    NotVector,
    NotArray,
    OutOfRange,
}

pub fn peratom_problem(computes: &[Compute], id: &str, col: Option<usize>) -> Option<PeratomProblem> {
    // The thermo computes exist for LAMMPS too: they are there, but not per-atom.
    let Some(shape) = super::env::compute_shape(computes, id) else { return Some(PeratomProblem::Missing) };
    match (shape.peratom, col) {
        (None, _) => Some(PeratomProblem::NotPeratom),
        (Some(0), Some(_)) => Some(PeratomProblem::NotArray),
        (Some(n), None) if n > 0 => Some(PeratomProblem::NotVector),
        (Some(n), Some(k)) if k == 0 || k > n => Some(PeratomProblem::OutOfRange),
        _ => None,
    }
}

/// At a run's setup (`Modify::init` and `Modify::setup`): the computes' own checks, then each temperature counts
/// its degrees of freedom for the run.
pub fn setup_computes(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let pair_cut = sys.pair.is_some().then(|| sys.pair_cutoff());
    let cx = ctx(sys, &it.regions);
    let mut counted = Vec::new();
    for (k, c) in it.computes.iter().enumerate() {
        match &c.kind {
            ComputeKind::ContactAtom if pair_cut.is_none() => return Err(DeckError::illegal("Compute contact/atom requires a pair style be defined")),
            ComputeKind::CoordAtom(coord) => match pair_cut {
                None => return Err(DeckError::illegal("Compute coord/atom requires a pair style be defined")),
                Some(cut) if coord.cutoff > cut => return Err(DeckError::illegal("Compute coord/atom cutoff is longer than pairwise cutoff")),
                _ => {}
            },
            ComputeKind::PairLocal(p) => {
                let needs_single = p.values.iter().any(|v| *v != crate::engine::compute::PairValue::Dist);
                match &sys.pair {
                    None if needs_single => return Err(DeckError::illegal("No pair style is defined for compute pair/local")),
                    Some(pair) if p.values.iter().any(|v| matches!(v, crate::engine::compute::PairValue::P(n) if *n >= crate::engine::contact::single::extra_count(pair))) => {
                        return Err(DeckError::illegal("Pair style does not have extra field requested by compute pair/local"))
                    }
                    _ => {}
                }
            }
            ComputeKind::PropertyLocal(_) if sys.pair.is_none() => return Err(DeckError::illegal("No pair style is defined for compute property/local")),
            ComputeKind::Temp(t) => {
                let bias = bias_region(&it.computes, c).map_err(DeckError::illegal)?;
                let mut t = t.clone();
                t.setup(c, &cx, bias).map_err(|e| DeckError::illegal(e.0))?;
                counted.push((k, t));
            }
            _ => {}
        }
    }
    for (k, t) in counted {
        it.computes[k].kind = ComputeKind::Temp(t);
    }
    Ok(())
}

/// Each local compute's own occasional list with the pair list generation it was built for.
pub type LocalLists = std::collections::HashMap<String, (u64, Option<Vec<(u32, u32, u8)>>)>;

/// The rows of a local compute (pair/local, property/local) for the current state: one vector per row, a value
/// per column. `None` for the other computes. `ghost`: the ghosts' velocities of this step, if taken.
/// `lists`: each compute's own occasional list (`local::own_list`), built at its first invocation after each
/// re-neighboring (`Neighbor::build_one`) and kept until the next.
pub fn local_rows(sys: &System, c: &Compute, ghost: Option<&crate::engine::compute::GhostVelocities>, lists: &mut LocalLists) -> Option<Vec<Vec<f64>>> {
    if !matches!(c.kind, ComputeKind::PairLocal(_) | ComputeKind::PropertyLocal(_)) {
        return None;
    }
    let cutsq: Vec<f64> = sys.pair_cutoffs().iter().map(|&r| r * r).collect();
    let generation = sys.neighbor.list.generation;
    let occasional = match &sys.pair {
        Some(p) if crate::engine::compute::local::own_list(p) => {
            let e = lists.entry(c.id.clone()).or_insert((u64::MAX, None));
            if e.0 != generation {
                *e = (generation, sys.neighbor.occasional_pairs(&sys.atoms, &sys.domain));
            }
            e.1.as_deref()
        }
        _ => None,
    };
    let cx = crate::engine::compute::PairCtx { atoms: &sys.atoms, list: &sys.neighbor.list, pair: sys.pair.as_ref(), cutsq: &cutsq, ntypes: sys.ntypes, groupbit: c.groupbit, ghost, occasional };
    match &c.kind {
        ComputeKind::PairLocal(p) => Some(p.compute(&cx)),
        ComputeKind::PropertyLocal(p) => Some(p.compute(&cx)),
        _ => None,
    }
}
