//! `sablier check` names everything a deck lacks in one pass: each problem is a feature sablier lacks
//! (`unsupported`), an error LAMMPS would also give (`error`), or a consequence of an earlier problem
//! (`follows`, with the line it follows from). Checked by the removal test on LAMMPS's granular examples (comment out
//! what check reported, check again: no unsupported feature may appear that was not reported), and on synthetic
//! decks whose features stay outside sablier (pair_style lj/cut, fix rigid, atom_style body, made-up words).

mod common;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde_json::Value;

/// LAMMPS's granular examples (Debian's lammps-examples, as `.ci/run` installs it), by folder and deck.
const EXAMPLES: &[(&str, &str)] = &[
    ("pour", "in.pour"),
    ("pour", "in.pour.2d"),
    ("granregion", "in.granregion.box"),
    ("granregion", "in.granregion.funnel"),
    ("granregion", "in.granregion.mixer"),
    ("granular", "in.pour.drum"),
    ("granular", "in.pour.flatwall"),
    ("multi", "in.granular"),
    ("multi", "in.powerlaw"),
];

const EXAMPLES_DIR: &str = "/usr/share/lammps/examples";

fn examples_available() -> bool {
    let ok = Path::new(EXAMPLES_DIR).join("pour/in.pour").is_file();
    if !ok {
        if std::env::var_os("SABLIER_REQUIRE_LMP").is_some() {
            panic!("SABLIER_REQUIRE_LMP is set but {EXAMPLES_DIR} is missing (apt-get install -y lammps-examples)");
        }
        eprintln!("note: {EXAMPLES_DIR} is missing; skipping the LAMMPS examples");
    }
    ok
}

fn copy_dir(from: &Path, to: &Path) {
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// One reported problem, as `--json` gives it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Problem {
    kind: String,
    file: String,
    line: u64,
    column: u64,
    message: String,
    lines: (u64, u64),
}

fn check_json(dir: &Path, deck: &str) -> Value {
    let o = common::sablier().current_dir(dir).args(["check", "--json", deck]).output().unwrap();
    let j: Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{deck}: not JSON ({e}):\n{}", common::text(&o)));
    let problems = j["problems"].as_array().unwrap();
    assert_eq!(o.status.code(), Some(if problems.is_empty() { 0 } else { 1 }), "{deck}: exit status\n{}", common::text(&o));
    j
}

fn problems(j: &Value) -> Vec<Problem> {
    j["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| Problem {
            kind: p["kind"].as_str().unwrap().to_string(),
            file: p["file"].as_str().unwrap_or_default().to_string(),
            line: p["line"].as_u64().unwrap_or(0),
            column: p["column"].as_u64().unwrap_or(0),
            message: p["message"].as_str().unwrap().to_string(),
            lines: p["lines"].as_array().map(|l| (l[0].as_u64().unwrap(), l[1].as_u64().unwrap())).unwrap_or((0, 0)),
        })
        .collect()
}

/// The report's own consistency: kinds, origins that are earlier root problems, summary counts, verdict line.
fn assert_consistent(what: &str, j: &Value, text: &str) {
    let ps = j["problems"].as_array().unwrap();
    let mut counts = [0u64; 3];
    for (k, p) in ps.iter().enumerate() {
        let kind = p["kind"].as_str().unwrap();
        let slot = ["unsupported", "error", "follows"].iter().position(|x| *x == kind).unwrap_or_else(|| panic!("{what}: kind {kind}"));
        counts[slot] += 1;
        let lines = p["lines"].as_array().unwrap_or_else(|| panic!("{what}: no `lines` in {p:#}"));
        assert!(lines[0].as_u64() <= p["line"].as_u64() && p["line"].as_u64() <= lines[1].as_u64(), "{what}: {p:#}");
        if kind == "follows" {
            let from = &p["follows_from"];
            let root = ps[..k].iter().find(|r| r["kind"] != "follows" && r["file"] == from["file"] && r["line"] == from["line"]);
            assert!(root.is_some(), "{what}: problem {k} follows from no earlier root problem: {p:#}");
        } else {
            assert!(p["follows_from"].is_null(), "{what}: {p:#}");
        }
    }
    let s = &j["summary"];
    assert_eq!([s["features_missing"].as_u64().unwrap(), s["deck_errors"].as_u64().unwrap(), s["follow_on"].as_u64().unwrap()], counts, "{what}: {s:#}");
    assert_eq!(j["ok"].as_bool(), Some(ps.is_empty()));
    let verdict = text.lines().find(|l| l.starts_with("verdict: ")).unwrap_or_else(|| panic!("{what}: no verdict\n{text}"));
    if !ps.is_empty() {
        let plural = |n: u64, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let want = format!("verdict: {}, {}", plural(counts[0], "feature missing", "features missing"), plural(counts[1], "deck error", "deck errors"));
        assert!(verdict.starts_with(&want), "{what}: `{verdict}` is not `{want}`");
        // Each problem once in the text, followers indented under their root.
        for p in ps {
            let at = format!("{}:{}:{}: ", p["file"].as_str().unwrap(), p["line"], p["column"]);
            let row = text.lines().find(|l| l.trim_start().starts_with(&at)).unwrap_or_else(|| panic!("{what}: {at} not in\n{text}"));
            let indent = row.len() - row.trim_start().len();
            assert_eq!(indent, if p["kind"] == "follows" { 6 } else { 2 }, "{what}: {row}");
        }
    }
}

/// `deck` with the physical lines of the given commands commented out (their numbering kept).
fn comment_out(deck: &str, ranges: &[(u64, u64)]) -> String {
    deck.split('\n')
        .enumerate()
        .map(|(k, l)| {
            let n = k as u64 + 1;
            if ranges.iter().any(|(a, b)| *a <= n && n <= *b) {
                format!("# {l}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn unsupported(ps: &[Problem]) -> BTreeSet<(u64, String)> {
    ps.iter().filter(|p| p.kind == "unsupported").map(|p| (p.line, p.message.clone())).collect()
}

/// Removes `ranges` from the deck, checks again, and asserts that every unsupported feature found was reported
/// by the first check.
fn assert_nothing_new(dir: &Path, deck: &str, original: &str, first: &[Problem], ranges: &[(u64, u64)]) {
    std::fs::write(dir.join(deck), comment_out(original, ranges)).unwrap();
    let j = check_json(dir, deck);
    let known = unsupported(first);
    let new: Vec<_> = unsupported(&problems(&j)).into_iter().filter(|p| !known.contains(p)).collect();
    assert!(new.is_empty(), "{deck} without lines {ranges:?}: check found features it had not reported: {new:#?}\nfirst report: {first:#?}");
}

#[test]
fn removing_what_check_reports_reveals_no_new_missing_feature() {
    if !examples_available() {
        return;
    }
    for (folder, deck) in EXAMPLES {
        let dir = tempfile::tempdir().unwrap();
        copy_dir(&Path::new(EXAMPLES_DIR).join(folder), dir.path());
        let original = std::fs::read_to_string(dir.path().join(deck)).unwrap();
        let j = check_json(dir.path(), deck);
        let o = common::sablier().current_dir(dir.path()).args(["check", deck]).output().unwrap();
        assert_consistent(deck, &j, &String::from_utf8_lossy(&o.stdout));
        let first = problems(&j);
        assert!(first.iter().all(|p| p.file == *deck), "{deck}: {first:#?}");
        let mut ranges: Vec<(u64, u64)> = first.iter().map(|p| p.lines).collect();
        ranges.dedup();
        // All at once, then one command at a time.
        assert_nothing_new(dir.path(), deck, &original, &first, &ranges);
        for r in &ranges {
            assert_nothing_new(dir.path(), deck, &original, &first, std::slice::from_ref(r));
        }
    }
}

#[test]
fn the_thesis_decks_as_printed_list_everything_in_one_pass() {
    let root = common::root();
    for deck in ["annex1.in", "annex2.in", "annex3.in"] {
        let dir = tempfile::tempdir().unwrap();
        let original = std::fs::read_to_string(root.join("inputs/as-printed").join(deck)).unwrap();
        std::fs::write(dir.path().join(deck), &original).unwrap();
        let j = check_json(dir.path(), deck);
        let o = common::sablier().current_dir(dir.path()).args(["check", deck]).output().unwrap();
        assert_consistent(deck, &j, &String::from_utf8_lossy(&o.stdout));
        let first = problems(&j);
        assert!(!first.is_empty(), "{deck}: the printed decks do not run in lmp");
        let mut ranges: Vec<(u64, u64)> = first.iter().map(|p| p.lines).collect();
        ranges.dedup();
        assert_nothing_new(dir.path(), deck, &original, &first, &ranges);
    }
}

/// Features LAMMPS has and sablier will not (a point-particle pair style, rigid bodies, body particles), words no
/// LAMMPS knows, and what follows from each.
const KINDS: &str = "units lj
atom_style sphere
region box block 0 10 0 10 0 10
create_box 2 box
pair_style lj/cut 2.5
pair_coeff * * 1.0 1.0
fix r all rigid single
unfix r
fix 1 all nve/sphere update dipole disc
region r2 block 0 1 0 1 0 1 frobnicate 3
group g region nowhere
nonsense_command 1 2
fix f all frobnicate/sphere
variable v equal c_nothere
atom_style body nparticle 2 6
comm_modify vel yes reduce/multi
run 0
";

#[test]
fn each_problem_has_its_kind() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), KINDS).unwrap();
    let j = check_json(dir.path(), "deck.in");
    let o = common::sablier().current_dir(dir.path()).args(["check", "deck.in"]).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert_consistent("deck.in", &j, &text);
    let got: Vec<(String, u64, u64, String)> = problems(&j).into_iter().map(|p| (p.kind, p.line, p.column, p.message)).collect();
    let want: Vec<(&str, u64, u64, &str)> = vec![
        ("unsupported", 5, 12, "pair_style lj/cut (not supported by sablier)"),
        ("follows", 6, 1, "Pair_coeff command before pair_style is defined"),
        ("unsupported", 7, 11, "fix style rigid (not supported by sablier)"),
        ("follows", 8, 7, "Could not find fix ID to delete"),
        // Two keywords LAMMPS has on one line: both reported; a keyword without a value may end the line (a
        // keyword missing its value is LAMMPS's error: tests/deck_errors.rs, fix_move_variable_with_units_wrapped_away).
        ("unsupported", 9, 22, "fix nve/sphere keyword update (not supported by sablier)"),
        ("unsupported", 9, 36, "fix nve/sphere keyword disc (not supported by sablier)"),
        // LAMMPS's own words for what it would refuse too.
        ("error", 10, 29, "Illegal region command"),
        ("error", 11, 16, "Group region ID does not exist"),
        ("error", 12, 1, "Unknown command: nonsense_command 1 2"),
        ("error", 13, 11, "Unrecognized fix style 'frobnicate/sphere'"),
        ("error", 15, 1, "Atom_style command after simulation box is defined"),
        ("error", 16, 21, "Use reduce/multi in mode multi only"),
    ];
    let want: Vec<(String, u64, u64, String)> = want.into_iter().map(|(k, l, c, m)| (k.to_string(), l, c, m.to_string())).collect();
    assert_eq!(got, want, "{text}");
    // What check calls an error LAMMPS would also give, lmp gives, in these words: each such line after the
    // deck's box.
    if common::lmp_available() {
        let head: String = KINDS.lines().take(4).map(|l| format!("{l}\n")).collect();
        for (_, line, _, message) in got.iter().filter(|g| g.0 == "error") {
            let deck = format!("{head}{}\n", KINDS.lines().nth(*line as usize - 1).unwrap());
            std::fs::write(dir.path().join("one.in"), &deck).unwrap();
            let o = common::run_in(common::lmp(), dir.path(), "one.in", &[]);
            assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("ERROR: {message} (")), "lmp on\n{deck}\n{}", common::text(&o));
        }
    }
    let ps = j["problems"].as_array().unwrap();
    assert_eq!(ps[1]["follows_from"], serde_json::json!({"file": "deck.in", "line": 5}));
    assert_eq!(ps[3]["follows_from"], serde_json::json!({"file": "deck.in", "line": 7}));
    assert!(text.contains("verdict: 4 features missing, 6 deck errors (2 more problems follow from them)\n"), "{text}");
    assert!(text.contains("  deck.in:7:11: unsupported by sablier: fix style rigid (not supported by sablier)\n      deck.in:8:7: follows from line 7: Could not find fix ID to delete\n"), "{text}");
}

#[test]
fn an_unsupported_style_alone_in_a_deck() {
    // atom_style body before the box: the box and the commands after it are still judged.
    let deck = "units lj\natom_style body nparticle 2 6\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\nfix r all rigid/small molecule\nrun 0\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let j = check_json(dir.path(), "deck.in");
    let got: Vec<(String, u64)> = problems(&j).into_iter().map(|p| (p.kind, p.line)).collect();
    assert_eq!(got, [("unsupported".to_string(), 2), ("unsupported".to_string(), 5)], "{j:#}");
}

/// A deck in a folder of its own with its data file beside it, checked from the folder above.
fn deck_beside_its_data(dir: &Path) -> PathBuf {
    let sub = dir.join("sub");
    std::fs::create_dir(&sub).unwrap();
    let deck = "units si\natom_style sphere\nboundary p p f\ncomm_modify vel yes\nread_data base.data\ngroup top type 2\n\
pair_style granular\npair_coeff * * hooke 1000 0.5 tangential linear_nohistory 1 0.5\nfix 1 all nve/sphere\n\
fix g top gravity 9.81 vector 0 0 -1\nunfix g\nrun 10\n";
    std::fs::write(sub.join("deck.in"), deck).unwrap();
    std::fs::write(sub.join("base.data"), "tiny\n\n3 atoms\n2 atom types\n\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # sphere\n\n\
1 1 1.0 1.0 1.0 1.0 1.0\n2 1 1.0 1.0 2.5 1.0 1.0\n3 2 1.0 1.0 1.0 2.5 1.0\n")
        .unwrap();
    sub
}

#[test]
fn a_data_file_beside_the_deck_is_one_problem_with_its_remedy() {
    let dir = tempfile::tempdir().unwrap();
    let sub = deck_beside_its_data(dir.path());
    // From the folder above: LAMMPS opens base.data from the working directory, and fails.
    let j = check_json(dir.path(), "sub/deck.in");
    let ps = j["problems"].as_array().unwrap();
    assert_eq!(ps.len(), 1, "one missing file, nothing after it: {j:#}");
    assert_eq!(ps[0]["kind"], "error");
    assert_eq!(ps[0]["message"], "Cannot open file base.data: No such file or directory");
    assert_eq!((ps[0]["line"].as_u64(), ps[0]["column"].as_u64()), (Some(5), Some(11)));
    let help = ps[0]["help"].as_str().unwrap();
    assert!(help.contains("beside the deck") && help.contains("sub/base.data") && help.contains("run from sub"), "{help}");
    // The stand-in box is the data file's (2 atom types), and said to be one.
    assert!(j["notes"].as_array().unwrap().iter().any(|n| n.as_str().is_some_and(|n| n.contains("stand-in box") && n.contains("2 atom types"))), "{j:#}");
    assert_eq!(j["runs"][0]["types"].as_u64(), Some(2), "{j:#}");
    // The same run command from the right folder: clean.
    let j = check_json(&sub, "deck.in");
    assert_eq!(j["ok"], true, "{j:#}");
}

#[test]
fn a_missing_data_file_leaves_a_stand_in_box() {
    // No data file anywhere: a unit box with enough types stands in; what needs a box is judged on its own, and the
    // group and fix using the data file's atom types are not reported.
    let dir = tempfile::tempdir().unwrap();
    let sub = deck_beside_its_data(dir.path());
    std::fs::remove_file(sub.join("base.data")).unwrap();
    let deck = std::fs::read_to_string(sub.join("deck.in")).unwrap() + "fix w all wall/lj93 zlo EDGE 1.0 1.0 2.5\n";
    std::fs::write(sub.join("deck.in"), deck).unwrap();
    let j = check_json(&sub, "deck.in");
    let got: Vec<(String, u64, String)> = problems(&j).into_iter().map(|p| (p.kind, p.line, p.message)).collect();
    assert_eq!(
        got,
        [("error".to_string(), 5, "Cannot open file base.data: No such file or directory".to_string()), ("unsupported".to_string(), 13, "fix style wall/lj93 (not supported by sablier)".to_string())],
        "{j:#}"
    );
}

#[test]
fn stand_ins_collapse_what_follows_from_a_failed_command() {
    // A compute and a group that failed: their later uses follow from them (the group stands in, empty, so the
    // velocity command on it is no problem at all).
    let deck = "units lj\natom_style sphere\nregion box block 0 10 0 10 0 10\ncreate_box 1 box\n\
compute 1 all temp/body\ncompute_modify 1 dynamic/dof yes\nthermo_style custom step c_1\n\
group dyn dynamic all property p every 10\nvelocity dyn create 1.0 4928459\n\
variable s atom c_1*2\nvariable t equal v_s+1\nrun 0\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let j = check_json(dir.path(), "deck.in");
    for p in j["problems"].as_array().unwrap() {
        if p["line"].as_u64() != Some(5) && p["line"].as_u64() != Some(8) {
            assert_eq!(p["kind"], "follows", "{p:#}");
        }
    }
    let roots: Vec<u64> = problems(&j).into_iter().filter(|p| p.kind != "follows").map(|p| p.line).collect();
    assert_eq!(roots, [5, 8], "{j:#}");
}

#[test]
fn json_and_text_agree_on_kinds_and_counts() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), KINDS).unwrap();
    let j = check_json(dir.path(), "deck.in");
    for key in ["deck", "ok", "summary", "problems", "warnings", "notes", "runs"] {
        assert!(j.get(key).is_some(), "no `{key}`: {j:#}");
    }
    for p in j["problems"].as_array().unwrap() {
        for key in ["kind", "message", "file", "line", "column", "word_length", "lines", "help", "follows_from"] {
            assert!(p.get(key).is_some(), "no `{key}` in {p:#}");
        }
    }
    let o = common::sablier().current_dir(dir.path()).args(["check", "deck.in"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.matches("\nerror: ").count() + usize::from(stderr.starts_with("error: ")), j["problems"].as_array().unwrap().len(), "one located report per problem:\n{stderr}");
}
