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

/// The thermo rows and the run summary's ghost, neighbor and rebuild counts of a run's screen output.
fn screen_rows(o: &std::process::Output) -> Vec<String> {
    let s = String::from_utf8_lossy(&o.stdout);
    s.lines()
        .filter(|l| thermo_row(l) || ["Nghost:", "Neighs:", "Total # of neighbors", "Neighbor list builds"].iter().any(|p| l.starts_with(p)))
        .map(str::to_string)
        .collect()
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
