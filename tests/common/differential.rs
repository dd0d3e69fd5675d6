//! The differential harness: a deck run by sablier and by `lmp`, each in its own temporary folder with the same
//! input files, the dumps read back with `sablier::formats::dump_text` (the reader users' dumps go through) and
//! compared with a stated tolerance. A new differential test is a deck, its files and one `agree` call.

use super::{lmp, lmp_available, run_in, sablier, text};
use sablier::formats::dump_text::{DumpReader, Snapshot};
use std::path::Path;
use std::process::Output;
use tempfile::TempDir;

/// How close sablier's dumps must be to lmp's, and why that much.
#[derive(Debug, Clone, Copy)]
pub enum Tolerance {
    /// The same bytes: sablier performs LAMMPS's IEEE operations in LAMMPS's order (docs/lammps-semantics.md), so
    /// wherever both programs compute the same sums no tolerance is needed.
    Bytes,
    /// Every number within `abs` of lmp's (same steps, same atoms by id, same columns); `why` says where the
    /// figure comes from, and is printed when the comparison fails.
    Abs { abs: f64, why: &'static str },
}

/// The two runs of one deck: their folders stay alive as long as this value.
pub struct Runs {
    pub sablier: TempDir,
    /// sablier's exit status, screen and error text.
    pub sablier_output: Output,
    /// `None` when `lmp` is not on PATH (and `SABLIER_REQUIRE_LMP` is unset): the comparison is skipped.
    pub lmp: Option<(TempDir, Output)>,
}

fn prepare(files: &[(&str, &str)], deck: &str) -> TempDir {
    let dir = tempfile::tempdir().unwrap();
    for (name, content) in files {
        std::fs::write(dir.path().join(name), content).unwrap();
    }
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    dir
}

/// Runs `deck` (written as `in.deck` beside `files`) with `-log none -echo none` plus `args`, in sablier and, when
/// it is available, in lmp; both must succeed.
pub fn run_both(files: &[(&str, &str)], deck: &str, args: &[&str]) -> Runs {
    run_both_with(files, deck, args, &[])
}

/// `run_both` with environment variables for sablier's run (`SABLIER_KERNEL=scalar` ...).
pub fn run_both_with(files: &[(&str, &str)], deck: &str, args: &[&str], env: &[(&str, &str)]) -> Runs {
    let ours = prepare(files, deck);
    let mut cmd = sablier();
    cmd.envs(env.iter().copied());
    let o = run_in(cmd, ours.path(), "in.deck", args);
    assert!(o.status.success(), "sablier failed:\n{}", text(&o));
    let theirs = lmp_available().then(|| {
        let dir = prepare(files, deck);
        let o = run_in(lmp(), dir.path(), "in.deck", args);
        assert!(o.status.success(), "lmp failed:\n{}", text(&o));
        (dir, o)
    });
    Runs { sablier: ours, sablier_output: o, lmp: theirs }
}

/// Every snapshot of a dump file, read with sablier's reader.
pub fn read_dump(path: &Path) -> Vec<Snapshot> {
    let reader = DumpReader::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    reader.map(|s| s.unwrap_or_else(|e| panic!("{}: {e}", path.display()))).collect()
}

/// The rows of a snapshot sorted by the `id` column (as `dump_modify sort id` would write them), if it has one.
fn by_id(s: &Snapshot) -> Vec<usize> {
    let mut rows: Vec<usize> = (0..s.natoms()).collect();
    if let Some(id) = s.column("id") {
        rows.sort_by(|&a, &b| id[a].total_cmp(&id[b]));
    }
    rows
}

/// Asserts that the two snapshot series agree within `abs`: same steps, same columns, same atoms, every number.
pub fn assert_snapshots_agree(what: &str, ours: &[Snapshot], theirs: &[Snapshot], abs: f64, why: &str) {
    let steps = |v: &[Snapshot]| v.iter().map(|s| s.step).collect::<Vec<_>>();
    assert_eq!(steps(ours), steps(theirs), "{what}: snapshot steps differ (sablier, lmp)");
    for (a, b) in ours.iter().zip(theirs) {
        assert_eq!(a.columns, b.columns, "{what}: columns differ at step {}", a.step);
        assert_eq!(a.natoms(), b.natoms(), "{what}: atom counts differ at step {}", a.step);
        let (ra, rb) = (by_id(a), by_id(b));
        for (c, name) in a.columns.iter().enumerate() {
            for (&i, &j) in ra.iter().zip(&rb) {
                let (x, y) = (a.data[c][i], b.data[c][j]);
                assert!(
                    (x - y).abs() <= abs,
                    "{what}: step {}, row {i}, column {name}: sablier {x:e}, lmp {y:e} (|d| = {:e} > {abs:e}: {why})",
                    a.step,
                    (x - y).abs()
                );
            }
        }
    }
}

impl Runs {
    /// sablier's snapshots of the dump `name` (a path in the run folder).
    pub fn ours(&self, name: &str) -> Vec<Snapshot> {
        read_dump(&self.sablier.path().join(name))
    }

    /// Asserts that sablier's dump `name` agrees with lmp's within `tol` (nothing to compare without lmp), and
    /// returns sablier's snapshots for the test's own checks.
    pub fn agree(&self, name: &str, tol: Tolerance) -> Vec<Snapshot> {
        let ours = self.ours(name);
        let Some((lmp_dir, _)) = &self.lmp else { return ours };
        match tol {
            Tolerance::Bytes => {
                let (a, b) = (self.sablier.path().join(name), lmp_dir.path().join(name));
                if std::fs::read(&a).unwrap() != std::fs::read(&b).unwrap() {
                    // Say where: the first number that differs, or else that only the text differs.
                    assert_snapshots_agree(name, &ours, &read_dump(&b), 0.0, "byte-identical dumps expected");
                    panic!("{name}: the numbers agree but the text differs (formats or row order)");
                }
            }
            Tolerance::Abs { abs, why } => assert_snapshots_agree(name, &ours, &read_dump(&lmp_dir.path().join(name)), abs, why),
        }
        ours
    }
    /// Asserts that sablier's text file `name` (a `dump local`, a fix's output file) has lmp's bytes, naming the first
    /// line that differs; returns sablier's text for the test's own checks.
    pub fn same_text(&self, name: &str) -> String {
        let ours = std::fs::read_to_string(self.sablier.path().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let Some((lmp_dir, _)) = &self.lmp {
            let theirs = std::fs::read_to_string(lmp_dir.path().join(name)).unwrap_or_else(|e| panic!("lmp's {name}: {e}"));
            if let Some((k, (a, b))) = ours.lines().zip(theirs.lines()).enumerate().find(|(_, (a, b))| a != b) {
                panic!("{name}: line {} differs\nsablier: {a}\nlmp:     {b}", k + 1);
            }
            assert_eq!(ours.lines().count(), theirs.lines().count(), "{name}: line counts differ (sablier, lmp)");
            assert_eq!(ours, theirs, "{name}: the lines agree but the bytes differ");
        }
        ours
    }
}

/// The thermo headers and the rows under them: a row is a line of numbers with as many words as the last header
/// has columns (so short `thermo_style custom` rows count, and other numeric lines do not).
pub fn thermo_rows(out: &Output) -> Vec<String> {
    let mut columns = None;
    let mut rows = Vec::new();
    for l in String::from_utf8_lossy(&out.stdout).lines() {
        let words: Vec<&str> = l.split_whitespace().collect();
        if l.starts_with("Step") {
            columns = Some(words.len());
            rows.push(l.to_string());
        } else if columns == Some(words.len()) && words[0].parse::<i64>().is_ok() && words.iter().all(|x| x.parse::<f64>().is_ok()) {
            rows.push(l.to_string());
        } else if !words.is_empty() && words[0] == "Loop" {
            columns = None;
        }
    }
    rows
}

/// sablier's thermo rows (at least `min_rows`, headers included) are lmp's, line for line.
pub fn assert_same_thermo(runs: &Runs, min_rows: usize) {
    let ours = thermo_rows(&runs.sablier_output);
    assert!(ours.len() >= min_rows, "too few thermo rows: {ours:#?}");
    if let Some((_, lmp)) = &runs.lmp {
        let theirs = thermo_rows(lmp);
        for (a, b) in ours.iter().zip(&theirs) {
            assert_eq!(a, b, "thermo rows differ (sablier, lmp)");
        }
        assert_eq!(ours.len(), theirs.len(), "thermo row counts differ");
    }
}

/// The dumps `dumps` byte for byte and the screen's thermo rows (`rows` of them in lmp's) agree with lmp's;
/// returns sablier's screen text.
#[allow(dead_code)]
pub fn same_dumps_and_thermo(runs: &Runs, dumps: &[&str], rows: usize) -> String {
    let ours = text(&runs.sablier_output);
    for d in dumps {
        runs.agree(d, Tolerance::Bytes);
    }
    if let Some((_, o)) = &runs.lmp {
        let theirs = text(o);
        assert_eq!(super::thermo_rows(&theirs).len(), rows, "lmp: {theirs}");
        assert_eq!(super::thermo_rows(&ours), super::thermo_rows(&theirs), "thermo rows differ\nsablier: {ours}");
    }
    ours
}
