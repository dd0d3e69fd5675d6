//! `-partition NxM`: N copies of a deck at once, each with its own `screen.K` and `log.lammps.K`, `world` values
//! per partition and `universe` values handed out through `tmp.lammps.variable`. LAMMPS defines partition K of a
//! `world` deck as the deck run alone with that variable's K-th value, so each partition's dump is compared byte
//! for byte with `lmp -var NAME VALUE` run on its own (a -var index variable wins over the deck's `world` line, as
//! `Variable::set` returns when the name exists). Where `mpirun` can run Debian's lmp with `-partition`, the file
//! names and the universe lines are compared with it too.
//! When `lmp` is not on PATH the comparisons are skipped, unless SABLIER_REQUIRE_LMP is set.

mod common;

use std::path::Path;
use std::process::Command;

/// Two spheres that collide (tests/decks/script/two_spheres.in), the approach speed set by a per-partition
/// variable (as the thesis' tap period is).
const WORLD_DECK: &str = r#"
variable v world 0.1 0.3
include two_spheres.in
thermo 10
dump d all custom 10 d.$v.txt id x y vx fx omegaz
dump_modify d format float %.17g
run 20
print "done v=$v"
"#;

/// Writes the world deck and the two-sphere deck it includes into `dir`.
fn world_deck(dir: &Path) {
    std::fs::write(dir.join("in.w"), WORLD_DECK).unwrap();
    std::fs::copy(common::root().join("tests/decks/script/two_spheres.in"), dir.join("two_spheres.in")).unwrap();
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn sablier_in(dir: &Path, args: &[&str]) -> std::process::Output {
    let o = common::sablier().current_dir(dir).args(args).output().expect("sablier");
    assert!(o.status.success(), "sablier {args:?} failed:\n{}", common::text(&o));
    o
}

/// `mpirun -np N lmp -partition ...` in `dir`, when mpirun can run it here (root needs --allow-run-as-root).
fn mpirun_lmp(dir: &Path, np: usize, args: &[&str]) -> Option<std::process::Output> {
    let o = Command::new("mpirun").current_dir(dir).args(["--allow-run-as-root", "--oversubscribe", "-np", &np.to_string(), "lmp"]).args(args).output().ok()?;
    if !o.status.success() {
        eprintln!("note: mpirun could not run lmp with partitions here:\n{}", common::text(&o));
        return None;
    }
    Some(o)
}

/// Each partition's dump is lmp's for the deck run alone with that value; screen.K and log.lammps.K begin with
/// LAMMPS's partition banner and end their deck's way; the universe log has LAMMPS's two header lines.
#[test]
fn world_partitions_match_separate_lmp_runs() {
    let dir = tempfile::tempdir().unwrap();
    world_deck(dir.path());
    let o = sablier_in(dir.path(), &["-partition", "2x1", "-in", "in.w"]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), "LAMMPS (29 Sep 2021)\nRunning on 2 partitions of processors\n");
    assert_eq!(read(&dir.path().join("log.lammps")), "LAMMPS (29 Sep 2021)\nRunning on 2 partitions of processors\n");
    for (k, v) in ["0.1", "0.3"].iter().enumerate() {
        for f in [format!("screen.{k}"), format!("log.lammps.{k}")] {
            let t = read(&dir.path().join(&f));
            assert!(t.starts_with(&format!("LAMMPS (29 Sep 2021)\nProcessor partition = {k}\n")), "{f}:\n{t}");
            assert!(t.contains(&format!("done v={v}\n")) && t.contains("Total wall time"), "{f}:\n{t}");
        }
    }
    if !common::lmp_available() {
        return;
    }
    for v in ["0.1", "0.3"] {
        let alone = tempfile::tempdir().unwrap();
        world_deck(alone.path());
        let l = common::run_in(common::lmp(), alone.path(), "in.w", &["-var", "v", v]);
        assert!(l.status.success(), "{}", common::text(&l));
        let name = format!("d.{v}.txt");
        assert_eq!(read(&dir.path().join(&name)), read(&alone.path().join(&name)), "{name} differs from lmp's run with -var v {v}");
    }
    let m = tempfile::tempdir().unwrap();
    world_deck(m.path());
    if let Some(o) = mpirun_lmp(m.path(), 2, &["-partition", "2x1", "-in", "in.w"]) {
        assert_eq!(String::from_utf8_lossy(&o.stdout), "LAMMPS (29 Sep 2021)\nRunning on 2 partitions of processors\n");
        assert_eq!(read(&m.path().join("log.lammps")), read(&dir.path().join("log.lammps")));
        for name in ["d.0.1.txt", "d.0.3.txt"] {
            assert_eq!(read(&dir.path().join(name)), read(&m.path().join(name)), "{name} differs from lmp's partition");
        }
    }
}

/// Four universe values over two partitions: values 1 and 2 at the start, 3 and 4 to whichever asks first, each
/// value run exactly once; the universe screen shows one "Increment via next" line per `next` (values 3 to 6, the
/// last two exhausting each partition) and the universe log partition 0's. With -pscreen/-plog the partition
/// files are named after them. Which partition takes 3 and 4 depends on timing, in LAMMPS as here.
#[test]
fn universe_values_are_shared_out_once_each() {
    let deck = "variable p universe a b c d\nlabel top\nprint \"run $p\"\nnext p\njump SELF top\nprint end\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.u"), deck).unwrap();
    let o = sablier_in(dir.path(), &["-p", "2x1", "-in", "in.u", "-pscreen", "part", "-plog", "plog"]);
    let check = |dir: &Path, screen: &str, prefix: (&str, &str)| {
        let mut increments: Vec<&str> = screen.lines().filter_map(|l| l.strip_prefix("Increment via next: value ")).map(|l| l.split(' ').next().unwrap_or("")).collect();
        increments.sort();
        assert_eq!(increments, ["3", "4", "5", "6"], "{screen}");
        let mut runs: Vec<String> = (0..2).flat_map(|k| read(&dir.join(format!("{}.{k}", prefix.0))).lines().filter_map(|l| l.strip_prefix("run ").map(String::from)).collect::<Vec<_>>()).collect();
        runs.sort();
        assert_eq!(runs, ["a", "b", "c", "d"]);
        for k in 0..2 {
            assert!(read(&dir.join(format!("{}.{k}", prefix.1))).contains("print \"run $p\""), "the partition log echoes the deck");
        }
        assert_eq!(read(&dir.join("tmp.lammps.variable")), "6\n", "the next free index");
    };
    check(dir.path(), &String::from_utf8_lossy(&o.stdout), ("part", "plog"));
    let log = read(&dir.path().join("log.lammps"));
    assert!(log.lines().skip(2).all(|l| l.starts_with("Increment via next: value ") && l.ends_with(" on partition 0")), "{log}");
    if common::lmp_available() {
        let m = tempfile::tempdir().unwrap();
        std::fs::write(m.path().join("in.u"), deck).unwrap();
        if let Some(o) = mpirun_lmp(m.path(), 2, &["-p", "2x1", "-in", "in.u", "-pscreen", "part", "-plog", "plog"]) {
            check(m.path(), &String::from_utf8_lossy(&o.stdout), ("part", "plog"));
        }
    }
}

/// LAMMPS's command-line refusals: -plog without -partition, a partition string it cannot read, no -in.
#[test]
fn partition_arguments_refused_like_lmp() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.x"), "print hi\n").unwrap();
    for (args, msg) in [
        (&["-in", "in.x", "-plog", "p"][..], "Can only use -plog with multiple partitions"),
        (&["-partition", "2x", "-in", "in.x"][..], "Invalid partition string '2x'"),
        (&["-partition", "2x1"][..], "Must use -in switch with multiple partitions"),
    ] {
        let o = common::sablier().current_dir(dir.path()).args(args).output().expect("sablier");
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {t}");
        assert!(t.contains(msg), "{args:?}: expected `{msg}`:\n{t}");
    }
}
