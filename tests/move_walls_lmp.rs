//! `fix move linear|wiggle` and `fix wall/gran/region` on blocks and open cylinders, against real `lmp`; `fix move rotate` is in `move_rotate_lmp.rs`.
//!
//! Each scene is a tiny deck run by `lmp` and by `sablier` in its own temporary folder, with
//! `dump custom id type x y z vx vy vz omegax omegay omegaz` at `%.17g`, sorted by id. The dumps must be
//! **byte-identical**: every computation here (fix move's prescribed x and v and its free-dimension
//! Verlet, nve/sphere, gravity, pair granular on at most a few pairs, wall/gran/region hooke/history) is
//! done with the same IEEE operations in the same order as LAMMPS, and the Debian build has no FMA
//! contraction, so no tolerance is needed (measured: 0 differing bytes over every scene).
//! Every scene also checks that its sablier run really did what it is named for (the particle left
//! through the open face, touched the rim, ...), so a comparison cannot pass on a scene that does nothing.
//! When `lmp` is not on PATH the comparisons print a note and only the sablier-side checks run.

mod common;

use common::differential::{self, Tolerance};
use sablier::formats::dump_text::Snapshot;

/// One dump snapshot: step and rows `[id, type, x, y, z, vx, vy, vz, wx, wy, wz]`.
struct Frame {
    step: i64,
    rows: Vec<[f64; 11]>,
}

/// The snapshots of sablier's `dump.out`, as rows of the dump's eleven columns.
fn frames(snaps: &[Snapshot]) -> Vec<Frame> {
    snaps
        .iter()
        .map(|s| Frame { step: s.step, rows: (0..s.natoms()).map(|i| std::array::from_fn(|c| s.data[c][i])).collect() })
        .collect()
}

/// Runs the deck with sablier (and with lmp when available) through the shared harness, requires
/// byte-identical dumps, and returns sablier's snapshots for the scene's own checks.
fn run_scene(files: &[(&str, &str)], deck: &str, dump: &str) -> Vec<Snapshot> {
    differential::run_both(files, deck, &[]).agree(dump, Tolerance::Bytes)
}

/// Row of atom `id` in a frame.
fn atom(f: &Frame, id: usize) -> &[f64; 11] {
    f.rows.iter().find(|r| r[0] as usize == id).unwrap()
}

const SETTINGS: &str = "units si\natom_style sphere\nnewton off\ncomm_modify vel yes\n";
const PAIR: &str = "pair_style granular\n\
    pair_coeff * * hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity\n";
const DUMP: &str = "dump d all custom 10 dump.out id type x y z vx vy vz omegax omegay omegaz\n\
    dump_modify d format float %.17g sort id\n";

/// Five grains in a periodic box: 1 and 2 free (nve/sphere), 3 and 4 driven, 5 driven in z only and
/// resting on grain 2's path; 3 starts touching 1 so the pair force enters the NULL dimensions.
const DATA_MOVE: &str = "move test\n\n5 atoms\n3 atom types\n\n\
    -0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n-0.01 0.02 zlo zhi\n\nAtoms # sphere\n\n\
    1 1 0.002 2500 0.0 0.0 0.0045 0 0 0\n\
    2 1 0.002 2500 0.0011 0.0003 0.0068 0 0 0\n\
    3 2 0.002 2500 0.0 0.0 0.0025 0 0 0\n\
    4 2 0.002 2500 0.0095 0.002 0.0025 0 0 0\n\
    5 3 0.002 2500 0.0015 0.0005 0.009 0 0 0\n\n\
    Velocities\n\n\
    1 0.01 0 -0.1 0 5 1\n2 0 0.02 0 1 0 0\n3 0 0 0 3 0 0\n4 0.1 0 0 0 0 2\n5 0.05 -0.02 0 0 4 0\n";

#[test]
fn move_linear_then_wiggle_with_null_components_gravity_and_pair() {
    // a: x prescribed, y z free (gravity and contacts act there, integrated by fix move itself);
    // b: all three prescribed, crossing the periodic x boundary (remap_near); c: only z prescribed.
    // The redefinitions restart each fix's time origin and xoriginal; the wiggle keeps its origin across
    // `run`s (unlike swiggle()); a later `timestep` rescales the whole elapsed time (LAMMPS multiplies
    // the step count by the current dt); `unfix` leaves the last velocities in place.
    let deck = format!(
        "{SETTINGS}boundary p p p\nread_data data.move\ngroup free type 1\ngroup a id 3\ngroup b id 4\ngroup c type 3\n{PAIR}\
         timestep 1e-5\nfix 1 free nve/sphere\nfix 2 all gravity 9.81 vector 0 0 -1\n\
         fix a a move linear 0.2 NULL NULL units box\nfix b b move linear 0.5 0.1 0.01\n\
         fix c c move linear NULL NULL -0.05 units lattice\n{DUMP}\
         run 300\n\
         fix a a move wiggle NULL 0.001 0.002 0.0013 units box\nfix b b move wiggle 0.002 0.001 0.003 0.002 units box\n\
         run 200\nrun 100\nunfix a\ntimestep 5e-6\nrun 100\nunfix b\nunfix c\nrun 50\n"
    );
    let dump = run_scene(&[("data.move", DATA_MOVE)], &deck, "dump.out");
    let f = frames(&dump);
    assert_eq!(f.last().unwrap().step, 750);
    // Linear, all given: x = x0 + v t exactly at step 300 (then remapped into the periodic box).
    let at300 = f.iter().find(|fr| fr.step == 300).unwrap();
    let b = atom(at300, 4);
    assert_eq!((b[5], b[6], b[7]), (0.5, 0.1, 0.01));
    assert!((b[2] - (0.0095 + 0.5 * 300.0 * 1e-5 - 0.02)).abs() < 1e-15, "b wrapped through x: {}", b[2]);
    // Spin is never touched by fix move.
    assert_eq!((b[8], b[9], b[10]), (0.0, 0.0, 2.0));
    // The free y and z of grain 3 felt gravity and the pair force.
    let a = atom(at300, 3);
    assert_eq!(a[5], 0.2);
    assert!(a[7] < -0.02, "grain 3 fell in its free z: vz = {}", a[7]);
    // After unfix the moved grains keep their last velocity but no longer move.
    let (l1, l2) = (&f[f.len() - 2], &f[f.len() - 1]);
    assert_eq!(atom(l1, 4)[2..8], atom(l2, 4)[2..8]);
}

#[test]
fn move_wiggle_all_null_is_plain_verlet() {
    // With every amplitude NULL, fix move wiggle integrates the group like nve (without spin).
    let deck = format!(
        "{SETTINGS}boundary p p p\nread_data data.move\n{PAIR}timestep 1e-5\n\
         fix 2 all gravity 9.81 vector 0 0 -1\nfix w all move wiggle NULL NULL NULL 0.01\n{DUMP}run 300\n"
    );
    let dump = run_scene(&[("data.move", DATA_MOVE)], &deck, "dump.out");
    let f = frames(&dump);
    let first = atom(&f[0], 1);
    let last = atom(f.last().unwrap(), 1);
    assert_eq!(first[8..11], last[8..11], "omega must stay as read");
    assert_ne!(first[7], last[7]);
}

/// Three grains in a 2 cm box wall (region block, side in) inside a larger f f f box. Grain 2 moves
/// along the diagonal into the (+x, +y, -z) corner and touches the three faces at once for ~14 steps
/// (the c2r order quirk of FixWallGranRegion with three contacts is exercised).
const DATA_BLOCK: &str = "block test\n\n3 atoms\n1 atom types\n\n\
    -0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n\
    1 1 0.004 2500 0.0 0.0 0.0 0 0 0\n\
    2 1 0.004 2500 0.0079 0.0079 -0.0079 0 0 0\n\
    3 1 0.004 2500 -0.005 0.003 0.006 0 0 0\n\n\
    Velocities\n\n1 0.3 -0.2 0.25 0 5 1\n2 0.1 0.1 -0.1 10 0 0\n3 -0.4 0.1 0.5 0 0 -7\n";

fn wall_deck(data: &str, region: &str, kn: &str, steps: usize) -> String {
    format!(
        "{SETTINGS}boundary f f f\nread_data {data}\nregion w {region} units box\n{PAIR}timestep 1e-5\n\
         fix 1 all nve/sphere\nfix 2 all gravity 9.81 vector 0 0 -1\n\
         fix 3 all wall/gran/region hooke/history {kn} NULL 50.0 NULL 0.5 1 region w\n{DUMP}run {steps}\n"
    )
}

#[test]
fn sphere_bouncing_in_a_block_box() {
    let deck = wall_deck("data.block", "block -0.01 0.01 -0.01 0.01 -0.01 0.01", "2.0e4", 4000);
    let dump = run_scene(&[("data.block", DATA_BLOCK)], &deck, "dump.out");
    let f = frames(&dump);
    // Grain 2 pressed into three faces at once at some frame; all grains stay inside.
    let corner = f.iter().any(|fr| {
        let g = atom(fr, 2);
        g[2] > 0.008 && g[3] > 0.008 && g[4] < -0.008
    });
    assert!(corner, "grain 2 never touched the corner");
    for fr in &f {
        assert_eq!(fr.rows.len(), 3);
        for r in &fr.rows {
            assert!((2..5).all(|k| r[k].abs() < 0.0085), "grain {} left the box at step {}", r[0], fr.step);
        }
    }
}

/// The same box with the list checked at every step (`neigh_modify delay 0`, the thesis decks' setting): then
/// the wall tests only the atoms that can reach it before the next build (`WallGranRegion::cull`). The grains
/// start away from the faces and reach them across many builds (skin 1 mm, si default), so an atom culled
/// wrongly would miss a contact that lmp sees: the dumps must still be lmp's bits.
#[test]
fn sphere_bouncing_in_a_block_box_with_walls_culled_between_builds() {
    let deck = wall_deck("data.block", "block -0.01 0.01 -0.01 0.01 -0.01 0.01", "2.0e4", 4000).replace("run 4000", "neigh_modify delay 0 every 1 check yes\nrun 4000");
    assert!(deck.contains("neigh_modify delay 0"));
    let dump = run_scene(&[("data.block", DATA_BLOCK)], &deck, "dump.out");
    // The grains met the faces: grain 2 in the corner, as in the unculled scene.
    assert!(frames(&dump).iter().any(|fr| {
        let g = atom(fr, 2);
        g[2] > 0.008 && g[3] > 0.008 && g[4] < -0.008
    }));
}

/// An open-bottom cylinder (radius 1 cm, z in [-1, 1] cm, `open 1`): grain 1 slides out of the bottom
/// past the rim, grain 2 hits the closed side from outside, grain 3 comes up from below and strikes
/// the rim of the open face (closest point on the edge, from `surface_exterior`).
const DATA_CYL: &str = "cylinder test\n\n3 atoms\n1 atom types\n\n\
    -0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n\
    1 1 0.004 2500 0.007 0.0 -0.005 0 0 0\n\
    2 1 0.004 2500 0.0 0.0125 0.0 0 0 0\n\
    3 1 0.004 2500 0.009 0.001 -0.015 0 0 0\n\n\
    Velocities\n\n1 0.1 0 -0.3 0 5 1\n2 0.0 -0.2 0.0 10 0 0\n3 0 0 0.5 0 0 -7\n";

#[test]
fn sphere_leaving_an_open_cylinder_and_hitting_its_rim() {
    let deck = wall_deck("data.cyl", "cylinder z 0 0 0.01 -0.01 0.01 open 1", "2.0e5", 3000);
    let dump = run_scene(&[("data.cyl", DATA_CYL)], &deck, "dump.out");
    let f = frames(&dump);
    let last = f.last().unwrap();
    assert_eq!(last.rows.len(), 3);
    // Grain 1 fell out through the open bottom.
    assert!(atom(last, 1)[4] < -0.012);
    // Grain 2 bounced off the outside of the side wall (its vy turned positive, it stayed outside).
    assert!(atom(last, 2)[6] > 0.0);
    assert!(f.iter().all(|fr| atom(fr, 2)[3].hypot(atom(fr, 2)[2]) > 0.0115));
    // Grain 3 was stopped by the rim: its rising velocity was reversed below z = lo.
    assert!(f.iter().any(|fr| atom(fr, 3)[7] < 0.0 && atom(fr, 3)[4] < -0.01));
}

/// A box wall open at the top (`open 6`): grain 1 jumps out, drifts in x and lands on the rim of the
/// xhi face (an edge of a closed face, found by `find_closest_point`); grain 2 hits the bottom corner.
const DATA_OPEN_BLOCK: &str = "open block test\n\n2 atoms\n1 atom types\n\n\
    -0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n\
    1 1 0.004 2500 0.007 0.001 0.009 0 0 0\n\
    2 1 0.004 2500 -0.0075 -0.0075 -0.0075 0 0 0\n\n\
    Velocities\n\n1 0.035 0.0 0.5 0 5 1\n2 -0.2 -0.2 -0.2 10 0 0\n";

#[test]
fn sphere_jumping_out_of_an_open_block_lands_on_the_rim() {
    let deck = wall_deck("data.ob", "block -0.01 0.01 -0.01 0.01 -0.01 0.01 open 6", "2.0e4", 12000);
    let dump = run_scene(&[("data.ob", DATA_OPEN_BLOCK)], &deck, "dump.out");
    let f = frames(&dump);
    // Outside the box (x > xhi, above the top) grain 1 was falling and then rising again: the rim.
    let mut fell = false;
    let mut bounced = false;
    for fr in &f {
        let g = atom(fr, 1);
        if g[2] > 0.01 && g[4] > 0.01 {
            if g[7] < 0.0 {
                fell = true;
            } else if fell {
                bounced = true;
            }
        }
    }
    assert!(bounced, "grain 1 never bounced off the rim");
}

/// `side out`: the outside of a cylinder and of a block (top face and side).
const DATA_OUT: &str = "outside test\n\n2 atoms\n1 atom types\n\n\
    -0.05 0.05 xlo xhi\n-0.05 0.05 ylo yhi\n-0.05 0.05 zlo zhi\n\nAtoms # sphere\n\n\
    1 1 0.004 2500 0.004 0.0 0.016 0 0 0\n\
    2 1 0.004 2500 0.0135 0.001 0.0 0 0 0\n\n\
    Velocities\n\n1 0.0 0 0.0 0 5 1\n2 -0.3 0 0 10 0 0\n";

#[test]
fn spheres_bouncing_off_the_outside_of_regions() {
    for region in ["cylinder z 0 0 0.01 -0.01 0.01 side out", "block -0.01 0.01 -0.01 0.01 -0.01 0.01 side out"] {
        let deck = wall_deck("data.out", region, "2.0e4", 6000);
        let dump = run_scene(&[("data.out", DATA_OUT)], &deck, "dump.out");
        let f = frames(&dump);
        let last = f.last().unwrap();
        assert!(atom(last, 2)[5] > 0.0, "{region}: grain 2 did not bounce off the side");
        assert!(f.iter().any(|fr| atom(fr, 1)[7] > 0.0), "{region}: grain 1 did not bounce off the top");
    }
}

/// Bad `fix move` lines: LAMMPS's wording, and the word they are about (line:column).
#[test]
fn bad_fix_move_arguments_are_located() {
    let cases = [
        ("fix m all move rotate 0 0 0 0 0 1", "Illegal fix move command", "6:33"),
        ("fix m all move rotate 0 0 0 0 0 0 1", "Zero length rotation vector with fix move", "6:29"),
        ("fix m all move rotate 0 0 0 0 0 1 -1", "Illegal fix move command", "6:35"),
        ("fix m all move trans/rot 0 0 0 0 0 0 0 0 1", "Illegal fix move command", "6:42"),
        ("fix m all move linear 1 2", "Illegal fix move command", "6:25"),
        ("fix m all move linear 1 NULL abc", "Expected floating point parameter instead of 'abc'", "6:30"),
        ("fix m all move wiggle 0 0 1 0", "Illegal fix move command", "6:29"),
        ("fix m all move wiggle 0 0 1 1 units box 3", "Illegal fix move command", "6:41"),
        ("fix m all move linear 1 0 0 units boxx", "Illegal fix move command", "6:35"),
        ("fix m all move spin 1 0 0", "Illegal fix move command", "6:16"),
    ];
    for (line, msg, at) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("data.move"), DATA_MOVE).unwrap();
        let deck = format!("units si\natom_style sphere\nboundary p p p\nread_data data.move\n# bad line next\n{line}\nrun 1\n");
        std::fs::write(dir.path().join("in.bad"), deck).unwrap();
        let o = common::run_in(common::sablier(), dir.path(), "in.bad", &[]);
        let t = common::text(&o);
        assert!(!o.status.success(), "{line}: accepted");
        assert!(t.contains(msg), "{line}: message\n{t}");
        assert!(t.contains(&format!("in.bad:{at}")), "{line}: location\n{t}");
    }
}
