//! `sablier check DECK [--json]` through the binary: the shipped repaired thesis decks pass (with their data
//! files beside them, in a temporary folder and in `inputs/` as shipped) and fail, with located problems, when
//! their data file is missing (one problem: a stand-in box judges the rest); a deck with several unsupported commands
//! gets all of them listed in one pass;
//! check writes no file.

mod common;

use std::path::Path;
use std::process::Output;

use serde_json::Value;

fn check(dir: &Path, args: &[&str]) -> Output {
    common::sablier().current_dir(dir).arg("check").args(args).output().expect("cannot start sablier")
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("check --json is not JSON ({e}):\n{}", String::from_utf8_lossy(&o.stdout)))
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

/// The repaired decks and the data files they read, named as the decks expect them.
const ANNEXES: [(&str, &str, &str, usize); 3] = [
    ("annex1.in", "configuration.box", "reference/configs/box_mono.data", 394),
    ("annex2.in", "configuration.smooth", "reference/configs/smooth_cyl.data", 248),
    ("annex3.in", "configuration.cylindre", "reference/configs/rough_cyl.data", 928),
];

#[test]
fn repaired_annex_decks_pass_with_their_data_files() {
    let root = common::root();
    for (deck, data, source, atoms) in ANNEXES {
        let dir = tempfile::tempdir().unwrap();
        std::fs::copy(root.join("inputs").join(deck), dir.path().join(deck)).unwrap();
        std::fs::copy(root.join(source), dir.path().join(data)).unwrap();
        let before = listing(dir.path());

        let o = check(dir.path(), &[deck]);
        let text = common::text(&o);
        assert_eq!(o.status.code(), Some(0), "{deck}\n{text}");
        assert!(text.contains("verdict: no unsupported commands or errors found"), "{deck}\n{text}");
        // The thesis' `pair_coeff 2 *` leaves 1-2 to mixing; check must say so.
        assert!(text.contains("warning: pair 1-2 is not set by any pair_coeff line"), "{deck}\n{text}");
        assert!(text.contains("scene 1 (") && text.contains(&format!("{atoms} atoms")), "{deck}\n{text}");

        let o = check(dir.path(), &["--json", deck]);
        assert_eq!(o.status.code(), Some(0), "{deck}\n{}", common::text(&o));
        let j = json(&o);
        assert_eq!(j["ok"], Value::Bool(true), "{deck}: {j:#}");
        assert_eq!(j["problems"].as_array().map(|a| a.len()), Some(0), "{deck}: {j:#}");
        for key in ["deck", "warnings", "overrides", "notes", "runs"] {
            assert!(j.get(key).is_some(), "{deck}: no `{key}` in {j:#}");
        }
        let runs = j["runs"].as_array().unwrap();
        // The tap (tWig) and the relaxation (tRelax) loops give two distinct scenes: with and without fix move.
        assert_eq!(runs.len(), 2, "{deck}: {j:#}");
        for r in runs {
            assert_eq!(r["atoms"].as_u64(), Some(atoms as u64), "{deck}: {r:#}");
            assert_eq!(r["types"].as_u64(), Some(2));
            for key in ["pairs", "fixes", "outputs", "left_out"] {
                assert!(r[key].is_array(), "{deck}: run without `{key}`: {r:#}");
            }
            assert_eq!(r["pairs"].as_array().unwrap().len(), 3, "pairs 1-1, 1-2, 2-2: {r:#}");
        }
        let tap = runs[0]["fixes"].as_array().unwrap();
        assert!(tap.iter().any(|f| f.as_str().is_some_and(|s| s.contains("move variable"))), "{deck}: {tap:?}");
        // Nothing written: no log, no dump folder, no fix print file.
        assert_eq!(listing(dir.path()), before, "{deck}: check must not write files");
    }
}

#[test]
fn annex_decks_from_the_inputs_folder() {
    // As shipped, inputs/ holds the three configurations the decks read: all three check clean there, and
    // check writes nothing into inputs/.
    let inputs = common::root().join("inputs");
    let before = listing(&inputs);
    for (deck, data, _, _) in ANNEXES {
        assert!(inputs.join(data).exists(), "inputs/{data} is shipped (README, inputs/README.md)");
        let o = check(&inputs, &[deck]);
        assert_eq!(o.status.code(), Some(0), "{deck}: {}", common::text(&o));
    }
    assert_eq!(listing(&inputs), before, "check must not write into inputs/");
}

#[test]
fn annex_decks_without_their_data_file_report_it_first() {
    // Each deck alone in a folder: the missing data file is reported first (at the file name of read_data),
    // and nothing else.
    let inputs = common::root().join("inputs");
    for (deck, data, line, col) in [("annex1.in", "configuration.box", 45, 14), ("annex2.in", "configuration.smooth", 49, 12), ("annex3.in", "configuration.cylindre", 57, 14)] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::copy(inputs.join(deck), dir.path().join(deck)).unwrap();
        let o = check(dir.path(), &["--json", deck]);
        assert_eq!(o.status.code(), Some(1), "{deck}\n{}", common::text(&o));
        let j = json(&o);
        assert_eq!(j["ok"], Value::Bool(false));
        let problems = j["problems"].as_array().unwrap();
        let first = &problems[0];
        assert_eq!(first["message"].as_str(), Some(format!("Cannot open file {data}: No such file or directory").as_str()), "{first:#}");
        assert_eq!((first["file"].as_str(), first["line"].as_u64(), first["column"].as_u64()), (Some(deck), Some(line), Some(col)), "{first:#}");
        assert_eq!(first["word_length"].as_u64(), Some(data.len() as u64));
        assert_eq!(first["kind"].as_str(), Some("error"), "{first:#}");
        // A stand-in box judges the rest of the deck: the groups, pairs, fixes and runs that need a box are no
        // problem of their own; its guessed type count leaves pairs unset at each run, which follows from it.
        assert!(problems[1..].iter().all(|p| p["kind"] == "follows" && p["follows_from"]["line"].as_u64() == Some(line)), "{problems:#?}");
        assert!(j["notes"].as_array().unwrap().iter().any(|n| n.as_str().is_some_and(|n| n.contains("stand-in box"))), "{j:#}");

        let o = check(dir.path(), &[deck]);
        assert_eq!(o.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains(&format!("  --> {deck}:{line}:{col}\n")), "{stderr}");
        assert_eq!(stderr.matches("error: ").count(), problems.len(), "one located report per problem:\n{stderr}");
        assert_eq!(listing(dir.path()), vec![deck.to_string()], "{deck}: check must not write files");
    }
}

const SEVERAL_UNSUPPORTED: &str = "units si
atom_style sphere
atom_modify map array
boundary p p f
comm_modify vel yes
read_data base.data
pair_style lj/cut 2.5
compute c all rdf 10
fix 1 all nve/sphere
fix w all wall/lj93 zlo EDGE 1.0 1.0 2.5
fix t all temp/berendsen 1 1 1
fix l all langevin 1 1 1 48279
run 10
";

const DATA: &str = "tiny\n\n3 atoms\n2 atom types\n\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # sphere\n\n\
1 1 1.0 1.0 1.0 1.0 1.0\n2 1 1.0 1.0 2.5 1.0 1.0\n3 2 1.0 1.0 1.0 2.5 1.0\n";

#[test]
fn check_lists_every_unsupported_command_at_once() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), SEVERAL_UNSUPPORTED).unwrap();
    std::fs::write(dir.path().join("base.data"), DATA).unwrap();
    let expected = [
        (7, 12, "lj/cut", "pair_style lj/cut (not supported by sablier)"),
        (8, 15, "rdf", "compute style rdf (not supported by sablier)"),
        (10, 11, "wall/lj93", "fix style wall/lj93 (not supported by sablier)"),
        (11, 11, "temp/berendsen", "fix style temp/berendsen (not supported by sablier)"),
        (12, 11, "langevin", "fix style langevin (not supported by sablier)"),
    ];

    let o = check(dir.path(), &["deck.in"]);
    assert_eq!(o.status.code(), Some(1), "{}", common::text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stdout.contains(&format!("verdict: {} features missing, 0 deck errors\n", expected.len())), "{stdout}");
    for (line, col, word, msg) in expected {
        assert!(stdout.contains(&format!("  deck.in:{line}:{col}: unsupported by sablier: {msg}\n")), "{stdout}");
        assert!(stderr.contains(&format!("error: {msg}\n  --> deck.in:{line}:{col}\n")), "{stderr}");
        let src = SEVERAL_UNSUPPORTED.lines().nth(line - 1).unwrap();
        let caret = format!("{}{}", " ".repeat(col - 1), "^".repeat(word.len()));
        let pad = " ".repeat(line.to_string().len());
        assert!(stderr.contains(&format!("{line} | {src}\n{pad} | {caret}\n")), "caret under `{word}`:\n{stderr}");
    }
    // The plan of the one run is still reported: the supported part of the deck was understood.
    assert!(stdout.contains("scene 1 (1 run command(s), 10 steps): 3 atoms"), "{stdout}");

    let o = check(dir.path(), &["deck.in", "--json"]);
    assert_eq!(o.status.code(), Some(1));
    let j = json(&o);
    assert_eq!(j["ok"], Value::Bool(false));
    assert_eq!(j["deck"].as_str(), Some("deck.in"));
    let got: Vec<(u64, u64, u64, String)> = j["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["line"].as_u64().unwrap(), p["column"].as_u64().unwrap(), p["word_length"].as_u64().unwrap(), p["message"].as_str().unwrap().to_string()))
        .collect();
    let want: Vec<(u64, u64, u64, String)> = expected.iter().map(|(l, c, w, m)| (*l as u64, *c as u64, w.len() as u64, m.to_string())).collect();
    assert_eq!(got, want);
    assert!(j["problems"][0]["help"].as_str().is_some_and(|h| h.contains("granular")));
    let runs = j["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["steps"].as_u64(), Some(10));
    assert_eq!(runs[0]["fixes"].as_array().unwrap().len(), 1, "only fix 1 was accepted: {:#}", runs[0]);
    assert_eq!(listing(dir.path()), ["base.data", "deck.in"], "check must not write files");
}

#[test]
fn check_of_a_missing_deck() {
    let dir = tempfile::tempdir().unwrap();
    let o = check(dir.path(), &["--json", "nothere.in"]);
    assert_eq!(o.status.code(), Some(1), "{}", common::text(&o));
    let j = json(&o);
    assert_eq!(j["problems"][0]["message"].as_str(), Some("Cannot open input script nothere.in: No such file or directory"));
}
