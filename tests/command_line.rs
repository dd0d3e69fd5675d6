//! Typos on the command line stop before anything runs (issue 24): `--threads 0` or 100000, a `-var` name that
//! is not a name (`-var a=7,8 -log none` swallowed `-log none` as values; `lmp` rejects the name), an
//! `--override` of a variable the deck does not define (the run started with the deck's own value); and
//! `sablier help` is `--help`, which lists LAMMPS's single-dash options.

mod common;

use std::path::Path;
use std::process::Output;

const DECK: &str = "variable nCyc equal 3\nvariable delT equal 1e-4\nprint \"nCyc = ${nCyc}\"\n";

fn run(dir: &Path, args: &[&str]) -> Output {
    common::sablier().current_dir(dir).args(args).output().unwrap()
}

fn fails_with(o: &Output, want: &str) {
    let all = common::text(o);
    assert_eq!(o.status.code(), Some(1), "{all}");
    let err = String::from_utf8_lossy(&o.stderr).lines().find(|l| l.starts_with("error: ")).map(String::from).unwrap_or_default();
    assert_eq!(err, format!("error: {want}"), "{all}");
    assert!(!String::from_utf8_lossy(&o.stdout).contains("nCyc ="), "the deck ran:\n{all}");
}

#[test]
fn thread_counts_of_zero_and_a_hundred_thousand_are_refused() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), DECK).unwrap();
    fails_with(&run(t.path(), &["--threads", "0", "-in", "d.in", "-log", "none"]), "--threads 0: at least one thread (the one that runs the deck)");
    fails_with(&run(t.path(), &["--threads", "100000", "-in", "d.in", "-log", "none"]), "--threads 100000: at most 1024");
}

#[test]
fn a_var_name_with_an_equals_sign_is_refused_as_lmp_does() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), DECK).unwrap();
    fails_with(&run(t.path(), &["-var", "a=7,8", "-log", "none", "-in", "d.in"]), "Variable name 'a=7,8' must have only alphanumeric characters or underscores (from -var a=7,8)");
    assert!(!t.path().join("log.lammps").exists(), "-log none was taken as a value of the variable");
    if common::lmp_available() {
        let o = common::lmp().current_dir(t.path()).args(["-var", "a=7,8", "-log", "none", "-in", "d.in"]).output().unwrap();
        assert!(common::text(&o).contains("Variable name 'a=7,8' must have only alphanumeric characters or underscores"), "{}", common::text(&o));
    }
}

#[test]
fn an_override_of_no_variable_of_the_deck_is_an_error_naming_them() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), DECK).unwrap();
    fails_with(
        &run(t.path(), &["-in", "d.in", "-log", "none", "--override", "nCycc=1"]),
        "--override nCycc=1: d.in defines no variable `nCycc` (did you mean `nCyc`?); its variables: nCyc delT",
    );
    // A deck that includes another file may define it there: a warning, and the run goes on.
    std::fs::write(t.path().join("more.in"), "variable extra equal 2\n").unwrap();
    std::fs::write(t.path().join("i.in"), format!("include more.in\n{DECK}")).unwrap();
    let o = run(t.path(), &["-in", "i.in", "-log", "none", "--override", "extra=5"]);
    assert!(o.status.success(), "{}", common::text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("warning: --override extra=5: i.in defines no variable `extra`"), "{}", common::text(&o));
    let o = run(t.path(), &["-in", "d.in", "-log", "none", "--override", "nCyc=7"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("nCyc = 7"), "{}", common::text(&o));
}

#[test]
fn help_is_a_subcommand_and_lists_the_lammps_options() {
    let t = tempfile::tempdir().unwrap();
    let o = run(t.path(), &["help"]);
    assert!(o.status.success(), "{}", common::text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("Usage: sablier") && out.contains("-var NAME VALUE"), "{out}");
    let o = run(t.path(), &["help", "analyze"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("Usage: sablier analyze"), "{}", common::text(&o));
}

/// A log that stops being written (a full disk, here /dev/full): lmp exits 0 with its log cut short and no word;
/// sablier runs the deck to its end, then says so and exits 1.
#[test]
fn a_log_on_a_full_disk_is_reported_at_the_end() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), DECK).unwrap();
    let o = run(t.path(), &["-in", "d.in", "-log", "/dev/full"]);
    assert_eq!(o.status.code(), Some(1), "{}", common::text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("nCyc = 3"), "the deck did not run:\n{}", common::text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("error: cannot write the log file /dev/full: No space left on device; it is cut short"), "{}", common::text(&o));
}
