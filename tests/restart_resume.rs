//! Restart files: two tap cycles of the smooth cylinder run in one go and split by write_restart /
//! read_restart must give byte-identical dumps (sablier's promise; LAMMPS only promises statistics for
//! granular restarts), and damaged or foreign files must be refused with a located error.
//!
//! Why byte-identity is a meaningful check here: the scene is chaotic (docs/lammps-semantics.md, "Chaos sets the
//! comparison horizon":
//! a reordered sum grows to 1e-12 per atom in 2000 steps), so any state the file failed to carry
//! (pair or wall shear history, fix move's origin, the box's shrink-wrap floor, dt, time) shows up in
//! the %.17g dumps. `wall_history_is_needed` shows the comparison does fail when one piece is dropped.

mod common;

use std::path::Path;

use common::{root, sablier, text};

/// 2 cycles of 200 tap + 300 relaxation steps (dumps every 100 steps), split after cycle 1.
const CYCLES: &[&str] = &["-var", "nCyc", "2", "-var", "split", "1", "-var", "tapSteps", "200", "-var", "relaxSteps", "300"];

/// Runs the deck with `CYCLES` (unless `extra` brings its own cycle settings) and `extra`.
fn run_deck(dir: &Path, out: &str, extra: &[&str]) -> std::process::Output {
    let mut all: Vec<&str> = if extra.contains(&"nCyc") { Vec::new() } else { CYCLES.to_vec() };
    all.extend_from_slice(extra);
    let extra = &all[..];
    let deck = root().join("tests/decks/restart_taps.in");
    let data = root().join("reference/configs/smooth_cyl.data");
    let mut cmd = sablier();
    cmd.current_dir(dir).args(["-in", deck.to_str().unwrap(), "-log", "none", "-echo", "none", "-var", "data", data.to_str().unwrap(), "-var", "out", out]);
    cmd.args(extra);
    cmd.output().expect("cannot start sablier")
}

fn ok(o: &std::process::Output) -> String {
    let t = text(o);
    assert!(o.status.success(), "sablier failed: {}", t);
    t
}

#[test]
fn split_by_write_restart_is_byte_identical() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(&run_deck(dir, "full", &[]));
    ok(&run_deck(dir, "split", &["-var", "phase", "1"]));
    assert!(dir.join("split/split.restart").exists());
    let second = ok(&run_deck(dir, "split", &["-var", "phase", "2"]));
    assert!(second.contains("Resetting peratom fix info from restart file:\n  fix style: wall/gran/region, fix ID: 1"), "{}", second);
    // Every snapshot of cycle 2 (steps 600..1000), the final one included, byte for byte.
    for step in (600..=1000).step_by(100) {
        let name = format!("dump.{}.txt", step);
        let a = std::fs::read(dir.join("full").join(&name)).unwrap();
        let b = std::fs::read(dir.join("split").join(&name)).unwrap_or_else(|_| panic!("resumed run wrote no {}", name));
        assert!(a == b, "{} differs between the uninterrupted and the restarted run", name);
    }
    // The particles did move in cycle 2, so equal files are not two copies of a frozen state.
    let s500 = std::fs::read(dir.join("full/dump.500.txt")).unwrap();
    let s1000 = std::fs::read(dir.join("full/dump.1000.txt")).unwrap();
    assert!(s500 != s1000, "the packing did not move in cycle 2");
}

#[test]
fn wall_history_is_needed() {
    // The same split, but the wall fix is re-defined under another ID, so its shear history stays in
    // the file (LAMMPS's rule: state goes to a fix with the same ID and style). The run must differ.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(&run_deck(dir, "full", &[]));
    ok(&run_deck(dir, "split", &["-var", "phase", "1"]));
    let second = ok(&run_deck(dir, "split", &["-var", "phase", "2", "-var", "wallId", "9"]));
    assert!(second.contains("Unused restart file peratom fix info:\n  fix style: wall/gran/region, fix ID: 1"), "{}", second);
    let a = std::fs::read(dir.join("full/dump.1000.txt")).unwrap();
    let b = std::fs::read(dir.join("split/dump.1000.txt")).unwrap();
    assert!(a != b, "dropping the wall history changed nothing: the test could not detect a missing piece of state");
}

/// A deck that only reads `file`, located at the file name.
fn read_only(dir: &Path, file: &str) -> std::process::Output {
    std::fs::write(dir.join("in.read"), format!("units si\nread_restart {}\nrun 1\n", file)).unwrap();
    let mut cmd = sablier();
    cmd.current_dir(dir).args(["-in", "in.read", "-log", "none", "-echo", "none"]);
    cmd.output().unwrap()
}

fn assert_refused(o: &std::process::Output, message: &str) {
    let t = text(o);
    assert_eq!(o.status.code(), Some(1), "{}", t);
    assert!(t.contains(message), "expected `{}` in:\n{}", message, t);
    // Located at the file name: line 2, column 14 of in.read.
    assert!(t.contains("in.read:2:14"), "no location in:\n{}", t);
    assert!(!t.contains("panicked"), "{}", t);
}

#[test]
fn damaged_and_foreign_files_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(&run_deck(dir, "split", &["-var", "phase", "1", "-var", "split", "1", "-var", "nCyc", "1", "-var", "tapSteps", "5", "-var", "relaxSteps", "5"]));
    let good = std::fs::read(dir.join("split/split.restart")).unwrap();
    // A flipped bit in the middle (an atom's coordinate).
    let mut flipped = good.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x10;
    std::fs::write(dir.join("flipped.restart"), &flipped).unwrap();
    assert_refused(&read_only(dir, "flipped.restart"), "is damaged: checksum");
    // Cut short, as a copy interrupted by a full disk.
    std::fs::write(dir.join("short.restart"), &good[..good.len() * 2 / 3]).unwrap();
    assert_refused(&read_only(dir, "short.restart"), "is truncated");
    // Another program's file (here a LAMMPS data file).
    std::fs::copy(root().join("reference/configs/smooth_cyl.data"), dir.join("data.restart")).unwrap();
    assert_refused(&read_only(dir, "data.restart"), "not a sablier restart file");
    // A future format version.
    let version = sablier::formats::restart::VERSION;
    let mut future = good.clone();
    future[16..20].copy_from_slice(&(version + 1).to_le_bytes());
    std::fs::write(dir.join("future.restart"), &future).unwrap();
    assert_refused(&read_only(dir, "future.restart"), &format!("has format version {}; this sablier reads version {version}", version + 1));
    assert_refused(&read_only(dir, "missing.restart"), "Cannot open restart file missing.restart: No such file or directory");
    // The intact file reads and runs.
    let o = read_only(dir, "split/split.restart");
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn restart_every_n_toggles_two_files_and_resumes_mid_run() {
    // `restart 150 a b` during the uninterrupted run writes a at 150, b at 300, a at 450 ... The last
    // one before the end of cycle 1's relaxation run (step 450 -> file a) is mid-run: resuming from it
    // with `run 500 upto start 200 stop 500` and then cycle 2 reproduces the final dump.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let deck = root().join("tests/decks/restart_taps.in");
    let text_deck = std::fs::read_to_string(&deck).unwrap().replace("thermo      100\n", "thermo      100\nrestart 150 ${out}/a.restart ${out}/b.restart\n");
    std::fs::write(dir.join("taps.in"), text_deck).unwrap();
    let data = root().join("reference/configs/smooth_cyl.data");
    let go = |out: &str, extra: &[&str]| {
        let mut cmd = sablier();
        cmd.current_dir(dir).args(["-in", "taps.in", "-log", "none", "-echo", "none", "-var", "data", data.to_str().unwrap(), "-var", "out", out]).args(CYCLES).args(extra);
        ok(&cmd.output().unwrap())
    };
    go("full", &[]);
    // Steps 150 (a), 300 (b), 450 (a), 600 (b), 750 (a), 900 (b): take a copy of a as it was at 450 by
    // re-running cycle 1 only.
    go("first", &["-var", "phase", "1"]);
    let a = dir.join("first/a.restart");
    assert!(a.exists() && dir.join("first/b.restart").exists());
    // a holds step 450 (mid relaxation of cycle 1: the relaxation runs from 200 to 500).
    std::fs::copy(&a, dir.join("at450.restart")).unwrap();
    let resumed = std::fs::read_to_string(dir.join("taps.in")).unwrap().replace(
        "if \"${resume} > 0\" then \"jump SELF finishtap\"\n",
        "if \"${resume} > 0\" then \"jump SELF finishtap\"\nif \"${phase} == 3\" then \"jump SELF finishrelax\"\n",
    )
    .replace("label done\n", "jump SELF done\nlabel finishrelax\nrun 500 upto start 200 stop 500\nvariable c0 equal 2\njump SELF kickloop\nlabel done\n");
    std::fs::write(dir.join("taps.in"), resumed).unwrap();
    let o = go("resumed", &["-var", "phase", "3", "-var", "restart", dir.join("at450.restart").to_str().unwrap()]);
    assert!(o.contains("written during a run at step 450: continue it with `run 500 upto start 200 stop 500`"), "{}", o);
    let full = std::fs::read(dir.join("full/dump.1000.txt")).unwrap();
    let res = std::fs::read(dir.join("resumed/dump.1000.txt")).unwrap();
    assert!(full == res, "resuming from the mid-run restart at step 450 changed the final dump");
}

#[test]
fn periodic_box_resumes_mid_run_from_restart_n() {
    // The polydisperse periodic box (p p m: atoms wrap and carry image flags, pairs act through periodic
    // images with their own history). `restart 500 r.restart` writes r.restart.500 in the middle of the
    // relaxation run (steps 300..1000); a deck that reads it, re-issues the settings LAMMPS does not keep (newton
    // among them: read_restart keeps the script's)
    // and continues with `run 1000 upto start 300 stop 1000` must end with the uninterrupted run's bytes, on one
    // thread and on two.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let deck = std::fs::read_to_string(root().join("tests/decks/box.in")).unwrap().replacen("thermo         ${thermoEvery}", "thermo         ${thermoEvery}\nrestart 500 ${out}/r.restart", 1);
    std::fs::write(dir.join("box.in"), deck).unwrap();
    let data = root().join("reference/configs/box_poly.data");
    let mut cmd = sablier();
    cmd.current_dir(dir).args(["-in", "box.in", "-log", "none", "-echo", "none", "-var", "data", data.to_str().unwrap(), "-var", "out", "full"]);
    cmd.args(["-var", "tapSteps", "300", "-var", "relaxSteps", "700", "-var", "dumpEvery", "100"]);
    ok(&cmd.output().unwrap());
    assert!(dir.join("full/r.restart.500").exists());
    // Resumed on one thread and on two (the full run had one): the bits depend on neither.
    for threads in ["1", "2"] {
        let out = format!("resumed{threads}");
        std::fs::create_dir(dir.join(&out)).unwrap();
        std::fs::write(
            dir.join("resume.in"),
            format!(
                "newton off\nread_restart full/r.restart.500\nneighbor 0.2 bin\nneigh_modify delay 0\nneigh_modify exclude type 2 2\n\
                 fix 1 libre nve/sphere\nfix 2 libre gravity 1.0 vector 0.0 0.0 -1.0\n\
                 dump d all custom 100 {out}/dump.*.txt id type x y z vx vy vz omegax omegay omegaz\n\
                 dump_modify d format float %.17g sort id\nrun 1000 upto start 300 stop 1000\n"
            ),
        )
        .unwrap();
        let mut cmd = sablier();
        cmd.current_dir(dir).env("SABLIER_POOL", "parallel").args(["--threads", threads, "-in", "resume.in", "-log", "none", "-echo", "none"]);
        ok(&cmd.output().unwrap());
        for step in [600, 1000] {
            let name = format!("dump.{}.txt", step);
            let a = std::fs::read(dir.join("full").join(&name)).unwrap();
            let b = std::fs::read(dir.join(&out).join(&name)).unwrap();
            assert!(a == b, "{} differs after resuming the periodic box at step 500 on {} thread(s)", name, threads);
        }
    }
}

/// read_restart keeps the input script's `newton` pair setting, not the file's (LAMMPS's ReadRestart::header): a
/// script that set `newton off` reading a file written with newton on gets LAMMPS's warning, as lmp prints it for its
/// own restart file; a script that left the default (on) reading a newton-off file gets sablier's (lmp is silent
/// there, and the run goes on with other sums than the one that wrote the file); a matching setting, none.
#[test]
fn newton_setting_of_a_restart_is_the_scripts() {
    let warn = |prog: std::process::Command, newton_write: &str, newton_read: &str| -> Vec<String> {
        let dir = tempfile::tempdir().unwrap();
        let body = "units si\natom_style sphere\nboundary p p f\ncomm_modify vel yes\nregion b block 0 4 0 4 0 4 units box\n\
                    create_box 1 b\ncreate_atoms 1 single 1 1 1 units box\ncreate_atoms 1 single 1.9 1 1 units box\n\
                    set type 1 diameter 1\nset type 1 density 1\npair_style granular\n\
                    pair_coeff * * hooke 1000 1 tangential linear_history 300 1 0.5\nfix 1 all nve/sphere\nrun 5\nwrite_restart r.bin\n";
        std::fs::write(dir.path().join("w.in"), format!("{newton_write}{body}")).unwrap();
        std::fs::write(dir.path().join("r.in"), format!("{newton_read}read_restart r.bin\n")).unwrap();
        let mut cmds = Vec::new();
        for deck in ["w.in", "r.in"] {
            let mut c = std::process::Command::new(prog.get_program());
            c.current_dir(dir.path()).args(["-in", deck, "-log", "none", "-echo", "none"]);
            cmds.push(c.output().unwrap());
        }
        assert!(cmds.iter().all(|o| o.status.success()), "{}", cmds.iter().map(text).collect::<String>());
        String::from_utf8_lossy(&cmds[1].stdout).lines().filter(|l| l.starts_with("WARNING")).map(|l| l.split(" (src/").next().unwrap().to_string()).collect()
    };
    // `newton off` sets the bond setting too, which read_restart takes from the file, with its own warning.
    let lammps = vec![
        "WARNING: Restart file used different newton pair setting, using input script value".to_string(),
        "WARNING: Restart file used different newton bond setting, using restart file value".to_string(),
    ];
    assert_eq!(warn(sablier(), "", "newton off\n"), lammps);
    assert!(warn(sablier(), "", "").is_empty());
    assert!(warn(sablier(), "newton off\n", "newton off\n").is_empty());
    let ours = warn(sablier(), "newton off\n", "");
    assert!(ours.len() == 1 && ours[0].contains("written with newton pair off"), "{ours:?}");
    if common::lmp_available() {
        assert_eq!(warn(common::lmp(), "", "newton off\n"), lammps);
        assert!(warn(common::lmp(), "newton off\n", "").is_empty(), "lmp is silent when the script keeps the default");
    }
}

/// A restart file keeps `comm_modify cutoff` (LAMMPS's Comm::cutghostuser) and read_restart restores it: the reading
/// run warns "Communication cutoff adjusted to 1.25" (radius sum 1 plus skin 0.25), as lmp does for the deck that
/// wrote the file. (lmp's own read_restart of a granular pair comes back with a neighbor cutoff of 0 and no history
/// attribute in 29Sep2021, so it says nothing there: one of the reasons LAMMPS promises granular restarts only
/// statistically; sablier continues the run that wrote the file.)
#[test]
fn comm_cutoff_comes_back_with_read_restart() {
    let dir = tempfile::tempdir().unwrap();
    let body = "units si\natom_style sphere\nboundary p p f\ncomm_modify vel yes cutoff 0.5\nregion b block 0 4 0 4 0 4 units box\n\
                create_box 1 b\ncreate_atoms 1 single 1 1 1 units box\ncreate_atoms 1 single 1.9 1 1 units box\n\
                set type 1 diameter 1\nset type 1 density 1\npair_style granular\n\
                pair_coeff * * hooke 1000 1 tangential linear_history 300 1 0.5\nneighbor 0.25 bin\nfix 1 all nve/sphere\nrun 5\nwrite_restart r.bin\n";
    std::fs::write(dir.path().join("w.in"), body).unwrap();
    std::fs::write(dir.path().join("r.in"), "read_restart r.bin\nneighbor 0.25 bin\nfix 1 all nve/sphere\nrun 0\n").unwrap();
    let mut warnings = Vec::new();
    for deck in ["w.in", "r.in"] {
        let o = sablier().current_dir(dir.path()).args(["-in", deck, "-log", "none", "-echo", "none"]).output().unwrap();
        assert!(o.status.success(), "{}", text(&o));
        warnings.push(String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.starts_with("WARNING: Communication")).map(str::to_string).collect::<Vec<_>>());
    }
    let adjusted = vec!["WARNING: Communication cutoff adjusted to 1.25".to_string()];
    assert_eq!(warnings, vec![adjusted.clone(), adjusted]);
    if common::lmp_available() {
        let o = common::run_in(common::lmp(), dir.path(), "w.in", &[]);
        assert!(String::from_utf8_lossy(&o.stdout).contains("WARNING: Communication cutoff adjusted to 1.25"), "{}", text(&o));
    }
}

/// A restart file of format version 2, written before the contact models were stored by name (the Hooke model's
/// five coefficients by position): `tests/fixtures/restart_v2/old.restart`, written by `write.in` with commit
/// 2346ed6, three grains in contact with their tangential history. Reading it and running on must give the dump
/// that commit gave (`expected.dump`, byte for byte), so the old coefficients, models and history are all read.
#[test]
fn a_version_2_restart_is_read_and_resumes_as_before() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fx = root().join("tests/fixtures/restart_v2");
    for f in ["read.in", "old.restart"] {
        std::fs::copy(fx.join(f), dir.join(f)).unwrap();
    }
    let mut cmd = sablier();
    cmd.current_dir(dir).args(["-in", "read.in", "-log", "none", "-echo", "none"]);
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("sablier restart format 2"), "{}", text(&o));
    let got = std::fs::read(dir.join("dump.out")).unwrap();
    let want = std::fs::read(fx.join("expected.dump")).unwrap();
    assert!(got == want, "the resumed run differs from the one commit 2346ed6 gave");
}

/// A restart file of format version 3, whose region walls kept three slots of a tangential history per atom:
/// `tests/fixtures/restart_v3_wall/old.restart`, written by `write.in` with commit 15e1ca7, three grains in a block's
/// corner touching two or three faces each. Read and resumed, it must give that commit's dump (`expected.dump`, byte
/// for byte), so the old slots land in the region wall's new per-atom layout. (Defining the wall under another ID, so
/// that it starts without the history, gives other bytes: the history matters here.)
#[test]
fn a_version_3_region_wall_history_is_read_and_resumes_as_before() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fx = root().join("tests/fixtures/restart_v3_wall");
    for f in ["read.in", "old.restart"] {
        std::fs::copy(fx.join(f), dir.join(f)).unwrap();
    }
    let want = std::fs::read(fx.join("expected.dump")).unwrap();
    let run = |deck: &str| {
        std::fs::write(dir.join("run.in"), deck).unwrap();
        let mut cmd = sablier();
        cmd.current_dir(dir).args(["-in", "run.in", "-log", "none", "-echo", "none"]);
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", text(&o));
        assert!(text(&o).contains("sablier restart format 3"), "{}", text(&o));
        std::fs::read(dir.join("dump.out")).unwrap()
    };
    let deck = std::fs::read_to_string(dir.join("read.in")).unwrap();
    assert!(run(&deck) == want, "the resumed run differs from the one commit 15e1ca7 gave");
    assert!(run(&deck.replace("fix w all", "fix w2 all")) != want, "the wall history made no difference: the test could not see it lost");
}

/// The history beyond the tangential spring (mindlin_rescale's contact radius, the rolling displacement, the
/// twist angle) survives write_restart / read_restart: a cluster run 150 + 150 steps in one deck, and split by a
/// restart after the first 150, gives the same bytes at step 300. The same resume through another pair style
/// and back (which, as in LAMMPS's `Force::create_pair`, starts from no contact history) must differ, or the test
/// could not see a lost history.
#[test]
fn rolling_twisting_and_rescale_history_survive_a_restart() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let model = "hertz/material 20000 0.5 0.3 tangential mindlin_rescale NULL 0.5 0.4 rolling sds 1000 0.5 0.1 twisting marshall";
    let head = format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\nlattice sc 1.0\n\
         region box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\nvariable d atom 0.92+0.16*random(0,1,4321)\n\
         set group all diameter v_d\nset group all density 1.0\nvelocity all create 4.0 87287 loop geom\n\
         pair_style granular\npair_coeff * * {model}\n"
    );
    let tail = "neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\ntimestep 0.001\n";
    let dump = "dump d all custom 150 DIR/dump.*.txt id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\n";
    let whole = format!("{head}{tail}run 150\n{}run 150\n", dump.replace("DIR", "whole"));
    let first = format!("{head}{tail}run 150\nwrite_restart r.restart\n");
    let second = format!("units lj\nread_restart r.restart\n{tail}{}run 150\n", dump.replace("DIR", "split"));
    // The same resume through another pair style: its history starts from zero.
    let fresh = format!("units lj\nread_restart r.restart\npair_style gran/hooke 1000 NULL 1 NULL 0.1 1\npair_style granular\npair_coeff * * {model}\n{tail}{}run 150\n", dump.replace("DIR", "fresh"));
    for (name, deck) in [("whole.in", &whole), ("first.in", &first), ("second.in", &second), ("fresh.in", &fresh)] {
        std::fs::write(dir.join(name), deck).unwrap();
        for d in ["whole", "split", "fresh"] {
            std::fs::create_dir_all(dir.join(d)).unwrap();
        }
        let mut cmd = sablier();
        cmd.current_dir(dir).args(["-in", name, "-log", "none", "-echo", "none"]);
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{name}: {}", text(&o));
    }
    let a = std::fs::read(dir.join("whole/dump.300.txt")).unwrap();
    let b = std::fs::read(dir.join("split/dump.300.txt")).unwrap();
    let c = std::fs::read(dir.join("fresh/dump.300.txt")).unwrap();
    assert!(a == b, "the run split by a restart differs from the whole run");
    assert!(a != c, "zeroing the contact history at the restart changed nothing: the test could not see it");
}

/// The neighbor cutoffs a deck gives (`pair_style granular CUT`, `pair_coeff ... cutoff CUT`, both) survive
/// write_restart / read_restart: a cluster run 150 steps, written, read back and run 150 more by sablier gives lmp's
/// bytes for the same 300 steps run in one go. The cutoff shapes the run (bins, stencil, neighbor order and so every
/// force sum's rounding: lmp's dump without a cutoff differs), so a cutoff lost in the file would show. lmp's own
/// read_restart is no oracle here: `PairGranular::write_restart` keeps the per-pair cutoff but not the global one
/// (its "master list distance cutoff" comes back 0 for `pair_style granular 1.5`, 1.8 for `cutoff 1.5`), and its
/// granular restarts do not resume bit for bit anyway; sablier continues the run that wrote the file.
#[test]
fn pair_cutoffs_survive_a_restart() {
    let head = "units lj\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\nlattice sc 1.0\n\
                region box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\nvariable d atom 0.92+0.16*random(0,1,4321)\n\
                set group all diameter v_d\nset group all density 1.0\nvelocity all create 4.0 87287 loop geom\n";
    let tail = "neighbor 0.3 bin\nneigh_modify delay 0 every 1 check yes\nfix 1 all nve/sphere\ntimestep 0.001\n";
    let dump = "dump d all custom 150 dump.out id x y z vx vy vz omegax omegay omegaz fx fy fz\ndump_modify d format float %.17g sort id\n";
    let model = "hooke 4000 0.5 tangential linear_history 2000 0.5 0.4";
    let cases = [("global", "1.5", ""), ("pair_coeff", "", " cutoff 1.5"), ("pair_coeff over global", "1.5", " cutoff 2.5"), ("none", "", "")];
    let with_lmp = common::lmp_available();
    let mut lmp_whole = Vec::new();
    for (name, global, coeff) in cases {
        let pair = format!("pair_style granular {global}\npair_coeff * * {model}{coeff}\n");
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("first.in"), format!("{head}{pair}{tail}run 150\nwrite_restart r.restart\n")).unwrap();
        std::fs::write(d.join("second.in"), format!("units lj\nread_restart r.restart\n{tail}{dump}run 150\n")).unwrap();
        std::fs::write(d.join("whole.in"), format!("{head}{pair}{tail}run 150\n{dump}run 150\n")).unwrap();
        for deck in ["first.in", "second.in"] {
            let o = common::run_in(sablier(), d, deck, &[]);
            assert!(o.status.success(), "{name}, {deck}: {}", text(&o));
        }
        let split = std::fs::read(d.join("dump.out")).unwrap();
        if !with_lmp {
            continue;
        }
        let o = common::run_in(common::lmp(), d, "whole.in", &[]);
        assert!(o.status.success(), "lmp {name}: {}", text(&o));
        let whole = std::fs::read(d.join("dump.out")).unwrap();
        assert!(split == whole, "{name}: sablier's run split by a restart differs from lmp's run in one go");
        lmp_whole.push(whole);
    }
    if with_lmp {
        assert!(lmp_whole[0] != lmp_whole[3] && lmp_whole[2] != lmp_whole[0], "the cutoffs made no difference to lmp's run: the test could not see one lost");
        assert!(lmp_whole[0] == lmp_whole[1], "pair_style granular 1.5 and pair_coeff cutoff 1.5 differ in lmp");
    }
}

/// Reads `tests/fixtures/<fixture>/old.restart` (written by its `write.in` with the commit named in the test) with
/// its `read.in`, or that deck with the wall fix renamed, and returns the resumed run's dump and thermo rows.
fn resume_fixture(fixture: &str, version: u32, rename_wall: bool) -> (Vec<u8>, Vec<String>) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fx = root().join("tests/fixtures").join(fixture);
    std::fs::copy(fx.join("old.restart"), dir.join("old.restart")).unwrap();
    let mut deck = std::fs::read_to_string(fx.join("read.in")).unwrap();
    if rename_wall {
        deck = deck.replace("fix w all", "fix w2 all");
    }
    std::fs::write(dir.join("run.in"), deck).unwrap();
    let o = common::run_in(sablier(), dir, "run.in", &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains(&format!("sablier restart format {version}")), "{}", text(&o));
    (std::fs::read(dir.join("dump.out")).unwrap(), common::thermo_rows(&text(&o)))
}

/// The expected dump and thermo rows of a fixture: what the commit that wrote it gave when it read it back.
fn fixture_expectation(fixture: &str) -> (Vec<u8>, Vec<String>) {
    let fx = root().join("tests/fixtures").join(fixture);
    let thermo = std::fs::read_to_string(fx.join("expected.thermo")).unwrap();
    (std::fs::read(fx.join("expected.dump")).unwrap(), thermo.lines().map(str::to_string).collect())
}

/// A restart file of format version 4 (region walls keep their slots per atom, with the full sub-model history;
/// the pair virial was three diagonal components): `tests/fixtures/restart_v4/old.restart`, written by `write.in`
/// with commit 7a58c43 (the last at version 4): three grains in a block's corner, a granular pair model with
/// mindlin_rescale, rolling and twisting history, and a granular region wall with rolling and twisting history.
/// Read and resumed, it must give the dump and thermo rows that commit gave (byte for byte); the same resume with
/// the wall under another ID (no history) must not.
#[test]
fn a_version_4_restart_with_sub_model_wall_history_resumes_as_before() {
    let (dump, thermo) = resume_fixture("restart_v4", 4, false);
    let (want_dump, want_thermo) = fixture_expectation("restart_v4");
    assert!(dump == want_dump, "the resumed run differs from the one commit 7a58c43 gave");
    assert_eq!(thermo, want_thermo);
    assert!(resume_fixture("restart_v4", 4, true).0 != want_dump, "the wall history made no difference: the test could not see it lost");
}

/// A restart file of format version 5 (the pair virial as a whole tensor, before the box's tilt, fix nph/sphere's
/// state and the pair cutoffs were kept): `tests/fixtures/restart_v5/old.restart`, written by `write.in` with commit
/// e6c12b0 (the last at version 5), the same scene as the version 4 fixture with the pressure tensor in thermo.
/// Read and resumed, it must give that commit's dump and thermo rows (byte for byte).
#[test]
fn a_version_5_restart_resumes_as_before() {
    let (dump, thermo) = resume_fixture("restart_v5", 5, false);
    let (want_dump, want_thermo) = fixture_expectation("restart_v5");
    assert!(dump == want_dump, "the resumed run differs from the one commit e6c12b0 gave");
    assert_eq!(thermo, want_thermo);
    assert!(resume_fixture("restart_v5", 5, true).0 != want_dump, "the wall history made no difference: the test could not see it lost");
}
