//! The analysis subcommands driven as a user would: the real binary in a temporary directory, on fixture dumps
//! (tests/fixtures) and on dumps written by `lmp` when it is on PATH.
//!
//! Fixtures: `sc_two_snapshots.dump` is a 4x4x4 simple cubic stack of touching unit spheres in a 4x4 periodic box
//! (Φ = π/6 = 0.5235988 over whole layers, z_g = 2); `truncated_last.dump` adds a third snapshot cut off in
//! atom row 55 (line 210); `malformed_row.dump` has `0.5q` on line 88; `bad_header.dump` misspells
//! `ITEM: NUMBER OF ATOMS` on line 76 (second snapshot).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_sablier"))
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn run(args: &[&str], dir: &Path) -> Output {
    Command::new(bin()).args(args).current_dir(dir).output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn read_csv(p: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let t = std::fs::read_to_string(p).unwrap();
    let mut l = t.lines();
    let names = l.next().unwrap().split(',').map(String::from).collect();
    let rows = l.map(|r| r.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    (names, rows)
}

fn col(csv: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let i = csv.0.iter().position(|n| n == name).unwrap_or_else(|| panic!("no column {name}"));
    csv.1.iter().map(|r| r[i]).collect()
}

#[test]
fn analyze_simple_cubic_fixture_gives_pi_over_6() {
    let dir = tempfile::tempdir().unwrap();
    let f = fixture("sc_two_snapshots.dump");
    let out = run(&["analyze", f.to_str().unwrap(), "--out", "an", "--above-base", "0", "--below-surface", "0", "--plot"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = read_csv(&dir.path().join("an/summary.csv"));
    assert_eq!(&s.0[..4], ["step", "grains", "zg", "phi_mean"]);
    assert_eq!(col(&s, "step"), vec![0.0, 1000.0]);
    for phi in col(&s, "phi_mean") {
        // Window [0, 4] = four whole layers: exact up to the 10 digits written.
        assert!((phi - std::f64::consts::PI / 6.0).abs() < 1e-9, "{phi}");
    }
    assert!(col(&s, "zg").iter().all(|z| (z - 2.0).abs() < 1e-9));
    let p = read_csv(&dir.path().join("an/profile_0.csv"));
    assert_eq!(p.0, ["z", "phi"]);
    // ∫Φ dz · area = total sphere volume: 64 · π/6 over 16.
    let integral: f64 = col(&p, "phi").iter().sum::<f64>() * 0.05;
    assert!((integral - 4.0 * std::f64::consts::PI / 6.0).abs() < 1e-7, "{integral}");
    for fig in ["phi_z.png", "phi_z.svg", "zg.png", "phi_mean.png"] {
        assert!(dir.path().join("an").join(fig).is_file(), "{fig}");
    }
}

#[test]
fn truncated_last_snapshot_is_reported_and_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let f = fixture("truncated_last.dump");
    let out = run(&["analyze", f.to_str().unwrap(), "--out", "an"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    let want = format!("{}:210: snapshot of step 2000 is cut off at the end of the file", f.display());
    assert!(err.contains(&want) && err.contains("skipped"), "{err}");
    assert_eq!(col(&read_csv(&dir.path().join("an/summary.csv")), "step"), vec![0.0, 1000.0]);
}

#[test]
fn malformed_dumps_fail_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    for (name, line, msg) in [
        ("malformed_row.dump", 88, "atom row 6 of 64: `0.5q` is not a number"),
        ("bad_header.dump", 76, "expected `ITEM: NUMBER OF ATOMS`, found `ITEM: NUMBER OF ATOM`"),
    ] {
        let f = fixture(name);
        for cmd in ["analyze", "voronoi"] {
            let out = run(&[cmd, f.to_str().unwrap()], dir.path());
            assert_eq!(out.status.code(), Some(1), "{cmd} {name}");
            let err = text(&out.stderr);
            assert!(err.contains(&format!("{}:{line}: {msg}", f.display())), "{cmd} {name}: {err}");
        }
    }
}

#[test]
fn gzipped_dump_reads_like_the_plain_one() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let gz = dir.path().join("sc.dump.gz");
    let mut e = flate2::write::GzEncoder::new(std::fs::File::create(&gz).unwrap(), flate2::Compression::fast());
    e.write_all(&std::fs::read(fixture("sc_two_snapshots.dump")).unwrap()).unwrap();
    e.finish().unwrap();
    let out = run(&["voronoi", gz.to_str().unwrap(), "--out", "v.csv", "--step", "1000"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v = read_csv(&dir.path().join("v.csv"));
    assert_eq!(&v.0[..4], ["id", "volume", "phi_local", "faces"]);
    // Simple cubic, periodic in x and y, walls at z = 0 and 6: the top layer's cells reach the lid (volume 3).
    for (vol, (z, faces)) in col(&v, "volume").iter().zip(col(&v, "z").iter().zip(col(&v, "faces"))) {
        let want = if *z > 3.0 { 3.0 } else { 1.0 };
        assert!((vol - want).abs() < 1e-12, "z {z}: {vol}");
        assert_eq!(faces, 6.0);
    }
    assert!(dir.path().join("v_by_height.csv").is_file() && dir.path().join("v_hist.csv").is_file());
}

#[test]
fn plot_subcommand_draws_several_runs() {
    let dir = tempfile::tempdir().unwrap();
    let f = fixture("sc_two_snapshots.dump");
    assert!(run(&["analyze", f.to_str().unwrap(), "--out", "a", "--cycle-steps", "1000", "--above-base", "0", "--below-surface", "0"], dir.path()).status.success());
    assert!(run(&["analyze", f.to_str().unwrap(), "--out", "b", "--bin", "0.1", "--above-base", "0.5", "--below-surface", "0.5"], dir.path()).status.success());
    let out = run(
        &["plot", "phi", "a/summary.csv", "b/summary.csv", "--normalize", "--labels", "run a,run b", "--out", "phi.png", "--svg"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let svg = std::fs::read_to_string(dir.path().join("phi.svg")).unwrap();
    assert!(svg.contains("run a") && svg.contains("run b"));
    assert_eq!(&std::fs::read(dir.path().join("phi.png")).unwrap()[1..4], b"PNG");
    let out = run(&["plot", "profile", "a/profile_0.csv", "--out", "p.svg"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = run(&["plot", "zg", "a/profile_0.csv", "--out", "bad.png"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no column `cycle`"), "{}", text(&out.stderr));
}

/// `sablier analyze A B`: a snapshot cut off at the end of each file (a plain file cut inside a row, a gzip
/// stream cut short) is reported with file and line and skipped; every complete snapshot of both files is kept.
#[test]
fn cut_off_snapshots_in_several_files_are_skipped_and_the_rest_analysed() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    // Second file: the fixture's two snapshots renamed to steps 3000 and 4000, gzipped, the stream cut inside the
    // second snapshot.
    let plain = std::fs::read_to_string(fixture("sc_two_snapshots.dump")).unwrap();
    let plain = plain.replacen("TIMESTEP\n0\n", "TIMESTEP\n3000\n", 1).replacen("TIMESTEP\n1000\n", "TIMESTEP\n4000\n", 1);
    // Stored (uncompressed) deflate blocks, so a cut at two thirds of the bytes is two thirds into the text.
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::none());
    e.write_all(plain.as_bytes()).unwrap();
    let gz = e.finish().unwrap();
    let cut = dir.path().join("cut.dump.gz");
    std::fs::write(&cut, &gz[..gz.len() * 2 / 3]).unwrap();
    let a = fixture("truncated_last.dump");
    let out = run(&["analyze", a.to_str().unwrap(), cut.to_str().unwrap(), "--out", "an"], dir.path());
    assert!(out.status.success(), "{}", text_of(&out));
    let err = text(&out.stderr);
    assert!(err.contains(&format!("{}:210: snapshot of step 2000 is cut off at the end of the file", a.display())), "{err}");
    assert!(err.contains(&format!("{}:", cut.display())) && err.contains("snapshot of step 4000 is cut off") && err.contains("the gzip stream is incomplete"), "{err}");
    assert_eq!(err.matches("skipped").count(), 2, "{err}");
    let s = read_csv(&dir.path().join("an/summary.csv"));
    assert_eq!(col(&s, "step"), vec![0.0, 1000.0, 3000.0]);
    // The kept snapshots are analysed in full: the simple-cubic stack's z_g = 2 in all three.
    assert!(col(&s, "zg").iter().all(|z| (z - 2.0).abs() < 1e-9), "{:?}", col(&s, "zg"));

    // voronoi on the cut file: the complete snapshots are tessellated (one CSV per step), the cut one reported.
    let out = run(&["voronoi", a.to_str().unwrap(), "--out", "v.csv"], dir.path());
    assert!(out.status.success(), "{}", text_of(&out));
    assert!(text(&out.stderr).contains(":210: snapshot of step 2000 is cut off"), "{}", text_of(&out));
    for step in [0, 1000] {
        let v = read_csv(&dir.path().join(format!("v.{step}.csv")));
        assert_eq!(v.1.len(), 64);
    }
    assert!(!dir.path().join("v.2000.csv").exists());

    // A file holding only a cut-off snapshot: nothing to analyse is an error (exit 1), not an empty summary.
    let only = dir.path().join("only_cut.dump");
    std::fs::write(&only, &plain[..plain.len() / 4]).unwrap();
    let out = run(&["analyze", only.to_str().unwrap(), "--out", "an2"], dir.path());
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("snapshot of step 3000 is cut off") && err.contains("no complete snapshot"), "{err}");
}

fn text_of(o: &Output) -> String {
    format!("{}{}", text(&o.stdout), text(&o.stderr))
}

/// Kinetic energy per grain from `fix print` files, as the decks write it (`ke/count(all)` every N steps,
/// `append`, over two runs, so the boundary step is printed twice). Scene: three grains of different sizes and
/// densities falling freely from rest, g = 1: the mean kinetic energy is exactly Σ m_i (g t)² / 6 (velocity
/// Verlet is exact for a constant force; rounding and fix print's %.15g leave ~1e-14 relative, checked at 1e-12).
/// Read from sablier's file and, when `lmp` is there, from LAMMPS's.
#[test]
fn kinetic_energy_of_fix_print_files() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let grains = [(1.0, 1.91, [2.0, 2.0, 5.0]), (0.8, 2.5, [5.0, 5.0, 5.0]), (1.2, 1.91, [8.0, 8.0, 5.0])];
    let mut data = String::from("three grains\n\n3 atoms\n1 atom types\n\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\nAtoms # sphere\n\n");
    for (i, (dia, rho, p)) in grains.iter().enumerate() {
        data += &format!("{} 1 {dia} {rho} {} {} {}\n", i + 1, p[0], p[1], p[2]);
    }
    std::fs::write(d.join("three.data"), data).unwrap();
    let deck = "units si\natom_style sphere\ncomm_modify vel yes\nboundary f f f\nread_data three.data\n\
        pair_style granular\npair_coeff * * hooke 2e5 5.717 tangential linear_history 68264 279.07 0.33 damping mass_velocity\n\
        timestep 1e-4\nfix 1 all nve/sphere\nfix 2 all gravity 1.0 vector 0.0 0.0 -1.0\n\
        variable runtime equal step*1e-4\nvariable kine equal ke/count(all)\n\
        fix result all print 100 \"${runtime} ${kine}\" append ${ke}\nrun 300\nrun 200\n";
    std::fs::write(d.join("ke.in"), deck).unwrap();
    let mut files = vec![];
    let mut progs = vec![("sablier", Command::new(bin()))];
    if common::lmp_available() {
        progs.push(("lmp", common::lmp()));
    }
    for (name, prog) in progs {
        let f = format!("kine_{name}.txt");
        let out = common::run_in(prog, d, "ke.in", &["-var", "ke", &f]);
        assert!(out.status.success(), "{name}: {}", common::text(&out));
        assert_eq!(std::fs::read_to_string(d.join(&f)).unwrap().lines().filter(|l| l.starts_with("0.03 ")).count(), 2, "{name}: the boundary step is printed twice");
        files.push(f);
    }
    let f = fixture("sc_two_snapshots.dump");
    let mut args = vec!["analyze", f.to_str().unwrap(), "--out", "an", "--cycle-time", "0.01", "--plot"];
    for k in &files {
        args.extend(["--ke", k.as_str()]);
    }
    let out = run(&args, d);
    assert!(out.status.success(), "{}", text_of(&out));
    let mass: f64 = grains.iter().map(|(dia, rho, _)| rho * std::f64::consts::PI / 6.0 * dia * dia * dia).sum();
    for (k, f) in files.iter().enumerate() {
        let name = if files.len() == 1 { "kinetic.csv".to_string() } else { format!("kinetic_{k}.csv") };
        let c = read_csv(&d.join("an").join(name));
        assert_eq!(c.0, ["time", "ke", "cycle", "segment", "run"]);
        assert!(col(&c, "run").iter().all(|r| *r == 0.0), "{f}: one run");
        let t = col(&c, "time");
        assert_eq!(t, vec![0.0, 0.01, 0.02, 0.03, 0.04, 0.05], "{f}: the repeated boundary row is dropped once");
        for (i, (ke, cyc)) in col(&c, "ke").iter().zip(col(&c, "cycle")).enumerate() {
            let want = mass * t[i] * t[i] / 6.0; // Σ ½ m (g t)² over 3 grains, g = 1
            assert!((ke - want).abs() <= 1e-12 * want, "{f} t={}: {ke} vs {want}", t[i]);
            assert!((cyc - i as f64).abs() < 1e-12, "{f}: cycle {cyc}");
        }
        assert!(col(&c, "segment").iter().all(|s| *s == 0.0));
    }
    for fig in ["ke.png", "ke.svg"] {
        assert!(d.join("an").join(fig).is_file(), "{fig}");
    }
}

/// Φ(r) in a cylinder (`--cylinder R --centre CX CY`): the annuli hold all the solid volume of the bulk window
/// (Σ Φ_k · annulus volume = the exact volume of the spheres between the window's planes, computed here from
/// the cap formula), and the same volume over πR²·h is the summary's ⟨Φ⟩. Grains: a loose random column
/// (overlaps do not matter to volume accounting) around the axis (1, -2). The CSVs carry 10 decimals, so
/// 1e-8 relative. The same dump through `voronoi --cylinder`: its cells tile the cylinder.
#[test]
fn radial_profile_in_a_cylinder_holds_the_window_volume() {
    use std::f64::consts::PI;
    let dir = tempfile::tempdir().unwrap();
    let (cx, cy, rc) = (1.0, -2.0, 3.0);
    let mut s = 7u64;
    let mut rnd = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut rows = vec![];
    while rows.len() < 300 {
        let r = 0.4 + 0.2 * rnd();
        let (x, y, z) = (cx + rc * (2.0 * rnd() - 1.0), cy + rc * (2.0 * rnd() - 1.0), r + 12.0 * rnd());
        if (x - cx).hypot(y - cy) <= rc - r {
            rows.push([x, y, z, r]);
        }
    }
    let mut dump = format!(
        "ITEM: TIMESTEP\n500\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n-2 4\n-5 1\n0 14\nITEM: ATOMS id type x y z radius\n",
        rows.len()
    );
    for (i, r) in rows.iter().enumerate() {
        dump += &format!("{} 1 {:.17} {:.17} {:.17} {:.17}\n", i + 1, r[0], r[1], r[2], r[3]);
    }
    std::fs::write(dir.path().join("cyl.dump"), dump).unwrap();
    let out = run(
        &["analyze", "cyl.dump", "--out", "an", "--cylinder", "3", "--centre", "1", "-2", "--above-base", "2", "--below-surface", "2", "--bin", "0.1", "--plot"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text_of(&out));
    let sum = read_csv(&dir.path().join("an/summary.csv"));
    let (lo, hi) = (col(&sum, "window_lo")[0], col(&sum, "window_hi")[0]);
    assert!(hi - lo > 4.0, "window [{lo}, {hi}]");
    let slab = |zc: f64, r: f64, a: f64, b: f64| {
        let f = |t: f64| {
            let t = t.clamp(-r, r);
            PI * (r * r * t - t * t * t / 3.0)
        };
        f(b - zc) - f(a - zc)
    };
    let want: f64 = rows.iter().map(|r| slab(r[2], r[3], lo, hi)).sum();
    let p = read_csv(&dir.path().join("an/profile_r_500.csv"));
    assert_eq!(p.0, ["r", "phi"]);
    let rr = col(&p, "r");
    let w = rr[1] - rr[0];
    let got: f64 = rr.iter().zip(col(&p, "phi")).map(|(r, phi)| phi * PI * ((r + w / 2.0).powi(2) - (r - w / 2.0).powi(2)) * (hi - lo)).sum();
    assert!((got - want).abs() < 1e-8 * want, "annuli {got} vs spheres {want}");
    let phi_mean = col(&sum, "phi_mean")[0];
    assert!((phi_mean * PI * rc * rc * (hi - lo) - want).abs() < 1e-8 * want, "<phi> {phi_mean}");
    // The annuli reach the wall and no further.
    assert!((rr.last().unwrap() + w / 2.0 - rc).abs() < 1e-9);
    for fig in ["phi_r.png", "phi_r.svg"] {
        assert!(dir.path().join("an").join(fig).is_file(), "{fig}");
    }
    // The same column tessellated inside the same wall: the cells tile the cylinder between the box's floor and
    // lid, πR²·14 (volumes written with 13 digits, summed over 300 cells: 1e-10).
    for radical in [false, true] {
        let mut args = vec!["voronoi", "cyl.dump", "--out", "v.csv", "--cylinder", "3", "--centre", "1", "-2"];
        if radical {
            args.push("--radical");
        }
        let out = run(&args, dir.path());
        assert!(out.status.success(), "{}", text_of(&out));
        let v = read_csv(&dir.path().join("v.csv"));
        let total: f64 = col(&v, "volume").iter().sum();
        let want = PI * rc * rc * 14.0;
        assert!((total - want).abs() < 1e-10 * want, "radical {radical}: {total} vs {want}");
        assert!(col(&v, "faces").iter().all(|f| *f >= 4.0));
    }
}

/// A `fix print ... append` file that two runs of a deck wrote to (issue 24): the times start again at line 5, so
/// the file holds two runs; analyze says where, numbers them in `run` and draws each apart (it drew one line
/// going back to cycle 0).
#[test]
fn appended_runs_of_a_print_file_are_told_apart() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("kine.txt"), "# Fix print output for fix result\n0 1\n0.1 0.5\n# Fix print output for fix result\n0 1\n0.1 0.25\n0.2 0.125\n").unwrap();
    let f = fixture("sc_two_snapshots.dump");
    let out = run(&["analyze", f.to_str().unwrap(), "--out", "an", "--ke", "kine.txt", "--plot"], d);
    assert!(out.status.success(), "{}", text_of(&out));
    let err = text(&out.stderr);
    assert!(err.contains("warning: kine.txt:5: the time goes back from 0.1 to 0: this file holds 2 runs appended one after another"), "{err}");
    let c = read_csv(&d.join("an/kinetic.csv"));
    assert_eq!(col(&c, "run"), vec![0.0, 0.0, 1.0, 1.0, 1.0]);
    assert!(d.join("an/ke.png").is_file());
}
