//! The Pareto figure of `scripts/error_vs_runtime`: the worst error over the observables (z_g, <Phi>,
//! Phi(z)), each divided by LAMMPS's own noise floor, against wall time; one curve per scene and program
//! (1 thread), one point per timestep, and the noise floor itself at 1. Reads the CSV the script writes;
//! draws with `sablier::plotting`.
//!
//! usage: cargo run --release --example pareto_plot -- TABLE.csv OUT.png

use std::collections::BTreeMap;
use std::path::Path;

use sablier::plotting::{draw_lines, LineFigure, Series};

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
        // The reference run itself has no error to plot; two threads give the same numbers (serial force loop).
        if worst <= 0.0 || f[threads] != "1" {
            continue;
        }
        wmin = wmin.min(w);
        wmax = wmax.max(w);
        curves.entry(format!("{} {}", f[scene], f[program])).or_default().push((w, worst));
    }
    let mut series: Vec<Series> = curves
        .into_iter()
        .map(|(label, mut p)| {
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            Series { label, x: p.iter().map(|q| q.0).collect(), y: p.iter().map(|q| q.1).collect() }
        })
        .collect();
    series.push(Series { label: "noise floor (lmp vs lmp, other skins)".into(), x: vec![wmin, wmax], y: vec![1.0, 1.0] });
    let fig = LineFigure {
        title: "error against wall time (dt = 5e-4 .. 1e-4, one tap cycle)".into(),
        x_label: "wall time (s)".into(),
        y_label: "worst of z_g, <Phi>, Phi(z) error / noise floor".into(),
        log_x: true,
        log_y: true,
        markers: true,
        series,
    };
    draw_lines(&fig, Path::new(out)).map_err(|e| format!("{}: {}", e.path.display(), e.message))?;
    Ok(())
}
