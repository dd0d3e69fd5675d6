//! Fill decks against LAMMPS: the commands that build a packing without a data file (create_box, lattice,
//! create_atoms, set, displace_atoms, velocity, atom-style variables, write_data), the settled packing of a
//! small fill compared byte for byte with lmp's for three neighbor skins, and the warnings a questionable fill deck gets.
//!
//! Where the state is deterministic (no dynamics yet) the comparison is exact: write_data files must be
//! byte-identical to lmp's. That covers LAMMPS's random streams too (RanMars for atom-style `random()`,
//! RanPark reseeded per atom for displace_atoms/velocity loop geom/set type/fraction, RanPark over IDs
//! for velocity loop all and create_atoms random), which sablier reimplements from the published algorithms.

mod common;

use common::*;
use std::path::Path;

/// The part of a fill deck that builds the initial state (everything before the contact model), plus a
/// write_data of it: no dynamics, so sablier and lmp must write the same bytes.
fn initial_state_deck(deck: &str) -> String {
    let text = std::fs::read_to_string(root().join(deck)).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("neighbor") {
            break;
        }
        out += line;
        out += "\n";
    }
    out + "write_data   ${out}\n"
}

fn write_and_run_both(dir: &Path, deck_text: &str, extra: &[&str]) -> (String, String) {
    std::fs::write(dir.join("deck.in"), deck_text).unwrap();
    let mut la: Vec<&str> = extra.to_vec();
    la.extend(["-var", "out", "lmp.data"]);
    let l = run_in(lmp(), dir, "deck.in", &la);
    assert!(l.status.success(), "lmp failed:\n{}", text(&l));
    let mut sa: Vec<&str> = extra.to_vec();
    sa.extend(["-var", "out", "sab.data"]);
    let s = run_in(sablier(), dir, "deck.in", &sa);
    assert!(s.status.success(), "sablier failed:\n{}", text(&s));
    (std::fs::read_to_string(dir.join("lmp.data")).unwrap(), std::fs::read_to_string(dir.join("sab.data")).unwrap())
}

fn assert_same_file(lmp: &str, sab: &str, what: &str) {
    if lmp != sab {
        let (k, (a, b)) = lmp.lines().zip(sab.lines()).enumerate().find(|(_, (a, b))| a != b).unwrap_or((0, ("", "")));
        panic!("{}: write_data differs from lmp's at line {}:\n  lmp:     {}\n  sablier: {}\n(lines {} vs {})", what, k + 1, a, b, lmp.lines().count(), sab.lines().count());
    }
}

#[test]
fn initial_states_of_the_reference_fill_decks_are_byte_identical_to_lmp() {
    if !lmp_available() {
        return;
    }
    let cases: [(&str, &[&str]); 4] = [
        ("reference/fill/box.in", &[]),
        ("reference/fill/box.in", &["-var", "dmin", "0.8", "-var", "dmax", "1.2"]),
        ("reference/fill/smooth_cyl.in", &[]),
        ("reference/fill/rough_cyl.in", &[]),
    ];
    for (deck, extra) in cases {
        let dir = tempfile::tempdir().unwrap();
        let (l, s) = write_and_run_both(dir.path(), &initial_state_deck(deck), extra);
        assert!(l.lines().count() > 500, "{deck}: lmp wrote a short file");
        assert_same_file(&l, &s, &format!("{deck} {extra:?}"));
    }
}

#[test]
fn velocity_create_set_random_atoms_and_lattices_are_byte_identical_to_lmp() {
    if !lmp_available() {
        return;
    }
    for deck in ["tests/decks/fill/velocity_set.in", "tests/decks/fill/random_lattice.in"] {
        let dir = tempfile::tempdir().unwrap();
        let text = std::fs::read_to_string(root().join(deck)).unwrap();
        let (l, s) = write_and_run_both(dir.path(), &text, &[]);
        assert_same_file(&l, &s, deck);
    }
}

#[test]
fn read_data_then_write_data_is_byte_identical_to_lmp() {
    if !lmp_available() {
        return;
    }
    for (data, boundary) in [("box_poly.data", "p p m"), ("rough_cyl.data", "f f m")] {
        let dir = tempfile::tempdir().unwrap();
        std::fs::copy(root().join("reference/configs").join(data), dir.path().join("in.data")).unwrap();
        let deck = format!("units si\nboundary {boundary}\natom_style sphere\nread_data in.data\nwrite_data ${{out}}\n");
        let (l, s) = write_and_run_both(dir.path(), &deck, &[]);
        assert_same_file(&l, &s, data);
    }
}

#[test]
fn velocity_distributions_have_the_requested_temperature_and_shape() {
    // Independent of lmp: velocity create rescales to exactly T (here T = 2 in lj units, 3N-3 dof) with zero
    // momentum; the uniform and gaussian shapes are told apart by their kurtosis (9/5 and 3). With
    // N = 1000 atoms (3000 components) the standard error of the kurtosis is about sqrt(24/3000) = 0.09 for
    // the gaussian, so 0.35 is a 4-sigma bound; the uniform one has a much smaller spread.
    let dir = tempfile::tempdir().unwrap();
    for (dist, kurt) in [("uniform", 1.8), ("gaussian", 3.0)] {
        let deck = format!(
            "units lj\natom_style sphere\nregion b block 0 10 0 10 0 10\ncreate_box 1 b\nlattice sc 1.0\ncreate_atoms 1 box\n\
             velocity all create 2.0 12345 dist {dist}\nwrite_data v.data\n"
        );
        std::fs::write(dir.path().join("v.in"), deck).unwrap();
        let o = run_in(sablier(), dir.path(), "v.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
        let data = std::fs::read_to_string(dir.path().join("v.data")).unwrap();
        let vel: Vec<[f64; 3]> = data
            .split("Velocities")
            .nth(1)
            .unwrap()
            .lines()
            .filter_map(|l| {
                let f: Vec<f64> = l.split_whitespace().filter_map(|w| w.parse().ok()).collect();
                (f.len() == 7).then(|| [f[1], f[2], f[3]])
            })
            .collect();
        assert_eq!(vel.len(), 1000);
        // mass of a lattice atom: density 1, diameter 1.
        let m = std::f64::consts::PI / 6.0;
        let p: Vec<f64> = (0..3).map(|k| vel.iter().map(|v| v[k]).sum::<f64>()).collect();
        assert!(p.iter().all(|x| x.abs() < 1e-10), "momentum {p:?}");
        let t = vel.iter().map(|v| m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])).sum::<f64>() / (3.0 * 1000.0 - 3.0);
        assert!((t - 2.0).abs() < 1e-12, "T = {t}");
        let comps: Vec<f64> = vel.iter().flat_map(|v| v.iter().copied()).collect();
        let n = comps.len() as f64;
        let var = comps.iter().map(|x| x * x).sum::<f64>() / n;
        let k4 = comps.iter().map(|x| x.powi(4)).sum::<f64>() / n / (var * var);
        assert!((k4 - kurt).abs() < 0.35, "{dist}: kurtosis {k4}");
    }
}

/// Grain rows (type 1) of a write_data file: (x, y, z, radius).
fn grains(data: &str) -> Vec<[f64; 4]> {
    let atoms = data.split("Atoms # sphere").nth(1).unwrap().split("Velocities").next().unwrap();
    atoms
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f.len() == 10 && f[1] == "1").then(|| [f[4].parse().unwrap(), f[5].parse().unwrap(), f[6].parse().unwrap(), f[2].parse::<f64>().unwrap() / 2.0])
        })
        .collect()
}

/// A LAMMPS text dump of the grains, so that `sablier analyze` (which reads dumps) measures the packing.
fn dump_of(data: &str, path: &Path) {
    let box_line = |tag: &str| data.lines().find(|l| l.ends_with(tag)).unwrap().split_whitespace().take(2).collect::<Vec<_>>().join(" ");
    let g = grains(data);
    let mut s = format!("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp mm\n", g.len());
    for t in ["xlo xhi", "ylo yhi", "zlo zhi"] {
        s += &box_line(t);
        s += "\n";
    }
    s += "ITEM: ATOMS id type x y z radius\n";
    for (k, r) in g.iter().enumerate() {
        s += &format!("{} 1 {} {} {} {}\n", k + 1, r[0], r[1], r[2], r[3]);
    }
    std::fs::write(path, s).unwrap();
}

/// (barycentre z_g, bulk <Φ>) from `sablier analyze`, with the bulk window from 1 d above the base to 1 d
/// below the free surface (the default 3 d leaves less than half a diameter in this 6 d high packing).
fn measure(dir: &Path, data: &str, name: &str) -> (f64, f64) {
    let dump = dir.join(format!("{name}.dmp"));
    dump_of(data, &dump);
    let out = dir.join(format!("an_{name}"));
    let o = sablier().args(["analyze"]).arg(&dump).arg("--out").arg(&out).args(["--above-base", "1", "--below-surface", "1"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let row: Vec<f64> = csv.lines().nth(1).unwrap().split(',').map(|w| w.parse().unwrap()).collect();
    (row[2], row[3])
}

#[test]
fn small_periodic_fill_settles_like_lmp() {
    // The reference box fill (250 grains of d = 1 on a 12 x 12 base, reference/fill/box.in), run unchanged by
    // both programs with neighbor skins 0.2, 0.25 and 0.3. A settled packing is chaotic: lmp against itself
    // with another skin (other summation order) gave z_g 3.500 / 3.498 / 3.468 and <Φ> 0.613 / 0.617 / 0.625
    // (13 Dec 2026). sablier sums in lmp's order, so for each skin its settled packing (write_data) must be
    // lmp's bytes; the statistics of the three are printed for the record. Also: same atom and grain counts,
    // every grain inside the box and above the base, the settling criterion reached.
    if !lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let deck = std::fs::read_to_string(root().join("reference/fill/box.in")).unwrap();
    let mut jobs = Vec::new();
    for skin in ["0.2", "0.25", "0.3"] {
        let name = format!("box_{skin}.in");
        std::fs::write(dir.path().join(&name), deck.replace("neighbor     0.2 bin", &format!("neighbor     {skin} bin"))).unwrap();
        for prog in ["lmp", "sablier"] {
            let mut cmd = if prog == "lmp" { lmp() } else { sablier() };
            let out = format!("{prog}_{skin}.data");
            cmd.current_dir(dir.path()).args(["-in", &name, "-log", "none", "-echo", "none", "-var", "out", &out]);
            jobs.push((prog, skin, out, cmd.stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap()));
        }
        // Two programs at a time: the machine has two cores.
        for (prog, skin, _, child) in jobs.iter_mut().rev().take(2) {
            let st = child.wait().unwrap();
            assert!(st.success(), "{prog} skin {skin} failed");
        }
    }
    let mut stats = std::collections::HashMap::new();
    for (prog, skin, out, child) in jobs {
        let o = child.wait_with_output().unwrap();
        let log = text(&o);
        let settled = log.lines().find(|l| l.starts_with("SETTLED")).unwrap_or_else(|| panic!("{prog} {skin}: no SETTLED line\n{log}"));
        assert!(settled.contains("grains=250 atoms=394"), "{prog} {skin}: {settled}");
        let ke: f64 = settled.split("ke_per_grain=").nth(1).unwrap().split_whitespace().next().unwrap().parse().unwrap();
        assert!(ke < 1e-5, "{prog} {skin}: not settled, {settled}");
        let data = std::fs::read_to_string(dir.path().join(&out)).unwrap();
        let g = grains(&data);
        assert_eq!(g.len(), 250, "{prog} {skin}: grains lost");
        for r in &g {
            assert!((0.0..6.0).contains(&r[0]) && (0.0..6.0).contains(&r[1]) && r[2] > 0.5 && r[2] < 16.0, "{prog} {skin}: grain outside the box {r:?}");
        }
        stats.entry(prog).or_insert_with(Vec::new).push(measure(dir.path(), &data, &format!("{prog}_{skin}")));
    }
    // Same skin, same bytes: the settled packing sablier writes is lmp's, for each of the three skins.
    for skin in ["0.2", "0.25", "0.3"] {
        let read = |prog: &str| std::fs::read(dir.path().join(format!("{prog}_{skin}.data"))).unwrap();
        assert!(read("sablier") == read("lmp"), "skin {skin}: sablier's settled packing differs from lmp's");
    }
    let mean = |v: &Vec<(f64, f64)>| (v.iter().map(|s| s.0).sum::<f64>() / v.len() as f64, v.iter().map(|s| s.1).sum::<f64>() / v.len() as f64);
    let (zl, pl) = mean(&stats["lmp"]);
    let (zs, ps) = mean(&stats["sablier"]);
    eprintln!("lmp {:?}\nsablier {:?}\nmeans: z_g {zl:.4} vs {zs:.4}, phi {pl:.4} vs {ps:.4}", stats["lmp"], stats["sablier"]);
}

const HEAD: &str = "units si\nboundary p p m\natom_style sphere\ncomm_modify vel yes\nregion box block 0 6 0 6 0 10 units box\ncreate_box 1 box\n";

/// Runs a bad fill deck in sablier (it must finish, exit 0) and in lmp (which accepts it silently).
fn warned(body: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.in"), format!("{HEAD}{body}")).unwrap();
    let s = run_in(sablier(), dir.path(), "bad.in", &[]);
    assert!(s.status.success(), "sablier: {}", text(&s));
    if lmp_available() {
        let l = run_in(lmp(), dir.path(), "bad.in", &[]);
        assert!(l.status.success(), "lmp: {}", text(&l));
    }
    text(&s)
}

#[test]
fn bad_fill_decks_are_warned_about_with_their_location() {
    let t = warned("lattice sc 1.0\nregion far block 0 6 0 6 20 30 units box\ncreate_atoms 1 region far\n");
    assert!(t.contains("WARNING: create_atoms created no atom: region far lies outside the box (bad.in:9:16)"), "{t}");

    let t = warned("lattice sc 1.1\nregion low block 0 6 0 6 0 3 units box\ncreate_atoms 1 region low\n");
    assert!(t.contains("along x the lattice does not fit the periodic box (length 6): sites across the boundary are 0.5 apart, closer than the lattice's own 1.1"), "{t}");
    assert!(t.contains("(bad.in:9:1)"), "{t}");
    // A lattice that tiles the period (1.2 x 5 = 6) gets no such warning.
    let t = warned("lattice sc 1.2\nregion low block 0 6 0 6 0 3 units box\ncreate_atoms 1 region low\n");
    assert!(!t.contains("does not fit"), "{t}");

    let t = warned(
        "create_atoms 1 single 1.0 1.0 1.0 units box\ncreate_atoms 1 single 1.5 1.0 1.0 units box\npair_style granular\n\
         pair_coeff * * hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity\nfix 1 all nve/sphere\nrun 0\n",
    );
    assert!(t.contains("WARNING: 1 pair(s) of atoms overlap by more than 1% of the smaller diameter at the start of this run (worst: atoms 1 and 2, 50.0% of a diameter)"), "{t}");
    assert!(t.contains("(bad.in:12:1)"), "{t}");

    let t = warned("region flat block 0 6 0 6 2 2 units box\nlattice sc 1.0\ncreate_atoms 1 region flat\n");
    assert!(t.contains("WARNING: region flat has zero volume: only points lying exactly on it are inside it") && t.contains("(bad.in:7:13)"), "{t}");
    assert!(t.contains("Created 36 atoms"), "{t}");
}

#[test]
fn impossible_fill_requests_are_located_errors() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        // LAMMPS loops forever looking for a point in a region that holds none; we stop with an error.
        ("region none block INF INF INF INF INF INF side out units box\ncreate_atoms 1 random 10 5 none\n", "create_atoms random found no point inside region none", "bad.in:8:"),
        ("region far block 0 6 0 6 20 30 units box\ncreate_atoms 1 random 10 5 far\n", "No overlap of box and region for create_atoms", "bad.in:8:"),
        ("create_atoms 1 region nowhere\n", "Create_atoms region ID does not exist", "bad.in:7:23"),
        ("create_atoms 1 box\n", "Cannot create atoms with undefined lattice", "bad.in:7:16"),
        ("lattice sc 1.0\ncreate_atoms 3 box\n", "Invalid atom type in create_atoms command", "bad.in:8:14"),
        ("lattice fcc 1.0 orient x 1 1 0 orient y 1 0 0\n", "Lattice orient vectors are not orthogonal", "bad.in:7:"),
    ];
    for (body, msg, at) in cases {
        std::fs::write(dir.path().join("bad.in"), format!("{HEAD}{body}")).unwrap();
        let o = run_in(sablier(), dir.path(), "bad.in", &[]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {t}");
        assert!(t.contains(msg) && t.contains(at), "{body}: expected `{msg}` at {at}:\n{t}");
    }
}

/// `velocity create` and `velocity scale` to the bit over many seeds: the group temperature is LAMMPS's
/// Σ m v² × tfactor with tfactor = 1/(dof kB) (a division by dof kB instead differed in the last bit for 3 of 24
/// seed/distribution pairs, and then every velocity did).
#[test]
fn velocity_create_and_scale_are_lmps_bits() {
    if !lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut body = String::from(
        "units lj\natom_style sphere\nboundary p p fm\ncomm_modify vel yes\nregion box block 0 6 0 6 0 12 units box\n\
         create_box 1 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\ncreate_atoms 1 region fill\n\
         set type 1 diameter 0.9\nset type 1 density 1.0\n",
    );
    let mut n = 0;
    for seed in [1, 7, 777, 12345, 4242, 99991] {
        for dist in ["uniform", "gaussian"] {
            for mom in ["yes", "no"] {
                body += &format!("velocity all create 0.5 {seed} dist {dist} mom {mom}\nwrite_data v{n}.data\nvelocity all scale 0.3\nwrite_data s{n}.data\n");
                n += 1;
            }
        }
    }
    let (l, s) = (dir.path().join("lmp"), dir.path().join("sab"));
    for (d, prog) in [(&l, lmp()), (&s, sablier())] {
        std::fs::create_dir(d).unwrap();
        std::fs::write(d.join("deck.in"), &body).unwrap();
        let o = run_in(prog, d, "deck.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
    }
    for k in 0..n {
        for f in [format!("v{k}.data"), format!("s{k}.data")] {
            let strip = |p: &Path| std::fs::read_to_string(p).unwrap().lines().skip(1).collect::<Vec<_>>().join("\n");
            assert!(strip(&l.join(&f)) == strip(&s.join(&f)), "{f}: velocities differ from lmp's");
        }
    }
}
