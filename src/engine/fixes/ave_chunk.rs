//! `fix ave/chunk` (`fix_ave_chunk.cpp`): per-chunk sums of per-atom values over `nrepeat` samples every
//! `nevery` steps, normalised every `nfreq` steps (`norm all|sample|none`), then kept as one block, a running
//! average or a window of blocks (`ave one|running|window`). The arithmetic is LAMMPS's, in its order, so the
//! file the interpreter writes from a finished block has LAMMPS's bytes.

pub use super::sampling::Ave;
use super::sampling::SampleClock;
use crate::engine::atoms::Atoms;

/// A value of fix ave/chunk.
#[derive(Clone, Debug, PartialEq)]
pub enum ChunkValue {
    V(usize),
    F(usize),
    DensityNumber,
    DensityMass,
    Mass,
    Temp,
    /// `c_ID`, `c_ID[N]`, `v_name`: per-atom values the interpreter evaluates for each sample.
    PerAtom(String),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Norm {
    All,
    Sample,
    /// `norm none`: sample normalisation without dividing by the count (LAMMPS's `SAMPLE` with `NOSCALE`).
    None,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AveChunkSpec {
    pub nevery: i64,
    pub nrepeat: i64,
    pub nfreq: i64,
    pub chunk: String,
    pub values: Vec<ChunkValue>,
    pub norm: Norm,
    pub ave: Ave,
    pub adof: f64,
    pub cdof: f64,
    /// `bias ID`: a temperature whose velocity bias `temp` removes before its sum.
    pub bias: Option<String>,
}

/// The per-chunk accumulators (`count_*`, `values_*`) and where the averaging stands.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AveChunkState {
    pub clock: SampleClock,
    pub nchunk: usize,
    maxchunk: usize,
    count_one: Vec<f64>,
    count_many: Vec<f64>,
    count_sum: Vec<f64>,
    pub count_total: Vec<f64>,
    values_one: Vec<Vec<f64>>,
    values_many: Vec<Vec<f64>>,
    values_sum: Vec<Vec<f64>>,
    pub values_total: Vec<Vec<f64>>,
    count_list: Vec<Vec<f64>>,
    values_list: Vec<Vec<Vec<f64>>>,
    iwindow: usize,
    window_limit: bool,
    pub normcount: f64,
    /// running and window lock the chunk compute once, for ever.
    pub lockforever: bool,
}

/// What one sample reads: the atoms, their chunks, the per-atom values of `PerAtom` entries (in order), the
/// chunk volumes and the unit constants.
pub struct Sample<'a> {
    pub atoms: &'a Atoms,
    pub groupbit: u32,
    pub ichunk: &'a [i32],
    pub per_atom: &'a [Vec<f64>],
    pub volumes: &'a crate::engine::compute::chunk::Volumes,
    /// With `bias`: the atoms whose velocity the bias removes (temp/region: those of its group outside its region,
    /// whose `v - v` is 0), for `temp` only, as `FixAveChunk` brackets only that sum with remove/restore_bias_all.
    pub unbiased_zero: Option<&'a [bool]>,
    pub boltz: f64,
    pub mvv2e: f64,
    pub mv2d: f64,
}

impl AveChunkSpec {
    /// Whether a density value is averaged (`densityflag`): the chunk volumes are then refreshed every sample.
    pub fn density(&self) -> bool {
        self.values.iter().any(|v| matches!(v, ChunkValue::DensityNumber | ChunkValue::DensityMass))
    }

    /// Whether the chunk compute must keep Nchunk between samples (`lockcount`).
    pub fn locks(&self) -> bool {
        self.nrepeat > 1 || self.ave != Ave::One
    }
}

fn volume(v: &crate::engine::compute::chunk::Volumes, m: usize) -> f64 {
    match v {
        crate::engine::compute::chunk::Volumes::Same(x) => *x,
        crate::engine::compute::chunk::Volumes::Each(e) => e[m],
    }
}

impl AveChunkState {
    pub fn new(spec: &AveChunkSpec, step: i64) -> AveChunkState {
        let clock = SampleClock::new(spec.nevery, spec.nrepeat, spec.nfreq, 0, step);
        let mut st = AveChunkState { clock, nchunk: 1, ..Default::default() };
        st.allocate(spec);
        st
    }

    /// `init` at a run's setup: a sampling step already passed starts the next block afresh.
    pub fn init(&mut self, step: i64) {
        self.clock.init(step);
    }

    /// Whether `step` samples, or LAMMPS's error for a step outside the expected window.
    pub fn due(&self, step: i64) -> Result<bool, String> {
        self.clock.due(step).map_err(|_| "Invalid timestep reset for fix ave/chunk".into())
    }

    /// `allocate`: the arrays grow to `nchunk`; growing clears the totals (and the window), as LAMMPS's.
    pub fn allocate(&mut self, spec: &AveChunkSpec) {
        let (n, nv) = (self.nchunk, spec.values.len());
        if n > self.maxchunk {
            self.maxchunk = n;
            for c in [&mut self.count_one, &mut self.count_many, &mut self.count_sum, &mut self.count_total] {
                c.resize(n, 0.0);
            }
            for v in [&mut self.values_one, &mut self.values_many, &mut self.values_sum, &mut self.values_total] {
                v.resize(n, vec![0.0; nv]);
            }
            if let Ave::Window(w) = spec.ave {
                self.count_list = vec![vec![0.0; n]; w];
                self.values_list = vec![vec![vec![0.0; nv]; n]; w];
            }
            for m in 0..n {
                self.values_total[m].iter_mut().for_each(|x| *x = 0.0);
                self.count_total[m] = 0.0;
            }
        }
    }

    /// The start of a block (`irepeat == 0`): Nchunk for the block, accumulators cleared.
    pub fn start_block(&mut self, spec: &AveChunkSpec, nchunk: usize) {
        self.nchunk = nchunk;
        self.allocate(spec);
        for m in 0..nchunk {
            self.count_many[m] = 0.0;
            self.count_sum[m] = 0.0;
            self.values_many[m].iter_mut().for_each(|x| *x = 0.0);
        }
    }

    /// One sample at `step`; true when it completes a block (the totals are then ready to write).
    pub fn sample(&mut self, spec: &AveChunkSpec, s: &Sample, step: i64) -> bool {
        self.clock.begin_sample();
        let nchunk = self.nchunk;
        let a = s.atoms;
        for m in 0..nchunk {
            self.count_one[m] = 0.0;
            self.values_one[m].iter_mut().for_each(|x| *x = 0.0);
        }
        // A chunk beyond this block's Nchunk cannot occur while the fix holds its lock; it is skipped, not a panic.
        let sel = |i: usize| a.mask[i] & s.groupbit != 0 && s.ichunk.get(i).is_some_and(|&c| c > 0 && c as usize <= nchunk);
        for i in (0..a.len()).filter(|&i| sel(i)) {
            self.count_one[s.ichunk[i] as usize - 1] += 1.0;
        }
        let mut extra = s.per_atom.iter();
        for (m, value) in spec.values.iter().enumerate() {
            let column = match value {
                ChunkValue::PerAtom(_) => extra.next(),
                _ => None,
            };
            for i in (0..a.len()).filter(|&i| sel(i)) {
                let add = match value {
                    ChunkValue::V(k) => a.v[i][*k],
                    ChunkValue::F(k) => a.f[i][*k],
                    ChunkValue::DensityNumber => 1.0,
                    ChunkValue::DensityMass | ChunkValue::Mass => a.rmass[i],
                    ChunkValue::Temp if s.unbiased_zero.is_some_and(|z| z[i]) => 0.0,
                    ChunkValue::Temp => {
                        let v = &a.v[i];
                        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i]
                    }
                    ChunkValue::PerAtom(_) => column.map(|c| c[i]).unwrap_or(0.0),
                };
                self.values_one[s.ichunk[i] as usize - 1][m] += add;
            }
        }
        match spec.norm {
            Norm::All => {
                for m in 0..nchunk {
                    self.count_many[m] += self.count_one[m];
                    for j in 0..spec.values.len() {
                        self.values_many[m][j] += self.values_one[m][j];
                    }
                }
            }
            Norm::Sample | Norm::None => {
                self.count_many[..nchunk].copy_from_slice(&self.count_one[..nchunk]);
                for m in 0..nchunk {
                    let count = self.count_many[m];
                    if count > 0.0 {
                        for (j, value) in spec.values.iter().enumerate() {
                            let one = &mut self.values_one[m][j];
                            let add = match value {
                                ChunkValue::Temp => s.mvv2e * *one / ((spec.cdof + spec.adof * count) * s.boltz),
                                ChunkValue::DensityNumber => {
                                    *one /= volume(s.volumes, m);
                                    *one
                                }
                                ChunkValue::DensityMass => {
                                    *one /= volume(s.volumes, m);
                                    s.mv2d * *one
                                }
                                _ if spec.norm == Norm::None => *one,
                                _ => *one / count,
                            };
                            self.values_many[m][j] += add;
                        }
                    }
                    self.count_sum[m] += count;
                }
            }
        }
        if !self.clock.end_sample(step) {
            return false;
        }
        self.finish_block(spec, s);
        true
    }

    fn finish_block(&mut self, spec: &AveChunkSpec, s: &Sample) {
        let nchunk = self.nchunk;
        let repeat = spec.nrepeat as f64;
        for m in 0..nchunk {
            self.values_sum[m].copy_from_slice(&self.values_many[m]);
        }
        match spec.norm {
            Norm::All => {
                self.count_sum[..nchunk].copy_from_slice(&self.count_many[..nchunk]);
                for m in 0..nchunk {
                    let count = self.count_sum[m];
                    if count > 0.0 {
                        for (j, value) in spec.values.iter().enumerate() {
                            let v = &mut self.values_sum[m][j];
                            match value {
                                ChunkValue::Temp => *v *= s.mvv2e / ((repeat * spec.cdof + spec.adof * count) * s.boltz),
                                ChunkValue::DensityNumber => {
                                    *v /= volume(s.volumes, m);
                                    *v /= repeat;
                                }
                                ChunkValue::DensityMass => {
                                    *v /= volume(s.volumes, m);
                                    *v *= s.mv2d / repeat;
                                }
                                _ => *v /= count,
                            }
                        }
                    }
                    self.count_sum[m] /= repeat;
                }
            }
            Norm::Sample | Norm::None => {
                for m in 0..nchunk {
                    self.values_sum[m].iter_mut().for_each(|v| *v /= repeat);
                    self.count_sum[m] /= repeat;
                }
            }
        }
        match spec.ave {
            Ave::One => {
                for m in 0..nchunk {
                    self.values_total[m].copy_from_slice(&self.values_sum[m]);
                    self.count_total[m] = self.count_sum[m];
                }
                self.normcount = 1.0;
            }
            Ave::Running => {
                for m in 0..nchunk {
                    for j in 0..spec.values.len() {
                        self.values_total[m][j] += self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                }
                self.normcount += 1.0;
            }
            Ave::Window(w) => {
                let k = self.iwindow;
                for m in 0..nchunk {
                    for j in 0..spec.values.len() {
                        self.values_total[m][j] += self.values_sum[m][j];
                        if self.window_limit {
                            self.values_total[m][j] -= self.values_list[k][m][j];
                        }
                        self.values_list[k][m][j] = self.values_sum[m][j];
                    }
                    self.count_total[m] += self.count_sum[m];
                    if self.window_limit {
                        self.count_total[m] -= self.count_list[k][m];
                    }
                    self.count_list[k][m] = self.count_sum[m];
                }
                self.iwindow += 1;
                if self.iwindow == w {
                    self.iwindow = 0;
                    self.window_limit = true;
                }
                self.normcount = if self.window_limit { w as f64 } else { self.iwindow as f64 };
            }
        }
    }
}
