//! `fix deform N x|y|z style args ... [remap x|v|none] [flip yes|no] [units box|lattice]` on an orthogonal box
//! (`src/fix_deform.cpp`): at the end of every N-th step the box takes its target size, and with `remap x` the
//! group's atoms move with it (affinely, through their fractional coordinates). The targets are the same
//! floating-point expressions as `FixDeform::init` (start and stop at each run) and `FixDeform::end_of_step`.

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;

/// How one box dimension changes (`FixDeform::Set::style`, orthogonal dimensions only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DimStyle {
    None,
    Final { lo: f64, hi: f64 },
    Delta { dlo: f64, dhi: f64 },
    Scale(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
    Volume,
    Wiggle { amplitude: f64, period: f64 },
    /// The change of length and its rate from two equal-style variables, evaluated by the interpreter.
    Variable,
}

/// How a `volume` dimension follows the others (`ONE_FROM_ONE`, `ONE_FROM_TWO`, `TWO_FROM_ONE`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Linked {
    OneFromOne { fixed: usize, dynamic: usize },
    OneFromTwo { dynamic1: usize, dynamic2: usize },
    TwoFromOne { fixed: usize, dynamic: usize },
}

/// What happens to the atoms of the group when the box changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Remap {
    /// Atoms keep their fractional coordinates (`Domain::X_REMAP`, the default).
    X,
    /// Atoms stay where they are.
    None,
}

#[derive(Clone, Copy, Debug)]
struct Dim {
    style: DimStyle,
    linked: Option<Linked>,
    lo_initial: f64,
    hi_initial: f64,
    vol_initial: f64,
    lo_start: f64,
    hi_start: f64,
    vol_start: f64,
    lo_stop: f64,
    hi_stop: f64,
    lo_target: f64,
    hi_target: f64,
}

#[derive(Clone, Debug)]
pub struct Deform {
    /// Steps between box changes (the fix's `nevery`).
    pub nevery: i64,
    dims: [Dim; 3],
    pub remap: Remap,
}

/// The run's clock as `FixDeform` reads it (`update->firststep`, `beginstep`, `endstep`, `dt`).
#[derive(Clone, Copy, Debug)]
pub struct RunSpan {
    pub firststep: i64,
    pub beginstep: i64,
    pub endstep: i64,
    pub dt: f64,
}

/// The refusals of `FixDeform`'s constructor and `init`, in LAMMPS's words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DeformError {
    #[error("Fix deform volume setting is invalid")]
    VolumeInvalid,
    #[error("Final box dimension due to fix deform is < 0.0")]
    Negative,
}

impl Deform {
    /// `FixDeform::FixDeform` after parsing: `styles` already scaled by the lattice where LAMMPS scales them; the
    /// initial box is the one at the command.
    pub fn new(nevery: i64, styles: [DimStyle; 3], remap: Remap, domain: &Domain) -> Result<Deform, DeformError> {
        let vol = domain.prd()[0] * domain.prd()[1] * domain.prd()[2];
        let dim = |k: usize| Dim {
            style: styles[k],
            linked: None,
            lo_initial: domain.lo[k],
            hi_initial: domain.hi[k],
            vol_initial: vol,
            lo_start: 0.0,
            hi_start: 0.0,
            vol_start: 0.0,
            lo_stop: 0.0,
            hi_stop: 0.0,
            lo_target: 0.0,
            hi_target: 0.0,
        };
        let mut dims = [dim(0), dim(1), dim(2)];
        let none = |k: usize| styles[k] == DimStyle::None;
        let volume = |k: usize| styles[k] == DimStyle::Volume;
        for i in 0..3 {
            if !volume(i) {
                continue;
            }
            let (o1, o2) = ((i + 1) % 3, (i + 2) % 3);
            let invalid = |k: usize| none(k) || volume(k);
            dims[i].linked = Some(if none(o1) {
                if invalid(o2) {
                    return Err(DeformError::VolumeInvalid);
                }
                Linked::OneFromOne { fixed: o1, dynamic: o2 }
            } else if none(o2) {
                if invalid(o1) {
                    return Err(DeformError::VolumeInvalid);
                }
                Linked::OneFromOne { fixed: o2, dynamic: o1 }
            } else if volume(o1) {
                if invalid(o2) {
                    return Err(DeformError::VolumeInvalid);
                }
                Linked::TwoFromOne { fixed: o1, dynamic: o2 }
            } else if volume(o2) {
                if invalid(o1) {
                    return Err(DeformError::VolumeInvalid);
                }
                Linked::TwoFromOne { fixed: o2, dynamic: o1 }
            } else {
                Linked::OneFromTwo { dynamic1: o1, dynamic2: o2 }
            });
        }
        Ok(Deform { nevery, dims, remap })
    }

    /// Which dimensions the fix controls.
    pub fn controls(&self, k: usize) -> bool {
        self.dims[k].style != DimStyle::None
    }

    pub fn style(&self, k: usize) -> DimStyle {
        self.dims[k].style
    }

    /// `FixDeform::init` at each run: the start and stop of each dimension. Start is the current box, or the box
    /// when the fix was defined if `run ... start` makes this run part of a longer one.
    pub fn init(&mut self, domain: &Domain, span: RunSpan) -> Result<(), DeformError> {
        let delt = (span.endstep - span.beginstep) as f64 * span.dt;
        let vol = domain.prd()[0] * domain.prd()[1] * domain.prd()[2];
        for (k, d) in self.dims.iter_mut().enumerate() {
            if span.firststep == span.beginstep {
                d.lo_start = domain.lo[k];
                d.hi_start = domain.hi[k];
                d.vol_start = vol;
            } else {
                d.lo_start = d.lo_initial;
                d.hi_start = d.hi_initial;
                d.vol_start = d.vol_initial;
            }
            let (lo, hi) = (d.lo_start, d.hi_start);
            match d.style {
                DimStyle::Final { lo: flo, hi: fhi } => {
                    d.lo_stop = flo;
                    d.hi_stop = fhi;
                }
                DimStyle::Delta { dlo, dhi } => {
                    d.lo_stop = lo + dlo;
                    d.hi_stop = hi + dhi;
                }
                DimStyle::Scale(s) => {
                    d.lo_stop = 0.5 * (lo + hi) - 0.5 * s * (hi - lo);
                    d.hi_stop = 0.5 * (lo + hi) + 0.5 * s * (hi - lo);
                }
                DimStyle::Vel(v) => {
                    d.lo_stop = lo - 0.5 * delt * v;
                    d.hi_stop = hi + 0.5 * delt * v;
                }
                DimStyle::Erate(r) => {
                    d.lo_stop = lo - 0.5 * delt * r * (hi - lo);
                    d.hi_stop = hi + 0.5 * delt * r * (hi - lo);
                    if d.hi_stop <= d.lo_stop {
                        return Err(DeformError::Negative);
                    }
                }
                DimStyle::Trate(r) => {
                    d.lo_stop = 0.5 * (lo + hi) - 0.5 * ((hi - lo) * (r * delt).exp());
                    d.hi_stop = 0.5 * (lo + hi) + 0.5 * ((hi - lo) * (r * delt).exp());
                }
                DimStyle::Wiggle { amplitude, period } => {
                    let s = (2.0 * std::f64::consts::PI * delt / period).sin();
                    d.lo_stop = lo - 0.5 * amplitude * s;
                    d.hi_stop = hi + 0.5 * amplitude * s;
                }
                DimStyle::None | DimStyle::Volume | DimStyle::Variable => {}
            }
        }
        Ok(())
    }

    /// `FixDeform::end_of_step` at `step`: every controlled dimension takes its target, and with `remap x` the
    /// group's atoms keep their fractional coordinates. `variables[k]`: the value of dimension k's length
    /// variable (style `variable`), evaluated by the caller at this step.
    pub fn end_of_step(&mut self, step: i64, span: RunSpan, variables: [f64; 3], atoms: &mut Atoms, domain: &mut Domain, groupbit: u32) {
        // LAMMPS's `delta` is a double from the step difference, divided by the run's length.
        let mut delta = (step - span.beginstep) as f64;
        if delta != 0.0 {
            delta /= (span.endstep - span.beginstep) as f64;
        }
        let twopi = 2.0 * std::f64::consts::PI;
        for k in 0..3 {
            let d = &mut self.dims[k];
            let (lo, hi) = (d.lo_start, d.hi_start);
            match d.style {
                DimStyle::None => {
                    d.lo_target = domain.lo[k];
                    d.hi_target = domain.hi[k];
                }
                DimStyle::Trate(r) => {
                    let delt = (step - span.beginstep) as f64 * span.dt;
                    d.lo_target = 0.5 * (lo + hi) - 0.5 * ((hi - lo) * (r * delt).exp());
                    d.hi_target = 0.5 * (lo + hi) + 0.5 * ((hi - lo) * (r * delt).exp());
                }
                DimStyle::Wiggle { amplitude, period } => {
                    let delt = (step - span.beginstep) as f64 * span.dt;
                    d.lo_target = lo - 0.5 * amplitude * (twopi * delt / period).sin();
                    d.hi_target = hi + 0.5 * amplitude * (twopi * delt / period).sin();
                }
                DimStyle::Variable => {
                    let del = variables[k];
                    d.lo_target = lo - 0.5 * del;
                    d.hi_target = hi + 0.5 * del;
                }
                DimStyle::Volume => {}
                _ => {
                    d.lo_target = lo + delta * (d.lo_stop - lo);
                    d.hi_target = hi + delta * (d.hi_stop - hi);
                }
            }
        }
        for k in 0..3 {
            let Some(linked) = self.dims[k].linked else { continue };
            let len = |m: usize| self.dims[m].hi_target - self.dims[m].lo_target;
            let start_len = |m: usize| self.dims[m].hi_start - self.dims[m].lo_start;
            let d = self.dims[k];
            let mid = 0.5 * (d.lo_start + d.hi_start);
            let half = match linked {
                Linked::OneFromOne { fixed, dynamic } => 0.5 * (d.vol_start / len(dynamic) / start_len(fixed)),
                Linked::OneFromTwo { dynamic1, dynamic2 } => 0.5 * (d.vol_start / len(dynamic1) / len(dynamic2)),
                Linked::TwoFromOne { fixed, dynamic } => 0.5 * (d.vol_start / len(dynamic) / start_len(fixed) * (d.hi_start - d.lo_start)).sqrt(),
            };
            self.dims[k].lo_target = mid - half;
            self.dims[k].hi_target = mid + half;
        }
        let remap = self.remap == Remap::X;
        if remap {
            for i in 0..atoms.len() {
                if atoms.mask[i] & groupbit != 0 {
                    atoms.x[i] = domain.x2lamda(&atoms.x[i]);
                }
            }
        }
        for k in 0..3 {
            if self.controls(k) {
                domain.lo[k] = self.dims[k].lo_target;
                domain.hi[k] = self.dims[k].hi_target;
            }
        }
        if remap {
            for i in 0..atoms.len() {
                if atoms.mask[i] & groupbit != 0 {
                    atoms.x[i] = domain.lamda2x(&atoms.x[i]);
                }
            }
        }
    }
}
