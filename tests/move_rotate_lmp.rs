//! `fix move rotate` (and trans/rot, which 29Sep2021 lacks) against real `lmp`: a mixer blade turning about a
//! tilted axis through grains, and a paddle in a 2-d periodic box whose tip crosses the boundary, restarted halfway.
//!
//! The dumps at `%.17g` must be **byte-identical** to lmp's: the prescribed motion is LAMMPS's arithmetic in its
//! order (unit axis, the split of x0 - P along and across it, cos/sin of w t from the fix's creation), the grains
//! move by nve/sphere and pair granular with at most a few contacts, and the Debian build has no FMA contraction.
//! Every scene also checks what it is named for (the blade struck every grain, the paddle's tip wrapped through
//! the periodic side), so a comparison cannot pass on a scene where nothing happens.

mod common;

use common::differential::{self, Tolerance};
use sablier::formats::dump_text::Snapshot;

/// The value of column `name` for atom `id` in a snapshot.
fn value(s: &Snapshot, id: i64, name: &str) -> f64 {
    let ids = s.column("id").unwrap();
    let row = ids.iter().position(|&x| x as i64 == id).unwrap_or_else(|| panic!("atom {id} missing at step {}", s.step));
    s.column(name).unwrap()[row]
}

/// Runs `deck` with sablier alone in a folder of its own beside `files` (for what lmp 29Sep2021 cannot run).
fn sablier_only(files: &[(&str, &str)], deck: &str) -> (tempfile::TempDir, std::process::Output) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    std::fs::write(dir.path().join("in.deck"), deck).unwrap();
    let o = common::run_in(common::sablier(), dir.path(), "in.deck", &[]);
    assert!(o.status.success(), "{}", common::text(&o));
    (dir, o)
}

/// Six blade atoms (type 2) along +x from the axis point (0.001, -0.002, 0.0005), and six grains (type 1) placed
/// on the blade's sweep about the tilted axis (0.3, 0.2, 1) at angles 0.55 to 1.5 rad. The axis is not normal to the
/// blade, so each blade atom's offset has a part along it (LAMMPS's `c`) as well as across it.
const DATA_BLADE: &str = "blade\n\n12 atoms\n2 atom types\n\n\
    -0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n\
    1 2 0.002 2500 0.003000 -0.002000 0.000500 0 0 0\n2 2 0.002 2500 0.005000 -0.002000 0.000500 0 0 0\n\
    3 2 0.002 2500 0.007000 -0.002000 0.000500 0 0 0\n4 2 0.002 2500 0.009000 -0.002000 0.000500 0 0 0\n\
    5 2 0.002 2500 0.011000 -0.002000 0.000500 0 0 0\n6 2 0.002 2500 0.013000 -0.002000 0.000500 0 0 0\n\
    7 1 0.003 2500 0.004357 0.000162 0.000261 0 0 0\n8 1 0.003 2500 0.006877 0.002639 0.000359 0 0 0\n\
    9 1 0.003 2500 0.010507 0.003495 -0.000151 0 0 0\n10 1 0.003 2500 0.004718 0.006196 0.000745 0 0 0\n\
    11 1 0.003 2500 0.001868 0.003926 0.000854 0 0 0\n12 1 0.003 2500 0.007923 0.007792 0.000365 0 0 0\n";

/// The blade deck: `MOTION` is the first fix move line (the axis point in lattice units of `lattice sc 0.002`,
/// LAMMPS's default `units lattice`); halfway the fix is redefined in box units with half the period, which
/// restarts its clock and its stored positions from where the blade then is.
const BLADE: &str = "units si\natom_style sphere\nnewton off\ncomm_modify vel yes\nboundary f f f\nread_data data.blade\n\
    lattice sc 0.002\ngroup blade type 2\ngroup grains type 1\npair_style granular\n\
    pair_coeff * * hooke 2e3 5.717 tangential linear_history 680 2.79 0.33 damping mass_velocity rolling sds 500 1.0 0.2\n\
    timestep 1e-5\nfix 1 grains nve/sphere\nfix 2 grains gravity 9.81 vector 0 0 -1\nMOTION\n\
    dump d all custom 100 dump.out id type x y z vx vy vz omegax omegay omegaz\ndump_modify d format float %.17g sort id\n\
    thermo 500\nrun 1500\nfix m blade move rotate 0.001 -0.002 0.0005 0.3 0.2 1 0.05 units box\nrun 1500\n";

const ROTATE: &str = "fix m blade move rotate 0.5 -1 0.25 0.3 0.2 1 0.1";

#[test]
fn blade_turning_about_a_tilted_axis_strikes_the_grains() {
    let deck = BLADE.replace("MOTION", ROTATE);
    let dump = differential::run_both(&[("data.blade", DATA_BLADE)], &deck, &[]).agree("dump.out", Tolerance::Bytes);
    assert_eq!(dump.last().unwrap().step, 3000);
    // The blade's spin is w r with r the unit axis, w = 2 pi / period (0.1 s, then 0.05 s).
    let len = (0.3f64 * 0.3 + 0.2 * 0.2 + 1.0).sqrt();
    for (s, period) in [(&dump[10], 0.1), (dump.last().unwrap(), 0.05)] {
        let w = std::f64::consts::TAU / period;
        for (k, col) in ["omegax", "omegay", "omegaz"].iter().enumerate() {
            let expect = w * [0.3, 0.2, 1.0][k] / len;
            assert!((value(s, 4, col) - expect).abs() <= 1e-12 * w, "step {}: {col} {} != {expect}", s.step, value(s, 4, col));
        }
    }
    // At step 1000 (t = 0.01 s, 0.1 of a turn) blade atom 6 sits where the rotation by 0.2 pi puts it, to rounding.
    let s = dump.iter().find(|s| s.step == 1000).unwrap();
    let (p, r) = ([0.001, -0.002, 0.0005], [0.3 / len, 0.2 / len, 1.0 / len]);
    let d = [0.012, 0.0, 0.0];
    let along: f64 = (0..3).map(|k| d[k] * r[k]).sum();
    let a: Vec<f64> = (0..3).map(|k| d[k] - along * r[k]).collect();
    let b = [r[1] * a[2] - r[2] * a[1], r[2] * a[0] - r[0] * a[2], r[0] * a[1] - r[1] * a[0]];
    let th = 0.2 * std::f64::consts::PI;
    for (k, col) in ["x", "y", "z"].iter().enumerate() {
        let expect = p[k] + along * r[k] + a[k] * th.cos() + b[k] * th.sin();
        assert!((value(s, 6, col) - expect).abs() < 1e-17, "blade tip {col}: {} != {expect}", value(s, 6, col));
    }
    // Every grain was struck (it falls at g alone otherwise: |v| = 9.81 t < 0.3 m/s at t = 0.03 s).
    for id in 7..=12 {
        let s = dump.last().unwrap();
        let speed = (value(s, id, "vx").powi(2) + value(s, id, "vy").powi(2)).sqrt();
        assert!(speed > 0.3, "grain {id} was not struck: horizontal speed {speed}");
    }
}

/// The trans/rot style of later LAMMPS versions: with V = 0 it is rotate, bit for bit (so against lmp's rotate);
/// with V it is rotate's motion carried along at V (x + V t, v + V), checked on the blade, whose motion is
/// prescribed whatever the grains do. lmp 29Sep2021 refuses the style; sablier says so.
#[test]
fn trans_rot_is_rotate_carried_along() {
    let rotate_deck = BLADE.replace("MOTION", ROTATE);
    let rotate = differential::run_both(&[("data.blade", DATA_BLADE)], &rotate_deck, &[]).agree("dump.out", Tolerance::Bytes);
    let still = BLADE.replace("MOTION", "fix m blade move trans/rot 0 0 0 0.5 -1 0.25 0.3 0.2 1 0.1");
    let runs = sablier_only(&[("data.blade", DATA_BLADE)], &still);
    assert!(common::text(&runs.1).contains("trans/rot is a style of LAMMPS versions after 29Sep2021"), "{}", common::text(&runs.1));
    let a = std::fs::read(runs.0.path().join("dump.out")).unwrap();
    let b = std::fs::read(sablier_only(&[("data.blade", DATA_BLADE)], &rotate_deck).0.path().join("dump.out")).unwrap();
    assert!(a == b, "trans/rot with V = 0 differs from rotate");
    // V = (0.1, -0.05, 0.02) m/s in lattice units of 0.002 m; only the first run's fix is trans/rot.
    let v = [0.1 * 0.002, -0.05 * 0.002, 0.02 * 0.002];
    let moving = BLADE.replace("MOTION", "fix m blade move trans/rot 0.1 -0.05 0.02 0.5 -1 0.25 0.3 0.2 1 0.1");
    let dir = sablier_only(&[("data.blade", DATA_BLADE)], &moving).0;
    let carried = differential::read_dump(&dir.path().join("dump.out"));
    let mut checked = 0;
    for (s, r) in carried.iter().zip(&rotate).filter(|(s, _)| s.step > 0 && s.step <= 1500) {
        assert_eq!(s.step, r.step);
        let t = s.step as f64 * 1e-5;
        for id in 1..=6 {
            for (k, (x, vx)) in [("x", "vx"), ("y", "vy"), ("z", "vz")].iter().enumerate() {
                assert_eq!(value(s, id, x), value(r, id, x) + v[k] * t, "step {} atom {id} {x}", s.step);
                assert_eq!(value(s, id, vx), value(r, id, vx) + v[k], "step {} atom {id} {vx}", s.step);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 15 * 18);
}

/// A paddle of four atoms turning clockwise about (0.008, 0, 0) in a 2-d periodic box: its outer atoms pass
/// through x = 0.01 and come back in at -0.01 (remap_near, image flags), and it sweeps five grains with Hertz,
/// Mindlin and Marshall twisting under enforce2d.
const DATA_FLAT: &str = "flat\n\n9 atoms\n2 atom types\n\n\
    -0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n\
    1 2 0.0016 2500 0.0065 0.0 0 0 0 0\n2 2 0.0016 2500 0.0049 0.0 0 0 0 0\n\
    3 2 0.0016 2500 0.0033 0.0 0 0 0 0\n4 2 0.0016 2500 0.0017 0.0 0 0 0 0\n\
    5 1 0.002 2500 0.0050 0.0045 0 0 0 0\n6 1 0.002 2500 0.0030 0.0032 0 0 0 0\n\
    7 1 0.002 2500 0.0080 0.0060 0 0 0 0\n8 1 0.002 2500 -0.0085 0.0015 0 0 0 0\n\
    9 1 0.002 2500 -0.0070 -0.0030 0 0 0 0\n";

const MODEL: &str = "pair_style granular\n\
    pair_coeff * * hertz 1e6 50 tangential mindlin 8e5 1.0 0.4 damping viscoelastic twisting marshall\n";
const PADDLE_FIXES: &str = "comm_modify vel yes\ntimestep 1e-5\nfix 1 grains nve/sphere\nfix 2 all enforce2d\n\
    fix m blade move rotate 0.008 0 0 0 0 -1 0.04 units box\n\
    dump d all custom 100 dump.out id type x y z ix iy vx vy vz omegaz\ndump_modify d format float %.17g sort id\n\
    thermo 500\nthermo_style custom step ke temp press\nthermo_modify format float %.17g\n";

fn paddle_head() -> String {
    format!("units si\ndimension 2\natom_style sphere\nnewton off\nboundary p p p\nread_data data.flat\ngroup blade type 2\ngroup grains type 1\n{MODEL}{PADDLE_FIXES}")
}

#[test]
fn paddle_in_a_2d_periodic_box_wraps_and_restarts() {
    let whole = format!("{}run 1000\nrun 1500\n", paddle_head());
    let runs = differential::run_both(&[("data.flat", DATA_FLAT)], &whole, &[]);
    let dump = runs.agree("dump.out", Tolerance::Bytes);
    differential::assert_same_thermo(&runs, 6);
    // The paddle's outer atom wrapped through the periodic x side and the grains were swept.
    assert!(dump.iter().any(|s| value(s, 4, "ix") != 0.0), "the paddle never crossed the periodic side");
    let last = dump.last().unwrap();
    assert!((5..=9).filter(|&id| value(last, id, "vx").hypot(value(last, id, "vy")) > 0.1).count() >= 4, "the grains were not swept");
    assert!(dump.iter().all(|s| (1..=9).all(|id| value(s, id, "z") == 0.0 && value(s, id, "vz") == 0.0)));
    // Split by a restart file into two processes, the run goes on with the same bits: the file keeps the
    // dimension (the second deck does not say `dimension 2`), the fix's stored positions and its clock.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("data.flat"), DATA_FLAT).unwrap();
    std::fs::write(dir.path().join("in.first"), format!("{}run 1000\nwrite_restart r.bin\n", paddle_head())).unwrap();
    let second = format!("units si\natom_style sphere\nnewton off\nread_restart r.bin\ngroup blade type 2\ngroup grains type 1\n{MODEL}{PADDLE_FIXES}")
        .replace("sort id\n", "sort id append yes\n")
        + "run 1500\n";
    std::fs::write(dir.path().join("in.second"), second).unwrap();
    for deck in ["in.first", "in.second"] {
        let o = common::run_in(common::sablier(), dir.path(), deck, &[]);
        assert!(o.status.success(), "{deck}: {}", common::text(&o));
        if deck == "in.second" {
            assert!(common::text(&o).contains("fix style: move, fix ID: m"), "{}", common::text(&o));
        }
    }
    let split = differential::read_dump(&dir.path().join("dump.out"));
    // The second deck's setup writes step 1000 again (one frame more than the deck run whole).
    assert_eq!(split.len(), dump.len() + 1);
    let mut split_unique: Vec<&Snapshot> = Vec::new();
    for s in &split {
        if split_unique.last().map(|p| p.step) != Some(s.step) {
            split_unique.push(s);
        }
    }
    assert_eq!(split_unique.len(), dump.len());
    for (a, b) in split_unique.iter().zip(&dump) {
        assert_eq!(a.step, b.step);
        assert_eq!(a.data, b.data, "step {}: the restarted run differs", a.step);
    }
}

/// LAMMPS's 2-d checks of fix move, word for word, and the scaling of linear and wiggle by the lattice (the default
/// `units lattice`) against lmp.
#[test]
fn two_d_checks_and_lattice_units() {
    let head = "units si\ndimension 2\natom_style sphere\nboundary p p p\nread_data data.flat\n";
    for (line, msg) in [
        ("fix m all move rotate 0 0 0 0 1 1 1", "Fix move cannot rotate around non z-axis for 2d problem"),
        ("fix m all move linear 1 0 1", "Fix move cannot set linear z motion for 2d problem"),
        ("fix m all move wiggle 0 0 1 1", "Fix move cannot set wiggle z motion for 2d problem"),
        ("variable z equal 0\nfix m all move variable NULL NULL v_z NULL NULL NULL", "Fix move cannot define z or vz variable for 2d problem"),
    ] {
        for program in [Some(common::sablier()), common::lmp_available().then(common::lmp)] {
            let Some(program) = program else { continue };
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("data.flat"), DATA_FLAT).unwrap();
            std::fs::write(dir.path().join("in.bad"), format!("{head}{line}\n")).unwrap();
            let o = common::run_in(program, dir.path(), "in.bad", &[]);
            assert!(common::text(&o).contains(msg), "{line}: {}", common::text(&o));
        }
    }
    // Lattice spacing 0.002: v = 1 lattice unit per second is 0.002 m/s; the amplitude 2 is 0.004 m.
    let deck = "units si\natom_style sphere\nnewton off\ncomm_modify vel yes\nboundary f f f\nread_data data.blade\n\
        lattice sc 0.002\ngroup a id 1 2\ngroup b id 3\n\
        pair_style granular\npair_coeff * * hooke 2e3 5.717 tangential linear_history 680 2.79 0.33 damping mass_velocity\n\
        timestep 1e-5\nfix 1 a move linear 1 0.5 NULL\nfix 2 b move wiggle 2 NULL 1 0.01\n\
        dump d all custom 100 dump.out id type x y z vx vy vz\ndump_modify d format float %.17g sort id\nrun 500\n";
    let dump = differential::run_both(&[("data.blade", DATA_BLADE)], deck, &[]).agree("dump.out", Tolerance::Bytes);
    let s = dump.last().unwrap();
    assert_eq!((value(s, 1, "vx"), value(s, 1, "vy")), (0.002, 0.001));
    let w = std::f64::consts::TAU / 0.01;
    assert!((value(s, 3, "vx") - 0.004 * w * (w * 0.005).cos()).abs() < 1e-12);
}
