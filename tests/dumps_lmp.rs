//! `dump atom`, `dump xyz` and `dump custom` (every column sablier stores), their `dump_modify` settings,
//! `write_dump` and gzipped dumps, against lmp (29Sep2021) byte for byte: 108 spheres of two sizes, thrown at
//! temperature 2.5 onto a granular floor in a box periodic across, so atoms cross the periodic sides (image counts
//! change) and fall; 800 steps in two runs. Gzipped files are compared after decompressing (the gzip framing is
//! the compressor's, the text inside is the dump). Then `sablier check` on the same deck: its plan names every
//! dump, compute and fix with what it computes and how often, and `--json` gives the same lines. Last, the
//! `dump_modify` keywords sablier does not implement stop the deck with a located error.

mod common;

use std::io::Read;
use std::path::Path;

use common::differential::{run_both, Runs};

/// The scene both decks share (lines 1-21).
const SCENE: &str = "units lj
atom_style sphere
boundary p p fm
comm_modify vel yes
region box block 0 6 0 6 0 12 units box
create_box 2 box
lattice sc 1.0
region fill block 0 5.5 0 5.5 1 3.5
create_atoms 1 region fill
set type 1 diameter 0.9
set group all type/fraction 2 0.3 4242
set type 2 diameter 0.7
pair_style gran/hooke/history 2e5 NULL 5.7 NULL 0.5 1
pair_coeff * *
fix 1 all nve/sphere
fix g all gravity 10.0 vector 0 0 -1
fix w all wall/gran hooke/history 2e5 NULL 5.7 NULL 0.5 1 zplane 0 NULL
timestep 1e-3
velocity all create 2.5 777
group t1 type 1
variable hi atom vz>0
";

/// The styles and columns: `dump atom` as default (scaled) and with `scale no image yes`, `dump xyz` with type
/// numbers and with element names, `dump custom` of every per-atom attribute and of the unwrapped scaled
/// coordinates at %.17g (where LAMMPS's biased image sum shows in the last digits), `write_dump` between runs.
const STYLES: &str = "compute ke all ke/atom
dump a all atom 100 a.txt
dump ai all atom 100 ai.txt
dump_modify ai scale no image yes sort id
dump x all xyz 100 x.xyz
dump xe t1 xyz 150 xe.xyz
dump_modify xe element Fe Cu
dump c all custom 100 c.txt id type element x y z xs ys zs xu yu zu ix iy iz vx vy vz fx fy fz &
  omegax omegay omegaz tqx tqy tqz radius diameter mass c_ke v_hi
dump_modify c element Fe Cu sort id
dump cu all custom 100 cu.txt id proc procp1 xsu ysu zsu xu yu zu xs ix iy
dump_modify cu format float %.17g sort id
run 400
write_dump t1 custom w.txt id type x y z modify sort id format line \"%d %d %.10g %.10g %.10g\"
write_dump all atom wa.txt modify scale no image yes
write_dump all xyz w.xyz modify element Fe Cu
run 400
";

/// The `dump_modify` settings: `region`, thresholds on numbers, on `LAST` (with `|^`, `!=`, `==`), sorting by a column
/// up and down, `every v_name` with `first yes`, `pad` and `header no`, `units`, `time`, `delay`, `format`
/// (`float`, `int`, one column, `line`), a period changed between runs, `append yes` onto a file an earlier dump
/// wrote, and gzipped single, per-step and `write_dump` files.
const MODIFY: &str = "compute ke all ke/atom
variable nx equal 100*(1+floor(step/100))+50
dump t all custom 50 t.txt id x vz c_ke
dump_modify t thresh vz > 0 thresh c_ke < 3 sort 3 format float %.17g
dump l all custom 50 l.txt id vz v_hi
dump_modify l thresh v_hi |^ LAST thresh type == 2 sort -1
dump i all custom 50 i.txt id ix iy
dump_modify i thresh ix != LAST thresh iy == LAST
region low block INF INF INF INF INF 1.5 units box
dump r all custom 50 r.txt id z vz
dump_modify r region low thresh vz < 0 sort id
dump v all custom 100 v.*.txt id type x
dump_modify v every v_nx first yes pad 6 header no
dump u all custom 100 u.txt id y
dump_modify u units yes time yes delay 200 sort -2
dump f all custom 100 f.txt id type ix x vx
dump_modify f format int %5d format 4 %.3e header no
dump fl all custom 100 fl.txt id type x vx
dump_modify fl format line \"%3d %d %.6f %12.4e\" sort id
dump z all custom 100 z.txt.gz id type z
dump_modify z sort id
dump g all custom 100 g.*.gz id type x
dump_modify g units yes time yes
run 400
dump_modify f every 150
undump u
dump u2 all custom 100 u.txt id z
dump_modify u2 append yes units yes sort id
write_dump all custom w.txt.gz id type vx modify sort -3
run 400
";

/// The serial forms of LAMMPS's parallel-output keywords and `pbc`: `pbc yes` on custom and atom dumps every 10
/// steps (atoms cross the periodic sides between re-neighborings, so wrapping changes x and the image counts), a
/// `%` file name with `fileper` and with `nfile` (one processor: one file, `%` -> 0), `maxfiles` keeping the last
/// files of per-step dumps, `buffer`, `label` of a dump local and `refresh` of a compute without a refresh.
const PARALLEL_AND_PBC: &str = "compute ke all ke/atom
compute pl all pair/local dist
dump p all custom 10 p.txt id x y z ix iy iz vx
dump_modify p pbc yes sort id format float %.17g
dump u all custom 10 u.txt id x y z ix iy iz
dump_modify u sort id format float %.17g
dump pa all atom 50 pa.txt
dump_modify pa pbc yes scale no image yes sort id
dump q all custom 100 q.%.txt id x y
dump_modify q fileper 4 buffer yes sort id
dump n all custom 100 n%.*.txt id x
dump_modify n nfile 3 maxfiles 2 sort id
dump m all custom 50 m.*.txt id z
dump_modify m maxfiles 3 buffer no sort id
dump loc all local 100 loc.txt index c_pl
dump_modify loc label PAIRS
dump r all custom 100 r.txt id c_ke
dump_modify r refresh c_ke sort id
run 400
";

fn deck(body: &str) -> String {
    format!("{SCENE}{body}")
}

/// The text of a gzipped file (`zcat`).
fn gunzip(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(bytes.get(..2), Some(&[0x1f, 0x8b][..]), "{} is not gzip", path.display());
    let mut text = String::new();
    flate2::read::MultiGzDecoder::new(&bytes[..]).read_to_string(&mut text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text
}

/// sablier's gzipped `name` holds lmp's text, byte for byte once decompressed; returns sablier's text.
fn same_gz_text(runs: &Runs, name: &str) -> String {
    let ours = gunzip(&runs.sablier.path().join(name));
    if let Some((dir, _)) = &runs.lmp {
        let theirs = gunzip(&dir.path().join(name));
        if let Some((k, (a, b))) = ours.lines().zip(theirs.lines()).enumerate().find(|(_, (a, b))| a != b) {
            panic!("{name}: line {} differs\nsablier: {a}\nlmp:     {b}", k + 1);
        }
        assert_eq!(ours, theirs, "{name}: the lines agree but the text differs");
    }
    ours
}

/// The files of a run folder other than the deck, sorted: both programs must write the same set.
fn written(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).filter(|n| n != "in.deck").collect();
    v.sort();
    v
}

fn same_files(runs: &Runs) -> Vec<String> {
    let ours = written(runs.sablier.path());
    if let Some((dir, _)) = &runs.lmp {
        assert_eq!(ours, written(dir.path()), "files written (sablier, lmp)");
    }
    ours
}

/// The atom counts of a dump's snapshots (`ITEM: NUMBER OF ATOMS`).
fn counts(text: &str) -> Vec<usize> {
    let l: Vec<&str> = text.lines().collect();
    l.iter().enumerate().filter(|(_, s)| s.starts_with("ITEM: NUMBER OF")).map(|(k, _)| l[k + 1].parse().unwrap()).collect()
}

#[test]
fn styles_and_columns_are_lmp_bytes() {
    let runs = run_both(&[], &deck(STYLES), &[]);
    assert_eq!(same_files(&runs), ["a.txt", "ai.txt", "c.txt", "cu.txt", "w.txt", "w.xyz", "wa.txt", "x.xyz", "xe.xyz"]);
    for f in ["a.txt", "ai.txt", "x.xyz", "xe.xyz", "cu.txt", "w.txt", "wa.txt", "w.xyz"] {
        runs.same_text(f);
    }
    let c = runs.same_text("c.txt");
    // Steps 0..800 by 100, each with its 108 atoms; the bytes are only worth comparing if atoms crossed the
    // periodic sides (non-zero ix or iy, so xu differs from x) and the element names are there.
    assert_eq!(counts(&c), vec![108; 9]);
    let crossed = c.lines().filter(|l| l.split(' ').count() == 32).filter(|l| {
        let w: Vec<&str> = l.split(' ').collect();
        w[12] != "0" || w[13] != "0"
    });
    assert!(crossed.count() > 50, "too few atoms crossed a periodic side:\n{c}");
    assert!(c.contains(" Fe ") && c.contains(" Cu "));
    // The unwrapped scaled coordinates differ from the wrapped ones in their last digits even without an image
    // count: LAMMPS adds the fraction to the biased count (512) first. Bytes equal to lmp's show we do the same.
    let cu = runs.same_text("cu.txt");
    assert!(cu.lines().any(|l| l.starts_with("2 0 1 0.16666666666662877 ")), "{}", &cu[..600]);
}

#[test]
fn dump_modify_settings_are_lmp_bytes() {
    let runs = run_both(&[], &deck(MODIFY), &[]);
    let files = same_files(&runs);
    // `every v_nx`: 0 (first yes), then the variable's steps 150, 250, ...; the second run's setup evaluates it
    // again at step 400 (giving 550: no file at 450), as LAMMPS's `Output::setup` does.
    let v: Vec<&String> = files.iter().filter(|f| f.starts_with("v.")).collect();
    assert_eq!(v, ["v.000000.txt", "v.000150.txt", "v.000250.txt", "v.000350.txt", "v.000550.txt", "v.000650.txt", "v.000750.txt"]);
    for f in &files {
        if f.ends_with(".gz") {
            same_gz_text(&runs, f);
        } else {
            runs.same_text(f);
        }
    }
    let read = |f: &str| std::fs::read_to_string(runs.sablier.path().join(f)).unwrap();
    // Thresholds that choose some atoms and not others, differently from one snapshot to the next.
    for f in ["t.txt", "l.txt", "i.txt", "r.txt"] {
        let n = counts(&read(f));
        assert_eq!(n.len(), 17, "{f}: a snapshot every 50 steps");
        assert!(n.iter().any(|&k| k > 0) && n.iter().all(|&k| k < 108) && n.iter().any(|&k| k != n[1]), "{f}: {n:?}");
    }
    // `delay 200`: u.txt's first snapshot is step 200, then 300 and 400; the appended u2 adds 400 (it writes at
    // the setup of its first run) to 800 after its own UNITS item.
    let u = read("u.txt");
    assert!(u.starts_with("ITEM: UNITS\nlj\nITEM: TIME\n0.2\nITEM: TIMESTEP\n200\n"), "{}", &u[..200]);
    assert_eq!(u.matches("ITEM: UNITS").count(), 2);
    assert_eq!(counts(&u).len(), 3 + 5);
    // `header no`: rows only; `every 150` from the second run on: 0..400 by 100, then 450, 600, 750.
    assert_eq!(read("f.txt").lines().count(), 108 * (5 + 3));
    assert_eq!(counts(&same_gz_text(&runs, "z.txt.gz")).len(), 9);
}

/// `sablier check` of a deck with dumps of each style, computes read by dumps, thermo and nothing, and fixes:
/// the text plan names each with what it computes and when, and `check --json` has the same lines.
#[test]
fn pbc_and_the_parallel_output_keywords_are_lmp_bytes() {
    let runs = run_both(&[], &deck(PARALLEL_AND_PBC), &[]);
    let files = same_files(&runs);
    // maxfiles 2 and 3: only the last per-step files are left (steps 300, 400 and 300, 350, 400).
    assert_eq!(files, ["loc.txt", "m.300.txt", "m.350.txt", "m.400.txt", "n0.300.txt", "n0.400.txt", "p.txt", "pa.txt", "q.0.txt", "r.txt", "u.txt"]);
    for f in &files {
        runs.same_text(f);
    }
    // `pbc yes` must have wrapped something: some row of p.txt differs from the same row of the unwrapped u.txt.
    let read = |f: &str| std::fs::read_to_string(runs.sablier.path().join(f)).unwrap();
    let (p, u) = (read("p.txt"), read("u.txt"));
    let differing = p.lines().zip(u.lines()).filter(|(a, b)| a.split(' ').take(7).ne(b.split(' ').take(7))).count();
    assert!(differing > 0, "no atom was outside the box at a dump step: pbc yes is untested");
    assert!(read("loc.txt").contains("ITEM: NUMBER OF PAIRS\n") && read("loc.txt").contains("ITEM: PAIRS index c_pl \n"));
}

#[test]
fn check_plan_lists_each_dump_compute_and_fix() {
    let dir = tempfile::tempdir().unwrap();
    let body = "compute ke all ke/atom
compute kt all ke
compute idle all erotate/sphere
variable nx equal 100*(1+floor(step/100))+50
thermo_style custom step atoms c_kt
thermo 200
dump a all atom 100 a.txt
dump x t1 xyz 150 x.xyz
dump_modify x element Fe Cu
dump c all custom 50 c.*.txt.gz id type element xsu ix c_ke
dump_modify c thresh c_ke > 1 sort -3 every v_nx first yes units yes
dump l all custom 100 l.txt id vz
dump_modify l thresh vz |^ LAST delay 300 append yes header no
fix p all print 100 \"$(step)\" file p.txt
run 400
";
    std::fs::write(dir.path().join("in.deck"), deck(body)).unwrap();
    let check = |json: bool| {
        let mut c = common::sablier();
        c.current_dir(dir.path()).args(["check", "in.deck"]);
        if json {
            c.arg("--json");
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", common::text(&o));
        String::from_utf8(o.stdout).unwrap()
    };
    let text = check(false);
    let json: serde_json::Value = serde_json::from_str(&check(true)).unwrap();
    let run = &json["runs"][0];
    let strings = |key: &str| run[key].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect::<Vec<_>>();
    let (outputs, fixes) = (strings("outputs"), strings("fixes"));
    // Text and JSON: the same lines, in the same order.
    let text_outputs: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("  output: ")).collect();
    assert_eq!(text_outputs, outputs);
    for f in &fixes {
        assert!(text.lines().any(|l| l == format!("  {f}")), "fix line {f} not in the text:\n{text}");
    }
    let line = |start: &str| outputs.iter().find(|o| o.starts_with(start)).unwrap_or_else(|| panic!("no `{start}` in {outputs:#?}")).clone();
    assert_eq!(line("dump a "), "dump a atom of group all, every 100 steps -> a.txt (id type xs ys zs)");
    assert_eq!(line("dump x "), "dump x xyz of group t1, every 150 steps -> x.xyz (element x y z); sorted by atom ID");
    assert_eq!(
        line("dump c "),
        "dump c custom of group all, at the steps v_nx gives, and at the first run's setup -> c.*.txt.gz (id type element xsu ix c_ke); \
         one file per snapshot, gzipped, sorted by value 3 descending, only atoms with c_ke > 1, units in each file"
    );
    assert_eq!(
        line("dump l "),
        "dump l custom of group all, every 100 steps, none before step 300 -> l.txt (id vz); \
         only atoms with vz |^ its value at the previous snapshot, no headers, appended to the file"
    );
    assert_eq!(
        line("compute ke "),
        "compute ke of group all: kinetic energy per atom; invoked by dump c (at the steps v_nx gives, and at the first run's setup)"
    );
    assert_eq!(
        line("compute kt "),
        "compute kt of group all: translational kinetic energy, a scalar; invoked by thermo (every 200 steps and at each run's first and last step)"
    );
    assert_eq!(line("compute idle "), "compute idle of group all: rotational kinetic energy of the spheres, a scalar; nothing reads it: never invoked");
    assert_eq!(line("thermo "), "thermo every 200 steps and at each run's first and last step: step atoms c_kt");
    // Every fix, with how often it acts.
    let fix = |id: &str| fixes.iter().find(|f| f.starts_with(&format!("fix {id} "))).unwrap_or_else(|| panic!("no fix {id} in {fixes:#?}")).clone();
    assert!(fix("1").ends_with("; every step, at initial_integrate and final_integrate"), "{}", fix("1"));
    assert!(fix("g").ends_with("; every step, at post_force"), "{}", fix("g"));
    assert!(fix("w").ends_with("; every step, at post_force"), "{}", fix("w"));
    assert!(fix("p").starts_with("fix p print every 100"), "{}", fix("p"));
    assert_eq!(common::files_below(dir.path()).len(), 1, "check writes no file");
}

/// The LAST threshold after a numeric one (whose store LAMMPS 29Sep2021 mixes up) stops the deck with its
/// location; the keywords of dump styles sablier has not, the parallel-output keywords without their `%` or `*`, a
/// column of another atom style and the other misuses are LAMMPS's own refusals, in its words.
#[test]
fn unsupported_dump_modify_keywords_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\n\
                dump d all custom 1 d.txt id x vx\n";
    let cases: &[(&str, &str, usize)] = &[
        ("dump_modify d thresh vx > 0 thresh x < LAST", "LAST after a threshold on a number", 40),
        ("dump_modify d sort id precision 100", "Illegal dump_modify command", 23),
        ("dump_modify d nfile 2", "Cannot use dump_modify nfile without % in dump file name", 15),
    ];
    for (line, msg, col) in cases {
        std::fs::write(dir.path().join("bad.in"), format!("{head}{line}\nrun 1\n")).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "bad.in", &[]);
        let t = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{line}: {t}");
        assert!(t.contains(msg) && !t.contains("panicked"), "{line}: expected `{msg}`:\n{t}");
        assert!(t.contains(&format!("bad.in:7:{col}")), "{line}: expected the location bad.in:7:{col}:\n{t}");
    }
    let d = "dump d all custom 1 d.txt id x\n";
    let cases: Vec<(String, &str)> = [
        ("dump_modify d nfile 2\n", "Cannot use dump_modify nfile without % in dump file name"),
        ("dump_modify d fileper 2\n", "Cannot use dump_modify fileper without % in dump file name"),
        ("dump_modify d maxfiles 3\n", "Cannot use dump_modify maxfiles without * in dump file name"),
        ("dump_modify d precision 1000\n", "Illegal dump_modify command"),
        ("dump_modify d unwrap yes\n", "Illegal dump_modify command"),
        ("dump_modify d thermo yes\n", "Illegal dump_modify command"),
        ("dump_modify d skip v_a\n", "Illegal dump_modify command"),
        ("dump_modify d colormap x\n", "Illegal dump_modify command"),
        ("dump_modify d label PAIRS\n", "Illegal dump_modify command"),
        ("dump_modify d pbc maybe\n", "Illegal dump_modify command"),
        ("dump_modify d refresh c_a refresh c_b\n", "Dump_modify can only have one refresh"),
        ("dump_modify d refresh c_nope\nrun 0\n", "Dump could not find refresh compute ID"),
    ]
    .iter()
    .map(|(body, msg)| (format!("{d}{body}"), *msg))
    .collect();
    let cases: Vec<(&str, &str)> = cases.iter().map(|(b, m)| (b.as_str(), *m)).collect();
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\n";
    common::assert_refused_like_lmp(head, &cases);
    let head = "units lj\natom_style sphere\nregion box block 0 4 0 4 0 4\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1\n";
    common::assert_refused_like_lmp(
        head,
        &[
            ("dump d all custom 1 d.txt id mol\n", "Dumping an atom property that isn't allocated"),
            ("dump d all custom 1 d.txt id angmomx\n", "Dumping an atom property that isn't allocated"),
            ("dump d all atom 1 d.txt\ndump_modify d thresh x > 1\n", "Illegal dump_modify command"),
            ("dump d all custom 1 d.txt id x\ndump_modify d sort 3\nrun 0\n", "Dump sort column is invalid"),
            ("dump d all custom 1 d.txt id x\ndump_modify d region nowhere\n", "Dump_modify region ID nowhere does not exist"),
        ],
    );
}
