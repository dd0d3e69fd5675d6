//! One line of `summary.csv` per snapshot: grains, barycentre z_g, bulk ⟨Φ⟩, base and free-surface heights, and the
//! Φ(z) (and, in a cylinder, Φ(r)) profiles behind them. The quantities of figures III-2 to III-11 of the thesis.
//!
//! Definitions (all lengths in box units; `d` is the mean diameter of the analysed grains):
//! * base: the lowest point of any analysed grain, min(z - r) (override with `base`);
//! * free surface: the mean, over a horizontal grid of square cells of side 2d, of the top of the highest grain
//!   in each cell, max(z + r) (cells without grains are ignored, so a cylinder's corners do not count);
//! * bulk window: from `above_base`·d above the base to `below_surface`·d below the free surface (3 and 3 by
//!   default); ⟨Φ⟩ is the exact solid volume in that slab over the slab volume (not an average of bins).
//!
//! A 2-d dump (LAMMPS's `dimension 2`: every atom at the same z, z periodic) is analysed in its plane: the
//! vertical axis is y, the grains are disks, Φ is an area fraction (the exact disk area between two heights over
//! the box's width times the height), and the free surface is taken over cells of side 2d along x. The columns
//! keep their names (zg, z_free ... are then heights along y).

use super::barycentre::{barycentre_z, masses};
use super::profile::{disk_strip_area, phi_r, phi_z_of, solid_between_of, sphere_slab_volume, Profile, SlabMeasure};
use super::AnalysisError;
use crate::formats::dump_text::Snapshot;
use std::f64::consts::PI;
use std::path::Path;

/// A vertical cylinder (the `region cylinder z cx cy R` of the decks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalCylinder {
    pub cx: f64,
    pub cy: f64,
    pub r: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeOptions {
    /// Atom types analysed (grains; the base and wall beads are usually type 2).
    pub types: Vec<i64>,
    /// Bin width, in units of the mean grain diameter d.
    pub bin: f64,
    pub above_base: f64,
    pub below_surface: f64,
    /// Fixed base height instead of min(z - r).
    pub base: Option<f64>,
    /// Horizontal cross-section; default the cylinder's πR², else the box's Lx·Ly.
    pub area: Option<f64>,
    pub cylinder: Option<VerticalCylinder>,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions { types: vec![1], bin: 0.05, above_base: 3.0, below_surface: 3.0, base: None, area: None, cylinder: None }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct SnapshotSummary {
    pub step: i64,
    pub grains: usize,
    pub d_mean: f64,
    pub zg: f64,
    pub phi_mean: f64,
    pub z_base: f64,
    pub z_free: f64,
    pub z_top: f64,
    pub window: (f64, f64),
    pub area: f64,
    pub profile: Profile,
    pub radial: Option<Profile>,
    /// A 2-d dump: heights along y, area fractions of disks.
    pub two_d: bool,
}

impl SnapshotSummary {
    pub const CSV_HEADER: &'static str = "step,grains,zg,phi_mean,z_free,z_base,z_top,window_lo,window_hi,d_mean";
    pub fn csv_row(&self) -> String {
        format!(
            "{},{},{:.10},{:.10},{:.10},{:.10},{:.10},{:.10},{:.10},{:.10}",
            self.step, self.grains, self.zg, self.phi_mean, self.z_free, self.z_base, self.z_top, self.window.0,
            self.window.1, self.d_mean
        )
    }
}

/// Analyses one snapshot. `file` is only used in messages.
pub fn analyze_snapshot(s: &Snapshot, opt: &AnalyzeOptions, file: &Path) -> Result<SnapshotSummary, AnalysisError> {
    let input = |message: String| AnalysisError::Input { file: file.to_path_buf(), message };
    super::checks::snapshot(s, file)?;
    let pos = s.positions().map_err(input)?;
    let radius = s.require("radius").or_else(|_| s.require("diameter")).map_err(input)?;
    let is_diameter = s.column("radius").is_none();
    let types = s.column("type");
    let mass_col = s.column("mass");
    // LAMMPS's 2-d boxes are periodic in z with every atom at one z (z = 0 under fix enforce2d).
    let two_d = s.natoms() > 0 && s.boundary[2][0] == 'p' && (0..s.natoms()).all(|i| pos[i][2] == pos[0][2]);
    let (up, across) = if two_d { (1, [0, 2]) } else { (2, [0, 1]) };
    if two_d && opt.cylinder.is_some() {
        return Err(input(format!("step {}: a 2-d dump (every atom at z = {}, z periodic) has no cylinder: drop --cylinder", s.step, pos[0][2])));
    }
    let mut z = Vec::new();
    let mut xy = Vec::new();
    let mut r = Vec::new();
    let mut m_col = Vec::new();
    for i in 0..s.natoms() {
        let t = types.map_or(1, |t| t[i] as i64);
        if opt.types.contains(&t) {
            z.push(pos[i][up]);
            xy.push([pos[i][across[0]], pos[i][across[1]]]);
            r.push(if is_diameter { 0.5 * radius[i] } else { radius[i] });
            if let Some(m) = mass_col {
                m_col.push(m[i]);
            }
        }
    }
    if z.is_empty() {
        return Err(input(format!("step {}: no atom of type {:?}", s.step, opt.types)));
    }
    let n = z.len();
    let d = 2.0 * r.iter().sum::<f64>() / n as f64;
    if !(d > 0.0) {
        return Err(input(format!("step {}: every grain analysed has radius 0, so the bins (--bin times the mean diameter) have no width", s.step)));
    }
    let m = masses(mass_col.map(|_| m_col.as_slice()), &r);
    let zg = barycentre_z(&z, &m);
    if !zg.is_finite() {
        // Finite radii and heights can still overflow the mass-weighted sums (a radius of 1e127 has an infinite cube).
        let rmax = r.iter().fold(0.0f64, |a, b| a.max(*b));
        let zmax = z.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        return Err(input(format!(
            "step {}: the barycentre overflows double precision (largest radius {}, largest |height| {}): the grains' sizes or positions are not physical",
            s.step,
            super::checks::g(rmax),
            super::checks::g(zmax)
        )));
    }
    let area = match (opt.area, opt.cylinder) {
        (Some(a), _) => a,
        (None, Some(c)) => PI * c.r * c.r,
        // 2-d: the "cross-section" is the box's width along x.
        (None, None) if two_d => s.box_length()[0],
        (None, None) => {
            let l = s.box_length();
            l[0] * l[1]
        }
    };
    let slab: SlabMeasure = if two_d { disk_strip_area } else { sphere_slab_volume };
    let z_base = opt.base.unwrap_or_else(|| z.iter().zip(&r).map(|(z, r)| z - r).fold(f64::INFINITY, f64::min));
    let z_top = z.iter().zip(&r).map(|(z, r)| z + r).fold(f64::NEG_INFINITY, f64::max);
    let z_free = free_surface(&xy, &z, &r, 2.0 * d);
    let window = (z_base + opt.above_base * d, z_free - opt.below_surface * d);
    let sph: Vec<(f64, f64)> = z.iter().copied().zip(r.iter().copied()).collect();
    let phi_mean = if window.1 > window.0 {
        solid_between_of(&sph, window.0, window.1, slab) / (area * (window.1 - window.0))
    } else {
        f64::NAN
    };
    let width = opt.bin * d;
    let why = format!("--bin {} times the mean diameter {d}", opt.bin);
    super::checks::bins(z_top - z_base, width, &format!("step {}: the Φ(z) profile from z = {} to {}", s.step, super::checks::g(z_base), super::checks::g(z_top)), &why, file)?;
    let profile = phi_z_of(&sph, area, z_base, z_top, width, slab);
    let radial = match opt.cylinder.filter(|_| window.1 > window.0) {
        Some(c) => {
            super::checks::bins(c.r, width, &format!("step {}: the Φ(r) profile out to r = {}", s.step, c.r), &why, file)?;
            let sp: Vec<(f64, f64, f64)> = (0..n).map(|i| ((xy[i][0] - c.cx).hypot(xy[i][1] - c.cy), z[i], r[i])).collect();
            Some(phi_r(&sp, c.r, window.0, window.1, width))
        }
        None => None,
    };
    Ok(SnapshotSummary { step: s.step, grains: n, d_mean: d, zg, phi_mean, z_base, z_free, z_top, window, area, profile, radial, two_d })
}

/// Mean over occupied cells (side `cell`) of the top of the highest grain in each cell.
pub fn free_surface(xy: &[[f64; 2]], z: &[f64], r: &[f64], cell: f64) -> f64 {
    use std::collections::HashMap;
    let mut top: HashMap<(i64, i64), f64> = HashMap::new();
    for i in 0..z.len() {
        let key = ((xy[i][0] / cell).floor() as i64, (xy[i][1] / cell).floor() as i64);
        let t = z[i] + r[i];
        top.entry(key).and_modify(|v| *v = v.max(t)).or_insert(t);
    }
    top.values().sum::<f64>() / top.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lattice snapshot: `sites` (fractions of the unit cell) repeated n×n×nz with lattice constant a, radius r,
    /// in a periodic box whose lateral size is a whole number of cells.
    fn lattice(sites: &[[f64; 3]], a: f64, r: f64, n: usize, nz: usize) -> Snapshot {
        let mut cols = vec![vec![]; 6];
        let mut id = 1.0;
        for i in 0..n {
            for j in 0..n {
                for k in 0..nz {
                    for s in sites {
                        let p = [(i as f64 + s[0]) * a, (j as f64 + s[1]) * a, (k as f64 + s[2]) * a + r];
                        for (c, v) in [id, 1.0, p[0], p[1], p[2], r].into_iter().enumerate() {
                            cols[c].push(v);
                        }
                        id += 1.0;
                    }
                }
            }
        }
        let l = n as f64 * a;
        Snapshot {
            step: 0,
            boundary: [['p', 'p'], ['p', 'p'], ['f', 'm']],
            lo: [0.0, 0.0, 0.0],
            hi: [l, l, nz as f64 * a + 2.0 * r],
            tilt: None,
            columns: ["id", "type", "x", "y", "z", "radius"].map(String::from).to_vec(),
            data: cols,
            line: 0,
        }
    }

    /// A 2-d dump (every z = 0, z periodic): touching disks on a square lattice, 8 columns by 20 rows, in a box
    /// 8 wide: the bulk area fraction over a whole number of rows is pi/4 (not the 3-d pi/6 of the spheres), the
    /// heights are along y and the profile integrates to the disks' total area over the width.
    #[test]
    fn two_d_dump_gives_area_fractions_along_y() {
        let r = 0.5;
        let mut s = lattice(&[[0.0; 3]], 2.0 * r, r, 8, 1);
        // Turn the n x n x 1 stack into 8 columns (x) by 20 rows (y) in a 2-d box: y = r + row, z = 0.
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for row in 0..20 {
            for col in 0..8 {
                x.push(col as f64 + r);
                y.push(r + row as f64);
            }
        }
        let n = x.len();
        s.data = vec![(1..=n).map(|i| i as f64).collect(), vec![1.0; n], x, y, vec![0.0; n], vec![r; n]];
        s.boundary = [['p', 'p'], ['f', 'm'], ['p', 'p']];
        s.lo = [0.0, 0.0, -0.5];
        s.hi = [8.0, 20.0, 0.5];
        let sum = analyze_snapshot(&s, &AnalyzeOptions::default(), Path::new("sq2d")).unwrap();
        assert!(sum.two_d);
        assert!((sum.z_free - 20.0).abs() < 1e-12 && sum.z_base.abs() < 1e-12, "{} {}", sum.z_free, sum.z_base);
        assert_eq!((sum.window, sum.area), ((3.0, 17.0), 8.0));
        assert!((sum.phi_mean - PI / 4.0).abs() < 1e-12, "{}", sum.phi_mean);
        assert!((sum.zg - 10.0).abs() < 1e-12);
        let integral: f64 = sum.profile.phi.iter().sum::<f64>() * sum.profile.width * sum.area;
        assert!((integral - n as f64 * PI * r * r).abs() < 1e-10 * integral, "{integral}");
        // The same positions in a 3-d box (z fixed, not periodic) are spheres again.
        s.boundary[2] = ['f', 'f'];
        assert!(!analyze_snapshot(&s, &AnalyzeOptions::default(), Path::new("sq3d")).unwrap().two_d);
    }

    #[test]
    fn fcc_and_simple_cubic_bulk_fractions() {
        // Touching spheres: FCC a = 2√2 r gives π/(3√2) = 0.74048; simple cubic a = 2r gives π/6 = 0.52360.
        // ⟨Φ⟩ over a window of a whole number of layer periods equals the lattice value exactly (up to
        // rounding, 1e-12); the margins are chosen so the window is such a whole number of periods.
        let r = 0.5;
        let fcc = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]];
        let a = 2.0 * 2f64.sqrt() * r;
        let s = lattice(&fcc, a, r, 4, 12); // 24 layers, a/2 apart, centres from z = r
        let z_top = 2.0 * r + 23.0 * a / 2.0;
        let below = (z_top - 3.0 - 14.0 * a / 2.0) / (2.0 * r); // window [3, 3 + 14 a/2]
        let opt = AnalyzeOptions { below_surface: below, ..Default::default() };
        let sum = analyze_snapshot(&s, &opt, Path::new("fcc")).unwrap();
        assert!((sum.z_free - z_top).abs() < 1e-12 && sum.z_base.abs() < 1e-12, "{} {}", sum.z_free, sum.z_base);
        assert!((sum.window.1 - sum.window.0 - 7.0 * a).abs() < 1e-12);
        let want = PI / (3.0 * 2f64.sqrt());
        assert!((sum.phi_mean - want).abs() < 1e-12, "{} vs {want}", sum.phi_mean);
        assert!((want - 0.7405).abs() < 1e-4);
        // z_g of a uniform stack of equal layers: the mean of the layer heights.
        let zc = r + 23.0 * a / 4.0;
        assert!((sum.zg - zc).abs() < 1e-12, "{} vs {zc}", sum.zg);
        assert_eq!(sum.grains, 4 * 4 * 4 * 12);

        let sc = lattice(&[[0.0; 3]], 2.0 * r, r, 5, 20);
        let s2 = analyze_snapshot(&sc, &AnalyzeOptions::default(), Path::new("sc")).unwrap();
        // Default window: 3d above the base (z = 0) to 3d below the flat top (z = 20): [3, 17], 14 periods.
        assert!((s2.z_free - 20.0).abs() < 1e-12 && s2.z_base.abs() < 1e-12);
        assert_eq!(s2.window, (3.0, 17.0));
        assert!((s2.phi_mean - PI / 6.0).abs() < 1e-12, "{}", s2.phi_mean);
        #[allow(clippy::approx_constant)] // the issue's 4-digit figure, checked on purpose
        let issue_figure = 0.5236;
        assert!((PI / 6.0 - issue_figure).abs() < 1e-4);
        assert!((s2.zg - 10.0).abs() < 1e-12);
        // The profile integrates to the total sphere volume over the area (exact volumes, rounding only).
        let integral: f64 = s2.profile.phi.iter().sum::<f64>() * s2.profile.width * s2.area;
        let total = s2.grains as f64 * 4.0 / 3.0 * PI * r * r * r;
        assert!((integral - total).abs() < 1e-10 * total, "{integral} vs {total}");
        // A bin in the middle of the stack holds slices of one layer, one sphere per (2r)² of area: its Φ is
        // the cap-difference volume of one sphere over (2r)² w.
        let k = s2.profile.phi.len() / 2;
        let (zlo, zhi) = (s2.profile.lo + k as f64 * s2.profile.width, s2.profile.lo + (k + 1) as f64 * s2.profile.width);
        let zc = (zlo / (2.0 * r)).floor() * 2.0 * r + r; // centre of the layer containing the bin
        let exact = PI * (r * r * (zhi - zlo) - ((zhi - zc).powi(3) - (zlo - zc).powi(3)) / 3.0) / ((2.0 * r).powi(2) * (zhi - zlo));
        assert!((s2.profile.phi[k] - exact).abs() < 1e-12, "{} vs {exact}", s2.profile.phi[k]);
    }
}
