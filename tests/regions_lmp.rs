//! Regions and deletions of fill decks against LAMMPS: region sphere, plane, union and intersect
//! (side in/out, units box/lattice) used by create_atoms, group, set and delete_atoms region, and
//! delete_atoms overlap on a jittered lattice. Nothing moves, so the comparison is exact: the
//! write_data files must be byte-identical to lmp's (write_data itself is, see fill_lmp.rs).
//! Located errors for the new commands' bad input come last.

mod common;

use common::*;
use std::path::Path;

/// Runs `deck` (with `-var out FILE` and `extra`) in lmp and sablier, returns both data files.
fn both(dir: &Path, deck: &str, extra: &[&str]) -> (String, String) {
    std::fs::write(dir.join("deck.in"), deck).unwrap();
    let mut data = Vec::new();
    for (prog, out) in [(lmp(), "lmp.data"), (sablier(), "sab.data")] {
        let mut args: Vec<&str> = extra.to_vec();
        args.extend(["-var", "out", out]);
        let o = run_in(prog, dir, "deck.in", &args);
        assert!(o.status.success(), "{out} run failed for {extra:?}:\n{}", text(&o));
        data.push(std::fs::read_to_string(dir.join(out)).unwrap());
    }
    (data.remove(0), data.remove(0))
}

fn assert_same(l: &str, s: &str, what: &str) {
    if l != s {
        let (k, (a, b)) = l.lines().zip(s.lines()).enumerate().find(|(_, (a, b))| a != b).unwrap_or((0, ("", "")));
        panic!("{what}: write_data differs at line {}:\n  lmp:     {a}\n  sablier: {b}\n({} vs {} lines)", k + 1, l.lines().count(), s.lines().count());
    }
}

/// Atoms in a data file: the `Atoms` section's line count.
fn atom_count(data: &str) -> usize {
    data.lines().skip_while(|l| !l.starts_with("Atoms")).skip(2).take_while(|l| !l.is_empty()).count()
}

/// Every new region kind in one deck, lattice spacing 0.5 so `units lattice` scales centres, radii
/// and normals (the plane's normal 1 1 0.5 becomes unit only after scaling). Points on the lattice
/// fall exactly on some of these surfaces (z = 3 box, the sphere at 2.5 radius 1 through sites),
/// so the closed inside tests (<=, >=) are exercised, not only the interiors.
const SHAPES: &str = "atom_style sphere
units si
boundary p p f
lattice sc 0.5
region box block 0 10 0 10 0 10
create_box 3 box
region ball sphere 5 5 5 3.2
region half plane 2.5 2.5 2.5 1 1 0.5
region low plane 0 0 ${zcut} 0 0 -1 units box
region hole sphere 2.5 2.5 2.5 1.0 units box side ${hside}
region u union 2 ball low
region x intersect 3 u half hole ${xside}
create_atoms 1 region ${create}
group g region ball
set region low type 2
set group g diameter 0.3
region keep sphere 5 5 5 ${rkeep} side out
region ring union 2 ball keep side out
delete_atoms region ${del} compress ${cmp}
write_data ${out}
";

#[test]
fn sphere_plane_union_intersect_select_the_same_atoms_as_lmp() {
    if !lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // (zcut, hole side, intersect's side option, region created in, keep radius, region deleted, compress)
    let cases: [[&str; 7]; 4] = [
        ["3", "out", "", "x", "4", "keep", "no"],
        ["3", "in", "side in", "u", "3", "keep", "yes"],
        ["2.25", "out", "side out", "x", "4", "ring", "yes"],
        ["1", "out", "", "box", "2", "x", "no"],
    ];
    for c in cases {
        let keys = ["zcut", "hside", "xside", "create", "rkeep", "del", "cmp"];
        let mut extra = Vec::new();
        for (k, v) in keys.iter().zip(c.iter()) {
            extra.extend(["-var", k, v]);
        }
        let (l, s) = both(dir.path(), SHAPES, &extra);
        // A case that keeps nothing (or everything) would compare little: each keeps some atoms.
        assert!(atom_count(&l) > 10, "{c:?}: only {} atoms left", atom_count(&l));
        assert_same(&l, &s, &format!("{c:?}"));
    }
}

/// A jittered simple cubic lattice (spacing 1, diameter 1): displace_atoms random makes some
/// neighbours closer than the cutoff. Periodic x and y put pairs across the boundary, where LAMMPS
/// decides by tags through ghost atoms; z is fixed with the atoms kept away from its walls.
const OVERLAP: &str = "atom_style sphere
units si
boundary p p f
comm_modify vel yes
lattice sc 1.0
region box block 0 6 0 6 0 5
create_box 2 box
region inner block INF INF INF INF 0.5 4.5
create_atoms 1 region inner
set type 1 diameter 1.0
region top block INF INF INF INF 2.5 INF units box
set region top type 2
group two type 2
displace_atoms all random 0.2 0.2 0.2 4321 units box
pair_style granular
pair_coeff * * hooke 2e5 5.7 tangential linear_history 68264 279.07 0.33 damping mass_velocity
neighbor 0.2 bin
delete_atoms overlap ${cut} ${g1} ${g2} compress ${cmp}
write_data ${out}
";

#[test]
fn delete_atoms_overlap_deletes_the_same_atoms_as_lmp() {
    if !lmp_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let before = {
        std::fs::write(dir.path().join("n.in"), OVERLAP.replace("delete_atoms", "#")).unwrap();
        let o = run_in(sablier(), dir.path(), "n.in", &["-var", "out", "n.data"]);
        assert!(o.status.success(), "{}", text(&o));
        atom_count(&std::fs::read_to_string(dir.path().join("n.data")).unwrap())
    };
    // (cutoff, group1, group2, compress): both groups all, one-way (all vs two, two vs all), tags kept or renumbered.
    let cases = [["0.75", "all", "all", "yes"], ["0.8", "all", "two", "no"], ["0.9", "two", "all", "yes"], ["0.7", "all", "all", "no"]];
    for c in cases {
        let extra = ["-var", "cut", c[0], "-var", "g1", c[1], "-var", "g2", c[2], "-var", "cmp", c[3]];
        let (l, s) = both(dir.path(), OVERLAP, &extra);
        // The case must delete something and keep most atoms, or it tests nothing.
        let n = atom_count(&l);
        assert!(n < before && n > before / 2, "{c:?}: {n} of {before} atoms left");
        assert_same(&l, &s, &format!("{c:?}"));
    }
}

#[test]
fn bad_region_and_overlap_input_is_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let head = "units si\natom_style sphere\nboundary p p p\nregion box block 0 6 0 6 0 6 units box\ncreate_box 1 box\n";
    let cases = [
        ("region a sphere 1 1 1 1\nregion u union 2 a b\n", "Region union region ID does not exist", "bad.in:7:20"),
        ("region a sphere 1 1 1 1\nregion u intersect 2 a nope\n", "Region intersect region ID does not exist", "bad.in:7:24"),
        ("region s sphere 1 1 1 -1\n", "Illegal region sphere command", "bad.in:6:23"),
        ("region s sphere 1 1 1\n", "Illegal region command", "bad.in:6:"),
        ("region s sphere 1 1 x 1\n", "Expected floating point parameter", "bad.in:6:21"),
        ("region p plane 1 1 1 0 0 0\n", "Illegal region plane command", "bad.in:6:22"),
        ("region a sphere 1 1 1 1\nregion u union 1 a\n", "Illegal region command", "bad.in:7:16"),
        ("region a sphere 1 1 1 1 units box\nregion b sphere 4 4 4 1 units box\nregion u union 2 a b side out\nfix w all wall/gran/region hooke/history 1e5 NULL 50 NULL 0.5 0 region u\n", "not supported", "bad.in:9:"),
        ("lattice sc 1\ncreate_atoms 1 box\ndelete_atoms overlap 0.5 all all\n", "Delete_atoms requires a pair style be defined", "bad.in:8:"),
        ("lattice sc 1\ncreate_atoms 1 box\ndelete_atoms overlap 0.5 all nobody\n", "Could not find delete_atoms group ID", "bad.in:8:30"),
    ];
    for (body, msg, at) in cases {
        std::fs::write(dir.path().join("bad.in"), format!("{head}{body}")).unwrap();
        let o = run_in(sablier(), dir.path(), "bad.in", &[]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(1), "{body}: {t}");
        assert!(t.contains(msg) && t.contains(at), "{body}: expected `{msg}` at {at}:\n{t}");
        // LAMMPS rejects the same decks (not a sablier-only refusal), except the wall on a side-out union, which
        // LAMMPS runs with a broken contact distance and we refuse.
        if lmp_available() && !body.contains("wall/gran") {
            let l = run_in(lmp(), dir.path(), "bad.in", &[]);
            assert!(text(&l).contains("ERROR"), "lmp accepted {body}:\n{}", text(&l));
        }
    }
}

/// Group functions restricted to a region, after a short run (so v and f are not zero): xcm, vcm, fcm, bound,
/// count, mass and ke of the atoms below z = 2, printed at %.20g, must be lmp's digits. xcm, vcm, fcm and bound
/// used to ignore the region and give the whole group's values.
#[test]
fn group_functions_with_a_region_match_lmp() {
    if !lmp_available() {
        return;
    }
    let deck = "units lj\natom_style sphere\nboundary p p fm\nnewton off\ncomm_modify vel yes\nregion box block 0 6 0 6 0 12 units box\n\
                create_box 1 box\nlattice sc 1.0\nregion fill block 0 5.5 0 5.5 1 3.5\ncreate_atoms 1 region fill\nset type 1 diameter 0.9\n\
                pair_style granular\npair_coeff * * hooke 2e5 5.7 tangential linear_history 6e4 0.5 0.3 damping mass_velocity\n\
                fix 1 all nve/sphere\nfix 2 all gravity 1.0 vector 0 0 -1\nvelocity all create 0.5 777\n\
                region low block INF INF INF INF INF 2.0 units box\ntimestep 1e-4\nrun 10\n\
                print \"A $(xcm(all,z,low)) $(xcm(all,x,low)) $(vcm(all,x,low)) $(vcm(all,z,low)) $(fcm(all,z,low)) $(fcm(all,x,low))\"\n\
                print \"B $(bound(all,zmax,low)) $(bound(all,zmin,low)) $(bound(all,xmax,low)) $(count(all,low)) $(mass(all,low)) $(ke(all,low))\"\n\
                print \"C $(xcm(all,z)) $(vcm(all,x)) $(fcm(all,z)) $(bound(all,zmax))\"\n";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), deck).unwrap();
    let lines = |prog| -> Vec<String> {
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
        String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.starts_with("A ") || l.starts_with("B ") || l.starts_with("C ")).map(str::to_string).collect()
    };
    let (l, s) = (lines(lmp()), lines(sablier()));
    assert_eq!(l.len(), 3, "{l:?}");
    assert_eq!(s, l);
    // The region changes the numbers (else the comparison would not see a region ignored).
    assert_ne!(l[0].split_whitespace().nth(1), l[2].split_whitespace().nth(1));
}

/// `group G id|type OP N` with each logical operator (and `<> N1 N2`): the counts LAMMPS reports.
#[test]
fn group_by_logical_operators_matches_lmp() {
    if !lmp_available() {
        return;
    }
    let mut deck = String::from(
        "units lj\natom_style sphere\nboundary p p fm\nregion box block 0 6 0 6 0 12 units box\ncreate_box 2 box\nlattice sc 1.0\n\
         region fill block 0 5.5 0 5.5 1 3.5\ncreate_atoms 1 region fill\nset type 1 diameter 0.9\nset type 1 type/fraction 2 0.3 4321\n",
    );
    for (k, spec) in ["id <= 10", "id > 100", "id <> 5 20", "type == 2", "id != 7", "type < 2", "id >= 99", "id == 3", "type <> 1 2"].iter().enumerate() {
        deck += &format!("group g{k} {spec}\n");
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deck.in"), &deck).unwrap();
    let counts = |prog| -> Vec<String> {
        let o = run_in(prog, dir.path(), "deck.in", &[]);
        assert!(o.status.success(), "{}", text(&o));
        String::from_utf8_lossy(&o.stdout).lines().filter(|l| l.contains("atoms in group")).map(str::to_string).collect()
    };
    let l = counts(lmp());
    assert_eq!(l.len(), 9, "{l:?}");
    assert_eq!(counts(sablier()), l);
}

/// `set region` with a moving region (`move` and `rotate` by equal-style variables of the step): LAMMPS's
/// `Set::selection` poses the region first (`Region::prematch`), so it selects where the variables put it at the
/// current step, here after 1000 steps (shifted by 2, turned by 1 rad). write_dump's id and type, byte for byte,
/// and checked against where the region started (the selection must differ from the unmoved one).
#[test]
fn set_region_selects_where_a_moving_region_is_now() {
    let deck = "units lj\natom_style sphere\nboundary p p p\nregion box block 0 8 0 8 0 2 units box\ncreate_box 3 box\n\
        lattice sc 1.0\ncreate_atoms 1 box\nvariable dx equal 0.002*step\nvariable th equal 0.001*step\n\
        region m block 0 3 0 3 0 2 units box move v_dx NULL NULL\n\
        region r block 4 7 3.5 4.5 0 2 units box rotate v_th 4 4 0 0 0 1\n\
        set region m type 2\nset region r type 3\nwrite_dump all custom before.txt id type modify sort id\n\
        set type 2*3 type 1\nrun 1000\nset region m type 2\nset region r type 3\n\
        write_dump all custom after.txt id type modify sort id\n";
    let runs = differential::run_both(&[], deck, &[]);
    let (before, after) = (runs.same_text("before.txt"), runs.same_text("after.txt"));
    assert_ne!(before, after, "the regions did not move");
    let count = |t: &str, ty: &str| t.lines().filter(|l| l.split_whitespace().nth(1) == Some(ty)).count();
    assert!(count(&after, "2") > 0 && count(&after, "3") > 0, "{after}");
}
