//! Lattices for `create_atoms` and lattice units (`src/lattice.cpp`): unit cell vectors a1 a2 a3, basis
//! atoms, origin, orientation, scale (a length in every unit style but lj, a reduced density in lj) and
//! the lattice spacings that scale `units lattice` distances. Transforms use LAMMPS's operation order
//! so lattice sites have LAMMPS's bits.

use super::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LatticeStyle {
    None,
    Sc,
    Bcc,
    Fcc,
    Hcp,
    Diamond,
    /// The 2-D styles: square, centred square, hexagonal (a2 = sqrt(3) a1).
    Sq,
    Sq2,
    Hex,
    Custom,
}

impl LatticeStyle {
    pub fn from_name(s: &str) -> Option<LatticeStyle> {
        Some(match s {
            "none" => LatticeStyle::None,
            "sc" => LatticeStyle::Sc,
            "bcc" => LatticeStyle::Bcc,
            "fcc" => LatticeStyle::Fcc,
            "hcp" => LatticeStyle::Hcp,
            "diamond" => LatticeStyle::Diamond,
            "sq" => LatticeStyle::Sq,
            "sq2" => LatticeStyle::Sq2,
            "hex" => LatticeStyle::Hex,
            "custom" => LatticeStyle::Custom,
            _ => return None,
        })
    }

    /// The dimension a style belongs to (custom and none fit both): LAMMPS refuses a 3-D style in a 2-D
    /// simulation and the reverse, at `lattice` and again at `create_atoms`.
    pub fn dimension(self) -> Option<usize> {
        match self {
            LatticeStyle::Sc | LatticeStyle::Bcc | LatticeStyle::Fcc | LatticeStyle::Hcp | LatticeStyle::Diamond => Some(3),
            LatticeStyle::Sq | LatticeStyle::Sq2 | LatticeStyle::Hex => Some(2),
            LatticeStyle::None | LatticeStyle::Custom => None,
        }
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LatticeError {
    #[error("Lattice orient vectors are not orthogonal")]
    NotOrthogonal,
    #[error("Lattice orient vectors are not right-handed")]
    NotRightHanded,
    #[error("Lattice primitive vectors are collinear")]
    Collinear,
    #[error("Lattice spacings are invalid")]
    BadSpacing,
    #[error("Degenerate lattice primitive vectors")]
    Degenerate,
    #[error("No basis atoms in lattice")]
    NoBasis,
    #[error("Lattice settings are not compatible with 2d simulation")]
    Not2d,
}

/// Optional settings of the `lattice` command.
#[derive(Clone, Debug)]
pub struct LatticeSpec {
    pub style: LatticeStyle,
    pub scale: f64,
    pub origin: [f64; 3],
    pub orient: [[i32; 3]; 3],
    pub spacing: Option<[f64; 3]>,
    pub a: Option<[[f64; 3]; 3]>,
    pub basis: Vec<[f64; 3]>,
}

impl LatticeSpec {
    pub fn new(style: LatticeStyle, scale: f64) -> LatticeSpec {
        LatticeSpec { style, scale, origin: [0.0; 3], orient: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], spacing: None, a: None, basis: Vec::new() }
    }
}

#[derive(Clone, Debug)]
pub struct Lattice {
    pub style: LatticeStyle,
    pub scale: f64,
    pub basis: Vec<[f64; 3]>,
    pub origin: [f64; 3],
    /// Lattice spacings: the factors of `units lattice`.
    pub spacing: [f64; 3],
    primitive: [[f64; 3]; 3],
    priminv: [[f64; 3]; 3],
    rotaterow: [[f64; 3]; 3],
}

impl Default for Lattice {
    /// `lattice none 1.0`, what LAMMPS starts with: lattice units equal box units.
    fn default() -> Self {
        Lattice::none(1.0)
    }
}

fn cross(x: &[f64; 3], y: &[f64; 3]) -> [f64; 3] {
    [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]]
}

fn dot(x: &[f64; 3], y: &[f64; 3]) -> f64 {
    x[0] * y[0] + x[1] * y[1] + x[2] * y[2]
}

impl Lattice {
    pub fn none(spacing: f64) -> Lattice {
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Lattice { style: LatticeStyle::None, scale: 1.0, basis: Vec::new(), origin: [0.0; 3], spacing: [spacing; 3], primitive: id, priminv: id, rotaterow: id }
    }

    /// Builds the lattice as `Lattice::Lattice` does; `lj` selects the reduced-density meaning of scale (a
    /// number density per area in 2-D: the cell's `dimension`-th root).
    pub fn new(spec: &LatticeSpec, lj: bool, dimension: usize) -> Result<Lattice, LatticeError> {
        if spec.style == LatticeStyle::None {
            return Ok(Lattice::none(spec.scale));
        }
        let mut basis: Vec<[f64; 3]> = match spec.style {
            LatticeStyle::Sc => vec![[0.0, 0.0, 0.0]],
            LatticeStyle::Bcc => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]],
            LatticeStyle::Fcc => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]],
            LatticeStyle::Hcp => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 5.0 / 6.0, 0.5], [0.0, 1.0 / 3.0, 0.5]],
            LatticeStyle::Sq => vec![[0.0, 0.0, 0.0]],
            LatticeStyle::Sq2 | LatticeStyle::Hex => vec![[0.0, 0.0, 0.0], [0.5, 0.5, 0.0]],
            LatticeStyle::Diamond => vec![
                [0.0, 0.0, 0.0],
                [0.0, 0.5, 0.5],
                [0.5, 0.0, 0.5],
                [0.5, 0.5, 0.0],
                [0.25, 0.25, 0.25],
                [0.25, 0.75, 0.75],
                [0.75, 0.25, 0.75],
                [0.75, 0.75, 0.25],
            ],
            _ => Vec::new(),
        };
        basis.extend(spec.basis.iter().copied());
        if basis.is_empty() {
            return Err(LatticeError::NoBasis);
        }
        let mut a = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        if spec.style == LatticeStyle::Hcp {
            a[1][1] = 3.0f64.sqrt();
            a[2][2] = (8.0f64 / 3.0).sqrt();
        }
        if spec.style == LatticeStyle::Hex {
            a[1][1] = 3.0f64.sqrt();
        }
        if let Some(custom) = spec.a {
            a = custom;
        }
        let o = &spec.orient;
        let orth = |p: &[i32; 3], q: &[i32; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2] == 0;
        if !(orth(&o[0], &o[1]) && orth(&o[1], &o[2]) && orth(&o[0], &o[2])) {
            return Err(LatticeError::NotOrthogonal);
        }
        let xy = [o[0][1] * o[1][2] - o[0][2] * o[1][1], o[0][2] * o[1][0] - o[0][0] * o[1][2], o[0][0] * o[1][1] - o[0][1] * o[1][0]];
        if xy[0] * o[2][0] + xy[1] * o[2][1] + xy[2] * o[2][2] <= 0 {
            return Err(LatticeError::NotRightHanded);
        }
        for (p, q) in [(0, 1), (1, 2), (0, 2)] {
            let c = cross(&a[p], &a[q]);
            if dot(&c, &c) == 0.0 {
                return Err(LatticeError::Collinear);
            }
        }
        if dimension == 2 {
            let o = &spec.orient;
            if spec.origin[2] != 0.0 || o[0][2] != 0 || o[1][2] != 0 || o[2][0] != 0 || o[2][1] != 0 || a[0][2] != 0.0 || a[1][2] != 0.0 || a[2][0] != 0.0 || a[2][1] != 0.0 {
                return Err(LatticeError::Not2d);
            }
        }
        if let Some(s) = spec.spacing {
            if s.iter().any(|&v| v <= 0.0) {
                return Err(LatticeError::BadSpacing);
            }
        }
        let mut scale = spec.scale;
        if lj {
            let volume = dot(&a[0], &cross(&a[1], &a[2]));
            scale = (basis.len() as f64 / volume / scale).powf(1.0 / dimension as f64);
        }
        // primitive: the vectors as columns.
        let mut p = [[0.0; 3]; 3];
        for r in 0..3 {
            for c in 0..3 {
                p[r][c] = a[c][r];
            }
        }
        let det = p[0][0] * p[1][1] * p[2][2] + p[0][1] * p[1][2] * p[2][0] + p[0][2] * p[1][0] * p[2][1]
            - p[0][0] * p[1][2] * p[2][1]
            - p[0][1] * p[1][0] * p[2][2]
            - p[0][2] * p[1][1] * p[2][0];
        if det == 0.0 {
            return Err(LatticeError::Degenerate);
        }
        let priminv = [
            [(p[1][1] * p[2][2] - p[1][2] * p[2][1]) / det, (p[0][2] * p[2][1] - p[0][1] * p[2][2]) / det, (p[0][1] * p[1][2] - p[0][2] * p[1][1]) / det],
            [(p[1][2] * p[2][0] - p[1][0] * p[2][2]) / det, (p[0][0] * p[2][2] - p[0][2] * p[2][0]) / det, (p[0][2] * p[1][0] - p[0][0] * p[1][2]) / det],
            [(p[1][0] * p[2][1] - p[1][1] * p[2][0]) / det, (p[0][1] * p[2][0] - p[0][0] * p[2][1]) / det, (p[0][0] * p[1][1] - p[0][1] * p[1][0]) / det],
        ];
        let mut rotaterow = [[0.0; 3]; 3];
        for r in 0..3 {
            let len = ((o[r][0] * o[r][0] + o[r][1] * o[r][1] + o[r][2] * o[r][2]) as f64).sqrt();
            for c in 0..3 {
                rotaterow[r][c] = o[r][c] as f64 / len;
            }
        }
        let mut l = Lattice { style: spec.style, scale, basis, origin: spec.origin, spacing: [0.0; 3], primitive: p, priminv, rotaterow };
        l.spacing = match spec.spacing {
            Some(s) => [s[0] * scale, s[1] * scale, s[2] * scale],
            None => {
                // The extent of one unit cell in box coordinates (the origin shift is still zero here, as in LAMMPS).
                let mut lo = [f64::MAX; 3];
                let mut hi = [f64::MIN; 3];
                for corner in 0..8 {
                    let c = [(corner & 1) as f64, ((corner >> 1) & 1) as f64, ((corner >> 2) & 1) as f64];
                    let b = l.lattice_to_box(c);
                    for k in 0..3 {
                        lo[k] = lo[k].min(b[k]);
                        hi[k] = hi[k].max(b[k]);
                    }
                }
                [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]]
            }
        };
        Ok(l)
    }

    /// `Lattice::lattice2box`: rotate(scale * P * x) + spacing * origin.
    pub fn lattice_to_box(&self, x: [f64; 3]) -> [f64; 3] {
        let p = &self.primitive;
        let mut y = [0.0; 3];
        for r in 0..3 {
            y[r] = (p[r][0] * x[0] + p[r][1] * x[1] + p[r][2] * x[2]) * self.scale;
        }
        let q = &self.rotaterow;
        let mut out = [0.0; 3];
        for r in 0..3 {
            out[r] = q[r][0] * y[0] + q[r][1] * y[1] + q[r][2] * y[2] + self.spacing[r] * self.origin[r];
        }
        out
    }

    /// `Lattice::box2lattice`, the inverse.
    pub fn box_to_lattice(&self, x: [f64; 3]) -> [f64; 3] {
        let d = [x[0] - self.spacing[0] * self.origin[0], x[1] - self.spacing[1] * self.origin[1], x[2] - self.spacing[2] * self.origin[2]];
        let q = &self.rotaterow;
        let mut y = [0.0; 3];
        for r in 0..3 {
            // rotatecol = transpose of rotaterow.
            y[r] = (q[0][r] * d[0] + q[1][r] * d[1] + q[2][r] * d[2]) / self.scale;
        }
        let pi = &self.priminv;
        let mut out = [0.0; 3];
        for r in 0..3 {
            out[r] = pi[r][0] * y[0] + pi[r][1] * y[1] + pi[r][2] * y[2];
        }
        out
    }

    /// Smallest distance between two sites of the infinite lattice (for overlap warnings).
    pub fn nearest_site_distance(&self) -> f64 {
        let mut best = f64::INFINITY;
        for b1 in &self.basis {
            for b2 in &self.basis {
                for i in -1..=1 {
                    for j in -1..=1 {
                        for k in -1..=1 {
                            let p = self.lattice_to_box([i as f64 + b2[0], j as f64 + b2[1], k as f64 + b2[2]]);
                            let q = self.lattice_to_box(*b1);
                            let d = Vec3::new(p[0] - q[0], p[1] - q[1], p[2] - q[2]).norm();
                            if d > 0.0 {
                                best = best.min(d);
                            }
                        }
                    }
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sc_spacing_is_scale_in_si_and_fcc_density_in_lj() {
        let l = Lattice::new(&LatticeSpec::new(LatticeStyle::Sc, 0.5), false, 3).unwrap();
        assert_eq!(l.spacing, [0.5; 3]);
        // fcc at reduced density 0.8442 (LAMMPS's melt example): a = (4/0.8442)^(1/3) = 1.6796
        let l = Lattice::new(&LatticeSpec::new(LatticeStyle::Fcc, 0.8442), true, 3).unwrap();
        assert!((l.spacing[0] - (4.0f64 / 0.8442).powf(1.0 / 3.0)).abs() < 1e-14);
        assert!((l.nearest_site_distance() - l.spacing[0] / 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn origin_and_roundtrip() {
        let mut s = LatticeSpec::new(LatticeStyle::Sc, 1.2);
        s.origin = [0.5, 0.5, 0.0];
        let l = Lattice::new(&s, false, 3).unwrap();
        assert_eq!(l.lattice_to_box([0.0, 0.0, 1.0]), [0.6, 0.6, 1.2]);
        let b = l.box_to_lattice([0.6, 0.6, 1.2]);
        assert!((b[2] - 1.0).abs() < 1e-15 && b[0].abs() < 1e-15);
    }

    #[test]
    fn bad_orient_is_refused() {
        let mut s = LatticeSpec::new(LatticeStyle::Sc, 1.0);
        s.orient = [[1, 1, 0], [1, 0, 0], [0, 0, 1]];
        assert_eq!(Lattice::new(&s, false, 3).unwrap_err(), LatticeError::NotOrthogonal);
    }
}
