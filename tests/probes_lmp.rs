//! Differential probes of the DEM engine against the real `lmp` (LAMMPS 29 Sep 2021 update 2): tiny decks run by
//! both programs in one temporary folder each, `%.17g` dumps of every step compared.
//!
//! Every probe is units si, atom_style sphere, newton off, comm_modify vel yes, timestep 1e-4, fix nve/sphere,
//! d = 1, density 1.91 (m = 1.00007), read from a data file written here (sablier has no create_atoms yet).
//!
//! What we expect, and why:
//! * a single contact (pair or wall) with every atom owned by the box: **byte-identical dumps**. sablier's pair and
//!   wall kernels perform LAMMPS's IEEE operations in LAMMPS's order, and the Debian build has no FMA contraction
//!   (docs/lammps-semantics.md). Measured: byte-identical for all damping models, linear_history, linear_nohistory, the
//!   force-history path of a nohistory pair under a global history flag, the wall/gran/region cylinder (side and
//!   bottom cap at once) and fix move variable across `unfix`.
//! * a contact across a periodic face: **rounding differences only** (probe e). LAMMPS with newton off computes such
//!   a pair twice, once from each owner against the other's ghost image (x_j + L rounded), while sablier computes it
//!   once with the image shift, so one atom's force agrees bit for bit and its partner's differs by the rounding of
//!   one coordinate; see `periodic_contact_survives_wraps` for the measured figures and the tolerance.
//!
//! Each probe also checks that it exercises what it claims (contact steps, sliding and sticking steps, two wall
//! faces at once, wraps while in contact), so a data-file edit cannot silently make it vacuous.
//! When `lmp` is not on PATH the tests print a note and pass, unless SABLIER_REQUIRE_LMP is set.

mod common;

use std::path::Path;

/// One dump snapshot: step and rows (id type x y z vx vy vz omegax omegay omegaz fx fy fz), sorted by id.
struct Snap {
    step: i64,
    rows: Vec<[f64; 14]>,
}

const DUMP: &str = "dump d all custom 1 dump.out id type x y z vx vy vz omegax omegay omegaz fx fy fz\n\
                    dump_modify d format float %.17g sort id\n";

const PREAMBLE: &str = "units si\natom_style sphere\natom_modify map array\n";

fn parse_dump(text: &str) -> Vec<Snap> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i] == "ITEM: TIMESTEP" {
            let step = lines[i + 1].trim().parse().expect("timestep");
            let n: usize = lines[i + 3].trim().parse().expect("atom count");
            let mut rows = Vec::with_capacity(n);
            for l in &lines[i + 9..i + 9 + n] {
                let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().expect("number")).collect();
                let mut r = [0.0; 14];
                r.copy_from_slice(&v);
                rows.push(r);
            }
            out.push(Snap { step, rows });
            i += 9 + n;
        } else {
            i += 1;
        }
    }
    out
}

/// Runs `deck` with `files` by lmp and by sablier, each in its own folder; returns both dump texts,
/// or None when lmp is not available.
fn run_both(deck: &str, files: &[(&str, String)]) -> Option<(String, String)> {
    if !common::lmp_available() {
        return None;
    }
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut dumps = Vec::new();
    for (name, cmd) in [("lmp", common::lmp()), ("sablier", common::sablier())] {
        let dir = tmp.path().join(name);
        std::fs::create_dir(&dir).expect("mkdir");
        std::fs::write(dir.join("in.probe"), deck).expect("write deck");
        for (f, text) in files {
            std::fs::write(dir.join(f), text).expect("write data");
        }
        let out = common::run_in(cmd, &dir, "in.probe", &[]);
        assert!(out.status.success(), "{} failed on\n{}\n{}", name, deck, common::text(&out));
        dumps.push(read(&dir.join("dump.out")));
    }
    let s = dumps.pop().expect("two dumps");
    let l = dumps.pop().expect("two dumps");
    Some((l, s))
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("cannot read {}: {}", p.display(), e))
}

/// Asserts byte identity; on failure reports the first differing line with its step.
fn assert_identical(what: &str, lmp: &str, sab: &str) {
    if lmp == sab {
        return;
    }
    let mut step = "?";
    let (mut la, mut lb) = (lmp.lines(), sab.lines());
    let mut prev = "";
    for n in 1.. {
        match (la.next(), lb.next()) {
            (Some(a), Some(b)) if a == b => {
                if prev == "ITEM: TIMESTEP" {
                    step = a;
                }
                prev = a;
            }
            (a, b) => panic!("{}: dumps differ first at line {} (step {}):\n  lmp:     {:?}\n  sablier: {:?}", what, n, step, a, b),
        }
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn sub(a: &[f64], b: &[f64]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Two-atom contact statistics from the lmp dump: (steps in contact, sliding steps, sticking steps).
/// Sliding means |F_t| = mu |F_n| to 1e-9; `period` unwraps periodic x and y.
fn contact_stats(snaps: &[Snap], mu: f64, period: Option<f64>) -> (usize, usize, usize) {
    let (mut contact, mut slide, mut stick) = (0, 0, 0);
    for s in snaps {
        let (a, b) = (&s.rows[0], &s.rows[1]);
        let mut d = sub(&a[2..5], &b[2..5]);
        if let Some(l) = period {
            min_image_xy(&mut d, l);
        }
        let r = norm(&d);
        if r >= 1.0 {
            continue;
        }
        contact += 1;
        let n = [d[0] / r, d[1] / r, d[2] / r];
        let f = &a[11..14];
        let fnorm = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
        let ft = norm(&[f[0] - fnorm * n[0], f[1] - fnorm * n[1], f[2] - fnorm * n[2]]);
        if (ft - mu * fnorm.abs()).abs() <= 1e-9 * fnorm.abs() {
            slide += 1;
        } else {
            stick += 1;
        }
    }
    (contact, slide, stick)
}

/// Nearest image of a separation along periodic x and y of length `l`.
fn min_image_xy(d: &mut [f64; 3], l: f64) {
    for c in d.iter_mut().take(2) {
        *c -= l * (*c / l).round();
    }
}

fn box_lines(lo: [f64; 3], hi: [f64; 3]) -> String {
    format!("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n", lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])
}

/// One atom of a data file: type, position, velocity, spin.
type AtomSpec = (usize, [f64; 3], [f64; 3], [f64; 3]);

/// Data file; d = 1, density 1.91, image flags 0.
fn data_file(ntypes: usize, lo: [f64; 3], hi: [f64; 3], atoms: &[AtomSpec]) -> String {
    let mut s = format!("sablier probe\n\n{} atoms\n{} atom types\n\n{}\nAtoms # sphere\n\n", atoms.len(), ntypes, box_lines(lo, hi));
    for (i, (t, x, _, _)) in atoms.iter().enumerate() {
        s += &format!("{} {} 1.0 1.91 {:?} {:?} {:?} 0 0 0\n", i + 1, t, x[0], x[1], x[2]);
    }
    s += "\nVelocities\n\n";
    for (i, (_, _, v, w)) in atoms.iter().enumerate() {
        s += &format!("{} {:?} {:?} {:?} {:?} {:?} {:?}\n", i + 1, v[0], v[1], v[2], w[0], w[1], w[2]);
    }
    s
}

// ---------------------------------------------------------------------------------------------------------------
// (a), (b): two spheres, oblique collision with spin, in a walled box.

/// Sphere 2 is offset in y and z, both spin about z (and x, y), so the contact slides for part of its 49 steps and
/// sticks for the rest with the thesis coefficients (t_col = 50 steps). Contact starts near step 2626.
fn two_sphere_data(types: [usize; 2]) -> String {
    data_file(
        types[0].max(types[1]),
        [-5.0; 3],
        [5.0; 3],
        &[
            (types[0], [0.0, 0.0, 0.0], [0.5, 0.0, 0.02], [1.5, 0.0, 8.0]),
            (types[1], [1.2, 0.35, 0.1], [-0.5, 0.0, -0.02], [0.0, -1.0, 8.0]),
        ],
    )
}

fn two_sphere_deck(pair_coeffs: &str) -> String {
    format!(
        "{PREAMBLE}boundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.two\npair_style granular\n{pair_coeffs}\n\
         timestep 1e-4\nfix 1 all nve/sphere\n{DUMP}run 4000\n"
    )
}

/// Runs the two-sphere probe, asserts identity and returns (contact, slide, stick) steps of the lmp dump.
fn two_sphere_identical(what: &str, pair_coeffs: &str, types: [usize; 2], mu: f64) -> Option<(usize, usize, usize)> {
    let (l, s) = run_both(&two_sphere_deck(pair_coeffs), &[("data.two", two_sphere_data(types))])?;
    assert_identical(what, &l, &s);
    let stats = contact_stats(&parse_dump(&l), mu, None);
    eprintln!("{}: byte-identical; contact/slide/stick steps {:?}", what, stats);
    assert!(stats.0 >= 40, "{}: the probe must collide ({:?})", what, stats);
    Some(stats)
}

const THESIS_GG: &str = "hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33";

#[test]
fn pair_mass_velocity_linear_history_is_byte_identical() {
    let pc = format!("pair_coeff * * {THESIS_GG} damping mass_velocity");
    let Some((_, slide, stick)) = two_sphere_identical("mass_velocity", &pc, [1, 1], 0.33) else { return };
    // Measured: 49 contact steps, 30 of them Coulomb-limited.
    assert!(slide > 0 && stick > 0, "the probe must both slide and stick");
}

#[test]
fn pair_damping_velocity_is_byte_identical() {
    let pc = format!("pair_coeff * * {THESIS_GG} damping velocity");
    two_sphere_identical("velocity", &pc, [1, 1], 0.33);
}

#[test]
fn pair_damping_viscoelastic_is_byte_identical() {
    // Also the default when `damping` is omitted: that spelling must mean the same.
    let pc = format!("pair_coeff * * {THESIS_GG} damping viscoelastic");
    two_sphere_identical("viscoelastic", &pc, [1, 1], 0.33);
    let pc = format!("pair_coeff * * {THESIS_GG}");
    two_sphere_identical("default damping", &pc, [1, 1], 0.33);
}

/// Regression (fixed in the commit that added `Damping::tsuji_alpha`): with `damping tsuji` the hooke damping
/// coefficient is a restitution coefficient, which LAMMPS turns into Tsuji's alpha(e) = 0.1127 for e = 0.8. sablier
/// used 0.8 itself as the prefactor, and the dumps parted from the first contact step.
#[test]
fn pair_damping_tsuji_reads_a_restitution_coefficient() {
    let pc = "pair_coeff * * hooke 2e5 0.8 tangential linear_history 68264 0.5 0.33 damping tsuji";
    two_sphere_identical("tsuji", pc, [1, 1], 0.33);
}

#[test]
fn pair_tangential_linear_nohistory_is_byte_identical() {
    let pc = "pair_coeff * * hooke 2e5 5.717 tangential linear_nohistory 279.07 0.33 damping mass_velocity";
    let Some((_, slide, _)) = two_sphere_identical("linear_nohistory", pc, [1, 1], 0.33) else { return };
    assert!(slide > 0);
}

/// A linear_nohistory 1-2 pair while 1-1 and 2-2 keep history: LAMMPS 29Sep2021 takes its force-history path
/// (docs/lammps-semantics.md, "Mixing of unset pairs"), which rounds differently from the displacement history.
#[test]
fn pair_nohistory_under_global_history_is_byte_identical() {
    let pc = format!(
        "pair_coeff 1 1 {THESIS_GG} damping mass_velocity\npair_coeff 2 2 {THESIS_GG} damping mass_velocity\n\
         pair_coeff 1 2 hooke 2e5 5.717 tangential linear_nohistory 0.5 0.33 damping mass_velocity"
    );
    two_sphere_identical("force history", &pc, [1, 2], 0.33);
}

// ---------------------------------------------------------------------------------------------------------------
// (c): one sphere under gravity in a closed cylinder.

/// A sphere close to the side wall and the bottom cap of a cylinder, heading for both, spinning, under gravity;
/// `model` is the wall model with its coefficients.
fn wall_cylinder_identical(what: &str, model: &str) {
    // Doc order (fix_wall_gran_region.rst): Kn Kt gamma_n gamma_t xmu dampflag; Kt NULL = 2/7 Kn, gamma_t NULL = gamma_n/2.
    let deck = format!(
        "{PREAMBLE}boundary f f f\nnewton off\ncomm_modify vel yes\nread_data data.one\n\
         region R cylinder z 0 0 3 0 10 units box\ntimestep 1e-4\nfix 1 all nve/sphere\n\
         fix 2 all gravity 1.0 vector 0 0 -1\nfix 3 all wall/gran/region {model} region R\n\
         {DUMP}run 3000\n"
    );
    let data = data_file(1, [-4.0, -4.0, -1.0], [4.0, 4.0, 11.0], &[(1, [2.47, 0.0, 0.53], [0.5, 0.0, -0.5], [0.0, 4.0, 1.0])]);
    let Some((l, s)) = run_both(&deck, &[("data.one", data)]) else { return };
    assert_identical(what, &l, &s);
    let (mut side, mut bottom, mut both) = (0, 0, 0);
    for snap in parse_dump(&l) {
        let x = &snap.rows[0];
        let on_side = 3.0 - x[2].hypot(x[3]) < 0.5;
        let on_bottom = x[4] < 0.5;
        side += on_side as usize;
        bottom += on_bottom as usize;
        both += (on_side && on_bottom) as usize;
    }
    eprintln!("{what}: byte-identical; side/bottom/both contact steps {} {} {}", side, bottom, both);
    assert!(both > 0 && side > both && bottom > both, "the probe must touch each face alone and both at once");
}

#[test]
fn wall_gran_region_cylinder_is_byte_identical() {
    wall_cylinder_identical("wall/gran/region hooke/history", "hooke/history 2e5 NULL 44.8 NULL 0.5 1");
}

/// The history-free wall model (velocity-limited Coulomb friction) on the same probe.
#[test]
fn wall_gran_region_hooke_cylinder_is_byte_identical() {
    wall_cylinder_identical("wall/gran/region hooke", "hooke 2e5 NULL 44.8 NULL 0.5 1");
}

// ---------------------------------------------------------------------------------------------------------------
// (d): fix move variable of base spheres, as the thesis decks (Annex 1) write it, with an unfix between runs.

#[test]
fn fix_move_variable_with_unfix_is_byte_identical() {
    // Annex 1 spelling, PI typo included: zw = cwiggle(0,A,P) = A(1-cos(wt)), vzw = w*swiggle(0,A,P) = wA sin(wt),
    // with the phase restarting at every run; the grain-wall pair is written out (docs/lammps-semantics.md, "Mixing
    // of unset pairs").
    let deck = format!(
        "{PREAMBLE}boundary p p fm\nnewton off\ncomm_modify vel yes\nread_data data.base\n\
         group base type 2\ngroup grains type 1\n\
         variable Amp equal 0.1\nvariable Per equal 0.81\nvariable PI equal 3.141526\n\
         variable omega equal 2.0*${{PI}}/${{Per}}\n\
         variable xw equal 0\nvariable yw equal 0\nvariable zw equal cwiggle(0,${{Amp}},${{Per}})\n\
         variable vxw equal 0\nvariable vyw equal 0\nvariable vzw equal ${{omega}}*swiggle(0,${{Amp}},${{Per}})\n\
         pair_style granular\n\
         pair_coeff 1 1 {THESIS_GG} damping mass_velocity\n\
         pair_coeff 2 2 hooke 2e5 44.809 tangential linear_history 63205 210.81 0.596 damping mass_velocity\n\
         pair_coeff 1 2 hooke 2e5 44.809 tangential linear_history 63205 210.81 0.596 damping mass_velocity\n\
         neigh_modify exclude type 2 2\ntimestep 1e-4\n\
         fix 1 grains nve/sphere\nfix 2 grains gravity 9.81 vector 0 0 -1\n{DUMP}\
         fix shake base move variable v_xw v_yw v_zw v_vxw v_vyw v_vzw units box\nrun 1500\n\
         unfix shake\nrun 1000\n\
         fix shake base move variable v_xw v_yw v_zw v_vxw v_vyw v_vzw units box\nrun 1500\n"
    );
    let data = data_file(
        2,
        [-3.0, -2.0, -0.5],
        [3.0, 2.0, 3.0],
        &[
            (2, [-1.0, 0.0, 0.0], [0.0; 3], [0.0; 3]),
            (2, [0.0, 0.0, 0.0], [0.0; 3], [0.0, 2.0, 0.0]),
            (2, [1.0, 0.0, 0.0], [0.0; 3], [0.0; 3]),
            (1, [-0.5, 0.05, 0.87], [0.1, 0.0, 0.0], [0.0; 3]),
            (1, [0.5, -0.03, 0.9], [0.0; 3], [0.0, 0.0, 0.5]),
        ],
    );
    let Some((l, s)) = run_both(&deck, &[("data.base", data)]) else { return };
    assert_identical("fix move variable", &l, &s);
    let snaps = parse_dump(&l);
    let mut contact_steps = 0;
    for snap in &snaps {
        let touching = (0..5).any(|i| (i + 1..5).any(|j| norm(&sub(&snap.rows[i][2..5], &snap.rows[j][2..5])) < 1.0));
        contact_steps += touching as usize;
    }
    // After unfix the base keeps its last fix-move velocity (stale, as `FixMove` leaves it) while standing still.
    let after_unfix = snaps.iter().find(|s| s.step == 2000).expect("step 2000");
    assert!(after_unfix.rows[0][7] != 0.0);
    eprintln!("fix move: byte-identical; {} steps with a contact", contact_steps);
    assert!(contact_steps > 300, "the grains must be pushed by the base ({} steps)", contact_steps);
}

// ---------------------------------------------------------------------------------------------------------------
// (e): a sticking contact across periodic faces, wrapped at a run setup and at a regular rebuild.

/// Box 4 x 4 (periodic x, y) x 4 (fixed z). The two spheres are stacked along z, straddling the corner x = 4,
/// y = 2, overlapping by 4e-5 and approaching at 0.01 m/s, both drifting at (0.2, 0.2) m/s; soft springs (kn 100,
/// t_col = 0.22 s) keep them in contact for the whole 1500 steps, and slight spins load the tangential spring,
/// which sticks throughout (so a lost history would show as a jump in F_t, not be masked by sliding).
/// * sphere 1 crosses x = 4 at step ~250; with skin 0.04 (rebuild after 0.02 m, 707 steps) it is first wrapped at
///   the setup of the second `run` (step 400);
/// * sphere 2 crosses x = 4 and y = 2 at step ~750 and is wrapped at the regular rebuild of step 1107.
#[test]
fn periodic_contact_survives_wraps() {
    let deck = format!(
        "{PREAMBLE}boundary p p f\nnewton off\ncomm_modify vel yes\nread_data data.pair\npair_style granular\n\
         pair_coeff * * hooke 100 0.5 tangential linear_history 70 0.5 0.5 damping mass_velocity\n\
         neighbor 0.04 bin\nneigh_modify delay 0 every 1 check yes\ntimestep 1e-4\nfix 1 all nve/sphere\n{DUMP}\
         run 400\nrun 1100\n"
    );
    let data = data_file(
        1,
        [0.0, -2.0, -2.0],
        [4.0, 2.0, 2.0],
        &[
            (1, [3.995, 1.97, -0.5], [0.2, 0.2, 0.005], [0.004, 0.0, 0.0]),
            (1, [3.985, 1.985, 0.4998], [0.2, 0.2, -0.005], [0.0, -0.003, 0.0]),
        ],
    );
    let Some((l, s)) = run_both(&deck, &[("data.pair", data)]) else { return };
    let (ls, ss) = (parse_dump(&l), parse_dump(&s));
    assert_eq!(ls.len(), 1501);
    assert_eq!(ls.len(), ss.len());

    // The scenario happened as designed (in lmp's dump): contact and sticking all along, wraps where stated.
    let (contact, slide, _) = contact_stats(&ls, 0.5, Some(4.0));
    assert_eq!((contact, slide), (1501, 0), "contact must hold and stick for the whole run");
    let x_at = |snaps: &[Snap], step: i64, atom: usize, k: usize| snaps[step as usize].rows[atom][k + 2];
    assert!(x_at(&ls, 399, 0, 0) > 4.0 && x_at(&ls, 400, 0, 0) > 4.0, "sphere 1 is outside until run 2's setup");
    assert!(x_at(&ls, 401, 0, 0) < 0.01, "sphere 1 wrapped at run 2's setup");
    assert!(x_at(&ls, 1106, 1, 0) > 4.0 && x_at(&ls, 1106, 1, 1) > 2.0, "sphere 2 outside before the rebuild");
    assert!(x_at(&ls, 1107, 1, 0) < 0.01 && x_at(&ls, 1107, 1, 1) < -1.99, "sphere 2 wrapped at the rebuild of step 1107");

    // History survives both wraps (sablier alone): the tangential force changes smoothly across them. A lost
    // history would drop F_t to k_t |v_t| dt ~ 1e-8 N against ~6e-3 N; the smooth change is 1.6e-3 per step.
    for step in [401usize, 1107] {
        let ft = |k: usize| {
            let r = &ss[k].rows[0];
            let mut d = sub(&r[2..5], &ss[k].rows[1][2..5]);
            min_image_xy(&mut d, 4.0);
            let n = norm(&d);
            let f = &r[11..14];
            let fnn = (f[0] * d[0] + f[1] * d[1] + f[2] * d[2]) / n;
            [f[0] - fnn * d[0] / n, f[1] - fnn * d[1] / n, f[2] - fnn * d[2] / n]
        };
        let (before, after) = (ft(step - 1), ft(step));
        let jump = norm(&sub(&after, &before));
        assert!(norm(&before) > 1e-3 && jump < 1e-2 * norm(&before), "F_t jumps at step {}: {:?} -> {:?}", step, before, after);
    }

    // lmp computes the straddling pair from each side against a ghost at x_j +- L (`newton off`), and so does
    // sablier (`engine::neighbor`, History: both sides, in lmp's row order): the dumps are the same bytes,
    // before, during and after the wraps.
    assert_identical("periodic contact across the faces", &l, &s);
}

/// `neigh_modify binsize` sets LAMMPS's bins, which order each atom's partners and so every force sum: a small
/// periodic packing with bins of 1.3 (the default would be 0.6, and then no two partners of an atom share a bin) is
/// lmp's bytes at every step. sablier used to read the keyword and keep the default bins: its dump parted from
/// lmp's at step 267 (0.37, finer than the default, happens to give the same order on this lattice).
#[test]
fn user_bin_size_orders_the_partners_as_lmp() {
    let deck = format!(
        "units lj\natom_style sphere\natom_modify map array\nboundary p p fm\nnewton off\ncomm_modify vel yes\n\
         region box block 0 6 0 6 0 12 units box\ncreate_box 1 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\n\
         create_atoms 1 region fill\nset type 1 diameter 0.9\npair_style granular\n\
         pair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
         fix 1 all nve/sphere\nfix 2 all gravity 1.0 vector 0.3 0.2 -1\ntimestep 1e-4\nvelocity all create 30 777\n\
         neighbor 0.3 bin\nneigh_modify delay 0 binsize 1.3\n{DUMP}run 400\n"
    );
    if let Some((l, s)) = run_both(&deck, &[]) {
        assert!(parse_dump(&l).len() == 401, "one snapshot per step");
        assert_identical("binsize 1.3", &l, &s);
    }
}
