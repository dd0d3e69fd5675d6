//! Our Voronoi and radical cells against LAMMPS's `compute voronoi/atom` (voro++), run by the real `lmp`.
//!
//! What is compared: per-atom cell volume (relative 1e-9) and face count (exact), for random polydisperse
//! packings of 300 atoms, plain and with `radius v_r` (radical), in
//! * a walled box `f f f`: both clip the cells by the box faces;
//! * periodic boxes `p p p` and `p p f` (the thesis' geometry): LAMMPS's voro++ container is not periodic (it is
//!   padded by cutghost + 0.01; docs/lammps-semantics.md, "Voronoi cells"), but with `comm_modify cutoff 0.6` every
//!   cell is bounded by real ghost
//!   images, so its cells are the truly periodic ones, which we check by their sum equalling the box volume.
//!
//! The 1e-9 tolerance: both sides compute each volume in double precision from the same %.17g inputs, with
//! different vertex constructions; the rounding of a cell of ~15 faces is ~1e-15 relative, so 1e-9 leaves six
//! orders of magnitude yet catches any wrong plane (a wrong neighbour changes a volume by > 1e-4 here).
//! When `lmp` is not on PATH the test prints a note and returns.

use sablier::analysis::voronoi::{compute_cells, Container};
use sablier::formats::dump_text::DumpReader;

mod common;

fn lmp_on_path() -> bool {
    common::lmp_available()
}

fn packing(n: usize, l: [f64; 3], seed: u64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut s = seed;
    let mut rnd = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut pos = vec![];
    let mut rad = vec![];
    for _ in 0..n {
        pos.push([rnd() * l[0], rnd() * l[1], rnd() * l[2]]);
        rad.push(0.02 + 0.03 * rnd());
    }
    (pos, rad)
}

struct LmpCells {
    pos: Vec<[f64; 3]>,
    rad: Vec<f64>,
    plain: Vec<(f64, u32)>,
    radical: Vec<(f64, u32)>,
}

fn run_lmp(boundary: &str, l: [f64; 3], pos: &[[f64; 3]], rad: &[f64]) -> LmpCells {
    let dir = tempfile::tempdir().unwrap();
    let mut data = format!(
        "voronoi test\n\n{} atoms\n1 atom types\n\n0 {:.17e} xlo xhi\n0 {:.17e} ylo yhi\n0 {:.17e} zlo zhi\n\nAtoms # sphere\n\n",
        pos.len(), l[0], l[1], l[2]
    );
    for (i, (p, r)) in pos.iter().zip(rad).enumerate() {
        data += &format!("{} 1 {:.17e} 1000 {:.17e} {:.17e} {:.17e}\n", i + 1, 2.0 * r, p[0], p[1], p[2]);
    }
    std::fs::write(dir.path().join("data.vor"), data).unwrap();
    let deck = format!(
        "units si\natom_style sphere\natom_modify map array\nboundary {boundary}\ncomm_modify cutoff 0.6\n\
         read_data data.vor\ncompute prad all property/atom radius\nvariable r atom c_prad\n\
         compute v1 all voronoi/atom\ncompute v2 all voronoi/atom radius v_r\n\
         dump d all custom 1 dump.vor id x y z radius c_v1[1] c_v1[2] c_v2[1] c_v2[2]\n\
         dump_modify d format float %.17g sort id\nrun 0\n"
    );
    std::fs::write(dir.path().join("in.vor"), deck).unwrap();
    let out = common::lmp().args(["-in", "in.vor", "-log", "none"]).current_dir(dir.path()).output().unwrap();
    assert!(out.status.success(), "lmp failed: {}", String::from_utf8_lossy(&out.stdout));
    let snap = DumpReader::open(dir.path().join("dump.vor")).unwrap().next().unwrap().unwrap();
    let col = |n: &str| snap.column(n).unwrap().to_vec();
    let (x, y, z, r) = (col("x"), col("y"), col("z"), col("radius"));
    let (v1, f1, v2, f2) = (col("c_v1[1]"), col("c_v1[2]"), col("c_v2[1]"), col("c_v2[2]"));
    assert_eq!(col("id"), (1..=pos.len()).map(|i| i as f64).collect::<Vec<_>>());
    LmpCells {
        pos: (0..x.len()).map(|i| [x[i], y[i], z[i]]).collect(),
        rad: r,
        plain: v1.iter().zip(&f1).map(|(v, f)| (*v, *f as u32)).collect(),
        radical: v2.iter().zip(&f2).map(|(v, f)| (*v, *f as u32)).collect(),
    }
}

/// A dense, nearly crystalline packing: FCC with a = 0.2 in the 1 x 1.2 x 0.8 box, centres jittered by up to
/// `jitter`, radii 0.06..0.075 (touching spheres of an FCC lattice with a = 0.2 have r = 0.0707). Near-degenerate
/// vertices (four cells meeting almost at a point) are where face counts are fragile.
fn jittered_fcc(jitter: f64, seed: u64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let mut s = seed;
    let mut rnd = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let a = 0.2;
    let mut pos = vec![];
    let mut rad = vec![];
    for k in 0..4 {
        for j in 0..6 {
            for i in 0..5 {
                for b in [[0.25, 0.25, 0.25], [0.75, 0.75, 0.25], [0.75, 0.25, 0.75], [0.25, 0.75, 0.75]] {
                    let p = [(i as f64 + b[0]) * a, (j as f64 + b[1]) * a, (k as f64 + b[2]) * a];
                    pos.push([p[0] + jitter * (rnd() - 0.5), p[1] + jitter * (rnd() - 0.5), p[2] + jitter * (rnd() - 0.5)]);
                    rad.push(0.06 + 0.015 * rnd());
                }
            }
        }
    }
    (pos, rad)
}

fn compare(boundary: &str, periodic: [bool; 3], seed: u64) {
    let l = [1.0, 1.3, 0.7];
    let (pos, rad) = packing(300, l, seed);
    compare_packing(boundary, periodic, l, pos, rad);
}

fn compare_packing(boundary: &str, periodic: [bool; 3], l: [f64; 3], pos: Vec<[f64; 3]>, rad: Vec<f64>) {
    if !lmp_on_path() {
        println!("note: `lmp` is not on PATH; skipping the comparison with LAMMPS compute voronoi/atom ({boundary})");
        return;
    }
    let lmp = run_lmp(boundary, l, &pos, &rad);
    let c = Container::new([0.0; 3], l, periodic);
    for (name, radii, theirs) in [("plain", None, &lmp.plain), ("radical", Some(lmp.rad.as_slice()), &lmp.radical)] {
        // Same inputs as LAMMPS used: the positions and radii it dumped at %.17g.
        let ours = compute_cells(&lmp.pos, radii, &c).unwrap();
        assert_eq!((ours.len(), theirs.len()), (pos.len(), pos.len()), "{boundary} {name}: one cell per atom on both sides");
        let sum_lmp: f64 = theirs.iter().map(|t| t.0).sum();
        assert!((sum_lmp - c.volume()).abs() < 1e-9 * c.volume(), "{boundary} {name}: lmp cells not periodic ({sum_lmp})");
        let mut worst: f64 = 0.0;
        for (i, (o, t)) in ours.iter().zip(theirs.iter()).enumerate() {
            let rel = (o.volume - t.0).abs() / t.0;
            worst = worst.max(rel);
            assert!(rel < 1e-9, "{boundary} {name} atom {}: volume {} vs lmp {}", i + 1, o.volume, t.0);
            assert_eq!(o.faces, t.1, "{boundary} {name} atom {}: faces", i + 1);
        }
        println!("{boundary} {name}: {} cells, worst relative volume difference {worst:.2e}", ours.len());
    }
    assert_eq!(lmp.rad.len(), rad.len(), "{boundary}: lmp dumped every atom's radius");
}

#[test]
fn walled_box_matches_lmp() {
    compare("f f f", [false; 3], 11);
}

#[test]
fn periodic_box_matches_lmp() {
    compare("p p p", [true; 3], 12);
}

#[test]
fn thesis_geometry_periodic_xy_matches_lmp() {
    compare("p p f", [true, true, false], 13);
}

#[test]
fn dense_nearly_crystalline_packing_matches_lmp() {
    let (pos, rad) = jittered_fcc(0.02, 14);
    compare_packing("p p f", [true, true, false], [1.0, 1.2, 0.8], pos, rad);
}

/// A perfect FCC lattice: every cell has vertices where four or more planes meet exactly (the degenerate case
/// for the clipping); volumes and face counts must still agree. Between perfect and 0.02 jitter, at jitters near
/// 1e-7 a, the face counts of the two codes can differ by a face of vanishing area (each code merges
/// near-coincident vertices at its own tolerance), so that range is not asserted.
#[test]
fn perfect_fcc_lattice_matches_lmp() {
    let (pos, rad) = jittered_fcc(0.0, 15);
    compare_packing("p p f", [true, true, false], [1.0, 1.2, 0.8], pos, rad);
}
