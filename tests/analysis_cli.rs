//! The analysis subcommands driven as a user would: the real binary in a temporary directory, on fixture dumps
//! (tests/fixtures) and on dumps written by `lmp` when it is on PATH.
//!
//! Fixtures: `sc_two_snapshots.dump` is a 4x4x4 simple cubic stack of touching unit spheres in a 4x4 periodic box
//! (Φ = π/6 = 0.5235988 over whole layers, z_g = 2); `truncated_last.dump` adds a third snapshot cut off in
//! atom row 55 (line 210); `malformed_row.dump` has `0.5q` on line 88; `bad_header.dump` misspells
//! `ITEM: NUMBER OF ATOMS` on line 76 (second snapshot).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
