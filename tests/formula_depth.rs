//! Deeply nested formulas (issue 24): `lmp` evaluates a thousand nested parentheses; sablier refused more than
//! 200. The binary now runs decks on a thread with room for `script::formula::DEEP` levels, and beyond that says
//! "Formula nested too deeply" (exit 1) instead of overflowing its stack.

mod common;

fn deck(levels: usize) -> String {
    format!("variable a equal {}1+1{}\nprint \"a = ${{a}}\"\n", "(".repeat(levels), ")".repeat(levels))
}

#[test]
fn a_thousand_nested_parentheses_evaluate_as_in_lmp() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), deck(1000)).unwrap();
    let o = common::sablier().current_dir(t.path()).args(["-in", "d.in", "-log", "none", "-echo", "none"]).output().unwrap();
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).lines().any(|l| l == "a = 2"), "{}", common::text(&o));
    if common::lmp_available() {
        let l = common::lmp().current_dir(t.path()).args(["-in", "d.in", "-log", "none", "-echo", "none"]).output().unwrap();
        assert!(String::from_utf8_lossy(&l.stdout).lines().any(|l| l == "a = 2"), "{}", common::text(&l));
    }
}

#[test]
fn nesting_beyond_the_limit_is_an_error_not_a_stack_overflow() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), deck(100_000)).unwrap();
    let o = common::sablier().current_dir(t.path()).args(["-in", "d.in", "-log", "none", "-echo", "none"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", common::text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains("error: Variable a: Formula nested too deeply"), "{}", common::text(&o));
}
