//! Malformed decks and data files through the real binary, as a user would meet them: each must end with
//! exit status 1 (never a panic's 101), LAMMPS's wording on the `error:` line, `--> file:LINE:COL` naming the
//! physical line the user wrote, and a caret line under the offending word. When `lmp` is on PATH the same
//! deck is run through it too, and its verdict is asserted: the same ERROR text where LAMMPS fails, success
//! where sablier is deliberately stricter (duplicate atom ids, negative diameters, ...).
//!
//! Every deck below starts with `HEAD` (lines 1-5), so its first own line is line 6. The expected messages
//! and LAMMPS verdicts were read from `lmp` (29 Sep 2021 - Update 2) on these very decks.

mod common;

use std::path::Path;
use std::sync::OnceLock;

use serde_json::Value;

/// Lines 1-5 of every deck.
const HEAD: &str = "units si\natom_style sphere\natom_modify map array\nboundary p p f\ncomm_modify vel yes\n";

/// Three unit spheres in a 4x4x4 box; atom 2 is on line 13, atom 3 on line 14.
const DATA: &str = "tiny

3 atoms
2 atom types

0 4 xlo xhi
0 4 ylo yhi
0 4 zlo zhi

Atoms # sphere

1 1 1.0 1.0 1.0 1.0 1.0
2 1 1.0 1.0 2.5 1.0 1.0
3 2 1.0 1.0 1.0 2.5 1.0
";

/// A granular pair, an integrator: what a deck needs after read_data to run.
const PHYSICS: &str = "pair_style granular\npair_coeff * * hooke 1000 0.5 tangential linear_history 300 0.5 0.3\nfix 1 all nve/sphere\n";

/// What `lmp` does with the same deck.
enum Lmp {
    /// Exits 1 with this text in its ERROR line.
    Fails(&'static str),
    /// Runs to the end: sablier is stricter on purpose (the reason is in the test's comment).
    Accepts,
}

/// What sablier must report.
struct Expect {
    /// Must appear on the `error:` line of stderr (and after `ERROR:` on stdout).
    message: &'static str,
    file: &'static str,
    line: usize,
    col: usize,
    /// The text the carets underline, exactly.
    word: &'static str,
    lmp: Lmp,
}

fn lmp_here() -> bool {
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(common::lmp_available)
}

fn write_files(dir: &Path, deck: &str, files: &[(&str, &str)]) {
    std::fs::write(dir.join("deck.in"), deck).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
}

/// The `--> file:line:col` report of stderr: (file, line, col, source line, caret column (1-based), caret count).
fn parse_report(stderr: &str) -> (String, usize, usize, String, usize, usize) {
    let lines: Vec<&str> = stderr.lines().collect();
    let k = lines.iter().position(|l| l.trim_start().starts_with("--> ")).unwrap_or_else(|| panic!("no `-->` line in stderr:\n{stderr}"));
    let loc = lines[k].trim_start().trim_start_matches("--> ");
    let mut parts = loc.rsplitn(3, ':');
    let col: usize = parts.next().and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("bad location `{loc}`"));
    let line: usize = parts.next().and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("bad location `{loc}`"));
    let file = parts.next().unwrap_or_default().to_string();
    let num = line.to_string();
    let src_prefix = format!("{num} | ");
    let src = lines.get(k + 2).and_then(|l| l.strip_prefix(&src_prefix)).unwrap_or_else(|| panic!("no source line `{src_prefix}...` after the location:\n{stderr}"));
    let caret_prefix = format!("{} | ", " ".repeat(num.len()));
    let carets = lines.get(k + 3).and_then(|l| l.strip_prefix(&caret_prefix)).unwrap_or_else(|| panic!("no caret line after the source line:\n{stderr}"));
    let start = carets.chars().take_while(|c| *c == ' ' || *c == '\t').count();
    let count = carets.chars().skip(start).take_while(|c| *c == '^').count();
    assert!(count > 0 && carets.trim_end().len() == start + count, "caret line is not a single run of `^`: `{carets}`");
    (file, line, col, src.to_string(), start + 1, count)
}

/// Runs `deck` (plus `files`) through sablier and, when present, lmp; asserts `e`. Returns sablier's folder
/// (for checks of what was written before the error) and its stdout.
fn fails(deck: &str, files: &[(&str, &str)], e: Expect) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path(), deck, files);
    let out = common::run_in(common::sablier(), dir.path(), "deck.in", &[]);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let all = format!("--- stdout\n{stdout}--- stderr\n{stderr}");
    assert_eq!(out.status.code(), Some(1), "exit status (101 is a panic)\n{all}");
    assert!(!stderr.contains("panicked"), "{all}");
    let first = stderr.lines().find(|l| l.starts_with("error: ")).unwrap_or_else(|| panic!("no `error:` line\n{all}"));
    assert!(first.contains(e.message), "expected `{}` in `{first}`\n{all}", e.message);
    assert!(stdout.lines().any(|l| l.starts_with("ERROR: ") && l.contains(e.message)), "LAMMPS-style ERROR line missing on stdout\n{all}");
    assert!(stdout.contains("Last command: "), "no `Last command:` on stdout\n{all}");
    // As lmp: the screen ends at the error (no wall time after it).
    assert!(!stdout.contains("Total wall time"), "wall time printed after the error\n{all}");
    let (file, line, col, src, caret_col, carets) = parse_report(&stderr);
    assert_eq!((file.as_str(), line, col), (e.file, e.line, e.col), "location\n{all}");
    assert_eq!(caret_col, col, "the caret starts under column {col}\n{all}");
    let underlined: String = src.chars().skip(col - 1).take(carets).collect();
    assert_eq!(underlined, e.word, "underlined text\n{all}");

    if lmp_here() {
        let ldir = tempfile::tempdir().unwrap();
        write_files(ldir.path(), deck, files);
        let lo = common::run_in(common::lmp(), ldir.path(), "deck.in", &[]);
        let ltext = common::text(&lo);
        match e.lmp {
            Lmp::Fails(msg) => {
                assert_eq!(lo.status.code(), Some(1), "lmp exit status\n{ltext}");
                assert!(ltext.lines().any(|l| l.starts_with("ERROR") && l.contains(msg)), "lmp's ERROR line should contain `{msg}`\n{ltext}");
            }
            Lmp::Accepts => assert!(lo.status.success(), "lmp was expected to accept this deck\n{ltext}"),
        }
    }
    (dir, stdout)
}

fn deck(body: &str) -> String {
    format!("{HEAD}{body}")
}

// ----- commands and keywords -----

#[test]
fn unknown_command_alone_on_a_line() {
    // The thesis' wrapped comment: `grain/grain` left alone on its line.
    fails(&deck("grain/grain\nread_data data\n"), &[], Expect {
        message: "Unknown command: grain/grain",
        file: "deck.in", line: 6, col: 1, word: "grain/grain",
        lmp: Lmp::Fails("Unknown command: grain/grain"),
    });
}

#[test]
fn lone_first_letter_of_a_split_command() {
    // Annex 3's `f` / `ix 1 libre nve/sphere`.
    fails(&deck("f\nix 1 all nve/sphere\n"), &[], Expect {
        message: "Unknown command: f",
        file: "deck.in", line: 6, col: 1, word: "f",
        lmp: Lmp::Fails("Unknown command: f"),
    });
}

#[test]
fn misspelt_pair_coeff_keyword() {
    fails(&deck("read_data data\npair_style granular\npair_coeff * * hooke 1000 0.5 tangentiel linear_history 300 0.5 0.3\n"), &[("data", DATA)], Expect {
        message: "Illegal pair_coeff command",
        file: "deck.in", line: 8, col: 31, word: "tangentiel",
        lmp: Lmp::Fails("Illegal pair_coeff command"),
    });
}

#[test]
fn misspelt_tangential_model() {
    fails(&deck("read_data data\npair_style granular\npair_coeff * * hooke 1000 0.5 tangential linear_histor 300 0.5 0.3\n"), &[("data", DATA)], Expect {
        message: "Illegal pair_coeff command, tangential model not recognized",
        file: "deck.in", line: 8, col: 42, word: "linear_histor",
        lmp: Lmp::Fails("Illegal pair_coeff command, tangential model not recognized"),
    });
}

#[test]
fn pair_coeff_split_over_two_lines() {
    // Annex 1/3: the tangential arguments wrapped onto the next line.
    fails(&deck("read_data data\npair_style granular\npair_coeff 1 1 hooke 1000 0.5 tangential linear_history 300\n0.5 0.3 damping mass_velocity\n"), &[("data", DATA)], Expect {
        message: "Illegal pair_coeff command, not enough parameters provided for tangential model",
        file: "deck.in", line: 8, col: 42, word: "linear_history",
        lmp: Lmp::Fails("Illegal pair_coeff command, not enough parameters provided for tangential model"),
    });
}

#[test]
fn misspelt_fix_gravity_keyword() {
    fails(&deck("read_data data\nfix 2 all gravity 1.0 vectr 0 0 -1\n"), &[("data", DATA)], Expect {
        message: "Illegal fix gravity command",
        file: "deck.in", line: 7, col: 23, word: "vectr",
        lmp: Lmp::Fails("Illegal fix gravity command"),
    });
}

#[test]
fn misspelt_fix_style() {
    fails(&deck("read_data data\nfix 1 all nve/spher\n"), &[("data", DATA)], Expect {
        message: "Unrecognized fix style 'nve/spher'",
        file: "deck.in", line: 7, col: 11, word: "nve/spher",
        lmp: Lmp::Fails("Unrecognized fix style 'nve/spher'"),
    });
}

#[test]
fn fix_on_a_missing_group() {
    // Annex 3's `parrois`.
    fails(&deck("read_data data\ngroup parois type 2\nfix 1 parrois nve/sphere\n"), &[("data", DATA)], Expect {
        message: "Could not find fix group ID",
        file: "deck.in", line: 8, col: 7, word: "parrois",
        lmp: Lmp::Fails("Could not find fix group ID"),
    });
}

#[test]
fn misspelt_dump_attribute() {
    fails(&deck("read_data data\ndump d all custom 10 d.txt id type x y z radus\n"), &[("data", DATA)], Expect {
        message: "Invalid attribute radus in dump custom command",
        file: "deck.in", line: 7, col: 42, word: "radus",
        lmp: Lmp::Fails("Invalid attribute radus in dump custom command"),
    });
}

#[test]
fn misspelt_dump_modify_keyword() {
    fails(&deck("read_data data\ndump d all custom 10 d.txt id x y z\ndump_modify d sortt id\n"), &[("data", DATA)], Expect {
        message: "Illegal dump_modify command",
        file: "deck.in", line: 8, col: 15, word: "sortt",
        lmp: Lmp::Fails("Illegal dump_modify command"),
    });
}

#[test]
fn unsupported_pair_style() {
    // lmp runs it (there is nothing to run); sablier is a granular engine only.
    fails(&deck("read_data data\npair_style lj/cut 2.5\n"), &[("data", DATA)], Expect {
        message: "pair_style lj/cut (not supported by sablier)",
        file: "deck.in", line: 7, col: 12, word: "lj/cut",
        lmp: Lmp::Accepts,
    });
}

#[test]
fn fix_move_linear_with_too_few_arguments() {
    fails(&deck("read_data data\nfix m all move linear 1 0\n"), &[("data", DATA)], Expect {
        message: "Illegal fix move command",
        file: "deck.in", line: 7, col: 25, word: "0",
        lmp: Lmp::Fails("Illegal fix move command"),
    });
}

#[test]
fn fix_move_variable_with_units_wrapped_away() {
    // Annex 1's `units` / `box` split.
    let body = "read_data data\nvariable z equal 0\nfix m all move variable NULL NULL v_z NULL NULL NULL units\nbox\n";
    fails(&deck(body), &[("data", DATA)], Expect {
        message: "Illegal fix move command",
        file: "deck.in", line: 8, col: 54, word: "units",
        lmp: Lmp::Fails("Illegal fix move command"),
    });
}

#[test]
fn run_before_the_box() {
    fails(&deck("run 10\n"), &[], Expect {
        message: "Run command before simulation box is defined",
        file: "deck.in", line: 6, col: 1, word: "run",
        lmp: Lmp::Fails("Run command before simulation box is defined"),
    });
}

#[test]
fn group_before_the_box() {
    // Annex 2 as printed.
    fails(&deck("group libre type 1\nread_data data\n"), &[("data", DATA)], Expect {
        message: "Group command before simulation box is defined",
        file: "deck.in", line: 6, col: 1, word: "group",
        lmp: Lmp::Fails("Group command before simulation box is defined"),
    });
}

// ----- quotes, variables, formulas, substitution -----

#[test]
fn unbalanced_quotes() {
    fails(&deck("print \"hello\n"), &[], Expect {
        message: "Unbalanced quotes in input line",
        file: "deck.in", line: 6, col: 7, word: "\"",
        lmp: Lmp::Fails("Unbalanced quotes in input line"),
    });
}

#[test]
fn quote_not_followed_by_white_space() {
    fails(&deck("print \"abc\"def\n"), &[], Expect {
        message: "Input line quote not followed by white-space",
        file: "deck.in", line: 6, col: 12, word: "d",
        lmp: Lmp::Fails("Input line quote not followed by white-space"),
    });
}

#[test]
fn undefined_variable_at_parse_time() {
    fails(&deck("variable n equal 5\nrun ${steps}\n"), &[], Expect {
        message: "Substitution for illegal variable steps",
        file: "deck.in", line: 7, col: 5, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable steps"),
    });
}

#[test]
fn undefined_variable_inside_quotes_of_print() {
    // Quoted text is substituted when print runs; the caret still points into the quotes.
    fails(&deck("print \"x ${undefined_v} y\"\n"), &[], Expect {
        message: "Substitution for illegal variable undefined_v",
        file: "deck.in", line: 6, col: 10, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable undefined_v"),
    });
}

#[test]
fn dollar_at_end_of_line() {
    // Annex 2's `$` / `{gammat_gg}` split: an empty variable name.
    fails(&deck("variable a equal 1\nprint ${a} $\n{a}\n"), &[], Expect {
        message: "Substitution for illegal variable ",
        file: "deck.in", line: 7, col: 12, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable  "),
    });
}

#[test]
fn missing_closing_brace() {
    fails(&deck("print ${abc\n"), &[], Expect {
        message: "Invalid variable name",
        file: "deck.in", line: 6, col: 7, word: "$",
        lmp: Lmp::Fails("Invalid variable name"),
    });
}

#[test]
fn bad_formula_reported_when_the_variable_is_used() {
    // LAMMPS stores the formula as text and parses it at first use: the error is on the `print` line.
    fails(&deck("variable a equal 1+*2\nprint \"$a\"\n"), &[], Expect {
        message: "Variable a: Invalid syntax in variable formula",
        file: "deck.in", line: 7, col: 8, word: "$",
        lmp: Lmp::Fails("Variable a: Invalid syntax in variable formula"),
    });
}

#[test]
fn divide_by_zero_in_a_variable() {
    fails(&deck("variable n equal 1/0\nvariable m equal v_n+1\nvariable s string ${m}\n"), &[], Expect {
        message: "Variable n: Divide by 0 in variable formula",
        file: "deck.in", line: 8, col: 19, word: "$",
        lmp: Lmp::Fails("Variable n: Divide by 0 in variable formula"),
    });
}

#[test]
fn bad_immediate_formula() {
    fails(&deck("print $(2+*3)\n"), &[], Expect {
        message: "Invalid syntax in variable formula",
        file: "deck.in", line: 6, col: 7, word: "$",
        lmp: Lmp::Fails("Invalid syntax in variable formula"),
    });
}

#[test]
fn reference_to_an_undefined_variable_in_a_formula() {
    fails(&deck("variable a equal v_b+1\nvariable x equal $a\n"), &[], Expect {
        message: "Invalid variable reference v_b in variable formula",
        file: "deck.in", line: 7, col: 18, word: "$",
        lmp: Lmp::Fails("Invalid variable reference v_b in variable formula"),
    });
}

#[test]
fn error_after_substitution_points_at_the_reference() {
    // The bad keyword comes from `${kw}`: the caret underlines the reference the user wrote.
    let body = "variable kw string tangentiel\nread_data data\npair_style granular\npair_coeff * * hooke 1000 0.5 ${kw} linear_history 300 0.5 0.3\n";
    fails(&deck(body), &[("data", DATA)], Expect {
        message: "Illegal pair_coeff command",
        file: "deck.in", line: 9, col: 31, word: "${kw}",
        lmp: Lmp::Fails("Illegal pair_coeff command"),
    });
}

#[test]
fn error_on_a_continued_line_points_at_the_physical_line() {
    let body = "read_data data\npair_style granular\npair_coeff * * hooke 1000 0.5 &\n    tangential linear_hist 300 0.5 0.3\n";
    fails(&deck(body), &[("data", DATA)], Expect {
        message: "Illegal pair_coeff command, tangential model not recognized",
        file: "deck.in", line: 9, col: 16, word: "linear_hist",
        lmp: Lmp::Fails("Illegal pair_coeff command, tangential model not recognized"),
    });
}

#[test]
fn error_after_several_continuations() {
    let body = "read_data data\ndump d all custom &\n  10 d.txt &\n  id x y zz\n";
    fails(&deck(body), &[("data", DATA)], Expect {
        message: "Invalid attribute zz in dump custom command",
        file: "deck.in", line: 9, col: 10, word: "zz",
        lmp: Lmp::Fails("Invalid attribute zz in dump custom command"),
    });
}

// ----- labels, jumps, loops, includes -----

#[test]
fn jump_to_a_missing_label() {
    fails(&deck("jump SELF nowhere\nprint after\n"), &[], Expect {
        message: "Label wasn't found in input script",
        file: "deck.in", line: 6, col: 11, word: "nowhere",
        lmp: Lmp::Fails("Label wasn't found in input script"),
    });
}

#[test]
fn next_on_an_exhausted_loop_skips_the_next_jump_only() {
    // lmp: after the exhausting `next`, the next `jump` executed is skipped (here not the line right after
    // `next`), once: the following `jump` is taken, and its label is missing.
    let body = "variable i loop 2\nlabel top\nprint \"iter $i\"\nnext i\nprint \"after next\"\njump SELF top\nprint \"after jump\"\njump SELF nolabel\nprint end\n";
    let (_dir, stdout) = fails(&deck(body), &[], Expect {
        message: "Label wasn't found in input script",
        file: "deck.in", line: 13, col: 11, word: "nolabel",
        lmp: Lmp::Fails("Label wasn't found in input script"),
    });
    let printed: Vec<&str> = stdout.lines().filter(|l| l.starts_with("iter") || l.starts_with("after")).collect();
    assert_eq!(printed, ["iter 1", "after next", "iter 2", "after next", "after jump"], "{stdout}");
}

#[test]
fn exhausted_loop_variable_is_deleted() {
    fails(&deck("variable i loop 1\nnext i\nprint \"i is $i\"\n"), &[], Expect {
        message: "Substitution for illegal variable i",
        file: "deck.in", line: 8, col: 13, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable i"),
    });
}

#[test]
fn include_of_a_missing_file() {
    let (_dir, stdout) = fails(&deck("include nothere.in\n"), &[], Expect {
        message: "Cannot open input script nothere.in: No such file or directory",
        file: "deck.in", line: 6, col: 9, word: "nothere.in",
        lmp: Lmp::Fails("Cannot open input script nothere.in: No such file or directory"),
    });
    assert!(!stdout.contains("os error"), "LAMMPS's wording, not Rust's: {stdout}");
}

#[test]
fn error_inside_an_included_file_names_that_file() {
    fails(&deck("include inc.in\nprint after\n"), &[("inc.in", "print ok\n\nbogus_cmd 1 2\n")], Expect {
        message: "Unknown command: bogus_cmd 1 2",
        file: "inc.in", line: 3, col: 1, word: "bogus_cmd",
        lmp: Lmp::Fails("Unknown command: bogus_cmd 1 2"),
    });
}

#[test]
fn error_on_a_continued_line_of_an_included_file() {
    let inc = "variable a equal 1\nprint &\n  \"${a} ${b}\"\n";
    fails(&deck("include inc.in\n"), &[("inc.in", inc)], Expect {
        message: "Substitution for illegal variable b",
        file: "inc.in", line: 3, col: 9, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable b"),
    });
}

// ----- data files -----

#[test]
fn read_data_of_a_missing_file() {
    fails(&deck("read_data missing.data\n"), &[], Expect {
        message: "Cannot open file missing.data: No such file or directory",
        file: "deck.in", line: 6, col: 11, word: "missing.data",
        lmp: Lmp::Fails("Cannot open file missing.data: No such file or directory"),
    });
}

#[test]
fn truncated_data_file() {
    let cut: String = DATA.lines().take(12).map(|l| format!("{l}\n")).collect();
    fails(&deck("read_data cut.data\n"), &[("cut.data", &cut)], Expect {
        message: "Incorrect atom format in data file",
        file: "deck.in", line: 6, col: 11, word: "cut.data",
        lmp: Lmp::Fails("Incorrect atom format in data file"),
    });
}

#[test]
fn data_file_ending_at_its_atoms_keyword() {
    let cut: String = DATA.lines().take(11).map(|l| format!("{l}\n")).collect();
    fails(&deck("read_data cut.data\n"), &[("cut.data", &cut)], Expect {
        message: "Unexpected end of data file",
        file: "deck.in", line: 6, col: 11, word: "cut.data",
        lmp: Lmp::Fails("Unexpected end of data file"),
    });
}

#[test]
fn data_file_with_velocities_before_atoms() {
    // LAMMPS reads the sections in the file's order, and velocities need their atoms.
    let d = DATA.replace("Atoms # sphere", "Velocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n3 0 0 0 0 0 0\n\nAtoms # sphere");
    fails(&deck("read_data vel.data\n"), &[("vel.data", &d)], Expect {
        message: "Must read Atoms before Velocities",
        file: "deck.in", line: 6, col: 11, word: "vel.data",
        lmp: Lmp::Fails("Must read Atoms before Velocities"),
    });
}

#[test]
fn data_file_declares_more_atoms_than_it_has() {
    let d = DATA.replace("3 atoms", "4 atoms");
    fails(&deck("read_data count.data\n"), &[("count.data", &d)], Expect {
        message: "Incorrect atom format in data file",
        file: "deck.in", line: 6, col: 11, word: "count.data",
        lmp: Lmp::Fails("Incorrect atom format in data file"),
    });
}

#[test]
fn data_file_declares_fewer_atoms_than_it_has() {
    // lmp reads two atoms and silently ignores the third row; sablier refuses the mismatch.
    let d = DATA.replace("3 atoms", "2 atoms");
    fails(&deck("read_data count.data\n"), &[("count.data", &d)], Expect {
        message: "(data file count.data, line 14)",
        file: "deck.in", line: 6, col: 11, word: "count.data",
        lmp: Lmp::Accepts,
    });
}

#[test]
fn duplicate_atom_ids() {
    // lmp 2021 accepts duplicate ids in read_data (its atom map keeps one); sablier refuses them.
    let d = DATA.replace("2 1 1.0 1.0 2.5", "1 1 1.0 1.0 2.5");
    fails(&deck(&format!("read_data dup.data\n{PHYSICS}run 1\n")), &[("dup.data", &d)], Expect {
        message: "Duplicate atom ID 1 in data file (data file dup.data, line 13)",
        file: "deck.in", line: 6, col: 11, word: "dup.data",
        lmp: Lmp::Accepts,
    });
}

#[test]
fn negative_diameter() {
    // lmp 2021 reads and runs a negative diameter; sablier refuses it.
    let d = DATA.replace("2 1 1.0 1.0 2.5", "2 1 -1.0 1.0 2.5");
    fails(&deck(&format!("read_data neg.data\n{PHYSICS}run 1\n")), &[("neg.data", &d)], Expect {
        message: "Invalid diameter in Atoms section of data file (data file neg.data, line 13)",
        file: "deck.in", line: 6, col: 11, word: "neg.data",
        lmp: Lmp::Accepts,
    });
}

#[test]
fn nan_coordinate() {
    let d = DATA.replace("2 1 1.0 1.0 2.5 1.0 1.0", "2 1 1.0 1.0 2.5 nan 1.0");
    fails(&deck("read_data nan.data\n"), &[("nan.data", &d)], Expect {
        message: "Expected floating point parameter instead of 'nan' in input script or data file",
        file: "deck.in", line: 6, col: 11, word: "nan.data",
        lmp: Lmp::Fails("Expected floating point parameter instead of 'nan' in input script or data file"),
    });
}

#[test]
fn atom_outside_a_non_periodic_box() {
    let d = DATA.replace("3 2 1.0 1.0 1.0 2.5 1.0", "3 2 1.0 1.0 1.0 2.5 7.0");
    fails(&deck("read_data out.data\n"), &[("out.data", &d)], Expect {
        message: "Did not assign all atoms correctly",
        file: "deck.in", line: 6, col: 11, word: "out.data",
        lmp: Lmp::Fails("Did not assign all atoms correctly"),
    });
}

// ----- outputs -----

#[test]
fn unwritable_dump_folder() {
    // LAMMPS fails at `run` (the dump opens its file there); the location is the file name in `dump`.
    let body = format!("read_data data\n{PHYSICS}dump d all custom 10 nodir/sub/d.*.txt id x y z\nrun 10\n");
    fails(&deck(&body), &[("data", DATA)], Expect {
        message: "Cannot open dump file nodir/sub/d.0.txt: No such file or directory",
        file: "deck.in", line: 10, col: 22, word: "nodir/sub/d.*.txt",
        lmp: Lmp::Fails("Cannot open dump file"),
    });
}

#[test]
fn output_written_before_an_error_is_complete() {
    // A dump of steps 0, 10 and 20, a fix print file and a print file, then an unknown command.
    let body = format!(
        "read_data data\n{PHYSICS}dump d all custom 10 dump.*.txt id type x y z\nfix p all print 10 \"step $(step)\" file fp.txt\nprint \"before\" file pr.txt\nrun 20\nbogus\n"
    );
    let (dir, _) = fails(&deck(&body), &[("data", DATA)], Expect {
        message: "Unknown command: bogus",
        file: "deck.in", line: 14, col: 1, word: "bogus",
        lmp: Lmp::Fails("Unknown command: bogus"),
    });
    for step in [0, 10, 20] {
        let t = std::fs::read_to_string(dir.path().join(format!("dump.{step}.txt"))).unwrap();
        let l: Vec<&str> = t.lines().collect();
        assert_eq!(l.len(), 9 + 3, "dump.{step}.txt has its header and 3 atoms:\n{t}");
        assert_eq!((l[0], l[1], l[3]), ("ITEM: TIMESTEP", step.to_string().as_str(), "3"));
        assert_eq!(l[8], "ITEM: ATOMS id type x y z");
        assert!(t.ends_with('\n'));
    }
    let fp = std::fs::read_to_string(dir.path().join("fp.txt")).unwrap();
    assert_eq!(fp, "# Fix print output for fix p\nstep 0\nstep 10\nstep 20\n");
    assert_eq!(std::fs::read_to_string(dir.path().join("pr.txt")).unwrap(), "before\n");
}

#[test]
fn output_written_before_an_error_inside_a_run_is_complete() {
    // Atom 1 leaves the fixed z boundary; LAMMPS notices at the last thermo line (step 20).
    let d = format!("{DATA}\nVelocities\n\n1 0 0 -200 0 0 0\n2 0 0 0 0 0 0\n3 0 0 0 0 0 0\n");
    let body = format!("read_data v.data\n{PHYSICS}timestep 1e-3\ndump d all custom 1 dump.*.txt id type x y z\nfix p all print 2 \"step $(step)\" file fp.txt\nrun 20\n");
    let (dir, _) = fails(&deck(&body), &[("v.data", &d)], Expect {
        message: "Lost atoms: original 3 current 2",
        file: "deck.in", line: 13, col: 1, word: "run",
        lmp: Lmp::Fails("Lost atoms: original 3 current 2"),
    });
    for step in 0..=20 {
        let t = std::fs::read_to_string(dir.path().join(format!("dump.{step}.txt"))).unwrap();
        let n: usize = t.lines().nth(3).unwrap().parse().unwrap();
        assert_eq!(t.lines().count(), 9 + n, "dump.{step}.txt is complete:\n{t}");
    }
    let fp = std::fs::read_to_string(dir.path().join("fp.txt")).unwrap();
    assert_eq!(fp.lines().last(), Some("step 20"), "{fp}");
    assert_eq!(fp.lines().count(), 1 + 11);
}

#[test]
fn undefined_variable_in_an_if_condition() {
    fails(&deck("variable a equal 1\nif \"${a} > ${c}\" then \"print yes\"\n"), &[], Expect {
        message: "Substitution for illegal variable c",
        file: "deck.in", line: 7, col: 12, word: "$",
        lmp: Lmp::Fails("Substitution for illegal variable c"),
    });
}

#[test]
fn print_to_a_file_in_a_missing_folder() {
    let (_dir, stdout) = fails(&deck("print \"x\" file nodir/f.txt\n"), &[], Expect {
        message: "Cannot open print file nodir/f.txt: No such file or directory",
        file: "deck.in", line: 6, col: 16, word: "nodir/f.txt",
        lmp: Lmp::Fails("Cannot open print file nodir/f.txt: No such file or directory"),
    });
    assert!(!stdout.contains("os error"), "{stdout}");
}

// ----- the thesis decks as printed -----

/// LAMMPS's message without `ERROR: ` / `ERROR on proc 0: ` and the `(src/...)` suffix.
fn lammps_message(error_line: &str) -> &str {
    let m = error_line.strip_prefix("ERROR on proc 0: ").or_else(|| error_line.strip_prefix("ERROR: ")).unwrap_or(error_line);
    match m.rfind(" (src/") {
        Some(k) => &m[..k],
        None => m,
    }
}

#[test]
fn as_printed_thesis_decks_fail_where_lmp_fails() {
    // reference/as-printed-verdicts.json records, per deck, the data file lmp was given, its exit status,
    // its ERROR line and `Last command:`. The first error line is the physical line of that last command.
    let root = common::root();
    let verdicts: Value = serde_json::from_str(&std::fs::read_to_string(root.join("reference/as-printed-verdicts.json")).unwrap()).unwrap();
    let decks = verdicts["decks"].as_object().unwrap();
    assert_eq!(decks.len(), 3);
    for (name, v) in decks {
        let v = &v["as_printed"];
        let (data, source) = v["data_file"].as_str().unwrap().split_once(" (copy of ").unwrap();
        let source = source.trim_end_matches(')');
        let dir = tempfile::tempdir().unwrap();
        let text = std::fs::read_to_string(root.join("inputs/as-printed").join(name)).unwrap();
        std::fs::write(dir.path().join(name), &text).unwrap();
        std::fs::copy(root.join(source), dir.path().join(data)).unwrap();

        let last = v["last_command"].as_str().unwrap();
        let lines: Vec<usize> = text.lines().enumerate().filter(|(_, l)| l.trim_end() == last).map(|(k, _)| k + 1).collect();
        assert_eq!(lines.len(), 1, "{name}: `{last}` should be one physical line, found at {lines:?}");
        let line = lines[0];
        let message = lammps_message(v["error"].as_str().unwrap());
        assert_eq!(v["exit_status"].as_i64(), Some(1));

        let o = common::run_in(common::sablier(), dir.path(), name, &[]);
        let all = common::text(&o);
        assert_eq!(o.status.code(), Some(1), "{name}\n{all}");
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(stdout.contains(&format!("ERROR: {message}\nLast command: {last}\n")), "{name}: lmp said `{message}` after `{last}`\n{all}");
        let stderr = String::from_utf8_lossy(&o.stderr);
        let (file, l, _, src, _, _) = parse_report(&stderr);
        assert_eq!((file.as_str(), l), (name.as_str(), line), "{name}: first error line\n{all}");
        assert_eq!(src.trim_end(), last);
        assert_eq!(stderr.matches("error: ").count(), 1, "one error, the first:\n{stderr}");

        if lmp_here() {
            // The recorded verdict still holds for this lmp.
            let lo = common::run_in(common::lmp(), dir.path(), name, &[]);
            let lt = common::text(&lo);
            assert_eq!(lo.status.code(), Some(1), "{name}\n{lt}");
            assert!(lt.contains(&format!("{message} (src/")) && lt.contains(&format!("Last command: {last}")), "{name}\n{lt}");
        }
    }
}

#[test]
fn processors_grid_for_more_than_one_process() {
    // A deck written for 4 MPI ranks: serial lmp stops at once, so does sablier (one process).
    fails(&deck("processors 2 2 1\nread_data data\n"), &[("data", DATA)], Expect {
        message: "Specified processors != physical processors",
        file: "deck.in", line: 6, col: 12, word: "2",
        lmp: Lmp::Fails("Specified processors != physical processors"),
    });
    // With a `*` beside it lmp fails only when the box is made (here at read_data); sablier says it at the
    // processors line, with lmp's message.
    fails(&deck("processors 2 * *\nread_data data\n"), &[("data", DATA)], Expect {
        message: "Could not create 3d grid of processors",
        file: "deck.in", line: 6, col: 12, word: "2",
        lmp: Lmp::Fails("Could not create 3d grid of processors"),
    });
}

#[test]
fn processors_keywords_are_checked_not_ignored() {
    fails(&deck("processors * * 1 bogus\nread_data data\n"), &[("data", DATA)], Expect {
        message: "Illegal processors command",
        file: "deck.in", line: 6, col: 18, word: "bogus",
        lmp: Lmp::Fails("Illegal processors command"),
    });
    // `file` writes the process map in lmp; sablier does not write it, so it refuses rather than skip it.
    fails(&deck("processors * * 1 file procs.txt\nread_data data\n"), &[("data", DATA)], Expect {
        message: "processors keyword file",
        file: "deck.in", line: 6, col: 18, word: "file",
        lmp: Lmp::Accepts,
    });
}

/// A box a million cutoffs wide: LAMMPS refuses to make ~1e15 sort bins; sablier used to try to allocate them
/// and abort.
#[test]
fn box_too_large_for_the_sort_bins() {
    let body = "region box block 0 1e5 0 1e5 0 1e5 units box\ncreate_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5 units box\n\
                set type 1 diameter 0.01\nset type 1 density 2500\n";
    fails(&deck(&format!("{body}{PHYSICS}run 10\n")), &[], Expect {
        message: "Too many atom sorting bins",
        file: "deck.in", line: 14, col: 1, word: "run",
        lmp: Lmp::Fails("Too many atom sorting bins"),
    });
}

/// No pair style: no neighbor cutoff to size the sort bins by, so LAMMPS turns sorting off with a warning (sablier
/// used to size bins by the skin alone: 8e12 bins in this 10 m box, an allocation abort). The falling sphere's
/// thermo lines are lmp's.
#[test]
fn no_pair_style_runs_without_sorting() {
    let d = deck("region box block 0 10 0 10 0 10 units box\ncreate_box 1 box\ncreate_atoms 1 single 0.5 0.5 0.5 units box\n\
                  set type 1 diameter 0.01\nset type 1 density 2500\nfix 1 all nve/sphere\nfix 2 all gravity 9.81 vector 0 0 -1\n\
                  variable z equal bound(all,zmin)\nthermo_style custom step v_z\nthermo_modify format float %.17g\nthermo 500\nrun 1000\nrun 1000\n");
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path(), &d, &[]);
    // The thermo rows: the lines between a `Step` header and `Loop time`.
    let thermo = |o: &std::process::Output| -> Vec<String> {
        let (mut rows, mut on) = (Vec::new(), false);
        for l in String::from_utf8_lossy(&o.stdout).lines() {
            if l.starts_with("Step") {
                on = true;
            } else if l.starts_with("Loop time") {
                on = false;
            } else if on {
                rows.push(l.to_string());
            }
        }
        rows
    };
    let out = common::run_in(common::sablier(), dir.path(), "deck.in", &[]);
    let text = common::text(&out);
    assert_eq!(out.status.code(), Some(0), "{text}");
    assert_eq!(text.matches("WARNING: No pairwise cutoff or binsize set. Atom sorting therefore disabled.").count(), 1, "{text}");
    let ours = thermo(&out);
    assert_eq!(ours.len(), 6, "{text}");
    if lmp_here() {
        let l = common::run_in(common::lmp(), dir.path(), "deck.in", &[]);
        assert!(l.status.success(), "{}", common::text(&l));
        assert_eq!(ours, thermo(&l));
    }
}

/// Mixing an unset 1-2 pair whose i-i and j-j differ only in `limit_damping`: LAMMPS compares the models, not
/// that flag, and runs; so does sablier (the mixed pair takes limit_damping, as current LAMMPS mixes it, with the
/// mixing warning). Different damping models are still LAMMPS's error.
#[test]
fn limit_damping_alone_does_not_stop_mixing() {
    let data = DATA;
    let ok = deck("read_data data\npair_style granular\npair_coeff 1 1 hooke 1000 0.5 tangential linear_history 300 0.5 0.3\n\
                   pair_coeff 2 2 hooke 1000 0.5 tangential linear_history 300 0.5 0.3 limit_damping\nfix 1 all nve/sphere\nrun 10\n");
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path(), &ok, &[("data", data)]);
    let o = common::run_in(common::sablier(), dir.path(), "deck.in", &[]);
    let t = common::text(&o);
    assert_eq!(o.status.code(), Some(0), "{t}");
    assert!(t.contains("pair 1-2 is not set by any pair_coeff line") && t.contains(" limit_damping (geometric means of 1-1 and 2-2)"), "{t}");
    if lmp_here() {
        let l = common::run_in(common::lmp(), dir.path(), "deck.in", &[]);
        assert!(l.status.success(), "{}", common::text(&l));
    }
    fails(&deck("read_data data\npair_style granular\npair_coeff 1 1 hooke 1000 0.5 tangential linear_history 300 0.5 0.3\n\
                 pair_coeff 2 2 hooke 1000 0.5 tangential linear_history 300 0.5 0.3 damping tsuji\nfix 1 all nve/sphere\nrun 10\n"), &[("data", data)], Expect {
        message: "Granular pair style functional forms are different, cannot mix coefficients for types 1 and 2",
        file: "deck.in", line: 11, col: 1, word: "run",
        lmp: Lmp::Fails("Granular pair style functional forms are different"),
    });
}

/// LAMMPS's neighbor-bin refusals (`NBinStandard::setup_bins`). An overlap of half a diameter with kn = 1e25 flings
/// an atom 5e16 up a shrink-wrapped side in one step: lmp stops at the next re-neighboring with "Domain too large
/// for neighbor bins"; sablier aborted (exit 134) allocating 1e17 bins. And a box 0.004 thick for a cutoff of ~1:
/// bins 125 times shorter than wanted.
#[test]
fn boxes_lammps_cannot_bin() {
    let flung = "units si\natom_style sphere\natom_modify map array\nboundary p p m\ncomm_modify vel yes\n\
                 region box block 0 4 0 4 0 4 units box\ncreate_box 1 box\ncreate_atoms 1 single 1 1 1 units box\n\
                 create_atoms 1 single 1 1 1.5 units box\nset type 1 diameter 1\nset type 1 density 1\n\
                 pair_style granular\npair_coeff * * hooke 1e25 1 tangential linear_history 300 1 0.5\nfix 1 all nve/sphere\n\
                 timestep 1e-4\nneigh_modify delay 0\nrun 3\n";
    let (_, stdout) = fails(flung, &[], Expect {
        message: "Domain too large for neighbor bins",
        file: "deck.in", line: 17, col: 1, word: "run",
        lmp: Lmp::Fails("Domain too large for neighbor bins"),
    });
    assert!(stdout.lines().any(|l| l.trim_start().starts_with("0 ")), "the setup's thermo line comes first\n{stdout}");
    let thin = "region box block 0 4 0 4 0 0.004 units box\ncreate_box 1 box\ncreate_atoms 1 single 1 1 0.002 units box\n\
                set type 1 diameter 1\nset type 1 density 2500\n";
    fails(&deck(&format!("{thin}{PHYSICS}run 10\n")), &[], Expect {
        message: "Cannot use neighbor bins - box size << cutoff",
        file: "deck.in", line: 14, col: 1, word: "run",
        lmp: Lmp::Fails("Cannot use neighbor bins - box size << cutoff"),
    });
}

/// `comm_modify group` must name `atom_modify first`'s group, which sablier keeps at all (it refuses another):
/// LAMMPS's two errors, for a group that does not exist and for one that does; `group all` and `mode` pass.
#[test]
fn comm_modify_group_other_than_all_is_lammps_error() {
    fails(&deck("comm_modify group g1\nread_data data\n"), &[("data", DATA)], Expect {
        message: "Invalid group in comm_modify command",
        file: "deck.in", line: 6, col: 19, word: "g1",
        lmp: Lmp::Fails("Invalid group in comm_modify command"),
    });
    fails(&deck("read_data data\ngroup g1 id 1\ncomm_modify mode single group all\ncomm_modify group g1\n"), &[("data", DATA)], Expect {
        message: "Comm_modify group != atom_modify first group",
        file: "deck.in", line: 9, col: 19, word: "g1",
        lmp: Lmp::Fails("Comm_modify group != atom_modify first group"),
    });
}

/// `newton off` sets the bond setting too, which LAMMPS refuses to change once the box exists; `newton off on`
/// (pair off, bond on) passes.
#[test]
fn newton_bond_change_after_the_box() {
    fails(&deck("read_data data\nnewton off\n"), &[("data", DATA)], Expect {
        message: "Newton bond change after simulation box is defined",
        file: "deck.in", line: 7, col: 1, word: "newton",
        lmp: Lmp::Fails("Newton bond change after simulation box is defined"),
    });
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path(), &deck(&format!("read_data data\nnewton off on\n{PHYSICS}run 0\n")), &[("data", DATA)]);
    let o = common::run_in(common::sablier(), dir.path(), "deck.in", &[]);
    assert!(o.status.success(), "{}", common::text(&o));
}
