//! Temperature computes: `compute temp` (`compute_temp.cpp`), `temp/sphere` (`compute_temp_sphere.cpp`, with a
//! `temp/region` bias and `dof all|rotate`) and `temp/region` (`compute_temp_region.cpp`). A scalar with its
//! degrees of freedom (thermo's ke and press multiply by them) and the kinetic energy tensor as a 6-vector.

use super::{region, Compute, ComputeError, Ctx};

#[derive(Clone, Debug, PartialEq)]
pub enum TempStyle {
    Plain,
    /// `rotate`: `dof rotate` (rotational energy only); `bias`: the ID of a temp/region compute whose
    /// region's outside atoms lose their translational velocity for the sum (LAMMPS's tempbias 2).
    Sphere { rotate: bool, bias: Option<String> },
    Region(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Temp {
    pub style: TempStyle,
    /// `compute_modify extra/dof` (default: the dimension; 0 for temp/sphere `dof rotate`).
    pub extra_dof: f64,
    /// `compute_modify dynamic/dof` (LAMMPS's `dynamic_user`).
    pub dynamic: bool,
    /// The dof counted at the last run's setup (`ComputeTemp::setup` → `dof_compute`), before extra/dof.
    pub counted: Option<Counted>,
}

/// `dof_compute`'s count: atoms of the group and their degrees of freedom before extra/dof is taken off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Counted {
    pub natoms: usize,
    pub dof: f64,
}

const INERTIA: f64 = 0.4;

impl Temp {
    pub fn new(style: TempStyle, dimension: usize) -> Temp {
        let extra_dof = match style {
            TempStyle::Sphere { rotate: true, .. } => 0.0,
            _ => dimension as f64,
        };
        Temp { style, extra_dof, dynamic: false, counted: None }
    }

    /// temp/region is the one bias sablier has (`tempbias` of temp/region).
    pub fn is_bias(&self) -> bool {
        matches!(self.style, TempStyle::Region(_))
    }

    /// `dof_compute` without the extra: the group's atom count and degrees of freedom.
    fn count(&self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<Counted, ComputeError> {
        let a = ctx.atoms;
        let sel = |i: usize| a.mask[i] & c.groupbit != 0;
        let natoms = (0..a.len()).filter(|&i| sel(i)).count();
        let dof = match &self.style {
            TempStyle::Plain | TempStyle::Region(_) => (ctx.dimension * natoms) as f64,
            TempStyle::Sphere { rotate, .. } => {
                // Per atom: translation unless `dof rotate`, rotation unless a point particle (radius 0).
                let one = |i: usize| sphere_dof(ctx.dimension, *rotate, a.radius[i]);
                let mut count: i64 = (0..a.len()).filter(|&i| sel(i)).map(one).sum();
                if let Some(rid) = bias {
                    // tempbias 2: the atoms outside the bias region give up all their counted dof.
                    let r = region(ctx, rid, "temp/region")?;
                    count -= (0..a.len()).filter(|&i| sel(i) && !r.matches(&a.x[i])).map(one).sum::<i64>();
                }
                count as f64
            }
        };
        Ok(Counted { natoms, dof })
    }

    /// `setup()` at a run's setup: the count the non-dynamic temperature keeps for the run.
    pub fn setup(&mut self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<(), ComputeError> {
        self.counted = match self.style {
            // temp/region counts its atoms at every invocation; its setup sets dof to 0.
            TempStyle::Region(_) => Some(Counted { natoms: 0, dof: 0.0 }),
            _ => Some(self.count(c, ctx, bias)?),
        };
        Ok(())
    }

    /// The scalar temperature and the degrees of freedom it used. `bias`: the region of the temp/region bias.
    pub fn scalar(&self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<(f64, f64), ComputeError> {
        let a = ctx.atoms;
        let sel = |i: usize| a.mask[i] & c.groupbit != 0;
        let mv2 = |i: usize| {
            let v = &a.v[i];
            (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * a.rmass[i]
        };
        let iw2 = |i: usize| {
            let w = &a.omega[i];
            (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * INERTIA * a.rmass[i] * a.radius[i] * a.radius[i]
        };
        let tfactor = |dof: f64| if dof > 0.0 { ctx.mvv2e / (dof * ctx.boltz) } else { 0.0 };
        let check = |dof: f64, natoms: usize| {
            if dof < 0.0 && natoms > 0 {
                Err(ComputeError("Temperature compute degrees of freedom < 0".into()))
            } else {
                Ok(())
            }
        };
        match &self.style {
            TempStyle::Plain => {
                let mut t = 0.0;
                for i in (0..a.len()).filter(|&i| sel(i)) {
                    t += mv2(i);
                }
                let n = self.current(c, ctx, None)?;
                let dof = n.dof - self.extra_dof;
                check(dof, n.natoms)?;
                Ok((t * tfactor(dof), dof))
            }
            TempStyle::Sphere { rotate, .. } => {
                let r = bias.map(|id| region(ctx, id, "temp/region")).transpose()?;
                let mut t = 0.0;
                for i in (0..a.len()).filter(|&i| sel(i)) {
                    if !rotate {
                        // The bias zeroes the velocities outside its region for the sum: their 0 adds nothing.
                        if r.is_none_or(|r| r.matches(&a.x[i])) {
                            t += mv2(i);
                        } else {
                            t += 0.0;
                        }
                    }
                    t += iw2(i);
                }
                // With a temp/region bias LAMMPS recounts at every invocation.
                let n = if bias.is_some() { self.count(c, ctx, bias)? } else { self.current(c, ctx, None)? };
                let dof = n.dof - self.extra_dof;
                check(dof, n.natoms)?;
                Ok((t * tfactor(dof), dof))
            }
            TempStyle::Region(rid) => {
                let r = region(ctx, rid, "temp/region")?;
                let (mut count, mut t) = (0usize, 0.0);
                for i in (0..a.len()).filter(|&i| sel(i) && r.matches(&a.x[i])) {
                    count += 1;
                    t += mv2(i);
                }
                let dof = (ctx.dimension * count) as f64 - self.extra_dof;
                check(dof, count)?;
                // mvv2e * t / (dof * boltz): a different rounding from temp's t * tfactor, as in LAMMPS.
                Ok((if dof > 0.0 { ctx.mvv2e * t / (dof * ctx.boltz) } else { 0.0 }, dof))
            }
        }
    }

    /// The count for this invocation: the setup's, or a new one with `dynamic/dof yes` (or before any run).
    fn current(&self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<Counted, ComputeError> {
        match self.counted {
            Some(n) if !self.dynamic => Ok(n),
            _ => self.count(c, ctx, bias),
        }
    }

    /// The kinetic energy tensor (xx yy zz xy xz yz), `compute_vector`.
    pub fn vector(&self, c: &Compute, ctx: &Ctx, bias: Option<&str>) -> Result<[f64; 6], ComputeError> {
        let a = ctx.atoms;
        let mut t = [0.0; 6];
        let mut add = |m: f64, v: &super::super::Vec3| add_mvv(&mut t, m, v);
        let zero = super::super::Vec3::zeros();
        match &self.style {
            TempStyle::Plain => {
                for i in (0..a.len()).filter(|&i| a.mask[i] & c.groupbit != 0) {
                    add(a.rmass[i], &a.v[i]);
                }
            }
            TempStyle::Sphere { rotate, .. } => {
                let r = bias.map(|id| region(ctx, id, "temp/region")).transpose()?;
                for i in (0..a.len()).filter(|&i| a.mask[i] & c.groupbit != 0) {
                    if !rotate {
                        let inside = r.is_none_or(|r| r.matches(&a.x[i]));
                        add(a.rmass[i], if inside { &a.v[i] } else { &zero });
                    }
                    add(INERTIA * a.rmass[i] * a.radius[i] * a.radius[i], &a.omega[i]);
                }
            }
            TempStyle::Region(rid) => {
                let r = region(ctx, rid, "temp/region")?;
                for i in (0..a.len()).filter(|&i| a.mask[i] & c.groupbit != 0 && r.matches(&a.x[i])) {
                    add(a.rmass[i], &a.v[i]);
                }
            }
        }
        Ok(t.map(|x| x * ctx.mvv2e))
    }
}

/// One sphere's degrees of freedom in temp/sphere's count (`dof_compute`).
fn sphere_dof(dimension: usize, rotate: bool, radius: f64) -> i64 {
    let (trans, rot) = if dimension == 3 { (3, 3) } else { (2, 1) };
    match (radius == 0.0, rotate) {
        (true, false) => trans,
        (true, true) => 0,
        (false, false) => trans + rot,
        (false, true) => rot,
    }
}

/// One atom's m v v terms (xx yy zz xy xz yz) added to a tensor, in the order of LAMMPS's compute_vector loops and
/// of `ComputeStressAtom`'s kinetic part.
pub(crate) fn add_mvv(t: &mut [f64; 6], m: f64, v: &super::super::Vec3) {
    t[0] += m * v[0] * v[0];
    t[1] += m * v[1] * v[1];
    t[2] += m * v[2] * v[2];
    t[3] += m * v[0] * v[1];
    t[4] += m * v[0] * v[2];
    t[5] += m * v[1] * v[2];
}
