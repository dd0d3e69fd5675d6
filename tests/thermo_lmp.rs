//! Thermo keywords against lmp where the thermo line and formulas meet: `thermo_modify norm` applies to the
//! extensive keywords (ke, etotal, pe, ...) in equal-style variables and `$()` as in the columns, and a new
//! `thermo_style` drops the earlier thermo_modify settings with LAMMPS's warning. Compared: thermo rows,
//! printed lines and WARNING lines (without lmp's source location), byte for byte.

mod common;

use common::*;

const HEAD: &str = "units lj\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\nregion box block 0 6 0 6 0 12 units box\n\
                    create_box 1 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\ncreate_atoms 1 region fill\nset type 1 diameter 0.9\n\
                    pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
                    fix 1 all nve/sphere\ntimestep 1e-4\nvelocity all create 0.5 777\n";

/// The lines both programs must agree on: thermo rows (after a `Step` header), `P ...` prints and warnings.
fn compared(deck: &str, prog: std::process::Command) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let o = run_in(prog, dir.path(), "deck.in", &[]);
    assert!(o.status.success(), "{}", text(&o));
    let mut out = Vec::new();
    let mut rows = false;
    for l in String::from_utf8_lossy(&o.stdout).lines() {
        if l.starts_with("Step") {
            rows = true;
            out.push(l.to_string());
        } else if l.starts_with("Loop time") {
            rows = false;
        } else if rows || l.starts_with("P ") {
            out.push(l.to_string());
        } else if let Some(w) = l.strip_prefix("WARNING: ") {
            out.push(format!("WARNING: {}", w.split(" (src/").next().unwrap()));
        }
    }
    out
}

#[test]
fn norm_reaches_keywords_in_formulas_and_a_new_style_resets_it() {
    if !lmp_available() {
        return;
    }
    let deck = format!(
        "{HEAD}variable k equal ke\nvariable e equal etotal\nthermo_style custom step ke v_k etotal v_e pe\nrun 20\n\
         print \"P $(ke) $(etotal:%.12g) ${{k}} $(pe)\"\nthermo_modify norm no\nrun 0\nprint \"P $(ke) $(etotal:%.12g) ${{k}}\"\n\
         thermo_modify format float %.10f\nthermo_style custom step ke v_k\nrun 0\nprint \"P $(ke) ${{k}}\"\n"
    );
    let (l, s) = (compared(&deck, lmp()), compared(&deck, sablier()));
    assert!(l.iter().filter(|x| x.starts_with("P ")).count() == 3 && l.iter().any(|x| x.starts_with("WARNING: New thermo_style")), "{l:#?}");
    assert_eq!(s, l);
}
