//! Dumps written by sablier are read by the tools users already have: ASE (`ase.io.read(...,
//! format='lammps-dump-text')`) and OVITO's Python module (`ovito.io.import_file`), plain and gzipped.
//!
//! Scene: the 394-atom periodic box `reference/configs/box_mono.data`, its atom lines shuffled (so the rows of an
//! unsorted dump are not in id order: ASE sorts them by id, OVITO keeps the file order with the ids) and the box
//! shifted to x, y in [-3, 3] (so the box origin is not 0), `boundary p p m`, 300 steps of free fall, dumped every
//! 100 steps into one file: `%.17g` (`exact.dump`, and gzipped by the test) and LAMMPS's default `%g` format
//! (`plain.dump`, with velocities too).
//!
//! What is compared, against the file as sablier wrote it (read back with sablier's own dump reader, which its
//! unit tests check against LAMMPS's format): number of frames and timesteps, ids, types, positions, radius,
//! box origin and lengths, periodicity per axis. Tolerance: none, except OVITO's positions. ASE parses the decimal
//! text to the nearest double (numpy) and does no arithmetic on it (its unit factor for `metal` is 1.0; its cell
//! is hi - lo, computed here the same way), so any difference is a real disagreement about the file. OVITO's own
//! text-to-double conversion is not correctly rounded: on `%.17g` text it lands up to 1 ulp from the nearest
//! double (OVITO 3.17, measured here); positions are held to 2 ulp (4.4e-16 relative), far below the 1e-6 of a
//! `%g` digit or any real misreading.
//!
//! Python: `SABLIER_PYTHON` or `python3`, with `pip install ase ovito` (.ci/run does it). Without the modules the
//! test prints a note and returns, unless `SABLIER_REQUIRE_LMP` is set (CI), where it fails.

use sablier::formats::dump_text::{DumpReader, Snapshot};
use serde_json::Value;
use std::io::Write;
use std::path::Path;
use std::process::Command;

mod common;

fn python() -> String {
    std::env::var("SABLIER_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// Whether the interpreter imports both modules; fails loudly in CI when it does not.
fn readers_available() -> bool {
    let out = Command::new(python()).args(["-c", "import ase.io, ovito.io"]).output();
    let ok = out.as_ref().map(|o| o.status.success()).unwrap_or(false);
    if !ok {
        let why = match &out {
            Ok(o) => String::from_utf8_lossy(&o.stderr).into_owned(),
            Err(e) => e.to_string(),
        };
        if std::env::var_os("SABLIER_REQUIRE_LMP").is_some() {
            panic!("SABLIER_REQUIRE_LMP is set but `{} -c 'import ase.io, ovito.io'` fails (pip install ase ovito): {why}", python());
        }
        eprintln!("note: ASE/OVITO not importable by `{}`; skipping the third-party reader test ({why})", python());
    }
    ok
}

const READERS_PY: &str = r#"
import json, sys
import ase.io
from ovito.io import import_file

def exact(a):
    # Floats travel as repr() strings: shortest round-trip text, parsed back by Rust's correctly rounded parser
    # (a JSON number would go through serde_json's faster, not always correctly rounded one).
    return [repr(float(x)) for x in a.ravel()]

out = {}
for path in sys.argv[1:]:
    ase_frames = []
    for a in ase.io.read(path, format='lammps-dump-text', index=':'):
        ase_frames.append({
            'step': int(a.info['timestep']),
            'types': a.get_array('type').tolist(),
            'pos': exact(a.positions),
            'origin': exact(a.get_celldisp()),
            'cell': exact(a.cell[:]),
            'pbc': [bool(p) for p in a.pbc],
        })
    pipeline = import_file(path)
    ovito_frames = []
    for f in range(pipeline.source.num_frames):
        d = pipeline.compute(f)
        ovito_frames.append({
            'step': int(d.attributes['Timestep']),
            'ids': d.particles['Particle Identifier'][...].tolist(),
            'types': d.particles['Particle Type'][...].tolist(),
            'pos': exact(d.particles['Position'][...]),
            'radius': exact(d.particles['Radius'][...]),
            'cell': exact(d.cell[...]),
            'pbc': [bool(p) for p in d.cell.pbc],
        })
    out[path] = {'ase': ase_frames, 'ovito': ovito_frames}
json.dump(out, sys.stdout)
"#;

/// `box_mono.data` with its atom lines in a fixed scrambled order and x, y shifted by -3 (box [-3, 3]).
fn shuffled_shifted_data() -> String {
    let text = std::fs::read_to_string(common::root().join("reference/configs/box_mono.data")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().position(|l| l.starts_with("Atoms")).unwrap() + 2;
    let end = start + lines[start..].iter().position(|l| l.trim().is_empty()).unwrap();
    let n = end - start;
    // id type diameter density x y z ix iy iz
    let atoms: Vec<String> = lines[start..end]
        .iter()
        .map(|l| {
            let mut w: Vec<String> = l.split_whitespace().map(String::from).collect();
            for c in [4, 5] {
                w[c] = format!("{:.17e}", w[c].parse::<f64>().unwrap() - 3.0);
            }
            w.join(" ")
        })
        .collect();
    // 7919 is prime, so k -> 7919 k mod n is a permutation of the rows.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&k| (k * 7919) % n);
    let mut out: Vec<String> = lines[..start].iter().map(|l| l.replace("0 6 xlo xhi", "-3 3 xlo xhi").replace("0 6 ylo yhi", "-3 3 ylo yhi")).collect();
    out.extend(order.iter().map(|&k| atoms[k].clone()));
    out.extend(lines[end..].iter().map(|l| l.to_string()));
    assert!(out.iter().any(|l| l == "-3 3 xlo xhi") && out.iter().any(|l| l == "-3 3 ylo yhi"), "box lines of box_mono.data changed");
    out.join("\n") + "\n"
}

const DECK: &str = "units si\natom_style sphere\natom_modify map array\nboundary p p m\nnewton off\ncomm_modify vel yes\n\
read_data shuffled.data\ngroup libre type 1\nneighbor 0.2 bin\nneigh_modify delay 0 exclude type 2 2\ntimestep 1e-4\n\
pair_style granular\n\
pair_coeff * * hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity\n\
fix 1 libre nve/sphere\nfix 2 libre gravity 1.0 vector 0.0 0.0 -1.0\n\
dump d1 all custom 100 plain.dump id type x y z radius vx vy vz\n\
dump d2 all custom 100 exact.dump id type x y z radius\ndump_modify d2 format float %.17g\nrun 300\n";

/// A JSON array of numbers (ids, types: small integers, exact in JSON).
fn f64s(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A JSON array of repr() strings of doubles, flattened row by row.
fn exact(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_str().unwrap().parse().unwrap()).collect()
}

fn rows3(v: &Value) -> Vec<[f64; 3]> {
    exact(v).chunks(3).map(|r| [r[0], r[1], r[2]]).collect()
}

fn rows(v: &Value, width: usize) -> Vec<Vec<f64>> {
    exact(v).chunks(width).map(<[f64]>::to_vec).collect()
}

/// Distance in units in the last place between two finite doubles of the same sign.
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    if a.signum() != b.signum() {
        return u64::MAX;
    }
    (a.abs().to_bits() as i64 - b.abs().to_bits() as i64).unsigned_abs()
}

/// Checks one dump file; returns the largest OVITO position difference in ulp.
fn check_file(path: &Path, ours: &[Snapshot], theirs: &Value) -> u64 {
    let mut worst_ulps = 0;
    let name = path.display();
    let (ase, ovito) = (theirs["ase"].as_array().unwrap(), theirs["ovito"].as_array().unwrap());
    assert_eq!(ase.len(), ours.len(), "{name}: ASE frames");
    assert_eq!(ovito.len(), ours.len(), "{name}: OVITO frames");
    for (k, s) in ours.iter().enumerate() {
        let id = s.column("id").unwrap();
        let typ = s.column("type").unwrap();
        let rad = s.column("radius").unwrap();
        let pos = s.positions().unwrap();
        let len = s.box_length();
        let pbc: Vec<bool> = (0..3).map(|a| s.periodic(a)).collect();
        assert_eq!(pbc, [true, true, false]);
        assert!(id.windows(2).any(|w| w[1] < w[0]), "{name}: rows are in id order, the test would not see a reordering");

        // OVITO: file order, with ids; cell as three edge vectors and the origin.
        let o = &ovito[k];
        assert_eq!(o["step"].as_i64(), Some(s.step), "{name} frame {k}: OVITO timestep");
        assert_eq!(f64s(&o["ids"]), id, "{name} step {}: OVITO ids", s.step);
        assert_eq!(f64s(&o["types"]), typ, "{name} step {}: OVITO types", s.step);
        let opos = rows3(&o["pos"]);
        assert_eq!(opos.len(), pos.len(), "{name} step {}: OVITO atoms", s.step);
        for (i, (p, q)) in opos.iter().zip(&pos).enumerate() {
            for ax in 0..3 {
                let u = ulps(p[ax], q[ax]);
                worst_ulps = worst_ulps.max(u);
                assert!(u <= 2, "{name} step {}: OVITO row {i} axis {ax}: {} vs {} ({u} ulp)", s.step, p[ax], q[ax]);
            }
        }
        assert_eq!(exact(&o["radius"]), rad, "{name} step {}: OVITO radius", s.step);
        let cell = rows(&o["cell"], 4);
        for a in 0..3 {
            let mut row = vec![0.0; 4];
            row[a] = len[a];
            row[3] = s.lo[a];
            assert_eq!(cell[a], row, "{name} step {}: OVITO cell row {a}", s.step);
        }
        assert_eq!(o["pbc"].as_array().unwrap().iter().map(|b| b.as_bool().unwrap()).collect::<Vec<_>>(), pbc);

        // ASE: rows sorted by id; cell as edge vectors, origin as celldisp.
        let a = &ase[k];
        assert_eq!(a["step"].as_i64(), Some(s.step), "{name} frame {k}: ASE timestep");
        let mut by_id: Vec<usize> = (0..s.natoms()).collect();
        by_id.sort_by(|&i, &j| id[i].total_cmp(&id[j]));
        assert_eq!(f64s(&a["types"]), by_id.iter().map(|&i| typ[i]).collect::<Vec<_>>(), "{name} step {}: ASE types", s.step);
        let apos = rows3(&a["pos"]);
        assert_eq!(apos.len(), pos.len(), "{name} step {}: ASE atoms", s.step);
        for (p, &i) in apos.iter().zip(&by_id) {
            assert_eq!(*p, pos[i], "{name} step {}: ASE position of id {}", s.step, id[i]);
        }
        assert_eq!(exact(&a["origin"]), s.lo.to_vec(), "{name} step {}: ASE origin", s.step);
        let cell = rows(&a["cell"], 3);
        for (ax, row) in cell.iter().enumerate() {
            let want: Vec<f64> = (0..3).map(|b| if b == ax { len[ax] } else { 0.0 }).collect();
            assert_eq!(row, &want, "{name} step {}: ASE cell row {ax}", s.step);
        }
        assert_eq!(a["pbc"].as_array().unwrap().iter().map(|b| b.as_bool().unwrap()).collect::<Vec<_>>(), pbc);
    }
    worst_ulps
}

#[test]
fn ase_and_ovito_read_sablier_dumps() {
    if !readers_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("shuffled.data"), shuffled_shifted_data()).unwrap();
    std::fs::write(d.join("in.deck"), DECK).unwrap();
    let out = common::run_in(common::sablier(), d, "in.deck", &[]);
    assert!(out.status.success(), "sablier failed: {}", common::text(&out));
    // gzip the exact dump, as a user archiving runs would (sablier writes plain text, as `dump custom` does).
    let mut gz = flate2::write::GzEncoder::new(std::fs::File::create(d.join("exact.dump.gz")).unwrap(), flate2::Compression::default());
    gz.write_all(&std::fs::read(d.join("exact.dump")).unwrap()).unwrap();
    gz.finish().unwrap();
    std::fs::write(d.join("readers.py"), READERS_PY).unwrap();
    let files = ["exact.dump", "exact.dump.gz", "plain.dump"];
    let py = Command::new(python()).arg("readers.py").args(files).current_dir(d).output().unwrap();
    assert!(py.status.success(), "readers.py failed: {}", String::from_utf8_lossy(&py.stderr));
    let json: Value = serde_json::from_slice(&py.stdout).unwrap();
    for f in files {
        let ours: Vec<Snapshot> = DumpReader::open(d.join(f)).unwrap().map(|s| s.unwrap()).collect();
        assert_eq!(ours.iter().map(|s| s.step).collect::<Vec<_>>(), [0, 100, 200, 300], "{f}");
        // The grains fall: the last frame is not the first (so positions are compared on moved grains).
        assert_ne!(ours[0].positions().unwrap(), ours[3].positions().unwrap());
        let u = check_file(Path::new(f), &ours, &json[f]);
        println!("{f}: {} frames of {} atoms: ASE exact, OVITO positions within {u} ulp", ours.len(), ours[0].natoms());
    }
}
