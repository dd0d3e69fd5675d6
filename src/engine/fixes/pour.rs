//! `fix pour` (`src/GRANULAR/fix_pour.cpp`, LAMMPS 29Sep2021), atom mode: spheres inserted into a block or z-axis
//! cylinder every `nfreq` steps at LAMMPS's pre_exchange, with LAMMPS's Park-Miller stream drawn in LAMMPS's order,
//! so the same atoms (ids, diameters, densities, positions, velocities) appear at the same steps as in `lmp`.
//!
//! In 2-D (`dimension 2`) the fall is along -y: disks are placed on a line across the block at a height y, with
//! z = 0, the count per insertion from the block's area over a disk's (pi r^2), while each disk's mass stays
//! 4/3 pi r^3 density as LAMMPS 29Sep2021 sets it (`FixPour::pre_exchange`).
//!
//! One process holds the whole box, so LAMMPS's gathers of "atoms near the region" are the owned atoms in storage
//! order, and its sub-box test is the box test.

use crate::engine::atoms::Atoms;
use crate::engine::domain::Domain;
use crate::engine::proximity::ProximityGrid;
use crate::engine::random_park::RanPark;
use crate::engine::Vec3;

/// Where particles are inserted: the region's own numbers, read once when the fix is defined (LAMMPS copies them
/// out of its `RegBlock` / `RegCylinder`).
#[derive(Clone, Debug, PartialEq)]
pub enum PourRegion {
    Block { xlo: f64, xhi: f64, ylo: f64, yhi: f64, zlo: f64, zhi: f64 },
    /// A z-axis cylinder: centre (xc, yc), radius rc, from zlo to zhi.
    Cylinder { xc: f64, yc: f64, rc: f64, zlo: f64, zhi: f64 },
}

impl PourRegion {
    /// The region's bounding box (a 2-D block's z range is 0).
    fn bounds(&self) -> (Vec3, Vec3) {
        match *self {
            PourRegion::Block { xlo, xhi, ylo, yhi, zlo, zhi } => (Vec3::new(xlo, ylo, zlo), Vec3::new(xhi, yhi, zhi)),
            PourRegion::Cylinder { xc, yc, rc, zlo, zhi } => (Vec3::new(xc - rc, yc - rc, zlo), Vec3::new(xc + rc, yc + rc, zhi)),
        }
    }

    /// The range along the fall axis: z in 3-D, y in 2-D (only a block pours in 2-D).
    fn fall_range(&self, dimension: usize) -> (f64, f64) {
        match *self {
            PourRegion::Block { ylo, yhi, .. } if dimension == 2 => (ylo, yhi),
            PourRegion::Block { zlo, zhi, .. } | PourRegion::Cylinder { zlo, zhi, .. } => (zlo, zhi),
        }
    }
}

/// `diam one D | range Dlo Dhi | poly N D1 P1 ...`, stored as radii (LAMMPS halves each diameter on reading).
#[derive(Clone, Debug, PartialEq)]
pub enum Diameters {
    One(f64),
    Range(f64, f64),
    /// (radius, fraction) pairs, fractions summing to 1.
    Poly(Vec<(f64, f64)>),
}

impl Diameters {
    /// The largest radius that can be inserted (`radius_max`).
    pub fn radius_max(&self) -> f64 {
        match self {
            Diameters::One(r) => *r,
            Diameters::Range(_, hi) => *hi,
            Diameters::Poly(p) => p.iter().map(|&(r, _)| r).fold(0.0, f64::max),
        }
    }
}

/// What the deck gave `fix pour`, checked by the interpreter.
#[derive(Clone, Debug)]
pub struct PourSettings {
    pub ninsert: i64,
    pub ntype: usize,
    pub seed: i32,
    pub region: PourRegion,
    pub diam: Diameters,
    pub density: (f64, f64),
    pub volfrac: f64,
    pub maxattempt: i64,
    pub rate: f64,
    /// vxlo, vxhi, vylo, vyhi, and the speed along the fall axis: vz in 3-D, vy in 2-D (whose `vel vxlo vxhi vy`
    /// leaves vylo and vyhi at 0).
    pub vel: [f64; 5],
    /// The simulation's dimension (2 pours along -y).
    pub dimension: usize,
    /// `id next`: tags continue from the largest tag at definition (`idnext`), not at each insertion.
    pub idnext: bool,
}

/// Why LAMMPS refuses the fix at definition, in its words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PourError {
    #[error("Fix pour insertion count per timestep is 0")]
    NothingPerInsertion,
}

#[derive(Clone, Debug)]
pub struct Pour {
    pub settings: PourSettings,
    random: RanPark,
    /// Gravity along z, negative (`grav = -magnitude * ftm2v`; ftm2v is 1 in lj and si units).
    pub grav: f64,
    /// Steps between insertions: the time to fall through the region's height.
    pub nfreq: i64,
    /// Particles per insertion.
    pub nper: i64,
    /// The step of the first insertion (`nfirst`), from which a moving region (`rate`) is placed.
    nfirst: i64,
    /// The step of the next insertion; 0 when done (LAMMPS's `next_reneighbor`, which also forces the rebuild).
    pub next_reneighbor: i64,
    pub ninserted: i64,
    /// The largest atom ID, found at each insertion (or once with `id next`).
    maxtag_all: i64,
}

/// What one insertion did, for the caller's bookkeeping and LAMMPS's warning.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Insertion {
    /// Particles placed, whether or not they landed in the box (LAMMPS adds them all to `atom->natoms`).
    pub placed: usize,
    /// Atoms actually appended to the storage.
    pub created: usize,
    /// Fewer than asked: "Less insertions than requested".
    pub short: bool,
}

impl Pour {
    /// `FixPour::FixPour` after the argument checks: the schedule from the fall time under `gravity` (the
    /// magnitude of the deck's first fix gravity), the count per insertion from the volume fraction. `step` and
    /// `dt` are the current ones; the first insertion is at the next step.
    pub fn new(settings: PourSettings, gravity: f64, step: i64, dt: f64, atoms: &Atoms) -> Result<Pour, PourError> {
        let mut random = RanPark::new(settings.seed);
        // LAMMPS warms the generator up 30 draws, against correlated first positions for consecutive seeds.
        for _ in 0..30 {
            random.uniform();
        }
        let grav = -gravity;
        let (zlo, zhi) = settings.region.fall_range(settings.dimension);
        // Smallest positive t with zhi + vz t + g t^2 / 2 = zlo + rate t (y and vy in 2-D).
        let v_relative = settings.vel[4] - settings.rate;
        let delta = zhi - zlo;
        let t = (-v_relative - (v_relative * v_relative - 2.0 * grav * delta).sqrt()) / grav;
        let nfreq = (t / dt + 0.5) as i64;
        let two_d = settings.dimension == 2;
        let volume = match settings.region {
            // 2-D: the block's area in the plane.
            PourRegion::Block { xlo, xhi, ylo, yhi, .. } if two_d => (xhi - xlo) * (yhi - ylo),
            PourRegion::Block { xlo, xhi, ylo, yhi, zlo, zhi } => {
                // LAMMPS counts at least a unit depth in y, for quasi-2d boxes.
                let dy = (yhi - ylo).max(1.0);
                (xhi - xlo) * dy * (zhi - zlo)
            }
            PourRegion::Cylinder { rc, zlo, zhi, .. } => std::f64::consts::PI * rc * rc * (zhi - zlo),
        };
        let volume_one = match &settings.diam {
            Diameters::One(_) | Diameters::Range(..) if two_d => {
                let r = settings.diam.radius_max();
                std::f64::consts::PI * r * r
            }
            Diameters::Poly(p) if two_d => p.iter().fold(0.0, |sum, &(r, frac)| sum + (std::f64::consts::PI * r * r) * frac),
            Diameters::One(_) | Diameters::Range(..) => {
                let r = settings.diam.radius_max();
                4.0 / 3.0 * std::f64::consts::PI * r * r * r
            }
            Diameters::Poly(p) => p.iter().fold(0.0, |sum, &(r, frac)| sum + (4.0 / 3.0 * std::f64::consts::PI * r * r * r) * frac),
        };
        let nper = (settings.volfrac * volume / volume_one) as i64;
        if nper == 0 {
            return Err(PourError::NothingPerInsertion);
        }
        let mut pour = Pour { settings, random, grav, nfreq, nper, nfirst: step + 1, next_reneighbor: step + 1, ninserted: 0, maxtag_all: 0 };
        if pour.settings.idnext {
            pour.maxtag_all = max_tag(atoms);
        }
        Ok(pour)
    }

    /// LAMMPS's line at definition: "Particle insertion: N every M steps, T by step S".
    pub fn announcement(&self, step: i64) -> String {
        let nfinal = step + 1 + (self.settings.ninsert - 1) / self.nper * self.nfreq;
        format!("Particle insertion: {} every {} steps, {} by step {}\n", self.nper, self.nfreq, self.settings.ninsert, nfinal)
    }

    /// The largest radius this fix inserts for atom type `t` (`FixPour::extract("radius")`), which the granular
    /// pair style counts into its cutoffs before any such atom exists.
    pub fn radius_for_type(&self, t: usize) -> f64 {
        if t == self.settings.ntype {
            self.settings.diam.radius_max()
        } else {
            0.0
        }
    }

    /// `FixPour::setup_pre_exchange`, at each run's setup: the next insertion is the run's first step, whatever
    /// the schedule said (so every run restarts the schedule; LAMMPS's behaviour, kept on purpose).
    pub fn setup_pre_exchange(&mut self, step: i64) {
        self.next_reneighbor = if self.ninserted < self.settings.ninsert { step + 1 } else { 0 };
    }

    /// Whether this step re-neighbors for an insertion (`Neighbor::decide`'s check of `next_reneighbor`).
    pub fn forces_rebuild(&self, step: i64) -> bool {
        self.next_reneighbor != 0 && self.next_reneighbor == step
    }

    /// `FixPour::pre_exchange`: at an insertion step, the particles placed one by one, each at a random height
    /// (biased so insertion looks uniform in time) and retried at that height until it overlaps neither the atoms
    /// near the region nor the particles placed before it, within `maxattempt` tries per particle shared over the
    /// whole insertion; then appended with the velocity of a fall from the region's top. Atoms get `mask`
    /// (all plus the fix's group).
    pub fn pre_exchange(&mut self, step: i64, dt: f64, atoms: &mut Atoms, domain: &Domain, mask: u32) -> Option<Insertion> {
        if self.next_reneighbor != step {
            return None;
        }
        if !self.settings.idnext {
            self.maxtag_all = max_tag(atoms);
        }
        let s = &self.settings;
        let nnew = self.nper.min(s.ninsert - self.ninserted);
        let two_d = s.dimension == 2;
        let (zlo, zhi) = s.region.fall_range(s.dimension);
        let shift = (step - self.nfirst) as f64 * dt * s.rate;
        let lo_current = zlo + shift;
        let hi_current = zhi + shift;
        let radius_max = s.diam.radius_max();

        // Atoms that could touch a particle inserted anywhere in the region, then the particles inserted.
        let mut near: Vec<[f64; 4]> = Vec::new();
        for i in 0..atoms.len() {
            if self.near_region(&atoms.x[i], atoms.radius[i] + radius_max, lo_current, hi_current, domain) {
                let x = atoms.x[i];
                near.push([x[0], x[1], x[2], atoms.radius[i]]);
            }
        }
        let nprevious = near.len();
        let maxiter = nnew * s.maxattempt;
        let mut attempt = 0;
        let mut nsuccess = 0;
        let mut created = 0;
        let prd = domain.prd();
        // LAMMPS tests each trial position against every near particle; the grid offers the ones within the
        // largest radius sum, on which the same test runs, so the same positions are accepted.
        let reach = radius_max + near.iter().fold(radius_max, |m, n| m.max(n[3]));
        let (mut lo, mut hi) = s.region.bounds();
        let fall = if two_d { 1 } else { 2 };
        (lo[fall], hi[fall]) = (lo_current, hi_current);
        for k in 0..3 {
            if domain.periodic(k) {
                (lo[k], hi[k]) = (domain.lo[k], domain.hi[k]);
            }
        }
        let mut grid = ProximityGrid::new(lo, hi, [0, 1, 2].map(|k| domain.periodic(k)), reach, nprevious + nnew.max(0) as usize);
        for n in &near {
            grid.insert(&[n[0], n[1], n[2]]);
        }
        while nsuccess < nnew {
            let rn = self.random.uniform();
            let h = hi_current - rn * rn * (hi_current - lo_current);
            let radtmp = self.radius_sample();
            let mut placed = None;
            while attempt < maxiter {
                attempt += 1;
                let c = self.xyz_random(h);
                let clear = !grid.any_near(&c, |k| {
                    let n = &near[k];
                    let mut d = [c[0] - n[0], c[1] - n[1], c[2] - n[2]];
                    minimum_image(&mut d, domain, &prd);
                    let rsq = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                    let radsum = radtmp + n[3];
                    rsq <= radsum * radsum
                });
                if clear {
                    placed = Some(c);
                    break;
                }
            }
            let Some(c) = placed else { break };
            nsuccess += 1;
            near.push([c[0], c[1], c[2], radtmp]);
            grid.insert(&c);
            let s = &self.settings;
            let [vxlo, vxhi, vylo, vyhi, vz] = s.vel;
            let vnew = if two_d {
                // One draw (vx); vy is the fall's from the region's top.
                let vx = vxlo + self.random.uniform() * (vxhi - vxlo);
                Vec3::new(vx, -(vz * vz + 2.0 * self.grav * (c[1] - hi_current)).sqrt(), 0.0)
            } else {
                let vx = vxlo + self.random.uniform() * (vxhi - vxlo);
                let vy = vylo + self.random.uniform() * (vyhi - vylo);
                Vec3::new(vx, vy, -(vz * vz + 2.0 * self.grav * (c[2] - hi_current)).sqrt())
            };
            let (dlo, dhi) = self.settings.density;
            let denstmp = dlo + self.random.uniform() * (dhi - dlo);
            // The owner test of one process: inside the box, or above its top (a particle poured from above a
            // shrink-wrapped top goes to the topmost process). Others are counted but not created, as in LAMMPS.
            let (lo, hi) = (domain.lo, domain.hi);
            let inside_xy = c[0] >= lo[0] && c[0] < hi[0] && c[1] >= lo[1] && c[1] < hi[1];
            let inside = inside_xy && c[2] >= lo[2] && c[2] < hi[2];
            let owned = if two_d {
                // Above the top along y goes to the topmost process (z = 0 is in the box).
                inside || (c[1] >= hi[1] && c[0] >= lo[0] && c[0] < hi[0])
            } else {
                inside || (inside_xy && c[2] >= hi[2])
            };
            if owned {
                // AtomVecSphere::create_atom, then FixPour's radius and `4.0*MY_PI/3.0 * r*r*r * dens`.
                let rmass = 4.0 * std::f64::consts::PI / 3.0 * radtmp * radtmp * radtmp * denstmp;
                atoms.push(self.maxtag_all + 1, self.settings.ntype, Vec3::new(c[0], c[1], c[2]), radtmp, rmass, [0, 0, 0]);
                let n = atoms.len() - 1;
                atoms.mask[n] = mask;
                atoms.v[n] = vnew;
                created += 1;
            }
            self.maxtag_all += 1;
        }
        let placed = near.len() - nprevious;
        self.ninserted += placed as i64;
        let short = (placed as i64) < nnew;
        self.next_reneighbor = if self.ninserted < self.settings.ninsert { self.next_reneighbor + self.nfreq } else { 0 };
        Some(Insertion { placed, created, short })
    }

    /// `FixPour::overlap`: whether an atom at `x` within `delta` (its radius plus the largest inserted one) of
    /// the region between the current heights, periodic axes wrapped.
    fn near_region(&self, x: &Vec3, delta: f64, lo_current: f64, hi_current: f64, domain: &Domain) -> bool {
        match self.settings.region {
            PourRegion::Block { xlo, xhi, .. } if self.settings.dimension == 2 => !outside(domain, 0, x[0], xlo - delta, xhi + delta) && !outside(domain, 1, x[1], lo_current - delta, hi_current + delta),
            PourRegion::Block { xlo, xhi, ylo, yhi, .. } => {
                !outside(domain, 0, x[0], xlo - delta, xhi + delta) && !outside(domain, 1, x[1], ylo - delta, yhi + delta) && !outside(domain, 2, x[2], lo_current - delta, hi_current + delta)
            }
            PourRegion::Cylinder { xc, yc, rc, .. } => {
                let mut d = [x[0] - xc, x[1] - yc, 0.0];
                minimum_image(&mut d, domain, &domain.prd());
                let rsq = d[0] * d[0] + d[1] * d[1];
                let r = rc + delta;
                rsq <= r * r && !outside(domain, 2, x[2], lo_current - delta, hi_current + delta)
            }
        }
    }

    /// `FixPour::xyz_random`: a point at height h, uniform over the block's or the cylinder's cross-section (the
    /// cylinder by rejection from its bounding square); in 2-D, uniform in x at y = h, z = 0.
    fn xyz_random(&mut self, h: f64) -> [f64; 3] {
        match self.settings.region {
            PourRegion::Block { xlo, xhi, .. } if self.settings.dimension == 2 => [xlo + self.random.uniform() * (xhi - xlo), h, 0.0],
            PourRegion::Block { xlo, xhi, ylo, yhi, .. } => {
                let x = xlo + self.random.uniform() * (xhi - xlo);
                let y = ylo + self.random.uniform() * (yhi - ylo);
                [x, y, h]
            }
            PourRegion::Cylinder { xc, yc, rc, .. } => loop {
                let r1 = self.random.uniform() - 0.5;
                let r2 = self.random.uniform() - 0.5;
                if r1 * r1 + r2 * r2 < 0.25 {
                    break [xc + 2.0 * r1 * rc, yc + 2.0 * r2 * rc, h];
                }
            },
        }
    }

    /// `FixPour::radius_sample`: one radius (a draw only for range and poly).
    fn radius_sample(&mut self) -> f64 {
        match &self.settings.diam {
            Diameters::One(r) => *r,
            Diameters::Range(lo, hi) => {
                let (lo, hi) = (*lo, *hi);
                lo + self.random.uniform() * (hi - lo)
            }
            Diameters::Poly(p) => {
                let value = self.random.uniform();
                let mut i = 0;
                let mut sum = 0.0;
                // The first class whose cumulative fraction reaches the draw; the last one if rounding leaves
                // the sum just below it (LAMMPS would read past its array there).
                while sum < value && i < p.len() {
                    sum += p[i].1;
                    i += 1;
                }
                p[i.max(1) - 1].0
            }
        }
    }
}

fn max_tag(atoms: &Atoms) -> i64 {
    atoms.tag.iter().copied().max().unwrap_or(0).max(0)
}

/// `Domain::minimum_image` of an orthogonal box: each periodic component brought within half a period.
fn minimum_image(d: &mut [f64; 3], domain: &Domain, prd: &Vec3) {
    for k in 0..3 {
        if domain.periodic(k) {
            let half = 0.5 * prd[k];
            while d[k].abs() > half {
                if d[k] < 0.0 {
                    d[k] += prd[k];
                } else {
                    d[k] -= prd[k];
                }
            }
        }
    }
}

/// `FixPour::outside`: whether `value` lies outside [lo, hi] along `dim`, the range wrapped around a periodic box.
fn outside(domain: &Domain, dim: usize, value: f64, lo: f64, hi: f64) -> bool {
    let outside_range = value < lo || value > hi;
    if !outside_range || !domain.periodic(dim) {
        return outside_range;
    }
    let (boxlo, boxhi) = (domain.lo[dim], domain.hi[dim]);
    let prd = domain.prd()[dim];
    if (lo < boxlo && hi > boxhi) || (hi - lo) > prd {
        false
    } else if lo < boxlo {
        value > hi && value < lo + prd
    } else if hi > boxhi {
        value < lo && value > hi - prd
    } else {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn in_pour(diam: Diameters) -> PourSettings {
        PourSettings {
            ninsert: 3000,
            ntype: 1,
            seed: 300719,
            region: PourRegion::Block { xlo: -9.0, xhi: 9.0, ylo: -9.0, yhi: 9.0, zlo: 10.0, zhi: 15.0 },
            diam,
            density: (1.0, 1.0),
            volfrac: 0.13,
            maxattempt: 50,
            rate: 0.0,
            vel: [0.0; 5],
            dimension: 3,
            idnext: false,
        }
    }

    /// examples/pour/in.pour's schedule, as lmp prints it: "Particle insertion: 402 every 3162 steps, 3000 by
    /// step 22135" (a fall of 5 under g = 1 takes sqrt(10) = 3.162 time units, at dt = 0.001).
    #[test]
    fn schedule_of_examples_pour() {
        let p = Pour::new(in_pour(Diameters::One(0.5)), 1.0, 0, 0.001, &Atoms::default()).unwrap();
        assert_eq!((p.nper, p.nfreq, p.next_reneighbor), (402, 3162, 1));
        assert_eq!(p.announcement(0), "Particle insertion: 402 every 3162 steps, 3000 by step 22135\n");
        assert_eq!(p.radius_for_type(1), 0.5);
        assert_eq!(p.radius_for_type(2), 0.0);
    }

    /// A poly draw lands in the first class whose cumulative fraction reaches it, and never past the last.
    #[test]
    fn poly_radius_stays_in_its_classes() {
        let classes = vec![(0.3, 0.25), (0.45, 0.5), (0.55, 0.25)];
        let mut p = Pour::new(in_pour(Diameters::Poly(classes.clone())), 1.0, 0, 0.001, &Atoms::default()).unwrap();
        let mut seen = [0usize; 3];
        for _ in 0..4000 {
            let r = p.radius_sample();
            let k = classes.iter().position(|c| c.0 == r).expect("a class radius");
            seen[k] += 1;
        }
        // Fractions 1/4, 1/2, 1/4 within a few standard deviations (sqrt(4000 * 0.25 * 0.75) = 27).
        assert!((seen[0] as i64 - 1000).abs() < 150 && (seen[1] as i64 - 2000).abs() < 150 && (seen[2] as i64 - 1000).abs() < 150, "{seen:?}");
        assert_eq!(p.settings.diam.radius_max(), 0.55);
    }

    /// An insertion appends atoms after the existing ones with the next IDs, the fix's mask, the fall velocity
    /// from the region's top, and inside the region; and schedules the next insertion nfreq steps on.
    #[test]
    fn insertion_appends_atoms_inside_the_region() {
        let domain = Domain::new([[crate::engine::domain::Side::Periodic; 2], [crate::engine::domain::Side::Periodic; 2], [crate::engine::domain::Side::Fixed, crate::engine::domain::Side::ShrinkMin]], Vec3::new(-10.0, -10.0, -0.5), Vec3::new(10.0, 10.0, 16.0));
        let mut atoms = Atoms::default();
        atoms.push(7, 1, Vec3::new(0.0, 0.0, 1.0), 0.5, 1.0, [0, 0, 0]);
        let mut p = Pour::new(in_pour(Diameters::One(0.5)), 1.0, 0, 0.001, &atoms).unwrap();
        assert_eq!(p.pre_exchange(2, 0.001, &mut atoms, &domain, 0b11), None);
        let ins = p.pre_exchange(1, 0.001, &mut atoms, &domain, 0b11).unwrap();
        assert_eq!((ins.placed, ins.created, ins.short), (402, 402, false));
        assert_eq!(atoms.len(), 403);
        assert_eq!(&atoms.tag[..3], &[7, 8, 9]);
        for i in 1..atoms.len() {
            let (x, v) = (atoms.x[i], atoms.v[i]);
            assert!(x[0] >= -9.0 && x[0] <= 9.0 && x[1] >= -9.0 && x[1] <= 9.0 && x[2] >= 10.0 && x[2] <= 15.0);
            assert_eq!(v[2], -(2.0 * -1.0 * (x[2] - 15.0)).sqrt());
            assert_eq!(atoms.mask[i], 0b11);
        }
        assert_eq!((p.ninserted, p.next_reneighbor), (402, 1 + 3162));
    }
}
