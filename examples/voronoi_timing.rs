//! Times the Voronoi/radical cells of an 11,000-grain packing (the thesis' system size):
//! `RAYON_NUM_THREADS=1 cargo run --release --example voronoi_timing`.
//! Two packings in a 20d x 20d box periodic in x and y, walled in z: uniformly random centres (the hardest
//! case, ~15.5 faces per cell), and a jittered FCC stack with radii 0.4d..0.6d (close to a dense packing).

use sablier::analysis::voronoi::{compute_cells, Container};
use std::time::Instant;

fn main() {
    let mut s = 42u64;
    let mut rnd = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let n = 11_000;
    let l = [20.0, 20.0, 20.0 * 11_000.0 / (0.64 * 400.0 * 6.0 / std::f64::consts::PI) / 20.0];
    let random: Vec<[f64; 3]> = (0..n).map(|_| [rnd() * l[0], rnd() * l[1], rnd() * l[2]]).collect();
    let radii: Vec<f64> = (0..n).map(|_| 0.4 + 0.2 * rnd()).collect();
    // Jittered FCC: a = 1.45 gives 4/a³ ≈ 1.31 grains per d³ (Φ ≈ 0.69 for d = 1).
    let a = 20.0 / 14.0;
    let mut fcc = Vec::new();
    'fill: for k in 0.. {
        for j in 0..14 {
            for i in 0..14 {
                for b in [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]] {
                    if fcc.len() == n {
                        break 'fill;
                    }
                    let p = [(i as f64 + b[0]) * a, (j as f64 + b[1]) * a, (k as f64 + b[2]) * a + 0.5];
                    fcc.push([p[0] + 0.15 * (rnd() - 0.5), p[1] + 0.15 * (rnd() - 0.5), p[2] + 0.15 * (rnd() - 0.5)]);
                }
            }
        }
    }
    let zmax = fcc.iter().map(|p| p[2]).fold(0.0, f64::max) + 0.5;
    for (name, pts, lz) in [("random centres", &random, l[2]), ("jittered FCC", &fcc, zmax)] {
        let c = Container::new([0.0; 3], [l[0], l[1], lz], [true, true, false]);
        for (kind, r) in [("plain", None), ("radical", Some(radii.as_slice()))] {
            let mut best = f64::INFINITY;
            let mut cells = Vec::new();
            for _ in 0..5 {
                let t = Instant::now();
                cells = compute_cells(pts, r, &c).expect("cells");
                best = best.min(t.elapsed().as_secs_f64());
            }
            let sum: f64 = cells.iter().map(|c| c.volume).sum();
            let faces = cells.iter().map(|c| c.faces as f64).sum::<f64>() / n as f64;
            println!(
                "{name:15} {kind:8} {n} cells: best of 5 {:.3} s, mean faces {faces:.2}, sum/volume - 1 = {:.1e}",
                best,
                sum / c.volume() - 1.0
            );
        }
    }
}
