//! `compute com/chunk` (`compute_com_chunk.cpp`): the centre of mass of each chunk of a compute chunk/atom, from
//! the unwrapped positions of the compute's group, as a global array of Nchunk rows and 3 columns. With the
//! chunk compute's `ids once`, LAMMPS sums each chunk's mass only once, at the first run's setup, and divides by
//! those masses ever after; the same here.

use std::cell::RefCell;

use super::chunk::{ChunkAtom, When};
use super::Ctx;

#[derive(Clone, Debug, PartialEq)]
pub struct ComChunkState {
    /// Each chunk's mass (`masstotal`), summed at every invocation while `massneed`.
    masstotal: Vec<f64>,
    /// The first setup has not yet run (`firstflag`), the masses are summed at each invocation (`massneed`).
    firstflag: bool,
    massneed: bool,
    /// The step and array of the last invocation: LAMMPS computes the array once per step (`invoked_array`)
    /// however many elements the outputs read.
    last: Option<(i64, Vec<[f64; 3]>)>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ComChunk {
    /// The ID of the compute chunk/atom.
    pub chunk: String,
    pub state: RefCell<ComChunkState>,
}

impl ComChunk {
    pub fn new(chunk: String) -> ComChunk {
        ComChunk { chunk, state: RefCell::new(ComChunkState { masstotal: Vec::new(), firstflag: true, massneed: true, last: None }) }
    }

    /// `ComputeCOMChunk::setup`, after the chunk compute's setup: a run's first invocation computes afresh
    /// (the atoms may have moved since the last, at the same step), and with `ids once` the masses are summed
    /// now, once for all runs.
    pub fn setup(&self, cx: &Ctx, groupbit: u32, ch: &ChunkAtom, values: Option<&[f64]>) {
        self.state.borrow_mut().last = None;
        let first = self.state.borrow().firstflag;
        if first && ch.spec.ids == When::Once {
            self.array(cx, groupbit, ch, values);
            let mut st = self.state.borrow_mut();
            st.firstflag = false;
            st.massneed = false;
        }
    }

    /// The array of the last invocation if it was at `step` (what formulas may read between runs).
    pub fn current(&self, step: i64) -> Option<Vec<[f64; 3]>> {
        self.state.borrow().last.as_ref().filter(|l| l.0 == step).map(|l| l.1.clone())
    }

    /// `compute_array`, once per step: each chunk's Σ m x_unwrapped / Σ m, zero for a chunk without mass.
    pub fn array(&self, cx: &Ctx, groupbit: u32, ch: &ChunkAtom, values: Option<&[f64]>) -> Vec<[f64; 3]> {
        if let Some((step, a)) = &self.state.borrow().last {
            if *step == cx.step {
                return a.clone();
            }
        }
        let nchunk = ch.setup_chunks(cx, values);
        ch.compute_ichunk(cx, values);
        let chunk_state = ch.state.borrow();
        let ichunk = &chunk_state.ichunk;
        let mut st = self.state.borrow_mut();
        let massneed = st.massneed;
        if st.masstotal.len() < nchunk {
            st.masstotal.resize(nchunk, 0.0);
        }
        if massneed {
            st.masstotal[..nchunk].iter_mut().for_each(|m| *m = 0.0);
        }
        let mut com = vec![[0.0; 3]; nchunk];
        let a = cx.atoms;
        for i in (0..a.len()).filter(|&i| a.mask[i] & groupbit != 0) {
            let Some(index) = ichunk.get(i).and_then(|&c| (c as usize).checked_sub(1)).filter(|&k| k < nchunk) else { continue };
            let m = a.rmass[i];
            let u = cx.domain.unmap(&a.x[i], &a.image[i]);
            for k in 0..3 {
                com[index][k] += u[k] * m;
            }
            if massneed {
                st.masstotal[index] += m;
            }
        }
        for (c, &m) in com.iter_mut().zip(&st.masstotal) {
            if m > 0.0 {
                for v in c.iter_mut() {
                    *v /= m;
                }
            } else {
                *c = [0.0; 3];
            }
        }
        st.last = Some((cx.step, com.clone()));
        com
    }
}
