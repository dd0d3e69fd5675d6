//! Variable styles and script commands of researchers' decks, against the real `lmp` (LAMMPS 29Sep2021): file,
//! atomfile, universe, uloop (with pad), world, getenv and format variables with `next` and `delete`,
//! `reset_timestep`, `run_style verlet`, `quit N`, and LAMMPS's refusals of the forms it does not take.
//! Printed lines, thermo rows and dumps must be the same bytes; the universe counter file the same content.
//! When `lmp` is not on PATH the comparisons are skipped, unless SABLIER_REQUIRE_LMP is set.

mod common;

use common::differential::run_both;

/// The lines a deck printed itself: screen text without the banner, LAMMPS's OpenMP note, sablier's engine line
/// and the wall time (which differ between the programs and between runs).
fn printed(screen: &str) -> Vec<String> {
    let noise = ["LAMMPS (", "OMP_NUM_THREADS", "  using 1 OpenMP", "  sablier ", "Total wall time"];
    screen.lines().filter(|l| !noise.iter().any(|n| l.starts_with(n))).map(String::from).collect()
}

fn screen(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A value file with comments, blank lines and a second word (LAMMPS keeps only the first).
const VALUES: &str = "# values\n1.5  extra\n\n  2.5 # c\n3.5\n";

const STYLES: &str = r#"
variable f file vals.txt
variable u universe a b c
variable l uloop 3 pad
variable w world only
variable h getenv SABLIER_TEST_GETENV
variable nope getenv SABLIER_TEST_UNSET_VARIABLE
variable x equal 2.0/3
variable fx format x %10.4f
variable fy format x "v=%.3e!"
print "f=$f u=$u l=$l w=$w h=$h nope=[${nope}] fx=[${fx}] fy=${fy}"
variable y equal v_fx*2+v_f
print "y=$y"
label a
print "loop f=$f"
next f
jump SELF a
print "after f"
label b
print "u=$u l=$l"
next u l
jump SELF b
print "end"
variable f delete
variable f file vals.txt
print "f again $f"
variable p loop 9 10 pad
print "p=$p"
"#;

/// Each style's value, `next` through a file to its end (the `jump` after the exhausting `next` is skipped), the
/// universe values one process hands itself with LAMMPS's "Increment via next" lines, a deleted file variable
/// read again from its start, and the counter file LAMMPS leaves (the next free index, 4).
#[test]
fn variable_styles_print_as_lmp_does() {
    std::env::set_var("SABLIER_TEST_GETENV", "from-env");
    let runs = run_both(&[("vals.txt", VALUES)], STYLES, &[]);
    let ours = printed(&screen(&runs.sablier_output));
    assert!(ours.iter().any(|l| l == "f=1.5 u=a l=1 w=only h=from-env nope=[] fx=[    0.6667] fy=v=6.667e-01!"), "{ours:#?}");
    assert!(ours.iter().any(|l| l == "Increment via next: value 4 on partition 0"), "{ours:#?}");
    let counter = |d: &std::path::Path| std::fs::read_to_string(d.join("tmp.lammps.variable")).unwrap();
    assert_eq!(counter(runs.sablier.path()), "4\n");
    if let Some((dir, o)) = &runs.lmp {
        assert_eq!(ours, printed(&screen(o)));
        assert_eq!(counter(runs.sablier.path()), counter(dir.path()));
    }
}

/// Per-atom values from an atomfile (IDs in any order, atoms not listed at 0) read by an atom-style variable and
/// a reduce, advanced with `next` to a second snapshot; the thermo rows are lmp's.
#[test]
fn atomfile_values_reach_formulas_and_next_reads_the_next_snapshot() {
    let file = "# snapshot 1\n3\n1 0.5\n3 1.5 \n2 -2\n\n2\n2 7\n3 8\n";
    let deck = r#"
units lj
atom_style sphere
atom_modify map array
region b block 0 4 0 4 0 4
create_box 1 b
create_atoms 1 single 1 1 1
create_atoms 1 single 2 2 2
create_atoms 1 single 3 3 3
create_atoms 1 single 3 1 3
variable a atomfile af.txt
variable s atom v_a*2+x
compute r all reduce sum v_a v_s
compute m all reduce max v_a
thermo_style custom step c_r[1] c_r[2] c_m
thermo_modify format float %.17g
run 0
next a
run 0
next a
print "exhausted"
"#;
    let runs = run_both(&[("af.txt", file)], deck, &[]);
    let rows = |t: &str| t.lines().filter(|l| l.trim_start().starts_with("0 ")).map(String::from).collect::<Vec<_>>();
    let ours = rows(&screen(&runs.sablier_output));
    assert_eq!(ours.len(), 2, "{ours:?}");
    assert!(ours[1].contains("3.75") && ours[1].contains("9.75"), "second snapshot (7 + 8) / 4 atoms: {ours:?}");
    assert!(screen(&runs.sablier_output).contains("exhausted"));
    if let Some((_, o)) = &runs.lmp {
        assert_eq!(ours, rows(&screen(o)));
    }
}

/// Two spheres in contact (tests/decks/script/two_spheres.in), dumped every 5 steps over three runs: `reset_timestep 10` at step 10 (the dump at 10
/// is not written again, LAMMPS's `last_dump`), then `reset_timestep 3` (next dumps at 5 and 10, the elapsed
/// time going on from 0.02); `quit 3` ends the deck with status 3 and no wall-time line.
#[test]
fn reset_timestep_and_quit_as_lmp() {
    let deck = r#"
variable v equal 0.1
include two_spheres.in
thermo 5
thermo_style custom step time atoms ke
thermo_modify format float %.17g
dump d all custom 5 d.txt id x y vx fx omegaz
dump_modify d format float %.17g
run_style verlet
run 10
reset_timestep 10
run 10
reset_timestep 3
run 10
variable q equal step
print "step $q"
quit 3
print "not here"
"#;
    let run = |cmd: std::process::Command| {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("in.deck"), deck).unwrap();
        std::fs::copy(common::root().join("tests/decks/script/two_spheres.in"), dir.path().join("two_spheres.in")).unwrap();
        let o = common::run_in(cmd, dir.path(), "in.deck", &[]);
        (dir, o)
    };
    let (ours_dir, ours) = run(common::sablier());
    assert_eq!(ours.status.code(), Some(3), "{}", common::text(&ours));
    let t = screen(&ours);
    assert!(t.contains("step 13") && !t.contains("not here") && !t.contains("Total wall time"), "{t}");
    let dump = std::fs::read_to_string(ours_dir.path().join("d.txt")).unwrap();
    let steps: Vec<&str> = dump.lines().collect::<Vec<_>>().windows(2).filter(|w| w[0] == "ITEM: TIMESTEP").map(|w| w[1]).collect();
    assert_eq!(steps, ["0", "5", "10", "15", "20", "5", "10"]);
    if common::lmp_available() {
        let (lmp_dir, theirs) = run(common::lmp());
        assert_eq!(theirs.status.code(), Some(3));
        assert_eq!(dump, std::fs::read_to_string(lmp_dir.path().join("d.txt")).unwrap(), "dumps differ");
        let rows = |t: &str| t.lines().filter(|l| l.split_whitespace().count() == 4 && l.split_whitespace().all(|w| w.parse::<f64>().is_ok())).map(String::from).collect::<Vec<_>>();
        assert_eq!(rows(&t), rows(&screen(&theirs)));
    }
}

/// LAMMPS's own refusals, word for word: a world variable whose count is not the partition count, uloop counts
/// that disagree, a format without a float conversion, `timer` (a later LAMMPS's style), `next` of a world
/// variable, an atomfile without an atom map, reset_timestep under fix pour, quit with two words.
#[test]
fn refused_like_lmp() {
    let head = "units lj\natom_style sphere\nregion b block 0 4 0 4 0 4\ncreate_box 1 b\n";
    common::assert_refused_like_lmp(
        head,
        &[
            ("variable w world a b\n", "World variable count doesn't match # of partitions"),
            ("variable u universe a b\nvariable l uloop 3\n", "All universe/uloop variables must have same # of values"),
            ("variable x equal 1\nvariable f format x %d\n", "Incorrect conversion in format string"),
            ("variable t timer\n", "Illegal variable command"),
            ("variable w world a\nnext w\n", "Invalid variable style with next command"),
            ("variable a atomfile bad.in\n", "Cannot use atomfile-style variable unless an atom map exists"),
            ("run_style foo\n", "Illegal integrate style"),
            ("reset_timestep -1\n", "Timestep must be >= 0"),
            ("region p block 0 4 0 4 3 4\nfix g all gravity 1 vector 0 0 -1\nfix p all pour 1 1 1 region p\nreset_timestep 5\n", "Cannot reset timestep with a time-dependent fix defined"),
            ("quit 1 2\n", "Illegal quit command"),
        ],
    );
}

/// A `next` that leaves out a universe variable: LAMMPS's `universe_one` error, whose text lmp loses in its
/// MPI_Abort (its screen buffer is never flushed), so only sablier's words can be checked.
#[test]
fn next_must_list_every_universe_variable() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.in"), "variable u universe a b\nvariable l uloop 2\nnext u\n").unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "bad.in", &[]);
    let t = common::text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("Next command must list all universe and uloop variables") && t.contains("bad.in:3:"), "{t}");
}

/// What sablier does not implement is a located error naming the word, never silence: python and vector
/// variables (both LAMMPS 29Sep2021 styles) and run_style respa.
#[test]
fn unsupported_forms_are_located() {
    let dir = tempfile::tempdir().unwrap();
    for (body, word) in [("variable p python f\n", "Variable style python"), ("variable v vector c_thermo_press*2\n", "Variable style vector"), ("region b block 0 4 0 4 0 4\ncreate_box 1 b\nrun_style respa 2 2\n", "run_style respa")] {
        std::fs::write(dir.path().join("bad.in"), format!("units lj\natom_style sphere\n{body}")).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "bad.in", &[]);
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{t}");
        assert!(t.contains(&format!("{word} (not supported by sablier)")) && t.contains("bad.in:"), "{t}");
    }
}
