//! The simulation box and its boundaries (`src/domain.cpp`): periodic wrap, shrink-wrap with
//! minimum (`m`), and which atoms a fixed (`f`) side loses.

use super::atoms::Atoms;
use super::Vec3;

/// One side of one axis, as the `boundary` command spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Periodic,
    Fixed,
    Shrink,
    ShrinkMin,
}

impl Side {
    pub fn letter(self) -> char {
        match self {
            Side::Periodic => 'p',
            Side::Fixed => 'f',
            Side::Shrink => 's',
            Side::ShrinkMin => 'm',
        }
    }
    pub fn from_letter(c: char) -> Option<Side> {
        Some(match c {
            'p' => Side::Periodic,
            'f' => Side::Fixed,
            's' => Side::Shrink,
            'm' => Side::ShrinkMin,
            _ => return None,
        })
    }
    fn shrinks(self) -> bool {
        matches!(self, Side::Shrink | Side::ShrinkMin)
    }
}

/// LAMMPS's `SMALL` for shrink-wrap padding, relative to the initial box length.
const SMALL: f64 = 1.0e-4;

#[derive(Clone, Debug)]
pub struct Domain {
    pub boundary: [[Side; 2]; 3],
    pub lo: Vec3,
    pub hi: Vec3,
    /// Box of `set_initial_box` (after read_data), the floor of `m` sides.
    min_lo: Vec3,
    min_hi: Vec3,
    small: Vec3,
    /// `dimension` (2 or 3). A 2-D box keeps z periodic (LAMMPS requires it) but has no images along z: its
    /// communication makes no z ghosts (`CommBrick::setup` sets `maxneed[2] = 0`) and its bins have one z layer.
    pub dimension: usize,
    /// A fix changes the box during runs (`fix deform`: LAMMPS's `Fix::box_change`), set at each run's setup.
    /// With shrink-wrapping it makes `box_changes`, which narrows the rebuild check and re-lays the bins.
    pub deformed_by_fix: bool,
}

impl Domain {
    pub fn new(boundary: [[Side; 2]; 3], lo: Vec3, hi: Vec3) -> Domain {
        let mut d = Domain { boundary, lo, hi, min_lo: lo, min_hi: hi, small: Vec3::zeros(), dimension: 3, deformed_by_fix: false };
        d.set_initial_box();
        d
    }

    /// `Domain::set_initial_box`: remember the `m` floor and pad `s` sides (also after `change_box` sets a side).
    pub fn set_initial_box(&mut self) {
        for k in 0..3 {
            self.small[k] = SMALL * (self.hi[k] - self.lo[k]);
            if self.boundary[k][0] == Side::Shrink {
                self.lo[k] -= self.small[k];
            }
            if self.boundary[k][1] == Side::Shrink {
                self.hi[k] += self.small[k];
            }
            self.min_lo[k] = self.lo[k];
            self.min_hi[k] = self.hi[k];
        }
    }

    pub fn periodic(&self, k: usize) -> bool {
        self.boundary[k][0] == Side::Periodic
    }

    /// Whether pairs and ghosts reach across this axis's periodic boundary: a periodic axis within the
    /// dimension (z of a 2-D box is periodic but never imaged).
    pub fn imaged(&self, k: usize) -> bool {
        k < self.dimension && self.periodic(k)
    }

    pub fn any_periodic(&self) -> bool {
        (0..3).any(|k| self.periodic(k))
    }

    pub fn prd(&self) -> Vec3 {
        self.hi - self.lo
    }

    /// The box volume, or its area in 2-D (the `vol` thermo keyword, `Thermo::compute_vol`, and the pressure's).
    pub fn volume(&self) -> f64 {
        let p = self.prd();
        if self.dimension == 2 {
            p[0] * p[1]
        } else {
            p[0] * p[1] * p[2]
        }
    }

    /// True when the box changes during a run (`Domain::box_change`): a shrink-wrapped side or a fix deform.
    pub fn box_changes(&self) -> bool {
        self.shrink_wraps() || self.deformed_by_fix
    }

    /// True when any side is shrink-wrapped (LAMMPS's `nonperiodic == 2`).
    pub fn shrink_wraps(&self) -> bool {
        self.boundary.iter().any(|s| s[0].shrinks() || s[1].shrinks())
    }

    /// `Domain::x2lamda` of an orthogonal box: the fraction of the box along each axis, (x - lo) * (1 / prd).
    pub fn x2lamda(&self, x: &Vec3) -> Vec3 {
        let p = self.prd();
        let inv = Vec3::new(1.0 / p[0], 1.0 / p[1], 1.0 / p[2]);
        Vec3::new(inv[0] * (x[0] - self.lo[0]), inv[1] * (x[1] - self.lo[1]), inv[2] * (x[2] - self.lo[2]))
    }

    /// `Domain::lamda2x` of an orthogonal box: prd * lamda + lo.
    pub fn lamda2x(&self, l: &Vec3) -> Vec3 {
        let p = self.prd();
        Vec3::new(p[0] * l[0] + self.lo[0], p[1] * l[1] + self.lo[1], p[2] * l[2] + self.lo[2])
    }

    /// The `pp pp fm` text of dump headers.
    pub fn boundary_string(&self) -> String {
        self.boundary
            .iter()
            .map(|s| format!("{}{}", s[0].letter(), s[1].letter()))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// `Domain::pbc`: wrap periodic coordinates into the box and count images.
    pub fn pbc(&self, atoms: &mut Atoms) {
        for k in 0..3 {
            if !self.periodic(k) {
                continue;
            }
            let (lo, hi, period) = (self.lo[k], self.hi[k], self.hi[k] - self.lo[k]);
            for i in 0..atoms.len() {
                let x = &mut atoms.x[i][k];
                if *x < lo {
                    *x += period;
                    atoms.image[i][k] -= 1;
                }
                if *x >= hi {
                    *x -= period;
                    *x = x.max(lo);
                    atoms.image[i][k] += 1;
                }
            }
        }
    }

    /// `Domain::reset_box`: shrink-wrap to atom centres (+ small), never below the initial box for `m`.
    pub fn reset_box(&mut self, atoms: &Atoms) {
        if atoms.is_empty() || !self.shrink_wraps() {
            return;
        }
        let mut emin = Vec3::repeat(f64::INFINITY);
        let mut emax = Vec3::repeat(f64::NEG_INFINITY);
        for x in &atoms.x {
            for k in 0..3 {
                emin[k] = emin[k].min(x[k]);
                emax[k] = emax[k].max(x[k]);
            }
        }
        for k in 0..3 {
            if self.periodic(k) {
                continue;
            }
            match self.boundary[k][0] {
                Side::Shrink => self.lo[k] = emin[k] - self.small[k],
                Side::ShrinkMin => self.lo[k] = (emin[k] - self.small[k]).min(self.min_lo[k]),
                _ => {}
            }
            match self.boundary[k][1] {
                Side::Shrink => self.hi[k] = emax[k] + self.small[k],
                Side::ShrinkMin => self.hi[k] = (emax[k] + self.small[k]).max(self.min_hi[k]),
                _ => {}
            }
        }
    }

    /// Atoms an exchange would drop: outside the box along any axis (through a fixed side, or further
    /// than one period along a periodic one; shrink-wrapped sides follow the atoms).
    pub fn outside(&self, x: &Vec3) -> bool {
        // Periodic axes too, as `CommBrick::exchange`: `pbc` wraps by one period only, so an atom that
        // moved more than a box length in one step is still outside and LAMMPS drops it ("Lost atoms").
        (0..3).any(|k| x[k] < self.lo[k] || x[k] >= self.hi[k])
    }

    /// Unwrapped coordinate (`Domain::unmap`).
    pub fn unmap(&self, x: &Vec3, image: &[i32; 3]) -> Vec3 {
        let p = self.prd();
        Vec3::new(
            x[0] + image[0] as f64 * p[0],
            x[1] + image[1] as f64 * p[1],
            x[2] + image[2] as f64 * p[2],
        )
    }

    /// `Domain::remap`: wrap `x` into the box along periodic axes, counting the images crossed.
    pub fn remap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        for k in 0..3 {
            if !self.periodic(k) {
                continue;
            }
            let (lo, hi, period) = (self.lo[k], self.hi[k], self.hi[k] - self.lo[k]);
            // One period at a time, as LAMMPS; callers keep coordinates within a few periods (a non-finite one
            // would never come back, so it is left alone).
            if !x[k].is_finite() {
                continue;
            }
            while x[k] < lo {
                x[k] += period;
                image[k] -= 1;
            }
            while x[k] >= hi {
                x[k] -= period;
                image[k] += 1;
            }
            x[k] = x[k].max(lo);
        }
    }

    /// `Domain::remap_near`: put `x` in the periodic image closest to `near`.
    pub fn remap_near(&self, x: &mut Vec3, near: &Vec3) {
        for k in 0..3 {
            if !self.periodic(k) {
                continue;
            }
            let p = self.hi[k] - self.lo[k];
            let half = 0.5 * p;
            // LAMMPS steps one period at a time, and so do we (the same bits) while that is a few steps; a move
            // of 1e20 box lengths in one step (`fix move linear` with an absurd velocity) would loop for ages, or
            // forever once x - p == x, as `lmp` does. Beyond `FAR` periods one multiple of the period is taken
            // off at once; a non-finite coordinate is left as it is (the run then loses the atom).
            const FAR: f64 = 64.0;
            if !x[k].is_finite() {
                continue;
            }
            let periods = ((x[k] - near[k]) / p).round();
            if periods.abs() > FAR {
                x[k] -= periods * p;
            }
            while x[k] - near[k] > half {
                x[k] -= p;
            }
            while near[k] - x[k] > half {
                x[k] += p;
            }
        }
    }

    /// The `m` floor and `s` padding (`min_lo`, `min_hi`, `small`), for restart files.
    pub fn shrink_state(&self) -> [Vec3; 3] {
        [self.min_lo, self.min_hi, self.small]
    }

    /// A box exactly as a restart file recorded it (no `set_initial_box`: the floor is the saved one).
    pub fn from_state(boundary: [[Side; 2]; 3], lo: Vec3, hi: Vec3, shrink: [Vec3; 3]) -> Domain {
        Domain { boundary, lo, hi, min_lo: shrink[0], min_hi: shrink[1], small: shrink[2], dimension: 3, deformed_by_fix: false }
    }
}
