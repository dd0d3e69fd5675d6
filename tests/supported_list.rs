//! `sablier list` and `docs/supported.md`: the shipped table must be the binary's output (so the documented list
//! cannot drift from the dispatch tables), and every style and sub-model it lists must be one its parser accepts
//! (a listed name is never the word a deck's error points at), while a name it does not list is refused there; and the
//! README's command-line block must be what `sablier --help` prints.

mod common;

use common::{sablier, text};
use serde_json::Value;
use std::path::Path;

fn list() -> String {
    let o = sablier().arg("list").output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn docs_supported_md_is_the_output_of_sablier_list() {
    let shipped = std::fs::read_to_string(common::root().join("docs/supported.md")).unwrap_or_default();
    assert!(
        shipped == list(),
        "docs/supported.md differs from what `sablier list` prints (a command or style was added or removed): \
         regenerate it with `cargo run --release -- list > docs/supported.md` (or `sablier list > docs/supported.md`) \
         and commit it"
    );
}

/// The rows of the "Styles and sub-models" table: (command, kind, names).
fn style_rows(md: &str) -> Vec<(String, String, Vec<String>)> {
    let section = md.split("## Styles and sub-models").nth(1).expect("a styles section").split("\n## ").next().unwrap();
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').map(str::trim).collect();
            let names = cells[2].split(", ").map(|n| n.trim_matches('`').to_string()).collect();
            (cells[0].trim_matches('`').to_string(), cells[1].to_string(), names)
        })
        .collect()
}

/// A deck line that uses style NAME of this kind (`{}`), with arguments enough that a parser which knows NAME
/// complains, if at all, about another word; `{n}` makes IDs unique.
fn template(command: &str, kind: &str) -> Option<&'static str> {
    Some(match (command, kind) {
        ("pair_style", "style") => "pair_style {}",
        ("pair_coeff", "normal model") => "pair_coeff * * {} 1 1 tangential linear_history 1 1 1",
        ("pair_coeff", "`damping` model") => "pair_coeff * * hooke 1 1 tangential linear_history 1 1 1 damping {}",
        ("pair_coeff", "`tangential` model") => "pair_coeff * * hooke 1 1 tangential {} 1 1 1",
        ("pair_coeff", "`rolling` model") => "pair_coeff * * hooke 1 1 tangential linear_history 1 1 1 rolling {} 1 1 1",
        ("pair_coeff", "`twisting` model") => "pair_coeff * * hooke 1 1 tangential linear_history 1 1 1 twisting {} 1 1 1",
        ("fix", "style") => "fix f{n} all {} 1 vector 0 0 -1",
        ("fix move", "motion") => "fix m{n} all move {} 0 0 0 0 0 0",
        ("fix wall/gran/region", "contact model") => "fix w{n} all wall/gran/region {} 1 1 1 1 1 0 region c",
        ("fix wall/gran", "contact model") => "fix v{n} all wall/gran {} 1 1 1 1 1 0 zplane 0 NULL",
        ("fix wall/gran", "wall style") => "fix v{n} all wall/gran hooke 1 1 1 1 1 0 {} 0 NULL",
        ("fix wall/gran[/region] granular", "normal model") => "fix v{n} all wall/gran granular {} 1 1 tangential linear_history 1 1 1 zplane 0 NULL",
        ("fix wall/gran[/region] granular", "`damping` model") => "fix v{n} all wall/gran granular hooke 1 1 tangential linear_history 1 1 1 damping {} zplane 0 NULL",
        ("fix wall/gran[/region] granular", "`tangential` model") => "fix v{n} all wall/gran granular hooke 1 1 tangential {} 1 1 1 zplane 0 NULL",
        ("fix wall/gran[/region] granular", "`rolling` model") => "fix v{n} all wall/gran granular hooke 1 1 tangential linear_history 1 1 1 rolling {} 1 1 1 zplane 0 NULL",
        ("fix wall/gran[/region] granular", "`twisting` model") => "fix v{n} all wall/gran granular hooke 1 1 tangential linear_history 1 1 1 twisting {} 1 1 1 zplane 0 NULL",
        ("compute", "style") => "compute c{n} all {} sum x",
        ("compute property/atom", "attribute") => "compute p{n} all property/atom {}",
        ("region", "style") => "region r{n} {} 0 1 0 1 0 1",
        ("group", "style") => "group g{n} {} all every 5 x",
        ("dump", "style") => "dump d{n} all {} 1 d{n}.txt id",
        ("dump custom", "attribute") => "dump a{n} all custom 1 a{n}.txt {}",
        // Three values: enough for any keyword, so a refusal, if any, is at a value.
        ("dump_modify", "keyword") => "write_dump all custom w{n}.txt id modify {} yes yes yes",
        ("lattice", "style") => "lattice {} 1.0 basis 0 0 0",
        ("neighbor", "style") => "neighbor 0.3 {}",
        ("comm_style", "style") => "comm_style {}",
        ("compute pair/local", "value") => "compute pl{n} all pair/local {}",
        ("compute property/local", "attribute") => "compute pp{n} all property/local {}",
        // Two values suit every style's first word; styles that take one refuse the second at its own word.
        ("variable", "style") => "variable v{n} {} 1 pad",
        ("run_style", "style") => "run_style {}",
        _ => return None,
    })
}

const PREAMBLE: &str = "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\nread_data data\n\
    region c block 0 10 0 10 0 10\npair_style granular\ncompute sl all pair/local dist\n";

const DATA: &str = "test\n\n2 atoms\n1 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\nAtoms\n\n\
    1 1 1 1 2 2 2\n2 1 1 1 5 5 5\n";

/// `sablier check --json` of PREAMBLE + one line per (line text, column of the style word): the problems at those
/// words, as (name, message).
fn problems_at_style_words(dir: &Path, uses: &[(String, String, usize)]) -> Vec<(String, String)> {
    let mut deck = PREAMBLE.to_string();
    let first = PREAMBLE.lines().count() + 1;
    for (_, line, _) in uses {
        deck.push_str(line);
        deck.push('\n');
    }
    std::fs::write(dir.join("deck.in"), deck).unwrap();
    std::fs::write(dir.join("data"), DATA).unwrap();
    let o = sablier().current_dir(dir).args(["check", "deck.in", "--json"]).output().unwrap();
    let report: Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(&o)));
    let mut hits = Vec::new();
    for p in report["problems"].as_array().into_iter().flatten() {
        let (line, col) = (p["line"].as_u64().unwrap_or(0) as usize, p["column"].as_u64().unwrap_or(0) as usize);
        if line >= first && line < first + uses.len() {
            let (name, _, c) = &uses[line - first];
            if col == *c {
                hits.push((name.clone(), p["message"].as_str().unwrap_or("").to_string()));
            }
        }
    }
    hits
}

fn uses_of(rows: &[(String, String, Vec<String>)], extra: &str) -> Vec<(String, String, usize)> {
    let mut uses = Vec::new();
    for (command, kind, names) in rows {
        let t = template(command, kind).unwrap_or_else(|| {
            panic!("no sample deck line for `{command}` {kind} in tests/supported_list.rs: add one to `template`")
        });
        let names: Vec<String> = match extra.is_empty() {
            true => names.clone(),
            false => vec![extra.to_string()],
        };
        for name in names {
            let n = uses.len();
            let line = t.replace("{n}", &n.to_string());
            let col = line.find("{}").unwrap() + 1;
            // dump local takes local computes' columns, not atom attributes.
            let line = if command == "dump" && name == "local" { line.replace(".txt id", ".txt c_sl") } else { line };
            // `scale` and `image` are dump atom's.
            let line = if command == "dump_modify" && (name == "scale" || name == "image") { line.replace("custom w", "atom w").replace(".txt id", ".txt") } else { line };
            // `fileper` and `nfile` need a `%` in the file name, `maxfiles` a `*`; `label` is dump local's.
            let line = match (command.as_str(), name.as_str()) {
                ("dump_modify", "fileper" | "nfile") => line.replace(".txt id", ".%.txt id"),
                ("dump_modify", "maxfiles") => line.replace(".txt id", ".*.txt id"),
                ("dump_modify", "label") => line.replace("custom w", "local w").replace(".txt id", ".txt c_sl"),
                _ => line,
            };
            uses.push((format!("{command} {kind} {name}"), line.replace("{}", &name), col));
        }
    }
    uses
}

#[test]
fn every_listed_style_is_accepted_by_its_parser() {
    let rows = style_rows(&list());
    assert!(rows.len() >= 10, "{rows:?}");
    let dir = tempfile::tempdir().unwrap();
    let mut hits = problems_at_style_words(dir.path(), &uses_of(&rows, ""));
    // The sample deck is 3-d: there the 2-d lattice styles (sq, sq2, hex) are known and refused for the dimension.
    hits.retain(|(name, m)| !(name.starts_with("lattice ") && m.contains("incompatible with simulation dimension")));
    assert!(hits.is_empty(), "listed by `sablier list` but refused by the parser: {hits:?}");
}

#[test]
fn a_style_that_is_not_listed_is_refused_at_its_word() {
    let rows = style_rows(&list());
    let dir = tempfile::tempdir().unwrap();
    let uses = uses_of(&rows, "no_such_style");
    let hits = problems_at_style_words(dir.path(), &uses);
    let refused: Vec<&String> = hits.iter().map(|(n, _)| n).collect();
    for (name, _, _) in &uses {
        assert!(refused.contains(&name), "`{name}` was not refused at its word: {hits:?}");
    }
}

#[test]
fn readme_command_line_block_is_sablier_help() {
    let o = sablier().arg("--help").output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let help = String::from_utf8(o.stdout).unwrap();
    let readme = std::fs::read_to_string(common::root().join("README.md")).unwrap();
    let block = readme.split("`sablier --help` prints:\n\n```\n").nth(1).and_then(|r| r.split("\n```").next()).unwrap_or("");
    assert!(
        block == help.trim_end(),
        "the README's command-line block differs from `sablier --help`: paste the output of \
         `cargo run --release -- --help` into README.md, section \"Command line\""
    );
    // The section also says how the command gets on the PATH.
    let section = readme.split("## Command line\n").nth(1).and_then(|r| r.split("\n## ").next()).unwrap_or("");
    assert!(section.contains("`cargo install --path .`"), "README's \"Command line\" does not say how to install sablier");
}
