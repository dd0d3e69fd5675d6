//! A deck with no atoms yet (issue 24): `lmp` runs it, its neighbor cutoff 0 (`Neighbor::init` adds the skin only
//! to a positive pair cutoff) and its bins as long as the box; sablier added the skin anyway, asked for bins of
//! 0.5 mm in a 10 m box of `units si` and refused the run with "Too many neighbor bins".

mod common;

const DECK: &str = "units si
atom_style sphere
boundary p p f
region box block 0 10 0 10 0 10
create_box 1 box
pair_style granular
pair_coeff * * hooke 2e5 5.0 tangential linear_history 6e4 200 0.3 damping mass_velocity
comm_modify vel yes
timestep 1e-6
fix 1 all nve/sphere
run 10
";

#[test]
fn an_empty_ten_metre_box_in_si_units_runs_as_in_lmp() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("d.in"), DECK).unwrap();
    let o = common::sablier().current_dir(t.path()).args(["-in", "d.in", "-log", "none", "-echo", "none"]).output().unwrap();
    let out = common::text(&o);
    assert!(o.status.success(), "{out}");
    assert!(out.contains("Loop time of") && out.contains("for 10 steps with 0 atoms"), "{out}");
    if common::lmp_available() {
        let l = common::lmp().current_dir(t.path()).args(["-in", "d.in", "-log", "none", "-echo", "none"]).output().unwrap();
        assert!(l.status.success() && common::text(&l).contains("for 10 steps with 0 atoms"), "{}", common::text(&l));
    }
}
