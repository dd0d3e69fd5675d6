//! The Pareto figure of `scripts/error_vs_runtime`: the worst error over the observables (z_g, <Phi>,
//! Phi(z)), each divided by LAMMPS's own noise floor, against wall time; one curve per scene and program
//! (sablier, 1 thread; lmp's are in the table and track them), one point per timestep, and the noise floor itself at 1. Reads the CSV the script writes;
//! draws with `sablier::plotting`.
//!
//! usage: cargo run --release --example pareto_plot -- TABLE.csv OUT.png

use std::collections::BTreeMap;
use std::path::Path;

use sablier::plotting::{draw_lines, LegendAt, LineFigure, Series};

/// Where a run with no error against the reference is drawn.
const FLOOR_DRAWN: f64 = 0.1;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (csv, out) = match args.as_slice() {
        [_, c, o, ..] => (c, o),
        _ => return Err("usage: pareto_plot TABLE.csv OUT.png".into()),
    };
    let observables = ["zg", "phi", "profile"];
    let text = std::fs::read_to_string(csv)?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty table")?.split(',').collect();
    let idx = |name: &str| header.iter().position(|h| *h == name).ok_or_else(|| format!("no column {name}"));
    let (scene, program, threads, wall) = (idx("scene")?, idx("program")?, idx("threads")?, idx("wall_s")?);
    let mut cols = Vec::new();
    for o in observables {
        cols.push((idx(&format!("err_{o}"))?, idx(&format!("floor_{o}"))?));
    }
    let (mut wmin, mut wmax) = (f64::INFINITY, 0.0f64);
    let mut curves: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        if f.len() < header.len() {
            continue;
        }
        let w: f64 = f[wall].parse()?;
        let mut worst = 0.0f64;
        for &(e, fl) in &cols {
            let (e, fl): (f64, f64) = (f[e].parse()?, f[fl].parse()?);
            if fl > 0.0 {
                worst = worst.max(e / fl);
            }
        }
        // The reference run itself has no error to plot; two threads give the same numbers (same bits), and lmp's
        // points track sablier's (the table has them): one curve per scene keeps the colours apart.
        if worst <= 0.0 || f[threads] != "1" || f[program] != "sablier" {
            continue;
        }
        // Runs identical to the reference (sablier = lmp bit for bit at dt 1e-4) would sit at 1e-20: drawn at the
        // bottom of the axis instead.
        let worst = worst.max(FLOOR_DRAWN);
        wmin = wmin.min(w);
        wmax = wmax.max(w);
        curves.entry(format!("{} sablier", f[scene])).or_default().push((w, worst));
    }
    let mut series: Vec<Series> = curves
        .into_iter()
        .map(|(label, mut p)| {
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series { label, x: p.iter().map(|q| q.0).collect(), y: p.iter().map(|q| q.1).collect() }
        })
        .collect();
    series.push(Series { label: "noise floor (lmp vs lmp, other skins)".into(), x: vec![wmin, wmax], y: vec![1.0, 1.0] });
    series.push(Series { label: "2 x noise floor (recommendation limit)".into(), x: vec![wmin, wmax], y: vec![2.0, 2.0] });
    let fig = LineFigure {
        title: format!("error against wall time (dt = 5e-4 .. 1e-4, one tap cycle; {FLOOR_DRAWN} = identical)"),
        x_label: "wall time (s)".into(),
        y_label: "worst of z_g, <Phi>, Phi(z) error / noise floor".into(),
        log_x: true,
        log_y: true,
        markers: true,
        series,
        // Small scenes on the left (walls of seconds), full size on the right at 50-80x the floor.
        legend: LegendAt::LowerRight,
        whole_x: false,
    };
    draw_lines(&fig, Path::new(out)).map_err(|e| format!("{}: {}", e.path.display(), e.message))?;
    Ok(())
}
