//! The commands that matter only for parallel LAMMPS, on one process, against lmp: `neighbor ... multi` (its
//! collections change the order of each row's partners, so the force sums), `neigh_modify collection/type` and
//! `collection/interval`, `comm_modify mode multi` with `reduce/multi` and `cutoff/multi` (they change only the
//! ghost atoms, so the run summary's Nghost), `fix balance` (it forces re-neighborings, which change the pair order
//! and the sorts) and `balance` (its statistics lines). Dumps at %.17g and thermo rows byte for byte: sablier
//! performs LAMMPS's operations in LAMMPS's order, so no tolerance is needed.

mod common;

use common::differential::{run_both, Runs, Tolerance};
use common::{lmp, lmp_available, run_in, sablier, text};

/// 216 spheres on a lattice (two types, 40 % of type 2) thrown about (velocity create) in a box closed in z by
/// flat walls and periodic in x and y (`boundary p p f`), or periodic on all sides without walls (`periodic`):
/// 2,000 steps, a sort every 100, every 50th step's state. `extra` goes after the neighbor settings.
fn deck(d2: &str, merge: bool, periodic: bool, newton: &str, neighbor: &str, extra: &str) -> String {
    let (boundary, walls, v) = if periodic {
        ("p p p", "", 40)
    } else {
        ("p p f", "fix g all gravity 1.0 vector 0 0 -1\nfix w all wall/gran granular hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity zplane 0 8\n", 10)
    };
    let merge = if merge { "set type 2 type 1\n" } else { "" };
    format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary {boundary}\nnewton {newton}\ncomm_modify vel yes\n\
         region box block 0 6 0 6 0 8 units box\ncreate_box 2 box\nlattice sc 1.0 origin 0.5 0.5 0.5\n\
         region fill block 0 6 0 6 0 6 units box\ncreate_atoms 1 region fill\nset type 1 type/fraction 2 0.4 1234\n\
         set type 1 diameter 0.95\nset type 2 diameter {d2}\n{merge}pair_style granular\n\
         pair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
         fix 1 all nve/sphere\n{walls}timestep 1e-4\nvelocity all create {v} 777\n{neighbor}\n{extra}\
         atom_modify sort 100 0.0\n\
         dump d all custom 50 dump.out id type x y z vx vy vz omegax omegay omegaz fx fy fz\n\
         dump_modify d format float %.17g sort id\nthermo_style custom step ke press\nthermo_modify format float %.17g\n\
         thermo 100\nrun 2000\n"
    )
}

/// A row of `thermo_style custom step ke press`: an integer step, then numbers.
fn thermo_row(l: &str) -> bool {
    let w: Vec<&str> = l.split_whitespace().collect();
    w.len() == 3 && w[0].parse::<i64>().is_ok() && w[1..].iter().all(|x| x.parse::<f64>().is_ok())
}

/// The run summary's lines of ghost, neighbor and rebuild counts.
fn summary_line(l: &str) -> bool {
    ["Nghost:", "Neighs:", "Total # of neighbors", "Neighbor list builds"].iter().any(|p| l.starts_with(p))
}

/// The thermo rows and the run summary's ghost, neighbor and rebuild counts of a run's screen output.
fn screen_rows(o: &std::process::Output) -> Vec<String> {
    let s = String::from_utf8_lossy(&o.stdout);
    s.lines().filter(|l| thermo_row(l) || summary_line(l)).map(str::to_string).collect()
}

/// sablier's run summary counts are lmp's (when lmp ran), and there are some.
fn same_summary(what: &str, r: &Runs) {
    let lines = |o: &std::process::Output| -> Vec<String> { String::from_utf8_lossy(&o.stdout).lines().filter(|l| summary_line(l)).map(str::to_string).collect() };
    let ours = lines(&r.sablier_output);
    assert_eq!(ours.len(), 4, "{what}: the run summary was not read: {ours:?}");
    if let Some((_, o)) = &r.lmp {
        assert_eq!(ours, lines(o), "{what}: run summary");
    }
}

/// sablier's dump and screen rows are lmp's; returns lmp's dump bytes (None without lmp).
fn same_as_lmp(what: &str, r: &Runs) -> Option<Vec<u8>> {
    r.agree("dump.out", Tolerance::Bytes);
    let (dir, o) = r.lmp.as_ref()?;
    let (ours, theirs) = (screen_rows(&r.sablier_output), screen_rows(o));
    assert!(theirs.iter().any(|l| l.starts_with("Nghost:")), "{what}: lmp's run summary was not read: {theirs:?}");
    assert_eq!(ours, theirs, "{what}: thermo rows or run summary");
    Some(std::fs::read(dir.path().join("dump.out")).unwrap())
}

/// One collection (every atom one type, of two sizes): LAMMPS's multi list visits the same bins in the same order
/// as `bin` (bins of half the one collection's cutoff, the own bin then the upper half stencil by z, y, x), so
/// lmp's dumps with `neighbor 0.3 multi` are its `bin` dumps, and sablier's are both.
#[test]
fn multi_with_one_collection_is_bin() {
    let bin = run_both(&[], &deck("0.8", true, false, "on", "neighbor 0.3 bin", ""), &[]);
    let multi = run_both(&[], &deck("0.8", true, false, "on", "neighbor 0.3 multi\nneigh_modify delay 0", ""), &[]);
    let b = same_as_lmp("bin", &bin);
    let m = same_as_lmp("multi, one collection", &multi);
    assert_eq!(b, m, "lmp's multi with one collection differs from its bin");
}

/// Several collections: a row lists its partners collection by collection (then by bin in that collection's own
/// bins, then by index), and with newton on a pair between collections of different cutoffs is the smaller
/// collection's. lmp's dumps then differ from its `bin` ones (checked, so the comparison sees the order), and
/// sablier's are lmp's: two types of one size (two collections of equal cutoff), of two sizes, collections by
/// interval and by `collection/type`, newton off, a box periodic on all sides (pairs through images).
#[test]
fn multi_with_several_collections_is_lmps_order() {
    let cases = [
        ("two types, one size", deck("0.95", false, false, "on", "neighbor 0.3 multi", "")),
        ("two sizes", deck("0.6", false, false, "on", "neighbor 0.3 multi", "")),
        ("interval", deck("0.6", false, false, "on", "neighbor 0.3 multi\nneigh_modify delay 0 collection/interval 2 0.7 1.0", "")),
        ("one collection by type", deck("0.6", false, false, "on", "neighbor 0.3 multi\nneigh_modify collection/type 1 1*2", "")),
        ("periodic, newton on", deck("0.6", false, true, "on", "neighbor 0.3 multi", "")),
        ("periodic, newton off", deck("0.6", false, true, "off", "neighbor 0.3 multi\nneigh_modify collection/interval 3 0.7 0.9 1.0", "")),
    ];
    for (what, d) in &cases {
        let r = run_both(&[], d, &[]);
        same_as_lmp(what, &r);
    }
    // The same scene with `bin`: lmp's bytes differ from its multi ones.
    let multi = run_both(&[], &cases[0].1, &[]);
    let bin = run_both(&[], &cases[0].1.replace("neighbor 0.3 multi", "neighbor 0.3 bin"), &[]);
    if let (Some(m), Some(b)) = (same_as_lmp("multi", &multi), same_as_lmp("bin", &bin)) {
        assert_ne!(m, b, "two collections gave lmp bin's order: the test would not see multi's");
    }
}

/// `comm_modify mode multi`: each collection sends its ghosts as far as its largest cutoff with any collection
/// (with `reduce/multi` only collections of a cutoff no larger; `cutoff/multi` at least its own), so Nghost
/// changes (211, 197, 189, 487 ghosts for these four) and nothing else.
#[test]
fn comm_mode_multi_changes_only_the_ghosts() {
    let mut dumps = Vec::new();
    for extra in ["", "comm_modify mode multi\n", "comm_modify mode multi reduce/multi\n", "comm_modify mode multi cutoff/multi 1 3.0\n"] {
        let r = run_both(&[], &deck("0.6", false, false, "on", "neighbor 0.3 multi", extra), &[]);
        dumps.push(same_as_lmp(extra, &r));
    }
    assert!(dumps.windows(2).all(|w| w[0] == w[1]), "comm_modify mode multi changed lmp's dumps");
}

/// `fix balance` on one process balances nothing, but LAMMPS re-neighbors every Nfreq steps for it: lmp's dumps
/// change (checked), sablier's follow, with lmp's count of builds; Nfreq 0 forces none. Also under `multi`.
#[test]
fn fix_balance_forces_lmps_reneighborings() {
    let plain = run_both(&[], &deck("0.6", false, false, "on", "neighbor 0.3 bin", ""), &[]);
    let p = same_as_lmp("no fix balance", &plain);
    let every = run_both(&[], &deck("0.6", false, false, "on", "neighbor 0.3 bin", "fix 0 all balance 100 1.0 shift xy 5 1.1\n"), &[]);
    let e = same_as_lmp("fix balance 100", &every);
    let never = run_both(&[], &deck("0.6", false, false, "on", "neighbor 0.3 bin", "fix 0 all balance 0 1.1 shift xyz 5 1.1\n"), &[]);
    let n = same_as_lmp("fix balance 0", &never);
    let multi = run_both(&[], &deck("0.6", false, false, "on", "neighbor 0.3 multi", "fix bal all balance 37 1.1 shift z 20 1.01\n"), &[]);
    same_as_lmp("fix balance 37 with multi", &multi);
    if p.is_some() {
        assert_ne!(p, e, "fix balance 100 left lmp's dumps alone: the test would not see its re-neighborings");
        assert_eq!(p, n, "fix balance 0 changed lmp's dumps");
    }
}

/// The lines a user sees from `balance` on one process, lmp's but for the elapsed time: nothing under the
/// threshold (the imbalance of one process is 1), LAMMPS's statistics at or above it (one shift pass, no cut),
/// and for an empty box the warning about the communication cutoff too.
#[test]
fn balance_prints_lmps_statistics() {
    let head = "units lj\natom_style sphere\nboundary p p f\nregion box block 0 4 0 4 0 4 units box\ncreate_box 1 box\n";
    let atoms = "comm_modify vel yes\nlattice sc 1.0 origin 0.5 0.5 0.5\ncreate_atoms 1 box\npair_style granular\n\
                 pair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n";
    let lines = |o: &std::process::Output| -> Vec<String> {
        let s = String::from_utf8_lossy(&o.stdout);
        let keep = ["Balancing", " rebalancing", "  iteration", "  initial/final", "  x cuts", "  y cuts", "  z cuts", "WARNING"];
        // lmp's warnings end with their source location, sablier's do not; the time is each program's own.
        let plain = |l: &str| if l.starts_with(" rebalancing time:") { " rebalancing time".to_string() } else { l.split(" (src/").next().unwrap_or(l).to_string() };
        s.lines().filter(|l| keep.iter().any(|k| l.starts_with(k))).map(plain).collect()
    };
    for (body, n) in [
        (format!("{atoms}balance 1.1 shift xyz 20 1.1\n"), 1),
        (format!("{atoms}balance 1.0 shift xyz 20 1.1\nbalance 1.0 x uniform y uniform\n"), 16),
        (format!("{atoms}balance 1.0 shift xyz 20 1.1\nrun 0\n"), 8),
        ("balance 1.0 shift xz 5 1.0\n".to_string(), 9),
    ] {
        let r = run_both(&[], &format!("{head}{body}"), &[]);
        let ours = lines(&r.sablier_output);
        assert_eq!(ours.len(), n, "{body}: {ours:?}");
        if let Some((_, o)) = &r.lmp {
            assert_eq!(ours, lines(o), "{body}");
        }
    }
}

/// The refusals, in LAMMPS's words, checked against lmp's: sablier's error message is lmp's ERROR line without
/// the source location.
#[test]
fn refusals_are_lmps() {
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4 units box\ncreate_box 2 box\n";
    let cases = [
        ("balance 1.0 shift xyz 5 1.1\n", "Balance command before simulation box is defined"),
        ("BOX balance 1.0 shift xx 5 1.1\n", "Balance shift string is invalid"),
        ("BOX balance 1.0 shift xyz 0 1.1\n", "Illegal balance command"),
        ("BOX balance 1.0 y 0.5\n", "Illegal (fix) balance command"),
        ("BOX balance 1.0 rcb\n", "Balance rcb cannot be used with comm_style brick"),
        ("BOX fix b all balance 10 1.0 shift xyy 5 1.1\n", "Fix balance shift string is invalid"),
        ("BOX fix b all balance 10 1.0 shift xy 5 0.9\n", "Illegal fix balance command"),
        ("BOX fix b all balance 10 1.0 rcb\n", "Fix balance rcb cannot be used with comm_style brick"),
        ("comm_style cube\n", "Illegal comm_style command"),
        ("comm_modify mode multi\n", "Cannot use comm mode 'multi' without 'multi' style neighbor lists"),
        ("neighbor 0.3 multi\ncomm_modify reduce/multi\n", "Use reduce/multi in mode multi only"),
        ("neighbor 0.3 multi\ncomm_modify mode multi cutoff 2.0\n", "Use cutoff/multi keyword to set cutoff in multi mode"),
        ("neighbor 0.3 multi\ncomm_modify mode multi cutoff/multi 1 2.0\n", "Cannot set cutoff/multi before simulation box is defined"),
        ("neigh_modify collection/interval 2 1 2\n", "Cannot use collection/interval command without multi setting"),
        ("neighbor 0.3 multi\nneigh_modify collection/interval 2 2 1\n", "Nonsequential interval cutoffs in collection/interval setting"),
        ("neighbor 0.3 multi\nBOX neigh_modify collection/type 2 1 1\n", "Type specified more than once in collection/type commnd"),
        ("neighbor 0.3 multi\nBOX neigh_modify collection/type 1 1\n", "Type missing in collection/type commnd"),
    ];
    for (body, msg) in cases {
        let d = if body.contains("BOX ") { body.replacen("BOX ", head, 1) } else { format!("units lj\n{body}") };
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), &d).unwrap();
        let o = run_in(sablier(), dir.path(), "in.deck", &[]);
        assert!(!o.status.success() && text(&o).contains(&format!("ERROR: {msg}\n")), "{d}\nsablier: {}", text(&o));
        if lmp_available() {
            let l = run_in(lmp(), dir.path(), "in.deck", &[]);
            assert!(text(&l).contains(&format!("ERROR: {msg} (")), "{d}\nlmp: {}", text(&l));
        }
    }
}

/// What sablier does not reproduce is a located error naming it.
#[test]
fn what_is_missing_is_named() {
    for (body, word) in [
        ("neighbor 0.3 multi/old\n", "neighbor style multi/old"),
        ("comm_style tiled\n", "comm_style tiled"),
        ("region box block 0 4 0 4 0 4\ncreate_box 1 box\nbalance 1.0 shift x 5 1.1 weight time 1.0\n", "balance keyword weight"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), format!("units lj\natom_style sphere\n{body}")).unwrap();
        let o = run_in(sablier(), dir.path(), "in.deck", &[]);
        let t = text(&o);
        assert!(!o.status.success() && t.contains(word) && t.contains("in.deck:"), "{body}: {t}");
    }
}

/// LAMMPS's multi example deck `name` as shipped but for `edits` (a line starting with the first word is replaced
/// by the second text, empty: dropped) and its run made `run {steps}`, with a dump of every atom at %.17g every 100
/// steps and thermo at %.17g; with its data file when it reads one. `None` without the examples installed.
fn multi_example(name: &str, steps: u32, edits: &[(&str, &str)]) -> Option<(String, Vec<(String, String)>)> {
    let dir = std::path::Path::new("/usr/share/lammps/examples/multi");
    let Ok(text) = std::fs::read_to_string(dir.join(name)) else {
        assert!(std::env::var_os("SABLIER_REQUIRE_LMP").is_none(), "examples/multi/{name} is missing: install lammps-examples");
        eprintln!("note: examples/multi/{name} is not installed, skipped");
        return None;
    };
    let mut deck = String::new();
    let mut files = Vec::new();
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let first = words.first().copied().unwrap_or("");
        if let Some((_, by)) = edits.iter().find(|(w, _)| line.starts_with(w)) {
            deck.push_str(by);
        } else if first == "run" {
            deck.push_str("dump cmp all custom 100 dump.out id x y z vx vy vz omegaz fx fy\ndump_modify cmp format float %.17g sort id\n");
            deck.push_str(&format!("run {steps}\n"));
        } else {
            deck.push_str(line);
            deck.push('\n');
            if first == "thermo_style" {
                deck.push_str("thermo_modify format float %.17g\n");
            }
            if first == "read_data" {
                let data = std::fs::read_to_string(dir.join(words[1])).unwrap();
                files.push((words[1].to_string(), data));
            }
        }
    }
    Some((deck, files))
}

/// examples/multi/in.powerlaw (10,000 disks of diameters 1 to 164 in a 2-D periodic box made triclinic and sheared
/// by fix deform xy, six collections by interval, comm mode multi with reduce/multi), its 1000 steps cut to 400
/// (one re-neighboring, at step 400 in both): every atom at every 100th step and the thermo rows (temp, press, pxy)
/// are lmp's bytes. This pins the tilted box's rule (`npair_half_size_multi_newton_tri`: a partner of equal cutoff
/// is i's when above it by y, x) and the bins where owned atoms and ghosts share a bin across the tilted faces
/// (owned first, ghosts in the order borders made them). The whole run as shipped is byte-identical too, measured
/// by hand (4 re-neighborings).
#[test]
fn powerlaw_example_is_lmps() {
    let Some((deck, files)) = multi_example("in.powerlaw", 400, &[]) else { return };
    let files: Vec<(&str, &str)> = files.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    let r = run_both(&files, &deck, &[]);
    let snaps = r.agree("dump.out", Tolerance::Bytes);
    assert_eq!(snaps.len(), 5, "dumps at 0, 100, ..., 400");
    common::differential::assert_same_thermo(&r, 6);
    same_summary("in.powerlaw", &r);
}

/// examples/multi/in.granular (small and big disks, two collections by interval, a 2-D triclinic box sheared by fix
/// deform xy) with its `fix nph/sphere` replaced by `fix nve/sphere` (the barostat is not what this test is about),
/// 2000 steps cut to 600 (15 re-neighborings): lmp's bytes at every 100th step and its thermo rows.
#[test]
fn granular_example_without_its_barostat_is_lmps() {
    let Some((deck, files)) = multi_example("in.granular", 600, &[("fix             1 all nph/sphere", "fix 1 all nve/sphere\n")]) else { return };
    assert!(deck.contains("fix 1 all nve/sphere") && !deck.contains("nph"), "the example changed: {deck}");
    let files: Vec<(&str, &str)> = files.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    let r = run_both(&files, &deck, &[]);
    let snaps = r.agree("dump.out", Tolerance::Bytes);
    assert_eq!(snaps.len(), 7);
    common::differential::assert_same_thermo(&r, 8);
    same_summary("in.granular with nve/sphere", &r);
}

/// A 3-D bidisperse box (diameters 0.5 and 1.1 by type), tilted (change_box triclinic, sheared by fix deform xy and
/// yz), with `neighbor multi` and collections by type (`collection/type 2 1 2`: one each) or by interval, newton on
/// (`npair_half_size_multi_newton_tri` in 3-D: above by z, y, x) and off: lmp's bytes at every 50th step of 600.
#[test]
fn multi_in_a_tilted_3d_box_is_lmps() {
    let deck = |newton: &str, collections: &str| {
        format!(
            "units lj\natom_style sphere\natom_modify map array\nboundary p p p\nnewton {newton}\ncomm_modify vel yes\n\
             region box block 0 7 0 7 0 7 units box\ncreate_box 2 box\nchange_box all triclinic\n\
             lattice sc 1.0 origin 0.5 0.5 0.5\ncreate_atoms 1 box\nset type 1 type/fraction 2 0.3 4321\n\
             set type 1 diameter 0.5\nset type 2 diameter 1.1\npair_style granular\n\
             pair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
             fix 1 all nve/sphere\nfix 2 all deform 1 xy erate 0.05 yz erate -0.03 remap x\ntimestep 1e-4\n\
             velocity all create 30 777\nneighbor 0.2 multi\nneigh_modify delay 0 {collections}\natom_modify sort 100 0.0\n\
             dump d all custom 50 dump.out id type x y z vx vy vz omegax omegay omegaz fx fy fz\n\
             dump_modify d format float %.17g sort id\nthermo_style custom step ke press pxy\nthermo_modify format float %.17g\n\
             thermo 100\nrun 600\n"
        )
    };
    for (newton, c) in [("on", "collection/type 2 1 2"), ("on", "collection/interval 2 0.6 1.2"), ("off", "collection/type 2 1 2")] {
        let r = run_both(&[], &deck(newton, c), &[]);
        same_as_lmp(&format!("newton {newton}, {c}"), &r);
    }
}

/// A polydisperse 3-D box: small grains of three diameters (0.35, 0.55, 0.8) on a lattice, three grains of diameter
/// 3.6 in holes cut for them, thrown about under gravity between flat walls in z (periodic in x, y). Ten to one in
/// size: LAMMPS's bins of the big grains' collection are 4 per axis, while sablier's pair search for it has 2 cells
/// per axis (its pairs through the periodic faces come from wrapping both ways). Collections by interval with comm
/// mode multi (`reduce/multi`), by type with newton off: lmp's bytes at every 100th step of 2,000 (52
/// re-neighborings), its thermo rows and its run summary (Nghost follows each collection's ghost cutoff). lmp's
/// dumps with `bin` differ (checked), so the comparison sees multi's order.
#[test]
fn polydisperse_multi_is_lmps() {
    let deck = |newton: &str, neighbor: &str| {
        format!(
            "units lj\natom_style sphere\natom_modify map array\nboundary p p f\nnewton {newton}\ncomm_modify vel yes\n\
             region box block 0 8 0 8 0 9 units box\ncreate_box 4 box\nlattice sc 1.0 origin 0.5 0.5 0.5\n\
             region fill block 0 8 0 8 0 8 units box\ncreate_atoms 1 region fill\n\
             region s1 sphere 2 2 2 2.1 units box\nregion s2 sphere 6 5 5.5 2.1 units box\nregion s3 sphere 1.5 6.5 6 2.1 units box\n\
             delete_atoms region s1\ndelete_atoms region s2\ndelete_atoms region s3\n\
             create_atoms 4 single 2 2 2 units box\ncreate_atoms 4 single 6 5 5.5 units box\ncreate_atoms 4 single 1.5 6.5 6 units box\n\
             set type 1 type/fraction 2 0.35 1234\nset type 1 type/fraction 3 0.4 4321\n\
             set type 1 diameter 0.35\nset type 2 diameter 0.55\nset type 3 diameter 0.8\nset type 4 diameter 3.6\n\
             pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
             fix 1 all nve/sphere\nfix g all gravity 1.0 vector 0 0 -1\n\
             fix w all wall/gran granular hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity zplane 0 9\n\
             timestep 1e-4\nvelocity all create 20 777\n{neighbor}\natom_modify sort 100 0.0\n\
             dump d all custom 100 dump.out id type x y z vx vy vz omegax omegay omegaz fx fy fz\n\
             dump_modify d format float %.17g sort id\nthermo_style custom step ke press\nthermo_modify format float %.17g\n\
             thermo 200\nrun 2000\n"
        )
    };
    let interval = "neighbor 0.3 multi\nneigh_modify delay 0 collection/interval 3 0.6 1.0 4.0\ncomm_modify mode multi reduce/multi";
    let r = run_both(&[], &deck("on", interval), &[]);
    let multi = same_as_lmp("collections by interval, comm mode multi", &r);
    let r = run_both(&[], &deck("off", "neighbor 0.3 multi\nneigh_modify delay 0 collection/type 3 1*2 3 4"), &[]);
    same_as_lmp("collections by type, newton off", &r);
    let r = run_both(&[], &deck("on", "neighbor 0.3 bin\nneigh_modify delay 0"), &[]);
    let bin = same_as_lmp("bin", &r);
    if multi.is_some() {
        assert_ne!(multi, bin, "lmp's multi and bin dumps agree: the test would not see multi's order");
    }
}
