//! Running the chunk computes, compute msd and fix ave/chunk inside a run: their init and setup at the run's
//! setup (`Modify::init`, `Modify::setup`: computes before fixes), each fix ave/chunk's samples at the end of
//! its steps, in fix definition order with the other end-of-step outputs, and its file.

use crate::engine::compute::ComputeKind;
use crate::engine::fixes::ave_chunk::{AveChunkSpec, AveChunkState, ChunkValue, Sample};
use crate::script::eval::EvalError;

use super::compute_eval::{ctx, AtomSource};
use super::env::Env;
use super::error::DeckError;
use super::Interpreter;

/// A `fix ave/chunk`: its settings, where its averaging stands, and its file.
#[derive(Clone, Debug)]
pub struct AveChunk {
    pub id: String,
    pub groupbit: u32,
    pub spec: AveChunkSpec,
    pub state: AveChunkState,
    pub file: Option<std::path::PathBuf>,
    pub overwrite: bool,
    pub format: String,
    /// The header lines, rewritten before the block under `overwrite`.
    pub header: String,
}

impl Env<'_> {
    /// The per-atom values a chunk/atom of `c_`/`v_` numbers its chunks by (None for the other styles).
    pub fn chunk_values(&mut self, source: Option<&str>, groupbit: u32) -> Result<Option<Vec<f64>>, EvalError> {
        let Some(w) = source else { return Ok(None) };
        let src = AtomSource::parse(w).ok_or_else(|| EvalError::new("Illegal compute chunk/atom command"))?;
        Ok(Some(src.values(self, groupbit)?))
    }
}

/// At a run's setup: each chunk/atom's and msd's init, then each chunk/atom's setup, then each ave/chunk's init.
pub fn setup(it: &mut Interpreter) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let box_change_size = sys.domain.box_changes();
    for c in &it.computes {
        match &c.kind {
            ComputeKind::ChunkAtom(ch) => ch.init(box_change_size).map_err(|e| DeckError::illegal(e.0))?,
            ComputeKind::Msd(m) => {
                m.created(&sys.atoms);
                m.init(&sys.atoms, c.groupbit);
            }
            _ => {}
        }
    }
    // Each compute's setup in definition order: a com/chunk's after its chunk/atom's.
    for k in 0..it.computes.len() {
        let ci = match &it.computes[k].kind {
            ComputeKind::ChunkAtom(_) => k,
            ComputeKind::ComChunk(cc) => it.computes.iter().position(|c| c.id == cc.chunk && matches!(c.kind, ComputeKind::ChunkAtom(_))).ok_or_else(|| DeckError::illegal("Chunk/atom compute does not exist for compute com/chunk"))?,
            _ => continue,
        };
        let ComputeKind::ChunkAtom(ch) = &it.computes[ci].kind else { continue };
        let (bit, source) = (it.computes[ci].groupbit, ch.source().map(str::to_string));
        let values = it.env().chunk_values(source.as_deref(), bit).map_err(|e| DeckError::runtime(e.to_string()))?;
        let Some(sys) = it.sys.as_ref() else { return Ok(()) };
        let ComputeKind::ChunkAtom(ch) = &it.computes[ci].kind else { continue };
        let cx = ctx(sys, &it.regions);
        match &it.computes[k].kind {
            ComputeKind::ComChunk(cc) => cc.setup(&cx, it.computes[k].groupbit, ch, values.as_deref()),
            _ => ch.setup(&cx, values.as_deref()),
        }
    }
    let step = it.sys.as_ref().map(|s| s.step).unwrap_or(0);
    for f in &mut it.ave_chunks {
        if !it.computes.iter().any(|c| c.id == f.spec.chunk && matches!(c.kind, ComputeKind::ChunkAtom(_))) {
            return Err(DeckError::illegal("Chunk/atom compute does not exist for fix ave/chunk"));
        }
        f.state.init(step);
    }
    Ok(())
}

/// Fix ave/chunk `k` at the end of a step (its `setup` too): a sample when due, the file when a block ends.
pub fn end_of_step(it: &mut Interpreter, k: usize) -> Result<(), DeckError> {
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let step = sys.step;
    let f = &it.ave_chunks[k];
    if !f.state.due(step).map_err(DeckError::runtime)? {
        return Ok(());
    }
    let id = f.id.clone();
    let Some(ci) = it.computes.iter().position(|c| c.id == f.spec.chunk) else {
        return Err(DeckError::runtime("Chunk/atom compute does not exist for fix ave/chunk"));
    };
    let fail = |e: EvalError| DeckError::runtime(format!("fix ave/chunk {}: {}", id, e));
    let (spec, groupbit) = (f.spec.clone(), f.groupbit);
    let cbit = it.computes[ci].groupbit;
    let ComputeKind::ChunkAtom(ch) = &it.computes[ci].kind else { return Ok(()) };
    let source = ch.source().map(str::to_string);
    let chunk_values = it.env().chunk_values(source.as_deref(), cbit).map_err(fail)?;
    // The per-atom values of c_ and v_ entries, each for this sample.
    let mut per_atom = Vec::new();
    for v in &spec.values {
        if let ChunkValue::PerAtom(w) = v {
            let src = AtomSource::parse(w).ok_or_else(|| DeckError::runtime(format!("Invalid fix ave/chunk value {}", w)))?;
            let mut env = it.env();
            per_atom.push(src.values(&mut env, groupbit).map_err(fail)?);
        }
    }
    // `bias`: who loses its velocity to the bias for the temp sum: a temp/region's group outside its region. A
    // temp/sphere has no `remove_bias_all` in LAMMPS 29Sep2021 (the base class's does nothing), so its bias
    // removes nothing here (the fix's definition warned).
    let unbiased_zero = match &spec.bias {
        Some(id) if spec.values.contains(&ChunkValue::Temp) => {
            let c = it.computes.iter().find(|c| &c.id == id).ok_or_else(|| DeckError::runtime("Could not find compute ID for temperature bias"))?;
            match c.temperature().map(|t| &t.style) {
                Some(crate::engine::compute::TempStyle::Region(rid)) => {
                    let r = it.regions.iter().find(|r| &r.id == rid).ok_or_else(|| DeckError::runtime("Region ID for compute temp/region does not exist"))?;
                    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
                    let a = &sys.atoms;
                    Some((0..a.len()).map(|i| a.mask[i] & c.groupbit != 0 && !r.matches(&a.x[i])).collect::<Vec<bool>>())
                }
                _ => None,
            }
        }
        _ => None,
    };
    let Some(sys) = it.sys.as_ref() else { return Ok(()) };
    let ComputeKind::ChunkAtom(ch) = &it.computes[ci].kind else { return Ok(()) };
    let cx = ctx(sys, &it.regions);
    let f = &mut it.ave_chunks[k];
    let vals = chunk_values.as_deref();
    if f.state.clock.epoch_starts() {
        let nchunk = ch.setup_chunks(&cx, vals);
        f.state.start_block(&spec, nchunk);
        if spec.nrepeat > 1 && spec.ave == crate::engine::fixes::ave_chunk::Ave::One {
            ch.lock(&id, step, Some(step + (spec.nrepeat - 1) * spec.nevery)).map_err(|e| DeckError::runtime(e.0))?;
        } else if spec.ave != crate::engine::fixes::ave_chunk::Ave::One && !f.state.lockforever {
            ch.lock(&id, step, None).map_err(|e| DeckError::runtime(e.0))?;
            f.state.lockforever = true;
        }
    } else if spec.density() {
        ch.setup_chunks(&cx, vals);
    }
    ch.compute_ichunk(&cx, vals);
    let mut st = ch.state.borrow_mut();
    let roundtrips = std::mem::take(&mut st.roundtrips);
    let sample = Sample { atoms: &sys.atoms, groupbit, ichunk: &st.ichunk, per_atom: &per_atom, volumes: &st.volumes, unbiased_zero: unbiased_zero.as_deref(), boltz: sys.units.boltz, mvv2e: 1.0, mv2d: 1.0 };
    let done = f.state.sample(&spec, &sample, step);
    drop(st);
    ch.state.borrow_mut().roundtrips += roundtrips;
    if done && spec.nrepeat > 1 && spec.ave == crate::engine::fixes::ave_chunk::Ave::One {
        ch.unlock(&id);
    }
    let result = if done { write_block(it, k, ci, step) } else { Ok(()) };
    settle(it);
    result
}

/// The block fix ave/chunk `k` just finished, to its file.
fn write_block(it: &Interpreter, k: usize, ci: usize, step: i64) -> Result<(), DeckError> {
    let f = &it.ave_chunks[k];
    let ComputeKind::ChunkAtom(ch) = &it.computes[ci].kind else { return Ok(()) };
    let Some(path) = f.file.clone() else { return Ok(()) };
    let st = ch.state.borrow();
    let n = f.state.nchunk;
    let block = crate::outputs::ave_chunk::Block {
        step,
        count_total: &f.state.count_total[..n],
        values_total: &f.state.values_total[..n],
        normcount: f.state.normcount,
        coord: &st.coord,
        chunk_id: ch.spec.compress.then_some(&st.chunk_id[..]),
        format: &f.format,
    };
    let text = crate::outputs::ave_chunk::block(&block).map_err(|e| DeckError::runtime(e.to_string()))?;
    let write_err = |e: std::io::Error| DeckError::runtime(format!("Error writing averaged chunk data {}: {}", path.display(), super::error::io_reason(&e)));
    if f.overwrite {
        std::fs::write(&path, format!("{}{}", f.header, text)).map_err(write_err)?;
    } else {
        use std::io::Write;
        let mut fh = crate::outputs::open_text(&path, true).map_err(write_err)?;
        fh.write_all(text.as_bytes()).map_err(write_err)?;
    }
    Ok(())
}

/// Applies to the atoms the position round trips of `units reduced` binning done since the last call
/// (`ChunkState::roundtrips`): x = lamda2x(x2lamda(x)) for every atom, as LAMMPS's in-place conversion leaves them.
pub fn settle(it: &mut Interpreter) {
    let mut n = 0;
    for c in &it.computes {
        if let ComputeKind::ChunkAtom(ch) = &c.kind {
            n += std::mem::take(&mut ch.state.borrow_mut().roundtrips);
        }
    }
    let Some(sys) = it.sys.as_mut().filter(|_| n > 0) else { return };
    for _ in 0..n {
        for i in 0..sys.atoms.len() {
            let l = sys.domain.x2lamda(&sys.atoms.x[i]);
            sys.atoms.x[i] = sys.domain.lamda2x(&l);
        }
    }
}
