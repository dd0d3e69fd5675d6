//! Hostile dumps given to `analyze`, `voronoi` and `compare` (issue 24): sizes from the file that no machine
//! holds, NaN and inf where numbers should be, inverted boxes, negative radii, duplicate ids, bin counts from a
//! `--bin` of 1e-12 or a grain at z = 1e300. Each must end with exit status 1 and a message naming the file (and
//! the line where there is one), never an abort (134), a panic (101), a NaN written with exit 0, or a hang.
//! The dumps are written here, in LAMMPS's `dump custom` layout (ITEM: TIMESTEP on line 1, rows from line 10).

mod common;

use std::path::Path;
use std::process::Output;

/// One snapshot of `rows` (`id type x y z radius`), with `natoms` as the header's count and box `lo hi` per axis.
fn dump(natoms: &str, lo: [f64; 3], hi: [f64; 3], rows: &[[&str; 6]]) -> String {
    let mut s = format!("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{natoms}\nITEM: BOX BOUNDS pp pp ff\n");
    for a in 0..3 {
        s += &format!("{:e} {:e}\n", lo[a], hi[a]);
    }
    s += "ITEM: ATOMS id type x y z radius\n";
    for r in rows {
        s += &(r.join(" ") + "\n");
    }
    s
}

/// Four unit spheres in a 4 x 4 x 4 box, with row `k` (0-based) replaced when given.
fn four(replace: Option<(usize, [&'static str; 6])>) -> String {
    let mut rows = vec![["1", "1", "1", "1", "1", "0.5"], ["2", "1", "3", "1", "1", "0.5"], ["3", "1", "1", "3", "1", "0.5"], ["4", "1", "3", "3", "1", "0.5"]];
    if let Some((k, r)) = replace {
        rows[k] = r;
    }
    dump("4", [0.0; 3], [4.0; 3], &rows)
}

fn run(dir: &Path, args: &[&str]) -> Output {
    common::sablier().current_dir(dir).args(args).output().unwrap()
}

/// Exit status 1, no panic, and `want` in the `error:` line.
fn fails_with(o: &Output, want: &str) {
    let all = common::text(o);
    assert_eq!(o.status.code(), Some(1), "exit status {:?} (134 is an abort, 101 a panic):\n{all}", o.status.code());
    assert!(!all.contains("panicked"), "{all}");
    let err = String::from_utf8_lossy(&o.stderr).lines().find(|l| l.starts_with("error: ")).map(String::from).unwrap_or_default();
    assert!(err.contains(want), "expected `{want}` in the error line, got `{err}`:\n{all}");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn an_atom_count_of_ten_to_the_twelve_is_a_cut_off_snapshot_not_an_abort() {
    let t = tempfile::tempdir().unwrap();
    for (name, n) in [("tera.dump", "1000000000000"), ("exa.dump", "3000000000000000000")] {
        write(t.path(), name, &dump(n, [0.0; 3], [4.0; 3], &[["1", "1", "1", "1", "1", "0.5"]]));
        fails_with(&run(t.path(), &["analyze", name, "--out", "an"]), "no complete snapshot");
        fails_with(&run(t.path(), &["voronoi", name, "--out", "v.csv"]), "no complete snapshot");
        // compare leaves the cut-off snapshot out, so A has nothing to compare.
        fails_with(&run(t.path(), &["compare", name, name]), "no snapshot");
    }
}

#[test]
fn analyze_refuses_bins_no_machine_holds() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "ok.dump", &four(None));
    fails_with(&run(t.path(), &["analyze", "ok.dump", "--out", "an", "--bin", "1e-12"]), "ok.dump: step 0: the Φ(z) profile from z = 0.5 to 1.5 would need 1e12 bins");
    write(t.path(), "high.dump", &dump("2", [0.0; 3], [4.0, 4.0, 2e300], &[["1", "1", "1", "1", "1", "0.5"], ["2", "1", "3", "1", "1e300", "0.5"]]));
    fails_with(&run(t.path(), &["analyze", "high.dump", "--out", "an"]), "high.dump: step 0: the Φ(z) profile from z = 0.5 to 1e300 would need 2e301 bins");
    // bin = 0.05 d and d = 0: the width is 0.
    let zero = dump("2", [0.0; 3], [4.0; 3], &[["1", "1", "1", "1", "1", "0"], ["2", "1", "3", "1", "1", "0"]]);
    write(t.path(), "zero.dump", &zero);
    fails_with(&run(t.path(), &["analyze", "zero.dump", "--out", "an"]), "zero.dump: step 0: every grain analysed has radius 0");
}

#[test]
fn a_nan_position_or_a_bad_radius_is_named_by_its_line() {
    let t = tempfile::tempdir().unwrap();
    // Atom row 2 is on line 11.
    write(t.path(), "nan.dump", &four(Some((1, ["2", "1", "3", "1", "nan", "0.5"]))));
    fails_with(&run(t.path(), &["analyze", "nan.dump", "--out", "an"]), "nan.dump:11: step 0: atom row 2 (id 2): z is NaN");
    fails_with(&run(t.path(), &["voronoi", "nan.dump", "--out", "v.csv"]), "nan.dump:11: step 0: atom row 2 (id 2): z is NaN");
    assert!(!t.path().join("an/summary.csv").exists(), "a summary was written from a NaN position");
    write(t.path(), "inf.dump", &four(Some((3, ["4", "1", "inf", "3", "1", "0.5"]))));
    fails_with(&run(t.path(), &["analyze", "inf.dump", "--out", "an"]), "inf.dump:13: step 0: atom row 4 (id 4): x is inf");
    write(t.path(), "neg.dump", &four(Some((2, ["3", "1", "1", "3", "1", "-0.5"]))));
    fails_with(&run(t.path(), &["analyze", "neg.dump", "--out", "an"]), "neg.dump:12: step 0: atom row 3 (id 3): radius is -0.5; it must be finite, not negative, and small enough that its cube is finite");
}

#[test]
fn an_inverted_box_is_named_by_its_line() {
    let t = tempfile::tempdir().unwrap();
    let rows = [["1", "1", "1", "1", "1", "0.5"]];
    // The y bounds (line 7) run from 4 down to 0.
    write(t.path(), "inv.dump", &dump("1", [0.0, 4.0, 0.0], [4.0, 0.0, 4.0], &rows));
    fails_with(&run(t.path(), &["analyze", "inv.dump", "--out", "an"]), "inv.dump:7: step 0: box bounds of axis y are 4 0: lo must be below hi");
    fails_with(&run(t.path(), &["voronoi", "inv.dump", "--out", "v.csv"]), "inv.dump:7: step 0: box bounds of axis y");
}

/// voro++-style cells of unit spheres in a box of 1e15: f64 resolves 0.125 at that size, so the cells were noise
/// (negative volumes, infinite Φ) and reported with exit 0.
#[test]
fn voronoi_refuses_a_box_beyond_f64_resolution() {
    let t = tempfile::tempdir().unwrap();
    let rows = [["1", "1", "1", "1", "1", "0.5"], ["2", "1", "2", "1", "1", "0.5"], ["3", "1", "1", "2", "1", "0.5"], ["4", "1", "1", "1", "2", "0.5"]];
    write(t.path(), "huge.dump", &dump("4", [0.0; 3], [1e15; 3], &rows));
    let o = run(t.path(), &["voronoi", "huge.dump", "--out", "v.csv"]);
    fails_with(&o, "huge.dump: step 0: atom row 1: its Voronoi cell has volume 0");
    assert!(common::text(&o).contains("beyond what f64 resolves"), "{}", common::text(&o));
}

#[test]
fn compare_keeps_a_nan_deviation_as_the_maximum() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "a.dump", &four(None));
    // Atom 2 is NaN in B, atom 4 moved by 0.25 (listed after it, so a finite maximum came after the NaN).
    let mut b = four(Some((1, ["2", "1", "nan", "1", "1", "0.5"])));
    b = b.replace("4 1 3 3 1 0.5", "4 1 3 3 1.25 0.5");
    write(t.path(), "b.dump", &b);
    let o = run(t.path(), &["compare", "a.dump", "b.dump", "--json"]);
    assert!(o.status.success(), "{}", common::text(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = &v[0];
    assert!(row["max"].is_null() || row["max"].as_f64().is_some_and(f64::is_nan), "max {} instead of NaN", row["max"]);
    assert_eq!(row["max_id"], 2, "{row}");
    assert!(row["by_type"][0]["max"].is_null(), "per-type max {} instead of NaN", row["by_type"][0]["max"]);
}

#[test]
fn compare_refuses_duplicate_ids_and_a_zero_dt() {
    let t = tempfile::tempdir().unwrap();
    // Atom row 3 repeats id 2 (line 12).
    write(t.path(), "dup.dump", &four(Some((2, ["2", "1", "1", "3", "1", "0.5"]))));
    fails_with(&run(t.path(), &["compare", "dup.dump", "dup.dump"]), "dup.dump:12: step 0: atom id 2 appears twice (atom rows 2 and 3)");
    write(t.path(), "a.dump", &four(None));
    fails_with(&run(t.path(), &["compare", "a.dump", "a.dump", "--dt", "0,0"]), "--dt 0,0: both timesteps must be positive and finite");
}

/// `run` under a 4 GB address-space limit: what these counts ask would otherwise be granted by an overcommitting
/// kernel and then filled, so a regression fails the test (an abort, or the reservation's own error) instead of
/// taking the machine's memory.
fn run_capped(dir: &Path, args: &[&str]) -> Output {
    std::process::Command::new("sh")
        .current_dir(dir)
        .arg("-c")
        .arg("ulimit -v 4000000 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_sablier"))
        .args(args)
        .output()
        .unwrap()
}

/// MemAvailable + SwapFree, as sablier's budget reads it (0 where there is no /proc/meminfo).
fn available_bytes() -> u128 {
    let text = std::fs::read_to_string("/proc/meminfo").unwrap_or_default();
    let kb = |key: &str| text.lines().find_map(|l| l.strip_prefix(key)).and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u128>().ok()).unwrap_or(0);
    (kb("MemAvailable:") + kb("SwapFree:")) * 1024
}

/// Counts between 5e8 and 2e9 pass the 2^31 guards, and a 24 GB machine granted their reservations (12 GB of
/// sites for `create_atoms random 500000000`): the run then filled memory until it was killed. The memory
/// budget refuses them before any atom is made, at the count, in LAMMPS's words; `lmp` creates atoms until its
/// own allocation fails. (A machine with that much memory free skips the case.)
#[test]
fn atom_counts_no_memory_holds_are_refused_before_any_atom_is_made() {
    let t = tempfile::tempdir().unwrap();
    let head = "units si\natom_style sphere\nboundary p p f\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n";
    // 5e8 atoms x (24 bytes of site + 168 of per-atom arrays).
    write(t.path(), "random.in", &format!("{head}create_atoms 1 random 500000000 4567 NULL\n"));
    // An fcc lattice of 0.0015 m in a 1 m box: 669^3 cells of 4 sites scanned.
    write(t.path(), "lattice.in", &format!("{head}lattice fcc 0.0015\ncreate_atoms 1 box\n"));
    for (deck, bytes, at) in [("random.in", 96_000_000_000u128, "random.in:6:23"), ("lattice.in", 239_534_647_200, "lattice.in:7:16")] {
        if available_bytes() >= bytes {
            eprintln!("note: {bytes} bytes are available here; {deck} would be created");
            continue;
        }
        let want = format!("Failed to allocate {bytes} bytes for array create_atoms:atoms");
        for args in [vec!["-in", deck, "-log", "none", "-echo", "none"], vec!["check", deck]] {
            let o = run_capped(t.path(), &args);
            fails_with(&o, &want);
            assert!(common::text(&o).contains(at), "not located at {at}:\n{}", common::text(&o));
        }
    }
}

/// A dump header of 5e8 or 2e9 atoms over 4000 columns: the reader reserved 2^20 rows of every column (32 GB
/// here) before reading one; now 2^20 values in all, and the snapshot is cut off where its rows stop.
#[test]
fn a_huge_atom_count_over_many_columns_reserves_little() {
    let t = tempfile::tempdir().unwrap();
    let cols: Vec<String> = (0..4000).map(|k| format!("c{k}")).collect();
    for n in ["500000000", "2000000000"] {
        let text = format!("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp ff\n0 4\n0 4\n0 4\nITEM: ATOMS id type x y z radius {}\n1 1 1 1 1 0.5{}\n", cols.join(" "), " 0".repeat(4000));
        write(t.path(), "wide.dump", &text);
        fails_with(&run_capped(t.path(), &["analyze", "wide.dump", "--out", "an"]), "no complete snapshot");
        fails_with(&run_capped(t.path(), &["compare", "wide.dump", "wide.dump"]), "no snapshot");
    }
}

/// Found by the `analysis` fuzz target: 64 unit spheres at one end of a periodic box 4 wide and 4e20 long. Their
/// cells reach 2e20 along y, and the search for neighbours that could still cut them went on through periodic
/// images 4 apart for ~1e20 shells (a hang); now it stops after 27 visits per bin with an error.
#[test]
fn voronoi_of_a_box_too_long_for_its_grains_ends_with_an_error() {
    let t = tempfile::tempdir().unwrap();
    let mut rows = Vec::new();
    for k in 0..64 {
        let (x, y, z) = (k % 4, (k / 4) % 4, k / 16);
        rows.push([(k + 1).to_string(), "1".into(), format!("{}.5", x), format!("{}.5", y), format!("{}.5", z), "0.5".into()]);
    }
    let rows: Vec<[&str; 6]> = rows.iter().map(|r| [r[0].as_str(), &r[1], &r[2], &r[3], &r[4], &r[5]]).collect();
    write(t.path(), "long.dump", &dump("64", [0.0; 3], [4.0, 4e20, 6.0], &rows));
    let t0 = std::time::Instant::now();
    fails_with(&run(t.path(), &["voronoi", "long.dump", "--radical", "--out", "v.csv"]), "is too elongated for its particles to bound the cells");
    assert!(t0.elapsed().as_secs() < 20, "{:?}", t0.elapsed());
}

/// A box long on two axes (4e15 x 4 x 6e15 around the same 64 grains, found by the `analysis` fuzz target): the
/// bins sized as if the grains filled it numbered a million, and the search ended only after 28 million visits
/// (4 s a cell). With at most 8 bins per grain the refusal comes after ~1e5 visits, whatever the box.
#[test]
fn voronoi_of_a_box_long_on_two_axes_gives_up_after_a_search_its_size() {
    let t = tempfile::tempdir().unwrap();
    let mut rows = Vec::new();
    for k in 0..64 {
        let (x, y, z) = (k % 4, (k / 4) % 4, k / 16);
        rows.push([(k + 1).to_string(), "1".into(), format!("{}.5", x), format!("{}.5", y), format!("{}.5", z), "0.5".into()]);
    }
    let rows: Vec<[&str; 6]> = rows.iter().map(|r| [r[0].as_str(), &r[1], &r[2], &r[3], &r[4], &r[5]]).collect();
    write(t.path(), "flat.dump", &dump("64", [0.0; 3], [4e15, 4.0, 6e15], &rows));
    let o = run(t.path(), &["voronoi", "flat.dump", "--out", "v.csv"]);
    fails_with(&o, "is too elongated for its particles to bound the cells");
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    let searched: u64 = err.split(" bins were searched").next().and_then(|s| s.rsplit(' ').next()).and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("no count of bins in {err}"));
    assert!(searched < 200_000, "{searched} bins searched: {err}");
}
