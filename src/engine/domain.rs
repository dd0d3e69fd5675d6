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

/// `Domain::x2lamda` of a tilted box, with its inverse edge matrix `hi` (Voigt order) and origin `lo`, summed as
/// LAMMPS writes it.
pub fn x2lamda(hi: &[f64; 6], lo: &Vec3, x: &Vec3) -> Vec3 {
    let d = x - lo;
    Vec3::new(hi[0] * d[0] + hi[5] * d[1] + hi[4] * d[2], hi[1] * d[1] + hi[3] * d[2], hi[2] * d[2])
}

/// `Domain::lamda2x` of a tilted box, with its edge matrix `h` (Voigt order) and origin `lo`.
pub fn lamda2x(h: &[f64; 6], lo: &Vec3, l: &Vec3) -> Vec3 {
    Vec3::new(h[0] * l[0] + h[5] * l[1] + h[4] * l[2] + lo[0], h[1] * l[1] + h[3] * l[2] + lo[1], h[2] * l[2] + lo[2])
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
    /// A triclinic (parallelepiped) box (`Domain::triclinic`): its edge vectors are (xprd, 0, 0), (xy, yprd, 0)
    /// and (xz, yz, zprd). Chosen by `create_box`, `read_data` or `change_box`, so once per run, never per atom.
    pub triclinic: bool,
    pub xy: f64,
    pub xz: f64,
    pub yz: f64,
    /// `fix deform ... remap v`: the group whose atoms crossing a periodic face take the box's rate of change
    /// (`Domain::deform_vremap`, `deform_groupbit`), and that rate (`h_rate`, LAMMPS's Voigt order xx yy zz yz xz xy).
    pub vremap: Option<u32>,
    pub h_rate: [f64; 6],
}

impl Domain {
    /// The fields of an orthogonal box at rest, for the constructors.
    const ORTHO: Domain = Domain {
        boundary: [[Side::Periodic; 2]; 3],
        lo: Vec3::new(0.0, 0.0, 0.0),
        hi: Vec3::new(0.0, 0.0, 0.0),
        min_lo: Vec3::new(0.0, 0.0, 0.0),
        min_hi: Vec3::new(0.0, 0.0, 0.0),
        small: Vec3::new(0.0, 0.0, 0.0),
        dimension: 3,
        deformed_by_fix: false,
        triclinic: false,
        xy: 0.0,
        xz: 0.0,
        yz: 0.0,
        vremap: None,
        h_rate: [0.0; 6],
    };

    pub fn new(boundary: [[Side; 2]; 3], lo: Vec3, hi: Vec3) -> Domain {
        let mut d = Domain { boundary, lo, hi, min_lo: lo, min_hi: hi, small: Vec3::zeros(), dimension: 3, deformed_by_fix: false, ..Domain::ORTHO };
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

    /// `Domain::x2lamda`: the fraction of the box along each edge. Orthogonal: (x - lo) * (1 / prd).
    pub fn x2lamda(&self, x: &Vec3) -> Vec3 {
        if self.triclinic {
            return self.x2lamda_tilted(x);
        }
        let p = self.prd();
        let inv = Vec3::new(1.0 / p[0], 1.0 / p[1], 1.0 / p[2]);
        Vec3::new(inv[0] * (x[0] - self.lo[0]), inv[1] * (x[1] - self.lo[1]), inv[2] * (x[2] - self.lo[2]))
    }

    /// `Domain::lamda2x`: orthogonal, prd * lamda + lo.
    pub fn lamda2x(&self, l: &Vec3) -> Vec3 {
        if self.triclinic {
            return self.lamda2x_tilted(l);
        }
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
        if self.vremap.is_some() {
            return self.pbc_each(atoms, self.lo, self.hi, self.prd());
        }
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

    /// `Domain::pbc` and `reset_box` as the commands between runs call them (change_box, write_data,
    /// write_restart): a tilted box wraps in fractional coordinates and converts back, the round trip changing the
    /// atoms' last bits as in LAMMPS.
    pub fn wrap_between_runs(&mut self, atoms: &mut Atoms) {
        if self.triclinic {
            self.to_lamda(atoms);
            self.pbc_lamda(atoms);
            self.from_lamda(atoms);
        } else {
            self.pbc(atoms);
            self.reset_box(atoms);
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
        if self.triclinic {
            let b = image.map(|i| i as f64);
            return Vec3::new(x[0] + p[0] * b[0] + self.xy * b[1] + self.xz * b[2], x[1] + p[1] * b[1] + self.yz * b[2], x[2] + p[2] * b[2]);
        }
        Vec3::new(
            x[0] + image[0] as f64 * p[0],
            x[1] + image[1] as f64 * p[1],
            x[2] + image[2] as f64 * p[2],
        )
    }

    /// `Domain::remap`: wrap `x` into the box along periodic axes, counting the images crossed.
    pub fn remap(&self, x: &mut Vec3, image: &mut [i32; 3]) {
        if self.triclinic {
            // In fractional coordinates, period 1; the round trip through them is LAMMPS's even for an atom inside.
            let mut l = self.x2lamda_tilted(x);
            Domain::wrap_unit(&self.boundary, &mut l, image);
            *x = self.lamda2x_tilted(&l);
            return;
        }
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
        if self.triclinic {
            // LAMMPS's remap_near for a tilted box works in fractional coordinates, period 1.
            let mut l = self.x2lamda_tilted(x);
            let n = self.x2lamda_tilted(near);
            for k in 0..3 {
                if !self.periodic(k) || !l[k].is_finite() {
                    continue;
                }
                while l[k] - n[k] > 0.5 {
                    l[k] -= 1.0;
                }
                while n[k] - l[k] > 0.5 {
                    l[k] += 1.0;
                }
            }
            *x = self.lamda2x_tilted(&l);
            return;
        }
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

    /// The edge matrix `h` (`Domain::set_global_box`, Voigt order xx yy zz yz xz xy) and its inverse `h_inv`.
    pub fn h(&self) -> [f64; 6] {
        let p = self.prd();
        [p[0], p[1], p[2], self.yz, self.xz, self.xy]
    }

    pub fn h_inv(&self) -> [f64; 6] {
        let h = self.h();
        let mut inv = [1.0 / h[0], 1.0 / h[1], 1.0 / h[2], 0.0, 0.0, 0.0];
        if self.triclinic {
            inv[3] = -h[3] / (h[1] * h[2]);
            inv[4] = (h[3] * h[5] - h[1] * h[4]) / (h[0] * h[1] * h[2]);
            inv[5] = -h[5] / (h[0] * h[1]);
        }
        inv
    }

    /// `Domain::x2lamda` with the tilt terms, as LAMMPS writes the sums.
    pub fn x2lamda_tilted(&self, x: &Vec3) -> Vec3 {
        x2lamda(&self.h_inv(), &self.lo, x)
    }

    /// `Domain::lamda2x` with the tilt terms.
    pub fn lamda2x_tilted(&self, l: &Vec3) -> Vec3 {
        lamda2x(&self.h(), &self.lo, l)
    }

    /// The tilted box's bounding box (`boxlo_bound`, `boxhi_bound`), where LAMMPS lays its neighbor bins; the box
    /// itself when orthogonal.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        if !self.triclinic {
            return (self.lo, self.hi);
        }
        let (mut lo, mut hi) = (self.lo, self.hi);
        lo[0] = lo[0].min(lo[0] + self.xy);
        lo[0] = lo[0].min(lo[0] + self.xz);
        lo[1] = lo[1].min(lo[1] + self.yz);
        hi[0] = hi[0].max(hi[0] + self.xy);
        hi[0] = hi[0].max(hi[0] + self.xz);
        hi[1] = hi[1].max(hi[1] + self.yz);
        (lo, hi)
    }

    /// `Domain::bbox` of the fractional box [lo, hi]: the bounding box of its eight corners in box coordinates.
    pub fn bbox(&self, lo: &Vec3, hi: &Vec3) -> (Vec3, Vec3) {
        let mut bl = Vec3::repeat(1.0e20);
        let mut bh = Vec3::repeat(-1.0e20);
        for c in self.corners_of(lo, hi) {
            for k in 0..3 {
                bl[k] = bl[k].min(c[k]);
                bh[k] = bh[k].max(c[k]);
            }
        }
        (bl, bh)
    }

    /// The corners of the fractional box [lo, hi] in LAMMPS's order (`Domain::bbox`, `box_corners`): x fastest.
    fn corners_of(&self, lo: &Vec3, hi: &Vec3) -> [Vec3; 8] {
        std::array::from_fn(|c| {
            let pick = |k: usize| if c >> k & 1 == 1 { hi[k] } else { lo[k] };
            self.lamda2x(&Vec3::new(pick(0), pick(1), pick(2)))
        })
    }

    /// `Domain::box_corners`: the eight corners of the box (the rebuild check of a changing tilted box).
    pub fn corners(&self) -> [Vec3; 8] {
        self.corners_of(&Vec3::zeros(), &Vec3::repeat(1.0))
    }

    /// Fractional coordinates of every atom, in place (`Domain::x2lamda(nlocal)`), before pbc and exchange.
    pub fn to_lamda(&self, atoms: &mut Atoms) {
        let hi = self.h_inv();
        for x in atoms.x.iter_mut() {
            *x = x2lamda(&hi, &self.lo, x);
        }
    }

    /// Back from fractional coordinates (`Domain::lamda2x`).
    pub fn from_lamda(&self, atoms: &mut Atoms) {
        let h = self.h();
        for x in atoms.x.iter_mut() {
            *x = lamda2x(&h, &self.lo, x);
        }
    }

    /// `Domain::pbc` of a tilted box, on fractional coordinates (`to_lamda` first): period 1 along each edge. With
    /// `remap v` an atom crossing a face takes the box's rate of change along that edge (x, then the y face's
    /// xy and yy rates, then the z face's xz, yz and zz).
    pub fn pbc_lamda(&self, atoms: &mut Atoms) {
        self.pbc_each(atoms, Vec3::zeros(), Vec3::repeat(1.0), Vec3::repeat(1.0));
    }

    /// `Domain::pbc` atom by atom, as LAMMPS loops, with the velocity jumps of `remap v`.
    fn pbc_each(&self, atoms: &mut Atoms, lo: Vec3, hi: Vec3, period: Vec3) {
        let r = self.h_rate;
        // The rates a face along edge k adds (LAMMPS's order of the additions: x, y, z components).
        let jump = |v: &mut Vec3, k: usize, up: bool| {
            let add = |v: &mut f64, rate: f64| if up { *v += rate } else { *v -= rate };
            match k {
                0 => add(&mut v[0], r[0]),
                1 => {
                    add(&mut v[0], r[5]);
                    add(&mut v[1], r[1]);
                }
                _ => {
                    add(&mut v[0], r[4]);
                    add(&mut v[1], r[3]);
                    add(&mut v[2], r[2]);
                }
            }
        };
        for i in 0..atoms.len() {
            let vre = self.vremap.is_some_and(|b| atoms.mask[i] & b != 0);
            for k in 0..3 {
                if !self.periodic(k) {
                    continue;
                }
                if atoms.x[i][k] < lo[k] {
                    atoms.x[i][k] += period[k];
                    if vre {
                        jump(&mut atoms.v[i], k, true);
                    }
                    atoms.image[i][k] -= 1;
                }
                if atoms.x[i][k] >= hi[k] {
                    atoms.x[i][k] -= period[k];
                    atoms.x[i][k] = atoms.x[i][k].max(lo[k]);
                    if vre {
                        jump(&mut atoms.v[i], k, false);
                    }
                    atoms.image[i][k] += 1;
                }
            }
        }
    }

    /// `Domain::remap`'s wrap in fractional coordinates (period 1), counting images.
    fn wrap_unit(boundary: &[[Side; 2]; 3], l: &mut Vec3, image: &mut [i32; 3]) {
        for k in 0..3 {
            if boundary[k][0] != Side::Periodic || !l[k].is_finite() {
                continue;
            }
            while l[k] < 0.0 {
                l[k] += 1.0;
                image[k] -= 1;
            }
            while l[k] >= 1.0 {
                l[k] -= 1.0;
                image[k] += 1;
            }
            l[k] = l[k].max(0.0);
        }
    }

    /// An atom an exchange would drop, from fractional coordinates (`CommBrick::exchange` of a tilted box
    /// compares with `sublo_lamda`, `subhi_lamda`).
    pub fn outside_lamda(l: &Vec3) -> bool {
        (0..3).any(|k| l[k] < 0.0 || l[k] >= 1.0)
    }

    /// The thermo keywords `cella` .. `cellgamma` (`Thermo::compute_cella` ..): edge lengths and angles in degrees.
    pub fn cell(&self, word: &str) -> f64 {
        let h = self.h();
        let b = (h[1] * h[1] + h[5] * h[5]).sqrt();
        let c = (h[2] * h[2] + h[3] * h[3] + h[4] * h[4]).sqrt();
        let deg = |cos: f64| cos.acos() * 180.0 / std::f64::consts::PI;
        match (word, self.triclinic) {
            ("cella", _) => h[0],
            ("cellb", false) => h[1],
            ("cellc", false) => h[2],
            ("cellb", true) => b,
            ("cellc", true) => c,
            ("cellalpha", true) => deg((h[5] * h[4] + h[1] * h[3]) / ((h[1] * h[1] + h[5] * h[5]) * (h[2] * h[2] + h[3] * h[3] + h[4] * h[4])).sqrt()),
            ("cellbeta", true) => deg(h[4] / c),
            ("cellgamma", true) => deg(h[5] / b),
            _ => 90.0,
        }
    }

    /// The `m` floor and `s` padding (`min_lo`, `min_hi`, `small`), for restart files.
    pub fn shrink_state(&self) -> [Vec3; 3] {
        [self.min_lo, self.min_hi, self.small]
    }

    /// A box exactly as a restart file recorded it (no `set_initial_box`: the floor is the saved one).
    pub fn from_state(boundary: [[Side; 2]; 3], lo: Vec3, hi: Vec3, shrink: [Vec3; 3]) -> Domain {
        Domain { boundary, lo, hi, min_lo: shrink[0], min_hi: shrink[1], small: shrink[2], dimension: 3, deformed_by_fix: false, ..Domain::ORTHO }
    }
}
