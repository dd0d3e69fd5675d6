//! The bad-input corpus of `tests/bad_input/`: malformed data files (inverted or NaN box, NaN/inf
//! numbers, wrong counts, unknown sections, binary bytes, an empty file ...) and decks (a loop whose
//! variable never advances, a dump in a missing folder, restart misuse, run keywords, quotes, self
//! include ...). Each deck ends with the expectation it is held to:
//!
//! ```text
//! # error: <text of sablier's `error:` line>
//! # at: <file>:<line>:<col> <the underlined word>
//! # lmp: fails <text of lmp's ERROR line> | accepts: <why sablier is stricter> | hangs: <what lmp does>
//! ```
//!
//! sablier must exit with status 1 (a panic is 101, a hang is killed after 20 s), print the message and
//! locate it with a caret under the word. Where `lmp` is on PATH its verdict is checked too, so the
//! corpus stays honest about where sablier follows LAMMPS and where it is deliberately stricter.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

struct Expect {
    error: String,
    file: String,
    line: usize,
    col: usize,
    word: String,
    lmp: String,
}

fn expectation(deck: &str) -> Expect {
    let field = |key: &str| -> String {
        let tag = format!("# {}: ", key);
        deck.lines().rev().find_map(|l| l.strip_prefix(&tag)).unwrap_or_else(|| panic!("no `{}` line", tag)).to_string()
    };
    let at = field("at");
    let (loc, word) = at.split_once(' ').unwrap();
    let mut p = loc.rsplitn(3, ':');
    let col = p.next().unwrap().parse().unwrap();
    let line = p.next().unwrap().parse().unwrap();
    Expect { error: field("error"), file: p.next().unwrap().to_string(), line, col, word: word.to_string(), lmp: field("lmp") }
}

/// Runs with a deadline: a malformed input must never make a program hang.
fn run_bounded(mut cmd: Command, secs: u64) -> Option<std::process::Output> {
    let mut child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let t0 = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return Some(child.wait_with_output().unwrap());
        }
        if t0.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn check_case(dir: &Path, name: &str, with_lmp: bool) -> Result<(), String> {
    let deck = std::fs::read_to_string(dir.join(name)).map_err(|e| e.to_string())?;
    let e = expectation(&deck);
    let mut cmd = common::sablier();
    cmd.current_dir(dir).args(["-in", name, "-log", "none", "-echo", "none"]);
    let out = run_bounded(cmd, 20).ok_or("sablier did not finish within 20 s")?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let all = format!("--- stdout\n{stdout}--- stderr\n{stderr}");
    if out.status.code() != Some(1) || stderr.contains("panicked") {
        return Err(format!("exit status {:?} (101 is a panic)\n{all}", out.status.code()));
    }
    let lines: Vec<&str> = stderr.lines().collect();
    let first = lines.iter().find(|l| l.starts_with("error: ")).ok_or(format!("no `error:` line\n{all}"))?;
    if first[7..] != e.error {
        return Err(format!("error line `{}`, expected `{}`", &first[7..], e.error));
    }
    let k = lines.iter().position(|l| l.trim_start().starts_with("--> ")).ok_or(format!("no location\n{all}"))?;
    let loc = format!("{}:{}:{}", e.file, e.line, e.col);
    if lines[k].trim_start() != format!("--> {loc}") {
        return Err(format!("located at `{}`, expected {loc}", lines[k].trim()));
    }
    let src = lines.get(k + 2).and_then(|l| l.split_once(" | ")).map(|p| p.1).ok_or("no source line")?;
    let carets = lines.get(k + 3).and_then(|l| l.split_once(" | ")).map(|p| p.1).ok_or("no caret line")?;
    let start = carets.chars().take_while(|c| *c == ' ' || *c == '\t').count();
    let n = carets.chars().skip(start).take_while(|c| *c == '^').count();
    let under: String = src.chars().skip(start).take(n).collect();
    if start + 1 != e.col || under != e.word {
        return Err(format!("carets at column {} under `{under}`, expected column {} under `{}`", start + 1, e.col, e.word));
    }
    if !stdout.lines().any(|l| l.starts_with("ERROR: ")) {
        return Err(format!("no LAMMPS-style ERROR line on stdout\n{all}"));
    }
    if with_lmp && !e.lmp.starts_with("hangs") {
        let mut l = common::lmp();
        l.current_dir(dir).args(["-in", name, "-log", "none", "-echo", "none"]);
        let lo = run_bounded(l, 30).ok_or("lmp did not finish")?;
        let lt = String::from_utf8_lossy(&lo.stdout).into_owned() + &String::from_utf8_lossy(&lo.stderr);
        if let Some(msg) = e.lmp.strip_prefix("fails ") {
            if lo.status.code() != Some(1) || !lt.lines().any(|x| x.starts_with("ERROR") && x.contains(msg)) {
                return Err(format!("lmp was expected to fail with `{msg}`:\n{lt}"));
            }
        } else if e.lmp.starts_with("accepts") && !lo.status.success() {
            return Err(format!("lmp was expected to accept this input:\n{lt}"));
        }
    }
    Ok(())
}

#[test]
fn every_malformed_input_is_a_located_error() {
    let src = common::root().join("tests/bad_input");
    let tmp = tempfile::tempdir().unwrap();
    // Each case runs in a copy of the folder, so decks find their data files and write nowhere else.
    for entry in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(entry.path(), tmp.path().join(entry.file_name())).unwrap();
    }
    let mut names: Vec<String> = std::fs::read_dir(&src).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n.ends_with(".in")).collect();
    names.sort();
    assert!(names.len() >= 38, "the corpus lost cases: {}", names.len());
    let with_lmp = common::lmp_available();
    let failures: Vec<String> = names.iter().filter_map(|n| check_case(tmp.path(), n, with_lmp).err().map(|e| format!("{n}: {e}"))).collect();
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), names.len(), failures.join("\n\n"));
}
