//! `fix deform N x|y|z|xy|xz|yz style args ... [remap x|v|none] [flip yes|no] [units box|lattice]`
//! (`src/fix_deform.cpp`): at the end of every N-th step the box takes its target size and tilt, and with `remap x`
//! the group's atoms move with it (affinely, through their fractional coordinates); with `remap v` atoms crossing a
//! periodic face and their images take the box's rate (`Domain::h_rate`). The targets are the same floating-point
//! expressions as `FixDeform::init` (start and stop at each run) and `FixDeform::end_of_step`; a tilt beyond half
//! the box flips it at the next re-neighboring (`FixDeform::pre_exchange`).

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
    /// Atoms stay where they are; velocities jump by the box's rate across periodic faces (`Domain::V_REMAP`).
    V,
}

/// How one tilt factor changes (`FixDeform::Set` for indices 3..5: yz, xz, xy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TiltStyle {
    None,
    Final(f64),
    Delta(f64),
    Vel(f64),
    Erate(f64),
    Trate(f64),
    Wiggle { amplitude: f64, period: f64 },
    /// The change of tilt and its rate from two equal-style variables, evaluated by the interpreter.
    Variable,
}

/// The values of a fix deform's `variable` styles at one step, as `FixDeform::end_of_step` evaluates them: per
/// dimension x y z its length change and rate, per tilt yz xz xy its tilt change and rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Variables {
    pub dims: [[f64; 2]; 3],
    pub tilts: [[f64; 2]; 3],
}

impl Variables {
    /// The slot numbering of `interpreter::commands::deform::deform_variables`: 2k and 2k + 1 for dimension k,
    /// 6 + 2t and 7 + 2t for tilt t.
    pub fn set(&mut self, slot: usize, v: f64) {
        match slot {
            0..6 => self.dims[slot / 2][slot % 2] = v,
            6..12 => self.tilts[(slot - 6) / 2][slot % 2] = v,
            _ => {}
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Tilt {
    style: TiltStyle,
    initial: f64,
    start: f64,
    stop: f64,
    target: f64,
    flip: f64,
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
    /// yz, xz, xy (LAMMPS's set[3..6], the order of `h`).
    tilts: [Tilt; 3],
    /// `flip yes` (the default).
    pub flip: bool,
    /// A flip found at the end of a step, done at the next re-neighboring (`flip`, `next_reneighbor`).
    flip_due: Option<([i32; 3], i64)>,
    /// `Domain::h_rate` as this fix sets it (xx yy zz yz xz xy).
    h_rate: [f64; 6],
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
    #[error("Cannot use fix deform trate on a box with zero tilt")]
    TrateZeroTilt,
}

impl Deform {
    /// `FixDeform::FixDeform` after parsing: `styles` already scaled by the lattice where LAMMPS scales them; the
    /// initial box is the one at the command.
    pub fn new(nevery: i64, styles: [DimStyle; 3], remap: Remap, domain: &Domain) -> Result<Deform, DeformError> {
        Deform::with_tilts(nevery, styles, [TiltStyle::None; 3], remap, true, domain)
    }

    /// `new` with tilt styles (yz, xz, xy) and `flip`.
    pub fn with_tilts(nevery: i64, styles: [DimStyle; 3], tilt_styles: [TiltStyle; 3], remap: Remap, flip: bool, domain: &Domain) -> Result<Deform, DeformError> {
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
        let initial = [domain.yz, domain.xz, domain.xy];
        let tilts = std::array::from_fn(|k| Tilt { style: tilt_styles[k], initial: initial[k], start: 0.0, stop: 0.0, target: 0.0, flip: 0.0 });
        Ok(Deform { nevery, dims, remap, tilts, flip, flip_due: None, h_rate: [0.0; 6] })
    }

    /// Whether the fix changes a tilt with `flip yes`, so may flip the box (LAMMPS's `force_reneighbor`, which
    /// adds `pre_exchange` to the fix's mask).
    pub fn may_flip(&self) -> bool {
        self.flip && self.tilts.iter().any(|t| t.style != TiltStyle::None)
    }

    /// Whether a flip is due at `step` (`next_reneighbor`).
    pub fn forces_rebuild(&self, step: i64) -> bool {
        self.flip_due.is_some_and(|(_, at)| at == step)
    }

    /// `Domain::h_rate` of the current step, for `remap v`.
    pub fn h_rate(&self) -> [f64; 6] {
        self.h_rate
    }

    /// `FixDeform::pre_exchange`: the flip found at the end of the last step. The box takes the flipped tilts,
    /// the image flags follow (`Domain::image_flip`), every atom is wrapped into the new box (`Domain::remap`).
    pub fn pre_exchange(&mut self, atoms: &mut Atoms, domain: &mut Domain) {
        let Some(([fxy, fxz, fyz], _)) = self.flip_due.take() else { return };
        domain.yz = self.tilts[0].flip;
        domain.xz = self.tilts[1].flip;
        domain.xy = self.tilts[2].flip;
        for k in 0..3 {
            self.tilts[k].target = self.tilts[k].flip;
        }
        flip_images(atoms, [fxy, fxz, fyz]);
        for (x, img) in atoms.x.iter_mut().zip(atoms.image.iter_mut()) {
            domain.remap(x, img);
        }
    }

    /// Which box components the fix changes (LAMMPS's `dimflag`, xx yy zz yz xz xy).
    pub fn dimflag(&self) -> [bool; 6] {
        std::array::from_fn(|k| if k < 3 { self.controls(k) } else { self.tilts[k - 3].style != TiltStyle::None })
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
        let now = [domain.yz, domain.xz, domain.xy];
        for k in 0..3 {
            let len = |m: usize| self.dims[m].hi_start - self.dims[m].lo_start;
            // The erate of yz and xz is per z length, of xy per y length.
            let across = if k == 2 { len(1) } else { len(2) };
            let t = &mut self.tilts[k];
            t.start = if span.firststep == span.beginstep { now[k] } else { t.initial };
            match t.style {
                TiltStyle::Final(f) => t.stop = f,
                TiltStyle::Delta(d) => t.stop = t.start + d,
                TiltStyle::Vel(v) => t.stop = t.start + delt * v,
                TiltStyle::Erate(r) => t.stop = t.start + delt * r * across,
                TiltStyle::Trate(r) => t.stop = t.start * (r * delt).exp(),
                TiltStyle::Wiggle { amplitude, period } => t.stop = t.start + amplitude * (2.0 * std::f64::consts::PI * delt / period).sin(),
                TiltStyle::None | TiltStyle::Variable => {}
            }
            if matches!(t.style, TiltStyle::Trate(_)) && t.start == 0.0 {
                return Err(DeformError::TrateZeroTilt);
            }
        }
        // The constant rates (`h_rate`) of the styles that have one; the others set theirs at each step.
        self.h_rate = [0.0; 6];
        for (k, d) in self.dims.iter().enumerate() {
            if matches!(d.style, DimStyle::Final { .. } | DimStyle::Delta { .. } | DimStyle::Scale(_) | DimStyle::Vel(_) | DimStyle::Erate(_)) {
                let (dlo, dhi) = if delt != 0.0 { ((d.lo_stop - d.lo_start) / delt, (d.hi_stop - d.hi_start) / delt) } else { (0.0, 0.0) };
                self.h_rate[k] = dhi - dlo;
            }
        }
        for k in 0..3 {
            let t = &self.tilts[k];
            if matches!(t.style, TiltStyle::Final(_) | TiltStyle::Delta(_) | TiltStyle::Vel(_) | TiltStyle::Erate(_)) {
                self.h_rate[3 + k] = if delt != 0.0 { (t.stop - t.start) / delt } else { 0.0 };
            }
        }
        Ok(())
    }

    /// `FixDeform::end_of_step` at `step`: every controlled dimension takes its target, and with `remap x` the
    /// group's atoms keep their fractional coordinates. `variables`: the values of the `variable` styles,
    /// evaluated by the caller at this step.
    pub fn end_of_step(&mut self, step: i64, span: RunSpan, variables: &Variables, atoms: &mut Atoms, domain: &mut Domain, groupbit: u32) {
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
                    self.h_rate[k] = r * domain.h()[k];
                }
                DimStyle::Wiggle { amplitude, period } => {
                    let delt = (step - span.beginstep) as f64 * span.dt;
                    d.lo_target = lo - 0.5 * amplitude * (twopi * delt / period).sin();
                    d.hi_target = hi + 0.5 * amplitude * (twopi * delt / period).sin();
                    self.h_rate[k] = twopi / period * amplitude * (twopi * delt / period).cos();
                }
                DimStyle::Variable => {
                    let [del, rate] = variables.dims[k];
                    d.lo_target = lo - 0.5 * del;
                    d.hi_target = hi + 0.5 * del;
                    self.h_rate[k] = rate;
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
        if domain.triclinic {
            self.tilt_targets(step, span, delta, &variables.tilts, domain);
            if self.flip {
                self.find_flip(step, domain);
            }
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
        if domain.triclinic {
            let [yz, xz, xy] = self.tilts.map(|t| (t.style != TiltStyle::None).then_some(t.target));
            domain.yz = yz.unwrap_or(domain.yz);
            domain.xz = xz.unwrap_or(domain.xz);
            domain.xy = xy.unwrap_or(domain.xy);
        }
        domain.h_rate = self.h_rate;
        if remap {
            for i in 0..atoms.len() {
                if atoms.mask[i] & groupbit != 0 {
                    atoms.x[i] = domain.lamda2x(&atoms.x[i]);
                }
            }
        }
    }

    /// The tilt targets of `FixDeform::end_of_step`, each then moved by whole box lengths to the one nearest the
    /// current tilt (so a flipped box keeps deforming from its flipped shape), with LAMMPS's loops and test.
    fn tilt_targets(&mut self, step: i64, span: RunSpan, delta: f64, variables: &[[f64; 2]; 3], domain: &Domain) {
        let h = domain.h();
        let twopi = 2.0 * std::f64::consts::PI;
        let now = [domain.yz, domain.xz, domain.xy];
        for k in 0..3 {
            let t = &mut self.tilts[k];
            let delt = (step - span.beginstep) as f64 * span.dt;
            t.target = match t.style {
                TiltStyle::None => now[k],
                TiltStyle::Trate(r) => {
                    self.h_rate[3 + k] = r * h[3 + k];
                    t.start * (r * delt).exp()
                }
                TiltStyle::Wiggle { amplitude, period } => {
                    self.h_rate[3 + k] = twopi / period * amplitude * (twopi * delt / period).cos();
                    t.start + amplitude * (twopi * delt / period).sin()
                }
                TiltStyle::Variable => {
                    self.h_rate[3 + k] = variables[k][1];
                    t.start + variables[k][0]
                }
                _ => t.start + delta * (t.stop - t.start),
            };
            // yz against y, xz and xy against x.
            let idenom = if k == 0 { 1 } else { 0 };
            let denom = self.dims[idenom].hi_target - self.dims[idenom].lo_target;
            let current = h[3 + k] / h[idenom];
            while t.target / denom - current > 0.0 {
                t.target -= denom;
            }
            while t.target / denom - current < 0.0 {
                t.target += denom;
            }
            if (t.target / denom - 1.0 - current).abs() < (t.target / denom - current).abs() {
                t.target -= denom;
            }
        }
    }

    /// The flip test of `FixDeform::end_of_step`: a tilt beyond half its box length is brought back by one
    /// length (yz first, which carries xz with xy), the flip done at the next step's re-neighboring.
    fn find_flip(&mut self, step: i64, domain: &Domain) {
        let xprd = self.dims[0].hi_target - self.dims[0].lo_target;
        let yprd = self.dims[1].hi_target - self.dims[1].lo_target;
        let (xinv, yinv) = (1.0 / xprd, 1.0 / yprd);
        let [yz, xz, xy] = self.tilts.map(|t| t.target);
        let out = |v: f64, inv: f64| v * inv < -0.5 || v * inv > 0.5;
        if !(out(yz, yinv) || out(xz, xinv) || out(xy, xinv)) {
            return;
        }
        let (mut fyz_t, mut fxz_t, mut fxy_t) = (yz, xz, xy);
        let (mut fxy, mut fxz, mut fyz) = (0, 0, 0);
        if domain.periodic(1) {
            if fyz_t * yinv < -0.5 {
                fyz_t += yprd;
                fxz_t += fxy_t;
                fyz = 1;
            } else if fyz_t * yinv > 0.5 {
                fyz_t -= yprd;
                fxz_t -= fxy_t;
                fyz = -1;
            }
        }
        if domain.periodic(0) {
            // Both tests in turn, not `else if`, as LAMMPS writes them.
            let fold = |t: &mut f64, flag: &mut i32| {
                if *t * xinv < -0.5 {
                    *t += xprd;
                    *flag = 1;
                }
                if *t * xinv > 0.5 {
                    *t -= xprd;
                    *flag = -1;
                }
            };
            fold(&mut fxz_t, &mut fxz);
            fold(&mut fxy_t, &mut fxy);
        }
        self.tilts[0].flip = fyz_t;
        self.tilts[1].flip = fxz_t;
        self.tilts[2].flip = fxy_t;
        self.flip_due = (fxy != 0 || fxz != 0 || fyz != 0).then_some(([fxy, fxz, fyz], step + 1));
    }
}

/// `Domain::image_flip`: the image flags of a box flipped by (xy, xz, yz) box lengths, y's first (x's reads it).
pub(crate) fn flip_images(atoms: &mut Atoms, [fxy, fxz, fyz]: [i32; 3]) {
    for img in atoms.image.iter_mut() {
        img[1] -= fyz * img[2];
        img[0] -= fxy * img[1] + fxz * img[2];
    }
}
