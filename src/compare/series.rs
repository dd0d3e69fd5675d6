//! Deviation between two dump series, snapshot by snapshot: atoms matched by id, per-atom position
//! deviation (minimum image on periodic axes), its max and median overall and by type, the
//! barycentre difference and the largest velocity deviation. What `scripts/compare_dumps.py` did for
//! the differential tests; LAMMPS has no counterpart (users diff dumps by hand).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::formats::dump_text::{DumpError, DumpReader, Snapshot};

#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error(transparent)]
    Dump(#[from] DumpError),
    #[error("{0}")]
    Input(String),
}

/// Per-type statistics of one snapshot pair.
#[derive(Clone, Debug, Serialize)]
pub struct TypeStats {
    pub kind: i64,
    pub atoms: usize,
    pub max: f64,
    pub median: f64,
    /// Barycentre difference of this type along z (B - A).
    pub dz_barycentre: f64,
}

/// One matched snapshot pair.
#[derive(Clone, Debug, Serialize)]
pub struct SnapshotDeviation {
    pub step_a: i64,
    pub step_b: i64,
    pub atoms: usize,
    /// Ids in one snapshot and not in the other.
    pub unmatched: usize,
    pub max: f64,
    pub max_id: i64,
    pub median: f64,
    /// Mean displacement B - A (= barycentre difference of the matched atoms), per axis.
    pub barycentre: [f64; 3],
    pub max_velocity: Option<f64>,
    pub by_type: Vec<TypeStats>,
}

/// Reads a series: one file (any number of snapshots) or a pattern with one `*` (one file per step, as
/// `dump ... dump.*.txt` writes), sorted by step.
pub fn read_series(spec: &Path) -> Result<Vec<Snapshot>, CompareError> {
    let mut snaps = Vec::new();
    for f in expand(spec)? {
        read_snapshots(DumpReader::open(&f)?, &f, &mut snaps)?;
    }
    snaps.sort_by_key(|s| s.step);
    Ok(snaps)
}

/// The snapshots of one file of a series, added to `into`, each checked for repeated ids; `file` names it in
/// messages. Apart from `read_series` so that the fuzz target reads an in-memory dump the same way.
pub fn read_snapshots(reader: DumpReader, file: &Path, into: &mut Vec<Snapshot>) -> Result<(), CompareError> {
    for s in reader {
        match s {
            Ok(s) => {
                unique_ids(&s, file)?;
                into.push(s)
            }
            // A snapshot cut off at the end (a run that stopped while writing) is left out, as `analyze` does.
            Err(e) if e.is_truncation() => break,
            Err(e) => return Err(e.into()),
        }
    }
    Ok(())
}

/// Atoms are matched by id: a snapshot that holds an id twice would be compared with whichever row came last
/// (a file against itself then showed deviations).
fn unique_ids(s: &Snapshot, file: &Path) -> Result<(), CompareError> {
    let Some(ids) = s.column("id") else { return Ok(()) };
    let mut first: HashMap<i64, usize> = HashMap::with_capacity(ids.len());
    for (i, &id) in ids.iter().enumerate() {
        if let Some(k) = first.insert(id as i64, i) {
            return Err(CompareError::Input(format!(
                "{}:{}: step {}: atom id {} appears twice (atom rows {} and {}); atoms are matched by id",
                file.display(),
                s.row_line(i),
                s.step,
                id,
                k + 1,
                i + 1
            )));
        }
    }
    Ok(())
}

fn expand(spec: &Path) -> Result<Vec<PathBuf>, CompareError> {
    let name = spec.file_name().and_then(|n| n.to_str()).unwrap_or_default();
    let Some((pre, post)) = name.split_once('*') else { return Ok(vec![spec.to_path_buf()]) };
    let dir = spec.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| CompareError::Input(format!("{}: {}", dir.display(), e)))?
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.len() >= pre.len() + post.len() && n.starts_with(pre) && n.ends_with(post)))
        .collect();
    if out.is_empty() {
        return Err(CompareError::Input(format!("{}: no file matches", spec.display())));
    }
    out.sort();
    Ok(out)
}

/// Pairs snapshots of the same simulated time: step_a dt_a = step_b dt_b (same step when both dt are equal). A time
/// that a series holds more than once (two runs dumping the same step) pairs its k-th snapshot with the other's
/// k-th, so a series compared with itself pairs each snapshot with itself.
pub fn match_snapshots<'a>(a: &'a [Snapshot], b: &'a [Snapshot], dt: (f64, f64)) -> Vec<(&'a Snapshot, &'a Snapshot)> {
    let mut out = Vec::new();
    let mut taken = vec![false; b.len()];
    for sa in a {
        let t = sa.step as f64 * dt.0;
        if let Some(k) = (0..b.len()).find(|&k| {
            let u = b[k].step as f64 * dt.1;
            !taken[k] && (t - u).abs() <= 1e-9 * t.abs().max(u.abs()).max(dt.0.min(dt.1))
        }) {
            taken[k] = true;
            out.push((sa, &b[k]));
        }
    }
    out
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(|p, q| p.total_cmp(q));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Deviation of `b` from `a`; `periodic[k]` applies the minimum image along axis k with `a`'s box.
pub fn deviation(a: &Snapshot, b: &Snapshot, periodic: [bool; 3]) -> Result<SnapshotDeviation, CompareError> {
    let ida = a.require("id").map_err(CompareError::Input)?;
    let idb = b.require("id").map_err(CompareError::Input)?;
    let pa = a.positions().map_err(CompareError::Input)?;
    let pb = b.positions().map_err(CompareError::Input)?;
    let types = a.column("type");
    let vel = |s: &Snapshot| -> Option<Vec<[f64; 3]>> {
        let (x, y, z) = (s.column("vx")?, s.column("vy")?, s.column("vz")?);
        Some((0..s.natoms()).map(|i| [x[i], y[i], z[i]]).collect())
    };
    let (va, vb) = (vel(a), vel(b));
    let rows_b: HashMap<i64, usize> = idb.iter().enumerate().map(|(k, &id)| (id as i64, k)).collect();
    let len = a.box_length();
    let mut dev = Vec::with_capacity(ida.len());
    let mut by_type: HashMap<i64, (Vec<f64>, f64)> = HashMap::new();
    let mut sum = [0.0; 3];
    let mut max = (0.0f64, -1i64);
    let mut maxv: Option<f64> = va.as_ref().and(vb.as_ref()).map(|_| 0.0);
    for (i, &id) in ida.iter().enumerate() {
        let Some(&j) = rows_b.get(&(id as i64)) else { continue };
        let mut d = [0.0; 3];
        for k in 0..3 {
            d[k] = pb[j][k] - pa[i][k];
            if periodic[k] && len[k] > 0.0 {
                d[k] -= len[k] * (d[k] / len[k]).round();
            }
            sum[k] += d[k];
        }
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        // A non-finite deviation (a NaN position) is the maximum and stays it: `!(r <= max)` takes a NaN in,
        // and nothing after replaces it.
        if !max.0.is_nan() && !(r <= max.0) {
            max = (r, id as i64);
        }
        dev.push(r);
        if let (Some(va), Some(vb), Some(m)) = (&va, &vb, maxv.as_mut()) {
            let dv = ((vb[j][0] - va[i][0]).powi(2) + (vb[j][1] - va[i][1]).powi(2) + (vb[j][2] - va[i][2]).powi(2)).sqrt();
            if !m.is_nan() && !(dv <= *m) {
                *m = dv;
            }
        }
        let t = types.map(|c| c[i] as i64).unwrap_or(1);
        let e = by_type.entry(t).or_default();
        e.0.push(r);
        e.1 += d[2];
    }
    let n = dev.len();
    let unmatched = (ida.len() - n) + (idb.len() - n);
    let mut types: Vec<TypeStats> = by_type
        .into_iter()
        .map(|(kind, (mut v, dz))| {
            let atoms = v.len();
            // f64::max would drop a NaN; it is the deviation that matters most.
            let max = v.iter().cloned().fold(0.0f64, |m, r| if !m.is_nan() && !(r <= m) { r } else { m });
            TypeStats { kind, atoms, max, median: median(&mut v), dz_barycentre: dz / atoms as f64 }
        })
        .collect();
    types.sort_by_key(|t| t.kind);
    let inv = if n > 0 { 1.0 / n as f64 } else { 0.0 };
    Ok(SnapshotDeviation {
        step_a: a.step,
        step_b: b.step,
        atoms: n,
        unmatched,
        max: max.0,
        max_id: max.1,
        median: median(&mut dev),
        barycentre: [sum[0] * inv, sum[1] * inv, sum[2] * inv],
        max_velocity: maxv,
        by_type: types,
    })
}

/// The periodic axes: given by the user (`x,y`), else the dump's own `pp` flags.
pub fn periodic_axes(spec: Option<&str>, first: &Snapshot) -> Result<[bool; 3], CompareError> {
    match spec {
        None => Ok([first.periodic(0), first.periodic(1), first.periodic(2)]),
        Some(s) => {
            let mut p = [false; 3];
            for a in s.split(',').filter(|a| !a.is_empty()) {
                match a {
                    "x" => p[0] = true,
                    "y" => p[1] = true,
                    "z" => p[2] = true,
                    "none" => {}
                    other => return Err(CompareError::Input(format!("--periodic: `{}` is not x, y, z or none", other))),
                }
            }
            Ok(p)
        }
    }
}

/// The text table of `sablier compare`.
pub fn table(rows: &[SnapshotDeviation]) -> String {
    let g = |x: f64| crate::formats::cfmt::g(x, 3);
    let mut s = String::from("# step_a step_b atoms max (id) median barycentre_dx dy dz max_dv | per type: max median dz_g\n");
    for r in rows {
        s += &format!(
            "{} {} {} {} ({}) {} {} {} {} {}",
            r.step_a,
            r.step_b,
            r.atoms,
            g(r.max),
            r.max_id,
            g(r.median),
            g(r.barycentre[0]),
            g(r.barycentre[1]),
            g(r.barycentre[2]),
            r.max_velocity.map(g).unwrap_or_else(|| "-".into())
        );
        for t in &r.by_type {
            s += &format!(" | type {}: {} {} {}", t.kind, g(t.max), g(t.median), g(t.dz_barycentre));
        }
        if r.unmatched > 0 {
            s += &format!(" | {} unmatched ids", r.unmatched);
        }
        s += "\n";
    }
    s
}
